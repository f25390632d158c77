/* The paper's figures and tables recomputed: Fig. 4 (mode shapes for four
 * compliance ratios), Fig. 6 (the hub slope of mode 1 against kL/EI) and
 * Table 2 (eigenvalues, checked against the printed ones). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

slew_status slew_analysis_fig4(size_t points,
                               slew_mode_grid *grids[SLEW_FIG4_RATIOS],
                               slew_detail *detail)
{
    static const double ratios[SLEW_FIG4_RATIOS] = {1e3, 10.0, 1.0, 1e-2};
    slew_status st = SLEW_OK;
    for (int r = 0; r < SLEW_FIG4_RATIOS; r++)
        grids[r] = NULL;
    for (int r = 0; r < SLEW_FIG4_RATIOS && st == SLEW_OK; r++) {
        const slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = ratios[r], .hub_inertia = 0.0};
        st = slew_analysis_modes(&bc, 3, points, &grids[r], detail);
    }
    if (st != SLEW_OK)
        for (int r = 0; r < SLEW_FIG4_RATIOS; r++)
            slew_mode_grid_free(&grids[r]);
    return st;
}

void slew_slope_free(slew_slope **s)
{
    if (!s || !*s)
        return;
    free((*s)->ratio); /* one block for the four arrays */
    free(*s);
    *s = NULL;
}

slew_status slew_analysis_slope(double from, double to, size_t points,
                                slew_slope **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    if (!(from > 0) || !(to > from) || !isfinite(to) || points < 2 ||
        points > SIZE_MAX / (4 * sizeof(double)))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "need 0 < from < to, "
                                "finite, and at least 2 points");
    slew_slope *s = calloc(1, sizeof *s);
    double *v = s ? malloc(4 * points * sizeof *v) : NULL;
    if (!v) {
        free(s);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    *s = (slew_slope){points, v, v + points, v + 2 * points, v + 3 * points};
    const double la = log10(from), lb = log10(to);
    for (size_t k = 0; k < points; k++) {
        /* the ends exactly as given, not through 10^log10 */
        s->ratio[k] = k == 0            ? from
                      : k == points - 1 ? to
                                        : pow(10.0, la + (lb - la) * (double)k /
                                                             (double)(points - 1));
        const slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = s->ratio[k], .hub_inertia = 0.0};
        slew_mode m;
        slew_status st = slew_modes(&bc, 1, &m);
        if (st != SLEW_OK) {
            slew_slope_free(&s);
            return slew_detail_set_(detail, st, "first mode for kL/EI = %g: "
                                    "%s", bc.ratio, slew_status_str(st));
        }
        s->slope0[k] = m.slope0;
        s->tip[k] = m.tip;
        s->unit_tip[k] = m.slope0 / m.tip;
    }
    *out = s;
    return SLEW_OK;
}

/* As printed in the paper (Table 2), row by row, pinned-free first. */
static const double table2_ratio[SLEW_TABLE2_ROWS] = {
    0.0, 0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, INFINITY};
static const double table2_printed[SLEW_TABLE2_ROWS][SLEW_TABLE2_COLS] = {
    {0.0, 3.9266, 7.0686, 10.2101},    /* pinned-free, kL/EI -> 0 */
    {0.2340, 3.9267, 7.0691, 10.2103}, /* 0.001 */
    {0.4159, 3.9278, 7.0693, 10.2107}, /* 0.01 */
    {0.7358, 3.9385, 7.0756, 10.2150}, /* 0.1 */
    {1.2479, 4.0311, 7.1341, 10.2566}, /* 1.0 */
    {1.7227, 4.3995, 7.4510, 10.5218}, /* 10 */
    {1.8568, 4.6497, 7.7827, 10.8976}, /* 100 */
    {1.8732, 4.6894, 7.8470, 10.9847}, /* 1000 */
    {1.8751, 4.6941, 7.8548, 10.9955}, /* clamped-free, kL/EI -> inf */
};

slew_status slew_analysis_table2(slew_table2 *t, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!t)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    memset(t, 0, sizeof *t);
    memcpy(t->ratio, table2_ratio, sizeof t->ratio);
    memcpy(t->printed, table2_printed, sizeof t->printed);
    for (int r = 0; r < SLEW_TABLE2_ROWS; r++) {
        slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = t->ratio[r], .hub_inertia = 0.0};
        if (t->ratio[r] == 0.0)
            bc.kind = SLEW_BC_PINNED;
        else if (isinf(t->ratio[r]))
            bc.kind = SLEW_BC_CLAMPED;
        slew_status st = slew_eigen_roots(&bc, SLEW_TABLE2_COLS, t->computed[r]);
        if (st != SLEW_OK)
            return slew_detail_set_(detail, st, "eigenvalues for kL/EI = %g: "
                                    "%s", t->ratio[r], slew_status_str(st));
        for (int i = 0; i < SLEW_TABLE2_COLS; i++) {
            /* Integers of 1e-4 units, so that no binary rounding of 0.0001
             * enters the comparison. */
            long long c = llround(t->computed[r][i] * 1e4);
            t->rounded[r][i] = (double)c / 1e4;
            t->mismatch[r][i] = c != llround(t->printed[r][i] * 1e4);
            t->mismatches += (size_t)t->mismatch[r][i];
        }
    }
    return SLEW_OK;
}
