/* slew sim [SYSTEM]: the nonlinear time simulation (friction stick-slip,
 * amplifier limits, backlash, sampled control, stiffening). Parse, then
 * slew_analysis_nlsim and slew_write_time (the output of `slew step`). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "slew_nlsim.h"
#include "work_limits.h"

static const char *help =
    "usage: slew sim [SYSTEM] [--model NAME] [--modes N]\n"
    "                [--profile step|ramp|cycloidal|quintic|sine|release]\n"
    "                [--angle RAD] [--duration T] [--time T_END] [--dt DT]\n"
    "                [--tip-deflection M] [--stiffening] [--rtol TOL]\n"
    "                [--shaper zv|zvd|ei [--modes-to-cancel LIST]]\n"
    "                [--format table|csv|json] [--plot FILE] [-o FILE]\n"
    "\n"
    "Nonlinear time response: the model's plant with its servo opened, the\n"
    "system's hub friction ([friction] static, coulomb: stick-slip),\n"
    "amplifier limits ([amplifier] vmax, imax), gear backlash ([gear]\n"
    "backlash, with [shaft] stiffness) and digital controller ([controller]\n"
    "sample_rate, encoder_counts) acting between them, integrated with\n"
    "SUNDIALS CVODE (BDF, switches located by root finding). The output is\n"
    "that of 'slew step' (same columns, JSON and metrics, t_k = k dt); with\n"
    "no nonlinear element and no --stiffening it is step's response to the\n"
    "integrator's tolerance.\n"
    "\n"
    "  --model NAME    servo (default), case1, case2, case3, auto, or\n"
    "                  open-voltage (the free beam on its hub inertia: the\n"
    "                  basis for Kp = 0)\n"
    "  --modes N       basis modes 1..100 (default 5)\n"
    "  --profile P     step (default), ramp, cycloidal, quintic, sine (as in\n"
    "                  step), or release: start at rest in the static shape\n"
    "                  of a tip load with the hub held, tip deflection\n"
    "                  --tip-deflection M from the hub line, released at\n"
    "                  t = 0 with theta_ref = the hub angle (0)\n"
    "  --angle A       final angle [rad] (default 1)\n"
    "  --duration T    maneuver time [s] (default as step)\n"
    "  --time T_END    last sample time [s] (default as step)\n"
    "  --dt DT         output step [s] (default as step)\n"
    "  --tip-deflection M  initial tip deflection [m] (release only)\n"
    "  --stiffening    centripetal stiffening Omega^2 G q, Omega the root\n"
    "                  angle's rate\n"
    "  --shaper S      shape the profile as 'slew step --shaper' does (the\n"
    "                  shaper designed on the exact poles of the linear loop)\n"
    "  --modes-to-cancel LIST  the shaper's modes (default 1)\n"
    "  --rtol TOL      CVODE's relative tolerance (default 1e-11; absolute:\n"
    "                  TOL times each state's scale)\n"
    "  --format F      table, csv, or json (default: from -o FILE, else\n"
    "                  table)\n"
    "  --plot FILE     hub angle, tip deflection and voltage (.svg or .png)\n"
    CLI_OUTPUT_HELP "  -h, --help      this text\n";

#define SIM_MAX_MODES ((size_t)100)

CLI_WRITER(write_time, slew_write_time, slew_time_response)
CLI_DRAW(draw_time, slew_plot_time, slew_time_response)

/* --profile: a reference profile, or the release from a static shape. */
static int profile_option(const cli_opt *o, const char *cmd, const char *text)
{
    slew_nlsim_spec *spec = o->target;
    int r = cli_profile("--profile", text, CLI_PROFILE_RELEASE,
                        &spec->profile.kind);
    (void)cmd;
    spec->release = r == 1;
    return r < 0 ? -1 : 0;
}

int cmd_sim(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_nlsim_spec spec;
    slew_nlsim_spec_default(&spec);
    slew_shaper_kind shaper_kind = SLEW_SHAPER_ZVD;
    size_t cancel[SLEW_SHAPER_MAX_MODES] = {1}, ncancel = 1, nkinds = 1;
    slew_shaper shaper;
    cli_opt opts[] = {
        {"model", 'm', CLI_OPT_MODELS, &spec.kind, .max = 1, .count = &nkinds},
        CLI_SIZE("modes", 'n', &spec.modes, 1, SIM_MAX_MODES),
        CLI_CUSTOM("profile", 'p', &spec, profile_option),
        CLI_DOUBLE("angle", 'a', &spec.profile.angle, -1e6, 1e6, 0),
        CLI_DOUBLE("duration", 'd', &spec.profile.duration, 0, 1e7,
                   CLI_LO_OPEN),
        CLI_DOUBLE("time", 't', &spec.tend, 0, 1e9, 0),
        CLI_DOUBLE("dt", 's', &spec.dt, 0, 1e6, CLI_LO_OPEN),
        CLI_DOUBLE("tip-deflection", 'T', &spec.tip_deflection, -1e6, 1e6, 0),
        CLI_FLAG("stiffening", 'S', &spec.stiffening),
        CLI_DOUBLE("rtol", 'r', &spec.rtol, 1e-13, 1e-3, 0),
        CLI_SHAPER_OPTS(&shaper_kind, cancel, &ncancel, 0, 0),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_PLOTFILE(&plot, 'P'),
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    int have_angle = cli_seen(opts, "angle"), shaped = cli_seen(opts, "shaper");
    const slew_profile_kind pk = spec.profile.kind;
    if (spec.release && have_angle)
        return cli_error("--angle: the release has theta_ref = its hub "
                         "angle; give --tip-deflection");
    if (spec.release && !isfinite(spec.tip_deflection))
        return cli_error("--profile release needs --tip-deflection M");
    if (!spec.release && isfinite(spec.tip_deflection))
        return cli_error("--tip-deflection is for --profile release");
    if (isfinite(spec.profile.duration) &&
        (spec.release || pk == SLEW_PROFILE_STEP))
        return cli_error("--duration: the %s profile has no maneuver time "
                         "(use --time for the end of the run)",
                         spec.release ? "release" : slew_profile_name(pk));
    if (shaped && spec.release)
        return cli_error("--shaper: the release has no input to shape");
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    int sr = cli_shaper_design(opts, argv[0], &sys, shaper_kind, cancel,
                               ncancel, &shaper, &spec.shaper);
    if (sr != 0)
        return sr;
    slew_detail detail;
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    set.max_samples = (size_t)STEP_MAX_SAMPLES;
    slew_time_response *res = NULL;
    slew_status st = slew_analysis_nlsim(&sys, &spec, &set, &res, NULL,
                                         &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &detail);
    int rc = cli_write_plot(out, write_time, plot, draw_time, res, fmt,
                            argv[0]);
    slew_time_response_free(&res);
    return rc;
}
