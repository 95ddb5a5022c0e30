/* libtrack: traffic measures (see lt-traffic.h for the definitions).
 *
 * The open tracks are kept sorted by id.  Each update sorts the new list's
 * ids (usually already in order) and merges the two sorted lists: an id in
 * both continues, one only in the old list has ended, one only in the new
 * list has started.  The merge writes into scratch arrays and the state is
 * only changed once every check has passed, so a failed update changes
 * nothing.
 *
 * Each open track also carries its sides of the count lines and the ring
 * of its last positions for its speed; both are brought up to date after
 * the checks, when the update commits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lt-private.h"

#define MAX_CAPACITY (1 << 20)
#define MAX_RING (1 << 24)

typedef struct {
    int id;
    int index;          /* position in the caller's list */
} track_key;

typedef struct {
    int id;
    lt_side origin;
    int first_x, first_y, last_x, last_y;
    bool last_near;             /* the last position was near an edge */
    int64_t first_frame;
    double first_time;
    bool has_prev;              /* prev_x, prev_y: the frame before's */
    int prev_x, prev_y;
    signed char side[LT_TRAFFIC_MAX_LINES];   /* last strict side, 0: none */
    unsigned char counted[LT_TRAFFIC_MAX_LINES]; /* COUNTED_POS | _NEG */
    int n_samples, sample_head;  /* ring of the last positions (speed) */
    int sample_x[LT_TRAFFIC_SPEED_SAMPLES], sample_y[LT_TRAFFIC_SPEED_SAMPLES];
    double sample_t[LT_TRAFFIC_SPEED_SAMPLES];
} open_track;

#define COUNTED_POS 1
#define COUNTED_NEG 2

typedef struct {
    int x1, y1, x2, y2;
    int64_t pos, neg, speeds;
    double speed_mean;          /* of the speeds, kept as a running mean:
                                 * a sum of finite speeds may overflow */
} count_line;

/* The tracks that ended in frames whose last-seen timestamp was time. */
typedef struct {
    double time;
    int64_t count;
} flow_entry;

struct lt_traffic {
    lt_traffic_config cfg;
    lt_traffic_end_callback cb;
    void *cb_data;

    open_track *open, *next;    /* capacity each; open sorted by id */
    int n_open;
    track_key *keys;            /* capacity */
    lt_traffic_path *ended;     /* capacity: the current update's endings */

    flow_entry *flow;           /* ring of flow_capacity, oldest first */
    int flow_head, flow_len;
    int64_t flow_sum;           /* sum of the ring's counts */

    int *ids;                   /* ring of id_memory ended ids */
    int ids_head, ids_len;

    int64_t frames, frame;
    double time, first_time;
    int width, height;          /* size of the last frame */
    int in_view;
    int64_t total, completed, unknown;
    int64_t od[LT_SIDE_COUNT][LT_SIDE_COUNT];

    count_line lines[LT_TRAFFIC_MAX_LINES];
    int n_lines;
    double scale;               /* metres per pixel, 0: none */
};

static const char *const side_names[LT_SIDE_COUNT] = {
    [LT_SIDE_NORTH] = "north", [LT_SIDE_EAST] = "east",
    [LT_SIDE_SOUTH] = "south", [LT_SIDE_WEST] = "west",
};

const char *
lt_traffic_side_name(lt_side side)
{
    if (side == LT_SIDE_UNKNOWN)
        return "unknown";
    if ((int)side < 0 || (int)side >= LT_SIDE_COUNT)
        return NULL;
    return side_names[side];
}

/* The nearest side of a point inside the frame; ties to the first in
 * north, east, south, west order (strict < keeps the earlier one). */
static lt_side
nearest_side(int width, int height, int x, int y)
{
    int d[LT_SIDE_COUNT] = {
        [LT_SIDE_NORTH] = y, [LT_SIDE_EAST] = width - 1 - x,
        [LT_SIDE_SOUTH] = height - 1 - y, [LT_SIDE_WEST] = x,
    };
    int best = LT_SIDE_NORTH;

    for (int s = LT_SIDE_EAST; s < LT_SIDE_COUNT; s++)
        if (d[s] < d[best])
            best = s;
    return (lt_side)best;
}

/* Whether track t is within the edge margin of the frame's edge. */
static bool
near_edge(const lt_traffic *tr, int width, int height, const lt_track *t)
{
    double m = tr->cfg.edge_margin, x0 = t->x, y0 = t->y, x1, y1;

    if (m < 0)
        return true;
    x1 = x0 + 1;
    y1 = y0 + 1;
    if (t->box.w > 0 && t->box.h > 0 && isfinite(t->box.x + t->box.y +
                                                   t->box.w + t->box.h)) {
        x0 = t->box.x;
        y0 = t->box.y;
        x1 = t->box.x + t->box.w;
        y1 = t->box.y + t->box.h;
    }
    return y0 <= m || width - x1 <= m || height - y1 <= m || x0 <= m;
}

static int
check_frame_size(const char *fn, int width, int height)
{
    if (width < 1 || height < 1 || width > 65536 || height > 65536)
        return lt_fail(LT_ERROR_SIZE, "%s: frame %dx%d is outside "
                       "1x1..65536x65536", fn, width, height);
    return LT_OK;
}

int
lt_traffic_nearest_side(int width, int height, int x, int y)
{
    int ret = check_frame_size(__func__, width, height);

    if (ret < 0)
        return ret;
    if (x < 0 || x >= width || y < 0 || y >= height)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_nearest_side: (%d,%d) is "
                       "outside the %dx%d frame", x, y, width, height);
    return (int)nearest_side(width, height, x, y);
}

void
lt_traffic_config_init(lt_traffic_config *cfg)
{
    if (!cfg)
        return;
    cfg->capacity = 64;
    cfg->flow_window = LT_DEFAULT_FLOW_WINDOW;
    cfg->flow_capacity = 8192;
    cfg->id_memory = 1024;
    cfg->edge_margin = -1;
}

static void
clear_state(lt_traffic *tr)
{
    tr->n_open = 0;
    tr->flow_head = tr->flow_len = 0;
    tr->flow_sum = 0;
    tr->ids_head = tr->ids_len = 0;
    tr->frames = tr->frame = 0;
    tr->time = tr->first_time = 0.0;
    tr->width = tr->height = 0;
    tr->in_view = 0;
    tr->total = tr->completed = tr->unknown = 0;
    memset(tr->od, 0, sizeof tr->od);
    for (int k = 0; k < tr->n_lines; k++) {
        tr->lines[k].pos = tr->lines[k].neg = tr->lines[k].speeds = 0;
        tr->lines[k].speed_mean = 0.0;
    }
}

void
lt_traffic_free(lt_traffic *tr)
{
    if (!tr)
        return;
    free(tr->open);
    free(tr->next);
    free(tr->keys);
    free(tr->ended);
    free(tr->flow);
    free(tr->ids);
    free(tr);
}

int
lt_traffic_new(const lt_traffic_config *cfg, lt_traffic **out)
{
    lt_traffic *tr;
    size_t cap;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_new: out is NULL");
    *out = NULL;
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_new: cfg is NULL");
    if (cfg->capacity < 1 || cfg->capacity > MAX_CAPACITY)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_new: capacity %d is "
                       "outside 1..%d", cfg->capacity, MAX_CAPACITY);
    /* Written so that NaN fails too. */
    if (!(cfg->flow_window > 0.0 && isfinite(cfg->flow_window)))
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_new: flow_window %g must "
                       "be positive and finite", cfg->flow_window);
    if (cfg->flow_capacity < 1 || cfg->flow_capacity > MAX_RING)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_new: flow_capacity %d is "
                       "outside 1..%d", cfg->flow_capacity, MAX_RING);
    if (cfg->id_memory < 0 || cfg->id_memory > MAX_RING)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_new: id_memory %d is "
                       "outside 0..%d", cfg->id_memory, MAX_RING);
    if (cfg->edge_margin < -1 || cfg->edge_margin > 65536)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_new: edge_margin %d is "
                       "outside -1..65536", cfg->edge_margin);

    tr = calloc(1, sizeof *tr);
    if (!tr)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_traffic_new: out of memory");
    tr->cfg = *cfg;
    cap = (size_t)cfg->capacity;
    tr->open = calloc(cap, sizeof *tr->open);
    tr->next = calloc(cap, sizeof *tr->next);
    tr->keys = calloc(cap, sizeof *tr->keys);
    tr->ended = calloc(cap, sizeof *tr->ended);
    tr->flow = calloc((size_t)cfg->flow_capacity, sizeof *tr->flow);
    /* calloc(0) may return NULL: keep one slot so NULL means failure. */
    tr->ids = calloc(cfg->id_memory ? (size_t)cfg->id_memory : 1,
                     sizeof *tr->ids);
    if (!tr->open || !tr->next || !tr->keys || !tr->ended || !tr->flow ||
        !tr->ids) {
        lt_traffic_free(tr);
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_traffic_new: out of memory "
                       "for capacity %d, flow_capacity %d, id_memory %d",
                       cfg->capacity, cfg->flow_capacity, cfg->id_memory);
    }
    clear_state(tr);
    *out = tr;
    return LT_OK;
}

int
lt_traffic_get_config(const lt_traffic *tr, lt_traffic_config *cfg)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_config: tr is NULL");
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_config: cfg is NULL");
    *cfg = tr->cfg;
    return LT_OK;
}

int
lt_traffic_set_edge_margin(lt_traffic *tr, int margin)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_set_edge_margin: tr is "
                       "NULL");
    if (margin < -1 || margin > 65536)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_set_edge_margin: %d is "
                       "outside -1..65536", margin);
    tr->cfg.edge_margin = margin;
    return LT_OK;
}

int
lt_traffic_set_end_callback(lt_traffic *tr, lt_traffic_end_callback cb,
                            void *user_data)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_set_end_callback: tr is "
                       "NULL");
    tr->cb = cb;
    tr->cb_data = user_data;
    return LT_OK;
}

int
lt_traffic_reset(lt_traffic *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_reset: tr is NULL");
    clear_state(tr);
    return LT_OK;
}

/* Heap sort by id: in place and without allocation (qsort may allocate). */
static void
sift_down(track_key *k, int root, int n)
{
    for (;;) {
        int child = 2 * root + 1;
        track_key t;

        if (child >= n)
            return;
        if (child + 1 < n && k[child + 1].id > k[child].id)
            child++;
        if (k[root].id >= k[child].id)
            return;
        t = k[root];
        k[root] = k[child];
        k[child] = t;
        root = child;
    }
}

static void
sort_keys(track_key *k, int n)
{
    bool sorted = true;

    for (int i = 1; i < n && sorted; i++)
        sorted = k[i - 1].id <= k[i].id;
    if (sorted)
        return;
    for (int i = n / 2 - 1; i >= 0; i--)
        sift_down(k, i, n);
    for (int i = n - 1; i > 0; i--) {
        track_key t = k[0];

        k[0] = k[i];
        k[i] = t;
        sift_down(k, 0, i);
    }
}

static bool
id_remembered(const lt_traffic *tr, int id)
{
    for (int i = 0; i < tr->ids_len; i++)
        if (tr->ids[i] == id)
            return true;
    return false;
}

static void
remember_id(lt_traffic *tr, int id)
{
    if (tr->cfg.id_memory == 0)
        return;
    tr->ids[tr->ids_head] = id;
    tr->ids_head = (tr->ids_head + 1) % tr->cfg.id_memory;
    if (tr->ids_len < tr->cfg.id_memory)
        tr->ids_len++;
}

/* How many of the oldest flow entries fall out of the window ending at
 * time now. */
static int
flow_expired(const lt_traffic *tr, double now)
{
    double edge = now - tr->cfg.flow_window;
    int n = 0;

    while (n < tr->flow_len &&
           tr->flow[(tr->flow_head + n) % tr->cfg.flow_capacity].time <= edge)
        n++;
    return n;
}

static void
flow_drop(lt_traffic *tr, int n)
{
    for (int i = 0; i < n; i++) {
        tr->flow_sum -= tr->flow[tr->flow_head].count;
        tr->flow_head = (tr->flow_head + 1) % tr->cfg.flow_capacity;
        tr->flow_len--;
    }
}

/* Whether adding an entry at time t needs a new slot (the newest one has
 * another time). */
static bool
flow_needs_slot(const lt_traffic *tr, int expired, double t)
{
    int newest;

    if (tr->flow_len - expired == 0)
        return true;
    newest = (tr->flow_head + tr->flow_len - 1) % tr->cfg.flow_capacity;
    return tr->flow[newest].time != t;
}

static void
flow_add(lt_traffic *tr, double t, int count)
{
    if (flow_needs_slot(tr, 0, t)) {
        int slot = (tr->flow_head + tr->flow_len) % tr->cfg.flow_capacity;

        tr->flow[slot].time = t;
        tr->flow[slot].count = 0;
        tr->flow_len++;
    }
    tr->flow[(tr->flow_head + tr->flow_len - 1) % tr->cfg.flow_capacity]
        .count += count;
    tr->flow_sum += count;
}

/* Fills the path of an open track ending now, after the last frame. */
static void
end_path(const lt_traffic *tr, const open_track *o, lt_traffic_path *p)
{
    p->id = o->id;
    p->origin = o->origin;
    p->destination = o->last_near ? nearest_side(tr->width, tr->height,
                                                 o->last_x, o->last_y)
                                  : LT_SIDE_UNKNOWN;
    p->first_x = o->first_x;
    p->first_y = o->first_y;
    p->last_x = o->last_x;
    p->last_y = o->last_y;
    p->first_frame = o->first_frame;
    p->first_time = o->first_time;
    p->last_frame = tr->frame;
    p->last_time = tr->time;
}

/* Accounts the n paths in tr->ended, whose end time is the last frame's
 * (the caller has made sure the flow ring has room). */
static void
commit_ended(lt_traffic *tr, int n, double now)
{
    for (int i = 0; i < n; i++) {
        if (tr->ended[i].origin == LT_SIDE_UNKNOWN ||
            tr->ended[i].destination == LT_SIDE_UNKNOWN)
            tr->unknown++;
        else
            tr->od[tr->ended[i].origin][tr->ended[i].destination]++;
        remember_id(tr, tr->ended[i].id);
    }
    tr->completed += n;
    /* An end time already out of the window (a gap of more than w between
     * two frames) is counted in the table but not in the flow. */
    if (n > 0 && tr->time > now - tr->cfg.flow_window)
        flow_add(tr, tr->time, n);
}

static void
report_ended(const lt_traffic *tr, int n)
{
    if (tr->cb)
        for (int i = 0; i < n; i++)
            tr->cb(&tr->ended[i], tr->cb_data);
}

/* The sign of (B - A) x (P - A) for line l. */
static int
line_side(const count_line *l, int64_t px, int64_t py)
{
    int64_t c = ((int64_t)l->x2 - l->x1) * (py - l->y1) -
                ((int64_t)l->y2 - l->y1) * (px - l->x1);

    return (c > 0) - (c < 0);
}

/* Whether the step from q to p meets segment AB of l: A and B are not both
 * strictly on one side of the line through q and p.  Called only when q
 * and p lie on different sides of AB (or q on it), so p != q. */
static bool
step_meets(const count_line *l, int qx, int qy, int px, int py)
{
    int64_t dx = (int64_t)px - qx, dy = (int64_t)py - qy;
    int64_t da = dx * ((int64_t)l->y1 - qy) - dy * ((int64_t)l->x1 - qx);
    int64_t db = dx * ((int64_t)l->y2 - qy) - dy * ((int64_t)l->x2 - qx);

    return !((da > 0 && db > 0) || (da < 0 && db < 0));
}

/* The shortest time, seconds, between a track's oldest and newest
 * positions over which it has a speed. */
#define MIN_SPEED_SPAN 1e-6

/* The speed of o from its ring of positions, km/h; false if unknown. */
static bool
track_speed(const lt_traffic *tr, const open_track *o, double *kmh)
{
    int newest = o->sample_head, oldest;
    double dt, dx, dy;

    *kmh = 0.0;
    if (tr->scale <= 0.0 || o->n_samples < 2)
        return false;
    oldest = (newest - (o->n_samples - 1) + LT_TRAFFIC_SPEED_SAMPLES) %
             LT_TRAFFIC_SPEED_SAMPLES;
    dt = o->sample_t[newest] - o->sample_t[oldest];
    /* Positions less than a microsecond apart (timestamps a stream
     * repeats, or nearly) give no speed: over a span that short the
     * quotient is noise, and over a subnormal one it overflows. */
    if (!(dt >= MIN_SPEED_SPAN))
        return false;
    dx = (double)o->sample_x[newest] - o->sample_x[oldest];
    dy = (double)o->sample_y[newest] - o->sample_y[oldest];
    *kmh = sqrt(dx * dx + dy * dy) * tr->scale / dt * 3.6;
    if (!isfinite(*kmh)) {
        *kmh = 0.0;
        return false;
    }
    return true;
}

/* Brings track o, at (last_x, last_y) at time now, up to date: its ring
 * of positions, then its sides of the lines, counting its crossings. */
static void
advance_track(lt_traffic *tr, open_track *o, double now)
{
    double kmh = 0.0;
    bool known;

    if (o->n_samples == 0) {
        o->sample_head = 0;
    } else {
        o->sample_head = (o->sample_head + 1) % LT_TRAFFIC_SPEED_SAMPLES;
    }
    o->sample_x[o->sample_head] = o->last_x;
    o->sample_y[o->sample_head] = o->last_y;
    o->sample_t[o->sample_head] = now;
    if (o->n_samples < LT_TRAFFIC_SPEED_SAMPLES)
        o->n_samples++;
    known = track_speed(tr, o, &kmh);

    for (int k = 0; k < tr->n_lines; k++) {
        count_line *l = &tr->lines[k];
        int s = line_side(l, o->last_x, o->last_y);
        unsigned char dir;

        if (s == 0)
            continue;           /* on the line: the side stays */
        if (o->side[k] != 0 && s != o->side[k] && o->has_prev &&
            step_meets(l, o->prev_x, o->prev_y, o->last_x, o->last_y)) {
            dir = s > 0 ? COUNTED_POS : COUNTED_NEG;
            if (!(o->counted[k] & dir)) {
                o->counted[k] |= dir;
                if (s > 0)
                    l->pos++;
                else
                    l->neg++;
                if (known) {
                    l->speeds++;
                    l->speed_mean += (kmh - l->speed_mean) / (double)l->speeds;
                }
            }
        }
        o->side[k] = (signed char)s;
    }
}

static int
check_update(const lt_traffic *tr, int64_t frame, double timestamp, int width,
             int height, const lt_track *tracks, int count)
{
    const char *fn = "lt_traffic_update";
    int ret;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "%s: tr is NULL", fn);
    if (count < 0)
        return lt_fail(LT_ERROR_SIZE, "%s: count %d is negative", fn, count);
    if (count > tr->cfg.capacity)
        return lt_fail(LT_ERROR_FULL, "%s: %d tracks exceed the capacity of "
                       "%d", fn, count, tr->cfg.capacity);
    if (!tracks && count > 0)
        return lt_fail(LT_ERROR_NULL, "%s: tracks is NULL with count %d", fn,
                       count);
    if ((ret = check_frame_size(fn, width, height)) < 0)
        return ret;
    if (!isfinite(timestamp))
        return lt_fail(LT_ERROR_RANGE, "%s: timestamp %g is not finite", fn,
                       timestamp);
    if (tr->frames > 0 && frame <= tr->frame)
        return lt_fail(LT_ERROR_RANGE, "%s: frame %lld does not follow frame "
                       "%lld", fn, (long long)frame, (long long)tr->frame);
    if (tr->frames > 0 && timestamp < tr->time)
        return lt_fail(LT_ERROR_RANGE, "%s: timestamp %.9g is before the "
                       "previous frame's %.9g", fn, timestamp, tr->time);
    for (int i = 0; i < count; i++) {
        const lt_track *t = &tracks[i];

        if (t->id < 1)
            return lt_fail(LT_ERROR_RANGE, "%s: tracks[%d].id %d is below 1",
                           fn, i, t->id);
        if (t->x < 0 || t->x >= width || t->y < 0 || t->y >= height)
            return lt_fail(LT_ERROR_RANGE, "%s: tracks[%d] (id %d) at "
                           "(%d,%d) is outside the %dx%d frame", fn, i,
                           t->id, t->x, t->y, width, height);
    }
    return LT_OK;
}

int
lt_traffic_update(lt_traffic *tr, int64_t frame, double timestamp, int width,
                  int height, const lt_track *tracks, int count)
{
    int ret, i, j, n_next = 0, n_ended = 0, expired;
    int64_t new_ids = 0;

    ret = check_update(tr, frame, timestamp, width, height, tracks, count);
    if (ret < 0)
        return ret;

    for (i = 0; i < count; i++) {
        tr->keys[i].id = tracks[i].id;
        tr->keys[i].index = i;
    }
    sort_keys(tr->keys, count);
    for (i = 1; i < count; i++) {
        if (tr->keys[i].id == tr->keys[i - 1].id) {
            int a = tr->keys[i - 1].index, b = tr->keys[i].index;

            return lt_fail(LT_ERROR_RANGE, "lt_traffic_update: id %d appears "
                           "twice (tracks[%d] and tracks[%d])",
                           tr->keys[i].id, a < b ? a : b, a < b ? b : a);
        }
    }

    /* Merge the open tracks and the new list, both sorted by id, into the
     * scratch arrays next and ended. */
    i = j = 0;
    while (i < tr->n_open || j < count) {
        if (j == count || (i < tr->n_open && tr->open[i].id < tr->keys[j].id)) {
            end_path(tr, &tr->open[i++], &tr->ended[n_ended++]);
        } else {
            const lt_track *t = &tracks[tr->keys[j].index];
            open_track *o = &tr->next[n_next++];

            if (i < tr->n_open && tr->open[i].id == t->id) {
                *o = tr->open[i++];
                o->has_prev = true;
                o->prev_x = o->last_x;
                o->prev_y = o->last_y;
            } else {
                memset(o, 0, sizeof *o);
                o->id = t->id;
                o->origin = near_edge(tr, width, height, t)
                                ? nearest_side(width, height, t->x, t->y)
                                : LT_SIDE_UNKNOWN;
                o->first_x = t->x;
                o->first_y = t->y;
                o->first_frame = frame;
                o->first_time = timestamp;
                if (!id_remembered(tr, t->id))
                    new_ids++;
            }
            o->last_x = t->x;
            o->last_y = t->y;
            o->last_near = near_edge(tr, width, height, t);
            j++;
        }
    }

    /* The endings need a flow entry if their end time is still in the
     * window and does not share the newest entry. */
    expired = flow_expired(tr, timestamp);
    if (n_ended > 0 && tr->time > timestamp - tr->cfg.flow_window &&
        tr->flow_len - expired == tr->cfg.flow_capacity &&
        flow_needs_slot(tr, expired, tr->time))
        return lt_fail(LT_ERROR_FULL, "lt_traffic_update: the flow window "
                       "already holds flow_capacity %d frames with ended "
                       "tracks", tr->cfg.flow_capacity);

    /* Every check has passed: commit. */
    flow_drop(tr, expired);
    commit_ended(tr, n_ended, timestamp);
    for (i = 0; i < n_next; i++)
        advance_track(tr, &tr->next[i], timestamp);
    {
        open_track *t = tr->open;

        tr->open = tr->next;
        tr->next = t;
    }
    tr->n_open = n_next;
    tr->total += new_ids;
    if (tr->frames == 0)
        tr->first_time = timestamp;
    tr->frames++;
    tr->frame = frame;
    tr->time = timestamp;
    tr->width = width;
    tr->height = height;
    tr->in_view = count;
    report_ended(tr, n_ended);
    return n_ended;
}

int
lt_traffic_flush(lt_traffic *tr)
{
    int n;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_flush: tr is NULL");
    n = tr->n_open;
    if (n == 0)
        return 0;
    /* The window already ends at the last frame's time: nothing expires. */
    if (tr->flow_len == tr->cfg.flow_capacity &&
        flow_needs_slot(tr, 0, tr->time))
        return lt_fail(LT_ERROR_FULL, "lt_traffic_flush: the flow window "
                       "already holds flow_capacity %d frames with ended "
                       "tracks", tr->cfg.flow_capacity);
    for (int i = 0; i < n; i++)
        end_path(tr, &tr->open[i], &tr->ended[i]);
    commit_ended(tr, n, tr->time);
    tr->n_open = 0;
    tr->in_view = 0;
    report_ended(tr, n);
    return n;
}

int
lt_traffic_get_stats(const lt_traffic *tr, lt_traffic_stats *out)
{
    double span;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_stats: tr is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_stats: out is NULL");
    memset(out, 0, sizeof *out);
    out->frames = tr->frames;
    out->frame = tr->frame;
    out->time = tr->time;
    out->in_view = tr->in_view;
    out->total = tr->total;
    out->completed = tr->completed;
    out->unknown = tr->unknown;
    out->flow_count = tr->flow_sum;
    span = tr->time - tr->first_time;
    if (span > tr->cfg.flow_window)
        span = tr->cfg.flow_window;
    out->flow_span = span;
    out->flow_per_minute = span > 0.0 ? (double)tr->flow_sum * 60.0 / span
                                      : 0.0;
    memcpy(out->od, tr->od, sizeof out->od);
    return LT_OK;
}

int
lt_traffic_add_line(lt_traffic *tr, int x1, int y1, int x2, int y2)
{
    const int lim = LT_TRAFFIC_LINE_LIMIT;
    count_line *l;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_add_line: tr is NULL");
    if (x1 < -lim || x1 > lim || y1 < -lim || y1 > lim || x2 < -lim ||
        x2 > lim || y2 < -lim || y2 > lim)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_add_line: (%d,%d)-(%d,%d) "
                       "has a coordinate outside -%d..%d", x1, y1, x2, y2,
                       lim, lim);
    if (x1 == x2 && y1 == y2)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_add_line: (%d,%d)-(%d,%d) "
                       "has zero length", x1, y1, x2, y2);
    if (tr->n_lines == LT_TRAFFIC_MAX_LINES)
        return lt_fail(LT_ERROR_FULL, "lt_traffic_add_line: there are "
                       "already %d lines, the most", LT_TRAFFIC_MAX_LINES);
    l = &tr->lines[tr->n_lines];
    memset(l, 0, sizeof *l);
    l->x1 = x1;
    l->y1 = y1;
    l->x2 = x2;
    l->y2 = y2;
    /* The open tracks have no side of it yet. */
    for (int i = 0; i < tr->n_open; i++) {
        tr->open[i].side[tr->n_lines] = 0;
        tr->open[i].counted[tr->n_lines] = 0;
    }
    return tr->n_lines++;
}

int
lt_traffic_clear_lines(lt_traffic *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_clear_lines: tr is NULL");
    tr->n_lines = 0;
    return LT_OK;
}

int
lt_traffic_line_count(const lt_traffic *tr)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_line_count: tr is NULL");
    return tr->n_lines;
}

int
lt_traffic_get_line(const lt_traffic *tr, int index,
                    lt_traffic_line_stats *out)
{
    const count_line *l;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_line: tr is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_line: out is NULL");
    if (index < 0 || index >= tr->n_lines)
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_get_line: index %d is "
                       "outside 0..%d", index, tr->n_lines - 1);
    l = &tr->lines[index];
    out->x1 = l->x1;
    out->y1 = l->y1;
    out->x2 = l->x2;
    out->y2 = l->y2;
    out->pos = l->pos;
    out->neg = l->neg;
    out->speeds = l->speeds;
    out->mean_kmh = l->speed_mean;
    return LT_OK;
}

int
lt_traffic_set_scale(lt_traffic *tr, double metres_per_pixel)
{
    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_set_scale: tr is NULL");
    /* Written so that NaN fails too. */
    if (!(metres_per_pixel >= 0.0 && isfinite(metres_per_pixel)))
        return lt_fail(LT_ERROR_RANGE, "lt_traffic_set_scale: %g metres per "
                       "pixel must be positive and finite, or 0 for none",
                       metres_per_pixel);
    tr->scale = metres_per_pixel;
    return LT_OK;
}

int
lt_traffic_get_speed(const lt_traffic *tr, int id, double *kmh)
{
    int lo = 0, hi;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_speed: tr is NULL");
    if (!kmh)
        return lt_fail(LT_ERROR_NULL, "lt_traffic_get_speed: kmh is NULL");
    /* open is sorted by id. */
    hi = tr->n_open - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;

        if (tr->open[mid].id == id)
            return track_speed(tr, &tr->open[mid], kmh) ? 1 : 0;
        if (tr->open[mid].id < id)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    *kmh = 0.0;
    return lt_fail(LT_ERROR_NOT_FOUND, "lt_traffic_get_speed: no open track "
                   "has id %d", id);
}
