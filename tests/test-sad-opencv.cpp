/* OpenCV as an independent oracle for the SAD search: at every offset of
 * the window, cv::norm(patch, template, NORM_L1) must equal lt_sad_map's
 * value, and lt_sad_search's match must be the arg-min of that oracle map
 * under the tie rule (smallest SAD, then closest to the centre, then
 * smaller dy, then smaller dx), for every kernel set, with windows clipped
 * at the frame's borders; the same for rectangular templates and windows
 * (lt_sad_map_rect, lt_sad_search_rect). */
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <opencv2/core.hpp>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"
}

static const lt_simd all_sets[] = { LT_SIMD_C, LT_SIMD_SSE2, LT_SIMD_AVX2,
                                    LT_SIMD_AVX512, LT_SIMD_NEON };

struct oracle_match {
    int dx, dy;
    double sad;
    int candidates;
};

/* The oracle's arg-min over every candidate of the clipped window: a
 * template of tmpl.cols x tmpl.rows, offsets up to search_w / 2 across and
 * search_h / 2 down. */
static oracle_match
oracle_search(const cv::Mat &frame, const cv::Mat &tmpl, int cx, int cy,
              int search_w, int search_h)
{
    int tw = tmpl.cols, th = tmpl.rows;
    int rx = search_w / 2, ry = search_h / 2, hx = tw / 2, hy = th / 2;
    oracle_match best = { 0, 0, -1, 0 };

    for (int dy = -ry; dy <= ry; dy++) {
        for (int dx = -rx; dx <= rx; dx++) {
            int x0 = cx - hx + dx, y0 = cy - hy + dy;
            double sad, d2, bd2;

            if (x0 < 0 || y0 < 0 || x0 + tw > frame.cols ||
                y0 + th > frame.rows)
                continue;
            sad = cv::norm(frame(cv::Rect(x0, y0, tw, th)), tmpl,
                           cv::NORM_L1);
            d2 = (double)dx * dx + (double)dy * dy;
            bd2 = (double)best.dx * best.dx + (double)best.dy * best.dy;
            best.candidates++;
            if (best.sad < 0 || sad < best.sad ||
                (sad == best.sad &&
                 (d2 < bd2 || (d2 == bd2 && (dy < best.dy ||
                                             (dy == best.dy &&
                                              dx < best.dx)))))) {
                best.sad = sad;
                best.dx = dx;
                best.dy = dy;
            }
        }
    }
    return best;
}

static cv::Mat
random_mat(lt_rng *rng, int w, int h, int levels)
{
    cv::Mat m(h, w, CV_8UC1);

    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            m.at<uint8_t>(y, x) = (uint8_t)(lt_rng_u32(rng) % (unsigned)levels);
    return m;
}

/* The map of the cols x rows patches from (x0, y0) against cv::norm at
 * every offset, with every set: lt_sad_map for a square template, or
 * lt_sad_map_rect if rect. */
static void
map_vs_norm(const cv::Mat &frame, const cv::Mat &tmpl, int x0, int y0,
            int cols, int rows, bool rect)
{
    int tw = tmpl.cols, th = tmpl.rows;
    std::vector<uint32_t> map((size_t)cols * rows);
    lt_image img;

    lt_image_init(&img, frame.data, (int)frame.step, frame.cols, frame.rows,
                  LT_FORMAT_GRAY8);
    for (lt_simd s : all_sets) {
        if (!lt_simd_available(s))
            continue;
        assert_int_equal(lt_simd_select(s), LT_OK);
        if (rect)
            assert_int_equal(lt_sad_map_rect(&img, tmpl.data, (int)tmpl.step,
                                             tw, th, x0, y0, cols, rows,
                                             map.data(), cols), LT_OK);
        else
            assert_int_equal(lt_sad_map(&img, tmpl.data, (int)tmpl.step, tw,
                                        x0, y0, cols, rows, map.data(), cols),
                             LT_OK);
        for (int j = 0; j < rows; j++) {
            for (int k = 0; k < cols; k++) {
                double want = cv::norm(frame(cv::Rect(x0 + k, y0 + j, tw,
                                                      th)),
                                       tmpl, cv::NORM_L1);

                if ((double)map[(size_t)j * cols + k] != want)
                    fail_msg("%s %dx%d at (%d,%d): %u, cv::norm %.0f",
                             lt_simd_name(s), tw, th, x0 + k, y0 + j,
                             map[(size_t)j * cols + k], want);
            }
        }
    }
    lt_simd_select(LT_SIMD_AUTO);
}

/* A random tw x th template against a random w x h frame, over a window
 * of up to 70 x 9 patches at a random place. */
static void
random_map_vs_norm(lt_rng *rng, int w, int h, int tw, int th, bool rect)
{
    cv::Mat frame = random_mat(rng, w, h, 256);
    cv::Mat tmpl = random_mat(rng, tw, th, 256);
    int cols = w - tw + 1 < 70 ? w - tw + 1 : 70;
    int rows = h - th + 1 < 9 ? h - th + 1 : 9;
    int x0 = lt_rng_range(rng, 0, w - tw + 1 - cols);
    int y0 = lt_rng_range(rng, 0, h - th + 1 - rows);

    map_vs_norm(frame, tmpl, x0, y0, cols, rows, rect);
}

/* The whole map of a window against cv::norm at every offset. */
static void
test_map_vs_norm(void **state)
{
    static const int ns[] = { 1, 4, 7, 16, 17, 32, 33, 48, 5, 16, 24, 64 };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 77);
    for (int i = 0; i < 12; i++)
        random_map_vs_norm(&rng, 90 + i * 7, 80 + i * 3, ns[i], ns[i], false);
}

/* Rectangular maps: vehicle shapes, odd sides, wider than high and higher
 * than wide. */
static void
test_rect_map_vs_norm(void **state)
{
    static const int shapes[][2] = { { 24, 12 }, { 40, 20 }, { 64, 32 },
                                     { 12, 24 }, { 7, 3 }, { 1, 9 },
                                     { 33, 17 }, { 20, 1 } };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 79);
    for (int i = 0; i < 8; i++)
        random_map_vs_norm(&rng, 100 + i * 9, 60 + i * 5, shapes[i][0],
                           shapes[i][1], true);
}

/* 40 searches of a w x h random frame (every other one with a planted copy
 * of the template, every fourth low-contrast so that ties happen) around
 * centres in and past the frame: the match of every set is the oracle's
 * arg-min.  Square templates of sides shapes[i % 4][0] through
 * lt_sad_search with windows up to max_w; if rect, shapes[i % 4] through
 * lt_sad_search_rect with windows up to max_w x max_h. */
static void
argmin_vs_norm(const int (*shapes)[2], int w, int h, int min_w, int max_w,
               int max_h, bool rect, uint64_t seed)
{
    lt_rng rng;

    lt_rng_seed(&rng, seed);
    for (int i = 0; i < 40; i++) {
        int tw = shapes[i % 4][0], th = rect ? shapes[i % 4][1] : tw;
        int levels = i % 4 == 3 ? 2 : 256;
        cv::Mat frame = random_mat(&rng, w, h, levels);
        cv::Mat tmpl = random_mat(&rng, tw, th, levels);
        int cx = lt_rng_range(&rng, -10, w + 10);
        int cy = lt_rng_range(&rng, -10, h + 10);
        int sw = lt_rng_range(&rng, min_w, max_w);
        int sh = rect ? lt_rng_range(&rng, 0, max_h) : sw;
        int px = lt_rng_range(&rng, 0, w - tw);
        int py = lt_rng_range(&rng, 0, h - th);
        oracle_match want;
        lt_image img;

        if (i % 2 == 0)
            tmpl.copyTo(frame(cv::Rect(px, py, tw, th)));
        want = oracle_search(frame, tmpl, cx, cy, sw, sh);
        lt_image_init(&img, frame.data, (int)frame.step, w, h,
                      LT_FORMAT_GRAY8);
        for (lt_simd s : all_sets) {
            lt_match m;
            int ret;

            if (!lt_simd_available(s))
                continue;
            assert_int_equal(lt_simd_select(s), LT_OK);
            ret = rect ? lt_sad_search_rect(&img, tmpl.data, (int)tmpl.step,
                                            tw, th, cx, cy, sw, sh, &m)
                       : lt_sad_search(&img, tmpl.data, (int)tmpl.step, tw,
                                       cx, cy, sw, &m);
            if (want.candidates == 0) {
                assert_int_equal(ret, LT_ERROR_RANGE);
                continue;
            }
            assert_int_equal(ret, LT_OK);
            assert_int_equal(m.dx, want.dx);
            assert_int_equal(m.dy, want.dy);
            assert_int_equal(m.x, cx + want.dx);
            assert_int_equal(m.y, cy + want.dy);
            assert_true((double)m.sad == want.sad);
            assert_int_equal(m.candidates, want.candidates);
        }
    }
    lt_simd_select(LT_SIMD_AUTO);
}

/* The search's match is the oracle's arg-min, windows clipped or not. */
static void
test_argmin_vs_norm(void **state)
{
    static const int ns[][2] = { { 16, 16 }, { 9, 9 }, { 5, 5 }, { 24, 24 } };

    (void)state;
    argmin_vs_norm(ns, 120, 90, 4, 64, 0, false, 78);
}

/* The same for rectangular templates over rectangular windows. */
static void
test_rect_argmin_vs_norm(void **state)
{
    static const int shapes[][2] = { { 24, 12 }, { 12, 20 }, { 9, 5 },
                                     { 40, 20 } };

    (void)state;
    argmin_vs_norm(shapes, 130, 90, 0, 64, 40, true, 80);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_map_vs_norm),
        cmocka_unit_test(test_argmin_vs_norm),
        cmocka_unit_test(test_rect_map_vs_norm),
        cmocka_unit_test(test_rect_argmin_vs_norm),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
