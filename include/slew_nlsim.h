/**
 * @file slew_nlsim.h
 * @brief Nonlinear slewing simulation (docs/physics.md §18): hub friction
 *        with stick-slip, amplifier voltage and current limits, gear
 *        backlash, a sampled controller with an encoder, and (optionally)
 *        centripetal stiffening, integrated with SUNDIALS CVODE.
 *
 * The plant is a truncated model's (slew_model_create) with the servo
 * opened: its M, D, K without the servo's stiffness k h h^T and the
 * amplifier's damping, the motor torque N_g Kt i acting on the encoder
 * (hub) angle h^T q. The controller, the amplifier and the friction act
 * between them, in the model's own coordinates, so that with no
 * nonlinear element the simulation is the model's linear closed loop: the
 * same numbers as slew_analysis_time (`slew step`) to the integrator's
 * tolerance. The result is a slew_time_response (the series names, the
 * metrics and slew_write_time of `slew step`).
 *
 * Integration: CVODE, BDF with a dense direct linear solver (difference
 * quotient Jacobian), relative tolerance rtol (SLEW_NLSIM_RTOL) and
 * absolute tolerances rtol / 100 times the scale of each state (the
 * largest initial coordinate or the one the commanded angle needs, times
 * the plant's frequency scale for rates). At the default rtol the linear
 * limit meets slew_analysis_time to about 1e-8 of each output's peak
 * (tests/unit/test_nlsim.c), the accelerations to about 1e-6. The switches
 * are located by CVODE's root finding and the integrator is restarted at
 * each: stick and slip of the hub, the voltage and current limits, the
 * two sides of the backlash; the controller's sample instants and the
 * profile's end are stop times. Output samples t_k = k dt come from
 * CVODE's interpolant.
 *
 * Exact segments (SLEW_NLSIM_AUTO, the default): between switches the
 * plant is linear, and it is stepped with the matrix exponential of each
 * mode's system (the discretization of slew_sim_create, cached per mode)
 * in sub-steps of at most 1/8 of the mode's fastest period; a sub-step
 * whose switching functions (the root functions above) change sign, or
 * turn near zero, is re-stepped in eighths and the piece that holds the
 * switch goes to CVODE, which locates it as above (docs/physics.md §18).
 * The same results as CVODE throughout (SLEW_NLSIM_CVODE) to CVODE's
 * tolerance, some 30 times faster on `slew bench sim`. Backlash,
 * stiffening and a current limit without La keep CVODE throughout
 * (slew_nlsim_stats.exact says which ran).
 *
 * In libslew (links SUNDIALS' sundials_cvode and sundials_nvecserial).
 */
#ifndef SLEW_NLSIM_H
#define SLEW_NLSIM_H

#include "slew_analysis.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default relative tolerance of the integration. */
#define SLEW_NLSIM_RTOL 1e-11

/** Most controller samples one run accepts (SLEW_ERR_RANGE above). */
#define SLEW_NLSIM_MAX_SAMPLES 1e8

/** Most switching events one run accepts (SLEW_ERR_NOCONV above: a
 *  chattering switch). */
#define SLEW_NLSIM_MAX_EVENTS ((size_t)10000000)

/** How the segments between switches are stepped. */
typedef enum {
    SLEW_NLSIM_AUTO = 0, /**< exactly (the matrix exponential of the
                              segment's linear system) where the plant
                              allows it, CVODE for the steps that hold a
                              switch and for the rest */
    SLEW_NLSIM_CVODE     /**< CVODE throughout */
} slew_nlsim_integrator;

/** What to simulate. */
typedef struct {
    slew_model_kind kind; /**< the model whose coordinates and basis are
                               used: servo (the default of step), case1,
                               case2, case3, auto or open-voltage (the free
                               beam on its hub inertia: the only one with
                               Kp = 0); the torque-input open loops are
                               refused */
    size_t modes;         /**< basis modes */
    slew_profile profile; /**< theta_ref(t); duration NAN: the default
                               (ignored with release) */
    int release;          /**< 1: start at rest in the static shape of a
                               tip load with the hub held, tip deflection
                               (from the hub line) tip_deflection, and
                               release it at t = 0 with theta_ref = its
                               hub angle (profile FREE in the result) */
    double tip_deflection; /**< [m], finite (release only) */
    double tend, dt;      /**< NAN: the defaults of slew_analysis_time */
    int stiffening;       /**< 1: add Omega^2 G q (slew_model_spin_stiffness)
                               with Omega the root angle's rate */
    double rtol;          /**< 0: SLEW_NLSIM_RTOL; else in [1e-13, 1e-3] */
    const slew_shaper *shaper; /**< NULL, or theta_ref is the profile shaped
                               by it (the sum of the copies a_i p(t - t_i),
                               as slew step --shaper; every copy's start
                               and end is a stop time); not with release */
    slew_nlsim_integrator integrator; /**< SLEW_NLSIM_AUTO (default) or
                               SLEW_NLSIM_CVODE */
} slew_nlsim_spec;

/** Defaults: servo, 5 modes, a 1 rad step, default window. */
void slew_nlsim_spec_default(slew_nlsim_spec *spec);

/** What the integration did. */
typedef struct {
    double rtol;         /**< relative tolerance used */
    int exact;           /**< 1: the segments between switches were
                              stepped exactly (SLEW_NLSIM_AUTO on a plant
                              that allows it), 0: CVODE throughout */
    size_t exact_steps;  /**< exact sub-steps taken */
    size_t handoffs;     /**< sub-steps handed to CVODE (a switching
                              function changes sign or may do so) */
    size_t maps;         /**< exact step maps computed (cache misses) */
    size_t steps;        /**< CVODE's internal steps */
    size_t rhs_evals;    /**< right-hand side evaluations */
    size_t events;       /**< switches located (stick, slip, limits,
                              backlash) */
    size_t stick_events; /**< of which the hub stuck */
    size_t slip_events;  /**< and a stuck hub broke away */
    size_t samples_ctl;  /**< controller samples (0: continuous) */
    double stuck_time;   /**< total time the hub was stuck [s] */
    double energy_start; /**< stored energy at t = 0 [J]: kinetic, the
                              plant's springs (not the servo's), La i^2/2 */
    double energy_rise_max; /**< largest rise of the stored energy from one
                                 output sample to the next [J] (friction,
                                 dampers and the limits only remove energy:
                                 without a source, the integrator's error) */
} slew_nlsim_stats;

/**
 * Simulates spec for sys into *out (one series, named by the model, with
 * its metrics; the input column is theta_ref). stats may be NULL.
 * SLEW_ERR_ARG for a bad spec (detail names it), a torque-input model or
 * backlash without a shaft (the mesh's stiffness); SLEW_ERR_UNSUPPORTED
 * for stiffening when slew_model_spin_stiffness is not available;
 * SLEW_ERR_NOCONV when CVODE fails or the switches chatter.
 */
slew_status slew_analysis_nlsim(const slew_system *sys,
                                const slew_nlsim_spec *spec,
                                const slew_analysis_settings *s,
                                slew_time_response **out,
                                slew_nlsim_stats *stats, slew_detail *detail);

/** The dominant frequency [Hz] of output `out` of series `series` of r
 *  over t >= t0: the maximum of the Hann-windowed discrete-time Fourier
 *  transform of the samples (mean removed) over (0, fmax) (fmax 0 or
 *  above: the Nyquist frequency), refined by
 *  golden-section search (a fraction of a percent for a decaying
 *  oscillation over a few tens of periods; robust to the higher modes that
 *  make zero crossings miscount). *hz = 0 for fewer than 8 samples or a
 *  constant signal. */
slew_status slew_time_dominant_frequency(const slew_time_response *r,
                                         size_t series, slew_output out,
                                         double t0, double fmax, double *hz);

/** The paper's Discussion as a figure: the open loop (Kp = Kv = 0, the
 *  case-1 model: clamped-free modes and the hub's rotation) released from a tip deflection, its residual tip
 *  vibration's frequency against the hub's static friction. */
typedef struct slew_friction_map {
    size_t n;            /**< friction torques */
    double *torque;      /**< n static friction torques T_s [N m]
                              (log-spaced; T_c = T_s, or the system's
                              ratio T_c/T_s when it has friction) */
    double *freq_hz;     /**< measured frequency of the tip deflection
                              (zero crossings) [Hz] */
    double *stuck;       /**< fraction of the window the hub was stuck */
    double f_clamped;    /**< first clamped-free frequency of the beam with
                              its payload [Hz] */
    double f_pinned;     /**< first flexible frequency of the beam free on
                              its hub inertia (spring-free, kL/EI = 0) [Hz] */
    double root_moment;  /**< root moment at release [N m]: above it the
                              hub never slips */
    double transition;   /**< smallest torque of the map at which the hub
                              never slipped (0: none) [N m] */
    double tip_deflection; /**< initial tip deflection [m] */
    size_t modes;
    double tend;         /**< window [s] */
} slew_friction_map;

/** The map for T_s from..to (0 < from < to; both NAN: 1e-3 to 10 times
 *  the root moment at release) at `points` (2..1000) values,
 *  `modes` basis modes, released from a tip deflection of tip_deflection
 *  [m] (NAN: L / 100), over 20 clamped-free periods. */
slew_status slew_analysis_friction_map(const slew_system *sys, double from,
                                       double to, size_t points, size_t modes,
                                       double tip_deflection,
                                       slew_friction_map **out,
                                       slew_detail *detail);
void slew_friction_map_free(slew_friction_map **m);

/** Table, CSV (torque,freq_hz,stuck_fraction) or JSON {f_clamped,
 *  f_pinned, root_moment, transition, tip_deflection, modes, torque,
 *  freq_hz, stuck_fraction}. */
slew_status slew_write_friction_map(FILE *fp, const slew_friction_map *m,
                                    slew_format fmt);

/** The gnuplot commands of the map (frequency against T_s, log axis), the
 *  two frequencies as lines and the root moment at release as a mark (as
 *  the slew_plot_* of slew_io.h: the caller runs gnuplot and sets its
 *  terminal and output). In libslew_io. */
slew_status slew_plot_friction_map(FILE *gp, const slew_friction_map *m);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_NLSIM_H */
