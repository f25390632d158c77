/* Calibration (slew_fit.h; docs/physics.md §22): a system's keys fitted to
 * a measured frequency response or time record by GSL's trust-region
 * Levenberg-Marquardt, with the uncertainty from the SVD of the Jacobian.
 *
 * One problem, two kinds of data: the residual function (frf_residuals or
 * time_residuals) is the only part that knows the model; the solver, the
 * coarse global step and the statistics see a vector of residuals of x,
 * the scaled coordinates of the free keys. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "analysis_internal.h"
#include "numcheck.h"
#include "slew_fit.h"
#include "slew_sweep.h"

/* Central-difference step in x (relative for log keys). */
#define FD_STEP 1e-5
/* Coarse step: half-width (in x) and points each side. */
#define SCAN_HALF_WIDTH_LOG 1.3862943611198906 /* log 4 */
#define SCAN_HALF_WIDTH_LIN 3.0
#define SCAN_STEPS 24
#define SCAN_PASSES 4
/* Stages of the continuation in bandwidth. */
#define BAND_STAGES 4
/* Singular values floored at this fraction of the largest for the
 * correlation matrix. */
#define CORR_FLOOR 1e-12
/* A key takes part in an unidentifiable direction when its component
 * there is at least this. */
#define UNID_COMPONENT 0.05

void slew_fit_defaults(slew_fit_settings *s)
{
    if (!s)
        return;
    *s = (slew_fit_settings){.output = SLEW_OUT_HUB_ANGLE,
                             .weighting = SLEW_FIT_RELATIVE,
                             .max_iter = 200,
                             .xtol = 1e-10,
                             .gtol = 1e-12,
                             .global_step = 1,
                             .modes = 24};
}

void slew_fit_free(slew_fit **f)
{
    if (!f)
        return;
    free(*f);
    *f = NULL;
}

/* ---------------------------------------------------------------------- */
/* The problem                                                             */

/* The model behind a time fit, output at the record's times: the exact
 * distributed closed loop (§20) with `poles` pole entries, or, where the
 * exact response refuses the system (poles 0), the truncated servo model
 * at `modes` modes simulated exactly at the record's step. */
typedef struct {
    slew_profile profile;
    double dt;
    size_t skip;     /* samples before the record's first */
    size_t n;
    size_t modes;
    size_t poles;    /* 0: the servo model */
    double *t;       /* n: the record's times (skip + k) dt */
    double *u;       /* n */
    double *y;       /* (skip + n) x SLEW_OUT_COUNT: row k the record's k */
} time_model;

typedef struct problem {
    slew_system base;
    size_t nfree;
    size_t key[SLEW_FIT_MAX_FREE];
    int logk[SLEW_FIT_MAX_FREE];
    double scale[SLEW_FIT_MAX_FREE]; /* linear keys: v = scale x */
    slew_output out;
    size_t m; /* residual components */
    /* the model's residuals at the system sys into r[0..m-1]; SLEW_OK or
     * why they cannot be computed */
    slew_status (*residuals)(struct problem *P, const slew_system *sys,
                             double *r);
    /* frequency responses */
    const double *w;
    const double complex *Hm;
    double *weight;     /* per frequency */
    double complex *H;  /* work: n model values */
    size_t n;
    /* time records */
    const double *ym;
    double yscale;
    time_model tm;
} problem;

/* Which keys a fit may free and how they are scaled: 1 log, 0 linear, -1
 * refused (a key the model does not have). */
static int key_scaling(size_t key, int time_domain)
{
    const char *name = slew_system_key_name(key);
    if (strcmp(name, "beam.modal_damping") == 0)
        return time_domain ? 1 : -1;
    if (strcmp(name, "servo.Kv") == 0 || strcmp(name, "payload.offset") == 0 ||
        strcmp(name, "sensor.gauge_at") == 0)
        return 0;
    return 1;
}

static void to_system(const problem *P, const double *x, slew_system *sys)
{
    *sys = P->base;
    for (size_t j = 0; j < P->nfree; j++)
        slew_system_key_set(sys, P->key[j],
                            P->logk[j] ? exp(x[j]) : P->scale[j] * x[j]);
}

/* The residuals at x; a point outside the bounds (or whose response fails)
 * gets the barrier, so that the solver rejects the step. Returns the
 * status of the model. */
static slew_status eval(problem *P, const double *x, double *r)
{
    slew_system sys;
    to_system(P, x, &sys);
    slew_status st = slew_system_check(&sys, NULL);
    if (st == SLEW_OK)
        st = P->residuals(P, &sys, r);
    if (st == SLEW_OK && !slew_all_finite_(r, P->m))
        st = SLEW_ERR_RANGE;
    if (st != SLEW_OK)
        for (size_t k = 0; k < P->m; k++)
            r[k] = SLEW_FIT_BARRIER;
    return st;
}

static double sumsq(const double *r, size_t m)
{
    double s = 0;
    for (size_t k = 0; k < m; k++)
        s += r[k] * r[k];
    return s;
}

static slew_status frf_residuals(problem *P, const slew_system *sys,
                                 double *r)
{
    slew_status st = slew_exact_freqresp(sys, P->out, P->w, P->n, P->H);
    if (st != SLEW_OK)
        return st;
    for (size_t i = 0; i < P->n; i++) {
        double complex d = (P->H[i] - P->Hm[i]) * P->weight[i];
        r[2 * i] = creal(d);
        r[2 * i + 1] = cimag(d);
    }
    return SLEW_OK;
}

static slew_status time_model_init(time_model *tm, const slew_profile *p,
                                   double dt, size_t skip, size_t n,
                                   size_t modes)
{
    *tm = (time_model){*p, dt, skip, n, modes, 0, NULL, NULL, NULL};
    tm->t = malloc(n * sizeof *tm->t);
    tm->u = malloc(n * sizeof *tm->u);
    tm->y = malloc((skip + n) * SLEW_OUT_COUNT * sizeof *tm->y);
    if (!tm->t || !tm->u || !tm->y)
        return SLEW_ERR_NOMEM;
    for (size_t k = 0; k < n; k++)
        tm->t[k] = (double)(skip + k) * dt;
    return SLEW_OK;
}

static void time_model_free(time_model *tm)
{
    free(tm->t);
    free(tm->u);
    free(tm->y);
}

static slew_status time_model_eval(time_model *tm, const slew_system *sys)
{
    if (tm->poles) {
        slew_exact_tail tail;
        return slew_exact_time_(sys, &tm->profile, NULL, tm->poles, tm->t,
                                tm->n, tm->t[tm->n - 1], tm->u, tm->y, &tail,
                                NULL);
    }
    slew_model *m = NULL;
    slew_status st = slew_model_create(sys, SLEW_MODEL_SERVO, tm->modes, &m,
                                       NULL);
    if (st != SLEW_OK)
        return st;
    slew_sim *sim = NULL;
    st = slew_sim_create(m, &tm->profile, tm->dt, NULL, SLEW_SIM_AUTO, &sim);
    slew_model_free(&m);
    if (st == SLEW_OK)
        st = slew_sim_run(sim, tm->skip + tm->n, NULL, NULL, tm->y, NULL);
    slew_sim_free(&sim);
    if (st == SLEW_OK)
        memmove(tm->y, tm->y + tm->skip * SLEW_OUT_COUNT,
                tm->n * SLEW_OUT_COUNT * sizeof *tm->y);
    return st;
}

/* Chooses the model for sys (the start of a fit): the exact response,
 * its pole count the one SLEW_EXACT_TIME_TOL asks at sys, kept fixed
 * through the iterations so that the residual is a smooth function of
 * the keys; the servo model where the exact one refuses the system (no
 * position feedback, a rig feature it does not build), cannot bound its
 * omitted poles' part (tail not estimated), or would ignore a modal
 * damping that is set or fitted. */
static void time_model_choose(time_model *tm, const slew_system *sys,
                              int modal_damping_free)
{
    tm->poles = 0;
    if (modal_damping_free || sys->modal_damping > 0)
        return;
    slew_exact_tail tail;
    if (slew_exact_time_(sys, &tm->profile, NULL, 0, tm->t, tm->n,
                         tm->t[tm->n - 1], tm->u, tm->y, &tail,
                         NULL) == SLEW_OK && tail.estimated)
        tm->poles = tail.poles;
}

static slew_status time_residuals(problem *P, const slew_system *sys,
                                  double *r)
{
    slew_status st = time_model_eval(&P->tm, sys);
    if (st != SLEW_OK)
        return st;
    for (size_t k = 0; k < P->n; k++)
        r[k] = (P->tm.y[k * SLEW_OUT_COUNT + P->out] - P->ym[k]) / P->yscale;
    return SLEW_OK;
}

/* ---------------------------------------------------------------------- */
/* GSL callbacks                                                           */

/* GSL's position x (of the problem's nfree keys) into the array xv */
static void position_from_gsl(const gsl_vector *x, size_t nfree, double *xv)
{
    for (size_t j = 0; j < nfree; j++)
        xv[j] = gsl_vector_get(x, j);
}

static int gsl_f(const gsl_vector *x, void *params, gsl_vector *f)
{
    problem *P = params;
    double xv[SLEW_FIT_MAX_FREE];
    position_from_gsl(x, P->nfree, xv);
    (void)eval(P, xv, f->data); /* f is contiguous (allocated by GSL) */
    return GSL_SUCCESS;
}

/* Central differences, column by column (f->data is contiguous; J's
 * columns are strided by its tda). */
static int gsl_df(const gsl_vector *x, void *params, gsl_matrix *J)
{
    problem *P = params;
    double xv[SLEW_FIT_MAX_FREE];
    position_from_gsl(x, P->nfree, xv);
    double *rp = malloc(2 * P->m * sizeof *rp);
    if (!rp)
        return GSL_ENOMEM;
    double *rm = rp + P->m;
    for (size_t j = 0; j < P->nfree; j++) {
        double x0 = xv[j], h = FD_STEP * fmax(1.0, fabs(x0) * !P->logk[j]);
        xv[j] = x0 + h;
        slew_status a = eval(P, xv, rp);
        xv[j] = x0 - h;
        slew_status b = eval(P, xv, rm);
        xv[j] = x0;
        if (a != SLEW_OK && b != SLEW_OK) {
            for (size_t k = 0; k < P->m; k++)
                gsl_matrix_set(J, k, j, 0.0);
            continue;
        }
        /* one side out of bounds: a one-sided difference from x itself */
        double *r0 = NULL;
        if (a != SLEW_OK || b != SLEW_OK) {
            r0 = a != SLEW_OK ? rp : rm;
            (void)eval(P, xv, r0);
        }
        for (size_t k = 0; k < P->m; k++) {
            double d = a == SLEW_OK && b == SLEW_OK ? (rp[k] - rm[k]) / (2 * h)
                       : a == SLEW_OK               ? (rp[k] - r0[k]) / h
                                                    : (r0[k] - rm[k]) / h;
            gsl_matrix_set(J, k, j, d);
        }
    }
    free(rp);
    return GSL_SUCCESS;
}

/* ---------------------------------------------------------------------- */
/* The coarse global step                                                  */

/* The index of the largest interior maximum of |H| (n >= 3), or n. */
static size_t largest_peak(const double complex *H, size_t n)
{
    size_t best = n;
    for (size_t i = 1; i + 1 < n; i++)
        if (cabs(H[i]) >= cabs(H[i - 1]) && cabs(H[i]) >= cabs(H[i + 1]) &&
            (best == n || cabs(H[i]) > cabs(H[best])))
            best = i;
    return best;
}

/* 1 when the start's largest resonance on the grid is more than
 * SLEW_FIT_PEAK_TOL away from the measured one. */
static int resonance_off(problem *P, const double *x)
{
    double *r = malloc(P->m * sizeof *r);
    if (!r)
        return 0;
    int off = 0;
    if (eval(P, x, r) == SLEW_OK) { /* leaves the model's H in P->H */
        size_t a = largest_peak(P->Hm, P->n), b = largest_peak(P->H, P->n);
        off = a < P->n && b < P->n &&
              fabs(P->w[b] / P->w[a] - 1) > SLEW_FIT_PEAK_TOL;
    }
    free(r);
    return off;
}

/* Each free key in turn over its scan range, the best cost kept. */
static int coarse_step(problem *P, double *x)
{
    double *r = malloc(P->m * sizeof *r);
    if (!r)
        return 0;
    (void)eval(P, x, r);
    double best = sumsq(r, P->m);
    for (int pass = 0; pass < SCAN_PASSES; pass++) {
    double before = best;
    for (size_t j = 0; j < P->nfree; j++) {
        double x0 = x[j], bx = x0;
        double half = P->logk[j] ? SCAN_HALF_WIDTH_LOG : SCAN_HALF_WIDTH_LIN;
        for (int t = -SCAN_STEPS; t <= SCAN_STEPS; t++) {
            if (t == 0)
                continue;
            x[j] = x0 + half * t / SCAN_STEPS;
            if (eval(P, x, r) != SLEW_OK)
                continue;
            double c = sumsq(r, P->m);
            if (c < best) {
                best = c;
                bx = x[j];
            }
        }
        x[j] = bx;
    }
    if (!(best < before))
        break;
    }
    free(r);
    return 1;
}

/* ---------------------------------------------------------------------- */
/* Statistics                                                              */

/* The uncertainty of the solution from the Jacobian J (m x p, in x). */
static slew_status statistics(const problem *P, const gsl_matrix *J,
                              double ssr, const double *x, slew_fit *f)
{
    size_t m = P->m, p = P->nfree;
    gsl_matrix *U = gsl_matrix_alloc(m, p);
    gsl_matrix *V = gsl_matrix_alloc(p, p);
    gsl_vector *S = gsl_vector_alloc(p), *work = gsl_vector_alloc(p);
    slew_status st = SLEW_ERR_NOMEM;
    if (!U || !V || !S || !work)
        goto done;
    gsl_matrix_memcpy(U, J);
    if (gsl_linalg_SV_decomp(U, V, S, work) != GSL_SUCCESS) {
        st = SLEW_ERR_ILLCOND;
        goto done;
    }
    double smax = gsl_vector_get(S, 0);
    double s2 = m > p ? ssr / (double)(m - p) : 0.0, s = sqrt(s2);
    f->rcond = smax > 0 ? gsl_vector_get(S, p - 1) / smax : 0.0;
    int null_dir[SLEW_FIT_MAX_FREE] = {0};
    for (size_t i = 0; i < p; i++) {
        double si = gsl_vector_get(S, i);
        double rc = smax > 0 ? si / smax : 0.0;
        double se = si > 0 ? s / si : INFINITY;
        if (rc < SLEW_FIT_RCOND_MIN || !(se <= SLEW_FIT_UNIDENTIFIABLE_SE)) {
            null_dir[i] = 1;
            slew_fit_combination *c = &f->unidentifiable[f->nunidentifiable++];
            /* sign: the largest component positive */
            size_t big = 0;
            for (size_t j = 0; j < p; j++)
                if (fabs(gsl_matrix_get(V, j, i)) >
                    fabs(gsl_matrix_get(V, big, i)))
                    big = j;
            double sg = gsl_matrix_get(V, big, i) < 0 ? -1.0 : 1.0;
            for (size_t j = 0; j < p; j++)
                c->dir[j] = sg * gsl_matrix_get(V, j, i);
            c->rcond = rc;
            c->se = isfinite(se) ? fmin(se, 1e300) : 1e300;
        }
    }
    /* covariance over the identifiable directions; correlation with the
     * singular values floored */
    double cov[SLEW_FIT_MAX_FREE][SLEW_FIT_MAX_FREE] = {{0}};
    double reg[SLEW_FIT_MAX_FREE][SLEW_FIT_MAX_FREE] = {{0}};
    for (size_t i = 0; i < p; i++) {
        double si = gsl_vector_get(S, i);
        double fl = fmax(si, CORR_FLOOR * smax);
        for (size_t a = 0; a < p; a++)
            for (size_t b = 0; b < p; b++) {
                double vv = gsl_matrix_get(V, a, i) * gsl_matrix_get(V, b, i);
                if (!null_dir[i])
                    cov[a][b] += s2 * vv / (si * si);
                reg[a][b] += vv / (fl * fl);
            }
    }
    for (size_t a = 0; a < p; a++) {
        slew_fit_param *q = &f->params[a];
        int unid = 0;
        for (size_t i = 0; i < p; i++)
            unid |= null_dir[i] &&
                    fabs(gsl_matrix_get(V, a, i)) >= UNID_COMPONENT;
        double dvdx = q->log_scaled ? exp(x[a]) : P->scale[a];
        q->have_stderr = !unid;
        q->stderr_ = unid ? 0.0 : fabs(dvdx) * sqrt(cov[a][a]);
        for (size_t b = 0; b < p; b++) {
            double d = sqrt(reg[a][a] * reg[b][b]);
            double c = d > 0 ? reg[a][b] / d : (a == b);
            f->correlation[a * p + b] = fmax(-1.0, fmin(1.0, c));
        }
    }
    st = SLEW_OK;
    for (size_t a = 0; a < p; a++)
        if (!isfinite(f->params[a].stderr_))
            st = SLEW_ERR_RANGE;
done:
    gsl_matrix_free(U);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(work);
    return st;
}

/* ---------------------------------------------------------------------- */
/* The driver                                                              */

/* The checks and the problem both fits share: *s the settings (the
 * defaults into *def when NULL), n the data points the caller has checked
 * for NULL arrays (have_data). */
static slew_status setup(problem *P, const slew_system *start,
                         const size_t *keys, size_t nkeys, int time_domain,
                         const slew_fit_settings **s_io,
                         slew_fit_settings *def, int have_data, size_t n,
                         slew_fit **out, double *x, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    if (!*s_io) {
        slew_fit_defaults(def);
        *s_io = def;
    }
    const slew_fit_settings *s = *s_io;
    if (!have_data || n < SLEW_FIT_MIN_POINTS || n > SLEW_FIT_MAX_POINTS)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "give %d to %zu "
                                "measured %s", SLEW_FIT_MIN_POINTS,
                                SLEW_FIT_MAX_POINTS,
                                time_domain ? "samples" : "frequencies");
    if (!start || !keys || nkeys == 0 || nkeys > SLEW_FIT_MAX_FREE)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "give 1 to %d keys to "
                                "fit", SLEW_FIT_MAX_FREE);
    if ((unsigned)s->output >= SLEW_OUT_COUNT || s->max_iter == 0 ||
        !(s->xtol > 0) || !(s->gtol > 0) || s->modes == 0 ||
        s->modes > SLEW_MODEL_MAX_MODES ||
        (s->weighting != SLEW_FIT_RELATIVE && s->weighting != SLEW_FIT_ABSOLUTE))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad fit settings");
    const char *bad = NULL;
    if (slew_system_check(start, &bad) != SLEW_OK)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the start system is "
                                "not valid (%s)", bad ? bad : "?");
    memset(P, 0, sizeof *P);
    P->base = *start;
    P->nfree = nkeys;
    P->out = s->output;
    for (size_t j = 0; j < nkeys; j++) {
        if (keys[j] >= slew_system_key_count())
            return slew_detail_set_(detail, SLEW_ERR_ARG, "unknown key");
        for (size_t i = 0; i < j; i++)
            if (keys[i] == keys[j])
                return slew_detail_set_(detail, SLEW_ERR_ARG, "%s is given "
                                        "twice", slew_system_key_name(keys[j]));
        const char *name = slew_system_key_name(keys[j]);
        int sc = key_scaling(keys[j], time_domain);
        if (sc < 0)
            return slew_detail_set_(detail, SLEW_ERR_ARG, "%s cannot be "
                                    "fitted to a frequency response: the "
                                    "exact model has no such term (fit "
                                    "beam.kelvin_voigt)", name);
        double v = slew_system_key_get(start, keys[j]);
        P->key[j] = keys[j];
        P->logk[j] = sc;
        if (sc) {
            if (!(v > 0))
                return slew_detail_set_(detail, SLEW_ERR_ARG, "%s starts at "
                                        "%g: a fitted %s needs a positive "
                                        "start value", name, v, name);
            x[j] = log(v);
        } else {
            /* a natural scale: the start value, or the beam length for a
             * position, Kp tau0 for Kv */
            slew_derived d;
            (void)slew_system_derive(start, &d);
            double nat = strcmp(name, "servo.Kv") == 0
                             ? (start->Kp > 0 ? start->Kp * d.tau0 : 1.0)
                             : start->length;
            P->scale[j] = fabs(v) > 0 ? fabs(v) : nat;
            x[j] = v / P->scale[j];
        }
    }
    return SLEW_OK;
}

/* GSL's trust-region Levenberg-Marquardt from x (updated) on the current
 * residuals; the GSL status (GSL_SUCCESS: a convergence test passed). */
static int local_solve(problem *P, double *x, const slew_fit_settings *s,
                       size_t *iterations)
{
    gsl_multifit_nlinear_parameters par =
        gsl_multifit_nlinear_default_parameters();
    par.trs = gsl_multifit_nlinear_trs_lm;
    par.scale = gsl_multifit_nlinear_scale_more;
    gsl_multifit_nlinear_fdf fdf = {.f = gsl_f, .df = gsl_df, .fvv = NULL,
                                    .n = P->m, .p = P->nfree, .params = P};
    gsl_multifit_nlinear_workspace *ws = gsl_multifit_nlinear_alloc(
        gsl_multifit_nlinear_trust, &par, P->m, P->nfree);
    if (!ws)
        return GSL_ENOMEM;
    gsl_vector_view xv = gsl_vector_view_array(x, P->nfree);
    int info = 0, gst = gsl_multifit_nlinear_init(&xv.vector, &fdf, ws);
    if (gst == GSL_SUCCESS)
        gst = gsl_multifit_nlinear_driver(s->max_iter, s->xtol, s->gtol, 0.0,
                                          NULL, NULL, &info, ws);
    position_from_gsl(gsl_multifit_nlinear_position(ws), P->nfree, x);
    *iterations = gsl_multifit_nlinear_niter(ws);
    gsl_multifit_nlinear_free(ws);
    /* no step reduces the cost (the driver says GSL_EMAXITER when that
     * happens on the first iteration, with info GSL_ENOPROG): a
     * stationary point to rounding, which an exact fit reaches */
    return gst == GSL_ENOPROG || info == GSL_ENOPROG ? GSL_SUCCESS : gst;
}

static slew_status solve(problem *P, double *x, const slew_fit_settings *s,
                         int time_domain, slew_fit **out, slew_detail *detail)
{
    size_t p = P->nfree, m = P->m;
    if (m <= p)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "%zu data values for "
                                "%zu keys: too few", m, p);
    slew_fit *f = calloc(1, sizeof *f);
    double *r = malloc(m * sizeof *r);
    if (!f || !r) {
        free(f);
        free(r);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    f->time_domain = time_domain;
    f->output = P->out;
    f->nfree = p;
    f->points = m;
    f->start = P->base;
    for (size_t j = 0; j < p; j++) {
        slew_fit_param *q = &f->params[j];
        q->key = P->key[j];
        q->log_scaled = P->logk[j];
        q->start = slew_system_key_get(&P->base, P->key[j]);
        const char *full = slew_system_key_name(P->key[j]);
        const char *bare = strchr(full, '.') + 1;
        int core = !strncmp(full, "beam.", 5) || !strncmp(full, "motor.", 6) ||
                   !strncmp(full, "gear.", 5) || !strncmp(full, "servo.", 6);
        snprintf(q->name, sizeof q->name, "%s", core ? bare : full);
    }
    slew_status st = eval(P, x, r);
    if (st != SLEW_OK) {
        free(f);
        free(r);
        return slew_detail_set_(detail, st, "cannot compute the start "
                                "system's %s response: %s",
                                slew_output_name(P->out), slew_status_str(st));
    }
    f->start_rms = sqrt(sumsq(r, m) / (double)m);

    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int gst = GSL_SUCCESS;
    if (time_domain) {
        /* the scan (a few hundred responses, far from the truth) on the
         * servo model, tens of times cheaper than the exact one and within
         * 1e-8 of it: only the local solve needs the exact model */
        if (s->global_step) {
            const size_t poles = P->tm.poles;
            P->tm.poles = 0;
            f->global_step = coarse_step(P, x);
            P->tm.poles = poles;
        }
        gst = local_solve(P, x, s, &f->iterations);
    } else {
        /* continuation in bandwidth: the lower part of the band first
         * (few, broad resonances), then more of it, each stage starting
         * where the last ended */
        size_t n_all = P->n, p2 = (p + 1) / 2 + 1;
        int off = s->global_step && (resonance_off(P, x) ||
                                      f->start_rms > SLEW_FIT_FAR_RMS);
        double lw0 = log(P->w[0]), span = log(P->w[n_all - 1]) - lw0;
        for (int stage = 1; stage <= BAND_STAGES; stage++) {
            size_t nb = n_all;
            if (off && stage < BAND_STAGES) {
                double top = lw0 + span * stage / BAND_STAGES;
                nb = 0;
                while (nb < n_all && log(P->w[nb]) <= top)
                    nb++;
                if (nb < p2)
                    continue;
            } else if (stage < BAND_STAGES)
                continue; /* the start is close: the whole band at once */
            P->n = nb;
            P->m = 2 * nb;
            if (off)
                f->global_step = coarse_step(P, x);
            size_t it = 0;
            gst = local_solve(P, x, s, &it);
            f->iterations += it;
            if (gst == GSL_ENOMEM)
                break;
        }
        P->n = n_all;
        P->m = m;
    }
    if (gst == GSL_ENOMEM || gst == GSL_EINVAL) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "the solver failed: "
                              "%s", gsl_strerror(gst));
        goto done;
    }
    if ((st = eval(P, x, r)) != SLEW_OK) {
        st = slew_detail_set_(detail, st, "the solution's response cannot "
                              "be computed: %s", slew_status_str(st));
        goto done;
    }
    double ssr = sumsq(r, m);
    f->residual_rms = sqrt(ssr / (double)m);
    f->converged = gst == GSL_SUCCESS;
    /* the Jacobian at the solution (the driver's is of the last step's
     * start) */
    gsl_matrix *J = gsl_matrix_alloc(m, p);
    if (!J) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    gsl_vector_view xs = gsl_vector_view_array(x, p);
    gsl_df(&xs.vector, P, J);
    st = statistics(P, J, ssr, x, f);
    gsl_matrix_free(J);
    if (st != SLEW_OK) {
        st = slew_detail_set_(detail, st, "cannot compute the standard "
                              "errors: %s", slew_status_str(st));
        goto done;
    }
    to_system(P, x, &f->fitted);
    for (size_t j = 0; j < p; j++)
        f->params[j].value = slew_system_key_get(&f->fitted, P->key[j]);
    if (!slew_all_finite_(f->correlation, p * p) ||
        !isfinite(f->residual_rms))
        st = slew_detail_set_(detail, SLEW_ERR_RANGE, "a result is not "
                              "finite");
done:
    gsl_set_error_handler(old);
    free(r);
    if (st != SLEW_OK)
        free(f);
    else
        *out = f;
    return st;
}

/* The measured response of a frequency fit, checked, and its residuals'
 * weights (P->weight and P->H allocated: the caller frees them). */
static slew_status frf_prepare(problem *P, const slew_fit_frf_data *data,
                               const slew_fit_settings *s,
                               slew_detail *detail)
{
    double hmax = 0;
    for (size_t i = 0; i < data->n; i++) {
        if (!(isfinite(data->w[i]) && data->w[i] > 0) ||
            (i > 0 && !(data->w[i] > data->w[i - 1])) ||
            !slew_all_finite_complex_(&data->H[i], 1))
            return slew_detail_set_(detail, SLEW_ERR_ARG, "measured point "
                                    "%zu: frequencies must be finite, > 0 "
                                    "and ascending, responses finite", i + 1);
        hmax = fmax(hmax, cabs(data->H[i]));
    }
    if (!(hmax > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the measured response "
                                "is zero everywhere");
    P->residuals = frf_residuals;
    P->w = data->w;
    P->Hm = data->H;
    P->n = data->n;
    P->m = 2 * data->n;
    P->weight = malloc(data->n * sizeof *P->weight);
    P->H = malloc(data->n * sizeof *P->H);
    if (!P->weight || !P->H)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    /* relative: 1 / |H_meas|, floored at 1e-9 of the largest so that a
     * measured zero does not weigh infinitely */
    for (size_t i = 0; i < data->n; i++)
        P->weight[i] = s->weighting == SLEW_FIT_RELATIVE
                           ? 1.0 / fmax(cabs(data->H[i]), 1e-9 * hmax)
                           : 1.0 / hmax;
    return SLEW_OK;
}

/* The step dt and the samples before the first (*skip) of a record, and
 * the sum of its squares; SLEW_ERR_ARG for a record that is not finite,
 * uniform, on a multiple of its step, or zero. */
static slew_status record_grid(const slew_fit_time_data *data, double *dt_out,
                               size_t *skip, double *ss_out,
                               slew_detail *detail)
{
    if (slew_profile_check(&data->profile) != SLEW_OK)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad profile");
    double dt = (data->t[data->n - 1] - data->t[0]) / (double)(data->n - 1);
    double ss = 0;
    for (size_t k = 0; k < data->n; k++) {
        if (!isfinite(data->t[k]) || !isfinite(data->y[k]) ||
            fabs(data->t[k] - (data->t[0] + (double)k * dt)) > 1e-6 * dt)
            return slew_detail_set_(detail, SLEW_ERR_ARG, "sample %zu: the "
                                    "record must be finite and uniformly "
                                    "sampled", k + 1);
        ss += data->y[k] * data->y[k];
    }
    double k0 = data->t[0] / dt;
    if (!(dt > 0) || !(data->t[0] >= 0) || fabs(k0 - nearbyint(k0)) > 1e-6 ||
        k0 > (double)SLEW_FIT_MAX_POINTS)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the record must start "
                                "at t >= 0 on a multiple of its step %g s",
                                dt);
    if (!(ss > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the record is zero "
                                "everywhere");
    *dt_out = dt;
    *skip = (size_t)nearbyint(k0);
    *ss_out = ss;
    return SLEW_OK;
}

/* The measured record of a time fit, checked, and the model that
 * simulates it (P->tm allocated: the caller frees it). */
static slew_status time_prepare(problem *P, const slew_fit_time_data *data,
                                const slew_fit_settings *s,
                                slew_detail *detail)
{
    double dt, ss;
    size_t skip;
    slew_status st = record_grid(data, &dt, &skip, &ss, detail);
    if (st != SLEW_OK)
        return st;
    P->residuals = time_residuals;
    P->ym = data->y;
    P->n = data->n;
    P->m = data->n;
    P->yscale = sqrt(ss / (double)data->n);
    st = time_model_init(&P->tm, &data->profile, dt, skip, data->n, s->modes);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "out of memory");
    int md_free = 0;
    for (size_t j = 0; j < P->nfree; j++)
        md_free |= !strcmp(slew_system_key_name(P->key[j]),
                           "beam.modal_damping");
    time_model_choose(&P->tm, &P->base, md_free);
    return SLEW_OK;
}

/* Both fits: the shared checks and start (setup), the measured data of
 * the domain (frf, or rec when time_domain), the solution. */
static slew_status fit(const slew_system *start, const size_t *keys,
                       size_t nkeys, int time_domain,
                       const slew_fit_frf_data *frf,
                       const slew_fit_time_data *rec,
                       const slew_fit_settings *s, slew_fit **out,
                       slew_detail *detail)
{
    slew_fit_settings def;
    problem P;
    double x[SLEW_FIT_MAX_FREE];
    int have_data = time_domain ? rec && rec->t && rec->y
                                : frf && frf->w && frf->H;
    size_t n = time_domain ? (rec ? rec->n : 0) : (frf ? frf->n : 0);
    slew_status st = setup(&P, start, keys, nkeys, time_domain, &s, &def,
                           have_data, n, out, x, detail);
    if (st != SLEW_OK)
        return st;
    st = time_domain ? time_prepare(&P, rec, s, detail)
                     : frf_prepare(&P, frf, s, detail);
    if (st == SLEW_OK)
        st = solve(&P, x, s, time_domain, out, detail);
    if (st == SLEW_OK && time_domain)
        (*out)->exact_poles = P.tm.poles;
    free(P.weight);
    free(P.H);
    time_model_free(&P.tm);
    return st;
}

slew_status slew_fit_frf(const slew_system *start, const size_t *keys,
                         size_t nkeys, const slew_fit_frf_data *data,
                         const slew_fit_settings *s, slew_fit **out,
                         slew_detail *detail)
{
    return fit(start, keys, nkeys, 0, data, NULL, s, out, detail);
}

slew_status slew_fit_time(const slew_system *start, const size_t *keys,
                          size_t nkeys, const slew_fit_time_data *data,
                          const slew_fit_settings *s, slew_fit **out,
                          slew_detail *detail)
{
    return fit(start, keys, nkeys, 1, NULL, data, s, out, detail);
}

slew_status slew_fit_model_frf(const slew_system *sys, slew_output out,
                               const double *w, size_t n, double complex *H,
                               slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    slew_status st = slew_exact_freqresp(sys, out, w, n, H);
    if (st != SLEW_OK)
        return slew_exact_fail_(sys, st, detail, "the exact response");
    return SLEW_OK;
}

slew_status slew_fit_model_time(const slew_system *sys, slew_output out,
                                const slew_fit_time_data *data,
                                const slew_fit_settings *s, double *y,
                                slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    slew_fit_settings def;
    if (!s) {
        slew_fit_defaults(&def);
        s = &def;
    }
    if (!sys || !data || !data->t || !data->y || !y || data->n < 2 ||
        data->n > SLEW_FIT_MAX_POINTS || (unsigned)out >= SLEW_OUT_COUNT ||
        s->modes == 0 || s->modes > SLEW_MODEL_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    double dt, ss;
    size_t skip;
    slew_status st = record_grid(data, &dt, &skip, &ss, detail);
    if (st != SLEW_OK)
        return st;
    time_model tm;
    st = time_model_init(&tm, &data->profile, dt, skip, data->n, s->modes);
    if (st == SLEW_OK) {
        time_model_choose(&tm, sys, 0);
        st = time_model_eval(&tm, sys);
    }
    for (size_t k = 0; k < data->n && st == SLEW_OK; k++)
        y[k] = tm.y[k * SLEW_OUT_COUNT + out];
    const size_t poles = tm.poles;
    time_model_free(&tm);
    if (st == SLEW_OK && !slew_all_finite_(y, data->n))
        st = SLEW_ERR_RANGE;
    return st != SLEW_OK ? slew_detail_set_(detail, st, "cannot compute the "
                                            "%s time response: %s",
                                            poles ? "exact" : "servo model's",
                                            slew_status_str(st))
                         : SLEW_OK;
}

slew_status slew_fit_curves_compute(const slew_fit *f,
                                    const slew_fit_frf_data *frf,
                                    const slew_fit_time_data *rec,
                                    const slew_fit_settings *s,
                                    slew_fit_curves **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (out)
        *out = NULL;
    if (!f || !out || (f->time_domain ? !rec : !frf))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    size_t n = f->time_domain ? rec->n : frf->n;
    if (n < 1 || n > SLEW_FIT_MAX_POINTS)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    slew_fit_curves *c = calloc(1, sizeof *c);
    if (!c)
        return SLEW_ERR_NOMEM;
    c->n = n;
    slew_status st = SLEW_ERR_NOMEM;
    if (f->time_domain) {
        c->y_start = malloc(n * sizeof *c->y_start);
        c->y_fitted = malloc(n * sizeof *c->y_fitted);
        if (c->y_start && c->y_fitted)
            st = slew_fit_model_time(&f->start, f->output, rec, s,
                                     c->y_start, detail);
        if (st == SLEW_OK)
            st = slew_fit_model_time(&f->fitted, f->output, rec, s,
                                     c->y_fitted, detail);
    } else {
        c->H_start = malloc(n * sizeof *c->H_start);
        c->H_fitted = malloc(n * sizeof *c->H_fitted);
        if (c->H_start && c->H_fitted)
            st = slew_fit_model_frf(&f->start, f->output, frf->w, n,
                                    c->H_start, detail);
        if (st == SLEW_OK)
            st = slew_fit_model_frf(&f->fitted, f->output, frf->w, n,
                                    c->H_fitted, detail);
    }
    if (st != SLEW_OK)
        slew_fit_curves_free(&c);
    *out = c;
    return st;
}

void slew_fit_curves_free(slew_fit_curves **c)
{
    if (!c || !*c)
        return;
    free((*c)->H_start);
    free((*c)->H_fitted);
    free((*c)->y_start);
    free((*c)->y_fitted);
    free(*c);
    *c = NULL;
}
