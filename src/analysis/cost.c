/* Work estimates of the comparisons, from their inputs alone (the
 * frequency response's needs its grid: freq.c; a time response's its
 * window: time.c). */
#include "analysis_internal.h"

static int open_loop(slew_model_kind k)
{
    return slew_model_is_open_loop(k);
}

/* Per model and mode count: `solves` (closed loops) or `open_solves`
 * (open loops) of its largest order 2N + 2, cubed. */
static double sum_cost(const slew_model_kind *k, size_t nk, size_t lo,
                       size_t hi, double per_mode, double closed_solves,
                       double open_solves)
{
    double work = 0;
    for (size_t n = lo; n <= hi; n++) {
        double states = 2.0 * (double)n + 2, cube = states * states * states;
        for (size_t i = 0; i < nk; i++)
            work += (open_loop(k[i]) ? open_solves
                                     : closed_solves + per_mode * (double)n) *
                    cube;
    }
    return work;
}

double slew_analysis_compare_cost(const slew_model_kind *kinds, size_t nkinds,
                                  size_t modes_lo, size_t modes_hi,
                                  const slew_analysis_settings *s_in)
{
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    /* a band grid: compare_points plus a cluster around each of about N
     * exact and N model poles, for the hub and the tip */
    double grid = (double)s->compare_points;
    return sum_cost(kinds, nkinds, modes_lo, modes_hi,
                    2 * 2.0 * SLEW_FREQ_CLUSTER_POINTS,
                    SLEW_COST_EIG + 2 * grid, SLEW_COST_EIG);
}

double slew_analysis_map_cost(const slew_model_kind *kinds, size_t nk,
                              size_t modes, const slew_analysis_settings *s_in)
{
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    double eig = (double)s->map_points * SLEW_COST_EIG;
    return sum_cost(kinds, nk, modes, modes, 0, eig, eig);
}
