/* Step metrics of a time series (slew_analysis.h, README "Step metrics"):
 * rise and settling times and overshoot of the hub angle, peaks of the
 * tip deflection, voltage and current, and the residual tip vibration
 * after the profile ends. Crossing times are interpolated linearly
 * between samples. */
#include <math.h>

#include "analysis_internal.h"

/* The time between samples k-1 and k where y crosses level (linear). */
static double crossing(const double *t, double ya, double yb, size_t k,
                       double level)
{
    double f = yb != ya ? (level - ya) / (yb - ya) : 1.0;
    return t[k - 1] + f * (t[k] - t[k - 1]);
}

slew_status slew_time_metrics_compute(const double *t, const double *y,
                                      size_t n, size_t stride, double angle,
                                      double t_end, int closed_loop,
                                      const slew_analysis_settings *s_in,
                                      slew_time_metrics *m)
{
    if (!t || !y || !m || n < 2 || stride < SLEW_OUT_COUNT ||
        !isfinite(angle) || isnan(t_end))
        return SLEW_ERR_ARG;
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    *m = (slew_time_metrics){0};
#define Y_(k, o) y[(k) * stride + (o)]
    m->final_hub = Y_(n - 1, SLEW_OUT_HUB_ANGLE);
    for (size_t k = 0; k < n; k++) {
        m->peak_tip_defl = fmax(m->peak_tip_defl, fabs(Y_(k, SLEW_OUT_TIP_DEFLECTION)));
        m->peak_voltage = fmax(m->peak_voltage, fabs(Y_(k, SLEW_OUT_VOLTAGE)));
        m->peak_current = fmax(m->peak_current, fabs(Y_(k, SLEW_OUT_CURRENT)));
    }

    /* Residual vibration: successive extrema e_(j-1), e_j, e_(j+1) of the
     * tip deflection from the profile's end on; |e_j - (e_(j-1) +
     * e_(j+1)) / 2| / 2 is the amplitude of an oscillation riding on a
     * trend that is linear over a period (the quasi-static lag), which
     * cancels. */
    if (t_end <= t[n - 1]) {
        m->have |= SLEW_METRIC_RESIDUAL;
        size_t k0 = 0;
        while (k0 < n && t[k0] < t_end)
            k0++;
        double e[3] = {0, 0, 0};
        int ne = 0;
        for (size_t k = k0 + 1; k + 1 < n; k++) {
            double a = Y_(k - 1, SLEW_OUT_TIP_DEFLECTION),
                   b = Y_(k, SLEW_OUT_TIP_DEFLECTION),
                   c = Y_(k + 1, SLEW_OUT_TIP_DEFLECTION);
            if (!((b > a && b >= c) || (b < a && b <= c)))
                continue;
            e[0] = e[1];
            e[1] = e[2];
            e[2] = b;
            if (++ne >= 3)
                m->residual_tip = fmax(m->residual_tip,
                                       0.5 * fabs(e[1] - 0.5 * (e[0] + e[2])));
        }
    }

    if (!closed_loop || angle == 0 || !isfinite(t_end))
        return SLEW_OK; /* no commanded angle to settle at (a sine) */
    /* Angle metrics in units of the commanded angle: u = hub / a. */
    m->have |= SLEW_METRIC_OVERSHOOT;
    double umax = -INFINITY;
    int have_lo = 0;
    double t_lo = 0;
    for (size_t k = 0; k < n; k++) {
        double u = Y_(k, SLEW_OUT_HUB_ANGLE) / angle;
        umax = fmax(umax, u);
        if (k == 0 || (m->have & SLEW_METRIC_RISE))
            continue;
        double up = Y_(k - 1, SLEW_OUT_HUB_ANGLE) / angle;
        if (!have_lo && up < s->rise_from && u >= s->rise_from) {
            t_lo = crossing(t, up, u, k, s->rise_from);
            have_lo = 1;
        }
        if (have_lo && up < s->rise_to && u >= s->rise_to) {
            m->rise_time = crossing(t, up, u, k, s->rise_to) - t_lo;
            m->have |= SLEW_METRIC_RISE;
        }
    }
    m->overshoot = fmax(0.0, umax - 1.0);
    /* Settling: the last exit from the band, if the window ends inside */
    double band = s->settle_band;
    if (fabs(Y_(n - 1, SLEW_OUT_HUB_ANGLE) / angle - 1.0) <= band) {
        double ts = 0;
        for (size_t k = n - 1; k > 0; k--) {
            double u = Y_(k - 1, SLEW_OUT_HUB_ANGLE) / angle - 1.0;
            if (fabs(u) > band) {
                double ub = Y_(k, SLEW_OUT_HUB_ANGLE) / angle - 1.0;
                ts = crossing(t, u, ub, k, u > 0 ? band : -band);
                break;
            }
        }
        m->settling_time = fmax(ts, t_end);
        m->have |= SLEW_METRIC_SETTLING;
    }
#undef Y_
    return SLEW_OK;
}
