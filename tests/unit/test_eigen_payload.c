/* Eigenvalues and modes with a tip payload: against the mpmath references
 * of tests/ref/gen_eigen_payload.py (a 4x4 boundary determinant in the
 * textbook basis, roots by a sign scan checked by a finer scan and by
 * interlacing), the Wittrick-Williams count, the payload-weighted
 * orthogonality of the modes, the cantilever / spring duality, tabulated
 * values and the argument checks. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "slew.h"

#define ROOT_RTOL 1e-13
#define MODE_TOL 1e-12

/* A reference case: the hub ({"bc", "ratio", "hub_inertia"}) and the
 * payload. */
static slew_bc payload_bc(const json_t *c)
{
    slew_bc bc = bc_from_ref(c);
    bc.tip_mass = ref_num(json_object_get(c, "tip_mass"));
    bc.tip_inertia = ref_num(json_object_get(c, "tip_inertia"));
    bc.tip_offset = ref_num(json_object_get(c, "tip_offset"));
    return bc;
}

static double ref_at(const json_t *c, const char *key, size_t i)
{
    return ref_num(json_array_get(json_object_get(c, key), i));
}

/* Roots to 1e-13 and the count between them: exactly one root each. */
static void test_roots_vs_mpmath(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_payload.json");
    json_t *cases = json_object_get(ref, "cases");
    size_t ci;
    json_t *c;
    json_array_foreach(cases, ci, c)
    {
        slew_bc bc = payload_bc(c);
        size_t n = json_array_size(json_object_get(c, "beta"));
        double beta[16];
        assert_true(n <= 16);
        assert_int_equal(slew_eigen_roots(&bc, n, beta), SLEW_OK);
        for (size_t i = 0; i < n; i++) {
            double want = ref_at(c, "beta", i);
            if (want == 0.0)
                assert_true(beta[i] == 0.0);
            else
                assert_close(beta[i], want, ROOT_RTOL, 0.0);
            size_t below, upto;
            double lo = i == 0 ? 0.5 * beta[0] : 0.5 * (beta[i - 1] + beta[i]);
            double hi = i + 1 < n ? 0.5 * (beta[i] + beta[i + 1])
                                  : beta[i] * (1 + 1e-9) + 1e-9;
            assert_int_equal(slew_eigen_count(&bc, hi, &upto), SLEW_OK);
            assert_int_equal(upto, i + 1);
            if (beta[i] > 0.0) {
                assert_int_equal(slew_eigen_count(&bc, lo, &below), SLEW_OK);
                assert_int_equal(below, i);
            }
        }
    }
    json_decref(ref);
}

/* slope0, tip, tip_slope and inertia of the normalized modes. */
static void test_modes_vs_mpmath(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_payload.json");
    json_t *cases = json_object_get(ref, "cases");
    size_t ci;
    json_t *c;
    static const char *keys[] = {"slope0", "tip", "tip_slope", "inertia"};
    json_array_foreach(cases, ci, c)
    {
        slew_bc bc = payload_bc(c);
        size_t n = json_array_size(json_object_get(c, "beta"));
        slew_mode m[16];
        assert_int_equal(slew_modes(&bc, n, m), SLEW_OK);
        for (size_t i = 0; i < n; i++) {
            double got[4] = {m[i].slope0, m[i].tip, m[i].tip_slope,
                             m[i].inertia};
            /* Absolute error ~1e-16 beta^k of the shape's k-th
             * derivative: scale the tolerance with the mode. */
            double scale = 1.0 + m[i].beta;
            for (int k = 0; k < 4; k++)
                assert_close(got[k], ref_at(c, keys[k], i), MODE_TOL,
                             MODE_TOL * scale);
        }
    }
    json_decref(ref);
}

/* The cantilever with tip mass MU has the eigenvalues of the spring-hub
 * free-tip beam with kappa = 1/MU (the map phi -> phi''); the reference
 * checked it at 40 digits, here both solvers agree and match it. */
static void test_duality(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_payload.json");
    json_t *d = json_object_get(ref, "duality");
    size_t di;
    json_t *c;
    assert_true(json_array_size(d) >= 2);
    json_array_foreach(d, di, c)
    {
        double mu = ref_num(json_object_get(c, "tip_mass"));
        slew_bc cant = {.kind = SLEW_BC_CLAMPED, .tip_mass = mu};
        slew_bc spring = {.kind = SLEW_BC_SPRING, .ratio = 1.0 / mu};
        double a[10], b[10];
        assert_int_equal(slew_eigen_roots(&cant, 10, a), SLEW_OK);
        assert_int_equal(slew_eigen_roots(&spring, 10, b), SLEW_OK);
        for (int i = 0; i < 10; i++) {
            assert_close(a[i], b[i], ROOT_RTOL, 0.0);
            assert_close(a[i], ref_at(c, "beta", (size_t)i), ROOT_RTOL, 0.0);
        }
    }
    json_t *bl = json_object_get(ref, "blevins");
    assert_true(json_array_size(bl) >= 2);
    json_array_foreach(bl, di, c)
    {
        slew_bc cant = {.kind = SLEW_BC_CLAMPED,
                        .tip_mass = ref_num(json_object_get(c, "tip_mass"))};
        double b1;
        assert_int_equal(slew_eigen_roots(&cant, 1, &b1), SLEW_OK);
        assert_close(b1, ref_num(json_object_get(c, "beta1")), 0.0,
                     ref_num(json_object_get(c, "tol")));
    }
    json_decref(ref);
}

/* Gauss-Legendre, 8 points on each of nseg panels, of the products of the
 * modes' values: the Gram matrix of int phi_a phi_b. */
static void gram_quadrature(const slew_mode *m, size_t n, double g[8][8])
{
    static const double x8[4] = {0.1834346424956498, 0.5255324099163290,
                                 0.7966664774136267, 0.9602898564975363};
    static const double w8[4] = {0.3626837833783620, 0.3137066458778873,
                                 0.2223810344533745, 0.1012285362903763};
    const int nseg = 64;
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++)
            g[a][b] = 0.0;
    for (int s = 0; s < nseg; s++) {
        double mid = (s + 0.5) / nseg, half = 0.5 / nseg;
        for (int k = 0; k < 8; k++) {
            double xi = mid + (k < 4 ? -1 : 1) * half * x8[k % 4];
            double w = half * w8[k % 4];
            double v[8];
            for (size_t a = 0; a < n; a++) {
                double d[4];
                slew_mode_eval(&m[a], xi, d);
                v[a] = d[0];
            }
            for (size_t a = 0; a < n; a++)
                for (size_t b = 0; b < n; b++)
                    g[a][b] += w * v[a] * v[b];
        }
    }
}

/* Orthonormal in <phi, psi> = int phi psi + j phi'(0) psi'(0) + MU P_phi
 * P_psi + IOTA phi'(1) psi'(1), P = phi(1) + C phi'(1); the evaluator's
 * shapes meet the tip and hub conditions. */
static void test_orthogonality_and_conditions(void **state)
{
    (void)state;
    const slew_bc bcs[] = {
        {.kind = SLEW_BC_CLAMPED, .tip_mass = 2.0, .tip_inertia = 0.1,
         .tip_offset = 0.3},
        {.kind = SLEW_BC_PINNED, .tip_mass = 0.5, .tip_inertia = 0.02,
         .tip_offset = -0.4},
        {.kind = SLEW_BC_SPRING, .ratio = 3.0, .hub_inertia = 0.4,
         .tip_mass = 1.0, .tip_inertia = 0.05, .tip_offset = 1.5},
        /* small first root: the series shape */
        {.kind = SLEW_BC_SPRING, .ratio = 0.01, .hub_inertia = 2.0,
         .tip_mass = 5.0, .tip_inertia = 0.5},
        /* heavy payload on a clamp: small first root, series shape */
        {.kind = SLEW_BC_CLAMPED, .tip_mass = 50.0, .tip_inertia = 1.0},
        {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 1.0,
         .tip_mass = 0.0, .tip_inertia = 2.0},
    };
    for (size_t t = 0; t < sizeof bcs / sizeof bcs[0]; t++) {
        const slew_bc *bc = &bcs[t];
        enum { N = 8 };
        slew_mode m[N];
        assert_int_equal(slew_modes(bc, N, m), SLEW_OK);
        double g[8][8];
        gram_quadrature(m, N, g);
        double j = bc->kind == SLEW_BC_SPRING ? bc->hub_inertia : 0.0;
        double mu = bc->tip_mass, io = bc->tip_inertia, cc = bc->tip_offset;
        for (size_t a = 0; a < N; a++) {
            double da0[4], da1[4];
            slew_mode_eval(&m[a], 0.0, da0);
            slew_mode_eval(&m[a], 1.0, da1);
            assert_close(da1[0], m[a].tip, 1e-12, 1e-12);
            assert_close(da1[1], m[a].tip_slope, 1e-12, 1e-12 * (1 + m[a].beta));
            assert_close(da0[1], m[a].slope0, 1e-12, 1e-12 * (1 + m[a].beta));
            assert_true(da0[0] == 0.0);
            double lam = pow(m[a].beta, 4.0), pa = da1[0] + cc * da1[1];
            double b3 = pow(1.0 + m[a].beta, 3.0);
            assert_close(da1[3], -mu * lam * pa, 0.0, 1e-10 * b3);
            assert_close(da1[2], lam * (io * da1[1] + mu * cc * pa), 0.0,
                         1e-10 * b3);
            for (size_t b = 0; b < N; b++) {
                double db0[4], db1[4];
                slew_mode_eval(&m[b], 0.0, db0);
                slew_mode_eval(&m[b], 1.0, db1);
                double pb = db1[0] + cc * db1[1];
                double ip = g[a][b] + j * da0[1] * db0[1] + mu * pa * pb +
                            io * da1[1] * db1[1];
                assert_close(ip, a == b ? 1.0 : 0.0, 0.0, 1e-11);
            }
        }
    }
}

/* A vanishing payload on the general path gives the payload-free roots and
 * modes of the fast path (a different method: determinant and count). */
static void test_tiny_payload_matches_fast_path(void **state)
{
    (void)state;
    const double kappas[] = {0.0, 1e-6, 0.3, 1.0, 10.0, 1e4, INFINITY};
    const double js[] = {0.0, 0.4, 30.0};
    for (size_t a = 0; a < sizeof kappas / sizeof kappas[0]; a++) {
        for (size_t b = 0; b < sizeof js / sizeof js[0]; b++) {
            slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = kappas[a],
                          .hub_inertia = js[b]};
            slew_bc tiny = bc;
            tiny.tip_mass = 1e-300;
            enum { N = 40 };
            slew_mode m0[N], m1[N];
            assert_int_equal(slew_modes(&bc, N, m0), SLEW_OK);
            assert_int_equal(slew_modes(&tiny, N, m1), SLEW_OK);
            for (int i = 0; i < N; i++) {
                assert_close(m1[i].beta, m0[i].beta, 1e-14, 1e-300);
                double s = 1e-12 * (1 + m0[i].beta);
                assert_close(m1[i].slope0, m0[i].slope0, 1e-12, s);
                assert_close(m1[i].tip, m0[i].tip, 1e-12, 1e-12);
                assert_close(m1[i].tip_slope, m0[i].tip_slope, 1e-12, s);
                assert_close(m1[i].inertia, m0[i].inertia, 1e-12, 1e-13);
            }
        }
    }
}

/* Many roots: ascending, each counted once (midpoints between roots). */
static void test_count_many(void **state)
{
    (void)state;
    const slew_bc bcs[] = {
        {.kind = SLEW_BC_CLAMPED, .tip_mass = 1.0, .tip_inertia = 0.1,
         .tip_offset = 0.2},
        {.kind = SLEW_BC_SPRING, .ratio = 2.0, .hub_inertia = 0.3,
         .tip_mass = 0.5},
        {.kind = SLEW_BC_PINNED, .tip_inertia = 0.3},
    };
    enum { N = 3000 };
    double *beta = malloc(N * sizeof *beta);
    assert_non_null(beta);
    for (size_t t = 0; t < sizeof bcs / sizeof bcs[0]; t++) {
        assert_int_equal(slew_eigen_roots(&bcs[t], N, beta), SLEW_OK);
        for (size_t i = 1; i < N; i++) {
            assert_true(beta[i] > beta[i - 1]);
            size_t c;
            assert_int_equal(
                slew_eigen_count(&bcs[t], 0.5 * (beta[i - 1] + beta[i]), &c),
                SLEW_OK);
            assert_int_equal(c, i);
        }
    }
    free(beta);
}

/* The count changes right at each root (2e-13 relative either side), also
 * for a light payload far beyond the tip, where moving the tip freedoms to
 * the payload's own would scale the beam's rounding by (C beta)^2. */
static void test_count_at_roots(void **state)
{
    (void)state;
    const slew_bc bcs[] = {
        {.kind = SLEW_BC_PINNED, .tip_mass = 1e-9, .tip_inertia = 1e-9,
         .tip_offset = -0.9},
        {.kind = SLEW_BC_SPRING, .ratio = 3.0, .hub_inertia = 0.4,
         .tip_mass = 1.0, .tip_inertia = 0.1, .tip_offset = -0.5},
        {.kind = SLEW_BC_CLAMPED, .tip_mass = 1e12, .tip_offset = -0.999999},
    };
    enum { N = 400 };
    double beta[N];
    for (size_t t = 0; t < sizeof bcs / sizeof bcs[0]; t++) {
        assert_int_equal(slew_eigen_roots(&bcs[t], N, beta), SLEW_OK);
        for (size_t i = 1; i < N; i++) {
            size_t below, upto;
            assert_int_equal(
                slew_eigen_count(&bcs[t], beta[i] * (1 - 2e-13), &below),
                SLEW_OK);
            assert_int_equal(
                slew_eigen_count(&bcs[t], beta[i] * (1 + 2e-13), &upto),
                SLEW_OK);
            assert_int_equal(below, i);
            assert_int_equal(upto, i + 1);
        }
    }
}

static void test_bc_check_payload(void **state)
{
    (void)state;
    const double bad_mass[] = {-1.0, NAN, INFINITY, -0.0 - 1e-300};
    for (size_t i = 0; i < sizeof bad_mass / sizeof bad_mass[0]; i++) {
        slew_bc bc = {.kind = SLEW_BC_CLAMPED, .tip_mass = bad_mass[i]};
        assert_int_equal(slew_bc_check(&bc), SLEW_ERR_ARG);
        bc.tip_mass = 0.0;
        bc.tip_inertia = bad_mass[i];
        assert_int_equal(slew_bc_check(&bc), SLEW_ERR_ARG);
    }
    const double bad_offset[] = {-1.0, -2.0, NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof bad_offset / sizeof bad_offset[0]; i++) {
        slew_bc bc = {.kind = SLEW_BC_PINNED, .tip_mass = 1.0,
                      .tip_offset = bad_offset[i]};
        assert_int_equal(slew_bc_check(&bc), SLEW_ERR_ARG);
    }
    slew_bc ok = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .tip_mass = 1e12,
                  .tip_inertia = 1e12, .tip_offset = -0.999};
    assert_int_equal(slew_bc_check(&ok), SLEW_OK);
    ok.tip_mass = 2e12;
    assert_int_equal(slew_bc_check(&ok), SLEW_ERR_RANGE);
    ok.tip_mass = 1.0;
    ok.tip_offset = 10.5;
    assert_int_equal(slew_bc_check(&ok), SLEW_ERR_RANGE);
    /* beta_1^4 ~ kappa / (1/3 + MU (1 + C)^2) would be subnormal */
    slew_bc soft = {.kind = SLEW_BC_SPRING, .ratio = 1e-295, .tip_mass = 1e12,
                    .tip_offset = 10.0};
    assert_int_equal(slew_bc_check(&soft), SLEW_ERR_RANGE);
    double b;
    assert_int_equal(slew_eigen_roots(&soft, 1, &b), SLEW_ERR_RANGE);
}

/* Extreme but valid payloads: finite, ascending roots and finite modes. */
static void test_extremes_finite(void **state)
{
    (void)state;
    const slew_bc bcs[] = {
        {.kind = SLEW_BC_SPRING, .ratio = 1e-250, .hub_inertia = 1e12,
         .tip_mass = 1e12, .tip_inertia = 1e12, .tip_offset = 10.0},
        {.kind = SLEW_BC_SPRING, .ratio = 1e300, .tip_mass = 1e-12},
        {.kind = SLEW_BC_CLAMPED, .tip_mass = 1e12, .tip_offset = -0.999999},
        {.kind = SLEW_BC_PINNED, .tip_inertia = 1e12},
    };
    enum { N = 200 };
    slew_mode *m = malloc(N * sizeof *m);
    assert_non_null(m);
    for (size_t t = 0; t < sizeof bcs / sizeof bcs[0]; t++) {
        assert_int_equal(slew_modes(&bcs[t], N, m), SLEW_OK);
        for (size_t i = 0; i < N; i++) {
            assert_true(isfinite(m[i].beta) && isfinite(m[i].slope0) &&
                        isfinite(m[i].tip) && isfinite(m[i].tip_slope) &&
                        isfinite(m[i].inertia));
            if (i > 0)
                assert_true(m[i].beta >= m[i - 1].beta);
            double d[4];
            slew_mode_eval(&m[i], 0.5, d);
            assert_true(isfinite(d[0]) && isfinite(d[3]));
        }
    }
    free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots_vs_mpmath),
        cmocka_unit_test(test_modes_vs_mpmath),
        cmocka_unit_test(test_duality),
        cmocka_unit_test(test_orthogonality_and_conditions),
        cmocka_unit_test(test_tiny_payload_matches_fast_path),
        cmocka_unit_test(test_count_many),
        cmocka_unit_test(test_count_at_roots),
        cmocka_unit_test(test_bc_check_payload),
        cmocka_unit_test(test_extremes_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
