/* slew bench eigen: the first N spring-free roots for M ratios
 * 10^(-3 + 6 i/(M-1)), timed; the same work as a scipy brentq peer
 * (same checksum, recorded in tests/e2e/test_eigen_cli.py). */
#include <math.h>
#include <stdlib.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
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

int cmd_bench_eigen(int argc, char **argv)
{
    size_t M = 1000, N = 1000;
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {CLI_SIZE("ratios", 0, &M, 1, BENCH_MAX_RATIOS),
                      CLI_SIZE("modes", 0, &N, 1, BENCH_MAX_MODES),
                      CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0), CLI_OPT_OUT(&out),
                      {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (cli_format_resolve("bench eigen", &fmt, out, CLI_FMTS_TEXT, 0) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("bench eigen: unexpected argument '%s'", argv[optind]);
    double roots = (double)M * (double)N;
    if (roots > BENCH_MAX_ROOTS)
        return cli_error("bench eigen: --ratios x --modes = %.0f exceeds %.0f",
                         roots, BENCH_MAX_ROOTS);
    double *beta = malloc(N * sizeof *beta);
    if (!beta)
        return cli_fail(SLEW_ERR_NOMEM, "bench eigen");
    /* One pass over the M ratios; the first pass also warms caches and
     * branch predictors. A pass shorter than MIN_SECONDS is repeated and
     * the mean time per pass reported, so a sub-millisecond workload is not
     * timed on a cold machine or at the clock's resolution. */
    const double MIN_SECONDS = 0.2;
    double sum = 0.0, dt = 0.0;
    size_t passes = 0;
    double t_start = cli_seconds();
    /* Progress on a terminal for a pass of about a second or more, at most
     * 100 lines, so that it does not weigh on the timing. */
    const int slow = roots > 1.5e7;
    const size_t every = M / 100 + 1;
    for (int timed = 0;; timed = 1) {
        double t0 = cli_seconds(), pass_sum = 0.0;
        for (size_t i = 0; i < M; i++) {
            if (slow && i % every == 0)
                cli_progress("bench eigen", (double)i / (double)M);
            double e = M > 1 ? -3.0 + 6.0 * (double)i / (double)(M - 1) : -3.0;
            slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = pow(10.0, e)};
            slew_status st = slew_eigen_roots(&bc, N, beta);
            if (st != SLEW_OK) {
                free(beta);
                return cli_fail(st, "bench eigen: kL/EI = %g", bc.ratio);
            }
            for (size_t k = 0; k < N; k++)
                pass_sum += beta[k];
        }
        double t1 = cli_seconds();
        sum = pass_sum;
        if (!timed && t1 - t0 >= MIN_SECONDS) {
            dt = t1 - t0; /* long enough to time as it is */
            break;
        }
        if (timed) {
            passes++;
            dt += t1 - t0;
            if (dt >= MIN_SECONDS || t1 - t_start >= 10.0)
                break;
        }
    }
    if (slow)
        cli_progress("bench eigen", 1.0);
    if (passes > 0)
        dt /= (double)passes;
    free(beta);
    if (!(dt > 0))
        dt = 1e-9; /* clock resolution */
    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object();
        int bad = !root ||
                  json_object_set_new(root, "roots", json_integer((json_int_t)roots)) ||
                  json_object_set_new(root, "seconds", json_real(dt)) ||
                  json_object_set_new(root, "roots_per_s", json_real(roots / dt)) ||
                  json_object_set_new(root, "checksum", cli_json_real(sum));
        int rc = cli_json_emit(root, bad, "bench eigen", out);
        return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    }
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    if (fmt == CLI_FMT_CSV)
        fprintf(f.fp, "roots,seconds,roots_per_s,checksum\n%.0f,%.6f,%.0f,%.12f\n",
                roots, dt, roots / dt, sum);
    else
        fprintf(f.fp, "roots=%.0f seconds=%.6f roots_per_s=%.0f checksum=%.12f\n",
                roots, dt, roots / dt, sum);
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
