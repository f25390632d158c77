/* slew shape [SYSTEM] --shaper zv|zvd|ei --modes-to-cancel LIST: an input
 * shaper from the exact poles (slew_analysis_shaper, slew_write_shaper). */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

static const char *help =
    "usage: slew shape [SYSTEM] [--shaper zv|zvd|ei] [--modes-to-cancel LIST]\n"
    "                  [--slew-times FROM:TO:N]\n"
    "                  [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "\n"
    "Input shaper for the exact closed loop: impulse times [s] and\n"
    "amplitudes (sum 1) whose convolution with any profile cancels the\n"
    "residual vibration of the chosen modes, and the residual vibration of\n"
    "each mode (per unit of the unshaped step's) against a frequency error\n"
    "of -30 % .. +30 % (closed form). Apply it with slew step --shaper.\n"
    "\n"
    "  --shaper S          zv (2 impulses), zvd (3, default: flat at the\n"
    "                      design frequency), ei (3, extra-insensitive: 5 %\n"
    "                      at the design frequency, a wider band)\n"
    "  --modes-to-cancel L comma-separated numbers of the oscillating exact\n"
    "                      poles, 1 = the slowest (default 1; at most 4: one\n"
    "                      shaper each, convolved)\n"
    "  --slew-times F:T:N  instead: the residual tip vibration [m/rad] after\n"
    "                      cycloidal slews of N durations F..T [s], unshaped\n"
    "                      and shaped by zv, zvd and ei for those modes (servo\n"
    "                      model, 8 modes); --plot draws it\n" CLI_FORMAT_HELP
    CLI_OUTPUT_HELP
    "  --plot FILE         the sensitivity curves (.svg or .png), or the\n"
    "                      residuals against slew time\n"
    "  -h, --help          this text\n";

CLI_WRITER(write_shaper, slew_write_shaper, slew_shaper)
CLI_DRAW(draw_shaper, slew_plot_shaper, slew_shaper)
CLI_WRITER(write_slew_times, slew_write_slew_times, slew_slew_times)
CLI_DRAW(draw_slew_times, slew_plot_slew_times, slew_slew_times)

/* --slew-times FROM:TO:N into a slew_times_range */
typedef struct {
    double from, to;
    size_t n;
} slew_times_range;

static int slew_times_option(const cli_opt *o, const char *cmd,
                             const char *text)
{
    (void)cmd;
    slew_times_range *r = o->target;
    char a[64], b[64], c[64];
    if (sscanf(text, "%63[^:]:%63[^:]:%63s", a, b, c) != 3)
        return cli_error("--slew-times: expected FROM:TO:N, got '%s'", text);
    return cli_double("--slew-times FROM", a, 1e-9, 1e9, 0, &r->from) ||
           cli_double("--slew-times TO", b, r->from, 1e9, 0, &r->to) ||
           cli_size("--slew-times N", c, r->to > r->from ? 2 : 1,
                    SLEW_SLEW_TIMES_MAX, &r->n) ? -1 : 0;
}

int cli_shaper_option(const cli_opt *o, const char *cmd, const char *text)
{
    (void)cmd;
    if (slew_shaper_parse(text, o->target) == SLEW_OK)
        return 0;
    return cli_error("--shaper: unknown shaper '%s' (expected zv, zvd or ei)",
                     text);
}

int cli_modes_option(const cli_opt *o, const char *cmd, const char *text)
{
    (void)cmd;
    size_t *modes = o->target;
    double *v = NULL;
    size_t nv = 0;
    if (cli_double_list("--modes-to-cancel", text, 1, 1000, 0, &v, &nv) != 0)
        return -1;
    int rc = 0;
    if (nv > SLEW_SHAPER_MAX_MODES)
        rc = cli_error("--modes-to-cancel: at most %d modes",
                       SLEW_SHAPER_MAX_MODES);
    for (size_t i = 0; i < nv && rc == 0; i++) {
        if (v[i] != (double)(size_t)v[i])
            rc = cli_error("--modes-to-cancel: '%g' is not a mode number",
                           v[i]);
        modes[i] = (size_t)v[i];
    }
    *o->count = nv;
    free(v);
    return rc;
}

int cli_shaper_design(const cli_opt *opts, const char *cmd,
                      const slew_system *sys, slew_shaper_kind kind,
                      const size_t *cancel, size_t ncancel, slew_shaper *sh,
                      const slew_shaper **out)
{
    *out = NULL;
    if (!cli_seen(opts, "shaper")) {
        if (cli_seen(opts, "modes-to-cancel"))
            return cli_error("--modes-to-cancel: give the --shaper too");
        return 0;
    }
    slew_detail detail;
    slew_status st = slew_analysis_shaper(sys, kind, cancel, ncancel, sh,
                                          &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail(cmd, st, &detail);
    *out = sh;
    return 0;
}

int cmd_shape(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_shaper_kind kind = SLEW_SHAPER_ZVD;
    size_t modes[SLEW_SHAPER_MAX_MODES] = {1}, nmodes = 1;
    slew_times_range slews = {0, 0, 0};
    cli_opt opts[] = {CLI_SHAPER_OPTS(&kind, modes, &nmodes, 's', 'm'),
                      CLI_CUSTOM("slew-times", 0, &slews, slew_times_option),
                      CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
                      CLI_OPT_PLOTFILE(&plotfile, 'p'), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    slew_system sys;
    if (cli_load_system_plotted(plotfile, path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_detail d;
    if (slews.n) {
        slew_slew_times *times = NULL;
        slew_status st = slew_analysis_slew_times(&sys, modes, nmodes,
                                                  slews.from, slews.to, slews.n,
                                                  &times, &d);
        if (st != SLEW_OK)
            return cli_analysis_fail(argv[0], st, &d);
        int rc = cli_write_plot(out, write_slew_times, plotfile,
                                draw_slew_times, times, fmt, "shape");
        slew_slew_times_free(&times);
        return rc;
    }
    slew_shaper sh;
    slew_status st = slew_analysis_shaper(&sys, kind, modes, nmodes, &sh, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &d);
    return cli_write_plot(out, write_shaper, plotfile, draw_shaper, &sh, fmt,
                          "shape");
}
