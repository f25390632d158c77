/**
 * @file slew_bench.h
 * @brief The speed benchmarks of libslew (`slew bench eigen|step|locus|sim`):
 *        each workload, its timing and a checksum, and the one-line writer.
 *
 *   spec (slew_bench_<what>_defaults, then change what you need)
 *     -> run:   slew_bench_<what>(&spec, progress, ctx, &result, &detail)
 *     -> write: slew_write_bench(FILE *, &result, format)
 *
 * A workload is timed in-process on one core (the program's start is not
 * counted): the wall clock (CLOCK_MONOTONIC) and the process's CPU time
 * (CLOCK_PROCESS_CPUTIME_ID; above the wall time when OpenBLAS runs
 * threads). The checksum depends on every result of the work, so that the
 * compiler cannot drop it, and lets a peer program show it did the same
 * work. Timings are never checked by the tests; counts and checksums are.
 *
 * Runs return SLEW_ERR_ARG for a bad spec (detail names the field) and
 * pass on the status of a failed computation, with detail saying where
 * ("kL/EI = 0.001: ..."); the result is then zeroed. progress (may be NULL)
 * is called with the fraction done, 0 <= fraction <= 1, by the long
 * workloads only (eigen above 1.5e7 roots, step after 0.25 s), at most
 * about 100 times a pass, and with 1 at the end when it was called at all.
 * The work totals that keep a run short are the caller's policy (the
 * `slew` program's are in cli/work_limits.h).
 */
#ifndef SLEW_BENCH_H
#define SLEW_BENCH_H

#include <stdio.h>

#include "slew.h"
#include "slew_analysis.h"
#include "slew_nlsim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SLEW_BENCH_EIGEN, /**< spring-hub roots for a range of compliances */
    SLEW_BENCH_STEP,  /**< stepping a case-1 model */
    SLEW_BENCH_LOCUS, /**< the exact root locus in Kp */
    SLEW_BENCH_SIM,   /**< the nonlinear simulation with friction */
    SLEW_BENCH_KIND_COUNT
} slew_bench_kind;

/** The timings, counts and checksum of one benchmark run. */
typedef struct {
    slew_bench_kind kind;
    size_t size;    /**< eigen: ratios; step: steps; locus: points asked;
                         sim: basis modes */
    size_t modes;   /**< eigen: roots per ratio; step: flexible modes;
                         locus: exact poles; sim: basis modes */
    size_t count;   /**< the work timed: eigen roots (ratios x modes), step
                         time steps, locus values (points plus those the
                         refinement inserts), sim CVODE steps */
    size_t passes;  /**< passes averaged into seconds (1 for step, sim) */
    double seconds; /**< wall time of one pass: eigen and locus the mean
                         of the passes after the first (repeated for at
                         least 0.2 s; eigen: a first pass of 0.2 s or more
                         is timed as it is), step and sim the one run */
    double cpu_seconds;  /**< process CPU time of the same */
    double cold_seconds; /**< wall time of the first pass (caches cold) */
    double checksum; /**< eigen: the sum of all roots of a pass; step: the
                          hub angle at every 4096th step and the last,
                          summed; locus: the sum of re + im of every pole;
                          sim: the sum of the hub angle's samples */
    slew_nlsim_stats sim; /**< sim only: what the integration did */
} slew_bench_result;

/** Progress of a run (see the file's notes). */
typedef void (*slew_bench_progress)(double fraction, void *ctx);

/** The first `modes` spring-hub roots (slew_eigen_roots, j = 0) for
 *  `ratios` compliances kL/EI = 10^(-3 + 6 i/(ratios-1)), i = 0..ratios-1
 *  (one ratio: 1e-3): the same work as the scipy brentq peer, with the
 *  same checksum. A first pass warms caches and branch predictors. */
typedef struct {
    size_t ratios; /**< >= 1 (default 1000) */
    size_t modes;  /**< >= 1 (default 1000) */
} slew_bench_eigen_spec;
void slew_bench_eigen_defaults(slew_bench_eigen_spec *spec);
slew_status slew_bench_eigen(const slew_bench_eigen_spec *spec,
                             slew_bench_progress progress, void *ctx,
                             slew_bench_result *out, slew_detail *detail);

/** A case-1 model of the default system with `modes` flexible modes
 *  (2 modes + 2 states), a unit step, dt = 1e-4 s, stepped `steps` times
 *  computing all outputs at every step into a buffer, as lsim does. */
typedef struct {
    size_t modes;      /**< 1..SLEW_MAX_MODES (default 10) */
    size_t steps;      /**< >= 1 (default 2000000) */
    slew_sim_form form; /**< default SLEW_SIM_AUTO */
} slew_bench_step_spec;
void slew_bench_step_defaults(slew_bench_step_spec *spec);
slew_status slew_bench_step(const slew_bench_step_spec *spec,
                            slew_bench_progress progress, void *ctx,
                            slew_bench_result *out, slew_detail *detail);

/** slew_analysis_locus of the default system in Kp from `from` to `to`,
 *  the exact first `modes` poles at `points` values (issue 12's target: 200
 *  points of 6 poles in under 50 ms), repeated for at least 0.2 s (at most
 *  1000 passes after the first). */
typedef struct {
    size_t points;   /**< 1..2000 (default 200) */
    size_t modes;    /**< 1..100 (default 6) */
    double from, to; /**< [V/rad], 0 <= from < to (default 0.5, 5) */
} slew_bench_locus_spec;
void slew_bench_locus_defaults(slew_bench_locus_spec *spec);
slew_status slew_bench_locus(const slew_bench_locus_spec *spec,
                             slew_bench_progress progress, void *ctx,
                             slew_bench_result *out, slew_detail *detail);

/** slew_analysis_nlsim of the default system with hub friction (T_s =
 *  0.05 N m, T_c = 0.03 N m) and a 20 V amplifier, a servo model of
 *  `modes` modes, a 1 rad cycloidal slew in 1 s sampled every 10 ms to
 *  t = 10 s (the hub sticks and slips as it comes to rest). */
typedef struct {
    size_t modes; /**< basis modes 1..100 (default 10) */
    double rtol;  /**< CVODE's relative tolerance (default 0: that of
                       slew_nlsim_spec_default) */
    slew_nlsim_integrator integrator; /**< default SLEW_NLSIM_AUTO */
} slew_bench_sim_spec;
void slew_bench_sim_defaults(slew_bench_sim_spec *spec);
slew_status slew_bench_sim(const slew_bench_sim_spec *spec,
                           slew_bench_progress progress, void *ctx,
                           slew_bench_result *out, slew_detail *detail);

/**
 * One line of `slew bench`, by kind (R/s rates are count / seconds, 0 for
 * a zero time):
 *   eigen  roots=N seconds=T roots_per_s=R checksum=C (C to 12 decimals)
 *   step   steps=S seconds=T steps_per_s=R
 *   locus  points=P values=V poles=N cold=T0 seconds=T
 *   sim    path=exact|cvode seconds=T cpu_seconds=C steps=S steps_per_s=R
 *          events=E events_per_s=Q rhs=F exact_steps=X handoffs=H maps=M
 * CSV: a header of the same names and one row of the same numbers; JSON:
 * one object of them (17 digits; counts as integers). In libslew_io.
 */
slew_status slew_write_bench(FILE *fp, const slew_bench_result *r,
                             slew_format fmt);

#ifdef __cplusplus
}
#endif

#endif
