/* Output files written so that a user's file is never lost (slew_io.h,
 * "Output files"): what happens to each kind of target, whether two names
 * are one file, and the removal of temporaries on SIGINT, SIGTERM and
 * SIGHUP (after stopping the children that write them). The rules for
 * users are in README.md ("Output files"). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "outfile_internal.h"
#include "slew_io.h"

int slew_msg_(char *msg, size_t msglen, const char *fmt, ...)
{
    if (msg && msglen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, msglen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

char *slew_asprintf_(const char *fmt, ...)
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

/* Removes whatever is left in a temporary directory of ours, with calls
 * that are safe in a signal handler (getdents64 through syscall, not
 * readdir, which may allocate): a file that appeared after the list was
 * last changed, say one a child gnuplot opened as we exited, must not
 * keep the directory. */
static void empty_dir(const char *path)
{
    int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return;
    char buf[4096] __attribute__((aligned(8)));
    for (int round = 0; round < 64; round++) {
        long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
        if (n <= 0)
            break;
        for (long off = 0; off < n;) {
            /* struct linux_dirent64: ino (8), off (8), reclen (2), type
             * (1), name */
            unsigned short reclen;
            memcpy(&reclen, buf + off + 16, sizeof reclen);
            const char *name = buf + off + 19;
            if (!(name[0] == '.' &&
                  (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'))))
                unlinkat(fd, name, 0);
            if (reclen == 0)
                break;
            off += reclen;
        }
    }
    close(fd);
}

/* The children that write temporaries (slew_child_add_); changed with
 * the signals held, as the list of temporaries. */
enum { MAX_CHILDREN = 16 };
static pid_t children[MAX_CHILDREN];
static size_t nchildren;

static void remove_temps(void)
{
    for (size_t i = 0; i < nchildren; i++) {
        kill(children[i], SIGKILL);
        waitpid(children[i], NULL, 0);
    }
    nchildren = 0;
    for (size_t i = ntemps; i-- > 0;)
        if (!temps[i].dir)
            unlink(temps[i].path);
    for (size_t i = ntemps; i-- > 0;)
        if (temps[i].dir && rmdir(temps[i].path) != 0) {
            empty_dir(temps[i].path);
            rmdir(temps[i].path);
        }
}

/* Who may touch the list. Blocking the signals keeps the handler off the
 * thread that changes the list, but a process-directed signal that thread
 * blocks is delivered to another one that does not (OpenBLAS starts its
 * workers when it is loaded, before any mask is set), which would then
 * clean up from a list that misses the temporary just created. So the list
 * is also guarded by a state: LIST_FREE; LIST_BUSY while the files' thread
 * changes the list (the handler then leaves the signal in pending_signal
 * for the end of the change); LIST_CLEANING once a handler owns it (for
 * good: it exits). */
enum { LIST_FREE, LIST_BUSY, LIST_CLEANING };
static atomic_int list_state = LIST_FREE;
static atomic_int pending_signal;
static int hold_depth; /* holds nest; only the files' thread holds */

static void on_cleanup_signal(int sig)
{
    /* Record the signal before looking at the state: if the list is busy,
     * its release, which comes after this look, then sees it. */
    atomic_store(&pending_signal, sig);
    int expected = LIST_FREE;
    if (!atomic_compare_exchange_strong(&list_state, &expected,
                                        LIST_CLEANING)) {
        if (expected == LIST_CLEANING)
            for (;;)
                pause(); /* another thread is cleaning up and exits */
        return; /* LIST_BUSY: the release cleans up */
    }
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

void slew_signals_hold_(sigset_t *old)
{
    install_handlers();
    sigset_t s;
    sigemptyset(&s);
    for (int i = 0; i < NCLEANUP; i++)
        sigaddset(&s, cleanup_signals[i]);
    sigprocmask(SIG_BLOCK, &s, old);
    if (hold_depth++ == 0) {
        int expected = LIST_FREE;
        if (!atomic_compare_exchange_strong(&list_state, &expected,
                                            LIST_BUSY))
            for (;;)
                pause(); /* a handler is cleaning up and exits */
    }
}

void slew_signals_release_(const sigset_t *old)
{
    if (--hold_depth == 0) {
        atomic_store(&list_state, LIST_FREE);
        int sig = atomic_load(&pending_signal);
        /* a signal came while the list was busy: clean up now (unless a
         * handler that came after the release already does) */
        int expected = LIST_FREE;
        if (sig && atomic_compare_exchange_strong(&list_state, &expected,
                                                  LIST_CLEANING)) {
            remove_temps();
            _exit(128 + sig);
        }
    }
    sigprocmask(SIG_SETMASK, old, NULL);
}

int slew_child_add_(pid_t pid)
{
    sigset_t old;
    slew_signals_hold_(&old);
    int rc = nchildren < MAX_CHILDREN ? 0 : -1;
    if (rc == 0)
        children[nchildren++] = pid;
    slew_signals_release_(&old);
    return rc;
}

void slew_child_forget_(pid_t pid)
{
    sigset_t old;
    slew_signals_hold_(&old);
    size_t k = 0;
    for (size_t i = 0; i < nchildren; i++)
        if (children[i] != pid)
            children[k++] = children[i];
    nchildren = k;
    slew_signals_release_(&old);
}

/* Records path (copied); 0, or -1 when out of memory. */
static int temp_add(const char *path, int dir)
{
    char *copy = strdup(path);
    if (!copy)
        return -1;
    sigset_t old;
    slew_signals_hold_(&old);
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
    slew_signals_release_(&old);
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
    slew_signals_hold_(&old);
    for (size_t i = 0; i < ntemps; i++) {
        const char *p = temps[i].path;
        if (strcmp(p, path) == 0 ||
            (strncmp(p, path, len) == 0 && p[len] == '/'))
            free(temps[i].path);
        else
            temps[k++] = temps[i];
    }
    ntemps = k;
    slew_signals_release_(&old);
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

int slew_temp_dir_add_(const char *dir, char *msg, size_t msglen)
{
    char *abs = realpath(dir, NULL);
    int rc = abs ? temp_add(abs, 1) : -1;
    free(abs);
    if (rc != 0)
        slew_msg_(msg, msglen, "cannot record the temporary directory '%s': %s", dir,
                  strerror(errno ? errno : ENOMEM));
    return rc;
}

void slew_temp_dir_forget_(const char *dir)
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

char *slew_real_path_(const char *path)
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

/* How an output reaches its target. */
enum {
    HOW_STDOUT,  /* no name, or "-" */
    HOW_REPLACE, /* a new or regular file: temporary renamed over it */
    HOW_INPLACE, /* a file with other hard links: temporary copied in */
    HOW_DIRECT   /* a character device or FIFO: written through */
};

struct slew_outfile {
    int how;
    FILE *fp;    /* slew_outfile_open's stream (stdout for HOW_STDOUT) */
    char *shown; /* the name given, for messages */
    char *real;  /* the file written, links resolved (REPLACE, INPLACE) */
    char *tmp;   /* the complete output is first written here */
    int fd;      /* DIRECT: the open target */
    int descriptor; /* DIRECT: /dev/stdout and the like: this descriptor */
    int named;   /* written by name by someone else (open_named) */
    int have_old;
    struct stat old; /* the file replaced: its mode and owner are kept,
                      * and (INPLACE) the inode that must receive it */
};

static void outfile_free(struct slew_outfile *o)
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
static void set_perms(const struct slew_outfile *o, int fd)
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
static int make_temp(struct slew_outfile *o, const char *suffix,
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
    slew_signals_hold_(&held);
    int fd = mkstemps(o->tmp, (int)strlen(suffix));
    if (fd >= 0 && temp_add(o->tmp, 0) != 0) {
        unlink(o->tmp);
        close(fd);
        fd = -1;
        errno = ENOMEM;
    }
    slew_signals_release_(&held);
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
 * descriptor to write (0 for a DIRECT target left closed), or -1 with the
 * message in msg. */
static int target_open(struct slew_outfile **out, const char *path,
                       const char *suffix, int open_direct, char *msg,
                       size_t msglen)
{
    struct slew_outfile *o = calloc(1, sizeof *o);
    *out = o;
    if (!o || !(o->shown = strdup(path))) {
        slew_msg_(msg, msglen, "cannot write '%s': out of memory", path);
        outfile_free(o);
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
        slew_msg_(msg, msglen, "cannot write '%s': it is %s", path,
                  kind_name(sb.st_mode));
        outfile_free(o);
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
    slew_msg_(msg, msglen, "cannot write '%s': %s", path, strerror(errno));
    outfile_free(o);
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
static int target_commit(struct slew_outfile *o, char *msg, size_t msglen)
{
    if (o->how == HOW_DIRECT && !o->named) {
        int rc = o->fd >= 0 ? close(o->fd) : 0;
        o->fd = -1;
        if (rc != 0)
            slew_msg_(msg, msglen, "cannot write '%s': %s", o->shown,
                      strerror(errno));
        return rc;
    }
    sigset_t old;
    slew_signals_hold_(&old);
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
    slew_signals_release_(&old);
    if (rc != 0)
        slew_msg_(msg, msglen, "cannot write '%s': %s", o->shown, strerror(e));
    return rc;
}

static void target_discard(struct slew_outfile *o)
{
    if (o->fd >= 0)
        close(o->fd);
    if (o->tmp) {
        unlink(o->tmp);
        temp_forget(o->tmp);
    }
}

/* ------------------------------------------------------------------ */
/* The public calls                                                     */
/* ------------------------------------------------------------------ */

FILE *slew_outfile_open(const char *path, slew_outfile **out, char *msg,
                        size_t msglen)
{
    if (!out)
        return slew_msg_(msg, msglen, "slew_outfile_open: no handle"), NULL;
    *out = NULL;
    if (!path || strcmp(path, "-") == 0) {
        struct slew_outfile *o = calloc(1, sizeof *o);
        if (!o) {
            slew_msg_(msg, msglen, "cannot write to standard output: %s",
                      strerror(ENOMEM));
            return NULL;
        }
        o->how = HOW_STDOUT;
        o->fd = -1;
        o->fp = stdout;
        *out = o;
        return stdout;
    }
    struct slew_outfile *o;
    int fd = target_open(&o, path, "", 1, msg, msglen);
    if (fd < 0)
        return NULL;
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        slew_msg_(msg, msglen, "cannot write '%s': %s", path, strerror(errno));
        close(fd);
        o->fd = -1;
        slew_outfile_abort(o);
        return NULL;
    }
    o->fd = -1; /* the stream owns it */
    *out = o;
    return o->fp;
}

/* A temporary in TMPDIR for a writer that writes a device target by name:
 * the device cannot hold a temporary beside it, so the output is copied
 * through once complete. 0, or -1 with the message in msg. */
static int device_temp(struct slew_outfile *o, const char *path, char *msg,
                       size_t msglen)
{
    const char *dir = getenv("TMPDIR");
    size_t len = strlen(dir && *dir ? dir : "/tmp") + 32;
    int fd = -1;
    o->tmp = malloc(len);
    sigset_t held;
    slew_signals_hold_(&held);
    if (o->tmp) {
        snprintf(o->tmp, len, "%s/slew-XXXXXX", dir && *dir ? dir : "/tmp");
        fd = mkstemp(o->tmp);
    }
    int bad = !o->tmp || fd < 0 || temp_add(o->tmp, 0) != 0;
    slew_signals_release_(&held);
    if (bad) {
        slew_msg_(msg, msglen, "cannot write '%s': no temporary file: %s",
                  path, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(o->tmp);
        }
        return -1;
    }
    close(fd);
    return 0;
}

const char *slew_outfile_open_named(const char *path, const char *suffix,
                                    unsigned flags, slew_outfile **out,
                                    char *msg, size_t msglen)
{
    if (!out || !path)
        return slew_msg_(msg, msglen, "slew_outfile_open_named: no %s",
                         out ? "file name" : "handle"),
               NULL;
    *out = NULL;
    int fd = target_open(out, path, suffix ? suffix : "", 0, msg, msglen);
    if (fd < 0)
        return NULL;
    struct slew_outfile *o = *out;
    if (flags & SLEW_OUTFILE_DEVICE_BY_NAME) {
        if (o->how == HOW_DIRECT)
            return o->shown;
        close(fd);
        return o->tmp;
    }
    o->named = 1;
    if (o->how != HOW_DIRECT)
        close(fd);
    else if (device_temp(o, path, msg, msglen) != 0) {
        outfile_free(o);
        *out = NULL;
        return NULL;
    }
    return o->tmp;
}

int slew_outfile_direct(const slew_outfile *f)
{
    return f && (f->how == HOW_DIRECT || f->how == HOW_STDOUT);
}

void slew_outfile_abort(slew_outfile *f)
{
    if (!f)
        return;
    if (f->how != HOW_STDOUT) {
        if (f->fp)
            fclose(f->fp);
        target_discard(f);
    }
    outfile_free(f);
}

slew_status slew_outfile_commit(slew_outfile *f, char *msg, size_t msglen)
{
    if (!f)
        return SLEW_ERR_ARG;
    if (f->how == HOW_STDOUT) {
        int bad = fflush(stdout) != 0 || ferror(stdout);
        int e = errno;
        outfile_free(f);
        if (bad) {
            slew_msg_(msg, msglen, "cannot write to standard output: %s",
                      strerror(e));
            return SLEW_ERR_IO;
        }
        return SLEW_OK;
    }
    int bad = f->fp && (fflush(f->fp) != 0 || ferror(f->fp));
    bad |= f->fp && fclose(f->fp) != 0;
    f->fp = NULL;
    if (bad) {
        slew_msg_(msg, msglen, "cannot write '%s': %s", f->shown,
                  strerror(errno));
        slew_outfile_abort(f);
        return SLEW_ERR_IO;
    }
    int rc = target_commit(f, msg, msglen);
    if (rc != 0)
        target_discard(f);
    outfile_free(f);
    return rc == 0 ? SLEW_OK : SLEW_ERR_IO;
}

/* ------------------------------------------------------------------ */
/* Two names, one file?                                                 */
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

int slew_file_same(const char *a, const char *b)
{
    file_id ia, ib;
    if (!a || !b || identify(a, &ia) != 0)
        return 0;
    int same = 0;
    if (identify(b, &ib) == 0) {
        if (ia.exists == ib.exists)
            same = ia.exists ? ia.dev == ib.dev && ia.ino == ib.ino
                             : strcmp(ia.canon, ib.canon) == 0;
        free(ib.canon);
    }
    free(ia.canon);
    return same;
}

int slew_mkdirs_(const char *dir, char *msg, size_t msglen)
{
    char *buf = strdup(dir);
    if (!buf)
        return slew_msg_(msg, msglen, "out of memory");
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char saved = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                slew_msg_(msg, msglen, "cannot create directory '%s': %s", buf,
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
        slew_msg_(msg, msglen, "cannot create directory '%s': not a directory",
                  dir);
    free(buf);
    return ok ? 0 : -1;
}
