/* The first modes of a beam on a servo spring (libslew, slew.h).
 *
 * A uniform beam turns about a hub at x = 0 and is free at its tip x = L.
 * Under position feedback the servo holds the hub like a torsional spring
 * of stiffness k [N m/rad], and the motor and hub add an inertia J. The
 * mode shapes and eigenvalues then depend on two numbers only:
 *   kappa = k L / EI        (stiffness of the servo against the beam's)
 *   j     = J / (rho L^3)   (hub inertia against the beam's)
 * Mode i has the eigenvalue beta_i = a_i L and the natural frequency
 * omega_i = beta_i^2 / tau0 with the time unit tau0 = L^2 sqrt(rho / EI).
 *
 * Usage: beam_modes [KAPPA [J [N]]]   (defaults 1, 0, 3)
 * Prints one line per mode: i, beta_i, beta_i^2 (omega_i tau0), the hub
 * slope Gamma_i = phi_i'(0) and the tip value phi_i(1) of the
 * mass-normalized shape (int phi^2 dxi + j phi'(0)^2 = 1, phi(1) > 0).
 *
 * Build: cc beam_modes.c $(pkg-config --cflags --libs slew) */
#include <stdio.h>
#include <stdlib.h>

#include <slew.h>

#define MAX_MODES 20

/* argv[i] as a number, or the default when absent; exits on junk. */
static double arg_number(int argc, char **argv, int i, double fallback)
{
    if (i >= argc)
        return fallback;
    char *end;
    double v = strtod(argv[i], &end);
    if (end == argv[i] || *end != '\0') {
        fprintf(stderr, "beam_modes: not a number: %s\n", argv[i]);
        exit(2);
    }
    return v;
}

int main(int argc, char **argv)
{
    slew_bc bc = {
        .kind = SLEW_BC_SPRING,
        .ratio = arg_number(argc, argv, 1, 1.0),
        .hub_inertia = arg_number(argc, argv, 2, 0.0),
    };
    double n = arg_number(argc, argv, 3, 3);
    if (!(n >= 1 && n <= MAX_MODES)) {
        fprintf(stderr, "beam_modes: N must be 1 to %d\n", MAX_MODES);
        return 2;
    }

    /* Eigenvalues, shapes and modal quantities in one call, into our own
     * array: the library allocates nothing. It validates bc itself (a
     * negative kappa, say, is SLEW_ERR_ARG). */
    slew_mode modes[MAX_MODES];
    slew_status st = slew_modes(&bc, (size_t)n, modes);
    if (st != SLEW_OK) {
        fprintf(stderr, "beam_modes: %s\n", slew_status_str(st));
        return 2;
    }

    printf("# kappa = kL/EI = %g, j = %g\n", bc.ratio, bc.hub_inertia);
    printf("# %-3s %-22s %-22s %-22s %s\n", "i", "beta", "omega*tau0",
           "Gamma = phi'(0)", "phi(1)");
    for (size_t i = 0; i < (size_t)n; i++)
        printf("%5zu %-22.17g %-22.17g %-22.17g %.17g\n", i + 1,
               modes[i].beta, modes[i].omega, modes[i].slope0, modes[i].tip);
    return 0;
}
