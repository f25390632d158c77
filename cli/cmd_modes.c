/* slew modes: mass-normalized mode shapes on a grid (slew_analysis_modes,
 * slew_write_modes); the plot reproduces the paper's Fig. 4 unless a hub
 * condition or a SYSTEM is given. */
#include <stdlib.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew modes [--bc clamped|pinned|spring] [--ratio K] [--hub-inertia J]\n"
    "                  [--tip-mass MU] [--tip-inertia IOTA] [--tip-offset C]\n"
    "                  [--modes N] [--points P] [--plot FILE]\n"
    "                  [--format table|csv|json] [-o FILE]\n"
    "       slew modes SYSTEM [--si] [--modes N] [--points P] [--plot FILE] ...\n"
    "\n"
    "Mass-normalized mode shapes phi_i(xi) (int phi^2 + j phi'(0)^2 + MU (phi(1)\n"
    "+ C phi'(1))^2 + IOTA phi'(1)^2 = 1, phi(1) > 0) on P equally spaced\n"
    "points xi_k = k/(P-1) of [0, 1], xi = x/L, nondimensional. Stable for any\n"
    "mode number (decaying exponentials, no cosh/sinh cancellation). With a\n"
    "SYSTEM file, the beam on its servo spring with its payload (kL/EI, j, MU,\n"
    "IOTA and C from the file).\n"
    "\n"
    "  --bc KIND            clamped, pinned or spring (default spring)\n"
    "  --ratio K            kappa = kL/EI for spring: 0, 1e-300..1e308 or inf\n"
    "                       (default 1)\n"
    "  --hub-inertia J      j = J/(rho L^3) for spring, 0..1e12 (default 0)\n"
    CLI_BC_HELP
    "  --modes N            modes 1..N, 1 <= N <= 10000 (default 3)\n"
    "  --points P           grid points, 2..1000000 (default 101); N P <= 1e7\n"
    "  --si                 with SYSTEM: x [m], phi_i(x) = phi_i / sqrt(rho L)\n"
    "                       [1/sqrt(kg)] and the frequencies f_i [Hz]\n"
    "  --plot FILE          plot (.svg or .png). Without --bc/--ratio/\n"
    "                       --hub-inertia/SYSTEM it is the paper's Fig. 4:\n"
    "                       modes 1-3 for kL/EI = 1e3, 10, 1, 1e-2; otherwise\n"
    "                       the first min(N, 10) modes listed\n" CLI_FORMAT_HELP
    "  -o, --output FILE    write the data to FILE instead of standard output\n"
    "  -h, --help           this text\n"
    "JSON: {\"bc\", \"ratio\", \"hub_inertia\", \"xi\": [...], \"modes\": [{\"index\",\n"
    "\"beta\", \"phi\": [...]}, ...]}; with --si also \"si\": {\"length\", \"EI\",\n"
    "\"rho\"}, \"x\" and per mode \"freq_hz\" and \"phi_si\".\n";

CLI_DRAW(draw_modes, slew_plot_modes, slew_mode_grid)
static slew_status draw_fig4(FILE *gp, const void *g)
{
    return slew_plot_fig4(gp, (slew_mode_grid *const *)g);
}

/* Fig. 4: modes 1..3 for four ratios, one panel per mode. */
static int plot_fig4(const char *path, size_t np)
{
    slew_mode_grid *g[SLEW_FIG4_RATIOS];
    slew_detail d;
    slew_status st = slew_analysis_fig4(np, g, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("modes: Fig. 4", st, &d);
    int rc = cli_plot_with(path, draw_fig4, g) == 0 ? CLI_EXIT_OK
                                                    : CLI_EXIT_FAIL;
    for (int r = 0; r < SLEW_FIG4_RATIOS; r++)
        slew_mode_grid_free(&g[r]);
    return rc;
}

CLI_WRITER(write_modes, slew_write_modes, slew_mode_grid)

int cmd_modes(int argc, char **argv)
{
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 1.0, .hub_inertia = 0.0};
    size_t n = 3, np = 101;
    int si = 0;
    const char *out = NULL, *plot = NULL, *path = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {
        CLI_BC_OPTS(&bc),
        CLI_SIZE("modes", 0, &n, 1, MODES_MAX_MODES),
        CLI_SIZE("points", 0, &np, 2, MODES_MAX_POINTS),
        CLI_FLAG("si", 0, &si),
        CLI_OPT_PLOTFILE(&plot, 0),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0), CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    const int hub_given = cli_bc_seen(opts);
    if (path && hub_given)
        return cli_error("modes: a SYSTEM file sets kL/EI, j and the payload: "
                         "drop --bc, --ratio, --hub-inertia and --tip-*");
    if (si && !path)
        return cli_error("modes: --si needs a SYSTEM file (the beam's length, "
                         "EI and rho)");
    int bad = cli_bc_finish(argv[0], &bc, opts);
    if (bad)
        return bad;
    if (n * np > MODES_MAX_VALUES)
        return cli_error("modes: --modes x --points = %zu exceeds %zu", n * np,
                         MODES_MAX_VALUES);
    if (plot && cli_plot_check(plot) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (path && cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;

    slew_mode_grid *g = NULL;
    slew_detail d;
    slew_status st = path ? slew_analysis_modes_system(&sys, n, np, si, &g, &d)
                          : slew_analysis_modes(&bc, n, np, &g, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("modes", st, &d);
    int rc = CLI_EXIT_OK;
    if (plot)
        rc = hub_given || path ? (cli_plot_with(plot, draw_modes, g) == 0
                                         ? CLI_EXIT_OK
                                         : CLI_EXIT_FAIL)
                               : plot_fig4(plot, np);
    if (rc == CLI_EXIT_OK)
        rc = cli_write(out, write_modes, g, fmt, "modes");
    slew_mode_grid_free(&g);
    return rc;
}
