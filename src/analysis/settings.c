/* The analysis settings (one definition of every threshold, band, grid
 * size and time-window rule) and the model-building helper with its
 * explanations. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "analysis_internal.h"

void slew_analysis_defaults(slew_analysis_settings *s)
{
    *s = (slew_analysis_settings){
        .verdict_tol = 0.01,
        .response_tol = 0.1,
        .static_probe = 1e-9,
        .band_lo = 0.05,
        .band_hi = 2,
        .freq_points = 400,
        .compare_lo = 1e-3,
        .compare_points = 300,
        .map_from = 1e-3,
        .map_to = 1e4,
        .map_points = 57,
        .maneuver_periods = 2,
        .tail_periods = 3,
        .rest_periods = 5,
        .settle_tol = 0.02,
        .settle_max_periods = 500,
        .rise_from = 0.1,
        .rise_to = 0.9,
        .settle_band = 0.02,
        .period_samples = 20,
        .maneuver_samples = 400,
        .default_samples = 200000,
        .max_samples = 10000000,
        .step_model = SLEW_MODEL_SERVO,
    };
}

slew_status slew_detail_set_(slew_detail *detail, slew_status st,
                             const char *fmt, ...)
{
    if (detail) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(detail->text, sizeof detail->text, fmt, ap);
        va_end(ap);
    }
    return st;
}

const slew_analysis_settings *slew_settings_or_default_(
    const slew_analysis_settings *s, slew_analysis_settings *tmp)
{
    if (s)
        return s;
    slew_analysis_defaults(tmp);
    return tmp;
}

slew_status slew_settings_checked_(const slew_analysis_settings *in,
                                   slew_analysis_settings *tmp,
                                   const slew_analysis_settings **s,
                                   const slew_system *sys, slew_derived *d,
                                   slew_detail *detail)
{
    *s = slew_settings_or_default_(in, tmp);
    slew_status st = slew_analysis_check(*s, detail);
    if (st == SLEW_OK && d && (st = slew_system_derive(sys, d)) != SLEW_OK)
        return slew_detail_set_(detail, st, "bad system");
    return st;
}

static int fraction(double x) { return x > 0 && x < 1; }
static int positive(double x) { return x > 0 && isfinite(x); }

slew_status slew_analysis_check(const slew_analysis_settings *s,
                                slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!s)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "no settings");
#define BAD_(cond, field)                                                    \
    if (!(cond))                                                             \
        return slew_detail_set_(detail, SLEW_ERR_ARG, "settings: %s out of " \
                                "range", field)
    BAD_(fraction(s->verdict_tol), "verdict_tol");
    BAD_(fraction(s->response_tol), "response_tol");
    BAD_(fraction(s->static_probe), "static_probe");
    BAD_(positive(s->band_lo), "band_lo");
    BAD_(positive(s->band_hi), "band_hi");
    BAD_(s->freq_points >= 2, "freq_points");
    BAD_(fraction(s->compare_lo), "compare_lo");
    BAD_(s->compare_points >= 2, "compare_points");
    BAD_(positive(s->map_from) && positive(s->map_to) &&
             (s->map_to > s->map_from || s->map_points == 1),
         "map_from/map_to"); /* one point: map_from only */
    BAD_(s->map_points >= 1, "map_points");
    BAD_(positive(s->maneuver_periods), "maneuver_periods");
    BAD_(positive(s->tail_periods), "tail_periods");
    BAD_(positive(s->rest_periods), "rest_periods");
    BAD_(fraction(s->settle_tol), "settle_tol");
    BAD_(positive(s->settle_max_periods), "settle_max_periods");
    BAD_(fraction(s->rise_from), "rise_from");
    BAD_(fraction(s->rise_to) && s->rise_to > s->rise_from, "rise_to");
    BAD_(fraction(s->settle_band), "settle_band");
    BAD_(s->period_samples >= 2, "period_samples");
    BAD_(s->maneuver_samples >= 2, "maneuver_samples");
    BAD_(s->default_samples >= 2 && s->max_samples >= s->default_samples,
         "default_samples/max_samples");
    BAD_((unsigned)s->step_model < SLEW_MODEL_KIND_COUNT, "step_model");
#undef BAD_
    return SLEW_OK;
}

slew_status slew_model_choice_parse(const char *name, slew_model_choice *c)
{
    if (!name || !c)
        return SLEW_ERR_ARG;
    if (strcmp(name, "exact") == 0) {
        *c = (slew_model_choice){1, SLEW_MODEL_AUTO};
        return SLEW_OK;
    }
    slew_model_kind k;
    if (slew_model_parse(name, &k) != SLEW_OK)
        return SLEW_ERR_ARG;
    *c = (slew_model_choice){0, k};
    return SLEW_OK;
}

slew_status slew_analysis_model(const slew_system *sys, slew_model_kind kind,
                                size_t modes, slew_model **out,
                                slew_detail *detail)
{
    double rc = NAN;
    slew_status st = slew_model_create(sys, kind, modes, out, &rc);
    if (st == SLEW_OK)
        return st;
    if (st == SLEW_ERR_ILLCOND && sys->shaft_stiffness > 0 && sys->Im == 0)
        return slew_detail_set_(detail, st, "shaft.stiffness: a compliant "
                                "shaft needs a motor-side inertia (motor.Im "
                                "> 0), else M is singular");
    if (st == SLEW_ERR_ILLCOND) {
        if (rc > 0)
            return slew_detail_set_(detail, st, "M is singular or badly "
                                    "conditioned (condition number %.2g); "
                                    "use case3 or servo", 1.0 / rc);
        return slew_detail_set_(detail, st, "M is singular or badly "
                                "conditioned (not positive definite); use "
                                "case3 or servo");
    }
    unsigned extra = slew_system_features(sys) & ~SLEW_MODEL_FEATURES;
    if (st == SLEW_ERR_UNSUPPORTED && extra)
        return slew_detail_set_(detail, st, "%s: the truncated models do not "
                                "build this rig feature yet",
                                slew_feature_name(extra));
    if (st == SLEW_ERR_UNSUPPORTED && sys->La > 0 &&
        (kind == SLEW_MODEL_OPEN_CLAMPED || kind == SLEW_MODEL_OPEN_PINNED))
        return slew_detail_set_(detail, st, "motor.La: a torque-input open "
                                "loop takes the current as given (its "
                                "voltage output would miss La di/dt); use a "
                                "closed-loop model");
    if (st == SLEW_ERR_UNSUPPORTED && kind == SLEW_MODEL_SERVO)
        return slew_detail_set_(detail, st, "Kp = 0: the servo model is "
                                "built on the closed-loop modes, which need "
                                "a position gain (without one the beam has a "
                                "rigid-body mode and theta_ref does not "
                                "act); use open-pinned, case3 or a Kp > 0");
    slew_derived d;
    if (st == SLEW_ERR_RANGE && slew_system_derive(sys, &d) == SLEW_OK &&
        d.ratio > SLEW_MODEL_RATIO_MAX)
        return slew_detail_set_(detail, st, "kL/EI = %.3g is above %.0e, "
                                "where the paper's case models lose their "
                                "flexible poles to rounding; use servo or "
                                "exact", d.ratio, SLEW_MODEL_RATIO_MAX);
    if (st == SLEW_ERR_RANGE && modes <= SLEW_MODEL_MAX_MODES)
        return slew_detail_set_(detail, st, "cannot build model %s with %zu "
                                "modes: its matrices would hold inf or NaN "
                                "(the system's scales combine beyond double "
                                "range); check the units",
                                slew_model_name(kind), modes);
    return slew_detail_set_(detail, st, "cannot build model %s with %zu "
                            "modes: %s", slew_model_name(kind), modes,
                            slew_status_str(st));
}

void slew_analysis_report_progress(const slew_analysis_settings *s,
                                   double fraction)
{
    if (s && s->progress)
        s->progress(fraction, s->progress_ctx);
}

slew_status slew_exact_fail_(const slew_system *sys, slew_status st,
                             slew_detail *detail, const char *what)
{
    unsigned extra = slew_system_features(sys) & ~SLEW_EXACT_FEATURES &
                     ~(unsigned)(SLEW_FEATURE_MODAL_DAMPING);
    if (st == SLEW_ERR_UNSUPPORTED && extra)
        return slew_detail_set_(detail, st, "%s: the exact solution does not "
                                "handle this rig feature yet",
                                slew_feature_name(extra));
    if (st == SLEW_ERR_RANGE && sys->kelvin_voigt > 0)
        return slew_detail_set_(detail, st, "cannot compute %s: with "
                                "Kelvin-Voigt damping only the poles inside "
                                "|s| < 1/(2T) = %g rad/s can be counted (real "
                                "poles accumulate at s = -1/T): ask for fewer poles",
                                what, 0.5 / sys->kelvin_voigt);
    return slew_detail_set_(detail, st, "cannot compute %s: %s", what,
                            slew_status_str(st));
}
