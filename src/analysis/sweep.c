/* Parameter sweeps (slew_sweep.h): the system's keys by name, the points
 * of a grid, a table or a Monte Carlo draw, and the rows computed for a
 * block of them on OpenMP threads. Every point depends on its index alone
 * (Monte Carlo seeds GSL's generator per point), so rows are identical for
 * every thread count and every sharding. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "slew_analysis.h"
#include "slew_sweep.h"

/* ---------------------------------------------------------------------- */
/* System keys                                                             */

typedef struct {
    const char *name, *unit;
    size_t offset;
} key_def;

#define KEY_(name, field, unit) {name, unit, offsetof(slew_system, field)}
static const key_def keys[] = {
    KEY_("beam.length", length, "m"),
    KEY_("beam.EI", EI, "N m^2"),
    KEY_("beam.rho", rho, "kg/m"),
    KEY_("beam.kelvin_voigt", kelvin_voigt, "s"),
    KEY_("beam.modal_damping", modal_damping, "-"),
    KEY_("motor.Kt", Kt, "N m/A"),
    KEY_("motor.Kb", Kb, "V s/rad"),
    KEY_("motor.Ra", Ra, "ohm"),
    KEY_("motor.Im", Im, "kg m^2"),
    KEY_("motor.cv", cv, "N m s/rad"),
    KEY_("motor.La", La, "H"),
    KEY_("gear.ratio", gear_ratio, "-"),
    KEY_("hub.inertia", hub_inertia, "kg m^2"),
    KEY_("servo.Kp", Kp, "V/rad"),
    KEY_("servo.Kv", Kv, "V s/rad"),
    KEY_("payload.mass", payload_mass, "kg"),
    KEY_("payload.inertia", payload_inertia, "kg m^2"),
    KEY_("payload.offset", payload_offset, "m"),
    KEY_("shaft.stiffness", shaft_stiffness, "N m/rad"),
    KEY_("sensor.gauge_at", gauge_at, "m"),
    KEY_("sensor.thickness", thickness, "m"),
    KEY_("friction.static", friction_static, "N m"),
    KEY_("friction.coulomb", friction_coulomb, "N m"),
    KEY_("amplifier.vmax", vmax, "V"),
    KEY_("amplifier.imax", imax, "A"),
    KEY_("gear.backlash", backlash, "rad"),
    KEY_("controller.sample_rate", sample_rate, "Hz"),
    KEY_("controller.encoder_counts", encoder_counts, "-"),
};
#define NKEYS (sizeof keys / sizeof keys[0])

size_t slew_system_key_count(void)
{
    return NKEYS;
}

const char *slew_system_key_name(size_t i)
{
    return i < NKEYS ? keys[i].name : "";
}

const char *slew_system_key_unit(size_t i)
{
    return i < NKEYS ? keys[i].unit : "";
}

slew_status slew_system_key_find(const char *name, size_t *i)
{
    if (!name || !i)
        return SLEW_ERR_ARG;
    size_t hits = 0;
    for (size_t k = 0; k < NKEYS; k++) {
        const char *bare = strchr(keys[k].name, '.') + 1;
        if (strcasecmp(name, keys[k].name) == 0) {
            *i = k;
            return SLEW_OK;
        }
        if (strcasecmp(name, bare) == 0) {
            *i = k;
            hits++;
        }
    }
    return hits == 1 ? SLEW_OK : hits ? SLEW_ERR_RANGE : SLEW_ERR_ARG;
}

double slew_system_key_get(const slew_system *sys, size_t i)
{
    double v = 0;
    if (sys && i < NKEYS)
        memcpy(&v, (const char *)sys + keys[i].offset, sizeof v);
    return v;
}

void slew_system_key_set(slew_system *sys, size_t i, double value)
{
    if (sys && i < NKEYS)
        memcpy((char *)sys + keys[i].offset, &value, sizeof value);
}

/* ---------------------------------------------------------------------- */
/* Points                                                                  */

typedef enum { MODE_NONE, MODE_GRID, MODE_SAMPLES, MODE_MONTE_CARLO } mode;

typedef struct {
    double from, to;
    size_t n;
    int log;
} axis;

typedef struct {
    slew_dist_kind kind;
    double a, b;
} dist;

/* The computed columns after the keys. */
static const char *const derived_names[] = {
    "k", "b_v", "J", "I_b", "ratio", "hub_inertia_nd", "damping_nd", "tau0"};
#define NDERIVED (sizeof derived_names / sizeof derived_names[0])
static const slew_model_kind compare_kinds[] = {
    SLEW_MODEL_CASE1, SLEW_MODEL_CASE2, SLEW_MODEL_CASE3, SLEW_MODEL_SERVO};
#define NCOMPARE (sizeof compare_kinds / sizeof compare_kinds[0])
static const char *const metric_names[] = {
    "rise_time", "settling_time", "overshoot", "peak_tip_deflection",
    "residual_tip_vibration", "peak_voltage", "peak_current"};
#define NMETRICS (sizeof metric_names / sizeof metric_names[0])

struct slew_sweep {
    slew_system base;
    mode mode;
    size_t nkeys, key[SLEW_SWEEP_MAX_KEYS];
    axis ax[SLEW_SWEEP_MAX_KEYS]; /* MODE_GRID */
    dist ds[SLEW_SWEEP_MAX_KEYS]; /* MODE_MONTE_CARLO */
    double *table;                /* MODE_SAMPLES: npoints x nkeys */
    size_t npoints;
    unsigned long seed;
    unsigned what;
    size_t modes;
    slew_profile profile; /* METRICS */
    size_t ncols;
    char (*names)[32];
};

slew_status slew_sweep_create(const slew_system *base, slew_sweep **out)
{
    if (!out)
        return SLEW_ERR_ARG;
    *out = NULL;
    slew_status st = slew_system_check(base, NULL);
    if (st != SLEW_OK)
        return st;
    slew_sweep *sw = calloc(1, sizeof *sw);
    if (!sw)
        return SLEW_ERR_NOMEM;
    sw->base = *base;
    sw->profile = (slew_profile){SLEW_PROFILE_STEP, 1.0, NAN};
    *out = sw;
    return SLEW_OK;
}

void slew_sweep_free(slew_sweep **sw)
{
    if (!sw || !*sw)
        return;
    free((*sw)->table);
    free((*sw)->names);
    free(*sw);
    *sw = NULL;
}

static int has_key(const slew_sweep *sw, size_t key)
{
    for (size_t k = 0; k < sw->nkeys; k++)
        if (sw->key[k] == key)
            return 1;
    return 0;
}

/* A key may join: known, not there yet, room left, and the sweep in mode
 * m (or still empty). */
static slew_status add_key(slew_sweep *sw, size_t key, mode m)
{
    if (!sw || key >= NKEYS || has_key(sw, key) ||
        sw->nkeys == SLEW_SWEEP_MAX_KEYS ||
        (sw->mode != MODE_NONE && sw->mode != m))
        return SLEW_ERR_ARG;
    sw->mode = m;
    sw->key[sw->nkeys] = key;
    return SLEW_OK;
}

slew_status slew_sweep_grid(slew_sweep *sw, size_t key, double from,
                            double to, size_t n, int log)
{
    if (!isfinite(from) || !isfinite(to) || n < 1 ||
        (log && !(from > 0 && to > 0)))
        return SLEW_ERR_ARG;
    size_t np = sw && sw->mode == MODE_GRID ? sw->npoints : 1;
    if (np > SLEW_SWEEP_MAX_POINTS / n)
        return SLEW_ERR_RANGE;
    slew_status st = add_key(sw, key, MODE_GRID);
    if (st != SLEW_OK)
        return st;
    sw->ax[sw->nkeys++] = (axis){from, to, n, log != 0};
    sw->npoints = np * n;
    return SLEW_OK;
}

slew_status slew_sweep_samples(slew_sweep *sw, const size_t *key,
                               size_t nkeys, const double *values,
                               size_t npoints)
{
    if (!sw || !key || !values || nkeys == 0 || npoints == 0 ||
        sw->mode != MODE_NONE || nkeys > SLEW_SWEEP_MAX_KEYS ||
        npoints > SLEW_SWEEP_MAX_POINTS / nkeys)
        return SLEW_ERR_ARG;
    for (size_t k = 0; k < nkeys; k++) {
        slew_status st = add_key(sw, key[k], MODE_SAMPLES);
        if (st != SLEW_OK)
            return st;
        sw->nkeys++;
    }
    sw->table = malloc(npoints * nkeys * sizeof *sw->table);
    if (!sw->table)
        return SLEW_ERR_NOMEM;
    memcpy(sw->table, values, npoints * nkeys * sizeof *sw->table);
    sw->npoints = npoints;
    return SLEW_OK;
}

slew_status slew_sweep_monte_carlo(slew_sweep *sw, size_t npoints,
                                   unsigned long seed)
{
    if (!sw || npoints == 0 || npoints > SLEW_SWEEP_MAX_POINTS ||
        (sw->mode != MODE_NONE && sw->mode != MODE_MONTE_CARLO))
        return SLEW_ERR_ARG;
    sw->mode = MODE_MONTE_CARLO;
    sw->npoints = npoints;
    sw->seed = seed;
    return SLEW_OK;
}

slew_status slew_sweep_dist(slew_sweep *sw, size_t key, slew_dist_kind kind,
                            double a, double b)
{
    if (!sw || sw->mode != MODE_MONTE_CARLO || !isfinite(a) || !isfinite(b))
        return SLEW_ERR_ARG;
    if ((kind == SLEW_DIST_UNIFORM && !(a < b)) ||
        (kind != SLEW_DIST_UNIFORM && !(b > 0)) ||
        (kind != SLEW_DIST_NORMAL && kind != SLEW_DIST_UNIFORM &&
         kind != SLEW_DIST_LOGNORMAL))
        return SLEW_ERR_ARG;
    slew_status st = add_key(sw, key, MODE_MONTE_CARLO);
    if (st != SLEW_OK)
        return st;
    sw->ds[sw->nkeys++] = (dist){kind, a, b};
    return SLEW_OK;
}

slew_status slew_sweep_profile(slew_sweep *sw, const slew_profile *p)
{
    if (!sw || !p)
        return SLEW_ERR_ARG;
    slew_profile q = *p;
    if (isnan(q.duration))
        q.duration = 1.0; /* only to check the rest */
    slew_status st = slew_profile_check(&q);
    if (st != SLEW_OK)
        return st;
    sw->profile = *p;
    return SLEW_OK;
}

slew_status slew_sweep_columns(slew_sweep *sw, unsigned what, size_t modes)
{
    unsigned all = SLEW_SWEEP_DERIVED | SLEW_SWEEP_POLES | SLEW_SWEEP_COMPARE |
                   SLEW_SWEEP_METRICS;
    if (!sw || what == 0 || (what & ~all))
        return SLEW_ERR_ARG;
    if ((what & ~(unsigned)SLEW_SWEEP_DERIVED) && !(modes >= 1 && modes <= 1000))
        return SLEW_ERR_ARG;
    size_t nc = sw->nkeys + (what & SLEW_SWEEP_DERIVED ? NDERIVED : 0) +
                (what & SLEW_SWEEP_POLES ? 2 * modes : 0) +
                (what & SLEW_SWEEP_COMPARE ? NCOMPARE : 0) +
                (what & SLEW_SWEEP_METRICS ? NMETRICS : 0);
    char(*names)[32] = calloc(nc, sizeof *names);
    if (!names)
        return SLEW_ERR_NOMEM;
    size_t c = 0;
    for (size_t k = 0; k < sw->nkeys; k++)
        snprintf(names[c++], 32, "%s", keys[sw->key[k]].name);
    if (what & SLEW_SWEEP_DERIVED)
        for (size_t k = 0; k < NDERIVED; k++)
            snprintf(names[c++], 32, "%s", derived_names[k]);
    if (what & SLEW_SWEEP_POLES)
        for (size_t i = 1; i <= modes; i++) {
            snprintf(names[c++], 32, "wn%zu", i);
            snprintf(names[c++], 32, "zeta%zu", i);
        }
    if (what & SLEW_SWEEP_COMPARE)
        for (size_t k = 0; k < NCOMPARE; k++)
            snprintf(names[c++], 32, "%s_pole_error",
                     slew_model_name(compare_kinds[k]));
    if (what & SLEW_SWEEP_METRICS)
        for (size_t k = 0; k < NMETRICS; k++)
            snprintf(names[c++], 32, "%s", metric_names[k]);
    free(sw->names);
    sw->names = names;
    sw->what = what;
    sw->modes = modes;
    sw->ncols = nc;
    return SLEW_OK;
}

size_t slew_sweep_points(const slew_sweep *sw)
{
    return sw ? sw->npoints : 0;
}

size_t slew_sweep_ncols(const slew_sweep *sw)
{
    return sw ? sw->ncols : 0;
}

size_t slew_sweep_nkeys(const slew_sweep *sw)
{
    return sw ? sw->nkeys : 0;
}

const char *slew_sweep_col_name(const slew_sweep *sw, size_t col)
{
    return sw && col < sw->ncols ? sw->names[col] : "";
}

void slew_sweep_shard(const slew_sweep *sw, size_t i, size_t n, size_t *first,
                      size_t *count)
{
    size_t np = slew_sweep_points(sw);
    if (n == 0 || i < 1 || i > n) {
        *first = *count = 0;
        return;
    }
    /* floor(np (i - 1) / n) without overflow for np < 2^40, n < 2^20 */
    size_t q = np / n, r = np % n;
    size_t lo = (i - 1) * q + ((i - 1) * r) / n;
    size_t hi = i * q + (i * r) / n;
    *first = lo;
    *count = hi - lo;
}

/* A 64-bit mix of (seed, point) (SplitMix64's finalizer), so that
 * neighbouring points seed GSL's generator far apart. */
static unsigned long point_seed(unsigned long seed, size_t point)
{
    uint64_t z = (uint64_t)seed + 0x9E3779B97F4A7C15ull * ((uint64_t)point + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (unsigned long)(z ^ (z >> 31));
}

/* The varied keys' values at point p into v[0..nkeys-1]. */
static void point_values(const slew_sweep *sw, size_t p, gsl_rng *rng,
                         double *v)
{
    switch (sw->mode) {
    case MODE_GRID: {
        size_t rest = p;
        for (size_t k = sw->nkeys; k-- > 0;) {
            const axis *a = &sw->ax[k];
            size_t i = rest % a->n;
            rest /= a->n;
            double t = a->n > 1 ? (double)i / (double)(a->n - 1) : 0.0;
            v[k] = a->log ? a->from * pow(a->to / a->from, t)
                          : a->from + t * (a->to - a->from);
            if (i + 1 == a->n && a->n > 1)
                v[k] = a->to; /* the end point exactly */
        }
        break;
    }
    case MODE_SAMPLES:
        memcpy(v, sw->table + p * sw->nkeys, sw->nkeys * sizeof *v);
        break;
    case MODE_MONTE_CARLO:
        gsl_rng_set(rng, point_seed(sw->seed, p));
        for (size_t k = 0; k < sw->nkeys; k++) {
            const dist *d = &sw->ds[k];
            v[k] = d->kind == SLEW_DIST_NORMAL
                       ? d->a + gsl_ran_gaussian(rng, d->b)
                   : d->kind == SLEW_DIST_UNIFORM
                       ? gsl_ran_flat(rng, d->a, d->b)
                       : gsl_ran_lognormal(rng, d->a, d->b);
        }
        break;
    case MODE_NONE:
        break;
    }
}

/* A point without results: status and "stage: reason". */
static void fail_row(slew_sweep_row *row, slew_status st, const char *stage,
                     const char *why)
{
    row->status = st;
    snprintf(row->why, sizeof row->why, "%s: %.140s", stage, why);
}

/* One point; rng is the thread's generator. */
static void compute_point(const slew_sweep *sw, size_t p, gsl_rng *rng,
                          slew_sweep_row *row, slew_pole *poles)
{
    row->point = p;
    row->status = SLEW_OK;
    row->why[0] = '\0';
    double *v = row->values;
    unsigned char *have = row->have;
    memset(have, 0, sw->ncols);
    point_values(sw, p, rng, v);
    memset(have, 1, sw->nkeys);
    slew_system sys = sw->base;
    for (size_t k = 0; k < sw->nkeys; k++)
        slew_system_key_set(&sys, sw->key[k], v[k]);
    const char *bad = NULL;
    slew_status st = slew_system_check(&sys, &bad);
    if (st != SLEW_OK) {
        fail_row(row, st, "system", bad ? bad : slew_status_str(st));
        return;
    }
    size_t c = sw->nkeys;
    if (sw->what & SLEW_SWEEP_DERIVED) {
        slew_derived d;
        slew_system_derive(&sys, &d);
        const double dv[NDERIVED] = {d.k,     d.b_v,           d.J,
                                     d.I_b,   d.ratio,         d.hub_inertia_nd,
                                     d.damping_nd, d.tau0};
        memcpy(v + c, dv, sizeof dv);
        memset(have + c, 1, NDERIVED);
        c += NDERIVED;
    }
    if (sw->what & SLEW_SWEEP_POLES) {
        st = slew_exact_poles(&sys, sw->modes, poles, NULL);
        if (st != SLEW_OK) {
            fail_row(row, st, "exact poles", slew_status_str(st));
            return;
        }
        for (size_t i = 0; i < sw->modes; i++) {
            v[c] = poles[i].wn;
            v[c + 1] = poles[i].zeta;
            have[c] = have[c + 1] = 1;
            c += 2;
        }
    }
    if (sw->what & SLEW_SWEEP_COMPARE) {
        slew_compare *cmp = NULL;
        st = slew_compare_create(&sys, compare_kinds, NCOMPARE, sw->modes,
                              sw->modes, &cmp);
        if (st != SLEW_OK) {
            fail_row(row, st, "compare", slew_status_str(st));
            return;
        }
        for (size_t k = 0; k < NCOMPARE; k++, c++) {
            const slew_compare_row *r = &cmp->rows[k];
            if (r->status != SLEW_OK)
                continue; /* a model that cannot be built: absent */
            double worst = 0;
            for (size_t i = 0; i < r->npoles; i++)
                worst = fmax(worst, r->pole_rel_errors[i]);
            v[c] = worst;
            have[c] = 1;
        }
        slew_compare_free(&cmp);
    }
    if (sw->what & SLEW_SWEEP_METRICS) {
        slew_time_spec spec = {.modes = sw->modes, .profile = sw->profile,
                               .tend = NAN, .dt = NAN};
        slew_time_response *tr = NULL;
        slew_detail det;
        st = slew_analysis_time(&sys, &spec, NULL, &tr, &det);
        if (st != SLEW_OK) {
            fail_row(row, st, "metrics", det.text);
            return;
        }
        const slew_time_metrics *m = &tr->series[0].metrics;
        const double mv[NMETRICS] = {m->rise_time,     m->settling_time,
                                     m->overshoot,     m->peak_tip_defl,
                                     m->residual_tip,  m->peak_voltage,
                                     m->peak_current};
        const int mh[NMETRICS] = {(m->have & SLEW_METRIC_RISE) != 0,
                                  (m->have & SLEW_METRIC_SETTLING) != 0,
                                  (m->have & SLEW_METRIC_OVERSHOOT) != 0, 1,
                                  (m->have & SLEW_METRIC_RESIDUAL) != 0, 1, 1};
        for (size_t k = 0; k < NMETRICS; k++, c++) {
            v[c] = mh[k] ? mv[k] : 0;
            have[c] = (unsigned char)mh[k];
        }
        slew_time_response_free(&tr);
    }
}

slew_status slew_sweep_rows_alloc(const slew_sweep *sw, size_t count,
                                  slew_sweep_row **rows)
{
    if (!sw || !rows || count == 0 || sw->ncols == 0)
        return SLEW_ERR_ARG;
    *rows = calloc(count, sizeof **rows);
    double *vals = calloc(count * sw->ncols, sizeof *vals);
    unsigned char *have = calloc(count * sw->ncols, 1);
    if (!*rows || !vals || !have) {
        free(*rows);
        free(vals);
        free(have);
        *rows = NULL;
        return SLEW_ERR_NOMEM;
    }
    for (size_t i = 0; i < count; i++) {
        (*rows)[i].values = vals + i * sw->ncols;
        (*rows)[i].have = have + i * sw->ncols;
    }
    return SLEW_OK;
}

void slew_sweep_rows_free(slew_sweep_row **rows, size_t count)
{
    (void)count;
    if (!rows || !*rows)
        return;
    free((*rows)[0].values);
    free((*rows)[0].have);
    free(*rows);
    *rows = NULL;
}

/* Per-thread buffers of compute_point: a generator and the poles. */
typedef struct {
    gsl_rng *rng;
    slew_pole *poles;
} point_scratch;

/* A taus2 generator, or NULL when out of memory. gsl_rng_alloc would
 * call GSL's error handler, whose default aborts the process, and
 * switching the handler off is process-wide (not for a thread of a
 * team); gsl_rng is a public struct of two pointers, freed by
 * gsl_rng_free with free(). */
static gsl_rng *rng_new(void)
{
    gsl_rng *r = malloc(sizeof *r);
    void *state = malloc(gsl_rng_taus2->size);
    if (!r || !state) {
        free(r);
        free(state);
        return NULL;
    }
    r->type = gsl_rng_taus2;
    r->state = state;
    gsl_rng_set(r, gsl_rng_default_seed);
    return r;
}

/* Called by every thread of a team; sets *nomem if this one failed. */
static void scratch_alloc(const slew_sweep *sw, point_scratch *ps, int *nomem)
{
    ps->rng = rng_new();
    ps->poles = malloc((sw->modes ? sw->modes : 1) * sizeof *ps->poles);
    if (!ps->rng || !ps->poles) {
#pragma omp atomic write
        *nomem = 1;
    }
}

static void scratch_free(point_scratch *ps)
{
    free(ps->poles);
    if (ps->rng)
        gsl_rng_free(ps->rng);
}

/* One point into its row; a thread without its buffers marks it failed. */
static void point_into_row(const slew_sweep *sw, const point_scratch *ps,
                           size_t p, slew_sweep_row *row)
{
    if (ps->rng && ps->poles)
        compute_point(sw, p, ps->rng, row, ps->poles);
    else
        fail_row(row, SLEW_ERR_NOMEM, "sweep", "out of memory");
}

static int sweep_threads(int threads)
{
#ifdef _OPENMP
    return threads > 0 ? threads : omp_get_max_threads();
#else
    (void)threads;
    return 1;
#endif
}

slew_status slew_sweep_run(const slew_sweep *sw, size_t first, size_t count,
                           int threads, slew_sweep_row *rows)
{
    if (!sw || !rows || sw->ncols == 0 || sw->mode == MODE_NONE ||
        first > sw->npoints || count > sw->npoints - first || threads < 0)
        return SLEW_ERR_ARG;
    int nomem = 0;
#pragma omp parallel num_threads(sweep_threads(threads))
    {
        point_scratch ps;
        scratch_alloc(sw, &ps, &nomem);
        /* every thread takes part in the loop (a work-sharing construct) */
#pragma omp for schedule(dynamic, 1)
        for (size_t i = 0; i < count; i++)
            point_into_row(sw, &ps, first + i, &rows[i]);
        scratch_free(&ps);
    }
    return nomem ? SLEW_ERR_NOMEM : SLEW_OK;
}

slew_status slew_sweep_stream(const slew_sweep *sw, size_t first, size_t count,
                              int threads, size_t block, slew_sweep_sink sink,
                              void *ctx)
{
    if (!sw || !sink || sw->ncols == 0 || sw->mode == MODE_NONE ||
        first > sw->npoints || count > sw->npoints - first || threads < 0 ||
        block == 0)
        return SLEW_ERR_ARG;
    if (count == 0)
        return SLEW_OK;
    if (block > count)
        block = count;
    slew_sweep_row *buf[2] = {NULL, NULL};
    if (slew_sweep_rows_alloc(sw, block, &buf[0]) != SLEW_OK ||
        slew_sweep_rows_alloc(sw, block, &buf[1]) != SLEW_OK) {
        slew_sweep_rows_free(&buf[0], block);
        return SLEW_ERR_NOMEM;
    }
    const size_t nblocks = (count + block - 1) / block;
    /* The sink of step k records its status in failed[k % 2]; every thread
     * reads it after the barrier that ends step k, before any thread can
     * write failed[(k + 1) % 2] (the barrier orders the accesses, so they
     * need no atomics), and all threads leave the loop at the same step (a
     * thread that left early would leave the others waiting at the
     * barrier). */
    int failed[2] = {SLEW_OK, SLEW_OK};
    int nomem = 0;
#pragma omp parallel num_threads(sweep_threads(threads))
    {
        point_scratch ps;
        scratch_alloc(sw, &ps, &nomem);
        /* Step k computes block k into buf[k % 2] while one thread hands
         * block k - 1 (in the other buffer) to the sink; the barrier at the
         * end of a step makes both complete before the buffers swap. */
        for (size_t k = 0; k <= nblocks; k++) {
            if (k > 0) {
                if (failed[(k - 1) % 2] != SLEW_OK)
                    break;
#pragma omp single nowait
                {
                    size_t b0 = (k - 1) * block;
                    size_t n = count - b0 < block ? count - b0 : block;
                    failed[k % 2] =
                        (int)sink(ctx, buf[(k - 1) % 2], n, first + b0);
                }
            }
            if (k < nblocks) {
                size_t b0 = k * block;
                size_t n = count - b0 < block ? count - b0 : block;
                slew_sweep_row *rows = buf[k % 2];
#pragma omp for schedule(dynamic, 1) nowait
                for (size_t i = 0; i < n; i++)
                    point_into_row(sw, &ps, first + b0 + i, &rows[i]);
            }
#pragma omp barrier
        }
        scratch_free(&ps);
    }
    slew_status status =
        (slew_status)(failed[0] != SLEW_OK ? failed[0] : failed[1]);
    slew_sweep_rows_free(&buf[0], block);
    slew_sweep_rows_free(&buf[1], block);
    if (status == SLEW_OK && nomem)
        status = SLEW_ERR_NOMEM;
    return status;
}
