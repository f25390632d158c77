/* slew report: the main job, one readable report for one system.
 *
 * A thin orchestrator. It runs the other subcommands in-process through
 * their entry points in cli.h, with argv arrays built here, each writing
 * its JSON (and plot) into a temporary directory; it reads that JSON back
 * to write report.md, plus two figures of its own (pole map, maneuver)
 * drawn from data files it writes beside them. No physics is computed
 * here: only choices of what to ask for, unit conversions and formatting.
 *
 * The directory is built as DIR.tmp-XXXXXX and swapped into place only
 * when report.md is complete, so a failure never leaves half a report and
 * never destroys the previous one. DIR is replaced only when it is absent,
 * empty or an earlier report: it holds exactly the files its manifest
 * (.slew-report, written last) lists. A symbolic link DIR stays a link:
 * the report goes where it points. On SIGINT, SIGTERM or SIGHUP the
 * temporary directory goes (cli_temp_dir_add). A subcommand that fails (or does not
 * exist yet) makes its section say so, with one warning line on stderr;
 * it does not sink the report. */
#define _GNU_SOURCE /* renameat2 for the atomic directory swap, nftw */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#define REPORT_DEFAULT_DIR "out/report"
#define REPORT_MAX_ARGS 48
#define REPORT_MAX_RUNS 32
#define REPORT_MAX_WARN 64
#define REPORT_MAX_MODES 40
/* Samples of the maneuver per model: enough for any plot, small files. */
#define REPORT_MAX_SAMPLES 20000
/* A model with n modes has at most 2n + 2 real poles. */
#define REPORT_MAX_POLES (2 * REPORT_MAX_MODES + 8)

/* The closed-loop models whose poles and responses the report shows. The
 * open-loop models take a torque input: their poles are not closed-loop
 * poles, so they appear only through compare. */
static const char *const model_names[] = {"case1", "case2", "case3", "servo"};
enum { NMODELS = sizeof model_names / sizeof model_names[0] };

/* Beam eigenvalue sets shown side by side: the two textbook assumptions
 * and the servo-held beam between them. */
enum { EIG_PINNED, EIG_SPRING, EIG_SPRING_J, EIG_CLAMPED, NEIG };

typedef struct {
    int argc;
    int oom;
    char *argv[REPORT_MAX_ARGS + 1];
} arglist;

typedef struct {
    char *name;    /* what it was for, e.g. "poles (case2)" */
    char *cmdline; /* the equivalent shell command, paths in the final DIR */
    int rc;        /* exit code of the subcommand (or 1 if its data is bad) */
    char *err;     /* its first error line without "slew: ", or NULL */
} run_rec;

typedef struct {
    double re, im, wn, zeta;
} pole;

typedef struct {
    size_t n;
    pole p[REPORT_MAX_POLES];
} pole_set;

typedef struct {
    /* options */
    const char *system_path; /* NULL: the embedded default */
    char *dir;               /* final directory, no trailing slash */
    char *real;              /* dir with its symbolic links followed */
    size_t modes;
    const char *fig_ext; /* ".svg" or ".png" */
    double angle;        /* maneuver angle [rad] */
    double duration;     /* maneuver duration [s], 0: chosen from poles */
    /* work */
    slew_system sys;
    char *tmp; /* DIR.tmp-XXXXXX */
    run_rec runs[REPORT_MAX_RUNS];
    size_t nruns, nsteps_done, nsteps_total;
    char *warn[REPORT_MAX_WARN];
    size_t nwarn;
    /* what came back */
    run_rec *r_info, *r_eig[NEIG], *r_modes, *r_poles[NMODELS], *r_exact;
    run_rec *r_bode[2], *r_compare, *r_map, *r_step;
    json_t *info, *eig[NEIG], *modes_json, *bode[2], *compare, *map, *step;
    pole_set poles[NMODELS], exact;
    int have_poles[NMODELS], have_exact;
    char *pole_fig_err;     /* why the pole map is missing, NULL if not */
    char *maneuver_fig_err; /* why the maneuver figure is missing */
    const char *step_models[3];
    const char *step_first_why; /* why step_models[0] was chosen */
    const char *step_why[3]; /* why each maneuver model is shown */
    size_t nstep_models;
    double step_T, step_tend, step_dt;
    int step_aliased; /* dt too coarse for the fastest mode */
    int compare_fig;
    double pole_floor; /* ζ floor line of the pole map, 0 if none */
    char *self_cmd; /* this report's own command line */
    FILE *md;
} report;

/* ------------------------------------------------------------------ */
/* Small helpers                                                        */
/* ------------------------------------------------------------------ */

static char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *xasprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return NULL;
    char *s = malloc((size_t)n + 1);
    if (!s)
        return NULL;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

static void warn(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(report *r, const char *fmt, ...)
{
    if (r->nwarn >= REPORT_MAX_WARN)
        return;
    va_list ap;
    va_start(ap, fmt);
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    r->warn[r->nwarn] = strdup(buf);
    if (r->warn[r->nwarn])
        r->nwarn++;
}

static void md(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void md(report *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(r->md, fmt, ap);
    va_end(ap);
}

/* Number for the report: %.*g, or an em dash when it is missing. */
static const char *num(char *buf, size_t len, double x, int prec)
{
    if (x == 0)
        x = 0; /* no "-0" */
    if (!isfinite(x))
        snprintf(buf, len, "—");
    else
        snprintf(buf, len, "%.*g", prec, x);
    return buf;
}
#define NUMBUF 40
#define N4(x) num((char[NUMBUF]){0}, NUMBUF, (x), 4)
#define N6(x) num((char[NUMBUF]){0}, NUMBUF, (x), 6)
#define PL(n) ((n) == 1 ? "" : "s")

static char *path_in(const report *r, const char *name)
{
    return xasprintf("%s/%s", r->tmp, name);
}

/* ------------------------------------------------------------------ */
/* JSON access                                                          */
/* ------------------------------------------------------------------ */

static double jnum(const json_t *o, const char *key)
{
    json_t *x = json_object_get(o, key);
    return json_is_number(x) ? json_number_value(x) : NAN;
}

static double jat(const json_t *a, size_t i)
{
    json_t *x = json_array_get(a, i);
    return json_is_number(x) ? json_number_value(x) : NAN;
}

static const char *jstr(const json_t *o, const char *key)
{
    json_t *x = json_object_get(o, key);
    return json_is_string(x) ? json_string_value(x) : NULL;
}

/* ------------------------------------------------------------------ */
/* Running a subcommand in-process                                      */
/* ------------------------------------------------------------------ */

static void arg(arglist *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void arg(arglist *a, const char *fmt, ...)
{
    if (a->argc >= REPORT_MAX_ARGS) {
        a->oom = 1;
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    char buf[4096];
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char *s = (n >= 0 && (size_t)n < sizeof buf) ? strdup(buf) : NULL;
    if (!s) {
        a->oom = 1;
        return;
    }
    a->argv[a->argc++] = s;
    a->argv[a->argc] = NULL;
}

/* A number as an argument: the shortest text that reads back as the same
 * double, so the commands in the report stay readable. */
static void arg_num(arglist *a, double x)
{
    char buf[40];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    arg(a, "%s", buf);
}

/* The command name, then SYSTEM when the command takes one. */
static void arg_cmd(arglist *a, const report *r, const char *cmd, int system)
{
    memset(a, 0, sizeof *a);
    arg(a, "%s", cmd);
    if (system && r->system_path)
        arg(a, "%s", r->system_path);
}

static void arg_free(arglist *a)
{
    for (int i = 0; i < a->argc; i++)
        free(a->argv[i]);
    a->argc = 0;
}

/* "slew ARGS" with the temporary directory shown as the final one and
 * arguments quoted for a POSIX shell when needed. */
static char *shell_line(const report *r, const arglist *a)
{
    size_t tl = strlen(r->tmp);
    size_t cap = 16;
    for (int i = 0; i < a->argc; i++)
        cap += 4 * strlen(a->argv[i]) + strlen(r->dir) + 4;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    char *p = s;
    p += sprintf(p, "slew");
    for (int i = 0; i < a->argc; i++) {
        const char *v = a->argv[i];
        char shown[4096];
        if (strncmp(v, r->tmp, tl) == 0 && v[tl] == '/')
            snprintf(shown, sizeof shown, "%s%s", r->dir, v + tl);
        else
            snprintf(shown, sizeof shown, "%s", v);
        int plain = *shown != '\0';
        for (const char *c = shown; *c; c++)
            if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                        "0123456789-_./,:=+",
                        *c))
                plain = 0;
        *p++ = ' ';
        if (plain) {
            p += sprintf(p, "%s", shown);
        } else {
            *p++ = '\'';
            for (const char *c = shown; *c; c++) {
                if (*c == '\'')
                    p += sprintf(p, "'\\''");
                else
                    *p++ = *c;
            }
            *p++ = '\'';
        }
    }
    *p = '\0';
    return s;
}

/* While a capture is on, stdout goes to /dev/null (everything a
 * subcommand makes goes to files) and stderr to a temporary file, so that
 * its messages become one warning of ours instead of stray lines. */
typedef struct {
    FILE *cap;
    int nul, so, se, on;
} capture;

static void capture_begin(capture *c)
{
    fflush(stdout);
    fflush(stderr);
    c->cap = tmpfile();
    c->nul = open("/dev/null", O_WRONLY);
    c->so = dup(STDOUT_FILENO);
    c->se = dup(STDERR_FILENO);
    c->on = c->cap && c->nul >= 0 && c->so >= 0 && c->se >= 0 &&
            dup2(c->nul, STDOUT_FILENO) >= 0 &&
            dup2(fileno(c->cap), STDERR_FILENO) >= 0;
}

/* Ends the capture; returns the text after "slew: " of the first message
 * line (malloc'ed) or NULL. */
static char *capture_end(capture *c)
{
    char *err = NULL;
    fflush(stdout);
    fflush(stderr);
    if (c->so >= 0) {
        dup2(c->so, STDOUT_FILENO);
        close(c->so);
    }
    if (c->se >= 0) {
        dup2(c->se, STDERR_FILENO);
        close(c->se);
    }
    if (c->nul >= 0)
        close(c->nul);
    if (c->cap && c->on) {
        rewind(c->cap);
        char *line = NULL;
        size_t len = 0;
        while (!err && getline(&line, &len, c->cap) > 0) {
            line[strcspn(line, "\n")] = '\0';
            /* A progress meter (stderr may be a terminal) overwrites itself
             * with \r; only what follows the last \r is a message. */
            char *start = strrchr(line, '\r');
            start = start ? start + 1 : line;
            char *msg = strstr(start, "slew: ");
            if (msg)
                err = strdup(msg + 6);
        }
        free(line);
    }
    if (c->cap)
        fclose(c->cap);
    return err;
}

static int call_captured(int (*fn)(int, char **), arglist *a, char **err)
{
    capture c;
    capture_begin(&c);
    int rc = fn(a->argc, a->argv);
    *err = capture_end(&c);
    if (rc != 0 && !*err)
        *err = xasprintf("exited with status %d", rc);
    return rc;
}

static void progress(report *r)
{
    r->nsteps_done++;
    double f = (double)r->nsteps_done / (double)(r->nsteps_total + 1);
    cli_progress("report", f < 0.99 ? f : 0.99);
}

/* A message with the temporary directory's name replaced by the final
 * one (the reader never sees the temporary). Takes msg. */
static char *untmp(const report *r, char *msg)
{
    if (!msg || !r->tmp)
        return msg;
    char *hit = strstr(msg, r->tmp);
    if (!hit)
        return msg;
    *hit = '\0';
    char *s = xasprintf("%s%s%s", msg, r->dir, hit + strlen(r->tmp));
    if (!s) {
        *hit = r->tmp[0];
        return msg;
    }
    free(msg);
    return s;
}

/* Runs one subcommand and records it; takes and frees the arguments. */
static run_rec *run(report *r, const char *name, int (*fn)(int, char **),
                    arglist *a)
{
    if (r->nruns >= REPORT_MAX_RUNS) { /* cannot happen: a fixed plan */
        arg_free(a);
        return NULL;
    }
    run_rec *rec = &r->runs[r->nruns++];
    rec->name = strdup(name);
    rec->cmdline = shell_line(r, a);
    if (a->oom || !rec->name || !rec->cmdline) {
        rec->rc = CLI_EXIT_FAIL;
        rec->err = strdup("out of memory");
    } else {
        rec->rc = call_captured(fn, a, &rec->err);
        rec->err = untmp(r, rec->err);
        if (rec->rc == 0 && rec->err) {
            /* Succeeded but said something: pass it on. */
            warn(r, "report: %s: %s", name, rec->err);
            free(rec->err);
            rec->err = NULL;
        }
    }
    if (rec->rc != 0)
        warn(r, "report: %s unavailable: %s", name,
             rec->err ? rec->err : "failed");
    arg_free(a);
    progress(r);
    return rec;
}

/* Marks a run as failed after the fact (its data did not make sense). */
static void run_bad(report *r, run_rec *rec, const char *why)
{
    if (!rec || rec->rc != 0)
        return;
    rec->rc = CLI_EXIT_FAIL;
    free(rec->err);
    rec->err = strdup(why);
    warn(r, "report: %s unavailable: %s", rec->name, why);
}

/* The JSON file a successful run wrote, or NULL (and the run marked bad). */
static json_t *load(report *r, run_rec *rec, const char *file)
{
    if (!rec || rec->rc != 0)
        return NULL;
    char *path = path_in(r, file);
    json_error_t je;
    json_t *j = path ? json_load_file(path, 0, &je) : NULL;
    free(path);
    if (!j) {
        char why[512];
        snprintf(why, sizeof why, "its output %s is not readable JSON (%s)",
                 file, je.text);
        run_bad(r, rec, why);
    }
    return j;
}

static int file_ok(const report *r, const char *file)
{
    char *path = path_in(r, file);
    struct stat sb;
    int ok = path && stat(path, &sb) == 0 && S_ISREG(sb.st_mode) &&
             sb.st_size > 0;
    free(path);
    return ok;
}

/* Reads {"poles": [{"re", "im", "wn", "zeta"}, ...]}. */
static int read_poles(const json_t *root, pole_set *ps)
{
    json_t *a = json_object_get(root, "poles");
    if (!json_is_array(a) || json_array_size(a) == 0 ||
        json_array_size(a) > REPORT_MAX_POLES)
        return -1;
    ps->n = json_array_size(a);
    for (size_t i = 0; i < ps->n; i++) {
        json_t *e = json_array_get(a, i);
        pole *p = &ps->p[i];
        p->re = jnum(e, "re");
        p->im = jnum(e, "im");
        p->wn = jnum(e, "wn");
        p->zeta = jnum(e, "zeta");
        if (!isfinite(p->re) || !isfinite(p->im) || !isfinite(p->wn) ||
            !isfinite(p->zeta))
            return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* Directories                                                          */
/* ------------------------------------------------------------------ */

static int rm_one(const char *p, const struct stat *sb, int flag,
                  struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(p) != 0 ? -1 : 0;
}

static void rm_tree(const char *path)
{
    nftw(path, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

#define MANIFEST ".slew-report"
#define MANIFEST_HEAD                                                     \
    "# slew report: the files slew wrote here (name, size in bytes). "   \
    "slew replaces this\n# directory only while it holds these files "   \
    "and nothing else.\n"

typedef struct {
    size_t n;
    char name[REPORT_MAX_RUNS * 2][64];
    long long size[REPORT_MAX_RUNS * 2];
} manifest;

/* Reads dir/.slew-report. 0, or -1 when it is missing or not one slew
 * wrote. */
static int manifest_read(const char *dir, manifest *mf)
{
    mf->n = 0;
    char *p = xasprintf("%s/" MANIFEST, dir);
    struct stat sb;
    FILE *fp = p && lstat(p, &sb) == 0 && S_ISREG(sb.st_mode) ? fopen(p, "r")
                                                              : NULL;
    free(p);
    if (!fp)
        return -1;
    char head[sizeof MANIFEST_HEAD];
    size_t got = fread(head, 1, sizeof head - 1, fp);
    int ok = got == sizeof head - 1 && memcmp(head, MANIFEST_HEAD, got) == 0;
    char line[256];
    while (ok && fgets(line, sizeof line, fp)) {
        char name[64];
        long long size;
        char end;
        if (mf->n == sizeof mf->name / sizeof mf->name[0] ||
            sscanf(line, "%63s %lld%c", name, &size, &end) != 3 ||
            end != '\n' || strchr(name, '/') || name[0] == '.')
            ok = 0;
        else {
            memcpy(mf->name[mf->n], name, sizeof name);
            mf->size[mf->n++] = size;
        }
    }
    fclose(fp);
    return ok ? 0 : -1;
}

/* DIR may be absent, an empty directory, or an earlier report: it holds
 * its manifest and only (unchanged sizes of) the files listed there.
 * Anything else is refused rather than replaced: -o $HOME or -o proj must
 * not wipe a directory. shown is the name given, for the message. */
static int check_target(const char *shown, const char *dir)
{
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        if (errno == ENOENT)
            return 0;
        cli_error("report: cannot use '%s': %s", shown, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(sb.st_mode)) {
        cli_error("report: '%s' exists and is not a directory", shown);
        return -1;
    }
    DIR *d = opendir(dir);
    if (!d) {
        cli_error("report: cannot read '%s': %s", shown, strerror(errno));
        return -1;
    }
    manifest *mf = malloc(sizeof *mf);
    int have = -2; /* -2: not read yet */
    int rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0 ||
            strcmp(e->d_name, MANIFEST) == 0)
            continue;
        if (have == -2)
            have = mf ? manifest_read(dir, mf) : -1;
        if (have != 0) {
            cli_error("report: refusing to replace '%s': it is not empty and "
                      "is not a report slew wrote (no valid " MANIFEST ")",
                      shown);
            rc = -1;
            break;
        }
        size_t k = 0;
        while (k < mf->n && strcmp(mf->name[k], e->d_name) != 0)
            k++;
        char *p = xasprintf("%s/%s", dir, e->d_name);
        struct stat fs;
        int listed = k < mf->n;
        int same = listed && p && lstat(p, &fs) == 0 && S_ISREG(fs.st_mode) &&
                   (long long)fs.st_size == mf->size[k];
        free(p);
        if (!same) {
            cli_error("report: refusing to replace '%s': '%s' in it %s", shown,
                      e->d_name,
                      listed ? "was changed since slew wrote it"
                             : "is not part of the report slew wrote there");
            rc = -1;
        }
    }
    closedir(d);
    free(mf);
    return rc;
}

/* Writes the manifest of the finished temporary directory: every file in
 * it (the report is flat). */
static int write_manifest(report *r)
{
    DIR *d = opendir(r->tmp);
    if (!d) {
        cli_error("report: cannot read '%s': %s", r->dir, strerror(errno));
        return -1;
    }
    cli_file f;
    char *path = path_in(r, MANIFEST);
    int rc = path ? cli_file_open(&f, path) : -1;
    free(path);
    if (rc != 0) {
        closedir(d);
        return -1;
    }
    fputs(MANIFEST_HEAD, f.fp);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        char *p = xasprintf("%s/%s", r->tmp, e->d_name);
        struct stat sb;
        if (p && e->d_name[0] != '.' && lstat(p, &sb) == 0 &&
            S_ISREG(sb.st_mode))
            fprintf(f.fp, "%s %lld\n", e->d_name, (long long)sb.st_size);
        free(p);
    }
    closedir(d);
    return cli_file_close(&f);
}

/* Removes an earlier report (moved aside): the files its manifest lists,
 * the manifest, then the directory, which is left if anything else
 * appeared in it. */
static void remove_report(const char *dir)
{
    manifest *mf = malloc(sizeof *mf);
    if (mf && manifest_read(dir, mf) == 0)
        for (size_t i = 0; i < mf->n; i++) {
            char *p = xasprintf("%s/%s", dir, mf->name[i]);
            if (p)
                unlink(p);
            free(p);
        }
    free(mf);
    char *p = xasprintf("%s/" MANIFEST, dir);
    if (p)
        unlink(p);
    free(p);
    if (rmdir(dir) != 0 && errno != ENOENT)
        fprintf(stderr, "slew: report: kept '%s': %s\n", dir, strerror(errno));
}

/* Creates DIR's parent (mkdir -p) and the temporary sibling DIR.tmp-*,
 * beside the real directory when DIR is a symbolic link. */
static int make_tmp(report *r)
{
    struct stat sb;
    r->real = lstat(r->dir, &sb) == 0 && S_ISLNK(sb.st_mode)
                  ? cli_real_path(r->dir)
                  : strdup(r->dir);
    if (!r->real) {
        cli_error("report: cannot use '%s': %s", r->dir, strerror(errno));
        return -1;
    }
    if (check_target(r->dir, r->real) != 0)
        return -1;
    char *parent = strdup(r->real);
    if (!parent) {
        cli_error("report: out of memory");
        return -1;
    }
    char *slash = strrchr(parent, '/');
    int rc = 0;
    if (slash) {
        if (slash == parent)
            slash[1] = '\0'; /* "/x": the parent is "/" */
        else
            *slash = '\0';
        rc = cli_mkdirs(parent);
    }
    free(parent);
    if (rc != 0)
        return -1;
    r->tmp = xasprintf("%s.tmp-XXXXXX", r->real);
    /* Made and recorded with the signals held: no interrupt between. */
    sigset_t held;
    cli_signals_hold(&held);
    if (!r->tmp || !mkdtemp(r->tmp)) {
        cli_error("report: cannot write '%s': %s", r->dir,
                  r->tmp ? strerror(errno) : "out of memory");
        rc = -1;
    } else if (cli_temp_dir_add(r->tmp) != 0) {
        rmdir(r->tmp);
        rc = -1;
    }
    cli_signals_release(&held);
    if (rc != 0) {
        free(r->tmp);
        r->tmp = NULL;
    }
    return rc;
}

/* mkdtemp and the atomic output files are private (0700, 0600) while
 * being written; the finished report gets the usual umask permissions.
 * The report directory is flat. */
static void publish_perms(const char *dir)
{
    mode_t mask = umask(0);
    umask(mask);
    chmod(dir, 0777 & ~mask);
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        char *p = xasprintf("%s/%s", dir, e->d_name);
        struct stat sb;
        if (p && lstat(p, &sb) == 0 && S_ISREG(sb.st_mode))
            chmod(p, 0666 & ~mask);
        free(p);
    }
    closedir(d);
}

/* Puts the finished temporary directory in DIR's place. With an old
 * report there (checked again: nothing may have appeared meanwhile), the
 * two are exchanged atomically (renameat2) and the old one removed
 * afterwards; where the file system cannot exchange, the old one is moved
 * aside first and moved back if the second rename fails. The cleanup
 * signals wait until it is done: an interrupt never leaves two halves. */
static int commit_held(report *r)
{
    publish_perms(r->tmp);
    if (write_manifest(r) != 0 || check_target(r->dir, r->real) != 0)
        return -1;
    struct stat sb;
    if (lstat(r->real, &sb) != 0) {
        if (rename(r->tmp, r->real) == 0) {
            cli_temp_dir_forget(r->real);
            return 0;
        }
        cli_error("report: cannot write '%s': %s", r->dir, strerror(errno));
        return -1;
    }
    if (renameat2(AT_FDCWD, r->tmp, AT_FDCWD, r->real, RENAME_EXCHANGE) ==
        0) {
        cli_temp_dir_forget(r->tmp);
        cli_temp_dir_forget(r->real);
        remove_report(r->tmp); /* now the old report */
        return 0;
    }
    char *old = xasprintf("%s.old-XXXXXX", r->real);
    if (!old || !mkdtemp(old)) {
        cli_error("report: cannot replace '%s': %s", r->dir,
                  old ? strerror(errno) : "out of memory");
        free(old);
        return -1;
    }
    if (rename(r->real, old) != 0) {
        cli_error("report: cannot replace '%s': %s", r->dir, strerror(errno));
        rmdir(old);
        free(old);
        return -1;
    }
    if (rename(r->tmp, r->real) != 0) {
        int e = errno;
        if (rename(old, r->real) != 0)
            rmdir(old);
        cli_error("report: cannot write '%s': %s", r->dir, strerror(e));
        free(old);
        return -1;
    }
    cli_temp_dir_forget(r->tmp);
    cli_temp_dir_forget(r->real);
    remove_report(old);
    free(old);
    return 0;
}

static int commit(report *r)
{
    sigset_t held;
    cli_signals_hold(&held);
    int rc = commit_held(r);
    if (rc != 0) {
        rm_tree(r->tmp);
        cli_temp_dir_forget(r->tmp);
    }
    cli_signals_release(&held);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Phase 1: run the subcommands                                         */
/* ------------------------------------------------------------------ */

static double info_num(const report *r, const char *key)
{
    return r->info ? jnum(r->info, key) : NAN;
}

/* The paper's case from info, 0 when unknown (never casts a NaN). */
static int info_case(const report *r)
{
    double c = info_num(r, "case");
    return c >= 1 && c <= 3 ? (int)c : 0;
}

static void gather_info(report *r)
{
    arglist a;
    arg_cmd(&a, r, "info", 1);
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/info.json", r->tmp);
    r->r_info = run(r, "system quantities (slew info)", cmd_info, &a);
    r->info = load(r, r->r_info, "info.json");
    if (r->info && (!isfinite(info_num(r, "ratio")) ||
                    !isfinite(info_num(r, "tau0")))) {
        run_bad(r, r->r_info, "info.json lacks 'ratio' or 'tau0'");
        json_decref(r->info);
        r->info = NULL;
    }
}

static const char *const eig_file[NEIG] = {"eigen-pinned.json",
                                           "eigen-spring.json",
                                           "eigen-spring-hub.json",
                                           "eigen-clamped.json"};

static size_t eig_count(const report *r)
{
    return r->modes > 5 ? r->modes : 5;
}

static void gather_eigen(report *r)
{
    double kappa = info_num(r, "ratio");
    double j = info_num(r, "hub_inertia_nd");
    for (int e = 0; e < NEIG; e++) {
        if (e == EIG_SPRING_J && !(j > 0))
            continue; /* the same as EIG_SPRING */
        if ((e == EIG_SPRING || e == EIG_SPRING_J) && !r->info)
            continue; /* needs kL/EI from info: reported under info */
        arglist a;
        arg_cmd(&a, r, "eigen", 0);
        arg(&a, "--bc");
        arg(&a, "%s", e == EIG_PINNED    ? "pinned"
                      : e == EIG_CLAMPED ? "clamped"
                                         : "spring");
        if (e == EIG_SPRING || e == EIG_SPRING_J) {
            arg(&a, "--ratio");
            arg_num(&a, kappa);
        }
        if (e == EIG_SPRING_J) {
            arg(&a, "--hub-inertia");
            arg_num(&a, j);
        }
        arg(&a, "--modes");
        arg(&a, "%zu", eig_count(r));
        arg(&a, "--format");
        arg(&a, "json");
        arg(&a, "-o");
        arg(&a, "%s/%s", r->tmp, eig_file[e]);
        static const char *const what[NEIG] = {
            "pinned-free eigenvalues (slew eigen)",
            "spring-free eigenvalues (slew eigen)",
            "spring + hub inertia eigenvalues (slew eigen)",
            "clamped-free eigenvalues (slew eigen)"};
        r->r_eig[e] = run(r, what[e], cmd_eigen, &a);
        r->eig[e] = load(r, r->r_eig[e], eig_file[e]);
        if (r->eig[e] &&
            json_array_size(json_object_get(r->eig[e], "modes")) == 0) {
            run_bad(r, r->r_eig[e], "no 'modes' in its JSON");
            json_decref(r->eig[e]);
            r->eig[e] = NULL;
        }
    }
    if (!r->info)
        return;
    arglist a;
    arg_cmd(&a, r, "modes", 0);
    arg(&a, "--bc");
    arg(&a, "spring");
    arg(&a, "--ratio");
    arg_num(&a, kappa);
    if (j > 0) {
        arg(&a, "--hub-inertia");
        arg_num(&a, j);
    }
    arg(&a, "--modes");
    arg(&a, "%zu", r->modes < 4 ? r->modes : (size_t)4);
    arg(&a, "--points");
    arg(&a, "201");
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/modes.json", r->tmp);
    arg(&a, "--plot");
    arg(&a, "%s/modes%s", r->tmp, r->fig_ext);
    r->r_modes = run(r, "mode shapes (slew modes)", cmd_modes, &a);
    r->modes_json = load(r, r->r_modes, "modes.json");
    char fig[32];
    snprintf(fig, sizeof fig, "modes%s", r->fig_ext);
    if (r->modes_json && !file_ok(r, fig))
        run_bad(r, r->r_modes, "it wrote no figure");
}

static void gather_poles(report *r)
{
    for (int m = 0; m < NMODELS; m++) {
        char file[64], name[64];
        snprintf(file, sizeof file, "poles-%s.json", model_names[m]);
        snprintf(name, sizeof name, "poles of %s (slew poles)",
                 model_names[m]);
        arglist a;
        arg_cmd(&a, r, "poles", 1);
        arg(&a, "--model");
        arg(&a, "%s", model_names[m]);
        arg(&a, "--modes");
        arg(&a, "%zu", r->modes);
        arg(&a, "--format");
        arg(&a, "json");
        arg(&a, "-o");
        arg(&a, "%s/%s", r->tmp, file);
        r->r_poles[m] = run(r, name, cmd_poles, &a);
        json_t *j = load(r, r->r_poles[m], file);
        if (j) {
            if (read_poles(j, &r->poles[m]) == 0)
                r->have_poles[m] = 1;
            else
                run_bad(r, r->r_poles[m], "its JSON has no valid 'poles'");
            json_decref(j);
        }
    }
    arglist a;
    arg_cmd(&a, r, "poles", 1);
    arg(&a, "--model");
    arg(&a, "exact");
    arg(&a, "--modes");
    arg(&a, "%zu", r->modes + 2);
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/poles-exact.json", r->tmp);
    r->r_exact = run(r, "exact poles (slew poles --model exact)", cmd_poles,
                     &a);
    json_t *j = load(r, r->r_exact, "poles-exact.json");
    if (j) {
        if (read_poles(j, &r->exact) == 0)
            r->have_exact = 1;
        else
            run_bad(r, r->r_exact, "its JSON has no valid 'poles'");
        json_decref(j);
    }
}

/* "exact,case1,..." for the models that built (bode and step refuse the
 * whole list if one model cannot be built). */
static void model_list(const report *r, char *buf, size_t len, int exact)
{
    *buf = '\0';
    if (exact)
        snprintf(buf, len, "exact");
    for (int m = 0; m < NMODELS; m++) {
        if (!r->have_poles[m])
            continue;
        size_t l = strlen(buf);
        snprintf(buf + l, len - l, "%s%s", l ? "," : "", model_names[m]);
    }
}

static void gather_bode(report *r)
{
    static const char *const outs[2] = {"hub", "tip"};
    char models[128];
    model_list(r, models, sizeof models, 1);
    for (int k = 0; k < 2; k++) {
        char name[64];
        snprintf(name, sizeof name, "%s frequency response (slew bode)",
                 outs[k]);
        arglist a;
        arg_cmd(&a, r, "bode", 1);
        arg(&a, "--model");
        arg(&a, "%s", models);
        arg(&a, "--modes");
        arg(&a, "%zu", r->modes);
        arg(&a, "--output");
        arg(&a, "%s", outs[k]);
        arg(&a, "--hz");
        arg(&a, "--format");
        arg(&a, "json");
        arg(&a, "-o");
        arg(&a, "%s/bode-%s.json", r->tmp, outs[k]);
        arg(&a, "--plot");
        arg(&a, "%s/bode-%s%s", r->tmp, outs[k], r->fig_ext);
        r->r_bode[k] = run(r, name, cmd_bode, &a);
        char file[32], fig[32];
        snprintf(file, sizeof file, "bode-%s.json", outs[k]);
        snprintf(fig, sizeof fig, "bode-%s%s", outs[k], r->fig_ext);
        r->bode[k] = load(r, r->r_bode[k], file);
        if (r->bode[k] && !file_ok(r, fig))
            run_bad(r, r->r_bode[k], "it wrote no figure");
    }
}

static void gather_compare(report *r)
{
    /* The comparison over 1..N modes (its figure shows how each model
     * converges), then the kL/EI map at N modes. */
    arglist a;
    arg_cmd(&a, r, "compare", 1);
    arg(&a, "--modes");
    if (r->modes > 1)
        arg(&a, "1..%zu", r->modes);
    else
        arg(&a, "1");
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/compare.json", r->tmp);
    arg(&a, "--plot");
    arg(&a, "%s/compare%s", r->tmp, r->fig_ext);
    r->r_compare = run(r, "model comparison (slew compare)", cmd_compare, &a);
    r->compare = load(r, r->r_compare, "compare.json");
    if (r->compare &&
        !json_is_array(json_object_get(r->compare, "models"))) {
        run_bad(r, r->r_compare, "its JSON has no 'models'");
        json_decref(r->compare);
        r->compare = NULL;
    }
    char fig[32];
    snprintf(fig, sizeof fig, "compare%s", r->fig_ext);
    r->compare_fig = r->compare && file_ok(r, fig);
    if (r->compare && !r->compare_fig)
        warn(r, "report: %s wrote no figure", r->r_compare->name);

    arg_cmd(&a, r, "compare", 1);
    arg(&a, "--map");
    arg(&a, "--modes");
    arg(&a, "%zu", r->modes);
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/compare-map.json", r->tmp);
    arg(&a, "--plot");
    arg(&a, "%s/compare-map%s", r->tmp, r->fig_ext);
    r->r_map = run(r, "accuracy map over kL/EI (slew compare --map)",
                   cmd_compare, &a);
    r->map = load(r, r->r_map, "compare-map.json");
    if (r->map && (!json_is_array(json_object_get(r->map, "ratio")) ||
                   !json_is_array(json_object_get(r->map, "models")))) {
        run_bad(r, r->r_map, "its JSON has no 'ratio' or 'models'");
        json_decref(r->map);
        r->map = NULL;
    }
    snprintf(fig, sizeof fig, "compare-map%s", r->fig_ext);
    if (r->map && !file_ok(r, fig)) {
        run_bad(r, r->r_map, "it wrote no figure");
        json_decref(r->map);
        r->map = NULL;
    }
}

/* compare's entry for model `name` at the report's mode count, or NULL. */
static json_t *compare_entry(const report *r, const char *name)
{
    json_t *ms = r->compare ? json_object_get(r->compare, "models") : NULL;
    for (size_t i = 0; i < json_array_size(ms); i++) {
        json_t *e = json_array_get(ms, i);
        const char *m = jstr(e, "model");
        if (m && strcmp(m, name) == 0 && jnum(e, "modes") == (double)r->modes)
            return e;
    }
    return NULL;
}

static int is_closed_model(const char *name)
{
    for (int m = 0; m < NMODELS; m++)
        if (name && strcmp(name, model_names[m]) == 0)
            return m;
    return -1;
}

/* Worst of the hub and tip response errors: how compare ranks a model. */
static double compare_score(const json_t *e)
{
    double h = jnum(e, "hub_response_error"), t = jnum(e, "tip_response_error");
    if (!isfinite(h))
        return t;
    if (!isfinite(t))
        return h;
    return h > t ? h : t;
}

/* The closed-loop model compare finds closest to the exact solution
 * (at the report's mode count), or -1. */
static int best_model(const report *r)
{
    int best = -1;
    double best_s = INFINITY;
    for (int m = 0; m < NMODELS; m++) {
        double sc = compare_score(compare_entry(r, model_names[m]));
        if (r->have_poles[m] && isfinite(sc) && sc < best_s) {
            best_s = sc;
            best = m;
        }
    }
    return best;
}

/* |H_model| / |H_exact| - 1 at the lowest frequency of bode response k
 * (0 hub, 1 tip), where the hub must follow the command: a truncated
 * model's static error, which the response error (relative to the
 * resonance peak) does not show. NaN when unknown. */
static double low_gain_error(const report *r, int k, const char *model)
{
    const json_t *ss = r->bode[k] ? json_object_get(r->bode[k], "series")
                                  : NULL;
    double me = NAN, mm = NAN;
    for (size_t i = 0; i < json_array_size(ss); i++) {
        const json_t *e = json_array_get(ss, i);
        const char *m = jstr(e, "model");
        double v = jat(json_object_get(e, "mag_db"), 0);
        if (m && strcmp(m, "exact") == 0)
            me = v;
        if (m && strcmp(m, model) == 0)
            mm = v;
    }
    return pow(10.0, (mm - me) / 20) - 1;
}

/* The best model whose static hub and tip gains are right within 1%
 * (the maneuver's end state depends on them), or -1. */
static int best_static_model(const report *r)
{
    int best = -1;
    double best_s = INFINITY;
    for (int m = 0; m < NMODELS; m++) {
        double sc = compare_score(compare_entry(r, model_names[m]));
        double g0 = low_gain_error(r, 0, model_names[m]);
        double g1 = low_gain_error(r, 1, model_names[m]);
        if (!(fabs(g0) <= 0.01) || !(fabs(g1) <= 0.01))
            continue;
        if (r->have_poles[m] && isfinite(sc) && sc < best_s) {
            best_s = sc;
            best = m;
        }
    }
    return best;
}

/* 1, 2 or 5 times a power of ten, at least x/1.5: round maneuver times. */
static double nice_time(double x)
{
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    double n = m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10;
    return n * p;
}

/* The largest 1, 2 or 5 times a power of ten not above x. */
static double nice_down(double x)
{
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    double n = m >= 5 ? 5 : m >= 2 ? 2 : 1;
    return n * p;
}

static void gather_step(report *r)
{
    /* The models shown: the one compare rates best and the clamped-free
     * one the textbooks use, so the plot shows what the assumption costs;
     * without compare, the paper's model for this kL/EI. */
    int best = best_model(r);
    int paper = info_case(r) - 1;
    r->step_first_why = best >= 0 ? "the model the comparison in Section 7 "
                                    "rates closest to the exact solution"
                                  : NULL;
    if (best >= 0 && r->bode[0] && r->bode[1] &&
        best_static_model(r) != best) {
        best = best_static_model(r);
        r->step_first_why = "the model closest to the exact solution among "
                            "those whose static gains are right within 1% "
                            "(Section 5)";
    }
    if (best < 0 && paper >= 0 && paper < 3 && r->have_poles[paper]) {
        best = paper;
        r->step_first_why = "the paper's model for this kL/EI";
    }
    /* Shown: the best model, the clamped-free textbook one (what that
     * assumption costs) and the paper's choice for this kL/EI, each once. */
    r->nstep_models = 0;
    if (best >= 0) {
        r->step_why[r->nstep_models] = r->step_first_why;
        r->step_models[r->nstep_models++] = model_names[best];
    }
    if (best != 0 && r->have_poles[0]) {
        r->step_why[r->nstep_models] = "the clamped-free textbook model, "
                                       "shown for what that assumption costs";
        r->step_models[r->nstep_models++] = model_names[0];
    }
    if (best >= 0 && paper > 0 && paper < 3 && paper != best &&
        r->have_poles[paper]) {
        r->step_why[r->nstep_models] = "the paper's model for this kL/EI";
        r->step_models[r->nstep_models++] = model_names[paper];
    }
    if (r->nstep_models == 0) {
        r->step_why[0] = NULL;
        r->step_models[r->nstep_models++] = model_names[0];
    }
    /* Time scale: the period of the lowest oscillating pole (exact, else a
     * model's), so the maneuver is fast enough to excite the beam. */
    const pole_set *ps = r->have_exact ? &r->exact : NULL;
    for (int m = 0; !ps && m < NMODELS; m++)
        if (r->have_poles[m])
            ps = &r->poles[m];
    double wlow = NAN;
    for (size_t i = 0; ps && i < ps->n && !isfinite(wlow); i++)
        if (ps->p[i].im > 0 && ps->p[i].wn > 0)
            wlow = ps->p[i].wn;
    if (!isfinite(wlow)) {
        double tau0 = info_num(r, "tau0");
        wlow = isfinite(tau0) && tau0 > 0 ? 1.0 / tau0 : 1.0;
    }
    double T = r->duration > 0 ? r->duration : nice_time(2 * 2 * M_PI / wlow);
    r->step_T = T;
    /* Output step: at most T/400 and below pi/w of the fastest pole of
     * the models shown (else the samples alias it), as 1, 2 or 5 x 10^k;
     * coarser only if that would exceed REPORT_MAX_SAMPLES. */
    double wmax = 0;
    for (size_t i = 0; i < r->nstep_models; i++) {
        int m = is_closed_model(r->step_models[i]);
        for (size_t k = 0; m >= 0 && r->have_poles[m] && k < r->poles[m].n;
             k++)
            if (r->poles[m].p[k].wn > wmax)
                wmax = r->poles[m].p[k].wn;
    }
    double dt = T / 400;
    if (wmax > 0 && 0.9 * M_PI / wmax < dt)
        dt = 0.9 * M_PI / wmax;
    dt = nice_down(dt);
    r->step_aliased = 3 * T / dt > REPORT_MAX_SAMPLES;
    if (r->step_aliased)
        dt = 3 * T / REPORT_MAX_SAMPLES;
    r->step_dt = dt;
    r->step_tend = round(3 * T / dt) * dt;
    char models[64] = "";
    for (size_t i = 0; i < r->nstep_models; i++) {
        size_t l = strlen(models);
        snprintf(models + l, sizeof models - l, "%s%s", i ? "," : "",
                 r->step_models[i]);
    }
    arglist a;
    arg_cmd(&a, r, "step", 1);
    arg(&a, "--model");
    arg(&a, "%s", models);
    arg(&a, "--modes");
    arg(&a, "%zu", r->modes);
    arg(&a, "--profile");
    arg(&a, "cycloidal");
    arg(&a, "--angle");
    arg_num(&a, r->angle);
    arg(&a, "--duration");
    arg_num(&a, T);
    arg(&a, "--time");
    arg_num(&a, r->step_tend);
    arg(&a, "--dt");
    arg_num(&a, r->step_dt);
    arg(&a, "--format");
    arg(&a, "json");
    arg(&a, "-o");
    arg(&a, "%s/step.json", r->tmp);
    r->r_step = run(r, "slew maneuver (slew step)", cmd_step, &a);
    r->step = load(r, r->r_step, "step.json");
}

/* ------------------------------------------------------------------ */
/* Figures of the report's own                                          */
/* ------------------------------------------------------------------ */

static FILE *open_data(report *r, const char *file, cli_file *f)
{
    char *path = path_in(r, file);
    int rc = path ? cli_file_open(f, path) : -1;
    free(path);
    return rc == 0 ? f->fp : NULL;
}

/* poles.csv (every pole shown) and the pole map drawn from it. */
static int pole_figure(report *r)
{
    cli_file f;
    FILE *fp = open_data(r, "poles.csv", &f);
    if (!fp)
        return -1;
    fprintf(fp, "model,modes,index,re_rad_s,im_rad_s,wn_rad_s,f_hz,zeta\n");
    const pole_set *sets[NMODELS + 1];
    const char *names[NMODELS + 1];
    size_t nmodes[NMODELS + 1];
    int ns = 0;
    if (r->have_exact) {
        sets[ns] = &r->exact;
        names[ns] = "exact";
        nmodes[ns++] = 0;
    }
    for (int m = 0; m < NMODELS; m++)
        if (r->have_poles[m]) {
            sets[ns] = &r->poles[m];
            names[ns] = model_names[m];
            nmodes[ns++] = r->modes;
        }
    double zmin = INFINITY, zmax = 0;
    for (int s = 0; s < ns; s++)
        for (size_t i = 0; i < sets[s]->n; i++) {
            const pole *p = &sets[s]->p[i];
            fprintf(fp, "%s,%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    names[s], nmodes[s], i + 1, p->re, p->im, p->wn,
                    SLEW_HZ(p->wn), p->zeta);
            if (p->zeta < zmin)
                zmin = p->zeta;
            if (p->zeta > zmax)
                zmax = p->zeta;
        }
    if (cli_file_close(&f) != 0)
        return -1;
    if (ns == 0)
        return -1;

    char fig[32];
    snprintf(fig, sizeof fig, "poles%s", r->fig_ext);
    char *path = path_in(r, fig);
    cli_plot p;
    int rc = path ? cli_plot_open(&p, path) : -1;
    free(path);
    if (rc != 0)
        return -1;
    FILE *gp = p.gp;
    fputs("set encoding utf8\nset title 'Closed-loop poles: exact and "
          "truncated models'\n"
          "set xlabel 'natural frequency f_n [Hz]'\n"
          "set ylabel 'damping ratio ζ'\nset logscale x\n"
          "set key outside right top\n",
          gp);
    /* Damping spans decades, so log ζ; a pole with (next to) no damping
     * sits on a floor line instead of vanishing from the plot. */
    double floor_z = zmin < 1e-6 ? 1e-6 : zmin / 2;
    fprintf(gp,
            "set logscale y\nset format y '10^{%%T}'\n"
            "set yrange [%.17g:%.17g]\n",
            floor_z / 1.5, zmax > 1 ? 1.5 * zmax : 1.5);
    r->pole_floor = zmin < 1e-6 ? floor_z : 0;
    if (r->pole_floor > 0)
        fprintf(gp,
                "set arrow from graph 0, first %.17g to graph 1, first %.17g "
                "nohead dt 3 lc rgb 'gray'\n"
                "set label 'ζ ≤ 10^{-6}' at graph 0.99, first %.17g right offset "
                "0,0.7 textcolor rgb 'gray40'\n",
                floor_z, floor_z, floor_z);
    for (int s = 0; s < ns; s++) {
        fprintf(gp, "$%s << EOD\n", names[s]);
        for (size_t i = 0; i < sets[s]->n; i++) {
            double z = sets[s]->p[i].zeta;
            fprintf(gp, "%.17g %.17g\n", SLEW_HZ(sets[s]->p[i].wn),
                    z > floor_z ? z : floor_z);
        }
        fputs("EOD\n", gp);
    }
    static const char *const style[] = {
        "pt 6 ps 2.6 lw 2 lc rgb 'black'", "pt 2 ps 1.6 lw 2 lc rgb '#d62728'",
        "pt 1 ps 1.8 lw 2 lc rgb '#1f77b4'", "pt 8 ps 1.4 lw 2 lc rgb '#2ca02c'",
        "pt 4 ps 1.3 lw 2 lc rgb '#9467bd'"};
    fputs("plot ", gp);
    for (int s = 0; s < ns; s++) {
        int st = strcmp(names[s], "exact") == 0
                     ? 0
                     : 1 + is_closed_model(names[s]);
        fprintf(gp, "%s$%s using 1:2 with points %s title '%s'",
                s ? ", " : "", names[s], style[st], names[s]);
    }
    fputc('\n', gp);
    return cli_plot_close(&p);
}

typedef struct {
    const char *model;
    const json_t *t, *hub, *tip, *volt, *ref;
} step_series;

/* The series of step.json: one object {"t", "series"} or several under
 * "models". Returns how many were found. */
static size_t step_read(const report *r, step_series *out, size_t cap)
{
    if (!r->step)
        return 0;
    const json_t *ms = json_object_get(r->step, "models");
    size_t n = json_is_array(ms) ? json_array_size(ms) : 1;
    size_t k = 0;
    for (size_t i = 0; i < n && k < cap; i++) {
        const json_t *o = json_is_array(ms) ? json_array_get(ms, i) : r->step;
        const json_t *s = json_object_get(o, "series");
        step_series *e = &out[k];
        e->model = jstr(o, "model");
        if (!e->model)
            e->model = i < r->nstep_models ? r->step_models[i] : "model";
        e->t = json_object_get(o, "t");
        if (!e->t)
            e->t = json_object_get(r->step, "t");
        e->hub = json_object_get(s, "hub_angle");
        e->tip = json_object_get(s, "tip_deflection");
        e->volt = json_object_get(s, "voltage");
        e->ref = json_object_get(s, "theta_ref");
        if (!e->ref)
            e->ref = json_object_get(s, "reference");
        size_t nt = json_array_size(e->t);
        if (nt >= 2 && json_array_size(e->hub) == nt &&
            json_array_size(e->tip) == nt && json_array_size(e->volt) == nt) {
            if (json_array_size(e->ref) != nt)
                e->ref = NULL;
            k++;
        }
    }
    return k;
}

/* maneuver.csv (hub angle, tip deflection, voltage of every model) and the
 * three-panel figure drawn from it. */
static int maneuver_figure(report *r)
{
    step_series s[3];
    size_t ns = step_read(r, s, 3);
    if (ns == 0) {
        r->maneuver_fig_err = strdup("step.json has no usable series");
        return -1;
    }
    size_t nt = json_array_size(s[0].t);
    for (size_t k = 1; k < ns; k++)
        if (json_array_size(s[k].t) < nt)
            nt = json_array_size(s[k].t);
    const json_t *ref = s[0].ref;
    cli_file f;
    FILE *fp = open_data(r, "maneuver.csv", &f);
    if (!fp)
        return -1;
    fputs("t_s", fp);
    if (ref)
        fputs(",theta_ref_rad", fp);
    for (size_t k = 0; k < ns; k++)
        fprintf(fp, ",%s_hub_angle_rad,%s_tip_deflection_m,%s_voltage_V",
                s[k].model, s[k].model, s[k].model);
    fputc('\n', fp);
    for (size_t i = 0; i < nt; i++) {
        fprintf(fp, "%.17g", jat(s[0].t, i));
        if (ref)
            fprintf(fp, ",%.17g", jat(ref, i));
        for (size_t k = 0; k < ns; k++)
            fprintf(fp, ",%.17g,%.17g,%.17g", jat(s[k].hub, i),
                    jat(s[k].tip, i), jat(s[k].volt, i));
        fputc('\n', fp);
    }
    if (cli_file_close(&f) != 0)
        return -1;

    char fig[32];
    snprintf(fig, sizeof fig, "maneuver%s", r->fig_ext);
    char *path = path_in(r, fig);
    char *csv = path_in(r, "maneuver.csv");
    cli_plot p;
    int rc = path && csv ? cli_plot_open(&p, path) : -1;
    free(path);
    if (rc != 0) {
        free(csv);
        return -1;
    }
    FILE *gp = p.gp;
    int c0 = ref ? 3 : 2; /* first model's hub column */
    fputs("set encoding utf8\nset datafile separator ','\n", gp);
    fprintf(gp, "set xrange [0:%.17g]\n", jat(s[0].t, nt - 1));
    fputs("set lmargin 12\nset rmargin 18\nset key outside right top\n", gp);
    fprintf(gp,
            "set multiplot layout 3,1 title 'Cycloidal slew of %.3g rad in "
            "%.3g s'\n",
            r->angle, r->step_T);
    /* The first model thick and solid, the others dashed on top of it:
     * where they agree, both stay visible. */
    static const char *const col[] = {"#1f77b4", "#d62728", "#2ca02c"};
    static const char *const dash[] = {"lw 4", "lw 2 dt 2", "lw 2 dt 4"};
    for (int panel = 0; panel < 3; panel++) {
        static const char *const ylab[] = {"hub angle [rad]",
                                           "tip deflection [mm]",
                                           "voltage [V]"};
        fprintf(gp, "set ylabel '%s'\n", ylab[panel]);
        if (panel == 1)
            fputs("unset key\n", gp);
        if (panel == 2)
            fputs("set xlabel 'time [s]'\nset format x '%g'\n", gp);
        else
            fputs("unset xlabel\nset format x ''\n", gp);
        fputs("plot ", gp);
        for (size_t k = 0; k < ns; k++) {
            fprintf(gp, "%s", k ? ", " : "");
            cli_plot_quote(gp, csv);
            fprintf(gp,
                    " skip 1 using 1:($%d%s) with lines %s lc rgb '%s' "
                    "title '%s'",
                    c0 + 3 * (int)k + panel, panel == 1 ? "*1000" : "",
                    dash[k], col[k], s[k].model);
        }
        if (panel == 0 && ref) {
            fputs(", ", gp);
            cli_plot_quote(gp, csv);
            fputs(" skip 1 using 1:2 with lines lw 1.5 dt 2 lc rgb 'black' "
                  "title 'reference'",
                  gp);
        }
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    free(csv);
    return cli_plot_close(&p);
}

/* Draws one of the report's own figures with messages captured: a
 * failure (say, gnuplot missing) costs the figure, not the report. */
static void own_figure(report *r, int (*draw)(report *), const char *what,
                       char **why)
{
    capture c;
    capture_begin(&c);
    int rc = draw(r);
    char *err = untmp(r, capture_end(&c));
    if (rc != 0 && !*why)
        *why = err ? err : strdup("it could not be drawn");
    else
        free(err);
    if (rc != 0)
        warn(r, "report: %s unavailable: %s", what, *why ? *why : "failed");
}

/* ------------------------------------------------------------------ */
/* Phase 2: the Markdown                                                */
/* ------------------------------------------------------------------ */

static void unavailable(report *r, const run_rec *rec)
{
    if (!rec) {
        md(r, "> **Section unavailable:** it needs the system's derived "
              "quantities (`slew info`), which could not be computed.\n\n");
        return;
    }
    md(r, "> **Section unavailable:** %s failed: %s.\n\n", rec->name,
       rec->err ? rec->err : "no data");
}

static const char *system_label(const report *r)
{
    return r->system_path ? r->system_path : "the built-in default system";
}

static double hz_of_beta(const report *r, double beta)
{
    double tau0 = info_num(r, "tau0");
    return SLEW_HZ(beta * beta / tau0);
}

static json_t *eig_mode(const report *r, int e, size_t i);

static void write_case_words(report *r)
{
    double kappa = info_num(r, "ratio");
    int pc = info_case(r);
    double j = info_num(r, "hub_inertia_nd");
    double b = info_num(r, "damping_nd");
    md(r, "The compliance ratio of this system is **kL/EI = %s**: the servo "
          "stiffness k compared with the beam's own bending stiffness EI/L. "
          "The paper's rough guide puts it in **case %d**.\n\n",
       N4(kappa), pc);
    switch (pc) {
    case 1:
        md(r, "*In plain words:* the servo is about %s times stiffer than the "
              "beam. When the beam vibrates, the hub hardly turns, so the root "
              "behaves almost like a clamp, and the classical clamped-free "
              "(cantilever) modes should describe the vibration well. The "
              "paper recommends its Eq. 19 with clamped-free modes (model "
              "`case1`).\n\n",
           N4(kappa));
        break;
    case 2:
        md(r, "*In plain words:* the servo and the beam are comparably stiff. "
              "When the beam vibrates it turns the hub noticeably against the "
              "servo, so the root is neither clamped nor free to rotate. "
              "Clamped-free (cantilever) modes have zero slope at the hub, so "
              "they cannot bend the root against the servo spring; the paper "
              "therefore recommends `case2`: modes of a beam pinned on a "
              "rotational spring of stiffness k (spring-free modes), coupled "
              "to the servo through their slope at the hub.\n\n");
        break;
    case 3:
        md(r, "*In plain words:* the servo is soft compared with the beam. The "
              "beam swings on the servo almost like a rigid body on a weak "
              "spring: its first spring-free mode is nearly a straight line, "
              "the same motion as the hub angle itself, and keeping both makes "
              "the mass matrix nearly singular. The paper recommends `case3`: "
              "it drops that first mode and couples the remaining (nearly "
              "pinned-free) modes to the servo through stiffness only.\n\n");
        break;
    default:
        break;
    }
    /* What the boundary condition does to the first frequency, in numbers:
     * the bare cantilever against the servo-held beam. */
    int sp = r->eig[EIG_SPRING_J] ? EIG_SPRING_J : EIG_SPRING;
    double bc = jnum(eig_mode(r, EIG_CLAMPED, 0), "beta");
    double bs = jnum(eig_mode(r, sp, 0), "beta");
    double bp = jnum(eig_mode(r, EIG_PINNED, 1), "beta");
    if (isfinite(bc) && isfinite(bs) && bs > 0) {
        md(r, "In numbers: a bare cantilever analysis (clamped root) puts "
              "this beam's first vibration at %s Hz; held by this servo its "
              "first mode is at %s Hz",
           N4(hz_of_beta(r, bc)), N4(hz_of_beta(r, bs)));
        if (isfinite(bp))
            md(r, ", and a freely pinned beam would have its first bending "
                  "mode at %s Hz",
               N4(hz_of_beta(r, bp)));
        md(r, " (Section 3). The paper's models differ in which modes they "
              "build on; how far each is from the exact solution for this "
              "system is measured in Sections 4 and 7.\n\n");
    }
    md(r, "The boundaries 1 and 10 are the paper's rule of thumb, not sharp "
          "limits.\n\n");
    if (isfinite(j))
        md(r, "The motor's rotor, seen through the gear, adds a hub inertia "
              "j = J/(ρL³) = %s (the rigid beam itself is 1/3 in these units, "
              "so the hub is %s times the beam's inertia about the axis). "
              "Back-emf and friction act as a rotary damper b = %s "
              "(nondimensional). The paper keeps both in the hub's equation "
              "of motion but neglects them when it computes the mode shapes; "
              "the exact solution keeps them in the boundary condition, and "
              "the `servo` model's modes include the hub inertia.\n\n",
           N4(j), N4(3 * j), N4(b));
}

/* The comment block at the top of a system file says where its numbers
 * come from (the examples have one): quoted, it tells the reader what the
 * hardware is. */
static void write_file_comment(report *r)
{
    if (!r->system_path)
        return;
    FILE *fp = fopen(r->system_path, "r");
    if (!fp)
        return;
    char *line = NULL;
    size_t len = 0;
    int n = 0;
    while (n < 30 && getline(&line, &len, fp) > 0) {
        line[strcspn(line, "\r\n")] = '\0';
        const char *t = line + strspn(line, " \t");
        if (*t == '\0' && n == 0)
            continue;
        if (*t != '#')
            break;
        t++;
        if (*t == ' ')
            t++;
        if (n++ == 0)
            md(r, "From the system file:\n\n");
        md(r, "> %.300s\n", t);
    }
    if (n)
        md(r, "\n");
    free(line);
    fclose(fp);
}

static void write_system(report *r)
{
    const slew_system *s = &r->sys;
    md(r, "## 1. The system\n\n");
    write_file_comment(r);
    md(r, "| part | quantity | value | unit |\n|---|---|---:|---|\n");
    md(r, "| beam | length L | %s | m |\n", N6(s->length));
    md(r, "| beam | flexural rigidity EI | %s | N m² |\n", N6(s->EI));
    md(r, "| beam | mass per length ρ | %s | kg/m |\n", N6(s->rho));
    md(r, "| motor | torque constant K_t | %s | N m/A |\n", N6(s->Kt));
    md(r, "| motor | back-emf constant K_b | %s | V s/rad |\n", N6(s->Kb));
    md(r, "| motor | armature resistance R_a | %s | Ω |\n", N6(s->Ra));
    md(r, "| motor | rotor inertia I_m | %s | kg m² |\n", N6(s->Im));
    md(r, "| motor | bearing friction c_v | %s | N m s/rad |\n", N6(s->cv));
    md(r, "| gear | ratio N_g | %s | — |\n", N6(s->gear_ratio));
    md(r, "| hub | added inertia | %s | kg m² |\n", N6(s->hub_inertia));
    md(r, "| servo | position gain K_p | %s | V/rad |\n", N6(s->Kp));
    md(r, "| servo | velocity gain K_v | %s | V s/rad |\n\n", N6(s->Kv));

    md(r, "### Derived quantities\n\n");
    if (!r->info) {
        unavailable(r, r->r_info);
        return;
    }
    md(r, "| symbol | value | unit | meaning |\n|---|---:|---|---|\n");
    md(r, "| k | %s | N m/rad | servo stiffness N_g K_t K_p / R_a: the "
          "restoring torque per radian of hub error |\n",
       N6(info_num(r, "k")));
    md(r, "| b_v | %s | N m s/rad | hub damper (c_v + K_b K_t/R_a) N_g² + "
          "N_g K_t K_v/R_a: back-emf, friction and velocity feedback |\n",
       N6(info_num(r, "b_v")));
    md(r, "| J | %s | kg m² | hub inertia I_m N_g² + added hub inertia |\n",
       N6(info_num(r, "J")));
    md(r, "| I_b | %s | kg m² | inertia of the rigid beam about the axis, "
          "ρL³/3 |\n",
       N6(info_num(r, "I_b")));
    md(r, "| kL/EI | %s | — | compliance ratio: servo stiffness over beam "
          "stiffness EI/L |\n",
       N6(info_num(r, "ratio")));
    md(r, "| j | %s | — | hub inertia J/(ρL³) |\n",
       N6(info_num(r, "hub_inertia_nd")));
    md(r, "| b | %s | — | hub damper b_v L/(EI τ0) |\n",
       N6(info_num(r, "damping_nd")));
    md(r, "| τ0 | %s | s | time unit L² √(ρ/EI): a mode with eigenvalue β "
          "vibrates at β²/τ0 rad/s |\n",
       N6(info_num(r, "tau0")));
    md(r, "| case | %d | — | the paper's case for this kL/EI |\n\n",
       info_case(r));
}

static void write_compliance(report *r)
{
    md(r, "## 2. Compliance ratio and the paper's case\n\n");
    if (!r->info) {
        unavailable(r, r->r_info);
        return;
    }
    write_case_words(r);
}

static json_t *eig_mode(const report *r, int e, size_t i)
{
    return r->eig[e] ? json_array_get(json_object_get(r->eig[e], "modes"), i)
                     : NULL;
}

static void write_eigen(report *r)
{
    md(r, "## 3. Beam eigenvalues and mode shapes\n\n");
    if (!r->info) {
        unavailable(r, NULL);
        return;
    }
    double j = info_num(r, "hub_inertia_nd");
    int shown[NEIG] = {0};
    int any = 0;
    for (int e = 0; e < NEIG; e++) {
        shown[e] = r->eig[e] != NULL;
        any |= shown[e];
    }
    md(r, "The vibration of the beam is built from its *modes*: shapes φ_i "
          "that vibrate on their own at one frequency each. Which shapes and "
          "frequencies the beam has depends on what holds its root. β_i = "
          "a_i L is the nondimensional eigenvalue, the mode's frequency is "
          "β_i²/τ0 rad/s. The table puts the two textbook assumptions beside "
          "the beam held by this servo (pinned on a rotational spring k); "
          "each spring-free value lies between the pinned-free and "
          "clamped-free ones (the paper's Table 2).\n\n");
    if (!any) {
        unavailable(r, r->r_eig[EIG_SPRING] ? r->r_eig[EIG_SPRING]
                                            : r->r_eig[EIG_PINNED]);
    } else {
        md(r, "| mode | pinned-free β (f) | spring-free β (f) |");
        if (shown[EIG_SPRING_J])
            md(r, " spring + hub inertia β (f) |");
        md(r, " clamped-free β (f) | hub slope Γ = φ'(0) | tip φ(1) |\n");
        md(r, "|---:|---:|---:|%s---:|---:|---:|\n",
           shown[EIG_SPRING_J] ? "---:|" : "");
        int spring = shown[EIG_SPRING_J] ? EIG_SPRING_J : EIG_SPRING;
        for (size_t i = 0; i < eig_count(r); i++) {
            md(r, "| %zu |", i + 1);
            for (int e = 0; e < NEIG; e++) {
                if (e == EIG_SPRING_J && !shown[EIG_SPRING_J])
                    continue;
                double beta = jnum(eig_mode(r, e, i), "beta");
                if (!shown[e] || !isfinite(beta))
                    md(r, " — |");
                else if (beta == 0)
                    md(r, " 0 (rigid rotation) |");
                else
                    md(r, " %s (%s Hz) |", N6(beta), N4(hz_of_beta(r, beta)));
            }
            md(r, " %s | %s |\n", N4(jnum(eig_mode(r, spring, i), "slope0")),
               N4(jnum(eig_mode(r, spring, i), "tip")));
        }
        md(r, "\nΓ and φ(1) are those of the %s modes, mass-normalized "
              "(nondimensional). Where an eigenvalue set could not be "
              "computed its column shows —.",
           shown[EIG_SPRING_J] ? "spring + hub inertia" : "spring-free");
        if (shown[EIG_SPRING_J])
            md(r, " The spring + hub inertia modes are the closed loop's "
                  "own undamped modes: with a light damper their frequencies "
                  "nearly coincide with the exact poles of Section 4, which "
                  "is what the `servo` model is built on.");
        md(r, " A large hub slope Γ_i means the mode bends the root against "
              "the servo, so the servo both feels and excites it.\n\n");
        for (int e = 0; e < NEIG; e++)
            if (r->r_eig[e] && r->r_eig[e]->rc != 0)
                unavailable(r, r->r_eig[e]);
    }
    md(r, "### Mode shapes\n\n");
    if (!r->modes_json) {
        unavailable(r, r->r_modes);
        return;
    }
    md(r, "![Mode shapes](modes%s)\n\n", r->fig_ext);
    md(r, "*The first mode shapes of the beam on the servo spring "
          "(kL/EI = %s%s%s), mass-normalized, drawn with a positive tip. A "
          "clamped root would force zero slope at ξ = 0; here every mode "
          "leaves the hub at a slope Γ_i ≠ 0: the vibration turns the hub, "
          "and the servo feels it (the paper's modal participation factor). "
          "Data: [modes.json](modes.json).*\n\n",
       N4(info_num(r, "ratio")), j > 0 ? ", j = " : "", j > 0 ? N4(j) : "");
}

/* Pairs model poles with exact ones in order of frequency (both lists
 * are sorted by wn): an alignment that minimizes the summed distances
 * |p - p_exact| / |p_exact| of the pairs, where a pole left unpaired costs
 * 1/2 and no pair may be farther apart than that. So a model's spurious
 * pole stays unpaired instead of pushing its neighbours into the wrong
 * rows. match[i] is the model pole beside exact pole i, or -1. */
static void match_poles(const pole_set *ex, const pole_set *mp, int *match)
{
    enum { W = REPORT_MAX_POLES + 1 };
    static const double gap = 0.5;
    size_t n = ex->n, m = mp->n;
    double cost[W][W];
    unsigned char how[W][W]; /* 0 pair, 1 skip exact, 2 skip model */
    for (size_t i = 0; i <= n; i++)
        for (size_t k = 0; k <= m; k++) {
            if (i == 0 && k == 0) {
                cost[0][0] = 0;
                continue;
            }
            double best = INFINITY;
            unsigned char h = 0;
            if (i > 0 && cost[i - 1][k] + gap < best) {
                best = cost[i - 1][k] + gap;
                h = 1;
            }
            if (k > 0 && cost[i][k - 1] + gap < best) {
                best = cost[i][k - 1] + gap;
                h = 2;
            }
            if (i > 0 && k > 0) {
                const pole *e = &ex->p[i - 1], *q = &mp->p[k - 1];
                double d = hypot(q->re - e->re, q->im - e->im) /
                           (e->wn > 0 ? e->wn : 1);
                if (d < gap && cost[i - 1][k - 1] + d < best) {
                    best = cost[i - 1][k - 1] + d;
                    h = 0;
                }
            }
            cost[i][k] = best;
            how[i][k] = h;
        }
    for (size_t i = 0; i < n; i++)
        match[i] = -1;
    for (size_t i = n, k = m; i > 0 || k > 0;) {
        unsigned char h = how[i][k];
        if (h == 0) {
            match[i - 1] = (int)(k - 1);
            i--;
            k--;
        } else if (h == 1) {
            i--;
        } else {
            k--;
        }
    }
}

static void write_poles(report *r)
{
    md(r, "## 4. Closed-loop poles\n\n");
    md(r, "A *pole* is one way the controlled system moves freely: it "
          "oscillates at the natural frequency f_n and decays with damping "
          "ratio ζ (fraction of critical damping; ζ = 1 means a pure decay "
          "without oscillation). Every model uses %zu mode%s; the exact poles "
          "come from the distributed beam with the servo boundary condition, "
          "without truncation.\n\n",
       r->modes, PL(r->modes));
    int nm = 0;
    for (int m = 0; m < NMODELS; m++)
        nm += r->have_poles[m];
    if (!r->have_exact && nm == 0) {
        unavailable(r, r->r_exact);
        for (int m = 0; m < NMODELS; m++)
            unavailable(r, r->r_poles[m]);
        return;
    }
    /* Rows: the exact poles, each model's nearest pole beside them;
     * without the exact ones, each model's poles in its own order. */
    const pole_set *rows = r->have_exact ? &r->exact : NULL;
    int match[NMODELS][REPORT_MAX_POLES];
    size_t nrows = 0;
    if (rows) {
        nrows = rows->n;
        for (int m = 0; m < NMODELS; m++)
            if (r->have_poles[m])
                match_poles(rows, &r->poles[m], match[m]);
    } else {
        for (int m = 0; m < NMODELS; m++)
            if (r->have_poles[m]) {
                if (r->poles[m].n > nrows)
                    nrows = r->poles[m].n;
                for (size_t i = 0; i < REPORT_MAX_POLES; i++)
                    match[m][i] = i < r->poles[m].n ? (int)i : -1;
            }
    }
    md(r, "| # | exact f_n [Hz] | exact ζ |");
    for (int m = 0; m < NMODELS; m++)
        if (r->have_poles[m])
            md(r, " %s f_n [Hz] | %s ζ |", model_names[m], model_names[m]);
    md(r, "\n|---:|---:|---:|");
    for (int m = 0; m < NMODELS; m++)
        if (r->have_poles[m])
            md(r, "---:|---:|");
    md(r, "\n");
    for (size_t i = 0; i < nrows; i++) {
        md(r, "| %zu |", i + 1);
        if (rows)
            md(r, " %s | %s |", N6(SLEW_HZ(rows->p[i].wn)),
               N6(rows->p[i].zeta));
        else
            md(r, " — | — |");
        for (int m = 0; m < NMODELS; m++) {
            if (!r->have_poles[m])
                continue;
            int k = match[m][i];
            if (k < 0)
                md(r, " — | — |");
            else
                md(r, " %s | %s |", N6(SLEW_HZ(r->poles[m].p[k].wn)),
                   N6(r->poles[m].p[k].zeta));
        }
        md(r, "\n");
    }
    md(r, "\n");
    if (rows) {
        md(r, "Each model's poles are set beside the exact ones in order of "
              "frequency, pairing each with the exact pole it is closest to "
              "in the complex plane; — means the model has no pole there (`case3` and `servo` have no separate hub "
              "coordinate, hence one pole fewer).");
        for (int m = 0; m < NMODELS; m++) {
            if (!r->have_poles[m])
                continue;
            int extra = 0;
            for (size_t k = 0; k < r->poles[m].n; k++) {
                int taken = 0;
                for (size_t i = 0; i < nrows; i++)
                    taken |= match[m][i] == (int)k;
                if (taken)
                    continue;
                if (!extra)
                    md(r, " Poles of `%s` with no exact pole near them:",
                       model_names[m]);
                md(r, "%s %s Hz (ζ = %s)", extra ? "," : "",
                   N4(SLEW_HZ(r->poles[m].p[k].wn)),
                   N4(r->poles[m].p[k].zeta));
                extra = 1;
            }
            if (extra)
                md(r, ".");
        }
        md(r, "\n\n");
    } else {
        unavailable(r, r->r_exact);
    }
    for (int m = 0; m < NMODELS; m++)
        if (!r->have_poles[m])
            unavailable(r, r->r_poles[m]);
    if (r->pole_fig_err) {
        md(r, "> **Pole map unavailable:** %s.\n\n", r->pole_fig_err);
    } else {
        md(r, "![Pole map](poles%s)\n\n", r->fig_ext);
        md(r, "*Natural frequency and damping of every pole. A model is "
              "right where its marker sits on the exact circle.");
        if (r->pole_floor > 0)
            md(r, " Poles with ζ below %s (undamped or unstable ones "
                  "included) are drawn on the bottom line.",
               N4(r->pole_floor));
        md(r, " Data: [poles.csv](poles.csv) (every pole in rad/s and Hz; "
              "modes = 0 for the exact solution), and the raw outputs "
              "poles-*.json.*\n\n");
    }
}

/* Largest magnitude of one series of a bode JSON, and where. */
static int bode_peak(const json_t *b, const char *model, double *f,
                     double *db)
{
    json_t *w = json_object_get(b, "w");
    json_t *ss = json_object_get(b, "series");
    for (size_t i = 0; i < json_array_size(ss); i++) {
        json_t *s = json_array_get(ss, i);
        const char *m = jstr(s, "model");
        json_t *mag = json_object_get(s, "mag_db");
        if (!m || strcmp(m, model) != 0 ||
            json_array_size(mag) != json_array_size(w) ||
            json_array_size(w) == 0)
            continue;
        *db = -INFINITY;
        for (size_t k = 0; k < json_array_size(w); k++)
            if (jat(mag, k) > *db) {
                *db = jat(mag, k);
                *f = jat(w, k);
            }
        return isfinite(*db) ? 0 : -1;
    }
    return -1;
}

static void write_bode(report *r)
{
    static const char *const outs[2] = {"hub", "tip"};
    md(r, "## 5. Frequency responses\n\n");
    md(r, "How the system answers a sinusoidal command θ_ref of each "
          "frequency: gain in dB (0 dB: the output swings as much as the "
          "command) and phase. Peaks are resonances (the poles above); a "
          "model that misplaces them will mispredict vibration at those "
          "frequencies.\n\n");
    for (int k = 0; k < 2; k++) {
        md(r, "### %s\n\n",
           k == 0 ? "Hub angle per commanded angle (what the sensor sees)"
                  : "Tip position angle per commanded angle (what the tip "
                    "does)");
        if (!r->bode[k]) {
            unavailable(r, r->r_bode[k]);
            continue;
        }
        md(r, "![%s response](bode-%s%s)\n\n", outs[k], outs[k], r->fig_ext);
        double f = NAN, db = NAN;
        if (bode_peak(r->bode[k], "exact", &f, &db) == 0)
            md(r, "*The exact response peaks at %s Hz with %s dB.* ", N4(f),
               N4(db));
        const char *wu = jstr(r->bode[k], "w_unit");
        md(r, "*Exact solution and every model, %zu mode%s. Data: "
              "[bode-%s.json](bode-%s.json) (frequencies in %s).*\n\n",
           r->modes, PL(r->modes), outs[k], outs[k], wu ? wu : "Hz");
        json_t *w = json_object_get(r->bode[k], "w");
        int any = 0;
        for (int m = 0; m < NMODELS; m++) {
            double g = low_gain_error(r, k, model_names[m]);
            if (!isfinite(g))
                continue;
            if (!any)
                md(r, "Gain error at the lowest frequency shown (%s %s), "
                      "where the %s follows the command almost statically:",
                   N4(jat(w, 0)), wu ? wu : "Hz", k == 0 ? "hub" : "tip");
            if (fabs(g) < 1e-6)
                md(r, "%s `%s` below 0.0001%%", any ? "," : "",
                   model_names[m]);
            else
                md(r, "%s `%s` %s%%", any ? "," : "", model_names[m],
                   num((char[NUMBUF]){0}, NUMBUF, 100 * g, 2));
            any = 1;
        }
        if (any) {
            md(r, ".");
            for (int m = 0; m < NMODELS; m++)
                if (fabs(low_gain_error(r, k, model_names[m])) > 0.01)
                    md(r, " **`%s` misses the static response by more than "
                          "1%%**: its truncated modes do not add up to the "
                          "beam's steady deflection, so it settles at the "
                          "wrong %s angle.",
                       model_names[m], k == 0 ? "hub" : "tip");
            md(r, "\n\n");
        }
    }
}

static double series_max_abs(const json_t *a, const json_t *t, double from)
{
    double m = 0;
    for (size_t i = 0; i < json_array_size(a); i++)
        if (jat(t, i) >= from && fabs(jat(a, i)) > m)
            m = fabs(jat(a, i));
    return m;
}

static void write_step(report *r)
{
    md(r, "## 6. A slew maneuver\n\n");
    md(r, "The hub is commanded through a cycloidal rest-to-rest profile: "
          "θ_ref(t) = A (t/T − sin(2πt/T)/(2π)) for A = %s rad in T = %s s, "
          "then held (velocity and acceleration start and end at zero, so "
          "only the beam's flexibility makes it vibrate). T is about two "
          "periods of the lowest closed-loop pole: fast enough to excite the "
          "beam. The simulation discretizes each model exactly (matrix "
          "exponential) at an output step of %s s, so no integration error "
          "builds up",
       N4(r->angle), N4(r->step_T), N4(r->step_dt));
    if (r->step_aliased)
        md(r, " (to keep the files small the step is coarser than half a "
              "period of the fastest modes, which the samples then alias; "
              "they are still exact values)");
    double hold = r->step ? jnum(json_array_get(json_object_get(r->step,
                                                                "models"),
                                                0),
                                 "hold_error")
                          : NAN;
    if (!isfinite(hold) && r->step)
        hold = jnum(r->step, "hold_error");
    if (isfinite(hold))
        md(r, "; the error of holding the profile between samples is "
              "estimated at %s rad",
           N4(hold));
    md(r, ".\n\n");
    if (!r->step) {
        unavailable(r, r->r_step);
        return;
    }
    step_series s[3];
    size_t ns = step_read(r, s, 3);
    if (r->maneuver_fig_err) {
        md(r, "> **Maneuver figure unavailable:** %s.\n\n",
           r->maneuver_fig_err);
    } else {
        md(r, "![Slew maneuver](maneuver%s)\n\n", r->fig_ext);
        md(r, "*Hub angle, tip deflection (relative to the rotating hub "
              "line) and armature voltage. Data: [maneuver.csv](maneuver.csv) "
              "(SI units), from [step.json](step.json).*\n\n");
    }
    if (ns == 0)
        return;
    md(r, "| model | peak tip deflection [mm] | residual tip vibration after "
          "T [mm] | peak voltage [V] | hub angle at the end [rad] |\n"
          "|---|---:|---:|---:|---:|\n");
    for (size_t k = 0; k < ns; k++) {
        size_t nt = json_array_size(s[k].t);
        md(r, "| %s | %s | %s | %s | %s |\n", s[k].model,
           N4(1000 * series_max_abs(s[k].tip, s[k].t, -INFINITY)),
           N4(1000 * series_max_abs(s[k].tip, s[k].t, r->step_T)),
           N4(series_max_abs(s[k].volt, s[k].t, -INFINITY)),
           N4(jat(s[k].hub, nt - 1)));
    }
    md(r, "\nThe models are linear: every number scales with the slew angle, "
          "and nothing here saturates. Compare the peak voltage with what the "
          "amplifier can deliver before trusting a faster maneuver.");
    for (size_t k = 0; k < ns && k < r->nstep_models; k++)
        if (r->step_why[k])
            md(r, " `%s` is %s.", s[k].model, r->step_why[k]);
    md(r, "\n\n");
}

/* "from A to B" runs of the kL/EI grid where a model is within 1%. */
static void write_map_ranges(report *r, const json_t *ratio, const json_t *w)
{
    size_t n = json_array_size(ratio);
    int any = 0;
    for (size_t i = 0; i < n;) {
        if (!json_is_true(json_array_get(w, i))) {
            i++;
            continue;
        }
        size_t j = i;
        while (j + 1 < n && json_is_true(json_array_get(w, j + 1)))
            j++;
        md(r, "%s", any ? ", " : "");
        if (i == 0 && j == n - 1)
            md(r, "everywhere on the grid");
        else if (i == 0)
            md(r, "up to %s", N4(jat(ratio, j)));
        else if (j == n - 1)
            md(r, "from %s up", N4(jat(ratio, i)));
        else if (i == j)
            md(r, "at %s", N4(jat(ratio, i)));
        else
            md(r, "%s to %s", N4(jat(ratio, i)), N4(jat(ratio, j)));
        any = 1;
        i = j + 1;
    }
    if (!any)
        md(r, "nowhere on the grid");
}

/* The error of the first two poles of each model for 1..N modes, from
 * compare.json: how fast the low poles converge. */
static void write_convergence(report *r)
{
    json_t *ms = json_object_get(r->compare, "models");
    md(r, "Worst relative error of the first two poles, by number of "
          "modes:\n\n| model |");
    for (size_t n = 1; n <= r->modes; n++)
        md(r, " N = %zu |", n);
    md(r, "\n|---|");
    for (size_t n = 1; n <= r->modes; n++)
        md(r, "---:|");
    md(r, "\n");
    const char *done[16];
    size_t ndone = 0;
    for (size_t i = 0; i < json_array_size(ms) && ndone < 16; i++) {
        const char *name = jstr(json_array_get(ms, i), "model");
        int seen = !name;
        for (size_t k = 0; k < ndone && !seen; k++)
            seen = strcmp(done[k], name) == 0;
        if (seen)
            continue;
        done[ndone++] = name;
        md(r, "| %s |", name);
        for (size_t n = 1; n <= r->modes; n++) {
            double e = NAN;
            for (size_t k = 0; k < json_array_size(ms); k++) {
                json_t *x = json_array_get(ms, k);
                const char *m = jstr(x, "model");
                if (!m || strcmp(m, name) != 0 || jnum(x, "modes") != (double)n)
                    continue;
                json_t *pe = json_object_get(x, "pole_rel_errors");
                e = jat(pe, 0);
                if (json_array_size(pe) > 1 && !(jat(pe, 1) <= e))
                    e = jat(pe, 1);
            }
            md(r, " %s |", N4(e));
        }
        md(r, "\n");
    }
    md(r, "\n");
}

static void write_compare(report *r)
{
    md(r, "## 7. Which model to trust\n\n");
    md(r, "Each model's closed-loop poles against the exact ones "
          "(relative error |p − p_exact| / |p_exact| of the model pole "
          "nearest to each exact pole) and the worst relative error of its "
          "hub and tip frequency responses over the band it should resolve, "
          "relative to the exact response's peak; the static hub error is "
          "the relative error of the hub's steady response (ω → 0), which "
          "a peak-relative error cannot show (`open-*` are the open-loop "
          "models, compared on poles only).\n\n");
    if (!r->compare) {
        unavailable(r, r->r_compare);
    } else {
        json_t *ms = json_object_get(r->compare, "models");
        int dc = json_object_get(json_array_get(ms, 0), "hub_dc_error") !=
                 NULL;
        md(r, "| model | modes | pole 1 error | pole 2 error | worst pole "
              "error | hub response error | tip response error |%s verdict "
              "|\n|---|---:|---:|---:|---:|---:|---:|%s---|\n",
           dc ? " static hub error |" : "", dc ? "---:|" : "");
        for (size_t i = 0; i < json_array_size(ms); i++) {
            json_t *e = json_array_get(ms, i);
            if (jnum(e, "modes") != (double)r->modes)
                continue;
            json_t *pe = json_object_get(e, "pole_rel_errors");
            double worst = NAN;
            for (size_t k = 0; k < json_array_size(pe); k++)
                if (!(jat(pe, k) <= worst))
                    worst = jat(pe, k);
            const char *v = jstr(e, "verdict");
            md(r, "| %s | %zu | %s | %s | %s | %s | %s |",
               jstr(e, "model") ? jstr(e, "model") : "?", r->modes,
               N4(jat(pe, 0)), N4(jat(pe, 1)), N4(worst),
               N4(jnum(e, "hub_response_error")),
               N4(jnum(e, "tip_response_error")));
            if (dc)
                md(r, " %s |", N4(jnum(e, "hub_dc_error")));
            md(r, " %s |\n", v ? v : "");
        }
        int best = best_model(r);
        if (best >= 0)
            md(r, "\nClosest to the exact solution with %zu mode%s (worst of "
                  "its hub and tip response errors): **`%s`**.",
               r->modes, PL(r->modes), model_names[best]);
        md(r, "\n\n");
        write_convergence(r);
        if (r->compare_fig) {
            md(r, "![Pole error against modes](compare%s)\n\n", r->fig_ext);
            md(r, "*Worst relative error over the first N exact poles of "
                  "each model with N modes (below the dashed line: within "
                  "1%%). It can grow with N although every given pole "
                  "converges, because a truncated model's highest poles are "
                  "its least accurate and each added mode brings a new one "
                  "into the comparison. Data: [compare.json](compare.json)."
                  "*\n\n");
        } else {
            md(r, "> **Convergence figure unavailable:** `slew compare` "
                  "wrote no figure.\n\n");
        }
    }
    md(r, "### Where each model holds, over kL/EI\n\n");
    if (!r->map) {
        unavailable(r, r->r_map);
        return;
    }
    md(r, "The same system swept over the compliance ratio (by changing the "
          "position gain K_p, at this system's hub inertia j = %s and damping "
          "b = %s), each model with %s mode%s: where the worst relative error "
          "of its first two poles stays below 1%%. This is the measured "
          "version of the paper's three cases; this system sits at "
          "kL/EI = %s.\n\n",
       N4(jnum(r->map, "hub_inertia_nd")), N4(jnum(r->map, "damping_nd")),
       N4(jnum(r->map, "modes")), PL(jnum(r->map, "modes")),
       N4(info_num(r, "ratio")));
    json_t *ratio = json_object_get(r->map, "ratio");
    json_t *ms = json_object_get(r->map, "models");
    md(r, "| model | within 1%% for kL/EI |\n|---|---|\n");
    for (size_t i = 0; i < json_array_size(ms); i++) {
        json_t *e = json_array_get(ms, i);
        json_t *w = json_object_get(e, "within_1pct");
        md(r, "| %s | ", jstr(e, "model") ? jstr(e, "model") : "?");
        if (json_array_size(w) == json_array_size(ratio))
            write_map_ranges(r, ratio, w);
        else
            md(r, "—");
        md(r, " |\n");
    }
    md(r, "\n(grid from %s to %s, %zu points)\n\n", N4(jat(ratio, 0)),
       N4(jat(ratio, json_array_size(ratio) - 1)), json_array_size(ratio));
    md(r, "![Accuracy map over kL/EI](compare-map%s)\n\n", r->fig_ext);
    md(r, "*Worst relative error of the first two poles against kL/EI, "
          "%s mode%s. Data: [compare-map.json](compare-map.json).*\n\n",
       N4(jnum(r->map, "modes")), PL(jnum(r->map, "modes")));
}

static void write_summary(report *r)
{
    md(r, "## Summary\n\n");
    if (r->info)
        md(r, "- Compliance ratio **kL/EI = %s**: the paper's **case %d** "
              "(%s).\n",
           N4(info_num(r, "ratio")), info_case(r),
           info_case(r) == 1   ? "stiff servo: the beam root "
                                             "acts nearly clamped"
           : info_case(r) == 2 ? "moderate: the root turns with "
                                             "the vibration, neither clamped "
                                             "nor pinned"
                                           : "soft servo: the beam swings "
                                             "almost rigidly on the servo");
    if (r->have_exact) {
        md(r, "- Lowest exact closed-loop poles:");
        for (size_t i = 0; i < r->exact.n && i < 3; i++)
            md(r, "%s %s Hz (ζ = %s)", i ? "," : "",
               N4(SLEW_HZ(r->exact.p[i].wn)), N4(r->exact.p[i].zeta));
        size_t unstable = 0;
        for (size_t i = 0; i < r->exact.n; i++)
            unstable += r->exact.p[i].re > 0;
        if (unstable)
            md(r, ". **%zu of the %zu lowest exact poles are unstable "
                  "(positive real part): this servo cannot hold the beam.**\n",
               unstable, r->exact.n);
        else
            md(r, "; all %zu computed are stable.\n", r->exact.n);
    }
    int best = best_model(r);
    if (best >= 0) {
        const char *v = jstr(compare_entry(r, model_names[best]), "verdict");
        md(r, "- Most accurate model with %zu mode%s: **`%s`**%s%s\n",
           r->modes, PL(r->modes), model_names[best], v ? " — " : ".",
           v ? v : "");
        double g = low_gain_error(r, 0, model_names[best]);
        if (fabs(g) > 0.01)
            md(r, "- Caveat: `%s`'s static hub gain is %s%% %s (Section 5); "
                  "the response error above is relative to the resonance "
                  "peak and hides this, but a maneuver would end at the "
                  "wrong angle.\n",
               model_names[best], N4(100 * fabs(g)), g < 0 ? "low" : "high");
        int paper = info_case(r) - 1;
        if (paper >= 0 && paper != best && paper != 0) {
            v = jstr(compare_entry(r, model_names[paper]), "verdict");
            md(r, "- The paper's model for this kL/EI, `%s`: %s\n",
               model_names[paper], v ? v : "see Section 7.");
        }
        if (best != 0) {
            v = jstr(compare_entry(r, "case1"), "verdict");
            md(r, "- The clamped-free textbook model `case1`: %s\n",
               v ? v : "see Section 7.");
        }
    }
    step_series s[3];
    size_t ns = step_read(r, s, 3);
    if (ns > 0)
        md(r, "- A cycloidal slew of %s rad in %s s (`%s`): peak tip "
              "deflection %s mm, peak armature voltage %s V.\n",
           N4(r->angle), N4(r->step_T), s[0].model,
           N4(1000 * series_max_abs(s[0].tip, s[0].t, -INFINITY)),
           N4(series_max_abs(s[0].volt, s[0].t, -INFINITY)));
    size_t missing = 0;
    for (size_t i = 0; i < r->nruns; i++)
        missing += r->runs[i].rc != 0;
    if (missing)
        md(r, "- **%zu part(s) of this report could not be computed**; the "
              "sections concerned say why.\n",
           missing);
    md(r, "\n");
}

static void write_background(report *r)
{
    md(r,
       "## Background in two minutes\n\n"
       "A motor turns a slender flexible beam about a vertical axis at one "
       "end (the *hub*); the other end (the *tip*) is free, and the beam "
       "moves in the horizontal plane. A position servo drives the motor: "
       "the armature voltage is K_p × (commanded angle θ_ref − measured hub "
       "angle), minus K_v × hub rate if velocity feedback is used. This "
       "report follows E. Garcia and D. J. Inman, *Modeling of the Slewing "
       "Control of a Flexible Structure* (AIAA J. Guidance, Control, and "
       "Dynamics).\n\n"
       "- **Servo stiffness k.** Seen from the beam, the position loop acts "
       "like a torsional spring at the hub: turning the hub by Δθ away from "
       "the command costs a restoring torque k Δθ, with k = N_g K_t K_p / "
       "R_a. Back-emf and friction act like a rotary damper b_v, the motor "
       "rotor like extra hub inertia J (both multiplied by the gear ratio "
       "squared).\n"
       "- **Compliance ratio kL/EI.** The servo stiffness over the beam's "
       "bending stiffness EI/L. Large: the servo holds the root firmly. "
       "Small: the beam's vibration easily turns the hub.\n"
       "- **Why the clamped or pinned assumption matters.** Vibration "
       "models are built from mode shapes, and textbooks offer two: the "
       "root cannot rotate (clamped-free, a cantilever) or it rotates "
       "freely (pinned-free). A servo-held beam is in between: pinned on a "
       "spring k. The wrong choice gives wrong frequencies and, worse, "
       "wrong coupling between hub and vibration. Clamped-free modes have "
       "zero slope at the hub, so in such a model the beam can never bend "
       "its root against the servo (the paper's modal participation "
       "factors Γ_i = φ_i'(0) vanish); pinned-free modes have zero modal "
       "inertia, so the hub's acceleration would never excite them (the "
       "paper's Eq. 12).\n"
       "- **The paper's three cases** (its claims; Section 7 tests them "
       "for this system). Case 1 (kL/EI > 10): clamped-free "
       "modes are adequate. Case 2 (1 to 10): use spring-free modes, which "
       "couple to the servo through their slope at the hub Γ_i. Case 3 "
       "(below 1): the first spring-free mode is almost a rigid rotation "
       "and duplicates the hub angle; drop it.\n"
       "- **Models in this report.** `case1`, `case2`, `case3`: the "
       "paper's models for its three cases (each can be applied to any "
       "system, which is how they are compared). `servo`: modes of the "
       "beam on the spring with the hub inertia, damper coupled in (not in "
       "the paper; exact when there is no damping). *Exact*: the beam as a "
       "continuum with the servo boundary condition, no modes truncated: "
       "the reference every model is judged against.\n\n");
}

static void write_files(report *r)
{
    md(r, "## Files and how to reproduce them\n\n");
    md(r, "Every figure has its data beside it (JSON or CSV, SI units unless "
          "a name says otherwise). Each piece came from one `slew` command; "
          "run it to get the same file:\n\n```sh\n");
    for (size_t i = 0; i < r->nruns; i++)
        md(r, "%s%s\n", r->runs[i].cmdline,
           r->runs[i].rc != 0 ? "   # failed" : "");
    md(r, "```\n\npoles.csv, poles%s, maneuver.csv and maneuver%s are drawn "
          "by `slew report` itself from poles-*.json and step.json.\n",
       r->fig_ext, r->fig_ext);
}

static int write_markdown(report *r)
{
    cli_file f;
    char *path = path_in(r, "report.md");
    int rc = path ? cli_file_open(&f, path) : -1;
    free(path);
    if (rc != 0)
        return -1;
    r->md = f.fp;
    md(r, "# Slewing flexible beam: model report\n\n");
    md(r, "System: **%s**. %zu mode%s per truncated model. Made by slew %s "
          "with `%s`.\n\n",
       system_label(r), r->modes, PL(r->modes), SLEW_VERSION,
       r->self_cmd ? r->self_cmd : "slew report");
    write_summary(r);
    write_background(r);
    write_system(r);
    write_compliance(r);
    write_eigen(r);
    write_poles(r);
    write_bode(r);
    write_step(r);
    write_compare(r);
    write_files(r);
    r->md = NULL;
    return cli_file_close(&f);
}

/* ------------------------------------------------------------------ */
/* The command                                                          */
/* ------------------------------------------------------------------ */

static void usage(void)
{
    fputs("usage: slew report [SYSTEM] [-o DIR] [--modes N] [--angle RAD]\n"
          "                   [--duration T] [--figures svg|png]\n\n"
          "Writes one readable report for a system (the built-in default "
          "when no\nSYSTEM file is given): DIR/report.md with its figures "
          "and the data file\nbehind every figure. Prints the report's "
          "path.\n\n"
          "  -o, --output DIR    report directory (default " REPORT_DEFAULT_DIR
          ");\n"
          "                      replaced as a whole, only if it is empty "
          "or an\n"
          "                      earlier report\n"
          "  --modes N           modes per truncated model, 1..40 (default "
          "4)\n"
          "  --angle RAD         slew angle of the maneuver (default 0.5)\n"
          "  --duration T        maneuver duration in s (default: about two "
          "periods\n"
          "                      of the lowest closed-loop pole)\n"
          "  --figures svg|png   figure format (default svg)\n"
          "  -h, --help          this text\n",
          stdout);
}

static void report_free(report *r)
{
    for (size_t i = 0; i < r->nruns; i++) {
        free(r->runs[i].name);
        free(r->runs[i].cmdline);
        free(r->runs[i].err);
    }
    for (size_t i = 0; i < r->nwarn; i++)
        free(r->warn[i]);
    json_decref(r->info);
    for (int e = 0; e < NEIG; e++)
        json_decref(r->eig[e]);
    json_decref(r->modes_json);
    json_decref(r->bode[0]);
    json_decref(r->bode[1]);
    json_decref(r->compare);
    json_decref(r->map);
    json_decref(r->step);
    free(r->self_cmd);
    free(r->pole_fig_err);
    free(r->maneuver_fig_err);
    free(r->tmp);
    free(r->real);
    free(r->dir);
    free(r);
}

static int parse_args(report *r, int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {"modes", required_argument, NULL, 'm'},
        {"angle", required_argument, NULL, 'a'},
        {"duration", required_argument, NULL, 'd'},
        {"figures", required_argument, NULL, 'f'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *dir = REPORT_DEFAULT_DIR;
    cli_getopt_reset();
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", opts)) != -1) {
        switch (c) {
        case 'o':
            dir = optarg;
            break;
        case 'm':
            if (cli_size("--modes", optarg, 1, REPORT_MAX_MODES, &r->modes))
                return CLI_EXIT_USAGE;
            break;
        case 'a':
            if (cli_double("--angle", optarg, 0, 100, CLI_LO_OPEN, &r->angle))
                return CLI_EXIT_USAGE;
            break;
        case 'd':
            if (cli_double("--duration", optarg, 0, 1e6, CLI_LO_OPEN,
                           &r->duration))
                return CLI_EXIT_USAGE;
            break;
        case 'f':
            if (strcmp(optarg, "svg") == 0)
                r->fig_ext = ".svg";
            else if (strcmp(optarg, "png") == 0)
                r->fig_ext = ".png";
            else
                return cli_error("report: --figures: unknown format '%s' "
                                 "(expected svg|png)",
                                 optarg);
            break;
        case 'h':
            usage();
            return -1;
        default:
            return CLI_EXIT_USAGE;
        }
    }
    if (optind < argc)
        r->system_path = argv[optind++];
    if (optind < argc)
        return cli_error("report: unexpected argument '%s' (one SYSTEM file "
                         "at most)",
                         argv[optind]);
    if (!*dir)
        return cli_error("report: -o: empty directory name");
    r->dir = strdup(dir);
    if (!r->dir)
        return cli_error("report: out of memory");
    /* "out/report/" and "out/report" are the same directory; the
     * temporary sibling needs the name without the slash. */
    size_t l = strlen(r->dir);
    while (l > 1 && r->dir[l - 1] == '/')
        r->dir[--l] = '\0';
    if (strcmp(r->dir, "/") == 0 || strcmp(r->dir, ".") == 0 ||
        strcmp(r->dir, "..") == 0)
        return cli_error("report: -o '%s': give a directory of its own", dir);
    return 0;
}

int cmd_report(int argc, char **argv)
{
    report *r = calloc(1, sizeof *r);
    if (!r)
        return cli_error("report: out of memory");
    r->modes = 4;
    r->fig_ext = ".svg";
    r->angle = 0.5;
    int rc = parse_args(r, argc, argv);
    if (rc != 0) {
        report_free(r);
        return rc < 0 ? CLI_EXIT_OK : rc;
    }
    if (cli_load_system(r->system_path, &r->sys) != 0 || make_tmp(r) != 0) {
        report_free(r);
        return CLI_EXIT_USAGE;
    }
    {
        arglist self = {.argc = argc < REPORT_MAX_ARGS ? argc : REPORT_MAX_ARGS};
        for (int i = 0; i < self.argc; i++)
            self.argv[i] = argv[i];
        r->self_cmd = shell_line(r, &self);
    }
    /* A plot whose gnuplot cannot start (not installed) must cost its
     * figure, not kill the whole report with SIGPIPE on the first write
     * to the dead pipe; restored before returning. */
    struct sigaction ign = {.sa_handler = SIG_IGN}, old_pipe;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &old_pipe);
    /* Decide whether stderr is a terminal now, before the subcommands run
     * with stderr captured (cli_progress remembers the first answer). */
    cli_progress("report", 0);
    r->nsteps_total = 18;
    gather_info(r);
    gather_eigen(r);
    gather_poles(r);
    gather_bode(r);
    gather_compare(r);
    gather_step(r);

    int fail = 0;
    int npole_sets = r->have_exact;
    for (int m = 0; m < NMODELS; m++)
        npole_sets += r->have_poles[m];
    if (npole_sets == 0) {
        r->pole_fig_err = strdup("no poles could be computed");
    } else {
        own_figure(r, pole_figure, "pole map", &r->pole_fig_err);
    }
    progress(r);
    if (r->step)
        own_figure(r, maneuver_figure, "maneuver figure",
                   &r->maneuver_fig_err);
    if (!fail && write_markdown(r) != 0)
        fail = 1;
    if (fail) {
        /* The error line is out; the temporary directory goes. */
        rm_tree(r->tmp);
        cli_temp_dir_forget(r->tmp);
    }
    if (fail || commit(r) != 0) {
        report_free(r);
        sigaction(SIGPIPE, &old_pipe, NULL);
        return CLI_EXIT_FAIL;
    }
    sigaction(SIGPIPE, &old_pipe, NULL);
    cli_progress("report", 1);
    /* One line however many parts failed: report.md says what each is. */
    if (r->nwarn == 1)
        fprintf(stderr, "slew: %s\n", r->warn[0]);
    else if (r->nwarn > 1)
        fprintf(stderr,
                "slew: report: %zu parts failed or warned (see "
                "%s/report.md); the first: %s\n",
                r->nwarn, r->dir,
                strncmp(r->warn[0], "report: ", 8) == 0 ? r->warn[0] + 8
                                                        : r->warn[0]);
    printf("%s/report.md\n", r->dir);
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    report_free(r);
    return rc;
}
