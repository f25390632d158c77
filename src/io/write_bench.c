/* Writer of slew_bench_result: `slew bench`'s one line (name=value ...),
 * its CSV (header and row) and JSON, all from one list of fields. */
#include <stdio.h>
#include <string.h>

#include "slew_bench.h"
#include "write_internal.h"

typedef enum { FIELD_COUNT, FIELD_REAL, FIELD_TEXT } field_kind;

typedef struct {
    const char *name;
    field_kind kind;
    size_t n;         /* COUNT */
    double x;         /* REAL */
    int decimals;     /* REAL: printed with this many (%.*f) */
    const char *text; /* TEXT */
} field;

#define COUNT(nm, v) {(nm), FIELD_COUNT, (v), 0.0, 0, NULL}
#define REAL(nm, v, d) {(nm), FIELD_REAL, 0, (v), (d), NULL}
#define TEXT(nm, t) {(nm), FIELD_TEXT, 0, 0.0, 0, (t)}

static double rate(size_t count, double seconds)
{
    return seconds > 0 ? (double)count / seconds : 0.0;
}

/* The fields of r into f (at most 12); their number. */
static size_t fields(const slew_bench_result *r, field *f)
{
    const double sec = r->seconds;
    switch (r->kind) {
    case SLEW_BENCH_EIGEN: {
        field e[] = {COUNT("roots", r->count), REAL("seconds", sec, 6),
                     REAL("roots_per_s", rate(r->count, sec), 0),
                     REAL("checksum", r->checksum, 12)};
        memcpy(f, e, sizeof e);
        return sizeof e / sizeof e[0];
    }
    case SLEW_BENCH_STEP: {
        field s[] = {COUNT("steps", r->count), REAL("seconds", sec, 6),
                     REAL("steps_per_s", rate(r->count, sec), 0)};
        memcpy(f, s, sizeof s);
        return sizeof s / sizeof s[0];
    }
    case SLEW_BENCH_LOCUS: {
        field l[] = {COUNT("points", r->size), COUNT("values", r->count),
                     COUNT("poles", r->modes),
                     REAL("cold", r->cold_seconds, 6),
                     REAL("seconds", sec, 6)};
        memcpy(f, l, sizeof l);
        return sizeof l / sizeof l[0];
    }
    case SLEW_BENCH_SIM: {
        const slew_nlsim_stats *st = &r->sim;
        field s[] = {TEXT("path", st->exact ? "exact" : "cvode"),
                     REAL("seconds", sec, 6),
                     REAL("cpu_seconds", r->cpu_seconds, 6),
                     COUNT("steps", st->steps),
                     REAL("steps_per_s", rate(st->steps, sec), 0),
                     COUNT("events", st->events),
                     REAL("events_per_s", rate(st->events, sec), 0),
                     COUNT("rhs", st->rhs_evals),
                     COUNT("exact_steps", st->exact_steps),
                     COUNT("handoffs", st->handoffs), COUNT("maps", st->maps)};
        memcpy(f, s, sizeof s);
        return sizeof s / sizeof s[0];
    }
    default:
        return 0;
    }
}

static void value(FILE *fp, const field *f)
{
    if (f->kind == FIELD_COUNT)
        fprintf(fp, "%zu", f->n);
    else if (f->kind == FIELD_REAL)
        fprintf(fp, "%.*f", f->decimals, f->x);
    else
        fputs(f->text, fp);
}

static slew_status write_json(FILE *fp, const field *f, size_t n)
{
    json_t *root = json_object();
    int bad = !root;
    for (size_t i = 0; i < n && !bad; i++)
        bad = json_object_set_new(
                  root, f[i].name,
                  f[i].kind == FIELD_COUNT  ? json_integer((json_int_t)f[i].n)
                  : f[i].kind == FIELD_REAL ? slew_json_real_(f[i].x)
                                            : json_string(f[i].text)) != 0;
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_bench(FILE *fp, const slew_bench_result *r,
                             slew_format fmt)
{
    field f[12];
    size_t n = fp && r ? fields(r, f) : 0;
    if (n == 0)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, f, n);
    const int csv = fmt == SLEW_FORMAT_CSV;
    for (size_t i = 0; csv && i < n; i++) /* the header */
        fprintf(fp, "%s%s", f[i].name, i + 1 < n ? "," : "\n");
    for (size_t i = 0; i < n; i++) {
        if (!csv)
            fprintf(fp, "%s=", f[i].name);
        value(fp, &f[i]);
        fputs(i + 1 < n ? (csv ? "," : " ") : "\n", fp);
    }
    return slew_write_status_(fp);
}
