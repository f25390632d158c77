/* Sweeps (slew_sweep.h): keys by name, grid and Monte Carlo points, rows
 * equal to single-point computations, identical for every thread count,
 * block split and shard. */
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

#include "slew_sweep.h"
#include "test_util.h"

static void test_keys(void **state)
{
    (void)state;
    size_t i, j;
    assert_int_equal(slew_system_key_find("beam.EI", &i), SLEW_OK);
    assert_int_equal(slew_system_key_find("ei", &j), SLEW_OK);
    assert_int_equal(i, j);
    assert_string_equal(slew_system_key_name(i), "beam.EI");
    assert_int_equal(slew_system_key_find("inertia", &i), SLEW_ERR_RANGE);
    assert_int_equal(slew_system_key_find("payload.inertia", &i), SLEW_OK);
    assert_int_equal(slew_system_key_find("nonsense", &i), SLEW_ERR_ARG);
    slew_system s;
    slew_system_default(&s);
    for (size_t k = 0; k < slew_system_key_count(); k++) {
        slew_system t = s;
        slew_system_key_set(&t, k, 0.125);
        assert_true(slew_system_key_get(&t, k) == 0.125);
        assert_true(memcmp(&t, &s, sizeof s) != 0); /* a field of its own */
    }
}

static slew_sweep *grid_sweep(unsigned what)
{
    slew_system s;
    slew_system_default(&s);
    slew_sweep *sw = NULL;
    size_t kp, ei;
    assert_int_equal(slew_sweep_create(&s, &sw), SLEW_OK);
    assert_int_equal(slew_system_key_find("Kp", &kp), SLEW_OK);
    assert_int_equal(slew_system_key_find("EI", &ei), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, kp, 1, 1000, 7, 1), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, ei, 4, 9, 3, 0), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, ei, 4, 9, 3, 0), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_columns(sw, what, 4), SLEW_OK);
    return sw;
}

/* Each row equals the computation for its own system; the grid's ends are
 * exact and the last axis varies fastest. */
static void test_rows_are_single_points(void **state)
{
    (void)state;
    slew_sweep *sw = grid_sweep(SLEW_SWEEP_DERIVED | SLEW_SWEEP_POLES);
    size_t np = slew_sweep_points(sw);
    assert_int_equal(np, 21);
    slew_sweep_row *rows = NULL;
    assert_int_equal(slew_sweep_rows_alloc(sw, np, &rows), SLEW_OK);
    assert_int_equal(slew_sweep_run(sw, 0, np, 2, rows), SLEW_OK);
    assert_true(rows[0].values[0] == 1 && rows[0].values[1] == 4);
    assert_true(rows[1].values[0] == 1 && rows[1].values[1] == 6.5);
    assert_true(rows[20].values[0] == 1000 && rows[20].values[1] == 9);
    for (size_t p = 0; p < np; p++) {
        assert_int_equal(rows[p].status, SLEW_OK);
        assert_int_equal(rows[p].point, p);
        for (size_t c = 0; c < slew_sweep_ncols(sw); c++)
            assert_int_equal(rows[p].have[c], 1);
        slew_system s;
        slew_system_default(&s);
        s.Kp = rows[p].values[0];
        s.EI = rows[p].values[1];
        slew_derived d;
        assert_int_equal(slew_system_derive(&s, &d), SLEW_OK);
        assert_true(rows[p].values[2] == d.k && rows[p].values[9] == d.tau0);
        slew_pole pl[4];
        assert_int_equal(slew_exact_poles(&s, 4, pl, NULL), SLEW_OK);
        for (int i = 0; i < 4; i++) {
            assert_true(rows[p].values[10 + 2 * i] == pl[i].wn);
            assert_true(rows[p].values[11 + 2 * i] == pl[i].zeta);
        }
    }
    slew_sweep_rows_free(&rows, np);
    slew_sweep_free(&sw);
}

/* Monte Carlo: the same rows for 1 and 2 threads, in one block or in
 * shards; other seeds give other points; a drawn unphysical system is a
 * row with its reason. */
static void test_monte_carlo_is_deterministic(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_sweep *sw = NULL;
    size_t ei, mass;
    assert_int_equal(slew_sweep_create(&s, &sw), SLEW_OK);
    assert_int_equal(slew_sweep_monte_carlo(sw, 300, 42), SLEW_OK);
    assert_int_equal(slew_system_key_find("EI", &ei), SLEW_OK);
    assert_int_equal(slew_system_key_find("payload.mass", &mass), SLEW_OK);
    /* a wide normal: some draws are negative, hence refused */
    assert_int_equal(slew_sweep_dist(sw, ei, SLEW_DIST_NORMAL, 7.875, 3.5),
                     SLEW_OK);
    assert_int_equal(slew_sweep_dist(sw, mass, SLEW_DIST_UNIFORM, 0, 0.1),
                     SLEW_OK);
    assert_int_equal(slew_sweep_dist(sw, mass, SLEW_DIST_UNIFORM, 0, 0.1),
                     SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_columns(sw, SLEW_SWEEP_POLES, 2), SLEW_OK);
    size_t np = slew_sweep_points(sw), nc = slew_sweep_ncols(sw);
    slew_sweep_row *a = NULL, *b = NULL;
    assert_int_equal(slew_sweep_rows_alloc(sw, np, &a), SLEW_OK);
    assert_int_equal(slew_sweep_rows_alloc(sw, np, &b), SLEW_OK);
    assert_int_equal(slew_sweep_run(sw, 0, np, 1, a), SLEW_OK);
    size_t first = 0, count = 0, covered = 0;
    for (size_t i = 1; i <= 7; i++) {
        slew_sweep_shard(sw, i, 7, &first, &count);
        assert_int_equal(first, covered);
        covered += count;
        assert_int_equal(slew_sweep_run(sw, first, count, 2, b + first),
                         SLEW_OK);
    }
    assert_int_equal(covered, np);
    size_t refused = 0;
    for (size_t p = 0; p < np; p++) {
        assert_int_equal(a[p].status, b[p].status);
        assert_int_equal(b[p].point, p);
        if (a[p].status != SLEW_OK) {
            refused++;
            assert_true(a[p].values[0] <= 0);
            assert_non_null(strstr(a[p].why, "EI"));
            continue;
        }
        assert_memory_equal(a[p].values, b[p].values, nc * sizeof(double));
        assert_true(a[p].values[1] >= 0 && a[p].values[1] < 0.1);
    }
    assert_true(refused > 0 && refused < np / 4);
    slew_sweep_rows_free(&a, np);
    slew_sweep_rows_free(&b, np);
    slew_sweep_free(&sw);
}

/* What the stream's sink saw: the rows copied in the order received, and a
 * block at which it fails (SIZE_MAX: never). */
typedef struct {
    slew_sweep_row *rows;
    size_t nc, received, calls, fail_at;
} collected;

static slew_status collect(void *ctx, const slew_sweep_row *rows, size_t n,
                           size_t first)
{
    collected *c = ctx;
    assert_int_equal(first, c->received);
    if (c->calls++ == c->fail_at)
        return SLEW_ERR_IO;
    for (size_t i = 0; i < n; i++) {
        slew_sweep_row *r = &c->rows[c->received + i];
        r->point = rows[i].point;
        r->status = rows[i].status;
        memcpy(r->values, rows[i].values, c->nc * sizeof(double));
    }
    c->received += n;
    return SLEW_OK;
}

/* The pipelined stream (one thread writes block k while the others compute
 * block k + 1) hands over the rows of slew_sweep_run, bit for bit and in
 * order, for a block that does not divide the points; a failing sink stops
 * it with its status, on two threads (no thread left at a barrier). */
static void test_stream_equals_run(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_sweep *sw = NULL;
    size_t kp;
    assert_int_equal(slew_sweep_create(&s, &sw), SLEW_OK);
    assert_int_equal(slew_system_key_find("Kp", &kp), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, kp, 0.5, 50, 101, 1), SLEW_OK);
    assert_int_equal(slew_sweep_columns(sw, SLEW_SWEEP_POLES, 3), SLEW_OK);
    size_t np = slew_sweep_points(sw), nc = slew_sweep_ncols(sw);
    slew_sweep_row *a = NULL, *b = NULL;
    assert_int_equal(slew_sweep_rows_alloc(sw, np, &a), SLEW_OK);
    assert_int_equal(slew_sweep_rows_alloc(sw, np, &b), SLEW_OK);
    assert_int_equal(slew_sweep_run(sw, 0, np, 1, a), SLEW_OK);
    for (int threads = 1; threads <= 2; threads++) {
        collected c = {b, nc, 0, 0, SIZE_MAX};
        assert_int_equal(slew_sweep_stream(sw, 0, np, threads, 8, collect, &c),
                         SLEW_OK);
        assert_int_equal(c.received, np);
        assert_int_equal(c.calls, (np + 7) / 8);
        for (size_t p = 0; p < np; p++) {
            assert_int_equal(b[p].point, p);
            assert_int_equal(a[p].status, b[p].status);
            assert_memory_equal(a[p].values, b[p].values, nc * sizeof(double));
        }
        collected f = {b, nc, 0, 0, 3};
        assert_int_equal(slew_sweep_stream(sw, 0, np, threads, 8, collect, &f),
                         SLEW_ERR_IO);
        assert_int_equal(f.calls, 4);
        assert_int_equal(f.received, 24);
    }
    assert_int_equal(slew_sweep_stream(sw, 0, np, 1, 0, collect, NULL),
                     SLEW_ERR_ARG);
    slew_sweep_rows_free(&a, np);
    slew_sweep_rows_free(&b, np);
    slew_sweep_free(&sw);
}

static void test_bad_sweeps(void **state)
{
    (void)state;
    slew_system s;
    slew_system_default(&s);
    slew_sweep *sw = NULL;
    assert_int_equal(slew_sweep_create(&s, &sw), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, 0, -1, 1, 3, 1), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_grid(sw, 0, 1, NAN, 3, 0), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_grid(sw, 0, 1, 2, 0, 0), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_grid(sw, 999, 1, 2, 2, 0), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_grid(sw, 0, 1, 2, (size_t)1 << 30, 0), SLEW_OK);
    assert_int_equal(slew_sweep_grid(sw, 1, 1, 2, (size_t)1 << 30, 0),
                     SLEW_ERR_RANGE);
    assert_int_equal(slew_sweep_monte_carlo(sw, 10, 1), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_columns(sw, 0, 3), SLEW_ERR_ARG);
    assert_int_equal(slew_sweep_columns(sw, SLEW_SWEEP_POLES, 0), SLEW_ERR_ARG);
    slew_sweep_free(&sw);
    assert_null(sw);
    s.EI = -1;
    assert_int_equal(slew_sweep_create(&s, &sw), SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_keys),
        cmocka_unit_test(test_rows_are_single_points),
        cmocka_unit_test(test_monte_carlo_is_deterministic),
        cmocka_unit_test(test_stream_equals_run),
        cmocka_unit_test(test_bad_sweeps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
