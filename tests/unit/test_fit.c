/* Calibration (slew_fit.h) against the synthetic measurements of
 * tests/ref/gen_fit.py (mpmath, the exact rig's response): recovery from
 * starts 30 % off, the 3-standard-error property under 1 % noise, the
 * time-record fit, unidentifiable pairs reported as such, and the files:
 * the CSV readers' messages and the rewritten system file. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "slew_fit.h"
#include "slew_io.h"
#include "slew_sweep.h"
#include "test_util.h"

static slew_output signal_of(const char *s)
{
    slew_output o;
    if (slew_output_parse(s, &o) != SLEW_OK)
        fail_msg("unknown signal %s", s);
    return o;
}

/* Runs the fit of case `name` of ref/fit.json (its start file, data and
 * free keys); *c receives the case's JSON (borrowed from *root). */
static slew_fit *run_case(const char *name, json_t **root, json_t **c,
                          const slew_fit_settings *custom)
{
    *root = load_ref("fit.json");
    *c = json_object_get(json_object_get(*root, "cases"), name);
    assert_non_null(*c);
    const char *dir = json_string_value(json_object_get(*c, "dir"));
    char path[256], msg[512];
    slew_system start;
    snprintf(path, sizeof path, "ref/%s/start.ini", dir);
    assert_int_equal(slew_system_load(path, &start, msg, sizeof msg), SLEW_OK);
    json_t *free_keys = json_object_get(*c, "free");
    size_t keys[SLEW_FIT_MAX_FREE], nk = json_array_size(free_keys);
    for (size_t j = 0; j < nk; j++)
        assert_int_equal(
            slew_system_key_find(
                json_string_value(json_array_get(free_keys, j)), &keys[j]),
            SLEW_OK);
    slew_fit_settings set;
    slew_fit_defaults(&set);
    if (custom)
        set = *custom;
    set.output = signal_of(json_string_value(json_object_get(*c, "signal")));
    slew_fit_file *data = NULL;
    slew_fit *f = NULL;
    slew_detail detail;
    int time = json_object_get(*c, "profile") != NULL;
    snprintf(path, sizeof path, "ref/%s/%s", dir,
             time ? "response.csv" : "frf.csv");
    if (time) {
        assert_int_equal(slew_fit_read_time(path, &data, msg, sizeof msg),
                         SLEW_OK);
        slew_fit_time_data d = {data->n, data->x, data->y,
                                {SLEW_PROFILE_STEP, 1.0, 1.0}};
        assert_int_equal(slew_fit_time(&start, keys, nk, &d, &set, &f,
                                       &detail), SLEW_OK);
    } else {
        assert_int_equal(slew_fit_read_frf(path, &data, msg, sizeof msg),
                         SLEW_OK);
        slew_fit_frf_data d = {data->n, data->x, data->H};
        slew_status st = slew_fit_frf(&start, keys, nk, &d, &set, &f, &detail);
        if (st != SLEW_OK)
            fail_msg("%s: %s", name, detail.text);
    }
    slew_fit_file_free(&data);
    assert_int_equal(f->nfree, nk);
    for (size_t j = 0; j < nk; j++)
        assert_true(f->params[j].start ==
                    json_real_value(json_array_get(json_object_get(*c,
                                                                   "start"),
                                                   j)));
    return f;
}

static double truth(json_t *c, size_t j)
{
    return json_real_value(json_array_get(json_object_get(c, "truth"), j));
}

/* Noise-free data: every key back to 1e-6 relative from 30 % off. */
static void recover(const char *name, double tol)
{
    json_t *root, *c;
    slew_fit *f = run_case(name, &root, &c, NULL);
    assert_true(f->converged);
    assert_int_equal(f->nunidentifiable, 0);
    for (size_t j = 0; j < f->nfree; j++) {
        assert_close(f->params[j].value, truth(c, j), tol, 0);
        assert_true(f->params[j].have_stderr);
        assert_true(fabs(f->params[j].start / truth(c, j) - 1) > 0.29);
    }
    assert_true(!f->time_domain || f->exact_poles > 0);
    slew_fit_free(&f);
    json_decref(root);
}

static void test_recover_two(void **state)
{
    (void)state;
    recover("base2", 1e-6);
}

static void test_recover_three(void **state)
{
    (void)state;
    recover("payload3", 1e-6);
}

static void test_recover_four(void **state)
{
    (void)state;
    recover("shaft4", 1e-6);
}

/* The free-decay record: EI and the Kelvin-Voigt damping of the beam from
 * the tip's ringing after a step, on the exact model (its poles and
 * residues, as the reference's): no truncation bias, so 1e-9 (the servo
 * model at 24 modes reached 1e-6; the exact one lands within 2e-11). */
static void test_recover_time(void **state)
{
    (void)state;
    recover("decay", 1e-9);
}

/* A fitted modal damping exists in the truncated models only: the time
 * fit takes the servo model for it (exact_poles 0) and still converges,
 * EI near the truth (the modal damping stands in for Kelvin-Voigt's). */
static void test_time_modal_damping_on_servo(void **state)
{
    (void)state;
    char msg[512];
    slew_system start;
    assert_int_equal(slew_system_load("ref/fit/decay/start.ini", &start, msg,
                                      sizeof msg), SLEW_OK);
    start.kelvin_voigt = 0;
    start.modal_damping = 1e-3;
    slew_fit_file *data = NULL;
    assert_int_equal(slew_fit_read_time("ref/fit/decay/response.csv", &data,
                                        msg, sizeof msg), SLEW_OK);
    slew_fit_time_data d = {data->n, data->x, data->y,
                            {SLEW_PROFILE_STEP, 1.0, 1.0}};
    size_t keys[2];
    assert_int_equal(slew_system_key_find("EI", &keys[0]), SLEW_OK);
    assert_int_equal(slew_system_key_find("modal_damping", &keys[1]), SLEW_OK);
    slew_fit_settings set;
    slew_fit_defaults(&set);
    set.output = SLEW_OUT_TIP_DEFLECTION;
    slew_fit *f = NULL;
    slew_detail detail;
    assert_int_equal(slew_fit_time(&start, keys, 2, &d, &set, &f, &detail),
                     SLEW_OK);
    assert_int_equal(f->exact_poles, 0);
    assert_true(f->converged);
    assert_close(f->params[0].value, 0.28, 0.05, 0);
    slew_fit_free(&f);
    slew_fit_file_free(&data);
}

/* Without the coarse step and the continuation the 4-key start does not
 * reach the truth: the global step is what makes it converge. */
static void test_global_step_matters(void **state)
{
    (void)state;
    json_t *root, *c;
    slew_fit_settings set;
    slew_fit_defaults(&set);
    set.global_step = 0;
    slew_fit *f = run_case("shaft4", &root, &c, &set);
    assert_true(f->residual_rms > 1e-3);
    slew_fit_free(&f);
    json_decref(root);
}

/* 1 % complex noise: over six seeds every key within 3 reported standard
 * errors of the truth, and the residual rms near the noise's 1 %. */
static void test_noise_within_three_se(void **state)
{
    (void)state;
    for (int seed = 1; seed <= 6; seed++) {
        char name[16];
        snprintf(name, sizeof name, "noise%d", seed);
        json_t *root, *c;
        slew_fit *f = run_case(name, &root, &c, NULL);
        assert_true(f->converged);
        assert_int_equal(f->nunidentifiable, 0);
        assert_true(f->residual_rms > 0.006 && f->residual_rms < 0.008);
        for (size_t j = 0; j < f->nfree; j++) {
            const slew_fit_param *q = &f->params[j];
            assert_true(q->have_stderr && q->stderr_ > 0);
            double z = (q->value - truth(c, j)) / q->stderr_;
            if (!(fabs(z) < 3))
                fail_msg("%s %s: %g is %.2f standard errors from %g", name,
                         q->name, q->value, z, truth(c, j));
        }
        for (size_t a = 0; a < f->nfree; a++)
            assert_true(f->correlation[a * f->nfree + a] == 1.0);
        slew_fit_free(&f);
        json_decref(root);
    }
}

/* Kt and Ra enter the hub angle as Kt/Ra only; EI and rho of a beam on a
 * stiff servo as EI/rho only: reported as unidentifiable (no standard
 * errors, the combination with equal log exponents, |correlation| ~ 1),
 * while the ratio the data do see is right. */
static void unidentifiable(const char *name)
{
    json_t *root, *c;
    slew_fit *f = run_case(name, &root, &c, NULL);
    assert_int_equal(f->nunidentifiable, 1);
    const slew_fit_combination *u = &f->unidentifiable[0];
    assert_close(fabs(u->dir[0]), sqrt(0.5), 1e-3, 0);
    assert_close(u->dir[1], u->dir[0], 1e-3, 0);
    assert_true(!f->params[0].have_stderr && !f->params[1].have_stderr);
    assert_true(fabs(f->correlation[1]) > 0.999);
    assert_close(f->params[0].value / f->params[1].value,
                 truth(c, 0) / truth(c, 1), 1e-3, 0);
    slew_fit_free(&f);
    json_decref(root);
}

static void test_unidentifiable_kt_ra(void **state)
{
    (void)state;
    unidentifiable("unid_kt_ra");
}

static void test_unidentifiable_ei_rho(void **state)
{
    (void)state;
    unidentifiable("unid_ei_rho");
}

static void test_bad_arguments(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    double w[3] = {1, 2, 3};
    double complex H[3] = {1, 1, 1};
    slew_fit_frf_data d = {3, w, H};
    size_t k;
    slew_fit *f = (slew_fit *)&s; /* must be nulled */
    slew_detail det;
    assert_int_equal(slew_system_key_find("modal_damping", &k), SLEW_OK);
    assert_int_equal(slew_fit_frf(&s, &k, 1, &d, NULL, &f, &det), SLEW_ERR_ARG);
    assert_null(f);
    assert_non_null(strstr(det.text, "exact model"));
    assert_int_equal(slew_system_key_find("kelvin_voigt", &k), SLEW_OK);
    assert_int_equal(slew_fit_frf(&s, &k, 1, &d, NULL, &f, &det), SLEW_ERR_ARG);
    assert_non_null(strstr(det.text, "positive start"));
    assert_int_equal(slew_system_key_find("EI", &k), SLEW_OK);
    size_t twice[2] = {k, k};
    assert_int_equal(slew_fit_frf(&s, twice, 2, &d, NULL, &f, &det),
                     SLEW_ERR_ARG);
    H[1] = NAN;
    assert_int_equal(slew_fit_frf(&s, &k, 1, &d, NULL, &f, &det), SLEW_ERR_ARG);
    H[1] = 1;
    w[2] = 2;
    assert_int_equal(slew_fit_frf(&s, &k, 1, &d, NULL, &f, &det), SLEW_ERR_ARG);
    assert_null(f);
}

/* ------------------------------------------------------------- files */

static const char *tmp_file(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/slew-test-fit-%d-%s",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (int)getpid(), name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

/* Each bad file: SLEW_ERR_PARSE and the message naming the line and the
 * column. */
static void test_bad_files(void **state)
{
    (void)state;
    static const struct {
        const char *text, *want;
    } bad[] = {
        {"1,2,3\n4,5,6\n", ":1: missing header"},
        {"w,re,im\n1,2,3\n2,abc,3\n", ":3: column 2 (re): 'abc' is not a number"},
        {"w,re,im\n1,2,3\n2,3,NaN\n", ":3: column 3 (im): 'NaN' is not a finite"},
        {"w,re,im\n1,2,3\n3,2,3\n2,1,1\n", ":4: column 1 (w): 2 is below"},
        {"w,re,im\n1,2,3\n# c\n1,2,3\n", ":4: column 1 (w): 1 repeats the "
                                         "previous row's (line 2)"},
        {"w,re,im\n1,2,3\n", ":2: only one data row"},
        {"w,re,im\n", ":1: no data rows"},
        {"w,re,im\n1,2\n", ":2: column 3: 2 cells, expected 3"},
        {"f_hz,mag_db,phase_deg\n1,,3\n2,1,1\n", ":2: column 2 (mag_db): empty"},
        {"w,re,im\n0,2,3\n1,1,1\n", ":2: column 1 (w): the frequency 0 must "
                                    "be > 0"},
        {"x,re,im\n1,2,3\n2,1,1\n", ":1: header 'x,re,im' is not"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *path = tmp_file("bad.csv", bad[i].text);
        slew_fit_file *f = NULL;
        char msg[512];
        assert_int_equal(slew_fit_read_frf(path, &f, msg, sizeof msg),
                         SLEW_ERR_PARSE);
        assert_null(f);
        if (!strstr(msg, bad[i].want) || !strstr(msg, path))
            fail_msg("case %zu: '%s' lacks '%s'", i, msg, bad[i].want);
        remove(path);
    }
    const char *path = tmp_file("bad.csv", "t,tipdef\n0,1\n0,2\n");
    slew_fit_file *f = NULL;
    char msg[512];
    assert_int_equal(slew_fit_read_time(path, &f, msg, sizeof msg),
                     SLEW_ERR_PARSE);
    assert_non_null(strstr(msg, ":3: column 1 (t): 0 repeats"));
    remove(path);
}

/* f_hz,mag_db,phase_deg is the same response as w,re,im. */
static void test_db_format(void **state)
{
    (void)state;
    const char *path = tmp_file("db.csv", "# a comment\r\nf_hz, mag_db, "
                                          "phase_deg\r\n1,0,90\r\n\r\n"
                                          "2,-20,-180\r\n");
    slew_fit_file *f = NULL;
    char msg[512];
    assert_int_equal(slew_fit_read_frf(path, &f, msg, sizeof msg), SLEW_OK);
    assert_int_equal(f->n, 2);
    assert_close(f->x[0], 2 * M_PI, 1e-15, 0);
    assert_close(cimag(f->H[0]), 1, 1e-15, 0);
    assert_close(creal(f->H[0]), 0, 0, 1e-15);
    assert_close(creal(f->H[1]), -0.1, 1e-15, 0);
    slew_fit_file_free(&f);
    remove(path);
}

/* The fitted file: values replaced in place (comments, order, the other
 * lines kept), an absent key added to its section or a new section, and
 * the result reads back with the fitted values. */
static void test_update_ini(void **state)
{
    (void)state;
    const char *text = "# my rig\n[beam]\nlength = 0.5\nEI = 1.0   # N m^2\n"
                       "rho = 0.2\n\n[motor]\nKt = 0.1\nKb = 0.1\nRa = 2\n"
                       "Im = 1e-4\n[servo]\nKp = 10 ; gain\n";
    const char *path = tmp_file("start.ini", text);
    slew_fit f;
    memset(&f, 0, sizeof f);
    f.nfree = 3;
    const char *names[3] = {"EI", "Kp", "shaft.stiffness"};
    double vals[3] = {1.25, 12.5, 3.0};
    for (int j = 0; j < 3; j++) {
        assert_int_equal(slew_system_key_find(names[j], &f.params[j].key),
                         SLEW_OK);
        f.params[j].value = vals[j];
    }
    /* kelvin_voigt: absent from an existing section */
    f.nfree = 4;
    assert_int_equal(slew_system_key_find("kelvin_voigt", &f.params[3].key),
                     SLEW_OK);
    f.params[3].value = 2e-4;
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    char msg[512];
    assert_int_equal(slew_fit_update_ini(mem, path, &f, msg, sizeof msg),
                     SLEW_OK);
    fclose(mem);
    const char *want = "# my rig\n[beam]\nlength = 0.5\nEI = 1.25  # N m^2\n"
                       "rho = 0.2\nkelvin_voigt = 0.00020000000000000001\n\n"
                       "[motor]\nKt = 0.1\nKb = 0.1\nRa = 2\nIm = 1e-4\n"
                       "[servo]\nKp = 12.5 ; gain\n[shaft]\nstiffness = 3\n";
    assert_string_equal(buf, want);
    free(buf);
    remove(path);
    /* E and I cannot take a fitted EI */
    path = tmp_file("start.ini", "[beam]\nlength = 1\nE = 7e10\nI = 1e-10\n"
                                 "rho = 0.2\n[motor]\nKt = 0.1\nKb = 0.1\n"
                                 "Ra = 2\nIm = 1e-4\n[servo]\nKp = 1\n");
    mem = open_memstream(&buf, &len);
    assert_int_equal(slew_fit_update_ini(mem, path, &f, msg, sizeof msg),
                     SLEW_ERR_ARG);
    fclose(mem);
    free(buf);
    assert_non_null(strstr(msg, ":3: [beam] E:"));
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recover_two),
        cmocka_unit_test(test_recover_three),
        cmocka_unit_test(test_recover_four),
        cmocka_unit_test(test_recover_time),
        cmocka_unit_test(test_time_modal_damping_on_servo),
        cmocka_unit_test(test_global_step_matters),
        cmocka_unit_test(test_noise_within_three_se),
        cmocka_unit_test(test_unidentifiable_kt_ra),
        cmocka_unit_test(test_unidentifiable_ei_rho),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_db_format),
        cmocka_unit_test(test_update_ini),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
