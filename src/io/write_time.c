/* Writer of slew_time_response: the tables of `slew step`. JSON is
 * printed directly (one array per column, %.17g) rather than built with
 * jansson: a window holds up to millions of samples. */
#include <math.h>
#include <stdio.h>

#include "write_internal.h"

/* Columns after t: the input, then the model outputs. */
#define NCOL (1 + SLEW_OUT_COUNT)

/* The input column is theta_ref [rad] for closed loops, the motor torque
 * [N m] for the open loops (a run holds one kind only). */
/* The input column: theta_ref [rad] for closed loops, the motor torque
 * [N m] or the armature voltage [V] for the open loops (a run holds one
 * kind of input). */
static const char *input_name(const slew_time_series *sr)
{
    return sr->closed_loop                         ? "theta_ref"
           : sr->kind == SLEW_MODEL_OPEN_VOLTAGE ? "voltage_in"
                                                   : "torque_in";
}

static const char *col_name(int c, const slew_time_series *sr)
{
    if (c == 0)
        return input_name(sr);
    return slew_output_name((slew_output)(c - 1));
}

static double col_value(const slew_time_series *sr, int col, size_t k)
{
    return col == 0 ? sr->u[k] : sr->y[k * SLEW_OUT_COUNT + (size_t)col - 1];
}

static int has_duration(const slew_profile *p)
{
    return p->kind != SLEW_PROFILE_STEP && p->kind != SLEW_PROFILE_FREE;
}

/* A metric that is there as a number, else null (JSON) or "-" (table). */
static void json_metric(FILE *fp, const char *name, int have, double v)
{
    if (have)
        fprintf(fp, ", \"%s\": %.17g", name, v);
    else
        fprintf(fp, ", \"%s\": null", name);
}

static void json_metrics(FILE *fp, const slew_time_metrics *m)
{
    fprintf(fp, "\"metrics\": {\"final_hub\": %.17g", m->final_hub);
    json_metric(fp, "rise_time", m->have & SLEW_METRIC_RISE, m->rise_time);
    json_metric(fp, "settling_time", m->have & SLEW_METRIC_SETTLING,
                m->settling_time);
    json_metric(fp, "overshoot", m->have & SLEW_METRIC_OVERSHOOT,
                m->overshoot);
    json_metric(fp, "peak_tip_deflection", 1, m->peak_tip_defl);
    json_metric(fp, "residual_tip_vibration", m->have & SLEW_METRIC_RESIDUAL,
                m->residual_tip);
    json_metric(fp, "peak_voltage", 1, m->peak_voltage);
    json_metric(fp, "peak_current", 1, m->peak_current);
    fputs("},\n ", fp);
}

/* The table's summary line of one series. */
static void table_metrics(FILE *fp, const slew_time_series *sr)
{
    const slew_time_metrics *m = &sr->metrics;
    fprintf(fp, "# %s metrics:", sr->name);
    if (m->have & SLEW_METRIC_RISE)
        fprintf(fp, " rise %.4g s,", m->rise_time);
    else if (m->have & SLEW_METRIC_OVERSHOOT)
        fputs(" rise -,", fp);
    if (m->have & SLEW_METRIC_SETTLING)
        fprintf(fp, " settling %.4g s,", m->settling_time);
    else if (m->have & SLEW_METRIC_OVERSHOOT)
        fputs(" not settled in the window,", fp);
    if (m->have & SLEW_METRIC_OVERSHOOT)
        fprintf(fp, " overshoot %.3g %%,", 100 * m->overshoot);
    fprintf(fp, " peak tip deflection %.4g m,", m->peak_tip_defl);
    if (m->have & SLEW_METRIC_RESIDUAL)
        fprintf(fp, " residual tip vibration %.3g m,", m->residual_tip);
    fprintf(fp, " peak voltage %.4g V, peak current %.4g A\n",
            m->peak_voltage, m->peak_current);
}

/* The exact response's poles and tail error (per output). */
static void json_tail(FILE *fp, const slew_exact_tail *t)
{
    fprintf(fp, "\"poles\": %zu, \"tail_order\": %d, \"tail_error\": ",
            t->poles, t->order);
    if (!t->estimated) {
        fputs("null,\n ", fp);
        return;
    }
    for (int o = 0; o < SLEW_OUT_COUNT; o++)
        fprintf(fp, "%s\"%s\": %.17g", o ? ", " : "{",
                slew_output_name((slew_output)o), t->error[o]);
    fputs("},\n ", fp);
}

static slew_status write_json(FILE *fp, const slew_time_response *r)
{
    const int several = r->nseries > 1;
    const slew_profile *p = &r->profile;
    if (several)
        fputs("{\"models\": [\n", fp);
    for (size_t i = 0; i < r->nseries; i++) {
        const slew_time_series *sr = &r->series[i];
        fprintf(fp, "%s{\"model\": \"%s\", \"modes\": %zu, \"nstates\": %zu, "
                    "\"profile\": \"%s\", \"angle\": %.17g, ",
                i ? ",\n" : "", sr->name, sr->modes, sr->nstates,
                slew_profile_name(p->kind), p->angle);
        if (has_duration(p))
            fprintf(fp, "\"duration\": %.17g, ", p->duration);
        fprintf(fp, "\"dt\": %.17g, \"samples\": %zu, ", r->window.dt,
                r->samples);
        if (sr->exact)
            json_tail(fp, &sr->tail);
        else
            fprintf(fp, "\"modal\": %s, \"hold_error\": %.17g,\n ",
                    sr->info.modal ? "true" : "false", sr->info.hold_error);
        json_metrics(fp, &sr->metrics);
        fputs("\"t\": [", fp);
        for (size_t k = 0; k < r->samples; k++)
            fprintf(fp, "%s%.17g", k ? ", " : "", r->t[k]);
        fputs("],\n \"series\": {", fp);
        for (int col = 0; col < NCOL; col++) {
            fprintf(fp, "%s\n  \"%s\": [", col ? "," : "",
                    col_name(col, sr));
            for (size_t k = 0; k < r->samples; k++)
                fprintf(fp, "%s%.17g", k ? ", " : "", col_value(sr, col, k));
            fputc(']', fp);
        }
        fputs("}}", fp);
    }
    fputs(several ? "\n]}\n" : "\n", fp);
    return slew_write_status_(fp);
}

static void header(FILE *fp, const slew_time_response *r, int csv)
{
    const int several = r->nseries > 1, closed = r->series[0].closed_loop;
    const int volt = r->series[0].kind == SLEW_MODEL_OPEN_VOLTAGE;
    const slew_profile *p = &r->profile;
    if (csv) {
        fprintf(fp, "%st", several ? "model," : "");
        for (int col = 0; col < NCOL; col++)
            fprintf(fp, ",%s", col_name(col, &r->series[0]));
        fputc('\n', fp);
        return;
    }
    fprintf(fp, "# slew step: %s profile, %s %g %s", slew_profile_name(p->kind),
            closed ? "angle" : volt ? "voltage" : "torque", p->angle,
            closed ? "rad" : volt ? "V" : "N m");
    if (has_duration(p))
        fprintf(fp, ", duration %g s", p->duration);
    fprintf(fp, "; dt %g s, %zu samples, %zu basis modes\n", r->window.dt,
            r->samples, r->modes);
    for (size_t i = 0; i < r->nseries; i++) {
        const slew_time_series *sr = &r->series[i];
        if (sr->exact) {
            const slew_exact_tail *t = &sr->tail;
            fprintf(fp, "# exact: %zu poles and residues, quasi-static tail "
                        "of order %d, ", t->poles, t->order);
            if (t->estimated)
                fprintf(fp, "tail error <= %.2g rad hub, %.2g m tip "
                            "deflection, %.2g rad tip angle\n",
                        t->error[SLEW_OUT_HUB_ANGLE],
                        t->error[SLEW_OUT_TIP_DEFLECTION],
                        t->error[SLEW_OUT_TIP_ANGLE]);
            else
                fputs("tail error not estimated (the residues do not "
                      "decay yet: more --poles)\n", fp);
        } else {
            fprintf(fp, "# %s: %zu states, %s stepping, input hold error "
                        "<= %.2g\n", sr->name, sr->nstates,
                    sr->info.modal ? "modal" : "dense", sr->info.hold_error);
        }
        table_metrics(fp, sr);
    }
    static const char *const heads[NCOL] = {
        "theta_ref [rad]",
        [1 + SLEW_OUT_HUB_ANGLE] = "hub [rad]",
        [1 + SLEW_OUT_TIP_DEFLECTION] = "tip defl [m]",
        [1 + SLEW_OUT_TIP_ANGLE] = "tip ang [rad]",
        [1 + SLEW_OUT_VOLTAGE] = "voltage [V]",
        [1 + SLEW_OUT_CURRENT] = "current [A]",
        [1 + SLEW_OUT_TORQUE] = "torque [N m]",
        [1 + SLEW_OUT_ROOT_ANGLE] = "root [rad]",
        [1 + SLEW_OUT_ROOT_MOMENT] = "moment [N m]",
        [1 + SLEW_OUT_STRAIN] = "strain [1]",
        [1 + SLEW_OUT_TIP_ACCELERATION] = "tip acc [m/s2]",
        [1 + SLEW_OUT_PAYLOAD_POSITION] = "payload [m]"};
    if (several)
        fprintf(fp, "%-13s", "model");
    fprintf(fp, "%12s %14s", "t [s]",
            closed ? heads[0]
            : r->series[0].kind == SLEW_MODEL_OPEN_VOLTAGE ? "voltage_in [V]"
                                                           : "torque_in [N m]");
    for (int col = 1; col < NCOL; col++)
        fprintf(fp, " %14s", heads[col]);
    fputc('\n', fp);
}

slew_status slew_write_time(FILE *fp, const slew_time_response *r,
                            slew_format fmt)
{
    if (!fp || !r || r->nseries == 0)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, r);
    const int csv = fmt == SLEW_FORMAT_CSV, several = r->nseries > 1;
    header(fp, r, csv);
    for (size_t i = 0; i < r->nseries && !ferror(fp); i++) {
        const slew_time_series *sr = &r->series[i];
        for (size_t k = 0; k < r->samples; k++) {
            if (csv) {
                if (several)
                    fprintf(fp, "%s,", sr->name);
                fprintf(fp, "%.17g", r->t[k]);
                for (int col = 0; col < NCOL; col++)
                    fprintf(fp, ",%.17g", col_value(sr, col, k));
            } else {
                if (several)
                    fprintf(fp, "%-13s", sr->name);
                fprintf(fp, "%12.6g %14.7g", r->t[k], sr->u[k]);
                for (int col = 1; col < NCOL; col++)
                    fprintf(fp, " %14.7g", col_value(sr, col, k));
            }
            fputc('\n', fp);
        }
    }
    return slew_write_status_(fp);
}

slew_status slew_write_time_warnings(FILE *fp, const char *prefix,
                                     const slew_time_response *r,
                                     const slew_analysis_settings *s)
{
    if (!fp || !r)
        return SLEW_ERR_ARG;
    slew_analysis_settings def;
    if (!s) {
        slew_analysis_defaults(&def);
        s = &def;
    }
    const double dt = r->window.dt;
    for (size_t i = 0; i < r->nseries; i++) {
        const slew_sim_info *info = &r->series[i].info;
        if (!(info->nyquist_ratio > 1))
            continue;
        const double w = info->nyquist_ratio * M_PI / dt;
        char why[64] = "";
        if (r->dt_default)
            snprintf(why, sizeof why, " (for at most %zu samples)",
                     s->default_samples);
        fprintf(fp,
                "%s%s %g s%s is above pi/w = %.3g s for the fastest mode of "
                "%s (w = %.4g rad/s): the samples are exact but alias it\n",
                prefix ? prefix : "", r->dt_default ? "the default step" : "--dt",
                dt, why, M_PI / w, r->series[i].name, w);
    }
    return slew_write_status_(fp);
}
