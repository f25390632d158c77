/* Models, poles and frequency responses against the independent mpmath
 * re-derivation in ref/models.json (gen_models.py), plus the properties the
 * paper states: pinned-free modal inertias vanish (Eq. 12), case 2 tends to
 * case 1 as kL/EI grows, unit static gain of the closed loops, and refusal
 * of a singular M (Eq. 30). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lapacke.h>
#include <matio.h>

#include "slew.h"
#include "slew_io.h"
#include "test_util.h"

/* Entry-wise agreement of matrices: the reference is exact to 40 digits;
 * double-precision assembly and the Cholesky solve of A lose a few ulps
 * times cond(M) (<= 1e3 here). atol is relative to the largest entry, for
 * entries that are zero in exact arithmetic (e.g. Eq. 12). */
#define MAT_RTOL 1e-12
/* Poles: dgeev's backward error ~ eps ||A||, so a pole moves by about
 * eps ||A|| / (its conditioning); relative to the largest |p| that is
 * ~1e-14 here. */
#define POLE_RTOL 1e-10

static json_t *REF;

static void system_from(const json_t *o, slew_system *s)
{
    *s = (slew_system){0};
    s->length = ref_num(json_object_get(o, "length"));
    s->EI = ref_num(json_object_get(o, "EI"));
    s->rho = ref_num(json_object_get(o, "rho"));
    s->Kt = ref_num(json_object_get(o, "Kt"));
    s->Kb = ref_num(json_object_get(o, "Kb"));
    s->Ra = ref_num(json_object_get(o, "Ra"));
    s->Im = ref_num(json_object_get(o, "Im"));
    s->cv = ref_num(json_object_get(o, "cv"));
    s->gear_ratio = ref_num(json_object_get(o, "gear_ratio"));
    s->hub_inertia = ref_num(json_object_get(o, "hub_inertia"));
    s->Kp = ref_num(json_object_get(o, "Kp"));
    s->Kv = ref_num(json_object_get(o, "Kv"));
    /* Rig extensions, where the reference system has them (else 0). */
    const char *rig[] = {"shaft_stiffness", "kelvin_voigt", "modal_damping",
                         "gauge_at", "thickness", "La"};
    double *field[] = {&s->shaft_stiffness, &s->kelvin_voigt,
                       &s->modal_damping, &s->gauge_at, &s->thickness, &s->La};
    for (size_t i = 0; i < sizeof rig / sizeof *rig; i++)
        if (json_object_get(o, rig[i]))
            *field[i] = ref_num(json_object_get(o, rig[i]));
}

/* Column-major rows x cols against a JSON array of rows. */
static void check_matrix(const char *what, const double *X, size_t rows,
                         size_t cols, const json_t *ref)
{
    assert_int_equal(json_array_size(ref), rows);
    double big = 0;
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < cols; j++)
            big = fmax(big, fabs(ref_num(
                                json_array_get(json_array_get(ref, i), j))));
    for (size_t i = 0; i < rows; i++) {
        const json_t *row = json_array_get(ref, i);
        assert_int_equal(json_array_size(row), cols);
        for (size_t j = 0; j < cols; j++) {
            double r = ref_num(json_array_get(row, j));
            double v = X[i + j * rows];
            if (!(fabs(v - r) <= MAT_RTOL * fabs(r) + MAT_RTOL * big)) {
                print_error("%s[%zu][%zu]\n", what, i, j);
                assert_close(v, r, MAT_RTOL, MAT_RTOL * big);
            }
        }
    }
}

static void check_vector(const char *what, const double *x, size_t n,
                         const json_t *ref)
{
    assert_int_equal(json_array_size(ref), n);
    double big = 0;
    for (size_t i = 0; i < n; i++)
        big = fmax(big, fabs(ref_num(json_array_get(ref, i))));
    for (size_t i = 0; i < n; i++) {
        double r = ref_num(json_array_get(ref, i));
        if (!(fabs(x[i] - r) <= MAT_RTOL * fabs(r) + MAT_RTOL * big)) {
            print_error("%s[%zu]\n", what, i);
            assert_close(x[i], r, MAT_RTOL, MAT_RTOL * big);
        }
    }
}

static void check_poles(const slew_model *m, const json_t *ref)
{
    slew_pole *p = malloc(m->nstates * sizeof *p);
    assert_non_null(p);
    size_t np = 0;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_int_equal(np, json_array_size(ref));
    double big = 0;
    for (size_t i = 0; i < np; i++)
        big = fmax(big, ref_num(json_object_get(json_array_get(ref, i), "wn")));
    for (size_t i = 0; i < np; i++) {
        const json_t *r = json_array_get(ref, i);
        double wn = ref_num(json_object_get(r, "wn"));
        double atol = POLE_RTOL * wn + 1e-13 * big;
        assert_close(p[i].re, ref_num(json_object_get(r, "re")), 0, atol);
        assert_close(p[i].im, ref_num(json_object_get(r, "im")), 0, atol);
        assert_close(p[i].wn, wn, 0, atol);
        if (wn > 0)
            assert_close(p[i].zeta, ref_num(json_object_get(r, "zeta")), 0,
                         atol / wn);
    }
    free(p);
}

static void check_freq(const slew_model *m, const json_t *e)
{
    const json_t *jw = json_object_get(e, "freq_w");
    const json_t *jf = json_object_get(e, "freq");
    size_t nw = json_array_size(jw);
    double *w = malloc(nw * sizeof *w);
    double complex *H = malloc(nw * sizeof *H);
    assert_true(w && H);
    for (size_t k = 0; k < nw; k++)
        w[k] = ref_num(json_array_get(jw, k));
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        assert_int_equal(slew_model_freqresp(m, (slew_output)o, w, nw, H),
                         SLEW_OK);
        const json_t *ro = json_object_get(jf, slew_output_name((slew_output)o));
        assert_non_null(ro);
        /* Relative to |H|, with a floor relative to the output's largest
         * value for components that vanish in exact arithmetic (tip
         * deflection at w = 0, the uncoupled modes of open-pinned). */
        double peak = 0;
        for (size_t k = 0; k < nw; k++)
            peak = fmax(peak, hypot(ref_num(json_array_get(json_array_get(ro, k), 0)),
                                    ref_num(json_array_get(json_array_get(ro, k), 1))));
        double floor_ = peak > 1e-30 ? 1e-12 * peak : 1e-15;
        for (size_t k = 0; k < nw; k++) {
            double re = ref_num(json_array_get(json_array_get(ro, k), 0));
            double im = ref_num(json_array_get(json_array_get(ro, k), 1));
            double atol = 1e-10 * hypot(re, im) + floor_;
            assert_close(creal(H[k]), re, 0, atol);
            assert_close(cimag(H[k]), im, 0, atol);
        }
    }
    free(w);
    free(H);
}

static void matches_reference(void **state)
{
    (void)state;
    const json_t *systems = json_object_get(REF, "systems");
    assert_true(json_array_size(systems) >= 5);
    size_t checked = 0;
    for (size_t s = 0; s < json_array_size(systems); s++) {
        const json_t *sys_e = json_array_get(systems, s);
        slew_system sys;
        system_from(json_object_get(sys_e, "system"), &sys);
        slew_derived d;
        assert_int_equal(slew_system_derive(&sys, &d), SLEW_OK);
        const json_t *rd = json_object_get(sys_e, "derived");
        assert_close(d.k, ref_num(json_object_get(rd, "k")), 1e-15, 0);
        assert_close(d.b_v, ref_num(json_object_get(rd, "b_v")), 1e-15, 0);
        assert_close(d.J, ref_num(json_object_get(rd, "J")), 1e-15, 0);
        assert_close(d.I_b, ref_num(json_object_get(rd, "I_b")), 1e-15, 0);
        assert_close(d.tau0, ref_num(json_object_get(rd, "tau0")), 1e-15, 0);
        assert_close(d.ratio, ref_num(json_object_get(rd, "ratio")), 1e-15, 0);
        assert_close(d.hub_inertia_nd,
                     ref_num(json_object_get(rd, "hub_inertia_nd")), 1e-15, 0);
        assert_close(d.damping_nd, ref_num(json_object_get(rd, "damping_nd")),
                     1e-15, 0);
        assert_int_equal(d.paper_case,
                         json_integer_value(json_object_get(rd, "case")));
        const json_t *models = json_object_get(sys_e, "models");
        for (size_t k = 0; k < json_array_size(models); k++) {
            const json_t *e = json_array_get(models, k);
            slew_model_kind kind;
            assert_int_equal(
                slew_model_parse(json_string_value(json_object_get(e, "model")),
                                 &kind),
                SLEW_OK);
            size_t N = (size_t)json_integer_value(json_object_get(e, "modes"));
            slew_model *m = NULL;
            double rc = 0;
            slew_status st = slew_model_create(&sys, kind, N, &m, &rc);
            if (st != SLEW_OK)
                print_error("%s %s N=%zu: %s\n",
                            json_string_value(json_object_get(sys_e, "name")),
                            slew_model_name(kind), N, slew_status_str(st));
            assert_int_equal(st, SLEW_OK);
            assert_true(rc >= SLEW_RCOND_MIN && rc <= 1.0);
            size_t n = m->ndof, ns = m->nstates;
            check_matrix("M", m->M, n, n, json_object_get(e, "M"));
            check_matrix("D", m->D, n, n, json_object_get(e, "D"));
            check_matrix("K", m->K, n, n, json_object_get(e, "K"));
            check_vector("B", m->B, n, json_object_get(e, "B"));
            check_matrix("A", m->A, ns, ns, json_object_get(e, "A"));
            check_vector("Bu", m->Bu, ns, json_object_get(e, "Bu"));
            check_matrix("C", m->C, SLEW_OUT_COUNT, ns,
                         json_object_get(e, "C"));
            check_vector("Du", m->Du, SLEW_OUT_COUNT,
                         json_object_get(e, "Du"));
            check_poles(m, json_object_get(e, "poles"));
            check_freq(m, e);
            slew_model_free(&m);
            assert_null(m);
            checked++;
        }
    }
    assert_true(checked >= 90);
}

static void auto_is_the_paper_case(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    const double kp[] = {15.75, 157.5, 1575.0, 15750.0};
    const slew_model_kind want[] = {SLEW_MODEL_CASE3, SLEW_MODEL_CASE2,
                                    SLEW_MODEL_CASE2, SLEW_MODEL_CASE1};
    for (int i = 0; i < 4; i++) {
        s.Kp = kp[i];
        slew_model *m = NULL;
        assert_int_equal(slew_model_create(&s, SLEW_MODEL_AUTO, 3, &m, NULL),
                         SLEW_OK);
        assert_int_equal(m->kind, want[i]);
        slew_model_free(&m);
    }
}

/* Eq. 12: pinned-free modes have no modal inertia, so the open-pinned M is
 * diagonal, while the clamped-free one is not. */
static void pinned_free_inertias_vanish(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *mp = NULL, *mc = NULL;
    assert_int_equal(
        slew_model_create(&s, SLEW_MODEL_OPEN_PINNED, 20, &mp, NULL), SLEW_OK);
    assert_int_equal(
        slew_model_create(&s, SLEW_MODEL_OPEN_CLAMPED, 20, &mc, NULL),
        SLEW_OK);
    size_t n = mp->ndof;
    double scale = sqrt(s.rho * pow(s.length, 3)); /* unit of I_i */
    for (size_t i = 1; i < n; i++) {
        assert_close(mp->M[i], 0.0, 0, 1e-14 * scale);
        assert_close(mp->M[i * n], 0.0, 0, 1e-14 * scale);
        assert_true(fabs(mc->M[i]) > 1e-4 * scale / (double)(i * i));
    }
    slew_model_free(&mp);
    slew_model_free(&mc);
}

static double max_pole_rel_diff(const slew_system *s, size_t N)
{
    slew_model *a = NULL, *b = NULL;
    assert_int_equal(slew_model_create(s, SLEW_MODEL_CASE1, N, &a, NULL),
                     SLEW_OK);
    assert_int_equal(slew_model_create(s, SLEW_MODEL_CASE2, N, &b, NULL),
                     SLEW_OK);
    slew_pole pa[64], pb[64];
    size_t na, nb;
    assert_int_equal(slew_model_poles(a, pa, &na), SLEW_OK);
    assert_int_equal(slew_model_poles(b, pb, &nb), SLEW_OK);
    assert_int_equal(na, nb);
    double worst = 0;
    for (size_t i = 0; i < na; i++)
        worst = fmax(worst, hypot(pa[i].re - pb[i].re, pa[i].im - pb[i].im) /
                                pa[i].wn);
    slew_model_free(&a);
    slew_model_free(&b);
    return worst;
}

/* The paper: for large kL/EI the spring-free modes become clamped-free and
 * the k Gamma_i couplings lose their effect, so case 2 becomes case 1. The
 * flexible poles move by O(1/kappa) (Gamma_i^2 k / w_i^2 ~ 1/kappa). */
static void case2_tends_to_case1(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    double prev = INFINITY;
    for (double kappa = 10; kappa <= 1e5; kappa *= 10) {
        s.Kp = 157.5 * kappa;
        double d = max_pole_rel_diff(&s, 4);
        assert_true(d < prev);
        /* O(1/kappa): a decade in kappa takes close to a decade off. */
        if (kappa > 10)
            assert_true(d < 0.3 * prev);
        prev = d;
    }
    assert_true(prev < 1e-3);
}

/* How case 2 fails: since w_i^2 I_i = k Gamma_i for spring-free modes
 * (int xi phi = phi''(0)/beta^4 = kappa phi'(0)/beta^4), each basis mode
 * with theta = 0 solves the case-2 equations at s = i w_i exactly. The
 * damper acts on theta' only (Eq. 18), so every flexible pole of case 2 is
 * undamped, at the spring-free frequency, whatever b_v. */
static void case2_flexible_modes_are_undamped(void **state)
{
    (void)state;
    slew_system s;
    char msg[256];
    assert_int_equal(slew_system_load("../examples/hub-inertia.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    slew_derived d;
    assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
    assert_true(d.b_v > 0.1);
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = d.ratio, .hub_inertia = 0.0};
    slew_mode md[5];
    assert_int_equal(slew_modes(&bc, 5, md), SLEW_OK);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 5, &m, NULL),
                     SLEW_OK);
    slew_pole p[12];
    size_t np, undamped = 0;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    for (size_t i = 0; i < 5; i++) {
        double w = md[i].beta * md[i].beta / d.tau0;
        for (size_t k = 0; k < np; k++)
            if (fabs(p[k].im - w) <= 1e-10 * w && fabs(p[k].re) <= 1e-10 * w)
                undamped++;
    }
    assert_int_equal(undamped, 5);
    slew_model_free(&m);
}

/* Why case 2's M degenerates: the spring-free modes (j = 0) are complete,
 * so Parseval gives sum_i I_i^2 = int rho x^2 = I_b, and the Schur
 * complement of M, I_b + J - sum_{i<=N} I_i^2, tends to J for ANY kL/EI as
 * modes are added (the paper blames small kL/EI only, Eq. 30). The tail
 * sum_{i>N} I_i^2 ~ 2 kappa^2 rho L^3 / (5 pi^6 N^5) is ~1e-10 I_b at
 * N = 20. Without motor or hub inertia M is then singular: refused. */
static void case2_mass_matrix_parseval(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 20, &m, NULL),
                     SLEW_OK);
    double schur = m->M[0];
    for (size_t i = 1; i < m->ndof; i++)
        schur -= m->M[i] * m->M[i];
    assert_close(schur, m->derived.J, 0, 1e-8 * m->derived.I_b);
    slew_model_free(&m);
    /* J = 0: the condition of M falls with N even at kL/EI = 1 */
    s.Im = 0;
    double prev = 1.0, rc = 0;
    for (size_t N = 1; N <= 20; N *= 2) {
        slew_status st = slew_model_create(&s, SLEW_MODEL_CASE2, N, &m, &rc);
        assert_true(st == SLEW_OK || st == SLEW_ERR_ILLCOND);
        assert_true(rc < prev);
        prev = rc;
        slew_model_free(&m);
    }
    assert_true(prev < 1e-9);
}

/* theta_ref = const: every closed-loop model of the paper settles with
 * q = 0 and theta = theta_ref (K q = B has that solution exactly). */
static void static_gain_is_one(void **state)
{
    (void)state;
    const char *files[] = {NULL, "../examples/direct-drive.ini",
                           "../examples/geared.ini",
                           "../examples/hub-inertia.ini"};
    for (size_t f = 0; f < 4; f++) {
        slew_system s;
        char msg[256];
        if (files[f])
            assert_int_equal(slew_system_load(files[f], &s, msg, sizeof msg),
                             SLEW_OK);
        else
            slew_system_default(&s);
        const slew_model_kind kinds[] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                         SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
        for (size_t k = 0; k < 4; k++)
            for (size_t N = 1; N <= 12; N += 11) {
                slew_model *m = NULL;
                assert_int_equal(slew_model_create(&s, kinds[k], N, &m, NULL),
                                 SLEW_OK);
                double w0 = 0;
                double complex h;
                assert_int_equal(slew_model_freqresp(m, SLEW_OUT_HUB_ANGLE,
                                                     &w0, 1, &h),
                                 SLEW_OK);
                assert_close(creal(h), 1.0, 1e-12, 0);
                assert_close(cimag(h), 0.0, 0, 1e-14);
                /* and from the state space: -C A^-1 Bu + Du = 1 */
                assert_int_equal(slew_model_freqresp(m, SLEW_OUT_TIP_ANGLE,
                                                     &w0, 1, &h),
                                 SLEW_OK);
                assert_close(creal(h), 1.0, 1e-12, 0);
                assert_int_equal(slew_model_freqresp(
                                     m, SLEW_OUT_TIP_DEFLECTION, &w0, 1, &h),
                                 SLEW_OK);
                assert_close(creal(h), 0.0, 0, 1e-12 * s.length);
                slew_model_free(&m);
            }
    }
}

/* The servo model's modes alone give the static hub gain
 * sum k Gamma_i^2 / w_i^2, the truncated series of the rigid rotation:
 * below 1 and tending to 1 with the modes. The static residual it feeds
 * through (Du of the hub row) is what is missing, so it must shrink
 * monotonically towards 0 while the total gain stays exactly 1. */
static void servo_static_residual_shrinks(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    double prev = 1.0, w0 = 0;
    for (size_t N = 1; N <= 256; N *= 4) {
        slew_model *m = NULL;
        assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, N, &m, NULL),
                         SLEW_OK);
        double residual = m->Du[SLEW_OUT_HUB_ANGLE];
        assert_true(residual > 0.0 && residual < prev);
        prev = residual;
        double complex h;
        assert_int_equal(
            slew_model_freqresp(m, SLEW_OUT_HUB_ANGLE, &w0, 1, &h), SLEW_OK);
        assert_close(creal(h), 1.0, 1e-12, 0);
        assert_int_equal(
            slew_model_freqresp(m, SLEW_OUT_VOLTAGE, &w0, 1, &h), SLEW_OK);
        assert_close(creal(h), 0.0, 0, 1e-12 * s.Kp);
        slew_model_free(&m);
    }
    assert_true(prev < 2e-3);
}

/* Eq. 30: with no position feedback and no motor or hub inertia, case 2's
 * first spring-free mode is the rigid rotation itself and M is singular. */
static void singular_mass_matrix_is_refused(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Kp = 0;
    s.Im = 0;
    slew_model *m = (slew_model *)&s; /* must be reset to NULL */
    double rc = -1;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 3, &m, &rc),
                     SLEW_ERR_ILLCOND);
    assert_null(m);
    assert_true(rc >= 0 && rc < SLEW_RCOND_MIN);
    /* case 3 drops q1 and is fine */
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE3, 3, &m, &rc),
                     SLEW_OK);
    assert_true(rc > 0.5);
    slew_pole p[16];
    size_t np;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_true(p[0].wn == 0.0); /* no servo: the rigid mode is free */
    slew_model_free(&m);
}

static void bad_arguments(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 0, &m, NULL),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2,
                                       SLEW_MODEL_MAX_MODES + 1, &m, NULL),
                     SLEW_ERR_RANGE);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_KIND_COUNT, 3, &m, NULL),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_model_create(NULL, SLEW_MODEL_CASE2, 3, &m, NULL),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 3, NULL, NULL),
                     SLEW_ERR_ARG);
    s.Kp = 157.5 * 2 * SLEW_MODEL_RATIO_MAX; /* kL/EI = 2e12 */
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE1, 3, &m, NULL),
                     SLEW_ERR_RANGE);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 3, &m, NULL),
                     SLEW_OK);
    slew_model_free(&m);
    s.Kp = 157.5;
    s.Ra = -1;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 3, &m, NULL),
                     SLEW_ERR_ARG);
    assert_null(m);
    slew_model_free(NULL);
    slew_model_free(&m);

    slew_model_kind k;
    assert_int_equal(slew_model_parse("case4", &k), SLEW_ERR_ARG);
    assert_int_equal(slew_model_parse("servo", &k), SLEW_OK);
    assert_int_equal(k, SLEW_MODEL_SERVO);
    assert_string_equal(slew_model_name((slew_model_kind)99), "unknown");
    assert_string_equal(slew_output_name(SLEW_OUT_TORQUE), "torque");

    slew_system_default(&s);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_OPEN_CLAMPED, 2, &m,
                                       NULL),
                     SLEW_OK);
    double w[2] = {0.0, NAN};
    double complex H[2];
    /* w = 0 is the rigid-body pole of an open loop */
    assert_int_equal(slew_model_freqresp(m, SLEW_OUT_HUB_ANGLE, w, 1, H),
                     SLEW_ERR_RANGE);
    assert_int_equal(slew_model_freqresp(m, SLEW_OUT_HUB_ANGLE, w + 1, 1, H),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_model_freqresp(m, SLEW_OUT_COUNT, w, 1, H),
                     SLEW_ERR_ARG);
    size_t np;
    assert_int_equal(slew_model_poles(m, NULL, &np), SLEW_ERR_ARG);
    slew_model_free(&m);
}

static void state_names(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    char buf[32];
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE3, 3, &m, NULL),
                     SLEW_OK);
    assert_int_equal(m->ndof, 3);
    const char *want[] = {"theta", "q2", "q3", "theta_dot", "q2_dot",
                          "q3_dot"};
    for (size_t i = 0; i < 6; i++) {
        assert_int_equal(slew_model_state_name(m, i, buf, sizeof buf), SLEW_OK);
        assert_string_equal(buf, want[i]);
    }
    assert_int_equal(slew_model_state_name(m, 6, buf, sizeof buf),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_model_state_name(m, 0, buf, 3), SLEW_ERR_RANGE);
    slew_model_free(&m);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 2, &m, NULL),
                     SLEW_OK);
    assert_int_equal(slew_model_state_name(m, 0, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "q1");
    assert_int_equal(slew_model_state_name(m, 3, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "q2_dot");
    slew_model_free(&m);
}

/* The second-order solve (inline LU up to 32 unknowns, zgesv above) equals
 * the state-space formula C (i w I - A)^-1 Bu + Du solved here with zgesv
 * on the 2n system, for every model, output and size. */
static void freqresp_matches_state_space(void **state)
{
    (void)state;
    slew_system s;
    char msg[256];
    assert_int_equal(slew_system_load("../examples/hub-inertia.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    const size_t sizes[] = {3, 31, 40};
    const double w[] = {0.5, 7.0, 80.0, 1000.0, 3e4};
    for (int kind = 0; kind < SLEW_MODEL_AUTO; kind++)
        for (size_t si = 0; si < 3; si++) {
            slew_model *m = NULL;
            assert_int_equal(slew_model_create(&s, (slew_model_kind)kind,
                                               sizes[si], &m, NULL),
                             SLEW_OK);
            size_t ns = m->nstates;
            lapack_complex_double *Z = malloc(ns * ns * sizeof *Z);
            lapack_complex_double *x = malloc(ns * sizeof *x);
            lapack_int *ipiv = malloc(ns * sizeof *ipiv);
            assert_true(Z && x && ipiv);
            for (size_t k = 0; k < 5; k++) {
                for (size_t j = 0; j < ns * ns; j++)
                    Z[j] = -m->A[j];
                for (size_t i = 0; i < ns; i++) {
                    Z[i + i * ns] += I * w[k];
                    x[i] = m->Bu[i];
                }
                assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR,
                                               (lapack_int)ns, 1, Z,
                                               (lapack_int)ns, ipiv, x,
                                               (lapack_int)ns),
                                 0);
                for (int o = 0; o < SLEW_OUT_COUNT; o++) {
                    double complex want = m->Du[o], got;
                    for (size_t i = 0; i < ns; i++)
                        want += m->C[o + i * SLEW_OUT_COUNT] * x[i];
                    assert_int_equal(slew_model_freqresp(m, (slew_output)o,
                                                         &w[k], 1, &got),
                                     SLEW_OK);
                    /* both are backward stable; A carries cond(M) */
                    double tol = 1e-9 * cabs(want) + 1e-15 * fabs(m->Du[o]);
                    assert_close(creal(got), creal(want), 0, tol);
                    assert_close(cimag(got), cimag(want), 0, tol);
                }
            }
            free(Z);
            free(x);
            free(ipiv);
            slew_model_free(&m);
        }
}

/* The MAT file reads back (libmatio) with the same numbers. */
static void mat_round_trip(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 3, &m, NULL),
                     SLEW_OK);
    char path[] = "/tmp/slew-test-models-XXXXXX.mat";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(slew_model_write_mat(m, path), SLEW_OK);
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    assert_non_null(mat);
    matvar_t *v = Mat_VarRead(mat, "A");
    assert_non_null(v);
    assert_int_equal(v->dims[0], m->nstates);
    assert_int_equal(v->dims[1], m->nstates);
    assert_memory_equal(v->data, m->A, m->nstates * m->nstates * sizeof(double));
    Mat_VarFree(v);
    v = Mat_VarRead(mat, "states");
    assert_non_null(v);
    assert_int_equal(v->class_type, MAT_C_CELL);
    Mat_VarFree(v);
    Mat_Close(mat);
    unlink(path);
    assert_int_equal(slew_model_write_mat(m, "/nonexistent-dir/x.mat"),
                     SLEW_ERR_IO);
    slew_model_free(&m);
}

int main(void)
{
    REF = load_ref("models.json");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_reference),
        cmocka_unit_test(auto_is_the_paper_case),
        cmocka_unit_test(pinned_free_inertias_vanish),
        cmocka_unit_test(case2_tends_to_case1),
        cmocka_unit_test(case2_flexible_modes_are_undamped),
        cmocka_unit_test(case2_mass_matrix_parseval),
        cmocka_unit_test(static_gain_is_one),
        cmocka_unit_test(servo_static_residual_shrinks),
        cmocka_unit_test(singular_mass_matrix_is_refused),
        cmocka_unit_test(bad_arguments),
        cmocka_unit_test(state_names),
        cmocka_unit_test(freqresp_matches_state_space),
        cmocka_unit_test(mat_round_trip),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    json_decref(REF);
    return rc;
}
