/* The exact closed loop of a rig (docs/physics.md §15): the beam with a
 * tip payload and Kelvin-Voigt damping, a hub behind an optional
 * compliant shaft, a motor with armature inductance, gains of either sign.
 *
 * Beam.  Nondimensional (x/L, s tau0, moments per EI/L), the total
 * displacement w solves w'''' = lambda w with lambda = -s^2 / (1 + T s).
 * With w(0) = 0 and the two payload rows at the tip,
 *   shear:  (1 + T s) w'''(1) - MU s^2 (w(1) + C w'(1)) = 0,
 *   moment: (1 + T s) w''(1) + IOTA s^2 w'(1) + MU C s^2 (w(1) + C w'(1)) = 0,
 * the solutions form a line a (the vector of the three rows' cofactors in
 * a basis of four solutions); every linear quantity l of the beam is then
 * det[w(0); shear; moment; l] = l . a. The canonical basis is Krylov's,
 * K_k^(k-1)(0) = 1, entire in lambda: its determinants W_l are analytic
 * in s (away from s = -1/T) and serve as the characteristic function's
 * parts. For |lambda| <= 16 they are summed as power series in lambda;
 * above, the four bounded exponentials e^{+-i beta x}, e^{+-i beta (1-x)},
 * e^{-beta x}, e^{-beta (1-x)} (beta a fourth root of lambda with
 * Re beta >= |Im beta|) are used, with the rows scaled, and the factor
 * to the Krylov determinant kept as a logarithm:
 *   det_K = det_exp * (+-i) e^{(1 -+ i) beta} / (16 beta^6).
 *
 * Hub.  The motor side is rational in s: with d_m = 1 + eps s (eps = La /
 * (Ra tau0)) and n_m = kappa + b_e s + (j_m s^2 + b_m s) d_m, the servo's
 * impedance is n_m / d_m and its reference gain kappa / d_m. The hub
 * condition, multiplied by its denominator den,
 *   den (1 + T s) w''(0) - num w'(0) = -g theta_ref,
 * has num = n_m + j_h s^2 d_m, den = d_m, g = kappa without a shaft, and
 * num = k n_m + j_h s^2 den, den = k d_m + n_m, g = k kappa with a shaft of
 * stiffness k. So the characteristic function
 *   F(s) = num W_{w'(0)} - den (1 + T s) W_{w''(0)}
 * has no poles: its zeros are the closed-loop poles, electrical and
 * motor-side ones included, and the argument principle counts them with
 * no correction. Responses: w = (g / F) (basis . a).
 *
 * Roots.  Newton on log F (central differences; F itself may overflow)
 * from the rigid/servo pair, the motor-side and electrical poles of a
 * lumped model, every beam family, and sign changes along both real
 * half-axes; if the count disagrees, from a polar grid over the upper half
 * plane. The count is the argument principle on |s| = R between the n-th
 * and the next root. With Kelvin-Voigt damping real roots accumulate at
 * s = -1/T: the circle must stay inside |s| < 1/(2T). */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "exact_rig.h"
#include "numcheck.h"

typedef struct {
    double kappa, be, bm, jm, jh, k, eps, T, mu, iota, C, xg;
    int shaft;
    int conservative; /* no damping at all: roots on the imaginary axis */
} rig;

/* The beam's quantities at one s, all multiplied by the same unknown
 * factor exp(-lconv) of the Krylov determinants (ratios are exact). */
typedef struct {
    double complex slope0; /* w'(0) */
    double complex curv0;  /* w''(0) */
    double complex tip;    /* w(1) */
    double complex tipslope; /* w'(1) */
    double complex tipdef; /* w(1) - w'(0), without cancellation */
    double complex curvg;  /* w''(x_g) */
    double complex lconv;  /* log of the factor to the Krylov determinants */
} beam_vals;

#define SERIES_LAMBDA 16.0
#define SERIES_TERMS 14

/* S_m(x) = sum_n lambda^n x^(4n+m) / (4n+m)!, m = 0..3, into S[m]; *s1m
 * receives S_1(x) - x (its n = 0 term removed). */
static void krylov_sums(double complex lam, double x, double complex S[4],
                        double complex *s1m)
{
    double x2 = x * x, x4 = x2 * x2;
    for (int m = 0; m < 4; m++) {
        /* term_n = lambda^n x^(4n+m) / (4n+m)! */
        double complex t = 1.0;
        for (int q = 1; q <= m; q++)
            t *= x / q;
        double complex sum = t, rest = 0;
        for (int n = 1; n < SERIES_TERMS; n++) {
            int f = 4 * n + m;
            t *= lam * x4 / ((double)(f - 3) * (f - 2) * (f - 1) * f);
            sum += t;
            rest += t;
        }
        S[m] = sum;
        if (m == 1)
            *s1m = rest;
    }
}

/* K_k^(d)(x) from S: K_k = S_{k-1}, K_k' = K_{k-1}, K_1' = lambda K_4. */
static double complex kry(const double complex S[4], double complex lam,
                          int k, int d)
{
    int m = k - 1 - d;
    return m >= 0 ? S[m] : lam * S[m + 4];
}

/* The two tip rows on basis functions with values v[d][j] = f_j^(d)(1). */
static void tip_rows(const rig *r, double complex s, double complex v[4][4],
                     double complex shear[4], double complex moment[4])
{
    double complex kv = 1.0 + r->T * s, s2 = s * s;
    for (int j = 0; j < 4; j++) {
        double complex pay = v[0][j] + r->C * v[1][j];
        shear[j] = kv * v[3][j] - r->mu * s2 * pay;
        moment[j] = kv * v[2][j] + r->iota * s2 * v[1][j] +
                    r->mu * r->C * s2 * pay;
    }
}

static double complex det3(const double complex a[3], const double complex b[3],
                           const double complex c[3])
{
    return a[0] * (b[1] * c[2] - b[2] * c[1]) -
           a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/* Cofactors a_j of det[r1; r2; r3; l] along its last row. */
static void cofactors(const double complex r1[4], const double complex r2[4],
                      const double complex r3[4], double complex a[4])
{
    for (int j = 0; j < 4; j++) {
        double complex x[3], y[3], z[3];
        for (int c = 0, q = 0; c < 4; c++) {
            if (c == j)
                continue;
            x[q] = r1[c];
            y[q] = r2[c];
            z[q] = r3[c];
            q++;
        }
        /* (-1)^(4 + j) with j from 1 */
        a[j] = ((j % 2) ? 1.0 : -1.0) * det3(x, y, z);
    }
}

static double complex dot4(const double complex *l, const double complex *a)
{
    return l[0] * a[0] + l[1] * a[1] + l[2] * a[2] + l[3] * a[3];
}

static void row_scale(double complex r[4], double *logsc)
{
    double m = 0;
    for (int j = 0; j < 4; j++)
        m = fmax(m, cabs(r[j]));
    if (!(m > 0) || !isfinite(m)) {
        *logsc = 0;
        return;
    }
    for (int j = 0; j < 4; j++)
        r[j] /= m;
    *logsc = log(m);
}

static void beam_series(const rig *r, double complex s, double complex lam,
                        beam_vals *b)
{
    double complex S1[4], Sg[4], s1m, sgm;
    krylov_sums(lam, 1.0, S1, &s1m);
    krylov_sums(lam, r->xg, Sg, &sgm);
    double complex v[4][4];
    for (int d = 0; d < 4; d++)
        for (int k = 1; k <= 4; k++)
            v[d][k - 1] = kry(S1, lam, k, d);
    double complex sh[4], mo[4];
    tip_rows(r, s, v, sh, mo);
    /* w(0) = e1: a = (0, sh x mo) over columns 2..4 */
    double complex a[4] = {0, sh[2] * mo[3] - sh[3] * mo[2],
                           sh[3] * mo[1] - sh[1] * mo[3],
                           sh[1] * mo[2] - sh[2] * mo[1]};
    b->slope0 = a[1];
    b->curv0 = a[2];
    b->tip = dot4(v[0], a);
    b->tipslope = dot4(v[1], a);
    b->tipdef = a[1] * s1m + a[2] * v[0][2] + a[3] * v[0][3];
    b->curvg = 0;
    for (int k = 1; k <= 4; k++)
        b->curvg += a[k - 1] * kry(Sg, lam, k, 2);
    b->lconv = 0;
}

static void beam_exp(const rig *r, double complex s, double complex lam,
                     beam_vals *b)
{
    /* a fourth root in the sector Re beta >= |Im beta| */
    double complex beta = cpow(lam, 0.25);
    for (int q = 0; q < 4 && !(creal(beta) >= fabs(cimag(beta))); q++)
        beta *= I;
    double sg = cimag(beta) >= 0 ? 1.0 : -1.0;
    double complex ib = I * sg * beta;
    double complex p[4] = {ib, -ib, -beta, beta}; /* f_j' = p_j f_j */
    double complex e2 = cexp(ib), e4 = cexp(-beta);
    double complex at0[4] = {1, e2, 1, e4}, at1[4] = {e2, 1, e4, 1};
    double complex v[4][4], v0[4][4];
    for (int j = 0; j < 4; j++) {
        double complex pw = 1;
        for (int d = 0; d < 4; d++) {
            v[d][j] = pw * at1[j];
            v0[d][j] = pw * at0[j];
            pw *= p[j];
        }
    }
    double complex sh[4], mo[4], r1[4];
    tip_rows(r, s, v, sh, mo);
    memcpy(r1, v0[0], sizeof r1);
    double ls2, ls3;
    row_scale(sh, &ls2);
    row_scale(mo, &ls3);
    double complex a[4];
    cofactors(r1, sh, mo, a);
    b->slope0 = dot4(v0[1], a);
    b->curv0 = dot4(v0[2], a);
    b->tip = dot4(v[0], a);
    b->tipslope = dot4(v[1], a);
    b->tipdef = b->tip - b->slope0; /* |beta| > 2: no small difference */
    double xg = r->xg;
    double complex atg[4] = {cexp(ib * xg), cexp(ib * (1 - xg)),
                             cexp(-beta * xg), cexp(-beta * (1 - xg))};
    b->curvg = 0;
    for (int j = 0; j < 4; j++)
        b->curvg += p[j] * p[j] * atg[j] * a[j];
    b->lconv = ls2 + ls3 + (1.0 - I * sg) * beta + clog(I * sg) - log(16.0) -
               6.0 * clog(beta);
}

static void beam_eval(const rig *r, double complex s, beam_vals *b)
{
    double complex lam = -s * s / (1.0 + r->T * s);
    if (cabs(lam) <= SERIES_LAMBDA)
        beam_series(r, s, lam, b);
    else
        beam_exp(r, s, lam, b);
}

/* The hub's polynomials at s. */
typedef struct {
    double complex dm, nmk, num, den, g, numg; /* numg = num - g */
} hub_poly;

static void hub_eval(const rig *r, double complex s, hub_poly *h)
{
    h->dm = 1.0 + r->eps * s;
    h->nmk = r->be * s + (r->jm * s * s + r->bm * s) * h->dm;
    double complex nm = r->kappa + h->nmk;
    if (!r->shaft) {
        h->den = h->dm;
        h->num = nm + r->jh * s * s * h->dm;
        h->g = r->kappa;
        h->numg = h->nmk + r->jh * s * s * h->dm;
    } else {
        h->den = r->k * h->dm + nm;
        h->num = r->k * nm + r->jh * s * s * h->den;
        h->g = r->k * r->kappa;
        h->numg = r->k * h->nmk + r->jh * s * s * h->den;
    }
}

/* F(s) = f * exp(*lconv) (canonical), f of moderate size. */
static double complex charfn(const rig *r, double complex s,
                             double complex *lconv)
{
    beam_vals b;
    hub_poly h;
    beam_eval(r, s, &b);
    hub_eval(r, s, &h);
    *lconv = b.lconv;
    return h.num * b.slope0 - h.den * (1.0 + r->T * s) * b.curv0;
}

/* log F(s); its imaginary part is known modulo 2 pi only. */
static double complex log_charfn(const rig *r, double complex s)
{
    double complex lc;
    double complex f = charfn(r, s, &lc);
    return clog(f) + lc;
}

static int rig_from_system(const slew_system *sys, const slew_derived *d,
                           rig *r)
{
    double unit_b = sys->EI * d->tau0 / sys->length; /* N m s/rad */
    double rl3 = sys->rho * sys->length * sys->length * sys->length;
    r->kappa = d->ratio;
    r->be = d->b_electrical / unit_b;
    r->bm = (d->b_v - d->b_electrical) / unit_b;
    r->shaft = sys->shaft_stiffness > 0;
    r->jm = d->J_motor / rl3;
    r->jh = sys->hub_inertia / rl3;
    if (!r->shaft) {
        r->jh += r->jm; /* one hub: motor and hub inertia together */
        r->jm = 0;
    }
    r->k = d->shaft_nd;
    r->eps = d->inductance_nd;
    r->T = d->kelvin_voigt_nd;
    r->mu = d->tip_mass_nd;
    r->iota = d->tip_inertia_nd;
    r->C = d->tip_offset_nd;
    r->xg = sys->gauge_at / sys->length;
    r->conservative = r->be == 0 && r->bm == 0 && r->T == 0 && r->eps == 0;
    double v[] = {r->kappa, r->be, r->bm, r->jm, r->jh, r->k, r->eps, r->T,
                  r->mu, r->iota, r->C, r->xg};
    return slew_all_finite_(v, sizeof v / sizeof v[0]);
}

int slew_rig_needed_(const slew_system *sys, const slew_derived *d)
{
    unsigned f = slew_system_features(sys) &
                 (SLEW_FEATURE_PAYLOAD | SLEW_FEATURE_SHAFT |
                  SLEW_FEATURE_KELVIN_VOIGT | SLEW_FEATURE_INDUCTANCE);
    return f != 0 || d->b_v < 0 || d->b_electrical < 0;
}

/* ---------------------------------------------------------------------- */
/* Roots                                                                   */

/* F'(s) / F(s) by a forward difference (relative error ~1e-8: Newton
 * then still gains eight digits a step), the two values of F taken
 * relative to the same factor so that nothing wraps or overflows, also
 * right next to a root. *f0 receives F(s) / exp(lconv(s)). */
static double complex dlog(const rig *r, double complex s, double complex *f0)
{
    double h = 1e-8 * (cabs(s) + 1e-3);
    double complex l0, lp;
    *f0 = charfn(r, s, &l0);
    double complex fp = charfn(r, s + h, &lp);
    return (fp * cexp(lp - l0) - *f0) / (h * *f0);
}

/* Newton on log F from s0; the root into *s, 1 on convergence. */
static int newton(const rig *r, double complex s0, double complex *s)
{
    double complex z = s0;
    double prev = INFINITY;
    for (int it = 0; it < 80; it++) {
        double complex f0;
        double complex dl = dlog(r, z, &f0);
        if (f0 == 0) {
            *s = z; /* F == 0 exactly */
            return 1;
        }
        if (!(cabs(dl) > 0) || !isfinite(creal(dl)) || !isfinite(cimag(dl)))
            return 0;
        double complex step = 1.0 / dl;
        double lim = 0.3 * cabs(z) + 0.5;
        if (cabs(step) > lim)
            step *= lim / cabs(step);
        z -= step;
        if (!isfinite(creal(z)) || !isfinite(cimag(z)))
            return 0;
        double as = cabs(step);
        if (as <= 1e-14 * (cabs(z) + 1e-12) ||
            (as <= 1e-10 * cabs(z) && as >= 0.5 * prev)) {
            *s = z;
            return 1;
        }
        prev = as;
    }
    return 0;
}

typedef struct {
    double complex *r;
    size_t n, cap;
    int overflow;
    int conservative;
} rootset;

static void add_root(rootset *rs, double complex s)
{
    if (cimag(s) < 0)
        s = conj(s);
    if (rs->conservative && fabs(creal(s)) <= 1e-9 * cabs(s))
        s = I * cimag(s);
    if (fabs(cimag(s)) <= 1e-10 * cabs(s))
        s = creal(s);
    if (rs->n == rs->cap) {
        rs->overflow = 1;
        return;
    }
    rs->r[rs->n++] = s;
}

/* Without position feedback s = 0 is a root (listed once, by hand);
 * Newton can also stall just beside it, at 1e-45 say. Such a "root" is
 * dropped when it lies far below the slowest genuine one, the hub's real
 * pole -(b_e + b_m) / (inertia), or below 1e-12 without damping. */
/* The rig turning rigidly about the hub (beam, payload, hub, motor),
 * nondimensional: the inertia of the lumped servo pair. */
static double rigid_inertia(const rig *r)
{
    return 1.0 / 3 + r->jm + r->jh + r->mu * (1 + r->C) * (1 + r->C) +
           r->iota;
}

static int beside_zero(const rig *r, double complex s)
{
    if (r->kappa != 0)
        return 0;
    double slow = (r->be + r->bm) / rigid_inertia(r);
    return cabs(s) < (slow > 0 ? 1e-6 * slow : 1e-12);
}

static void try_start(const rig *r, rootset *rs, double complex s0)
{
    double complex s;
    if (newton(r, s0, &s) && !beside_zero(r, s))
        add_root(rs, s);
}

/* The sign of the (real) F on the real axis at x. */
static int real_sign(const rig *r, double x)
{
    double complex lf = log_charfn(r, x);
    if (!isfinite(creal(lf)))
        return 0;
    return cos(cimag(lf)) >= 0 ? 1 : -1;
}

static double real_bisect(const rig *r, double a, int sa, double c)
{
    for (int it = 0; it < 200 && fabs(c - a) > 2 * DBL_EPSILON * fabs(c); it++) {
        double m = 0.5 * (a + c);
        int sm = real_sign(r, m);
        if (sm == 0)
            return m;
        if (sm == sa)
            a = m;
        else
            c = m;
    }
    return 0.5 * (a + c);
}

/* Sign changes of F on a log grid of each real half-axis up to smax. */
static void real_scan(const rig *r, rootset *rs, double smax)
{
    for (int side = -1; side <= 1; side += 2) {
        double lo = 1e-9, hi = smax;
        size_t np = (size_t)(12.0 * log10(hi / lo)) + 8;
        double a = side * lo;
        int sa = real_sign(r, a);
        for (size_t i = 1; i <= np; i++) {
            double c = side * lo * pow(hi / lo, (double)i / (double)np);
            int sc = real_sign(r, c);
            if (sa != 0 && sc != 0 && sa != sc)
                add_root(rs, real_bisect(r, a, sa, c));
            a = c;
            sa = sc;
        }
    }
}

/* Zeros of F in |s| < R (argument principle on the upper semicircle,
 * doubled by the conjugate symmetry); -1 if the contour is too close to a
 * root to decide. */
static long count_zeros(const rig *r, double R)
{
    double total = 0, t = 0, h = M_PI / 64;
    double complex la = log_charfn(r, R);
    if (!isfinite(creal(la)))
        return -1;
    size_t ns = 0;
    while (t < M_PI) {
        double tb = fmin(t + h, M_PI);
        double complex lb = log_charfn(r, R * cexp(I * tb));
        if (++ns > 2000000 || !isfinite(creal(lb)))
            return -1;
        double d = cimag(lb) - cimag(la);
        d -= 2 * M_PI * floor((d + M_PI) / (2 * M_PI));
        if ((fabs(d) > M_PI / 8 || fabs(creal(lb) - creal(la)) > 1.0) &&
            tb - t > 1e-12) {
            h = 0.5 * (tb - t);
            continue;
        }
        if (fabs(d) > M_PI / 2)
            return -1;
        total += d;
        t = tb;
        la = lb;
        h = fmin(2 * h, M_PI / 64);
    }
    double z = total / M_PI;
    long zi = lround(z);
    if (fabs(z - (double)zi) > 0.1 || zi < 0)
        return -1;
    return zi;
}

static void search(const rig *r, rootset *rs, double smax, int thorough)
{
    double bt = r->be + r->bm;
    if (r->kappa == 0)
        add_root(rs, 0.0);
    /* the lumped pair: (1/3 + j + payload) s^2 + b s + kappa */
    double inert = rigid_inertia(r);
    double complex disc = csqrt((double complex)(bt * bt - 4 * inert * r->kappa));
    double complex q[6] = {(-bt + disc) / (2 * inert), (-bt - disc) / (2 * inert)};
    int nq = 2;
    if (r->shaft && r->jm > 0) /* the motor against the shaft */
        q[nq++] = csqrt(-(double complex)(r->k + r->kappa) / r->jm) -
                  bt / (2 * r->jm);
    if (r->eps > 0)
        q[nq++] = -1.0 / r->eps;
    for (int i = 0; i < nq; i++)
        if (q[i] != 0)
            try_start(r, rs, creal(q[i]) + I * (fabs(cimag(q[i])) +
                                               1e-3 * cabs(q[i])));
    /* every beam family: undamped-like starts beta = (m + f) pi */
    int mmax = (int)(sqrt(smax) / M_PI) + 3;
    for (int m = 0; m <= mmax && !rs->overflow; m++)
        for (int f = 1; f <= 4; f++) {
            double b = (m + 0.25 * f) * M_PI;
            double w = b * b;
            if (r->T > 0) {
                /* the family's Kelvin-Voigt root, of s^2 + T w^2 s + w^2
                 * (heavily damped near the count's limit, where a start
                 * near the imaginary axis misses it), while underdamped */
                double h = 0.5 * r->T * w;
                if (h < 1)
                    try_start(r, rs, w * (-h + I * sqrt(1 - h * h)));
                w = fmin(w, 0.45 / r->T);
            }
            try_start(r, rs, -1e-3 * w + I * w);
        }
    real_scan(r, rs, smax * 1.05 + 10);
    if (!thorough)
        return;
    double rmax = sqrt(smax) + 2;
    for (double rb = 0.25; rb <= rmax && !rs->overflow; rb += M_PI / 16)
        for (int k = 0; k <= 16; k++) {
            /* beta = rb e^{i phi}, phi in (-pi/4, pi/4): s = i beta^2 sweeps
             * the upper half plane */
            double ph = -M_PI / 4 + (k + 0.5) * (M_PI / 2) / 17;
            try_start(r, rs, I * rb * rb * cexp(2 * I * ph));
        }
}

static long mult(const rig *r, double complex s)
{
    if (s == 0)
        return r->be + r->bm == 0 ? 2 : 1;
    return cimag(s) == 0 ? 1 : 2;
}

/* slew_roots_check_'s view of the rig. */
static long count_circle(void *ctx, double R) { return count_zeros(ctx, R); }
static long count_mult(void *ctx, double complex s) { return mult(ctx, s); }

slew_status slew_rig_poles_(const slew_system *sys, size_t n, double wmax,
                            double complex *out, size_t cap, size_t *found,
                            size_t *counted)
{
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    rig r;
    if (!rig_from_system(sys, &d, &r))
        return SLEW_ERR_RANGE;
    *found = 0;
    double bound = n > 0 ? 0 : wmax * d.tau0;
    /* Kelvin-Voigt: the count must stay clear of the accumulation point */
    double rlim = r.T > 0 ? 0.5 / r.T : INFINITY;
    double smax;
    if (n > 0) {
        double bn = (n + 2.5) * M_PI;
        smax = fmin(bn * bn, rlim);
    } else {
        if (bound > rlim)
            return SLEW_ERR_RANGE;
        smax = bound;
    }
    size_t want = 16 * ((size_t)(sqrt(smax) / M_PI) + 8) + 64;
    double complex *buf = NULL;
    st = SLEW_ERR_ROOT_COUNT;
    for (int thorough = 0; thorough < 2; thorough++) {
        size_t room = want + (thorough ? 17 * (size_t)(16 * (sqrt(smax) + 2) / M_PI + 2) : 0);
        free(buf);
        buf = malloc(room * sizeof *buf);
        if (!buf)
            return SLEW_ERR_NOMEM;
        rootset rs = {buf, 0, room, 0, r.conservative};
        search(&r, &rs, smax, thorough);
        if (rs.overflow)
            continue;
        slew_roots_dedupe_(rs.r, &rs.n, 1e-8);
        /* the n-th root beyond the Kelvin-Voigt limit even after the
         * thorough search: the count cannot reach it */
        if (n > 0 && rlim < INFINITY && thorough &&
            (rs.n < n || cabs(rs.r[n - 1]) >= rlim)) {
            st = SLEW_ERR_RANGE;
            break;
        }
        slew_root_check_ chk;
        st = slew_roots_check_(rs.r, rs.n, n, bound, rlim, cap, count_mult,
                               count_circle, &r, &chk);
        if (chk.radius == 0 || st == SLEW_ERR_ROOT_COUNT ||
            st == SLEW_ERR_ILLCOND)
            continue; /* search again, more thoroughly */
        for (size_t i = 0; st == SLEW_OK && i < chk.keep; i++)
            out[i] = rs.r[i] / d.tau0;
        if (st == SLEW_OK && !slew_all_finite_complex_(out, chk.keep))
            st = SLEW_ERR_RANGE;
        if (st == SLEW_OK) {
            *found = chk.keep;
            if (counted)
                *counted = chk.take;
        }
        break;
    }
    free(buf);
    return st;
}

/* ---------------------------------------------------------------------- */
/* Responses                                                               */

slew_status slew_rig_response_(const slew_system *sys, double w,
                               double complex *H)
{
    if (!isfinite(w))
        return SLEW_ERR_ARG;
    return slew_rig_response_at_(sys, I * w, H);
}

slew_status slew_rig_response_at_(const slew_system *sys, double complex ssi,
                                  double complex *H)
{
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    rig r;
    if (!rig_from_system(sys, &d, &r) || !isfinite(creal(ssi)) ||
        !isfinite(cimag(ssi)))
        return SLEW_ERR_ARG;
    double complex s = ssi * d.tau0;
    beam_vals b;
    hub_poly h;
    beam_eval(&r, s, &b);
    hub_eval(&r, s, &h);
    double complex kvs = 1.0 + r.T * s;
    double complex F = h.num * b.slope0 - h.den * kvs * b.curv0;
    if (!(cabs(F) > 0))
        return SLEW_ERR_RANGE;
    double complex c = h.g / F;
    double complex theta = c * b.slope0;
    /* 1 - theta without cancellation at low frequency */
    double complex one_m_theta = (h.numg * b.slope0 - h.den * kvs * b.curv0) / F;
    double complex theta_g = theta, one_m_g = one_m_theta;
    if (r.shaft) {
        theta_g = (r.kappa + r.k * h.dm * theta) / h.den;
        one_m_g = (r.k * h.dm * one_m_theta + h.nmk) / h.den;
    }
    double L = sys->length, ng = sys->gear_ratio;
    double complex ea = sys->Kp * one_m_g - sys->Kv * ssi * theta_g;
    double complex ia = (ea - sys->Kb * ng * ssi * theta_g) /
                        (sys->Ra + sys->La * ssi);
    double complex tip = c * b.tip;
    H[SLEW_OUT_HUB_ANGLE] = theta_g;
    H[SLEW_OUT_TIP_DEFLECTION] = L * c * b.tipdef;
    H[SLEW_OUT_TIP_ANGLE] = tip;
    H[SLEW_OUT_VOLTAGE] = ea;
    H[SLEW_OUT_CURRENT] = ia;
    H[SLEW_OUT_TORQUE] = ng * sys->Kt * ia;
    H[SLEW_OUT_ROOT_ANGLE] = theta;
    H[SLEW_OUT_ROOT_MOMENT] = sys->EI / L * kvs * c * b.curv0;
    H[SLEW_OUT_STRAIN] = 0.5 * sys->thickness / L * c * b.curvg;
    H[SLEW_OUT_TIP_ACCELERATION] = ssi * ssi * L * tip;
    H[SLEW_OUT_PAYLOAD_POSITION] = L * c * (b.tip + r.C * b.tipslope);
    if (!slew_all_finite_complex_(H, SLEW_OUT_COUNT))
        return SLEW_ERR_RANGE;
    return SLEW_OK;
}
