/* The truncated models of the paper, M q'' + D q' + K q = B u, their state
 * space and outputs (docs/physics.md §7-§10).
 *
 *  - open-clamped / open-pinned: Eq. 11 (torque input), clamped-free or
 *    pinned-free modes. The rigid coordinate theta carries the hub, so
 *    M[0][0] = I_b + J and the bearing friction cv N_g^2 damps it; with
 *    Im = cv = hub inertia = 0 this is exactly Eq. 11.
 *  - case1: Eq. 19 with clamped-free modes (Gamma_i = 0).
 *  - case2: Eq. 19 with Eqs. 26-28, spring-free modes (kappa, j = 0).
 *  - case3: Eq. 31, spring-free modes 2..N, I_i dropped.
 *  - servo: docs/physics.md §9, the undamped closed-loop modes (spring kappa
 *    and hub inertia j), damper coupled through Gamma Gamma^T.
 *  - the rig in all of them (docs/physics.md §17): payload modes, Kelvin-
 *    Voigt and modal damping, a compliant shaft as one more coordinate,
 *    the armature current as one more state, the rig's outputs.
 *
 * Nondimensional modal quantities become SI per docs/physics.md §7:
 * phi(x) = phi(xi)/sqrt(rho L), Gamma = phi'(0)/(L sqrt(rho L)),
 * I_i = sqrt(rho L^3) int xi phi, w_i = beta_i^2 / tau0. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "numcheck.h"
#include "slew.h"
#include "models_internal.h"

static const char *const model_names[SLEW_MODEL_KIND_COUNT] = {
    [SLEW_MODEL_OPEN_CLAMPED] = "open-clamped",
    [SLEW_MODEL_OPEN_PINNED] = "open-pinned",
    [SLEW_MODEL_CASE1] = "case1",
    [SLEW_MODEL_CASE2] = "case2",
    [SLEW_MODEL_CASE3] = "case3",
    [SLEW_MODEL_SERVO] = "servo",
    [SLEW_MODEL_OPEN_VOLTAGE] = "open-voltage",
    [SLEW_MODEL_AUTO] = "auto",
};

static const char *const output_names[SLEW_OUT_COUNT] = {
    [SLEW_OUT_HUB_ANGLE] = "hub_angle",
    [SLEW_OUT_TIP_DEFLECTION] = "tip_deflection",
    [SLEW_OUT_TIP_ANGLE] = "tip_angle",
    [SLEW_OUT_VOLTAGE] = "voltage",
    [SLEW_OUT_CURRENT] = "current",
    [SLEW_OUT_TORQUE] = "torque",
    [SLEW_OUT_ROOT_ANGLE] = "root_angle",
    [SLEW_OUT_ROOT_MOMENT] = "root_moment",
    [SLEW_OUT_STRAIN] = "strain",
    [SLEW_OUT_TIP_ACCELERATION] = "tip_acceleration",
    [SLEW_OUT_PAYLOAD_POSITION] = "payload_position",
};

const char *slew_model_name(slew_model_kind kind)
{
    if ((int)kind < 0 || kind >= SLEW_MODEL_KIND_COUNT)
        return "unknown";
    return model_names[kind];
}

slew_status slew_model_parse(const char *name, slew_model_kind *kind)
{
    if (!name || !kind)
        return SLEW_ERR_ARG;
    for (int i = 0; i < SLEW_MODEL_KIND_COUNT; i++) {
        if (strcmp(name, model_names[i]) == 0) {
            *kind = (slew_model_kind)i;
            return SLEW_OK;
        }
    }
    return SLEW_ERR_ARG;
}

const char *slew_output_name(slew_output out)
{
    if ((int)out < 0 || out >= SLEW_OUT_COUNT)
        return "unknown";
    return output_names[out];
}

/* Number of the first basis mode kept as a coordinate: case 3 drops q_1. */
int slew_model_is_open_loop(slew_model_kind kind)
{
    return kind == SLEW_MODEL_OPEN_CLAMPED || kind == SLEW_MODEL_OPEN_PINNED ||
           kind == SLEW_MODEL_OPEN_VOLTAGE;
}

static size_t first_mode_number(slew_model_kind kind)
{
    return kind == SLEW_MODEL_CASE3 ? 2 : 1;
}

static int has_theta(slew_model_kind kind)
{
    return kind != SLEW_MODEL_SERVO && kind != SLEW_MODEL_OPEN_VOLTAGE;
}

/* Where the coordinates sit in q: the motor-side angle theta_g (only with
 * a compliant shaft; with theta, the twist theta_g - theta instead, see
 * twist_coordinates), the rigid rotation theta (every model but servo),
 * then the modal coordinates q0 .. q0 + nf - 1. */
typedef struct {
    int shaft, theta;
    size_t g, t, q0, nf;
} layout;

static layout layout_of(slew_model_kind kind, const slew_system *sys,
                        size_t nf)
{
    layout l = {.shaft = sys->shaft_stiffness > 0, .theta = has_theta(kind)};
    size_t i = 0;
    if (l.shaft)
        l.g = i++;
    if (l.theta)
        l.t = i++;
    l.q0 = i;
    l.nf = nf;
    return l;
}

void slew_model_free(slew_model **m)
{
    if (!m || !*m)
        return;
    free((*m)->M); /* one block holds every array */
    free(*m);
    *m = NULL;
}

slew_status slew_model_state_name(const slew_model *m, size_t i, char *buf,
                                  size_t len)
{
    if (!m || !buf || len == 0 || i >= m->nstates)
        return SLEW_ERR_ARG;
    layout l = layout_of(m->kind, &m->system, 0);
    if (i == 2 * m->ndof) { /* La > 0: the armature current */
        int k = snprintf(buf, len, "i_a");
        return (k < 0 || (size_t)k >= len) ? SLEW_ERR_RANGE : SLEW_OK;
    }
    size_t dof = i % m->ndof;
    const char *dot = i >= m->ndof ? "_dot" : "";
    int n;
    if (l.shaft && dof == l.g)
        n = snprintf(buf, len, "%s%s", l.theta ? "twist" : "theta_g", dot);
    else if (l.theta && dof == l.t)
        n = snprintf(buf, len, "theta%s", dot);
    else
        n = snprintf(buf, len, "q%zu%s", dof - l.q0 + first_mode_number(m->kind),
                     dot);
    return (n < 0 || (size_t)n >= len) ? SLEW_ERR_RANGE : SLEW_OK;
}

/* a b / (a + b) for a, b >= 0 without overflow: springs in series. */
static double series_spring(double a, double b)
{
    return a == 0 ? 0.0 : a / (1.0 + a / b);
}

/* The basis the model is built on: which eigenproblem, how many modes to
 * compute, how many leading ones to skip. Every basis carries the payload
 * at the tip. Behind a compliant shaft the spring the beam sees at rest is
 * the servo's and the shaft's in series (docs/physics.md §17). */
void slew_model_basis_(slew_model_kind kind, const slew_derived *d,
                       size_t modes, slew_bc *bc, size_t *ncompute,
                       size_t *skip)
{
    memset(bc, 0, sizeof *bc);
    bc->tip_mass = d->tip_mass_nd;
    bc->tip_inertia = d->tip_inertia_nd;
    bc->tip_offset = d->tip_offset_nd;
    *ncompute = modes;
    *skip = 0;
    double spring = d->shaft_nd > 0 ? series_spring(d->ratio, d->shaft_nd)
                                    : d->ratio;
    switch (kind) {
    case SLEW_MODEL_OPEN_CLAMPED:
    case SLEW_MODEL_CASE1:
        bc->kind = SLEW_BC_CLAMPED;
        break;
    case SLEW_MODEL_OPEN_PINNED:
        /* The pinned list starts with the rigid mode, which theta is. */
        bc->kind = SLEW_BC_PINNED;
        *ncompute = modes + 1;
        *skip = 1;
        break;
    case SLEW_MODEL_CASE2:
    case SLEW_MODEL_CASE3:
        /* The paper's eigenanalysis neglects the motor inertia (and the
         * damper): spring-free modes with j = 0. */
        bc->kind = SLEW_BC_SPRING;
        bc->ratio = spring;
        bc->hub_inertia = 0.0;
        if (kind == SLEW_MODEL_CASE3)
            *skip = 1;
        break;
    case SLEW_MODEL_OPEN_VOLTAGE:
        /* The modes of the free beam on its hub inertia (no spring, the
         * rigid mode first): they meet the plant's own hub condition, so
         * the model converges as servo does. */
        bc->kind = SLEW_BC_SPRING;
        bc->ratio = 0.0;
        bc->hub_inertia = d->hub_inertia_nd;
        break;
    default: /* SERVO */
        bc->kind = SLEW_BC_SPRING;
        bc->ratio = spring;
        bc->hub_inertia = d->hub_inertia_nd;
        break;
    }
}

/* x = [q; q'], A = [0 I; -M^-1 K, -M^-1 D], Bu = [0; M^-1 B]. M is
 * equilibrated to a unit diagonal first, so that its condition number does
 * not depend on units (M[0][0] is in kg m^2, the modal block is 1). */
static slew_status state_space(slew_model *m, double *work)
{
    size_t n = m->ndof, ns = m->nstates;
    lapack_int ln = (lapack_int)n;
    double *Ms = work;             /* n*n */
    double *X = work + n * n;      /* n*(2n+1): [K D B] */
    double *scale = X + n * (2 * n + 1);
    for (size_t i = 0; i < n; i++) {
        double mii = m->M[i + i * n];
        if (!(mii > 0)) {
            m->rcond_M = 0.0;
            return SLEW_ERR_ILLCOND;
        }
        scale[i] = 1.0 / sqrt(mii);
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            Ms[i + j * n] = scale[i] * m->M[i + j * n] * scale[j];
    double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ln, ln, Ms, ln);
    lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', ln, Ms, ln);
    if (info > 0) {
        m->rcond_M = 0.0; /* not positive definite: singular at best */
        return SLEW_ERR_ILLCOND;
    }
    if (info < 0)
        return SLEW_ERR_LAPACK;
    double rc = 0.0;
    info = LAPACKE_dpocon(LAPACK_COL_MAJOR, 'L', ln, Ms, ln, anorm, &rc);
    if (info != 0)
        return SLEW_ERR_LAPACK;
    m->rcond_M = rc;
    if (!(rc >= SLEW_RCOND_MIN))
        return SLEW_ERR_ILLCOND;
    /* Right-hand sides S K, S D, S B; then M^-1 Y = S Ms^-1 S Y. */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            X[i + j * n] = scale[i] * m->K[i + j * n];
            X[i + (n + j) * n] = scale[i] * m->D[i + j * n];
        }
    for (size_t i = 0; i < n; i++)
        X[i + 2 * n * n] = scale[i] * m->B[i];
    info = LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, (lapack_int)(2 * n + 1),
                          Ms, ln, X, ln);
    if (info != 0)
        return SLEW_ERR_LAPACK;
    memset(m->A, 0, ns * ns * sizeof *m->A);
    for (size_t i = 0; i < n; i++)
        m->A[i + (n + i) * ns] = 1.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            m->A[(n + i) + j * ns] = 0.0 - scale[i] * X[i + j * n];
            m->A[(n + i) + (n + j) * ns] =
                0.0 - scale[i] * X[i + (n + j) * n];
        }
    for (size_t i = 0; i < n; i++) {
        m->Bu[i] = 0.0;
        m->Bu[n + i] = scale[i] * X[i + 2 * n * n];
    }
    return SLEW_OK;
}

/* Coefficients of the outputs on q (docs/physics.md §10, §17): `pos[o]`
 * for outputs of the displacements (a row of C on q), `acc[o]` for those
 * of the accelerations (a row on q'', formed from A and Bu). NULL: none. */
typedef struct {
    double *pos[SLEW_OUT_COUNT];
    double *acc[SLEW_OUT_COUNT];
} output_map;

/* Rows of C and Du (docs/physics.md §10, "Outputs") before the state
 * space: the displacement outputs, and the voltage, current and torque of
 * the servo law on the hub (encoder) angle, whose rate has the same
 * coefficients on q'. */
static void outputs(slew_model *m, const output_map *om)
{
    const slew_system *s = &m->system;
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    double *C = m->C;
    const double *hp = om->pos[SLEW_OUT_HUB_ANGLE];
    memset(C, 0, no * ns * sizeof *C);
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        m->Du[o] = 0.0;
        if (om->pos[o] && o != SLEW_OUT_VOLTAGE)
            for (size_t j = 0; j < n; j++)
                C[o + j * no] = om->pos[o][j];
    }
    double ng = s->gear_ratio;
    if (m->closed_loop) {
        /* e_a = Kp (theta_ref - hub) - Kv hub', i_a = (e_a - Kb N_g hub')
         * / Ra (Eqs. 13, 17 with the inductance neglected; with it the
         * current is a state), torque N_g Kt i_a. */
        for (size_t j = 0; j < n; j++) {
            /* 0.0 - x: no negative zeros in the printed matrices */
            double pv = 0.0 - s->Kp * hp[j];
            double vv = 0.0 - s->Kv * hp[j];
            double iv = 0.0 - (s->Kv + s->Kb * ng) * hp[j] / s->Ra;
            C[SLEW_OUT_VOLTAGE + j * no] = pv;
            C[SLEW_OUT_VOLTAGE + (n + j) * no] = vv;
            C[SLEW_OUT_CURRENT + j * no] = pv / s->Ra;
            C[SLEW_OUT_CURRENT + (n + j) * no] = iv;
            C[SLEW_OUT_TORQUE + j * no] = ng * s->Kt * pv / s->Ra;
            C[SLEW_OUT_TORQUE + (n + j) * no] = ng * s->Kt * iv;
        }
        m->Du[SLEW_OUT_VOLTAGE] = s->Kp;
        m->Du[SLEW_OUT_CURRENT] = s->Kp / s->Ra;
        m->Du[SLEW_OUT_TORQUE] = ng * s->Kt * s->Kp / s->Ra;
        if (ns > 2 * n) { /* La > 0: the current is the last state */
            for (size_t j = 0; j < ns; j++)
                C[SLEW_OUT_CURRENT + j * no] = C[SLEW_OUT_TORQUE + j * no] = 0.0;
            C[SLEW_OUT_CURRENT + 2 * n * no] = 1.0;
            C[SLEW_OUT_TORQUE + 2 * n * no] = ng * s->Kt;
            m->Du[SLEW_OUT_CURRENT] = m->Du[SLEW_OUT_TORQUE] = 0.0;
        }
    } else if (m->kind == SLEW_MODEL_OPEN_VOLTAGE) {
        /* Voltage input e_a: i_a = (e_a - Kb N_g hub') / Ra, torque
         * N_g Kt i_a; with La the current is the last state. */
        m->Du[SLEW_OUT_VOLTAGE] = 1.0;
        if (ns > 2 * n) {
            C[SLEW_OUT_CURRENT + 2 * n * no] = 1.0;
            C[SLEW_OUT_TORQUE + 2 * n * no] = ng * s->Kt;
        } else {
            for (size_t j = 0; j < n; j++) {
                double iv = 0.0 - s->Kb * ng * hp[j] / s->Ra;
                C[SLEW_OUT_CURRENT + (n + j) * no] = iv;
                C[SLEW_OUT_TORQUE + (n + j) * no] = ng * s->Kt * iv;
            }
            m->Du[SLEW_OUT_CURRENT] = 1.0 / s->Ra;
            m->Du[SLEW_OUT_TORQUE] = ng * s->Kt / s->Ra;
        }
    } else {
        /* Torque input tau = N_g Kt i_a: the current that makes it, and the
         * voltage that drives that current against the back-emf,
         * e_a = Ra i_a + Kb N_g hub'. */
        for (size_t j = 0; j < n; j++)
            C[SLEW_OUT_VOLTAGE + (n + j) * no] = s->Kb * ng * hp[j];
        m->Du[SLEW_OUT_VOLTAGE] = s->Ra / (ng * s->Kt);
        m->Du[SLEW_OUT_CURRENT] = 1.0 / (ng * s->Kt);
        m->Du[SLEW_OUT_TORQUE] = 1.0;
    }
}

/* The armature current as the last state (La > 0, closed loops;
 * docs/physics.md §17): state_space has put M^-1 F (F = N_g Kt times the
 * encoder's coefficients) into Bu's rate rows; it becomes the current's
 * column of A, and the current's own row is
 * La i' = Kp (theta_ref - hub) - (Kv + Kb N_g) hub' - Ra i. */
static void electrical_state(slew_model *m, const double *hub)
{
    const slew_system *s = &m->system;
    size_t n = m->ndof, ns = m->nstates, e = 2 * n;
    for (size_t i = 0; i < n; i++) {
        m->A[(n + i) + e * ns] = m->Bu[n + i];
        m->Bu[n + i] = 0.0;
    }
    /* The voltage plant: La i' = e_a - Kb N_g hub' - Ra i, e_a the input */
    const int volt = m->kind == SLEW_MODEL_OPEN_VOLTAGE;
    double kp = volt ? 0.0 : s->Kp;
    double kv = (volt ? 0.0 : s->Kv) + s->Kb * s->gear_ratio;
    for (size_t j = 0; j < n; j++) {
        m->A[e + j * ns] = 0.0 - kp * hub[j] / s->La;
        m->A[e + (n + j) * ns] = 0.0 - kv * hub[j] / s->La;
    }
    m->A[e + e * ns] = -s->Ra / s->La;
    m->Bu[e] = (volt ? 1.0 : s->Kp) / s->La;
}

/* The acceleration outputs c^T q'' = c^T (rows n.. of A x + Bu u), once A
 * and Bu exist: exact for the model, static value 0. */
static void acceleration_outputs(slew_model *m, const output_map *om)
{
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        const double *a = om->acc[o];
        if (!a)
            continue;
        for (size_t c = 0; c < ns; c++) {
            double acc = 0.0;
            for (size_t j = 0; j < n; j++)
                acc += a[j] * m->A[(n + j) + c * ns];
            m->C[o + c * no] = 0.0 + acc;
        }
        double du = 0.0;
        for (size_t j = 0; j < n; j++)
            du += a[j] * m->Bu[n + j];
        m->Du[o] = 0.0 + du;
    }
}

/* Mode-acceleration (static residual) correction of the servo model. Its
 * modes carry the spring in their boundary condition, so the static rigid
 * rotation u = x theta_ref is only a slowly converging series of them: the
 * truncated hub gain sum k Gamma_i^2 / w_i^2 stays below 1 with an error
 * of order 1/N (0.957 at 4 modes on the default system), and the tip
 * deflection settles at a spurious offset. Feeding the missing static part
 * of each output straight through makes every static output exact (hub,
 * root and tip angle 1, payload at L + c, tip deflection, strain, voltage
 * and current 0) and leaves the poles alone; the acceleration outputs
 * vanish at any equilibrium already. The rate terms of voltage and current
 * get no correction: theta_ref' is not an input of the model. The model's
 * own static state per rad of theta_ref, from K_s q* = B_s (the second-
 * order form is far better conditioned than A: a stiff shaft or a small
 * La would make A x* = -Bu look singular): K_s = K, B_s = B; with La the
 * servo's spring k g g^T and force k g act through the current, which is
 * i* = Kp (1 - g q*) / Ra at rest. */
static slew_status servo_static_state(const slew_model *m, const double *hub,
                                      double *xs)
{
    const slew_system *s = &m->system;
    size_t n = m->ndof, ns = m->nstates;
    const int elec = ns > 2 * n;
    const double k = m->derived.k;
    double *Ks = malloc(n * n * sizeof *Ks);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    slew_status st = SLEW_ERR_NOMEM;
    if (Ks && ipiv) {
        memset(xs, 0, ns * sizeof *xs);
        for (size_t j = 0; j < n; j++) {
            for (size_t i = 0; i < n; i++)
                Ks[i + j * n] = m->K[i + j * n] +
                                (elec ? k * hub[i] * hub[j] : 0.0);
            xs[j] = elec ? k * hub[j] : m->B[j];
        }
        lapack_int info =
            LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, Ks,
                          (lapack_int)n, ipiv, xs, (lapack_int)n);
        st = info == 0 ? SLEW_OK : info > 0 ? SLEW_ERR_ILLCOND : SLEW_ERR_LAPACK;
        if (st == SLEW_OK && elec) {
            double gq = 0.0;
            for (size_t j = 0; j < n; j++)
                gq += hub[j] * xs[j];
            xs[2 * n] = s->Kp * (1.0 - gq) / s->Ra;
        }
    }
    free(Ks);
    free(ipiv);
    return st;
}

static slew_status servo_static_correction(slew_model *m,
                                           const output_map *om)
{
    const slew_system *s = &m->system;
    size_t ns = m->nstates, no = SLEW_OUT_COUNT;
    double *xs = malloc(ns * sizeof *xs);
    if (!xs)
        return SLEW_ERR_NOMEM;
    slew_status st = servo_static_state(m, om->pos[SLEW_OUT_HUB_ANGLE], xs);
    const double exact[SLEW_OUT_COUNT] = {
        [SLEW_OUT_HUB_ANGLE] = 1.0,
        [SLEW_OUT_TIP_ANGLE] = 1.0,
        [SLEW_OUT_ROOT_ANGLE] = 1.0,
        [SLEW_OUT_PAYLOAD_POSITION] = s->length + s->payload_offset,
    };
    for (int o = 0; o < SLEW_OUT_COUNT && st == SLEW_OK; o++) {
        if (om->acc[o])
            continue;
        double y = m->Du[o];
        for (size_t i = 0; i < ns; i++)
            y += m->C[o + i * no] * xs[i];
        m->Du[o] += exact[o] - y;
    }
    free(xs);
    return st;
}

/* With theta and a shaft, the coordinate g becomes the shaft's twist
 * theta_s = theta_g - theta (q_old = T q_new, T = I + e_g e_t^T; X -> T^T X T
 * and v -> T^T v). The rigid rotation of the whole drive is then theta
 * alone: K's theta column is exactly 0 for the open loops, whose rigid
 * mode slew_model_poles then deflates exactly, instead of resolving the
 * slow friction pole next to it only to sqrt(eps). */
static void twist_coordinates(slew_model *m, output_map *om, layout l)
{
    size_t n = m->ndof, g = l.g, t = l.t;
    double *X[] = {m->M, m->D, m->K};
    for (size_t k = 0; k < 3; k++) {
        for (size_t i = 0; i < n; i++) /* X T: column t += column g */
            X[k][i + t * n] += X[k][i + g * n];
        for (size_t j = 0; j < n; j++) /* T^T (X T): row t += row g */
            X[k][t + j * n] += X[k][g + j * n];
    }
    m->B[t] += m->B[g];
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        if (om->pos[o])
            om->pos[o][t] += om->pos[o][g];
        if (om->acc[o])
            om->acc[o][t] += om->acc[o][g];
    }
}

/* Per-mode SI quantities of the basis (docs/physics.md §7). */
typedef struct {
    double w2, w;    /* omega_i^2, omega_i */
    double gam;      /* Gamma_i = phi_i'(0) */
    double tip;      /* phi_i(L) */
    double tipslope; /* phi_i'(L) */
    double inertia;  /* I_i, with the payload */
    double curv_g;   /* phi_i''(x_g) */
} mode_si;

static void modes_to_si(const slew_system *sys, const slew_derived *d,
                        const slew_mode *md, size_t nf, mode_si *ms)
{
    const double L = sys->length, srl = sqrt(sys->rho * L);
    const double xg = sys->gauge_at / L;
    for (size_t i = 0; i < nf; i++) {
        const slew_mode *mo = &md[i];
        double tipd[4], gd[4];
        slew_mode_eval(mo, 1.0, tipd);
        slew_mode_eval(mo, xg, gd);
        ms[i].w = mo->beta * mo->beta / d->tau0;
        ms[i].w2 = ms[i].w * ms[i].w;
        ms[i].gam = mo->slope0 / (L * srl);
        ms[i].tip = mo->tip / srl;
        ms[i].tipslope = tipd[1] / (L * srl);
        ms[i].inertia = mo->inertia * srl * L; /* sqrt(rho L^3) */
        ms[i].curv_g = gd[2] / (L * L * srl);
    }
}

slew_status slew_model_create(const slew_system *sys, slew_model_kind kind,
                              size_t modes, slew_model **out, double *rcond)
{
    if (rcond)
        *rcond = NAN;
    if (!out)
        return SLEW_ERR_ARG;
    *out = NULL;
    if (!sys || (int)kind < 0 || kind >= SLEW_MODEL_KIND_COUNT || modes < 1)
        return SLEW_ERR_ARG;
    if (modes > SLEW_MODEL_MAX_MODES)
        return SLEW_ERR_RANGE;
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    /* Rig extensions the truncated models do not build yet are refused,
     * never ignored (docs/physics.md §17). */
    if (slew_system_features(sys) & ~SLEW_MODEL_FEATURES)
        return SLEW_ERR_UNSUPPORTED;
    if (kind == SLEW_MODEL_AUTO)
        kind = d.paper_case == 1   ? SLEW_MODEL_CASE1
               : d.paper_case == 2 ? SLEW_MODEL_CASE2
                                   : SLEW_MODEL_CASE3;

    if ((kind == SLEW_MODEL_CASE1 || kind == SLEW_MODEL_CASE2 ||
         kind == SLEW_MODEL_CASE3) &&
        d.ratio > SLEW_MODEL_RATIO_MAX)
        return SLEW_ERR_RANGE;

    /* Without position feedback (Kp = 0, kappa = 0) the servo's basis, the
     * closed-loop modes, starts with a rigid-body mode: w_1 = 0, so there is
     * no static position to correct to, and theta_ref (B = k Gamma = 0)
     * does not act at all. */
    if (kind == SLEW_MODEL_SERVO && d.ratio == 0)
        return SLEW_ERR_UNSUPPORTED;
    /* The armature inductance makes the current a state of the closed
     * loop. A torque input takes the current as given, so its voltage
     * output would miss La di/dt: refused. */
    const int volt = kind == SLEW_MODEL_OPEN_VOLTAGE;
    const int closed = kind != SLEW_MODEL_OPEN_CLAMPED &&
                       kind != SLEW_MODEL_OPEN_PINNED && !volt;
    const int elec = sys->La > 0;
    if (elec && !closed && !volt)
        return SLEW_ERR_UNSUPPORTED;

    slew_bc bc;
    size_t ncompute, skip;
    slew_model_basis_(kind, &d, modes, &bc, &ncompute, &skip);
    size_t nf = ncompute - skip; /* flexible coordinates */
    layout l = layout_of(kind, sys, nf);
    size_t n = l.q0 + nf, ns = 2 * n + (elec ? 1 : 0), no = SLEW_OUT_COUNT;

    slew_model *m = calloc(1, sizeof *m);
    slew_mode *md = malloc(ncompute * sizeof *md);
    mode_si *ms = malloc(nf * sizeof *ms);
    /* M D K (n*n each), B, A, Bu, C, Du; then scratch: output
     * coefficients (8 n), state-space work n*n + n*(2n+1) + n */
    size_t total = 3 * n * n + n + ns * ns + ns + no * ns + no + 8 * n +
                   n * n + n * (2 * n + 1) + n;
    double *blk = calloc(total, sizeof *blk);
    if (!m || !md || !ms || !blk) {
        free(m);
        free(md);
        free(ms);
        free(blk);
        return SLEW_ERR_NOMEM;
    }
    m->kind = kind;
    m->modes = modes;
    m->ndof = n;
    m->nstates = ns;
    m->closed_loop = closed;
    m->system = *sys;
    m->derived = d;
    m->rcond_M = NAN;
    double *p = blk;
    m->M = p, p += n * n;
    m->D = p, p += n * n;
    m->K = p, p += n * n;
    m->B = p, p += n;
    m->A = p, p += ns * ns;
    m->Bu = p, p += ns;
    m->C = p, p += no * ns;
    m->Du = p, p += no;
    output_map om = {{0}, {0}};
    const slew_output pos_out[] = {
        SLEW_OUT_HUB_ANGLE, SLEW_OUT_ROOT_ANGLE, SLEW_OUT_TIP_DEFLECTION,
        SLEW_OUT_TIP_ANGLE, SLEW_OUT_PAYLOAD_POSITION, SLEW_OUT_STRAIN};
    for (size_t k = 0; k < sizeof pos_out / sizeof *pos_out; k++)
        om.pos[pos_out[k]] = p, p += n;
    om.acc[SLEW_OUT_TIP_ACCELERATION] = p, p += n;
    om.acc[SLEW_OUT_ROOT_MOMENT] = p, p += n;
    double *work = p;

    st = slew_modes(&bc, ncompute, md);
    if (st == SLEW_OK)
        modes_to_si(sys, &d, md + skip, nf, ms);
    free(md);
    if (st != SLEW_OK) {
        free(ms);
        slew_model_free(&m);
        return st;
    }

    const double L = sys->length, c = sys->payload_offset;
    const double ks = sys->shaft_stiffness, k = d.k;
    const double half_h = 0.5 * sys->thickness;
    /* The spring of the basis' boundary condition [N m/rad] and the one
     * the coordinates put on the beam root: the beam's own stiffness in
     * the basis is diag(w^2) - k_b Gamma Gamma^T, so the root spring adds
     * (k_root - k_b) Gamma Gamma^T. That difference is exactly 0 for the
     * paper's models and servo without a shaft and inductance (k_root =
     * k_b = k) and for the open loops (k_b = 0, or Gamma = 0). */
    const double kb = bc.kind != SLEW_BC_SPRING ? 0.0
                      : l.shaft || volt         ? bc.ratio * sys->EI / L
                                                : k;
    /* With La the servo's spring and its electrical damping act through
     * the current (a state), not as a stiffness and a damper. */
    const double k_mech = closed && !elec ? k : 0.0;
    const double dk = (l.shaft ? ks : k_mech) - kb;
    /* The servo basis carries J = J_m + J_h at the hub; behind a shaft the
     * beam root carries J_h only. */
    const double dj = (!l.theta && l.shaft) ? 0.0 - d.J_motor : 0.0;
    const double T = sys->kelvin_voigt, zeta = sys->modal_damping;
    /* The hub damper: the servo's (closed loops), the back-emf's through
     * Ra (the voltage plant without La; with La it acts through the
     * current), the bearing's alone (torque input). */
    const double ng2 = sys->gear_ratio * sys->gear_ratio;
    const double b_hub = closed && !elec ? d.b_v
                         : volt && !elec ? (sys->cv + sys->Kb * sys->Kt / sys->Ra) * ng2
                                         : sys->cv * ng2;

    double *M = m->M, *D = m->D, *K = m->K, *B = m->B;
    for (size_t i = 0; i < nf; i++) {
        size_t r = l.q0 + i;
        const mode_si *mi = &ms[i];
        for (size_t j = 0; j < nf; j++) {
            size_t cj = l.q0 + j;
            double gg = mi->gam * ms[j].gam;
            M[r + cj * n] = (i == j ? 1.0 : 0.0) + dj * gg;
            K[r + cj * n] = (i == j ? mi->w2 : 0.0) + dk * gg;
            /* Kelvin-Voigt: T times the beam's stiffness in the basis
             * (docs/physics.md §17). */
            D[r + cj * n] = 0.0 + T * ((i == j ? mi->w2 : 0.0) - kb * gg);
            if (!l.theta && !l.shaft)
                D[r + cj * n] += b_hub * gg; /* servo: damper on the hub */
        }
        D[r + r * n] += 2.0 * zeta * mi->w;
        om.pos[SLEW_OUT_ROOT_ANGLE][r] = mi->gam;
        om.pos[SLEW_OUT_TIP_DEFLECTION][r] = mi->tip - L * mi->gam;
        om.pos[SLEW_OUT_TIP_ANGLE][r] = mi->tip / L;
        om.pos[SLEW_OUT_PAYLOAD_POSITION][r] = mi->tip + c * mi->tipslope;
        om.pos[SLEW_OUT_STRAIN][r] = 0.0 + half_h * mi->curv_g;
        om.acc[SLEW_OUT_TIP_ACCELERATION][r] = mi->tip;
        /* The root moment is minus the rate of the beam's moment of
         * momentum about the hub (beam and payload, not the hub). Case 3
         * drops the inertia couplings from its dynamics (Eq. 31a), so
         * from its moment of momentum too. */
        om.acc[SLEW_OUT_ROOT_MOMENT][r] =
            kind == SLEW_MODEL_CASE3 ? 0.0 : 0.0 - mi->inertia;
    }
    if (l.theta) {
        size_t t = l.t;
        /* The rigid rotation x theta: the beam, the payload and the hub
         * inertia (all of J without a shaft, as the paper's Eq. 18; J_h
         * only behind a shaft). */
        M[t + t * n] = d.I_b + d.I_payload +
                       (l.shaft ? sys->hub_inertia : d.J);
        double kroot = l.shaft ? ks : k_mech;
        K[t + t * n] = kroot;
        for (size_t i = 0; i < nf; i++) {
            size_t r = l.q0 + i;
            /* Case 3 drops the inertia coupling (Eq. 31a). */
            double Ii = kind == SLEW_MODEL_CASE3 ? 0.0 : ms[i].inertia;
            M[r + t * n] = M[t + r * n] = Ii;
            /* 0.0 + x: k = 0 (no position feedback) gives +0, not -0 */
            K[r + t * n] = K[t + r * n] = 0.0 + kroot * ms[i].gam;
        }
        om.pos[SLEW_OUT_ROOT_ANGLE][t] = 1.0;
        om.pos[SLEW_OUT_TIP_ANGLE][t] = 1.0;
        om.pos[SLEW_OUT_PAYLOAD_POSITION][t] = L + c;
        om.acc[SLEW_OUT_TIP_ACCELERATION][t] = L;
        om.acc[SLEW_OUT_ROOT_MOMENT][t] = 0.0 - (d.I_b + d.I_payload);
    }
    /* Where the servo (or the input torque) and the hub damper act: the
     * motor-side angle behind a shaft; else the rigid coordinate for the
     * paper's models (Eqs. 11, 18, 19: the spring on the sensor angle
     * theta + sum Gamma_i q_i, the damper on theta' only) and the hub
     * angle sum Gamma_i q_i for servo (in its modes and in D above). */
    const double *root = om.pos[SLEW_OUT_ROOT_ANGLE];
    double *hub = om.pos[SLEW_OUT_HUB_ANGLE];
    if (l.shaft) {
        size_t g = l.g;
        M[g + g * n] = d.J_motor;
        D[g + g * n] = b_hub;
        K[g + g * n] = ks + k_mech;
        for (size_t j = 0; j < n; j++)
            if (j != g) /* the shaft pulls theta_g towards the root */
                K[g + j * n] = K[j + g * n] = 0.0 - ks * root[j];
        B[g] = closed ? k_mech : volt ? sys->gear_ratio * sys->Kt / sys->Ra : 1.0;
        hub[g] = 1.0;
    } else {
        for (size_t j = 0; j < n; j++)
            hub[j] = root[j];
        if (l.theta) {
            D[l.t + l.t * n] = b_hub;
            if (closed)
                for (size_t j = 0; j < n; j++)
                    B[j] = 0.0 + k_mech * hub[j];
            else
                B[l.t] = 1.0; /* per N m of torque */
        } else { /* servo's theta_ref, the voltage plant's volts */
            double per = volt ? sys->gear_ratio * sys->Kt / sys->Ra : k;
            for (size_t j = 0; j < n; j++)
                B[j] = 0.0 + per * hub[j];
        }
    }
    if (l.shaft && l.theta)
        twist_coordinates(m, &om, l);
    if (elec) /* F: the generalized force per ampere, on the encoder */
        for (size_t j = 0; j < n; j++)
            B[j] = 0.0 + sys->gear_ratio * sys->Kt * hub[j];
    outputs(m, &om);
    free(ms);
    /* M D K B A Bu C Du are one run of the block. A system whose scales
     * overflow (EI = 1e308 with Ra = 1e300) can leave inf or NaN here: it
     * is refused before LAPACK sees it (dpotrf would call a NaN pivot "not
     * positive definite"), and again once A and Bu are formed. */
    size_t nmodel = 3 * n * n + n + ns * ns + ns + no * ns + no;
    if (st == SLEW_OK)
        st = slew_all_finite_(m->M, nmodel) ? state_space(m, work)
                                            : SLEW_ERR_RANGE;
    if (st == SLEW_OK && elec)
        electrical_state(m, hub);
    if (st == SLEW_OK) {
        acceleration_outputs(m, &om);
        if (kind == SLEW_MODEL_SERVO)
            st = servo_static_correction(m, &om);
    }
    if (st == SLEW_OK && !slew_all_finite_(m->M, nmodel))
        st = SLEW_ERR_RANGE;
    if (rcond)
        *rcond = m->rcond_M;
    if (st != SLEW_OK) {
        slew_model_free(&m);
        return st;
    }
    *out = m;
    return SLEW_OK;
}

/* The steady state of a model (slew.h): A x = -Bu u. */
slew_status slew_model_equilibrium(const slew_model *m, double u, double *x)
{
    if (!m || !m->A || !m->Bu || !x || !isfinite(u) ||
        m->ndof == 0 ||
        (m->nstates != 2 * m->ndof && m->nstates != 2 * m->ndof + 1))
        return SLEW_ERR_ARG;
    const size_t n = m->nstates;
    if (!slew_all_finite_(m->A, n * n) || !slew_all_finite_(m->Bu, n))
        return SLEW_ERR_ARG;
    double *LU = malloc(n * n * sizeof *LU);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    if (!LU || !ipiv) {
        free(LU);
        free(ipiv);
        return SLEW_ERR_NOMEM;
    }
    memcpy(LU, m->A, n * n * sizeof *LU);
    double rcond;
    int rc = slew_lu_rcond_(LU, n, ipiv, &rcond);
    slew_status st = SLEW_OK;
    if (rc != 0 || !(rcond > 1e3 * DBL_EPSILON)) {
        st = SLEW_ERR_ILLCOND;
    } else {
        for (size_t i = 0; i < n; i++)
            x[i] = -m->Bu[i] * u;
        if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)n, 1, LU,
                           (lapack_int)n, ipiv, x, (lapack_int)n) != 0)
            st = SLEW_ERR_LAPACK;
        else if (!slew_all_finite_(x, n))
            st = SLEW_ERR_RANGE;
    }
    free(LU);
    free(ipiv);
    return st;
}
