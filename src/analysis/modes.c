/* Eigen tables and mode shapes on a grid. */
#include <math.h>
#include <stdlib.h>

#include "analysis_internal.h"

/* Bound on modes x points of a grid (its JSON is ~250 MB). */
#define MODE_GRID_MAX_VALUES ((size_t)10000000)

void slew_eigen_table_free(slew_eigen_table **t)
{
    if (!t || !*t)
        return;
    free((*t)->modes);
    free((*t)->si);
    free(*t);
    *t = NULL;
}

slew_status slew_analysis_eigen(const slew_bc *bc, size_t n,
                                const double *beam, slew_eigen_table **out,
                                slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out || !bc || n == 0 || n > SLEW_MAX_MODES)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    slew_status st = slew_bc_check(bc);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "bad hub condition: %s",
                                slew_status_str(st));
    slew_eigen_table *t = calloc(1, sizeof *t);
    if (t) {
        t->modes = malloc(n * sizeof *t->modes);
        t->si = beam ? malloc(n * sizeof *t->si) : NULL;
    }
    if (!t || !t->modes || (beam && !t->si)) {
        slew_eigen_table_free(&t);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    t->bc = *bc;
    t->n = n;
    st = slew_modes(bc, n, t->modes);
    if (beam) {
        t->has_si = 1;
        t->length = beam[0];
        t->EI = beam[1];
        t->rho = beam[2];
    }
    for (size_t i = 0; st == SLEW_OK && beam && i < n; i++)
        st = slew_mode_to_si(&t->modes[i], beam[0], beam[1], beam[2], &t->si[i]);
    if (st == SLEW_ERR_RANGE && beam) {
        slew_eigen_table_free(&t);
        return slew_detail_set_(detail, st, "length %g, EI %g, rho %g: the "
                                "time unit tau0 = L^2 sqrt(rho/EI) or a "
                                "mode's SI value is not a representable "
                                "number; check the units",
                                beam[0], beam[1], beam[2]);
    }
    if (st != SLEW_OK) {
        slew_eigen_table_free(&t);
        return slew_detail_set_(detail, st, "cannot compute the modes: %s",
                                slew_status_str(st));
    }
    *out = t;
    return SLEW_OK;
}

slew_status slew_system_bc(const slew_system *sys, slew_bc *bc)
{
    slew_derived d;
    if (!bc)
        return SLEW_ERR_ARG;
    slew_status st = slew_system_derive(sys, &d);
    if (st == SLEW_OK)
        *bc = (slew_bc){.kind = SLEW_BC_SPRING,
                        .ratio = d.ratio,
                        .hub_inertia = d.hub_inertia_nd,
                        .tip_mass = d.tip_mass_nd,
                        .tip_inertia = d.tip_inertia_nd,
                        .tip_offset = d.tip_offset_nd};
    return st;
}

/* slew_system_bc with the system's problem (which field, which derived
 * quantity) in detail. */
static slew_status system_bc(const slew_system *sys, slew_bc *bc,
                             slew_detail *detail)
{
    const char *why = NULL;
    slew_status st = slew_system_check(sys, &why);
    if (st == SLEW_OK)
        st = slew_system_bc(sys, bc);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "bad system: %s",
                                why ? why : slew_status_str(st));
    return SLEW_OK;
}

slew_status slew_analysis_eigen_system(const slew_system *sys, size_t n,
                                       slew_eigen_table **out,
                                       slew_detail *detail)
{
    slew_bc bc;
    if (out)
        *out = NULL;
    slew_status st = system_bc(sys, &bc, detail);
    if (st != SLEW_OK)
        return st;
    const double beam[3] = {sys->length, sys->EI, sys->rho};
    return slew_analysis_eigen(&bc, n, beam, out, detail);
}

void slew_mode_grid_free(slew_mode_grid **g)
{
    if (!g || !*g)
        return;
    free((*g)->modes);
    free((*g)->xi);
    free((*g)->phi);
    free((*g)->x);
    free((*g)->phi_si);
    free((*g)->freq_hz);
    free(*g);
    *g = NULL;
}

slew_status slew_analysis_modes(const slew_bc *bc, size_t n, size_t points,
                                slew_mode_grid **out, slew_detail *detail)
{
    if (detail)
        detail->text[0] = '\0';
    if (!out || !bc || n == 0 || points < 2)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "bad arguments");
    *out = NULL;
    if (n > MODE_GRID_MAX_VALUES / points)
        return slew_detail_set_(detail, SLEW_ERR_RANGE, "modes x points = "
                                "%zu x %zu exceeds %zu", n, points,
                                MODE_GRID_MAX_VALUES);
    slew_status st = slew_bc_check(bc);
    if (st != SLEW_OK)
        return slew_detail_set_(detail, st, "bad hub condition: %s",
                                slew_status_str(st));
    slew_mode_grid *g = calloc(1, sizeof *g);
    if (g) {
        g->modes = malloc(n * sizeof *g->modes);
        g->xi = malloc(points * sizeof *g->xi);
        g->phi = malloc(n * points * sizeof *g->phi);
    }
    if (!g || !g->modes || !g->xi || !g->phi) {
        slew_mode_grid_free(&g);
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    }
    g->bc = *bc;
    g->n = n;
    g->points = points;
    for (size_t k = 0; k < points; k++)
        g->xi[k] = (double)k / (double)(points - 1);
    st = slew_modes(bc, n, g->modes);
    if (st != SLEW_OK) {
        slew_mode_grid_free(&g);
        return slew_detail_set_(detail, st, "cannot compute the modes: %s",
                                slew_status_str(st));
    }
    for (size_t i = 0; i < n; i++)
        slew_mode_eval_many(&g->modes[i], g->xi, points, g->phi + i * points);
    *out = g;
    return SLEW_OK;
}

/* The SI fields of g for a beam {length, EI, rho}: x = xi L, phi_si =
 * phi / sqrt(rho L) (docs/physics.md, SI scaling) and f = beta^2 / (2 pi
 * tau0). */
static slew_status grid_si(slew_mode_grid *g, double length, double EI,
                           double rho, slew_detail *detail)
{
    const size_t n = g->n, np = g->points;
    g->x = malloc(np * sizeof *g->x);
    g->phi_si = malloc(n * np * sizeof *g->phi_si);
    g->freq_hz = malloc(n * sizeof *g->freq_hz);
    if (!g->x || !g->phi_si || !g->freq_hz)
        return slew_detail_set_(detail, SLEW_ERR_NOMEM, "out of memory");
    g->has_si = 1;
    g->length = length;
    g->EI = EI;
    g->rho = rho;
    const double scale = sqrt(rho * length);
    for (size_t k = 0; k < np; k++)
        g->x[k] = g->xi[k] * length;
    for (size_t q = 0; q < n * np; q++)
        g->phi_si[q] = g->phi[q] / scale;
    for (size_t i = 0; i < n; i++) {
        slew_mode_si d;
        slew_status st = slew_mode_to_si(&g->modes[i], length, EI, rho, &d);
        if (st != SLEW_OK)
            return slew_detail_set_(detail, st, "mode %zu in SI: %s", i + 1,
                                    slew_status_str(st));
        g->freq_hz[i] = d.freq;
    }
    for (size_t q = 0; q < n * np; q++)
        if (!isfinite(g->phi_si[q]))
            return slew_detail_set_(detail, SLEW_ERR_RANGE, "a mode shape "
                                    "in SI is not a representable number");
    return SLEW_OK;
}

slew_status slew_analysis_modes_system(const slew_system *sys, size_t n,
                                       size_t points, int si,
                                       slew_mode_grid **out,
                                       slew_detail *detail)
{
    slew_bc bc;
    if (out)
        *out = NULL;
    slew_status st = system_bc(sys, &bc, detail);
    if (st == SLEW_OK)
        st = slew_analysis_modes(&bc, n, points, out, detail);
    if (st == SLEW_OK && si) {
        st = grid_si(*out, sys->length, sys->EI, sys->rho, detail);
        if (st != SLEW_OK)
            slew_mode_grid_free(out);
    }
    return st;
}
