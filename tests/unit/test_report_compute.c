/* The report's compute (slew_analysis_report) and its data files
 * (slew_write_report_data): on the default system every part is there,
 * each the result of the compute a subcommand calls, and the maneuver
 * shows the best model, then the textbook one; without a position gain the
 * parts that need one say why and the others stay; a measurement of the
 * system itself is fitted back to it; a data file that cannot be written
 * fails its part with a message naming the directory, not its temporary;
 * bad options are refused; progress only grows, to 1. */
#include "test_util.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "slew_analysis.h"
#include "slew_fit.h"
#include "slew_io.h"
#include "slew_sweep.h"

static const slew_model_kind models[SLEW_REPORT_MODELS] =
    SLEW_REPORT_MODEL_KINDS;

static slew_report_results *compute(const slew_system *sys, size_t modes,
                                    const slew_analysis_settings *set)
{
    slew_report_options o;
    slew_report_defaults(&o);
    o.modes = modes;
    slew_report_results *r = NULL;
    slew_detail d;
    assert_int_equal(slew_analysis_report(sys, &o, set, &r, &d), SLEW_OK);
    assert_non_null(r);
    return r;
}

static void assert_ok(const slew_report_part *p, const void *res)
{
    if (!p->ok)
        print_error("part failed: %s\n", p->why);
    assert_true(p->ok);
    assert_non_null(res);
}

/* Failed (why says so) or does not apply (no why); no result either way. */
static void assert_not_ok(const slew_report_part *p, const void *res,
                          const char *why)
{
    assert_false(p->ok);
    assert_null(res);
    if (why)
        assert_non_null(strstr(p->why, why));
    else
        assert_string_equal(p->why, "");
}

static void default_system_every_part(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_report_results *r = compute(&sys, 4, NULL);
    assert_int_equal(r->modes, 4);
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        assert_ok(&r->poles_part[m], r->poles[m]);
    assert_ok(&r->exact_part, r->exact);
    assert_int_equal(r->exact->n, 6); /* two more than the models */
    for (int e = 0; e < SLEW_REPORT_NEIG; e++)
        if (e != SLEW_REPORT_EIG_SPRING_J || r->der.hub_inertia_nd > 0)
            assert_ok(&r->eig_part[e], r->eig[e]);
        else
            assert_not_ok(&r->eig_part[e], r->eig[e], NULL);
    assert_ok(&r->shapes_part, r->shapes);
    assert_ok(&r->bode_part[0], r->bode[0]);
    assert_ok(&r->bode_part[1], r->bode[1]);
    assert_int_equal(r->bode[0]->nseries, 1 + SLEW_REPORT_MODELS);
    assert_ok(&r->compare_part, r->compare);
    assert_ok(&r->map_part, r->map);
    assert_ok(&r->step_part, r->step);
    assert_ok(&r->locus_part, r->locus);
    /* no friction, no measurement: those parts do not apply */
    assert_not_ok(&r->friction_part, r->friction, NULL);
    assert_not_ok(&r->fit_part, r->fit, NULL);
    assert_int_equal(r->measured_n, 0);

    /* The poles are slew_analysis_poles' (the same compute). */
    slew_poles *p = NULL;
    slew_model_choice servo = {0, SLEW_MODEL_SERVO};
    assert_int_equal(slew_analysis_poles(&sys, servo, 4, NULL, &p, NULL),
                     SLEW_OK);
    assert_int_equal(p->n, r->poles[3]->n);
    for (size_t i = 0; i < p->n; i++)
        assert_true(p->p[i].re == r->poles[3]->p[i].re &&
                    p->p[i].im == r->poles[3]->p[i].im);
    slew_poles_free(&p);

    /* The best model is the comparison's (servo on the default system,
     * its static gains right), shown first; then case1, the textbook
     * model; then the paper's model when it is another one. */
    long b = slew_compare_best(r->compare, 4, 1, &r->set);
    assert_true(b >= 0);
    assert_true(r->best_static_ok);
    assert_int_equal(models[r->best], r->compare->rows[b].kind);
    assert_int_equal(models[r->best], SLEW_MODEL_SERVO);
    int paper = r->der.paper_case - 1;
    size_t shown = 2 + (paper > 0 && paper < 3);
    assert_int_equal(r->step->nseries, shown);
    assert_int_equal(r->step_shown[0], SLEW_REPORT_SHOWN_BEST);
    assert_string_equal(r->step->series[0].name, "servo");
    assert_int_equal(r->step_shown[1], SLEW_REPORT_SHOWN_TEXTBOOK);
    assert_string_equal(r->step->series[1].name, "case1");
    if (shown == 3) {
        assert_int_equal(r->step_shown[2], SLEW_REPORT_SHOWN_PAPER);
        assert_string_equal(r->step->series[2].name,
                            slew_model_name(models[paper]));
    }
    /* the maneuver: the default angle, at the report's sample budget */
    assert_true(r->step->profile.angle == 0.5);
    assert_true(r->step->samples <= SLEW_REPORT_STEP_SAMPLES + 1);
    slew_report_results_free(&r);
    assert_null(r);
    slew_report_results_free(&r); /* NULL is fine */
}

static void no_position_gain_says_why(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    sys.Kp = 0;
    slew_report_results *r = compute(&sys, 2, NULL);
    assert_not_ok(&r->poles_part[3], r->poles[3], "Kp = 0");
    assert_not_ok(&r->locus_part, r->locus, "Kp = 0: no position gain");
    /* the beam's eigenvalues do not need the servo */
    assert_ok(&r->eig_part[SLEW_REPORT_EIG_PINNED],
              r->eig[SLEW_REPORT_EIG_PINNED]);
    assert_ok(&r->eig_part[SLEW_REPORT_EIG_CLAMPED],
              r->eig[SLEW_REPORT_EIG_CLAMPED]);
    /* every part that is not there is failed with a reason or does not
     * apply (friction, fit) */
    const slew_report_part *parts[] = {
        &r->poles_part[0], &r->poles_part[1], &r->poles_part[2],
        &r->exact_part,    &r->bode_part[0],  &r->bode_part[1],
        &r->compare_part,  &r->map_part,      &r->step_part};
    for (size_t i = 0; i < sizeof parts / sizeof *parts; i++)
        assert_true(parts[i]->ok || *parts[i]->why);
    if (!r->step)
        assert_true(*r->step_part.why);
    slew_report_results_free(&r);
}

/* The system's own exact response as the measurement: the fit of EI from
 * 20 % off lands on the nominal value. */
static void measured_and_fit(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    enum { N = 40 };
    double w[N];
    double complex H[N];
    for (int i = 0; i < N; i++)
        w[i] = 2 * M_PI * pow(10, -0.5 + 2.0 * i / (N - 1)); /* 0.3..30 Hz */
    assert_int_equal(slew_fit_model_frf(&sys, SLEW_OUT_TIP_ANGLE, w, N, H,
                                        NULL), SLEW_OK);
    size_t key;
    char msg[200];
    assert_int_equal(slew_system_key_lookup("EI", &key, msg, sizeof msg),
                     SLEW_OK);
    slew_system start = sys;
    start.EI *= 1.2;
    slew_report_options o;
    slew_report_defaults(&o);
    o.modes = 2;
    o.measured_n = N;
    o.measured_w = w;
    o.measured_H = H;
    o.measured_out = SLEW_OUT_TIP_ANGLE;
    o.fit_keys = &key;
    o.nfit = 1;
    const char *names[1] = {"my EI"};
    o.fit_names = names;
    slew_report_results *r = NULL;
    assert_int_equal(slew_analysis_report(&start, &o, NULL, &r, NULL), SLEW_OK);
    assert_ok(&r->fit_part, r->fit);
    assert_int_equal(r->measured_n, N);
    assert_true(r->measured_w == w && r->measured_H == H);
    assert_true(r->fit_asked);
    assert_non_null(r->measured_exact);
    assert_non_null(r->measured_fitted);
    assert_close(r->fit->params[0].value, sys.EI, 1e-6, 0);
    assert_string_equal(r->fit->params[0].name, "my EI");
    /* at the fitted values the exact response is the measurement */
    for (int i = 0; i < N; i++)
        assert_true(cabs(r->measured_fitted[i] - H[i]) <= 1e-6 * cabs(H[i]));
    slew_report_results_free(&r);
}

static void bad_options_refused(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_report_options o;
    slew_report_defaults(&o);
    static slew_report_results untouched;
    slew_report_results *r = &untouched; /* nulled on failure */
    slew_detail d;
    o.modes = 0;
    assert_int_equal(slew_analysis_report(&sys, &o, NULL, &r, &d),
                     SLEW_ERR_ARG);
    assert_null(r);
    assert_non_null(strstr(d.text, "modes"));
    slew_report_defaults(&o);
    o.angle = NAN;
    assert_int_equal(slew_analysis_report(&sys, &o, NULL, &r, &d),
                     SLEW_ERR_ARG);
    slew_report_defaults(&o);
    size_t key = 0;
    o.fit_keys = &key;
    o.nfit = 1; /* without a measurement */
    assert_int_equal(slew_analysis_report(&sys, &o, NULL, &r, &d),
                     SLEW_ERR_ARG);
    assert_non_null(strstr(d.text, "measured"));
    slew_report_defaults(&o);
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    s.verdict_tol = 2;
    assert_int_equal(slew_analysis_report(&sys, &o, &s, &r, &d),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_analysis_report(NULL, &o, NULL, &r, &d),
                     SLEW_ERR_ARG);
    sys.length = 0; /* derive refuses it */
    assert_int_not_equal(slew_analysis_report(&sys, &o, NULL, &r, &d),
                         SLEW_OK);
    assert_null(r);
}

typedef struct {
    double last;
    size_t calls, backwards;
} progress_log;

static void log_progress(double f, void *ctx)
{
    progress_log *p = ctx;
    if (f < p->last || !(f > 0) || f > 1)
        p->backwards++;
    p->last = f;
    p->calls++;
}

static void progress_grows_to_one(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    progress_log log = {0, 0, 0};
    s.progress = log_progress;
    s.progress_ctx = &log;
    slew_report_results *r = compute(&sys, 2, &s);
    assert_true(log.calls >= 7);
    assert_int_equal(log.backwards, 0);
    assert_true(log.last == 1);
    assert_null(r->set.progress); /* the results keep no callback */
    slew_report_results_free(&r);
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    int c;
    while ((c = fgetc(fp)) != EOF)
        fputc(c, out);
    fclose(fp);
    fclose(out);
    return text;
}

/* The data files are the writers' JSON; one that cannot be written (a
 * directory in its place) fails its part, named in the final directory. */
static void data_files_and_a_failed_one(void **state)
{
    (void)state;
    char base[] = "/tmp/slew-test-report-XXXXXX";
    assert_non_null(mkdtemp(base));
    char dir[128], path[256], msg[512];
    snprintf(dir, sizeof dir, "%s/rep", base);
    slew_outdir *d = slew_outdir_open(dir, msg, sizeof msg);
    assert_non_null(d);
    snprintf(path, sizeof path, "%s/poles-case2.json", slew_outdir_tmp(d));
    assert_int_equal(mkdir(path, 0700), 0);

    slew_system sys;
    slew_system_default(&sys);
    slew_report rep = {0};
    rep.res = compute(&sys, 2, NULL);
    assert_int_equal(slew_write_report_data(&rep, d), SLEW_OK);
    slew_report_results *r = rep.res;
    assert_not_ok(&r->poles_part[1], r->poles[1], dir);
    assert_null(strstr(r->poles_part[1].why, slew_outdir_tmp(d)));
    assert_int_equal(rep.nwarn, 1);
    assert_true(strncmp(rep.first_warn, "poles-case2.json: ", 18) == 0);

    /* a written file is the writer's JSON of the result */
    snprintf(path, sizeof path, "%s/poles-servo.json", slew_outdir_tmp(d));
    char *file = slurp(path);
    assert_non_null(file);
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    assert_int_equal(slew_write_poles(fp, r->poles[3], SLEW_FORMAT_JSON),
                     SLEW_OK);
    fclose(fp);
    assert_string_equal(file, text);
    free(file);
    free(text);
    static const char *const files[] = {
        "poles-case1.json", "poles-case3.json", "poles-exact.json",
        "eigen-pinned.json", "eigen-spring.json", "eigen-clamped.json",
        "modes.json", "bode-hub.json", "bode-tip.json", "compare.json",
        "compare-map.json", "step.json", "locus.json"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", slew_outdir_tmp(d), files[i]);
        assert_int_equal(stat(path, &st), 0);
        assert_true(S_ISREG(st.st_mode) && st.st_size > 0);
    }
    snprintf(path, sizeof path, "%s/friction-map.json", slew_outdir_tmp(d));
    assert_int_not_equal(access(path, F_OK), 0); /* no friction */
    slew_outdir_abort(d);
    slew_report_results_free(&rep.res);
    assert_int_equal(rmdir(base), 0); /* nothing left behind */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(default_system_every_part),
        cmocka_unit_test(no_position_gain_says_why),
        cmocka_unit_test(measured_and_fit),
        cmocka_unit_test(bad_options_refused),
        cmocka_unit_test(progress_grows_to_one),
        cmocka_unit_test(data_files_and_a_failed_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
