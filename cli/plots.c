/* The plots of the dynamics commands (bode, compare, step): a gnuplot
 * script with the data inline, from a library result, through cli_plot_*.
 * What to plot is computed by the library; these only draw it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

int cli_plot_freqresp(const char *path, const slew_freqresp *r, int hz)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    double f = hz ? SLEW_HZ(1.0) : 1.0;
    fputs("$d << EOD\n", gp);
    for (size_t i = 0; i < r->n; i++) {
        fprintf(gp, "%.10g", r->w[i] * f);
        for (size_t j = 0; j < r->nseries; j++)
            fprintf(gp, " %.8g %.8g", r->series[j].mag_db[i],
                    r->series[j].phase_deg[i]);
        fputc('\n', gp);
    }
    fputs("EOD\n", gp);
    char title[160];
    snprintf(title, sizeof title, "Frequency response: %s [%s] per unit "
             "theta_{ref}", slew_output_short_name(r->out),
             slew_output_unit(r->out));
    fputs("set multiplot layout 2,1 title ", gp);
    cli_plot_quote(gp, title);
    fprintf(gp, "\nset logscale x\nset format x '10^{%%L}'\nset key outside "
                "right\nset ylabel 'magnitude [dB]'\nunset xlabel\n"
                "set lmargin 12\nset rmargin 22\nset autoscale xfix\n");
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 1)
            fprintf(gp, "set ylabel 'phase [deg] (unwrapped)'\nset xlabel "
                        "'frequency [%s]'\n", hz ? "Hz" : "rad/s");
        fputs("plot ", gp);
        for (size_t j = 0; j < r->nseries; j++) {
            const slew_freqresp_series *sr = &r->series[j];
            int exact = sr->choice.exact;
            fprintf(gp, "%s$d using 1:%zu with lines lw %s dt %zu lc rgb '%s' "
                        "title ", j ? ", " : "", 2 + 2 * j + (size_t)panel,
                    exact ? "3" : "2", exact ? (size_t)1 : j + 1,
                    exact ? "black" : cli_plot_colour(sr->choice.kind));
            cli_plot_quote(gp, sr->label);
        }
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    return cli_plot_close(&pl);
}

int cli_plot_compare(const char *path, const slew_compare *c)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    fputs("set title 'Worst relative pole error against the exact closed "
          "loop'\nset xlabel 'basis modes N'\nset ylabel 'max_i |p - p_i| / "
          "|p_i| over the first N exact poles'\nset logscale y\nset format y "
          "'10^{%L}'\nset key outside right\nset xtics 1\n",
          gp);
    /* one data block per model */
    size_t nblock = 0;
    const char *names[16];
    slew_model_kind kinds[16];
    for (size_t i = 0; i < c->nrows; i++) {
        const char *nm = slew_model_name(c->rows[i].kind);
        if (i == 0 || strcmp(nm, slew_model_name(c->rows[i - 1].kind)) != 0) {
            if (nblock)
                fputs("EOD\n", gp);
            if (nblock == 16)
                break;
            names[nblock] = nm;
            kinds[nblock] = c->rows[i].kind;
            fprintf(gp, "$m%zu << EOD\n", nblock++);
        }
        slew_verdict v;
        slew_compare_verdict(&c->rows[i], NULL, &v);
        if (c->rows[i].npoles && v.worst > 0)
            fprintf(gp, "%zu %.6g\n", c->rows[i].modes, fmax(v.worst, 1e-16));
    }
    if (nblock)
        fputs("EOD\n", gp);
    fputs("plot 0.01 with lines dt 2 lc rgb 'gray' title '1%'", gp);
    for (size_t b = 0; b < nblock; b++) {
        fprintf(gp, ", $m%zu using 1:2 with linespoints lw 2 lc rgb '%s' "
                    "title ", b, cli_plot_colour(kinds[b]));
        cli_plot_quote(gp, names[b]);
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
}

int cli_plot_map(const char *path, const slew_map *m)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    FILE *gp = pl.gp;
    char title[160];
    snprintf(title, sizeof title,
             "First two closed-loop poles against the exact solution (%zu "
             "modes, j = %.3g, b = %.3g)", m->modes, m->hub_inertia_nd,
             m->damping_nd);
    fputs("set title ", gp);
    cli_plot_quote(gp, title);
    fputs("\nset xlabel 'kL/EI'\nset ylabel 'worst relative error of poles 1 "
          "and 2'\nset logscale xy\nset format x '10^{%L}'\nset format y "
          "'10^{%L}'\nset key outside right\nset yrange [1e-12:10]\n"
          "set arrow from first 1, graph 0 to first 1, graph 1 nohead dt 2 "
          "lw 1.5 lc rgb 'gray40' front\n"
          "set arrow from first 10, graph 0 to first 10, graph 1 nohead dt 2 "
          "lw 1.5 lc rgb 'gray40' front\n"
          "set label 'case 3' at graph 0.02, graph 0.95\n"
          "set label 'case 2' at 1.3, graph 0.95\nset label 'case 1' at 13, "
          "graph 0.95\n",
          gp);
    for (size_t j = 0; j < m->nk; j++) {
        fprintf(gp, "$m%zu << EOD\n", j);
        for (size_t i = 0; i < m->np; i++) {
            double x = m->err[j * m->np + i];
            if (isfinite(x))
                fprintf(gp, "%.8g %.6g\n", m->ratio[i], fmax(x, 1e-12));
            else
                fputs("\n", gp); /* gap where the model cannot be built */
        }
        fputs("EOD\n", gp);
    }
    fputs("plot 0.01 with lines dt 2 lc rgb 'black' title '1%'", gp);
    for (size_t j = 0; j < m->nk; j++) {
        fprintf(gp, ", $m%zu using 1:2 with linespoints pt %zu lw 2 lc rgb "
                    "'%s' title ", j, j + 4, cli_plot_colour(m->kinds[j]));
        cli_plot_quote(gp, slew_model_name(m->kinds[j]));
    }
    fputc('\n', gp);
    return cli_plot_close(&pl);
}


/* Rows per model in a plot: PLOT_POINTS, fewer for many models, so that
 * the plot's 4 curves a model stay within CLI_PLOT_MAX_POINTS in all. */
#define PLOT_POINTS 4000

int cli_plot_time(const char *path, const slew_time_response *r)
{
    cli_plot pl;
    if (cli_plot_open(&pl, path) != 0)
        return -1;
    size_t rows = CLI_PLOT_MAX_POINTS / (4 * r->nseries);
    if (rows > PLOT_POINTS)
        rows = PLOT_POINTS;
    size_t stride = (r->samples + rows - 1) / rows;
    if (!stride)
        stride = 1;
    for (size_t i = 0; i < r->nseries; i++) {
        const slew_time_series *sr = &r->series[i];
        fprintf(pl.gp, "$m%zu << EOD\n", i);
        for (size_t k = 0; k < r->samples; k += stride) {
            const double *y = sr->y + k * SLEW_OUT_COUNT;
            fprintf(pl.gp, "%.10g %.10g %.10g %.10g %.10g\n", r->t[k],
                    sr->u[k], y[SLEW_OUT_HUB_ANGLE],
                    1e3 * y[SLEW_OUT_TIP_DEFLECTION], y[SLEW_OUT_VOLTAGE]);
        }
        fputs("EOD\n", pl.gp);
    }
    const slew_profile *p = &r->profile;
    const int closed = r->series[0].closed_loop;
    fprintf(pl.gp, "set multiplot layout 3,1 title ");
    char title[256];
    snprintf(title, sizeof title, "Slew maneuver: %s profile, %s %g %s%s",
             slew_profile_name(p->kind), closed ? "angle" : "torque",
             p->angle, closed ? "rad" : "N m",
             stride > 1 ? " (plot thinned)" : "");
    cli_plot_quote(pl.gp, title);
    fputs("\nset key outside right top\nset lmargin 12\nset rmargin 28\n"
          "set autoscale xfix\n",
          pl.gp);
    const char *ylab[3] = {closed ? "angle [rad]" : "hub angle [rad]",
                           "tip deflection [mm]", "voltage [V]"};
    for (int panel = 0; panel < 3; panel++) {
        fputs("set ylabel ", pl.gp);
        cli_plot_quote(pl.gp, ylab[panel]);
        fputs(panel == 2 ? "\nset xlabel \"time t [s]\"\n"
                         : "\nunset xlabel\n",
              pl.gp);
        fputs("plot ", pl.gp);
        for (size_t i = 0; i < r->nseries; i++) {
            char key[80];
            snprintf(key, sizeof key, "%s hub angle", r->series[i].name);
            fprintf(pl.gp, "%s$m%zu using 1:%d with lines lw 2 title ",
                    i ? ", " : "", i, 3 + panel);
            cli_plot_quote(pl.gp, panel == 0 ? key : r->series[i].name);
        }
        if (panel == 0 && closed)
            fputs(", $m0 using 1:2 with lines dt 2 lc rgb 'black' title "
                  "\"reference theta_{ref}\"",
                  pl.gp);
        fputc('\n', pl.gp);
    }
    fputs("unset multiplot\n", pl.gp);
    return cli_plot_close(&pl);
}

