/* slew friction-map [SYSTEM]: the paper's Discussion as a figure. Parse,
 * slew_analysis_friction_map, slew_write_friction_map (and the plot). */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "slew_nlsim.h"

static const char *help =
    "usage: slew friction-map [SYSTEM] [--from T1 --to T2 --points P]\n"
    "                         [--modes N] [--tip-deflection M]\n"
    "                         [--format table|csv|json] [--plot FILE]\n"
    "                         [-o FILE]\n"
    "\n"
    "The open loop (Kp = Kv = 0, the armature shorted through the\n"
    "amplifier) released from the static shape of a tip load, simulated\n"
    "for 20 clamped-free periods (slew sim --model case1 --profile\n"
    "release) at each static friction torque T_s (T_c = T_s, or the\n"
    "system's ratio T_c/T_s): the dominant frequency of the tip vibration\n"
    "against T_s, with the clamped-free and the free-hub (kL/EI = 0, with\n"
    "the hub's inertia) frequencies, the root moment at release and the\n"
    "smallest T_s that held the hub throughout.\n"
    "\n"
    "  --from T1, --to T2  friction range [N m] (default: 1e-3 to 10 times\n"
    "                  the root moment at release)\n"
    "  --points P      log-spaced torques 2..1000 (default 25)\n"
    "  --modes N       basis modes 1..100 (default 6)\n"
    "  --tip-deflection M  initial tip deflection [m] (default L/100)\n"
    "  --format F      table, csv, or json\n"
    "  --plot FILE     the map (.svg or .png)\n" CLI_OUTPUT_HELP
    "  -h, --help      this text\n";

CLI_WRITER(write_map, slew_write_friction_map, slew_friction_map)
CLI_DRAW(draw_map, slew_plot_friction_map, slew_friction_map)

int cmd_friction_map(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    double from = NAN, to = NAN, defl = NAN;
    size_t points = 25, modes = 6;
    cli_opt opts[] = {
        CLI_DOUBLE("from", 'F', &from, 0, 1e12, CLI_LO_OPEN),
        CLI_DOUBLE("to", 'T', &to, 0, 1e12, CLI_LO_OPEN),
        CLI_SIZE("points", 'p', &points, 2, 1000),
        CLI_SIZE("modes", 'n', &modes, 1, 100),
        CLI_DOUBLE("tip-deflection", 'd', &defl, 0, 1e6, CLI_LO_OPEN),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_PLOTFILE(&plot, 'P'),
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (isfinite(from) && isfinite(to) && !(to > from))
        return cli_error("--to %g must be above --from %g", to, from);
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_detail detail;
    slew_friction_map *m = NULL;
    if (isfinite(from) != isfinite(to))
        return cli_error("give both --from and --to, or neither");
    slew_status st = slew_analysis_friction_map(&sys, from, to, points, modes,
                                                defl, &m, &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &detail);
    int rc = cli_write_plot(out, write_map, plot, draw_map, m, fmt, argv[0]);
    slew_friction_map_free(&m);
    return rc;
}
