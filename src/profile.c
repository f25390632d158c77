/* Reference profiles for slew maneuvers: value and derivatives in closed
 * form, so the simulator can hold the input by its Hermite interpolant and
 * the tests can check that each profile starts and ends at rest. */
#include <math.h>
#include <string.h>

#include "slew.h"

#define TWO_PI 6.283185307179586476925286766559

static const char *const profile_names[SLEW_PROFILE_KIND_COUNT] = {
    "step", "ramp", "cycloidal", "quintic", "sine", "free"};

const char *slew_profile_name(slew_profile_kind kind)
{
    if ((int)kind < 0 || kind >= SLEW_PROFILE_KIND_COUNT)
        return "unknown";
    return profile_names[kind];
}

slew_status slew_profile_parse(const char *name, slew_profile_kind *kind)
{
    if (!name || !kind)
        return SLEW_ERR_ARG;
    for (int i = 0; i < SLEW_PROFILE_KIND_COUNT; i++) {
        if (strcmp(name, profile_names[i]) == 0) {
            *kind = (slew_profile_kind)i;
            return SLEW_OK;
        }
    }
    return SLEW_ERR_ARG;
}

slew_status slew_profile_check(const slew_profile *p)
{
    if (!p || (int)p->kind < 0 || p->kind >= SLEW_PROFILE_KIND_COUNT ||
        !isfinite(p->angle))
        return SLEW_ERR_ARG;
    int uses_duration = p->kind != SLEW_PROFILE_STEP &&
                        p->kind != SLEW_PROFILE_FREE;
    if (uses_duration && !(p->duration > 0 && isfinite(p->duration)))
        return SLEW_ERR_ARG;
    /* The rates up to the fourth, at most |angle| (2 pi)^4 / T^4, must be
     * representable (a 1e-300 s cycloid has none). */
    const double T = p->duration, T4 = T * T * T * T;
    if (uses_duration && p->angle != 0.0 &&
        !isfinite(fabs(p->angle) * TWO_PI * TWO_PI * TWO_PI * TWO_PI / T4))
        return SLEW_ERR_RANGE;
    return SLEW_OK;
}

void slew_profile_eval(const slew_profile *p, double t, int side,
                       double d[4])
{
    d[0] = d[1] = d[2] = d[3] = 0.0;
    if (p->kind == SLEW_PROFILE_FREE || t < 0 || (t == 0 && side < 0))
        return;
    const double a = p->angle;
    if (p->kind == SLEW_PROFILE_STEP) {
        d[0] = a;
        return;
    }
    const double T = p->duration;
    if (p->kind == SLEW_PROFILE_SINE) {
        /* Reduce the phase to one period first so that long runs keep
         * full accuracy in sin and cos. */
        double frac = t / T;
        frac -= floor(frac);
        const double w = TWO_PI / T, s = sin(TWO_PI * frac),
                     c = cos(TWO_PI * frac);
        d[0] = a * s;
        d[1] = a * w * c;
        d[2] = -a * w * w * s;
        d[3] = -a * w * w * w * c;
        return;
    }
    if (t > T || (t == T && side >= 0)) {
        d[0] = a; /* held at the final value, at rest */
        return;
    }
    const double tau = t / T;
    switch (p->kind) {
    case SLEW_PROFILE_RAMP:
        d[0] = a * tau;
        d[1] = a / T;
        break;
    case SLEW_PROFILE_CYCLOIDAL: {
        const double s = sin(TWO_PI * tau), h = sin(0.5 * TWO_PI * tau);
        d[0] = a * (tau - s / TWO_PI);
        /* 1 - cos(2 pi tau) = 2 sin^2(pi tau): no cancellation near the
         * ends, where the rate must come out as exactly zero. */
        d[1] = a / T * 2.0 * h * h;
        d[2] = a * TWO_PI / (T * T) * s;
        d[3] = a * TWO_PI * TWO_PI / (T * T * T) * cos(TWO_PI * tau);
        break;
    }
    case SLEW_PROFILE_QUINTIC: {
        const double r = 1.0 - tau;
        d[0] = a * tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
        d[1] = a / T * 30.0 * tau * tau * r * r;
        d[2] = a / (T * T) * 60.0 * tau * r * (1.0 - 2.0 * tau);
        d[3] = a / (T * T * T) * 60.0 * (1.0 + tau * (-6.0 + 6.0 * tau));
        break;
    }
    default:
        break;
    }
}

double slew_profile_max_d4(const slew_profile *p)
{
    const double a = fabs(p->angle), T = p->duration;
    switch (p->kind) {
    case SLEW_PROFILE_CYCLOIDAL: /* a (2 pi)^3 / T^4 |sin| */
        return a * TWO_PI * TWO_PI * TWO_PI / (T * T * T * T);
    case SLEW_PROFILE_QUINTIC: /* a 60 |12 tau - 6| / T^4 */
        return a * 360.0 / (T * T * T * T);
    case SLEW_PROFILE_SINE: {
        const double w = TWO_PI / T;
        return a * w * w * w * w;
    }
    default:
        return 0.0;
    }
}
