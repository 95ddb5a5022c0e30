/* Tests of tracking by detection (lt_tracker_associate): hand-made
 * assignments, confirmation k of m, coasting and its end after max_coast,
 * vehicles entering and leaving at the edges with the side recorded by the
 * traffic measures (and an unknown one for a track lost mid-image), ids
 * that never restart, designated targets' priority, and bad detections. */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "synth.h"

#define W 160
#define H 120
#define PW 24
#define PH 16

typedef struct {
    uint8_t ground[W * H], frame[W * H];
    uint8_t patch[4][PW * PH];
    lt_image img;
} scene;

typedef struct {
    int calls, id;
    lt_end_reason reason;
} ended;

static int
setup(void **state)
{
    scene *s = calloc(1, sizeof *s);

    synth_texture(s->ground, W, W, H, 10, 60, 160, 8, 7);
    for (int i = 0; i < 4; i++)
        synth_texture(s->patch[i], PW, PW, PH, 4, 10, 245, 12, 50 + i);
    lt_image_init(&s->img, s->frame, W, W, H, LT_FORMAT_GRAY8);
    *state = s;
    return 0;
}

static int
teardown(void **state)
{
    free(*state);
    return 0;
}

/* The frame with patch i's top-left corner at (xs[i], ys[i]). */
static void
draw(scene *s, const int *xs, const int *ys, int n)
{
    memcpy(s->frame, s->ground, sizeof s->frame);
    for (int i = 0; i < n; i++)
        synth_paste(s->frame, W, W, H, s->patch[i], PW, PW, PH, xs[i], ys[i]);
}

static lt_tracker_detection
det(double x, double y, double w, double h, double conf)
{
    lt_tracker_detection d;

    d.box.x = x;
    d.box.y = y;
    d.box.w = w;
    d.box.h = h;
    d.confidence = conf;
    return d;
}

static void
on_end(const lt_track *t, lt_end_reason reason, void *data)
{
    ended *e = data;

    e->calls++;
    e->id = t->id;
    e->reason = reason;
}

static lt_tracker *
new_tracker(int first_id, int max_coast, int capacity)
{
    lt_tracker_config cfg;
    lt_tracker *tr = NULL;

    lt_tracker_config_init(&cfg, W, H);
    assert_int_equal(cfg.first_id, 1);
    assert_int_equal(cfg.confirm_hits, 3);
    assert_int_equal(cfg.confirm_frames, 5);
    assert_int_equal(cfg.max_coast, 30);
    assert_int_equal(cfg.memory, 150);
    cfg.search_size = 32;
    cfg.first_id = first_id;
    cfg.max_coast = max_coast;
    cfg.capacity = capacity;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    return tr;
}

static lt_track
get(const lt_tracker *tr, int id)
{
    lt_track t;

    assert_int_equal(lt_tracker_lookup(tr, id, &t), LT_OK);
    return t;
}

static void
assert_box(const lt_track *t, double x, double y, double w, double h)
{
    assert_true(fabs(t->box.x - x) < 1e-9);
    assert_true(fabs(t->box.y - y) < 1e-9);
    assert_true(fabs(t->box.w - w) < 1e-9);
    assert_true(fabs(t->box.h - h) < 1e-9);
}

/* Two vehicles; the first frame's detections are confirmed at once; on
 * the next frame they move and come in the other order: each keeps its
 * id, is pulled to its own detection (centre the box's, rounded down; size
 * the mean of the old and the new) and matched in the first pass. */
static void
test_assignment(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int xs[2] = { 30, 100 }, ys[2] = { 40, 70 };
    lt_tracker_detection d[2];
    lt_assoc_stats st;
    lt_track a, b;

    draw(s, xs, ys, 2);
    assert_int_equal(lt_tracker_update(tr, &s->img), 0);
    d[0] = det(30, 40, 24, 16, 1.0);
    d[1] = det(100, 70, 24, 16, 1.0);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
    assert_int_equal(st.started, 2);
    assert_int_equal(st.matched, 0);
    a = get(tr, 1);
    b = get(tr, 2);
    assert_int_equal(a.state, LT_TRACK_CONFIRMED);
    assert_int_equal(a.x, 42);
    assert_int_equal(a.y, 48);
    assert_box(&a, 30, 40, 24, 16);
    assert_int_equal(b.x, 112);
    assert_int_equal(b.y, 78);
    assert_true(a.confidence == 1.0);
    assert_int_equal(a.designated, 0);

    xs[0] += 4;
    ys[0] += 2;
    xs[1] -= 3;
    ys[1] += 1;
    draw(s, xs, ys, 2);
    assert_int_equal(lt_tracker_update(tr, &s->img), 2);
    /* The search followed exactly. */
    a = get(tr, 1);
    assert_int_equal(a.x, 46);
    assert_int_equal(a.y, 50);
    /* Detections in the other order, the second one wider. */
    d[0] = det(97, 71, 28, 16, 0.9);
    d[1] = det(34, 42, 24, 16, 1.0);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
    assert_int_equal(st.matched, 2);
    assert_int_equal(st.started, 0);
    a = get(tr, 1);
    b = get(tr, 2);
    assert_int_equal(a.x, 46);
    assert_int_equal(a.y, 50);
    assert_box(&a, 34, 42, 24, 16);
    /* Centre (111, 79); size (24 + 28) / 2 = 26. */
    assert_int_equal(b.x, 111);
    assert_int_equal(b.y, 79);
    assert_box(&b, 111 - 13, 79 - 8, 26, 16);
    assert_int_equal(b.hits, 2);
    assert_int_equal(b.coast, 0);
    /* The detector's confidence times a perfect match's 1. */
    assert_true(fabs(b.confidence - 0.9) < 1e-12);
    lt_tracker_free(tr);
}

/* After the first frame, a new detection is tentative; detected on 3 of
 * its first 5 frames with detections it is confirmed on the third; one
 * detected once and then missed ends as soon as it can no longer make 3
 * of 5 (on its fourth frame). */
static void
test_confirmation(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int xs[2] = { 30, 100 }, ys[2] = { 40, 70 };
    ended e = { 0, 0, LT_END_REMOVED };
    lt_tracker_detection d[2];
    int k;

    lt_tracker_set_end_callback(tr, on_end, &e);
    draw(s, xs, ys, 0);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 0, NULL), 0);
    draw(s, xs, ys, 2);
    d[0] = det(30, 40, 24, 16, 1.0);
    d[1] = det(100, 70, 24, 16, 1.0);
    for (k = 0; k < 6; k++) {
        lt_track a;

        lt_tracker_update(tr, &s->img);
        /* The second vehicle is detected on the first frame only. */
        lt_tracker_associate(tr, &s->img, d, k == 0 ? 2 : 1, NULL);
        a = get(tr, 1);
        assert_int_equal(a.hits, k + 1);
        assert_int_equal(a.state, k >= 2 ? LT_TRACK_CONFIRMED
                                         : LT_TRACK_TENTATIVE);
        if (k < 3) {
            assert_int_equal(lt_tracker_count(tr), 2);
            assert_int_equal(e.calls, 0);
        } else {
            assert_int_equal(lt_tracker_count(tr), 1);
            assert_int_equal(e.calls, 1);
            assert_int_equal(e.id, 2);
            assert_int_equal(e.reason, LT_END_TENTATIVE);
        }
    }
    lt_tracker_free(tr);
}

/* A confirmed track no detection matches coasts: coast counts the frames
 * with detections (here empty ones), its confidence falls as
 * 1 - coast / (max_coast + 1), a frame that is only updated (no
 * lt_tracker_associate) does not count, and it ends on the frame that
 * makes coast exceed max_coast.  A designated target beside it never
 * does. */
static void
test_coasting(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 2, 8);
    int xs[2] = { 30, 100 }, ys[2] = { 40, 70 };
    ended e = { 0, 0, LT_END_REMOVED };
    lt_tracker_detection d = det(30, 40, 24, 16, 1.0);
    lt_track t;
    int id;

    lt_tracker_set_end_callback(tr, on_end, &e);
    draw(s, xs, ys, 2);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, &d, 1, NULL), 1);
    id = lt_tracker_add_target(tr, &s->img, 112, 78, 0, NULL);
    assert_int_equal(id, 2);
    for (int k = 1; k <= 2; k++) {
        lt_tracker_update(tr, &s->img);
        assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 0, NULL), 2);
        t = get(tr, 1);
        assert_int_equal(t.coast, k);
        assert_true(fabs(t.confidence - (1.0 - k / 3.0)) < 1e-12);
        /* Not moved: the search at the (still) predicted place. */
        assert_int_equal(t.x, 42);
        assert_int_equal(t.y, 48);
        lt_tracker_update(tr, &s->img);
        assert_int_equal(get(tr, 1).coast, k);
    }
    assert_int_equal(e.calls, 0);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 0, NULL), 1);
    assert_int_equal(e.calls, 1);
    assert_int_equal(e.id, 1);
    assert_int_equal(e.reason, LT_END_UNDETECTED);
    for (int k = 0; k < 10; k++) {
        lt_tracker_update(tr, &s->img);
        assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 0, NULL), 1);
    }
    t = get(tr, 2);
    assert_int_equal(t.designated, 1);
    assert_int_equal(t.coast, 0);
    assert_true(t.confidence == 1.0);
    lt_tracker_free(tr);
}

/* A vehicle entering by the west edge is taken as soon as its box (clipped
 * to the frame) is detected, followed across, and leaves by the east edge;
 * lt_traffic with an edge margin records the trip W -> E.  A second
 * vehicle, lost mid-image (no more detections, max_coast 1), ends inside
 * and is counted with an unknown destination. */
static void
test_edges_and_counts(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 1, 8);
    lt_traffic_config tc;
    lt_traffic *traffic;
    lt_traffic_stats st;
    lt_track list[8];
    int xs[2] = { -12, 70 }, ys[2] = { 40, 80 }, frame;
    ended e = { 0, 0, LT_END_REMOVED };

    lt_traffic_config_init(&tc);
    tc.edge_margin = 16;
    assert_int_equal(lt_traffic_new(&tc, &traffic), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    for (frame = 1; frame <= 40; frame++) {
        lt_tracker_detection d[2];
        int n = 0, count, c = 0;

        draw(s, xs, ys, 2);
        lt_tracker_update(tr, &s->img);
        if (xs[0] < W) {
            double x0 = xs[0] < 0 ? 0 : xs[0];
            double x1 = xs[0] + PW > W ? W : xs[0] + PW;

            d[n++] = det(x0, ys[0], x1 - x0, PH, 1.0);
        }
        if (frame <= 5)
            d[n++] = det(xs[1], ys[1], PW, PH, 1.0);
        lt_tracker_associate(tr, &s->img, d, n, NULL);
        if (frame == 1) {
            lt_track t = get(tr, 1);

            /* Half in view: its visible box, centre (6, 48). */
            assert_int_equal(t.state, LT_TRACK_CONFIRMED);
            assert_int_equal(t.x, 6);
            assert_box(&t, 0, 40, 12, 16);
        }
        count = lt_tracker_count(tr);
        for (int i = 0; i < count; i++) {
            lt_tracker_get(tr, i, &list[c]);
            if (list[c].state == LT_TRACK_CONFIRMED)
                c++;
        }
        assert_true(lt_traffic_update(traffic, frame, frame / 30.0, W, H,
                                      list, c) >= 0);
        if (frame < 18)
            assert_int_equal(lt_tracker_lookup(tr, 1, &list[7]), LT_OK);
        xs[0] += 9;
    }
    /* Gone by the east edge, its centre never outside the frame while
     * tracked. */
    assert_int_equal(lt_tracker_lookup(tr, 1, &list[0]), LT_ERROR_NOT_FOUND);
    assert_int_equal(lt_tracker_count(tr), 0);
    lt_traffic_get_stats(traffic, &st);
    assert_int_equal(st.total, 2);
    assert_int_equal(st.completed, 2);
    assert_int_equal(st.od[LT_SIDE_WEST][LT_SIDE_EAST], 1);
    assert_int_equal(st.unknown, 1);
    lt_traffic_free(traffic);
    lt_tracker_free(tr);
}

/* The box of a vehicle the frame's edge cuts: A, 24 x 16 and seen wholly
 * in view, drives out by the west edge at 4 pixels a frame, detected as
 * its visible box; its extent keeps the 24 columns it had in view, its
 * inner (east) side where the detection's is, beyond the frame, while its
 * reported box, and its centre (the template's), are what is in view.  B,
 * entering by the east edge, has no size to keep until it is whole: its
 * extent is its box. */
static void
test_edge_extent(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int frame;

    for (frame = 1; frame <= 14; frame++) {
        int xs[2] = { 40 - 4 * (frame - 1), W - 2 * frame }, ys[2] = { 40,
                                                                         80 };
        double w1 = W - xs[1] < PW ? W - xs[1] : PW;
        lt_tracker_detection d[2];
        double x0 = xs[0] < 0 ? 0 : xs[0];
        lt_track a, b;

        draw(s, xs, ys, 2);
        lt_tracker_update(tr, &s->img);
        d[0] = det(x0, 40, xs[0] + PW - x0, PH, 1.0);
        d[1] = det(xs[1], 80, w1, PH, 1.0);
        lt_tracker_associate(tr, &s->img, d, 2, NULL);
        assert_int_equal(lt_tracker_count(tr), 2);
        a = get(tr, 1);
        b = get(tr, 2);
        assert_box(&a, x0, 40, xs[0] + PW - x0, PH);
        assert_true(fabs(a.extent.x - xs[0]) < 1e-9);
        assert_true(fabs(a.extent.w - PW) < 1e-9);
        assert_true(fabs(a.extent.y - 40) < 1e-9);
        assert_true(fabs(a.extent.h - PH) < 1e-9);
        assert_int_equal(a.x, (int)floor(x0 + (xs[0] + PW - x0) / 2));
        assert_true(memcmp(&b.extent, &b.box, sizeof b.box) == 0);
    }
    /* Frame 14: 12 columns of A in view, its whole box's centre at 0,
     * its own at 6. */
    {
        lt_track a = get(tr, 1);

        assert_true(fabs(a.extent.x + 12) < 1e-9);
        assert_int_equal(a.x, 6);
    }
    lt_tracker_free(tr);
}

/* A coasting target's velocity is its detections' over up to 8 frames,
 * not the last frame's: a vehicle moving 3 pixels a frame east, whose
 * last box before it is hidden is 2 pixels too high (a box edge's
 * jitter), is predicted at 3 a frame east and -2 / 5 a frame north (the
 * displacement since its first detection, 5 frames before), from its last
 * detection, rounded (halves away from zero) on each frame. */
static void
test_coast_velocity(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    static const int want_y[6] = { 56, 55, 55, 54, 54, 54 };
    int frame;

    for (frame = 1; frame <= 12; frame++) {
        int xs[1] = { 20 + 3 * (frame - 1) }, ys[1] = { 50 };
        lt_tracker_detection d = det(xs[0], frame == 6 ? 48 : 50, PW, PH,
                                     1.0);
        lt_track t;

        draw(s, xs, ys, frame <= 6 ? 1 : 0);
        lt_tracker_update(tr, &s->img);
        lt_tracker_associate(tr, &s->img, &d, frame <= 6 ? 1 : 0, NULL);
        t = get(tr, 1);
        if (frame <= 6) {
            assert_int_equal(t.x, 32 + 3 * (frame - 1));
            assert_int_equal(t.y, frame == 6 ? 56 : 58);
        } else {
            assert_int_equal(t.coast, frame - 6);
            assert_int_equal(t.x, 47 + 3 * (frame - 6));
            assert_int_equal(t.y, want_y[frame - 7]);
        }
    }
    lt_tracker_free(tr);
}

/* A coasting target's gate widens with its coast, R (1 + coast /
 * (max_coast + 1)): after 25 frames without detections (R = 16 grows to
 * 28.9), a detection of its vehicle 17 pixels from the predicted box
 * (beyond R, cost 1 - 0.171 + 17 / 28.9 = 1.41 <= 1.5) is its own, not a
 * new target's. */
static void
test_coast_gate(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    lt_tracker_detection d = det(30, 40, PW, PH, 1.0);
    int xs[1] = { 30 }, ys[1] = { 40 }, frame;
    lt_track t;

    /* The vehicle stays, undetected, then moves 17 pixels east, beyond
     * the coasting search's reach (search_size / 4 = 8), and is
     * detected. */
    draw(s, xs, ys, 1);
    lt_tracker_update(tr, &s->img);
    lt_tracker_associate(tr, &s->img, &d, 1, NULL);
    for (frame = 2; frame <= 26; frame++) {
        lt_tracker_update(tr, &s->img);
        lt_tracker_associate(tr, &s->img, NULL, 0, NULL);
    }
    t = get(tr, 1);
    assert_int_equal(t.coast, 25);
    assert_box(&t, 30, 40, PW, PH);
    xs[0] = 47;
    draw(s, xs, ys, 1);
    d = det(47, 40, PW, PH, 1.0);
    lt_tracker_update(tr, &s->img);
    lt_tracker_associate(tr, &s->img, &d, 1, NULL);
    assert_int_equal(lt_tracker_count(tr), 1);
    t = get(tr, 1);
    assert_int_equal(t.coast, 0);
    assert_int_equal(t.hits, 2);
    assert_int_equal(t.x, 59);
    assert_int_equal(lt_tracker_next_id(tr), 2);
    lt_tracker_free(tr);
}

/* A tentative target is matched only by a detection overlapping it with
 * IoU >= 0.3 (as ByteTrack activates a track): a 6x6 speck detected on
 * every frame but 5 pixels further east each time (IoU 6/66 between
 * frames, well within the distance gate) never reaches 3 of 5 and is
 * never confirmed, while a vehicle moving 5 pixels a frame (IoU 19/29) is
 * confirmed on its third detection as before. */
static void
test_tentative_overlap(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int xs[1] = { 30 }, ys[1] = { 60 }, frame;

    /* A first call without detections: no confirmation at once. */
    draw(s, xs, ys, 1);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 0, NULL), 0);
    for (frame = 1; frame <= 8; frame++) {
        lt_tracker_detection d[2] = {
            det(xs[0], ys[0], PW, PH, 1.0),
            det(95 + 5 * frame, 20, 6, 6, 1.0)
        };
        int n, confirmed = 0;

        draw(s, xs, ys, 1);
        lt_tracker_update(tr, &s->img);
        n = lt_tracker_associate(tr, &s->img, d, 2, NULL);
        for (int i = 0; i < n; i++) {
            lt_track t;

            assert_int_equal(lt_tracker_get(tr, i, &t), LT_OK);
            if (t.state != LT_TRACK_CONFIRMED)
                continue;
            confirmed++;
            assert_int_equal(t.id, 1);
        }
        assert_int_equal(confirmed, frame >= 3);
        assert_int_equal(get(tr, 1).hits, frame);
        xs[0] += 5;
    }
    lt_tracker_free(tr);
}

/* Three vehicles the edges cut, confirmed on the first frame: A sliding
 * out by the west edge at a pixel a frame and detected on frames 1 to 5
 * (m in a row), B still at the east edge, detected as long, C sliding out
 * by the west edge at half a pixel a frame, detected only on frames 1, 3
 * and 5.  Then
 * none is detected: A, moving out after m detections in a row, coasts
 * m - k = 2 frames and ends on the third as gone out of the view, its
 * centre still in the frame; B, not moving out, and C, seen only now and
 * then, may only be missed: they coast on to max_coast, as a vehicle in
 * the middle would. */
static void
test_edge_coast_ends(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 8);
    int xs[3] = { -4, W - 12, -4 }, ys[3] = { 40, 70, 95 }, frame;
    ended e = { 0, 0, LT_END_REMOVED };

    /* When it ends, not whether it is remembered (test_memory): the end
     * callback at once. */
    assert_int_equal(lt_tracker_set_memory(tr, 0), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    for (frame = 1; frame <= 16; frame++) {
        lt_tracker_detection d[3] = { det(0, ys[0], PW + xs[0], PH, 1.0),
                                      det(xs[1], ys[1], 12, PH, 1.0),
                                      det(0, ys[2], PW + xs[2], PH, 1.0) };
        int n = frame > 5 ? 0 : frame % 2 ? 3 : 2, count;

        draw(s, xs, ys, 3);
        lt_tracker_update(tr, &s->img);
        count = lt_tracker_associate(tr, &s->img, d, n, NULL);
        if (frame == 1)
            for (int id = 1; id <= 3; id++)
                assert_int_equal(get(tr, id).state, LT_TRACK_CONFIRMED);
        if (frame < 8) {
            assert_int_equal(count, 3);
            assert_int_equal(e.calls, 0);
        } else if (frame < 16) {
            assert_int_equal(count, 2);
            assert_int_equal(e.calls, 1);
            assert_int_equal(e.id, 1);
            assert_int_equal(e.reason, LT_END_LEFT_VIEW);
            assert_int_equal(get(tr, 2).coast, frame - 5);
            assert_int_equal(get(tr, 3).coast, frame - 5);
        } else {
            assert_int_equal(count, 0);
            assert_int_equal(e.calls, 3);
            assert_int_equal(e.reason, LT_END_UNDETECTED);
        }
        if (frame == 7)
            assert_true(get(tr, 1).x >= 0);
        xs[0]--;
        xs[2] -= frame % 2;
    }
    lt_tracker_free(tr);
}

/* A vehicle that the edge cuts and that was never wholly in view: A and B,
 * wholly in view and detected on every frame, give the scene's usual
 * vehicle (long side 24, short 16).  C, at the east edge, 16 high (nearer
 * the short side: it lies along x, 24 long), shows 10 columns, less than
 * half of 24: its centre would be out of view.  D, at the west edge, shows
 * 14, more than half.  Both are detected on frames 1-5 only, and neither
 * moves.  C coasts m - k = 2 frames and ends on the third as gone out of
 * the view; D coasts on to max_coast, as a vehicle in the middle would. */
static void
test_edge_centre_out(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 8);
    int xs[4] = { 30, 60, W - 10, -10 }, ys[4] = { 20, 50, 80, 100 }, frame;
    ended e = { 0, 0, LT_END_REMOVED };

    /* When it ends, not whether it is remembered (test_memory): the end
     * callback at once. */
    assert_int_equal(lt_tracker_set_memory(tr, 0), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    for (frame = 1; frame <= 16; frame++) {
        lt_tracker_detection d[4] = { det(xs[0], ys[0], PW, PH, 1.0),
                                      det(xs[1], ys[1], PW, PH, 1.0),
                                      det(xs[2], ys[2], 10, PH, 1.0),
                                      det(0, ys[3], PW + xs[3], PH, 1.0) };
        int count;

        draw(s, xs, ys, 4);
        lt_tracker_update(tr, &s->img);
        count = lt_tracker_associate(tr, &s->img, d, frame <= 5 ? 4 : 2,
                                     NULL);
        if (frame == 1)
            for (int id = 1; id <= 4; id++)
                assert_int_equal(get(tr, id).state, LT_TRACK_CONFIRMED);
        if (frame < 8) {
            assert_int_equal(count, 4);
            assert_int_equal(e.calls, 0);
        } else if (frame < 16) {
            assert_int_equal(count, 3);
            assert_int_equal(e.calls, 1);
            assert_int_equal(e.id, 3);
            assert_int_equal(e.reason, LT_END_LEFT_VIEW);
            assert_int_equal(get(tr, 4).coast, frame - 5);
        } else {
            assert_int_equal(count, 2);
            assert_int_equal(e.calls, 2);
            assert_int_equal(e.id, 4);
            assert_int_equal(e.reason, LT_END_UNDETECTED);
        }
    }
    lt_tracker_free(tr);
}

/* A vehicle whose whole size is known, moving east out of the view at a
 * pixel a frame, detected on two frames of every three (never m in a row):
 * wholly in view on frame 1 (24 wide), its box cut by the east edge from
 * frame 11.  On frame 23, its last detection, its whole box's centre
 * reaches the edge's column (x 148 + 12 = 160), out of view, while the
 * centre of what is in view is at 154: it coasts m - k = 2 frames and ends
 * on the third, frame 26, as gone out of the view (not 7 frames later,
 * when that centre would leave). */
static void
test_edge_extent_centre_out(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 8);
    int xs[1] = { W - 34 }, ys[1] = { 50 }, frame;
    ended e = { 0, 0, LT_END_REMOVED };

    /* When it ends, not whether it is remembered (test_memory): the end
     * callback at once. */
    assert_int_equal(lt_tracker_set_memory(tr, 0), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    for (frame = 1; frame <= 26; frame++) {
        double w = W - xs[0] < PW ? W - xs[0] : PW;
        lt_tracker_detection d = det(xs[0], ys[0], w, PH, 1.0);
        bool seen = frame <= 23 && frame % 3 != 0;

        draw(s, xs, ys, 1);
        lt_tracker_update(tr, &s->img);
        lt_tracker_associate(tr, &s->img, &d, seen ? 1 : 0, NULL);
        if (frame < 26) {
            assert_int_equal(e.calls, 0);
            assert_int_equal(get(tr, 1).coast, frame <= 23 ? !seen
                                                           : frame - 23);
        } else {
            assert_int_equal(e.calls, 1);
            assert_int_equal(e.reason, LT_END_LEFT_VIEW);
        }
        xs[0]++;
    }
    lt_tracker_free(tr);
}

/* Every end callback, by id. */
typedef struct {
    int calls[16];
    lt_end_reason reason[16];
} ends;

static void
on_ends(const lt_track *t, lt_end_reason reason, void *data)
{
    ends *e = data;

    if (t->id >= 0 && t->id < 16) {
        e->calls[t->id]++;
        e->reason[t->id] = reason;
    }
}

/* Remembered targets (memory 20, max_coast 10).  A, at the west edge,
 * moves out at a pixel a frame (its box's centre at half a pixel) and B,
 * at the east edge, at 3 (1.5), each detected on frames 1-5, then not;
 * C stays in the middle, detected on every frame.  Both leave the view
 * (A on frame 8, as in test_edge_coast_ends); B's end callback comes at
 * once, A's does not: A is remembered, no target (not counted, not found
 * by id).  On frame 12, four frames after A left, a detection 10 pixels
 * below A's last box (IoU < 0.3) is beyond the gate that grows from 0 to
 * half A's length (12) over max_coast + 1 frames (here 12 x 4 / 11 < 10): a
 * vehicle beside it, a new tentative target.  On frame 14 one on A's last
 * box brings A back, confirmed, with its id and user data, its box the
 * detection's.  Detected on frames 14-18 moving out again, it leaves
 * again on frame 21 and, with nothing more, ends for good
 * (LT_END_LEFT_VIEW) on the update memory + 1 frames after. */
static void
test_memory(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 8);
    int xs[3] = { -4, W - 22, 60 }, ys[3] = { 40, 80, 20 }, frame;
    ends e;
    int user = 7, left = 0, gone = 0;
    lt_assoc_stats st;
    lt_track t;

    memset(&e, 0, sizeof e);
    assert_int_equal(lt_tracker_set_memory(tr, 20), LT_OK);
    lt_tracker_set_end_callback(tr, on_ends, &e);
    for (frame = 1; frame <= 44; frame++) {
        lt_tracker_detection d[3];
        int n = 0, count;

        if (frame <= 5) {
            d[n++] = det(0, ys[0], PW + xs[0], PH, 1.0);
            d[n++] = det(xs[1], ys[1], W - xs[1], PH, 1.0);
        }
        d[n++] = det(xs[2], ys[2], PW, PH, 1.0);
        if (frame == 12)
            d[n++] = det(0, ys[0] + 10, 14, PH, 0.9);
        if (frame >= 14 && frame <= 18)
            d[n++] = det(0, ys[0], 14 - (frame - 14), PH, 0.9);
        draw(s, xs, ys, 3);
        lt_tracker_update(tr, &s->img);
        count = lt_tracker_associate(tr, &s->img, d, n, &st);
        if (frame == 1)
            assert_int_equal(lt_tracker_set_user(tr, 1, &user), LT_OK);
        if (frame < 8) {
            assert_int_equal(get(tr, 1).id, 1);
        } else if (frame < 14) {
            assert_int_equal(lt_tracker_lookup(tr, 1, &t), LT_ERROR_NOT_FOUND);
            assert_int_equal(e.calls[1], 0);
            assert_int_equal(e.calls[2], 1);
            assert_int_equal(e.reason[2], LT_END_LEFT_VIEW);
            /* C, and from frame 12 the tentative one beside A. */
            assert_int_equal(count, frame < 12 ? 1 : 2);
            if (frame == 12) {
                assert_int_equal(st.started, 1);
                assert_int_equal(st.revived, 0);
            }
        } else if (frame == 14) {
            assert_int_equal(st.revived, 1);
            assert_int_equal(st.started, 0);
            t = get(tr, 1);
            assert_int_equal(t.state, LT_TRACK_CONFIRMED);
            assert_ptr_equal(t.user, &user);
            assert_int_equal(t.coast, 0);
            assert_box(&t, 0, ys[0], 14, PH);
            assert_int_equal(e.calls[1], 0);
        }
        if (frame > 14 && !left && lt_tracker_lookup(tr, 1, &t) < 0)
            left = frame;
        if (!gone && e.calls[1] > 0)
            gone = frame;
        if (frame <= 5)
            xs[0]--;
        xs[1] += 3;
    }
    /* Detected on frames 14-18 moving out as on frames 1-5, it leaves as
     * it did then, three frames after its last detection. */
    assert_int_equal(left, 21);
    assert_int_equal(gone, left + 20 + 1);
    assert_int_equal(e.calls[1], 1);
    assert_int_equal(e.reason[1], LT_END_LEFT_VIEW);
    /* Only the first frame's three and the one beside A were started. */
    assert_int_equal(lt_tracker_next_id(tr), 5);
    lt_tracker_free(tr);
}

/* The camera pans: four parked vehicles move with the view, 3 pixels a
 * frame west on frames 1-29, then back east, and 3 pixels a frame south
 * on frames 31-36, so that A comes back 18 pixels below where it left,
 * further than the gate reaches (each detected while any of it is in
 * view).  A, wholly in view on frames 1-14, then cut by the west edge,
 * leaves the view at the scene's speed, three times LT_MEMORY_SPEED: it
 * moved with the scene (B, C and D measure it) while wholly in view, so it
 * is remembered, its box moved with the scene while it is out; when the
 * view brings it back it takes its id back on its first detection, and no
 * new target is started.  Alone (nothing to measure the scene's motion
 * by), A leaving at 3 pixels a frame is a vehicle driving out: it ends at
 * once and does not come back. */
static void
test_memory_scene_motion(void **state)
{
    scene *s = *state;

    for (int alone = 0; alone <= 1; alone++) {
        lt_tracker *tr = new_tracker(1, 10, 8);
        int xs[4] = { 40, 100, 120, 130 }, ys[4] = { 40, 10, 50, 85 };
        int nv = alone ? 1 : 4, out = 0, back = 0;
        ends e;

        memset(&e, 0, sizeof e);
        assert_int_equal(lt_tracker_set_memory(tr, 40), LT_OK);
        lt_tracker_set_end_callback(tr, on_ends, &e);
        for (int frame = 1; frame <= 50; frame++) {
            lt_tracker_detection d[4];
            lt_assoc_stats st;
            lt_track t;
            int n = 0;

            for (int i = 0; i < nv; i++)
                if (xs[i] > -PW)
                    d[n++] = det(xs[i], ys[i], PW, PH, 1.0);
            draw(s, xs, ys, nv);
            lt_tracker_update(tr, &s->img);
            lt_tracker_associate(tr, &s->img, d, n, &st);
            if (lt_tracker_lookup(tr, 1, &t) < 0) {
                if (!out)
                    out = frame;
            } else if (out && !back) {
                back = frame;
                assert_int_equal(st.revived, 1);
            }
            for (int i = 0; i < nv; i++) {
                xs[i] += frame < 30 ? -3 : 3;
                ys[i] += frame >= 31 && frame <= 36 ? 3 : 0;
            }
        }
        /* A leaves while its centre goes out (x + 12 < 0: frame 8) and
         * is back in view from frame 21 (x > -24). */
        /* Alone, the edge rules end A on frame 21 (x = -20, 4 pixels of
         * it in view), for good; what is detected there after is new.
         * With the scene's motion known, it is lost once nothing of it is
         * detected (x = -26, frame 23), and comes back on its first
         * detection (x = -23, one pixel of it in view, frame 38). */
        assert_int_equal(out, alone ? 21 : 23);
        if (!alone) {
            assert_int_equal(e.calls[1], 0);
            assert_int_equal(back, 38);
            assert_int_equal(get(tr, 1).state, LT_TRACK_CONFIRMED);
            assert_int_equal(lt_tracker_next_id(tr), 5);
        } else {
            assert_int_equal(e.calls[1], 1);
            assert_int_equal(e.reason[1], LT_END_LEFT_VIEW);
            assert_int_equal(back, 0);
            assert_true(lt_tracker_find_nearest(tr, xs[0] + 12, ys[0] + 8,
                                                12) > 1);
        }
        lt_tracker_free(tr);
    }
}

/* Frames 1-8 of a vehicle moving out by the west edge at a pixel a frame,
 * detected on frames 1-5 (it leaves on frame 8, as A of test_memory), and
 * one in the middle detected on every frame: xs[0] starts at -4, xs[1] and
 * the ys stay. */
static void
leave_west(scene *s, lt_tracker *tr, int *xs, const int *ys)
{
    for (int frame = 1; frame <= 8; frame++) {
        lt_tracker_detection d[2] = { det(0, ys[0], PW + xs[0], PH, 1.0),
                                      det(xs[1], ys[1], PW, PH, 1.0) };

        draw(s, xs, ys, 2);
        lt_tracker_update(tr, &s->img);
        lt_tracker_associate(tr, &s->img, frame <= 5 ? d : d + 1,
                             frame <= 5 ? 2 : 1, NULL);
        if (frame <= 5)
            xs[0]--;
    }
}

/* A target brought back by a lone detection, which no other follows for
 * more than m - k frames, is remembered again then (no end callback, no
 * coasting): the detection where it left was a false one, or a glimpse of
 * the vehicle.  A detection there later brings it back again; and its
 * memory (20) runs from when it first left (frame 8), not from its return
 * to memory: it ends for good (LT_END_LEFT_VIEW) on the update of frame
 * 8 + 20 + 1. */
static void
test_memory_probation(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 8);
    int xs[2] = { -4, 60 }, ys[2] = { 40, 20 }, gone = 0;
    ends e;

    memset(&e, 0, sizeof e);
    assert_int_equal(lt_tracker_set_memory(tr, 20), LT_OK);
    lt_tracker_set_end_callback(tr, on_ends, &e);
    leave_west(s, tr, xs, ys);
    for (int frame = 9; frame <= 40; frame++) {
        lt_tracker_detection d[2] = { det(xs[1], ys[1], PW, PH, 1.0),
                                      det(0, ys[0], 14, PH, 0.9) };
        bool lone = frame == 12 || frame == 18;
        lt_assoc_stats st;
        lt_track t;

        draw(s, xs, ys, 2);
        lt_tracker_update(tr, &s->img);
        lt_tracker_associate(tr, &s->img, d, lone ? 2 : 1, &st);
        if (lone)
            assert_int_equal(st.revived, 1);
        if ((frame >= 12 && frame < 15) || (frame >= 18 && frame < 21)) {
            assert_int_equal(get(tr, 1).coast, frame - (frame < 18 ? 12 : 18));
        } else if (frame >= 15) {
            assert_int_equal(lt_tracker_lookup(tr, 1, &t),
                             LT_ERROR_NOT_FOUND);
        }
        if (!gone && e.calls[1] > 0)
            gone = frame;
    }
    assert_int_equal(gone, 8 + 20 + 1);
    assert_int_equal(e.calls[1], 1);
    assert_int_equal(e.reason[1], LT_END_LEFT_VIEW);
    lt_tracker_free(tr);
}

/* A remembered target gives its slot up when a new one needs it (the
 * oldest to leave first, its end callback then), and lt_tracker_clear()
 * ends it (LT_END_REMOVED) without counting it as a target.  memory is
 * checked: -1 and 1000001 are refused by lt_tracker_new() and
 * lt_tracker_set_memory(). */
static void
test_memory_slots(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 10, 2);
    lt_tracker_config cfg;
    int xs[2] = { -4, 60 }, ys[2] = { 40, 20 };
    ends e;

    memset(&e, 0, sizeof e);
    lt_tracker_set_end_callback(tr, on_ends, &e);
    leave_west(s, tr, xs, ys);
    /* 1 remembered, 2 a target: both slots taken, one target. */
    assert_int_equal(lt_tracker_count(tr), 1);
    assert_int_equal(e.calls[1], 0);
    {
        lt_tracker_detection d[2] = { det(xs[1], ys[1], PW, PH, 1.0),
                                      det(100, 80, PW, PH, 1.0) };
        lt_assoc_stats st;

        lt_tracker_update(tr, &s->img);
        assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
        assert_int_equal(st.started, 1);
        assert_int_equal(e.calls[1], 1);
        assert_int_equal(e.reason[1], LT_END_LEFT_VIEW);
    }
    lt_tracker_free(tr);

    /* Remembered, then cleared. */
    tr = new_tracker(1, 10, 8);
    memset(&e, 0, sizeof e);
    xs[0] = -4;
    lt_tracker_set_end_callback(tr, on_ends, &e);
    leave_west(s, tr, xs, ys);
    assert_int_equal(e.calls[1], 0);
    assert_int_equal(lt_tracker_clear(tr), 1);
    assert_int_equal(e.calls[1], 1);
    assert_int_equal(e.reason[1], LT_END_REMOVED);
    assert_int_equal(e.calls[2], 1);
    assert_int_equal(e.reason[2], LT_END_REMOVED);
    assert_int_equal(lt_tracker_set_memory(tr, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_memory(tr, 1000001), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_memory(NULL, 1), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_set_memory(tr, 1000000), LT_OK);
    lt_tracker_get_config(tr, &cfg);
    assert_int_equal(cfg.memory, 1000000);
    lt_tracker_free(tr);
    tr = NULL;
    cfg.memory = -1;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_ERROR_RANGE);
    cfg.memory = 1000001;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_ERROR_RANGE);
    assert_null(tr);
}

/* The size rule of step 5 (min_relative_size, 0.3 by default): with three
 * confirmed vehicles of 24 x 16 (the usual longer side 24, so the least
 * 7.2), a first-pass box wholly in view 7 px long starts no target
 * (lt_assoc_stats.small) while one 8 px long does; one at the frame's
 * edge starts however small; set to 0, nothing is judged.  Of two
 * confirmed vehicles, 24 and 48 long, the lower median is the shorter's
 * (a mean of 36 would refuse 10 px); one confirmed vehicle is not a
 * scene's usual size.  The share is checked by lt_tracker_new() and
 * lt_tracker_set_min_relative_size(). */
static void
test_small_boxes(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 16);
    int xs[3] = { 10, 60, 110 }, ys[3] = { 10, 30, 80 };
    lt_tracker_detection d[6];
    lt_tracker_config cfg;
    lt_assoc_stats st;

    lt_tracker_get_config(tr, &cfg);
    assert_true(cfg.min_relative_size == 0.3);
    draw(s, xs, ys, 3);
    for (int i = 0; i < 3; i++)
        d[i] = det(xs[i], ys[i], PW, PH, 1.0);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 3, &st), 3);
    assert_int_equal(st.started, 3);
    /* A 7 x 7 box, a 4 x 6 one at the west edge: small, but cut; an 8 x 3
     * one. */
    d[3] = det(70, 100, 7, 7, 0.9);
    d[4] = det(0, 60, 4, 6, 0.9);
    d[5] = det(130, 10, 8, 3, 0.9);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 6, &st), 5);
    assert_int_equal(st.matched, 3);
    assert_int_equal(st.small, 1);
    assert_int_equal(st.started, 2);
    assert_int_equal(lt_tracker_find_nearest(tr, 73, 103, 3),
                     LT_ERROR_NOT_FOUND);
    /* Off, the same box starts. */
    assert_int_equal(lt_tracker_set_min_relative_size(tr, 0.0), LT_OK);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 6, &st), 6);
    assert_int_equal(st.small, 0);
    assert_int_equal(st.started, 1);
    assert_int_equal(lt_tracker_set_min_relative_size(tr, -0.1),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_min_relative_size(tr, 1.01),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_min_relative_size(tr, NAN),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_min_relative_size(NULL, 0.3),
                     LT_ERROR_NULL);
    lt_tracker_free(tr);

    /* Two confirmed vehicles, 24 and 48 long: 7 px is refused, 10 px
     * taken. */
    tr = new_tracker(1, 30, 16);
    draw(s, xs, ys, 2);
    d[1] = det(xs[1], ys[1], 48, PH, 1.0);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
    d[2] = d[3];
    d[3] = det(120, 90, 10, 6, 0.9);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 4, &st), 3);
    assert_int_equal(st.small, 1);
    assert_int_equal(st.started, 1);
    lt_tracker_free(tr);

    /* One confirmed vehicle is not a scene's usual size. */
    tr = new_tracker(1, 30, 16);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 1, &st), 1);
    d[1] = d[2];
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
    assert_int_equal(st.small, 0);
    assert_int_equal(st.started, 1);
    lt_tracker_free(tr);

    /* One vehicle wholly in view, 48 long, and one that the west edge cuts,
     * 24 of it in view: one known size, but the cut one is at least 24
     * long, so a 7 x 7 box is refused (it starts with two known sizes
     * needed). */
    tr = new_tracker(1, 30, 16);
    d[0] = det(60, 30, 48, PH, 1.0);
    d[1] = det(0, 80, PW, PH, 1.0);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 2, &st), 2);
    d[2] = det(120, 90, 7, 7, 0.9);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 3, &st), 2);
    assert_int_equal(st.matched, 2);
    assert_int_equal(st.small, 1);
    assert_int_equal(st.started, 0);
    lt_tracker_get_config(tr, &cfg);
    lt_tracker_free(tr);
    tr = NULL;
    cfg.min_relative_size = 1.5;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_ERROR_RANGE);
    cfg.min_relative_size = NAN;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_ERROR_RANGE);
    assert_null(tr);
}

/* Ground the view cuts: a box at the frame's edge larger than the largest
 * vehicle template (4 N_t = 64 here) on a side.  Detected on every frame,
 * from the first on, such a box stays one tentative target (the first
 * frame's rule does not confirm it, and no new target starts on it); one
 * that is no longer detected ends once it has missed more frames than 3
 * of 5 allows (coast 3); one that comes wholly into view is confirmed on
 * that frame, having been detected 3 times.  A vehicle wholly in view on
 * the first frame is confirmed at once as before. */
static void
test_edge_ground(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    ended e = { 0, 0, LT_END_REMOVED };
    lt_tracker_detection d[3];
    lt_track t;
    int frame;

    lt_tracker_set_end_callback(tr, on_end, &e);
    draw(s, NULL, NULL, 0);
    for (frame = 1; frame <= 16; frame++) {
        int n = 0;

        lt_tracker_update(tr, &s->img);
        if (frame <= 10)
            d[n++] = det(0, 10, 80, 40, 1.0);   /* west edge, 80 wide */
        /* South edge, 70 high; wholly in view on frame 16. */
        d[n++] = det(90, frame < 16 ? 50 : 45, 30, 70, 1.0);
        d[n++] = det(40, 70, 24, 16, 1.0);       /* a vehicle */
        lt_tracker_associate(tr, &s->img, d, n, NULL);
        assert_int_equal(get(tr, 3).state, LT_TRACK_CONFIRMED);
        if (frame < 13) {
            assert_int_equal(lt_tracker_count(tr), 3);
            assert_int_equal(get(tr, 1).state, LT_TRACK_TENTATIVE);
            assert_int_equal(get(tr, 1).hits, frame <= 10 ? frame : 10);
            assert_int_equal(e.calls, 0);
        } else {
            assert_int_equal(lt_tracker_count(tr), 2);
            assert_int_equal(lt_tracker_lookup(tr, 1, &t),
                             LT_ERROR_NOT_FOUND);
            assert_int_equal(e.calls, 1);
            assert_int_equal(e.id, 1);
            assert_int_equal(e.reason, LT_END_TENTATIVE);
        }
        assert_int_equal(get(tr, 2).hits, frame);
        assert_int_equal(get(tr, 2).state, frame < 16 ? LT_TRACK_TENTATIVE
                                                      : LT_TRACK_CONFIRMED);
    }
    assert_int_equal(lt_tracker_next_id(tr), 4);
    lt_tracker_free(tr);
}

/* Ids come from first_id and go on from one tracker to the next; ids can
 * be reserved and used later; an id that was not reserved, or is in use,
 * is refused. */
static void
test_ids(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8), *next;
    int xs[1] = { 30 }, ys[1] = { 40 }, r;

    draw(s, xs, ys, 1);
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 42, 48, 0, NULL), 1);
    assert_int_equal(lt_tracker_reserve_id(tr), 2);
    assert_int_equal(lt_tracker_add(tr, &s->img, 80, 60), 3);
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 10, 10, 2, NULL), 2);
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 10, 10, 2, NULL),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 10, 10, 4, NULL),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_next_id(tr), 4);
    next = new_tracker(lt_tracker_next_id(tr), 30, 8);
    lt_tracker_free(tr);
    r = lt_tracker_reserve_id(next);
    assert_int_equal(r, 4);
    lt_tracker_update(next, &s->img);
    {
        lt_tracker_detection d = det(100, 70, 24, 16, 1.0);

        lt_tracker_associate(next, &s->img, &d, 1, NULL);
    }
    assert_int_equal(get(next, 5).designated, 0);
    assert_int_equal(lt_tracker_add_target(next, &s->img, 42, 48, r, NULL), 4);
    assert_int_equal(lt_tracker_set_user(next, 4, &r), LT_OK);
    assert_ptr_equal(get(next, 4).user, &r);
    assert_int_equal(lt_tracker_set_user(next, 9, &r), LT_ERROR_NOT_FOUND);
    lt_tracker_free(next);
}

/* A detection on a designated target goes to it (no new track), pulling
 * it to the vehicle's box, even when a detection track stands nearer; a
 * designated target is never replaced. */
static void
test_designated_priority(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int xs[1] = { 30 }, ys[1] = { 40 };
    lt_tracker_detection d = det(30, 40, 24, 16, 1.0);
    lt_assoc_stats st;
    lt_track t;

    draw(s, xs, ys, 1);
    lt_tracker_update(tr, &s->img);
    /* Clicked off the vehicle's centre, at (36, 44). */
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 36, 44, 0, NULL), 1);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(lt_tracker_associate(tr, &s->img, &d, 1, &st), 1);
        assert_int_equal(st.matched, 1);
        assert_int_equal(st.started, 0);
        lt_tracker_update(tr, &s->img);
    }
    t = get(tr, 1);
    assert_int_equal(t.designated, 1);
    assert_int_equal(t.x, 42);
    assert_int_equal(t.y, 48);
    assert_int_equal(t.hits, 3);
    lt_tracker_free(tr);

    /* A detection track and a designated one on the same vehicle: the
     * detection goes to the designated one, whose centre it holds. */
    tr = new_tracker(1, 30, 8);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, &d, 1, NULL), 1);
    assert_int_equal(lt_tracker_add_target(tr, &s->img, 33, 44, 0, NULL), 2);
    lt_tracker_update(tr, &s->img);
    assert_int_equal(lt_tracker_associate(tr, &s->img, &d, 1, &st), 2);
    assert_int_equal(get(tr, 2).hits, 1);
    assert_int_equal(get(tr, 1).coast, 1);
    lt_tracker_free(tr);
}

/* Bad detections are ignored, counted; more than the capacity keeps the
 * most confident; low-confidence ones only match in the second pass and
 * start nothing; a box larger than the frame is clipped. */
static void
test_bad_detections(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 2);
    lt_tracker_detection d[8];
    lt_assoc_stats st;
    int xs[1] = { 30 }, ys[1] = { 40 };

    draw(s, xs, ys, 1);
    lt_tracker_update(tr, &s->img);
    d[0] = det((double)NAN, 10, 10, 10, 1.0);
    d[1] = det(10, 10, -5, 10, 1.0);
    d[2] = det(10, 10, 1e9, 10, 1.0);
    d[3] = det(10, 10, 10, 10, (double)NAN);
    d[4] = det(20, 20, 10, 10, 0.2);
    d[5] = det(100, 70, 24, 16, 0.9);
    d[6] = det(60, 10, 20, 20, 0.6);
    d[7] = det(500, 10, 20, 20, 1.0);
    assert_int_equal(lt_tracker_detection_check(&d[0], W, H), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_detection_check(&d[5], W, H), LT_OK);
    assert_int_equal(lt_tracker_detection_check(NULL, W, H), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 8, &st), 2);
    assert_int_equal(st.ignored, 5);
    assert_int_equal(st.dropped, 1);
    assert_int_equal(st.started, 2);
    assert_int_equal(get(tr, 1).x, 112);
    assert_int_equal(get(tr, 2).x, 70);
    lt_tracker_free(tr);

    tr = new_tracker(1, 30, 4);
    lt_tracker_update(tr, &s->img);
    /* Larger than the frame, not huge (at most 4 times it): clipped. */
    d[0] = det(-10, -10, 300, 200, 1.0);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 1, &st), 1);
    {
        lt_track t = get(tr, 1);

        assert_box(&t, 0, 0, W, H);
        assert_int_equal(t.x, W / 2);
        assert_int_equal(t.y, H / 2);
    }
    /* A low-confidence detection does not start a track. */
    d[0] = det(10, 10, 20, 20, 0.3);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, 1, &st), 1);
    assert_int_equal(st.started, 0);
    assert_int_equal(lt_tracker_associate(NULL, &s->img, d, 1, &st),
                     LT_ERROR_NULL);
    assert_int_equal(lt_tracker_associate(tr, &s->img, NULL, 1, &st),
                     LT_ERROR_NULL);
    assert_int_equal(lt_tracker_associate(tr, &s->img, d, -1, &st),
                     LT_ERROR_SIZE);
    lt_tracker_free(tr);
}

/* One frame: updated, then associated with d and low. */
static int
split_step(scene *s, lt_tracker *tr, const lt_tracker_detection *d, int n,
           const lt_tracker_detection *low, int n_low, lt_assoc_stats *st)
{
    lt_tracker_update(tr, &s->img);
    return lt_tracker_associate_split(tr, &s->img, d, n, low, n_low, st);
}

/* Whether low box lo keeps the confirmed target that boxes d (n of them,
 * one a frame, the first starting it) have followed: matched in the
 * second pass, its coasting reset; else it coasts, or ends (undetected
 * and heading out). */
static bool
low_keeps(scene *s, const lt_tracker_detection *d, int n,
          lt_tracker_detection lo)
{
    lt_tracker *tr = new_tracker(1, 30, 8);
    lt_assoc_stats st;
    bool kept;
    int count;

    for (int i = 0; i < n; i++) {
        assert_int_equal(split_step(s, tr, &d[i], 1, NULL, 0, &st), 1);
        assert_int_equal(get(tr, 1).state, LT_TRACK_CONFIRMED);
    }
    count = split_step(s, tr, NULL, 0, &lo, 1, &st);
    kept = st.matched_low == 1;
    if (kept) {
        assert_int_equal(count, 1);
        assert_int_equal(get(tr, 1).coast, 0);
    } else {
        assert_int_equal(st.matched_low, 0);
        assert_true(count == 0 || get(tr, 1).coast == 1);
    }
    lt_tracker_free(tr);
    return kept;
}

/* lt_tracker_associate_split: a detection given as low goes to the
 * second pass whatever its confidence, keeps the confirmed target it
 * matches, never a tentative one nor with a box the frame's edge cuts
 * that would leave its centre out of view, and never starts one; with
 * more
 * detections than capacity the first-pass ones are kept before any low
 * one; arguments checked. */
static void
test_low_detections(void **state)
{
    scene *s = *state;
    lt_tracker *tr = new_tracker(1, 30, 8);
    int xs[2] = { 30, 100 }, ys[2] = { 40, 70 };
    lt_tracker_detection d[3], low[3];
    lt_assoc_stats st;
    lt_track t;

    draw(s, xs, ys, 2);
    d[0] = det(30, 40, 24, 16, 1.0);
    low[0] = det(100, 70, 24, 16, 0.9);
    assert_int_equal(split_step(s, tr, d, 1, low, 1, &st), 1);
    assert_int_equal(st.started, 1);
    assert_int_equal(st.matched_low, 0);
    assert_int_equal(lt_tracker_next_id(tr), 2);

    /* The vehicle moved, seen only as a low box: matched in the second
     * pass, pulled to it; the other one, low again, still starts
     * nothing. */
    xs[0] += 4;
    ys[0] += 2;
    draw(s, xs, ys, 2);
    low[0] = det(34, 42, 24, 16, 0.9);
    low[1] = det(100, 70, 24, 16, 0.95);
    assert_int_equal(split_step(s, tr, NULL, 0, low, 2, &st), 1);
    assert_int_equal(st.matched, 0);
    assert_int_equal(st.matched_low, 1);
    assert_int_equal(st.started, 0);
    t = get(tr, 1);
    assert_int_equal(t.x, 46);
    assert_int_equal(t.y, 50);
    assert_box(&t, 34, 42, 24, 16);
    assert_int_equal(t.hits, 2);
    assert_int_equal(t.coast, 0);
    assert_true(fabs(t.confidence - 0.9) < 1e-12);
    /* A tentative target (started by a first-pass box at the second
     * vehicle) is not matched by a low box: it coasts. */
    d[0] = det(100, 70, 24, 16, 1.0);
    assert_int_equal(split_step(s, tr, d, 1, NULL, 0, &st), 2);
    assert_int_equal(st.started, 1);
    assert_int_equal(get(tr, 2).state, LT_TRACK_TENTATIVE);
    low[0] = det(34, 42, 24, 16, 0.9);
    low[1] = det(100, 70, 24, 16, 0.95);
    assert_int_equal(split_step(s, tr, NULL, 0, low, 2, &st), 2);
    assert_int_equal(st.matched_low, 1);
    assert_int_equal(get(tr, 1).hits, 3);
    t = get(tr, 2);
    assert_int_equal(t.hits, 1);
    assert_int_equal(t.coast, 1);
    /* Below low_confidence (0.1): dropped, as in dets. */
    low[0] = det(34, 42, 24, 16, 0.05);
    assert_int_equal(split_step(s, tr, NULL, 0, low, 1, &st), 2);
    assert_int_equal(st.dropped, 1);
    assert_int_equal(st.matched_low, 0);
    assert_int_equal(get(tr, 1).coast, 1);
    lt_tracker_free(tr);

    /* Capacity 2, two low boxes more confident than the one first-pass
     * box: that one is kept (and starts a target), one low box is
     * dropped. */
    tr = new_tracker(1, 30, 2);
    low[0] = det(10, 10, 20, 20, 0.99);
    low[1] = det(60, 80, 20, 20, 0.98);
    d[0] = det(100, 70, 24, 16, 0.6);
    assert_int_equal(split_step(s, tr, d, 1, low, 2, &st), 1);
    assert_int_equal(st.dropped, 1);
    assert_int_equal(st.started, 1);
    assert_int_equal(get(tr, 1).x, 112);
    lt_tracker_free(tr);

    /* A confirmed target 24 px long, seen whole at the west edge (x 2,
     * 1), then 23 px of it: a low box the edge cuts keeps it only while
     * the whole vehicle, its known length laid from the box's east end,
     * has its centre in view.  11 px in view: the centre at -1, out, it
     * coasts (here it ends, heading out); 13 px: at 1, in.  One only
     * ever seen cut by the edge, in a scene with no vehicle of known size
     * to judge by: its centre is not judged out, and a low box at the
     * edge keeps it. */
    d[0] = det(2, 50, 24, 16, 1.0);
    d[1] = det(1, 50, 24, 16, 1.0);
    d[2] = det(0, 50, 23, 16, 1.0);
    assert_false(low_keeps(s, d, 3, det(0, 50, 11, 16, 0.9)));
    assert_true(low_keeps(s, d, 3, det(0, 50, 13, 16, 0.9)));
    d[0] = det(0, 50, 24, 16, 1.0);
    assert_true(low_keeps(s, d, 1, det(0, 50, 24, 16, 0.9)));
    tr = new_tracker(1, 30, 8);
    d[0] = det(0, 50, 24, 16, 1.0);
    low[0] = d[0];
    assert_int_equal(lt_tracker_associate_split(tr, &s->img, d, 1, NULL, 1,
                                                &st), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_associate_split(tr, &s->img, d, 1, low, -1,
                                                &st), LT_ERROR_SIZE);
    assert_int_equal(lt_tracker_associate_split(tr, &s->img, d, INT_MAX, low,
                                                2, &st), LT_ERROR_SIZE);
    lt_tracker_free(tr);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_assignment, setup, teardown),
        cmocka_unit_test_setup_teardown(test_confirmation, setup, teardown),
        cmocka_unit_test_setup_teardown(test_coasting, setup, teardown),
        cmocka_unit_test_setup_teardown(test_edges_and_counts, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_edge_ground, setup, teardown),
        cmocka_unit_test_setup_teardown(test_edge_extent, setup, teardown),
        cmocka_unit_test_setup_teardown(test_edge_coast_ends, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_edge_centre_out, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_edge_extent_centre_out, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_tentative_overlap, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_coast_gate, setup, teardown),
        cmocka_unit_test_setup_teardown(test_coast_velocity, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_memory, setup, teardown),
        cmocka_unit_test_setup_teardown(test_memory_slots, setup, teardown),
        cmocka_unit_test_setup_teardown(test_memory_probation, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_memory_scene_motion, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_small_boxes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_ids, setup, teardown),
        cmocka_unit_test_setup_teardown(test_designated_priority, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_bad_detections, setup, teardown),
        cmocka_unit_test_setup_teardown(test_low_detections, setup, teardown),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
