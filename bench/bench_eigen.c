/* Benchmark: spring-free eigenvalues, the first N roots for M ratios
 * log-spaced over [1e-3, 1e3] (the same work as `slew bench eigen` and a
 * scipy brentq peer).  Usage: bench_eigen [M [N]].
 * Prints roots, seconds, roots per second and the checksum (sum of roots),
 * which must match the scipy peer's to ~1e-9 relative.  Target: >= 1e7
 * roots/s on one core. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "slew.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    long M = argc > 1 ? atol(argv[1]) : 1000;
    long N = argc > 2 ? atol(argv[2]) : 1000;
    if (M < 1 || N < 1 || (size_t)N > SLEW_MAX_MODES) {
        fprintf(stderr, "usage: bench_eigen [M >= 1 [1 <= N <= %zu]]\n",
                SLEW_MAX_MODES);
        return 2;
    }
    double *beta = malloc((size_t)N * sizeof *beta);
    if (!beta)
        return 1;
    double sum = 0.0;
    double t0 = now();
    for (long i = 0; i < M; i++) {
        double e = M > 1 ? -3.0 + 6.0 * (double)i / (double)(M - 1) : -3.0;
        slew_bc bc = {SLEW_BC_SPRING, pow(10.0, e), 0.0};
        slew_status st = slew_eigen_roots(&bc, (size_t)N, beta);
        if (st != SLEW_OK) {
            fprintf(stderr, "bench_eigen: %s\n", slew_status_str(st));
            free(beta);
            return 1;
        }
        for (long k = 0; k < N; k++)
            sum += beta[k];
    }
    double dt = now() - t0;
    double roots = (double)M * (double)N;
    printf("roots=%.0f seconds=%.4f roots_per_s=%.0f checksum=%.12f\n", roots,
           dt, roots / dt, sum);
    free(beta);
    return 0;
}
