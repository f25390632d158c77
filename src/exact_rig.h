/* Private: the exact closed loop of a rig (docs/physics.md §15), the
 * general path that src/exact.c hands a system to when it carries a tip
 * payload, a compliant shaft, Kelvin-Voigt damping, an armature
 * inductance or a negative hub damping (the paper's system keeps its
 * closed-form fast path). */
#ifndef SLEW_EXACT_RIG_H
#define SLEW_EXACT_RIG_H

#include <complex.h>
#include <stddef.h>

#include "slew.h"

/* 1 if sys needs the general path. */
int slew_rig_needed_(const slew_system *sys, const slew_derived *d);

/* The first n exact poles (n > 0), or those with |s| < wmax [rad/s]
 * (n == 0, at most cap), sorted by modulus, one per conjugate pair and per
 * real pole, into s[] in rad/s (Im >= 0); *found how many; *counted the
 * certified count of entries inside the contour. */
slew_status slew_rig_poles_(const slew_system *sys, size_t n, double wmax,
                            double complex *s, size_t cap, size_t *found,
                            size_t *counted);

/* Every output's exact response per unit theta_ref at w [rad/s] into
 * H[0..SLEW_OUT_COUNT-1]. SLEW_ERR_RANGE exactly on a pole. */
slew_status slew_rig_response_(const slew_system *sys, double w,
                               double complex *H);

/* The same at any complex s [rad/s] away from the poles (the exact time
 * response takes residues and Taylor coefficients from it). */
slew_status slew_rig_response_at_(const slew_system *sys, double complex s,
                                  double complex *H);

/* Sorts r[0..*n-1] by modulus and removes repeats within rel_tol |s|
 * (a repeat has nearly the same modulus, so only neighbours are
 * compared); in src/exact.c, shared by both root searches. */
void slew_roots_dedupe_(double complex *r, size_t *n, double rel_tol);

/* The argument principle's check of a deduplicated root list r[0..nr)
 * (sorted by modulus, one entry per conjugate pair), shared by both root
 * searches. For the first n roots (n > 0): the circle through the first
 * clear gap from the n-th entry on (entries of nearly one modulus are
 * counted together), inside rlim (INFINITY: no limit), moved once when
 * the contour passes too close to a root; for n == 0 the circle |s| =
 * bound. count(ctx, R) is the number of zeros in |s| < R, or -1 when it
 * cannot be decided; mult(ctx, s) the multiplicity an entry stands for.
 * take: the entries inside the circle, keep: those to return (n, or
 * take for n == 0), radius: the circle counted (0 when the list is too
 * short to place it), zeros: its count (-1 undecided). SLEW_OK when the
 * count equals the entries' multiplicities; SLEW_ERR_ROOT_COUNT when it
 * does not or the circle could not be placed, SLEW_ERR_ILLCOND when the
 * count is undecided (both: search again, more thoroughly);
 * SLEW_ERR_RANGE when more than cap entries lie below the bound. */
typedef struct {
    size_t take, keep;
    double radius;
    long zeros;
} slew_root_check_;
slew_status slew_roots_check_(const double complex *r, size_t nr, size_t n,
                              double bound, double rlim, size_t cap,
                              long (*mult)(void *ctx, double complex s),
                              long (*count)(void *ctx, double R), void *ctx,
                              slew_root_check_ *chk);

#endif
