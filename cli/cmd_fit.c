/* slew fit: calibration of a system file to a measured frequency response
 * (the exact model) or time record (slew_fit.h). Parse -> fit -> write:
 * the result to standard output, the fitted system file to -o, the plot
 * to --plot. */
#include <string.h>

#include "cli.h"
#include "slew_fit.h"
#include "slew_sweep.h"

static const char *help =
    "usage: slew fit START.ini (--frf FILE.csv | --response FILE.csv)\n"
    "                [--signal hub|tip|tipdef|strain|...] --free NAME[,NAME...]\n"
    "                [--weights relative|absolute] [--format table|json]\n"
    "                [-o FITTED.ini] [--plot FILE.svg|.png]\n"
    "                [--profile P] [--angle RAD] [--duration T] [--modes N]\n"
    "\n"
    "Fits the keys NAME of the system file START.ini (section.key or the bare\n"
    "key where unique: EI, Kp, cv, hub.inertia, payload.mass,\n"
    "shaft.stiffness, beam.kelvin_voigt, ...) to a measurement, by nonlinear\n"
    "least squares (GSL's Levenberg-Marquardt, log-scaled keys), starting\n"
    "from the file's values; prints the fitted values, their standard\n"
    "errors, the correlation matrix and any combination the data cannot\n"
    "identify.\n"
    "  --frf FILE.csv       a frequency response per unit theta_ref of the\n"
    "                       exact distributed model: header w,re,im (rad/s)\n"
    "                       or f_hz,mag_db,phase_deg\n"
    "  --response FILE.csv  a time record t,<signal> of the profile below,\n"
    "                       fitted with the exact model (the servo model at\n"
    "                       --modes modes, default 24, where it refuses the\n"
    "                       system: Kp = 0, modal_damping)\n"
    "  --signal S           the measured output (default hub): hub, tip,\n"
    "                       tipdef, voltage, current, torque, root, moment,\n"
    "                       strain, tipacc, payload\n"
    "  --free LIST          the keys to fit (1 to 8)\n"
    "  --weights W          relative (default): complex error relative to\n"
    "                       the measured |H|; absolute: relative to max |H|\n"
    "  --profile P, --angle A, --duration T\n"
    "                       the reference of --response (default a 1 rad\n"
    "                       step)\n"
    "  -o, --output FILE    START.ini with the fitted values replaced\n"
    "                       (comments and order kept)\n"
    "  --plot FILE          measured, start and fitted response\n"
    CLI_FORMAT_HELP
    "  -h, --help           this text\n";

CLI_WRITER(write_fit, slew_write_fit, slew_fit)

/* The fitted system file: refused when a combination is unidentifiable
 * (its values along it are arbitrary). */
static int write_fitted(const char *out, const char *start,
                        const slew_fit *f)
{
    if (f->nunidentifiable) {
        cli_error("fit: -o %s: not written: the fit has an unidentifiable "
                  "combination (fix one of its keys)", out);
        return -1;
    }
    cli_file cf;
    if (cli_file_open(&cf, out) != 0)
        return -1;
    char msg[512];
    slew_status st = slew_fit_update_ini(cf.fp, start, f, msg, sizeof msg);
    if (st != SLEW_OK) {
        cli_file_discard(&cf);
        cli_fail(st, "fit: %s", msg);
        return -1;
    }
    return cli_file_close(&cf);
}

/* The measurement, the fit's curves on its grid, and their plot. */
typedef struct {
    const slew_fit *f;
    const slew_fit_file *m;
    const slew_fit_curves *c;
} fit_plot;

static slew_status draw_fit(FILE *gp, const void *p)
{
    const fit_plot *d = p;
    const slew_fit_file *m = d->m;
    return d->f->time_domain
               ? slew_plot_fit_time(gp, d->f, m->x, m->n, m->y, d->c->y_start,
                                    d->c->y_fitted)
               : slew_plot_fit(gp, d->f, m->x, m->n, m->H, d->c->H_start,
                               d->c->H_fitted);
}

static int plot_fit(const char *path, const slew_fit *f,
                    const slew_fit_file *m, const slew_fit_frf_data *frf,
                    const slew_fit_time_data *rec, const slew_fit_settings *set)
{
    slew_fit_curves *c = NULL;
    slew_detail detail;
    slew_status st = slew_fit_curves_compute(f, frf, rec, set, &c, &detail);
    int rc = st != SLEW_OK
                 ? (cli_analysis_fail("fit: --plot", st, &detail), -1)
                 : cli_plot_with(path, draw_fit, &(fit_plot){f, m, c});
    slew_fit_curves_free(&c);
    return rc;
}

/* The option callbacks of cmd_fit. */
static int measured_option(const cli_opt *o, const char *cmd,
                           const char *text)
{
    const char **measured = o->target;
    if (measured[0] || measured[1])
        return cli_error("fit: give one of --frf and --response, once");
    measured[strcmp(o->name, "frf") == 0 ? 0 : 1] = text;
    return cli_claim(cmd, strcmp(o->name, "frf") == 0 ? "--frf" : "--response",
                     text);
}

static int signal_option(const cli_opt *o, const char *cmd, const char *text)
{
    (void)cmd;
    if (slew_output_parse(text, o->target) == SLEW_OK)
        return 0;
    return cli_error("fit: --signal: unknown signal '%s' (expected hub, tip, "
                     "tipdef, voltage, current, torque, root, moment, strain, "
                     "tipacc or payload)",
                     text);
}

typedef struct {
    size_t *keys, *n;
    char (*names)[SLEW_SYSTEM_KEY_SPELLING];
} fit_free;

static int free_option(const cli_opt *o, const char *cmd, const char *text)
{
    const fit_free *f = o->target;
    (void)cmd;
    char msg[256];
    if (slew_system_keys_parse(text, SLEW_FIT_MAX_FREE, f->keys, f->n,
                               f->names, msg, sizeof msg) != SLEW_OK)
        return cli_error("fit: --free: %s", msg);
    return 0;
}

static int weights_option(const cli_opt *o, const char *cmd, const char *text)
{
    static const char *const kinds[] = {"relative", "absolute", NULL};
    int k = cli_word(text, kinds); /* in slew_fit_weighting's order */
    (void)cmd;
    if (k < 0)
        return cli_error("fit: --weights: unknown weighting '%s' (expected "
                         "relative or absolute)",
                         text);
    *(slew_fit_weighting *)o->target = (slew_fit_weighting)k;
    return 0;
}

int cmd_fit(int argc, char **argv)
{
    const char *out = NULL, *path = NULL, *plot = NULL;
    const char *measured[2] = {NULL, NULL}; /* --frf, --response */
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_fit_settings set;
    slew_fit_defaults(&set);
    slew_profile prof = {SLEW_PROFILE_STEP, 1.0, 1.0};
    size_t keys[SLEW_FIT_MAX_FREE], nkeys = 0;
    char names[SLEW_FIT_MAX_FREE][SLEW_SYSTEM_KEY_SPELLING];
    fit_free free_keys = {keys, &nkeys, names};
    int rc = CLI_EXIT_USAGE;
    slew_fit_file *data = NULL;
    slew_fit *fit = NULL;
    cli_opt opts[] = {
        CLI_CUSTOM("frf", 'F', measured, measured_option),
        CLI_CUSTOM("response", 'R', measured, measured_option),
        CLI_CUSTOM("signal", 'S', &set.output, signal_option),
        CLI_CUSTOM("free", 'x', &free_keys, free_option),
        CLI_CUSTOM("weights", 'w', &set.weighting, weights_option),
        {"profile", 'p', CLI_OPT_PROFILE, &prof.kind, .lo = 0},
        CLI_DOUBLE("angle", 'a', &prof.angle, -1e6, 1e6, 0),
        CLI_DOUBLE("duration", 'd', &prof.duration, 0, 1e7, CLI_LO_OPEN),
        CLI_SIZE("modes", 'n', &set.modes, 1, SLEW_MODEL_MAX_MODES),
        CLI_OPT_PLOTFILE(&plot, 'P'),
        CLI_OPT_FMT(&fmt, CLI_FMT_TABLE | CLI_FMT_JSON, 'f'),
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse(argc, argv, opts, help);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    const char *frf = measured[0], *resp = measured[1];
    int have_duration = cli_seen(opts, "duration");
    if (cli_system_operand(argc, argv, &path) != 0)
        goto done;
    if (!path) {
        cli_error("fit: give the START.ini system file");
        goto done;
    }
    if (!frf && !resp) {
        cli_error("fit: give the measurement: --frf FILE.csv or --response "
                  "FILE.csv");
        goto done;
    }
    if (nkeys == 0) {
        cli_error("fit: give the keys to fit: --free NAME[,NAME...]");
        goto done;
    }
    if (frf && have_duration) {
        cli_error("fit: --duration: for --response only");
        goto done;
    }
    slew_system start;
    if (cli_load_system_plotted(plot, path, &start) != 0)
        goto done;
    char msg[512];
    slew_status st = frf ? slew_fit_read_frf(frf, &data, msg, sizeof msg)
                         : slew_fit_read_time(resp, &data, msg, sizeof msg);
    if (st != SLEW_OK) {
        rc = st == SLEW_ERR_NOMEM ? cli_fail(st, "fit: %s", msg)
                                  : cli_error("%s", msg);
        goto done;
    }
    slew_detail detail;
    const slew_fit_frf_data fd = {data->n, data->x, data->H};
    const slew_fit_time_data td = {data->n, data->x, data->y, prof};
    st = frf ? slew_fit_frf(&start, keys, nkeys, &fd, &set, &fit, &detail)
             : slew_fit_time(&start, keys, nkeys, &td, &set, &fit, &detail);
    if (st != SLEW_OK) {
        rc = cli_analysis_fail(argv[0], st, &detail);
        goto done;
    }
    for (size_t j = 0; j < nkeys; j++)
        memcpy(fit->params[j].name, names[j], sizeof names[j]);
    /* the files first: a failure there must not leave a result printed */
    rc = CLI_EXIT_FAIL;
    if (plot && plot_fit(plot, fit, data, &fd, &td, &set) != 0)
        goto done;
    if (out && write_fitted(out, path, fit) != 0)
        goto done;
    rc = cli_write(NULL, write_fit, fit,
                   fmt == CLI_FMT_DEFAULT ? CLI_FMT_TABLE : fmt, argv[0]);
    if (rc == CLI_EXIT_OK && !fit->converged)
        fprintf(stderr, "slew: fit: warning: the solver stopped after %zu "
                        "iterations without converging\n", fit->iterations);
done:
    slew_fit_free(&fit);
    slew_fit_file_free(&data);
    return rc;
}
