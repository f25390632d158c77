/* Root loci (slew_analysis.h): the poles of the exact system and of
 * truncated models as a gain varies, followed branch by branch, with
 * values inserted where a branch moves fast, the gain of best damping of
 * the first flexible mode and the range where the loop is unstable. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

const char *slew_locus_param_name(slew_locus_param p)
{
    return p == SLEW_LOCUS_KP ? "Kp" : p == SLEW_LOCUS_KV ? "Kv" : "ratio";
}

static slew_system at_value(const slew_system *sys, slew_locus_param p,
                            double v)
{
    slew_system s = *sys;
    if (p == SLEW_LOCUS_KP)
        s.Kp = v;
    else if (p == SLEW_LOCUS_KV)
        s.Kv = v;
    else
        s.Kp = v * s.Ra * s.EI / (s.gear_ratio * s.Kt * s.length);
    return s;
}

/* The poles of one choice at one value (entries: pairs once, real ones). */
static slew_status pole_set(const slew_system *sys, slew_locus_param p, double v,
                            slew_model_choice ch, size_t modes,
                            slew_poles **out, slew_detail *detail)
{
    slew_system s = at_value(sys, p, v);
    slew_status st = slew_analysis_poles(&s, ch, modes, NULL, out, detail);
    if (st != SLEW_OK && detail) {
        char why[sizeof detail->text];
        memcpy(why, detail->text, sizeof why);
        slew_detail_set_(detail, st, "%s = %g: %s", slew_locus_param_name(p),
                         v, why);
    }
    return st;
}

static double complex pc(const slew_pole *p)
{
    return p->re + I * p->im;
}

/* A growing branch table: rows of cap_b poles. */
typedef struct {
    size_t nb, cap_b, nv, cap_v;
    slew_pole *p; /* cap_v x cap_b */
} table;

static slew_pole *row(table *t, size_t v)
{
    return t->p + v * t->cap_b;
}

/* Matches the new poles q[0..nq-1] to the branches of the last row (with
 * predicted positions pred[b]) greedily by nearest distance, writes the
 * new row and appends branches for unmatched poles. Returns the largest
 * move of a branch relative to its distance to the nearest other pole of
 * the last row. */
static double match(table *t, const slew_pole *q, size_t nq,
                    const double complex *pred)
{
    size_t nb = t->nb;
    const slew_pole *last = row(t, t->nv - 1);
    slew_pole *next = row(t, t->nv);
    unsigned char *bused = calloc(nb + 1, 1), *qused = calloc(nq + 1, 1);
    double worst = 0;
    if (!bused || !qused) {
        free(bused);
        free(qused);
        return INFINITY;
    }
    for (size_t done = 0; done < nb && done < nq; done++) {
        double best = INFINITY;
        size_t bb = 0, bq = 0;
        for (size_t b = 0; b < nb; b++) {
            if (bused[b])
                continue;
            for (size_t k = 0; k < nq; k++) {
                double d = qused[k] ? INFINITY : cabs(pc(&q[k]) - pred[b]);
                if (d < best) {
                    best = d;
                    bb = b;
                    bq = k;
                }
            }
        }
        if (!isfinite(best))
            break;
        bused[bb] = qused[bq] = 1;
        next[bb] = q[bq];
    }
    for (size_t b = 0; b < nb; b++) {
        if (!bused[b]) { /* joined another: hold the nearest pole */
            double best = INFINITY;
            for (size_t k = 0; k < nq; k++) {
                double d = cabs(pc(&q[k]) - pc(&last[b]));
                if (d < best) {
                    best = d;
                    next[b] = q[k];
                }
            }
        }
        double gap = INFINITY;
        for (size_t c = 0; c < nb; c++)
            if (c != b && cabs(pc(&last[c]) - pc(&last[b])) > 0)
                gap = fmin(gap, cabs(pc(&last[c]) - pc(&last[b])));
        if (!isfinite(gap))
            gap = fmax(last[b].wn, 1e-300);
        double mv = cabs(pc(&next[b]) - pc(&last[b])) / fmax(gap, 1e-300);
        worst = fmax(worst, mv);
    }
    for (size_t k = 0; k < nq && t->nb < t->cap_b; k++)
        if (!qused[k]) {
            /* a new branch (a pair that split into two real poles): in the
             * rows before, it sits where it was born */
            for (size_t v = 0; v <= t->nv; v++)
                row(t, v)[t->nb] = q[k];
            t->nb++;
        }
    free(bused);
    free(qused);
    return worst;
}

static double max_re(const slew_poles *p)
{
    double m = -INFINITY;
    for (size_t i = 0; i < p->n; i++)
        m = fmax(m, p->p[i].re);
    return m;
}

/* Follows one series over the values; the values of the first series are
 * kept for the others (refinement is decided on the first). */
static slew_status follow(const slew_system *sys, slew_locus_param prm,
                          const double *grid, size_t ng, slew_model_choice ch,
                          size_t modes, int refine, table *t, double **vals,
                          size_t *nv, slew_detail *detail)
{
    slew_poles *cur = NULL;
    slew_status st = pole_set(sys, prm, grid[0], ch, modes, &cur, detail);
    if (st != SLEW_OK)
        return st;
    t->cap_b = 2 * cur->n + 8;
    t->cap_v = refine ? SLEW_LOCUS_MAX_VALUES : ng;
    t->p = calloc(t->cap_v * t->cap_b, sizeof *t->p);
    double *v = refine ? malloc(t->cap_v * sizeof *v) : *vals;
    if (!t->p || !v) {
        slew_poles_free(&cur);
        if (refine)
            free(v);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    t->nb = cur->n;
    memcpy(row(t, 0), cur->p, cur->n * sizeof *cur->p);
    t->nv = 1;
    v[0] = grid[0];
    slew_poles_free(&cur);
    double complex *pred = malloc(t->cap_b * sizeof *pred);
    if (!pred)
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    size_t gi = 1;
    double target = ng > 1 ? grid[1] : grid[0];
    while (st == SLEW_OK && gi < ng) {
        if (t->nv == t->cap_v)
            break; /* the refinement's budget is spent: coarser from here */
        slew_poles *q = NULL;
        st = pole_set(sys, prm, target, ch, modes, &q, detail);
        if (st != SLEW_OK)
            break;
        /* linear prediction from the last two accepted values */
        for (size_t b = 0; b < t->nb; b++) {
            double complex p1 = pc(&row(t, t->nv - 1)[b]);
            pred[b] = p1;
            if (t->nv >= 2) {
                double complex p0 = pc(&row(t, t->nv - 2)[b]);
                double h0 = v[t->nv - 1] - v[t->nv - 2];
                if (h0 != 0)
                    pred[b] = p1 + (p1 - p0) * (target - v[t->nv - 1]) / h0;
            }
        }
        size_t nb_before = t->nb;
        double mv = match(t, q->p, q->n, pred);
        double step = target - v[t->nv - 1];
        if (refine && mv > 0.1 && fabs(step) > 1e-9 * fabs(target) + 1e-300 &&
            t->nv + (ng - gi) + 1 < t->cap_v) {
            t->nb = nb_before; /* undo the new branches of this try */
            target = v[t->nv - 1] + 0.5 * step;
        } else {
            v[t->nv++] = target;
            if (target == grid[gi])
                gi++; /* a grid value reached, not an inserted one */
            if (gi < ng)
                target = grid[gi];
        }
        slew_poles_free(&q);
    }
    free(pred);
    if (st != SLEW_OK) {
        if (refine)
            free(v);
        return st;
    }
    if (refine)
        *vals = v;
    *nv = t->nv;
    return SLEW_OK;
}

/* The damping ratio of the exact (or first) series' pole nearest to z at
 * value v. */
static double zeta_near(const slew_system *sys, slew_locus_param prm,
                        double v, slew_model_choice ch, size_t modes,
                        double complex z, double complex *where)
{
    slew_poles *q = NULL;
    if (pole_set(sys, prm, v, ch, modes, &q, NULL) != SLEW_OK)
        return -INFINITY;
    double best = INFINITY, zeta = -INFINITY;
    for (size_t k = 0; k < q->n; k++) {
        double d = cabs(pc(&q->p[k]) - z);
        if (d < best) {
            best = d;
            zeta = q->p[k].zeta;
            *where = pc(&q->p[k]);
        }
    }
    slew_poles_free(&q);
    return zeta;
}

static double max_re_at(const slew_system *sys, slew_locus_param prm, double v,
                        slew_model_choice ch, size_t modes)
{
    slew_poles *q = NULL;
    if (pole_set(sys, prm, v, ch, modes, &q, NULL) != SLEW_OK)
        return NAN;
    double m = max_re(q);
    slew_poles_free(&q);
    return m;
}

/* Where max Re crosses 0 between a (sign sa) and c. */
static double crossing(const slew_system *sys, slew_locus_param prm, double a,
                       double c, int unstable_at_a, slew_model_choice ch,
                       size_t modes)
{
    for (int it = 0; it < 60 && fabs(c - a) > 1e-12 * fmax(fabs(a), fabs(c)); it++) {
        double m = 0.5 * (a + c);
        double r = max_re_at(sys, prm, m, ch, modes);
        if (isnan(r))
            break;
        if ((r > 0) == unstable_at_a)
            a = m;
        else
            c = m;
    }
    return 0.5 * (a + c);
}

void slew_locus_free(slew_locus **l)
{
    if (!l || !*l)
        return;
    for (size_t i = 0; i < (*l)->nseries; i++)
        free((*l)->series[i].poles);
    free((*l)->values);
    free(*l);
    *l = NULL;
}

slew_status slew_analysis_locus(const slew_system *sys, slew_locus_param prm,
                                double from, double to, size_t points,
                                const slew_model_choice *choices, size_t n,
                                size_t modes, const slew_analysis_settings *s,
                                slew_locus **out, slew_detail *detail)
{
    (void)s;
    if (!out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "no result");
    *out = NULL;
    if (!sys || !choices || n == 0 || n > SLEW_FREQRESP_MAX_SERIES ||
        modes == 0 || (int)prm < 0 || prm > SLEW_LOCUS_RATIO)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    if (!(isfinite(from) && isfinite(to) && from < to) || points < 2 ||
        points > SLEW_LOCUS_MAX_VALUES / 2)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the range must be "
                                "FROM < TO, finite, with 2 to %d points",
                                SLEW_LOCUS_MAX_VALUES / 2);
    if (prm != SLEW_LOCUS_KV && from < 0)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "%s must be >= 0",
                                slew_locus_param_name(prm));
    for (size_t j = 0; j < n; j++)
        if (!choices[j].exact && slew_model_is_open_loop(choices[j].kind))
            return slew_detail_set_(detail, SLEW_ERR_ARG, "%s is an open "
                                    "loop: no gain acts on it",
                                    slew_model_name(choices[j].kind));
    double *grid = malloc(points * sizeof *grid);
    slew_locus *l = calloc(1, sizeof *l);
    if (!grid || !l) {
        free(grid);
        free(l);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    int lg = from > 0 && to / from > 100;
    for (size_t i = 0; i < points; i++) {
        double t = (double)i / (double)(points - 1);
        grid[i] = lg ? from * pow(to / from, t) : from + t * (to - from);
    }
    grid[points - 1] = to;
    l->param = prm;
    /* the reference series: exact if asked, else the first */
    size_t ref = 0;
    for (size_t j = 0; j < n; j++)
        if (choices[j].exact) {
            ref = j;
            break;
        }
    slew_status st = SLEW_OK;
    table tt[SLEW_FREQRESP_MAX_SERIES] = {{0}};
    /* the reference decides the values; the others follow them */
    size_t order[SLEW_FREQRESP_MAX_SERIES], no = 0;
    order[no++] = ref;
    for (size_t j = 0; j < n; j++)
        if (j != ref)
            order[no++] = j;
    for (size_t oi = 0; oi < n && st == SLEW_OK; oi++) {
        size_t j = order[oi];
        size_t nv = 0;
        if (oi == 0)
            st = follow(sys, prm, grid, points, choices[j], modes, 1, &tt[j],
                        &l->values, &nv, detail);
        else
            st = follow(sys, prm, l->values, l->nvalues, choices[j], modes, 0,
                        &tt[j], &l->values, &nv, detail);
        if (st != SLEW_OK)
            break;
        if (oi == 0)
            l->nvalues = nv;
        slew_locus_series *sr = &l->series[j];
        sr->choice = choices[j];
        snprintf(sr->label, sizeof sr->label, "%s",
                 choices[j].exact ? "exact" : slew_model_name(choices[j].kind));
        sr->npoles = tt[j].nb;
        sr->poles = malloc(l->nvalues * tt[j].nb * sizeof *sr->poles);
        if (!sr->poles) {
            st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
            break;
        }
        for (size_t v = 0; v < l->nvalues; v++)
            memcpy(sr->poles + v * tt[j].nb, row(&tt[j], v),
                   tt[j].nb * sizeof *sr->poles);
        l->nseries = n;
        slew_analysis_report_progress(s, (double)(oi + 1) / (double)n);
    }
    for (size_t j = 0; j < n; j++)
        free(tt[j].p);
    free(grid);
    if (st != SLEW_OK) {
        l->nseries = n;
        slew_locus_free(&l);
        return st;
    }

    /* The first flexible mode: the branch nearest i beta_2^2 / tau0 of the
     * spring hub at the first value. */
    const slew_locus_series *rs = &l->series[ref];
    slew_system s0 = at_value(sys, prm, l->values[0]);
    slew_bc bc;
    double beta[2];
    slew_derived d;
    if (slew_system_bc(&s0, &bc) == SLEW_OK &&
        slew_eigen_roots(&bc, 2, beta) == SLEW_OK &&
        slew_system_derive(&s0, &d) == SLEW_OK) {
        double complex target = I * beta[1] * beta[1] / d.tau0, best = INFINITY;
        for (size_t b = 0; b < rs->npoles; b++) {
            double dd = cabs(pc(&rs->poles[b]) - target);
            if (dd < creal(best)) {
                best = dd;
                l->flex_branch = b;
            }
        }
    }
    size_t kb = 0;
    for (size_t v = 0; v < l->nvalues; v++)
        if (rs->poles[v * rs->npoles + l->flex_branch].zeta >
            rs->poles[kb * rs->npoles + l->flex_branch].zeta)
            kb = v;
    l->best_value = l->values[kb];
    l->best_zeta = rs->poles[kb * rs->npoles + l->flex_branch].zeta;
    /* golden-section refinement between the neighbours of the best value */
    if (kb > 0 && kb + 1 < l->nvalues) {
        double a = l->values[kb - 1], c = l->values[kb + 1];
        double complex z = pc(&rs->poles[kb * rs->npoles + l->flex_branch]), w;
        const double g = 0.6180339887498949;
        for (int it = 0; it < 40 && c - a > 1e-10 * fabs(c); it++) {
            double x1 = c - g * (c - a), x2 = a + g * (c - a);
            double z1 = zeta_near(sys, prm, x1, choices[ref], modes, z, &w);
            double z2 = zeta_near(sys, prm, x2, choices[ref], modes, z, &w);
            if (z1 > z2)
                c = x2;
            else
                a = x1;
        }
        double xm = 0.5 * (a + c);
        double zm = zeta_near(sys, prm, xm, choices[ref], modes, z, &w);
        if (zm > l->best_zeta) {
            l->best_value = xm;
            l->best_zeta = zm;
        }
    }
    /* Instability: the first and last values with a pole in Re > 0. */
    int was = 0;
    for (size_t v = 0; v < l->nvalues; v++) {
        double m = -INFINITY;
        for (size_t b = 0; b < rs->npoles; b++)
            m = fmax(m, rs->poles[v * rs->npoles + b].re);
        int un = m > 0;
        if (un && !l->unstable) {
            l->unstable = 1;
            l->unstable_from = v == 0 ? l->values[0]
                                      : crossing(sys, prm, l->values[v - 1],
                                                 l->values[v], 0, choices[ref],
                                                 modes);
        }
        if (un)
            l->unstable_to = l->values[v];
        else if (was)
            l->unstable_to = crossing(sys, prm, l->values[v - 1], l->values[v],
                                      1, choices[ref], modes);
        was = un;
    }
    *out = l;
    return SLEW_OK;
}
