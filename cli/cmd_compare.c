/* slew compare [SYSTEM]: every truncated model against the exact closed
 * loop (pole errors, response errors, verdicts), or with --map the kL/EI
 * sweep of where each model gets the first two poles within 1%. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "slew_analysis.h"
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

/* One colour per model kind, the same in every plot. */
static const char *colour(slew_model_kind k)
{
    static const char *c[] = {"#66a61e", "#e6ab02", "#1b9e77", "#d95f02",
                              "#7570b3", "#e7298a", "#a6761d"};
    return (size_t)k < sizeof c / sizeof c[0] ? c[k] : "#666666";
}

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

/* The verdict's words (the writers' sentence, default thresholds). */
static const char *verdict_words(const slew_compare_row *r)
{
    static char buf[240];
    slew_verdict_text(r, NULL, buf, sizeof buf);
    return buf;
}

/* The dense linear algebra of a comparison, in CLI_MAX_WORK's units: per
 * model and mode count N (2N + 2 states at most), its eigenvalues and, for
 * a closed loop, two responses on a band grid of about 300 + 26 N
 * frequencies (13 around each exact and model pole in the band); per map
 * point, the eigenvalues only. */
static double compare_work(const slew_model_kind *k, size_t nk, size_t lo,
                           size_t hi, size_t map_points)
{
    double work = 0;
    for (size_t n = lo; n <= hi; n++) {
        double states = 2.0 * (double)n + 2, cube = states * states * states;
        for (size_t i = 0; i < nk; i++) {
            int open = k[i] == SLEW_MODEL_OPEN_CLAMPED ||
                       k[i] == SLEW_MODEL_OPEN_PINNED;
            double solves = map_points
                                ? (double)map_points * CLI_WORK_EIG
                                : CLI_WORK_EIG +
                                      (open ? 0 : 2 * (300 + 26 * (double)n));
            work += solves * cube;
        }
    }
    return work;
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

static json_t *jnum(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

/* ---- comparison ------------------------------------------------------ */

static int write_compare(const slew_compare *c, cli_format fmt,
                         const char *out)
{
    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object(), *ex = json_array(), *ms = json_array();
        int bad = !root || !ex || !ms;
        for (size_t i = 0; i < c->nexact && !bad; i++) {
            json_t *o = json_object();
            bad = !o || json_object_set_new(o, "re", jnum(c->exact[i].re)) ||
                  json_object_set_new(o, "im", jnum(c->exact[i].im)) ||
                  json_object_set_new(o, "wn", jnum(c->exact[i].wn)) ||
                  json_object_set_new(o, "zeta", jnum(c->exact[i].zeta)) ||
                  json_array_append_new(ex, o);
        }
        for (size_t i = 0; i < c->nrows && !bad; i++) {
            const slew_compare_row *r = &c->rows[i];
            json_t *o = json_object(), *pe = json_array();
            bad = !o || !pe;
            for (size_t k = 0; k < r->npoles && !bad; k++)
                bad = json_array_append_new(pe, jnum(r->pole_rel_errors[k]));
            bad = bad ||
                  json_object_set_new(o, "model",
                                      json_string(slew_model_name(r->kind))) ||
                  json_object_set_new(o, "modes", json_integer((json_int_t)r->modes)) ||
                  json_object_set_new(o, "status",
                                      json_string(slew_status_str(r->status))) ||
                  json_object_set_new(o, "pole_rel_errors", pe) ||
                  json_object_set_new(o, "hub_response_error", jnum(r->hub_error)) ||
                  json_object_set_new(o, "tip_response_error", jnum(r->tip_error)) ||
                  json_object_set_new(o, "hub_dc_error", jnum(r->hub_dc_error)) ||
                  json_object_set_new(o, "band_rad_s", jnum(r->band)) ||
                  json_object_set_new(o, "undamped_resonance_rad_s",
                                      r->undamped_at > 0 ? json_real(r->undamped_at)
                                                         : json_null()) ||
                  json_object_set_new(o, "verdict", json_string(verdict_words(r))) ||
                  json_array_append_new(ms, o);
        }
        bad = bad || json_object_set_new(root, "exact_poles", ex) ||
              json_object_set_new(root, "counted",
                                  json_integer((json_int_t)c->counted)) ||
              json_object_set_new(root, "models", ms);
        return cli_json_emit(root, bad, "compare", out);
    }
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return -1;
    if (fmt == CLI_FMT_CSV) {
        fputs("model,modes,status,pole,exact_wn,pole_rel_error,"
              "hub_response_error,tip_response_error,hub_dc_error\n", f.fp);
        for (size_t i = 0; i < c->nrows; i++) {
            const slew_compare_row *r = &c->rows[i];
            for (size_t k = 0; k < r->npoles; k++)
                fprintf(f.fp, "%s,%zu,%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                        slew_model_name(r->kind), r->modes,
                        slew_status_str(r->status), k + 1, c->exact[k].wn,
                        r->pole_rel_errors[k], r->hub_error, r->tip_error,
                        r->hub_dc_error);
            if (r->npoles == 0)
                fprintf(f.fp, "%s,%zu,%s,,,,,,\n", slew_model_name(r->kind),
                        r->modes, slew_status_str(r->status));
        }
        return cli_file_close(&f);
    }
    fprintf(f.fp, "Exact closed-loop poles (%zu roots counted by the argument "
                  "principle)\n\n%4s %15s %15s %15s %11s\n",
            c->counted, "#", "re [rad/s]", "im [rad/s]", "wn [rad/s]", "zeta");
    for (size_t i = 0; i < c->nexact; i++)
        fprintf(f.fp, "%4zu %15.8g %15.8g %15.8g %11.4g\n", i + 1,
                c->exact[i].re, c->exact[i].im, c->exact[i].wn,
                c->exact[i].zeta);
    fprintf(f.fp, "\n%-13s %5s %11s %11s %11s %11s %11s  %s\n", "model",
            "modes", "pole 1 [%]", "pole 2 [%]", "worst [%]", "hub [%]",
            "tip [%]", "verdict");
    for (size_t i = 0; i < c->nrows; i++) {
        const slew_compare_row *r = &c->rows[i];
        double worst = 0;
        for (size_t k = 0; k < r->npoles; k++)
            worst = fmax(worst, r->pole_rel_errors[k]);
        char p1[16] = "-", p2[16] = "-", pw[16] = "-", hb[16] = "-",
             tp[16] = "-";
        if (r->npoles > 0) {
            snprintf(p1, sizeof p1, "%.3g", 100 * r->pole_rel_errors[0]);
            snprintf(pw, sizeof pw, "%.3g", 100 * worst);
        }
        if (r->npoles > 1)
            snprintf(p2, sizeof p2, "%.3g", 100 * r->pole_rel_errors[1]);
        if (!isnan(r->hub_error))
            snprintf(hb, sizeof hb, "%.3g", 100 * r->hub_error);
        if (!isnan(r->tip_error))
            snprintf(tp, sizeof tp, "%.3g", 100 * r->tip_error);
        fprintf(f.fp, "%-13s %5zu %11s %11s %11s %11s %11s  %s\n",
                slew_model_name(r->kind), r->modes, p1, p2, pw, hb, tp,
                verdict_words(r));
    }
    fputs("\nPole errors against the nearest model pole; hub/tip: relative "
          "H-infinity error of the response over the band the model "
          "resolves.\n", f.fp);
    return cli_file_close(&f);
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
                    "title ", b, colour(kinds[b]));
        cli_plot_quote(gp, names[b]);
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
}

/* ---- map ------------------------------------------------------------- */

typedef struct {
    double *ratio;
    double *err; /* nk x np, NAN where the model cannot be built */
    size_t np, nk;
} map_data;

static int write_map(const map_data *m, const slew_model_kind *k,
                     const slew_derived *d, size_t modes, cli_format fmt,
                     const char *out)
{
    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object(), *ms = json_array();
        json_t *r = cli_json_array(m->ratio, m->np, 1);
        int bad = !root || !ms || !r;
        for (size_t j = 0; j < m->nk && !bad; j++) {
            json_t *o = json_object(), *e = json_array(), *w = json_array();
            bad = !o || !e || !w;
            for (size_t i = 0; i < m->np && !bad; i++) {
                double x = m->err[j * m->np + i];
                bad = json_array_append_new(e, jnum(x)) ||
                      json_array_append_new(w, json_boolean(isfinite(x) && x < 0.01));
            }
            bad = bad ||
                  json_object_set_new(o, "model", json_string(slew_model_name(k[j]))) ||
                  json_object_set_new(o, "first_two_rel_error", e) ||
                  json_object_set_new(o, "within_1pct", w) ||
                  json_array_append_new(ms, o);
        }
        bad = bad || json_object_set_new(root, "ratio", r) ||
              json_object_set_new(root, "hub_inertia_nd", jnum(d->hub_inertia_nd)) ||
              json_object_set_new(root, "damping_nd", jnum(d->damping_nd)) ||
              json_object_set_new(root, "modes", json_integer((json_int_t)modes)) ||
              json_object_set_new(root, "models", ms);
        return cli_json_emit(root, bad, "compare", out);
    }
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return -1;
    int csv = fmt == CLI_FMT_CSV;
    if (!csv)
        fprintf(f.fp, "Worst relative error [%%] of the first two poles, %zu "
                      "modes, j = %.4g, b = %.4g (* = within 1%%, - = cannot "
                      "be built)\n\n", modes, d->hub_inertia_nd, d->damping_nd);
    fprintf(f.fp, csv ? "ratio" : "%12s", csv ? "" : "kL/EI");
    for (size_t j = 0; j < m->nk; j++)
        fprintf(f.fp, csv ? ",%s" : " %13s", slew_model_name(k[j]));
    fputc('\n', f.fp);
    for (size_t i = 0; i < m->np; i++) {
        fprintf(f.fp, csv ? "%.17g" : "%12.4g", m->ratio[i]);
        for (size_t j = 0; j < m->nk; j++) {
            double x = m->err[j * m->np + i];
            if (csv)
                fprintf(f.fp, isfinite(x) ? ",%.17g" : ",", x);
            else if (!isfinite(x))
                fprintf(f.fp, " %13s", "-");
            else
                fprintf(f.fp, " %12.3g%c", 100 * x, x < 0.01 ? '*' : ' ');
        }
        fputc('\n', f.fp);
    }
    return cli_file_close(&f);
}

static int plot_map(const map_data *m, const slew_model_kind *k, size_t modes,
                    const slew_derived *d, const char *path)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    char title[160];
    snprintf(title, sizeof title,
             "First two closed-loop poles against the exact solution (%zu "
             "modes, j = %.3g, b = %.3g)", modes, d->hub_inertia_nd,
             d->damping_nd);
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
                    "'%s' title ", j, j + 4, colour(k[j]));
        cli_plot_quote(gp, slew_model_name(k[j]));
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
}

static int run_map(const slew_system *sys, const slew_model_kind *k,
                   size_t nk, size_t modes, double from, double to,
                   size_t np, cli_format fmt, const char *out,
                   const char *plotfile)
{
    slew_derived d;
    slew_status st = slew_system_derive(sys, &d);
    if (st != SLEW_OK)
        return cli_fail(st, "compare: bad system");
    if (!(sys->Kt > 0))
        return cli_error("compare: --map needs Kt > 0 (kL/EI is swept through "
                         "Kp)");
    map_data m = {malloc(np * sizeof(double)), malloc(np * nk * sizeof(double)),
                  np, nk};
    if (!m.ratio || !m.err) {
        free(m.ratio);
        free(m.err);
        return cli_error("compare: out of memory");
    }
    int rc = 0;
    for (size_t i = 0; i < np && rc == 0; i++) {
        m.ratio[i] = np == 1 ? from : from * pow(to / from, (double)i / (double)(np - 1));
        for (size_t j = 0; j < nk; j++) {
            double e = NAN;
            st = slew_compare_first_two(sys, m.ratio[i], k[j], modes, &e);
            if (st == SLEW_ERR_COUNT || st == SLEW_ERR_NOMEM ||
                st == SLEW_ERR_NOCONV) {
                rc = cli_fail(st, "compare: kL/EI = %g, model %s", m.ratio[i],
                              slew_model_name(k[j]));
                break;
            }
            m.err[j * np + i] = st == SLEW_OK ? e : NAN;
        }
        cli_progress("compare --map", (double)(i + 1) / (double)np);
    }
    if (rc == 0 && plotfile)
        rc = plot_map(&m, k, modes, &d, plotfile) ? CLI_EXIT_FAIL : 0;
    if (rc == 0)
        rc = write_map(&m, k, &d, modes, fmt, out) ? CLI_EXIT_FAIL : 0;
    free(m.ratio);
    free(m.err);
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
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_kind kinds[COMPARE_MAX_MODELS] = {SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,
                                   SLEW_MODEL_CASE3, SLEW_MODEL_SERVO,
                                   SLEW_MODEL_OPEN_CLAMPED,
                                   SLEW_MODEL_OPEN_PINNED};
    size_t nk = 6, lo = 0, hi = 0, np = 57;
    int map = 0, have_range = 0, have_points = 0, have_models = 0, have_to = 0;
    double from = 1e-3, to = 1e4;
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
            if (cli_double("--from", optarg, 0, 1e12, CLI_LO_OPEN, &from))
                return CLI_EXIT_USAGE;
            have_range = 1;
            break;
        case 'T':
            if (cli_double("--to", optarg, 0, 1e12, CLI_LO_OPEN, &to))
                return CLI_EXIT_USAGE;
            have_range = have_to = 1;
            break;
        case 'P':
            if (cli_size("--points", optarg, 1, COMPARE_MAX_POINTS, &np))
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
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        return CLI_EXIT_USAGE;
    if (cli_system_operand(argc, argv, &path) != 0)
        return CLI_EXIT_USAGE;
    if (!map && (have_range || have_points))
        return cli_error("%s: --from, --to and --points belong to --map",
                         argv[0]);
    if (map && np == 1 && have_to)
        return cli_error("%s: --map --points 1 evaluates kL/EI = --from "
                         "only; --to needs --points 2 or more",
                         argv[0]);
    if (map && np > 1 && !(to > from))
        return cli_error("%s: --to (%g) must be above --from (%g)", argv[0],
                         to, from);
    if (plotfile && cli_plot_check(plotfile) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    if (map) {
        if (!have_models)
            nk = 4; /* the closed-loop models: case1, case2, case3, servo */
        for (size_t i = 0; i < nk; i++)
            if (kinds[i] == SLEW_MODEL_OPEN_CLAMPED ||
                kinds[i] == SLEW_MODEL_OPEN_PINNED)
                return cli_error("%s: --map sweeps the servo stiffness; '%s' "
                                 "is an open-loop model", argv[0],
                                 slew_model_name(kinds[i]));
        if (lo != hi)
            return cli_error("%s: --map takes one mode count (--modes N)",
                             argv[0]);
        size_t modes = lo ? lo : 4;
        if (refuse_work(compare_work(kinds, nk, modes, modes, np), argv[0], 1))
            return CLI_EXIT_USAGE;
        return run_map(&sys, kinds, nk, modes, from, to, np, fmt, out,
                       plotfile);
    }
    if (!lo) {
        lo = 1;
        hi = 6;
    }
    if (refuse_work(compare_work(kinds, nk, lo, hi, 0), argv[0], 0))
        return CLI_EXIT_USAGE;
    slew_compare *cmp = NULL;
    slew_status st = slew_compare_run(&sys, kinds, nk, lo, hi, &cmp);
    if (st != SLEW_OK)
        return cli_fail(st, "%s: comparison failed", argv[0]);
    /* plot first: if gnuplot fails, nothing has reached stdout */
    int rc = plotfile ? plot_compare(cmp, plotfile) : 0;
    if (rc == 0)
        rc = write_compare(cmp, fmt, out);
    slew_compare_free(&cmp);
    return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
