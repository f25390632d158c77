/* The figures of merit of src/analysis/report.c, on hand-made results
 * whose answers are known by construction, and on the default system
 * (the best model of the comparison). */
#include "test_util.h"

#include <math.h>
#include <stdlib.h>

#include "slew_analysis.h"

static slew_compare_row row(slew_model_kind kind, size_t modes, double hub,
                            double tip, double dc)
{
    slew_compare_row r = {0};
    r.kind = kind;
    r.modes = modes;
    r.status = SLEW_OK;
    r.hub_error = hub;
    r.tip_error = tip;
    r.hub_dc_error = dc;
    r.tip_dc_error = dc;
    return r;
}

static void best_by_response_error(void **state)
{
    (void)state;
    slew_compare_row rows[] = {
        row(SLEW_MODEL_CASE1, 4, 0.02, 0.001, 0),      /* score 0.02 */
        row(SLEW_MODEL_CASE2, 4, INFINITY, 1, 0),      /* unbounded */
        row(SLEW_MODEL_CASE3, 4, 0.001, 0.001, 0.05),  /* static off */
        row(SLEW_MODEL_SERVO, 3, 1e-6, 1e-6, 0),       /* other count */
        row(SLEW_MODEL_OPEN_CLAMPED, 4, 1e-9, 1e-9, 0) /* open loop */
    };
    slew_compare c = {0, NULL, 0, sizeof rows / sizeof rows[0], rows};
    assert_int_equal(slew_compare_best(&c, 4, 1, NULL), 0);
    assert_int_equal(slew_compare_best(&c, 4, 0, NULL), 2);
    assert_int_equal(slew_compare_best(&c, 3, 1, NULL), 3);
    assert_int_equal(slew_compare_best(&c, 5, 0, NULL), -1);
    rows[0].status = SLEW_ERR_ILLCOND;
    assert_int_equal(slew_compare_best(&c, 4, 1, NULL), -1);
    /* The threshold is the settings' */
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    s.verdict_tol = 0.1;
    assert_int_equal(slew_compare_best(&c, 4, 1, &s), 2);
}

static void best_on_default_system(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_kind k[] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                 SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
    slew_compare *c = NULL;
    assert_int_equal(slew_analysis_compare(&sys, k, 4, 4, 4, NULL, &c, NULL),
                     SLEW_OK);
    long b = slew_compare_best(c, 4, 1, NULL);
    assert_true(b >= 0);
    /* servo: its modes are the closed loop's own, with a static residual */
    assert_int_equal(c->rows[b].kind, SLEW_MODEL_SERVO);
    for (size_t i = 0; i < c->nrows; i++)
        if (isfinite(fmax(c->rows[i].hub_error, c->rows[i].tip_error)))
            assert_true(fmax(c->rows[b].hub_error, c->rows[b].tip_error) <=
                        fmax(c->rows[i].hub_error, c->rows[i].tip_error));
    slew_compare_free(&c);
}

static void freqresp_max_interior_or_edge(void **state)
{
    (void)state;
    double w[5] = {1, 2, 3, 4, 5};
    double peak[5] = {0, 3, 7, 2, 1}, falling[5] = {9, 3, 2, 1, 0};
    slew_freqresp r = {0};
    r.n = 5;
    r.w = w;
    r.nseries = 2;
    r.series[0].mag_db = peak;
    r.series[1].mag_db = falling;
    slew_freqresp_extreme x;
    assert_int_equal(slew_freqresp_max(&r, 0, &x), SLEW_OK);
    assert_int_equal(x.index, 2);
    assert_true(x.interior);
    assert_true(x.w == 3 && x.mag_db == 7);
    assert_int_equal(slew_freqresp_max(&r, 1, &x), SLEW_OK);
    assert_int_equal(x.index, 0);
    assert_false(x.interior); /* the lowest grid point is no peak */
    assert_int_equal(slew_freqresp_max(&r, 2, &x), SLEW_ERR_ARG);
}

static void time_after_lag_or_vibration(void **state)
{
    (void)state;
    enum { N = 7 };
    double t[N] = {0, 1, 2, 3, 4, 5, 6};
    double y[N * SLEW_OUT_COUNT] = {0};
    /* tip deflection: a swing, then a lag that creeps back (no sign
     * change after t = 3) */
    const double tip[N] = {0, -2, 3, 0.5, 0.25, 0.1, 0.05};
    for (int k = 0; k < N; k++)
        y[k * SLEW_OUT_COUNT + SLEW_OUT_TIP_DEFLECTION] = tip[k];
    slew_time_response r = {0};
    r.samples = N;
    r.t = t;
    r.nseries = 1;
    r.series[0].y = y;
    slew_time_extent e;
    assert_int_equal(slew_time_after(&r, 0, SLEW_OUT_TIP_DEFLECTION,
                                     -INFINITY, &e), SLEW_OK);
    assert_true(e.max_abs == 3 && e.at == 2);
    assert_int_equal(e.sign_changes, 1);
    assert_int_equal(slew_time_after(&r, 0, SLEW_OUT_TIP_DEFLECTION, 3, &e),
                     SLEW_OK);
    assert_true(e.max_abs == 0.5 && e.at == 3);
    assert_int_equal(e.sign_changes, 0);
    /* a vibration after t = 3 */
    y[4 * SLEW_OUT_COUNT + SLEW_OUT_TIP_DEFLECTION] = -0.4;
    assert_int_equal(slew_time_after(&r, 0, SLEW_OUT_TIP_DEFLECTION, 3, &e),
                     SLEW_OK);
    assert_int_equal(e.sign_changes, 2);
    /* nothing after the end */
    assert_int_equal(slew_time_after(&r, 0, SLEW_OUT_TIP_DEFLECTION, 7, &e),
                     SLEW_OK);
    assert_true(e.max_abs == 0 && isnan(e.at));
    assert_int_equal(slew_time_after(&r, 1, SLEW_OUT_HUB_ANGLE, 0, &e),
                     SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(best_by_response_error),
        cmocka_unit_test(best_on_default_system),
        cmocka_unit_test(freqresp_max_interior_or_edge),
        cmocka_unit_test(time_after_lag_or_vibration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
