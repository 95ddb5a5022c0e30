/* libtrack: the multi-target tracker.  Slots are allocated once, with their
 * templates in two pools; an update searches each active target's window,
 * moves it, abandons it if it left the view (or was lost), and blends the
 * match into its template.  Cost is linear in the number of targets. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>

#include "lt-private.h"
#include "template-private.h"

typedef struct {
    bool active;
    int expiry;         /* lt_tracker_set_expiry(); 0 = never */
    uint64_t recent;    /* E of LT_SEARCH_PREDICTIVE, set by the first
                         * update */
    lt_track track;
    lt_template tmpl;   /* acc and pixels point into the tracker's pools */
} slot;

struct lt_tracker {
    lt_tracker_config cfg;   /* sizes resolved */
    int32_t a_q16;
    slot *slots;
    int *order;              /* active slot indices, oldest first */
    int count;
    int next_id;
    int64_t frame;
    uint16_t *acc_pool;
    uint8_t *pix_pool;
    uint8_t *grey;           /* width x height: luma of RGB frames, converted
                              * only where the searches and templates read */
    lt_end_callback end_cb;
    void *end_data;
};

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
    cfg->search_mode = LT_SEARCH_FULL;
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
    if (cfg->capacity < 1 || cfg->capacity > 65536)
        return lt_fail(LT_ERROR_RANGE, "%s: capacity %d is outside 1..65536",
                       fn, cfg->capacity);
    if (!(cfg->max_score >= 0.0 && cfg->max_score <= 255.0))
        return lt_fail(LT_ERROR_RANGE, "%s: max_score %g is outside [0, 255]",
                       fn, cfg->max_score);
    if (cfg->search_mode != LT_SEARCH_FULL &&
        cfg->search_mode != LT_SEARCH_PREDICTIVE)
        return lt_fail(LT_ERROR_RANGE, "%s: search mode %d is unknown", fn,
                       (int)cfg->search_mode);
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
    tr->next_id = 1;
    nn = (size_t)res.template_size * (size_t)res.template_size;
    tr->slots = calloc((size_t)res.capacity, sizeof *tr->slots);
    tr->order = calloc((size_t)res.capacity, sizeof *tr->order);
    tr->acc_pool = calloc((size_t)res.capacity * nn, sizeof *tr->acc_pool);
    tr->pix_pool = calloc((size_t)res.capacity * nn, 1);
    tr->grey = calloc((size_t)res.width, (size_t)res.height);
    if (!tr->slots || !tr->order || !tr->acc_pool || !tr->pix_pool ||
        !tr->grey) {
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

static int
check_frame(const char *fn, const lt_tracker *tr, const lt_image *frame)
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
static const lt_image *
luma(lt_tracker *tr, const lt_image *frame, lt_image *view, int64_t x0,
     int64_t y0, int64_t x1, int64_t y1)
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

int
lt_tracker_add(lt_tracker *tr, const lt_image *frame, int x, int y)
{
    int ret, n, tx, ty, s;
    lt_image view;
    const lt_image *grey;
    slot *sl;

    ret = check_frame(__func__, tr, frame);
    if (ret < 0)
        return ret;
    n = tr->cfg.template_size;
    /* Checked before the subtraction, which x = INT_MIN would overflow. */
    if (x < n / 2 || y < n / 2 || x - n / 2 > frame->width - n ||
        y - n / 2 > frame->height - n)
        return lt_fail(LT_ERROR_RANGE, "lt_tracker_add: a %dx%d template "
                       "centred on (%d,%d) does not fit in the %dx%d frame",
                       n, n, x, y, frame->width, frame->height);
    tx = x - n / 2;
    ty = y - n / 2;
    if (tr->count >= tr->cfg.capacity)
        return lt_fail(LT_ERROR_FULL, "lt_tracker_add: all %d target slots "
                       "are in use", tr->cfg.capacity);
    if (tr->next_id == INT_MAX)
        return lt_fail(LT_ERROR_FULL, "lt_tracker_add: target ids are "
                       "exhausted");

    for (s = 0; tr->slots[s].active; s++)
        ;
    sl = &tr->slots[s];
    sl->active = true;
    sl->track.id = tr->next_id++;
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
    sl->expiry = 0;
    sl->recent = 0;
    grey = luma(tr, frame, &view, tx, ty, tx + n - 1, ty + n - 1);
    lt_template_set_patch(&sl->tmpl,
                          grey->data + (ptrdiff_t)ty * grey->stride + tx,
                          grey->stride);
    tr->order[tr->count++] = s;
    return sl->track.id;
}

/* Ends the target at position k of the order, telling the callback. */
static void
end_at(lt_tracker *tr, int k, lt_end_reason reason)
{
    slot *sl = &tr->slots[tr->order[k]];

    sl->active = false;
    for (int i = k + 1; i < tr->count; i++)
        tr->order[i - 1] = tr->order[i];
    tr->count--;
    if (tr->end_cb)
        tr->end_cb(&sl->track, reason, tr->end_data);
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
    end_at(tr, k, LT_END_REMOVED);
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
        end_at(tr, tr->count - 1, LT_END_REMOVED);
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
usual(const slot *sl, uint32_t sad, int n)
{
    return (uint64_t)sad * 8 <= 2 * sl->recent + 16 * (uint64_t)n * n;
}

/* LT_SEARCH_PREDICTIVE's small search (see lt-tracker.h), its patches
 * added to *candidates.  true, with *grey and *m set, if its match is
 * kept. */
static bool
predicted(lt_tracker *tr, const lt_image *frame, const slot *sl, bool whole,
          lt_image *view, const lt_image **grey, lt_match *m, int *candidates)
{
    int n = tr->cfg.template_size, half = n / 2;
    int rs = tr->cfg.search_size / 8 < 4 ? 4 : tr->cfg.search_size / 8;
    int64_t cx = (int64_t)sl->track.x + sl->track.vx;
    int64_t cy = (int64_t)sl->track.y + sl->track.vy;
    const lt_image *g;

    /* No patch of the small window inside the frame: a full search. */
    if (cx - half + rs < 0 || cy - half + rs < 0 ||
        cx - half - rs > frame->width - n || cy - half - rs > frame->height - n)
        return false;
    g = whole ? view
              : luma(tr, frame, view, cx - half - rs, cy - half - rs,
                     cx - half + rs + n - 1, cy - half + rs + n - 1);
    if (lt_sad_search(g, sl->tmpl.pixels, n, n, (int)cx, (int)cy, 2 * rs,
                      m) < 0)
        return false;
    *candidates += m->candidates;
    if (m->dx <= -rs || m->dx >= rs || m->dy <= -rs || m->dy >= rs ||
        !usual(sl, m->sad, n))
        return false;
    *grey = g;
    return true;
}

int
lt_tracker_update(lt_tracker *tr, const lt_image *frame)
{
    int ret, n, k, r, half;
    bool whole = false;
    lt_image view;

    ret = check_frame(__func__, tr, frame);
    if (ret < 0)
        return ret;
    n = tr->cfg.template_size;
    r = tr->cfg.search_size / 2;
    half = n / 2;
    /* An RGB frame is converted window by window, unless the windows
     * together cover at least the frame: then once, whole. */
    if (frame->format != LT_FORMAT_GRAY8 &&
        (int64_t)tr->count * (2 * r + n) * (2 * r + n) >=
            (int64_t)frame->width * frame->height) {
        luma(tr, frame, &view, 0, 0, frame->width - 1, frame->height - 1);
        whole = true;
    }

    for (k = 0; k < tr->count;) {
        slot *sl = &tr->slots[tr->order[k]];
        int64_t wx = (int64_t)sl->track.x - half - r;
        int64_t wy = (int64_t)sl->track.y - half - r;
        const lt_image *grey = NULL;
        lt_match m;
        int tx, ty, dx, dy, candidates = 0;

        /* Expired before it is searched: its last state is what ends. */
        if (sl->expiry > 0 && sl->track.unconfirmed >= sl->expiry) {
            end_at(tr, k, LT_END_UNCONFIRMED);
            continue;
        }
        /* From its second update on (E is set by the first). */
        if (tr->cfg.search_mode == LT_SEARCH_PREDICTIVE && sl->track.frames > 0)
            predicted(tr, frame, sl, whole, &view, &grey, &m, &candidates);
        if (!grey) {
            /* The window, and so the matched patch, lies in this
             * rectangle. */
            grey = whole ? &view
                         : luma(tr, frame, &view, wx, wy, wx + 2 * r + n - 1,
                                wy + 2 * r + n - 1);
            ret = lt_sad_search(grey, sl->tmpl.pixels, n, n, sl->track.x,
                                sl->track.y, tr->cfg.search_size, &m);
            if (ret < 0)
                return ret; /* cannot happen for a target that was inside */
            candidates += m.candidates;
        }
        dx = m.x - sl->track.x;
        dy = m.y - sl->track.y;
        sl->track.x = m.x;
        sl->track.y = m.y;
        sl->track.vx = dx;
        sl->track.vy = dy;
        sl->track.sad = m.sad;
        sl->track.candidates = candidates;
        /* E follows the usual matches only: an occluded or lost target's
         * worse ones must not widen what counts as good. */
        if (sl->track.frames == 0)
            sl->recent = 8 * (uint64_t)m.sad;
        else if (usual(sl, m.sad, n))
            sl->recent = sl->recent - sl->recent / 8 + m.sad;
        sl->track.score = (double)m.sad / ((double)n * n);
        sl->track.frames++;
        sl->track.unconfirmed++;
        tx = m.x - n / 2;
        ty = m.y - n / 2;
        /* A match against the edge is where a target that left the view
         * stops, since the window is clipped to the frame; one more step
         * at its speed tells a target on its way out before its template
         * is cut and the search latches onto the ground instead. */
        if (tx <= 0 || ty <= 0 || tx >= frame->width - n ||
            ty >= frame->height - n || tx + dx < 0 || ty + dy < 0 ||
            tx + dx > frame->width - n || ty + dy > frame->height - n) {
            end_at(tr, k, LT_END_LEFT_VIEW);
            continue;
        }
        if (tr->cfg.max_score > 0 && sl->track.score > tr->cfg.max_score) {
            end_at(tr, k, LT_END_LOST);
            continue;
        }
        lt_template_blend_patch(&sl->tmpl,
                                grey->data + (ptrdiff_t)ty * grey->stride + tx,
                                grey->stride, tr->a_q16);
        k++;
    }
    tr->frame++;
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
