/* Shared by the exact closed loop's roots (exact.c) and its frequency
 * responses (exact_response.c): not part of the public API. */
#ifndef SLEW_EXACT_INTERNAL_H
#define SLEW_EXACT_INTERNAL_H

#include "slew.h"

#define SERIES_BETA 1.2
#define NSERIES 12 /* even: horner_real pairs the coefficients */

typedef struct {
    double kappa, j, b;
} nd;

/* Coefficients in z = beta^4 of N, P, T = (sin + sinh)/beta and T - N. */
typedef struct {
    double n[NSERIES], p[NSERIES], t[NSERIES], tn[NSERIES];
} series_tab;

/* The coefficients of the series (built per call: 12 terms, no static
 * state). */
void slew_exact_series_init_(series_tab *c);

/* SLEW_OK when the exact solution builds every feature of sys, else
 * SLEW_ERR_UNSUPPORTED. */
slew_status slew_exact_supports_(const slew_system *sys);

#endif
