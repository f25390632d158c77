/* slew report, private to cli/cmd_report.c (results and Markdown),
 * and cli/report_figures.c (the figures, one gnuplot); the directory is
 * a slew_outdir (replaced only when safe). */
#ifndef SLEW_CLI_REPORT_H
#define SLEW_CLI_REPORT_H

#include <complex.h>
#include <stdio.h>

#include "cli.h"
#include "slew_analysis.h"
#include "slew_fit.h"

struct report;
/* name inside the report's temporary directory (malloc'ed). */
char *report_path(const struct report *r, const char *name);
/* A message naming the temporary directory names DIR instead (the reader
 * never sees the temporary). */
void report_untmp(const struct report *r, char *buf, size_t len);

/* The report being made: what its Markdown shows (slew_write_report),
 * and where and how the CLI makes it. */
typedef struct report {
    slew_report m;
    double angle;    /* maneuver angle [rad] */
    double duration; /* maneuver duration [s], NAN: the policy's */
    slew_outdir *outdir;
    /* --measured, --measured-signal, --fit: the measured response and
     * what is fitted to it (owned here; the slew_report points at them) */
    slew_fit_file *measured;
    slew_fit *fit;
    double complex *measured_H; /* exact, then fitted, on its grid */
    size_t fit_keys[SLEW_FIT_MAX_FREE], nfit;
    char fit_names[SLEW_FIT_MAX_FREE][40];
} report;

/* "modes", "poles", ...: SLEW_REPORT_FIGURE_NAMES. */
extern const char *const report_fig_name[SLEW_REPORT_NFIG];

/* Draws every figure of r with one gnuplot process into the temporary
 * directory; r->m.fig[k] says which were drawn. */
void report_figures(report *r);

#endif
