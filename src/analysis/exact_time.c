/* The exact distributed time response (docs/physics.md §20): the closed
 * loop's transfer functions H_o(s) as a sum over their poles plus a
 * quasi-static tail,
 *
 *   H(s) = sum_{j<=q} c_j s^j + sum_k R_k s^(q+1) / (p_k^(q+1) (s - p_k))
 *          + (the omitted poles' part, of order s^(q+1) / p^(q+1)),
 *
 * c_j the Taylor coefficients of H at s = 0 and R_k the residues, both by
 * the trapezoidal rule on small circles (exponentially accurate for an
 * analytic integrand). In time, for a profile u whose derivatives up to
 * u^(q) are continuous (apart from jumps of u^(q) itself),
 *
 *   y(t) = sum_j c_j u^(j)(t) + sum_k R_k / p_k^(q+1) G_k(t),
 *   G_k(t) = int_0^t e^(p_k (t - tau)) d u^(q)(tau),
 *
 * and G_k is summed in closed form over the jumps and the smooth pieces
 * of u^(q+1) (polynomials and e^(+-i w tau)) with phi functions
 * phi_n(z) = sum_m z^m / (m + n)!, which stay accurate as p h -> 0. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"
#include "numcheck.h"
#include "exact_rig.h"

#define TWO_PI 6.283185307179586476925286766559
#define RESIDUE_POINTS 32 /* error (radius / distance)^32 = 0.3^32 */
#define TAYLOR_POINTS 64  /* error 0.5^64 */
#define MAX_ORDER 3
#define MAX_PHI 6

/* ---------------------------------------------------------------------- */
/* The profile as a measure: d u^(q) = jumps + smooth pieces u^(q+1) dt    */

typedef struct {
    double ta, tb;          /* piece [ta, tb] (tb may be INFINITY) */
    double c[MAX_PHI - 1];  /* u^(q+1)(tau) = sum c_n (tau - ta)^n / n! */
    int nc;
    double w;               /* + A e^{i w (tau - ta)} + B e^{-i w (...)} */
    double complex A, B;
} piece;

typedef struct {
    int order;      /* q */
    int njumps, npieces;
    double jt[2], jv[2]; /* jumps of u^(q) at jt of jv */
    piece pc[1];
    double tv_smooth;    /* total variation of u^(q) over one profile,
                            jumps included (sine: per period) */
} measure;

/* The measure of u^(q) for a base profile, q the profile's tail order. */
static void profile_measure(const slew_profile *p, measure *m)
{
    const double a = p->angle, T = p->duration, w = TWO_PI / T;
    memset(m, 0, sizeof *m);
    switch (p->kind) {
    case SLEW_PROFILE_STEP:
    case SLEW_PROFILE_FREE: /* from equilibrium at a: u drops to 0 */
        m->order = 0;
        m->njumps = 1;
        m->jv[0] = p->kind == SLEW_PROFILE_STEP ? a : -a;
        m->tv_smooth = fabs(a);
        break;
    case SLEW_PROFILE_RAMP: /* u' jumps to a/T at 0 and back at T */
        m->order = 1;
        m->njumps = 2;
        m->jv[0] = a / T;
        m->jt[1] = T;
        m->jv[1] = -a / T;
        m->tv_smooth = 2 * fabs(a) / T;
        break;
    case SLEW_PROFILE_SINE: /* u'' = -a w^2 sin(w t) for all t; u' jumps */
        m->order = 1;
        m->njumps = 1;
        m->jv[0] = a * w;
        m->npieces = 1;
        m->pc[0] = (piece){0, INFINITY, {0}, 0, w, I * a * w * w / 2,
                           -I * a * w * w / 2};
        m->tv_smooth = 4 * fabs(a) * w; /* per period */
        break;
    case SLEW_PROFILE_CYCLOIDAL: /* u''' = a w^2 / T cos(w t) on [0, T] */
        m->order = 3;
        m->njumps = 2;
        m->jv[0] = a * w * w / T;
        m->jt[1] = T;
        m->jv[1] = -a * w * w / T;
        m->npieces = 1;
        m->pc[0] = (piece){0, T, {0}, 0, w, I * a * w * w * w / (2 * T),
                           -I * a * w * w * w / (2 * T)};
        m->tv_smooth = 6 * fabs(a) * w * w / T;
        break;
    case SLEW_PROFILE_QUINTIC: { /* u''' = 60 a / T^3 (1 - 6 tau + 6 tau^2) */
        const double T3 = T * T * T;
        m->order = 3;
        m->njumps = 2;
        m->jv[0] = 60 * a / T3;
        m->jt[1] = T;
        m->jv[1] = -60 * a / T3;
        m->npieces = 1;
        m->pc[0] = (piece){0, T, {-360 * a / (T3 * T), 720 * a / (T3 * T * T)},
                           2, 0, 0, 0};
        m->tv_smooth = 300 * fabs(a) / T3;
        break;
    }
    default:
        break;
    }
}

/* Total variation of u^(q) over [0, tend] (the factor of the bound). */
static double measure_tv(const slew_profile *p, const measure *m, double tend)
{
    if (p->kind != SLEW_PROFILE_SINE)
        return m->tv_smooth;
    /* the jump a w at 0, then a w cos over tend / T periods */
    return fabs(m->jv[0]) + m->tv_smooth * (floor(tend / p->duration) + 1);
}

/* phi_n(z) for n = 1..nmax into f[n] (f[0] = e^z): the series near 0,
 * else the recurrence phi_(n+1) = (phi_n - 1/n!) / z, stable for |z| >= 2
 * and n <= 6 (each step divides by |z| what it subtracts). */
static void phi_all(double complex z, int nmax, double complex *f)
{
    if (cabs(z) < 2) {
        for (int n = 0; n <= nmax; n++) {
            double complex term = 1, sum = 0;
            for (int k = 1; k <= n; k++)
                term /= k;
            for (int k = 0; k < 30; k++) {
                sum += term;
                term *= z / (k + n + 1);
            }
            f[n] = sum;
        }
        return;
    }
    f[0] = cexp(z);
    double inv_fact = 1;
    for (int n = 0; n < nmax; n++) {
        f[n + 1] = (f[n] - inv_fact) / z;
        inv_fact /= n + 1;
    }
}

/* int_0^h e^{p (h - s)} f(s) ds for the piece's f (s from ta). */
static double complex piece_integral(const piece *pc, double complex p,
                                     double h)
{
    double complex sum = 0;
    if (pc->nc > 0) {
        double complex f[MAX_PHI + 1];
        phi_all(p * h, pc->nc, f);
        double hp = h;
        for (int n = 0; n < pc->nc; n++) {
            sum += pc->c[n] * hp * f[n + 1];
            hp *= h;
        }
    }
    if (pc->A != 0 || pc->B != 0) {
        double complex f1[2], f2[2];
        double ph = fmod(pc->w * h, TWO_PI);
        phi_all((p - I * pc->w) * h, 1, f1);
        phi_all((p + I * pc->w) * h, 1, f2);
        sum += h * (pc->A * cexp(I * ph) * f1[1] + pc->B * cexp(-I * ph) * f2[1]);
    }
    return sum;
}

/* G(t) = int_0^t e^{p (t - tau)} d u^(q)(tau) of one copy of the profile
 * (t relative to its start; jumps at t itself included). */
static double complex measure_response(const measure *m, double complex p,
                                       double t)
{
    double complex g = 0;
    for (int j = 0; j < m->njumps; j++)
        if (t >= m->jt[j])
            g += m->jv[j] * cexp(p * (t - m->jt[j]));
    for (int k = 0; k < m->npieces; k++) {
        const piece *pc = &m->pc[k];
        if (!(t > pc->ta))
            continue;
        double end = fmin(t, pc->tb);
        double complex v = piece_integral(pc, p, end - pc->ta);
        if (t > end)
            v *= cexp(p * (t - end));
        g += v;
    }
    return g;
}

/* ---------------------------------------------------------------------- */
/* Residues and Taylor coefficients                                        */

/* Trapezoidal rule on the circle |s - c| = r (npts points) for every
 * output o: residue != 0: the residue (1/2 pi i) int H ds into out[o];
 * else the Taylor coefficients (1/2 pi i) int H (s - c)^-(j+1) ds,
 * j = 0..jmax, into out[j * SLEW_OUT_COUNT + o]. */
static slew_status circle_moments(const slew_system *sys, double complex c,
                                  double r, int npts, int jmax, int residue,
                                  double complex *out)
{
    int nj = residue ? 1 : jmax + 1;
    for (int k = 0; k < nj * SLEW_OUT_COUNT; k++)
        out[k] = 0;
    for (int l = 0; l < npts; l++) {
        double th = TWO_PI * (l + 0.5) / npts;
        double complex e = cexp(I * th), H[SLEW_OUT_COUNT];
        slew_status st = slew_rig_response_at_(sys, c + r * e, H);
        if (st != SLEW_OK)
            return st;
        if (residue) {
            /* (1/2 pi i) int H ds, ds = i r e dth */
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                out[o] += H[o] * r * e / npts;
            continue;
        }
        double complex w = 1.0 / npts;
        for (int j = 0; j <= jmax; j++) {
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                out[j * SLEW_OUT_COUNT + o] += H[o] * w;
            w /= r * e;
        }
    }
    return SLEW_OK;
}

/* ---------------------------------------------------------------------- */
/* The response                                                            */

typedef struct {
    double complex p;
    double weight;                    /* 2 for a pair, 1 for a real pole */
    double complex rho[SLEW_OUT_COUNT]; /* R / p^(q+1) */
} pole_term;

slew_status slew_exact_time_poles_(const slew_system *sys, size_t n,
                                   slew_pole **out, size_t *nout)
{
    size_t want = n ? n : SLEW_EXACT_TIME_MAX_POLES;
    size_t cap = want > SLEW_EXACT_TIME_MAX_POLES ? want
                                                  : SLEW_EXACT_TIME_MAX_POLES;
    slew_pole *p = malloc(cap * sizeof *p);
    if (!p)
        return SLEW_ERR_NOMEM;
    slew_status st = slew_exact_poles(sys, want, p, NULL);
    *nout = want;
    if (st == SLEW_ERR_RANGE && sys->kelvin_voigt > 0) {
        /* the count stops at |s| = 0.5 / T: every pole inside */
        st = slew_exact_poles_below(sys, 0.49 / sys->kelvin_voigt, p, cap,
                                    nout, NULL);
        if (*nout > want)
            *nout = want;
        if (st == SLEW_OK && *nout == 0)
            st = SLEW_ERR_RANGE;
    }
    if (st != SLEW_OK) {
        free(p);
        return st;
    }
    *out = p;
    return SLEW_OK;
}

/* Residues of poles [from, to) of pl into terms. */
static slew_status residues(const slew_system *sys, const slew_pole *pl,
                            size_t np, size_t from, size_t to, int q,
                            pole_term *terms, slew_detail *detail)
{
    const double kv = sys->kelvin_voigt;
    for (size_t k = from; k < to; k++) {
        double complex p = CMPLX(pl[k].re, pl[k].im);
        double d = pl[k].im > 0 ? 2 * pl[k].im : INFINITY;
        for (size_t j = 0; j < np; j++) {
            if (j == k)
                continue;
            double complex pj = CMPLX(pl[j].re, pl[j].im);
            d = fmin(d, fmin(cabs(p - pj), cabs(p - conj(pj))));
        }
        if (k + 1 == np && k > 0) /* the next, uncomputed, pole */
            d = fmin(d, pl[k].wn - pl[k - 1].wn);
        if (kv > 0)
            d = fmin(d, cabs(p + 1.0 / kv));
        if (!(d > 1e-7 * pl[k].wn))
            return slew_detail_set_(detail, SLEW_ERR_ILLCOND, "exact poles "
                                    "%g%+gi rad/s and a neighbour nearly "
                                    "coincide (a double pole): the modal "
                                    "form does not apply", pl[k].re,
                                    pl[k].im);
        double complex R[SLEW_OUT_COUNT];
        slew_status st = circle_moments(sys, p, 0.3 * d, RESIDUE_POINTS, 0, 1,
                                        R);
        if (st != SLEW_OK)
            return slew_exact_fail_(sys, st, detail, "the exact residues");
        pole_term *tk = &terms[k];
        tk->p = p;
        tk->weight = pl[k].im > 0 ? 2 : 1;
        double complex pq = cpow(p, q + 1);
        for (int o = 0; o < SLEW_OUT_COUNT; o++)
            tk->rho[o] = (pl[k].im > 0 ? R[o] : creal(R[o])) / pq;
    }
    return SLEW_OK;
}

/* The tail error of the first n terms per output (see slew_exact_tail),
 * plus a rounding allowance of ROUNDING times the sizes summed (the
 * static part |c_0 a| and the terms' TV sum |R_k / p_k^(q+1)|): the
 * residues and H itself are good to about 1e-14 relative. */
#define ROUNDING 1e-13

static void tail_error(const pole_term *terms, size_t n, double tv,
                       double tend, const double complex *c0, double angle,
                       slew_exact_tail *tail)
{
    tail->poles = n;
    tail->estimated = 1;
    double grow = 0;
    for (size_t k = n / 2; k < n; k++)
        grow = fmax(grow, creal(terms[k].p));
    grow = exp(grow * tend);
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        double b1 = 0, b2 = 0;
        for (size_t k = n / 4; k < n / 2; k++)
            b1 += terms[k].weight * cabs(terms[k].rho[o]);
        for (size_t k = n / 2; k < n; k++)
            b2 += terms[k].weight * cabs(terms[k].rho[o]);
        double rest;
        if (b2 == 0) {
            rest = 0;
        } else if (n >= 8 && b2 < 0.9 * b1) {
            double r = b2 / b1;
            rest = b2 * r / (1 - r);
        } else {
            rest = b2; /* no decay seen: not a bound */
            tail->estimated = 0;
        }
        double sum = 0;
        for (size_t k = 0; k < n; k++)
            sum += terms[k].weight * cabs(terms[k].rho[o]);
        tail->error[o] = tv * rest * grow +
                         ROUNDING * (tv * sum + cabs(c0[o]) * fabs(angle));
        if (!isfinite(tail->error[o]))
            tail->error[o] = DBL_MAX;
    }
}

static int tail_within(const slew_system *sys, const slew_profile *p,
                       const slew_exact_tail *tail)
{
    double a = fabs(p->angle) * SLEW_EXACT_TIME_TOL;
    return tail->estimated && tail->error[SLEW_OUT_HUB_ANGLE] <= a &&
           tail->error[SLEW_OUT_TIP_ANGLE] <= a &&
           tail->error[SLEW_OUT_TIP_DEFLECTION] <= a * sys->length;
}

/* The shaper's impulses (one at 0 of amplitude 1 without a shaper). */
static void copies_of(const slew_shaper *sh, size_t *nc, const double **ct,
                      const double **ca)
{
    static const double zero = 0, one = 1;
    *nc = sh ? sh->n : 1;
    *ct = sh ? sh->t : &zero;
    *ca = sh ? sh->a : &one;
}

slew_status slew_exact_time_(const slew_system *sys, const slew_profile *prof,
                             const slew_shaper *sh, size_t npoles,
                             const double *t, size_t n, double tend,
                             double *u, double *y, slew_exact_tail *tail,
                             slew_detail *detail)
{
    size_t nc;
    const double *ct, *ca;
    copies_of(sh, &nc, &ct, &ca);
    if (sys->Kp == 0)
        return slew_detail_set_(detail, SLEW_ERR_UNSUPPORTED, "the exact "
                                "time response needs position feedback "
                                "(Kp > 0): without it theta_ref does not act");
    measure m;
    profile_measure(prof, &m);
    const int q = m.order;
    slew_pole *pl = NULL;
    size_t np = 0;
    slew_status st = slew_exact_time_poles_(sys, npoles, &pl, &np);
    if (st != SLEW_OK)
        return slew_exact_fail_(sys, st, detail, "the exact poles");
    double complex *ring = NULL;
    pole_term *terms = calloc(np, sizeof *terms);
    if (!terms) {
        free(pl);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    /* Taylor coefficients at 0 on a circle inside the first pole (and the
     * Kelvin-Voigt accumulation point) */
    double rad = 0.5 * pl[0].wn;
    if (sys->kelvin_voigt > 0)
        rad = fmin(rad, 0.5 / sys->kelvin_voigt);
    double complex cj[(MAX_ORDER + 1) * SLEW_OUT_COUNT];
    st = circle_moments(sys, 0, rad, TAYLOR_POINTS, q, 0, cj);
    if (st != SLEW_OK) {
        slew_exact_fail_(sys, st, detail, "the exact static response");
        goto done;
    }
    double asum = 0;
    for (size_t i = 0; i < nc; i++)
        asum += fabs(ca[i]);
    const double tv = asum * measure_tv(prof, &m, tend);
    size_t used = npoles ? np : (np < 16 ? np : 16), done_res = 0;
    for (;;) {
        st = residues(sys, pl, np, done_res, used, q, terms, detail);
        if (st != SLEW_OK)
            goto done;
        done_res = used;
        tail_error(terms, used, tv, tend, cj, prof->angle, tail);
        if (npoles || used == np || tail_within(sys, prof, tail))
            break;
        used = used * 2 < np ? used * 2 : np;
    }
    tail->order = q;
    /* From t_rest on (the last copy's end; never for a sine) each pole's
     * G is its value there times e^{p (t - t_rest)}: one exponential per
     * sample instead of one integral per copy. */
    const double t_rest = prof->kind == SLEW_PROFILE_SINE ? INFINITY
                          : ct[nc - 1] + (m.npieces || m.njumps > 1
                                              ? prof->duration
                                              : 0);
    ring = malloc(used * sizeof *ring);
    if (!ring) {
        st = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < used; i++) {
        ring[i] = 0;
        for (size_t c = 0; isfinite(t_rest) && c < nc; c++)
            ring[i] += ca[c] * measure_response(&m, terms[i].p, t_rest - ct[c]);
    }
    for (size_t k = 0; k < n; k++) {
        double d[4] = {0, 0, 0, 0};
        for (size_t c = 0; c < nc; c++) {
            double dc[4];
            slew_profile_eval(prof, t[k] - ct[c], +1, dc);
            for (int j = 0; j < 4; j++)
                d[j] += ca[c] * dc[j];
        }
        u[k] = d[0];
        double *yk = y + k * SLEW_OUT_COUNT;
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            double v = 0;
            for (int j = 0; j <= q; j++)
                v += creal(cj[j * SLEW_OUT_COUNT + o]) * d[j];
            yk[o] = v;
        }
        for (size_t i = 0; i < used; i++) {
            double complex g = 0;
            if (t[k] >= t_rest) {
                /* every copy over: the pole rings freely from t_rest */
                g = ring[i] * cexp(terms[i].p * (t[k] - t_rest));
            } else {
                for (size_t c = 0; c < nc; c++)
                    g += ca[c] *
                         measure_response(&m, terms[i].p, t[k] - ct[c]);
            }
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                yk[o] += terms[i].weight * creal(terms[i].rho[o] * g);
        }
        for (int o = 0; o < SLEW_OUT_COUNT; o++)
            if (!isfinite(yk[o])) {
                st = slew_detail_set_(detail, SLEW_ERR_RANGE, "the exact "
                                      "response overflows at t = %g s",
                                      t[k]);
                goto done;
            }
    }
done:
    free(ring);
    free(terms);
    free(pl);
    return st;
}
