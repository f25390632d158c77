/* slew report: one readable report for one system.
 *
 * A thin client of the library: slew_analysis_report computes every part
 * with the computes the other subcommands call (so every number has one
 * definition), slew_write_report_data writes the data file behind each
 * section with the writers of `slew poles/bode/compare/step --format
 * json`, cli/report_figures.c draws the figures (one gnuplot) and
 * slew_write_report the Markdown. The directory is replaced only when safe
 * (slew_outdir_*). A part that cannot be computed makes its section say
 * why, with one line on stderr for all of them; it does not sink the
 * report. */
#include <stdlib.h>
#include <string.h>

#include "report.h"

#define REPORT_DEFAULT_DIR "out/report"

char *report_path(const report *r, const char *name)
{
    const char *dir = slew_outdir_tmp(r->outdir);
    size_t len = strlen(dir) + strlen(name) + 2;
    char *path = malloc(len);
    if (path)
        snprintf(path, len, "%s/%s", dir, name);
    return path;
}

static const char help[] =
    "usage: slew report [SYSTEM] [-o DIR] [--modes N] [--angle RAD]\n"
    "                   [--duration T] [--figures svg|png]\n\n"
    "Writes one readable report for a system (the built-in default when no\n"
    "SYSTEM file is given): DIR/report.md with its figures and the data file\n"
    "behind every figure. Prints the report's path.\n\n"
    "  -o, --output DIR    report directory (default " REPORT_DEFAULT_DIR ");\n"
    "                      replaced as a whole, only if it is empty or an\n"
    "                      earlier report\n"
    "  --modes N           modes per truncated model, 1..40 (default 4)\n"
    "  --angle RAD         slew angle of the maneuver (default 0.5)\n"
    "  --duration T        maneuver duration in s (default: the time window\n"
    "                      of slew step, two periods of the slowest pole)\n"
    "  --figures svg|png   figure format (default svg)\n"
    "  --measured FILE.csv a measured frequency response (w,re,im or\n"
    "                      f_hz,mag_db,phase_deg) overlaid on the Bode\n"
    "                      figure of --measured-signal hub|tip (default\n"
    "                      hub)\n"
    "  --fit NAME[,NAME..] keys fitted to it (as slew fit --free), the\n"
    "                      fitted values beside the nominal ones\n"
    "  -h, --help          this text\n";

static void report_free(report *r)
{
    slew_report_results_free(&r->m.res);
    slew_fit_file_free(&r->measured);
    slew_outdir_abort(r->outdir);
    free((char *)r->m.dir);
    free(r);
}

/* The option callbacks of parse_args. */
static int figures_option(const cli_opt *o, const char *cmd, const char *text)
{
    static const char *const formats[] = {"svg", "png", NULL};
    static const char *const exts[] = {".svg", ".png"};
    int k = cli_word(text, formats);
    (void)cmd;
    if (k < 0)
        return cli_error("report: --figures: unknown format '%s' "
                         "(expected svg|png)",
                         text);
    ((report *)o->target)->m.fig_ext = exts[k];
    return 0;
}

static int measured_option(const cli_opt *o, const char *cmd,
                           const char *text)
{
    report *r = o->target;
    (void)cmd;
    r->m.measured_path = text;
    return cli_claim("report", "--measured", text);
}

static int signal_option(const cli_opt *o, const char *cmd, const char *text)
{
    report *r = o->target;
    (void)cmd;
    if (strcmp(text, "hub") && strcmp(text, "tip"))
        return cli_error("report: --measured-signal: '%s' is not hub "
                         "or tip (the report's Bode figures)", text);
    r->opt.measured_out = *text == 'h' ? SLEW_OUT_HUB_ANGLE
                                       : SLEW_OUT_TIP_ANGLE;
    return 0;
}

static int fit_option(const cli_opt *o, const char *cmd, const char *text)
{
    report *r = o->target;
    (void)cmd;
    char msg[256];
    if (slew_system_keys_parse(text, SLEW_FIT_MAX_FREE, r->fit_keys, &r->nfit,
                               r->fit_names, msg, sizeof msg) != SLEW_OK)
        return cli_error("report: --fit: %s", msg), -1;
    for (size_t i = 0; i < r->nfit; i++)
        r->fit_name[i] = r->fit_names[i];
    r->opt.fit_keys = r->fit_keys;
    r->opt.nfit = r->nfit;
    r->opt.fit_names = r->fit_name;
    return 0;
}

static int parse_args(report *r, int argc, char **argv)
{
    const char *dir = REPORT_DEFAULT_DIR;
    cli_opt opts[] = {
        CLI_OPT_OUT(&dir),
        CLI_SIZE("modes", 0, &r->opt.modes, 1, SLEW_REPORT_MAX_MODES),
        CLI_DOUBLE("angle", 0, &r->opt.angle, 0, 100, CLI_LO_OPEN),
        CLI_DOUBLE("duration", 0, &r->opt.duration, 0, 1e6, CLI_LO_OPEN),
        CLI_CUSTOM("figures", 0, r, figures_option),
        CLI_CUSTOM("measured", 0, r, measured_option),
        CLI_CUSTOM("measured-signal", 0, r, signal_option),
        CLI_CUSTOM("fit", 0, r, fit_option), {0}};
    int parsed = cli_parse(argc, argv, opts, help);
    if (parsed != CLI_OPT_TAKEN)
        return parsed == CLI_OPT_HELP ? -1 : CLI_EXIT_USAGE;
    if (optind < argc)
        r->m.system_path = argv[optind++];
    if (optind < argc)
        return cli_error("report: unexpected argument '%s' (one SYSTEM file "
                         "at most)",
                         argv[optind]);
    if (r->nfit && !r->m.measured_path)
        return cli_error("report: --fit: give the measurement (--measured "
                         "FILE.csv)");
    if (!*dir)
        return cli_error("report: -o: empty directory name");
    char *d = strdup(dir);
    if (!d)
        return cli_error("report: out of memory");
    /* "out/report/" and "out/report" are the same directory; the
     * temporary sibling needs the name without the slash. */
    size_t l = strlen(d);
    while (l > 1 && d[l - 1] == '/')
        d[--l] = '\0';
    r->m.dir = d;
    if (strcmp(d, "/") == 0 || strcmp(d, ".") == 0 || strcmp(d, "..") == 0)
        return cli_error("report: -o '%s': give a directory of its own", dir);
    return 0;
}

/* The computes' progress, the first 70 % of the report's. */
static void compute_progress(double fraction, void *ctx)
{
    (void)ctx;
    cli_progress("report", 0.7 * fraction);
}

/* --measured as the compute's option. */
static int read_measured(report *r)
{
    char msg[1024];
    slew_status st = slew_fit_read_frf(r->m.measured_path, &r->measured, msg,
                                       sizeof msg);
    if (st != SLEW_OK)
        return st == SLEW_ERR_NOMEM ? cli_fail(st, "report: %s", msg)
                                    : cli_error("%s", msg);
    r->opt.measured_n = r->measured->n;
    r->opt.measured_w = r->measured->x;
    r->opt.measured_H = r->measured->H;
    return 0;
}

int cmd_report(int argc, char **argv)
{
    report *r = calloc(1, sizeof *r);
    if (!r)
        return cli_error("report: out of memory");
    r->m.argc = argc;
    r->m.argv = argv;
    r->m.fig_ext = ".svg";
    slew_report_defaults(&r->opt);
    slew_system sys;
    slew_analysis_settings set;
    slew_detail d;
    slew_status st;
    char msg[1024];
    int rc = parse_args(r, argc, argv);
    if (rc == 0 && cli_load_system(r->m.system_path, &sys) != 0)
        rc = CLI_EXIT_USAGE;
    if (rc == 0 && r->m.measured_path)
        rc = read_measured(r);
    if (rc == 0 && !(r->outdir = slew_outdir_open(r->m.dir, msg, sizeof msg)))
        rc = cli_error("report: %s", msg);
    if (rc != 0)
        goto done;
    cli_progress("report", 0);
    slew_analysis_defaults(&set);
    set.progress = compute_progress;
    st = slew_analysis_report(&sys, &r->opt, &set, &r->m.res, &d);
    if (st != SLEW_OK) {
        rc = cli_fail(st, "report: %s", d.text);
        goto done;
    }
    slew_write_report_data(&r->m, r->outdir);
    report_figures(r);
    slew_report_count_figures(&r->m);
    rc = CLI_EXIT_FAIL;
    if (slew_write_report_markdown(&r->m, r->outdir, msg, sizeof msg) !=
        SLEW_OK) {
        cli_error("report: %s", msg);
        goto done;
    }
    st = slew_outdir_commit(r->outdir, msg, sizeof msg);
    r->outdir = NULL;
    if (st != SLEW_OK || *msg)
        cli_error("report: %s", msg);
    if (st != SLEW_OK)
        goto done;
    cli_progress("report", 1);
    /* One line however many parts failed: report.md says what each is. */
    if (r->m.nwarn == 1)
        fprintf(stderr, "slew: report: %s\n", r->m.first_warn);
    else if (r->m.nwarn > 1)
        fprintf(stderr,
                "slew: report: %zu parts failed (see %s/report.md); the "
                "first: %s\n",
                r->m.nwarn, r->m.dir, r->m.first_warn);
    printf("%s/report.md\n", r->m.dir);
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
done:
    report_free(r);
    return rc < 0 ? CLI_EXIT_OK : rc;
}
