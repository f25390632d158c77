/* Output files and plots of the command-line program: its messages on the
 * safe output files of libslew_io (slew_outfile_*, whose rules README.md
 * gives under "Output files"), the check that two outputs (or an output
 * and the input) of one command are not the same file, and gnuplot run
 * with its messages captured. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

extern char **environ;

/* ------------------------------------------------------------------ */
/* Data files                                                           */
/* ------------------------------------------------------------------ */

int cli_file_open(cli_file *f, const char *path)
{
    char msg[1024];
    memset(f, 0, sizeof *f);
    f->fp = slew_outfile_open(path, &f->o, msg, sizeof msg);
    if (!f->fp)
        return cli_error("%s", msg), -1;
    f->path = path && strcmp(path, "-") != 0 ? path : NULL;
    return 0;
}

int cli_file_open_named(cli_file *f, const char *path, const char **tmp)
{
    char msg[1024];
    memset(f, 0, sizeof *f);
    *tmp = slew_outfile_open_named(path, "", 0, &f->o, msg, sizeof msg);
    if (!*tmp)
        return cli_error("%s", msg), -1;
    f->path = path;
    return 0;
}

void cli_file_discard(cli_file *f)
{
    slew_outfile_abort(f->o);
    memset(f, 0, sizeof *f);
}

int cli_file_close(cli_file *f)
{
    char msg[1024];
    slew_status st = slew_outfile_commit(f->o, msg, sizeof msg);
    memset(f, 0, sizeof *f);
    if (st != SLEW_OK)
        return cli_error("%s", msg), -1;
    return 0;
}

/* ------------------------------------------------------------------ */
/* Outputs claimed by one command                                       */
/* ------------------------------------------------------------------ */

typedef struct {
    char role[16]; /* "-o", "--plot", "SYSTEM" */
    char *name;
} claim;
static claim claims[4];
static size_t nclaims;
static char claim_cmd[32];

void cli_claims_reset(void)
{
    for (size_t i = 0; i < nclaims; i++)
        free(claims[i].name);
    nclaims = 0;
}

int cli_claim(const char *cmd, const char *role, const char *path)
{
    if (cmd)
        snprintf(claim_cmd, sizeof claim_cmd, "%s", cmd);
    /* A name that is no file of its own (a terminal, /dev/null) or that
     * cannot be resolved is the same as nothing, not even itself. */
    if (!path || strcmp(path, "-") == 0 || !slew_file_same(path, path))
        return 0;
    int input = strcmp(role, "SYSTEM") == 0;
    for (size_t i = 0; i < nclaims; i++) {
        if (strcmp(claims[i].role, role) == 0 ||
            !slew_file_same(claims[i].name, path))
            continue;
        int other_input = strcmp(claims[i].role, "SYSTEM") == 0;
        if (input || other_input)
            cli_error("%s%s%s '%s' is the SYSTEM file being read; refusing "
                      "to overwrite it",
                      claim_cmd, *claim_cmd ? ": " : "",
                      input ? claims[i].role : role,
                      input ? claims[i].name : path);
        else
            cli_error("%s%s%s '%s' and %s '%s' are the same file", claim_cmd,
                      *claim_cmd ? ": " : "", claims[i].role, claims[i].name,
                      role, path);
        return -1;
    }
    /* The same option given again replaces its earlier value. */
    size_t k = 0;
    while (k < nclaims && strcmp(claims[k].role, role) != 0)
        k++;
    if (k == sizeof claims / sizeof claims[0])
        return 0;
    if (k < nclaims)
        free(claims[k].name);
    else
        nclaims++;
    snprintf(claims[k].role, sizeof claims[k].role, "%s", role);
    claims[k].name = strdup(path);
    return 0;
}

/* ------------------------------------------------------------------ */
/* Plots                                                                */
/* ------------------------------------------------------------------ */

int cli_plot_check(const char *path)
{
    const char *ext = cli_extension(path);
    if (strcmp(ext, ".svg") == 0 || strcmp(ext, ".png") == 0)
        return 0;
    cli_error("--plot: '%s' must end in .svg or .png", path);
    return -1;
}

/* One figure of a plot: its output file and the name gnuplot writes (the
 * temporary, or a device itself). */
typedef struct cli_figure {
    slew_outfile *o;
    const char *name;
    char *shown; /* the name given, for messages */
    struct cli_figure *next;
} cli_figure;

/* The gnuplot process of a plot and its figures. */
struct cli_plot_run {
    pid_t pid;
    FILE *err; /* its stderr */
    struct sigaction old_pipe;
    cli_figure *figs;
};

/* Starts gnuplot reading its script from a pipe, its stderr into o->err.
 * The pipe is named as a script file (/dev/stdin): gnuplot then reads it
 * as a file, in blocks, about 30 times faster than interactive input, and
 * stops at the first error. Returns the pipe's write end or -1 with
 * errno. */
static int spawn_gnuplot(struct cli_plot_run *o)
{
    int pfd[2];
    o->err = tmpfile();
    if (!o->err || pipe(pfd) != 0)
        return -1;
    fcntl(pfd[1], F_SETFD, FD_CLOEXEC);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, pfd[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fileno(o->err), STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    char *argv[] = {"gnuplot", "/dev/stdin", NULL};
    fflush(stdout); /* a plot to /dev/stdout comes after what we printed */
    int e = posix_spawnp(&o->pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[0]);
    if (e != 0) {
        close(pfd[1]);
        errno = e;
        return -1;
    }
    return pfd[1];
}

/* The terminal and output of a figure, and a fresh start for its
 * settings. */
static void figure_begin(FILE *gp, const cli_figure *f, const char *path)
{
    const char *term =
        strcmp(cli_extension(path), ".svg") == 0
            ? "svg size 900,600 dynamic enhanced font 'Helvetica,13' "
              "background rgb 'white'"
            : "pngcairo size 1200,800 enhanced font 'Helvetica,13' "
              "background rgb 'white'";
    fprintf(gp, "reset\nset terminal %s\nset output ", term);
    /* A device or FIFO is opened by gnuplot itself: /dev/stdout is ours. */
    slew_gnuplot_string(gp, f->name);
    fputs("\nset grid\nset key box opaque\n", gp);
}

static void figure_free(cli_figure *f)
{
    if (f)
        free(f->shown);
    free(f);
}

/* A figure's target (its temporary), checked; NULL after one line. */
static cli_figure *figure_target(const char *path)
{
    if (cli_plot_check(path) != 0)
        return NULL;
    cli_figure *f = calloc(1, sizeof *f);
    if (!f || !(f->shown = strdup(path))) {
        figure_free(f);
        cli_error("cannot write '%s': out of memory", path);
        return NULL;
    }
    char msg[1024];
    f->name = slew_outfile_open_named(path, cli_extension(path),
                                      SLEW_OUTFILE_DEVICE_BY_NAME, &f->o, msg,
                                      sizeof msg);
    if (!f->name) {
        cli_error("%s", msg);
        figure_free(f);
        return NULL;
    }
    return f;
}

/* Marks the end of figure k on gnuplot's stderr: the figures before a
 * failure are complete. */
#define FIGURE_DONE "slew-figure-done"

int cli_plot_open(cli_plot *p, const char *path)
{
    memset(p, 0, sizeof *p);
    cli_figure *f = figure_target(path);
    struct cli_plot_run *o = f ? calloc(1, sizeof *o) : NULL;
    if (!o) {
        if (f) {
            cli_error("cannot write '%s': out of memory", path);
            slew_outfile_abort(f->o);
            figure_free(f);
        }
        return -1;
    }
    o->figs = f;
    p->run = o;
    int w = spawn_gnuplot(o);
    if (w < 0 || !(p->gp = fdopen(w, "w"))) {
        if (errno == ENOENT)
            cli_error("cannot draw '%s': gnuplot is not installed (or not "
                      "on PATH)",
                      path);
        else
            cli_error("cannot draw '%s': cannot run gnuplot: %s", path,
                      strerror(errno));
        if (w >= 0)
            close(w);
        if (o->pid > 0)
            waitpid(o->pid, NULL, 0);
        if (o->err)
            fclose(o->err);
        slew_outfile_abort(f->o);
        figure_free(f);
        free(o);
        memset(p, 0, sizeof *p);
        return -1;
    }
    /* gnuplot dying early must cost the figure, not kill us with SIGPIPE
     * on the next write to its pipe. */
    struct sigaction ign = {.sa_handler = SIG_IGN};
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &o->old_pipe);
    figure_begin(p->gp, f, path);
    return 0;
}

int cli_plot_next(cli_plot *p, const char *path)
{
    cli_figure *f = figure_target(path), **end = &p->run->figs;
    if (!f)
        return -1;
    while (*end)
        end = &(*end)->next;
    *end = f;
    fputs("\nunset multiplot\nunset output\nprint '" FIGURE_DONE "'\n",
          p->gp);
    figure_begin(p->gp, f, path);
    return 0;
}

/* Why gnuplot failed, from its stderr: the last line that is not a
 * warning, without gnuplot's "line N:" prefix (a line of our script). */
static void gnuplot_reason(FILE *err, char *buf, size_t len)
{
    buf[0] = '\0';
    rewind(err);
    char *line = NULL;
    size_t cap = 0;
    while (getline(&line, &cap, err) > 0) {
        line[strcspn(line, "\r\n")] = '\0';
        char *s = line + strspn(line, " \t");
        if (*s == '\0' || strstr(s, "warning:") || strcmp(s, "^") == 0 ||
            strcmp(s, FIGURE_DONE) == 0)
            continue;
        int n = 0;
        if (*s == '"' && strchr(s + 1, '"'))
            s = strchr(s + 1, '"') + 1 + strspn(strchr(s + 1, '"') + 1, " ");
        if (sscanf(s, "line %*d: %n", &n) == 0 && n > 0)
            s += n;
        snprintf(buf, len, "%s", s);
    }
    free(line);
}

/* How many figures gnuplot said it finished (FIGURE_DONE lines). */
static size_t figures_done(FILE *err)
{
    size_t n = 0;
    rewind(err);
    char *line = NULL;
    size_t cap = 0;
    while (getline(&line, &cap, err) > 0)
        n += strncmp(line, FIGURE_DONE "\n", sizeof FIGURE_DONE) == 0;
    free(line);
    return n;
}

int cli_plot_close(cli_plot *p)
{
    struct cli_plot_run *o = p->run;
    fputs("\nunset multiplot\nunset output\nexit\n", p->gp);
    fclose(p->gp); /* EPIPE when gnuplot died: its status says why */
    p->gp = NULL;
    int status = 0;
    while (waitpid(o->pid, &status, 0) < 0 && errno == EINTR)
        ;
    sigaction(SIGPIPE, &o->old_pipe, NULL);
    int exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    /* The figures before a failure are complete: they are kept. */
    size_t complete = exited_ok ? (size_t)-1 : figures_done(o->err);
    size_t drawn = 0, k = 0;
    int all = 1;
    for (cli_figure *f = o->figs, *next; f; f = next, k++) {
        next = f->next;
        struct stat sb;
        int ok = k < complete && all &&
                 (slew_outfile_direct(f->o) ||
                  (stat(f->name, &sb) == 0 && sb.st_size > 0));
        /* Warnings of a figure that was drawn are gnuplot talking to
         * itself (an empty range it widened): not shown. */
        if (!ok && all) {
            char why[256];
            gnuplot_reason(o->err, why, sizeof why);
            if (*why)
                cli_error("gnuplot could not draw '%s': %s", f->shown, why);
            else if (WIFSIGNALED(status))
                cli_error("gnuplot could not draw '%s': killed by signal %d",
                          f->shown, WTERMSIG(status));
            else
                cli_error("gnuplot could not draw '%s' (exit status %d, no "
                          "figure written)",
                          f->shown,
                          WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        }
        char msg[1024];
        if (!ok)
            slew_outfile_abort(f->o);
        else if (slew_outfile_commit(f->o, msg, sizeof msg) != SLEW_OK)
            ok = (cli_error("%s", msg), 0);
        all &= ok;
        drawn += ok;
        figure_free(f);
    }
    fclose(o->err);
    free(o);
    memset(p, 0, sizeof *p);
    p->drawn = drawn;
    return all ? 0 : -1;
}
