/* The exact closed loop of a rig (src/exact_rig.c): the general path
 * against the paper's closed-form one where both apply, its limits (a
 * stiff shaft, a vanishing inductance), what it must report (unstable
 * poles, the rigid mode of Kp = 0, Kelvin-Voigt damping growing as T w / 2)
 * and, in test_rig_reference, the independent mpmath reference
 * tests/ref/rig_exact.json (tests/ref/gen_rig.py). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "exact_rig.h"
#include "slew.h"
#include "slew_analysis.h"
#include "slew_io.h"
#include "test_util.h"

#define NP 10

static double complex pole_c(const slew_pole *p)
{
    return p->re + I * p->im;
}

/* The general path on the paper's system is the closed form's twin. */
static void test_general_matches_closed_form(void **state)
{
    (void)state;
    const double kv[] = {0.0, 0.5, 5.0}, hub[] = {0.0, 0.01}, kp[] = {157.5, 5, 3e3};
    for (size_t a = 0; a < 3; a++)
        for (size_t b = 0; b < 2; b++)
            for (size_t c = 0; c < 3; c++) {
                slew_system s;
                slew_system_default(&s);
                s.Kv = kv[a];
                s.hub_inertia = hub[b];
                s.Kp = kp[c];
                slew_pole p[NP];
                assert_int_equal(slew_exact_poles(&s, NP, p, NULL), SLEW_OK);
                double complex r[NP];
                size_t found = 0, counted = 0;
                assert_int_equal(slew_rig_poles_(&s, NP, 0, r, NP, &found,
                                                 &counted),
                                 SLEW_OK);
                assert_int_equal(found, NP);
                for (int i = 0; i < NP; i++)
                    assert_true(cabs(r[i] - pole_c(&p[i])) <= 2e-13 * p[i].wn);
                const double w[] = {0.3, 6.0, 80.0, 4e3};
                for (int o = 0; o < 6; o++) {
                    double complex H[4];
                    assert_int_equal(slew_exact_freqresp(&s, o, w, 4, H),
                                     SLEW_OK);
                    for (int i = 0; i < 4; i++) {
                        double complex all[SLEW_OUT_COUNT];
                        assert_int_equal(slew_rig_response_(&s, w[i], all),
                                         SLEW_OK);
                        assert_true(cabs(all[o] - H[i]) <=
                                    1e-12 * cabs(H[i]) + 1e-300);
                    }
                }
            }
}

static void poles_of(const slew_system *s, size_t n, slew_pole *p)
{
    size_t counted = 0;
    assert_int_equal(slew_exact_poles(s, n, p, &counted), SLEW_OK);
    assert_int_equal(counted, n);
}

/* A shaft 1e7 times stiffer than the servo, an inductance of 1 nH: the
 * paper's poles to the order of the perturbation. The rig path runs
 * (the feature is present), the base uses the closed form. */
static void test_limits_reproduce_the_paper(void **state)
{
    (void)state;
    slew_system base;
    slew_system_default(&base);
    slew_pole p0[8], p1[8];
    poles_of(&base, 8, p0);
    slew_system s = base;
    s.shaft_stiffness = 1e7 * 7.875;
    poles_of(&s, 8, p1);
    for (int i = 0; i < 8; i++)
        assert_true(cabs(pole_c(&p1[i]) - pole_c(&p0[i])) <= 1e-6 * p0[i].wn);
    s = base;
    s.La = 1e-9;
    poles_of(&s, 8, p1);
    for (int i = 0; i < 8; i++)
        assert_true(cabs(pole_c(&p1[i]) - pole_c(&p0[i])) <= 1e-8 * p0[i].wn);
    /* the responses too */
    const double w[] = {0.5, 30.0, 500.0};
    for (int o = 0; o < 6; o++) {
        double complex h0[3], h1[3];
        assert_int_equal(slew_exact_freqresp(&base, o, w, 3, h0), SLEW_OK);
        assert_int_equal(slew_exact_freqresp(&s, o, w, 3, h1), SLEW_OK);
        for (int i = 0; i < 3; i++)
            assert_true(cabs(h1[i] - h0[i]) <= 1e-6 * cabs(h0[i]));
    }
}

/* Kv < 0 makes the loop unstable: reported as poles with Re > 0, not
 * refused. Kp = 0: the rigid mode at s = 0 first. */
static void test_unstable_and_open_loops(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Kv = -0.3;
    slew_pole p[6];
    poles_of(&s, 6, p);
    for (int i = 0; i < 6; i++)
        assert_true(p[i].re > 0 && p[i].zeta < 0);
    slew_system_default(&s);
    s.Kp = 0;
    poles_of(&s, 6, p);
    assert_true(p[0].wn == 0);
    assert_true(p[1].im == 0 && p[1].re < 0); /* the damped rigid mode */
    s.Kb = s.cv = 0; /* undamped: the double root once, modes on the axis */
    s.payload_mass = 0.1;
    poles_of(&s, 6, p);
    assert_true(p[0].wn == 0);
    for (int i = 1; i < 6; i++)
        assert_true(p[i].re == 0 && p[i].im > 0);
}

/* Undamped, the exact closed loop of a payload rig has the eigenvalues of
 * the spring-hub beam with the payload: two separate implementations
 * (src/exact_rig.c's determinants, src/eigen_payload.c's count and
 * solve) must agree. */
static void test_payload_poles_are_eigenvalues(void **state)
{
    (void)state;
    const double mass[] = {0.05, 0.4}, jp[] = {0, 2e-3}, off[] = {0, 0.1};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            slew_system s;
            slew_system_default(&s);
            s.Kb = s.cv = 0;
            s.hub_inertia = 0.01;
            s.payload_mass = mass[a];
            s.payload_inertia = jp[b];
            s.payload_offset = off[b];
            slew_pole p[8];
            poles_of(&s, 8, p);
            slew_bc bc;
            slew_derived d;
            assert_int_equal(slew_system_bc(&s, &bc), SLEW_OK);
            assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
            assert_true(bc.tip_mass > 0);
            double beta[8];
            assert_int_equal(slew_eigen_roots(&bc, 8, beta), SLEW_OK);
            for (int i = 0; i < 8; i++) {
                assert_true(p[i].re == 0);
                assert_true(fabs(p[i].im * d.tau0 / (beta[i] * beta[i]) - 1) <
                            1e-12);
            }
        }
}

/* Kelvin-Voigt: the damping ratio of mode i tends to T w_i / 2. */
static void test_kelvin_voigt_damping(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Kb = s.cv = 0;
    s.kelvin_voigt = 1e-4;
    slew_pole p[10];
    poles_of(&s, 10, p);
    for (int i = 4; i < 10; i++)
        assert_true(fabs(p[i].zeta / (0.5 * s.kelvin_voigt * p[i].wn) - 1) <
                    0.02);
    /* beyond the circle |s tau0| < 1/(2 T) real roots accumulate at
     * s = -1/T: refused, not miscounted */
    slew_pole big[400];
    assert_int_equal(slew_exact_poles(&s, 400, big, NULL), SLEW_ERR_RANGE);
}

/* [re, im] */
static double complex ref_c(const json_t *pair)
{
    return ref_num(json_array_get(pair, 0)) +
           I * ref_num(json_array_get(pair, 1));
}

/* The independent mpmath reference: poles and responses to 1e-12 (the
 * issue asks 1e-10 and 1e-9; 1e-13 holds today). */
static void test_rig_reference(void **state)
{
    (void)state;
    json_t *ref = load_ref("rig_exact.json");
    const char *key;
    json_t *sj;
    size_t checked = 0;
    json_object_foreach(json_object_get(ref, "systems"), key, sj) {
        char path[256], msg[256];
        snprintf(path, sizeof path, "ref/%s",
                 json_string_value(json_object_get(sj, "file")));
        slew_system s;
        if (slew_system_load(path, &s, msg, sizeof msg) != SLEW_OK) {
            print_error("%s\n", msg);
            fail();
        }
        json_t *rp = json_object_get(sj, "poles_rad_s");
        size_t n = json_array_size(rp);
        slew_pole *p = calloc(n, sizeof *p);
        slew_status st = slew_exact_poles(&s, n, p, NULL);
        if (st != SLEW_OK) {
            print_error("%s: %s\n", key, slew_status_str(st));
            fail();
        }
        for (size_t i = 0; i < n; i++) {
            double complex want = ref_c(json_array_get(rp, i));
            if (!(cabs(pole_c(&p[i]) - want) <= 1e-12 * cabs(want))) {
                print_error("%s pole %zu: %.17g%+.17gi, want %.17g%+.17gi\n",
                            key, i, p[i].re, p[i].im, creal(want), cimag(want));
                fail();
            }
            checked++;
        }
        free(p);
        size_t k;
        json_t *fr;
        json_array_foreach(json_object_get(sj, "responses"), k, fr) {
            double w = ref_num(json_object_get(fr, "w"));
            double complex all[SLEW_OUT_COUNT];
            assert_int_equal(slew_rig_response_(&s, w, all), SLEW_OK);
            for (int o = 0; o < SLEW_OUT_COUNT; o++) {
                json_t *v = json_object_get(fr, slew_output_name(o));
                if (!v)
                    continue;
                double complex want = ref_c(v);
                if (!(cabs(all[o] - want) <= 1e-12 * cabs(want) + 1e-300)) {
                    print_error("%s %s at w = %g: %.17g%+.17gi, want "
                                "%.17g%+.17gi\n", key, slew_output_name(o), w,
                                creal(all[o]), cimag(all[o]), creal(want),
                                cimag(want));
                    fail();
                }
                checked++;
            }
        }
    }
    assert_true(checked >= 100);
    json_decref(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_general_matches_closed_form),
        cmocka_unit_test(test_limits_reproduce_the_paper),
        cmocka_unit_test(test_unstable_and_open_loops),
        cmocka_unit_test(test_payload_poles_are_eigenvalues),
        cmocka_unit_test(test_kelvin_voigt_damping),
        cmocka_unit_test(test_rig_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
