/* Time responses: THE default time window (duration, end, step) and the
 * simulation of several models on one grid t_k = k dt. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

/* 1, 2 or 5 x 10^k at or below x. */
static double nice_below(double x)
{
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

static int uses_duration(slew_profile_kind kind)
{
    return kind != SLEW_PROFILE_STEP && kind != SLEW_PROFILE_FREE;
}

slew_status slew_analysis_time_window(const slew_pole *p, size_t n,
                                      slew_profile_kind kind, double duration,
                                      double tend, double dt,
                                      const slew_analysis_settings *s_in,
                                      slew_time_window *win,
                                      slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!win || (n && !p))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    slew_analysis_settings tmp;
    const slew_analysis_settings *s;
    slew_status st = slew_settings_checked_(s_in, &tmp, &s, NULL, NULL,
                                            detail);
    if (st != SLEW_OK)
        return st;
    double wosc = INFINITY, wmin = INFINITY, wmax = 0;
    for (size_t k = 0; k < n; k++) {
        if (p[k].im > 0 && p[k].wn < wosc)
            wosc = p[k].wn;
        if (p[k].wn > 0 && p[k].wn < wmin)
            wmin = p[k].wn;
        if (p[k].wn > wmax)
            wmax = p[k].wn;
    }
    double wslow = isfinite(wosc) ? wosc : isfinite(wmin) ? wmin : 1.0;
    if (!(wmax > 0))
        wmax = wslow;
    double sigma = INFINITY;
    for (size_t k = 0; k < n; k++)
        if (p[k].re < 0 && p[k].wn <= wslow * (1 + 1e-12) && -p[k].re < sigma)
            sigma = -p[k].re;
    const double T = 2 * M_PI / wslow;
    const int uses_T = uses_duration(kind);
    if (!isfinite(duration))
        duration = uses_T ? s->maneuver_periods * T : 1.0;
    if (!isfinite(tend)) {
        double start = uses_T ? duration : 0;
        tend = start + (uses_T ? s->tail_periods : s->rest_periods) * T;
        if (isfinite(sigma)) {
            double settle = fmin(log(1 / s->settle_tol) / sigma,
                                 s->settle_max_periods * T);
            tend = fmax(tend, start + settle);
        }
    }
    int dt_default = !isfinite(dt);
    if (dt_default) {
        double ns = (double)s->default_samples;
        dt = 2 * M_PI / wmax / (double)s->period_samples;
        if (uses_T)
            dt = fmin(dt, duration / (double)s->maneuver_samples);
        dt = fmax(dt, tend / ns);
        dt = nice_below(dt);
        if (tend / dt + 1 > ns)
            dt *= 2;
    }
    if (!(dt > 0) || !(tend >= 0) || !(duration > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad time window "
                                "(duration %g, end %g, step %g)", duration,
                                tend, dt);
    const double ns = floor(tend / dt * (1 + 4 * 2.2e-16)) + 1;
    if (!(ns <= (double)s->max_samples))
        return slew_detail_set_(detail, SLEW_ERR_RANGE, "--time %g with --dt "
                                "%g gives %.3g samples; the limit is %zu",
                                tend, dt, ns, s->max_samples);
    *win = (slew_time_window){duration, tend, dt, (size_t)ns, wslow,
                              isfinite(sigma) ? sigma : 0};
    return SLEW_OK;
}

void slew_time_response_free(slew_time_response **r)
{
    if (!r || !*r)
        return;
    for (size_t i = 0; i < (*r)->nseries; i++) {
        free((*r)->series[i].u);
        free((*r)->series[i].y);
    }
    free((*r)->t);
    free(*r);
    *r = NULL;
}

/* The poles of every model (NULL: the exact one) together, for the
 * window, and the first nexact exact poles of sys. */
static slew_status all_poles(const slew_system *sys, slew_model *const *m,
                             size_t nm, size_t nexact, slew_pole **p,
                             size_t *n, slew_detail *detail)
{
    slew_pole *ex = NULL;
    size_t nex = 0;
    if (nexact) {
        slew_status st = slew_exact_time_poles_(sys, nexact, &ex, &nex);
        if (st != SLEW_OK)
            return slew_exact_fail_(sys, st, detail, "the exact poles");
    }
    size_t cap = nex;
    for (size_t i = 0; i < nm; i++)
        cap += m[i] ? m[i]->nstates : 0;
    *n = nex;
    *p = malloc((cap ? cap : 1) * sizeof **p);
    if (!*p) {
        free(ex);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    if (nex)
        memcpy(*p, ex, nex * sizeof *ex);
    free(ex);
    for (size_t i = 0; i < nm; i++) {
        size_t cnt = 0;
        if (!m[i])
            continue;
        slew_status st = slew_model_poles(m[i], *p + *n, &cnt);
        if (st != SLEW_OK)
            return slew_detail_set_(detail, st, "poles of %s: %s",
                                    slew_model_name(m[i]->kind),
                                    slew_status_str(st));
        *n += cnt;
    }
    return SLEW_OK;
}

/* The metrics of series sr of r. */
static slew_status series_metrics(const slew_time_response *r,
                                  const slew_time_spec *spec,
                                  const slew_analysis_settings *s,
                                  slew_time_series *sr)
{
    const slew_profile *prof = &r->profile;
    /* a shaped profile ends with its last copy */
    const double shift = spec->shaper ? slew_shaper_duration_(spec->shaper)
                                      : 0;
    /* where the profile ends: a step at once, a sine never */
    double t_end = prof->kind == SLEW_PROFILE_SINE ? INFINITY
                   : prof->kind == SLEW_PROFILE_STEP ||
                           prof->kind == SLEW_PROFILE_FREE
                       ? 0.0
                       : prof->duration;
    t_end += shift;
    if (r->samples < 2)
        return SLEW_OK;
    return slew_time_metrics_compute(r->t, sr->y, r->samples, SLEW_OUT_COUNT,
                                     prof->angle, t_end, sr->closed_loop, s,
                                     &sr->metrics);
}

/* The exact response of sys into series sr. */
static slew_status simulate_exact(const slew_system *sys,
                                  const slew_time_spec *spec,
                                  const slew_time_response *r,
                                  const slew_analysis_settings *s,
                                  slew_time_series *sr, slew_detail *detail)
{
    sr->u = malloc(r->samples * sizeof *sr->u);
    sr->y = malloc(r->samples * SLEW_OUT_COUNT * sizeof *sr->y);
    if (!sr->u || !sr->y)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    slew_status st = slew_exact_time_(sys, &r->profile, spec->shaper,
                                      spec->exact_poles,
                                      r->t, r->samples, r->window.tend,
                                      sr->u, sr->y, &sr->tail, detail);
    if (st != SLEW_OK)
        return st;
    return series_metrics(r, spec, s, sr);
}

/* The servo model without its static residual on the outputs of
 * positions and angles (their only feedthrough): continuous at t = 0. */
static void drop_residual(slew_model *m)
{
    static const slew_output pos[] = {
        SLEW_OUT_HUB_ANGLE, SLEW_OUT_TIP_DEFLECTION, SLEW_OUT_TIP_ANGLE,
        SLEW_OUT_ROOT_ANGLE, SLEW_OUT_ROOT_MOMENT, SLEW_OUT_STRAIN,
        SLEW_OUT_PAYLOAD_POSITION};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        m->Du[pos[i]] = 0;
}

/* Discretizes and runs model m into series sr (r->samples rows). */
static slew_status simulate(const slew_model *m, const slew_time_response *r,
                            const slew_time_spec *spec,
                            const slew_analysis_settings *s,
                            slew_time_series *sr, slew_detail *detail)
{
    const slew_profile *prof = &r->profile;
    const double dt = r->window.dt;
    const double *x0 = spec->x0;
    double *xe = NULL;
    slew_sim *sim = NULL;
    slew_status st;
    if (prof->kind == SLEW_PROFILE_FREE && !x0) {
        xe = malloc(m->nstates * sizeof *xe);
        if (!xe)
            return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        st = slew_model_equilibrium(m, prof->angle, xe);
        if (st != SLEW_OK) {
            free(xe);
            return slew_detail_set_(detail, SLEW_ERR_ARG, "model %s has no "
                                    "equilibrium (a rigid-body mode): give "
                                    "the initial state (--x0)", sr->name);
        }
        x0 = xe;
    }
    const double zero = 0.0, one = 1.0;
    const slew_shaper *sh = spec->shaper;
    st = slew_sim_create_shaped(m, prof, sh ? sh->t : &zero,
                                sh ? sh->a : &one, sh ? sh->n : 1, dt, x0,
                                SLEW_SIM_AUTO, &sim);
    free(xe);
    if (st == SLEW_ERR_RANGE)
        return slew_detail_set_(detail, st, "model %s: exp(A dt) overflows at "
                                "dt %g s (unstable model): use a smaller "
                                "step", sr->name, dt);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "cannot discretize model %s: %s",
                                sr->name, slew_status_str(st));
    slew_sim_get_info(sim, &sr->info);
    sr->u = malloc(r->samples * sizeof *sr->u);
    sr->y = malloc(r->samples * SLEW_OUT_COUNT * sizeof *sr->y);
    if (!sr->u || !sr->y) {
        slew_sim_free(&sim);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    st = slew_sim_run(sim, r->samples, NULL, sr->u, sr->y, NULL);
    slew_sim_free(&sim);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "model %s: the response "
                                "overflows", sr->name);
    for (size_t k = 0; k < r->samples; k++) {
        const double *y = sr->y + k * SLEW_OUT_COUNT;
        int ok = isfinite(sr->u[k]);
        for (int o = 0; o < SLEW_OUT_COUNT; o++)
            ok &= isfinite(y[o]) != 0;
        if (!ok)
            return slew_detail_set_(detail, SLEW_ERR_RANGE, "model %s: the "
                                    "response overflows at sample %zu",
                                    sr->name, k);
    }
    return series_metrics(r, spec, s, sr);
}

/* The checks, models (into m, nk of them) and window of spec: everything
 * of a time response before its first sample. */
static slew_status setup(const slew_system *sys, const slew_time_spec *spec,
                         const slew_analysis_settings *s_in, slew_model **m,
                         slew_model_choice *c, size_t *nk_out,
                         slew_time_window *win, slew_detail *detail)
{
    if (!sys || !spec)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    if (slew_analysis_check(s, detail) != SLEW_OK)
        return SLEW_ERR_ARG;
    size_t nk = spec->choices ? spec->nchoices
                : spec->kinds   ? spec->nkinds
                                : 1;
    if (nk == 0 || nk > SLEW_TIME_MAX_MODELS)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "1 to %d models",
                                SLEW_TIME_MAX_MODELS);
    size_t nexact = 0;
    for (size_t i = 0; i < nk; i++) {
        c[i] = spec->choices ? spec->choices[i]
               : (slew_model_choice){0, spec->kinds ? spec->kinds[i]
                                                    : s->step_model};
        nexact += c[i].exact != 0;
    }
    if (nexact && spec->x0)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the exact response "
                                "starts from rest or equilibrium (no --x0)");
    if (nexact && !(sys->Kp > 0))
        return slew_detail_set_(detail, SLEW_ERR_UNSUPPORTED, "the exact "
                                "time response needs position feedback "
                                "(Kp > 0): without it theta_ref does not "
                                "act");
    if (spec->x0 && spec->profile.kind != SLEW_PROFILE_FREE)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "initial states are for "
                                "the free profile");
    if (spec->x0 && nk != 1)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "an initial state needs "
                                "one model (state vectors differ between "
                                "models)");
    *nk_out = nk;
    slew_status st;
    const slew_model *first = NULL;
    for (size_t i = 0; i < nk; i++) {
        if (c[i].exact)
            continue;
        st = slew_analysis_model(sys, c[i].kind, spec->modes, &m[i], detail);
        if (st != SLEW_OK)
            return st;
        if (spec->no_residual && m[i]->kind == SLEW_MODEL_SERVO)
            drop_residual(m[i]);
        if (nexact && !m[i]->closed_loop)
            return slew_detail_set_(detail, SLEW_ERR_ARG, "exact is a closed "
                                    "loop (input theta_ref), %s is not: run "
                                    "them separately",
                                    slew_model_name(m[i]->kind));
        if (!first)
            first = m[i];
        if (m[i]->closed_loop != first->closed_loop ||
            (m[i]->kind == SLEW_MODEL_OPEN_VOLTAGE) !=
                (first->kind == SLEW_MODEL_OPEN_VOLTAGE))
            return slew_detail_set_(detail, SLEW_ERR_ARG, "%s and %s have "
                                    "different inputs (theta_ref, torque, voltage): "
                                    "run them separately",
                                    slew_model_name(first->kind),
                                    slew_model_name(m[i]->kind));
    }
    if (spec->x0 && spec->nx0 != m[0]->nstates)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "%zu initial values "
                                "given, model %s has %zu states", spec->nx0,
                                slew_model_name(m[0]->kind), m[0]->nstates);
    slew_pole *poles = NULL;
    size_t np = 0;
    /* the exact solution's window: as many poles as a model of the
     * modes asked resolves */
    st = all_poles(sys, m, nk, nexact ? spec->modes + 2 : 0, &poles, &np,
                   detail);
    if (st == SLEW_OK)
        st = slew_analysis_time_window(poles, np, spec->profile.kind,
                                       spec->profile.duration, spec->tend,
                                       spec->dt, s, win, detail);
    if (st == SLEW_OK && spec->shaper && !isfinite(spec->tend))
        /* the shaped profile lasts the shaper's duration longer */
        st = slew_analysis_time_window(poles, np, spec->profile.kind,
                                       win->duration,
                                       win->tend +
                                           slew_shaper_duration_(spec->shaper),
                                       win->dt, s, win, detail);
    free(poles);
    if (st != SLEW_OK)
        return st;
    slew_profile prof = spec->profile;
    prof.duration = win->duration;
    st = slew_profile_check(&prof);
    if (st == SLEW_ERR_RANGE) /* the duration given is the cause */
        return slew_detail_set_(detail, SLEW_ERR_ARG, "--duration %g s is too short "
                                "for a %s of %g: the profile's rates "
                                "overflow", prof.duration,
                                slew_profile_name(prof.kind), prof.angle);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "bad profile");
    return SLEW_OK;
}

slew_status slew_analysis_time_plan(const slew_system *sys,
                                    const slew_time_spec *spec,
                                    const slew_analysis_settings *s,
                                    slew_time_window *win,
                                    slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!win)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    slew_model *m[SLEW_TIME_MAX_MODELS] = {0};
    slew_model_choice c[SLEW_TIME_MAX_MODELS];
    size_t nk = 0;
    slew_status st = setup(sys, spec, s, m, c, &nk, win, detail);
    for (size_t i = 0; i < SLEW_TIME_MAX_MODELS; i++)
        slew_model_free(&m[i]);
    return st;
}

slew_status slew_analysis_time(const slew_system *sys,
                               const slew_time_spec *spec,
                               const slew_analysis_settings *s,
                               slew_time_response **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    slew_model *m[SLEW_TIME_MAX_MODELS] = {0};
    slew_model_choice c[SLEW_TIME_MAX_MODELS];
    size_t nk = 0;
    slew_time_response *r = calloc(1, sizeof *r);
    slew_status st = r ? SLEW_OK : SLEW_ERR_NOMEM;
    if (st != SLEW_OK) {
        slew_detail_set_(detail, st, "out of memory");
        goto done;
    }
    st = setup(sys, spec, s, m, c, &nk, &r->window, detail);
    if (st != SLEW_OK)
        goto done;
    r->modes = spec->modes;
    r->profile = spec->profile;
    r->dt_default = !isfinite(spec->dt);
    r->profile.duration = r->window.duration;
    r->samples = r->window.samples;
    r->t = malloc(r->samples * sizeof *r->t);
    if (!r->t) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t k = 0; k < r->samples; k++)
        r->t[k] = (double)k * r->window.dt; /* as slew_sim_run: k * dt */
    for (size_t i = 0; i < nk; i++) {
        slew_time_series *sr = &r->series[i];
        r->nseries = i + 1;
        if (c[i].exact) {
            sr->exact = 1;
            sr->kind = SLEW_MODEL_SERVO;
            snprintf(sr->name, sizeof sr->name, "exact");
            sr->closed_loop = 1;
            st = simulate_exact(sys, spec, r, s, sr, detail);
            if (st != SLEW_OK)
                goto done;
            slew_analysis_report_progress(s, (double)(i + 1) / (double)nk);
            continue;
        }
        sr->kind = m[i]->kind;
        snprintf(sr->name, sizeof sr->name, "%s", slew_model_name(m[i]->kind));
        sr->modes = m[i]->modes;
        sr->nstates = m[i]->nstates;
        sr->closed_loop = m[i]->closed_loop;
        st = simulate(m[i], r, spec, s, sr, detail);
        if (st != SLEW_OK)
            goto done;
        slew_analysis_report_progress(s, (double)(i + 1) / (double)nk);
    }
done:
    for (size_t i = 0; i < SLEW_TIME_MAX_MODELS; i++)
        slew_model_free(&m[i]);
    if (st != SLEW_OK)
        slew_time_response_free(&r);
    *out = r;
    return st;
}
