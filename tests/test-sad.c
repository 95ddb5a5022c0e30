/* Tests of the SAD search driver: argument checks, the default sizes, the
 * choice of kernel set, exact results on constructed frames (a planted
 * patch, the tie rule), and clipping at every border of frames that end at
 * a page boundary, with every kernel set; the same for rectangular
 * templates and windows, and the template size of a vehicle box. */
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

static const lt_simd all_sets[] = { LT_SIMD_C, LT_SIMD_SSE2, LT_SIMD_AVX2,
                                    LT_SIMD_AVX512, LT_SIMD_NEON };
#define NSETS (sizeof all_sets / sizeof all_sets[0])

static bool
contains(const char *s, const char *part)
{
    return strstr(s, part) != NULL;
}

/* The search, written out plainly: every candidate of the clipped window,
 * its SAD by two loops, the tie rule by comparisons.  A tw x th template
 * over a search_w x search_h window. */
static lt_match
ref_search_rect(const uint8_t *f, int stride, int w, int h, const uint8_t *t,
                int ts, int tw, int th, int cx, int cy, int search_w,
                int search_h)
{
    int rx = search_w / 2, ry = search_h / 2, hx = tw / 2, hy = th / 2;
    lt_match best = { 0, 0, 0, 0, UINT32_MAX, 0 };
    long bd2 = -1;

    for (int dy = -ry; dy <= ry; dy++) {
        for (int dx = -rx; dx <= rx; dx++) {
            long x0 = (long)cx - hx + dx, y0 = (long)cy - hy + dy;
            long d2 = (long)dx * dx + (long)dy * dy;
            uint32_t sad = 0;

            if (x0 < 0 || y0 < 0 || x0 + tw > w || y0 + th > h)
                continue;
            for (int y = 0; y < th; y++)
                for (int x = 0; x < tw; x++)
                    sad += (uint32_t)abs(f[(y0 + y) * stride + x0 + x] -
                                         t[y * ts + x]);
            best.candidates++;
            if (bd2 < 0 || sad < best.sad ||
                (sad == best.sad &&
                 (d2 < bd2 || (d2 == bd2 && (dy < best.dy ||
                                             (dy == best.dy &&
                                              dx < best.dx)))))) {
                best.sad = sad;
                best.dx = dx;
                best.dy = dy;
                bd2 = d2;
            }
        }
    }
    best.x = cx + best.dx;
    best.y = cy + best.dy;
    return best;
}

static lt_match
ref_search(const uint8_t *f, int stride, int w, int h, const uint8_t *t,
           int ts, int n, int cx, int cy, int search)
{
    return ref_search_rect(f, stride, w, h, t, ts, n, n, cx, cy, search,
                           search);
}

static void
assert_match_equal(const lt_match *a, const lt_match *b)
{
    assert_int_equal(a->x, b->x);
    assert_int_equal(a->y, b->y);
    assert_int_equal(a->dx, b->dx);
    assert_int_equal(a->dy, b->dy);
    assert_int_equal(a->sad, b->sad);
    assert_int_equal(a->candidates, b->candidates);
}

static void
test_default_sizes(void **state)
{
    (void)state;
    assert_int_equal(lt_default_search_size(640, 480), 64);
    assert_int_equal(lt_default_template_size(640, 480), 16);
    assert_int_equal(lt_default_search_size(1280, 720), 128);
    assert_int_equal(lt_default_template_size(1280, 720), 32);
    assert_int_equal(lt_default_search_size(1920, 1080), 192);
    assert_int_equal(lt_default_template_size(1920, 1080), 48);
    /* Rounding to the nearest multiple of 640, at least one. */
    assert_int_equal(lt_default_template_size(959, 540), 16);
    assert_int_equal(lt_default_template_size(960, 540), 32);
    assert_int_equal(lt_default_template_size(320, 240), 16);
    assert_int_equal(lt_default_search_size(320, 240), 32);
    /* Capped by the smaller side, and by 255. */
    assert_int_equal(lt_default_template_size(640, 10), 10);
    assert_int_equal(lt_default_template_size(7, 300), 7);
    assert_int_equal(lt_default_template_size(65536, 65536), 255);
    /* The search size is at least 2. */
    assert_int_equal(lt_default_search_size(15, 15), 2);
    assert_int_equal(lt_default_search_size(1, 1), 2);
    assert_int_equal(lt_default_template_size(1, 1), 1);

    assert_int_equal(lt_default_search_size(0, 480), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "lt_default_search_size"));
    assert_int_equal(lt_default_search_size(640, -1), LT_ERROR_SIZE);
    assert_int_equal(lt_default_template_size(-5, 480), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "lt_default_template_size"));
    assert_int_equal(lt_default_template_size(640, 0), LT_ERROR_SIZE);
}

static void
test_search_args(void **state)
{
    uint8_t px[32 * 24] = { 0 }, t[16 * 20] = { 0 };
    lt_image img;
    lt_match m;

    (void)state;
    lt_image_init(&img, px, 32, 32, 24, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m), LT_OK);

    assert_int_equal(lt_sad_search(NULL, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_NULL);
    assert_true(contains(lt_last_error(), "lt_sad_search: frame is NULL"));
    assert_int_equal(lt_sad_search(&img, NULL, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_search: tmpl is NULL");
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, NULL),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_search: out is NULL");

    img.data = NULL;
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_NULL);
    img.data = px;
    img.format = LT_FORMAT_RGB;
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_FORMAT);
    img.format = LT_FORMAT_GRAY8;
    img.stride = 31;
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_STRIDE);
    assert_true(contains(lt_last_error(), "stride 31"));
    img.stride = 32;
    img.width = 0;
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_SIZE);
    img.width = 32;

    /* Template size outside 1..255, template stride below its row. */
    assert_int_equal(lt_sad_search(&img, t, 16, 0, 16, 12, 8, &m),
                     LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "template size 0"));
    assert_int_equal(lt_sad_search(&img, t, 300, 256, 16, 12, 8, &m),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_sad_search(&img, t, 15, 16, 16, 12, 8, &m),
                     LT_ERROR_STRIDE);
    assert_true(contains(lt_last_error(), "template stride 15"));
    /* A template larger than the frame, in either direction. */
    assert_int_equal(lt_sad_search(&img, t, 25, 25, 16, 12, 8, &m),
                     LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "larger than the frame"));
    lt_image_init(&img, px, 32, 32, 15, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 8, &m),
                     LT_ERROR_SIZE);
    lt_image_init(&img, px, 32, 32, 24, LT_FORMAT_GRAY8);

    /* Search sizes. */
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, -1, &m),
                     LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "search size -1"));
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, 12, 2 * 65536 + 1,
                                   &m), LT_ERROR_SIZE);

    /* No candidate inside the frame. */
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 100, 12, 8, &m),
                     LT_ERROR_RANGE);
    assert_true(contains(lt_last_error(), "no 16x16 patch"));
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 16, -40, 60, &m),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_sad_search(&img, t, 16, 16, -2000000000,
                                   2000000000, 2 * 65536, &m),
                     LT_ERROR_RANGE);
    /* ... while one candidate is enough. */
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 32, 12, 16, &m), LT_OK);
    assert_int_equal(m.candidates, 9);
    assert_int_equal(lt_sad_search(&img, t, 16, 16, 32, 24, 16, &m), LT_OK);
    assert_int_equal(m.candidates, 1);
    assert_int_equal(m.dx, -8);
    assert_int_equal(m.dy, -8);
}

static void
test_map_args(void **state)
{
    uint8_t px[32 * 24] = { 0 }, t[16 * 16] = { 0 };
    uint32_t map[17 * 9];
    lt_image img;

    (void)state;
    lt_image_init(&img, px, 32, 32, 24, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 0, 17, 9, map, 17),
                     LT_OK);
    assert_int_equal(map[0], 0);
    assert_int_equal(lt_sad_map(NULL, t, 16, 16, 0, 0, 17, 9, map, 17),
                     LT_ERROR_NULL);
    assert_int_equal(lt_sad_map(&img, NULL, 16, 16, 0, 0, 17, 9, map, 17),
                     LT_ERROR_NULL);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 0, 17, 9, NULL, 17),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_map: map is NULL");
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 0, 0, 9, map, 17),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 0, 17, 0, map, 17),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 0, 17, 9, map, 16),
                     LT_ERROR_STRIDE);
    assert_true(contains(lt_last_error(), "map stride 16"));
    assert_int_equal(lt_sad_map(&img, t, 15, 16, 0, 0, 17, 9, map, 17),
                     LT_ERROR_STRIDE);
    assert_int_equal(lt_sad_map(&img, t, 16, 0, 0, 0, 17, 9, map, 17),
                     LT_ERROR_SIZE);
    /* Patches that would leave the frame, on each side. */
    assert_int_equal(lt_sad_map(&img, t, 16, 16, -1, 0, 17, 9, map, 17),
                     LT_ERROR_RANGE);
    assert_true(contains(lt_last_error(), "leave the 32x24 frame"));
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, -1, 17, 9, map, 17),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 1, 0, 17, 9, map, 17),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 0, 1, 17, 9, map, 17),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 16, 8, 1, 1, map, 1),
                     LT_OK);
    assert_int_equal(lt_sad_map(&img, t, 16, 16, 17, 8, 1, 1, map, 1),
                     LT_ERROR_RANGE);
}

static void
test_simd_select(void **state)
{
    static const lt_simd order[] = { LT_SIMD_AVX512, LT_SIMD_AVX2,
                                     LT_SIMD_SSE2, LT_SIMD_NEON };
    lt_simd fastest = LT_SIMD_C;
    int refused = 0;

    (void)state;
    assert_string_equal(lt_simd_name(LT_SIMD_AUTO), "auto");
    assert_string_equal(lt_simd_name(LT_SIMD_C), "c");
    assert_string_equal(lt_simd_name(LT_SIMD_SSE2), "sse2");
    assert_string_equal(lt_simd_name(LT_SIMD_AVX2), "avx2");
    assert_string_equal(lt_simd_name(LT_SIMD_AVX512), "avx512");
    assert_string_equal(lt_simd_name(LT_SIMD_NEON), "neon");
    assert_null(lt_simd_name(LT_SIMD_COUNT));
    assert_null(lt_simd_name((lt_simd)-1));

    assert_int_equal(lt_simd_available(LT_SIMD_C), 1);
    assert_int_equal(lt_simd_available(LT_SIMD_AUTO), 0);
    assert_int_equal(lt_simd_available(LT_SIMD_COUNT), 0);
    /* No CPU has both x86 and Arm kernels. */
    assert_false(lt_simd_available(LT_SIMD_SSE2) &&
                 lt_simd_available(LT_SIMD_NEON));
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        if (lt_simd_available(order[i])) {
            fastest = order[i];
            break;
        }
    }

    assert_int_equal(lt_simd_select(LT_SIMD_COUNT), LT_ERROR_RANGE);
    assert_int_equal(lt_simd_select((lt_simd)-1), LT_ERROR_RANGE);
    for (size_t i = 0; i < NSETS; i++) {
        lt_simd s = all_sets[i];

        assert_int_equal(lt_simd_select(LT_SIMD_C), LT_OK);
        if (lt_simd_available(s)) {
            assert_int_equal(lt_simd_select(s), LT_OK);
            assert_int_equal(lt_simd_active(), s);
        } else {
            /* Refused, with a message naming the set; nothing changes. */
            assert_int_equal(lt_simd_select(s), LT_ERROR_NOT_SUPPORTED);
            assert_true(contains(lt_last_error(), lt_simd_name(s)));
            assert_int_equal(lt_simd_active(), LT_SIMD_C);
            refused++;
        }
    }
    /* Every build lacks at least the other architecture's set. */
    assert_true(refused >= 1);
    assert_int_equal(lt_simd_select(LT_SIMD_AUTO), LT_OK);
    assert_int_equal(lt_simd_active(), fastest);
}

/* A random frame, and a template that is a different random patch planted
 * in the frame at the given offsets from the centre (cx, cy). */
typedef struct {
    int w, h, n;
    uint8_t *frame;
    uint8_t tmpl[16 * 16];
} scene;

static void
scene_init(scene *s, int w, int h, int n, uint64_t seed)
{
    lt_rng rng;

    lt_rng_seed(&rng, seed);
    s->w = w;
    s->h = h;
    s->n = n;
    s->frame = malloc((size_t)w * h);
    assert_non_null(s->frame);
    lt_rng_fill(&rng, s->frame, (size_t)w * h);
    lt_rng_fill(&rng, s->tmpl, sizeof s->tmpl);
}

static void
scene_plant(scene *s, int cx, int cy, int dx, int dy, int noise)
{
    int x0 = cx - s->n / 2 + dx, y0 = cy - s->n / 2 + dy;

    for (int y = 0; y < s->n; y++)
        for (int x = 0; x < s->n; x++)
            s->frame[(y0 + y) * s->w + x0 + x] =
                (uint8_t)(s->tmpl[y * s->n + x] ^ (x == 0 && y == 0 ? noise
                                                                   : 0));
}

/* Searches the scene around (cx, cy) with every kernel set; they must all
 * agree with the plain search and with the expected offset and SAD. */
static void
scene_expect(const scene *s, int cx, int cy, int search, int dx, int dy,
             uint32_t sad)
{
    lt_image img;
    lt_match ref = ref_search(s->frame, s->w, s->w, s->h, s->tmpl, s->n,
                              s->n, cx, cy, search);

    lt_image_init(&img, s->frame, s->w, s->w, s->h, LT_FORMAT_GRAY8);
    assert_int_equal(ref.dx, dx);
    assert_int_equal(ref.dy, dy);
    assert_int_equal(ref.sad, sad);
    for (size_t i = 0; i < NSETS; i++) {
        lt_match m;

        if (!lt_simd_available(all_sets[i]))
            continue;
        assert_int_equal(lt_simd_select(all_sets[i]), LT_OK);
        assert_int_equal(lt_sad_search(&img, s->tmpl, s->n, s->n, cx, cy,
                                       search, &m), LT_OK);
        assert_match_equal(&m, &ref);
    }
    assert_int_equal(lt_simd_select(LT_SIMD_AUTO), LT_OK);
}

static void
test_planted(void **state)
{
    scene s;
    lt_image img;
    lt_match m;

    (void)state;
    /* A unique patch found at its exact offset, with SAD 0. */
    scene_init(&s, 120, 90, 16, 1);
    scene_plant(&s, 60, 45, 13, -7, 0);
    scene_expect(&s, 60, 45, 32, 13, -7, 0);
    lt_image_init(&img, s.frame, 120, 120, 90, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search(&img, s.tmpl, 16, 16, 60, 45, 32, &m),
                     LT_OK);
    assert_int_equal(m.x, 73);
    assert_int_equal(m.y, 38);
    assert_int_equal(m.candidates, 33 * 33);
    /* Search 0 compares the centre alone; an odd search size rounds down. */
    assert_int_equal(lt_sad_search(&img, s.tmpl, 16, 16, 73, 38, 0, &m),
                     LT_OK);
    assert_int_equal(m.candidates, 1);
    assert_int_equal(m.sad, 0);
    assert_int_equal(lt_sad_search(&img, s.tmpl, 16, 16, 60, 45, 27, &m),
                     LT_OK);
    assert_int_equal(m.candidates, 27 * 27);
    assert_int_equal(m.dx, 13);
    /* Out of reach: the planted patch is not found. */
    assert_int_equal(lt_sad_search(&img, s.tmpl, 16, 16, 60, 45, 25, &m),
                     LT_OK);
    assert_true(m.sad > 0);
    free(s.frame);

    /* A perfect match beats a closer imperfect one. */
    scene_init(&s, 100, 100, 8, 2);
    scene_plant(&s, 50, 50, 0, 1, 1);
    scene_plant(&s, 50, 50, 12, 12, 0);
    scene_expect(&s, 50, 50, 30, 12, 12, 0);
    free(s.frame);
    /* An odd template size: the centre is at n / 2 from the corner. */
    scene_init(&s, 61, 47, 7, 3);
    scene_plant(&s, 30, 20, -9, 4, 0);
    scene_expect(&s, 30, 20, 20, -9, 4, 0);
    free(s.frame);
}

static void
test_tie_rule(void **state)
{
    scene s;

    (void)state;
    /* Equal SAD and distance: the smaller dy wins... */
    scene_init(&s, 100, 100, 6, 4);
    scene_plant(&s, 50, 50, 7, 0, 0);
    scene_plant(&s, 50, 50, 0, -7, 0);
    scene_plant(&s, 50, 50, -7, 0, 0);
    scene_plant(&s, 50, 50, 0, 7, 0);
    scene_expect(&s, 50, 50, 20, 0, -7, 0);
    free(s.frame);
    /* ... then the smaller dx. */
    scene_init(&s, 100, 100, 6, 4);
    scene_plant(&s, 50, 50, 7, 0, 0);
    scene_plant(&s, 50, 50, -7, 0, 0);
    scene_plant(&s, 50, 50, 0, 7, 0);
    scene_expect(&s, 50, 50, 20, -7, 0, 0);
    free(s.frame);
    /* Distance comes before dy and dx. */
    scene_init(&s, 100, 100, 6, 5);
    scene_plant(&s, 50, 50, -6, -6, 0);
    scene_plant(&s, 50, 50, 8, 0, 0);
    scene_expect(&s, 50, 50, 20, 8, 0, 0);
    free(s.frame);
    /* Equal distance, different SAD: the SAD decides. */
    scene_init(&s, 100, 100, 6, 6);
    scene_plant(&s, 50, 50, 0, -7, 3);
    scene_plant(&s, 50, 50, 7, 0, 0);
    scene_expect(&s, 50, 50, 20, 7, 0, 0);
    free(s.frame);

    /* A flat frame and template: every SAD is equal, the centre wins; clipped
     * at a corner, the candidate closest to the centre. */
    scene_init(&s, 40, 30, 16, 7);
    memset(s.frame, 9, 40 * 30);
    memset(s.tmpl, 9, sizeof s.tmpl);
    scene_expect(&s, 20, 15, 10, 0, 0, 0);
    scene_expect(&s, 2, 3, 20, 6, 5, 0);
    scene_expect(&s, 39, 29, 64, -7, -7, 0);
    memset(s.tmpl, 200, sizeof s.tmpl);
    scene_expect(&s, 20, 15, 10, 0, 0, 16 * 16 * 191);
    free(s.frame);
}

/* Windows of many candidate blocks (wider than a block's 256 columns,
 * taller than its rows) over frames of two grey levels, where thousands of
 * candidates share the smallest SAD: the winner, found block by block,
 * must be the plain search's under every kernel set, whatever block it
 * lies in; and the predictive search's 17 x 17 window (search 16). */
static void
test_block_ties(void **state)
{
    static const struct {
        int tw, th, sw, sh, cx, cy;
    } cases[] = {
        { 8, 8, 600, 200, 300, 60 },   /* 2 x several blocks, clipped */
        { 4, 6, 520, 30, 290, 40 },    /* 3 column blocks */
        { 16, 16, 16, 16, 200, 50 },   /* the small window */
        { 12, 5, 300, 118, 150, 59 },
    };
    enum { W = 600, H = 120 };
    uint8_t *f = malloc((size_t)W * H), t[16 * 16];
    lt_rng rng;
    lt_image img;

    (void)state;
    assert_non_null(f);
    lt_rng_seed(&rng, 4242);
    lt_image_init(&img, f, W, W, H, LT_FORMAT_GRAY8);
    for (int fill = 0; fill < 3; fill++) {
        for (size_t i = 0; i < (size_t)W * H; i++)
            f[i] = (uint8_t)(fill == 0 ? 100
                             : 100 + lt_rng_range(&rng, 0, fill));
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            int tw = cases[c].tw, th = cases[c].th;
            lt_match ref;

            for (int i = 0; i < tw * th; i++)
                t[i] = (uint8_t)(100 + lt_rng_range(&rng, 0, fill ? 1 : 0));
            ref = ref_search_rect(f, W, W, H, t, tw, tw, th, cases[c].cx,
                                  cases[c].cy, cases[c].sw, cases[c].sh);
            for (size_t k = 0; k < NSETS; k++) {
                lt_match m;

                if (!lt_simd_available(all_sets[k]))
                    continue;
                lt_simd_select(all_sets[k]);
                assert_int_equal(lt_sad_search_rect(&img, t, tw, tw, th,
                                                    cases[c].cx, cases[c].cy,
                                                    cases[c].sw, cases[c].sh,
                                                    &m),
                                 LT_OK);
                assert_match_equal(&m, &ref);
            }
        }
    }
    lt_simd_select(LT_SIMD_AUTO);
    free(f);
}

/* Templates of the given shapes against windows at and past every border
 * of frames whose first byte follows and whose last byte precedes an
 * inaccessible page: every kernel set must read only the frame and agree
 * with the plain search.  Square shapes go through lt_sad_search with
 * square windows from searches[0..3]; if rect, every shape goes through
 * lt_sad_search_rect with window sides drawn apart from searches[0..4]. */
typedef struct {
    int tw, th;
} shape;

static void
clipping(const shape *shapes, size_t nshapes, bool rect, uint64_t seed)
{
    static const struct {
        int w, h;
    } sizes[] = { { 64, 64 }, { 67, 41 }, { 200, 23 } };
    static const int searches[] = { 0, 9, 40, 300, 3 };
    lt_rng rng;

    lt_rng_seed(&rng, seed);
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        int w = sizes[si].w, h = sizes[si].h;
        uint8_t *f = lt_page_end_alloc((size_t)w * h);
        lt_image img;

        lt_rng_fill(&rng, f, (size_t)w * h);
        lt_image_init(&img, f, w, w, h, LT_FORMAT_GRAY8);
        for (size_t ni = 0; ni < nshapes; ni++) {
            int tw = shapes[ni].tw, th = shapes[ni].th;
            uint8_t *t;
            const int xs[] = { -30, 0, tw / 2, w / 2, w - 1 - tw / 2, w - 1,
                               w + 30 };
            const int ys[] = { -30, 0, th / 2, h / 2, h - 1 - th / 2, h - 1,
                               h + 30 };

            if (th > h || tw > w)
                continue;
            t = lt_page_end_alloc((size_t)tw * th);
            lt_rng_fill(&rng, t, (size_t)tw * th);
            for (size_t xi = 0; xi < 7; xi++) {
                for (size_t yi = 0; yi < 7; yi++) {
                    int sw = rect ? searches[(xi + yi + ni) % 5]
                                  : searches[(xi + yi + ni) % 4];
                    int sh = rect ? searches[(xi + 2 * yi + 3 * ni) % 5] : sw;
                    lt_match ref = ref_search_rect(f, w, w, h, t, tw, tw, th,
                                                   xs[xi], ys[yi], sw, sh);

                    for (size_t k = 0; k < NSETS; k++) {
                        lt_match m;
                        int ret;

                        if (!lt_simd_available(all_sets[k]))
                            continue;
                        lt_simd_select(all_sets[k]);
                        ret = rect ? lt_sad_search_rect(&img, t, tw, tw, th,
                                                        xs[xi], ys[yi], sw,
                                                        sh, &m)
                                   : lt_sad_search(&img, t, tw, tw, xs[xi],
                                                   ys[yi], sw, &m);
                        if (ref.candidates == 0) {
                            assert_int_equal(ret, LT_ERROR_RANGE);
                            continue;
                        }
                        assert_int_equal(ret, LT_OK);
                        assert_match_equal(&m, &ref);
                    }
                }
            }
            lt_page_end_free(t, (size_t)tw * th);
        }
        lt_page_end_free(f, (size_t)w * h);
    }
    lt_simd_select(LT_SIMD_AUTO);
}

static void
test_clipping(void **state)
{
    static const shape squares[] = { { 1, 1 }, { 5, 5 }, { 16, 16 },
                                     { 17, 17 }, { 32, 32 } };

    (void)state;
    clipping(squares, sizeof squares / sizeof squares[0], false, 8);
}

/* A frame with padded rows (stride > width): the padding is never part of a
 * patch, whatever it holds. */
static void
test_padded_stride(void **state)
{
    enum { W = 50, H = 40, STRIDE = 77, N = 9 };
    uint8_t *f = malloc((size_t)STRIDE * H), t[N * N];
    lt_image img;
    lt_rng rng;
    lt_match a, b;

    (void)state;
    assert_non_null(f);
    lt_rng_seed(&rng, 9);
    lt_rng_fill(&rng, f, (size_t)STRIDE * H);
    lt_rng_fill(&rng, t, sizeof t);
    lt_image_init(&img, f, STRIDE, W, H, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search(&img, t, N, N, W - 3, H / 2, 30, &a),
                     LT_OK);
    for (int y = 0; y < H; y++)
        memset(f + y * STRIDE + W, y & 1 ? 0 : 255, STRIDE - W);
    assert_int_equal(lt_sad_search(&img, t, N, N, W - 3, H / 2, 30, &b),
                     LT_OK);
    assert_match_equal(&a, &b);
    b = ref_search(f, STRIDE, W, H, t, N, N, W - 3, H / 2, 30);
    assert_match_equal(&a, &b);
    free(f);
}

static void
test_rect_args(void **state)
{
    uint8_t px[40 * 24] = { 0 }, t[24 * 20] = { 0 };
    uint32_t map[9 * 5];
    lt_image img;
    lt_match m;

    (void)state;
    lt_image_init(&img, px, 40, 40, 24, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 12, 8, 4,
                                        &m), LT_OK);
    assert_int_equal(m.candidates, 9 * 5);
    assert_int_equal(lt_sad_search_rect(NULL, t, 24, 24, 8, 20, 12, 8, 4,
                                        &m), LT_ERROR_NULL);
    assert_true(contains(lt_last_error(), "lt_sad_search_rect: frame"));
    assert_int_equal(lt_sad_search_rect(&img, NULL, 24, 24, 8, 20, 12, 8, 4,
                                        &m), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_search_rect: tmpl is NULL");
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 12, 8, 4,
                                        NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_search_rect: out is NULL");
    /* Each side in 1..255. */
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 0, 8, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "template 0x8 is outside 1..255"));
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 0, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "template 24x0"));
    assert_int_equal(lt_sad_search_rect(&img, t, 300, 256, 8, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 256, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    /* The stride is checked against the width. */
    assert_int_equal(lt_sad_search_rect(&img, t, 23, 24, 8, 20, 12, 8, 4,
                                        &m), LT_ERROR_STRIDE);
    assert_true(contains(lt_last_error(), "template stride 23"));
    assert_int_equal(lt_sad_search_rect(&img, t, 8, 8, 24, 20, 12, 8, 4,
                                        &m), LT_OK);
    /* Wider or higher than the frame. */
    assert_int_equal(lt_sad_search_rect(&img, t, 41, 41, 4, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "template 41x4 is larger than the "
                                          "frame 40x24"));
    assert_int_equal(lt_sad_search_rect(&img, t, 4, 4, 25, 20, 12, 8, 4,
                                        &m), LT_ERROR_SIZE);
    /* Window sides in 0..131072, each. */
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 12, -1, 4,
                                        &m), LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "search window -1x4"));
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 12, 8,
                                        2 * 65536 + 1, &m), LT_ERROR_SIZE);
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 12,
                                        2 * 65536, 2 * 65536, &m), LT_OK);
    assert_int_equal(m.candidates, (40 - 24 + 1) * (24 - 8 + 1));
    /* No candidate left after clipping: the message gives both radii. */
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 80, 12, 8, 4,
                                        &m), LT_ERROR_RANGE);
    assert_true(contains(lt_last_error(), "no 24x8 patch within (4,2) of "
                                          "(80,12)"));
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 1, 8, 4,
                                        &m), LT_ERROR_RANGE);
    assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 20, 2, 8, 4,
                                        &m), LT_OK);
    assert_int_equal(m.candidates, 9);

    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 16, 16, 1, 1, map,
                                     1), LT_OK);
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 17, 16, 1, 1, map,
                                     1), LT_ERROR_RANGE);
    assert_true(contains(lt_last_error(), "lt_sad_map_rect: patches"));
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 16, 17, 1, 1, map,
                                     1), LT_ERROR_RANGE);
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 8, 12, 9, 5, map,
                                     9), LT_OK);
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 8, 12, 9, 5, map,
                                     8), LT_ERROR_STRIDE);
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 8, 8, 12, 9, 5, NULL,
                                     9), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_sad_map_rect: map is NULL");
    assert_int_equal(lt_sad_map_rect(&img, t, 24, 24, 0, 8, 12, 9, 5, map,
                                     9), LT_ERROR_SIZE);
}

static void
test_template_size(void **state)
{
    static const struct {
        int bw, bh, fw, fh, tw, th;
    } cases[] = {
        { 24, 12, 640, 480, 24, 12 },  /* already valid */
        { 21, 13, 640, 480, 20, 13 },  /* 5.25 quads: down */
        { 22, 13, 640, 480, 24, 13 },  /* 5.5: halves up */
        { 23, 9, 640, 480, 24, 9 },
        { 26, 40, 640, 480, 28, 40 },
        { 1, 1, 640, 480, 4, 4 },      /* at least 4 a side */
        { 5, 3, 640, 480, 4, 4 },
        { 300, 200, 1920, 1080, 128, 128 }, /* at most 128 */
        { 127, 129, 1920, 1080, 128, 128 },
        { 2147483647, 2147483647, 640, 480, 128, 128 },
        { 100, 100, 50, 30, 48, 30 },  /* capped by the frame */
        { 49, 100, 51, 30, 48, 30 },
        { 10, 10, 3, 2, 3, 2 },        /* a frame below 4 a side */
        { 1, 1, 6, 5, 4, 4 },
    };
    int tw, th;

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tw = th = -1;
        assert_int_equal(lt_sad_template_size(cases[i].bw, cases[i].bh,
                                              cases[i].fw, cases[i].fh, &tw,
                                              &th), LT_OK);
        if (tw != cases[i].tw || th != cases[i].th)
            fail_msg("box %dx%d in %dx%d: %dx%d, not %dx%d", cases[i].bw,
                     cases[i].bh, cases[i].fw, cases[i].fh, tw, th,
                     cases[i].tw, cases[i].th);
    }
    /* Every box of a realistic frame gives a template the search takes. */
    for (int bw = 1; bw <= 200; bw += 3) {
        for (int bh = 1; bh <= 200; bh += 7) {
            assert_int_equal(lt_sad_template_size(bw, bh, 160, 90, &tw, &th),
                             LT_OK);
            assert_int_equal(tw % 4, 0);
            assert_true(tw >= 4 && tw <= 128 && th >= 4 && th <= 90);
            /* The nearest multiple of 4, the height as it is, clamped. */
            if ((bw >= 4 && tw - bw > 2) || (bw <= 128 && bw - tw > 1) ||
                th != (bh < 4 ? 4 : bh > 90 ? 90 : bh))
                fail_msg("box %dx%d: template %dx%d", bw, bh, tw, th);
        }
    }
    assert_int_equal(lt_sad_template_size(0, 10, 640, 480, &tw, &th),
                     LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "box 0x10"));
    assert_int_equal(lt_sad_template_size(10, -1, 640, 480, &tw, &th),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_sad_template_size(10, 10, 0, 480, &tw, &th),
                     LT_ERROR_SIZE);
    assert_true(contains(lt_last_error(), "frame 0x480"));
    assert_int_equal(lt_sad_template_size(10, 10, 640, 480, NULL, &th),
                     LT_ERROR_NULL);
    assert_int_equal(lt_sad_template_size(10, 10, 640, 480, &tw, NULL),
                     LT_ERROR_NULL);
}

/* The square search and map are the rectangular ones with equal sides. */
static void
test_rect_square(void **state)
{
    enum { W = 90, H = 70 };
    uint8_t f[W * H], t[20 * 20];
    uint32_t a[30 * 6], b[30 * 6];
    lt_image img;
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 10);
    lt_rng_fill(&rng, f, sizeof f);
    lt_rng_fill(&rng, t, sizeof t);
    lt_image_init(&img, f, W, W, H, LT_FORMAT_GRAY8);
    for (int i = 0; i < 60; i++) {
        int n = lt_rng_range(&rng, 1, 20);
        int cx = lt_rng_range(&rng, -5, W + 5);
        int cy = lt_rng_range(&rng, -5, H + 5);
        int search = lt_rng_range(&rng, 0, 50);
        lt_match ms, mr;
        int rs = lt_sad_search(&img, t, 20, n, cx, cy, search, &ms);
        int rr = lt_sad_search_rect(&img, t, 20, n, n, cx, cy, search, search,
                                    &mr);

        assert_int_equal(rs, rr);
        if (rs == LT_OK)
            assert_match_equal(&ms, &mr);
        assert_int_equal(lt_sad_map(&img, t, 20, n, 3, 2, 30, 6, a, 30),
                         LT_OK);
        assert_int_equal(lt_sad_map_rect(&img, t, 20, n, n, 3, 2, 30, 6, b,
                                         30), LT_OK);
        assert_memory_equal(a, b, sizeof a);
    }
}

/* A planted vehicle-shaped patch is found at its offset, the window's
 * sides reach independently, and the centre is at (tw / 2, th / 2) from
 * the corner, with odd sides too. */
static void
test_rect_planted(void **state)
{
    static const struct {
        int tw, th, dx, dy;
    } shapes[] = { { 40, 20, 9, -5 }, { 23, 11, -13, 3 }, { 12, 24, 4, 9 },
                   { 1, 7, -2, -2 }, { 64, 32, 15, 0 } };
    enum { W = 200, H = 120, CX = 100, CY = 60 };
    uint8_t *f = malloc((size_t)W * H), t[64 * 32];
    lt_image img;
    lt_rng rng;

    (void)state;
    assert_non_null(f);
    lt_rng_seed(&rng, 11);
    lt_image_init(&img, f, W, W, H, LT_FORMAT_GRAY8);
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
        int tw = shapes[i].tw, th = shapes[i].th;
        int dx = shapes[i].dx, dy = shapes[i].dy;
        int x0 = CX - tw / 2 + dx, y0 = CY - th / 2 + dy;
        int sw = 2 * abs(dx), sh = 2 * abs(dy);
        lt_match m, ref;

        lt_rng_fill(&rng, f, (size_t)W * H);
        lt_rng_fill(&rng, t, sizeof t);
        for (int y = 0; y < th; y++)
            memcpy(f + (y0 + y) * W + x0, t + y * tw, (size_t)tw);
        for (size_t k = 0; k < NSETS; k++) {
            if (!lt_simd_available(all_sets[k]))
                continue;
            lt_simd_select(all_sets[k]);
            /* Just in reach on both axes. */
            assert_int_equal(lt_sad_search_rect(&img, t, tw, tw, th, CX, CY,
                                                sw, sh, &m), LT_OK);
            assert_int_equal(m.sad, 0);
            assert_int_equal(m.dx, dx);
            assert_int_equal(m.dy, dy);
            assert_int_equal(m.x, CX + dx);
            assert_int_equal(m.y, CY + dy);
            assert_int_equal(m.candidates, (sw + 1) * (sh + 1));
            /* One short on an axis that moved: not found. */
            if (dy != 0) {
                assert_int_equal(lt_sad_search_rect(&img, t, tw, tw, th, CX,
                                                    CY, sw, sh - 2, &m),
                                 LT_OK);
                assert_true(m.sad > 0);
                assert_int_equal(m.candidates, (sw + 1) * (sh - 1));
            }
            if (dx != 0) {
                assert_int_equal(lt_sad_search_rect(&img, t, tw, tw, th, CX,
                                                    CY, sw - 2, sh, &m),
                                 LT_OK);
                assert_true(m.sad > 0);
                ref = ref_search_rect(f, W, W, H, t, tw, tw, th, CX, CY,
                                      sw - 2, sh);
                assert_match_equal(&m, &ref);
            }
        }
    }
    lt_simd_select(LT_SIMD_AUTO);
    free(f);
}

/* Flat frame and template: every SAD ties, and the candidate nearest the
 * centre wins, clipped at a corner: with a 24 x 8 template at (2, 3), the
 * first whole patch is the one with centre (12, 4). */
static void
test_rect_tie_rule(void **state)
{
    uint8_t f[60 * 40], t[24 * 8];
    lt_image img;
    lt_match m;

    (void)state;
    memset(f, 7, sizeof f);
    memset(t, 7, sizeof t);
    lt_image_init(&img, f, 60, 60, 40, LT_FORMAT_GRAY8);
    for (size_t k = 0; k < NSETS; k++) {
        if (!lt_simd_available(all_sets[k]))
            continue;
        lt_simd_select(all_sets[k]);
        assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 2, 3, 40, 40,
                                            &m), LT_OK);
        assert_int_equal(m.dx, 10);
        assert_int_equal(m.dy, 1);
        assert_int_equal(m.sad, 0);
        /* The far corner: centre (59, 39) clips to (48, 36). */
        assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 59, 39, 40,
                                            40, &m), LT_OK);
        assert_int_equal(m.dx, 48 - 59);
        assert_int_equal(m.dy, 36 - 39);
        /* Unclipped, the centre itself. */
        assert_int_equal(lt_sad_search_rect(&img, t, 24, 24, 8, 30, 20, 10,
                                            6, &m), LT_OK);
        assert_int_equal(m.dx, 0);
        assert_int_equal(m.dy, 0);
        assert_int_equal(m.candidates, 11 * 7);
    }
    lt_simd_select(LT_SIMD_AUTO);
}

/* Rectangular windows and templates wider than high and higher than
 * wide, at and past every border. */
static void
test_rect_clipping(void **state)
{
    static const shape rects[] = { { 1, 5 }, { 5, 1 }, { 24, 12 },
                                   { 12, 20 }, { 17, 9 }, { 40, 20 },
                                   { 33, 3 } };

    (void)state;
    clipping(rects, sizeof rects / sizeof rects[0], true, 12);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_sizes),
        cmocka_unit_test(test_search_args),
        cmocka_unit_test(test_map_args),
        cmocka_unit_test(test_simd_select),
        cmocka_unit_test(test_planted),
        cmocka_unit_test(test_tie_rule),
        cmocka_unit_test(test_block_ties),
        cmocka_unit_test(test_clipping),
        cmocka_unit_test(test_padded_stride),
        cmocka_unit_test(test_rect_args),
        cmocka_unit_test(test_template_size),
        cmocka_unit_test(test_rect_square),
        cmocka_unit_test(test_rect_planted),
        cmocka_unit_test(test_rect_tie_rule),
        cmocka_unit_test(test_rect_clipping),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
