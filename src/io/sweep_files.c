/* The files and texts of a sweep (slew_sweep.h): a table of sample points
 * (CSV, a header of keys), the joining of shard outputs, and the grammar
 * of its specification (grid axes KEY=FROM:TO:N[:log], distributions
 * KEY=normal(MU,SD), the computed columns, the output format, key lists).
 * Errors are one line in the caller's buffer; the texts name the option
 * of `slew sweep` they come from. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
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

/* ---------------------------------------------------------------------- */
/* The specification in text                                               */

/* Longest specification text (a key name and a few numbers). */
enum { SPEC_MAX = 255 };

/* A number of slew_number_parse's grammar within +-1e308. */
static int number(const char *text, double *v)
{
    return slew_number_parse(text, v) == SLEW_OK && fabs(*v) <= 1e308;
}

/* A count: decimal digits (a leading + allowed) in [1, SLEW_SWEEP_MAX_POINTS]. */
static int count(const char *text, size_t *n)
{
    const char *p = text + (*text == '+');
    size_t digits = strspn(p, "0123456789");
    if (digits == 0 || p[digits] != '\0' || digits > 15)
        return 0;
    unsigned long long v = strtoull(p, NULL, 10);
    *n = (size_t)v;
    return v >= 1 && v <= SLEW_SWEEP_MAX_POINTS;
}

/* Splits copy (a writable "KEY=REST") at its first '=': REST in *rest,
 * or NULL without one. */
static char *split_key(char *copy, char **rest)
{
    char *eq = strchr(copy, '=');
    if (eq)
        *eq = '\0';
    return *rest = eq ? eq + 1 : NULL;
}

slew_status slew_sweep_grid_parse(slew_sweep *sw, const char *spec, char *msg,
                                  size_t len)
{
    static const char expected[] = "--vary %s: expected KEY=FROM:TO:N[:log]";
    char buf[SPEC_MAX + 1], *rest;
    size_t key;
    if (!sw || !spec)
        return say(msg, len, SLEW_ERR_ARG, "--vary: no sweep or text");
    if (strlen(spec) > SPEC_MAX)
        return say(msg, len, SLEW_ERR_ARG, expected, spec);
    strcpy(buf, spec);
    if (split_key(buf, &rest) &&
        slew_system_key_lookup(buf, &key, msg, len) != SLEW_OK)
        return SLEW_ERR_ARG;
    char *f[5] = {0};
    int nf = 0;
    for (char *p = rest; nf < 5 && p; nf++) {
        f[nf] = p;
        if ((p = strchr(p, ':')))
            *p++ = '\0';
    }
    double from, to;
    size_t n;
    int lg = nf == 4 && strcmp(f[3], "log") == 0;
    if (!rest || (nf != 3 && !lg) || !number(f[0], &from) ||
        !number(f[1], &to) || !count(f[2], &n))
        return say(msg, len, SLEW_ERR_ARG, expected, spec);
    slew_status st = slew_sweep_grid(sw, key, from, to, n, lg);
    if (st == SLEW_ERR_RANGE)
        return say(msg, len, SLEW_ERR_ARG, "--vary: more than %zu points in all",
                   (size_t)SLEW_SWEEP_MAX_POINTS);
    if (st != SLEW_OK)
        return say(msg, len, SLEW_ERR_ARG, "--vary %s: %s", spec,
                   lg && !(from > 0 && to > 0)
                       ? "a log axis needs FROM, TO > 0"
                       : "key given twice, or mixed with --samples or "
                         "--monte-carlo");
    return SLEW_OK;
}

slew_status slew_sweep_dist_parse(slew_sweep *sw, const char *spec, char *msg,
                                  size_t len)
{
    static const char expected[] = "--dist %s: expected KEY=normal(MU,SD), "
                                   "uniform(A,B) or lognormal(MU,SD)";
    static const struct {
        const char *name;
        slew_dist_kind kind;
    } dists[] = {{"normal", SLEW_DIST_NORMAL},
                 {"uniform", SLEW_DIST_UNIFORM},
                 {"lognormal", SLEW_DIST_LOGNORMAL}};
    char buf[SPEC_MAX + 1], *name;
    size_t key;
    if (!sw || !spec)
        return say(msg, len, SLEW_ERR_ARG, "--dist: no sweep or text");
    if (strlen(spec) > SPEC_MAX)
        return say(msg, len, SLEW_ERR_ARG, expected, spec);
    strcpy(buf, spec);
    /* NAME(A,B): a run of lowercase letters, then the two numbers */
    char *open = split_key(buf, &name)
                     ? name + strspn(name, "abcdefghijklmnopqrstuvwxyz")
                     : NULL;
    char *comma = open && *open == '(' ? strchr(open, ',') : NULL;
    size_t tail = comma ? strlen(comma) : 0;
    double a, b;
    if (!comma || open == name || comma[tail - 1] != ')')
        return say(msg, len, SLEW_ERR_ARG, expected, spec);
    *open = *comma = comma[tail - 1] = '\0';
    if (!number(open + 1, &a) || !number(comma + 1, &b))
        return say(msg, len, SLEW_ERR_ARG, expected, spec);
    if (slew_system_key_lookup(buf, &key, msg, len) != SLEW_OK)
        return SLEW_ERR_ARG;
    for (size_t i = 0; i < sizeof dists / sizeof dists[0]; i++) {
        if (strcmp(name, dists[i].name) != 0)
            continue;
        if (slew_sweep_dist(sw, key, dists[i].kind, a, b) != SLEW_OK)
            return say(msg, len, SLEW_ERR_ARG, "--dist %s: %s", spec,
                       dists[i].kind == SLEW_DIST_UNIFORM
                           ? "needs A < B, finite"
                           : "needs SD > 0, finite, and a key given once");
        return SLEW_OK;
    }
    return say(msg, len, SLEW_ERR_ARG, "--dist %s: unknown distribution '%s' (normal, "
               "uniform, lognormal)", spec, name);
}

slew_status slew_sweep_what_parse(const char *list, unsigned *what, char *msg,
                                  size_t len)
{
    static const struct {
        const char *name;
        slew_sweep_what bit;
    } items[] = {{"derived", SLEW_SWEEP_DERIVED},
                 {"poles", SLEW_SWEEP_POLES},
                 {"compare", SLEW_SWEEP_COMPARE},
                 {"metrics", SLEW_SWEEP_METRICS}};
    if (!list || !what)
        return say(msg, len, SLEW_ERR_ARG, "--compute: no list");
    if (!*list)
        return say(msg, len, SLEW_ERR_ARG, "--compute: empty list");
    unsigned bits = 0;
    size_t k = 1;
    for (const char *p = list;; k++) {
        size_t n = strcspn(p, ",");
        if (n == 0)
            return say(msg, len, SLEW_ERR_ARG, "--compute: empty item %zu in '%s'", k, list);
        size_t i = 0;
        while (i < sizeof items / sizeof items[0] &&
               !(strlen(items[i].name) == n &&
                 strncmp(p, items[i].name, n) == 0))
            i++;
        if (i == sizeof items / sizeof items[0])
            return say(msg, len, SLEW_ERR_ARG, "--compute: unknown item '%.*s' (derived, "
                       "poles, compare, metrics)", (int)(n < 1000 ? n : 1000), p);
        bits |= items[i].bit;
        if (!p[n])
            break;
        p += n + 1;
    }
    *what = bits;
    return SLEW_OK;
}

slew_status slew_sweep_format_parse(const char *name, slew_sweep_format *fmt)
{
    if (!name || !fmt)
        return SLEW_ERR_ARG;
    if (strcmp(name, "csv") == 0)
        *fmt = SLEW_SWEEP_CSV;
    else if (strcmp(name, "jsonl") == 0)
        *fmt = SLEW_SWEEP_JSONL;
    else
        return SLEW_ERR_ARG;
    return SLEW_OK;
}

slew_status slew_system_keys_parse(const char *list, size_t max, size_t *keys,
                                   size_t *n,
                                   char (*names)[SLEW_SYSTEM_KEY_SPELLING],
                                   char *msg, size_t len)
{
    if (!list || !keys || !n)
        return say(msg, len, SLEW_ERR_ARG, "no list");
    *n = 0;
    if (!*list)
        return say(msg, len, SLEW_ERR_ARG, "empty list");
    /* the items' emptiness first, then their count, then each key */
    size_t items = 0;
    for (const char *p = list;; p += strcspn(p, ",") + 1) {
        items++;
        if (strcspn(p, ",") == 0)
            return say(msg, len, SLEW_ERR_ARG, "empty item %zu in '%s'", items, list);
        if (!p[strcspn(p, ",")])
            break;
    }
    if (items > max)
        return say(msg, len, SLEW_ERR_ARG, "%zu keys, at most %zu", items, max);
    const char *p = list;
    for (size_t k = 0; k < items; k++) {
        size_t w = strcspn(p, ",");
        char *name = strndup(p, w);
        if (!name)
            return say(msg, len, SLEW_ERR_ARG, "out of memory");
        slew_status st = slew_system_key_lookup(name, &keys[k], msg, len);
        if (st == SLEW_OK && names)
            snprintf(names[k], SLEW_SYSTEM_KEY_SPELLING, "%.*s",
                     SLEW_SYSTEM_KEY_SPELLING - 1, name);
        free(name);
        if (st != SLEW_OK)
            return st;
        p += w + 1;
    }
    *n = items;
    return SLEW_OK;
}

/* A fit prints the spellings slew_system_keys_parse keeps. */
_Static_assert(sizeof((slew_fit_param *)0)->name == SLEW_SYSTEM_KEY_SPELLING,
               "slew_fit_param.name holds a key's spelling");
