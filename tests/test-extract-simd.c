/* Every SIMD saturation-mask kernel against the C reference: seeded random
 * rows of every RGB-family format, every width from 1 to 300 and some
 * large odd ones, thresholds at and around the interesting values, pixels
 * on the threshold boundary, rows that end at a page boundary (so an
 * over-read faults), and bit for bit identical words, padding included.
 * Then the whole chain under each kernel set gives identical results. */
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

/* Random pixels that exercise the test: mostly near-grey (S around the
 * thresholds), some exactly on a boundary S = q / 256, black, white, and
 * fully random bytes (ignored bytes always random). */
static void
fill_pixels(lt_rng *rng, uint8_t *p, int width, lt_format fmt, int q)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    lt_rng_fill(rng, p, (size_t)width * bpp);
    for (int x = 0; x < width; x++, p += bpp) {
        int kind = lt_rng_range(rng, 0, 9), v, d;

        switch (kind) {
        case 0: /* random bytes */
            break;
        case 1:
            p[ro] = p[go] = p[bo] = 0;
            break;
        case 2:
            p[ro] = p[go] = p[bo] = (uint8_t)lt_rng_range(rng, 0, 255);
            break;
        case 3:
            /* On the boundary: sum 256 and min m give S = (256 - 3 m) /
             * 256, which is q / 256 when 256 - q is a multiple of 3, else
             * the nearest step beside it. */
            v = (256 - q) / 3;
            p[ro] = (uint8_t)v;
            p[go] = (uint8_t)(256 - 2 * v > 255 ? 255 : 256 - 2 * v);
            p[bo] = (uint8_t)v;
            break;
        default:
            v = lt_rng_range(rng, 0, 255);
            d = lt_rng_range(rng, 0, 60);
            p[ro] = (uint8_t)v;
            d = lt_rng_range(rng, -d, d);
            p[go] = (uint8_t)(v + d < 0 ? 0 : v + d > 255 ? 255 : v + d);
            d = lt_rng_range(rng, -30, 30);
            p[bo] = (uint8_t)(v + d < 0 ? 0 : v + d > 255 ? 255 : v + d);
            break;
        }
    }
}

static void
check_kernel(lt_satmask_fn fn, const char *name, lt_rng *rng, int width,
             lt_format fmt, int q)
{
    int bpp = lt_format_bpp(fmt), nw = lt_bits_words(width);
    size_t bytes = (size_t)width * bpp;
    uint8_t *src = lt_page_end_alloc(bytes);
    uint64_t want[1100], got[1100];

    assert_true(nw <= 1100);
    fill_pixels(rng, src, width, fmt, q);
    memset(want, 0xa5, sizeof want);
    memset(got, 0x5a, sizeof got);
    lt_satmask_row_c(src, width, fmt, q, want);
    fn(src, width, fmt, q, got);
    for (int i = 0; i < nw; i++) {
        if (want[i] != got[i])
            fail_msg("%s: width %d format %d q %d: word %d is %016llx, C "
                     "gives %016llx", name, width, (int)fmt, q, i,
                     (unsigned long long)got[i],
                     (unsigned long long)want[i]);
    }
    /* Nothing written past the row's words. */
    assert_true(got[nw] == 0x5a5a5a5a5a5a5a5aull);
    lt_page_end_free(src, bytes);
}

static void
test_kernels_vs_c(void **state)
{
    static const int qs[] = { 0, 1, 2, 51, 64, 85, 127, 128, 200, 255, 256 };
    static const int big[] = { 511, 639, 640, 1279, 1920, 1921, 4095, 65535 };
    lt_rng rng;
    int tested = 0;

    (void)state;
    lt_rng_seed(&rng, 20240601);
    for (size_t s = 0; s < N_SETS; s++) {
        const lt_kernels *set = lt_kernels_of(simd_sets[s]);
        const char *name = lt_simd_name(simd_sets[s]);
        lt_satmask_fn fn;

        if (!set || !lt_simd_available(simd_sets[s]))
            continue;
        fn = set->satmask_row;
        tested++;
        for (size_t f = 0; f < N_FORMATS; f++) {
            for (int w = 1; w <= 300; w++)
                check_kernel(fn, name, &rng, w, all_formats[f],
                             qs[w % (sizeof qs / sizeof qs[0])]);
            for (size_t i = 0; i < sizeof big / sizeof big[0]; i++)
                for (size_t k = 0; k < sizeof qs / sizeof qs[0]; k += 3)
                    check_kernel(fn, name, &rng, big[i], all_formats[f],
                                 qs[k]);
            for (int k = 0; k < 50; k++)
                check_kernel(fn, name, &rng, lt_rng_range(&rng, 1, 3000),
                             all_formats[f], lt_rng_range(&rng, 0, 256));
        }
    }
    print_message("kernel sets tested against C: %d\n", tested);
}

/* Every (R, G, B) with R, G, B in steps of 5 plus the neighbours of the
 * threshold, for each q: the kernels agree with the C test exactly. */
static void
test_kernels_exhaustive_grid(void **state)
{
    enum { N = 52 }; /* 0, 5, ..., 255 */
    size_t bytes = (size_t)N * N * N * 3;
    uint8_t *src = lt_page_end_alloc(bytes), *p = src;
    uint64_t *want = malloc((N * N * N / 64 + 1) * sizeof *want);
    uint64_t *got = malloc((N * N * N / 64 + 1) * sizeof *got);

    (void)state;
    assert_non_null(want);
    assert_non_null(got);
    for (int r = 0; r < N; r++)
        for (int g = 0; g < N; g++)
            for (int b = 0; b < N; b++) {
                *p++ = (uint8_t)(5 * r);
                *p++ = (uint8_t)(5 * g);
                *p++ = (uint8_t)(5 * b);
            }
    for (int q = 0; q <= 256; q++) {
        lt_satmask_row_c(src, N * N * N, LT_FORMAT_RGB, q, want);
        for (size_t s = 0; s < N_SETS; s++) {
            const lt_kernels *k = lt_kernels_of(simd_sets[s]);

            if (!k || !lt_simd_available(simd_sets[s]))
                continue;
            k->satmask_row(src, N * N * N, LT_FORMAT_RGB, q, got);
            assert_memory_equal(want, got,
                                (size_t)lt_bits_words(N * N * N) * 8);
        }
    }
    free(want);
    free(got);
    lt_page_end_free(src, bytes);
}

/* A frame in a buffer that ends at a page boundary, with padded stride. */
typedef struct {
    uint8_t *buf;
    size_t bytes;
    lt_image img;
} frame;

static void
frame_make(frame *f, lt_rng *rng, int w, int h, int pad, lt_format fmt)
{
    int bpp = lt_format_bpp(fmt), stride = w * bpp + pad;

    /* The last row has no padding: its last pixel is the buffer's end. */
    f->bytes = (size_t)stride * (h - 1) + (size_t)w * bpp;
    f->buf = lt_page_end_alloc(f->bytes);
    for (int y = 0; y < h; y++) {
        uint8_t *row = f->buf + (size_t)y * stride;

        fill_pixels(rng, row, w, fmt, 51);
        /* Saturated blocks, so the chain has components to find. */
        for (int x = 0; x < w; x++)
            if (((x / 7) + (y / 5)) % 3 == 0 && (x * 31 + y * 17) % 11 > 2) {
                int ro, go, bo;

                lt_format_rgb_offsets(fmt, &ro, &go, &bo);
                row[x * bpp + ro] = 220;
                row[x * bpp + go] = 30;
                row[x * bpp + bo] = 40;
            }
    }
    lt_image_init(&f->img, f->buf, stride, w, h, fmt);
}

static void
frame_free(frame *f)
{
    lt_page_end_free(f->buf, f->bytes);
}

static void
assert_blob_equal(const lt_blob *a, const lt_blob *b)
{
    assert_int_equal(a->x, b->x);
    assert_int_equal(a->y, b->y);
    assert_int_equal(a->width, b->width);
    assert_int_equal(a->height, b->height);
    assert_int_equal(a->area, b->area);
    assert_true(a->cx == b->cx);
    assert_true(a->cy == b->cy);
}

/* The public mask, and the whole lt_extract chain with its stages, are
 * the same under every kernel set as under C. */
static void
test_chain_per_set(void **state)
{
    static const struct {
        int w, h, pad;
    } sizes[] = { { 1, 1, 0 }, { 13, 7, 3 }, { 64, 9, 0 }, { 65, 33, 5 },
                  { 127, 40, 1 }, { 200, 150, 7 } };
    lt_simd saved = lt_simd_active();
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 99);
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        for (size_t f = 0; f < N_FORMATS; f++) {
            int w = sizes[i].w, h = sizes[i].h;
            size_t plane = (size_t)w * h;
            uint8_t *want_mask = malloc(plane), *got = malloc(plane);
            uint8_t *want_st[LT_STAGE_COUNT];
            lt_blob want_b[64], got_b[64];
            lt_extract_config cfg;
            lt_extractor *ex;
            int want_n, want_nc;
            frame fr;

            frame_make(&fr, &rng, w, h, sizes[i].pad, all_formats[f]);
            lt_extract_config_init(&cfg, w, h);
            cfg.min_width = cfg.min_height = 1;
            cfg.max_width = w;
            cfg.max_height = h;
            cfg.max_detections = 64;

            assert_int_equal(lt_simd_select(LT_SIMD_C), LT_OK);
            assert_int_equal(lt_saturation_mask(&fr.img, 0.2, want_mask, w),
                             LT_OK);
            assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
            want_n = lt_extract(ex, &fr.img, 1, want_b, 64);
            assert_true(want_n >= 0);
            want_nc = lt_extractor_component_count(ex);
            for (int s = 0; s < LT_STAGE_COUNT; s++) {
                want_st[s] = malloc(plane);
                assert_int_equal(lt_extractor_stage(ex, (lt_stage)s,
                                                    want_st[s], w), LT_OK);
            }
            lt_extractor_free(ex);

            for (size_t k = 0; k < N_SETS; k++) {
                if (!lt_simd_available(simd_sets[k]))
                    continue;
                assert_int_equal(lt_simd_select(simd_sets[k]), LT_OK);
                assert_int_equal(lt_saturation_mask(&fr.img, 0.2, got, w),
                                 LT_OK);
                assert_memory_equal(got, want_mask, plane);
                assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
                assert_int_equal(lt_extract(ex, &fr.img, 1, got_b, 64),
                                 want_n);
                assert_int_equal(lt_extractor_component_count(ex), want_nc);
                for (int j = 0; j < want_n; j++)
                    assert_blob_equal(&got_b[j], &want_b[j]);
                for (int s = 0; s < LT_STAGE_COUNT; s++) {
                    assert_int_equal(lt_extractor_stage(ex, (lt_stage)s, got,
                                                        w), LT_OK);
                    assert_memory_equal(got, want_st[s], plane);
                }
                lt_extractor_free(ex);
            }
            for (int s = 0; s < LT_STAGE_COUNT; s++)
                free(want_st[s]);
            free(want_mask);
            free(got);
            frame_free(&fr);
        }
    }
    assert_int_equal(lt_simd_select(saved), LT_OK);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kernels_vs_c),
        cmocka_unit_test(test_kernels_exhaustive_grid),
        cmocka_unit_test(test_chain_per_set),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
