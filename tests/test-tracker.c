/* Tests of the multi-target tracker: configuration, adding and removing
 * targets, following textured patches along known paths, abandoning those
 * that leave the view, the search of windows that cross the frame's edge
 * against a plain one, and ids that are never reused. */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"
#include "synth.h"

#define W 640
#define H 480
#define P 40

typedef struct {
    uint8_t *ground;
    uint8_t *frame;
    uint8_t patch[4][P * P];
    lt_image img;
} scene;

static int
setup(void **state)
{
    scene *s = calloc(1, sizeof *s);

    s->ground = malloc(W * H);
    s->frame = malloc(W * H);
    synth_texture(s->ground, W, W, H, 10, 60, 160, 8, 7);
    for (int i = 0; i < 4; i++)
        synth_texture(s->patch[i], P, P, P, 5, 10, 245, 12, 50 + i);
    lt_image_init(&s->img, s->frame, W, W, H, LT_FORMAT_GRAY8);
    *state = s;
    return 0;
}

static int
teardown(void **state)
{
    scene *s = *state;

    free(s->ground);
    free(s->frame);
    free(s);
    return 0;
}

/* Draws the frame with patch i centred on (xs[i], ys[i]) for i < n. */
static void
draw(scene *s, const int *xs, const int *ys, int n, int noise, uint64_t seed)
{
    memcpy(s->frame, s->ground, W * H);
    for (int i = 0; i < n; i++)
        synth_paste(s->frame, W, W, H, s->patch[i], P, P, P, xs[i] - P / 2,
                    ys[i] - P / 2);
    synth_noise(s->frame, W, W, H, noise, seed);
}

static void
test_config(void **state)
{
    lt_tracker_config cfg, got;
    lt_tracker *tr = (lt_tracker *)1;

    (void)state;
    lt_tracker_config_init(&cfg, 1920, 1080);
    assert_int_equal(cfg.capacity, 64);
    assert_true(cfg.alpha == 0.025);
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    assert_int_equal(lt_tracker_get_config(tr, &got), LT_OK);
    assert_int_equal(got.template_size, 48);
    assert_int_equal(got.search_size, 192);
    assert_int_equal(lt_tracker_count(tr), 0);
    lt_tracker_free(tr);

#define REFUSED(field, value, code)                                        \
    do {                                                                   \
        lt_tracker_config c = cfg;                                         \
        tr = (lt_tracker *)1;                                              \
        c.field = value;                                                   \
        assert_int_equal(lt_tracker_new(&c, &tr), code);                   \
        assert_null(tr);                                                   \
        assert_true(strstr(lt_last_error(), "lt_tracker_new") != NULL);    \
    } while (0)
    REFUSED(width, 0, LT_ERROR_SIZE);
    REFUSED(height, -3, LT_ERROR_SIZE);
    REFUSED(template_size, 256, LT_ERROR_SIZE);
    REFUSED(template_size, -1, LT_ERROR_SIZE);
    REFUSED(search_size, -2, LT_ERROR_SIZE);
    REFUSED(alpha, 1.5, LT_ERROR_RANGE);
    REFUSED(alpha, (double)NAN, LT_ERROR_RANGE);
    REFUSED(capacity, 0, LT_ERROR_RANGE);
    REFUSED(max_score, -1, LT_ERROR_RANGE);
#undef REFUSED
    {
        lt_tracker_config c;

        lt_tracker_config_init(&c, 10, 10);
        c.template_size = 11;
        assert_int_equal(lt_tracker_new(&c, &tr), LT_ERROR_SIZE);
    }
    assert_int_equal(lt_tracker_new(NULL, &tr), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_new(&cfg, NULL), LT_ERROR_NULL);
    lt_tracker_free(NULL);
}

/* The sizes lt_tracker_frame_limits admits are exactly those lt_tracker_new
 * takes, for the default template size and given ones. */
static void
test_frame_limits(void **state)
{
    static const int sizes[] = { 0, 1, 2, 16, 40, 255 };
    lt_tracker_config cfg;
    lt_tracker *tr;
    int a, b, c, d;

    (void)state;
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        int t = sizes[i];

        lt_tracker_config_init(&cfg, 0, 0);
        cfg.template_size = t;
        assert_int_equal(lt_tracker_frame_limits(&cfg, &a, &b, &c, &d), LT_OK);
        assert_int_equal(a, t > 0 ? t : 1);
        assert_int_equal(c, a);
        assert_int_equal(b, 65536);
        assert_int_equal(d, 65536);
        for (int w = 1; w <= 48; w++)
            for (int h = 1; h <= 48; h += w % 2 ? 1 : 7) {
                cfg.width = w;
                cfg.height = h;
                assert_int_equal(lt_tracker_new(&cfg, &tr) == LT_OK,
                                 w >= a && h >= c);
                lt_tracker_free(tr);
            }
    }
    cfg.template_size = 255;
    cfg.width = 255;
    cfg.height = 254;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_ERROR_SIZE);
    cfg.height = 255;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    lt_tracker_free(tr);
    cfg.template_size = 256;
    a = 7;
    assert_int_equal(lt_tracker_frame_limits(&cfg, &a, &b, &c, &d),
                     LT_ERROR_SIZE);
    assert_non_null(strstr(lt_last_error(), "template size 256"));
    assert_int_equal(a, 7);
    cfg.template_size = -1;
    assert_int_equal(lt_tracker_frame_limits(&cfg, &a, &b, &c, &d),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_tracker_frame_limits(NULL, &a, &b, &c, &d),
                     LT_ERROR_NULL);
    assert_int_equal(lt_tracker_frame_limits(&cfg, &a, NULL, &c, &d),
                     LT_ERROR_NULL);
}

static void
test_add_remove(void **state)
{
    scene *s = *state;
    lt_tracker_config cfg;
    lt_tracker *tr;
    lt_track t;
    int xs[1] = { 100 }, ys[1] = { 100 };
    uint8_t small[10 * 10] = { 0 };
    lt_image wrong;

    draw(s, xs, ys, 1, 0, 1);
    lt_tracker_config_init(&cfg, W, H);
    cfg.capacity = 3;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    /* Template 16: its centre must be 8..W-8 (top-left 0..W-16). */
    assert_int_equal(lt_tracker_add(tr, &s->img, 7, 100), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_add(tr, &s->img, 100, H - 7), LT_ERROR_RANGE);
    /* Extremes that would overflow x - n / 2 (found by fuzz-sad). */
    assert_int_equal(lt_tracker_add(tr, &s->img, INT_MIN, 100), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_add(tr, &s->img, 100, INT_MIN), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_add(tr, &s->img, INT_MAX, INT_MAX),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_add(tr, &s->img, 8, 8), 1);
    assert_int_equal(lt_tracker_add(tr, &s->img, W - 8, H - 8), 2);
    assert_int_equal(lt_tracker_add(tr, &s->img, 100, 100), 3);
    assert_int_equal(lt_tracker_add(tr, &s->img, 200, 200), LT_ERROR_FULL);
    assert_int_equal(lt_tracker_count(tr), 3);
    assert_int_equal(lt_tracker_get(tr, 0, &t), LT_OK);
    assert_int_equal(t.id, 1);
    assert_int_equal(t.x, 8);
    assert_int_equal(lt_tracker_get(tr, 3, &t), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_find_nearest(tr, 90, 95, 20), 3);
    assert_int_equal(lt_tracker_find_nearest(tr, 300, 300, 20),
                     LT_ERROR_NOT_FOUND);
    assert_int_equal(lt_tracker_find_nearest(tr, 300, 300, -1), 3);
    assert_int_equal(lt_tracker_remove(tr, 2), LT_OK);
    assert_int_equal(lt_tracker_remove(tr, 2), LT_ERROR_NOT_FOUND);
    assert_int_equal(lt_tracker_lookup(tr, 2, &t), LT_ERROR_NOT_FOUND);
    /* The freed slot is reused, the id is not. */
    assert_int_equal(lt_tracker_add(tr, &s->img, 300, 300), 4);
    assert_int_equal(lt_tracker_get(tr, 2, &t), LT_OK);
    assert_int_equal(t.id, 4);
    assert_int_equal(lt_tracker_clear(tr), 3);
    assert_int_equal(lt_tracker_count(tr), 0);
    assert_int_equal(lt_tracker_add(tr, &s->img, 300, 300), 5);

    lt_image_init(&wrong, small, 10, 10, 10, LT_FORMAT_GRAY8);
    assert_int_equal(lt_tracker_add(tr, &wrong, 5, 5), LT_ERROR_MISMATCH);
    assert_int_equal(lt_tracker_update(tr, &wrong), LT_ERROR_MISMATCH);
    assert_int_equal(lt_tracker_update(NULL, &s->img), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_update(tr, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_tracker_set_alpha(tr, 2), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_alpha(tr, 0.5), LT_OK);
    assert_int_equal(lt_tracker_set_max_score(tr, 256), LT_ERROR_RANGE);
    lt_tracker_free(tr);
}

/* Three patches on random walks with steps of up to W / 20 = 32 pixels a
 * frame on each axis, with sensor noise, are followed within one pixel on
 * every frame, in both search modes (the predictive one falls back to the
 * full window when its small one misses). */
static void
follows_random_walks(scene *s, lt_search_mode mode)
{
    lt_tracker_config cfg;
    lt_tracker *tr;
    lt_rng rng;
    int xs[3] = { 120, 320, 520 }, ys[3] = { 120, 300, 200 }, ids[3];

    lt_rng_seed(&rng, 42);
    lt_tracker_config_init(&cfg, W, H);
    cfg.search_mode = mode;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    draw(s, xs, ys, 3, 3, 0);
    for (int i = 0; i < 3; i++)
        ids[i] = lt_tracker_add(tr, &s->img, xs[i], ys[i]);
    for (int k = 1; k <= 200; k++) {
        for (int i = 0; i < 3; i++) {
            int dx = lt_rng_range(&rng, -32, 32);
            int dy = lt_rng_range(&rng, -32, 32);

            /* Stay clear of the edges and of each other's strip. */
            if (xs[i] + dx < 60 + 200 * i || xs[i] + dx > 180 + 200 * i)
                dx = -dx;
            if (ys[i] + dy < 60 || ys[i] + dy > H - 60)
                dy = -dy;
            xs[i] += dx;
            ys[i] += dy;
        }
        draw(s, xs, ys, 3, 3, (uint64_t)k);
        assert_int_equal(lt_tracker_update(tr, &s->img), 3);
        for (int i = 0; i < 3; i++) {
            lt_track t;

            assert_int_equal(lt_tracker_lookup(tr, ids[i], &t), LT_OK);
            assert_in_range(t.x, xs[i] - 1, xs[i] + 1);
            assert_in_range(t.y, ys[i] - 1, ys[i] + 1);
            assert_int_equal(t.frames, k);
        }
    }
    assert_int_equal(lt_tracker_frame(tr), 200);
    lt_tracker_free(tr);
}

static void
test_follows_random_walks(void **state)
{
    follows_random_walks(*state, LT_SEARCH_FULL);
}

static void
test_follows_random_walks_predictive(void **state)
{
    follows_random_walks(*state, LT_SEARCH_PREDICTIVE);
}

/* LT_SEARCH_PREDICTIVE on a patch in steady motion: the first update
 * searches the full 65 x 65 window, the next ones only the 17 x 17 one
 * around the predicted place (N_search 64: +-8), landing where the full
 * search lands; a jump of (+25, -20) misses the small window and costs one
 * full search more, found exactly. */
static void
test_predictive(void **state)
{
    scene *s = *state;
    lt_tracker_config cfg;
    lt_tracker *full, *pred;
    lt_track a, b;
    int xs[1] = { 200 }, ys[1] = { 150 };

    lt_tracker_config_init(&cfg, W, H);
    /* The default since issue 11. */
    assert_int_equal(cfg.search_mode, LT_SEARCH_PREDICTIVE);
    cfg.search_mode = LT_SEARCH_FULL;
    assert_int_equal(lt_tracker_new(&cfg, &full), LT_OK);
    cfg.search_mode = LT_SEARCH_PREDICTIVE;
    assert_int_equal(lt_tracker_new(&cfg, &pred), LT_OK);
    draw(s, xs, ys, 1, 2, 0);
    lt_tracker_add(full, &s->img, xs[0], ys[0]);
    lt_tracker_add(pred, &s->img, xs[0], ys[0]);
    for (int k = 1; k <= 60; k++) {
        int jump = k == 41;

        xs[0] += jump ? 25 : 3;
        ys[0] += jump ? -20 : 2;
        draw(s, xs, ys, 1, 2, (uint64_t)k);
        assert_int_equal(lt_tracker_update(full, &s->img), 1);
        assert_int_equal(lt_tracker_update(pred, &s->img), 1);
        lt_tracker_get(full, 0, &a);
        lt_tracker_get(pred, 0, &b);
        assert_int_equal(a.x, xs[0]);
        assert_int_equal(a.y, ys[0]);
        assert_int_equal(b.x, xs[0]);
        assert_int_equal(b.y, ys[0]);
        assert_int_equal(b.vx, jump ? 25 : 3);
        assert_int_equal(b.vy, jump ? -20 : 2);
        assert_int_equal(a.candidates, 65 * 65);
        /* After the jump the prediction is (+25, -20) again, off by
         * (-22, +22): a full search once more. */
        assert_int_equal(b.candidates, k == 1 ? 65 * 65
                                   : jump || k == 42 ? 17 * 17 + 65 * 65
                                                     : 17 * 17);
    }
    /* An exact match (SAD 0, no noise) counts as usual too: the second
     * update already searches the small window only. */
    {
        lt_tracker *still;

        assert_int_equal(lt_tracker_new(&cfg, &still), LT_OK);
        draw(s, xs, ys, 1, 0, 0);
        lt_tracker_add(still, &s->img, xs[0], ys[0]);
        for (int k = 1; k <= 3; k++) {
            assert_int_equal(lt_tracker_update(still, &s->img), 1);
            lt_tracker_get(still, 0, &b);
            assert_int_equal(b.sad, 0);
            assert_int_equal(b.candidates, k == 1 ? 65 * 65 : 17 * 17);
        }
        lt_tracker_free(still);
    }
    assert_int_equal(lt_tracker_set_search_mode(pred, LT_SEARCH_FULL), LT_OK);
    assert_int_equal(lt_tracker_set_search_mode(pred, (lt_search_mode)2),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_search_mode(NULL, LT_SEARCH_FULL),
                     LT_ERROR_NULL);
    cfg.search_mode = (lt_search_mode)7;
    {
        lt_tracker *bad = NULL;

        assert_int_equal(lt_tracker_new(&cfg, &bad), LT_ERROR_RANGE);
        assert_null(bad);
    }
    lt_tracker_free(full);
    lt_tracker_free(pred);
}

/* A uniformly painted car: grey 150 on a ground of 100, its body 72 x 24
 * pixels from x - 48 to x + 23 and y - 12 to y + 11, a dark windscreen
 * (grey 40) in column x and a fainter door line (grey 95) in column x - 24,
 * both in rows y - 6 to y + 5, every pixel with noise of -3..+3 (seeded by
 * seed). */
static void
draw_car(uint8_t *img, int x, int y, uint64_t seed)
{
    lt_rng rng;

    lt_rng_seed(&rng, seed);
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            int v = 100;

            if (c >= x - 48 && c <= x + 23 && r >= y - 12 && r <= y + 11)
                v = r < y - 6 || r > y + 5 ? 150
                    : c == x ? 40 : c == x - 24 ? 95 : 150;
            img[r * W + c] = (uint8_t)(v + lt_rng_range(&rng, -3, 3));
        }
    }
}

/* LT_SEARCH_PREDICTIVE after a camera jolt on the car above, designated on
 * its windscreen and driving (+3, +1) a frame: the jolt of (+25, 0) on
 * frame 31 takes the windscreen out of the small window (+-8 around the
 * prediction), which then holds the template's best match on the door
 * line, 24 pixels behind it (SAD 1087 against the usual 420..580: 55 grey
 * levels in 12 pixels more, within twice the usual and two grey levels a
 * pixel, but not within a quarter more and one level): the full search
 * runs and finds the windscreen, as LT_SEARCH_FULL does, on every frame.
 * (Keeping the door line's match, the track would stay 24 pixels behind
 * from there: the test fails so.) */
static void
test_predictive_jolt(void **state)
{
    lt_tracker_config cfg;
    lt_tracker *full, *pred;
    lt_image img;
    uint8_t *buf = malloc((size_t)W * H);
    int x = 200, y = 200;

    (void)state;
    assert_non_null(buf);
    lt_image_init(&img, buf, W, W, H, LT_FORMAT_GRAY8);
    lt_tracker_config_init(&cfg, W, H);
    cfg.search_mode = LT_SEARCH_FULL;
    assert_int_equal(lt_tracker_new(&cfg, &full), LT_OK);
    cfg.search_mode = LT_SEARCH_PREDICTIVE;
    assert_int_equal(lt_tracker_new(&cfg, &pred), LT_OK);
    draw_car(buf, x, y, 0);
    assert_true(lt_tracker_add(full, &img, x, y) > 0);
    assert_true(lt_tracker_add(pred, &img, x, y) > 0);
    for (int k = 1; k <= 40; k++) {
        lt_track a, b;

        x += k == 31 ? 28 : 3;
        y += 1;
        draw_car(buf, x, y, (uint64_t)k);
        assert_int_equal(lt_tracker_update(full, &img), 1);
        assert_int_equal(lt_tracker_update(pred, &img), 1);
        lt_tracker_get(full, 0, &a);
        lt_tracker_get(pred, 0, &b);
        assert_int_equal(a.x, x);
        assert_int_equal(a.y, y);
        assert_int_equal(b.x, x);
        assert_int_equal(b.y, y);
        /* The small window alone, but on the jolt and the frame after it
         * (whose prediction, +28, overshoots): both windows. */
        assert_int_equal(b.candidates, k == 1 ? 65 * 65
                                   : k == 31 || k == 32 ? 17 * 17 + 65 * 65
                                                        : 17 * 17);
    }
    lt_tracker_free(full);
    lt_tracker_free(pred);
    free(buf);
}

typedef struct {
    int calls;
    int id;
    lt_end_reason reason;
    int x;
    lt_track last;  /* the whole track as it ended */
} ended;

static void
on_end(const lt_track *t, lt_end_reason reason, void *data)
{
    ended *e = data;

    e->calls++;
    e->id = t->id;
    e->reason = reason;
    e->x = t->x;
    e->last = *t;
}

/* A patch driving west out of the view is followed while its centre is in
 * the frame, its template compared where it overlaps the frame once the
 * window crosses the edge, and abandoned when its velocity would take its
 * centre out; its slot takes a new target with a new id.  (Before issue
 * 11 it was dropped as soon as its template touched the edge, at x = 10.) */
static void
test_leaves_view(void **state)
{
    scene *s = *state;
    lt_tracker_config cfg;
    lt_tracker *tr;
    ended e = { 0, 0, LT_END_REMOVED, 0, { 0 } };
    int xs[1] = { 100 }, ys[1] = { 240 }, k, id;

    lt_tracker_config_init(&cfg, W, H);
    cfg.capacity = 1;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    assert_int_equal(lt_tracker_set_end_callback(tr, on_end, &e), LT_OK);
    draw(s, xs, ys, 1, 2, 0);
    assert_int_equal(lt_tracker_add(tr, &s->img, xs[0], ys[0]), 1);
    for (k = 1; k < 100 && lt_tracker_count(tr) == 1; k++) {
        xs[0] -= 6;
        draw(s, xs, ys, 1, 2, (uint64_t)k);
        lt_tracker_update(tr, &s->img);
    }
    /* At k = 16 the target is at x = 4 moving 6 a frame: one more step
     * puts its centre at -2, outside. */
    assert_int_equal(k - 1, 16);
    assert_int_equal(e.calls, 1);
    assert_int_equal(e.id, 1);
    assert_int_equal(e.reason, LT_END_LEFT_VIEW);
    assert_int_equal(e.x, 4);
    assert_int_equal(lt_tracker_count(tr), 0);
    id = lt_tracker_add(tr, &s->img, 300, 300);
    assert_int_equal(id, 2);
    assert_int_equal(lt_tracker_remove(tr, id), LT_OK);
    assert_int_equal(e.calls, 2);
    assert_int_equal(e.reason, LT_END_REMOVED);
    lt_tracker_free(tr);
}

/* With max_score set, a target whose patch is replaced by something else
 * is dropped as lost. */
static void
test_lost(void **state)
{
    scene *s = *state;
    lt_tracker_config cfg;
    lt_tracker *tr;
    ended e = { 0, 0, LT_END_REMOVED, 0, { 0 } };
    int xs[1] = { 320 }, ys[1] = { 240 };

    lt_tracker_config_init(&cfg, W, H);
    cfg.max_score = 20;
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    draw(s, xs, ys, 1, 0, 0);
    assert_int_equal(lt_tracker_add(tr, &s->img, 320, 240), 1);
    assert_int_equal(lt_tracker_update(tr, &s->img), 1);
    /* A flat white square where the patch was, larger than the window. */
    for (int y = 150; y < 330; y++)
        memset(s->frame + y * W + 230, 255, 180);
    assert_int_equal(lt_tracker_update(tr, &s->img), 0);
    assert_int_equal(e.calls, 1);
    assert_int_equal(e.reason, LT_END_LOST);
    lt_tracker_free(tr);
}

/* A target with an expiry of 3 survives any number of updates while it is
 * confirmed, and ends with LT_END_UNCONFIRMED on the fourth update after
 * its last confirmation, reporting where it was before that update.  One
 * without an expiry, beside it, is untouched. */
static void
test_expiry(void **state)
{
    scene *s = *state;
    lt_tracker_config cfg;
    lt_tracker *tr;
    lt_track t;
    ended e = { 0, 0, LT_END_REMOVED, 0, { 0 } };
    int xs[2] = { 200, 400 }, ys[2] = { 240, 240 }, k, a, b;

    lt_tracker_config_init(&cfg, W, H);
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    lt_tracker_set_end_callback(tr, on_end, &e);
    draw(s, xs, ys, 2, 0, 0);
    a = lt_tracker_add(tr, &s->img, xs[0], ys[0]);
    b = lt_tracker_add(tr, &s->img, xs[1], ys[1]);
    assert_int_equal(lt_tracker_set_expiry(tr, a, 3), LT_OK);
    assert_int_equal(lt_tracker_set_expiry(tr, a, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_tracker_set_expiry(tr, 99, 3), LT_ERROR_NOT_FOUND);
    assert_int_equal(lt_tracker_confirm(tr, 99), LT_ERROR_NOT_FOUND);
    assert_int_equal(lt_tracker_confirm(NULL, a), LT_ERROR_NULL);
    for (k = 1; k <= 10; k++) {
        xs[0] += 2;
        draw(s, xs, ys, 2, 0, (uint64_t)k);
        assert_int_equal(lt_tracker_update(tr, &s->img), 2);
        assert_int_equal(lt_tracker_confirm(tr, a), LT_OK);
    }
    for (k = 1; k <= 3; k++) {
        xs[0] += 2;
        draw(s, xs, ys, 2, 0, (uint64_t)(10 + k));
        assert_int_equal(lt_tracker_update(tr, &s->img), 2);
        assert_int_equal(lt_tracker_lookup(tr, a, &t), LT_OK);
        assert_int_equal(t.unconfirmed, k);
        assert_int_equal(t.x, xs[0]);
    }
    assert_int_equal(e.calls, 0);
    xs[0] += 2;
    draw(s, xs, ys, 2, 0, 14);
    assert_int_equal(lt_tracker_update(tr, &s->img), 1);
    assert_int_equal(e.calls, 1);
    assert_int_equal(e.id, a);
    assert_int_equal(e.reason, LT_END_UNCONFIRMED);
    assert_int_equal(e.x, xs[0] - 2);
    assert_int_equal(lt_tracker_lookup(tr, b, &t), LT_OK);
    assert_int_equal(t.unconfirmed, 14);
    assert_int_equal(t.frames, 14);
    assert_string_equal(lt_end_reason_name(LT_END_UNCONFIRMED), "unconfirmed");
    assert_string_equal(lt_end_reason_name(LT_END_LEFT_VIEW), "left the view");
    assert_string_equal(lt_end_reason_name(LT_END_TENTATIVE), "not confirmed");
    assert_string_equal(lt_end_reason_name(LT_END_UNDETECTED), "not detected");
    assert_null(lt_end_reason_name((lt_end_reason)6));
    assert_null(lt_end_reason_name((lt_end_reason)-1));
    lt_tracker_free(tr);
}

/* Tracking a BGRx frame (with a padded stride) gives exactly what tracking
 * its lt_image_to_gray() gives, on every frame and for every target, both
 * when the tracker converts window by window (3 targets) and when the
 * windows cover the frame and it converts it whole (60 targets). */
static void
rgb_matches_grey(scene *s, int targets)
{
    enum { STRIDE = W * 4 + 36 };
    uint8_t *rgb = calloc(STRIDE, H), *grey = calloc(W, H);
    lt_tracker_config cfg;
    lt_tracker *tr_rgb, *tr_grey;
    lt_image rgb_img, grey_img;
    int xs[4] = { 150, 320, 500, 320 }, ys[4] = { 240, 120, 300, 400 };

    lt_image_init(&rgb_img, rgb, STRIDE, W, H, LT_FORMAT_BGRX);
    lt_image_init(&grey_img, grey, W, W, H, LT_FORMAT_GRAY8);
    lt_tracker_config_init(&cfg, W, H);
    cfg.capacity = targets;
    assert_int_equal(lt_tracker_new(&cfg, &tr_rgb), LT_OK);
    assert_int_equal(lt_tracker_new(&cfg, &tr_grey), LT_OK);
    for (int k = 0; k < 40; k++) {
        draw(s, xs, ys, 4, 3, (uint64_t)k + 1);
        /* Colours whose luma is not the drawn grey: the conversion is
         * what is compared. */
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                uint8_t v = s->frame[y * W + x], *p = rgb + y * STRIDE + 4 * x;

                p[0] = (uint8_t)(v * 7);
                p[1] = v;
                p[2] = (uint8_t)(255 - v);
                p[3] = (uint8_t)x;
            }
        assert_int_equal(lt_image_to_gray(&rgb_img, grey, W), LT_OK);
        if (k == 0) {
            for (int i = 0; i < targets; i++) {
                int x = i < 4 ? xs[i] : 100 + (i * 37) % 440;
                int y = i < 4 ? ys[i] : 100 + (i * 53) % 280;

                assert_int_equal(lt_tracker_add(tr_rgb, &rgb_img, x, y),
                                 lt_tracker_add(tr_grey, &grey_img, x, y));
            }
            continue;
        }
        assert_int_equal(lt_tracker_update(tr_rgb, &rgb_img),
                         lt_tracker_update(tr_grey, &grey_img));
        /* 48 windows of 80 x 80 cover the 640 x 480 frame. */
        assert_true(targets < 48 || lt_tracker_count(tr_rgb) >= 48);
        for (int i = 0; i < lt_tracker_count(tr_grey); i++) {
            lt_track a, b;

            lt_tracker_get(tr_rgb, i, &a);
            lt_tracker_get(tr_grey, i, &b);
            assert_int_equal(a.id, b.id);
            assert_int_equal(a.x, b.x);
            assert_int_equal(a.y, b.y);
            assert_int_equal(a.sad, b.sad);
        }
        for (int i = 0; i < 4; i++) {
            xs[i] += (i & 1) ? 3 : -2;
            ys[i] += (i & 2) ? 2 : -1;
        }
    }
    {
        lt_track a;

        /* The first target followed its patch on the RGB frames. */
        lt_tracker_get(tr_rgb, 0, &a);
        assert_int_equal(a.x, xs[0] + 2);
        assert_int_equal(a.y, ys[0] + 1);
    }
    lt_tracker_free(tr_rgb);
    lt_tracker_free(tr_grey);
    free(rgb);
    free(grey);
}

static void
test_rgb_windows(void **state)
{
    rgb_matches_grey(*state, 3);
}

static void
test_rgb_whole(void **state)
{
    rgb_matches_grey(*state, 60);
}

/* The edge search written out plainly (lt-tracker.h's Edges): every
 * template centre (cx + dx, cy + dy), |dx|, |dy| <= r, with at least
 * ceil(n / 2) of the template's columns and rows in the frame, its SAD
 * over the overlap by two loops; the least mean absolute difference
 * (compared exactly), then the nearest, the smaller dy, the smaller dx.
 * Returns the positions compared; *sad is the winner's scaled to n * n. */
static int
ref_edge_search(const uint8_t *f, const uint8_t *t, int n, int cx, int cy,
                int r, int *bx, int *by, uint32_t *sad)
{
    uint64_t bs = 0, bc = 0;
    long bd2 = 0;
    int bdx = 0, bdy = 0, found = 0;

    for (int dy = -r; dy <= r; dy++) {
        for (int dx = -r; dx <= r; dx++) {
            int tx = cx + dx - n / 2, ty = cy + dy - n / 2, cols = 0, rows = 0;
            uint64_t s = 0, c;
            long d2 = (long)dx * dx + (long)dy * dy;

            for (int x = 0; x < n; x++)
                cols += tx + x >= 0 && tx + x < W;
            for (int y = 0; y < n; y++)
                rows += ty + y >= 0 && ty + y < H;
            if (cols < (n + 1) / 2 || rows < (n + 1) / 2)
                continue;
            for (int y = 0; y < n; y++)
                for (int x = 0; x < n; x++)
                    if (tx + x >= 0 && tx + x < W && ty + y >= 0 &&
                        ty + y < H)
                        s += (uint64_t)abs(f[(ty + y) * W + tx + x] -
                                           t[y * n + x]);
            c = (uint64_t)cols * rows;
            if (found && (s * bc > bs * c ||
                          (s * bc == bs * c &&
                           (d2 > bd2 ||
                            (d2 == bd2 && (dy > bdy ||
                                           (dy == bdy && dx > bdx))))))) {
                found++;
                continue;
            }
            found++;
            bs = s;
            bc = c;
            bd2 = d2;
            bdx = dx;
            bdy = dy;
        }
    }
    *bx = cx + bdx;
    *by = cy + bdy;
    *sad = found ? (uint32_t)(bs * (uint64_t)n * n / bc) : 0;
    return found;
}

/* A target designated near every edge and corner (and in the middle) of a
 * frame, searched on the next: its new centre, SAD and candidates are the
 * plain edge search's, for frames that move by a few pixels with noise,
 * for frames of two grey levels where many positions tie, and for spikes
 * that leave four offsets equally good at the same distance (dy, then dx,
 * decide); a square template of 16 in the default 64 window and of 15 in
 * a 41 one. */
static void
test_edge_search(void **state)
{
    static const int near[] = { 8, 9, 10, 15, 24, 31, 40, 41, 47, 60 };
    static const struct {
        int n, search;
    } cfgs[] = { { 16, 64 }, { 15, 41 } };
    uint8_t *a = malloc(W * H), *b = malloc(W * H);
    uint8_t tmpl[16 * 16];
    int compared = 0;
    lt_rng rng;

    (void)state;
    assert_non_null(a);
    assert_non_null(b);
    lt_rng_seed(&rng, 911);
    for (size_t ci = 0; ci < sizeof cfgs / sizeof cfgs[0]; ci++) {
        int n = cfgs[ci].n, r = cfgs[ci].search / 2;

        for (int trial = 0; trial < 60; trial++) {
            int two = trial % 3 == 2, sx = lt_rng_range(&rng, -6, 6);
            int sy = lt_rng_range(&rng, -6, 6);
            int xi = lt_rng_range(&rng, 0, 9), yi = lt_rng_range(&rng, 0, 9);
            int x = trial % 4 < 2 ? near[xi] : W - 1 - near[xi];
            int y = trial % 2 ? near[yi] : H - 1 - near[yi];
            int ex, ey, cand;
            uint32_t esad;
            lt_tracker_config cfg;
            lt_tracker *tr;
            lt_image ia, ib;
            lt_track got;
            ended e = { 0, 0, LT_END_REMOVED, 0, { 0 } };

            if (trial % 10 == 9)
                x = W / 2;
            lt_rng_fill(&rng, a, W * H);
            if (two)
                for (int i = 0; i < W * H; i++)
                    a[i] = (uint8_t)(100 + (a[i] & 1));
            for (int yy = 0; yy < H; yy++)
                for (int xx = 0; xx < W; xx++) {
                    int ux = xx - sx, uy = yy - sy;
                    int v = ux >= 0 && ux < W && uy >= 0 && uy < H
                                ? a[uy * W + ux]
                                : 100;

                    if (!two)
                        v += lt_rng_range(&rng, -2, 2);
                    b[yy * W + xx] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
                }
            if (trial % 3 == 1) {
                /* A spike on flat ground, and in the next frame four at
                 * k pixels from it each way: four equally good offsets
                 * at the same distance (those the edge leaves whole),
                 * which dy, then dx, decide. */
                int k = lt_rng_range(&rng, 3, 12);
                const int d[4][2] = { { k, 0 }, { -k, 0 }, { 0, k },
                                      { 0, -k } };

                memset(a, 100, W * H);
                memset(b, 100, W * H);
                a[y * W + x] = 200;
                for (int i = 0; i < 4; i++) {
                    int px = x + d[i][0], py = y + d[i][1];

                    if (px >= 0 && px < W && py >= 0 && py < H)
                        b[py * W + px] = 200;
                }
            }
            lt_image_init(&ia, a, W, W, H, LT_FORMAT_GRAY8);
            lt_image_init(&ib, b, W, W, H, LT_FORMAT_GRAY8);
            lt_tracker_config_init(&cfg, W, H);
            cfg.template_size = n;
            cfg.search_size = cfgs[ci].search;
            cfg.capacity = 1;
            assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
            assert_int_equal(lt_tracker_set_end_callback(tr, on_end, &e),
                             LT_OK);
            /* x, y at least n / 2 inside: the template is cut there. */
            assert_int_equal(lt_tracker_add(tr, &ia, x, y), 1);
            for (int yy = 0; yy < n; yy++)
                memcpy(tmpl + yy * n, a + (y - n / 2 + yy) * W + x - n / 2,
                       (size_t)n);
            cand = ref_edge_search(b, tmpl, n, x, y, r, &ex, &ey, &esad);
            assert_true(lt_tracker_update(tr, &ib) >= 0);
            if (lt_tracker_count(tr) == 1)
                assert_int_equal(lt_tracker_get(tr, 0, &got), LT_OK);
            else {
                assert_int_equal(e.calls, 1);
                got = e.last;
            }
            if (cand == 0) {
                ex = x;
                ey = y;
            }
            if (got.x != ex || got.y != ey || got.sad != esad ||
                got.candidates != cand)
                fail_msg("n %d, at (%d,%d) moved (%d,%d)%s: (%d,%d) sad %u "
                         "of %d candidates, the plain search (%d,%d) sad %u "
                         "of %d", n, x, y, sx, sy, two ? ", two levels" : "",
                         got.x, got.y, got.sad, got.candidates, ex, ey, esad,
                         cand);
            compared += cand;
            lt_tracker_free(tr);
        }
    }
    print_message("%d positions compared\n", compared);
    free(a);
    free(b);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_frame_limits),
        cmocka_unit_test(test_add_remove),
        cmocka_unit_test(test_follows_random_walks),
        cmocka_unit_test(test_follows_random_walks_predictive),
        cmocka_unit_test(test_predictive),
        cmocka_unit_test(test_predictive_jolt),
        cmocka_unit_test(test_leaves_view),
        cmocka_unit_test(test_edge_search),
        cmocka_unit_test(test_lost),
        cmocka_unit_test(test_expiry),
        cmocka_unit_test(test_rgb_windows),
        cmocka_unit_test(test_rgb_whole),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
