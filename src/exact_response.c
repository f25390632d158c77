/* Exact frequency responses of the distributed closed loop
 * (docs/physics.md §12): every output from one set of trig and hyperbolic
 * terms per frequency, scaled so that nothing overflows at any w; the
 * rig's outputs from the general path of exact_rig.c. */
#include <complex.h>
#include <math.h>

#include "exact_internal.h"
#include "exact_rig.h"
#include "numcheck.h"
#include "slew.h"

/* The same for real z, as two chains in z^2 (even and odd coefficients)
 * that the processor runs side by side: half the latency of one chain. */
static double horner_real(const double *c, double z)
{
    double z2 = z * z, even = c[NSERIES - 2], odd = c[NSERIES - 1];
    for (int k = NSERIES - 4; k >= 0; k -= 2) {
        even = even * z2 + c[k];
        odd = odd * z2 + c[k + 1];
    }
    return even + z * odd;
}

/* The responses h[0..3] of slew_exact_response_nd share everything but
 * their numerators: beta, the trig and hyperbolic terms, and 1/F. */
enum { WANT_HUB = 1, WANT_TIP = 2, WANT_TIP_REL = 4, WANT_COMP = 8 };

/* h[k] for the bits k of want (the others untouched) at s = i w. Returns 0
 * if F(i w) = 0 (exactly on an undamped pole), 1 otherwise. One exp, one
 * sincos and one complex reciprocal per point whatever is wanted. */
static int response(const nd *p, const series_tab *ct, double w, int want,
                    double complex h[4])
{
    int neg = w < 0;
    w = fabs(w);
    if (p->kappa == 0) {
        h[0] = h[1] = h[2] = 0;
        h[3] = 1;
        return 1;
    }
    double beta = sqrt(w);
    double Nn, Pp, Tt = 0.0, TN = 0.0;
    if (beta < SERIES_BETA) {
        double z = w * w;
        Nn = horner_real(ct->n, z);
        Pp = horner_real(ct->p, z);
        if (want & WANT_TIP)
            Tt = horner_real(ct->t, z);
        if (want & WANT_TIP_REL)
            TN = horner_real(ct->tn, z);
    } else {
        /* divided by cosh(beta): sech and tanh from one e^{-beta} (no
         * cancellation in 1 -+ e^{-2 beta} for beta >= 1.2; it underflows
         * to sech = 0, tanh = 1 for large beta); q = 1 / ((1 + e2) beta)
         * serves both them and T's division by beta */
        double em = exp(-beta), e2 = em * em, q = 1.0 / ((1.0 + e2) * beta);
        double sh = 2.0 * em * q * beta, th = (1.0 - e2) * q * beta;
        double c = cos(beta), s = sin(beta);
        Nn = sh + c;
        Pp = beta * (s - c * th);
        Tt = (2.0 * em * s + 1.0 - e2) * q;
        TN = Tt - Nn;
    }
    /* Above w = 1 everything is divided by w^2, so that kappa(i w) ~ -j w^2
     * cannot overflow however large w is. */
    double sc = 1.0;
    /* dks = kappa(i w) - kappa, formed directly: subtracting kappa from
     * kappa(i w) would cancel at low w (h[3] = 1 - H_hub) */
    double dre = -p->j * w * w, dim = p->b * w;
    if (w > 1) {
        double iw = 1.0 / w;
        if (p->j > 0) {
            sc = iw * iw;
            dre = -p->j;
            dim = p->b * iw;
        } else if (p->b > 0) {
            sc = iw;
            dre = 0;
            dim = p->b;
        } else {
            sc = 1.0 / beta; /* P ~ beta dominates */
            dre = dim = 0;
        }
    }
    double ksc = p->kappa * sc, psc = Pp * sc;
    /* F = (ksc + dks) Nn - psc and 1/F = conj(F) / |F|^2, scaled by the
     * larger part of F where |F|^2 would leave the normal range */
    double fre = (ksc + dre) * Nn - psc, fim = dim * Nn;
    double d = fre * fre + fim * fim, ire, iim;
    if (d > 0x1p-1000 && d < 0x1p1000) {
        double id = 1.0 / d;
        ire = fre * id;
        iim = -fim * id;
    } else {
        double fm = fmax(fabs(fre), fabs(fim));
        if (!(fm > 0) || !isfinite(fm))
            return 0;
        double ur = fre / fm, ui = fim / fm;
        d = fm * (ur * ur + ui * ui);
        ire = ur / d;
        iim = -ui / d;
    }
    if (neg)
        iim = -iim; /* 1/conj(F) */
    if (want & WANT_HUB)
        h[0] = CMPLX(ksc * Nn * ire, ksc * Nn * iim);
    if (want & WANT_TIP)
        h[1] = CMPLX(ksc * Tt * ire, ksc * Tt * iim);
    if (want & WANT_TIP_REL)
        h[2] = CMPLX(ksc * TN * ire, ksc * TN * iim);
    if (want & WANT_COMP) {
        /* (dks Nn - psc) / F, dks conjugated with 1/F for w < 0 */
        double nre = dre * Nn - psc, nim = (neg ? -dim : dim) * Nn;
        h[3] = CMPLX(nre * ire - nim * iim, nre * iim + nim * ire);
    }
    return 1;
}

void slew_exact_response_nd(const slew_exact_nd *par, double w,
                            double complex h[4])
{
    series_tab ct;
    slew_exact_series_init_(&ct);
    nd p = {par->ratio, par->hub_inertia, par->damping};
    if (!response(&p, &ct, w, WANT_HUB | WANT_TIP | WANT_TIP_REL | WANT_COMP,
                  h))
        h[0] = h[1] = h[2] = h[3] = CMPLX(INFINITY, 0); /* on a pole */
}

slew_status slew_exact_freqresp(const slew_system *sys, slew_output out,
                                const double *w, size_t n, double complex *H)
{
    slew_derived d;
    if (!w || !H || (int)out < 0 || out >= SLEW_OUT_COUNT)
        return SLEW_ERR_ARG;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    if ((st = slew_exact_supports_(sys)) != SLEW_OK)
        return st;
    /* the rig's outputs come from the general path for every system */
    if (slew_rig_needed_(sys, &d) || out >= SLEW_OUT_ROOT_ANGLE) {
        for (size_t i = 0; i < n; i++) {
            double complex all[SLEW_OUT_COUNT];
            if (!isfinite(w[i]))
                return SLEW_ERR_ARG;
            if ((st = slew_rig_response_(sys, w[i], all)) != SLEW_OK)
                return st;
            H[i] = all[out];
        }
        return SLEW_OK;
    }
    series_tab ct;
    slew_exact_series_init_(&ct);
    nd p = {d.ratio, d.hub_inertia_nd, d.damping_nd};
    double ng = sys->gear_ratio;
    int want = out == SLEW_OUT_TIP_ANGLE        ? WANT_TIP
               : out == SLEW_OUT_TIP_DEFLECTION ? WANT_TIP_REL
               : out == SLEW_OUT_HUB_ANGLE      ? WANT_HUB
                                                : WANT_HUB | WANT_COMP;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(w[i]))
            return SLEW_ERR_ARG;
        double complex h[4];
        if (!response(&p, &ct, w[i] * d.tau0, want, h))
            return SLEW_ERR_RANGE; /* exactly on an undamped pole */
        switch (out) {
        case SLEW_OUT_HUB_ANGLE: H[i] = h[0]; break;
        case SLEW_OUT_TIP_ANGLE: H[i] = h[1]; break;
        case SLEW_OUT_TIP_DEFLECTION: H[i] = sys->length * h[2]; break;
        default: {
            double complex rate = I * w[i] * h[0];
            double complex ea = sys->Kp * h[3] - sys->Kv * rate;
            double complex ia = (ea - sys->Kb * ng * rate) / sys->Ra;
            H[i] = out == SLEW_OUT_VOLTAGE   ? ea
                   : out == SLEW_OUT_CURRENT ? ia
                                             : ng * sys->Kt * ia;
        }
        }
        if (!slew_all_finite_complex_(&H[i], 1))
            return SLEW_ERR_RANGE; /* an SI scale overflowed */
    }
    return SLEW_OK;
}
