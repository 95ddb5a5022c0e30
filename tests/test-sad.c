/* Tests of the SAD search driver: argument checks, the default sizes, the
 * choice of kernel set, exact results on constructed frames (a planted
 * patch, the tie rule), and clipping at every border of frames that end at
 * a page boundary, with every kernel set. */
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
 * its SAD by two loops, the tie rule by comparisons. */
static lt_match
ref_search(const uint8_t *f, int stride, int w, int h, const uint8_t *t,
           int ts, int n, int cx, int cy, int search)
{
    int r = search / 2, half = n / 2;
    lt_match best = { 0, 0, 0, 0, UINT32_MAX, 0 };
    long bd2 = -1;

    for (int dy = -r; dy <= r; dy++) {
        for (int dx = -r; dx <= r; dx++) {
            long x0 = (long)cx - half + dx, y0 = (long)cy - half + dy;
            long d2 = (long)dx * dx + (long)dy * dy;
            uint32_t sad = 0;

            if (x0 < 0 || y0 < 0 || x0 + n > w || y0 + n > h)
                continue;
            for (int y = 0; y < n; y++)
                for (int x = 0; x < n; x++)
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

/* Windows at and past every border of frames whose first byte follows and
 * whose last byte precedes an inaccessible page: every kernel set must read
 * only the frame and agree with the plain search. */
static void
test_clipping(void **state)
{
    static const struct {
        int w, h;
    } sizes[] = { { 64, 64 }, { 67, 41 }, { 200, 23 } };
    static const int ns[] = { 1, 5, 16, 17, 32 };
    static const int searches[] = { 0, 9, 40, 300 };
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 8);
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        int w = sizes[si].w, h = sizes[si].h;
        uint8_t *f = lt_page_end_alloc((size_t)w * h);
        lt_image img;

        lt_rng_fill(&rng, f, (size_t)w * h);
        lt_image_init(&img, f, w, w, h, LT_FORMAT_GRAY8);
        for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++) {
            int n = ns[ni];
            uint8_t *t;
            const int xs[] = { -30, 0, n / 2, w / 2, w - 1 - n / 2, w - 1,
                               w + 30 };
            const int ys[] = { -30, 0, n / 2, h / 2, h - 1 - n / 2, h - 1,
                               h + 30 };

            if (n > h)
                continue;
            t = lt_page_end_alloc((size_t)n * n);
            lt_rng_fill(&rng, t, (size_t)n * n);
            for (size_t xi = 0; xi < 7; xi++) {
                for (size_t yi = 0; yi < 7; yi++) {
                    int search = searches[(xi + yi + ni) % 4];
                    lt_match ref = ref_search(f, w, w, h, t, n, n, xs[xi],
                                              ys[yi], search);

                    for (size_t k = 0; k < NSETS; k++) {
                        lt_match m;
                        int ret;

                        if (!lt_simd_available(all_sets[k]))
                            continue;
                        lt_simd_select(all_sets[k]);
                        ret = lt_sad_search(&img, t, n, n, xs[xi], ys[yi],
                                            search, &m);
                        if (ref.candidates == 0) {
                            assert_int_equal(ret, LT_ERROR_RANGE);
                            continue;
                        }
                        assert_int_equal(ret, LT_OK);
                        assert_match_equal(&m, &ref);
                    }
                }
            }
            lt_page_end_free(t, (size_t)n * n);
        }
        lt_page_end_free(f, (size_t)w * h);
    }
    lt_simd_select(LT_SIMD_AUTO);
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
        cmocka_unit_test(test_clipping),
        cmocka_unit_test(test_padded_stride),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
