/* Writers of a sweep's rows: CSV with a comment head, or JSON Lines. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "slew_sweep.h"

/* The reason of a failed point as one CSV field: no comma, quote or
 * newline (it is one line of English anyway). */
static void csv_text(FILE *fp, const char *s)
{
    for (; *s; s++)
        fputc(*s == ',' ? ';' : *s == '"' || *s == '\n' ? ' ' : *s, fp);
}

static void json_text(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fprintf(fp, "\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            fprintf(fp, "\\u%04x", (unsigned char)*s);
        else
            fputc(*s, fp);
    }
    fputc('"', fp);
}

/* A value that is not there: a failed point's, a model that could not be
 * built, a metric not reached. */
static int absent(const slew_sweep *sw, const slew_sweep_row *r, size_t c)
{
    if (c < slew_sweep_nkeys(sw))
        return 0;
    return r->status != SLEW_OK || !r->have[c];
}

slew_status slew_write_sweep_head(FILE *fp, const slew_sweep *sw,
                                  slew_sweep_format fmt, size_t first,
                                  size_t count, size_t shard_i, size_t shard_n)
{
    if (!fp || !sw)
        return SLEW_ERR_ARG;
    size_t nc = slew_sweep_ncols(sw);
    if (fmt == SLEW_SWEEP_CSV) {
        fprintf(fp, "# slew sweep: points=%zu first=%zu count=%zu shard=%zu/%zu\n",
                slew_sweep_points(sw), first, count, shard_i, shard_n);
        fputs("point", fp);
        for (size_t c = 0; c < nc; c++)
            fprintf(fp, ",%s", slew_sweep_col_name(sw, c));
        fputs(",status\n", fp);
    } else {
        fprintf(fp,
                "{\"sweep\": {\"points\": %zu, \"first\": %zu, \"count\": %zu, "
                "\"shard\": [%zu, %zu], \"columns\": [",
                slew_sweep_points(sw), first, count, shard_i, shard_n);
        for (size_t c = 0; c < nc; c++) {
            fputs(c ? ", " : "", fp);
            json_text(fp, slew_sweep_col_name(sw, c));
        }
        fputs("]}}\n", fp);
    }
    return ferror(fp) ? SLEW_ERR_IO : SLEW_OK;
}

slew_status slew_write_sweep_rows(FILE *fp, const slew_sweep *sw,
                                  slew_sweep_format fmt,
                                  const slew_sweep_row *rows, size_t count)
{
    if (!fp || !sw || (!rows && count))
        return SLEW_ERR_ARG;
    size_t nc = slew_sweep_ncols(sw);
    for (size_t i = 0; i < count; i++) {
        const slew_sweep_row *r = &rows[i];
        for (size_t c = 0; c < nc; c++)
            if (!absent(sw, r, c) && !isfinite(r->values[c]))
                return SLEW_ERR_RANGE;
        const char *why = r->status == SLEW_OK ? "ok" : r->why;
        if (fmt == SLEW_SWEEP_CSV) {
            fprintf(fp, "%zu", r->point);
            for (size_t c = 0; c < nc; c++) {
                if (absent(sw, r, c))
                    fputc(',', fp);
                else
                    fprintf(fp, ",%.17g", r->values[c]);
            }
            fputc(',', fp);
            csv_text(fp, why);
            fputc('\n', fp);
        } else {
            fprintf(fp, "{\"point\": %zu, \"status\": ", r->point);
            json_text(fp, why);
            for (size_t c = 0; c < nc; c++) {
                if (absent(sw, r, c))
                    continue;
                fputs(", ", fp);
                json_text(fp, slew_sweep_col_name(sw, c));
                fprintf(fp, ": %.17g", r->values[c]);
            }
            fputs("}\n", fp);
        }
    }
    return ferror(fp) ? SLEW_ERR_IO : SLEW_OK;
}
