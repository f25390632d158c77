/* slew info [SYSTEM]: the system and its derived quantities. */
#include <stdio.h>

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

/* The result cli_write hands to the writer. */
typedef struct {
    const char *path;
    slew_system sys;
    slew_derived d;
    slew_plausibility pl;
} info;

static slew_status write_info(FILE *fp, const void *r, slew_format fmt)
{
    const info *i = r;
    return slew_write_info(fp, i->path, &i->sys, &i->d, &i->pl, fmt);
}

int cmd_info(int argc, char **argv)
{
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    info i;
    cli_opt opts[] = {CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_OUT(&out),
                      {0}};
    int r = cli_parse_command(argc, argv, opts, help, &i.path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_load_system(i.path, &i.sys) != 0)
        return CLI_EXIT_USAGE;
    slew_status st = slew_system_derive(&i.sys, &i.d);
    if (st == SLEW_OK)
        st = slew_system_plausibility(&i.sys, &i.pl);
    if (st != SLEW_OK)
        return cli_fail(st, "%s: cannot derive the system's quantities",
                        argv[0]);
    slew_write_info_warnings(stderr, "slew: warning: ", &i.sys, &i.pl);
    return cli_write(out, write_info, &i, fmt, argv[0]);
}
