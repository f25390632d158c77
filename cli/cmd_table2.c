/* slew table2: the paper's Table 2 recomputed, each printed entry checked
 * against the computed eigenvalue rounded to 4 decimals. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char *help =
    "usage: slew table2 [--format table|csv|json] [-o FILE]\n"
    "\n"
    "The paper's Table 2, eigenvalues a_iL (i = 1..4) of the pinned/spring-\n"
    "free beam for kL/EI = 0.001 .. 1000 and the pinned-free (kL/EI -> 0) and\n"
    "clamped-free (kL/EI -> inf) limits: the computed value (full double\n"
    "precision) beside the printed one. A printed entry is flagged when it\n"
    "differs from the computed value rounded to 4 decimals.\n"
    "JSON: {\"rows\": [{\"ratio\": R, \"computed\": [4], \"printed\": [4],\n"
    "\"mismatch\": [4 booleans]}, ...]}, the limits with ratio 0 and \"inf\".\n"
    "\n" CLI_FORMAT_HELP
    "  -o, --output FILE         write to FILE instead of standard output\n"
    "  -h, --help                this text\n";

enum { NROWS = 9, NCOL = 4 };

/* As printed in the paper (Table 2), row by row, pinned-free first. */
static const double ratios[NROWS] = {0.0, 0.001, 0.01, 0.1, 1.0,
                                     10.0, 100.0, 1000.0, INFINITY};
static const double printed[NROWS][NCOL] = {
    {0.0, 3.9266, 7.0686, 10.2101},    /* pinned-free, kL/EI -> 0 */
    {0.2340, 3.9267, 7.0691, 10.2103}, /* 0.001 */
    {0.4159, 3.9278, 7.0693, 10.2107}, /* 0.01 */
    {0.7358, 3.9385, 7.0756, 10.2150}, /* 0.1 */
    {1.2479, 4.0311, 7.1341, 10.2566}, /* 1.0 */
    {1.7227, 4.3995, 7.4510, 10.5218}, /* 10 */
    {1.8568, 4.6497, 7.7827, 10.8976}, /* 100 */
    {1.8732, 4.6894, 7.8470, 10.9847}, /* 1000 */
    {1.8751, 4.6941, 7.8548, 10.9955}, /* clamped-free, kL/EI -> inf */
};

/* The printed entry is the computed one rounded to 4 decimals?  Compare
 * integers of 1e-4 units so that no binary rounding of 0.0001 enters. */
static int mismatch(double computed, double print)
{
    return llround(computed * 1e4) != llround(print * 1e4);
}

int cmd_table2(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", longopts)) != -1) {
        switch (c) {
        default: {
            int r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 0) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("table2: unexpected argument '%s' (see 'slew table2 "
                         "--help')",
                         argv[optind]);

    double comp[NROWS][NCOL];
    int flag[NROWS][NCOL];
    int nflag = 0;
    for (int r = 0; r < NROWS; r++) {
        slew_bc bc = {SLEW_BC_SPRING, ratios[r], 0.0};
        if (ratios[r] == 0.0)
            bc.kind = SLEW_BC_PINNED;
        else if (isinf(ratios[r]))
            bc.kind = SLEW_BC_CLAMPED;
        slew_status st = slew_eigen_roots(&bc, NCOL, comp[r]);
        if (st != SLEW_OK)
            return cli_fail(st, "table2: eigenvalues for kL/EI = %g",
                            ratios[r]);
        for (int i = 0; i < NCOL; i++) {
            flag[r][i] = mismatch(comp[r][i], printed[r][i]);
            nflag += flag[r][i];
        }
    }

    if (fmt == CLI_FMT_JSON) {
        json_t *root = json_object(), *rows = json_array();
        int bad = !root || !rows;
        for (int r = 0; r < NROWS && !bad; r++) {
            json_t *o = json_object(), *cj = json_array(), *pj = json_array(),
                   *mj = json_array();
            bad = !o || !cj || !pj || !mj;
            for (int i = 0; i < NCOL && !bad; i++) {
                bad = json_array_append_new(cj, cli_json_real(comp[r][i])) ||
                      json_array_append_new(pj, json_real(printed[r][i])) ||
                      json_array_append_new(mj, json_boolean(flag[r][i]));
            }
            bad = bad ||
                  json_object_set_new(o, "ratio",
                                      isinf(ratios[r]) ? json_string("inf")
                                                       : json_real(ratios[r]));
            bad = bad || json_object_set_new(o, "computed", cj);
            bad = bad || json_object_set_new(o, "printed", pj);
            bad = bad || json_object_set_new(o, "mismatch", mj);
            bad = bad || json_array_append_new(rows, o);
        }
        bad = bad || json_object_set(root, "rows", rows) != 0;
        int rc = cli_json_emit(root, bad, "table2", out);
        json_decref(rows);
        return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    }

    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    if (fmt == CLI_FMT_CSV) {
        fputs("ratio,computed1,computed2,computed3,computed4,printed1,"
              "printed2,printed3,printed4,mismatch1,mismatch2,mismatch3,"
              "mismatch4\n",
              f.fp);
        for (int r = 0; r < NROWS; r++) {
            if (isinf(ratios[r]))
                fputs("inf", f.fp);
            else
                fprintf(f.fp, "%.17g", ratios[r]);
            for (int i = 0; i < NCOL; i++)
                fprintf(f.fp, ",%.17g", comp[r][i]);
            for (int i = 0; i < NCOL; i++)
                fprintf(f.fp, ",%.4f", printed[r][i]);
            for (int i = 0; i < NCOL; i++)
                fprintf(f.fp, ",%s", flag[r][i] ? "true" : "false");
            fputc('\n', f.fp);
        }
    } else {
        fputs("Table 2: eigenvalues a_iL of the pinned/spring-free beam, "
              "computed (printed in the paper)\n"
              "'*' marks a printed entry that differs from the computed value "
              "rounded to 4 decimals.\n\n",
              f.fp);
        fprintf(f.fp, "%-12s", "kL/EI");
        for (int i = 0; i < NCOL; i++)
            fprintf(f.fp, "   a%dL computed (printed) ", i + 1);
        fputc('\n', f.fp);
        for (int r = 0; r < NROWS; r++) {
            char name[32];
            if (ratios[r] == 0.0)
                snprintf(name, sizeof name, "0 (pinned)");
            else if (isinf(ratios[r]))
                snprintf(name, sizeof name, "inf (clamp)");
            else
                snprintf(name, sizeof name, "%g", ratios[r]);
            fprintf(f.fp, "%-12s", name);
            for (int i = 0; i < NCOL; i++)
                fprintf(f.fp, "   %12.8f (%7.4f)%c ", comp[r][i],
                        printed[r][i], flag[r][i] ? '*' : ' ');
            fputc('\n', f.fp);
        }
        fprintf(f.fp, "\n%d printed entr%s differ%s from the computed value:\n",
                nflag, nflag == 1 ? "y" : "ies", nflag == 1 ? "s" : "");
        for (int r = 0; r < NROWS; r++)
            for (int i = 0; i < NCOL; i++)
                if (flag[r][i])
                    fprintf(f.fp, "  kL/EI = %-5g a%dL: printed %.4f, computed "
                                  "%.8f (rounds to %.4f)\n",
                            ratios[r], i + 1, printed[r][i], comp[r][i],
                            (double)llround(comp[r][i] * 1e4) / 1e4);
    }
    return cli_file_close(&f) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
