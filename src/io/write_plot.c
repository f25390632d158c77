/* gnuplot scripts of results (slew_plot_*, slew_io.h): the data inline,
 * every curve thinned to what a figure shows. What to plot is computed by
 * the analysis layer; these only draw it. Running gnuplot is the
 * caller's. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slew_io.h"
#include "write_internal.h"

void slew_gnuplot_string(FILE *gp, const char *s)
{
    fputc('"', gp);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', gp);
        fputc(*s, gp);
    }
    fputc('"', gp);
}

/* The colour of a model kind, the same in every plot of one result. */
static const char *model_colour(slew_model_kind k)
{
    static const char *c[] = {"#66a61e", "#e6ab02", "#1b9e77", "#d95f02",
                              "#7570b3", "#e7298a", "#a6761d"};
    return (size_t)k < sizeof c / sizeof c[0] ? c[k] : "#666666";
}

void slew_bode_begin_(FILE *gp, const char *what, slew_output out)
{
    char title[160];
    snprintf(title, sizeof title, "%s: %s [%s] per unit theta_{ref}", what,
             slew_output_short_name(out), slew_output_unit(out));
    fputs("set multiplot layout 2,1 title ", gp);
    slew_gnuplot_string(gp, title);
    fputs("\nset logscale x\nset format x '10^{%L}'\nset key outside right\n"
          "set ylabel 'magnitude [dB]'\nunset xlabel\nset lmargin 12\n"
          "set rmargin 22\nset autoscale xfix\n",
          gp);
}

void slew_bode_phase_panel_(FILE *gp, const char *freq_unit)
{
    fprintf(gp, "set ylabel 'phase [deg] (unwrapped)'\nset xlabel "
                "'frequency [%s]'\n", freq_unit);
}

slew_status slew_plot_freqresp(FILE *gp, const slew_freqresp *r, int hz)
{
    if (!gp || !r)
        return SLEW_ERR_ARG;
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
    slew_bode_begin_(gp, "Frequency response", r->out);
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 1)
            slew_bode_phase_panel_(gp, hz ? "Hz" : "rad/s");
        fputs("plot ", gp);
        for (size_t j = 0; j < r->nseries; j++) {
            const slew_freqresp_series *sr = &r->series[j];
            int exact = sr->choice.exact;
            fprintf(gp, "%s$d using 1:%zu with lines lw %s dt %zu lc rgb '%s' "
                        "title ", j ? ", " : "", 2 + 2 * j + (size_t)panel,
                    exact ? "3" : "2", exact ? (size_t)1 : j + 1,
                    exact ? "black" : model_colour(sr->choice.kind));
            slew_gnuplot_string(gp, sr->label);
        }
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    return slew_write_status_(gp);
}

slew_status slew_plot_compare(FILE *gp, const slew_compare *c)
{
    if (!gp || !c)
        return SLEW_ERR_ARG;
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
                    "title ", b, model_colour(kinds[b]));
        slew_gnuplot_string(gp, names[b]);
    }
    fputc('\n', gp);
    return slew_write_status_(gp);
}

slew_status slew_plot_map(FILE *gp, const slew_map *m)
{
    if (!gp || !m)
        return SLEW_ERR_ARG;
    char title[160];
    snprintf(title, sizeof title,
             "First two closed-loop poles against the exact solution (%zu "
             "modes, j = %.3g, b = %.3g)", m->modes, m->hub_inertia_nd,
             m->damping_nd);
    fputs("set title ", gp);
    slew_gnuplot_string(gp, title);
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
                    "'%s' title ", j, j + 4, model_colour(m->kinds[j]));
        slew_gnuplot_string(gp, slew_model_name(m->kinds[j]));
    }
    fputc('\n', gp);
    return slew_write_status_(gp);
}

/* Rows per model in a plot: PLOT_POINTS, fewer for many models, so that
 * the plot's 4 curves a model stay within SLEW_PLOT_MAX_POINTS in all. */
#define PLOT_POINTS 4000

slew_status slew_plot_time(FILE *gp, const slew_time_response *r)
{
    if (!gp || !r || !r->nseries || !r->samples)
        return SLEW_ERR_ARG;
    size_t rows = SLEW_PLOT_MAX_POINTS / (4 * r->nseries);
    if (rows > PLOT_POINTS)
        rows = PLOT_POINTS;
    size_t stride = (r->samples + rows - 1) / rows;
    if (!stride)
        stride = 1;
    for (size_t i = 0; i < r->nseries; i++) {
        const slew_time_series *sr = &r->series[i];
        fprintf(gp, "$m%zu << EOD\n", i);
        for (size_t k = 0; k < r->samples; k += stride) {
            const double *y = sr->y + k * SLEW_OUT_COUNT;
            fprintf(gp, "%.10g %.10g %.10g %.10g %.10g\n", r->t[k],
                    sr->u[k], y[SLEW_OUT_HUB_ANGLE],
                    1e3 * y[SLEW_OUT_TIP_DEFLECTION], y[SLEW_OUT_VOLTAGE]);
        }
        fputs("EOD\n", gp);
    }
    const slew_profile *p = &r->profile;
    const int closed = r->series[0].closed_loop;
    fprintf(gp, "set multiplot layout 3,1 title ");
    char title[256];
    snprintf(title, sizeof title, "Slew maneuver: %s profile, %s %g %s%s",
             slew_profile_name(p->kind), closed ? "angle" : "torque",
             p->angle, closed ? "rad" : "N m",
             stride > 1 ? " (plot thinned)" : "");
    slew_gnuplot_string(gp, title);
    fputs("\nset key outside right top\nset lmargin 12\nset rmargin 28\n"
          "set autoscale xfix\n",
          gp);
    const char *ylab[3] = {closed ? "angle [rad]" : "hub angle [rad]",
                           "tip deflection [mm]", "voltage [V]"};
    for (int panel = 0; panel < 3; panel++) {
        fputs("set ylabel ", gp);
        slew_gnuplot_string(gp, ylab[panel]);
        fputs(panel == 2 ? "\nset xlabel \"time t [s]\"\n"
                         : "\nunset xlabel\n",
              gp);
        fputs("plot ", gp);
        for (size_t i = 0; i < r->nseries; i++) {
            char key[80];
            snprintf(key, sizeof key, "%s hub angle", r->series[i].name);
            fprintf(gp, "%s$m%zu using 1:%d with lines lw 2 title ",
                    i ? ", " : "", i, 3 + panel);
            slew_gnuplot_string(gp, panel == 0 ? key : r->series[i].name);
        }
        if (panel == 0 && closed)
            fputs(", $m0 using 1:2 with lines dt 2 lc rgb 'black' title "
                  "\"reference theta_{ref}\"",
                  gp);
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
    return slew_write_status_(gp);
}


slew_status slew_plot_poles(FILE *gp, const slew_poles *poles)
{
    if (!gp || !poles)
        return SLEW_ERR_ARG;
    const slew_pole *p = poles->p;
    fputs("set title ", gp);
    char title[128];
    snprintf(title, sizeof title, "Poles of model %s", poles->model);
    slew_gnuplot_string(gp, title);
    fputs("\nset xlabel 'real part [rad/s]'\nset ylabel 'imaginary part "
          "[rad/s]'\nset key top left\nset xzeroaxis lt -1\nset yzeroaxis "
          "lt -1\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
          "$poles << EOD\n",
          gp);
    /* Both members of each pair, as a control engineer draws them. */
    for (size_t i = 0; i < poles->n; i++) {
        fprintf(gp, "%.17g %.17g\n", p[i].re, p[i].im);
        if (p[i].im > 0)
            fprintf(gp, "%.17g %.17g\n", p[i].re, -p[i].im);
    }
    fputs("EOD\nplot $poles using 1:2 with points pt 2 ps 2 lw 2 title "
          "'poles'\n",
          gp);
    return slew_write_status_(gp);
}


slew_status slew_plot_slope(FILE *gp, const slew_slope *s)
{
    if (!gp || !s)
        return SLEW_ERR_ARG;
    fputs("set encoding utf8\n$d << EOD\n", gp);
    for (size_t k = 0; k < s->n; k++)
        fprintf(gp, "%.10g %.10g %.10g\n", s->ratio[k], s->slope0[k],
                s->unit_tip[k]);
    fputs("EOD\n"
          "set title 'Hub slope of the first pinned/spring-free mode "
          "against the compliance ratio (paper Fig. 6)'\n"
          "set logscale x\nset format x '10^{%L}'\n"
          "set xlabel 'compliance ratio kL/EI (nondimensional)'\n"
          "set ylabel 'hub slope φ_1''(0) (nondimensional)'\n"
          "set key top right\nset yrange [0:*]\n"
          "plot $d using 1:2 with lines lw 2 title 'mass-normalized "
          "(∫ φ_1^2 dx/L = 1)', "
          "$d using 1:3 with lines lw 2 dt 2 title 'unit tip deflection "
          "(φ_1(L) = 1)', "
          "sqrt(3) with lines lc rgb 'gray' dt 3 title 'pinned limit "
          "sqrt(3)'\n",
          gp);
    return slew_write_status_(gp);
}


/* Curves of a mode plot: more are unreadable (the data keeps all). */
#define PLOT_MAX_CURVES ((size_t)10)

/* One curve's points: every stride-th of the grid and the last (xi = 1),
 * so that a plot of `curves` curves sends gnuplot at most
 * SLEW_PLOT_MAX_POINTS points. */
static void plot_curve(FILE *gp, const slew_mode_grid *g, size_t mode,
                       size_t curves)
{
    const size_t np = g->points, per = SLEW_PLOT_MAX_POINTS / curves;
    const size_t stride = (np + per - 3) / (per - 1); /* ceil((np-1)/(per-1)) */
    const double *x = g->has_si ? g->x : g->xi;
    const double *phi = (g->has_si ? g->phi_si : g->phi) + mode * np;
    for (size_t k = 0; k < np;
         k = k + 1 == np ? np : (k + stride < np ? k + stride : np - 1))
        fprintf(gp, "%.10g %.10g\n", x[k], phi[k]);
    fputs("e\n", gp);
}

/* Fig. 4: modes 1..3 for four ratios, one panel per mode. */
slew_status slew_plot_fig4(FILE *gp, slew_mode_grid *const g[SLEW_FIG4_RATIOS])
{
    if (!gp || !g)
        return SLEW_ERR_ARG;
    fputs("set multiplot layout 3,1 title 'Mass-normalized modes of the "
          "pinned/spring-free beam for varying compliance ratio kL/EI "
          "(paper Fig. 4)'\nset key outside right top\nset xrange [0:1]\n",
          gp);
    for (size_t i = 0; i < 3; i++) {
        fprintf(gp, "set title 'mode %zu'\nset ylabel 'phi_%zu(x/L) "
                    "(nondimensional)'\n%s\nplot ",
                i + 1, i + 1,
                i == 2 ? "set xlabel 'x/L, position along the beam "
                         "(nondimensional)'"
                       : "unset xlabel");
        for (int r = 0; r < SLEW_FIG4_RATIOS; r++)
            fprintf(gp, "%s'-' with lines lw 2 title 'kL/EI = %g, "
                        "a_%zuL = %.4f'",
                    r ? ", " : "", g[r]->bc.ratio, i + 1,
                    g[r]->modes[i].beta);
        fputc('\n', gp);
        for (int r = 0; r < SLEW_FIG4_RATIOS; r++)
            plot_curve(gp, g[r], i, 3 * SLEW_FIG4_RATIOS);
    }
    fputs("unset multiplot\n", gp);
    return slew_write_status_(gp);
}

slew_status slew_plot_modes(FILE *gp, const slew_mode_grid *g)
{
    if (!gp || !g || !g->n)
        return SLEW_ERR_ARG;
    const size_t n = g->n < PLOT_MAX_CURVES ? g->n : PLOT_MAX_CURVES;
    const slew_bc *bc = &g->bc;
    fputs("set title 'Mass-normalized mode shapes, ", gp);
    if (bc->kind == SLEW_BC_SPRING)
        fprintf(gp, "spring hub, kL/EI = %g, j = %g'\n", bc->ratio,
                bc->hub_inertia);
    else
        fprintf(gp, "%s hub'\n",
                bc->kind == SLEW_BC_CLAMPED ? "clamped" : "pinned");
    fprintf(gp, "%s\nset key outside right top\nplot ",
            g->has_si ? "set xlabel 'x, position along the beam [m]'\n"
                        "set ylabel 'phi_i(x) [1/sqrt(kg)]'"
                      : "set xlabel 'x/L, position along the beam "
                        "(nondimensional)'\nset ylabel 'phi_i(x/L) "
                        "(nondimensional)'\nset xrange [0:1]");
    for (size_t i = 0; i < n; i++)
        fprintf(gp, "%s'-' with lines lw 2 title 'mode %zu, a_{%zu}L = "
                      "%.4f'",
                i ? ", " : "", i + 1, i + 1, g->modes[i].beta);
    fputc('\n', gp);
    for (size_t i = 0; i < n; i++)
        plot_curve(gp, g, i, n);
    return slew_write_status_(gp);
}


/* ------------------------------------------------------------------ */
/* The figures of the report                                            */
/* ------------------------------------------------------------------ */

/* Columns of a figure a curve is thinned to: each keeps its first,
 * lowest, highest and last point (in their order), so the curve looks the
 * same at the figure's resolution (about 600 columns of pixels); fewer
 * when a figure has so many curves that together they would exceed
 * SLEW_PLOT_MAX_POINTS. */
#define COLUMNS ((size_t)600)
static size_t columns_for(size_t ncurves)
{
    size_t c = SLEW_PLOT_MAX_POINTS / (4 * (ncurves ? ncurves : 1));
    return c < COLUMNS ? c : COLUMNS;
}

static const char *const colour[] = {"#1f77b4", "#d62728", "#2ca02c",
                                     "#9467bd", "#ff7f0e", "#8c564b",
                                     "#e377c2", "#7f7f7f"};

/* x[i * xs], y[i * ys] for i < n as the data block $name, thinned over
 * columns of x (of log10 x when logx); points with a non-finite y break
 * the curve (an empty line). */
static void block(FILE *gp, const char *name, size_t n, const double *x,
                  size_t xs, const double *y, size_t ys, double yscale,
                  int logx, size_t columns)
{
    fprintf(gp, "$%s << EOD\n", name);
    double x0 = x[0], x1 = x[(n - 1) * xs];
    if (logx) {
        x0 = log10(x0);
        x1 = log10(x1);
    }
    double width = (x1 - x0) / (double)columns;
    size_t i = 0;
    while (i < n) {
        double yi = y[i * ys];
        if (!isfinite(yi)) {
            fputs("\n", gp);
            i++;
            continue;
        }
        /* One column: the points with x in it (always at least one). */
        double xi = logx ? log10(x[i * xs]) : x[i * xs];
        size_t end = i + 1;
        while (end < n && isfinite(y[end * ys]) && width > 0 &&
               (logx ? log10(x[end * xs]) : x[end * xs]) < xi + width)
            end++;
        size_t lo = i, hi = i;
        for (size_t k = i; k < end; k++) {
            if (y[k * ys] < y[lo * ys])
                lo = k;
            if (y[k * ys] > y[hi * ys])
                hi = k;
        }
        size_t keep[4] = {i, lo < hi ? lo : hi, lo < hi ? hi : lo, end - 1};
        for (int k = 0; k < 4; k++)
            if (k == 0 || keep[k] != keep[k - 1])
                fprintf(gp, "%.9g %.9g\n", x[keep[k] * xs],
                        yscale * y[keep[k] * ys]);
        i = end;
    }
    fputs("EOD\n", gp);
}

static void draw_modes(const slew_report *r, FILE *gp)
{
    const slew_mode_grid *g = r->res->shapes;
    fprintf(gp, "set title 'Mode shapes of the beam on the servo spring "
                "(kL/EI = %.4g, j = %.4g)'\n"
                "set xlabel 'ξ = x/L'\nset ylabel 'φ_i (mass-normalized)'\n"
                "set key outside right top\n",
            r->res->der.ratio, r->res->der.hub_inertia_nd);
    for (size_t i = 0; i < g->n; i++) {
        char name[48];
        snprintf(name, sizeof name, "m%zu", i + 1);
        block(gp, name, g->points, g->xi, 1, g->phi + i * g->points, 1, 1, 0,
              columns_for(g->n));
    }
    fputs("plot ", gp);
    for (size_t i = 0; i < g->n; i++)
        fprintf(gp, "%s$m%zu using 1:2 with lines lw 2 lc rgb '%s' title "
                    "'mode %zu (β = %.4g)'",
                i ? ", " : "", i + 1, colour[i % 8], i + 1,
                g->modes[i].beta);
    fputc('\n', gp);
}

/* The pole sets of the pole map (exact first) and their damping range. */
static size_t pole_sets(const slew_report *r, const slew_poles **sets,
                        double *zmin, double *zmax)
{
    size_t ns = 0;
    if (r->res->exact)
        sets[ns++] = r->res->exact;
    for (int m = 0; m < SLEW_REPORT_MODELS; m++)
        if (r->res->poles[m])
            sets[ns++] = r->res->poles[m];
    *zmin = INFINITY;
    *zmax = 0;
    for (size_t s = 0; s < ns; s++)
        for (size_t i = 0; i < sets[s]->n; i++) {
            *zmin = fmin(*zmin, sets[s]->p[i].zeta);
            *zmax = fmax(*zmax, sets[s]->p[i].zeta);
        }
    return ns;
}

/* Damping spans decades, so log ζ; a pole with (next to) no damping sits
 * on a floor line instead of vanishing from the plot. */
#define ZETA_FLOOR 1e-6

double slew_report_pole_floor(const slew_report *r)
{
    const slew_poles *sets[SLEW_REPORT_MODELS + 1];
    double zmin, zmax;
    pole_sets(r, sets, &zmin, &zmax);
    return zmin < ZETA_FLOOR ? ZETA_FLOOR : 0;
}

static void draw_poles(const slew_report *r, FILE *gp)
{
    const slew_poles *sets[SLEW_REPORT_MODELS + 1];
    double zmin, zmax;
    size_t ns = pole_sets(r, sets, &zmin, &zmax);
    double floor_z = zmin < ZETA_FLOOR ? ZETA_FLOOR : zmin / 2;
    fprintf(gp,
            "set title 'Closed-loop poles: exact and truncated models'\n"
            "set xlabel 'natural frequency f_n = |p|/2π [Hz]'\n"
            "set ylabel 'damping ratio ζ (1: overdamped, real pole)'\n"
            "set logscale xy\nset format y '10^{%%T}'\n"
            "set yrange [%.9g:%.9g]\nset key outside right top\n",
            floor_z / 1.5, zmax > 1 ? 1.5 * zmax : 1.5);
    if (zmin < ZETA_FLOOR)
        fprintf(gp,
                "set arrow from graph 0, first %.9g to graph 1, first %.9g "
                "nohead dt 3 lc rgb 'gray'\n"
                "set label 'ζ ≤ 10^{-6}' at graph 0.99, first %.9g right "
                "offset 0,0.7 textcolor rgb 'gray40'\n",
                floor_z, floor_z, floor_z);
    for (size_t s = 0; s < ns; s++) {
        fprintf(gp, "$p%zu << EOD\n", s);
        for (size_t i = 0; i < sets[s]->n; i++)
            fprintf(gp, "%.9g %.9g\n", SLEW_HZ(sets[s]->p[i].wn),
                    fmax(sets[s]->p[i].zeta, floor_z));
        fputs("EOD\n", gp);
    }
    static const char *const style[] = {
        "pt 6 ps 2.6 lw 2", "pt 2 ps 1.6 lw 2", "pt 1 ps 1.8 lw 2",
        "pt 8 ps 1.4 lw 2", "pt 4 ps 1.3 lw 2"};
    fputs("plot ", gp);
    for (size_t s = 0; s < ns; s++)
        fprintf(gp, "%s$p%zu using 1:2 with points %s lc rgb '%s' title "
                    "'%s'",
                s ? ", " : "", s, style[s % 5],
                sets[s]->exact ? "black" : colour[s % 8], sets[s]->model);
    fputc('\n', gp);
}

/* The measured response of a report on Bode figure k (hub 0, tip 1) as
 * the data block $meas (Hz, measured dB and deg, fitted dB and deg): its
 * phases shifted by whole turns to meet the exact curve's at its first
 * frequency. 0: none for this figure; 1: measured; 2: and fitted. */
static int measured_block(const slew_report *r, int k, FILE *gp)
{
    const slew_report_results *m = r->res;
    slew_output want = k == 0 ? SLEW_OUT_HUB_ANGLE : SLEW_OUT_TIP_ANGLE;
    size_t n = m->measured_n;
    const double *w = m->measured_w;
    if (!m->measured_exact || m->measured_out != want || n == 0)
        return 0;
    int fitted = m->measured_fitted != NULL;
    double *pol = malloc(6 * n * sizeof *pol);
    if (!pol)
        return 0;
    const double complex *H[3] = {m->measured_H, m->measured_exact,
                                  fitted ? m->measured_fitted : m->measured_H};
    for (int j = 0; j < 3; j++)
        slew_polar_unwrapped_(H[j], n, pol + 2 * j * n, pol + (2 * j + 1) * n);
    /* the turn: the exact curve of the figure at the nearest grid point */
    const slew_freqresp *b = m->bode[k];
    size_t near = 0;
    for (size_t i = 1; i < b->n; i++)
        if (fabs(log(b->w[i] / w[0])) < fabs(log(b->w[near] / w[0])))
            near = i;
    double turn = 360 * nearbyint((b->series[0].phase_deg[near] -
                                   pol[3 * n]) / 360);
    size_t stride = (2 * n + SLEW_PLOT_MAX_POINTS / 2 - 1) /
                    (SLEW_PLOT_MAX_POINTS / 2);
    fputs("$meas << EOD\n", gp);
    for (size_t i = 0; i < n; i++)
        if (i % stride == 0 || i + 1 == n)
            fprintf(gp, "%.10g %.8g %.8g %.8g %.8g\n", SLEW_HZ(w[i]), pol[i],
                    pol[n + i] + turn, pol[4 * n + i], pol[5 * n + i] + turn);
    fputs("EOD\n", gp);
    free(pol);
    return 1 + fitted;
}

static void draw_bode(const slew_report *r, int k, FILE *gp)
{
    const slew_freqresp *b = r->res->bode[k];
    double *hz = malloc(b->n * sizeof *hz);
    if (!hz) {
        fputs("print 'out of memory'\nexit status 1\n", gp);
        return;
    }
    for (size_t i = 0; i < b->n; i++)
        hz[i] = SLEW_HZ(b->w[i]);
    fprintf(gp,
            "set multiplot layout 2,1 title '%s per commanded angle θ_{ref}: "
            "exact closed loop and %zu-mode models'\n"
            "set logscale x\nset key outside right top\nset lmargin 12\n"
            "set rmargin 22\n",
            k == 0 ? "Hub angle" : "Tip angle", r->res->modes);
    for (size_t s = 0; s < b->nseries; s++) {
        char name[48];
        snprintf(name, sizeof name, "g%zu", s);
        block(gp, name, b->n, hz, 1, b->series[s].mag_db, 1, 1, 1,
              columns_for(2 * b->nseries));
        snprintf(name, sizeof name, "f%zu", s);
        block(gp, name, b->n, hz, 1, b->series[s].phase_deg, 1, 1, 1,
              columns_for(2 * b->nseries));
    }
    free(hz);
    int meas = measured_block(r, k, gp);
    for (int panel = 0; panel < 2; panel++) {
        fprintf(gp, "set ylabel '%s'\n%s", panel ? "phase [deg]" : "gain [dB]",
                panel ? "set xlabel 'frequency [Hz]'\nunset key\n"
                      : "unset xlabel\n");
        fputs("plot ", gp);
        for (size_t s = 0; s < b->nseries; s++) {
            int ex = b->series[s].choice.exact;
            fprintf(gp, "%s$%c%zu using 1:2 with lines %s lc rgb '%s' title "
                        "'%s'",
                    s ? ", " : "", panel ? 'f' : 'g', s,
                    ex ? "lw 4" : "lw 2 dt 2", ex ? "black" : colour[s % 8],
                    b->series[s].label);
        }
        if (meas)
            fprintf(gp, ", $meas using 1:%d with points pt 7 ps 0.5 lc rgb "
                        "'#444444' title 'measured'", 2 + panel);
        if (meas > 1)
            fprintf(gp, ", $meas using 1:%d with lines lw 2 lc rgb '#e7298a' "
                        "title 'exact, fitted'", 4 + panel);
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
}

static void draw_maneuver(const slew_report *r, FILE *gp)
{
    const slew_time_response *t = r->res->step;
    fprintf(gp,
            "set multiplot layout 3,1 title 'Cycloidal slew of %.3g rad in "
            "%.3g s'\nset lmargin 12\nset rmargin 18\n"
            "set key outside right top\nset xrange [0:%.9g]\n",
            t->profile.angle, t->profile.duration, t->t[t->samples - 1]);
    static const slew_output out[3] = {SLEW_OUT_HUB_ANGLE,
                                       SLEW_OUT_TIP_DEFLECTION,
                                       SLEW_OUT_VOLTAGE};
    static const double scale[3] = {1, 1000, 1};
    for (size_t s = 0; s < t->nseries; s++)
        for (int p = 0; p < 3; p++) {
            char name[48];
            snprintf(name, sizeof name, "s%zu_%d", s, p);
            block(gp, name, t->samples, t->t, 1,
                  t->series[s].y + out[p], SLEW_OUT_COUNT, scale[p], 0,
                  columns_for(3 * t->nseries + 1));
        }
    block(gp, "ref", t->samples, t->t, 1, t->series[0].u, 1, 1, 0,
          columns_for(3 * t->nseries + 1));
    static const char *const ylab[] = {"hub angle [rad]",
                                       "tip deflection [mm]", "voltage [V]"};
    /* The first model thick and solid, the others dashed on top of it:
     * where they agree, both stay visible. */
    static const char *const dash[] = {"lw 4", "lw 2 dt 2", "lw 2 dt 4"};
    for (int p = 0; p < 3; p++) {
        fprintf(gp, "set ylabel '%s'\n%s%s", ylab[p],
                p == 1 ? "unset key\n" : "",
                p == 2 ? "set xlabel 'time [s]'\nset format x '%g'\n"
                       : "unset xlabel\nset format x ''\n");
        fputs("plot ", gp);
        for (size_t s = 0; s < t->nseries; s++)
            fprintf(gp, "%s$s%zu_%d using 1:2 with lines %s lc rgb '%s' "
                        "title '%s'",
                    s ? ", " : "", s, p, dash[s % 3], colour[s % 8],
                    t->series[s].name);
        if (p == 0)
            fputs(", $ref using 1:2 with lines lw 1.5 dt 2 lc rgb 'black' "
                  "title 'reference θ_{ref}'",
                  gp);
        fputc('\n', gp);
    }
    fputs("unset multiplot\n", gp);
}

/* Relative errors on a log axis: exact zeros sit on a floor. */
static double error_floor(const double *e, size_t n)
{
    double lo = INFINITY;
    for (size_t i = 0; i < n; i++)
        if (e[i] > 0 && e[i] < lo)
            lo = e[i];
    return isfinite(lo) ? fmax(lo / 3, 1e-17) : 1e-17;
}

static void draw_compare(const slew_report *r, FILE *gp)
{
    const slew_compare *c = r->res->compare;
    /* One curve per model: worst pole error against the mode count. */
    slew_model_kind kinds[16];
    size_t nk = 0;
    double *worst = malloc((c->nrows + 1) * sizeof *worst);
    if (!worst) {
        fputs("print 'out of memory'\nexit status 1\n", gp);
        return;
    }
    for (size_t i = 0; i < c->nrows; i++) {
        slew_verdict v;
        slew_compare_verdict(&c->rows[i], &r->res->set, &v);
        worst[i] = c->rows[i].status == SLEW_OK ? v.worst : NAN;
        size_t k = 0;
        while (k < nk && kinds[k] != c->rows[i].kind)
            k++;
        if (k == nk && nk < 16)
            kinds[nk++] = c->rows[i].kind;
    }
    double fl = error_floor(worst, c->nrows);
    fprintf(gp,
            "set title 'Worst pole error of each model against the exact "
            "solution'\nset xlabel 'basis modes N'\n"
            "set ylabel 'worst relative pole error'\nset logscale y\n"
            "set format y '10^{%%T}'\nset xtics 1\nset key outside right "
            "top\nset arrow from graph 0, first %.9g to graph 1, first %.9g "
            "nohead dt 2 lc rgb 'gray40'\n",
            r->res->set.verdict_tol, r->res->set.verdict_tol);
    for (size_t k = 0; k < nk; k++) {
        fprintf(gp, "$c%zu << EOD\n", k);
        for (size_t i = 0; i < c->nrows; i++)
            if (c->rows[i].kind == kinds[k] && isfinite(worst[i]))
                fprintf(gp, "%zu %.9g\n", c->rows[i].modes,
                        fmax(worst[i], fl));
        fputs("EOD\n", gp);
    }
    free(worst);
    fputs("plot ", gp);
    for (size_t k = 0; k < nk; k++) {
        int open = slew_model_is_open_loop(kinds[k]);
        fprintf(gp, "%s$c%zu using 1:2 with linespoints lw 2 %s lc rgb '%s' "
                    "title '%s%s'",
                k ? ", " : "", k, open ? "dt 3" : "", colour[k % 8],
                slew_model_name(kinds[k]),
                open ? " (open loop, vs the exact open loop)" : "");
    }
    fputc('\n', gp);
}

static void draw_map(const slew_report *r, FILE *gp)
{
    const slew_map *m = r->res->map;
    double fl = error_floor(m->err, m->nk * m->np);
    fprintf(gp,
            "set title 'First-two-pole error over kL/EI (%zu modes; j = "
            "%.3g, b = %.3g)'\nset xlabel 'kL/EI'\n"
            "set ylabel 'worst relative error of poles 1 and 2'\n"
            "set logscale xy\nset format y '10^{%%T}'\n"
            "set key outside right top\n"
            "set arrow from graph 0, first %.9g to graph 1, first %.9g "
            "nohead dt 2 lc rgb 'gray40'\n"
            "set arrow from first %.9g, graph 0 to first %.9g, graph 1 "
            "nohead dt 3 lc rgb 'black'\n",
            m->modes, m->hub_inertia_nd, m->damping_nd, m->tol, m->tol,
            r->res->der.ratio, r->res->der.ratio);
    for (size_t k = 0; k < m->nk; k++) {
        fprintf(gp, "$e%zu << EOD\n", k);
        for (size_t i = 0; i < m->np; i++) {
            double e = m->err[k * m->np + i];
            if (isfinite(e))
                fprintf(gp, "%.9g %.9g\n", m->ratio[i], fmax(e, fl));
            else
                fputs("\n", gp); /* cannot be built here: a gap */
        }
        fputs("EOD\n", gp);
    }
    fputs("plot ", gp);
    for (size_t k = 0; k < m->nk; k++)
        fprintf(gp, "%s$e%zu using 1:2 with linespoints lw 2 lc rgb '%s' "
                    "title '%s'",
                k ? ", " : "", k, colour[k % 8], slew_model_name(m->kinds[k]));
    fputc('\n', gp);
}

slew_status slew_plot_report(FILE *gp, const slew_report *r, int figure)
{
    if (!gp || !r || !r->res || figure < 0 || figure >= SLEW_REPORT_NFIG)
        return SLEW_ERR_ARG;
    fputs("set encoding utf8\n", gp);
    switch (figure) {
    case SLEW_REPORT_FIG_MODES: draw_modes(r, gp); break;
    case SLEW_REPORT_FIG_POLES: draw_poles(r, gp); break;
    case SLEW_REPORT_FIG_BODE_HUB: draw_bode(r, 0, gp); break;
    case SLEW_REPORT_FIG_BODE_TIP: draw_bode(r, 1, gp); break;
    case SLEW_REPORT_FIG_MANEUVER: draw_maneuver(r, gp); break;
    case SLEW_REPORT_FIG_COMPARE: draw_compare(r, gp); break;
    case SLEW_REPORT_FIG_MAP: draw_map(r, gp); break;
    case SLEW_REPORT_FIG_LOCUS: return slew_plot_locus(gp, r->res->locus);
    case SLEW_REPORT_FIG_FRICTION: return slew_plot_friction_map(gp, r->res->friction);
    }
    return slew_write_status_(gp);
}

slew_status slew_plot_locus(FILE *gp, const slew_locus *l)
{
    if (!gp || !l || l->nseries == 0)
        return SLEW_ERR_ARG;
    /* thinned to the plot's budget over all branches of all series */
    size_t total = 0;
    for (size_t j = 0; j < l->nseries; j++)
        total += l->series[j].npoles * l->nvalues;
    size_t stride = total > SLEW_PLOT_MAX_POINTS
                        ? (total + SLEW_PLOT_MAX_POINTS - 1) / SLEW_PLOT_MAX_POINTS
                        : 1;
    for (size_t j = 0; j < l->nseries; j++) {
        const slew_locus_series *sr = &l->series[j];
        fprintf(gp, "$s%zu << EOD\n", j);
        for (size_t b = 0; b < sr->npoles; b++) { /* one block a branch */
            for (size_t v = 0; v < l->nvalues; v += stride) {
                const slew_pole *p = &sr->poles[v * sr->npoles + b];
                fprintf(gp, "%.10g %.10g\n", p->re, p->im);
            }
            fputs("\n\n", gp);
        }
        fputs("EOD\n", gp);
    }
    char title[160];
    snprintf(title, sizeof title, "Root locus in %s from %g to %g",
             slew_locus_param_name(l->param), l->values[0],
             l->values[l->nvalues - 1]);
    fputs("set title ", gp);
    slew_gnuplot_string(gp, title);
    fputs("\nset xlabel 'real part [rad/s]'\nset ylabel 'imaginary part "
          "[rad/s]'\nset key outside right\nset xzeroaxis lt -1\nset "
          "yzeroaxis lt -1\nplot ",
          gp);
    for (size_t j = 0; j < l->nseries; j++) {
        const slew_locus_series *sr = &l->series[j];
        int exact = sr->choice.exact;
        fprintf(gp, "%s$s%zu using 1:2 with lines lw %s lc rgb '%s' title ",
                j ? ", " : "", j, exact ? "3" : "1.5",
                exact ? "black" : model_colour(sr->choice.kind));
        slew_gnuplot_string(gp, sr->label);
    }
    fputc('\n', gp);
    return slew_write_status_(gp);
}
