/* slew modes: mass-normalized mode shapes on a grid; the plot reproduces
 * the paper's Fig. 4 unless a hub condition is given. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew modes [--bc clamped|pinned|spring] [--ratio K] [--hub-inertia J]\n"
    "                  [--modes N] [--points P] [--plot FILE]\n"
    "                  [--format table|csv|json] [-o FILE]\n"
    "\n"
    "Mass-normalized mode shapes phi_i(xi) (int phi^2 + j phi'(0)^2 = 1,\n"
    "phi(1) > 0) on P equally spaced points xi_k = k/(P-1) of [0, 1], xi =\n"
    "x/L, nondimensional. Stable for any mode number (decaying exponentials,\n"
    "no cosh/sinh cancellation).\n"
    "\n"
    "  --bc KIND            clamped, pinned or spring (default spring)\n"
    "  --ratio K            kappa = kL/EI for spring: 0, 1e-300..1e308 or inf\n"
    "                       (default 1)\n"
    "  --hub-inertia J      j = J/(rho L^3) for spring, 0..1e12 (default 0)\n"
    "  --modes N            modes 1..N, 1 <= N <= 10000 (default 3)\n"
    "  --points P           grid points, 2..1000000 (default 101); N P <= 1e7\n"
    "  --plot FILE          plot (.svg or .png). Without --bc/--ratio/\n"
    "                       --hub-inertia it is the paper's Fig. 4: modes 1-3\n"
    "                       for kL/EI = 1e3, 10, 1, 1e-2; otherwise the\n"
    "                       first min(N, 10) modes listed\n" CLI_FORMAT_HELP
    "  -o, --output FILE    write the data to FILE instead of standard output\n"
    "  -h, --help           this text\n"
    "JSON: {\"bc\", \"ratio\", \"hub_inertia\", \"xi\": [...], \"modes\": [{\"index\",\n"
    "\"beta\", \"phi\": [...]}, ...]}.\n";

static const char *bc_name(slew_bc_kind k)
{
    return k == SLEW_BC_CLAMPED ? "clamped"
           : k == SLEW_BC_PINNED ? "pinned"
                                 : "spring";
}

/* Shapes of modes[0..n-1] at xi[0..np-1] into phi (row i = mode i). */
static void shapes(const slew_mode *m, size_t n, const double *xi, size_t np,
                   double *phi)
{
    for (size_t i = 0; i < n; i++)
        slew_mode_eval_many(&m[i], xi, np, phi + i * np);
}

/* Curves of a plot: more are unreadable (the data keeps all modes). */
#define PLOT_MAX_CURVES ((size_t)10)

/* The grid points a plot of `curves` curves shows: every stride-th, and
 * the last (xi = 1), so that the plot sends gnuplot at most
 * CLI_PLOT_MAX_POINTS points. */
static size_t plot_stride(size_t np, size_t curves)
{
    size_t per = CLI_PLOT_MAX_POINTS / curves;
    return (np + per - 3) / (per - 1); /* ceil((np - 1) / (per - 1)) */
}

static size_t plot_next(size_t k, size_t np, size_t stride)
{
    return k + 1 == np ? np : (k + stride < np ? k + stride : np - 1);
}

/* Fig. 4: modes 1..3 for four ratios, one panel per mode. */
static int plot_fig4(const char *path, const double *xi, size_t np)
{
    static const double ratios[4] = {1e3, 10.0, 1.0, 1e-2};
    slew_mode m[4][3];
    for (int r = 0; r < 4; r++) {
        slew_bc bc = {SLEW_BC_SPRING, ratios[r], 0.0};
        slew_status st = slew_modes(&bc, 3, m[r]);
        if (st != SLEW_OK)
            return cli_fail(st, "modes: Fig. 4 modes for kL/EI = %g",
                            ratios[r]),
                   -1;
    }
    double *phi = malloc(np * sizeof *phi);
    if (!phi)
        return cli_fail(SLEW_ERR_NOMEM, "modes"), -1;
    cli_plot p;
    if (cli_plot_open(&p, path) != 0) {
        free(phi);
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        for (int r = 0; r < 4; r++) {
            fprintf(p.gp, "$m%d_%d << EOD\n", i + 1, r);
            slew_mode_eval_many(&m[r][i], xi, np, phi);
            for (size_t k = 0, st = plot_stride(np, 3 * 4); k < np;
                 k = plot_next(k, np, st))
                fprintf(p.gp, "%.10g %.10g\n", xi[k], phi[k]);
            fputs("EOD\n", p.gp);
        }
    }
    fputs("set multiplot layout 3,1 title 'Mass-normalized modes of the "
          "pinned/spring-free beam for varying compliance ratio kL/EI "
          "(paper Fig. 4)'\n"
          "set key outside right top\n"
          "set xrange [0:1]\n",
          p.gp);
    for (int i = 0; i < 3; i++) {
        fprintf(p.gp,
                "set title 'mode %d'\n"
                "set ylabel 'phi_%d(x/L) (nondimensional)'\n"
                "%s\n",
                i + 1, i + 1,
                i == 2 ? "set xlabel 'x/L, position along the beam "
                         "(nondimensional)'"
                       : "unset xlabel");
        fputs("plot ", p.gp);
        for (int r = 0; r < 4; r++)
            fprintf(p.gp,
                    "%s$m%d_%d with lines lw 2 title 'kL/EI = %g, a_%dL = "
                    "%.4f'",
                    r ? ", " : "", i + 1, r, ratios[r], i + 1, m[r][i].beta);
        fputc('\n', p.gp);
    }
    fputs("unset multiplot\n", p.gp);
    free(phi);
    return cli_plot_close(&p);
}

static int plot_modes(const char *path, const slew_bc *bc, const slew_mode *m,
                      size_t n, const double *xi, size_t np,
                      const double *phi)
{
    cli_plot p;
    if (cli_plot_open(&p, path) != 0)
        return -1;
    if (n > PLOT_MAX_CURVES)
        n = PLOT_MAX_CURVES; /* and only their columns go to gnuplot */
    fputs("$d << EOD\n", p.gp);
    for (size_t k = 0, st = plot_stride(np, n); k < np; k = plot_next(k, np, st)) {
        fprintf(p.gp, "%.10g", xi[k]);
        for (size_t i = 0; i < n; i++)
            fprintf(p.gp, " %.10g", phi[i * np + k]);
        fputc('\n', p.gp);
    }
    fputs("EOD\n", p.gp);
    char what[96];
    if (bc->kind == SLEW_BC_SPRING)
        snprintf(what, sizeof what, "spring hub, kL/EI = %g, j = %g",
                 bc->ratio, bc->hub_inertia);
    else
        snprintf(what, sizeof what, "%s hub", bc_name(bc->kind));
    fprintf(p.gp,
            "set title 'Mass-normalized mode shapes, %s'\n"
            "set xlabel 'x/L, position along the beam (nondimensional)'\n"
            "set ylabel 'phi_i(x/L) (nondimensional)'\n"
            "set xrange [0:1]\nset key outside right top\n",
            what);
    fputs("plot ", p.gp);
    for (size_t i = 0; i < n; i++)
        fprintf(p.gp, "%s$d using 1:%zu with lines lw 2 title 'mode %zu, "
                      "a_{%zu}L = %.4f'",
                i ? ", " : "", i + 2, i + 1, i + 1, m[i].beta);
    fputc('\n', p.gp);
    return cli_plot_close(&p);
}

static int emit_json(const char *out, const slew_bc *bc, const slew_mode *m,
                     size_t n, const double *xi, size_t np, const double *phi)
{
    json_t *root = json_object(), *arr = json_array();
    json_t *jx = cli_json_array(xi, np, 1);
    int bad = !root || !arr || !jx;
    double ratio = bc->kind == SLEW_BC_CLAMPED  ? INFINITY
                   : bc->kind == SLEW_BC_PINNED ? 0.0
                                                : bc->ratio;
    bad = bad || json_object_set_new(root, "bc", json_string(bc_name(bc->kind)));
    bad = bad || json_object_set_new(root, "ratio", isinf(ratio)
                                                        ? json_string("inf")
                                                        : json_real(ratio));
    bad = bad ||
          json_object_set_new(root, "hub_inertia",
                              json_real(bc->kind == SLEW_BC_SPRING
                                            ? bc->hub_inertia
                                            : 0.0));
    bad = bad || json_object_set(root, "xi", jx) != 0;
    for (size_t i = 0; i < n && !bad; i++) {
        json_t *o = json_object(), *jp = cli_json_array(phi + i * np, np, 1);
        bad = !o || !jp || json_array_append_new(arr, o) != 0;
        bad = bad || json_object_set_new(o, "index", json_integer((json_int_t)(i + 1)));
        bad = bad || json_object_set_new(o, "beta", cli_json_real(m[i].beta));
        bad = bad || json_object_set(o, "phi", jp) != 0;
        json_decref(jp);
        if (!o)
            break;
    }
    bad = bad || json_object_set(root, "modes", arr) != 0;
    int rc = cli_json_emit(root, bad, "modes", out);
    json_decref(jx);
    json_decref(arr);
    return rc;
}

static int emit_text(const char *out, cli_format fmt, const slew_bc *bc,
                     const slew_mode *m, size_t n, const double *xi,
                     size_t np, const double *phi)
{
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return -1;
    int csv = fmt == CLI_FMT_CSV;
    if (!csv) {
        if (bc->kind == SLEW_BC_SPRING)
            fprintf(f.fp, "Hub: spring, kL/EI = %.10g, j = %.10g\n", bc->ratio,
                    bc->hub_inertia);
        else
            fprintf(f.fp, "Hub: %s\n", bc_name(bc->kind));
        fputs("Mass-normalized mode shapes phi_i(xi), xi = x/L "
              "(nondimensional)\n\n",
              f.fp);
        fprintf(f.fp, "%12s", "beta:");
        for (size_t i = 0; i < n; i++)
            fprintf(f.fp, " %20.15g", m[i].beta);
        fputc('\n', f.fp);
        fprintf(f.fp, "%12s", "xi");
        for (size_t i = 0; i < n; i++) {
            char h[32];
            snprintf(h, sizeof h, "phi_%zu", i + 1);
            fprintf(f.fp, " %20s", h);
        }
        fputc('\n', f.fp);
    } else {
        fputs("xi", f.fp);
        for (size_t i = 0; i < n; i++)
            fprintf(f.fp, ",phi_%zu", i + 1);
        fputc('\n', f.fp);
    }
    const int slow = n * np > 1000000; /* about a second of text */
    for (size_t k = 0; k < np; k++) {
        if (slow && k % 1024 == 0)
            cli_progress("slew modes", (double)k / (double)np);
        fprintf(f.fp, csv ? "%.17g" : "%12.8f", xi[k]);
        for (size_t i = 0; i < n; i++)
            fprintf(f.fp, csv ? ",%.17g" : " %20.15g", phi[i * np + k]);
        fputc('\n', f.fp);
    }
    if (slow)
        cli_progress("slew modes", 1.0);
    return cli_file_close(&f);
}

int cmd_modes(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"bc", required_argument, NULL, 'b'},
        {"ratio", required_argument, NULL, 'k'},
        {"hub-inertia", required_argument, NULL, 'j'},
        {"modes", required_argument, NULL, 'n'},
        {"points", required_argument, NULL, 'p'},
        {"plot", required_argument, NULL, 'P'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    slew_bc bc = {SLEW_BC_SPRING, 1.0, 0.0};
    int have[3] = {0, 0, 0}; /* --bc, --ratio, --hub-inertia given */
    size_t n = 3, np = 101;
    const char *out = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", longopts)) != -1) {
        switch (c) {
        case 'n':
            if (cli_size("--modes", optarg, 1, MODES_MAX_MODES, &n) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'p':
            if (cli_size("--points", optarg, 2, MODES_MAX_POINTS, &np) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'P':
            plot = optarg;
            break;
        default: {
            int r = cli_bc_option(c, argv[0], &bc, have);
            if (r < 0)
                r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("modes: unexpected argument '%s' (see 'slew modes "
                         "--help')",
                         argv[optind]);
    int bad = cli_bc_finish(argv[0], &bc, have);
    if (bad)
        return bad;
    if (n * np > MODES_MAX_VALUES)
        return cli_error("modes: --modes x --points = %zu exceeds %zu", n * np,
                         MODES_MAX_VALUES);

    slew_mode *m = malloc(n * sizeof *m);
    double *xi = malloc(np * sizeof *xi);
    double *phi = malloc(n * np * sizeof *phi);
    int rc = CLI_EXIT_OK;
    if (!m || !xi || !phi) {
        rc = cli_fail(SLEW_ERR_NOMEM, "modes");
        goto done;
    }
    for (size_t k = 0; k < np; k++)
        xi[k] = (double)k / (double)(np - 1);
    slew_status st = slew_modes(&bc, n, m);
    if (st != SLEW_OK) {
        rc = cli_fail(st, "modes: cannot compute the modes");
        goto done;
    }
    shapes(m, n, xi, np, phi);
    if (plot) {
        int prc = (have[0] || have[1] || have[2])
                      ? plot_modes(plot, &bc, m, n, xi, np, phi)
                      : plot_fig4(plot, xi, np);
        if (prc != 0) {
            rc = CLI_EXIT_FAIL;
            goto done;
        }
    }
    if (fmt == CLI_FMT_JSON)
        rc = emit_json(out, &bc, m, n, xi, np, phi) == 0 ? CLI_EXIT_OK
                                                          : CLI_EXIT_FAIL;
    else
        rc = emit_text(out, fmt, &bc, m, n, xi, np, phi) == 0 ? CLI_EXIT_OK
                                                               : CLI_EXIT_FAIL;
done:
    free(m);
    free(xi);
    free(phi);
    return rc;
}
