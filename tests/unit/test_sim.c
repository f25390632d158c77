/* Time simulation against an independent 40-digit reference (ref/sim.json,
 * made by ref/gen_sim.py with exosystem matrix exponentials), plus physical
 * cross-checks: energy conservation and balance on free responses, the
 * periodic steady state of a sinusoid against the frequency response, the
 * final value of a real model, and every error path. */
#include <complex.h>
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "slew.h"
#include "test_util.h"

/* ---------------------------------------------------------------------- */
/* Hand-built models (the struct is public)                                */
/* ---------------------------------------------------------------------- */

/* Outputs in sim.json's models (hub angle .. torque). */
#define REF_NOUT 6

static slew_model *model_alloc(size_t n)
{
    slew_model *m = calloc(1, sizeof *m);
    assert_non_null(m);
    m->kind = SLEW_MODEL_CASE1;
    m->nstates = n;
    m->ndof = n / 2;
    m->modes = n / 2 - 1;
    m->closed_loop = 1;
    m->A = calloc(n * n, sizeof(double));
    m->Bu = calloc(n, sizeof(double));
    m->C = calloc(SLEW_OUT_COUNT * n, sizeof(double));
    m->Du = calloc(SLEW_OUT_COUNT, sizeof(double));
    assert_true(m->A && m->Bu && m->C && m->Du);
    return m;
}

static void model_release(slew_model *m)
{
    if (!m)
        return;
    free(m->A);
    free(m->Bu);
    free(m->C);
    free(m->Du);
    free(m->M);
    free(m->D);
    free(m->K);
    free(m);
}

/* A model from the reference file (matrices given as arrays of rows). */
static slew_model *model_from_ref(const json_t *jm)
{
    size_t n = (size_t)json_integer_value(json_object_get(jm, "nstates"));
    slew_model *m = model_alloc(n);
    const json_t *A = json_object_get(jm, "A"), *C = json_object_get(jm, "C");
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++)
            m->A[i + j * n] =
                ref_num(json_array_get(json_array_get(A, i), j));
        m->Bu[i] = ref_num(json_array_get(json_object_get(jm, "Bu"), i));
    }
    /* sim.json's models have the first REF_NOUT outputs; the others stay
     * zero rows. */
    for (size_t o = 0; o < REF_NOUT; o++) {
        for (size_t j = 0; j < n; j++)
            m->C[o + j * SLEW_OUT_COUNT] =
                ref_num(json_array_get(json_array_get(C, o), j));
        m->Du[o] = ref_num(json_array_get(json_object_get(jm, "Du"), o));
    }
    return m;
}

/* Second-order model M q'' + D q' + K q = B u with A built by LAPACK;
 * outputs: q_0, q_1, rates of q_0 and q_1, and the rest zero. M, D, K are
 * kept for the energy checks. */
static slew_model *model_mdk(size_t nd, const double *M, const double *D,
                             const double *K, const double *B)
{
    const size_t n = 2 * nd;
    slew_model *m = model_alloc(n);
    m->ndof = nd;
    m->M = malloc(nd * nd * sizeof(double));
    m->D = malloc(nd * nd * sizeof(double));
    m->K = malloc(nd * nd * sizeof(double));
    memcpy(m->M, M, nd * nd * sizeof(double));
    memcpy(m->D, D, nd * nd * sizeof(double));
    memcpy(m->K, K, nd * nd * sizeof(double));
    /* [M^-1 K, M^-1 D, M^-1 B] in one solve. */
    double *R = malloc(nd * (2 * nd + 1) * sizeof(double));
    double *LU = malloc(nd * nd * sizeof(double));
    lapack_int *ipiv = malloc(nd * sizeof(lapack_int));
    memcpy(LU, M, nd * nd * sizeof(double));
    memcpy(R, K, nd * nd * sizeof(double));
    memcpy(R + nd * nd, D, nd * nd * sizeof(double));
    memcpy(R + 2 * nd * nd, B, nd * sizeof(double));
    assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nd,
                                   (lapack_int)(2 * nd + 1), LU,
                                   (lapack_int)nd, ipiv, R, (lapack_int)nd),
                     0);
    for (size_t i = 0; i < nd; i++) {
        m->A[i + (nd + i) * n] = 1.0;
        for (size_t j = 0; j < nd; j++) {
            m->A[(nd + i) + j * n] = -R[i + j * nd];
            m->A[(nd + i) + (nd + j) * n] = -R[nd * nd + i + j * nd];
        }
        m->Bu[nd + i] = R[2 * nd * nd + i];
    }
    m->C[0 + 0 * SLEW_OUT_COUNT] = 1.0;
    m->C[1 + 1 * SLEW_OUT_COUNT] = 1.0;
    m->C[2 + nd * SLEW_OUT_COUNT] = 1.0;
    m->C[3 + (nd + 1) * SLEW_OUT_COUNT] = 1.0;
    free(R);
    free(LU);
    free(ipiv);
    return m;
}

/* A 4-dof chain with a coupled mass matrix, frequencies 1..~60 rad/s. */
static const double chainM[16] = {1.2, 0.1, 0.05, 0.02, 0.1, 1.0, 0.0, 0.0,
                                  0.05, 0.0, 1.0, 0.0, 0.02, 0.0, 0.0, 1.0};
static const double chainK[16] = {9.0, -2.0, 0, 0, -2.0, 150.0, 0, 0,
                                  0, 0, 900.0, 0, 0, 0, 0, 3600.0};
static const double chainB[4] = {9.0, 0, 0, 0};

static double energy(const slew_model *m, const double *x)
{
    const size_t nd = m->ndof;
    double e = 0;
    for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < nd; j++)
            e += 0.5 * x[nd + i] * m->M[i + j * nd] * x[nd + j] +
                 0.5 * x[i] * m->K[i + j * nd] * x[j];
    return e;
}

static double dissipation(const slew_model *m, const double *x)
{
    const size_t nd = m->ndof;
    double p = 0;
    for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < nd; j++)
            p += x[nd + i] * m->D[i + j * nd] * x[nd + j];
    return p;
}

/* ---------------------------------------------------------------------- */
/* Against the 40-digit reference                                          */
/* ---------------------------------------------------------------------- */

static void run_case(const json_t *ref, const json_t *c, slew_sim_form form)
{
    const char *mname = json_string_value(json_object_get(c, "model"));
    slew_model *m =
        model_from_ref(json_object_get(json_object_get(ref, "models"), mname));
    const size_t n = m->nstates;
    slew_profile p;
    assert_int_equal(
        slew_profile_parse(json_string_value(json_object_get(c, "profile")),
                           &p.kind),
        SLEW_OK);
    p.angle = ref_num(json_object_get(c, "angle"));
    p.duration = ref_num(json_object_get(c, "duration"));
    double *x0 = NULL;
    const json_t *jx0 = json_object_get(c, "x0");
    if (json_is_array(jx0)) {
        x0 = malloc(n * sizeof *x0);
        for (size_t i = 0; i < n; i++)
            x0[i] = ref_num(json_array_get(jx0, i));
    }
    const double dt = ref_num(json_object_get(c, "dt"));
    const json_t *ks = json_object_get(c, "k"), *rows =
                                                    json_object_get(c, "rows");
    const size_t nk = json_array_size(ks);
    const size_t kmax =
        (size_t)json_integer_value(json_array_get(ks, nk - 1));
    slew_sim *s = NULL;
    assert_int_equal(slew_sim_create(m, &p, dt, x0, form, &s), SLEW_OK);
    const size_t nr = kmax + 1;
    double *t = malloc(nr * sizeof *t), *u = malloc(nr * sizeof *u);
    double *y = malloc(nr * SLEW_OUT_COUNT * sizeof *y);
    double *x = malloc(nr * n * sizeof *x);
    assert_int_equal(slew_sim_run(s, nr, t, u, y, x), SLEW_OK);
    /* Scale of each output over the reference samples, for an absolute
     * floor where the response crosses zero. */
    double scale[SLEW_OUT_COUNT] = {0}, xscale = 0;
    for (size_t r = 0; r < nk; r++) {
        const json_t *row = json_array_get(rows, r);
        for (size_t o = 0; o < REF_NOUT; o++)
            scale[o] = fmax(scale[o], fabs(ref_num(json_array_get(
                                          json_object_get(row, "y"), o))));
        for (size_t i = 0; i < n; i++)
            xscale = fmax(xscale, fabs(ref_num(json_array_get(
                                      json_object_get(row, "x"), i))));
    }
    for (size_t r = 0; r < nk; r++) {
        const size_t k = (size_t)json_integer_value(json_array_get(ks, r));
        const json_t *row = json_array_get(rows, r);
        assert_true(t[k] == (double)k * dt); /* t_k = k dt, not summed */
        assert_close(u[k], ref_num(json_object_get(row, "u")), 1e-12, 1e-15);
        for (size_t o = 0; o < REF_NOUT; o++)
            assert_close(y[k * SLEW_OUT_COUNT + o],
                         ref_num(json_array_get(json_object_get(row, "y"), o)),
                         1e-9, 1e-9 * scale[o]);
        for (size_t i = 0; i < n; i++)
            assert_close(x[k * n + i],
                         ref_num(json_array_get(json_object_get(row, "x"), i)),
                         1e-9, 1e-9 * xscale);
    }
    free(t);
    free(u);
    free(y);
    free(x);
    free(x0);
    slew_sim_free(&s);
    assert_null(s);
    model_release(m);
}

static void reference_responses(void **state)
{
    (void)state;
    json_t *ref = load_ref("sim.json");
    const json_t *cases = json_object_get(ref, "cases");
    assert_true(json_array_size(cases) >= 10);
    for (size_t i = 0; i < json_array_size(cases); i++) {
        const json_t *c = json_array_get(cases, i);
        run_case(ref, c, SLEW_SIM_AUTO);
        run_case(ref, c, SLEW_SIM_DENSE);
    }
    json_decref(ref);
}

/* The chain steps in modal form, the open loop (Jordan block at 0) falls
 * back to dense, and forcing modal there is refused. */
static void form_selection(void **state)
{
    (void)state;
    json_t *ref = load_ref("sim.json");
    const json_t *models = json_object_get(ref, "models");
    slew_model *chain = model_from_ref(json_object_get(models, "chain"));
    slew_model *open = model_from_ref(json_object_get(models, "open"));
    slew_profile p = {SLEW_PROFILE_STEP, 1.0, 0.0};
    slew_sim *s = NULL;
    slew_sim_info info;
    assert_int_equal(slew_sim_create(chain, &p, 1e-4, NULL, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    slew_sim_get_info(s, &info);
    assert_int_equal(info.modal, 1);
    assert_true(info.rcond_modal >= SLEW_SIM_RCOND_MODAL);
    assert_true(info.expm_digits >= 8); /* a pessimistic bound */
    assert_true(info.nyquist_ratio > 0 && info.nyquist_ratio < 1);
    assert_true(info.w_min > 0 && info.w_min < info.w_max);
    assert_true(info.hold_error == 0);
    slew_sim_free(&s);
    assert_int_equal(slew_sim_create(open, &p, 1e-4, NULL, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    slew_sim_get_info(s, &info);
    assert_int_equal(info.modal, 0);
    assert_true(info.rcond_modal < SLEW_SIM_RCOND_MODAL);
    slew_sim_free(&s);
    assert_int_equal(slew_sim_create(open, &p, 1e-4, NULL, SLEW_SIM_MODAL, &s),
                     SLEW_ERR_ILLCOND);
    assert_null(s);
    double xe[8];
    assert_int_equal(slew_model_equilibrium(open, 1.0, xe), SLEW_ERR_ILLCOND);
    model_release(chain);
    model_release(open);
    json_decref(ref);
}

/* Streaming in chunks of any size gives bit-identical samples, and reset
 * starts over. */
static void streaming_is_seamless(void **state)
{
    (void)state;
    json_t *ref = load_ref("sim.json");
    slew_model *m = model_from_ref(
        json_object_get(json_object_get(ref, "models"), "chain"));
    const slew_profile p = {SLEW_PROFILE_RAMP, 1.0, 0.01234};
    enum { NR = 400 };
    static double y1[NR * SLEW_OUT_COUNT], y2[NR * SLEW_OUT_COUNT];
    static double t1[NR], t2[NR];
    slew_sim *s = NULL;
    assert_int_equal(slew_sim_create(m, &p, 1e-4, NULL, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    assert_int_equal(slew_sim_nstates(s), m->nstates);
    assert_int_equal(slew_sim_run(s, NR, t1, NULL, y1, NULL), SLEW_OK);
    assert_int_equal(slew_sim_reset(s, NULL), SLEW_OK);
    size_t done = 0, chunk = 1;
    while (done < NR) {
        size_t c = chunk < NR - done ? chunk : NR - done;
        assert_int_equal(slew_sim_run(s, c, t2 + done, NULL,
                                      y2 + done * SLEW_OUT_COUNT, NULL),
                         SLEW_OK);
        done += c;
        chunk = chunk * 3 + 1;
    }
    assert_memory_equal(y1, y2, sizeof y1);
    assert_memory_equal(t1, t2, sizeof t1);
    /* Rewind replays from the creation's initial state. */
    slew_sim_rewind(s);
    assert_int_equal(slew_sim_run(s, NR, t2, NULL, y2, NULL), SLEW_OK);
    assert_memory_equal(y1, y2, sizeof y1);
    slew_sim_info info;
    slew_sim_get_info(s, &info);
    assert_int_equal(info.breakpoint, 123); /* 0.01234 / 1e-4 = 123.4 */
    slew_sim_free(&s);
    model_release(m);
    json_decref(ref);
}

/* ---------------------------------------------------------------------- */
/* Physical cross-checks                                                   */
/* ---------------------------------------------------------------------- */

/* Undamped: the energy 1/2 q'M q' + 1/2 q'K q of a free response stays at
 * its initial value at every sample, over hundreds of periods. */
static void energy_conserved_undamped(void **state)
{
    (void)state;
    static const double D0[16] = {0};
    slew_model *m = model_mdk(4, chainM, D0, chainK, chainB);
    double x0[8] = {0.3, -0.01, 0.002, 0.001, 0.0, 0.5, -0.1, 0.05};
    const slew_profile p = {SLEW_PROFILE_FREE, 0.0, 0.0};
    const double E0 = energy(m, x0);
    for (int f = 0; f < 2; f++) {
        slew_sim *s = NULL;
        assert_int_equal(slew_sim_create(m, &p, 0.0137, x0,
                                         f ? SLEW_SIM_DENSE : SLEW_SIM_MODAL,
                                         &s),
                         SLEW_OK);
        double x[8];
        for (size_t k = 0; k < 20000; k++) { /* t = 274 s, ~2600 periods */
            assert_int_equal(slew_sim_run(s, 1, NULL, NULL, NULL, x),
                             SLEW_OK);
            /* Rounding of a few eps per step, 2e4 steps: ~1e-11. */
            if (k % 97 == 0 || k == 19999)
                assert_close(energy(m, x), E0, 2e-11, 0);
        }
        slew_sim_free(&s);
    }
    model_release(m);
}

/* Damped: E(0) - E(t) equals the dissipated energy int q'D q' dt
 * (composite Simpson on the samples; its error here is ~1e-10). */
static void energy_balance_damped(void **state)
{
    (void)state;
    static const double D[16] = {0.4, 0.0, 0, 0, 0.0, 0.05, 0, 0,
                                 0, 0, 0.3, 0, 0, 0, 0, 0.6};
    slew_model *m = model_mdk(4, chainM, D, chainK, chainB);
    double x0[8] = {0.3, -0.01, 0.002, 0.001, 0.0, 0.5, -0.1, 0.05};
    const slew_profile p = {SLEW_PROFILE_FREE, 0.0, 0.0};
    const double dt = 2e-4; /* w_max dt ~ 0.012 */
    enum { N = 40001 };     /* even number of intervals: t_end = 8 s */
    slew_sim *s = NULL;
    assert_int_equal(slew_sim_create(m, &p, dt, x0, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    double x[8], E0 = energy(m, x0), integral = 0, Elast = 0;
    for (size_t k = 0; k < N; k++) {
        assert_int_equal(slew_sim_run(s, 1, NULL, NULL, NULL, x), SLEW_OK);
        double w = (k == 0 || k == N - 1) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        integral += w * dissipation(m, x);
        Elast = energy(m, x);
    }
    integral *= dt / 3.0;
    assert_true(Elast < 0.5 * E0); /* something was dissipated */
    assert_close(E0 - Elast, integral, 1e-8, 0);
    slew_sim_free(&s);
    model_release(m);
}

/* Small dense complex solve (partial pivoting) for the steady state. */
static void csolve(size_t n, double complex *A, double complex *b)
{
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (cabs(A[r + c * n]) > cabs(A[piv + c * n]))
                piv = r;
        for (size_t j = 0; j < n; j++) {
            double complex tmp = A[c + j * n];
            A[c + j * n] = A[piv + j * n];
            A[piv + j * n] = tmp;
        }
        double complex tb = b[c];
        b[c] = b[piv];
        b[piv] = tb;
        for (size_t r = c + 1; r < n; r++) {
            double complex f = A[r + c * n] / A[c + c * n];
            for (size_t j = c; j < n; j++)
                A[r + j * n] -= f * A[c + j * n];
            b[r] -= f * b[c];
        }
    }
    for (size_t c = n; c-- > 0;) {
        for (size_t j = c + 1; j < n; j++)
            b[c] -= A[c + j * n] * b[j];
        b[c] /= A[c + c * n];
    }
}

/* A sinusoid started from the periodic steady state stays on it: every
 * sample equals a Im(H(i w) e^{i w t}), H = C (i w - A)^-1 Bu + Du, at a
 * frequency below the first mode (and at one between modes). */
static void sine_matches_frequency_response(void **state)
{
    (void)state;
    json_t *ref = load_ref("sim.json");
    slew_model *m = model_from_ref(
        json_object_get(json_object_get(ref, "models"), "chain"));
    const size_t n = m->nstates;
    const double periods[2] = {20.0, 0.0125}; /* w = 0.31, 503 rad/s */
    for (int f = 0; f < 2; f++) {
        const double a = 0.25, T = periods[f], w = 2 * M_PI / T;
        double complex *Z = malloc(n * n * sizeof *Z), *v = malloc(n * sizeof *v);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                Z[i + j * n] = (i == j ? I * w : 0) - m->A[i + j * n];
        for (size_t i = 0; i < n; i++)
            v[i] = m->Bu[i];
        csolve(n, Z, v);
        double complex H[SLEW_OUT_COUNT];
        double *x0 = malloc(n * sizeof *x0);
        for (size_t i = 0; i < n; i++)
            x0[i] = a * cimag(v[i]);
        for (size_t o = 0; o < SLEW_OUT_COUNT; o++) {
            H[o] = m->Du[o];
            for (size_t i = 0; i < n; i++)
                H[o] += m->C[o + i * SLEW_OUT_COUNT] * v[i];
        }
        const slew_profile p = {SLEW_PROFILE_SINE, a, T};
        const double dt = T / 2000;
        slew_sim *s = NULL;
        assert_int_equal(slew_sim_create(m, &p, dt, x0, SLEW_SIM_AUTO, &s),
                         SLEW_OK);
        enum { N = 2000 };
        double *t = malloc(N * sizeof *t), *y = malloc(N * SLEW_OUT_COUNT * sizeof *y);
        assert_int_equal(slew_sim_run(s, N, t, NULL, y, NULL), SLEW_OK);
        for (size_t k = 0; k < N; k += 7)
            for (size_t o = 0; o < SLEW_OUT_COUNT; o++) {
                double ph = 2 * M_PI * fmod((double)k / 2000.0, 1.0);
                double yr = a * cimag(H[o] * cexp(I * ph));
                assert_close(y[k * SLEW_OUT_COUNT + o], yr, 0,
                             1e-9 * a * cabs(H[o]) + 1e-300);
            }
        /* Low frequency (w / w_1 ~ 0.04): the hub angle follows the
         * reference (static gain 1 of the closed loop). */
        if (f == 0)
            assert_close(cabs(H[SLEW_OUT_HUB_ANGLE]), 1.0, 0.01, 0);
        slew_sim_free(&s);
        free(t);
        free(y);
        free(x0);
        free(Z);
        free(v);
    }
    model_release(m);
    json_decref(ref);
}

/* After a rest-to-rest maneuver and a long settle, the state is the
 * equilibrium of the final reference. */
static void settles_to_equilibrium(void **state)
{
    (void)state;
    static const double D[16] = {2.0, 0.0, 0, 0, 0.0, 0.5, 0, 0,
                                 0, 0, 1.0, 0, 0, 0, 0, 2.0};
    slew_model *m = model_mdk(4, chainM, D, chainK, chainB);
    double xe[8];
    assert_int_equal(slew_model_equilibrium(m, 0.8, xe), SLEW_OK);
    /* K q = B u: q = K^-1 B u; the rates are zero. */
    assert_close(xe[0], 0.8 * 9.0 * 150.0 / (9.0 * 150.0 - 4.0), 1e-14, 0);
    assert_close(xe[1], 0.8 * 9.0 * 2.0 / (9.0 * 150.0 - 4.0), 1e-14, 0);
    for (size_t i = 2; i < 8; i++)
        assert_close(xe[i], 0.0, 0, 1e-15);
    for (int kind = SLEW_PROFILE_STEP; kind <= SLEW_PROFILE_QUINTIC; kind++) {
        const slew_profile p = {(slew_profile_kind)kind, 0.8, 1.7};
        slew_sim *s = NULL;
        assert_int_equal(slew_sim_create(m, &p, 0.01, NULL, SLEW_SIM_AUTO, &s),
                         SLEW_OK);
        double *x = malloc(8 * 30001 * sizeof *x);
        assert_int_equal(slew_sim_run(s, 30001, NULL, NULL, NULL, x), SLEW_OK);
        for (size_t i = 0; i < 8; i++)
            assert_close(x[30000 * 8 + i], xe[i], 1e-10, 1e-12);
        free(x);
        slew_sim_free(&s);
    }
    model_release(m);
}

/* Smooth profiles start the model at rest: the first samples grow like
 * t^4 (cycloidal: the input's acceleration is zero at t = 0). */
static void smooth_start(void **state)
{
    (void)state;
    static const double D[16] = {0.1, 0, 0, 0, 0, 0.1, 0, 0,
                                 0, 0, 0.1, 0, 0, 0, 0, 0.1};
    slew_model *m = model_mdk(4, chainM, D, chainK, chainB);
    const slew_profile p = {SLEW_PROFILE_CYCLOIDAL, 1.0, 2.0};
    slew_sim *s = NULL;
    assert_int_equal(slew_sim_create(m, &p, 1e-3, NULL, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    double y[3 * SLEW_OUT_COUNT], u[3];
    assert_int_equal(slew_sim_run(s, 3, NULL, u, y, NULL), SLEW_OK);
    for (size_t o = 0; o < SLEW_OUT_COUNT; o++)
        assert_true(y[o] == 0.0);
    assert_true(u[0] == 0.0);
    /* theta'' ~ (k/J) u, u ~ (2 pi^2/3) t^3 / T^3 ... -> theta ~ t^5 */
    assert_true(fabs(y[SLEW_OUT_COUNT]) < 1e-12);
    slew_sim_free(&s);
    model_release(m);
}

/* Real models from slew_model_create (default system with a velocity
 * gain). Held at the equilibrium of theta_ref = 0.6, the discrete map stays
 * there (the hold is exact at DC) and the outputs equal 0.6 times the
 * model's static gains from slew_model_freqresp at w = 0 (1 for the hub
 * angle of cases 1-3). After a cycloidal maneuver from rest, case 1 (the
 * one whose flexible modes are damped through the hub) ends at 0.6. */
static void real_model_final_value(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.Kv = 2.0;
    const slew_model_kind kinds[4] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                      SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
    double *y = malloc(60001 * SLEW_OUT_COUNT * sizeof *y);
    for (int km = 0; km < 4; km++) {
        slew_model *m = NULL;
        assert_int_equal(slew_model_create(&sys, kinds[km], 4, &m, NULL),
                         SLEW_OK);
        const size_t n = m->nstates;
        double gain[SLEW_OUT_COUNT];
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            const double w0 = 0.0;
            double complex H;
            assert_int_equal(slew_model_freqresp(m, (slew_output)o, &w0, 1, &H),
                             SLEW_OK);
            gain[o] = creal(H);
        }
        if (kinds[km] != SLEW_MODEL_SERVO)
            assert_close(gain[SLEW_OUT_HUB_ANGLE], 1.0, 1e-12, 0);
        double *xe = malloc(n * sizeof *xe);
        assert_int_equal(slew_model_equilibrium(m, 0.6, xe), SLEW_OK);
        const slew_profile hold = {SLEW_PROFILE_STEP, 0.6, 0.0};
        slew_sim *s = NULL;
        assert_int_equal(slew_sim_create(m, &hold, 1e-3, xe, SLEW_SIM_AUTO, &s),
                         SLEW_OK);
        assert_int_equal(slew_sim_run(s, 5000, NULL, NULL, y, NULL), SLEW_OK);
        /* Outputs such as the voltage Kp (theta_ref - hub) cancel: allow
         * rounding relative to the size of the terms. */
        double mag[SLEW_OUT_COUNT], xmax = 0;
        for (size_t i = 0; i < n; i++)
            xmax = fmax(xmax, fabs(xe[i]));
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            mag[o] = fabs(m->Du[o] * 0.6);
            for (size_t i = 0; i < n; i++)
                mag[o] += fabs(m->C[o + i * SLEW_OUT_COUNT]) * xmax;
        }
        for (size_t k = 0; k < 5000; k += 499)
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                assert_close(y[k * SLEW_OUT_COUNT + o], 0.6 * gain[o], 1e-12,
                             1e-12 * mag[o]);
        slew_sim_free(&s);
        if (kinds[km] == SLEW_MODEL_CASE1) {
            const slew_profile p = {SLEW_PROFILE_CYCLOIDAL, 0.6, 2.0};
            assert_int_equal(
                slew_sim_create(m, &p, 1e-3, NULL, SLEW_SIM_AUTO, &s), SLEW_OK);
            assert_int_equal(slew_sim_run(s, 60001, NULL, NULL, y, NULL),
                             SLEW_OK);
            assert_true(y[SLEW_OUT_HUB_ANGLE] == 0.0);
            /* slowest decay 0.254 /s: e^-(0.254 58) ~ 4e-7 of the
             * vibration left */
            for (size_t k = 55000; k <= 60000; k++)
                assert_close(y[k * SLEW_OUT_COUNT], 0.6, 1e-7, 0);
            slew_sim_free(&s);
        }
        free(xe);
        slew_model_free(&m);
    }
    free(y);
}

/* Large real models: the modal form (O(n) steps) agrees with the dense
 * one (no eigenvectors involved) to 1e-10 of each output's range over a
 * maneuver, so the conditioning test that picks modal is not too lax. */
static void modal_agrees_with_dense(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const struct {
        slew_model_kind kind;
        size_t modes;
    } cases[3] = {{SLEW_MODEL_CASE1, 40}, {SLEW_MODEL_CASE2, 20},
                  {SLEW_MODEL_SERVO, 30}};
    enum { N = 3000 };
    double *y[2];
    y[0] = malloc(N * SLEW_OUT_COUNT * sizeof(double));
    y[1] = malloc(N * SLEW_OUT_COUNT * sizeof(double));
    for (int c = 0; c < 3; c++) {
        slew_model *m = NULL;
        assert_int_equal(
            slew_model_create(&sys, cases[c].kind, cases[c].modes, &m, NULL),
            SLEW_OK);
        const slew_profile p = {SLEW_PROFILE_CYCLOIDAL, 1.0, 0.05};
        for (int f = 0; f < 2; f++) {
            slew_sim *s = NULL;
            assert_int_equal(slew_sim_create(m, &p, 2e-5, NULL,
                                             f ? SLEW_SIM_DENSE : SLEW_SIM_MODAL,
                                             &s),
                             SLEW_OK);
            slew_sim_info info;
            slew_sim_get_info(s, &info);
            assert_int_equal(info.modal, !f);
            assert_int_equal(slew_sim_run(s, N, NULL, NULL, y[f], NULL),
                             SLEW_OK);
            slew_sim_free(&s);
        }
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            double range = 0;
            for (size_t k = 0; k < N; k++)
                range = fmax(range, fabs(y[1][k * SLEW_OUT_COUNT + o]));
            for (size_t k = 0; k < N; k += 13)
                assert_close(y[0][k * SLEW_OUT_COUNT + o],
                             y[1][k * SLEW_OUT_COUNT + o], 0, 1e-10 * range);
        }
        slew_model_free(&m);
    }
    free(y[0]);
    free(y[1]);
}

/* ---------------------------------------------------------------------- */
/* Error paths                                                             */
/* ---------------------------------------------------------------------- */

static void errors(void **state)
{
    (void)state;
    slew_model *m = model_mdk(4, chainM, (const double[16]){0}, chainK, chainB);
    slew_profile p = {SLEW_PROFILE_RAMP, 1.0, 1.0};
    slew_sim *s = (slew_sim *)&p; /* must be nulled on failure */
    assert_int_equal(slew_sim_create(NULL, &p, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    assert_null(s);
    assert_int_equal(slew_sim_create(m, NULL, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, 0, NULL), SLEW_ERR_ARG);
    const double bad_dt[] = {0.0, -1.0, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++)
        assert_int_equal(slew_sim_create(m, &p, bad_dt[i], NULL, 0, &s),
                         SLEW_ERR_ARG);
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, (slew_sim_form)7, &s),
                     SLEW_ERR_ARG);
    slew_profile q = p;
    q.duration = 0.0;
    assert_int_equal(slew_sim_create(m, &q, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    q.duration = NAN;
    assert_int_equal(slew_sim_create(m, &q, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    q = p;
    q.angle = INFINITY;
    assert_int_equal(slew_sim_create(m, &q, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    q = p;
    q.kind = SLEW_PROFILE_KIND_COUNT;
    assert_int_equal(slew_sim_create(m, &q, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    double x0[8] = {0, 0, NAN, 0, 0, 0, 0, 0};
    assert_int_equal(slew_sim_create(m, &p, 0.1, x0, 0, &s), SLEW_ERR_ARG);
    assert_null(s);
    /* Broken models. */
    m->A[5] = NAN;
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    m->A[5] = 0.0;
    m->nstates = 7;
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    m->nstates = 8;
    double *keep = m->Bu;
    m->Bu = NULL;
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, 0, &s), SLEW_ERR_ARG);
    m->Bu = keep;
    assert_int_equal(slew_model_equilibrium(NULL, 1.0, x0), SLEW_ERR_ARG);
    assert_int_equal(slew_model_equilibrium(m, NAN, x0), SLEW_ERR_ARG);
    /* Reset with a bad state, run/reset/info on NULL. */
    assert_int_equal(slew_sim_create(m, &p, 0.1, NULL, 0, &s), SLEW_OK);
    assert_int_equal(slew_sim_reset(s, x0), SLEW_ERR_ARG);
    assert_int_equal(slew_sim_run(NULL, 1, NULL, NULL, NULL, NULL),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_sim_reset(NULL, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_sim_nstates(NULL), 0);
    slew_sim_free(&s);
    slew_sim_free(&s);
    slew_sim_free(NULL);
    /* An unstable model whose exponential overflows at this step, and one
     * that overflows only after many steps: both reported, never NaN. */
    slew_model *u = model_alloc(2);
    u->A[0] = 800.0;
    u->A[3] = -1.0;
    u->Bu[0] = 1.0;
    u->C[0] = 1.0;
    slew_profile st = {SLEW_PROFILE_STEP, 1.0, 0.0};
    assert_int_equal(slew_sim_create(u, &st, 1.0, NULL, 0, &s), SLEW_ERR_RANGE);
    assert_null(s);
    assert_int_equal(slew_sim_create(u, &st, 0.01, NULL, 0, &s), SLEW_OK);
    double y[SLEW_OUT_COUNT];
    slew_status r = SLEW_OK;
    for (int k = 0; k < 200 && r == SLEW_OK; k++)
        r = slew_sim_run(s, 1, NULL, NULL, y, NULL);
    assert_int_equal(r, SLEW_ERR_RANGE);
    slew_sim_free(&s);
    model_release(u);
    model_release(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reference_responses),
        cmocka_unit_test(form_selection),
        cmocka_unit_test(streaming_is_seamless),
        cmocka_unit_test(energy_conserved_undamped),
        cmocka_unit_test(energy_balance_damped),
        cmocka_unit_test(sine_matches_frequency_response),
        cmocka_unit_test(settles_to_equilibrium),
        cmocka_unit_test(smooth_start),
        cmocka_unit_test(real_model_final_value),
        cmocka_unit_test(modal_agrees_with_dense),
        cmocka_unit_test(errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
