/* Mode shapes of the free-tip beam, stable for every mode number, and the
 * modal quantities from closed forms (docs/physics.md §6, §7).
 *
 * Shapes.  The textbook form A sin + B cos + C sinh + D cosh cancels once
 * cosh(beta xi) dwarfs the mode.  Here
 *     phi(xi) = A cos(beta eta) + B sin(beta eta) + F e^(-beta eta)
 *             + E e^(-beta xi),       eta = 1 - xi,
 * every term bounded by its coefficient on [0, 1].  The free tip
 * (phi'' = phi''' = 0 at xi = 1) gives F = A - q E, B = -A + 2 q E with
 * q = e^(-beta); phi(0) = 0 gives A (c - s + q) + E (1 + 2 q s - q^2) = 0,
 * c, s = cos, sin beta.  Taking A = 1 + 2 q s - q^2 (>= 0.129 for beta >= 1)
 * needs no cancelling difference; the hub moment condition holds because
 * beta is a root.  The tip value is phi(1) = A + F + q E = 2 A.
 *
 * For beta < 1 (only the first root of a soft spring) these four functions
 * are nearly dependent, and the shape is written in the Krylov power series
 * phi = p1 W1 + p2 W2 + p3 W3, W_k = sum (beta xi)^(4n+k) / (4n+k)! / beta^k,
 * whose terms are all positive: no cancellation for any small beta.
 *
 * Norms.  For phi'''' = beta^4 phi, phi(0) = 0, free tip:
 *     int phi^2 = phi(1)^2 / 4 + phi'(0) phi''(0) / (4 beta^4),
 *     int xi phi = phi''(0) / beta^4,
 * and phi''(0) = kappa_eff phi'(0), kappa_eff = kappa - j beta^4, so the
 * weighted norm int phi^2 + j phi'(0)^2 is
 *     phi(1)^2 / 4 + phi'(0)^2 (kappa / (4 beta^4) + 3 j / 4),
 * a sum of positive terms. */
#include <math.h>

#include "beam_internal.h"

enum { KIND_EXP = 0, KIND_SERIES = 1, KIND_RIGID = 2 };

/* Terms of the Krylov series: for z = lambda xi^4 <= 1 the 8th term is
 * below 1/(28)! ~ 3e-30. */
#define SERIES_TERMS 8

/* beta below which the series form is used. */
#define SERIES_BELOW 1.0

/* The mode's hub values p1 = phi'(0) / beta and p2 = phi''(0) / beta^2 in
 * the exponential form: directly from the coefficients (absolute error
 * e ~ 4e-16 beta, mostly from the rounding of beta) or one from the other
 * through the hub condition phi''(0) = kappa_eff phi'(0), whichever is
 * more accurate: that is the way to a small phi'(0) for a stiff hub and to
 * a small phi''(0) for a soft one.  kappa_eff = kappa - j lam itself
 * carries an error ~1.1e-16 (kappa + j lam), which rules the hub condition
 * out where a heavy hub cancels a stiff spring. */
static void hub_values(double b, double lam, const slew_bc_num_ *num,
                       const double k[4], double s, double c, double q,
                       double *p1o, double *p2o)
{
    double A = k[0], B = k[1], F = k[2], E = k[3];
    double p1 = A * s - B * c + F * q - E;
    double p2 = -A * c - B * s + F * q + E;
    if (num->clamped) {
        p1 = 0.0;
    } else {
        double kappa = num->kappa, j = num->j;
        double keff = kappa - j * lam;
        double ek = 0.3 * (kappa + j * lam) / b; /* err(keff) / e */
        double ak = fabs(keff);
        if (b + ek * fabs(p1) < ak)
            p1 = b * p2 / keff;
        else if (ak + ek * fabs(p1) < b)
            p2 = keff * p1 / b;
    }
    *p1o = p1;
    *p2o = p2;
}

/* The rigid rotation phi = a xi (beta = 0, kappa = 0), normalized with the
 * hub inertia and the payload. */
static void rigid_mode(const slew_bc_num_ *num, slew_mode *m)
{
    double a;
    if (num->payload) {
        double cc = 1.0 + num->tip_offset;
        double tipj = num->tip_mass * cc * cc + num->tip_inertia;
        a = 1.0 / sqrt(1.0 / 3.0 + num->j + tipj);
        m->inertia = a * (1.0 / 3.0 + tipj);
    } else {
        a = sqrt(3.0 / (1.0 + 3.0 * num->j)); /* int a^2 xi^2 + j a^2 = 1 */
        m->inertia = a / 3.0;
    }
    m->kind_ = KIND_RIGID;
    m->coef_[0] = a;
    m->slope0 = a;
    m->tip = a;
    m->tip_slope = a;
}

/* int_0^1 W_i W_j dxi, i, j = 1..3, for the Krylov functions of lam:
 * sum over n, m of lam^(n+m) / ((4n+i)! (4m+j)! (4n+4m+i+j+1)), all terms
 * positive. */
static void series_gram(double lam, double g[3][3])
{
    for (int i = 1; i <= 3; i++) {
        for (int j = i; j <= 3; j++) {
            double acc = 0.0;
            for (int n = SERIES_TERMS - 1; n >= 0; n--) {
                double row = 0.0;
                for (int mm = SERIES_TERMS - 1; mm >= 0; mm--)
                    row = row * lam + slew_inv_fact_[4 * mm + j] /
                                          (double)(4 * n + 4 * mm + i + j + 1);
                acc = acc * lam + slew_inv_fact_[4 * n + i] * row;
            }
            g[i - 1][j - 1] = g[j - 1][i - 1] = acc;
        }
    }
}

/* int_0^1 u_a u_b dxi for u = (cos b eta, sin b eta, e^(-b eta),
 * e^(-b xi)), eta = 1 - xi, in closed form (s, c = sin, cos b; q = e^-b). */
static void exp_gram(double b, double s, double c, double q, double g[4][4])
{
    double h = 0.5 / b;
    g[0][0] = 0.5 + s * c * h;
    g[1][1] = 0.5 - s * c * h;
    g[0][1] = s * s * h;
    g[2][2] = g[3][3] = (1.0 - q * q) * h;
    g[2][3] = q;
    g[0][2] = (1.0 + q * (s - c)) * h;
    g[1][2] = (1.0 - q * (s + c)) * h;
    g[0][3] = (c + s - q) * h;
    g[1][3] = (s - c + q) * h;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < i; j++)
            g[i][j] = g[j][i];
}

/* The null vector of the 3 x 4 matrix of the rows of r other than drop:
 * its signed 3 x 3 minors. */
static void cofactor_vector(double r[4][4], int drop, double v[4])
{
    int rows[3], n = 0;
    for (int i = 0; i < 4; i++)
        if (i != drop)
            rows[n++] = i;
    for (int col = 0; col < 4; col++) {
        double t[3][3];
        for (int i = 0; i < 3; i++)
            for (int cj = 0, jj = 0; cj < 4; cj++)
                if (cj != col)
                    t[i][jj++] = r[rows[i]][cj];
        double d = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) -
                   t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
                   t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
        v[col] = (col % 2) ? -d : d;
    }
}

/* A mode with a tip payload.  The norm is int phi^2 + j phi'(0)^2 + MU P^2
 * + IOTA phi'(1)^2, P = phi(1) + C phi'(1).  The payload-free identity for
 * int phi^2 (a sum of positive terms) picks up tip terms of either sign
 * with a payload, so int phi^2 is taken as the quadratic form of the
 * closed-form Gram matrix of the functions of the shape instead: for
 * beta >= 1 its diagonal (1/2, 1/2, ~1/(2 beta), ~1/(2 beta)) dominates,
 * and below, the Krylov series have positive terms only.  The modal
 * inertia about the hub is phi''(0) / beta^4 exactly (the hub moment
 * balances the inertia forces of beam and payload; docs/physics.md §16):
 * one term, no cancellation. */
static slew_status payload_mode(double b, const slew_bc_num_ *num,
                                slew_mode *m)
{
    double lam = b * b * b * b, j = num->j;
    double mu = num->tip_mass, io = num->tip_inertia, cc = num->tip_offset;
    double tip, slope1, slope0, norm2, inertia;
    int ncoef;
    if (b < SLEW_PAYLOAD_SERIES_BELOW_) {
        double sh[3], mo[3], a[3];
        slew_payload_series_rows_(lam, num, sh, mo);
        if (num->clamped) {
            /* a1 = 0; (a2, a3) from the larger tip row. */
            int r = hypot(sh[1], sh[2]) >= hypot(mo[1], mo[2]);
            a[0] = 0.0;
            a[1] = r ? sh[2] : mo[2];
            a[2] = r ? -sh[1] : -mo[1];
        } else {
            /* a1 = 1 and (a2, a3) from the tip rows: a2 = phi''(0), the
             * hub moment of the pinned beam with its payload, is taken
             * from the tip, not from kappa - j lam (which cancels for a
             * heavy hub on a soft spring). */
            double dm = sh[1] * mo[2] - sh[2] * mo[1];
            a[0] = 1.0;
            a[1] = (sh[2] * mo[0] - sh[0] * mo[2]) / dm;
            a[2] = (sh[0] * mo[1] - sh[1] * mo[0]) / dm;
        }
        double w[4];
        for (int k = 0; k < 4; k++)
            w[k] = slew_krylov_sum_(lam, k, SERIES_TERMS);
        tip = a[0] * w[1] + a[1] * w[2] + a[2] * w[3];
        slope1 = a[0] * w[0] + a[1] * w[1] + a[2] * w[2];
        slope0 = a[0];
        double g[3][3];
        series_gram(lam, g);
        norm2 = 0.0;
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++)
                norm2 += a[r] * g[r][k] * a[k];
        inertia = a[1] / lam;
        m->kind_ = KIND_SERIES;
        for (int k = 0; k < 3; k++)
            m->coef_[k] = a[k];
        ncoef = 3;
        m->coef_[3] = lam;
    } else {
        /* Null vector of phi(0) = 0 and the two tip rows (cofactors); the
         * hub condition holds because beta is a root, and is not used, as
         * kappa - j lam can cancel.  Should those three rows be nearly
         * dependent (a payload that pins the tip where a mode has a
         * node), the best of the other triples is taken. */
        double r[4][4];
        slew_payload_exp_rows_(b, num, r);
        double k[4] = {0, 0, 0, 0}, best = -1.0;
        for (int skip = 1; skip < 5; skip++) {
            int drop = skip % 4; /* the hub row first */
            double v[4], size = 0.0;
            cofactor_vector(r, drop, v);
            for (int i = 0; i < 4; i++)
                size = fmax(size, fabs(v[i]));
            if (size > best) {
                best = size;
                for (int i = 0; i < 4; i++)
                    k[i] = v[i];
            }
            if (best > 1e-3)
                break;
        }
        double s = sin(b), c = cos(b), q = exp(-b);
        double p1, p2;
        hub_values(b, lam, num, k, s, c, q, &p1, &p2);
        tip = k[0] + k[2] + q * k[3];
        slope1 = b * (-k[1] + k[2] - q * k[3]);
        slope0 = b * p1;
        double g[4][4];
        exp_gram(b, s, c, q, g);
        norm2 = 0.0;
        for (int i = 0; i < 4; i++)
            for (int jj = 0; jj < 4; jj++)
                norm2 += k[i] * g[i][jj] * k[jj];
        inertia = p2 / (b * b);
        m->kind_ = KIND_EXP;
        for (int i = 0; i < 4; i++)
            m->coef_[i] = k[i];
        ncoef = 4;
    }
    double pay = tip + cc * slope1;
    norm2 += j * slope0 * slope0 + mu * pay * pay + io * slope1 * slope1;
    if (!(norm2 > 0.0) || !isfinite(norm2))
        return SLEW_ERR_ILLCOND; /* no shape found: never a NaN mode */
    double sgn = (tip > 0.0 || (tip == 0.0 && slope1 > 0.0)) ? 1.0 : -1.0;
    double sc = sgn / sqrt(norm2);
    for (int i = 0; i < ncoef; i++)
        m->coef_[i] *= sc;
    m->slope0 = slope0 * sc + 0.0; /* no -0 for clamped */
    m->tip = tip * sc;
    m->tip_slope = slope1 * sc;
    m->inertia = inertia * sc + 0.0; /* no -0 for pinned */
    return SLEW_OK;
}

static slew_status mode_from_root(double b, const slew_bc_num_ *num,
                                  slew_mode *m)
{
    double kappa = num->kappa, j = num->j;
    for (int k = 0; k < 8; k++)
        m->coef_[k] = 0.0;
    m->beta = b;
    m->omega = b * b;
    if (b == 0.0) {
        rigid_mode(num, m);
        return SLEW_OK;
    }
    if (num->payload)
        return payload_mode(b, num, m);
    double lam = b * b * b * b;
    if (b < SERIES_BELOW && !num->clamped) {
        /* At the root kappa_eff = R(beta) = beta (sC - cS) / (1 + cC); its
         * series has positive terms only, whereas kappa - j lam cancels
         * when a heavy hub (large j) meets a soft spring. */
        double r = 4.0 * slew_krylov_sum_(-4.0 * lam, 3, SERIES_TERMS) /
                   (1.0 + slew_krylov_sum_(-4.0 * lam, 0, SERIES_TERMS));
        double keff = r * lam; /* r = kappa_eff / lam ~ 1/3 */
        double u0 = slew_krylov_sum_(lam, 0, SERIES_TERMS);
        double u1 = slew_krylov_sum_(lam, 1, SERIES_TERMS);
        double u2 = slew_krylov_sum_(lam, 2, SERIES_TERMS);
        double u3 = slew_krylov_sum_(lam, 3, SERIES_TERMS);
        /* phi'(0) = 1, phi''(0) = kappa_eff, phi'''(0) from phi''(1) = 0. */
        double p3 = -(lam * u3 + keff * u0) / u1;
        double tip = u1 + keff * u2 + p3 * u3;
        /* kappa / (4 lam) + 3 j / 4 = r / 4 + j */
        double norm2 = 0.25 * tip * tip + 0.25 * r + j;
        double sc = (tip > 0 ? 1.0 : -1.0) / sqrt(norm2);
        m->kind_ = KIND_SERIES;
        m->coef_[0] = sc;
        m->coef_[1] = keff * sc;
        m->coef_[2] = p3 * sc;
        m->coef_[3] = lam;
        m->slope0 = sc;
        m->tip = tip * sc;
        m->tip_slope = (u0 + keff * u1 + p3 * u2) * sc;
        m->inertia = r * sc; /* phi''(0) / beta^4 */
        return SLEW_OK;
    }
    double s = sin(b), c = cos(b), q = exp(-b);
    double k[4];
    k[0] = 1.0 + 2.0 * q * s - q * q; /* A */
    k[3] = s - c - q;                 /* E */
    k[1] = -k[0] + 2.0 * q * k[3];    /* B */
    k[2] = k[0] - q * k[3];           /* F */
    double p1, p2;
    hub_values(b, lam, num, k, s, c, q, &p1, &p2);
    double norm2 = k[0] * k[0];
    if (!num->clamped)
        norm2 += 0.25 * (kappa * p1) * p1 / (b * b) +
                 0.75 * j * lam * p1 * p1 / (b * b);
    double sc = 1.0 / sqrt(norm2); /* A > 0 here: phi(1) = 2 A > 0 */
    m->kind_ = KIND_EXP;
    for (int i = 0; i < 4; i++)
        m->coef_[i] = k[i] * sc;
    m->slope0 = b * p1 * sc;
    m->tip = 2.0 * k[0] * sc;
    /* phi'(1) / beta = -B + F - q E = 2 A - 4 q E (free tip). */
    m->tip_slope = b * (2.0 * k[0] - 4.0 * q * k[3]) * sc;
    m->inertia = p2 * sc / (b * b) + 0.0; /* no -0 for pinned */
    return SLEW_OK;
}

slew_status slew_modes(const slew_bc *bc, size_t n, slew_mode *modes)
{
    slew_bc_num_ num;
    slew_status st = slew_bc_reduce_(bc, &num);
    if (st != SLEW_OK)
        return st;
    if (!modes || n == 0)
        return SLEW_ERR_ARG;
    if (n > SLEW_MAX_MODES)
        return SLEW_ERR_RANGE;
    st = slew_eigen_roots_num_(&num, n, &modes[0].beta, sizeof(slew_mode));
    if (st != SLEW_OK)
        return st;
    for (size_t i = 0; i < n; i++) {
        st = mode_from_root(modes[i].beta, &num, &modes[i]);
        if (st != SLEW_OK)
            return st;
    }
    return SLEW_OK;
}

slew_status slew_mode_from_root(const slew_bc *bc, double beta,
                                slew_mode *mode)
{
    slew_bc_num_ num;
    slew_status st = slew_bc_reduce_(bc, &num);
    if (st != SLEW_OK)
        return st;
    if (!mode || !(beta >= 0.0) || isinf(beta))
        return SLEW_ERR_ARG;
    return mode_from_root(beta, &num, mode);
}

/* W_k(xi) = xi^k sum_n (lam xi^4)^n / (4n+k)!, k = 0..3. */
static void series_w(double lam, double xi, double w[4])
{
    double x2 = xi * xi;
    double z = lam * x2 * x2;
    w[0] = slew_krylov_sum_(z, 0, SERIES_TERMS);
    w[1] = xi * slew_krylov_sum_(z, 1, SERIES_TERMS);
    w[2] = x2 * slew_krylov_sum_(z, 2, SERIES_TERMS);
    w[3] = x2 * xi * slew_krylov_sum_(z, 3, SERIES_TERMS);
}

void slew_mode_eval(const slew_mode *m, double xi, double d[4])
{
    const double *k = m->coef_;
    if (m->kind_ == KIND_RIGID) {
        d[0] = k[0] * xi;
        d[1] = k[0];
        d[2] = 0.0;
        d[3] = 0.0;
        return;
    }
    if (m->kind_ == KIND_SERIES) {
        double w[4], lam = k[3];
        series_w(lam, xi, w);
        d[0] = k[0] * w[1] + k[1] * w[2] + k[2] * w[3];
        d[1] = k[0] * w[0] + k[1] * w[1] + k[2] * w[2];
        d[2] = k[0] * lam * w[3] + k[1] * w[0] + k[2] * w[1];
        d[3] = k[0] * lam * w[2] + k[1] * lam * w[3] + k[2] * w[0];
        return;
    }
    double b = m->beta;
    double eta = 1.0 - xi;
    double ce = cos(b * eta), se = sin(b * eta);
    double e1 = exp(-b * eta), e0 = exp(-b * xi);
    double A = k[0], B = k[1], F = k[2], E = k[3];
    /* phi(0) = 0 holds exactly; the sum would leave ~1e-16. */
    d[0] = xi == 0.0 ? 0.0 : A * ce + B * se + F * e1 + E * e0;
    d[1] = b * (A * se - B * ce + F * e1 - E * e0);
    d[2] = b * b * (-A * ce - B * se + F * e1 + E * e0);
    d[3] = b * b * b * (-A * se + B * ce + F * e1 - E * e0);
}

void slew_mode_eval_many(const slew_mode *m, const double *xi, size_t np,
                         double *phi)
{
    const double *k = m->coef_;
    if (m->kind_ != KIND_EXP) {
        for (size_t i = 0; i < np; i++) {
            double d[4];
            slew_mode_eval(m, xi[i], d);
            phi[i] = d[0];
        }
        return;
    }
    double b = m->beta, A = k[0], B = k[1], F = k[2], E = k[3];
    if (b < 80.0) {
        /* Both exponentials matter somewhere: e^(-beta xi) = e^(-beta) /
         * e^(-beta eta) saves an exp per point (no underflow below 80). */
        double q = exp(-b);
        for (size_t i = 0; i < np; i++) {
            double be = b * (1.0 - xi[i]);
            double e1 = exp(-be);
            double v = A * cos(be) + B * sin(be) + F * e1 + E * (q / e1);
            phi[i] = xi[i] == 0.0 ? 0.0 : v;
        }
        return;
    }
    for (size_t i = 0; i < np; i++) {
        double be = b * (1.0 - xi[i]);
        double v = A * cos(be) + B * sin(be);
        /* e^-40 * |coef| < 1e-17: below the rounding of v. */
        if (be < 40.0)
            v += F * exp(-be);
        if (b * xi[i] < 40.0)
            v += E * exp(-b * xi[i]);
        phi[i] = xi[i] == 0.0 ? 0.0 : v;
    }
}

/* Points per block of the grid recurrence: the rotation and the two
 * exponential factors gain ~2 ulp per step, so 16 steps keep phi within
 * ~1e-14 of the direct evaluation; each block restarts from sincos/exp. */
#define GRID_BLOCK 16

void slew_mode_eval_grid(const slew_mode *m, size_t np, double *phi)
{
    if (np == 0)
        return;
    if (np == 1) {
        phi[0] = 0.0; /* xi_0 = 0 */
        return;
    }
    double h = 1.0 / (double)(np - 1);
    double b = m->beta, d = b * h;
    if (m->kind_ != KIND_EXP || d > 1.0) {
        /* Coarse grid or low mode: the direct path per point. */
        for (size_t k = 0; k < np; k++) {
            double x = k == np - 1 ? 1.0 : (double)k * h;
            slew_mode_eval_many(m, &x, 1, &phi[k]);
        }
        return;
    }
    const double *c = m->coef_;
    double A = c[0], B = c[1], F = c[2], E = c[3];
    double cd = cos(d), sd = sin(d), ed = exp(d), emd = exp(-d);
    for (size_t k0 = 0; k0 < np; k0 += GRID_BLOCK) {
        size_t k1 = k0 + GRID_BLOCK < np ? k0 + GRID_BLOCK : np;
        double x = (double)k0 / (double)(np - 1);
        double be = b * (1.0 - x);
        double ce = cos(be), se = sin(be), e1 = exp(-be), e0 = exp(-b * x);
        for (size_t k = k0; k < k1; k++) {
            phi[k] = A * ce + B * se + F * e1 + E * e0;
            /* beta eta decreases by d per step. */
            double cn = ce * cd + se * sd;
            se = se * cd - ce * sd;
            ce = cn;
            e1 *= ed;
            e0 *= emd;
        }
    }
    phi[0] = 0.0; /* phi(0) = 0 exactly */
}

slew_status slew_mode_to_si(const slew_mode *m, double length, double EI,
                         double rho, slew_mode_si *out)
{
    if (!m || !out || !(length > 0) || !(EI > 0) || !(rho > 0) ||
        isinf(length) || isinf(EI) || isinf(rho))
        return SLEW_ERR_ARG;
    double tau0 = length * length * sqrt(rho / EI);
    double srl = sqrt(rho * length);
    /* The scales themselves must be representable: a 5e-324 m beam has
     * tau0 = 0, which would print as infinite frequencies. */
    if (!(tau0 > 0 && isfinite(tau0)) || !(srl > 0 && isfinite(srl)) ||
        !(srl * length > 0 && isfinite(srl * length)))
        return SLEW_ERR_RANGE;
    slew_mode_si d;
    d.omega = m->omega / tau0;
    d.freq = SLEW_HZ(d.omega);
    d.slope0 = m->slope0 / (length * srl);
    d.tip = m->tip / srl;
    d.inertia = srl * length * m->inertia;
    d.tau0 = tau0;
    if (!isfinite(d.omega) || !isfinite(d.slope0) || !isfinite(d.tip) ||
        !isfinite(d.inertia))
        return SLEW_ERR_RANGE;
    *out = d;
    return SLEW_OK;
}
