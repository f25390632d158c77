/* slew model [SYSTEM] --model NAME --modes N: matrices and state space. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *help =
    "usage: slew model [SYSTEM] [--model NAME] [--modes N]\n"
    "                  [--format table|csv|json|mat] [-o FILE]\n"
    "\n"
    "The truncated model M q'' + D q' + K q = B u of a system (SI), its state\n"
    "space x = [q; q'], x' = A x + Bu u, y = C x + Du u, and the names of its\n"
    "outputs (rows of C: hub_angle [rad], tip_deflection from the hub line\n"
    "[m], tip_angle [rad], voltage [V], current [A], torque [N m]) and\n"
    "states. u is theta_ref [rad] for the closed loops, the motor torque at\n"
    "the beam [N m] for the open loops.\n"
    "\n"
    "  --model NAME   open-clamped, open-pinned (Eq. 11), case1 (Eq. 19),\n"
    "                 case2 (Eqs. 19, 26-28), case3 (Eq. 31), servo, or auto\n"
    "                 (the paper's case for this kL/EI; default)\n"
    "  --modes N      basis modes 1..N (default 5; case3 keeps 2..N)\n"
    "  --format F     table (default), csv (matrix,row,col,value), json, or\n"
    "                 mat (MATLAB v5 file, needs -o)\n"
    "  -o, --output FILE   write to FILE instead of standard output\n"
    "  -h, --help     this text\n";

/* Builds the model or prints why not (the singular-M case says what to
 * use instead). */
static json_t *rows_json(const double *X, size_t rows, size_t cols)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < rows; i++) {
        json_t *r = cli_json_array(X + i, cols, rows);
        if (!r || json_array_append_new(a, r) != 0) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

/* Name of coordinate or state i into buf. */
static void name_of(const slew_model *m, size_t i, char *buf, size_t len)
{
    if (slew_model_state_name(m, i, buf, len) != SLEW_OK)
        snprintf(buf, len, "x%zu", i + 1);
}

static int write_json(const slew_model *m, const char *out)
{
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    json_t *root = json_object();
    json_t *outs = json_array(), *states = json_array();
    int bad = !root || !outs || !states;
    bad = bad ||
          json_object_set_new(root, "model",
                              json_string(slew_model_name(m->kind))) ||
          json_object_set_new(root, "modes", json_integer((json_int_t)m->modes)) ||
          json_object_set_new(root, "ndof", json_integer((json_int_t)n)) ||
          json_object_set_new(root, "input",
                              json_string(m->closed_loop ? "theta_ref"
                                                         : "torque")) ||
          json_object_set_new(root, "rcond_M", cli_json_real(m->rcond_M)) ||
          json_object_set_new(root, "M", rows_json(m->M, n, n)) ||
          json_object_set_new(root, "D", rows_json(m->D, n, n)) ||
          json_object_set_new(root, "K", rows_json(m->K, n, n)) ||
          json_object_set_new(root, "B", cli_json_array(m->B, n, 1)) ||
          json_object_set_new(root, "A", rows_json(m->A, ns, ns)) ||
          json_object_set_new(root, "Bu", cli_json_array(m->Bu, ns, 1)) ||
          json_object_set_new(root, "C", rows_json(m->C, no, ns)) ||
          json_object_set_new(root, "Du", cli_json_array(m->Du, no, 1));
    for (size_t o = 0; !bad && o < no; o++)
        bad = json_array_append_new(
            outs, json_string(slew_output_name((slew_output)o)));
    for (size_t i = 0; !bad && i < ns; i++) {
        char buf[32];
        name_of(m, i, buf, sizeof buf);
        bad = json_array_append_new(states, json_string(buf));
    }
    bad = bad || json_object_set(root, "outputs", outs) ||
          json_object_set(root, "states", states);
    int rc = cli_json_emit(root, bad, "model", out);
    json_decref(outs);
    json_decref(states);
    return rc;
}

/* Row and column labels of each matrix. */
typedef enum { LAB_DOF, LAB_STATE, LAB_OUTPUT, LAB_INPUT } label_kind;

static void label(const slew_model *m, label_kind k, size_t i, char *buf,
                  size_t len)
{
    switch (k) {
    case LAB_DOF:
    case LAB_STATE:
        name_of(m, i, buf, len);
        break;
    case LAB_OUTPUT:
        snprintf(buf, len, "%s", slew_output_name((slew_output)i));
        break;
    default:
        snprintf(buf, len, "%s", m->closed_loop ? "theta_ref" : "torque");
        break;
    }
}

typedef struct {
    const char *name;
    const double *X;
    size_t rows, cols;
    label_kind rl, cl;
} matrix;

static void write_text(const slew_model *m, FILE *fp, int csv)
{
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    const matrix mats[] = {
        {"M", m->M, n, n, LAB_DOF, LAB_DOF},
        {"D", m->D, n, n, LAB_DOF, LAB_DOF},
        {"K", m->K, n, n, LAB_DOF, LAB_DOF},
        {"B", m->B, n, 1, LAB_DOF, LAB_INPUT},
        {"A", m->A, ns, ns, LAB_STATE, LAB_STATE},
        {"Bu", m->Bu, ns, 1, LAB_STATE, LAB_INPUT},
        {"C", m->C, no, ns, LAB_OUTPUT, LAB_STATE},
        {"Du", m->Du, no, 1, LAB_OUTPUT, LAB_INPUT},
    };
    char rb[32], cb[32];
    if (csv) {
        fputs("matrix,row,col,value\n", fp);
        for (size_t k = 0; k < sizeof mats / sizeof mats[0]; k++)
            for (size_t i = 0; i < mats[k].rows; i++)
                for (size_t j = 0; j < mats[k].cols; j++) {
                    label(m, mats[k].rl, i, rb, sizeof rb);
                    label(m, mats[k].cl, j, cb, sizeof cb);
                    fprintf(fp, "%s,%s,%s,%.17g\n", mats[k].name, rb, cb,
                            mats[k].X[i + j * mats[k].rows]);
                }
        return;
    }
    fprintf(fp,
            "Model %s, %zu basis modes: %zu degrees of freedom, %zu states, "
            "input %s\n",
            slew_model_name(m->kind), m->modes, n, ns,
            m->closed_loop ? "theta_ref [rad]" : "torque at the beam [N m]");
    fprintf(fp, "kL/EI = %.6g (paper case %d); rcond(M) = %.3g\n",
            m->derived.ratio, m->derived.paper_case, m->rcond_M);
    fputs("Units: theta [rad], q [sqrt(kg) m]; M, D, K in SI; outputs: "
          "hub_angle, tip_angle [rad], tip_deflection [m], voltage [V], "
          "current [A], torque [N m]\n",
          fp);
    for (size_t k = 0; k < sizeof mats / sizeof mats[0]; k++) {
        fprintf(fp, "\n%s (%zu x %zu)\n%-15s", mats[k].name, mats[k].rows,
                mats[k].cols, "");
        for (size_t j = 0; j < mats[k].cols; j++) {
            label(m, mats[k].cl, j, cb, sizeof cb);
            fprintf(fp, " %13s", cb);
        }
        fputc('\n', fp);
        for (size_t i = 0; i < mats[k].rows; i++) {
            label(m, mats[k].rl, i, rb, sizeof rb);
            fprintf(fp, "%-15s", rb);
            for (size_t j = 0; j < mats[k].cols; j++)
                fprintf(fp, " %13.6g", mats[k].X[i + j * mats[k].rows]);
            fputc('\n', fp);
        }
    }
}

int cmd_model(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"model", required_argument, NULL, 'm'},
        {"modes", required_argument, NULL, 'n'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    const char *out = NULL, *path = NULL;
    cli_format fmt = CLI_FMT_TABLE;
    slew_model_kind kind = SLEW_MODEL_AUTO;
    size_t modes = 5;
    int c;
    while ((c = cli_getopt(argc, argv, "m:n:f:o:h", longopts)) != -1) {
        switch (c) {
        case 'm':
            if (slew_model_parse(optarg, &kind) != SLEW_OK)
                return cli_error("--model: unknown model '%s' (expected "
                                 "open-clamped, open-pinned, case1, case2, "
                                 "case3, servo or auto)",
                                 optarg);
            break;
        case 'n':
            if (cli_size("--modes", optarg, 1, SLEW_MODEL_MAX_MODES, &modes))
                return CLI_EXIT_USAGE;
            break;
        default: {
            int r = cli_shared_option(c, help, CLI_FMTS_TEXT | CLI_FMT_MAT,
                                      &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_system_operand(argc, argv, &path) != 0)
        return CLI_EXIT_USAGE;
    if (fmt == CLI_FMT_MAT && (!out || strcmp(out, "-") == 0))
        return cli_error("%s: --format mat writes a file: give -o FILE",
                         argv[0]);
    slew_system sys;
    if (cli_load_system(path, &sys) != 0)
        return CLI_EXIT_USAGE;
    slew_model *m = cli_model_create(argv[0], &sys, kind, modes);
    if (!m)
        return CLI_EXIT_FAIL;
    int rc;
    if (fmt == CLI_FMT_JSON) {
        rc = write_json(m, out);
    } else if (fmt == CLI_FMT_MAT) {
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
        cli_file f;
        rc = cli_file_open(&f, out);
        if (rc == 0) {
            write_text(m, f.fp, fmt == CLI_FMT_CSV);
            rc = cli_file_close(&f);
        }
    }
    slew_model_free(&m);
    return rc == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}
