/* The exact discretization of src/sim.c, shared with the nonlinear
 * simulation's exact segments (src/nlsim.c). Not part of the public
 * interface. */
#ifndef SLEW_SIM_INTERNAL_H
#define SLEW_SIM_INTERNAL_H

#include <stddef.h>

#include "slew.h"

/* One step of length h of x' = A x + Bu u + Bc (A n x n column-major)
 * with u held as the cubic Hermite of its values u0, u1 and scaled rates
 * m0 = h u'(t0+), m1 = h u'(t1-) at the step's ends:
 *   x(t1) = Phi x(t0) + E[0] u0 + E[1] m0 + E[2] u1 + E[3] m1 + Ec
 * (Phi n x n, E 4 vectors of n, Ec n, allocated by the caller; Bc NULL:
 * none, Ec unused). digits (NULL: not wanted) gets SLICOT
 * MB05OD's estimate of the exponential's correct digits. SLEW_ERR_NOMEM,
 * SLEW_ERR_RANGE (overflow) or SLEW_ERR_NOCONV on failure. */
slew_status slew_discretize_hermite_(size_t n, const double *A,
                                     const double *Bu, const double *Bc,
                                     double h, double *Phi, double *E,
                                     double *Ec, int *digits);

#endif
