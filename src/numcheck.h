/* Private: guards on the numbers that enter and leave the numerics (every
 * matrix is checked before LAPACK sees it, every result before a caller
 * does). */
#ifndef SLEW_NUMCHECK_H
#define SLEW_NUMCHECK_H

#include <complex.h>
#include <stddef.h>

/* CMPLX(x, y) builds x + iy exactly (also for infinite parts, where x + I*y
 * would make a NaN). glibc defines it only for GCC >= 4.7, which clang
 * does not claim to be; clang has the same builtin. */
#if !defined(CMPLX) && defined(__clang__)
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

/* 1 if x[0..n-1] are all finite. Also links the quiet XERBLA (numcheck.c)
 * into every program that calls LAPACK through the library. */
int slew_all_finite_(const double *x, size_t n);

/* The same for complex values. */
int slew_all_finite_complex_(const double complex *z, size_t n);

/* LU factors of the n x n column-major a in place (LAPACK dgetrf, pivots
 * in ipiv[n], a lapack_int array) and the reciprocal 1-norm condition
 * number into *rcond (dgecon; 0 when singular). 0, or LAPACK's info. */
int slew_lu_rcond_(double *a, size_t n, void *ipiv, double *rcond);

#endif
