/* Frequency responses of truncated models, from the second-order form:
 * (K - w^2 M + i w D) Q = B, y = c_q Q + c_v i w Q + Du, which equals
 * C (i w I - A)^-1 Bu + Du without forming M^-1 and with a system half the
 * size. A model with more states than [q; q'] (the armature current of
 * La > 0) is solved in its first-order form (i w I - A) x = Bu instead.
 * One complex LU with partial pivoting per frequency, in buffers
 * allocated once per call: inline for small systems (zgesv's call overhead
 * is 10x the arithmetic below ~30 unknowns), zgesv above. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

#include "numcheck.h"
#include "slew.h"


/* Below this many unknowns the inline elimination is used. */
#define SMALL_N 32

/* Complex arithmetic by hand: C99's operators go through __muldc3 /
 * __divdc3 (NaN/inf recovery) at -O2, which costs more than the LU. The
 * inputs are finite and so are these results. */
typedef struct {
    double re, im;
} cpx;

static inline cpx cmul(cpx a, cpx b)
{
    return (cpx){a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}

/* a / b by Smith's method (no overflow from squaring |b|). */
static inline cpx cdiv(cpx a, cpx b)
{
    if (fabs(b.re) >= fabs(b.im)) {
        double r = b.im / b.re, d = b.re + b.im * r;
        return (cpx){(a.re + a.im * r) / d, (a.im - a.re * r) / d};
    }
    double r = b.re / b.im, d = b.re * r + b.im;
    return (cpx){(a.re * r + a.im) / d, (a.im * r - a.re) / d};
}

/* Solves Z x = q in place (Z column-major n x n, overwritten; q becomes x)
 * by Gaussian elimination with partial pivoting on |re| + |im|, as
 * zgetrf/zgetrs do. Returns 0, or 1 if a pivot is exactly zero. */
static int small_solve(size_t n, cpx *Z, cpx *q)
{
    for (size_t k = 0; k < n; k++) {
        size_t piv = k;
        double best = fabs(Z[k + k * n].re) + fabs(Z[k + k * n].im);
        for (size_t i = k + 1; i < n; i++) {
            double a = fabs(Z[i + k * n].re) + fabs(Z[i + k * n].im);
            if (a > best) {
                best = a;
                piv = i;
            }
        }
        if (best == 0.0)
            return 1;
        if (piv != k) {
            for (size_t j = k; j < n; j++) {
                cpx t = Z[k + j * n];
                Z[k + j * n] = Z[piv + j * n];
                Z[piv + j * n] = t;
            }
            cpx t = q[k];
            q[k] = q[piv];
            q[piv] = t;
        }
        cpx pk = Z[k + k * n];
        for (size_t i = k + 1; i < n; i++) {
            if (Z[i + k * n].re == 0.0 && Z[i + k * n].im == 0.0)
                continue; /* the arrow shape of cases 1-3 is mostly zeros */
            cpx l = cdiv(Z[i + k * n], pk);
            for (size_t j = k + 1; j < n; j++) {
                cpx t = cmul(l, Z[k + j * n]);
                Z[i + j * n].re -= t.re;
                Z[i + j * n].im -= t.im;
            }
            cpx t = cmul(l, q[k]);
            q[i].re -= t.re;
            q[i].im -= t.im;
        }
    }
    for (size_t k = n; k-- > 0;) {
        cpx acc = q[k];
        for (size_t j = k + 1; j < n; j++) {
            cpx t = cmul(Z[k + j * n], q[j]);
            acc.re -= t.re;
            acc.im -= t.im;
        }
        q[k] = cdiv(acc, Z[k + k * n]);
    }
    return 0;
}

slew_status slew_model_freqresp(const slew_model *m, slew_output out,
                                const double *w, size_t nw, double complex *H)
{
    if (!m || (int)out < 0 || out >= SLEW_OUT_COUNT || (nw && (!w || !H)))
        return SLEW_ERR_ARG;
    for (size_t k = 0; k < nw; k++)
        if (!isfinite(w[k]))
            return SLEW_ERR_ARG;
    /* first order: the unknowns are the states, y = C x + Du */
    const int first = m->nstates != 2 * m->ndof;
    size_t n = first ? m->nstates : m->ndof, no = SLEW_OUT_COUNT;
    lapack_complex_double *Z = malloc((n * n + n) * sizeof *Z);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    if (!Z || !ipiv) {
        free(Z);
        free(ipiv);
        return SLEW_ERR_NOMEM;
    }
    lapack_complex_double *q = Z + n * n;
    /* lapack_complex_double is double _Complex, laid out as cpx (C11
     * 6.2.5p13: an array of two doubles). */
    cpx *Zc = (cpx *)(void *)Z, *qc = (cpx *)(void *)q;
    const double *cq = m->C + out, *cv = m->C + out + m->ndof * no;
    slew_status st = SLEW_OK;
    for (size_t k = 0; k < nw; k++) {
        double wk = w[k], w2 = wk * wk;
        if (first) {
            for (size_t j = 0; j < n * n; j++)
                Zc[j] = (cpx){0.0 - m->A[j], 0.0};
            for (size_t i = 0; i < n; i++) {
                Zc[i + i * n].im = wk;
                qc[i] = (cpx){m->Bu[i], 0.0};
            }
        } else {
            for (size_t j = 0; j < n * n; j++) {
                Zc[j].re = m->K[j] - w2 * m->M[j];
                Zc[j].im = wk * m->D[j];
            }
            for (size_t i = 0; i < n; i++)
                qc[i] = (cpx){m->B[i], 0.0};
        }
        lapack_int info =
            n <= SMALL_N
                ? small_solve(n, Zc, qc)
                : LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, Z,
                                     (lapack_int)n, ipiv, q, (lapack_int)n);
        if (info != 0) {
            /* info > 0: i w is a pole (an undamped mode, or w = 0 for an
             * open loop with its rigid mode). */
            st = info > 0 ? SLEW_ERR_RANGE : SLEW_ERR_LAPACK;
            break;
        }
        /* y = Du + sum (c_q + i w c_v) Q, or Du + C x */
        double yr = m->Du[out], yi = 0.0;
        for (size_t i = 0; i < n; i++) {
            cpx c = first ? (cpx){cq[i * no], 0.0}
                          : (cpx){cq[i * no], wk * cv[i * no]};
            cpx t = cmul(c, qc[i]);
            yr += t.re;
            yi += t.im;
        }
        if (!isfinite(yr) || !isfinite(yi)) {
            st = SLEW_ERR_RANGE;
            break;
        }
        /* yr + I yi is exact for finite parts (checked above); CMPLX is
         * missing from glibc's complex.h under clang. */
        H[k] = yr + I * yi;
    }
    free(Z);
    free(ipiv);
    return st;
}
