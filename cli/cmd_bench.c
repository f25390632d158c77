/* slew bench eigen|step|locus|sim: the library's speed workloads
 * (slew_bench.h), one option table each: parse -> run -> write one line. */
#include <string.h>

#include "cli.h"
#include "slew_bench.h"
#include "work_limits.h"

static const char eigen_help[] =
    "usage: slew bench eigen [--ratios M] [--modes N] [--format table|csv|json]\n"
    "                        [-o FILE]\n"
    "\n"
    "Times the first N pinned/spring-free eigenvalues for M compliance ratios\n"
    "kL/EI = 10^(-3 + 6 i/(M-1)), i = 0..M-1 (M = 1: 1e-3), on one core, and\n"
    "prints one line\n"
    "  roots=... seconds=... roots_per_s=... checksum=...\n"
    "where checksum is the sum of all roots (%.12f), to compare with\n"
    "peer_eigen_scipy.py M N. seconds is the time of one pass over the M\n"
    "ratios: after an untimed warm-up pass, a pass shorter than 0.2 s is\n"
    "repeated and the mean reported. csv and json give the same fields.\n"
    "\n"
    "  --ratios M        1..1000000 (default 1000)\n"
    "  --modes N         1..100000 (default 1000); M N <= 2e8\n" CLI_FORMAT_HELP
    "  -o, --output FILE write to FILE instead of standard output\n"
    "  -h, --help        this text\n";

static const char step_help[] =
    "usage: slew bench step [--modes N] [--steps S] [--form auto|dense|modal]\n"
    "\n"
    "Steps a case-1 model of the default system with N modes (2N+2 states)\n"
    "S times with a step input, computing all six outputs at every step,\n"
    "and prints one line: steps=S seconds=T steps_per_s=R.\n"
    "\n"
    "  --modes N   flexible modes, 1..200 (default 10: 22 states)\n"
    "  --steps S   time steps, 1..1000000000 (default 2000000), with\n"
    "              S x states <= 1e10 (about 20 s)\n"
    "  --form F    stepping form (default auto: modal when well conditioned)\n"
    "  -o FILE     write the line to FILE\n";

static const char locus_help[] =
    "usage: slew bench locus [--points P] [--modes N] [--from A] [--to B]\n"
    "\n"
    "Times slew_analysis_locus: the exact first N poles of the default\n"
    "system for P values of Kp from A to B (default 200 points, 6 poles,\n"
    "0.5 to 5 V/rad). Prints cold= (the first pass: caches cold) and\n"
    "seconds= (the mean of warm passes, repeated for at least 0.2 s).\n"
    "\n"
    "  --points P  1..2000 values before refinement (default 200)\n"
    "  --modes N   exact poles, 1..100 (default 6)\n"
    "  --from A, --to B  the Kp range [V/rad] (default 0.5, 5)\n"
    "  -o FILE     write the line to FILE\n";

static const char sim_help[] =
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

static int form_option(const cli_opt *o, const char *cmd, const char *text)
{
    static const char *names[] = {"auto", "dense", "modal"}; /* enum order */
    (void)cmd;
    for (int i = 0; i < 3; i++)
        if (strcmp(text, names[i]) == 0)
            return *(slew_sim_form *)o->target = (slew_sim_form)i, 0;
    return cli_error("--form: unknown form '%s' (expected auto|dense|modal)",
                     text);
}

static int integrator_option(const cli_opt *o, const char *cmd,
                             const char *text)
{
    (void)cmd;
    if (strcmp(text, "auto") != 0 && strcmp(text, "cvode") != 0)
        return cli_error("--integrator: '%s' is not auto or cvode", text);
    *(slew_nlsim_integrator *)o->target =
        text[0] == 'a' ? SLEW_NLSIM_AUTO : SLEW_NLSIM_CVODE;
    return 0;
}

/* What every workload shares: its name, -o FILE and the format, the
 * result and why a run failed. */
typedef struct {
    const char *cmd, *out;
    cli_format fmt;
    slew_bench_result res;
    slew_detail detail;
} bench_run;

/* cli_parse, the format of -o FILE (a table unless formats allow more), no
 * operand. -1 to go on, else the exit code. */
static int parse(int argc, char **argv, cli_opt *opts, const char *help,
                 bench_run *b, unsigned formats)
{
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_format_resolve(b->cmd, &b->fmt, b->out, formats, 0) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("%s: unexpected argument '%s'", b->cmd, argv[optind]);
    return -1;
}

static void progress(double fraction, void *cmd)
{
    cli_progress(cmd, fraction);
}

static slew_status write_bench(FILE *fp, const void *r, slew_format fmt)
{
    return slew_write_bench(fp, r, fmt);
}

/* The run's result written to -o FILE, or its failure in one line. */
static int finish(bench_run *b, slew_status st)
{
    if (st != SLEW_OK)
        return cli_analysis_fail(b->cmd, st, &b->detail);
    return cli_write(b->out, write_bench, &b->res, b->fmt, b->cmd);
}

static int bench_eigen(int argc, char **argv, bench_run *b)
{
    slew_bench_eigen_spec spec;
    slew_bench_eigen_defaults(&spec);
    cli_opt opts[] = {CLI_SIZE("ratios", 0, &spec.ratios, 1, BENCH_MAX_RATIOS),
                      CLI_SIZE("modes", 0, &spec.modes, 1, BENCH_MAX_MODES),
                      CLI_OPT_FMT(&b->fmt, CLI_FMTS_TEXT, 0),
                      CLI_OPT_OUT(&b->out), {0}};
    int rc = parse(argc, argv, opts, eigen_help, b, CLI_FMTS_TEXT);
    if (rc >= 0)
        return rc;
    double roots = (double)spec.ratios * (double)spec.modes;
    if (roots > BENCH_MAX_ROOTS)
        return cli_error("bench eigen: --ratios x --modes = %.0f exceeds %.0f",
                         roots, BENCH_MAX_ROOTS);
    return finish(b, slew_bench_eigen(&spec, progress, (void *)b->cmd,
                                      &b->res, &b->detail));
}

static int bench_step(int argc, char **argv, bench_run *b)
{
    slew_bench_step_spec spec;
    slew_bench_step_defaults(&spec);
    cli_opt opts[] = {
        CLI_SIZE("modes", 'm', &spec.modes, 1, BENCH_STEP_MAX_MODES),
        CLI_SIZE("steps", 's', &spec.steps, 1, BENCH_STEP_MAX_STEPS),
        CLI_CUSTOM("form", 0, &spec.form, form_option),
        CLI_OPT_OUT(&b->out), CLI_OPT_FMT(&b->fmt, CLI_FMT_TABLE, 0), {0}};
    int rc = parse(argc, argv, opts, step_help, b, CLI_FMT_TABLE);
    if (rc >= 0)
        return rc;
    const size_t states = 2 * spec.modes + 2;
    const double work = (double)spec.steps * (double)states;
    if (work > BENCH_STEP_MAX_WORK)
        return cli_error("bench step: --steps %zu x %zu states = %.3g is "
                         "above the limit %.0e: fewer --steps or --modes",
                         spec.steps, states, work, BENCH_STEP_MAX_WORK);
    return finish(b, slew_bench_step(&spec, progress, (void *)b->cmd, &b->res,
                                     &b->detail));
}

static int bench_locus(int argc, char **argv, bench_run *b)
{
    slew_bench_locus_spec spec;
    slew_bench_locus_defaults(&spec);
    cli_opt opts[] = {CLI_SIZE("points", 0, &spec.points, 1, 2000),
                      CLI_SIZE("modes", 0, &spec.modes, 1, 100),
                      CLI_DOUBLE("from", 0, &spec.from, 0.0, 1e6, 0),
                      CLI_DOUBLE("to", 0, &spec.to, 0.0, 1e6, CLI_LO_OPEN),
                      CLI_OPT_OUT(&b->out),
                      CLI_OPT_FMT(&b->fmt, CLI_FMT_TABLE, 0), {0}};
    int rc = parse(argc, argv, opts, locus_help, b, CLI_FMT_TABLE);
    if (rc >= 0)
        return rc;
    if (!(spec.to > spec.from))
        return cli_error("bench locus: --to must be above --from");
    return finish(b, slew_bench_locus(&spec, NULL, NULL, &b->res, &b->detail));
}

static int bench_sim(int argc, char **argv, bench_run *b)
{
    slew_bench_sim_spec spec;
    slew_bench_sim_defaults(&spec);
    cli_opt opts[] = {CLI_SIZE("modes", 'm', &spec.modes, 1, 100),
                      CLI_DOUBLE("rtol", 'r', &spec.rtol, 1e-13, 1e-3, 0),
                      CLI_CUSTOM("integrator", 'i', &spec.integrator,
                                 integrator_option),
                      CLI_OPT_OUT(&b->out), {0}};
    int rc = parse(argc, argv, opts, sim_help, b, CLI_FMT_TABLE);
    if (rc >= 0)
        return rc;
    return finish(b, slew_bench_sim(&spec, NULL, NULL, &b->res, &b->detail));
}

int cmd_bench(int argc, char **argv)
{
    static const struct {
        const char *cmd;
        int (*run)(int argc, char **argv, bench_run *b);
    } benches[] = {{"bench eigen", bench_eigen}, {"bench step", bench_step},
                   {"bench locus", bench_locus}, {"bench sim", bench_sim}};
    if (argc < 2)
        return cli_error("bench: which benchmark? 'eigen', 'step', 'locus' or 'sim'");
    for (size_t i = 0; i < sizeof benches / sizeof benches[0]; i++)
        if (strcmp(argv[1], benches[i].cmd + strlen("bench ")) == 0) {
            bench_run b = {.cmd = benches[i].cmd, .fmt = CLI_FMT_DEFAULT};
            return benches[i].run(argc - 1, argv + 1, &b);
        }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        puts("usage: slew bench eigen|step|locus|sim [OPTIONS]  (see --help of each)");
        return CLI_EXIT_OK;
    }
    return cli_error("bench: unknown benchmark '%s' (expected eigen|step|locus|sim)",
                     argv[1]);
}
