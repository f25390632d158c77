/* slew locus [SYSTEM] --param Kp|Kv|ratio --from A --to B: root loci of
 * the exact closed loop and of truncated models (slew_analysis_locus,
 * slew_write_locus), and their s-plane plot. */
#include <math.h>

#include "cli.h"

static const char *help =
    "usage: slew locus [SYSTEM] --param Kp|Kv|ratio --from A --to B\n"
    "                  [--points P] [--model exact[,servo,...]] [--modes N]\n"
    "                  [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "\n"
    "Root locus: the poles as Kp [V/rad], Kv [V s/rad] or kL/EI (through Kp)\n"
    "goes from A to B, each branch followed continuously (values are added\n"
    "where a branch moves fast), with the value that damps the first\n"
    "flexible mode best and the range where the loop is unstable.\n"
    "\n"
    "  --points P     values, log-spaced when B/A > 100 (default 100)\n"
    "  --model LIST   exact and closed-loop models (default exact)\n"
    "  --modes N      poles of exact / basis modes (default 6)\n" CLI_FORMAT_HELP
    CLI_DATA_OUTPUT_HELP "  --plot FILE    the s-plane (.svg or .png)\n"
    "  -h, --help     this text\n";

CLI_WRITER(write_locus, slew_write_locus, slew_locus)
CLI_DRAW(draw_locus, slew_plot_locus, slew_locus)

int cmd_locus(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    const char *param = NULL, *models = "exact";
    cli_format fmt = CLI_FMT_DEFAULT;
    size_t modes = 6, points = 100;
    double from = NAN, to = NAN;
    cli_opt opts[] = {
        CLI_STRING("param", 0, &param),
        CLI_DOUBLE("from", 0, &from, -1e300, 1e300, 0),
        CLI_DOUBLE("to", 0, &to, -1e300, 1e300, 0),
        CLI_SIZE("points", 0, &points, 2, SLEW_LOCUS_MAX_VALUES / 2),
        CLI_STRING("model", 0, &models), /* parsed after the options */
        CLI_SIZE("modes", 'n', &modes, 1, 100),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
        CLI_OPT_PLOTFILE(&plotfile, 'p'), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    static const char *const params[] = {"Kp", "Kv", "ratio", NULL};
    if (!param)
        return cli_error("locus: --param is required (Kp, Kv or ratio)");
    int k = cli_word(param, params); /* in slew_locus_param's order */
    if (k < 0)
        return cli_error("locus: --param %s: expected Kp, Kv or ratio", param);
    const slew_locus_param prm = (slew_locus_param)k;
    if (isnan(from) || isnan(to))
        return cli_error("locus: --from and --to are required");
    if (!(from < to))
        return cli_error("locus: --from must be below --to");
    if (prm != SLEW_LOCUS_KV && from < 0)
        return cli_error("locus: --from: %s must be >= 0", param);
    slew_model_choice ch[SLEW_FREQRESP_MAX_SERIES];
    size_t nch = 0;
    if (cli_model_choices(models, SLEW_FREQRESP_MAX_SERIES, ch, &nch) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system_plotted(plotfile, path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    cli_progress_attach(&set, "locus");
    slew_locus *l = NULL;
    slew_detail d;
    slew_status st = slew_analysis_locus(&sys, prm, from, to, points, ch, nch,
                                         modes, &set, &l, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &d);
    int rc = cli_write_plot(out, write_locus, plotfile, draw_locus, l, fmt,
                            "locus");
    slew_locus_free(&l);
    return rc;
}
