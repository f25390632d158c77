/* The limits of the slew commands, in one place (the README's "Limits and
 * choices" lists them). Each bounds the TOTAL work or output of one command
 * (not of one model), so that no argument makes a command run for minutes
 * or write gigabytes; a command over a limit refuses with one line naming
 * the limit and how to stay under it, before any work. */
#ifndef SLEW_WORK_LIMITS_H
#define SLEW_WORK_LIMITS_H

#include <stddef.h>

#include "slew_io.h"

/* Dense linear algebra of the model commands (bode, compare), in the
 * states^3 units of the analysis layer's cost estimates
 * (slew_analysis_*_cost). 1e10 units take about 0.7 s on one core of the
 * reference machine, so the limit is about 7 s. */
#define CLI_MAX_WORK 1e11

/* Points of all the curves of one plot together (slew_io.h): a uniform
 * grid with more is thinned (modes); a grid that must not be thinned is
 * refused (bode, whose points cluster at the resonances). */
#define CLI_PLOT_MAX_POINTS SLEW_PLOT_MAX_POINTS

/* slew eigen, modes, slope */
#define EIGEN_MAX_MODES ((size_t)100000)
#define MODES_MAX_MODES ((size_t)10000)
#define MODES_MAX_POINTS ((size_t)1000000)
#define MODES_MAX_VALUES ((size_t)10000000) /* modes x points */
#define SLOPE_MAX_POINTS ((size_t)100000)

/* slew sweep: points of one run (one shard). A sweep is meant to run long
 * (1e6 points of five exact poles take about 40 s on two cores), so this
 * bounds it at about a day of a 2-core machine; a bigger study is spread
 * with --shard. */
#define SWEEP_MAX_POINTS ((size_t)1000000000)

/* slew bode: frequencies of --points or --at, models of --model. */
#define BODE_MAX_POINTS ((size_t)1000000)
/* The points bode adds around the resonances of the band (about 13 for
 * each exact pole and hub zero): 1e5, about 7700 resonances. A wider band
 * is refused: nobody asked for those points, and --at can give more. */
#define BODE_MAX_CLUSTER_POINTS ((size_t)100000)
#define BODE_MAX_MODELS 8

/* slew compare: models of --model, mode counts of --modes A..B, --map
 * points. */
#define COMPARE_MAX_MODELS 8
#define COMPARE_MAX_COUNTS 65
#define COMPARE_MAX_POINTS ((size_t)2000)

/* slew step: models, basis modes, and samples of all models together
 * (models x samples: 1e7 rows are about 1 GB of CSV). */
#define STEP_MAX_MODELS 8
#define STEP_MAX_MODES ((size_t)200)
#define STEP_MAX_SAMPLES 1e7

/* slew bench eigen: --ratios x --modes roots (about 15 s at 1.5e7/s). */
#define BENCH_MAX_RATIOS ((size_t)1000000)
#define BENCH_MAX_MODES ((size_t)100000)
#define BENCH_MAX_ROOTS 2e8

/* slew bench step: --steps x states (about 20 s at 6e8 state-steps/s). */
#define BENCH_STEP_MAX_MODES ((size_t)200)
#define BENCH_STEP_MAX_STEPS ((size_t)1000000000)
#define BENCH_STEP_MAX_WORK 1e10

#endif
