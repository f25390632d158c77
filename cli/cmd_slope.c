/* slew slope: the hub slope of the first mode against kL/EI (paper
 * Fig. 6), mass-normalized and normalized to unit tip deflection
 * (slew_analysis_slope, slew_write_slope). */
#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew slope [--from A] [--to B] [--points P] [--plot FILE]\n"
    "                  [--format table|csv|json] [-o FILE]\n"
    "\n"
    "Hub slope phi_1'(0) of the first pinned/spring-free mode (the paper's\n"
    "Gamma_1, Fig. 6) at P compliance ratios kL/EI log-spaced over [A, B]:\n"
    "mass-normalized (int phi^2 = 1; tends to sqrt(3) as kL/EI -> 0 and to 0\n"
    "as kL/EI -> inf) and normalized to unit tip deflection (phi_1'(0) /\n"
    "phi_1(1); tends to 1). Nondimensional.\n"
    "\n"
    "  --from A          smallest kL/EI, 1e-300..1e300 (default 1e-3)\n"
    "  --to B            largest kL/EI, > A, up to 1e300 (default 1e3)\n"
    "  --points P        number of ratios, 2..100000 (default 61)\n"
    "  --plot FILE       plot (.svg or .png), log kL/EI axis\n" CLI_FORMAT_HELP
    "  -o, --output FILE write the data to FILE instead of standard output\n"
    "  -h, --help        this text\n"
    "JSON: {\"ratio\": [...], \"slope0\": [...], \"tip\": [...],\n"
    "\"slope0_unit_tip\": [...]}.\n";

CLI_WRITER(write_slope, slew_write_slope, slew_slope)
CLI_DRAW(draw_slope, slew_plot_slope, slew_slope)

int cmd_slope(int argc, char **argv)
{
    double from = 1e-3, to = 1e3;
    size_t np = 61;
    const char *out = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {
        CLI_DOUBLE("from", 0, &from, 1e-300, 1e300, 0),
        CLI_DOUBLE("to", 0, &to, 1e-300, 1e300, 0),
        CLI_SIZE("points", 0, &np, 2, SLOPE_MAX_POINTS),
        CLI_OPT_PLOTFILE(&plot, 0),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0), CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, NULL);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (!(to > from))
        return cli_error("slope: --to (%g) must be larger than --from (%g)", to,
                         from);

    slew_slope *s = NULL;
    slew_detail d;
    slew_status st = slew_analysis_slope(from, to, np, &s, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("slope", st, &d);
    int rc = cli_write_plot(out, write_slope, plot, draw_slope, s, fmt,
                            "slope");
    slew_slope_free(&s);
    return rc;
}
