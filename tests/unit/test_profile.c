/* Reference profiles: every rest-to-rest profile starts and ends at rest
 * (value, rate and, for the smooth ones, acceleration), derivatives agree
 * with finite differences of the value, the fourth-derivative bound used
 * for the hold error holds, and bad profiles are refused. */
#include <string.h>

#include "slew.h"
#include "test_util.h"

static void names_round_trip(void **state)
{
    (void)state;
    for (int k = 0; k < SLEW_PROFILE_KIND_COUNT; k++) {
        slew_profile_kind back;
        assert_int_equal(slew_profile_parse(slew_profile_name(k), &back),
                         SLEW_OK);
        assert_int_equal(back, k);
    }
    slew_profile_kind kk;
    assert_int_equal(slew_profile_parse("Step", &kk), SLEW_ERR_ARG);
    assert_int_equal(slew_profile_parse("", &kk), SLEW_ERR_ARG);
    assert_int_equal(slew_profile_parse(NULL, &kk), SLEW_ERR_ARG);
    assert_string_equal(slew_profile_name(SLEW_PROFILE_KIND_COUNT), "unknown");
}

static void rest_to_rest(void **state)
{
    (void)state;
    const double a = 0.7, T = 1.3;
    double d[4];
    for (int k = SLEW_PROFILE_STEP; k <= SLEW_PROFILE_QUINTIC; k++) {
        const slew_profile p = {(slew_profile_kind)k, a, T};
        /* Before the start and from the left at t = 0: at rest at 0. */
        slew_profile_eval(&p, -0.1, +1, d);
        for (int i = 0; i < 4; i++)
            assert_true(d[i] == 0.0);
        slew_profile_eval(&p, 0.0, -1, d);
        for (int i = 0; i < 4; i++)
            assert_true(d[i] == 0.0);
        /* After the end: held at a, at rest. */
        for (int side = -1; side <= 1; side += 2) {
            slew_profile_eval(&p, T + 1e-9 * side + 0.5 * (side + 1), side, d);
            if (k != SLEW_PROFILE_STEP || side > 0) {
                slew_profile_eval(&p, 5 * T, side, d);
                assert_true(d[0] == a);
                assert_true(d[1] == 0 && d[2] == 0 && d[3] == 0);
            }
        }
        /* Continuity of the value at both ends (not for the step). */
        if (k != SLEW_PROFILE_STEP) {
            slew_profile_eval(&p, 0.0, +1, d);
            assert_close(d[0], 0.0, 0, 1e-300);
            slew_profile_eval(&p, T, -1, d);
            assert_close(d[0], a, 1e-15, 0);
            slew_profile_eval(&p, T, +1, d);
            assert_close(d[0], a, 1e-15, 0);
        }
        /* Smooth profiles: zero rate and acceleration at both ends. */
        if (k == SLEW_PROFILE_CYCLOIDAL || k == SLEW_PROFILE_QUINTIC) {
            const double ends[2] = {0.0, T};
            for (int e = 0; e < 2; e++) {
                slew_profile_eval(&p, ends[e], e ? -1 : +1, d);
                assert_close(d[1], 0.0, 0, 1e-15 * a / T);
                assert_close(d[2], 0.0, 0, 1e-14 * a / (T * T));
            }
            /* Midpoint: half-way, at the peak rate. */
            slew_profile_eval(&p, 0.5 * T, 0, d);
            assert_close(d[0], 0.5 * a, 1e-15, 0);
            assert_close(d[1],
                         k == SLEW_PROFILE_CYCLOIDAL ? 2 * a / T
                                                     : 1.875 * a / T,
                         1e-15, 0);
        }
    }
    /* Step: jumps at t = 0, the right limit shows it. */
    const slew_profile st = {SLEW_PROFILE_STEP, a, NAN};
    slew_profile_eval(&st, 0.0, +1, d);
    assert_true(d[0] == a);
    /* Free: zero everywhere. */
    const slew_profile fr = {SLEW_PROFILE_FREE, a, NAN};
    slew_profile_eval(&fr, 0.3, +1, d);
    assert_true(d[0] == 0 && d[1] == 0);
}

/* Derivatives against central differences of the next lower one, and the
 * d4 bound against differences of d3. */
static void derivatives_consistent(void **state)
{
    (void)state;
    const double a = -1.1, T = 0.9, h = 1e-5;
    for (int k = SLEW_PROFILE_RAMP; k <= SLEW_PROFILE_SINE; k++) {
        const slew_profile p = {(slew_profile_kind)k, a, T};
        const double bound = slew_profile_max_d4(&p);
        double worst4 = 0;
        for (int i = 1; i < 200; i++) {
            const double t = T * (0.005 + 0.99 * i / 200.0);
            double dm[4], d0[4], dp[4];
            slew_profile_eval(&p, t - h, 0, dm);
            slew_profile_eval(&p, t, 0, d0);
            slew_profile_eval(&p, t + h, 0, dp);
            for (int j = 0; j < 3; j++) {
                double fd = (dp[j] - dm[j]) / (2 * h);
                double scale = fabs(a) / pow(T, j + 1) * 50;
                assert_close(d0[j + 1], fd, 0, 1e-7 * scale);
            }
            worst4 = fmax(worst4, fabs((dp[3] - dm[3]) / (2 * h)));
        }
        if (k == SLEW_PROFILE_RAMP) {
            assert_true(bound == 0);
        } else {
            assert_true(worst4 <= bound * (1 + 1e-6));
            assert_true(worst4 >= 0.95 * bound); /* and it is tight */
        }
    }
    const slew_profile st = {SLEW_PROFILE_STEP, 1.0, NAN};
    assert_true(slew_profile_max_d4(&st) == 0);
}

/* The sine keeps full accuracy after many periods (phase reduced first). */
static void sine_long_runs(void **state)
{
    (void)state;
    const slew_profile p = {SLEW_PROFILE_SINE, 2.0, 0.01};
    double d[4];
    slew_profile_eval(&p, 1e4 + 0.0025, 0, d); /* 1e6 periods + 1/4 */
    assert_close(d[0], 2.0, 1e-9, 0);
    slew_profile_eval(&p, 0.0, +1, d);
    assert_true(d[0] == 0.0);
    assert_close(d[1], 2.0 * 2 * M_PI / 0.01, 1e-15, 0);
}

static void checks(void **state)
{
    (void)state;
    slew_profile p = {SLEW_PROFILE_CYCLOIDAL, 1.0, 1.0};
    assert_int_equal(slew_profile_check(&p), SLEW_OK);
    assert_int_equal(slew_profile_check(NULL), SLEW_ERR_ARG);
    p.duration = 0;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_ARG);
    p.duration = -1;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_ARG);
    p.duration = INFINITY;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_ARG);
    p.duration = 1.0;
    p.angle = NAN;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_ARG);
    p.angle = 1.0;
    p.kind = (slew_profile_kind)-1;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_ARG);
    /* Step and free ignore the duration. */
    slew_profile s = {SLEW_PROFILE_STEP, 1.0, NAN};
    assert_int_equal(slew_profile_check(&s), SLEW_OK);
    s.kind = SLEW_PROFILE_FREE;
    assert_int_equal(slew_profile_check(&s), SLEW_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(names_round_trip),
        cmocka_unit_test(rest_to_rest),
        cmocka_unit_test(derivatives_consistent),
        cmocka_unit_test(sine_long_runs),
        cmocka_unit_test(checks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
