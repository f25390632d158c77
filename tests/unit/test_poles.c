/* Poles from A: conjugate pairs once, sorted by wn, zeta and stability
 * conventions, exact deflation of rigid modes. Hand-made state matrices
 * with known eigenvalues, and the open loops whose rigid mode is a Jordan
 * block. (Poles of every model against mpmath: test_models.c.) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "slew.h"
#include "slew_io.h"
#include "test_util.h"

/* A model shell around a given A: slew_model_poles reads only nstates, A. */
static slew_model shell(double *A, size_t ns)
{
    slew_model m;
    memset(&m, 0, sizeof m);
    m.nstates = ns;
    m.ndof = ns / 2;
    m.A = A;
    return m;
}

static void oscillator_and_real_poles(void **state)
{
    (void)state;
    /* block diag: [0 1; -4 -0.4] (p = -0.2 +- i sqrt(3.96)),
     * [-3 0; 0 -1], and [2] (unstable), column-major 5x5 */
    double A[25] = {0};
    A[0 + 1 * 5] = 1;
    A[1 + 0 * 5] = -4;
    A[1 + 1 * 5] = -0.4;
    A[2 + 2 * 5] = -3;
    A[3 + 3 * 5] = -1;
    A[4 + 4 * 5] = 2;
    slew_model m = shell(A, 5);
    slew_pole p[5];
    size_t n = 0;
    assert_int_equal(slew_model_poles(&m, p, &n), SLEW_OK);
    assert_int_equal(n, 4);
    /* sorted by wn: |-1| = 1, |2| = 2, |p| = 2, |-3| = 3; at equal wn the
     * smaller zeta (the unstable real pole, zeta = -1) first */
    assert_close(p[0].re, -1, 1e-15, 0);
    assert_close(p[0].zeta, 1, 1e-15, 0);
    assert_close(p[1].re, 2, 1e-15, 0);
    assert_close(p[1].zeta, -1, 1e-15, 0);
    assert_close(p[2].re, -0.2, 1e-14, 0);
    assert_close(p[2].im, sqrt(3.96), 1e-14, 0);
    assert_close(p[2].wn, 2, 1e-14, 0);
    assert_close(p[2].zeta, 0.1, 1e-14, 0);
    assert_close(p[3].re, -3, 1e-15, 0);
    assert_close(p[3].im, 0, 0, 0);
}

/* Without friction the open loop's rigid mode is a 2x2 Jordan block at 0:
 * dgeev alone would return it to about sqrt(eps) ||A||, possibly as a
 * spurious unstable pair. The deflation returns two exact zeros, and the
 * undamped flexible modes come out with re = 0 exactly (marginal). */
static void rigid_mode_is_exact(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.cv = 0;
    for (int pinned = 0; pinned < 2; pinned++) {
        slew_model *m = NULL;
        assert_int_equal(
            slew_model_create(&s, pinned ? SLEW_MODEL_OPEN_PINNED
                                         : SLEW_MODEL_OPEN_CLAMPED,
                              6, &m, NULL),
            SLEW_OK);
        slew_pole p[14];
        size_t n = 0;
        assert_int_equal(slew_model_poles(m, p, &n), SLEW_OK);
        assert_int_equal(n, 2 + 6);
        for (size_t i = 0; i < 2; i++) {
            assert_true(p[i].re == 0 && p[i].im == 0 && p[i].wn == 0);
            assert_true(p[i].zeta == 1); /* convention for p = 0 */
        }
        for (size_t i = 2; i < n; i++) {
            assert_true(p[i].re == 0);
            assert_true(p[i].im > p[i - 1].im);
            assert_true(p[i].zeta == 0 && !signbit(p[i].zeta));
        }
        slew_model_free(&m);
    }
    /* with friction: one zero and one real pole -cv N_g^2 / (I_b + J) for
     * the pinned model (uncoupled, Eq. 12) */
    s.cv = 2e-3;
    slew_model *m = NULL;
    assert_int_equal(
        slew_model_create(&s, SLEW_MODEL_OPEN_PINNED, 3, &m, NULL), SLEW_OK);
    slew_pole p[8];
    size_t n = 0;
    assert_int_equal(slew_model_poles(m, p, &n), SLEW_OK);
    assert_int_equal(n, 2 + 3);
    assert_true(p[0].wn == 0);
    assert_close(p[1].re, -2e-3 / (0.135 + 1e-4), 1e-9, 0);
    assert_close(p[1].im, 0, 0, 0);
    slew_model_free(&m);
}

/* Closed loops with damping are strictly stable and every pole of a
 * conjugate pair is listed once. */
static void closed_loops_are_stable(void **state)
{
    (void)state;
    const char *files[] = {"../examples/geared.ini",
                           "../examples/hub-inertia.ini"};
    for (size_t f = 0; f < 2; f++) {
        slew_system s;
        char msg[256];
        assert_int_equal(slew_system_load(files[f], &s, msg, sizeof msg),
                         SLEW_OK);
        for (int k = SLEW_MODEL_CASE1; k <= SLEW_MODEL_SERVO; k++) {
            slew_model *m = NULL;
            assert_int_equal(
                slew_model_create(&s, (slew_model_kind)k, 8, &m, NULL),
                SLEW_OK);
            slew_pole *p = malloc(m->nstates * sizeof *p);
            size_t n = 0;
            assert_int_equal(slew_model_poles(m, p, &n), SLEW_OK);
            size_t total = 0;
            for (size_t i = 0; i < n; i++) {
                assert_true(p[i].re <= 0);
                assert_true(p[i].im >= 0);
                assert_true(i == 0 || p[i].wn >= p[i - 1].wn);
                total += p[i].im > 0 ? 2 : 1;
            }
            assert_int_equal(total, m->nstates);
            free(p);
            slew_model_free(&m);
        }
    }
}

/* Many modes put w_N^2 / w_1^2 ~ 1e10 into A: the light damping of the
 * first modes must survive (no snapping of real parts to 0 by a bound that
 * scales with ||A|| instead of each eigenvalue's own error bound), and agree
 * with a small converged model. */
static void light_damping_survives_many_modes(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *a = NULL, *b = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE1, 40, &a, NULL),
                     SLEW_OK);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE1, 300, &b, NULL),
                     SLEW_OK);
    slew_pole *pa = malloc(a->nstates * sizeof *pa);
    slew_pole *pb = malloc(b->nstates * sizeof *pb);
    size_t na, nb;
    assert_int_equal(slew_model_poles(a, pa, &na), SLEW_OK);
    assert_int_equal(slew_model_poles(b, pb, &nb), SLEW_OK);
    assert_int_equal(nb, 301);
    for (size_t i = 0; i < 3; i++) {
        assert_true(pb[i].re < 0);
        /* 40 modes are converged to ~1e-11; the 300-mode values carry
         * dgeevx errors ~eps w_300 / w_1 ~ 1e-10 relative (more on re) */
        assert_close(pb[i].re, pa[i].re, 1e-7, 0);
        assert_close(pb[i].im, pa[i].im, 1e-9, 0);
    }
    free(pa);
    free(pb);
    slew_model_free(&a);
    slew_model_free(&b);
}

/* Hz conversion */
static void hz(void **state)
{
    (void)state;
    assert_close(SLEW_HZ(2 * M_PI), 1.0, 1e-16, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(oscillator_and_real_poles),
        cmocka_unit_test(rigid_mode_is_exact),
        cmocka_unit_test(closed_loops_are_stable),
        cmocka_unit_test(light_damping_survives_many_modes),
        cmocka_unit_test(hz),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
