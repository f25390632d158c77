/* Figures of merit the report states about results the other computes
 * made: which model to trust, the largest value of a frequency response,
 * what a time series does after a given time. Each is one definition, so
 * that the report and any other caller say the same. */
#include <math.h>

#include "analysis_internal.h"

static int closed_loop_kind(slew_model_kind k)
{
    return !slew_model_is_open_loop(k);
}

/* The ranking of a row: its worse response error. */
static double response_score(const slew_compare_row *r)
{
    return fmax(r->hub_error, r->tip_error);
}

long slew_compare_best(const slew_compare *c, size_t modes, int static_ok,
                       const slew_analysis_settings *s_in)
{
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    long best = -1;
    double best_score = INFINITY;
    for (size_t i = 0; c && i < c->nrows; i++) {
        const slew_compare_row *r = &c->rows[i];
        if (r->status != SLEW_OK || r->modes != modes ||
            !closed_loop_kind(r->kind))
            continue;
        double score = response_score(r);
        if (!isfinite(score))
            continue;
        if (static_ok && !(r->hub_dc_error <= s->verdict_tol &&
                           r->tip_dc_error <= s->verdict_tol))
            continue;
        if (score < best_score) {
            best_score = score;
            best = (long)i;
        }
    }
    return best;
}

slew_status slew_freqresp_max(const slew_freqresp *r, size_t series,
                              slew_freqresp_extreme *out)
{
    if (!r || !out || series >= r->nseries || r->n == 0)
        return SLEW_ERR_ARG;
    const double *db = r->series[series].mag_db;
    size_t k = 0;
    for (size_t i = 1; i < r->n; i++)
        if (db[i] > db[k])
            k = i;
    /* A maximum at an end of the band is where the band was cut, not a
     * resonance: the response may go on rising outside it. */
    *out = (slew_freqresp_extreme){k, r->w[k], db[k],
                                   k > 0 && k + 1 < r->n};
    return SLEW_OK;
}

slew_status slew_time_after(const slew_time_response *r, size_t series,
                            slew_output out, double t0, slew_time_extent *e)
{
    if (!r || !e || series >= r->nseries || (unsigned)out >= SLEW_OUT_COUNT)
        return SLEW_ERR_ARG;
    const slew_time_series *sr = &r->series[series];
    *e = (slew_time_extent){0, NAN, 0};
    double prev = 0;
    for (size_t k = 0; k < r->samples; k++) {
        if (!(r->t[k] >= t0))
            continue;
        double y = sr->y[k * SLEW_OUT_COUNT + out];
        if (fabs(y) >= e->max_abs) {
            e->max_abs = fabs(y);
            e->at = r->t[k];
        }
        if (y != 0) {
            if (prev != 0 && (y > 0) != (prev > 0))
                e->sign_changes++;
            prev = y;
        }
    }
    return SLEW_OK;
}
