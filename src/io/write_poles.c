/* Writer of slew_poles: the tables of `slew poles`. */
#include <stdio.h>

#include "write_internal.h"

/* re < 0 stable; re = 0 (rigid or undamped mode, real part below dgeev's
 * resolution) marginal; re > 0 unstable. */
static const char *stability(const slew_pole *p)
{
    return p->re < 0 ? "stable" : p->re == 0 ? "marginal" : "unstable";
}

static slew_status write_json(FILE *fp, const slew_poles *r)
{
    json_t *root = json_object(), *arr = json_array();
    int bad = !root || !arr ||
              json_object_set_new(root, "model", json_string(r->model)) ||
              json_object_set_new(root, "modes", json_integer((json_int_t)r->modes));
    if (!bad && r->exact)
        bad = json_object_set_new(root, "counted",
                                  json_integer((json_int_t)r->counted));
    if (!bad && r->spin_rate != 0)
        bad = json_object_set_new(root, "spin_rate",
                                  slew_json_real_(r->spin_rate));
    for (size_t i = 0; i < r->n && !bad; i++) {
        const slew_pole *p = &r->p[i];
        json_t *o = json_object();
        /* appended first, so that arr owns it whatever fails below */
        bad = !o || json_array_append_new(arr, o) ||
              json_object_set_new(o, "re", slew_json_real_(p->re)) ||
              json_object_set_new(o, "im", slew_json_real_(p->im)) ||
              json_object_set_new(o, "wn", slew_json_real_(p->wn)) ||
              json_object_set_new(o, "zeta", slew_json_real_(p->zeta)) ||
              json_object_set_new(o, "hz", slew_json_real_(SLEW_HZ(p->wn))) ||
              json_object_set_new(o, "stable", json_boolean(p->re < 0));
    }
    bad = bad || json_object_set(root, "poles", arr);
    json_decref(arr);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_poles(FILE *fp, const slew_poles *r, slew_format fmt)
{
    if (!fp || !r)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, r);
    const slew_pole *p = r->p;
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("re,im,wn,hz,zeta,stable\n", fp);
        for (size_t i = 0; i < r->n; i++)
            fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", p[i].re,
                    p[i].im, p[i].wn, SLEW_HZ(p[i].wn), p[i].zeta,
                    p[i].re < 0);
        return slew_write_status_(fp);
    }
    fprintf(fp, "Poles of %s (%zu %s)", r->model, r->modes,
            r->exact ? "poles requested" : "basis modes");
    if (r->exact)
        fprintf(fp, ", %zu roots counted by the argument principle",
                r->counted);
    if (r->spin_rate != 0)
        fprintf(fp, ", slewing steadily at %.6g rad/s (centripetal "
                "stiffening)", r->spin_rate);
    fputs("\n\n", fp);
    fprintf(fp, "%4s %15s %15s %15s %13s %11s  %s\n", "#", "re [rad/s]",
            "im [rad/s]", "wn [rad/s]", "f [Hz]", "zeta", "stability");
    size_t nun = 0;
    for (size_t i = 0; i < r->n; i++) {
        fprintf(fp, "%4zu %15.8g %15.8g %15.8g %13.7g %11.4g  %s\n", i + 1,
                p[i].re, p[i].im, p[i].wn, SLEW_HZ(p[i].wn), p[i].zeta,
                stability(&p[i]));
        nun += p[i].re > 0;
    }
    fprintf(fp, "\n%s\n", nun ? "UNSTABLE: some poles have positive real parts"
                              : "no pole in the right half plane");
    return slew_write_status_(fp);
}
