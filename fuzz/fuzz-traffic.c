/* libFuzzer target: the traffic measures fed random track lists (ids that
 * repeat, come and go, positions outside the frame, frame indices and
 * times that go back or are NaN).  A refused update must change nothing;
 * the counts must stay consistent: completed is the sum of the
 * origin-destination table, and the callback sees exactly the tracks
 * each call says ended.  Count lines (random, some of zero length) and a
 * scale for speeds: a line's counts never go down nor change on a refused
 * call, its mean speed is finite and >= 0 over at most pos + neg
 * crossings, and every open track's speed is unknown or finite and >= 0. */
#include <math.h>
#include <stdbool.h>

#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_TRACKS 24

typedef struct {
    int calls;
    int last_id;
} cb_state;

static void end_cb(const lt_traffic_path *p, void *user)
{
    cb_state *st = user;

    FZ_CHECK(p->id >= 1, "path id %d", p->id);
    FZ_CHECK(p->id > st->last_id, "ids not increasing: %d after %d", p->id,
             st->last_id);
    FZ_CHECK(p->origin >= LT_SIDE_UNKNOWN && p->origin < LT_SIDE_COUNT &&
                 p->destination >= LT_SIDE_UNKNOWN &&
                 p->destination < LT_SIDE_COUNT,
             "sides %d %d", (int)p->origin, (int)p->destination);
    FZ_CHECK(p->first_frame <= p->last_frame && p->first_time <= p->last_time,
             "path %d runs backwards", p->id);
    st->last_id = p->id;
    st->calls++;
}

static void snap_lines(const lt_traffic *tr, lt_traffic_line_stats *ls,
                       int n)
{
    for (int k = 0; k < n; k++) {
        int rc = lt_traffic_get_line(tr, k, &ls[k]);

        FZ_CHECK(rc == 0, "get_line %d: %d", k, rc);
        FZ_CHECK(ls[k].pos >= 0 && ls[k].neg >= 0 && ls[k].speeds >= 0 &&
                     ls[k].speeds <= ls[k].pos + ls[k].neg &&
                     isfinite(ls[k].mean_kmh) && ls[k].mean_kmh >= 0,
                 "line %d: pos %lld neg %lld speeds %lld mean %g", k,
                 (long long)ls[k].pos, (long long)ls[k].neg,
                 (long long)ls[k].speeds, ls[k].mean_kmh);
    }
}

static void check_stats(const lt_traffic_stats *s)
{
    int64_t sum = 0;
    int i, j;

    for (i = 0; i < LT_SIDE_COUNT; i++)
        for (j = 0; j < LT_SIDE_COUNT; j++) {
            FZ_CHECK(s->od[i][j] >= 0, "od[%d][%d] %lld", i, j,
                     (long long)s->od[i][j]);
            sum += s->od[i][j];
        }
    FZ_CHECK(s->unknown >= 0 && sum + s->unknown == s->completed,
             "od sums to %lld, unknown %lld, completed %lld",
             (long long)sum, (long long)s->unknown, (long long)s->completed);
    FZ_CHECK(s->flow_count >= 0 && s->flow_count <= s->completed,
             "flow_count %lld of %lld", (long long)s->flow_count,
             (long long)s->completed);
    FZ_CHECK(s->flow_span >= 0 && s->flow_per_minute >= 0 &&
                 s->flow_per_minute == s->flow_per_minute,
             "flow %g over %g", s->flow_per_minute, s->flow_span);
    FZ_CHECK(s->in_view >= 0 && s->total >= 0, "in_view %d total %lld",
             s->in_view, (long long)s->total);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size};
    lt_traffic_config cfg;
    lt_traffic *tr = NULL;
    lt_traffic_stats before, after;
    lt_track tracks[MAX_TRACKS];
    cb_state st = {0, 0};
    int64_t frame = 0;
    double t = 0;
    int steps, i, rc, w, h, n_lines, tries;
    lt_traffic_line_stats lines_before[6], lines_after[6];

    lt_traffic_config_init(&cfg);
    if (fz_u8(&r) & 1) {
        cfg.capacity = fz_int(&r, 1, MAX_TRACKS);
        cfg.flow_window = fz_double(&r, 0, 10);
        cfg.flow_capacity = fz_int(&r, 1, 16);
        cfg.id_memory = fz_int(&r, 0, 16);
        cfg.edge_margin = fz_int(&r, -1, 40);
        /* Valid but large settings only cost memory; keep them small. */
        if (cfg.capacity > 4096)
            cfg.capacity %= 4096;
        if (cfg.flow_capacity > 4096)
            cfg.flow_capacity %= 4096;
        if (cfg.id_memory > 4096)
            cfg.id_memory %= 4096;
    }
    rc = lt_traffic_new(&cfg, &tr);
    if (rc < 0) {
        FZ_CHECK(!tr || rc == 0, "new: *out set on error");
        FZ_CHECK(*lt_last_error() != '\0', "new: rc %d, no message", rc);
        return 0;
    }
    lt_traffic_set_end_callback(tr, end_cb, &st);
    w = fz_range(&r, 1, 200);
    h = fz_range(&r, 1, 200);
    n_lines = 0;
    tries = fz_range(&r, 0, 6);
    for (i = 0; i < tries; i++) {
        int x1 = fz_int(&r, -10, 210), y1 = fz_int(&r, -10, 210);
        int x2 = fz_int(&r, -10, 210), y2 = fz_int(&r, -10, 210);
        const int lim = LT_TRAFFIC_LINE_LIMIT;
        bool ok = !(x1 == x2 && y1 == y2) && x1 >= -lim && x1 <= lim &&
                  y1 >= -lim && y1 <= lim && x2 >= -lim && x2 <= lim &&
                  y2 >= -lim && y2 <= lim;

        rc = lt_traffic_add_line(tr, x1, y1, x2, y2);
        FZ_CHECK(ok ? rc == n_lines : rc == LT_ERROR_RANGE,
                 "add_line (%d,%d)-(%d,%d): %d", x1, y1, x2, y2, rc);
        if (rc >= 0)
            n_lines++;
    }
    FZ_CHECK(lt_traffic_line_count(tr) == n_lines, "line count");
    rc = lt_traffic_set_scale(tr, fz_double(&r, -1, 2));
    FZ_CHECK(rc == 0 || rc == LT_ERROR_RANGE, "set_scale %d", rc);

    steps = fz_range(&r, 1, 64);
    for (i = 0; i < steps; i++) {
        int op = fz_u8(&r) % 16, count, j, fw = w, fh = h;
        int64_t fidx = frame + 1;
        double ts = t + fz_range(&r, 0, 8) * 0.25;

        lt_traffic_get_stats(tr, &before);
        snap_lines(tr, lines_before, n_lines);
        st.calls = 0;
        st.last_id = 0;
        if (op == 0) {
            rc = lt_traffic_flush(tr);
        } else if (op == 1) {
            rc = lt_traffic_reset(tr);
            FZ_CHECK(rc == 0, "reset %d", rc);
            frame = 0;
            t = 0;
            lt_traffic_get_stats(tr, &after);
            FZ_CHECK(after.total == 0 && after.completed == 0 &&
                         after.frames == 0, "reset kept counts");
            continue;
        } else {
            count = fz_int(&r, 0, 6);
            if (op == 2) {
                /* Something out of order or out of the frame. */
                switch (fz_u8(&r) % 4) {
                case 0:
                    fidx = frame - fz_range(&r, 0, 2);
                    break;
                case 1:
                    ts = fz_double(&r, t - 2, t + 2);
                    break;
                default:
                    fw = fz_int(&r, 1, 200);
                    fh = fz_int(&r, 1, 200);
                    break;
                }
            }
            for (j = 0; j < count && j < MAX_TRACKS; j++) {
                memset(&tracks[j], 0, sizeof tracks[j]);
                tracks[j].id = fz_int(&r, 1, 12);
                tracks[j].x = fz_int(&r, 0, w - 1);
                tracks[j].y = fz_int(&r, 0, h - 1);
            }
            if (count > MAX_TRACKS && count <= cfg.capacity)
                count = MAX_TRACKS;
            rc = lt_traffic_update(tr, fidx, ts, fw, fh,
                                   fz_u8(&r) == 0 ? NULL : tracks, count);
            if (rc >= 0) {
                frame = fidx;
                t = ts;
            }
        }
        lt_traffic_get_stats(tr, &after);
        check_stats(&after);
        snap_lines(tr, lines_after, n_lines);
        for (j = 0; j < n_lines; j++)
            FZ_CHECK(lines_after[j].pos >= lines_before[j].pos &&
                         lines_after[j].neg >= lines_before[j].neg &&
                         (rc >= 0 || memcmp(&lines_after[j],
                                            &lines_before[j],
                                            sizeof lines_after[j]) == 0),
                     "line %d went down or changed on refusal", j);
        if (rc >= 0 && op != 0)
            for (j = 0; j < count && j < MAX_TRACKS; j++) {
                double kmh = -1;
                int known = lt_traffic_get_speed(tr, tracks[j].id, &kmh);

                FZ_CHECK((known == 0 && kmh == 0) ||
                             (known == 1 && isfinite(kmh) && kmh >= 0),
                         "speed of %d: %d, %g", tracks[j].id, known, kmh);
            }
        if (rc < 0) {
            FZ_CHECK(*lt_last_error() != '\0', "rc %d, no message", rc);
            FZ_CHECK(memcmp(&before, &after, sizeof before) == 0,
                     "a refused call (%d: %s) changed the stats", rc,
                     lt_last_error());
            FZ_CHECK(st.calls == 0, "callback on a refused call");
        } else {
            FZ_CHECK(st.calls == rc, "%d ended, %d callbacks", rc, st.calls);
            FZ_CHECK(after.completed == before.completed + rc,
                     "completed %lld -> %lld with %d ended",
                     (long long)before.completed, (long long)after.completed,
                     rc);
            FZ_CHECK(after.total >= before.total, "total went down");
            if (op != 0)
                FZ_CHECK(after.frames == before.frames + 1 &&
                             after.in_view == count,
                         "frames %lld in_view %d after %d tracks",
                         (long long)after.frames, after.in_view, count);
        }
    }
    lt_traffic_free(tr);
    return 0;
}
