/* Tests of lt-roi.h: the text form (good strings, every kind of malformed
 * polygon reported once with its text, blank entries, the limits), the
 * point-in-region test (convex, concave, self-crossing, on an edge, on a
 * vertex, rays through vertices, far away, the empty region), and writing
 * the region back (exact text, truncation, round trips of random
 * doubles, a locale whose decimal point is a comma). */
#define _GNU_SOURCE
#include <locale.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"

#define MAX_WARN 64

typedef struct {
    int n;
    char entry[MAX_WARN][1024];
    char why[MAX_WARN][96];
} warnings;

static void
record(const char *entry, size_t len, const char *why, void *user)
{
    warnings *w = user;

    assert_true(w->n < MAX_WARN);
    assert_true(len < sizeof w->entry[0]);
    memcpy(w->entry[w->n], entry, len);
    w->entry[w->n][len] = '\0';
    snprintf(w->why[w->n], sizeof w->why[0], "%s", why);
    w->n++;
}

static lt_roi *
parsed(const char *text, int want)
{
    lt_roi *roi = NULL;

    assert_int_equal(lt_roi_new(&roi), LT_OK);
    assert_int_equal(lt_roi_parse(roi, text, NULL, NULL), want);
    assert_int_equal(lt_roi_count(roi), want);
    return roi;
}

static void
test_parse_good(void **state)
{
    static const struct {
        const char *text;
        int polygons;
        const char *formatted;
    } good[] = {
        { "0,0 10,0 10,10 0,10", 1, "0,0 10,0 10,10 0,10" },
        { "0,0 10,0 5,10;20,20 30,20 30,30", 2,
          "0,0 10,0 5,10;20,20 30,20 30,30" },
        { "  0,0\t10,0 \n 5,10  ;  20,20 30,20   30,30 ", 2,
          "0,0 10,0 5,10;20,20 30,20 30,30" },
        { ";0,0 10,0 5,10;;; ;20,20 30,20 30,30;", 2,
          "0,0 10,0 5,10;20,20 30,20 30,30" },
        { "1.5,2.25 -3,4e1 .5,6. +7,-0.125", 1,
          "1.5,2.25 -3,40 0.5,6 7,-0.125" },
        { "1E3,2e-1 1e+2,0 1000000000,-1000000000", 1,
          "1000,0.2 100,0 1000000000,-1000000000" },
        { "0,0 1,0 0,1", 1, "0,0 1,0 0,1" },
        { "", 0, "" },
        { " ; ;\t", 0, "" },
    };
    char buf[256];

    (void)state;
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        warnings w = { 0 };
        lt_roi *roi = NULL;

        print_message("\"%s\"\n", good[i].text);
        assert_int_equal(lt_roi_new(&roi), LT_OK);
        assert_int_equal(lt_roi_parse(roi, good[i].text, record, &w),
                         good[i].polygons);
        assert_int_equal(w.n, 0);
        assert_int_equal(lt_roi_count(roi), good[i].polygons);
        assert_int_equal(lt_roi_format(roi, buf, sizeof buf),
                         (int)strlen(good[i].formatted));
        assert_string_equal(buf, good[i].formatted);
        lt_roi_free(roi);
    }
}

static void
test_parse_malformed(void **state)
{
    static const struct {
        const char *entry, *why;
    } bad[] = {
        { "0,0 10,0", "fewer than 3 vertices" },
        { "0,0 10,0 a,b", "a vertex is not x,y" },
        { "0,0 10,0 10", "a vertex is not x,y" },
        { "0,0 10,0 10,10,5", "a vertex is not x,y" },
        { "0, 0 10,0 10,10", "a vertex is not x,y" },
        { "0,0 10,0 nan,5", "a vertex is not x,y" },
        { "0,0 10,0 inf,5", "a vertex is not x,y" },
        { "0,0 10,0 0x10,5", "a vertex is not x,y" },
        { "0,0 10,0 1e,5", "a vertex is not x,y" },
        { "0,0 10,0 1.2.3,5", "a vertex is not x,y" },
        { "0,0 10,0 ,5", "a vertex is not x,y" },
        { "0,0 10,0 5,", "a vertex is not x,y" },
        { "0,0 10,0 1e999,5", "a coordinate is not finite or beyond 1e9" },
        { "0,0 10,0 5,-2e9", "a coordinate is not finite or beyond 1e9" },
        { "0,0 10,0 5,1000000000.5",
          "a coordinate is not finite or beyond 1e9" },
        { "0,0 10,0 "
          "5,00000000000000000000000000000000000000000000000000000000000000001",
          "a number is too long" },
    };
    char text[4096], many[1024], *polys;
    warnings w = { 0 };
    lt_roi *roi = NULL;
    size_t len = 0;

    (void)state;
    /* Good, bad, good, bad...: each bad one reported once, in order, by
     * its text; the good ones kept. */
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        len += (size_t)snprintf(text + len, sizeof text - len,
                                "1,1 2,1 2,2;%s;", bad[i].entry);
    assert_int_equal(lt_roi_new(&roi), LT_OK);
    assert_int_equal(lt_roi_parse(roi, text, record, &w),
                     (int)(sizeof bad / sizeof bad[0]));
    assert_int_equal(w.n, (int)(sizeof bad / sizeof bad[0]));
    for (int i = 0; i < w.n; i++) {
        print_message("%s\n", bad[i].entry);
        assert_string_equal(w.entry[i], bad[i].entry);
        assert_string_equal(w.why[i], bad[i].why);
    }
    /* Without a callback the same is kept. */
    assert_int_equal(lt_roi_parse(roi, text, NULL, NULL),
                     (int)(sizeof bad / sizeof bad[0]));

    /* 64 vertices fit, 65 do not. */
    len = 0;
    for (int i = 0; i < 64; i++)
        len += (size_t)snprintf(many + len, sizeof many - len, "%s%d,%d",
                                i ? " " : "", i, i * i % 7);
    w.n = 0;
    assert_int_equal(lt_roi_parse(roi, many, record, &w), 1);
    assert_int_equal(w.n, 0);
    snprintf(many + len, sizeof many - len, " 99,99");
    assert_int_equal(lt_roi_parse(roi, many, record, &w), 0);
    assert_int_equal(w.n, 1);
    assert_string_equal(w.entry[0], many);
    assert_string_equal(w.why[0], "more than 64 vertices");

    /* 32 polygons fit; the 33rd and 34th are reported, a malformed one
     * among them for what it is. */
    polys = malloc(64 * 40);
    assert_non_null(polys);
    len = 0;
    for (int i = 0; i < 34; i++)
        len += (size_t)snprintf(polys + len, 64 * 40 - len, "%d,0 %d,1 %d,2;",
                                i, i + 1, i);
    len += (size_t)snprintf(polys + len, 64 * 40 - len, "7,7");
    w.n = 0;
    assert_int_equal(lt_roi_parse(roi, polys, record, &w), 32);
    assert_int_equal(w.n, 3);
    assert_string_equal(w.entry[0], "32,0 33,1 32,2");
    assert_string_equal(w.why[0], "more than 32 polygons");
    assert_string_equal(w.entry[1], "33,0 34,1 33,2");
    assert_string_equal(w.why[1], "more than 32 polygons");
    assert_string_equal(w.entry[2], "7,7");
    assert_string_equal(w.why[2], "fewer than 3 vertices");
    assert_int_equal(lt_roi_contains(roi, 31.5, 1), 1);
    assert_int_equal(lt_roi_contains(roi, 32.5, 1), 0);
    free(polys);

    /* Everything malformed: the region is empty again, and contains all. */
    w.n = 0;
    assert_int_equal(lt_roi_parse(roi, "abc; 1,2 3,4", record, &w), 0);
    assert_int_equal(w.n, 2);
    assert_string_equal(w.entry[0], "abc");
    assert_string_equal(w.entry[1], "1,2 3,4");
    assert_int_equal(lt_roi_contains(roi, -5, 1e6), 1);
    assert_int_equal(lt_roi_parse(roi, NULL, record, &w), 0);
    lt_roi_free(roi);

    assert_int_equal(lt_roi_parse(NULL, "0,0 1,0 0,1", NULL, NULL),
                     LT_ERROR_NULL);
    assert_int_equal(lt_roi_count(NULL), LT_ERROR_NULL);
    assert_int_equal(lt_roi_new(NULL), LT_ERROR_NULL);
    lt_roi_free(NULL);
}

typedef struct {
    double x, y;
    int in;
} probe;

static void
expect_contains(const char *text, const probe *p, size_t n)
{
    lt_roi *roi = parsed(text, 1 + (strchr(text, ';') != NULL));

    for (size_t i = 0; i < n; i++) {
        print_message("%s: (%g, %g)\n", text, p[i].x, p[i].y);
        assert_int_equal(lt_roi_contains(roi, p[i].x, p[i].y), p[i].in);
    }
    lt_roi_free(roi);
}

static void
test_contains(void **state)
{
    lt_roi *roi = NULL;

    (void)state;
    /* Convex: inside, edges, vertices, just outside, far away. */
    expect_contains("0,0 10,0 10,10 0,10", (const probe[]){
        { 5, 5, 1 }, { 0.001, 9.999, 1 },
        { 0, 5, 1 }, { 10, 5, 1 }, { 5, 0, 1 }, { 5, 10, 1 },
        { 0, 0, 1 }, { 10, 10, 1 }, { 10, 0, 1 }, { 0, 10, 1 },
        { 10.001, 5, 0 }, { -0.001, 5, 0 }, { 5, 10.001, 0 },
        { 5, -0.001, 0 }, { 10.001, 10.001, 0 },
        { -1e300, 5, 0 }, { 1e300, 5, 0 }, { 5, 1e300, 0 },
        { 1e12, 1e12, 0 }, { -INFINITY, 5, 0 }, { INFINITY, 5, 0 },
        { 5, INFINITY, 0 }, { NAN, 5, 0 }, { 5, NAN, 0 },
    }, 24);
    /* Concave (an L): the notch is outside, the reflex vertex and the
     * inner edges inside. */
    expect_contains("0,0 10,0 10,4 4,4 4,10 0,10", (const probe[]){
        { 2, 8, 1 }, { 8, 2, 1 }, { 8, 8, 0 }, { 4, 4, 1 }, { 4, 7, 1 },
        { 7, 4, 1 }, { 7, 4.001, 0 }, { 4.001, 7, 0 }, { 10, 4, 1 },
        { 11, 2, 0 }, { 2, 11, 0 },
    }, 11);
    /* Rays through vertices: a triangle and a diamond, points level with
     * a vertex, left of, inside and right of the shape. */
    expect_contains("0,0 10,5 0,10", (const probe[]){
        { -5, 5, 0 }, { 5, 5, 1 }, { 12, 5, 0 }, { 10, 5, 1 },
        { -5, 0, 0 }, { -5, 10, 0 }, { 0, 10, 1 }, { 11, 10, 0 },
    }, 8);
    expect_contains("5,0 10,5 5,10 0,5", (const probe[]){
        { -1, 5, 0 }, { 1, 5, 1 }, { 9, 5, 1 }, { 11, 5, 0 }, { 0, 5, 1 },
        { -1, 0, 0 }, { 5, 0, 1 }, { 6, 0, 0 }, { 2.5, 2.5, 1 },
        { 2.5, 2.4, 0 },
    }, 10);
    /* Self-crossing, even-odd: a bow tie's waist and a pentagram's core
     * are outside, its points inside. */
    expect_contains("0,0 10,10 10,0 0,10", (const probe[]){
        { 2, 5, 1 }, { 8, 5, 1 }, { 5, 2, 0 }, { 5, 8, 0 }, { 5, 5, 1 },
    }, 5);
    expect_contains("50,0 79,90 2,35 98,35 21,90", (const probe[]){
        { 50, 50, 0 }, { 50, 10, 1 }, { 10, 37, 1 }, { 90, 36, 1 },
        { 50, 80, 0 }, { 25, 85, 1 },
    }, 6);
    /* Two polygons: either counts. */
    expect_contains("0,0 10,0 10,10 0,10;100,100 110,100 110,110",
                    (const probe[]){
        { 5, 5, 1 }, { 108, 102, 1 }, { 102, 108, 0 }, { 50, 50, 0 },
    }, 4);
    /* Collinear vertices: the segment itself is the region. */
    expect_contains("0,0 5,0 10,0", (const probe[]){
        { 3, 0, 1 }, { 10, 0, 1 }, { 3, 0.001, 0 }, { 11, 0, 0 },
    }, 4);

    /* The empty region contains every point, even NaN. */
    assert_int_equal(lt_roi_new(&roi), LT_OK);
    assert_int_equal(lt_roi_contains(roi, 1e300, -1e300), 1);
    assert_int_equal(lt_roi_contains(roi, NAN, NAN), 1);
    lt_roi_free(roi);
    assert_int_equal(lt_roi_contains(NULL, 0, 0), LT_ERROR_NULL);
}

/* The rule written out again for a polygon of whole-pixel vertices and a
 * point on the quarter-pixel grid, where every product is exact: on an
 * edge (collinear, within its box), or an odd count of crossings of the
 * ray to +x, found by intersecting (far enough from x, off the edges, for
 * the division's rounding not to matter). */
static int
reference_contains(const double *xs, const double *ys, int n, double x,
                   double y)
{
    int c = 0;

    for (int i = 0, j = n - 1; i < n; j = i++) {
        if ((xs[i] - xs[j]) * (y - ys[j]) == (x - xs[j]) * (ys[i] - ys[j]) &&
            x >= fmin(xs[i], xs[j]) && x <= fmax(xs[i], xs[j]) &&
            y >= fmin(ys[i], ys[j]) && y <= fmax(ys[i], ys[j]))
            return 1;
    }
    for (int i = 0, j = n - 1; i < n; j = i++) {
        if ((ys[j] > y) != (ys[i] > y) &&
            x < xs[j] + (y - ys[j]) * (xs[i] - xs[j]) / (ys[i] - ys[j]))
            c++;
    }
    return c & 1;
}

static void
test_contains_random(void **state)
{
    char text[2048];
    lt_rng rng;
    lt_roi *roi = NULL;
    int inside = 0, total = 0;

    (void)state;
    lt_rng_seed(&rng, 9);
    assert_int_equal(lt_roi_new(&roi), LT_OK);
    for (int round = 0; round < 400; round++) {
        double xs[LT_ROI_MAX_VERTICES], ys[LT_ROI_MAX_VERTICES];
        int nv = lt_rng_range(&rng, 3, round < 200 ? 6 : 40);
        size_t at = 0;

        for (int i = 0; i < nv; i++) {
            xs[i] = lt_rng_range(&rng, 0, 20);
            ys[i] = lt_rng_range(&rng, 0, 20);
            at += (size_t)snprintf(text + at, sizeof text - at, "%s%d,%d",
                                   i ? " " : "", (int)xs[i], (int)ys[i]);
        }
        assert_int_equal(lt_roi_parse(roi, text, NULL, NULL), 1);
        for (int i = 0; i < 100; i++) {
            double x = lt_rng_range(&rng, -8, 88) / 4.0;
            double y = lt_rng_range(&rng, -8, 88) / 4.0;
            int want = reference_contains(xs, ys, nv, x, y);

            if (lt_roi_contains(roi, x, y) != want)
                fail_msg("(%g, %g) in \"%s\": %d, expected %d", x, y, text,
                         !want, want);
            inside += want;
            total++;
        }
    }
    /* Both answers were asked about often. */
    print_message("%d of %d points inside\n", inside, total);
    assert_true(inside > total / 10 && inside < total - total / 10);
    lt_roi_free(roi);
}

static void
test_format(void **state)
{
    char buf[8192], again[8192];
    lt_rng rng;
    lt_roi *roi = parsed("0,0 10,0 10,10;1.5,2.25 -3,40 0.1,0.2", 2);
    lt_roi *back = NULL;
    const char *full = "0,0 10,0 10,10;1.5,2.25 -3,40 0.1,0.2";
    int len = (int)strlen(full);

    (void)state;
    assert_int_equal(lt_roi_format(roi, buf, sizeof buf), len);
    assert_string_equal(buf, full);
    /* Truncated: as much as fits, NUL-terminated, the whole length
     * returned. */
    for (size_t size = 1; size <= (size_t)len + 1; size++) {
        memset(buf, 'Z', sizeof buf);
        assert_int_equal(lt_roi_format(roi, buf, size), len);
        assert_int_equal(strlen(buf), size - 1);
        assert_memory_equal(buf, full, size - 1);
        assert_int_equal(buf[size], 'Z');
    }
    assert_int_equal(lt_roi_format(roi, NULL, 0), len);
    assert_int_equal(lt_roi_format(roi, NULL, 4), LT_ERROR_NULL);
    assert_int_equal(lt_roi_format(NULL, buf, sizeof buf), LT_ERROR_NULL);
    lt_roi_free(roi);

    /* Random regions of random doubles: the text reads back as the same
     * region (same text again, same answers). */
    lt_rng_seed(&rng, 3);
    assert_int_equal(lt_roi_new(&roi), LT_OK);
    assert_int_equal(lt_roi_new(&back), LT_OK);
    for (int round = 0; round < 300; round++) {
        double xs[LT_ROI_MAX_VERTICES], ys[LT_ROI_MAX_VERTICES];
        int nv = lt_rng_range(&rng, 3, LT_ROI_MAX_VERTICES);
        size_t at = 0;

        for (int i = 0; i < nv; i++) {
            /* Whole pixels, fractions, tiny and huge magnitudes. */
            double scale = pow(10, lt_rng_range(&rng, -12, 9));

            xs[i] = (lt_rng_u32(&rng) / 4294967296.0) * scale;
            ys[i] = -(lt_rng_u32(&rng) / 4294967296.0) * scale;
            if (lt_rng_range(&rng, 0, 3) == 0) {
                xs[i] = lt_rng_range(&rng, -5000, 5000);
                ys[i] = lt_rng_range(&rng, -5000, 5000);
            }
            at += (size_t)snprintf(buf + at, sizeof buf - at, "%s%.17g,%.17g",
                                   i ? " " : "", xs[i], ys[i]);
        }
        assert_int_equal(lt_roi_parse(roi, buf, NULL, NULL), 1);
        len = lt_roi_format(roi, again, sizeof again);
        assert_true(len > 0 && len < (int)sizeof again);
        assert_int_equal(lt_roi_parse(back, again, NULL, NULL), 1);
        assert_int_equal(lt_roi_format(back, buf, sizeof buf), len);
        assert_string_equal(buf, again);
        for (int i = 0; i < 50; i++) {
            double x = xs[lt_rng_range(&rng, 0, nv - 1)] *
                       (lt_rng_range(&rng, 0, 2000) / 1000.0);
            double y = ys[lt_rng_range(&rng, 0, nv - 1)] *
                       (lt_rng_range(&rng, 0, 2000) / 1000.0);

            assert_int_equal(lt_roi_contains(back, x, y),
                             lt_roi_contains(roi, x, y));
        }
    }
    lt_roi_free(roi);
    lt_roi_free(back);
}

/* In a locale whose decimal point is a comma, "1.5" still reads as 1.5 and
 * is written back with a '.'.  Such a locale is built with localedef into
 * a temporary folder when none is installed; the test skips when neither
 * can be had. */
static void
test_locale(void **state)
{
    static const char *const names[] = { "de_DE.UTF-8", "de_DE.utf8",
                                          "fr_FR.UTF-8", "nl_NL.UTF-8" };
    char dir[] = "/tmp/lt-roi-locale-XXXXXX", cmd[256], buf[128];
    const char *got = NULL;
    lt_roi *roi;
    bool made = false;

    (void)state;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !got; i++)
        if (setlocale(LC_NUMERIC, names[i]))
            got = names[i];
    if (!got && mkdtemp(dir)) {
        made = true;
        snprintf(cmd, sizeof cmd, "localedef -c -i de_DE -f UTF-8 "
                 "%s/de_DE.UTF-8 >/dev/null 2>&1", dir);
        if (system(cmd) >= 0) {
            setenv("LOCPATH", dir, 1);
            if (setlocale(LC_NUMERIC, "de_DE.UTF-8"))
                got = "de_DE.UTF-8 (built here)";
        }
    }
    if (!got || strcmp(localeconv()->decimal_point, ",") != 0) {
        setlocale(LC_NUMERIC, "C");
        if (made) {
            snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
            assert_int_equal(system(cmd), 0);
        }
        print_message("no locale with a decimal comma: skipped\n");
        skip();
    }
    print_message("locale %s\n", got);
    roi = parsed("0.5,0.5 10.25,0.5 10.25,10.75", 1);
    assert_int_equal(lt_roi_format(roi, buf, sizeof buf),
                     (int)strlen("0.5,0.5 10.25,0.5 10.25,10.75"));
    assert_string_equal(buf, "0.5,0.5 10.25,0.5 10.25,10.75");
    assert_int_equal(lt_roi_contains(roi, 10.25, 10.5), 1);
    assert_int_equal(lt_roi_contains(roi, 10.3, 5), 0);
    lt_roi_free(roi);
    setlocale(LC_NUMERIC, "C");
    if (made) {
        snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
        assert_int_equal(system(cmd), 0);
    }
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_malformed),
        cmocka_unit_test(test_contains),
        cmocka_unit_test(test_contains_random),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_locale),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
