/* The computes of slew report (slew_analysis_report, slew_analysis.h):
 * every part from the same computes the subcommands call, so that a
 * report and `slew poles/bode/compare/step/locus/friction-map/fit` show
 * the same numbers; a part that fails records why and the others go on.
 * Which models the maneuver shows is a reason code here; its words are
 * slew_write_report's. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"
#include "slew_fit.h"
#include "slew_nlsim.h"

/* Mode shapes drawn, and their grid. */
#define REPORT_SHAPES 4
#define REPORT_SHAPE_POINTS 201
/* The root locus: values of Kp, most modes. The friction map: torques,
 * modes. */
#define REPORT_LOCUS_POINTS 60
#define REPORT_LOCUS_MODES 6
#define REPORT_FRICTION_POINTS 7
#define REPORT_FRICTION_MODES 6

static const slew_model_kind report_models[SLEW_REPORT_MODELS] =
    SLEW_REPORT_MODEL_KINDS;
static const slew_model_kind compare_kinds[] = SLEW_REPORT_COMPARE_KINDS;

void slew_report_defaults(slew_report_options *o)
{
    *o = (slew_report_options){.modes = 4,
                               .angle = 0.5,
                               .duration = NAN,
                               .measured_out = SLEW_OUT_HUB_ANGLE};
}

/* The progress of the report: each compute's own fraction mapped into
 * its share [lo, hi] of the whole. */
typedef struct {
    const slew_analysis_settings *outer;
    double lo, hi;
} share;

static void share_progress(double fraction, void *ctx)
{
    const share *p = ctx;
    slew_analysis_report_progress(p->outer, p->lo + fraction * (p->hi - p->lo));
}

/* The report being computed: its results and the settings of its
 * computes (whose progress is the current share of the whole). */
typedef struct {
    slew_report_results *r;
    slew_analysis_settings set;
    share part;
} work;

/* The next computes take the share up to hi; the progress so far is
 * reported (1 at the end). */
static void next_share(work *w, double hi)
{
    if (w->part.hi > 0)
        slew_analysis_report_progress(w->part.outer, w->part.hi);
    w->part.lo = w->part.hi;
    w->part.hi = hi;
}

/* The end of a part's compute: ok, or failed with why (the detail, or the
 * status). 1 when the result stays. */
static int kept(slew_report_part *p, slew_status st, const slew_detail *d)
{
    p->ok = st == SLEW_OK;
    if (!p->ok) {
        const char *why = d && *d->text ? d->text : slew_status_str(st);
        snprintf(p->why, sizeof p->why, "%s", *why ? why : "failed");
    }
    return p->ok;
}

static void compute_poles(work *w)
{
    slew_report_results *r = w->r;
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        slew_model_choice c = {0, report_models[m]};
        slew_detail d = {{0}};
        if (!kept(&r->poles_part[m],
                  slew_analysis_poles(&r->sys, c, r->modes, &w->set,
                                      &r->poles[m], &d), &d))
            slew_poles_free(&r->poles[m]);
    }
    slew_model_choice c = {1, SLEW_MODEL_AUTO};
    slew_detail d = {{0}};
    /* Two exact poles more than the models have: what they miss. */
    if (!kept(&r->exact_part,
              slew_analysis_poles(&r->sys, c, r->modes + 2, &w->set,
                                  &r->exact, &d), &d))
        slew_poles_free(&r->exact);
}

static void compute_eigen(work *w)
{
    slew_report_results *r = w->r;
    const double beam[3] = {r->sys.length, r->sys.EI, r->sys.rho};
    const double j = r->der.hub_inertia_nd;
    /* every root condition carries the rig's tip payload */
    const double mu = r->der.tip_mass_nd, io = r->der.tip_inertia_nd,
                 c = r->der.tip_offset_nd;
#define PAY_ .tip_mass = mu, .tip_inertia = io, .tip_offset = c
    const slew_bc bc[SLEW_REPORT_NEIG] = {
        {.kind = SLEW_BC_PINNED, PAY_},
        {.kind = SLEW_BC_SPRING, .ratio = r->der.ratio, PAY_},
        {.kind = SLEW_BC_SPRING, .ratio = r->der.ratio, .hub_inertia = j, PAY_},
        {.kind = SLEW_BC_CLAMPED, PAY_}};
#undef PAY_
    size_t n = r->modes > SLEW_REPORT_EIGEN_ROWS ? r->modes
                                                 : SLEW_REPORT_EIGEN_ROWS;
    for (int e = 0; e < SLEW_REPORT_NEIG; e++) {
        if (e == SLEW_REPORT_EIG_SPRING_J && !(j > 0))
            continue; /* the same as SLEW_REPORT_EIG_SPRING */
        slew_detail d = {{0}};
        if (!kept(&r->eig_part[e],
                  slew_analysis_eigen(&bc[e], n, beam, &r->eig[e], &d), &d))
            slew_eigen_table_free(&r->eig[e]);
    }
    slew_detail d = {{0}};
    size_t ns = r->modes < REPORT_SHAPES ? r->modes : REPORT_SHAPES;
    if (!kept(&r->shapes_part,
              slew_analysis_modes(&bc[SLEW_REPORT_EIG_SPRING_J], ns,
                                  REPORT_SHAPE_POINTS, &r->shapes, &d), &d))
        slew_mode_grid_free(&r->shapes);
}

static void compute_bode(work *w)
{
    slew_report_results *r = w->r;
    slew_model_choice c[1 + SLEW_REPORT_MODELS] = {{1, SLEW_MODEL_AUTO}};
    size_t nc = 1;
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (r->poles[m]) /* the models that can be built */
            c[nc++] = (slew_model_choice){0, report_models[m]};
    static const slew_output out[2] = {SLEW_OUT_HUB_ANGLE, SLEW_OUT_TIP_ANGLE};
    for (int k = 0; k < 2; k++) {
        next_share(w, w->part.hi + 0.05);
        slew_freq_spec where = {NULL, 0, NAN, NAN, 0};
        slew_detail d = {{0}};
        if (!kept(&r->bode_part[k],
                  slew_analysis_freqresp(&r->sys, c, nc, r->modes, out[k],
                                         &where, &w->set, &r->bode[k], &d),
                  &d))
            slew_freqresp_free(&r->bode[k]);
    }
}

/* The measured response, the exact one on its grid and the fit of the
 * options' keys. */
static slew_status compute_measured(work *w, const slew_report_options *o)
{
    slew_report_results *r = w->r;
    size_t n = o->measured_n;
    if (n == 0)
        return SLEW_OK;
    r->fit_asked = o->nfit > 0;
    r->measured_out = o->measured_out;
    r->measured_exact = malloc(2 * n * sizeof *r->measured_exact);
    if (!r->measured_exact)
        return SLEW_ERR_NOMEM;
    slew_detail d = {{0}};
    slew_status st = slew_fit_model_frf(&r->sys, o->measured_out,
                                        o->measured_w, n, r->measured_exact,
                                        &d);
    if (!kept(&r->fit_part, st, &d)) {
        free(r->measured_exact);
        r->measured_exact = NULL;
        return SLEW_OK;
    }
    r->measured_n = n;
    r->measured_w = o->measured_w;
    r->measured_H = o->measured_H;
    if (!o->nfit)
        return SLEW_OK;
    slew_fit_settings set;
    slew_fit_defaults(&set);
    set.output = o->measured_out;
    slew_fit_frf_data data = {n, o->measured_w, o->measured_H};
    st = slew_fit_frf(&r->sys, o->fit_keys, o->nfit, &data, &set, &r->fit, &d);
    if (st == SLEW_OK)
        st = slew_fit_model_frf(&r->fit->fitted, o->measured_out,
                                o->measured_w, n, r->measured_exact + n, &d);
    if (!kept(&r->fit_part, st, &d)) {
        slew_fit_free(&r->fit);
        return SLEW_OK;
    }
    for (size_t j = 0; o->fit_names && j < o->nfit; j++)
        if (o->fit_names[j])
            snprintf(r->fit->params[j].name, sizeof r->fit->params[j].name,
                     "%s", o->fit_names[j]);
    r->measured_fitted = r->measured_exact + n;
    return SLEW_OK;
}

static void compute_compare(work *w)
{
    slew_report_results *r = w->r;
    slew_detail d = {{0}};
    slew_status st = slew_analysis_compare(
        &r->sys, compare_kinds, sizeof compare_kinds / sizeof *compare_kinds,
        1, r->modes, &w->set, &r->compare, &d);
    if (!kept(&r->compare_part, st, &d))
        slew_compare_free(&r->compare);
    next_share(w, 6.0 / 7);
    st = slew_analysis_map(&r->sys, report_models, SLEW_REPORT_MODELS,
                           r->modes, &w->set, &r->map, &d);
    if (!kept(&r->map_part, st, &d))
        slew_map_free(&r->map);
    /* The model the comparison rates closest to the exact solution, among
     * those whose static gains are right when there is one. */
    long i = slew_compare_best(r->compare, r->modes, 1, &r->set);
    r->best_static_ok = i >= 0;
    if (i < 0)
        i = slew_compare_best(r->compare, r->modes, 0, &r->set);
    r->best = -1;
    for (int m = 0; i >= 0 && m < SLEW_REPORT_MODELS; m++)
        if (report_models[m] == r->compare->rows[i].kind)
            r->best = m;
}

static void compute_step(work *w, const slew_report_options *o)
{
    slew_report_results *r = w->r;
    /* Shown: the best model, the clamped-free textbook one (what that
     * assumption costs) and the paper's model for this kL/EI, each once,
     * among those that can be built. */
    slew_model_kind kinds[3];
    size_t nk = 0;
    int best = r->best, paper = r->der.paper_case - 1; /* case1..case3 */
    if (best >= 0) {
        r->step_shown[nk] = SLEW_REPORT_SHOWN_BEST;
        kinds[nk++] = report_models[best];
    }
    if (best != 0 && r->poles[0]) {
        r->step_shown[nk] = SLEW_REPORT_SHOWN_TEXTBOOK;
        kinds[nk++] = report_models[0];
    }
    if (paper > 0 && paper < 3 && paper != best && r->poles[paper]) {
        r->step_shown[nk] = SLEW_REPORT_SHOWN_PAPER;
        kinds[nk++] = report_models[paper];
    }
    if (nk == 0) {
        slew_detail d;
        snprintf(d.text, sizeof d.text, "no closed-loop model can be built");
        kept(&r->step_part, SLEW_ERR_ARG, &d);
        return;
    }
    slew_time_spec spec = {
        .kinds = kinds, .nkinds = nk, .modes = r->modes,
        .profile = {SLEW_PROFILE_CYCLOIDAL, o->angle, o->duration},
        .tend = NAN, .dt = NAN};
    /* The maneuver is shown for tail_periods after the profile: waiting
     * for a lightly damped mode to settle (slew step's default, up to
     * settle_max_periods) would leave the figure a flat line of hundreds of
     * seconds and coarsen its step. The window policy stays the one of
     * slew_analysis_time_window, with its settling wait capped there. */
    slew_analysis_settings shown = w->set;
    shown.settle_max_periods = shown.tail_periods;
    shown.default_samples = SLEW_REPORT_STEP_SAMPLES;
    slew_detail d = {{0}};
    if (!kept(&r->step_part,
              slew_analysis_time(&r->sys, &spec, &shown, &r->step, &d), &d))
        slew_time_response_free(&r->step);
}

/* The design view: the exact loop and servo as Kp goes from a hundredth
 * to a hundred times the system's (nothing to vary without a Kp). */
static void compute_locus(work *w)
{
    slew_report_results *r = w->r;
    slew_detail d = {{0}};
    slew_status st;
    double kp = r->sys.Kp;
    if (!(kp > 0)) {
        st = SLEW_ERR_ARG;
        snprintf(d.text, sizeof d.text, "Kp = 0: no position gain to vary");
    } else {
        const slew_model_choice ch[2] = {{1, SLEW_MODEL_AUTO},
                                         {0, SLEW_MODEL_SERVO}};
        size_t modes = r->modes < REPORT_LOCUS_MODES ? r->modes
                                                     : REPORT_LOCUS_MODES;
        st = slew_analysis_locus(&r->sys, SLEW_LOCUS_KP, kp / 100, kp * 100,
                                 REPORT_LOCUS_POINTS, ch, 2, modes, &w->set,
                                 &r->locus, &d);
    }
    if (!kept(&r->locus_part, st, &d))
        slew_locus_free(&r->locus);
}

/* A system with hub friction: the friction map over the library's torque
 * range, at 7 torques (each an open-loop simulation, ~0.6 s). */
static void compute_friction(work *w)
{
    slew_report_results *r = w->r;
    if (!(r->sys.friction_static > 0))
        return;
    slew_detail d = {{0}};
    slew_status st = slew_analysis_friction_map(
        &r->sys, NAN, NAN, REPORT_FRICTION_POINTS, REPORT_FRICTION_MODES, NAN,
        &r->friction, &d);
    if (!kept(&r->friction_part, st, &d))
        slew_friction_map_free(&r->friction);
}

static slew_status check_options(const slew_report_options *o,
                                 slew_detail *detail)
{
    if (o->modes < 1 || o->modes > SLEW_REPORT_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "modes = %zu: give 1..%d", o->modes,
                                SLEW_REPORT_MAX_MODES);
    if (!(o->angle > 0) || !isfinite(o->angle))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "angle = %g: give a finite angle > 0",
                                o->angle);
    if (!isnan(o->duration) && (!(o->duration > 0) || !isfinite(o->duration)))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "duration = %g: give a finite time > 0 (or "
                                "NAN)", o->duration);
    if (o->measured_n &&
        ((o->measured_out != SLEW_OUT_HUB_ANGLE &&
          o->measured_out != SLEW_OUT_TIP_ANGLE) ||
         !o->measured_w || !o->measured_H))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "a measured response needs its frequencies, "
                                "values and an output of hub_angle or "
                                "tip_angle");
    if (o->nfit && (!o->measured_n || !o->fit_keys))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "a fit needs its keys and a measured "
                                "response");
    return SLEW_OK;
}

slew_status slew_analysis_report(const slew_system *sys,
                                 const slew_report_options *o,
                                 const slew_analysis_settings *s,
                                 slew_report_results **out,
                                 slew_detail *detail)
{
    if (out)
        *out = NULL;
    if (detail)
        detail->text[0] = '\0';
    if (!sys || !o || !out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "NULL argument");
    slew_status st = check_options(o, detail);
    if (st == SLEW_OK && s)
        st = slew_analysis_check(s, detail);
    if (st != SLEW_OK)
        return st;
    slew_report_results *r = calloc(1, sizeof *r);
    if (!r)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    work w = {.r = r};
    r->sys = *sys;
    r->modes = o->modes;
    if (s)
        r->set = *s;
    else
        slew_analysis_defaults(&r->set);
    r->set.progress = NULL;
    r->set.progress_ctx = NULL;
    st = slew_system_derive(&r->sys, &r->der);
    if (st != SLEW_OK) {
        slew_report_results_free(&r);
        return slew_detail_set_(detail, st, "derived quantities");
    }
    w.set = r->set;
    if (s && s->progress) {
        w.part.outer = s;
        w.set.progress = share_progress;
        w.set.progress_ctx = &w.part;
    }
    /* The shares of the whole: what each part takes on the default
     * system, roughly. */
    next_share(&w, 1.0 / 7);
    compute_poles(&w);
    next_share(&w, 1.0 / 7 + 0.02);
    compute_eigen(&w);
    compute_bode(&w); /* two shares of 0.05 */
    next_share(&w, 3.0 / 7);
    st = compute_measured(&w, o);
    next_share(&w, 3.0 / 7 + 0.05);
    compute_compare(&w); /* and the map, up to 6/7 */
    next_share(&w, 6.0 / 7 + 0.08);
    compute_step(&w, o);
    next_share(&w, 1);
    compute_locus(&w);
    compute_friction(&w);
    next_share(&w, 1);
    if (st != SLEW_OK) {
        slew_report_results_free(&r);
        return slew_detail_set_(detail, st, "out of memory");
    }
    *out = r;
    return SLEW_OK;
}

void slew_report_results_free(slew_report_results **rp)
{
    if (!rp || !*rp)
        return;
    slew_report_results *r = *rp;
    for (int e = 0; e < SLEW_REPORT_NEIG; e++)
        slew_eigen_table_free(&r->eig[e]);
    slew_mode_grid_free(&r->shapes);
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        slew_poles_free(&r->poles[m]);
    slew_poles_free(&r->exact);
    slew_freqresp_free(&r->bode[0]);
    slew_freqresp_free(&r->bode[1]);
    slew_compare_free(&r->compare);
    slew_map_free(&r->map);
    slew_time_response_free(&r->step);
    slew_locus_free(&r->locus);
    slew_friction_map_free(&r->friction);
    slew_fit_free(&r->fit);
    free(r->measured_exact);
    free(r);
    *rp = NULL;
}
