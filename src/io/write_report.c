/* The Markdown of slew report (slew_write_report, slew_io.h): the words
 * around the results of the analysis computes. Every number is one the
 * computes or the figures of merit of slew_analysis.h define; this file
 * only says them (with an em dash for one that is missing). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "outfile_internal.h"
#include "slew_io.h"
#include "write_internal.h"

static const slew_model_kind report_models[SLEW_REPORT_MODELS] =
    SLEW_REPORT_MODEL_KINDS;
static const slew_model_kind compare_kinds[] = SLEW_REPORT_COMPARE_KINDS;
static const char *const eig_file[SLEW_REPORT_NEIG] = SLEW_REPORT_EIGEN_FILES;
static const char *const fig_name[SLEW_REPORT_NFIG] = SLEW_REPORT_FIGURE_NAMES;

static void md(FILE *fp, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void md(FILE *fp, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(fp, fmt, ap);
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
/* compare's row of model kind at the report's mode count, or NULL. */
static const slew_compare_row *compare_row(const slew_report *r,
                                           slew_model_kind kind)
{
    for (size_t i = 0; r->res->compare && i < r->res->compare->nrows; i++)
        if (r->res->compare->rows[i].kind == kind &&
            r->res->compare->rows[i].modes == r->res->modes)
            return &r->res->compare->rows[i];
    return NULL;
}

static const char *model_name(int m) { return slew_model_name(report_models[m]); }

/* ------------------------------------------------------------------ */
/* The Markdown                                                         */
/* ------------------------------------------------------------------ */

static void unavailable(FILE *fp, const char *what, const slew_report_part *p)
{
    md(fp, "> **%s unavailable:** %s.\n\n", what, p->why);
}

static void figure(FILE *fp, const slew_report *r, int k, const char *alt)
{
    if (r->fig[k].ok)
        md(fp, "![%s](%s%s)\n\n", alt, fig_name[k], r->fig_ext);
    else
        md(fp, "> **Figure unavailable:** %s.\n\n", r->fig[k].why);
}

/* A pole in words: "1.093 Hz (ζ = 0.0018)", or for a real pole
 * "overdamped, time constant 0.31 s" (it does not oscillate: no Hz); or
 * (cells) as two table cells: f_n and ζ, or the time constant. */
static void pole_md(FILE *fp, const slew_pole *p, int cells)
{
    int prec = cells ? 6 : 4;
    if (p->im > 0)
        md(fp, cells ? " %s | %s |" : "%s Hz (ζ = %s)",
           num((char[NUMBUF]){0}, NUMBUF, SLEW_HZ(p->wn), prec),
           num((char[NUMBUF]){0}, NUMBUF, p->zeta, prec));
    else if (p->re < 0)
        md(fp, cells ? " overdamped, τ = %s s | 1 |"
                     : "overdamped, time constant %s s",
           N4(-1 / p->re));
    else
        md(fp, cells ? " real, %s rad/s | — |" : "a real pole at %s rad/s",
           N4(p->re));
}

static const char *system_label(const slew_report *r)
{
    return r->system_path ? r->system_path : "the built-in default system";
}

/* The first modes' frequencies [Hz] of eigenvalue set e, NAN if missing. */
static double eig_hz(const slew_report *r, int e, size_t i)
{
    const slew_eigen_table *t = r->res->eig[e];
    return t && i < t->n && t->si ? t->si[i].freq : NAN;
}

static int spring_set(const slew_report *r)
{
    return r->res->eig[SLEW_REPORT_EIG_SPRING_J] ? SLEW_REPORT_EIG_SPRING_J : SLEW_REPORT_EIG_SPRING;
}

static void write_case_words(FILE *fp, const slew_report *r)
{
    double kappa = r->res->der.ratio;
    int pc = r->res->der.paper_case;
    md(fp, "The compliance ratio of this system is **kL/EI = %s**: the servo "
       "stiffness k compared with the beam's own bending stiffness EI/L. "
       "The paper's rough guide puts it in **case %d**.\n\n",
       N4(kappa), pc);
    switch (pc) {
    case 1:
        md(fp, "*In plain words:* the servo is about %s times stiffer than the "
              "beam. When the beam vibrates, the hub hardly turns, so the root "
              "behaves almost like a clamp, and the classical clamped-free "
              "(cantilever) modes should describe the vibration well. The "
              "paper recommends its Eq. 19 with clamped-free modes (model "
              "`case1`).\n\n",
           N4(kappa));
        break;
    case 2:
        md(fp, "*In plain words:* the servo and the beam are comparably stiff. "
              "When the beam vibrates it turns the hub noticeably against the "
              "servo, so the root is neither clamped nor free to rotate. "
              "Clamped-free (cantilever) modes have zero slope at the hub, so "
              "they cannot bend the root against the servo spring; the paper "
              "therefore recommends `case2`: modes of a beam pinned on a "
              "rotational spring of stiffness k (spring-free modes), coupled "
              "to the servo through their slope at the hub.\n\n");
        break;
    case 3:
        md(fp, "*In plain words:* the servo is soft compared with the beam. The "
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
    double fc = eig_hz(r, SLEW_REPORT_EIG_CLAMPED, 0), fs = eig_hz(r, spring_set(r), 0);
    double fpin = eig_hz(r, SLEW_REPORT_EIG_PINNED, 1);
    if (isfinite(fc) && isfinite(fs)) {
        md(fp, "In numbers: a bare cantilever analysis (clamped root) puts this "
           "beam's first vibration at %s Hz; held by this servo its first "
           "mode is at %s Hz",
           N4(fc), N4(fs));
        if (isfinite(fpin))
            md(fp, ", and a freely pinned beam would have its first bending mode "
               "at %s Hz",
               N4(fpin));
        md(fp, " (Section 3). How far each model is from the exact solution for "
           "this system is measured in Sections 4 and 7.\n\n");
    }
    md(fp, "The boundaries 1 and 10 are the paper's rule of thumb, not sharp "
       "limits.\n\n");
    md(fp, "The motor's rotor, seen through the gear, adds a hub inertia j = "
       "J/(ρL³) = %s (the rigid beam itself is 1/3 in these units). "
       "Back-emf and friction act as a rotary damper b = %s "
       "(nondimensional). The paper keeps both in the hub's equation of "
       "motion but neglects them when it computes the mode shapes; the exact "
       "solution keeps them in the boundary condition, and the `servo` "
       "model's modes include the hub inertia.\n\n",
       N4(r->res->der.hub_inertia_nd), N4(r->res->der.damping_nd));
}

/* The comment block at the top of a system file says where its numbers
 * come from (the examples have one): quoted, it tells the reader what the
 * hardware is. */
static void write_file_comment(FILE *fp, const slew_report *r)
{
    if (!r->system_path)
        return;
    FILE *in = fopen(r->system_path, "r");
    if (!in)
        return;
    char *line = NULL;
    size_t len = 0;
    int n = 0;
    while (n < 30 && getline(&line, &len, in) > 0) {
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
            md(fp, "From the system file:\n\n");
        md(fp, "> %.300s\n", t);
    }
    if (n)
        md(fp, "\n");
    free(line);
    fclose(in);
}

static void write_system(FILE *fp, const slew_report *r)
{
    const slew_system *s = &r->res->sys;
    const slew_derived *d = &r->res->der;
    md(fp, "## 1. The system\n\n");
    write_file_comment(fp, r);
    md(fp, "| part | quantity | value | unit |\n|---|---|---:|---|\n");
    /* The inputs, in the order of the system file. */
    const struct {
        const char *part, *quantity, *unit;
        double value;
    } in[] = {
        {"beam", "length L", "m", s->length},
        {"beam", "flexural rigidity EI", "N m²", s->EI},
        {"beam", "mass per length ρ", "kg/m", s->rho},
        {"motor", "torque constant K_t", "N m/A", s->Kt},
        {"motor", "back-emf constant K_b", "V s/rad", s->Kb},
        {"motor", "armature resistance R_a", "Ω", s->Ra},
        {"motor", "rotor inertia I_m", "kg m²", s->Im},
        {"motor", "bearing friction c_v", "N m s/rad", s->cv},
        {"gear", "ratio N_g", "—", s->gear_ratio},
        {"hub", "added inertia", "kg m²", s->hub_inertia},
        {"servo", "position gain K_p", "V/rad", s->Kp},
        {"servo", "velocity gain K_v", "V s/rad", s->Kv},
    };
    for (size_t i = 0; i < sizeof in / sizeof *in; i++)
        md(fp, "| %s | %s | %s | %s |\n", in[i].part, in[i].quantity,
           N6(in[i].value), in[i].unit);
    /* The rig's extensions, where the file has them. */
    const struct {
        const char *part, *quantity, *unit;
        double value;
    } rig[] = {
        {"beam", "Kelvin-Voigt time T (EI (1 + T d/dt))", "s", s->kelvin_voigt},
        {"beam", "modal damping ratio (truncated models only)", "—",
         s->modal_damping},
        {"motor", "armature inductance L_a", "H", s->La},
        {"payload", "mass m", "kg", s->payload_mass},
        {"payload", "inertia J_p about its centre", "kg m²", s->payload_inertia},
        {"payload", "centre beyond the tip c", "m", s->payload_offset},
        {"shaft", "stiffness k_s (gearbox to beam root)", "N m/rad",
         s->shaft_stiffness},
        {"sensor", "strain gauge at x_g", "m", s->gauge_at},
        {"sensor", "beam thickness h", "m", s->thickness},
    };
    for (size_t i = 0; i < sizeof rig / sizeof *rig; i++)
        if (rig[i].value != 0)
            md(fp, "| %s | %s | %s | %s |\n", rig[i].part, rig[i].quantity,
               N6(rig[i].value), rig[i].unit);
    md(fp, "\n");
    md(fp, "### Derived quantities\n\n");
    md(fp, "| symbol | value | unit | meaning |\n|---|---:|---|---|\n");
    md(fp, "| k | %s | N m/rad | servo stiffness N_g K_t K_p / R_a: the restoring "
       "torque per radian of hub error |\n", N6(d->k));
    md(fp, "| b_v | %s | N m s/rad | hub damper (c_v + K_b K_t/R_a) N_g² + N_g "
       "K_t K_v/R_a: back-emf, friction and velocity feedback |\n",
       N6(d->b_v));
    md(fp, "| J | %s | kg m² | hub inertia I_m N_g² + added hub inertia |\n",
       N6(d->J));
    md(fp, "| I_b | %s | kg m² | inertia of the rigid beam about the axis, "
       "ρL³/3 |\n", N6(d->I_b));
    if (d->I_payload > 0)
        md(fp, "| I_payload | %s | kg m² | the payload about the axis, "
           "m (L + c)² + J_p (on the rigid coordinate with I_b) |\n",
           N6(d->I_payload));
    md(fp, "| kL/EI | %s | — | compliance ratio: servo stiffness over beam "
       "stiffness EI/L |\n", N6(d->ratio));
    md(fp, "| j | %s | — | hub inertia J/(ρL³) |\n", N6(d->hub_inertia_nd));
    md(fp, "| b | %s | — | hub damper b_v L/(EI τ0) |\n", N6(d->damping_nd));
    md(fp, "| τ0 | %s | s | time unit L² √(ρ/EI): a mode with eigenvalue β "
       "vibrates at β²/τ0 rad/s |\n", N6(d->tau0));
    md(fp, "| case | %d | — | the paper's case for this kL/EI |\n\n",
       d->paper_case);
    md(fp, "## 2. Compliance ratio and the paper's case\n\n");
    write_case_words(fp, r);
}

static void write_eigen(FILE *fp, const slew_report *r)
{
    md(fp, "## 3. Beam eigenvalues and mode shapes\n\n");
    md(fp, "The vibration of the beam is built from its *modes*: shapes φ_i that "
       "vibrate on their own at one frequency each. Which shapes and "
       "frequencies the beam has depends on what holds its root. β_i = a_i L "
       "is the nondimensional eigenvalue, the mode's frequency is β_i²/τ0 "
       "rad/s. The table puts the two textbook assumptions beside the beam "
       "held by this servo (pinned on a rotational spring k); each "
       "spring-free value lies between the pinned-free and clamped-free ones "
       "(the paper's Table 2). Data: eigen-*.json.\n\n");
    if (r->res->der.tip_mass_nd > 0 || r->res->der.tip_inertia_nd > 0)
        md(fp, "Every column carries this rig's tip payload (m/(ρL) = %s, "
           "J_p/(ρL³) = %s, c/L = %s): it lowers every frequency, and the "
           "modes are normalized with it (docs/physics.md §16).\n\n",
           N4(r->res->der.tip_mass_nd), N4(r->res->der.tip_inertia_nd),
           N4(r->res->der.tip_offset_nd));
    int hub = r->res->eig[SLEW_REPORT_EIG_SPRING_J] != NULL || r->res->der.hub_inertia_nd > 0;
    int sp = spring_set(r);
    md(fp, "| mode | pinned-free β (f) | spring-free β (f) |%s clamped-free β "
       "(f) | hub slope Γ = φ'(0) | tip φ(1) |\n|---:|---:|---:|%s---:|---:|"
       "---:|\n",
       hub ? " spring + hub inertia β (f) |" : "", hub ? "---:|" : "");
    size_t n = r->res->modes > SLEW_REPORT_EIGEN_ROWS ? r->res->modes : SLEW_REPORT_EIGEN_ROWS;
    for (size_t i = 0; i < n; i++) {
        md(fp, "| %zu |", i + 1);
        for (int e = 0; e < SLEW_REPORT_NEIG; e++) {
            if (e == SLEW_REPORT_EIG_SPRING_J && !hub)
                continue;
            const slew_eigen_table *t = r->res->eig[e];
            if (!t || i >= t->n)
                md(fp, " — |");
            else if (t->modes[i].beta == 0)
                md(fp, " 0 (rigid rotation) |");
            else
                md(fp, " %s (%s Hz) |", N6(t->modes[i].beta), N4(eig_hz(r, e, i)));
        }
        const slew_eigen_table *t = r->res->eig[sp];
        md(fp, " %s | %s |\n", N4(t && i < t->n ? t->modes[i].slope0 : NAN),
           N4(t && i < t->n ? t->modes[i].tip : NAN));
    }
    md(fp, "\nΓ and φ(1) are those of the %s modes, mass-normalized "
       "(nondimensional). A large hub slope Γ_i means the mode bends the "
       "root against the servo, so the servo both feels and excites it.\n\n",
       sp == SLEW_REPORT_EIG_SPRING_J ? "spring + hub inertia" : "spring-free");
    for (int e = 0; e < SLEW_REPORT_NEIG; e++)
        if (!r->res->eig[e] && (e != SLEW_REPORT_EIG_SPRING_J || hub))
            unavailable(fp, eig_file[e], &r->res->eig_part[e]);
    md(fp, "### Mode shapes\n\n");
    if (!r->res->shapes) {
        unavailable(fp, "Mode shapes", &r->res->shapes_part);
        return;
    }
    figure(fp, r, SLEW_REPORT_FIG_MODES, "Mode shapes");
    md(fp, "*The first mode shapes of the beam on the servo spring, "
       "mass-normalized, drawn with a positive tip. A clamped root would "
       "force zero slope at ξ = 0; here every mode leaves the hub at a slope "
       "Γ_i ≠ 0: the vibration turns the hub, and the servo feels it (the "
       "paper's modal participation factor). Data: "
       "[modes.json](modes.json).*\n\n");
}

static void write_poles(FILE *fp, const slew_report *r)
{
    md(fp, "## 4. Closed-loop poles\n\n");
    md(fp, "A *pole* is one way the controlled system moves freely: an "
       "oscillating pole vibrates at the natural frequency f_n and decays "
       "with damping ratio ζ (fraction of critical damping); a real pole is "
       "*overdamped*: it does not oscillate but creeps back with a time "
       "constant τ. Every model uses %zu mode%s; the exact poles come from "
       "the distributed beam with the servo boundary condition, without "
       "truncation.\n\n",
       r->res->modes, PL(r->res->modes));
    if (!r->res->exact) {
        unavailable(fp, "Exact poles", &r->res->exact_part);
        return;
    }
    md(fp, "| # | exact f_n [Hz] | exact ζ |");
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (r->res->poles[m])
            md(fp, " %s f_n [Hz] | %s ζ |", model_name(m), model_name(m));
    md(fp, "\n|---:|---:|---:|");
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (r->res->poles[m])
            md(fp, "---:|---:|");
    md(fp, "\n");
    /* Each exact pole with each model's pole nearest to it
     * (slew_pole_nearest, the pairing of the comparison); a model pole
     * already shown beside a lower exact pole is not repeated. */
    size_t nearest[SLEW_REPORT_MODELS][SLEW_REPORT_MAX_MODES + 2];
    for (size_t i = 0; i < r->res->exact->n; i++) {
        md(fp, "| %zu |", i + 1);
        pole_md(fp, &r->res->exact->p[i], 1);
        for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
            const slew_poles *p = r->res->poles[m];
            if (!p)
                continue;
            size_t k = slew_pole_nearest(p->p, p->n, &r->res->exact->p[i],
                                         r->res->der.tau0, NULL);
            nearest[m][i] = k;
            int shown = 0;
            for (size_t e = 0; e < i; e++)
                shown |= nearest[m][e] == k;
            if (shown)
                md(fp, " — | — |");
            else
                pole_md(fp, &p->p[k], 1);
        }
        md(fp, "\n");
    }
    md(fp, "\nBeside each exact pole is each model's pole nearest to it in the "
       "complex plane (the pairing the comparison of Section 7 uses); — "
       "means that pole is already shown beside a lower exact pole (a model "
       "with %zu modes has fewer poles than the %zu exact ones listed).",
       r->res->modes, r->res->exact->n);
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        const slew_poles *p = r->res->poles[m];
        if (!p)
            continue;
        int extra = 0;
        for (size_t k = 0; k < p->n; k++) {
            int taken = 0;
            for (size_t i = 0; i < r->res->exact->n; i++)
                taken |= nearest[m][i] == k;
            if (taken)
                continue;
            md(fp, "%s", extra ? ", " : "");
            if (!extra)
                md(fp, " Poles of `%s` no exact pole is nearest to: ",
                   model_name(m));
            pole_md(fp, &p->p[k], 0);
            extra = 1;
        }
        if (extra)
            md(fp, ".");
    }
    md(fp, " Data: poles-*.json.\n\n");
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (!r->res->poles[m])
            unavailable(fp, model_name(m), &r->res->poles_part[m]);
    figure(fp, r, SLEW_REPORT_FIG_POLES, "Pole map");
    md(fp, "*Natural frequency and damping of every pole. A model is right "
       "where its marker sits on the exact circle; overdamped (real) poles "
       "sit at ζ = 1.");
    if (r->pole_floor > 0)
        md(fp, " Poles with ζ below %s (undamped or unstable ones included) are "
           "drawn on the bottom line.",
           N4(r->pole_floor));
    md(fp, "*\n\n");
}

static void write_bode(FILE *fp, const slew_report *r)
{
    static const char *const outs[2] = {"hub", "tip"};
    md(fp, "## 5. Frequency responses\n\n");
    md(fp, "How the system answers a sinusoidal command θ_ref of each frequency: "
       "gain in dB (0 dB: the output swings as much as the command) and "
       "phase. Peaks are resonances (the poles above); a model that "
       "misplaces them will mispredict vibration at those frequencies.\n\n");
    for (int k = 0; k < 2; k++) {
        md(fp, "### %s\n\n", k == 0 ? "Hub angle per commanded angle (what the "
                                  "sensor sees)"
                                : "Tip position angle per commanded angle "
                                  "(what the tip does)");
        const slew_freqresp *b = r->res->bode[k];
        if (!b) {
            unavailable(fp, "Frequency response", &r->res->bode_part[k]);
            continue;
        }
        figure(fp, r, k == 0 ? SLEW_REPORT_FIG_BODE_HUB : SLEW_REPORT_FIG_BODE_TIP, outs[k]);
        slew_freqresp_extreme x;
        if (slew_freqresp_max(b, 0, &x) == SLEW_OK) {
            if (x.interior)
                md(fp, "*The exact response peaks at %s Hz with %s dB.* ",
                   N4(SLEW_HZ(x.w)), N4(x.mag_db));
            else
                md(fp, "*The exact response has no resonance peak in the band: "
                   "it is largest, %s dB, at the %s frequency shown (%s "
                   "Hz).* ",
                   N4(x.mag_db), x.index == 0 ? "lowest" : "highest",
                   N4(SLEW_HZ(x.w)));
        }
        md(fp, "*Exact solution and every model, %zu mode%s. Data: "
           "[bode-%s.json](bode-%s.json) (frequencies in rad/s).*\n\n",
           r->res->modes, PL(r->res->modes), outs[k], outs[k]);
    }
    /* The static errors are the comparison's (at w -> 0). */
    if (!r->res->compare)
        return;
    md(fp, "Static error (ω → 0, where hub and tip follow the command), "
       "|H_model − H_exact| of the hub / tip angle:");
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        const slew_compare_row *row = compare_row(r, report_models[m]);
        if (!row || row->status != SLEW_OK)
            continue;
        md(fp, "%s `%s` %s / %s", m ? "," : "", model_name(m),
           N4(row->hub_dc_error), N4(row->tip_dc_error));
    }
    md(fp, ".");
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        const slew_compare_row *row = compare_row(r, report_models[m]);
        if (row && row->status == SLEW_OK &&
            (row->hub_dc_error > r->res->set.verdict_tol ||
             row->tip_dc_error > r->res->set.verdict_tol))
            md(fp, " **`%s` misses the static response by more than %s%%**: its "
               "truncated modes do not add up to the beam's steady "
               "deflection, so it settles at the wrong angle.",
               model_name(m), N4(100 * r->res->set.verdict_tol));
    }
    md(fp, "\n\n");
}

/* The measured response beside the exact one, and the fit of the keys the
 * user named (slew fit's numbers). */
static void write_measured(FILE *fp, const slew_report *r)
{
    if (!r->res->measured_n)
        return;
    md(fp, "### Measured response\n\n");
    md(fp, "*%s: %zu frequencies of the %s per commanded angle, drawn as "
       "points on its figure above.*", r->measured_path, r->res->measured_n,
       slew_output_name(r->res->measured_out));
    if (!r->res->fit_asked) {
        md(fp, "\n\n");
        return;
    }
    if (!r->res->fit) {
        md(fp, "\n\n");
        unavailable(fp, "The fit", &r->res->fit_part);
        return;
    }
    const slew_fit *f = r->res->fit;
    md(fp, " The exact model at the nominal values misses it by %s rms "
       "(complex error relative to the measured magnitude); fitting %zu "
       "key%s (`slew fit`, docs/physics.md §22) %s it to %s rms%s.\n\n",
       N4(f->start_rms), f->nfree, PL(f->nfree),
       f->converged ? "brings" : "did not converge; it got", N4(f->residual_rms),
       f->global_step ? " after a coarse global step" : "");
    md(fp, "| key | nominal | fitted | standard error |\n| --- | ---: | ---: | "
       "---: |\n");
    for (size_t j = 0; j < f->nfree; j++) {
        const slew_fit_param *q = &f->params[j];
        md(fp, "| `%s` | %s | %s | %s |\n", q->name, N4(q->start),
           N4(q->value), q->have_stderr ? N4(q->stderr_) : "unidentifiable");
    }
    if (f->nunidentifiable)
        md(fp, "\n**%zu combination%s of these keys %s not fixed by the "
           "measurement** (their values are arbitrary along it: fix one of "
           "its keys; `slew fit` prints the combination).\n",
           f->nunidentifiable, PL(f->nunidentifiable),
           f->nunidentifiable == 1 ? "is" : "are");
    md(fp, "\n");
}

/* Why the maneuver shows a model. */
static const char *shown_words(slew_report_shown why, int static_ok)
{
    switch (why) {
    case SLEW_REPORT_SHOWN_BEST:
        return static_ok ? "the model the comparison in Section 7 rates "
                           "closest to the exact solution among those whose "
                           "static gains are right"
                         : "the model the comparison in Section 7 rates "
                           "closest to the exact solution";
    case SLEW_REPORT_SHOWN_TEXTBOOK:
        return "the clamped-free textbook model, shown for what that "
               "assumption costs";
    case SLEW_REPORT_SHOWN_PAPER: return "the paper's model for this kL/EI";
    }
    return "?";
}

static void write_step(FILE *fp, const slew_report *r)
{
    md(fp, "## 6. A slew maneuver\n\n");
    const slew_time_response *t = r->res->step;
    if (!t) {
        unavailable(fp, "Maneuver", &r->res->step_part);
        return;
    }
    const slew_time_window *w = &t->window;
    md(fp, "The hub is commanded through a cycloidal rest-to-rest profile: "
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
       N4(r->res->set.maneuver_periods), N4(SLEW_HZ(w->w_slow)), N4(w->tend),
       N4(r->res->set.tail_periods), N4(100 * r->res->set.settle_tol),
       N4(r->res->set.settle_max_periods),
       N4(w->dt), N4(t->series[0].info.hold_error));
    for (size_t s = 0; s < t->nseries; s++)
        if (t->series[s].info.nyquist_ratio > 1)
            md(fp, " The step is coarser than half a period of `%s`'s fastest "
               "mode, which the samples alias (they are still exact "
               "values).",
               t->series[s].name);
    md(fp, "\n\n");
    figure(fp, r, SLEW_REPORT_FIG_MANEUVER, "Slew maneuver");
    md(fp, "*Hub angle, tip deflection (relative to the rotating hub line) and "
       "armature voltage. Data: [step.json](step.json) (SI units).*\n\n");
    md(fp, "| model | peak tip deflection [mm] | largest tip deflection after T "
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
        md(fp, "| %s | %s | %s | %s | %s | %s |\n", t->series[s].name,
           N4(1000 * all.max_abs), N4(1000 * after.max_abs),
           after.sign_changes >= 2 ? "residual vibration"
                                   : "quasi-static lag deflection",
           N4(volt.max_abs), N4(t->series[s].metrics.final_hub));
    }
    md(fp, "\nThe models are linear: every number scales with the slew angle, "
       "and nothing here saturates. Compare the peak voltage with what the "
       "amplifier can deliver before trusting a faster maneuver.");
    for (size_t s = 0; s < t->nseries; s++)
        md(fp, " `%s` is %s.", t->series[s].name,
           shown_words(r->res->step_shown[s], r->res->best_static_ok));
    md(fp, "\n\n");
}

/* "from A to B" runs of the kL/EI grid where model k is within tol. */
static void write_map_ranges(FILE *fp, const slew_map *m, size_t k)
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
        md(fp, "%s", any ? ", " : "");
        if (i == 0 && j == m->np - 1)
            md(fp, "everywhere on the grid");
        else if (i == 0)
            md(fp, "up to %s", N4(m->ratio[j]));
        else if (j == m->np - 1)
            md(fp, "from %s up", N4(m->ratio[i]));
        else if (i == j)
            md(fp, "at %s", N4(m->ratio[i]));
        else
            md(fp, "%s to %s", N4(m->ratio[i]), N4(m->ratio[j]));
        any = 1;
        i = j + 1;
    }
    if (!any)
        md(fp, "nowhere on the grid");
}

static void write_compare(FILE *fp, const slew_report *r)
{
    char tol[NUMBUF];
    num(tol, sizeof tol, 100 * r->res->set.verdict_tol, 4);
    md(fp, "## 7. Which model to trust\n\n");
    md(fp, "Each model's closed-loop poles against the exact ones (relative "
       "error |p − p_exact| / |p_exact| of the model pole nearest to each "
       "exact pole), the worst relative error of its hub and tip frequency "
       "responses over the band it should resolve (relative to the exact "
       "response's peak), and its static hub error |H_model − H_exact| at "
       "ω → 0, which a peak-relative error cannot show. `open-*` are the "
       "open-loop models, compared on poles only with the exact open loop "
       "(kL/EI = 0). Data: [compare.json](compare.json).\n\n");
    const slew_compare *c = r->res->compare;
    if (!c) {
        unavailable(fp, "Comparison", &r->res->compare_part);
    } else {
        md(fp, "| model | modes | pole 1 error | pole 2 error | worst pole error "
           "| hub response error | tip response error | static hub error | "
           "verdict |\n|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
        for (size_t i = 0; i < c->nrows; i++) {
            const slew_compare_row *row = &c->rows[i];
            if (row->modes != r->res->modes)
                continue;
            slew_verdict v;
            slew_compare_verdict(row, &r->res->set, &v);
            char words[300];
            slew_verdict_text(row, &r->res->set, words, sizeof words);
            int ok = row->status == SLEW_OK;
            md(fp, "| %s | %zu | %s | %s | %s | %s | %s | %s | %s |\n",
               slew_model_name(row->kind), row->modes,
               N4(ok && row->npoles > 0 ? row->pole_rel_errors[0] : NAN),
               N4(ok && row->npoles > 1 ? row->pole_rel_errors[1] : NAN),
               N4(ok ? v.worst : NAN), N4(row->hub_error), N4(row->tip_error),
               N4(row->hub_dc_error), words);
        }
        int static_ok = r->res->best_static_ok, best = r->res->best;
        if (best >= 0)
            md(fp, "\nClosest to the exact solution with %zu mode%s (worst of its "
               "hub and tip response errors%s): **`%s`**.",
               r->res->modes, PL(r->res->modes),
               static_ok ? ", among the models whose static errors are "
                           "within the verdict threshold"
                         : "",
               model_name(best));
        md(fp, "\n\nWorst relative error of the first two poles, by number of "
           "modes:\n\n| model |");
        for (size_t n = 1; n <= r->res->modes; n++)
            md(fp, " N = %zu |", n);
        md(fp, "\n|---|");
        for (size_t n = 1; n <= r->res->modes; n++)
            md(fp, "---:|");
        md(fp, "\n");
        for (size_t k = 0; k < sizeof compare_kinds / sizeof *compare_kinds;
             k++) {
            md(fp, "| %s |", slew_model_name(compare_kinds[k]));
            for (size_t n = 1; n <= r->res->modes; n++) {
                double e = NAN;
                for (size_t i = 0; i < c->nrows; i++)
                    if (c->rows[i].kind == compare_kinds[k] &&
                        c->rows[i].modes == n &&
                        c->rows[i].status == SLEW_OK) {
                        slew_verdict v;
                        slew_compare_verdict(&c->rows[i], &r->res->set, &v);
                        e = v.first_two;
                    }
                md(fp, " %s |", N4(e));
            }
            md(fp, "\n");
        }
        md(fp, "\n");
        figure(fp, r, SLEW_REPORT_FIG_COMPARE, "Pole error against modes");
        md(fp, "*Worst relative error over the exact poles each model with N "
           "modes should resolve (below the dashed line: within %s%%); the "
           "open-loop models, dotted, against the exact open loop. It can "
           "grow with N although every given pole converges, because a "
           "truncated model's highest poles are its least accurate and each "
           "added mode brings a new one into the comparison.*\n\n",
           tol);
    }
    md(fp, "### Where each model holds, over kL/EI\n\n");
    const slew_map *m = r->res->map;
    if (!m) {
        unavailable(fp, "Accuracy map", &r->res->map_part);
        return;
    }
    md(fp, "The same system swept over the compliance ratio (by changing the "
       "position gain K_p, at this system's hub inertia j = %s and damping "
       "b = %s), each model with %zu mode%s: where the worst relative error "
       "of its first two poles stays below %s%%. This is the measured "
       "version of the paper's three cases; this system sits at kL/EI = "
       "%s.\n\n",
       N4(m->hub_inertia_nd), N4(m->damping_nd), m->modes, PL(m->modes),
       N4(100 * m->tol), N4(r->res->der.ratio));
    md(fp, "| model | within %s%% for kL/EI |\n|---|---|\n", N4(100 * m->tol));
    for (size_t k = 0; k < m->nk; k++) {
        md(fp, "| %s | ", slew_model_name(m->kinds[k]));
        write_map_ranges(fp, m, k);
        md(fp, " |\n");
    }
    md(fp, "\n(grid from %s to %s, %zu points)\n\n", N4(m->ratio[0]),
       N4(m->ratio[m->np - 1]), m->np);
    figure(fp, r, SLEW_REPORT_FIG_MAP, "Accuracy map over kL/EI");
    md(fp, "*Worst relative error of the first two poles against kL/EI, %zu "
       "mode%s; the dotted line is this system. Data: "
       "[compare-map.json](compare-map.json).*\n\n",
       m->modes, PL(m->modes));
}

static void write_design(FILE *fp, const slew_report *r)
{
    md(fp, "## 8. Design: the position gain\n\n");
    const slew_locus *l = r->res->locus;
    if (!l) {
        unavailable(fp, "Root locus", &r->res->locus_part);
        return;
    }
    const slew_locus_series *ex = &l->series[0];
    md(fp, "How the exact closed loop's poles move as the position gain K_p "
       "goes from %s to %s V/rad (this system: %s), with the `servo` model "
       "beside it; %zu values, added where a branch moves fast, each branch "
       "followed continuously (`slew locus`). The first flexible mode is "
       "damped best, ζ = %s, at **K_p = %s V/rad** (kL/EI = %s).",
       N4(l->values[0]), N4(l->values[l->nvalues - 1]), N4(r->res->sys.Kp),
       l->nvalues, N4(l->best_zeta), N4(l->best_value),
       N4(l->best_value / r->res->sys.Kp * r->res->der.ratio));
    if (l->unstable)
        md(fp, " The loop is **unstable** for K_p from %s to %s V/rad.",
           N4(l->unstable_from), N4(l->unstable_to));
    else
        md(fp, " It stays stable over the whole range.");
    md(fp, " Of the %zu exact branches, the first flexible one is branch %zu."
       "\n\n", ex->npoles, l->flex_branch + 1);
    figure(fp, r, SLEW_REPORT_FIG_LOCUS, "Root locus in K_p");
    md(fp, "*The s-plane: the exact poles (black) and the servo model's as "
       "K_p varies. Data: [locus.json](locus.json).*\n\n");
}

/* Only for a system with hub friction: does the hub stick (the rig
 * clamped-free) or slip (free hub) when the beam rings? */
static void write_friction(FILE *fp, const slew_report *r)
{
    const double ts = r->res->sys.friction_static;
    if (!(ts > 0))
        return;
    md(fp, "## 9. Hub friction\n\n");
    const slew_friction_map *m = r->res->friction;
    if (!m) {
        unavailable(fp, "Friction map", &r->res->friction_part);
        return;
    }
    md(fp, "This hub has static friction T_s = %s N m. Released from a tip "
       "deflection of %s m with the servo off (K_p = K_v = 0, `slew "
       "friction-map`, %zu modes), the beam rings at the clamped-free "
       "frequency, %s Hz, while the hub sticks, and at the free-hub one, "
       "%s Hz, while it slips. The root moment at release is %s N m: a "
       "static friction above it holds the hub for good.",
       N4(ts), N4(m->tip_deflection), m->modes, N4(m->f_clamped),
       N4(m->f_pinned), N4(m->root_moment));
    if (m->transition > 0)
        md(fp, " Over T_s from %s to %s N m (%zu torques) the hub never "
           "slipped from **%s N m** on.", N4(m->torque[0]),
           N4(m->torque[m->n - 1]), m->n, N4(m->transition));
    /* the verdict: the map's torque nearest T_s (log scale), its ringing
     * nearer the clamped-free or the free-hub frequency */
    size_t near = 0;
    for (size_t i = 1; i < m->n; i++)
        if (fabs(log(m->torque[i] / ts)) < fabs(log(m->torque[near] / ts)))
            near = i;
    const double f = m->freq_hz[near];
    if (fabs(f - m->f_clamped) <= fabs(f - m->f_pinned))
        md(fp, " At this system's T_s (the map's nearest torque, %s N m: "
           "stuck %s %% of the time, ringing at %s Hz) **the hub sticks**: "
           "with the servo not holding it the rig is a clamped-free beam "
           "(%s Hz).\n\n", N4(m->torque[near]), N4(100 * m->stuck[near]),
           N4(f), N4(m->f_clamped));
    else
        md(fp, " At this system's T_s (the map's nearest torque, %s N m: "
           "stuck %s %% of the time, ringing at %s Hz) **the hub slips**: "
           "the rig is a beam on a free hub (%s Hz), friction damping it "
           "while the hub slides.\n\n", N4(m->torque[near]),
           N4(100 * m->stuck[near]), N4(f), N4(m->f_pinned));
    md(fp, "| T_s [N m] | tip frequency [Hz] | hub stuck |\n|---:|---:|---:|\n");
    for (size_t i = 0; i < m->n; i++)
        md(fp, "| %s | %s | %s %% |\n", N4(m->torque[i]), N4(m->freq_hz[i]),
           N4(100 * m->stuck[i]));
    md(fp, "\n");
    figure(fp, r, SLEW_REPORT_FIG_FRICTION, "Tip vibration against hub "
           "friction");
    md(fp, "*The tip vibration's frequency against the static friction, the "
       "clamped-free and free-hub frequencies as lines and the root moment "
       "at release as a mark. Data: [friction-map.json](friction-map.json)."
       "*\n\n");
}

static void write_summary(FILE *fp, const slew_report *r)
{
    static const char *const case_words[] = {
        "stiff servo: the beam root acts nearly clamped",
        ("moderate: the root turns with the vibration, neither clamped nor "
         "pinned"),
        "soft servo: the beam swings almost rigidly on the servo"};
    int pc = r->res->der.paper_case;
    md(fp, "## Summary\n\n");
    md(fp, "- Compliance ratio **kL/EI = %s**: the paper's **case %d** (%s).\n",
       N4(r->res->der.ratio), pc, pc >= 1 && pc <= 3 ? case_words[pc - 1] : "?");
    if (r->res->exact) {
        md(fp, "- Lowest exact closed-loop poles: ");
        for (size_t i = 0; i < r->res->exact->n && i < 3; i++) {
            md(fp, "%s", i ? ", " : "");
            pole_md(fp, &r->res->exact->p[i], 0);
        }
        size_t unstable = 0;
        for (size_t i = 0; i < r->res->exact->n; i++)
            unstable += r->res->exact->p[i].re > 0;
        if (unstable)
            md(fp, ". **%zu of the %zu lowest exact poles are unstable (positive "
               "real part): this servo cannot hold the beam.**\n",
               unstable, r->res->exact->n);
        else
            md(fp, "; all %zu computed are stable.\n", r->res->exact->n);
    }
    int best = r->res->best;
    char words[300];
    if (best >= 0) {
        slew_verdict_text(compare_row(r, report_models[best]), &r->res->set, words,
                          sizeof words);
        md(fp, "- Most accurate model with %zu mode%s: **`%s`** — %s\n",
           r->res->modes, PL(r->res->modes), model_name(best), words);
        int paper = pc - 1;
        const slew_compare_row *row =
            paper > 0 && paper < 3 ? compare_row(r, report_models[paper])
                                   : NULL;
        if (row && paper != best) {
            slew_verdict_text(row, &r->res->set, words, sizeof words);
            md(fp, "- The paper's model for this kL/EI, `%s`: %s\n",
               model_name(paper), words);
        }
        row = compare_row(r, SLEW_MODEL_CASE1);
        if (row && best != 0) {
            slew_verdict_text(row, &r->res->set, words, sizeof words);
            md(fp, "- The clamped-free textbook model `case1`: %s\n", words);
        }
    }
    if (r->res->step) {
        slew_time_extent tip, volt;
        slew_time_after(r->res->step, 0, SLEW_OUT_TIP_DEFLECTION, -INFINITY, &tip);
        slew_time_after(r->res->step, 0, SLEW_OUT_VOLTAGE, -INFINITY, &volt);
        md(fp, "- A cycloidal slew of %s rad in %s s (`%s`): peak tip deflection "
           "%s mm, peak armature voltage %s V.\n",
           N4(r->res->step->profile.angle), N4(r->res->step->profile.duration),
           r->res->step->series[0].name, N4(1000 * tip.max_abs),
           N4(volt.max_abs));
    }
    if (r->nwarn)
        md(fp, "- **%zu part(s) of this report could not be computed**; the "
           "sections concerned say why.\n",
           r->nwarn);
    md(fp, "\n");
}

static void write_background(FILE *fp)
{
    md(fp,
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
static void md_word(FILE *fp, const char *w)
{
    int plain = *w != '\0';
    for (const char *c = w; *c; c++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                    "0123456789-_./,:=+",
                    *c))
            plain = 0;
    if (plain) {
        md(fp, "%s", w);
        return;
    }
    md(fp, "'");
    for (const char *c = w; *c; c++)
        md(fp, *c == '\'' ? "'\\''" : "%c", *c);
    md(fp, "'");
}

/* "slew CMD [SYSTEM] ARGS -o DIR/FILE" */
static void md_command(FILE *fp, const slew_report *r, const char *cmd, const char *args,
                       const char *file)
{
    md(fp, "slew %s ", cmd);
    if (r->system_path) {
        md_word(fp, r->system_path);
        md(fp, " ");
    }
    md(fp, "%s --format json -o ", args);
    char *out = slew_asprintf_("%s/%s", r->dir, file);
    md_word(fp, out ? out : file);
    free(out);
    md(fp, "\n");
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

static void write_files(FILE *fp, const slew_report *r)
{
    md(fp, "## Files and how to reproduce them\n\n");
    md(fp, "Every figure has its data beside it (JSON, SI units unless a name "
       "says otherwise), written by the writers of the `slew` commands "
       "below, which print the same bytes:\n\n```sh\n");
    char args[256], list[128] = "exact";
    for (int m = 0; m < SLEW_REPORT_MODELS; m++) {
        if (!r->res->poles[m])
            continue;
        snprintf(args, sizeof args, "--model %s --modes %zu", model_name(m),
                 r->res->modes);
        snprintf(list + strlen(list), sizeof list - strlen(list), ",%s",
                 model_name(m));
        char file[64];
        snprintf(file, sizeof file, "poles-%s.json", model_name(m));
        md_command(fp, r, "poles", args, file);
    }
    snprintf(args, sizeof args, "--model exact --modes %zu", r->res->modes + 2);
    md_command(fp, r, "poles", args, "poles-exact.json");
    snprintf(args, sizeof args, "--model %s --modes %zu --output hub", list,
             r->res->modes);
    md_command(fp, r, "bode", args, "bode-hub.json");
    snprintf(args, sizeof args, "--model %s --modes %zu --output tip", list,
             r->res->modes);
    md_command(fp, r, "bode", args, "bode-tip.json");
    snprintf(args, sizeof args, "--modes 1..%zu", r->res->modes);
    md_command(fp, r, "compare", args, "compare.json");
    snprintf(args, sizeof args, "--map --modes %zu", r->res->modes);
    md_command(fp, r, "compare", args, "compare-map.json");
    if (r->res->locus) {
        snprintf(args, sizeof args, "--param Kp --from %.17g --to %.17g "
                 "--points 60 --model exact,servo --modes %zu",
                 r->res->locus->values[0], r->res->locus->values[r->res->locus->nvalues - 1],
                 r->res->modes < 6 ? r->res->modes : (size_t)6);
        md_command(fp, r, "locus", args, "locus.json");
    }
    if (r->res->step) {
        const slew_time_response *t = r->res->step;
        int n = snprintf(args, sizeof args, "--model ");
        for (size_t s = 0; s < t->nseries; s++)
            n += snprintf(args + n, sizeof args - (size_t)n, "%s%s",
                          s ? "," : "", t->series[s].name);
        snprintf(args + n, sizeof args - (size_t)n,
                 " --modes %zu --profile cycloidal --angle %s --duration %s "
                 "--time %s --dt %s",
                 r->res->modes, EXACT(t->profile.angle),
                 EXACT(t->profile.duration), EXACT(t->window.tend),
                 EXACT(t->window.dt));
        md_command(fp, r, "step", args, "step.json");
    }
    md(fp, "```\n\neigen-*.json and modes.json are `slew eigen` and `slew modes` "
       "for the hub conditions of Section 3 (kL/EI = %s, j = %s), with the "
       "beam's SI values. The figures are drawn by `slew report` itself from "
       "these results.\n",
       EXACT(r->res->der.ratio), EXACT(r->res->der.hub_inertia_nd));
}

slew_status slew_write_report(FILE *fp, const slew_report *r)
{
    if (!fp || !r || !r->res)
        return SLEW_ERR_ARG;
    md(fp, "# Slewing flexible beam: model report\n\n");
    md(fp, "System: **%s**. %zu mode%s per truncated model. Made by slew %s "
       "with `slew",
       system_label(r), r->res->modes, PL(r->res->modes), SLEW_VERSION);
    for (int i = 0; i < r->argc; i++) {
        md(fp, " ");
        md_word(fp, r->argv[i]);
    }
    md(fp, "`.\n\n");
    write_summary(fp, r);
    write_background(fp);
    write_system(fp, r);
    write_eigen(fp, r);
    write_poles(fp, r);
    write_bode(fp, r);
    write_measured(fp, r);
    write_step(fp, r);
    write_compare(fp, r);
    write_design(fp, r);
    write_friction(fp, r);
    write_files(fp, r);
    return slew_write_status_(fp);
}
