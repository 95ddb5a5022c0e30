/* Tests of vehicle extraction on small constructed images with exact
 * expected values: the saturation image and its rounding, the threshold
 * test at its boundary, every RGB-family format, strides, morphology at the
 * borders, 8-connected labelling and its order, the size filter, the
 * detection cap, the stage images, and every argument check. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"

typedef struct {
    uint8_t r, g, b;
} rgb;

static const rgb GREY = { 120, 120, 120 };
static const rgb RED = { 200, 0, 0 };

static const lt_format all_formats[] = LT_TEST_RGB_FORMATS;
#define N_FORMATS (sizeof all_formats / sizeof all_formats[0])

static void
put(uint8_t *buf, int stride, lt_format fmt, int x, int y, rgb c)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo;
    uint8_t *p = buf + (size_t)y * stride + (size_t)x * bpp;

    assert_int_equal(lt_format_rgb_offsets(fmt, &ro, &go, &bo), LT_OK);
    p[ro] = c.r;
    p[go] = c.g;
    p[bo] = c.b;
}

static void
rect(uint8_t *buf, int stride, lt_format fmt, int x0, int y0, int w, int h,
     rgb c)
{
    for (int y = y0; y < y0 + h; y++)
        for (int x = x0; x < x0 + w; x++)
            put(buf, stride, fmt, x, y, c);
}

/* A w x h frame of colour bg, every byte (padding, ignored bytes) first set
 * to fillbyte, or if that is negative to 255 0 0 255 0 0 ...: saturated
 * garbage. */
static uint8_t *
frame_new(lt_image *img, int w, int h, lt_format fmt, int pad, rgb bg,
          int fillbyte)
{
    int stride = w * lt_format_bpp(fmt) + pad;
    uint8_t *buf = malloc((size_t)stride * h);

    assert_non_null(buf);
    for (size_t i = 0; i < (size_t)stride * h; i++)
        buf[i] = (uint8_t)(fillbyte >= 0 ? fillbyte : i % 3 ? 0 : 255);
    rect(buf, stride, fmt, 0, 0, w, h, bg);
    lt_image_init(img, buf, stride, w, h, fmt);
    return buf;
}

static uint8_t
sat_of(rgb c)
{
    lt_image img;
    uint8_t px[3] = { c.r, c.g, c.b }, out = 0x5a;

    lt_image_init(&img, px, 3, 1, 1, LT_FORMAT_RGB);
    assert_int_equal(lt_saturation(&img, &out, 1), LT_OK);
    return out;
}

static uint8_t
mask_of(rgb c, double t)
{
    lt_image img;
    uint8_t px[3] = { c.r, c.g, c.b }, out = 0x5a;

    lt_image_init(&img, px, 3, 1, 1, LT_FORMAT_RGB);
    assert_int_equal(lt_saturation_mask(&img, t, &out, 1), LT_OK);
    return out;
}

static void
test_config_init(void **state)
{
    lt_extract_config cfg;

    (void)state;
    memset(&cfg, 0x7f, sizeof cfg);
    lt_extract_config_init(&cfg, 640, 480);
    assert_int_equal(cfg.width, 640);
    assert_int_equal(cfg.height, 480);
    assert_true(cfg.saturation_threshold == 0.2);
    assert_int_equal(cfg.morph_size, 3);
    assert_int_equal(cfg.morph_count, 2);
    assert_int_equal(cfg.min_width, 0);
    assert_int_equal(cfg.min_height, 0);
    assert_int_equal(cfg.max_width, 0);
    assert_int_equal(cfg.max_height, 0);
    assert_int_equal(cfg.max_detections, 256);
    lt_extract_config_init(NULL, 1, 1); /* harmless */
}

static void
test_resolved_bounds(void **state)
{
    static const struct {
        int w, h, minw, minh, maxw, maxh;
    } cases[] = {
        { 640, 480, 64, 48, 213, 160 },
        { 645, 485, 65, 49, 215, 161 },
        { 1920, 1080, 192, 108, 640, 360 },
        { 3, 3, 1, 1, 1, 1 },
    };
    lt_extract_config cfg, got;
    lt_extractor *ex;

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        lt_extract_config_init(&cfg, cases[i].w, cases[i].h);
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extractor_get_config(ex, &got), LT_OK);
        assert_int_equal(got.min_width, cases[i].minw);
        assert_int_equal(got.min_height, cases[i].minh);
        assert_int_equal(got.max_width, cases[i].maxw);
        assert_int_equal(got.max_height, cases[i].maxh);
        assert_int_equal(got.morph_size, 3);
        assert_int_equal(got.max_detections, 256);
        lt_extractor_free(ex);
    }
    /* Explicit bounds stay as given. */
    lt_extract_config_init(&cfg, 640, 480);
    cfg.min_width = 5;
    cfg.max_height = 70;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extractor_get_config(ex, &got), LT_OK);
    assert_int_equal(got.min_width, 5);
    assert_int_equal(got.min_height, 48);
    assert_int_equal(got.max_width, 213);
    assert_int_equal(got.max_height, 70);
    lt_extractor_free(ex);
}

static void
test_saturation_values(void **state)
{
    (void)state;
    assert_int_equal(sat_of((rgb){ 0, 0, 0 }), 0);       /* black */
    assert_int_equal(sat_of((rgb){ 128, 128, 128 }), 0); /* grey */
    assert_int_equal(sat_of((rgb){ 255, 255, 255 }), 0);
    assert_int_equal(sat_of((rgb){ 200, 0, 0 }), 255);
    assert_int_equal(sat_of((rgb){ 1, 0, 0 }), 255);
    assert_int_equal(sat_of((rgb){ 0, 3, 7 }), 255);
    /* S = 50 / 200 = 0.25: 63.75 -> 64. */
    assert_int_equal(sat_of((rgb){ 100, 50, 50 }), 64);
    /* S = 3 / 306: 255 S = 2.5 exactly, rounded half up to 3. */
    assert_int_equal(sat_of((rgb){ 101, 101, 104 }), 3);
    assert_int_equal(sat_of((rgb){ 104, 101, 101 }), 3);
    /* S = 3 / 510: 1.5 -> 2; S = 6 / 204: 7.5 -> 8. */
    assert_int_equal(sat_of((rgb){ 169, 172, 169 }), 2);
    assert_int_equal(sat_of((rgb){ 66, 66, 72 }), 8);
    /* S = 1 - 30 / 60 = 0.5: 127.5 -> 128. */
    assert_int_equal(sat_of((rgb){ 10, 20, 30 }), 128);
    /* The least saturation above 0 rounds up: S = 2 / 764, 0.67 -> 1;
     * S = 1 / 763 (254, 254, 255), 0.33 -> 0. */
    assert_int_equal(sat_of((rgb){ 255, 255, 254 }), 1);
    assert_int_equal(sat_of((rgb){ 254, 254, 255 }), 0);
}

static void
test_threshold_boundary(void **state)
{
    /* (64, 64, 128): sum 256, S = 64 / 256 exactly. */
    const rgb c = { 64, 64, 128 };

    (void)state;
    assert_int_equal(mask_of(c, 64.0 / 256), 0);   /* S > q/256 strictly */
    assert_int_equal(mask_of(c, 63.0 / 256), 255);
    assert_int_equal(mask_of(c, 0.2499), 0);       /* rounds to q = 64 */
    assert_int_equal(mask_of(c, 63.6 / 256), 0);   /* rounds to q = 64 */
    assert_int_equal(mask_of(c, 63.4 / 256), 255); /* rounds to q = 63 */
    /* 0.2 is q = 51: S = 0.2 exactly (4, 4, 7) passes, 51/256 does not. */
    assert_int_equal(mask_of((rgb){ 4, 4, 7 }, 0.2), 255);
    /* (51, 51, 154)? sum 256, S = 103 / 256: sits far above. */
    assert_int_equal(mask_of((rgb){ 51, 51, 154 }, 0.2), 255);
    /* (41, 41, 174): S = 133 / 256 exactly. */
    assert_int_equal(mask_of((rgb){ 41, 41, 174 }, 133.0 / 256), 0);
    assert_int_equal(mask_of((rgb){ 41, 41, 174 }, 132.0 / 256), 255);
    /* Threshold 0 keeps any colour, never grey or black. */
    assert_int_equal(mask_of((rgb){ 0, 0, 1 }, 0), 255);
    assert_int_equal(mask_of((rgb){ 9, 9, 9 }, 0), 0);
    assert_int_equal(mask_of((rgb){ 0, 0, 0 }, 0), 0);
    /* Threshold 1 keeps nothing, not even pure red. */
    assert_int_equal(mask_of((rgb){ 255, 0, 0 }, 1), 0);
    assert_int_equal(mask_of((rgb){ 255, 0, 0 }, 255.0 / 256), 255);
}

/* The red block on grey, in every format, with padded strides whose
 * padding and ignored bytes are all saturated garbage. */
static void
test_formats_and_strides(void **state)
{
    (void)state;
    for (size_t f = 0; f < N_FORMATS; f++) {
        for (int pad = 0; pad <= 5; pad += 5) {
            lt_format fmt = all_formats[f];
            lt_image img;
            /* Ignored bytes 0 or 255: were one read as a channel, grey
             * would pass as saturated; so would the padding. */
            uint8_t *buf = frame_new(&img, 7, 5, fmt, pad, GREY, -1);
            uint8_t sat[5][9], mask[5][9];

            rect(buf, img.stride, fmt, 2, 1, 3, 3, RED);
            /* One more pixel, (100, 50, 50) -> 64, S = 0.25. */
            put(buf, img.stride, fmt, 6, 4, (rgb){ 100, 50, 50 });
            memset(sat, 0xee, sizeof sat);
            memset(mask, 0xee, sizeof mask);
            assert_int_equal(lt_saturation(&img, &sat[0][0], 9), LT_OK);
            assert_int_equal(lt_saturation_mask(&img, 0.2, &mask[0][0], 9),
                             LT_OK);
            for (int y = 0; y < 5; y++) {
                for (int x = 0; x < 7; x++) {
                    bool red = x >= 2 && x <= 4 && y >= 1 && y <= 3;
                    bool other = x == 6 && y == 4;

                    assert_int_equal(sat[y][x], red ? 255 : other ? 64 : 0);
                    assert_int_equal(mask[y][x], red || other ? 255 : 0);
                }
                /* dst padding untouched */
                assert_int_equal(sat[y][7], 0xee);
                assert_int_equal(mask[y][8], 0xee);
            }
            free(buf);
        }
    }
}

static void
check_morph(int (*fn)(const lt_image *, int, uint8_t *, int),
            const uint8_t *src, int w, int h, int size, const uint8_t *want)
{
    uint8_t out[64];
    lt_image img;

    assert_true(w * h <= 64);
    lt_image_init(&img, src, w, w, h, LT_FORMAT_GRAY8);
    memset(out, 0x33, sizeof out);
    assert_int_equal(fn(&img, size, out, w), LT_OK);
    assert_memory_equal(out, want, (size_t)w * h);
}

static void
test_morphology_borders(void **state)
{
    /* 5 x 4, a single pixel at the corner and one in the middle. */
    static const uint8_t corner[20] = {
        255, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
    };
    static const uint8_t corner_d3[20] = {
        255, 255, 0, 0, 0,
        255, 255, 0, 0, 0,
        0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
    };
    static const uint8_t corner_d5[20] = {
        255, 255, 255, 0, 0,
        255, 255, 255, 0, 0,
        255, 255, 255, 0, 0,
        0, 0, 0, 0, 0,
    };
    static const uint8_t mid[20] = {
        0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
        0, 0, 0, 9, 0,
        0, 0, 0, 0, 0,
    };
    static const uint8_t mid_d3[20] = {
        0, 0, 0, 0, 0,
        0, 0, 9, 9, 9,
        0, 0, 9, 9, 9,
        0, 0, 9, 9, 9,
    };
    static const uint8_t full[20] = {
        255, 255, 255, 255, 255, 255, 255, 255, 255, 255,
        255, 255, 255, 255, 255, 255, 255, 255, 255, 255,
    };
    static const uint8_t zero[20];
    /* A 3 x 3 block touching the right edge, then erosions. */
    static const uint8_t block[20] = {
        0, 0, 7, 7, 7,
        0, 0, 7, 7, 7,
        0, 0, 7, 7, 7,
        0, 0, 0, 0, 0,
    };
    /* Row 0 survives: its window's row above is outside, ignored. */
    static const uint8_t block_e3[20] = {
        0, 0, 0, 7, 7,
        0, 0, 0, 7, 7,
        0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
    };
    /* Grey levels: the max / min of each clipped window. */
    static const uint8_t ramp[20] = {
        1, 2, 3, 4, 5,
        6, 7, 8, 9, 10,
        11, 12, 13, 14, 15,
        16, 17, 18, 19, 20,
    };
    static const uint8_t ramp_d3[20] = {
        7, 8, 9, 10, 10,
        12, 13, 14, 15, 15,
        17, 18, 19, 20, 20,
        17, 18, 19, 20, 20,
    };
    static const uint8_t ramp_e3[20] = {
        1, 1, 2, 3, 4,
        1, 1, 2, 3, 4,
        6, 6, 7, 8, 9,
        11, 11, 12, 13, 14,
    };
    static uint8_t ramp_d9[20], ramp_e9[20];

    (void)state;
    memset(ramp_d9, 20, sizeof ramp_d9);
    memset(ramp_e9, 1, sizeof ramp_e9);
    check_morph(lt_dilate, corner, 5, 4, 1, corner);
    check_morph(lt_erode, ramp, 5, 4, 1, ramp);
    check_morph(lt_dilate, corner, 5, 4, 3, corner_d3);
    check_morph(lt_dilate, corner, 5, 4, 5, corner_d5);
    check_morph(lt_dilate, mid, 5, 4, 3, mid_d3);
    check_morph(lt_erode, full, 5, 4, 3, full);   /* outside does not erode */
    check_morph(lt_erode, full, 5, 4, 101, full);
    check_morph(lt_erode, corner, 5, 4, 3, zero);
    check_morph(lt_dilate, zero, 5, 4, 7, zero);  /* nor does it grow */
    check_morph(lt_erode, block, 5, 4, 3, block_e3);
    check_morph(lt_dilate, ramp, 5, 4, 3, ramp_d3);
    check_morph(lt_erode, ramp, 5, 4, 3, ramp_e3);
    check_morph(lt_dilate, ramp, 5, 4, 9, ramp_d9);  /* larger than it */
    check_morph(lt_erode, ramp, 5, 4, 99, ramp_e9);
    /* One row, one column. */
    check_morph(lt_dilate, (const uint8_t[]){ 0, 0, 5, 0, 0, 0, 0 }, 7, 1, 5,
                (const uint8_t[]){ 5, 5, 5, 5, 5, 0, 0 });
    check_morph(lt_erode, (const uint8_t[]){ 3, 3, 5, 3, 3, 3, 1 }, 1, 7, 3,
                (const uint8_t[]){ 3, 3, 3, 3, 3, 1, 1 });
}

/* The plain definition, on the same image, at a larger size with a stride:
 * dilation and erosion by a clipped window. */
static void
test_morphology_definition(void **state)
{
    enum { W = 37, H = 23, S = 41 };
    uint8_t src[H * S], out[H * W], want[H * W];
    lt_image img;

    (void)state;
    srand(7);
    for (int i = 0; i < H * S; i++)
        src[i] = (uint8_t)(rand() % 4 == 0 ? rand() : 0);
    lt_image_init(&img, src, S, W, H, LT_FORMAT_GRAY8);
    for (int size = 1; size <= 15; size += 2) {
        for (int e = 0; e < 2; e++) {
            int r = size / 2;

            for (int y = 0; y < H; y++) {
                for (int x = 0; x < W; x++) {
                    int v = e ? 255 : 0;

                    for (int j = y - r; j <= y + r; j++)
                        for (int i = x - r; i <= x + r; i++)
                            if (i >= 0 && i < W && j >= 0 && j < H) {
                                int s = src[j * S + i];

                                v = e ? (s < v ? s : v) : (s > v ? s : v);
                            }
                    want[y * W + x] = (uint8_t)v;
                }
            }
            assert_int_equal((e ? lt_erode : lt_dilate)(&img, size, out, W),
                             LT_OK);
            assert_memory_equal(out, want, sizeof want);
        }
    }
}

static void
test_label_diagonal(void **state)
{
    /* Component 1 starts at (5, 0); component 2 at (0, 1) joins (1, 2) and
     * (2, 3) only by corners; component 3 is a U whose arms meet below. */
    static const uint8_t img8[6 * 8] = {
        0, 0, 0, 0, 0, 1, 1, 0,
        1, 0, 0, 0, 0, 0, 0, 0,
        0, 1, 0, 0, 9, 0, 0, 9,
        0, 0, 1, 0, 9, 0, 0, 9,
        0, 0, 0, 0, 9, 9, 9, 9,
        1, 0, 0, 0, 0, 0, 0, 0,
    };
    static const int32_t want[6 * 8] = {
        0, 0, 0, 0, 0, 1, 1, 0,
        2, 0, 0, 0, 0, 0, 0, 0,
        0, 2, 0, 0, 3, 0, 0, 3,
        0, 0, 2, 0, 3, 0, 0, 3,
        0, 0, 0, 0, 3, 3, 3, 3,
        4, 0, 0, 0, 0, 0, 0, 0,
    };
    int32_t labels[6 * 8];
    lt_blob b[4];
    lt_image img;

    (void)state;
    lt_image_init(&img, img8, 8, 8, 6, LT_FORMAT_GRAY8);
    memset(b, 0, sizeof b);
    assert_int_equal(lt_label(&img, labels, b, 4), 4);
    assert_memory_equal(labels, want, sizeof want);
    assert_int_equal(b[0].x, 5);
    assert_int_equal(b[0].y, 0);
    assert_int_equal(b[0].width, 2);
    assert_int_equal(b[0].height, 1);
    assert_int_equal(b[0].area, 2);
    assert_true(b[0].cx == 5.5 && b[0].cy == 0);
    assert_int_equal(b[1].x, 0);
    assert_int_equal(b[1].y, 1);
    assert_int_equal(b[1].width, 3);
    assert_int_equal(b[1].height, 3);
    assert_int_equal(b[1].area, 3);
    assert_true(b[1].cx == 1 && b[1].cy == 2);
    assert_int_equal(b[2].x, 4);
    assert_int_equal(b[2].y, 2);
    assert_int_equal(b[2].width, 4);
    assert_int_equal(b[2].height, 3);
    assert_int_equal(b[2].area, 8);
    /* x: 4 4 4 5 6 7 7 7 = 44; y: 2 3 4 4 4 2 3 4 = 26 */
    assert_true(b[2].cx == 44.0 / 8 && b[2].cy == 26.0 / 8);
    assert_int_equal(b[3].x, 0);
    assert_int_equal(b[3].y, 5);
    assert_int_equal(b[3].area, 1);

    /* Fewer slots: the count is still all of them; the rest untouched. */
    memset(b, 0x55, sizeof b);
    assert_int_equal(lt_label(&img, NULL, b, 1), 4);
    assert_int_equal(b[0].x, 5);
    assert_int_equal(b[1].x, 0x55555555);
    assert_int_equal(lt_label(&img, NULL, NULL, 0), 4);
}

static void
test_label_empty_and_full(void **state)
{
    uint8_t z[12] = { 0 }, f[12];
    int32_t labels[12];
    lt_blob b;
    lt_image img;

    (void)state;
    memset(f, 255, sizeof f);
    lt_image_init(&img, z, 4, 4, 3, LT_FORMAT_GRAY8);
    memset(labels, 0x11, sizeof labels);
    assert_int_equal(lt_label(&img, labels, &b, 1), 0);
    for (int i = 0; i < 12; i++)
        assert_int_equal(labels[i], 0);
    lt_image_init(&img, f, 4, 4, 3, LT_FORMAT_GRAY8);
    assert_int_equal(lt_label(&img, labels, &b, 1), 1);
    for (int i = 0; i < 12; i++)
        assert_int_equal(labels[i], 1);
    assert_int_equal(b.x, 0);
    assert_int_equal(b.y, 0);
    assert_int_equal(b.width, 4);
    assert_int_equal(b.height, 3);
    assert_int_equal(b.area, 12);
    assert_true(b.cx == 1.5 && b.cy == 1);
    /* A checkerboard: every pixel touches its diagonal neighbours. */
    for (int i = 0; i < 12; i++)
        f[i] = (uint8_t)(((i % 4) + (i / 4)) % 2 ? 255 : 0);
    assert_int_equal(lt_label(&img, labels, &b, 1), 1);
    assert_int_equal(b.area, 6);
    /* Stripes two apart: separate columns. */
    for (int i = 0; i < 12; i++)
        f[i] = (uint8_t)(i % 2 ? 0 : 1);
    assert_int_equal(lt_label(&img, labels, NULL, 0), 2);
    assert_int_equal(labels[0], 1);
    assert_int_equal(labels[2], 2);
    assert_int_equal(labels[10], 2);
}

/* 60 x 60: 0 bounds give 6..20 on each side.  The blocks are 7 or more
 * apart, and 3 or more from the border, so the closing leaves them be. */
static uint8_t *
scene(lt_image *img, lt_format fmt)
{
    uint8_t *buf = frame_new(img, 60, 60, fmt, 3, GREY, -1);

    rect(buf, img->stride, fmt, 3, 3, 6, 6, RED);     /* A: kept */
    rect(buf, img->stride, fmt, 20, 3, 5, 5, RED);    /* B: 5 wide */
    rect(buf, img->stride, fmt, 3, 20, 20, 20, RED);  /* C: 20 x 20, kept */
    rect(buf, img->stride, fmt, 30, 20, 21, 6, RED);  /* D: 21 wide */
    rect(buf, img->stride, fmt, 30, 35, 6, 20, RED);  /* E: kept */
    return buf;
}

static void
assert_blob(const lt_blob *b, int x, int y, int w, int h, int area, double cx,
            double cy)
{
    assert_int_equal(b->x, x);
    assert_int_equal(b->y, y);
    assert_int_equal(b->width, w);
    assert_int_equal(b->height, h);
    assert_int_equal(b->area, area);
    assert_true(b->cx == cx);
    assert_true(b->cy == cy);
}

static void
test_extract_size_filter(void **state)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    lt_blob out[8];
    lt_image img;

    (void)state;
    for (size_t f = 0; f < N_FORMATS; f++) {
        uint8_t *buf = scene(&img, all_formats[f]);

        lt_extract_config_init(&cfg, 60, 60);
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extractor_component_count(ex), 0);
        memset(out, 0, sizeof out);
        assert_int_equal(lt_extract(ex, &img, 0, out, 8), 3);
        assert_int_equal(lt_extractor_component_count(ex), 5);
        assert_blob(&out[0], 3, 3, 6, 6, 36, 5.5, 5.5);
        assert_blob(&out[1], 3, 20, 20, 20, 400, 12.5, 29.5);
        assert_blob(&out[2], 30, 35, 6, 20, 120, 32.5, 44.5);
        lt_extractor_free(ex);
        free(buf);
    }

    /* Bounds are inclusive at both ends. */
    {
        uint8_t *buf = scene(&img, LT_FORMAT_RGB);

        lt_extract_config_init(&cfg, 60, 60);
        cfg.min_width = 5; /* now B too */
        cfg.max_width = 21; /* and D */
        cfg.min_height = 5;
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extract(ex, &img, 0, out, 8), 5);
        assert_blob(&out[1], 20, 3, 5, 5, 25, 22, 5);
        assert_blob(&out[3], 30, 20, 21, 6, 126, 40, 22.5);
        lt_extractor_free(ex);

        cfg.min_width = 7;  /* drops A (6) and E (6) */
        cfg.max_width = 20; /* drops D (21) */
        cfg.min_height = 0; /* 6 */
        cfg.max_height = 19; /* drops C and E (20) */
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extract(ex, &img, 0, out, 8), 0);
        lt_extractor_free(ex);

        cfg.min_width = 6;
        cfg.max_height = 20;
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extract(ex, &img, 0, out, 8), 3);
        lt_extractor_free(ex);
        free(buf);
    }
}

static void
test_extract_cap(void **state)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    lt_blob out[4];
    lt_image img;
    uint8_t *buf = scene(&img, LT_FORMAT_BGRX);

    (void)state;
    lt_extract_config_init(&cfg, 60, 60);
    cfg.max_detections = 2;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    memset(out, 0x44, sizeof out);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 2);
    assert_blob(&out[0], 3, 3, 6, 6, 36, 5.5, 5.5);
    assert_blob(&out[1], 3, 20, 20, 20, 400, 12.5, 29.5);
    assert_int_equal(out[2].x, 0x44444444);
    /* max_out caps too, and 0 with NULL is allowed. */
    assert_int_equal(lt_extract(ex, &img, 0, out, 1), 1);
    assert_blob(&out[0], 3, 3, 6, 6, 36, 5.5, 5.5);
    assert_int_equal(lt_extract(ex, &img, 0, NULL, 0), 0);
    assert_int_equal(lt_extractor_component_count(ex), 5);
    lt_extractor_free(ex);
    free(buf);
}

/* Closing joins what a small gap separates; the element size and count
 * decide how small. */
static void
test_extract_closing(void **state)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    lt_blob out[4];
    lt_image img;
    uint8_t *buf = frame_new(&img, 40, 20, LT_FORMAT_RGB, 0, GREY, 0);

    (void)state;
    /* Two 8 x 8 blocks 4 apart (x 3..10 and 15..22). */
    rect(buf, img.stride, LT_FORMAT_RGB, 3, 5, 8, 8, RED);
    rect(buf, img.stride, LT_FORMAT_RGB, 15, 5, 8, 8, RED);
    lt_extract_config_init(&cfg, 40, 20);
    cfg.min_width = cfg.min_height = 1;
    cfg.max_width = cfg.max_height = 40;
    /* 3 x 3 twice: radius 2 bridges a gap of 4. */
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 1);
    assert_blob(&out[0], 3, 5, 20, 8, 160, 12.5, 8.5);
    lt_extractor_free(ex);
    /* 3 x 3 once: radius 1 does not. */
    cfg.morph_count = 1;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 2);
    lt_extractor_free(ex);
    /* 5 x 5 once is 3 x 3 twice; 9 x 9 once is 3 x 3 four times. */
    cfg.morph_size = 5;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 1);
    lt_extractor_free(ex);
    cfg.morph_size = 1;
    cfg.morph_count = 5;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 2);
    lt_extractor_free(ex);
    cfg.morph_size = 3;
    cfg.morph_count = 0;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 2);
    lt_extractor_free(ex);
    free(buf);

    /* Within the radius of the border, a closing reaches the border: the
     * dilation stops there, and the erosion ignores what lies beyond (as
     * cv::morphologyEx does).  A 4 x 4 block at (1, 2) closes to 5 x 6. */
    buf = frame_new(&img, 20, 20, LT_FORMAT_RGB, 0, GREY, 0);
    rect(buf, img.stride, LT_FORMAT_RGB, 1, 2, 4, 4, RED);
    lt_extract_config_init(&cfg, 20, 20);
    cfg.min_width = cfg.min_height = 1;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 0, out, 4), 1);
    assert_blob(&out[0], 0, 0, 5, 6, 30, 2, 2.5);
    lt_extractor_free(ex);
    free(buf);
}

/* The closed stage (bit planes inside) is the byte-image lt_dilate then
 * lt_erode of the mask stage by the single square the closing amounts to,
 * for radii on both sides of 64 bits and beyond the frame. */
static void
test_closing_matches_bytes(void **state)
{
    static const struct {
        int w, h, size, count;
    } cases[] = {
        { 1, 1, 3, 1 },     { 1, 50, 3, 2 },    { 50, 1, 5, 1 },
        { 63, 20, 3, 2 },   { 64, 64, 5, 3 },   { 65, 31, 3, 7 },
        { 130, 70, 127, 1 }, { 130, 70, 129, 1 }, { 200, 90, 3, 64 },
        { 300, 40, 257, 1 }, { 91, 91, 3, 200 }, { 129, 5, 65, 3 },
    };

    (void)state;
    srand(11);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int w = cases[i].w, h = cases[i].h;
        int k = cases[i].count * (cases[i].size - 1) + 1;
        size_t n = (size_t)w * h;
        uint8_t *mask = malloc(n), *tmp = malloc(n), *want = malloc(n);
        uint8_t *closed = malloc(n);
        lt_extract_config cfg;
        lt_extractor *ex;
        lt_image img, m;
        uint8_t *buf = frame_new(&img, w, h, LT_FORMAT_RGBA, 1, GREY, -1);

        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (rand() % 7 == 0 || ((x / 9 + y / 4) % 5 == 0 &&
                                        rand() % 3))
                    put(buf, img.stride, LT_FORMAT_RGBA, x, y, RED);
        lt_extract_config_init(&cfg, w, h);
        cfg.morph_size = cases[i].size;
        cfg.morph_count = cases[i].count;
        cfg.min_width = cfg.min_height = 1;
        cfg.max_width = w;
        cfg.max_height = h;
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_true(lt_extract(ex, &img, 1, NULL, 0) == 0);
        assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, mask, w),
                         LT_OK);
        assert_int_equal(lt_extractor_stage(ex, LT_STAGE_CLOSED, closed, w),
                         LT_OK);
        lt_image_init(&m, mask, w, w, h, LT_FORMAT_GRAY8);
        assert_int_equal(lt_dilate(&m, k, tmp, w), LT_OK);
        lt_image_init(&m, tmp, w, w, h, LT_FORMAT_GRAY8);
        assert_int_equal(lt_erode(&m, k, want, w), LT_OK);
        assert_memory_equal(closed, want, n);
        lt_extractor_free(ex);
        free(buf);
        free(mask);
        free(tmp);
        free(want);
        free(closed);
    }
}

static void
test_stages(void **state)
{
    /* 8 x 6 grey, two pixels (200, 40, 40) -> 146 one apart, and a
     * greyish one (100, 90, 90) -> S = 10 / 280 -> 9, below 0.2. */
    static const uint8_t want_sat_row2[8] = { 0, 0, 146, 0, 146, 0, 0, 9 };
    static const uint8_t want_mask_row2[8] = { 0, 0, 255, 0, 255, 0, 0, 0 };
    static const uint8_t want_closed_row2[8] = { 0, 0, 255, 255, 255, 0, 0,
                                                 0 };
    lt_extract_config cfg;
    lt_extractor *ex;
    uint8_t st[6][10];
    lt_blob out[2];
    lt_image img;
    uint8_t *buf = frame_new(&img, 8, 6, LT_FORMAT_XBGR, 4, GREY, 255);

    (void)state;
    put(buf, img.stride, LT_FORMAT_XBGR, 2, 2, (rgb){ 200, 40, 40 });
    put(buf, img.stride, LT_FORMAT_XBGR, 4, 2, (rgb){ 200, 40, 40 });
    put(buf, img.stride, LT_FORMAT_XBGR, 7, 2, (rgb){ 100, 90, 90 });
    lt_extract_config_init(&cfg, 8, 6);
    cfg.morph_count = 1;
    cfg.min_width = cfg.min_height = 1;
    cfg.max_width = cfg.max_height = 8;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);

    assert_int_equal(lt_extract(ex, &img, 0, out, 2), 1);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, &st[0][0], 10),
                     LT_ERROR_NOT_FOUND);
    assert_non_null(strstr(lt_last_error(), "recorded no stages"));

    assert_int_equal(lt_extract(ex, &img, 1, out, 2), 1);
    assert_blob(&out[0], 2, 2, 3, 1, 3, 3, 2);
    for (int s = 0; s < LT_STAGE_COUNT; s++) {
        const uint8_t *want = s == LT_STAGE_SATURATION ? want_sat_row2
                              : s == LT_STAGE_MASK     ? want_mask_row2
                                                       : want_closed_row2;

        memset(st, 0x99, sizeof st);
        assert_int_equal(lt_extractor_stage(ex, (lt_stage)s, &st[0][0], 10),
                         LT_OK);
        for (int y = 0; y < 6; y++) {
            for (int x = 0; x < 8; x++)
                assert_int_equal(st[y][x], y == 2 ? want[x] : 0);
            assert_int_equal(st[y][8], 0x99);
        }
    }
    lt_extractor_free(ex);

    /* Components stage: only what the size filter keeps. */
    cfg.min_width = 4;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(ex, &img, 1, out, 2), 0);
    assert_int_equal(lt_extractor_component_count(ex), 1);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_CLOSED, &st[0][0], 10),
                     LT_OK);
    assert_int_equal(st[2][3], 255);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_COMPONENTS, &st[0][0],
                                        10), LT_OK);
    for (int y = 0; y < 6; y++)
        for (int x = 0; x < 8; x++)
            assert_int_equal(st[y][x], 0);
    lt_extractor_free(ex);
    free(buf);
}

static void
expect_new_fails(const lt_extract_config *cfg, int code, const char *text)
{
    lt_extractor *ex = (lt_extractor *)(uintptr_t)1;

    assert_int_equal(lt_extractor_new(cfg, &ex), code);
    assert_null(ex);
    assert_non_null(strstr(lt_last_error(), text));
}

static void
test_config_checks(void **state)
{
    lt_extract_config cfg;
    lt_extractor *ex;

    (void)state;
    assert_int_equal(lt_extractor_new(NULL, &ex), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "cfg"));
    lt_extract_config_init(&cfg, 64, 48);
    assert_int_equal(lt_extractor_new(&cfg, NULL), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "out"));

    cfg.width = 0;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "frame 0x48");
    cfg.width = 65537;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "65536");
    cfg.width = 65536;
    cfg.height = 65536;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "pixels");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.saturation_threshold = -0.01;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "saturation_threshold");
    cfg.saturation_threshold = 1.01;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "saturation_threshold");
    cfg.saturation_threshold = (double)NAN;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "saturation_threshold");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.morph_size = 0;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "morph_size 0");
    cfg.morph_size = 4;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "morph_size 4");
    cfg.morph_size = -3;
    expect_new_fails(&cfg, LT_ERROR_SIZE, "morph_size -3");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.morph_count = -1;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "morph_count");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.min_height = -1;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "negative");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.max_width = -5;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "negative");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.max_detections = 0;
    expect_new_fails(&cfg, LT_ERROR_RANGE, "max_detections");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.min_width = 30; /* > 64 / 3 = 21 */
    expect_new_fails(&cfg, LT_ERROR_RANGE, "min_width 30 is more than "
                     "max_width 21");
    lt_extract_config_init(&cfg, 64, 48);
    cfg.max_height = 3; /* < ceil(4.8) = 5 */
    expect_new_fails(&cfg, LT_ERROR_RANGE, "min_height 5 is more than "
                     "max_height 3");
    /* Too small for the paper's rule: W / 3 rounds to 0. */
    lt_extract_config_init(&cfg, 2, 9);
    expect_new_fails(&cfg, LT_ERROR_RANGE, "min_width 1");

    /* Extremes that are valid. */
    lt_extract_config_init(&cfg, 1, 1);
    cfg.min_width = cfg.min_height = cfg.max_width = cfg.max_height = 1;
    cfg.saturation_threshold = 1;
    cfg.morph_size = 10001;
    cfg.morph_count = 1000000;
    cfg.max_detections = 1 << 30;
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    lt_extractor_free(ex);
    lt_extractor_free(NULL);
}

/* Whether lt_extractor_new takes a w x h frame with these bounds (the
 * oracle for lt_extract_frame_limits). */
static bool
extractor_takes(int w, int h, int min_w, int max_w, int min_h, int max_h)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    int ret;

    lt_extract_config_init(&cfg, w, h);
    cfg.min_width = min_w;
    cfg.max_width = max_w;
    cfg.min_height = min_h;
    cfg.max_height = max_h;
    ret = lt_extractor_new(&cfg, &ex);
    lt_extractor_free(ex);
    return ret == LT_OK;
}

/* The sizes lt_extract_frame_limits admits are exactly those
 * lt_extractor_new takes, for bounds given or not on each axis, checked
 * at every width 1..320 and around each edge; and its exact values. */
static void
test_frame_limits(void **state)
{
    static const int bounds[][2] = {
        {0, 0}, {1, 0}, {2, 0}, {5, 0}, {107, 0}, {21845, 0},
        {0, 1}, {0, 2}, {0, 7}, {0, 6553}, {0, 6554},
        {1, 1}, {3, 9}, {9, 9}, {4, 65536},
    };
    lt_extract_config cfg;
    int a, b, c, d;

    (void)state;
    for (size_t i = 0; i < sizeof bounds / sizeof bounds[0]; i++) {
        int lo = bounds[i][0], hi = bounds[i][1], w0, w1, h0, h1;
        int edges[] = { 3 * lo - 1, 3 * lo, 3 * lo + 1, 10 * hi - 1,
                        10 * hi, 10 * hi + 1, 65535, 65536 };

        lt_extract_config_init(&cfg, 0, 0);
        cfg.min_width = lo;
        cfg.max_width = hi;
        assert_int_equal(lt_extract_frame_limits(&cfg, &w0, &w1, &h0, &h1),
                         LT_OK);
        assert_int_equal(h0, 3);
        assert_int_equal(h1, 65536);
        for (int w = 1; w <= 320 + 8; w++) {
            int x = w <= 320 ? w : edges[w - 321];

            if (x < 1 || x > 65536)
                continue;
            /* Width on the width axis, then the same on the height axis. */
            assert_int_equal(extractor_takes(x, 3, lo, hi, 0, 0),
                             x >= w0 && x <= w1);
            assert_int_equal(extractor_takes(3, x, 0, 0, lo, hi),
                             x >= w0 && x <= w1);
        }
    }

    lt_extract_config_init(&cfg, 640, 480);
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, &c, &d), LT_OK);
    assert_true(a == 3 && b == 65536 && c == 3 && d == 65536);
    cfg.min_width = 5;
    cfg.max_height = 2;
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, &c, &d), LT_OK);
    assert_true(a == 15 && b == 65536 && c == 1 && d == 20);
    /* No size at all: the outputs stay. */
    cfg.min_width = 30;
    cfg.max_width = 10;
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, &c, &d),
                     LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "min_width 30 and max_width 10"));
    assert_true(a == 15 && b == 65536 && c == 1 && d == 20);
    lt_extract_config_init(&cfg, 640, 480);
    cfg.min_height = 21846;
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, &c, &d),
                     LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "min_height 21846"));
    cfg.min_height = -1;
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, &c, &d),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_extract_frame_limits(NULL, &a, &b, &c, &d),
                     LT_ERROR_NULL);
    assert_int_equal(lt_extract_frame_limits(&cfg, &a, &b, NULL, &d),
                     LT_ERROR_NULL);
}

/* The vehicle rule's bounds, exactly: from the frame's shorter side without
 * metres, from 1.2 m and 20 m with them; bounds given stay; bad input
 * leaves cfg alone.  An extractor takes the result and keeps a car the
 * paper's rule drops. */
static void
test_vehicle_bounds(void **state)
{
    static const struct {
        int w, h;
        double mpp;
        int minw, minh, maxw, maxh;
    } cases[] = {
        {640, 480, 0, 8, 8, 213, 160},
        {1920, 1080, 0, 17, 17, 640, 360},
        {3840, 2160, 0, 34, 34, 1280, 720},
        {480, 640, 0, 8, 8, 160, 213},
        {64, 48, 0, 1, 1, 21, 16},
        {65, 65, 0, 2, 2, 21, 21},
        {3, 3, 0, 1, 1, 1, 1},
        {2, 1, 0, 1, 1, 1, 1},
        {640, 480, 0.1, 12, 12, 200, 200},
        {0, 0, 0.05, 24, 24, 400, 400},
        {0, 0, 0.07, 18, 18, 285, 285},
        {0, 0, 30.0, 1, 1, 1, 1},
        {0, 0, 1e-9, 65536, 65536, 65536, 65536},
    };
    lt_extract_config cfg, before;
    lt_extractor *ex;
    uint8_t *pix;
    lt_blob blobs[4];
    lt_image img;

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        lt_extract_config_init(&cfg, cases[i].w, cases[i].h);
        assert_int_equal(lt_extract_vehicle_bounds(&cfg, cases[i].mpp),
                         LT_OK);
        assert_int_equal(cfg.min_width, cases[i].minw);
        assert_int_equal(cfg.min_height, cases[i].minh);
        assert_int_equal(cfg.max_width, cases[i].maxw);
        assert_int_equal(cfg.max_height, cases[i].maxh);
    }
    /* Bounds given in pixels stay. */
    lt_extract_config_init(&cfg, 640, 480);
    cfg.min_width = 5;
    cfg.max_height = 7;
    assert_int_equal(lt_extract_vehicle_bounds(&cfg, 0.0), LT_OK);
    assert_true(cfg.min_width == 5 && cfg.min_height == 8 &&
                cfg.max_width == 213 && cfg.max_height == 7);
    /* Bad input: cfg untouched. */
    lt_extract_config_init(&cfg, 640, 480);
    before = cfg;
    assert_int_equal(lt_extract_vehicle_bounds(&cfg, -0.1), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "metres_per_pixel -0.1"));
    assert_int_equal(lt_extract_vehicle_bounds(&cfg, NAN), LT_ERROR_RANGE);
    assert_int_equal(lt_extract_vehicle_bounds(&cfg, INFINITY),
                     LT_ERROR_RANGE);
    assert_memory_equal(&cfg, &before, sizeof cfg);
    lt_extract_config_init(&cfg, 0, 480);
    before = cfg;
    assert_int_equal(lt_extract_vehicle_bounds(&cfg, 0.0), LT_ERROR_SIZE);
    assert_non_null(strstr(lt_last_error(), "frame 0x480"));
    assert_memory_equal(&cfg, &before, sizeof cfg);
    assert_int_equal(lt_extract_vehicle_bounds(NULL, 0.0), LT_ERROR_NULL);

    /* A 30 x 12 red car on grey, 640 x 480: the vehicle rule keeps it, the
     * paper's (64..213 x 48..160) does not. */
    pix = calloc((size_t)640 * 480 * 3, 1);
    assert_non_null(pix);
    memset(pix, 100, (size_t)640 * 480 * 3);
    for (int y = 200; y < 212; y++)
        for (int x = 300; x < 330; x++) {
            uint8_t *p = pix + ((size_t)y * 640 + x) * 3;
            p[0] = 200;
            p[1] = 30;
            p[2] = 30;
        }
    lt_image_init(&img, pix, 640 * 3, 640, 480, LT_FORMAT_RGB);
    for (int rule = 0; rule < 2; rule++) {
        lt_extract_config_init(&cfg, 640, 480);
        if (rule == 0)
            assert_int_equal(lt_extract_vehicle_bounds(&cfg, 0.0), LT_OK);
        assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
        assert_int_equal(lt_extract(ex, &img, 0, blobs, 4),
                         rule == 0 ? 1 : 0);
        if (rule == 0)
            assert_true(blobs[0].x == 300 && blobs[0].y == 200 &&
                        blobs[0].width == 30 && blobs[0].height == 12);
        lt_extractor_free(ex);
    }
    free(pix);
}

static void
test_argument_checks(void **state)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    uint8_t px[16 * 8 * 4] = { 0 }, dst[16 * 8];
    int32_t labels[16 * 8];
    lt_image rgb8, gray, bad;
    lt_blob b;

    (void)state;
    lt_image_init(&rgb8, px, 16 * 3, 16, 8, LT_FORMAT_RGB);
    lt_image_init(&gray, px, 16, 16, 8, LT_FORMAT_GRAY8);

    /* lt_saturation, lt_saturation_mask */
    assert_int_equal(lt_saturation(NULL, dst, 16), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "lt_saturation: src"));
    assert_int_equal(lt_saturation(&rgb8, NULL, 16), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "dst"));
    assert_int_equal(lt_saturation(&rgb8, dst, 15), LT_ERROR_STRIDE);
    assert_int_equal(lt_saturation(&gray, dst, 16), LT_ERROR_FORMAT);
    assert_int_equal(lt_saturation(&rgb8, px + 8, 16), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "overlaps"));
    bad = rgb8;
    bad.stride = 47;
    assert_int_equal(lt_saturation(&bad, dst, 16), LT_ERROR_STRIDE);
    bad = rgb8;
    bad.width = 0;
    assert_int_equal(lt_saturation(&bad, dst, 16), LT_ERROR_SIZE);
    bad = rgb8;
    bad.format = LT_FORMAT_COUNT;
    assert_int_equal(lt_saturation(&bad, dst, 16), LT_ERROR_FORMAT);
    bad = rgb8;
    bad.data = NULL;
    assert_int_equal(lt_saturation_mask(&bad, 0.2, dst, 16), LT_ERROR_NULL);
    assert_int_equal(lt_saturation_mask(&rgb8, 0.2, NULL, 16), LT_ERROR_NULL);
    assert_int_equal(lt_saturation_mask(&rgb8, 0.2, dst, 3), LT_ERROR_STRIDE);
    assert_int_equal(lt_saturation_mask(&gray, 0.2, dst, 16),
                     LT_ERROR_FORMAT);
    assert_int_equal(lt_saturation_mask(&rgb8, -0.5, dst, 16),
                     LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "threshold -0.5"));
    assert_int_equal(lt_saturation_mask(&rgb8, 1.5, dst, 16), LT_ERROR_RANGE);
    assert_int_equal(lt_saturation_mask(&rgb8, (double)NAN, dst, 16),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_saturation_mask(&rgb8, 0.2, px, 16), LT_ERROR_RANGE);

    /* lt_dilate, lt_erode */
    assert_int_equal(lt_dilate(NULL, 3, dst, 16), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "lt_dilate: src"));
    assert_int_equal(lt_erode(&rgb8, 3, dst, 16), LT_ERROR_FORMAT);
    assert_int_equal(lt_dilate(&gray, 2, dst, 16), LT_ERROR_SIZE);
    assert_non_null(strstr(lt_last_error(), "size 2"));
    assert_int_equal(lt_erode(&gray, 0, dst, 16), LT_ERROR_SIZE);
    assert_int_equal(lt_erode(&gray, -1, dst, 16), LT_ERROR_SIZE);
    assert_int_equal(lt_dilate(&gray, 3, NULL, 16), LT_ERROR_NULL);
    assert_int_equal(lt_dilate(&gray, 3, dst, 15), LT_ERROR_STRIDE);
    assert_int_equal(lt_dilate(&gray, 3, px + 100, 16), LT_ERROR_RANGE);
    assert_int_equal(lt_erode(&gray, 3, px, 16), LT_ERROR_RANGE);
    bad = gray;
    bad.height = 0;
    assert_int_equal(lt_erode(&bad, 3, dst, 16), LT_ERROR_SIZE);

    /* lt_label */
    assert_int_equal(lt_label(NULL, labels, &b, 1), LT_ERROR_NULL);
    assert_int_equal(lt_label(&rgb8, labels, &b, 1), LT_ERROR_FORMAT);
    assert_int_equal(lt_label(&gray, labels, NULL, 1), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "blobs"));
    assert_int_equal(lt_label(&gray, labels, &b, -1), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "max_blobs"));
    bad = gray;
    bad.stride = 15;
    assert_int_equal(lt_label(&bad, labels, &b, 1), LT_ERROR_STRIDE);

    /* The extractor */
    lt_extract_config_init(&cfg, 16, 8);
    assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
    assert_int_equal(lt_extract(NULL, &rgb8, 0, &b, 1), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "ex"));
    assert_int_equal(lt_extract(ex, NULL, 0, &b, 1), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "frame"));
    assert_int_equal(lt_extract(ex, &gray, 0, &b, 1), LT_ERROR_FORMAT);
    bad = rgb8;
    bad.width = 15;
    assert_int_equal(lt_extract(ex, &bad, 0, &b, 1), LT_ERROR_MISMATCH);
    assert_non_null(strstr(lt_last_error(), "15x8"));
    bad = rgb8;
    bad.height = 9;
    assert_int_equal(lt_extract(ex, &bad, 0, &b, 1), LT_ERROR_MISMATCH);
    bad = rgb8;
    bad.stride = 40;
    assert_int_equal(lt_extract(ex, &bad, 0, &b, 1), LT_ERROR_STRIDE);
    assert_int_equal(lt_extract(ex, &rgb8, 0, NULL, 1), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "out"));
    assert_int_equal(lt_extract(ex, &rgb8, 0, &b, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_extract(ex, &rgb8, 0, &b, 1), 0);

    assert_int_equal(lt_extractor_component_count(NULL), LT_ERROR_NULL);
    assert_int_equal(lt_extractor_get_config(NULL, &cfg), LT_ERROR_NULL);
    assert_int_equal(lt_extractor_get_config(ex, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_extract(ex, &rgb8, 1, NULL, 0), 0);
    assert_int_equal(lt_extractor_stage(NULL, LT_STAGE_MASK, dst, 16),
                     LT_ERROR_NULL);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_COUNT, dst, 16),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_extractor_stage(ex, (lt_stage)-1, dst, 16),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, NULL, 16),
                     LT_ERROR_NULL);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, dst, 15),
                     LT_ERROR_STRIDE);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, dst, 16), LT_OK);
    /* A failed lt_extract leaves the stages as they were. */
    assert_int_equal(lt_extract(ex, &gray, 1, NULL, 0), LT_ERROR_FORMAT);
    assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, dst, 16), LT_OK);
    lt_extractor_free(ex);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_init),
        cmocka_unit_test(test_resolved_bounds),
        cmocka_unit_test(test_saturation_values),
        cmocka_unit_test(test_threshold_boundary),
        cmocka_unit_test(test_formats_and_strides),
        cmocka_unit_test(test_morphology_borders),
        cmocka_unit_test(test_morphology_definition),
        cmocka_unit_test(test_label_diagonal),
        cmocka_unit_test(test_label_empty_and_full),
        cmocka_unit_test(test_extract_size_filter),
        cmocka_unit_test(test_extract_cap),
        cmocka_unit_test(test_extract_closing),
        cmocka_unit_test(test_closing_matches_bytes),
        cmocka_unit_test(test_stages),
        cmocka_unit_test(test_config_checks),
        cmocka_unit_test(test_frame_limits),
        cmocka_unit_test(test_vehicle_bounds),
        cmocka_unit_test(test_argument_checks),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
