/* Time simulation: exact discretization of the state-space model with a
 * third-order (cubic Hermite) hold of the reference profile, stepped in
 * real modal coordinates when that is well conditioned.
 *
 * Discretization. On one step of length h, with s = (t - t_k)/h in [0, 1],
 * the input is held as the cubic p(s) that matches the profile's value and
 * rate at both ends (u0, m0 = h u'(t_k+), u1, m1 = h u'(t_k+1 -)). The
 * cubic is the output of the integrator chain v0' = v1, v1' = v2,
 * v2' = v3, v3' = 0 with v_j(0) = p^(j)(0), so x(t_k+1) is exactly
 * (up to the matrix exponential's rounding) the top block row of
 *
 *     expm( [ A h  Bu h  0  0  0 ]
 *           [ 0    0     1  0  0 ]
 *           [ 0    0     0  1  0 ]
 *           [ 0    0     0  0  1 ]
 *           [ 0    0     0  0  0 ] )  =  [ Phi  E0 E1 E2 E3 ; ... ]
 *
 * applied to [x_k; p(0); p'(0); p''(0); p'''(0)]. Eliminating p's
 * derivatives in favour of the Hermite data gives four input vectors
 * (see hermite_vectors). A step input is reproduced exactly, a ramp too,
 * and a smooth profile to within dt^4 max|u''''| / 384 in the input.
 *
 * Stepping. Phi = exp(A dt) shares A's eigenvectors. With the real modal
 * matrix T (columns Re v, Im v of each complex pair, real eigenvectors in
 * pairs) T^-1 Phi T is block-diagonal with 2x2 blocks, so a step costs
 * O(n) instead of O(n^2); the outputs C T z cost 6 n either way. When T is
 * ill-conditioned (repeated poles, a rigid-body Jordan block) the dense
 * form is stepped instead. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "numcheck.h"
#include "sim_internal.h"
#include "slew.h"

/* SLICOT MB05OD (Fortran): exp(A delta) by diagonal Pade with scaling and
 * squaring, with an accuracy estimate. The trailing size_t is gfortran's
 * hidden length of the CHARACTER argument BALANC. */
extern void mb05od_(const char *balanc, const int *n, const int *ndiag,
                    const double *delta, double *a, const int *lda,
                    int *mdig, int *idig, int *iwork, double *dwork,
                    const int *ldwork, int *iwarn, int *info,
                    size_t balanc_len);

/* BLAS dgemm (Fortran), for the setup-time products T^-1 Phi T. */
extern void dgemm_(const char *transa, const char *transb, const int *m,
                   const int *n, const int *k, const double *alpha,
                   const double *a, const int *lda, const double *b,
                   const int *ldb, const double *beta, double *c,
                   const int *ldc, size_t la, size_t lb);

#define NOUT SLEW_OUT_COUNT
/* Largest state dimension accepted (the augmented exponential is dense). */
#define SIM_MAX_STATES 4000
/* A breakpoint within this fraction of dt of a sample is moved onto it. */
#define SNAP_FRAC 1e-9

/* One discretized step: x+ = Phi x + E[0] u0 + E[1] m0 + E[2] u1 +
 * E[3] m1 (Phi dense n x n, E 4 vectors of n). */
typedef struct {
    double h;
    double *Phi;
    double *E;
} step_map;

/* An interval [k, k+1] split at the breakpoints bp[first .. first+nbp-1]
 * into nbp + 1 substeps with their own maps. */
typedef struct {
    size_t k, first, nbp;
    step_map *maps;
} split_step;

struct slew_sim {
    size_t n;
    int modal;
    double dt;
    slew_profile prof;
    /* The input: sum_c ca[c] prof(t - ct[c]) (one copy at 0 unless
     * shaped). Its breakpoints (each copy's start and end) either fall
     * between samples (bp[], splitting their intervals) or onto one
     * (snap_k[], at the exact times snap_t[]), both ascending. */
    size_t ncopies;
    double *ct, *ca;
    size_t nbp, nsplit, nsnap;
    double *bp;
    split_step *split;
    size_t *snap_k;
    double *snap_t;
    size_t k;       /* next sample index */
    size_t k_const; /* intervals from here on have a constant input */
    double u_const; /* ... equal to this */
    double *x;      /* current state, working coordinates */
    double *xn;     /* scratch */
    double *xp;     /* scratch, physical coordinates */
    double *P;      /* modal: 4 per 2x2 block (col-major); dense: n x n */
    double *E;      /* 4 input vectors, working coordinates */
    double *Ec;     /* E[0] + E[2]: constant input */
    double *Cw;     /* C in working coordinates, NOUT x n column-major */
    double Du[NOUT];
    double *T, *Tinv; /* modal only: x = T z */
    double *x0;       /* initial state, physical */
    /* Constant-input phase: stepping the deviation from the exact
     * equilibrium x* keeps the final value exact; stepping x itself would
     * converge to the discrete fixed point (I - Phi)^-1 Ec u, which rounding
     * in Phi = I + O(dt) moves by ~eps / (w_min dt). */
    int has_eq, shifted;
    /* The profile at sample ck (not a breakpoint, so both one-sided limits
     * agree), saved by the step that ended there: one evaluation per step
     * instead of three. */
    size_t ck;
    double cu, cdu;
    double *xs_w, *xs_p; /* x* in working and physical coordinates */
    double ys[NOUT];     /* C x* + Du u */
    slew_sim_info info;
};

/* ---------------------------------------------------------------------- */
/* Setup                                                                   */
/* ---------------------------------------------------------------------- */

static void matmul(const char *ta, int m, int n, int k, const double *a,
                   int lda, const double *b, int ldb, double *c)
{
    const double one = 1.0, zero = 0.0;
    dgemm_(ta, "N", &m, &n, &k, &one, a, &lda, b, &ldb, &zero, c, &m, 1, 1);
}

/* The augmented exponential above for x' = A x + Bu u (+ Bc, one more
 * column), then the Hermite combinations (sim_internal.h). */
slew_status slew_discretize_hermite_(size_t n, const double *A,
                                     const double *Bu, const double *Bc,
                                     double h, double *Phi, double *E,
                                     double *Ec, int *digits)
{
    const size_t N = n + 4 + (Bc ? 1 : 0);
    double *Z = calloc(N * N, sizeof *Z);
    int ndiag = 9, ni = (int)N, ldwork = ni * (2 * ni + ndiag + 1) + ndiag;
    double *work = malloc((size_t)ldwork * sizeof *work);
    int *iwork = malloc(N * sizeof *iwork);
    if (!Z || !work || !iwork) {
        free(Z);
        free(work);
        free(iwork);
        return SLEW_ERR_NOMEM;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            Z[i + j * N] = A[i + j * n] * h;
    for (size_t i = 0; i < n; i++) {
        Z[i + n * N] = Bu[i] * h;
        if (Bc) /* a constant input, the last column: its integral */
            Z[i + (N - 1) * N] = Bc[i] * h;
    }
    for (size_t j = 1; j < 4; j++)
        Z[(n + j - 1) + (n + j) * N] = 1.0;
    /* Balancing (diagonal scaling) matters: in x = [q; q'] the block
     * -M^-1 K holds w^2 while the spectral radius is w, so the unbalanced
     * norm overstates the squaring needed and MB05OD's accuracy estimate
     * drops to nothing; scaled, both come right. */
    double delta = 1.0;
    int mdig = 0, idig = 0, iwarn = 0, info = 0;
    mb05od_("S", &ni, &ndiag, &delta, Z, &ni, &mdig, &idig, iwork, work,
            &ldwork, &iwarn, &info, 1);
    free(work);
    free(iwork);
    if (info != 0) {
        free(Z);
        return (info == 1 || info == 3) ? SLEW_ERR_RANGE : SLEW_ERR_NOCONV;
    }
    for (size_t j = 0; j < n; j++)
        memcpy(Phi + j * n, Z + j * N, n * sizeof(double));
    const double *E0 = Z + n * N, *E1 = Z + (n + 1) * N,
                 *E2 = Z + (n + 2) * N, *E3 = Z + (n + 3) * N;
    /* p(s) = u0 + m0 s + c2 s^2 + c3 s^3 with c2 = 3(u1-u0) - 2 m0 - m1,
     * c3 = 2(u0-u1) + m0 + m1; p''(0) = 2 c2, p'''(0) = 6 c3. */
    for (size_t i = 0; i < n; i++) {
        E[i] = E0[i] - 6.0 * E2[i] + 12.0 * E3[i];
        E[n + i] = E1[i] - 4.0 * E2[i] + 6.0 * E3[i];
        E[2 * n + i] = 6.0 * E2[i] - 12.0 * E3[i];
        E[3 * n + i] = -2.0 * E2[i] + 6.0 * E3[i];
        if (Bc)
            Ec[i] = Z[i + (N - 1) * N];
    }
    if (digits)
        *digits = mdig;
    int finite = 1;
    for (size_t i = 0; i < n * n && finite; i++)
        finite = isfinite(Phi[i]);
    for (size_t i = 0; i < 4 * n && finite; i++)
        finite = isfinite(E[i]);
    for (size_t i = 0; Bc && i < n && finite; i++)
        finite = isfinite(Ec[i]);
    free(Z);
    return finite ? SLEW_OK : SLEW_ERR_RANGE;
}

/* Fills map (already allocated) for step length h. */
static slew_status discretize(const slew_model *m, double h, step_map *map,
                              int *digits)
{
    map->h = h;
    return slew_discretize_hermite_(m->nstates, m->A, m->Bu, NULL, h,
                                    map->Phi, map->E, NULL, digits);
}

static slew_status map_alloc(step_map *map, size_t n)
{
    map->Phi = malloc(n * n * sizeof(double));
    map->E = malloc(4 * n * sizeof(double));
    return (map->Phi && map->E) ? SLEW_OK : SLEW_ERR_NOMEM;
}

static void map_free(step_map *map)
{
    free(map->Phi);
    free(map->E);
    map->Phi = map->E = NULL;
}

/* Eigenvalues of A into wr, wi and the real modal matrix into T (n x n);
 * blk[b] = 1 for a complex pair in columns 2b, 2b+1 (Re v, Im v), 0 for two
 * real eigenvectors. Returns the eigen-frequencies in info. */
static slew_status modal_basis(const slew_model *m, double *T, int *pair,
                               slew_sim_info *info)
{
    const size_t n = m->nstates;
    double *Ac = malloc(n * n * sizeof *Ac);
    double *VR = malloc(n * n * sizeof *VR);
    double *wr = malloc(n * sizeof *wr), *wi = malloc(n * sizeof *wi);
    slew_status st = SLEW_OK;
    if (!Ac || !VR || !wr || !wi) {
        st = SLEW_ERR_NOMEM;
        goto done;
    }
    memcpy(Ac, m->A, n * n * sizeof *Ac);
    lapack_int rc = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)n,
                                  Ac, (lapack_int)n, wr, wi, NULL, 1, VR,
                                  (lapack_int)n);
    if (rc != 0) {
        st = SLEW_ERR_LAPACK;
        goto done;
    }
    double wmax = 0, wosc = 0;
    for (size_t i = 0; i < n; i++) {
        double w = hypot(wr[i], wi[i]);
        if (w > wmax)
            wmax = w;
        if (fabs(wi[i]) > wosc)
            wosc = fabs(wi[i]);
    }
    double wmin = INFINITY;
    for (size_t i = 0; i < n; i++) {
        double w = hypot(wr[i], wi[i]);
        if (w > 1e-12 * wmax && w < wmin)
            wmin = w;
    }
    info->w_max = wmax;
    info->w_min = isfinite(wmin) ? wmin : 0.0;
    info->nyquist_ratio = wosc; /* scaled by dt / pi by the caller */
    /* Complex pairs first (as they come), real eigenvectors paired after. */
    size_t col = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
        if (wi[i] > 0 && i + 1 < n) {
            memcpy(T + col * n, VR + i * n, n * sizeof *T);
            memcpy(T + (col + 1) * n, VR + (i + 1) * n, n * sizeof *T);
            pair[b++] = 1;
            col += 2;
            i++;
        }
    }
    size_t nreal = 0;
    for (size_t i = 0; i < n; i++) {
        if (wi[i] == 0) {
            memcpy(T + col * n, VR + i * n, n * sizeof *T);
            col++;
            if (++nreal % 2 == 0)
                pair[b++] = 0;
        }
    }
    if (col != n || nreal % 2 != 0)
        st = SLEW_ERR_ILLCOND; /* an odd count of real poles (odd n, e.g.
                                  the current state of La > 0): no 2x2
                                  blocks, the dense form steps it */
done:
    free(Ac);
    free(VR);
    free(wr);
    free(wi);
    return st;
}

/* Tries the modal form for the main step map. On success fills s->P
 * (block parameters), s->T, s->Tinv and returns SLEW_OK; SLEW_ERR_ILLCOND
 * if the basis is too poorly conditioned. */
static slew_status setup_modal(slew_sim *s, const slew_model *m,
                               const step_map *map)
{
    const size_t n = s->n, nb = n / 2;
    double *T = malloc(n * n * sizeof *T);
    double *LU = malloc(n * n * sizeof *LU);
    double *W = malloc(n * n * sizeof *W);
    double *PT = malloc(n * n * sizeof *PT);
    int *pair = malloc((nb + 1) * sizeof *pair);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    slew_status st = SLEW_OK;
    if (!T || !LU || !W || !PT || !pair || !ipiv) {
        st = SLEW_ERR_NOMEM;
        goto done;
    }
    st = modal_basis(m, T, pair, &s->info);
    if (st != SLEW_OK)
        goto done;
    /* Condition of T with its rows equilibrated: the states q and q' differ
     * in scale by the frequencies, which says nothing about how well the
     * modes are separated. T^-1 = (R T)^-1 R with R = diag(1 / row max). */
    double *rs = malloc(n * sizeof *rs);
    if (!rs) {
        st = SLEW_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        double mx = 0;
        for (size_t j = 0; j < n; j++)
            mx = fmax(mx, fabs(T[i + j * n]));
        rs[i] = mx > 0 ? 1.0 / mx : 1.0;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            LU[i + j * n] = T[i + j * n] * rs[i];
    double rcond;
    int rc = slew_lu_rcond_(LU, n, ipiv, &rcond);
    s->info.rcond_modal = rc == 0 ? rcond : 0.0;
    if (rc != 0 || !(rcond >= SLEW_SIM_RCOND_MODAL)) {
        free(rs);
        st = SLEW_ERR_ILLCOND;
        goto done;
    }
    if (LAPACKE_dgetri(LAPACK_COL_MAJOR, (lapack_int)n, LU, (lapack_int)n,
                       ipiv) != 0) {
        free(rs);
        st = SLEW_ERR_ILLCOND;
        goto done;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            LU[i + j * n] *= rs[j];
    free(rs);
    /* LU now holds T^-1. W = T^-1 Phi T. */
    matmul("N", (int)n, (int)n, (int)n, map->Phi, (int)n, T, (int)n, PT);
    matmul("N", (int)n, (int)n, (int)n, LU, (int)n, PT, (int)n, W);
    /* W is block-diagonal in exact arithmetic; what is off the blocks is
     * rounding of order eps |Phi| / rcond. Anything larger means the basis
     * is not what it claims to be. */
    double wn = 0, off = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double v = fabs(W[i + j * n]);
            if (i / 2 == j / 2)
                wn = fmax(wn, v);
            else
                off = fmax(off, v);
        }
    if (!(off <= 1e3 * DBL_EPSILON / rcond * fmax(wn, 1.0))) {
        st = SLEW_ERR_ILLCOND;
        goto done;
    }
    for (size_t b = 0; b < nb; b++) {
        size_t i = 2 * b;
        double *p = s->P + 4 * b;
        p[0] = W[i + i * n];
        p[1] = W[(i + 1) + i * n];
        p[2] = W[i + (i + 1) * n];
        p[3] = W[(i + 1) + (i + 1) * n];
    }
    /* Inputs and outputs in modal coordinates. */
    matmul("N", (int)n, 4, (int)n, LU, (int)n, map->E, (int)n, s->E);
    matmul("N", NOUT, (int)n, (int)n, m->C, NOUT, T, (int)n, s->Cw);
    memcpy(s->T, T, n * n * sizeof *T);
    memcpy(s->Tinv, LU, n * n * sizeof *LU);
done:
    free(T);
    free(LU);
    free(W);
    free(PT);
    free(pair);
    free(ipiv);
    return st;
}

static int model_ok(const slew_model *m)
{
    /* x = [q; q'], plus the armature current when La > 0 */
    if (!m || !m->A || !m->Bu || !m->C || !m->Du || m->nstates == 0 ||
        (m->nstates != 2 * m->ndof && m->nstates != 2 * m->ndof + 1) ||
        m->nstates > SIM_MAX_STATES)
        return 0;
    size_t n = m->nstates;
    return slew_all_finite_(m->A, n * n) && slew_all_finite_(m->Bu, n) &&
           slew_all_finite_(m->C, NOUT * n) && slew_all_finite_(m->Du, NOUT);
}

/* y = X x for an n x n column-major X, or y = x when X is NULL (dense
 * form: the working state is the physical one). */
static void change_basis(const double *X, size_t n, const double *x, double *y)
{
    if (!X) {
        memcpy(y, x, n * sizeof *y);
        return;
    }
    for (size_t i = 0; i < n; i++)
        y[i] = 0;
    for (size_t j = 0; j < n; j++) {
        const double v = x[j], *c = X + j * n;
        for (size_t i = 0; i < n; i++)
            y[i] += c[i] * v;
    }
}

static void to_working(slew_sim *s, const double *xphys, double *xw)
{
    change_basis(s->modal ? s->Tinv : NULL, s->n, xphys, xw);
}

static void to_physical(const slew_sim *s, const double *xw, double *xphys)
{
    change_basis(s->modal ? s->T : NULL, s->n, xw, xphys);
}

slew_status slew_sim_reset(slew_sim *s, const double *x0)
{
    if (!s)
        return SLEW_ERR_ARG;
    if (x0) {
        for (size_t i = 0; i < s->n; i++)
            if (!isfinite(x0[i]))
                return SLEW_ERR_ARG;
        memcpy(s->x0, x0, s->n * sizeof *x0);
    } else {
        memset(s->x0, 0, s->n * sizeof *s->x0);
    }
    to_working(s, s->x0, s->x);
    s->k = 0;
    s->shifted = 0;
    s->ck = SIZE_MAX;
    return SLEW_OK;
}

void slew_sim_rewind(slew_sim *s)
{
    if (!s)
        return;
    to_working(s, s->x0, s->x);
    s->k = 0;
    s->shifted = 0;
    s->ck = SIZE_MAX;
}

void slew_sim_free(slew_sim **sp)
{
    if (!sp || !*sp)
        return;
    slew_sim *s = *sp;
    free(s->x);
    free(s->xn);
    free(s->xp);
    free(s->P);
    free(s->E);
    free(s->Ec);
    free(s->Cw);
    free(s->T);
    free(s->Tinv);
    free(s->x0);
    free(s->xs_w);
    free(s->xs_p);
    for (size_t j = 0; j < s->nsplit; j++) {
        for (size_t i = 0; s->split[j].maps && i <= s->split[j].nbp; i++)
            map_free(&s->split[j].maps[i]);
        free(s->split[j].maps);
    }
    free(s->split);
    free(s->bp);
    free(s->snap_k);
    free(s->snap_t);
    free(s->ct);
    free(s->ca);
    free(s);
    *sp = NULL;
}

/* The shaped input (sum of the copies) at t, one-sided as
 * slew_profile_eval. */
static void input_eval(const slew_sim *s, double t, int side, double d[4])
{
    d[0] = d[1] = d[2] = d[3] = 0.0;
    const double T = s->prof.duration;
    for (size_t c = 0; c < s->ncopies; c++) {
        double dc[4], tau = t - s->ct[c];
        /* a breakpoint t = ct + T (or ct) comes back from the subtraction
         * within rounding: put it exactly on the copy's end (start), so
         * that the one-sided limit is the one asked for */
        const double ulp = 4 * DBL_EPSILON * (fabs(t) + fabs(T));
        if (fabs(tau - T) <= ulp)
            tau = T;
        else if (fabs(tau) <= ulp)
            tau = 0;
        slew_profile_eval(&s->prof, tau, side, dc);
        for (int j = 0; j < 4; j++)
            d[j] += s->ca[c] * dc[j];
    }
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Index of a snapped breakpoint at sample k, or SIZE_MAX. */
static size_t snap_at(const slew_sim *s, size_t k)
{
    size_t lo = 0, hi = s->nsnap;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->snap_k[mid] < k)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < s->nsnap && s->snap_k[lo] == k ? lo : SIZE_MAX;
}

/* The split of interval [k, k+1], or NULL. */
static const split_step *split_at(const slew_sim *s, size_t k)
{
    size_t lo = 0, hi = s->nsplit;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->split[mid].k < k)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < s->nsplit && s->split[lo].k == k ? &s->split[lo] : NULL;
}

/* Distinct values of the sorted t[0..n-1]. */
static size_t nt_unique(const double *t, size_t n)
{
    size_t u = 0;
    for (size_t i = 0; i < n; i++)
        u += i == 0 || t[i] != t[i - 1];
    return u;
}

/* Where the breakpoints (each copy's start after t = 0 and its end) fall
 * relative to the samples, and from which sample on the input is
 * constant. Fills bp, snap_k, snap_t, split[].k/first/nbp. */
static slew_status place_breakpoints(slew_sim *s)
{
    const slew_profile *p = &s->prof;
    const int ends = p->kind != SLEW_PROFILE_STEP &&
                     p->kind != SLEW_PROFILE_FREE &&
                     p->kind != SLEW_PROFILE_SINE;
    s->info.breakpoint = SIZE_MAX;
    double total = 0;
    for (size_t c = 0; c < s->ncopies; c++)
        total += s->ca[c];
    s->u_const = p->kind == SLEW_PROFILE_FREE ? 0.0 : p->angle * total;
    size_t cap = 2 * s->ncopies, nt = 0;
    double *t = malloc(cap * sizeof *t);
    s->bp = malloc(cap * sizeof *s->bp);
    s->snap_k = malloc(cap * sizeof *s->snap_k);
    s->snap_t = malloc(cap * sizeof *s->snap_t);
    s->split = calloc(cap, sizeof *s->split);
    if (!t || !s->bp || !s->snap_k || !s->snap_t || !s->split) {
        free(t);
        return SLEW_ERR_NOMEM;
    }
    for (size_t c = 0; c < s->ncopies; c++) {
        if (s->ct[c] > 0)
            t[nt++] = s->ct[c];
        if (ends)
            t[nt++] = s->ct[c] + p->duration;
    }
    qsort(t, nt, sizeof *t, cmp_double);
    double last = 0;
    size_t used = 0;
    for (size_t i = 0; i < nt; i++) {
        if (i > 0 && t[i] == t[i - 1])
            continue;
        const double r = t[i] / s->dt, kr = nearbyint(r);
        if (r >= 4.0 / DBL_EPSILON)
            continue; /* beyond any run that can be produced */
        last = t[i];
        used++;
        if (kr >= 1 && fabs(r - kr) <= SNAP_FRAC) {
            s->snap_k[s->nsnap] = (size_t)kr;
            s->snap_t[s->nsnap++] = t[i];
            continue;
        }
        const size_t k = (size_t)floor(r);
        if (s->nsplit == 0 || s->split[s->nsplit - 1].k != k)
            s->split[s->nsplit++] = (split_step){k, s->nbp, 0, NULL};
        s->split[s->nsplit - 1].nbp++;
        s->bp[s->nbp++] = t[i];
    }
    const size_t unique = nt_unique(t, nt);
    free(t);
    if (s->nsplit > 0)
        s->info.breakpoint = s->split[0].k;
    /* the input is constant from the sample after the last breakpoint on
     * (a sine never is; a copy's end beyond any run neither) */
    if (p->kind == SLEW_PROFILE_SINE || used < unique)
        s->k_const = SIZE_MAX;
    else if (nt == 0)
        s->k_const = 0;
    else if (s->nsnap > 0 && s->snap_t[s->nsnap - 1] == last)
        s->k_const = s->snap_k[s->nsnap - 1];
    else
        s->k_const = s->split[s->nsplit - 1].k + 1;
    return SLEW_OK;
}

slew_status slew_sim_create(const slew_model *m, const slew_profile *p,
                            double dt, const double *x0, slew_sim_form form,
                            slew_sim **out)
{
    const double zero = 0.0, one = 1.0;
    return slew_sim_create_shaped(m, p, &zero, &one, 1, dt, x0, form, out);
}

slew_status slew_sim_create_shaped(const slew_model *m, const slew_profile *p,
                                   const double *shift, const double *scale,
                                   size_t ncopies, double dt,
                                   const double *x0, slew_sim_form form,
                                   slew_sim **out)
{
    if (!out)
        return SLEW_ERR_ARG;
    if (!shift || !scale || ncopies == 0 || ncopies > SLEW_SIM_MAX_COPIES)
        return SLEW_ERR_ARG;
    for (size_t c = 0; c < ncopies; c++)
        if (!(shift[c] >= (c ? shift[c - 1] : 0.0)) || !isfinite(shift[c]) ||
            !isfinite(scale[c]))
            return SLEW_ERR_ARG;
    *out = NULL;
    if (p && slew_profile_check(p) == SLEW_ERR_RANGE)
        return SLEW_ERR_RANGE;
    if (!model_ok(m) || slew_profile_check(p) != SLEW_OK ||
        !(dt > 0 && isfinite(dt)) ||
        (form != SLEW_SIM_AUTO && form != SLEW_SIM_DENSE &&
         form != SLEW_SIM_MODAL))
        return SLEW_ERR_ARG;
    const size_t n = m->nstates;
    slew_sim *s = calloc(1, sizeof *s);
    if (!s)
        return SLEW_ERR_NOMEM;
    s->n = n;
    s->dt = dt;
    s->prof = *p;
    s->ncopies = ncopies;
    s->ct = malloc(ncopies * sizeof *s->ct);
    s->ca = malloc(ncopies * sizeof *s->ca);
    if (!s->ct || !s->ca) {
        free(s->ct);
        free(s->ca);
        free(s);
        return SLEW_ERR_NOMEM;
    }
    memcpy(s->ct, shift, ncopies * sizeof *shift);
    memcpy(s->ca, scale, ncopies * sizeof *scale);
    s->x = malloc(n * sizeof(double));
    s->xn = malloc(n * sizeof(double));
    s->xp = malloc(n * sizeof(double));
    s->x0 = malloc(n * sizeof(double));
    s->P = malloc(n * n * sizeof(double));
    s->E = malloc(4 * n * sizeof(double));
    s->Ec = malloc(n * sizeof(double));
    s->Cw = malloc(NOUT * n * sizeof(double));
    s->T = malloc(n * n * sizeof(double));
    s->Tinv = malloc(n * n * sizeof(double));
    step_map map = {0};
    slew_status st = SLEW_OK;
    if (!s->x || !s->xn || !s->xp || !s->x0 || !s->P || !s->E || !s->Ec ||
        !s->Cw || !s->T || !s->Tinv || map_alloc(&map, n) != SLEW_OK) {
        st = SLEW_ERR_NOMEM;
        goto fail;
    }
    memcpy(s->Du, m->Du, sizeof s->Du);
    st = discretize(m, dt, &map, &s->info.expm_digits);
    if (st != SLEW_OK)
        goto fail;
    s->modal = 0;
    if (form != SLEW_SIM_DENSE) {
        st = setup_modal(s, m, &map);
        if (st == SLEW_OK)
            s->modal = 1;
        else if (st != SLEW_ERR_ILLCOND || form == SLEW_SIM_MODAL)
            goto fail;
    } else {
        /* Frequencies for the info block even when stepping densely. */
        int *pair = malloc((n / 2 + 1) * sizeof *pair);
        if (!pair) {
            st = SLEW_ERR_NOMEM;
            goto fail;
        }
        st = modal_basis(m, s->T, pair, &s->info);
        free(pair);
        if (st != SLEW_OK && st != SLEW_ERR_ILLCOND)
            goto fail;
    }
    st = SLEW_OK;
    if (!s->modal) {
        s->info.modal = 0;
        memcpy(s->P, map.Phi, n * n * sizeof(double));
        memcpy(s->E, map.E, 4 * n * sizeof(double));
        memcpy(s->Cw, m->C, NOUT * n * sizeof(double));
    }
    s->info.modal = s->modal;
    s->info.nyquist_ratio *= dt / 3.14159265358979323846;
    for (size_t i = 0; i < n; i++)
        s->Ec[i] = s->E[i] + s->E[2 * n + i];
    double ascale = 0;
    for (size_t c = 0; c < ncopies; c++)
        ascale += fabs(scale[c]);
    s->info.hold_error =
        ascale * slew_profile_max_d4(p) * dt * dt * dt * dt / 384.0;
    if (!isfinite(s->info.hold_error)) {
        st = SLEW_ERR_RANGE; /* dt far beyond the profile's time scale */
        goto fail;
    }
    st = place_breakpoints(s);
    if (st != SLEW_OK)
        goto fail;
    for (size_t j = 0; j < s->nsplit; j++) {
        split_step *sp = &s->split[j];
        sp->maps = calloc(sp->nbp + 1, sizeof *sp->maps);
        if (!sp->maps) {
            st = SLEW_ERR_NOMEM;
            goto fail;
        }
        double ta = (double)sp->k * dt;
        for (size_t i = 0; i <= sp->nbp; i++) {
            double tb = i < sp->nbp ? s->bp[sp->first + i]
                                    : (double)(sp->k + 1) * dt;
            if (map_alloc(&sp->maps[i], n) != SLEW_OK) {
                st = SLEW_ERR_NOMEM;
                goto fail;
            }
            st = discretize(m, tb - ta, &sp->maps[i], NULL);
            if (st != SLEW_OK)
                goto fail;
            ta = tb;
        }
    }
    if (s->k_const != SIZE_MAX && s->u_const != 0.0) {
        s->xs_w = malloc(n * sizeof(double));
        s->xs_p = malloc(n * sizeof(double));
        if (!s->xs_w || !s->xs_p) {
            st = SLEW_ERR_NOMEM;
            goto fail;
        }
        st = slew_model_equilibrium(m, s->u_const, s->xs_p);
        if (st == SLEW_OK) {
            s->has_eq = 1;
            to_working(s, s->xs_p, s->xs_w);
            for (size_t o = 0; o < NOUT; o++) {
                double acc = m->Du[o] * s->u_const;
                for (size_t i = 0; i < n; i++)
                    acc += m->C[o + NOUT * i] * s->xs_p[i];
                s->ys[o] = acc;
            }
        } else if (st != SLEW_ERR_ILLCOND) {
            goto fail; /* a rigid-body mode has no equilibrium: step x */
        }
        st = SLEW_OK;
    }
    map_free(&map);
    st = slew_sim_reset(s, x0);
    if (st != SLEW_OK)
        goto fail;
    *out = s;
    return SLEW_OK;
fail:
    map_free(&map);
    slew_sim_free(&s);
    return st;
}

void slew_sim_get_info(const slew_sim *s, slew_sim_info *info)
{
    if (s && info)
        *info = s->info;
}

size_t slew_sim_nstates(const slew_sim *s)
{
    return s ? s->n : 0;
}

/* ---------------------------------------------------------------------- */
/* Stepping (no allocation from here on)                                   */
/* ---------------------------------------------------------------------- */

/* The build's -O2 leaves these short fixed-stride loops scalar; O3's
 * vectorizer packs the outputs and the 2x2 blocks (measured: see the
 * README's benchmark). GCC only; other compilers ignore the pragma. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3")
#endif

/* xn = P x + E w (w: 4 Hermite data) or P x + Ec c (w NULL). */
static void advance(slew_sim *s, const double *w, double c)
{
    const size_t n = s->n;
    double *restrict x = s->x;
    double *restrict xn = s->xn;
    const double *restrict P = s->P;
    const double *restrict E = s->E;
    const double *restrict Ec = s->Ec;
    if (w) {
        for (size_t i = 0; i < n; i++)
            xn[i] = E[i] * w[0] + E[n + i] * w[1] + E[2 * n + i] * w[2] +
                    E[3 * n + i] * w[3];
    } else {
        for (size_t i = 0; i < n; i++)
            xn[i] = Ec[i] * c;
    }
    if (s->modal) {
        for (size_t b = 0; b < n / 2; b++) {
            const double z0 = x[2 * b], z1 = x[2 * b + 1];
            const double *p = P + 4 * b;
            xn[2 * b] += p[0] * z0 + p[2] * z1;
            xn[2 * b + 1] += p[1] * z0 + p[3] * z1;
        }
    } else {
        for (size_t j = 0; j < n; j++) {
            const double v = x[j];
            const double *restrict col = P + j * n;
            for (size_t i = 0; i < n; i++)
                xn[i] += col[i] * v;
        }
    }
    s->x = xn;
    s->xn = x;
}

/* Hermite data for one (sub)step from ta to tb of length h. */
static void hermite(const slew_sim *s, double ta, double tb, double h,
                    double w[4])
{
    double d[4];
    input_eval(s, ta, +1, d);
    w[0] = d[0];
    w[1] = h * d[1];
    input_eval(s, tb, -1, d);
    w[2] = d[0];
    w[3] = h * d[1];
}

static void apply_map(const step_map *map, size_t n, const double *x,
                      const double *w, double *xn)
{
    for (size_t i = 0; i < n; i++)
        xn[i] = map->E[i] * w[0] + map->E[n + i] * w[1] +
                map->E[2 * n + i] * w[2] + map->E[3 * n + i] * w[3];
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            xn[i] += map->Phi[i + j * n] * x[j];
}

/* A step across breakpoints, as substeps in physical coordinates (the
 * left end is a sample that may carry a snapped breakpoint). */
static void advance_split(slew_sim *s, const split_step *sp, double t0)
{
    const size_t n = s->n;
    double w[4], ta = t0;
    to_physical(s, s->x, s->xp);
    for (size_t i = 0; i <= sp->nbp; i++) {
        const double tb = i < sp->nbp ? s->bp[sp->first + i]
                                      : (double)(sp->k + 1) * s->dt;
        hermite(s, ta, tb, sp->maps[i].h, w);
        apply_map(&sp->maps[i], n, s->xp, w, s->xn);
        memcpy(s->xp, s->xn, n * sizeof *s->xp);
        ta = tb;
    }
    to_working(s, s->xp, s->x);
}

/* The common case in one tight loop: modal form, constant input, no state
 * output. Each 2x2 block is read once per step: its contribution to the
 * outputs at this sample, then its update to the next. */
static void run_modal_const(slew_sim *s, size_t nrows, double *t, double *u,
                            double *y)
{
    const size_t nb = s->n / 2;
    const double dt = s->dt, c = s->shifted ? 0.0 : s->u_const;
    double *restrict z = s->x;
    const double *restrict P = s->P;
    const double *restrict Cw = s->Cw;
    const double *restrict Ec = s->Ec;
    double y0[NOUT];
    for (size_t o = 0; o < NOUT; o++)
        y0[o] = s->shifted ? s->ys[o] : s->Du[o] * s->u_const;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = s->k + r;
        if (t)
            t[r] = (double)k * dt;
        if (u)
            u[r] = s->u_const;
        double acc[NOUT];
        for (size_t o = 0; o < NOUT; o++)
            acc[o] = y0[o];
        for (size_t b = 0; b < nb; b++) {
            const double z0 = z[2 * b], z1 = z[2 * b + 1];
            const double *restrict c0 = Cw + NOUT * 2 * b;
            for (size_t o = 0; o < NOUT; o++)
                acc[o] += c0[o] * z0 + c0[NOUT + o] * z1;
            const double *restrict pb = P + 4 * b;
            z[2 * b] = pb[0] * z0 + pb[2] * z1 + Ec[2 * b] * c;
            z[2 * b + 1] = pb[1] * z0 + pb[3] * z1 + Ec[2 * b + 1] * c;
        }
        if (y)
            for (size_t o = 0; o < NOUT; o++)
                y[r * NOUT + o] = acc[o];
    }
    s->k += nrows;
}

slew_status slew_sim_run(slew_sim *s, size_t nrows, double *t, double *u,
                         double *y, double *x)
{
    if (!s)
        return SLEW_ERR_ARG;
    const size_t n = s->n;
    const double dt = s->dt;
    for (size_t r = 0; r < nrows; r++) {
        /* Once in the constant phase (and shifted, when there is an
         * equilibrium), the rest of the rows go through the fast loop. */
        if (s->modal && !x && s->k >= s->k_const && s->k > 0 &&
            (s->shifted || !s->has_eq)) {
            run_modal_const(s, nrows - r, t ? t + r : NULL, u ? u + r : NULL,
                            y ? y + r * NOUT : NULL);
            break;
        }
        const size_t k = s->k;
        const double tk = (double)k * dt;
        /* From sample 1 on, so that sample 0 is exactly C x0 + Du u0. */
        if (k >= s->k_const && k > 0 && s->has_eq && !s->shifted) {
            for (size_t i = 0; i < n; i++)
                s->x[i] -= s->xs_w[i];
            s->shifted = 1;
        }
        /* The input at the sample (right limit: a step at t = 0 shows);
         * a breakpoint snapped onto it is evaluated at its own time. */
        const size_t sk = k < s->k_const ? snap_at(s, k) : SIZE_MAX;
        const double tl = sk != SIZE_MAX ? s->snap_t[sk] : tk;
        double uk;
        if (k >= s->k_const) {
            uk = s->u_const;
        } else if (k == s->ck) {
            uk = s->cu;
        } else {
            double d[4];
            input_eval(s, tl, +1, d);
            uk = d[0];
        }
        if (t)
            t[r] = tk;
        if (u)
            u[r] = uk;
        if (y) {
            double acc[NOUT];
            for (size_t o = 0; o < NOUT; o++)
                acc[o] = s->shifted ? s->ys[o] : s->Du[o] * uk;
            const double *restrict Cw = s->Cw;
            const double *restrict z = s->x;
            for (size_t i = 0; i < n; i++) {
                const double v = z[i];
                for (size_t o = 0; o < NOUT; o++)
                    acc[o] += Cw[o + NOUT * i] * v;
            }
            memcpy(y + r * NOUT, acc, sizeof acc);
        }
        if (x) {
            to_physical(s, s->x, x + r * n);
            if (s->shifted)
                for (size_t i = 0; i < n; i++)
                    x[r * n + i] += s->xs_p[i];
        }
        /* On to sample k + 1. */
        const split_step *sp = k < s->k_const ? split_at(s, k) : NULL;
        if (k >= s->k_const) {
            advance(s, NULL, s->shifted ? 0.0 : s->u_const);
        } else if (sp) {
            advance_split(s, sp, tl);
        } else {
            double w[4], d[4];
            if (k == s->ck) {
                w[0] = s->cu;
                w[1] = dt * s->cdu;
            } else {
                input_eval(s, tl, +1, d);
                w[0] = d[0];
                w[1] = dt * d[1];
            }
            const size_t se = snap_at(s, k + 1);
            const int end = se != SIZE_MAX;
            input_eval(s, end ? s->snap_t[se] : (double)(k + 1) * dt, -1, d);
            w[2] = d[0];
            w[3] = dt * d[1];
            if (!end) {
                s->ck = k + 1;
                s->cu = d[0];
                s->cdu = d[1];
            }
            advance(s, w, 0.0);
        }
        s->k = k + 1;
    }
    /* A state or output that overflowed is an error, never a sample. */
    if (!slew_all_finite_(s->x, n) ||
        (y && !slew_all_finite_(y, nrows * NOUT)) ||
        (x && !slew_all_finite_(x, nrows * n)))
        return SLEW_ERR_RANGE;
    return SLEW_OK;
}
