/* The open-loop voltage plant (SLEW_MODEL_OPEN_VOLTAGE): it converges to
 * the exact distributed plant (the system with Kp = Kv = 0, back-emf and
 * inductance kept) with every rig feature, its voltage output is its
 * input, and without La the current answers at once, u / Ra. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "slew.h"
#include "slew_io.h"
#include "test_util.h"

static double worst_first(const slew_system *s, size_t modes, size_t npol)
{
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(s, SLEW_MODEL_OPEN_VOLTAGE, modes, &m,
                                       NULL),
                     SLEW_OK);
    slew_pole *mp = malloc(m->nstates * sizeof *mp), ex[8];
    size_t nm = 0;
    assert_int_equal(slew_model_poles(m, mp, &nm), SLEW_OK);
    slew_system open = *s;
    open.Kp = open.Kv = 0;
    assert_int_equal(slew_exact_poles(&open, npol, ex, NULL), SLEW_OK);
    double worst = 0;
    for (size_t i = 0; i < npol; i++) {
        double best = INFINITY;
        for (size_t k = 0; k < nm; k++)
            best = fmin(best, cabs((mp[k].re + I * mp[k].im) -
                                   (ex[i].re + I * ex[i].im)));
        worst = fmax(worst, ex[i].wn > 0 ? best / ex[i].wn : best);
    }
    free(mp);
    slew_model_free(&m);
    return worst;
}

static void test_converges_to_exact(void **state)
{
    (void)state;
    const char *rigs[] = {"ref/rig/payload.ini", "ref/rig/shaft.ini",
                          "ref/rig/inductance.ini", "ref/rig/negative_kv.ini"};
    for (size_t r = 0; r < sizeof rigs / sizeof *rigs; r++) {
        slew_system s;
        char msg[256];
        assert_int_equal(slew_system_load(rigs[r], &s, msg, sizeof msg), SLEW_OK);
        double e4 = worst_first(&s, 4, 4), e16 = worst_first(&s, 16, 4);
        if (!(e16 < 1e-8 && e16 < 1e-3 * e4)) {
            print_error("%s: first poles off by %.2g (4 modes), %.2g (16)\n",
                        rigs[r], e4, e16);
            fail();
        }
    }
}

static void test_outputs(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_OPEN_VOLTAGE, 3, &m, NULL),
                     SLEW_OK);
    assert_false(m->closed_loop);
    assert_true(slew_model_is_open_loop(m->kind));
    assert_int_equal(m->nstates, 2 * m->ndof);
    assert_true(m->Du[SLEW_OUT_VOLTAGE] == 1);
    assert_true(fabs(m->Du[SLEW_OUT_CURRENT] - 1 / s.Ra) < 1e-15);
    for (size_t j = 0; j < m->nstates; j++)
        assert_true(m->C[SLEW_OUT_VOLTAGE + j * SLEW_OUT_COUNT] == 0);
    /* the rigid mode: theta_ref does not exist, the hub drifts */
    slew_pole p[16];
    size_t np;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_true(p[0].wn == 0);
    slew_model_free(&m);
    s.La = 1e-3; /* the current becomes a state */
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_OPEN_VOLTAGE, 3, &m, NULL),
                     SLEW_OK);
    assert_int_equal(m->nstates, 2 * m->ndof + 1);
    assert_true(m->Du[SLEW_OUT_CURRENT] == 0 && m->Du[SLEW_OUT_VOLTAGE] == 1);
    assert_true(fabs(m->Bu[m->nstates - 1] - 1 / s.La) < 1e-9);
    slew_model_free(&m);
    assert_true(slew_model_is_open_loop(SLEW_MODEL_OPEN_PINNED));
    assert_false(slew_model_is_open_loop(SLEW_MODEL_SERVO));
    assert_false(slew_model_is_open_loop(SLEW_MODEL_AUTO));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_converges_to_exact),
        cmocka_unit_test(test_outputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
