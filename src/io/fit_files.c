/* The files of a fit (slew_fit.h): measured responses read from CSV, the
 * result written as a table or JSON, the start file rewritten with the
 * fitted values, and the plot's gnuplot commands. */
#include <complex.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "slew_fit.h"
#include "slew_io.h"
#include "slew_sweep.h"
#include "numcheck.h"
#include "write_internal.h"

/* Longest line of a data or system file read here. */
#define LINE_MAX_CHARS 4096

/* ---------------------------------------------------------------------- */
/* Messages                                                                */

static void msgf(char *msg, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* One line into msg; control characters (from the file) become '?'. */
static void msgf(char *msg, size_t len, const char *fmt, ...)
{
    if (!msg || len == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, len, fmt, ap);
    va_end(ap);
    for (char *c = msg; *c; c++)
        if (iscntrl((unsigned char)*c))
            *c = '?';
}

/* ---------------------------------------------------------------------- */
/* CSV                                                                     */

typedef struct {
    FILE *fp;
    const char *path;
    int line;
    char buf[LINE_MAX_CHARS + 2];
} line_reader;

/* The next line without its end (CR LF or LF) into r->buf: 1, 0 at the
 * end, -1 on error (msg set). */
static int next_line(line_reader *r, char *msg, size_t len)
{
    size_t n = 0;
    int c;
    errno = 0;
    while ((c = getc(r->fp)) != EOF && c != '\n') {
        if (c == '\0') {
            msgf(msg, len, "%s:%d: NUL byte in the line (not a text file?)",
                 r->path, r->line + 1);
            return -1;
        }
        if (n >= LINE_MAX_CHARS) {
            msgf(msg, len, "%s:%d: line too long (more than %d characters)",
                 r->path, r->line + 1, LINE_MAX_CHARS);
            return -1;
        }
        r->buf[n++] = (char)c;
    }
    if (c == EOF && ferror(r->fp)) {
        msgf(msg, len, "%s:%d: read error: %s", r->path, r->line + 1,
             strerror(errno));
        return -1;
    }
    if (n == 0 && c == EOF)
        return 0;
    if (n > 0 && r->buf[n - 1] == '\r')
        n--;
    r->buf[n] = '\0';
    r->line++;
    if (r->line == 1 && (unsigned char)r->buf[0] == 0xEF &&
        (unsigned char)r->buf[1] == 0xBB && (unsigned char)r->buf[2] == 0xBF)
        memmove(r->buf, r->buf + 3, n - 2); /* UTF-8 byte order mark */
    return 1;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* Splits s at commas into at most max trimmed cells; returns the count
 * (max + 1 when there are more). */
static size_t split(char *s, char **cell, size_t max)
{
    size_t n = 0;
    for (char *p = s;; ) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        if (n == max)
            return max + 1;
        cell[n++] = trim(p);
        if (!comma)
            return n;
        p = comma + 1;
    }
}

/* The next line that is neither blank nor a '#' comment. */
static int next_content(line_reader *r, char *msg, size_t len)
{
    int rc;
    while ((rc = next_line(r, msg, len)) == 1) {
        char *s = trim(r->buf);
        if (*s && *s != '#')
            return 1;
    }
    return rc;
}

enum { CSV_W_RE_IM, CSV_F_DB_DEG, CSV_TIME };

/* Reads the table of kind `kind` (its header checked) into out. */
static slew_status read_table(const char *path, int kind, slew_fit_file **out,
                              char *msg, size_t len)
{
    if (msg && len)
        msg[0] = '\0';
    if (!path || !out) {
        msgf(msg, len, "no data file given");
        return SLEW_ERR_ARG;
    }
    *out = NULL;
    line_reader r = {.fp = fopen(path, "r"), .path = path};
    if (!r.fp) {
        msgf(msg, len, "%s: cannot open: %s", path, strerror(errno));
        return SLEW_ERR_IO;
    }
    slew_fit_file *f = calloc(1, sizeof *f);
    slew_status st = SLEW_ERR_PARSE;
    size_t cap = 0;
    const char *names[3] = {NULL, NULL, NULL};
    int rc = next_content(&r, msg, len);
    if (rc < 0) {
        st = SLEW_ERR_IO;
        goto done;
    }
    if (!f) {
        st = SLEW_ERR_NOMEM;
        msgf(msg, len, "%s: out of memory", path);
        goto done;
    }
    const char *want = kind == CSV_TIME ? "'t,SIGNAL'"
                                        : "'w,re,im' or 'f_hz,mag_db,phase_deg'";
    if (rc == 0) {
        msgf(msg, len, "%s: empty file: expected a header line %s and data "
             "rows", path, want);
        goto done;
    }
    /* the header */
    char head[80];
    snprintf(head, sizeof head, "%s", trim(r.buf));
    char *cell[4];
    size_t nc = split(r.buf, cell, 3);
    double probe;
    if (nc >= 1 && slew_number_parse(cell[0], &probe) != SLEW_ERR_PARSE) {
        msgf(msg, len, "%s:%d: missing header: the first line must name the "
             "columns, %s", path, r.line, want);
        goto done;
    }
    int ncols = kind == CSV_TIME ? 2 : 3;
    if (kind == CSV_TIME) {
        if (nc != 2 || strcasecmp(cell[0], "t") != 0 || !*cell[1]) {
            msgf(msg, len, "%s:%d: header '%s' is not %s", path, r.line, head,
                 want);
            goto done;
        }
        snprintf(f->signal, sizeof f->signal, "%s", cell[1]);
        names[0] = "t";
        names[1] = f->signal;
    } else {
        static const char *const h[2][3] = {{"w", "re", "im"},
                                            {"f_hz", "mag_db", "phase_deg"}};
        int which = -1;
        for (int k = 0; k < 2 && nc == 3; k++)
            if (!strcasecmp(cell[0], h[k][0]) && !strcasecmp(cell[1], h[k][1]) &&
                !strcasecmp(cell[2], h[k][2]))
                which = k;
        if (which < 0) {
            msgf(msg, len, "%s:%d: header '%s' is not %s", path, r.line, head,
                 want);
            goto done;
        }
        kind = which == 0 ? CSV_W_RE_IM : CSV_F_DB_DEG;
        for (int k = 0; k < 3; k++)
            names[k] = h[which][k];
    }
    /* the rows */
    int prev_line = 0;
    double prev = 0; /* the previous row's first cell, as written */
    while ((rc = next_content(&r, msg, len)) == 1) {
        nc = split(r.buf, cell, 3);
        if (nc != (size_t)ncols) {
            msgf(msg, len, "%s:%d: column %zu: %s%zu cells, expected %d "
                 "(%s,%s%s%s)", path, r.line,
                 nc > (size_t)ncols ? (size_t)ncols + 1 : nc + 1,
                 nc > (size_t)ncols ? "more than " : "",
                 nc > (size_t)ncols ? (size_t)ncols : nc, ncols, names[0],
                 names[1], ncols > 2 ? "," : "", ncols > 2 ? names[2] : "");
            goto done;
        }
        double v[3];
        for (int c = 0; c < ncols; c++) {
            slew_status ps = slew_number_parse(cell[c], &v[c]);
            if (ps != SLEW_OK) {
                int word = !strcasecmp(cell[c], "nan") ||
                           !strcasecmp(cell[c], "inf") ||
                           !strcasecmp(cell[c], "-inf") ||
                           !strcasecmp(cell[c], "infinity");
                if (!*cell[c])
                    msgf(msg, len, "%s:%d: column %d (%s): empty cell", path,
                         r.line, c + 1, names[c]);
                else
                    msgf(msg, len, "%s:%d: column %d (%s): '%s' is %s", path,
                         r.line, c + 1, names[c], cell[c],
                         word                   ? "not a finite number"
                         : ps == SLEW_ERR_RANGE ? "out of range"
                                                : "not a number");
                goto done;
            }
        }
        if (kind != CSV_TIME && !(v[0] > 0)) {
            msgf(msg, len, "%s:%d: column 1 (%s): the frequency %s must be > 0",
                 path, r.line, names[0], cell[0]);
            goto done;
        }
        if (kind == CSV_TIME && !(v[0] >= 0)) {
            msgf(msg, len, "%s:%d: column 1 (t): the time %s must be >= 0",
                 path, r.line, cell[0]);
            goto done;
        }
        if (f->n > 0 && !(v[0] > prev)) {
            msgf(msg, len, "%s:%d: column 1 (%s): %s %s the previous row's "
                 "(line %d): the %s must be strictly ascending", path, r.line,
                 names[0], cell[0], v[0] == prev ? "repeats" :
                 "is below", prev_line,
                 kind == CSV_TIME ? "times" : "frequencies");
            goto done;
        }
        if (f->n == SLEW_FIT_MAX_POINTS) {
            msgf(msg, len, "%s:%d: more than %zu rows", path, r.line,
                 SLEW_FIT_MAX_POINTS);
            goto done;
        }
        if (f->n == cap) {
            cap = cap ? 2 * cap : 256;
            double *x = realloc(f->x, cap * sizeof *x);
            if (x)
                f->x = x;
            void *y = kind == CSV_TIME
                          ? realloc(f->y, cap * sizeof *f->y)
                          : (void *)realloc(f->H, cap * sizeof *f->H);
            if (y) {
                if (kind == CSV_TIME)
                    f->y = y;
                else
                    f->H = y;
            }
            if (!x || !y) {
                st = SLEW_ERR_NOMEM;
                msgf(msg, len, "%s: out of memory", path);
                goto done;
            }
        }
        if (kind == CSV_TIME) {
            f->x[f->n] = v[0];
            f->y[f->n] = v[1];
        } else if (kind == CSV_W_RE_IM) {
            f->x[f->n] = v[0];
            f->H[f->n] = CMPLX(v[1], v[2]);
        } else {
            double mag = pow(10.0, v[1] / 20.0), ph = v[2] * (M_PI / 180.0);
            if (!isfinite(mag) || !isfinite(2 * M_PI * v[0])) {
                msgf(msg, len, "%s:%d: column 2 (mag_db): %s dB is out of "
                     "range", path, r.line, cell[1]);
                goto done;
            }
            f->x[f->n] = 2 * M_PI * v[0];
            f->H[f->n] = CMPLX(mag * cos(ph), mag * sin(ph));
        }
        f->n++;
        prev = v[0];
        prev_line = r.line;
    }
    if (rc < 0) {
        st = SLEW_ERR_IO;
        goto done;
    }
    if (f->n < SLEW_FIT_MIN_POINTS) {
        msgf(msg, len, "%s:%d: %s: a fit needs at least %d data rows", path,
             prev_line ? prev_line : r.line,
             f->n ? "only one data row" : "no data rows", SLEW_FIT_MIN_POINTS);
        goto done;
    }
    st = SLEW_OK;
done:
    fclose(r.fp);
    if (st != SLEW_OK)
        slew_fit_file_free(&f);
    *out = f;
    return st;
}

slew_status slew_fit_read_frf(const char *path, slew_fit_file **out,
                              char *msg, size_t len)
{
    return read_table(path, CSV_W_RE_IM, out, msg, len);
}

slew_status slew_fit_read_time(const char *path, slew_fit_file **out,
                               char *msg, size_t len)
{
    return read_table(path, CSV_TIME, out, msg, len);
}

void slew_fit_file_free(slew_fit_file **f)
{
    if (!f || !*f)
        return;
    free((*f)->x);
    free((*f)->H);
    free((*f)->y);
    free(*f);
    *f = NULL;
}

/* ---------------------------------------------------------------------- */
/* The result                                                              */

/* The combination prod v_j^(dir_j) as text ("EI^0.707 rho^-0.707"; a
 * linear key enters as "+ 0.5 Kv"). */
static void combination_text(const slew_fit *f, const slew_fit_combination *c,
                             char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t j = 0; j < f->nfree && used < len; j++) {
        if (fabs(c->dir[j]) < 1e-3)
            continue;
        const slew_fit_param *q = &f->params[j];
        int n = q->log_scaled
                    ? snprintf(buf + used, len - used, "%s%s^%.3g",
                               used ? " " : "", q->name, c->dir[j])
                    : snprintf(buf + used, len - used, "%s%+.3g %s",
                               used ? " " : "", c->dir[j], q->name);
        if (n < 0)
            return;
        used += (size_t)n;
    }
}

static slew_status write_table(FILE *fp, const slew_fit *f)
{
    fprintf(fp, "Fit of the %s %s to %zu measured %s (%zu residuals)\n",
            f->time_domain && !f->exact_poles ? "servo model's" : "exact",
            slew_output_name(f->output),
            f->time_domain ? f->points : f->points / 2,
            f->time_domain ? "samples" : "frequencies", f->points);
    fprintf(fp, "%s after %zu iterations%s; residual rms %.4g (start %.4g); "
                "Jacobian rcond %.3g\n\n",
            f->converged ? "converged" : "NOT converged", f->iterations,
            f->global_step ? " (after a coarse global step)" : "",
            f->residual_rms, f->start_rms, f->rcond);
    fprintf(fp, "%-18s %15s %15s %13s %10s\n", "key", "start", "fitted",
            "stderr", "rel");
    for (size_t j = 0; j < f->nfree; j++) {
        const slew_fit_param *q = &f->params[j];
        fprintf(fp, "%-18s %15.8g %15.8g ", q->name, q->start, q->value);
        if (q->have_stderr && q->value != 0)
            fprintf(fp, "%13.4g %9.3g%%\n", q->stderr_,
                    100 * q->stderr_ / fabs(q->value));
        else if (q->have_stderr)
            fprintf(fp, "%13.4g %10s\n", q->stderr_, "");
        else
            fprintf(fp, "%24s\n", "unidentifiable");
    }
    if (f->nfree > 1) {
        fprintf(fp, "\nCorrelation\n%-18s", "");
        for (size_t b = 0; b < f->nfree; b++)
            fprintf(fp, " %9.9s", f->params[b].name);
        fputc('\n', fp);
        for (size_t a = 0; a < f->nfree; a++) {
            fprintf(fp, "%-18s", f->params[a].name);
            for (size_t b = 0; b < f->nfree; b++)
                fprintf(fp, " %9.4f", f->correlation[a * f->nfree + b]);
            fputc('\n', fp);
        }
    }
    for (size_t i = 0; i < f->nunidentifiable; i++) {
        char buf[256];
        combination_text(f, &f->unidentifiable[i], buf, sizeof buf);
        char se[32];
        if (f->unidentifiable[i].se >= 1e300)
            snprintf(se, sizeof se, "unbounded");
        else
            snprintf(se, sizeof se, "%.3g", f->unidentifiable[i].se);
        fprintf(fp, "\nUnidentifiable: the data do not fix %s (singular "
                    "value ratio %.3g, standard error %s in the scaled "
                    "coordinates); fix one of its keys\n",
                buf, f->unidentifiable[i].rcond, se);
    }
    return slew_write_status_(fp);
}

static slew_status write_json(FILE *fp, const slew_fit *f)
{
    json_t *root = json_object(), *params = json_object(),
           *se = json_object(), *start = json_object(), *corr = json_array(),
           *unid = json_array();
    int bad = !root || !params || !se || !start || !corr || !unid;
    for (size_t j = 0; j < f->nfree && !bad; j++) {
        const slew_fit_param *q = &f->params[j];
        json_t *row = slew_json_array_(&f->correlation[j * f->nfree],
                                       f->nfree, 1);
        bad = json_object_set_new(params, q->name, slew_json_real_(q->value)) ||
              json_object_set_new(se, q->name,
                                  q->have_stderr ? slew_json_real_(q->stderr_)
                                                 : json_null()) ||
              json_object_set_new(start, q->name, slew_json_real_(q->start)) ||
              json_array_append_new(corr, row) || !row;
    }
    for (size_t i = 0; i < f->nunidentifiable && !bad; i++) {
        const slew_fit_combination *c = &f->unidentifiable[i];
        /* each appended first, so that its parent owns it */
        json_t *o = json_object(), *comb = json_object();
        bad = !o || json_array_append_new(unid, o) || !comb ||
              json_object_set_new(o, "combination", comb);
        for (size_t j = 0; j < f->nfree && !bad; j++)
            bad = json_object_set_new(comb, f->params[j].name,
                                      slew_json_real_(c->dir[j]));
        bad = bad ||
              json_object_set_new(o, "rcond", slew_json_real_(c->rcond)) ||
              json_object_set_new(o, "stderr", slew_json_real_(c->se));
    }
    bad = bad || json_object_set(root, "params", params) ||
          json_object_set(root, "stderr", se) ||
          json_object_set(root, "correlation", corr) ||
          json_object_set_new(root, "residual_rms",
                              slew_json_real_(f->residual_rms)) ||
          json_object_set_new(root, "iterations",
                              json_integer((json_int_t)f->iterations)) ||
          json_object_set_new(root, "converged", json_boolean(f->converged)) ||
          json_object_set(root, "start", start) ||
          json_object_set(root, "unidentifiable", unid) ||
          json_object_set_new(root, "start_residual_rms",
                              slew_json_real_(f->start_rms)) ||
          json_object_set_new(root, "global_step",
                              json_boolean(f->global_step)) ||
          json_object_set_new(root, "rcond", slew_json_real_(f->rcond)) ||
          json_object_set_new(root, "points",
                              json_integer((json_int_t)f->points)) ||
          json_object_set_new(root, "output",
                              json_string(slew_output_name(f->output))) ||
          json_object_set_new(root, "domain",
                              json_string(f->time_domain ? "time"
                                                         : "frequency"));
    json_decref(params);
    json_decref(se);
    json_decref(start);
    json_decref(corr);
    json_decref(unid);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_fit(FILE *fp, const slew_fit *f, slew_format fmt)
{
    if (!fp || !f)
        return SLEW_ERR_ARG;
    return fmt == SLEW_FORMAT_JSON ? write_json(fp, f) : write_table(fp, f);
}

/* ---------------------------------------------------------------------- */
/* The fitted system file                                                  */

typedef struct {
    char **line;
    size_t n, cap;
} lines;

static int lines_add(lines *L, const char *s)
{
    if (L->n == L->cap) {
        size_t cap = L->cap ? 2 * L->cap : 64;
        char **p = realloc(L->line, cap * sizeof *p);
        if (!p)
            return -1;
        L->line = p;
        L->cap = cap;
    }
    return (L->line[L->n] = strdup(s)) ? (int)(L->n++, 0) : -1;
}

static void lines_free(lines *L)
{
    for (size_t i = 0; i < L->n; i++)
        free(L->line[i]);
    free(L->line);
}

/* The section name of a header line ("[beam]  # x" -> "beam") into buf,
 * or 0 if the line is none. */
static int section_of(const char *line, char *buf, size_t len)
{
    while (*line == ' ' || *line == '\t')
        line++;
    if (*line != '[')
        return 0;
    const char *close = strchr(line, ']');
    if (!close)
        return 0;
    snprintf(buf, len, "%.*s", (int)(close - line - 1), line + 1);
    char *t = trim(buf);
    memmove(buf, t, strlen(t) + 1);
    return 1;
}

/* Whether line sets `key` ("  EI = 0.28   # x"): the offsets of its value
 * [*v0, *v1) in the line. */
static int key_of(const char *line, const char *key, size_t *v0, size_t *v1)
{
    const char *p = line;
    while (*p == ' ' || *p == '\t')
        p++;
    size_t kl = strlen(key);
    if (strncasecmp(p, key, kl) != 0)
        return 0;
    const char *q = p + kl;
    while (*q == ' ' || *q == '\t')
        q++;
    if (*q != '=' && *q != ':')
        return 0;
    q++;
    while (*q == ' ' || *q == '\t')
        q++;
    const char *e = q;
    while (*e && *e != '#' && *e != ';')
        e++;
    while (e > q && (e[-1] == ' ' || e[-1] == '\t'))
        e--;
    *v0 = (size_t)(q - line);
    *v1 = (size_t)(e - line);
    return 1;
}

/* Keys of a section that stand for a fitted key when it is absent (EI
 * given as E and I, rho as density and area). */
static const char *alternative(const char *sec, const char *key, int which)
{
    if (strcasecmp(sec, "beam") == 0 && strcasecmp(key, "EI") == 0)
        return which ? "I" : "E";
    if (strcasecmp(sec, "beam") == 0 && strcasecmp(key, "rho") == 0)
        return which ? "area" : "density";
    return NULL;
}

slew_status slew_fit_update_ini(FILE *fp, const char *path, const slew_fit *f,
                                char *msg, size_t len)
{
    if (msg && len)
        msg[0] = '\0';
    if (!fp || !path || !f)
        return SLEW_ERR_ARG;
    line_reader r = {.fp = fopen(path, "r"), .path = path};
    if (!r.fp) {
        msgf(msg, len, "%s: cannot open: %s", path, strerror(errno));
        return SLEW_ERR_IO;
    }
    lines L = {0};
    slew_status st = SLEW_OK;
    int rc;
    while ((rc = next_line(&r, msg, len)) == 1)
        if (lines_add(&L, r.buf) != 0) {
            rc = -2;
            break;
        }
    fclose(r.fp);
    if (rc != 0) {
        if (rc == -2)
            msgf(msg, len, "%s: out of memory", path);
        lines_free(&L);
        return rc == -2 ? SLEW_ERR_NOMEM : SLEW_ERR_IO;
    }
    /* where each fitted key is: its line, or the last line of its
     * section (to insert after), or nowhere */
    size_t at[SLEW_FIT_MAX_FREE], sec_end[SLEW_FIT_MAX_FREE];
    char sec[SLEW_FIT_MAX_FREE][32], key[SLEW_FIT_MAX_FREE][32];
    for (size_t j = 0; j < f->nfree; j++) {
        const char *full = slew_system_key_name(f->params[j].key);
        const char *dot = strchr(full, '.');
        snprintf(sec[j], sizeof sec[j], "%.*s", (int)(dot - full), full);
        snprintf(key[j], sizeof key[j], "%s", dot + 1);
        at[j] = sec_end[j] = SIZE_MAX;
        char cur[64] = "";
        for (size_t i = 0; i < L.n; i++) {
            size_t v0, v1;
            if (section_of(L.line[i], cur, sizeof cur))
                continue;
            if (strcasecmp(cur, sec[j]) != 0)
                continue;
            const char *t = L.line[i];
            while (*t == ' ' || *t == '\t')
                t++;
            if (*t && *t != '#' && *t != ';')
                sec_end[j] = i;
            else if (sec_end[j] == SIZE_MAX)
                sec_end[j] = i;
            if (key_of(L.line[i], key[j], &v0, &v1))
                at[j] = i;
            for (int w = 0; w < 2; w++) {
                const char *alt = alternative(sec[j], key[j], w);
                if (alt && key_of(L.line[i], alt, &v0, &v1)) {
                    msgf(msg, len, "%s:%zu: [%s] %s: the fitted %s cannot "
                         "replace %s; give %s in the start file", path, i + 1,
                         sec[j], alt, key[j], w ? "E and I" : "it",
                         key[j]);
                    lines_free(&L);
                    return SLEW_ERR_ARG;
                }
            }
        }
        /* the header line itself when the section has nothing else */
        if (sec_end[j] == SIZE_MAX) {
            char c2[64];
            for (size_t i = 0; i < L.n; i++)
                if (section_of(L.line[i], c2, sizeof c2) &&
                    strcasecmp(c2, sec[j]) == 0)
                    sec_end[j] = i;
        }
    }
    /* the text, into memory first: written only when it reads back */
    char *text = NULL;
    size_t tlen = 0;
    FILE *mem = open_memstream(&text, &tlen);
    if (!mem) {
        lines_free(&L);
        msgf(msg, len, "out of memory");
        return SLEW_ERR_NOMEM;
    }
    for (size_t i = 0; i < L.n; i++) {
        const char *s = L.line[i];
        int done = 0;
        for (size_t j = 0; j < f->nfree && !done; j++) {
            size_t v0, v1;
            if (at[j] == i && key_of(s, key[j], &v0, &v1)) {
                /* the comment after the value stays in its column when
                 * there is room */
                char num[32];
                int nl = snprintf(num, sizeof num, "%.17g",
                                  f->params[j].value);
                size_t sp = strspn(s + v1, " \t");
                int pad = s[v1 + sp] ? (int)(v1 - v0 + sp) - nl : 0;
                fprintf(mem, "%.*s%s%*s%s\n", (int)v0, s, num,
                        s[v1 + sp] ? (pad > 1 ? pad : 1) : 0, "", s + v1 + sp);
                done = 1;
            }
        }
        if (!done)
            fprintf(mem, "%s\n", s);
        for (size_t j = 0; j < f->nfree; j++)
            if (at[j] == SIZE_MAX && sec_end[j] == i)
                fprintf(mem, "%s = %.17g\n", key[j], f->params[j].value);
    }
    for (size_t j = 0; j < f->nfree; j++) {
        if (at[j] != SIZE_MAX || sec_end[j] != SIZE_MAX)
            continue;
        int first = 1; /* one header for several keys of a new section */
        for (size_t i = 0; i < j; i++)
            first &= !(at[i] == SIZE_MAX && sec_end[i] == SIZE_MAX &&
                       strcasecmp(sec[i], sec[j]) == 0);
        if (!first)
            continue;
        fprintf(mem, "[%s]\n", sec[j]);
        for (size_t i = j; i < f->nfree; i++)
            if (at[i] == SIZE_MAX && sec_end[i] == SIZE_MAX &&
                strcasecmp(sec[i], sec[j]) == 0)
                fprintf(mem, "%s = %.17g\n", key[i], f->params[i].value);
    }
    lines_free(&L);
    if (fclose(mem) != 0 || !text) {
        free(text);
        msgf(msg, len, "out of memory");
        return SLEW_ERR_NOMEM;
    }
    slew_system back;
    char why[300];
    st = slew_system_parse(text, tlen, path, &back, why, sizeof why);
    for (size_t j = 0; j < f->nfree && st == SLEW_OK; j++)
        if (slew_system_key_get(&back, f->params[j].key) !=
            f->params[j].value)
            st = SLEW_ERR_PARSE;
    if (st != SLEW_OK)
        msgf(msg, len, "the fitted system file does not read back: %s",
             why[0] ? why : "a value differs");
    else if (fwrite(text, 1, tlen, fp) != tlen)
        st = SLEW_ERR_IO;
    free(text);
    return st;
}

/* ---------------------------------------------------------------------- */
/* The plot                                                                */

slew_status slew_plot_fit(FILE *gp, const slew_fit *f, const double *w,
                          size_t n, const double complex *measured,
                          const double complex *start,
                          const double complex *fitted)
{
    if (!gp || !f || !w || !measured || !start || !fitted || n == 0)
        return SLEW_ERR_ARG;
    const double complex *H[3] = {measured, start, fitted};
    double *pol = malloc(6 * n * sizeof *pol);
    if (!pol)
        return SLEW_ERR_NOMEM;
    for (int j = 0; j < 3; j++)
        slew_polar_unwrapped_(H[j], n, pol + 2 * j * n, pol + (2 * j + 1) * n);
    /* thinned to SLEW_PLOT_MAX_POINTS in all (the phase is unwrapped on
     * every point, so a skipped one does not break it) */
    size_t stride = (3 * n + SLEW_PLOT_MAX_POINTS - 1) / SLEW_PLOT_MAX_POINTS;
    fputs("$d << EOD\n", gp);
    for (size_t i = 0; i < n; i++) {
        if (i % stride != 0 && i + 1 != n)
            continue;
        fprintf(gp, "%.10g", SLEW_HZ(w[i]));
        for (int j = 0; j < 3; j++)
            fprintf(gp, " %.8g %.8g", pol[2 * j * n + i],
                    pol[(2 * j + 1) * n + i]);
        fputc('\n', gp);
    }
    fputs("EOD\n", gp);
    free(pol);
    slew_bode_begin_(gp, "Fit of the exact response", f->output);
    static const char *const style[3] = {
        "with points pt 7 ps 0.4 lc rgb '#444444' title 'measured'",
        "with lines lw 2 dt 2 lc rgb '#d95f02' title 'start'",
        "with lines lw 2 lc rgb '#1b9e77' title 'fitted'"};
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 1)
            slew_bode_phase_panel_(gp, "Hz");
        fputs("plot ", gp);
        for (int j = 0; j < 3; j++)
            fprintf(gp, "%s$d using 1:%d %s", j ? ", " : "", 2 + 2 * j + panel,
                    style[j]);
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    return slew_write_status_(gp);
}

slew_status slew_plot_fit_time(FILE *gp, const slew_fit *f, const double *t,
                               size_t n, const double *measured,
                               const double *start, const double *fitted)
{
    if (!gp || !f || !t || !measured || !start || !fitted || n == 0)
        return SLEW_ERR_ARG;
    size_t stride = (3 * n + SLEW_PLOT_MAX_POINTS - 1) / SLEW_PLOT_MAX_POINTS;
    fputs("$d << EOD\n", gp);
    for (size_t i = 0; i < n; i++)
        if (i % stride == 0 || i + 1 == n)
            fprintf(gp, "%.10g %.8g %.8g %.8g\n", t[i], measured[i], start[i],
                    fitted[i]);
    fputs("EOD\n", gp);
    char title[160];
    snprintf(title, sizeof title, "Fit of the %s: %s (per unit "
             "theta_{ref}: %s)", f->exact_poles ? "exact model" : "servo model",
             slew_output_short_name(f->output),
             slew_output_unit(f->output));
    fputs("set title ", gp);
    slew_gnuplot_string(gp, title);
    fputs("\nset key outside right\nset xlabel 'time [s]'\nset ylabel ", gp);
    slew_gnuplot_string(gp, slew_output_short_name(f->output));
    fputs("\nset lmargin 12\nset rmargin 22\nset autoscale xfix\n"
          "plot $d using 1:2 with points pt 7 ps 0.4 lc rgb '#444444' "
          "title 'measured', $d using 1:3 with lines lw 2 dt 2 lc rgb "
          "'#d95f02' title 'start', $d using 1:4 with lines lw 2 lc rgb "
          "'#1b9e77' title 'fitted'\n",
          gp);
    return slew_write_status_(gp);
}

void slew_polar_unwrapped_(const double complex *H, size_t n, double *mag_db,
                           double *ph)
{
    double prev = 0;
    for (size_t i = 0; i < n; i++) {
        double p = carg(H[i]) * (180 / M_PI);
        if (i > 0)
            p -= 360 * floor((p - prev + 180) / 360);
        ph[i] = prev = p;
        mag_db[i] = 20 * log10(fmax(cabs(H[i]), 1e-300));
    }
}
