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

static void mode_from_root(double b, const slew_bc_num_ *num, slew_mode *m)
{
    double kappa = num->kappa, j = num->j;
    for (int k = 0; k < 8; k++)
        m->coef_[k] = 0.0;
    m->beta = b;
    m->omega = b * b;
    if (b == 0.0) {
        /* Rigid rotation phi = a xi, int a^2 xi^2 + j a^2 = 1. */
        double a = sqrt(3.0 / (1.0 + 3.0 * j));
        m->kind_ = KIND_RIGID;
        m->coef_[0] = a;
        m->slope0 = a;
        m->tip = a;
        m->inertia = a / 3.0;
        return;
    }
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
        m->inertia = r * sc; /* phi''(0) / beta^4 */
        return;
    }
    double s = sin(b), c = cos(b), q = exp(-b);
    double A = 1.0 + 2.0 * q * s - q * q;
    double E = s - c - q;
    double B = -A + 2.0 * q * E;
    double F = A - q * E;
    /* phi'(0) / beta and phi''(0) / beta^2, directly from the
     * coefficients (absolute error e ~ 4e-16 beta, mostly from the
     * rounding of beta) or one from the other through the hub condition
     * phi''(0) = kappa_eff phi'(0), whichever is more accurate: that is
     * the way to a small phi'(0) for a stiff hub and to a small phi''(0)
     * for a soft one.  kappa_eff = kappa - j lam itself carries an error
     * ~1.1e-16 (kappa + j lam), which rules the hub condition out where a
     * heavy hub cancels a stiff spring. */
    double p1 = A * s - B * c + F * q - E;
    double p2 = -A * c - B * s + F * q + E;
    double norm2 = A * A;
    if (num->clamped) {
        p1 = 0.0;
    } else {
        double keff = kappa - j * lam;
        double ek = 0.3 * (kappa + j * lam) / b; /* err(keff) / e */
        double ak = fabs(keff);
        if (b + ek * fabs(p1) < ak)
            p1 = b * p2 / keff;
        else if (ak + ek * fabs(p1) < b)
            p2 = keff * p1 / b;
        norm2 += 0.25 * (kappa * p1) * p1 / (b * b) +
                 0.75 * j * lam * p1 * p1 / (b * b);
    }
    double sc = 1.0 / sqrt(norm2); /* A > 0 here: phi(1) = 2 A > 0 */
    m->kind_ = KIND_EXP;
    m->coef_[0] = A * sc;
    m->coef_[1] = B * sc;
    m->coef_[2] = F * sc;
    m->coef_[3] = E * sc;
    m->slope0 = b * p1 * sc;
    m->tip = 2.0 * A * sc;
    m->inertia = p2 * sc / (b * b) + 0.0; /* no -0 for pinned */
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
    for (size_t i = 0; i < n; i++)
        mode_from_root(modes[i].beta, &num, &modes[i]);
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
    mode_from_root(beta, &num, mode);
    return SLEW_OK;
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

slew_status slew_mode_si(const slew_mode *m, double length, double EI,
                         double rho, slew_mode_dim *out)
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
    slew_mode_dim d;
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
