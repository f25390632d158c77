/* The exact closed loop of the distributed beam (docs/physics.md §11-§12):
 * characteristic function F(s) = kappa(s) N - P with beta^4 = -s^2 and
 * its roots (certified by the argument principle); the frequency responses
 * are in exact_response.c.
 *
 * Scaling. With beta = x + i y on the principal branch of sqrt(-i s)
 * (x >= |y|), cos(beta) cosh(beta) grows like e^{x + |y|} / 4. We divide
 * F by Phi = e^{(1 - i sg) beta} / 4 (sg = sign of y), which leaves only
 * e^{-2 beta} and e^{2 i sg beta}, both of modulus <= 1: nothing overflows
 * for any s. Phi is analytic and nonzero, so zeros are unchanged, and its
 * phase Im log Phi = y - sg x is known in closed form, which the argument
 * principle adds back. For |beta| < 1.2 the closed forms cancel (P ~
 * beta^4 is a difference of O(1) terms), so power series in z = beta^4
 * are used there, unscaled. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "exact_rig.h"
#include "numcheck.h"
#include "slew.h"

#include "exact_internal.h"

void slew_exact_series_init_(series_tab *c)
{
    /* fact(m) built incrementally; 4k+3 <= 47 stays far below overflow */
    double f[4 * NSERIES + 4];
    f[0] = 1.0;
    for (int m = 1; m < 4 * NSERIES + 4; m++)
        f[m] = f[m - 1] * m;
    for (int k = 0; k < NSERIES; k++) {
        double m4 = pow(-4.0, k);
        c->n[k] = (k == 0 ? 2.0 : m4 / f[4 * k]);
        /* P = sum_k (-1)^k 4^{k+1} z^{k+1} / (4k+3)!: coefficient of z^k */
        c->p[k] = k == 0 ? 0.0 : -pow(-4.0, k) / f[4 * k - 1];
        c->t[k] = 2.0 / f[4 * k + 1];
        c->tn[k] = c->t[k] - c->n[k];
    }
    c->tn[0] = 0.0; /* T(0) = N(0) = 2: exact cancellation */
}

/* Built once per call (cheap, 12 terms): no static state. */
static double complex horner(const double *c, double complex z)
{
    double complex r = c[NSERIES - 1];
    for (int k = NSERIES - 2; k >= 0; k--)
        r = r * z + c[k];
    return r;
}

static double complex dhorner(const double *c, double complex z)
{
    double complex r = (NSERIES - 1) * c[NSERIES - 1];
    for (int k = NSERIES - 2; k >= 1; k--)
        r = r * z + k * c[k];
    return r;
}

static double complex kappa_s(const nd *p, double complex s)
{
    return p->kappa + s * (p->b + p->j * s);
}

/* G(beta) = F(s(beta)) / Phi with s = i beta^2, and dG/dbeta. *logphi =
 * log Phi (0 for the series). */
static double complex charfn_beta(const nd *p, const series_tab *ct,
                                  double complex beta, double complex *dG,
                                  double complex *logphi)
{
    double complex s = I * beta * beta;
    double complex ks = kappa_s(p, s);
    double complex dks = (p->b + 2.0 * p->j * s) * 2.0 * I * beta;
    if (cabs(beta) < SERIES_BETA) {
        double complex z = -s * s;
        double complex N = horner(ct->n, z), P = horner(ct->p, z);
        double complex dz = 4.0 * beta * beta * beta;
        if (dG)
            *dG = dks * N + ks * dhorner(ct->n, z) * dz -
                  dhorner(ct->p, z) * dz;
        if (logphi)
            *logphi = 0;
        return ks * N - P;
    }
    double sg = cimag(beta) >= 0 ? 1.0 : -1.0;
    double complex ex = cexp(-beta), eix = cexp(I * sg * beta);
    double complex E1 = ex * ex, E2 = eix * eix, e12 = ex * eix;
    double complex A = 4.0 * e12 + (1.0 + E2) * (1.0 + E1);
    double complex B = I * sg * (1.0 - E2) * (1.0 + E1) - (1.0 + E2) * (1.0 - E1);
    if (dG) {
        double complex dA = 4.0 * (-1.0 + I * sg) * e12 +
                            2.0 * I * sg * E2 * (1.0 + E1) -
                            2.0 * E1 * (1.0 + E2);
        double complex dB = 2.0 * E2 * (1.0 + E1) -
                            2.0 * I * sg * E1 * (1.0 - E2) -
                            2.0 * I * sg * E2 * (1.0 - E1) -
                            2.0 * E1 * (1.0 + E2);
        *dG = dks * A + ks * dA - B - beta * dB;
    }
    if (logphi)
        *logphi = (1.0 - I * sg) * beta - log(4.0);
    return ks * A - beta * B;
}

static double complex beta_of(double complex s)
{
    return csqrt(-I * s);
}

double complex slew_exact_charfn_nd(const slew_exact_nd *p, double complex s,
                                    double complex *log_scale)
{
    series_tab ct;
    slew_exact_series_init_(&ct);
    nd q = {p->ratio, p->hub_inertia, p->damping};
    double complex lp;
    double complex g = charfn_beta(&q, &ct, beta_of(s), NULL, &lp);
    if (log_scale)
        *log_scale = lp;
    return g;
}

/* ---------------------------------------------------------------------- */
/* Roots                                                                   */

/* Newton in beta from beta0; the root as s = i beta^2 into *s. Returns 1 on
 * convergence. The iteration stays in x > 0 (principal sector). */
static int newton(const nd *p, const series_tab *ct, double complex beta,
                  double complex *s)
{
    double prev = INFINITY;
    for (int it = 0; it < 60; it++) {
        double complex dG;
        double complex G = charfn_beta(p, ct, beta, &dG, NULL);
        if (G == 0) {
            *s = I * beta * beta;
            return 1;
        }
        if (!(cabs(dG) > 0) || !isfinite(creal(dG)) || !isfinite(cimag(dG)))
            return 0;
        double complex d = G / dG;
        /* damp wild steps: a step larger than the distance to the origin
         * jumps between root families */
        double lim = 0.5 * cabs(beta) + 0.5;
        if (cabs(d) > lim)
            d *= lim / cabs(d);
        beta -= d;
        if (creal(beta) <= 0 || cimag(beta) < -0.5 * creal(beta))
            return 0;
        /* converged: at the rounding floor, or no longer shrinking once
         * tiny (at large beta the phase of e^{2 i beta} carries an error of
         * a few beta * eps, which is the floor there) */
        double ad = cabs(d);
        int floor_hit = ad <= 4.0 * DBL_EPSILON * cabs(beta) ||
                        (ad <= 1e-11 * cabs(beta) && ad >= 0.5 * prev);
        prev = ad;
        if (floor_hit) {
            /* one more step: the quadratic convergence makes it final */
            G = charfn_beta(p, ct, beta, &dG, NULL);
            if (cabs(dG) > 0)
                beta -= G / dG;
            *s = I * beta * beta;
            return isfinite(creal(*s)) && isfinite(cimag(*s));
        }
    }
    return 0;
}

/* F on the negative real axis, s = -sigma, scaled by a positive factor
 * (Phi is real and positive there): the sign is F's. */
static double f_real(const nd *p, const series_tab *ct, double sigma)
{
    double complex beta = sqrt(sigma) * (M_SQRT1_2 + I * M_SQRT1_2);
    return creal(charfn_beta(p, ct, beta, NULL, NULL));
}

/* Root of f_real in (a, c) with opposite signs fa, fc: bisection with
 * secant (Illinois) steps, to full precision. */
static double real_root(const nd *p, const series_tab *ct, double a,
                        double fa, double c, double fc)
{
    int side = 0;
    for (int it = 0; it < 200; it++) {
        double m = (a * fc - c * fa) / (fc - fa);
        if (!(m > a && m < c))
            m = 0.5 * (a + c);
        if (c - a <= 2.0 * DBL_EPSILON * c)
            return m;
        double fm = f_real(p, ct, m);
        if (fm == 0)
            return m;
        if ((fm > 0) == (fa > 0)) {
            a = m;
            fa = fm;
            if (side == -1)
                fc *= 0.5;
            side = -1;
        } else {
            c = m;
            fc = fm;
            if (side == 1)
                fa *= 0.5;
            side = 1;
        }
    }
    return 0.5 * (a + c);
}

typedef struct {
    double complex *r;
    size_t n, cap;
    int overflow;
} rootset;

/* Adds a root (Im >= 0). Repeats, from different starting points, are
 * removed after sorting (dedupe), so that this stays O(1). */
static void add_root(rootset *rs, double complex s)
{
    if (cimag(s) < 0)
        s = conj(s);
    /* the common repeat: the same family found twice in a row */
    if (rs->n > 0 && cabs(rs->r[rs->n - 1] - s) <= 1e-9 * (cabs(s) + 1e-300))
        return;
    if (rs->n == rs->cap) {
        rs->overflow = 1;
        return;
    }
    rs->r[rs->n++] = s;
}

static int is_real(double complex s)
{
    return cimag(s) == 0;
}

/* Newton from beta0, keeping genuinely complex roots in the closed left
 * half plane (real ones are found on the axis). */
static void try_complex(const nd *p, const series_tab *ct, rootset *rs,
                        double complex beta0)
{
    double complex s;
    if (!newton(p, ct, beta0, &s))
        return;
    if (creal(s) > 1e-9 * cabs(s))
        return; /* the system is passive: only numerical noise lands here */
    if (fabs(cimag(s)) <= 1e-9 * cabs(s))
        return;
    if (creal(s) > 0 || p->b == 0)
        s = I * cimag(s); /* undamped: exactly on the axis (conservative) */
    add_root(rs, s);
}

/* Initial guess for the complex root of mode family m: the large-beta
 * form tan(beta) = 1 + kappa(s) / beta, iterated as a fixed point, with
 * atan on the principal branch (shift 0: continuous through tan = 0, the
 * pinned-like regime) or in (0, pi) (shift 1: continuous through tan =
 * +-inf, the clamped-like regime that a hub inertia or a strong damper
 * produces). Either alone skips a family where the regime changes;
 * together, after removing duplicates, they hit every one. */
static double complex asym_guess(const nd *p, int m, int shift)
{
    double complex beta = m * M_PI + M_PI / 4 + 0.01 * I;
    for (int it = 0; it < 8; it++) {
        double complex s = I * beta * beta;
        double complex g = kappa_s(p, s) / beta;
        double complex a = catan(1.0 + g);
        if (shift && creal(a) < 0)
            a += M_PI;
        double complex nb = m * M_PI + a;
        if (!isfinite(creal(nb)) || !isfinite(cimag(nb)))
            break;
        beta = nb;
    }
    if (creal(beta) <= 0)
        beta = m * M_PI + M_PI / 4;
    return beta;
}

/* Newton from both guesses of every family up to mmax, skipping guesses
 * that repeat (the two branches agree in the pinned-like regime, and in
 * the clamped-like one branch 0 of family m is branch 1 of m - 1). */
static void try_families(const nd *p, const series_tab *ct, rootset *rs,
                         int mmax)
{
    double complex recent[4] = {0};
    int nrec = 0;
    for (int m = 0; m <= mmax && !rs->overflow; m++)
        for (int sh = 0; sh < 2; sh++) {
            double complex g = asym_guess(p, m, sh);
            int dup = 0;
            for (int k = 0; k < nrec && k < 4; k++)
                /* families are pi apart in beta: the tolerance must stay
                 * far below that at any beta */
                if (cabs(recent[k] - g) <= fmin(1e-6 * cabs(g), 0.1))
                    dup = 1;
            if (dup)
                continue;
            recent[nrec++ % 4] = g;
            try_complex(p, ct, rs, g);
        }
}

/* Between a and c, where f_real keeps its sign but |f| has a local
 * minimum: a nearly double pair of real roots (near critical damping)
 * hides there, or a complex pair just off the axis. Golden-section search
 * for the extremum; two roots if it crosses, else Newton from just off
 * the axis. */
static void real_dip(const nd *p, const series_tab *ct, rootset *rs,
                     double a, double fa, double c, double fc)
{
    double sg = fa > 0 ? 1.0 : -1.0;
    double a0 = a, c0 = c;
    const double gr = 0.6180339887498949;
    double x1 = c - gr * (c - a), x2 = a + gr * (c - a);
    double f1 = sg * f_real(p, ct, x1), f2 = sg * f_real(p, ct, x2);
    for (int it = 0; it < 60 && c - a > 1e-13 * c; it++) {
        if (f1 < f2) {
            c = x2;
            x2 = x1;
            f2 = f1;
            x1 = c - gr * (c - a);
            f1 = sg * f_real(p, ct, x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + gr * (c - a);
            f2 = sg * f_real(p, ct, x2);
        }
        if (f1 < 0 || f2 < 0)
            break;
    }
    double xm = f1 < f2 ? x1 : x2, fm = fmin(f1, f2);
    if (fm < 0) {
        add_root(rs, -real_root(p, ct, a0, fa, xm, sg * fm));
        add_root(rs, -real_root(p, ct, xm, sg * fm, c0, fc));
        return;
    }
    static const double off[3] = {1e-4, 1e-2, 0.3};
    for (int k = 0; k < 3; k++)
        try_complex(p, ct, rs, beta_of(-xm + I * off[k] * xm));
}

/* Real roots on [-smax, 0): sign changes of F on a log grid (F does not
 * oscillate there: N and P are sums of squares along that ray), and dips
 * of |F| that may hide a close pair. */
static void real_scan(const nd *p, const series_tab *ct, rootset *rs,
                      double smax)
{
    double lo = 1e-9;
    if (p->kappa > 0)
        lo = fmin(lo, 1e-3 * p->kappa / (p->b + 1.0));
    /* A real root below 1e-300 cannot be resolved (the count then fails);
     * the floor keeps the grid size finite and small. */
    lo = fmax(lo, 1e-300);
    if (smax <= lo)
        return;
    size_t np = (size_t)(16.0 * log10(smax / lo)) + 8;
    double a = lo, fa = f_real(p, ct, a);
    double xp = 0, fp = 0; /* the point before a */
    for (size_t i = 1; i <= np; i++) {
        double c = lo * pow(smax / lo, (double)i / (double)np);
        double fc = f_real(p, ct, c);
        if (fa == 0) {
            add_root(rs, -a);
        } else if ((fa > 0) != (fc > 0) && fc != 0) {
            add_root(rs, -real_root(p, ct, a, fa, c, fc));
        } else if (i >= 2 && (fp > 0) == (fa > 0) && fabs(fa) < fabs(fp) &&
                   fabs(fa) < fabs(fc)) {
            real_dip(p, ct, rs, xp, fp, c, fc);
        }
        xp = a;
        fp = fa;
        a = c;
        fa = fc;
    }
}

/* Argument principle: zeros of F in |s| < R (with multiplicity). By the
 * conjugate symmetry F(conj s) = conj F(s), the upper semicircle carries
 * half the winding. Returns -1 if the contour passes (numerically) through
 * a root. */
static long count_zeros(const nd *p, const series_tab *ct, double R,
                        size_t *samples)
{
    double total = 0;
    size_t ns = 0;
    /* two pieces: theta in [0, pi/2] (Im beta <= 0), [pi/2, pi] (>= 0),
     * each in one representation so that the scale phase is continuous */
    for (int piece = 0; piece < 2; piece++) {
        double t0 = piece ? M_PI / 2 : 0, t1 = piece ? M_PI : M_PI / 2;
        /* at most a quarter of the root spacing in beta (pi) per step */
        double hmax = fmin((t1 - t0) / 16.0, 0.5 / sqrt(R));
        double h = hmax, hmin = 1e-13;
        double th = t0;
        double complex beta = csqrt(R) * cexp(I * 0.5 * (th - M_PI / 2));
        /* force the piece's representation at the shared endpoint */
        double ysg = piece ? 1e-300 : -1e-300;
        beta = creal(beta) + I * (cimag(beta) == 0 ? ysg : cimag(beta));
        double complex lp;
        double complex G = charfn_beta(p, ct, beta, NULL, &lp);
        ns++;
        double arg_a = carg(G), ph_a = cimag(lp);
        while (th < t1) {
            double tb = th + h;
            if (tb > t1)
                tb = t1;
            double complex bb = csqrt(R) * cexp(I * 0.5 * (tb - M_PI / 2));
            if (cimag(bb) == 0)
                bb = creal(bb) + I * ysg;
            double complex lpb;
            double complex Gb = charfn_beta(p, ct, bb, NULL, &lpb);
            ns++;
            if (ns > 4000000)
                return -1;
            double d = carg(Gb) - arg_a;
            d -= 2 * M_PI * floor((d + M_PI) / (2 * M_PI));
            double rel = cabs(Gb - G) / fmax(cabs(Gb), cabs(G));
            if ((fabs(d) > M_PI / 6 || rel > 0.5) && (tb - th) > hmin) {
                h = 0.5 * (tb - th);
                continue;
            }
            if (!(cabs(Gb) > 0))
                return -1;
            if ((tb - th) <= hmin && fabs(d) > M_PI / 2)
                return -1;
            total += d + (cimag(lpb) - ph_a);
            th = tb;
            G = Gb;
            arg_a = carg(Gb);
            ph_a = cimag(lpb);
            h = fmin(2 * h, hmax);
        }
    }
    if (samples)
        *samples = ns;
    double z = total / M_PI;
    if (!(fabs(z) < 1e15)) /* NaN, or no count lround could hold */
        return -1;
    long zi = lround(z);
    if (fabs(z - (double)zi) > 0.1 || zi < 0)
        return -1;
    return zi;
}

static int cmp_abs(const void *a, const void *b)
{
    double x = cabs(*(const double complex *)a);
    double y = cabs(*(const double complex *)b);
    return (x > y) - (x < y);
}

void slew_roots_dedupe_(double complex *r, size_t *n, double rel_tol)
{
    qsort(r, *n, sizeof *r, cmp_abs);
    size_t k = 0;
    for (size_t i = 0; i < *n; i++) {
        double complex s = r[i];
        double tol = rel_tol * (cabs(s) + 1e-300);
        int dup = 0;
        for (size_t j = k; j-- > 0;) {
            if (cabs(s) - cabs(r[j]) > tol)
                break;
            if (cabs(r[j] - s) <= tol) {
                dup = 1;
                break;
            }
        }
        if (!dup)
            r[k++] = s;
    }
    *n = k;
}

slew_status slew_roots_check_(const double complex *r, size_t nr, size_t n,
                              double bound, double rlim, size_t cap,
                              long (*mult)(void *ctx, double complex s),
                              long (*count)(void *ctx, double R), void *ctx,
                              slew_root_check_ *chk)
{
    *chk = (slew_root_check_){0, 0, 0.0, -1};
    double R, a = 0, c = 0;
    size_t take = 0;
    if (n > 0) {
        if (nr < n || cabs(r[n - 1]) >= rlim)
            return SLEW_ERR_ROOT_COUNT;
        take = n;
        while (take < nr && cabs(r[take]) < rlim &&
               !(cabs(r[take]) > cabs(r[take - 1]) * (1 + 1e-6)))
            take++;
        if (take == nr && rlim == INFINITY)
            return SLEW_ERR_ROOT_COUNT; /* no entry beyond: no gap seen */
        a = cabs(r[take - 1]);
        c = take < nr ? fmin(cabs(r[take]), rlim) : rlim;
        if (!(c > a * (1 + 1e-9)))
            return SLEW_ERR_ROOT_COUNT;
        R = 0.5 * (a + c);
    } else {
        R = bound;
        while (take < nr && cabs(r[take]) < R)
            take++;
    }
    long expect = 0;
    for (size_t i = 0; i < take; i++)
        expect += mult(ctx, r[i]);
    long z = count(ctx, R);
    if (z < 0 && n > 0) {
        /* the contour passes too close to a root: move it */
        R = a + 0.37 * (c - a);
        z = count(ctx, R);
    }
    *chk = (slew_root_check_){take, n > 0 ? n : take, R, z};
    if (z < 0)
        return SLEW_ERR_ILLCOND;
    if (z != expect)
        return SLEW_ERR_ROOT_COUNT;
    return n == 0 && take > cap ? SLEW_ERR_RANGE : SLEW_OK;
}

/* Multiplicity a root entry stands for in the count. */
static long mult(const nd *p, double complex s)
{
    if (s == 0)
        return p->b == 0 ? 2 : 1;
    return is_real(s) ? 1 : 2;
}

/* slew_roots_check_'s view of the beam: the count on |s| = R, with the
 * samples it took (the last count's), and an entry's multiplicity. */
typedef struct {
    const nd *p;
    const series_tab *ct;
    size_t samples;
} count_ctx;

static long count_circle(void *ctx, double R)
{
    count_ctx *c = ctx;
    return count_zeros(c->p, c->ct, R, &c->samples);
}

static long count_mult(void *ctx, double complex s)
{
    return mult(((count_ctx *)ctx)->p, s);
}

/* Finds candidate roots up to |s| ~ smax into rs. */
static void search(const nd *p, const series_tab *ct, rootset *rs,
                   double smax, int thorough)
{
    if (p->kappa == 0)
        add_root(rs, 0.0);
    /* low-frequency quadratic F ~ 2 kappa + 2 b s + (2 j + kappa/6 + 2/3)
     * s^2: the rigid/servo pair, often outside the asymptotic form */
    double a2 = 2 * p->j + p->kappa / 6 + 2.0 / 3, a1 = 2 * p->b,
           a0 = 2 * p->kappa;
    double complex disc = csqrt((double complex)(a1 * a1 - 4 * a2 * a0));
    double complex q1 = (-a1 + disc) / (2 * a2), q2 = (-a1 - disc) / (2 * a2);
    double complex qs[2] = {q1, q2};
    for (int i = 0; i < 2; i++)
        if (qs[i] != 0)
            try_complex(p, ct, rs, beta_of(creal(qs[i]) + I * fabs(cimag(qs[i])) +
                                           I * 1e-3 * cabs(qs[i])));
    int mmax = (int)(sqrt(smax) / M_PI) + 3;
    try_families(p, ct, rs, mmax);
    real_scan(p, ct, rs, smax * 1.05 + 10);
    if (!thorough)
        return;
    /* Fallback: Newton from a polar grid over the beta sector 0..pi/4,
     * and continuation from the undamped roots. */
    double rmax = sqrt(smax) + 2;
    for (double r = 0.25; r <= rmax && !rs->overflow; r += M_PI / 16)
        for (int k = 0; k <= 8; k++) {
            double ph = (k + 0.5) * (M_PI / 4) / 9;
            try_complex(p, ct, rs, r * cexp(I * ph));
        }
    nd q = *p;
    for (int m = 0; m <= mmax; m++) {
        double complex beta = asym_guess(&(nd){p->kappa, p->j, 0}, m, 1);
        double complex s = 0;
        int ok = 1;
        for (int st = 0; st <= 24 && ok; st++) {
            q.b = p->b * st / 24.0;
            ok = newton(&q, ct, beta, &s);
            if (ok)
                beta = beta_of(s);
        }
        if (ok)
            try_complex(p, ct, rs, beta);
    }
}

/* The first n roots (n > 0, bound ignored) or those below the bound
 * (n == 0): the two public searches share everything but the radius. */
static slew_status exact_roots(const slew_exact_nd *par, size_t n,
                               double bound, double complex *out, size_t cap,
                               size_t *found, slew_exact_count *count)
{
    if (!par || !out || !found)
        return SLEW_ERR_ARG;
    *found = 0;
    nd p = {par->ratio, par->hub_inertia, par->damping};
    if (!(p.kappa >= 0 && isfinite(p.kappa)) || !(p.j >= 0 && isfinite(p.j)) ||
        !(p.b >= 0 && isfinite(p.b)))
        return SLEW_ERR_ARG;
    if (n == 0 && !(bound > 0 && isfinite(bound)))
        return SLEW_ERR_ARG;
    if (n > 100000 || (n > 0 && cap < n) || cap == 0)
        return n > 100000 ? SLEW_ERR_RANGE : SLEW_ERR_ARG;
    /* The limits of slew_bc_check: a kappa between 0 and SLEW_RATIO_MIN
     * puts the rigid-body root at a subnormal |s|. */
    if ((p.kappa > 0 && p.kappa < SLEW_RATIO_MIN * (1.0 + p.j)) ||
        p.j > SLEW_HUB_INERTIA_MAX)
        return SLEW_ERR_RANGE;
    /* more roots below the bound than any list may hold (one per family
     * m, beta < (m + 1) pi): the family counts below then fit an int */
    if (n == 0 && sqrt(bound) / M_PI - 1.0 > 100000.0)
        return SLEW_ERR_RANGE;
    /* beta^2 must stay well inside double range with room for the
     * fourth power of kappa(s) */
    if (n == 0 && bound > 1e30)
        return SLEW_ERR_RANGE;
    /* every family m has a root with beta < (m + 1) pi: more than cap roots
     * lie below the bound, so refuse before searching (and allocating) */
    if (n == 0 && sqrt(bound) / M_PI - 1.0 > (double)cap)
        return SLEW_ERR_RANGE;
    series_tab ct;
    slew_exact_series_init_(&ct);

    /* Work space: candidates are kept in a local buffer sized by the
     * modes expected; no heap in the common case. */
    double smax;
    if (n > 0) {
        double bn = (n + 1.5) * M_PI;
        smax = bn * bn;
    } else {
        smax = bound;
    }
    /* Room for every family twice (both guesses may land apart before
     * dedupe) and the low-frequency and real roots: on the stack up to
     * about 480 families, so the common call allocates nothing. Only the
     * fallback pass (its polar grid) and very long lists use the heap. */
    size_t fam = (size_t)(sqrt(smax) / M_PI) + 8;
    size_t want = 2 * fam + 64;
    double complex stackbuf[1024];
    double complex *buf = stackbuf;
    if (want > 1024) {
        buf = malloc(want * sizeof *buf);
        if (!buf)
            return SLEW_ERR_NOMEM;
    }
    slew_status st = SLEW_ERR_ROOT_COUNT;
    for (int thorough = 0; thorough < 2; thorough++) {
        if (thorough) {
            size_t big = want + 9 * (size_t)(16 * (sqrt(smax) + 2) / M_PI + 2);
            double complex *nb = malloc(big * sizeof *nb);
            if (!nb) {
                st = SLEW_ERR_NOMEM;
                break;
            }
            if (buf != stackbuf)
                free(buf);
            buf = nb;
            want = big;
        }
        rootset rs = {buf, 0, want, 0};
        search(&p, &ct, &rs, smax, thorough);
        if (rs.overflow)
            continue;
        slew_roots_dedupe_(rs.r, &rs.n, 1e-9);
        count_ctx cc = {&p, &ct, 0};
        slew_root_check_ chk;
        slew_status cs = slew_roots_check_(rs.r, rs.n, n, bound, INFINITY,
                                           cap, count_mult, count_circle, &cc,
                                           &chk);
        if (chk.radius == 0)
            continue; /* too few roots to place the circle */
        if (count)
            *count = (slew_exact_count){chk.radius,
                                        chk.zeros < 0 ? 0 : (size_t)chk.zeros,
                                        chk.take, cc.samples};
        st = cs;
        if (st == SLEW_ERR_ROOT_COUNT || st == SLEW_ERR_ILLCOND)
            continue;
        if (st == SLEW_OK) {
            memcpy(out, rs.r, chk.keep * sizeof *out);
            *found = chk.keep;
        }
        break;
    }
    if (buf != stackbuf)
        free(buf);
    return st;
}

slew_status slew_exact_roots_nd(const slew_exact_nd *p, size_t n,
                                double complex *s, size_t cap, size_t *found,
                                slew_exact_count *count)
{
    if (n == 0) {
        if (found)
            *found = 0;
        return SLEW_ERR_ARG;
    }
    return exact_roots(p, n, 0.0, s, cap, found, count);
}

slew_status slew_exact_roots_below_nd(const slew_exact_nd *p, double bound,
                                      double complex *s, size_t cap,
                                      size_t *found, slew_exact_count *count)
{
    return exact_roots(p, 0, bound, s, cap, found, count);
}

slew_status slew_exact_params(const slew_system *sys, slew_exact_nd *p)
{
    slew_derived d;
    if (!p)
        return SLEW_ERR_ARG;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    p->ratio = d.ratio;
    p->hub_inertia = d.hub_inertia_nd;
    p->damping = d.damping_nd;
    return SLEW_OK;
}

static void to_pole(double complex s, double tau0, slew_pole *pl)
{
    *pl = slew_pole_make(creal(s) / tau0, fabs(cimag(s)) / tau0);
}

/* The rig extensions the exact solution handles (modal damping belongs
 * to the truncated models only and the strain gauge is an output). */
slew_status slew_exact_supports_(const slew_system *sys)
{
    unsigned f = slew_system_features(sys) &
                 ~(unsigned)(SLEW_FEATURE_MODAL_DAMPING | SLEW_FEATURE_STRAIN);
    return f & ~SLEW_EXACT_FEATURES ? SLEW_ERR_UNSUPPORTED : SLEW_OK;
}

static slew_status poles_common(const slew_system *sys, size_t n,
                                double wmax, slew_pole *poles, size_t cap,
                                size_t *nout, size_t *counted)
{
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    if ((st = slew_exact_supports_(sys)) != SLEW_OK)
        return st;
    slew_exact_nd p = {d.ratio, d.hub_inertia_nd, d.damping_nd};
    double complex local[256];
    size_t room = n > 0 ? n : cap;
    double complex *s = room <= 256 ? local : malloc(room * sizeof *s);
    if (!s)
        return SLEW_ERR_NOMEM;
    size_t found = 0;
    slew_exact_count c = {0};
    /* a rig's roots come in rad/s; the paper's system's in units of
     * 1/tau0 */
    int rig = slew_rig_needed_(sys, &d);
    double unit = rig ? 1.0 : d.tau0;
    if (rig)
        st = slew_rig_poles_(sys, n, wmax, s, room, &found, &c.entries);
    else
        st = exact_roots(&p, n, wmax * d.tau0, s, room, &found, &c);
    if (st == SLEW_OK) {
        for (size_t i = 0; i < found; i++) {
            to_pole(s[i], unit, &poles[i]);
            if (!isfinite(poles[i].wn) || !isfinite(poles[i].zeta))
                st = SLEW_ERR_RANGE;
        }
    }
    if (st == SLEW_OK) {
        if (nout)
            *nout = found;
        if (counted)
            *counted = c.entries;
    }
    if (s != local)
        free(s);
    return st;
}

slew_status slew_exact_poles(const slew_system *sys, size_t n,
                             slew_pole *poles, size_t *counted)
{
    if (!poles || n == 0)
        return SLEW_ERR_ARG;
    return poles_common(sys, n, 0, poles, n, NULL, counted);
}

slew_status slew_exact_poles_below(const slew_system *sys, double wmax,
                                   slew_pole *poles, size_t cap, size_t *n,
                                   size_t *counted)
{
    if (!poles || !n || cap == 0 || !(wmax > 0) || !isfinite(wmax))
        return SLEW_ERR_ARG;
    return poles_common(sys, 0, wmax, poles, cap, n, counted);
}

/* ---------------------------------------------------------------------- */
/* Frequency responses                                                     */
