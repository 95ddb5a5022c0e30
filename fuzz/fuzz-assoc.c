/* libFuzzer target: tracking by detection fed random detections (NaN,
 * negative, huge and out-of-frame boxes, confidences outside 0..1, more
 * than the capacity; some given as low ones, second pass only), designated
 * targets anywhere, removals, frames with
 * and without detections, on a small random frame; and lt_assigner on
 * random matrices.  Nothing may crash or read outside the frame (ASan);
 * the tracker must stay consistent: at most capacity targets, distinct
 * ids below the next one, centres inside the frame, boxes clipped to it
 * and confidences in 0..1; the assignment one to one and under the
 * gate. */
#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_DETS 40

static void check_tracker(const lt_tracker *tr, int w, int h, int capacity)
{
    int count = lt_tracker_count(tr), last = 0;

    FZ_CHECK(count >= 0 && count <= capacity, "count %d of %d", count,
             capacity);
    for (int i = 0; i < count; i++) {
        lt_track t;

        FZ_CHECK(lt_tracker_get(tr, i, &t) == 0, "get %d", i);
        /* Oldest first, which is not increasing id order: a designated
         * target may come with an id reserved before others were given. */
        FZ_CHECK(t.id >= 1, "id %d", t.id);
        for (int j = 0; j < i; j++) {
            lt_track u;

            lt_tracker_get(tr, j, &u);
            FZ_CHECK(u.id != t.id, "id %d twice", t.id);
        }
        last = t.id > last ? t.id : last;
        FZ_CHECK(t.x >= 0 && t.x < w && t.y >= 0 && t.y < h,
                 "track %d at (%d,%d) outside %dx%d", t.id, t.x, t.y, w, h);
        FZ_CHECK(t.box.x >= 0 && t.box.y >= 0 && t.box.w > 0 &&
                     t.box.h > 0 && t.box.x + t.box.w <= w &&
                     t.box.y + t.box.h <= h,
                 "track %d box (%g,%g) %gx%g", t.id, t.box.x, t.box.y,
                 t.box.w, t.box.h);
        FZ_CHECK(t.confidence >= 0 && t.confidence <= 1,
                 "track %d confidence %g", t.id, t.confidence);
        FZ_CHECK(t.state == LT_TRACK_TENTATIVE ||
                     t.state == LT_TRACK_CONFIRMED, "state %d", t.state);
    }
    FZ_CHECK(lt_tracker_next_id(tr) > last, "next id %d, last %d",
             lt_tracker_next_id(tr), last);
}

static void fuzz_assigner(fz_reader *r)
{
    lt_assigner *a = NULL;
    double cost[64];
    int match[8], rows = fz_range(r, 0, 8), cols = fz_range(r, 0, 8);
    double gate = fz_double(r, -1, 4);
    unsigned used = 0;
    int pairs;

    if (lt_assigner_new(8, &a) < 0)
        return;
    for (int i = 0; i < rows * cols; i++)
        cost[i] = fz_double(r, -1, 4);
    pairs = lt_assigner_solve(a, cost, rows, cols, gate, match);
    if (pairs >= 0)
        for (int i = 0; i < rows; i++) {
            if (match[i] < 0)
                continue;
            FZ_CHECK(match[i] < cols && !((used >> match[i]) & 1u),
                     "row %d to column %d", i, match[i]);
            used |= 1u << match[i];
            FZ_CHECK(cost[i * cols + match[i]] < gate, "pair above gate");
            pairs--;
        }
    FZ_CHECK(pairs <= 0, "pairs miscounted");
    lt_assigner_free(a);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = { data, size };
    lt_tracker_config cfg;
    lt_tracker *tr = NULL;
    lt_tracker_detection dets[MAX_DETS];
    uint8_t *pixels;
    lt_image img;
    int w, h, steps;

    fuzz_assigner(&r);
    w = fz_range(&r, 1, 96);
    h = fz_range(&r, 1, 64);
    lt_tracker_config_init(&cfg, w, h);
    cfg.template_size = fz_range(&r, 0, 24);
    cfg.search_size = fz_range(&r, 0, 16);
    cfg.capacity = fz_range(&r, 1, 8);
    cfg.confirm_hits = fz_range(&r, 1, 4);
    cfg.confirm_frames = fz_range(&r, 1, 6);
    cfg.max_coast = fz_range(&r, 0, 5);
    cfg.first_id = fz_range(&r, 1, 1000);
    cfg.search_mode = fz_range(&r, 0, 1) ? LT_SEARCH_PREDICTIVE
                                         : LT_SEARCH_FULL;
    cfg.min_relative_size = fz_double(&r, 0, 1);
    if (lt_tracker_new(&cfg, &tr) < 0)
        return 0;
    pixels = malloc((size_t)w * (size_t)h);
    if (!pixels) {
        lt_tracker_free(tr);
        return 0;
    }
    lt_image_init(&img, pixels, w, w, h, LT_FORMAT_GRAY8);
    steps = fz_range(&r, 1, 12);
    for (int k = 0; k < steps; k++) {
        int op = fz_range(&r, 0, 7), n;

        fz_fill(&r, pixels, (size_t)w * (size_t)h);
        for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
            pixels[i] = (uint8_t)(pixels[i] + k * 3);
        FZ_CHECK(lt_tracker_update(tr, &img) >= 0, "update: %s",
                 lt_last_error());
        if (op == 0) {
            lt_box b = { fz_double(&r, -20, 100), fz_double(&r, -20, 70),
                         fz_double(&r, -5, 60), fz_double(&r, -5, 60) };

            lt_tracker_add_target(tr, &img, fz_int(&r, -2, w + 2),
                                  fz_int(&r, -2, h + 2),
                                  fz_range(&r, 0, 3) ? 0 : fz_int(&r, 0, 2000),
                                  fz_range(&r, 0, 1) ? &b : NULL);
        } else if (op == 1) {
            lt_tracker_remove(tr, fz_int(&r, 0, 2000));
        }
        if (op == 2)
            continue; /* a frame without detections */
        n = fz_range(&r, 0, MAX_DETS);
        for (int i = 0; i < n; i++) {
            dets[i].box.x = fz_double(&r, -30, 110);
            dets[i].box.y = fz_double(&r, -30, 80);
            dets[i].box.w = fz_double(&r, -5, 120);
            dets[i].box.h = fz_double(&r, -5, 90);
            dets[i].confidence = fz_double(&r, -0.2, 1.2);
        }
        {
            /* The last n_low of them, half the time, as low ones. */
            int n_low = fz_range(&r, 0, 1) ? fz_range(&r, 0, n) : 0;
            int count0 = lt_tracker_count(tr), next0 = lt_tracker_next_id(tr);
            lt_assoc_stats st;
            int ret = lt_tracker_associate_split(tr, &img, dets, n - n_low,
                                                 dets + (n - n_low), n_low,
                                                 &st);

            FZ_CHECK(ret >= 0, "associate: %s", lt_last_error());
            FZ_CHECK(st.ignored >= 0 && st.dropped >= 0 &&
                         st.ignored + st.matched + st.matched_low <= n,
                     "stats %d %d %d of %d", st.ignored, st.matched,
                     st.matched_low, n);
            /* Low ones never start a target nor bring a remembered one
             * back, nor are judged too small to; one brought back keeps
             * its id. */
            FZ_CHECK(st.revived >= 0 && st.small >= 0 &&
                         st.started + st.revived + st.small <= n - n_low &&
                         lt_tracker_next_id(tr) - next0 == st.started &&
                         ret == count0 + st.started + st.revived - st.ended,
                     "started %d, revived %d and small %d of %d first-pass "
                     "detections, ids %d -> %d, count %d -> %d, ended %d",
                     st.started, st.revived, st.small, n - n_low, next0,
                     lt_tracker_next_id(tr), count0, ret, st.ended);
        }
        check_tracker(tr, w, h, cfg.capacity);
    }
    lt_tracker_free(tr);
    free(pixels);
    return 0;
}
