/* The text grammar of a sweep's specification (slew_sweep.h): grid axes
 * KEY=FROM:TO:N[:log], distributions KEY=normal(MU,SD), the computed
 * columns and the output format. Errors are one line in the caller's
 * buffer, naming the option of `slew sweep` the text comes from. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slew_io.h"
#include "slew_sweep.h"

static slew_status say(char *msg, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static slew_status say(char *msg, size_t len, const char *fmt, ...)
{
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, len, fmt, ap);
        va_end(ap);
    }
    return SLEW_ERR_ARG;
}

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
        return say(msg, len, "--vary: no sweep or text");
    if (strlen(spec) > SPEC_MAX)
        return say(msg, len, expected, spec);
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
        return say(msg, len, expected, spec);
    slew_status st = slew_sweep_grid(sw, key, from, to, n, lg);
    if (st == SLEW_ERR_RANGE)
        return say(msg, len, "--vary: more than %zu points in all",
                   (size_t)SLEW_SWEEP_MAX_POINTS);
    if (st != SLEW_OK)
        return say(msg, len, "--vary %s: %s", spec,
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
        return say(msg, len, "--dist: no sweep or text");
    if (strlen(spec) > SPEC_MAX)
        return say(msg, len, expected, spec);
    strcpy(buf, spec);
    /* NAME(A,B): a run of lowercase letters, then the two numbers */
    char *open = split_key(buf, &name)
                     ? name + strspn(name, "abcdefghijklmnopqrstuvwxyz")
                     : NULL;
    char *comma = open && *open == '(' ? strchr(open, ',') : NULL;
    size_t tail = comma ? strlen(comma) : 0;
    double a, b;
    if (!comma || open == name || comma[tail - 1] != ')')
        return say(msg, len, expected, spec);
    *open = *comma = comma[tail - 1] = '\0';
    if (!number(open + 1, &a) || !number(comma + 1, &b))
        return say(msg, len, expected, spec);
    if (slew_system_key_lookup(buf, &key, msg, len) != SLEW_OK)
        return SLEW_ERR_ARG;
    for (size_t i = 0; i < sizeof dists / sizeof dists[0]; i++) {
        if (strcmp(name, dists[i].name) != 0)
            continue;
        if (slew_sweep_dist(sw, key, dists[i].kind, a, b) != SLEW_OK)
            return say(msg, len, "--dist %s: %s", spec,
                       dists[i].kind == SLEW_DIST_UNIFORM
                           ? "needs A < B, finite"
                           : "needs SD > 0, finite, and a key given once");
        return SLEW_OK;
    }
    return say(msg, len, "--dist %s: unknown distribution '%s' (normal, "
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
        return say(msg, len, "--compute: no list");
    if (!*list)
        return say(msg, len, "--compute: empty list");
    unsigned bits = 0;
    size_t k = 1;
    for (const char *p = list;; k++) {
        size_t n = strcspn(p, ",");
        if (n == 0)
            return say(msg, len, "--compute: empty item %zu in '%s'", k, list);
        size_t i = 0;
        while (i < sizeof items / sizeof items[0] &&
               !(strlen(items[i].name) == n &&
                 strncmp(p, items[i].name, n) == 0))
            i++;
        if (i == sizeof items / sizeof items[0])
            return say(msg, len, "--compute: unknown item '%.*s' (derived, "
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
        return say(msg, len, "no list");
    *n = 0;
    if (!*list)
        return say(msg, len, "empty list");
    /* the items' emptiness first, then their count, then each key */
    size_t items = 0;
    for (const char *p = list;; p += strcspn(p, ",") + 1) {
        items++;
        if (strcspn(p, ",") == 0)
            return say(msg, len, "empty item %zu in '%s'", items, list);
        if (!p[strcspn(p, ",")])
            break;
    }
    if (items > max)
        return say(msg, len, "%zu keys, at most %zu", items, max);
    const char *p = list;
    for (size_t k = 0; k < items; k++) {
        size_t w = strcspn(p, ",");
        char *name = strndup(p, w);
        if (!name)
            return say(msg, len, "out of memory");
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
