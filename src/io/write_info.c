/* Writers of `slew info`: a system's inputs and derived quantities
 * (slew_write_info) and the warning lines of its unit slips
 * (slew_write_info_warnings). */
#include <stdio.h>

#include "write_internal.h"

typedef struct {
    const char *key, *unit, *what;
    double value;
} row;

#define COUNT(a) (sizeof a / sizeof a[0])

/* The rows of the three groups, as every format lists them. */
typedef struct {
    row derived[11];
    row rig_derived[1]; /* the rig's extensions: in the tables when not 0 */
    row inputs[12];
    row rig_inputs[16];
} info_rows;

static void fill_rows(info_rows *r, const slew_system *s, const slew_derived *d,
                      const slew_plausibility *pl)
{
    *r = (info_rows){
        .derived =
            {{"k", "N m/rad", "servo stiffness", d->k},
             {"b_v", "N m s/rad", "hub damper", d->b_v},
             {"J", "kg m^2", "hub inertia (motor + added)", d->J},
             {"I_b", "kg m^2", "rigid-beam inertia", d->I_b},
             {"ratio", "-", "compliance ratio kL/EI", d->ratio},
             {"hub_inertia_nd", "-", "j = J/(rho L^3)", d->hub_inertia_nd},
             {"damping_nd", "-", "b = b_v L/(EI tau0)", d->damping_nd},
             {"tau0", "s", "time unit L^2 sqrt(rho/EI)", d->tau0},
             {"beam_mass", "kg", "beam mass rho L", pl->beam_mass},
             {"rotating_inertia", "kg m^2", "I_b + J about the axis",
              pl->rotating_inertia},
             {"f1_clamped", "Hz", "1st clamped-free frequency",
              pl->f1_clamped}},
        .rig_derived = {{"I_payload", "kg m^2", "payload about the hub",
                         d->I_payload}},
        .inputs = {{"length", "m", "beam length", s->length},
                   {"EI", "N m^2", "flexural rigidity", s->EI},
                   {"rho", "kg/m", "mass per length", s->rho},
                   {"Kt", "N m/A", "torque constant", s->Kt},
                   {"Kb", "V s/rad", "back-emf constant", s->Kb},
                   {"Ra", "ohm", "armature resistance", s->Ra},
                   {"Im", "kg m^2", "rotor inertia", s->Im},
                   {"cv", "N m s/rad", "bearing friction", s->cv},
                   {"gear_ratio", "-", "gear ratio N_g", s->gear_ratio},
                   {"hub_inertia", "kg m^2", "added hub inertia",
                    s->hub_inertia},
                   {"Kp", "V/rad", "position gain", s->Kp},
                   {"Kv", "V s/rad", "velocity gain", s->Kv}},
        .rig_inputs =
            {{"payload_mass", "kg", "tip payload mass", s->payload_mass},
             {"payload_inertia", "kg m^2", "payload inertia (own centre)",
              s->payload_inertia},
             {"payload_offset", "m", "payload centre beyond the tip",
              s->payload_offset},
             {"shaft_stiffness", "N m/rad", "shaft/clamp stiffness",
              s->shaft_stiffness},
             {"kelvin_voigt", "s", "structural damping time T",
              s->kelvin_voigt},
             {"modal_damping", "-", "modal damping (models only)",
              s->modal_damping},
             {"La", "H", "armature inductance", s->La},
             {"gauge_at", "m", "strain gauge station", s->gauge_at},
             {"thickness", "m", "beam thickness (strain)", s->thickness},
             /* Nonlinear elements: slew sim only (the rest is linear). */
             {"friction_static", "N m", "breakaway friction (sim)",
              s->friction_static},
             {"friction_coulomb", "N m", "Coulomb friction (sim)",
              s->friction_coulomb},
             {"vmax", "V", "amplifier voltage limit (sim)", s->vmax},
             {"imax", "A", "amplifier current limit (sim)", s->imax},
             {"backlash", "rad", "gear backlash half-width (sim)",
              s->backlash},
             {"sample_rate", "Hz", "controller sample rate (sim)",
              s->sample_rate},
             {"encoder_counts", "-", "encoder counts/rev (sim)",
              s->encoder_counts}},
    };
}

/* The unit slips: the JSON names (the field at fault) of the flags. */
static const struct {
    slew_implausible flag;
    const char *key;
} slips[] = {{SLEW_IMPLAUSIBLE_RHO, "rho"},
             {SLEW_IMPLAUSIBLE_EI, "EI"},
             {SLEW_IMPLAUSIBLE_LENGTH, "length"}};

/* Table or CSV rows; skip_zero: only the nonzero ones (the rig's). */
static void print_rows(FILE *fp, const row *r, size_t n, int csv,
                       int skip_zero)
{
    for (size_t i = 0; i < n; i++) {
        if (skip_zero && r[i].value == 0)
            continue;
        if (csv)
            fprintf(fp, "%s,%.17g,%s\n", r[i].key, r[i].value, r[i].unit);
        else
            fprintf(fp, "%-16s %-28s %14.6g  %s\n", r[i].key, r[i].what,
                    r[i].value, r[i].unit);
    }
}

/* Sets every row of r[0..n-1] in obj: 0, or nonzero on a failure. */
static int set_rows(json_t *obj, const row *r, size_t n)
{
    int bad = !obj;
    for (size_t i = 0; i < n && !bad; i++)
        bad = json_object_set_new(obj, r[i].key, slew_json_real_(r[i].value));
    return bad;
}

static slew_status write_json(FILE *fp, const info_rows *r, int paper_case,
                              unsigned flags)
{
    json_t *root = json_object(), *sys = json_object(), *warnings = NULL;
    int bad = !root || !sys || set_rows(root, r->derived, COUNT(r->derived)) ||
              json_object_set_new(root, "case", json_integer(paper_case));
    bad = bad || !(warnings = json_array()) ||
          json_object_set_new(root, "warnings", warnings);
    for (size_t i = 0; i < COUNT(slips) && !bad; i++)
        if (flags & slips[i].flag)
            bad = json_array_append_new(warnings, json_string(slips[i].key));
    bad = bad || set_rows(sys, r->inputs, COUNT(r->inputs)) ||
          set_rows(sys, r->rig_inputs, COUNT(r->rig_inputs)) ||
          set_rows(root, r->rig_derived, COUNT(r->rig_derived)) ||
          json_object_set(root, "system", sys);
    json_decref(sys);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_info(FILE *fp, const char *name,
                            const slew_system *sys, const slew_derived *d,
                            const slew_plausibility *pl, slew_format fmt)
{
    if (!fp || !sys || !d || !pl || d->paper_case < 1 || d->paper_case > 3)
        return SLEW_ERR_ARG;
    info_rows r;
    fill_rows(&r, sys, d, pl);
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, &r, d->paper_case, pl->flags);
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("quantity,value,unit\n", fp);
        print_rows(fp, r.inputs, COUNT(r.inputs), 1, 0);
        print_rows(fp, r.rig_inputs, COUNT(r.rig_inputs), 1, 1);
        print_rows(fp, r.derived, COUNT(r.derived), 1, 0);
        print_rows(fp, r.rig_derived, COUNT(r.rig_derived), 1, 1);
        fprintf(fp, "case,%d,-\n", d->paper_case);
        return slew_write_status_(fp);
    }
    fprintf(fp, "System: %s\n\n", name ? name : "(embedded default)");
    fprintf(fp, "%-16s %-28s %14s  %s\n", "parameter", "meaning", "value",
            "unit");
    print_rows(fp, r.inputs, COUNT(r.inputs), 0, 0);
    print_rows(fp, r.rig_inputs, COUNT(r.rig_inputs), 0, 1);
    if (slew_system_nonlinear(sys))
        fputs("(sim): nonlinear, in slew sim only; every other command "
              "analyses the linear part\n", fp);
    fprintf(fp, "\n%-16s %-28s %14s  %s\n", "derived", "meaning", "value",
            "unit");
    print_rows(fp, r.derived, COUNT(r.derived), 0, 0);
    print_rows(fp, r.rig_derived, COUNT(r.rig_derived), 0, 1);
    static const char *const region[] = {"", "kL/EI > 10", "1 <= kL/EI <= 10",
                                         "kL/EI < 1"};
    fprintf(fp, "%-16s %-28s %14d  (%s)\n", "case", "the paper's case",
            d->paper_case, region[d->paper_case]);
    return slew_write_status_(fp);
}

slew_status slew_write_info_warnings(FILE *fp, const char *prefix,
                                     const slew_system *sys,
                                     const slew_plausibility *pl)
{
    if (!fp || !sys || !pl)
        return SLEW_ERR_ARG;
    if (!prefix)
        prefix = "";
    if (pl->flags & SLEW_IMPLAUSIBLE_RHO)
        fprintf(fp,
                "%srho = %g kg/m makes the %g m beam weigh %.4g kg: a density "
                "in kg/m^3? rho is the mass per length (density x "
                "cross-section area)\n",
                prefix, sys->rho, sys->length, pl->beam_mass);
    if (pl->flags & SLEW_IMPLAUSIBLE_EI)
        fprintf(fp,
                "%sEI = %g N m^2 with rho = %g kg/m would need a strip %.2g m "
                "thin even of beryllium: E in GPa? E is in Pa (N/m^2), EI in "
                "N m^2\n",
                prefix, sys->EI, sys->rho, pl->thinnest_strip);
    if (pl->flags & SLEW_IMPLAUSIBLE_LENGTH)
        fprintf(fp, "%slength = %g m: in millimetres? the length is in "
                    "metres\n",
                prefix, sys->length);
    return slew_write_status_(fp);
}
