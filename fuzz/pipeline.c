/* See pipeline.h. Every number a call returns with SLEW_OK must be finite
 * ("non-finite values never leave the library"); failures must be a
 * status, never a crash, a hang or a print. */
#include "pipeline.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REQUIRE(cond)                                                        \
    do {                                                                     \
        if (!(cond))                                                         \
            __builtin_trap();                                                \
    } while (0)

static void finite_all(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        REQUIRE(isfinite(x[i]));
}

static void finite_complex(const double complex *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        REQUIRE(isfinite(creal(x[i])) && isfinite(cimag(x[i])));
}

static void finite_poles(const slew_pole *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        REQUIRE(isfinite(p[i].re) && isfinite(p[i].im));
        REQUIRE(isfinite(p[i].wn) && isfinite(p[i].zeta));
        REQUIRE(p[i].im >= 0);
    }
}

void fuzz_check_message(const char *msg)
{
    REQUIRE(msg && msg[0]);
    REQUIRE(!strpbrk(msg, "\n\r"));
}

static void check_status(slew_status st)
{
    /* every code has its text; an unknown one would be a bug too */
    REQUIRE(st <= SLEW_OK && st >= SLEW_ERR_UNSUPPORTED);
    fuzz_check_message(slew_status_str(st));
}

/* The frequencies a response is checked at (frequencies()). */
enum { NW = 4 };

/* A call's status st, and with SLEW_OK its results finite: n poles,
 * n reals, or a frequency response at the NW frequencies. */
static void check_poles(slew_status st, const slew_pole *p, size_t n)
{
    check_status(st);
    if (st == SLEW_OK)
        finite_poles(p, n);
}

static void check_reals(slew_status st, const double *x, size_t n)
{
    check_status(st);
    if (st == SLEW_OK)
        finite_all(x, n);
}

static void check_response(slew_status st, const double complex H[NW])
{
    check_status(st);
    if (st == SLEW_OK)
        finite_complex(H, NW);
}

/* A few frequencies [rad/s] around the beam's scale. */
static void frequencies(const slew_derived *d, double w[NW])
{
    static const double nd[NW] = {0.0, 0.7, 3.5, 22.0};
    for (size_t i = 0; i < NW; i++)
        w[i] = nd[i] / d->tau0;
}

static void check_model(const slew_model *m, const double w[NW],
                        slew_profile_kind profile)
{
    size_t n = m->ndof, ns = m->nstates;
    /* x = [q; q'], and the armature current last when La > 0 */
    REQUIRE(n >= 1 && (ns == 2 * n || (ns == 2 * n + 1 && m->system.La > 0)));
    finite_all(m->M, n * n);
    finite_all(m->D, n * n);
    finite_all(m->K, n * n);
    finite_all(m->B, n);
    finite_all(m->A, ns * ns);
    finite_all(m->Bu, ns);
    finite_all(m->C, SLEW_OUT_COUNT * ns);
    finite_all(m->Du, SLEW_OUT_COUNT);
    REQUIRE(isfinite(m->rcond_M));

    slew_pole *poles = malloc(ns * sizeof *poles);
    REQUIRE(poles);
    size_t np = 0;
    slew_status st = slew_model_poles(m, poles, &np);
    REQUIRE(st != SLEW_OK || (np >= 1 && np <= ns));
    check_poles(st, poles, np);
    free(poles);

    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        double complex H[NW];
        check_response(slew_model_freqresp(m, (slew_output)o, w, NW, H), H);
    }

    double *x = malloc(ns * sizeof *x);
    REQUIRE(x);
    if (m->closed_loop)
        check_reals(slew_model_equilibrium(m, 1.0, x), x, ns);

    /* A short maneuver: 6 samples over about one beam period. */
    enum { NS = 6 };
    slew_profile prof = {profile, 1.0, 2.0 * m->derived.tau0};
    slew_sim *sim = NULL;
    st = slew_sim_create(m, &prof, m->derived.tau0 / 3, NULL,
                         SLEW_SIM_AUTO, &sim);
    check_status(st);
    if (st == SLEW_OK) {
        slew_sim_info info;
        slew_sim_get_info(sim, &info);
        REQUIRE(isfinite(info.rcond_modal) && isfinite(info.hold_error));
        REQUIRE(isfinite(info.w_max) && isfinite(info.w_min));
        REQUIRE(isfinite(info.nyquist_ratio));
        double t[NS], u[NS], y[NS * SLEW_OUT_COUNT];
        double *xs = malloc(NS * ns * sizeof *xs);
        REQUIRE(xs);
        st = slew_sim_run(sim, NS, t, u, y, xs);
        check_status(st);
        if (st == SLEW_OK) {
            finite_all(t, NS);
            finite_all(u, NS);
            finite_all(y, NS * SLEW_OUT_COUNT);
            finite_all(xs, NS * ns);
        }
        free(xs);
        slew_sim_free(&sim);
        REQUIRE(sim == NULL);
    }
    free(x);
}

void fuzz_pipeline(const slew_system *sys, size_t modes, unsigned kinds,
                   slew_profile_kind profile)
{
    const char *bad = NULL;
    slew_status st = slew_system_check(sys, &bad);
    check_status(st);
    if (bad)
        fuzz_check_message(bad);
    slew_derived d;
    st = slew_system_derive(sys, &d);
    check_status(st);
    if (st != SLEW_OK)
        return;
    REQUIRE(isfinite(d.k) && isfinite(d.b_v) && isfinite(d.J));
    REQUIRE(isfinite(d.I_b) && isfinite(d.ratio));
    REQUIRE(isfinite(d.hub_inertia_nd) && isfinite(d.damping_nd));
    REQUIRE(isfinite(d.tau0) && d.tau0 > 0);
    REQUIRE(d.paper_case >= 1 && d.paper_case <= 3);

    /* The modes of the system's own hub condition. */
    slew_bc bc = {.kind = SLEW_BC_SPRING,
                  .ratio = d.ratio,
                  .hub_inertia = d.hub_inertia_nd,
                  .tip_mass = d.tip_mass_nd,
                  .tip_inertia = d.tip_inertia_nd,
                  .tip_offset = d.tip_offset_nd};
    slew_mode mode[8];
    size_t nm = modes < 8 ? modes : 8;
    st = slew_modes(&bc, nm, mode);
    check_status(st);
    for (size_t i = 0; st == SLEW_OK && i < nm; i++) {
        REQUIRE(isfinite(mode[i].beta) && isfinite(mode[i].omega));
        REQUIRE(isfinite(mode[i].slope0) && isfinite(mode[i].tip));
        REQUIRE(isfinite(mode[i].inertia));
        slew_mode_si dim;
        slew_status sd = slew_mode_to_si(&mode[i], sys->length, sys->EI,
                                      sys->rho, &dim);
        check_status(sd);
        if (sd == SLEW_OK)
            REQUIRE(isfinite(dim.omega) && isfinite(dim.slope0) &&
                    isfinite(dim.tip) && isfinite(dim.inertia) &&
                    isfinite(dim.tau0));
    }

    double w[NW];
    frequencies(&d, w);
    for (int k = 0; k < SLEW_MODEL_KIND_COUNT; k++) {
        if (!(kinds >> k & 1u))
            continue;
        slew_model *m = NULL;
        double rcond;
        st = slew_model_create(sys, (slew_model_kind)k, modes, &m, &rcond);
        check_status(st);
        if (st != SLEW_OK) {
            REQUIRE(m == NULL);
            continue;
        }
        REQUIRE(m && m->kind != SLEW_MODEL_AUTO);
        check_model(m, w, profile);
        slew_model_free(&m);
        REQUIRE(m == NULL);
    }

    slew_exact_nd nd;
    st = slew_exact_params(sys, &nd);
    check_status(st);
    if (st == SLEW_OK)
        REQUIRE(isfinite(nd.ratio) && isfinite(nd.hub_inertia) &&
                isfinite(nd.damping));

    enum { NEXACT = 3 };
    slew_pole ex[NEXACT];
    size_t counted = 0;
    check_poles(slew_exact_poles(sys, NEXACT, ex, &counted), ex, NEXACT);
    for (int o = 0; o < SLEW_OUT_COUNT; o++) {
        double complex H[NW];
        check_response(slew_exact_freqresp(sys, (slew_output)o, w, NW, H), H);
    }
}
