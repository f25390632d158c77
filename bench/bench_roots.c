/* Benchmark: the cost of one low root, the first N (default 7) roots of
 * the spring hub for M (default 20000) random compliance ratios kL/EI,
 * log-uniform over [1e-3, 1e3], without hub inertia (j = 0) and with a
 * random one (j log-uniform over [1e-3, 1e3]).  Usage: bench_roots [M [N]].
 * Prints nanoseconds per root, the best of 11 passes, in the thread's CPU
 * time (so that other processes on a loaded machine inflate it less than
 * the wall clock), and a checksum.  Target (issue 14): <= 60 ns per root
 * for roots 1-7 with j = 0. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "slew.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double uniform(uint64_t *state) /* xorshift64*, in [0, 1) */
{
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    return (double)((*state * 2685821657736338717u) >> 11) * 0x1p-53;
}

int main(int argc, char **argv)
{
    long M = argc > 1 ? atol(argv[1]) : 20000;
    long N = argc > 2 ? atol(argv[2]) : 7;
    if (M < 1 || N < 1 || N > 1000) {
        fprintf(stderr, "usage: bench_roots [M >= 1 [1 <= N <= 1000]]\n");
        return 2;
    }
    double *kappa = malloc((size_t)M * sizeof *kappa);
    double *inertia = malloc((size_t)M * sizeof *inertia);
    double *beta = malloc((size_t)N * sizeof *beta);
    if (!kappa || !inertia || !beta)
        return 1;
    uint64_t state = 0x9E3779B97F4A7C15u;
    for (long i = 0; i < M; i++) {
        kappa[i] = pow(10.0, -3.0 + 6.0 * uniform(&state));
        inertia[i] = pow(10.0, -3.0 + 6.0 * uniform(&state));
    }
    for (int with_j = 0; with_j <= 1; with_j++) {
        double best = INFINITY, sum = 0.0;
        for (int pass = 0; pass < 11; pass++) {
            sum = 0.0;
            double t0 = cpu_now();
            for (long i = 0; i < M; i++) {
                slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = kappa[i], .hub_inertia = with_j ? inertia[i] : 0.0};
                slew_status st = slew_eigen_roots(&bc, (size_t)N, beta);
                if (st != SLEW_OK) {
                    fprintf(stderr, "bench_roots: %s\n", slew_status_str(st));
                    return 1;
                }
                for (long k = 0; k < N; k++)
                    sum += beta[k];
            }
            double dt = cpu_now() - t0;
            if (dt < best)
                best = dt;
        }
        printf("%s: roots 1-%ld, %ld ratios: ns_per_root=%.1f checksum=%.12g\n",
               with_j ? "j random" : "j = 0   ", N, M,
               1e9 * best / ((double)M * (double)N), sum);
    }
    free(kappa);
    free(inertia);
    free(beta);
    return 0;
}
