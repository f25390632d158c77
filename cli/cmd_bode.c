/* slew bode [SYSTEM]: frequency responses per unit theta_ref, exact and
 * truncated, overlaid. The grid is log-spaced plus points clustered around
 * every resonance and antiresonance in range, so that lightly damped peaks
 * are never stepped over. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew bode [SYSTEM] [--model NAME[,NAME...]] [--modes N]\n"
    "                 [--output hub|tip|tipdef|voltage|current|torque]\n"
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
    "                 (V/rad), current (A/rad), torque (N m/rad); default hub.\n"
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

typedef struct {
    const char *name;
    slew_output out;
    const char *unit;
} signal_def;

static const signal_def signals[] = {
    {"hub", SLEW_OUT_HUB_ANGLE, "rad/rad"},
    {"tip", SLEW_OUT_TIP_ANGLE, "rad/rad"},
    {"tipdef", SLEW_OUT_TIP_DEFLECTION, "m/rad"},
    {"voltage", SLEW_OUT_VOLTAGE, "V/rad"},
    {"current", SLEW_OUT_CURRENT, "A/rad"},
    {"torque", SLEW_OUT_TORQUE, "N m/rad"},
};

static const signal_def *find_signal(const char *s)
{
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++)
        if (strcmp(s, signals[i].name) == 0)
            return &signals[i];
    return NULL;
}

typedef struct {
    int exact;
    slew_model_kind kind;
    char label[32];
} series_def;

static int parse_models(const char *text, series_def *m, size_t *n)
{
    char **items;
    size_t ni;
    if (cli_list_split("--model", text, &items, &ni) != 0)
        return -1;
    int rc = 0;
    *n = 0;
    for (size_t i = 0; i < ni && rc == 0; i++) {
        const char *t = items[i];
        series_def *d = &m[*n];
        if (*n == BODE_MAX_MODELS) {
            rc = (cli_error("--model: at most %d models", BODE_MAX_MODELS), -1);
            break;
        }
        memset(d, 0, sizeof *d);
        if (strcmp(t, "exact") == 0) {
            d->exact = 1;
        } else if (slew_model_parse(t, &d->kind) != SLEW_OK) {
            rc = (cli_error("--model: unknown model '%s' (expected exact, "
                            "case1, case2, case3, servo or auto)", t), -1);
            break;
        } else if (d->kind == SLEW_MODEL_OPEN_CLAMPED ||
                   d->kind == SLEW_MODEL_OPEN_PINNED) {
            rc = (cli_error("--model: '%s' is an open-loop model (torque "
                            "input); bode shows responses to theta_ref", t),
                  -1);
            break;
        }
        snprintf(d->label, sizeof d->label, "%s", t);
        (*n)++;
    }
    free(items);
    return rc;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Points around a resonance at frequency im with half-power width |re|
 * (or around an undamped one / a zero on the axis: relative offsets). */
static size_t cluster(double *w, size_t n, double im, double re, double lo,
                      double hi)
{
    static const double off[] = {-8, -4, -2, -1, -0.5, -0.25, 0,
                                 0.25, 0.5, 1, 2, 4, 8};
    static const double rel[] = {-1e-1, -1e-2, -1e-3, -1e-4, -1e-5, -1e-6,
                                 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
    if (!(im > 0))
        return n;
    if (re < 0 && -re > 1e-6 * im) {
        for (size_t k = 0; k < sizeof off / sizeof off[0]; k++) {
            double x = im + off[k] * (-re);
            if (x >= lo && x <= hi)
                w[n++] = x;
        }
    } else {
        for (size_t k = 0; k < sizeof rel / sizeof rel[0]; k++) {
            double x = im * (1 + rel[k]);
            if (x >= lo && x <= hi)
                w[n++] = x;
        }
    }
    return n;
}

/* Removes duplicates of a sorted array. */
static size_t unique(double *w, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (k == 0 || w[i] > w[k - 1])
            w[k++] = w[i];
    return k;
}

typedef struct {
    double *w; /* rad/s */
    size_t n;
    double *mag, *ph; /* nseries x n */
} bode_data;

static int write_out(const bode_data *b, const series_def *m, size_t nm,
                     const signal_def *sig, int hz, cli_format fmt,
                     const char *out)
{
    double f = hz ? SLEW_HZ(1.0) : 1.0;
    const char *wu = hz ? "Hz" : "rad/s";
    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object(), *ws = json_array(), *ss = json_array();
        int bad = !root || !ws || !ss;
        for (size_t i = 0; i < b->n && !bad; i++)
            bad = json_array_append_new(ws, cli_json_real(b->w[i] * f));
        for (size_t j = 0; j < nm && !bad; j++) {
            json_t *o = json_object();
            json_t *mg = cli_json_array(b->mag + j * b->n, b->n, 1);
            json_t *ph = cli_json_array(b->ph + j * b->n, b->n, 1);
            bad = !o || !mg || !ph ||
                  json_object_set_new(o, "model", json_string(m[j].label)) ||
                  json_object_set_new(o, "mag_db", mg) ||
                  json_object_set_new(o, "phase_deg", ph) ||
                  json_array_append_new(ss, o);
        }
        bad = bad || json_object_set_new(root, "output", json_string(sig->name)) ||
              json_object_set_new(root, "unit", json_string(sig->unit)) ||
              json_object_set_new(root, "w_unit", json_string(wu)) ||
              json_object_set_new(root, "phase_unwrapped", json_true()) ||
              json_object_set_new(root, "w", ws) ||
              json_object_set_new(root, "series", ss);
        return cli_json_emit(root, bad, "bode", out);
    }
    cli_file fl;
    if (cli_file_open(&fl, out) != 0)
        return -1;
    if (fmt == CLI_FMT_CSV) {
        fprintf(fl.fp, "w_%s", hz ? "hz" : "rad_s");
        for (size_t j = 0; j < nm; j++)
            fprintf(fl.fp, ",%s_mag_db,%s_phase_deg", m[j].label, m[j].label);
        fputc('\n', fl.fp);
        for (size_t i = 0; i < b->n; i++) {
            fprintf(fl.fp, "%.17g", b->w[i] * f);
            for (size_t j = 0; j < nm; j++)
                fprintf(fl.fp, ",%.17g,%.17g", b->mag[j * b->n + i],
                        b->ph[j * b->n + i]);
            fputc('\n', fl.fp);
        }
        return cli_file_close(&fl);
    }
    fprintf(fl.fp, "Frequency response of %s [%s] per unit theta_ref "
                   "(phase unwrapped)\n\n%14s", sig->name, sig->unit, "");
    for (size_t j = 0; j < nm; j++)
        fprintf(fl.fp, " %25s", m[j].label);
    fprintf(fl.fp, "\n%14s", hz ? "f [Hz]" : "w [rad/s]");
    for (size_t j = 0; j < nm; j++)
        fprintf(fl.fp, " %12s %12s", "mag [dB]", "phase [deg]");
    fputc('\n', fl.fp);
    for (size_t i = 0; i < b->n; i++) {
        fprintf(fl.fp, "%14.7g", b->w[i] * f);
        for (size_t j = 0; j < nm; j++)
            fprintf(fl.fp, " %12.5g %12.5g", b->mag[j * b->n + i],
                    b->ph[j * b->n + i]);
        fputc('\n', fl.fp);
    }
    return cli_file_close(&fl);
}

static int plot_out(const bode_data *b, const series_def *m, size_t nm,
                    const signal_def *sig, int hz, const char *path)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    double f = hz ? SLEW_HZ(1.0) : 1.0;
    fputs("$d << EOD\n", gp);
    for (size_t i = 0; i < b->n; i++) {
        fprintf(gp, "%.10g", b->w[i] * f);
        for (size_t j = 0; j < nm; j++)
            fprintf(gp, " %.8g %.8g", b->mag[j * b->n + i], b->ph[j * b->n + i]);
        fputc('\n', gp);
    }
    fputs("EOD\n", gp);
    char title[160];
    snprintf(title, sizeof title, "Frequency response: %s [%s] per unit "
             "theta_{ref}", sig->name, sig->unit);
    fputs("set multiplot layout 2,1 title ", gp);
    cli_plot_quote(gp, title);
    fprintf(gp, "\nset logscale x\nset format x '10^{%%L}'\nset key outside "
                "right\nset ylabel 'magnitude [dB]'\nunset xlabel\n"
                "set lmargin 12\nset rmargin 22\nset autoscale xfix\n");
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 1)
            fprintf(gp, "set ylabel 'phase [deg] (unwrapped)'\nset xlabel "
                        "'frequency [%s]'\n", hz ? "Hz" : "rad/s");
        fputs("plot ", gp);
        for (size_t j = 0; j < nm; j++) {
            static const char *col[] = {"#66a61e", "#e6ab02", "#1b9e77",
                                        "#d95f02", "#7570b3", "#e7298a",
                                        "#a6761d"};
            const char *cl = m[j].exact ? "black"
                                        : col[(size_t)m[j].kind % 7];
            fprintf(gp, "%s$d using 1:%zu with lines lw %s dt %zu lc rgb '%s' "
                        "title ", j ? ", " : "", 2 + 2 * j + (size_t)panel,
                    m[j].exact ? "3" : "2", m[j].exact ? (size_t)1 : j + 1, cl);
            cli_plot_quote(gp, m[j].label);
        }
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    return cli_plot_close(&pl);
}

int cmd_bode(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"output", required_argument, NULL, 'O'},
        {"signal", required_argument, NULL, 'S'},
        {"from", required_argument, NULL, 'F'},
        {"to", required_argument, NULL, 'T'},
        {"points", required_argument, NULL, 'P'},
        {"at", required_argument, NULL, 'A'},
        {"hz", no_argument, NULL, 'z'},
        {"format", required_argument, NULL, 'f'},
        {"plot", required_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL, *plotfile = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    series_def models[BODE_MAX_MODELS];
    size_t nm = 1, modes = 4, np = 400, nat = 0;
    memset(models, 0, sizeof models);
    models[0].exact = 1;
    snprintf(models[0].label, sizeof models[0].label, "exact");
    const signal_def *sig = &signals[0];
    double from = NAN, to = NAN, *at = NULL;
    int hz = 0, have_points = 0, have_modes = 0;
    int c, rc = CLI_EXIT_USAGE;
    while ((c = cli_getopt(argc, argv, "m:n:f:o:p:h", longopts)) != -1) {
        switch (c) {
        case 'm':
            if (parse_models(optarg, models, &nm))
                goto fail;
            break;
        case 'n':
            if (cli_size("--modes", optarg, 1, SLEW_MODEL_MAX_MODES, &modes))
                goto fail;
            have_modes = 1;
            break;
        case 'O':
        case 'S':
            if (find_signal(optarg))
                sig = find_signal(optarg);
            else if (c == 'O' && (strchr(optarg, '.') || strchr(optarg, '/') ||
                                    strcmp(optarg, "-") == 0)) {
                out = optarg; /* the common meaning: a file */
                if (cli_claim(argv[0], "-o", optarg) != 0)
                    goto fail;
            } else {
                cli_error("--%s: unknown signal '%s' (expected hub, tip, "
                          "tipdef, voltage, current or torque)",
                          c == 'O' ? "output" : "signal", optarg);
                goto fail;
            }
            break;
        case 'F':
            if (cli_double("--from", optarg, 0, 1e15, CLI_LO_OPEN, &from))
                goto fail;
            break;
        case 'T':
            if (cli_double("--to", optarg, 0, 1e15, CLI_LO_OPEN, &to))
                goto fail;
            break;
        case 'P':
            if (cli_size("--points", optarg, 2, BODE_MAX_POINTS, &np))
                goto fail;
            have_points = 1;
            break;
        case 'A':
            free(at);
            at = NULL;
            if (cli_double_list("--at", optarg, 0, 1e15, 0, &at, &nat))
                goto fail;
            if (nat > BODE_MAX_POINTS) {
                cli_error("--at: at most %zu frequencies", BODE_MAX_POINTS);
                goto fail;
            }
            break;
        case 'z':
            hz = 1;
            break;
        case 'f':
            if (cli_format_parse(optarg, CLI_FMT_TABLE | CLI_FMT_CSV | CLI_FMT_JSON,
                                 &fmt) != 0)
                goto fail;
            break;
        case 'o':
            out = optarg;
            break;
        case 'p':
            plotfile = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            free(at);
            return CLI_EXIT_OK;
        default:
            goto fail;
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        goto fail;
    if (cli_system_operand(argc, argv, &path) != 0)
        goto fail;
    if (at && (!isnan(from) || !isnan(to) || have_points)) {
        cli_error("%s: --at excludes --from, --to and --points", argv[0]);
        goto fail;
    }
    int truncated = 0;
    for (size_t j = 0; j < nm; j++)
        truncated |= !models[j].exact;
    if (at && have_modes && !truncated) {
        cli_error("%s: --modes sets the truncated models and the default "
                  "band; with --at and only the exact model it has no effect",
                  argv[0]);
        goto fail;
    }
    if (!isnan(from) && !isnan(to) && !(to > from)) {
        cli_error("%s: --to (%g) must be above --from (%g)", argv[0], to, from);
        goto fail;
    }
    if (plotfile && cli_plot_check(plotfile) != 0)
        goto fail;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        goto fail;
    slew_derived d;
    slew_status st = slew_system_derive(&sys, &d);
    if (st != SLEW_OK) {
        rc = cli_fail(st, "%s: bad system", argv[0]);
        goto fail;
    }
    if (!(d.ratio > 0)) {
        /* Kt > 0 always, and a Kp > 0 whose kL/EI underflows is refused
         * by slew_system_check: here Kp really is 0. */
        cli_error("%s: Kp = 0 (kL/EI = 0): theta_ref does not act, there is "
                  "no response to show", argv[0]);
        goto fail;
    }
    double unit = hz ? 2 * M_PI : 1.0; /* user frequency -> rad/s */

    /* exact poles for the default band and the refinement */
    rc = CLI_EXIT_FAIL;
    size_t nex = modes + 2;
    slew_pole *ex = malloc(nex * sizeof *ex);
    bode_data b = {0};
    slew_model *mdl[BODE_MAX_MODELS] = {0};
    double complex *H = NULL;
    if (!ex) {
        cli_error("%s: out of memory", argv[0]);
        goto done;
    }
    st = slew_exact_poles(&sys, nex, ex, NULL);
    if (st != SLEW_OK) {
        cli_fail(st, "%s: cannot compute the exact poles", argv[0]);
        goto done;
    }
    size_t mpoles_n = 0;
    for (size_t j = 0; j < nm; j++) {
        if (models[j].exact)
            continue;
        mdl[j] = cli_model_create(argv[0], &sys, models[j].kind, modes);
        if (!mdl[j])
            goto done;
        if (models[j].kind == SLEW_MODEL_AUTO)
            snprintf(models[j].label, sizeof models[j].label, "auto (%s)",
                     slew_model_name(mdl[j]->kind));
        mpoles_n += mdl[j]->nstates;
    }
    if (at) {
        b.n = nat;
        b.w = at;
        at = NULL;
        for (size_t i = 0; i < b.n; i++)
            b.w[i] *= unit;
    } else {
        double lo = isnan(from) ? 0.05 * ex[0].wn : from * unit;
        double hi = isnan(to) ? 2 * ex[modes].wn : to * unit;
        if (isnan(from) && !isnan(to) && !(lo < hi))
            lo = hi * 1e-3;
        if (!isnan(from) && isnan(to) && !(hi > lo))
            hi = lo * 1e3;
        if (!(hi > lo) || !(lo > 0)) {
            cli_error("%s: empty band", argv[0]);
            rc = CLI_EXIT_USAGE;
            goto done;
        }
        /* hub zeros (clamped-free frequencies) in the band: how many */
        size_t nz = 0;
        double *zw = NULL;
        if (sig->out == SLEW_OUT_HUB_ANGLE) {
            double bmax = sqrt(hi * d.tau0);
            /* range-checked before the cast; beyond SLEW_MAX_MODES
             * slew_eigen_roots refuses anyway and no zero is clustered */
            double nzd = bmax / M_PI + 2;
            nz = nzd <= (double)SLEW_MAX_MODES ? (size_t)nzd : 0;
            zw = malloc(nz * sizeof *zw);
            slew_bc cl = {SLEW_BC_CLAMPED, 0, 0};
            if (!zw || slew_eigen_roots(&cl, nz, zw) != SLEW_OK)
                nz = 0;
        }
        /* Refuse a band whose hub zeros alone would cluster more
         * frequencies than the output limit, before building the grid. */
        size_t nz_band = 0;
        for (size_t i = 0; i < nz; i++) {
            double wz = zw[i] * zw[i] / d.tau0;
            nz_band += wz >= lo && wz <= hi;
        }
        if (13 * nz_band > BODE_MAX_CLUSTER_POINTS ||
            (double)(np + 13 * nz_band) * (double)nm >
                (double)BODE_MAX_POINTS) {
            free(zw);
            cli_error("%s: the band holds %zu hub zeros, about %zu "
                      "frequencies around them, above the limit of %zu "
                      "points: use a narrower --from/--to, or --at",
                      argv[0], nz_band, 13 * nz_band,
                      BODE_MAX_CLUSTER_POINTS);
            rc = CLI_EXIT_USAGE;
            goto done;
        }
        size_t cap = np + 13 * (nex + mpoles_n) + 12 * nz + 16;
        b.w = malloc(cap * sizeof *b.w);
        if (!b.w) {
            free(zw);
            cli_error("%s: out of memory", argv[0]);
            goto done;
        }
        for (size_t i = 0; i < np; i++)
            b.w[b.n++] = lo * pow(hi / lo, (double)i / (double)(np - 1));
        for (size_t i = 0; i < nex; i++)
            b.n = cluster(b.w, b.n, ex[i].im, ex[i].re, lo, hi);
        for (size_t i = 0; i < nz; i++)
            b.n = cluster(b.w, b.n, zw[i] * zw[i] / d.tau0, 0, lo, hi);
        free(zw);
        for (size_t j = 0; j < nm; j++) {
            if (!mdl[j])
                continue;
            slew_pole *mp = malloc(mdl[j]->nstates * sizeof *mp);
            size_t k = 0;
            if (mp && slew_model_poles(mdl[j], mp, &k) == SLEW_OK)
                for (size_t i = 0; i < k; i++)
                    b.n = cluster(b.w, b.n, mp[i].im, mp[i].re, lo, hi);
            free(mp);
        }
        qsort(b.w, b.n, sizeof *b.w, cmp_d);
        b.n = unique(b.w, b.n);
    }
    /* Bounds before the solves: one per frequency and model, and the
     * output (the clusters around every exact pole and hub zero of a wide
     * band can hold millions of frequencies even for the exact model). */
    if ((double)b.n * (double)nm > (double)BODE_MAX_POINTS) {
        cli_error("%s: %zu frequencies x %zu models is above the limit of "
                  "%zu points (each pole and hub zero in the band adds about "
                  "13): use a narrower --from/--to, or --at",
                  argv[0], b.n, nm, BODE_MAX_POINTS);
        rc = CLI_EXIT_USAGE;
        goto done;
    }
    double work = 0;
    const series_def *heavy = NULL;
    for (size_t j = 0; j < nm; j++) {
        if (!mdl[j])
            continue;
        double n = (double)mdl[j]->nstates;
        work += (double)b.n * n * n * n;
        if (!heavy || mdl[j]->nstates > mdl[heavy - models]->nstates)
            heavy = &models[j];
    }
    if (work > CLI_MAX_WORK) {
        cli_error("%s: %zu frequencies x %s (%zu states) is about %.2g "
                  "operations, above the limit %.0e: use fewer --modes, "
                  "--points or a narrower --from/--to (each pole adds 13 "
                  "points), or --at",
                  argv[0], b.n, heavy->label, mdl[heavy - models]->nstates,
                  work, CLI_MAX_WORK);
        rc = CLI_EXIT_USAGE;
        goto done;
    }
    if (plotfile && b.n * nm > CLI_PLOT_MAX_POINTS) {
        cli_error("%s: --plot: %zu frequencies x %zu models is more than a "
                  "plot takes (%zu points): use fewer --points, --modes or "
                  "models, or no --plot",
                  argv[0], b.n, nm, CLI_PLOT_MAX_POINTS);
        rc = CLI_EXIT_USAGE;
        goto done;
    }
    b.mag = malloc(nm * b.n * sizeof *b.mag);
    b.ph = malloc(nm * b.n * sizeof *b.ph);
    H = malloc(b.n * sizeof *H);
    if (!b.mag || !b.ph || !H) {
        cli_error("%s: out of memory", argv[0]);
        goto done;
    }
    /* In chunks, for the progress of a long run (above about a second). */
    const int slow = work > 1e10;
    double done_work = 0;
    for (size_t j = 0; j < nm; j++) {
        const size_t chunk = slow ? 64 : b.n;
        for (size_t i = 0; i < b.n && st == SLEW_OK; i += chunk) {
            size_t k = b.n - i < chunk ? b.n - i : chunk;
            st = models[j].exact
                     ? slew_exact_freqresp(&sys, sig->out, b.w + i, k, H + i)
                     : slew_model_freqresp(mdl[j], sig->out, b.w + i, k,
                                           H + i);
            if (mdl[j] && slow) {
                double n = (double)mdl[j]->nstates;
                done_work += (double)k * n * n * n;
                cli_progress("slew bode", done_work / work);
            }
        }
        if (st != SLEW_OK) {
            cli_fail(st, "%s: cannot evaluate the response of %s", argv[0],
                     models[j].label);
            goto done;
        }
        double prev = 0;
        for (size_t i = 0; i < b.n; i++) {
            double a = cabs(H[i]);
            if (!isfinite(a)) {
                cli_error("%s: %s: infinite response at %g rad/s (an "
                          "undamped pole)", argv[0], models[j].label, b.w[i]);
                goto done;
            }
            /* floor: an exact zero on the grid gives -6000 dB, not -inf */
            b.mag[j * b.n + i] = 20 * log10(fmax(a, 1e-300));
            double p = carg(H[i]) * (180 / M_PI);
            if (i > 0)
                p -= 360 * floor((p - prev + 180) / 360);
            b.ph[j * b.n + i] = p;
            prev = p;
        }
    }
    if (slow)
        cli_progress("slew bode", 1.0);
    /* plot first: if gnuplot fails, nothing has reached stdout */
    rc = plotfile && plot_out(&b, models, nm, sig, hz, plotfile) ? CLI_EXIT_FAIL : 0;
    if (rc == 0)
        rc = write_out(&b, models, nm, sig, hz, fmt, out) ? CLI_EXIT_FAIL : 0;
done:
    for (size_t j = 0; j < BODE_MAX_MODELS; j++)
        slew_model_free(&mdl[j]);
    free(ex);
    free(b.w);
    free(b.mag);
    free(b.ph);
    free(H);
fail:
    free(at);
    return rc;
}
