/* Poles of one model choice, and the one pairing of model with exact
 * poles (nearest pole). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "analysis_internal.h"

size_t slew_pole_nearest(const slew_pole *p, size_t n, const slew_pole *target,
                         double tau0, double *rel)
{
    double best = INFINITY;
    size_t ib = 0;
    double complex pe = target->re + I * target->im;
    for (size_t k = 0; k < n; k++) {
        double d = cabs(p[k].re + I * p[k].im - pe);
        if (d < best) {
            best = d;
            ib = k;
        }
    }
    if (rel)
        *rel = target->wn > 0 ? best / target->wn : best * tau0;
    return ib;
}

void slew_poles_free(slew_poles **p)
{
    if (!p || !*p)
        return;
    free((*p)->p);
    free(*p);
    *p = NULL;
}

/* The poles of m, or of m linearized about a steady slew at rate. */
static slew_status model_poles(const slew_model *m, double rate, slew_pole *p,
                               size_t *n)
{
    if (rate == 0)
        return slew_model_poles(m, p, n);
    double *A = malloc(m->nstates * m->nstates * sizeof *A);
    if (!A)
        return SLEW_ERR_NOMEM;
    slew_status st = slew_model_spin_state(m, rate, A);
    slew_model spun = *m; /* the same model with the spinning A */
    spun.A = A;
    if (st == SLEW_OK)
        st = slew_model_poles(&spun, p, n);
    free(A);
    return st;
}

slew_status slew_analysis_poles_spinning(const slew_system *sys,
                                         slew_model_choice choice,
                                         size_t modes, double spin_rate,
                                         const slew_analysis_settings *s,
                                         slew_poles **out,
                                         slew_detail *detail)
{
    (void)s; /* no setting applies to poles (yet) */
    if (detail)
        detail->text[0] = '\0';
    if (!out || !sys)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "no system or result");
    *out = NULL;
    if (!isfinite(spin_rate))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "the spin rate is not finite");
    if (choice.exact && spin_rate != 0)
        return slew_detail_set_(detail, SLEW_ERR_UNSUPPORTED,
                                "the exact solution has no centripetal "
                                "stiffening: a spin rate needs a truncated "
                                "model");
    slew_poles *r = calloc(1, sizeof *r);
    if (!r)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    r->modes = modes;
    r->exact = choice.exact;
    r->spin_rate = spin_rate;
    slew_status st;
    if (choice.exact) {
        snprintf(r->model, sizeof r->model, "exact");
        r->p = modes ? malloc(modes * sizeof *r->p) : NULL;
        st = r->p ? slew_exact_poles(sys, modes, r->p, &r->counted)
                  : SLEW_ERR_ARG;
        if (st != SLEW_OK)
            slew_exact_fail_(sys, st, detail, "the exact poles");
        r->n = modes;
    } else {
        slew_model *m = NULL;
        st = slew_analysis_model(sys, choice.kind, modes, &m, detail);
        if (st == SLEW_OK) {
            snprintf(r->model, sizeof r->model, "%s", slew_model_name(m->kind));
            r->p = malloc(m->nstates * sizeof *r->p);
            st = r->p ? model_poles(m, spin_rate, r->p, &r->n) : SLEW_ERR_NOMEM;
            if (st != SLEW_OK)
                slew_detail_set_(detail, st, "cannot compute the poles: %s",
                                 slew_status_str(st));
        }
        slew_model_free(&m);
    }
    if (st != SLEW_OK) {
        slew_poles_free(&r);
        return st;
    }
    *out = r;
    return SLEW_OK;
}

slew_status slew_analysis_poles(const slew_system *sys,
                                slew_model_choice choice, size_t modes,
                                const slew_analysis_settings *s,
                                slew_poles **out, slew_detail *detail)
{
    return slew_analysis_poles_spinning(sys, choice, modes, 0.0, s, out,
                                        detail);
}
