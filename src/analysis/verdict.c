/* The verdict of a compare row: an enum and the numbers behind it (the
 * words are in src/io/write_compare.c). */
#include <math.h>

#include "analysis_internal.h"

void slew_compare_verdict(const slew_compare_row *r,
                          const slew_analysis_settings *s_in, slew_verdict *v)
{
    slew_analysis_settings tmp;
    const slew_analysis_settings *s = slew_settings_or_default_(s_in, &tmp);
    *v = (slew_verdict){SLEW_VERDICT_UNBUILT, SLEW_RESPONSE_OPEN_LOOP, 0, 0,
                        NAN, 0, 0};
    if (r->status != SLEW_OK)
        return;
    for (size_t i = 0; i < r->npoles; i++) {
        if (r->pole_rel_errors[i] > v->worst) {
            v->worst = r->pole_rel_errors[i];
            v->worst_pole = i;
        }
        if (i < 2)
            v->first_two = fmax(v->first_two, r->pole_rel_errors[i]);
    }
    if (r->npoles && r->exact_wn)
        v->worst_wn = r->exact_wn[v->worst_pole];
    v->response = r->undamped_at > 0      ? SLEW_RESPONSE_UNDAMPED
                  : isfinite(r->hub_error) ? SLEW_RESPONSE_COMPARED
                                           : SLEW_RESPONSE_OPEN_LOOP;
    v->static_off = r->hub_dc_error > s->verdict_tol;
    int resp_ok = isnan(r->hub_error) ||
                  (r->hub_error < s->response_tol &&
                   r->tip_error < s->response_tol && !v->static_off);
    if (v->worst < s->verdict_tol)
        v->kind = resp_ok ? SLEW_VERDICT_GOOD : SLEW_VERDICT_POLES_ONLY;
    else
        v->kind = v->first_two < s->verdict_tol ? SLEW_VERDICT_FIRST_TWO
                                                : SLEW_VERDICT_POOR;
}
