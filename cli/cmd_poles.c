/* slew poles [SYSTEM] --model NAME --modes N: poles of a truncated model
 * (eigenvalues of A) or of the exact distributed closed loop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* re < 0 stable; re = 0 (rigid or undamped mode, real part below dgeev's
 * resolution) marginal; re > 0 unstable. */
static const char *stability(const slew_pole *p)
{
    return p->re < 0 ? "stable" : p->re == 0 ? "marginal" : "unstable";
}

static int write_json(const char *model, size_t modes, const slew_pole *p,
                      size_t np, const size_t *counted, const char *out)
{
    json_t *root = json_object(), *arr = json_array();
    int bad = !root || !arr ||
              json_object_set_new(root, "model", json_string(model)) ||
              json_object_set_new(root, "modes", json_integer((json_int_t)modes));
    if (!bad && counted)
        bad = json_object_set_new(root, "counted",
                                  json_integer((json_int_t)*counted));
    for (size_t i = 0; i < np && !bad; i++) {
        json_t *o = json_object();
        bad = !o || json_object_set_new(o, "re", cli_json_real(p[i].re)) ||
              json_object_set_new(o, "im", cli_json_real(p[i].im)) ||
              json_object_set_new(o, "wn", cli_json_real(p[i].wn)) ||
              json_object_set_new(o, "zeta", cli_json_real(p[i].zeta)) ||
              json_object_set_new(o, "hz", cli_json_real(SLEW_HZ(p[i].wn))) ||
              json_object_set_new(o, "stable", json_boolean(p[i].re < 0)) ||
              json_array_append_new(arr, o);
    }
    bad = bad || json_object_set(root, "poles", arr);
    int rc = cli_json_emit(root, bad, "poles", out);
    json_decref(arr);
    return rc;
}

static int write_text(const char *model, size_t modes, const slew_pole *p,
                      size_t np, const size_t *counted, int csv,
                      const char *out)
{
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return -1;
    if (csv) {
        fputs("re,im,wn,hz,zeta,stable\n", f.fp);
        for (size_t i = 0; i < np; i++)
            fprintf(f.fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", p[i].re,
                    p[i].im, p[i].wn, SLEW_HZ(p[i].wn), p[i].zeta,
                    p[i].re < 0);
    } else {
        fprintf(f.fp, "Poles of %s (%zu %s)", model, modes,
                counted ? "poles requested" : "basis modes");
        if (counted)
            fprintf(f.fp, ", %zu roots counted by the argument principle",
                    *counted);
        fputs("\n\n", f.fp);
        fprintf(f.fp, "%4s %15s %15s %15s %13s %11s  %s\n", "#", "re [rad/s]",
                "im [rad/s]", "wn [rad/s]", "f [Hz]", "zeta", "stability");
        for (size_t i = 0; i < np; i++)
            fprintf(f.fp, "%4zu %15.8g %15.8g %15.8g %13.7g %11.4g  %s\n",
                    i + 1, p[i].re, p[i].im, p[i].wn, SLEW_HZ(p[i].wn),
                    p[i].zeta, stability(&p[i]));
        size_t nun = 0;
        for (size_t i = 0; i < np; i++)
            nun += p[i].re > 0;
        fprintf(f.fp, "\n%s\n",
                nun ? "UNSTABLE: some poles have positive real parts"
                    : "no pole in the right half plane");
    }
    return cli_file_close(&f);
}

static int plot(const char *path, const char *model, const slew_pole *p,
                size_t np)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    fputs("set title ", gp);
    char title[128];
    snprintf(title, sizeof title, "Poles of model %s", model);
    cli_plot_quote(gp, title);
    fputs("\nset xlabel 'real part [rad/s]'\nset ylabel 'imaginary part "
          "[rad/s]'\nset key top left\nset xzeroaxis lt -1\nset yzeroaxis "
          "lt -1\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
          "$poles << EOD\n",
          gp);
    /* Both members of each pair, as a control engineer draws them. */
    for (size_t i = 0; i < np; i++) {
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
    slew_model_kind kind = SLEW_MODEL_AUTO;
    int exact = 0;
    size_t modes = 5;
    int c;
    while ((c = cli_getopt(argc, argv, "m:n:f:o:p:h", longopts)) != -1) {
        switch (c) {
        case 'm':
            if (strcmp(optarg, "exact") == 0)
                exact = 1;
            else if (slew_model_parse(optarg, &kind) != SLEW_OK)
                return cli_error("--model: unknown model '%s' (expected "
                                 "open-clamped, open-pinned, case1, case2, "
                                 "case3, servo, auto or exact)",
                                 optarg);
            else
                exact = 0;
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
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        return CLI_EXIT_USAGE;
    if (cli_system_operand(argc, argv, &path) != 0)
        return CLI_EXIT_USAGE;
    /* refuse before any output is written */
    if (plotfile && cli_plot_check(plotfile) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;

    slew_pole *p = NULL;
    size_t np = 0, counted = 0;
    const char *name;
    if (exact) {
        name = "exact";
        p = malloc(modes * sizeof *p);
        if (!p)
            return cli_error("%s: out of memory", argv[0]);
        slew_status st = slew_exact_poles(&sys, modes, p, &counted);
        if (st != SLEW_OK) {
            free(p);
            return cli_fail(st, "%s: cannot compute the exact poles", argv[0]);
        }
        np = modes;
    } else {
        slew_model *m = cli_model_create(argv[0], &sys, kind, modes);
        if (!m)
            return CLI_EXIT_FAIL;
        name = slew_model_name(m->kind); /* auto resolved */
        p = malloc(m->nstates * sizeof *p);
        slew_status st = p ? slew_model_poles(m, p, &np) : SLEW_ERR_NOMEM;
        slew_model_free(&m);
        if (st != SLEW_OK) {
            free(p);
            return cli_fail(st, "%s: cannot compute the poles", argv[0]);
        }
    }
    int rc;
    if (fmt == CLI_FMT_JSON)
        rc = write_json(name, modes, p, np, exact ? &counted : NULL, out);
    else
        rc = write_text(name, modes, p, np, exact ? &counted : NULL,
                        fmt == CLI_FMT_CSV, out);
    if (rc == 0 && plotfile)
        rc = plot(plotfile, name, p, np);
    free(p);
    return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
