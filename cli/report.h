/* slew report, private to cli/cmd_report.c (options, data files and
 * Markdown) and cli/report_figures.c (the figures, one gnuplot); the
 * directory is a slew_outdir (replaced only when safe). */
#ifndef SLEW_CLI_REPORT_H
#define SLEW_CLI_REPORT_H

#include <stdio.h>

#include "cli.h"
#include "slew_analysis.h"
#include "slew_fit.h"
#include "slew_sweep.h"

struct report;
/* name inside the report's temporary directory (malloc'ed). */
char *report_path(const struct report *r, const char *name);

/* The report being made: what its Markdown shows (slew_write_report, its
 * results slew_analysis_report's), and where and how the CLI makes it. */
typedef struct report {
    slew_report m;
    slew_report_options opt;
    slew_outdir *outdir;
    /* --measured, --fit: the measured response (opt points into it) and
     * the keys fitted to it, by the names the user gave */
    slew_fit_file *measured;
    size_t fit_keys[SLEW_FIT_MAX_FREE], nfit;
    char fit_names[SLEW_FIT_MAX_FREE][SLEW_SYSTEM_KEY_SPELLING];
    const char *fit_name[SLEW_FIT_MAX_FREE];
} report;

/* "modes", "poles", ...: SLEW_REPORT_FIGURE_NAMES. */
extern const char *const report_fig_name[SLEW_REPORT_NFIG];

/* Draws every figure of r with one gnuplot process into the temporary
 * directory; r->m.fig[k] says which were drawn. */
void report_figures(report *r);

#endif
