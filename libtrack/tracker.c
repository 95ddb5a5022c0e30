/* libtrack: the multi-target tracker.  Slots are allocated once, with their
 * templates in two pools; an update searches each active target's window,
 * moves it, abandons it if it left the view (or was lost), and blends the
 * match into its template.  Cost is linear in the number of targets. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>

#include "template-private.h"
#include "tracker-private.h"

typedef lt_slot slot;

void
lt_tracker_config_init(lt_tracker_config *cfg, int width, int height)
{
    if (!cfg)
        return;
    cfg->width = width;
    cfg->height = height;
    cfg->template_size = 0;
    cfg->search_size = 0;
    cfg->alpha = LT_DEFAULT_ALPHA;
    cfg->capacity = 64;
    cfg->max_score = 0;
    cfg->search_mode = LT_SEARCH_PREDICTIVE;
    cfg->first_id = 1;
    cfg->confirm_hits = 3;
    cfg->confirm_frames = 5;
    cfg->max_coast = 30;
    cfg->high_confidence = 0.5;
    cfg->low_confidence = 0.1;
    cfg->memory = 150;
    cfg->min_relative_size = 0.3;
}

int
lt_tracker_frame_limits(const lt_tracker_config *cfg, int *min_width,
                        int *max_width, int *min_height, int *max_height)
{
    int t;

    if (!cfg || !min_width || !max_width || !min_height || !max_height)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_frame_limits: %s is NULL",
                       !cfg ? "cfg" : "an output");
    t = cfg->template_size;
    if (t < 0 || t > 255)
        return lt_fail(LT_ERROR_SIZE, "lt_tracker_frame_limits: template "
                       "size %d is outside 0..255", t);
    *min_width = *min_height = t > 0 ? t : 1;
    *max_width = *max_height = 65536;
    return LT_OK;
}

static int
check_config(const lt_tracker_config *cfg, lt_tracker_config *res)
{
    static const char fn[] = "lt_tracker_new";

    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "%s: cfg is NULL", fn);
    *res = *cfg;
    if (cfg->width < 1 || cfg->height < 1 || cfg->width > 65536 ||
        cfg->height > 65536)
        return lt_fail(LT_ERROR_SIZE, "%s: frame size %dx%d is outside "
                       "1x1..65536x65536", fn, cfg->width, cfg->height);
    if (cfg->template_size == 0)
        res->template_size = lt_default_template_size(cfg->width, cfg->height);
    if (res->template_size < 1 || res->template_size > 255)
        return lt_fail(LT_ERROR_SIZE, "%s: template size %d is outside 1..255",
                       fn, res->template_size);
    if (res->template_size > cfg->width || res->template_size > cfg->height)
        return lt_fail(LT_ERROR_SIZE, "%s: template size %d is larger than "
                       "the %dx%d frame", fn, res->template_size, cfg->width,
                       cfg->height);
    if (cfg->search_size == 0)
        res->search_size = lt_default_search_size(cfg->width, cfg->height);
    if (res->search_size < 0 || res->search_size > 2 * 65536)
        return lt_fail(LT_ERROR_SIZE, "%s: search size %d is outside "
                       "0..131072", fn, res->search_size);
    if (!(cfg->alpha >= 0.0 && cfg->alpha <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "%s: alpha %g is outside [0, 1]", fn,
                       cfg->alpha);
    /* The association's cost matrix is capacity x capacity, and the
     * assigner takes at most 4096 a side: refused here, before anything
     * is allocated. */
    if (cfg->capacity < 1 || cfg->capacity > 4096)
        return lt_fail(LT_ERROR_RANGE, "%s: capacity %d is outside 1..4096",
                       fn, cfg->capacity);
    if (!(cfg->max_score >= 0.0 && cfg->max_score <= 255.0))
        return lt_fail(LT_ERROR_RANGE, "%s: max_score %g is outside [0, 255]",
                       fn, cfg->max_score);
    if (cfg->search_mode != LT_SEARCH_FULL &&
        cfg->search_mode != LT_SEARCH_PREDICTIVE)
        return lt_fail(LT_ERROR_RANGE, "%s: search mode %d is unknown", fn,
                       (int)cfg->search_mode);
    if (cfg->first_id < 1 || cfg->first_id >= INT_MAX)
        return lt_fail(LT_ERROR_RANGE, "%s: first_id %d is outside 1..%d", fn,
                       cfg->first_id, INT_MAX - 1);
    if (cfg->confirm_hits < 1 || cfg->confirm_frames < cfg->confirm_hits ||
        cfg->confirm_frames > 1000)
        return lt_fail(LT_ERROR_RANGE, "%s: confirmation %d of %d frames is "
                       "not 1 <= k <= m <= 1000", fn, cfg->confirm_hits,
                       cfg->confirm_frames);
    if (cfg->max_coast < 0 || cfg->max_coast > 1000000)
        return lt_fail(LT_ERROR_RANGE, "%s: max_coast %d is outside "
                       "0..1000000", fn, cfg->max_coast);
    if (cfg->memory < 0 || cfg->memory > 1000000)
        return lt_fail(LT_ERROR_RANGE, "%s: memory %d is outside "
                       "0..1000000", fn, cfg->memory);
    if (!(cfg->min_relative_size >= 0.0 && cfg->min_relative_size <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "%s: min_relative_size %g is "
                       "outside [0, 1]", fn, cfg->min_relative_size);
    if (!(cfg->low_confidence >= 0.0 &&
          cfg->low_confidence <= cfg->high_confidence &&
          cfg->high_confidence <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "%s: confidences %g and %g are not "
                       "0 <= low <= high <= 1", fn, cfg->low_confidence,
                       cfg->high_confidence);
    return LT_OK;
}

int
lt_tracker_new(const lt_tracker_config *cfg, lt_tracker **out)
{
    lt_tracker_config res;
    lt_tracker *tr;
    size_t nn;
    int ret;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_new: out is NULL");
    *out = NULL;
    ret = check_config(cfg, &res);
    if (ret < 0)
        return ret;

    tr = calloc(1, sizeof *tr);
    if (!tr)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_tracker_new: out of memory");
    tr->cfg = res;
    tr->a_q16 = lt_alpha_q16(res.alpha);
    atomic_init(&tr->next_id, res.first_id);
    /* Templates cut from a vehicle's box: up to 4 N_t a side (the
     * vehicles of lt_default_template_size()'s note span up to about
     * 2.5 N_t), LT_SAD_TEMPLATE_MAX and the frame. */
    tr->max_side = 4 * res.template_size;
    tr->max_side = tr->max_side > LT_SAD_TEMPLATE_MAX ? LT_SAD_TEMPLATE_MAX
                                                     : tr->max_side;
    tr->max_side = tr->max_side < res.template_size ? res.template_size
                                                    : tr->max_side;
    nn = (size_t)tr->max_side * (size_t)tr->max_side;
    tr->slots = calloc((size_t)res.capacity, sizeof *tr->slots);
    tr->order = calloc((size_t)res.capacity, sizeof *tr->order);
    tr->acc_pool = calloc((size_t)res.capacity * nn, sizeof *tr->acc_pool);
    tr->pix_pool = calloc((size_t)res.capacity * nn, 1);
    tr->grey = calloc((size_t)res.width, (size_t)res.height);
    tr->cost = calloc((size_t)res.capacity * (size_t)res.capacity,
                      sizeof *tr->cost);
    tr->match = calloc((size_t)res.capacity, sizeof *tr->match);
    tr->det_index = calloc((size_t)res.capacity, sizeof *tr->det_index);
    tr->dets = calloc((size_t)res.capacity, sizeof *tr->dets);
    tr->det_used = calloc((size_t)res.capacity, sizeof *tr->det_used);
    tr->row_k = calloc((size_t)res.capacity, sizeof *tr->row_k);
    tr->sides = calloc((size_t)res.capacity, sizeof *tr->sides);
    {
        /* An edge search's wholly-inside patches: at most the window's
         * and the frame's side on each axis. */
        size_t side = (size_t)res.search_size / 2 * 2 + 1;
        size_t mw = side < (size_t)res.width ? side : (size_t)res.width;
        size_t mh = side < (size_t)res.height ? side : (size_t)res.height;

        tr->map = calloc(mw * mh, sizeof *tr->map);
    }
    tr->target_det = calloc((size_t)res.capacity, sizeof *tr->target_det);
    if (!tr->slots || !tr->order || !tr->acc_pool || !tr->pix_pool ||
        !tr->grey || !tr->cost || !tr->match || !tr->det_index ||
        !tr->dets || !tr->det_used || !tr->row_k || !tr->target_det ||
        !tr->sides ||
        !tr->map ||
        lt_assigner_new(res.capacity, &tr->assigner) < 0) {
        lt_tracker_free(tr);
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_tracker_new: out of memory for "
                       "%d targets", res.capacity);
    }
    for (int i = 0; i < res.capacity; i++) {
        tr->slots[i].tmpl.size = res.template_size;
        tr->slots[i].tmpl.acc = tr->acc_pool + (size_t)i * nn;
        tr->slots[i].tmpl.pixels = tr->pix_pool + (size_t)i * nn;
    }
    *out = tr;
    return LT_OK;
}

void
lt_tracker_free(lt_tracker *tr)
{
    if (!tr)
        return;
    free(tr->slots);
    free(tr->order);
    free(tr->acc_pool);
    free(tr->pix_pool);
    free(tr->grey);
    free(tr->cost);
    free(tr->match);
    free(tr->det_index);
    free(tr->dets);
    free(tr->det_used);
    free(tr->row_k);
    free(tr->sides);
    free(tr->map);
    free(tr->target_det);
    lt_assigner_free(tr->assigner);
    free(tr);
}

int
lt_tracker_get_config(const lt_tracker *tr, lt_tracker_config *cfg)
{
    if (!tr || !cfg)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_get_config: %s is NULL",
                       tr ? "cfg" : "tracker");
    *cfg = tr->cfg;
    return LT_OK;
}

int
lt_tracker_set_alpha(lt_tracker *tr, double alpha)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_alpha: tracker is NULL");
    if (!(alpha >= 0.0 && alpha <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_alpha: alpha %g is "
                       "outside [0, 1]", alpha);
    tr->cfg.alpha = alpha;
    tr->a_q16 = lt_alpha_q16(alpha);
    return LT_OK;
}

int
lt_tracker_set_max_score(lt_tracker *tr, double max_score)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_max_score: tracker is "
                       "NULL");
    if (!(max_score >= 0.0 && max_score <= 255.0))
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_max_score: %g is "
                       "outside [0, 255]", max_score);
    tr->cfg.max_score = max_score;
    return LT_OK;
}

int
lt_tracker_set_search_mode(lt_tracker *tr, lt_search_mode mode)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_search_mode: tracker is "
                       "NULL");
    if (mode != LT_SEARCH_FULL && mode != LT_SEARCH_PREDICTIVE)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_search_mode: mode %d "
                       "is unknown", (int)mode);
    tr->cfg.search_mode = mode;
    return LT_OK;
}

int
lt_tracker_set_max_coast(lt_tracker *tr, int max_coast)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_max_coast: tracker is "
                       "NULL");
    if (max_coast < 0 || max_coast > 1000000)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_max_coast: %d is "
                       "outside 0..1000000", max_coast);
    tr->cfg.max_coast = max_coast;
    return LT_OK;
}

int
lt_tracker_set_memory(lt_tracker *tr, int memory)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_memory: tracker is "
                       "NULL");
    if (memory < 0 || memory > 1000000)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_memory: %d is "
                       "outside 0..1000000", memory);
    tr->cfg.memory = memory;
    return LT_OK;
}

int
lt_tracker_set_min_relative_size(lt_tracker *tr, double share)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_min_relative_size: "
                       "tracker is NULL");
    if (!(share >= 0.0 && share <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_min_relative_size: "
                       "%g is outside [0, 1]", share);
    tr->cfg.min_relative_size = share;
    return LT_OK;
}

int
lt_tracker_set_end_callback(lt_tracker *tr, lt_end_callback cb,
                            void *user_data)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_end_callback: tracker "
                       "is NULL");
    tr->end_cb = cb;
    tr->end_data = user_data;
    return LT_OK;
}

int
lt_tracker_check_frame(const char *fn, const lt_tracker *tr,
                       const lt_image *frame)
{
    int ret;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "%s: tracker is NULL", fn);
    if (!frame)
        return lt_fail(LT_ERROR_NULL, "%s: frame is NULL", fn);
    ret = lt_check_image(fn, "frame", frame,
                         frame->format == LT_FORMAT_GRAY8 ? LT_FORMAT_GRAY8
                                                          : -1);
    if (ret < 0)
        return ret;
    if (frame->width != tr->cfg.width || frame->height != tr->cfg.height)
        return lt_fail(LT_ERROR_MISMATCH, "%s: frame is %dx%d, the tracker "
                       "was made for %dx%d", fn, frame->width, frame->height,
                       tr->cfg.width, tr->cfg.height);
    return LT_OK;
}

/* The luma of frame inside the rectangle from (x0, y0) to (x1, y1)
 * inclusive, clipped to the frame: frame itself if it is GRAY8, else the
 * tracker's grey copy with that rectangle converted.  Every search and
 * template reads its frame inside such a rectangle only, and a pixel's
 * luma does not depend on which rectangle converted it, so tracking an
 * RGB frame gives exactly what tracking its lt_image_to_gray() would. */
const lt_image *
lt_tracker_luma(lt_tracker *tr, const lt_image *frame, lt_image *view,
                int64_t x0, int64_t y0, int64_t x1, int64_t y1)
{
    if (frame->format == LT_FORMAT_GRAY8)
        return frame;
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < 0 ? 0 : y0;
    x1 = x1 >= frame->width ? frame->width - 1 : x1;
    y1 = y1 >= frame->height ? frame->height - 1 : y1;
    if (x0 <= x1 && y0 <= y1)
        lt_rgb_to_gray_rect(frame, (int)x0, (int)y0, (int)(x1 - x0 + 1),
                            (int)(y1 - y0 + 1), tr->grey, frame->width);
    lt_image_init(view, tr->grey, frame->width, frame->width, frame->height,
                  LT_FORMAT_GRAY8);
    return view;
}

/* The template centre nearest c that keeps an n-wide template in a
 * frame of the given side. */
static int
inwards(int c, int n, int side)
{
    if (c < n / 2)
        return n / 2;
    if (c - n / 2 > side - n)
        return side - n + n / 2;
    return c;
}

void
lt_tracker_cut(lt_tracker *tr, const lt_image *frame, lt_slot *sl, int x,
               int y, const lt_box *box)
{
    int tw = tr->cfg.template_size, th = tw, cx, cy, tx, ty;
    lt_image view;
    const lt_image *grey;

    if (box) {
        int bw = (int)floor(box->w + 0.5), bh = (int)floor(box->h + 0.5);

        if (lt_sad_template_size(bw < 1 ? 1 : bw, bh < 1 ? 1 : bh,
                                 frame->width, frame->height, &tw, &th) < 0)
            tw = th = tr->cfg.template_size;
        tw = tw > tr->max_side ? tr->max_side : tw;
        th = th > tr->max_side ? tr->max_side : th;
    }
    sl->tw = tw;
    sl->th = th;
    cx = inwards(x, tw, frame->width);
    cy = inwards(y, th, frame->height);
    tx = cx - tw / 2;
    ty = cy - th / 2;
    grey = lt_tracker_luma(tr, frame, &view, tx, ty, tx + tw - 1,
                           ty + th - 1);
    lt_template_set_rect(sl->tmpl.acc, sl->tmpl.pixels, tw, th,
                         grey->data + (ptrdiff_t)ty * grey->stride + tx,
                         grey->stride);
    sl->ox = x - cx;
    sl->oy = y - cy;
    sl->recent = 0;
}

/* The detection a velocity is measured from (sl->hn >= 2): the oldest
 * within LT_VELOCITY_FRAMES frames of the newest, else the one before the
 * newest: the displacement over a few frames, not one (a box's edges
 * jitter by a pixel, which over one frame is a pixel a frame of velocity,
 * and 30 pixels after max_coast frames). */
static int
velocity_base(const lt_slot *sl)
{
    int old = (sl->hh + LT_VELOCITY_DETECTIONS - 1) % LT_VELOCITY_DETECTIONS;

    for (int k = 2; k <= sl->hn; k++) {
        int i = (sl->hh + LT_VELOCITY_DETECTIONS - (k - 1)) %
                LT_VELOCITY_DETECTIONS;

        if (sl->hf[sl->hh] - sl->hf[i] > LT_VELOCITY_FRAMES)
            break;
        old = i;
    }
    return old;
}

void
lt_tracker_velocity(const lt_tracker *tr, lt_slot *sl, double x, double y)
{
    int old;

    sl->hh = sl->hn == 0 ? 0 : (sl->hh + 1) % LT_VELOCITY_DETECTIONS;
    sl->hx[sl->hh] = sl->ex[sl->hh] = x;
    sl->hy[sl->hh] = sl->ey[sl->hh] = y;
    sl->hf[sl->hh] = tr->frame;
    if (sl->hn < LT_VELOCITY_DETECTIONS)
        sl->hn++;
    if (sl->hn < 2)
        return;
    old = velocity_base(sl);
    if (tr->frame > sl->hf[old]) {
        sl->fvx = (x - sl->hx[old]) / (double)(tr->frame - sl->hf[old]);
        sl->fvy = (y - sl->hy[old]) / (double)(tr->frame - sl->hf[old]);
    }
}

/* The sides of the frame within a pixel of which box b ends, on one axis:
 * lo (west, north) and hi (east, south). */
static void
cut_sides(double b0, double bn, int side, bool *lo, bool *hi)
{
    *lo = b0 < 1.0;
    *hi = b0 + bn > side - 1.0;
}

bool
lt_tracker_box_at_edge(const lt_tracker *tr, const lt_box *b)
{
    bool w, e, n, s;

    /* Within a pixel of the edge: detectors' boxes of a vehicle cut by
     * the edge end on its last pixel or one beyond. */
    cut_sides(b->x, b->w, tr->cfg.width, &w, &e);
    cut_sides(b->y, b->h, tr->cfg.height, &n, &s);
    return w || e || n || s;
}

bool
lt_tracker_leaving_edge(const lt_tracker *tr, const lt_slot *sl)
{
    const lt_box *b = &sl->box;
    bool w, e, n, s;

    cut_sides(b->x, b->w, tr->cfg.width, &w, &e);
    cut_sides(b->y, b->h, tr->cfg.height, &n, &s);
    return (w && sl->fvx < 0) || (n && sl->fvy < 0) || (e && sl->fvx > 0) ||
           (s && sl->fvy > 0);
}

/* Whether, across one axis that the edge cuts (visible: what of the box is
 * in view on it; other: its size on the other axis, other_cut: cut there
 * too), a vehicle of the scene's usual long and short sides would have its
 * centre out of view: lying along the axis when the other side is nearer
 * the short one. */
static bool
centre_out_axis(double visible, double other, bool other_cut, double lng,
                double shrt)
{
    double full = !other_cut && other < 0.5 * (lng + shrt) ? lng : shrt;

    return visible < 0.5 * full;
}

bool
lt_tracker_centre_out(const lt_tracker *tr, const lt_slot *sl)
{
    return lt_tracker_box_centre_out(tr, sl, &sl->box);
}

bool
lt_tracker_box_centre_out(const lt_tracker *tr, const lt_slot *sl,
                          const lt_box *b)
{
    bool w, e, n, s, cx, cy;
    double lng = 0, shrt = 0;
    int sized = 0;

    cut_sides(b->x, b->w, tr->cfg.width, &w, &e);
    cut_sides(b->y, b->h, tr->cfg.height, &n, &s);
    cx = (w || e) && !sl->sized_w;
    cy = (n || s) && !sl->sized_h;
    /* Its size known: its extent's centre says. */
    if ((w || e) && sl->sized_w &&
        (b->x + 0.5 * b->w < 0 || b->x + 0.5 * b->w >= tr->cfg.width))
        return true;
    if ((n || s) && sl->sized_h &&
        (b->y + 0.5 * b->h < 0 || b->y + 0.5 * b->h >= tr->cfg.height))
        return true;
    if (!cx && !cy)
        return false;
    /* The scene's usual vehicle: the mean sides of the confirmed targets
     * whose whole size is known. */
    for (int k = 0; k < tr->count; k++) {
        const lt_slot *o = &tr->slots[tr->order[k]];

        if (o == sl || !o->sized_w || !o->sized_h ||
            o->track.state != LT_TRACK_CONFIRMED)
            continue;
        lng += o->full_w > o->full_h ? o->full_w : o->full_h;
        shrt += o->full_w > o->full_h ? o->full_h : o->full_w;
        sized++;
    }
    if (sized < 2)
        return false;
    lng /= sized;
    shrt /= sized;
    return (cx && centre_out_axis(b->w, b->h, n || s, lng, shrt)) ||
           (cy && centre_out_axis(b->h, b->w, w || e, lng, shrt));
}

static int
compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return (x > y) - (x < y);
}

/* The median of the n values of v (sorted). */
static double
median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, compare_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Of a target detected two or more times, on axis 0 (x) or 1 (y): its
 * extent's step from the detection before its last, per frame. */
static double
extent_step(const lt_slot *o, int axis)
{
    int p = (o->hh + LT_VELOCITY_DETECTIONS - 1) % LT_VELOCITY_DETECTIONS;
    double dt = (double)(o->hf[o->hh] - o->hf[p]);

    if (!(dt > 0))
        return 0.0;
    return (axis == 0 ? o->ex[o->hh] - o->ex[p] : o->ey[o->hh] - o->ey[p]) /
           dt;
}

/* Whether o was matched on this frame after an earlier detection, and
 * measures the scene. */
static bool
measures_scene(const lt_tracker *tr, const lt_slot *o)
{
    return o->track.state == LT_TRACK_CONFIRMED && o->track.coast == 0 &&
           !o->track.designated && o->hn >= 2 && o->hf[o->hh] == tr->frame;
}

void
lt_tracker_scene_motion(lt_tracker *tr)
{
    int n = 0;

    for (int axis = 0; axis < 2; axis++) {
        n = 0;
        for (int k = 0; k < tr->count; k++) {
            const lt_slot *o = &tr->slots[tr->order[k]];

            if (measures_scene(tr, o))
                tr->sides[n++] = extent_step(o, axis);
        }
        *(axis == 0 ? &tr->gvx : &tr->gvy) = n < 3 ? 0.0
                                                  : median(tr->sides, n);
    }
    if (n < 3)
        return;
    /* Each one wholly in view: its motion against the scene's. */
    for (int k = 0; k < tr->count; k++) {
        lt_slot *o = &tr->slots[tr->order[k]];
        double rx, ry;

        if (!measures_scene(tr, o) || lt_tracker_box_at_edge(tr, &o->box))
            continue;
        rx = extent_step(o, 0) - tr->gvx;
        ry = extent_step(o, 1) - tr->gvy;
        if (o->rn == 0) {
            o->rvx = rx;
            o->rvy = ry;
        } else {
            o->rvx += LT_RELATIVE_RATE * (rx - o->rvx);
            o->rvy += LT_RELATIVE_RATE * (ry - o->rvy);
        }
        if (o->rn < LT_VELOCITY_DETECTIONS)
            o->rn++;
    }
}

double
lt_tracker_usual_long_side(lt_tracker *tr)
{
    int n = 0;

    for (int k = 0; k < tr->count; k++) {
        const lt_slot *o = &tr->slots[tr->order[k]];

        if (!o->sized_w || !o->sized_h ||
            o->track.state != LT_TRACK_CONFIRMED)
            continue;
        tr->sides[n++] = o->full_w > o->full_h ? o->full_w : o->full_h;
    }
    if (n < 2) {
        /* Fewer than two known: the extents of all the confirmed targets,
         * a vehicle the edge cuts being at least as long as its part in
         * view, so that the estimate can only be short. */
        n = 0;
        for (int k = 0; k < tr->count; k++) {
            const lt_slot *o = &tr->slots[tr->order[k]];
            const lt_box *e = &o->track.extent;

            if (o->track.state != LT_TRACK_CONFIRMED)
                continue;
            tr->sides[n++] = e->w > e->h ? e->w : e->h;
        }
    }
    if (n < 2)
        return 0.0;
    qsort(tr->sides, (size_t)n, sizeof *tr->sides, compare_double);
    return tr->sides[(n - 1) / 2];
}

/* One axis of lt_tracker_extend(). */
static void
extend_axis(double d0, double dn, int side, bool sized, double full,
            double *o0, double *on)
{
    bool lo, hi;

    *o0 = d0;
    *on = dn;
    cut_sides(d0, dn, side, &lo, &hi);
    if (!sized || lo == hi || !(dn < full))
        return;
    *on = full;
    if (lo)
        *o0 = d0 + dn - full;
}

void
lt_tracker_extend(const lt_tracker *tr, const lt_slot *sl, const lt_box *d,
                  lt_box *out)
{
    extend_axis(d->x, d->w, tr->cfg.width, sl->sized_w, sl->full_w, &out->x,
                &out->w);
    extend_axis(d->y, d->h, tr->cfg.height, sl->sized_h, sl->full_h,
                &out->y, &out->h);
}

void
lt_tracker_learn_size(const lt_tracker *tr, lt_slot *sl, const lt_box *d,
                      const lt_box *b)
{
    bool lo, hi;

    cut_sides(d->x, d->w, tr->cfg.width, &lo, &hi);
    if (!lo && !hi) {
        sl->full_w = b->w;
        sl->sized_w = true;
    }
    cut_sides(d->y, d->h, tr->cfg.height, &lo, &hi);
    if (!lo && !hi) {
        sl->full_h = b->h;
        sl->sized_h = true;
    }
}

bool
lt_tracker_box_confirms(const lt_tracker *tr, const lt_box *b)
{
    return !lt_tracker_box_at_edge(tr, b) ||
           (b->w <= tr->max_side && b->h <= tr->max_side);
}

void
lt_tracker_refresh(const lt_tracker *tr, lt_slot *sl)
{
    lt_track *t = &sl->track;
    double s = 1.0 - t->score / 32.0, c;

    t->extent = sl->box;
    if (lt_box_clip(&sl->box, tr->cfg.width, tr->cfg.height, &t->box) == 0) {
        /* Nothing of the box is in view: the centre's pixel stands in. */
        t->box.x = t->x;
        t->box.y = t->y;
        t->box.w = t->box.h = 1;
    }
    c = sl->det_conf *
        (1.0 - (double)t->coast / ((double)tr->cfg.max_coast + 1.0));
    s = s < 0 ? 0 : s;
    c = c < 0 ? 0 : c;
    t->confidence = s * c;
}

static void forget_slot(lt_tracker *tr, slot *sl, lt_end_reason reason);

int
lt_tracker_start(lt_tracker *tr, const lt_image *frame, int x, int y, int id,
                 const lt_box *box, bool designated)
{
    int n = tr->cfg.template_size, s;
    slot *sl;

    /* A free slot; else (count < capacity) one is remembered: the one
     * that left first ends. */
    for (s = 0; s < tr->cfg.capacity && tr->slots[s].active; s++)
        ;
    if (s == tr->cfg.capacity) {
        int old = -1;

        for (int i = 0; i < tr->cfg.capacity; i++)
            if (tr->slots[i].departed &&
                (old < 0 ||
                 tr->slots[i].departed_at < tr->slots[old].departed_at))
                old = i;
        s = old;
        forget_slot(tr, &tr->slots[s], LT_END_LEFT_VIEW);
    }
    sl = &tr->slots[s];
    sl->active = true;
    sl->track.id = id;
    sl->track.x = x;
    sl->track.y = y;
    sl->track.vx = 0;
    sl->track.vy = 0;
    sl->track.sad = 0;
    sl->track.score = 0;
    sl->track.first_frame = tr->frame;
    sl->track.frames = 0;
    sl->track.unconfirmed = 0;
    sl->track.candidates = 0;
    sl->track.state = designated ? LT_TRACK_CONFIRMED : LT_TRACK_TENTATIVE;
    sl->track.designated = designated;
    sl->track.hits = designated ? 0 : 1;
    sl->track.coast = 0;
    sl->track.user = NULL;
    sl->revived = false;
    sl->expiry = 0;
    sl->fvx = sl->fvy = 0;
    sl->hn = sl->hh = 0;
    sl->rn = 0;
    sl->rvx = sl->rvy = 0;
    sl->streak = designated ? 0 : 1;
    if (!designated)
        lt_tracker_velocity(tr, sl, x, y);
    sl->det_conf = 1.0;
    sl->whole = designated || !box || lt_tracker_box_confirms(tr, box);
    /* A partial start does not open the k of m window (associate.c). */
    sl->age = designated || !sl->whole ? 0 : 1;
    if (!designated && sl->whole && sl->track.hits >= tr->cfg.confirm_hits)
        sl->track.state = LT_TRACK_CONFIRMED;
    sl->sized_w = sl->sized_h = false;
    if (box) {
        sl->box = *box;
        lt_tracker_learn_size(tr, sl, box, box);
    } else {
        sl->box.x = x - n / 2;
        sl->box.y = y - n / 2;
        sl->box.w = sl->box.h = n;
    }
    lt_tracker_cut(tr, frame, sl, x, y, designated ? NULL : box);
    lt_tracker_refresh(tr, sl);
    tr->order[tr->count++] = s;
    return id;
}

/* A new id, or LT_ERROR_FULL. */
static int
take_id(lt_tracker *tr, const char *fn)
{
    int id = atomic_load(&tr->next_id);

    do {
        if (id >= INT_MAX)
            return lt_fail(LT_ERROR_FULL, "%s: target ids are exhausted", fn);
    } while (!atomic_compare_exchange_weak(&tr->next_id, &id, id + 1));
    return id;
}

int
lt_tracker_reserve_id(lt_tracker *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_reserve_id: tracker is "
                       "NULL");
    return take_id(tr, "lt_tracker_reserve_id");
}

int
lt_tracker_next_id(const lt_tracker *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_next_id: tracker is NULL");
    return atomic_load(&((lt_tracker *)tr)->next_id);
}

int
lt_tracker_add(lt_tracker *tr, const lt_image *frame, int x, int y)
{
    int ret, n, id;

    ret = lt_tracker_check_frame(__func__, tr, frame);
    if (ret < 0)
        return ret;
    n = tr->cfg.template_size;
    /* Checked before the subtraction, which x = INT_MIN would overflow. */
    if (x < n / 2 || y < n / 2 || x - n / 2 > frame->width - n ||
        y - n / 2 > frame->height - n)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_add: a %dx%d template "
                       "centred on (%d,%d) does not fit in the %dx%d frame",
                       n, n, x, y, frame->width, frame->height);
    if (tr->count >= tr->cfg.capacity)
        return lt_fail(LT_ERROR_FULL, "lt_tracker_add: all %d target slots "
                       "are in use", tr->cfg.capacity);
    id = take_id(tr, "lt_tracker_add");
    if (id < 0)
        return id;
    return lt_tracker_start(tr, frame, x, y, id, NULL, true);
}

static int find(const lt_tracker *tr, int id);

int
lt_tracker_add_target(lt_tracker *tr, const lt_image *frame, int x, int y,
                      int id, const lt_box *box)
{
    static const char fn[] = "lt_tracker_add_target";
    lt_box clipped;
    int ret;

    ret = lt_tracker_check_frame(fn, tr, frame);
    if (ret < 0)
        return ret;
    if (x < 0 || y < 0 || x >= frame->width || y >= frame->height)
        return lt_fail(LT_ERROR_RANGE, "%s: (%d,%d) is outside the %dx%d "
                       "frame", fn, x, y, frame->width, frame->height);
    if (box && lt_box_clip(box, frame->width, frame->height, &clipped) != 1)
        return lt_fail(LT_ERROR_RANGE, "%s: box %gx%g at (%g,%g) is not in "
                       "the frame", fn, box->w, box->h, box->x, box->y);
    if (id != 0 && (id < 1 || id >= atomic_load(&tr->next_id) ||
                    find(tr, id) >= 0))
        return lt_fail(LT_ERROR_RANGE, "%s: id %d was not reserved, or is "
                       "in use", fn, id);
    if (tr->count >= tr->cfg.capacity)
        return lt_fail(LT_ERROR_FULL, "%s: all %d target slots are in use",
                       fn, tr->cfg.capacity);
    if (id == 0) {
        id = take_id(tr, fn);
        if (id < 0)
            return id;
    }
    return lt_tracker_start(tr, frame, x, y, id, box ? &clipped : NULL,
                            true);
}

int
lt_tracker_set_user(lt_tracker *tr, int id, void *user)
{
    int k;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_user: tracker is NULL");
    k = find(tr, id);
    if (k < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_set_user: no target "
                       "has id %d", id);
    tr->slots[tr->order[k]].track.user = user;
    return LT_OK;
}

/* A remembered slot ends for good. */
static void
forget_slot(lt_tracker *tr, slot *sl, lt_end_reason reason)
{
    sl->departed = false;
    sl->active = false;
    if (tr->end_cb)
        tr->end_cb(&sl->track, reason, tr->end_data);
}

/* Whether slot sl, leaving, moves as the scene does: measured against the
 * scene on LT_VELOCITY_DETECTIONS frames or more while wholly in view, its
 * mean motion relative to it within LT_MEMORY_SPEED (a vehicle parked or
 * queued that the camera's drift takes out of view). */
static bool
moves_with_scene(const slot *sl)
{
    return sl->rn >= LT_VELOCITY_DETECTIONS &&
           sl->rvx * sl->rvx + sl->rvy * sl->rvy <=
               LT_MEMORY_SPEED * LT_MEMORY_SPEED;
}

void
lt_tracker_end_at(lt_tracker *tr, int k, lt_end_reason reason)
{
    slot *sl = &tr->slots[tr->order[k]];

    for (int i = k + 1; i < tr->count; i++)
        tr->order[i - 1] = tr->order[i];
    tr->count--;
    if (reason == LT_END_LEFT_VIEW && tr->cfg.memory > 0 &&
        !sl->track.designated && sl->track.state == LT_TRACK_CONFIRMED &&
        (sl->fvx * sl->fvx + sl->fvy * sl->fvy <=
             LT_MEMORY_SPEED * LT_MEMORY_SPEED ||
         moves_with_scene(sl))) {
        sl->departed = true;
        sl->departed_at = tr->frame;
        sl->mx = sl->my = 0;
        return;
    }
    sl->active = false;
    if (tr->end_cb)
        tr->end_cb(&sl->track, reason, tr->end_data);
}

void
lt_tracker_forget_again(lt_tracker *tr, int k)
{
    slot *sl = &tr->slots[tr->order[k]];

    for (int i = k + 1; i < tr->count; i++)
        tr->order[i - 1] = tr->order[i];
    tr->count--;
    sl->departed = true;
    sl->revived = false;
    /* Moved with the scene from its extent now; its memory still runs
     * from when it first left. */
    sl->mx = sl->my = 0;
}

/* Ends the remembered targets whose memory has passed (LT_END_LEFT_VIEW),
 * or, all, every one (LT_END_REMOVED). */
static void
forget(lt_tracker *tr, bool all)
{
    for (int i = 0; i < tr->cfg.capacity; i++) {
        slot *sl = &tr->slots[i];

        if (sl->departed &&
            (all || tr->frame - sl->departed_at > tr->cfg.memory))
            forget_slot(tr, sl, all ? LT_END_REMOVED : LT_END_LEFT_VIEW);
    }
}

lt_slot *
lt_tracker_revive(lt_tracker *tr, const lt_image *frame,
                  const lt_tracker_detection *d)
{
    const lt_box *b = &d->box;
    double bx = b->x + b->w / 2, by = b->y + b->h / 2, near = HUGE_VAL;
    slot *sl = NULL;
    int x, y;

    for (int i = 0; i < tr->cfg.capacity; i++) {
        slot *c = &tr->slots[i];
        /* Its extent as it was last reported, moved with the scene since
         * it left (in view or not), against the detection laid out to
         * its known size where the edge cuts it: the whole vehicle's
         * place against the whole vehicle's. */
        lt_box m = { c->track.extent.x + c->mx, c->track.extent.y + c->my,
                     c->track.extent.w, c->track.extent.h }, w;
        double dx, dy, e, r, q;

        if (!c->departed)
            continue;
        lt_tracker_extend(tr, c, b, &w);
        dx = m.x + m.w / 2 - (w.x + w.w / 2);
        dy = m.y + m.h / 2 - (w.y + w.h / 2);
        e = sqrt(dx * dx + dy * dy);
        /* The distance it may have come back at grows from 0 to half its
         * length over max_coast + 1 frames. */
        q = (double)(tr->frame - c->departed_at) /
            ((double)tr->cfg.max_coast + 1.0);
        r = 0.5 * (c->box.w > c->box.h ? c->box.w : c->box.h) *
            (q < 1 ? q : 1);
        if ((e <= r || lt_box_iou(&m, &w) >= 0.3) && e < near) {
            near = e;
            sl = c;
        }
    }
    if (!sl)
        return NULL;
    x = (int)floor(bx);
    y = (int)floor(by);
    x = x < 0 ? 0 : x >= frame->width ? frame->width - 1 : x;
    y = y < 0 ? 0 : y >= frame->height ? frame->height - 1 : y;
    sl->departed = false;
    /* Its velocity starts again from this detection. */
    sl->hn = sl->hh = 0;
    sl->fvx = sl->fvy = 0;
    lt_tracker_velocity(tr, sl, x, y);
    sl->track.x = x;
    sl->track.y = y;
    sl->box = *b;
    lt_tracker_cut(tr, frame, sl, x, y, b);
    lt_tracker_learn_size(tr, sl, b, b);
    sl->det_conf = d->confidence;
    sl->track.coast = 0;
    sl->track.hits++;
    sl->streak = 1;
    sl->revived = true;
    if (lt_tracker_box_confirms(tr, b))
        sl->whole = true;
    tr->order[tr->count++] = (int)(sl - tr->slots);
    lt_tracker_refresh(tr, sl);
    return sl;
}

static int
find(const lt_tracker *tr, int id)
{
    for (int k = 0; k < tr->count; k++)
        if (tr->slots[tr->order[k]].track.id == id)
            return k;
    return -1;
}

int
lt_tracker_set_expiry(lt_tracker *tr, int id, int frames)
{
    int k;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_set_expiry: tracker is "
                       "NULL");
    if (frames < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_set_expiry: frames %d is "
                       "negative", frames);
    k = find(tr, id);
    if (k < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_set_expiry: no target "
                       "has id %d", id);
    tr->slots[tr->order[k]].expiry = frames;
    tr->slots[tr->order[k]].track.unconfirmed = 0;
    return LT_OK;
}

int
lt_tracker_confirm(lt_tracker *tr, int id)
{
    int k;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_confirm: tracker is NULL");
    k = find(tr, id);
    if (k < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_confirm: no target has "
                       "id %d", id);
    tr->slots[tr->order[k]].track.unconfirmed = 0;
    return LT_OK;
}

const char *
lt_end_reason_name(lt_end_reason reason)
{
    static const char *const names[] = {
        [LT_END_REMOVED] = "removed",
        [LT_END_LEFT_VIEW] = "left the view",
        [LT_END_LOST] = "lost",
        [LT_END_UNCONFIRMED] = "unconfirmed",
        [LT_END_TENTATIVE] = "not confirmed",
        [LT_END_UNDETECTED] = "not detected",
    };

    if ((unsigned)reason >= sizeof names / sizeof names[0])
        return NULL;
    return names[reason];
}

int
lt_tracker_remove(lt_tracker *tr, int id)
{
    int k;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_remove: tracker is NULL");
    k = find(tr, id);
    if (k < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_remove: no target has "
                       "id %d", id);
    lt_tracker_end_at(tr, k, LT_END_REMOVED);
    return LT_OK;
}

int
lt_tracker_clear(lt_tracker *tr)
{
    int n;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_clear: tracker is NULL");
    n = tr->count;
    while (tr->count > 0)
        lt_tracker_end_at(tr, tr->count - 1, LT_END_REMOVED);
    forget(tr, true);
    return n;
}

int
lt_tracker_find_nearest(const lt_tracker *tr, int x, int y, int max_dist)
{
    int best = LT_ERROR_NOT_FOUND;
    int64_t best_d2 = INT64_MAX, lim;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_find_nearest: tracker is "
                       "NULL");
    lim = max_dist < 0 ? INT64_MAX : (int64_t)max_dist * max_dist;
    for (int k = 0; k < tr->count; k++) {
        const lt_track *t = &tr->slots[tr->order[k]].track;
        int64_t dx = (int64_t)t->x - x, dy = (int64_t)t->y - y;
        int64_t d2 = dx * dx + dy * dy;

        /* Strictly nearer wins, so among equals the oldest target does. */
        if (d2 <= lim && d2 < best_d2) {
            best_d2 = d2;
            best = t->id;
        }
    }
    if (best < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_find_nearest: no "
                       "target within %d of (%d,%d)", max_dist, x, y);
    return best;
}

/* A match as good as the target's recent ones (lt-tracker.h). */
static bool
usual(const slot *sl, uint32_t sad)
{
    return (uint64_t)sad * 8 <= 2 * sl->recent +
                                    16 * (uint64_t)sl->tw * (uint64_t)sl->th;
}

/* LT_SEARCH_PREDICTIVE's test of its small window's match (lt-tracker.h):
 * within a quarter more than the target's usual SAD and one grey level a
 * pixel, SAD * 32 <= 5 * E + 32 * N_t^2 (tighter than usual()).  On a
 * uniformly painted vehicle a camera jolt leaves the small window on the
 * vehicle's body, where the template matches nearly as well as usual()
 * allows, off the vehicle's features; the full search then finds them. */
static bool
close_to_usual(const slot *sl, uint32_t sad)
{
    return (uint64_t)sad * 32 <= 5 * sl->recent +
                                     32 * (uint64_t)sl->tw * (uint64_t)sl->th;
}

/* LT_SEARCH_PREDICTIVE's small search (see lt-tracker.h) around the
 * template centre (tcx, tcy) moved by the last displacement, its patches
 * added to *candidates.  true, with *grey and *m set, if its match is
 * kept. */
static bool
predicted(lt_tracker *tr, const lt_image *frame, const slot *sl, int tcx,
          int tcy, bool whole, lt_image *view, const lt_image **grey,
          lt_match *m, int *candidates)
{
    int tw = sl->tw, th = sl->th, hw = tw / 2, hh = th / 2;
    int rs = tr->cfg.search_size / 8 < 4 ? 4 : tr->cfg.search_size / 8;
    int64_t cx = (int64_t)tcx + sl->track.vx;
    int64_t cy = (int64_t)tcy + sl->track.vy;
    const lt_image *g;

    /* No patch of the small window inside the frame: a full search. */
    if (cx - hw + rs < 0 || cy - hh + rs < 0 ||
        cx - hw - rs > frame->width - tw || cy - hh - rs > frame->height - th)
        return false;
    g = whole ? view
              : lt_tracker_luma(tr, frame, view, cx - hw - rs, cy - hh - rs,
                                cx - hw + rs + tw - 1, cy - hh + rs + th - 1);
    if (lt_sad_search_rect(g, sl->tmpl.pixels, tw, tw, th, (int)cx, (int)cy,
                           2 * rs, 2 * rs, m) < 0)
        return false;
    *candidates += m->candidates;
    if (m->dx <= -rs || m->dx >= rs || m->dy <= -rs || m->dy >= rs ||
        !close_to_usual(sl, m->sad))
        return false;
    *grey = g;
    return true;
}

/* The best of an edge search so far (search_clipped()). */
typedef struct {
    bool found;
    uint64_t sad, count;
    int64_t d2;
    int dx, dy;
    int candidates;
} clipped_best;

/* Offers the position (dx, dy), whose overlap of count pixels has the
 * given SAD: it wins if its mean absolute difference is smaller (compared
 * exactly), then if it is nearer the centre, then if its dy, then its dx,
 * is smaller.  A total order: the winner does not depend on the order the
 * positions are offered in. */
static void
offer(clipped_best *b, uint64_t sad, uint64_t count, int dx, int dy)
{
    int64_t d2 = (int64_t)dx * dx + (int64_t)dy * dy;

    b->candidates++;
    if (b->found) {
        uint64_t mine = sad * b->count, theirs = b->sad * count;

        if (mine > theirs ||
            (mine == theirs &&
             (d2 > b->d2 ||
              (d2 == b->d2 && (dy > b->dy || (dy == b->dy && dx > b->dx))))))
            return;
    }
    b->found = true;
    b->sad = sad;
    b->count = count;
    b->d2 = d2;
    b->dx = dx;
    b->dy = dy;
}

/* The overlap with the frame's [0, side) of a template side n wide whose
 * first pixel is at t: its pixels [*lo, *hi) of the template. */
static void
overlap(int64_t t, int n, int side, int64_t *lo, int64_t *hi)
{
    *lo = t < 0 ? -t : 0;
    *hi = t + n > side ? side - t : n;
}

/* The search of a window that crosses the frame's edge (see Edges in
 * lt-tracker.h): template centres (cx + dx, cy + dy), |dx|, |dy| <= r,
 * where at least ceil(n / 2) of the template's columns and rows are in the
 * frame, compared over that overlap only; the least mean absolute
 * difference wins (compared exactly, as sad_a * count_b < sad_b *
 * count_a), ties to the offset nearest the centre, then the smaller dy,
 * then the smaller dx.  m->sad is the winner's SAD scaled to n * n pixels
 * (rounded down).  The one place that compares a template partly outside
 * the frame; false if no position has enough overlap.
 *
 * The offsets whose patch is wholly in the frame, [fx0, fx1] x [fy0, fy1],
 * go to lt_sad_map_rect() (the SIMD kernels) all at once; then, through
 * map again, each column offset cut by a side edge over those rows (its
 * overlap, the same for all of them, as a template of its own), each row
 * offset cut by the top or bottom edge over those columns, and the corner
 * offsets one by one. */
static bool
search_clipped(const lt_image *g, const uint8_t *tmpl, int tw, int th, int cx,
               int cy, int r, uint32_t *map, lt_match *m)
{
    int need_w = (tw + 1) / 2, need_h = (th + 1) / 2;
    clipped_best b = { false, 0, 0, 0, 0, 0, 0 };
    int64_t fx0 = (int64_t)tw / 2 - cx;
    int64_t fx1 = (int64_t)g->width - tw + tw / 2 - cx;
    int64_t fy0 = (int64_t)th / 2 - cy;
    int64_t fy1 = (int64_t)g->height - th + th / 2 - cy;
    int64_t x0, x1, y0, y1;

    fx0 = fx0 < -r ? -r : fx0;
    fy0 = fy0 < -r ? -r : fy0;
    fx1 = fx1 > r ? r : fx1;
    fy1 = fy1 > r ? r : fy1;
    /* At most the window's and the frame's side on each axis: what map
     * holds, and so also one column or row of them. */
    if (fx0 <= fx1 && fy0 <= fy1) {
        int cols = (int)(fx1 - fx0 + 1), rows = (int)(fy1 - fy0 + 1);

        if (lt_sad_map_rect(g, tmpl, tw, tw, th, (int)(cx + fx0 - tw / 2),
                            (int)(cy + fy0 - th / 2), cols, rows, map,
                            cols) == LT_OK)
            for (int j = 0; j < rows; j++)
                for (int i = 0; i < cols; i++)
                    offer(&b, map[j * cols + i], (uint64_t)tw * th,
                          (int)fx0 + i, (int)fy0 + j);
        else
            fx0 = fx1 + 1; /* cannot happen: those patches are inside */
    }
    for (int dx = -r; dx <= r; dx++) {
        int64_t tx = (int64_t)cx + dx - tw / 2;

        if (dx >= fx0 && dx <= fx1)
            continue;
        overlap(tx, tw, g->width, &x0, &x1);
        if (x1 - x0 < need_w || fy0 > fy1)
            continue;
        /* Cut by a side edge, over the rows wholly in the frame. */
        if (lt_sad_map_rect(g, tmpl + x0, tw, (int)(x1 - x0), th,
                            (int)(tx + x0), (int)(cy + fy0 - th / 2), 1,
                            (int)(fy1 - fy0 + 1), map, 1) < 0)
            continue; /* cannot happen: the overlaps are inside */
        for (int64_t dy = fy0; dy <= fy1; dy++)
            offer(&b, map[dy - fy0], (uint64_t)((x1 - x0) * th), dx,
                  (int)dy);
    }
    for (int dy = -r; dy <= r; dy++) {
        int64_t ty = (int64_t)cy + dy - th / 2;

        if (dy >= fy0 && dy <= fy1)
            continue;
        overlap(ty, th, g->height, &y0, &y1);
        if (y1 - y0 < need_h)
            continue;
        /* Cut by the top or bottom edge, over the columns wholly in the
         * frame. */
        if (fx0 <= fx1 &&
            lt_sad_map_rect(g, tmpl + y0 * tw, tw, tw, (int)(y1 - y0),
                            (int)(cx + fx0 - tw / 2), (int)(ty + y0),
                            (int)(fx1 - fx0 + 1), 1, map,
                            (int)(fx1 - fx0 + 1)) == LT_OK)
            for (int64_t dx = fx0; dx <= fx1; dx++)
                offer(&b, map[dx - fx0], (uint64_t)(tw * (y1 - y0)),
                      (int)dx, dy);
        /* The corners: cut both ways, one by one. */
        for (int dx = -r; dx <= r; dx++) {
            int64_t tx = (int64_t)cx + dx - tw / 2;
            uint32_t one;

            if (dx >= fx0 && dx <= fx1)
                continue;
            overlap(tx, tw, g->width, &x0, &x1);
            if (x1 - x0 < need_w ||
                lt_sad_map_rect(g, tmpl + y0 * tw + x0, tw, (int)(x1 - x0),
                                (int)(y1 - y0), (int)(tx + x0),
                                (int)(ty + y0), 1, 1, &one, 1) < 0)
                continue;
            offer(&b, one, (uint64_t)((x1 - x0) * (y1 - y0)), dx, dy);
        }
    }
    if (!b.found)
        return false;
    m->dx = b.dx;
    m->dy = b.dy;
    m->x = cx + b.dx;
    m->y = cy + b.dy;
    m->sad = (uint32_t)(b.sad * (uint64_t)tw * (uint64_t)th / b.count);
    m->candidates = b.candidates;
    return true;
}

/* Rounds a velocity to whole pixels, halves away from zero. */
static int
round_v(double v)
{
    return (int)lround(v);
}

bool
lt_tracker_heading_out(const lt_tracker *tr, const lt_slot *sl)
{
    int64_t nx = (int64_t)sl->track.x + round_v(sl->fvx);
    int64_t ny = (int64_t)sl->track.y + round_v(sl->fvy);

    return nx < 0 || ny < 0 || nx >= tr->cfg.width || ny >= tr->cfg.height;
}

int
lt_tracker_update(lt_tracker *tr, const lt_image *frame)
{
    int ret, n, k, r;
    bool whole = false;
    lt_image view;

    ret = lt_tracker_check_frame(__func__, tr, frame);
    if (ret < 0)
        return ret;
    n = tr->cfg.template_size;
    r = tr->cfg.search_size / 2;
    /* An RGB frame is converted window by window, unless the windows
     * together cover at least the frame: then once, whole. */
    if (frame->format != LT_FORMAT_GRAY8 &&
        (int64_t)tr->count * (2 * r + n) * (2 * r + n) >=
            (int64_t)frame->width * frame->height) {
        lt_tracker_luma(tr, frame, &view, 0, 0, frame->width - 1,
                        frame->height - 1);
        whole = true;
    }

    for (k = 0; k < tr->count;) {
        slot *sl = &tr->slots[tr->order[k]];
        /* The template's centre, and where the search is centred: there,
         * or where its velocity predicts while it coasts. */
        int tcx = sl->track.x - sl->ox, tcy = sl->track.y - sl->oy;
        int scx = tcx, scy = tcy;
        int64_t wx, wy;
        const lt_image *grey = NULL;
        lt_match m;
        int tx, ty, dx, dy, candidates = 0, tw = sl->tw, th = sl->th;
        bool inside, moved = true;
        bool detected = sl->track.hits > 0 && sl->track.coast == 0;

        /* Expired before it is searched: its last state is what ends. */
        if (sl->expiry > 0 && sl->track.unconfirmed >= sl->expiry) {
            lt_tracker_end_at(tr, k, LT_END_UNCONFIRMED);
            continue;
        }
        /* A target detections follow (they correct it, and their
         * velocity predicts it) is looked for at the place its velocity
         * predicts, in half the window while it coasts (the detector lost
         * it: an occlusion, a tree; the search must not jump to a
         * look-alike), in a quarter while it is detected: its template,
         * the vehicle's size, then costs less than the paper's square in
         * the full window. */
        if (sl->track.hits > 0) {
            /* From its last detection, so that a coasting target's
             * rounding does not add up. */
            int64_t gap = tr->frame + 1 - sl->hf[sl->hh];

            scx = (int)lround(sl->hx[sl->hh] + sl->fvx * (double)gap) -
                  sl->ox;
            scy = (int)lround(sl->hy[sl->hh] + sl->fvy * (double)gap) -
                  sl->oy;
            /* A quarter of the window while the detector still sees it. */
            r = sl->track.coast > 0 ? tr->cfg.search_size / 4
                                    : tr->cfg.search_size / 8;
            /* At least 4 (as the predictive search's), at most the
             * paper's. */
            r = r < 4 ? 4 : r;
            r = r > tr->cfg.search_size / 2 ? tr->cfg.search_size / 2 : r;
        } else {
            r = tr->cfg.search_size / 2;
        }
        wx = (int64_t)scx - tw / 2 - r;
        wy = (int64_t)scy - th / 2 - r;
        inside = wx >= 0 && wy >= 0 && wx + 2 * r + tw <= frame->width &&
                 wy + 2 * r + th <= frame->height;
        /* The window, and so the matched patch, lies in this rectangle. */
        if (!inside)
            grey = whole ? &view
                         : lt_tracker_luma(tr, frame, &view, wx, wy,
                                           wx + 2 * r + tw - 1,
                                           wy + 2 * r + th - 1);
        if (!inside) {
            moved = search_clipped(grey, sl->tmpl.pixels, tw, th, scx, scy,
                                   r, tr->map, &m);
            if (moved)
                candidates = m.candidates;
        } else {
            /* From its second update on (E is set by the first). */
            if (tr->cfg.search_mode == LT_SEARCH_PREDICTIVE &&
                sl->track.frames > 0 && sl->track.hits == 0)
                predicted(tr, frame, sl, tcx, tcy, whole, &view, &grey, &m,
                          &candidates);
            if (!grey) {
                int sw = sl->track.hits > 0 ? 2 * r : tr->cfg.search_size;

                grey = whole ? &view
                             : lt_tracker_luma(tr, frame, &view, wx, wy,
                                               wx + 2 * r + tw - 1,
                                               wy + 2 * r + th - 1);
                ret = lt_sad_search_rect(grey, sl->tmpl.pixels, tw, tw, th,
                                         scx, scy, sw, sw, &m);
                if (ret < 0)
                    return ret; /* cannot happen: the window is inside */
                candidates += m.candidates;
            }
        }
        /* Too little of the template left in view, or, for a target
         * detections follow, no match as good as its usual ones (what
         * hides it, or the ground it left): its velocity carries it. */
        if (!moved || (sl->track.hits > 0 && !usual(sl, m.sad))) {
            if (moved)
                sl->track.sad = m.sad;
            m.x = sl->track.hits > 0 ? scx : tcx + round_v(sl->fvx);
            m.y = sl->track.hits > 0 ? scy : tcy + round_v(sl->fvy);
            m.sad = sl->track.sad;
            moved = false;
        }
        dx = m.x - tcx;
        dy = m.y - tcy;
        sl->track.x = m.x + sl->ox;
        sl->track.y = m.y + sl->oy;
        sl->track.vx = dx;
        sl->track.vy = dy;
        sl->box.x += dx;
        sl->box.y += dy;
        /* A target detections follow takes its velocity from them
         * (lt_tracker_associate()); coasting, it keeps it (a
         * constant-velocity prediction): the search may be held back by
         * what hides it or by the edge it is leaving through. */
        if (sl->track.frames == 0) {
            sl->fvx = dx;
            sl->fvy = dy;
        } else if (sl->track.hits == 0) {
            sl->fvx = 0.5 * sl->fvx + 0.5 * dx;
            sl->fvy = 0.5 * sl->fvy + 0.5 * dy;
        }
        sl->track.sad = m.sad;
        sl->track.candidates = candidates;
        /* E follows the usual matches only: an occluded or lost target's
         * worse ones must not widen what counts as good. */
        if (sl->track.frames == 0)
            sl->recent = 8 * (uint64_t)m.sad;
        else if (usual(sl, m.sad))
            sl->recent = sl->recent - sl->recent / 8 + m.sad;
        sl->track.score = (double)m.sad / ((double)tw * th);
        sl->track.frames++;
        sl->track.unconfirmed++;
        /* A target the detector saw last time stays in the frame: at the
         * edge the search is least sure, and the next detection says. */
        if (detected) {
            int cx = sl->track.x < 0 ? 0
                     : sl->track.x >= frame->width ? frame->width - 1
                                                   : sl->track.x;
            int cy = sl->track.y < 0 ? 0
                     : sl->track.y >= frame->height ? frame->height - 1
                                                    : sl->track.y;

            sl->ox += cx - sl->track.x;
            sl->oy += cy - sl->track.y;
            sl->track.x = cx;
            sl->track.y = cy;
        }
        /* Followed while its centre is in the frame, and ended when its
         * velocity takes it out by the next frame: at the edge the search
         * cannot tell a target leaving from the ground it leaves behind
         * (a target detections follow has their velocity, not the
         * search's). */
        if (sl->track.x < 0 || sl->track.y < 0 ||
            sl->track.x >= frame->width || sl->track.y >= frame->height ||
            lt_tracker_heading_out(tr, sl)) {
            lt_tracker_end_at(tr, k, LT_END_LEFT_VIEW);
            continue;
        }
        if (tr->cfg.max_score > 0 && sl->track.score > tr->cfg.max_score) {
            lt_tracker_end_at(tr, k, LT_END_LOST);
            continue;
        }
        tx = m.x - tw / 2;
        ty = m.y - th / 2;
        /* Only a patch wholly in view is blended in. */
        if (moved && tx >= 0 && ty >= 0 && tx <= frame->width - tw &&
            ty <= frame->height - th)
            lt_template_blend_rect(sl->tmpl.acc, sl->tmpl.pixels, tw, th,
                                   grey->data + (ptrdiff_t)ty * grey->stride +
                                       tx,
                                   grey->stride, tr->a_q16);
        lt_tracker_refresh(tr, sl);
        k++;
    }
    tr->frame++;
    for (int i = 0; i < tr->cfg.capacity; i++)
        if (tr->slots[i].departed) {
            tr->slots[i].mx += tr->gvx;
            tr->slots[i].my += tr->gvy;
        }
    forget(tr, false);
    return tr->count;
}

int
lt_tracker_count(const lt_tracker *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_count: tracker is NULL");
    return tr->count;
}

int
lt_tracker_get(const lt_tracker *tr, int index, lt_track *out)
{
    if (!tr || !out)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_get: %s is NULL",
                       tr ? "out" : "tracker");
    if (index < 0 || index >= tr->count)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_get: index %d is outside "
                       "0..%d", index, tr->count - 1);
    *out = tr->slots[tr->order[index]].track;
    return LT_OK;
}

int
lt_tracker_lookup(const lt_tracker *tr, int id, lt_track *out)
{
    int k;

    if (!tr || !out)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_lookup: %s is NULL",
                       tr ? "out" : "tracker");
    k = find(tr, id);
    if (k < 0)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_tracker_lookup: no target has "
                       "id %d", id);
    *out = tr->slots[tr->order[k]].track;
    return LT_OK;
}

int64_t
lt_tracker_frame(const lt_tracker *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_tracker_frame: tracker is NULL");
    return tr->frame;
}
