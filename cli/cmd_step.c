/* slew step [SYSTEM] [--model NAME[,NAME...]]: slew maneuvers in time.
 * Parse, then slew_analysis_time (models, default window, simulation) and
 * slew_write_time; the plot is drawn here from the samples. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew step [SYSTEM] [--model NAME[,NAME...]] [--modes N]\n"
    "                 [--profile step|ramp|cycloidal|quintic|sine|free]\n"
    "                 [--angle RAD] [--duration T] [--time T_END] [--dt DT]\n"
    "                 [--x0 LIST] [--poles N] [--no-residual]\n"
    "                 [--shaper zv|zvd|ei [--modes-to-cancel LIST]]\n"
    "                 [--format table|csv|json] [--plot FILE] [-o FILE]\n"
    "\n"
    "Time response of truncated models (and of the exact distributed\n"
    "system) to a reference profile theta_ref(t) from rest, by an exact\n"
    "discretization (matrix exponential, cubic\n"
    "Hermite hold of the profile: exact for step and ramp, within\n"
    "dt^4 max|u''''|/384 for the smooth profiles), sampled at t_k = k dt,\n"
    "t_0 = 0 included. Outputs: hub_angle [rad], tip_deflection [m],\n"
    "tip_angle [rad], voltage [V], current [A], torque [N m], and theta_ref.\n"
    "\n"
    "  --model LIST    comma-separated models (default servo, the most\n"
    "                  accurate): exact (the distributed closed loop, from\n"
    "                  its poles and residues with a quasi-static tail; the\n"
    "                  table header and JSON state its error), open-clamped,\n"
    "                  open-pinned, case1, case2, case3, servo, open-voltage (the plant from the armature\n"
    "                  voltage), auto (the paper's case for the kL/EI),\n"
    "                  all on one time grid. For the open loops the input is the\n"
    "                  motor torque [N m] (column torque_in, --angle gives\n"
    "                  it), for open-voltage the armature voltage [V]\n"
    "                  (voltage_in); runs of different inputs cannot be shared\n"
    "  --modes N       basis modes 1..200 (default 5; case3 keeps 2..N)\n"
    "  --profile P     step (default), ramp (ramp and hold), cycloidal,\n"
    "                  quintic (minimum jerk), sine (period = duration, for\n"
    "                  frequency checks), free (zero input from --x0, or from\n"
    "                  rest at theta_ref = --angle when --x0 is not given)\n"
    "  --angle A       final angle [rad] (default 1: a response per radian)\n"
    "  --duration T    maneuver time [s] (default 2 periods of the slowest\n"
    "                  oscillating pole)\n"
    "  --time T_END    last sample time [s] (default duration + 3 slowest\n"
    "                  periods, 5 periods for step and free, and at least\n"
    "                  until the slowest pole has decayed to 2%, but not\n"
    "                  beyond 50 periods)\n"
    "  --dt DT         output step [s] (default: 20 samples per period of the\n"
    "                  fastest pole and duration/400, rounded down to 1, 2 or\n"
    "                  5 x 10^k, coarsened to at most 200000 samples). A step\n"
    "                  above pi / (fastest frequency) aliases that mode in the\n"
    "                  samples (they stay exact): a warning says so\n"
    "  --x0 LIST       initial state, nstates values in the order of 'slew\n"
    "                  model' (one model only)\n"
    "  --poles N       exact: sum N poles (1..1024; default: the fewest of\n"
    "                  16, 32, .. 1024 within 1e-10 rad of the angle)\n"
    "  --shaper S      shape the profile (zv, zvd or ei, see slew shape):\n"
    "                  the sum of its copies shifted and scaled by the\n"
    "                  shaper's impulses, designed on the exact poles\n"
    "  --modes-to-cancel LIST  the shaper's modes (default 1, the slowest\n"
    "                  oscillating exact pole)\n"
    "  --no-residual   servo: without its static residual, whose feedthrough\n"
    "                  makes the hub angle jump at t = 0 for a step (the\n"
    "                  exact one is continuous)\n"
    "  --format F      table, csv, or json (default: from -o FILE's .txt,\n"
    "                  .csv or .json, else table)\n"
    "  --plot FILE     hub angle, tip deflection and voltage against time\n"
    "                  (.svg or .png)\n" CLI_OUTPUT_HELP
    "  -h, --help      this text\n"
    "\n"
    "At most 10000000 samples in all (models x samples).\n";

CLI_WRITER(write_time, slew_write_time, slew_time_response)
CLI_DRAW(draw_time, slew_plot_time, slew_time_response)

int cmd_step(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plot = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_choice choices[STEP_MAX_MODELS];
    slew_time_spec spec = {.modes = 5,
                           .profile = {SLEW_PROFILE_STEP, 1.0, NAN},
                           .tend = NAN, .dt = NAN};
    double *x0 = NULL;
    int rc = CLI_EXIT_USAGE;
    slew_shaper_kind shaper_kind = SLEW_SHAPER_ZVD;
    size_t cancel[SLEW_SHAPER_MAX_MODES] = {1}, ncancel = 1;
    slew_shaper shaper;
    cli_opt opts[] = {
        {"model", 'm', CLI_OPT_CHOICES, choices, .max = STEP_MAX_MODELS,
         .count = &spec.nchoices},
        CLI_SIZE("modes", 'n', &spec.modes, 1, STEP_MAX_MODES),
        {"profile", 'p', CLI_OPT_PROFILE, &spec.profile.kind,
         .flags = CLI_PROFILE_FREE},
        CLI_DOUBLE("angle", 'a', &spec.profile.angle, -1e6, 1e6, 0),
        CLI_DOUBLE("duration", 'd', &spec.profile.duration, 0, 1e7,
                   CLI_LO_OPEN),
        CLI_DOUBLE("time", 't', &spec.tend, 0, 1e9, 0),
        CLI_DOUBLE("dt", 's', &spec.dt, 0, 1e6, CLI_LO_OPEN),
        {"x0", 'x', CLI_OPT_DOUBLES, &x0, .lo = -1e12, .hi = 1e12,
         .count = &spec.nx0},
        CLI_SIZE("poles", 'N', &spec.exact_poles, 1,
                 SLEW_EXACT_TIME_MAX_POLES),
        CLI_FLAG("no-residual", 'R', &spec.no_residual),
        CLI_SHAPER_OPTS(&shaper_kind, cancel, &ncancel, 'S', 'C'),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 'f'), CLI_OPT_PLOTFILE(&plot, 'P'),
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_seen(opts, "model"))
        spec.choices = choices;
    int have_angle = cli_seen(opts, "angle"), shaped = cli_seen(opts, "shaper");
    spec.x0 = x0;
    const slew_profile_kind pk = spec.profile.kind;
    const size_t nm = spec.choices ? spec.nchoices : 1;
    if (x0 && pk != SLEW_PROFILE_FREE) {
        cli_error("--x0: initial states are for --profile free");
        goto done;
    }
    if (x0 && have_angle) {
        cli_error("--angle: a free response from --x0 has no angle (zero "
                  "input); give one of them");
        goto done;
    }
    if (isfinite(spec.profile.duration) &&
        (pk == SLEW_PROFILE_STEP || pk == SLEW_PROFILE_FREE)) {
        cli_error("--duration: the %s profile has no maneuver time (use "
                  "--time for the end of the run)", slew_profile_name(pk));
        goto done;
    }
    if (x0 && nm != 1) {
        cli_error("--x0: give one model (state vectors differ between "
                  "models)");
        goto done;
    }
    if (shaped && pk == SLEW_PROFILE_FREE) {
        cli_error("--shaper: the free profile has no input to shape");
        goto done;
    }
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        goto done;
    int sr = cli_shaper_design(opts, argv[0], &sys, shaper_kind, cancel,
                               ncancel, &shaper, &spec.shaper);
    if (sr != 0) {
        rc = sr;
        goto done;
    }
    slew_detail detail;
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    cli_progress_attach(&set, "step");
    set.max_samples = SIZE_MAX; /* bounded below for all models together */
    slew_time_window win;
    slew_status st = slew_analysis_time_plan(&sys, &spec, &set, &win, &detail);
    if (st != SLEW_OK) {
        rc = cli_analysis_fail(argv[0], st, &detail);
        goto done;
    }
    if (!((double)win.samples * (double)nm <= STEP_MAX_SAMPLES)) {
        cli_error("step: %zu model%s x %.3g samples (--time %g, --dt %g) "
                  "is above the limit of %.0f samples in all: fewer models, "
                  "a shorter --time or a larger --dt",
                  nm, nm > 1 ? "s" : "", (double)win.samples, win.tend,
                  win.dt, STEP_MAX_SAMPLES);
        goto done;
    }
    slew_time_response *res = NULL;
    st = slew_analysis_time(&sys, &spec, &set, &res, &detail);
    if (st != SLEW_OK) {
        rc = cli_analysis_fail(argv[0], st, &detail);
        goto done;
    }
    slew_write_time_warnings(stderr, "slew: warning: ", res, &set);
    rc = cli_write_plot(out, write_time, plot, draw_time, res, fmt, argv[0]);
    slew_time_response_free(&res);
done:
    free(x0);
    return rc;
}
