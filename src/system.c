/* The physical system: defaults, validation, derived quantities
 * (docs/physics.md §2; paper Eqs. 13-18, armature inductance neglected). */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "slew.h"

void slew_system_default(slew_system *sys)
{
    if (!sys)
        return;
    /* An aluminium strip 1 m x 50 mm x 3 mm (E = 70 GPa, 2700 kg/m^3) on a
     * direct-drive servo whose stiffness k = Kt Kp / Ra = 7.875 N m/rad
     * equals EI/L: kL/EI = 1, the middle of the paper's case 2. */
    sys->length = 1.0;
    sys->EI = 7.875;
    sys->rho = 0.405;
    sys->Kt = 0.1;
    sys->Kb = 0.1;
    sys->Ra = 2.0;
    sys->Im = 1e-4;
    sys->cv = 1e-4;
    sys->gear_ratio = 1.0;
    sys->hub_inertia = 0.0;
    sys->Kp = 157.5;
    sys->Kv = 0.0;
    sys->payload_mass = sys->payload_inertia = sys->payload_offset = 0.0;
    sys->shaft_stiffness = sys->kelvin_voigt = sys->modal_damping = 0.0;
    sys->La = sys->gauge_at = sys->thickness = 0.0;
    sys->friction_static = sys->friction_coulomb = 0.0;
    sys->vmax = sys->imax = sys->backlash = 0.0;
    sys->sample_rate = sys->encoder_counts = 0.0;
}

unsigned slew_system_nonlinear(const slew_system *s)
{
    if (!s)
        return 0;
    return (s->friction_static > 0 || s->friction_coulomb > 0
                ? SLEW_NONLINEAR_FRICTION
                : 0u) |
           (s->vmax > 0 || s->imax > 0 ? SLEW_NONLINEAR_AMPLIFIER : 0u) |
           (s->backlash > 0 ? SLEW_NONLINEAR_BACKLASH : 0u) |
           (s->sample_rate > 0 ? SLEW_NONLINEAR_SAMPLED : 0u);
}

const char *slew_nonlinear_name(unsigned f)
{
    static const char *const names[] = {"friction.static", "amplifier.vmax",
                                        "gear.backlash",
                                        "controller.sample_rate"};
    for (unsigned b = 0; b < sizeof names / sizeof names[0]; b++)
        if (f & (1u << b))
            return names[b];
    return "";
}

unsigned slew_system_features(const slew_system *s)
{
    if (!s)
        return 0;
    return (s->payload_mass > 0 || s->payload_inertia > 0
                ? SLEW_FEATURE_PAYLOAD
                : 0u) |
           (s->shaft_stiffness > 0 ? SLEW_FEATURE_SHAFT : 0u) |
           (s->kelvin_voigt > 0 ? SLEW_FEATURE_KELVIN_VOIGT : 0u) |
           (s->modal_damping > 0 ? SLEW_FEATURE_MODAL_DAMPING : 0u) |
           (s->La > 0 ? SLEW_FEATURE_INDUCTANCE : 0u) |
           (s->thickness > 0 ? SLEW_FEATURE_STRAIN : 0u);
}

const char *slew_feature_name(unsigned f)
{
    static const char *const names[] = {
        "payload.mass",      "shaft.stiffness", "beam.kelvin_voigt",
        "beam.modal_damping", "motor.La",       "sensor.thickness"};
    for (unsigned b = 0; b < sizeof names / sizeof names[0]; b++)
        if (f & (1u << b))
            return names[b];
    return "";
}

/* A field is checked by name so that the message can say which one. */
typedef struct {
    const char *name;
    size_t offset;
    int sign; /* POSITIVE, NONNEGATIVE or ANY (finite) */
    const char *subnormal; /* the message for 0 < |v| < DBL_MIN */
} field_rule;

enum { ANY = -1, NONNEGATIVE = 0, POSITIVE = 1 };

#define SLEW_FIELD_(name, pos)                                                \
    {#name, offsetof(slew_system, name), pos,                                 \
     #name " is a subnormal number, below 2.2e-308"}

static const field_rule rules[] = {
    SLEW_FIELD_(length, 1), SLEW_FIELD_(EI, 1),
    SLEW_FIELD_(rho, 1),    SLEW_FIELD_(Kt, 1),
    SLEW_FIELD_(Kb, 0),     SLEW_FIELD_(Ra, 1),
    SLEW_FIELD_(Im, 0),     SLEW_FIELD_(cv, 0),
    SLEW_FIELD_(gear_ratio, 1), SLEW_FIELD_(hub_inertia, 0),
    SLEW_FIELD_(Kp, 0),     SLEW_FIELD_(Kv, ANY),
    SLEW_FIELD_(payload_mass, 0), SLEW_FIELD_(payload_inertia, 0),
    SLEW_FIELD_(payload_offset, ANY), SLEW_FIELD_(shaft_stiffness, 0),
    SLEW_FIELD_(kelvin_voigt, 0), SLEW_FIELD_(modal_damping, 0),
    SLEW_FIELD_(La, 0), SLEW_FIELD_(gauge_at, 0), SLEW_FIELD_(thickness, 0),
    SLEW_FIELD_(friction_static, 0), SLEW_FIELD_(friction_coulomb, 0),
    SLEW_FIELD_(vmax, 0), SLEW_FIELD_(imax, 0), SLEW_FIELD_(backlash, 0),
    SLEW_FIELD_(sample_rate, 0), SLEW_FIELD_(encoder_counts, 0),
};

static void derive_unchecked(const slew_system *s, slew_derived *d)
{
    double ng = s->gear_ratio;
    d->k = ng * s->Kt * s->Kp / s->Ra;
    d->b_v = (s->cv + s->Kb * s->Kt / s->Ra) * ng * ng +
             ng * s->Kt * s->Kv / s->Ra;
    d->J = s->Im * ng * ng + s->hub_inertia;
    d->I_b = s->rho * s->length * s->length * s->length / 3.0;
    d->tau0 = s->length * s->length * sqrt(s->rho / s->EI);
    d->ratio = d->k * s->length / s->EI;
    d->hub_inertia_nd = d->J / (s->rho * s->length * s->length * s->length);
    d->damping_nd = d->b_v * s->length / (s->EI * d->tau0);
    double rl3 = s->rho * s->length * s->length * s->length;
    double arm = s->length + s->payload_offset;
    d->I_payload = s->payload_mass * arm * arm + s->payload_inertia;
    d->tip_mass_nd = s->payload_mass / (s->rho * s->length);
    d->tip_inertia_nd = s->payload_inertia / rl3;
    d->tip_offset_nd = s->payload_offset / s->length;
    d->J_motor = s->Im * ng * ng;
    d->b_electrical = ng * s->Kt * (s->Kv + s->Kb * ng) / s->Ra;
    d->shaft_nd = s->shaft_stiffness * s->length / s->EI;
    d->kelvin_voigt_nd = s->kelvin_voigt / d->tau0;
    d->inductance_nd = s->La / (s->Ra * d->tau0);
    d->paper_case = slew_paper_case(d->ratio);
}

/* Individually sane values can still combine into overflow or underflow
 * (a 1e200 m beam, EI = 1e308 with Ra = 1e300): every derived quantity
 * must be finite, the ones that divide later must not vanish, and the
 * nondimensional ones must lie where the eigenanalysis works. Returns what
 * is wrong, in the user's terms, or NULL. */
static const char *derived_problem(const slew_system *s, const slew_derived *d)
{
    static const struct {
        size_t offset;
        const char *overflow;
    } finite_rules[] = {
        {offsetof(slew_derived, k),
         "derived quantity k = N_g Kt Kp / Ra overflows"},
        {offsetof(slew_derived, b_v),
         "derived quantity b_v = (cv + Kb Kt / Ra) N_g^2 + N_g Kt Kv / Ra "
         "overflows"},
        {offsetof(slew_derived, J),
         "derived quantity J = Im N_g^2 + hub inertia overflows"},
        {offsetof(slew_derived, I_b),
         "derived quantity I_b = rho L^3 / 3 overflows"},
        {offsetof(slew_derived, tau0),
         "derived quantity tau0 = L^2 sqrt(rho / EI) overflows"},
        {offsetof(slew_derived, ratio),
         "derived quantity kL/EI overflows"},
        {offsetof(slew_derived, hub_inertia_nd),
         "derived quantity j = J / (rho L^3) overflows"},
        {offsetof(slew_derived, damping_nd),
         "derived quantity b = b_v L / (EI tau0) overflows"},
        {offsetof(slew_derived, I_payload),
         "derived quantity m (L + c)^2 + J_p (the payload about the hub) "
         "overflows"},
        {offsetof(slew_derived, tip_mass_nd),
         "derived quantity m / (rho L) overflows"},
        {offsetof(slew_derived, tip_inertia_nd),
         "derived quantity J_p / (rho L^3) overflows"},
        {offsetof(slew_derived, b_electrical),
         "derived quantity N_g Kt (Kv + Kb N_g) / Ra overflows"},
        {offsetof(slew_derived, shaft_nd),
         "derived quantity k_s L / EI overflows"},
        {offsetof(slew_derived, kelvin_voigt_nd),
         "derived quantity kelvin_voigt / tau0 overflows"},
        {offsetof(slew_derived, inductance_nd),
         "derived quantity La / (Ra tau0) overflows"},
    };
    for (size_t i = 0; i < sizeof finite_rules / sizeof finite_rules[0];
         i++) {
        double v = *(const double *)((const char *)d + finite_rules[i].offset);
        if (!isfinite(v))
            return finite_rules[i].overflow;
    }
    if (!(d->I_b >= DBL_MIN))
        return "derived quantity I_b = rho L^3 / 3 underflows (below "
               "2.2e-308)";
    if (!(d->tau0 >= SLEW_TAU0_MIN))
        return "derived quantity tau0 = L^2 sqrt(rho / EI) is below 1e-140 s";
    if (!(d->tau0 <= SLEW_TAU0_MAX))
        return "derived quantity tau0 = L^2 sqrt(rho / EI) is above 1e140 s";
    if (d->hub_inertia_nd > SLEW_HUB_INERTIA_MAX)
        return "derived quantity j = J / (rho L^3) is above 1e12";
    /* Kp > 0 is a servo; a stiffness that rounds to (nearly) nothing would
     * make it read as "no position feedback" (kL/EI = 0). */
    if (s->Kp > 0 && !(d->ratio >= SLEW_RATIO_MIN * (1.0 + d->hub_inertia_nd)))
        return "derived quantity kL/EI = N_g Kt Kp L / (Ra EI) is below "
               "1e-300 (1 + j) though Kp > 0";
    return NULL;
}

slew_status slew_system_check(const slew_system *sys, const char **bad_field)
{
    if (bad_field)
        *bad_field = NULL;
    if (!sys)
        return SLEW_ERR_ARG;
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++) {
        double v = *(const double *)((const char *)sys + rules[i].offset);
        int ok = isfinite(v) && (rules[i].sign == POSITIVE      ? v > 0
                                 : rules[i].sign == NONNEGATIVE ? v >= 0
                                                                : 1);
        if (!ok) {
            if (bad_field)
                *bad_field = rules[i].name;
            return SLEW_ERR_ARG;
        }
    }
    /* A subnormal value has lost its precision already, and dividing by
     * one (Ra = 1.6e-318) overflows what follows. */
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++) {
        double v = *(const double *)((const char *)sys + rules[i].offset);
        if (v != 0 && fabs(v) < DBL_MIN) {
            if (bad_field)
                *bad_field = rules[i].subnormal;
            return SLEW_ERR_RANGE;
        }
    }
    /* Bounds that involve a second field or a limit other than 0. */
    const char *bound = !(sys->payload_offset > -sys->length)
                            ? "payload_offset (must be > -length: the "
                              "payload's centre beyond the hub)"
                        : !(sys->modal_damping < 1.0)
                            ? "modal_damping (must be below 1)"
                        : !(sys->gauge_at <= sys->length)
                            ? "gauge_at (must lie on the beam, <= length)"
                        : sys->friction_static > 0 &&
                                sys->friction_static < sys->friction_coulomb
                            ? "friction_static (the breakaway torque must "
                              "be >= the Coulomb torque, or 0)"
                        : !(sys->encoder_counts <= SLEW_ENCODER_COUNTS_MAX) ||
                                sys->encoder_counts != floor(sys->encoder_counts)
                            ? "encoder_counts (must be a whole number up to "
                              "1e12)"
                            : NULL;
    if (bound) {
        if (bad_field)
            *bad_field = bound;
        return SLEW_ERR_ARG;
    }
    slew_derived d;
    derive_unchecked(sys, &d);
    const char *why = derived_problem(sys, &d);
    if (why) {
        if (bad_field)
            *bad_field = why;
        return SLEW_ERR_RANGE;
    }
    return SLEW_OK;
}

slew_status slew_system_derive(const slew_system *sys, slew_derived *out)
{
    if (!out)
        return SLEW_ERR_ARG;
    slew_status st = slew_system_check(sys, NULL);
    if (st != SLEW_OK)
        return st;
    derive_unchecked(sys, out);
    return SLEW_OK;
}

int slew_paper_case(double ratio)
{
    /* The paper's rough regions; the boundaries 1 and 10 belong to case 2
     * (NaN lands in case 3, whose model has the fewest assumptions). */
    if (ratio > 10.0)
        return 1;
    if (ratio >= 1.0)
        return 2;
    return 3;
}
