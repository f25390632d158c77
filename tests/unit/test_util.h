/* Helpers shared by the unit tests: float comparisons that work in double
 * (cmocka's assert_float_equal is single precision) and reference data. */
#ifndef SLEW_TEST_UTIL_H
#define SLEW_TEST_UTIL_H

#include <jansson.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "slew.h"

/* |a - b| <= atol + rtol |b|; b is the reference. Reports both values and
 * the relative error on failure. */
#define assert_close(a, b, rtol, atol) \
    assert_close_at_((a), (b), (rtol), (atol), #a, __FILE__, __LINE__)

static inline void assert_close_at_(double a, double b, double rtol,
                                    double atol, const char *what,
                                    const char *file, int line)
{
    double err = fabs(a - b);
    if (!(err <= atol + rtol * fabs(b))) {
        print_error("%s = %.17g, expected %.17g (abs err %.3g, rel err "
                    "%.3g, rtol %.3g, atol %.3g)\n",
                    what, a, b, err, b != 0 ? err / fabs(b) : err, rtol, atol);
        _fail(file, line);
    }
}

/* A model of s that must build (the status named on failure). */
static inline slew_model *model_built(const slew_system *s,
                                      slew_model_kind kind, size_t modes)
{
    slew_model *m = NULL;
    slew_status st = slew_model_create(s, kind, modes, &m, NULL);
    if (st != SLEW_OK)
        print_error("%s: %s\n", slew_model_name(kind), slew_status_str(st));
    assert_int_equal(st, SLEW_OK);
    return m;
}

/* Loads tests/ref/NAME (tests run with tests/ as working directory). */
static inline json_t *load_ref(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "ref/%s", name);
    json_error_t err;
    json_t *root = json_load_file(path, JSON_DECODE_ANY, &err);
    if (!root) {
        print_error("cannot load %s: %s (line %d)\n", path, err.text,
                    err.line);
        fail();
    }
    return root;
}

/* A reference number: JSON numbers, or strings (for "inf" and values
 * written with more digits than a double holds). */
static inline double ref_num(const json_t *v)
{
    if (json_is_number(v))
        return json_number_value(v);
    if (json_is_string(v)) {
        const char *s = json_string_value(v);
        if (s[0] == 'i')
            return INFINITY;
        return strtod(s, NULL);
    }
    print_error("reference value is not a number\n");
    fail();
    return NAN;
}

/* The hub condition of a reference case {"bc", "ratio", "hub_inertia"}. */
static inline slew_bc bc_from_ref(const json_t *c)
{
    slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = 0.0, .hub_inertia = 0.0};
    const char *kind = json_string_value(json_object_get(c, "bc"));
    if (strcmp(kind, "clamped") == 0)
        bc.kind = SLEW_BC_CLAMPED;
    else if (strcmp(kind, "pinned") == 0)
        bc.kind = SLEW_BC_PINNED;
    bc.ratio = ref_num(json_object_get(c, "ratio"));
    bc.hub_inertia = ref_num(json_object_get(c, "hub_inertia"));
    if (bc.kind != SLEW_BC_SPRING)
        bc.ratio = bc.hub_inertia = 0.0;
    return bc;
}

#endif
