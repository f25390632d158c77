/* Input shapers from the exact poles (docs/physics.md §21): ZV, ZVD and
 * EI for one mode in closed form, several modes by convolution, and the
 * closed-form residual vibration that is their sensitivity curve. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

static const char *const shaper_names[] = {"zv", "zvd", "ei"};
#define NSHAPERS (sizeof shaper_names / sizeof shaper_names[0])

const char *slew_shaper_name(slew_shaper_kind kind)
{
    return (unsigned)kind < NSHAPERS ? shaper_names[kind] : NULL;
}

slew_status slew_shaper_parse(const char *name, slew_shaper_kind *kind)
{
    if (!name || !kind)
        return SLEW_ERR_ARG;
    for (size_t i = 0; i < NSHAPERS; i++)
        if (strcmp(name, shaper_names[i]) == 0) {
            *kind = (slew_shaper_kind)i;
            return SLEW_OK;
        }
    return SLEW_ERR_ARG;
}

/* One mode's shaper: the undamped amplitudes b_i at multiples of half a
 * damped period, each weighted by K^i (K = e^{-zeta pi / sqrt(1 -
 * zeta^2)}, the decay over half a period), normalized to sum 1. */
static size_t one_mode(slew_shaper_kind kind, const slew_pole *p, double *t,
                       double *a)
{
    const double zeta = p->zeta, wd = p->im;
    const double K = exp(-zeta * M_PI / sqrt(1 - zeta * zeta));
    const double V = SLEW_SHAPER_EI_VTOL;
    double b[3];
    size_t n;
    switch (kind) {
    case SLEW_SHAPER_ZV:
        b[0] = b[1] = 1;
        n = 2;
        break;
    case SLEW_SHAPER_ZVD:
        b[0] = 1, b[1] = 2, b[2] = 1;
        n = 3;
        break;
    default: /* EI */
        b[0] = (1 + V) / 4, b[1] = (1 - V) / 2, b[2] = (1 + V) / 4;
        n = 3;
        break;
    }
    double sum = 0, w = 1;
    for (size_t i = 0; i < n; i++) {
        t[i] = i * M_PI / wd;
        a[i] = b[i] * w;
        sum += a[i];
        w *= K;
    }
    for (size_t i = 0; i < n; i++)
        a[i] /= sum;
    return n;
}

static int by_time(const void *x, const void *y)
{
    const double *a = x, *b = y;
    return (a[0] > b[0]) - (a[0] < b[0]);
}

slew_status slew_shaper_design(slew_shaper_kind kind, const slew_pole *modes,
                               size_t n, slew_shaper *out)
{
    if (!modes || !out || n == 0 || n > SLEW_SHAPER_MAX_MODES ||
        (unsigned)kind >= NSHAPERS)
        return SLEW_ERR_ARG;
    for (size_t m = 0; m < n; m++)
        if (!(modes[m].im > 0) || !(modes[m].zeta >= 0 && modes[m].zeta < 1))
            return SLEW_ERR_ARG;
    memset(out, 0, sizeof *out);
    out->kind = kind;
    out->nmodes = n;
    memcpy(out->modes, modes, n * sizeof *modes);
    out->n = 1;
    out->t[0] = 0;
    out->a[0] = 1;
    for (size_t m = 0; m < n; m++) {
        double t1[3], a1[3];
        size_t n1 = one_mode(kind, &modes[m], t1, a1);
        double pairs[SLEW_SHAPER_MAX_IMPULSES * 3][2];
        size_t np = 0;
        for (size_t i = 0; i < out->n; i++)
            for (size_t j = 0; j < n1; j++) {
                pairs[np][0] = out->t[i] + t1[j];
                pairs[np][1] = out->a[i] * a1[j];
                np++;
            }
        qsort(pairs, np, sizeof pairs[0], by_time);
        /* merge impulses at (numerically) one time */
        size_t k = 0;
        const double tol = 1e-12 * pairs[np - 1][0];
        for (size_t i = 0; i < np; i++) {
            if (k > 0 && pairs[i][0] - out->t[k - 1] <= tol) {
                out->a[k - 1] += pairs[i][1];
                continue;
            }
            out->t[k] = pairs[i][0];
            out->a[k] = pairs[i][1];
            k++;
        }
        out->n = k;
    }
    return SLEW_OK;
}

double slew_shaper_duration_(const slew_shaper *sh)
{
    return sh->t[sh->n - 1];
}

double slew_shaper_residual(const slew_shaper *sh, double wn, double zeta)
{
    const double s = zeta * wn, wd = wn * sqrt(1 - zeta * zeta);
    const double tn = sh->t[sh->n - 1];
    double c = 0, d = 0;
    for (size_t i = 0; i < sh->n; i++) {
        /* e^{-s (tn - t_i)}: never overflows */
        double w = sh->a[i] * exp(-s * (tn - sh->t[i]));
        c += w * cos(wd * sh->t[i]);
        d += w * sin(wd * sh->t[i]);
    }
    return hypot(c, d);
}

slew_status slew_analysis_shaper(const slew_system *sys,
                                 slew_shaper_kind kind, const size_t *modes,
                                 size_t n, slew_shaper *out,
                                 slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!sys || !modes || !out || n == 0 || n > SLEW_SHAPER_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "1 to %d modes to "
                                "cancel", SLEW_SHAPER_MAX_MODES);
    size_t top = 0;
    for (size_t m = 0; m < n; m++) {
        if (modes[m] == 0)
            return slew_detail_set_(detail, SLEW_ERR_ARG, "mode numbers "
                                    "start at 1");
        top = modes[m] > top ? modes[m] : top;
    }
    if (top > SLEW_EXACT_TIME_MAX_POLES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "mode %zu: numbers go "
                                "up to %zu", top, SLEW_EXACT_TIME_MAX_POLES);
    /* oscillating poles are at most all poles: ask for enough entries
     * that the top-numbered one is among them (real ones are rare) */
    size_t want = top + 8 < SLEW_EXACT_TIME_MAX_POLES ? top + 8
                                                      : SLEW_EXACT_TIME_MAX_POLES;
    slew_pole *p = NULL;
    size_t np = 0;
    slew_status st = slew_exact_time_poles_(sys, want, &p, &np);
    if (st != SLEW_OK)
        return slew_exact_fail_(sys, st, detail, "the exact poles");
    slew_pole sel[SLEW_SHAPER_MAX_MODES];
    for (size_t m = 0; m < n && st == SLEW_OK; m++) {
        size_t osc = 0, k;
        for (k = 0; k < np; k++)
            if (p[k].im > 0 && ++osc == modes[m])
                break;
        if (k == np)
            st = slew_detail_set_(detail, SLEW_ERR_ARG, "mode %zu: the exact "
                                  "closed loop has %zu oscillating poles "
                                  "among its first %zu", modes[m], osc, np);
        else
            sel[m] = p[k];
    }
    free(p);
    if (st != SLEW_OK)
        return st;
    st = slew_shaper_design(kind, sel, n, out);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "cannot design the shaper");
    for (size_t m = 0; m < n; m++)
        out->mode_index[m] = modes[m];
    return SLEW_OK;
}

/* The largest |tip deflection| of a cycloidal slew of 1 rad and duration
 * T, shaped by sh (NULL: none), from the end of the shaped profile over
 * `window` seconds. */
static slew_status slew_residual(const slew_system *sys, double T,
                                 const slew_shaper *sh, double window,
                                 double *res, slew_detail *detail)
{
    const double t_end = T + (sh ? slew_shaper_duration_(sh) : 0);
    const slew_model_kind kind = SLEW_MODEL_SERVO;
    slew_time_spec spec = {.kinds = &kind, .nkinds = 1,
                           .modes = SLEW_SLEW_TIMES_MODES,
                           .profile = {SLEW_PROFILE_CYCLOIDAL, 1.0, T},
                           .tend = t_end + window, .dt = NAN,
                           .shaper = sh};
    slew_time_response *r = NULL;
    slew_status st = slew_analysis_time(sys, &spec, NULL, &r, detail);
    slew_time_extent e;
    if (st == SLEW_OK)
        st = slew_time_after(r, 0, SLEW_OUT_TIP_DEFLECTION, t_end, &e);
    slew_time_response_free(&r);
    if (st == SLEW_OK)
        *res = e.max_abs;
    return st;
}

slew_status slew_analysis_slew_times(const slew_system *sys,
                                     const size_t *modes, size_t nmodes,
                                     double t_from, double t_to, size_t n,
                                     slew_slew_times **out,
                                     slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    if (!(t_from > 0) || !(t_to >= t_from) || !isfinite(t_to) || n == 0 ||
        n > SLEW_SLEW_TIMES_MAX || (n == 1 && t_to != t_from))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "slew times: give 0 < "
                                "FROM <= TO and 1..%d durations (1 only "
                                "when FROM = TO)", SLEW_SLEW_TIMES_MAX);
    slew_slew_times *r = calloc(1, sizeof *r);
    if (!r)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    const size_t cols = 1 + SLEW_SHAPER_KIND_COUNT;
    r->n = n;
    r->duration = malloc(n * sizeof *r->duration);
    r->residual = malloc(n * cols * sizeof *r->residual);
    slew_status st = r->duration && r->residual
                         ? SLEW_OK
                         : slew_detail_set_(detail, SLEW_ERR_NOMEM,
                                            "out of memory");
    double wd_min = INFINITY;
    for (size_t k = 0; k < SLEW_SHAPER_KIND_COUNT && st == SLEW_OK; k++)
        st = slew_analysis_shaper(sys, (slew_shaper_kind)k, modes, nmodes,
                                  &r->shapers[k], detail);
    for (size_t m = 0; m < nmodes && st == SLEW_OK; m++)
        wd_min = fmin(wd_min, r->shapers[0].modes[m].im);
    const double window = 2 * 2 * M_PI / wd_min;
    for (size_t i = 0; i < n && st == SLEW_OK; i++) {
        const double T = n == 1 ? t_from
                                : t_from + (t_to - t_from) * (double)i /
                                               (double)(n - 1);
        r->duration[i] = T;
        for (size_t k = 0; k < cols && st == SLEW_OK; k++)
            st = slew_residual(sys, T, k ? &r->shapers[k - 1] : NULL, window,
                               &r->residual[i * cols + k], detail);
    }
    if (st != SLEW_OK) {
        slew_slew_times_free(&r);
        return st;
    }
    *out = r;
    return SLEW_OK;
}

void slew_slew_times_free(slew_slew_times **r)
{
    if (!r || !*r)
        return;
    free((*r)->duration);
    free((*r)->residual);
    free(*r);
    *r = NULL;
}
