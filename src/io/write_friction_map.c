/* Writer of slew_friction_map (`slew friction-map`). */
#include <stdio.h>

#include "slew_nlsim.h"
#include "write_internal.h"

slew_status slew_write_friction_map(FILE *fp, const slew_friction_map *m,
                                    slew_format fmt)
{
    if (!fp || !m)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON) {
        fprintf(fp, "{\"f_clamped\": %.17g, \"f_pinned\": %.17g, "
                "\"root_moment\": %.17g, \"transition\": %.17g, "
                "\"tip_deflection\": %.17g, \"modes\": %zu, \"time\": %.17g",
                m->f_clamped, m->f_pinned, m->root_moment, m->transition,
                m->tip_deflection, m->modes, m->tend);
        const char *names[] = {"torque", "freq_hz", "stuck_fraction"};
        const double *cols[] = {m->torque, m->freq_hz, m->stuck};
        for (int c = 0; c < 3; c++) {
            fprintf(fp, ",\n \"%s\": [", names[c]);
            for (size_t k = 0; k < m->n; k++)
                fprintf(fp, "%s%.17g", k ? ", " : "", cols[c][k]);
            fputc(']', fp);
        }
        fputs("}\n", fp);
    } else if (fmt == SLEW_FORMAT_CSV) {
        fputs("torque,freq_hz,stuck_fraction\n", fp);
        for (size_t k = 0; k < m->n; k++)
            fprintf(fp, "%.17g,%.17g,%.17g\n", m->torque[k], m->freq_hz[k],
                    m->stuck[k]);
    } else {
        fprintf(fp, "# slew friction-map: open loop released from a tip "
                "deflection of %g m, %zu modes, %.4g s\n",
                m->tip_deflection, m->modes, m->tend);
        fprintf(fp, "# clamped-free %.6g Hz, free hub (kL/EI = 0) %.6g Hz; "
                "root moment at release %.4g N m; ",
                m->f_clamped, m->f_pinned, m->root_moment);
        if (m->transition > 0)
            fprintf(fp, "held throughout from %.4g N m\n", m->transition);
        else
            fputs("the hub slipped at every torque\n", fp);
        fprintf(fp, "%14s %14s %10s\n", "T_s [N m]", "f [Hz]", "stuck");
        for (size_t k = 0; k < m->n; k++)
            fprintf(fp, "%14.6g %14.6g %10.3f\n", m->torque[k], m->freq_hz[k],
                    m->stuck[k]);
    }
    return slew_write_status_(fp);
}

slew_status slew_plot_friction_map(FILE *gp, const slew_friction_map *m)
{
    if (!gp || !m)
        return SLEW_ERR_ARG;
    fprintf(gp,
            "set title 'Released from a tip deflection of %.3g m in open "
            "loop: residual vibration against hub friction'\n"
            "set xlabel 'static friction T_s [N m]'\n"
            "set ylabel 'tip vibration frequency [Hz]'\nset logscale x\n"
            "set key outside right top\n"
            "set arrow from first %.9g, graph 0 to first %.9g, graph 1 "
            "nohead dt 3 lc rgb 'gray40'\n",
            m->tip_deflection, m->root_moment, m->root_moment);
    fputs("$map << EOD\n", gp);
    for (size_t k = 0; k < m->n; k++)
        fprintf(gp, "%.9g %.9g\n", m->torque[k], m->freq_hz[k]);
    fputs("EOD\n", gp);
    fprintf(gp,
            "plot $map using 1:2 with linespoints lw 2 pt 7 lc rgb '#1f77b4' "
            "title 'simulated', %.9g with lines dt 2 lw 2 lc rgb '#d62728' "
            "title 'clamped-free %.4g Hz', %.9g with lines dt 4 lw 2 lc rgb "
            "'#2ca02c' title 'free hub (kL/EI = 0) %.4g Hz', 1/0 with lines "
            "dt 3 lc rgb 'gray40' title 'root moment at release %.3g N m'\n",
            m->f_clamped, m->f_clamped, m->f_pinned, m->f_pinned,
            m->root_moment);
    return slew_write_status_(gp);
}
