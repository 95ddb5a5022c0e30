/* Tests of lt-targets.h: the targets list read item by item (offsets,
 * values, every way an item can be malformed) and the rule that makes
 * vehicle detections new targets (each of its three conditions at its
 * exact boundary, and the argument checks). */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

/* ---- the targets list ---- */

typedef struct {
    int ret;            /* 1, LT_ERROR_PARSE or 0 (the end) */
    int x, y;           /* when ret is 1 */
    size_t start, length, pos_after;
} want_item;

static void
expect_items(const char *text, const want_item *want, size_t n)
{
    size_t pos = 0;

    for (size_t i = 0; i < n; i++) {
        lt_target_item item = { -1, -1, 999, 999 };
        int ret = lt_targets_next(text, &pos, &item);

        print_message("\"%s\" item %zu\n", text, i);
        assert_int_equal(ret, want[i].ret);
        assert_int_equal(pos, want[i].pos_after);
        if (ret == 0) {
            /* The end sets nothing. */
            assert_int_equal(item.start, 999);
            continue;
        }
        assert_int_equal(item.start, want[i].start);
        assert_int_equal(item.length, want[i].length);
        if (ret == 1) {
            assert_int_equal(item.x, want[i].x);
            assert_int_equal(item.y, want[i].y);
        } else {
            /* A malformed item leaves the point alone. */
            assert_int_equal(item.x, -1);
            assert_int_equal(item.y, -1);
        }
    }
    /* The end stays the end. */
    {
        lt_target_item item;
        size_t end = pos;

        assert_int_equal(lt_targets_next(text, &pos, &item), 0);
        assert_int_equal(pos, end);
        assert_int_equal(pos, strlen(text));
    }
}

static void
test_list(void **state)
{
    /* The element test's malformed list: 42,32 and 1000,1000 are points
     * (the second does not fit a 96x64 frame, which is the tracker's
     * business), the five others are not. */
    static const want_item mixed[] = {
        { 1, 42, 32, 0, 5, 6 },
        { LT_ERROR_PARSE, 0, 0, 7, 3, 12 },      /* abc */
        { LT_ERROR_PARSE, 0, 0, 12, 1, 14 },     /* 5 */
        { 1, 1000, 1000, 14, 9, 24 },
        { LT_ERROR_PARSE, 0, 0, 25, 4, 30 },     /* -3,4, after ;; */
        { LT_ERROR_PARSE, 0, 0, 30, 5, 36 },     /* 7,8,9 */
        { LT_ERROR_PARSE, 0, 0, 36, 3, 39 },     /* 42, */
        { 0, 0, 0, 0, 0, 39 },
    };
    static const want_item spaced[] = {
        { 1, 42, 32, 1, 7, 10 },                 /* "42 , 32" */
        { 1, 70, 16, 10, 5, 16 },
        { 0, 0, 0, 0, 0, 16 },
    };
    static const want_item blanks[] = {
        { 0, 0, 0, 0, 0, 5 },
    };
    static const want_item empty[] = {
        { 0, 0, 0, 0, 0, 0 },
    };
    static const want_item separators[] = {
        { 0, 0, 0, 0, 0, 2 },
    };
    static const want_item one[] = {
        { 1, 7, 9, 1, 7, 9 },                    /* \v\f\r\n7,9 */
        { 0, 0, 0, 0, 0, 9 },
    };

    (void)state;
    expect_items("42,32; abc ;5;1000,1000;;-3,4;7,8,9;42,", mixed, 8);
    expect_items(" 42 , 32 ;70,16;", spaced, 3);
    expect_items("  ;  ", blanks, 1);
    expect_items("", empty, 1);
    expect_items(";;", separators, 1);
    expect_items("\t\v\f\r\n7,9\n", one, 2);
}

static void
test_points(void **state)
{
    static const struct {
        const char *text;
        int ret, x, y;
    } cases[] = {
        { "0,0", 1, 0, 0 },
        { "-0,+7", 1, 0, 7 },
        { "+12,-0", 1, 12, 0 },
        { "2147483647,2147483647", 1, INT_MAX, INT_MAX },
        { "0000000000000000000000000042,1", 1, 42, 1 },
        { "1 ,2", 1, 1, 2 },
        { "1,\t2", 1, 1, 2 },
        { "1\t,\t2", 1, 1, 2 },
        /* \v only where strtoll skips it, before a number. */
        { "\v5,3", 1, 5, 3 },
        { "5,\v3", 1, 5, 3 },
        { "5,\v\t\v3", 1, 5, 3 },
        { "5\v,3", LT_ERROR_PARSE, 0, 0 },
        { "5,3\v", LT_ERROR_PARSE, 0, 0 },
        { "2147483648,0", LT_ERROR_PARSE, 0, 0 },
        { "0,2147483648", LT_ERROR_PARSE, 0, 0 },
        { "99999999999999999999999999,1", LT_ERROR_PARSE, 0, 0 },
        { "-99999999999999999999999999,1", LT_ERROR_PARSE, 0, 0 },
        { "-1,0", LT_ERROR_PARSE, 0, 0 },
        { "0,-1", LT_ERROR_PARSE, 0, 0 },
        { "1 2", LT_ERROR_PARSE, 0, 0 },
        { "1,2 3", LT_ERROR_PARSE, 0, 0 },
        { "1,2,", LT_ERROR_PARSE, 0, 0 },
        { "1,,2", LT_ERROR_PARSE, 0, 0 },
        { ",1", LT_ERROR_PARSE, 0, 0 },
        { "1,", LT_ERROR_PARSE, 0, 0 },
        { "+,1", LT_ERROR_PARSE, 0, 0 },
        { "1,-", LT_ERROR_PARSE, 0, 0 },
        { "- 1,2", LT_ERROR_PARSE, 0, 0 },
        { "1,+ 2", LT_ERROR_PARSE, 0, 0 },
        { "--1,2", LT_ERROR_PARSE, 0, 0 },
        { "0x10,1", LT_ERROR_PARSE, 0, 0 },
        { "1.5,2", LT_ERROR_PARSE, 0, 0 },
        { "1,2e1", LT_ERROR_PARSE, 0, 0 },
        { "\xc2\xa0" "1,2", LT_ERROR_PARSE, 0, 0 },  /* no-break space */
    };

    (void)state;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        lt_target_item item = { -1, -1, 0, 0 };
        size_t pos = 0;
        int ret = lt_targets_next(cases[c].text, &pos, &item);

        print_message("\"%s\"\n", cases[c].text);
        assert_int_equal(ret, cases[c].ret);
        assert_int_equal(item.start, 0);
        assert_int_equal(item.length, strlen(cases[c].text));
        assert_int_equal(pos, strlen(cases[c].text));
        assert_int_equal(item.x, ret == 1 ? cases[c].x : -1);
        assert_int_equal(item.y, ret == 1 ? cases[c].y : -1);
    }
}

static void
test_list_errors(void **state)
{
    lt_target_item item;
    size_t pos;

    static const struct {
        const char *text, *message;
    } messages[] = {
        { "abc", "\"abc\" does not start with a number" },
        { "5", "\"5\" has no ',' after its first number" },
        { "5,x", "\"5,x\" has no number after its ','" },
        { "5,6 7", "\"5,6 7\" goes on after its second number" },
        { "-3,4", "\"-3,4\" is outside 0..2147483647" },
    };
    char want[128];

    (void)state;
    /* Each message says what is wrong with which item. */
    for (size_t c = 0; c < sizeof messages / sizeof messages[0]; c++) {
        pos = 0;
        assert_int_equal(lt_targets_next(messages[c].text, &pos, &item),
                         LT_ERROR_PARSE);
        snprintf(want, sizeof want, "lt_targets_next: %s",
                 messages[c].message);
        assert_string_equal(lt_last_error(), want);
    }
    /* After a point. */
    pos = 0;
    assert_int_equal(lt_targets_next("1,2; abc ", &pos, &item), 1);
    assert_int_equal(lt_targets_next("1,2; abc ", &pos, &item),
                     LT_ERROR_PARSE);
    assert_string_equal(lt_last_error(), "lt_targets_next: \"abc\" does not "
                        "start with a number");

    /* Bad arguments leave *pos alone. */
    pos = 1;
    assert_int_equal(lt_targets_next(NULL, &pos, &item), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_targets_next: text is NULL");
    assert_int_equal(lt_targets_next("1,2", NULL, &item), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_targets_next: pos is NULL");
    assert_int_equal(lt_targets_next("1,2", &pos, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_targets_next: item is NULL");
    assert_int_equal(pos, 1);
    pos = 4;
    assert_int_equal(lt_targets_next("1,2", &pos, &item), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_targets_next: pos 4 is beyond "
                        "the end of the text (3 bytes)");
    assert_int_equal(pos, 4);
    pos = SIZE_MAX;
    assert_int_equal(lt_targets_next("", &pos, &item), LT_ERROR_RANGE);
    /* At the very end there is nothing more; mid-way reads from there. */
    pos = 3;
    assert_int_equal(lt_targets_next("1,2", &pos, &item), 0);
    pos = 2;
    assert_int_equal(lt_targets_next("11,22", &pos, &item), LT_ERROR_PARSE);
    assert_int_equal(item.start, 2);
    pos = 6;
    assert_int_equal(lt_targets_next("11,22;3,4", &pos, &item), 1);
    assert_int_equal(item.start, 6);
    assert_int_equal(item.x, 3);
    assert_int_equal(item.y, 4);
    assert_int_equal(pos, 9);
}

/* ---- vehicles ---- */

#define VW 160
#define VH 120

typedef struct {
    uint8_t frame[VW * VH];
    lt_image img;
    lt_tracker *tr;
} vstate;

/* A 160x120 tracker with its defaults: N_t 16, N_search 16, so a
 * template must lie 9 pixels inside every edge. */
static int
vsetup(void **state)
{
    vstate *s = calloc(1, sizeof *s);
    lt_tracker_config cfg;

    for (int i = 0; i < VW * VH; i++)
        s->frame[i] = (uint8_t)(i * 37 + i / VW * 11);
    lt_image_init(&s->img, s->frame, VW, VW, VH, LT_FORMAT_GRAY8);
    lt_tracker_config_init(&cfg, VW, VH);
    assert_int_equal(lt_tracker_new(&cfg, &s->tr), LT_OK);
    lt_tracker_get_config(s->tr, &cfg);
    assert_int_equal(cfg.template_size, 16);
    assert_int_equal(cfg.search_size, 16);
    *state = s;
    return 0;
}

static int
vteardown(void **state)
{
    vstate *s = *state;

    lt_tracker_free(s->tr);
    free(s);
    return 0;
}

typedef struct {
    uint32_t x, y, w, h;
    double cx, cy;
    int verdict, px, py;        /* px, py when the verdict is new */
} vcase;

static void
expect_vehicles(const lt_tracker *tr, const vcase *cases, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        lt_vehicle v = { cases[c].x, cases[c].y, cases[c].w, cases[c].h,
                         cases[c].cx, cases[c].cy };
        int x = -1, y = -1;
        int ret = lt_targets_check_vehicle(tr, &v, &x, &y);

        print_message("vehicle %zu: %ux%u at (%u,%u), centre (%g,%g)\n", c,
                      (unsigned)v.w, (unsigned)v.h, (unsigned)v.x,
                      (unsigned)v.y, v.cx, v.cy);
        assert_int_equal(ret, cases[c].verdict);
        assert_int_equal(x, ret == LT_VEHICLE_NEW ? cases[c].px : -1);
        assert_int_equal(y, ret == LT_VEHICLE_NEW ? cases[c].py : -1);
    }
}

static void
test_vehicle_in_view(void **state)
{
    vstate *s = *state;
    static const vcase cases[] = {
        /* The centre rounds halves up. */
        { 40, 30, 24, 20, 51.5, 39.5, LT_VEHICLE_NEW, 52, 40 },
        { 40, 30, 24, 20, 51.49, 39.51, LT_VEHICLE_NEW, 51, 40 },
        { 40, 30, 24, 20, 40.0, 49.0, LT_VEHICLE_NEW, 40, 49 },
        /* 1: empty, or touching an edge; or far outside. */
        { 40, 30, 0, 20, 40.0, 39.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 40, 30, 24, 0, 51.5, 30.0, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 0, 30, 24, 20, 11.5, 39.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 40, 0, 24, 20, 51.5, 9.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 136, 30, 24, 20, 147.5, 39.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 40, 100, 24, 20, 51.5, 109.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { UINT32_MAX - 4, 30, 10, 10, 40, 35, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        { 10, 10, UINT32_MAX, UINT32_MAX, 40, 30, LT_VEHICLE_PARTLY_IN_VIEW,
          0, 0 },
        { 10, 10, UINT32_MAX, 5, 40, 12, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        /* A box one pixel from the edges is in view; its template is not
         * far enough inside (2). */
        { 135, 30, 24, 20, 146.5, 39.5, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 1, 1, 158, 118, 79.5, 59.5, LT_VEHICLE_NEW, 80, 60 },
        /* 2: x - 8 >= 9 and x - 8 + 16 + 9 <= 160: x in 17..143; y in
         * 17..103. */
        { 10, 30, 20, 20, 17.0, 40.0, LT_VEHICLE_NEW, 17, 40 },
        { 10, 30, 20, 20, 16.5, 40.0, LT_VEHICLE_NEW, 17, 40 },
        { 10, 30, 20, 20, 16.49, 40.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 130, 30, 20, 20, 143.49, 40.0, LT_VEHICLE_NEW, 143, 40 },
        { 130, 30, 20, 20, 143.5, 40.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 40, 10, 20, 20, 50.0, 17.0, LT_VEHICLE_NEW, 50, 17 },
        { 40, 10, 20, 20, 50.0, 16.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 40, 90, 20, 20, 50.0, 103.0, LT_VEHICLE_NEW, 50, 103 },
        { 40, 90, 20, 20, 50.0, 104.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        /* The centre may be on the box's last pixel, not beyond. */
        { 40, 30, 24, 20, 63.0, 49.0, LT_VEHICLE_NEW, 63, 49 },
        { 40, 30, 24, 20, 63.01, 49.0, LT_ERROR_RANGE, 0, 0 },
        { 40, 30, 24, 20, 51.5, 29.99, LT_ERROR_RANGE, 0, 0 },
        { 40, 30, 24, 20, 39.0, 39.5, LT_ERROR_RANGE, 0, 0 },
        { 40, 30, 24, 20, 51.5, 50.0, LT_ERROR_RANGE, 0, 0 },
        /* ... which is only asked of a box in view. */
        { 0, 30, 24, 20, 500.0, 39.5, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
        /* A centre that is no number is refused whatever the box. */
        { 40, 30, 24, 20, NAN, 39.5, LT_ERROR_RANGE, 0, 0 },
        { 40, 30, 24, 20, 51.5, INFINITY, LT_ERROR_RANGE, 0, 0 },
        { 0, 0, 0, 0, -INFINITY, 0.0, LT_ERROR_RANGE, 0, 0 },
    };

    expect_vehicles(s->tr, cases, sizeof cases / sizeof cases[0]);
}

static void
test_vehicle_tracked(void **state)
{
    vstate *s = *state;
    /* One track at (60, 60). */
    static const vcase cases[] = {
        /* Centre within N_t = 16, the box away from the track. */
        { 70, 50, 20, 20, 76.0, 60.0, LT_VEHICLE_TRACKED, 0, 0 },
        { 70, 50, 20, 20, 77.0, 60.0, LT_VEHICLE_NEW, 77, 60 },
        { 70, 50, 20, 20, 75.5, 60.0, LT_VEHICLE_TRACKED, 0, 0 },
        { 66, 66, 20, 20, 72.0, 70.0, LT_VEHICLE_TRACKED, 0, 0 }, /* 244 */
        { 66, 66, 20, 20, 72.0, 71.0, LT_VEHICLE_NEW, 72, 71 },   /* 265 */
        { 40, 50, 20, 20, 44.0, 60.0, LT_VEHICLE_TRACKED, 0, 0 }, /* 256 */
        { 40, 50, 20, 20, 43.0, 60.0, LT_VEHICLE_NEW, 43, 60 },   /* 289 */
        /* The track's centre inside the box, the vehicle's far from it:
         * x <= 60 < x + w. */
        { 30, 30, 40, 40, 35.0, 35.0, LT_VEHICLE_TRACKED, 0, 0 },
        { 30, 30, 30, 40, 35.0, 35.0, LT_VEHICLE_NEW, 35, 35 },
        { 60, 30, 30, 40, 85.0, 35.0, LT_VEHICLE_TRACKED, 0, 0 },
        { 61, 30, 30, 40, 85.0, 35.0, LT_VEHICLE_NEW, 85, 35 },
        { 30, 30, 40, 30, 35.0, 35.0, LT_VEHICLE_NEW, 35, 35 },
        { 30, 60, 40, 30, 35.0, 85.0, LT_VEHICLE_TRACKED, 0, 0 },
        /* Near an edge is decided before tracked. */
        { 30, 10, 40, 60, 35.0, 16.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
    };
    lt_vehicle v = { 100, 80, 20, 20, 110.0, 90.0 };
    int x = -1, y = -1;

    assert_int_equal(lt_tracker_add(s->tr, &s->img, 60, 60), 1);
    expect_vehicles(s->tr, cases, sizeof cases / sizeof cases[0]);

    /* A target added for a vehicle counts for the next one. */
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, &x, &y),
                     LT_VEHICLE_NEW);
    assert_int_equal(x, 110);
    assert_int_equal(y, 90);
    assert_int_equal(lt_tracker_add(s->tr, &s->img, x, y), 2);
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, NULL, NULL),
                     LT_VEHICLE_TRACKED);
    /* And a removed one no longer does. */
    assert_int_equal(lt_tracker_remove(s->tr, 2), LT_OK);
    x = y = -1;
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, &x, NULL),
                     LT_VEHICLE_NEW);
    assert_int_equal(x, 110);
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, NULL, &y),
                     LT_VEHICLE_NEW);
    assert_int_equal(y, 90);
}

/* A detection confirms the tracks that follow it by rule 3's test, in
 * view or not; tracks given an expiry end once detections stop. */
static void
test_vehicle_confirm(void **state)
{
    vstate *s = *state;
    lt_vehicle near1 = { 70, 50, 20, 20, 76.0, 60.0 };      /* 16 from 1 */
    lt_vehicle far = { 70, 50, 20, 20, 77.0, 60.0 };        /* 17 from 1 */
    lt_vehicle both = { 50, 50, 70, 50, 85.0, 75.0 };       /* box: 1, 2 */
    lt_vehicle huge = { 0, 0, UINT32_MAX, UINT32_MAX, 1e12, 1e12 };
    lt_vehicle outside = { 4000000000u, 5, 10, 10, 4e9, 7.0 };
    lt_vehicle bad = { 70, 50, 20, 20, NAN, 60.0 };
    lt_track t;
    int ended = 0;

    assert_int_equal(lt_tracker_add(s->tr, &s->img, 60, 60), 1);
    assert_int_equal(lt_tracker_add(s->tr, &s->img, 110, 90), 2);
    assert_int_equal(lt_tracker_set_expiry(s->tr, 1, 2), LT_OK);
    assert_int_equal(lt_tracker_set_expiry(s->tr, 2, 2), LT_OK);
    for (int k = 1; k <= 5; k++) {
        assert_int_equal(lt_tracker_update(s->tr, &s->img), 2);
        assert_int_equal(lt_targets_confirm_vehicle(s->tr, &near1), 1);
        assert_int_equal(lt_targets_confirm_vehicle(s->tr, &far), 0);
        assert_int_equal(lt_targets_confirm_vehicle(s->tr, &outside), 0);
        if (k % 2)
            assert_int_equal(lt_targets_confirm_vehicle(s->tr, &both), 2);
    }
    assert_int_equal(lt_tracker_lookup(s->tr, 1, &t), LT_OK);
    assert_int_equal(t.unconfirmed, 0);
    assert_int_equal(lt_tracker_lookup(s->tr, 2, &t), LT_OK);
    assert_int_equal(t.unconfirmed, 0);
    /* Only track 1 is seen from now on: track 2 goes two updates without,
     * and ends on the third. */
    for (int k = 1; k <= 3; k++) {
        if (lt_tracker_update(s->tr, &s->img) == 1)
            ended = k;
        assert_int_equal(lt_targets_confirm_vehicle(s->tr, &near1), 1);
    }
    assert_int_equal(ended, 3);
    assert_int_equal(lt_tracker_lookup(s->tr, 2, &t), LT_ERROR_NOT_FOUND);
    /* A box covering everything confirms what is left. */
    assert_int_equal(lt_targets_confirm_vehicle(s->tr, &huge), 1);
    assert_int_equal(lt_targets_confirm_vehicle(s->tr, &bad), LT_ERROR_RANGE);
    assert_int_equal(lt_targets_confirm_vehicle(NULL, &near1), LT_ERROR_NULL);
    assert_int_equal(lt_targets_confirm_vehicle(s->tr, NULL), LT_ERROR_NULL);
}

/* The sizes come from the tracker: N_t 8 and N_search 30 in 100x80 put
 * the margin at 16, so x lies in 20..80 and y in 20..60. */
static void
test_vehicle_sizes(void **state)
{
    static const vcase cases[] = {
        { 10, 10, 20, 20, 20.0, 20.0, LT_VEHICLE_NEW, 20, 20 },
        { 10, 10, 20, 20, 19.0, 20.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 10, 10, 20, 20, 20.0, 19.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 70, 50, 20, 20, 80.0, 60.0, LT_VEHICLE_NEW, 80, 60 },
        { 70, 50, 20, 20, 81.0, 60.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 70, 50, 20, 20, 80.0, 61.0, LT_VEHICLE_NEAR_EDGE, 0, 0 },
        { 1, 1, 98, 78, 50.0, 40.0, LT_VEHICLE_NEW, 50, 40 },
        { 1, 1, 98, 79, 50.0, 40.0, LT_VEHICLE_PARTLY_IN_VIEW, 0, 0 },
    };
    lt_tracker_config cfg;
    lt_tracker *tr;

    (void)state;
    lt_tracker_config_init(&cfg, 100, 80);
    cfg.template_size = 8;
    cfg.search_size = 30;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    expect_vehicles(tr, cases, sizeof cases / sizeof cases[0]);
    lt_tracker_free(tr);
}

static void
test_vehicle_errors(void **state)
{
    vstate *s = *state;
    lt_vehicle v = { 40, 30, 24, 20, 51.5, 39.5 };
    int x = -1, y = -1;

    assert_int_equal(lt_targets_check_vehicle(NULL, &v, &x, &y),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_targets_check_vehicle: tracker "
                        "is NULL");
    assert_int_equal(lt_targets_check_vehicle(s->tr, NULL, &x, &y),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_targets_check_vehicle: vehicle "
                        "is NULL");
    v.cx = NAN;
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, &x, &y),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_targets_check_vehicle: centre "
                        "(nan,39.5) is not finite");
    v.cx = 70;
    assert_int_equal(lt_targets_check_vehicle(s->tr, &v, &x, &y),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_targets_check_vehicle: centre "
                        "(70,39.5) is outside the box 24x20 at (40,30)");
    assert_int_equal(x, -1);
    assert_int_equal(y, -1);

    assert_string_equal(lt_vehicle_verdict_name(LT_VEHICLE_NEW), "new");
    assert_string_equal(lt_vehicle_verdict_name(LT_VEHICLE_PARTLY_IN_VIEW),
                        "partly in view");
    assert_string_equal(lt_vehicle_verdict_name(LT_VEHICLE_NEAR_EDGE),
                        "near an edge");
    assert_string_equal(lt_vehicle_verdict_name(LT_VEHICLE_TRACKED),
                        "tracked");
    assert_null(lt_vehicle_verdict_name(4));
    assert_null(lt_vehicle_verdict_name(-1));
    assert_null(lt_vehicle_verdict_name(LT_ERROR_RANGE));
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_list),
        cmocka_unit_test(test_points),
        cmocka_unit_test(test_list_errors),
        cmocka_unit_test_setup_teardown(test_vehicle_in_view, vsetup,
                                        vteardown),
        cmocka_unit_test_setup_teardown(test_vehicle_tracked, vsetup,
                                        vteardown),
        cmocka_unit_test_setup_teardown(test_vehicle_confirm, vsetup,
                                        vteardown),
        cmocka_unit_test(test_vehicle_sizes),
        cmocka_unit_test_setup_teardown(test_vehicle_errors, vsetup,
                                        vteardown),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
