/* Writer of a slew_model: the matrices of `slew model` (table, CSV of
 * matrix,row,col,value, JSON; MAT files are slew_model_write_mat in
 * mat.c, which libmatio writes to a path, not a FILE *). The exported
 * names are those of slew_analysis.h: the state space A, B, C, D as every
 * control tool spells it, the second-order model M, Dmp, K, F (the struct
 * fields m->D, m->B, m->Bu, m->Du are Dmp, F, B, D here). */
#include <stdio.h>

#include "write_internal.h"

static json_t *rows_json(const double *X, size_t rows, size_t cols)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < rows; i++) {
        json_t *r = slew_json_array_(X + i, cols, rows);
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

static slew_status write_json(FILE *fp, const slew_model *m)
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
                                          : m->kind == SLEW_MODEL_OPEN_VOLTAGE
                                              ? "voltage"
                                              : "torque")) ||
          json_object_set_new(root, "rcond_M", slew_json_real_(m->rcond_M)) ||
          json_object_set_new(root, "M", rows_json(m->M, n, n)) ||
          json_object_set_new(root, "Dmp", rows_json(m->D, n, n)) ||
          json_object_set_new(root, "K", rows_json(m->K, n, n)) ||
          json_object_set_new(root, "F", slew_json_array_(m->B, n, 1)) ||
          json_object_set_new(root, "A", rows_json(m->A, ns, ns)) ||
          json_object_set_new(root, "B", slew_json_array_(m->Bu, ns, 1)) ||
          json_object_set_new(root, "C", rows_json(m->C, no, ns)) ||
          json_object_set_new(root, "D", slew_json_array_(m->Du, no, 1));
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
    json_decref(outs);
    json_decref(states);
    return slew_json_emit_(fp, root, bad);
}

/* Row and column labels of each matrix. */
/* LAB_CURRENT: F of a model with La > 0, a force per ampere */
typedef enum { LAB_DOF, LAB_STATE, LAB_OUTPUT, LAB_INPUT, LAB_CURRENT } label_kind;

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
    case LAB_CURRENT:
        snprintf(buf, len, "i_a");
        break;
    default:
        snprintf(buf, len, "%s",
                 m->closed_loop                         ? "theta_ref"
                 : m->kind == SLEW_MODEL_OPEN_VOLTAGE ? "voltage"
                                                        : "torque");
        break;
    }
}

typedef struct {
    const char *name;
    const double *X;
    size_t rows, cols;
    label_kind rl, cl;
} matrix;

static void write_text(FILE *fp, const slew_model *m, int csv)
{
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    const matrix mats[] = {
        {"M", m->M, n, n, LAB_DOF, LAB_DOF},
        {"Dmp", m->D, n, n, LAB_DOF, LAB_DOF},
        {"K", m->K, n, n, LAB_DOF, LAB_DOF},
        {"F", m->B, n, 1, LAB_DOF, ns > 2 * n ? LAB_CURRENT : LAB_INPUT},
        {"A", m->A, ns, ns, LAB_STATE, LAB_STATE},
        {"B", m->Bu, ns, 1, LAB_STATE, LAB_INPUT},
        {"C", m->C, no, ns, LAB_OUTPUT, LAB_STATE},
        {"D", m->Du, no, 1, LAB_OUTPUT, LAB_INPUT},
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
            m->closed_loop ? "theta_ref [rad]"
            : m->kind == SLEW_MODEL_OPEN_VOLTAGE ? "armature voltage [V]"
                                                 : "torque at the beam [N m]");
    fprintf(fp, "kL/EI = %.6g (paper case %d); rcond(M) = %.3g\n",
            m->derived.ratio, m->derived.paper_case, m->rcond_M);
    fputs("Units: theta [rad], q [sqrt(kg) m]; M, Dmp, K in SI; outputs: "
          "hub_angle, tip_angle, root_angle [rad], tip_deflection, "
          "payload_position [m], voltage [V], current [A], torque, "
          "root_moment [N m], strain [1], tip_acceleration [m/s^2]\n",
          fp);
    for (size_t k = 0; k < sizeof mats / sizeof mats[0]; k++) {
        fprintf(fp, "\n%s (%zu x %zu)\n%-16s", mats[k].name, mats[k].rows,
                mats[k].cols, "");
        for (size_t j = 0; j < mats[k].cols; j++) {
            label(m, mats[k].cl, j, cb, sizeof cb);
            fprintf(fp, " %13s", cb);
        }
        fputc('\n', fp);
        for (size_t i = 0; i < mats[k].rows; i++) {
            label(m, mats[k].rl, i, rb, sizeof rb);
            fprintf(fp, "%-16s", rb);
            for (size_t j = 0; j < mats[k].cols; j++)
                fprintf(fp, " %13.6g", mats[k].X[i + j * mats[k].rows]);
            fputc('\n', fp);
        }
    }
}

slew_status slew_write_model(FILE *fp, const slew_model *m, slew_format fmt)
{
    if (!fp || !m)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return write_json(fp, m);
    write_text(fp, m, fmt == SLEW_FORMAT_CSV);
    return slew_write_status_(fp);
}
