/* The nonlinear simulation's engine on a plant given by its matrices
 * (src/nlsim.c): what slew_analysis_nlsim builds from a model, and what a
 * test builds by hand (a single-degree-of-freedom Coulomb oscillator).
 * Not part of the public interface. */
#ifndef SLEW_NLSIM_INTERNAL_H
#define SLEW_NLSIM_INTERNAL_H

#include "slew_nlsim.h"

/* The plant with the servo opened, docs/physics.md §18:
 *   M q'' + D q' + K q = hub (tau_m - tau_f) + k_s (z - dz(z)) twist
 *                        - Omega^2 G q,
 * z = twist^T q the shaft's twist (dz: the backlash dead zone, whose
 * linear part k_s twist twist^T is in K), tau_m = N_g Kt i the motor
 * torque at the beam side, tau_f the hub friction on the encoder (hub)
 * angle hub^T q, Omega = root^T q' the root angle's rate. */
typedef struct {
    size_t n;
    const double *M, *D, *K; /* n x n, column-major */
    const double *hub;       /* encoder angle: where torque and friction act */
    const double *rate;      /* the rate the amplifier's damping (Kv, back-emf)
                                sees: hub, or theta for the paper's case 2
                                and case 3 (their damper on theta', Eq. 18) */
    const double *root;      /* root angle (stiffening), n */
    const double *twist;     /* shaft twist (backlash), n; NULL: no shaft */
    const double *G;         /* stiffening, n x n; NULL: none */
    /* Outputs: displacement rows (SLEW_OUT_COUNT x n, row o at o * n; the
     * voltage, current, torque and acceleration rows unused); pos_du (NULL:
     * none) times theta_ref is added to every output but the
     * accelerations (the servo model's static residual correction); the
     * accelerations' coefficients on q'' (NULL: 0). */
    const double *pos;
    const double *pos_du;
    const double *acc_tip, *acc_moment;
    slew_system sys; /* gains, motor, amplifier, friction, controller */
    int cvode_only;  /* 1: no exact segments (SLEW_NLSIM_CVODE) */
} slew_nl_plant_;

/* Simulates p from x0 (2n values, 2n + 1 with La > 0) for profile prof
 * (shaped by shaper unless NULL),
 * `samples` samples t_k = k dt into t, u (theta_ref), y (samples x
 * SLEW_OUT_COUNT) and, if not NULL, energy (the stored energy
 * 1/2 q'^T M q' + the springs' + 1/2 La i^2 at each sample). */
slew_status slew_nl_run_(const slew_nl_plant_ *p, const slew_profile *prof,
                         const slew_shaper *shaper, const double *x0, double dt, size_t samples,
                         double rtol, double *t, double *u, double *y,
                         double *energy, slew_nlsim_stats *stats,
                         slew_detail *detail);

#endif
