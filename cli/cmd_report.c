/* slew report: one readable report for one system.
 *
 * A thin client of the analysis layer (slew_analysis.h): it calls the
 * computes the other subcommands call (so every number has one
 * definition: thresholds and the time window from the settings, pole
 * pairing by slew_pole_nearest, static errors and verdicts from the
 * comparison), writes the data file behind each section with the same
 * writers as `slew poles/bode/compare/step --format json`, and adds
 * Markdown (here) and figures (cli/report_figures.c, one gnuplot). The
 * directory is replaced only when safe (slew_outdir_*). A part that
 * cannot be computed makes its section say why, with one line on stderr
 * for all of them; it does not sink the report. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"
#include "slew_sweep.h"

#define REPORT_DEFAULT_DIR "out/report"
/* Samples of the maneuver per model for the default time step (the
 * settings' default_samples): the window the policy chooses, at a step
 * that keeps step.json to a few MB. */
#define REPORT_STEP_SAMPLES ((size_t)20000)
/* Mode shapes drawn, and their grid. */
#define REPORT_SHAPES 4
#define REPORT_SHAPE_POINTS 201

static const slew_model_kind report_models[SLEW_REPORT_MODELS] =
    SLEW_REPORT_MODEL_KINDS;
/* The comparison covers the open loops too (on poles only). */
static const slew_model_kind compare_kinds[] = SLEW_REPORT_COMPARE_KINDS;
static const char *const eig_file[SLEW_REPORT_NEIG] = SLEW_REPORT_EIGEN_FILES;

char *report_path(const report *r, const char *name)
{
    const char *dir = slew_outdir_tmp(r->outdir);
    size_t len = strlen(dir) + strlen(name) + 2;
    char *path = malloc(len);
    if (path)
        snprintf(path, len, "%s/%s", dir, name);
    return path;
}

void report_untmp(const report *r, char *buf, size_t len)
{
    const char *tmp = r->outdir ? slew_outdir_tmp(r->outdir) : NULL;
    char *hit = tmp ? strstr(buf, tmp) : NULL;
    if (!hit)
        return;
    char *rest = strdup(hit + strlen(tmp));
    if (!rest)
        return;
    snprintf(hit, len - (size_t)(hit - buf), "%s%s", r->m.dir, rest);
    free(rest);
}

static const char *model_name(int m) { return slew_model_name(report_models[m]); }

/* ------------------------------------------------------------------ */
/* Parts                                                                */
/* ------------------------------------------------------------------ */

/* A part failed: why (one line), counted for the line on stderr. */
static void part_failed(report *r, slew_report_part *p, const char *what,
                        const char *why)
{
    p->ok = 0;
    snprintf(p->why, sizeof p->why, "%s", *why ? why : "failed");
    if (r->m.nwarn++ == 0)
        snprintf(r->m.first_warn, sizeof r->m.first_warn, "%s: %s", what, p->why);
}

/* Writes the data file `name` with write(fp, arg) (a slew_write_*
 * wrapper). 0, or -1 with the part marked failed. */
typedef slew_status (*writer_fn)(FILE *fp, const void *arg);
static int write_data(report *r, slew_report_part *p, const char *name,
                      writer_fn write, const void *arg)
{
    char why[300];
    cli_errors_keep(why, sizeof why);
    char *path = report_path(r, name);
    cli_file f;
    int rc = path ? cli_file_open(&f, path) : -1;
    free(path);
    if (rc == 0) {
        slew_status st = write(f.fp, arg);
        if (st != SLEW_OK) {
            cli_file_discard(&f);
            snprintf(why, sizeof why, "cannot write %s: %s", name,
                     slew_status_str(st));
            rc = -1;
        } else {
            rc = cli_file_close(&f);
        }
    }
    cli_errors_keep(NULL, 0);
    report_untmp(r, why, sizeof why);
    if (rc != 0)
        part_failed(r, p, name, why);
    else
        p->ok = 1;
    return rc;
}

/* The end of a part's compute (status st, why it failed): its data file
 * written by write. 1 when the result stays, 0 when the part failed and
 * the caller frees it. what names a failed compute, file a failed
 * write. */
static int part_kept(report *r, slew_report_part *p, const char *what,
                     slew_status st, const slew_detail *why, const char *file,
                     writer_fn write, const void *res)
{
    if (st != SLEW_OK)
        part_failed(r, p, what, why ? why->text : slew_status_str(st));
    return st == SLEW_OK && write_data(r, p, file, write, res) == 0;
}

static slew_status w_eigen(FILE *fp, const void *a)
{
    return slew_write_eigen(fp, a, SLEW_FORMAT_JSON);
}
static slew_status w_modes(FILE *fp, const void *a)
{
    return slew_write_modes(fp, a, SLEW_FORMAT_JSON);
}
static slew_status w_poles(FILE *fp, const void *a)
{
    return slew_write_poles(fp, a, SLEW_FORMAT_JSON);
}
static slew_status w_freqresp(FILE *fp, const void *a)
{
    return slew_write_freqresp(fp, a, SLEW_FORMAT_JSON, 0);
}
static const slew_analysis_settings *w_settings;
static slew_status w_compare(FILE *fp, const void *a)
{
    return slew_write_compare(fp, a, w_settings, SLEW_FORMAT_JSON);
}
static slew_status w_map(FILE *fp, const void *a)
{
    return slew_write_map(fp, a, SLEW_FORMAT_JSON);
}
static slew_status w_time(FILE *fp, const void *a)
{
    return slew_write_time(fp, a, SLEW_FORMAT_JSON);
}

static void gather_eigen(report *r)
{
    const double beam[3] = {r->m.sys.length, r->m.sys.EI, r->m.sys.rho};
    const double j = r->m.der.hub_inertia_nd;
    /* every root condition carries the rig's tip payload */
    const double mu = r->m.der.tip_mass_nd, io = r->m.der.tip_inertia_nd,
                 c = r->m.der.tip_offset_nd;
#define PAY_ .tip_mass = mu, .tip_inertia = io, .tip_offset = c
    const slew_bc bc[SLEW_REPORT_NEIG] = {
        {.kind = SLEW_BC_PINNED, PAY_},
        {.kind = SLEW_BC_SPRING, .ratio = r->m.der.ratio, PAY_},
        {.kind = SLEW_BC_SPRING, .ratio = r->m.der.ratio, .hub_inertia = j, PAY_},
        {.kind = SLEW_BC_CLAMPED, PAY_}};
#undef PAY_
    size_t n = r->m.modes > SLEW_REPORT_EIGEN_ROWS ? r->m.modes : SLEW_REPORT_EIGEN_ROWS;
    for (int e = 0; e < SLEW_REPORT_NEIG; e++) {
        if (e == SLEW_REPORT_EIG_SPRING_J && !(j > 0))
            continue; /* the same as SLEW_REPORT_EIG_SPRING */
        slew_detail d;
        slew_status st = slew_analysis_eigen(&bc[e], n, beam, &r->m.eig[e], &d);
        if (!part_kept(r, &r->m.eig_part[e], eig_file[e], st, &d, eig_file[e],
                       w_eigen, r->m.eig[e]))
            slew_eigen_table_free(&r->m.eig[e]);
    }
    slew_detail d;
    size_t ns = r->m.modes < REPORT_SHAPES ? r->m.modes : REPORT_SHAPES;
    slew_status st = slew_analysis_modes(&bc[SLEW_REPORT_EIG_SPRING_J], ns,
                                         REPORT_SHAPE_POINTS, &r->m.shapes, &d);
    if (!part_kept(r, &r->m.shapes_part, "mode shapes", st, &d, "modes.json",
                   w_modes, r->m.shapes))
        slew_mode_grid_free(&r->m.shapes);
}

static void gather_poles(report *r)
{
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        char file[64];
        snprintf(file, sizeof file, "poles-%s.json", model_name(m));
        slew_model_choice c = {0, report_models[m]};
        slew_detail d;
        slew_status st = slew_analysis_poles(&r->m.sys, c, r->m.modes, &r->m.set,
                                             &r->m.poles[m], &d);
        if (!part_kept(r, &r->m.poles_part[m], file, st, &d, file, w_poles,
                       r->m.poles[m]))
            slew_poles_free(&r->m.poles[m]);
    }
    slew_model_choice c = {1, SLEW_MODEL_AUTO};
    slew_detail d;
    /* Two exact poles more than the models have: what they miss. */
    slew_status st = slew_analysis_poles(&r->m.sys, c, r->m.modes + 2, &r->m.set,
                                         &r->m.exact, &d);
    if (!part_kept(r, &r->m.exact_part, "poles-exact.json", st, &d,
                   "poles-exact.json", w_poles, r->m.exact))
        slew_poles_free(&r->m.exact);
}

static void gather_bode(report *r)
{
    slew_model_choice c[1 + SLEW_REPORT_MODELS] = {{1, SLEW_MODEL_AUTO}};
    size_t nc = 1;
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (r->m.poles[m]) /* the models that can be built */
            c[nc++] = (slew_model_choice){0, report_models[m]};
    static const slew_output out[2] = {SLEW_OUT_HUB_ANGLE,
                                       SLEW_OUT_TIP_ANGLE};
    static const char *const file[2] = {"bode-hub.json", "bode-tip.json"};
    for (int k = 0; k < 2; k++) {
        slew_freq_spec where = {NULL, 0, NAN, NAN, 0};
        slew_detail d;
        slew_status st =
            slew_analysis_freqresp(&r->m.sys, c, nc, r->m.modes, out[k], &where,
                                   &r->m.set, &r->m.bode[k], &d);
        if (!part_kept(r, &r->m.bode_part[k], file[k], st, &d, file[k],
                       w_freqresp, r->m.bode[k]))
            slew_freqresp_free(&r->m.bode[k]);
    }
}

/* The measured response, the exact one on its grid and the fit (--fit),
 * a part of its own. The file itself was read before anything else. */
static void gather_measured(report *r)
{
    const slew_fit_file *m = r->measured;
    if (!m)
        return;
    r->m.measured = m;
    r->m.fit_asked = r->nfit > 0;
    r->measured_H = malloc(2 * m->n * sizeof *r->measured_H);
    slew_detail d = {{0}};
    slew_status st = r->measured_H ? SLEW_OK : SLEW_ERR_NOMEM;
    if (st == SLEW_OK)
        st = slew_fit_model_frf(&r->m.sys, r->m.measured_out, m->x, m->n,
                                r->measured_H, &d);
    if (st != SLEW_OK) {
        part_failed(r, &r->m.fit_part, "measured response",
                    *d.text ? d.text : slew_status_str(st));
        r->m.measured = NULL;
        return;
    }
    r->m.measured_exact = r->measured_H;
    if (!r->nfit)
        return;
    slew_fit_settings set;
    slew_fit_defaults(&set);
    set.output = r->m.measured_out;
    slew_fit_frf_data data = {m->n, m->x, m->H};
    st = slew_fit_frf(&r->m.sys, r->fit_keys, r->nfit, &data, &set, &r->fit,
                      &d);
    if (st == SLEW_OK)
        st = slew_fit_model_frf(&r->fit->fitted, r->m.measured_out, m->x,
                                m->n, r->measured_H + m->n, &d);
    if (st != SLEW_OK) {
        part_failed(r, &r->m.fit_part, "fit",
                    *d.text ? d.text : slew_status_str(st));
        slew_fit_free(&r->fit);
        return;
    }
    for (size_t j = 0; j < r->nfit; j++)
        snprintf(r->fit->params[j].name, sizeof r->fit->params[j].name, "%s",
                 r->fit_names[j]);
    r->m.fit = r->fit;
    r->m.measured_fitted = r->measured_H + m->n;
}

static void gather_compare(report *r)
{
    w_settings = &r->m.set;
    slew_status st = slew_analysis_compare(
        &r->m.sys, compare_kinds, sizeof compare_kinds / sizeof *compare_kinds,
        1, r->m.modes, &r->m.set, &r->m.compare);
    if (!part_kept(r, &r->m.compare_part, "compare.json", st, NULL,
                   "compare.json", w_compare, r->m.compare))
        slew_compare_free(&r->m.compare);
    slew_detail d;
    st = slew_analysis_map(&r->m.sys, report_models, SLEW_REPORT_MODELS,
                           r->m.modes, &r->m.set, &r->m.map, &d);
    if (!part_kept(r, &r->m.map_part, "compare-map.json", st, &d,
                   "compare-map.json", w_map, r->m.map))
        slew_map_free(&r->m.map);
}

static slew_status w_locus(FILE *fp, const void *a)
{
    return slew_write_locus(fp, a, SLEW_FORMAT_JSON);
}

/* The design view: the exact loop and servo as Kp goes from a hundredth
 * to a hundred times the system's (nothing to vary without a Kp). */
static void gather_locus(report *r)
{
    slew_detail d;
    slew_status st;
    double kp = r->m.sys.Kp;
    if (!(kp > 0)) {
        st = SLEW_ERR_ARG;
        snprintf(d.text, sizeof d.text, "Kp = 0: no position gain to vary");
    } else {
        const slew_model_choice ch[2] = {{1, SLEW_MODEL_AUTO},
                                         {0, SLEW_MODEL_SERVO}};
        size_t modes = r->m.modes < 6 ? r->m.modes : 6;
        st = slew_analysis_locus(&r->m.sys, SLEW_LOCUS_KP, kp / 100, kp * 100,
                                 60, ch, 2, modes, &r->m.set, &r->m.locus, &d);
    }
    if (!part_kept(r, &r->m.locus_part, "locus.json", st, &d, "locus.json",
                   w_locus, r->m.locus))
        slew_locus_free(&r->m.locus);
}

static slew_status w_friction(FILE *fp, const void *a)
{
    return slew_write_friction_map(fp, a, SLEW_FORMAT_JSON);
}

/* A system with hub friction: the friction map over the library's torque
 * range, at 7 torques (each an open-loop simulation, ~0.6 s). */
static void gather_friction(report *r)
{
    if (!(r->m.sys.friction_static > 0))
        return;
    slew_detail d;
    slew_status st = slew_analysis_friction_map(&r->m.sys, NAN, NAN, 7, 6, NAN,
                                                &r->m.friction, &d);
    if (!part_kept(r, &r->m.friction_part, "friction-map.json", st, &d,
                   "friction-map.json", w_friction, r->m.friction))
        slew_friction_map_free(&r->m.friction);
}

/* The model the comparison rates closest to the exact solution (among
 * those whose static gains are right, when there is one), or -1. */
static void best_model(report *r)
{
    long i = slew_compare_best(r->m.compare, r->m.modes, 1, &r->m.set);
    r->m.best_static_ok = i >= 0;
    if (i < 0)
        i = slew_compare_best(r->m.compare, r->m.modes, 0, &r->m.set);
    r->m.best = -1;
    for (int m = 0; i >= 0 && m < SLEW_REPORT_MODELS; m++)
        if (report_models[m] == r->m.compare->rows[i].kind)
            r->m.best = m;
}

static void gather_step(report *r)
{
    /* Shown: the best model, the clamped-free textbook one (what that
     * assumption costs) and the paper's model for this kL/EI, each once,
     * among those that can be built. */
    slew_model_kind kinds[3];
    size_t nk = 0;
    int static_ok = r->m.best_static_ok, best = r->m.best;
    int paper = r->m.der.paper_case - 1; /* case1..case3 */
    if (best >= 0) {
        r->m.step_why[nk] =
            static_ok ? "the model the comparison in Section 7 rates closest "
                        "to the exact solution among those whose static "
                        "gains are right"
                      : "the model the comparison in Section 7 rates closest "
                        "to the exact solution";
        kinds[nk++] = report_models[best];
    }
    if (best != 0 && r->m.poles[0]) {
        r->m.step_why[nk] = "the clamped-free textbook model, shown for what "
                          "that assumption costs";
        kinds[nk++] = report_models[0];
    }
    if (paper > 0 && paper < 3 && paper != best && r->m.poles[paper]) {
        r->m.step_why[nk] = "the paper's model for this kL/EI";
        kinds[nk++] = report_models[paper];
    }
    if (nk == 0) {
        part_failed(r, &r->m.step_part, "step.json",
                    "no closed-loop model can be built");
        return;
    }
    slew_time_spec spec = {
        .kinds = kinds, .nkinds = nk, .modes = r->m.modes,
        .profile = {SLEW_PROFILE_CYCLOIDAL, r->angle, r->duration},
        .tend = NAN, .dt = NAN};
    /* The maneuver is shown for tail_periods after the profile: waiting
     * for a lightly damped mode to settle (slew step's default, up to
     * settle_max_periods) would leave the figure a flat line of hundreds of
     * seconds and coarsen its step. The window policy stays the one of
     * slew_analysis_time_window, with its settling wait capped there. */
    slew_analysis_settings shown = r->m.set;
    shown.settle_max_periods = shown.tail_periods;
    slew_detail d;
    slew_status st = slew_analysis_time(&r->m.sys, &spec, &shown, &r->m.step, &d);
    if (!part_kept(r, &r->m.step_part, "step.json", st, &d, "step.json", w_time,
                   r->m.step))
        slew_time_response_free(&r->m.step);
}

static int write_markdown(report *r)
{
    cli_file f;
    char why[300];
    cli_errors_keep(why, sizeof why);
    char *path = report_path(r, "report.md");
    int rc = path ? cli_file_open(&f, path) : -1;
    free(path);
    cli_errors_keep(NULL, 0);
    report_untmp(r, why, sizeof why);
    if (rc != 0) {
        cli_error("report: %s", why);
        return -1;
    }
    /* A write error is named by the close. */
    (void)slew_write_report(f.fp, &r->m);
    return cli_file_close(&f);
}

/* ------------------------------------------------------------------ */
/* The command                                                          */
/* ------------------------------------------------------------------ */

static const char help[] =
          "usage: slew report [SYSTEM] [-o DIR] [--modes N] [--angle RAD]\n"
          "                   [--duration T] [--figures svg|png]\n\n"
          "Writes one readable report for a system (the built-in default "
          "when no\nSYSTEM file is given): DIR/report.md with its figures "
          "and the data file\nbehind every figure. Prints the report's "
          "path.\n\n"
          "  -o, --output DIR    report directory (default " REPORT_DEFAULT_DIR
          ");\n"
          "                      replaced as a whole, only if it is empty "
          "or an\n"
          "                      earlier report\n"
          "  --modes N           modes per truncated model, 1..40 (default "
          "4)\n"
          "  --angle RAD         slew angle of the maneuver (default 0.5)\n"
          "  --duration T        maneuver duration in s (default: the time "
          "window\n"
          "                      of slew step, two periods of the slowest "
          "pole)\n"
          "  --figures svg|png   figure format (default svg)\n"
          "  --measured FILE.csv a measured frequency response (w,re,im or\n"
          "                      f_hz,mag_db,phase_deg) overlaid on the Bode\n"
          "                      figure of --measured-signal hub|tip (default\n"
          "                      hub)\n"
          "  --fit NAME[,NAME..] keys fitted to it (as slew fit --free), the\n"
          "                      fitted values beside the nominal ones\n"
          "  -h, --help          this text\n";

static void report_free(report *r)
{
    for (int e = 0; e < SLEW_REPORT_NEIG; e++)
        slew_eigen_table_free(&r->m.eig[e]);
    slew_mode_grid_free(&r->m.shapes);
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        slew_poles_free(&r->m.poles[m]);
    slew_poles_free(&r->m.exact);
    slew_freqresp_free(&r->m.bode[0]);
    slew_freqresp_free(&r->m.bode[1]);
    slew_compare_free(&r->m.compare);
    slew_map_free(&r->m.map);
    slew_time_response_free(&r->m.step);
    slew_locus_free(&r->m.locus);
    slew_friction_map_free(&r->m.friction);
    slew_fit_file_free(&r->measured);
    slew_fit_free(&r->fit);
    free(r->measured_H);
    slew_outdir_abort(r->outdir);
    free((char *)r->m.dir);
    free(r);
}

/* The option callbacks of parse_args. */
static int figures_option(const cli_opt *o, const char *cmd, const char *text)
{
    report *r = o->target;
    (void)cmd;
    if (strcmp(text, "svg") == 0)
        r->m.fig_ext = ".svg";
    else if (strcmp(text, "png") == 0)
        r->m.fig_ext = ".png";
    else
        return cli_error("report: --figures: unknown format '%s' "
                         "(expected svg|png)",
                         text);
    return 0;
}

static int measured_option(const cli_opt *o, const char *cmd,
                           const char *text)
{
    report *r = o->target;
    (void)cmd;
    r->m.measured_path = text;
    return cli_claim("report", "--measured", text);
}

static int signal_option(const cli_opt *o, const char *cmd, const char *text)
{
    report *r = o->target;
    (void)cmd;
    if (strcmp(text, "hub") && strcmp(text, "tip"))
        return cli_error("report: --measured-signal: '%s' is not hub "
                         "or tip (the report's Bode figures)", text);
    r->m.measured_out = *text == 'h' ? SLEW_OUT_HUB_ANGLE
                                     : SLEW_OUT_TIP_ANGLE;
    return 0;
}

static int fit_option(const cli_opt *o, const char *cmd, const char *text)
{
    report *r = o->target;
    (void)cmd;
    char **items = NULL;
    if (cli_list_split("--fit", text, &items, &r->nfit) != 0)
        return -1;
    int bad = r->nfit > SLEW_FIT_MAX_FREE;
    if (bad)
        cli_error("report: --fit: %zu keys, at most %d", r->nfit,
                  SLEW_FIT_MAX_FREE);
    for (size_t i = 0; i < r->nfit && !bad; i++) {
        char msg[256];
        bad = slew_system_key_lookup(items[i], &r->fit_keys[i], msg,
                                     sizeof msg) != SLEW_OK;
        if (bad)
            cli_error("report: --fit: %s", msg);
        snprintf(r->fit_names[i], 40, "%.39s", items[i]);
    }
    free(items);
    return bad ? -1 : 0;
}

static int parse_args(report *r, int argc, char **argv)
{
    const char *dir = REPORT_DEFAULT_DIR;
    cli_opt opts[] = {
        CLI_OPT_OUT(&dir),
        CLI_SIZE("modes", 0, &r->m.modes, 1, SLEW_REPORT_MAX_MODES),
        CLI_DOUBLE("angle", 0, &r->angle, 0, 100, CLI_LO_OPEN),
        CLI_DOUBLE("duration", 0, &r->duration, 0, 1e6, CLI_LO_OPEN),
        CLI_CUSTOM("figures", 0, r, figures_option),
        CLI_CUSTOM("measured", 0, r, measured_option),
        CLI_CUSTOM("measured-signal", 0, r, signal_option),
        CLI_CUSTOM("fit", 0, r, fit_option), {0}};
    int parsed = cli_parse(argc, argv, opts, help);
    if (parsed != CLI_OPT_TAKEN)
        return parsed == CLI_OPT_HELP ? -1 : CLI_EXIT_USAGE;
    if (optind < argc)
        r->m.system_path = argv[optind++];
    if (optind < argc)
        return cli_error("report: unexpected argument '%s' (one SYSTEM file "
                         "at most)",
                         argv[optind]);
    if (r->nfit && !r->m.measured_path)
        return cli_error("report: --fit: give the measurement (--measured "
                         "FILE.csv)");
    if (!*dir)
        return cli_error("report: -o: empty directory name");
    char *d = strdup(dir);
    if (!d)
        return cli_error("report: out of memory");
    /* "out/report/" and "out/report" are the same directory; the
     * temporary sibling needs the name without the slash. */
    size_t l = strlen(d);
    while (l > 1 && d[l - 1] == '/')
        d[--l] = '\0';
    r->m.dir = d;
    if (strcmp(d, "/") == 0 || strcmp(d, ".") == 0 || strcmp(d, "..") == 0)
        return cli_error("report: -o '%s': give a directory of its own", dir);
    return 0;
}

int cmd_report(int argc, char **argv)
{
    report *r = calloc(1, sizeof *r);
    if (!r)
        return cli_error("report: out of memory");
    r->m.argc = argc;
    r->m.argv = argv;
    r->m.modes = 4;
    r->m.fig_ext = ".svg";
    r->angle = 0.5;
    r->duration = NAN;
    slew_analysis_defaults(&r->m.set);
    r->m.set.default_samples = REPORT_STEP_SAMPLES;
    int rc = parse_args(r, argc, argv);
    if (rc != 0) {
        report_free(r);
        return rc < 0 ? CLI_EXIT_OK : rc;
    }
    if (cli_load_system(r->m.system_path, &r->m.sys) != 0) {
        report_free(r);
        return CLI_EXIT_USAGE;
    }
    slew_status st = slew_system_derive(&r->m.sys, &r->m.der);
    if (st != SLEW_OK) {
        report_free(r);
        return cli_fail(st, "report: derived quantities");
    }
    char msg[1024];
    if (r->m.measured_path &&
        (st = slew_fit_read_frf(r->m.measured_path, &r->measured, msg,
                                sizeof msg)) != SLEW_OK) {
        rc = st == SLEW_ERR_NOMEM ? cli_fail(st, "report: %s", msg)
                                  : cli_error("%s", msg);
        report_free(r);
        return rc;
    }
    r->outdir = slew_outdir_open(r->m.dir, msg, sizeof msg);
    if (!r->outdir) {
        cli_error("report: %s", msg);
        report_free(r);
        return CLI_EXIT_USAGE;
    }
    cli_progress("report", 0);
    gather_poles(r);
    cli_progress("report", 0.1);
    gather_eigen(r);
    gather_bode(r);
    gather_measured(r);
    cli_progress("report", 0.3);
    gather_compare(r);
    best_model(r);
    cli_progress("report", 0.6);
    gather_step(r);
    gather_locus(r);
    gather_friction(r);
    cli_progress("report", 0.7);
    report_figures(r);
    for (int k = 0; k < SLEW_REPORT_NFIG; k++)
        if (!r->m.fig[k].ok && (k != SLEW_REPORT_FIG_FRICTION ||
                                r->m.sys.friction_static > 0) &&
            r->m.nwarn++ == 0)
            snprintf(r->m.first_warn, sizeof r->m.first_warn, "%s figure: %s",
                     report_fig_name[k], r->m.fig[k].why);
    if (write_markdown(r) != 0) {
        report_free(r);
        return CLI_EXIT_FAIL;
    }
    slew_status committed = slew_outdir_commit(r->outdir, msg, sizeof msg);
    r->outdir = NULL;
    if (committed != SLEW_OK || *msg)
        cli_error("report: %s", msg);
    if (committed != SLEW_OK) {
        report_free(r);
        return CLI_EXIT_FAIL;
    }
    cli_progress("report", 1);
    /* One line however many parts failed: report.md says what each is. */
    if (r->m.nwarn == 1)
        fprintf(stderr, "slew: report: %s\n", r->m.first_warn);
    else if (r->m.nwarn > 1)
        fprintf(stderr,
                "slew: report: %zu parts failed (see %s/report.md); the "
                "first: %s\n",
                r->m.nwarn, r->m.dir, r->m.first_warn);
    printf("%s/report.md\n", r->m.dir);
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    report_free(r);
    return rc;
}
