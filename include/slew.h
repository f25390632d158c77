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
 *    negative code on failure. The library never prints, exits or aborts.
 *  - Public structs carry SI units unless a field says "nondimensional".
 *  - Matrices are flat, column-major double arrays (LAPACK layout); the
 *    leading dimension equals the row count unless stated.
 *  - Inputs are const and copied; outputs go to caller-owned buffers whose
 *    sizes are stated. Objects returned through `**out` are owned by the
 *    caller and released with the matching `_free(&obj)`, which nulls the
 *    pointer.
 *  - Hot paths (root solves, mode evaluation, time steps) never allocate.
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
    X(SLEW_ERR_COUNT, -7, "root count check failed")                          \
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
} slew_bc;

/** Largest number of modes any call accepts. */
#define SLEW_MAX_MODES ((size_t)1000000)

/** SLEW_OK when bc is a valid condition, SLEW_ERR_ARG otherwise. */
slew_status slew_bc_check(const slew_bc *bc);

/**
 * The first n eigenvalues beta_i = a_i L (ascending, each once) of the beam
 * with hub condition bc and a free tip, into beta[0..n-1].
 * Roots are bracketed and counted, and solved to full double precision.
 * No allocation.
 */
slew_status slew_eigen_roots(const slew_bc *bc, size_t n, double *beta);

/* ------------------------------------------------------------------------ */
/** @name Mode shapes and modal quantities (nondimensional)                  */
/* ------------------------------------------------------------------------ */

/**
 * One mass-normalized mode: int_0^1 phi^2 dxi (+ j phi'(0)^2) = 1, sign
 * chosen so that phi(1) > 0. Fields up to `inertia` are public results;
 * `coef_` and `kind_` are private to the evaluator.
 */
typedef struct {
    double beta;    /**< eigenvalue a L */
    double omega;   /**< beta^2: natural frequency in units of 1/tau0 */
    double slope0;  /**< phi'(0): the paper's Gamma_i (nondimensional) */
    double tip;     /**< phi(1) */
    double inertia; /**< int_0^1 xi phi dxi: modal inertia I_i */
    double coef_[8];
    int kind_;
} slew_mode;

/** The first n modes for bc into modes[0..n-1] (roots, shapes, modal
 *  quantities from closed forms, no quadrature). No allocation. */
slew_status slew_modes(const slew_bc *bc, size_t n, slew_mode *modes);

/** phi(xi) and its first three derivatives with respect to xi into
 *  d[0..3]. Accurate for every mode number (no cancelling cosh/sinh). */
void slew_mode_eval(const slew_mode *mode, double xi, double d[4]);

/** phi at np points xi[0..np-1] into phi[0..np-1] (fast path, no
 *  derivatives). */
void slew_mode_eval_many(const slew_mode *mode, const double *xi, size_t np,
                         double *phi);

/* ------------------------------------------------------------------------ */
/** @name Physical system and derived quantities (SI)                       */
/* ------------------------------------------------------------------------ */

/** The hardware, in SI units. */
typedef struct {
    double length;      /**< beam length L [m], > 0 */
    double EI;          /**< flexural rigidity [N m^2], > 0 */
    double rho;         /**< mass per unit length [kg/m], > 0 */
    double Kt;          /**< motor torque constant [N m/A], >= 0 */
    double Kb;          /**< back-emf constant [V s/rad], >= 0 */
    double Ra;          /**< armature resistance [ohm], > 0 */
    double Im;          /**< rotor inertia [kg m^2], >= 0 */
    double cv;          /**< bearing friction [N m s/rad], >= 0 */
    double gear_ratio;  /**< N_g, > 0 */
    double hub_inertia; /**< inertia added at the slewing axis [kg m^2] */
    double Kp;          /**< position gain [V/rad], >= 0 */
    double Kv;          /**< velocity gain [V s/rad], >= 0 */
} slew_system;

/** The embedded default system: a direct-drive rig with kL/EI = 1
 *  (documented in the README). */
void slew_system_default(slew_system *sys);

/** SLEW_OK if every field is finite and physical; otherwise SLEW_ERR_ARG
 *  and, if bad_field is not NULL, the offending field's name. */
slew_status slew_system_check(const slew_system *sys, const char **bad_field);

/** Quantities derived from a system (physics notes §1). */
typedef struct {
    double k;              /**< servo stiffness N_g Kt Kp / Ra [N m/rad] */
    double b_v;            /**< hub damper [N m s/rad] */
    double J;              /**< Im N_g^2 + hub inertia [kg m^2] */
    double I_b;            /**< rigid-beam inertia rho L^3 / 3 [kg m^2] */
    double ratio;          /**< kappa = kL/EI (nondimensional) */
    double hub_inertia_nd; /**< j = J / (rho L^3) (nondimensional) */
    double damping_nd;     /**< b = b_v L / (EI tau0) (nondimensional) */
    double tau0;           /**< time unit L^2 sqrt(rho/EI) [s] */
    int paper_case;        /**< 1: kappa > 10, 2: 1 <= kappa <= 10, 3: < 1 */
} slew_derived;

/** Derived quantities; checks sys first. */
slew_status slew_system_derive(const slew_system *sys, slew_derived *out);

/** The paper's case (1, 2 or 3) for a compliance ratio kappa. */
int slew_paper_case(double ratio);

/* ------------------------------------------------------------------------ */
/** @name Models M q'' + D q' + K q = B u and their state space             */
/* ------------------------------------------------------------------------ */

/** Which truncated model. */
typedef enum {
    SLEW_MODEL_OPEN_CLAMPED, /**< Eq. 11, clamped-free modes, torque input */
    SLEW_MODEL_OPEN_PINNED,  /**< Eq. 11, pinned-free modes, torque input */
    SLEW_MODEL_CASE1,        /**< Eq. 19, clamped-free modes */
    SLEW_MODEL_CASE2,        /**< Eqs. 19, 26-28, spring-free modes */
    SLEW_MODEL_CASE3,        /**< Eq. 31, spring-free modes 2..N */
    SLEW_MODEL_SERVO,        /**< closed-loop eigenfunctions (notes §6) */
    SLEW_MODEL_AUTO,         /**< the paper's case for this kL/EI */
    SLEW_MODEL_COUNT_
} slew_model_kind;

/** "open-clamped", "open-pinned", "case1", "case2", "case3", "servo",
 *  "auto". */
const char *slew_model_name(slew_model_kind kind);

/** Parses a name of slew_model_name(); SLEW_ERR_ARG if unknown. */
slew_status slew_model_parse(const char *name, slew_model_kind *kind);

/** Outputs of every model, in this order (rows of C). */
typedef enum {
    SLEW_OUT_HUB_ANGLE,      /**< sensor angle theta + sum Gamma_i q_i [rad] */
    SLEW_OUT_TIP_DEFLECTION, /**< tip deflection from the hub line,
                                  u(L) - L u'(0) [m] */
    SLEW_OUT_TIP_ANGLE,      /**< tip position angle u(L)/L [rad] */
    SLEW_OUT_VOLTAGE,        /**< armature voltage e_a [V] */
    SLEW_OUT_CURRENT,        /**< armature current i_a [A] */
    SLEW_OUT_TORQUE,         /**< motor torque at the beam N_g Kt i_a [N m] */
    SLEW_OUT_COUNT
} slew_output;

/** "hub_angle", "tip_deflection", "tip_angle", "voltage", "current",
 *  "torque". */
const char *slew_output_name(slew_output out);

/**
 * A truncated model. All arrays are owned by the model and read-only for
 * the caller. ndof x ndof matrices are column-major with leading dim ndof.
 */
typedef struct {
    slew_model_kind kind; /**< resolved: never SLEW_MODEL_AUTO */
    size_t modes;         /**< basis modes 1..modes requested */
    size_t ndof;          /**< length of q */
    size_t nstates;       /**< 2 ndof: x = [q; q'] */
    int closed_loop;      /**< 1: input theta_ref [rad]; 0: torque [N m] */
    double *M, *D, *K;    /**< ndof x ndof, SI */
    double *B;            /**< ndof */
    double *A;            /**< nstates x nstates */
    double *Bu;           /**< nstates */
    double *C;            /**< SLEW_OUT_COUNT x nstates */
    double *Du;           /**< SLEW_OUT_COUNT */
    double rcond_M;       /**< reciprocal 1-norm condition number of M */
    slew_system system;   /**< the system it was built from */
    slew_derived derived; /**< its derived quantities */
} slew_model;

/** Reciprocal condition number of M below which a model is refused with
 *  SLEW_ERR_ILLCOND (the paper's case-3 limit). */
#define SLEW_RCOND_MIN 1e-12

/**
 * Builds model `kind` with `modes` basis modes for sys. On
 * SLEW_ERR_ILLCOND, *rcond (if not NULL) holds M's reciprocal condition
 * number and *out is NULL.
 */
slew_status slew_model_create(const slew_system *sys, slew_model_kind kind,
                              size_t modes, slew_model **out, double *rcond);

/** Releases a model and nulls *m. NULL and *m == NULL are fine. */
void slew_model_free(slew_model **m);

/** Name of state i ("theta", "q1", ..., "theta_dot", "q1_dot", ...) into
 *  buf. */
slew_status slew_model_state_name(const slew_model *m, size_t i, char *buf,
                                  size_t len);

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
 * Eigenvalues of m->A (LAPACK dgeev), one entry per conjugate pair and per
 * real pole, sorted by wn, into poles (room for m->nstates entries);
 * *count receives the number written.
 */
slew_status slew_model_poles(const slew_model *m, slew_pole *poles,
                             size_t *count);

/** Hz = rad/s / (2 pi). */
#define SLEW_HZ(w) ((w) / 6.283185307179586476925286766559)

/* ------------------------------------------------------------------------ */
/** @name Frequency responses of truncated models                            */
/* ------------------------------------------------------------------------ */

/** H(i w) = C (i w - A)^-1 Bu + Du for one output at n frequencies w
 *  [rad/s] into H. */
slew_status slew_model_freqresp(const slew_model *m, slew_output out,
                                const double *w, size_t n, double complex *H);

/* ------------------------------------------------------------------------ */
/** @name The exact closed loop (physics notes §5)                           */
/* ------------------------------------------------------------------------ */

/**
 * The first n exact closed-loop poles of the distributed system sys (roots
 * of F(s) = kappa(s) N - P, physics notes §5), one entry per conjugate pair
 * and per real pole, sorted by wn [rad/s], into poles[0..n-1]. The roots
 * are counted with a guaranteed count (argument principle) over the region
 * searched; *counted (if not NULL) receives that count, which equals the
 * number of roots found there (else SLEW_ERR_COUNT).
 */
slew_status slew_exact_poles(const slew_system *sys, size_t n,
                             slew_pole *poles, size_t *counted);

/**
 * Exact frequency response of output `out` per unit theta_ref at n
 * frequencies w [rad/s] into H: hub angle, tip angle and tip deflection
 * (in m/rad), voltage (V/rad), current (A/rad), torque (N m/rad). Stable at
 * any w.
 */
slew_status slew_exact_freqresp(const slew_system *sys, slew_output out,
                                const double *w, size_t n, double complex *H);

/* ------------------------------------------------------------------------ */
/** @name Time simulation                                                    */
/* ------------------------------------------------------------------------ */

/* (section owned by sim.c) */

/* ------------------------------------------------------------------------ */
/** @name Input and output                                                   */
/* ------------------------------------------------------------------------ */

/**
 * Reads a system INI file (sections [beam] [motor] [gear] [hub] [servo],
 * SI units, `#` comments; see the README). Fields not in the file keep the
 * defaults of slew_system_default() only where the key is optional. On
 * failure returns SLEW_ERR_PARSE / SLEW_ERR_IO / SLEW_ERR_ARG and writes one
 * line "FILE:LINE: [section] key: problem" into msg.
 */
slew_status slew_system_load(const char *path, slew_system *sys, char *msg,
                             size_t msglen);

/** Writes M, D, K, B, A, Bu, C, Du (same names) to a MATLAB v5 file with
 *  libmatio, through a temporary file renamed into place. */
slew_status slew_model_write_mat(const slew_model *m, const char *path);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_H */
