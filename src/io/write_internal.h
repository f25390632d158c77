/* Shared by the writers (src/io/write_*.c): JSON numbers, plots and output. */
#ifndef SLEW_WRITE_INTERNAL_H
#define SLEW_WRITE_INTERNAL_H

#include <jansson.h>
#include <stdio.h>

#include "slew_analysis.h"

/* A JSON real, NULL for a non-finite x (so building fails); -0 prints as
 * 0 (a zero is a zero). */
json_t *slew_json_real_(double x);
/* A JSON real, null for a non-finite x (where null means "not compared"). */
json_t *slew_json_real_or_null_(double x);
/* Array of n reals x[i * stride]; NULL if any is non-finite. */
json_t *slew_json_array_(const double *x, size_t n, size_t stride);
/* Dumps root (17 digits, indent 1) and a newline to fp unless bad, then
 * releases root: SLEW_OK, SLEW_ERR_RANGE (bad: a non-finite number or no
 * memory while building) or SLEW_ERR_IO. */
slew_status slew_json_emit_(FILE *fp, json_t *root, int bad);
/* 20 log10 |H| (floored at -6000 dB) and the phase in degrees unwrapped
 * along the n points (principal at the first) into mag_db and ph. */
void slew_polar_unwrapped_(const double _Complex *H, size_t n, double *mag_db,
                           double *ph);
/* A gnuplot Bode plot (write_plot.c), magnitude over phase against a log
 * frequency: the two-panel multiplot titled "what: <out> [unit] per unit
 * theta_ref" and the magnitude panel's settings; before the phase panel's
 * plot command, its axis labels (the frequency in freq_unit). */
void slew_bode_begin_(FILE *gp, const char *what, slew_output out);
void slew_bode_phase_panel_(FILE *gp, const char *freq_unit);
/* SLEW_ERR_IO if fp has seen an error, else SLEW_OK. */
slew_status slew_write_status_(FILE *fp);

#endif
