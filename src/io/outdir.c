/* An output directory (slew_io.h, slew_outdir_*), replaced as a whole and
 * only when it is safe: DIR is built as DIR.tmp-XXXXXX and swapped into
 * place once complete, so a failure never leaves half a report and never
 * destroys the previous one. DIR is replaced only when it is absent, empty
 * or an earlier one: it holds exactly the files its manifest
 * (.slew-report, written last) lists, at the sizes listed. A symbolic link
 * DIR stays a link: the files go where it points. On SIGINT, SIGTERM or
 * SIGHUP the temporary directory goes (slew_temp_dir_add_, outfile.c). */
#define _GNU_SOURCE /* renameat2 for the atomic directory swap, nftw */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "outfile_internal.h"
#include "slew_io.h"

struct slew_outdir {
    char *dir;  /* as given, without a trailing slash */
    char *real; /* dir with its symbolic links followed */
    char *tmp;  /* DIR.tmp-XXXXXX, where everything is written */
};

/* Files a manifest may list. */
#define REPORT_MAX_FILES 64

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
    char name[REPORT_MAX_FILES][64];
    long long size[REPORT_MAX_FILES];
} manifest;

/* Reads dir/.slew-report. 0, or -1 when it is missing or not one slew
 * wrote. */
static int manifest_read(const char *dir, manifest *mf)
{
    mf->n = 0;
    char *p = slew_asprintf_("%s/" MANIFEST, dir);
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
static int check_target(const char *shown, const char *dir, char *msg,
                        size_t msglen)
{
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        if (errno == ENOENT)
            return 0;
        slew_msg_(msg, msglen, "cannot use '%s': %s", shown, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(sb.st_mode)) {
        slew_msg_(msg, msglen, "'%s' exists and is not a directory", shown);
        return -1;
    }
    DIR *d = opendir(dir);
    if (!d) {
        slew_msg_(msg, msglen, "cannot read '%s': %s", shown, strerror(errno));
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
            slew_msg_(msg, msglen, "refusing to replace '%s': it is not empty and "
                      "is not a report slew wrote (no valid " MANIFEST ")",
                      shown);
            rc = -1;
            break;
        }
        size_t k = 0;
        while (k < mf->n && strcmp(mf->name[k], e->d_name) != 0)
            k++;
        char *p = slew_asprintf_("%s/%s", dir, e->d_name);
        struct stat fs;
        int listed = k < mf->n;
        int same = listed && p && lstat(p, &fs) == 0 && S_ISREG(fs.st_mode) &&
                   (long long)fs.st_size == mf->size[k];
        free(p);
        if (!same) {
            slew_msg_(msg, msglen, "refusing to replace '%s': '%s' in it %s", shown,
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
static int write_manifest(slew_outdir *r, char *msg, size_t msglen)
{
    DIR *d = opendir(r->tmp);
    if (!d) {
        slew_msg_(msg, msglen, "cannot read '%s': %s", r->dir, strerror(errno));
        return -1;
    }
    slew_outfile *f = NULL;
    char *path = slew_asprintf_("%s/" MANIFEST, r->tmp);
    FILE *fp = path ? slew_outfile_open(path, &f, msg, msglen)
                    : (slew_msg_(msg, msglen, "out of memory"), NULL);
    free(path);
    if (!fp) {
        closedir(d);
        return -1;
    }
    fputs(MANIFEST_HEAD, fp);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        char *p = slew_asprintf_("%s/%s", r->tmp, e->d_name);
        struct stat sb;
        if (p && e->d_name[0] != '.' && lstat(p, &sb) == 0 &&
            S_ISREG(sb.st_mode))
            fprintf(fp, "%s %lld\n", e->d_name, (long long)sb.st_size);
        free(p);
    }
    closedir(d);
    return slew_outfile_commit(f, msg, msglen) == SLEW_OK ? 0 : -1;
}

/* Removes an earlier report (moved aside): the files its manifest lists,
 * the manifest, then the directory, which is left if anything else
 * appeared in it. */
static void remove_report(const char *dir, char *msg, size_t msglen)
{
    manifest *mf = malloc(sizeof *mf);
    if (mf && manifest_read(dir, mf) == 0)
        for (size_t i = 0; i < mf->n; i++) {
            char *p = slew_asprintf_("%s/%s", dir, mf->name[i]);
            if (p)
                unlink(p);
            free(p);
        }
    free(mf);
    char *p = slew_asprintf_("%s/" MANIFEST, dir);
    if (p)
        unlink(p);
    free(p);
    if (rmdir(dir) != 0 && errno != ENOENT)
        slew_msg_(msg, msglen, "kept '%s': %s", dir, strerror(errno));
}

static void outdir_free(slew_outdir *r)
{
    if (!r)
        return;
    free(r->tmp);
    free(r->real);
    free(r->dir);
    free(r);
}

/* Creates DIR's parent (mkdir -p) and the temporary sibling DIR.tmp-*,
 * beside the real directory when DIR is a symbolic link. */
static int outdir_prepare(slew_outdir *r, char *msg, size_t msglen)
{
    struct stat sb;
    r->real = lstat(r->dir, &sb) == 0 && S_ISLNK(sb.st_mode)
                  ? slew_real_path_(r->dir)
                  : strdup(r->dir);
    if (!r->real)
        return slew_msg_(msg, msglen, "cannot use '%s': %s", r->dir,
                         strerror(errno));
    if (check_target(r->dir, r->real, msg, msglen) != 0)
        return -1;
    char *parent = strdup(r->real);
    if (!parent)
        return slew_msg_(msg, msglen, "out of memory");
    char *slash = strrchr(parent, '/');
    int rc = 0;
    if (slash) {
        if (slash == parent)
            slash[1] = '\0'; /* "/x": the parent is "/" */
        else
            *slash = '\0';
        rc = slew_mkdirs_(parent, msg, msglen);
    }
    free(parent);
    if (rc != 0)
        return -1;
    r->tmp = slew_asprintf_("%s.tmp-XXXXXX", r->real);
    /* Made and recorded with the signals held: no interrupt between. */
    sigset_t held;
    slew_signals_hold_(&held);
    if (!r->tmp || !mkdtemp(r->tmp)) {
        slew_msg_(msg, msglen, "cannot write '%s': %s", r->dir,
                  r->tmp ? strerror(errno) : "out of memory");
        rc = -1;
    } else if (slew_temp_dir_add_(r->tmp, msg, msglen) != 0) {
        rmdir(r->tmp);
        rc = -1;
    }
    slew_signals_release_(&held);
    if (rc != 0) {
        free(r->tmp);
        r->tmp = NULL;
    }
    return rc;
}

slew_outdir *slew_outdir_open(const char *dir, char *msg, size_t msglen)
{
    if (!dir || !*dir)
        return slew_msg_(msg, msglen, "no directory name"), NULL;
    slew_outdir *r = calloc(1, sizeof *r);
    if (!r || !(r->dir = strdup(dir))) {
        slew_msg_(msg, msglen, "out of memory");
        free(r);
        return NULL;
    }
    /* "out/report/" and "out/report" are the same directory; the
     * temporary sibling needs the name without the slash. */
    size_t l = strlen(r->dir);
    while (l > 1 && r->dir[l - 1] == '/')
        r->dir[--l] = '\0';
    if (outdir_prepare(r, msg, msglen) != 0) {
        outdir_free(r);
        return NULL;
    }
    return r;
}

const char *slew_outdir_tmp(const slew_outdir *r)
{
    return r ? r->tmp : NULL;
}

void slew_outdir_untmp(const slew_outdir *r, char *msg, size_t len)
{
    char *hit = r && msg ? strstr(msg, r->tmp) : NULL;
    if (!hit)
        return;
    char *rest = strdup(hit + strlen(r->tmp));
    if (!rest)
        return;
    snprintf(hit, len - (size_t)(hit - msg), "%s%s", r->dir, rest);
    free(rest);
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
        char *p = slew_asprintf_("%s/%s", dir, e->d_name);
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
static int commit_held(slew_outdir *r, char *msg, size_t msglen)
{
    publish_perms(r->tmp);
    if (write_manifest(r, msg, msglen) != 0 ||
        check_target(r->dir, r->real, msg, msglen) != 0)
        return -1;
    struct stat sb;
    if (lstat(r->real, &sb) != 0) {
        if (rename(r->tmp, r->real) == 0) {
            slew_temp_dir_forget_(r->real);
            return 0;
        }
        slew_msg_(msg, msglen, "cannot write '%s': %s", r->dir, strerror(errno));
        return -1;
    }
    if (renameat2(AT_FDCWD, r->tmp, AT_FDCWD, r->real, RENAME_EXCHANGE) ==
        0) {
        slew_temp_dir_forget_(r->tmp);
        slew_temp_dir_forget_(r->real);
        remove_report(r->tmp, msg, msglen); /* now the old report */
        return 0;
    }
    char *old = slew_asprintf_("%s.old-XXXXXX", r->real);
    if (!old || !mkdtemp(old)) {
        slew_msg_(msg, msglen, "cannot replace '%s': %s", r->dir,
                  old ? strerror(errno) : "out of memory");
        free(old);
        return -1;
    }
    if (rename(r->real, old) != 0) {
        slew_msg_(msg, msglen, "cannot replace '%s': %s", r->dir, strerror(errno));
        rmdir(old);
        free(old);
        return -1;
    }
    if (rename(r->tmp, r->real) != 0) {
        int e = errno;
        if (rename(old, r->real) != 0)
            rmdir(old);
        slew_msg_(msg, msglen, "cannot write '%s': %s", r->dir, strerror(e));
        free(old);
        return -1;
    }
    slew_temp_dir_forget_(r->tmp);
    slew_temp_dir_forget_(r->real);
    remove_report(old, msg, msglen);
    free(old);
    return 0;
}

slew_status slew_outdir_commit(slew_outdir *r, char *msg, size_t msglen)
{
    if (msg && msglen)
        msg[0] = '\0';
    if (!r)
        return SLEW_ERR_ARG;
    sigset_t held;
    slew_signals_hold_(&held);
    int rc = commit_held(r, msg, msglen);
    if (rc != 0) {
        rm_tree(r->tmp);
        slew_temp_dir_forget_(r->tmp);
    }
    slew_signals_release_(&held);
    outdir_free(r);
    return rc == 0 ? SLEW_OK : SLEW_ERR_IO;
}

void slew_outdir_abort(slew_outdir *r)
{
    if (r && r->tmp) {
        rm_tree(r->tmp);
        slew_temp_dir_forget_(r->tmp);
    }
    outdir_free(r);
}
