/* libtrack: the targets list and the rule that makes vehicle detections
 * new targets (see lt-targets.h for both definitions). */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "lt-private.h"

/* The spaces of lt-targets.h: GLib's g_ascii_isspace(), which the
 * element's parser used before this one, and for the skip just before a
 * number also \v, as strtoll() and g_ascii_strtoll() skip it. */
static bool
is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\f' || c == '\r';
}

/* Reads an optionally signed decimal number of s[*i .. end), saturating
 * far beyond int's range.  false if there is no digit. */
static bool
read_number(const char *s, size_t *i, size_t end, int64_t *out)
{
    size_t k = *i;
    int64_t v = 0;
    bool neg = false;

    while (k < end && (is_space(s[k]) || s[k] == '\v'))
        k++;
    if (k < end && (s[k] == '+' || s[k] == '-'))
        neg = s[k++] == '-';
    if (k >= end || s[k] < '0' || s[k] > '9')
        return false;
    for (; k < end && s[k] >= '0' && s[k] <= '9'; k++)
        if (v <= INT_MAX)
            v = v * 10 + (s[k] - '0');
    *out = neg ? -v : v;
    *i = k;
    return true;
}

static void
skip_spaces(const char *s, size_t *i, size_t end)
{
    while (*i < end && is_space(s[*i]))
        (*i)++;
}

static const char *const ordinals[] = { "first", "second", "third",
                                        "fourth" };
static const char *const commas[] = { "", "second ", "third " };

/* Parses s[start .. end), an item without spaces around it, as n (2 or
 * 4) numbers separated by ',', each 0..INT_MAX, into v. */
static int
parse_item(const char *fn, const char *s, size_t start, size_t end, int *v,
           int n)
{
    size_t i = start;
    int64_t vv[4];
    int k;

    for (k = 0; k < n; k++) {
        if (k > 0) {
            skip_spaces(s, &i, end);
            if (i >= end || s[i] != ',')
                return lt_fail(LT_ERROR_PARSE, "%s: \"%.*s\" has no ',' "
                               "after its %s number", fn, (int)(end - start),
                               s + start, ordinals[k - 1]);
            i++;
        }
        if (!read_number(s, &i, end, &vv[k]))
            return k == 0
                ? lt_fail(LT_ERROR_PARSE, "%s: \"%.*s\" does not start with "
                          "a number", fn, (int)(end - start), s + start)
                : lt_fail(LT_ERROR_PARSE, "%s: \"%.*s\" has no number after "
                          "its %s','", fn, (int)(end - start), s + start,
                          commas[k - 1]);
    }
    if (i != end)
        return lt_fail(LT_ERROR_PARSE, "%s: \"%.*s\" goes on after its %s "
                       "number", fn, (int)(end - start), s + start,
                       ordinals[n - 1]);
    for (k = 0; k < n; k++)
        if (vv[k] < 0 || vv[k] > INT_MAX)
            return lt_fail(LT_ERROR_PARSE, "%s: \"%.*s\" is outside "
                           "0..%d", fn, (int)(end - start), s + start,
                           INT_MAX);
    for (k = 0; k < n; k++)
        v[k] = (int)vv[k];
    return 1;
}

/* The next item of a list of n-number items (lt_targets_next's rules). */
static int
next_item(const char *fn, const char *text, size_t *pos, size_t *istart,
          size_t *ilength, int *v, int n)
{
    size_t i, start, end;

    if (!text)
        return lt_fail(LT_ERROR_NULL, "%s: text is NULL", fn);
    if (!pos)
        return lt_fail(LT_ERROR_NULL, "%s: pos is NULL", fn);
    if (!istart)
        return lt_fail(LT_ERROR_NULL, "%s: item is NULL", fn);
    /* memchr stops at the first NUL: text need not be *pos bytes long. */
    if (*pos > 0 && memchr(text, '\0', *pos))
        return lt_fail(LT_ERROR_RANGE, "%s: pos %zu is beyond the end of the "
                       "text (%zu bytes)", fn, *pos, strlen(text));

    for (i = *pos;; i = end + 1) {
        start = i;
        while (text[start] != '\0' && text[start] != ';' &&
               is_space(text[start]))
            start++;
        end = start;
        while (text[end] != '\0' && text[end] != ';')
            end++;
        if (end > start)
            break;
        if (text[end] == '\0') {
            *pos = end;
            return 0;
        }
    }
    *pos = text[end] == ';' ? end + 1 : end;

    i = end;
    while (i > start && is_space(text[i - 1]))
        i--;
    *istart = start;
    *ilength = i - start;
    return parse_item(fn, text, start, i, v, n);
}

int
lt_targets_next(const char *text, size_t *pos, lt_target_item *item)
{
    int v[2], ret;

    ret = next_item("lt_targets_next", text, pos,
                    item ? &item->start : NULL, item ? &item->length : NULL,
                    v, 2);
    if (ret == 1) {
        item->x = v[0];
        item->y = v[1];
    }
    return ret;
}

int
lt_traffic_lines_next(const char *text, size_t *pos,
                      lt_traffic_line_item *item)
{
    int v[4], ret;

    ret = next_item("lt_traffic_lines_next", text, pos,
                    item ? &item->start : NULL, item ? &item->length : NULL,
                    v, 4);
    if (ret == 1) {
        item->x1 = v[0];
        item->y1 = v[1];
        item->x2 = v[2];
        item->y2 = v[3];
    }
    return ret;
}

static bool
vehicle_tracked(const lt_tracker *tr, const lt_vehicle *v, int x, int y,
                int n)
{
    int count = lt_tracker_count(tr);

    if (lt_tracker_find_nearest(tr, x, y, n) > 0)
        return true;
    for (int i = 0; i < count; i++) {
        lt_track t;

        lt_tracker_get(tr, i, &t);
        /* The box is in view, so it and its sums are below 65536. */
        if (t.x >= (int)v->x && t.x < (int)(v->x + v->w) &&
            t.y >= (int)v->y && t.y < (int)(v->y + v->h))
            return true;
    }
    return false;
}

int
lt_targets_check_vehicle(const lt_tracker *tr, const lt_vehicle *v, int *x,
                         int *y)
{
    lt_tracker_config cfg;
    int ret, n, margin, px, py, tx, ty;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_targets_check_vehicle: tracker is "
                       "NULL");
    if (!v)
        return lt_fail(LT_ERROR_NULL, "lt_targets_check_vehicle: vehicle is "
                       "NULL");
    if (!isfinite(v->cx) || !isfinite(v->cy))
        return lt_fail(LT_ERROR_RANGE, "lt_targets_check_vehicle: centre "
                       "(%g,%g) is not finite", v->cx, v->cy);
    ret = lt_tracker_get_config(tr, &cfg);
    if (ret < 0)
        return ret;

    /* 1. Wholly in view. */
    if (v->w == 0 || v->h == 0 || v->x == 0 || v->y == 0 ||
        (int64_t)v->x + v->w >= cfg.width ||
        (int64_t)v->y + v->h >= cfg.height)
        return LT_VEHICLE_PARTLY_IN_VIEW;
    if (v->cx < v->x || v->cx > v->x + (double)v->w - 1 ||
        v->cy < v->y || v->cy > v->y + (double)v->h - 1)
        return lt_fail(LT_ERROR_RANGE, "lt_targets_check_vehicle: centre "
                       "(%g,%g) is outside the box %ux%u at (%u,%u)", v->cx,
                       v->cy, (unsigned)v->w, (unsigned)v->h,
                       (unsigned)v->x, (unsigned)v->y);

    /* 2. The template far enough inside every edge. */
    n = cfg.template_size;
    margin = cfg.search_size / 2 + 1;
    px = (int)floor(v->cx + 0.5);
    py = (int)floor(v->cy + 0.5);
    tx = px - n / 2;
    ty = py - n / 2;
    if (tx < margin || ty < margin || tx + n + margin > cfg.width ||
        ty + n + margin > cfg.height)
        return LT_VEHICLE_NEAR_EDGE;

    /* 3. Not followed already. */
    if (vehicle_tracked(tr, v, px, py, n))
        return LT_VEHICLE_TRACKED;
    if (x)
        *x = px;
    if (y)
        *y = py;
    return LT_VEHICLE_NEW;
}

int
lt_targets_confirm_vehicle(lt_tracker *tr, const lt_vehicle *v)
{
    lt_tracker_config cfg;
    int ret, count, confirmed = 0;
    double px, py;

    if (!tr)
        return lt_fail(LT_ERROR_NULL, "lt_targets_confirm_vehicle: tracker "
                       "is NULL");
    if (!v)
        return lt_fail(LT_ERROR_NULL, "lt_targets_confirm_vehicle: vehicle "
                       "is NULL");
    if (!isfinite(v->cx) || !isfinite(v->cy))
        return lt_fail(LT_ERROR_RANGE, "lt_targets_confirm_vehicle: centre "
                       "(%g,%g) is not finite", v->cx, v->cy);
    ret = lt_tracker_get_config(tr, &cfg);
    if (ret < 0)
        return ret;
    /* Rule 3's test, in 64 bits and doubles: here the box may be anything
     * a detector sent, in view or not. */
    px = floor(v->cx + 0.5);
    py = floor(v->cy + 0.5);
    count = lt_tracker_count(tr);
    for (int i = 0; i < count; i++) {
        lt_track t;
        double dx, dy;

        lt_tracker_get(tr, i, &t);
        dx = t.x - px;
        dy = t.y - py;
        if (dx * dx + dy * dy <= (double)cfg.template_size * cfg.template_size ||
            (t.x >= (int64_t)v->x && t.x < (int64_t)v->x + v->w &&
             t.y >= (int64_t)v->y && t.y < (int64_t)v->y + v->h)) {
            lt_tracker_confirm(tr, t.id);
            confirmed++;
        }
    }
    return confirmed;
}

const char *
lt_vehicle_verdict_name(int verdict)
{
    static const char *const names[] = {
        [LT_VEHICLE_NEW] = "new",
        [LT_VEHICLE_PARTLY_IN_VIEW] = "partly in view",
        [LT_VEHICLE_NEAR_EDGE] = "near an edge",
        [LT_VEHICLE_TRACKED] = "tracked",
    };

    if (verdict < 0 || verdict >= (int)(sizeof names / sizeof names[0]))
        return NULL;
    return names[verdict];
}
