/* slew eigen: eigenvalues and modal quantities of the beam (paper Table 1,
 * generalized), nondimensional, and in SI units when L, EI, rho or a
 * SYSTEM file are given. Parse, slew_analysis_eigen, slew_write_eigen. */

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew eigen [--bc clamped|pinned|spring] [--ratio K] [--hub-inertia J]\n"
    "                  [--tip-mass MU] [--tip-inertia IOTA] [--tip-offset C]\n"
    "                  [--modes N] [--length L --EI EI --rho RHO]\n"
    "                  [--format table|csv|json] [-o FILE]\n"
    "       slew eigen SYSTEM [--modes N] [--format table|csv|json] [-o FILE]\n"
    "\n"
    "Eigenvalues beta_i = a_i L of a uniform Euler-Bernoulli beam with a free\n"
    "tip, or a tip payload, and, at the hub, a clamp, a pin, or a pin with a\n"
    "rotational spring kappa = kL/EI and a hub inertia j = J/(rho L^3) (paper\n"
    "Table 1, Eq. 20b without the damper). Per mode: beta, omega = beta^2 (in\n"
    "1/tau0, tau0 = L^2 sqrt(rho/EI)), the hub slope phi'(0) (the paper's\n"
    "Gamma_i), the tip value phi(1) and the modal inertia about the hub (int\n"
    "xi phi dxi plus the payload's share), for mass-normalized modes (int\n"
    "phi^2 + j phi'(0)^2 + MU (phi(1) + C phi'(1))^2 + IOTA phi'(1)^2 = 1,\n"
    "phi(1) > 0). Pinned lists the rigid mode beta = 0 first. Every root is\n"
    "bracketed and counted (Wittrick-Williams) and solved to full double\n"
    "precision. With a SYSTEM file, the beam on its servo spring with its\n"
    "payload: kL/EI, j, MU, IOTA and C from the file, SI columns from its\n"
    "length, EI and rho.\n"
    "\n"
    "  --bc KIND             clamped, pinned or spring (default spring)\n"
    "  --ratio K             kappa = kL/EI for spring, 0 or 1e-300..1e308, or\n"
    "                        inf (= clamped); default 1\n"
    "  --hub-inertia J       j = J/(rho L^3) for spring, 0..1e12 (default 0)\n"
    CLI_BC_HELP
    "  --modes N             number of modes, 1..100000 (default 4)\n"
    "  --length L, --EI EI, --rho RHO\n"
    "                        beam length [m], flexural rigidity [N m^2], mass\n"
    "                        per length [kg/m] (all three or none): add SI\n"
    "                        columns omega [rad/s], f [Hz], Gamma\n"
    "                        [1/(m sqrt(kg))], tip [1/sqrt(kg)], inertia\n"
    "                        [sqrt(kg) m] (phi_dim = phi / sqrt(rho L))\n" CLI_FORMAT_HELP
    "  -o, --output FILE     write to FILE instead of standard output\n"
    "  -h, --help            this text\n";

CLI_WRITER(write_eigen, slew_write_eigen, slew_eigen_table)

/* A SYSTEM file sets the hub, the payload and the beam: no option may set
 * them too. */
static int system_conflict(const cli_opt *opts, int nphys)
{
    if (!cli_bc_seen(opts) && nphys == 0)
        return 0;
    return cli_error("eigen: a SYSTEM file sets kL/EI, j, the payload and the "
                     "beam: drop --bc, --ratio, --hub-inertia, --tip-*, "
                     "--length, --EI and --rho");
}

int cmd_eigen(int argc, char **argv)
{
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    double phys[3] = {0, 0, 0};
    size_t n = 4;
    const char *out = NULL, *path = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {
        CLI_BC_OPTS(&bc),
        CLI_SIZE("modes", 0, &n, 1, EIGEN_MAX_MODES),
        CLI_DOUBLE("length", 0, &phys[0], 0.0, 1e15, CLI_LO_OPEN),
        CLI_DOUBLE("EI", 0, &phys[1], 0.0, 1e15, CLI_LO_OPEN),
        CLI_DOUBLE("rho", 0, &phys[2], 0.0, 1e15, CLI_LO_OPEN),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0), CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    int nphys = !!cli_seen(opts, "length") + !!cli_seen(opts, "EI") +
                !!cli_seen(opts, "rho");
    if (path && system_conflict(opts, nphys))
        return CLI_EXIT_USAGE;
    int bad = cli_bc_finish(argv[0], &bc, opts);
    if (bad)
        return bad;
    if (nphys != 0 && nphys != 3)
        return cli_error("eigen: give all of --length, --EI and --rho, or "
                         "none");
    slew_system sys;
    if (path && cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;

    slew_eigen_table *t = NULL;
    slew_detail d;
    slew_status st = path ? slew_analysis_eigen_system(&sys, n, &t, &d)
                          : slew_analysis_eigen(&bc, n, nphys ? phys : NULL,
                                                &t, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("eigen", st, &d);
    int rc = cli_write(out, write_eigen, t, fmt, "eigen");
    slew_eigen_table_free(&t);
    return rc;
}
