/* slew bench step: speed of the time simulation. A case-1
 * model of the default system with N modes (2N + 2 states), a step input,
 * all six outputs computed at every step into a buffer, as lsim does. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char help[] =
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

static int form_option(const cli_opt *o, const char *cmd, const char *text)
{
    static const char *names[] = {"auto", "dense", "modal"};
    static const slew_sim_form forms[] = {SLEW_SIM_AUTO, SLEW_SIM_DENSE,
                                          SLEW_SIM_MODAL};
    (void)cmd;
    for (size_t i = 0; i < 3; i++)
        if (strcmp(text, names[i]) == 0) {
            *(slew_sim_form *)o->target = forms[i];
            return 0;
        }
    return cli_error("--form: unknown form '%s' (expected auto|dense|modal)",
                     text);
}

int cmd_bench_step(int argc, char **argv)
{
    size_t modes = 10, steps = 2000000;
    slew_sim_form form = SLEW_SIM_AUTO;
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT; /* one line: only table */
    cli_opt opts[] = {
        CLI_SIZE("modes", 'm', &modes, 1, BENCH_STEP_MAX_MODES),
        CLI_SIZE("steps", 's', &steps, 1, BENCH_STEP_MAX_STEPS),
        CLI_CUSTOM("form", 0, &form, form_option),
        CLI_OPT_OUT(&out), CLI_OPT_FMT(&fmt, CLI_FMT_TABLE, 0), {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (optind < argc)
        return cli_error("bench step: unexpected argument '%s'", argv[optind]);
    const double work = (double)steps * (double)(2 * modes + 2);
    if (work > BENCH_STEP_MAX_WORK)
        return cli_error("bench step: --steps %zu x %zu states = %.3g is "
                         "above the limit %.0e: fewer --steps or --modes",
                         steps, 2 * modes + 2, work, BENCH_STEP_MAX_WORK);
    slew_system sys;
    slew_system_default(&sys);
    slew_model *m = NULL;
    slew_status st = slew_model_create(&sys, SLEW_MODEL_CASE1, modes, &m, NULL);
    if (st != SLEW_OK)
        return cli_fail(st, "bench step: case1 model with %zu modes", modes);
    const slew_profile p = {SLEW_PROFILE_STEP, 1.0, 0.0};
    slew_sim *s = NULL;
    st = slew_sim_create(m, &p, 1e-4, NULL, form, &s);
    slew_model_free(&m);
    if (st != SLEW_OK)
        return cli_fail(st, "bench step: discretization");
    enum { CHUNK = 4096 };
    double *t = malloc(CHUNK * sizeof *t), *u = malloc(CHUNK * sizeof *u);
    double *y = malloc(CHUNK * SLEW_OUT_COUNT * sizeof *y);
    if (!t || !u || !y) {
        free(t);
        free(u);
        free(y);
        slew_sim_free(&s);
        return cli_error("bench step: out of memory");
    }
    double check = 0;
    const double t0 = cli_seconds();
    double last = t0;
    for (size_t done = 0; done < steps && st == SLEW_OK;) {
        size_t n = steps - done < CHUNK ? steps - done : CHUNK;
        st = slew_sim_run(s, n, t, u, y, NULL);
        check += y[(n - 1) * SLEW_OUT_COUNT];
        done += n;
        double tn = cli_seconds();
        if (tn - last > 0.25) {
            cli_progress("bench step", (double)done / (double)steps);
            last = tn;
        }
    }
    const double sec = cli_seconds() - t0;
    if (last > t0)
        cli_progress("bench step", 1.0);
    free(t);
    free(u);
    free(y);
    slew_sim_free(&s);
    if (st != SLEW_OK || !(check == check))
        return cli_fail(st, "bench step: stepping");
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    fprintf(f.fp, "steps=%zu seconds=%.6f steps_per_s=%.0f\n", steps, sec,
            sec > 0 ? (double)steps / sec : 0.0);
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
