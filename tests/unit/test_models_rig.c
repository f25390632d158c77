/* The rig extensions of the truncated models (issue 10, docs/physics.md
 * §16): the new outputs and their static values, gains of either sign and
 * Kp = 0, the tip payload, Kelvin-Voigt and modal damping, the compliant
 * shaft. Entry-wise agreement with the independent mpmath assembly is in
 * test_models.c (tests/ref/models.json, systems rig-damped and rig-shaft);
 * these are the properties that must hold whatever the numbers. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

#include "slew.h"
#include "test_util.h"

static const slew_model_kind CLOSED[] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                         SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
#define NCLOSED (sizeof CLOSED / sizeof *CLOSED)

/* The default rig with a strain gauge, structural damping and a shaft. */
static void rig(slew_system *s, int shaft)
{
    slew_system_default(s);
    s->thickness = 0.003;
    s->gauge_at = 0.1;
    s->kelvin_voigt = 1e-4;
    if (shaft) {
        s->shaft_stiffness = 50.0;
        s->hub_inertia = 1e-3;
    }
}

/* y = C x + Du u at the equilibrium of a constant theta_ref = 1. */
static void static_outputs(const slew_model *m, double *y)
{
    double *x = malloc(m->nstates * sizeof *x);
    assert_non_null(x);
    assert_int_equal(slew_model_equilibrium(m, 1.0, x), SLEW_OK);
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        y[o] = m->Du[o];
        for (size_t i = 0; i < m->nstates; i++)
            y[o] += m->C[o + i * SLEW_OUT_COUNT] * x[i];
    }
    free(x);
}

/* At rest under theta_ref = 1 every closed loop is the rigid rotation:
 * encoder, root and tip at 1 rad, payload at L + c, no deflection, strain,
 * root moment, acceleration or voltage. The servo model gets there through
 * its static correction, the paper's models by their equilibrium. */
static void static_outputs_are_exact(void **state)
{
    (void)state;
    for (int shaft = 0; shaft < 4; shaft++)
        for (size_t k = 0; k < NCLOSED; k++) {
            slew_system s;
            rig(&s, shaft & 1);
            s.length = 0.8;
            s.La = shaft & 2 ? 2e-3 : 0.0;
            slew_model *m = model_built(&s, CLOSED[k], 4);
            double y[SLEW_OUT_COUNT];
            static_outputs(m, y);
            const double want[SLEW_OUT_COUNT] = {
                [SLEW_OUT_HUB_ANGLE] = 1, [SLEW_OUT_TIP_ANGLE] = 1,
                [SLEW_OUT_ROOT_ANGLE] = 1, [SLEW_OUT_PAYLOAD_POSITION] = 0.8};
            for (int o = 0; o < SLEW_OUT_COUNT; o++) {
                double scale = fabs(m->Du[o]) + 1.0;
                if (!(fabs(y[o] - want[o]) <= 1e-10 * scale))
                    print_error("%s shaft %d %s: %g\n", slew_model_name(m->kind),
                                shaft, slew_output_name((slew_output)o), y[o]);
                assert_close(y[o], want[o], 0, 1e-10 * scale);
            }
            slew_model_free(&m);
        }
}

/* Tip acceleration is the second derivative of u(L) = L tip_angle:
 * H_acc = -w^2 L H_tip (the paper's models: no feedthrough on the tip
 * angle); the root moment obeys the hub's equation of motion, EI u''(0) =
 * J theta'' + b_v theta' - k (theta_ref - theta_h) (case 1: Gamma = 0, so
 * theta_h = theta; the paper puts J and b_v on theta). */
static void acceleration_outputs_differentiate(void **state)
{
    (void)state;
    slew_system s;
    rig(&s, 0);
    s.Kv = 0.3;
    const double w[] = {0.5, 7.0, 40.0, 300.0};
    for (int k = 0; k < 2; k++) {
        slew_model *m = model_built(&s, CLOSED[k], 3);
        double complex tip[4], acc[4], hub[4], mom[4];
        assert_int_equal(slew_model_freqresp(m, SLEW_OUT_TIP_ANGLE, w, 4, tip), SLEW_OK);
        assert_int_equal(slew_model_freqresp(m, SLEW_OUT_TIP_ACCELERATION, w, 4, acc), SLEW_OK);
        assert_int_equal(slew_model_freqresp(m, SLEW_OUT_ROOT_ANGLE, w, 4, hub), SLEW_OK);
        assert_int_equal(slew_model_freqresp(m, SLEW_OUT_ROOT_MOMENT, w, 4, mom), SLEW_OK);
        for (int i = 0; i < 4; i++) {
            double complex want = -w[i] * w[i] * s.length * tip[i];
            assert_true(cabs(acc[i] - want) <= 1e-10 * cabs(want));
            if (k == 0) {
                const slew_derived *d = &m->derived;
                double complex th = hub[i];
                double complex hm = (-w[i] * w[i] * d->J + I * w[i] * d->b_v) * th -
                                    d->k * (1.0 - th);
                assert_true(cabs(mom[i] - hm) <= 1e-9 * (cabs(hm) + d->k));
            }
        }
        slew_model_free(&m);
    }
}

/* Every model fills every output row with finite numbers, and the
 * writers' names cover them. Without a payload the payload position is
 * the tip's u(L); without a gauge thickness the strain row is 0. */
static void every_output_everywhere(void **state)
{
    (void)state;
    for (int kind = 0; kind < SLEW_MODEL_AUTO; kind++) {
        slew_system s;
        slew_system_default(&s);
        slew_model *m = model_built(&s, (slew_model_kind)kind, 3);
        size_t ns = m->nstates;
        for (size_t i = 0; i < ns; i++) {
            assert_true(m->C[SLEW_OUT_STRAIN + i * SLEW_OUT_COUNT] == 0.0);
            assert_close(m->C[SLEW_OUT_PAYLOAD_POSITION + i * SLEW_OUT_COUNT],
                         s.length * m->C[SLEW_OUT_TIP_ANGLE + i * SLEW_OUT_COUNT],
                         1e-15, 0);
        }
        slew_model_free(&m);
        rig(&s, 1);
        m = model_built(&s, (slew_model_kind)kind, 3);
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            assert_string_not_equal(slew_output_name((slew_output)o), "unknown");
            double norm = fabs(m->Du[o]);
            for (size_t i = 0; i < m->nstates; i++)
                norm += fabs(m->C[o + i * SLEW_OUT_COUNT]);
            assert_true(isfinite(norm));
            if (o != SLEW_OUT_CURRENT && o != SLEW_OUT_TORQUE)
                assert_true(norm > 0); /* every row is filled */
        }
        slew_model_free(&m);
    }
    assert_string_equal(slew_output_name(SLEW_OUT_ROOT_ANGLE), "root_angle");
    assert_string_equal(slew_output_name(SLEW_OUT_ROOT_MOMENT), "root_moment");
    assert_string_equal(slew_output_name(SLEW_OUT_STRAIN), "strain");
    assert_string_equal(slew_output_name(SLEW_OUT_TIP_ACCELERATION),
                        "tip_acceleration");
    assert_string_equal(slew_output_name(SLEW_OUT_PAYLOAD_POSITION),
                        "payload_position");
}

/* A negative velocity gain that makes b_v < 0 builds an unstable loop:
 * its poles are reported (growing), the equilibrium exists, and the
 * simulation steps it in both forms with the same samples. */
static void negative_velocity_gain_is_unstable_not_refused(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Kv = -0.5; /* b_v = 0.0051 - 0.025 < 0 */
    for (size_t k = 0; k < NCLOSED; k++) {
        slew_model *m = model_built(&s, CLOSED[k], 3);
        assert_true(m->derived.b_v < 0);
        slew_pole *p = malloc(m->nstates * sizeof *p);
        size_t np = 0;
        assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
        int growing = 0;
        for (size_t i = 0; i < np; i++)
            growing |= p[i].re > 0;
        assert_true(growing);
        free(p);
        double *x = malloc(m->nstates * sizeof *x);
        assert_int_equal(slew_model_equilibrium(m, 1.0, x), SLEW_OK);
        free(x);
        slew_profile prof = {SLEW_PROFILE_STEP, 0.1, 1.0};
        double y[2][50 * SLEW_OUT_COUNT];
        const slew_sim_form form[2] = {SLEW_SIM_DENSE, SLEW_SIM_MODAL};
        for (int f = 0; f < 2; f++) {
            slew_sim *sim = NULL;
            assert_int_equal(slew_sim_create(m, &prof, 0.01, NULL, form[f], &sim),
                             SLEW_OK);
            assert_int_equal(slew_sim_run(sim, 50, NULL, NULL, y[f], NULL), SLEW_OK);
            slew_sim_free(&sim);
        }
        for (size_t i = 0; i < 50 * SLEW_OUT_COUNT; i++)
            assert_close(y[1][i], y[0][i], 1e-8, 1e-10);
        slew_model_free(&m);
    }
}

/* Kp = 0: the paper's closed loops and the open loops build (theta_ref
 * does nothing, the rigid mode is a pole at 0 and a free response
 * simulates); servo's basis would start with a rigid mode: refused. */
static void no_position_feedback(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Kp = 0;
    slew_model *m = model_built(&s, SLEW_MODEL_CASE1, 3);
    for (size_t i = 0; i < m->ndof; i++)
        assert_true(m->B[i] == 0.0);
    slew_pole p[8];
    size_t np = 0;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_true(p[0].wn == 0.0);
    double x0[8] = {0};
    x0[m->ndof] = 1.0; /* spinning at 1 rad/s */
    slew_profile prof = {SLEW_PROFILE_FREE, 0.0, 1.0};
    slew_sim *sim = NULL;
    assert_int_equal(slew_sim_create(m, &prof, 0.01, x0, SLEW_SIM_AUTO, &sim),
                     SLEW_OK);
    double y[10 * SLEW_OUT_COUNT];
    assert_int_equal(slew_sim_run(sim, 10, NULL, NULL, y, NULL), SLEW_OK);
    assert_true(y[9 * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE] > 0.05);
    slew_sim_free(&sim);
    slew_model_free(&m);
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_SERVO, 3, &m, NULL),
                     SLEW_ERR_UNSUPPORTED);
    assert_null(m);
}

/* The payload rides on the rigid coordinate: M[theta][theta] = I_b +
 * m (L + c)^2 + J_p + J, and the payload position has L + c on theta. */
static void payload_on_the_rigid_coordinate(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.payload_mass = 0.2;
    s.payload_inertia = 1e-4;
    s.payload_offset = 0.05;
    const double Ip = 0.2 * 1.05 * 1.05 + 1e-4;
    const slew_model_kind kinds[] = {SLEW_MODEL_OPEN_CLAMPED,
                                     SLEW_MODEL_OPEN_PINNED, SLEW_MODEL_CASE1,
                                     SLEW_MODEL_CASE2};
    for (int k = 0; k < 4; k++) {
        slew_model *m = model_built(&s, kinds[k], 3);
        assert_close(m->derived.I_payload, Ip, 1e-15, 0);
        assert_close(m->M[0], m->derived.I_b + Ip + m->derived.J, 1e-15, 0);
        assert_close(m->C[SLEW_OUT_PAYLOAD_POSITION], 1.05, 1e-15, 0);
        assert_close(m->C[SLEW_OUT_TIP_ANGLE], 1.0, 1e-15, 0);
        slew_model_free(&m);
    }
}

/* Whether slew_modes carries the payload (the eigen-payload work):
 * int phi^2 + MU (phi(1) + C phi'(1))^2 + IOTA phi'(1)^2 = 1 by Simpson. */
static int payload_modes_available(void)
{
    slew_bc bc = {.kind = SLEW_BC_PINNED, .tip_mass = 0.5,
                  .tip_inertia = 0.01, .tip_offset = 0.1};
    slew_mode md[2];
    if (slew_modes(&bc, 2, md) != SLEW_OK)
        return 0;
    const int np = 2001;
    double sum = 0, d[4];
    for (int i = 0; i < np; i++) {
        slew_mode_eval(&md[1], (double)i / (np - 1), d);
        sum += (i == 0 || i == np - 1 ? 1 : (i % 2 ? 4 : 2)) * d[0] * d[0];
    }
    sum /= 3.0 * (np - 1);
    slew_mode_eval(&md[1], 1.0, d);
    double pp = d[0] + 0.1 * d[1];
    return fabs(sum + 0.5 * pp * pp + 0.01 * d[1] * d[1] - 1.0) < 1e-8;
}

/* With the payload modes (after the eigen-payload merge): the paper's
 * identity k Gamma_i = w_i^2 I_i of spring-free modes (docs/physics.md §7)
 * holds with the payload in I_i, and open-pinned's flexible modes are
 * orthogonal to the rigid rotation (I_i = 0, Eq. 12) with the payload. */
static void payload_modal_identities(void **state)
{
    (void)state;
    if (!payload_modes_available())
        skip(); /* enable: slew_modes does not carry the payload yet */
    slew_system s;
    slew_system_default(&s);
    s.payload_mass = 0.2;
    s.payload_inertia = 1e-4;
    s.payload_offset = 0.05;
    slew_model *m = model_built(&s, SLEW_MODEL_OPEN_PINNED, 4);
    for (size_t i = 1; i < m->ndof; i++)
        assert_true(fabs(m->M[i]) < 1e-12 * sqrt(m->M[0]));
    slew_model_free(&m);
    m = model_built(&s, SLEW_MODEL_CASE2, 4);
    size_t n = m->ndof;
    for (size_t i = 1; i < n; i++) /* K[0][i] = k Gamma_i, M[0][i] = I_i */
        assert_close(m->K[i * n], m->K[i + i * n] * m->M[i * n], 1e-12, 0);
    slew_model_free(&m);
}

/* Kelvin-Voigt on open-pinned, whose flexible modes are uncoupled (I_i =
 * 0): D_ii = T w_i^2, so each pole has zeta = T w_i / 2 exactly; modal
 * damping adds 2 zeta w_i: zeta on every flexible pole. */
static void structural_damping_ratios(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.cv = 0;
    s.kelvin_voigt = 2e-5;
    slew_model *m = model_built(&s, SLEW_MODEL_OPEN_PINNED, 6);
    slew_pole p[24];
    size_t np = 0;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    size_t checked = 0;
    for (size_t i = 0; i < np; i++) {
        if (p[i].wn == 0)
            continue;
        assert_close(p[i].zeta, s.kelvin_voigt * p[i].wn / 2, 1e-9, 0);
        checked++;
    }
    assert_int_equal(checked, 6);
    slew_model_free(&m);
    /* In the closed loop (servo, its modes coupled by -k Gamma Gamma^T in
     * the damping) the high modes, where the hub is nearly clamped, still
     * go as T w / 2. */
    s.Kb = 0; /* b_v = 0: no damper */
    m = model_built(&s, SLEW_MODEL_SERVO, 10);
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    for (size_t i = 4; i < np; i++)
        assert_close(p[i].zeta, s.kelvin_voigt * p[i].wn / 2, 2e-2, 0);
    slew_model_free(&m);
    s.kelvin_voigt = 0;
    s.modal_damping = 0.03;
    m = model_built(&s, SLEW_MODEL_OPEN_PINNED, 6);
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    for (size_t i = 0; i < np; i++)
        if (p[i].wn > 0)
            assert_close(p[i].zeta, 0.03, 1e-10, 0);
    slew_model_free(&m);
    /* A stiff servo (kL/EI = 1e4, case 1) nearly clamps the hub, so its
     * flexible poles are nearly the clamped-free modes, uncoupled: they
     * carry zeta (the servo pole, above them, none: no damper). */
    s.Kp = 1.575e6;
    m = model_built(&s, SLEW_MODEL_CASE1, 4);
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_int_equal(np, 5);
    for (size_t i = 0; i < 4; i++)
        assert_close(p[i].zeta, 0.03, 2e-3, 0);
    slew_model_free(&m);
}

/* Largest |p1 - p2| / |p2| over the poles of m2 (m1 has `extra` more,
 * its fastest). */
static double pole_error(const slew_model *m1, const slew_model *m2,
                         size_t extra)
{
    slew_pole *a = malloc(m1->nstates * sizeof *a);
    slew_pole *b = malloc(m2->nstates * sizeof *b);
    size_t na = 0, nb = 0;
    assert_int_equal(slew_model_poles(m1, a, &na), SLEW_OK);
    assert_int_equal(slew_model_poles(m2, b, &nb), SLEW_OK);
    assert_int_equal(na, nb + extra);
    double e = 0;
    for (size_t i = 0; i < nb; i++)
        e = fmax(e, hypot(a[i].re - b[i].re, a[i].im - b[i].im) / b[i].wn);
    free(a);
    free(b);
    return e;
}

/* The poles of m1 and m2 (the same count less `extra` of m1's fastest)
 * agree to rtol relative to each pole. */
static void same_poles(const slew_model *m1, const slew_model *m2,
                       size_t extra, double rtol)
{
    slew_pole *a = malloc(m1->nstates * sizeof *a);
    slew_pole *b = malloc(m2->nstates * sizeof *b);
    size_t na = 0, nb = 0;
    assert_int_equal(slew_model_poles(m1, a, &na), SLEW_OK);
    assert_int_equal(slew_model_poles(m2, b, &nb), SLEW_OK);
    assert_int_equal(na, nb + extra);
    for (size_t i = 0; i < nb; i++) {
        assert_close(a[i].re, b[i].re, 0, rtol * b[i].wn);
        assert_close(a[i].im, b[i].im, 0, rtol * b[i].wn);
    }
    free(a);
    free(b);
}

/* A very stiff shaft reproduces the rigid coupling (case 1 exactly in the
 * limit, servo too: its shaft basis tends to the servo's own modes), plus
 * one fast pole sqrt(k_s / J_m). */
static void stiff_shaft_is_rigid(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    s.Im = 1e-3;
    s.hub_inertia = 2e-3;
    s.Kv = 0.2;
    const slew_model_kind kinds[] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO};
    for (int k = 0; k < 2; k++) {
        slew_model *rigid = model_built(&s, kinds[k], 4);
        slew_system t = s;
        t.shaft_stiffness = 1e9;
        slew_model *stiff = model_built(&t, kinds[k], 4);
        same_poles(stiff, rigid, 1, 1e-5);
        slew_model_free(&rigid);
        slew_model_free(&stiff);
    }
}

/* The shaft's coordinates and their names; a massless motor side (Im = 0)
 * behind a shaft makes M singular: refused. */
static void shaft_layout(void **state)
{
    (void)state;
    slew_system s;
    rig(&s, 1);
    char buf[32];
    slew_model *m = model_built(&s, SLEW_MODEL_CASE2, 2);
    assert_int_equal(m->ndof, 4);
    assert_int_equal(slew_model_state_name(m, 0, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "twist");
    assert_int_equal(slew_model_state_name(m, 1, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "theta");
    assert_int_equal(slew_model_state_name(m, 6, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "q1_dot");
    slew_model_free(&m);
    m = model_built(&s, SLEW_MODEL_SERVO, 2);
    assert_int_equal(m->ndof, 3);
    assert_int_equal(slew_model_state_name(m, 0, buf, sizeof buf), SLEW_OK);
    assert_string_equal(buf, "theta_g");
    slew_model_free(&m);
    /* open loop: the rigid mode is deflated exactly at 0 */
    m = model_built(&s, SLEW_MODEL_OPEN_CLAMPED, 2);
    slew_pole p[8];
    size_t np;
    assert_int_equal(slew_model_poles(m, p, &np), SLEW_OK);
    assert_true(p[0].wn == 0.0);
    slew_model_free(&m);
    s.Im = 0;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_CASE1, 2, &m, NULL),
                     SLEW_ERR_ILLCOND);
    assert_null(m);
}

/* With the armature inductance the current is the last state; the
 * response equals the second-order solve with the servo's stiffness and
 * damping rational in s (docs/physics.md §17):
 * (K + s D + s^2 M + N Kt (Kp + (Kv + Kb N) s) / (Ra + La s) g g^T) Q =
 * N Kt Kp / (Ra + La s) g, g = F / (N Kt) the encoder's coefficients. */
static void inductance_is_a_rational_servo(void **state)
{
    (void)state;
    for (int shaft = 0; shaft < 2; shaft++)
        for (size_t k = 0; k < NCLOSED; k++) {
            slew_system s;
            rig(&s, shaft);
            s.La = 5e-3;
            s.Kv = 0.2;
            slew_model *m = model_built(&s, CLOSED[k], 3);
            size_t n = m->ndof;
            assert_int_equal(m->nstates, 2 * n + 1);
            char buf[8];
            assert_int_equal(slew_model_state_name(m, 2 * n, buf, sizeof buf), SLEW_OK);
            assert_string_equal(buf, "i_a");
            const double w[] = {0.3, 9.0, 60.0, 700.0};
            double complex H[4], Hi[4];
            assert_int_equal(slew_model_freqresp(m, SLEW_OUT_TIP_ANGLE, w, 4, H), SLEW_OK);
            assert_int_equal(slew_model_freqresp(m, SLEW_OUT_CURRENT, w, 4, Hi), SLEW_OK);
            double nk = s.gear_ratio * s.Kt;
            for (int f = 0; f < 4; f++) {
                double complex sw = I * w[f], den = s.Ra + s.La * sw;
                double complex kz = nk * (s.Kp + (s.Kv + s.Kb * s.gear_ratio) * sw) / den;
                lapack_complex_double Z[64], q[8];
                lapack_int ipiv[8];
                for (size_t i = 0; i < n; i++) {
                    double gi = m->B[i] / nk;
                    for (size_t j = 0; j < n; j++)
                        Z[i + j * n] = m->K[i + j * n] + sw * m->D[i + j * n] +
                                       sw * sw * m->M[i + j * n] +
                                       kz * gi * (m->B[j] / nk);
                    q[i] = nk * s.Kp / den * gi;
                }
                assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, Z,
                                               (lapack_int)n, ipiv, q, (lapack_int)n),
                                 0);
                double complex tip = m->Du[SLEW_OUT_TIP_ANGLE], hub = 0;
                for (size_t i = 0; i < n; i++) {
                    tip += m->C[SLEW_OUT_TIP_ANGLE + i * SLEW_OUT_COUNT] * q[i];
                    hub += m->B[i] / nk * q[i];
                }
                double complex cur = (s.Kp * (1.0 - hub) -
                                      (s.Kv + s.Kb * s.gear_ratio) * sw * hub) / den;
                if (CLOSED[k] != SLEW_MODEL_SERVO) /* no static correction */
                    assert_true(cabs(Hi[f] - cur) <= 1e-9 * cabs(cur));
                assert_true(cabs(H[f] - tip) <= 1e-9 * cabs(tip));
            }
            slew_model_free(&m);
        }
}

/* La -> 0 gives the paper's actuator back: the same poles plus one fast
 * real pole near -Ra/La (case 1, whose damper acts on theta = the hub
 * angle, and servo; cases 2 and 3 put the paper's damper on theta only,
 * the inductive model on the hub angle). The simulation steps the odd
 * state count (dense form) to the right final value. */
static void small_inductance_is_the_paper(void **state)
{
    (void)state;
    const slew_model_kind kinds[] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO};
    for (int k = 0; k < 2; k++) {
        slew_system s;
        slew_system_default(&s);
        s.Kv = 0.2;
        slew_model *m0 = model_built(&s, kinds[k], 4);
        /* the error is O(La): 1e-6 / 1e-7 relative here (case 1, servo) */
        double err[2];
        for (int e = 0; e < 2; e++) {
            s.La = e ? 1e-7 : 1e-6;
            slew_model *m1 = model_built(&s, kinds[k], 4);
            err[e] = pole_error(m1, m0, 1);
            slew_model_free(&m1);
        }
        assert_true(err[1] < 1e-5);
        assert_close(err[1] / err[0], 0.1, 0.05, 0);
        s.La = 1e-3;
        s.modal_damping = 0.05; /* so that the flexible modes settle */
        slew_model *m1 = model_built(&s, kinds[k], 4);
        slew_profile prof = {SLEW_PROFILE_STEP, 1.0, 1.0};
        slew_sim *sim = NULL;
        assert_int_equal(slew_sim_create(m1, &prof, 10.0, NULL, SLEW_SIM_AUTO, &sim),
                         SLEW_OK);
        double y[40 * SLEW_OUT_COUNT];
        assert_int_equal(slew_sim_run(sim, 40, NULL, NULL, y, NULL), SLEW_OK);
        assert_close(y[39 * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE], 1.0, 0, 1e-6);
        assert_close(y[39 * SLEW_OUT_COUNT + SLEW_OUT_CURRENT], 0.0, 0, 1e-6);
        slew_sim_free(&sim);
        slew_model_free(&m0);
        slew_model_free(&m1);
    }
    /* a torque input takes the current as given: refused */
    slew_system s;
    slew_system_default(&s);
    s.La = 1e-3;
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&s, SLEW_MODEL_OPEN_PINNED, 2, &m, NULL),
                     SLEW_ERR_UNSUPPORTED);
}

/* Largest relative distance from each of the first np exact poles of s
 * to the nearest pole of its servo model with `modes` modes; -1 when the
 * exact solution does not handle the system's features. */
static double servo_vs_exact(const slew_system *s, size_t modes, size_t np)
{
    slew_pole ex[8];
    slew_status st = slew_exact_poles(s, np, ex, NULL);
    if (st == SLEW_ERR_UNSUPPORTED)
        return -1;
    assert_int_equal(st, SLEW_OK);
    slew_model *m = model_built(s, SLEW_MODEL_SERVO, modes);
    slew_pole *p = malloc(m->nstates * sizeof *p);
    size_t n = 0;
    assert_int_equal(slew_model_poles(m, p, &n), SLEW_OK);
    double worst = 0;
    for (size_t i = 0; i < np; i++) {
        double best = INFINITY;
        for (size_t j = 0; j < n; j++)
            best = fmin(best, hypot(p[j].re - ex[i].re, p[j].im - ex[i].im) /
                                  ex[i].wn);
        worst = fmax(worst, best);
    }
    free(p);
    slew_model_free(&m);
    return worst;
}

/* The servo model converges to the exact closed-loop poles with every
 * rig feature (measured about N^-5 on these systems: the first four
 * poles within 1e-7 at 16 modes), once the exact solution handles the
 * feature (skipped before that merge). */
static void servo_converges_to_exact(void **state)
{
    (void)state;
    int ran = 0;
    for (int f = 0; f < 5; f++) {
        slew_system s;
        slew_system_default(&s);
        s.Kv = 0.1;
        switch (f) {
        case 0: s.payload_mass = 0.2; s.payload_inertia = 1e-4;
                s.payload_offset = 0.05; break;
        case 1: s.shaft_stiffness = 50; s.hub_inertia = 1e-3; s.Im = 1e-3;
                break;
        case 2: s.kelvin_voigt = 1e-4; break;
        case 3: s.La = 2e-3; break;
        default: /* all together */
            s.payload_mass = 0.2; s.payload_inertia = 1e-4;
            s.payload_offset = 0.05; s.shaft_stiffness = 50;
            s.hub_inertia = 1e-3; s.Im = 1e-3; s.kelvin_voigt = 1e-4;
            s.La = 2e-3; break;
        }
        if (!payload_modes_available() && s.payload_mass > 0)
            continue;
        double e8 = servo_vs_exact(&s, 8, 4);
        if (e8 < 0)
            continue;
        double e16 = servo_vs_exact(&s, 16, 4);
        print_message("feature set %d: 8 modes %.2g, 16 modes %.2g\n", f, e8, e16);
        assert_true(e16 < 1e-7);
        assert_true(e8 / e16 > 16); /* faster than N^-4 */
        ran++;
    }
    if (!ran)
        skip(); /* enable: the exact solution handles no rig feature yet */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(static_outputs_are_exact),
        cmocka_unit_test(acceleration_outputs_differentiate),
        cmocka_unit_test(every_output_everywhere),
        cmocka_unit_test(negative_velocity_gain_is_unstable_not_refused),
        cmocka_unit_test(no_position_feedback),
        cmocka_unit_test(payload_on_the_rigid_coordinate),
        cmocka_unit_test(payload_modal_identities),
        cmocka_unit_test(structural_damping_ratios),
        cmocka_unit_test(stiff_shaft_is_rigid),
        cmocka_unit_test(shaft_layout),
        cmocka_unit_test(inductance_is_a_rational_servo),
        cmocka_unit_test(small_inductance_is_the_paper),
        cmocka_unit_test(servo_converges_to_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
