/* The plots of the dynamics commands (bode, compare, step): the gnuplot
 * scripts of libslew_io (slew_plot_*) drawn through cli_plot_with. */
#include "cli.h"

typedef struct {
    const slew_freqresp *r;
    int hz;
} freqresp_plot;

static slew_status draw_freqresp(FILE *gp, const void *p)
{
    const freqresp_plot *f = p;
    return slew_plot_freqresp(gp, f->r, f->hz);
}
CLI_DRAW(draw_compare, slew_plot_compare, slew_compare)
CLI_DRAW(draw_map, slew_plot_map, slew_map)
CLI_DRAW(draw_time, slew_plot_time, slew_time_response)

int cli_plot_freqresp(const char *path, const slew_freqresp *r, int hz)
{
    const freqresp_plot f = {r, hz};
    return cli_plot_with(path, draw_freqresp, &f);
}

int cli_plot_compare(const char *path, const slew_compare *c)
{
    return cli_plot_with(path, draw_compare, c);
}

int cli_plot_map(const char *path, const slew_map *m)
{
    return cli_plot_with(path, draw_map, m);
}

int cli_plot_time(const char *path, const slew_time_response *r)
{
    return cli_plot_with(path, draw_time, r);
}
