/* The physical system: defaults, validation, derived quantities
 * (docs/physics.md §2; paper Eqs. 13-18, armature inductance neglected). */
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
}

/* A field is checked by name so that the message can say which one. */
typedef struct {
    const char *name;
    size_t offset;
    int strictly_positive;
} field_rule;

static const field_rule rules[] = {
    {"length", offsetof(slew_system, length), 1},
    {"EI", offsetof(slew_system, EI), 1},
    {"rho", offsetof(slew_system, rho), 1},
    {"Kt", offsetof(slew_system, Kt), 1},
    {"Kb", offsetof(slew_system, Kb), 0},
    {"Ra", offsetof(slew_system, Ra), 1},
    {"Im", offsetof(slew_system, Im), 0},
    {"cv", offsetof(slew_system, cv), 0},
    {"gear_ratio", offsetof(slew_system, gear_ratio), 1},
    {"hub_inertia", offsetof(slew_system, hub_inertia), 0},
    {"Kp", offsetof(slew_system, Kp), 0},
    {"Kv", offsetof(slew_system, Kv), 0},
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
    d->paper_case = slew_paper_case(d->ratio);
}

slew_status slew_system_check(const slew_system *sys, const char **bad_field)
{
    if (bad_field)
        *bad_field = NULL;
    if (!sys)
        return SLEW_ERR_ARG;
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++) {
        double v = *(const double *)((const char *)sys + rules[i].offset);
        int ok = isfinite(v) && (rules[i].strictly_positive ? v > 0 : v >= 0);
        if (!ok) {
            if (bad_field)
                *bad_field = rules[i].name;
            return SLEW_ERR_ARG;
        }
    }
    /* Individually sane values can still combine into overflow or
     * underflow (a 1e200 m beam): every derived quantity must be finite,
     * and the ones that divide later must not vanish. */
    slew_derived d;
    derive_unchecked(sys, &d);
    const double vals[] = {d.k,     d.b_v,   d.J,
                           d.I_b,   d.tau0,  d.ratio,
                           d.hub_inertia_nd, d.damping_nd};
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
        if (!isfinite(vals[i])) {
            if (bad_field)
                *bad_field = "derived quantities overflow";
            return SLEW_ERR_RANGE;
        }
    }
    if (!(d.I_b > 0) || !(d.tau0 > 0)) {
        if (bad_field)
            *bad_field = "derived quantities vanish";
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
