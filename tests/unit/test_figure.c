/* The figures of libslew_io (slew_figure_*, slew_figures_*): a figure is
 * put in place only when gnuplot drew it, a failure gives gnuplot's reason
 * in one line and leaves no file and no temporary, a bad name or a missing
 * gnuplot is refused, and a signal removes the temporaries. The CLI's use
 * of them is checked end to end in tests/e2e/test_output_safety.py. The
 * tests that need gnuplot are skipped without it. */
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "slew_io.h"
#include "test_dir.h"

static long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static void skip_without_gnuplot(void)
{
    if (system("command -v gnuplot >/dev/null 2>&1") != 0)
        skip();
}

/* The script of a figure, as a slew_figure_draw. */
static slew_status draw_text(FILE *gp, const void *script)
{
    return fputs(script, gp) < 0 ? SLEW_ERR_IO : SLEW_OK;
}

static slew_status draw_refused(FILE *gp, const void *arg)
{
    (void)gp;
    (void)arg;
    return SLEW_ERR_ARG;
}

static void writes_svg_and_png(void **state)
{
    (void)state;
    skip_without_gnuplot();
    char msg[256] = "";
    const char *svg = in_dir("a.svg"), *png = in_dir("a.png");
    assert_int_equal(slew_figure_write(svg, draw_text, "plot x\n", msg,
                                       sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_figure_write(png, draw_text, "plot x\n", msg,
                                       sizeof msg),
                     SLEW_OK);
    char head[8] = {0};
    FILE *fp = fopen(svg, "r");
    assert_non_null(fp);
    assert_int_equal(fread(head, 1, 5, fp), 5);
    fclose(fp);
    assert_string_equal(head, "<?xml");
    fp = fopen(png, "rb");
    assert_non_null(fp);
    assert_int_equal(fread(head, 1, 4, fp), 4);
    fclose(fp);
    assert_memory_equal(head, "\x89PNG", 4);
    assert_int_equal(entries(dir), 2); /* no temporary left */
}

static void gnuplot_error_gives_its_reason(void **state)
{
    (void)state;
    skip_without_gnuplot();
    char msg[256] = "";
    const char *path = in_dir("bad.svg");
    put(path, "old");
    assert_int_equal(slew_figure_write(path, draw_text,
                                       "plot undefined_thing\n", msg,
                                       sizeof msg),
                     SLEW_ERR_IO);
    char want[256];
    snprintf(want, sizeof want,
             "gnuplot could not draw '%s': undefined variable: "
             "undefined_thing",
             path);
    assert_string_equal(msg, want);
    assert_string_equal(get(path), "old"); /* untouched */
    assert_int_equal(entries(dir), 1);
    /* A result the drawing refuses: its failure, no figure. */
    const char *none = in_dir("none.svg");
    assert_int_equal(slew_figure_write(none, draw_refused, NULL, msg,
                                       sizeof msg),
                     SLEW_ERR_ARG);
    snprintf(want, sizeof want, "cannot draw '%s': invalid argument", none);
    assert_string_equal(msg, want);
    assert_int_equal(entries(dir), 1);
}

/* One gnuplot drawing scripts[i] into paths[i], i < n, left open. */
static slew_figures *figures(const char *const *paths,
                             const char *const *scripts, size_t n)
{
    char msg[256] = "";
    slew_figures *f;
    assert_int_equal(slew_figures_open(paths[0], &f, msg, sizeof msg),
                     SLEW_OK);
    for (size_t i = 0; i < n; i++) {
        if (i > 0)
            assert_int_equal(slew_figures_next(f, paths[i], msg, sizeof msg),
                             SLEW_OK);
        fputs(scripts[i], slew_figures_gnuplot(f));
    }
    return f;
}

static void figures_before_a_failure_are_kept(void **state)
{
    (void)state;
    skip_without_gnuplot();
    char msg[256] = "";
    const char *a = in_dir("a.svg"), *b = in_dir("b.png"), *c = in_dir("c.svg");
    slew_figures *f = figures((const char *[]){a, b, c},
                              (const char *[]){"plot x\n", "plot nofunc(x)\n",
                                               "plot x\n"},
                              3);
    /* A bad name for a further figure is refused; the others stay open. */
    assert_int_equal(slew_figures_next(f, in_dir("d.pdf"), msg, sizeof msg),
                     SLEW_ERR_ARG);
    size_t drawn = 99;
    assert_int_equal(slew_figures_close(f, &drawn, msg, sizeof msg),
                     SLEW_ERR_IO);
    assert_int_equal(drawn, 1);
    char want[256];
    snprintf(want, sizeof want,
             "gnuplot could not draw '%s': undefined function: nofunc", b);
    assert_string_equal(msg, want);
    assert_true(file_size(a) > 0);
    assert_int_equal(file_size(b), -1);
    assert_int_equal(file_size(c), -1);
    assert_int_equal(entries(dir), 1);
    /* All drawn: all in place, from one gnuplot. */
    f = figures((const char *[]){b, c},
                (const char *[]){"plot x\n", "plot x**2\n"}, 2);
    assert_int_equal(slew_figures_close(f, &drawn, msg, sizeof msg), SLEW_OK);
    assert_int_equal(drawn, 2);
    assert_true(file_size(b) > 0 && file_size(c) > 0);
    assert_int_equal(entries(dir), 3);
}

static void abort_leaves_nothing(void **state)
{
    (void)state;
    skip_without_gnuplot();
    const char *a = in_dir("a.svg"), *b = in_dir("b.svg");
    slew_figures *f = figures((const char *[]){a, b},
                              (const char *[]){"plot x\n", "plot x\n"}, 2);
    slew_figures_abort(f);
    assert_int_equal(entries(dir), 0);
    slew_figures_abort(NULL);
}

static void bad_names_and_no_gnuplot_refused(void **state)
{
    (void)state;
    char msg[256] = "";
    slew_figures *f = (slew_figures *)&f;
    const char *pdf = in_dir("x.pdf");
    assert_int_equal(slew_figure_check(in_dir("x.svg"), msg, sizeof msg),
                     SLEW_OK);
    assert_int_equal(slew_figure_check(pdf, msg, sizeof msg), SLEW_ERR_ARG);
    char want[256];
    snprintf(want, sizeof want, "'%s' must end in .svg or .png", pdf);
    assert_string_equal(msg, want);
    assert_int_equal(slew_figures_open(pdf, &f, msg, sizeof msg),
                     SLEW_ERR_ARG);
    assert_null(f);
    assert_int_equal(slew_figure_write(in_dir("x.SVG"), draw_text, "", msg,
                                       sizeof msg),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_figures_close(NULL, NULL, msg, sizeof msg),
                     SLEW_ERR_ARG);
    /* A directory where the figure should be: the output file's line. */
    assert_int_equal(mkdir(in_dir("d.svg"), 0700), 0);
    assert_int_equal(slew_figures_open(in_dir("d.svg"), &f, msg, sizeof msg),
                     SLEW_ERR_IO);
    snprintf(want, sizeof want, "cannot write '%s': it is a directory",
             in_dir("d.svg"));
    assert_string_equal(msg, want);
    assert_int_equal(rmdir(in_dir("d.svg")), 0);
    /* gnuplot not on PATH. */
    char *path = strdup(getenv("PATH") ? getenv("PATH") : "");
    setenv("PATH", "/nonexistent", 1);
    const char *svg = in_dir("x.svg");
    slew_status st = slew_figures_open(svg, &f, msg, sizeof msg);
    setenv("PATH", path, 1);
    free(path);
    assert_int_equal(st, SLEW_ERR_IO);
    assert_null(f);
    snprintf(want, sizeof want,
             "cannot draw '%s': gnuplot is not installed (or not on PATH)",
             svg);
    assert_string_equal(msg, want);
    assert_int_equal(entries(dir), 0);
}

/* A signal while a figure is open removes its temporary and exits with
 * 128 + the signal. The child's script is never flushed, so gnuplot
 * writes nothing (no timing: the child says when the figure is open). */
static void signal_removes_the_temporary(void **state)
{
    (void)state;
    skip_without_gnuplot();
    int ready[2];
    assert_int_equal(pipe(ready), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(ready[0]);
        slew_figures *f;
        char msg[256];
        if (slew_figures_open(in_dir("s.svg"), &f, msg, sizeof msg) != SLEW_OK)
            _exit(3);
        fputs("plot x\n", slew_figures_gnuplot(f));
        if (write(ready[1], "x", 1) != 1)
            _exit(4);
        for (;;)
            pause();
    }
    close(ready[1]);
    char c;
    assert_int_equal(read(ready[0], &c, 1), 1);
    close(ready[0]);
    assert_int_equal(entries(dir), 1); /* the temporary */
    assert_int_equal(kill(pid, SIGTERM), 0);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    assert_int_equal(entries(dir), 0);
}

/* A gnuplot still running when a signal ends the process must not create
 * its output again after the temporaries were removed (gnuplot opens the
 * file at `set output`, and reads on through the script that is left in
 * its pipe). The stand-in gnuplot reads up to its output's name, has the
 * signal sent, then waits for the end of its script (the process's end)
 * and creates the file, as a late gnuplot would; the cleanup must have
 * stopped it first. done's write end, inherited by the stand-in, tells the
 * test when both are gone (no timing). */
static void signal_stops_a_late_gnuplot(void **state)
{
    (void)state;
    assert_int_equal(mkdir(in_dir("bin"), 0700), 0);
    put(in_dir("bin/gnuplot"),
        "#!/bin/sh\n"
        "while read -r line; do\n"
        "  case $line in 'set output '*) out=${line#set output }; break;; "
        "esac\n"
        "done\n"
        "kill -TERM $PPID\n"
        "cat >/dev/null\n"
        "eval touch \"$out\"\n");
    assert_int_equal(chmod(in_dir("bin/gnuplot"), 0700), 0);
    int done[2];
    assert_int_equal(pipe(done), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(done[0]);
        char path[160];
        snprintf(path, sizeof path, "%s:/usr/bin:/bin", in_dir("bin"));
        setenv("PATH", path, 1);
        slew_figures *f;
        char msg[256];
        if (slew_figures_open(in_dir("s.svg"), &f, msg, sizeof msg) != SLEW_OK)
            _exit(3);
        fflush(slew_figures_gnuplot(f));
        for (;;)
            pause();
    }
    close(done[1]);
    char c;
    assert_int_equal(read(done[0], &c, 1), 0); /* both have ended */
    close(done[0]);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    assert_int_equal(entries(dir), 1); /* bin/ only */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(writes_svg_and_png, make_dir,
                                        remove_dir),
        cmocka_unit_test_setup_teardown(gnuplot_error_gives_its_reason,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(figures_before_a_failure_are_kept,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(abort_leaves_nothing, make_dir,
                                        remove_dir),
        cmocka_unit_test_setup_teardown(bad_names_and_no_gnuplot_refused,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(signal_removes_the_temporary,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(signal_stops_a_late_gnuplot, make_dir,
                                        remove_dir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
