/* The data files of slew report (slew_write_report_data, slew_io.h): the
 * JSON behind each part, by the writers of `slew poles/bode/compare/step
 * --format json`, each an atomic slew_outfile in the report's temporary
 * directory, and the count of the parts that failed (in the order of
 * slew_analysis_report, so "the first" is the first computed). */
#include <stdlib.h>
#include <string.h>

#include "outfile_internal.h"
#include "slew_io.h"

static const slew_model_kind report_models[SLEW_REPORT_MODELS] =
    SLEW_REPORT_MODEL_KINDS;
static const char *const eig_file[SLEW_REPORT_NEIG] = SLEW_REPORT_EIGEN_FILES;

/* The result types of the parts with a data file, and the Markdown. */
typedef enum {
    DATA_NONE, /* the measured response and fit: drawn, no file */
    DATA_EIGEN,
    DATA_MODES,
    DATA_POLES,
    DATA_FREQRESP,
    DATA_COMPARE,
    DATA_MAP,
    DATA_TIME,
    DATA_LOCUS,
    DATA_FRICTION,
    DATA_MARKDOWN /* report.md: slew_write_report of the report */
} data_kind;

/* One part: its result (of kind; slot: the results' pointer to it, freed
 * when its file cannot be written), what a failed compute is called in
 * the line on stderr (NULL: the file's name), and its file. */
typedef struct {
    slew_report_part *part;
    const void *res;
    void *slot;
    data_kind kind;
    const char *what;
    char file[32];
} data_part;

static slew_status write_part(FILE *fp, data_kind k, const void *res,
                              const slew_analysis_settings *set)
{
    switch (k) {
    case DATA_MARKDOWN: return slew_write_report(fp, res);
    case DATA_EIGEN: return slew_write_eigen(fp, res, SLEW_FORMAT_JSON);
    case DATA_MODES: return slew_write_modes(fp, res, SLEW_FORMAT_JSON);
    case DATA_POLES: return slew_write_poles(fp, res, SLEW_FORMAT_JSON);
    case DATA_FREQRESP:
        return slew_write_freqresp(fp, res, SLEW_FORMAT_JSON, 0);
    case DATA_COMPARE:
        return slew_write_compare(fp, res, set, SLEW_FORMAT_JSON);
    case DATA_MAP: return slew_write_map(fp, res, SLEW_FORMAT_JSON);
    case DATA_TIME: return slew_write_time(fp, res, SLEW_FORMAT_JSON);
    case DATA_LOCUS: return slew_write_locus(fp, res, SLEW_FORMAT_JSON);
    case DATA_FRICTION:
        return slew_write_friction_map(fp, res, SLEW_FORMAT_JSON);
    case DATA_NONE: break;
    }
    return SLEW_ERR_ARG;
}

/* A part whose file could not be written is not shown. */
static void drop(data_kind k, void *res)
{
    switch (k) {
    case DATA_EIGEN: slew_eigen_table_free((slew_eigen_table **)res); break;
    case DATA_MODES: slew_mode_grid_free((slew_mode_grid **)res); break;
    case DATA_POLES: slew_poles_free((slew_poles **)res); break;
    case DATA_FREQRESP: slew_freqresp_free((slew_freqresp **)res); break;
    case DATA_COMPARE: slew_compare_free((slew_compare **)res); break;
    case DATA_MAP: slew_map_free((slew_map **)res); break;
    case DATA_TIME: slew_time_response_free((slew_time_response **)res); break;
    case DATA_LOCUS: slew_locus_free((slew_locus **)res); break;
    case DATA_FRICTION:
        slew_friction_map_free((slew_friction_map **)res);
        break;
    case DATA_NONE:
    case DATA_MARKDOWN: break;
    }
}

/* Writes part p's file into d. 0, or -1 with why (naming d's directory). */
static int write_file(slew_outdir *d, const data_part *p,
                      const slew_analysis_settings *set, char *why,
                      size_t len)
{
    char *path = slew_asprintf_("%s/%s", slew_outdir_tmp(d), p->file);
    if (!path)
        return slew_msg_(why, len, "out of memory");
    slew_outfile *f;
    FILE *fp = slew_outfile_open(path, &f, why, len);
    free(path);
    int rc = -1;
    if (fp) {
        slew_status st = write_part(fp, p->kind, p->res, set);
        /* report.md's write error is named by the commit (with errno) */
        if (st != SLEW_OK && p->kind != DATA_MARKDOWN) {
            slew_outfile_abort(f);
            slew_msg_(why, len, "cannot write %s: %s", p->file,
                      slew_status_str(st));
        } else {
            rc = slew_outfile_commit(f, why, len) == SLEW_OK ? 0 : -1;
        }
    }
    slew_outdir_untmp(d, why, len);
    return rc;
}

static void failed(slew_report *r, const char *what, const char *why)
{
    if (r->nwarn++ == 0)
        snprintf(r->first_warn, sizeof r->first_warn, "%s: %s", what, why);
}

slew_status slew_write_report_data(slew_report *r, slew_outdir *d)
{
    if (!r || !r->res || !d)
        return SLEW_ERR_ARG;
    slew_report_results *x = r->res;
    data_part parts[SLEW_REPORT_MODELS + SLEW_REPORT_NEIG + 11];
    size_t n = 0;
#define PART_(p, res_, k, what, ...)                                          \
    do {                                                                      \
        parts[n] = (data_part){&(p), res_, &(res_), k, what, ""};             \
        snprintf(parts[n].file, sizeof parts[n].file, __VA_ARGS__);           \
        n++;                                                                  \
    } while (0)
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        PART_(x->poles_part[m], x->poles[m], DATA_POLES, NULL,
              "poles-%s.json", slew_model_name(report_models[m]));
    PART_(x->exact_part, x->exact, DATA_POLES, NULL, "poles-exact.json");
    for (int e = 0; e < SLEW_REPORT_NEIG; e++)
        PART_(x->eig_part[e], x->eig[e], DATA_EIGEN, NULL, "%s", eig_file[e]);
    PART_(x->shapes_part, x->shapes, DATA_MODES, "mode shapes", "modes.json");
    PART_(x->bode_part[0], x->bode[0], DATA_FREQRESP, NULL, "bode-hub.json");
    PART_(x->bode_part[1], x->bode[1], DATA_FREQRESP, NULL, "bode-tip.json");
    /* no file: the exact response on the measured grid failed, or the fit */
    PART_(x->fit_part, x->fit, DATA_NONE,
          x->measured_n ? "fit" : "measured response", "-");
    PART_(x->compare_part, x->compare, DATA_COMPARE, NULL, "compare.json");
    PART_(x->map_part, x->map, DATA_MAP, NULL, "compare-map.json");
    PART_(x->step_part, x->step, DATA_TIME, NULL, "step.json");
    PART_(x->locus_part, x->locus, DATA_LOCUS, NULL, "locus.json");
    PART_(x->friction_part, x->friction, DATA_FRICTION, NULL,
          "friction-map.json");
#undef PART_
    for (size_t i = 0; i < n; i++) {
        const data_part *p = &parts[i];
        if (!p->part->ok) {
            if (*p->part->why) /* else: it does not apply */
                failed(r, p->what ? p->what : p->file, p->part->why);
            continue;
        }
        if (p->kind == DATA_NONE)
            continue;
        char why[sizeof p->part->why] = "";
        if (write_file(d, p, &x->set, why, sizeof why) != 0) {
            drop(p->kind, p->slot);
            p->part->ok = 0;
            snprintf(p->part->why, sizeof p->part->why, "%s",
                     *why ? why : "failed");
            failed(r, p->file, p->part->why);
        }
    }
    return SLEW_OK;
}

slew_status slew_write_report_markdown(const slew_report *r, slew_outdir *d,
                                       char *msg, size_t msglen)
{
    if (!r || !r->res || !d)
        return SLEW_ERR_ARG;
    slew_report_part unused;
    data_part p = {&unused, r, NULL, DATA_MARKDOWN, NULL, "report.md"};
    char why[sizeof unused.why] = "";
    if (write_file(d, &p, &r->res->set, why, sizeof why) == 0)
        return SLEW_OK;
    slew_msg_(msg, msglen, "%s", why);
    return SLEW_ERR_IO;
}

void slew_report_count_figures(slew_report *r)
{
    static const char *const fig_name[SLEW_REPORT_NFIG] =
        SLEW_REPORT_FIGURE_NAMES;
    for (int k = 0; r && r->res && k < SLEW_REPORT_NFIG; k++)
        if (!r->fig[k].ok && (k != SLEW_REPORT_FIG_FRICTION ||
                              r->res->sys.friction_static > 0)) {
            char what[48];
            snprintf(what, sizeof what, "%s figure", fig_name[k]);
            failed(r, what, r->fig[k].why);
        }
}
