/* The figures of slew report: drawn by ONE gnuplot process from the
 * results in memory (the scripts of slew_plot_report, inline data blocks:
 * never re-read files). */
#include <stdlib.h>
#include <string.h>

#include "report.h"

const char *const report_fig_name[SLEW_REPORT_NFIG] = SLEW_REPORT_FIGURE_NAMES;

void report_figures(report *r)
{
    const slew_report_results *x = r->m.res;
    int have[SLEW_REPORT_NFIG] = {x->shapes != NULL,
                      x->exact != NULL || x->poles[0] || x->poles[1] ||
                          x->poles[2] || x->poles[3],
                      x->bode[0] != NULL,
                      x->bode[1] != NULL,
                      x->step != NULL,
                      x->compare != NULL,
                      x->map != NULL,
                      x->locus != NULL,
                      x->friction != NULL};
    cli_plot p;
    int open = 0, order[SLEW_REPORT_NFIG];
    size_t n = 0;
    char why[200];
    /* gnuplot's messages go into the figures' sections, not stderr. */
    cli_errors_keep(why, sizeof why);
    for (int k = 0; k < SLEW_REPORT_NFIG; k++) {
        if (!have[k]) {
            snprintf(r->m.fig[k].why, sizeof r->m.fig[k].why,
                     "its data could not be computed");
            continue;
        }
        char name[32];
        snprintf(name, sizeof name, "%s%s", report_fig_name[k], r->m.fig_ext);
        char *path = report_path(r, name);
        int rc = !path ? -1
                 : open ? cli_plot_next(&p, path)
                        : cli_plot_open(&p, path);
        free(path);
        if (rc != 0)
            break; /* the error line is out: the rest cannot be drawn */
        open = 1;
        order[n++] = k;
        if (k == SLEW_REPORT_FIG_POLES)
            r->m.pole_floor = slew_report_pole_floor(&r->m);
        slew_plot_report(p.gp, &r->m, k);
    }
    size_t drawn = 0;
    if (open) {
        cli_plot_close(&p);
        drawn = p.drawn;
    }
    cli_errors_keep(NULL, 0);
    slew_outdir_untmp(r->outdir, why, sizeof why);
    for (size_t i = 0; i < n; i++)
        r->m.fig[order[i]].ok = i < drawn;
    /* One cause for all: it names the figure gnuplot stopped at. */
    for (int k = 0; k < SLEW_REPORT_NFIG; k++)
        if (have[k] && !r->m.fig[k].ok)
            snprintf(r->m.fig[k].why, sizeof r->m.fig[k].why, "%s%s",
                     *why && !strstr(why, report_fig_name[k])
                         ? "not drawn, the figures stopped at: "
                         : "",
                     *why ? why : "gnuplot did not draw it");
}
