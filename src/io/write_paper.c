/* Writers of the paper's recomputed figures and tables: slew_slope (the
 * data of Fig. 6, `slew slope`) and slew_table2 (`slew table2`). */
#include <math.h>
#include <stdio.h>

#include "write_internal.h"

slew_status slew_write_slope(FILE *fp, const slew_slope *s, slew_format fmt)
{
    if (!fp || !s)
        return SLEW_ERR_ARG;
    const size_t np = s->n;
    if (fmt == SLEW_FORMAT_JSON) {
        json_t *root = json_object();
        const char *keys[] = {"ratio", "slope0", "tip", "slope0_unit_tip"};
        const double *v[] = {s->ratio, s->slope0, s->tip, s->unit_tip};
        int bad = !root;
        for (int q = 0; q < 4 && !bad; q++) {
            json_t *a = slew_json_array_(v[q], np, 1);
            bad = !a || json_object_set_new(root, keys[q], a) != 0;
        }
        return slew_json_emit_(fp, root, bad);
    }
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("ratio,slope0,tip,slope0_unit_tip\n", fp);
        for (size_t k = 0; k < np; k++)
            fprintf(fp, "%.17g,%.17g,%.17g,%.17g\n", s->ratio[k], s->slope0[k],
                    s->tip[k], s->unit_tip[k]);
        return slew_write_status_(fp);
    }
    fputs("Hub slope of mode 1 against kL/EI (nondimensional): "
          "mass-normalized phi'(0),\ntip phi(1), and phi'(0)/phi(1) "
          "(unit tip deflection)\n\n",
          fp);
    fprintf(fp, "%14s %20s %20s %20s\n", "kL/EI", "phi'(0)", "phi(1)",
            "phi'(0)/phi(1)");
    for (size_t k = 0; k < np; k++)
        fprintf(fp, "%14.6g %20.15g %20.15g %20.15g\n", s->ratio[k],
                s->slope0[k], s->tip[k], s->unit_tip[k]);
    return slew_write_status_(fp);
}

static slew_status table2_json(FILE *fp, const slew_table2 *t)
{
    json_t *root = json_object(), *rows = json_array();
    int bad = !root || !rows;
    for (int r = 0; r < SLEW_TABLE2_ROWS && !bad; r++) {
        json_t *o = json_object(), *cj = json_array(), *pj = json_array(),
               *mj = json_array();
        bad = !o || !cj || !pj || !mj;
        for (int i = 0; i < SLEW_TABLE2_COLS && !bad; i++)
            bad = json_array_append_new(cj, slew_json_real_(t->computed[r][i])) ||
                  json_array_append_new(pj, json_real(t->printed[r][i])) ||
                  json_array_append_new(mj, json_boolean(t->mismatch[r][i]));
        bad = bad || json_object_set_new(o, "ratio",
                                         isinf(t->ratio[r])
                                             ? json_string("inf")
                                             : json_real(t->ratio[r]));
        bad = bad || json_object_set_new(o, "computed", cj);
        bad = bad || json_object_set_new(o, "printed", pj);
        bad = bad || json_object_set_new(o, "mismatch", mj);
        bad = bad || json_array_append_new(rows, o);
    }
    bad = bad || json_object_set(root, "rows", rows) != 0;
    json_decref(rows);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_table2(FILE *fp, const slew_table2 *t,
                              slew_format fmt)
{
    if (!fp || !t)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return table2_json(fp, t);
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("ratio,computed1,computed2,computed3,computed4,printed1,"
              "printed2,printed3,printed4,mismatch1,mismatch2,mismatch3,"
              "mismatch4\n",
              fp);
        for (int r = 0; r < SLEW_TABLE2_ROWS; r++) {
            if (isinf(t->ratio[r]))
                fputs("inf", fp);
            else
                fprintf(fp, "%.17g", t->ratio[r]);
            for (int i = 0; i < SLEW_TABLE2_COLS; i++)
                fprintf(fp, ",%.17g", t->computed[r][i]);
            for (int i = 0; i < SLEW_TABLE2_COLS; i++)
                fprintf(fp, ",%.4f", t->printed[r][i]);
            for (int i = 0; i < SLEW_TABLE2_COLS; i++)
                fprintf(fp, ",%s", t->mismatch[r][i] ? "true" : "false");
            fputc('\n', fp);
        }
        return slew_write_status_(fp);
    }
    fputs("Table 2: eigenvalues a_iL of the pinned/spring-free beam, "
          "computed (printed in the paper)\n"
          "'*' marks a printed entry that differs from the computed value "
          "rounded to 4 decimals.\n\n",
          fp);
    fprintf(fp, "%-12s", "kL/EI");
    for (int i = 0; i < SLEW_TABLE2_COLS; i++)
        fprintf(fp, "   a%dL computed (printed) ", i + 1);
    fputc('\n', fp);
    for (int r = 0; r < SLEW_TABLE2_ROWS; r++) {
        char name[32];
        if (t->ratio[r] == 0.0)
            snprintf(name, sizeof name, "0 (pinned)");
        else if (isinf(t->ratio[r]))
            snprintf(name, sizeof name, "inf (clamp)");
        else
            snprintf(name, sizeof name, "%g", t->ratio[r]);
        fprintf(fp, "%-12s", name);
        for (int i = 0; i < SLEW_TABLE2_COLS; i++)
            fprintf(fp, "   %12.8f (%7.4f)%c ", t->computed[r][i],
                    t->printed[r][i], t->mismatch[r][i] ? '*' : ' ');
        fputc('\n', fp);
    }
    const size_t nflag = t->mismatches;
    fprintf(fp, "\n%zu printed entr%s differ%s from the computed value:\n",
            nflag, nflag == 1 ? "y" : "ies", nflag == 1 ? "s" : "");
    for (int r = 0; r < SLEW_TABLE2_ROWS; r++)
        for (int i = 0; i < SLEW_TABLE2_COLS; i++)
            if (t->mismatch[r][i])
                fprintf(fp, "  kL/EI = %-5g a%dL: printed %.4f, computed "
                            "%.8f (rounds to %.4f)\n",
                        t->ratio[r], i + 1, t->printed[r][i],
                        t->computed[r][i], t->rounded[r][i]);
    return slew_write_status_(fp);
}
