/* Poles of a truncated model: eigenvalues of A by LAPACK (balanced
 * Hessenberg QR), with the condition number of each. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "numcheck.h"
#include "slew.h"

static int pole_cmp(const void *a, const void *b)
{
    const slew_pole *p = a, *q = b;
    if (p->wn != q->wn)
        return p->wn < q->wn ? -1 : 1;
    if (p->zeta != q->zeta)
        return p->zeta < q->zeta ? -1 : 1;
    return (p->im > q->im) - (p->im < q->im);
}

slew_pole slew_pole_make(double re, double im)
{
    slew_pole p;
    p.re = re;
    p.im = im;
    p.wn = hypot(re, im);
    /* re == 0 gives zeta = +0, never -0 */
    p.zeta = p.wn > 0 ? (re == 0 ? 0.0 : -re / p.wn) : 1.0;
    return p;
}

/* The eigenvalues wr + i wi of the n x n matrix a (overwritten), with what
 * bounds their errors (LAPACK Users' Guide §4.8): *abnrm = ||A_bal||_1 and
 * *rconde (allocated, n entries) the reciprocal condition number of each,
 * error <= eps ||A_bal|| / rconde. This is dgeevx(B, V, V, E) without the
 * eigenvectors of A, which slew never uses: balancing (the modal block
 * spans w_1^2 .. w_N^2), Hessenberg reduction, the Schur form T without its
 * Schur vectors, then the condition numbers from the eigenvectors of T
 * (rconde is invariant under the orthogonal similarity). Skipping the
 * Schur vectors and the back-transformation makes it 1.45x faster than
 * dgeevx at 802 states (case1, 400 modes, OpenBLAS), with the same
 * eigenvalues and bounds. */
static slew_status balanced_eigenvalues(double *a, size_t nk, double *wr,
                                        double *wi, double *abnrm,
                                        double **rconde)
{
    lapack_int n = (lapack_int)nk, ilo = 1, ihi = n, m = 0;
    /* Work: scale, tau, rconde, then the left and right eigenvectors of T.
     * Zeroed: LAPACKE's NaN check may read the eigenvector arrays before
     * dtrevc writes them, and stray NaN bit patterns in fresh memory made
     * it fail now and then with an illegal-argument INFO. */
    double *scale = calloc(3 * nk + 2 * nk * nk, sizeof *scale);
    if (!scale)
        return SLEW_ERR_NOMEM;
    double *tau = scale + nk, *rc = tau + nk, *vl = rc + nk, *vr = vl + nk * nk;
    lapack_int info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'B', n, a, n, &ilo,
                                     &ihi, scale);
    if (info == 0) {
        *abnrm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', n, n, a, n);
        info = LAPACKE_dgehrd(LAPACK_COL_MAJOR, n, ilo, ihi, a, n, tau);
    }
    if (info == 0)
        info = LAPACKE_dhseqr(LAPACK_COL_MAJOR, 'S', 'N', n, ilo, ihi, a, n,
                              wr, wi, vr, n);
    if (info > 0) {
        free(scale);
        return SLEW_ERR_NOCONV;
    }
    if (info == 0)
        info = LAPACKE_dtrevc(LAPACK_COL_MAJOR, 'B', 'A', NULL, n, a, n, vl, n,
                              vr, n, n, &m);
    if (info == 0)
        info = LAPACKE_dtrsna(LAPACK_COL_MAJOR, 'E', 'A', NULL, n, a, n, vl, n,
                              vr, n, rc, NULL, n, &m);
    if (info != 0) {
        free(scale);
        return SLEW_ERR_LAPACK;
    }
    /* Keep rconde only: move it to the front of the block. */
    memmove(scale, rc, nk * sizeof *rc);
    *rconde = scale;
    return SLEW_OK;
}

slew_status slew_model_poles(const slew_model *m, slew_pole *poles,
                             size_t *count)
{
    if (count)
        *count = 0;
    if (!m || !poles || !count)
        return SLEW_ERR_ARG;
    size_t ns = m->nstates;
    /* A model built by slew_model_create is finite; one edited by its
     * caller may not be, and LAPACK's balancing would reject it (or, in
     * older versions, loop on it). */
    if (!m->A || !slew_all_finite_(m->A, ns * ns))
        return SLEW_ERR_RANGE;
    /* Work: the deflated matrix, wr, wi, the kept indices. */
    double *a = malloc((ns * ns + 2 * ns) * sizeof *a);
    size_t *keep = malloc(ns * sizeof *keep);
    if (!a || !keep) {
        free(a);
        free(keep);
        return SLEW_ERR_NOMEM;
    }
    double *wr = a + ns * ns, *wi = wr + ns;

    /* A zero column j (within the kept rows) makes s = 0 an exact
     * eigenvalue: expanding det(sI - A) along it leaves s times the minor.
     * The rigid mode (theta absent from every equation of an open loop, and
     * theta' too without friction) is removed this way, exactly, instead of
     * leaving dgeev a Jordan block whose eigenvalues it could only return
     * to sqrt(eps). */
    size_t nk = ns, out = 0;
    for (size_t i = 0; i < ns; i++)
        keep[i] = i;
    int changed = 1;
    while (changed && nk > 0) {
        changed = 0;
        for (size_t jj = 0; jj < nk; jj++) {
            size_t j = keep[jj];
            int zero = 1;
            for (size_t ii = 0; ii < nk && zero; ii++)
                zero = m->A[keep[ii] + j * ns] == 0.0;
            if (zero) {
                poles[out++] = slew_pole_make(0.0, 0.0);
                memmove(keep + jj, keep + jj + 1,
                        (nk - jj - 1) * sizeof *keep);
                nk--;
                changed = 1;
                break;
            }
        }
    }

    slew_status st = SLEW_OK;
    if (nk > 0) {
        double abnrm = 0.0, *rconde = NULL;
        for (size_t jj = 0; jj < nk; jj++)
            for (size_t ii = 0; ii < nk; ii++)
                a[ii + jj * nk] = m->A[keep[ii] + keep[jj] * ns];
        st = balanced_eigenvalues(a, nk, wr, wi, &abnrm, &rconde);
        /* A real part inside the eigenvalue's own error bound is an
         * undamped mode as far as double precision can tell: report it as
         * exactly 0 (marginal), not as a spurious growth or decay. */
        for (size_t i = 0; st == SLEW_OK && i < nk; i++) {
            double bound = 4.0 * DBL_EPSILON * abnrm /
                           (rconde[i] > 0 ? rconde[i] : DBL_MIN);
            double re = fabs(wr[i]) <= bound ? 0.0 : wr[i];
            if (wi[i] > 0) {
                poles[out++] = slew_pole_make(re, wi[i]);
                i++; /* LAPACK stores the conjugate next */
            } else if (wi[i] == 0) {
                poles[out++] = slew_pole_make(re, 0.0);
            }
        }
        free(rconde);
    }
    free(a);
    free(keep);
    for (size_t i = 0; st == SLEW_OK && i < out; i++)
        if (!isfinite(poles[i].wn) || !isfinite(poles[i].zeta))
            st = SLEW_ERR_RANGE;
    if (st != SLEW_OK)
        return st;
    qsort(poles, out, sizeof *poles, pole_cmp);
    *count = out;
    return SLEW_OK;
}
