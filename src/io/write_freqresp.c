/* Writer of slew_freqresp: the tables of `slew bode`. */
#include <stdio.h>

#include "write_internal.h"

static slew_status write_json(FILE *fp, const slew_freqresp *b, double f,
                              const char *wu)
{
    json_t *root = json_object(), *ws = json_array(), *ss = json_array();
    int bad = !root || !ws || !ss;
    for (size_t i = 0; i < b->n && !bad; i++)
        bad = json_array_append_new(ws, slew_json_real_(b->w[i] * f));
    for (size_t j = 0; j < b->nseries && !bad; j++) {
        const slew_freqresp_series *sr = &b->series[j];
        json_t *o = json_object();
        /* appended first, so that ss owns it (set_new releases a value
         * even when it fails, and ignores a NULL one) */
        bad = !o || json_array_append_new(ss, o) ||
              json_object_set_new(o, "model", json_string(sr->label)) ||
              json_object_set_new(o, "mag_db",
                                  slew_json_array_(sr->mag_db, b->n, 1)) ||
              json_object_set_new(o, "phase_deg",
                                  slew_json_array_(sr->phase_deg, b->n, 1));
    }
    bad = bad ||
          json_object_set_new(root, "output",
                              json_string(slew_output_short_name(b->out))) ||
          json_object_set_new(root, "unit",
                              json_string(slew_output_unit(b->out))) ||
          json_object_set_new(root, "w_unit", json_string(wu)) ||
          json_object_set_new(root, "phase_unwrapped", json_true()) ||
          json_object_set(root, "w", ws) ||
          json_object_set(root, "series", ss);
    json_decref(ws);
    json_decref(ss);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_freqresp(FILE *fp, const slew_freqresp *b,
                                slew_format fmt, int hz)
{
    if (!fp || !b)
        return SLEW_ERR_ARG;
    double f = hz ? SLEW_HZ(1.0) : 1.0;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, b, f, hz ? "Hz" : "rad/s");
    size_t n = b->n, nm = b->nseries;
    if (fmt == SLEW_FORMAT_CSV) {
        fprintf(fp, "w_%s", hz ? "hz" : "rad_s");
        for (size_t j = 0; j < nm; j++)
            fprintf(fp, ",%s_mag_db,%s_phase_deg", b->series[j].label,
                    b->series[j].label);
        fputc('\n', fp);
        for (size_t i = 0; i < n; i++) {
            fprintf(fp, "%.17g", b->w[i] * f);
            for (size_t j = 0; j < nm; j++)
                fprintf(fp, ",%.17g,%.17g", b->series[j].mag_db[i],
                        b->series[j].phase_deg[i]);
            fputc('\n', fp);
        }
        return slew_write_status_(fp);
    }
    fprintf(fp, "Frequency response of %s [%s] per unit theta_ref "
                "(phase unwrapped)\n\n%14s",
            slew_output_short_name(b->out), slew_output_unit(b->out), "");
    for (size_t j = 0; j < nm; j++)
        fprintf(fp, " %25s", b->series[j].label);
    fprintf(fp, "\n%14s", hz ? "f [Hz]" : "w [rad/s]");
    for (size_t j = 0; j < nm; j++)
        fprintf(fp, " %12s %12s", "mag [dB]", "phase [deg]");
    fputc('\n', fp);
    for (size_t i = 0; i < n; i++) {
        fprintf(fp, "%14.7g", b->w[i] * f);
        for (size_t j = 0; j < nm; j++)
            fprintf(fp, " %12.5g %12.5g", b->series[j].mag_db[i],
                    b->series[j].phase_deg[i]);
        fputc('\n', fp);
    }
    return slew_write_status_(fp);
}
