/* slew poles [SYSTEM] --model NAME --modes N [--spin RATE]: poles of a
 * truncated model (eigenvalues of A, with --spin linearized about a steady
 * slew) or of the exact distributed closed loop
 * (slew_analysis_poles_spinning, slew_write_poles). */
#include "cli.h"

static const char *help =
    "usage: slew poles [SYSTEM] [--model NAME] [--modes N] [--spin RATE]\n"
    "                  [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "\n"
    "Poles of a model, one per conjugate pair (im > 0) and per real pole,\n"
    "sorted by natural frequency, with damping ratio and stability.\n"
    "\n"
    "  --model NAME   open-clamped, open-pinned, open-voltage, case1, case2,\n"
    "                 case3, servo,\n"
    "                 auto (default: the paper's case for this kL/EI), or\n"
    "                 exact (the distributed closed loop, no truncation)\n"
    "  --modes N      basis modes 1..N (default 5); for exact, the number of\n"
    "                 poles\n"
    "  --spin RATE    linearized about a steady slew at RATE rad/s: the\n"
    "                 stiffness K + RATE^2 G with the centripetal stiffening\n"
    "                 (docs/physics.md §19); truncated models only\n" CLI_FORMAT_HELP
    CLI_DATA_OUTPUT_HELP "  --plot FILE    pole map (.svg or .png)\n"
    "  -h, --help     this text\n";

CLI_WRITER(write_poles, slew_write_poles, slew_poles)
CLI_DRAW(draw_poles, slew_plot_poles, slew_poles)

/* One --model, "exact" allowed. */
static int model_choice(const cli_opt *o, const char *cmd, const char *text)
{
    (void)cmd;
    if (slew_model_choice_parse(text, o->target) == SLEW_OK)
        return 0;
    return cli_error("--model: unknown model '%s' (expected open-clamped, "
                     "open-pinned, case1, case2, case3, servo, open-voltage, "
                     "auto or exact)",
                     text);
}

int cmd_poles(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_choice choice = {0, SLEW_MODEL_AUTO};
    size_t modes = 5;
    double spin = 0.0;
    cli_opt opts[] = {
        CLI_CUSTOM("model", 'm', &choice, model_choice),
        CLI_SIZE("modes", 'n', &modes, 1, SLEW_MODEL_MAX_MODES),
        CLI_DOUBLE("spin", 's', &spin, -1e150, 1e150, 0),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
        CLI_OPT_PLOTFILE(&plotfile, 'p'), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (choice.exact && spin != 0)
        return cli_error("--spin: the exact solution has no centripetal "
                         "stiffening (choose a truncated --model)");
    slew_system sys;
    if (cli_load_system_plotted(plotfile, path, &sys) != 0)
        return CLI_EXIT_USAGE;

    slew_poles *p = NULL;
    slew_detail d;
    slew_status st =
        slew_analysis_poles_spinning(&sys, choice, modes, spin, NULL, &p, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &d);
    int rc = cli_write_plot(out, write_poles, plotfile, draw_poles, p, fmt,
                            "poles");
    slew_poles_free(&p);
    return rc;
}
