/* slew_write_time_warnings: one line per series whose samples alias its
 * fastest mode, naming the step and that mode; nothing otherwise. */
#include <math.h>
#include <stdlib.h>

#include "test_util.h"

#include "slew_analysis.h"

static slew_time_response *step_of_default(double dt, size_t modes)
{
    slew_system sys;
    slew_system_default(&sys);
    slew_time_spec spec = {.modes = modes,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = 0.1,
                           .dt = dt};
    slew_time_response *r = NULL;
    slew_detail detail;
    assert_int_equal(slew_analysis_time(&sys, &spec, NULL, &r, &detail),
                     SLEW_OK);
    return r;
}

static char *warnings(const slew_time_response *r, const char *prefix)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    assert_int_equal(slew_write_time_warnings(fp, prefix, r, NULL), SLEW_OK);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

static void test_aliasing(void **state)
{
    (void)state;
    slew_time_response *r = step_of_default(0.01, 5);
    const slew_sim_info *info = &r->series[0].info;
    assert_true(info->nyquist_ratio > 1);
    char *t = warnings(r, "p: ");
    const double w = info->nyquist_ratio * M_PI / 0.01;
    char want[256];
    snprintf(want, sizeof want,
             "p: --dt 0.01 s is above pi/w = %.3g s for the fastest mode of "
             "%s (w = %.4g rad/s): the samples are exact but alias it\n",
             M_PI / w, r->series[0].name, w);
    assert_string_equal(t, want);
    free(t);
    slew_time_response_free(&r);
}

static void test_no_aliasing(void **state)
{
    (void)state;
    slew_time_response *r = step_of_default(1e-5, 2);
    assert_false(r->series[0].info.nyquist_ratio > 1);
    char *t = warnings(r, NULL);
    assert_string_equal(t, "");
    free(t);
    assert_int_equal(slew_write_time_warnings(NULL, NULL, r, NULL),
                     SLEW_ERR_ARG);
    slew_time_response_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aliasing),
        cmocka_unit_test(test_no_aliasing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
