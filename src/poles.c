/* Poles of a truncated model: eigenvalues of A by LAPACK dgeev. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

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

static slew_pole make_pole(double re, double im)
{
    slew_pole p;
    p.re = re;
    p.im = im;
    p.wn = hypot(re, im);
    /* re == 0 gives zeta = +0, never -0 */
    p.zeta = p.wn > 0 ? (re == 0 ? 0.0 : -re / p.wn) : 1.0;
    return p;
}

slew_status slew_model_poles(const slew_model *m, slew_pole *poles,
                             size_t *count)
{
    if (count)
        *count = 0;
    if (!m || !poles || !count)
        return SLEW_ERR_ARG;
    size_t ns = m->nstates;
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
                poles[out++] = make_pole(0.0, 0.0);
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
        double fro = 0.0;
        for (size_t jj = 0; jj < nk; jj++)
            for (size_t ii = 0; ii < nk; ii++) {
                double v = m->A[keep[ii] + keep[jj] * ns];
                a[ii + jj * nk] = v;
                fro = hypot(fro, v);
            }
        lapack_int n = (lapack_int)nk, info;
        double wq;
        double dummy[1];
        info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, wr, wi,
                                  dummy, 1, dummy, 1, &wq, -1);
        lapack_int lwork = info == 0 ? (lapack_int)wq : 4 * n;
        if (lwork < 4 * n)
            lwork = 4 * n;
        double *work = malloc((size_t)lwork * sizeof *work);
        if (!work)
            st = SLEW_ERR_NOMEM;
        else {
            info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, wr,
                                      wi, dummy, 1, dummy, 1, work, lwork);
            if (info != 0)
                st = info > 0 ? SLEW_ERR_NOCONV : SLEW_ERR_LAPACK;
            free(work);
        }
        /* A real part below what dgeev resolves (its backward error is a
         * few eps ||A||) is an undamped mode: report it as exactly 0 so that
         * undamped open-loop modes read as marginal, not as unstable. */
        double tiny = 32.0 * DBL_EPSILON * fro;
        for (size_t i = 0; st == SLEW_OK && i < nk; i++) {
            double re = fabs(wr[i]) <= tiny ? 0.0 : wr[i];
            if (wi[i] > 0) {
                poles[out++] = make_pole(re, wi[i]);
                i++; /* dgeev stores the conjugate next */
            } else if (wi[i] == 0) {
                poles[out++] = make_pole(re, 0.0);
            }
        }
    }
    free(a);
    free(keep);
    if (st != SLEW_OK)
        return st;
    qsort(poles, out, sizeof *poles, pole_cmp);
    *count = out;
    return SLEW_OK;
}
