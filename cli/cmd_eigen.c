/* slew eigen: eigenvalues and modal quantities of the beam (paper Table 1,
 * generalized), nondimensional, and in SI units when L, EI, rho are given. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "work_limits.h"

static const char *help =
    "usage: slew eigen [--bc clamped|pinned|spring] [--ratio K] [--hub-inertia J]\n"
    "                  [--modes N] [--length L --EI EI --rho RHO]\n"
    "                  [--format table|csv|json] [-o FILE]\n"
    "\n"
    "Eigenvalues beta_i = a_i L of a uniform Euler-Bernoulli beam with a free\n"
    "tip and, at the hub, a clamp, a pin, or a pin with a rotational spring\n"
    "kappa = kL/EI and a hub inertia j = J/(rho L^3) (paper Table 1, Eq. 20b\n"
    "without the damper). Per mode: beta, omega = beta^2 (in 1/tau0, tau0 =\n"
    "L^2 sqrt(rho/EI)), the hub slope phi'(0) (the paper's Gamma_i), the tip\n"
    "value phi(1) and the modal inertia int xi phi dxi, for mass-normalized\n"
    "modes (int phi^2 + j phi'(0)^2 = 1, phi(1) > 0). Pinned lists the rigid\n"
    "mode beta = 0 first. Every root is bracketed and counted (Wittrick-\n"
    "Williams) and solved to full double precision.\n"
    "\n"
    "  --bc KIND             clamped, pinned or spring (default spring)\n"
    "  --ratio K             kappa = kL/EI for spring, 0 or 1e-300..1e308, or\n"
    "                        inf (= clamped); default 1\n"
    "  --hub-inertia J       j = J/(rho L^3) for spring, 0..1e12 (default 0)\n"
    "  --modes N             number of modes, 1..100000 (default 4)\n"
    "  --length L, --EI EI, --rho RHO\n"
    "                        beam length [m], flexural rigidity [N m^2], mass\n"
    "                        per length [kg/m] (all three or none): add SI\n"
    "                        columns omega [rad/s], f [Hz], Gamma\n"
    "                        [1/(m sqrt(kg))], tip [1/sqrt(kg)], inertia\n"
    "                        [sqrt(kg) m] (phi_dim = phi / sqrt(rho L))\n" CLI_FORMAT_HELP
    "  -o, --output FILE     write to FILE instead of standard output\n"
    "  -h, --help            this text\n";

static const char *bc_name(slew_bc_kind k)
{
    return k == SLEW_BC_CLAMPED ? "clamped"
           : k == SLEW_BC_PINNED ? "pinned"
                                 : "spring";
}

/* JSON value of a ratio: a number, or the string "inf". */
static json_t *ratio_json(double r)
{
    return isinf(r) ? json_string("inf") : json_real(r);
}

static int emit_json(const char *out, const slew_bc *bc, const slew_mode *m,
                     const slew_mode_dim *si, size_t n, const double *phys)
{
    json_t *root = json_object(), *arr = json_array();
    int bad = !root || !arr;
    double ratio = bc->kind == SLEW_BC_CLAMPED  ? INFINITY
                   : bc->kind == SLEW_BC_PINNED ? 0.0
                                                : bc->ratio;
    double hub = bc->kind == SLEW_BC_SPRING ? bc->hub_inertia : 0.0;
    bad = bad || json_object_set_new(root, "bc", json_string(bc_name(bc->kind)));
    bad = bad || json_object_set_new(root, "ratio", ratio_json(ratio));
    bad = bad || json_object_set_new(root, "hub_inertia", json_real(hub));
    if (si && !bad) {
        json_t *s = json_object();
        bad = !s || json_object_set_new(root, "si", s) != 0;
        bad = bad || json_object_set_new(s, "length", cli_json_real(phys[0]));
        bad = bad || json_object_set_new(s, "EI", cli_json_real(phys[1]));
        bad = bad || json_object_set_new(s, "rho", cli_json_real(phys[2]));
        bad = bad || json_object_set_new(s, "tau0", cli_json_real(si[0].tau0));
    }
    for (size_t i = 0; i < n && !bad; i++) {
        json_t *o = json_object();
        bad = !o || json_array_append_new(arr, o) != 0;
        bad = bad || json_object_set_new(o, "index", json_integer((json_int_t)(i + 1)));
        const char *k[] = {"beta", "omega", "slope0", "tip", "inertia"};
        double v[] = {m[i].beta, m[i].omega, m[i].slope0, m[i].tip, m[i].inertia};
        for (size_t q = 0; q < 5 && !bad; q++)
            bad = json_object_set_new(o, k[q], cli_json_real(v[q])) != 0;
        if (si) {
            const char *ks[] = {"omega_si", "freq_hz", "slope0_si", "tip_si",
                                "inertia_si"};
            double vs[] = {si[i].omega, si[i].freq, si[i].slope0, si[i].tip,
                           si[i].inertia};
            for (size_t q = 0; q < 5 && !bad; q++)
                bad = json_object_set_new(o, ks[q], cli_json_real(vs[q])) != 0;
        }
    }
    bad = bad || json_object_set(root, "modes", arr) != 0;
    int rc = cli_json_emit(root, bad, "eigen", out);
    json_decref(arr);
    return rc;
}

static int emit_text(const char *out, cli_format fmt, const slew_bc *bc,
                     const slew_mode *m, const slew_mode_dim *si, size_t n)
{
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return -1;
    if (fmt == CLI_FMT_CSV) {
        fputs("index,beta,omega,slope0,tip,inertia", f.fp);
        if (si)
            fputs(",omega_rad_s,freq_hz,slope0_si,tip_si,inertia_si", f.fp);
        fputc('\n', f.fp);
        for (size_t i = 0; i < n; i++) {
            fprintf(f.fp, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g", i + 1, m[i].beta,
                    m[i].omega, m[i].slope0, m[i].tip, m[i].inertia);
            if (si)
                fprintf(f.fp, ",%.17g,%.17g,%.17g,%.17g,%.17g", si[i].omega,
                        si[i].freq, si[i].slope0, si[i].tip, si[i].inertia);
            fputc('\n', f.fp);
        }
    } else {
        if (bc->kind == SLEW_BC_SPRING)
            fprintf(f.fp, "Hub: spring, kL/EI = %.10g, j = %.10g\n", bc->ratio,
                    bc->hub_inertia);
        else
            fprintf(f.fp, "Hub: %s\n", bc_name(bc->kind));
        fprintf(f.fp, "Mass-normalized modes (int phi^2 + j phi'(0)^2 = 1, "
                      "phi(1) > 0); nondimensional%s.\n\n",
                si ? ", then SI" : "");
        fprintf(f.fp, "%6s %22s %22s %22s %22s %22s", "mode", "beta = aL",
                "omega [1/tau0]", "slope0 phi'(0)", "tip phi(1)",
                "inertia int xi phi");
        if (si)
            fprintf(f.fp, " %16s %16s %18s %16s %16s", "omega [rad/s]",
                    "f [Hz]", "Gamma [1/m/kg^.5]", "tip [kg^-.5]",
                    "I [kg^.5 m]");
        fputc('\n', f.fp);
        for (size_t i = 0; i < n; i++) {
            fprintf(f.fp, "%6zu %22.15g %22.15g %22.15g %22.15g %22.15g", i + 1,
                    m[i].beta, m[i].omega, m[i].slope0, m[i].tip,
                    m[i].inertia);
            if (si)
                fprintf(f.fp, " %16.9g %16.9g %18.9g %16.9g %16.9g",
                        si[i].omega, si[i].freq, si[i].slope0, si[i].tip,
                        si[i].inertia);
            fputc('\n', f.fp);
        }
        if (si)
            fprintf(f.fp, "\ntau0 = L^2 sqrt(rho/EI) = %.9g s\n", si[0].tau0);
    }
    return cli_file_close(&f);
}

int cmd_eigen(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"bc", required_argument, NULL, 'b'},
        {"ratio", required_argument, NULL, 'k'},
        {"hub-inertia", required_argument, NULL, 'j'},
        {"modes", required_argument, NULL, 'n'},
        {"length", required_argument, NULL, 'L'},
        {"EI", required_argument, NULL, 'E'},
        {"rho", required_argument, NULL, 'r'},
        {"format", required_argument, NULL, 'f'},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    cli_getopt_reset();
    slew_bc bc = {SLEW_BC_SPRING, 1.0, 0.0};
    int have[3] = {0, 0, 0}; /* --bc, --ratio, --hub-inertia given */
    int nphys = 0;
    double phys[3] = {0, 0, 0};
    int have_phys[3] = {0, 0, 0};
    size_t n = 4;
    const char *out = NULL;
    cli_format fmt = CLI_FMT_DEFAULT;
    int c;
    while ((c = cli_getopt(argc, argv, "o:h", longopts)) != -1) {
        switch (c) {
        case 'n':
            if (cli_size("--modes", optarg, 1, EIGEN_MAX_MODES, &n) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'L':
        case 'E':
        case 'r': {
            int q = c == 'L' ? 0 : c == 'E' ? 1 : 2;
            const char *name[] = {"--length", "--EI", "--rho"};
            if (cli_double(name[q], optarg, 0.0, 1e15, CLI_LO_OPEN,
                           &phys[q]) != 0)
                return CLI_EXIT_USAGE;
            nphys += !have_phys[q];
            have_phys[q] = 1;
            break;
        }
        default: {
            int r = cli_bc_option(c, argv[0], &bc, have);
            if (r < 0)
                r = cli_shared_option(c, help, CLI_FMTS_TEXT, &fmt, &out);
            if (r != CLI_OPT_TAKEN)
                return CLI_OPT_EXIT(r);
            break;
        }
        }
    }
    if (cli_format_resolve(argv[0], &fmt, out, CLI_FMTS_TEXT, 0) != 0)
        return CLI_EXIT_USAGE;
    if (optind < argc)
        return cli_error("eigen: unexpected argument '%s' (see 'slew eigen "
                         "--help')",
                         argv[optind]);
    int bad = cli_bc_finish(argv[0], &bc, have);
    if (bad)
        return bad;
    if (nphys != 0 && nphys != 3)
        return cli_error("eigen: give all of --length, --EI and --rho, or "
                         "none");

    slew_mode *m = malloc(n * sizeof *m);
    slew_mode_dim *si = nphys == 3 ? malloc(n * sizeof *si) : NULL;
    if (!m || (nphys == 3 && !si)) {
        free(m);
        free(si);
        return cli_fail(SLEW_ERR_NOMEM, "eigen");
    }
    int rc = CLI_EXIT_OK;
    slew_status st = slew_modes(&bc, n, m);
    for (size_t i = 0; st == SLEW_OK && si && i < n; i++)
        st = slew_mode_si(&m[i], phys[0], phys[1], phys[2], &si[i]);
    if (st == SLEW_ERR_RANGE && si) {
        rc = CLI_EXIT_USAGE;
        cli_error("eigen: --length %g --EI %g --rho %g: the time unit "
                  "tau0 = L^2 sqrt(rho/EI) or a mode's SI value is not a "
                  "representable number; check the units",
                  phys[0], phys[1], phys[2]);
    } else if (st != SLEW_OK)
        rc = cli_fail(st, "eigen: cannot compute the modes");
    else if (fmt == CLI_FMT_JSON)
        rc = emit_json(out, &bc, m, si, n, phys) == 0 ? CLI_EXIT_OK
                                                       : CLI_EXIT_FAIL;
    else
        rc = emit_text(out, fmt, &bc, m, si, n) == 0 ? CLI_EXIT_OK
                                                      : CLI_EXIT_FAIL;
    free(m);
    free(si);
    return rc;
}
