/* slew compare [SYSTEM]: every truncated model against the exact closed
 * loop (pole errors, response errors, verdicts), or with --map the kL/EI
 * sweep of where each model gets the first two poles within 1%: parse,
 * then slew_analysis_compare or slew_analysis_map and their writers; the
 * plots are drawn here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew compare [SYSTEM] [--model LIST] [--modes N|A..B]\n"
    "                    [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "       slew compare [SYSTEM] --map [--from K1 --to K2 --points P]\n"
    "                    [--model LIST] [--modes N] [--format ...] [--plot FILE]\n"
    "\n"
    "Compares truncated models with the exact distributed closed loop.\n"
    "pole_rel_errors[i] = |p - p_i| / |p_i| for the model pole p nearest to\n"
    "the i-th exact pole p_i; a model with N modes is held to the first N\n"
    "exact poles. Response errors are relative H-infinity errors,\n"
    "max|H - H_exact| / max|H_exact|, of the hub and tip angles per unit\n"
    "theta_ref, up to the geometric mean of the last resolved and the first\n"
    "unresolved exact pole; hub_dc_error = |H_hub(0) - 1|, the static error\n"
    "that H-infinity hides. Open-loop models (torque input) are compared on\n"
    "poles only, with the exact system at kL/EI = 0 and their own damping.\n"
    "\n"
    "  --model LIST   comma-separated models (default case1,case2,case3,servo,\n"
    "                 open-clamped,open-pinned; with --map the first four)\n"
    "  --modes N|A..B basis modes, one count or a range (default 1..6; with\n"
    "                 --map one count, default 4)\n"
    "  --map          sweep kL/EI (log grid) at the system's j and b, by\n"
    "                 changing Kp; reports the worst relative error of the\n"
    "                 first two poles and whether it is below 1%\n"
    "  --from K1 --to K2  kL/EI range of the map (default 1e-3 .. 1e4)\n"
    "  --points P     map points (default 57)\n" CLI_FORMAT_HELP
    CLI_DATA_OUTPUT_HELP
    "  --plot FILE    error plot (.svg or .png): pole error against modes,\n"
    "                 or with --map first-two-pole error against kL/EI\n"
    "  -h, --help     this text\n";

/* --modes N or A..B into the target's size_t[2] (lo, hi). */
static int parse_modes(const cli_opt *o, const char *cmd, const char *text)
{
    size_t *lo = o->target, *hi = lo + 1;
    (void)cmd;
    const char *dots = strstr(text, "..");
    if (!dots) {
        if (cli_size("--modes", text, 1, SLEW_MODEL_MAX_MODES, lo))
            return -1;
        *hi = *lo;
        return 0;
    }
    char a[32];
    size_t la = (size_t)(dots - text);
    if (la == 0 || la >= sizeof a)
        return cli_error("--modes: '%s' is not N or A..B", text), -1;
    memcpy(a, text, la);
    a[la] = '\0';
    if (cli_size("--modes", a, 1, SLEW_MODEL_MAX_MODES, lo) ||
        cli_size("--modes", dots + 2, 1, SLEW_MODEL_MAX_MODES, hi))
        return -1;
    if (*hi < *lo)
        return cli_error("--modes: empty range %zu..%zu", *lo, *hi), -1;
    if (*hi - *lo >= COMPARE_MAX_COUNTS)
        return cli_error("--modes: at most %d mode counts in a range",
                         COMPARE_MAX_COUNTS),
               -1;
    return 0;
}

/* The writers behind cli_write's signature (default verdict thresholds:
 * the settings here only change the map). */
static slew_status write_compare(FILE *fp, const void *c, slew_format fmt)
{
    return slew_write_compare(fp, (const slew_compare *)c, NULL, fmt);
}

CLI_WRITER(write_map, slew_write_map, slew_map)
CLI_DRAW(draw_map, slew_plot_map, slew_map)
CLI_DRAW(draw_compare, slew_plot_compare, slew_compare)

/* One line when the work is above CLI_MAX_WORK; 0 otherwise. */
static int refuse_work(double work, const char *cmd, int map)
{
    if (work <= CLI_MAX_WORK)
        return 0;
    return cli_error("%s: this comparison is about %.2g operations, above "
                     "the limit %.0e: use fewer --modes or --model%s",
                     cmd, work, CLI_MAX_WORK, map ? " or --points" : "");
}

static int run_map(const slew_system *sys, const slew_model_kind *k,
                   size_t nk, size_t modes, const slew_analysis_settings *set,
                   cli_format fmt, const char *out, const char *plotfile)
{
    if (refuse_work(slew_analysis_map_cost(k, nk, modes, set), "compare", 1))
        return CLI_EXIT_USAGE;
    slew_map *m = NULL;
    slew_detail detail;
    slew_status st = slew_analysis_map(sys, k, nk, modes, set, &m, &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail("compare", st, &detail);
    int rc = cli_write_plot(out, write_map, plotfile, draw_map, m, fmt,
                            "compare");
    slew_map_free(&m);
    return rc;
}

int cmd_compare(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_kind kinds[COMPARE_MAX_MODELS] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                   SLEW_MODEL_CASE3, SLEW_MODEL_SERVO,
                                   SLEW_MODEL_OPEN_CLAMPED,
                                   SLEW_MODEL_OPEN_PINNED};
    size_t nk = 6, range[2] = {0, 0};
    int map = 0;
    slew_analysis_settings set; /* the map's range and points */
    slew_analysis_defaults(&set);
    cli_progress_attach(&set, "compare");
    cli_opt opts[] = {
        {"model", 'm', CLI_OPT_MODELS, kinds, .max = COMPARE_MAX_MODELS,
         .count = &nk},
        CLI_CUSTOM("modes", 'n', range, parse_modes),
        CLI_FLAG("map", 0, &map),
        CLI_DOUBLE("from", 0, &set.map_from, 0, 1e12, CLI_LO_OPEN),
        CLI_DOUBLE("to", 0, &set.map_to, 0, 1e12, CLI_LO_OPEN),
        CLI_SIZE("points", 0, &set.map_points, 1, COMPARE_MAX_POINTS),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
        CLI_OPT_PLOTFILE(&plotfile, 'p'), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    size_t lo = range[0], hi = range[1];
    int have_to = cli_seen(opts, "to");
    int map_only =
        cli_seen(opts, "from") || have_to || cli_seen(opts, "points");
    if (!map && map_only)
        return cli_error("%s: --from, --to and --points belong to --map",
                         argv[0]);
    if (map && set.map_points == 1 && have_to)
        return cli_error("%s: --map --points 1 evaluates kL/EI = --from "
                         "only; --to needs --points 2 or more",
                         argv[0]);
    if (map && set.map_points > 1 && !(set.map_to > set.map_from))
        return cli_error("%s: --to (%g) must be above --from (%g)", argv[0],
                         set.map_to, set.map_from);
    slew_system sys;
    if (cli_load_system_plotted(plotfile, path, &sys) != 0)
        return CLI_EXIT_USAGE;
    if (map) {
        if (!cli_seen(opts, "model"))
            nk = 4; /* the closed-loop models: case1, case2, case3, servo */
        if (lo != hi)
            return cli_error("%s: --map takes one mode count (--modes N)",
                             argv[0]);
        return run_map(&sys, kinds, nk, lo ? lo : 4, &set, fmt, out,
                       plotfile);
    }
    if (!lo) {
        lo = 1;
        hi = 6;
    }
    if (refuse_work(slew_analysis_compare_cost(kinds, nk, lo, hi, &set),
                    argv[0], 0))
        return CLI_EXIT_USAGE;
    slew_compare *cmp = NULL;
    slew_detail detail;
    slew_status st =
        slew_analysis_compare(&sys, kinds, nk, lo, hi, &set, &cmp, &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &detail);
    int rc = cli_write_plot(out, write_compare, plotfile, draw_compare, cmp,
                            fmt, argv[0]);
    slew_compare_free(&cmp);
    return rc;
}
