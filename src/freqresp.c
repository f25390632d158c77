/* Frequency responses of truncated models, from the second-order form:
 * (K - w^2 M + i w D) Q = B, y = c_q Q + c_v i w Q + Du, which equals
 * C (i w I - A)^-1 Bu + Du without forming M^-1 and with a system half the
 * size. One complex LU (zgesv) per frequency, in buffers allocated once per
 * call. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

#include "slew.h"

slew_status slew_model_freqresp(const slew_model *m, slew_output out,
                                const double *w, size_t nw, double complex *H)
{
    if (!m || (int)out < 0 || out >= SLEW_OUT_COUNT || (nw && (!w || !H)))
        return SLEW_ERR_ARG;
    for (size_t k = 0; k < nw; k++)
        if (!isfinite(w[k]))
            return SLEW_ERR_ARG;
    size_t n = m->ndof, no = SLEW_OUT_COUNT;
    lapack_complex_double *Z = malloc((n * n + n) * sizeof *Z);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    if (!Z || !ipiv) {
        free(Z);
        free(ipiv);
        return SLEW_ERR_NOMEM;
    }
    lapack_complex_double *q = Z + n * n;
    const double *cq = m->C + out, *cv = m->C + out + n * no;
    slew_status st = SLEW_OK;
    for (size_t k = 0; k < nw; k++) {
        double wk = w[k], w2 = wk * wk;
        for (size_t j = 0; j < n * n; j++)
            Z[j] = (m->K[j] - w2 * m->M[j]) + I * (wk * m->D[j]);
        for (size_t i = 0; i < n; i++)
            q[i] = m->B[i];
        lapack_int info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n,
                                             1, Z, (lapack_int)n, ipiv, q,
                                             (lapack_int)n);
        if (info != 0) {
            /* info > 0: i w is a pole (an undamped mode, or w = 0 for an
             * open loop with its rigid mode). */
            st = info > 0 ? SLEW_ERR_RANGE : SLEW_ERR_LAPACK;
            break;
        }
        double complex y = m->Du[out];
        for (size_t i = 0; i < n; i++)
            y += (cq[i * no] + I * wk * cv[i * no]) * q[i];
        if (!isfinite(creal(y)) || !isfinite(cimag(y))) {
            st = SLEW_ERR_RANGE;
            break;
        }
        H[k] = y;
    }
    free(Z);
    free(ipiv);
    return st;
}
