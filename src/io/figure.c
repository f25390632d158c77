/* Figures drawn by gnuplot into output files (slew_io.h, "Figures"): one
 * gnuplot process for one or several figures, fed through a pipe, its
 * stderr captured for the one-line reason of a failure, each figure
 * written to a temporary of slew_outfile (removed on a signal) and put in
 * place only once gnuplot finished it. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "outfile_internal.h"
#include "slew_io.h"

extern char **environ;

/* One figure: its output file and the name gnuplot writes (the temporary,
 * or a device itself). */
typedef struct figure {
    slew_outfile *o;
    const char *name;
    char *shown; /* the name given, for messages */
    struct figure *next;
} figure;

struct slew_figures {
    pid_t pid;
    FILE *gp;  /* its script */
    FILE *err; /* its stderr */
    figure *figs;
};

/* SIGPIPE is ignored while any set of figures is open: gnuplot dying
 * early must cost the figure, not kill the process on the next write to
 * its pipe. */
static int npipe_users;
static struct sigaction old_pipe;

static void pipe_ignore(void)
{
    if (npipe_users++ == 0) {
        struct sigaction ign = {.sa_handler = SIG_IGN};
        sigemptyset(&ign.sa_mask);
        sigaction(SIGPIPE, &ign, &old_pipe);
    }
}

static void pipe_restore(void)
{
    if (--npipe_users == 0)
        sigaction(SIGPIPE, &old_pipe, NULL);
}

/* ".svg" or ".png" when path ends so, else NULL. */
static const char *figure_ext(const char *path)
{
    size_t n = path ? strlen(path) : 0;
    if (n < 4)
        return NULL;
    const char *ext = path + n - 4;
    return strcmp(ext, ".svg") == 0 || strcmp(ext, ".png") == 0 ? ext : NULL;
}

slew_status slew_figure_check(const char *path, char *msg, size_t msglen)
{
    if (figure_ext(path))
        return SLEW_OK;
    slew_msg_(msg, msglen, "'%s' must end in .svg or .png",
              path ? path : "(null)");
    return SLEW_ERR_ARG;
}

static void figure_free(figure *f)
{
    if (f)
        free(f->shown);
    free(f);
}

/* A figure's target (its temporary), checked; NULL after one line. */
static figure *figure_target(const char *path, slew_status *st, char *msg,
                             size_t msglen)
{
    *st = slew_figure_check(path, msg, msglen);
    if (*st != SLEW_OK)
        return NULL;
    *st = SLEW_ERR_IO;
    figure *f = calloc(1, sizeof *f);
    if (!f || !(f->shown = strdup(path))) {
        figure_free(f);
        slew_msg_(msg, msglen, "cannot write '%s': out of memory", path);
        *st = SLEW_ERR_NOMEM;
        return NULL;
    }
    f->name = slew_outfile_open_named(path, figure_ext(path),
                                      SLEW_OUTFILE_DEVICE_BY_NAME, &f->o, msg,
                                      msglen);
    if (!f->name) {
        figure_free(f);
        return NULL;
    }
    *st = SLEW_OK;
    return f;
}

/* The terminal and output of a figure, and a fresh start for its
 * settings. */
static void figure_begin(FILE *gp, const figure *f)
{
    const char *term =
        strcmp(figure_ext(f->shown), ".svg") == 0
            ? "svg size 900,600 dynamic enhanced font 'Helvetica,13' "
              "background rgb 'white'"
            : "pngcairo size 1200,800 enhanced font 'Helvetica,13' "
              "background rgb 'white'";
    fprintf(gp, "reset\nset terminal %s\nset output ", term);
    /* A device or FIFO is opened by gnuplot itself: /dev/stdout is ours. */
    slew_gnuplot_string(gp, f->name);
    fputs("\nset grid\nset key box opaque\n", gp);
}

/* Starts gnuplot reading its script from a pipe, its stderr into s->err.
 * The pipe is named as a script file (/dev/stdin): gnuplot then reads it
 * as a file, in blocks, about 30 times faster than interactive input, and
 * stops at the first error. gnuplot is recorded from its start as a child
 * that writes temporaries (a signal stops it before removing them), and
 * starts with the signal mask and SIGPIPE as they were before. Returns
 * the pipe's write end or -1 with errno. */
static int spawn_gnuplot(struct slew_figures *s)
{
    int pfd[2];
    s->err = tmpfile();
    if (!s->err || pipe(pfd) != 0)
        return -1;
    fcntl(pfd[1], F_SETFD, FD_CLOEXEC);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, pfd[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fileno(s->err), STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    posix_spawnattr_t at;
    posix_spawnattr_init(&at);
    sigset_t held, pipe_set;
    slew_signals_hold_(&held);
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    posix_spawnattr_setsigmask(&at, &held);
    posix_spawnattr_setsigdefault(&at, &pipe_set);
    posix_spawnattr_setflags(&at,
                             POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    char *argv[] = {"gnuplot", "/dev/stdin", NULL};
    fflush(stdout); /* a plot to /dev/stdout comes after what was printed */
    int e = posix_spawnp(&s->pid, "gnuplot", &fa, &at, argv, environ);
    if (e == 0 && slew_child_add_(s->pid) != 0) {
        kill(s->pid, SIGKILL);
        waitpid(s->pid, NULL, 0);
        e = EAGAIN; /* too many figures open at once */
    }
    slew_signals_release_(&held);
    posix_spawnattr_destroy(&at);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[0]);
    if (e != 0) {
        close(pfd[1]);
        s->pid = 0;
        errno = e;
        return -1;
    }
    return pfd[1];
}

/* Waits for gnuplot to end, then forgets and reaps it (see
 * slew_child_forget_); its status. */
static int gnuplot_reap(pid_t pid)
{
    siginfo_t info;
    while (waitid(P_PID, (id_t)pid, &info, WEXITED | WNOWAIT) != 0 &&
           errno == EINTR)
        ;
    sigset_t held;
    slew_signals_hold_(&held);
    slew_child_forget_(pid);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    slew_signals_release_(&held);
    return status;
}

/* Discards every figure of s and releases it (gnuplot has ended). */
static void figures_free(struct slew_figures *s)
{
    for (figure *f = s->figs, *next; f; f = next) {
        next = f->next;
        slew_outfile_abort(f->o);
        figure_free(f);
    }
    if (s->err)
        fclose(s->err);
    free(s);
}

slew_status slew_figures_open(const char *path, slew_figures **out, char *msg,
                              size_t msglen)
{
    if (!out)
        return slew_msg_(msg, msglen, "slew_figures_open: no handle"),
               SLEW_ERR_ARG;
    *out = NULL;
    slew_status st;
    figure *f = figure_target(path, &st, msg, msglen);
    if (!f)
        return st;
    struct slew_figures *s = calloc(1, sizeof *s);
    if (!s) {
        slew_msg_(msg, msglen, "cannot write '%s': out of memory", path);
        slew_outfile_abort(f->o);
        figure_free(f);
        return SLEW_ERR_NOMEM;
    }
    s->figs = f;
    int w = spawn_gnuplot(s);
    if (w < 0 || !(s->gp = fdopen(w, "w"))) {
        if (errno == ENOENT)
            slew_msg_(msg, msglen,
                      "cannot draw '%s': gnuplot is not installed (or not "
                      "on PATH)",
                      path);
        else
            slew_msg_(msg, msglen, "cannot draw '%s': cannot run gnuplot: %s",
                      path, strerror(errno));
        if (w >= 0)
            close(w);
        if (s->pid > 0)
            gnuplot_reap(s->pid);
        figures_free(s);
        return SLEW_ERR_IO;
    }
    pipe_ignore();
    figure_begin(s->gp, f);
    *out = s;
    return SLEW_OK;
}

FILE *slew_figures_gnuplot(const slew_figures *s)
{
    return s ? s->gp : NULL;
}

/* Marks the end of a figure on gnuplot's stderr: the figures before a
 * failure are complete. */
#define FIGURE_DONE "slew-figure-done"

slew_status slew_figures_next(slew_figures *s, const char *path, char *msg,
                              size_t msglen)
{
    if (!s)
        return slew_msg_(msg, msglen, "slew_figures_next: no handle"),
               SLEW_ERR_ARG;
    slew_status st;
    figure *f = figure_target(path, &st, msg, msglen), **end = &s->figs;
    if (!f)
        return st;
    while (*end)
        end = &(*end)->next;
    *end = f;
    fputs("\nunset multiplot\nunset output\nprint '" FIGURE_DONE "'\n",
          s->gp);
    figure_begin(s->gp, f);
    return SLEW_OK;
}

/* Why gnuplot failed, from its stderr: the last line that is not a
 * warning, without gnuplot's "line N:" prefix (a line of the script). */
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

/* The one line for the first figure lost, f, from gnuplot's status and
 * stderr. */
static void lost_message(const struct slew_figures *s, const figure *f,
                         int status, char *msg, size_t msglen)
{
    char why[256];
    gnuplot_reason(s->err, why, sizeof why);
    if (*why)
        slew_msg_(msg, msglen, "gnuplot could not draw '%s': %s", f->shown,
                  why);
    else if (WIFSIGNALED(status))
        slew_msg_(msg, msglen,
                  "gnuplot could not draw '%s': killed by signal %d", f->shown,
                  WTERMSIG(status));
    else
        slew_msg_(msg, msglen,
                  "gnuplot could not draw '%s' (exit status %d, no figure "
                  "written)",
                  f->shown, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

/* Waits for gnuplot (its script closed); its status. */
static int gnuplot_wait(struct slew_figures *s)
{
    fclose(s->gp); /* EPIPE when gnuplot died: its status says why */
    s->gp = NULL;
    int status = gnuplot_reap(s->pid);
    pipe_restore();
    return status;
}

slew_status slew_figures_close(slew_figures *s, size_t *drawn, char *msg,
                               size_t msglen)
{
    if (drawn)
        *drawn = 0;
    if (msg && msglen)
        msg[0] = '\0';
    if (!s)
        return SLEW_ERR_ARG;
    fputs("\nunset multiplot\nunset output\nexit\n", s->gp);
    int status = gnuplot_wait(s);
    int exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    /* The figures before a failure are complete: they are kept. */
    size_t complete = exited_ok ? (size_t)-1 : figures_done(s->err);
    size_t k = 0;
    int all = 1;
    for (figure *f = s->figs; f && all; f = f->next, k++) {
        struct stat sb;
        int ok = k < complete && (slew_outfile_direct(f->o) ||
                                  (stat(f->name, &sb) == 0 && sb.st_size > 0));
        /* Warnings of a figure that was drawn are gnuplot talking to
         * itself (an empty range it widened): not shown. */
        if (!ok) {
            lost_message(s, f, status, msg, msglen);
        } else {
            ok = slew_outfile_commit(f->o, msg, msglen) == SLEW_OK;
            f->o = NULL; /* released by the commit, even a failed one */
        }
        all = ok; /* the rest are discarded with this one */
        if (ok && drawn)
            ++*drawn;
    }
    figures_free(s);
    return all ? SLEW_OK : SLEW_ERR_IO;
}

void slew_figures_abort(slew_figures *s)
{
    if (!s)
        return;
    kill(s->pid, SIGTERM); /* nothing it draws is kept */
    gnuplot_wait(s);
    figures_free(s);
}

slew_status slew_figure_write(const char *path, slew_figure_draw draw,
                              const void *arg, char *msg, size_t msglen)
{
    if (!draw)
        return slew_msg_(msg, msglen, "slew_figure_write: no drawing"),
               SLEW_ERR_ARG;
    slew_figures *s;
    slew_status st = slew_figures_open(path, &s, msg, msglen);
    if (st != SLEW_OK)
        return st;
    st = draw(s->gp, arg);
    /* A failed write is gnuplot's failure, which closing explains. */
    if (st != SLEW_OK && st != SLEW_ERR_IO) {
        slew_figures_abort(s);
        slew_msg_(msg, msglen, "cannot draw '%s': %s", path,
                  slew_status_str(st));
        return st;
    }
    return slew_figures_close(s, NULL, msg, msglen);
}
