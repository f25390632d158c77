/* Private to src/eigen.c and src/modes.c: the boundary condition reduced to
 * the numbers the numerics use, and constants shared by both files. */
#ifndef SLEW_BEAM_INTERNAL_H
#define SLEW_BEAM_INTERNAL_H

#include <stddef.h>

#include "slew.h"

/* pi split in two so that (i - 1/2) pi and i pi are exact to ~1 ulp even
 * for i ~ 1e6 (M_PI alone is off by 1.2e-16, i.e. 1e-10 at i = 1e6). */
#define SLEW_PI_HI_ 3.141592653589793116
#define SLEW_PI_LO_ 1.2246467991473532e-16

/* A hub condition reduced to kappa in [0, inf] and j >= 0. clamped means
 * kappa = inf (j then plays no part). The tip payload MU, IOTA, C as in
 * slew_bc; payload is nonzero when MU or IOTA is (C alone changes
 * nothing), and then the general path of src/eigen_payload.c is used. */
typedef struct {
    double kappa;
    double j;
    int clamped;
    double tip_mass;
    double tip_inertia;
    double tip_offset;
    int payload;
} slew_bc_num_;

/* Validates bc and reduces it; SLEW_OK or the slew_bc_check status. */
slew_status slew_bc_reduce_(const slew_bc *bc, slew_bc_num_ *out);

/* The k-th clamped-free root (k >= 1), correct to about 1 ulp; c_0 = 0. */
double slew_clamped_root_(size_t k);

/* The first n roots for a reduced condition into beta[i * stride] (stride
 * in bytes, so that they can land inside an array of structs). */
slew_status slew_eigen_roots_num_(const slew_bc_num_ *num, size_t n,
                                  double *beta, size_t stride);

/* 1/m! for m < SLEW_INV_FACT_N_ (defined in eigen.c). */
#define SLEW_INV_FACT_N_ 76
extern const double slew_inv_fact_[SLEW_INV_FACT_N_];

/* sum_{n < nterms} x^n / (4n + k)!, k in 0..3, 4 nterms + k <= 75: the
 * Krylov-function series that replace cos/cosh forms for small beta. */
double slew_krylov_sum_(double x, int k, int nterms);

/* Tip payload (src/eigen_payload.c, docs/physics.md §16).  Below
 * SLEW_PAYLOAD_SERIES_BELOW_ roots and shapes use the Krylov series (with
 * SLEW_PAYLOAD_SERIES_TERMS_ terms), above it the exponential form. */
#define SLEW_PAYLOAD_SERIES_BELOW_ 1.0
#define SLEW_PAYLOAD_SERIES_TERMS_ 10

/* The first n roots with a payload (as slew_eigen_roots_num_). */
slew_status slew_payload_roots_(const slew_bc_num_ *num, size_t n,
                                double *beta, size_t stride);

/* Number of eigenvalues strictly below b >= 0 with a payload. */
size_t slew_payload_count_(const slew_bc_num_ *num, double b);

/* The boundary rows of phi = A cos(b eta) + B sin(b eta) + F e^(-b eta) +
 * E e^(-b xi) in the columns (A, B, F, E): m[0] phi(0) = 0, m[1] the hub
 * condition, m[2] the shear and m[3] the moment condition at the tip, each
 * row divided by a positive scale. */
void slew_payload_exp_rows_(double b, const slew_bc_num_ *num,
                            double m[4][4]);

/* The tip shear (sh) and moment (mo) conditions on phi = a1 W1 + a2 W2 +
 * a3 W3 (Krylov functions of lam = beta^4) in the columns (a1, a2, a3). */
void slew_payload_series_rows_(double lam, const slew_bc_num_ *num,
                               double sh[3], double mo[3]);

#endif
