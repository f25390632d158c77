/* Writers of slew_eigen_table and slew_mode_grid: the tables of
 * `slew eigen` and `slew modes`. */
#include <math.h>
#include <stdio.h>

#include "write_internal.h"

static const char *bc_name(slew_bc_kind k)
{
    return k == SLEW_BC_CLAMPED ? "clamped"
           : k == SLEW_BC_PINNED ? "pinned"
                                 : "spring";
}

/* bc, ratio (a number, or "inf" for a clamp) and hub_inertia into root. */
static int bc_json(json_t *root, const slew_bc *bc)
{
    double ratio = bc->kind == SLEW_BC_CLAMPED  ? INFINITY
                   : bc->kind == SLEW_BC_PINNED ? 0.0
                                                : bc->ratio;
    double hub = bc->kind == SLEW_BC_SPRING ? bc->hub_inertia : 0.0;
    return json_object_set_new(root, "bc", json_string(bc_name(bc->kind))) ||
           json_object_set_new(root, "ratio", isinf(ratio) ? json_string("inf")
                                                           : json_real(ratio)) ||
           json_object_set_new(root, "hub_inertia", json_real(hub));
}

static void bc_line(FILE *fp, const slew_bc *bc)
{
    if (bc->kind == SLEW_BC_SPRING)
        fprintf(fp, "Hub: spring, kL/EI = %.10g, j = %.10g\n", bc->ratio,
                bc->hub_inertia);
    else
        fprintf(fp, "Hub: %s\n", bc_name(bc->kind));
}

static slew_status eigen_json(FILE *fp, const slew_eigen_table *t)
{
    json_t *root = json_object(), *arr = json_array();
    int bad = !root || !arr || bc_json(root, &t->bc);
    const slew_mode *m = t->modes;
    const slew_mode_si *si = t->has_si ? t->si : NULL;
    if (si && !bad) {
        json_t *s = json_object();
        bad = !s || json_object_set_new(root, "si", s) != 0;
        bad = bad || json_object_set_new(s, "length", slew_json_real_(t->length));
        bad = bad || json_object_set_new(s, "EI", slew_json_real_(t->EI));
        bad = bad || json_object_set_new(s, "rho", slew_json_real_(t->rho));
        bad = bad || json_object_set_new(s, "tau0", slew_json_real_(si[0].tau0));
    }
    for (size_t i = 0; i < t->n && !bad; i++) {
        json_t *o = json_object();
        bad = !o || json_array_append_new(arr, o) != 0;
        bad = bad || json_object_set_new(o, "index", json_integer((json_int_t)(i + 1)));
        const char *k[] = {"beta", "omega", "slope0", "tip", "inertia"};
        double v[] = {m[i].beta, m[i].omega, m[i].slope0, m[i].tip, m[i].inertia};
        for (size_t q = 0; q < 5 && !bad; q++)
            bad = json_object_set_new(o, k[q], slew_json_real_(v[q])) != 0;
        if (si) {
            const char *ks[] = {"omega_si", "freq_hz", "slope0_si", "tip_si",
                                "inertia_si"};
            double vs[] = {si[i].omega, si[i].freq, si[i].slope0, si[i].tip,
                           si[i].inertia};
            for (size_t q = 0; q < 5 && !bad; q++)
                bad = json_object_set_new(o, ks[q], slew_json_real_(vs[q])) != 0;
        }
    }
    bad = bad || json_object_set(root, "modes", arr) != 0;
    json_decref(arr);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_eigen(FILE *fp, const slew_eigen_table *t,
                             slew_format fmt)
{
    if (!fp || !t)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return eigen_json(fp, t);
    const slew_mode *m = t->modes;
    const slew_mode_si *si = t->has_si ? t->si : NULL;
    if (fmt == SLEW_FORMAT_CSV) {
        fputs("index,beta,omega,slope0,tip,inertia", fp);
        if (si)
            fputs(",omega_rad_s,freq_hz,slope0_si,tip_si,inertia_si", fp);
        fputc('\n', fp);
        for (size_t i = 0; i < t->n; i++) {
            fprintf(fp, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g", i + 1, m[i].beta,
                    m[i].omega, m[i].slope0, m[i].tip, m[i].inertia);
            if (si)
                fprintf(fp, ",%.17g,%.17g,%.17g,%.17g,%.17g", si[i].omega,
                        si[i].freq, si[i].slope0, si[i].tip, si[i].inertia);
            fputc('\n', fp);
        }
        return slew_write_status_(fp);
    }
    bc_line(fp, &t->bc);
    fprintf(fp, "Mass-normalized modes (int phi^2 + j phi'(0)^2 = 1, "
                "phi(1) > 0); nondimensional%s.\n\n",
            si ? ", then SI" : "");
    fprintf(fp, "%6s %22s %22s %22s %22s %22s", "mode", "beta = aL",
            "omega [1/tau0]", "slope0 phi'(0)", "tip phi(1)",
            "inertia int xi phi");
    if (si)
        fprintf(fp, " %16s %16s %18s %16s %16s", "omega [rad/s]", "f [Hz]",
                "Gamma [1/m/kg^.5]", "tip [kg^-.5]", "I [kg^.5 m]");
    fputc('\n', fp);
    for (size_t i = 0; i < t->n; i++) {
        fprintf(fp, "%6zu %22.15g %22.15g %22.15g %22.15g %22.15g", i + 1,
                m[i].beta, m[i].omega, m[i].slope0, m[i].tip, m[i].inertia);
        if (si)
            fprintf(fp, " %16.9g %16.9g %18.9g %16.9g %16.9g", si[i].omega,
                    si[i].freq, si[i].slope0, si[i].tip, si[i].inertia);
        fputc('\n', fp);
    }
    if (si)
        fprintf(fp, "\ntau0 = L^2 sqrt(rho/EI) = %.9g s\n", si[0].tau0);
    return slew_write_status_(fp);
}

static slew_status modes_json(FILE *fp, const slew_mode_grid *g)
{
    json_t *root = json_object(), *arr = json_array();
    json_t *jx = slew_json_array_(g->xi, g->points, 1);
    int bad = !root || !arr || !jx || bc_json(root, &g->bc);
    if (g->has_si && !bad) {
        json_t *s = json_object();
        bad = !s || json_object_set_new(root, "si", s) != 0;
        bad = bad || json_object_set_new(s, "length", slew_json_real_(g->length));
        bad = bad || json_object_set_new(s, "EI", slew_json_real_(g->EI));
        bad = bad || json_object_set_new(s, "rho", slew_json_real_(g->rho));
        bad = bad || json_object_set_new(root, "x", slew_json_array_(
                                                        g->x, g->points, 1));
    }
    bad = bad || json_object_set(root, "xi", jx) != 0;
    for (size_t i = 0; i < g->n && !bad; i++) {
        json_t *o = json_object();
        bad = !o || json_array_append_new(arr, o) != 0;
        bad = bad || json_object_set_new(o, "index", json_integer((json_int_t)(i + 1)));
        bad = bad || json_object_set_new(o, "beta", slew_json_real_(g->modes[i].beta));
        if (g->has_si) {
            bad = bad || json_object_set_new(o, "freq_hz",
                                             slew_json_real_(g->freq_hz[i]));
            bad = bad || json_object_set_new(o, "phi_si", slew_json_array_(
                                                              g->phi_si + i * g->points,
                                                              g->points, 1));
        }
        bad = bad || json_object_set_new(o, "phi", slew_json_array_(
                                                       g->phi + i * g->points,
                                                       g->points, 1)) != 0;
    }
    bad = bad || json_object_set(root, "modes", arr) != 0;
    json_decref(jx);
    json_decref(arr);
    return slew_json_emit_(fp, root, bad);
}

slew_status slew_write_modes(FILE *fp, const slew_mode_grid *g,
                             slew_format fmt)
{
    if (!fp || !g)
        return SLEW_ERR_ARG;
    if (fmt == SLEW_FORMAT_JSON)
        return modes_json(fp, g);
    const int csv = fmt == SLEW_FORMAT_CSV, si = g->has_si;
    const size_t n = g->n, np = g->points;
    const double *pos = si ? g->x : g->xi, *phi = si ? g->phi_si : g->phi;
    if (!csv) {
        bc_line(fp, &g->bc);
        if (si)
            fprintf(fp, "Mass-normalized mode shapes phi_i(x) [1/sqrt(kg)] "
                        "(int rho phi^2 dx + J phi'(0)^2 = 1), beam L = %.9g m, "
                        "EI = %.9g N m^2, rho = %.9g kg/m\n\n",
                    g->length, g->EI, g->rho);
        else
            fputs("Mass-normalized mode shapes phi_i(xi), xi = x/L "
                  "(nondimensional)\n\n", fp);
        fprintf(fp, "%12s", "beta:");
        for (size_t i = 0; i < n; i++)
            fprintf(fp, " %20.15g", g->modes[i].beta);
        fputc('\n', fp);
        if (si) {
            fprintf(fp, "%12s", "f [Hz]:");
            for (size_t i = 0; i < n; i++)
                fprintf(fp, " %20.9g", g->freq_hz[i]);
            fputc('\n', fp);
        }
        fprintf(fp, "%12s", si ? "x [m]" : "xi");
        for (size_t i = 0; i < n; i++) {
            char h[32];
            snprintf(h, sizeof h, "phi_%zu", i + 1);
            fprintf(fp, " %20s", h);
        }
        fputc('\n', fp);
    } else {
        fputs(si ? "x_m" : "xi", fp);
        for (size_t i = 0; i < n; i++)
            fprintf(fp, si ? ",phi_%zu_si" : ",phi_%zu", i + 1);
        fputc('\n', fp);
    }
    for (size_t k = 0; k < np; k++) {
        fprintf(fp, csv ? "%.17g" : si ? "%12.8g" : "%12.8f", pos[k]);
        for (size_t i = 0; i < n; i++)
            fprintf(fp, csv ? ",%.17g" : " %20.15g", phi[i * np + k]);
        fputc('\n', fp);
    }
    return slew_write_status_(fp);
}
