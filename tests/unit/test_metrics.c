/* Step metrics (slew_time_metrics_compute) on signals whose metrics are
 * known in closed form: the step response of a second-order system, an
 * oscillation riding on a decaying lag. */
#include <math.h>
#include <stdlib.h>

#include "slew_analysis.h"
#include "test_util.h"

#define N 200001

static double second_order(double t, double z, double w)
{
    double wd = w * sqrt(1 - z * z);
    return 1 - exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t));
}

/* t where second_order crosses level on [a, b] (one crossing there),
 * by bisection on the closed form. */
static double solve(double level, double a, double b, double z, double w)
{
    double fa = second_order(a, z, w) - level;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (a + b), fm = second_order(m, z, w) - level;
        if ((fm > 0) == (fa > 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

static void test_second_order_step(void **state)
{
    (void)state;
    const double z = 0.2, w = 2.0, angle = 0.5, dt = 1e-4;
    double *t = malloc(N * sizeof *t), *y = calloc(N * SLEW_OUT_COUNT, sizeof *y);
    for (size_t k = 0; k < N; k++) {
        t[k] = k * dt;
        y[k * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE] = angle * second_order(t[k], z, w);
        y[k * SLEW_OUT_COUNT + SLEW_OUT_VOLTAGE] = -3 * exp(-t[k]);
        y[k * SLEW_OUT_COUNT + SLEW_OUT_CURRENT] = 2 * sin(t[k]);
    }
    slew_time_metrics m;
    assert_int_equal(slew_time_metrics_compute(t, y, N, SLEW_OUT_COUNT, angle,
                                               0.0, 1, NULL, &m),
                     SLEW_OK);
    assert_true(m.have & SLEW_METRIC_RISE);
    assert_true(m.have & SLEW_METRIC_SETTLING);
    assert_true(m.have & SLEW_METRIC_OVERSHOOT);
    /* overshoot exp(-pi z / sqrt(1 - z^2)), sampled at dt: the peak is
     * flat, so the sampled maximum is within (w dt)^2 */
    double os = exp(-M_PI * z / sqrt(1 - z * z));
    assert_true(fabs(m.overshoot - os) < 1e-7);
    /* 10 %..90 %: the first crossings (before the first peak) */
    double tp = M_PI / (w * sqrt(1 - z * z));
    double rise = solve(0.9, 0, tp, z, w) - solve(0.1, 0, tp, z, w);
    assert_true(fabs(m.rise_time - rise) < 1e-7); /* linear interpolation */
    /* settling: the last time |y - 1| = 0.02; the envelope
     * e^{-z w t} / sqrt(1 - z^2) crosses 0.02 at t_env, the response
     * within the half period before it */
    double tenv = -log(0.02 * sqrt(1 - z * z)) / (z * w);
    double half = M_PI / (w * sqrt(1 - z * z));
    double last = 0;
    for (double a = tenv - half; a < tenv; a += half / 2000) {
        double b = a + half / 2000;
        double ea = second_order(a, z, w) - 1, eb = second_order(b, z, w) - 1;
        if ((fabs(ea) > 0.02) != (fabs(eb) > 0.02))
            last = solve(ea > 0 || eb > 0 ? 1.02 : 0.98, a, b, z, w);
    }
    assert_true(last > 0);
    assert_true(fabs(m.settling_time - last) < 1e-7);
    assert_true(fabs(m.peak_voltage - 3) < 1e-12);
    assert_true(fabs(m.peak_current - 2) < 1e-7);
    /* open loop: no angle metrics */
    assert_int_equal(slew_time_metrics_compute(t, y, N, SLEW_OUT_COUNT, angle,
                                               0.0, 0, NULL, &m),
                     SLEW_OK);
    assert_false(m.have & (SLEW_METRIC_RISE | SLEW_METRIC_SETTLING |
                           SLEW_METRIC_OVERSHOOT));
    /* a window too short to settle */
    assert_int_equal(slew_time_metrics_compute(t, y, 20000, SLEW_OUT_COUNT,
                                               angle, 0.0, 1, NULL, &m),
                     SLEW_OK);
    assert_false(m.have & SLEW_METRIC_SETTLING);
    free(t);
    free(y);
}

/* The residual vibration is the oscillation's amplitude, not the lag it
 * rides on; before the profile's end nothing counts. */
static void test_residual_vibration(void **state)
{
    (void)state;
    const double dt = 1e-4, amp = 2e-3, lag = 5e-2, t_end = 1.0;
    double *t = malloc(N * sizeof *t), *y = calloc(N * SLEW_OUT_COUNT, sizeof *y);
    for (size_t k = 0; k < N; k++) {
        t[k] = k * dt;
        double big = t[k] < t_end ? 0.3 * sin(40 * t[k]) : 0; /* before: ignored */
        y[k * SLEW_OUT_COUNT + SLEW_OUT_TIP_DEFLECTION] =
            big + lag * exp(-0.5 * t[k]) + amp * sin(60 * t[k]);
        y[k * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE] = 1;
    }
    slew_time_metrics m;
    assert_int_equal(slew_time_metrics_compute(t, y, N, SLEW_OUT_COUNT, 1.0,
                                               t_end, 1, NULL, &m),
                     SLEW_OK);
    assert_true(m.have & SLEW_METRIC_RESIDUAL);
    /* the sine's amplitude: the lag's fall over a period cancels */
    assert_true(fabs(m.residual_tip - amp) < 0.02 * amp);
    assert_true(m.settling_time == t_end); /* in the band all along */
    /* a pure lag: no vibration */
    for (size_t k = 0; k < N; k++)
        y[k * SLEW_OUT_COUNT + SLEW_OUT_TIP_DEFLECTION] = lag * exp(-t[k]);
    assert_int_equal(slew_time_metrics_compute(t, y, N, SLEW_OUT_COUNT, 1.0,
                                               t_end, 1, NULL, &m),
                     SLEW_OK);
    assert_true(m.residual_tip == 0);
    assert_true(fabs(m.peak_tip_defl - lag) < 1e-15);
    /* a sine profile never ends */
    assert_int_equal(slew_time_metrics_compute(t, y, N, SLEW_OUT_COUNT, 1.0,
                                               INFINITY, 1, NULL, &m),
                     SLEW_OK);
    assert_int_equal(m.have, 0);
    assert_int_equal(slew_time_metrics_compute(t, y, 1, SLEW_OUT_COUNT, 1.0,
                                               0, 1, NULL, &m),
                     SLEW_ERR_ARG);
    free(t);
    free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_second_order_step),
        cmocka_unit_test(test_residual_vibration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
