/* slew bench sim: speed of the nonlinear simulation. The default system
 * with hub friction and a voltage limit, a servo model of N modes, a
 * cycloidal slew over 10 s with stick-slip at its ends. */
#include <math.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "slew_nlsim.h"

static const char help[] =
    "usage: slew bench sim [--modes N] [--rtol TOL] [--integrator auto|cvode]\n"
    "                      [-o FILE]\n"
    "\n"
    "Simulates the default system with hub friction (T_s = 0.05 N m,\n"
    "T_c = 0.03 N m) and a 20 V amplifier, servo model with N modes, a\n"
    "1 rad cycloidal slew in 1 s sampled every 10 ms to t = 10 s (the\n"
    "hub sticks and slips as it comes to rest), and prints one line:\n"
    "path=P seconds=T cpu_seconds=C steps=S steps_per_s=R events=E events_per_s=Q\n"
    "rhs=F exact_steps=X handoffs=H maps=M (P: exact, the segments between\n"
    "switches stepped exactly and the sub-steps that hold a switch by CVODE,\n"
    "or cvode; T wall-clock, C the process's CPU time, S CVODE's steps).\n"
    "\n"
    "  --modes N   basis modes 1..100 (default 10)\n"
    "  --rtol TOL  CVODE's relative tolerance (default that of slew sim)\n"
    "  --integrator auto|cvode  exact segments where possible (default),\n"
    "              or CVODE throughout\n"
    "  -o FILE     write the line to FILE\n";

static double now(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int integrator_option(const cli_opt *o, const char *cmd,
                             const char *text)
{
    (void)cmd;
    slew_nlsim_integrator *it = o->target;
    if (strcmp(text, "auto") == 0)
        *it = SLEW_NLSIM_AUTO;
    else if (strcmp(text, "cvode") == 0)
        *it = SLEW_NLSIM_CVODE;
    else
        return cli_error("--integrator: '%s' is not auto or cvode", text);
    return 0;
}

int cmd_bench_sim(int argc, char **argv)
{
    slew_nlsim_spec spec;
    slew_nlsim_spec_default(&spec);
    spec.modes = 10;
    const char *out = NULL;
    cli_opt opts[] = {CLI_SIZE("modes", 'm', &spec.modes, 1, 100),
                      CLI_DOUBLE("rtol", 'r', &spec.rtol, 1e-13, 1e-3, 0),
                      CLI_CUSTOM("integrator", 'i', &spec.integrator,
                                 integrator_option),
                      CLI_OPT_OUT(&out), {0}};
    int parsed = cli_parse(argc, argv, opts, help);
    if (parsed != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(parsed);
    if (optind < argc)
        return cli_error("bench sim: unexpected argument '%s'", argv[optind]);
    slew_system sys;
    slew_system_default(&sys);
    sys.friction_static = 0.05;
    sys.friction_coulomb = 0.03;
    sys.vmax = 20;
    spec.profile = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1.0};
    spec.tend = 10;
    spec.dt = 0.01;
    slew_time_response *r = NULL;
    slew_nlsim_stats st;
    slew_detail detail;
    const double t0 = now(CLOCK_MONOTONIC),
                 c0 = now(CLOCK_PROCESS_CPUTIME_ID);
    slew_status s = slew_analysis_nlsim(&sys, &spec, NULL, &r, &st, &detail);
    const double sec = now(CLOCK_MONOTONIC) - t0,
                 cpu = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
    slew_time_response_free(&r);
    if (s != SLEW_OK)
        return cli_analysis_fail("bench sim", s, &detail);
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    fprintf(f.fp,
            "path=%s seconds=%.6f cpu_seconds=%.6f steps=%zu steps_per_s=%.0f events=%zu "
            "events_per_s=%.0f rhs=%zu exact_steps=%zu handoffs=%zu "
            "maps=%zu\n",
            st.exact ? "exact" : "cvode", sec, cpu, st.steps, sec > 0 ? (double)st.steps / sec : 0.0, st.events,
            sec > 0 ? (double)st.events / sec : 0.0, st.rhs_evals,
            st.exact_steps, st.handoffs, st.maps);
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
