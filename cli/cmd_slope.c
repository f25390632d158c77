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

static slew_status write_slope(FILE *fp, const void *r, slew_format fmt)
{
    return slew_write_slope(fp, (const slew_slope *)r, fmt);
}

static slew_status draw_slope(FILE *gp, const void *s)
{
    return slew_plot_slope(gp, s);
}

int cmd_slope(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"from", required_argument, NULL, 'a'},
        {"to", required_argument, NULL, 'b'},
        {"points", required_argument, NULL, 'p'},
        {"plot", required_argument, NULL, 'P'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    double from = 1e-3, to = 1e3;
    size_t np = 61;
    const char *out = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", longopts)) != -1) {
        switch (c) {
        case 'a':
            if (cli_double("--from", optarg, 1e-300, 1e300, 0, &from) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'b':
            if (cli_double("--to", optarg, 1e-300, 1e300, 0, &to) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'p':
            if (cli_size("--points", optarg, 2, SLOPE_MAX_POINTS, &np) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'P':
            plot = optarg;
            break;
        default: {
            int r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("slope: unexpected argument '%s' (see 'slew slope "
                         "--help')",
                         argv[optind]);
    if (!(to > from))
        return cli_error("slope: --to (%g) must be larger than --from (%g)", to,
                         from);

    slew_slope *s = NULL;
    slew_detail d;
    slew_status st = slew_analysis_slope(from, to, np, &s, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("slope", st, &d);
    int rc = plot && cli_plot_with(plot, draw_slope, s) != 0 ? CLI_EXIT_FAIL
                                                           : CLI_EXIT_OK;
    if (rc == CLI_EXIT_OK)
        rc = cli_write(out, write_slope, s, fmt, "slope");
    slew_slope_free(&s);
    return rc;
}
