/* Every truncated model against the exact distributed closed loop: pole
 * errors, response errors over the band the model claims, a verdict, and
 * the kL/EI map of where the first two poles are right.
 *
 * Conventions (stated in slew.h and docs/model-accuracy.md):
 *  - a model with N basis modes "should resolve" the first N exact poles
 *    (case 1/2 carry N + 1 degrees of freedom; the top one is the
 *    truncation's guard mode, never converged);
 *  - pole_rel_errors[i] = min over model poles p of |p - p_i| / |p_i|;
 *    (slew_pole_nearest, the one pairing of model and exact poles);
 *  - the response error is the relative H-infinity error
 *    max |H_m - H_e| / max |H_e| on a grid up to the geometric mean of the
 *    last resolved and the first unresolved exact pole (about 1.3-2x the
 *    last resolved one, never reaching an unresolved resonance), with
 *    points clustered at every exact and model resonance (slew_freq_grid,
 *    the grid of every response);
 *  - thresholds, band bottom, grid size and the static probe frequency are
 *    the fields of slew_analysis_settings; the verdict is
 *    slew_compare_verdict; its words are the writers' (slew_verdict_text). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_internal.h"
#include "slew_analysis.h"

static double nearest_rel(const slew_pole *mp, size_t nm, const slew_pole *e,
                          double tau0)
{
    double rel;
    slew_pole_nearest(mp, nm, e, tau0, &rel);
    return rel;
}

static slew_status response_error(const slew_model *m, const slew_system *sys,
                                  slew_output out, const double *w, size_t n,
                                  double complex *hm, double complex *he,
                                  double *err)
{
    slew_status st = slew_model_freqresp(m, out, w, n, hm);
    if (st == SLEW_OK)
        st = slew_exact_freqresp(sys, out, w, n, he);
    if (st != SLEW_OK)
        return st;
    double num = 0, den = 0;
    for (size_t i = 0; i < n; i++) {
        num = fmax(num, cabs(hm[i] - he[i]));
        den = fmax(den, cabs(he[i]));
    }
    *err = den > 0 ? num / den : INFINITY;
    return isfinite(*err) ? SLEW_OK : SLEW_ERR_RANGE;
}

/* One row; ex are exact poles of the system the model is compared with
 * (ne >= modes + 1). */
static slew_status fill_row(slew_compare_row *r, const slew_system *sys,
                            slew_model_kind kind, size_t modes,
                            const slew_pole *ex_closed, size_t ne_closed,
                            const slew_analysis_settings *set)
{
    memset(r, 0, sizeof *r);
    r->modes = modes;
    r->kind = kind;
    r->hub_error = r->tip_error = r->hub_dc_error = r->tip_dc_error = NAN;
    slew_model *m = NULL;
    double rc = NAN;
    r->status = slew_model_create(sys, kind, modes, &m, &rc);
    r->rcond = rc;
    if (r->status != SLEW_OK) {
        slew_derived d;
        if (kind == SLEW_MODEL_AUTO && slew_system_derive(sys, &d) == SLEW_OK)
            r->kind = (slew_model_kind)(SLEW_MODEL_CASE1 - 1 +
                                        slew_paper_case(d.ratio));
        return SLEW_OK;
    }
    r->kind = m->kind;
    slew_status st = SLEW_OK;
    slew_pole *mp = malloc(m->nstates * sizeof *mp);
    slew_pole *ex = NULL, *exbuf = NULL;
    size_t nm = 0, ne = ne_closed;
    if (!mp) {
        st = SLEW_ERR_NOMEM;
        goto done;
    }
    st = slew_model_poles(m, mp, &nm);
    if (st != SLEW_OK)
        goto done;
    ex = (slew_pole *)ex_closed;
    if (!m->closed_loop) {
        /* open loop: the exact system without position or velocity
         * feedback; driven by the torque itself also without back-emf and
         * inductance (its hub damper then the model's own, cv N_g^2), by
         * the voltage with both */
        slew_system open = *sys;
        open.Kp = open.Kv = 0;
        if (m->kind != SLEW_MODEL_OPEN_VOLTAGE)
            open.Kb = open.La = 0; /* the torque is the input */
        exbuf = malloc((modes + 2) * sizeof *exbuf);
        if (!exbuf) {
            st = SLEW_ERR_NOMEM;
            goto done;
        }
        size_t found = modes + 2;
        st = slew_exact_poles(&open, found, exbuf, NULL);
        if (st != SLEW_OK)
            goto done;
        ex = exbuf;
        ne = found;
    }
    r->npoles = modes < nm ? modes : nm;
    if (r->npoles > ne - 1)
        r->npoles = ne - 1;
    r->pole_rel_errors = malloc((r->npoles ? r->npoles : 1) * sizeof(double));
    r->exact_wn = malloc((r->npoles ? r->npoles : 1) * sizeof(double));
    if (!r->pole_rel_errors || !r->exact_wn) {
        st = SLEW_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < r->npoles; i++) {
        r->pole_rel_errors[i] = nearest_rel(mp, nm, &ex[i], m->derived.tau0);
        r->exact_wn[i] = ex[i].wn;
    }
    double top = ex[r->npoles - 1].wn, next = ex[r->npoles].wn;
    r->band = sqrt(top * next);
    /* An undamped model resonance inside the band where the exact poles
     * are damped makes the error unbounded (case 2: its spring-free modes
     * are exact undamped modes of its M, K whatever the damper, since
     * K[0][i] = w_i^2 M[0][i]); say so instead of sampling a spike. */
    double und = 0;
    for (size_t k = 0; k < nm && !und && m->closed_loop; k++)
        if (mp[k].re == 0 && mp[k].im > 0 && mp[k].im < r->band)
            for (size_t i = 0; i < ne; i++)
                if (ex[i].re < 0 && ex[i].im > 0 &&
                    fabs(ex[i].im - mp[k].im) < 0.5 * mp[k].im) {
                    und = mp[k].im;
                    break;
                }
    r->undamped_at = und;
    if (m->closed_loop && ex[0].wn > 0) {
        /* the static errors, at w -> 0 without meeting a rigid pole */
        const slew_output o[2] = {SLEW_OUT_HUB_ANGLE, SLEW_OUT_TIP_ANGLE};
        double *dc[2] = {&r->hub_dc_error, &r->tip_dc_error};
        double w0 = set->static_probe * ex[0].wn;
        for (int k = 0; k < 2 && st == SLEW_OK; k++) {
            double complex h0m, h0e;
            st = slew_model_freqresp(m, o[k], &w0, 1, &h0m);
            if (st == SLEW_OK)
                st = slew_exact_freqresp(sys, o[k], &w0, 1, &h0e);
            if (st == SLEW_OK)
                *dc[k] = cabs(h0m - h0e);
        }
        if (st != SLEW_OK)
            goto done;
    }
    if (m->closed_loop && und > 0) {
        r->hub_error = r->tip_error = INFINITY;
    } else if (m->closed_loop && ex[0].wn > 0) {
        double *w = NULL;
        double complex *hm = NULL, *he = NULL;
        size_t n = 0;
        slew_pole *all = malloc((ne + nm) * sizeof *all);
        if (all) {
            memcpy(all, ex, ne * sizeof *all);
            memcpy(all + ne, mp, nm * sizeof *all);
            st = slew_freq_grid(set->compare_lo * ex[0].wn, r->band,
                                set->compare_points, all, ne + nm, NULL, 0,
                                &w, &n);
            free(all);
        } else {
            st = SLEW_ERR_NOMEM;
        }
        if (st == SLEW_OK) {
            hm = malloc(n * sizeof *hm);
            he = malloc(n * sizeof *he);
        }
        if (st == SLEW_OK && (!hm || !he)) {
            st = SLEW_ERR_NOMEM;
        } else if (st == SLEW_OK) {
            st = response_error(m, sys, SLEW_OUT_HUB_ANGLE, w, n, hm, he,
                                &r->hub_error);
            if (st == SLEW_OK)
                st = response_error(m, sys, SLEW_OUT_TIP_ANGLE, w, n, hm, he,
                                    &r->tip_error);
        }
        free(w);
        free(hm);
        free(he);
    }
done:
    free(mp);
    free(exbuf);
    slew_model_free(&m);
    return st;
}

void slew_compare_free(slew_compare **c)
{
    if (!c || !*c)
        return;
    for (size_t i = 0; i < (*c)->nrows; i++) {
        free((*c)->rows[i].pole_rel_errors);
        free((*c)->rows[i].exact_wn);
    }
    free((*c)->rows);
    free((*c)->exact);
    free(*c);
    *c = NULL;
}

slew_status slew_compare_create(const slew_system *sys,
                             const slew_model_kind *kinds, size_t nkinds,
                             size_t modes_lo, size_t modes_hi,
                             slew_compare **out)
{
    return slew_analysis_compare(sys, kinds, nkinds, modes_lo, modes_hi, NULL,
                                 out, NULL);
}

slew_status slew_analysis_compare(const slew_system *sys,
                                  const slew_model_kind *kinds, size_t nkinds,
                                  size_t modes_lo, size_t modes_hi,
                                  const slew_analysis_settings *set_in,
                                  slew_compare **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    slew_analysis_settings tmp;
    const slew_analysis_settings *s;
    slew_status st = slew_settings_checked_(set_in, &tmp, &s, NULL, NULL,
                                            detail);
    if (st != SLEW_OK)
        return st;
    if (!out || !kinds || nkinds == 0 || modes_lo < 1 || modes_hi < modes_lo ||
        modes_hi > SLEW_MODEL_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    slew_compare *c = calloc(1, sizeof *c);
    if (!c)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    c->nexact = modes_hi + 2;
    c->exact = malloc(c->nexact * sizeof *c->exact);
    c->rows = calloc(nkinds * (modes_hi - modes_lo + 1), sizeof *c->rows);
    if (!c->exact || !c->rows) {
        slew_compare_free(&c);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    st = slew_exact_poles(sys, c->nexact, c->exact, &c->counted);
    if (st != SLEW_OK) {
        char what[64];
        snprintf(what, sizeof what, "the first %zu exact poles", c->nexact);
        slew_compare_free(&c);
        return slew_exact_fail_(sys, st, detail, what);
    }
    for (size_t k = 0; st == SLEW_OK && k < nkinds; k++)
        for (size_t n = modes_lo; st == SLEW_OK && n <= modes_hi; n++) {
            st = fill_row(&c->rows[c->nrows], sys, kinds[k], n, c->exact,
                          c->nexact, s);
            c->nrows++;
        }
    if (st != SLEW_OK) {
        slew_compare_free(&c);
        return slew_detail_set_(detail, st, "cannot compare the models: %s",
                                slew_status_str(st));
    }
    *out = c;
    return SLEW_OK;
}

slew_status slew_compare_first_two(const slew_system *sys, double ratio,
                                   slew_model_kind kind, size_t modes,
                                   double *err2)
{
    if (!sys || !err2 || !(ratio > 0) || !isfinite(ratio) ||
        !(sys->Kt > 0))
        return SLEW_ERR_ARG;
    slew_system s2 = *sys;
    /* kL/EI = N_g Kt Kp L / (Ra EI): only Kp moves, so j and b stay */
    s2.Kp = ratio * sys->Ra * sys->EI / (sys->gear_ratio * sys->Kt * sys->length);
    slew_pole ex[3];
    slew_status st = slew_exact_poles(&s2, 3, ex, NULL);
    if (st != SLEW_OK)
        return st;
    slew_model *m = NULL;
    st = slew_model_create(&s2, kind, modes, &m, NULL);
    if (st != SLEW_OK)
        return st;
    slew_pole *mp = malloc(m->nstates * sizeof *mp);
    size_t nm = 0;
    st = mp ? slew_model_poles(m, mp, &nm) : SLEW_ERR_NOMEM;
    if (st == SLEW_OK)
        *err2 = fmax(nearest_rel(mp, nm, &ex[0], m->derived.tau0),
                     nearest_rel(mp, nm, &ex[1], m->derived.tau0));
    free(mp);
    slew_model_free(&m);
    return st;
}
