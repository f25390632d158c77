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
    "  -o, --output FILE   write the data to FILE instead of standard output\n"
    "  --plot FILE    error plot (.svg or .png): pole error against modes,\n"
    "                 or with --map first-two-pole error against kL/EI\n"
    "  -h, --help     this text\n";

static int parse_models(const char *text, slew_model_kind *k, size_t *n)
{
    char **items;
    size_t ni;
    if (cli_list_split("--model", text, &items, &ni) != 0)
        return -1;
    int rc = 0;
    *n = 0;
    for (size_t i = 0; i < ni && rc == 0; i++) {
        if (*n == COMPARE_MAX_MODELS)
            rc = (cli_error("--model: at most %d models", COMPARE_MAX_MODELS), -1);
        else if (slew_model_parse(items[i], &k[*n]) != SLEW_OK)
            rc = (cli_error("--model: unknown model '%s' (expected "
                            "open-clamped, open-pinned, case1, case2, "
                            "case3, servo or auto)",
                            items[i]),
                  -1);
        else
            (*n)++;
    }
    free(items);
    return rc;
}

static int parse_modes(const char *text, size_t *lo, size_t *hi)
{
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

/* One line when the work is above CLI_MAX_WORK; 0 otherwise. */
static int refuse_work(double work, const char *cmd, int map)
{
    if (work <= CLI_MAX_WORK)
        return 0;
    return cli_error("%s: this comparison is about %.2g operations, above "
                     "the limit %.0e: use fewer --modes or --model%s",
                     cmd, work, CLI_MAX_WORK, map ? " or --points" : "");
}

/* Closes an output a writer filled (st its status): the exit code. */
static int write_result(cli_file *f, slew_status st)
{
    if (st != SLEW_OK) {
        cli_error("compare: cannot write the output");
        cli_file_discard(f);
        return CLI_EXIT_FAIL;
    }
    return cli_file_close(f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}

static int plot_compare(const slew_compare *c, const char *path)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    fputs("set title 'Worst relative pole error against the exact closed "
          "loop'\nset xlabel 'basis modes N'\nset ylabel 'max_i |p - p_i| / "
          "|p_i| over the first N exact poles'\nset logscale y\nset format y "
          "'10^{%L}'\nset key outside right\nset xtics 1\n",
          gp);
    /* one data block per model */
    size_t nblock = 0;
    const char *names[16];
    slew_model_kind kinds[16];
    for (size_t i = 0; i < c->nrows; i++) {
        const char *nm = slew_model_name(c->rows[i].kind);
        if (i == 0 || strcmp(nm, slew_model_name(c->rows[i - 1].kind)) != 0) {
            if (nblock)
                fputs("EOD\n", gp);
            if (nblock == 16)
                break;
            names[nblock] = nm;
            kinds[nblock] = c->rows[i].kind;
            fprintf(gp, "$m%zu << EOD\n", nblock++);
        }
        const slew_compare_row *r = &c->rows[i];
        double worst = 0;
        for (size_t k = 0; k < r->npoles; k++)
            worst = fmax(worst, r->pole_rel_errors[k]);
        if (r->npoles && worst > 0)
            fprintf(gp, "%zu %.6g\n", r->modes, fmax(worst, 1e-16));
    }
    if (nblock)
        fputs("EOD\n", gp);
    fputs("plot 0.01 with lines dt 2 lc rgb 'gray' title '1%'", gp);
    for (size_t b = 0; b < nblock; b++) {
        fprintf(gp, ", $m%zu using 1:2 with linespoints lw 2 lc rgb '%s' "
                    "title ", b, cli_plot_colour(kinds[b]));
        cli_plot_quote(gp, names[b]);
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
}

static int plot_map(const slew_map *m, const char *path)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    char title[160];
    snprintf(title, sizeof title,
             "First two closed-loop poles against the exact solution (%zu "
             "modes, j = %.3g, b = %.3g)", m->modes, m->hub_inertia_nd,
             m->damping_nd);
    fputs("set title ", gp);
    cli_plot_quote(gp, title);
    fputs("\nset xlabel 'kL/EI'\nset ylabel 'worst relative error of poles 1 "
          "and 2'\nset logscale xy\nset format x '10^{%L}'\nset format y "
          "'10^{%L}'\nset key outside right\nset yrange [1e-12:10]\n"
          "set arrow from first 1, graph 0 to first 1, graph 1 nohead dt 2 "
          "lw 1.5 lc rgb 'gray40' front\n"
          "set arrow from first 10, graph 0 to first 10, graph 1 nohead dt 2 "
          "lw 1.5 lc rgb 'gray40' front\n"
          "set label 'case 3' at graph 0.02, graph 0.95\n"
          "set label 'case 2' at 1.3, graph 0.95\nset label 'case 1' at 13, "
          "graph 0.95\n",
          gp);
    for (size_t j = 0; j < m->nk; j++) {
        fprintf(gp, "$m%zu << EOD\n", j);
        for (size_t i = 0; i < m->np; i++) {
            double x = m->err[j * m->np + i];
            if (isfinite(x))
                fprintf(gp, "%.8g %.6g\n", m->ratio[i], fmax(x, 1e-12));
            else
                fputs("\n", gp); /* gap where the model cannot be built */
        }
        fputs("EOD\n", gp);
    }
    fputs("plot 0.01 with lines dt 2 lc rgb 'black' title '1%'", gp);
    for (size_t j = 0; j < m->nk; j++) {
        fprintf(gp, ", $m%zu using 1:2 with linespoints pt %zu lw 2 lc rgb "
                    "'%s' title ", j, j + 4, cli_plot_colour(m->kinds[j]));
        cli_plot_quote(gp, slew_model_name(m->kinds[j]));
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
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
        return cli_fail_detail("compare", st, detail.text);
    int rc = CLI_EXIT_FAIL;
    cli_file f;
    if ((!plotfile || plot_map(m, plotfile) == 0) && cli_file_open(&f, out) == 0)
        rc = write_result(&f, slew_write_map(f.fp, m, cli_format_slew(fmt)));
    slew_map_free(&m);
    return rc;
}

int cmd_compare(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"map", no_argument, NULL, 'M'},
        {"from", required_argument, NULL, 'F'},
        {"to", required_argument, NULL, 'T'},
        {"points", required_argument, NULL, 'P'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"plot", required_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_TABLE;
    slew_model_kind kinds[COMPARE_MAX_MODELS] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                   SLEW_MODEL_CASE3, SLEW_MODEL_SERVO,
                                   SLEW_MODEL_OPEN_CLAMPED,
                                   SLEW_MODEL_OPEN_PINNED};
    size_t nk = 6, lo = 0, hi = 0;
    int map = 0, have_range = 0, have_points = 0, have_models = 0, have_to = 0;
    slew_analysis_settings set; /* the map's range and points */
    slew_analysis_defaults(&set);
    int c;
    while ((c = cli_getopt(argc, argv, "m:n:f:o:p:h", longopts)) != -1) {
        switch (c) {
        case 'm':
            if (parse_models(optarg, kinds, &nk))
                return CLI_EXIT_USAGE;
            have_models = 1;
            break;
        case 'n':
            if (parse_modes(optarg, &lo, &hi))
                return CLI_EXIT_USAGE;
            break;
        case 'M':
            map = 1;
            break;
        case 'F':
            if (cli_double("--from", optarg, 0, 1e12, CLI_LO_OPEN, &set.map_from))
                return CLI_EXIT_USAGE;
            have_range = 1;
            break;
        case 'T':
            if (cli_double("--to", optarg, 0, 1e12, CLI_LO_OPEN, &set.map_to))
                return CLI_EXIT_USAGE;
            have_range = have_to = 1;
            break;
        case 'P':
            if (cli_size("--points", optarg, 1, COMPARE_MAX_POINTS, &set.map_points))
                return CLI_EXIT_USAGE;
            have_points = 1;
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
    if (cli_system_operand(argc, argv, &path) != 0)
        return CLI_EXIT_USAGE;
    if (!map && (have_range || have_points))
        return cli_error("%s: --from, --to and --points belong to --map",
                         argv[0]);
    if (map && set.map_points == 1 && have_to)
        return cli_error("%s: --map --points 1 evaluates kL/EI = --from "
                         "only; --to needs --points 2 or more",
                         argv[0]);
    if (map && set.map_points > 1 && !(set.map_to > set.map_from))
        return cli_error("%s: --to (%g) must be above --from (%g)", argv[0],
                         set.map_to, set.map_from);
    if (plotfile && cli_plot_check(plotfile) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    if (map) {
        if (!have_models)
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
    slew_status st = slew_analysis_compare(&sys, kinds, nk, lo, hi, &set, &cmp);
    if (st != SLEW_OK)
        return cli_fail(st, "%s: comparison failed", argv[0]);
    /* plot first: if gnuplot fails, nothing has reached stdout */
    int rc = CLI_EXIT_FAIL;
    cli_file f;
    if ((!plotfile || plot_compare(cmp, plotfile) == 0) &&
        cli_file_open(&f, out) == 0)
        rc = write_result(&f, slew_write_compare(f.fp, cmp, &set,
                                                 cli_format_slew(fmt)));
    slew_compare_free(&cmp);
    return rc;
}
