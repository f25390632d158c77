/* The curves a plot of a fit draws (slew_fit_curves_compute): the start's
 * and the fitted system's responses on the measurement's grid, equal to
 * slew_fit_model_frf / slew_fit_model_time of each, and its refusals. */
#include <complex.h>
#include <stdlib.h>

#include "test_util.h"

#include "slew_fit.h"

/* A fit result as slew_fit_frf / slew_fit_time leave it, as far as the
 * curves read it: the domain, the output and the two systems. */
static slew_fit fake_fit(int time_domain, slew_output out)
{
    slew_fit f;
    memset(&f, 0, sizeof f);
    f.time_domain = time_domain;
    f.output = out;
    slew_system_default(&f.start);
    f.fitted = f.start;
    f.fitted.Kp *= 1.3;
    f.fitted.EI *= 0.9;
    return f;
}

static void test_frf_curves(void **state)
{
    (void)state;
    slew_fit f = fake_fit(0, SLEW_OUT_TIP_ANGLE);
    enum { N = 40 };
    double w[N];
    double complex H[N] = {0}, want[N];
    for (size_t k = 0; k < N; k++)
        w[k] = 1.0 + 3.0 * (double)k;
    slew_fit_frf_data d = {N, w, H};
    slew_fit_curves *c = NULL;
    slew_detail detail;
    assert_int_equal(slew_fit_curves_compute(&f, &d, NULL, NULL, &c, &detail),
                     SLEW_OK);
    assert_int_equal(c->n, N);
    assert_null(c->y_start);
    assert_null(c->y_fitted);
    assert_int_equal(slew_fit_model_frf(&f.start, f.output, w, N, want,
                                        &detail),
                     SLEW_OK);
    assert_memory_equal(c->H_start, want, sizeof want);
    assert_int_equal(slew_fit_model_frf(&f.fitted, f.output, w, N, want,
                                        &detail),
                     SLEW_OK);
    assert_memory_equal(c->H_fitted, want, sizeof want);
    assert_true(c->H_start[N / 2] != c->H_fitted[N / 2]);
    slew_fit_curves_free(&c);
    assert_null(c);
    slew_fit_curves_free(&c); /* freeing NULL is harmless */
}

static void test_time_curves(void **state)
{
    (void)state;
    slew_fit f = fake_fit(1, SLEW_OUT_HUB_ANGLE);
    enum { N = 200 };
    double t[N], y[N], want[N];
    for (size_t k = 0; k < N; k++) {
        t[k] = 0.002 * (double)k;
        y[k] = 1.0;
    }
    slew_fit_time_data rec = {N, t, y, {SLEW_PROFILE_STEP, 1.0, 1.0}};
    slew_fit_settings set;
    slew_fit_defaults(&set);
    slew_fit_curves *c = NULL;
    slew_detail detail;
    assert_int_equal(slew_fit_curves_compute(&f, NULL, &rec, &set, &c,
                                             &detail),
                     SLEW_OK);
    assert_int_equal(c->n, N);
    assert_null(c->H_start);
    assert_int_equal(slew_fit_model_time(&f.start, f.output, &rec, &set, want,
                                         &detail),
                     SLEW_OK);
    assert_memory_equal(c->y_start, want, sizeof want);
    assert_int_equal(slew_fit_model_time(&f.fitted, f.output, &rec, &set,
                                         want, &detail),
                     SLEW_OK);
    assert_memory_equal(c->y_fitted, want, sizeof want);
    assert_true(c->y_start[N - 1] != c->y_fitted[N - 1]);
    slew_fit_curves_free(&c);
}

static void test_refused(void **state)
{
    (void)state;
    slew_fit f = fake_fit(1, SLEW_OUT_HUB_ANGLE);
    double w[2] = {1, 2};
    double complex H[2] = {0};
    slew_fit_frf_data d = {2, w, H};
    slew_fit_curves *c = (slew_fit_curves *)&f; /* set to NULL on failure */
    slew_detail detail;
    /* a time fit needs its record */
    assert_int_equal(slew_fit_curves_compute(&f, &d, NULL, NULL, &c, &detail),
                     SLEW_ERR_ARG);
    assert_null(c);
    /* a failing model passes its detail on: a record whose times are not
     * uniform */
    double t[3] = {0, 0.1, 0.3}, y[3] = {0, 0, 0};
    slew_fit_time_data rec = {3, t, y, {SLEW_PROFILE_STEP, 1.0, 1.0}};
    c = (slew_fit_curves *)&f;
    assert_int_not_equal(slew_fit_curves_compute(&f, NULL, &rec, NULL, &c,
                                                 &detail),
                         SLEW_OK);
    assert_null(c);
    assert_true(detail.text[0] != '\0');
    assert_int_equal(slew_fit_curves_compute(NULL, &d, &rec, NULL, &c,
                                             &detail),
                     SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frf_curves),
        cmocka_unit_test(test_time_curves),
        cmocka_unit_test(test_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
