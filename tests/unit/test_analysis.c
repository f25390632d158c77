/* The analysis layer: computes against the mpmath references of
 * tests/ref/, and every writer against the bytes the CLI printed for the
 * same question (tests/ref/analysis/, captured from `slew` before the CLI
 * was ported onto this layer). */
#include "test_util.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "slew_analysis.h"
#include "slew_io.h"

static const char *const ext[3] = {"table", "csv", "json"};

/* Everything a writer printed, via an in-memory FILE. */
typedef struct {
    char *buf;
    size_t len;
    FILE *fp;
} capture;

static void capture_open(capture *c)
{
    c->buf = NULL;
    c->len = 0;
    c->fp = open_memstream(&c->buf, &c->len);
    assert_non_null(c->fp);
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        print_error("cannot open %s\n", path);
        fail();
    }
    char *b = NULL;
    size_t cap = 0, n = 0;
    for (;;) {
        if (n + 4096 > cap) {
            cap = 2 * cap + 4096;
            b = realloc(b, cap);
            assert_non_null(b);
        }
        size_t got = fread(b + n, 1, 4096, f);
        n += got;
        if (got < 4096)
            break;
    }
    fclose(f);
    *len = n;
    return b;
}

/* Where a number starts at p (a digit, or a sign or point before one). */
static int number_at(const char *p)
{
    if (*p == '-' || *p == '+' || *p == '.')
        p++;
    return *p >= '0' && *p <= '9';
}

/* The writer's output equals tests/ref/analysis/NAME.EXT: the same text,
 * and the same numbers to 1e-9 relative + 1e-12 (the captures were printed by the
 * CLI before the port; a later change in the last bits of a root must not
 * fail the writers' test, the references in tests/ref check the numbers).
 * On a difference: the line where it starts. */
static void capture_check(capture *c, const char *name, slew_format fmt)
{
    /* SLEW_RECAPTURE=1 rewrites the captures (after a deliberate change of
     * a writer's output; review the diff before committing it) */
    if (getenv("SLEW_RECAPTURE")) {
        char out[256];
        snprintf(out, sizeof out, "ref/analysis/%s.%s", name, ext[fmt]);
        fflush(c->fp);
        FILE *fo = fopen(out, "w");
        assert_non_null(fo);
        fwrite(c->buf, 1, c->len, fo);
        fclose(fo);
    }
    assert_int_equal(fclose(c->fp), 0);
    char path[256];
    snprintf(path, sizeof path, "ref/analysis/%s.%s", name, ext[fmt]);
    size_t n;
    char *want = read_all(path, &n);
    want = realloc(want, n + 1);
    assert_non_null(want);
    want[n] = '\0';
    char *got = realloc(c->buf, c->len + 1);
    assert_non_null(got);
    got[c->len] = '\0';
    const char *w = want, *g = got;
    int same = 1;
    while (*w && *g && same) {
        int wn = number_at(w), gn = number_at(g);
        if (wn && gn) {
            char *we, *ge;
            double a = strtod(w, &we), b = strtod(g, &ge);
            double scale = fmax(fabs(a), fabs(b));
            same = fabs(a - b) <= 1e-9 * scale + 1e-12;
            w = we;
            g = ge;
        } else {
            same = *w++ == *g++;
        }
    }
    same = same && *w == '\0' && *g == '\0';
    if (!same) {
        size_t i = (size_t)(w - want), ls = i;
        while (ls > 0 && want[ls - 1] != '\n')
            ls--;
        size_t gs = (size_t)(g - got);
        while (gs > 0 && got[gs - 1] != '\n')
            gs--;
        print_error("%s differs near byte %zu:\n want: %.120s\n got:  %.120s\n",
                    path, i, want + ls, got + gs);
        fail();
    }
    free(want);
    free(got);
}

static slew_format fmt_of(int f) { return (slew_format)f; }

static void poles_case(slew_model_choice ch, size_t modes, const char *name)
{
    slew_system sys;
    slew_system_default(&sys);
    for (int f = 0; f < 3; f++) {
        slew_poles *p = NULL;
        slew_detail d;
        assert_int_equal(slew_analysis_poles(&sys, ch, modes, NULL, &p, &d),
                         SLEW_OK);
        capture c;
        capture_open(&c);
        assert_int_equal(slew_write_poles(c.fp, p, fmt_of(f)), SLEW_OK);
        capture_check(&c, name, fmt_of(f));
        slew_poles_free(&p);
        assert_null(p);
    }
}

static void writers_poles(void **state)
{
    (void)state;
    poles_case((slew_model_choice){0, SLEW_MODEL_CASE2}, 3, "poles_case2_3");
    poles_case((slew_model_choice){1, SLEW_MODEL_AUTO}, 3, "poles_exact_3");
}

static void writers_freqresp(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_choice three[3] = {{1, SLEW_MODEL_AUTO},
                                        {0, SLEW_MODEL_CASE2},
                                        {0, SLEW_MODEL_AUTO}};
    const slew_model_choice two[2] = {{1, SLEW_MODEL_AUTO},
                                      {0, SLEW_MODEL_SERVO}};
    const double at[3] = {1 * 2 * M_PI, 10 * 2 * M_PI, 100 * 2 * M_PI};
    for (int f = 0; f < 3; f++) {
        slew_freqresp *r = NULL;
        slew_freq_spec band = {NULL, 0, NAN, NAN, 12};
        assert_int_equal(slew_analysis_freqresp(&sys, three, 3, 2,
                                                SLEW_OUT_HUB_ANGLE, &band,
                                                NULL, &r, NULL),
                         SLEW_OK);
        capture c;
        capture_open(&c);
        assert_int_equal(slew_write_freqresp(c.fp, r, fmt_of(f), 0), SLEW_OK);
        capture_check(&c, "bode_hub_2", fmt_of(f));
        slew_freqresp_free(&r);

        slew_freq_spec list = {at, 3, NAN, NAN, 0};
        assert_int_equal(slew_analysis_freqresp(&sys, two, 2, 2,
                                                SLEW_OUT_TIP_ANGLE, &list,
                                                NULL, &r, NULL),
                         SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_freqresp(c.fp, r, fmt_of(f), 1), SLEW_OK);
        capture_check(&c, "bode_tip_at", fmt_of(f));
        slew_freqresp_free(&r);
    }
}

static void writers_compare(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_kind k[3] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO,
                                  SLEW_MODEL_OPEN_PINNED};
    slew_compare *c = NULL;
    assert_int_equal(slew_analysis_compare(&sys, k, 3, 1, 2, NULL, &c, NULL),
                     SLEW_OK);
    /* static errors of both angles at the probe (servo: exact by its
     * residual correction; open loops: not compared) */
    for (size_t i = 0; i < c->nrows; i++) {
        const slew_compare_row *r = &c->rows[i];
        if (r->kind == SLEW_MODEL_OPEN_PINNED) {
            assert_true(isnan(r->hub_dc_error) && isnan(r->tip_dc_error));
        } else {
            assert_true(isfinite(r->tip_dc_error));
            if (r->kind == SLEW_MODEL_SERVO)
                assert_true(r->hub_dc_error < 1e-9 && r->tip_dc_error < 1e-9);
        }
    }
    for (int f = 0; f < 3; f++) {
        capture cap;
        capture_open(&cap);
        assert_int_equal(slew_write_compare(cap.fp, c, NULL, fmt_of(f)),
                         SLEW_OK);
        capture_check(&cap, "compare_1_2", fmt_of(f));
    }
    slew_compare_free(&c);

    const slew_model_kind closed[4] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                       SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    s.map_points = 4;
    slew_map *m = NULL;
    assert_int_equal(slew_analysis_map(&sys, closed, 4, 2, &s, &m, NULL),
                     SLEW_OK);
    for (int f = 0; f < 3; f++) {
        capture cap;
        capture_open(&cap);
        assert_int_equal(slew_write_map(cap.fp, m, fmt_of(f)), SLEW_OK);
        capture_check(&cap, "map_4", fmt_of(f));
    }
    slew_map_free(&m);
    assert_null(m);
}

static void writers_time(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_kind one[1] = {SLEW_MODEL_CASE1};
    const slew_model_kind two[2] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO};
    slew_time_spec a = {.kinds = one, .nkinds = 1, .modes = 2,
                        .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                        .tend = 0.05, .dt = 0.01};
    slew_time_spec b = {.kinds = two, .nkinds = 2, .modes = 2,
                        .profile = {SLEW_PROFILE_CYCLOIDAL, 1.0, 0.02},
                        .tend = 0.03, .dt = 0.01};
    for (int f = 0; f < 3; f++) {
        slew_time_response *r = NULL;
        assert_int_equal(slew_analysis_time(&sys, &a, NULL, &r, NULL), SLEW_OK);
        assert_int_equal(r->samples, 6);
        assert_false(r->dt_default);
        assert_true(r->series[0].info.nyquist_ratio > 1); /* aliased: said */
        capture c;
        capture_open(&c);
        assert_int_equal(slew_write_time(c.fp, r, fmt_of(f)), SLEW_OK);
        capture_check(&c, "step_case1", fmt_of(f));
        slew_time_response_free(&r);
        assert_int_equal(slew_analysis_time(&sys, &b, NULL, &r, NULL), SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_time(c.fp, r, fmt_of(f)), SLEW_OK);
        capture_check(&c, "step_two", fmt_of(f));
        slew_time_response_free(&r);
    }
}

/* Computes against tests/ref/models.json (mpmath, gen_models.py): poles
 * and frequency responses of every closed-loop model of every system. */
static slew_system system_from_json(const json_t *o)
{
    slew_system s = {0};
#define F_(name) s.name = json_number_value(json_object_get(o, #name))
    F_(length); F_(EI); F_(rho); F_(Kt); F_(Kb); F_(Ra); F_(Im); F_(cv);
    F_(gear_ratio); F_(hub_inertia); F_(Kp); F_(Kv);
    /* rig extensions (0 where the reference system has none) */
    F_(shaft_stiffness); F_(kelvin_voigt); F_(modal_damping); F_(gauge_at);
    F_(thickness); F_(La);
#undef F_
    return s;
}

static void computes_match_models_ref(void **state)
{
    (void)state;
    json_t *ref = load_ref("models.json");
    size_t is, im, checked = 0;
    json_t *sj, *mj;
    json_array_foreach(json_object_get(ref, "systems"), is, sj) {
        slew_system sys = system_from_json(json_object_get(sj, "system"));
        json_array_foreach(json_object_get(sj, "models"), im, mj) {
            slew_model_choice ch;
            const char *name = json_string_value(json_object_get(mj, "model"));
            assert_int_equal(slew_model_choice_parse(name, &ch), SLEW_OK);
            size_t modes = (size_t)json_integer_value(json_object_get(mj, "modes"));
            slew_poles *p = NULL;
            slew_detail d;
            if (slew_analysis_poles(&sys, ch, modes, NULL, &p, &d) != SLEW_OK) {
                /* the reference holds only buildable models */
                print_error("%s: %s\n", name, d.text);
                fail();
            }
            json_t *rp = json_object_get(mj, "poles");
            assert_int_equal(p->n, json_array_size(rp));
            for (size_t i = 0; i < p->n; i++) {
                const json_t *e = json_array_get(rp, i);
                double wn = ref_num(json_object_get(e, "wn"));
                assert_close(p->p[i].re, ref_num(json_object_get(e, "re")), 0,
                             1e-9 * (wn > 0 ? wn : 1));
                assert_close(p->p[i].im, ref_num(json_object_get(e, "im")), 0,
                             1e-9 * (wn > 0 ? wn : 1));
            }
            slew_poles_free(&p);
            if (ch.kind == SLEW_MODEL_OPEN_CLAMPED ||
                ch.kind == SLEW_MODEL_OPEN_PINNED)
                continue; /* responses are per unit theta_ref */
            /* The layer's responses need the exact poles (the band); the
             * rig systems the exact solution does not build are checked
             * against the same reference in test_models. */
            if (slew_system_features(&sys) & ~SLEW_EXACT_FEATURES)
                continue;
            json_t *wj = json_object_get(mj, "freq_w");
            size_t nw = json_array_size(wj);
            double w[16];
            assert_true(nw <= 16);
            for (size_t i = 0; i < nw; i++)
                w[i] = ref_num(json_array_get(wj, i));
            slew_freq_spec at = {w, nw, NAN, NAN, 0};
            for (int o = 0; o < SLEW_OUT_COUNT; o++) {
                json_t *hj = json_object_get(json_object_get(mj, "freq"),
                                             slew_output_name((slew_output)o));
                if (!hj || (o == SLEW_OUT_STRAIN && !(sys.thickness > 0)))
                    continue; /* no thickness: the layer refuses strain */
                slew_freqresp *r = NULL;
                assert_int_equal(slew_analysis_freqresp(&sys, &ch, 1, modes,
                                                        (slew_output)o, &at,
                                                        NULL, &r, &d),
                                 SLEW_OK);
                /* a floor relative to the output's largest value, for
                 * values that vanish in exact arithmetic (the tip
                 * acceleration at w = 0 is a difference of terms of the
                 * size of its feedthrough) */
                double peak = 0;
                for (size_t i = 0; i < nw; i++)
                    peak = fmax(peak, hypot(ref_num(json_array_get(json_array_get(hj, i), 0)),
                                            ref_num(json_array_get(json_array_get(hj, i), 1))));
                double floor_ = 1e-13 + 1e-13 * peak;
                for (size_t i = 0; i < nw; i++) {
                    const json_t *h = json_array_get(hj, i);
                    double complex want = ref_num(json_array_get(h, 0)) +
                                          I * ref_num(json_array_get(h, 1));
                    double complex got = r->series[0].H[i];
                    if (!(cabs(got - want) <= 1e-9 * cabs(want) + floor_))
                        print_error("%s %s %s w=%g: %g%+gi want %g%+gi\n",
                                    json_string_value(json_object_get(sj, "name")),
                                    name, slew_output_name((slew_output)o), w[i],
                                    creal(got), cimag(got), creal(want), cimag(want));
                    assert_true(cabs(got - want) <= 1e-9 * cabs(want) + floor_);
                    if (cabs(want) > 1e-12) /* not a rounding-level zero */
                        assert_close(r->series[0].mag_db[i],
                                     20 * log10(cabs(want)), 0, 1e-8);
                }
                slew_freqresp_free(&r);
                checked++;
            }
        }
    }
    assert_true(checked > 10);
    json_decref(ref);
}

/* The exact poles and responses of tests/ref/exact.json's SI system. */
static void computes_match_exact_ref(void **state)
{
    (void)state;
    json_t *ref = load_ref("exact.json");
    json_t *si = json_object_get(ref, "si_system");
    char path[] = "/tmp/slew-test-analysis-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(json_string_value(json_object_get(si, "ini")), f);
    fclose(f);
    slew_system sys;
    char msg[256];
    assert_int_equal(slew_system_load(path, &sys, msg, sizeof msg), SLEW_OK);
    remove(path);
    json_t *rp = json_object_get(si, "poles_rad_s");
    slew_poles *p = NULL;
    assert_int_equal(slew_analysis_poles(&sys, (slew_model_choice){1, 0},
                                         json_array_size(rp), NULL, &p, NULL),
                     SLEW_OK);
    assert_string_equal(p->model, "exact");
    assert_true(p->counted >= p->n);
    for (size_t i = 0; i < p->n; i++) {
        const json_t *e = json_array_get(rp, i);
        double complex want = ref_num(json_array_get(e, 0)) +
                              I * ref_num(json_array_get(e, 1));
        assert_true(cabs(p->p[i].re + I * p->p[i].im - want) <=
                    1e-12 * cabs(want));
    }
    slew_poles_free(&p);
    json_t *rs = json_object_get(si, "responses");
    size_t n = json_array_size(rs);
    double w[32];
    assert_true(n <= 32);
    for (size_t i = 0; i < n; i++)
        w[i] = ref_num(json_object_get(json_array_get(rs, i), "w"));
    slew_freq_spec at = {w, n, NAN, NAN, 0};
    const slew_model_choice ex = {1, SLEW_MODEL_AUTO};
    /* exact.json holds the outputs hub angle .. torque */
    for (int o = 0; o <= SLEW_OUT_TORQUE; o++) {
        slew_freqresp *r = NULL;
        assert_int_equal(slew_analysis_freqresp(&sys, &ex, 1, 4, (slew_output)o,
                                                &at, NULL, &r, NULL),
                         SLEW_OK);
        for (size_t i = 0; i < n; i++) {
            const json_t *h = json_object_get(
                json_array_get(rs, i), slew_output_short_name((slew_output)o));
            double complex want = ref_num(json_array_get(h, 0)) +
                                  I * ref_num(json_array_get(h, 1));
            assert_true(cabs(r->series[0].H[i] - want) <= 1e-10 * cabs(want));
        }
        slew_freqresp_free(&r);
    }
    json_decref(ref);
}

/* The grid: log points, clusters at resonances and zeros, sorted, unique,
 * never exactly on an undamped pole. */
static void freq_grid_clusters(void **state)
{
    (void)state;
    const slew_pole p[3] = {slew_pole_make(-0.5, 10), slew_pole_make(0, 30),
                            slew_pole_make(-1, 1e6)};
    const double z[1] = {20};
    double *w = NULL;
    size_t n = 0;
    assert_int_equal(slew_freq_grid(1, 100, 5, p, 3, z, 1, &w, &n), SLEW_OK);
    assert_int_equal(n, 5 + 13 + 12 + 12 - 1); /* 10 is a log point too */
    for (size_t i = 1; i < n; i++)
        assert_true(w[i] > w[i - 1]);
    for (size_t i = 0; i < n; i++)
        assert_true(w[i] != 30 && w[i] >= 1 && w[i] <= 100);
    free(w);
    assert_int_equal(slew_freq_grid(2, 1, 5, NULL, 0, NULL, 0, &w, &n),
                     SLEW_ERR_ARG);
    /* hub zeros are the clamped-free frequencies beta_i^2 / tau0 */
    slew_system sys;
    slew_system_default(&sys);
    slew_derived d;
    assert_int_equal(slew_system_derive(&sys, &d), SLEW_OK);
    double *zw = NULL;
    assert_int_equal(slew_hub_zeros(&sys, 1e4, &zw, &n), SLEW_OK);
    assert_true(n >= 3);
    assert_close(zw[0] * d.tau0, 1.8751040687119611664 * 1.8751040687119611664,
                 1e-14, 0);
    assert_true(zw[n - 1] < 1e4);
    free(zw);
}

/* Verdicts are the enum plus numbers; the threshold is the settings'. */
static void verdict_from_numbers(void **state)
{
    (void)state;
    double err[3] = {0.001, 0.005, 0.2}, wn[3] = {10, 50, 150};
    slew_compare_row r = {.kind = SLEW_MODEL_CASE2, .modes = 3,
                          .status = SLEW_OK, .npoles = 3,
                          .pole_rel_errors = err, .exact_wn = wn,
                          .hub_error = 0.01, .tip_error = 0.02,
                          .hub_dc_error = 0.001};
    slew_verdict v;
    slew_compare_verdict(&r, NULL, &v);
    assert_int_equal(v.kind, SLEW_VERDICT_FIRST_TWO);
    assert_int_equal(v.worst_pole, 2);
    assert_close(v.worst_wn, 150, 0, 0);
    assert_close(v.first_two, 0.005, 0, 0);
    char buf[240];
    slew_verdict_text(&r, NULL, buf, sizeof buf);
    assert_string_equal(buf, "first two poles within 0.5%, pole 3 (150 rad/s) "
                             "off by 20%; hub/tip responses off by 1%/2%");
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    s.verdict_tol = 0.3; /* one definition: moving it moves every verdict */
    slew_compare_verdict(&r, &s, &v);
    assert_int_equal(v.kind, SLEW_VERDICT_GOOD);
    s.verdict_tol = 0.003;
    slew_compare_verdict(&r, &s, &v);
    assert_int_equal(v.kind, SLEW_VERDICT_POOR);
    r.hub_dc_error = 0.05;
    err[2] = 0.001;
    slew_compare_verdict(&r, NULL, &v);
    assert_int_equal(v.kind, SLEW_VERDICT_POLES_ONLY);
    assert_true(v.static_off);
    r.status = SLEW_ERR_ILLCOND;
    slew_compare_verdict(&r, NULL, &v);
    assert_int_equal(v.kind, SLEW_VERDICT_UNBUILT);
}

/* The default window: scaled by the slowest oscillating pole, long enough
 * for the slow poles to settle, dt from the fastest pole. */
static void time_window_policy(void **state)
{
    (void)state;
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    slew_time_window w;
    /* an oscillating pole at 10 rad/s (zeta 0.5: settles within 5 periods)
     * and a fast one at 1000 */
    slew_pole p[3] = {slew_pole_make(-5, 8.660254037844386),
                      slew_pole_make(-1, 1000), slew_pole_make(-2000, 0)};
    assert_int_equal(slew_analysis_time_window(p, 2, SLEW_PROFILE_STEP, NAN,
                                               NAN, NAN, &s, &w, NULL),
                     SLEW_OK);
    const double T = 2 * M_PI / 10;
    assert_close(w.tend, 5 * T, 1e-12, 0);
    assert_close(w.dt, 0.0002, 1e-12, 0); /* 2 pi / 1000 / 20 -> 2e-4 */
    assert_int_equal(w.samples, (size_t)floor(5 * T / 0.0002) + 1);
    /* a slow real pole (an overdamped servo): the window waits for it */
    p[2] = slew_pole_make(-0.5, 0);
    assert_int_equal(slew_analysis_time_window(p, 3, SLEW_PROFILE_STEP, NAN,
                                               NAN, NAN, &s, &w, NULL),
                     SLEW_OK);
    assert_close(w.sigma_slow, 0.5, 0, 0);
    assert_close(w.tend, log(1 / s.settle_tol) / 0.5, 1e-12, 0);
    assert_true(exp(-0.5 * w.tend) <= s.settle_tol * (1 + 1e-12));
    assert_true(w.samples <= s.default_samples);
    /* given values are kept */
    assert_int_equal(slew_analysis_time_window(p, 3, SLEW_PROFILE_CYCLOIDAL,
                                               0.3, 2.0, 0.01, &s, &w, NULL),
                     SLEW_OK);
    assert_close(w.duration, 0.3, 0, 0);
    assert_int_equal(w.samples, 201);
    slew_detail d;
    assert_int_equal(slew_analysis_time_window(p, 3, SLEW_PROFILE_STEP, NAN,
                                               1e6, 1e-6, &s, &w, &d),
                     SLEW_ERR_RANGE);
    assert_non_null(strstr(d.text, "limit"));
}

/* A Quanser-like rig (a 0.42 m steel strip on a 70:1 geared servo) at
 * Kp = 1.65: an overdamped servo pole at 3.65 rad/s, far below the first
 * oscillating one (26.8 rad/s). The default step window must wait for it:
 * scaled by the oscillation alone it ended at 0.29 s with the hub at 0.53
 * of 1 rad. */
static void default_step_settles(void **state)
{
    (void)state;
    slew_system sys = {.length = 0.42, .EI = 0.166, .rho = 0.122,
                       .Kt = 0.00768, .Kb = 0.00768, .Ra = 2.6, .Im = 3.9e-7,
                       .cv = 0, .gear_ratio = 70, .hub_inertia = 0,
                       .Kp = 1.65, .Kv = 0};
    slew_time_spec spec = {.modes = 3,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = NAN, .dt = NAN};
    slew_time_response *r = NULL;
    slew_detail d;
    slew_status st = slew_analysis_time(&sys, &spec, NULL, &r, &d);
    if (st != SLEW_OK)
        print_error("%s\n", d.text);
    assert_int_equal(st, SLEW_OK);
    assert_int_equal(r->series[0].kind, SLEW_MODEL_SERVO); /* the default */
    assert_true(r->dt_default);
    print_message("window %g s, hub at %g\n", r->window.tend,
                  r->series[0].metrics.final_hub);
    assert_close(r->window.sigma_slow, 3.6513408, 1e-6, 0);
    assert_true(r->window.tend >= log(50) / r->window.sigma_slow);
    assert_true(fabs(r->series[0].metrics.final_hub - 1) < 0.03);
    slew_time_response_free(&r);
}

static void bad_input(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_detail d;
    slew_poles *p = NULL;
    sys.Kp = 0;
    slew_freqresp *r = NULL;
    const slew_model_choice ex = {1, SLEW_MODEL_AUTO};
    assert_int_equal(slew_analysis_freqresp(&sys, &ex, 1, 3,
                                            SLEW_OUT_HUB_ANGLE, NULL, NULL, &r,
                                            &d),
                     SLEW_ERR_ARG);
    assert_null(r);
    assert_non_null(strstr(d.text, "kL/EI = 0"));
    slew_system_default(&sys);
    const slew_model_choice open = {0, SLEW_MODEL_OPEN_PINNED};
    assert_int_equal(slew_analysis_freqresp(&sys, &open, 1, 3,
                                            SLEW_OUT_HUB_ANGLE, NULL, NULL, &r,
                                            &d),
                     SLEW_ERR_ARG);
    assert_non_null(strstr(d.text, "open-loop"));
    sys.Kp = 1e15; /* kL/EI far above the case models' range */
    assert_int_equal(slew_analysis_poles(&sys, (slew_model_choice){0,
                                         SLEW_MODEL_CASE1}, 3, NULL, &p, &d),
                     SLEW_ERR_RANGE);
    assert_null(p);
    assert_non_null(strstr(d.text, "use servo or exact"));
    slew_analysis_settings s;
    slew_analysis_defaults(&s);
    assert_int_equal(slew_analysis_check(&s, &d), SLEW_OK);
    s.verdict_tol = 0;
    assert_int_equal(slew_analysis_check(&s, &d), SLEW_ERR_ARG);
    assert_non_null(strstr(d.text, "verdict_tol"));
    /* writers refuse a non-finite JSON number instead of printing it */
    slew_pole bad = slew_pole_make(NAN, 1);
    slew_poles pr = {"x", 0, 1, 0, 1, &bad, 0};
    capture c;
    capture_open(&c);
    assert_int_equal(slew_write_poles(c.fp, &pr, SLEW_FORMAT_JSON),
                     SLEW_ERR_RANGE);
    fclose(c.fp);
    free(c.buf);
}

static void writers_eigen_modes(void **state)
{
    (void)state;
    const slew_bc spring = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    const slew_bc clamped = {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0};
    const slew_bc hub = {.kind = SLEW_BC_SPRING, .ratio = 10.0, .hub_inertia = 0.1};
    const slew_bc pinned = {.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0};
    const double beam[3] = {0.5, 3, 0.2};
    for (int f = 0; f < 3; f++) {
        slew_eigen_table *t = NULL;
        capture c;
        assert_int_equal(slew_analysis_eigen(&spring, 3, NULL, &t, NULL),
                         SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_eigen(c.fp, t, fmt_of(f)), SLEW_OK);
        capture_check(&c, "eigen_spring_3", fmt_of(f));
        slew_eigen_table_free(&t);
        assert_int_equal(slew_analysis_eigen(&clamped, 2, beam, &t, NULL),
                         SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_eigen(c.fp, t, fmt_of(f)), SLEW_OK);
        capture_check(&c, "eigen_clamped_si", fmt_of(f));
        slew_eigen_table_free(&t);

        slew_mode_grid *g = NULL;
        assert_int_equal(slew_analysis_modes(&hub, 2, 6, &g, NULL), SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_modes(c.fp, g, fmt_of(f)), SLEW_OK);
        capture_check(&c, "modes_spring_2", fmt_of(f));
        slew_mode_grid_free(&g);
        assert_int_equal(slew_analysis_modes(&pinned, 2, 3, &g, NULL), SLEW_OK);
        capture_open(&c);
        assert_int_equal(slew_write_modes(c.fp, g, fmt_of(f)), SLEW_OK);
        capture_check(&c, "modes_pinned", fmt_of(f));
        slew_mode_grid_free(&g);
        assert_null(g);
    }
    slew_detail d;
    slew_mode_grid *g = NULL;
    assert_int_equal(slew_analysis_modes(&spring, 10000, 10000, &g, &d),
                     SLEW_ERR_RANGE);
    assert_null(g);
}

/* The paper's Table 2 and Fig. 6 data: the writers print what `slew
 * table2` and `slew slope` printed; the four known misprints. */
static void writers_paper(void **state)
{
    (void)state;
    slew_table2 t2;
    assert_int_equal(slew_analysis_table2(&t2, NULL), SLEW_OK);
    assert_int_equal(t2.mismatches, 4);
    slew_slope *s = NULL;
    assert_int_equal(slew_analysis_slope(1e-2, 10, 5, &s, NULL), SLEW_OK);
    assert_close(s->ratio[0], 1e-2, 0, 0);
    assert_close(s->ratio[4], 10, 0, 0);
    for (int f = 0; f < 3; f++) {
        capture t2c, sc;
        capture_open(&t2c);
        capture_open(&sc);
        assert_int_equal(slew_write_table2(t2c.fp, &t2, fmt_of(f)) |
                             slew_write_slope(sc.fp, s, fmt_of(f)),
                         SLEW_OK);
        capture_check(&t2c, "table2", fmt_of(f));
        capture_check(&sc, "slope_5", fmt_of(f));
    }
    slew_slope_free(&s);
    assert_null(s);
    slew_detail d;
    assert_int_equal(slew_analysis_slope(10, 1, 5, &s, &d), SLEW_ERR_ARG);
    assert_null(s);
    assert_true(d.text[0] != '\0');
    slew_mode_grid *g[SLEW_FIG4_RATIOS];
    assert_int_equal(slew_analysis_fig4(11, g, NULL), SLEW_OK);
    for (int r = 0; r < SLEW_FIG4_RATIOS; r++) {
        assert_int_equal(g[r]->n, 3);
        assert_int_equal(g[r]->points, 11);
        slew_mode_grid_free(&g[r]);
    }
}

/* Eigen tables against tests/ref/eigen_roots.json (mpmath), and a system's
 * table: its kL/EI and j, SI frequencies beta^2 / tau0. */
static void eigen_matches_ref(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_roots.json");
    size_t ic;
    json_t *cj;
    json_array_foreach(json_object_get(ref, "cases"), ic, cj) {
        slew_bc bc = bc_from_ref(cj);
        json_t *roots = json_object_get(cj, "roots");
        size_t n = json_array_size(roots) < 20 ? json_array_size(roots) : 20;
        slew_eigen_table *t = NULL;
        assert_int_equal(slew_analysis_eigen(&bc, n, NULL, &t, NULL), SLEW_OK);
        for (size_t i = 0; i < n; i++) {
            const json_t *r = json_array_get(roots, i);
            size_t idx = (size_t)json_integer_value(json_array_get(r, 0));
            double beta = ref_num(json_array_get(r, 1));
            assert_close(t->modes[idx - 1].beta, beta, 1e-14, 1e-300);
        }
        slew_eigen_table_free(&t);
    }
    json_decref(ref);
    slew_system sys;
    slew_system_default(&sys);
    slew_derived d;
    assert_int_equal(slew_system_derive(&sys, &d), SLEW_OK);
    slew_eigen_table *t = NULL;
    assert_int_equal(slew_analysis_eigen_system(&sys, 3, &t, NULL), SLEW_OK);
    assert_int_equal(t->bc.kind, SLEW_BC_SPRING);
    assert_close(t->bc.ratio, d.ratio, 0, 0);
    assert_true(t->has_si);
    for (size_t i = 0; i < 3; i++)
        assert_close(t->si[i].omega, t->modes[i].beta * t->modes[i].beta / d.tau0,
                     1e-14, 0);
    slew_eigen_table_free(&t);
}

/* A system's mode shapes in SI against tests/ref/eigen_si.json (mpmath):
 * the examples' beams on their servo springs (the unit tests run in
 * tests/, the examples are ../examples). */
static void modes_system_si_matches_ref(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_si.json");
    size_t is;
    json_t *sj;
    json_array_foreach(json_object_get(ref, "systems"), is, sj) {
        char path[256], msg[256];
        snprintf(path, sizeof path, "../%s",
                 json_string_value(json_object_get(sj, "file")));
        slew_system sys;
        assert_int_equal(slew_system_load(path, &sys, msg, sizeof msg), SLEW_OK);
        slew_mode_grid *g = NULL;
        assert_int_equal(slew_analysis_modes_system(&sys, 4, 5, 1, &g, NULL),
                         SLEW_OK);
        assert_true(g->has_si);
        assert_close(g->bc.ratio, ref_num(json_object_get(sj, "ratio")), 1e-15, 0);
        size_t im;
        json_t *mj;
        json_array_foreach(json_object_get(sj, "modes"), im, mj) {
            assert_close(g->freq_hz[im], ref_num(json_object_get(mj, "freq_hz")),
                         1e-13, 0);
            const json_t *phi = json_object_get(mj, "phi_si");
            for (size_t k = 0; k < 5; k++)
                assert_close(g->phi_si[im * 5 + k], ref_num(json_array_get(phi, k)),
                             1e-13, 1e-13);
        }
        slew_mode_grid_free(&g);
    }
    json_decref(ref);
}

static void writers_model(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_kind k[2] = {SLEW_MODEL_CASE2, SLEW_MODEL_OPEN_PINNED};
    const char *const name[2] = {"model_case2_1", "model_open_1"};
    for (int i = 0; i < 2; i++) {
        slew_model *m = NULL;
        assert_int_equal(slew_analysis_model(&sys, k[i], 1, &m, NULL), SLEW_OK);
        for (int f = 0; f < 3; f++) {
            capture c;
            capture_open(&c);
            assert_int_equal(slew_write_model(c.fp, m, fmt_of(f)), SLEW_OK);
            capture_check(&c, name[i], fmt_of(f));
        }
        slew_model_free(&m);
    }
}

/* slew_system_plausibility: the numbers (f1 from beta_1 of
 * tests/ref/eigen_roots.json, mpmath) and each threshold on both sides. */
static void system_plausibility(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_roots.json");
    const json_t *clamped = json_array_get(json_object_get(ref, "cases"), 0);
    assert_string_equal(json_string_value(json_object_get(clamped, "bc")),
                        "clamped");
    double beta1 = ref_num(json_array_get(
        json_array_get(json_object_get(clamped, "roots"), 0), 1));
    json_decref(ref);

    slew_system sys;
    slew_system_default(&sys);
    slew_derived d;
    assert_int_equal(slew_system_derive(&sys, &d), SLEW_OK);
    slew_plausibility p;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, 0);
    assert_close(p.beam_mass, 0.405, 1e-15, 0);
    assert_close(p.rotating_inertia, 0.135 + 1e-4, 1e-15, 0);
    assert_close(p.f1_clamped, beta1 * beta1 / (2 * M_PI * d.tau0), 1e-15, 0);

    sys.rho = SLEW_PLAUSIBLE_RHO_MAX;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, 0);
    sys.rho = nextafter(SLEW_PLAUSIBLE_RHO_MAX, INFINITY);
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, SLEW_IMPLAUSIBLE_RHO); /* not also EI */

    slew_system_default(&sys);
    sys.length = SLEW_PLAUSIBLE_LENGTH_MAX;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, 0);
    sys.length = 1.01 * SLEW_PLAUSIBLE_LENGTH_MAX;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, SLEW_IMPLAUSIBLE_LENGTH);

    /* thinnest_strip = SLEW_PLAUSIBLE_THICKNESS_MIN at EI = h^2 rho c2 / 12 */
    slew_system_default(&sys);
    double ei = SLEW_PLAUSIBLE_THICKNESS_MIN * SLEW_PLAUSIBLE_THICKNESS_MIN *
                sys.rho * SLEW_PLAUSIBLE_SPECIFIC_MODULUS_MAX / 12.0;
    sys.EI = 1.01 * ei;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, 0);
    sys.EI = 0.99 * ei;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, SLEW_IMPLAUSIBLE_EI);
    sys.EI = 7.875e-9; /* the default beam with E in GPa */
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_OK);
    assert_int_equal(p.flags, SLEW_IMPLAUSIBLE_EI);

    assert_int_equal(slew_system_plausibility(NULL, &p), SLEW_ERR_ARG);
    assert_int_equal(slew_system_plausibility(&sys, NULL), SLEW_ERR_ARG);
    sys.rho = -1;
    assert_int_equal(slew_system_plausibility(&sys, &p), SLEW_ERR_ARG);
}

/* The progress callback of the settings: called after each model with the
 * fraction done, ending at 1. */
typedef struct {
    double seen[8];
    int n;
} progress_log;

static void log_progress(double fraction, void *ctx)
{
    progress_log *l = ctx;
    if (l->n < 8)
        l->seen[l->n] = fraction;
    l->n++;
}

static void progress_callback(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    const slew_model_kind two[2] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO};
    slew_time_spec spec = {.kinds = two, .nkinds = 2, .modes = 2,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = 0.05, .dt = 0.01};
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    progress_log log = {{0}, 0};
    set.progress = log_progress;
    set.progress_ctx = &log;
    slew_time_response *r = NULL;
    assert_int_equal(slew_analysis_time(&sys, &spec, &set, &r, NULL), SLEW_OK);
    assert_int_equal(log.n, 2);
    assert_true(log.seen[0] > 0 && log.seen[0] < 1);
    assert_true(log.seen[1] == 1.0);
    slew_time_response_free(&r);
    log.n = 0;
    set.map_points = 3;
    slew_map *m = NULL;
    const slew_model_kind one[1] = {SLEW_MODEL_CASE1};
    assert_int_equal(slew_analysis_map(&sys, one, 1, 2, &set, &m, NULL),
                     SLEW_OK);
    assert_int_equal(log.n, 3);
    assert_true(log.seen[2] == 1.0);
    slew_map_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(writers_poles),
        cmocka_unit_test(writers_freqresp),
        cmocka_unit_test(writers_compare),
        cmocka_unit_test(writers_time),
        cmocka_unit_test(writers_eigen_modes),
        cmocka_unit_test(writers_model),
        cmocka_unit_test(writers_paper),
        cmocka_unit_test(modes_system_si_matches_ref),
        cmocka_unit_test(eigen_matches_ref),
        cmocka_unit_test(computes_match_models_ref),
        cmocka_unit_test(computes_match_exact_ref),
        cmocka_unit_test(freq_grid_clusters),
        cmocka_unit_test(verdict_from_numbers),
        cmocka_unit_test(time_window_policy),
        cmocka_unit_test(default_step_settles),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(system_plausibility),
        cmocka_unit_test(progress_callback),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
