/* Benchmark: mode-shape evaluation, slew_mode_eval_many on P equally
 * spaced points for modes 1..N of a spring hub (kL/EI = 1).
 * Usage: bench_modes [N [P [REPEAT]]].  Target: >= 2e7 points/s.  Also
 * times slew_mode_eval_grid on the same grid. */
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
    long N = argc > 1 ? atol(argv[1]) : 100;
    long P = argc > 2 ? atol(argv[2]) : 10001;
    long R = argc > 3 ? atol(argv[3]) : 10;
    if (N < 1 || P < 2 || R < 1 || (size_t)N > SLEW_MAX_MODES) {
        fprintf(stderr, "usage: bench_modes [N [P >= 2 [REPEAT]]]\n");
        return 2;
    }
    slew_mode *m = malloc((size_t)N * sizeof *m);
    double *xi = malloc((size_t)P * sizeof *xi);
    double *phi = malloc((size_t)P * sizeof *phi);
    if (!m || !xi || !phi)
        return 1;
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    if (slew_modes(&bc, (size_t)N, m) != SLEW_OK)
        return 1;
    for (long k = 0; k < P; k++)
        xi[k] = (double)k / (double)(P - 1);
    double sum = 0.0;
    double t0 = now();
    for (long r = 0; r < R; r++)
        for (long i = 0; i < N; i++) {
            slew_mode_eval_many(&m[i], xi, (size_t)P, phi);
            sum += phi[P / 3];
        }
    double dt = now() - t0;
    double pts = (double)N * (double)P * (double)R;
    printf("eval_many: points=%.0f seconds=%.4f points_per_s=%.0f "
           "checksum=%.12f\n",
           pts, dt, pts / dt, sum);
    sum = 0.0;
    t0 = now();
    for (long r = 0; r < R; r++)
        for (long i = 0; i < N; i++) {
            slew_mode_eval_grid(&m[i], (size_t)P, phi);
            sum += phi[P / 3];
        }
    dt = now() - t0;
    printf("eval_grid: points=%.0f seconds=%.4f points_per_s=%.0f "
           "checksum=%.12f\n",
           pts, dt, pts / dt, sum);
    free(m);
    free(xi);
    free(phi);
    return 0;
}
