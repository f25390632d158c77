/* Eigenvalues of the beam with a tip payload (mass MU at offset C beyond
 * the tip, rotary inertia IOTA about its centre of mass) and any hub
 * condition (docs/physics.md §16).  The payload-free conditions keep their
 * own faster solver (src/eigen.c); this path is general.
 *
 * Counting (Wittrick-Williams).  The beam is one element whose unlocked end
 * freedoms are the hub rotation theta0 (unless clamped) and the tip
 * displacement w1 and rotation theta1.  Its dynamic stiffness matrix K(beta)
 * (d^T K d = [phi'' phi' - phi''' phi]_0^1 for the exact shape with end
 * values d) plus the hub's kappa - j beta^4 on theta0 and the payload's
 * -beta^4 [[MU, MU C], [MU C, IOTA + MU C^2]] on (w1, theta1) is the
 * system's; the number of eigenvalues below beta is
 *     count(beta) = J0(beta) + neg(K_total(beta)),
 * J0 the number of clamped-clamped roots (1 - cos cosh = 0) below beta, the
 * eigenvalues with every end freedom locked (hub and payload add no
 * freedom of their own).  Every entry of K is a ratio over 1 - cC with
 * numerators of size cosh beta; above beta = 2 they are divided by cosh
 * (nothing overflows) and, as the inertia of a matrix does not change under
 * congruence, by powers of beta (D K D, D = diag(beta^-1/2, beta^-3/2,
 * beta^-1/2)), and the whole matrix is multiplied by the scaled
 * denominator sech - cos (whose sign is (-1)^J0): no pole is ever divided
 * by.  A heavy payload's tip freedoms are moved to its own (P = w1 +
 * C theta1, theta1), where its mass is diagonal (another congruence).  The
 * inertia comes from a symmetric elimination with complete pivoting.  Up
 * to beta = 2 the Krylov power series replace the cosh forms;
 * there, for a hub that can rotate, the hub freedom is condensed
 * analytically instead (count = clamped-hub count + [kappa_eff - R_p < 0],
 * R_p the hub moment per unit rotation of the pinned beam with its payload,
 * from series of positive terms) because the 3x3 matrix of a soft hub is
 * nearly singular there (the rigid rotation) and its small eigenvalue
 * would be lost to rounding.
 *
 * Isolating and solving.  The count at the points m pi (far from every
 * clamped-clamped pole, (k + 1/2) pi asymptotically) brackets the roots;
 * an interval that holds more than one is split by the count until root i
 * sits alone in (lo, hi).  It is then solved by Brent's method on a
 * determinant that changes sign only at eigenvalues: the 4x4 boundary
 * matrix of phi = A cos(beta eta) + B sin(beta eta) + F e^(-beta eta) +
 * E e^(-beta xi) (eta = 1 - xi; every entry bounded, each row divided by a
 * positive scale), or below beta = 1, where those four functions are nearly
 * dependent, the 2x2 or 3x3 matrix of the Krylov shape a1 W1 + a2 W2 +
 * a3 W3. */
#include <float.h>
#include <math.h>

#include "beam_internal.h"

/* Clamped-clamped roots of 1 - cos b cosh b = 0 (mpmath, 40 digits); from
 * k = 13 on (k + 1/2) pi to within 2e-20 relative. */
static const double cc_roots[] = {
    0.0,
    4.73004074486270402602,
    7.85320462409583755648,
    10.9956078380016709067,
    14.1371654912574641771,
    17.2787596573994814381,
    20.4203522456260610909,
    23.5619449020404550754,
    26.7035375555081862484,
    29.845130209103254267,
    32.9867228626928195615,
    36.1283155162826226504,
    39.2699081698724154632,
};
#define CC_TABLE (sizeof cc_roots / sizeof cc_roots[0])

static double cc_root(size_t k)
{
    if (k < CC_TABLE)
        return cc_roots[k];
    double h = (double)k + 0.5;
    return h * SLEW_PI_HI_ + h * SLEW_PI_LO_;
}

/* J0(b): clamped-clamped roots strictly below b. */
static size_t cc_below(double b)
{
    size_t k = 0;
    if (b <= cc_roots[CC_TABLE - 1]) {
        while (k + 1 < CC_TABLE && cc_roots[k + 1] < b)
            k++;
        return k;
    }
    k = (size_t)floor(b / SLEW_PI_HI_);
    while (k > 0 && !(cc_root(k) < b))
        k--;
    while (cc_root(k + 1) < b)
        k++;
    return k;
}

/* Negative and positive eigenvalues of the symmetric n x n matrix a (n <=
 * 3; only the upper triangle is read) by symmetric elimination with
 * complete pivoting (Bunch-Parlett): a 1x1 pivot on the largest diagonal
 * entry when it is at least 0.64 of the largest off-diagonal one, else a
 * 2x2 pivot on that off-diagonal pair, which then has one eigenvalue of
 * each sign.  Sylvester's law of inertia gives the rest. */
static void inertia(int n, double a[3][3], int *neg, int *pos)
{
    int act[3] = {0, 1, 2}, m = n;
    *neg = *pos = 0;
    for (int i = 0; i < n; i++)
        for (int k = i + 1; k < n; k++)
            a[k][i] = a[i][k];
    while (m > 0) {
        int p = 0, oi = 0, oj = 1;
        double dmax = -1.0, omax = 0.0;
        for (int u = 0; u < m; u++) {
            double v = fabs(a[act[u]][act[u]]);
            if (v > dmax) {
                dmax = v;
                p = u;
            }
            for (int w = u + 1; w < m; w++) {
                double o = fabs(a[act[u]][act[w]]);
                if (o > omax) {
                    omax = o;
                    oi = u;
                    oj = w;
                }
            }
        }
        if (dmax >= 0.6404 * omax) {
            int ip = act[p];
            double d = a[ip][ip];
            if (d == 0.0)
                return; /* the rest is exactly zero */
            *neg += d < 0.0;
            *pos += d > 0.0;
            act[p] = act[m - 1];
            m--;
            for (int u = 0; u < m; u++)
                for (int w = 0; w < m; w++)
                    a[act[u]][act[w]] -= a[act[u]][ip] * a[ip][act[w]] / d;
            continue;
        }
        int i = act[oi], j = act[oj];
        double det = a[i][i] * a[j][j] - a[i][j] * a[i][j]; /* < 0 */
        *neg += 1;
        *pos += 1;
        if (m == 3) {
            int k = act[3 - oi - oj];
            double s = a[k][k] - (a[k][i] * a[k][i] * a[j][j] -
                                  2.0 * a[k][i] * a[k][j] * a[i][j] +
                                  a[k][j] * a[k][j] * a[i][i]) /
                                     det;
            *neg += s < 0.0;
            *pos += s > 0.0;
        }
        return;
    }
}

/* Krylov values W_k(1) = sum lam^n / (4n + k)!, k = 0..3 (positive). */
static void krylov_tip(double lam, double w[4])
{
    for (int k = 0; k < 4; k++)
        w[k] = slew_krylov_sum_(lam, k, SLEW_PAYLOAD_SERIES_TERMS_);
}

void slew_payload_series_rows_(double lam, const slew_bc_num_ *num,
                               double sh[3], double mo[3])
{
    double w[4];
    krylov_tip(lam, w);
    double mu = num->tip_mass, io = num->tip_inertia, cc = num->tip_offset;
    /* Column k: phi = W_k (k = 1, 2, 3); phi, phi', phi'', phi''' at 1. */
    double v0[3] = {w[1], w[2], w[3]};
    double v1[3] = {w[0], w[1], w[2]};
    double v2[3] = {lam * w[3], w[0], w[1]};
    double v3[3] = {lam * w[2], lam * w[3], w[0]};
    /* The moment row is taken about the payload's centre, moment + C
     * shear: phi'' + C phi''' = lam IOTA phi', free of MU (which can
     * dwarf the beam's terms). */
    for (int k = 0; k < 3; k++) {
        double pay = v0[k] + cc * v1[k]; /* payload point displacement */
        sh[k] = v3[k] + mu * lam * pay;
        mo[k] = v2[k] + cc * v3[k] - lam * io * v1[k];
    }
}

void slew_payload_exp_rows_(double b, const slew_bc_num_ *num,
                            double m[4][4])
{
    double s = sin(b), c = cos(b), q = exp(-b), lam = b * b * b * b;
    double mu = num->tip_mass, io = num->tip_inertia, cc = num->tip_offset;
    /* Values per coefficient (A, B, F, E), derivatives divided by b^k. */
    const double p0[4] = {c, s, q, 1.0};
    const double p1[4] = {s, -c, q, -1.0};
    const double p2[4] = {-c, -s, q, 1.0};
    const double t0[4] = {1.0, 0.0, 1.0, q};
    const double t1[4] = {0.0, -1.0, 1.0, -q};
    const double t2[4] = {-1.0, 0.0, 1.0, q};
    const double t3[4] = {0.0, 1.0, 1.0, -q};
    double keff = num->kappa - num->j * lam;
    double hw = 1.0 / (b + fabs(keff));
    /* Shear phi''' + MU b^4 (phi + C phi') = 0 and the moment about the
     * payload's centre, phi'' + C phi''' - b^4 IOTA phi' = 0 (moment + C
     * shear: free of MU, which can dwarf the beam's terms), divided by
     * b^3 and b^2 and then by the sum of their coefficients' sizes. */
    double a1 = mu * b, a2 = mu * cc * b * b;
    double sw = 1.0 / (1.0 + a1 + fabs(a2));
    double m1 = cc * b, m2 = io * b * b * b;
    double mw = 1.0 / (1.0 + fabs(m1) + m2);
    for (int k = 0; k < 4; k++) {
        m[0][k] = p0[k];
        m[1][k] = num->clamped ? p1[k] : (b * p2[k] - keff * p1[k]) * hw;
        m[2][k] = (t3[k] + a1 * t0[k] + a2 * t1[k]) * sw;
        m[3][k] = (t2[k] + m1 * t3[k] - m2 * t1[k]) * mw;
    }
}

/* Determinant of a 4x4 matrix by Gaussian elimination with partial
 * pivoting. */
static double det4(double a[4][4])
{
    double det = 1.0;
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++)
            if (fabs(a[i][k]) > fabs(a[p][k]))
                p = i;
        if (a[p][k] == 0.0)
            return 0.0;
        if (p != k) {
            for (int j = 0; j < 4; j++) {
                double t = a[k][j];
                a[k][j] = a[p][j];
                a[p][j] = t;
            }
            det = -det;
        }
        det *= a[k][k];
        for (int i = k + 1; i < 4; i++) {
            double f = a[i][k] / a[k][k];
            for (int j = k + 1; j < 4; j++)
                a[i][j] -= f * a[k][j];
        }
    }
    return det;
}

/* A function of beta that changes sign exactly at the eigenvalues, from
 * the Krylov series (series, for beta <= SLEW_PAYLOAD_SERIES_BELOW_) or
 * the exponential form: the two differ by a factor of either sign, so a
 * root is solved with one of them throughout. */
static double payload_charfun(double b, const slew_bc_num_ *num, int series)
{
    if (series) {
        double lam = b * b * b * b, sh[3], mo[3];
        slew_payload_series_rows_(lam, num, sh, mo);
        double dm = sh[1] * mo[2] - sh[2] * mo[1]; /* clamped hub: a1 = 0 */
        if (num->clamped)
            return dm;
        /* a2 = kappa_eff a1: the 3x3 determinant with the hub row. */
        double keff = num->kappa - num->j * lam;
        double w = 1.0 / (1.0 + fabs(keff));
        return keff * w * dm + w * (sh[0] * mo[2] - sh[2] * mo[0]);
    }
    double m[4][4];
    slew_payload_exp_rows_(b, num, m);
    return det4(m);
}

/* The number of negative eigenvalues of the hub's condensed stiffness
 * kappa_eff - R_p (0 or 1) below beta = 2, and the clamped-hub part. */
static size_t count_series(double b, const slew_bc_num_ *num)
{
    double lam = b * b * b * b, x = -4.0 * lam;
    double mu = num->tip_mass, io = num->tip_inertia, cc = num->tip_offset;
    /* The tip block of K times 2 K4(x) > 0 (1 - cC = 4 lam K4(x)); for a
     * heavy payload in its own coordinates (see slew_payload_count_). */
    double k4 = 2.0 * slew_krylov_sum_(x, 4, 10);
    double ww = slew_krylov_sum_(x, 1, 10), wt = -slew_krylov_sum_(x, 2, 10),
           tt = 2.0 * slew_krylov_sum_(x, 3, 10);
    int own = mu * lam > 1.0;
    double ce = own ? cc : 0.0;
    double a[3][3] = {{0}};
    a[0][0] = ww - k4 * lam * mu;
    a[0][1] = wt - ce * ww - (own ? 0.0 : k4 * lam * mu * cc);
    a[1][1] = tt - ce * (2.0 * wt - ce * ww) -
              k4 * lam * (own ? io : io + mu * cc * cc);
    int neg, pos;
    inertia(2, a, &neg, &pos);
    size_t count = (size_t)neg;
    if (num->clamped)
        return count;
    /* R_p = a2 for a1 = 1 from the tip rows: a2 = num2 / dm. */
    double sh[3], mo[3];
    slew_payload_series_rows_(lam, num, sh, mo);
    double dm = sh[1] * mo[2] - sh[2] * mo[1];
    double num2 = sh[2] * mo[0] - sh[0] * mo[2];
    double keff = num->kappa - num->j * lam;
    double w = 1.0 / (1.0 + fabs(keff));
    double f = keff * w * dm - w * num2; /* (kappa_eff - R_p) dm w */
    if (f == 0.0 && num->kappa == 0.0)
        return count + 1; /* lam underflowed: the rigid mode is below */
    return count + (size_t)((f < 0.0) != (dm < 0.0) && f != 0.0 && dm != 0.0);
}

size_t slew_payload_count_(const slew_bc_num_ *num, double b)
{
    if (b == 0.0)
        return 0;
    if (b <= 2.0)
        return count_series(b, num);
    size_t j0 = cc_below(b);
    double s = sin(b), c = cos(b), eb = exp(-b), e = eb * eb;
    double d = 1.0 / (1.0 + e), t = (1.0 - e) * d, sg = 2.0 * eb * d;
    double dl = sg - c; /* (1 - cC) / cosh */
    double mu = num->tip_mass, io = num->tip_inertia, cc = num->tip_offset;
    double b2 = b * b;
    /* delta * D K D in the freedoms (theta0, w1, theta1).  When the
     * payload's mass term exceeds the beam's (MU beta > 1) the tip
     * freedoms are moved to the payload's own (P = w1 + C theta1,
     * theta1), where its mass is diagonal: a congruence, which keeps the
     * inertia, and no difference of the payload's large terms (the
     * elimination would subtract MU C^2 beta^3 terms); for a light one
     * that transformation would only scale the beam's terms by (C beta)^2
     * and their rounding with them. */
    double n01 = -(1.0 - c * sg), n02 = t - s * sg;
    double nww = s + c * t, nwt = -s * t, ntt = s - c * t;
    int own = mu * b > 1.0;
    double cb = own ? cc * b : 0.0;
    double keff = num->clamped ? 0.0 : (num->kappa - num->j * b2 * b2) / b;
    double a[3][3];
    a[0][0] = ntt + dl * keff;
    a[0][1] = n01;
    a[0][2] = n02 - cb * n01;
    a[1][1] = nww - dl * mu * b;
    a[1][2] = nwt - cb * nww - (own ? 0.0 : dl * mu * cc * b2);
    a[2][2] = ntt - cb * (2.0 * nwt - cb * nww) -
              dl * (own ? io : io + mu * cc * cc) * b2 * b;
    int neg, pos;
    if (num->clamped) {
        double t2[3][3] = {{a[1][1], a[1][2], 0}, {0, a[2][2], 0}, {0}};
        inertia(2, t2, &neg, &pos);
    } else {
        inertia(3, a, &neg, &pos);
    }
    return j0 + (size_t)((j0 % 2) ? pos : neg);
}

/* Brent's method on (a, b) for the sign-changing payload_charfun. */
static slew_status brent(double a, double b, const slew_bc_num_ *num,
                         double *root)
{
    int series = b <= SLEW_PAYLOAD_SERIES_BELOW_;
    double fa = payload_charfun(a, num, series),
           fb = payload_charfun(b, num, series);
    if (fa == 0.0) {
        *root = a;
        return SLEW_OK;
    }
    if (fb == 0.0 || (fa > 0) == (fb > 0)) {
        /* No sign change: the root lies within rounding of an end. */
        *root = fabs(fa) < fabs(fb) ? a : b;
        return SLEW_OK;
    }
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0) == (fc > 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        double tol = 2.0 * DBL_EPSILON * fabs(b) + 1e-300;
        double m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0) {
            *root = b;
            return SLEW_OK;
        }
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double p, q, r, s = fb / fa;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        fb = payload_charfun(b, num, series);
    }
    return SLEW_ERR_NOCONV;
}

slew_status slew_payload_roots_(const slew_bc_num_ *num, size_t n,
                                double *beta, size_t stride)
{
    char *base = (char *)beta;
#define ROOT_(i) (*(double *)(base + (i) * stride))
    size_t i = 1;
    double lo = 0.0;  /* a point with lo_cnt roots below it */
    size_t lo_cnt = 0;
    if (!num->clamped && num->kappa == 0.0) {
        ROOT_(0) = 0.0; /* the rigid mode: below every beta > 0 */
        i = 2;
        lo_cnt = 1;
    }
    double spare = 0.0; /* a point with spare_cnt > i - 1 roots below */
    size_t spare_cnt = 0;
    size_t m = 0; /* grid index: the count at m pi */
    while (i <= n) {
        double hi;
        size_t hi_cnt;
        if (spare_cnt >= i && spare > lo) {
            hi = spare;
            hi_cnt = spare_cnt;
        } else {
            /* Root i < c_i < i pi (a payload only lowers the roots of the
             * same hub): the grid search ends by m = i. */
            if ((double)m * SLEW_PI_HI_ <= lo)
                m = (size_t)floor(lo / SLEW_PI_HI_);
            for (;;) {
                m++;
                hi = (double)m * SLEW_PI_HI_ + (double)m * SLEW_PI_LO_;
                hi_cnt = slew_payload_count_(num, hi);
                if (hi_cnt >= i)
                    break;
                lo = hi;
                lo_cnt = hi_cnt;
                if (m > i + 3)
                    return SLEW_ERR_NOCONV;
            }
        }
        /* Split until root i is alone in (lo, hi); 0.382 keeps the points
         * off the poles (m + 1/2) pi. */
        while (!(lo_cnt == i - 1 && hi_cnt == i) &&
               hi - lo > 4.0 * DBL_EPSILON * hi) {
            double mid = lo + 0.381966 * (hi - lo);
            size_t c = slew_payload_count_(num, mid);
            if (c >= i) {
                if (hi_cnt > i) {
                    spare = hi;
                    spare_cnt = hi_cnt;
                }
                hi = mid;
                hi_cnt = c;
            } else {
                lo = mid;
                lo_cnt = c;
            }
        }
        if (!(lo_cnt == i - 1 && hi_cnt == i)) {
            /* Not separable in double precision (a multiple root or
             * roots within rounding): each gets the point. */
            for (; i <= hi_cnt && i <= n; i++)
                ROOT_(i - 1) = 0.5 * (lo + hi);
            lo = hi;
            lo_cnt = hi_cnt;
            continue;
        }
        /* A root far below hi (the first root of a soft spring, beta^4 ~
         * kappa / J, J the rigid inertia about the hub): narrow the
         * bracket by the count in geometric steps first, as f ~ J beta^4
         * - kappa is far from linear there. */
        double a = lo, b = hi;
        if (a < 1e-3 * b) {
            double cc1 = 1.0 + num->tip_offset;
            double jt = 1.0 / 3.0 + num->j + num->tip_inertia +
                        num->tip_mass * cc1 * cc1;
            double est = sqrt(sqrt(num->kappa / jt));
            if (est > 2.0 * a && 2.0 * est < b) {
                if (slew_payload_count_(num, 0.5 * est) < i)
                    a = 0.5 * est;
                if (slew_payload_count_(num, 2.0 * est) >= i)
                    b = 2.0 * est;
            }
            while (a < 1e-3 * b) {
                double mid = a == 0.0 ? 1e-3 * b : sqrt(a * b);
                if (slew_payload_count_(num, mid) >= i)
                    b = mid;
                else
                    a = mid;
            }
        }
        /* Never solve across the change of form of payload_charfun. */
        double sb = SLEW_PAYLOAD_SERIES_BELOW_;
        if (a < sb && sb < b) {
            if (slew_payload_count_(num, sb) >= i)
                b = sb;
            else
                a = sb;
        }
        double r;
        slew_status st = brent(a, b, num, &r);
        if (st != SLEW_OK)
            return st;
        ROOT_(i - 1) = r;
        lo = hi;
        lo_cnt = hi_cnt;
        i++;
    }
#undef ROOT_
    return SLEW_OK;
}
