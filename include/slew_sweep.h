/**
 * @file slew_sweep.h
 * @brief Parameter studies: grids, sample tables and Monte Carlo over a
 *        system's keys, computed on threads, deterministic to the bit.
 *
 * A sweep is a list of points, each a copy of a base system with some of
 * its keys (the system file's `section.key` names) replaced. Point p's
 * values depend on p alone (for Monte Carlo: on the seed and p, through a
 * generator seeded per point), so a sweep gives the same rows, bit for
 * bit, whatever the thread count and however it is split into shards.
 *
 *   slew_sweep_create(base, &sw)
 *   slew_sweep_grid(sw, key, from, to, n, log)   one axis of a grid, or
 *   slew_sweep_samples(sw, keys, nkeys, values, npoints), or
 *   slew_sweep_monte_carlo(sw, npoints, seed) + slew_sweep_dist(...)
 *   slew_sweep_columns(sw, what, modes, ...)     what each row holds
 *   slew_sweep_run(sw, first, count, threads, rows)
 *
 * In libslew (with OpenMP for the threads and GSL's generators for Monte
 * Carlo); the CSV/JSON Lines writers are slew_write_sweep_* in libslew_io.
 */
#ifndef SLEW_SWEEP_H
#define SLEW_SWEEP_H

#include <stdio.h>

#include "slew.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/** @name System keys                                                        */
/* ------------------------------------------------------------------------ */

/** The system file's keys that are fields of slew_system, in file order:
 *  "beam.length", "beam.EI", "beam.rho", ..., "sensor.thickness". */
size_t slew_system_key_count(void);

/** Name ("section.key") and unit of key i < slew_system_key_count(). */
const char *slew_system_key_name(size_t i);
const char *slew_system_key_unit(size_t i);

/** Finds a key by "section.key" or by the bare key where that is unique
 *  (case-insensitive): *i receives its index. SLEW_ERR_ARG if unknown,
 *  SLEW_ERR_RANGE if the bare key is ambiguous ("inertia": hub or
 *  payload). */
slew_status slew_system_key_find(const char *name, size_t *i);

/** The value of key i in sys; and setting it. */
double slew_system_key_get(const slew_system *sys, size_t i);
void slew_system_key_set(slew_system *sys, size_t i, double value);

/* ------------------------------------------------------------------------ */
/** @name Sweeps                                                             */
/* ------------------------------------------------------------------------ */

/** Largest number of points, varied keys and columns. */
#define SLEW_SWEEP_MAX_POINTS ((size_t)1 << 40)
#define SLEW_SWEEP_MAX_KEYS 16

/** What a row holds besides the varied keys (bits of `what`). */
typedef enum {
    SLEW_SWEEP_DERIVED = 1 << 0, /**< k, b_v, J, I_b, kL/EI, j, b, tau0 */
    SLEW_SWEEP_POLES = 1 << 1,   /**< the exact first `modes` poles: wn
                                      [rad/s] and zeta of each */
    SLEW_SWEEP_COMPARE = 1 << 2, /**< the worst relative error of the first
                                      `modes` poles of case1, case2, case3
                                      and servo with `modes` basis modes
                                      against the exact ones (absent for a
                                      model that cannot be built) */
    SLEW_SWEEP_METRICS = 1 << 3  /**< the step metrics (slew_time_metrics)
                                      of the default time-response model
                                      with `modes` basis modes for the
                                      sweep's profile (slew_sweep_profile;
                                      default a 1 rad step), in the default
                                      time window (absent where a metric
                                      is) */
} slew_sweep_what;

/** Distributions of Monte Carlo keys. */
typedef enum {
    SLEW_DIST_NORMAL,    /**< mean a, standard deviation b > 0 */
    SLEW_DIST_UNIFORM,   /**< on [a, b), a < b */
    SLEW_DIST_LOGNORMAL  /**< exp of a normal with mean a and standard
                              deviation b > 0 (of the logarithm) */
} slew_dist_kind;

/** A sweep (opaque). */
typedef struct slew_sweep slew_sweep;

/** A sweep of base (checked: slew_system_check), with no points yet. */
slew_status slew_sweep_create(const slew_system *base, slew_sweep **out);
void slew_sweep_free(slew_sweep **sw);

/** Adds a grid axis: key varies over n >= 1 values from `from` to `to`
 *  (evenly, or evenly in the logarithm when log != 0; then both > 0).
 *  The points are the Cartesian product of the axes, the last one added
 *  varying fastest. SLEW_ERR_ARG for a bad range, a key given twice, a
 *  sweep that is already samples or Monte Carlo; SLEW_ERR_RANGE if the
 *  product exceeds SLEW_SWEEP_MAX_POINTS. */
slew_status slew_sweep_grid(slew_sweep *sw, size_t key, double from,
                            double to, size_t n, int log);

/** Points from a table: values[p * nkeys + k] is key keys[k] at point p
 *  (copied). Not combinable with grids or Monte Carlo. */
slew_status slew_sweep_samples(slew_sweep *sw, const size_t *keys,
                               size_t nkeys, const double *values,
                               size_t npoints);

/** Monte Carlo: npoints points; each key given a distribution by
 *  slew_sweep_dist is drawn per point from a generator seeded with (seed,
 *  point). */
slew_status slew_sweep_monte_carlo(slew_sweep *sw, size_t npoints,
                                   unsigned long seed);
slew_status slew_sweep_dist(slew_sweep *sw, size_t key, slew_dist_kind kind,
                            double a, double b);

/** The maneuver of SLEW_SWEEP_METRICS (checked: slew_profile_check; the
 *  duration NAN for the default window's). */
slew_status slew_sweep_profile(slew_sweep *sw, const slew_profile *p);

/** Chooses the computed columns (what: slew_sweep_what bits, nonzero;
 *  modes >= 1 for POLES, COMPARE and METRICS, <= 1000). */
slew_status slew_sweep_columns(slew_sweep *sw, unsigned what, size_t modes);

/** Number of points. */
size_t slew_sweep_points(const slew_sweep *sw);

/** Columns of a row: the varied keys first, then the computed ones;
 *  names ("beam.EI", "wn1", "zeta1", "servo_pole_error", ...) by index. */
size_t slew_sweep_ncols(const slew_sweep *sw);
size_t slew_sweep_nkeys(const slew_sweep *sw);
const char *slew_sweep_col_name(const slew_sweep *sw, size_t col);

/** One computed point. */
typedef struct {
    size_t point;       /**< its index in the sweep */
    slew_status status; /**< SLEW_OK, or why the point has no results */
    char why[160];      /**< one line when status != SLEW_OK */
    double *values;     /**< ncols values, finite where have[c] is 1 */
    unsigned char *have; /**< ncols flags: the keys always, the computed
                              ones when status is SLEW_OK and the quantity
                              exists (a buildable model, a reached metric) */
} slew_sweep_row;

/** Rows for a block of points (allocated by the caller: count rows, each
 *  with room for ncols values). */
slew_status slew_sweep_rows_alloc(const slew_sweep *sw, size_t count,
                                  slew_sweep_row **rows);
void slew_sweep_rows_free(slew_sweep_row **rows, size_t count);

/**
 * Computes points first .. first + count - 1 into rows[0..count-1] on up
 * to `threads` threads (0: OpenMP's default). A point that cannot be
 * computed (an unphysical combination, a model that cannot be built) is a
 * row with its status, not an error of the call.
 */
slew_status slew_sweep_run(const slew_sweep *sw, size_t first, size_t count,
                           int threads, slew_sweep_row *rows);

/** Receives the rows of one block, in point order (slew_sweep_stream):
 *  rows[0..count-1] are points first .. first + count - 1. A status other
 *  than SLEW_OK stops the stream and is returned by it. */
typedef slew_status (*slew_sweep_sink)(void *ctx, const slew_sweep_row *rows,
                                       size_t count, size_t first);

/**
 * Computes points first .. first + count - 1 in blocks of `block` rows and
 * hands each block to sink in order, on up to `threads` threads (0:
 * OpenMP's default). The sink of block k runs on one thread while the
 * others (and then that one) compute block k + 1, so writing the rows does
 * not idle the cores: a serial writer would cap the speed-up on two cores
 * at about 1.8x (formatting a row costs a tenth of computing its poles).
 * The rows are those of slew_sweep_run, bit for bit. Allocates two blocks.
 */
slew_status slew_sweep_stream(const slew_sweep *sw, size_t first, size_t count,
                              int threads, size_t block, slew_sweep_sink sink,
                              void *ctx);

/** The points of shard i of n (1 <= i <= n): a contiguous range
 *  [*first, *first + *count), the n ranges in order covering every point
 *  once. */
void slew_sweep_shard(const slew_sweep *sw, size_t i, size_t n, size_t *first,
                      size_t *count);

/* ------------------------------------------------------------------------ */
/** @name Writers (libslew_io)                                               */
/* ------------------------------------------------------------------------ */

/** Output formats of a sweep. */
typedef enum { SLEW_SWEEP_CSV, SLEW_SWEEP_JSONL } slew_sweep_format;

/** The head of a sweep's output for the points [first, first + count) of
 *  shard i of n (1 of 1 for a whole sweep). CSV: a comment line
 *  "# slew sweep: points=P first=F count=C shard=I/N" and the header row
 *  "point,<columns>,status"; JSON Lines: one object {"sweep": {"points",
 *  "first", "count", "shard": [I, N], "columns": [...]}}. */
slew_status slew_write_sweep_head(FILE *fp, const slew_sweep *sw,
                                  slew_sweep_format fmt, size_t first,
                                  size_t count, size_t shard_i,
                                  size_t shard_n);

/** Rows, one line each: CSV "point,values...,status" (status "ok" or the
 *  reason; the computed fields of a failed point empty); JSON Lines
 *  {"point": p, "status": "...", "<column>": value, ...} (failed points
 *  carry the keys only). */
slew_status slew_write_sweep_rows(FILE *fp, const slew_sweep *sw,
                                  slew_sweep_format fmt,
                                  const slew_sweep_row *rows, size_t count);

/** slew_system_key_find with the message a user wants on failure (one
 *  line into msg): an ambiguous bare key (SLEW_ERR_ARG too) or an unknown
 *  one. */
slew_status slew_system_key_lookup(const char *name, size_t *key, char *msg,
                                   size_t len);

/** Longest spelling of a key slew_system_keys_parse keeps (with the NUL;
 *  the size of slew_fit_param.name). */
#define SLEW_SYSTEM_KEY_SPELLING 40

/** A comma-separated list of keys (each as slew_system_key_lookup; a fit's
 *  --free) into keys[0..*n-1], at most max of them; names (NULL: not
 *  wanted) receives each as the list spells it (cut at
 *  SLEW_SYSTEM_KEY_SPELLING - 1 characters). SLEW_ERR_ARG with one line
 *  in msg: "empty list", "empty item K in 'LIST'", "N keys, at most MAX",
 *  or the message of slew_system_key_lookup; *n is then 0. */
slew_status slew_system_keys_parse(const char *list, size_t max, size_t *keys,
                                   size_t *n,
                                   char (*names)[SLEW_SYSTEM_KEY_SPELLING],
                                   char *msg, size_t len);

/** Points from a CSV table: a header row naming keys (as
 *  slew_system_key_lookup), then one row of numbers per point ('#' lines
 *  and blank lines skipped), through slew_sweep_samples. SLEW_ERR_IO,
 *  SLEW_ERR_PARSE or SLEW_ERR_ARG with "FILE:LINE: problem" in msg. */
slew_status slew_sweep_samples_read(slew_sweep *sw, const char *path,
                                    char *msg, size_t len);

/* The text grammar of `slew sweep`'s options. Numbers are of
 * slew_number_parse's grammar within +-1e308; a failure is SLEW_ERR_ARG
 * with one line in msg naming the option ("--vary Kp=1:2: expected
 * KEY=FROM:TO:N[:log]"), the sweep unchanged. */

/** --vary "KEY=FROM:TO:N[:log]" (KEY as slew_system_key_lookup, N
 *  decimal digits in [1, SLEW_SWEEP_MAX_POINTS]): adds that axis with
 *  slew_sweep_grid. */
slew_status slew_sweep_grid_parse(slew_sweep *sw, const char *spec, char *msg,
                                  size_t len);

/** --dist "KEY=normal(MU,SD)", "KEY=uniform(A,B)" or
 *  "KEY=lognormal(MU,SD)" (no spaces): slew_sweep_dist of a Monte Carlo
 *  sweep. */
slew_status slew_sweep_dist_parse(slew_sweep *sw, const char *spec, char *msg,
                                  size_t len);

/** --compute: a comma-separated list of derived, poles, compare, metrics
 *  into slew_sweep_what bits (*what untouched on failure). */
slew_status slew_sweep_what_parse(const char *list, unsigned *what, char *msg,
                                  size_t len);

/** "csv" or "jsonl"; SLEW_ERR_ARG (no message) for anything else. */
slew_status slew_sweep_format_parse(const char *name, slew_sweep_format *fmt);

/** Joins the CSV outputs of the shards of one sweep (paths in any order)
 *  into out in point order, after checking that every file is one (the
 *  "# slew sweep:" head, one header row for all), that they belong to one
 *  sweep, that no point is missing or repeated and that each holds the
 *  rows its head announces. out NULL: the checks only (nothing is
 *  written unless all pass). */
slew_status slew_sweep_merge(FILE *out, const char *const *paths, size_t n,
                             char *msg, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_SWEEP_H */
