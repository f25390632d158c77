/* The text grammar of the options' values: a sweep's specification
 * (slew_sweep_grid_parse, slew_sweep_dist_parse, slew_sweep_what_parse,
 * slew_sweep_format_parse), a list of system keys (slew_system_keys_parse)
 * and an output's name (slew_output_parse): what each accepts, and the one
 * line each refusal leaves in msg. */
#include <stdlib.h>

#include "test_util.h"

#include "slew_analysis.h"
#include "slew_sweep.h"

static slew_sweep *sweep_of_default(void)
{
    slew_system sys;
    slew_system_default(&sys);
    slew_sweep *sw = NULL;
    assert_int_equal(slew_sweep_create(&sys, &sw), SLEW_OK);
    return sw;
}

static size_t key(const char *name)
{
    size_t k;
    assert_int_equal(slew_system_key_find(name, &k), SLEW_OK);
    return k;
}

/* spec refused by parse with exactly the message want. */
typedef slew_status (*spec_parse)(slew_sweep *, const char *, char *, size_t);
static void refused(spec_parse parse, slew_sweep *sw, const char *spec,
                    const char *want)
{
    char msg[512] = "";
    assert_int_equal(parse(sw, spec, msg, sizeof msg), SLEW_ERR_ARG);
    assert_string_equal(msg, want);
}

/* Each of specs[0..n-1] refused with "OPTION SPEC: expected". */
static void refused_syntax(spec_parse parse, slew_sweep *sw,
                           const char *option, const char *const *specs,
                           size_t n, const char *expected)
{
    for (size_t i = 0; i < n; i++) {
        char want[256];
        snprintf(want, sizeof want, "%s %s: %s", option, specs[i], expected);
        refused(parse, sw, specs[i], want);
    }
}

static void test_grid_accepted(void **state)
{
    (void)state;
    slew_sweep *sw = sweep_of_default();
    char msg[256];
    assert_int_equal(slew_sweep_grid_parse(sw, "Kp=10:300:3", msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_grid_parse(sw, "hub.inertia=0:2e-2:+2", msg,
                                           sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_grid_parse(sw, "EI=1:100:5:log", msg,
                                           sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_points(sw), 30);
    assert_int_equal(slew_sweep_columns(sw, SLEW_SWEEP_DERIVED, 1), SLEW_OK);
    assert_int_equal(slew_sweep_nkeys(sw), 3);
    assert_string_equal(slew_sweep_col_name(sw, 0), "servo.Kp");
    assert_string_equal(slew_sweep_col_name(sw, 1), "hub.inertia");
    assert_string_equal(slew_sweep_col_name(sw, 2), "beam.EI");
    slew_sweep_free(&sw);
}

/* The same points as slew_sweep_grid called with the numbers. */
static void test_grid_equals_call(void **state)
{
    (void)state;
    slew_sweep *a = sweep_of_default(), *b = sweep_of_default();
    char msg[256];
    assert_int_equal(slew_sweep_grid_parse(a, "Kp=1.5:20:4:log", msg,
                                           sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_grid(b, key("Kp"), 1.5, 20, 4, 1), SLEW_OK);
    assert_int_equal(slew_sweep_columns(a, SLEW_SWEEP_DERIVED, 1), SLEW_OK);
    assert_int_equal(slew_sweep_columns(b, SLEW_SWEEP_DERIVED, 1), SLEW_OK);
    slew_sweep_row *ra = NULL, *rb = NULL;
    assert_int_equal(slew_sweep_rows_alloc(a, 4, &ra), SLEW_OK);
    assert_int_equal(slew_sweep_rows_alloc(b, 4, &rb), SLEW_OK);
    assert_int_equal(slew_sweep_run(a, 0, 4, 1, ra), SLEW_OK);
    assert_int_equal(slew_sweep_run(b, 0, 4, 1, rb), SLEW_OK);
    for (size_t p = 0; p < 4; p++)
        assert_memory_equal(ra[p].values, rb[p].values,
                            slew_sweep_ncols(a) * sizeof(double));
    slew_sweep_rows_free(&ra, 4);
    slew_sweep_rows_free(&rb, 4);
    slew_sweep_free(&a);
    slew_sweep_free(&b);
}

static void test_grid_refused(void **state)
{
    (void)state;
    slew_sweep *sw = sweep_of_default();
    const char *syntax[] = {"Kp", "Kp=1:2", "Kp=1:2:3:lin", "Kp=1:2:3:log:x",
                            "Kp=x:2:3", "Kp=1:2:0", "Kp=1:2:-3", "Kp=1:2:3.0",
                            "Kp=1::2:3", "Kp=1:inf:3", "Kp=1:2:", "Kp= 1:2:3",
                            "Kp=1e309:2:3"};
    refused_syntax(slew_sweep_grid_parse, sw, "--vary", syntax,
                   sizeof syntax / sizeof syntax[0],
                   "expected KEY=FROM:TO:N[:log]");
    refused(slew_sweep_grid_parse, sw, "nonsense=1:2:3",
            "'nonsense' is not a system key (beam.length, beam.EI, servo.Kp, "
            "payload.mass, ...)");
    refused(slew_sweep_grid_parse, sw, "inertia=1:2:3",
            "'inertia' names more than one key; give section.key (e.g. "
            "hub.inertia or payload.inertia)");
    refused(slew_sweep_grid_parse, sw, "Kp=-1:2:3:log",
            "--vary Kp=-1:2:3:log: a log axis needs FROM, TO > 0");
    assert_int_equal(slew_sweep_points(sw), 0);
    char msg[256];
    assert_int_equal(slew_sweep_grid_parse(sw, "Kp=1:2:3", msg, sizeof msg),
                     SLEW_OK);
    refused(slew_sweep_grid_parse, sw, "servo.Kp=1:2:3",
            "--vary servo.Kp=1:2:3: key given twice, or mixed with --samples "
            "or --monte-carlo");
    refused(slew_sweep_grid_parse, sw, "EI=1:2:1000000000000",
            "--vary: more than 1099511627776 points in all");
    slew_sweep_free(&sw);
}

static void test_dist(void **state)
{
    (void)state;
    slew_sweep *sw = sweep_of_default();
    char msg[256];
    refused(slew_sweep_dist_parse, sw, "EI=normal(1,1)",
            "--dist EI=normal(1,1): needs SD > 0, finite, and a key given "
            "once"); /* not a Monte Carlo sweep yet */
    assert_int_equal(slew_sweep_monte_carlo(sw, 10, 1), SLEW_OK);
    assert_int_equal(slew_sweep_dist_parse(sw, "EI=normal(7.875,0.4)", msg,
                                           sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_dist_parse(sw, "payload.mass=uniform(0,5e-2)",
                                           msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_dist_parse(sw, "Kp=lognormal(-1,.5)", msg,
                                           sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_sweep_nkeys(sw), 3);
    const char *syntax[] = {"EI", "EI=normal", "EI=normal(1)", "EI=normal(1,2",
                            "EI=normal(1,2)x", "EI=normal(1,2,3)",
                            "EI=Normal(1,2)", "EI=normal( 1,2)",
                            "EI=normal(nan,1)", "EI=(1,2)", "EI=normal(1,)"};
    refused_syntax(slew_sweep_dist_parse, sw, "--dist", syntax,
                   sizeof syntax / sizeof syntax[0],
                   "expected KEY=normal(MU,SD), uniform(A,B) or "
                   "lognormal(MU,SD)");
    refused(slew_sweep_dist_parse, sw, "Kb=gamma(1,2)",
            "--dist Kb=gamma(1,2): unknown distribution 'gamma' (normal, "
            "uniform, lognormal)");
    refused(slew_sweep_dist_parse, sw, "nonsense=normal(1,2)",
            "'nonsense' is not a system key (beam.length, beam.EI, servo.Kp, "
            "payload.mass, ...)");
    refused(slew_sweep_dist_parse, sw, "Kb=uniform(3,2)",
            "--dist Kb=uniform(3,2): needs A < B, finite");
    refused(slew_sweep_dist_parse, sw, "Kb=normal(1,-1)",
            "--dist Kb=normal(1,-1): needs SD > 0, finite, and a key given "
            "once");
    refused(slew_sweep_dist_parse, sw, "EI=normal(1,1)",
            "--dist EI=normal(1,1): needs SD > 0, finite, and a key given "
            "once");
    assert_int_equal(slew_sweep_nkeys(sw), 3);
    slew_sweep_free(&sw);
}

static void test_what(void **state)
{
    (void)state;
    unsigned what = 0;
    char msg[256];
    assert_int_equal(slew_sweep_what_parse("poles", &what, msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(what, SLEW_SWEEP_POLES);
    assert_int_equal(slew_sweep_what_parse("metrics,derived,compare,poles",
                                           &what, msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(what, SLEW_SWEEP_DERIVED | SLEW_SWEEP_POLES |
                               SLEW_SWEEP_COMPARE | SLEW_SWEEP_METRICS);
    const struct {
        const char *list, *want;
    } bad[] = {
        {"", "--compute: empty list"},
        {"poles,", "--compute: empty item 2 in 'poles,'"},
        {",poles", "--compute: empty item 1 in ',poles'"},
        {"poles,,derived", "--compute: empty item 2 in 'poles,,derived'"},
        {"nonsense", "--compute: unknown item 'nonsense' (derived, poles, "
                     "compare, metrics)"},
        {"poles,pole", "--compute: unknown item 'pole' (derived, poles, "
                       "compare, metrics)"},
        {"Poles", "--compute: unknown item 'Poles' (derived, poles, compare, "
                  "metrics)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        what = 77;
        assert_int_equal(slew_sweep_what_parse(bad[i].list, &what, msg,
                                               sizeof msg),
                         SLEW_ERR_ARG);
        assert_string_equal(msg, bad[i].want);
        assert_int_equal(what, 77);
    }
}

static void test_format(void **state)
{
    (void)state;
    slew_sweep_format f = SLEW_SWEEP_CSV;
    assert_int_equal(slew_sweep_format_parse("jsonl", &f), SLEW_OK);
    assert_int_equal(f, SLEW_SWEEP_JSONL);
    assert_int_equal(slew_sweep_format_parse("csv", &f), SLEW_OK);
    assert_int_equal(f, SLEW_SWEEP_CSV);
    assert_int_equal(slew_sweep_format_parse("json", &f), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_format_parse("CSV", &f), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_format_parse(NULL, &f), SLEW_ERR_ARG);
}

static void test_keys(void **state)
{
    (void)state;
    size_t keys[8], n = 99;
    char names[8][SLEW_SYSTEM_KEY_SPELLING], msg[256];
    assert_int_equal(slew_system_keys_parse("EI,hub.inertia,Kp", 8, keys, &n,
                                            names, msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(n, 3);
    assert_int_equal(keys[0], key("beam.EI"));
    assert_int_equal(keys[1], key("hub.inertia"));
    assert_int_equal(keys[2], key("servo.Kp"));
    assert_string_equal(names[0], "EI"); /* as the list spells them */
    assert_string_equal(names[1], "hub.inertia");
    assert_int_equal(slew_system_keys_parse("kp", 1, keys, &n, NULL, msg,
                                            sizeof msg),
                     SLEW_OK);
    assert_int_equal(keys[0], key("servo.Kp"));
    const struct {
        const char *list, *want;
    } bad[] = {
        {"", "empty list"},
        {"EI,", "empty item 2 in 'EI,'"},
        {",EI", "empty item 1 in ',EI'"},
        {"a,b,c,d,e,f,g,h,", "empty item 9 in 'a,b,c,d,e,f,g,h,'"},
        {"EI,Kp,Kv", "3 keys, at most 2"},
        {"EI,nonsense", "'nonsense' is not a system key (beam.length, "
                        "beam.EI, servo.Kp, payload.mass, ...)"},
        {"inertia", "'inertia' names more than one key; give section.key "
                    "(e.g. hub.inertia or payload.inertia)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        n = 99;
        assert_int_equal(slew_system_keys_parse(bad[i].list, 2, keys, &n,
                                                names, msg, sizeof msg),
                         SLEW_ERR_ARG);
        assert_string_equal(msg, bad[i].want);
        assert_int_equal(n, 0);
    }
}

static void test_output_names(void **state)
{
    (void)state;
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        slew_output got = SLEW_OUT_COUNT;
        assert_int_equal(slew_output_parse(slew_output_short_name(o), &got),
                         SLEW_OK);
        assert_int_equal(got, o);
        got = SLEW_OUT_COUNT;
        assert_int_equal(slew_output_parse(slew_output_name(o), &got),
                         SLEW_OK);
        assert_int_equal(got, o);
    }
    slew_output got = SLEW_OUT_STRAIN;
    assert_int_equal(slew_output_parse("tipdef", &got), SLEW_OK);
    assert_int_equal(got, SLEW_OUT_TIP_DEFLECTION);
    const char *bad[] = {"", "Hub", "hub ", "unknown", "?", "tip_"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        got = SLEW_OUT_STRAIN;
        assert_int_equal(slew_output_parse(bad[i], &got), SLEW_ERR_ARG);
        assert_int_equal(got, SLEW_OUT_STRAIN);
    }
    assert_int_equal(slew_output_parse(NULL, &got), SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_accepted),
        cmocka_unit_test(test_grid_equals_call),
        cmocka_unit_test(test_grid_refused),
        cmocka_unit_test(test_dist),
        cmocka_unit_test(test_what),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_keys),
        cmocka_unit_test(test_output_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
