/* slew sim [SYSTEM]: the nonlinear time simulation (friction stick-slip,
 * amplifier limits, backlash, sampled control, stiffening). Parse, then
 * slew_analysis_nlsim and slew_write_time (the output of `slew step`). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    "  -o, --output FILE   write to FILE instead of standard output\n"
    "  -h, --help      this text\n";

#define SIM_MAX_MODES ((size_t)100)

static slew_status write_time(FILE *fp, const void *r, slew_format fmt)
{
    return slew_write_time(fp, (const slew_time_response *)r, fmt);
}

int cmd_sim(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"profile", required_argument, NULL, 'p'},
        {"angle", required_argument, NULL, 'a'},
        {"duration", required_argument, NULL, 'd'},
        {"time", required_argument, NULL, 't'},
        {"dt", required_argument, NULL, 's'},
        {"tip-deflection", required_argument, NULL, 'T'},
        {"stiffening", no_argument, NULL, 'S'},
        {"rtol", required_argument, NULL, 'r'},
        {"shaper", required_argument, NULL, 'Z'},
        {"modes-to-cancel", required_argument, NULL, 'C'},
        {"format", required_argument, NULL, 'f'},
        {"plot", required_argument, NULL, 'P'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_nlsim_spec spec;
    slew_nlsim_spec_default(&spec);
    int c, have_angle = 0, shaped = 0, have_cancel = 0;
    slew_shaper_kind shaper_kind = SLEW_SHAPER_ZVD;
    size_t cancel[SLEW_SHAPER_MAX_MODES] = {1}, ncancel = 1;
    slew_shaper shaper;
    while ((c = cli_getopt(argc, argv, "m:n:p:a:d:t:s:T:Sr:P:f:o:h",
                           longopts)) != -1) {
        switch (c) {
        case 'm':
            if (slew_model_parse(optarg, &spec.kind) != SLEW_OK)
                return cli_error("--model: unknown model '%s' (expected "
                                 "servo, case1, case2, case3, auto or "
                                 "open-voltage)", optarg);
            break;
        case 'n':
            if (cli_size("--modes", optarg, 1, SIM_MAX_MODES, &spec.modes))
                return CLI_EXIT_USAGE;
            break;
        case 'p':
            if (strcmp(optarg, "release") == 0) {
                spec.release = 1;
            } else if (strcmp(optarg, "free") == 0 ||
                       slew_profile_parse(optarg, &spec.profile.kind) !=
                           SLEW_OK) {
                return cli_error("--profile: unknown profile '%s' (expected "
                                 "step, ramp, cycloidal, quintic, sine or "
                                 "release)", optarg);
            } else {
                spec.release = 0;
            }
            break;
        case 'a':
            if (cli_double("--angle", optarg, -1e6, 1e6, 0, &spec.profile.angle))
                return CLI_EXIT_USAGE;
            have_angle = 1;
            break;
        case 'd':
            if (cli_double("--duration", optarg, 0, 1e7, CLI_LO_OPEN,
                           &spec.profile.duration))
                return CLI_EXIT_USAGE;
            break;
        case 't':
            if (cli_double("--time", optarg, 0, 1e9, 0, &spec.tend))
                return CLI_EXIT_USAGE;
            break;
        case 's':
            if (cli_double("--dt", optarg, 0, 1e6, CLI_LO_OPEN, &spec.dt))
                return CLI_EXIT_USAGE;
            break;
        case 'T':
            if (cli_double("--tip-deflection", optarg, -1e6, 1e6, 0,
                           &spec.tip_deflection))
                return CLI_EXIT_USAGE;
            break;
        case 'Z':
            if (cli_shaper_option(optarg, &shaper_kind) != 0)
                return CLI_EXIT_USAGE;
            shaped = 1;
            break;
        case 'C':
            if (cli_modes_option(optarg, cancel, &ncancel) != 0)
                return CLI_EXIT_USAGE;
            have_cancel = 1;
            break;
        case 'S':
            spec.stiffening = 1;
            break;
        case 'r':
            if (cli_double("--rtol", optarg, 1e-13, 1e-3, 0, &spec.rtol))
                return CLI_EXIT_USAGE;
            break;
        case 'P':
            plot = optarg;
            break;
        default: {
            int r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_options_end(argc, argv, &fmt, out, CLI_FMTS_TEXT, 1, &path) != 0)
        return CLI_EXIT_USAGE;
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
    if (have_cancel && !shaped)
        return cli_error("--modes-to-cancel: give the --shaper too");
    if (shaped && spec.release)
        return cli_error("--shaper: the release has no input to shape");
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_detail detail;
    if (shaped) {
        slew_status sst = slew_analysis_shaper(&sys, shaper_kind, cancel,
                                               ncancel, &shaper, &detail);
        if (sst != SLEW_OK)
            return cli_analysis_fail(argv[0], sst, &detail);
        spec.shaper = &shaper;
    }
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    set.max_samples = (size_t)STEP_MAX_SAMPLES;
    slew_time_response *res = NULL;
    slew_status st = slew_analysis_nlsim(&sys, &spec, &set, &res, NULL,
                                         &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail(argv[0], st, &detail);
    /* The plot first: a failure there must not leave data written. */
    int rc = plot && cli_plot_time(plot, res) != 0
                 ? CLI_EXIT_FAIL
                 : cli_write(out, write_time, res, fmt, argv[0]);
    slew_time_response_free(&res);
    return rc;
}
