/* The libraries run OpenBLAS, on one thread unless the environment asks
 * for more (src/blas.c). Debian's libblas.so.3/liblapack.so.3 alternatives
 * may select the reference implementation: the LAPACK and BLAS routines
 * must bind to OpenBLAS whatever they select. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cblas.h>

#include "test_util.h"

/* Two routines that slew calls through LAPACKE and SLICOT (Fortran names). */
extern void dhseqr_(void);
extern void dgemm_(void);

static const char *library_of(void (*fn)(void))
{
    Dl_info info;
    void *addr;
    memcpy(&addr, &fn, sizeof addr); /* function to object pointer */
    return dladdr(addr, &info) && info.dli_fname ? info.dli_fname : "?";
}

static void lapack_and_blas_are_openblas(void **state)
{
    (void)state;
    const char *lapack = library_of(dhseqr_), *blas = library_of(dgemm_);
    if (!strstr(lapack, "openblas") || !strstr(blas, "openblas"))
        fail_msg("dhseqr_ from %s, dgemm_ from %s: not OpenBLAS", lapack,
                 blas);
}

static int threads_asked_in_environment(void)
{
    return getenv("OPENBLAS_NUM_THREADS") || getenv("GOTO_NUM_THREADS") ||
           getenv("OMP_NUM_THREADS");
}

static void one_thread_by_default(void **state)
{
    (void)state;
    if (threads_asked_in_environment())
        skip(); /* the user's setting applies, checked below */
    assert_int_equal(openblas_get_num_threads(), 1);
}

/* OPENBLAS_NUM_THREADS=2 in the environment of a fresh process gives it two
 * threads (on a machine with two CPUs or more): the default does not
 * override the user. */
static void environment_is_respected(void **state)
{
    const char *self = *state;
    cpu_set_t cpus;
    if (sched_getaffinity(0, sizeof cpus, &cpus) != 0 || CPU_COUNT(&cpus) < 2)
        skip();
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "OPENBLAS_NUM_THREADS=2 '%s' --threads", self);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    int threads = 0;
    assert_int_equal(fscanf(p, "%d", &threads), 1);
    assert_int_equal(pclose(p), 0);
    assert_int_equal(threads, 2);
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--threads") == 0) {
        printf("%d\n", openblas_get_num_threads());
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lapack_and_blas_are_openblas),
        cmocka_unit_test(one_thread_by_default),
        cmocka_unit_test_prestate(environment_is_respected, argv[0]),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
