/* The benchmark workloads (slew_bench.h) at small sizes: each counts the
 * work it was asked for and its checksum is the one a direct computation
 * of the same work gives; bad specs are refused; the writer's lines are
 * those `slew bench` prints. No timing is checked (only that it is
 * non-negative). */
#include <stdlib.h>

#include "slew_bench.h"
#include "test_util.h"

static void assert_timed(const slew_bench_result *r)
{
    assert_true(r->passes >= 1);
    assert_true(r->seconds >= 0 && isfinite(r->seconds));
    assert_true(r->cpu_seconds >= 0 && isfinite(r->cpu_seconds));
    assert_true(r->cold_seconds >= 0 && isfinite(r->cold_seconds));
    assert_true(isfinite(r->checksum));
}

static void test_eigen(void **state)
{
    (void)state;
    const size_t M = 5, N = 7;
    slew_bench_eigen_spec spec;
    slew_bench_eigen_defaults(&spec);
    assert_int_equal(spec.ratios, 1000);
    assert_int_equal(spec.modes, 1000);
    spec.ratios = M;
    spec.modes = N;
    slew_bench_result r;
    slew_detail d;
    assert_int_equal(slew_bench_eigen(&spec, NULL, NULL, &r, &d), SLEW_OK);
    assert_int_equal(r.kind, SLEW_BENCH_EIGEN);
    assert_int_equal(r.count, M * N);
    assert_int_equal(r.size, M);
    assert_int_equal(r.modes, N);
    assert_true(r.seconds > 0); /* at least the clock's resolution */
    assert_timed(&r);
    /* kL/EI = 1e-3 .. 1e3, log-spaced; the sum of every root */
    double sum = 0.0, beta[7];
    for (size_t i = 0; i < M; i++) {
        slew_bc bc = {.kind = SLEW_BC_SPRING,
                      .ratio = pow(10.0, -3.0 + 6.0 * (double)i / (M - 1))};
        assert_int_equal(slew_eigen_roots(&bc, N, beta), SLEW_OK);
        for (size_t k = 0; k < N; k++)
            sum += beta[k];
    }
    assert_close(r.checksum, sum, 1e-15, 0);

    spec.ratios = 1; /* one ratio: kL/EI = 1e-3 */
    assert_int_equal(slew_bench_eigen(&spec, NULL, NULL, &r, &d), SLEW_OK);
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 1e-3};
    assert_int_equal(slew_eigen_roots(&bc, N, beta), SLEW_OK);
    sum = 0.0;
    for (size_t k = 0; k < N; k++)
        sum += beta[k];
    assert_close(r.checksum, sum, 1e-15, 0);
}

static void test_step(void **state)
{
    (void)state;
    slew_bench_step_spec spec;
    slew_bench_step_defaults(&spec);
    assert_int_equal(spec.modes, 10);
    assert_int_equal(spec.steps, 2000000);
    spec.modes = 2;
    spec.steps = 5000; /* a chunk of 4096 steps and one of 904 */
    slew_bench_result r;
    slew_detail d;
    assert_int_equal(slew_bench_step(&spec, NULL, NULL, &r, &d), SLEW_OK);
    assert_int_equal(r.kind, SLEW_BENCH_STEP);
    assert_int_equal(r.count, 5000);
    assert_timed(&r);

    slew_system sys;
    slew_system_default(&sys);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&sys, SLEW_MODEL_CASE1, 2, &m, NULL),
                     SLEW_OK);
    const slew_profile p = {SLEW_PROFILE_STEP, 1.0, 0.0};
    slew_sim *s = NULL;
    assert_int_equal(slew_sim_create(m, &p, 1e-4, NULL, SLEW_SIM_AUTO, &s),
                     SLEW_OK);
    slew_model_free(&m);
    double *t = malloc(5000 * sizeof *t), *u = malloc(5000 * sizeof *u);
    double *y = malloc(5000 * SLEW_OUT_COUNT * sizeof *y);
    assert_non_null(t);
    assert_non_null(u);
    assert_non_null(y);
    assert_int_equal(slew_sim_run(s, 5000, t, u, y, NULL), SLEW_OK);
    slew_sim_free(&s);
    const double sum = y[4095 * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE] +
                       y[4999 * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE];
    assert_true(sum > 1.0); /* the hub is well on its way to 1 rad */
    assert_close(r.checksum, sum, 1e-14, 0);
    free(t);
    free(u);
    free(y);
}

static void test_locus(void **state)
{
    (void)state;
    slew_bench_locus_spec spec;
    slew_bench_locus_defaults(&spec);
    assert_int_equal(spec.points, 200);
    assert_int_equal(spec.modes, 6);
    spec.points = 6;
    spec.modes = 3;
    slew_bench_result r;
    slew_detail d;
    assert_int_equal(slew_bench_locus(&spec, NULL, NULL, &r, &d), SLEW_OK);
    assert_int_equal(r.kind, SLEW_BENCH_LOCUS);
    assert_int_equal(r.size, 6);
    assert_int_equal(r.modes, 3);
    assert_timed(&r);

    slew_system sys;
    slew_system_default(&sys);
    slew_model_choice ex = {1, SLEW_MODEL_AUTO};
    slew_locus *l = NULL;
    assert_int_equal(slew_analysis_locus(&sys, SLEW_LOCUS_KP, 0.5, 5.0, 6, &ex,
                                         1, 3, NULL, &l, &d),
                     SLEW_OK);
    assert_int_equal(r.count, l->nvalues);
    assert_true(l->nvalues >= 6);
    double sum = 0.0;
    const slew_locus_series *sr = &l->series[0];
    for (size_t i = 0; i < l->nvalues * sr->npoles; i++)
        sum += sr->poles[i].re + sr->poles[i].im;
    assert_close(r.checksum, sum, 1e-15, 0);
    slew_locus_free(&l);
}

static void test_sim(void **state)
{
    (void)state;
    slew_bench_sim_spec spec;
    slew_bench_sim_defaults(&spec);
    slew_nlsim_spec nl;
    slew_nlsim_spec_default(&nl);
    assert_int_equal(spec.modes, 10);
    assert_true(spec.rtol == nl.rtol);
    assert_int_equal(spec.integrator, SLEW_NLSIM_AUTO);
    spec.modes = 2;
    slew_bench_result r;
    slew_detail d;
    assert_int_equal(slew_bench_sim(&spec, NULL, NULL, &r, &d), SLEW_OK);
    assert_int_equal(r.kind, SLEW_BENCH_SIM);
    assert_timed(&r);
    assert_true(r.sim.exact);
    assert_true(r.sim.events > 0); /* the hub sticks and slips */

    slew_system sys;
    slew_system_default(&sys);
    sys.friction_static = 0.05;
    sys.friction_coulomb = 0.03;
    sys.vmax = 20;
    nl.modes = 2;
    nl.profile = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1.0};
    nl.tend = 10;
    nl.dt = 0.01;
    slew_time_response *tr = NULL;
    slew_nlsim_stats st;
    assert_int_equal(slew_analysis_nlsim(&sys, &nl, NULL, &tr, &st, &d),
                     SLEW_OK);
    assert_int_equal(r.count, st.steps);
    assert_int_equal(r.sim.events, st.events);
    assert_int_equal(tr->samples, 1001);
    double sum = 0.0;
    for (size_t k = 0; k < tr->samples; k++)
        sum += tr->series[0].y[k * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE];
    assert_close(r.checksum, sum, 1e-15, 0);
    slew_time_response_free(&tr);
}

static void test_bad_specs(void **state)
{
    (void)state;
    slew_bench_result r;
    slew_detail d = {{0}};
    slew_bench_eigen_spec e = {.ratios = 0, .modes = 3};
    assert_int_equal(slew_bench_eigen(&e, NULL, NULL, &r, &d), SLEW_ERR_ARG);
    assert_true(d.text[0] != '\0');
    slew_bench_step_spec s = {.modes = 2, .steps = 0};
    assert_int_equal(slew_bench_step(&s, NULL, NULL, &r, &d), SLEW_ERR_ARG);
    slew_bench_locus_spec l = {.points = 5, .modes = 2, .from = 3, .to = 3};
    assert_int_equal(slew_bench_locus(&l, NULL, NULL, &r, &d), SLEW_ERR_ARG);
    slew_bench_sim_spec m;
    slew_bench_sim_defaults(&m);
    m.modes = 0; /* refused by the simulation, named in detail */
    d.text[0] = '\0';
    assert_int_equal(slew_bench_sim(&m, NULL, NULL, &r, &d), SLEW_ERR_ARG);
    assert_true(d.text[0] != '\0');
    assert_int_equal(r.count, 0);
    assert_int_equal(slew_bench_eigen(NULL, NULL, NULL, &r, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_write_bench(stdout, NULL, SLEW_FORMAT_TABLE),
                     SLEW_ERR_ARG);
}

/* What the writer prints for r in fmt, into buf. */
static void written(const slew_bench_result *r, slew_format fmt, char *buf,
                    size_t len)
{
    FILE *fp = fmemopen(buf, len, "w");
    assert_non_null(fp);
    assert_int_equal(slew_write_bench(fp, r, fmt), SLEW_OK);
    assert_int_equal(fclose(fp), 0);
}

static void test_writer(void **state)
{
    (void)state;
    char buf[1024];
    slew_bench_result r = {.kind = SLEW_BENCH_EIGEN, .size = 100, .modes = 100,
                           .count = 10000, .passes = 3, .seconds = 0.5,
                           .checksum = 1564101.073586157756};
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_string_equal(buf, "roots=10000 seconds=0.500000 roots_per_s=20000 "
                             "checksum=1564101.073586157756\n");
    written(&r, SLEW_FORMAT_CSV, buf, sizeof buf);
    assert_string_equal(buf, "roots,seconds,roots_per_s,checksum\n"
                             "10000,0.500000,20000,1564101.073586157756\n");
    written(&r, SLEW_FORMAT_JSON, buf, sizeof buf);
    assert_string_equal(buf, "{\n \"roots\": 10000,\n \"seconds\": 0.5,\n"
                             " \"roots_per_s\": 20000.0,\n"
                             " \"checksum\": 1564101.0735861578\n}\n");

    r = (slew_bench_result){.kind = SLEW_BENCH_STEP, .count = 20000,
                            .seconds = 0.002};
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_string_equal(buf, "steps=20000 seconds=0.002000 steps_per_s=10000000\n");
    r.seconds = 0; /* a zero time: rate 0, never inf */
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_string_equal(buf, "steps=20000 seconds=0.000000 steps_per_s=0\n");

    r = (slew_bench_result){.kind = SLEW_BENCH_LOCUS, .size = 200, .modes = 6,
                            .count = 212, .cold_seconds = 0.0145,
                            .seconds = 0.0158};
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_string_equal(buf, "points=200 values=212 poles=6 cold=0.014500 "
                             "seconds=0.015800\n");

    r = (slew_bench_result){.kind = SLEW_BENCH_SIM, .seconds = 0.05,
                            .cpu_seconds = 0.04};
    r.sim = (slew_nlsim_stats){.exact = 1, .steps = 2204, .events = 146,
                               .rhs_evals = 9554, .exact_steps = 41872,
                               .handoffs = 146, .maps = 172};
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_string_equal(buf, "path=exact seconds=0.050000 cpu_seconds=0.040000 "
                             "steps=2204 steps_per_s=44080 events=146 "
                             "events_per_s=2920 rhs=9554 exact_steps=41872 "
                             "handoffs=146 maps=172\n");
    r.sim.exact = 0;
    written(&r, SLEW_FORMAT_TABLE, buf, sizeof buf);
    assert_true(strncmp(buf, "path=cvode ", 11) == 0);

    r.checksum = NAN; /* JSON refuses a non-finite number */
    r.kind = SLEW_BENCH_EIGEN;
    FILE *fp = fmemopen(buf, sizeof buf, "w");
    assert_non_null(fp);
    assert_int_equal(slew_write_bench(fp, &r, SLEW_FORMAT_JSON), SLEW_ERR_RANGE);
    fclose(fp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eigen),     cmocka_unit_test(test_step),
        cmocka_unit_test(test_locus),     cmocka_unit_test(test_sim),
        cmocka_unit_test(test_bad_specs), cmocka_unit_test(test_writer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
