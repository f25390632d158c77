/* The frequency grid with pole/zero clustering (the one every response
 * and response error uses), the hub angle's antiresonances, and frequency
 * responses of several model choices on one grid. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

/* Offsets around a resonance in units of its half-power width -re. */
static const double width_off[] = {-8, -4, -2, -1, -0.5, -0.25, 0,
                                   0.25, 0.5, 1, 2, 4, 8};
/* Relative offsets around an undamped (or very lightly damped) resonance
 * or a zero on the axis: never exactly on it. */
static const double rel_off[] = {-1e-1, -1e-2, -1e-3, -1e-4, -1e-5, -1e-6,
                                 1e-6,  1e-5,  1e-4,  1e-3,  1e-2,  1e-1};

static size_t cluster(double *w, size_t n, double im, double re, double lo,
                      double hi)
{
    if (!(im > 0))
        return n;
    if (re < 0 && -re > 1e-6 * im) {
        for (size_t k = 0; k < sizeof width_off / sizeof width_off[0]; k++) {
            double x = im + width_off[k] * (-re);
            if (x >= lo && x <= hi)
                w[n++] = x;
        }
    } else {
        for (size_t k = 0; k < sizeof rel_off / sizeof rel_off[0]; k++) {
            double x = im * (1 + rel_off[k]);
            if (x >= lo && x <= hi)
                w[n++] = x;
        }
    }
    return n;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

slew_status slew_freq_grid(double lo, double hi, size_t points,
                           const slew_pole *poles, size_t npoles,
                           const double *zeros, size_t nzeros, double **w,
                           size_t *n)
{
    if (!w || !n || !(lo > 0) || !(hi > lo) || !isfinite(hi) || points < 2 ||
        (npoles && !poles) || (nzeros && !zeros))
        return SLEW_ERR_ARG;
    *w = NULL;
    *n = 0;
    size_t cap = points + SLEW_FREQ_CLUSTER_POINTS * (npoles + nzeros);
    double *g = malloc(cap * sizeof *g);
    if (!g)
        return SLEW_ERR_NOMEM;
    size_t k = 0;
    for (size_t i = 0; i < points; i++)
        g[k++] = lo * pow(hi / lo, (double)i / (double)(points - 1));
    for (size_t i = 0; i < npoles; i++)
        k = cluster(g, k, poles[i].im, poles[i].re, lo, hi);
    for (size_t i = 0; i < nzeros; i++)
        k = cluster(g, k, zeros[i], 0, lo, hi);
    qsort(g, k, sizeof *g, cmp_double);
    size_t u = 0; /* each frequency once */
    for (size_t i = 0; i < k; i++)
        if (u == 0 || g[i] > g[u - 1])
            g[u++] = g[i];
    *w = g;
    *n = u;
    return SLEW_OK;
}

slew_status slew_hub_zeros(const slew_system *sys, double wmax, double **zeros,
                           size_t *n)
{
    if (!zeros || !n || !(wmax >= 0) || !isfinite(wmax))
        return SLEW_ERR_ARG;
    *zeros = NULL;
    *n = 0;
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    /* clamped-free beta_i lie in ((i - 1/2) pi, i pi): this many suffice */
    double bmax = sqrt(wmax * d.tau0);
    if (!(bmax / M_PI < 1e5))
        return SLEW_ERR_RANGE;
    size_t nz = (size_t)(bmax / M_PI) + 2;
    double *z = malloc(nz * sizeof *z);
    if (!z)
        return SLEW_ERR_NOMEM;
    slew_bc clamped = {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0};
    st = slew_eigen_roots(&clamped, nz, z);
    if (st != SLEW_OK) {
        free(z);
        return st;
    }
    size_t k = 0;
    for (size_t i = 0; i < nz; i++) {
        double wz = z[i] * z[i] / d.tau0;
        if (wz < wmax)
            z[k++] = wz;
    }
    *zeros = z;
    *n = k;
    return SLEW_OK;
}

const char *slew_output_unit(slew_output out)
{
    switch (out) {
    case SLEW_OUT_HUB_ANGLE:
    case SLEW_OUT_TIP_ANGLE:
    case SLEW_OUT_ROOT_ANGLE:
        return "rad/rad";
    case SLEW_OUT_TIP_DEFLECTION:
    case SLEW_OUT_PAYLOAD_POSITION:
        return "m/rad";
    case SLEW_OUT_ROOT_MOMENT:
        return "N m/rad";
    case SLEW_OUT_STRAIN:
        return "1/rad";
    case SLEW_OUT_TIP_ACCELERATION:
        return "m/s^2/rad";
    case SLEW_OUT_VOLTAGE:
        return "V/rad";
    case SLEW_OUT_CURRENT:
        return "A/rad";
    case SLEW_OUT_TORQUE:
        return "N m/rad";
    case SLEW_OUT_COUNT:
        break;
    }
    return "?";
}

const char *slew_output_short_name(slew_output out)
{
    static const char *const names[SLEW_OUT_COUNT] = {
        [SLEW_OUT_HUB_ANGLE] = "hub",         [SLEW_OUT_TIP_ANGLE] = "tip",
        [SLEW_OUT_TIP_DEFLECTION] = "tipdef", [SLEW_OUT_VOLTAGE] = "voltage",
        [SLEW_OUT_CURRENT] = "current",       [SLEW_OUT_TORQUE] = "torque",
        [SLEW_OUT_ROOT_ANGLE] = "root",       [SLEW_OUT_ROOT_MOMENT] = "moment",
        [SLEW_OUT_STRAIN] = "strain",         [SLEW_OUT_TIP_ACCELERATION] = "tipacc",
        [SLEW_OUT_PAYLOAD_POSITION] = "payload"};
    return (unsigned)out < SLEW_OUT_COUNT ? names[out] : "?";
}

slew_status slew_output_parse(const char *name, slew_output *out)
{
    if (!name || !out)
        return SLEW_ERR_ARG;
    for (int o = 0; o < SLEW_OUT_COUNT; o++)
        if (strcmp(name, slew_output_short_name((slew_output)o)) == 0 ||
            strcmp(name, slew_output_name((slew_output)o)) == 0) {
            *out = (slew_output)o;
            return SLEW_OK;
        }
    return SLEW_ERR_ARG;
}

void slew_freqresp_free(slew_freqresp **r)
{
    if (!r || !*r)
        return;
    for (size_t j = 0; j < (*r)->nseries; j++) {
        free((*r)->series[j].H);
        free((*r)->series[j].mag_db);
        free((*r)->series[j].phase_deg);
    }
    free((*r)->w);
    free(*r);
    *r = NULL;
}

/* The grid of a response: the band of `where` (or the settings' default)
 * refined around exact poles ex, the models' poles and, for the hub angle,
 * the hub zeros. */
static slew_status band_grid(const slew_system *sys, slew_model *const *mdl,
                             size_t nc, const slew_pole *ex, size_t nex,
                             size_t modes, slew_output out,
                             const slew_freq_spec *where,
                             const slew_analysis_settings *s, slew_freqresp *r,
                             slew_detail *detail)
{
    double from = where ? where->from : NAN, to = where ? where->to : NAN;
    double lo = isnan(from) ? s->band_lo * ex[0].wn : from;
    double hi = isnan(to) ? s->band_hi * ex[modes < nex ? modes : nex - 1].wn
                          : to;
    if (isnan(from) && !isnan(to) && !(lo < hi))
        lo = hi * 1e-3;
    if (!isnan(from) && isnan(to) && !(hi > lo))
        hi = lo * 1e3;
    if (!(hi > lo) || !(lo > 0) || !isfinite(hi))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "empty band");
    size_t points = where && where->points ? where->points : s->freq_points;
    double *zeros = NULL;
    size_t nz = 0;
    slew_status st = SLEW_OK;
    /* zeros up to hi / 0.9: the cluster of one just above the band
     * reaches into it */
    if (out == SLEW_OUT_HUB_ANGLE &&
        slew_hub_zeros(sys, hi / (1 + rel_off[0]), &zeros, &nz) != SLEW_OK)
        nz = 0; /* a refinement only: the log grid stands without it */
    size_t npol = nex;
    for (size_t j = 0; j < nc; j++)
        npol += mdl[j] ? mdl[j]->nstates : 0;
    slew_pole *all = malloc(npol * sizeof *all);
    if (!all) {
        free(zeros);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    size_t k = 0;
    for (size_t i = 0; i < nex; i++)
        all[k++] = ex[i];
    for (size_t j = 0; j < nc; j++) {
        size_t cnt = 0;
        if (mdl[j] && slew_model_poles(mdl[j], all + k, &cnt) == SLEW_OK)
            k += cnt;
    }
    st = slew_freq_grid(lo, hi, points, all, k, zeros, nz, &r->w, &r->n);
    free(all);
    free(zeros);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "cannot build the frequency "
                                "grid: %s", slew_status_str(st));
    return SLEW_OK;
}

/* Magnitude [dB] and unwrapped phase [deg] of series j. */
static slew_status polar(slew_freqresp *r, size_t j, slew_detail *detail)
{
    slew_freqresp_series *sr = &r->series[j];
    double prev = 0;
    for (size_t i = 0; i < r->n; i++) {
        double a = cabs(sr->H[i]);
        if (!isfinite(a))
            return slew_detail_set_(detail, SLEW_ERR_RANGE, "%s: infinite "
                                    "response at %g rad/s (an undamped "
                                    "pole)", sr->label, r->w[i]);
        /* floor: an exact zero on the grid gives -6000 dB, not -inf */
        sr->mag_db[i] = 20 * log10(fmax(a, 1e-300));
        double p = carg(sr->H[i]) * (180 / M_PI);
        if (i > 0)
            p -= 360 * floor((p - prev + 180) / 360);
        sr->phase_deg[i] = p;
        prev = p;
    }
    return SLEW_OK;
}

/* Everything of a response but its values: the checks, the models
 * (into mdl), the labels and the grid. On failure *res is NULL. */
static slew_status prepare(const slew_system *sys,
                           const slew_model_choice *choices, size_t nc,
                           size_t modes, slew_output out,
                           const slew_freq_spec *where,
                           const slew_analysis_settings *s_in,
                           slew_model **mdl, slew_freqresp **res,
                           slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!res || !sys || !choices || nc == 0 || nc > SLEW_FREQRESP_MAX_SERIES ||
        (unsigned)out >= SLEW_OUT_COUNT || modes < 1 ||
        modes > SLEW_MODEL_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *res = NULL;
    slew_analysis_settings tmp;
    const slew_analysis_settings *s;
    slew_derived d;
    slew_status st = slew_settings_checked_(s_in, &tmp, &s, sys, &d, detail);
    if (st != SLEW_OK)
        return st;
    if (!(d.ratio > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "Kp = 0 (kL/EI = 0): "
                                "theta_ref does not act, there is no "
                                "response to show");
    if (out == SLEW_OUT_STRAIN && !(sys->thickness > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the strain output "
                                "needs the beam's thickness ([sensor] "
                                "thickness, and gauge_at for the station)");
    for (size_t j = 0; j < nc; j++)
        if (!choices[j].exact && slew_model_is_open_loop(choices[j].kind))
            return slew_detail_set_(detail, SLEW_ERR_ARG, "'%s' is an "
                                    "open-loop model (torque or voltage "
                                    "input); "
                                    "responses are to theta_ref",
                                    slew_model_name(choices[j].kind));
    slew_freqresp *r = calloc(1, sizeof *r);
    size_t nex = modes + 2;
    slew_pole *ex = malloc(nex * sizeof *ex);
    if (!r || !ex) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    r->out = out;
    r->modes = modes;
    r->nseries = nc;
    for (size_t j = 0; j < nc; j++) {
        slew_freqresp_series *sr = &r->series[j];
        sr->choice = choices[j];
        if (choices[j].exact) {
            snprintf(sr->label, sizeof sr->label, "exact");
            continue;
        }
        st = slew_analysis_model(sys, choices[j].kind, modes, &mdl[j], detail);
        if (st != SLEW_OK)
            goto done;
        sr->kind = mdl[j]->kind;
        if (choices[j].kind == SLEW_MODEL_AUTO)
            snprintf(sr->label, sizeof sr->label, "auto (%s)",
                     slew_model_name(sr->kind));
        else
            snprintf(sr->label, sizeof sr->label, "%s",
                     slew_model_name(sr->kind));
    }
    if (where && where->at) {
        r->w = malloc((where->nat ? where->nat : 1) * sizeof *r->w);
        if (!r->w) {
            st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
            goto done;
        }
        for (size_t i = 0; i < where->nat; i++)
            r->w[i] = where->at[i];
        r->n = where->nat;
    } else {
        /* The grid clusters points at the exact poles. With Kelvin-Voigt
         * damping only those inside |s| < 1/(2T) can be counted (real
         * poles accumulate at -1/T): the grid uses those. */
        st = slew_exact_poles(sys, nex, ex, NULL);
        if (st == SLEW_ERR_RANGE && sys->kelvin_voigt > 0)
            st = slew_exact_poles_below(sys, 0.45 / sys->kelvin_voigt, ex,
                                        nex, &nex, NULL);
        if (st == SLEW_OK && nex == 0)
            st = SLEW_ERR_RANGE;
        if (st != SLEW_OK) {
            slew_exact_fail_(sys, st, detail, "the exact poles");
            goto done;
        }
        st = band_grid(sys, mdl, nc, ex, nex, modes, out, where, s, r, detail);
    }
done:
    free(ex);
    if (st != SLEW_OK) {
        for (size_t j = 0; j < nc; j++)
            slew_model_free(&mdl[j]);
        slew_freqresp_free(&r);
    }
    *res = r;
    return st;
}

slew_status slew_analysis_freqresp_cost(const slew_system *sys,
                                        const slew_model_choice *choices,
                                        size_t nc, size_t modes,
                                        slew_output out,
                                        const slew_freq_spec *where,
                                        const slew_analysis_settings *s,
                                        slew_freqresp_cost *cost,
                                        slew_detail *detail)
{
    if (!cost)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    slew_model *mdl[SLEW_FREQRESP_MAX_SERIES] = {0};
    slew_freqresp *r = NULL;
    slew_status st =
        prepare(sys, choices, nc, modes, out, where, s, mdl, &r, detail);
    if (st != SLEW_OK)
        return st;
    *cost = (slew_freqresp_cost){r->n, 0, nc, 0, "", 0};
    double *zeros = NULL;
    size_t nz = 0;
    slew_derived d;
    if (out == SLEW_OUT_HUB_ANGLE && !(where && where->at) && r->n &&
        slew_system_derive(sys, &d) == SLEW_OK) {
        /* the band is w[0] .. w[n - 1]; too many zeros to list (the grid
         * then goes without them): beta_i ~ (i - 1/2) pi counts them */
        double lo = r->w[0], hi = r->w[r->n - 1];
        st = slew_hub_zeros(sys, hi, &zeros, &nz);
        for (size_t i = 0; st == SLEW_OK && i < nz; i++)
            cost->hub_zeros += zeros[i] >= lo;
        if (st == SLEW_ERR_RANGE)
            cost->hub_zeros = (size_t)((sqrt(hi * d.tau0) -
                                        sqrt(lo * d.tau0)) / M_PI);
        free(zeros);
    }
    for (size_t j = 0; j < nc; j++) {
        if (!mdl[j])
            continue;
        double n = (double)mdl[j]->nstates;
        cost->ops += (double)r->n * n * n * n;
        if (mdl[j]->nstates > cost->states) {
            cost->heaviest = j;
            cost->states = mdl[j]->nstates;
            snprintf(cost->label, sizeof cost->label, "%s",
                     r->series[j].label);
        }
        slew_model_free(&mdl[j]);
    }
    slew_freqresp_free(&r);
    return SLEW_OK;
}

slew_status slew_analysis_freqresp(const slew_system *sys,
                                   const slew_model_choice *choices, size_t nc,
                                   size_t modes, slew_output out,
                                   const slew_freq_spec *where,
                                   const slew_analysis_settings *s,
                                   slew_freqresp **res, slew_detail *detail)
{
    slew_model *mdl[SLEW_FREQRESP_MAX_SERIES] = {0};
    slew_freqresp *r = NULL;
    slew_status st =
        prepare(sys, choices, nc, modes, out, where, s, mdl, &r, detail);
    if (st != SLEW_OK) {
        if (res)
            *res = NULL;
        return st;
    }
    for (size_t j = 0; j < nc; j++) {
        slew_freqresp_series *sr = &r->series[j];
        size_t m = r->n ? r->n : 1;
        sr->H = malloc(m * sizeof *sr->H);
        sr->mag_db = malloc(m * sizeof *sr->mag_db);
        sr->phase_deg = malloc(m * sizeof *sr->phase_deg);
        if (!sr->H || !sr->mag_db || !sr->phase_deg) {
            st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
            goto done;
        }
        st = choices[j].exact ? slew_exact_freqresp(sys, out, r->w, r->n, sr->H)
                              : slew_model_freqresp(mdl[j], out, r->w, r->n,
                                                    sr->H);
        if (st != SLEW_OK) {
            if (choices[j].exact)
                slew_exact_fail_(sys, st, detail, "the exact response");
            else
                slew_detail_set_(detail, st, "cannot evaluate the response "
                                 "of %s: %s", sr->label, slew_status_str(st));
            goto done;
        }
        st = polar(r, j, detail);
        if (st != SLEW_OK)
            goto done;
        slew_analysis_report_progress(s, (double)(j + 1) / (double)nc);
    }
done:
    for (size_t j = 0; j < SLEW_FREQRESP_MAX_SERIES; j++)
        slew_model_free(&mdl[j]);
    if (st != SLEW_OK)
        slew_freqresp_free(&r);
    *res = r;
    return st;
}
