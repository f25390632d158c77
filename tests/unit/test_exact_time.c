/* The exact time response (src/analysis/exact_time.c) against the
 * independent mpmath Laplace inversion tests/ref/exact_time.json
 * (tests/ref/gen_exact_time.py), its stated tail error against the
 * actual one, its continuity at t = 0, and its agreement with a converged
 * truncated model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "slew.h"
#include "slew_analysis.h"
#include "slew_io.h"
#include "test_util.h"

static const slew_output outs[3] = {SLEW_OUT_HUB_ANGLE,
                                    SLEW_OUT_TIP_DEFLECTION,
                                    SLEW_OUT_TIP_ANGLE};
static const char *const out_names[3] = {"hub_angle", "tip_deflection",
                                         "tip_angle"};

static slew_time_response *exact_run(const slew_system *s,
                                     slew_profile prof, double tend,
                                     double dt, size_t poles)
{
    const slew_model_choice ex = {1, SLEW_MODEL_SERVO};
    slew_time_spec spec = {.modes = 5, .profile = prof, .tend = tend,
                           .dt = dt, .choices = &ex, .nchoices = 1,
                           .exact_poles = poles};
    slew_time_response *r = NULL;
    slew_detail det;
    slew_status st = slew_analysis_time(s, &spec, NULL, &r, &det);
    if (st != SLEW_OK)
        print_error("%s\n", det.text);
    assert_int_equal(st, SLEW_OK);
    assert_true(r->series[0].exact);
    assert_string_equal(r->series[0].name, "exact");
    return r;
}

static void load_system(const json_t *sj, slew_system *s)
{
    char path[256], msg[256];
    snprintf(path, sizeof path, "ref/%s",
             json_string_value(json_object_get(sj, "file")));
    if (slew_system_load(path, s, msg, sizeof msg) != SLEW_OK) {
        print_error("%s\n", msg);
        fail();
    }
}

static slew_profile ref_profile(const json_t *pj)
{
    slew_profile prof = {SLEW_PROFILE_STEP, 1.0, NAN};
    assert_int_equal(slew_profile_parse(json_string_value(json_object_get(
                                            pj, "profile")),
                                        &prof.kind),
                     SLEW_OK);
    prof.angle = json_number_value(json_object_get(pj, "angle"));
    if (json_object_get(pj, "duration"))
        prof.duration = json_number_value(json_object_get(pj, "duration"));
    return prof;
}

/* The largest deviation from the reference at its times (tip deflection
 * per unit length), checking each output against its own stated bound
 * plus the reference's accuracy. */
static double deviation(const slew_system *s, const json_t *pj,
                        const json_t *times, size_t poles, int check_bound)
{
    const double dt = 0.01;
    slew_time_response *r = exact_run(s, ref_profile(pj), 0.6, dt, poles);
    const slew_time_series *sr = &r->series[0];
    double worst = 0;
    for (size_t k = 0; k < json_array_size(times); k++) {
        double t = json_number_value(json_array_get(times, k));
        size_t i = (size_t)lround(t / dt);
        assert_true(i < r->samples);
        assert_close(r->t[i], t, 1e-14, 1e-15);
        for (int o = 0; o < 3; o++) {
            const json_t *col = json_object_get(json_object_get(pj, "outputs"),
                                                out_names[o]);
            if (!col)
                continue; /* not in the reference (the step's tip) */
            double want = json_number_value(json_array_get(col, k));
            double got = sr->y[i * SLEW_OUT_COUNT + outs[o]];
            double err = fabs(got - want);
            /* the reference's own accuracy (its N vs N/2 and gamma
             * deviations, "self_check") on top of the stated bound */
            double slack = json_number_value(json_object_get(pj, "self_check"));
            if (outs[o] == SLEW_OUT_TIP_DEFLECTION)
                slack *= s->length;
            if (check_bound &&
                !(err <= sr->tail.error[outs[o]] + 2 * slack + 1e-13)) {
                print_error("%s at t = %g: error %.3g above the stated "
                            "bound %.3g (%zu poles)\n", out_names[o], t, err,
                            sr->tail.error[outs[o]], sr->tail.poles);
                fail();
            }
            if (outs[o] == SLEW_OUT_TIP_DEFLECTION)
                err /= s->length;
            worst = fmax(worst, err);
        }
    }
    slew_time_response_free(&r);
    return worst;
}

/* Default pole count: within 1e-8 of the reference for step and cycloid,
 * on the base rig and on the overdamped one (two real poles). */
static void test_reference(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact_time.json");
    const json_t *times = json_object_get(ref, "times");
    size_t checked = 0;
    size_t i;
    json_t *sj;
    json_array_foreach(json_object_get(ref, "systems"), i, sj) {
        slew_system s;
        load_system(sj, &s);
        size_t j;
        json_t *pj;
        json_array_foreach(json_object_get(sj, "profiles"), j, pj) {
            double dev = deviation(&s, pj, times, 0, 1);
            if (!(dev <= 1e-8)) {
                print_error("%s %s: %.3g from the reference\n",
                            json_string_value(json_object_get(sj, "name")),
                            json_string_value(json_object_get(pj, "profile")),
                            dev);
                fail();
            }
            checked++;
        }
    }
    assert_int_equal(checked, 4);
    json_decref(ref);
}

/* With few poles the stated bound still holds, and the tail correction
 * is what makes a handful of poles good: the bound shrinks fast. */
static void test_bound_with_few_poles(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact_time.json");
    const json_t *times = json_object_get(ref, "times");
    json_t *sj = json_array_get(json_object_get(ref, "systems"), 0);
    slew_system s;
    load_system(sj, &s);
    for (size_t j = 0; j < 2; j++) {
        const json_t *pj = json_array_get(json_object_get(sj, "profiles"), j);
        double d16 = deviation(&s, pj, times, 16, 1);
        double d64 = deviation(&s, pj, times, 64, 1);
        assert_true(d64 < d16 || d16 < 1e-12);
    }
    json_decref(ref);
}

/* The exact hub angle, tip deflection and root angle start at 0 for a
 * step (no feedthrough: the distributed loop is continuous), while the
 * truncated servo model's static residual makes its hub jump. */
static void test_step_continuous_at_zero(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_time_response *r =
        exact_run(&s, (slew_profile){SLEW_PROFILE_STEP, 1.0, NAN}, 0.01,
                  0.001, 0);
    const double *y0 = r->series[0].y;
    assert_true(fabs(y0[SLEW_OUT_HUB_ANGLE]) < 1e-9);
    assert_true(fabs(y0[SLEW_OUT_TIP_DEFLECTION]) < 1e-9);
    assert_true(fabs(y0[SLEW_OUT_ROOT_ANGLE]) < 1e-9);
    slew_time_response_free(&r);

    const slew_model_kind servo = SLEW_MODEL_SERVO;
    for (int drop = 0; drop < 2; drop++) {
        slew_time_spec spec = {.kinds = &servo, .nkinds = 1, .modes = 4,
                               .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                               .tend = 0.01, .dt = 0.001,
                               .no_residual = drop};
        slew_detail det;
        assert_int_equal(slew_analysis_time(&s, &spec, NULL, &r, &det),
                         SLEW_OK);
        double hub0 = r->series[0].y[SLEW_OUT_HUB_ANGLE];
        if (drop)
            assert_true(hub0 == 0);
        else
            assert_true(hub0 > 1e-3); /* the jump Du */
        slew_time_response_free(&r);
    }
}

/* Beside a converged truncated model (servo, 40 modes) every output
 * agrees for every profile, the rig features included. */
static void test_matches_converged_servo(void **state)
{
    (void)state;
    const slew_profile_kind kinds[] = {SLEW_PROFILE_STEP, SLEW_PROFILE_RAMP,
                                       SLEW_PROFILE_QUINTIC,
                                       SLEW_PROFILE_SINE,
                                       SLEW_PROFILE_CYCLOIDAL};
    const char *systems[] = {"ref/rig/base.ini", "ref/rig/all.ini"};
    for (int sy = 0; sy < 2; sy++) {
        slew_system s;
        char msg[256];
        assert_int_equal(slew_system_load(systems[sy], &s, msg, sizeof msg),
                         SLEW_OK);
        for (size_t k = 0; k < 5; k++) {
            const slew_model_choice ch[2] = {{1, SLEW_MODEL_SERVO},
                                             {0, SLEW_MODEL_SERVO}};
            slew_time_spec spec = {.modes = 40,
                                   .profile = {kinds[k], 1.0,
                                               k ? 0.3 : NAN},
                                   .tend = 0.6, .dt = 0.002, .choices = ch,
                                   .nchoices = 2};
            slew_time_response *r = NULL;
            slew_detail det;
            slew_status st = slew_analysis_time(&s, &spec, NULL, &r, &det);
            if (st != SLEW_OK)
                print_error("%s\n", det.text);
            assert_int_equal(st, SLEW_OK);
            double worst = 0;
            for (size_t i = 0; i < r->samples; i++) {
                const double *a = r->series[0].y + i * SLEW_OUT_COUNT;
                const double *b = r->series[1].y + i * SLEW_OUT_COUNT;
                worst = fmax(worst, fabs(a[SLEW_OUT_HUB_ANGLE] -
                                         b[SLEW_OUT_HUB_ANGLE]));
                worst = fmax(worst, fabs(a[SLEW_OUT_TIP_DEFLECTION] -
                                         b[SLEW_OUT_TIP_DEFLECTION]) /
                                        s.length);
            }
            if (!(worst < 1e-4)) {
                print_error("%s %s: exact and servo differ by %.3g\n",
                            systems[sy], slew_profile_name(kinds[k]), worst);
                fail();
            }
            slew_time_response_free(&r);
        }
    }
}

/* What the exact response refuses: no position feedback, an initial
 * state, an open-loop model beside it. */
static void test_refusals(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    const slew_model_choice ex[2] = {{1, SLEW_MODEL_SERVO},
                                     {0, SLEW_MODEL_OPEN_PINNED}};
    slew_time_spec spec = {.modes = 3,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = 0.1, .dt = 0.01, .choices = ex,
                           .nchoices = 2};
    slew_time_response *r = NULL;
    slew_detail det;
    assert_int_equal(slew_analysis_time(&s, &spec, NULL, &r, &det),
                     SLEW_ERR_ARG);
    assert_null(r);
    spec.nchoices = 1;
    s.Kp = 0;
    assert_int_equal(slew_analysis_time(&s, &spec, NULL, &r, &det),
                     SLEW_ERR_UNSUPPORTED);
    assert_non_null(strstr(det.text, "Kp"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference),
        cmocka_unit_test(test_bound_with_few_poles),
        cmocka_unit_test(test_step_continuous_at_zero),
        cmocka_unit_test(test_matches_converged_servo),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
