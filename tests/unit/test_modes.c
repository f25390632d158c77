/* Mode shapes and modal quantities: against the mpmath references of
 * tests/ref/gen_eigen.py (textbook cosh/sinh forms at up to 2800 digits,
 * exact product integrals), and against quadrature of the C shapes for
 * normalization, orthogonality and the modal inertia. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "slew.h"

/* Shapes and derivatives at mode i: the double beta is ~1 ulp (up to
 * 2.2e-16 beta ~ 7e-16 i) from the exact root, and the shape built on it
 * moves by up to ~3 beta^k per unit of beta (e.g. phi''(0) / beta^2 ~
 * 2 (sin beta - cos beta) at a pinned root); the evaluation adds ~1e-16
 * beta^k.  Tolerance (1e-14 + 5e-15 i) beta^k: 5e-12 at mode 1000 (the
 * issue asks 1e-10 for phi there). */
static double shape_tol(size_t i, double beta, int k)
{
    double bk = 1.0;
    for (int q = 0; q < k; q++)
        bk *= beta > 1 ? beta : 1.0;
    return (1e-14 + 5e-15 * (double)i) * bk;
}

static void test_modes_vs_mpmath(void **state)
{
    (void)state;
    json_t *ref = load_ref("eigen_modes.json");
    json_t *cases = json_object_get(ref, "cases");
    size_t ci, mi;
    json_t *c, *m;
    double worst_phi1000 = 0.0;
    size_t checked = 0;
    json_array_foreach(cases, ci, c)
    {
        slew_bc bc = bc_from_ref(c);
        json_t *modes = json_object_get(c, "modes");
        size_t nmax = 0;
        json_array_foreach(modes, mi, m)
        {
            size_t i = (size_t)json_integer_value(json_object_get(m, "index"));
            if (i > nmax)
                nmax = i;
        }
        slew_mode *md = malloc(nmax * sizeof *md);
        assert_non_null(md);
        assert_int_equal(slew_modes(&bc, nmax, md), SLEW_OK);
        json_array_foreach(modes, mi, m)
        {
            size_t i = (size_t)json_integer_value(json_object_get(m, "index"));
            const slew_mode *p = &md[i - 1];
            double beta = ref_num(json_object_get(m, "beta"));
            assert_close(p->beta, beta, 1e-15, 0);
            assert_close(p->omega, ref_num(json_object_get(m, "omega")),
                         3e-15, 0);
            /* Modal quantities: relative 1e-13 (the rounding of beta moves
             * them by ~1e-16 i relative), absolute 1e-15 for those that
             * vanish (pinned inertias, clamped slopes). */
            double tol = 1e-14 * (1.0 + (double)i / 10.0);
            assert_close(p->slope0, ref_num(json_object_get(m, "slope0")), tol,
                         1e-15);
            assert_close(p->tip, ref_num(json_object_get(m, "tip")), tol, 0);
            assert_close(p->inertia, ref_num(json_object_get(m, "inertia")),
                         tol, 1e-15);
            json_t *xis = json_object_get(m, "xi");
            json_t *ds = json_object_get(m, "d");
            for (size_t q = 0; q < json_array_size(xis); q++) {
                double xi = ref_num(json_array_get(xis, q));
                double d[4];
                slew_mode_eval(p, xi, d);
                for (int k = 0; k < 4; k++) {
                    double want = ref_num(json_array_get(json_array_get(ds, q), (size_t)k));
                    assert_close(d[k], want, 0, shape_tol(i, p->beta, k));
                    if (k == 0 && i == 1000 && fabs(d[0] - want) > worst_phi1000)
                        worst_phi1000 = fabs(d[0] - want);
                    checked++;
                }
                double v;
                slew_mode_eval_many(p, &xi, 1, &v);
                assert_close(v, d[0], 0, 2e-15);
            }
        }
        free(md);
    }
    print_message("checked %zu shape values; mode 1000 worst |phi error| "
                  "%.3g\n",
                  checked, worst_phi1000);
    assert_true(checked > 1000);
    json_decref(ref);
}

/* Composite 5-point Gauss-Legendre on [0, 1]: exact to degree 9 per panel;
 * with 2000 panels and beta <= 60, the error for phi_m phi_n is below
 * (2 beta h)^10 / 10! ~ 1e-18. */
enum { PANELS = 2000, GL = 5, NQ = PANELS * GL };
static void gl_nodes(double *x, double *w)
{
    static const double t[GL] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                 0.5384693101056831, 0.9061798459386640};
    static const double c[GL] = {0.2369268850561891, 0.4786286704993665,
                                 0.5688888888888889, 0.4786286704993665,
                                 0.2369268850561891};
    double h = 1.0 / PANELS;
    for (size_t p = 0; p < PANELS; p++)
        for (size_t q = 0; q < GL; q++) {
            x[p * GL + q] = h * ((double)p + 0.5 * (1.0 + t[q]));
            w[p * GL + q] = 0.5 * h * c[q];
        }
}

/* int phi_m phi_n + j phi_m'(0) phi_n'(0) = delta_mn (paper Eq. 10a, with
 * the hub inertia in the weight), and the closed-form modal inertia equals
 * int xi phi by quadrature. */
static void test_orthonormal(void **state)
{
    (void)state;
    enum { NM = 18 };
    double *x = malloc(NQ * sizeof *x), *w = malloc(NQ * sizeof *w);
    double *phi = malloc((size_t)NM * NQ * sizeof *phi);
    assert_non_null(x);
    assert_non_null(w);
    assert_non_null(phi);
    gl_nodes(x, w);
    slew_bc bcs[] = {{.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0},        {.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e-10, .hub_inertia = 0},     {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e3, .hub_inertia = 0},       {.kind = SLEW_BC_SPRING, .ratio = 1e12, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.01},    {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 1.0},
                     {.kind = SLEW_BC_SPRING, .ratio = 10.0, .hub_inertia = 10.0},   {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 1.0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e-3, .hub_inertia = 10.0},
                     /* heavy hub on a soft spring: kappa - j beta^4
                      * cancels for mode 1 */
                     {.kind = SLEW_BC_SPRING, .ratio = 1e-6, .hub_inertia = 1e6},
                     /* kappa_eff changes sign near mode 17 (beta ~ 50) */
                     {.kind = SLEW_BC_SPRING, .ratio = 6.309573444801943e9, .hub_inertia = 1e3}};
    slew_mode md[NM];
    for (size_t b = 0; b < sizeof bcs / sizeof bcs[0]; b++) {
        double j = bcs[b].kind == SLEW_BC_SPRING ? bcs[b].hub_inertia : 0.0;
        assert_int_equal(slew_modes(&bcs[b], NM, md), SLEW_OK);
        for (size_t i = 0; i < NM; i++)
            slew_mode_eval_many(&md[i], x, NQ, phi + i * NQ);
        for (size_t m = 0; m < NM; m++) {
            double inert = 0;
            for (size_t q = 0; q < NQ; q++)
                inert += w[q] * x[q] * phi[m * NQ + q];
            assert_close(md[m].inertia, inert, 0, 1e-13);
            for (size_t n = m; n < NM; n++) {
                double g = j * md[m].slope0 * md[n].slope0;
                for (size_t q = 0; q < NQ; q++)
                    g += w[q] * phi[m * NQ + q] * phi[n * NQ + q];
                assert_close(g, m == n ? 1.0 : 0.0, 0, 1e-13);
            }
        }
    }
    free(x);
    free(w);
    free(phi);
}

/* Boundary conditions of every evaluated shape, up to mode 10000, and the
 * sign convention phi(1) > 0. */
static void test_boundary_conditions(void **state)
{
    (void)state;
    enum { N = 10000 };
    slew_mode *md = malloc(N * sizeof *md);
    assert_non_null(md);
    slew_bc bcs[] = {{.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0},     {.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e-10, .hub_inertia = 0},  {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e12, .hub_inertia = 0},   {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 1.0},
                     {.kind = SLEW_BC_SPRING, .ratio = 1e6, .hub_inertia = 1e-3}, {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 0.5}};
    for (size_t b = 0; b < sizeof bcs / sizeof bcs[0]; b++) {
        assert_int_equal(slew_modes(&bcs[b], N, md), SLEW_OK);
        double kappa = bcs[b].kind == SLEW_BC_SPRING ? bcs[b].ratio : 0.0;
        double j = bcs[b].kind == SLEW_BC_SPRING ? bcs[b].hub_inertia : 0.0;
        for (size_t i = 0; i < N; i++) {
            const slew_mode *p = &md[i];
            assert_true(p->tip > 0);
            assert_true(p->beta == 0 || fabs(p->tip) <= 2.0 + 1e-12);
            double d0[4], d1[4];
            slew_mode_eval(p, 0.0, d0);
            slew_mode_eval(p, 1.0, d1);
            double b1 = p->beta > 1 ? p->beta : 1.0;
            double tol = 4e-15 * (double)(i + 10);
            assert_close(d0[0], 0.0, 0, tol);
            assert_close(d1[0], p->tip, 0, tol);
            assert_close(d0[1], p->slope0, 1e-13, tol * b1);
            assert_close(d1[2], 0.0, 0, tol * b1 * b1);
            assert_close(d1[3], 0.0, 0, tol * b1 * b1 * b1);
            if (bcs[b].kind == SLEW_BC_CLAMPED) {
                assert_true(p->slope0 == 0.0);
                assert_close(d0[1], 0.0, 0, tol * b1);
            } else if (bcs[b].kind == SLEW_BC_PINNED) {
                assert_close(d0[2], 0.0, 0, tol * b1 * b1);
            } else if (p->beta > 0) {
                /* u''(0) = (kappa - j beta^4) u'(0), relative to its terms */
                double lam = p->omega * p->omega;
                double keff = kappa - j * lam;
                /* The evaluated phi'(0) has an absolute error ~tol b1,
                 * which kappa_eff multiplies; the slope0 field comes from
                 * the hub condition itself and must match phi''(0). */
                double scale = b1 * b1 + fabs(keff) * b1;
                assert_close(d0[2], keff * d0[1], 1e-13, tol * scale);
                assert_close(d0[2], keff * p->slope0, 1e-13, tol * b1 * b1);
            }
            if (p->beta > 0) /* inertia = phi''(0) / beta^4 */
                assert_close(p->inertia, d0[2] / (p->omega * p->omega), 1e-12,
                             1e-15);
        }
    }
    free(md);
}

static void test_pinned_and_rigid(void **state)
{
    (void)state;
    enum { N = 200 };
    slew_mode md[N];
    slew_bc pinned = {.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0};
    assert_int_equal(slew_modes(&pinned, N, md), SLEW_OK);
    double s3 = sqrt(3.0);
    assert_true(md[0].beta == 0.0 && md[0].omega == 0.0);
    /* to 1 ulp */
    assert_close(md[0].slope0, s3, 2.3e-16, 0);
    assert_close(md[0].tip, s3, 2.3e-16, 0);
    assert_close(md[0].inertia, 1 / s3, 2.3e-16, 0);
    for (double xi = 0; xi <= 1.0; xi += 0.125) {
        double d[4];
        slew_mode_eval(&md[0], xi, d);
        assert_close(d[0], s3 * xi, 2.3e-16, 0);
        assert_close(d[1], s3, 2.3e-16, 0);
        assert_true(d[2] == 0 && d[3] == 0);
    }
    /* Pinned-free modes carry no hub inertia coupling (paper Eq. 12) and
     * |phi(1)| = 2 (int phi^2 = phi(1)^2 / 4). */
    for (size_t i = 1; i < N; i++) {
        assert_true(md[i].inertia == 0.0);
        assert_close(md[i].tip, 2.0, 1e-14, 0);
    }
    /* Clamped-free tips are 2 too. */
    slew_bc clamped = {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0};
    assert_int_equal(slew_modes(&clamped, N, md), SLEW_OK);
    for (size_t i = 0; i < N; i++)
        assert_close(md[i].tip, 2.0, 1e-14, 0);
    /* Rigid mode with hub inertia: phi = xi / sqrt(1/3 + j). */
    slew_bc hub = {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 2.0};
    assert_int_equal(slew_modes(&hub, 3, md), SLEW_OK);
    assert_true(md[0].beta == 0.0);
    assert_close(md[0].slope0, 1 / sqrt(1.0 / 3.0 + 2.0), 2.3e-16, 0);
    /* A soft spring's first mode tends to the rigid one. */
    slew_bc soft = {.kind = SLEW_BC_SPRING, .ratio = 1e-12, .hub_inertia = 0.0};
    assert_int_equal(slew_modes(&soft, 3, md), SLEW_OK);
    assert_close(md[0].slope0, s3, 1e-6, 0);
    assert_close(md[0].inertia, 1 / s3, 1e-6, 0);
}

static void test_si(void **state)
{
    (void)state;
    slew_mode md[3];
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 2.0, .hub_inertia = 0.0};
    assert_int_equal(slew_modes(&bc, 3, md), SLEW_OK);
    /* L = 0.8 m, EI = 12 N m^2, rho = 0.45 kg/m. */
    double L = 0.8, EI = 12.0, rho = 0.45;
    slew_mode_si d;
    assert_int_equal(slew_mode_to_si(&md[1], L, EI, rho, &d), SLEW_OK);
    /* omega = (a_i)^2 sqrt(EI / rho) with a_i = beta / L. */
    double a = md[1].beta / L;
    assert_close(d.omega, a * a * sqrt(EI / rho), 1e-15, 0);
    assert_close(d.freq, d.omega / (2 * 3.14159265358979323846), 1e-15, 0);
    assert_close(d.tau0, L * L * sqrt(rho / EI), 1e-15, 0);
    assert_close(d.tip, md[1].tip / sqrt(rho * L), 1e-15, 0);
    assert_close(d.slope0, md[1].slope0 / (L * sqrt(rho * L)), 1e-15, 0);
    assert_close(d.inertia, md[1].inertia * sqrt(rho * L * L * L), 1e-15, 0);
    assert_int_equal(slew_mode_to_si(&md[1], 0.0, EI, rho, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_to_si(&md[1], L, -1.0, rho, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_to_si(&md[1], L, EI, NAN, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_to_si(&md[1], INFINITY, EI, rho, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_to_si(NULL, L, EI, rho, &d), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_to_si(&md[1], L, EI, rho, NULL), SLEW_ERR_ARG);
}

static void test_errors(void **state)
{
    (void)state;
    slew_mode md[2];
    slew_bc ok = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    slew_bc bad = {.kind = SLEW_BC_SPRING, .ratio = NAN, .hub_inertia = 0.0};
    assert_int_equal(slew_modes(NULL, 2, md), SLEW_ERR_ARG);
    assert_int_equal(slew_modes(&ok, 2, NULL), SLEW_ERR_ARG);
    assert_int_equal(slew_modes(&ok, 0, md), SLEW_ERR_ARG);
    assert_int_equal(slew_modes(&ok, SLEW_MAX_MODES + 1, md), SLEW_ERR_RANGE);
    assert_int_equal(slew_modes(&bad, 2, md), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_from_root(&ok, -1.0, md), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_from_root(&ok, NAN, md), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_from_root(&ok, INFINITY, md), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_from_root(&bad, 1.0, md), SLEW_ERR_ARG);
    assert_int_equal(slew_mode_from_root(&ok, 1.0, NULL), SLEW_ERR_ARG);
    /* from_root reproduces slew_modes. */
    assert_int_equal(slew_modes(&ok, 2, md), SLEW_OK);
    slew_mode one;
    assert_int_equal(slew_mode_from_root(&ok, md[1].beta, &one), SLEW_OK);
    assert_true(one.tip == md[1].tip && one.slope0 == md[1].slope0);
}

/* The grid recurrence against the direct evaluation, all paths (series,
 * rigid, coarse and fine grids, low and high modes). */
static void test_eval_grid(void **state)
{
    (void)state;
    enum { N = 2000, PMAX = 10001 };
    slew_mode *md = malloc(N * sizeof *md);
    double *xi = malloc(PMAX * sizeof *xi), *a = malloc(PMAX * sizeof *a),
           *g = malloc(PMAX * sizeof *g);
    assert_non_null(md);
    assert_non_null(xi);
    assert_non_null(a);
    assert_non_null(g);
    slew_bc bcs[] = {{.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0}, {.kind = SLEW_BC_SPRING, .ratio = 1e-3, .hub_inertia = 0},
                     {.kind = SLEW_BC_SPRING, .ratio = 3.0, .hub_inertia = 0.5}, {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0}};
    static const size_t nps[] = {1, 2, 3, 17, 1001, 10001};
    double worst = 0;
    for (size_t b = 0; b < 4; b++) {
        assert_int_equal(slew_modes(&bcs[b], N, md), SLEW_OK);
        for (size_t q = 0; q < 6; q++) {
            size_t np = nps[q];
            for (size_t k = 0; k < np; k++)
                xi[k] = np > 1 ? (double)k / (double)(np - 1) : 0.0;
            for (size_t i = 0; i < N; i += (i < 20 ? 1 : 97)) {
                slew_mode_eval_many(&md[i], xi, np, a);
                slew_mode_eval_grid(&md[i], np, g);
                for (size_t k = 0; k < np; k++) {
                    double e = fabs(a[k] - g[k]);
                    if (e > worst)
                        worst = e;
                    /* Both round the angle beta (1 - xi): ~ulp(beta). */
                    assert_close(g[k], a[k], 0, 2e-14 + 1e-15 * md[i].beta);
                }
                assert_true(g[0] == 0.0);
            }
        }
    }
    print_message("eval_grid vs eval_many: worst %.3g\n", worst);
    free(md);
    free(xi);
    free(a);
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_modes_vs_mpmath),
        cmocka_unit_test(test_orthonormal),
        cmocka_unit_test(test_boundary_conditions),
        cmocka_unit_test(test_pinned_and_rigid),
        cmocka_unit_test(test_eval_grid),
        cmocka_unit_test(test_si),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
