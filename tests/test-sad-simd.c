/* Every SIMD SAD map kernel this build and CPU have, against the C
 * reference kernel, on the same seeded inputs: every square template size
 * 1..64 and 96, 128, 255, rectangular templates of every width 1..64 with
 * random heights (and the large and vehicle-shaped ones), odd widths,
 * padded strides, source and template buffers that end (or start) at an
 * inaccessible page, saturated inputs that would overflow 16-bit partial
 * sums, maps 15 to 33 columns wide of every height up to 19, windows at
 * every border of a frame, and whole searches, square and rectangular,
 * that must agree between every set. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "kernels.h"
#include "lt-test.h"

static const lt_simd simd_sets[] = LT_TEST_SIMD_SETS;
#define NSETS (sizeof simd_sets / sizeof simd_sets[0])

/* Ways to fill a case's pixels. */
enum fill {
    FILL_RANDOM,
    FILL_LOW_CONTRAST, /* values 100..103: many equal SADs */
    FILL_SRC_MAX,      /* source 255, template 0: the largest SADs */
    FILL_TMPL_MAX,     /* source 0, template 255 */
    FILL_CHECKER,      /* 0/255 checkerboards of opposite phase */
};

typedef struct {
    int n, cols, rows;  /* n: the template's width */
    int ss, ts, ms;     /* strides: source, template, map */
    enum fill fill;
    bool at_start;      /* source starts right after an inaccessible page
                         * (else it ends right before one) */
    int th;             /* the template's height; 0: n (square) */
} sad_case;

static size_t
round_page(size_t n)
{
    size_t pg = (size_t)sysconf(_SC_PAGESIZE);

    return (n + pg - 1) / pg * pg;
}

static void
fill(uint8_t *p, size_t len, int stride, enum fill how, bool is_src,
     lt_rng *rng)
{
    for (size_t i = 0; i < len; i++) {
        int x = (int)(i % (size_t)stride), y = (int)(i / (size_t)stride);

        switch (how) {
        case FILL_RANDOM: p[i] = (uint8_t)lt_rng_u32(rng); break;
        case FILL_LOW_CONTRAST:
            p[i] = (uint8_t)(100 + lt_rng_range(rng, 0, 3));
            break;
        case FILL_SRC_MAX: p[i] = is_src ? 255 : 0; break;
        case FILL_TMPL_MAX: p[i] = is_src ? 0 : 255; break;
        case FILL_CHECKER:
            p[i] = (uint8_t)(((x + y) & 1) ^ is_src ? 255 : 0);
            break;
        }
    }
}

/* Runs one case through kernel k and through the C reference; the maps
 * must be equal and the map's padding untouched.  Returns the number of
 * map entries compared. */
static long
run_case(lt_sad_map_fn k, const sad_case *c, lt_rng *rng)
{
    int tw = c->n, th = c->th ? c->th : c->n;
    /* Exactly the bytes the contract lets a kernel read. */
    size_t src_len = (size_t)(c->rows - 1 + th - 1) * c->ss + c->cols - 1 +
                     tw;
    size_t tmpl_len = (size_t)(th - 1) * c->ts + tw;
    size_t alloc = c->at_start ? round_page(src_len) : src_len;
    size_t map_len = (size_t)(c->rows - 1) * c->ms + c->cols;
    uint8_t *buf = lt_page_end_alloc(alloc);
    uint8_t *src = c->at_start ? buf : buf + alloc - src_len;
    uint8_t *tmpl = lt_page_end_alloc(tmpl_len);
    uint32_t *ref = malloc(map_len * sizeof *ref);
    uint32_t *got = malloc(map_len * sizeof *got);
    uint32_t fixed = 0;

    assert_non_null(ref);
    assert_non_null(got);
    fill(src, src_len, c->ss, c->fill, true, rng);
    fill(tmpl, tmpl_len, c->ts, c->fill, false, rng);
    if (c->fill == FILL_SRC_MAX || c->fill == FILL_TMPL_MAX)
        fixed = (uint32_t)(tw * th * 255);
    memset(got, 0xa5, map_len * sizeof *got);
    if (!fixed)
        lt_sad_map_c(src, c->ss, tmpl, c->ts, tw, th, c->cols, c->rows, ref,
                     c->ms);
    k(src, c->ss, tmpl, c->ts, tw, th, c->cols, c->rows, got, c->ms);
    for (int j = 0; j < c->rows; j++) {
        for (int i = 0; i < c->ms && (size_t)(j * c->ms + i) < map_len; i++) {
            uint32_t v = got[j * c->ms + i];

            if (i >= c->cols) {
                /* The map's padding is not written. */
                if (v != 0xa5a5a5a5u)
                    fail_msg("%dx%d, %dx%d: padding at (%d,%d) written", tw,
                             th, c->cols, c->rows, i, j);
                continue;
            }
            if (v != (fixed ? fixed : ref[j * c->ms + i]))
                fail_msg("%dx%d, %d cols x %d rows, strides %d/%d/%d, fill "
                         "%d: (%d,%d) is %u, not %u", tw, th, c->cols,
                         c->rows, c->ss, c->ts, c->ms, (int)c->fill, i, j, v,
                         fixed ? fixed : ref[j * c->ms + i]);
        }
    }
    free(ref);
    free(got);
    lt_page_end_free(tmpl, tmpl_len);
    lt_page_end_free(buf, alloc);
    return (long)c->cols * c->rows;
}

/* Column counts that hit every kernel's blocks and groups and their edges. */
static const int some_cols[] = { 1, 2, 3, 7, 8, 9, 15, 16, 17, 31, 32, 33,
                                 34, 37, 40, 47, 63, 64, 65, 66, 71, 72, 73,
                                 96, 100, 127, 128, 129, 193 };
#define NCOLS (sizeof some_cols / sizeof some_cols[0])

/* The SAD kernel of a set, NULL if this build lacks the set. */
static lt_sad_map_fn
sad_kernel(lt_simd simd)
{
    const lt_kernels *k = lt_kernels_of(simd);

    return k ? k->sad_map : NULL;
}

static int
sets_available(void)
{
    int count = 0;

    for (size_t s = 0; s < NSETS; s++)
        count += lt_simd_available(simd_sets[s]);
    return count;
}

/* Every template width 1..64 and the large ones of big[], each over
 * cases of random geometry: square (th = tw) or, if rect, with random
 * heights 1..80 and one in four 81..255.  Returns the candidates
 * compared with kernel k. */
static long
every_size(lt_sad_map_fn k, const int *big, int nbig, uint64_t seed,
           bool rect)
{
    lt_rng rng;
    long compared = 0;

    lt_rng_seed(&rng, seed);
    for (int n = 1; n <= 64 + nbig; n++) {
        int nn = n <= 64 ? n : big[n - 65];
        int cases = rect ? 4 : nn <= 64 ? 5 : 2;

        for (int i = 0; i < cases; i++) {
            sad_case c = { 0 };
            bool tall;

            c.n = nn;
            if (rect)
                c.th = i == 3 ? lt_rng_range(&rng, 81, 255)
                              : lt_rng_range(&rng, 1, 80);
            tall = nn > 64 || c.th > 80;
            c.cols = some_cols[lt_rng_range(&rng, 0, NCOLS - 1)];
            if (tall && c.cols > 73)
                c.cols = 73;
            c.rows = lt_rng_range(&rng, 1, tall ? 2 : 9);
            c.ss = c.cols + nn - 1 + (i % 2 ? lt_rng_range(&rng, 1, 37) : 0);
            c.ts = nn + (i % 3 == 1 ? lt_rng_range(&rng, 1, 9) : 0);
            c.ms = c.cols + (i % 2 ? 0 : lt_rng_range(&rng, 1, 3));
            c.fill = i == (rect ? 2 : 4) ? FILL_LOW_CONTRAST : FILL_RANDOM;
            c.at_start = i % 2 == 1;
            compared += run_case(k, &c, &rng);
        }
    }
    return compared;
}

/* Every n in 1..64 and 96, 128, 255, with random geometry. */
static void
test_every_size(void **state)
{
    static const int big[] = { 96, 128, 255 };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);

        if (!lt_simd_available(simd_sets[s]))
            continue;
        assert_non_null(k);
        print_message("%s: %ld candidates compared\n",
                      lt_simd_name(simd_sets[s]),
                      every_size(k, big, 3, 1000 + s, false));
    }
}

/* Every column count of the list, for the sizes the defaults produce and
 * their neighbours. */
static void
test_every_width(void **state)
{
    static const int ns[] = { 4, 15, 16, 17, 32, 47, 48, 49 };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);
        lt_rng rng;

        if (!lt_simd_available(simd_sets[s]))
            continue;
        lt_rng_seed(&rng, 2000 + s);
        for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++) {
            for (size_t ci = 0; ci < NCOLS; ci++) {
                sad_case c = { ns[ni], some_cols[ci], 5, 0, ns[ni], 0,
                               FILL_RANDOM, ci % 2 == 0, 0 };

                c.ss = c.cols + c.n - 1 + (int)(ci % 3);
                c.ms = c.cols + (int)(ci % 2);
                c.rows = 1 + (int)((ci + ni) % 6);
                run_case(k, &c, &rng);
            }
        }
    }
}

/* Maps 16 to 31 columns wide (the predictive search's small window is 17,
 * the AVX2 kernel's paired groups), every height 1..19 (both group
 * heights, odd and even), template widths around the multiples of 4 the
 * tracker cuts and the widths that leave no whole group, with random
 * heights, page-end buffers on either side, and saturated inputs of
 * tall templates for the 16-bit sums. */
static void
test_narrow_maps(void **state)
{
    static const int tws[] = { 3, 4, 8, 12, 15, 16, 20, 24, 32, 44, 64, 128 };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);
        lt_rng rng;
        long compared = 0;

        if (!lt_simd_available(simd_sets[s]))
            continue;
        lt_rng_seed(&rng, 7000 + s);
        for (size_t ti = 0; ti < sizeof tws / sizeof tws[0]; ti++) {
            for (int cols = 15; cols <= 33; cols++) {
                for (int rows = 1; rows <= 19; rows++) {
                    sad_case c = { 0 };
                    int i = cols + rows;

                    c.n = tws[ti];
                    c.th = tws[ti] == 16 && i % 2 ? 16
                                                  : lt_rng_range(&rng, 1, 40);
                    c.cols = cols;
                    c.rows = rows;
                    c.ss = cols + c.n - 1 + (i % 3 ? 0 : lt_rng_range(&rng, 1,
                                                                      9));
                    c.ts = c.n + (i % 4 == 1 ? lt_rng_range(&rng, 1, 5) : 0);
                    c.ms = cols + (i % 2 ? 0 : lt_rng_range(&rng, 1, 3));
                    c.fill = i % 7 == 0 ? FILL_LOW_CONTRAST : FILL_RANDOM;
                    c.at_start = i % 2 == 1;
                    compared += run_case(k, &c, &rng);
                }
            }
            for (int f = FILL_SRC_MAX; f <= FILL_TMPL_MAX; f++) {
                sad_case c = { tws[ti], 17, 9, 0, tws[ti], 17,
                               (enum fill)f, f == FILL_TMPL_MAX, 255 };

                c.ss = c.cols + c.n - 1 + 1;
                compared += run_case(k, &c, &rng);
            }
        }
        print_message("%s: %ld narrow-map candidates compared\n",
                      lt_simd_name(simd_sets[s]), compared);
    }
}

/* Saturated inputs: each SAD is n * n * 255, up to 16581375 at n = 255,
 * which any 16-bit partial sum kept too long would wrap.  Every n from 1 to
 * 64 (every count of 4-byte quads a kernel may widen after) and the large
 * ones; 0/255 checkerboards through the C reference for some. */
static void
test_saturated(void **state)
{
    static const int big[] = { 96, 128, 200, 254, 255 };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);
        lt_rng rng;

        if (!lt_simd_available(simd_sets[s]))
            continue;
        lt_rng_seed(&rng, 3000 + s);
        for (int i = 1; i <= 64 + 5; i++) {
            int n = i <= 64 ? i : big[i - 65];

            for (int f = FILL_SRC_MAX; f <= FILL_CHECKER; f++) {
                /* Wide enough for whole groups of every kernel, plus an
                 * edge. */
                sad_case c = { n, f == FILL_CHECKER && n > 64 ? 20 : 70,
                               f == FILL_CHECKER ? 2 : 5, 0, n, 0,
                               (enum fill)f, f == FILL_TMPL_MAX, 0 };

                if (f == FILL_CHECKER && i % 8 != 1 && i <= 64)
                    continue;
                c.ss = c.cols + n - 1 + 3;
                c.ms = c.cols;
                run_case(k, &c, &rng);
            }
        }
    }
}

/* Rectangular templates: every width 1..64 and 96, 128, 200, 255, each
 * with random heights 1..80 (a few up to 255), random geometry, padded
 * strides and page-end buffers; then the vehicle shapes the tracker cuts,
 * wider than high and higher than wide. */
static void
test_rect_sizes(void **state)
{
    static const int big[] = { 96, 128, 200, 255 };
    static const int shapes[][2] = { { 24, 12 }, { 40, 20 }, { 64, 32 },
                                     { 12, 24 }, { 20, 40 }, { 128, 64 },
                                     { 32, 128 }, { 4, 128 }, { 128, 4 },
                                     { 44, 13 }, { 15, 16 }, { 17, 16 } };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);
        lt_rng rng;
        long compared;

        if (!lt_simd_available(simd_sets[s]))
            continue;
        assert_non_null(k);
        compared = every_size(k, big, 4, 6000 + s, true);
        lt_rng_seed(&rng, 6100 + s);
        for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
            for (size_t ci = 0; ci < NCOLS; ci += 2) {
                sad_case c = { 0 };

                c.n = shapes[i][0];
                c.th = shapes[i][1];
                c.cols = some_cols[ci];
                c.rows = 1 + (int)((ci + i) % 6);
                c.ss = c.cols + c.n - 1 + (int)(ci % 3);
                c.ts = c.n + (int)(i % 2);
                c.ms = c.cols + (int)(ci % 2);
                c.fill = FILL_RANDOM;
                c.at_start = (ci + i) % 2 == 0;
                compared += run_case(k, &c, &rng);
            }
        }
        print_message("%s: %ld rectangular candidates compared\n",
                      lt_simd_name(simd_sets[s]), compared);
    }
}

/* Saturated rectangular inputs: SADs of tw * th * 255, the 16-bit partial
 * sums of every kernel pushed to their limit by the tallest templates. */
static void
test_rect_saturated(void **state)
{
    static const int ths[] = { 1, 63, 64, 65, 128, 254, 255 };

    (void)state;
    if (!sets_available())
        skip();
    for (size_t s = 0; s < NSETS; s++) {
        lt_sad_map_fn k = sad_kernel(simd_sets[s]);
        lt_rng rng;

        if (!lt_simd_available(simd_sets[s]))
            continue;
        lt_rng_seed(&rng, 7000 + s);
        for (int tw = 1; tw <= 68; tw += tw < 8 ? 1 : 5) {
            for (size_t hi = 0; hi < sizeof ths / sizeof ths[0]; hi++) {
                sad_case c = { 0 };

                c.n = tw;
                c.th = ths[hi];
                c.cols = 70;
                c.rows = 2;
                c.ss = c.cols + tw - 1 + 3;
                c.ts = tw;
                c.ms = c.cols;
                c.fill = hi % 2 ? FILL_SRC_MAX : FILL_TMPL_MAX;
                c.at_start = hi % 2 == 0;
                run_case(k, &c, &rng);
            }
        }
    }
}

/* lt_sad_map on windows that touch each border of a frame whose first and
 * last bytes are next to inaccessible pages, with each set against C. */
static void
test_frame_borders(void **state)
{
    enum { W = 128, H = 64, MAXC = 80 };
    uint8_t *f = lt_page_end_alloc((size_t)W * H);
    uint32_t ref[MAXC * MAXC], got[MAXC * MAXC];
    static const int ns[] = { 3, 16, 21, 48 };
    lt_image img;
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 4000);
    lt_rng_fill(&rng, f, (size_t)W * H);
    lt_image_init(&img, f, W, W, H, LT_FORMAT_GRAY8);
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++) {
        int n = ns[ni];
        uint8_t *t = lt_page_end_alloc((size_t)n * n);

        lt_rng_fill(&rng, t, (size_t)n * n);
        for (int corner = 0; corner < 9; corner++) {
            /* Windows against the left, middle or right, top, middle or
             * bottom, of every width class. */
            int cols = 1 + (int)lt_rng_range(&rng, 0, W - n < MAXC - 1 ?
                                             W - n : MAXC - 1);
            int rows = 1 + (int)lt_rng_range(&rng, 0, 5);
            int x0 = corner % 3 == 0 ? 0 : corner % 3 == 1 ?
                     (W - n + 1 - cols) / 2 : W - n + 1 - cols;
            int y0 = corner / 3 == 0 ? 0 : corner / 3 == 1 ?
                     (H - n + 1 - rows) / 2 : H - n + 1 - rows;

            assert_int_equal(lt_simd_select(LT_SIMD_C), LT_OK);
            assert_int_equal(lt_sad_map(&img, t, n, n, x0, y0, cols, rows,
                                        ref, cols), LT_OK);
            for (size_t s = 0; s < NSETS; s++) {
                if (!lt_simd_available(simd_sets[s]))
                    continue;
                assert_int_equal(lt_simd_select(simd_sets[s]), LT_OK);
                memset(got, 0, sizeof got);
                assert_int_equal(lt_sad_map(&img, t, n, n, x0, y0, cols,
                                            rows, got, cols), LT_OK);
                assert_memory_equal(got, ref,
                                    (size_t)cols * rows * sizeof *ref);
            }
        }
        lt_page_end_free(t, (size_t)n * n);
    }
    lt_simd_select(LT_SIMD_AUTO);
    lt_page_end_free(f, (size_t)W * H);
}

/* Whole searches, with centres anywhere (clipped at any border), give the
 * same match with every set: square templates up to 48 through
 * lt_sad_search, or (rect) templates up to 96 x 64 and windows up to
 * 130 x 70 through lt_sad_search_rect. */
static void
searches_agree(uint64_t seed, bool rect)
{
    enum { W = 211, H = 97 };
    int ts = rect ? 96 : 64, tlen = ts * 64;
    uint8_t *f = lt_page_end_alloc((size_t)W * H);
    uint8_t *t = malloc((size_t)tlen);
    lt_image img;
    lt_rng rng;

    assert_non_null(t);
    lt_rng_seed(&rng, seed);
    lt_image_init(&img, f, W, W, H, LT_FORMAT_GRAY8);
    for (int i = 0; i < 120; i++) {
        int tw = lt_rng_range(&rng, 1, rect ? 96 : 48);
        int th = rect ? lt_rng_range(&rng, 1, 64) : tw;
        int cx = lt_rng_range(&rng, -20, W + 20);
        int cy = lt_rng_range(&rng, -20, H + 20);
        int sw = lt_rng_range(&rng, 0, 130);
        int sh = rect ? lt_rng_range(&rng, 0, 70) : sw;
        lt_match ref, m;
        int ret = 0;

        /* Every tenth frame is flat, so that every candidate ties. */
        if (i % 10 == 0) {
            memset(f, i, (size_t)W * H);
            memset(t, i + (i % 20 ? 0 : 3), (size_t)tlen);
        } else if (i % 10 == 1) {
            lt_rng_fill(&rng, f, (size_t)W * H);
            lt_rng_fill(&rng, t, (size_t)tlen);
        } else if (i % 10 == 2) {
            /* Low contrast: many equal SADs, the tie rule decides. */
            for (int p = 0; p < W * H; p++)
                f[p] = (uint8_t)(lt_rng_u32(&rng) & 1);
            for (int p = 0; p < tlen; p++)
                t[p] = (uint8_t)(lt_rng_u32(&rng) & 1);
        }
        for (size_t s = 0; s <= NSETS; s++) {
            /* First C, the reference, then every set. */
            lt_simd set = s == 0 ? LT_SIMD_C : simd_sets[s - 1];
            lt_match *out = s == 0 ? &ref : &m;
            int r;

            if (!lt_simd_available(set))
                continue;
            assert_int_equal(lt_simd_select(set), LT_OK);
            r = rect ? lt_sad_search_rect(&img, t, ts, tw, th, cx, cy, sw, sh,
                                          out)
                     : lt_sad_search(&img, t, ts, tw, cx, cy, sw, out);
            if (s == 0) {
                ret = r;
                continue;
            }
            assert_int_equal(r, ret);
            if (ret < 0)
                continue;
            assert_int_equal(m.x, ref.x);
            assert_int_equal(m.y, ref.y);
            assert_int_equal(m.sad, ref.sad);
            assert_int_equal(m.candidates, ref.candidates);
        }
    }
    lt_simd_select(LT_SIMD_AUTO);
    free(t);
    lt_page_end_free(f, (size_t)W * H);
}

static void
test_search_agrees(void **state)
{
    (void)state;
    searches_agree(5000, false);
}

static void
test_search_rect_agrees(void **state)
{
    (void)state;
    searches_agree(8000, true);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_size),
        cmocka_unit_test(test_every_width),
        cmocka_unit_test(test_narrow_maps),
        cmocka_unit_test(test_saturated),
        cmocka_unit_test(test_frame_borders),
        cmocka_unit_test(test_search_agrees),
        cmocka_unit_test(test_rect_sizes),
        cmocka_unit_test(test_rect_saturated),
        cmocka_unit_test(test_search_rect_agrees),
    };

    for (size_t s = 0; s < NSETS; s++)
        print_message("kernel set %s: %s\n", lt_simd_name(simd_sets[s]),
                      lt_simd_available(simd_sets[s]) ? "tested"
                                                      : "not available");
    return cmocka_run_group_tests(tests, NULL, NULL);
}
