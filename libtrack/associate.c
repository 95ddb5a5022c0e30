/* libtrack: tracking by detection, lt_tracker_associate() (see
 * lt-tracker.h for the rule): detections checked, clipped and ranked,
 * assigned to the targets in two passes with lt_assigner, matched targets
 * pulled to their detections, new tentative targets, confirmation k of m,
 * and the end of targets that go undetected. */
#include <limits.h>
#include <math.h>

#include "tracker-private.h"

/* A box this many times the frame on a side, or as far from it, is not a
 * detection but garbage. */
#define HUGE_FACTOR 4.0

/* The overlap a detection needs to match a tentative target (step 2). */
#define TENTATIVE_IOU 0.3

int
lt_tracker_detection_check(const lt_tracker_detection *d, int width, int height)
{
    static const char fn[] = "lt_tracker_detection_check";
    const lt_box *b;

    if (!d)
        return lt_fail(LT_ERROR_NULL, "%s: detection is NULL", fn);
    b = &d->box;
    if (!isfinite(b->x) || !isfinite(b->y) || !isfinite(b->w) ||
        !isfinite(b->h))
        return lt_fail(LT_ERROR_RANGE, "%s: box (%g,%g) %gx%g is not finite",
                       fn, b->x, b->y, b->w, b->h);
    if (!(b->w > 0) || !(b->h > 0))
        return lt_fail(LT_ERROR_RANGE, "%s: box %gx%g is empty or negative",
                       fn, b->w, b->h);
    if (b->w > HUGE_FACTOR * width || b->h > HUGE_FACTOR * height ||
        fabs(b->x) > HUGE_FACTOR * width || fabs(b->y) > HUGE_FACTOR * height)
        return lt_fail(LT_ERROR_RANGE, "%s: box (%g,%g) %gx%g is huge for a "
                       "%dx%d frame", fn, b->x, b->y, b->w, b->h, width,
                       height);
    if (b->x + b->w <= 0 || b->y + b->h <= 0 || b->x >= width ||
        b->y >= height)
        return lt_fail(LT_ERROR_RANGE, "%s: box (%g,%g) %gx%g is outside the "
                       "%dx%d frame", fn, b->x, b->y, b->w, b->h, width,
                       height);
    if (!(d->confidence >= 0.0 && d->confidence <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "%s: confidence %g is outside 0..1",
                       fn, d->confidence);
    return LT_OK;
}

static double
centre_x(const lt_box *b)
{
    return b->x + b->w / 2;
}

static double
centre_y(const lt_box *b)
{
    return b->y + b->h / 2;
}

static bool
point_in(const lt_box *b, double x, double y)
{
    return x >= b->x && x < b->x + b->w && y >= b->y && y < b->y + b->h;
}

/* Step 2's cost of target sl and detection d; HUGE_VAL beyond the
 * distance gate. */
static double
pair_cost(const lt_tracker *tr, const lt_slot *sl, const lt_tracker_detection *d)
{
    double r = tr->cfg.search_size / 2 > 0 ? tr->cfg.search_size / 2 : 1;
    /* What of it is in view (its reported box, the extent clipped to the
     * frame) against the detection, clipped too: the extent of a vehicle
     * the edge cuts reaches beyond it. */
    const lt_box *v = &sl->track.box;
    double ex, ey, e, c, iou;

    /* A coasting target's place is a prediction, the less sure the longer
     * it coasts: R grows from R to 2 R over max_coast frames. */
    if (sl->track.coast > 0)
        r *= 1.0 + (double)sl->track.coast /
                       ((double)tr->cfg.max_coast + 1.0);
    ex = centre_x(v) - centre_x(&d->box);
    ey = centre_y(v) - centre_y(&d->box);
    e = sqrt(ex * ex + ey * ey);
    /* A designated target inside the box: below any other target. */
    if (sl->track.designated && point_in(&d->box, sl->track.x, sl->track.y))
        return e / r - 2.0;
    if (e > r)
        return HUGE_VAL;
    iou = lt_box_iou(v, &d->box);
    /* A tentative target is matched, as ByteTrack activates a track, only
     * by a detection that overlaps it (IoU at least TENTATIVE_IOU): the
     * distance gate alone, the same for a vehicle and a speck, lets a
     * detector's recurring small false positive, whose box jumps by its
     * own size between frames, reach k of m. */
    if (sl->track.state == LT_TRACK_TENTATIVE && iou < TENTATIVE_IOU)
        return HUGE_VAL;
    c = 1.0 - iou + e / r;
    return c;
}

/* Whether detection box b, cut by the frame's edge, would leave target
 * sl with its centre judged out of view (lt_tracker_box_centre_out() of
 * the box its known size extends b to). */
static bool
edge_centre_out(const lt_tracker *tr, const lt_slot *sl, const lt_box *b)
{
    lt_box x;

    if (!lt_tracker_box_at_edge(tr, b))
        return false;
    lt_tracker_extend(tr, sl, b, &x);
    return lt_tracker_box_centre_out(tr, sl, &x);
}

/* One pass: the targets not yet matched against the kept detections
 * [from, to) not yet used, gate g; in the second pass (second), only the
 * confirmed targets, and no box that edge_centre_out() refuses.  Sets
 * target_det[k] and det_used for the pairs made, and returns how many. */
static int
pass(lt_tracker *tr, int from, int to, double gate, bool second)
{
    int rows = 0, cols = to - from, pairs;

    if (cols <= 0)
        return 0;
    for (int k = 0; k < tr->count; k++) {
        const lt_slot *sl = &tr->slots[tr->order[k]];

        if (tr->target_det[k] >= 0 ||
            (second && sl->track.state != LT_TRACK_CONFIRMED))
            continue;
        for (int j = 0; j < cols; j++) {
            const lt_tracker_detection *d = &tr->dets[from + j];
            double c = tr->det_used[from + j] ? HUGE_VAL
                                              : pair_cost(tr, sl, d);

            /* The edge rule (a pass over the targets for the scene's usual
             * vehicle) only for pairs within the distance gate. */
            if (second && c < HUGE_VAL && edge_centre_out(tr, sl, &d->box))
                c = HUGE_VAL;
            tr->cost[(size_t)rows * cols + j] = c;
        }
        tr->row_k[rows++] = k;
    }
    if (rows == 0)
        return 0;
    pairs = lt_assigner_solve(tr->assigner, tr->cost, rows, cols, gate,
                              tr->match);
    if (pairs <= 0)
        return 0;
    for (int i = 0; i < rows; i++) {
        if (tr->match[i] < 0)
            continue;
        tr->target_det[tr->row_k[i]] = from + tr->match[i];
        tr->det_used[from + tr->match[i]] = true;
    }
    return pairs;
}

/* Step 4: target sl pulled to detection d; good: its template is cut
 * anew. */
static void
pull(lt_tracker *tr, const lt_image *frame, lt_slot *sl,
     const lt_tracker_detection *d, bool good)
{
    const lt_tracker_config *c = &tr->cfg;
    lt_box e;
    int x, y;
    double w, h;

    /* A vehicle the frame's edge cuts keeps the size it had in view; its
     * centre (the template's) is what of it is in view. */
    lt_tracker_extend(tr, sl, &d->box, &e);
    x = (int)floor(centre_x(&d->box));
    y = (int)floor(centre_y(&d->box));
    w = 0.5 * (sl->box.w + e.w);
    h = 0.5 * (sl->box.h + e.h);

    x = x < 0 ? 0 : x >= frame->width ? frame->width - 1 : x;
    y = y < 0 ? 0 : y >= frame->height ? frame->height - 1 : y;
    /* The displacement over the frame is the detection's, not the
     * search's. */
    lt_tracker_velocity(tr, sl, x, y);
    sl->ex[sl->hh] = centre_x(&e);
    sl->ey[sl->hh] = centre_y(&e);
    if (good) {
        lt_tracker_cut(tr, frame, sl, x, y, &d->box);
    } else {
        sl->ox += x - sl->track.x;
        sl->oy += y - sl->track.y;
    }
    sl->track.x = x;
    sl->track.y = y;
    sl->box.w = w;
    sl->box.h = h;
    sl->box.x = centre_x(&e) - w / 2;
    sl->box.y = centre_y(&e) - h / 2;
    lt_tracker_learn_size(tr, sl, &d->box, &sl->box);
    sl->det_conf = d->confidence;
    sl->track.hits++;
    sl->streak = sl->track.coast == 0 ? sl->streak + 1 : 1;
    sl->track.coast = 0;
    sl->revived = false;
    if (lt_tracker_box_confirms(tr, &d->box))
        sl->whole = true;
    if (sl->track.state == LT_TRACK_TENTATIVE && sl->whole &&
        sl->track.hits >= c->confirm_hits && sl->age <= c->confirm_frames)
        sl->track.state = LT_TRACK_CONFIRMED;
}

/* Step 5: whether detection d's box is already some target's. */
static bool
taken(const lt_tracker *tr, const lt_tracker_detection *d)
{
    for (int k = 0; k < tr->count; k++) {
        const lt_slot *sl = &tr->slots[tr->order[k]];

        if (lt_box_iou(&sl->box, &d->box) > 0.3 ||
            point_in(&d->box, sl->track.x, sl->track.y) ||
            point_in(&sl->box, centre_x(&d->box), centre_y(&d->box)))
            return true;
    }
    return false;
}

/* Whether detection d goes to the first pass (marked: one of the low
 * ones, which never does). */
static bool
first_pass(const lt_tracker *tr, const lt_tracker_detection *d, bool marked)
{
    return !marked && d->confidence >= tr->cfg.high_confidence;
}

int
lt_tracker_associate(lt_tracker *tr, const lt_image *frame,
                     const lt_tracker_detection *dets, int n, lt_assoc_stats *st)
{
    return lt_tracker_associate_split(tr, frame, dets, n, NULL, 0, st);
}

int
lt_tracker_associate_split(lt_tracker *tr, const lt_image *frame,
                           const lt_tracker_detection *dets, int n,
                           const lt_tracker_detection *low, int n_low,
                           lt_assoc_stats *st)
{
    static const char fn[] = "lt_tracker_associate";
    lt_assoc_stats s = { 0, 0, 0, 0, 0, 0, 0, 0 };
    const lt_tracker_config *c;
    int ret, kept = 0, high, count0;
    double least;

    ret = lt_tracker_check_frame(fn, tr, frame);
    if (ret < 0)
        return ret;
    if (n < 0 || n_low < 0)
        return lt_fail(LT_ERROR_SIZE, "%s: n %d or n_low %d is negative", fn,
                       n, n_low);
    if ((n > 0 && !dets) || (n_low > 0 && !low))
        return lt_fail(LT_ERROR_NULL, "%s: dets or low is NULL with n %d, "
                       "n_low %d", fn, n, n_low);
    if (n > INT_MAX - n_low)
        return lt_fail(LT_ERROR_SIZE, "%s: n %d and n_low %d are too many",
                       fn, n, n_low);
    c = &tr->cfg;

    /* 1. Checked, clipped, the most confident capacity kept, those of the
     * first pass before the others, each in order of confidence (insertion
     * into a bounded list: stable).  Index i < n is dets[i], else
     * low[i - n]. */
#define DET(i) ((i) < n ? &dets[(i)] : &low[(i) - n])
    for (int i = 0; i < n + n_low; i++) {
        const lt_tracker_detection *d = DET(i);
        bool first = first_pass(tr, d, i >= n);
        int at;

        if (lt_tracker_detection_check(d, frame->width, frame->height) < 0) {
            s.ignored++;
            continue;
        }
        if (d->confidence < c->low_confidence) {
            s.dropped++;
            continue;
        }
        for (at = kept; at > 0; at--) {
            int p = tr->det_index[at - 1];
            bool pfirst = first_pass(tr, DET(p), p >= n);

            if (pfirst > first ||
                (pfirst == first && DET(p)->confidence >= d->confidence))
                break;
        }
        if (at >= c->capacity) {
            s.dropped++;
            continue;
        }
        if (kept == c->capacity) {
            s.dropped++;
            kept--;
        }
        for (int j = kept; j > at; j--)
            tr->det_index[j] = tr->det_index[j - 1];
        tr->det_index[at] = i;
        kept++;
    }
    high = 0;
    for (int j = 0; j < kept; j++) {
        int i = tr->det_index[j];

        tr->dets[j] = *DET(i);
        lt_box_clip(&tr->dets[j].box, frame->width, frame->height,
                    &tr->dets[j].box);
        tr->det_used[j] = false;
        if (first_pass(tr, &tr->dets[j], i >= n))
            high = j + 1;
    }
#undef DET

    /* 2, 3. Two passes. */
    for (int k = 0; k < tr->count; k++)
        tr->target_det[k] = -1;
    s.matched = pass(tr, 0, high, 1.5, false);
    /* As ByteTrack's, the unsure detections only keep targets confirmed
     * already: matched to tentative ones, a detector's recurring unsure
     * box on something else (a speck, a person, a roof's corner) would
     * reach k of m.  And not a box the frame's edge cuts that would leave
     * the target's centre out of view (edge_centre_out()): that is mostly
     * a vehicle on its way in or out, which is not tracked (the first
     * pass's boxes and the coasting rules decide there), or ground the
     * view cuts; a vehicle sitting at the edge, more than half in view,
     * is kept. */
    s.matched_low = pass(tr, high, kept, 1.0, true);

    /* 4. Pulled; 6. the others coast.  In order, before any target is
     * added or ended, so that target_det[k] still goes with k. */
    for (int k = 0; k < tr->count; k++) {
        lt_slot *sl = &tr->slots[tr->order[k]];
        int j = tr->target_det[k];

        /* A tentative target only ever seen cut by the frame's edge
         * waits, while detected so, for a detection wholly in view: its k
         * of m frames start there.  What stays at the edge (a lawn or a
         * roof the view cuts, which no camera motion brings wholly in) is
         * never confirmed; a vehicle entering is, as soon as it is in. */
        if (!(j >= 0 && sl->track.state == LT_TRACK_TENTATIVE &&
              !sl->whole && !lt_tracker_box_confirms(tr, &tr->dets[j].box)))
            sl->age++;
        if (j >= 0) {
            const lt_tracker_detection *d = &tr->dets[j];

            pull(tr, frame, sl, d,
                 j < high && lt_box_iou(&sl->box, &d->box) >= 0.3);
        } else if (sl->track.hits > 0 || !sl->track.designated) {
            /* A designated target no detection has ever matched is the
             * person's, tracked by its template alone. */
            sl->track.coast++;
        }
    }
    /* The scene's motion, for the targets that leave now and those
     * remembered (lt_tracker_update() moves them with it). */
    lt_tracker_scene_motion(tr);
    count0 = tr->count;
    for (int k = 0; k < tr->count;) {
        lt_slot *sl = &tr->slots[tr->order[k]];
        const lt_track *t = &sl->track;

        /* A partial one, undetected for more frames than k of m
         * allows to miss, ends too. */
        if (t->state == LT_TRACK_TENTATIVE &&
            (t->hits + (c->confirm_frames - sl->age) < c->confirm_hits ||
             (!sl->whole &&
              t->coast > c->confirm_frames - c->confirm_hits))) {
            lt_tracker_end_at(tr, k, LT_END_TENTATIVE);
            continue;
        }
        /* One brought back by a detection that no other follows within
         * the m - k frames a tentative one may miss was not the vehicle
         * that left (a lone false detection there), or the vehicle is
         * not yet back (a glimpse of it at the edge): it is remembered
         * again, and does not coast. */
        if (!t->designated && t->state == LT_TRACK_CONFIRMED &&
            sl->revived && t->coast > c->confirm_frames - c->confirm_hits) {
            lt_tracker_forget_again(tr, k);
            continue;
        }
        if (!t->designated && t->state == LT_TRACK_CONFIRMED &&
            t->coast > c->max_coast) {
            lt_tracker_end_at(tr, k, LT_END_UNDETECTED);
            continue;
        }
        /* Undetected and on its way out; or, at the edge, undetected for
         * more frames than a target may be missed before it is confirmed,
         * and either moving out after m frames in a row that detected it
         * (a vehicle the detector saw steadily and no longer sees has
         * gone; a parked one slides out of a drifting view at a pixel a
         * frame or less, its centre in view for many frames more; one it
         * sees only now and then coasts on) or with its centre judged out
         * of view (lt_tracker_centre_out()). */
        if ((t->coast > 0 && lt_tracker_heading_out(tr, sl)) ||
            (!t->designated && t->state == LT_TRACK_CONFIRMED &&
             t->coast > c->confirm_frames - c->confirm_hits &&
             ((sl->streak >= c->confirm_frames &&
               lt_tracker_leaving_edge(tr, sl)) ||
              lt_tracker_centre_out(tr, sl)))) {
            lt_tracker_end_at(tr, k, LT_END_LEFT_VIEW);
            continue;
        }
        lt_tracker_refresh(tr, sl);
        k++;
    }
    s.ended = count0 - tr->count;

    /* 5. New tentative targets, most confident first, or remembered ones
     * back; none from a box wholly in view that is small beside the
     * scene's usual vehicle (judged by the targets as they were before any
     * of these). */
    least = c->min_relative_size * lt_tracker_usual_long_side(tr);
    for (int j = 0; j < high; j++) {
        const lt_tracker_detection *d = &tr->dets[j];
        lt_slot *sl;
        int x, y, id;

        if (tr->det_used[j] || taken(tr, d))
            continue;
        if ((d->box.w > d->box.h ? d->box.w : d->box.h) < least &&
            !lt_tracker_box_at_edge(tr, &d->box)) {
            s.small++;
            continue;
        }
        if (tr->count >= c->capacity) {
            s.dropped++;
            continue;
        }
        if (lt_tracker_revive(tr, frame, d)) {
            s.revived++;
            continue;
        }
        x = (int)floor(centre_x(&d->box));
        y = (int)floor(centre_y(&d->box));
        x = x >= frame->width ? frame->width - 1 : x;
        y = y >= frame->height ? frame->height - 1 : y;
        id = lt_tracker_reserve_id(tr);
        if (id < 0)
            break;
        lt_tracker_start(tr, frame, x, y, id, &d->box, false);
        sl = &tr->slots[tr->order[tr->count - 1]];
        sl->det_conf = d->confidence;
        /* The vehicles of the first frame with detections were there
         * before the stream began: nothing to confirm them against. */
        if (tr->associated == 0 && sl->whole)
            sl->track.state = LT_TRACK_CONFIRMED;
        lt_tracker_refresh(tr, sl);
        s.started++;
    }
    tr->associated++;
    if (st)
        *st = s;
    return tr->count;
}
