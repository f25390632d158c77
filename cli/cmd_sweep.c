/* slew sweep: parameter studies (grid, sample table, Monte Carlo) on
 * threads and shards; slew sweep-merge: shards joined in order. The
 * numerics are slew_sweep.h's; here are the options, the sample table's
 * CSV and the streaming of blocks of rows. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"
#include "slew_sweep.h"

static const char *help =
    "usage: slew sweep [SYSTEM] (--vary KEY=FROM:TO:N[:log] ... |\n"
    "                  --samples FILE.csv | --monte-carlo N --dist KEY=DIST ...\n"
    "                  [--seed S]) --compute LIST [--modes N] [--threads T]\n"
    "                  [--profile NAME] [--angle RAD] [--duration T]\n"
    "                  [--shard I/N] [--format csv|jsonl] [-o FILE]\n"
    "\n"
    "One row per point of a parameter study, in point order whatever the\n"
    "threads or shards (the rows are identical bit for bit). KEY is a system\n"
    "file key, section.key or the bare key where unique (beam.EI, Kp,\n"
    "payload.mass, hub.inertia, ...).\n"
    "  --vary KEY=FROM:TO:N[:log] a grid axis (N values; log: evenly in the\n"
    "                            logarithm); several make the product, the\n"
    "                            last varying fastest\n"
    "  --samples FILE.csv        points from a table whose header names keys\n"
    "  --monte-carlo N           N random points, each KEY drawn from\n"
    "  --dist KEY=DIST           normal(MU,SD), uniform(A,B) or\n"
    "                            lognormal(MU,SD) (of the logarithm)\n"
    "  --seed S                  the generator's seed (default 1)\n"
    "  --compute LIST            derived, poles (the exact first N: wn,\n"
    "                            zeta), compare (case1..3, servo: worst\n"
    "                            relative pole error against exact),\n"
    "                            metrics (step metrics of servo, N modes)\n"
    "  --profile NAME, --angle RAD, --duration T\n"
    "                            the maneuver of metrics (default a 1 rad\n"
    "                            step; duration: the default window's)\n"
    "  --modes N                 poles per point / basis modes (default 5)\n"
    "  --threads T               OpenMP threads (default: OMP_NUM_THREADS or\n"
    "                            every core)\n"
    "  --shard I/N               only the I-th of N contiguous parts of the\n"
    "                            points (join with slew sweep-merge)\n"
    "  --format csv|jsonl        CSV with a '#' comment head (default), or\n"
    "                            JSON Lines\n"
    "  -o, --output FILE         write to FILE instead of standard output\n"
    "  -h, --help                this text\n";

static const char *merge_help =
    "usage: slew sweep-merge FILE... [-o FILE]\n"
    "\n"
    "Joins the CSV outputs of the shards of one sweep in point order and\n"
    "checks that they belong together and that no point is missing or\n"
    "repeated.\n"
    "  -o, --output FILE         write to FILE instead of standard output\n"
    "  -h, --help                this text\n";

/* Points computed and written per block: bounds the memory (rows are
 * small) and lets progress show. */
#define BLOCK 2048

/* Writes each block of rows as it is computed, with the progress. */
typedef struct {
    FILE *fp;
    const slew_sweep *sw;
    slew_sweep_format fmt;
    size_t done, count;
} row_sink;

static slew_status write_rows(void *ctx, const slew_sweep_row *rows,
                              size_t n, size_t first)
{
    (void)first;
    row_sink *k = ctx;
    slew_status st = slew_write_sweep_rows(k->fp, k->sw, k->fmt, rows, n);
    k->done += n;
    cli_progress("sweep", (double)k->done / (double)k->count);
    return st;
}

/* --vary and --dist, repeated: the texts, parsed once the sweep exists. */
typedef struct {
    const char *text[SLEW_SWEEP_MAX_KEYS + 1];
    int n;
} key_list;

static int key_option(const cli_opt *o, const char *cmd, const char *text)
{
    key_list *k = o->target;
    (void)cmd;
    if (k->n > SLEW_SWEEP_MAX_KEYS)
        return cli_error("sweep: more than %d keys %s", SLEW_SWEEP_MAX_KEYS,
                         strcmp(o->name, "vary") == 0 ? "varied" : "drawn");
    k->text[k->n++] = text;
    return 0;
}

/* --shard I/N into the target's size_t[2]. */
static int shard_option(const cli_opt *o, const char *cmd, const char *text)
{
    size_t *shard = o->target;
    int used = 0;
    (void)cmd;
    if (sscanf(text, "%zu/%zu%n", &shard[0], &shard[1], &used) != 2 ||
        text[used] != '\0' || shard[1] < 1 || shard[0] < 1 ||
        shard[0] > shard[1] || shard[1] > 1000000)
        return cli_error("sweep: --shard %s: expected I/N with 1 <= I <= N",
                         text);
    return 0;
}

int cmd_sweep(int argc, char **argv)
{
    const char *path = NULL, *out = NULL, *samples = NULL, *compute = NULL;
    const char *fmt_text = "csv";
    size_t modes = 5, mc = 0, shard[2] = {1, 1}, threads = 0;
    double seed = 1;
    slew_profile prof = {SLEW_PROFILE_STEP, 1.0, NAN};
    key_list vary = {.n = 0}, dists = {.n = 0};
    cli_opt opts[] = {
        CLI_CUSTOM("vary", 0, &vary, key_option),
        CLI_STRING("samples", 0, &samples),
        CLI_SIZE("monte-carlo", 0, &mc, 1, SLEW_SWEEP_MAX_POINTS),
        CLI_CUSTOM("dist", 0, &dists, key_option),
        CLI_DOUBLE("seed", 0, &seed, 0, 4294967295.0, 0),
        CLI_STRING("compute", 0, &compute),
        CLI_SIZE("modes", 0, &modes, 1, 1000),
        CLI_SIZE("threads", 0, &threads, 1, 1024),
        CLI_CUSTOM("shard", 0, shard, shard_option),
        {"profile", 0, CLI_OPT_PROFILE, &prof.kind, .flags = CLI_PROFILE_FREE},
        CLI_DOUBLE("angle", 0, &prof.angle, -1e300, 1e300, 0),
        CLI_DOUBLE("duration", 0, &prof.duration, 0, 1e300, CLI_LO_OPEN),
        CLI_STRING("format", 0, &fmt_text), /* csv or jsonl, below */
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    size_t shard_i = shard[0], shard_n = shard[1];
    int nvary = vary.n, ndist = dists.n;
    if (cli_system_operand(argc, argv, &path) != 0)
        return CLI_EXIT_USAGE;
    slew_sweep_format fmt;
    if (slew_sweep_format_parse(fmt_text, &fmt) != SLEW_OK)
        return cli_error("sweep: --format %s: expected csv or jsonl",
                         fmt_text);
    int modes_of_points = (nvary > 0) + (samples != NULL) + (mc > 0);
    if (modes_of_points != 1)
        return cli_error("sweep: give exactly one of --vary, --samples or "
                         "--monte-carlo");
    if ((ndist > 0) != (mc > 0))
        return cli_error("sweep: --monte-carlo and --dist go together");
    if (!compute)
        return cli_error("sweep: --compute is required (derived, poles, "
                         "compare)");
    unsigned what;
    char msg[512];
    if (slew_sweep_what_parse(compute, &what, msg, sizeof msg) != SLEW_OK)
        return cli_error("sweep: %s", msg);
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    if (samples && cli_claim("sweep", "--samples", samples) != 0)
        return CLI_EXIT_USAGE;

    slew_sweep *sw = NULL;
    if (slew_sweep_create(&sys, &sw) != SLEW_OK)
        return cli_error("sweep: cannot use the system");
    slew_status st = SLEW_OK;
    for (int i = 0; i < nvary && st == SLEW_OK; i++)
        st = slew_sweep_grid_parse(sw, vary.text[i], msg, sizeof msg);
    if (st == SLEW_OK && samples)
        st = slew_sweep_samples_read(sw, samples, msg, sizeof msg);
    if (st == SLEW_OK && mc &&
        slew_sweep_monte_carlo(sw, mc, (unsigned long)seed) != SLEW_OK)
        st = (snprintf(msg, sizeof msg, "--monte-carlo: bad count"),
              SLEW_ERR_ARG);
    for (int i = 0; i < ndist && st == SLEW_OK; i++)
        st = slew_sweep_dist_parse(sw, dists.text[i], msg, sizeof msg);
    int rc = st == SLEW_OK ? 0 : cli_error("sweep: %s", msg);
    if (rc == 0 && slew_sweep_profile(sw, &prof) != SLEW_OK)
        rc = cli_error("sweep: the profile's duration is too short for its "
                       "rates");
    if (rc == 0 && slew_sweep_columns(sw, what, modes) != SLEW_OK)
        rc = cli_error("sweep: cannot lay out the columns");
    if (rc != 0) {
        slew_sweep_free(&sw);
        return CLI_EXIT_USAGE;
    }

    size_t first, count;
    slew_sweep_shard(sw, shard_i, shard_n, &first, &count);
    if (count > SWEEP_MAX_POINTS) {
        slew_sweep_free(&sw);
        return cli_error("sweep: %zu points in one run, more than %zu: spread "
                         "them with --shard I/N (N >= %zu)", count,
                         SWEEP_MAX_POINTS,
                         (count + SWEEP_MAX_POINTS - 1) / SWEEP_MAX_POINTS);
    }
    cli_file f;
    if (cli_file_open(&f, out) != 0) {
        slew_sweep_free(&sw);
        return CLI_EXIT_FAIL;
    }
    st = slew_write_sweep_head(f.fp, sw, fmt, first, count,
                                           shard_i, shard_n);
    row_sink sink = {f.fp, sw, fmt, 0, count};
    if (st == SLEW_OK)
        st = slew_sweep_stream(sw, first, count, (int)threads, BLOCK,
                               write_rows, &sink);
    slew_sweep_free(&sw);
    if (st != SLEW_OK) {
        cli_file_discard(&f);
        return cli_fail(st, "sweep: cannot write the rows");
    }
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}


/* slew sweep-merge FILE... [-o FILE] */
int cmd_sweep_merge(int argc, char **argv)
{
    const char *out = NULL;
    cli_opt opts[] = {CLI_OPT_OUT(&out), {0}};
    int r = cli_parse(argc, argv, opts, merge_help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    int n = argc - optind;
    if (n < 1)
        return cli_error("sweep-merge: no files given");
    const char *const *paths = (const char *const *)argv + optind;
    for (int i = 0; i < n; i++)
        if (cli_claim("sweep-merge", "FILE", paths[i]) != 0)
            return CLI_EXIT_USAGE;
    /* every shard checked before the output is opened */
    char msg[512];
    if (slew_sweep_merge(NULL, paths, (size_t)n, msg, sizeof msg) != SLEW_OK)
        return cli_error("sweep-merge: %s", msg);
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    if (slew_sweep_merge(f.fp, paths, (size_t)n, msg, sizeof msg) != SLEW_OK) {
        cli_file_discard(&f);
        return cli_error("sweep-merge: %s", msg), CLI_EXIT_FAIL;
    }
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
