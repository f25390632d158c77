/* slew report, private to cli/cmd_report.c (results and Markdown),
 * and cli/report_figures.c (the figures, one gnuplot); the directory is
 * a slew_outdir (replaced only when safe). */
#ifndef SLEW_CLI_REPORT_H
#define SLEW_CLI_REPORT_H

#include <stdio.h>

#include "cli.h"
#include "slew_analysis.h"

struct report;
/* name inside the report's temporary directory (malloc'ed). */
char *report_path(const struct report *r, const char *name);
/* A message naming the temporary directory names DIR instead (the reader
 * never sees the temporary). */
void report_untmp(const struct report *r, char *buf, size_t len);
char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The closed-loop models whose poles and responses the report shows (the
 * open-loop ones take a torque input and appear only in the
 * comparison). */
enum { NMODELS = 4 };
extern const slew_model_kind report_models[NMODELS];

/* Beam eigenvalue sets side by side: the two textbook assumptions and the
 * servo-held beam between them. */
enum { EIG_PINNED, EIG_SPRING, EIG_SPRING_J, EIG_CLAMPED, NEIG };

/* The figures, in the order they are drawn. */
enum { FIG_MODES, FIG_POLES, FIG_BODE_HUB, FIG_BODE_TIP, FIG_MANEUVER,
       FIG_COMPARE, FIG_MAP, NFIG };
extern const char *const report_fig_name[NFIG]; /* "modes", "poles", ... */

/* One part of the report: its data file name and why it is missing. */
typedef struct {
    int ok;
    char why[300]; /* when !ok: one line without "slew: " */
} report_part;

typedef struct report {
    /* options */
    const char *system_path; /* NULL: the embedded default */
    size_t modes;
    const char *fig_ext; /* ".svg" or ".png" */
    double angle;        /* maneuver angle [rad] */
    double duration;     /* maneuver duration [s], NAN: the policy's */
    /* inputs */
    slew_system sys;
    slew_derived der;
    slew_analysis_settings set;
    const char *dir;     /* -o DIR, without a trailing slash */
    slew_outdir *outdir; /* where it is being written */
    /* results (NULL where the part failed: see the part) */
    slew_eigen_table *eig[NEIG];
    report_part eig_part[NEIG];
    slew_mode_grid *shapes;
    report_part shapes_part;
    slew_poles *poles[NMODELS], *exact;
    report_part poles_part[NMODELS], exact_part;
    slew_freqresp *bode[2]; /* hub angle, tip angle */
    report_part bode_part[2];
    slew_compare *compare;
    report_part compare_part;
    slew_map *map;
    report_part map_part;
    slew_time_response *step;
    report_part step_part;
    const char *step_why[SLEW_TIME_MAX_MODELS]; /* why each model is shown */
    /* figures */
    report_part fig[NFIG];
    double pole_floor; /* zeta floor line of the pole map, 0 if none */
    /* warnings, for the one line at the end */
    size_t nwarn;
    char first_warn[400];
} report;

/* Draws every figure of r with one gnuplot process into the temporary
 * directory; r->fig[k] says which were drawn. */
void report_figures(report *r);

#endif
