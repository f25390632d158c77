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

#define REPORT_DEFAULT_DIR "out/report"
#define REPORT_MAX_MODES 40
/* Samples of the maneuver per model for the default time step (the
 * settings' default_samples): the window the policy chooses, at a step
 * that keeps step.json to a few MB. */
#define REPORT_STEP_SAMPLES ((size_t)20000)
/* Rows of the eigenvalue table. */
#define REPORT_EIGEN_ROWS 5
/* Mode shapes drawn, and their grid. */
#define REPORT_SHAPES 4
#define REPORT_SHAPE_POINTS 201

const slew_model_kind report_models[NMODELS] = {
    SLEW_MODEL_CASE1, SLEW_MODEL_CASE2, SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};

/* The comparison covers the open loops too (on poles only). */
static const slew_model_kind compare_kinds[] = {
    SLEW_MODEL_CASE1, SLEW_MODEL_CASE2,        SLEW_MODEL_CASE3,
    SLEW_MODEL_SERVO, SLEW_MODEL_OPEN_CLAMPED, SLEW_MODEL_OPEN_PINNED};

static FILE *md_fp;

static void md(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void md(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(md_fp, fmt, ap);
    va_end(ap);
}

/* Number for the report: %.*g, or an em dash when it is missing. */
static const char *num(char *buf, size_t len, double x, int prec)
{
    if (x == 0)
        x = 0; /* no "-0" */
    if (!isfinite(x))
        snprintf(buf, len, "—");
    else
        snprintf(buf, len, "%.*g", prec, x);
    return buf;
}
#define NUMBUF 40
#define N4(x) num((char[NUMBUF]){0}, NUMBUF, (x), 4)
#define N6(x) num((char[NUMBUF]){0}, NUMBUF, (x), 6)
#define PL(n) ((n) == 1 ? "" : "s")

char *xasprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return NULL;
    char *s = malloc((size_t)n + 1);
    if (!s)
        return NULL;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

char *report_path(const report *r, const char *name)
{
    return xasprintf("%s/%s", slew_outdir_tmp(r->outdir), name);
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
    snprintf(hit, len - (size_t)(hit - buf), "%s%s", r->dir, rest);
    free(rest);
}

static const char *model_name(int m) { return slew_model_name(report_models[m]); }

/* ------------------------------------------------------------------ */
/* Parts                                                                */
/* ------------------------------------------------------------------ */

/* A part failed: why (one line), counted for the line on stderr. */
static void part_failed(report *r, report_part *p, const char *what,
                        const char *why)
{
    p->ok = 0;
    snprintf(p->why, sizeof p->why, "%s", *why ? why : "failed");
    if (r->nwarn++ == 0)
        snprintf(r->first_warn, sizeof r->first_warn, "%s: %s", what, p->why);
}

/* Writes the data file `name` with write(fp, arg) (a slew_write_*
 * wrapper). 0, or -1 with the part marked failed. */
typedef slew_status (*writer_fn)(FILE *fp, const void *arg);
static int write_data(report *r, report_part *p, const char *name,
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

static const char *const eig_file[NEIG] = {
    "eigen-pinned.json", "eigen-spring.json", "eigen-spring-hub.json",
    "eigen-clamped.json"};

static void gather_eigen(report *r)
{
    const double beam[3] = {r->sys.length, r->sys.EI, r->sys.rho};
    const double j = r->der.hub_inertia_nd;
    const slew_bc bc[NEIG] = {{.kind = SLEW_BC_PINNED, .ratio = 0, .hub_inertia = 0},
                              {.kind = SLEW_BC_SPRING, .ratio = r->der.ratio, .hub_inertia = 0},
                              {.kind = SLEW_BC_SPRING, .ratio = r->der.ratio, .hub_inertia = j},
                              {.kind = SLEW_BC_CLAMPED, .ratio = 0, .hub_inertia = 0}};
    size_t n = r->modes > REPORT_EIGEN_ROWS ? r->modes : REPORT_EIGEN_ROWS;
    for (int e = 0; e < NEIG; e++) {
        if (e == EIG_SPRING_J && !(j > 0))
            continue; /* the same as EIG_SPRING */
        slew_detail d;
        if (slew_analysis_eigen(&bc[e], n, beam, &r->eig[e], &d) != SLEW_OK)
            part_failed(r, &r->eig_part[e], eig_file[e], d.text);
        else if (write_data(r, &r->eig_part[e], eig_file[e], w_eigen,
                            r->eig[e]) != 0)
            slew_eigen_table_free(&r->eig[e]);
    }
    slew_detail d;
    size_t ns = r->modes < REPORT_SHAPES ? r->modes : REPORT_SHAPES;
    if (slew_analysis_modes(&bc[EIG_SPRING_J], ns, REPORT_SHAPE_POINTS,
                            &r->shapes, &d) != SLEW_OK)
        part_failed(r, &r->shapes_part, "mode shapes", d.text);
    else if (write_data(r, &r->shapes_part, "modes.json", w_modes,
                        r->shapes) != 0)
        slew_mode_grid_free(&r->shapes);
}

static void gather_poles(report *r)
{
    for (int m = 0; m < NMODELS; m++) {
        char file[64];
        snprintf(file, sizeof file, "poles-%s.json", model_name(m));
        slew_model_choice c = {0, report_models[m]};
        slew_detail d;
        if (slew_analysis_poles(&r->sys, c, r->modes, &r->set, &r->poles[m],
                                &d) != SLEW_OK)
            part_failed(r, &r->poles_part[m], file, d.text);
        else if (write_data(r, &r->poles_part[m], file, w_poles,
                            r->poles[m]) != 0)
            slew_poles_free(&r->poles[m]);
    }
    slew_model_choice c = {1, SLEW_MODEL_AUTO};
    slew_detail d;
    /* Two exact poles more than the models have: what they miss. */
    if (slew_analysis_poles(&r->sys, c, r->modes + 2, &r->set, &r->exact,
                            &d) != SLEW_OK)
        part_failed(r, &r->exact_part, "poles-exact.json", d.text);
    else if (write_data(r, &r->exact_part, "poles-exact.json", w_poles,
                        r->exact) != 0)
        slew_poles_free(&r->exact);
}

static void gather_bode(report *r)
{
    slew_model_choice c[1 + NMODELS] = {{1, SLEW_MODEL_AUTO}};
    size_t nc = 1;
    for (int m = 0; m < NMODELS; m++)
        if (r->poles[m]) /* the models that can be built */
            c[nc++] = (slew_model_choice){0, report_models[m]};
    static const slew_output out[2] = {SLEW_OUT_HUB_ANGLE,
                                       SLEW_OUT_TIP_ANGLE};
    static const char *const file[2] = {"bode-hub.json", "bode-tip.json"};
    for (int k = 0; k < 2; k++) {
        slew_freq_spec where = {NULL, 0, NAN, NAN, 0};
        slew_detail d;
        if (slew_analysis_freqresp(&r->sys, c, nc, r->modes, out[k], &where,
                                   &r->set, &r->bode[k], &d) != SLEW_OK)
            part_failed(r, &r->bode_part[k], file[k], d.text);
        else if (write_data(r, &r->bode_part[k], file[k], w_freqresp,
                            r->bode[k]) != 0)
            slew_freqresp_free(&r->bode[k]);
    }
}

static void gather_compare(report *r)
{
    w_settings = &r->set;
    slew_status st = slew_analysis_compare(
        &r->sys, compare_kinds, sizeof compare_kinds / sizeof *compare_kinds,
        1, r->modes, &r->set, &r->compare);
    if (st != SLEW_OK)
        part_failed(r, &r->compare_part, "compare.json",
                    slew_status_str(st));
    else if (write_data(r, &r->compare_part, "compare.json", w_compare,
                        r->compare) != 0)
        slew_compare_free(&r->compare);
    slew_detail d;
    if (slew_analysis_map(&r->sys, report_models, NMODELS, r->modes, &r->set,
                          &r->map, &d) != SLEW_OK)
        part_failed(r, &r->map_part, "compare-map.json", d.text);
    else if (write_data(r, &r->map_part, "compare-map.json", w_map,
                        r->map) != 0)
        slew_map_free(&r->map);
}

/* compare's row of model kind at the report's mode count, or NULL. */
static const slew_compare_row *compare_row(const report *r,
                                           slew_model_kind kind)
{
    for (size_t i = 0; r->compare && i < r->compare->nrows; i++)
        if (r->compare->rows[i].kind == kind &&
            r->compare->rows[i].modes == r->modes)
            return &r->compare->rows[i];
    return NULL;
}

/* The model the comparison rates closest to the exact solution (among
 * those whose static gains are right, when there is one), or -1. */
static int best_model(const report *r, int *static_ok)
{
    long i = slew_compare_best(r->compare, r->modes, 1, &r->set);
    *static_ok = i >= 0;
    if (i < 0)
        i = slew_compare_best(r->compare, r->modes, 0, &r->set);
    for (int m = 0; i >= 0 && m < NMODELS; m++)
        if (report_models[m] == r->compare->rows[i].kind)
            return m;
    return -1;
}

static void gather_step(report *r)
{
    /* Shown: the best model, the clamped-free textbook one (what that
     * assumption costs) and the paper's model for this kL/EI, each once,
     * among those that can be built. */
    slew_model_kind kinds[3];
    size_t nk = 0;
    int static_ok, best = best_model(r, &static_ok);
    int paper = r->der.paper_case - 1; /* case1..case3 */
    if (best >= 0) {
        r->step_why[nk] =
            static_ok ? "the model the comparison in Section 7 rates closest "
                        "to the exact solution among those whose static "
                        "gains are right"
                      : "the model the comparison in Section 7 rates closest "
                        "to the exact solution";
        kinds[nk++] = report_models[best];
    }
    if (best != 0 && r->poles[0]) {
        r->step_why[nk] = "the clamped-free textbook model, shown for what "
                          "that assumption costs";
        kinds[nk++] = report_models[0];
    }
    if (paper > 0 && paper < 3 && paper != best && r->poles[paper]) {
        r->step_why[nk] = "the paper's model for this kL/EI";
        kinds[nk++] = report_models[paper];
    }
    if (nk == 0) {
        part_failed(r, &r->step_part, "step.json",
                    "no closed-loop model can be built");
        return;
    }
    slew_time_spec spec = {kinds, nk, r->modes,
                           {SLEW_PROFILE_CYCLOIDAL, r->angle, r->duration},
                           NAN, NAN, NULL, 0};
    /* The maneuver is shown for tail_periods after the profile: waiting
     * for a lightly damped mode to settle (slew step's default, up to
     * settle_max_periods) would leave the figure a flat line of hundreds of
     * seconds and coarsen its step. The window policy stays the one of
     * slew_analysis_time_window, with its settling wait capped there. */
    slew_analysis_settings shown = r->set;
    shown.settle_max_periods = shown.tail_periods;
    slew_detail d;
    if (slew_analysis_time(&r->sys, &spec, &shown, &r->step, &d) != SLEW_OK)
        part_failed(r, &r->step_part, "step.json", d.text);
    else if (write_data(r, &r->step_part, "step.json", w_time, r->step) != 0)
        slew_time_response_free(&r->step);
}

/* ------------------------------------------------------------------ */
/* The Markdown                                                         */
/* ------------------------------------------------------------------ */

static void unavailable(const char *what, const report_part *p)
{
    md("> **%s unavailable:** %s.\n\n", what, p->why);
}

static void figure(const report *r, int k, const char *alt)
{
    if (r->fig[k].ok)
        md("![%s](%s%s)\n\n", alt, report_fig_name[k], r->fig_ext);
    else
        md("> **Figure unavailable:** %s.\n\n", r->fig[k].why);
}

/* A pole in words: "1.093 Hz (ζ = 0.0018)", or for a real pole
 * "overdamped, time constant 0.31 s" (it does not oscillate: no Hz). */
static void pole_words(const slew_pole *p)
{
    if (p->im > 0)
        md("%s Hz (ζ = %s)", N4(SLEW_HZ(p->wn)), N4(p->zeta));
    else if (p->re < 0)
        md("overdamped, time constant %s s", N4(-1 / p->re));
    else
        md("a real pole at %s rad/s", N4(p->re));
}

/* Two table cells for a pole: f_n and ζ, or the time constant. */
static void pole_cells(const slew_pole *p)
{
    if (p->im > 0)
        md(" %s | %s |", N6(SLEW_HZ(p->wn)), N6(p->zeta));
    else if (p->re < 0)
        md(" overdamped, τ = %s s | 1 |", N4(-1 / p->re));
    else
        md(" real, %s rad/s | — |", N4(p->re));
}

static const char *system_label(const report *r)
{
    return r->system_path ? r->system_path : "the built-in default system";
}

/* The first modes' frequencies [Hz] of eigenvalue set e, NAN if missing. */
static double eig_hz(const report *r, int e, size_t i)
{
    const slew_eigen_table *t = r->eig[e];
    return t && i < t->n && t->si ? t->si[i].freq : NAN;
}

static int spring_set(const report *r)
{
    return r->eig[EIG_SPRING_J] ? EIG_SPRING_J : EIG_SPRING;
}

static void write_case_words(report *r)
{
    double kappa = r->der.ratio;
    int pc = r->der.paper_case;
    md("The compliance ratio of this system is **kL/EI = %s**: the servo "
       "stiffness k compared with the beam's own bending stiffness EI/L. "
       "The paper's rough guide puts it in **case %d**.\n\n",
       N4(kappa), pc);
    switch (pc) {
    case 1:
        md("*In plain words:* the servo is about %s times stiffer than the "
              "beam. When the beam vibrates, the hub hardly turns, so the root "
              "behaves almost like a clamp, and the classical clamped-free "
              "(cantilever) modes should describe the vibration well. The "
              "paper recommends its Eq. 19 with clamped-free modes (model "
              "`case1`).\n\n",
           N4(kappa));
        break;
    case 2:
        md("*In plain words:* the servo and the beam are comparably stiff. "
              "When the beam vibrates it turns the hub noticeably against the "
              "servo, so the root is neither clamped nor free to rotate. "
              "Clamped-free (cantilever) modes have zero slope at the hub, so "
              "they cannot bend the root against the servo spring; the paper "
              "therefore recommends `case2`: modes of a beam pinned on a "
              "rotational spring of stiffness k (spring-free modes), coupled "
              "to the servo through their slope at the hub.\n\n");
        break;
    case 3:
        md("*In plain words:* the servo is soft compared with the beam. The "
              "beam swings on the servo almost like a rigid body on a weak "
              "spring: its first spring-free mode is nearly a straight line, "
              "the same motion as the hub angle itself, and keeping both makes "
              "the mass matrix nearly singular. The paper recommends `case3`: "
              "it drops that first mode and couples the remaining (nearly "
              "pinned-free) modes to the servo through stiffness only.\n\n");
        break;
    default:
        break;
    }
    /* What the boundary condition does to the first frequency, in numbers:
     * the bare cantilever against the servo-held beam. */
    double fc = eig_hz(r, EIG_CLAMPED, 0), fs = eig_hz(r, spring_set(r), 0);
    double fp = eig_hz(r, EIG_PINNED, 1);
    if (isfinite(fc) && isfinite(fs)) {
        md("In numbers: a bare cantilever analysis (clamped root) puts this "
           "beam's first vibration at %s Hz; held by this servo its first "
           "mode is at %s Hz",
           N4(fc), N4(fs));
        if (isfinite(fp))
            md(", and a freely pinned beam would have its first bending mode "
               "at %s Hz",
               N4(fp));
        md(" (Section 3). How far each model is from the exact solution for "
           "this system is measured in Sections 4 and 7.\n\n");
    }
    md("The boundaries 1 and 10 are the paper's rule of thumb, not sharp "
       "limits.\n\n");
    md("The motor's rotor, seen through the gear, adds a hub inertia j = "
       "J/(ρL³) = %s (the rigid beam itself is 1/3 in these units). "
       "Back-emf and friction act as a rotary damper b = %s "
       "(nondimensional). The paper keeps both in the hub's equation of "
       "motion but neglects them when it computes the mode shapes; the exact "
       "solution keeps them in the boundary condition, and the `servo` "
       "model's modes include the hub inertia.\n\n",
       N4(r->der.hub_inertia_nd), N4(r->der.damping_nd));
}

/* The comment block at the top of a system file says where its numbers
 * come from (the examples have one): quoted, it tells the reader what the
 * hardware is. */
static void write_file_comment(const report *r)
{
    if (!r->system_path)
        return;
    FILE *fp = fopen(r->system_path, "r");
    if (!fp)
        return;
    char *line = NULL;
    size_t len = 0;
    int n = 0;
    while (n < 30 && getline(&line, &len, fp) > 0) {
        line[strcspn(line, "\r\n")] = '\0';
        const char *t = line + strspn(line, " \t");
        if (*t == '\0' && n == 0)
            continue;
        if (*t != '#')
            break;
        t++;
        if (*t == ' ')
            t++;
        if (n++ == 0)
            md("From the system file:\n\n");
        md("> %.300s\n", t);
    }
    if (n)
        md("\n");
    free(line);
    fclose(fp);
}

static void write_system(report *r)
{
    const slew_system *s = &r->sys;
    const slew_derived *d = &r->der;
    md("## 1. The system\n\n");
    write_file_comment(r);
    md("| part | quantity | value | unit |\n|---|---|---:|---|\n");
    md("| beam | length L | %s | m |\n", N6(s->length));
    md("| beam | flexural rigidity EI | %s | N m² |\n", N6(s->EI));
    md("| beam | mass per length ρ | %s | kg/m |\n", N6(s->rho));
    md("| motor | torque constant K_t | %s | N m/A |\n", N6(s->Kt));
    md("| motor | back-emf constant K_b | %s | V s/rad |\n", N6(s->Kb));
    md("| motor | armature resistance R_a | %s | Ω |\n", N6(s->Ra));
    md("| motor | rotor inertia I_m | %s | kg m² |\n", N6(s->Im));
    md("| motor | bearing friction c_v | %s | N m s/rad |\n", N6(s->cv));
    md("| gear | ratio N_g | %s | — |\n", N6(s->gear_ratio));
    md("| hub | added inertia | %s | kg m² |\n", N6(s->hub_inertia));
    md("| servo | position gain K_p | %s | V/rad |\n", N6(s->Kp));
    md("| servo | velocity gain K_v | %s | V s/rad |\n\n", N6(s->Kv));
    md("### Derived quantities\n\n");
    md("| symbol | value | unit | meaning |\n|---|---:|---|---|\n");
    md("| k | %s | N m/rad | servo stiffness N_g K_t K_p / R_a: the restoring "
       "torque per radian of hub error |\n", N6(d->k));
    md("| b_v | %s | N m s/rad | hub damper (c_v + K_b K_t/R_a) N_g² + N_g "
       "K_t K_v/R_a: back-emf, friction and velocity feedback |\n",
       N6(d->b_v));
    md("| J | %s | kg m² | hub inertia I_m N_g² + added hub inertia |\n",
       N6(d->J));
    md("| I_b | %s | kg m² | inertia of the rigid beam about the axis, "
       "ρL³/3 |\n", N6(d->I_b));
    md("| kL/EI | %s | — | compliance ratio: servo stiffness over beam "
       "stiffness EI/L |\n", N6(d->ratio));
    md("| j | %s | — | hub inertia J/(ρL³) |\n", N6(d->hub_inertia_nd));
    md("| b | %s | — | hub damper b_v L/(EI τ0) |\n", N6(d->damping_nd));
    md("| τ0 | %s | s | time unit L² √(ρ/EI): a mode with eigenvalue β "
       "vibrates at β²/τ0 rad/s |\n", N6(d->tau0));
    md("| case | %d | — | the paper's case for this kL/EI |\n\n",
       d->paper_case);
    md("## 2. Compliance ratio and the paper's case\n\n");
    write_case_words(r);
}

static void write_eigen(report *r)
{
    md("## 3. Beam eigenvalues and mode shapes\n\n");
    md("The vibration of the beam is built from its *modes*: shapes φ_i that "
       "vibrate on their own at one frequency each. Which shapes and "
       "frequencies the beam has depends on what holds its root. β_i = a_i L "
       "is the nondimensional eigenvalue, the mode's frequency is β_i²/τ0 "
       "rad/s. The table puts the two textbook assumptions beside the beam "
       "held by this servo (pinned on a rotational spring k); each "
       "spring-free value lies between the pinned-free and clamped-free ones "
       "(the paper's Table 2). Data: eigen-*.json.\n\n");
    int hub = r->eig[EIG_SPRING_J] != NULL || r->der.hub_inertia_nd > 0;
    int sp = spring_set(r);
    md("| mode | pinned-free β (f) | spring-free β (f) |%s clamped-free β "
       "(f) | hub slope Γ = φ'(0) | tip φ(1) |\n|---:|---:|---:|%s---:|---:|"
       "---:|\n",
       hub ? " spring + hub inertia β (f) |" : "", hub ? "---:|" : "");
    size_t n = r->modes > REPORT_EIGEN_ROWS ? r->modes : REPORT_EIGEN_ROWS;
    for (size_t i = 0; i < n; i++) {
        md("| %zu |", i + 1);
        for (int e = 0; e < NEIG; e++) {
            if (e == EIG_SPRING_J && !hub)
                continue;
            const slew_eigen_table *t = r->eig[e];
            if (!t || i >= t->n)
                md(" — |");
            else if (t->modes[i].beta == 0)
                md(" 0 (rigid rotation) |");
            else
                md(" %s (%s Hz) |", N6(t->modes[i].beta), N4(eig_hz(r, e, i)));
        }
        const slew_eigen_table *t = r->eig[sp];
        md(" %s | %s |\n", N4(t && i < t->n ? t->modes[i].slope0 : NAN),
           N4(t && i < t->n ? t->modes[i].tip : NAN));
    }
    md("\nΓ and φ(1) are those of the %s modes, mass-normalized "
       "(nondimensional). A large hub slope Γ_i means the mode bends the "
       "root against the servo, so the servo both feels and excites it.\n\n",
       sp == EIG_SPRING_J ? "spring + hub inertia" : "spring-free");
    for (int e = 0; e < NEIG; e++)
        if (!r->eig[e] && (e != EIG_SPRING_J || hub))
            unavailable(eig_file[e], &r->eig_part[e]);
    md("### Mode shapes\n\n");
    if (!r->shapes) {
        unavailable("Mode shapes", &r->shapes_part);
        return;
    }
    figure(r, FIG_MODES, "Mode shapes");
    md("*The first mode shapes of the beam on the servo spring, "
       "mass-normalized, drawn with a positive tip. A clamped root would "
       "force zero slope at ξ = 0; here every mode leaves the hub at a slope "
       "Γ_i ≠ 0: the vibration turns the hub, and the servo feels it (the "
       "paper's modal participation factor). Data: "
       "[modes.json](modes.json).*\n\n");
}

static void write_poles(report *r)
{
    md("## 4. Closed-loop poles\n\n");
    md("A *pole* is one way the controlled system moves freely: an "
       "oscillating pole vibrates at the natural frequency f_n and decays "
       "with damping ratio ζ (fraction of critical damping); a real pole is "
       "*overdamped*: it does not oscillate but creeps back with a time "
       "constant τ. Every model uses %zu mode%s; the exact poles come from "
       "the distributed beam with the servo boundary condition, without "
       "truncation.\n\n",
       r->modes, PL(r->modes));
    if (!r->exact) {
        unavailable("Exact poles", &r->exact_part);
        return;
    }
    md("| # | exact f_n [Hz] | exact ζ |");
    for (int m = 0; m < NMODELS; m++)
        if (r->poles[m])
            md(" %s f_n [Hz] | %s ζ |", model_name(m), model_name(m));
    md("\n|---:|---:|---:|");
    for (int m = 0; m < NMODELS; m++)
        if (r->poles[m])
            md("---:|---:|");
    md("\n");
    /* Each exact pole with each model's pole nearest to it
     * (slew_pole_nearest, the pairing of the comparison); a model pole
     * already shown beside a lower exact pole is not repeated. */
    size_t nearest[NMODELS][REPORT_MAX_MODES + 2];
    for (size_t i = 0; i < r->exact->n; i++) {
        md("| %zu |", i + 1);
        pole_cells(&r->exact->p[i]);
        for (int m = 0; m < NMODELS; m++) {
            const slew_poles *p = r->poles[m];
            if (!p)
                continue;
            size_t k = slew_pole_nearest(p->p, p->n, &r->exact->p[i],
                                         r->der.tau0, NULL);
            nearest[m][i] = k;
            int shown = 0;
            for (size_t e = 0; e < i; e++)
                shown |= nearest[m][e] == k;
            if (shown)
                md(" — | — |");
            else
                pole_cells(&p->p[k]);
        }
        md("\n");
    }
    md("\nBeside each exact pole is each model's pole nearest to it in the "
       "complex plane (the pairing the comparison of Section 7 uses); — "
       "means that pole is already shown beside a lower exact pole (a model "
       "with %zu modes has fewer poles than the %zu exact ones listed).",
       r->modes, r->exact->n);
    for (int m = 0; m < NMODELS; m++) {
        const slew_poles *p = r->poles[m];
        if (!p)
            continue;
        int extra = 0;
        for (size_t k = 0; k < p->n; k++) {
            int taken = 0;
            for (size_t i = 0; i < r->exact->n; i++)
                taken |= nearest[m][i] == k;
            if (taken)
                continue;
            md("%s", extra ? ", " : "");
            if (!extra)
                md(" Poles of `%s` no exact pole is nearest to: ",
                   model_name(m));
            pole_words(&p->p[k]);
            extra = 1;
        }
        if (extra)
            md(".");
    }
    md(" Data: poles-*.json.\n\n");
    for (int m = 0; m < NMODELS; m++)
        if (!r->poles[m])
            unavailable(model_name(m), &r->poles_part[m]);
    figure(r, FIG_POLES, "Pole map");
    md("*Natural frequency and damping of every pole. A model is right "
       "where its marker sits on the exact circle; overdamped (real) poles "
       "sit at ζ = 1.");
    if (r->pole_floor > 0)
        md(" Poles with ζ below %s (undamped or unstable ones included) are "
           "drawn on the bottom line.",
           N4(r->pole_floor));
    md("*\n\n");
}

static void write_bode(report *r)
{
    static const char *const outs[2] = {"hub", "tip"};
    md("## 5. Frequency responses\n\n");
    md("How the system answers a sinusoidal command θ_ref of each frequency: "
       "gain in dB (0 dB: the output swings as much as the command) and "
       "phase. Peaks are resonances (the poles above); a model that "
       "misplaces them will mispredict vibration at those frequencies.\n\n");
    for (int k = 0; k < 2; k++) {
        md("### %s\n\n", k == 0 ? "Hub angle per commanded angle (what the "
                                  "sensor sees)"
                                : "Tip position angle per commanded angle "
                                  "(what the tip does)");
        const slew_freqresp *b = r->bode[k];
        if (!b) {
            unavailable("Frequency response", &r->bode_part[k]);
            continue;
        }
        figure(r, k == 0 ? FIG_BODE_HUB : FIG_BODE_TIP, outs[k]);
        slew_freqresp_extreme x;
        if (slew_freqresp_max(b, 0, &x) == SLEW_OK) {
            if (x.interior)
                md("*The exact response peaks at %s Hz with %s dB.* ",
                   N4(SLEW_HZ(x.w)), N4(x.mag_db));
            else
                md("*The exact response has no resonance peak in the band: "
                   "it is largest, %s dB, at the %s frequency shown (%s "
                   "Hz).* ",
                   N4(x.mag_db), x.index == 0 ? "lowest" : "highest",
                   N4(SLEW_HZ(x.w)));
        }
        md("*Exact solution and every model, %zu mode%s. Data: "
           "[bode-%s.json](bode-%s.json) (frequencies in rad/s).*\n\n",
           r->modes, PL(r->modes), outs[k], outs[k]);
    }
    /* The static errors are the comparison's (at w -> 0). */
    if (!r->compare)
        return;
    md("Static error (ω → 0, where hub and tip follow the command), "
       "|H_model − H_exact| of the hub / tip angle:");
    for (int m = 0; m < NMODELS; m++) {
        const slew_compare_row *row = compare_row(r, report_models[m]);
        if (!row || row->status != SLEW_OK)
            continue;
        md("%s `%s` %s / %s", m ? "," : "", model_name(m),
           N4(row->hub_dc_error), N4(row->tip_dc_error));
    }
    md(".");
    for (int m = 0; m < NMODELS; m++) {
        const slew_compare_row *row = compare_row(r, report_models[m]);
        if (row && row->status == SLEW_OK &&
            (row->hub_dc_error > r->set.verdict_tol ||
             row->tip_dc_error > r->set.verdict_tol))
            md(" **`%s` misses the static response by more than %s%%**: its "
               "truncated modes do not add up to the beam's steady "
               "deflection, so it settles at the wrong angle.",
               model_name(m), N4(100 * r->set.verdict_tol));
    }
    md("\n\n");
}

static void write_step(report *r)
{
    md("## 6. A slew maneuver\n\n");
    const slew_time_response *t = r->step;
    if (!t) {
        unavailable("Maneuver", &r->step_part);
        return;
    }
    const slew_time_window *w = &t->window;
    md("The hub is commanded through a cycloidal rest-to-rest profile: "
       "θ_ref(t) = A (t/T − sin(2πt/T)/(2π)) for A = %s rad in T = %s s, "
       "then held (velocity and acceleration start and end at zero, so only "
       "the beam's flexibility makes it vibrate). T is %s periods of the "
       "slowest oscillating pole (%s Hz), and the simulation goes on to %s "
       "s, %s periods after the profile (`slew step` without `--time` waits "
       "longer, until the slow poles have decayed to %s%%, for at most %s "
       "periods). Each model is "
       "discretized exactly (matrix exponential) at an output step of %s s, "
       "so no integration error builds up; the error of holding the profile "
       "between samples is estimated at %s rad.",
       N4(t->profile.angle), N4(t->profile.duration),
       N4(r->set.maneuver_periods), N4(SLEW_HZ(w->w_slow)), N4(w->tend),
       N4(r->set.tail_periods), N4(100 * r->set.settle_tol),
       N4(r->set.settle_max_periods),
       N4(w->dt), N4(t->series[0].info.hold_error));
    for (size_t s = 0; s < t->nseries; s++)
        if (t->series[s].info.nyquist_ratio > 1)
            md(" The step is coarser than half a period of `%s`'s fastest "
               "mode, which the samples alias (they are still exact "
               "values).",
               t->series[s].name);
    md("\n\n");
    figure(r, FIG_MANEUVER, "Slew maneuver");
    md("*Hub angle, tip deflection (relative to the rotating hub line) and "
       "armature voltage. Data: [step.json](step.json) (SI units).*\n\n");
    md("| model | peak tip deflection [mm] | largest tip deflection after T "
       "[mm] | what it is | peak voltage [V] | hub angle at the end [rad] "
       "|\n|---|---:|---:|---|---:|---:|\n");
    for (size_t s = 0; s < t->nseries; s++) {
        slew_time_extent all, after, volt;
        slew_time_after(t, s, SLEW_OUT_TIP_DEFLECTION, -INFINITY, &all);
        slew_time_after(t, s, SLEW_OUT_TIP_DEFLECTION, t->profile.duration,
                        &after);
        slew_time_after(t, s, SLEW_OUT_VOLTAGE, -INFINITY, &volt);
        /* A deflection that keeps its sign after the maneuver is the beam
         * still bent behind a hub that has not arrived: a lag, not a
         * vibration. */
        md("| %s | %s | %s | %s | %s | %s |\n", t->series[s].name,
           N4(1000 * all.max_abs), N4(1000 * after.max_abs),
           after.sign_changes >= 2 ? "residual vibration"
                                   : "quasi-static lag deflection",
           N4(volt.max_abs), N4(t->series[s].metrics.final_hub));
    }
    md("\nThe models are linear: every number scales with the slew angle, "
       "and nothing here saturates. Compare the peak voltage with what the "
       "amplifier can deliver before trusting a faster maneuver.");
    for (size_t s = 0; s < t->nseries; s++)
        if (r->step_why[s])
            md(" `%s` is %s.", t->series[s].name, r->step_why[s]);
    md("\n\n");
}

/* "from A to B" runs of the kL/EI grid where model k is within tol. */
static void write_map_ranges(const slew_map *m, size_t k)
{
    const double *e = m->err + k * m->np;
    int any = 0;
    for (size_t i = 0; i < m->np;) {
        if (!(e[i] < m->tol)) {
            i++;
            continue;
        }
        size_t j = i;
        while (j + 1 < m->np && e[j + 1] < m->tol)
            j++;
        md("%s", any ? ", " : "");
        if (i == 0 && j == m->np - 1)
            md("everywhere on the grid");
        else if (i == 0)
            md("up to %s", N4(m->ratio[j]));
        else if (j == m->np - 1)
            md("from %s up", N4(m->ratio[i]));
        else if (i == j)
            md("at %s", N4(m->ratio[i]));
        else
            md("%s to %s", N4(m->ratio[i]), N4(m->ratio[j]));
        any = 1;
        i = j + 1;
    }
    if (!any)
        md("nowhere on the grid");
}

static void write_compare(report *r)
{
    char tol[NUMBUF];
    num(tol, sizeof tol, 100 * r->set.verdict_tol, 4);
    md("## 7. Which model to trust\n\n");
    md("Each model's closed-loop poles against the exact ones (relative "
       "error |p − p_exact| / |p_exact| of the model pole nearest to each "
       "exact pole), the worst relative error of its hub and tip frequency "
       "responses over the band it should resolve (relative to the exact "
       "response's peak), and its static hub error |H_model − H_exact| at "
       "ω → 0, which a peak-relative error cannot show. `open-*` are the "
       "open-loop models, compared on poles only with the exact open loop "
       "(kL/EI = 0). Data: [compare.json](compare.json).\n\n");
    const slew_compare *c = r->compare;
    if (!c) {
        unavailable("Comparison", &r->compare_part);
    } else {
        md("| model | modes | pole 1 error | pole 2 error | worst pole error "
           "| hub response error | tip response error | static hub error | "
           "verdict |\n|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
        for (size_t i = 0; i < c->nrows; i++) {
            const slew_compare_row *row = &c->rows[i];
            if (row->modes != r->modes)
                continue;
            slew_verdict v;
            slew_compare_verdict(row, &r->set, &v);
            char words[300];
            slew_verdict_text(row, &r->set, words, sizeof words);
            int ok = row->status == SLEW_OK;
            md("| %s | %zu | %s | %s | %s | %s | %s | %s | %s |\n",
               slew_model_name(row->kind), row->modes,
               N4(ok && row->npoles > 0 ? row->pole_rel_errors[0] : NAN),
               N4(ok && row->npoles > 1 ? row->pole_rel_errors[1] : NAN),
               N4(ok ? v.worst : NAN), N4(row->hub_error), N4(row->tip_error),
               N4(row->hub_dc_error), words);
        }
        int static_ok, best = best_model(r, &static_ok);
        if (best >= 0)
            md("\nClosest to the exact solution with %zu mode%s (worst of its "
               "hub and tip response errors%s): **`%s`**.",
               r->modes, PL(r->modes),
               static_ok ? ", among the models whose static errors are "
                           "within the verdict threshold"
                         : "",
               model_name(best));
        md("\n\nWorst relative error of the first two poles, by number of "
           "modes:\n\n| model |");
        for (size_t n = 1; n <= r->modes; n++)
            md(" N = %zu |", n);
        md("\n|---|");
        for (size_t n = 1; n <= r->modes; n++)
            md("---:|");
        md("\n");
        for (size_t k = 0; k < sizeof compare_kinds / sizeof *compare_kinds;
             k++) {
            md("| %s |", slew_model_name(compare_kinds[k]));
            for (size_t n = 1; n <= r->modes; n++) {
                double e = NAN;
                for (size_t i = 0; i < c->nrows; i++)
                    if (c->rows[i].kind == compare_kinds[k] &&
                        c->rows[i].modes == n &&
                        c->rows[i].status == SLEW_OK) {
                        slew_verdict v;
                        slew_compare_verdict(&c->rows[i], &r->set, &v);
                        e = v.first_two;
                    }
                md(" %s |", N4(e));
            }
            md("\n");
        }
        md("\n");
        figure(r, FIG_COMPARE, "Pole error against modes");
        md("*Worst relative error over the exact poles each model with N "
           "modes should resolve (below the dashed line: within %s%%); the "
           "open-loop models, dotted, against the exact open loop. It can "
           "grow with N although every given pole converges, because a "
           "truncated model's highest poles are its least accurate and each "
           "added mode brings a new one into the comparison.*\n\n",
           tol);
    }
    md("### Where each model holds, over kL/EI\n\n");
    const slew_map *m = r->map;
    if (!m) {
        unavailable("Accuracy map", &r->map_part);
        return;
    }
    md("The same system swept over the compliance ratio (by changing the "
       "position gain K_p, at this system's hub inertia j = %s and damping "
       "b = %s), each model with %zu mode%s: where the worst relative error "
       "of its first two poles stays below %s%%. This is the measured "
       "version of the paper's three cases; this system sits at kL/EI = "
       "%s.\n\n",
       N4(m->hub_inertia_nd), N4(m->damping_nd), m->modes, PL(m->modes),
       N4(100 * m->tol), N4(r->der.ratio));
    md("| model | within %s%% for kL/EI |\n|---|---|\n", N4(100 * m->tol));
    for (size_t k = 0; k < m->nk; k++) {
        md("| %s | ", slew_model_name(m->kinds[k]));
        write_map_ranges(m, k);
        md(" |\n");
    }
    md("\n(grid from %s to %s, %zu points)\n\n", N4(m->ratio[0]),
       N4(m->ratio[m->np - 1]), m->np);
    figure(r, FIG_MAP, "Accuracy map over kL/EI");
    md("*Worst relative error of the first two poles against kL/EI, %zu "
       "mode%s; the dotted line is this system. Data: "
       "[compare-map.json](compare-map.json).*\n\n",
       m->modes, PL(m->modes));
}

static void write_summary(report *r)
{
    static const char *const case_words[] = {
        "stiff servo: the beam root acts nearly clamped",
        ("moderate: the root turns with the vibration, neither clamped nor "
         "pinned"),
        "soft servo: the beam swings almost rigidly on the servo"};
    int pc = r->der.paper_case;
    md("## Summary\n\n");
    md("- Compliance ratio **kL/EI = %s**: the paper's **case %d** (%s).\n",
       N4(r->der.ratio), pc, pc >= 1 && pc <= 3 ? case_words[pc - 1] : "?");
    if (r->exact) {
        md("- Lowest exact closed-loop poles: ");
        for (size_t i = 0; i < r->exact->n && i < 3; i++) {
            md("%s", i ? ", " : "");
            pole_words(&r->exact->p[i]);
        }
        size_t unstable = 0;
        for (size_t i = 0; i < r->exact->n; i++)
            unstable += r->exact->p[i].re > 0;
        if (unstable)
            md(". **%zu of the %zu lowest exact poles are unstable (positive "
               "real part): this servo cannot hold the beam.**\n",
               unstable, r->exact->n);
        else
            md("; all %zu computed are stable.\n", r->exact->n);
    }
    int static_ok, best = best_model(r, &static_ok);
    char words[300];
    if (best >= 0) {
        slew_verdict_text(compare_row(r, report_models[best]), &r->set, words,
                          sizeof words);
        md("- Most accurate model with %zu mode%s: **`%s`** — %s\n",
           r->modes, PL(r->modes), model_name(best), words);
        int paper = pc - 1;
        const slew_compare_row *row =
            paper > 0 && paper < 3 ? compare_row(r, report_models[paper])
                                   : NULL;
        if (row && paper != best) {
            slew_verdict_text(row, &r->set, words, sizeof words);
            md("- The paper's model for this kL/EI, `%s`: %s\n",
               model_name(paper), words);
        }
        row = compare_row(r, SLEW_MODEL_CASE1);
        if (row && best != 0) {
            slew_verdict_text(row, &r->set, words, sizeof words);
            md("- The clamped-free textbook model `case1`: %s\n", words);
        }
    }
    if (r->step) {
        slew_time_extent tip, volt;
        slew_time_after(r->step, 0, SLEW_OUT_TIP_DEFLECTION, -INFINITY, &tip);
        slew_time_after(r->step, 0, SLEW_OUT_VOLTAGE, -INFINITY, &volt);
        md("- A cycloidal slew of %s rad in %s s (`%s`): peak tip deflection "
           "%s mm, peak armature voltage %s V.\n",
           N4(r->step->profile.angle), N4(r->step->profile.duration),
           r->step->series[0].name, N4(1000 * tip.max_abs),
           N4(volt.max_abs));
    }
    if (r->nwarn)
        md("- **%zu part(s) of this report could not be computed**; the "
           "sections concerned say why.\n",
           r->nwarn);
    md("\n");
}

static void write_background(void)
{
    md(
       "## Background in two minutes\n\n"
       "A motor turns a slender flexible beam about a vertical axis at one "
       "end (the *hub*); the other end (the *tip*) is free, and the beam "
       "moves in the horizontal plane. A position servo drives the motor: "
       "the armature voltage is K_p × (commanded angle θ_ref − measured hub "
       "angle), minus K_v × hub rate if velocity feedback is used. This "
       "report follows E. Garcia and D. J. Inman, *Modeling of the Slewing "
       "Control of a Flexible Structure* (AIAA J. Guidance, Control, and "
       "Dynamics).\n\n"
       "- **Servo stiffness k.** Seen from the beam, the position loop acts "
       "like a torsional spring at the hub: turning the hub by Δθ away from "
       "the command costs a restoring torque k Δθ, with k = N_g K_t K_p / "
       "R_a. Back-emf and friction act like a rotary damper b_v, the motor "
       "rotor like extra hub inertia J (both multiplied by the gear ratio "
       "squared).\n"
       "- **Compliance ratio kL/EI.** The servo stiffness over the beam's "
       "bending stiffness EI/L. Large: the servo holds the root firmly. "
       "Small: the beam's vibration easily turns the hub.\n"
       "- **Why the clamped or pinned assumption matters.** Vibration "
       "models are built from mode shapes, and textbooks offer two: the "
       "root cannot rotate (clamped-free, a cantilever) or it rotates "
       "freely (pinned-free). A servo-held beam is in between: pinned on a "
       "spring k. The wrong choice gives wrong frequencies and, worse, "
       "wrong coupling between hub and vibration. Clamped-free modes have "
       "zero slope at the hub, so in such a model the beam can never bend "
       "its root against the servo (the paper's modal participation "
       "factors Γ_i = φ_i'(0) vanish); pinned-free modes have zero modal "
       "inertia, so the hub's acceleration would never excite them (the "
       "paper's Eq. 12).\n"
       "- **The paper's three cases** (its claims; Section 7 tests them "
       "for this system). Case 1 (kL/EI > 10): clamped-free "
       "modes are adequate. Case 2 (1 to 10): use spring-free modes, which "
       "couple to the servo through their slope at the hub Γ_i. Case 3 "
       "(below 1): the first spring-free mode is almost a rigid rotation "
       "and duplicates the hub angle; drop it.\n"
       "- **Models in this report.** `case1`, `case2`, `case3`: the "
       "paper's models for its three cases (each can be applied to any "
       "system, which is how they are compared). `servo`: modes of the "
       "beam on the spring with the hub inertia, damper coupled in (not in "
       "the paper; exact when there is no damping). *Exact*: the beam as a "
       "continuum with the servo boundary condition, no modes truncated: "
       "the reference every model is judged against.\n\n");
}

/* A word for a POSIX shell: quoted when it needs to be. */
static void md_word(const char *w)
{
    int plain = *w != '\0';
    for (const char *c = w; *c; c++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                    "0123456789-_./,:=+",
                    *c))
            plain = 0;
    if (plain) {
        md("%s", w);
        return;
    }
    md("'");
    for (const char *c = w; *c; c++)
        md(*c == '\'' ? "'\\''" : "%c", *c);
    md("'");
}

/* "slew CMD [SYSTEM] ARGS -o DIR/FILE" */
static void md_command(const report *r, const char *cmd, const char *args,
                       const char *file)
{
    md("slew %s ", cmd);
    if (r->system_path) {
        md_word(r->system_path);
        md(" ");
    }
    md("%s --format json -o ", args);
    char *out = xasprintf("%s/%s", r->dir, file);
    md_word(out ? out : file);
    free(out);
    md("\n");
}

/* The shortest text that reads back as x. */
static const char *exact_num(char *buf, size_t len, double x)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return buf;
}
#define EXACT(x) exact_num((char[NUMBUF]){0}, NUMBUF, (x))

static void write_files(const report *r)
{
    md("## Files and how to reproduce them\n\n");
    md("Every figure has its data beside it (JSON, SI units unless a name "
       "says otherwise), written by the writers of the `slew` commands "
       "below, which print the same bytes:\n\n```sh\n");
    char args[256], list[128] = "exact";
    for (int m = 0; m < NMODELS; m++) {
        if (!r->poles[m])
            continue;
        snprintf(args, sizeof args, "--model %s --modes %zu", model_name(m),
                 r->modes);
        snprintf(list + strlen(list), sizeof list - strlen(list), ",%s",
                 model_name(m));
        char file[64];
        snprintf(file, sizeof file, "poles-%s.json", model_name(m));
        md_command(r, "poles", args, file);
    }
    snprintf(args, sizeof args, "--model exact --modes %zu", r->modes + 2);
    md_command(r, "poles", args, "poles-exact.json");
    snprintf(args, sizeof args, "--model %s --modes %zu --output hub", list,
             r->modes);
    md_command(r, "bode", args, "bode-hub.json");
    snprintf(args, sizeof args, "--model %s --modes %zu --output tip", list,
             r->modes);
    md_command(r, "bode", args, "bode-tip.json");
    snprintf(args, sizeof args, "--modes 1..%zu", r->modes);
    md_command(r, "compare", args, "compare.json");
    snprintf(args, sizeof args, "--map --modes %zu", r->modes);
    md_command(r, "compare", args, "compare-map.json");
    if (r->step) {
        const slew_time_response *t = r->step;
        int n = snprintf(args, sizeof args, "--model ");
        for (size_t s = 0; s < t->nseries; s++)
            n += snprintf(args + n, sizeof args - (size_t)n, "%s%s",
                          s ? "," : "", t->series[s].name);
        snprintf(args + n, sizeof args - (size_t)n,
                 " --modes %zu --profile cycloidal --angle %s --duration %s "
                 "--time %s --dt %s",
                 r->modes, EXACT(t->profile.angle),
                 EXACT(t->profile.duration), EXACT(t->window.tend),
                 EXACT(t->window.dt));
        md_command(r, "step", args, "step.json");
    }
    md("```\n\neigen-*.json and modes.json are `slew eigen` and `slew modes` "
       "for the hub conditions of Section 3 (kL/EI = %s, j = %s), with the "
       "beam's SI values. The figures are drawn by `slew report` itself from "
       "these results.\n",
       EXACT(r->der.ratio), EXACT(r->der.hub_inertia_nd));
}

static int write_markdown(report *r, char *const *argv, int argc)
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
    md_fp = f.fp;
    md("# Slewing flexible beam: model report\n\n");
    md("System: **%s**. %zu mode%s per truncated model. Made by slew %s "
       "with `slew",
       system_label(r), r->modes, PL(r->modes), SLEW_VERSION);
    for (int i = 0; i < argc; i++) {
        md(" ");
        md_word(argv[i]);
    }
    md("`.\n\n");
    write_summary(r);
    write_background();
    write_system(r);
    write_eigen(r);
    write_poles(r);
    write_bode(r);
    write_step(r);
    write_compare(r);
    write_files(r);
    md_fp = NULL;
    return cli_file_close(&f);
}

/* ------------------------------------------------------------------ */
/* The command                                                          */
/* ------------------------------------------------------------------ */

static void usage(void)
{
    fputs("usage: slew report [SYSTEM] [-o DIR] [--modes N] [--angle RAD]\n"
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
          "  -h, --help          this text\n",
          stdout);
}

static void report_free(report *r)
{
    for (int e = 0; e < NEIG; e++)
        slew_eigen_table_free(&r->eig[e]);
    slew_mode_grid_free(&r->shapes);
    for (int m = 0; m < NMODELS; m++)
        slew_poles_free(&r->poles[m]);
    slew_poles_free(&r->exact);
    slew_freqresp_free(&r->bode[0]);
    slew_freqresp_free(&r->bode[1]);
    slew_compare_free(&r->compare);
    slew_map_free(&r->map);
    slew_time_response_free(&r->step);
    slew_outdir_abort(r->outdir);
    free((char *)r->dir);
    free(r);
}

static int parse_args(report *r, int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {"modes", required_argument, NULL, 'm'},
        {"angle", required_argument, NULL, 'a'},
        {"duration", required_argument, NULL, 'd'},
        {"figures", required_argument, NULL, 'f'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *dir = REPORT_DEFAULT_DIR;
    cli_getopt_reset();
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", opts)) != -1) {
        switch (c) {
        case 'o':
            dir = optarg;
            break;
        case 'm':
            if (cli_size("--modes", optarg, 1, REPORT_MAX_MODES, &r->modes))
                return CLI_EXIT_USAGE;
            break;
        case 'a':
            if (cli_double("--angle", optarg, 0, 100, CLI_LO_OPEN, &r->angle))
                return CLI_EXIT_USAGE;
            break;
        case 'd':
            if (cli_double("--duration", optarg, 0, 1e6, CLI_LO_OPEN,
                           &r->duration))
                return CLI_EXIT_USAGE;
            break;
        case 'f':
            if (strcmp(optarg, "svg") == 0)
                r->fig_ext = ".svg";
            else if (strcmp(optarg, "png") == 0)
                r->fig_ext = ".png";
            else
                return cli_error("report: --figures: unknown format '%s' "
                                 "(expected svg|png)",
                                 optarg);
            break;
        case 'h':
            usage();
            return -1;
        default:
            return CLI_EXIT_USAGE;
        }
    }
    if (optind < argc)
        r->system_path = argv[optind++];
    if (optind < argc)
        return cli_error("report: unexpected argument '%s' (one SYSTEM file "
                         "at most)",
                         argv[optind]);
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
    r->dir = d;
    if (strcmp(d, "/") == 0 || strcmp(d, ".") == 0 || strcmp(d, "..") == 0)
        return cli_error("report: -o '%s': give a directory of its own", dir);
    return 0;
}

int cmd_report(int argc, char **argv)
{
    report *r = calloc(1, sizeof *r);
    if (!r)
        return cli_error("report: out of memory");
    r->modes = 4;
    r->fig_ext = ".svg";
    r->angle = 0.5;
    r->duration = NAN;
    slew_analysis_defaults(&r->set);
    r->set.default_samples = REPORT_STEP_SAMPLES;
    int rc = parse_args(r, argc, argv);
    if (rc != 0) {
        report_free(r);
        return rc < 0 ? CLI_EXIT_OK : rc;
    }
    if (cli_load_system(r->system_path, &r->sys) != 0) {
        report_free(r);
        return CLI_EXIT_USAGE;
    }
    slew_status st = slew_system_derive(&r->sys, &r->der);
    if (st != SLEW_OK) {
        report_free(r);
        return cli_fail(st, "report: derived quantities");
    }
    char msg[1024];
    r->outdir = slew_outdir_open(r->dir, msg, sizeof msg);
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
    cli_progress("report", 0.3);
    gather_compare(r);
    cli_progress("report", 0.6);
    gather_step(r);
    cli_progress("report", 0.7);
    report_figures(r);
    for (int k = 0; k < NFIG; k++)
        if (!r->fig[k].ok && r->nwarn++ == 0)
            snprintf(r->first_warn, sizeof r->first_warn, "%s figure: %s",
                     report_fig_name[k], r->fig[k].why);
    if (write_markdown(r, argv, argc) != 0) {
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
    if (r->nwarn == 1)
        fprintf(stderr, "slew: report: %s\n", r->first_warn);
    else if (r->nwarn > 1)
        fprintf(stderr,
                "slew: report: %zu parts failed (see %s/report.md); the "
                "first: %s\n",
                r->nwarn, r->dir, r->first_warn);
    printf("%s/report.md\n", r->dir);
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    report_free(r);
    return rc;
}
