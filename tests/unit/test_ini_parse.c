/* slew_system_parse (a system from memory, used by the fuzz targets) reads
 * exactly as slew_system_load reads the file: same status, same message,
 * same system, for every example and every file in ref/bad_systems/. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slew_io.h"
#include "test_util.h"

/* The whole file at path, malloc'ed; *len its size. */
static char *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    char *buf = NULL;
    size_t cap = 0;
    *len = 0;
    for (;;) {
        buf = realloc(buf, cap += 4096);
        assert_non_null(buf);
        size_t got = fread(buf + *len, 1, cap - *len, fp);
        *len += got;
        if (got == 0)
            break;
    }
    fclose(fp);
    return buf;
}

static size_t same_as_file_in(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t nl = strlen(e->d_name);
        if (nl < 4 || strcmp(e->d_name + nl - 4, ".ini") != 0)
            continue;
        char path[512];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        size_t len;
        char *text = slurp(path, &len);
        slew_system from_file, from_memory;
        memset(&from_file, 0, sizeof from_file);
        memset(&from_memory, 0, sizeof from_memory);
        char msg_file[512], msg_memory[512];
        slew_status st_file =
            slew_system_load(path, &from_file, msg_file, sizeof msg_file);
        slew_status st_memory = slew_system_parse(
            text, len, path, &from_memory, msg_memory, sizeof msg_memory);
        if (st_file != st_memory || strcmp(msg_file, msg_memory) != 0)
            print_error("%s: file %d '%s', memory %d '%s'\n", path, st_file,
                        msg_file, st_memory, msg_memory);
        assert_int_equal(st_file, st_memory);
        assert_string_equal(msg_file, msg_memory);
        assert_memory_equal(&from_file, &from_memory, sizeof from_file);
        free(text);
        n++;
    }
    closedir(d);
    return n;
}

static void memory_reads_as_the_file(void **state)
{
    (void)state;
    assert_true(same_as_file_in("../examples") >= 4);
    assert_true(same_as_file_in("ref/bad_systems") >= 30);
}

static void edge_cases(void **state)
{
    (void)state;
    slew_system s;
    char msg[256];
    /* Empty text: every required key is missing, named with the label. */
    assert_int_equal(slew_system_parse("", 0, "empty", &s, msg, sizeof msg),
                     SLEW_ERR_PARSE);
    assert_non_null(strstr(msg, "empty: [beam] length: missing required key"));
    assert_int_equal(slew_system_parse(NULL, 0, "null", &s, msg, sizeof msg),
                     SLEW_ERR_PARSE);
    /* Not NUL-terminated: only len bytes are read. */
    const char text[] = "[beam]\nlength = 1xyz";
    assert_int_equal(slew_system_parse(text, 17, "cut", &s, msg, sizeof msg),
                     SLEW_ERR_PARSE);
    assert_null(strstr(msg, "xyz"));
    /* A NUL byte inside is refused as in a file. */
    assert_int_equal(slew_system_parse("[beam]\n\0", 8, "nul", &s, msg,
                                       sizeof msg),
                     SLEW_ERR_PARSE);
    assert_non_null(strstr(msg, "nul:2: NUL byte"));
    /* Control characters quoted from the file (found by fuzz_system: a CR
     * inside a key) are replaced, so that the message stays one line. */
    const char cr[] = "[beam]\nl\x01\rength = 1\n";
    assert_int_equal(slew_system_parse(cr, sizeof cr - 1, "cr", &s, msg,
                                       sizeof msg),
                     SLEW_ERR_PARSE);
    assert_non_null(strstr(msg, "cr:2: [beam] l??ength: unknown key"));
    assert_int_equal(slew_system_parse(NULL, 1, "x", &s, msg, sizeof msg),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_system_parse("", 0, NULL, &s, msg, sizeof msg),
                     SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memory_reads_as_the_file),
        cmocka_unit_test(edge_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
