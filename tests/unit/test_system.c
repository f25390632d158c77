/* The physical system: the embedded default, validation of every field,
 * the derived quantities of docs/physics.md §2 and the paper's case. */
#include <math.h>
#include <string.h>

#include "slew.h"
#include "test_util.h"

static void default_system(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    assert_int_equal(slew_system_check(&s, NULL), SLEW_OK);
    slew_derived d;
    assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
    /* by hand: k = 1 * 0.1 * 157.5 / 2 = 7.875 = EI/L, so kL/EI = 1 */
    assert_close(d.k, 7.875, 1e-16, 0);
    assert_close(d.ratio, 1.0, 1e-16, 0);
    assert_int_equal(d.paper_case, 2);
    assert_close(d.b_v, 1e-4 + 0.1 * 0.1 / 2, 1e-15, 0); /* 0.0051 */
    assert_close(d.J, 1e-4, 1e-16, 0);
    assert_close(d.I_b, 0.135, 1e-15, 0);
    assert_close(d.tau0, sqrt(0.405 / 7.875), 1e-15, 0);
    assert_close(d.hub_inertia_nd, 1e-4 / 0.405, 1e-15, 0);
    assert_close(d.damping_nd, 0.0051 / (7.875 * sqrt(0.405 / 7.875)), 1e-15,
                 0);
}

static void geared_with_rate_feedback(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.gear_ratio = 50;
    s.Kv = 2;
    s.hub_inertia = 0.05;
    s.length = 2;
    slew_derived d;
    assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
    /* docs/physics.md §2, each term by hand */
    assert_close(d.k, 50 * 0.1 * 157.5 / 2, 1e-15, 0);
    assert_close(d.b_v, (1e-4 + 0.1 * 0.1 / 2) * 2500 + 50 * 0.1 * 2 / 2.0,
                 1e-15, 0);
    assert_close(d.J, 1e-4 * 2500 + 0.05, 1e-15, 0);
    assert_close(d.I_b, 0.405 * 8 / 3, 1e-15, 0);
    assert_close(d.tau0, 4 * sqrt(0.405 / 7.875), 1e-15, 0);
    assert_close(d.ratio, d.k * 2 / 7.875, 1e-15, 0);
    assert_close(d.hub_inertia_nd, d.J / (0.405 * 8), 1e-15, 0);
    assert_close(d.damping_nd, d.b_v * 2 / (7.875 * d.tau0), 1e-15, 0);
    assert_int_equal(d.paper_case, 1);
}

static void paper_case_boundaries(void **state)
{
    (void)state;
    assert_int_equal(slew_paper_case(INFINITY), 1);
    assert_int_equal(slew_paper_case(10.000001), 1);
    assert_int_equal(slew_paper_case(10.0), 2);
    assert_int_equal(slew_paper_case(1.0), 2);
    assert_int_equal(slew_paper_case(0.999999), 3);
    assert_int_equal(slew_paper_case(0.0), 3);
}

static void every_field_is_checked(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        size_t off;
        int zero_ok; /* 2: any finite value is fine (the first is -1) */
    } f[] = {
        {"length", offsetof(slew_system, length), 0},
        {"EI", offsetof(slew_system, EI), 0},
        {"rho", offsetof(slew_system, rho), 0},
        {"Kt", offsetof(slew_system, Kt), 0},
        {"Kb", offsetof(slew_system, Kb), 1},
        {"Ra", offsetof(slew_system, Ra), 0},
        {"Im", offsetof(slew_system, Im), 1},
        {"cv", offsetof(slew_system, cv), 1},
        {"gear_ratio", offsetof(slew_system, gear_ratio), 0},
        {"hub_inertia", offsetof(slew_system, hub_inertia), 1},
        {"Kp", offsetof(slew_system, Kp), 1},
        {"Kv", offsetof(slew_system, Kv), 2},
        {"payload_mass", offsetof(slew_system, payload_mass), 1},
        {"payload_inertia", offsetof(slew_system, payload_inertia), 1},
        /* -1 = -length: refused by the bound, which names the field */
        {"payload_offset", offsetof(slew_system, payload_offset), 1},
        {"shaft_stiffness", offsetof(slew_system, shaft_stiffness), 1},
        {"kelvin_voigt", offsetof(slew_system, kelvin_voigt), 1},
        {"modal_damping", offsetof(slew_system, modal_damping), 1},
        {"La", offsetof(slew_system, La), 1},
        {"gauge_at", offsetof(slew_system, gauge_at), 1},
        {"thickness", offsetof(slew_system, thickness), 1},
    };
    const double bad[] = {-1.0, NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        for (size_t b = 0; b < 5; b++) {
            slew_system s;
            slew_system_default(&s);
            double v = b < 4 ? bad[b] : 0.0;
            memcpy((char *)&s + f[i].off, &v, sizeof v);
            const char *which = NULL;
            slew_status st = slew_system_check(&s, &which);
            if ((b == 4 && f[i].zero_ok) || (b == 0 && f[i].zero_ok == 2)) {
                assert_int_equal(st, SLEW_OK);
                continue;
            }
            assert_int_equal(st, SLEW_ERR_ARG);
            assert_non_null(which);
            assert_int_equal(strncmp(which, f[i].name, strlen(f[i].name)), 0);
            slew_derived d;
            assert_int_equal(slew_system_derive(&s, &d), SLEW_ERR_ARG);
        }
    }
    assert_int_equal(slew_system_check(NULL, NULL), SLEW_ERR_ARG);
    slew_system s;
    slew_system_default(&s);
    assert_int_equal(slew_system_derive(&s, NULL), SLEW_ERR_ARG);
    /* fine one by one, not together */
    s.length = 1e200;
    s.rho = 1e200;
    const char *which = NULL;
    assert_int_equal(slew_system_check(&s, &which), SLEW_ERR_RANGE);
    assert_non_null(which);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(default_system),
        cmocka_unit_test(geared_with_rate_feedback),
        cmocka_unit_test(paper_case_boundaries),
        cmocka_unit_test(every_field_is_checked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
