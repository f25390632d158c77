/* Speed of the exact solution: the first 100 exact poles in
 * under 1 ms and a 10,000-point exact frequency response in under 2 ms, one
 * core, and the time per point of each output (to set against
 * bench/peers/peer_exact_numpy.py, whose command line for the same grid is
 * printed). Prints the median of repeated runs for the default system and
 * for a strongly damped, heavy-hub one. Usage: bench_exact [REPEATS] */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "slew.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp);
    return t[n / 2];
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 51;
    if (reps < 1 || reps > 100000)
        reps = 51;
    double *t = malloc((size_t)reps * sizeof *t);
    enum { NW = 10000 };
    static double w[NW];
    static double complex H[NW];
    if (!t)
        return 1;
    for (int c = 0; c < 2; c++) {
        slew_system sys;
        slew_system_default(&sys);
        if (c == 1) {
            sys.Kv = 20 * sys.Kp; /* strong velocity feedback */
            sys.hub_inertia = 0.3;
        }
        slew_derived d;
        if (slew_system_derive(&sys, &d) != SLEW_OK)
            return 1;
        slew_pole poles[100];
        size_t counted = 0;
        for (int r = 0; r < reps; r++) {
            double t0 = now();
            slew_status st = slew_exact_poles(&sys, 100, poles, &counted);
            t[r] = now() - t0;
            if (st != SLEW_OK || counted != 100) {
                fprintf(stderr, "bench_exact: poles failed: %s\n",
                        slew_status_str(st));
                return 1;
            }
        }
        double tp = median(t, reps);
        for (int i = 0; i < NW; i++)
            w[i] = 0.01 * pow(poles[99].wn * 2 / 0.01, i / (NW - 1.0));
        for (int r = 0; r < reps; r++) {
            double t0 = now();
            slew_status st = slew_exact_freqresp(&sys, SLEW_OUT_TIP_ANGLE, w,
                                                 NW, H);
            t[r] = now() - t0;
            if (st != SLEW_OK)
                return 1;
        }
        double tf = median(t, reps);
        printf("%s (kL/EI %.3g, j %.3g, b %.3g):\n",
               c ? "damped heavy hub" : "default system", d.ratio,
               d.hub_inertia_nd, d.damping_nd);
        printf("  first 100 exact poles (certified count %zu): %8.3f ms  "
               "(target < 1 ms) %s\n",
               counted, 1e3 * tp, tp < 1e-3 ? "ok" : "SLOW");
        printf("  10000-point exact tip response:             %8.3f ms  "
               "(target < 2 ms) %s\n",
               1e3 * tf, tf < 2e-3 ? "ok" : "SLOW");
        printf("  per point, each output alone:");
        for (int o = 0; o < SLEW_OUT_COUNT; o++) {
            for (int r = 0; r < reps; r++) {
                double t0 = now();
                slew_status st =
                    slew_exact_freqresp(&sys, (slew_output)o, w, NW, H);
                t[r] = now() - t0;
                if (st != SLEW_OK)
                    return 1;
            }
            printf(" %s %.1f ns%s", slew_output_name((slew_output)o),
                   1e9 * median(t, reps) / NW,
                   o + 1 < SLEW_OUT_COUNT ? "," : "\n");
        }
        printf("  peer: python3 bench/peers/peer_exact_numpy.py %.17g %.17g "
               "%.17g %.17g %.17g %d\n",
               d.ratio, d.hub_inertia_nd, d.damping_nd, w[0] * d.tau0,
               w[NW - 1] * d.tau0, NW);
    }
    free(t);
    return 0;
}
