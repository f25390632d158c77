/* Speed of the time simulation: a 22-state model (case 1,
 * 10 modes, default system) must take at least 5e6 steps per second on one
 * core, all six outputs computed at every step. Prints steps/s for the
 * modal and dense forms at a few sizes, best of REPEATS runs.
 * Usage: bench_step [STEPS] [REPEATS] */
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

int main(int argc, char **argv)
{
    long steps = argc > 1 ? atol(argv[1]) : 2000000;
    int reps = argc > 2 ? atoi(argv[2]) : 3;
    if (steps < 1 || steps > 1000000000L)
        steps = 2000000;
    if (reps < 1 || reps > 1000)
        reps = 3;
    enum { CHUNK = 4096 };
    static double y[CHUNK * SLEW_OUT_COUNT], t[CHUNK], u[CHUNK];
    const size_t sizes[] = {4, 10, 40};
    int failed = 0;
    slew_system sys;
    slew_system_default(&sys);
    for (size_t is = 0; is < sizeof sizes / sizeof sizes[0]; is++) {
        slew_model *m = NULL;
        if (slew_model_create(&sys, SLEW_MODEL_CASE1, sizes[is], &m, NULL) !=
            SLEW_OK) {
            fprintf(stderr, "bench_step: model failed\n");
            return 1;
        }
        for (int form = SLEW_SIM_DENSE; form <= SLEW_SIM_MODAL; form++) {
            const slew_profile p = {SLEW_PROFILE_STEP, 1.0, 0.0};
            slew_sim *s = NULL;
            if (slew_sim_create(m, &p, 1e-4, NULL, (slew_sim_form)form, &s) !=
                SLEW_OK) {
                fprintf(stderr, "bench_step: discretization failed\n");
                return 1;
            }
            double best = 1e300;
            for (int r = 0; r < reps; r++) {
                slew_sim_reset(s, NULL);
                double t0 = now();
                for (long done = 0; done < steps;) {
                    long n = steps - done < CHUNK ? steps - done : CHUNK;
                    slew_sim_run(s, (size_t)n, t, u, y, NULL);
                    done += n;
                }
                double dt = now() - t0;
                if (dt < best)
                    best = dt;
            }
            double rate = (double)steps / best;
            int target = m->nstates == 22 && form == SLEW_SIM_MODAL;
            printf("states=%zu form=%s steps=%ld seconds=%.4f steps_per_s=%.0f%s\n",
                   m->nstates, form == SLEW_SIM_MODAL ? "modal" : "dense", steps,
                   best, rate,
                   target ? (rate >= 5e6 ? "  (target 5e6: met)"
                                         : "  (target 5e6: MISSED)")
                          : "");
            if (target && rate < 5e6)
                failed = 1;
            slew_sim_free(&s);
        }
        slew_model_free(&m);
    }
    return failed;
}
