/* What `slew info` echoes of a system, and the unit slips its numbers
 * suggest (thresholds in slew_analysis.h). */
#include <math.h>

#include "analysis_internal.h"

slew_status slew_system_plausibility(const slew_system *sys,
                                     slew_plausibility *out)
{
    if (!sys || !out)
        return SLEW_ERR_ARG;
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    const slew_bc clamped = {.kind = SLEW_BC_CLAMPED};
    double beta1;
    st = slew_eigen_roots(&clamped, 1, &beta1);
    if (st != SLEW_OK)
        return st;
    slew_plausibility p = {
        .beam_mass = sys->rho * sys->length,
        .rotating_inertia = d.I_b + d.J,
        .f1_clamped = SLEW_HZ(beta1 * beta1 / d.tau0),
        /* EI = E b h^3 / 12 and rho = rho_v b h give h^2 = 12 EI / (rho
         * E / rho_v): the stiffest material gives the thinnest strip. */
        .thinnest_strip = sqrt(12.0 * sys->EI / sys->rho /
                               SLEW_PLAUSIBLE_SPECIFIC_MODULUS_MAX),
        .flags = 0,
    };
    if (sys->rho > SLEW_PLAUSIBLE_RHO_MAX)
        p.flags |= SLEW_IMPLAUSIBLE_RHO;
    else if (p.thinnest_strip < SLEW_PLAUSIBLE_THICKNESS_MIN)
        p.flags |= SLEW_IMPLAUSIBLE_EI;
    if (sys->length > SLEW_PLAUSIBLE_LENGTH_MAX)
        p.flags |= SLEW_IMPLAUSIBLE_LENGTH;
    if (!isfinite(p.beam_mass) || !isfinite(p.rotating_inertia) ||
        !isfinite(p.f1_clamped) || !isfinite(p.thinnest_strip))
        return SLEW_ERR_RANGE;
    *out = p;
    return SLEW_OK;
}
