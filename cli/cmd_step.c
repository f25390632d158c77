/* slew step [SYSTEM] --model NAME[,NAME...]: slew maneuvers in time.
 * Argument handling and formatting only: the discretization, profiles and
 * stepping are slew_sim_* in src/sim.c. Rows are streamed to the output in
 * chunks (JSON too: one pass per series), so memory does not grow with the
 * number of samples. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew step [SYSTEM] [--model NAME[,NAME...]] [--modes N]\n"
    "                 [--profile step|ramp|cycloidal|quintic|sine|free]\n"
    "                 [--angle RAD] [--duration T] [--time T_END] [--dt DT]\n"
    "                 [--x0 LIST] [--format table|csv|json] [--plot FILE]\n"
    "                 [-o FILE]\n"
    "\n"
    "Time response of truncated models to a reference profile theta_ref(t)\n"
    "from rest, by an exact discretization (matrix exponential, cubic\n"
    "Hermite hold of the profile: exact for step and ramp, within\n"
    "dt^4 max|u''''|/384 for the smooth profiles), sampled at t_k = k dt,\n"
    "t_0 = 0 included. Outputs: hub_angle [rad], tip_deflection [m],\n"
    "tip_angle [rad], voltage [V], current [A], torque [N m], and theta_ref.\n"
    "\n"
    "  --model LIST    comma-separated models (default auto): open-clamped,\n"
    "                  open-pinned, case1, case2, case3, servo, auto, all on\n"
    "                  one time grid. For the open loops the input is the\n"
    "                  motor torque [N m] (column torque_in, --angle gives\n"
    "                  it); open and closed loops cannot share a run\n"
    "  --modes N       basis modes 1..200 (default 5; case3 keeps 2..N)\n"
    "  --profile P     step (default), ramp (ramp and hold), cycloidal,\n"
    "                  quintic (minimum jerk), sine (period = duration, for\n"
    "                  frequency checks), free (zero input from --x0, or from\n"
    "                  rest at theta_ref = --angle when --x0 is not given)\n"
    "  --angle A       final angle [rad] (default 1: a response per radian)\n"
    "  --duration T    maneuver time [s] (default 2 periods of the slowest\n"
    "                  oscillating pole)\n"
    "  --time T_END    last sample time [s] (default duration + 3 slowest\n"
    "                  periods; 5 periods for step and free)\n"
    "  --dt DT         output step [s] (default: 20 samples per period of the\n"
    "                  fastest pole and duration/400, rounded down to 1, 2 or\n"
    "                  5 x 10^k, coarsened to at most 200000 samples). A step\n"
    "                  above pi / (fastest frequency) aliases that mode in the\n"
    "                  samples (they stay exact): a warning says so\n"
    "  --x0 LIST       initial state, nstates values in the order of 'slew\n"
    "                  model' (one model only)\n"
    "  --format F      table, csv, or json (default: from -o FILE's .txt,\n"
    "                  .csv or .json, else table)\n"
    "  --plot FILE     hub angle, tip deflection and voltage against time\n"
    "                  (.svg or .png)\n"
    "  -o, --output FILE   write to FILE instead of standard output\n"
    "  -h, --help      this text\n"
    "\n"
    "At most 10000000 samples in all (models x samples).\n";

#define DEFAULT_SAMPLES 200000.0
#define CHUNK 2048
#define PLOT_POINTS 4000

/* Columns after t, in output order: theta_ref, then the model outputs. */
#define NCOL (1 + SLEW_OUT_COUNT)

/* The input column is theta_ref [rad] for closed loops, the motor torque
 * [N m] for the open loops (a run holds one kind only). */
static const char *col_name(int c, int closed)
{
    if (c == 0)
        return closed ? "theta_ref" : "torque_in";
    return slew_output_name((slew_output)(c - 1));
}

typedef struct {
    slew_model *m[STEP_MAX_MODELS];
    slew_sim *s[STEP_MAX_MODELS];
    const char *name[STEP_MAX_MODELS];
    slew_model_kind kind[STEP_MAX_MODELS];
    size_t nm;
    size_t nsamples;
    double dt;
    double *buf_t, *buf_u, *buf_y;
} job;

static void job_free(job *j)
{
    for (size_t i = 0; i < j->nm; i++) {
        slew_sim_free(&j->s[i]);
        slew_model_free(&j->m[i]);
    }
    free(j->buf_t);
    free(j->buf_u);
    free(j->buf_y);
}

/* Progress over all passes (only shown on a terminal, and only for runs
 * long enough to matter). */
typedef struct {
    double done, total;
} progress;

static void tick(progress *p, size_t rows)
{
    p->done += (double)rows;
    if (p->total > 4e6 && fmod(p->done, 262144.0) < (double)rows)
        cli_progress("slew step", p->done / p->total);
}

/* One pass over model i: reset, then rows in chunks to fn. */
typedef int (*row_fn)(void *ctx, size_t k0, size_t n, const double *t,
                      const double *u, const double *y);

static int pass(job *j, size_t i, row_fn fn, void *ctx, progress *pr)
{
    slew_sim *s = j->s[i];
    slew_sim_rewind(s);
    for (size_t k = 0; k < j->nsamples;) {
        size_t n = j->nsamples - k < CHUNK ? j->nsamples - k : CHUNK;
        slew_status st = slew_sim_run(s, n, j->buf_t, j->buf_u, j->buf_y, NULL);
        if (st != SLEW_OK) {
            cli_fail(st, "step: model %s: the response overflows", j->name[i]);
            return -1;
        }
        if (fn(ctx, k, n, j->buf_t, j->buf_u, j->buf_y) != 0)
            return -1;
        tick(pr, n);
        k += n;
    }
    return 0;
}

static int check_rows(void *ctx, size_t k0, size_t n, const double *t,
                      const double *u, const double *y)
{
    const char *name = ctx;
    (void)t;
    for (size_t r = 0; r < n; r++) {
        int ok = isfinite(u[r]);
        for (int o = 0; o < SLEW_OUT_COUNT; o++)
            ok &= isfinite(y[r * SLEW_OUT_COUNT + o]) != 0;
        if (!ok) {
            cli_error("step: model %s: the response overflows at sample %zu",
                      name, k0 + r);
            return -1;
        }
    }
    return 0;
}

/* --- table and CSV -------------------------------------------------- */

typedef struct {
    FILE *fp;
    int csv;
    const char *model; /* NULL: no model column */
} text_ctx;

static int text_rows(void *ctx, size_t k0, size_t n, const double *t,
                     const double *u, const double *y)
{
    text_ctx *c = ctx;
    (void)k0;
    for (size_t r = 0; r < n; r++) {
        if (c->csv) {
            if (c->model)
                fprintf(c->fp, "%s,", c->model);
            fprintf(c->fp, "%.17g,%.17g", t[r], u[r]);
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                fprintf(c->fp, ",%.17g", y[r * SLEW_OUT_COUNT + o]);
        } else {
            if (c->model)
                fprintf(c->fp, "%-13s", c->model);
            fprintf(c->fp, "%12.6g %14.7g", t[r], u[r]);
            for (int o = 0; o < SLEW_OUT_COUNT; o++)
                fprintf(c->fp, " %14.7g", y[r * SLEW_OUT_COUNT + o]);
        }
        fputc('\n', c->fp);
    }
    return ferror(c->fp) ? -1 : 0;
}

/* --- JSON, streamed one series at a time ------------------------------ */

typedef struct {
    FILE *fp;
    int col; /* -1: t */
} json_ctx;

static int json_rows(void *ctx, size_t k0, size_t n, const double *t,
                     const double *u, const double *y)
{
    json_ctx *c = ctx;
    for (size_t r = 0; r < n; r++) {
        double v = c->col < 0   ? t[r]
                   : c->col == 0 ? u[r]
                                 : y[r * SLEW_OUT_COUNT + c->col - 1];
        fprintf(c->fp, "%s%.17g", (k0 + r) ? ", " : "", v);
    }
    return ferror(c->fp) ? -1 : 0;
}

static int write_json(job *j, FILE *fp, progress *pr,
                      const slew_profile *p)
{
    const int several = j->nm > 1;
    if (several)
        fputs("{\"models\": [\n", fp);
    for (size_t i = 0; i < j->nm; i++) {
        slew_sim_info info;
        slew_sim_get_info(j->s[i], &info);
        fprintf(fp, "%s{\"model\": \"%s\", \"modes\": %zu, \"nstates\": %zu, "
                    "\"profile\": \"%s\", \"angle\": %.17g, ",
                i ? ",\n" : "", j->name[i], j->m[i]->modes, j->m[i]->nstates,
                slew_profile_name(p->kind), p->angle);
        if (p->kind != SLEW_PROFILE_STEP && p->kind != SLEW_PROFILE_FREE)
            fprintf(fp, "\"duration\": %.17g, ", p->duration);
        fprintf(fp,
                "\"dt\": %.17g, \"samples\": %zu, \"modal\": %s, "
                "\"hold_error\": %.17g,\n \"t\": [",
                j->dt, j->nsamples, info.modal ? "true" : "false",
                info.hold_error);
        json_ctx c = {fp, -1};
        /* t_k = k dt: the same numbers the simulator reports. */
        if (pass(j, i, json_rows, &c, pr) != 0)
            return -1;
        fputs("],\n \"series\": {", fp);
        for (int col = 0; col < NCOL; col++) {
            fprintf(fp, "%s\n  \"%s\": [", col ? "," : "",
                    col_name(col, j->m[i]->closed_loop));
            c.col = col;
            if (pass(j, i, json_rows, &c, pr) != 0)
                return -1;
            fputc(']', fp);
        }
        fputs("}}", fp);
    }
    fputs(several ? "\n]}\n" : "\n", fp);
    return ferror(fp) ? -1 : 0;
}

/* --- plot -------------------------------------------------------------- */

typedef struct {
    FILE *gp;
    size_t stride;
} plot_ctx;

static int plot_rows(void *ctx, size_t k0, size_t n, const double *t,
                     const double *u, const double *y)
{
    plot_ctx *c = ctx;
    for (size_t r = 0; r < n; r++) {
        if ((k0 + r) % c->stride != 0)
            continue;
        const double *yr = y + r * SLEW_OUT_COUNT;
        fprintf(c->gp, "%.10g %.10g %.10g %.10g %.10g\n", t[r], u[r],
                yr[SLEW_OUT_HUB_ANGLE], 1e3 * yr[SLEW_OUT_TIP_DEFLECTION],
                yr[SLEW_OUT_VOLTAGE]);
    }
    return 0;
}

static int write_plot(job *j, const char *path, const slew_profile *p,
                      progress *pr)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    /* Rows per model: PLOT_POINTS, fewer for many models, so that the
     * plot's 4 curves a model stay within CLI_PLOT_MAX_POINTS in all. */
    size_t rows = CLI_PLOT_MAX_POINTS / (4 * j->nm);
    if (rows > PLOT_POINTS)
        rows = PLOT_POINTS;
    size_t stride = (j->nsamples + rows - 1) / rows;
    plot_ctx c = {pl.gp, stride ? stride : 1};
    for (size_t i = 0; i < j->nm; i++) {
        fprintf(pl.gp, "$m%zu << EOD\n", i);
        if (pass(j, i, plot_rows, &c, pr) != 0) {
            fputs("EOD\n", pl.gp);
            cli_plot_close(&pl);
            return -1;
        }
        fputs("EOD\n", pl.gp);
    }
    const int closed = j->m[0]->closed_loop;
    fprintf(pl.gp, "set multiplot layout 3,1 title ");
    char title[256];
    snprintf(title, sizeof title, "Slew maneuver: %s profile, %s %g %s%s",
             slew_profile_name(p->kind), closed ? "angle" : "torque",
             p->angle, closed ? "rad" : "N m",
             stride > 1 ? " (plot thinned)" : "");
    cli_plot_quote(pl.gp, title);
    fputs("\nset key outside right top\nset lmargin 12\nset rmargin 28\n"
          "set autoscale xfix\n",
          pl.gp);
    const char *ylab[3] = {closed ? "angle [rad]" : "hub angle [rad]",
                           "tip deflection [mm]", "voltage [V]"};
    const int col[3] = {3, 4, 5};
    for (int panel = 0; panel < 3; panel++) {
        fputs("set ylabel ", pl.gp);
        cli_plot_quote(pl.gp, ylab[panel]);
        fputs(panel == 2 ? "\nset xlabel \"time t [s]\"\n"
                         : "\nunset xlabel\n",
              pl.gp);
        fputs("plot ", pl.gp);
        for (size_t i = 0; i < j->nm; i++) {
            char key[80];
            snprintf(key, sizeof key, "%s hub angle", j->name[i]);
            fprintf(pl.gp, "%s$m%zu using 1:%d with lines lw 2 title ",
                    i ? ", " : "", i, col[panel]);
            cli_plot_quote(pl.gp, panel == 0 ? key : j->name[i]);
        }
        if (panel == 0 && closed)
            fputs(", $m0 using 1:2 with lines dt 2 lc rgb 'black' title "
                  "\"reference theta_{ref}\"",
                  pl.gp);
        fputc('\n', pl.gp);
    }
    fputs("unset multiplot\n", pl.gp);
    return cli_plot_close(&pl);
}

/* --- defaults ------------------------------------------------------------ */

/* 1, 2 or 5 x 10^k at or below x. */
static double nice_below(double x)
{
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

/* Slowest oscillating and fastest pole frequencies over the models. */
static int pole_range(job *j, double *wlow, double *whigh)
{
    *wlow = INFINITY;
    *whigh = 0;
    for (size_t i = 0; i < j->nm; i++) {
        size_t n = j->m[i]->nstates, cnt = 0;
        slew_pole *p = malloc(n * sizeof *p);
        if (!p)
            return cli_error("step: out of memory"), -1;
        slew_status st = slew_model_poles(j->m[i], p, &cnt);
        if (st != SLEW_OK) {
            free(p);
            return cli_fail(st, "step: poles of %s", j->name[i]), -1;
        }
        for (size_t k = 0; k < cnt; k++) {
            if (p[k].im > 0 && p[k].wn < *wlow)
                *wlow = p[k].wn;
            if (p[k].wn > *whigh)
                *whigh = p[k].wn;
        }
        free(p);
    }
    if (!isfinite(*wlow)) /* no oscillating pole: the slowest nonzero one */
        *wlow = *whigh > 0 ? *whigh : 1.0;
    if (!(*whigh > 0))
        *whigh = *wlow;
    return 0;
}

static int split_models(const char *list, job *j)
{
    char **items;
    size_t n;
    if (cli_list_split("--model", list, &items, &n) != 0)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++) {
        slew_model_kind kind;
        if (slew_model_parse(items[i], &kind) != SLEW_OK)
            rc = (cli_error("--model: unknown model '%s' (expected "
                            "open-clamped, open-pinned, case1, case2, "
                            "case3, servo or auto)",
                            items[i]),
                  -1);
        else if (j->nm == STEP_MAX_MODELS)
            rc = (cli_error("--model: at most %d models", STEP_MAX_MODELS), -1);
        else {
            j->name[j->nm] = slew_model_name(kind);
            j->kind[j->nm] = kind;
            j->nm++;
        }
    }
    free(items);
    return rc;
}

int cmd_step(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"profile", required_argument, NULL, 'p'},
        {"angle", required_argument, NULL, 'a'},
        {"duration", required_argument, NULL, 'd'},
        {"time", required_argument, NULL, 't'},
        {"dt", required_argument, NULL, 's'},
        {"x0", required_argument, NULL, 'x'},
        {"format", required_argument, NULL, 'f'},
        {"plot", required_argument, NULL, 'P'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL, *plot = NULL,
               *models = "auto";
    cli_format fmt = CLI_FMT_DEFAULT;
    size_t modes = 5;
    slew_profile prof = {SLEW_PROFILE_STEP, 1.0, NAN};
    double tend = NAN, dt = NAN;
    double *x0 = NULL;
    size_t nx0 = 0;
    int c, rc = CLI_EXIT_USAGE, have_angle = 0;
    job j;
    memset(&j, 0, sizeof j);
    while ((c = cli_getopt(argc, argv, "m:n:p:a:d:t:s:x:f:P:o:h",
                           longopts)) != -1) {
        switch (c) {
        case 'm':
            models = optarg;
            break;
        case 'n':
            if (cli_size("--modes", optarg, 1, STEP_MAX_MODES, &modes))
                goto done;
            break;
        case 'p':
            if (slew_profile_parse(optarg, &prof.kind) != SLEW_OK) {
                cli_error("--profile: unknown profile '%s' (expected step, "
                          "ramp, cycloidal, quintic, sine or free)",
                          optarg);
                goto done;
            }
            break;
        case 'a':
            if (cli_double("--angle", optarg, -1e6, 1e6, 0, &prof.angle))
                goto done;
            have_angle = 1;
            break;
        case 'd':
            if (cli_double("--duration", optarg, 0, 1e7, CLI_LO_OPEN,
                           &prof.duration))
                goto done;
            break;
        case 't':
            if (cli_double("--time", optarg, 0, 1e9, 0, &tend))
                goto done;
            break;
        case 's':
            if (cli_double("--dt", optarg, 0, 1e6, CLI_LO_OPEN, &dt))
                goto done;
            break;
        case 'x':
            free(x0);
            x0 = NULL;
            if (cli_double_list("--x0", optarg, -1e12, 1e12, 0, &x0, &nx0))
                goto done;
            break;
        case 'f':
            if (cli_format_parse(optarg, CLI_FMT_TABLE | CLI_FMT_CSV |
                                             CLI_FMT_JSON,
                                 &fmt) != 0)
                goto done;
            break;
        case 'P':
            plot = optarg;
            break;
        case 'o':
            out = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            rc = CLI_EXIT_OK;
            goto done;
        default:
            goto done;
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 1) != 0)
        goto done;
    if (cli_system_operand(argc, argv, &path) != 0)
        goto done;
    if (split_models(models, &j) != 0)
        goto done;
    if (x0 && prof.kind != SLEW_PROFILE_FREE) {
        cli_error("--x0: initial states are for --profile free");
        goto done;
    }
    if (x0 && have_angle) {
        cli_error("--angle: a free response from --x0 has no angle (zero "
                  "input); give one of them");
        goto done;
    }
    if (isfinite(prof.duration) && (prof.kind == SLEW_PROFILE_STEP ||
                                    prof.kind == SLEW_PROFILE_FREE)) {
        cli_error("--duration: the %s profile has no maneuver time (use "
                  "--time for the end of the run)",
                  slew_profile_name(prof.kind));
        goto done;
    }
    if (x0 && j.nm != 1) {
        cli_error("--x0: give one model (state vectors differ between "
                  "models)");
        goto done;
    }
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        goto done;
    rc = CLI_EXIT_FAIL;
    for (size_t i = 0; i < j.nm; i++) {
        j.m[i] = cli_model_create(argv[0], &sys, j.kind[i], modes);
        if (!j.m[i])
            goto done;
        j.name[i] = slew_model_name(j.m[i]->kind);
        if (j.m[i]->closed_loop != j.m[0]->closed_loop) {
            rc = CLI_EXIT_USAGE;
            cli_error("--model: %s and %s have different inputs (torque, "
                      "theta_ref): run them separately",
                      j.name[0], j.name[i]);
            goto done;
        }
    }
    if (x0 && nx0 != j.m[0]->nstates) {
        rc = CLI_EXIT_USAGE;
        cli_error("--x0: %zu values given, model %s has %zu states", nx0,
                  j.name[0], j.m[0]->nstates);
        goto done;
    }
    /* Defaults from the poles. */
    double wlow, whigh;
    if (pole_range(&j, &wlow, &whigh) != 0)
        goto done;
    const double Tslow = 2 * M_PI / wlow;
    const int uses_T =
        prof.kind != SLEW_PROFILE_STEP && prof.kind != SLEW_PROFILE_FREE;
    if (!isfinite(prof.duration))
        prof.duration = uses_T ? 2 * Tslow : 1.0;
    if (!isfinite(tend))
        tend = uses_T ? prof.duration + 3 * Tslow : 5 * Tslow;
    if (slew_profile_check(&prof) == SLEW_ERR_RANGE) {
        rc = CLI_EXIT_USAGE;
        cli_error("step: --duration %g s is too short for a %s of %g: the "
                  "profile's rates overflow",
                  prof.duration, slew_profile_name(prof.kind), prof.angle);
        goto done;
    }
    int dt_given = isfinite(dt);
    if (!dt_given) {
        dt = 2 * M_PI / whigh / 20;
        if (uses_T)
            dt = fmin(dt, prof.duration / 400);
        dt = fmax(dt, tend / DEFAULT_SAMPLES);
        dt = nice_below(dt);
        if (tend / dt + 1 > DEFAULT_SAMPLES)
            dt *= 2;
    }
    const double ns = floor(tend / dt * (1 + 4 * 2.2e-16)) + 1;
    if (!(ns * (double)j.nm <= STEP_MAX_SAMPLES)) {
        rc = CLI_EXIT_USAGE;
        cli_error("step: %zu model%s x %.3g samples (--time %g, --dt %g) "
                  "is above the limit of %.0f samples in all: fewer models, "
                  "a shorter --time or a larger --dt",
                  j.nm, j.nm > 1 ? "s" : "", ns, tend, dt, STEP_MAX_SAMPLES);
        goto done;
    }
    j.nsamples = (size_t)ns;
    j.dt = dt;
    /* Discretize (the matrix exponentials and eigenvectors take a second
     * or more for a few hundred states: show it on a terminal). */
    size_t big = 0;
    for (size_t i = 0; i < j.nm; i++)
        big += j.m[i]->nstates;
    for (size_t i = 0; i < j.nm; i++) {
        if (big > 150)
            cli_progress("slew step: discretizing", (double)i / (double)j.nm);
        double *xi = x0;
        double *xe = NULL;
        if (prof.kind == SLEW_PROFILE_FREE && !x0) {
            xe = malloc(j.m[i]->nstates * sizeof *xe);
            if (!xe) {
                cli_error("step: out of memory");
                goto done;
            }
            slew_status st = slew_model_equilibrium(j.m[i], prof.angle, xe);
            if (st != SLEW_OK) {
                free(xe);
                rc = CLI_EXIT_USAGE;
                cli_error("step: model %s has no equilibrium (a rigid-body "
                          "mode): give the initial state with --x0",
                          j.name[i]);
                goto done;
            }
            xi = xe;
        }
        slew_status st =
            slew_sim_create(j.m[i], &prof, dt, xi, SLEW_SIM_AUTO, &j.s[i]);
        free(xe);
        if (st == SLEW_ERR_RANGE) {
            cli_error("step: model %s: exp(A dt) overflows at --dt %g "
                      "(unstable model): use a smaller step",
                      j.name[i], dt);
            goto done;
        }
        if (st != SLEW_OK) {
            cli_fail(st, "step: cannot discretize model %s", j.name[i]);
            goto done;
        }
        slew_sim_info info;
        slew_sim_get_info(j.s[i], &info);
        if (info.nyquist_ratio > 1) {
            const double w = info.nyquist_ratio * M_PI / dt;
            fprintf(stderr,
                    "slew: warning: %s %g s%s is above pi/w = %.3g s for the "
                    "fastest mode of %s (w = %.4g rad/s): the samples are "
                    "exact but alias it\n",
                    dt_given ? "--dt" : "the default step", dt,
                    dt_given ? "" : " (for at most 200000 samples)", M_PI / w,
                    j.name[i], w);
        }
    }
    if (big > 150)
        cli_progress("slew step: discretizing", 1.0);
    j.buf_t = malloc(CHUNK * sizeof(double));
    j.buf_u = malloc(CHUNK * sizeof(double));
    j.buf_y = malloc(CHUNK * SLEW_OUT_COUNT * sizeof(double));
    if (!j.buf_t || !j.buf_u || !j.buf_y) {
        cli_error("step: out of memory");
        goto done;
    }
    /* Passes: a check that nothing overflows (so that a failure never
     * leaves half an output), then the output, then the plot. */
    progress pr = {0, 0};
    double per = (double)j.nsamples * (double)j.nm;
    pr.total = per * (1 + (fmt == CLI_FMT_JSON ? 1 + NCOL : 1) + (plot ? 1 : 0));
    for (size_t i = 0; i < j.nm; i++)
        if (pass(&j, i, check_rows, (void *)j.name[i], &pr) != 0)
            goto done;
    /* The plot first: it is a file of its own, and a failure there must
     * not leave data already streamed to standard output. */
    if (plot && write_plot(&j, plot, &prof, &pr) != 0)
        goto done;
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        goto done;
    int bad = 0;
    if (fmt == CLI_FMT_JSON) {
        bad = write_json(&j, f.fp, &pr, &prof) != 0;
    } else {
        const int csv = fmt == CLI_FMT_CSV, several = j.nm > 1;
        const int closed = j.m[0]->closed_loop;
        if (csv) {
            fprintf(f.fp, "%st", several ? "model," : "");
            for (int col = 0; col < NCOL; col++)
                fprintf(f.fp, ",%s", col_name(col, closed));
            fputc('\n', f.fp);
        } else {
            fprintf(f.fp,
                    "# slew step: %s profile, %s %g %s", slew_profile_name(prof.kind),
                    closed ? "angle" : "torque", prof.angle,
                    closed ? "rad" : "N m");
            if (uses_T)
                fprintf(f.fp, ", duration %g s", prof.duration);
            fprintf(f.fp, "; dt %g s, %zu samples, %zu basis modes\n", dt,
                    j.nsamples, modes);
            for (size_t i = 0; i < j.nm; i++) {
                slew_sim_info info;
                slew_sim_get_info(j.s[i], &info);
                fprintf(f.fp,
                        "# %s: %zu states, %s stepping, input hold error "
                        "<= %.2g\n",
                        j.name[i], j.m[i]->nstates,
                        info.modal ? "modal" : "dense", info.hold_error);
            }
            static const char *heads[NCOL] = {
                "theta_ref [rad]", "hub [rad]",   "tip defl [m]",
                "tip ang [rad]",   "voltage [V]", "current [A]",
                "torque [N m]"};
            if (several)
                fprintf(f.fp, "%-13s", "model");
            fprintf(f.fp, "%12s %14s", "t [s]",
                    closed ? heads[0] : "torque_in [N m]");
            for (int col = 1; col < NCOL; col++)
                fprintf(f.fp, " %14s", heads[col]);
            fputc('\n', f.fp);
        }
        for (size_t i = 0; i < j.nm && !bad; i++) {
            text_ctx tc = {f.fp, csv, several ? j.name[i] : NULL};
            bad = pass(&j, i, text_rows, &tc, &pr) != 0;
        }
    }
    if (bad) {
        cli_error("step: cannot write the output");
        cli_file_discard(&f);
        goto done;
    }
    if (cli_file_close(&f) != 0)
        goto done;
    if (pr.total > 4e6)
        cli_progress("slew step", 1.0);
    rc = CLI_EXIT_OK;
done:
    job_free(&j);
    free(x0);
    return rc;
}
