/* Helpers shared by the analysis computes (src/analysis/) and the writers
 * (src/io/write_*.c); not part of the public interface. */
#ifndef SLEW_ANALYSIS_INTERNAL_H
#define SLEW_ANALYSIS_INTERNAL_H

#include "slew_analysis.h"

/* Writes one printf-style line into detail (if not NULL); returns st. */
slew_status slew_detail_set_(slew_detail *detail, slew_status st,
                             const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The detail of a failed exact computation ("cannot compute WHAT: ..."),
 * naming the rig feature when the exact solution does not handle it. */
slew_status slew_exact_fail_(const slew_system *sys, slew_status st,
                             slew_detail *detail, const char *what);

/* The exact time response (src/analysis/exact_time.c) of profile p at
 * the n times t[] (window end tend), shaped by sh (NULL: none), into u[n] and y[n * SLEW_OUT_COUNT]:
 * npoles pole entries (0: by SLEW_EXACT_TIME_TOL), *tail how. */
slew_status slew_exact_time_(const slew_system *sys, const slew_profile *p,
                             const slew_shaper *sh, size_t npoles,
                             const double *t, size_t n, double tend,
                             double *u, double *y, slew_exact_tail *tail,
                             slew_detail *detail);

/* The first n exact poles of sys into *out (malloc'ed, *nout entries; n
 * = 0: up to SLEW_EXACT_TIME_MAX_POLES); with Kelvin-Voigt damping those
 * below |s| = 0.49 / T when fewer are counted there. */
slew_status slew_exact_time_poles_(const slew_system *sys, size_t n,
                                   slew_pole **out, size_t *nout);

/* The time of a shaper's last impulse [s]. */
double slew_shaper_duration_(const slew_shaper *sh);

/* The settings to use: s, or the defaults into *tmp. */
const slew_analysis_settings *slew_settings_or_default_(
    const slew_analysis_settings *s, slew_analysis_settings *tmp);
/* The same for a compute that checks them first: *s the settings to use,
 * the status and detail of slew_analysis_check; with d, the system's
 * derived quantities too ("bad system" when they fail). */
slew_status slew_settings_checked_(const slew_analysis_settings *in,
                                   slew_analysis_settings *tmp,
                                   const slew_analysis_settings **s,
                                   const slew_system *sys, slew_derived *d,
                                   slew_detail *detail);

#endif
