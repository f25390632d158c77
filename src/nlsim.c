/* The nonlinear simulation (slew_nlsim.h, docs/physics.md §18): a plant
 * with the servo opened, integrated with SUNDIALS CVODE (BDF, dense
 * direct solver), the switches of friction, amplifier and backlash
 * located by CVODE's root finding, the sampled controller's instants and
 * the profile's end as stop times. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <lapacke.h>

#include "analysis/analysis_internal.h"
#include "nlsim_internal.h"
#include "numcheck.h"
#include "sim_internal.h"

/* Root functions, fixed in number (an inactive one is a constant 1). */
enum {
    ROOT_FRICTION_A, /* slipping: hub rate; stuck: hold - T_s */
    ROOT_FRICTION_B, /* stuck: hold + T_s */
    ROOT_VOLTAGE_HI, /* e_cmd - vmax (continuous controller) */
    ROOT_VOLTAGE_LO, /* e_cmd + vmax */
    ROOT_CURRENT_A,  /* i - imax; with La in the limit: La i' unlimited */
    ROOT_CURRENT_B,  /* i + imax */
    ROOT_BACKLASH_HI, /* twist - delta */
    ROOT_BACKLASH_LO, /* twist + delta */
    NROOTS
};

enum { FRICTION_NONE, FRICTION_SLIP, FRICTION_STUCK };

typedef struct {
    const slew_nl_plant_ *p;
    const slew_profile *prof;
    const slew_shaper *shaper; /* NULL: the profile as it is */
    size_t n, ns;
    int elec;            /* La > 0: the current is state 2n */
    int sampled;         /* a digital controller */
    double Ts, Tc;       /* friction (Ts >= Tc; both 0: none) */
    double *Aq, *Av;     /* -M^-1 K, -M^-1 D */
    double *mh, *ms;     /* M^-1 hub, M^-1 twist */
    double *MG;          /* M^-1 G (NULL: none) */
    double hMh;          /* hub^T M^-1 hub */
    double *qdd;         /* scratch */
    int friction;        /* FRICTION_ */
    double slip_dir;     /* sign of the hub rate while slipping */
    int current_limit;   /* La > 0: 0 free, +-1 held at +-imax */
    double e_hold;       /* the sampled controller's held voltage */
    double q_prev;       /* previous quantized encoder angle */
    /* Freezing the amplifier's voltage limit and the input, to read a
     * segment's linear system off the right-hand side (exact_system). */
    int amp_frozen;      /* 1: the voltage is clipped to vclip vmax, or
                            free (vclip 0), whatever the command */
    int vclip;
    int input_fixed;     /* 1: theta_ref is input_value */
    double input_value;
    struct exact_cache *exact; /* NULL: CVODE throughout */
} run_ctx;

static double dot(const double *a, const double *b, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

static double clamp(double x, double lim)
{
    return lim > 0 ? fmax(-lim, fmin(lim, x)) : x;
}

/* theta_ref and its rate at t (one-sided as slew_profile_eval). */
static void ref_eval(const run_ctx *r, double t, int side, double *value,
                     double *rate)
{
    double d[4];
    if (r->input_fixed) {
        *value = r->input_value, *rate = 0.0;
        return;
    }
    if (!r->shaper) {
        slew_profile_eval(r->prof, t, side, d);
        *value = d[0], *rate = d[1];
        return;
    }
    *value = *rate = 0.0;
    for (size_t c = 0; c < r->shaper->n; c++) {
        slew_profile_eval(r->prof, t - r->shaper->t[c], side, d);
        *value += r->shaper->a[c] * d[0];
        *rate += r->shaper->a[c] * d[1];
    }
}

static double ref_at(const run_ctx *r, double t)
{
    double value, rate;
    ref_eval(r, t, 1, &value, &rate);
    return value;
}

/* The controller's command before the amplifier: the continuous law, or
 * the held sample. */
static double command(const run_ctx *r, double t, const double *y)
{
    if (r->sampled)
        return r->e_hold;
    const slew_system *s = &r->p->sys;
    return s->Kp * (ref_at(r, t) - dot(r->p->hub, y, r->n)) -
           s->Kv * dot(r->p->rate, y + r->n, r->n);
}

static double back_emf(const run_ctx *r, const double *y)
{
    const slew_system *s = &r->p->sys;
    return s->Kb * s->gear_ratio * dot(r->p->rate, y + r->n, r->n);
}

/* The amplifier: voltage e and current i for the command (docs/physics.md
 * §18). Without La the current is algebraic and the current limit lowers
 * the voltage; with La at the limit the voltage holds the current. */
static int amplifier(const run_ctx *r, double t, const double *y, double *e,
                     double *i)
{
    const slew_system *s = &r->p->sys;
    double bemf = back_emf(r, y), cmd = command(r, t, y);
    *e = !r->amp_frozen ? clamp(cmd, s->vmax)
         : r->vclip     ? r->vclip * s->vmax
                        : cmd;
    int limited = *e != cmd;
    if (r->elec) {
        *i = y[2 * r->n];
        if (r->current_limit)
            *e = clamp(s->Ra * *i + bemf, s->vmax);
        return limited || r->current_limit;
    }
    *i = (*e - bemf) / s->Ra;
    if (s->imax > 0 && fabs(*i) > s->imax) {
        *i = copysign(s->imax, *i);
        *e = clamp(bemf + s->Ra * *i, s->vmax);
        *i = (*e - bemf) / s->Ra;
        limited = 1;
    }
    return limited;
}

/* Twist beyond the backlash's dead zone: dz(z). */
static double dead_zone(double z, double delta)
{
    return z > delta ? z - delta : z < -delta ? z + delta : 0.0;
}

/* q'' into r->qdd for the mode's friction; *hold the torque that holds the
 * hub (stuck, or what it would be: `as_stuck`). */
static void accel(run_ctx *r, double t, const double *y, int as_stuck,
                  double *hold, double *e_out, double *i_out)
{
    const slew_nl_plant_ *p = r->p;
    const size_t n = r->n;
    const double *q = y, *qd = y + n;
    double e, i;
    amplifier(r, t, y, &e, &i);
    const double tau_m = p->sys.gear_ratio * p->sys.Kt * i;
    double bl = 0;
    if (p->twist && p->sys.backlash > 0) {
        double z = dot(p->twist, q, n);
        bl = p->sys.shaft_stiffness * (z - dead_zone(z, p->sys.backlash));
    }
    double om2 = 0;
    if (r->MG) {
        double om = dot(p->root, qd, n);
        om2 = om * om;
    }
    for (size_t a = 0; a < n; a++) {
        double acc = r->mh[a] * tau_m + (r->ms ? r->ms[a] * bl : 0.0);
        for (size_t b = 0; b < n; b++)
            acc += r->Aq[a + b * n] * q[b] + r->Av[a + b * n] * qd[b];
        if (r->MG)
            for (size_t b = 0; b < n; b++)
                acc -= om2 * r->MG[a + b * n] * q[b];
        r->qdd[a] = acc;
    }
    double tau_f = 0;
    if (as_stuck || r->friction == FRICTION_STUCK)
        tau_f = dot(p->hub, r->qdd, n) / r->hMh;
    else if (r->friction == FRICTION_SLIP)
        tau_f = r->Tc * r->slip_dir;
    if (hold)
        *hold = tau_f;
    if (!as_stuck)
        for (size_t a = 0; a < n; a++)
            r->qdd[a] -= r->mh[a] * tau_f;
    if (e_out)
        *e_out = e;
    if (i_out)
        *i_out = i;
}

/* y' of the current mode into yd. */
static void deriv(run_ctx *r, double t, const double *y, double *yd)
{
    const size_t n = r->n;
    double e, i;
    accel(r, t, y, 0, NULL, &e, &i);
    memcpy(yd, y + n, n * sizeof *yd);
    memcpy(yd + n, r->qdd, n * sizeof *yd);
    if (r->elec) {
        const slew_system *s = &r->p->sys;
        yd[2 * n] = r->current_limit
                        ? 0.0
                        : (e - s->Ra * i - back_emf(r, y)) / s->La;
    }
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void *user)
{
    run_ctx *r = user;
    double *yd = N_VGetArrayPointer(ydv);
    deriv(r, t, N_VGetArrayPointer(yv), yd);
    for (size_t k = 0; k < r->ns; k++)
        if (!isfinite(yd[k]))
            return 1; /* recoverable: CVODE cuts the step */
    return 0;
}

/* The switching functions of the current mode at (t, y) into g. */
static void switching(run_ctx *r, double t, const double *y, double *g)
{
    const slew_nl_plant_ *p = r->p;
    const slew_system *s = &p->sys;
    const size_t n = r->n;
    for (int k = 0; k < NROOTS; k++)
        g[k] = 1.0;
    if (r->friction == FRICTION_SLIP) {
        g[ROOT_FRICTION_A] = dot(p->hub, y + n, n);
    } else if (r->friction == FRICTION_STUCK) {
        double hold;
        accel(r, t, y, 1, &hold, NULL, NULL);
        g[ROOT_FRICTION_A] = hold - r->Ts;
        g[ROOT_FRICTION_B] = hold + r->Ts;
    }
    if (!r->sampled && s->vmax > 0) {
        double c = command(r, t, y);
        g[ROOT_VOLTAGE_HI] = c - s->vmax;
        g[ROOT_VOLTAGE_LO] = c + s->vmax;
    }
    if (s->imax > 0) {
        double bemf = back_emf(r, y), e = clamp(command(r, t, y), s->vmax);
        if (!r->elec) {
            double i = (e - bemf) / s->Ra;
            g[ROOT_CURRENT_A] = i - s->imax;
            g[ROOT_CURRENT_B] = i + s->imax;
        } else if (!r->current_limit) {
            g[ROOT_CURRENT_A] = y[2 * n] - s->imax;
            g[ROOT_CURRENT_B] = y[2 * n] + s->imax;
        } else {
            g[ROOT_CURRENT_A] = e - s->Ra * y[2 * n] - bemf;
        }
    }
    if (p->twist && s->backlash > 0) {
        double z = dot(p->twist, y, n);
        g[ROOT_BACKLASH_HI] = z - s->backlash;
        g[ROOT_BACKLASH_LO] = z + s->backlash;
    }
}

static int roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
    switching(user, t, N_VGetArrayPointer(yv), g);
    return 0;
}

static void silent(int code, const char *module, const char *function,
                   char *msg, void *data)
{
    (void)code, (void)module, (void)function, (void)msg, (void)data;
}

/* The hub stops: the impulse along M^-1 hub that makes hub^T q' = 0 (the
 * least change of kinetic energy). */
static void stick(run_ctx *r, double *y)
{
    const size_t n = r->n;
    double v = dot(r->p->hub, y + n, n);
    for (size_t a = 0; a < n; a++)
        y[n + a] -= r->mh[a] * v / r->hMh;
    r->friction = FRICTION_STUCK;
}

/* The friction's state for y at rest or moving (start, and after a
 * located switch). Returns 1 when the hub stuck. */
static int friction_decide(run_ctx *r, double t, double *y)
{
    if (r->friction == FRICTION_NONE)
        return 0;
    double v = dot(r->p->hub, y + r->n, r->n);
    if (r->friction == FRICTION_SLIP && v * r->slip_dir > 0)
        return 0; /* still sliding the same way (another root) */
    double hold;
    accel(r, t, y, 1, &hold, NULL, NULL);
    if (fabs(hold) <= r->Ts) {
        stick(r, y);
        return 1;
    }
    r->friction = FRICTION_SLIP;
    r->slip_dir = hold >= 0 ? 1.0 : -1.0;
    return 0;
}

/* After a jump of the input (a controller sample, a restart), switches
 * whose root function is already past zero: CVODE only sees sign changes
 * inside a step. Returns 1 when a stuck hub broke away. */
static int recheck_modes(run_ctx *r, double t, double *y)
{
    const slew_system *s = &r->p->sys;
    if (r->elec && r->current_limit) {
        double e = clamp(command(r, t, y), s->vmax);
        double di = e - s->Ra * y[2 * r->n] - back_emf(r, y);
        if (di * r->current_limit < 0)
            r->current_limit = 0;
    }
    if (r->friction != FRICTION_STUCK)
        return 0;
    double hold;
    accel(r, t, y, 1, &hold, NULL, NULL);
    if (fabs(hold) <= r->Ts)
        return 0;
    r->friction = FRICTION_SLIP;
    r->slip_dir = hold >= 0 ? 1.0 : -1.0;
    return 1;
}

static double quantize(double angle, double counts)
{
    if (!(counts > 0))
        return angle;
    double res = 2 * M_PI / counts;
    return res * nearbyint(angle / res);
}

/* The controller's sample at t: the encoder angle quantized, its rate the
 * backward difference (docs/physics.md §18), the voltage held. */
static void controller_sample(run_ctx *r, double t, const double *y,
                              int first)
{
    const slew_system *s = &r->p->sys;
    double qa = quantize(dot(r->p->hub, y, r->n), s->encoder_counts);
    double rate = first ? 0.0 : (qa - r->q_prev) * s->sample_rate;
    r->e_hold = s->Kp * (ref_at(r, t) - qa) - s->Kv * rate;
    r->q_prev = qa;
}

static double stored_energy(run_ctx *r, const double *y)
{
    const slew_nl_plant_ *p = r->p;
    const size_t n = r->n;
    double e = 0;
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++)
            e += 0.5 * (y[n + a] * p->M[a + b * n] * y[n + b] +
                        y[a] * p->K[a + b * n] * y[b]);
    if (p->twist && p->sys.backlash > 0) {
        double z = dot(p->twist, y, n), dz = dead_zone(z, p->sys.backlash);
        e -= 0.5 * p->sys.shaft_stiffness * (z * z - dz * dz);
    }
    if (r->elec)
        e += 0.5 * p->sys.La * y[2 * n] * y[2 * n];
    return e;
}

/* One output sample at t from the state y (and q'' of the mode). */
static void sample_out(run_ctx *r, double t, const double *y, double *u,
                       double *out)
{
    const slew_nl_plant_ *p = r->p;
    const size_t n = r->n;
    double e, i;
    accel(r, t, y, 0, NULL, &e, &i);
    double ref = ref_at(r, t);
    *u = ref;
    static const slew_output pos[] = {
        SLEW_OUT_HUB_ANGLE,  SLEW_OUT_TIP_DEFLECTION, SLEW_OUT_TIP_ANGLE,
        SLEW_OUT_ROOT_ANGLE, SLEW_OUT_STRAIN,         SLEW_OUT_PAYLOAD_POSITION};
    for (size_t k = 0; k < sizeof pos / sizeof *pos; k++)
        out[pos[k]] = dot(p->pos + (size_t)pos[k] * n, y, n) +
                      (p->pos_du ? p->pos_du[pos[k]] * ref : 0.0);
    /* The servo model's residual correction (an estimate of the rig's
     * voltage and current) while the amplifier follows its command; at a
     * limit the amplifier's output is the rig's. */
    const double *du = amplifier(r, t, y, &e, &i) ? NULL : p->pos_du;
    const double ki = p->sys.gear_ratio * p->sys.Kt;
    out[SLEW_OUT_VOLTAGE] =
        clamp(e + (du ? du[SLEW_OUT_VOLTAGE] * ref : 0.0), p->sys.vmax);
    out[SLEW_OUT_CURRENT] =
        clamp(i + (du ? du[SLEW_OUT_CURRENT] * ref : 0.0), p->sys.imax);
    out[SLEW_OUT_TORQUE] =
        ki * clamp(i + (du ? du[SLEW_OUT_TORQUE] * ref / ki : 0.0),
                   p->sys.imax);
    out[SLEW_OUT_TIP_ACCELERATION] =
        p->acc_tip ? dot(p->acc_tip, r->qdd, n) : 0.0;
    out[SLEW_OUT_ROOT_MOMENT] =
        p->acc_moment ? dot(p->acc_moment, r->qdd, n) : 0.0;
}

/* -M^-1 K, -M^-1 D, M^-1 hub, M^-1 twist, M^-1 G from a Cholesky
 * factorization of M. */
static slew_status prepare(run_ctx *r, double *blk)
{
    const slew_nl_plant_ *p = r->p;
    const size_t n = r->n;
    const lapack_int ln = (lapack_int)n;
    double *L = blk;
    memcpy(L, p->M, n * n * sizeof *L);
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', ln, L, ln) != 0)
        return SLEW_ERR_ILLCOND;
    size_t nrhs = 2 * n + 2 + (p->G ? n : 0);
    double *X = r->Aq; /* Aq, Av, mh, ms, MG are one run */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            r->Aq[i + j * n] = 0.0 - p->K[i + j * n];
            r->Av[i + j * n] = 0.0 - p->D[i + j * n];
            if (p->G)
                r->MG[i + j * n] = p->G[i + j * n];
        }
    for (size_t i = 0; i < n; i++) {
        r->mh[i] = p->hub[i];
        r->ms[i] = p->twist ? p->twist[i] : 0.0;
    }
    if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, (lapack_int)nrhs, L, ln, X,
                       ln) != 0)
        return SLEW_ERR_LAPACK;
    r->hMh = dot(p->hub, r->mh, n);
    if (!slew_all_finite_(X, nrhs * n))
        return SLEW_ERR_RANGE;
    return SLEW_OK;
}

/* Adds CVODE's counters to st (a restart zeroes them). */
static void count_work(void *mem, slew_nlsim_stats *st)
{
    long nst = 0, nfe = 0, nfels = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinRhsEvals(mem, &nfels);
    st->steps += (size_t)nst;
    st->rhs_evals += (size_t)(nfe + nfels);
}

/* The stop times: the controller's next sample, the start of a shaped
 * profile's next copy and the end of each copy (of the profile itself when
 * it is not shaped). */
static double next_stop(const run_ctx *r, size_t jctl, double t, double far)
{
    double ts = far;
    if (r->sampled)
        ts = fmin(ts, (double)(jctl + 1) / r->p->sys.sample_rate);
    const slew_profile *pr = r->prof;
    const int ends = pr->kind != SLEW_PROFILE_STEP &&
                     pr->kind != SLEW_PROFILE_FREE &&
                     pr->kind != SLEW_PROFILE_SINE;
    const size_t copies = r->shaper ? r->shaper->n : 1;
    for (size_t c = 0; c < copies; c++) {
        double t0 = r->shaper ? r->shaper->t[c] : 0.0;
        if (t0 > t)
            ts = fmin(ts, t0);
        if (ends && t0 + pr->duration > t)
            ts = fmin(ts, t0 + pr->duration);
    }
    return ts;
}

/* ---------------------------------------------------------------------- */
/* Exact segments (docs/physics.md §18.x)                                  */
/* ---------------------------------------------------------------------- */

/* Between switches the plant is linear: with the friction's state, the
 * voltage limit and (with La) the current limit frozen, y' = A y + b u(t)
 * + c, u theta_ref (continuous controller) or the held voltage (sampled).
 * A sub-step of length h is the map of slew_discretize_hermite_ (u as the
 * cubic Hermite of its ends: exact for the held voltage and for constant
 * or ramp references, within h^4 max|u''''| / 384 otherwise), cached per
 * mode and length. */
enum { MODE_KEYS = 4 * 3 * 3, EXACT_CACHE = 48 };

typedef struct {
    int key;    /* -1: empty */
    double h;
    double *Phi, *Eu, *Ec; /* ns x ns; 4 ns (Hermite vectors of b); ns */
} exact_map;

typedef struct exact_cache {
    exact_map map[EXACT_CACHE];
    size_t next;              /* round-robin replacement */
    double t_refined;         /* end of the sub-step being re-stepped */
    double hmax[MODE_KEYS];   /* longest sub-step of each mode (0: not yet) */
    double *A, *b, *c, *Phi2, *f0, *f1, *ys, *yn, *g0, *g1, *gp;
} exact_cache;

/* The mode of y at t as a key in [0, MODE_KEYS), or -1 when the engine
 * has no exact form for it (a slip of unknown direction). */
static int mode_key(const run_ctx *r, double t, const double *y)
{
    const slew_system *s = &r->p->sys;
    int fr = r->friction == FRICTION_NONE    ? 0
             : r->friction == FRICTION_STUCK ? 3
             : r->slip_dir > 0               ? 1
             : r->slip_dir < 0               ? 2
                                             : -1;
    if (fr < 0)
        return -1;
    int vclip = 0;
    if (s->vmax > 0 && !(r->elec && r->current_limit)) {
        double cmd = command(r, t, y);
        vclip = cmd > s->vmax ? 1 : cmd < -s->vmax ? -1 : 0;
    }
    return (fr * 3 + vclip + 1) * 3 + r->current_limit + 1;
}

/* A, b and c of the mode `key` (the current friction and current-limit
 * state, the voltage clip of the key) read off the right-hand side, which
 * is affine in (y, u) once they are frozen: columns by central differences
 * (exact up to rounding for an affine map). */
static void exact_system(run_ctx *r, int key, exact_cache *x)
{
    const size_t ns = r->ns;
    const double sc = 1024.0;
    double *yp = x->ys, *fp = x->f0, *fm = x->f1;
    const double e_save = r->e_hold;
    r->amp_frozen = 1;
    r->vclip = (key / 3) % 3 - 1;
    r->input_fixed = !r->sampled;
    /* u = 0 */
    r->input_value = 0.0;
    r->e_hold = 0.0;
    memset(yp, 0, ns * sizeof *yp);
    deriv(r, 0.0, yp, x->c);
    for (size_t j = 0; j < ns; j++) {
        yp[j] = sc;
        deriv(r, 0.0, yp, fp);
        yp[j] = -sc;
        deriv(r, 0.0, yp, fm);
        yp[j] = 0.0;
        for (size_t i = 0; i < ns; i++)
            x->A[i + j * ns] = (fp[i] - fm[i]) / (2 * sc);
    }
    r->input_value = r->e_hold = sc;
    deriv(r, 0.0, yp, fp);
    r->input_value = r->e_hold = -sc;
    deriv(r, 0.0, yp, fm);
    for (size_t i = 0; i < ns; i++)
        x->b[i] = (fp[i] - fm[i]) / (2 * sc);
    r->amp_frozen = r->input_fixed = 0;
    r->e_hold = e_save;
}

/* The longest sub-step of a mode: an eighth of the period of A's fastest
 * oscillation (no oscillation: unbounded). */
static slew_status exact_hmax(run_ctx *r, int key, exact_cache *x)
{
    if (x->hmax[key] > 0)
        return SLEW_OK;
    exact_system(r, key, x);
    const size_t ns = r->ns;
    const lapack_int ln = (lapack_int)ns;
    memcpy(x->Phi2, x->A, ns * ns * sizeof *x->A);
    double *wr = x->f0, *wi = x->f1;
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', ln, x->Phi2, ln, wr, wi,
                      NULL, 1, NULL, 1) != 0)
        return SLEW_ERR_LAPACK;
    double wmax = 0;
    for (size_t i = 0; i < ns; i++)
        wmax = fmax(wmax, fabs(wi[i]));
    x->hmax[key] = wmax > 0 ? M_PI / (4 * wmax) : INFINITY;
    return SLEW_OK;
}

/* The cached map of mode key for length h (within 1e-9 h), computed on a
 * miss. */
static slew_status exact_map_get(run_ctx *r, int key, double h,
                                 exact_cache *x, slew_nlsim_stats *st,
                                 const exact_map **out)
{
    for (size_t k = 0; k < EXACT_CACHE; k++) {
        const exact_map *m = &x->map[k];
        if (m->key == key && fabs(m->h - h) <= 1e-9 * h) {
            *out = m;
            return SLEW_OK;
        }
    }
    const size_t ns = r->ns;
    exact_map *m = &x->map[x->next];
    x->next = (x->next + 1) % EXACT_CACHE;
    m->key = -1;
    exact_system(r, key, x);
    slew_status s = slew_discretize_hermite_(ns, x->A, x->b, x->c, h, m->Phi,
                                             m->Eu, m->Ec, NULL);
    if (s != SLEW_OK)
        return s;
    m->key = key;
    m->h = h;
    st->maps++;
    *out = m;
    return SLEW_OK;
}

/* g(y + dir h y') - g(y): h times the switching functions' slope at y. */
static void switching_slope(run_ctx *r, double t, const double *y,
                            const double *g, double h, double *f, double *ys,
                            double *out)
{
    deriv(r, t, y, f);
    for (size_t i = 0; i < r->ns; i++)
        ys[i] = y[i] + h * f[i];
    switching(r, t, ys, out);
    for (int k = 0; k < NROOTS; k++)
        out[k] -= g[k];
}

enum { EXACT_REACHED, EXACT_HANDOFF, EXACT_NONE };

/* Steps y exactly from *t to target. EXACT_REACHED: there; EXACT_HANDOFF:
 * the sub-step from *t to *t_cvode may hold a switch (CVODE locates it);
 * EXACT_NONE: the mode has no exact form (CVODE to target). A sub-step is
 * handed off when a switching function's values at its ends differ in
 * sign (or one is zero), or when its slopes there do and a value is
 * within the slope times the sub-step of zero (a turning point that may
 * touch zero: a double crossing inside). */
static int exact_advance(run_ctx *r, double *t, double target, double *y,
                         double *t_cvode, slew_nlsim_stats *st,
                         slew_status *status)
{
    exact_cache *x = r->exact;
    const size_t ns = r->ns;
    double *p0 = x->gp, *p1 = x->gp + NROOTS;
    int carried = -1; /* the mode whose g0, p0 the last step left */
    double h_carried = 0;
    /* A flagged sub-step is first re-stepped in REFINE pieces, so that
     * CVODE gets only the piece that holds the switch. */
    enum { REFINE = 8 };
    while (target - *t > 64 * 2.2e-16 * fmax(1.0, target)) {
        int key = mode_key(r, *t, y);
        if (key < 0)
            return EXACT_NONE;
        *status = exact_hmax(r, key, x);
        if (*status != SLEW_OK)
            return EXACT_NONE;
        const int refining = *t < x->t_refined && x->t_refined <= target;
        const double t_end = refining ? x->t_refined : target;
        const double L = t_end - *t,
                     hmax = x->hmax[key] / (refining ? REFINE : 1);
        const double m = ceil(L / hmax * (1 - 1e-12));
        if (m > 1e6)
            return EXACT_NONE; /* over 1e6 sub-steps in one segment: a
                                  mode too fast to follow, CVODE's stiff
                                  steps instead */
        const double h = L / fmax(m, 1.0), t1 = m > 1 ? *t + h : t_end;
        const exact_map *map;
        *status = exact_map_get(r, key, h, x, st, &map);
        if (*status != SLEW_OK)
            return EXACT_NONE;
        double u0, m0, u1, m1;
        if (r->sampled) {
            u0 = u1 = r->e_hold;
            m0 = m1 = 0.0;
        } else {
            ref_eval(r, *t, 1, &u0, &m0);
            ref_eval(r, t1, -1, &u1, &m1);
            m0 *= h, m1 *= h;
        }
        double *yn = x->yn; /* by columns: contiguous, vectorized */
        for (size_t i = 0; i < ns; i++)
            yn[i] = map->Ec[i] + map->Eu[i] * u0 + map->Eu[ns + i] * m0 +
                    map->Eu[2 * ns + i] * u1 + map->Eu[3 * ns + i] * m1;
        for (size_t j = 0; j < ns; j++) {
            const double *col = map->Phi + j * ns, yj = y[j];
            for (size_t i = 0; i < ns; i++)
                yn[i] += col[i] * yj;
        }
        if (carried != key)
            switching(r, *t, y, x->g0);
        switching(r, t1, x->yn, x->g1);
        int handoff = 0;
        for (int k = 0; k < NROOTS && !handoff; k++)
            handoff = x->g0[k] * x->g1[k] <= 0;
        if (!handoff) {
            if (carried != key)
                switching_slope(r, *t, y, x->g0, h, x->f0, x->ys, p0);
            else
                for (int k = 0; k < NROOTS; k++)
                    p0[k] *= h / h_carried;
            switching_slope(r, t1, x->yn, x->g1, -h, x->f0, x->ys, p1);
            for (int k = 0; k < NROOTS && !handoff; k++)
                handoff = p0[k] * p1[k] > 0 && /* -p1: slope forwards */
                          fmin(fabs(x->g0[k]), fabs(x->g1[k])) <=
                              fmax(fabs(p0[k]), fabs(p1[k]));
        }
        if (handoff && !refining && t1 - *t > x->hmax[key] / REFINE) {
            x->t_refined = t1;
            carried = key;
            h_carried = h;
            continue;
        }
        if (handoff) {
            *t_cvode = t1;
            st->handoffs++;
            return EXACT_HANDOFF;
        }
        memcpy(y, x->yn, ns * sizeof *y);
        *t = t1;
        st->exact_steps++;
        for (int k = 0; k < NROOTS; k++) {
            x->g0[k] = x->g1[k];
            p0[k] = -p1[k];
        }
        carried = key;
        h_carried = h;
    }
    *t = target;
    return EXACT_REACHED;
}

static void exact_free(exact_cache *x)
{
    if (!x)
        return;
    for (size_t k = 0; k < EXACT_CACHE; k++)
        free(x->map[k].Phi);
    free(x->A);
    free(x);
}

/* The cache, or NULL (with *status SLEW_OK) when the plant has no exact
 * segments: backlash's dead zone and stiffening are not linear between
 * switches, and without La the current limit's clip on the voltage is not
 * frozen by one mode flag. */
static exact_cache *exact_create(const run_ctx *r, slew_status *status)
{
    const slew_nl_plant_ *p = r->p;
    *status = SLEW_OK;
    if (p->cvode_only || p->G || (p->twist && p->sys.backlash > 0) ||
        (!r->elec && p->sys.imax > 0))
        return NULL;
    const size_t ns = r->ns;
    exact_cache *x = calloc(1, sizeof *x);
    double *blk = x ? calloc(2 * ns * ns + 6 * ns + 4 * NROOTS, sizeof *blk)
                    : NULL;
    if (!blk) {
        free(x);
        *status = SLEW_ERR_NOMEM;
        return NULL;
    }
    x->A = blk;
    x->Phi2 = x->A + ns * ns;
    x->b = x->Phi2 + ns * ns;
    x->c = x->b + ns;
    x->f0 = x->c + ns;
    x->f1 = x->f0 + ns;
    x->ys = x->f1 + ns;
    x->yn = x->ys + ns;
    x->g0 = x->yn + ns;
    x->g1 = x->g0 + NROOTS;
    x->gp = x->g1 + NROOTS;
    x->t_refined = -INFINITY;
    for (size_t k = 0; k < EXACT_CACHE; k++) {
        exact_map *m = &x->map[k];
        m->key = -1;
        m->Phi = malloc((ns * ns + 5 * ns) * sizeof *m->Phi);
        if (!m->Phi) {
            exact_free(x);
            *status = SLEW_ERR_NOMEM;
            return NULL;
        }
        m->Eu = m->Phi + ns * ns;
        m->Ec = m->Eu + 4 * ns;
    }
    return x;
}

slew_status slew_nl_run_(const slew_nl_plant_ *p, const slew_profile *prof,
                         const slew_shaper *shaper, const double *x0, double dt, size_t samples,
                         double rtol, double *t, double *u, double *y,
                         double *energy, slew_nlsim_stats *stats,
                         slew_detail *detail)
{
    if (!p || !prof || !x0 || !(dt > 0) || samples < 1 || !t || !u || !y ||
        !(rtol > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    const size_t n = p->n;
    run_ctx r = {.p = p, .prof = prof, .shaper = shaper, .n = n,
                 .elec = p->sys.La > 0};
    r.ns = 2 * n + (r.elec ? 1 : 0);
    r.sampled = p->sys.sample_rate > 0;
    r.Tc = p->sys.friction_coulomb;
    r.Ts = fmax(p->sys.friction_static, r.Tc);
    r.friction = r.Ts > 0 ? FRICTION_SLIP : FRICTION_NONE;
    slew_nlsim_stats st0 = {.rtol = rtol};
    const size_t nblk = n * n + 2 * n * n + 2 * n + (p->G ? n * n : 0) + n;
    double *blk = calloc(nblk, sizeof *blk);
    SUNContext ctx = NULL;
    N_Vector yv = NULL, atol = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    void *mem = NULL;
    slew_status status = SLEW_OK;
    if (!blk)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    r.Aq = blk + n * n;
    r.Av = r.Aq + n * n;
    r.mh = r.Av + n * n;
    r.ms = r.mh + n;
    r.MG = p->G ? r.ms + n : NULL;
    r.qdd = r.ms + n + (p->G ? n * n : 0);
    status = prepare(&r, blk);
    if (status != SLEW_OK) {
        slew_detail_set_(detail, status, "the plant's mass matrix is not "
                         "positive definite");
        goto done;
    }
    if (!(r.hMh > 0) && r.friction != FRICTION_NONE) {
        status = slew_detail_set_(detail, SLEW_ERR_ILLCOND, "the hub has no "
                                  "inertia of its own to hold");
        goto done;
    }
    if (SUNContext_Create(NULL, &ctx) != 0) {
        status = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    yv = N_VNew_Serial((sunindextype)r.ns, ctx);
    atol = N_VNew_Serial((sunindextype)r.ns, ctx);
    A = SUNDenseMatrix((sunindextype)r.ns, (sunindextype)r.ns, ctx);
    mem = CVodeCreate(CV_BDF, ctx);
    if (!yv || !atol || !A || !mem) {
        status = slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
        goto done;
    }
    LS = SUNLinSol_Dense(yv, A, ctx);
    double *yy = N_VGetArrayPointer(yv);
    memcpy(yy, x0, r.ns * sizeof *yy);
    /* Absolute tolerances: rtol times the state's scale (the largest
     * displacement coordinate of the start or the commanded rotation, its
     * rate at the plant's first frequency). */
    double sq = 0, sv = 0;
    for (size_t a = 0; a < n; a++) {
        sq = fmax(sq, fabs(x0[a]));
        sv = fmax(sv, fabs(x0[n + a]));
    }
    double *at = N_VGetArrayPointer(atol);
    {
        double scale_q = fmax(sq, 1e-300), hq = fabs(prof->angle);
        double hmax = 0;
        for (size_t a = 0; a < n; a++)
            hmax = fmax(hmax, fabs(p->hub[a]));
        if (hmax > 0)
            scale_q = fmax(scale_q, hq / hmax);
        double w1 = sqrt(fabs(p->K[0]) / p->M[0]);
        for (size_t a = 0; a < n; a++)
            w1 = fmax(w1, sqrt(fabs(p->K[a + a * n]) / p->M[a + a * n]) /
                              (double)n);
        if (!(w1 > 0) || !isfinite(w1))
            w1 = 1.0;
        for (size_t a = 0; a < n; a++) {
            at[a] = 0.01 * rtol * scale_q;
            at[n + a] = 0.01 * rtol * fmax(scale_q * w1, sv);
        }
        if (r.elec)
            at[2 * n] = rtol * fmax(p->sys.Kp * scale_q * hmax / p->sys.Ra,
                                    p->sys.imax > 0 ? p->sys.imax : 1e-300);
    }
    if (!LS || CVodeInit(mem, rhs, 0.0, yv) != CV_SUCCESS ||
        CVodeSVtolerances(mem, rtol, atol) != CV_SUCCESS ||
        CVodeSetLinearSolver(mem, LS, A) != CV_SUCCESS ||
        CVodeSetUserData(mem, &r) != CV_SUCCESS ||
        CVodeRootInit(mem, NROOTS, roots) != CV_SUCCESS) {
        status = slew_detail_set_(detail, SLEW_ERR_NOMEM, "cannot set up "
                                  "CVODE");
        goto done;
    }
    CVodeSetErrHandlerFn(mem, silent, NULL);
    CVodeSetNoInactiveRootWarn(mem);
    CVodeSetMaxNumSteps(mem, 1000000);
    r.exact = exact_create(&r, &status);
    if (status != SLEW_OK) {
        slew_detail_set_(detail, status, "out of memory");
        goto done;
    }
    st0.exact = r.exact != NULL;
    /* The start: the controller's first sample, the friction's state. */
    if (r.sampled)
        controller_sample(&r, 0.0, yy, 1);
    if (r.friction != FRICTION_NONE) {
        double v = dot(p->hub, yy + n, n);
        if (v != 0)
            r.slip_dir = v > 0 ? 1.0 : -1.0;
        else {
            r.slip_dir = 0; /* at rest: stuck unless the hold exceeds T_s */
            friction_decide(&r, 0.0, yy);
        }
    }
    if (r.elec && p->sys.imax > 0 && fabs(yy[2 * n]) >= p->sys.imax)
        r.current_limit = yy[2 * n] > 0 ? 1 : -1;
    CVodeReInit(mem, 0.0, yv);
    const double tend = (double)(samples - 1) * dt;
    const double far = tend + 2 * dt + 1.0;
    size_t jctl = 0, k = 0;
    double tcur = 0.0, t_stuck_from = r.friction == FRICTION_STUCK ? 0 : -1;
    t[0] = 0.0;
    sample_out(&r, 0.0, yy, &u[0], y);
    st0.energy_start = stored_energy(&r, yy);
    double e_prev = st0.energy_start;
    if (energy)
        energy[0] = e_prev;
    k = 1;
    double tstop = next_stop(&r, jctl, 0.0, far);
    CVodeSetStopTime(mem, tstop);
    while (k < samples) {
        double tout = (double)k * dt;
        /* times a few ulps apart (k dt and j / fs) are one instant */
        const double tiny = 64 * 2.2e-16 * fmax(1.0, tout);
        if (fabs(tstop - tout) <= tiny)
            tstop = tout;
        double target = fmin(tout, tstop);
        double tret = tcur;
        int ret = CV_TSTOP_RETURN;
        if (target - tcur <= tiny) {
            tret = target;
        } else if (!r.exact) {
            ret = CVode(mem, target, yv, &tret, CV_NORMAL);
        } else {
            /* exactly up to target, or to a sub-step for CVODE (restarted
             * where the exact steps left the state) */
            double t_cvode = target;
            int e = exact_advance(&r, &tcur, target, yy, &t_cvode, &st0,
                                  &status);
            if (status != SLEW_OK) {
                slew_detail_set_(detail, status, "cannot discretize a "
                                 "segment at t = %.6g s", tcur);
                goto done;
            }
            tret = tcur;
            if (e != EXACT_REACHED) {
                count_work(mem, &st0);
                if (CVodeReInit(mem, tcur, yv) != CV_SUCCESS ||
                    CVodeSetStopTime(mem, t_cvode) != CV_SUCCESS) {
                    status = slew_detail_set_(detail, SLEW_ERR_NOCONV,
                                              "cannot restart CVODE at t = "
                                              "%.6g s", tcur);
                    goto done;
                }
                ret = CVode(mem, t_cvode, yv, &tret, CV_NORMAL);
            }
        }
        if (ret < 0) {
            status = slew_detail_set_(detail, SLEW_ERR_NOCONV, "the "
                                      "integration failed at t = %.6g s "
                                      "(CVODE: %s)", tret,
                                      CVodeGetReturnFlagName(ret));
            goto done;
        }
        tcur = tret;
        int restart = 0;
        if (ret == CV_ROOT_RETURN) {
            int found[NROOTS];
            CVodeGetRootInfo(mem, found);
            st0.events++;
            if (st0.events > SLEW_NLSIM_MAX_EVENTS) {
                status = slew_detail_set_(detail, SLEW_ERR_NOCONV, "more "
                                          "than %zu switches by t = %.6g s "
                                          "(chattering)",
                                          SLEW_NLSIM_MAX_EVENTS, tret);
                goto done;
            }
            int was_stuck = r.friction == FRICTION_STUCK;
            if (found[ROOT_FRICTION_A] || found[ROOT_FRICTION_B]) {
                if (was_stuck) {
                    double hold;
                    accel(&r, tret, yy, 1, &hold, NULL, NULL);
                    r.friction = FRICTION_SLIP;
                    r.slip_dir = hold >= 0 ? 1.0 : -1.0;
                    st0.slip_events++;
                } else if (friction_decide(&r, tret, yy)) {
                    st0.stick_events++;
                }
            }
            if (was_stuck && r.friction != FRICTION_STUCK && t_stuck_from >= 0) {
                st0.stuck_time += tret - t_stuck_from;
                t_stuck_from = -1;
            } else if (!was_stuck && r.friction == FRICTION_STUCK)
                t_stuck_from = tret;
            if (r.elec && p->sys.imax > 0) {
                if (!r.current_limit &&
                    (found[ROOT_CURRENT_A] || found[ROOT_CURRENT_B])) {
                    r.current_limit = found[ROOT_CURRENT_A] ? 1 : -1;
                    yy[2 * n] = r.current_limit * p->sys.imax;
                } else if (r.current_limit && found[ROOT_CURRENT_A])
                    r.current_limit = 0;
            }
            restart = 1;
        }
        if (ret != CV_ROOT_RETURN && tret >= tstop - tiny) {
            /* a stop time: the controller samples, or the profile ends */
            if (r.sampled &&
                tret >= (double)(jctl + 1) / p->sys.sample_rate - tiny) {
                jctl++;
                controller_sample(&r, tret, yy, 0);
                st0.samples_ctl++;
            }
            restart = 1;
            tstop = next_stop(&r, jctl, tret, far);
            if (!(tstop > tret))
                tstop = far;
        }
        if (ret != CV_ROOT_RETURN && tret >= tout - tiny) {
            t[k] = (double)k * dt;
            sample_out(&r, tret, yy, &u[k], y + k * SLEW_OUT_COUNT);
            double e_now = stored_energy(&r, yy);
            st0.energy_rise_max = fmax(st0.energy_rise_max, e_now - e_prev);
            e_prev = e_now;
            if (energy)
                energy[k] = e_now;
            k++;
        }
        if (restart) {
            int was_stuck = r.friction == FRICTION_STUCK;
            if (recheck_modes(&r, tret, yy)) {
                st0.slip_events++;
                st0.events++;
            }
            if (was_stuck && r.friction != FRICTION_STUCK && t_stuck_from >= 0) {
                st0.stuck_time += tret - t_stuck_from;
                t_stuck_from = -1;
            }
            count_work(mem, &st0);
            if (CVodeReInit(mem, tret, yv) != CV_SUCCESS) {
                status = slew_detail_set_(detail, SLEW_ERR_NOCONV, "cannot "
                                          "restart CVODE at t = %.6g s", tret);
                goto done;
            }
            CVodeSetStopTime(mem, tstop);
        }
    }
    if (t_stuck_from >= 0)
        st0.stuck_time += tend - t_stuck_from;
    count_work(mem, &st0);
    if (!slew_all_finite_(y, samples * SLEW_OUT_COUNT) ||
        !slew_all_finite_(u, samples))
        status = slew_detail_set_(detail, SLEW_ERR_RANGE, "the response "
                                  "overflows");
done:
    if (stats)
        *stats = st0;
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(yv);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
    exact_free(r.exact);
    free(blk);
    return status;
}
