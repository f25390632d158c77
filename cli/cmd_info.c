/* slew info [SYSTEM]: the system and its derived quantities. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "slew_analysis.h"

static const char *help =
    "usage: slew info [SYSTEM] [--format table|csv|json] [-o FILE]\n"
    "\n"
    "Derived quantities of a system (SI): servo stiffness k = N_g Kt Kp/Ra,\n"
    "hub damper b_v = (cv + Kb Kt/Ra) N_g^2 + N_g Kt Kv/Ra, hub inertia\n"
    "J = Im N_g^2 + hub inertia, rigid-beam inertia I_b = rho L^3/3, time\n"
    "unit tau0 = L^2 sqrt(rho/EI), compliance ratio kL/EI, j = J/(rho L^3),\n"
    "b = b_v L/(EI tau0), and the paper's case (1: kL/EI > 10, 2: 1..10,\n"
    "3: < 1). Also the beam's mass rho L, the inertia I_b + J about the\n"
    "axis and the beam's first clamped-free frequency beta_1^2/(2 pi tau0)\n"
    "in Hz (beta_1 = 1.8751). A warning on stderr (exit status still 0) for a\n"
    "value that looks like a unit slip: rho above 100 kg/m (a density in\n"
    "kg/m^3?), EI and rho that need a strip under 10 um even of beryllium\n"
    "(E in GPa?), a length above 100 m (millimetres?). SYSTEM is an INI\n"
    "file; without it the embedded default.\n"
    "\n" CLI_FORMAT_HELP
    "  -o, --output FILE         write to FILE instead of standard output\n"
    "  -h, --help                this text\n";

typedef struct {
    const char *key, *unit, *what;
    double value;
} row;

#define N_(a) (sizeof a / sizeof a[0])

/* Rows of a table or CSV (JSON has them all); the rig's extensions only
 * where present (skip_zero). */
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

/* The unit slips slew_system_plausibility flags: their JSON names (the
 * field at fault) and one warning line each. */
static const struct {
    slew_implausible flag;
    const char *key;
} slips[] = {{SLEW_IMPLAUSIBLE_RHO, "rho"},
             {SLEW_IMPLAUSIBLE_EI, "EI"},
             {SLEW_IMPLAUSIBLE_LENGTH, "length"}};
#define NSLIPS (sizeof slips / sizeof slips[0])

static void warn_implausible(const slew_system *sys,
                             const slew_plausibility *pl)
{
    if (pl->flags & SLEW_IMPLAUSIBLE_RHO)
        fprintf(stderr,
                "slew: warning: rho = %g kg/m makes the %g m beam weigh "
                "%.4g kg: a density in kg/m^3? rho is the mass per length "
                "(density x cross-section area)\n",
                sys->rho, sys->length, pl->beam_mass);
    if (pl->flags & SLEW_IMPLAUSIBLE_EI)
        fprintf(stderr,
                "slew: warning: EI = %g N m^2 with rho = %g kg/m would "
                "need a strip %.2g m thin even of beryllium: E in GPa? E "
                "is in Pa (N/m^2), EI in N m^2\n",
                sys->EI, sys->rho, pl->thinnest_strip);
    if (pl->flags & SLEW_IMPLAUSIBLE_LENGTH)
        fprintf(stderr,
                "slew: warning: length = %g m: in millimetres? the length "
                "is in metres\n",
                sys->length);
}

int cmd_info(int argc, char **argv)
{
    const char *out = NULL, *path = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
                      {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_options_end(argc, argv, &fmt, out, CLI_FMTS_TEXT, 0, &path) != 0)
        return CLI_EXIT_USAGE;
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_derived d;
    slew_plausibility pl;
    slew_status st = slew_system_derive(&sys, &d);
    if (st == SLEW_OK)
        st = slew_system_plausibility(&sys, &pl);
    if (st != SLEW_OK)
        return cli_fail(st, "%s: cannot derive the system's quantities",
                        argv[0]);
    warn_implausible(&sys, &pl);

    const row rows[] = {
        {"k", "N m/rad", "servo stiffness", d.k},
        {"b_v", "N m s/rad", "hub damper", d.b_v},
        {"J", "kg m^2", "hub inertia (motor + added)", d.J},
        {"I_b", "kg m^2", "rigid-beam inertia", d.I_b},
        {"ratio", "-", "compliance ratio kL/EI", d.ratio},
        {"hub_inertia_nd", "-", "j = J/(rho L^3)", d.hub_inertia_nd},
        {"damping_nd", "-", "b = b_v L/(EI tau0)", d.damping_nd},
        {"tau0", "s", "time unit L^2 sqrt(rho/EI)", d.tau0},
        {"beam_mass", "kg", "beam mass rho L", pl.beam_mass},
        {"rotating_inertia", "kg m^2", "I_b + J about the axis",
         pl.rotating_inertia},
        {"f1_clamped", "Hz", "1st clamped-free frequency", pl.f1_clamped},
    };
    const size_t nrows = N_(rows);
    const row rig_rows[] = {
        {"I_payload", "kg m^2", "payload about the hub", d.I_payload},
    };
    const row inputs[] = {
        {"length", "m", "beam length", sys.length},
        {"EI", "N m^2", "flexural rigidity", sys.EI},
        {"rho", "kg/m", "mass per length", sys.rho},
        {"Kt", "N m/A", "torque constant", sys.Kt},
        {"Kb", "V s/rad", "back-emf constant", sys.Kb},
        {"Ra", "ohm", "armature resistance", sys.Ra},
        {"Im", "kg m^2", "rotor inertia", sys.Im},
        {"cv", "N m s/rad", "bearing friction", sys.cv},
        {"gear_ratio", "-", "gear ratio N_g", sys.gear_ratio},
        {"hub_inertia", "kg m^2", "added hub inertia", sys.hub_inertia},
        {"Kp", "V/rad", "position gain", sys.Kp},
        {"Kv", "V s/rad", "velocity gain", sys.Kv},
    };
    const size_t ninputs = N_(inputs);
    /* The rig's extensions: always in JSON, in the tables when present. */
    const row rig_inputs[] = {
        {"payload_mass", "kg", "tip payload mass", sys.payload_mass},
        {"payload_inertia", "kg m^2", "payload inertia (own centre)",
         sys.payload_inertia},
        {"payload_offset", "m", "payload centre beyond the tip",
         sys.payload_offset},
        {"shaft_stiffness", "N m/rad", "shaft/clamp stiffness",
         sys.shaft_stiffness},
        {"kelvin_voigt", "s", "structural damping time T",
         sys.kelvin_voigt},
        {"modal_damping", "-", "modal damping (models only)",
         sys.modal_damping},
        {"La", "H", "armature inductance", sys.La},
        {"gauge_at", "m", "strain gauge station", sys.gauge_at},
        {"thickness", "m", "beam thickness (strain)", sys.thickness},
        /* Nonlinear elements: slew sim only (the rest is linear). */
        {"friction_static", "N m", "breakaway friction (sim)",
         sys.friction_static},
        {"friction_coulomb", "N m", "Coulomb friction (sim)",
         sys.friction_coulomb},
        {"vmax", "V", "amplifier voltage limit (sim)", sys.vmax},
        {"imax", "A", "amplifier current limit (sim)", sys.imax},
        {"backlash", "rad", "gear backlash half-width (sim)", sys.backlash},
        {"sample_rate", "Hz", "controller sample rate (sim)",
         sys.sample_rate},
        {"encoder_counts", "-", "encoder counts/rev (sim)",
         sys.encoder_counts},
    };

    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object(), *js = json_object();
        int bad = !root || !js;
        for (size_t i = 0; i < nrows && !bad; i++)
            bad = json_object_set_new(root, rows[i].key,
                                      cli_json_real(rows[i].value)) != 0;
        bad = bad || json_object_set_new(root, "case",
                                         json_integer(d.paper_case)) != 0;
        json_t *warnings = json_array();
        bad = bad || !warnings ||
              json_object_set_new(root, "warnings", warnings) != 0;
        for (size_t i = 0; i < NSLIPS && !bad; i++)
            if (pl.flags & slips[i].flag)
                bad = json_array_append_new(warnings,
                                            json_string(slips[i].key)) != 0;
        for (size_t i = 0; i < ninputs && !bad; i++)
            bad = json_object_set_new(js, inputs[i].key,
                                      cli_json_real(inputs[i].value)) != 0;
        for (size_t i = 0; i < N_(rig_inputs) && !bad; i++)
            bad = json_object_set_new(js, rig_inputs[i].key,
                                      cli_json_real(rig_inputs[i].value)) != 0;
        for (size_t i = 0; i < N_(rig_rows) && !bad; i++)
            bad = json_object_set_new(root, rig_rows[i].key,
                                      cli_json_real(rig_rows[i].value)) != 0;
        bad = bad || json_object_set(root, "system", js) != 0;
        int rc = cli_json_emit(root, bad, argv[0], out);
        json_decref(js);
        return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    }

    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    if (fmt == CLI_FMT_CSV) {
        fputs("quantity,value,unit\n", f.fp);
        print_rows(f.fp, inputs, ninputs, 1, 0);
        print_rows(f.fp, rig_inputs, N_(rig_inputs), 1, 1);
        print_rows(f.fp, rows, nrows, 1, 0);
        print_rows(f.fp, rig_rows, N_(rig_rows), 1, 1);
        fprintf(f.fp, "case,%d,-\n", d.paper_case);
    } else {
        fprintf(f.fp, "System: %s\n\n", path ? path : "(embedded default)");
        fprintf(f.fp, "%-16s %-28s %14s  %s\n", "parameter", "meaning",
                "value", "unit");
        print_rows(f.fp, inputs, ninputs, 0, 0);
        print_rows(f.fp, rig_inputs, N_(rig_inputs), 0, 1);
        if (slew_system_nonlinear(&sys))
            fputs("(sim): nonlinear, in slew sim only; every other command "
                  "analyses the linear part\n", f.fp);
        fprintf(f.fp, "\n%-16s %-28s %14s  %s\n", "derived", "meaning",
                "value", "unit");
        print_rows(f.fp, rows, nrows, 0, 0);
        print_rows(f.fp, rig_rows, N_(rig_rows), 0, 1);
        static const char *const region[] = {"", "kL/EI > 10",
                                              "1 <= kL/EI <= 10", "kL/EI < 1"};
        fprintf(f.fp, "%-16s %-28s %14d  (%s)\n", "case", "the paper's case",
                d.paper_case, region[d.paper_case]);
    }
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
