/* The kL/EI map: where each model gets the first two exact poles right. */
#include <math.h>
#include <stdlib.h>

#include "analysis_internal.h"

void slew_map_free(slew_map **m)
{
    if (!m || !*m)
        return;
    free((*m)->ratio);
    free((*m)->err);
    free(*m);
    *m = NULL;
}

slew_status slew_analysis_map(const slew_system *sys,
                              const slew_model_kind *kinds, size_t nk,
                              size_t modes, const slew_analysis_settings *s_in,
                              slew_map **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out || !sys || !kinds || nk == 0 || nk > SLEW_FREQRESP_MAX_SERIES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    slew_analysis_settings tmp;
    const slew_analysis_settings *s;
    slew_derived d;
    slew_status st = slew_settings_checked_(s_in, &tmp, &s, sys, &d, detail);
    if (st != SLEW_OK)
        return st;
    if (!(sys->Kt > 0))
        return slew_detail_set_(detail, SLEW_ERR_ARG, "the map needs Kt > 0 "
                                "(kL/EI is swept through Kp)");
    for (size_t j = 0; j < nk; j++)
        if (slew_model_is_open_loop(kinds[j]))
            return slew_detail_set_(detail, SLEW_ERR_ARG, "the map sweeps the "
                                    "servo stiffness; '%s' is an open-loop "
                                    "model", slew_model_name(kinds[j]));
    size_t np = s->map_points;
    slew_map *m = calloc(1, sizeof *m);
    if (m) {
        m->ratio = malloc(np * sizeof *m->ratio);
        m->err = malloc(np * nk * sizeof *m->err);
    }
    if (!m || !m->ratio || !m->err) {
        slew_map_free(&m);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    m->nk = nk;
    m->np = np;
    m->modes = modes;
    m->tol = s->verdict_tol;
    m->hub_inertia_nd = d.hub_inertia_nd;
    m->damping_nd = d.damping_nd;
    for (size_t j = 0; j < nk; j++)
        m->kinds[j] = kinds[j];
    double from = s->map_from, to = s->map_to;
    for (size_t i = 0; i < np; i++) {
        m->ratio[i] = np == 1 ? from
                              : from * pow(to / from, (double)i / (double)(np - 1));
        for (size_t j = 0; j < nk; j++) {
            double e = NAN;
            st = slew_compare_first_two(sys, m->ratio[i], kinds[j], modes, &e);
            if (st == SLEW_ERR_ROOT_COUNT || st == SLEW_ERR_NOMEM ||
                st == SLEW_ERR_NOCONV) {
                slew_map_free(&m);
                return slew_detail_set_(detail, st, "kL/EI = %g, model %s: %s",
                                        from * pow(to / from, (double)i /
                                                   (double)(np > 1 ? np - 1 : 1)),
                                        slew_model_name(kinds[j]),
                                        slew_status_str(st));
            }
            m->err[j * np + i] = st == SLEW_OK ? e : NAN;
        }
        slew_analysis_report_progress(s, (double)(i + 1) / (double)np);
    }
    *out = m;
    return SLEW_OK;
}
