/* Output files and plots, written so that a user's file is never lost:
 * what -o and --plot do to each kind of target, the check that two
 * outputs (or an output and the input) are not the same file, gnuplot run
 * with its messages captured, and the removal of temporaries on SIGINT,
 * SIGTERM and SIGHUP. The rules are in README.md ("Output files") and
 * cli.h. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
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
/* Temporaries removed on a signal                                      */
/* ------------------------------------------------------------------ */

/* Every temporary file or directory that exists, by absolute path, and
 * the files committed into a temporary directory (they go with it). The
 * list changes only while the cleanup signals are blocked, so the handler
 * always sees it whole and only calls unlink, rmdir and _exit. */
typedef struct {
    char *path;
    int dir;
} temp_rec;
static temp_rec *temps;
static size_t ntemps, cap_temps;

static const int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP};
enum { NCLEANUP = sizeof cleanup_signals / sizeof cleanup_signals[0] };

static void remove_temps(void)
{
    for (size_t i = ntemps; i-- > 0;)
        if (!temps[i].dir)
            unlink(temps[i].path);
    for (size_t i = ntemps; i-- > 0;)
        if (temps[i].dir)
            rmdir(temps[i].path);
}

static void on_cleanup_signal(int sig)
{
    remove_temps();
    _exit(128 + sig);
}

static void install_handlers(void)
{
    static int done;
    if (done)
        return;
    done = 1;
    /* Also when something exits the process behind our back (LAPACK's
     * default xerbla stops the program): normally nothing is left. */
    atexit(remove_temps);
    struct sigaction sa = {.sa_handler = on_cleanup_signal};
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < NCLEANUP; i++)
        sigaddset(&sa.sa_mask, cleanup_signals[i]);
    for (int i = 0; i < NCLEANUP; i++) {
        struct sigaction old;
        /* A signal ignored by whoever started us (nohup, a background
         * job) stays ignored. */
        if (sigaction(cleanup_signals[i], NULL, &old) == 0 &&
            old.sa_handler != SIG_IGN)
            sigaction(cleanup_signals[i], &sa, NULL);
    }
}

void cli_signals_hold(sigset_t *old)
{
    install_handlers();
    sigset_t s;
    sigemptyset(&s);
    for (int i = 0; i < NCLEANUP; i++)
        sigaddset(&s, cleanup_signals[i]);
    sigprocmask(SIG_BLOCK, &s, old);
}

void cli_signals_release(const sigset_t *old)
{
    sigprocmask(SIG_SETMASK, old, NULL);
}

/* Records path (copied); 0, or -1 when out of memory. */
static int temp_add(const char *path, int dir)
{
    char *copy = strdup(path);
    if (!copy)
        return -1;
    sigset_t old;
    cli_signals_hold(&old);
    int rc = 0;
    if (ntemps == cap_temps) {
        size_t cap = cap_temps ? 2 * cap_temps : 16;
        temp_rec *t = realloc(temps, cap * sizeof *t);
        if (t) {
            temps = t;
            cap_temps = cap;
        } else {
            rc = -1;
        }
    }
    if (rc == 0)
        temps[ntemps++] = (temp_rec){copy, dir};
    cli_signals_release(&old);
    if (rc != 0)
        free(copy);
    return rc;
}

/* Forgets path and, when it is a directory, everything recorded in it.
 * Call with the signals held or when path no longer matters. */
static void temp_forget(const char *path)
{
    size_t len = strlen(path), k = 0;
    sigset_t old;
    cli_signals_hold(&old);
    for (size_t i = 0; i < ntemps; i++) {
        const char *p = temps[i].path;
        if (strcmp(p, path) == 0 ||
            (strncmp(p, path, len) == 0 && p[len] == '/'))
            free(temps[i].path);
        else
            temps[k++] = temps[i];
    }
    ntemps = k;
    cli_signals_release(&old);
}

/* Whether real (absolute) lies directly in a recorded temporary
 * directory: then the committed file must go with it on a signal. */
static int in_temp_dir(const char *real)
{
    const char *slash = strrchr(real, '/');
    size_t len = slash ? (size_t)(slash - real) : 0;
    for (size_t i = 0; i < ntemps; i++)
        if (temps[i].dir && strlen(temps[i].path) == len &&
            strncmp(temps[i].path, real, len) == 0)
            return 1;
    return 0;
}

int cli_temp_dir_add(const char *dir)
{
    char *abs = realpath(dir, NULL);
    int rc = abs ? temp_add(abs, 1) : -1;
    free(abs);
    if (rc != 0)
        cli_error("cannot record the temporary directory '%s': %s", dir,
                  strerror(errno ? errno : ENOMEM));
    return rc;
}

void cli_temp_dir_forget(const char *dir)
{
    char *abs = realpath(dir, NULL);
    temp_forget(abs ? abs : dir);
    free(abs);
}

/* ------------------------------------------------------------------ */
/* What a name stands for                                               */
/* ------------------------------------------------------------------ */

static char *join(const char *dir, size_t dlen, const char *name)
{
    size_t nlen = strlen(name);
    char *s = malloc(dlen + nlen + 2);
    if (!s)
        return NULL;
    memcpy(s, dir, dlen);
    s[dlen] = '/';
    memcpy(s + dlen + 1, name, nlen + 1);
    return s;
}

/* realpath of the directory part, then the last component as written. */
static char *canonical(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir = NULL;
    if (!slash) {
        dir = realpath(".", NULL);
    } else {
        char *d = strndup(path, slash == path ? 1 : (size_t)(slash - path));
        dir = d ? realpath(d, NULL) : NULL;
        free(d);
    }
    if (!dir)
        return NULL;
    const char *base = slash ? slash + 1 : path;
    size_t dlen = strlen(dir);
    if (dlen == 1)
        dlen = 0; /* "/" + base */
    char *s = join(dir, dlen, base);
    free(dir);
    return s;
}

/* A descriptor name (/dev/stdout leads to /proc/self/fd/1, /dev/fd/N):
 * the shell writes to the open descriptor, and so do we. Returns N or -1. */
static int descriptor_name(const char *p)
{
    static const char *const prefixes[] = {"/proc/self/fd/", "/dev/fd/",
                                           "/proc/thread-self/fd/"};
    for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++) {
        size_t n = strlen(prefixes[i]);
        if (strncmp(p, prefixes[i], n) == 0) {
            char *end;
            long fd = strtol(p + n, &end, 10);
            if (end != p + n && *end == '\0' && fd >= 0 && fd < INT_MAX)
                return (int)fd;
        }
    }
    return -1;
}

/* Follows the symbolic links of path (to a target that may not exist
 * yet) and returns the absolute name of the file itself, its directory
 * canonical; or, for a descriptor name, NULL with *fd set. NULL with errno
 * on failure. */
static char *resolve(const char *path, int *fd)
{
    *fd = -1;
    char *cur = strdup(path);
    for (int hops = 0; cur && hops < 40; hops++) {
        *fd = descriptor_name(cur);
        if (*fd >= 0) {
            free(cur);
            return NULL;
        }
        struct stat sb;
        int missing = lstat(cur, &sb) != 0;
        if (missing && errno != ENOENT) {
            free(cur);
            return NULL;
        }
        if (missing || !S_ISLNK(sb.st_mode)) {
            char *c = canonical(cur);
            free(cur);
            return c;
        }
        char buf[PATH_MAX];
        ssize_t n = readlink(cur, buf, sizeof buf - 1);
        if (n < 0) {
            free(cur);
            return NULL;
        }
        buf[n] = '\0';
        const char *slash = strrchr(cur, '/');
        char *next = buf[0] == '/' || !slash
                         ? strdup(buf)
                         : join(cur, (size_t)(slash - cur), buf);
        free(cur);
        cur = next;
    }
    if (cur) {
        free(cur);
        errno = ELOOP;
    }
    return NULL;
}

char *cli_real_path(const char *path)
{
    int fd;
    char *r = resolve(path, &fd);
    if (!r && fd >= 0)
        errno = EINVAL;
    return r;
}

static const char *kind_name(mode_t m)
{
    return S_ISDIR(m)    ? "a directory"
           : S_ISBLK(m)  ? "a block device"
           : S_ISSOCK(m) ? "a socket"
                         : "not a regular file";
}

/* ------------------------------------------------------------------ */
/* Outputs claimed by one command                                       */
/* ------------------------------------------------------------------ */

/* The file a name stands for, to compare two names: device and inode when
 * it exists, the canonical name when it does not. */
typedef struct {
    int exists;
    dev_t dev;
    ino_t ino;
    char *canon;
} file_id;

/* 0 with *id filled; 1 for a name that needs no check (a character device
 * such as /dev/null or a terminal: writing twice there loses nothing, or a
 * name that cannot be resolved: opening it will say why). */
static int identify(const char *path, file_id *id)
{
    memset(id, 0, sizeof *id);
    struct stat sb;
    if (stat(path, &sb) == 0) {
        if (S_ISCHR(sb.st_mode))
            return 1;
        id->exists = 1;
        id->dev = sb.st_dev;
        id->ino = sb.st_ino;
        return 0;
    }
    int fd;
    id->canon = errno == ENOENT ? resolve(path, &fd) : NULL;
    return id->canon ? 0 : 1;
}

static int same_file(const file_id *a, const file_id *b)
{
    if (a->exists != b->exists)
        return 0;
    if (a->exists)
        return a->dev == b->dev && a->ino == b->ino;
    return strcmp(a->canon, b->canon) == 0;
}

typedef struct {
    char role[16]; /* "-o", "--plot", "SYSTEM" */
    char *name;
    file_id id;
} claim;
static claim claims[4];
static size_t nclaims;
static char claim_cmd[32];

void cli_claims_reset(void)
{
    for (size_t i = 0; i < nclaims; i++) {
        free(claims[i].name);
        free(claims[i].id.canon);
    }
    nclaims = 0;
}

int cli_claim(const char *cmd, const char *role, const char *path)
{
    if (cmd)
        snprintf(claim_cmd, sizeof claim_cmd, "%s", cmd);
    if (!path || strcmp(path, "-") == 0)
        return 0;
    file_id id;
    if (identify(path, &id) != 0)
        return 0;
    int input = strcmp(role, "SYSTEM") == 0;
    for (size_t i = 0; i < nclaims; i++) {
        if (strcmp(claims[i].role, role) == 0 || !same_file(&claims[i].id, &id))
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
        free(id.canon);
        return -1;
    }
    /* The same option given again replaces its earlier value. */
    size_t k = 0;
    while (k < nclaims && strcmp(claims[k].role, role) != 0)
        k++;
    if (k == sizeof claims / sizeof claims[0]) {
        free(id.canon);
        return 0;
    }
    if (k < nclaims) {
        free(claims[k].name);
        free(claims[k].id.canon);
    } else {
        nclaims++;
    }
    snprintf(claims[k].role, sizeof claims[k].role, "%s", role);
    claims[k].name = strdup(path);
    claims[k].id = id;
    return 0;
}

/* ------------------------------------------------------------------ */
/* Output targets                                                       */
/* ------------------------------------------------------------------ */

/* How an output reaches its target. */
enum {
    HOW_STDOUT,  /* no name, or "-" */
    HOW_REPLACE, /* a new or regular file: temporary renamed over it */
    HOW_INPLACE, /* a file with other hard links: temporary copied in */
    HOW_DIRECT   /* a character device or FIFO: written through */
};

struct cli_output {
    int how;
    char *shown; /* the name given, for messages */
    char *real;  /* the file written, links resolved (REPLACE, INPLACE) */
    char *tmp;   /* the complete output is first written here */
    int fd;      /* DIRECT: the open target */
    int descriptor; /* DIRECT: /dev/stdout and the like: this descriptor */
    int named;   /* written by name by someone else (cli_file_open_named) */
    int have_old;
    struct stat old; /* the file replaced: its mode and owner are kept,
                      * and (INPLACE) the inode that must receive it */
    /* gnuplot (the first figure of a plot holds the process) */
    pid_t pid;
    FILE *err;
    struct sigaction old_pipe;
    struct cli_output *next; /* the plot's next figure */
};

static void output_free(struct cli_output *o)
{
    if (!o)
        return;
    free(o->shown);
    free(o->real);
    free(o->tmp);
    free(o);
}

/* The temporary gets the replaced file's owner and mode, or those of a
 * new file (0666 less the umask). */
static void set_perms(const struct cli_output *o, int fd)
{
    if (o->have_old) {
        /* Owner first: chown clears set-id bits that chmod then restores.
         * Who may not give the file away keeps the group when allowed. */
        if (fchown(fd, o->old.st_uid, o->old.st_gid) != 0 &&
            fchown(fd, (uid_t)-1, o->old.st_gid) != 0) {
            /* the new file is ours: that is all mv would do too */
        }
        (void)fchmod(fd, o->old.st_mode & 07777);
    } else {
        mode_t mask = umask(0);
        umask(mask);
        (void)fchmod(fd, 0666 & ~mask);
    }
}

/* A temporary beside real, so that rename() is atomic, with the final
 * file's permissions (and owner, as root) when it replaces one. */
static int make_temp(struct cli_output *o, const char *suffix,
                     const struct stat *old)
{
    size_t len = strlen(o->real) + strlen(suffix) + 16;
    o->tmp = malloc(len);
    if (!o->tmp)
        return -1;
    /* The suffix keeps the extension: a stray temporary stays
     * recognisable. */
    snprintf(o->tmp, len, "%s.tmp-XXXXXX%s", o->real, suffix);
    /* Made and recorded with the signals held: no interrupt between. */
    sigset_t held;
    cli_signals_hold(&held);
    int fd = mkstemps(o->tmp, (int)strlen(suffix));
    if (fd >= 0 && temp_add(o->tmp, 0) != 0) {
        unlink(o->tmp);
        close(fd);
        fd = -1;
        errno = ENOMEM;
    }
    cli_signals_release(&held);
    if (fd < 0) {
        free(o->tmp);
        o->tmp = NULL;
        return -1;
    }
    if (old) {
        o->have_old = 1;
        o->old = *old;
    }
    set_perms(o, fd);
    return fd;
}

/* Decides how path is written and prepares it: the temporary (REPLACE,
 * INPLACE), or the open target (DIRECT) when open_direct. Returns the
 * descriptor to write (0 for a DIRECT target left closed), or -1 after one
 * error line. */
static int target_open(struct cli_output **out, const char *path,
                       const char *suffix, int open_direct)
{
    struct cli_output *o = calloc(1, sizeof *o);
    *out = o;
    if (!o || !(o->shown = strdup(path))) {
        cli_error("cannot write '%s': out of memory", path);
        output_free(o);
        *out = NULL;
        return -1;
    }
    o->fd = -1;
    size_t plen = strlen(path);
    struct stat sb;
    int fd = -1;
    if (plen == 0 || path[plen - 1] == '/') {
        errno = plen ? EISDIR : ENOENT; /* as the shell says */
        goto fail;
    }
    o->real = resolve(path, &fd);
    o->descriptor = fd;
    if (fd >= 0) { /* /dev/stdout and friends: the open descriptor */
        o->how = HOW_DIRECT;
        if (!open_direct)
            return 0;
        o->fd = dup(fd);
        if (o->fd < 0)
            goto fail;
        return o->fd;
    }
    if (!o->real)
        goto fail;
    if (lstat(o->real, &sb) != 0) {
        if (errno != ENOENT)
            goto fail;
        o->how = HOW_REPLACE; /* new (a dangling link: its target) */
        fd = make_temp(o, suffix, NULL);
    } else if (S_ISCHR(sb.st_mode) || S_ISFIFO(sb.st_mode)) {
        o->how = HOW_DIRECT;
        if (!open_direct)
            return 0;
        o->fd = open(o->real, O_WRONLY | O_NOCTTY | O_CLOEXEC);
        fd = o->fd;
    } else if (!S_ISREG(sb.st_mode)) {
        cli_error("cannot write '%s': it is %s", path, kind_name(sb.st_mode));
        output_free(o);
        *out = NULL;
        return -1;
    } else if (access(o->real, W_OK) != 0) {
        goto fail; /* a read-only file is not replaced behind its back */
    } else {
        o->how = sb.st_nlink > 1 ? HOW_INPLACE : HOW_REPLACE;
        fd = make_temp(o, suffix, &sb);
    }
    if (fd >= 0)
        return fd;
fail:
    cli_error("cannot write '%s': %s", path, strerror(errno));
    output_free(o);
    *out = NULL;
    return -1;
}

/* Copies the file src into the open fd (closed here): a device, or (with
 * want) the inode *want, checked, of a file with several hard links
 * (every link sees the new content). Space is reserved first, so a full
 * disk fails before a byte of the old content is overwritten. */
static int copy_to(const char *src, int fd, const struct stat *want)
{
    int in = open(src, O_RDONLY | O_CLOEXEC);
    struct stat a, b;
    int rc = -1;
    if (in < 0 || fd < 0 || fstat(in, &a) != 0 || fstat(fd, &b) != 0)
        goto done;
    if (want && (b.st_dev != want->st_dev || b.st_ino != want->st_ino)) {
        errno = EBUSY; /* replaced by someone else meanwhile */
        goto done;
    }
    int e = want && a.st_size > 0 ? posix_fallocate(fd, 0, a.st_size) : 0;
    if (e != 0 && e != EINVAL && e != EOPNOTSUPP) {
        errno = e;
        goto done;
    }
    char buf[65536];
    ssize_t n;
    while ((n = read(in, buf, sizeof buf)) > 0) {
        for (ssize_t w = 0; w < n;) {
            ssize_t k = write(fd, buf + w, (size_t)(n - w));
            if (k < 0) {
                if (errno == EINTR)
                    continue;
                goto done;
            }
            w += k;
        }
    }
    if (n == 0 && (!want || ftruncate(fd, a.st_size) == 0))
        rc = 0;
done:
    if (in >= 0)
        close(in);
    if (fd >= 0 && close(fd) != 0)
        rc = -1;
    return rc;
}

/* Puts the finished temporary in place; with the signals held, so that an
 * interrupt either leaves the old file or the new one, and a file
 * committed into a temporary directory is recorded to go with it. */
static int target_commit(struct cli_output *o)
{
    if (o->how == HOW_DIRECT && !o->named) {
        int rc = o->fd >= 0 ? close(o->fd) : 0;
        o->fd = -1;
        if (rc != 0)
            cli_error("cannot write '%s': %s", o->shown, strerror(errno));
        return rc;
    }
    sigset_t old;
    cli_signals_hold(&old);
    int rc = 0;
    if (o->named && o->how != HOW_INPLACE) {
        /* The writer replaced our temporary with its own file. */
        int fd = open(o->tmp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            set_perms(o, fd);
            close(fd);
        }
    }
    if (o->how == HOW_DIRECT) {
        int fd = o->descriptor >= 0
                     ? dup(o->descriptor)
                     : open(o->real, O_WRONLY | O_NOCTTY | O_CLOEXEC);
        rc = copy_to(o->tmp, fd, NULL);
        int e = errno;
        unlink(o->tmp);
        errno = e;
    } else if (o->how == HOW_INPLACE) {
        rc = copy_to(o->tmp,
                     open(o->real, O_WRONLY | O_NOFOLLOW | O_CLOEXEC),
                     &o->old);
        int e = errno;
        unlink(o->tmp);
        errno = e;
    } else {
        rc = rename(o->tmp, o->real);
        if (rc == 0 && in_temp_dir(o->real))
            temp_add(o->real, 0);
    }
    int e = errno;
    if (rc != 0)
        unlink(o->tmp);
    temp_forget(o->tmp);
    cli_signals_release(&old);
    if (rc != 0)
        cli_error("cannot write '%s': %s", o->shown, strerror(e));
    return rc;
}

static void target_discard(struct cli_output *o)
{
    if (o->fd >= 0)
        close(o->fd);
    if (o->tmp) {
        unlink(o->tmp);
        temp_forget(o->tmp);
    }
}

/* ------------------------------------------------------------------ */
/* Data files                                                           */
/* ------------------------------------------------------------------ */

int cli_file_open(cli_file *f, const char *path)
{
    memset(f, 0, sizeof *f);
    if (!path || strcmp(path, "-") == 0) {
        f->fp = stdout;
        return 0;
    }
    int fd = target_open(&f->o, path, "", 1);
    if (fd < 0)
        return -1;
    f->fp = fdopen(fd, "w");
    if (!f->fp) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        close(fd);
        f->o->fd = -1;
        cli_file_discard(f);
        return -1;
    }
    f->o->fd = -1; /* the stream owns it */
    f->path = f->o->shown;
    return 0;
}

int cli_file_open_named(cli_file *f, const char *path, const char **tmp)
{
    memset(f, 0, sizeof *f);
    int fd = target_open(&f->o, path, "", 0);
    if (fd < 0)
        return -1;
    struct cli_output *o = f->o;
    o->named = 1;
    if (o->how == HOW_DIRECT) {
        /* A device cannot hold a temporary beside it: it goes to TMPDIR
         * and is copied through once complete. */
        const char *dir = getenv("TMPDIR");
        size_t len = strlen(dir && *dir ? dir : "/tmp") + 32;
        o->tmp = malloc(len);
        sigset_t held;
        cli_signals_hold(&held);
        if (o->tmp) {
            snprintf(o->tmp, len, "%s/slew-XXXXXX", dir && *dir ? dir : "/tmp");
            fd = mkstemp(o->tmp);
        }
        int bad = !o->tmp || fd < 0 || temp_add(o->tmp, 0) != 0;
        cli_signals_release(&held);
        if (bad) {
            cli_error("cannot write '%s': no temporary file: %s", path,
                      strerror(errno));
            if (fd >= 0) {
                close(fd);
                unlink(o->tmp);
            }
            output_free(o);
            memset(f, 0, sizeof *f);
            return -1;
        }
    }
    close(fd);
    f->path = o->shown;
    *tmp = o->tmp;
    return 0;
}

void cli_file_discard(cli_file *f)
{
    if (f->o) {
        if (f->fp)
            fclose(f->fp);
        target_discard(f->o);
        output_free(f->o);
    }
    memset(f, 0, sizeof *f);
}

int cli_file_close(cli_file *f)
{
    if (!f->o) {
        int bad = fflush(stdout) != 0 || ferror(stdout);
        memset(f, 0, sizeof *f);
        if (bad) {
            cli_error("cannot write to standard output: %s", strerror(errno));
            return -1;
        }
        return 0;
    }
    int bad = f->fp && (fflush(f->fp) != 0 || ferror(f->fp));
    bad |= f->fp && fclose(f->fp) != 0;
    f->fp = NULL;
    if (bad) {
        cli_error("cannot write '%s': %s", f->path, strerror(errno));
        cli_file_discard(f);
        return -1;
    }
    int rc = target_commit(f->o);
    if (rc != 0)
        target_discard(f->o);
    output_free(f->o);
    memset(f, 0, sizeof *f);
    return rc;
}

int cli_mkdirs(const char *dir)
{
    char *buf = strdup(dir);
    if (!buf) {
        cli_error("out of memory");
        return -1;
    }
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char saved = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                cli_error("cannot create directory '%s': %s", buf,
                          strerror(errno));
                free(buf);
                return -1;
            }
            *p = saved;
            if (saved == '\0')
                break;
        }
    }
    struct stat sb;
    int ok = stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode);
    if (!ok)
        cli_error("cannot create directory '%s': not a directory", dir);
    free(buf);
    return ok ? 0 : -1;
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

void cli_plot_quote(FILE *gp, const char *s)
{
    fputc('"', gp);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', gp);
        fputc(*s, gp);
    }
    fputc('"', gp);
}

const char *cli_plot_colour(slew_model_kind k)
{
    static const char *c[] = {"#66a61e", "#e6ab02", "#1b9e77", "#d95f02",
                              "#7570b3", "#e7298a", "#a6761d"};
    return (size_t)k < sizeof c / sizeof c[0] ? c[k] : "#666666";
}

/* Starts gnuplot reading its script from a pipe, its stderr into o->err.
 * The pipe is named as a script file (/dev/stdin): gnuplot then reads it
 * as a file, in blocks, about 30 times faster than interactive input, and
 * stops at the first error. Returns the pipe's write end or -1 with
 * errno. */
static int spawn_gnuplot(struct cli_output *o)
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
static void figure_begin(FILE *gp, const struct cli_output *o,
                         const char *path)
{
    const char *term =
        strcmp(cli_extension(path), ".svg") == 0
            ? "svg size 900,600 dynamic enhanced font 'Helvetica,13' "
              "background rgb 'white'"
            : "pngcairo size 1200,800 enhanced font 'Helvetica,13' "
              "background rgb 'white'";
    fprintf(gp, "reset\nset terminal %s\nset output ", term);
    /* A device or FIFO is opened by gnuplot itself: /dev/stdout is ours. */
    cli_plot_quote(gp, o->how == HOW_DIRECT ? path : o->tmp);
    fputs("\nset grid\nset key box opaque\n", gp);
}

/* A figure's target (its temporary), checked; NULL after one line. */
static struct cli_output *figure_target(const char *path)
{
    struct cli_output *o;
    if (cli_plot_check(path) != 0)
        return NULL;
    int fd = target_open(&o, path, cli_extension(path), 0);
    if (fd < 0)
        return NULL;
    if (o->how != HOW_DIRECT)
        close(fd); /* gnuplot opens the temporary by name */
    return o;
}

/* Marks the end of figure k on gnuplot's stderr: the figures before a
 * failure are complete. */
#define FIGURE_DONE "slew-figure-done"

int cli_plot_open(cli_plot *p, const char *path)
{
    memset(p, 0, sizeof *p);
    struct cli_output *o = figure_target(path);
    if (!o)
        return -1;
    p->o = o;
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
        target_discard(o);
        output_free(o);
        memset(p, 0, sizeof *p);
        return -1;
    }
    /* gnuplot dying early must cost the figure, not kill us with SIGPIPE
     * on the next write to its pipe. */
    struct sigaction ign = {.sa_handler = SIG_IGN};
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &o->old_pipe);
    figure_begin(p->gp, o, path);
    return 0;
}

int cli_plot_next(cli_plot *p, const char *path)
{
    struct cli_output *o = figure_target(path), **end = &p->o->next;
    if (!o)
        return -1;
    while (*end)
        end = &(*end)->next;
    *end = o;
    fputs("\nunset multiplot\nunset output\nprint '" FIGURE_DONE "'\n",
          p->gp);
    figure_begin(p->gp, o, path);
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
    struct cli_output *o = p->o;
    fputs("\nunset multiplot\nunset output\nexit\n", p->gp);
    fclose(p->gp); /* EPIPE when gnuplot died: its status says why */
    p->gp = NULL;
    int status = 0;
    while (waitpid(o->pid, &status, 0) < 0 && errno == EINTR)
        ;
    sigaction(SIGPIPE, &o->old_pipe, NULL);
    int exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    FILE *err = o->err; /* o is freed with its figure */
    /* The figures before a failure are complete: they are kept. */
    size_t complete = exited_ok ? (size_t)-1 : figures_done(err);
    size_t drawn = 0, k = 0;
    int all = 1;
    for (struct cli_output *f = o, *next; f; f = next, k++) {
        next = f->next;
        struct stat sb;
        int ok = k < complete && all &&
                 (f->how == HOW_DIRECT ||
                  (stat(f->tmp, &sb) == 0 && sb.st_size > 0));
        /* Warnings of a figure that was drawn are gnuplot talking to
         * itself (an empty range it widened): not shown. */
        if (!ok && all) {
            char why[256];
            gnuplot_reason(err, why, sizeof why);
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
        if (ok && target_commit(f) != 0)
            ok = 0;
        if (!ok)
            target_discard(f);
        all &= ok;
        drawn += ok;
        output_free(f);
    }
    fclose(err);
    memset(p, 0, sizeof *p);
    p->drawn = drawn;
    return all ? 0 : -1;
}
