/* Eigenvalues: against the mpmath references of tests/ref/gen_eigen.py
 * (50-digit roots found by a sign scan, no assumed brackets), the
 * Wittrick-Williams count, limits and error paths. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "slew.h"

/* A root of a 1-ulp-accurate solver differs from the exact value by at most
 * ~1 ulp = 2.2e-16 relative; the issue asks for <= 1e-15. */
#define ROOT_RTOL 1e-15

/* Every reference root, to 1e-15 relative, and the count around each
 * computed root. */
static void test_roots_vs_mpmath(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_roots.json");
    json_t *cases = json_object_get(ref, "cases");
    size_t ci;
    json_t *c;
    size_t checked = 0;
    double worst = 0.0;
    json_array_foreach(cases, ci, c)
    {
        slew_bc bc = bc_from_ref(c);
        size_t n = (size_t)json_integer_value(json_object_get(c, "scanned"));
        double *beta = malloc(n * sizeof *beta);
        assert_non_null(beta);
        assert_int_equal(slew_eigen_roots(&bc, n, beta), SLEW_OK);
        json_t *roots = json_object_get(c, "roots");
        size_t ri;
        json_t *r;
        json_array_foreach(roots, ri, r)
        {
            size_t i = (size_t)json_integer_value(json_array_get(r, 0));
            double want = ref_num(json_array_get(r, 1));
            assert_true(i >= 1 && i <= n);
            if (want == 0.0) {
                assert_true(beta[i - 1] == 0.0);
            } else {
                double e = fabs(beta[i - 1] - want) / want;
                if (e > worst)
                    worst = e;
                assert_close(beta[i - 1], want, ROOT_RTOL, 0.0);
            }
            checked++;
        }
        /* The reference scan found exactly n roots up to its last one: the
         * computed list has the same count, ascending, each counted once. */
        for (size_t i = 0; i < n; i++) {
            if (i > 0)
                assert_true(beta[i] > beta[i - 1]);
            size_t below, upto;
            double hi = i + 1 < n ? 0.5 * (beta[i] + beta[i + 1])
                                  : beta[i] * (1 + 1e-9) + 1e-9;
            assert_int_equal(slew_eigen_count(&bc, hi, &upto), SLEW_OK);
            assert_int_equal(upto, i + 1);
            if (beta[i] > 0) {
                double lo = i > 0 ? 0.5 * (beta[i - 1] + beta[i])
                                  : 0.5 * beta[i];
                assert_int_equal(slew_eigen_count(&bc, lo, &below), SLEW_OK);
                assert_int_equal(below, i);
            }
        }
        free(beta);
    }
    print_message("checked %zu reference roots, worst relative error %.3g\n",
                  checked, worst);
    assert_true(checked > 500);
    json_decref(ref);
}

/* Counting across a dense sweep of kappa and j: for each root the count
 * just below is i - 1 and just above is i (the count is computed from the
 * hub's dynamic stiffness, independently of the solver). */
static void test_count_sweep(void **state)
{
    (void)state;
    static const double js[] = {0.0, 0.01, 1.0, 10.0, 1e3};
    enum { N = 60 };
    double beta[N];
    for (size_t jj = 0; jj < sizeof js / sizeof js[0]; jj++) {
        for (int e = -100; e <= 120; e += 3) {
            slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = pow(10.0, e / 10.0), .hub_inertia = js[jj]};
            assert_int_equal(slew_eigen_roots(&bc, N, beta), SLEW_OK);
            for (size_t i = 0; i < N; i++) {
                size_t cnt;
                double d = 1e-10 * beta[i];
                assert_int_equal(slew_eigen_count(&bc, beta[i] - d, &cnt),
                                 SLEW_OK);
                assert_int_equal(cnt, i);
                assert_int_equal(slew_eigen_count(&bc, beta[i] + d, &cnt),
                                 SLEW_OK);
                assert_int_equal(cnt, i + 1);
                if (i > 0)
                    assert_true(beta[i] > beta[i - 1]);
            }
        }
    }
}

/* The characteristic equation itself holds at every root, to rounding, in
 * its cosh-divided form (docs/physics.md §4.3), for high modes too. */
static void test_residual(void **state)
{
    (void)state;
    enum { N = 20000 };
    double *beta = malloc(N * sizeof *beta);
    assert_non_null(beta);
    static const double ks[] = {1e-10, 1e-3, 1.0, 1e3, 1e12};
    static const double js[] = {0.0, 1.0};
    for (size_t a = 0; a < 5; a++) {
        for (size_t b = 0; b < 2; b++) {
            slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = ks[a], .hub_inertia = js[b]};
            assert_int_equal(slew_eigen_roots(&bc, N, beta), SLEW_OK);
            for (size_t i = 1; i < N; i += 7) {
                double x = beta[i];
                double keff = ks[a] - js[b] * x * x * x * x;
                double s = sin(x), c = cos(x), t = tanh(x), sg = 1 / cosh(x);
                /* Residual relative to the sizes of its terms, in units of
                 * the rounding of x (ulp(x) * |d/dx|). */
                double g = x * (s - c * t) - keff * (sg + c);
                double scale = (x + fabs(keff)) * (fabs(x) * DBL_EPSILON * 4 +
                                                   4 * DBL_EPSILON);
                assert_true(fabs(g) <= 8 * scale);
            }
        }
    }
    free(beta);
}

static void test_limits(void **state)
{
    (void)state;
    enum { N = 50 };
    double p[N], c[N], s0[N], sinf_[N], a[N];
    slew_bc pinned = {.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0}, clamped = {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0};
    assert_int_equal(slew_eigen_roots(&pinned, N, p), SLEW_OK);
    assert_int_equal(slew_eigen_roots(&clamped, N, c), SLEW_OK);
    slew_bc sp0 = {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 0.0};
    slew_bc spi = {.kind = SLEW_BC_SPRING, .ratio = INFINITY, .hub_inertia = 3.0};
    assert_int_equal(slew_eigen_roots(&sp0, N, s0), SLEW_OK);
    assert_int_equal(slew_eigen_roots(&spi, N, sinf_), SLEW_OK);
    assert_true(p[0] == 0.0);
    for (size_t i = 0; i < N; i++) {
        assert_true(p[i] == s0[i]);
        assert_true(c[i] == sinf_[i]);
    }
    /* kappa -> 0 and kappa -> inf approach the limits continuously. */
    slew_bc soft = {.kind = SLEW_BC_SPRING, .ratio = 1e-200, .hub_inertia = 0.0};
    assert_int_equal(slew_eigen_roots(&soft, N, a), SLEW_OK);
    assert_close(a[0], pow(3e-200, 0.25), 1e-14, 0);
    for (size_t i = 1; i < N; i++)
        assert_close(a[i], p[i], 1e-15, 0);
    slew_bc stiff = {.kind = SLEW_BC_SPRING, .ratio = 1e300, .hub_inertia = 0.0};
    assert_int_equal(slew_eigen_roots(&stiff, N, a), SLEW_OK);
    for (size_t i = 0; i < N; i++)
        assert_close(a[i], c[i], 1e-15, 0);
    /* Bracketing: pinned-free < spring < clamped-free (j = 0, Table 2). */
    slew_bc mid = {.kind = SLEW_BC_SPRING, .ratio = 5.0, .hub_inertia = 0.0};
    assert_int_equal(slew_eigen_roots(&mid, N, a), SLEW_OK);
    for (size_t i = 0; i < N; i++) {
        assert_true(a[i] > p[i]);
        assert_true(a[i] < c[i]);
    }
    /* A large hub inertia locks the hub: roots 2.. approach clamped-free
     * roots from above, root 1 -> (kappa / j)^(1/4). */
    slew_bc heavy = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 1e9};
    assert_int_equal(slew_eigen_roots(&heavy, N, a), SLEW_OK);
    assert_close(a[0], pow(1.0 / (1e9 + 1.0 / 3.0), 0.25), 1e-6, 0);
    for (size_t i = 1; i < N; i++) {
        assert_true(a[i] >= c[i - 1]);
        assert_close(a[i], c[i - 1], 1e-8, 0);
    }
}

/* The asymptote tan beta -> 1 + kappa / beta for high modes (j = 0). */
static void test_asymptote(void **state)
{
    (void)state;
    enum { N = 100000 };
    double *beta = malloc(N * sizeof *beta);
    assert_non_null(beta);
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 7.0, .hub_inertia = 0.0};
    assert_int_equal(slew_eigen_roots(&bc, N, beta), SLEW_OK);
    for (size_t i = 1000; i < N; i += 997) {
        double x = beta[i];
        /* beta = i pi + atan(1 + kappa / beta) (0-based i). */
        double want = (double)i * 3.14159265358979323846 + atan(1 + 7.0 / x);
        assert_close(x, want, 4e-16, 0);
    }
    free(beta);
}

static void test_errors(void **state)
{
    (void)state;
    double b[4];
    size_t cnt;
    slew_bc ok = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    assert_int_equal(slew_eigen_roots(NULL, 4, b), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_roots(&ok, 4, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_roots(&ok, 0, b), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_roots(&ok, SLEW_MAX_MODES + 1, b),
                     SLEW_ERR_RANGE);
    slew_bc bad[] = {
        {.kind = SLEW_BC_SPRING, .ratio = -1.0, .hub_inertia = 0.0},     {.kind = SLEW_BC_SPRING, .ratio = NAN, .hub_inertia = 0.0},
        {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = NAN},      {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = -0.5},
        {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = INFINITY}, {.kind = SLEW_BC_SPRING, .ratio = -INFINITY, .hub_inertia = 0.0},
        {.kind = (slew_bc_kind)42, .ratio = 1.0},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(slew_bc_check(&bad[i]), SLEW_ERR_ARG);
        assert_int_equal(slew_eigen_roots(&bad[i], 4, b), SLEW_ERR_ARG);
        assert_int_equal(slew_eigen_count(&bad[i], 1.0, &cnt), SLEW_ERR_ARG);
    }
    slew_bc range[] = {{.kind = SLEW_BC_SPRING, .ratio = 1e-310, .hub_inertia = 0.0},
                       {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 2 * SLEW_HUB_INERTIA_MAX},
                       {.kind = SLEW_BC_SPRING, .ratio = 1e-299, .hub_inertia = 1e3}};
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(slew_bc_check(&range[i]), SLEW_ERR_RANGE);
        assert_int_equal(slew_eigen_roots(&range[i], 4, b), SLEW_ERR_RANGE);
    }
    assert_int_equal(slew_bc_check(NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_count(&ok, -1.0, &cnt), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_count(&ok, NAN, &cnt), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_count(&ok, 1.0, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_count(&ok, INFINITY, &cnt), SLEW_ERR_ARG);
    assert_int_equal(slew_eigen_count(&ok, 1e300, &cnt), SLEW_ERR_RANGE);
    assert_int_equal(slew_eigen_count(&ok, 1e12, &cnt), SLEW_OK);
    assert_true(cnt == (size_t)(1e12 / 3.14159265358979323846 + 0.25));
    /* Valid edge values. */
    slew_bc edge[] = {{.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 0.0},
                      {.kind = SLEW_BC_SPRING, .ratio = INFINITY, .hub_inertia = 0.0},
                      {.kind = SLEW_BC_SPRING, .ratio = SLEW_RATIO_MIN, .hub_inertia = 0.0},
                      {.kind = SLEW_BC_SPRING, .ratio = 2e-288, .hub_inertia = SLEW_HUB_INERTIA_MAX},
                      {.kind = SLEW_BC_SPRING, .ratio = DBL_MAX, .hub_inertia = SLEW_HUB_INERTIA_MAX},
                      {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = SLEW_HUB_INERTIA_MAX},
                      {.kind = SLEW_BC_CLAMPED, .ratio = NAN, .hub_inertia = NAN}};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++) {
        assert_int_equal(slew_bc_check(&edge[i]), SLEW_OK);
        assert_int_equal(slew_eigen_roots(&edge[i], 4, b), SLEW_OK);
        for (int k = 0; k < 4; k++)
            assert_true(isfinite(b[k]));
    }
    /* The ratio's bound with a hub inertia and a payload, and that
     * slew_bc_check applies exactly it. */
    slew_bc pay = {.kind = SLEW_BC_SPRING, .hub_inertia = 2.0,
                   .tip_mass = 0.5, .tip_inertia = 0.25, .tip_offset = 1.0};
    double lo = slew_bc_ratio_min(&pay);
    assert_true(lo == SLEW_RATIO_MIN * (1.0 + 2.0 + 0.5 * 4.0 + 0.25));
    pay.ratio = lo;
    assert_int_equal(slew_bc_check(&pay), SLEW_OK);
    pay.ratio = nextafter(lo, 0.0);
    assert_int_equal(slew_bc_check(&pay), SLEW_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots_vs_mpmath), cmocka_unit_test(test_count_sweep),
        cmocka_unit_test(test_residual),        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_asymptote),       cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
