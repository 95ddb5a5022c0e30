/* Tests of boxes and the gated assignment: IoU and clipping on hand-made
 * boxes, and lt_assigner against a brute force over every matching on
 * small seeded random matrices (NaN and gated costs included). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

static void
test_iou(void **state)
{
    lt_box a = { 0, 0, 10, 10 }, b = { 5, 0, 10, 10 }, c = { 10, 0, 5, 5 };
    lt_box e = { 0, 0, 0, 10 }, n = { (double)NAN, 0, 10, 10 };
    lt_box in = { 2, 2, 4, 4 };

    (void)state;
    /* 50 / (100 + 100 - 50). */
    assert_true(fabs(lt_box_iou(&a, &b) - 1.0 / 3.0) < 1e-15);
    assert_true(lt_box_iou(&a, &a) == 1.0);
    /* Touching edges do not overlap. */
    assert_true(lt_box_iou(&a, &c) == 0.0);
    assert_true(lt_box_iou(&a, &e) == 0.0);
    assert_true(lt_box_iou(&a, &n) == 0.0);
    assert_true(lt_box_iou(NULL, &a) == 0.0);
    /* 16 / 100. */
    assert_true(fabs(lt_box_iou(&a, &in) - 0.16) < 1e-15);
}

static void
test_clip(void **state)
{
    lt_box b = { -5, -3, 10, 10 }, out, big = { -10, -10, 1000, 1000 };
    lt_box gone = { 20, 0, 5, 5 }, bad = { 0, 0, (double)INFINITY, 4 };

    (void)state;
    assert_int_equal(lt_box_clip(&b, 20, 16, &out), 1);
    assert_true(out.x == 0 && out.y == 0 && out.w == 5 && out.h == 7);
    assert_int_equal(lt_box_clip(&big, 64, 48, &big), 1);
    assert_true(big.x == 0 && big.y == 0 && big.w == 64 && big.h == 48);
    assert_int_equal(lt_box_clip(&gone, 20, 16, &out), 0);
    assert_true(out.w == 0 && out.h == 0);
    assert_int_equal(lt_box_clip(&bad, 20, 16, &out), 0);
    assert_int_equal(lt_box_clip(NULL, 20, 16, &out), LT_ERROR_NULL);
    assert_int_equal(lt_box_clip(&b, 20, 16, NULL), LT_ERROR_NULL);
}

/* The least sum of (cost - gate) over matchings whose pairs cost less than
 * the gate, by trying every column (or none) for each row. */
static double
brute(const double *cost, int rows, int cols, double gate, int row,
      unsigned used)
{
    double best;

    if (row == rows)
        return 0.0;
    best = brute(cost, rows, cols, gate, row + 1, used);
    for (int j = 0; j < cols; j++) {
        double c = cost[row * cols + j], v;

        if ((used >> j) & 1u || !(c < gate))
            continue;
        v = c - gate + brute(cost, rows, cols, gate, row + 1, used | 1u << j);
        if (v < best)
            best = v;
    }
    return best;
}

static uint64_t
next(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 33;
}

static void
test_against_brute_force(void **state)
{
    lt_assigner *a = NULL;
    uint64_t seed = 11;
    double cost[49];
    int match[7], trials = 0, pairs_seen = 0;

    (void)state;
    assert_int_equal(lt_assigner_new(7, &a), LT_OK);
    for (int t = 0; t < 3000; t++) {
        int rows = (int)(next(&seed) % 8), cols = (int)(next(&seed) % 8);
        double gate = 0.5 + (double)(next(&seed) % 100) / 50.0;
        double got = 0.0, want;
        unsigned cols_used = 0;
        int pairs;

        rows = rows > 7 ? 7 : rows;
        cols = cols > 7 ? 7 : cols;
        for (int i = 0; i < rows * cols; i++) {
            uint64_t r = next(&seed) % 1000;

            /* Ties are common (coarse costs), some are NaN. */
            cost[i] = r < 30 ? (double)NAN : (double)(r % 40) / 10.0;
        }
        pairs = lt_assigner_solve(a, cost, rows, cols, gate, match);
        assert_true(pairs >= 0);
        for (int i = 0; i < rows; i++) {
            int j = match[i];

            if (j < 0)
                continue;
            assert_true(j < cols);
            assert_false((cols_used >> j) & 1u);
            cols_used |= 1u << j;
            assert_true(cost[i * cols + j] < gate);
            got += cost[i * cols + j] - gate;
            pairs--;
        }
        assert_int_equal(pairs, 0);
        want = brute(cost, rows, cols, gate, 0, 0);
        assert_true(fabs(got - want) < 1e-9);
        trials++;
        pairs_seen += cols_used != 0;
    }
    assert_int_equal(trials, 3000);
    assert_true(pairs_seen > 1000);
    lt_assigner_free(a);
}

/* A cheap pair is kept rather than given up for two dearer ones that
 * save less together, and what the solver returns on a hand-made case. */
static void
test_hand_made(void **state)
{
    lt_assigner *a = NULL;
    /* Rows: tracks, columns: detections.  Gate 1. */
    const double c[2 * 3] = {
        0.1, 0.2, 5.0,
        0.15, 5.0, (double)NAN,
    };
    int m[2];

    (void)state;
    assert_int_equal(lt_assigner_new(4, &a), LT_OK);
    /* Pairs (0,1) + (1,0) save 0.8 + 0.85 = 1.65; (0,0) alone 0.9. */
    assert_int_equal(lt_assigner_solve(a, c, 2, 3, 1.0, m), 2);
    assert_int_equal(m[0], 1);
    assert_int_equal(m[1], 0);
    /* Gate 0.12: only (0,0) may be made. */
    assert_int_equal(lt_assigner_solve(a, c, 2, 3, 0.12, m), 1);
    assert_int_equal(m[0], 0);
    assert_int_equal(m[1], -1);
    /* Empty sides. */
    assert_int_equal(lt_assigner_solve(a, c, 2, 0, 1.0, m), 0);
    assert_int_equal(m[0], -1);
    assert_int_equal(lt_assigner_solve(a, NULL, 0, 3, 1.0, m), 0);
    /* Arguments. */
    assert_int_equal(lt_assigner_solve(a, c, 5, 3, 1.0, m), LT_ERROR_SIZE);
    assert_int_equal(lt_assigner_solve(a, c, 2, 3, (double)NAN, m),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_assigner_solve(NULL, c, 2, 3, 1.0, m), LT_ERROR_NULL);
    assert_int_equal(lt_assigner_solve(a, c, 2, 3, 1.0, NULL), LT_ERROR_NULL);
    lt_assigner_free(a);
    assert_int_equal(lt_assigner_new(0, &a), LT_ERROR_SIZE);
    assert_null(a);
    assert_int_equal(lt_assigner_new(4097, &a), LT_ERROR_SIZE);
    assert_int_equal(lt_assigner_new(4, NULL), LT_ERROR_NULL);
    lt_assigner_free(NULL);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_iou),
        cmocka_unit_test(test_clip),
        cmocka_unit_test(test_against_brute_force),
        cmocka_unit_test(test_hand_made),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
