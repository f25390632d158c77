/* Input shaping (src/analysis/shape.c, the shaped profile in src/sim.c
 * and src/analysis/exact_time.c): the shapers and their sensitivity
 * curves against the textbook closed forms, the exact stepping of a
 * shaped profile whose copies start between samples, and the vibration
 * a shaped step leaves on the exact system and an 8-mode servo model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "slew.h"
#include "slew_analysis.h"
#include "test_util.h"

static slew_pole undamped(double w)
{
    return slew_pole_make(0, w);
}

/* Undamped shapers: impulses and curves in closed form (r = w / w0):
 * ZV |cos(pi r / 2)|, ZVD cos^2(pi r / 2), EI |(1-V)/2 + (1+V)/2 cos(pi r)|. */
static void test_undamped_closed_forms(void **state)
{
    (void)state;
    const double w0 = 10, V = SLEW_SHAPER_EI_VTOL;
    slew_pole p = undamped(w0);
    slew_shaper zv, zvd, ei;
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_ZV, &p, 1, &zv), SLEW_OK);
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_ZVD, &p, 1, &zvd), SLEW_OK);
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_EI, &p, 1, &ei), SLEW_OK);
    assert_int_equal(zv.n, 2);
    assert_int_equal(zvd.n, 3);
    assert_int_equal(ei.n, 3);
    assert_close(zv.t[1], M_PI / w0, 1e-15, 0);
    assert_close(zvd.t[2], 2 * M_PI / w0, 1e-15, 0);
    assert_close(zv.a[0], 0.5, 1e-15, 0);
    assert_close(zvd.a[1], 0.5, 1e-15, 0);
    assert_close(ei.a[0], (1 + V) / 4, 1e-15, 0);
    assert_close(ei.a[1], (1 - V) / 2, 1e-15, 0);
    for (double r = 0.7; r <= 1.3001; r += 0.01) {
        double c = cos(M_PI * r / 2);
        assert_close(slew_shaper_residual(&zv, r * w0, 0), fabs(c), 1e-12,
                     1e-14);
        assert_close(slew_shaper_residual(&zvd, r * w0, 0), c * c, 1e-12,
                     1e-14);
        assert_close(slew_shaper_residual(&ei, r * w0, 0),
                     fabs((1 - V) / 2 + (1 + V) / 2 * cos(M_PI * r)), 1e-12,
                     1e-14);
    }
    /* EI: V at the design frequency, below V on a wider band than ZVD's
     * below V (the point of being extra-insensitive) */
    assert_close(slew_shaper_residual(&ei, w0, 0), V, 1e-12, 0);
    double band_zvd = 0, band_ei = 0;
    for (double r = 0.5; r <= 1.5; r += 1e-4) {
        band_zvd += slew_shaper_residual(&zvd, r * w0, 0) <= V ? 1e-4 : 0;
        band_ei += slew_shaper_residual(&ei, r * w0, 0) <= V ? 1e-4 : 0;
    }
    assert_true(band_ei > 1.3 * band_zvd);
}

/* Damped modes: zero residual at the design pole, ZVD also flat there;
 * several modes: the convolution cancels each. */
static void test_damped_and_convolved(void **state)
{
    (void)state;
    slew_pole p[2] = {slew_pole_make(-0.3, 6.0), slew_pole_make(-2.0, 70.0)};
    for (int k = 0; k < 3; k++) {
        slew_shaper sh;
        assert_int_equal(slew_shaper_design((slew_shaper_kind)k, p, 2, &sh),
                         SLEW_OK);
        double sum = 0;
        for (size_t i = 0; i < sh.n; i++) {
            sum += sh.a[i];
            assert_true(sh.a[i] > 0);
            if (i)
                assert_true(sh.t[i] > sh.t[i - 1]);
        }
        assert_close(sum, 1, 1e-14, 0);
        for (int m = 0; m < 2; m++) {
            double v = slew_shaper_residual(&sh, p[m].wn, p[m].zeta);
            assert_true(k == SLEW_SHAPER_EI ? v < SLEW_SHAPER_EI_VTOL : v < 1e-13);
        }
        if (k == SLEW_SHAPER_ZVD) {
            double h = 1e-4 * p[0].wn;
            double d = (slew_shaper_residual(&sh, p[0].wn + h, p[0].zeta) -
                        slew_shaper_residual(&sh, p[0].wn - h, p[0].zeta)) /
                       (2 * h);
            assert_true(fabs(d) * p[0].wn < 1e-6);
        }
    }
    slew_shaper sh;
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_ZV, p, 0, &sh),
                     SLEW_ERR_ARG);
    slew_pole real = slew_pole_make(-3, 0);
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_ZV, &real, 1, &sh),
                     SLEW_ERR_ARG);
}

static double *run_shaped(const slew_model *m, slew_profile prof,
                          const slew_shaper *sh, double dt, size_t n)
{
    slew_sim *sim = NULL;
    assert_int_equal(slew_sim_create_shaped(m, &prof, sh->t, sh->a, sh->n, dt,
                                            NULL, SLEW_SIM_AUTO, &sim),
                     SLEW_OK);
    double *y = malloc(n * SLEW_OUT_COUNT * sizeof *y);
    assert_non_null(y);
    assert_int_equal(slew_sim_run(sim, n, NULL, NULL, y, NULL), SLEW_OK);
    slew_sim_free(&sim);
    return y;
}

/* The shaped profile is stepped exactly: copies starting and ending
 * between samples give the same samples at dt and at dt / 7, and copies
 * on the samples give the superposition of shifted unshaped runs. */
static void test_sim_steps_shaped_exactly(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 8, &m, NULL),
                     SLEW_OK);
    slew_shaper sh;
    slew_pole p[2] = {slew_pole_make(-0.0123, 6.8654),
                      slew_pole_make(-0.15, 71.45)};
    assert_int_equal(slew_shaper_design(SLEW_SHAPER_ZVD, p, 2, &sh), SLEW_OK);
    /* step and ramp: exact under the hold; the cycloid within its hold
     * error (dt^4 max|u''''| / 384 per unit input, times the loop's gain) */
    const slew_profile_kind kinds[] = {SLEW_PROFILE_STEP, SLEW_PROFILE_RAMP,
                                       SLEW_PROFILE_CYCLOIDAL};
    const double tol[] = {1e-11, 1e-11, 1e-5};
    const double dt = 0.004;
    const size_t n = 400;
    for (int k = 0; k < 3; k++) {
        slew_profile prof = {kinds[k], 1.0, 0.137};
        double *a = run_shaped(m, prof, &sh, dt, n);
        double *b = run_shaped(m, prof, &sh, dt / 7, 7 * (n - 1) + 1);
        for (size_t i = 0; i < n; i++)
            for (int o = 0; o < 3; o++)
                assert_close(a[i * SLEW_OUT_COUNT + o],
                             b[7 * i * SLEW_OUT_COUNT + o], 0, tol[k]);
        free(a);
        free(b);
    }
    /* on the grid: the superposition of shifted runs (a ramp, exact under
     * the hold: a cycloid's copies would be held on different substeps) */
    slew_shaper grid = {.n = 3, .t = {0, 10 * dt, 25 * dt},
                        .a = {0.2, 0.5, 0.3}};
    slew_profile prof = {SLEW_PROFILE_RAMP, 1.0, 0.137};
    double *a = run_shaped(m, prof, &grid, dt, n);
    slew_shaper one = {.n = 1, .t = {0}, .a = {1}};
    double *u = run_shaped(m, prof, &one, dt, n);
    for (size_t i = 0; i < n; i++) {
        double want = 0;
        for (int c = 0; c < 3; c++) {
            size_t sh_k = (size_t)lround(grid.t[c] / dt);
            if (i >= sh_k)
                want += grid.a[c] * u[(i - sh_k) * SLEW_OUT_COUNT];
        }
        assert_close(a[i * SLEW_OUT_COUNT], want, 1e-10, 1e-12);
    }
    free(a);
    free(u);
    slew_model_free(&m);
}

static double residual(const slew_system *s, const slew_model_choice *c,
                       const slew_shaper *sh)
{
    slew_time_spec spec = {.modes = 8,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = 20, .dt = 0.002, .choices = c,
                           .nchoices = 1, .shaper = sh};
    slew_time_response *r = NULL;
    slew_detail det;
    slew_status st = slew_analysis_time(s, &spec, NULL, &r, &det);
    if (st != SLEW_OK)
        print_error("%s\n", det.text);
    assert_int_equal(st, SLEW_OK);
    assert_true(r->series[0].metrics.have & SLEW_METRIC_RESIDUAL);
    double v = r->series[0].metrics.residual_tip;
    slew_time_response_free(&r);
    return v;
}

/* A ZVD-shaped step on the default system: cancelling modes 1 and 2
 * takes the residual tip vibration down more than tenfold (modes 3 and
 * 4, which a step's nine jumps still excite, ring on); cancelling modes 1
 * to 4 leaves below 1 % of the unshaped step's, on the exact system and
 * on an 8-mode servo model alike. */
static void test_zvd_step_residual(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    const slew_model_choice models[2] = {{1, SLEW_MODEL_SERVO},
                                         {0, SLEW_MODEL_SERVO}};
    const size_t two[2] = {1, 2}, four[4] = {1, 2, 3, 4};
    slew_shaper sh2, sh4;
    slew_detail det;
    assert_int_equal(slew_analysis_shaper(&s, SLEW_SHAPER_ZVD, two, 2, &sh2,
                                          &det),
                     SLEW_OK);
    assert_int_equal(slew_analysis_shaper(&s, SLEW_SHAPER_ZVD, four, 4, &sh4,
                                          &det),
                     SLEW_OK);
    for (int k = 0; k < 2; k++) {
        double v0 = residual(&s, &models[k], NULL);
        double v2 = residual(&s, &models[k], &sh2);
        double v4 = residual(&s, &models[k], &sh4);
        assert_true(v2 < 0.1 * v0);
        if (!(v4 < 0.01 * v0)) {
            print_error("model %d: residual %.3g of the unshaped %.3g\n", k,
                        v4, v0);
            fail();
        }
    }
    const size_t bad[1] = {100000};
    assert_int_equal(slew_analysis_shaper(&s, SLEW_SHAPER_ZVD, bad, 1, &sh2,
                                          &det),
                     SLEW_ERR_ARG);
}

/* Residual vibration against slew time: the unshaped cycloid leaves the
 * first mode at rest at 2, 3 and 4 of its damped periods (slew shape's
 * cycloid_zero_durations, evenly spaced: every other point of a 5-point
 * grid), its residual there a few percent of the points between (the
 * first mode's damping and the higher modes keep it off zero); the
 * shaped slews stay below the unshaped one at a short slew time. */
static void test_slew_times(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    size_t mode = 1;
    slew_shaper sh;
    assert_int_equal(slew_analysis_shaper(&sys, SLEW_SHAPER_ZV, &mode, 1, &sh,
                                          NULL), SLEW_OK);
    const double z0 = 2 * 2 * M_PI / sh.modes[0].im;
    const double z2 = 4 * 2 * M_PI / sh.modes[0].im;
    slew_slew_times *r = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_slew_times(&sys, &mode, 1, z0, z2, 5, &r,
                                              &d), SLEW_OK);
    const size_t cols = 1 + SLEW_SHAPER_KIND_COUNT;
    assert_close(r->duration[2], 3 * 2 * M_PI / sh.modes[0].im, 1e-12, 0);
    for (size_t i = 0; i < 5; i += 2) {
        double zero = r->residual[i * cols];
        double side = r->residual[(i ? i - 1 : 1) * cols];
        assert_true(zero < 0.05 * side);
    }
    slew_slew_times_free(&r);
    assert_int_equal(slew_analysis_slew_times(&sys, &mode, 1, z0 / 8, z0 / 8,
                                              1, &r, &d), SLEW_OK);
    for (size_t k = 1; k < cols; k++)
        assert_true(r->residual[k] < 0.1 * r->residual[0]);
    slew_slew_times_free(&r);
    assert_int_equal(slew_analysis_slew_times(&sys, &mode, 1, 2, 1, 5, &r,
                                              &d), SLEW_ERR_ARG);
    assert_null(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_undamped_closed_forms),
        cmocka_unit_test(test_damped_and_convolved),
        cmocka_unit_test(test_sim_steps_shaped_exactly),
        cmocka_unit_test(test_zvd_step_residual),
        cmocka_unit_test(test_slew_times),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
