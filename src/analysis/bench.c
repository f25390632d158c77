/* The workloads of `slew bench` (slew_bench.h): each builds its problem,
 * times it in-process and sums a checksum of every result. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis_internal.h"
#include "slew_bench.h"

/* A pass shorter than this is repeated and the mean reported, so that a
 * sub-millisecond workload is not timed on a cold machine or at the
 * clock's resolution; the repeats stop after REPEAT_MAX_SECONDS. */
#define REPEAT_SECONDS 0.2
#define REPEAT_MAX_SECONDS 10.0

typedef struct {
    double wall, cpu;
} stamp;

static double clock_seconds(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static stamp now(void)
{
    return (stamp){clock_seconds(CLOCK_MONOTONIC),
                   clock_seconds(CLOCK_PROCESS_CPUTIME_ID)};
}

/* Starts *out for a run of kind; empties detail. */
static void start(slew_bench_result *out, slew_bench_kind kind, size_t size,
                  size_t modes, slew_detail *detail)
{
    memset(out, 0, sizeof *out);
    out->kind = kind;
    out->size = size;
    out->modes = modes;
    if (detail)
        detail->text[0] = '\0';
}

/* A failed run: the result zeroed, st returned. */
static slew_status failed(slew_bench_result *out, slew_status st)
{
    memset(out, 0, sizeof *out);
    return st;
}

void slew_bench_eigen_defaults(slew_bench_eigen_spec *spec)
{
    *spec = (slew_bench_eigen_spec){.ratios = 1000, .modes = 1000};
}

/* One pass over the ratios: the sum of all roots into *sum. */
static slew_status eigen_pass(const slew_bench_eigen_spec *spec, double *beta,
                              slew_bench_progress progress, void *ctx,
                              double *sum, slew_detail *detail)
{
    const size_t M = spec->ratios, N = spec->modes;
    /* Progress for a pass of about a second or more, at most 100 calls,
     * so that it does not weigh on the timing. */
    const int slow = progress && (double)M * (double)N > 1.5e7;
    const size_t every = M / 100 + 1;
    double s = 0.0;
    for (size_t i = 0; i < M; i++) {
        if (slow && i % every == 0)
            progress((double)i / (double)M, ctx);
        double e = M > 1 ? -3.0 + 6.0 * (double)i / (double)(M - 1) : -3.0;
        slew_bc bc = {.kind = SLEW_BC_SPRING, .ratio = pow(10.0, e)};
        slew_status st = slew_eigen_roots(&bc, N, beta);
        if (st != SLEW_OK)
            return slew_detail_set_(detail, st, "kL/EI = %g: %s", bc.ratio,
                                    slew_status_str(st));
        for (size_t k = 0; k < N; k++)
            s += beta[k];
    }
    *sum = s;
    return SLEW_OK;
}

slew_status slew_bench_eigen(const slew_bench_eigen_spec *spec,
                             slew_bench_progress progress, void *ctx,
                             slew_bench_result *out, slew_detail *detail)
{
    if (!spec || !out || spec->ratios < 1 || spec->modes < 1)
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "ratios and modes must be at least 1");
    start(out, SLEW_BENCH_EIGEN, spec->ratios, spec->modes, detail);
    double *beta = malloc(spec->modes * sizeof *beta);
    if (!beta)
        return failed(out, SLEW_ERR_NOMEM);
    const stamp begin = now();
    stamp sum = {0, 0};
    for (int timed = 0;; timed = 1) {
        const stamp t0 = now();
        slew_status st =
            eigen_pass(spec, beta, progress, ctx, &out->checksum, detail);
        if (st != SLEW_OK) {
            free(beta);
            return failed(out, st);
        }
        const stamp t1 = now();
        if (!timed) {
            out->cold_seconds = t1.wall - t0.wall;
            if (t1.wall - t0.wall >= REPEAT_SECONDS) {
                sum = (stamp){t1.wall - t0.wall, t1.cpu - t0.cpu};
                out->passes = 1; /* long enough to time as it is */
                break;
            }
            continue;
        }
        out->passes++;
        sum.wall += t1.wall - t0.wall;
        sum.cpu += t1.cpu - t0.cpu;
        if (sum.wall >= REPEAT_SECONDS ||
            t1.wall - begin.wall >= REPEAT_MAX_SECONDS)
            break;
    }
    free(beta);
    if (progress && (double)spec->ratios * (double)spec->modes > 1.5e7)
        progress(1.0, ctx);
    out->count = spec->ratios * spec->modes;
    out->seconds = sum.wall / (double)out->passes;
    out->cpu_seconds = sum.cpu / (double)out->passes;
    if (!(out->seconds > 0))
        out->seconds = 1e-9; /* the clock's resolution */
    return SLEW_OK;
}

void slew_bench_step_defaults(slew_bench_step_spec *spec)
{
    *spec = (slew_bench_step_spec){
        .modes = 10, .steps = 2000000, .form = SLEW_SIM_AUTO};
}

slew_status slew_bench_step(const slew_bench_step_spec *spec,
                            slew_bench_progress progress, void *ctx,
                            slew_bench_result *out, slew_detail *detail)
{
    if (!spec || !out || spec->modes < 1 || spec->steps < 1)
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "modes and steps must be at least 1");
    start(out, SLEW_BENCH_STEP, spec->steps, spec->modes, detail);
    slew_system sys;
    slew_system_default(&sys);
    slew_model *m = NULL;
    slew_status st =
        slew_model_create(&sys, SLEW_MODEL_CASE1, spec->modes, &m, NULL);
    if (st != SLEW_OK)
        return failed(out, slew_detail_set_(detail, st,
                                            "case1 model with %zu modes: %s",
                                            spec->modes, slew_status_str(st)));
    const slew_profile p = {SLEW_PROFILE_STEP, 1.0, 0.0};
    slew_sim *s = NULL;
    st = slew_sim_create(m, &p, 1e-4, NULL, spec->form, &s);
    slew_model_free(&m);
    if (st != SLEW_OK)
        return failed(out, slew_detail_set_(detail, st, "discretization: %s",
                                            slew_status_str(st)));
    enum { CHUNK = 4096 };
    double *t = malloc(CHUNK * sizeof *t), *u = malloc(CHUNK * sizeof *u);
    double *y = malloc(CHUNK * SLEW_OUT_COUNT * sizeof *y);
    double check = 0.0;
    const stamp t0 = now();
    double reported = -1.0; /* when progress was last called */
    st = t && u && y ? SLEW_OK : SLEW_ERR_NOMEM;
    for (size_t done = 0; done < spec->steps && st == SLEW_OK;) {
        size_t n = spec->steps - done < CHUNK ? spec->steps - done : CHUNK;
        st = slew_sim_run(s, n, t, u, y, NULL);
        check += y[(n - 1) * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE];
        done += n;
        const double tn = clock_seconds(CLOCK_MONOTONIC);
        if (progress && tn - (reported < 0 ? t0.wall : reported) > 0.25) {
            progress((double)done / (double)spec->steps, ctx);
            reported = tn;
        }
    }
    const stamp t1 = now();
    free(t);
    free(u);
    free(y);
    slew_sim_free(&s);
    if (reported >= 0)
        progress(1.0, ctx);
    if (st == SLEW_OK && !isfinite(check))
        st = SLEW_ERR_RANGE;
    if (st != SLEW_OK)
        return failed(out, st == SLEW_ERR_NOMEM
                               ? st
                               : slew_detail_set_(detail, st, "stepping: %s",
                                                  slew_status_str(st)));
    out->count = spec->steps;
    out->passes = 1;
    out->seconds = out->cold_seconds = t1.wall - t0.wall;
    out->cpu_seconds = t1.cpu - t0.cpu;
    out->checksum = check;
    return SLEW_OK;
}

void slew_bench_locus_defaults(slew_bench_locus_spec *spec)
{
    *spec = (slew_bench_locus_spec){
        .points = 200, .modes = 6, .from = 0.5, .to = 5.0};
}

/* One locus: its values and checksum into out. */
static slew_status locus_pass(const slew_system *sys,
                              const slew_bench_locus_spec *spec,
                              slew_bench_result *out, slew_detail *detail)
{
    slew_analysis_settings set;
    slew_analysis_defaults(&set);
    const slew_model_choice exact = {.exact = 1};
    slew_locus *l = NULL;
    slew_status st = slew_analysis_locus(sys, SLEW_LOCUS_KP, spec->from,
                                         spec->to, spec->points, &exact, 1,
                                         spec->modes, &set, &l, detail);
    if (st != SLEW_OK)
        return st;
    double sum = 0.0;
    const slew_locus_series *sr = &l->series[0];
    for (size_t i = 0; i < l->nvalues * sr->npoles; i++)
        sum += sr->poles[i].re + sr->poles[i].im;
    out->count = l->nvalues;
    out->checksum = sum;
    slew_locus_free(&l);
    return SLEW_OK;
}

slew_status slew_bench_locus(const slew_bench_locus_spec *spec,
                             slew_bench_progress progress, void *ctx,
                             slew_bench_result *out, slew_detail *detail)
{
    (void)progress; /* a pass takes milliseconds */
    (void)ctx;
    if (!spec || !out || spec->points < 1 || spec->modes < 1 ||
        !(spec->from >= 0) || !(spec->to > spec->from))
        return slew_detail_set_(detail, SLEW_ERR_ARG,
                                "points and modes must be at least 1 and "
                                "0 <= from < to");
    start(out, SLEW_BENCH_LOCUS, spec->points, spec->modes, detail);
    slew_system sys;
    slew_system_default(&sys);
    stamp t0 = now();
    slew_status st = locus_pass(&sys, spec, out, detail);
    if (st != SLEW_OK)
        return failed(out, st);
    out->cold_seconds = now().wall - t0.wall;
    stamp warm = {0, 0};
    while (warm.wall < REPEAT_SECONDS && out->passes < 1000) {
        t0 = now();
        st = locus_pass(&sys, spec, out, detail);
        if (st != SLEW_OK)
            return failed(out, st);
        const stamp t1 = now();
        warm.wall += t1.wall - t0.wall;
        warm.cpu += t1.cpu - t0.cpu;
        out->passes++;
    }
    out->seconds = warm.wall / (double)out->passes;
    out->cpu_seconds = warm.cpu / (double)out->passes;
    return SLEW_OK;
}

void slew_bench_sim_defaults(slew_bench_sim_spec *spec)
{
    slew_nlsim_spec nl;
    slew_nlsim_spec_default(&nl);
    *spec = (slew_bench_sim_spec){
        .modes = 10, .rtol = nl.rtol, .integrator = SLEW_NLSIM_AUTO};
}

slew_status slew_bench_sim(const slew_bench_sim_spec *spec,
                           slew_bench_progress progress, void *ctx,
                           slew_bench_result *out, slew_detail *detail)
{
    (void)progress; /* a run takes a fraction of a second */
    (void)ctx;
    if (!spec || !out)
        return slew_detail_set_(detail, SLEW_ERR_ARG, "no spec");
    start(out, SLEW_BENCH_SIM, spec->modes, spec->modes, detail);
    slew_system sys;
    slew_system_default(&sys);
    sys.friction_static = 0.05;
    sys.friction_coulomb = 0.03;
    sys.vmax = 20;
    slew_nlsim_spec nl;
    slew_nlsim_spec_default(&nl);
    nl.modes = spec->modes;
    nl.rtol = spec->rtol;
    nl.integrator = spec->integrator;
    nl.profile = (slew_profile){SLEW_PROFILE_CYCLOIDAL, 1.0, 1.0};
    nl.tend = 10;
    nl.dt = 0.01;
    slew_time_response *r = NULL;
    const stamp t0 = now();
    slew_status st = slew_analysis_nlsim(&sys, &nl, NULL, &r, &out->sim,
                                         detail);
    const stamp t1 = now();
    if (st != SLEW_OK)
        return failed(out, st);
    double sum = 0.0;
    for (size_t k = 0; k < r->samples; k++)
        sum += r->series[0].y[k * SLEW_OUT_COUNT + SLEW_OUT_HUB_ANGLE];
    slew_time_response_free(&r);
    out->count = out->sim.steps;
    out->passes = 1;
    out->seconds = out->cold_seconds = t1.wall - t0.wall;
    out->cpu_seconds = t1.cpu - t0.cpu;
    out->checksum = sum;
    return SLEW_OK;
}
