/* The files of a sweep: a table of sample points (CSV, a header of keys)
 * and the joining of shard outputs (slew_sweep.h). Errors are one line in
 * the caller's buffer. */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slew_io.h"
#include "slew_sweep.h"

static slew_status say(char *msg, size_t len, slew_status st, const char *fmt,
                       ...) __attribute__((format(printf, 4, 5)));

static slew_status say(char *msg, size_t len, slew_status st, const char *fmt,
                       ...)
{
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, len, fmt, ap);
        va_end(ap);
    }
    return st;
}

slew_status slew_system_key_lookup(const char *name, size_t *key, char *msg,
                                   size_t len)
{
    slew_status st = slew_system_key_find(name, key);
    if (st == SLEW_ERR_RANGE)
        return say(msg, len, SLEW_ERR_ARG, "'%s' names more than one key; give "
                   "section.key (e.g. hub.inertia or payload.inertia)", name);
    if (st != SLEW_OK)
        return say(msg, len, SLEW_ERR_ARG, "'%s' is not a system key "
                   "(beam.length, beam.EI, servo.Kp, payload.mass, ...)", name);
    return SLEW_OK;
}

slew_status slew_sweep_samples_read(slew_sweep *sw, const char *path,
                                    char *msg, size_t len)
{
    FILE *fp = path ? fopen(path, "r") : NULL;
    if (!fp)
        return say(msg, len, SLEW_ERR_IO, "%s: %s", path ? path : "(null)",
                   strerror(errno));
    char line[4096];
    size_t keys[SLEW_SWEEP_MAX_KEYS], nk = 0, np = 0, cap = 0;
    double *v = NULL;
    slew_status st = SLEW_OK;
    int lineno = 0;
    while (st == SLEW_OK && fgets(line, sizeof line, fp)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(fp)) {
            st = say(msg, len, SLEW_ERR_PARSE, "%s:%d: line too long", path,
                     lineno);
            break;
        }
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        int header = nk == 0;
        if (!header && np == cap) {
            cap = cap ? 2 * cap : 256;
            double *nv = realloc(v, cap * nk * sizeof *v);
            if (!nv) {
                st = say(msg, len, SLEW_ERR_NOMEM, "out of memory");
                break;
            }
            v = nv;
        }
        size_t nf = 0;
        char *save = NULL;
        for (char *t = strtok_r(line, ",", &save); t && st == SLEW_OK;
             t = strtok_r(NULL, ",", &save)) {
            while (isspace((unsigned char)*t))
                t++;
            if (header) {
                if (nf == SLEW_SWEEP_MAX_KEYS)
                    st = say(msg, len, SLEW_ERR_PARSE, "%s: more than %d keys",
                             path, SLEW_SWEEP_MAX_KEYS);
                else
                    st = slew_system_key_lookup(t, &keys[nf], msg, len);
            } else if (nf >= nk) {
                st = say(msg, len, SLEW_ERR_PARSE,
                         "%s:%d: more values than keys", path, lineno);
            } else if (slew_number_parse(t, &v[np * nk + nf]) != SLEW_OK) {
                st = say(msg, len, SLEW_ERR_PARSE,
                         "%s:%d: '%s' is not a number", path, lineno, t);
            }
            nf++;
        }
        if (st != SLEW_OK)
            break;
        if (header)
            nk = nf;
        else if (nf != nk)
            st = say(msg, len, SLEW_ERR_PARSE, "%s:%d: %zu values for %zu keys",
                     path, lineno, nf, nk);
        else
            np++;
    }
    fclose(fp);
    if (st == SLEW_OK && np == 0)
        st = say(msg, len, SLEW_ERR_PARSE, "%s: no points (a header row of "
                 "keys, then one row of numbers per point)", path);
    if (st == SLEW_OK && slew_sweep_samples(sw, keys, nk, v, np) != SLEW_OK)
        st = say(msg, len, SLEW_ERR_ARG, "%s: a key repeated in the header",
                 path);
    free(v);
    return st;
}

/* ---------------------------------------------------------------------- */
/* Joining shards                                                          */

typedef struct {
    const char *path;
    FILE *fp;
    size_t points, first, count, si, sn;
    char header[65536]; /* 2 x 1000 pole columns fit */
} shard;

static slew_status open_shard(shard *s, char *msg, size_t len)
{
    s->fp = fopen(s->path, "r");
    if (!s->fp)
        return say(msg, len, SLEW_ERR_IO, "%s: %s", s->path, strerror(errno));
    char line[512];
    if (!fgets(line, sizeof line, s->fp) ||
        sscanf(line, "# slew sweep: points=%zu first=%zu count=%zu shard=%zu/%zu",
               &s->points, &s->first, &s->count, &s->si, &s->sn) != 5)
        return say(msg, len, SLEW_ERR_PARSE, "%s: not the CSV output of slew "
                   "sweep (no '# slew sweep:' head)", s->path);
    if (!fgets(s->header, sizeof s->header, s->fp) ||
        strncmp(s->header, "point,", 6) != 0 || !strchr(s->header, '\n'))
        return say(msg, len, SLEW_ERR_PARSE, "%s: no header row (or one longer "
                   "than %zu characters)", s->path, sizeof s->header);
    return SLEW_OK;
}

static int cmp_first(const void *a, const void *b)
{
    const shard *x = a, *y = b;
    return (x->first > y->first) - (x->first < y->first);
}

/* Every row of every shard checked: the points follow one another, the
 * shards belong to one sweep and cover it. */
static slew_status check_shards(shard *sh, size_t n, char *msg, size_t len)
{
    qsort(sh, n, sizeof *sh, cmp_first);
    size_t next = 0;
    for (size_t i = 0; i < n; i++) {
        if (sh[i].points != sh[0].points || strcmp(sh[i].header, sh[0].header))
            return say(msg, len, SLEW_ERR_ARG, "%s: a different sweep (points "
                       "or columns differ from %s)", sh[i].path, sh[0].path);
        if (sh[i].first != next) {
            int gap = next < sh[i].first;
            return say(msg, len, SLEW_ERR_ARG, "points %zu..%zu %s",
                       gap ? next : sh[i].first,
                       (gap ? sh[i].first : next) - 1,
                       gap ? "are missing" : "appear twice");
        }
        next = sh[i].first + sh[i].count;
    }
    if (next != sh[0].points)
        return say(msg, len, SLEW_ERR_ARG, "points %zu..%zu are missing", next,
                   sh[0].points - 1);
    char *line = NULL;
    size_t cap = 0;
    slew_status st = SLEW_OK;
    for (size_t i = 0; i < n && st == SLEW_OK; i++) {
        size_t rows = 0, expect = sh[i].first;
        while (st == SLEW_OK && getline(&line, &cap, sh[i].fp) > 0) {
            char *end;
            errno = 0;
            unsigned long long p = strtoull(line, &end, 10);
            if (errno || *end != ',' || p != expect || !strchr(line, '\n'))
                st = say(msg, len, SLEW_ERR_PARSE, "%s: row %zu is not point "
                         "%zu (a cut or edited file?)", sh[i].path, rows + 1,
                         expect);
            rows++;
            expect++;
        }
        if (st == SLEW_OK && rows != sh[i].count)
            st = say(msg, len, SLEW_ERR_PARSE, "%s: %zu rows, its head says %zu "
                     "(an unfinished shard?)", sh[i].path, rows, sh[i].count);
    }
    free(line);
    return st;
}

slew_status slew_sweep_merge(FILE *out, const char *const *paths, size_t n,
                             char *msg, size_t len)
{
    if (!paths || n == 0)
        return say(msg, len, SLEW_ERR_ARG, "no files given");
    shard *sh = calloc(n, sizeof *sh);
    if (!sh)
        return say(msg, len, SLEW_ERR_NOMEM, "out of memory");
    slew_status st = SLEW_OK;
    for (size_t i = 0; i < n && st == SLEW_OK; i++) {
        sh[i].path = paths[i];
        st = open_shard(&sh[i], msg, len);
    }
    if (st == SLEW_OK)
        st = check_shards(sh, n, msg, len);
    if (st == SLEW_OK && out) {
        fprintf(out, "# slew sweep: points=%zu first=0 count=%zu shard=1/1\n",
                sh[0].points, sh[0].points);
        fputs(sh[0].header, out);
        char *line = NULL;
        size_t cap = 0;
        for (size_t i = 0; i < n; i++) {
            rewind(sh[i].fp);
            for (int skip = 0; skip < 2; skip++)
                if (getline(&line, &cap, sh[i].fp) <= 0)
                    break;
            while (getline(&line, &cap, sh[i].fp) > 0)
                fputs(line, out);
        }
        free(line);
        if (ferror(out))
            st = say(msg, len, SLEW_ERR_IO, "write error");
    }
    for (size_t i = 0; i < n; i++)
        if (sh[i].fp)
            fclose(sh[i].fp);
    free(sh);
    return st;
}
