/* Every SIMD luma kernel against the C reference: seeded random rows of
 * every RGB-family format, every width from 1 to 300 and some large odd
 * ones, the extreme pixels (black, white, one channel at 255), rows that
 * end at a page boundary (so that an over-read faults) and bytes past the
 * row's end that must stay untouched; rectangles of several rows with
 * padded strides; lt_image_to_gray() under each kernel set against a
 * direct evaluation of its formula; and the tracker's windows
 * (lt_rgb_to_gray_rect()) against the whole frame's conversion. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernels.h"
#include "lt-test.h"

static const lt_format all_formats[] = LT_TEST_RGB_FORMATS;
#define N_FORMATS (sizeof all_formats / sizeof all_formats[0])

static const lt_simd simd_sets[] = LT_TEST_SIMD_SETS;
#define N_SETS (sizeof simd_sets / sizeof simd_sets[0])

static void
check_row(lt_luma_fn fn, const char *name, lt_rng *rng, int width,
          lt_format fmt)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo;
    size_t bytes = (size_t)width * bpp;
    uint8_t *src = lt_page_end_alloc(bytes);
    uint8_t *want = malloc((size_t)width + 16), *got = malloc((size_t)width + 16);

    assert_non_null(want);
    assert_non_null(got);
    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    lt_rng_fill(rng, src, bytes);
    for (int x = 0; x < width; x++) {
        uint8_t *p = src + (size_t)x * bpp;

        switch (lt_rng_range(rng, 0, 5)) {
        case 0:
            p[ro] = p[go] = p[bo] = 255;
            break;
        case 1:
            p[ro] = p[go] = p[bo] = 0;
            break;
        case 2:
            p[ro] = 255;
            p[go] = p[bo] = 0;
            break;
        default:
            break;
        }
    }
    memset(want, 0xa5, (size_t)width + 16);
    memset(got, 0xa5, (size_t)width + 16);
    lt_luma_rect_c(src, (ptrdiff_t)bytes, width, 1, fmt, want, width);
    fn(src, (ptrdiff_t)bytes, width, 1, fmt, got, width);
    for (int x = 0; x < width; x++) {
        const uint8_t *p = src + (size_t)x * bpp;
        int y = (77 * p[ro] + 150 * p[go] + 29 * p[bo] + 128) >> 8;

        if (want[x] != y)
            fail_msg("C: width %d format %d pixel %d is %d, the formula "
                     "gives %d", width, (int)fmt, x, want[x], y);
        if (got[x] != want[x])
            fail_msg("%s: width %d format %d pixel %d is %d, C gives %d",
                     name, width, (int)fmt, x, got[x], want[x]);
    }
    for (int x = width; x < width + 16; x++)
        assert_int_equal(got[x], 0xa5);
    lt_page_end_free(src, bytes);
    free(want);
    free(got);
}

static void
test_kernels_vs_c(void **state)
{
    static const int big[] = { 511, 639, 640, 1279, 1920, 1921, 4095 };
    lt_rng rng;
    int tested = 0;

    (void)state;
    lt_rng_seed(&rng, 77);
    for (size_t s = 0; s <= N_SETS; s++) {
        lt_simd set = s < N_SETS ? simd_sets[s] : LT_SIMD_C;
        const lt_kernels *k = lt_kernels_of(set);
        lt_luma_fn fn;

        if (!k || !lt_simd_available(set))
            continue;
        fn = k->luma_rect;
        tested++;
        for (size_t f = 0; f < N_FORMATS; f++) {
            for (int w = 1; w <= 300; w++)
                check_row(fn, lt_simd_name(set), &rng, w, all_formats[f]);
            for (size_t b = 0; b < sizeof big / sizeof big[0]; b++)
                check_row(fn, lt_simd_name(set), &rng, big[b],
                          all_formats[f]);
        }
    }
    print_message("%d kernel sets tested\n", tested);
    assert_true(tested >= 1);
}

/* lt_image_to_gray() of a padded-stride frame, under every set, equals the
 * formula at every pixel. */
static void
test_to_gray_per_set(void **state)
{
    enum { W = 333, H = 7, PAD = 13 };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 78);
    for (size_t f = 0; f < N_FORMATS; f++) {
        lt_format fmt = all_formats[f];
        int bpp = lt_format_bpp(fmt), stride = W * bpp + PAD, ro, go, bo;
        uint8_t *src = malloc((size_t)stride * H), *dst = malloc((W + 5) * H);
        lt_image img;

        assert_non_null(src);
        assert_non_null(dst);
        lt_format_rgb_offsets(fmt, &ro, &go, &bo);
        lt_rng_fill(&rng, src, (size_t)stride * H);
        lt_image_init(&img, src, stride, W, H, fmt);
        for (size_t s = 0; s <= N_SETS; s++) {
            lt_simd set = s < N_SETS ? simd_sets[s] : LT_SIMD_C;

            if (!lt_simd_available(set))
                continue;
            assert_int_equal(lt_simd_select(set), LT_OK);
            memset(dst, 0, (size_t)(W + 5) * H);
            assert_int_equal(lt_image_to_gray(&img, dst, W + 5), LT_OK);
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    const uint8_t *p = src + y * stride + x * bpp;

                    assert_int_equal(dst[y * (W + 5) + x],
                                     (77 * p[ro] + 150 * p[go] + 29 * p[bo] +
                                      128) >> 8);
                }
        }
        free(src);
        free(dst);
    }
    lt_simd_select(LT_SIMD_AUTO);
}

/* Rectangles of every width 1..70 and heights 1..9 through each set's
 * kernel: padded strides on both sides, the last row ending at a page
 * boundary (an over-read faults), every pixel against C's, and the bytes
 * of dst around the rectangle untouched. */
static void
test_rects(void **state)
{
    enum { PAD = 7 };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 79);
    for (size_t s = 0; s <= N_SETS; s++) {
        lt_simd set = s < N_SETS ? simd_sets[s] : LT_SIMD_C;
        const lt_kernels *k = lt_kernels_of(set);

        if (!k || !lt_simd_available(set))
            continue;
        for (size_t f = 0; f < N_FORMATS; f++) {
            lt_format fmt = all_formats[f];
            int bpp = lt_format_bpp(fmt);

            for (int w = 1; w <= 70; w++) {
                int h = 1 + (w + (int)f) % 9;
                int ss = w * bpp + (w % 3) * lt_rng_range(&rng, 1, 13);
                int ds = w + PAD;
                size_t bytes = (size_t)(h - 1) * ss + (size_t)w * bpp;
                size_t dlen = (size_t)(h + 1) * ds;
                uint8_t *src = lt_page_end_alloc(bytes);
                uint8_t *want = malloc(dlen), *got = malloc(dlen);

                assert_non_null(want);
                assert_non_null(got);
                lt_rng_fill(&rng, src, bytes);
                memset(want, 0x5a, dlen);
                memset(got, 0x5a, dlen);
                lt_luma_rect_c(src, ss, w, h, fmt, want + 1, ds);
                k->luma_rect(src, ss, w, h, fmt, got + 1, ds);
                if (memcmp(want, got, dlen) != 0)
                    fail_msg("%s: %dx%d rect, format %d, stride %d: differs "
                             "from C", lt_simd_name(set), w, h, (int)fmt,
                             ss);
                for (int y = 0; y < h; y++)
                    for (int x = 0; x < w; x++) {
                        const uint8_t *p = src + (size_t)y * ss +
                                           (size_t)x * bpp;
                        int ro, go, bo;

                        lt_format_rgb_offsets(fmt, &ro, &go, &bo);
                        assert_int_equal(want[1 + y * ds + x],
                                         (77 * p[ro] + 150 * p[go] +
                                          29 * p[bo] + 128) >> 8);
                    }
                lt_page_end_free(src, bytes);
                free(want);
                free(got);
            }
        }
    }
}

/* The tracker's windows (lt_rgb_to_gray_rect()) under every set: random
 * rectangles of a frame, each giving exactly the whole frame's
 * lt_image_to_gray() there, and nothing written outside them. */
static void
test_windows_vs_whole(void **state)
{
    enum { W = 203, H = 61 };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 80);
    for (size_t f = 0; f < N_FORMATS; f++) {
        lt_format fmt = all_formats[f];
        int bpp = lt_format_bpp(fmt), stride = W * bpp + 5;
        uint8_t *src = malloc((size_t)stride * H);
        uint8_t *whole = malloc((size_t)W * H), *win = malloc((size_t)W * H);
        lt_image img;

        assert_non_null(src);
        assert_non_null(whole);
        assert_non_null(win);
        lt_rng_fill(&rng, src, (size_t)stride * H);
        lt_image_init(&img, src, stride, W, H, fmt);
        assert_int_equal(lt_simd_select(LT_SIMD_C), LT_OK);
        assert_int_equal(lt_image_to_gray(&img, whole, W), LT_OK);
        for (size_t s = 0; s < N_SETS; s++) {
            if (!lt_simd_available(simd_sets[s]))
                continue;
            assert_int_equal(lt_simd_select(simd_sets[s]), LT_OK);
            for (int i = 0; i < 200; i++) {
                int w = lt_rng_range(&rng, 1, i % 4 ? 48 : W);
                int h = lt_rng_range(&rng, 1, i % 4 ? 48 : H);
                int x0 = lt_rng_range(&rng, 0, W - w);
                int y0 = lt_rng_range(&rng, 0, H - h);

                memset(win, 0x5a, (size_t)W * H);
                lt_rgb_to_gray_rect(&img, x0, y0, w, h, win, W);
                for (int y = 0; y < H; y++)
                    for (int x = 0; x < W; x++) {
                        bool in = x >= x0 && x < x0 + w && y >= y0 &&
                                  y < y0 + h;
                        int v = win[y * W + x];

                        if (v != (in ? whole[y * W + x] : 0x5a))
                            fail_msg("%s: %dx%d window at (%d,%d), format "
                                     "%d: (%d,%d) is %d", lt_simd_name(
                                         simd_sets[s]), w, h, x0, y0,
                                     (int)fmt, x, y, v);
                    }
            }
        }
        free(src);
        free(whole);
        free(win);
    }
    lt_simd_select(LT_SIMD_AUTO);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kernels_vs_c),
        cmocka_unit_test(test_to_gray_per_set),
        cmocka_unit_test(test_rects),
        cmocka_unit_test(test_windows_vs_whole),
    };

    for (size_t s = 0; s < N_SETS; s++)
        print_message("kernel set %s: %s\n", lt_simd_name(simd_sets[s]),
                      lt_simd_available(simd_sets[s]) ? "tested"
                                                      : "not available");
    return cmocka_run_group_tests(tests, NULL, NULL);
}
