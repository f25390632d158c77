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

/* The settings to use: s, or the defaults into *tmp. */
const slew_analysis_settings *slew_settings_or_default_(
    const slew_analysis_settings *s, slew_analysis_settings *tmp);

#endif
