/* libFuzzer target: lt-targets.h.  The input up to its first NUL byte is a
 * targets list, read with lt_targets_next and checked against a reference
 * parser written the way templatetrack's used to be (split at ';', strip,
 * strtoll), item by item: same points, same malformed items, same offsets.
 * What follows the NUL, if there is one, drives the vehicle rule: a tracker of random size and settings
 * with random targets, moved by a few updates, and random detections
 * (boxes anywhere, centres in and out of them, NaN), each verdict checked
 * against the rule computed here from lt_tracker_get; a vehicle found new
 * must be addable at the returned point (its template fits) and is then
 * tracked.  The same text is also read as a count lines list with
 * lt_traffic_lines_next, whose items of four numbers must be exactly those
 * that split at their second ',' into two points of the reference. */
#include <errno.h>
#include <limits.h>
#include <stdbool.h>

#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_TEXT 4096
#define MAX_SIDE 96

/* GLib's g_ascii_isspace, which the element's parser used. */
static bool ref_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\f' || c == '\r';
}

/* The old parse_point: strtoll (which skips isspace, \v included, in the C
 * locale) for each number, spaces, ',', spaces, and the end. */
static bool ref_point(const char *s, int *x, int *y)
{
    char *end;
    long long vx, vy;

    errno = 0;
    vx = strtoll(s, &end, 10);
    if (end == s)
        return false;
    while (ref_space(*end))
        end++;
    if (*end != ',')
        return false;
    s = end + 1;
    vy = strtoll(s, &end, 10);
    if (end == s)
        return false;
    while (ref_space(*end))
        end++;
    if (*end != '\0' || vx < 0 || vy < 0 || vx > INT_MAX || vy > INT_MAX)
        return false;
    *x = (int)vx;
    *y = (int)vy;
    return true;
}

/* The reference's next ';'-separated piece of text[0..len) from *a: *b
 * its end (the ';' or len), [*s, *e) its bounds with spaces stripped, and,
 * when it is not blank, a copy in item (MAX_TEXT + 1 bytes); *a moves past
 * the ';'.  Returns false for a blank piece. */
static bool ref_piece(const char *text, size_t len, size_t *a, size_t *b,
                      size_t *s, size_t *e, char *item)
{
    size_t end = *a, from = *a, to;

    while (end < len && text[end] != ';')
        end++;
    to = end;
    while (from < to && ref_space(text[from]))
        from++;
    while (to > from && ref_space(text[to - 1]))
        to--;
    *a = end + 1;
    *b = end;
    *s = from;
    *e = to;
    if (from == to)
        return false;
    memcpy(item, text + from, to - from);
    item[to - from] = '\0';
    return true;
}

static void fuzz_list(const char *text, size_t len)
{
    static char item[MAX_TEXT + 1];
    lt_target_item it;
    size_t pos = 0, a = 0;
    int ret;

    /* The reference walks the ';'-separated pieces; lt_targets_next must
     * give one result per piece that is not blank, in order. */
    while (a <= len) {
        size_t b, s, e;
        int rx = -1, ry = -1;
        bool good;

        if (!ref_piece(text, len, &a, &b, &s, &e, item))
            continue;
        good = ref_point(item, &rx, &ry);

        memset(&it, 0xa5, sizeof it);
        ret = lt_targets_next(text, &pos, &it);
        FZ_CHECK(ret == (good ? 1 : LT_ERROR_PARSE),
                 "item \"%s\" at %zu: %d, the reference says %s", item, s,
                 ret, good ? "a point" : "malformed");
        FZ_CHECK(it.start == s && it.length == e - s,
                 "item \"%s\" at %zu+%zu, reported at %zu+%zu", item, s,
                 e - s, it.start, it.length);
        FZ_CHECK(pos == (b < len ? b + 1 : len), "pos %zu after the item "
                 "ending at %zu", pos, b);
        if (good)
            FZ_CHECK(it.x == rx && it.y == ry, "\"%s\": (%d,%d), the "
                     "reference (%d,%d)", item, it.x, it.y, rx, ry);
    }
    ret = lt_targets_next(text, &pos, &it);
    FZ_CHECK(ret == 0 && pos == len, "end: %d, pos %zu of %zu", ret, pos,
             len);
    FZ_CHECK(lt_targets_next(text, &pos, &it) == 0 && pos == len,
             "the end is not the end");
    pos = len + 1;
    FZ_CHECK(lt_targets_next(text, &pos, &it) == LT_ERROR_RANGE &&
                 pos == len + 1, "pos beyond the end accepted");
}

/* The lines list: a piece is a line when its two halves around its second
 * ',' are points. */
static void fuzz_lines(const char *text, size_t len)
{
    static char item[MAX_TEXT + 1];
    lt_traffic_line_item it;
    size_t pos = 0, a = 0;
    int ret;

    while (a <= len) {
        size_t b, s, e, c;
        int v[4] = { -1, -1, -1, -1 }, commas = 0;
        bool good = false;

        if (!ref_piece(text, len, &a, &b, &s, &e, item))
            continue;
        for (c = 0; item[c] && commas < 2; c++)
            commas += item[c] == ',';
        if (commas == 2) {
            item[c - 1] = '\0';
            good = ref_point(item, &v[0], &v[1]) &&
                   ref_point(item + c, &v[2], &v[3]);
            item[c - 1] = ',';
        }
        memset(&it, 0xa5, sizeof it);
        ret = lt_traffic_lines_next(text, &pos, &it);
        FZ_CHECK(ret == (good ? 1 : LT_ERROR_PARSE),
                 "line \"%s\" at %zu: %d, the reference says %s", item, s,
                 ret, good ? "a line" : "malformed");
        FZ_CHECK(it.start == s && it.length == e - s,
                 "line \"%s\" at %zu+%zu, reported at %zu+%zu", item, s,
                 e - s, it.start, it.length);
        FZ_CHECK(pos == (b < len ? b + 1 : len), "pos %zu after the line "
                 "ending at %zu", pos, b);
        if (good)
            FZ_CHECK(it.x1 == v[0] && it.y1 == v[1] && it.x2 == v[2] &&
                         it.y2 == v[3], "\"%s\": (%d,%d)-(%d,%d), the "
                     "reference (%d,%d)-(%d,%d)", item, it.x1, it.y1, it.x2,
                     it.y2, v[0], v[1], v[2], v[3]);
    }
    ret = lt_traffic_lines_next(text, &pos, &it);
    FZ_CHECK(ret == 0 && pos == len, "lines end: %d, pos %zu of %zu", ret,
             pos, len);
}

/* The verdict of the rule of lt-targets.h, from the tracker's tracks. */
static int ref_verdict(const lt_tracker *tr, const lt_tracker_config *cfg,
                       const lt_vehicle *v, int *px, int *py)
{
    int64_t bx = v->x, by = v->y, bw = v->w, bh = v->h;
    int64_t n = cfg->template_size, m = cfg->search_size / 2 + 1, x, y;
    int count = lt_tracker_count(tr);

    if (!isfinite(v->cx) || !isfinite(v->cy))
        return LT_ERROR_RANGE;
    if (!(bw > 0 && bh > 0 && bx > 0 && by > 0 && bx + bw < cfg->width &&
          by + bh < cfg->height))
        return LT_VEHICLE_PARTLY_IN_VIEW;
    if (!(v->cx >= (double)bx && v->cx <= (double)(bx + bw - 1) &&
          v->cy >= (double)by && v->cy <= (double)(by + bh - 1)))
        return LT_ERROR_RANGE;
    x = (int64_t)floor(v->cx + 0.5);
    y = (int64_t)floor(v->cy + 0.5);
    if (x - n / 2 < m || y - n / 2 < m || x - n / 2 + n + m > cfg->width ||
        y - n / 2 + n + m > cfg->height)
        return LT_VEHICLE_NEAR_EDGE;
    for (int i = 0; i < count; i++) {
        lt_track t;

        FZ_CHECK(lt_tracker_get(tr, i, &t) == LT_OK, "track %d", i);
        if ((t.x - x) * (t.x - x) + (t.y - y) * (t.y - y) <= n * n ||
            (t.x >= bx && t.x < bx + bw && t.y >= by && t.y < by + bh))
            return LT_VEHICLE_TRACKED;
    }
    *px = (int)x;
    *py = (int)y;
    return LT_VEHICLE_NEW;
}

static void fuzz_vehicles(fz_reader *r)
{
    static uint8_t frame[MAX_SIDE * MAX_SIDE];
    lt_tracker_config cfg;
    lt_tracker *tr = NULL;
    lt_image img;
    int w = fz_range(r, 1, MAX_SIDE), h = fz_range(r, 1, MAX_SIDE);
    int targets, updates, vehicles;

    lt_tracker_config_init(&cfg, w, h);
    if (fz_u8(r) & 1)
        cfg.template_size = fz_range(r, 1, 32);
    if (fz_u8(r) & 1)
        cfg.search_size = fz_range(r, 1, MAX_SIDE);
    cfg.capacity = fz_range(r, 1, 8);
    if (lt_tracker_new(&cfg, &tr) < 0) {
        FZ_CHECK(tr == NULL, "a failed lt_tracker_new gave a tracker");
        return;
    }
    FZ_CHECK(lt_tracker_get_config(tr, &cfg) == LT_OK, "get_config");
    fz_fill(r, frame, (size_t)w * h);
    lt_image_init(&img, frame, w, w, h, LT_FORMAT_GRAY8);

    targets = fz_range(r, 0, 8);
    for (int i = 0; i < targets; i++)
        lt_tracker_add(tr, &img, fz_range(r, 0, w - 1), fz_range(r, 0, h - 1));
    /* An update searches every target's window: only with small windows,
     * which are most of those that leave room for a target anyway, so that
     * the run stays fast. */
    updates = cfg.search_size <= 24 ? fz_range(r, 0, 2) : 0;
    for (int i = 0; i < updates; i++) {
        /* The picture shifted by a pixel or two, so the tracks move. */
        size_t k = (size_t)fz_range(r, 1, 2);

        if (k < (size_t)w * h)
            memmove(frame + k, frame, (size_t)w * h - k);
        FZ_CHECK(lt_tracker_update(tr, &img) >= 0, "update: %s",
                 lt_last_error());
    }

    vehicles = fz_range(r, 0, 16);
    for (int i = 0; i < vehicles; i++) {
        lt_vehicle v;
        int x = -1, y = -1, rx = -1, ry = -1, ret, want;

        if (fz_u8(r) & 1) {
            v.x = fz_u32(r);
            v.y = fz_u32(r);
            v.w = fz_u32(r);
            v.h = fz_u32(r);
        } else {
            v.x = (uint32_t)fz_range(r, 0, w);
            v.y = (uint32_t)fz_range(r, 0, h);
            v.w = (uint32_t)fz_range(r, 0, w);
            v.h = (uint32_t)fz_range(r, 0, h);
        }
        if (fz_u8(r) & 3) {
            /* Mostly in the box, sometimes a pixel outside it. */
            v.cx = fz_double(r, (double)v.x - 1, (double)v.x + v.w);
            v.cy = fz_double(r, (double)v.y - 1, (double)v.y + v.h);
        } else {
            v.cx = fz_double(r, -10, MAX_SIDE + 10);
            v.cy = fz_double(r, -10, MAX_SIDE + 10);
        }
        want = ref_verdict(tr, &cfg, &v, &rx, &ry);
        ret = lt_targets_check_vehicle(tr, &v, &x, &y);
        FZ_CHECK(ret == want, "vehicle %ux%u at (%u,%u), centre (%g,%g), "
                 "%dx%d frame, N_t %d, N_search %d: %d, expected %d",
                 (unsigned)v.w, (unsigned)v.h, (unsigned)v.x, (unsigned)v.y,
                 v.cx, v.cy, w, h, cfg.template_size, cfg.search_size, ret,
                 want);
        if (ret != LT_VEHICLE_NEW) {
            FZ_CHECK(x == -1 && y == -1, "point set for verdict %d", ret);
            continue;
        }
        FZ_CHECK(x == rx && y == ry, "(%d,%d), expected (%d,%d)", x, y, rx,
                 ry);
        ret = lt_tracker_add(tr, &img, x, y);
        if (ret == LT_ERROR_FULL) {
            FZ_CHECK(lt_tracker_count(tr) == cfg.capacity, "full at %d of %d",
                     lt_tracker_count(tr), cfg.capacity);
            continue;
        }
        FZ_CHECK(ret > 0, "a new vehicle at (%d,%d) cannot be added: %s", x,
                 y, lt_last_error());
        FZ_CHECK(lt_targets_check_vehicle(tr, &v, NULL, NULL) ==
                     LT_VEHICLE_TRACKED, "the vehicle just added is not "
                 "tracked");
    }
    lt_tracker_free(tr);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char text[MAX_TEXT + 1];
    const uint8_t *nul = memchr(data, 0, size);
    size_t whole = nul ? (size_t)(nul - data) : size;
    size_t len = whole < MAX_TEXT ? whole : MAX_TEXT;
    fz_reader r;

    memcpy(text, data, len);
    text[len] = '\0';
    fuzz_list(text, len);
    fuzz_lines(text, len);

    /* What follows the NUL, if there is one, is for the vehicles: an input
     * without one is a list alone, and runs faster. */
    if (nul) {
        r.p = nul + 1;
        r.left = size - whole - 1;
        fuzz_vehicles(&r);
    }
    return 0;
}
