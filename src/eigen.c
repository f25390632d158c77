/* Eigenvalues of the free-tip beam with a clamped, pinned or elastic hub
 * (paper Table 1, generalized with a hub inertia: paper Eq. 20b without the
 * damper; docs/physics.md §4, §5).
 *
 * Counting.  Write K(beta) = kappa_eff - R(beta) for the dynamic rotational
 * stiffness seen at the hub, where kappa_eff = kappa - j beta^4 and
 * R = beta (s C - c S) / (1 + c C) is the moment the pinned-free beam needs
 * per unit hub rotation.  By the Wittrick-Williams theorem the number of
 * eigenvalues below beta is
 *     count(beta) = Nc(beta) + [K(beta) < 0],
 * Nc being the number of clamped-free roots c_k below beta (the system with
 * the hub rotation locked).  K decreases strictly between its poles (which
 * are the c_k: the numerator s C - c S never vanishes there for beta > 0),
 * from +inf just after c_(i-1) to -inf just before c_i.  Hence exactly one
 * root lies in each interval (c_(i-1), c_i), c_0 = 0, for every kappa in
 * [0, inf) and every j >= 0 (kappa = 0 puts root 1 at beta = 0, the rigid
 * mode).  The brackets are therefore proved, not assumed, also when a hub
 * inertia moves the roots across the pinned-free ones.
 *
 * Solving.  For beta > 23 (root 8 on) tanh beta = 1 in double precision,
 * and the equation beta (s - c tanh) = kappa_eff (sech + c) becomes the
 * monotone phase condition
 *     beta - atan(1 + kappa_eff / beta) - delta = (i - 1) pi,
 * (the asymptote tan beta = 1 + kappa / beta) with a correction |delta| <
 * 1.5 sech beta that vanishes in double precision from beta > 39 on; it is
 * solved by a Newton iteration with no trigonometric call (see
 * solve_phase), for roots 8 on with a hub inertia and 11 on without.
 * Below, a safeguarded Halley iteration works on the full equation: as a
 * power series for beta <= 2 (the textbook form cancels for the small
 * first root of a soft spring) and divided by cosh beta above.  Without a
 * hub inertia it starts from fitted values (eigen_root_fits.h, made by
 * tools/gen_root_fits.py) close enough for a single step: one sincos and
 * one exp per root. */
#include <float.h>
#include <math.h>

#include "beam_internal.h"
#include "eigen_root_fits.h"

/* Clamped-free roots 1 + cos b cosh b = 0, from mpmath at 40 digits.  From
 * k = 13 on, c_k = (k - 1/2) pi to within 1e-17 relative. */
static const double clamped_roots[] = {
    0.0,
    1.87510406871196116645,
    4.69409113297417457644,
    7.85475743823761256486,
    10.9955407348754669907,
    14.1371683910464705809,
    17.2787595320882363335,
    20.4203522510412509944,
    23.5619449018064435015,
    26.7035375555182988054,
    29.8451302091028172638,
    32.9867228626928384462,
    36.1283155162826218343,
    39.2699081698724154984,
    42.4115008234622087185,
    45.5530934770520019577,
    48.6946861306417951962,
};
#define NTABLE (sizeof clamped_roots / sizeof clamped_roots[0])

/* Roots from this index on are solved by the phase condition (from
 * ROOT_FIT_N + 1 on without hub inertia, where fitted starting values make
 * the full equation cheaper up to there). */
#define PHASE_FROM 8
_Static_assert(ROOT_FIT_N >= PHASE_FROM - 1, "a fit for each root below");


double slew_clamped_root_(size_t k)
{
    if (k < NTABLE)
        return clamped_roots[k];
    double h = (double)k - 0.5;
    return h * SLEW_PI_HI_ + h * SLEW_PI_LO_;
}

double slew_bc_ratio_min(const slew_bc *bc)
{
    double c1 = 1.0 + bc->tip_offset;
    return SLEW_RATIO_MIN * (1.0 + bc->hub_inertia + bc->tip_mass * c1 * c1 +
                             bc->tip_inertia);
}

slew_status slew_bc_check(const slew_bc *bc)
{
    slew_bc_num_ num;
    return slew_bc_reduce_(bc, &num);
}

slew_status slew_bc_reduce_(const slew_bc *bc, slew_bc_num_ *out)
{
    if (!bc || !out)
        return SLEW_ERR_ARG;
    double mu = bc->tip_mass, io = bc->tip_inertia, cc = bc->tip_offset;
    if (isnan(mu) || mu < 0.0 || isinf(mu) || isnan(io) || io < 0.0 ||
        isinf(io) || !isfinite(cc) || !(cc > -1.0))
        return SLEW_ERR_ARG;
    if (mu > SLEW_HUB_INERTIA_MAX || io > SLEW_HUB_INERTIA_MAX ||
        fabs(cc) > SLEW_TIP_OFFSET_MAX)
        return SLEW_ERR_RANGE;
    out->tip_mass = mu;
    out->tip_inertia = io;
    out->tip_offset = cc;
    out->payload = mu > 0.0 || io > 0.0;
    switch (bc->kind) {
    case SLEW_BC_CLAMPED:
        out->kappa = INFINITY;
        out->j = 0.0;
        out->clamped = 1;
        return SLEW_OK;
    case SLEW_BC_PINNED:
        out->kappa = 0.0;
        out->j = 0.0;
        out->clamped = 0;
        return SLEW_OK;
    case SLEW_BC_SPRING:
        break;
    default:
        return SLEW_ERR_ARG;
    }
    double k = bc->ratio, j = bc->hub_inertia;
    if (isnan(k) || k < 0.0 || isnan(j) || j < 0.0 || isinf(j))
        return SLEW_ERR_ARG;
    /* beta_1^4 ~ kappa / (j + 1/3 + MU (1 + C)^2 + IOTA) must stay a
     * normal double */
    if (j > SLEW_HUB_INERTIA_MAX || (k > 0.0 && k < slew_bc_ratio_min(bc)))
        return SLEW_ERR_RANGE;
    out->kappa = k;
    out->j = isinf(k) ? 0.0 : j;
    out->clamped = isinf(k);
    return SLEW_OK;
}

/* 1/m!, m = 0..75 (mpmath, 20 digits). */
const double slew_inv_fact_[SLEW_INV_FACT_N_] = {
    1.0, 1.0, 0.5, 0.16666666666666666667,
    0.041666666666666666667, 0.0083333333333333333333, 0.0013888888888888888889, 0.0001984126984126984127,
    0.000024801587301587301587, 2.7557319223985890653e-6, 2.7557319223985890653e-7, 2.5052108385441718775e-8,
    2.0876756987868098979e-9, 1.6059043836821614599e-10, 1.1470745597729724714e-11, 7.6471637318198164759e-13,
    4.7794773323873852974e-14, 2.8114572543455207632e-15, 1.5619206968586226462e-16, 8.220635246624329717e-18,
    4.1103176233121648585e-19, 1.9572941063391261231e-20, 8.8967913924505732867e-22, 3.8681701706306840377e-23,
    1.611737571096118349e-24, 6.4469502843844733962e-26, 2.4795962632247974601e-27, 9.1836898637955461484e-29,
    3.2798892370698379102e-30, 1.1309962886447716932e-31, 3.7699876288159056439e-33, 1.2161250415535179496e-34,
    3.8003907548547435926e-36, 1.1516335620771950281e-37, 3.3871575355211618472e-39, 9.6775929586318909921e-41,
    2.6882202662866363867e-42, 7.2654601791530713154e-44, 1.9119632050402819251e-45, 4.9024697565135433977e-47,
    1.2256174391283858494e-48, 2.9893108271424045108e-50, 7.1174067312914393114e-52, 1.6552108677421951887e-53,
    3.7618428812322617925e-55, 8.3596508471828039833e-57, 1.8173154015614791268e-58, 3.8666285139605938868e-60,
    8.0554760707512372642e-62, 1.6439747083165790335e-63, 3.287949416633158067e-65, 6.4469596404571726805e-67,
    1.2397999308571485924e-68, 2.3392451525606577215e-70, 4.3319354677049217065e-72, 7.8762463049180394663e-74,
    1.4064725544496499047e-75, 2.4674957095607893065e-77, 4.2543029475186022526e-79, 7.2106829618959360213e-81,
    1.2017804936493226702e-82, 1.9701319568021683118e-84, 3.1776321883905940513e-86, 5.0438606164930064307e-88,
    7.881032213270322548e-90, 1.212466494349280392e-91, 1.8370704459837581697e-93, 2.7418961880354599548e-95,
    4.0322002765227352276e-97, 5.8437685166996162719e-99, 8.3482407381423089598e-101, 1.1758085546679308394e-102,
    1.6330674370387928325e-104, 2.2370786808750586747e-106, 3.0230792984798090198e-108, 4.0307723979730786931e-110,
};

double slew_krylov_sum_(double x, int k, int nterms)
{
    double acc = 0.0;
    for (int n = nterms - 1; n >= 0; n--)
        acc = acc * x + slew_inv_fact_[4 * n + k];
    return acc;
}

/* sum_{n>=0} x^n / (4n + k)!, x = -4 beta^4 with |x| <= 64 (beta <= 2):
 * the series of 1 + cos cosh and of sin cosh - cos sinh.  The first
 * omitted term is below 64^10 / 40! ~ 1.4e-30 for 10 terms, and below
 * 4^7 / 28! ~ 5e-26 for 7 terms when beta <= 1. */
static double krylov_sum(double x, int k)
{
    return slew_krylov_sum_(x, k, x >= -4.0 ? 7 : 10);
}

/* The characteristic function and its first three derivatives in beta,
 * g[0..3], with the sign convention g(c_(i-1)+) = (-1)^i (see count()):
 *   beta <= 2:  f = beta (s C - c S) - kappa_eff (1 + c C)  (series)
 *   beta > 2:   g = f / cosh beta.
 * Both carry the sign of f.  Only the ratios of g, g', g'' matter to the
 * solver: they are divided by max(1, kappa, j beta^4) only when that is so
 * large that the products of a Halley step could overflow (dividing rather
 * than multiplying by 1/max, which is subnormal for kappa ~ DBL_MAX). */
static void charfun(double b, double kappa, double j, double g[4])
{
    double b2 = b * b, lam = b2 * b2;
    double keff = kappa - j * lam, dkeff = 4.0 * j * b2 * b,
           d2keff = 12.0 * j * b2, d3keff = 24.0 * j * b; /* -keff', ... */
    double p, dp, d2p, d3p, n, dn, d2n, d3n;
    if (b <= 2.0) {
        /* With x = -4 beta^4 (docs/physics.md §4.2): s C - c S = 4 b^3 K3,
         * 2 s S = 4 b^2 K2, s C + c S = 2 b K1, c C = K0, K_k the Krylov
         * sums; (s C - c S)' = 2 s S, (2 s S)' = 2 (s C + c S),
         * (s C + c S)' = 2 c C. */
        double x = -4.0 * lam;
        double sc = 4.0 * b2 * b * krylov_sum(x, 3);
        double ss2 = 4.0 * b2 * krylov_sum(x, 2);
        double cp = 2.0 * b * krylov_sum(x, 1);
        p = b * sc; /* beta (sC - cS) */
        dp = sc + b * ss2;
        d2p = 2.0 * (ss2 + b * cp);
        double cc = krylov_sum(x, 0);
        d3p = 6.0 * cp + 4.0 * b * cc;
        n = 1.0 + cc; /* 1 + cC */
        dn = -sc;
        d2n = -ss2;
        d3n = -2.0 * cp;
    } else {
        /* f / cosh = b u - keff v, u = s - c tanh, v = sech + c, with
         * tanh' = sech^2, sech' = -sech tanh; both from e^-b, no overflow. */
        double s = sin(b), c = cos(b);
        double eb = exp(-b), e = eb * eb, d = 1.0 / (1.0 + e);
        double t = (1.0 - e) * d, sg = 2.0 * eb * d, sg2 = sg * sg;
        double u = s - c * t;
        double du = c + s * t - c * sg2;
        double d2u = c * t - s + 2.0 * sg2 * (s + c * t);
        double d3u = c * (sg2 - 1.0) - s * t - 4.0 * sg2 * t * (s + c * t) +
                     2.0 * sg2 * (c - s * t + c * sg2);
        p = b * u;
        dp = u + b * du;
        d2p = 2.0 * du + b * d2u;
        d3p = 3.0 * d2u + b * d3u;
        n = sg + c;
        dn = -sg * t - s;
        d2n = sg * (1.0 - 2.0 * sg2) - c;
        d3n = s - sg * t * (1.0 - 6.0 * sg2);
    }
    /* f = p - keff n, keff' = -dkeff, keff'' = -d2keff. */
    double f0 = p - keff * n;
    double f1 = dp + dkeff * n - keff * dn;
    double f2 = d2p + d2keff * n + 2.0 * dkeff * dn - keff * d2n;
    double f3 = d3p + d3keff * n + 3.0 * (d2keff * dn + dkeff * d2n) - keff * d3n;
    if (kappa > 1e100 || j * lam > 1e100) {
        /* Rare: form each term scaled. */
        double big = kappa > j * lam ? kappa : j * lam;
        double kw = keff / big, dkw = dkeff / big, d2kw = d2keff / big,
               d3kw = d3keff / big;
        f0 = p / big - kw * n;
        f1 = dp / big + dkw * n - kw * dn;
        f2 = d2p / big + d2kw * n + 2.0 * dkw * dn - kw * d2n;
        f3 = d3p / big + d3kw * n + 3.0 * (d2kw * dn + dkw * d2n) - kw * d3n;
    }
    g[0] = f0;
    g[1] = f1;
    g[2] = f2;
    g[3] = f3;
}

/* Safeguarded Halley iteration on (a, b), where g has sign sa just right
 * of a and -sa just left of b.  The endpoint signs are known from the
 * counting argument and never evaluated, so a root closer to an endpoint
 * than the rounding of g converges to that endpoint instead of being
 * lost.  After a Halley step s the error is ~ |C| |s|^3, C = (g''/2g')^2 -
 * g'''/6g' from the derivatives at hand, after a Newton step (taken far
 * from the root, where the Halley correction is large, and below beta =
 * 1e-30, where its products would underflow) ~ |g''/2g'| s^2; the
 * iteration stops once that is below 1e-17 beta.  From the starting values
 * of fit_guesses (j = 0, relative error below 2e-10) that is after one
 * step. */
static slew_status solve_bracket(double a, double b, int sa, double x,
                                 double kappa, double j, double *root)
{
    const double tol = 1e-17;
    if (!(x > a && x < b))
        x = 0.5 * (a + b);
    double gprev = INFINITY;
    for (int it = 0; it < 400; it++) {
        double g[4];
        charfun(x, kappa, j, g);
        if (g[0] == 0.0)
            break;
        if ((g[0] > 0) == (sa > 0))
            a = x;
        else
            b = x;
        /* Halley: step = (g/g') / (1 - g g''/(2 g'^2)), one division, taken
         * while the correction factor lies in [2/3, 2]. */
        double g1sq = g[1] * g[1], den = 2.0 * g1sq - g[0] * g[2];
        int halley = x > 1e-30 && den >= g1sq && den <= 3.0 * g1sq;
        double step = halley ? 2.0 * g[0] * g[1] / den : g[0] / g[1];
        /* A step below half an ulp leaves x unchanged: converged. */
        if (x - step == x)
            break;
        double xn = x - step, as = fabs(step);
        int done = halley ? fabs(3.0 * g[2] * g[2] - 2.0 * g[1] * g[3]) * as *
                                    as * as <=
                                12.0 * g1sq * tol * x
                          : fabs(g[2] / g[1]) * as * as <= 2.0 * tol * x;
        if (!(xn > a && xn < b) || !isfinite(xn) || fabs(g[0]) > 0.5 * gprev) {
            /* Out of the bracket, or no progress (steps cycling): bisect. */
            xn = (a == 0.0) ? 0.25 * b : 0.5 * (a + b);
        } else if (done) {
            x = xn;
            break;
        }
        gprev = fabs(g[0]);
        if (b - a <= 2.0 * DBL_EPSILON * b) {
            x = 0.5 * (a + b);
            break;
        }
        x = xn;
        if (it == 399)
            return SLEW_ERR_NOCONV;
    }
    *root = x;
    return SLEW_OK;
}

/* The phase alpha(beta) = atan(u), u = 1 + kappa_eff / beta, in
 * (-pi/2, pi/2), and its first two derivatives. */
static inline void phase(double b, double kappa, double j, double *al,
                         double *dal, double *d2al)
{
    double b2 = b * b;
    double u = 1.0 + kappa / b - j * b2 * b;
    double du = -kappa / b2 - 3.0 * j * b2;
    double d2u = 2.0 * kappa / (b2 * b) - 6.0 * j * b;
    /* 1 / (1 + u^2) without overflow for kappa up to DBL_MAX. */
    double w = fabs(u) < 1e150 ? 1.0 / (1.0 + u * u) : (1.0 / u) * (1.0 / u);
    *al = atan(u);
    *dal = du * w;
    *d2al = d2u * w - 2.0 * u * *dal * *dal;
}

/* Root i (>= PHASE_FROM) in its bracket (c_(i-1), c_i) from the phase
 * condition.  Writing the cosh-divided equation as
 *     R sin(beta - alpha) = kappa_eff sech beta,
 * R = beta sqrt(1 + u^2), alpha = atan(u), u = tanh beta + kappa_eff / beta,
 * it reads h(beta) = beta - (i - 1) pi - alpha - delta = 0 with
 * delta = (-1)^(i-1) asin(kappa_eff sech beta / R).  From beta > 23 on
 * (root 8), tanh beta = 1 in double precision and |delta| <= 1.5 sech beta
 * < 2e-10, so asin x = x; from beta > 39 (root 14) delta < 1e-17 beta and
 * is dropped.  h' = 1 - alpha' >= 1 (alpha decreases) up to delta' ~ delta.
 * Newton steps are kept inside a shrinking bracket.  After a step s the
 * error is about |alpha''| s^2 / (2 h') + |delta| |s|; once that is below
 * 1e-17 beta the iteration stops: after one step unless kappa_eff changes
 * sign near the root, where alpha turns steeply.  alpha0 is a starting
 * phase. */
static slew_status solve_phase(size_t i, double kappa, double j, double alpha0,
                               double *root, double *alpha_out)
{
    double m = (double)(i - 1);
    double mhi = m * SLEW_PI_HI_, mlo = m * SLEW_PI_LO_;
    double lo = slew_clamped_root_(i - 1), hi = slew_clamped_root_(i);
    double sgn = (i % 2) ? 1.0 : -1.0; /* (-1)^(i-1) */
    double b = mhi + (mlo + alpha0);
    if (!(b > lo && b < hi))
        b = 0.5 * (lo + hi);
    double hprev = INFINITY;
    for (int it = 0; it < 200; it++) {
        double al, dal, d2al, x = 0.0;
        phase(b, kappa, j, &al, &dal, &d2al);
        if (b < 40.0) {
            double u = 1.0 + kappa / b - j * b * b * b;
            x = sgn * ((u - 1.0) / hypot(1.0, u)) * 2.0 * exp(-b);
        }
        /* (beta - mhi) is exact (Sterbenz), so no digit of beta is lost. */
        double h = (((b - mhi) - mlo) - al) - x;
        if (h < 0)
            lo = b;
        else if (h > 0)
            hi = b;
        double dh = 1.0 - dal;
        double step = h / dh;
        double bn = b - step;
        /* Closed bracket: a step below rounding may land on an end. */
        int inside = bn >= lo && bn <= hi;
        if (bn == b ||
            (inside && (h == 0.0 || fabs(d2al) * step * step +
                                            2.0 * fabs(x * step) * dh <=
                                        2e-17 * dh * b))) {
            *root = bn;
            *alpha_out = al;
            return SLEW_OK;
        }
        /* Bisect when a step leaves the bracket or fails to halve |h|:
         * where kappa_eff changes sign alpha turns steeply and Newton
         * steps can cycle between the ends of the bracket. */
        if (!(bn > lo && bn < hi) || fabs(h) > 0.5 * hprev)
            bn = 0.5 * (lo + hi);
        hprev = fabs(h);
        if (hi - lo <= 4.0 * DBL_EPSILON * hi) {
            *root = 0.5 * (lo + hi);
            *alpha_out = al;
            return SLEW_OK;
        }
        b = bn;
    }
    return SLEW_ERR_NOCONV;
}

/* Starting values for roots 1 to ROOT_FIT_N without hub inertia, from the
 * fits of tools/gen_root_fits.py (relative error below 2e-10, no
 * transcendental call): polynomials in x_i = (kappa - s_i) / (kappa + s_i).
 * All at once: the independent chains overlap in the processor. */
static void fit_guesses(double kappa, double guess[ROOT_FIT_N])
{
    double t[ROOT_FIT_N], x[ROOT_FIT_N], p[ROOT_FIT_N];
    for (int i = 0; i < ROOT_FIT_N; i++) {
        /* t = kappa / (kappa + s) directly: 1 + x would lose a tiny kappa. */
        t[i] = kappa / (kappa + root_fit_scale[i]);
        x[i] = 2.0 * t[i] - 1.0;
        p[i] = root_fit_coef[i][ROOT_FIT_DEG];
    }
    for (int k = ROOT_FIT_DEG - 1; k >= 0; k--)
        for (int i = 0; i < ROOT_FIT_N; i++)
            p[i] = p[i] * x[i] + root_fit_coef[i][k];
    for (int i = 1; i < ROOT_FIT_N; i++)
        guess[i] = p[i];
    double c2 = clamped_roots[1] * clamped_roots[1];
    guess[0] = sqrt(sqrt(c2 * c2 * t[0] * p[0])); /* c_1^4 t rho(x) */
}

/* Starting value for root i < PHASE_FROM with a hub inertia j > 0. */
static double inertia_guess(size_t i, double kappa, double j)
{
    if (i == 1) {
        /* The hub stiffness of the first interval, R(beta) = beta (sC - cS)
         * / (1 + cC), is within 2% of (lam / 3) / (1 - lam / c_1^4), lam =
         * beta^4, over (0, c_1): the root of kappa = R + j lam from this
         * model is a quadratic in lam, taken in its cancellation-free
         * form. */
        double c4 = clamped_roots[1] * clamped_roots[1];
        c4 *= c4;
        double qa = j / c4, qb = kappa / c4 + j + 1.0 / 3.0;
        double lam = 2.0 * kappa / (qb + sqrt(qb * qb - 4.0 * qa * kappa));
        return sqrt(sqrt(lam));
    }
    /* The asymptotic phase condition, exact up to sech beta. */
    double m = (double)(i - 1) * SLEW_PI_HI_;
    double al = 0.0, dal, d2al, x = m;
    for (int it = 0; it < 3; it++) {
        phase(x, kappa, j, &al, &dal, &d2al);
        x = m + al;
    }
    return x;
}

slew_status slew_eigen_roots_num_(const slew_bc_num_ *num, size_t n,
                                  double *beta, size_t stride)
{
    /* beta[i * stride]: lets slew_modes write into its structs in place. */
    if (num->payload)
        return slew_payload_roots_(num, n, beta, stride);
    char *base = (char *)beta;
#define ROOT_(i) (*(double *)(base + (i) * stride))
    if (num->clamped) {
        for (size_t i = 0; i < n; i++)
            ROOT_(i) = slew_clamped_root_(i + 1);
        return SLEW_OK;
    }
    double kappa = num->kappa, j = num->j;
    /* The first roots in their brackets (c_(i-1), c_i). */
    size_t nbracket = j == 0.0 ? ROOT_FIT_N : PHASE_FROM - 1;
    size_t nsmall = n < nbracket ? n : nbracket;
    double start[ROOT_FIT_N];
    if (j == 0.0)
        fit_guesses(kappa, start);
    for (size_t i = 1; i <= nsmall; i++) {
        double r = 0.0; /* kappa = 0: root 1 is the rigid mode */
        if (i > 1 || kappa > 0.0) {
            double x0 = j == 0.0 ? start[i - 1] : inertia_guess(i, kappa, j);
            slew_status st =
                solve_bracket(slew_clamped_root_(i - 1), slew_clamped_root_(i),
                              (i % 2) ? -1 : 1, x0, kappa, j, &r);
            if (st != SLEW_OK)
                return st;
        }
        ROOT_(i - 1) = r;
    }
    /* Phase roots: start each from the phase extrapolated linearly from
     * the two previous roots (alpha varies as 1/beta). */
    double al1 = 0.0, al2 = 0.0;
    if (n > nbracket) {
        double x = (double)nbracket * SLEW_PI_HI_, d, d2;
        phase(x + 0.7, kappa, j, &al1, &d, &d2);
        al2 = al1;
    }
    for (size_t i = nbracket + 1; i <= n; i++) {
        double guess = 2.0 * al1 - al2, al, r;
        if (!(guess > -1.5707963267948966 && guess < 1.5707963267948966))
            guess = al1;
        slew_status st = solve_phase(i, kappa, j, guess, &r, &al);
        if (st != SLEW_OK)
            return st;
        ROOT_(i - 1) = r;
        al2 = al1;
        al1 = al;
    }
#undef ROOT_
    return SLEW_OK;
}

slew_status slew_eigen_roots(const slew_bc *bc, size_t n, double *beta)
{
    slew_bc_num_ num;
    slew_status st = slew_bc_reduce_(bc, &num);
    if (st != SLEW_OK)
        return st;
    if (!beta || n == 0)
        return SLEW_ERR_ARG;
    if (n > SLEW_MAX_MODES)
        return SLEW_ERR_RANGE;
    return slew_eigen_roots_num_(&num, n, beta, sizeof(double));
}

slew_status slew_eigen_count(const slew_bc *bc, double b, size_t *count)
{
    slew_bc_num_ num;
    slew_status st = slew_bc_reduce_(bc, &num);
    if (st != SLEW_OK)
        return st;
    if (!count || isnan(b) || b < 0.0 || isinf(b))
        return SLEW_ERR_ARG;
    if (b > 1e15) /* the count would not fit the clamped-root formula */
        return SLEW_ERR_RANGE;
    if (num.payload) {
        *count = slew_payload_count_(&num, b);
        return SLEW_OK;
    }
    /* Nc(b): clamped-free roots below b. */
    size_t k;
    if (b <= clamped_roots[NTABLE - 1]) {
        k = 0;
        while (k + 1 < NTABLE && clamped_roots[k + 1] < b)
            k++;
    } else {
        k = (size_t)floor(b / SLEW_PI_HI_ + 0.5);
        while (k > 0 && !(slew_clamped_root_(k) < b))
            k--;
        while (slew_clamped_root_(k + 1) < b)
            k++;
    }
    if (num.clamped || b == 0.0) {
        *count = k;
        return SLEW_OK;
    }
    if (k == 0 && num.kappa == 0.0) {
        /* K = -j b^4 - R(b) < 0 on (0, c_1): only the rigid mode, whose
         * f underflows to 0 for tiny b. */
        *count = 1;
        return SLEW_OK;
    }
    /* Sign of K = kappa_eff - R from the characteristic function f:
     * f = -(1 + c C) K, and sign(1 + c C) = (-1)^k between roots. */
    double g[4];
    charfun(b, num.kappa, num.j, g);
    int neg_k; /* K < 0 */
    if (k % 2 == 0)
        neg_k = g[0] > 0;
    else
        neg_k = g[0] < 0;
    *count = k + (size_t)neg_k;
    return SLEW_OK;
}
