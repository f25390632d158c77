/* The output files and directories of libslew_io (slew_outfile_*,
 * slew_outdir_*, slew_file_same) on each kind of target, and the report's
 * Markdown writer on a report whose every part failed. The CLI's use of
 * them is checked end to end in tests/e2e/test_output_safety.py. */
#include <dirent.h>
#include <errno.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "slew_io.h"
#include "io/outfile_internal.h"
#include "test_dir.h"

static void write_all(const char *path, const char *text)
{
    slew_outfile *f;
    char msg[256];
    FILE *fp = slew_outfile_open(path, &f, msg, sizeof msg);
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(slew_outfile_commit(f, msg, sizeof msg), SLEW_OK);
}

static void replaces_keeping_mode_and_links(void **state)
{
    (void)state;
    const char *a = in_dir("a.txt"), *lnk = in_dir("link.txt"),
               *hard = in_dir("hard.txt");
    write_all(a, "new\n");
    assert_string_equal(get(a), "new\n");
    chmod(a, 0640);
    write_all(a, "second\n");
    struct stat sb;
    assert_int_equal(stat(a, &sb), 0);
    assert_int_equal(sb.st_mode & 07777, 0640);
    /* A link stays a link; its target gets the output. */
    assert_int_equal(symlink("a.txt", lnk), 0);
    write_all(lnk, "via link\n");
    assert_int_equal(lstat(lnk, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    assert_string_equal(get(a), "via link\n");
    /* Hard links: every name sees the new content, the inode stays. */
    assert_int_equal(link(a, hard), 0);
    struct stat before;
    assert_int_equal(stat(a, &before), 0);
    write_all(hard, "both\n");
    assert_string_equal(get(a), "both\n");
    assert_int_equal(stat(a, &sb), 0);
    assert_true(sb.st_ino == before.st_ino);
    assert_int_equal(entries(dir), 3); /* no temporary left */
}

static void abort_and_refusals_leave_the_target(void **state)
{
    (void)state;
    const char *b = in_dir("b.txt");
    put(b, "old\n");
    slew_outfile *f;
    char msg[256];
    FILE *fp = slew_outfile_open(b, &f, msg, sizeof msg);
    assert_non_null(fp);
    fputs("half", fp);
    assert_int_equal(entries(dir), 2); /* b.txt and its temporary */
    slew_outfile_abort(f);
    assert_string_equal(get(b), "old\n");
    assert_int_equal(entries(dir), 1);
    /* A directory is refused with one line naming it. */
    assert_null(slew_outfile_open(dir, &f, msg, sizeof msg));
    assert_non_null(strstr(msg, "it is a directory"));
    /* A read-only file is not replaced behind its back (unless root). */
    chmod(b, 0444);
    if (geteuid() != 0) {
        assert_null(slew_outfile_open(b, &f, msg, sizeof msg));
        assert_non_null(strstr(msg, "cannot write"));
    }
    chmod(b, 0644);
    /* A device is written through. */
    fp = slew_outfile_open("/dev/null", &f, msg, sizeof msg);
    assert_non_null(fp);
    assert_true(slew_outfile_direct(f));
    fputs("gone", fp);
    assert_int_equal(slew_outfile_commit(f, msg, sizeof msg), SLEW_OK);
    /* A writer by name gets a temporary with the extension kept. */
    const char *png = in_dir("fig.png");
    const char *name = slew_outfile_open_named(png, ".png", 0, &f, msg,
                                               sizeof msg);
    assert_non_null(name);
    assert_string_not_equal(name, png);
    assert_string_equal(name + strlen(name) - 4, ".png");
    put(name, "png\n");
    assert_int_equal(slew_outfile_commit(f, msg, sizeof msg), SLEW_OK);
    assert_string_equal(get(png), "png\n");
}

static void same_file_by_any_name(void **state)
{
    (void)state;
    const char *c = in_dir("c.txt"), *c2 = in_dir("./c.txt"),
               *lc = in_dir("lc.txt"), *d = in_dir("d.txt");
    put(c, "c\n");
    assert_int_equal(symlink("c.txt", lc), 0);
    assert_true(slew_file_same(c, c2));
    assert_true(slew_file_same(c, lc));
    assert_false(slew_file_same(c, d));
    assert_true(slew_file_same(d, in_dir("./d.txt"))); /* new files too */
    assert_false(slew_file_same("/dev/null", "/dev/null"));
}

static void directory_replaced_only_when_safe(void **state)
{
    (void)state;
    const char *rep = in_dir("rep");
    char msg[256];
    slew_outdir *d = slew_outdir_open(rep, msg, sizeof msg);
    assert_non_null(d);
    char path[256];
    snprintf(path, sizeof path, "%s/one.txt", slew_outdir_tmp(d));
    write_all(path, "1\n");
    assert_int_equal(slew_outdir_commit(d, msg, sizeof msg), SLEW_OK);
    assert_string_equal(msg, "");
    snprintf(path, sizeof path, "%s/one.txt", rep);
    assert_string_equal(get(path), "1\n");
    assert_int_equal(entries(rep), 2); /* one.txt, .slew-report */
    /* An earlier one is replaced... */
    d = slew_outdir_open(rep, msg, sizeof msg);
    assert_non_null(d);
    snprintf(path, sizeof path, "%s/two.txt", slew_outdir_tmp(d));
    write_all(path, "2\n");
    assert_int_equal(slew_outdir_commit(d, msg, sizeof msg), SLEW_OK);
    snprintf(path, sizeof path, "%s/one.txt", rep);
    assert_int_equal(access(path, F_OK), -1);
    /* ... but not once a file appeared in it, and abort leaves it. */
    snprintf(path, sizeof path, "%s/mine.txt", rep);
    put(path, "user\n");
    assert_null(slew_outdir_open(rep, msg, sizeof msg));
    assert_non_null(strstr(msg, "refusing to replace"));
    unlink(path);
    d = slew_outdir_open(rep, msg, sizeof msg);
    assert_non_null(d);
    slew_outdir_abort(d);
    snprintf(path, sizeof path, "%s/two.txt", rep);
    assert_string_equal(get(path), "2\n");
    assert_int_equal(entries(dir), 1); /* no temporary directory left */
}

static void report_of_failed_parts(void **state)
{
    (void)state;
    slew_report *r = calloc(1, sizeof *r);
    slew_report_results *x = calloc(1, sizeof *x);
    assert_non_null(r);
    assert_non_null(x);
    r->res = x;
    slew_system_default(&x->sys);
    assert_int_equal(slew_system_derive(&x->sys, &x->der), SLEW_OK);
    slew_analysis_defaults(&x->set);
    x->modes = 2;
    r->fig_ext = ".svg";
    r->dir = "out";
    x->best = -1;
    snprintf(x->exact_part.why, sizeof x->exact_part.why, "no poles today");
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    assert_non_null(fp);
    assert_int_equal(slew_write_report(fp, r), SLEW_OK);
    fclose(fp);
    assert_non_null(strstr(text, "# Slewing flexible beam: model report"));
    assert_non_null(
        strstr(text, "> **Exact poles unavailable:** no poles today."));
    assert_non_null(strstr(text, "## 7. Which model to trust"));
    free(text);
    free(x);
    free(r);
}

/* A thread that never blocks the cleanup signals (as OpenBLAS's workers,
 * started when the library is loaded). */
static void *bystander(void *arg)
{
    (void)arg;
    for (;;)
        pause();
    return NULL;
}

/* A signal that arrives while the files' thread holds the signals back
 * (creating a temporary, renaming one into place) is delivered by the
 * kernel to another thread that does not block it. Its handler must not
 * clean up from the list being changed, nor exit in the middle: the
 * signal is acted on when the hold ends, the temporaries made meanwhile
 * removed. (The first version cleaned up at once on the other thread and
 * left such a temporary behind: e2e.test_output_safety's SIGHUP check
 * caught it under load.) Run in a child, which the signal ends. */
static void signal_during_a_hold_waits_for_its_end(void **state)
{
    (void)state;
    const char *target = in_dir("out.txt"), *marker = in_dir("reached");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        pthread_t th;
        if (pthread_create(&th, NULL, bystander, NULL) != 0)
            _exit(3);
        sigset_t held;
        slew_signals_hold_(&held);
        kill(getpid(), SIGTERM); /* blocked here: the bystander takes it */
        usleep(200000);          /* its handler has run by now */
        slew_outfile *f = NULL;
        FILE *fp = slew_outfile_open(target, &f, NULL, 0);
        if (!fp)
            _exit(4);
        fputs("partial", fp);
        FILE *m = fopen(marker, "w"); /* the hold was not cut short */
        if (m)
            fclose(m);
        slew_signals_release_(&held); /* the signal is acted on here */
        _exit(5);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    struct stat sb;
    assert_int_equal(stat(marker, &sb), 0);
    assert_int_not_equal(stat(target, &sb), 0); /* never committed */
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    int temps = 0;
    while ((e = readdir(d)) != NULL)
        temps += strstr(e->d_name, ".tmp-") != NULL;
    closedir(d);
    assert_int_equal(temps, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(replaces_keeping_mode_and_links,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(abort_and_refusals_leave_the_target,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(same_file_by_any_name, make_dir,
                                        remove_dir),
        cmocka_unit_test_setup_teardown(directory_replaced_only_when_safe,
                                        make_dir, remove_dir),
        cmocka_unit_test_setup_teardown(signal_during_a_hold_waits_for_its_end,
                                        make_dir, remove_dir),
        cmocka_unit_test(report_of_failed_parts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
