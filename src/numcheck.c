/* Finiteness guards, and the library's own XERBLA.
 *
 * LAPACK reports an illegal argument (a NaN reaching dgebal, a negative
 * size) by calling XERBLA, whose reference version prints to stdout and
 * then STOPs the program; LAPACKE's LAPACKE_xerbla prints too. The library
 * never prints or exits, so it defines both: they stay silent and the
 * routine returns INFO = -k, which every caller turns into SLEW_ERR_LAPACK
 * (the matrices are checked for finiteness first, so that this is a last
 * resort, not the way bad numbers are found).
 *
 * Why the definitions live in this file: libslew is a static library, and
 * the linker extracts an archive member only for a symbol the program
 * still lacks. XERBLA is already defined by liblapack/libblas, so a file
 * holding only XERBLA would never be linked; every module that calls
 * LAPACK calls slew_all_finite_, which brings these definitions along.
 * An executable's definition then interposes on the shared libraries'
 * (they call XERBLA through the PLT), reference LAPACK and OpenBLAS
 * alike; tests/unit/test_numcheck.c checks that an illegal call is
 * silent. */
#include <math.h>

#include <lapacke.h>

#include "numcheck.h"

/* Fortran XERBLA(SRNAME, INFO) with the hidden length of SRNAME. */
void xerbla_(const char *srname, const int *info, size_t srname_len);

void xerbla_(const char *srname, const int *info, size_t srname_len)
{
    (void)srname;
    (void)info;
    (void)srname_len;
}

/* As declared in lapacke_utils.h. */
void LAPACKE_xerbla(const char *name, lapack_int info);

void LAPACKE_xerbla(const char *name, lapack_int info)
{
    (void)name;
    (void)info;
}

int slew_all_finite_(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

int slew_all_finite_complex_(const double complex *z, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(creal(z[i])) || !isfinite(cimag(z[i])))
            return 0;
    return 1;
}

int slew_lu_rcond_(double *a, size_t n, void *ipiv, double *rcond)
{
    const lapack_int ln = (lapack_int)n;
    double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ln, ln, a, ln);
    lapack_int rc = LAPACKE_dgetrf(LAPACK_COL_MAJOR, ln, ln, a, ln,
                                   (lapack_int *)ipiv);
    *rcond = 0.0;
    if (rc == 0)
        rc = LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', ln, a, ln, anorm, rcond);
    if (!isfinite(*rcond))
        *rcond = 0.0;
    return (int)rc;
}
