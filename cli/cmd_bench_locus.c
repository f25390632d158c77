/* slew bench locus: speed of the exact root locus (issue 12's target: a
 * 200-point locus of the exact first 6 poles in under 50 ms). The locus of
 * the default system in Kp, timed in-process so that the program's start
 * (about 35 ms of shared-library loading) is not counted. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char help[] =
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

static int locus_once(const slew_system *sys, double from, double to,
                      size_t points, size_t modes, size_t *values)
{
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    slew_model_choice exact;
    slew_model_choice_parse("exact", &exact);
    slew_locus *l = NULL;
    slew_detail detail = {0};
    slew_status st = slew_analysis_locus(sys, SLEW_LOCUS_KP, from, to, points,
                                         &exact, 1, modes, &set, &l, &detail);
    if (st != SLEW_OK)
        return cli_analysis_fail("bench locus", st, &detail);
    *values = l->nvalues;
    slew_locus_free(&l);
    return 0;
}

int cmd_bench_locus(int argc, char **argv)
{
    size_t points = 200, modes = 6;
    double from = 0.5, to = 5.0;
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {CLI_SIZE("points", 0, &points, 1, 2000),
                      CLI_SIZE("modes", 0, &modes, 1, 100),
                      CLI_DOUBLE("from", 0, &from, 0.0, 1e6, 0),
                      CLI_DOUBLE("to", 0, &to, 0.0, 1e6, CLI_LO_OPEN),
                      CLI_OPT_OUT(&out), CLI_OPT_FMT(&fmt, CLI_FMT_TABLE, 0),
                      {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_format_resolve("bench locus", &fmt, out,
                           CLI_FMT_TABLE, 0) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("bench locus: unexpected argument '%s'", argv[optind]);
    if (!(to > from))
        return cli_error("bench locus: --to must be above --from");
    slew_system sys;
    slew_system_default(&sys);
    size_t values = 0, passes = 0;
    double t0 = cli_seconds();
    if (locus_once(&sys, from, to, points, modes, &values) != 0)
        return CLI_EXIT_FAIL;
    const double cold = cli_seconds() - t0;
    double warm = 0.0;
    while (warm < 0.2 && passes < 1000) {
        t0 = cli_seconds();
        if (locus_once(&sys, from, to, points, modes, &values) != 0)
            return CLI_EXIT_FAIL;
        warm += cli_seconds() - t0;
        passes++;
    }
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    fprintf(f.fp, "points=%zu values=%zu poles=%zu cold=%.6f seconds=%.6f\n",
            points, values, modes, cold, warm / (double)passes);
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
