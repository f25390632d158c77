/* Writers of slew_compare (with the verdict sentences) and slew_map: the
 * tables of `slew compare` and `slew compare --map`. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "write_internal.h"

void slew_verdict_text(const slew_compare_row *r,
                       const slew_analysis_settings *s, char *buf, size_t len)
{
    slew_verdict v;
    slew_compare_verdict(r, s, &v);
    if (v.kind == SLEW_VERDICT_UNBUILT) {
        if (r->status == SLEW_ERR_ILLCOND)
            snprintf(buf, len, "cannot be built: M is singular or badly "
                     "conditioned (rcond %.2g)", r->rcond);
        else if (r->status == SLEW_ERR_UNSUPPORTED &&
                 r->kind == SLEW_MODEL_SERVO)
            snprintf(buf, len, "cannot be built: Kp = 0 (its closed-loop "
                     "modes need a position gain)");
        else
            snprintf(buf, len, "cannot be built: %s",
                     slew_status_str(r->status));
        return;
    }
    char resp[160] = "";
    if (v.response == SLEW_RESPONSE_UNDAMPED)
        snprintf(resp, sizeof resp, "; undamped resonance at %.4g rad/s "
                 "(exact one damped): response error unbounded",
                 r->undamped_at);
    else if (v.response == SLEW_RESPONSE_COMPARED)
        snprintf(resp, sizeof resp, "; hub/tip responses off by %.2g%%/%.2g%%",
                 100 * r->hub_error, 100 * r->tip_error);
    else
        snprintf(resp, sizeof resp, " (open loop: poles only, vs kL/EI = 0)");
    if (v.static_off) {
        size_t l = strlen(resp);
        snprintf(resp + l, sizeof resp - l, "; static hub gain off by %.2g%%",
                 100 * r->hub_dc_error);
    }
    switch (v.kind) {
    case SLEW_VERDICT_POLES_ONLY:
        snprintf(buf, len, "poles within %.2g%% but responses not "
                 "trustworthy%s", 100 * v.worst, resp);
        break;
    case SLEW_VERDICT_GOOD:
        snprintf(buf, len, "good: %s %zu pole%s within %.2g%%%s",
                 r->npoles > 1 ? "all" : "its", r->npoles,
                 r->npoles > 1 ? "s" : "", 100 * v.worst, resp);
        break;
    case SLEW_VERDICT_FIRST_TWO:
        snprintf(buf, len, "first two poles within %.2g%%, pole %zu (%.4g "
                 "rad/s) off by %.3g%%%s", 100 * v.first_two,
                 v.worst_pole + 1, v.worst_wn, 100 * v.worst, resp);
        break;
    default:
        snprintf(buf, len, "poor: pole %zu (%.4g rad/s) off by %.3g%%%s",
                 v.worst_pole + 1, v.worst_wn, 100 * v.worst, resp);
        break;
    }
}

static slew_status compare_json(FILE *fp, const slew_compare *c,
                                const slew_analysis_settings *s)
{
    json_t *root = json_object(), *ex = json_array(), *ms = json_array();
    int bad = !root || !ex || !ms;
    for (size_t i = 0; i < c->nexact && !bad; i++) {
        const slew_pole *p = &c->exact[i];
        json_t *o = json_object();
        bad = !o || json_array_append_new(ex, o) ||
              json_object_set_new(o, "re", slew_json_real_or_null_(p->re)) ||
              json_object_set_new(o, "im", slew_json_real_or_null_(p->im)) ||
              json_object_set_new(o, "wn", slew_json_real_or_null_(p->wn)) ||
              json_object_set_new(o, "zeta", slew_json_real_or_null_(p->zeta));
    }
    for (size_t i = 0; i < c->nrows && !bad; i++) {
        const slew_compare_row *r = &c->rows[i];
        json_t *o = json_object(), *pe = json_array();
        /* o and pe owned by ms and o before anything can fail */
        bad = !o || json_array_append_new(ms, o) || !pe ||
              json_object_set_new(o, "model",
                                  json_string(slew_model_name(r->kind))) ||
              json_object_set_new(o, "modes", json_integer((json_int_t)r->modes)) ||
              json_object_set_new(o, "status",
                                  json_string(slew_status_str(r->status))) ||
              json_object_set_new(o, "pole_rel_errors", pe);
        for (size_t k = 0; k < r->npoles && !bad; k++)
            bad = json_array_append_new(pe, slew_json_real_or_null_(
                                                r->pole_rel_errors[k]));
        char verdict[240];
        slew_verdict_text(r, s, verdict, sizeof verdict);
        bad = bad ||
              json_object_set_new(o, "hub_response_error",
                                  slew_json_real_or_null_(r->hub_error)) ||
              json_object_set_new(o, "tip_response_error",
                                  slew_json_real_or_null_(r->tip_error)) ||
              json_object_set_new(o, "hub_dc_error",
                                  slew_json_real_or_null_(r->hub_dc_error)) ||
              json_object_set_new(o, "band_rad_s",
                                  slew_json_real_or_null_(r->band)) ||
              json_object_set_new(o, "undamped_resonance_rad_s",
                                  r->undamped_at > 0 ? json_real(r->undamped_at)
                                                     : json_null()) ||
              json_object_set_new(o, "verdict", json_string(verdict));
    }
    /* set, not set_new: ex and ms are released below whatever failed */
    bad = bad || json_object_set(root, "exact_poles", ex) ||
          json_object_set_new(root, "counted",
                              json_integer((json_int_t)c->counted)) ||
          json_object_set(root, "models", ms);
    json_decref(ex);
    json_decref(ms);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_compare(FILE *fp, const slew_compare *c,
                               const slew_analysis_settings *s,
                               slew_format fmt)
{
    if (!fp || !c)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return compare_json(fp, c, s);
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("model,modes,status,pole,exact_wn,pole_rel_error,"
              "hub_response_error,tip_response_error,hub_dc_error\n", fp);
        for (size_t i = 0; i < c->nrows; i++) {
            const slew_compare_row *r = &c->rows[i];
            for (size_t k = 0; k < r->npoles; k++)
                fprintf(fp, "%s,%zu,%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                        slew_model_name(r->kind), r->modes,
                        slew_status_str(r->status), k + 1, c->exact[k].wn,
                        r->pole_rel_errors[k], r->hub_error, r->tip_error,
                        r->hub_dc_error);
            if (r->npoles == 0)
                fprintf(fp, "%s,%zu,%s,,,,,,\n", slew_model_name(r->kind),
                        r->modes, slew_status_str(r->status));
        }
        return slew_write_status_(fp);
    }
    fprintf(fp, "Exact closed-loop poles (%zu roots counted by the argument "
                "principle)\n\n%4s %15s %15s %15s %11s\n",
            c->counted, "#", "re [rad/s]", "im [rad/s]", "wn [rad/s]", "zeta");
    for (size_t i = 0; i < c->nexact; i++)
        fprintf(fp, "%4zu %15.8g %15.8g %15.8g %11.4g\n", i + 1,
                c->exact[i].re, c->exact[i].im, c->exact[i].wn,
                c->exact[i].zeta);
    fprintf(fp, "\n%-13s %5s %11s %11s %11s %11s %11s  %s\n", "model",
            "modes", "pole 1 [%]", "pole 2 [%]", "worst [%]", "hub [%]",
            "tip [%]", "verdict");
    for (size_t i = 0; i < c->nrows; i++) {
        const slew_compare_row *r = &c->rows[i];
        double worst = 0;
        for (size_t k = 0; k < r->npoles; k++)
            worst = fmax(worst, r->pole_rel_errors[k]);
        char p1[16] = "-", p2[16] = "-", pw[16] = "-", hb[16] = "-",
             tp[16] = "-";
        if (r->npoles > 0) {
            snprintf(p1, sizeof p1, "%.3g", 100 * r->pole_rel_errors[0]);
            snprintf(pw, sizeof pw, "%.3g", 100 * worst);
        }
        if (r->npoles > 1)
            snprintf(p2, sizeof p2, "%.3g", 100 * r->pole_rel_errors[1]);
        if (!isnan(r->hub_error))
            snprintf(hb, sizeof hb, "%.3g", 100 * r->hub_error);
        if (!isnan(r->tip_error))
            snprintf(tp, sizeof tp, "%.3g", 100 * r->tip_error);
        char verdict[240];
        slew_verdict_text(r, s, verdict, sizeof verdict);
        fprintf(fp, "%-13s %5zu %11s %11s %11s %11s %11s  %s\n",
                slew_model_name(r->kind), r->modes, p1, p2, pw, hb, tp,
                verdict);
    }
    fputs("\nPole errors against the nearest model pole; hub/tip: relative "
          "H-infinity error of the response over the band the model "
          "resolves.\n", fp);
    return slew_write_status_(fp);
}

static slew_status map_json(FILE *fp, const slew_map *m)
{
    json_t *root = json_object(), *ms = json_array();
    json_t *r = slew_json_array_(m->ratio, m->np, 1);
    int bad = !root || !ms || !r;
    for (size_t j = 0; j < m->nk && !bad; j++) {
        json_t *o = json_object(), *e = json_array(), *w = json_array();
        bad = !o || json_array_append_new(ms, o) ||
              json_object_set_new(o, "model",
                                  json_string(slew_model_name(m->kinds[j]))) ||
              !e || json_object_set_new(o, "first_two_rel_error", e) ||
              !w || json_object_set_new(o, "within_1pct", w);
        for (size_t i = 0; i < m->np && !bad; i++) {
            double x = m->err[j * m->np + i];
            bad = json_array_append_new(e, slew_json_real_or_null_(x)) ||
                  json_array_append_new(w, json_boolean(isfinite(x) &&
                                                        x < m->tol));
        }
    }
    bad = bad || json_object_set(root, "ratio", r) ||
          json_object_set_new(root, "hub_inertia_nd",
                              slew_json_real_or_null_(m->hub_inertia_nd)) ||
          json_object_set_new(root, "damping_nd",
                              slew_json_real_or_null_(m->damping_nd)) ||
          json_object_set_new(root, "modes", json_integer((json_int_t)m->modes)) ||
          json_object_set(root, "models", ms);
    json_decref(r);
    json_decref(ms);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_map(FILE *fp, const slew_map *m, slew_format fmt)
{
    if (!fp || !m)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return map_json(fp, m);
    int csv = fmt == SLEW_FORMAT_CSV;
    if (!csv)
        fprintf(fp, "Worst relative error [%%] of the first two poles, %zu "
                    "modes, j = %.4g, b = %.4g (* = within %.3g%%, - = cannot "
                    "be built)\n\n", m->modes, m->hub_inertia_nd, m->damping_nd,
                100 * m->tol);
    fprintf(fp, csv ? "ratio" : "%12s", csv ? "" : "kL/EI");
    for (size_t j = 0; j < m->nk; j++)
        fprintf(fp, csv ? ",%s" : " %13s", slew_model_name(m->kinds[j]));
    fputc('\n', fp);
    for (size_t i = 0; i < m->np; i++) {
        fprintf(fp, csv ? "%.17g" : "%12.4g", m->ratio[i]);
        for (size_t j = 0; j < m->nk; j++) {
            double x = m->err[j * m->np + i];
            if (csv)
                fprintf(fp, isfinite(x) ? ",%.17g" : ",", x);
            else if (!isfinite(x))
                fprintf(fp, " %13s", "-");
            else
                fprintf(fp, " %12.3g%c", 100 * x, x < m->tol ? '*' : ' ');
        }
        fputc('\n', fp);
    }
    return slew_write_status_(fp);
}
