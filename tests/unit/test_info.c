/* The writers of `slew info` (slew_write_info, slew_write_info_warnings):
 * every format holds the system's inputs and slew_system_derive's and
 * slew_system_plausibility's numbers, the rig's rows where they are set,
 * and one warning line per unit slip. */
#include <stdlib.h>

#include "test_util.h"

#include "slew_analysis.h"

typedef struct {
    slew_system sys;
    slew_derived d;
    slew_plausibility pl;
} info;

static void compute(info *i)
{
    assert_int_equal(slew_system_derive(&i->sys, &i->d), SLEW_OK);
    assert_int_equal(slew_system_plausibility(&i->sys, &i->pl), SLEW_OK);
}

/* The writer's output for i in fmt, malloc'ed. */
static char *written(const info *i, const char *name, slew_format fmt)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    assert_int_equal(slew_write_info(fp, name, &i->sys, &i->d, &i->pl, fmt),
                     SLEW_OK);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

static void test_table(void **state)
{
    (void)state;
    info i;
    slew_system_default(&i.sys);
    compute(&i);
    char *t = written(&i, NULL, SLEW_FORMAT_TABLE);
    assert_non_null(strstr(t, "System: (embedded default)\n\nparameter "));
    assert_non_null(strstr(t, "\nderived "));
    assert_non_null(strstr(t, "f1_clamped"));
    char want[128];
    snprintf(want, sizeof want, "%14.6g  kg/m\n", i.sys.rho);
    assert_non_null(strstr(t, want));
    snprintf(want, sizeof want, "%14d  (", i.d.paper_case);
    assert_non_null(strstr(t, want));
    assert_null(strstr(t, "payload_mass")); /* the rig's rows: when set */
    assert_null(strstr(t, "nonlinear"));
    free(t);

    i.sys.payload_mass = 0.25;
    i.sys.friction_coulomb = 0.01;
    compute(&i);
    t = written(&i, "rig.ini", SLEW_FORMAT_TABLE);
    assert_non_null(strstr(t, "System: rig.ini\n"));
    assert_non_null(strstr(t, "payload_mass"));
    assert_non_null(strstr(t, "I_payload"));
    assert_non_null(strstr(t, "(sim): nonlinear"));
    free(t);
}

/* CSV: quantity,value,unit rows that read back to the numbers exactly. */
static void test_csv(void **state)
{
    (void)state;
    info i;
    slew_system_default(&i.sys);
    i.sys.payload_mass = 0.25;
    compute(&i);
    char *t = written(&i, NULL, SLEW_FORMAT_CSV);
    assert_memory_equal(t, "quantity,value,unit\n", 20);
    const struct {
        const char *key;
        double value;
    } want[] = {{"EI", i.sys.EI},          {"Kp", i.sys.Kp},
                {"payload_mass", 0.25},    {"k", i.d.k},
                {"tau0", i.d.tau0},        {"f1_clamped", i.pl.f1_clamped},
                {"I_payload", i.d.I_payload}};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        char head[64];
        snprintf(head, sizeof head, "\n%s,", want[k].key);
        const char *at = strstr(t, head);
        assert_non_null(at);
        assert_true(strtod(at + strlen(head), NULL) == want[k].value);
    }
    assert_null(strstr(t, "payload_inertia")); /* 0: not listed */
    char last[32];
    snprintf(last, sizeof last, "\ncase,%d,-\n", i.d.paper_case);
    assert_non_null(strstr(t, last));
    assert_int_equal(strlen(strstr(t, last)), strlen(last));
    free(t);
}

/* JSON: every number, the rig's inputs always, the slips by field. */
static void test_json(void **state)
{
    (void)state;
    info i;
    slew_system_default(&i.sys);
    i.sys.rho = 7850; /* a density in kg/m^3 */
    i.sys.length = 420; /* in mm */
    compute(&i);
    assert_int_equal(i.pl.flags, SLEW_IMPLAUSIBLE_RHO | SLEW_IMPLAUSIBLE_LENGTH);
    char *t = written(&i, NULL, SLEW_FORMAT_JSON);
    json_error_t err;
    json_t *root = json_loads(t, 0, &err);
    assert_non_null(root);
    assert_true(json_real_value(json_object_get(root, "k")) == i.d.k);
    assert_true(json_real_value(json_object_get(root, "beam_mass")) ==
                i.pl.beam_mass);
    assert_int_equal(json_integer_value(json_object_get(root, "case")),
                     i.d.paper_case);
    json_t *w = json_object_get(root, "warnings");
    assert_int_equal(json_array_size(w), 2);
    assert_string_equal(json_string_value(json_array_get(w, 0)), "rho");
    assert_string_equal(json_string_value(json_array_get(w, 1)), "length");
    json_t *sys = json_object_get(root, "system");
    assert_true(json_real_value(json_object_get(sys, "rho")) == 7850);
    assert_non_null(json_object_get(sys, "payload_mass"));
    assert_non_null(json_object_get(sys, "encoder_counts"));
    assert_non_null(json_object_get(root, "I_payload"));
    json_decref(root);
    free(t);
}

static void test_warnings(void **state)
{
    (void)state;
    info i;
    slew_system_default(&i.sys);
    compute(&i);
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_int_equal(slew_write_info_warnings(fp, "p: ", &i.sys, &i.pl),
                     SLEW_OK);
    fclose(fp);
    assert_int_equal(len, 0); /* a plausible system: nothing */
    free(buf);

    i.sys.rho = 7850;
    i.sys.length = 420;
    compute(&i);
    fp = open_memstream(&buf, &len);
    assert_int_equal(slew_write_info_warnings(fp, "p: ", &i.sys, &i.pl),
                     SLEW_OK);
    fclose(fp);
    char want[256];
    snprintf(want, sizeof want,
             "p: rho = 7850 kg/m makes the 420 m beam weigh %.4g kg: a "
             "density in kg/m^3? rho is the mass per length (density x "
             "cross-section area)\n"
             "p: length = 420 m: in millimetres? the length is in metres\n",
             7850.0 * 420.0);
    assert_string_equal(buf, want);
    free(buf);

    slew_system_default(&i.sys);
    i.sys.EI *= 1e-9; /* E in GPa */
    compute(&i);
    assert_int_equal(i.pl.flags, SLEW_IMPLAUSIBLE_EI);
    fp = open_memstream(&buf, &len);
    assert_int_equal(slew_write_info_warnings(fp, NULL, &i.sys, &i.pl),
                     SLEW_OK);
    fclose(fp);
    assert_non_null(strstr(buf, "E in GPa? E is in Pa (N/m^2), EI in N m^2\n"));
    assert_memory_equal(buf, "EI = ", 5);
    free(buf);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    info i;
    slew_system_default(&i.sys);
    compute(&i);
    assert_int_equal(slew_write_info(NULL, NULL, &i.sys, &i.d, &i.pl,
                                     SLEW_FORMAT_TABLE),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_write_info(stdout, NULL, &i.sys, NULL, &i.pl,
                                     SLEW_FORMAT_TABLE),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_write_info_warnings(stderr, NULL, NULL, &i.pl),
                     SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_csv),
        cmocka_unit_test(test_json),
        cmocka_unit_test(test_warnings),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
