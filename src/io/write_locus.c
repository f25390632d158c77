/* Writer of slew_locus: `slew locus`'s table, CSV and JSON. */
#include <stdio.h>

#include "write_internal.h"

static json_t *pole_json(const slew_pole *p)
{
    json_t *o = json_object();
    if (!o || json_object_set_new(o, "re", slew_json_real_(p->re)) ||
        json_object_set_new(o, "im", slew_json_real_(p->im))) {
        json_decref(o);
        return NULL;
    }
    return o;
}

static slew_status write_json(FILE *fp, const slew_locus *l)
{
    json_t *root = json_object(), *models = json_array();
    int bad = !root || !models ||
              json_object_set_new(root, "param",
                                  json_string(slew_locus_param_name(l->param))) ||
              json_object_set_new(root, "values",
                                  slew_json_array_(l->values, l->nvalues, 1));
    for (size_t j = 0; j < l->nseries && !bad; j++) {
        const slew_locus_series *sr = &l->series[j];
        json_t *m = json_object(), *all = json_array();
        bad = !m || !all || json_array_append_new(models, m) ||
              json_object_set_new(m, "model", json_string(sr->label)) ||
              json_object_set_new(m, "poles", all);
        for (size_t v = 0; v < l->nvalues && !bad; v++) {
            json_t *at = json_array();
            bad = !at || json_array_append_new(all, at);
            for (size_t b = 0; b < sr->npoles && !bad; b++) {
                json_t *p = pole_json(&sr->poles[v * sr->npoles + b]);
                bad = !p || json_array_append_new(at, p);
            }
        }
    }
    bad = bad || json_object_set_new(root, "models", models);
    json_t *best = json_object();
    bad = bad || !best || json_object_set_new(root, "best", best) ||
          json_object_set_new(best, "value", slew_json_real_(l->best_value)) ||
          json_object_set_new(best, "zeta", slew_json_real_(l->best_zeta)) ||
          json_object_set_new(best, "branch", json_integer((json_int_t)l->flex_branch));
    if (!bad && l->unstable) {
        json_t *u = json_object();
        bad = !u || json_object_set_new(root, "unstable", u) ||
              json_object_set_new(u, "from", slew_json_real_(l->unstable_from)) ||
              json_object_set_new(u, "to", slew_json_real_(l->unstable_to));
    } else if (!bad) {
        bad = json_object_set_new(root, "unstable", json_null()) != 0;
    }
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_locus(FILE *fp, const slew_locus *l, slew_format fmt)
{
    if (!fp || !l || l->nseries == 0)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, l);
    const char *name = slew_locus_param_name(l->param);
    int csv = fmt == SLEW_FORMAT_CSV;
    if (csv) {
        fprintf(fp, "model,%s,branch,re,im\n", name);
    } else {
        fprintf(fp, "# slew locus: %s from %g to %g, %zu values\n", name,
                l->values[0], l->values[l->nvalues - 1], l->nvalues);
        fprintf(fp, "# best damping of the first flexible mode (branch %zu): "
                    "zeta %.4g at %s = %.6g\n",
                l->flex_branch + 1, l->best_zeta, name, l->best_value);
        if (l->unstable)
            fprintf(fp, "# unstable for %s from %.6g to %.6g\n", name,
                    l->unstable_from, l->unstable_to);
        else
            fputs("# stable over the whole range\n", fp);
        fprintf(fp, "%-8s %14s %6s %16s %16s %14s %10s\n", "model", name,
                "branch", "re [rad/s]", "im [rad/s]", "wn [rad/s]", "zeta");
    }
    for (size_t j = 0; j < l->nseries; j++) {
        const slew_locus_series *sr = &l->series[j];
        for (size_t v = 0; v < l->nvalues; v++)
            for (size_t b = 0; b < sr->npoles; b++) {
                const slew_pole *p = &sr->poles[v * sr->npoles + b];
                if (csv)
                    fprintf(fp, "%s,%.17g,%zu,%.17g,%.17g\n", sr->label,
                            l->values[v], b + 1, p->re, p->im);
                else
                    fprintf(fp, "%-8s %14.6g %6zu %16.8g %16.8g %14.8g %10.4g\n",
                            sr->label, l->values[v], b + 1, p->re, p->im,
                            p->wn, p->zeta);
            }
    }
    return slew_write_status_(fp);
}
