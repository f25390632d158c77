/* Centripetal stiffening (docs/physics.md §19): slew_model_spin_stiffness
 * against the rotating cantilever solved directly at 40 digits
 * (tests/ref/gen_spin.py -> ref/spin.json): the clamped basis with the hub
 * held, every model on its own hub; the Southwell diagonal, the
 * quadrature's convergence, symmetry, the zero rows of rigid coordinates,
 * and the state matrix about a steady slew (slew_model_spin_state). */
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

#include "slew.h"
#include "test_util.h"

static double *spin_matrix(const slew_model *m)
{
    double *G = malloc(m->ndof * m->ndof * sizeof *G);
    assert_non_null(G);
    assert_int_equal(slew_model_spin_stiffness(m, G), SLEW_OK);
    return G;
}

/* The default system with the payload of a reference case (MU, IOTA, C
 * per rho L, rho L^3, L). */
static void system_with(slew_system *s, const json_t *c)
{
    slew_system_default(s);
    double rl = s->rho * s->length;
    s->payload_mass = ref_num(json_object_get(c, "tip_mass")) * rl;
    s->payload_inertia =
        ref_num(json_object_get(c, "tip_inertia")) * rl * s->length * s->length;
    s->payload_offset = ref_num(json_object_get(c, "tip_offset")) * s->length;
}

/* The first frequency [rad/s] of m spinning at Omega with the hub held:
 * the encoder and root angles (rows of C) are 0, so q = T r with T a basis
 * of their null space (SVD), and the pencil T^T (K + Omega^2 G) T,
 * T^T M T is solved by LAPACK (dsygv). */
static double held_first_frequency(const slew_model *m, const double *G,
                                   double omega)
{
    size_t n = m->ndof, no = SLEW_OUT_COUNT;
    double *A = calloc(2 * n, sizeof *A), *sv = calloc(n, sizeof *sv);
    double *Vt = calloc(n * n, sizeof *Vt), *sup = calloc(n, sizeof *sup);
    assert_true(A && sv && Vt && sup);
    for (size_t j = 0; j < n; j++) {
        A[0 + j * 2] = m->C[SLEW_OUT_ROOT_ANGLE + j * no];
        A[1 + j * 2] = m->C[SLEW_OUT_HUB_ANGLE + j * no];
    }
    assert_int_equal(LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', 2, (int)n, A,
                                    2, sv, NULL, 1, Vt, (int)n, sup),
                     0);
    size_t rank = sv[0] > 0 ? 1 : 0;
    if (n > 1 && sv[1] > 1e-12 * sv[0])
        rank = 2;
    size_t r = n - rank;
    /* T = rows rank..n-1 of Vt, transposed: T[i + c n] = Vt[(rank+c) + i n] */
    double *KT = calloc(n * r, sizeof *KT), *MT = calloc(n * r, sizeof *MT);
    double *Kc = calloc(r * r, sizeof *Kc), *Mc = calloc(r * r, sizeof *Mc);
    double *ev = calloc(r, sizeof *ev);
    assert_true(KT && MT && Kc && Mc && ev);
    for (size_t c = 0; c < r; c++)
        for (size_t i = 0; i < n; i++) {
            double k = 0, mm = 0;
            for (size_t j = 0; j < n; j++) {
                double t = Vt[(rank + c) + j * n];
                k += (m->K[i + j * n] + omega * omega * G[i + j * n]) * t;
                mm += m->M[i + j * n] * t;
            }
            KT[i + c * n] = k;
            MT[i + c * n] = mm;
        }
    for (size_t c = 0; c < r; c++)
        for (size_t d = 0; d < r; d++) {
            double k = 0, mm = 0;
            for (size_t i = 0; i < n; i++) {
                double t = Vt[(rank + d) + i * n];
                k += t * KT[i + c * n];
                mm += t * MT[i + c * n];
            }
            Kc[d + c * r] = k;
            Mc[d + c * r] = mm;
        }
    assert_int_equal(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', (int)r, Kc,
                                   (int)r, Mc, (int)r, ev),
                     0);
    double w = sqrt(ev[0]);
    free(A), free(sv), free(Vt), free(sup), free(KT), free(MT), free(Kc),
        free(Mc), free(ev);
    return w;
}

/* Worst relative error of the held first frequency of `kind` with `modes`
 * modes over the rates W = Omega tau0 <= wmax of a reference case. */
static double case_error(const json_t *c, slew_system *s, slew_model_kind kind,
                         size_t modes, double wmax)
{
    slew_model *m = model_built(s, kind, modes);
    double *G = spin_matrix(m);
    double tau0 = m->derived.tau0, worst = 0;
    const json_t *rates = json_object_get(c, "rates");
    const json_t *om = json_object_get(c, "omega1");
    for (size_t k = 0; k < json_array_size(rates); k++) {
        double W = ref_num(json_array_get(rates, k));
        if (W > wmax)
            continue;
        double ref = ref_num(json_array_get(om, k));
        double w = held_first_frequency(m, G, W / tau0) * tau0;
        double e = fabs(w - ref) / ref;
        worst = e > worst ? e : worst;
    }
    free(G);
    slew_model_free(&m);
    return worst;
}

/* The clamped-free basis (case1, open-clamped) with the hub held is the
 * rotating cantilever's Ritz model: its first frequency converges to the
 * direct solution at every rate (W = Omega tau0 up to 12) and payload,
 * algebraically (about N^-5: every clamped-free mode has phi''''(0) = 0,
 * the spinning beam w''''(0) = p(0) w''(0), docs/physics.md §19). */
static void test_clamped_basis_converges(void **state)
{
    (void)state;
    json_t *root = load_ref("spin.json");
    const json_t *cases = json_object_get(root, "cases");
    for (size_t c = 0; c < json_array_size(cases); c++) {
        const json_t *cs = json_array_get(cases, c);
        slew_system s;
        system_with(&s, cs);
        double slow8 = case_error(cs, &s, SLEW_MODEL_CASE1, 8, 2.0);
        double e8 = case_error(cs, &s, SLEW_MODEL_CASE1, 8, 12.0);
        double e16 = case_error(cs, &s, SLEW_MODEL_CASE1, 16, 12.0);
        double e32 = case_error(cs, &s, SLEW_MODEL_CASE1, 32, 12.0);
        double o32 = case_error(cs, &s, SLEW_MODEL_OPEN_CLAMPED, 32, 12.0);
        print_message("case %zu: clamped basis, 8 modes %.2e (W <= 2: "
                      "%.2e), 16 modes %.2e, 32 modes %.2e\n",
                      c, e8, slow8, e16, e32);
        assert_true(slow8 < 1e-5);
        assert_true(e16 < e8 / 16 && e32 < e16 / 16);
        assert_true(e32 < 1e-6);
        assert_close(o32, e32, 1e-6, 1e-15);
    }
    json_decref(root);
}

/* The first frequency above 0 [rad/s] of m spinning at Omega, all of its
 * coordinates free (the pencil K + Omega^2 G, M by LAPACK dsygv). */
static double free_first_frequency(const slew_model *m, const double *G,
                                   double omega)
{
    size_t n = m->ndof;
    double *K = malloc(n * n * sizeof *K), *M = malloc(n * n * sizeof *M);
    double *ev = malloc(n * sizeof *ev);
    assert_true(K && M && ev);
    for (size_t i = 0; i < n * n; i++) {
        K[i] = m->K[i] + omega * omega * G[i];
        M[i] = m->M[i];
    }
    assert_int_equal(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', (int)n, K,
                                   (int)n, M, (int)n, ev),
                     0);
    double tau0 = m->derived.tau0, w = NAN;
    for (size_t i = 0; i < n && isnan(w); i++)
        if (ev[i] * tau0 * tau0 > 1e-6) /* above the rigid mode's 0 */
            w = sqrt(ev[i]);
    free(K), free(M), free(ev);
    return w;
}

/* The undamped slewing beam of a reference "hubs" entry: spring kappa
 * (through Kp), motor and hub inertias, shaft, payload; no damper (Kb =
 * Kv = cv = 0). */
static void hub_system(slew_system *s, const json_t *h)
{
    system_with(s, h);
    double rl3 = s->rho * pow(s->length, 3), ei_l = s->EI / s->length;
    s->Kb = s->Kv = s->cv = 0.0;
    s->Kp = ref_num(json_object_get(h, "kappa")) * s->Ra * ei_l /
            (s->gear_ratio * s->Kt);
    s->Im = ref_num(json_object_get(h, "j_motor")) * rl3 /
            (s->gear_ratio * s->gear_ratio);
    s->hub_inertia = ref_num(json_object_get(h, "j_hub")) * rl3;
    s->shaft_stiffness = ref_num(json_object_get(h, "shaft")) * ei_l;
}

static double hub_error(const json_t *h, size_t modes)
{
    slew_system s;
    hub_system(&s, h);
    slew_model_kind kind;
    assert_int_equal(
        slew_model_parse(json_string_value(json_object_get(h, "model")), &kind),
        SLEW_OK);
    slew_model *m = model_built(&s, kind, modes);
    double *G = spin_matrix(m);
    double tau0 = m->derived.tau0, worst = 0;
    const json_t *rates = json_object_get(h, "rates");
    const json_t *om = json_object_get(h, "omega1");
    for (size_t k = 0; k < json_array_size(rates); k++) {
        double W = ref_num(json_array_get(rates, k));
        double ref = ref_num(json_array_get(om, k));
        double w = free_first_frequency(m, G, W / tau0) * tau0;
        double e = fabs(w - ref) / ref;
        worst = e > worst ? e : worst;
    }
    free(G);
    slew_model_free(&m);
    return worst;
}

/* Every model whose basis meets its own hub's conditions (servo with and
 * without a shaft, open-voltage, case 2 and open-pinned without hub
 * inertia) converges to the whole slewing beam spinning on that hub, solved
 * directly: the same G physics in every basis. */
static void test_own_hub_converges(void **state)
{
    (void)state;
    json_t *root = load_ref("spin.json");
    const json_t *hubs = json_object_get(root, "hubs");
    for (size_t c = 0; c < json_array_size(hubs); c++) {
        const json_t *h = json_array_get(hubs, c);
        double e8 = hub_error(h, 8), e16 = hub_error(h, 16);
        double e32 = hub_error(h, 32);
        print_message("%-12s %zu: 8 modes %.2e, 16 modes %.2e, 32 modes "
                      "%.2e\n",
                      json_string_value(json_object_get(h, "model")), c, e8,
                      e16, e32);
        assert_true(e16 < e8 / 16 || e16 < 1e-12);
        assert_true(e32 < 1e-8);
    }
    json_decref(root);
}

/* With the clamped-free basis the diagonal of G is the first-order
 * perturbation of each mode: G_ii = K_i - 1, the in-plane Southwell
 * coefficients (K_1 = 1.19334, K_2 = 6.47822, K_3 = 17.8595). */
static void test_southwell_diagonal(void **state)
{
    (void)state;
    json_t *root = load_ref("spin.json");
    const json_t *K = json_object_get(root, "southwell");
    slew_system s;
    slew_system_default(&s);
    slew_model *m = model_built(&s, SLEW_MODEL_OPEN_CLAMPED, 3);
    double *G = spin_matrix(m);
    size_t n = m->ndof;
    for (size_t i = 0; i < 3; i++)
        assert_close(G[(i + 1) * (n + 1)], ref_num(json_array_get(K, i)) - 1.0,
                     2e-15, 0.0);
    free(G);
    slew_model_free(&m);
    json_decref(root);
}

/* The quadrature has converged: the panels follow the highest mode, so the
 * 60-mode block of a 240-mode G was integrated on four times as many
 * points; every entry agrees to rounding (measured up to 1.1e-14 of
 * sqrt(G_ii G_jj) + 1 for every kind, with and without a payload). */
static void test_quadrature_converged(void **state)
{
    (void)state;
    const slew_model_kind kinds[] = {SLEW_MODEL_CASE1, SLEW_MODEL_SERVO,
                                     SLEW_MODEL_OPEN_PINNED};
    for (size_t k = 0; k < sizeof kinds / sizeof *kinds; k++) {
        slew_system s;
        slew_system_default(&s);
        s.payload_mass = 0.3;
        s.payload_inertia = 2e-3;
        s.payload_offset = 0.05;
        slew_model *a = model_built(&s, kinds[k], 60), *b = model_built(&s, kinds[k], 240);
        double *Ga = spin_matrix(a), *Gb = spin_matrix(b);
        size_t na = a->ndof, nb = b->ndof, q0 = na - 60;
        double worst = 0;
        for (size_t i = q0; i < na; i++)
            for (size_t j = q0; j < na; j++) {
                double sc = sqrt(fabs(Ga[i + i * na] * Ga[j + j * na])) + 1;
                double e = fabs(Ga[i + j * na] - Gb[i + j * nb]) / sc;
                worst = e > worst ? e : worst;
            }
        print_message("%s: 60 against 240 modes %.2e\n",
                      slew_model_name(kinds[k]), worst);
        assert_true(worst < 5e-14);
        free(Ga), free(Gb);
        slew_model_free(&a), slew_model_free(&b);
    }
}

static void test_symmetric_rigid_rows_zero(void **state)
{
    (void)state;
    for (int rig = 0; rig < 2; rig++)
        for (int kind = 0; kind < SLEW_MODEL_AUTO; kind++) {
            slew_system s;
            slew_system_default(&s);
            if (rig) {
                s.payload_mass = 0.1;
                s.payload_inertia = 1e-3;
                s.payload_offset = 0.05;
                s.shaft_stiffness = 50.0;
            }
            slew_model *m = model_built(&s, (slew_model_kind)kind, 6);
            double *G = spin_matrix(m);
            size_t n = m->ndof, rigid = n - (kind == SLEW_MODEL_CASE3 ? 5 : 6);
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++) {
                    assert_true(G[i + j * n] == G[j + i * n]);
                    if (i < rigid)
                        assert_true(G[i + j * n] == 0.0);
                }
            if (kind == SLEW_MODEL_OPEN_VOLTAGE) /* its first mode is rigid */
                for (size_t j = 0; j < n; j++)
                    assert_true(fabs(G[rigid + j * n]) < 1e-14);
            free(G);
            slew_model_free(&m);
        }
}

/* The state matrix about a steady slew: m->A itself at rate 0, and its
 * poles those of the pencil K + rate^2 G, M (an undamped servo loop, with
 * and without the armature current as a state). */
static void test_spin_state(void **state)
{
    (void)state;
    for (int elec = 0; elec < 2; elec++) {
        slew_system s;
        slew_system_default(&s);
        s.Kb = s.Kv = s.cv = 0.0;
        s.La = elec ? 1e-3 : 0.0;
        slew_model *m = model_built(&s, SLEW_MODEL_SERVO, 6);
        size_t ns = m->nstates;
        double *A = malloc(ns * ns * sizeof *A);
        assert_non_null(A);
        assert_int_equal(slew_model_spin_state(m, 0.0, A), SLEW_OK);
        assert_memory_equal(A, m->A, ns * ns * sizeof *A);
        double rate = 3.0 / m->derived.tau0;
        assert_int_equal(slew_model_spin_state(m, rate, A), SLEW_OK);
        if (!elec) { /* undamped: the first pole is the pencil's */
            double *G = spin_matrix(m);
            slew_model spun = *m;
            spun.A = A;
            slew_pole p[16];
            size_t np;
            assert_int_equal(slew_model_poles(&spun, p, &np), SLEW_OK);
            assert_close(p[0].wn, free_first_frequency(m, G, rate), 1e-12, 0);
            free(G);
        }
        assert_int_equal(slew_model_spin_state(m, NAN, A), SLEW_ERR_ARG);
        assert_int_equal(slew_model_spin_state(m, 1.0, NULL), SLEW_ERR_ARG);
        free(A);
        slew_model_free(&m);
    }
}

static void test_bad_arguments(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_model *m = model_built(&s, SLEW_MODEL_CASE2, 3);
    double G[16];
    assert_int_equal(slew_model_spin_stiffness(NULL, G), SLEW_ERR_ARG);
    assert_int_equal(slew_model_spin_stiffness(m, NULL), SLEW_ERR_ARG);
    slew_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clamped_basis_converges),
        cmocka_unit_test(test_own_hub_converges),
        cmocka_unit_test(test_southwell_diagonal),
        cmocka_unit_test(test_quadrature_converged),
        cmocka_unit_test(test_symmetric_rigid_rows_zero),
        cmocka_unit_test(test_spin_state),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
