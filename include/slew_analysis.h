/**
 * @file slew_analysis.h
 * @brief The analysis layer of libslew: every number a subcommand or the
 *        report prints, computed once, and one writer per result.
 *
 * This header is the manual of the layer above slew.h. The pattern is the
 * same for every answer:
 *
 *   settings (slew_analysis_defaults, then change what you need)
 *     -> compute: slew_analysis_<what>(system, model choice, settings, &res)
 *     -> write:   slew_write_<what>(FILE *, res, format [, options])
 *     -> free:    slew_<what>_free(&res)
 *
 * so that a program printing poles, frequency responses, comparisons or
 * time series shows the same numbers as any other that asks the same
 * question: each number (threshold, band, grid, time step, error measure)
 * has exactly one definition, here or in the settings.
 *
 * Libraries: the computes (slew_analysis_*, the settings, the grid) are in
 * libslew with the rest of the numerics; the writers (slew_write_*,
 * slew_verdict_text) are in libslew_io, which adds jansson for JSON.
 *
 * Conventions (those of slew.h, plus):
 *  - Computes return a ::slew_status; on failure *out is NULL and, when the
 *    caller passes a ::slew_detail, its `text` says in one line what was
 *    wrong (which model, which frequency, which bound), without the
 *    "slew: " prefix a program adds. No global state; nothing printed.
 *  - Results are owned by the caller and released with their `_free(&res)`,
 *    which nulls the pointer (NULL is fine).
 *  - Verdicts are enums plus the numbers behind them; the English sentences
 *    live in the writers (src/io/write_*.c).
 *  - Writers take a caller's FILE * (they neither open, rename nor close
 *    it) and return SLEW_ERR_IO on a write error, SLEW_ERR_RANGE when a
 *    JSON number would be non-finite. CSV and JSON reals have 17
 *    significant digits (they round-trip to the doubles); tables round for
 *    reading. The output of each writer is byte for byte what the `slew`
 *    subcommand of the same name printed before it was ported onto this
 *    layer (tests/ref/analysis/ holds the captures).
 *  - Settings are checked (slew_analysis_check) by every compute that
 *    takes them: SLEW_ERR_ARG and the field in detail.
 */
#ifndef SLEW_ANALYSIS_H
#define SLEW_ANALYSIS_H

#include <stdio.h>

#include "slew.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/** @name Settings                                                           */
/* ------------------------------------------------------------------------ */

/**
 * Every tunable number of the analyses. Get the defaults from
 * slew_analysis_defaults() and change fields; never zero-initialize.
 */
typedef struct {
    /* Verdicts */
    double verdict_tol;  /**< 0.01: a relative pole error, a static hub
                              error and the compare map's "within" below
                              this count as right (the "1 %") */
    double response_tol; /**< 0.1: relative H-infinity response error below
                              which a model's responses are trustworthy */
    double static_probe; /**< 1e-9: the static hub error |H_model - H_exact|
                              is taken at w = static_probe * w_1 (w_1 the
                              first exact pole), i.e. at w -> 0 without
                              meeting the open loops' rigid pole */

    /* Frequency grids (slew_freq_grid) */
    double band_lo;       /**< 0.05: default band of a frequency response
                               starts at band_lo * w_1 */
    double band_hi;       /**< 2: and ends at band_hi * w_{N+1}, N the basis
                               modes (the first unresolved exact pole) */
    size_t freq_points;   /**< 400: log-spaced points of a frequency response
                               (plus the clusters of slew_freq_grid) */
    double compare_lo;    /**< 1e-3: the compare band starts at
                               compare_lo * w_1 */
    size_t compare_points; /**< 300: log-spaced points of the compare band */

    /* The compare map (slew_analysis_map) */
    double map_from, map_to; /**< 1e-3, 1e4: the kL/EI range */
    size_t map_points;       /**< 57: log-spaced kL/EI values */

    /* Time windows (slew_analysis_time_window) */
    double maneuver_periods; /**< 2: default maneuver duration, in periods
                                  of the slowest oscillating pole */
    double tail_periods;     /**< 3: shown after a maneuver with a
                                  duration, in the same periods */
    double rest_periods;     /**< 5: the window of a step or free response,
                                  in the same periods */
    double settle_tol;       /**< 0.02: the window also lasts until the
                                  slowest decaying pole has fallen to this
                                  fraction, exp(-sigma t) = settle_tol */
    double settle_max_periods; /**< 500: but never longer than this many
                                    slowest periods (the default system,
                                    zeta = 0.0018, needs 350; a beam mode
                                    at zeta = 1e-5 would need 60000) */
    size_t period_samples;   /**< 20: samples per period of the fastest
                                  pole for the default dt */
    size_t maneuver_samples; /**< 400: and at least this many per maneuver */
    size_t default_samples;  /**< 200000: the default dt is coarsened so
                                  that a window has at most this many */
    size_t max_samples;      /**< 10000000: more samples per model are
                                  refused (SLEW_ERR_RANGE) */
    slew_model_kind step_model; /**< SLEW_MODEL_SERVO: the model a time
                                     response uses when none is chosen (the
                                     most accurate one) */

    /* Step metrics (slew_time_metrics_compute) */
    double rise_from;    /**< 0.1: the rise time runs from this fraction of
                              the commanded angle ... */
    double rise_to;      /**< 0.9: ... to this one */
    double settle_band;  /**< 0.02: settled once the hub angle stays within
                              this fraction of the commanded angle */

    /* Progress (NULL: none) */
    void (*progress)(double fraction, void *ctx); /**< NULL: called by the
                                  long computes (time responses and
                                  frequency responses after each model, the
                                  map after each kL/EI) with the fraction
                                  done, 0 < fraction <= 1; it must not call
                                  back into the library */
    void *progress_ctx;        /**< passed to progress */
} slew_analysis_settings;

/** progress(fraction, ctx) of the settings s when there is one. */
void slew_analysis_report_progress(const slew_analysis_settings *s,
                                   double fraction);

/** The defaults above into *s. */
void slew_analysis_defaults(slew_analysis_settings *s);

/** Why a call failed, in one line (empty on success). */
typedef struct {
    char text[256];
} slew_detail;

/** SLEW_OK when every field is finite and in range (tolerances in (0, 1),
 *  counts >= 2, bands ordered); SLEW_ERR_ARG otherwise, naming the field in
 *  detail. */
slew_status slew_analysis_check(const slew_analysis_settings *s,
                                slew_detail *detail);

/* ------------------------------------------------------------------------ */
/** @name Model choice                                                       */
/* ------------------------------------------------------------------------ */

/** A truncated model (kind, AUTO resolved at compute time) or the exact
 *  distributed closed loop. */
typedef struct {
    int exact;            /**< 1: the exact solution (kind ignored) */
    slew_model_kind kind; /**< the truncated model when exact == 0 */
} slew_model_choice;

/** Parses "exact" or a slew_model_name(); SLEW_ERR_ARG if neither. */
slew_status slew_model_choice_parse(const char *name, slew_model_choice *c);

/**
 * slew_model_create with a detail that says why a model cannot be built:
 * "M is singular or badly conditioned (condition number 3.2e+13); use
 * case3 or servo", "kL/EI = 1e+13 is above 1e+12, where ...", or the
 * status text. The detail starts with nothing (the caller prefixes its
 * command name and ": ").
 */
slew_status slew_analysis_model(const slew_system *sys, slew_model_kind kind,
                                size_t modes, slew_model **out,
                                slew_detail *detail);

/* ------------------------------------------------------------------------ */
/** @name Output formats                                                     */
/* ------------------------------------------------------------------------ */

typedef enum {
    SLEW_FORMAT_TABLE, /**< aligned text for a terminal */
    SLEW_FORMAT_CSV,   /**< one header line, %.17g numbers */
    SLEW_FORMAT_JSON   /**< one object, 1-space indent, 17 digits */
} slew_format;

/* ------------------------------------------------------------------------ */
/** @name Systems: what `slew info` echoes, and unit slips                   */
/* ------------------------------------------------------------------------ */

/** Above this per-length density [kg/m] rho is taken for a material
 *  density in kg/m^3 (steel 7850, aluminium 2700, wood 500): 100 kg/m is
 *  a solid steel bar 11 cm square, no flexible slewing beam. */
#define SLEW_PLAUSIBLE_RHO_MAX 100.0
/** Above this length [m] L is taken for millimetres (a 0.42 m beam as
 *  420): the longest slewed booms of space structures are tens of
 *  metres. */
#define SLEW_PLAUSIBLE_LENGTH_MAX 100.0
/** Largest specific modulus E/rho_v [m^2/s^2] of a structural material
 *  (beryllium 1.6e8; CFRP about 1.2e8; steel and aluminium 2.6e7). */
#define SLEW_PLAUSIBLE_SPECIFIC_MODULUS_MAX 1.6e8
/** A beam whose EI and rho need a solid rectangular strip thinner than
 *  this [m] even of the stiffest material has E in GPa rather than Pa
 *  (EI 1e9 too small; the default beam needs 1.2 mm, a 0.1 mm steel shim
 *  40 um). */
#define SLEW_PLAUSIBLE_THICKNESS_MIN 1e-5

/** The unit slips slew_system_plausibility finds (bit flags). */
typedef enum {
    SLEW_IMPLAUSIBLE_RHO = 1,    /**< rho > SLEW_PLAUSIBLE_RHO_MAX: a
                                      volumetric density? */
    SLEW_IMPLAUSIBLE_EI = 2,     /**< thinnest_strip <
                                      SLEW_PLAUSIBLE_THICKNESS_MIN: E in
                                      GPa? (not raised with
                                      SLEW_IMPLAUSIBLE_RHO, which explains
                                      a thin strip by itself) */
    SLEW_IMPLAUSIBLE_LENGTH = 4  /**< L > SLEW_PLAUSIBLE_LENGTH_MAX: mm? */
} slew_implausible;

/** A system's physical summary and the unit slips it suggests. */
typedef struct {
    double beam_mass;         /**< rho L [kg] */
    double rotating_inertia;  /**< I_b + J about the slewing axis [kg m^2]
                                   (beam, motor through the gear, hub) */
    double f1_clamped;        /**< first clamped-free frequency of the beam
                                   alone, beta_1^2 / (2 pi tau0) [Hz],
                                   beta_1 = 1.8751... (1 + cos b cosh b =
                                   0): the scale of every flexible mode */
    double thinnest_strip;    /**< sqrt(12 EI / rho) /
                                   sqrt(SLEW_PLAUSIBLE_SPECIFIC_MODULUS_MAX)
                                   [m]: the thickness of a solid strip of
                                   the stiffest material with this EI and
                                   rho (any other section or material is
                                   thicker) */
    unsigned flags;           /**< slew_implausible bits; 0 if plausible */
} slew_plausibility;

/** The summary of a valid system (slew_system_check) and its plausibility
 *  flags. The flags are advice: such a system is still computed. */
slew_status slew_system_plausibility(const slew_system *sys,
                                     slew_plausibility *out);

/**
 * What `slew info` prints (libslew_io), from sys, its slew_system_derive
 * d and its slew_system_plausibility pl: the inputs (length, EI, rho, Kt,
 * Kb, Ra, Im, cv, gear_ratio, hub_inertia, Kp, Kv, then the rig's
 * payload_mass ... encoder_counts), the derived quantities (k, b_v, J,
 * I_b, ratio, hub_inertia_nd, damping_nd, tau0, beam_mass,
 * rotating_inertia, f1_clamped, then I_payload) and the paper's case.
 *  - table: "System: NAME" (name NULL: "(embedded default)"), a parameter
 *    table and a derived table (key, meaning, value %.6g, unit), the
 *    rig's rows only where not 0, a note when the system is nonlinear,
 *    the case with its kL/EI region;
 *  - CSV: quantity,value,unit rows (%.17g; the rig's where not 0), the
 *    last "case,N,-";
 *  - JSON: {the derived quantities, "case", "warnings": the fields at
 *    fault ("rho", "EI", "length"), "I_payload", "system": {every input}}.
 * SLEW_ERR_RANGE for a non-finite number in JSON, SLEW_ERR_IO on a write
 * error.
 */
slew_status slew_write_info(FILE *fp, const char *name,
                            const slew_system *sys, const slew_derived *d,
                            const slew_plausibility *pl, slew_format fmt);

/** One line per unit slip pl flags, each starting with prefix (a
 *  program's "slew: warning: "; NULL for none): the value, what it
 *  implies ("makes the 0.42 m beam weigh 3297 kg") and the likely slip
 *  ("a density in kg/m^3?"). Nothing when pl->flags is 0. */
slew_status slew_write_info_warnings(FILE *fp, const char *prefix,
                                     const slew_system *sys,
                                     const slew_plausibility *pl);

/* ------------------------------------------------------------------------ */
/** @name Models                                                             */
/* ------------------------------------------------------------------------ */

/** The matrices of a model (built with slew_analysis_model): table (each
 *  matrix with its row and column names), CSV (matrix,row,col,value) or
 *  JSON {model, modes, ndof, input, rcond_M, M, Dmp, K, F, A, B, C, D (rows
 *  of each matrix), outputs, states}. MAT files: slew_model_write_mat.
 *
 *  Exported names (the same in every format, MAT included):
 *  - state space x' = A x + B u, y = C x + D u, as MATLAB/Octave
 *    (ss(S.A, S.B, S.C, S.D)), python-control and scipy.signal name it:
 *    A, B, C, D are the fields A, Bu, C, Du of slew_model;
 *  - second-order form M q'' + Dmp q' + K q = F u: M, Dmp (damping), K,
 *    F (input vector) are the fields M, D, K, B of slew_model. */
slew_status slew_write_model(FILE *fp, const slew_model *m, slew_format fmt);

/* ------------------------------------------------------------------------ */
/** @name Eigenvalues and mode shapes                                        */
/* ------------------------------------------------------------------------ */

/** The eigen table of `slew eigen` (the paper's Table 1, generalized). */
typedef struct {
    slew_bc bc;          /**< the hub condition */
    size_t n;            /**< modes */
    slew_mode *modes;    /**< n mass-normalized modes (nondimensional) */
    int has_si;          /**< 1: si, length, EI, rho are set */
    double length, EI, rho; /**< the beam [m], [N m^2], [kg/m] */
    slew_mode_si *si;   /**< n SI values (NULL without has_si) */
} slew_eigen_table;

/** The first n modes for bc (1..SLEW_MAX_MODES) and, when beam is not
 *  NULL ({length, EI, rho}, each finite and > 0), their SI values. */
slew_status slew_analysis_eigen(const slew_bc *bc, size_t n,
                                const double *beam, slew_eigen_table **out,
                                slew_detail *detail);

/** The hub condition of a system: spring with its kL/EI and j (the
 *  paper's eigenanalysis neglects nothing here: j is the system's). */
slew_status slew_system_bc(const slew_system *sys, slew_bc *bc);

/** The eigen table of a system's beam on its servo spring, in SI (its
 *  length, EI, rho). */
slew_status slew_analysis_eigen_system(const slew_system *sys, size_t n,
                                       slew_eigen_table **out,
                                       slew_detail *detail);
void slew_eigen_table_free(slew_eigen_table **t);

/** Table ("Hub: ...", one row per mode, SI columns and tau0 when known),
 *  CSV (index,beta,omega,slope0,tip,inertia[,omega_rad_s,...]) or JSON
 *  {bc, ratio ("inf" for a clamp), hub_inertia, [si,] modes: [...]}. */
slew_status slew_write_eigen(FILE *fp, const slew_eigen_table *t,
                             slew_format fmt);

/** Mode shapes on the grid xi_k = k / (points - 1). */
typedef struct {
    slew_bc bc;
    size_t n;            /**< modes */
    slew_mode *modes;    /**< n modes */
    size_t points;       /**< grid points (>= 2) */
    double *xi;          /**< points values of x / L */
    double *phi;         /**< n x points, row i = mode i + 1 */
    int has_si;          /**< 1: the SI fields below are set */
    double length, EI, rho; /**< the beam [m], [N m^2], [kg/m] */
    double *x;           /**< points positions xi L [m] */
    double *phi_si;      /**< n x points, phi / sqrt(rho L) [1/sqrt(kg)]
                              (int rho phi_si^2 dx + J phi_si'(0)^2 = 1) */
    double *freq_hz;     /**< n natural frequencies beta^2 / (2 pi tau0) */
} slew_mode_grid;

/** Modes 1..n of bc on `points` points (n points <= 1e7). */
slew_status slew_analysis_modes(const slew_bc *bc, size_t n, size_t points,
                                slew_mode_grid **out, slew_detail *detail);

/** The same for a system's beam on its servo spring (slew_system_bc) and,
 *  with si != 0, the shapes in SI (x, phi_si, freq_hz). */
slew_status slew_analysis_modes_system(const slew_system *sys, size_t n,
                                       size_t points, int si,
                                       slew_mode_grid **out,
                                       slew_detail *detail);
void slew_mode_grid_free(slew_mode_grid **g);

/** Table (beta row, then xi and phi_i columns; in SI: f row, x [m] and
 *  phi_i [1/sqrt(kg)] columns), CSV (xi,phi_1,...; in SI x_m,phi_1_si,...)
 *  or JSON {bc, ratio, hub_inertia, [si: {length, EI, rho}, x,] xi, modes:
 *  [{index, beta, [freq_hz, phi_si,] phi}]}. */
slew_status slew_write_modes(FILE *fp, const slew_mode_grid *g,
                             slew_format fmt);

/** The paper's Fig. 4: modes 1..3 (j = 0) for kL/EI = 1e3, 10, 1, 1e-2. */
#define SLEW_FIG4_RATIOS 4

/** grids[r]: modes 1..3 for the r-th ratio on `points` points (each
 *  grid's bc holds its ratio); on failure every grids[r] is NULL. */
slew_status slew_analysis_fig4(size_t points,
                               slew_mode_grid *grids[SLEW_FIG4_RATIOS],
                               slew_detail *detail);

/** The hub slope of the first pinned/spring-free mode against kL/EI (the
 *  paper's Gamma_1, Fig. 6), j = 0. */
typedef struct {
    size_t n;          /**< ratios */
    double *ratio;     /**< n kL/EI values, log-spaced, ends exact */
    double *slope0;    /**< phi_1'(0), mass-normalized (-> sqrt 3 at 0) */
    double *tip;       /**< phi_1(1) */
    double *unit_tip;  /**< phi_1'(0) / phi_1(1) (unit tip deflection) */
} slew_slope;

/** The slope at `points` (>= 2) ratios from..to (0 < from < to, finite). */
slew_status slew_analysis_slope(double from, double to, size_t points,
                                slew_slope **out, slew_detail *detail);
void slew_slope_free(slew_slope **s);

/** Table, CSV (ratio,slope0,tip,slope0_unit_tip) or JSON {ratio, slope0,
 *  tip, slope0_unit_tip} (arrays). */
slew_status slew_write_slope(FILE *fp, const slew_slope *s, slew_format fmt);

/** The paper's Table 2 recomputed: a_iL, i = 1..4, for the pinned-free
 *  limit, kL/EI = 1e-3 .. 1e3 and the clamped-free limit. */
#define SLEW_TABLE2_ROWS 9
#define SLEW_TABLE2_COLS 4
typedef struct {
    double ratio[SLEW_TABLE2_ROWS]; /**< 0 (pinned) .. INFINITY (clamped) */
    double computed[SLEW_TABLE2_ROWS][SLEW_TABLE2_COLS]; /**< full double */
    double printed[SLEW_TABLE2_ROWS][SLEW_TABLE2_COLS];  /**< the paper's */
    double rounded[SLEW_TABLE2_ROWS][SLEW_TABLE2_COLS];  /**< computed,
                                                             4 decimals */
    int mismatch[SLEW_TABLE2_ROWS][SLEW_TABLE2_COLS]; /**< printed !=
                                                          rounded */
    size_t mismatches;
} slew_table2;

/** Computes the table into *t (no allocation). */
slew_status slew_analysis_table2(slew_table2 *t, slew_detail *detail);

/** Table (computed (printed), '*' on a mismatch, the misprints listed),
 *  CSV (ratio,computed1..4,printed1..4,mismatch1..4) or JSON {rows:
 *  [{ratio ("inf" for the clamp), computed, printed, mismatch}]}. */
slew_status slew_write_table2(FILE *fp, const slew_table2 *t,
                              slew_format fmt);

/* ------------------------------------------------------------------------ */
/** @name Poles                                                              */
/* ------------------------------------------------------------------------ */

/** The poles of one model choice. */
typedef struct {
    char model[32];  /**< "exact" or the resolved model name */
    int exact;       /**< 1 for the exact closed loop */
    size_t modes;    /**< basis modes (exact: the poles requested) */
    size_t counted;  /**< exact only: roots certified by the argument
                          principle in the region searched */
    size_t n;        /**< entries of p */
    slew_pole *p;    /**< sorted by wn; one per pair and per real pole */
    double spin_rate; /**< the steady slew rate they are linearized about
                           [rad/s] (0: at rest) */
} slew_poles;

/** The poles of choice with `modes` basis modes (exact: the first `modes`
 *  exact poles). s may be NULL (defaults; no setting applies today). */
slew_status slew_analysis_poles(const slew_system *sys,
                                slew_model_choice choice, size_t modes,
                                const slew_analysis_settings *s,
                                slew_poles **out, slew_detail *detail);

/** The same for a truncated model linearized about a steady slew at
 *  spin_rate [rad/s] (finite; 0 is slew_analysis_poles): the eigenvalues of
 *  slew_model_spin_state, with the centripetal stiffening K + rate^2 G
 *  (docs/physics.md §19). The exact solution has no stiffening: a rate
 *  other than 0 with choice.exact is SLEW_ERR_UNSUPPORTED. */
slew_status slew_analysis_poles_spinning(const slew_system *sys,
                                         slew_model_choice choice,
                                         size_t modes, double spin_rate,
                                         const slew_analysis_settings *s,
                                         slew_poles **out,
                                         slew_detail *detail);
void slew_poles_free(slew_poles **p);

/** Index of the pole of p[0..n-1] nearest to target (n > 0), and the
 *  relative distance |p - target| / |target| (for target = 0: |p| tau0)
 *  into *rel if not NULL. This is THE pairing of model and exact poles:
 *  each exact pole independently takes its nearest model pole, so a
 *  spurious model pole can never shift the others (an alignment would
 *  need a cost for unpaired poles, a second tolerance) and the error of
 *  a pole is the distance to the model's best approximation of it. */
size_t slew_pole_nearest(const slew_pole *p, size_t n, const slew_pole *target,
                         double tau0, double *rel);

/** Table ("Poles of case2 (5 basis modes)", one row per pole with its
 *  stability, and a line on the right half plane), CSV (re,im,wn,hz,zeta,
 *  stable) or JSON {model, modes, [counted,] poles: [{re, im, wn, zeta,
 *  hz, stable}]}. */
slew_status slew_write_poles(FILE *fp, const slew_poles *p, slew_format fmt);

/* ------------------------------------------------------------------------ */
/** @name Frequency grids and responses                                     */
/* ------------------------------------------------------------------------ */

/** The most points slew_freq_grid clusters around one pole or zero (the
 *  work estimates and the CLI's limits count with it). */
#define SLEW_FREQ_CLUSTER_POINTS 13

/**
 * THE frequency grid of every response and response error: `points`
 * log-spaced frequencies from lo to hi (0 < lo < hi, points >= 2), plus
 * points clustered around every pole in poles[0..npoles-1] (a resonance at
 * im with half-power width -re: im + {0, +-1/4, +-1/2, +-1, +-2, +-4, +-8}
 * (-re); a lightly damped or undamped one, -re <= 1e-6 im: relative
 * offsets +-1e-6 .. +-1e-1, never exactly on it) and around every
 * antiresonance zeros[0..nzeros-1] [rad/s] (relative offsets), inside
 * [lo, hi], sorted, each once. *w is allocated (free()).
 */
slew_status slew_freq_grid(double lo, double hi, size_t points,
                           const slew_pole *poles, size_t npoles,
                           const double *zeros, size_t nzeros, double **w,
                           size_t *n);

/**
 * The antiresonances of the hub angle below wmax [rad/s] into *zeros
 * (allocated, free()), *n of them: a zero of the hub angle holds the hub
 * still, so the beam vibrates as clamped at the hub whatever the servo
 * and hub inertia: the clamped-free frequencies beta_i^2 / tau0.
 */
slew_status slew_hub_zeros(const slew_system *sys, double wmax, double **zeros,
                           size_t *n);

/** Largest number of series of a frequency response. */
#define SLEW_FREQRESP_MAX_SERIES 8

/** One model choice's response. */
typedef struct {
    slew_model_choice choice; /**< as asked (AUTO not resolved) */
    slew_model_kind kind;     /**< resolved kind (truncated models) */
    char label[32];           /**< "exact", "case2", "auto (case2)" */
    double complex *H;        /**< n values, output unit per rad */
    double *mag_db;           /**< 20 log10 |H| (floored at -6000 dB) */
    double *phase_deg;        /**< unwrapped along w, principal at w[0] */
} slew_freqresp_series;

/** Frequency responses of several model choices on one grid. */
typedef struct {
    slew_output out;    /**< the output per unit theta_ref */
    size_t modes;       /**< basis modes of the truncated models */
    size_t n;           /**< frequencies */
    double *w;          /**< [rad/s] */
    size_t nseries;
    slew_freqresp_series series[SLEW_FREQRESP_MAX_SERIES];
} slew_freqresp;

/** Where a response is evaluated: either `at` (nat frequencies [rad/s],
 *  > 0, used as they are) or a band from..to [rad/s] (NAN: the default
 *  band of the settings; only one given: the other end is 1e3 times
 *  away if the default would be on the wrong side) with `points`
 *  log-spaced points (0: settings' freq_points) refined by
 *  slew_freq_grid around the exact and model poles and, for the hub
 *  angle, the hub zeros. */
typedef struct {
    const double *at;
    size_t nat;
    double from, to;
    size_t points;
} slew_freq_spec;

/**
 * Responses of output `out` per unit theta_ref for choices[0..nc-1]
 * (1..SLEW_FREQRESP_MAX_SERIES; closed loops and exact only: an open-loop
 * model is SLEW_ERR_ARG) with `modes` basis modes. SLEW_ERR_ARG for
 * kL/EI = 0 (theta_ref does nothing) or an empty band; SLEW_ERR_RANGE when
 * a response is infinite on the grid (an undamped pole), with the model
 * and frequency in detail.
 */
slew_status slew_analysis_freqresp(const slew_system *sys,
                                   const slew_model_choice *choices, size_t nc,
                                   size_t modes, slew_output out,
                                   const slew_freq_spec *where,
                                   const slew_analysis_settings *s,
                                   slew_freqresp **res, slew_detail *detail);
void slew_freqresp_free(slew_freqresp **r);

/** The unit of an output per unit theta_ref: "rad/rad", "m/rad", "V/rad",
 *  "A/rad", "N m/rad", "1/rad" (strain), "m/s^2/rad". */
const char *slew_output_unit(slew_output out);

/** The short name of an output in the frequency-response tables: "hub",
 *  "tip", "tipdef", "voltage", "current", "torque", "root", "moment",
 *  "strain", "tipacc", "payload". */
const char *slew_output_short_name(slew_output out);

/** The output named name: its short name ("tipdef") or slew_output_name
 *  ("tip_deflection"). SLEW_ERR_ARG (*out untouched) for any other text. */
slew_status slew_output_parse(const char *name, slew_output *out);

/** Table, CSV (w_rad_s, <label>_mag_db, <label>_phase_deg ...) or JSON
 *  {output, unit, w_unit, phase_unwrapped, w, series: [{model, mag_db,
 *  phase_deg}]}; hz != 0 prints frequencies in Hz. */
slew_status slew_write_freqresp(FILE *fp, const slew_freqresp *r,
                                slew_format fmt, int hz);

/* ------------------------------------------------------------------------ */
/** @name Comparison with the exact solution                                */
/* ------------------------------------------------------------------------ */

/** What a compare row says, from its numbers and the settings. */
typedef enum {
    SLEW_VERDICT_UNBUILT,     /**< the model cannot be built (row status) */
    SLEW_VERDICT_GOOD,        /**< every pole it should resolve within
                                   verdict_tol, responses trustworthy */
    SLEW_VERDICT_POLES_ONLY,  /**< poles within verdict_tol, responses not
                                   (response_tol or static error) */
    SLEW_VERDICT_FIRST_TWO,   /**< the first two poles within verdict_tol,
                                   a higher one not */
    SLEW_VERDICT_POOR         /**< one of the first two poles off */
} slew_verdict_kind;

/** How the responses of a row were judged. */
typedef enum {
    SLEW_RESPONSE_COMPARED,  /**< hub_error, tip_error are finite */
    SLEW_RESPONSE_UNDAMPED,  /**< an undamped model resonance in the band:
                                  errors unbounded (undamped_at) */
    SLEW_RESPONSE_OPEN_LOOP  /**< open loop: poles only, vs kL/EI = 0 */
} slew_response_kind;

/** A verdict and the numbers behind it. */
typedef struct {
    slew_verdict_kind kind;
    slew_response_kind response;
    double worst;      /**< largest pole_rel_errors */
    size_t worst_pole; /**< its index (0-based) */
    double worst_wn;   /**< the exact pole's wn there [rad/s] */
    double first_two;  /**< largest error of the first two poles */
    int static_off;    /**< hub_dc_error above verdict_tol */
} slew_verdict;

/** The verdict of one row (s NULL: defaults). */
void slew_compare_verdict(const slew_compare_row *row,
                          const slew_analysis_settings *s, slew_verdict *v);

/** slew_compare_create with settings (the band, grids, static probe); rows'
 *  legacy `verdict` text is filled by the writer's wording. A failure says
 *  why in detail (may be NULL): e.g. the modes_hi + 2 exact poles it needs
 *  lying beyond what a Kelvin-Voigt system's count can certify. */
slew_status slew_analysis_compare(const slew_system *sys,
                                  const slew_model_kind *kinds, size_t nkinds,
                                  size_t modes_lo, size_t modes_hi,
                                  const slew_analysis_settings *s,
                                  slew_compare **out, slew_detail *detail);

/** The verdict of row in words, one line, into buf (the sentence of the
 *  table's and JSON's "verdict"). */
void slew_verdict_text(const slew_compare_row *row,
                       const slew_analysis_settings *s, char *buf,
                       size_t len);

/** Table (exact poles, then one row per model and mode count with its
 *  verdict), CSV (one line per pole error) or JSON {exact_poles, counted,
 *  models: [...]}. s gives the verdict thresholds (NULL: defaults). */
slew_status slew_write_compare(FILE *fp, const slew_compare *c,
                               const slew_analysis_settings *s,
                               slew_format fmt);

/** The kL/EI map: first-two-pole error of each model over a ratio grid. */
typedef struct {
    size_t nk;              /**< models */
    slew_model_kind kinds[SLEW_FREQRESP_MAX_SERIES];
    size_t modes;
    size_t np;              /**< ratios */
    double *ratio;          /**< np kL/EI values, log-spaced */
    double *err;            /**< nk x np (err[k * np + i]); NAN where the
                                 model cannot be built */
    double tol;             /**< verdict_tol it is judged against */
    double hub_inertia_nd;  /**< j of the system (kept along the sweep) */
    double damping_nd;      /**< b of the system */
} slew_map;

/** The map of kinds[0..nk-1] (closed loops, 1..8) with `modes` modes over
 *  the settings' map_from..map_to, map_points (the sweep changes Kp: needs
 *  Kt > 0). A failure of the exact solution fails it (model and ratio in
 *  detail); a model that cannot be built is NAN there. */
slew_status slew_analysis_map(const slew_system *sys,
                              const slew_model_kind *kinds, size_t nk,
                              size_t modes, const slew_analysis_settings *s,
                              slew_map **out, slew_detail *detail);
void slew_map_free(slew_map **m);

/** Table (errors in %, '*' within tol, '-' cannot be built), CSV (ratio,
 *  one column per model, empty where unbuilt) or JSON {ratio,
 *  hub_inertia_nd, damping_nd, modes, models: [{model,
 *  first_two_rel_error, within_1pct}]}. */
slew_status slew_write_map(FILE *fp, const slew_map *m, slew_format fmt);

/* ------------------------------------------------------------------------ */
/** @name Time responses                                                     */
/* ------------------------------------------------------------------------ */

/** A time window. */
typedef struct {
    double duration; /**< maneuver duration [s] (profile's) */
    double tend;     /**< last sample time [s] */
    double dt;       /**< output step [s] */
    size_t samples;  /**< floor(tend / dt) + 1 */
    double w_slow;   /**< slowest oscillating pole [rad/s] the window is
                          scaled by */
    double sigma_slow; /**< slowest decay rate -re of the poles with
                            wn <= w_slow [1/s] (0: none decays) */
} slew_time_window;

/**
 * THE default time window for a profile kind over the poles of the models
 * simulated (p[0..n-1], all models together). Given values (finite
 * duration, tend, dt; NAN otherwise) are kept. Policy:
 *  - T = 2 pi / w_slow, w_slow the slowest oscillating pole (no
 *    oscillating pole: the slowest nonzero one);
 *  - duration = maneuver_periods T for profiles with a duration, else 1 s;
 *  - tend = duration + tail_periods T for profiles with a duration,
 *    rest_periods T for step and free, extended until the slow poles
 *    (real ones and the slowest oscillating one, wn <= w_slow: the hub's
 *    motion) have decayed, (duration +) ln(1/settle_tol) / sigma_slow, but
 *    by at most settle_max_periods T (a poorly damped pole does not make
 *    the window endless);
 *  - dt = (fastest pole period) / period_samples, at most duration /
 *    maneuver_samples, rounded down to 1, 2 or 5 x 10^k, coarsened (x2)
 *    until the window has at most default_samples.
 * SLEW_ERR_RANGE if the window would exceed max_samples (detail says so).
 */
slew_status slew_analysis_time_window(const slew_pole *p, size_t n,
                                      slew_profile_kind kind, double duration,
                                      double tend, double dt,
                                      const slew_analysis_settings *s,
                                      slew_time_window *win,
                                      slew_detail *detail);

/** Which step metrics a series has (bits of slew_time_metrics.have). */
typedef enum {
    SLEW_METRIC_RISE = 1 << 0,      /**< the hub reached rise_to */
    SLEW_METRIC_SETTLING = 1 << 1,  /**< and stayed in the band to the end */
    SLEW_METRIC_OVERSHOOT = 1 << 2, /**< a commanded angle to compare with */
    SLEW_METRIC_RESIDUAL = 1 << 3   /**< the profile ends inside the window */
} slew_metric;

/**
 * Figures of merit of one time series (README "Step metrics"). The angle
 * metrics are those of the hub (encoder) angle against the commanded
 * angle a of a closed loop; a metric whose bit is clear in `have` does
 * not apply (open loops, sine profiles) or was not reached within the
 * window, and is 0. Times are interpolated linearly between samples.
 */
typedef struct {
    unsigned have;          /**< SLEW_METRIC_ bits */
    double final_hub;       /**< hub angle at the last sample [rad] */
    double rise_time;       /**< from the first crossing of rise_from a to
                                 the first of rise_to a [s] */
    double settling_time;   /**< from t = 0 until the hub angle stays within
                                 settle_band |a| of a, but not before the
                                 profile ends [s] */
    double overshoot;       /**< max(0, (max hub - a) / a) (a fraction) */
    double peak_tip_defl;   /**< max |tip deflection| over the window [m] */
    double residual_tip;    /**< after the profile ends: the largest
                                 |e_j - (e_(j-1) + e_(j+1)) / 2| / 2 over
                                 successive extrema e of the tip deflection
                                 [m]: the envelope of the oscillation about
                                 the slowly varying (quasi-static) part,
                                 which alone gives 0 */
    double peak_voltage;    /**< max |armature voltage| [V] */
    double peak_current;    /**< max |armature current| [A] */
} slew_time_metrics;

/**
 * Metrics of n samples t[k], outputs y[k * stride + SLEW_OUT_...] (the
 * layout of slew_sim_run), for a commanded angle `angle` whose profile
 * ends at t_end (0 for a step, INFINITY for a sine), closed_loop 0 for a
 * torque input (angle metrics then clear). SLEW_ERR_ARG for n < 2 or
 * NULL arguments.
 */
slew_status slew_time_metrics_compute(const double *t, const double *y,
                                      size_t n, size_t stride, double angle,
                                      double t_end, int closed_loop,
                                      const slew_analysis_settings *s,
                                      slew_time_metrics *m);

/** Pole entries of an exact time response when none are asked: the
 *  fewest of 16, 32, .. SLEW_EXACT_TIME_MAX_POLES whose tail error is
 *  within SLEW_EXACT_TIME_TOL of the angle (hub and tip angle: |a|, tip
 *  deflection: |a| L). */
#define SLEW_EXACT_TIME_TOL 1e-10
#define SLEW_EXACT_TIME_MAX_POLES ((size_t)1024)

/**
 * How an exact time response was summed (docs/physics.md §20): the
 * residues of the first `poles` exact poles in closed form against the
 * profile, the rest of the transfer function by its Taylor polynomial of
 * degree `order` at s = 0 applied to the profile's derivatives (the
 * quasi-static tail: order 0 for step and free, 1 for ramp and sine, 3
 * for cycloidal and quintic and their shaped forms). What is left, per
 * output, is sum over the omitted poles of R_k / p_k^(order+1) times an
 * integral of the profile's derivative of that order, so that
 * error[o] = TV(u^(order)) sum_(k > poles) |R_k,o| / |p_k|^(order+1)
 * (x2 per conjugate pair; TV the total variation over the window), the
 * sum extrapolated from the last two octaves of computed poles as a
 * geometric series in the octaves.
 */
typedef struct {
    size_t poles;   /**< pole entries summed (a pair or a real pole each) */
    int order;      /**< degree of the quasi-static tail */
    int estimated;  /**< 0: the computed terms did not decay enough to
                         extrapolate; error[] is then not a bound */
    double error[SLEW_OUT_COUNT]; /**< bound on |y - y_exact| [output
                                        units] over the window */
} slew_exact_tail;

/* ------------------------------------------------------------------------ */
/** @name Input shaping (docs/physics.md §21)                                */
/* ------------------------------------------------------------------------ */

/** Zero-vibration shapers: a profile becomes the sum of copies of itself
 *  shifted by t_i and scaled by A_i (sum A_i = 1), so that the chosen
 *  modes' residual vibration cancels. */
typedef enum {
    SLEW_SHAPER_ZV,  /**< two impulses, half a damped period apart */
    SLEW_SHAPER_ZVD, /**< three, also zero slope in frequency */
    SLEW_SHAPER_EI   /**< three, extra-insensitive: residual
                          SLEW_SHAPER_EI_VTOL at the design frequency,
                          wider band below it */
} slew_shaper_kind;
#define SLEW_SHAPER_KIND_COUNT 3

/** Residual vibration an EI shaper allows at its design frequency. */
#define SLEW_SHAPER_EI_VTOL 0.05
/** Modes a shaper can cancel together (one shaper per mode, convolved). */
#define SLEW_SHAPER_MAX_MODES 4
/** Impulses of the convolution of SLEW_SHAPER_MAX_MODES three-impulse
 *  shapers. */
#define SLEW_SHAPER_MAX_IMPULSES 81

/** "zv", "zvd", "ei"; NULL for an unknown kind. */
const char *slew_shaper_name(slew_shaper_kind kind);
/** Parses slew_shaper_name(); SLEW_ERR_ARG if unknown. */
slew_status slew_shaper_parse(const char *name, slew_shaper_kind *kind);

/** A shaper: impulses at t[0] = 0 < t[1] < ... [s] of amplitudes a[]. */
typedef struct {
    slew_shaper_kind kind;
    size_t nmodes;                        /**< modes designed for */
    slew_pole modes[SLEW_SHAPER_MAX_MODES]; /**< their poles [rad/s] */
    size_t mode_index[SLEW_SHAPER_MAX_MODES]; /**< 1-based numbers among
                                               the oscillating exact poles
                                               (0 when not from them) */
    size_t n;                             /**< impulses */
    double t[SLEW_SHAPER_MAX_IMPULSES];
    double a[SLEW_SHAPER_MAX_IMPULSES];
} slew_shaper;

/**
 * The shaper of `kind` cancelling the oscillating poles modes[0..n-1]
 * (im > 0, 0 <= zeta < 1), the convolution of one shaper per mode (equal
 * times merged). SLEW_ERR_ARG for n = 0 or above SLEW_SHAPER_MAX_MODES or
 * a pole that does not oscillate.
 */
slew_status slew_shaper_design(slew_shaper_kind kind, const slew_pole *modes,
                               size_t n, slew_shaper *out);

/**
 * Residual vibration of a mode of natural frequency wn [rad/s] and damping
 * ratio zeta in [0, 1) after the shaper's last impulse, per unit of the
 * unshaped step's (closed form: e^{-zeta wn t_n} |sum a_i e^{(zeta wn +
 * i wd) t_i}|, wd = wn sqrt(1 - zeta^2)).
 */
double slew_shaper_residual(const slew_shaper *sh, double wn, double zeta);

/**
 * The shaper of `kind` for the exact closed loop of sys cancelling its
 * oscillating poles number modes[0..n-1] (1-based, by frequency; real
 * poles are not counted). SLEW_ERR_ARG (detail says why) for a number
 * out of range.
 */
slew_status slew_analysis_shaper(const slew_system *sys,
                                 slew_shaper_kind kind, const size_t *modes,
                                 size_t n, slew_shaper *out,
                                 slew_detail *detail);

/** Modes of the servo model behind slew_analysis_slew_times. */
#define SLEW_SLEW_TIMES_MODES 8
/** Durations of a slew_analysis_slew_times call, at most. */
#define SLEW_SLEW_TIMES_MAX 1000

/** Residual tip vibration against slew time (docs/physics.md §21): for
 *  each duration, cycloidal slews of 1 rad unshaped and shaped by the zv,
 *  zvd and ei shapers (slew_shaper_kind order) of the same modes. */
typedef struct {
    size_t n;                         /**< durations */
    double *duration;                 /**< n cycloid durations [s] */
    double *residual;                 /**< n x (1 + SLEW_SHAPER_KIND_COUNT)
                                           row-major: unshaped, zv, zvd,
                                           ei: max |tip deflection| [m per
                                           rad of slew] once the shaped
                                           profile has ended, over two
                                           periods of the slowest mode
                                           cancelled */
    slew_shaper shapers[SLEW_SHAPER_KIND_COUNT];
} slew_slew_times;

/**
 * The residual tip vibration of cycloidal slews of n durations from t_from
 * to t_to [s] (0 < t_from <= t_to, n = 1..SLEW_SLEW_TIMES_MAX; evenly
 * spaced), unshaped and shaped by each shaper of the exact modes
 * modes[0..nmodes-1] (slew_analysis_shaper), simulated exactly on the
 * servo model at SLEW_SLEW_TIMES_MODES modes (a truncated model: the
 * exact sum costs a pole search per slew). The unshaped cycloid leaves a
 * mode at rest at 2, 3, 4, ... damped periods (slew_write_shaper's
 * cycloid_zero_durations).
 */
slew_status slew_analysis_slew_times(const slew_system *sys,
                                     const size_t *modes, size_t nmodes,
                                     double t_from, double t_to, size_t n,
                                     slew_slew_times **out,
                                     slew_detail *detail);
void slew_slew_times_free(slew_slew_times **r);

/** Table, CSV (duration, unshaped, zv, zvd, ei) or JSON {modes: [...],
 *  duration: [...], residual: {unshaped: [...], zv: [...], zvd: [...],
 *  ei: [...]}}. */
slew_status slew_write_slew_times(FILE *fp, const slew_slew_times *r,
                                  slew_format fmt);

/** Points of the sensitivity curves of slew_write_shaper. */
#define SLEW_SHAPER_CURVE_POINTS 121

/** Table (impulses, then the residual vibration of each mode at a
 *  frequency error of -30 % .. +30 %), CSV (t, a) or JSON {shaper, modes:
 *  [{mode, wn, zeta}], impulses: [{t, a}], duration,
 *  cycloid_zero_durations (cycloidal slews of 2, 3, 4 damped periods of
 *  the first mode, which leave it at rest unshaped), sensitivity: {ratio:
 *  [...], residual: [[...] per mode]}}. */
slew_status slew_write_shaper(FILE *fp, const slew_shaper *sh,
                              slew_format fmt);

/** One model's simulated samples. */
typedef struct {
    slew_model_kind kind; /**< resolved */
    char name[32];
    size_t modes, nstates;
    int closed_loop;
    slew_sim_info info;   /**< discretization facts (modal, hold error,
                               nyquist_ratio: > 1 aliases the fastest
                               mode) */
    double *u;            /**< samples values of the input */
    double *y;            /**< samples x SLEW_OUT_COUNT (row-major) */
    slew_time_metrics metrics;
    int exact;            /**< 1: the exact distributed response (name
                               "exact", kind and info unused, nstates 0) */
    slew_exact_tail tail; /**< exact only: how it was summed */
} slew_time_series;

/** Largest number of models of a time response. */
#define SLEW_TIME_MAX_MODELS 8

/** Time responses of several models on one grid t_k = k dt. */
typedef struct {
    slew_profile profile; /**< with the duration used */
    slew_time_window window;
    int dt_default;       /**< 1 when dt came from the policy */
    size_t modes;         /**< basis modes asked */
    size_t samples;
    double *t;            /**< samples times k dt */
    size_t nseries;
    slew_time_series series[SLEW_TIME_MAX_MODELS];
} slew_time_response;

/** What to simulate. */
typedef struct {
    const slew_model_kind *kinds; /**< NULL: settings' step_model */
    size_t nkinds;                /**< 1..SLEW_TIME_MAX_MODELS */
    size_t modes;                 /**< basis modes */
    slew_profile profile;         /**< duration NAN: the default */
    double tend, dt;              /**< NAN: the defaults */
    const double *x0;             /**< FREE only, one model: nstates
                                       values; NULL = rest at the
                                       equilibrium of theta_ref = angle */
    size_t nx0;                   /**< values in x0 */
    const slew_model_choice *choices; /**< non-NULL: the models instead
                                       of kinds, "exact" among them (the
                                       exact response needs a closed loop
                                       and no x0) */
    size_t nchoices;              /**< entries of choices */
    size_t exact_poles;           /**< pole entries of the exact response
                                       (0: by SLEW_EXACT_TIME_TOL) */
    const slew_shaper *shaper;    /**< NULL, or the profile is shaped:
                                       sum_i a_i u(t - t_i) */
    int no_residual;              /**< 1: the servo model without its
                                       static residual on the angle and
                                       deflection outputs (their Du = 0) */
} slew_time_spec;

/**
 * Simulates every model of spec from t = 0 to tend on one grid (open and
 * closed loops cannot share a run: SLEW_ERR_ARG). The samples are held in
 * memory (samples x (2 + SLEW_OUT_COUNT) doubles per model). Fails with
 * SLEW_ERR_RANGE and the sample in detail if a response overflows, so that
 * no result ever holds a non-finite number.
 */
slew_status slew_analysis_time(const slew_system *sys,
                               const slew_time_spec *spec,
                               const slew_analysis_settings *s,
                               slew_time_response **out, slew_detail *detail);
void slew_time_response_free(slew_time_response **r);

/** Table (header lines "# slew step: ...", one row per sample, a model
 *  column when several), CSV (t, theta_ref or torque_in, the outputs) or
 *  JSON (one object per model: model, modes, nstates, profile, angle,
 *  [duration,] dt, samples, modal, hold_error, t, series). */
slew_status slew_write_time(FILE *fp, const slew_time_response *r,
                            slew_format fmt);

/** One line per series whose fastest mode the samples alias
 *  (nyquist_ratio > 1), each starting with prefix (NULL for none): the
 *  step ("the default step" with s's default_samples, s NULL: the
 *  defaults; else "--dt", the option that set it), pi/w and that mode's
 *  w. Nothing when no series aliases. */
slew_status slew_write_time_warnings(FILE *fp, const char *prefix,
                                     const slew_time_response *r,
                                     const slew_analysis_settings *s);

/* ------------------------------------------------------------------------ */
/** @name Work estimates                                                     */
/* ------------------------------------------------------------------------ */

/* What a compute will cost, from the same inputs and before any of the
 * heavy work, so that a program can refuse a run that would take minutes
 * or fill the memory. Dense linear algebra is counted in n^3 units, n a
 * model's states: one complex solve of its order per frequency, and
 * SLEW_COST_EIG of them for its eigenvalues (about 1e10 units a second on
 * one core). */

/** An eigendecomposition of order n, in n^3 units. */
#define SLEW_COST_EIG 100.0

/** The work of a slew_analysis_freqresp call. */
typedef struct {
    size_t points;   /**< frequencies of the grid */
    double ops;      /**< points x states^3 summed over the truncated
                          models (the exact responses are not counted) */
    size_t heaviest; /**< index in choices of the truncated model with the
                          most states (nc: none) */
    size_t states;   /**< its states (0: none) */
    char label[32];  /**< its series label ("" : none) */
    size_t hub_zeros; /**< hub zeros in a band of the hub angle, each
                           clustered with up to SLEW_FREQ_CLUSTER_POINTS
                           points (0 for --at) */
} slew_freqresp_cost;

/** The cost of slew_analysis_freqresp with the same arguments: builds the
 *  models and the grid (the exact and model poles), evaluates nothing.
 *  Fails as slew_analysis_freqresp would, with the same detail. */
slew_status slew_analysis_freqresp_cost(const slew_system *sys,
                                        const slew_model_choice *choices,
                                        size_t nc, size_t modes,
                                        slew_output out,
                                        const slew_freq_spec *where,
                                        const slew_analysis_settings *s,
                                        slew_freqresp_cost *cost,
                                        slew_detail *detail);

/** The cost of slew_analysis_compare with the same models and mode counts
 *  (s NULL: defaults): per model and count N (2N + 2 states at most) its
 *  eigenvalues and, for a closed loop, two responses on a band grid of
 *  about compare_points + 26 N frequencies. Needs no system. */
double slew_analysis_compare_cost(const slew_model_kind *kinds, size_t nkinds,
                                  size_t modes_lo, size_t modes_hi,
                                  const slew_analysis_settings *s);

/** The cost of slew_analysis_map: map_points eigendecompositions per
 *  model. */
double slew_analysis_map_cost(const slew_model_kind *kinds, size_t nk,
                              size_t modes, const slew_analysis_settings *s);

/** The window slew_analysis_time would simulate spec on (its models'
 *  poles through slew_analysis_time_window), without simulating; fails as
 *  slew_analysis_time would before its first sample. A run holds
 *  win.samples x (2 + SLEW_OUT_COUNT) doubles per model. */
slew_status slew_analysis_time_plan(const slew_system *sys,
                                    const slew_time_spec *spec,
                                    const slew_analysis_settings *s,
                                    slew_time_window *win,
                                    slew_detail *detail);

/* ------------------------------------------------------------------------ */
/** @name Figures of merit (the report's statements about results)          */
/* ------------------------------------------------------------------------ */

/** The row of c with `modes` basis modes whose responses are closest to
 *  the exact ones (smallest max(hub_error, tip_error)) among the built
 *  closed-loop rows with finite response errors and, when static_ok, with
 *  static hub and tip errors (hub_dc_error, tip_dc_error) within
 *  verdict_tol (s NULL: defaults); -1 when there is none. */
long slew_compare_best(const slew_compare *c, size_t modes, int static_ok,
                       const slew_analysis_settings *s);

/** The largest magnitude of a frequency response series. */
typedef struct {
    size_t index;   /**< on the grid */
    double w;       /**< there [rad/s] */
    double mag_db;  /**< the value */
    int interior;   /**< 1: a maximum inside the band (a resonance peak);
                         0: at an end of the band, where it was cut */
} slew_freqresp_extreme;

/** The maximum of series `series` of r; SLEW_ERR_ARG for a bad index. */
slew_status slew_freqresp_max(const slew_freqresp *r, size_t series,
                              slew_freqresp_extreme *out);

/** What an output of a time series does from t0 on. */
typedef struct {
    double max_abs;      /**< largest |y| for t >= t0 (0 without samples) */
    double at;           /**< where [s] (NAN without samples) */
    size_t sign_changes; /**< sign changes of y for t >= t0: 0 or 1 for a
                              quasi-static lag that creeps back, several
                              for a vibration */
} slew_time_extent;

/** The extent of output `out` of series `series` of r from t0 [s] on
 *  (-INFINITY: the whole window); SLEW_ERR_ARG for a bad index. */
slew_status slew_time_after(const slew_time_response *r, size_t series,
                            slew_output out, double t0, slew_time_extent *e);

/* ------------------------------------------------------------------------ */
/** @name Root loci                                                          */
/* ------------------------------------------------------------------------ */

/** The parameter a locus varies. */
typedef enum {
    SLEW_LOCUS_KP,    /**< position gain Kp [V/rad] */
    SLEW_LOCUS_KV,    /**< velocity gain Kv [V s/rad], either sign */
    SLEW_LOCUS_RATIO  /**< kL/EI, through Kp = ratio Ra EI / (N_g Kt L) */
} slew_locus_param;

/** "Kp", "Kv", "ratio". */
const char *slew_locus_param_name(slew_locus_param p);

/** Most parameter values of a locus (the points asked plus those the
 *  refinement inserts). */
#define SLEW_LOCUS_MAX_VALUES 20000

/** One model's branches: poles[v * npoles + b] is branch b at value v
 *  (upper half plane and real poles; b in the order of |p| at the first
 *  value, then followed continuously). A branch that has no pole at a
 *  value (two real poles that met and left the axis as one pair) holds
 *  the pole it joined there. */
typedef struct {
    slew_model_choice choice;
    char label[32];
    size_t npoles;     /**< branches */
    slew_pole *poles;  /**< nvalues x npoles [rad/s] */
} slew_locus_series;

typedef struct {
    slew_locus_param param;
    size_t nvalues;
    double *values;    /**< ascending */
    size_t nseries;
    slew_locus_series series[SLEW_FREQRESP_MAX_SERIES];
    /* Of the exact series (or the first if none is exact): */
    size_t flex_branch;   /**< the first flexible mode's branch */
    double best_value;    /**< the value in [from, to] maximising its
                               damping ratio (refined between points) */
    double best_zeta;     /**< that damping ratio */
    int unstable;         /**< 1: the loop is unstable somewhere */
    double unstable_from; /**< where it first turns unstable (the largest
                               real part crosses 0; refined) */
    double unstable_to;   /**< where it is last unstable */
} slew_locus;

/**
 * The poles of each model of choices[0..n-1] (closed loops and exact;
 * `modes` basis modes, and `modes` exact poles) for the parameter from
 * `from` to `to` (points >= 2 values, logarithmic when both are > 0 and
 * to / from > 100, else linear), with values inserted where a branch
 * moves more than a tenth of its distance to the nearest other pole
 * between neighbours (at most SLEW_LOCUS_MAX_VALUES). Branches are
 * matched to the previous value's by nearest distance after a linear
 * prediction. The first flexible mode is the branch that starts nearest
 * the beam's second undamped closed-loop eigenvalue (the first is the
 * servo mode).
 */
slew_status slew_analysis_locus(const slew_system *sys, slew_locus_param param,
                                double from, double to, size_t points,
                                const slew_model_choice *choices, size_t n,
                                size_t modes, const slew_analysis_settings *s,
                                slew_locus **out, slew_detail *detail);
void slew_locus_free(slew_locus **l);

/** Table (value, then wn and zeta of each branch of each series), CSV
 *  (series,value,branch,re,im) or JSON ({"param", "values", "models":
 *  [{"model", "poles": [[{"re", "im"}, ...], ...]}], "best": {"value",
 *  "zeta", "branch"}, "unstable": null or {"from", "to"}}). */
slew_status slew_write_locus(FILE *fp, const slew_locus *l, slew_format fmt);

/* ------------------------------------------------------------------------ */
/** @name The report's computes                                              */
/* ------------------------------------------------------------------------ */

/** The closed-loop models whose poles and responses a report shows (the
 *  open-loop ones take a torque input and appear only in the comparison,
 *  which covers SLEW_REPORT_COMPARE_KINDS), as array initializers. */
#define SLEW_REPORT_MODEL_KINDS                                                \
    {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2, SLEW_MODEL_CASE3, SLEW_MODEL_SERVO}
#define SLEW_REPORT_COMPARE_KINDS                                              \
    {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,        SLEW_MODEL_CASE3,              \
     SLEW_MODEL_SERVO, SLEW_MODEL_OPEN_CLAMPED, SLEW_MODEL_OPEN_PINNED}
enum { SLEW_REPORT_MODELS = 4 };
/** Modes per truncated model a report takes at most, and the rows of its
 *  eigenvalue table (more when it takes more modes). */
#define SLEW_REPORT_MAX_MODES 40
#define SLEW_REPORT_EIGEN_ROWS 5
/** Samples per model of the maneuver at its default time step (the
 *  settings' default_samples for the report's step): a figure's worth,
 *  and a data file of a few MB. */
#define SLEW_REPORT_STEP_SAMPLES ((size_t)20000)

/** Beam eigenvalue sets side by side: the two textbook assumptions and the
 *  servo-held beam between them (with the hub inertia j when j > 0). */
enum {
    SLEW_REPORT_EIG_PINNED,
    SLEW_REPORT_EIG_SPRING,
    SLEW_REPORT_EIG_SPRING_J,
    SLEW_REPORT_EIG_CLAMPED,
    SLEW_REPORT_NEIG
};

/** One part of a report: ok, its result is there; otherwise why (one
 *  line, without a program's prefix) it failed, or why empty when the
 *  part does not apply to the system (the hub-inertia eigenvalues without
 *  a hub inertia, the friction map without friction, no measurement). */
typedef struct {
    int ok;
    char why[300];
} slew_report_part;

/** Why a model is shown in the report's maneuver (the words are
 *  slew_write_report's). */
typedef enum {
    SLEW_REPORT_SHOWN_BEST,     /**< the one the comparison rates closest to
                                     the exact solution (best_static_ok:
                                     among those whose static gains are
                                     right) */
    SLEW_REPORT_SHOWN_TEXTBOOK, /**< case1, the clamped-free textbook model:
                                     what that assumption costs */
    SLEW_REPORT_SHOWN_PAPER     /**< the paper's model for this kL/EI */
} slew_report_shown;

/** What a report computes beside the system (slew_report_defaults, then
 *  change what you need). */
typedef struct {
    size_t modes;    /**< 4: modes per truncated model, 1..SLEW_REPORT_MAX_MODES */
    double angle;    /**< 0.5: the maneuver's slew angle [rad], > 0 */
    double duration; /**< NAN: the maneuver's duration [s] (> 0), NAN: the
                          time window's (slew_analysis_time_window) */
    /** A measured frequency response (measured_n 0: none) of the output
     *  measured_out (SLEW_OUT_HUB_ANGLE or SLEW_OUT_TIP_ANGLE), as
     *  slew_fit_frf_data: the arrays are the caller's and must outlive the
     *  result. */
    size_t measured_n;
    const double *measured_w;
    const double complex *measured_H;
    slew_output measured_out;
    /** Keys (slew_system_key_name indices) fitted to it (nfit 0: none,
     *  at most SLEW_FIT_MAX_FREE) and the names the fit shows them by
     *  (fit_names NULL, or an entry NULL: the fit's own). */
    const size_t *fit_keys;
    size_t nfit;
    const char *const *fit_names;
} slew_report_options;

/** The defaults above into *o. */
void slew_report_defaults(slew_report_options *o);

struct slew_fit;          /* slew_fit.h */
struct slew_friction_map; /* slew_nlsim.h */

/**
 * What one report shows: the results of the analysis computes for one
 * system, by SLEW_REPORT_EIG_* and SLEW_REPORT_MODEL_KINDS order. A result
 * is NULL where its part is not ok (the part says why).
 */
typedef struct {
    /* Inputs. */
    slew_system sys;
    slew_derived der;
    slew_analysis_settings set; /**< the settings used (progress NULL) */
    size_t modes;               /**< modes per truncated model */
    /* Results. */
    slew_eigen_table *eig[SLEW_REPORT_NEIG];
    slew_report_part eig_part[SLEW_REPORT_NEIG];
    slew_mode_grid *shapes; /**< the first mode shapes of EIG_SPRING_J */
    slew_report_part shapes_part;
    slew_poles *poles[SLEW_REPORT_MODELS];
    slew_poles *exact; /**< two poles more than the models have */
    slew_report_part poles_part[SLEW_REPORT_MODELS], exact_part;
    slew_freqresp *bode[2]; /**< hub angle, tip angle: exact and models */
    slew_report_part bode_part[2];
    slew_compare *compare; /**< SLEW_REPORT_COMPARE_KINDS, 1..modes */
    slew_report_part compare_part;
    slew_map *map;
    slew_report_part map_part;
    /** The model (SLEW_REPORT_MODEL_KINDS index) slew_compare_best rates
     *  closest to the exact solution, -1 for none; best_static_ok: among
     *  those whose static gains are right. */
    int best, best_static_ok;
    slew_time_response *step; /**< a cycloidal maneuver */
    slew_report_shown step_shown[SLEW_TIME_MAX_MODELS]; /**< by series */
    slew_report_part step_part;
    slew_locus *locus; /**< the exact loop and servo in Kp */
    slew_report_part locus_part;
    struct slew_friction_map *friction; /**< with [friction] static > 0 */
    slew_report_part friction_part;
    /** The measured response of the options (measured_n 0: none, or the
     *  exact response on its grid, measured_exact, failed: fit_part), and
     *  with fit_asked the fit and the exact response at the fitted values
     *  (measured_fitted; both NULL when the fit failed: fit_part). */
    size_t measured_n;
    const double *measured_w;
    const double complex *measured_H;
    slew_output measured_out;
    double complex *measured_exact, *measured_fitted;
    struct slew_fit *fit;
    int fit_asked;
    slew_report_part fit_part;
} slew_report_results;

/**
 * Computes every part of a report of sys, in this order (the order of the
 * progress, and of a report's "first failure"): the poles of the
 * SLEW_REPORT_MODEL_KINDS models and the exact loop; the eigenvalue sets
 * (their payload included) and the first 4 mode shapes of EIG_SPRING_J on
 * 201 points; the hub and tip frequency responses of the exact loop and
 * the models whose poles were computed; the measured response and its
 * fit; the comparison of SLEW_REPORT_COMPARE_KINDS at 1..modes modes and
 * the kL/EI map of the closed-loop models; the best model; the maneuver
 * (a cycloidal profile of options' angle and duration shown for the
 * settings' tail_periods after it, at SLEW_REPORT_STEP_SAMPLES) of the
 * best model, case1 and the paper's model for this kL/EI, each once
 * (step_shown says why); the root locus in Kp from a hundredth to a
 * hundred times the system's (60 values, exact and servo at up to 6
 * modes); with friction the friction map (7 torques, 6 modes). A part that
 * fails says why in its slew_report_part and does not stop the others.
 * s NULL: the defaults; its progress is called with the fraction done
 * (after each part). SLEW_OK and *out (free it with
 * slew_report_results_free) however many parts failed; SLEW_ERR_ARG for
 * bad options or settings, the failure of slew_system_derive, SLEW_ERR_NOMEM,
 * each with detail.
 */
slew_status slew_analysis_report(const slew_system *sys,
                                 const slew_report_options *o,
                                 const slew_analysis_settings *s,
                                 slew_report_results **out,
                                 slew_detail *detail);
void slew_report_results_free(slew_report_results **r);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_ANALYSIS_H */
