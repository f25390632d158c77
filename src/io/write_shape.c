/* Writer of slew_shaper: `slew shape`'s impulses and sensitivity curves
 * (residual vibration of each cancelled mode against a frequency error of
 * -30 % .. +30 %, closed form). */
#include <math.h>
#include <stdio.h>

#include "slew_io.h"
#include "write_internal.h"

#define SPAN 0.3

static double ratio_at(size_t i)
{
    return 1 - SPAN + 2 * SPAN * (double)i / (SLEW_SHAPER_CURVE_POINTS - 1);
}

/* The cycloid's acceleration is one period of a sine, whose spectrum
 * vanishes at w T = 2 pi n, n >= 2: a cycloidal slew of that duration
 * leaves an undamped mode w at rest by itself (the first is two of its
 * periods, slew step's default duration for the slowest mode). */
#define CYCLOID_ZEROS 3

static double cycloid_zero(const slew_shaper *sh, int k)
{
    return 2 * M_PI * (k + 2) / sh->modes[0].im;
}

static double residual_at(const slew_shaper *sh, size_t m, size_t i)
{
    return slew_shaper_residual(sh, ratio_at(i) * sh->modes[m].wn,
                                sh->modes[m].zeta);
}

slew_status slew_write_shaper(FILE *fp, const slew_shaper *sh,
                              slew_format fmt)
{
    if (!fp || !sh || sh->n == 0)
        return SLEW_ERR_ARG;
    const double dur = sh->t[sh->n - 1];
    if (fmt == SLEW_FORMAT_JSON) {
        fprintf(fp, "{\"shaper\": \"%s\", \"modes\": [",
                slew_shaper_name(sh->kind));
        for (size_t m = 0; m < sh->nmodes; m++)
            fprintf(fp, "%s{\"mode\": %zu, \"wn\": %.17g, \"zeta\": %.17g}",
                    m ? ", " : "", sh->mode_index[m], sh->modes[m].wn,
                    sh->modes[m].zeta);
        fputs("],\n \"impulses\": [", fp);
        for (size_t i = 0; i < sh->n; i++)
            fprintf(fp, "%s{\"t\": %.17g, \"a\": %.17g}", i ? ", " : "",
                    sh->t[i], sh->a[i]);
        fprintf(fp, "],\n \"duration\": %.17g,\n \"cycloid_zero_durations\""
                    ": [", dur);
        for (int k = 0; k < CYCLOID_ZEROS; k++)
            fprintf(fp, "%s%.17g", k ? ", " : "", cycloid_zero(sh, k));
        fputs("],\n \"sensitivity\": {\"ratio\": [", fp);
        for (size_t i = 0; i < SLEW_SHAPER_CURVE_POINTS; i++)
            fprintf(fp, "%s%.17g", i ? ", " : "", ratio_at(i));
        fputs("],\n  \"residual\": [", fp);
        for (size_t m = 0; m < sh->nmodes; m++) {
            fputs(m ? ",\n   [" : "[", fp);
            for (size_t i = 0; i < SLEW_SHAPER_CURVE_POINTS; i++)
                fprintf(fp, "%s%.17g", i ? ", " : "", residual_at(sh, m, i));
            fputc(']', fp);
        }
        fputs("]}}\n", fp);
        return slew_write_status_(fp);
    }
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("t,a\n", fp);
        for (size_t i = 0; i < sh->n; i++)
            fprintf(fp, "%.17g,%.17g\n", sh->t[i], sh->a[i]);
        return slew_write_status_(fp);
    }
    fprintf(fp, "# slew shape: %s shaper, %zu impulses over %.6g s, "
                "cancelling", slew_shaper_name(sh->kind), sh->n, dur);
    for (size_t m = 0; m < sh->nmodes; m++)
        fprintf(fp, "%s mode %zu (wn %.6g rad/s, zeta %.4g)", m ? "," : "",
                sh->mode_index[m], sh->modes[m].wn, sh->modes[m].zeta);
    fputs("\n   #          t [s]      amplitude\n", fp);
    for (size_t i = 0; i < sh->n; i++)
        fprintf(fp, "%4zu %14.8g %14.8g\n", i + 1, sh->t[i], sh->a[i]);
    fprintf(fp, "# cycloidal slews of %.6g, %.6g or %.6g s leave mode %zu at "
                "rest unshaped\n", cycloid_zero(sh, 0), cycloid_zero(sh, 1),
            cycloid_zero(sh, 2), sh->mode_index[0]);
    fputs("\n# residual vibration per unit of the unshaped step's, against "
          "the frequency error\n# w/w_design", fp);
    for (size_t m = 0; m < sh->nmodes; m++)
        fprintf(fp, "     mode %zu", sh->mode_index[m]);
    fputc('\n', fp);
    for (size_t i = 0; i < SLEW_SHAPER_CURVE_POINTS; i += 10) {
        fprintf(fp, "%12.3f", ratio_at(i));
        for (size_t m = 0; m < sh->nmodes; m++)
            fprintf(fp, " %11.4g", residual_at(sh, m, i));
        fputc('\n', fp);
    }
    return slew_write_status_(fp);
}

slew_status slew_plot_shaper(FILE *gp, const slew_shaper *sh)
{
    if (!gp || !sh || sh->n == 0)
        return SLEW_ERR_ARG;
    char title[160];
    snprintf(title, sizeof title, "Residual vibration of the %s shaper "
             "(%zu impulses over %.4g s) against a frequency error",
             slew_shaper_name(sh->kind), sh->n, sh->t[sh->n - 1]);
    fputs("set title ", gp);
    slew_gnuplot_string(gp, title);
    fputs("\nset xlabel 'actual / design frequency'\nset ylabel 'residual "
          "vibration / unshaped step'\nset key top center\nset grid\n"
          "set yrange [0:*]\n$d << EOD\n", gp);
    for (size_t i = 0; i < SLEW_SHAPER_CURVE_POINTS; i++) {
        fprintf(gp, "%.10g", ratio_at(i));
        for (size_t m = 0; m < sh->nmodes; m++)
            fprintf(gp, " %.10g", residual_at(sh, m, i));
        fputc('\n', gp);
    }
    fputs("EOD\nplot ", gp);
    for (size_t m = 0; m < sh->nmodes; m++)
        fprintf(gp, "%s$d using 1:%zu with lines lw 2 title 'mode %zu "
                    "(%.4g rad/s)'",
                m ? ", " : "", m + 2, sh->mode_index[m], sh->modes[m].wn);
    fputc('\n', gp);
    return slew_write_status_(gp);
}

/* The columns of a slew_slew_times row: unshaped, then each shaper. */
static const char *slew_times_column(size_t k)
{
    return k ? slew_shaper_name((slew_shaper_kind)(k - 1)) : "unshaped";
}

slew_status slew_write_slew_times(FILE *fp, const slew_slew_times *r,
                                  slew_format fmt)
{
    if (!fp || !r || r->n == 0)
        return SLEW_ERR_ARG;
    const size_t cols = 1 + SLEW_SHAPER_KIND_COUNT;
    const slew_shaper *sh = &r->shapers[0];
    if (fmt == SLEW_FORMAT_JSON) {
        fputs("{\"modes\": [", fp);
        for (size_t m = 0; m < sh->nmodes; m++)
            fprintf(fp, "%s%zu", m ? ", " : "", sh->mode_index[m]);
        fputs("],\n \"duration\": [", fp);
        for (size_t i = 0; i < r->n; i++)
            fprintf(fp, "%s%.17g", i ? ", " : "", r->duration[i]);
        fputs("],\n \"residual\": {", fp);
        for (size_t k = 0; k < cols; k++) {
            fprintf(fp, "%s\"%s\": [", k ? ",\n  " : "", slew_times_column(k));
            for (size_t i = 0; i < r->n; i++)
                fprintf(fp, "%s%.17g", i ? ", " : "",
                        r->residual[i * cols + k]);
            fputc(']', fp);
        }
        fputs("}}\n", fp);
        return slew_write_status_(fp);
    }
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("duration", fp);
    } else {
        fprintf(fp, "# slew shape: residual tip vibration [m per rad] after "
                    "cycloidal slews, unshaped and shaped to cancel mode");
        for (size_t m = 0; m < sh->nmodes; m++)
            fprintf(fp, "%s %zu", m ? "," : "", sh->mode_index[m]);
        fprintf(fp, " (servo model, %d modes)\n#   duration [s]",
                SLEW_SLEW_TIMES_MODES);
    }
    for (size_t k = 0; k < cols; k++)
        fprintf(fp, fmt == SLEW_FORMAT_CSV ? ",%s" : " %14s",
                slew_times_column(k));
    fputc('\n', fp);
    for (size_t i = 0; i < r->n; i++) {
        fprintf(fp, fmt == SLEW_FORMAT_CSV ? "%.17g" : "%16.8g",
                r->duration[i]);
        for (size_t k = 0; k < cols; k++)
            fprintf(fp, fmt == SLEW_FORMAT_CSV ? ",%.17g" : " %14.6g",
                    r->residual[i * cols + k]);
        fputc('\n', fp);
    }
    return slew_write_status_(fp);
}

slew_status slew_plot_slew_times(FILE *gp, const slew_slew_times *r)
{
    if (!gp || !r || r->n == 0)
        return SLEW_ERR_ARG;
    const size_t cols = 1 + SLEW_SHAPER_KIND_COUNT;
    fputs("set title 'Residual tip vibration after cycloidal slews, unshaped "
          "and shaped'\nset xlabel 'slew time [s]'\nset ylabel 'residual "
          "tip deflection [m/rad]'\nset key top right\nset grid\n"
          "set logscale y\nset format y '%g'\n$d << EOD\n", gp);
    for (size_t i = 0; i < r->n; i++) {
        fprintf(gp, "%.10g", r->duration[i]);
        /* a log axis: a zero is drawn at the floor, 1e-12 */
        for (size_t k = 0; k < cols; k++)
            fprintf(gp, " %.10g", fmax(r->residual[i * cols + k], 1e-12));
        fputc('\n', gp);
    }
    fputs("EOD\nplot ", gp);
    for (size_t k = 0; k < cols; k++)
        fprintf(gp, "%s$d using 1:%zu with linespoints lw 2 pt 7 ps 0.5 "
                    "title '%s'",
                k ? ", " : "", k + 2, k ? slew_times_column(k)
                                        : "cycloid unshaped");
    fputc('\n', gp);
    return slew_write_status_(gp);
}
