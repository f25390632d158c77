/* Roots 1-10 of the spring hub over many random (kL/EI, j) pairs
 * (default 1e5; SLEW_RANDOM_PAIRS=N sets N, e.g. 1000000 once by hand).
 * Each root is checked by means independent of the solver's path:
 *   - it lies in its proved bracket [c_(i-1), c_i] (docs/physics.md §5);
 *   - the Wittrick-Williams count just below and above it is i - 1 and i;
 *   - the characteristic function changes sign across beta (1 -+ 1e-15),
 *     evaluated here in long double from its own formulas (docs/physics.md
 *     §4.2-4.3), so the root is within 1e-15 relative of the exact one;
 *   - for j = 0 (where the solver starts from fitted guesses and takes one
 *     step) it equals, to 2 ulp, the root found with a negligible hub
 *     inertia j = 1e-300, which runs the general iteration from the phase
 *     guesses to convergence. */
#include <float.h>
#include <stdlib.h>

#include "test_util.h"

#include "slew.h"

enum { NROOTS = 10 };

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

static double uniform(void) /* xorshift64*, in [0, 1) */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717u) >> 11) * 0x1p-53;
}

/* sign of f = beta (sC - cS) - (kappa - j beta^4) (1 + cC) at b, which is
 * also the sign of f / cosh. Below 1 the power series in z = beta^4 (the
 * closed forms cancel): 1 + cC = 2 + sum_{k>=1} (-4)^k z^k / (4k)!,
 * beta (sC - cS) = -sum_{k>=1} (-4)^k z^k / (4k-1)!. */
static int f_sign(long double b, double kappa, double j)
{
    long double keff = (long double)kappa - (long double)j * b * b * b * b;
    long double f;
    if (b < 1.0L) {
        long double z = b * b * b * b, term = 1.0L, n = 2.0L, p = 0.0L;
        for (int k = 1; k <= 12; k++) {
            /* term = (-4 z)^k / (4k - 1)! */
            term *= -4.0L * z;
            for (int m = k == 1 ? 1 : 4 * k - 4; m <= 4 * k - 1; m++)
                term /= (long double)m;
            p -= term;
            n += term / (long double)(4 * k);
        }
        f = p - keff * n;
    } else {
        long double s = sinl(b), c = cosl(b);
        f = b * (s - c * tanhl(b)) - keff * (1.0L / coshl(b) + c);
    }
    return (f > 0) - (f < 0);
}

static void check_pair(double kappa, double j, const double *clamped,
                       size_t *n_fast_compared)
{
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = kappa, .hub_inertia = j};
    double beta[NROOTS];
    slew_status st = slew_eigen_roots(&bc, NROOTS, beta);
    if (st != SLEW_OK) {
        print_error("kappa %.17g j %.17g: %s\n", kappa, j, slew_status_str(st));
        fail();
    }
    for (size_t i = 1; i <= NROOTS; i++) {
        double x = beta[i - 1];
        if (i == 1 && kappa == 0.0) {
            assert_true(x == 0.0); /* the rigid mode */
            continue;
        }
        if (!(x >= clamped[i - 1] && x <= clamped[i])) {
            print_error("kappa %.17g j %.17g root %zu = %.17g outside "
                        "[%.17g, %.17g]\n",
                        kappa, j, i, x, clamped[i - 1], clamped[i]);
            fail();
        }
        size_t below, above;
        assert_int_equal(slew_eigen_count(&bc, x * (1 - 1e-12), &below), SLEW_OK);
        assert_int_equal(slew_eigen_count(&bc, x * (1 + 1e-12), &above), SLEW_OK);
        int sl = f_sign((long double)x * (1 - 1e-15L), kappa, j);
        int sr = f_sign((long double)x * (1 + 1e-15L), kappa, j);
        if (below != i - 1 || above != i || sl * sr > 0) {
            print_error("kappa %.17g j %.17g root %zu = %.17g: counts %zu %zu, "
                        "signs %d %d\n",
                        kappa, j, i, x, below, above, sl, sr);
            fail();
        }
    }
    if (j == 0.0 && kappa >= 1e-290) {
        slew_bc general = {.kind = SLEW_BC_SPRING, .ratio = kappa, .hub_inertia = 1e-300};
        double ref[NROOTS];
        assert_int_equal(slew_eigen_roots(&general, NROOTS, ref), SLEW_OK);
        for (size_t i = 0; i < NROOTS; i++)
            assert_close(beta[i], ref[i], 4.5e-16, 0.0);
        (*n_fast_compared)++;
    }
}

static void test_random_pairs(void **state)
{
    (void)state;
    long npairs = 100000;
    const char *env = getenv("SLEW_RANDOM_PAIRS");
    if (env && atol(env) > 0)
        npairs = atol(env);
    slew_bc cl = {.kind = SLEW_BC_CLAMPED, .ratio = 0.0, .hub_inertia = 0.0};
    double clamped[NROOTS + 1];
    clamped[0] = 0.0;
    assert_int_equal(slew_eigen_roots(&cl, NROOTS, clamped + 1), SLEW_OK);
    size_t compared = 0;
    for (long p = 0; p < npairs; p++) {
        /* kappa: log-uniform over 1e-12..1e12 mostly, over the whole
         * accepted range sometimes, and 0; j: 0 for a third of the pairs,
         * else log-uniform over 1e-8..1e8 or up to the accepted maximum. */
        double u = uniform(), kappa, j;
        if (u < 0.02)
            kappa = 0.0;
        else if (u < 0.1)
            kappa = pow(10.0, -299.0 + 607.0 * uniform());
        else
            kappa = pow(10.0, -12.0 + 24.0 * uniform());
        double w = uniform();
        if (w < 1.0 / 3.0)
            j = 0.0;
        else if (w < 0.95)
            j = pow(10.0, -8.0 + 16.0 * uniform());
        else
            j = SLEW_HUB_INERTIA_MAX * pow(10.0, -30.0 * uniform());
        if (kappa > 0.0 && kappa < SLEW_RATIO_MIN * (1.0 + j))
            kappa = SLEW_RATIO_MIN * (1.0 + j);
        check_pair(kappa, j, clamped, &compared);
    }
    print_message("checked %ld random (kL/EI, j) pairs, %zu of them with j = 0 "
                  "against the general iteration\n",
                  npairs, compared);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_pairs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
