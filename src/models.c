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

static const char *const model_names[SLEW_MODEL_COUNT_] = {
    [SLEW_MODEL_OPEN_CLAMPED] = "open-clamped",
    [SLEW_MODEL_OPEN_PINNED] = "open-pinned",
    [SLEW_MODEL_CASE1] = "case1",
    [SLEW_MODEL_CASE2] = "case2",
    [SLEW_MODEL_CASE3] = "case3",
    [SLEW_MODEL_SERVO] = "servo",
    [SLEW_MODEL_AUTO] = "auto",
};

static const char *const output_names[SLEW_OUT_COUNT] = {
    [SLEW_OUT_HUB_ANGLE] = "hub_angle",
    [SLEW_OUT_TIP_DEFLECTION] = "tip_deflection",
    [SLEW_OUT_TIP_ANGLE] = "tip_angle",
    [SLEW_OUT_VOLTAGE] = "voltage",
    [SLEW_OUT_CURRENT] = "current",
    [SLEW_OUT_TORQUE] = "torque",
};

const char *slew_model_name(slew_model_kind kind)
{
    if ((int)kind < 0 || kind >= SLEW_MODEL_COUNT_)
        return "unknown";
    return model_names[kind];
}

slew_status slew_model_parse(const char *name, slew_model_kind *kind)
{
    if (!name || !kind)
        return SLEW_ERR_ARG;
    for (int i = 0; i < SLEW_MODEL_COUNT_; i++) {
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
static size_t first_mode_number(slew_model_kind kind)
{
    return kind == SLEW_MODEL_CASE3 ? 2 : 1;
}

static int has_theta(slew_model_kind kind)
{
    return kind != SLEW_MODEL_SERVO;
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
    size_t dof = i % m->ndof;
    const char *dot = i >= m->ndof ? "_dot" : "";
    int n;
    if (has_theta(m->kind) && dof == 0)
        n = snprintf(buf, len, "theta%s", dot);
    else {
        size_t mode = dof - (has_theta(m->kind) ? 1 : 0) +
                      first_mode_number(m->kind);
        n = snprintf(buf, len, "q%zu%s", mode, dot);
    }
    return (n < 0 || (size_t)n >= len) ? SLEW_ERR_RANGE : SLEW_OK;
}

/* The basis the model is built on: which eigenproblem, how many modes to
 * compute, how many leading ones to skip. */
static void basis_of(slew_model_kind kind, const slew_derived *d,
                     size_t modes, slew_bc *bc, size_t *ncompute,
                     size_t *skip)
{
    memset(bc, 0, sizeof *bc);
    *ncompute = modes;
    *skip = 0;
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
        bc->ratio = d->ratio;
        bc->hub_inertia = 0.0;
        if (kind == SLEW_MODEL_CASE3)
            *skip = 1;
        break;
    default: /* SERVO */
        bc->kind = SLEW_BC_SPRING;
        bc->ratio = d->ratio;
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

/* Rows of C and Du (docs/physics.md §10, "Outputs"). hp = coefficients of the
 * sensor's hub angle theta + sum Gamma_i q_i on q; the hub rate has the
 * same coefficients on q'. */
static void outputs(slew_model *m, const double *hp, const double *tipdef,
                    const double *tipang)
{
    const slew_system *s = &m->system;
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    double *C = m->C;
    memset(C, 0, no * ns * sizeof *C);
    for (size_t j = 0; j < n; j++) {
        C[SLEW_OUT_HUB_ANGLE + j * no] = hp[j];
        C[SLEW_OUT_TIP_DEFLECTION + j * no] = tipdef[j];
        C[SLEW_OUT_TIP_ANGLE + j * no] = tipang[j];
    }
    double ng = s->gear_ratio;
    for (int o = 0; o < SLEW_OUT_COUNT; o++)
        m->Du[o] = 0.0;
    if (m->closed_loop) {
        /* e_a = Kp (theta_ref - hub) - Kv hub', i_a = (e_a - Kb N_g hub')
         * / Ra (Eqs. 13, 17 with the inductance neglected), torque N_g Kt
         * i_a. */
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

/* Mode-acceleration (static residual) correction of the servo model. Its
 * modes carry the spring in their boundary condition, so the static rigid
 * rotation u = x theta_ref is only a slowly converging series of them: the
 * truncated hub gain sum k Gamma_i^2 / w_i^2 stays below 1 with an error
 * of order 1/N (0.957 at 4 modes on the default system), and the tip
 * deflection settles at a spurious offset. Feeding the missing static part
 * of each output straight through makes every static output exact (hub
 * and tip angle 1, tip deflection 0, no voltage at rest) and leaves the
 * poles alone. The rate terms of voltage and current get no correction:
 * theta_ref' is not an input of the model. */
static void servo_static_correction(slew_model *m, const double *w2,
                                    const double *hp, const double *tipdef,
                                    const double *tipang)
{
    const slew_system *s = &m->system;
    double gh = 0.0, gd = 0.0, ga = 0.0;
    for (size_t i = 0; i < m->ndof; i++) {
        double qs = m->B[i] / w2[i]; /* static modal coordinate per rad */
        gh += hp[i] * qs;
        gd += tipdef[i] * qs;
        ga += tipang[i] * qs;
    }
    m->Du[SLEW_OUT_HUB_ANGLE] = 1.0 - gh;
    m->Du[SLEW_OUT_TIP_DEFLECTION] = 0.0 - gd;
    m->Du[SLEW_OUT_TIP_ANGLE] = 1.0 - ga;
    /* e_a = Kp (theta_ref - hub): its feedthrough is Kp (1 - Du_hub). */
    double ev = s->Kp * gh;
    m->Du[SLEW_OUT_VOLTAGE] = ev;
    m->Du[SLEW_OUT_CURRENT] = ev / s->Ra;
    m->Du[SLEW_OUT_TORQUE] = s->gear_ratio * s->Kt * ev / s->Ra;
}

slew_status slew_model_create(const slew_system *sys, slew_model_kind kind,
                              size_t modes, slew_model **out, double *rcond)
{
    if (rcond)
        *rcond = NAN;
    if (!out)
        return SLEW_ERR_ARG;
    *out = NULL;
    if (!sys || (int)kind < 0 || kind >= SLEW_MODEL_COUNT_ || modes < 1)
        return SLEW_ERR_ARG;
    if (modes > SLEW_MODEL_MAX_MODES)
        return SLEW_ERR_RANGE;
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return st;
    /* Rig extensions the truncated models do not build yet are refused,
     * never ignored (docs/physics.md §15). */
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

    slew_bc bc;
    size_t ncompute, skip;
    basis_of(kind, &d, modes, &bc, &ncompute, &skip);
    size_t nf = ncompute - skip; /* flexible coordinates */
    size_t th = has_theta(kind) ? 1 : 0;
    size_t n = nf + th, ns = 2 * n, no = SLEW_OUT_COUNT;

    slew_model *m = calloc(1, sizeof *m);
    slew_mode *md = malloc(ncompute * sizeof *md);
    /* M D K (n*n each), B, A, Bu, C, Du; then scratch: per-mode SI values
     * (4 n), output coefficients (3 n), state-space work n*n + n*(2n+1) + n */
    size_t total = 3 * n * n + n + ns * ns + ns + no * ns + no + 7 * n +
                   n * n + n * (2 * n + 1) + n;
    double *blk = calloc(total, sizeof *blk);
    if (!m || !md || !blk) {
        free(m);
        free(md);
        free(blk);
        return SLEW_ERR_NOMEM;
    }
    m->kind = kind;
    m->modes = modes;
    m->ndof = n;
    m->nstates = ns;
    m->closed_loop = kind != SLEW_MODEL_OPEN_CLAMPED &&
                     kind != SLEW_MODEL_OPEN_PINNED;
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
    double *w2 = p, *gam = p + n, *tipd = p + 2 * n, *inert = p + 3 * n;
    double *hp = p + 4 * n, *tipdef = p + 5 * n, *tipang = p + 6 * n;
    p += 7 * n;
    double *work = p;

    st = slew_modes(&bc, ncompute, md);
    if (st != SLEW_OK) {
        free(md);
        slew_model_free(&m);
        return st;
    }
    const double L = sys->length, rho = sys->rho;
    const double srl = sqrt(rho * L);
    for (size_t i = 0; i < nf; i++) {
        const slew_mode *mo = &md[skip + i];
        double w = mo->beta * mo->beta / d.tau0;
        w2[i] = w * w;
        gam[i] = mo->slope0 / (L * srl);
        tipd[i] = mo->tip / srl;
        inert[i] = mo->inertia * srl * L; /* sqrt(rho L^3) */
    }
    free(md);

    double *M = m->M, *D = m->D, *K = m->K, *B = m->B;
    if (th) {
        M[0] = d.I_b + d.J;
        for (size_t i = 0; i < nf; i++) {
            size_t r = 1 + i;
            M[r + r * n] = 1.0;
            K[r + r * n] = w2[i];
            /* Case 3 drops the inertia coupling (Eq. 31a). */
            double Ii = kind == SLEW_MODEL_CASE3 ? 0.0 : inert[i];
            M[r] = M[r * n] = Ii;
        }
        if (m->closed_loop) {
            /* Eqs. 19, 26-28, 31: the servo spring k on the sensor angle,
             * the hub damper on theta' only (the paper's Eq. 18). */
            D[0] = d.b_v;
            K[0] = d.k;
            B[0] = d.k;
            for (size_t i = 0; i < nf; i++) {
                size_t r = 1 + i;
                /* 0.0 + x: k = 0 (no position feedback) gives +0, not -0 */
                K[r] = K[r * n] = 0.0 + d.k * gam[i];
                B[r] = 0.0 + d.k * gam[i];
            }
        } else {
            /* Eq. 11: the torque drives theta only. */
            D[0] = sys->cv * sys->gear_ratio * sys->gear_ratio;
            B[0] = 1.0;
        }
        hp[0] = 1.0;
        tipdef[0] = 0.0; /* u(L) - L u'(0): the rigid rotation cancels */
        tipang[0] = 1.0;
        for (size_t i = 0; i < nf; i++) {
            hp[1 + i] = gam[i];
            tipdef[1 + i] = tipd[i] - L * gam[i];
            tipang[1 + i] = tipd[i] / L;
        }
    } else {
        /* Servo modes: mass-normalized with the hub inertia in the weight,
         * so M = I and K = diag(w^2); the spring is inside the modes, the
         * damper acts on the hub rate sum Gamma_j q_j'. */
        for (size_t i = 0; i < nf; i++) {
            M[i + i * n] = 1.0;
            K[i + i * n] = w2[i];
            B[i] = d.k * gam[i];
            for (size_t j = 0; j < nf; j++)
                D[i + j * n] = d.b_v * gam[i] * gam[j];
            hp[i] = gam[i];
            tipdef[i] = tipd[i] - L * gam[i];
            tipang[i] = tipd[i] / L;
        }
    }
    outputs(m, hp, tipdef, tipang);
    if (kind == SLEW_MODEL_SERVO)
        servo_static_correction(m, w2, hp, tipdef, tipang);
    /* M D K B A Bu C Du are one run of the block. A system whose scales
     * overflow (EI = 1e308 with Ra = 1e300) can leave inf or NaN here: it
     * is refused before LAPACK sees it (dpotrf would call a NaN pivot "not
     * positive definite"), and again once A and Bu are formed. */
    size_t nmodel = 3 * n * n + n + ns * ns + ns + no * ns + no;
    st = slew_all_finite_(m->M, nmodel) ? state_space(m, work)
                                        : SLEW_ERR_RANGE;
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
