/* The step response of a system file (libslew_io and libslew).
 *
 * Loads a system (INI, SI units: beam, motor, gear, hub, servo; see
 * examples/README.md), builds the servo model (the closed loop's own
 * eigenfunctions with a static correction: the library's most accurate
 * truncated model, 5 modes) and simulates a slew of 1 rad: a step of the
 * reference theta_ref, or a rest-to-rest profile that takes it from 0 to
 * 1 rad in DURATION seconds (cycloidal: zero rate and acceleration at both
 * ends). The simulator is exact for the model (a matrix exponential of the
 * sampled system, not an ODE integrator), so the sample step only sets
 * where the output is seen.
 *
 * Usage: step_response SYSTEM.ini [PROFILE [DURATION]]
 *   PROFILE step (default), ramp, cycloidal or quintic; DURATION in s,
 *   default 0.5. Prints every 50th sample at dt = 1 ms up to t = 2 DURATION:
 *   t [s], theta_ref [rad], hub angle [rad], tip deflection [m] (from the
 *   hub line), motor voltage [V].
 *
 * Build: cc step_response.c $(pkg-config --cflags --libs slew_io) */
#include <stdio.h>
#include <stdlib.h>

#include <slew.h>
#include <slew_io.h>

#define DT 1e-3           /* output sample step [s] */
#define EVERY 50          /* print every EVERY-th sample */
#define MODES 5           /* basis modes of the model */
#define MAX_DURATION 60.0 /* [s], keeps the output short */

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 4) {
        fprintf(stderr, "usage: step_response SYSTEM.ini [PROFILE [DURATION]]\n");
        return 2;
    }
    slew_profile profile = {SLEW_PROFILE_STEP, 1.0, 0.5};
    if (argc > 2 && slew_profile_parse(argv[2], &profile.kind) != SLEW_OK) {
        fprintf(stderr, "step_response: unknown profile %s\n", argv[2]);
        return 2;
    }
    if (argc > 3) {
        char *end;
        profile.duration = strtod(argv[3], &end);
        if (end == argv[3] || *end != '\0' || !(profile.duration > 0) ||
            profile.duration > MAX_DURATION) {
            fprintf(stderr, "step_response: DURATION must be in (0, %g] s\n",
                    MAX_DURATION);
            return 2;
        }
    }

    /* 1. The hardware, from the file. On failure msg says where and why
     *    ("FILE:LINE: [section] key: problem"). */
    slew_system sys;
    char msg[256];
    if (slew_system_load(argv[1], &sys, msg, sizeof msg) != SLEW_OK) {
        fprintf(stderr, "step_response: %s\n", msg);
        return 2;
    }

    /* 2. The truncated model; its input is theta_ref [rad]. */
    slew_model *model = NULL;
    slew_status st = slew_model_create(&sys, SLEW_MODEL_SERVO, MODES, &model,
                                       NULL);
    if (st != SLEW_OK) {
        fprintf(stderr, "step_response: model: %s\n", slew_status_str(st));
        return 1;
    }
    printf("# kL/EI = %.6g, servo model, %d modes, %s of %g rad\n",
           model->derived.ratio, MODES, slew_profile_name(profile.kind),
           profile.angle);

    /* 3. The maneuver, discretized once; the model may go right after. */
    slew_sim *sim = NULL;
    st = slew_sim_create(model, &profile, DT, NULL, SLEW_SIM_AUTO, &sim);
    slew_model_free(&model);
    if (st != SLEW_OK) {
        fprintf(stderr, "step_response: simulation: %s\n",
                slew_status_str(st));
        return 1;
    }

    /* 4. Stream the samples one at a time: slew_sim_run allocates nothing
     *    and fills one row of outputs (C x + Du u) per sample. */
    printf("# %-9s %-22s %-22s %-22s %s\n", "t", "theta_ref", "hub_angle",
           "tip_deflection", "voltage");
    size_t nsamples = (size_t)(2 * profile.duration / DT + 0.5) + 1;
    for (size_t k = 0; k < nsamples; k++) {
        double t, u, y[SLEW_OUT_COUNT];
        st = slew_sim_run(sim, 1, &t, &u, y, NULL);
        if (st != SLEW_OK)
            break;
        if (k % EVERY == 0)
            printf("%-11.4f %-22.15g %-22.15g %-22.15g %.15g\n", t, u,
                   y[SLEW_OUT_HUB_ANGLE], y[SLEW_OUT_TIP_DEFLECTION],
                   y[SLEW_OUT_VOLTAGE]);
    }
    slew_sim_free(&sim);
    if (st != SLEW_OK) {
        fprintf(stderr, "step_response: %s\n", slew_status_str(st));
        return 1;
    }
    return 0;
}
