/* Root loci (slew_analysis_locus): every value's branches are the exact
 * poles there, branches move continuously, the instability boundary of a
 * negative Kv is where the hub damper vanishes (then the exact loop is
 * conservative), and the best damping is a maximum. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "slew_analysis.h"
#include "test_util.h"

static double complex pc(const slew_pole *p)
{
    return p->re + I * p->im;
}

static void test_branches_are_the_poles(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model_choice ex = {1, SLEW_MODEL_AUTO};
    slew_locus *l = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KP, 1, 3000, 25, &ex, 1,
                                         4, NULL, &l, &d),
                     SLEW_OK);
    const slew_locus_series *sr = &l->series[0];
    assert_true(l->nvalues >= 25);
    for (size_t v = 0; v < l->nvalues; v++) {
        if (v > 0)
            assert_true(l->values[v] > l->values[v - 1]);
        slew_system t = s;
        t.Kp = l->values[v];
        slew_pole p[4];
        assert_int_equal(slew_exact_poles(&t, 4, p, NULL), SLEW_OK);
        /* each exact pole is a branch, each branch an exact pole */
        for (int i = 0; i < 4; i++) {
            double best = INFINITY;
            for (size_t b = 0; b < sr->npoles; b++)
                best = fmin(best, cabs(pc(&sr->poles[v * sr->npoles + b]) - pc(&p[i])));
            assert_true(best <= 1e-12 * p[i].wn);
        }
        /* continuity: no branch jumps further than its neighbours are */
        if (v > 0)
            for (size_t b = 0; b < sr->npoles; b++) {
                double complex a = pc(&sr->poles[(v - 1) * sr->npoles + b]);
                double complex c = pc(&sr->poles[v * sr->npoles + b]);
                for (size_t o = 0; o < sr->npoles; o++)
                    if (o != b)
                        assert_true(cabs(c - a) <
                                    cabs(pc(&sr->poles[(v - 1) * sr->npoles + o]) - a));
            }
    }
    /* the branches start sorted by modulus */
    for (size_t b = 1; b < sr->npoles; b++)
        assert_true(sr->poles[b].wn >= sr->poles[b - 1].wn);
    slew_locus_free(&l);
    assert_null(l);
}

static void test_negative_kv_boundary(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model_choice ch[2] = {{1, SLEW_MODEL_AUTO}, {0, SLEW_MODEL_SERVO}};
    slew_locus *l = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KV, -1, 1, 21, ch, 2, 3,
                                         NULL, &l, &d),
                     SLEW_OK);
    assert_int_equal(l->nseries, 2);
    assert_true(l->unstable);
    assert_true(l->unstable_from == -1);
    /* b_v = (cv + Kb Kt / Ra) N^2 + N Kt Kv / Ra = 0 */
    double kv0 = -(s.cv + s.Kb * s.Kt / s.Ra) * s.gear_ratio * s.Ra / s.Kt;
    assert_true(fabs(l->unstable_to - kv0) < 1e-9);
    /* the best damping: more than just beside it */
    slew_system t = s;
    double complex z = pc(&l->series[0].poles[l->flex_branch]);
    (void)z;
    for (int side = -1; side <= 1; side += 2) {
        t.Kv = l->best_value + side * 0.01 * (fabs(l->best_value) + 0.1);
        if (t.Kv > 1 || t.Kv < -1)
            continue;
        slew_pole p[3];
        assert_int_equal(slew_exact_poles(&t, 3, p, NULL), SLEW_OK);
        double zeta = -INFINITY;
        for (int i = 0; i < 3; i++)
            if (fabs(p[i].wn - l->series[0].poles[l->flex_branch].wn) <
                0.5 * p[i].wn)
                zeta = fmax(zeta, p[i].zeta);
        assert_true(zeta <= l->best_zeta + 1e-12);
    }
    slew_locus_free(&l);
}

static void test_bad_loci(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model_choice ex = {1, SLEW_MODEL_AUTO}, open = {0, SLEW_MODEL_OPEN_PINNED};
    slew_locus *l = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KP, 2, 1, 5, &ex, 1, 3,
                                         NULL, &l, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KP, -1, 1, 5, &ex, 1, 3,
                                         NULL, &l, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KP, 1, 2, 1, &ex, 1, 3,
                                         NULL, &l, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_analysis_locus(&s, SLEW_LOCUS_KP, 1, 2, 5, &open, 1, 3,
                                         NULL, &l, &d), SLEW_ERR_ARG);
    assert_null(l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_branches_are_the_poles),
        cmocka_unit_test(test_negative_kv_boundary),
        cmocka_unit_test(test_bad_loci),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
