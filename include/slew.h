/**
 * @file slew.h
 * @brief libslew: modeling and simulation of the slewing control of a
 *        flexible beam (Garcia & Inman, "Modeling of the Slewing Control of
 *        a Flexible Structure").
 *
 * This header is the manual. Read it top to bottom: it follows the data from
 * a description of the hardware to answers about it.
 *
 *   system (SI parameters) -> derived quantities (k, b_v, J, kL/EI, j, b)
 *     -> eigenanalysis and mode shapes (nondimensional)
 *     -> models (M, D, K, B; state space; outputs) -> poles
 *     -> exact distributed solution (poles, frequency responses) -> compare
 *     -> time simulation (exact zero-order hold, profiles)
 *
 * Conventions that hold everywhere:
 *  - Every fallible call returns a ::slew_status: SLEW_OK (0) on success, a
 *    negative code on failure. The library never prints, exits or aborts;
 *    it defines LAPACK's error handlers xerbla_ and LAPACKE_xerbla as
 *    silent ones (an illegal LAPACK call then becomes SLEW_ERR_LAPACK), so
 *    a program linking libslew must not define its own.
 *  - No inf or NaN leaves the library: a model, pole, response or sample
 *    that would hold one is an error (SLEW_ERR_RANGE) instead.
 *  - Public structs carry SI units unless a field says "nondimensional".
 *  - Matrices are flat, column-major double arrays (LAPACK layout); the
 *    leading dimension equals the row count unless stated.
 *  - Inputs are const and copied; outputs go to caller-owned buffers whose
 *    sizes are stated. Objects returned through `**out` are owned by the
 *    caller and released with the matching `_free(&obj)`, which nulls the
 *    pointer.
 *  - Hot paths (root solves, mode evaluation, time steps) never allocate.
 *
 * Everything declared here is in libslew (pkg-config `slew`, CMake
 * `slew::slew`), which links LAPACKE, OpenBLAS, SLICOT and libm only.
 * Reading system files and writing MAT files are in libslew_io, declared in
 * slew_io.h.
 *
 * Threads: loading libslew sets OpenBLAS to one thread, unless the
 * environment names a count (OPENBLAS_NUM_THREADS, GOTO_NUM_THREADS or
 * OMP_NUM_THREADS); a later openblas_set_num_threads by the program wins.
 */
#ifndef SLEW_H
#define SLEW_H

#include <complex.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SLEW_VERSION "0.1.0"

/* ------------------------------------------------------------------------ */
/** @name Status codes                                                       */
/* ------------------------------------------------------------------------ */

/** One list generates both the enum and slew_status_str(). */
#define SLEW_STATUS_LIST(X)                                                   \
    X(SLEW_OK, 0, "ok")                                                       \
    X(SLEW_ERR_ARG, -1, "invalid argument")                                   \
    X(SLEW_ERR_NOMEM, -2, "out of memory")                                    \
    X(SLEW_ERR_RANGE, -3, "value out of the supported range")                 \
    X(SLEW_ERR_NOCONV, -4, "iteration did not converge")                      \
    X(SLEW_ERR_ILLCOND, -5, "problem is singular or badly conditioned")       \
    X(SLEW_ERR_LAPACK, -6, "LAPACK routine failed")                           \
    X(SLEW_ERR_ROOT_COUNT, -7, "root count check failed")                     \
    X(SLEW_ERR_IO, -8, "input/output error")                                  \
    X(SLEW_ERR_PARSE, -9, "parse error")                                      \
    X(SLEW_ERR_UNSUPPORTED, -10, "not supported for this model")

typedef enum {
#define SLEW_STATUS_ENUM_(name, value, text) name = value,
    SLEW_STATUS_LIST(SLEW_STATUS_ENUM_)
#undef SLEW_STATUS_ENUM_
} slew_status;

/** Static English text for a status code (never NULL). */
const char *slew_status_str(slew_status status);

/* ------------------------------------------------------------------------ */
/** @name Boundary conditions and eigenvalues (nondimensional)               */
/* ------------------------------------------------------------------------ */

/** Condition at the hub (x = 0); the tip (x = L) is always free. */
typedef enum {
    SLEW_BC_CLAMPED, /**< u = u' = 0 */
    SLEW_BC_PINNED,  /**< u = u'' = 0; lists the rigid mode beta = 0 first */
    SLEW_BC_SPRING   /**< u = 0, u''(0) = (kappa - j beta^4) u'(0) */
} slew_bc_kind;

/** Hub boundary condition, nondimensional. */
typedef struct {
    slew_bc_kind kind;
    /** kappa = kL/EI, in [0, inf]; SPRING only. inf behaves as CLAMPED,
     *  0 (with hub_inertia 0) as PINNED, rigid mode included. */
    double ratio;
    /** j = J / (rho L^3) >= 0, finite; SPRING only (paper Eq. 20b without
     *  the damper). */
    double hub_inertia;
    /** Tip payload (any kind; 0: a free tip): MU = m / (rho L) >= 0,
     *  IOTA = J_p / (rho L^3) >= 0 (about the payload's centre of mass),
     *  C = c / L > -1 (centre of mass beyond the tip), all finite. The tip
     *  conditions are u''' = -MU beta^4 (u + C u') and u'' = beta^4 (IOTA
     *  u' + MU C (u + C u')) at xi = 1 (docs/physics.md §15). */
    double tip_mass;
    double tip_inertia;
    double tip_offset;
} slew_bc;

/** Largest number of modes any call accepts. */
#define SLEW_MAX_MODES ((size_t)1000000)

/** Largest hub inertia j accepted (SLEW_ERR_RANGE above). */
#define SLEW_HUB_INERTIA_MAX 1e12

/** Largest tip offset |C| accepted (SLEW_ERR_RANGE above; MU and IOTA are
 *  bounded by SLEW_HUB_INERTIA_MAX): a centre of mass up to ten beam
 *  lengths beyond the tip. */
#define SLEW_TIP_OFFSET_MAX 10.0

/** Smallest positive ratio kappa accepted is SLEW_RATIO_MIN (1 + j) (0
 *  itself is fine; in between beta_1^4 ~ kappa / (j + 1/3) would be
 *  subnormal): SLEW_ERR_RANGE. */
#define SLEW_RATIO_MIN 1e-300

/**
 * SLEW_OK when bc is a valid condition; SLEW_ERR_ARG for NULL, an unknown
 * kind, NaN or negative ratio, NaN, negative or infinite hub inertia, tip
 * mass or tip inertia, a tip offset that is not finite or not > -1;
 * SLEW_ERR_RANGE for 0 < ratio < SLEW_RATIO_MIN (1 + j + MU (1 + C)^2 +
 * IOTA), hub inertia, tip mass or tip inertia above SLEW_HUB_INERTIA_MAX, or
 * |tip offset| above SLEW_TIP_OFFSET_MAX. ratio and hub_inertia are ignored
 * for CLAMPED and PINNED.
 */
slew_status slew_bc_check(const slew_bc *bc);

/** The smallest nonzero ratio slew_bc_check accepts with bc's hub inertia
 *  and payload, SLEW_RATIO_MIN (1 + j + MU (1 + C)^2 + IOTA): below it the
 *  first root's beta^4 would leave the normal doubles. */
double slew_bc_ratio_min(const slew_bc *bc);

/**
 * The first n eigenvalues beta_i = a_i L (ascending, each once) of the beam
 * with hub condition bc and a free tip or a tip payload, into
 * beta[0..n-1], 1 <= n <= SLEW_MAX_MODES. Pinned (and spring with ratio 0)
 * lists beta = 0 first.
 *
 * Roots are bracketed and counted. Without a payload, by the
 * Wittrick-Williams count (see slew_eigen_count) exactly one root lies
 * between consecutive clamped-free roots, for every ratio and hub inertia,
 * and each is solved there to full double precision (relative error
 * ~1e-16). With a payload (tip_mass or tip_inertia > 0) the count isolates
 * each root in an interval of its own and Brent's method solves it on a
 * scaled boundary determinant (docs/physics.md §16; about 1-2 us a root).
 * No allocation. SLEW_ERR_ARG for NULL beta or n = 0, SLEW_ERR_RANGE for n
 * too large, SLEW_ERR_NOCONV if an iteration fails (not seen in tests).
 */
slew_status slew_eigen_roots(const slew_bc *bc, size_t n, double *beta);

/**
 * Number of eigenvalues strictly below beta (>= 0, finite) for bc, from the
 * Wittrick-Williams count: clamped-free roots below beta plus 1 if the hub's
 * dynamic stiffness kappa - j beta^4 - beta (sC - cS)/(1 + cC) is negative.
 * With a payload: clamped-clamped roots below beta plus the negative
 * eigenvalues of the dynamic stiffness matrix of the hub rotation (unless
 * clamped) and the tip displacement and rotation, with the hub's kappa -
 * j beta^4 and the payload's -beta^4 [[MU, MU C], [MU C, IOTA + MU C^2]];
 * within rounding of a root that itself lies within rounding of a
 * clamped-clamped root (a heavy payload at high mode numbers) the count
 * may be off by one.
 * Independent of slew_eigen_roots' solver (use it to check a root list).
 * SLEW_ERR_ARG for NULL count, NaN, negative or infinite beta;
 * SLEW_ERR_RANGE for beta > 1e15.
 */
slew_status slew_eigen_count(const slew_bc *bc, double beta, size_t *count);

/* ------------------------------------------------------------------------ */
/** @name Mode shapes and modal quantities (nondimensional)                  */
/* ------------------------------------------------------------------------ */

/**
 * One mass-normalized mode: int_0^1 phi^2 dxi + j phi'(0)^2 + MU (phi(1) +
 * C phi'(1))^2 + IOTA phi'(1)^2 = 1 (the kinetic-energy weight of beam, hub
 * and payload), sign chosen so that phi(1) > 0 (phi'(1) > 0 if phi(1) =
 * 0). Fields up to `tip_slope` are public results; `coef_` and `kind_` are
 * private to the evaluator.
 */
typedef struct {
    double beta;    /**< eigenvalue a L */
    double omega;   /**< beta^2: natural frequency in units of 1/tau0 */
    double slope0;  /**< phi'(0): the paper's Gamma_i (nondimensional) */
    double tip;     /**< phi(1) */
    double inertia; /**< modal inertia about the hub I_i: int_0^1 xi phi dxi
                         + MU (1 + C) (phi(1) + C phi'(1)) + IOTA phi'(1) */
    double tip_slope; /**< phi'(1), the beam's tip slope */
    double coef_[8];
    int kind_;
} slew_mode;

/** The first n modes for bc into modes[0..n-1] (roots, shapes, modal
 *  quantities from closed forms, no quadrature), 1 <= n <= SLEW_MAX_MODES.
 *  With ratio 0 (or PINNED) modes[0] is the rigid mode
 *  phi = xi / sqrt(1/3 + j + MU (1 + C)^2 + IOTA) (sqrt(3) xi without hub
 *  inertia and payload). For CLAMPED slope0 is 0. No allocation. Errors as
 *  slew_eigen_roots. */
slew_status slew_modes(const slew_bc *bc, size_t n, slew_mode *modes);

/** The mode of one eigenvalue beta (>= 0, a root of bc as returned by
 *  slew_eigen_roots; a non-root gives a shape that misses the hub moment
 *  condition). slew_modes and this return SLEW_ERR_ILLCOND, never a NaN
 *  mode, should no shape be found (not seen in tests). */
slew_status slew_mode_from_root(const slew_bc *bc, double beta,
                                slew_mode *mode);

/** phi(xi) and its first three derivatives with respect to xi into
 *  d[0..3], for 0 <= xi <= 1. Accurate for every mode number (no
 *  cancelling cosh/sinh): absolute error of phi^(k) ~1e-16 beta^k plus the
 *  effect of the rounding of beta itself, ~5e-16 i beta^k at mode i (about
 *  4e-13 for phi at mode 1000). */
void slew_mode_eval(const slew_mode *mode, double xi, double d[4]);

/** phi at np points xi[0..np-1] (each in [0, 1]) into phi[0..np-1] (fast
 *  path, no derivatives, no allocation; same accuracy as slew_mode_eval). */
void slew_mode_eval_many(const slew_mode *mode, const double *xi, size_t np,
                         double *phi);

/** phi on the grid xi_k = k / (np - 1), k = 0..np-1, into phi[0..np-1]
 *  (np = 1: xi_0 = 0). Fastest path: angle-addition and exponential
 *  recurrences restarted every 16 points, within 2e-14 + 1e-15 beta of
 *  slew_mode_eval_many (both round the angle beta (1 - xi)). No
 *  allocation. */
void slew_mode_eval_grid(const slew_mode *mode, size_t np, double *phi);

/** A mode's quantities in SI units (docs/physics.md §7, "SI
 *  values": phi_dim(x) = phi(x/L) / sqrt(rho L), so that the modal
 *  coordinate q is in sqrt(kg) m). */
typedef struct {
    double omega;   /**< natural frequency beta^2 / tau0 [rad/s] */
    double freq;    /**< omega / (2 pi) [Hz] */
    double slope0;  /**< Gamma_i = phi_dim'(0) [1/(m sqrt(kg))] */
    double tip;     /**< phi_dim(L) [1/sqrt(kg)] */
    double inertia; /**< I_i = sqrt(rho L^3) int xi phi dxi [sqrt(kg) m] */
    double tau0;    /**< time unit L^2 sqrt(rho / EI) [s] */
} slew_mode_si;

/** SI values of mode for a beam of length [m], EI [N m^2] and rho [kg/m]
 *  (each finite and > 0, else SLEW_ERR_ARG). SLEW_ERR_RANGE (and *out
 *  untouched) if a scale (tau0, sqrt(rho L)) or a result is not a
 *  positive finite double, e.g. a 5e-324 m beam. */
slew_status slew_mode_to_si(const slew_mode *mode, double length, double EI,
                         double rho, slew_mode_si *out);

/* ------------------------------------------------------------------------ */
/** @name Physical system and derived quantities (SI)                       */
/* ------------------------------------------------------------------------ */

/** The hardware, in SI units. */
typedef struct {
    double length;      /**< beam length L [m], > 0 */
    double EI;          /**< flexural rigidity [N m^2], > 0 */
    double rho;         /**< mass per unit length [kg/m], > 0 */
    double Kt;          /**< motor torque constant [N m/A], > 0 */
    double Kb;          /**< back-emf constant [V s/rad], >= 0 */
    double Ra;          /**< armature resistance [ohm], > 0 */
    double Im;          /**< rotor inertia [kg m^2], >= 0 */
    double cv;          /**< bearing friction [N m s/rad], >= 0 */
    double gear_ratio;  /**< N_g, > 0 */
    double hub_inertia; /**< inertia added at the slewing axis [kg m^2],
                             >= 0 */
    double Kp;          /**< position gain [V/rad], >= 0 */
    double Kv;          /**< velocity gain [V s/rad], finite, either sign
                             (negative gains give an unstable loop, which
                             is reported, not refused) */
    /* Rig extensions (docs/physics.md §15). 0 means absent: a system with
     * all of them 0 is the paper's. */
    double payload_mass;    /**< tip payload m [kg], >= 0 */
    double payload_inertia; /**< payload's inertia J_p about its own centre
                                 of mass [kg m^2], >= 0 */
    double payload_offset;  /**< c: payload's centre of mass beyond the tip
                                 along the beam [m], finite, > -length */
    double shaft_stiffness; /**< k_s of a compliant shaft or clamp between
                                 the gear output (encoder) and the beam's
                                 hub [N m/rad], >= 0; 0: rigid coupling */
    double kelvin_voigt;    /**< T of the beam's structural damping
                                 EI (1 + T d/dt) [s], >= 0 */
    double modal_damping;   /**< constant modal damping ratio in [0, 1) of
                                 truncated models only (not in the exact
                                 solution) */
    double La;              /**< armature inductance [H], >= 0 */
    double gauge_at;        /**< strain gauge station x_g [m], in [0, L] */
    double thickness;       /**< beam thickness h for the strain output
                                 [m], >= 0; 0: no strain output */
    /* Nonlinear elements (docs/physics.md §18). 0 means absent. Only the
     * nonlinear simulation (slew_nlsim_*, slew_nlsim.h) has them; every
     * linear computation (models, poles, responses, step, report)
     * analyses the linear part and ignores them. */
    double friction_static;  /**< breakaway torque T_s at the beam side of
                                  the gear [N m], >= 0; 0: equal to the
                                  Coulomb torque; else >= friction_coulomb */
    double friction_coulomb; /**< Coulomb (sliding) torque T_c at the beam
                                  side [N m], >= 0 */
    double vmax;             /**< amplifier voltage limit |e_a| [V], >= 0;
                                  0: none */
    double imax;             /**< amplifier current limit |i_a| [A], >= 0;
                                  0: none */
    double backlash;         /**< gear backlash half-width delta at the beam
                                  side [rad], >= 0 (needs shaft_stiffness:
                                  the mesh's stiffness once engaged) */
    double sample_rate;      /**< digital controller's rate [Hz], >= 0; 0:
                                  a continuous servo */
    double encoder_counts;   /**< encoder counts per revolution of the
                                  encoder (hub) angle, a whole number >= 0,
                                  at most SLEW_ENCODER_COUNTS_MAX; 0: no
                                  quantization */
} slew_system;

/** Largest encoder_counts accepted. */
#define SLEW_ENCODER_COUNTS_MAX 1e12

/** Nonlinear elements present in a system (bits of
 *  slew_system_nonlinear). */
typedef enum {
    SLEW_NONLINEAR_FRICTION = 1 << 0,  /**< friction_static or _coulomb > 0 */
    SLEW_NONLINEAR_AMPLIFIER = 1 << 1, /**< vmax or imax > 0 */
    SLEW_NONLINEAR_BACKLASH = 1 << 2,  /**< backlash > 0 */
    SLEW_NONLINEAR_SAMPLED = 1 << 3    /**< sample_rate > 0 (the encoder's
                                            counts act only then) */
} slew_nonlinear;

/** The SLEW_NONLINEAR_ bits of sys (0: a linear system, or NULL). */
unsigned slew_system_nonlinear(const slew_system *sys);

/** The section.key of the lowest nonlinear element set in bits
 *  ("friction.static", "amplifier.vmax", "gear.backlash",
 *  "controller.sample_rate"); "" for 0. */
const char *slew_nonlinear_name(unsigned bits);

/** Rig extensions present in a system (bits of slew_system_features). */
typedef enum {
    SLEW_FEATURE_PAYLOAD = 1 << 0,       /**< payload mass or inertia > 0 */
    SLEW_FEATURE_SHAFT = 1 << 1,         /**< shaft_stiffness > 0 */
    SLEW_FEATURE_KELVIN_VOIGT = 1 << 2,  /**< kelvin_voigt > 0 */
    SLEW_FEATURE_MODAL_DAMPING = 1 << 3, /**< modal_damping > 0 */
    SLEW_FEATURE_INDUCTANCE = 1 << 4,    /**< La > 0 */
    SLEW_FEATURE_STRAIN = 1 << 5         /**< thickness > 0 */
} slew_feature;

/** The features slew_model_create builds into truncated models; any other
 *  bit of slew_system_features gives SLEW_ERR_UNSUPPORTED. */
#define SLEW_MODEL_FEATURES                                                   \
    (SLEW_FEATURE_PAYLOAD | SLEW_FEATURE_SHAFT | SLEW_FEATURE_KELVIN_VOIGT |  \
     SLEW_FEATURE_MODAL_DAMPING | SLEW_FEATURE_INDUCTANCE |                   \
     SLEW_FEATURE_STRAIN)

/** The features the exact solution (slew_exact_*) handles, besides modal
 *  damping (which it ignores: it belongs to truncated models only) and
 *  the strain gauge; any other gives SLEW_ERR_UNSUPPORTED. */
#define SLEW_EXACT_FEATURES                                                   \
    (SLEW_FEATURE_PAYLOAD | SLEW_FEATURE_SHAFT | SLEW_FEATURE_KELVIN_VOIGT |  \
     SLEW_FEATURE_INDUCTANCE | SLEW_FEATURE_STRAIN)

/** The SLEW_FEATURE_ bits of sys (0 for the paper's system or NULL). */
unsigned slew_system_features(const slew_system *sys);

/** The section.key a system file gives a feature in ("payload.mass",
 *  "shaft.stiffness", "beam.kelvin_voigt", "beam.modal_damping",
 *  "motor.La", "sensor.thickness"), for the lowest bit set in features;
 *  "" for 0. Messages that refuse a feature name it this way. */
const char *slew_feature_name(unsigned features);

/** The embedded default system: a direct-drive rig with kL/EI = 1
 *  (documented in the README): L = 1 m, EI = 7.875 N m^2, rho = 0.405 kg/m
 *  (an aluminium strip 50 mm x 3 mm), Kt = 0.1 N m/A, Kb = 0.1 V s/rad,
 *  Ra = 2 ohm, Im = 1e-4 kg m^2, cv = 1e-4 N m s/rad, N_g = 1, no hub
 *  inertia, Kp = 157.5 V/rad, Kv = 0. */
void slew_system_default(slew_system *sys);

/** Range of the time unit tau0 = L^2 sqrt(rho/EI) [s] accepted by
 *  slew_system_check: inside it the squared frequencies w_i^2 =
 *  (beta_i^2 / tau0)^2 of every mode a model can hold are normal doubles. */
#define SLEW_TAU0_MIN 1e-140
#define SLEW_TAU0_MAX 1e140

/** SLEW_OK if every field is finite and physical (the bounds of each
 *  field's comment); otherwise SLEW_ERR_ARG and, if bad_field is not NULL,
 *  the offending field's name. SLEW_ERR_RANGE if the fields are fine one by
 *  one but one is subnormal (nonzero, below DBL_MIN) or a derived
 *  quantity is not usable: one overflows, I_b vanishes,
 *  tau0 lies outside [SLEW_TAU0_MIN, SLEW_TAU0_MAX], j exceeds
 *  SLEW_HUB_INERTIA_MAX, or Kp > 0 but kL/EI < SLEW_RATIO_MIN (1 + j); then
 *  *bad_field (static text, one line without a period) says which quantity
 *  and which bound, e.g. "derived quantity kL/EI = N_g Kt Kp L / (Ra EI) is
 *  below 1e-300 (1 + j) though Kp > 0". */
slew_status slew_system_check(const slew_system *sys, const char **bad_field);

/** Quantities derived from a system (docs/physics.md §2). */
typedef struct {
    double k;              /**< servo stiffness N_g Kt Kp / Ra [N m/rad] */
    double b_v;            /**< hub damper [N m s/rad] */
    double J;              /**< Im N_g^2 + hub inertia [kg m^2] */
    double I_b;            /**< rigid-beam inertia rho L^3 / 3 [kg m^2] */
    double ratio;          /**< kappa = kL/EI (nondimensional) */
    double hub_inertia_nd; /**< j = J / (rho L^3) (nondimensional) */
    double damping_nd;     /**< b = b_v L / (EI tau0) (nondimensional) */
    double tau0;           /**< time unit L^2 sqrt(rho/EI) [s] */
    /* Rig extensions (all 0 for the paper's system). */
    double I_payload;      /**< payload's inertia about the hub
                                m (L + c)^2 + J_p [kg m^2] (not in I_b) */
    double tip_mass_nd;    /**< MU = m / (rho L) */
    double tip_inertia_nd; /**< IOTA = J_p / (rho L^3) */
    double tip_offset_nd;  /**< C = c / L */
    double J_motor;        /**< motor-side inertia Im N_g^2 [kg m^2] */
    double b_electrical;   /**< the part of b_v through the armature,
                                N_g Kt (Kv + Kb N_g) / Ra [N m s/rad] (it
                                is divided by 1 + La s / Ra) */
    double shaft_nd;       /**< k_s L / EI (0: rigid) */
    double kelvin_voigt_nd; /**< T / tau0 */
    double inductance_nd;  /**< La / (Ra tau0): the electrical time
                                constant in units of tau0 */
    int paper_case;        /**< the paper's region: 1 for kappa > 10, 2 for
                                1 <= kappa <= 10, 3 for kappa < 1 */
} slew_derived;

/** Derived quantities; checks sys first. */
slew_status slew_system_derive(const slew_system *sys, slew_derived *out);

/** The paper's case (1, 2 or 3) for a compliance ratio kappa. */
int slew_paper_case(double ratio);

/* ------------------------------------------------------------------------ */
/** @name Models M q'' + D q' + K q = B u and their state space             */
/* ------------------------------------------------------------------------ */

/** Which truncated model. q = [theta, q_1 .. q_n] (SI: theta in rad, q_i
 *  in sqrt(kg) m, mass-normalized modes) except for SERVO (no theta).
 *  Open-loop models: M[0][0] = I_b + J (motor and hub inertia ride on the
 *  rigid coordinate), D[0][0] = cv N_g^2, K[0][*] = 0, B = [1, 0 ..], input
 *  the torque tau = N_g Kt i_a [N m]; with Im = cv = hub inertia = 0 this is
 *  exactly the paper's Eq. 11 (so open-pinned shows its uncoupled modes,
 *  Eq. 12). Closed loop (input theta_ref [rad]): M[0][0] = I_b + J,
 *  M[0][i] = I_i, D[0][0] = b_v, K[0][0] = k, K[0][i] = K[i][0] = k Gamma_i,
 *  K[i][i] = w_i^2, B = k [1, Gamma_1 ..] (Eqs. 19, 26-28; case 3 drops q_1
 *  and the I_i, Eq. 31); the damper b_v acts on theta' only, as in the
 *  paper's Eq. 18 (so case 2's flexible poles are undamped). The basis modes of case 2/3 are spring-free with
 *  j = 0 (the paper's eigenanalysis neglects J); servo uses kappa and j
 *  (M = I, D = b_v Gamma Gamma^T, K = diag(w_i^2), B = k Gamma), plus a
 *  static residual (mode-acceleration) feedthrough in Du so that its static
 *  outputs are exact: hub and tip angle 1, tip deflection 0, no voltage.
 *
 *  The rig (docs/physics.md §17): every basis carries the tip payload, and
 *  theta carries I_b + I_payload as well. Kelvin-Voigt damping adds T
 *  times the beam's stiffness in the basis to D (T diag(w_i^2) for clamped
 *  and pinned bases, T (diag(w_i^2) - k_b Gamma Gamma^T) for spring-free
 *  ones); modal_damping zeta adds 2 zeta w_i to every modal coordinate
 *  (truncated models only: the exact solution has no such term). A
 *  compliant shaft adds one coordinate first: the motor-side angle theta_g
 *  (servo) or the shaft's twist theta_g - theta (the others), with J_m on
 *  it, the servo (or the input torque) and the hub damper acting on it;
 *  the basis of case 2, case 3 and servo is then that of the servo and
 *  shaft springs in series. A shaft needs Im > 0 (else M is singular:
 *  SLEW_ERR_ILLCOND). The armature inductance La makes the current a
 *  state of the closed loops (M, D, K then hold the mechanics only, the
 *  servo acting through the current on the encoder angle, also its
 *  damping: for case 2 and case 3 that differs from the paper's damper on
 *  theta); the torque-input open loops refuse La (SLEW_ERR_UNSUPPORTED:
 *  their voltage output would miss La di/dt). */
typedef enum {
    SLEW_MODEL_OPEN_CLAMPED, /**< Eq. 11, clamped-free modes, torque input */
    SLEW_MODEL_OPEN_PINNED,  /**< Eq. 11, pinned-free modes, torque input */
    SLEW_MODEL_CASE1,        /**< Eq. 19, clamped-free modes */
    SLEW_MODEL_CASE2,        /**< Eqs. 19, 26-28, spring-free modes */
    SLEW_MODEL_CASE3,        /**< Eq. 31, spring-free modes 2..N */
    SLEW_MODEL_SERVO,        /**< closed-loop eigenfunctions (docs/physics.md §9)
                                  with a static residual correction */
    SLEW_MODEL_OPEN_VOLTAGE, /**< the open-loop plant from the armature
                                  voltage [V]: open-pinned's coordinates
                                  with the back-emf damping N_g^2 Kt Kb /
                                  Ra on the hub and the current a state
                                  when La > 0 (for designing a controller
                                  of one's own: LQR, observers); its basis
                                  is the free beam's modes on the hub
                                  inertia, like servo's (docs/physics.md
                                  §17) */
    SLEW_MODEL_AUTO,         /**< the paper's case for this kL/EI */
    SLEW_MODEL_KIND_COUNT    /**< the number of kinds (every *_COUNT is the
                                  number of an enum's values) */
} slew_model_kind;

/** "open-clamped", "open-pinned", "case1", "case2", "case3", "servo",
 *  "auto". */
const char *slew_model_name(slew_model_kind kind);

/** Parses a name of slew_model_name(); SLEW_ERR_ARG if unknown. */
slew_status slew_model_parse(const char *name, slew_model_kind *kind);

/** 1 for the open loops (open-clamped, open-pinned: torque input;
 *  open-voltage: voltage input), whose input is not theta_ref; 0 for the
 *  closed loops and AUTO. */
int slew_model_is_open_loop(slew_model_kind kind);

/** Outputs of every model, in this order (rows of C); every model fills
 *  every row. "hub" is the encoder (motor-side) angle theta_g: with a
 *  compliant shaft it differs from the beam-root angle. Tip deflection is
 *  measured from the hub line (the tangent at the hub, u(L) - L u'(0)
 *  = sum (phi_i(L) - L Gamma_i) q_i): the one tip quantity that means the
 *  same in every model and in the exact solution; for case 1 (Gamma = 0) it
 *  is the paper's sum phi_i(L) q_i. Closed loop: e_a = Kp (theta_ref - hub)
 *  - Kv hub', i_a = (e_a - Kb N_g hub') / Ra, torque N_g Kt i_a (Du = Kp,
 *  Kp/Ra, N_g Kt Kp/Ra). Open loop (torque input tau): i_a = tau/(N_g Kt),
 *  e_a = Ra i_a + Kb N_g hub' (the voltage that produces tau), torque = tau.
 *  The hub rate hub' is theta' + sum Gamma_i q_i'. The root moment and the
 *  tip acceleration are rows of q'' (C from the rows of A, Du from Bu):
 *  the root moment is minus the rate of the beam's and payload's moment of
 *  momentum about the hub. */
typedef enum {
    SLEW_OUT_HUB_ANGLE,      /**< sensor angle theta + sum Gamma_i q_i [rad] */
    SLEW_OUT_TIP_DEFLECTION, /**< tip deflection from the hub line,
                                  u(L) - L u'(0) [m] */
    SLEW_OUT_TIP_ANGLE,      /**< tip position angle u(L)/L [rad] */
    SLEW_OUT_VOLTAGE,        /**< armature voltage e_a [V] */
    SLEW_OUT_CURRENT,        /**< armature current i_a [A] */
    SLEW_OUT_TORQUE,         /**< motor torque at the beam N_g Kt i_a [N m] */
    SLEW_OUT_ROOT_ANGLE,     /**< beam-root angle theta_r = u'(0) [rad] (the
                                  hub angle unless a shaft is compliant) */
    SLEW_OUT_ROOT_MOMENT,    /**< internal bending moment at the root
                                  EI (1 + T d/dt) u''(0) [N m], from the
                                  beam's moment of momentum (below) */
    SLEW_OUT_STRAIN,         /**< surface strain (h/2) u''(x_g) at the gauge
                                  [1]; 0 when the thickness h is 0 */
    SLEW_OUT_TIP_ACCELERATION, /**< d^2 u(L)/dt^2 [m/s^2] */
    SLEW_OUT_PAYLOAD_POSITION, /**< payload centre u(L) + c u'(L) [m] */
    SLEW_OUT_COUNT           /**< the number of outputs (rows of C) */
} slew_output;

/** "hub_angle", "tip_deflection", "tip_angle", "voltage", "current",
 *  "torque", "root_angle", "root_moment", "strain", "tip_acceleration",
 *  "payload_position". */
const char *slew_output_name(slew_output out);

/**
 * A truncated model. All arrays are owned by the model and read-only for
 * the caller. ndof x ndof matrices are column-major with leading dim ndof.
 */
typedef struct {
    slew_model_kind kind; /**< resolved: never SLEW_MODEL_AUTO */
    size_t modes;         /**< basis modes 1..modes requested */
    size_t ndof;          /**< length of q */
    size_t nstates;       /**< 2 ndof: x = [q; q'], or 2 ndof + 1 with the
                               armature inductance (La > 0, closed loops):
                               x = [q; q'; i_a] */
    int closed_loop;      /**< 1: input theta_ref [rad]; 0: torque [N m] */
    double *M, *D, *K;    /**< ndof x ndof, SI */
    double *B;            /**< ndof; with La > 0 the generalized force
                               per ampere of armature current (the input
                               theta_ref acts in the current's row of A) */
    double *A;            /**< nstates x nstates */
    double *Bu;           /**< nstates */
    double *C;            /**< SLEW_OUT_COUNT x nstates */
    double *Du;           /**< SLEW_OUT_COUNT */
    double rcond_M;       /**< reciprocal 1-norm condition number of M
                               scaled to a unit diagonal (units-free) */
    slew_system system;   /**< the system it was built from */
    slew_derived derived; /**< its derived quantities */
} slew_model;

/** Reciprocal condition number of M below which a model is refused with
 *  SLEW_ERR_ILLCOND (the paper's case-3 limit). */
#define SLEW_RCOND_MIN 1e-12

/** Largest number of basis modes a model accepts (A is 2N+2 square). */
#define SLEW_MODEL_MAX_MODES ((size_t)400)

/** Largest kL/EI for case1/case2/case3 (SLEW_ERR_RANGE above): their theta
 *  pole sqrt(k/(I_b + J)) then lies so far above the beam's that double
 *  precision erodes the flexible poles (measured: 1e-11 relative at 1e12,
 *  1e-6 at 1e29, lost at 1e150). servo, the open loops and the exact
 *  solution have no such limit. */
#define SLEW_MODEL_RATIO_MAX 1e12

/**
 * Builds model `kind` with `modes` basis modes (1..SLEW_MODEL_MAX_MODES, else
 * SLEW_ERR_ARG / SLEW_ERR_RANGE) for sys. *rcond (if not NULL) receives M's
 * reciprocal condition number (NaN if M was never formed). On
 * SLEW_ERR_ILLCOND (rcond < SLEW_RCOND_MIN or M not positive definite:
 * case 2 as kL/EI -> 0 with no motor inertia, Eq. 30) *out is NULL.
 * SLEW_ERR_UNSUPPORTED for SERVO without position feedback (Kp = 0): its
 * closed-loop modes then include a rigid-body mode (w = 0) and theta_ref
 * does not act; and for a system feature outside SLEW_MODEL_FEATURES.
 * Kv of either sign builds: an unstable loop (b_v < 0) is a model with
 * growing poles, not an error. SLEW_ERR_RANGE if a matrix would hold an
 * inf or NaN (the system's scales overflow when combined); a model
 * returned is finite. Errors of slew_system_derive are passed on.
 */
slew_status slew_model_create(const slew_system *sys, slew_model_kind kind,
                              size_t modes, slew_model **out, double *rcond);

/** Releases a model and nulls *m. NULL and *m == NULL are fine. */
void slew_model_free(slew_model **m);

/** Name of state i ("theta", "q1", ..., "theta_dot", "q1_dot", ...) into
 *  buf; q numbers are basis mode numbers (case 3 starts at "q2"). */
slew_status slew_model_state_name(const slew_model *m, size_t i, char *buf,
                                  size_t len);

/**
 * Centripetal stiffening (docs/physics.md §19): the ndof x ndof matrix G
 * (column-major, symmetric) such that the beam slewing at the rate Omega
 * [rad/s] has the stiffness K + Omega^2 G in the coordinates of m (so
 * M q'' + D q' + (K + Omega^2 G) q = B u): the geometric stiffness of the
 * centrifugal tension rho Omega^2 (L^2 - x^2)/2 + m Omega^2 (L + c) minus
 * the in-plane softening of beam and payload, both acting on the beam's
 * deflection from the root tangent, u = w - x w'(0). G per Omega^2 is
 * dimensionless (q in sqrt(kg) m). Rows and columns of the rigid rotation
 * theta and of a shaft coordinate are exactly zero (the energy does not
 * change under a rigid rotation); every other entry is in the modal block.
 * With clamped-free modes G_ii = K_i - 1, the Southwell coefficients of
 * in-plane bending (K_1 = 1.19334): at constant Omega the first frequency
 * of the hub-held beam rises as w^2 = w_0^2 + (K_1 - 1) Omega^2 to first
 * order. The nonlinear simulation adds Omega^2 G q with Omega the root
 * angle's rate (slew sim --stiffening). Allocates (the basis modes again
 * and quadrature scratch; about 0.3 s at 400 modes). SLEW_ERR_ARG for NULL
 * m or G, SLEW_ERR_RANGE should an entry not be finite.
 */
slew_status slew_model_spin_stiffness(const slew_model *m, double *G);

/**
 * The state matrix of m linearized about a steady slew at the constant
 * rate `rate` [rad/s] (finite, either sign): m->A with the stiffness
 * K + rate^2 G (slew_model_spin_stiffness), i.e. the rows of q'' less
 * M^-1 rate^2 G q, into A (nstates x nstates). Its eigenvalues are the
 * poles of small motions about the slew (slew poles --spin); m itself is
 * not changed (C and Du keep the model at rest). Allocates. SLEW_ERR_ARG
 * for NULL m or A or a rate that is not finite, SLEW_ERR_RANGE if an entry
 * overflows.
 */
slew_status slew_model_spin_state(const slew_model *m, double rate, double *A);

/* ------------------------------------------------------------------------ */
/** @name Poles                                                              */
/* ------------------------------------------------------------------------ */

/** One pole in rad/s. For a conjugate pair only the member with im > 0. */
typedef struct {
    double re;   /**< real part [rad/s] */
    double im;   /**< imaginary part [rad/s], >= 0 */
    double wn;   /**< natural frequency |p| [rad/s] */
    double zeta; /**< damping ratio -re/wn (1 for p = 0 by convention) */
} slew_pole;

/**
 * Eigenvalues of m->A (LAPACK, balanced QR), one entry per conjugate
 * pair and per real pole, sorted by wn (then zeta), into poles (room for
 * m->nstates entries); *count receives the number written. A zero column
 * of A (the rigid mode of an open loop, or of a loop with Kp = 0) is
 * deflated exactly as a pole at 0. A real part within the eigenvalue's own
 * error bound (4 eps ||A_bal|| / rconde) is returned as exactly 0, so that
 * an undamped mode reads as marginal (re == 0), never as a spurious growth.
 */
slew_status slew_model_poles(const slew_model *m, slew_pole *poles,
                             size_t *count);

/** The pole re + i im [rad/s] with its wn and zeta (zeta = +0 for re = 0,
 *  1 for the pole at 0). */
slew_pole slew_pole_make(double re, double im);

/** Hz = rad/s / (2 pi). */
#define SLEW_HZ(w) ((w) / 6.283185307179586476925286766559)

/* ------------------------------------------------------------------------ */
/** @name Frequency responses of truncated models                            */
/* ------------------------------------------------------------------------ */

/** H(i w) = C (i w - A)^-1 Bu + Du for one output at n frequencies w
 *  [rad/s] (finite; w = 0 gives the static gain) into H, in the output's
 *  unit per unit input (per rad of theta_ref, or per N m of torque).
 *  Computed from the second-order form (K - w^2 M + i w D) Q = B (one
 *  complex LU per frequency, buffers allocated once per call), or for a
 *  model with the armature current (nstates = 2 ndof + 1) from
 *  (i w - A) x = Bu.
 *  SLEW_ERR_RANGE if some i w is a pole (w = 0 for an open loop: its rigid
 *  mode; an undamped mode's frequency); H[0..k-1] are then valid up to the
 *  failing frequency k. */
slew_status slew_model_freqresp(const slew_model *m, slew_output out,
                                const double *w, size_t n, double complex *H);

/* ------------------------------------------------------------------------ */
/** @name The exact closed loop (docs/physics.md §11-§12)                   */
/* ------------------------------------------------------------------------ */

/** Nondimensional parameters of the exact closed loop (docs/physics.md §1). */
typedef struct {
    double ratio;       /**< kappa = kL/EI, >= 0, finite */
    double hub_inertia; /**< j = J / (rho L^3), >= 0, finite */
    double damping;     /**< b = b_v L / (EI tau0), >= 0, finite */
} slew_exact_nd;

/** The nondimensional parameters of sys (checks sys first). */
slew_status slew_exact_params(const slew_system *sys, slew_exact_nd *p);

/** What the guaranteed root count saw. */
typedef struct {
    double radius;  /**< radius of the counting circle |s| = radius
                         (nondimensional, s tau0) */
    size_t zeros;   /**< roots of F inside it, with multiplicity, from the
                         argument principle */
    size_t entries; /**< pole entries (conjugate pair or real pole, the
                         double root s = 0 of kappa = b = 0 once) inside */
    size_t samples; /**< evaluations of F on the contour */
} slew_exact_count;

/**
 * The first n >= 1 exact closed-loop roots s (nondimensional, s tau0) of
 * F(s) = kappa(s) N - P, one per conjugate pair (Im s > 0) and per real
 * root, sorted by |s|, into s[0..n-1] (cap >= n). *found receives the
 * number written. The count is certified by the argument principle on a
 * circle enclosing exactly the roots returned plus none other
 * (SLEW_ERR_ROOT_COUNT if the roots found do not add up); it is described
 * in *count (may be NULL). Relative accuracy about 1e-13 in s (so damping
 * ratios far below 1e-13 are not resolved). The double root s = 0 (kappa
 * = b = 0, the rigid mode) is returned once; with b = 0 every root is
 * exactly on the imaginary axis. Allocates nothing for lists up to about
 * 480 roots unless the fast search fails its count and the fallback search
 * (a grid of Newton starts) runs; n <= 100000 (0.5 s; SLEW_ERR_RANGE
 * above, as for ratio and hub_inertia outside the bounds of
 * slew_bc_check).
 */
slew_status slew_exact_roots_nd(const slew_exact_nd *p, size_t n,
                                double complex *s, size_t cap, size_t *found,
                                slew_exact_count *count);

/** Every root with |s| < bound (finite, > 0) as slew_exact_roots_nd does
 *  for the first n, at most cap of them (SLEW_ERR_RANGE if there are more,
 *  or if the bound holds more than about 100000 roots). */
slew_status slew_exact_roots_below_nd(const slew_exact_nd *p, double bound,
                                      double complex *s, size_t cap,
                                      size_t *found, slew_exact_count *count);

/**
 * The first n exact closed-loop poles of the distributed system sys (roots
 * of F(s) = kappa(s) N - P, docs/physics.md §11), one entry per conjugate pair
 * and per real pole, sorted by wn [rad/s], into poles[0..n-1]. The roots
 * are counted with a guaranteed count (argument principle) over the region
 * searched; *counted (if not NULL) receives the number of pole entries in
 * that region, which equals the number of roots found there (else
 * SLEW_ERR_ROOT_COUNT). n <= 100000.
 */
slew_status slew_exact_poles(const slew_system *sys, size_t n,
                             slew_pole *poles, size_t *counted);

/**
 * Every exact pole with wn < wmax [rad/s] into poles (room for cap
 * entries; SLEW_ERR_RANGE if more), *n receives how many; *counted as for
 * slew_exact_poles.
 */
slew_status slew_exact_poles_below(const slew_system *sys, double wmax,
                                   slew_pole *poles, size_t cap, size_t *n,
                                   size_t *counted);

/**
 * Exact frequency response of output `out` per unit theta_ref at n
 * frequencies w [rad/s] into H: hub angle, tip angle and tip deflection
 * (in m/rad), voltage (V/rad), current (A/rad), torque (N m/rad). Stable at
 * any w (everything is scaled by cosh(beta); small-beta cancellations use
 * series). Negative w gives the conjugate. kappa = 0 (no servo) gives
 * H = 0 for the angles (theta_ref does nothing). No allocation.
 */
slew_status slew_exact_freqresp(const slew_system *sys, slew_output out,
                                const double *w, size_t n, double complex *H);

/**
 * Nondimensional exact responses at s = i w (w = w_SI tau0):
 * h[0] = H_hub, h[1] = H_tip (u(L)/L), h[2] = H_tip - H_hub, h[3] =
 * 1 - H_hub, each computed without cancellation.
 */
void slew_exact_response_nd(const slew_exact_nd *p, double w,
                            double complex h[4]);

/**
 * F(s) / (e^{(1 -+ i) beta} / 4), the characteristic function scaled so
 * that it never overflows (beta = sqrt(-i s) on the principal branch, the
 * sign follows Im beta); *log_scale receives log of the scale divided out,
 * so that F = result * exp(*log_scale). For tests and diagnostics.
 */
double complex slew_exact_charfn_nd(const slew_exact_nd *p, double complex s,
                                    double complex *log_scale);

/* ------------------------------------------------------------------------ */
/** @name Compare truncated models with the exact solution                   */
/* ------------------------------------------------------------------------ */

/** One model at one mode count against the exact solution. */
typedef struct {
    slew_model_kind kind;   /**< resolved model (never AUTO) */
    size_t modes;           /**< basis modes */
    slew_status status;     /**< SLEW_OK, or why it could not be built
                                 (e.g. SLEW_ERR_ILLCOND) */
    double rcond;           /**< reciprocal condition number of M */
    size_t npoles;          /**< exact poles it should resolve (entries of
                                 pole_rel_errors) */
    double *pole_rel_errors; /**< |p - p_i| / |p_i|, p its pole nearest to
                                  exact pole p_i (for p_i = 0: |p| tau0) */
    double *exact_wn;   /**< npoles: wn of the exact pole p_i behind each
                             error [rad/s] (open loops: of the kL/EI = 0
                             system) */
    double hub_error;   /**< max |H_model - H_exact| / max |H_exact| of the
                             hub angle over the band (NAN: not compared) */
    double tip_error;   /**< the same for the tip angle */
    double hub_dc_error; /**< |H_model - H_exact| of the hub angle at
                              w -> 0 (the exact one is 1): the static error
                              the H-infinity measure hides behind the
                              resonance peaks (NAN: not compared) */
    double tip_dc_error; /**< the same for the tip angle (exact: 1) */
    double band;        /**< top of the band [rad/s] */
    double undamped_at; /**< > 0: an undamped model resonance [rad/s] in
                             the band where the exact one is damped, which
                             makes the response errors INFINITY */
} slew_compare_row;

/** The whole comparison (owned; slew_compare_free). */
typedef struct {
    size_t nexact;          /**< exact closed-loop poles listed */
    slew_pole *exact;       /**< first nexact exact poles [rad/s] */
    size_t counted;         /**< certified count of the exact roots */
    size_t nrows;
    slew_compare_row *rows;
} slew_compare;

/**
 * Compares each model of kinds[0..nkinds-1] for every mode count in
 * modes_lo..modes_hi with the exact solution of sys. Open-loop models
 * are compared on poles only, against the exact system with kappa = 0 and
 * the model's own hub damping. A model that cannot be built gets a row
 * with its status; only a failure of the exact solution fails the call.
 */
slew_status slew_compare_create(const slew_system *sys,
                             const slew_model_kind *kinds, size_t nkinds,
                             size_t modes_lo, size_t modes_hi,
                             slew_compare **out);

/** Releases a comparison and nulls *c. */
void slew_compare_free(slew_compare **c);

/** Worst relative error of a model's first two poles against the exact
 *  ones for sys with its kL/EI replaced by ratio (same j and b; the servo
 *  gain Kp is what changes). *err2 receives it; the status of the model
 *  build is returned (SLEW_ERR_ILLCOND etc. are not errors of the map). */
slew_status slew_compare_first_two(const slew_system *sys, double ratio,
                                   slew_model_kind kind, size_t modes,
                                   double *err2);

/* ------------------------------------------------------------------------ */
/** @name Time simulation                                                    */
/* ------------------------------------------------------------------------ */

/*
 * Maneuvers are reference profiles u(t) (theta_ref [rad] for closed-loop
 * models, motor torque [N m] for the open-loop ones) applied from t = 0.
 * The model is discretized once with the matrix exponential (SLICOT MB05OD,
 * Pade with scaling and squaring) of an augmented matrix, so the samples
 * x_k = x(k dt) carry no integration error. Between samples the input is
 * held by its cubic Hermite interpolant from the profile's exact value and
 * rate (a "third-order hold"): exact for step, ramp and free responses,
 * and within dt^4 max|u''''| / 384 of the smooth profiles (see
 * slew_sim_info.hold_error). The profile's end t = duration is a
 * breakpoint: when it falls between samples, that step is split there.
 */

/** Reference profiles (tau = t / duration). Each is 0 for t < 0. */
typedef enum {
    SLEW_PROFILE_STEP,      /**< angle for t >= 0 (duration unused) */
    SLEW_PROFILE_RAMP,      /**< angle tau, then held: ramp-and-hold */
    SLEW_PROFILE_CYCLOIDAL, /**< angle (tau - sin(2 pi tau) / (2 pi)), held;
                                 rest-to-rest, zero acceleration at ends */
    SLEW_PROFILE_QUINTIC,   /**< angle (10 tau^3 - 15 tau^4 + 6 tau^5),
                                 held: minimum jerk, rest-to-rest */
    SLEW_PROFILE_SINE,      /**< angle sin(2 pi tau) for all t >= 0:
                                 period `duration` (frequency checks) */
    SLEW_PROFILE_FREE,      /**< zero input: free response from x0 */
    SLEW_PROFILE_KIND_COUNT /**< the number of kinds */
} slew_profile_kind;

/** "step", "ramp", "cycloidal", "quintic", "sine", "free". */
const char *slew_profile_name(slew_profile_kind kind);

/** Parses a name of slew_profile_name(); SLEW_ERR_ARG if unknown. */
slew_status slew_profile_parse(const char *name, slew_profile_kind *kind);

/** A reference profile. */
typedef struct {
    slew_profile_kind kind;
    double angle;    /**< final value (amplitude for SINE): rad, or N m for
                          open-loop models; finite */
    double duration; /**< maneuver time (period for SINE) [s], > 0 and
                          finite; unused by STEP and FREE */
} slew_profile;

/** SLEW_OK if p is a valid profile, SLEW_ERR_ARG otherwise;
 *  SLEW_ERR_RANGE when the duration is so short that the profile's rates
 *  (up to |angle| (2 pi)^4 / duration^4) overflow. */
slew_status slew_profile_check(const slew_profile *p);

/**
 * Value, rate and acceleration of the profile at t [s] into d[0..2], and
 * the third derivative into d[3]. At the breakpoints t = 0 and
 * t = duration, side < 0 takes the limit from the left, side >= 0 from the
 * right (a step at t = 0 is angle from the right, 0 from the left).
 */
void slew_profile_eval(const slew_profile *p, double t, int side,
                       double d[4]);

/** Largest |u''''| over t >= 0 away from breakpoints (input units / s^4):
 *  the hold error is at most dt^4 times this over 384. 0 for step, ramp,
 *  free. */
double slew_profile_max_d4(const slew_profile *p);

/** Steady state x of m for a constant input u: A x = -Bu u (LAPACK).
 *  SLEW_ERR_ILLCOND if A is singular (a rigid-body mode), x[nstates]. */
slew_status slew_model_equilibrium(const slew_model *m, double u, double *x);

/** How the discrete system is stepped. */
typedef enum {
    SLEW_SIM_AUTO,  /**< modal when well conditioned, else dense */
    SLEW_SIM_DENSE, /**< x+ = Phi x + ...: O(n^2) per step, always valid */
    SLEW_SIM_MODAL  /**< real block-diagonal (2x2 blocks) coordinates:
                         O(n) per step; SLEW_ERR_ILLCOND if the eigenvector
                         matrix is ill-conditioned */
} slew_sim_form;

/** Reciprocal condition number of the eigenvector matrix below which
 *  SLEW_SIM_AUTO steps the dense form (modal rounding error grows like
 *  eps / rcond). */
#define SLEW_SIM_RCOND_MODAL 1e-6

/** What the discretization found. */
typedef struct {
    int modal;            /**< 1 when stepping in modal coordinates */
    double rcond_modal;   /**< reciprocal 1-norm condition number of the
                               row-equilibrated eigenvector matrix (0 if
                               not computed or defective) */
    int expm_digits;      /**< MB05OD's (pessimistic) lower bound on the
                               accurate digits of exp(A dt) */
    double hold_error;    /**< bound on |u - held u| (input units) */
    double w_max;         /**< largest |eigenvalue| of A [rad/s] */
    double w_min;         /**< smallest nonzero |eigenvalue| of A [rad/s] */
    double nyquist_ratio; /**< w_max dt / pi: > 1 means the output samples
                               alias the fastest mode (still exact) */
    size_t breakpoint;    /**< step split at t = duration (SIZE_MAX if
                               none) */
} slew_sim_info;

/** A discretized maneuver of one model (opaque; holds copies). */
typedef struct slew_sim slew_sim;

/**
 * Discretizes m at output step dt [s] > 0 for profile p, starting from
 * state x0 (nstates values, NULL = rest). Allocates everything the steps
 * need; slew_sim_run then allocates nothing. The model may be freed after
 * this call. SLEW_ERR_RANGE if dt * |A| overflows the exponential, if the
 * hold error bound overflows (dt far beyond the profile's duration) or for
 * a profile that slew_profile_check refuses with SLEW_ERR_RANGE.
 */
slew_status slew_sim_create(const slew_model *m, const slew_profile *p,
                            double dt, const double *x0, slew_sim_form form,
                            slew_sim **out);

/** Largest number of copies of a shaped profile. */
#define SLEW_SIM_MAX_COPIES ((size_t)1024)

/**
 * slew_sim_create for the shaped profile sum_c scale[c] p(t - shift[c])
 * (input shaping: c = 0..ncopies-1, 0 <= shift[0] <= shift[1] <= ...,
 * finite scales; at most SLEW_SIM_MAX_COPIES). Every copy's start and end
 * is a breakpoint: one that falls between samples splits its step into
 * substeps with their own maps, one within 1e-9 dt of a sample is moved
 * onto it, so the samples stay exact. hold_error scales with sum |scale|.
 * info.breakpoint is the first split step. slew_sim_create is this with
 * one copy (shift 0, scale 1).
 */
slew_status slew_sim_create_shaped(const slew_model *m, const slew_profile *p,
                                   const double *shift, const double *scale,
                                   size_t ncopies, double dt,
                                   const double *x0, slew_sim_form form,
                                   slew_sim **out);

/** Releases a simulation and nulls *s. NULL and *s == NULL are fine. */
void slew_sim_free(slew_sim **s);

/** Discretization facts (valid after slew_sim_create). */
void slew_sim_get_info(const slew_sim *s, slew_sim_info *info);

/** States (nstates) of the model simulated. */
size_t slew_sim_nstates(const slew_sim *s);

/**
 * Produces the next nrows samples k = K .. K + nrows - 1 (K = samples
 * produced so far; the first is k = 0, t = 0): t[r] = k dt (computed as
 * k * dt, never accumulated), u[r] = input at t_k, y[r * SLEW_OUT_COUNT +
 * o] = output o (C x + Du u), x[r * nstates + i] = state i. Any of t, u, y,
 * x may be NULL. No allocation: call repeatedly to stream.
 */
slew_status slew_sim_run(slew_sim *s, size_t nrows, double *t, double *u,
                         double *y, double *x);

/** Back to sample 0 with a new initial state x0 (NULL = rest). */
slew_status slew_sim_reset(slew_sim *s, const double *x0);

/** Back to sample 0 with the current initial state (the one given to
 *  slew_sim_create or the last slew_sim_reset): replays the same run. */
void slew_sim_rewind(slew_sim *s);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_H */
