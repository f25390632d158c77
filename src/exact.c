/* Placeholder: the exact closed-loop solution lands here (issue 4). */
#include "slew.h"

slew_status slew_exact_poles(const slew_system *sys, size_t n,
                             slew_pole *poles, size_t *counted)
{
    (void)sys;
    (void)n;
    (void)poles;
    (void)counted;
    return SLEW_ERR_UNSUPPORTED;
}

slew_status slew_exact_freqresp(const slew_system *sys, slew_output out,
                                const double *w, size_t n, double complex *H)
{
    (void)sys;
    (void)out;
    (void)w;
    (void)n;
    (void)H;
    return SLEW_ERR_UNSUPPORTED;
}
