/* slew model [SYSTEM] --model NAME --modes N: matrices and state space. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "slew_analysis.h"

static const char *help =
    "usage: slew model [SYSTEM] [--model NAME] [--modes N]\n"
    "                  [--format table|csv|json|mat] [-o FILE]\n"
    "\n"
    "The truncated model M q'' + Dmp q' + K q = F u of a system (SI), its\n"
    "state space x = [q; q'], x' = A x + B u, y = C x + D u, and the names of\n"
    "its outputs (rows of C: hub_angle [rad], tip_deflection from the hub line\n"
    "[m], tip_angle [rad], voltage [V], current [A], torque [N m]) and\n"
    "states. u is theta_ref [rad] for the closed loops, the motor torque at\n"
    "the beam [N m] for the open loops, the armature voltage [V] for\n"
    "open-voltage (the plant for a controller of one's own: the free beam's\n"
    "modes on its hub, back-emf damping, the current a state when La > 0).\n"
    "The names M, Dmp, K, F, A, B, C, D\n"
    "are the same in every format: ss(S.A, S.B, S.C, S.D) after\n"
    "S = load('model.mat') in MATLAB/Octave.\n"
    "\n"
    "  --model NAME   open-clamped, open-pinned (Eq. 11), case1 (Eq. 19),\n"
    "                 case2 (Eqs. 19, 26-28), case3 (Eq. 31), servo, or auto\n"
    "                 (the paper's case for this kL/EI; default)\n"
    "  --modes N      basis modes 1..N (default 5; case3 keeps 2..N)\n"
    "  --format F     table, csv (matrix,row,col,value), json, or mat (MATLAB\n"
    "                 v5 file, needs -o); default: from -o FILE's .txt, .csv,\n"
    "                 .json or .mat, else table\n" CLI_OUTPUT_HELP
    "  -h, --help     this text\n";

int cmd_model(int argc, char **argv)
{
    const char *out = NULL, *path = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    slew_model_kind kind = SLEW_MODEL_AUTO;
    size_t modes = 5, nkinds = 1;
    cli_opt opts[] = {
        {"model", 'm', CLI_OPT_MODELS, &kind, .max = 1, .count = &nkinds},
        CLI_SIZE("modes", 'n', &modes, 1, SLEW_MODEL_MAX_MODES),
        CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT | CLI_FMT_MAT, 'f'),
        CLI_OPT_OUT(&out), {0}};
    int r = cli_parse_command(argc, argv, opts, help, &path);
    if (r != CLI_OPT_TAKEN)
        return CLI_OPT_EXIT(r);
    if (fmt == CLI_FMT_MAT && (!out || strcmp(out, "-") == 0))
        return cli_error("%s: --format mat writes a file: give -o FILE",
                         argv[0]);
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_model *m = NULL;
    slew_detail why;
    slew_status built = slew_analysis_model(&sys, kind, modes, &m, &why);
    if (built != SLEW_OK)
        return cli_analysis_fail(argv[0], built, &why);
    int rc;
    if (fmt == CLI_FMT_MAT) {
        cli_file f;
        const char *tmp;
        rc = cli_file_open_named(&f, out, &tmp);
        if (rc == 0) {
            slew_status st = slew_model_write_mat(m, tmp);
            if (st == SLEW_OK) {
                rc = cli_file_close(&f);
            } else {
                rc = (cli_fail(st, "cannot write '%s'", out), -1);
                cli_file_discard(&f);
            }
        }
    } else {
        slew_format text = fmt == CLI_FMT_JSON  ? SLEW_FORMAT_JSON
                           : fmt == CLI_FMT_CSV ? SLEW_FORMAT_CSV
                                                : SLEW_FORMAT_TABLE;
        cli_file f;
        rc = cli_file_open(&f, out);
        slew_status st = rc == 0 ? slew_write_model(f.fp, m, text) : SLEW_OK;
        if (st != SLEW_OK) {
            cli_fail(st, "%s: cannot write the model", argv[0]);
            cli_file_discard(&f);
            rc = -1;
        } else if (rc == 0) {
            rc = cli_file_close(&f);
        }
    }
    slew_model_free(&m);
    return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
