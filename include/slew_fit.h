/**
 * @file slew_fit.h
 * @brief Calibration: a system's keys fitted to a measured frequency
 *        response (on the exact distributed model) or to a measured time
 *        record, by nonlinear least squares, with honest uncertainties.
 *
 *   slew_fit_defaults(&set)                       change what you need
 *   slew_fit_frf(start, keys, nkeys, &data, &set, &res, &detail)   or
 *   slew_fit_time(start, keys, nkeys, &record, &set, &res, &detail)
 *   res->params[k].value, .stderr_, res->correlation, res->unidentifiable
 *   slew_write_fit(fp, res, fmt), slew_fit_update_ini(...)  (libslew_io)
 *   slew_fit_free(&res)
 *
 * Method (docs/physics.md §22). The free keys (the system file's
 * `section.key` names of slew_sweep.h) are mapped to scaled coordinates
 * x: x = log(v) for the keys that must be positive (every key but the
 * velocity gain Kv, the payload offset and the gauge station, which are
 * linear, x = v / scale), so that a step means a relative change and a
 * positive quantity stays positive. GSL's trust-region Levenberg-Marquardt
 * (gsl_multifit_nlinear, More's scaling) minimises sum r_k^2 with a
 * central-difference Jacobian (step 1e-5 in x: truncation ~1e-10, rounding
 * ~1e-10 relative). A trial point outside the keys' bounds (a system
 * slew_system_check refuses) or whose response cannot be computed gets a
 * residual of SLEW_FIT_BARRIER per component: the step is rejected and the
 * trust region shrinks, so the bounds hold.
 *
 * Frequency responses: r = (H(w_k) - H_meas(w_k)) / |H_meas(w_k)| (real
 * and imaginary parts as two residuals): the complex error relative to
 * the measured magnitude, which weighs every point by its own scale (a
 * resonance peak and the floor between peaks count alike) and is the
 * maximum-likelihood form for a measurement error proportional to |H|
 * (an H1 estimate at constant coherence). SLEW_FIT_ABSOLUTE weighs the
 * plain complex difference, divided by max |H_meas|.
 *
 * Coarse global step: when the measured resonance (the largest interior
 * maximum of |H_meas|) is more than SLEW_FIT_PEAK_TOL away from the start
 * model's on the same grid, or the start's residual rms exceeds
 * SLEW_FIT_FAR_RMS, every free key in turn is scanned over
 * [x0 - log 4, x0 + log 4] in 48 steps (linear keys: +-3 scales), the best
 * cost kept (passes repeated while they gain, at most 4), and the solver
 * runs on the lowest quarter of the band (in log w), then half, three
 * quarters and all of it, each stage after a scan: a start 30 % off (a
 * resonance 15 % away, many half-power widths of a lightly damped mode)
 * lands in the right basin. A time fit always scans first.
 *
 * Uncertainty: J = U S V^T (SVD of the Jacobian in x at the solution), the
 * residual variance s^2 = sum r^2 / (m - p), cov(x) = s^2 V S^-2 V^T,
 * stderr(v) = |dv/dx| sqrt(cov_jj) (log keys: v stderr_x). A direction
 * V_i with S_i / S_max below SLEW_FIT_RCOND_MIN, or whose standard error
 * s / S_i exceeds SLEW_FIT_UNIDENTIFIABLE_SE (the data do not fix that
 * combination to within a factor e), is unidentifiable: it is reported as
 * the combination prod v_j^(V_ij) (log keys) and the keys taking part in
 * it get no standard error (have_stderr 0), rather than an arbitrary
 * value. The correlation matrix is that of cov(x) with the singular
 * values floored at 1e-12 S_max (finite; |correlation| near 1 shows a
 * pair that moves together).
 *
 * No non-finite number leaves these calls: a fit that would produce one
 * fails with SLEW_ERR_RANGE.
 *
 * GSL's default error handler aborts; the fit switches it off for the
 * duration of a call and restores it after (GSL's handler is process
 * wide: do not change it from another thread meanwhile).
 */
#ifndef SLEW_FIT_H
#define SLEW_FIT_H

#include <complex.h>
#include <stdio.h>

#include "slew.h"
#include "slew_analysis.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most free keys of one fit. */
#define SLEW_FIT_MAX_FREE 8
/** Fewest and most data points (frequencies or samples). */
#define SLEW_FIT_MIN_POINTS 2
#define SLEW_FIT_MAX_POINTS ((size_t)200000)
/** Relative distance of the first resonances that triggers the coarse
 *  global step. */
#define SLEW_FIT_PEAK_TOL 0.02
/** Or when the start's residual rms (relative weighting) is above this:
 *  the start is far from the data somewhere. */
#define SLEW_FIT_FAR_RMS 0.1
/** Residual component of a trial point outside the bounds. */
#define SLEW_FIT_BARRIER 1e6
/** Singular value ratio below which a direction is numerically null. */
#define SLEW_FIT_RCOND_MIN 1e-7
/** Standard error (in x: relative for log keys) above which a direction
 *  is not determined by the data. */
#define SLEW_FIT_UNIDENTIFIABLE_SE 1.0

/** Residual weighting of a frequency-response fit. */
typedef enum {
    SLEW_FIT_RELATIVE, /**< (H - H_meas) / |H_meas| (default) */
    SLEW_FIT_ABSOLUTE  /**< (H - H_meas) / max |H_meas| */
} slew_fit_weighting;

/** How to fit. Get the defaults from slew_fit_defaults(). */
typedef struct {
    slew_output output;           /**< the measured output (default
                                       SLEW_OUT_HUB_ANGLE) */
    slew_fit_weighting weighting; /**< SLEW_FIT_RELATIVE */
    size_t max_iter;              /**< 200 iterations of the solver */
    double xtol;                  /**< 1e-10: converged when a step changes
                                       every x by less than xtol (1 + |x|) */
    double gtol;                  /**< 1e-12: or the scaled gradient is this
                                       small */
    int global_step;              /**< 1: the coarse step when the first
                                       resonance is off (see above) */
    size_t modes;                 /**< 24: basis modes of the servo model
                                       of the time fits the exact response
                                       refuses (see slew_fit_time) */
} slew_fit_settings;

void slew_fit_defaults(slew_fit_settings *s);

/** A measured frequency response: n points, w ascending, > 0 [rad/s], H
 *  per unit theta_ref (finite). The arrays are the caller's. */
typedef struct {
    size_t n;
    const double *w;
    const double complex *H;
} slew_fit_frf_data;

/** A measured time record of the settings' output for the reference
 *  profile: n samples at uniform times t_k = t_0 + k dt, t_0 >= 0 a
 *  multiple of dt (to 1e-9 dt), the profile starting at t = 0. */
typedef struct {
    size_t n;
    const double *t;
    const double *y;
    slew_profile profile;
} slew_fit_time_data;

/** One free key's result. */
typedef struct {
    size_t key;         /**< index of slew_system_key_name */
    char name[40];      /**< the name the writers print: the bare key
                             of [beam], [motor], [gear] and [servo]
                             ("EI", "Kp"), else section.key
                             ("hub.inertia", "payload.mass"); a program
                             may overwrite it with the user's spelling */
    int log_scaled;     /**< 1: x = log(v) */
    double start;       /**< the start file's value */
    double value;       /**< fitted */
    int have_stderr;    /**< 0: unidentifiable (stderr_ is 0) */
    double stderr_;     /**< standard error of value */
} slew_fit_param;

/** An unidentifiable combination: the direction dir[0..nfree-1] (unit
 *  length, in x) along which the data do not fix the keys. */
typedef struct {
    double dir[SLEW_FIT_MAX_FREE];
    double rcond;       /**< its singular value over the largest */
    double se;          /**< s / S_i: its standard error in x (may be
                             huge; finite) */
} slew_fit_combination;

/** What a fit found (owned; slew_fit_free). */
typedef struct slew_fit {
    int time_domain;        /**< 0: frequency response, 1: time record */
    slew_output output;
    size_t nfree;
    slew_fit_param params[SLEW_FIT_MAX_FREE];
    double correlation[SLEW_FIT_MAX_FREE * SLEW_FIT_MAX_FREE]; /**< row-
                                 major nfree x nfree */
    double residual_rms;    /**< sqrt(sum r^2 / m) at the solution, in the
                                 residual's units (relative for the
                                 default weighting) */
    double start_rms;       /**< the same at the start */
    size_t points;          /**< m residual components */
    size_t iterations;      /**< of the local solver */
    int converged;          /**< 1: a convergence test passed */
    int global_step;        /**< 1: the coarse step ran */
    double rcond;           /**< S_min / S_max of the Jacobian in x */
    size_t nunidentifiable;
    slew_fit_combination unidentifiable[SLEW_FIT_MAX_FREE];
    size_t exact_poles;     /**< time fits: pole entries of the exact
                                 model (fixed at the start's count); 0:
                                 the servo model at modes modes, where
                                 the exact one refuses the system */
    slew_system start;      /**< the start system */
    slew_system fitted;     /**< with the fitted values */
} slew_fit;

/**
 * Fits keys[0..nkeys-1] (1..SLEW_FIT_MAX_FREE, distinct) of start to the
 * measured response data of the exact distributed closed loop
 * (slew_exact_freqresp of s->output). SLEW_ERR_ARG with detail for a bad
 * argument: a key the exact model does not have (beam.modal_damping), a
 * log-scaled key whose start value is 0 ("a positive start value"), data
 * not ascending, not finite, or no more residuals (2 per frequency) than
 * keys; the failures of the start system's response passed on. A fit that stops on
 * the iteration limit is a result with converged 0, not an error.
 */
slew_status slew_fit_frf(const slew_system *start, const size_t *keys,
                         size_t nkeys, const slew_fit_frf_data *data,
                         const slew_fit_settings *s, slew_fit **out,
                         slew_detail *detail);

/**
 * The same for a time record, the residual (y(t_k) - y_meas(t_k)) /
 * rms(y_meas). The model is the exact distributed closed loop (the poles
 * and residues of slew_step's "exact", docs/physics.md §20), its pole
 * count chosen at the start system by SLEW_EXACT_TIME_TOL and kept fixed
 * (a smooth residual). The truncated servo model at s->modes modes
 * (simulated exactly by slew_sim_*) takes its place where the exact
 * response refuses the start: Kp = 0, a tail it cannot bound (estimated
 * 0), or beam.modal_damping set or fitted (the exact model has none);
 * result->exact_poles says which ran.
 */
slew_status slew_fit_time(const slew_system *start, const size_t *keys,
                          size_t nkeys, const slew_fit_time_data *data,
                          const slew_fit_settings *s, slew_fit **out,
                          slew_detail *detail);

void slew_fit_free(slew_fit **f);

/** The exact response of output out for sys on the grid w[0..n-1]
 *  (slew_exact_freqresp with a detail): what the plot of a fit draws. */
slew_status slew_fit_model_frf(const slew_system *sys, slew_output out,
                               const double *w, size_t n, double complex *H,
                               slew_detail *detail);

/** The time fit's model for sys (chosen as slew_fit_time chooses it at
 *  its start; s NULL: the defaults): output out at the record's times
 *  into y[0..n-1]. */
slew_status slew_fit_model_time(const slew_system *sys, slew_output out,
                                const slew_fit_time_data *data,
                                const slew_fit_settings *s, double *y,
                                slew_detail *detail);

/** What a plot of a fit draws beside its measurement: the model's
 *  response at the start and at the fitted values on the measurement's
 *  grid (owned; slew_fit_curves_free). */
typedef struct {
    size_t n;
    double complex *H_start, *H_fitted; /**< a frequency fit's (else NULL) */
    double *y_start, *y_fitted;         /**< a time fit's (else NULL) */
} slew_fit_curves;

/** The curves of fit f (output f->output of f->start and f->fitted): for
 *  a frequency fit on frf's frequencies (slew_fit_model_frf; rec unused),
 *  for a time fit at rec's times (slew_fit_model_time with s; frf unused):
 *  the data the fit was made from. A response that cannot be computed
 *  fails with its detail, *out NULL. */
slew_status slew_fit_curves_compute(const slew_fit *f,
                                    const slew_fit_frf_data *frf,
                                    const slew_fit_time_data *rec,
                                    const slew_fit_settings *s,
                                    slew_fit_curves **out, slew_detail *detail);
void slew_fit_curves_free(slew_fit_curves **c);

/* ------------------------------------------------------------------------ */
/** @name Files (libslew_io)                                                 */
/* ------------------------------------------------------------------------ */

/** A measured response read from a file (owned; slew_fit_data_free). */
typedef struct {
    size_t n;
    double *x;         /**< w [rad/s] or t [s] */
    double complex *H; /**< frequency responses */
    double *y;         /**< time records */
    char signal[32];   /**< a time record's second column name */
} slew_fit_file;

/**
 * Reads a measured frequency response: CSV with a header `w,re,im` (rad/s,
 * complex response per unit theta_ref) or `f_hz,mag_db,phase_deg`, then
 * one row per frequency, strictly ascending; `#` lines and blank lines
 * are skipped. Any problem (no or another header, a cell that is not a
 * number of slew_number_parse's grammar, a wrong cell count, a frequency
 * not > 0, unsorted or repeated frequencies, fewer than two rows) is
 * SLEW_ERR_PARSE (SLEW_ERR_IO for a file that cannot be read) with one
 * line "FILE:LINE: column C (NAME): problem" in msg.
 */
slew_status slew_fit_read_frf(const char *path, slew_fit_file **out,
                              char *msg, size_t len);

/** The same for a time record: header `t,<signal>` (any signal name,
 *  kept in signal), times >= 0 strictly ascending. */
slew_status slew_fit_read_time(const char *path, slew_fit_file **out,
                               char *msg, size_t len);

void slew_fit_file_free(slew_fit_file **f);

/** Table (one row per key: start, fitted, stderr, relative stderr; the
 *  correlation matrix; the unidentifiable combinations) or JSON
 *  {"params": {NAME: value}, "stderr": {NAME: value or null}, "correlation":
 *  [[..]], "residual_rms", "iterations", "converged", "start": {NAME:
 *  value}, "unidentifiable": [{"combination": {NAME: exponent}, "rcond",
 *  "stderr"}], "global_step", "rcond", "points", "output"}. */
slew_status slew_write_fit(FILE *fp, const slew_fit *f, slew_format fmt);

/**
 * Writes the system file `path` with the fitted values of f replaced in
 * place to fp: every line, comment and blank kept as it is except the
 * value of each fitted key (its own inline comment kept); a fitted key
 * absent from the file is added at the end of its section, or the section
 * appended. SLEW_ERR_IO / SLEW_ERR_PARSE with one line in msg. A key
 * given as E and I (or density and area) in the file cannot be replaced
 * by EI alone: SLEW_ERR_ARG.
 */
slew_status slew_fit_update_ini(FILE *fp, const char *path, const slew_fit *f,
                                char *msg, size_t len);

/** gnuplot commands: magnitude [dB] and phase [deg] against frequency of
 *  the measured response and of the exact model at the start and at the
 *  fitted values (H arrays of n points on w), in the current terminal (the
 *  conventions of slew_plot_freqresp). */
slew_status slew_plot_fit(FILE *gp, const slew_fit *f, const double *w,
                          size_t n, const double complex *measured,
                          const double complex *start,
                          const double complex *fitted);

/** The same for a time record: the measured samples and the model's at
 *  the start and fitted values against t [s], one panel. */
slew_status slew_plot_fit_time(FILE *gp, const slew_fit *f, const double *t,
                               size_t n, const double *measured,
                               const double *start, const double *fitted);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_FIT_H */
