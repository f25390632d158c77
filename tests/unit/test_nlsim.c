/* The nonlinear simulation (slew_nlsim.h, docs/physics.md §18): its linear
 * limit is slew_analysis_time's response, each nonlinearity's limit
 * converges to it, and the references of tests/ref/gen_nlsim.py (mpmath):
 * the Coulomb oscillator's closed form, the clamped-free and pinned
 * (hub inertia, no spring) frequencies of stick and slip. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <cmocka.h>

#include "nlsim_internal.h"
#include "slew_analysis.h"
#include "slew_nlsim.h"
#include "test_util.h"

static const slew_output shape_outputs[] = {
    SLEW_OUT_HUB_ANGLE, SLEW_OUT_TIP_DEFLECTION, SLEW_OUT_TIP_ANGLE,
    SLEW_OUT_VOLTAGE,   SLEW_OUT_CURRENT,        SLEW_OUT_TORQUE,
    SLEW_OUT_ROOT_ANGLE, SLEW_OUT_PAYLOAD_POSITION};
#define NSHAPE (sizeof shape_outputs / sizeof *shape_outputs)

static slew_time_response *linear(const slew_system *sys, slew_model_kind kind,
                                  size_t modes, slew_profile prof, double tend,
                                  double dt)
{
    slew_time_spec spec = {.kinds = &kind, .nkinds = 1, .modes = modes,
                           .profile = prof, .tend = tend, .dt = dt};
    slew_time_response *r = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_time(sys, &spec, NULL, &r, &d), SLEW_OK);
    return r;
}

static slew_time_response *nonlinear(const slew_system *sys,
                                     const slew_nlsim_spec *spec,
                                     slew_nlsim_stats *stats)
{
    slew_time_response *r = NULL;
    slew_detail d;
    clock_t c0 = clock();
    slew_status st = slew_analysis_nlsim(sys, spec, NULL, &r, stats, &d);
    if (getenv("NLSIM_DEBUG"))
        fprintf(stderr, "nlsim %s %zu modes: %.3f s\n",
                slew_model_name(spec->kind), spec->modes,
                (double)(clock() - c0) / CLOCKS_PER_SEC);
    if (st != SLEW_OK)
        fprintf(stderr, "nlsim: %s\n", d.text);
    assert_int_equal(st, SLEW_OK);
    return r;
}

/* max |a - b| / max |a| of output o over the samples. */
static double rel_error(const slew_time_response *a,
                        const slew_time_response *b, slew_output o)
{
    assert_int_equal(a->samples, b->samples);
    double peak = 0, err = 0;
    for (size_t k = 0; k < a->samples; k++) {
        double ya = a->series[0].y[k * SLEW_OUT_COUNT + o];
        double yb = b->series[0].y[k * SLEW_OUT_COUNT + o];
        peak = fmax(peak, fabs(ya));
        err = fmax(err, fabs(ya - yb));
    }
    return peak > 0 ? err / peak : err;
}

static double shape_error(const slew_time_response *a,
                          const slew_time_response *b)
{
    double e = 0;
    for (size_t i = 0; i < NSHAPE; i++)
        e = fmax(e, rel_error(a, b, shape_outputs[i]));
    if (getenv("NLSIM_DEBUG"))
        fprintf(stderr, "shape error %.3e\n", e);
    return e;
}

static slew_nlsim_spec spec_of(slew_model_kind kind, size_t modes,
                               slew_profile prof, double tend, double dt)
{
    slew_nlsim_spec s;
    slew_nlsim_spec_default(&s);
    s.kind = kind;
    s.modes = modes;
    s.profile = prof;
    s.tend = tend;
    s.dt = dt;
    return s;
}

/* With no nonlinear element the simulation is the model's linear closed
 * loop: slew step's samples to 1e-8 of the peak (the accelerations, second
 * derivatives of the integrated state, to 1e-5). */
static void test_linear_limit(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_profile step = {SLEW_PROFILE_STEP, 1.0, NAN};
    slew_time_response *a = linear(&sys, SLEW_MODEL_SERVO, 5, step, 1, 1e-3);
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_SERVO, 5, step, 1, 1e-3);
    slew_nlsim_stats stats;
    slew_time_response *b = nonlinear(&sys, &sp, &stats);
    assert_true(shape_error(a, b) < 1e-8);
    assert_true(rel_error(a, b, SLEW_OUT_TIP_ACCELERATION) < 1e-5);
    assert_true(rel_error(a, b, SLEW_OUT_ROOT_MOMENT) < 1e-5);
    assert_true(stats.rtol == SLEW_NLSIM_RTOL);
    assert_int_equal(stats.events, 0);
    /* the metrics are step's */
    assert_close(b->series[0].metrics.rise_time,
                 a->series[0].metrics.rise_time, 1e-6, 0);
    slew_time_response_free(&a);
    slew_time_response_free(&b);

    /* a geared case-1 rig through a cycloidal slew */
    sys.gear_ratio = 50, sys.Kt = sys.Kb = 0.03, sys.Ra = 3, sys.Im = 2e-6;
    sys.cv = 1e-6, sys.Kp = 200;
    const slew_profile cyc = {SLEW_PROFILE_CYCLOIDAL, 0.5, 0.4};
    a = linear(&sys, SLEW_MODEL_CASE1, 4, cyc, 1.5, 1e-3);
    sp = spec_of(SLEW_MODEL_CASE1, 4, cyc, 1.5, 1e-3);
    b = nonlinear(&sys, &sp, NULL);
    assert_true(shape_error(a, b) < 1e-8);
    slew_time_response_free(&a);
    slew_time_response_free(&b);
}

/* Each nonlinearity's limit converges to the linear response. */
static void test_limits_converge(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_profile step = {SLEW_PROFILE_STEP, 1.0, NAN};
    /* the differences are 1e-4 and more: rtol 1e-8 resolves them */
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_CASE1, 3, step, 1.0, 2e-3);
    sp.rtol = 1e-8;
    slew_time_response *a = linear(&sys, SLEW_MODEL_CASE1, 3, step, 1.0, 2e-3);
    const double ts[] = {1e-2, 1e-3, 1e-4};   /* friction T_s = T_c [N m] */
    const double vm[] = {80, 120, 150};       /* the peak is 157.5 V */
    const double fs[] = {1e3, 4e3, 1.6e4};    /* sample rate [Hz] */
    double prev[3] = {INFINITY, INFINITY, INFINITY}, last[3] = {0};
    for (int i = 0; i < 3; i++) {
        double e[3];
        slew_system s1 = sys;
        s1.friction_static = s1.friction_coulomb = ts[i];
        slew_time_response *b = nonlinear(&s1, &sp, NULL);
        e[0] = shape_error(a, b);
        slew_time_response_free(&b);
        s1 = sys;
        s1.vmax = vm[i];
        b = nonlinear(&s1, &sp, NULL);
        e[1] = rel_error(a, b, SLEW_OUT_HUB_ANGLE);
        slew_time_response_free(&b);
        s1 = sys;
        s1.sample_rate = fs[i];
        b = nonlinear(&s1, &sp, NULL);
        e[2] = rel_error(a, b, SLEW_OUT_HUB_ANGLE);
        slew_time_response_free(&b);
        for (int j = 0; j < 3; j++) {
            assert_true(e[j] < prev[j]);
            prev[j] = last[j] = e[j];
        }
    }
    assert_true(last[0] < 1e-3);
    assert_true(last[2] < 2e-3);
    /* above the peak voltage the limit never acts */
    slew_system s1 = sys;
    s1.vmax = 1e3;
    sp.rtol = 0;
    slew_time_response *b = nonlinear(&s1, &sp, NULL);
    assert_true(shape_error(a, b) < 1e-8);
    slew_time_response_free(&b);
    slew_time_response_free(&a);

    /* backlash behind a compliant shaft (the mesh) */
    sys.shaft_stiffness = 50;
    sp = spec_of(SLEW_MODEL_SERVO, 3, step, 1.0, 2e-3);
    sp.rtol = 1e-8;
    a = linear(&sys, SLEW_MODEL_SERVO, 3, step, 1.0, 2e-3);
    double pe = INFINITY;
    const double bl[] = {1e-2, 1e-3, 1e-4};
    for (int i = 0; i < 3; i++) {
        slew_system s2 = sys;
        s2.backlash = bl[i];
        slew_nlsim_stats stats;
        b = nonlinear(&s2, &sp, &stats);
        double e = shape_error(a, b);
        assert_true(e < pe);
        assert_true(stats.events > 0);
        pe = e;
        slew_time_response_free(&b);
    }
    assert_true(pe < 1e-3);
    slew_time_response_free(&a);
}

/* m x'' + k x = -T_c sign(x') from rest at x0: the closed form of
 * gen_nlsim.py (amplitude -4 T_c/k per cycle, rest in |x| <= T_s/k). */
static void test_coulomb_oscillator(void **state)
{
    (void)state;
    json_t *ref = load_ref("nlsim.json");
    const json_t *c = json_object_get(ref, "coulomb");
    const json_t *jt = json_object_get(c, "t"), *jx = json_object_get(c, "x");
    const size_t ns = json_array_size(jt);
    double M = ref_num(json_object_get(c, "m"));
    double K = ref_num(json_object_get(c, "k"));
    double D = 0, one = 1, zero[SLEW_OUT_COUNT] = {0};
    double pos[SLEW_OUT_COUNT] = {0};
    pos[SLEW_OUT_HUB_ANGLE] = 1;
    slew_nl_plant_ p = {.n = 1, .M = &M, .D = &D, .K = &K, .hub = &one,
                        .rate = &one, .root = &one, .pos = pos,
                        .pos_du = zero};
    slew_system_default(&p.sys);
    p.sys.Kp = p.sys.Kv = p.sys.Kb = 0;
    p.sys.friction_coulomb = ref_num(json_object_get(c, "coulomb"));
    p.sys.friction_static = ref_num(json_object_get(c, "static"));
    const slew_profile free_ = {SLEW_PROFILE_FREE, 0, NAN};
    double x0[2] = {ref_num(json_object_get(c, "x0")), 0};
    double dt = ref_num(json_array_get(jt, 1));
    double *t = malloc(ns * sizeof *t), *u = malloc(ns * sizeof *u);
    double *y = malloc(ns * SLEW_OUT_COUNT * sizeof *y);
    double *en = malloc(ns * sizeof *en);
    slew_nlsim_stats st;
    slew_detail d;
    assert_int_equal(slew_nl_run_(&p, &free_, NULL, x0, dt, ns, 1e-12, t, u, y, en,
                                  &st, &d),
                     SLEW_OK);
    double worst = 0;
    for (size_t k = 0; k < ns; k++)
        worst = fmax(worst, fabs(y[k * SLEW_OUT_COUNT] -
                                 ref_num(json_array_get(jx, k))));
    assert_true(worst < 1e-6);
    /* it came to rest once: six half cycles, then stuck */
    assert_int_equal(st.stick_events, 1);
    assert_close(st.stuck_time,
                 (double)(ns - 1) * dt - ref_num(json_object_get(c, "rest_at")),
                 1e-6, 1e-6);
    /* friction only removes energy */
    assert_true(st.energy_rise_max < 1e-9 * st.energy_start);
    free(t);
    free(u);
    free(y);
    free(en);
    json_decref(ref);
}

static double frequency(const slew_time_response *r)
{
    double f = 0;
    assert_int_equal(slew_time_dominant_frequency(r, 0, SLEW_OUT_TIP_DEFLECTION,
                                                  0, 40, &f),
                     SLEW_OK);
    return f;
}

/* The paper's Discussion: released from a tip deflection in open loop, a
 * hub held by static friction far above the root moment never moves and
 * the beam rings at its clamped-free frequency; without friction the hub
 * turns with it, at the pinned (hub inertia, no spring) frequency. */
static void test_stick_and_slip_frequencies(void **state)
{
    (void)state;
    json_t *ref = load_ref("nlsim.json");
    const double fc = ref_num(json_object_get(ref, "f_clamped_hz"));
    const double fp = ref_num(json_object_get(ref, "f_pinned_hz"));
    slew_system sys;
    slew_system_default(&sys);
    sys.Kp = sys.Kv = 0;
    /* the reference's hub: inertia, no damper (no bearing friction, no
     * back-emf) */
    sys.cv = sys.Kb = 0;
    const slew_profile none = {SLEW_PROFILE_FREE, 0, NAN};
    /* the clamped-free modes hold a clamped hub exactly; the modes of the
     * free beam on its hub inertia (open-voltage's) the free one */
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_CASE1, 4, none, 8, 1e-3);
    sp.release = 1;
    sp.tip_deflection = 0.01;
    slew_system stuck = sys;
    stuck.friction_static = stuck.friction_coulomb = 100;
    slew_nlsim_stats st;
    slew_time_response *r = nonlinear(&stuck, &sp, &st);
    double f = frequency(r);
    assert_true(fabs(f - fc) < 0.005 * fc);
    /* the hub never moved */
    for (size_t k = 0; k < r->samples; k++)
        assert_true(fabs(r->series[0].y[k * SLEW_OUT_COUNT +
                                        SLEW_OUT_HUB_ANGLE]) < 1e-9);
    assert_close(st.stuck_time, 8, 1e-12, 0);
    slew_time_response_free(&r);
    sp.kind = SLEW_MODEL_OPEN_VOLTAGE;
    r = nonlinear(&sys, &sp, NULL);
    f = frequency(r);
    assert_true(fabs(f - fp) < 0.005 * fp);
    slew_time_response_free(&r);
    json_decref(ref);
}

/* Friction and a saturated damping command never add energy: the stored
 * energy never rises between samples beyond the integrator's error. */
static void test_energy_never_added(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.Kp = 0;
    sys.Kv = 1;       /* a damping command ... */
    sys.vmax = 0.05;  /* ... that saturates */
    sys.friction_static = 0.03, sys.friction_coulomb = 0.02;
    const slew_profile none = {SLEW_PROFILE_FREE, 0, NAN};
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_OPEN_VOLTAGE, 4, none, 4, 1e-3);
    sp.release = 1;
    sp.tip_deflection = 0.02;
    slew_nlsim_stats st;
    slew_time_response *r = nonlinear(&sys, &sp, &st);
    assert_true(st.events > 2);       /* stick-slip and the voltage limit */
    assert_true(st.stick_events > 0);
    assert_true(st.energy_rise_max < 1e-8 * st.energy_start);
    for (size_t k = 0; k < r->samples; k++)
        assert_true(fabs(r->series[0].y[k * SLEW_OUT_COUNT +
                                        SLEW_OUT_VOLTAGE]) <= 0.05);
    slew_time_response_free(&r);
}

/* A step ten times what the amplifier can follow: the voltage stays within
 * vmax and the hub still settles at theta_ref. */
static void test_saturated_step_settles(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.vmax = 15;
    sys.Kv = 10; /* a damped loop (zeta 0.25), to settle in the window */
    const slew_profile step = {SLEW_PROFILE_STEP, 1.0, NAN};
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_SERVO, 3, step, 10, 5e-3);
    sp.rtol = 1e-8;
    slew_nlsim_stats st;
    slew_time_response *r = nonlinear(&sys, &sp, &st);
    assert_true(st.events > 0);
    double vpeak = 0;
    for (size_t k = 0; k < r->samples; k++)
        vpeak = fmax(vpeak, fabs(r->series[0].y[k * SLEW_OUT_COUNT +
                                                SLEW_OUT_VOLTAGE]));
    assert_true(vpeak <= 15);
    assert_true(vpeak > 14.9); /* it did saturate */
    const slew_time_metrics *m = &r->series[0].metrics;
    assert_true(m->have & SLEW_METRIC_SETTLING);
    assert_close(m->final_hub, 1.0, 0.02, 0);
    slew_time_response_free(&r);
}

/* A stuck hub breaks away when the held voltage jumps at a controller
 * sample (no root crosses there: the switch is checked at each restart). */
static void test_breakaway_at_a_sample(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.sample_rate = 2000;
    sys.friction_static = 0.05, sys.friction_coulomb = 0.03;
    /* from rest at theta_ref = 0: stuck until the ramp's command is held */
    const slew_profile ramp = {SLEW_PROFILE_RAMP, 1.0, 0.5};
    slew_nlsim_spec sp = spec_of(SLEW_MODEL_CASE1, 3, ramp, 1.0, 2e-3);
    sp.rtol = 1e-8;
    slew_nlsim_stats st;
    slew_time_response *r = nonlinear(&sys, &sp, &st);
    assert_true(st.slip_events >= 1);
    assert_true(st.samples_ctl >= 1999);
    double top = 0;
    for (size_t k = 0; k < r->samples; k++)
        top = fmax(top, r->series[0].y[k * SLEW_OUT_COUNT]);
    assert_true(top > 0.9);
    slew_time_response_free(&r);
}

/* What the simulation refuses, with a detail. */
static void test_refusals(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_nlsim_spec sp;
    slew_nlsim_spec_default(&sp);
    slew_time_response *r = (slew_time_response *)&sp;
    slew_detail d;
    sp.kind = SLEW_MODEL_OPEN_PINNED;
    assert_int_equal(slew_analysis_nlsim(&sys, &sp, NULL, &r, NULL, &d),
                     SLEW_ERR_ARG);
    assert_null(r);
    assert_true(d.text[0] != '\0');
    slew_nlsim_spec_default(&sp);
    sys.backlash = 1e-3; /* no shaft */
    assert_int_equal(slew_analysis_nlsim(&sys, &sp, NULL, &r, NULL, &d),
                     SLEW_ERR_ARG);
    sys.backlash = 0;
    sp.release = 1; /* no tip deflection */
    assert_int_equal(slew_analysis_nlsim(&sys, &sp, NULL, &r, NULL, &d),
                     SLEW_ERR_ARG);
    slew_nlsim_spec_default(&sp);
    sp.rtol = 1e-2;
    assert_int_equal(slew_analysis_nlsim(&sys, &sp, NULL, &r, NULL, &d),
                     SLEW_ERR_ARG);
}

/* The system's nonlinear keys: checked, named. */
static void test_system_nonlinear_fields(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    assert_int_equal(slew_system_nonlinear(&sys), 0);
    sys.friction_coulomb = 0.2; /* static 0: the same as Coulomb */
    assert_int_equal(slew_system_check(&sys, NULL), SLEW_OK);
    assert_int_equal(slew_system_nonlinear(&sys), SLEW_NONLINEAR_FRICTION);
    sys.friction_static = 0.1; /* below the Coulomb torque */
    const char *bad = NULL;
    assert_int_equal(slew_system_check(&sys, &bad), SLEW_ERR_ARG);
    assert_non_null(bad);
    sys.friction_static = 0.3;
    sys.encoder_counts = 4096.5;
    assert_int_equal(slew_system_check(&sys, &bad), SLEW_ERR_ARG);
    sys.encoder_counts = 4096;
    sys.vmax = -1;
    assert_int_equal(slew_system_check(&sys, &bad), SLEW_ERR_ARG);
    sys.vmax = 24;
    sys.sample_rate = 1000;
    assert_int_equal(slew_system_check(&sys, NULL), SLEW_OK);
    assert_int_equal(slew_system_nonlinear(&sys),
                     SLEW_NONLINEAR_FRICTION | SLEW_NONLINEAR_AMPLIFIER |
                         SLEW_NONLINEAR_SAMPLED);
    assert_string_equal(slew_nonlinear_name(SLEW_NONLINEAR_SAMPLED),
                        "controller.sample_rate");
    assert_string_equal(slew_nonlinear_name(0), "");
}

/* The exact segments (SLEW_NLSIM_AUTO) against CVODE throughout on runs
 * with stick-slip and saturation: a continuous controller with a voltage
 * limit through a cycloidal slew (the bench's case, shortened), and a
 * sampled one with inductance and a current limit through a step. Their
 * difference is CVODE's error (it falls with rtol: 1e-8 of the peak at
 * 1e-11, 2e-10 at 1e-13), so CVODE runs at its tightest tolerance here:
 * the outputs agree to 1e-8 of their peak, the accelerations (CVODE's
 * least accurate, from its derivative; 2e-7 in the sampled case) to
 * 1e-6. */
static void compare_paths(const slew_system *sys, slew_nlsim_spec spec)
{
    slew_nlsim_stats se, sc;
    spec.integrator = SLEW_NLSIM_AUTO;
    slew_time_response *a = nonlinear(sys, &spec, &se);
    spec.integrator = SLEW_NLSIM_CVODE;
    slew_time_response *b = nonlinear(sys, &spec, &sc);
    assert_int_equal(se.exact, 1);
    assert_int_equal(sc.exact, 0);
    assert_true(se.exact_steps > 0);
    assert_true(se.stick_events > 0 && se.slip_events > 0);
    assert_int_equal(se.stick_events, sc.stick_events);
    double e = 0;
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        const int acc = o == SLEW_OUT_TIP_ACCELERATION ||
                        o == SLEW_OUT_ROOT_MOMENT;
        double eo = rel_error(b, a, (slew_output)o);
        if (getenv("NLSIM_DEBUG"))
            fprintf(stderr, "  %s %.3e\n", slew_output_name((slew_output)o),
                    eo);
        assert_true(eo < (acc ? 1e-6 : 1e-8));
        e = fmax(e, eo);
    }
    if (getenv("NLSIM_DEBUG"))
        fprintf(stderr, "exact vs cvode: %.3e (exact steps %zu, handoffs "
                "%zu, maps %zu; events %zu / %zu)\n", e, se.exact_steps,
                se.handoffs, se.maps, se.events, sc.events);
    slew_time_response_free(&a);
    slew_time_response_free(&b);
}

static void test_exact_segments_match_cvode(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.friction_static = 0.05;
    sys.friction_coulomb = 0.03;
    sys.vmax = 20;
    slew_nlsim_spec spec;
    slew_nlsim_spec_default(&spec);
    spec.modes = 6;
    spec.rtol = 1e-13;
    spec.profile = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1.0};
    spec.tend = 3;
    spec.dt = 0.01;
    compare_paths(&sys, spec);
    sys.La = 1e-3;
    sys.imax = 1.0;
    sys.sample_rate = 200;
    sys.encoder_counts = 4096;
    spec.profile = (slew_profile){SLEW_PROFILE_STEP, 1.0, NAN};
    compare_paths(&sys, spec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_limit),
        cmocka_unit_test(test_limits_converge),
        cmocka_unit_test(test_coulomb_oscillator),
        cmocka_unit_test(test_stick_and_slip_frequencies),
        cmocka_unit_test(test_energy_never_added),
        cmocka_unit_test(test_saturated_step_settles),
        cmocka_unit_test(test_breakaway_at_a_sample),
        cmocka_unit_test(test_exact_segments_match_cvode),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_system_nonlinear_fields),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
