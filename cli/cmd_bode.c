/* slew bode [SYSTEM]: frequency responses per unit theta_ref, exact and
 * truncated, overlaid: parse, then slew_analysis_freqresp (the grid with
 * its clustering around poles and hub zeros is the library's) and
 * slew_write_freqresp; the plot is drawn here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew bode [SYSTEM] [--model NAME[,NAME...]] [--modes N]\n"
    "                 [--output hub|tip|tipdef|voltage|current|torque|root|\n"
    "                           moment|strain|tipacc|payload]\n"
    "                 [--from W1 --to W2 --points P | --at W1,W2,...] [--hz]\n"
    "                 [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "\n"
    "Frequency response per unit theta_ref: magnitude [dB] and phase [deg]\n"
    "against w [rad/s] (Hz with --hz). Phases are unwrapped along the grid,\n"
    "starting from the principal value at the first frequency.\n"
    "\n"
    "  --model LIST   exact and/or closed-loop models case1, case2, case3,\n"
    "                 servo, auto (default exact)\n"
    "  --modes N      basis modes of the truncated models (default 4)\n"
    "  --output SIG   hub (sensor angle, rad/rad), tip (tip angle u(L)/L,\n"
    "                 rad/rad), tipdef (u(L) - L u'(0), m/rad), voltage\n"
    "                 (V/rad), current (A/rad), torque (N m/rad), root\n"
    "                 (beam-root angle u'(0), rad/rad), moment (root bending\n"
    "                 moment, N m/rad), strain (at the gauge, 1/rad), tipacc\n"
    "                 (tip acceleration, m/s^2/rad), payload (u(L) + c u'(L),\n"
    "                 m/rad); default hub.\n"
    "                 A value that is not a signal name is taken as the\n"
    "                 output FILE (as -o).\n"
    "  --signal SIG   the same, unambiguous\n"
    "  --from W1 --to W2   band (default 0.05 x the first exact pole to 2 x\n"
    "                 exact pole N+1)\n"
    "  --points P     log-spaced points (default 400), plus about 13 points\n"
    "                 around each pole and hub zero in the band\n"
    "  --at LIST      exactly these frequencies (no refinement)\n"
    "  --hz           frequencies in Hz, for input and output\n" CLI_FORMAT_HELP
    "  -o FILE        write the data to FILE instead of standard output\n"
    "  --plot FILE    Bode plot (.svg or .png)\n"
    "  -h, --help     this text\n";

/* --output SIG (or FILE, the common meaning) and --signal SIG. */
typedef struct {
    slew_output out;
    const char **file;
} bode_signal;

static int signal_option(const cli_opt *o, const char *cmd, const char *text)
{
    bode_signal *s = o->target;
    int output = strcmp(o->name, "output") == 0;
    if (slew_output_parse(text, &s->out) == SLEW_OK)
        return 0;
    if (output && (strchr(text, '.') || strchr(text, '/') ||
                   strcmp(text, "-") == 0)) {
        *s->file = text;
        return cli_claim(cmd, "-o", text);
    }
    return cli_error("--%s: unknown signal '%s' (expected hub, tip, tipdef, "
                     "voltage, current, torque, root, moment, strain, tipacc "
                     "or payload)",
                     o->name, text);
}

/* A response and its frequency unit, for cli_write. */
typedef struct {
    const slew_freqresp *r;
    int hz;
} bode_result;

static slew_status write_bode(FILE *fp, const void *b, slew_format fmt)
{
    const bode_result *br = b;
    return slew_write_freqresp(fp, br->r, fmt, br->hz);
}

static slew_status draw_bode(FILE *gp, const void *b)
{
    const bode_result *br = b;
    return slew_plot_freqresp(gp, br->r, br->hz);
}

/* Refuses (one line, 0 otherwise) a run above the work or plot limits. */
static int refuse(const char *cmd, const slew_freqresp_cost *cost, size_t nm,
                  const char *plotfile)
{
    if (SLEW_FREQ_CLUSTER_POINTS * cost->hub_zeros > BODE_MAX_CLUSTER_POINTS)
        return cli_error("%s: the band holds %zu hub zeros, about %zu "
                         "frequencies around them, above the limit of %zu "
                         "points: use a narrower --from/--to, or --at",
                         cmd, cost->hub_zeros,
                         SLEW_FREQ_CLUSTER_POINTS * cost->hub_zeros,
                         BODE_MAX_CLUSTER_POINTS);
    if ((double)cost->points * (double)nm > (double)BODE_MAX_POINTS)
        return cli_error("%s: %zu frequencies x %zu models is above the "
                         "limit of %zu points (each pole and hub zero in the "
                         "band adds up to %d): use a narrower --from/--to, "
                         "or --at", cmd, cost->points, nm, BODE_MAX_POINTS,
                         SLEW_FREQ_CLUSTER_POINTS);
    if (cost->ops > CLI_MAX_WORK)
        return cli_error("%s: %zu frequencies x %s (%zu states) is about "
                         "%.2g operations, above the limit %.0e: use fewer "
                         "--modes, --points or a narrower --from/--to (each "
                         "pole adds up to %d points), or --at",
                         cmd, cost->points, cost->label, cost->states,
                         cost->ops, CLI_MAX_WORK, SLEW_FREQ_CLUSTER_POINTS);
    if (plotfile && cost->points * nm > CLI_PLOT_MAX_POINTS)
        return cli_error("%s: --plot: %zu frequencies x %zu models is more "
                         "than a plot takes (%zu points): use fewer --points, "
                         "--modes or models, or no --plot",
                         cmd, cost->points, nm, CLI_PLOT_MAX_POINTS);
    return 0;
}

int cmd_bode(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_choice models[BODE_MAX_MODELS] = {{1, SLEW_MODEL_AUTO}};
    size_t nm = 1, modes = 4;
    bode_signal sig = {SLEW_OUT_HUB_ANGLE, &out};
    slew_freq_spec where = {NULL, 0, NAN, NAN, 0};
    double *at = NULL;
    int hz = 0;
    cli_opt opts[] = {
        {"model", 'm', CLI_OPT_CHOICES, models, .max = BODE_MAX_MODELS,
         .count = &nm},
        CLI_SIZE("modes", 'n', &modes, 1, SLEW_MODEL_MAX_MODES),
        CLI_CUSTOM("output", 0, &sig, signal_option),
        CLI_CUSTOM("signal", 0, &sig, signal_option),
        CLI_DOUBLE("from", 0, &where.from, 0, 1e15, CLI_LO_OPEN),
        CLI_DOUBLE("to", 0, &where.to, 0, 1e15, CLI_LO_OPEN),
        CLI_SIZE("points", 0, &where.points, 2, BODE_MAX_POINTS),
        {"at", 0, CLI_OPT_DOUBLES, &at, .lo = 0, .hi = 1e15,
         .max = BODE_MAX_POINTS, .count = &where.nat},
        CLI_FLAG("hz", 0, &hz),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'),
        /* -o FILE; --output is signal_option's */
        {NULL, 'o', CLI_OPT_OUTPUT, &out, .lo = 0},
        CLI_OPT_PLOTFILE(&plotfile, 'p'), {0}};
    int rc = cli_parse_command(argc, argv, opts, help, &path);
    if (rc != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(rc);
    rc = CLI_EXIT_USAGE;
    int have_modes = cli_seen(opts, "modes");
    if (at && (!isnan(where.from) || !isnan(where.to) || where.points)) {
        cli_error("%s: --at excludes --from, --to and --points", argv[0]);
        goto done;
    }
    int truncated = 0;
    for (size_t j = 0; j < nm; j++)
        truncated |= !models[j].exact;
    if (at && have_modes && !truncated) {
        cli_error("%s: --modes sets the truncated models and the default "
                  "band; with --at and only the exact model it has no effect",
                  argv[0]);
        goto done;
    }
    if (!(where.to > where.from) && !isnan(where.from) && !isnan(where.to)) {
        cli_error("%s: --to (%g) must be above --from (%g)", argv[0],
                  where.to, where.from);
        goto done;
    }
    slew_system sys;
    if (cli_load_system_plotted(plotfile, path, &sys) != 0)
        goto done;
    const double unit = hz ? 2 * M_PI : 1.0; /* user frequency -> rad/s */
    for (size_t i = 0; i < where.nat; i++)
        at[i] *= unit;
    where.at = at;
    where.from *= unit;
    where.to *= unit;
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    cli_progress_attach(&set, "bode");
    slew_detail detail;
    slew_freqresp_cost cost;
    slew_freqresp *res = NULL;
    slew_status st =
        slew_analysis_freqresp_cost(&sys, models, nm, modes, sig.out, &where,
                                    &set, &cost, &detail);
    if (st != SLEW_OK) {
        rc = cli_analysis_fail(argv[0], st, &detail);
        goto done;
    }
    if (refuse(argv[0], &cost, nm, plotfile) != 0)
        goto done;
    st = slew_analysis_freqresp(&sys, models, nm, modes, sig.out, &where, &set,
                                &res, &detail);
    if (st != SLEW_OK) {
        rc = cli_analysis_fail(argv[0], st, &detail);
        goto done;
    }
    /* plot first: if gnuplot fails, nothing has reached stdout */
    const bode_result br = {res, hz};
    rc = cli_write_plot(out, write_bode, plotfile, draw_bode, &br, fmt,
                        argv[0]);
    slew_freqresp_free(&res);
done:
    free(at);
    return rc;
}
