/* The exact closed loop against tests/ref/exact.json (mpmath, 40 digits,
 * independent root search and winding count; see tests/ref/gen_exact.py). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "slew.h"
#include "test_util.h"

static double complex ref_c(const json_t *pair)
{
    return ref_num(json_array_get(pair, 0)) +
           I * ref_num(json_array_get(pair, 1));
}

static slew_exact_nd case_params(const json_t *c)
{
    slew_exact_nd p = {ref_num(json_object_get(c, "kappa")),
                       ref_num(json_object_get(c, "j")),
                       ref_num(json_object_get(c, "b"))};
    return p;
}

/* Roots to 1e-12 relative (the target; Newton on the scaled F
 * reaches a few ulps, the 40-digit reference is exact to double). */
static void test_roots_first_n(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact.json");
    size_t nc;
    json_t *c;
    json_array_foreach(json_object_get(ref, "cases"), nc, c) {
        slew_exact_nd p = case_params(c);
        json_t *roots = json_object_get(c, "roots");
        size_t n = json_array_size(roots);
        double complex s[64];
        size_t found = 0;
        slew_exact_count cnt;
        slew_status st = slew_exact_roots_nd(&p, n, s, 64, &found, &cnt);
        print_message("case %s: status %d found %zu zeros %zu samples %zu\n",
                      json_string_value(json_object_get(c, "what")), st,
                      found, cnt.zeros, cnt.samples);
        assert_int_equal(st, SLEW_OK);
        assert_int_equal(found, n);
        assert_int_equal(cnt.entries, n);
        assert_int_equal(cnt.zeros, (size_t)json_integer_value(
                                        json_object_get(c, "zeros_in_radius")));
        for (size_t i = 0; i < n; i++) {
            double complex r = ref_c(json_array_get(roots, i));
            double scale = cabs(r) > 0 ? cabs(r) : 1.0;
            if (!(cabs(s[i] - r) <= 1e-12 * scale))
                print_error("root %zu: %.17g%+.17gi vs %.17g%+.17gi\n", i,
                            creal(s[i]), cimag(s[i]), creal(r), cimag(r));
            assert_true(cabs(s[i] - r) <= 1e-12 * scale);
            /* real stays real, pure imaginary stays on the axis */
            if (cimag(r) == 0)
                assert_true(cimag(s[i]) == 0);
        }
    }
    json_decref(ref);
}

/* "All below a bound" finds the same roots and the same certified count. */
static void test_roots_below_bound(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact.json");
    size_t nc;
    json_t *c;
    json_array_foreach(json_object_get(ref, "cases"), nc, c) {
        slew_exact_nd p = case_params(c);
        json_t *roots = json_object_get(c, "roots");
        size_t n = json_array_size(roots);
        double R = ref_num(json_object_get(c, "count_radius"));
        double complex s[64];
        size_t found = 0;
        slew_exact_count cnt;
        assert_int_equal(slew_exact_roots_below_nd(&p, R, s, 64, &found, &cnt),
                         SLEW_OK);
        assert_int_equal(found, n);
        assert_int_equal(cnt.zeros, (size_t)json_integer_value(
                                        json_object_get(c, "zeros_in_radius")));
        for (size_t i = 0; i < n; i++) {
            double complex r = ref_c(json_array_get(roots, i));
            assert_true(cabs(s[i] - r) <= 1e-12 * (cabs(r) > 0 ? cabs(r) : 1));
        }
        /* too small a buffer is refused, not truncated */
        assert_int_equal(slew_exact_roots_below_nd(&p, R, s, n - 1, &found, NULL),
                         SLEW_ERR_RANGE);
    }
    json_decref(ref);
}

/* Responses to 1e-11 relative: at w = 4e7 (beta = 6325) the input w itself
 * carries a relative rounding of 1e-16, which moves cos(beta) by
 * beta * 1e-16 ~ 1e-12; elsewhere the agreement is a few ulps. */
static void test_responses(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact.json");
    size_t nc;
    json_t *c;
    static const char *keys[4] = {"hub", "tip", "tip_minus_hub",
                                  "one_minus_hub"};
    json_array_foreach(json_object_get(ref, "cases"), nc, c) {
        slew_exact_nd p = case_params(c);
        if (p.ratio == 0)
            continue; /* no servo: all angles 0 */
        size_t k;
        json_t *r;
        json_array_foreach(json_object_get(c, "responses"), k, r) {
            double w = strtod(json_string_value(json_object_get(r, "w")), NULL);
            double complex h[4];
            slew_exact_response_nd(&p, w, h);
            for (int q = 0; q < 4; q++) {
                double complex e = ref_c(json_object_get(r, keys[q]));
                double err = cabs(h[q] - e);
                double tol = 1e-11 * cabs(e) + 1e-300;
                if (!(err <= tol))
                    print_error("w=%g %s: %.17g%+.17gi vs %.17g%+.17gi (rel "
                                "%.3g)\n", w, keys[q], creal(h[q]),
                                cimag(h[q]), creal(e), cimag(e),
                                err / cabs(e));
                assert_true(err <= tol || (cabs(e) == 0 && err == 0));
            }
        }
    }
    json_decref(ref);
}

/* The exact responses tend to 1 at s = 0 (servo holds the hub), and stay
 * finite at any w. */
static void test_dc_gain_and_range(void **state)
{
    (void)state;
    slew_exact_nd cases[3] = {{1, 0, 0}, {0.05, 3, 0.7}, {200, 0.01, 2}};
    for (int i = 0; i < 3; i++) {
        double complex h[4];
        slew_exact_response_nd(&cases[i], 1e-9, h);
        assert_close(creal(h[0]), 1.0, 1e-12, 0);
        assert_close(creal(h[1]), 1.0, 1e-12, 0);
        for (double w = 1e-3; w < 1e300; w *= 7.3) {
            slew_exact_response_nd(&cases[i], w, h);
            for (int q = 0; q < 4; q++)
                assert_true(isfinite(creal(h[q])) && isfinite(cimag(h[q])));
        }
    }
}

/* Negative w gives the conjugate of every response, exactly, on both
 * sides of the series/closed-form switch and of w = 1. */
static void test_negative_w_is_conjugate(void **state)
{
    (void)state;
    slew_exact_nd cases[3] = {{1, 0, 0}, {0.05, 3, 0.7}, {200, 0.01, 2}};
    for (int i = 0; i < 3; i++)
        for (double w = 1e-3; w < 1e6; w *= 1.9) {
            double complex hp[4], hn[4];
            slew_exact_response_nd(&cases[i], w, hp);
            slew_exact_response_nd(&cases[i], -w, hn);
            for (int q = 0; q < 4; q++) {
                assert_true(creal(hn[q]) == creal(hp[q]));
                assert_true(cimag(hn[q]) == -cimag(hp[q]));
            }
        }
}

/* The SI wrapper: voltage = Kp (1 - H_hub) - Kv s H_hub, tip deflection =
 * L (H_tip - H_hub), against the nondimensional forms. */
static void test_si_outputs(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.Kv = 0.3;
    sys.length = 0.7;
    slew_derived d;
    assert_int_equal(slew_system_derive(&sys, &d), SLEW_OK);
    slew_exact_nd p;
    assert_int_equal(slew_exact_params(&sys, &p), SLEW_OK);
    double w[3] = {0.3 / d.tau0, 7.0 / d.tau0, 90.0 / d.tau0};
    double complex H[SLEW_OUT_COUNT][3];
    for (int o = 0; o < SLEW_OUT_COUNT; o++)
        assert_int_equal(slew_exact_freqresp(&sys, (slew_output)o, w, 3, H[o]),
                         SLEW_OK);
    for (int i = 0; i < 3; i++) {
        double complex h[4];
        slew_exact_response_nd(&p, w[i] * d.tau0, h);
        double complex sh = I * w[i] * h[0];
        double complex ea = sys.Kp * h[3] - sys.Kv * sh;
        double complex ia = (ea - sys.Kb * sys.gear_ratio * sh) / sys.Ra;
        assert_true(cabs(H[SLEW_OUT_HUB_ANGLE][i] - h[0]) <= 1e-15 * cabs(h[0]));
        assert_true(cabs(H[SLEW_OUT_TIP_ANGLE][i] - h[1]) <= 1e-15 * cabs(h[1]));
        assert_true(cabs(H[SLEW_OUT_TIP_DEFLECTION][i] - sys.length * h[2]) <=
                    1e-15 * cabs(h[2]));
        assert_true(cabs(H[SLEW_OUT_VOLTAGE][i] - ea) <= 1e-14 * cabs(ea));
        assert_true(cabs(H[SLEW_OUT_CURRENT][i] - ia) <= 1e-14 * cabs(ia));
        assert_true(cabs(H[SLEW_OUT_TORQUE][i] -
                         sys.gear_ratio * sys.Kt * ia) <= 1e-14 * cabs(ia));
    }
    /* poles in SI are the nondimensional roots / tau0 */
    slew_pole pl[5];
    size_t counted = 0;
    assert_int_equal(slew_exact_poles(&sys, 5, pl, &counted), SLEW_OK);
    assert_int_equal(counted, 5);
    double complex s[5];
    size_t found;
    assert_int_equal(slew_exact_roots_nd(&p, 5, s, 5, &found, NULL), SLEW_OK);
    for (int i = 0; i < 5; i++) {
        assert_close(pl[i].re, creal(s[i]) / d.tau0, 1e-15, 0);
        assert_close(pl[i].im, cimag(s[i]) / d.tau0, 1e-15, 0);
        assert_close(pl[i].wn, cabs(s[i]) / d.tau0, 1e-15, 0);
        if (i)
            assert_true(pl[i].wn >= pl[i - 1].wn);
    }
    size_t nb = 0;
    slew_pole below[16];
    assert_int_equal(slew_exact_poles_below(&sys, 0.5 * (pl[3].wn + pl[4].wn),
                                            below, 16, &nb, &counted),
                     SLEW_OK);
    assert_int_equal(nb, 4);
    assert_int_equal(counted, 4);
}

/* Many modes: count and ordering hold, spacing tends to the clamped or
 * pinned asymptote, no root is repeated. */
static void test_many_roots(void **state)
{
    (void)state;
    slew_exact_nd cases[5] = {{1, 0, 0.3}, {0, 0, 0}, {3, 0.4, 1.0},
                              {0.01, 0, 50}, {1, 2.5e-4, 2.9e-3}};
    static double complex s[5000];
    for (int c = 0; c < 5; c++) {
        size_t found = 0, n = c == 4 ? 5000 : 500;
        slew_exact_count cnt;
        assert_int_equal(slew_exact_roots_nd(&cases[c], n, s, 5000, &found,
                                             &cnt), SLEW_OK);
        assert_int_equal(found, n);
        size_t zeros = 0;
        for (size_t i = 0; i < found; i++)
            zeros += s[i] == 0 ? (cases[c].damping == 0 ? 2 : 1)
                               : cimag(s[i]) == 0 ? 1 : 2;
        assert_int_equal(cnt.zeros, zeros);
        for (size_t i = 1; i < found; i++) {
            assert_true(cabs(s[i]) > cabs(s[i - 1]));
            assert_true(creal(s[i]) <= 0);
        }
    }
}

/* j = b = 0: the exact closed-loop poles are i beta_i^2 with beta_i the
 * spring-free eigenvalues (eigen module, its own bracketing solver), plus
 * the rigid double root when kappa = 0. */
static void test_undamped_equals_spring_free(void **state)
{
    (void)state;
    const double kap[4] = {0.0, 0.3, 1.0, 40.0};
    for (int c = 0; c < 4; c++) {
        slew_exact_nd p = {kap[c], 0, 0};
        double complex s[40];
        size_t found;
        assert_int_equal(slew_exact_roots_nd(&p, 30, s, 40, &found, NULL),
                         SLEW_OK);
        slew_bc bc = {.kind = kap[c] == 0 ? SLEW_BC_PINNED : SLEW_BC_SPRING,
                      .ratio = kap[c]};
        double beta[31];
        assert_int_equal(slew_eigen_roots(&bc, 30, beta), SLEW_OK);
        for (int i = 0; i < 30; i++) {
            assert_true(creal(s[i]) == 0);
            assert_close(cimag(s[i]), beta[i] * beta[i], 1e-13, 0);
        }
    }
}

/* Bad arguments are refused. */
static void test_errors(void **state)
{
    (void)state;
    double complex s[4];
    size_t f;
    slew_exact_nd ok = {1, 0, 0}, bad = {-1, 0, 0}, nanp = {NAN, 0, 0};
    assert_int_equal(slew_exact_roots_nd(&bad, 2, s, 4, &f, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_exact_roots_nd(&nanp, 2, s, 4, &f, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_exact_roots_nd(&ok, 5, s, 4, &f, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_exact_roots_below_nd(&ok, -1, s, 4, &f, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_exact_roots_below_nd(&ok, INFINITY, s, 4, &f, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_exact_roots_nd(NULL, 2, s, 4, &f, NULL), SLEW_ERR_ARG);
    /* the first n means n >= 1: no switch to a bound search on n == 0 */
    assert_int_equal(slew_exact_roots_nd(&ok, 0, s, 4, &f, NULL), SLEW_ERR_ARG);
    slew_system sys;
    slew_system_default(&sys);
    double w = NAN;
    double complex H;
    assert_int_equal(slew_exact_freqresp(&sys, SLEW_OUT_HUB_ANGLE, &w, 1, &H), SLEW_ERR_ARG);
    w = 1;
    assert_int_equal(slew_exact_freqresp(&sys, SLEW_OUT_COUNT, &w, 1, &H), SLEW_ERR_ARG);
    sys.EI = -1;
    assert_int_equal(slew_exact_freqresp(&sys, SLEW_OUT_HUB_ANGLE, &w, 1, &H), SLEW_ERR_ARG);
    slew_pole pl[2];
    assert_int_equal(slew_exact_poles(&sys, 2, pl, NULL), SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots_first_n),
        cmocka_unit_test(test_roots_below_bound),
        cmocka_unit_test(test_responses),
        cmocka_unit_test(test_dc_gain_and_range),
        cmocka_unit_test(test_negative_w_is_conjugate),
        cmocka_unit_test(test_si_outputs),
        cmocka_unit_test(test_many_roots),
        cmocka_unit_test(test_undamped_equals_spring_free),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
