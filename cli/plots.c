/* The plots of the dynamics commands (bode, compare, step): the gnuplot
 * scripts of libslew_io (slew_plot_*) run through cli_plot_*. */
#include "cli.h"

int cli_plot_with(const char *path, cli_plot_draw draw, const void *result)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    (void)draw(pl.gp, result); /* a failed write is gnuplot's failure */
    return cli_plot_close(&pl);
}

typedef struct {
    const slew_freqresp *r;
    int hz;
} freqresp_plot;

static slew_status draw_freqresp(FILE *gp, const void *p)
{
    const freqresp_plot *f = p;
    return slew_plot_freqresp(gp, f->r, f->hz);
}
static slew_status draw_compare(FILE *gp, const void *c)
{
    return slew_plot_compare(gp, c);
}
static slew_status draw_map(FILE *gp, const void *m)
{
    return slew_plot_map(gp, m);
}
static slew_status draw_time(FILE *gp, const void *r)
{
    return slew_plot_time(gp, r);
}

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
