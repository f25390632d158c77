/* System files: the examples load (and match what gen_models.py read from
 * them with Python's configparser), and every file in ref/bad_systems/ is
 * rejected with the expected one-line message naming file, line and key. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "slew.h"
#include "slew_io.h"
#include "test_util.h"

static void examples_load_and_match_reference(void **state)
{
    (void)state;
    json_t *ref = load_ref("models.json");
    const json_t *systems = json_object_get(ref, "systems");
    size_t loaded = 0;
    for (size_t i = 0; i < json_array_size(systems); i++) {
        const json_t *e = json_array_get(systems, i);
        const char *name = json_string_value(json_object_get(e, "name"));
        char path[256];
        snprintf(path, sizeof path, "../examples/%s.ini", name);
        if (access(path, R_OK) != 0)
            continue; /* systems made up in the generator */
        slew_system s;
        char msg[256] = "";
        slew_status st = slew_system_load(path, &s, msg, sizeof msg);
        if (st != SLEW_OK)
            print_error("%s\n", msg);
        assert_int_equal(st, SLEW_OK);
        const json_t *r = json_object_get(e, "system");
        /* E*I and density*area are one rounding each */
        assert_close(s.length, ref_num(json_object_get(r, "length")), 0, 0);
        assert_close(s.EI, ref_num(json_object_get(r, "EI")), 2.3e-16, 0);
        assert_close(s.rho, ref_num(json_object_get(r, "rho")), 2.3e-16, 0);
        assert_close(s.Kt, ref_num(json_object_get(r, "Kt")), 0, 0);
        assert_close(s.Kb, ref_num(json_object_get(r, "Kb")), 0, 0);
        assert_close(s.Ra, ref_num(json_object_get(r, "Ra")), 0, 0);
        assert_close(s.Im, ref_num(json_object_get(r, "Im")), 0, 0);
        assert_close(s.cv, ref_num(json_object_get(r, "cv")), 0, 0);
        assert_close(s.gear_ratio, ref_num(json_object_get(r, "gear_ratio")), 0, 0);
        assert_close(s.hub_inertia, ref_num(json_object_get(r, "hub_inertia")), 0, 0);
        assert_close(s.Kp, ref_num(json_object_get(r, "Kp")), 0, 0);
        assert_close(s.Kv, ref_num(json_object_get(r, "Kv")), 0, 0);
        loaded++;
    }
    assert_true(loaded >= 4); /* default, direct-drive, geared, hub-inertia */
    json_decref(ref);

    /* The numbers: direct drive near kL/EI = 1, geared N_g ~ 50 with
     * kL/EI > 10. */
    slew_system s;
    slew_derived d;
    char msg[256];
    assert_int_equal(slew_system_load("../examples/direct-drive.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
    assert_true(d.ratio > 0.5 && d.ratio < 2 && s.gear_ratio == 1);
    assert_int_equal(slew_system_load("../examples/geared.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
    assert_true(d.ratio > 10 && s.gear_ratio >= 40 && s.gear_ratio <= 60);
    assert_int_equal(d.paper_case, 1);
    assert_int_equal(slew_system_load("../examples/hub-inertia.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    assert_true(s.hub_inertia > 0 && s.Kv > 0);
    /* default.ini is the embedded default */
    slew_system def;
    slew_system_default(&def);
    assert_int_equal(slew_system_load("../examples/default.ini", &s, msg,
                                      sizeof msg), SLEW_OK);
    assert_memory_equal(&s, &def, sizeof s);
}

static void bad_systems_are_rejected(void **state)
{
    (void)state;
    json_t *expected = load_ref("bad_systems/expected.json");
    /* every file in the folder is listed, so none goes untested */
    DIR *dir = opendir("ref/bad_systems");
    assert_non_null(dir);
    size_t files = 0;
    struct dirent *de;
    while ((de = readdir(dir))) {
        size_t n = strlen(de->d_name);
        if (n > 4 && strcmp(de->d_name + n - 4, ".ini") == 0) {
            if (!json_object_get(expected, de->d_name))
                print_error("%s not in expected.json\n", de->d_name);
            assert_non_null(json_object_get(expected, de->d_name));
            files++;
        }
    }
    closedir(dir);
    assert_int_equal(files, json_object_size(expected));
    assert_true(files >= 30);

    const char *name;
    json_t *e;
    json_object_foreach(expected, name, e) {
        char path[256], want[320];
        snprintf(path, sizeof path, "ref/bad_systems/%s", name);
        slew_system s;
        memset(&s, 0x5a, sizeof s);
        slew_system before = s;
        char msg[512];
        slew_status st = slew_system_load(path, &s, msg, sizeof msg);
        if (st == SLEW_OK)
            print_error("%s was accepted\n", name);
        assert_true(st == SLEW_ERR_PARSE || st == SLEW_ERR_ARG);
        assert_memory_equal(&s, &before, sizeof s); /* untouched */
        int line = (int)json_integer_value(json_object_get(e, "line"));
        if (line > 0)
            snprintf(want, sizeof want, "%s:%d: ", path, line);
        else
            snprintf(want, sizeof want, "%s: ", path);
        const char *where = json_string_value(json_object_get(e, "where"));
        const char *needle = json_string_value(json_object_get(e, "needle"));
        if (strncmp(msg, want, strlen(want)) != 0 || !strstr(msg, where) ||
            !strstr(msg, needle) || strchr(msg, '\n'))
            print_error("%s: message '%s', want prefix '%s', '%s', '%s'\n",
                        name, msg, want, where, needle);
        assert_true(strncmp(msg, want, strlen(want)) == 0);
        assert_non_null(strstr(msg, where));
        assert_non_null(strstr(msg, needle));
        assert_null(strchr(msg, '\n'));
    }
    json_decref(expected);
}

static const char *write_tmp(const char *text, char *path, size_t len)
{
    snprintf(path, len, "/tmp/slew-test-ini-XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

/* What a hand-written file may look like: BOM, CRLF, indentation, ';' and
 * '#' comments, keys in any case, E/I and density/area, optional keys left
 * out (they mean absent, not the embedded default). */
static void lenient_where_harmless(void **state)
{
    (void)state;
    char path[64], msg[256];
    write_tmp("\xEF\xBB\xBF; a comment\r\n[ beam ]\r\n  Length = 2 # m\r\n"
              "\tE = 70e9\r\n I = 1.125e-10\r\ndensity = 2700\r\n"
              "area = 1.5e-4 ; m^2\r\n\r\n[MOTOR]\r\nkt=0.1\r\nKB : 0.1\r\n"
              "Ra=2\r\nIm=0\r\n[servo]\r\nKp=+1.5E2\r\n",
              path, sizeof path);
    slew_system s;
    slew_status st = slew_system_load(path, &s, msg, sizeof msg);
    if (st != SLEW_OK)
        print_error("%s\n", msg);
    assert_int_equal(st, SLEW_OK);
    assert_close(s.length, 2.0, 0, 0);
    assert_close(s.EI, 70e9 * 1.125e-10, 1e-16, 0);
    assert_close(s.rho, 2700 * 1.5e-4, 1e-16, 0);
    assert_close(s.Kp, 150.0, 0, 0);
    assert_close(s.Kb, 0.1, 0, 0);
    assert_close(s.cv, 0.0, 0, 0);
    assert_close(s.gear_ratio, 1.0, 0, 0);
    assert_close(s.hub_inertia, 0.0, 0, 0);
    assert_close(s.Kv, 0.0, 0, 0);
    unlink(path);
}

static void io_errors_and_small_buffers(void **state)
{
    (void)state;
    slew_system s;
    char msg[256];
    assert_int_equal(slew_system_load("ref/no-such-file.ini", &s, msg,
                                      sizeof msg), SLEW_ERR_IO);
    assert_non_null(strstr(msg, "ref/no-such-file.ini: cannot open"));
    assert_int_equal(slew_system_load("ref", &s, msg, sizeof msg) == SLEW_OK,
                     0); /* a directory */
    assert_int_equal(slew_system_load(NULL, &s, msg, sizeof msg), SLEW_ERR_ARG);
    assert_int_equal(slew_system_load("../examples/geared.ini", NULL, msg,
                                      sizeof msg), SLEW_ERR_ARG);
    /* a short buffer truncates, never overflows; no buffer is fine */
    char tiny[8];
    assert_int_equal(slew_system_load("ref/bad_systems/unknown_key.ini", &s,
                                      tiny, sizeof tiny), SLEW_ERR_PARSE);
    assert_true(strlen(tiny) < sizeof tiny);
    assert_int_equal(slew_system_load("ref/bad_systems/unknown_key.ini", &s,
                                      NULL, 0), SLEW_ERR_PARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(examples_load_and_match_reference),
        cmocka_unit_test(bad_systems_are_rejected),
        cmocka_unit_test(lenient_where_harmless),
        cmocka_unit_test(io_errors_and_small_buffers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
