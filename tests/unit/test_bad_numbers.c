/* Bad numbers reaching the numerics (issue 8, section 2): systems whose
 * fields are each fine but whose derived quantities are not, models that
 * would hold inf or NaN, profiles and scales that overflow. Each is refused
 * with a status (and, for systems, a message naming the quantity and the
 * bound); nothing non-finite comes out. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "slew.h"
#include "test_util.h"

static slew_system default_system(void)
{
    slew_system s;
    slew_system_default(&s);
    return s;
}

/* The status of slew_system_check, and its message must contain needle. */
static void assert_refused(const slew_system *s, slew_status want,
                           const char *needle)
{
    const char *why = NULL;
    assert_int_equal(slew_system_check(s, &why), want);
    assert_non_null(why);
    if (!strstr(why, needle))
        fail_msg("message '%s' lacks '%s'", why, needle);
    slew_derived d;
    assert_int_equal(slew_system_derive(s, &d), want);
}

static void derived_quantities_are_range_checked(void **state)
{
    (void)state;
    slew_system s = default_system();
    /* EI = 1e308 with Ra = 1e300: k = 1.6e-299 and kL/EI underflows to 0
     * though Kp = 157.5 (bode used to say "Kp = 0 or Kt = 0"); tau0 =
     * 6e-155 s comes first. */
    s.EI = 1e308;
    s.Ra = 1e300;
    assert_refused(&s, SLEW_ERR_RANGE, "tau0");
    /* kL/EI subnormal (~6e-313) with a sane tau0 */
    s = default_system();
    s.Kp = 1.2e-298;
    s.Ra = 2e10;
    assert_refused(&s, SLEW_ERR_RANGE, "kL/EI");
    assert_refused(&s, SLEW_ERR_RANGE, "1e-300");
    /* Kp = 0 is fine: no servo, kL/EI = 0 exactly */
    s = default_system();
    s.Kp = 0;
    assert_int_equal(slew_system_check(&s, NULL), SLEW_OK);
    /* j above SLEW_HUB_INERTIA_MAX */
    s = default_system();
    s.hub_inertia = 1e15;
    assert_refused(&s, SLEW_ERR_RANGE, "j = J / (rho L^3) is above 1e12");
    /* tau0 above the bound */
    s = default_system();
    s.rho = 1e200;
    s.EI = 1e-100;
    assert_refused(&s, SLEW_ERR_RANGE, "tau0");
    /* an overflow names its quantity */
    s = default_system();
    s.Kv = 1e300;
    s.Ra = 1e-10;
    assert_refused(&s, SLEW_ERR_RANGE, "b_v");
    s = default_system();
    s.length = 1e200;
    s.rho = 1e300;
    assert_refused(&s, SLEW_ERR_RANGE, "I_b = rho L^3 / 3 overflows");
}

static void subnormal_fields_are_refused(void **state)
{
    (void)state;
    /* The fuzzer's hang: rho = 6e-313, Ra = 1.6e-318 */
    slew_system s = default_system();
    s.rho = 5.9971248232944317e-313;
    s.Ra = 1.6e-318;
    assert_refused(&s, SLEW_ERR_RANGE, "rho is a subnormal number");
    s = default_system();
    s.Kb = 4.9e-324;
    assert_refused(&s, SLEW_ERR_RANGE, "Kb is a subnormal number");
    s = default_system();
    s.Kb = DBL_MIN; /* the smallest normal number is fine */
    assert_int_equal(slew_system_check(&s, NULL), SLEW_OK);
}

static void servo_without_position_gain_is_unsupported(void **state)
{
    (void)state;
    slew_system s = default_system();
    s.Kp = 0;
    slew_model *m = (slew_model *)&s; /* must come back NULL */
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 3, &m, NULL),
                     SLEW_ERR_UNSUPPORTED);
    assert_null(m);
    /* the other models stay available (theta_ref just does not act) */
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE3, 3, &m, NULL),
                     SLEW_OK);
    for (size_t i = 0; i < m->nstates * m->nstates; i++)
        assert_true(isfinite(m->A[i]));
    slew_model_free(&m);
}

static void every_model_of_an_extreme_system_is_finite(void **state)
{
    (void)state;
    /* Scales at the edges of what the checks accept: every model built is
     * finite, or refused. */
    const double tau_edge[][3] = {
        /* length, EI, rho */
        {1.0, 1e-150, 1e100}, {1e-30, 1e100, 1e-100}, {1e10, 1e-50, 1e-10},
    };
    for (size_t c = 0; c < sizeof tau_edge / sizeof tau_edge[0]; c++) {
        slew_system s = default_system();
        s.length = tau_edge[c][0];
        s.EI = tau_edge[c][1];
        s.rho = tau_edge[c][2];
        for (int k = 0; k < SLEW_MODEL_AUTO; k++) {
            slew_model *m = NULL;
            slew_status st =
                slew_model_create(&s, (slew_model_kind)k, 3, &m, NULL);
            if (st != SLEW_OK) {
                assert_null(m);
                continue;
            }
            size_t ns = m->nstates;
            for (size_t i = 0; i < ns * ns; i++)
                assert_true(isfinite(m->A[i]));
            slew_pole p[16];
            size_t np = 0;
            st = slew_model_poles(m, p, &np);
            for (size_t i = 0; st == SLEW_OK && i < np; i++)
                assert_true(isfinite(p[i].wn) && isfinite(p[i].zeta));
            slew_model_free(&m);
        }
    }
}

static void short_profiles_overflow_cleanly(void **state)
{
    (void)state;
    /* a 1e-300 s cycloid: rates up to 1e1200 rad/s^4, the hold error bound
     * printed as inf */
    slew_profile p = {SLEW_PROFILE_CYCLOIDAL, 1.0, 1e-300};
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_RANGE);
    p.kind = SLEW_PROFILE_RAMP;
    p.duration = 4.9e-324;
    assert_int_equal(slew_profile_check(&p), SLEW_ERR_RANGE);
    p.angle = 0.0; /* no motion: nothing overflows */
    assert_int_equal(slew_profile_check(&p), SLEW_OK);
    p = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1e-50};
    assert_int_equal(slew_profile_check(&p), SLEW_OK);

    slew_system s = default_system();
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 2, &m, NULL),
                     SLEW_OK);
    slew_sim *sim = NULL;
    p = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1e-300};
    assert_int_equal(slew_sim_create(m, &p, 1e-3, NULL, SLEW_SIM_AUTO, &sim),
                     SLEW_ERR_RANGE);
    assert_null(sim);
    slew_model_free(&m);
}

static void mode_scales_must_be_representable(void **state)
{
    (void)state;
    slew_bc bc = {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0};
    slew_mode mode;
    assert_int_equal(slew_modes(&bc, 1, &mode), SLEW_OK);
    slew_mode_si d, untouched;
    memset(&untouched, 0x5a, sizeof untouched);
    d = untouched;
    /* eigen --length 4.9e-324: tau0 = 0, omega = inf */
    assert_int_equal(slew_mode_to_si(&mode, 4.9e-324, 1.0, 1.0, &d),
                     SLEW_ERR_RANGE);
    assert_memory_equal(&d, &untouched, sizeof d);
    assert_int_equal(slew_mode_to_si(&mode, 1e200, 1e-300, 1e300, &d),
                     SLEW_ERR_RANGE);
    assert_int_equal(slew_mode_to_si(&mode, 1.0, 7.875, 0.405, &d), SLEW_OK);
    assert_true(isfinite(d.omega) && d.tau0 > 0);
}

static void exact_roots_refuse_subnormal_ratio(void **state)
{
    (void)state;
    /* kappa = 6e-313: the real-root scan's grid size was (size_t)inf */
    slew_exact_nd p = {6e-313, 0.0, 0.1};
    double complex s[8];
    size_t found = 9;
    assert_int_equal(slew_exact_roots_nd(&p, 4, s, 8, &found, NULL),
                     SLEW_ERR_RANGE);
    assert_int_equal(found, 0);
    /* a huge damping with a small kappa puts the real root below 1e-300:
     * the search may fail its count but must not overflow the grid */
    p = (slew_exact_nd){1e-290, 0.0, 1e100};
    slew_status st = slew_exact_roots_nd(&p, 2, s, 8, &found, NULL);
    for (size_t i = 0; st == SLEW_OK && i < found; i++)
        assert_true(isfinite(creal(s[i])) && isfinite(cimag(s[i])));
    /* a bound holding more roots than any list */
    p = (slew_exact_nd){1.0, 0.0, 0.0};
    assert_int_equal(slew_exact_roots_below_nd(&p, 1e29, s, (size_t)-1, &found,
                                         NULL),
                     SLEW_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(derived_quantities_are_range_checked),
        cmocka_unit_test(subnormal_fields_are_refused),
        cmocka_unit_test(servo_without_position_gain_is_unsupported),
        cmocka_unit_test(every_model_of_an_extreme_system_is_finite),
        cmocka_unit_test(short_profiles_overflow_cleanly),
        cmocka_unit_test(mode_scales_must_be_representable),
        cmocka_unit_test(exact_roots_refuse_subnormal_ratio),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
