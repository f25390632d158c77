/* slew table2: the paper's Table 2 recomputed, each printed entry checked
 * against the computed eigenvalue rounded to 4 decimals
 * (slew_analysis_table2, slew_write_table2). */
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

CLI_WRITER(write_table2, slew_write_table2, slew_table2)

int cmd_table2(int argc, char **argv)
{
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    cli_opt opts[] = {CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0), CLI_OPT_OUT(&out),
                      {0}};
    int r = cli_parse_command(argc, argv, opts, help, NULL);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);

    slew_table2 t;
    slew_detail d;
    slew_status st = slew_analysis_table2(&t, &d);
    if (st != SLEW_OK)
        return cli_analysis_fail("table2", st, &d);
    return cli_write(out, write_table2, &t, fmt, "table2");
}
