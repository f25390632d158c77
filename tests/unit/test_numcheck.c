/* LAPACK never speaks: the library's XERBLA and LAPACKE_xerbla replace the
 * printing (and, for reference LAPACK, STOPping) ones, in a program linked
 * against the static libslew like every user's. Illegal calls are made on
 * purpose with stdout and stderr captured; they must return INFO < 0 and
 * print nothing. Run it with LD_LIBRARY_PATH pointing at another LAPACK
 * (OpenBLAS) to check that one too. */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include <lapacke.h>

#include "slew.h"
#include "test_util.h"

/* Runs fn with fds 1 and 2 sent to a temporary file; returns the number
 * of bytes written there. */
static long captured_bytes(void (*fn)(void *), void *arg)
{
    fflush(stdout);
    fflush(stderr);
    FILE *tmp = tmpfile();
    assert_non_null(tmp);
    int saved1 = dup(1), saved2 = dup(2);
    assert_true(saved1 >= 0 && saved2 >= 0);
    assert_true(dup2(fileno(tmp), 1) >= 0 && dup2(fileno(tmp), 2) >= 0);
    fn(arg);
    fflush(stdout);
    fflush(stderr);
    dup2(saved1, 1);
    dup2(saved2, 2);
    close(saved1);
    close(saved2);
    fseek(tmp, 0, SEEK_END);
    long n = ftell(tmp);
    fclose(tmp);
    return n;
}

static void illegal_lapack_calls(void *arg)
{
    lapack_int *info = arg;
    double a[4] = {1, 2, 3, 4}, scale[2];
    lapack_int ilo, ihi;
    /* N = -1: dgebal calls XERBLA('DGEBAL', 2) */
    info[0] = LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'B', -1, a, 2, &ilo, &ihi,
                                  scale);
    /* a NaN reaching the balancing: XERBLA('DGEBAL', 3) in LAPACK >= 3.11 */
    a[1] = NAN;
    info[1] = LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'B', 2, a, 2, &ilo, &ihi,
                                  scale);
    /* a bad layout: LAPACKE_xerbla */
    info[2] = LAPACKE_dgebal(12345, 'B', 2, a, 2, &ilo, &ihi, scale);
}

static void xerbla_is_quiet(void **state)
{
    (void)state;
    /* Use the library first, as any program does, so that whatever the
     * static archive brings in for LAPACK's sake is linked. */
    slew_system sys;
    slew_system_default(&sys);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&sys, SLEW_MODEL_SERVO, 2, &m, NULL),
                     SLEW_OK);
    slew_pole poles[4];
    size_t np = 0;
    assert_int_equal(slew_model_poles(m, poles, &np), SLEW_OK);
    slew_model_free(&m);

    lapack_int info[3] = {0, 0, 0};
    long printed = captured_bytes(illegal_lapack_calls, info);
    assert_int_equal(printed, 0);
    assert_true(info[0] < 0);
    assert_true(info[1] <= 0); /* older LAPACKs do not check for NaN */
    assert_true(info[2] < 0);
}

static void non_finite_model_is_refused_before_lapack(void **state)
{
    (void)state;
    slew_system sys;
    slew_system_default(&sys);
    slew_model *m = NULL;
    assert_int_equal(slew_model_create(&sys, SLEW_MODEL_CASE2, 2, &m, NULL),
                     SLEW_OK);
    m->A[1] = NAN; /* a caller that edits its model */
    slew_pole poles[6];
    size_t np = 7;
    assert_int_equal(slew_model_poles(m, poles, &np), SLEW_ERR_RANGE);
    assert_int_equal(np, 0);
    m->A[1] = INFINITY;
    assert_int_equal(slew_model_poles(m, poles, &np), SLEW_ERR_RANGE);
    slew_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(xerbla_is_quiet),
        cmocka_unit_test(non_finite_model_is_refused_before_lapack),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
