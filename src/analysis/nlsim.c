/* The nonlinear simulation of a system (slew_analysis_nlsim): the plant
 * of a truncated model with its servo opened (docs/physics.md §18), the
 * default window of `slew step`, the release from a tip load; and the
 * friction map of the paper's Discussion. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "analysis_internal.h"
#include "nlsim_internal.h"

void slew_nlsim_spec_default(slew_nlsim_spec *spec)
{
    if (!spec)
        return;
    *spec = (slew_nlsim_spec){.kind = SLEW_MODEL_SERVO,
                              .modes = 5,
                              .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                              .release = 0,
                              .tip_deflection = NAN,
                              .tend = NAN,
                              .dt = NAN,
                              .stiffening = 0,
                              .rtol = 0,
                              .shaper = NULL,
                              .integrator = SLEW_NLSIM_AUTO};
}

/* A plant and the arrays it points to (one block). */
typedef struct {
    slew_nl_plant_ p;
    double *blk;
} plant_owner;

static void plant_free(plant_owner *o)
{
    free(o->blk);
    o->blk = NULL;
}

/* The coefficients a of an acceleration output c^T x = a^T q'' (the rows
 * of q'' in A): the least-squares solution of A_r^T a = c, exact when the
 * plant's [K D] has full row rank (every model here). */
static slew_status acceleration_rows(const slew_model *m, double *tip,
                                     double *moment)
{
    const size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    double *Ar = malloc(ns * n * sizeof *Ar), *b = malloc(2 * ns * sizeof *b);
    double *sv = malloc(n * sizeof *sv);
    slew_status st = SLEW_ERR_NOMEM;
    if (Ar && b && sv) {
        for (size_t c = 0; c < ns; c++) {
            for (size_t j = 0; j < n; j++)
                Ar[c + j * ns] = m->A[(n + j) + c * ns];
            b[c] = m->C[SLEW_OUT_TIP_ACCELERATION + c * no];
            b[ns + c] = m->C[SLEW_OUT_ROOT_MOMENT + c * no];
        }
        lapack_int rank = 0;
        lapack_int info = LAPACKE_dgelsd(LAPACK_COL_MAJOR, (lapack_int)ns,
                                         (lapack_int)n, 2, Ar, (lapack_int)ns,
                                         b, (lapack_int)ns, sv, -1.0, &rank);
        st = info == 0 ? SLEW_OK : SLEW_ERR_LAPACK;
        if (st == SLEW_OK) {
            memcpy(tip, b, n * sizeof *tip);
            memcpy(moment, b + ns, n * sizeof *moment);
        }
    }
    free(Ar);
    free(b);
    free(sv);
    return st;
}

/* The plant of m with the servo opened: K - kappa h h^T, D - beta v v^T
 * (docs/physics.md §18). */
static slew_status plant_of(const slew_model *m, int stiffening,
                            plant_owner *o, slew_detail *detail)
{
    const slew_system *s = &m->system;
    const slew_derived *d = &m->derived;
    const size_t n = m->ndof, no = SLEW_OUT_COUNT;
    const int elec = s->La > 0, shaft = s->shaft_stiffness > 0;
    const int volt = m->kind == SLEW_MODEL_OPEN_VOLTAGE;
    const int theta = m->kind != SLEW_MODEL_SERVO && !volt;
    memset(o, 0, sizeof *o);
    size_t total = 3 * n * n + 6 * n + no * n + no + (stiffening ? n * n : 0);
    double *p = o->blk = calloc(total, sizeof *p);
    if (!p)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    double *M = p, *D = p + n * n, *K = p + 2 * n * n;
    double *hub = p + 3 * n * n, *rate = hub + n, *root = rate + n;
    double *twist = root + n, *tip = twist + n, *moment = tip + n;
    double *pos = moment + n, *du = pos + no * n;
    double *G = stiffening ? du + no : NULL;
    for (size_t j = 0; j < n; j++) {
        hub[j] = m->C[SLEW_OUT_HUB_ANGLE + j * no];
        root[j] = m->C[SLEW_OUT_ROOT_ANGLE + j * no];
        twist[j] = hub[j] - root[j];
        for (int k = 0; k < SLEW_OUT_COUNT; k++)
            pos[(size_t)k * n + j] = m->C[k + j * no];
    }
    /* theta_ref's direct part of the outputs beyond what the amplifier
     * gives (the servo model's static residual correction, docs/physics.md
     * §9): kept, so that the linear limit is the model's; 0 for the other
     * models and for open-voltage (whose own input is a voltage). */
    const double ng = s->gear_ratio;
    const double i_direct = elec ? 0.0 : s->Kp / s->Ra;
    const double direct[SLEW_OUT_COUNT] = {
        [SLEW_OUT_VOLTAGE] = s->Kp, [SLEW_OUT_CURRENT] = i_direct,
        [SLEW_OUT_TORQUE] = ng * s->Kt * i_direct};
    for (int k = 0; k < SLEW_OUT_COUNT; k++)
        du[k] = volt ? 0.0 : m->Du[k] - direct[k];
    du[SLEW_OUT_TIP_ACCELERATION] = du[SLEW_OUT_ROOT_MOMENT] = 0.0;
    /* The paper's case 2 and 3 put the whole damper on theta' (Eq. 18):
     * their amplifier damping acts there, to stay their linear model. */
    for (size_t j = 0; j < n; j++)
        rate[j] = theta && !shaft && !elec ? (j == 0 ? 1.0 : 0.0) : hub[j];
    const double kappa = m->closed_loop && !elec ? d->k : 0.0;
    const double beta = elec ? 0.0
                        : m->closed_loop ? d->b_electrical
                        : volt ? ng * ng * s->Kt * s->Kb / s->Ra
                               : 0.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            M[i + j * n] = m->M[i + j * n];
            K[i + j * n] = m->K[i + j * n] - kappa * hub[i] * hub[j];
            D[i + j * n] = m->D[i + j * n] - beta * rate[i] * rate[j];
        }
    slew_status st = acceleration_rows(m, tip, moment);
    if (st != SLEW_OK) {
        plant_free(o);
        return slew_detail_set_(detail, st, "cannot form the acceleration "
                                "outputs");
    }
    if (G) {
        st = slew_model_spin_stiffness(m, G);
        if (st != SLEW_OK) {
            plant_free(o);
            return slew_detail_set_(detail, st == SLEW_ERR_UNSUPPORTED
                                                ? SLEW_ERR_UNSUPPORTED
                                                : st,
                                    "--stiffening: the centripetal "
                                    "stiffening of model %s is not "
                                    "available (%s)",
                                    slew_model_name(m->kind),
                                    slew_status_str(st));
        }
    }
    o->p = (slew_nl_plant_){.n = n, .M = M, .D = D, .K = K, .hub = hub,
                            .rate = rate, .root = root,
                            .twist = shaft ? twist : NULL, .G = G,
                            .pos = pos, .pos_du = du, .acc_tip = tip,
                            .acc_moment = moment, .sys = *s};
    return SLEW_OK;
}

/* The static shape of a tip load with the hub held, scaled to a tip
 * deflection `defl` from the hub line: [K h; h^T 0] [q; lambda] =
 * [w(L) coefficients; 0]. *hold receives the torque that holds the hub
 * (the root moment of the load). */
static slew_status release_state(const slew_nl_plant_ *p, double length,
                                 double defl, double *x0, double *hold,
                                 slew_detail *detail)
{
    const size_t n = p->n, nb = n + 1;
    double *A = calloc(nb * nb + nb, sizeof *A);
    lapack_int *ipiv = malloc(nb * sizeof *ipiv);
    if (!A || !ipiv) {
        free(A);
        free(ipiv);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    double *b = A + nb * nb;
    for (size_t j = 0; j < n; j++) {
        for (size_t i = 0; i < n; i++)
            A[i + j * nb] = p->K[i + j * n];
        A[n + j * nb] = p->hub[j];
        A[j + n * nb] = p->hub[j];
        b[j] = length * p->pos[(size_t)SLEW_OUT_TIP_ANGLE * n + j];
    }
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nb, 1, A,
                                    (lapack_int)nb, ipiv, b, (lapack_int)nb);
    slew_status st = SLEW_OK;
    double td = 0;
    for (size_t j = 0; j < n && info == 0; j++)
        td += p->pos[(size_t)SLEW_OUT_TIP_DEFLECTION * n + j] * b[j];
    if (info != 0 || !(fabs(td) > 0) || !isfinite(td))
        st = slew_detail_set_(detail, SLEW_ERR_ILLCOND, "--profile release: "
                              "the beam has no static shape under a tip "
                              "load with the hub held");
    else {
        for (size_t j = 0; j < n; j++)
            x0[j] = b[j] * defl / td;
        *hold = b[n] * defl / td;
    }
    free(A);
    free(ipiv);
    return st;
}

static slew_status check_spec(const slew_system *sys,
                              const slew_nlsim_spec *spec,
                              slew_detail *detail)
{
    if (!sys || !spec)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    const char *bad = NULL;
    if (slew_system_check(sys, &bad) != SLEW_OK)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad system (%s)",
                                bad ? bad : "?");
    if (spec->kind == SLEW_MODEL_OPEN_CLAMPED ||
        spec->kind == SLEW_MODEL_OPEN_PINNED)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "model %s takes "
                                "a torque input; the simulation drives the "
                                "motor through its amplifier (use servo, "
                                "case1..3, auto or open-voltage)",
                                slew_model_name(spec->kind));
    if (spec->integrator != SLEW_NLSIM_AUTO &&
        spec->integrator != SLEW_NLSIM_CVODE)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "unknown integrator "
                                "%d", (int)spec->integrator);
    if (spec->rtol != 0 && !(spec->rtol >= 1e-13 && spec->rtol <= 1e-3))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "rtol %g is outside "
                                "[1e-13, 1e-3]", spec->rtol);
    if (spec->release && !isfinite(spec->tip_deflection))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "--profile release "
                                "needs a finite --tip-deflection");
    if (spec->shaper && (spec->release ||
                         spec->profile.kind == SLEW_PROFILE_FREE))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "--shaper: the "
                                "release has no input to shape");
    if (sys->backlash > 0 && !(sys->shaft_stiffness > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "gear.backlash "
                                "needs shaft.stiffness (the gear mesh's "
                                "stiffness once engaged, between the motor "
                                "side and the hub)");
    if (sys->sample_rate > 0 && !(sys->sample_rate < 1e12))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "controller.sample_rate "
                                "%g Hz is above 1e12", sys->sample_rate);
    return SLEW_OK;
}

slew_status slew_analysis_nlsim(const slew_system *sys,
                                const slew_nlsim_spec *spec,
                                const slew_analysis_settings *s_in,
                                slew_time_response **out,
                                slew_nlsim_stats *stats, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    slew_status st = check_spec(sys, spec, detail);
    if (st != SLEW_OK)
        return st;
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    slew_time_spec ts = {.kinds = &spec->kind, .nkinds = 1,
                         .modes = spec->modes, .profile = spec->profile,
                         .tend = spec->tend, .dt = spec->dt,
                         .shaper = spec->shaper};
    if (spec->release)
        ts.profile = (slew_profile){SLEW_PROFILE_FREE, 0.0, NAN};
    slew_time_window win;
    st = slew_analysis_time_plan(sys, &ts, s, &win, detail);
    if (st != SLEW_OK)
        return st;
    if (sys->sample_rate * win.tend > SLEW_NLSIM_MAX_SAMPLES)
        return slew_detail_set_(detail, SLEW_ERR_RANGE, "controller."
                                "sample_rate %g Hz over %g s is %.3g "
                                "controller samples, above %.0e: a lower "
                                "rate or a shorter --time", sys->sample_rate,
                                win.tend, sys->sample_rate * win.tend,
                                SLEW_NLSIM_MAX_SAMPLES);
    slew_model *m = NULL;
    st = slew_analysis_model(sys, spec->kind, spec->modes, &m, detail);
    if (st != SLEW_OK)
        return st;
    plant_owner po = {0};
    slew_time_response *r = calloc(1, sizeof *r);
    double *x0 = calloc(m->nstates, sizeof *x0);
    if (!r || !x0) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    st = plant_of(m, spec->stiffening, &po, detail);
    if (st != SLEW_OK)
        goto done;
    double hold = 0;
    if (spec->release) {
        st = release_state(&po.p, sys->length, spec->tip_deflection, x0,
                           &hold, detail);
        if (st != SLEW_OK)
            goto done;
    }
    r->profile = ts.profile;
    r->profile.duration = win.duration;
    r->window = win;
    r->dt_default = !isfinite(spec->dt);
    r->modes = spec->modes;
    r->samples = win.samples;
    r->nseries = 1;
    slew_time_series *sr = &r->series[0];
    sr->kind = m->kind;
    snprintf(sr->name, sizeof sr->name, "%s", slew_model_name(m->kind));
    sr->modes = m->modes;
    sr->nstates = m->nstates;
    sr->closed_loop = 1; /* the input is theta_ref, whatever the basis */
    sr->info.breakpoint = SIZE_MAX;
    r->t = malloc(r->samples * sizeof *r->t);
    sr->u = malloc(r->samples * sizeof *sr->u);
    sr->y = malloc(r->samples * SLEW_OUT_COUNT * sizeof *sr->y);
    if (!r->t || !sr->u || !sr->y) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    double rtol = spec->rtol > 0 ? spec->rtol : SLEW_NLSIM_RTOL;
    po.p.cvode_only = spec->integrator == SLEW_NLSIM_CVODE;
    st = slew_nl_run_(&po.p, &r->profile, spec->shaper, x0, win.dt,
                      r->samples, rtol, r->t, sr->u, sr->y, NULL, stats,
                      detail);
    if (st != SLEW_OK)
        goto done;
    const slew_profile *prof = &r->profile;
    double t_end = prof->kind == SLEW_PROFILE_SINE ? INFINITY
                   : prof->kind == SLEW_PROFILE_STEP ||
                           prof->kind == SLEW_PROFILE_FREE
                       ? 0.0
                       : prof->duration;
    if (spec->shaper)
        t_end += slew_shaper_duration_(spec->shaper);
    if (r->samples >= 2)
        st = slew_time_metrics_compute(r->t, sr->y, r->samples, SLEW_OUT_COUNT,
                                       prof->angle, t_end, 1, s, &sr->metrics);
done:
    plant_free(&po);
    free(x0);
    slew_model_free(&m);
    if (st != SLEW_OK)
        slew_time_response_free(&r);
    *out = r;
    return st;
}

/* |sum w_k y_k e^{-2 pi i f k dt}|^2 with a Hann window w (rotation by
 * recurrence, renormalized every 64 samples). */
static double window_power(const double *y, size_t stride, size_t n,
                           double mean, double dt, double f)
{
    double re = 0, im = 0, c = 1, s = 0;
    const double dc = cos(2 * M_PI * f * dt), ds = -sin(2 * M_PI * f * dt);
    for (size_t k = 0; k < n; k++) {
        double w = 0.5 - 0.5 * cos(2 * M_PI * (double)k / (double)(n - 1));
        double v = w * (y[k * stride] - mean);
        re += v * c;
        im += v * s;
        double c2 = c * dc - s * ds;
        s = c * ds + s * dc;
        c = c2;
        if ((k & 63) == 63) {
            double g = 1 / hypot(c, s);
            c *= g, s *= g;
        }
    }
    return re * re + im * im;
}

slew_status slew_time_dominant_frequency(const slew_time_response *r,
                                         size_t series, slew_output out,
                                         double t0, double fmax_in, double *hz)
{
    if (!r || !hz || series >= r->nseries || (int)out < 0 ||
        out >= SLEW_OUT_COUNT)
        return SLEW_ERR_ARG;
    *hz = 0;
    size_t k0 = 0;
    while (k0 < r->samples && r->t[k0] < t0)
        k0++;
    const size_t n = r->samples - k0;
    if (n < 8)
        return SLEW_OK;
    const double dt = r->window.dt;
    const double *y = r->series[series].y + k0 * SLEW_OUT_COUNT + out;
    double mean = 0;
    for (size_t k = 0; k < n; k++)
        mean += y[k * SLEW_OUT_COUNT];
    mean /= (double)n;
    /* a grid at a quarter of the resolution 1 / T, then golden section */
    const double T = (double)(n - 1) * dt, df = 0.25 / T;
    const double fmax = fmax_in > 0 ? fmin(fmax_in, 0.5 / dt) : 0.5 / dt;
    double best = 0, fbest = 0;
    for (double f = df; f < fmax; f += df) {
        double p = window_power(y, SLEW_OUT_COUNT, n, mean, dt, f);
        if (p > best)
            best = p, fbest = f;
    }
    if (!(best > 0))
        return SLEW_OK;
    double a = fbest - df, b = fbest + df;
    const double g = 0.5 * (sqrt(5.0) - 1);
    double c = b - g * (b - a), d = a + g * (b - a);
    double pc = window_power(y, SLEW_OUT_COUNT, n, mean, dt, c);
    double pd = window_power(y, SLEW_OUT_COUNT, n, mean, dt, d);
    for (int it = 0; it < 60; it++) {
        if (pc > pd) {
            b = d, d = c, pd = pc;
            c = b - g * (b - a);
            pc = window_power(y, SLEW_OUT_COUNT, n, mean, dt, c);
        } else {
            a = c, c = d, pc = pd;
            d = a + g * (b - a);
            pd = window_power(y, SLEW_OUT_COUNT, n, mean, dt, d);
        }
    }
    *hz = 0.5 * (a + b);
    return SLEW_OK;
}

void slew_friction_map_free(slew_friction_map **m)
{
    if (!m || !*m)
        return;
    free((*m)->torque); /* one block */
    free(*m);
    *m = NULL;
}

/* The first clamped-free and the first flexible free-hub (spring-free,
 * kL/EI = 0, the hub's inertia) frequencies [Hz], payload included. */
static slew_status map_lines(const slew_system *sys, double *fc, double *fp)
{
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    slew_bc bc = {SLEW_BC_CLAMPED, 0, 0, d.tip_mass_nd, d.tip_inertia_nd,
                  d.tip_offset_nd};
    slew_mode md[2];
    if (st == SLEW_OK)
        st = slew_modes(&bc, 1, md);
    if (st != SLEW_OK)
        return st;
    *fc = SLEW_HZ(md[0].omega / d.tau0);
    bc.kind = SLEW_BC_SPRING;
    bc.hub_inertia = d.hub_inertia_nd;
    st = slew_modes(&bc, 2, md);
    if (st == SLEW_OK)
        *fp = SLEW_HZ(md[1].omega / d.tau0);
    return st;
}

slew_status slew_analysis_friction_map(const slew_system *sys, double from,
                                       double to, size_t points, size_t modes,
                                       double tip_deflection,
                                       slew_friction_map **out,
                                       slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    const int dflt = isnan(from) && isnan(to);
    if (!sys || (!dflt && !(from > 0 && to > from && isfinite(to))) ||
        points < 2 || points > 1000)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the friction range "
                                "needs 0 < from < to and 2..1000 points");
    /* The open loop: no servo, no controller, the amplifier at 0 V (a
     * shorted armature: the back-emf still damps the hub). */
    slew_system s0 = *sys;
    s0.Kp = s0.Kv = 0;
    s0.vmax = s0.imax = s0.sample_rate = s0.encoder_counts = 0;
    s0.backlash = 0;
    const double ratio = sys->friction_static > 0
                             ? sys->friction_coulomb / sys->friction_static
                             : 1.0;
    slew_friction_map *m = calloc(1, sizeof *m);
    double *blk = calloc(3 * points, sizeof *blk);
    if (!m || !blk) {
        free(m);
        free(blk);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    m->n = points;
    m->torque = blk;
    m->freq_hz = blk + points;
    m->stuck = blk + 2 * points;
    m->modes = modes;
    m->tip_deflection =
        isfinite(tip_deflection) ? tip_deflection : sys->length / 100;
    slew_status st = map_lines(&s0, &m->f_clamped, &m->f_pinned);
    if (st != SLEW_OK) {
        slew_detail_set_(detail, st, "cannot compute the clamped and free "
                         "frequencies: %s", slew_status_str(st));
        goto done;
    }
    /* 20 clamped-free periods, 50 samples per free-hub period */
    m->tend = 20 / m->f_clamped;
    slew_nlsim_spec spec;
    slew_nlsim_spec_default(&spec);
    /* clamped-free modes hold a stuck hub exactly and a free one well */
    spec.kind = SLEW_MODEL_CASE1;
    spec.modes = modes;
    spec.release = 1;
    spec.tip_deflection = m->tip_deflection;
    spec.tend = m->tend;
    spec.dt = 1 / (50 * fmax(m->f_pinned, m->f_clamped));
    spec.rtol = 1e-9; /* frequencies, not samples to 1e-8 */
    /* the root moment at release: the hold of the static shape */
    {
        slew_model *mo = NULL;
        plant_owner po = {0};
        st = slew_analysis_model(&s0, spec.kind, modes, &mo, detail);
        double *x0 = mo ? calloc(mo->nstates, sizeof *x0) : NULL;
        if (st == SLEW_OK && !x0)
            st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        if (st == SLEW_OK)
            st = plant_of(mo, 0, &po, detail);
        if (st == SLEW_OK)
            st = release_state(&po.p, s0.length, m->tip_deflection, x0,
                               &m->root_moment, detail);
        m->root_moment = fabs(m->root_moment);
        plant_free(&po);
        free(x0);
        slew_model_free(&mo);
        if (st != SLEW_OK)
            goto done;
    }
    if (dflt) { /* bracket the root moment at release */
        from = 1e-3 * m->root_moment;
        to = 10 * m->root_moment;
        if (!(from > 0 && isfinite(to))) {
            st = slew_detail_set_(detail, SLEW_ERR_RANGE, "no root moment at "
                                  "release to scale the friction range by");
            goto done;
        }
    }
    for (size_t k = 0; k < points; k++) {
        double T = from * pow(to / from, (double)k / (double)(points - 1));
        if (k == points - 1)
            T = to;
        s0.friction_static = T;
        s0.friction_coulomb = T * ratio;
        slew_time_response *r = NULL;
        slew_nlsim_stats stats;
        st = slew_analysis_nlsim(&s0, &spec, NULL, &r, &stats, detail);
        if (st == SLEW_OK)
            st = slew_time_dominant_frequency(
                r, 0, SLEW_OUT_TIP_DEFLECTION, 0,
                4 * fmax(m->f_clamped, m->f_pinned), &m->freq_hz[k]);
        slew_time_response_free(&r);
        if (st != SLEW_OK)
            goto done;
        m->torque[k] = T;
        m->stuck[k] = fmin(1.0, stats.stuck_time / m->tend);
        if (m->transition == 0 && stats.slip_events == 0 &&
            stats.stuck_time > 0)
            m->transition = T;
    }
done:
    if (st != SLEW_OK)
        slew_friction_map_free(&m);
    *out = m;
    return st;
}
