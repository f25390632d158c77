/* Centripetal stiffening of the slewing beam (docs/physics.md §19).
 *
 * In the frame turning with the beam at the rate Omega the centrifugal
 * tension and the in-plane softening add Omega^2 G to the stiffness, with
 * (nondimensional modes phi_i of the model's basis, xi = x/L)
 *
 *   G_ij = int_0^1 p(xi) u_i' u_j' dxi + MU (1 + C) C u_i'(1) u_j'(1)
 *          - int_0^1 u_i u_j dxi - MU P_i P_j,
 *   p = (1 - xi^2)/2 + MU (1 + C),   u_i = phi_i - xi phi_i'(0),
 *   P_i = u_i(1) + C u_i'(1),
 *
 * u_i the mode's deflection from the root tangent (the energy is the same
 * for any reference line through the axis, §19; measuring from the root
 * tangent keeps a nearly rigid first mode of a soft servo from cancelling).
 * In SI (q in sqrt(kg) m, phi_dim = phi / sqrt(rho L)) every factor of
 * rho and L cancels: G per Omega^2 is the same dimensionless matrix.
 *
 * The integrals are composite Gauss-Legendre (GSL's fixed tables): the
 * integrands are products of cos, sin and e^(-beta xi) of the modes up to
 * beta_max with polynomials of degree <= 2, so panels of width
 * h <= SPIN_PANEL_BETA / beta_max with SPIN_GAUSS_POINTS nodes each meet
 * the rule's error bound far below rounding (e^(a t) on a panel, a = beta_max
 * h = 4: a^32 2^33 (16!)^4 / (33 (32!)^3) ~ 1e-24). Measured: the 60-mode
 * block of a 240-mode G, integrated on four times the points, agrees to
 * 7e-15 of sqrt(G_ii G_jj) + 1 (tests/unit/test_spin.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>
#include <gsl/gsl_integration.h>
#include <lapacke.h>

#include "numcheck.h"
#include "slew.h"
#include "models_internal.h"

#define SPIN_GAUSS_POINTS 16
#define SPIN_PANEL_BETA 4.0
/* Quadrature points per BLAS update (bounds the scratch memory). */
#define SPIN_CHUNK_PANELS 32

/* Rows k of the scaled deflections at the nodes of one chunk:
 * Up[k + i np] = sqrt(w_k p(xi_k)) u_i'(xi_k), U[..] = sqrt(w_k) u_i(xi_k). */
static void chunk_rows(const slew_mode *md, size_t nf, const double *xi,
                       const double *wt, size_t np, double tension,
                       double *Up, double *U)
{
    for (size_t i = 0; i < nf; i++) {
        double g = md[i].slope0;
        for (size_t k = 0; k < np; k++) {
            double d[4], x = xi[k];
            slew_mode_eval(&md[i], x, d);
            double p = 0.5 * (1.0 - x) * (1.0 + x) + tension;
            Up[k + i * np] = sqrt(wt[k] * p) * (d[1] - g);
            U[k + i * np] = sqrt(wt[k]) * (d[0] - x * g);
        }
    }
}

/* The nf x nf block of G for the modes md[0..nf-1] into Gf (upper
 * triangle and lower). */
static slew_status flexible_block(const slew_mode *md, size_t nf,
                                  const slew_bc *bc, double *Gf)
{
    const double MU = bc->tip_mass, C = bc->tip_offset;
    const double tension = MU * (1.0 + C); /* the payload's, per Omega^2 */
    double beta_max = md[nf - 1].beta;
    size_t panels = 1 + (size_t)(beta_max / SPIN_PANEL_BETA);
    size_t chunk = SPIN_CHUNK_PANELS * SPIN_GAUSS_POINTS;
    if (chunk < nf)
        chunk = nf; /* xi and wt hold the tip values at the end */
    gsl_integration_glfixed_table *gl =
        gsl_integration_glfixed_table_alloc(SPIN_GAUSS_POINTS);
    double *xi = malloc(chunk * sizeof *xi);
    double *wt = malloc(chunk * sizeof *wt);
    double *Up = malloc(chunk * nf * sizeof *Up);
    double *U = malloc(chunk * nf * sizeof *U);
    slew_status st = SLEW_ERR_NOMEM;
    if (!gl || !xi || !wt || !Up || !U)
        goto done;
    memset(Gf, 0, nf * nf * sizeof *Gf);
    for (size_t p0 = 0; p0 < panels; p0 += SPIN_CHUNK_PANELS) {
        size_t np = 0;
        for (size_t p = p0; p < panels && p < p0 + SPIN_CHUNK_PANELS; p++) {
            double a = (double)p / (double)panels;
            double b = (double)(p + 1) / (double)panels;
            for (size_t k = 0; k < SPIN_GAUSS_POINTS; k++, np++)
                gsl_integration_glfixed_point(a, b, k, &xi[np], &wt[np], gl);
        }
        chunk_rows(md, nf, xi, wt, np, tension, Up, U);
        /* Gf += Up^T Up - U^T U (upper triangle) */
        cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, (int)nf, (int)np,
                    1.0, Up, (int)np, 1.0, Gf, (int)nf);
        cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, (int)nf, (int)np,
                    -1.0, U, (int)np, 1.0, Gf, (int)nf);
    }
    /* The payload: its tension's end term and its own softening, on the
     * tip slopes s_i = u_i'(1) and the payload's deflections P_i. */
    double *s = xi, *P = wt; /* nf <= chunk values each */
    for (size_t i = 0; i < nf; i++) {
        double d[4];
        slew_mode_eval(&md[i], 1.0, d);
        s[i] = d[1] - md[i].slope0;
        P[i] = d[0] - md[i].slope0 + C * s[i];
    }
    for (size_t j = 0; j < nf; j++)
        for (size_t i = 0; i <= j; i++)
            Gf[i + j * nf] += tension * C * s[i] * s[j] - MU * P[i] * P[j];
    for (size_t j = 0; j < nf; j++)
        for (size_t i = j + 1; i < nf; i++)
            Gf[i + j * nf] = Gf[j + i * nf];
    st = SLEW_OK;
done:
    if (gl)
        gsl_integration_glfixed_table_free(gl);
    free(xi);
    free(wt);
    free(Up);
    free(U);
    return st;
}

slew_status slew_model_spin_stiffness(const slew_model *m, double *G)
{
    if (!m || !G || m->modes < 1)
        return SLEW_ERR_ARG;
    slew_bc bc;
    size_t ncompute, skip;
    slew_model_basis_(m->kind, &m->derived, m->modes, &bc, &ncompute, &skip);
    size_t nf = ncompute - skip, n = m->ndof;
    if (nf > n)
        return SLEW_ERR_ARG; /* not a model of slew_model_create */
    size_t q0 = n - nf; /* the shaft and rigid coordinates come first */
    slew_mode *md = malloc(ncompute * sizeof *md);
    double *Gf = malloc((nf ? nf * nf : 1) * sizeof *Gf);
    slew_status st = md && Gf ? SLEW_OK : SLEW_ERR_NOMEM;
    if (st == SLEW_OK)
        st = slew_modes(&bc, ncompute, md);
    if (st == SLEW_OK && nf > 0)
        st = flexible_block(md + skip, nf, &bc, Gf);
    if (st == SLEW_OK && !slew_all_finite_(Gf, nf * nf))
        st = SLEW_ERR_RANGE;
    if (st == SLEW_OK) {
        memset(G, 0, n * n * sizeof *G);
        for (size_t j = 0; j < nf; j++)
            for (size_t i = 0; i < nf; i++)
                G[(q0 + i) + (q0 + j) * n] = Gf[i + j * nf];
    }
    free(md);
    free(Gf);
    return st;
}

slew_status slew_model_spin_state(const slew_model *m, double rate, double *A)
{
    if (!m || !A || !isfinite(rate))
        return SLEW_ERR_ARG;
    size_t n = m->ndof, ns = m->nstates;
    lapack_int ln = (lapack_int)n;
    double *G = malloc(n * n * sizeof *G), *Ms = malloc(n * n * sizeof *Ms);
    double *scale = malloc(n * sizeof *scale);
    slew_status st = G && Ms && scale ? SLEW_OK : SLEW_ERR_NOMEM;
    if (st == SLEW_OK)
        st = slew_model_spin_stiffness(m, G);
    if (st == SLEW_OK) {
        /* M^-1 rate^2 G = S (S M S)^-1 S rate^2 G, M scaled to a unit
         * diagonal as when the model was built (docs/physics.md §10) */
        for (size_t i = 0; i < n; i++)
            scale[i] = 1.0 / sqrt(m->M[i + i * n]);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                Ms[i + j * n] = scale[i] * m->M[i + j * n] * scale[j];
                G[i + j * n] *= rate * rate * scale[i];
            }
        if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', ln, ln, Ms, ln, G, ln) != 0)
            st = SLEW_ERR_LAPACK; /* M was factored when m was built */
    }
    if (st == SLEW_OK) {
        memcpy(A, m->A, ns * ns * sizeof *A);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                A[(n + i) + j * ns] -= scale[i] * G[i + j * n];
        if (!slew_all_finite_(A, ns * ns))
            st = SLEW_ERR_RANGE;
    }
    free(G);
    free(Ms);
    free(scale);
    return st;
}
