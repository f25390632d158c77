/* A model as a MATLAB v5 file (libmatio), with the names of the JSON output:
 * model (char), modes (double), M Dmp K (ndof x ndof), F (ndof x 1), A
 * (nstates x nstates), B (nstates x 1), C (SLEW_OUT_COUNT x nstates), D
 * (SLEW_OUT_COUNT x 1), outputs and states (1 x n cell arrays of char):
 * ss(S.A, S.B, S.C, S.D)
 * in MATLAB/Octave. Written to a temporary file and renamed into place,
 * so that a failed write never leaves a half file under the target name. */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <matio.h>

#include "slew_io.h"

static int put(mat_t *mat, matvar_t *v)
{
    if (!v)
        return -1;
    int rc = Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    return rc;
}

static matvar_t *dbl(const char *name, size_t rows, size_t cols,
                     const double *data)
{
    size_t dims[2] = {rows, cols};
    /* matio copies the data (no MAT_F_DONT_COPY_DATA), so const is kept. */
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                         (void *)(uintptr_t)data, 0);
}

static matvar_t *str(const char *name, const char *s)
{
    size_t dims[2] = {1, strlen(s)};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                         (void *)(uintptr_t)s, 0);
}

/* A 1 x n cell of strings; names[i] is produced by get(i). */
static matvar_t *cellstr(const char *name, size_t n,
                         int (*get)(const slew_model *, size_t, char *,
                                    size_t),
                         const slew_model *m)
{
    matvar_t **cells = calloc(n ? n : 1, sizeof *cells);
    if (!cells)
        return NULL;
    int ok = 1;
    for (size_t i = 0; i < n && ok; i++) {
        char buf[64];
        ok = get(m, i, buf, sizeof buf) == 0 &&
             (cells[i] = str(NULL, buf)) != NULL;
    }
    matvar_t *v = NULL;
    if (ok) {
        size_t dims[2] = {1, n};
        v = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, cells, 0);
    }
    if (!v)
        for (size_t i = 0; i < n; i++)
            Mat_VarFree(cells[i]);
    free(cells); /* the cell variable copied the pointers and owns them */
    return v;
}

static int output_name(const slew_model *m, size_t i, char *buf, size_t len)
{
    (void)m;
    return snprintf(buf, len, "%s", slew_output_name((slew_output)i)) <
                   (int)len
               ? 0
               : -1;
}

static int state_name(const slew_model *m, size_t i, char *buf, size_t len)
{
    return slew_model_state_name(m, i, buf, len) == SLEW_OK ? 0 : -1;
}

slew_status slew_model_write_mat(const slew_model *m, const char *path)
{
    if (!m || !path || !*path)
        return SLEW_ERR_ARG;
    size_t len = strlen(path) + 16;
    char *tmp = malloc(len);
    if (!tmp)
        return SLEW_ERR_NOMEM;
    snprintf(tmp, len, "%s.tmp-XXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        free(tmp);
        return SLEW_ERR_IO;
    }
    close(fd);
    mat_t *mat = Mat_CreateVer(tmp, "slew " SLEW_VERSION " model",
                               MAT_FT_MAT5);
    if (!mat) {
        unlink(tmp);
        free(tmp);
        return SLEW_ERR_IO;
    }
    size_t n = m->ndof, ns = m->nstates, no = SLEW_OUT_COUNT;
    double modes = (double)m->modes;
    int rc = 0;
    rc |= put(mat, str("model", slew_model_name(m->kind)));
    rc |= put(mat, dbl("modes", 1, 1, &modes));
    rc |= put(mat, dbl("M", n, n, m->M));
    rc |= put(mat, dbl("Dmp", n, n, m->D));
    rc |= put(mat, dbl("K", n, n, m->K));
    rc |= put(mat, dbl("F", n, 1, m->B));
    rc |= put(mat, dbl("A", ns, ns, m->A));
    rc |= put(mat, dbl("B", ns, 1, m->Bu));
    rc |= put(mat, dbl("C", no, ns, m->C));
    rc |= put(mat, dbl("D", no, 1, m->Du));
    rc |= put(mat, cellstr("outputs", no, output_name, m));
    rc |= put(mat, cellstr("states", ns, state_name, m));
    rc |= Mat_Close(mat);
    if (rc != 0 || rename(tmp, path) != 0) {
        unlink(tmp);
        free(tmp);
        return SLEW_ERR_IO;
    }
    free(tmp);
    return SLEW_OK;
}
