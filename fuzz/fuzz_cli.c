/* libFuzzer target: the command line. The input is argv without the
 * program name, arguments separated by NUL bytes, run through the real
 * dispatch (slew_main) in a private temporary directory that holds the
 * example systems (default.ini, direct-drive.ini, geared.ini,
 * hub-inertia.ini) and nothing else, restored before every run.
 *
 * The contract checked: exit status 0, 1 or 2; a failure (1, 2) says so in
 * exactly one line "slew: ..." on stderr and nothing on stdout; every
 * stderr line starts with "slew: "; no "nan" in what is printed.
 *
 * Kept cheap and harmless on purpose, so that executions stay fast:
 *  - inputs naming a path with '/' are skipped (every file lands in the
 *    temporary directory), and so are ".svg"/".png" plot names (no
 *    gnuplot process per run);
 *  - report, bench, step and friction-map are skipped (seconds per run,
 *    minutes under the sanitizers: friction-map's default is seven
 *    simulations; the library side of step is fuzzed by fuzz_system and
 *    fuzz_params);
 *  - whole numbers are capped: cli_size is wrapped at link time
 *    (-Wl,--wrap=cli_size), parses exactly as before and then lowers
 *    --modes to at most 4 and any other count (--points, ...) to 6. */
#define _GNU_SOURCE
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int __real_cli_size(const char *opt, const char *text, size_t lo, size_t hi,
                    size_t *out);
int __wrap_cli_size(const char *opt, const char *text, size_t lo, size_t hi,
                    size_t *out);

#define REQUIRE(cond)                                                        \
    do {                                                                     \
        if (!(cond))                                                         \
            __builtin_trap();                                                \
    } while (0)

int __wrap_cli_size(const char *opt, const char *text, size_t lo, size_t hi,
                    size_t *out)
{
    int rc = __real_cli_size(opt, text, lo, hi, out);
    size_t cap = strcmp(opt, "--modes") == 0 ? 4 : 6;
    if (rc == 0 && *out > cap)
        *out = lo > cap ? lo : cap;
    return rc;
}

static const char *const example_names[] = {"default.ini", "direct-drive.ini",
                                            "geared.ini", "hub-inertia.ini"};
enum { NEXAMPLES = sizeof example_names / sizeof example_names[0] };
static char *example_text[NEXAMPLES];
static size_t example_len[NEXAMPLES];
static char workdir[64];
/* The directory libFuzzer was started in: the runs happen in workdir, and
 * libFuzzer's relative paths (corpus, -artifact_prefix) must keep
 * meaning what they meant between runs. A crash report written during a
 * run lands in workdir unless -artifact_prefix is absolute. */
static int home = -1;

static char *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *buf = malloc(1 << 16);
    *len = buf ? fread(buf, 1, 1 << 16, fp) : 0;
    fclose(fp);
    return buf;
}

static int remove_entry(const char *path, const struct stat *st, int type,
                        struct FTW *ftw)
{
    (void)st;
    (void)type;
    if (ftw->level > 0)
        remove(path);
    return 0;
}

/* The directory back to the examples alone (the last run may have
 * written files, or overwritten an example with -o). */
static void restore_workdir(void)
{
    nftw(workdir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    for (size_t i = 0; i < NEXAMPLES; i++) {
        FILE *fp = fopen(example_names[i], "wb");
        REQUIRE(fp);
        fwrite(example_text[i], 1, example_len[i], fp);
        REQUIRE(fclose(fp) == 0);
    }
}

static void remove_workdir(void)
{
    nftw(workdir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    rmdir(workdir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    for (size_t i = 0; i < NEXAMPLES; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", SLEW_FUZZ_EXAMPLES,
                 example_names[i]);
        example_text[i] = slurp(path, &example_len[i]);
        if (!example_text[i]) {
            fprintf(stderr, "fuzz_cli: cannot read %s\n", path);
            exit(1);
        }
    }
    const char *tmp = getenv("TMPDIR");
    snprintf(workdir, sizeof workdir, "%s/slew-fuzz-cli-XXXXXX",
             tmp && strlen(tmp) < 32 ? tmp : "/tmp");
    home = open(".", O_RDONLY | O_DIRECTORY);
    if (home < 0 || !mkdtemp(workdir)) {
        fprintf(stderr, "fuzz_cli: cannot make %s: %s\n", workdir,
                strerror(errno));
        exit(1);
    }
    atexit(remove_workdir);
    return 0;
}

/* Inputs the harness does not run (see the top of the file). */
static int skipped(char **args, size_t n)
{
    if (n >= 2 && (strcmp(args[1], "report") == 0 ||
                   strcmp(args[1], "bench") == 0 ||
                   strcmp(args[1], "step") == 0 ||
                   strcmp(args[1], "friction-map") == 0))
        return 1;
    for (size_t i = 1; i < n; i++)
        if (strchr(args[i], '/') || strcasestr(args[i], ".svg") ||
            strcasestr(args[i], ".png"))
            return 1;
    return 0;
}

/* stderr of a run: lines "slew: ...", exactly one when it failed. */
static void check_stderr(const char *err, size_t len, int rc)
{
    REQUIRE(rc == CLI_EXIT_OK || rc == CLI_EXIT_FAIL || rc == CLI_EXIT_USAGE);
    REQUIRE(strlen(err) == len); /* no NUL byte in a message */
    size_t lines = 0;
    for (const char *p = err; *p;) {
        REQUIRE(strncmp(p, "slew: ", 6) == 0);
        const char *nl = strchr(p, '\n');
        REQUIRE(nl && nl > p + 6); /* complete, not empty */
        lines++;
        p = nl + 1;
    }
    if (rc != CLI_EXIT_OK)
        REQUIRE(lines == 1);
}

/* A NaN printed: "nan" (any case) as a word of its own ("-nan" too; not
 * the letters inside "dominant"). Compared by hand: libFuzzer hooks
 * strncasecmp, which made scanning a long output take seconds. */
static int has_nan(const char *text, size_t len)
{
    for (size_t i = 0; i + 3 <= len; i++)
        if ((text[i] | 0x20) == 'n' && (text[i + 1] | 0x20) == 'a' &&
            (text[i + 2] | 0x20) == 'n' &&
            (i == 0 || !isalpha((unsigned char)text[i - 1])) &&
            (i + 3 == len || !isalpha((unsigned char)text[i + 3])))
            return 1;
    return 0;
}

enum { MAX_ARGS = 32 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* argv: "slew", then the NUL-separated arguments (a copy that ends in
     * a NUL, so the last one is terminated too). */
    char *copy = malloc(size + 1);
    REQUIRE(copy);
    memcpy(copy, data, size);
    copy[size] = '\0';
    char *args[MAX_ARGS + 2];
    size_t n = 0;
    args[n++] = "slew";
    for (char *p = copy; p < copy + size;) {
        if (n == MAX_ARGS + 1) {
            free(copy);
            return 0;
        }
        args[n++] = p;
        p += strlen(p) + 1;
    }
    args[n] = NULL;
    if (skipped(args, n)) {
        free(copy);
        return 0;
    }
    REQUIRE(chdir(workdir) == 0);
    restore_workdir();

    FILE *real_out = stdout, *real_err = stderr;
    char *out_text = NULL, *err_text = NULL;
    size_t out_len = 0, err_len = 0;
    stdout = open_memstream(&out_text, &out_len);
    stderr = open_memstream(&err_text, &err_len);
    REQUIRE(stdout && stderr);
    int rc = slew_main((int)n, args);
    fclose(stdout);
    fclose(stderr);
    stdout = real_out;
    stderr = real_err;

    REQUIRE(fchdir(home) == 0);

    check_stderr(err_text, err_len, rc);
    if (rc != CLI_EXIT_OK) /* a failure leaves no half output */
        REQUIRE(out_len == 0);
    REQUIRE(!has_nan(out_text, out_len));
    free(out_text);
    free(err_text);
    free(copy);
    return 0;
}
