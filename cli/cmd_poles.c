/* slew poles [SYSTEM] --model NAME --modes N: poles of a truncated model
 * (eigenvalues of A) or of the exact distributed closed loop
 * (slew_analysis_poles, slew_write_poles). */
#include "cli.h"

static const char *help =
    "usage: slew poles [SYSTEM] [--model NAME] [--modes N]\n"
    "                  [--format table|csv|json] [-o FILE] [--plot FILE]\n"
    "\n"
    "Poles of a model, one per conjugate pair (im > 0) and per real pole,\n"
    "sorted by natural frequency, with damping ratio and stability.\n"
    "\n"
    "  --model NAME   open-clamped, open-pinned, case1, case2, case3, servo,\n"
    "                 auto (default: the paper's case for this kL/EI), or\n"
    "                 exact (the distributed closed loop, no truncation)\n"
    "  --modes N      basis modes 1..N (default 5); for exact, the number of\n"
    "                 poles\n" CLI_FORMAT_HELP
    "  -o, --output FILE   write the data to FILE instead of standard output\n"
    "  --plot FILE    pole map (.svg or .png)\n"
    "  -h, --help     this text\n";

static slew_status write_poles(FILE *fp, const void *r, slew_format fmt)
{
    return slew_write_poles(fp, (const slew_poles *)r, fmt);
}

static int plot(const char *path, const slew_poles *poles)
{
    const slew_pole *p = poles->p;
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    fputs("set title ", gp);
    char title[128];
    snprintf(title, sizeof title, "Poles of model %s", poles->model);
    slew_gnuplot_string(gp, title);
    fputs("\nset xlabel 'real part [rad/s]'\nset ylabel 'imaginary part "
          "[rad/s]'\nset key top left\nset xzeroaxis lt -1\nset yzeroaxis "
          "lt -1\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
          "$poles << EOD\n",
          gp);
    /* Both members of each pair, as a control engineer draws them. */
    for (size_t i = 0; i < poles->n; i++) {
        fprintf(gp, "%.17g %.17g\n", p[i].re, p[i].im);
        if (p[i].im > 0)
            fprintf(gp, "%.17g %.17g\n", p[i].re, -p[i].im);
    }
    fputs("EOD\nplot $poles using 1:2 with points pt 2 ps 2 lw 2 title "
          "'poles'\n",
          gp);
    return cli_plot_close(&pl);
}

int cmd_poles(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"plot", required_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_choice choice = {0, SLEW_MODEL_AUTO};
    size_t modes = 5;
    int c;
    while ((c = cli_getopt(argc, argv, "m:n:f:o:p:h", longopts)) != -1) {
        switch (c) {
        case 'm':
            if (slew_model_choice_parse(optarg, &choice) != SLEW_OK)
                return cli_error("--model: unknown model '%s' (expected "
                                 "open-clamped, open-pinned, case1, case2, "
                                 "case3, servo, auto or exact)",
                                 optarg);
            break;
        case 'n':
            if (cli_size("--modes", optarg, 1, SLEW_MODEL_MAX_MODES, &modes))
                return CLI_EXIT_USAGE;
            break;
        case 'p':
            plotfile = optarg;
            break;
        default: {
            int r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_options_end(argc, argv, &fmt, out, CLI_FMTS_TEXT, 1, &path) != 0)
        return CLI_EXIT_USAGE;
    /* refuse before any output is written */
    if (plotfile && cli_plot_check(plotfile) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;

    slew_poles *p = NULL;
    slew_detail d;
    slew_status st = slew_analysis_poles(&sys, choice, modes, NULL, &p, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &d);
    int rc = cli_write(out, write_poles, p, fmt, "poles");
    if (rc == CLI_EXIT_OK && plotfile)
        rc = plot(plotfile, p) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    slew_poles_free(&p);
    return rc;
}
