/* JSON plumbing of the writers: finite reals only, one dump format. */
#include <math.h>

#include "write_internal.h"

json_t *slew_json_real_(double x)
{
    return isfinite(x) ? json_real(x == 0.0 ? 0.0 : x) : NULL;
}

json_t *slew_json_real_or_null_(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

json_t *slew_json_array_(const double *x, size_t n, size_t stride)
{
    json_t *a = json_array();
    if (!a)
        return NULL;
    for (size_t i = 0; i < n; i++) {
        json_t *v = slew_json_real_(x[i * stride]);
        if (!v || json_array_append_new(a, v) != 0) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

slew_status slew_json_emit_(FILE *fp, json_t *root, int bad)
{
    slew_status st = SLEW_OK;
    if (bad || !root)
        st = SLEW_ERR_RANGE;
    else if (json_dumpf(root, fp, JSON_REAL_PRECISION(17) | JSON_INDENT(1)) !=
                 0 ||
             fputc('\n', fp) == EOF)
        st = SLEW_ERR_IO;
    json_decref(root);
    return st;
}

slew_status slew_write_status_(FILE *fp)
{
    return ferror(fp) ? SLEW_ERR_IO : SLEW_OK;
}
