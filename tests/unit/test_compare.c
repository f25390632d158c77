/* Truncated models against the exact closed loop: convergence as modes are
 * added, the ways the paper's models fail, and the compare API. The exact
 * side is itself checked against mpmath in test_exact.c; here the tests
 * pin properties that follow from the physics (Ritz convergence, the
 * decoupling of spring-free modes in case 2), not values this code
 * computed. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "slew.h"
#include "slew_analysis.h"
#include "test_util.h"

/* Worst relative error of the model's poles against the first n exact
 * poles (nearest model pole). */
static double worst_err(const slew_system *sys, slew_model_kind kind,
                        size_t modes, size_t n, int *status)
{
    slew_pole ex[32], mp[128];
    assert_true(n <= 32);
    assert_int_equal(slew_exact_poles(sys, n, ex, NULL), SLEW_OK);
    slew_model *m = NULL;
    *status = slew_model_create(sys, kind, modes, &m, NULL);
    if (*status != SLEW_OK)
        return NAN;
    size_t nm = 0;
    assert_true(m->nstates <= 128);
    assert_int_equal(slew_model_poles(m, mp, &nm), SLEW_OK);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double best = INFINITY;
        for (size_t k = 0; k < nm; k++)
            best = fmin(best, cabs((mp[k].re - ex[i].re) +
                                   I * (mp[k].im - ex[i].im)));
        worst = fmax(worst, best / ex[i].wn);
    }
    slew_model_free(&m);
    return worst;
}

/* A system with the given kL/EI, j and b (Kp, Im, Kv set to reach them). */
static void make_system(slew_system *s, double kappa, double j, double b)
{
    slew_system_default(s);
    s->cv = 0;
    s->Kb = 0;
    s->hub_inertia = 0;
    s->gear_ratio = 1;
    s->Kp = kappa * s->Ra * s->EI / (s->Kt * s->length);
    double rl3 = s->rho * s->length * s->length * s->length;
    s->Im = j * rl3;
    double tau0 = s->length * s->length * sqrt(s->rho / s->EI);
    s->Kv = b * s->EI * tau0 / s->length * s->Ra / s->Kt;
    slew_derived d;
    assert_int_equal(slew_system_derive(s, &d), SLEW_OK);
    assert_close(d.ratio, kappa, 1e-14, 0);
    assert_close(d.hub_inertia_nd, j, 1e-14, 1e-300);
    assert_close(d.damping_nd, b, 1e-14, 1e-300);
}

/* Ritz models (case 1: clamped-free modes in the rotating frame; servo:
 * closed-loop eigenfunctions) converge to the exact poles as modes are
 * added, at any kL/EI: the error on the first 3 poles falls
 * monotonically and ends small. */
static void test_ritz_models_converge(void **state)
{
    (void)state;
    const double kap[3] = {0.1, 1.0, 30.0};
    for (int c = 0; c < 3; c++) {
        slew_system s;
        make_system(&s, kap[c], 0.05, 0.02);
        slew_model_kind kinds[2] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO};
        for (int k = 0; k < 2; k++) {
            double prev = INFINITY;
            int st;
            for (size_t n = 3; n <= 12; n += 3) {
                double e = worst_err(&s, kinds[k], n, 3, &st);
                assert_int_equal(st, SLEW_OK);
                print_message("kappa %g %s N=%zu: %.3g\n", kap[c],
                              slew_model_name(kinds[k]), n, e);
                assert_true(e < prev);
                prev = e;
            }
            /* 12 modes: first three poles within 1e-4 (case 1 converges as
             * about N^-7 on the first modes, servo faster) */
            assert_true(prev < 1e-4);
        }
    }
}

/* With j = b = 0, the spring-free modes of case 2 are exact eigenvectors of
 * its M, K (K[0][i] = w_i^2 M[0][i]), so its flexible frequencies equal the
 * exact closed-loop ones for any number of modes. */
static void test_case2_exact_when_undamped(void **state)
{
    (void)state;
    const double kap[3] = {0.5, 2.0, 8.0};
    for (int c = 0; c < 3; c++) {
        slew_system s;
        make_system(&s, kap[c], 0, 0);
        slew_pole ex[8], mp[64];
        assert_int_equal(slew_exact_poles(&s, 6, ex, NULL), SLEW_OK);
        slew_model *m = NULL;
        assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE2, 6, &m, NULL),
                         SLEW_OK);
        size_t nm = 0;
        assert_int_equal(slew_model_poles(m, mp, &nm), SLEW_OK);
        for (size_t i = 0; i < 6; i++) {
            assert_true(ex[i].re == 0); /* undamped: on the axis */
            double best = INFINITY;
            for (size_t k = 0; k < nm; k++)
                best = fmin(best, fabs(mp[k].im - ex[i].im));
            assert_true(best <= 1e-10 * ex[i].wn);
        }
        /* and one pole more than the physics has: theta doubles the
         * rotation the first spring-free mode already carries */
        assert_int_equal(nm, 7);
        slew_model_free(&m);
    }
}

/* How case 2 fails with damping: the damper acts on theta only, the
 * spring-free modes stay exact undamped eigenvectors, so its flexible poles
 * keep re = 0 while the exact ones are damped; the pole error therefore
 * does not fall below the exact damping ratio however many modes. */
static void test_case2_misses_damping(void **state)
{
    (void)state;
    slew_system s;
    make_system(&s, 2.0, 0.05, 0.5);
    slew_pole ex[4];
    assert_int_equal(slew_exact_poles(&s, 4, ex, NULL), SLEW_OK);
    for (size_t n = 4; n <= 16; n *= 2) {
        int st;
        double e = worst_err(&s, SLEW_MODEL_CASE2, n, 3, &st);
        assert_int_equal(st, SLEW_OK);
        /* the nearest undamped pole is at least |re| away */
        assert_true(e >= 0.99 * ex[1].zeta || e >= 0.99 * ex[2].zeta);
    }
}

/* How case 3 fails: it drops q_1 and the inertia couplings, fine for a soft
 * servo and a light hub but wrong for a stiff servo (above kL/EI ~ 1). */
static void test_case3_stiff_servo_fails(void **state)
{
    (void)state;
    slew_system s;
    int st;
    make_system(&s, 0.01, 2e-4, 0.001);
    double soft = worst_err(&s, SLEW_MODEL_CASE3, 8, 2, &st);
    assert_int_equal(st, SLEW_OK);
    /* ... but only for a light hub: with j = 0.01 the dropped couplings
     * cost more than 5% already at kL/EI = 0.01 */
    make_system(&s, 0.01, 0.01, 0.001);
    double heavy = worst_err(&s, SLEW_MODEL_CASE3, 8, 2, &st);
    assert_int_equal(st, SLEW_OK);
    assert_true(heavy > 0.05);
    make_system(&s, 100.0, 0.01, 0.001);
    double stiff = worst_err(&s, SLEW_MODEL_CASE3, 8, 2, &st);
    assert_int_equal(st, SLEW_OK);
    print_message("case3 first two poles: soft %.3g, stiff %.3g\n", soft, stiff);
    assert_true(soft < 0.01);
    assert_true(stiff > 0.5);
}

/* Static gain 1 from theta_ref to the hub angle, exact and every closed-loop
 * model (the servo holds the hub where it is told). */
static void test_dc_gain(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    double w = 1e-7;
    double complex H;
    assert_int_equal(slew_exact_freqresp(&s, SLEW_OUT_HUB_ANGLE, &w, 1, &H),
                     SLEW_OK);
    assert_close(creal(H), 1.0, 1e-12, 0);
    assert_int_equal(slew_exact_freqresp(&s, SLEW_OUT_TIP_ANGLE, &w, 1, &H),
                     SLEW_OK);
    assert_close(creal(H), 1.0, 1e-12, 0);
    assert_int_equal(slew_exact_freqresp(&s, SLEW_OUT_TIP_DEFLECTION, &w, 1, &H),
                     SLEW_OK);
    assert_true(cabs(H) < 1e-12);
}

/* The compare API: shapes, band, verdicts, open-loop rows, bad input. */
static void test_compare_run(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model_kind k[3] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO,
                            SLEW_MODEL_OPEN_CLAMPED};
    slew_compare *c = NULL;
    assert_int_equal(slew_compare_create(&s, k, 3, 2, 5, &c), SLEW_OK);
    assert_non_null(c);
    assert_int_equal(c->nrows, 12);
    assert_int_equal(c->nexact, 7);
    assert_int_equal(c->counted, 7);
    for (size_t i = 0; i < c->nrows; i++) {
        const slew_compare_row *r = &c->rows[i];
        assert_int_equal(r->status, SLEW_OK);
        assert_int_equal(r->npoles, r->modes);
        char words[240];
        slew_verdict_text(r, NULL, words, sizeof words);
        assert_true(strlen(words) > 10);
        assert_true(r->band > 0);
        if (r->kind == SLEW_MODEL_OPEN_CLAMPED) {
            assert_true(isnan(r->hub_error));
        } else {
            assert_true(r->band > c->exact[r->npoles - 1].wn);
            assert_true(r->band < c->exact[r->npoles].wn);
            assert_true(isfinite(r->hub_error) && r->hub_error >= 0);
        }
        for (size_t j = 0; j < r->npoles; j++)
            assert_true(r->pole_rel_errors[j] >= 0 &&
                        r->pole_rel_errors[j] < 1);
    }
    /* static hub gain: case 1 carries theta itself, so it is exact at any
     * N; the servo modes must synthesize the rigid rotation, so their
     * static error only falls as modes are added */
    for (size_t i = 0; i < 4; i++)
        assert_true(c->rows[i].hub_dc_error < 1e-10);
    for (size_t i = 5; i < 8; i++)
        assert_true(c->rows[i].hub_dc_error < c->rows[i - 1].hub_dc_error);
    assert_true(isnan(c->rows[8].hub_dc_error));
    /* servo response error falls as modes are added */
    assert_true(c->rows[7].hub_error < c->rows[4].hub_error);
    /* open-clamped against the exact kappa = 0 system converges too */
    assert_true(c->rows[11].pole_rel_errors[1] < 1e-6);
    slew_compare_free(&c);
    assert_null(c);
    slew_compare_free(&c);
    assert_int_equal(slew_compare_create(&s, k, 3, 5, 2, &c), SLEW_ERR_ARG);
    assert_int_equal(slew_compare_create(&s, k, 0, 1, 2, &c), SLEW_ERR_ARG);
    assert_int_equal(slew_compare_create(&s, k, 3, 0, 2, &c), SLEW_ERR_ARG);
    s.EI = 0;
    assert_int_equal(slew_compare_create(&s, k, 3, 1, 2, &c), SLEW_ERR_ARG);
}

/* The map: kL/EI is moved through Kp only (j and b stay), so it agrees
 * with a system built at that kL/EI directly. */
static void test_first_two_map(void **state)
{
    (void)state;
    slew_system s;
    make_system(&s, 1.0, 0.02, 0.01);
    double e1, e2;
    int st;
    assert_int_equal(slew_compare_first_two(&s, 50.0, SLEW_MODEL_CASE3, 6, &e1),
                     SLEW_OK);
    slew_system s50;
    make_system(&s50, 50.0, 0.02, 0.01);
    e2 = worst_err(&s50, SLEW_MODEL_CASE3, 6, 2, &st);
    assert_close(e1, e2, 1e-9, 0);
    assert_int_equal(slew_compare_first_two(&s, 50.0, SLEW_MODEL_SERVO, 6, &e1),
                     SLEW_OK);
    assert_true(e1 < 1e-4);
    assert_int_equal(slew_compare_first_two(&s, -1, SLEW_MODEL_SERVO, 6, &e1),
                     SLEW_ERR_ARG);
    s.Kt = 0;
    assert_int_equal(slew_compare_first_two(&s, 1, SLEW_MODEL_SERVO, 6, &e1),
                     SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ritz_models_converge),
        cmocka_unit_test(test_case2_exact_when_undamped),
        cmocka_unit_test(test_case2_misses_damping),
        cmocka_unit_test(test_case3_stiff_servo_fails),
        cmocka_unit_test(test_dc_gain),
        cmocka_unit_test(test_compare_run),
        cmocka_unit_test(test_first_two_map),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
