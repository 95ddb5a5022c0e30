/* Tests of the traffic measures: nearest sides and their tie rule, the
 * origin-destination table, vehicles in view, distinct totals with ids that
 * come back, the flow over its window, the end of a stream, capacities, a
 * seeded random run against a plain model, and every argument check. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"

/* math.h gives float constants; these tests pass doubles. */
#define DNAN ((double)NAN)
#define DINF ((double)INFINITY)

#define assert_error_names(text) \
    assert_true(strstr(lt_last_error(), (text)) != NULL)

enum { N = LT_SIDE_NORTH, E = LT_SIDE_EAST, S = LT_SIDE_SOUTH,
       W = LT_SIDE_WEST };

/* Frames are 100 x 80 unless said otherwise. */
#define FW 100
#define FH 80

/* A point next to each side of a FW x FH frame. */
static const int side_x[4] = { [N] = 50, [E] = 99, [S] = 50, [W] = 0 };
static const int side_y[4] = { [N] = 0, [E] = 40, [S] = 79, [W] = 40 };

static lt_track
track_at(int id, int x, int y)
{
    lt_track t;

    memset(&t, 0, sizeof t);
    t.id = id;
    t.x = x;
    t.y = y;
    return t;
}

static lt_traffic *
new_traffic(int capacity, double window, int flow_capacity, int id_memory)
{
    lt_traffic_config cfg;
    lt_traffic *tr = NULL;

    lt_traffic_config_init(&cfg);
    cfg.capacity = capacity;
    cfg.flow_window = window;
    cfg.flow_capacity = flow_capacity;
    cfg.id_memory = id_memory;
    assert_int_equal(lt_traffic_new(&cfg, &tr), LT_OK);
    assert_non_null(tr);
    return tr;
}

static lt_traffic_stats
stats_of(const lt_traffic *tr)
{
    lt_traffic_stats st;

    assert_int_equal(lt_traffic_get_stats(tr, &st), LT_OK);
    return st;
}

static void
assert_stats_equal(const lt_traffic_stats *a, const lt_traffic_stats *b)
{
    assert_int_equal(a->frames, b->frames);
    assert_int_equal(a->frame, b->frame);
    assert_true(a->time == b->time);
    assert_int_equal(a->in_view, b->in_view);
    assert_int_equal(a->total, b->total);
    assert_int_equal(a->completed, b->completed);
    assert_int_equal(a->flow_count, b->flow_count);
    assert_true(a->flow_span == b->flow_span);
    assert_true(a->flow_per_minute == b->flow_per_minute);
    for (int o = 0; o < LT_SIDE_COUNT; o++)
        for (int d = 0; d < LT_SIDE_COUNT; d++)
            assert_int_equal(a->od[o][d], b->od[o][d]);
}

/* Paths reported through the callback. */
typedef struct {
    lt_traffic_path paths[256];
    int n;
    lt_traffic *tr;            /* to read stats from inside the callback */
    int64_t completed_seen[256];
} path_log;

static void
log_path(const lt_traffic_path *p, void *user_data)
{
    path_log *log = user_data;

    assert_true(log->n < 256);
    if (log->tr)
        log->completed_seen[log->n] = stats_of(log->tr).completed;
    log->paths[log->n++] = *p;
}

static void
test_sides(void **state)
{
    (void)state;
    assert_string_equal(lt_traffic_side_name(LT_SIDE_NORTH), "north");
    assert_string_equal(lt_traffic_side_name(LT_SIDE_EAST), "east");
    assert_string_equal(lt_traffic_side_name(LT_SIDE_SOUTH), "south");
    assert_string_equal(lt_traffic_side_name(LT_SIDE_WEST), "west");
    assert_null(lt_traffic_side_name(LT_SIDE_COUNT));
    assert_string_equal(lt_traffic_side_name(LT_SIDE_UNKNOWN), "unknown");
    assert_null(lt_traffic_side_name((lt_side)-2));

    for (int s = 0; s < 4; s++)
        assert_int_equal(lt_traffic_nearest_side(FW, FH, side_x[s],
                                                 side_y[s]), s);
    /* Interior points: pixel distances, not fractions of the frame. */
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 50, 39), N);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 50, 40), S);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 38, 40), W);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 61, 40), E);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 59, 40), S);
    /* Ties: north, then east, then south, then west. */
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 0, 0), N);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 60, 40), E);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 39, 40), S);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 99, 0), N);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 99, 79), E);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 0, 79), S);
    assert_int_equal(lt_traffic_nearest_side(5, 5, 2, 2), N);
    assert_int_equal(lt_traffic_nearest_side(5, 5, 3, 2), E);
    assert_int_equal(lt_traffic_nearest_side(5, 5, 2, 3), S);
    assert_int_equal(lt_traffic_nearest_side(5, 5, 1, 3), S);
    assert_int_equal(lt_traffic_nearest_side(5, 5, 1, 2), W);
    assert_int_equal(lt_traffic_nearest_side(1, 1, 0, 0), N);
    assert_int_equal(lt_traffic_nearest_side(10, 1, 0, 0), N);
    assert_int_equal(lt_traffic_nearest_side(1, 10, 0, 9), E);

    assert_int_equal(lt_traffic_nearest_side(0, 10, 0, 0), LT_ERROR_SIZE);
    assert_string_equal(lt_last_error(), "lt_traffic_nearest_side: frame "
                        "0x10 is outside 1x1..65536x65536");
    assert_int_equal(lt_traffic_nearest_side(10, 65537, 0, 0), LT_ERROR_SIZE);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 100, 0), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_traffic_nearest_side: (100,0) "
                        "is outside the 100x80 frame");
    assert_int_equal(lt_traffic_nearest_side(FW, FH, -1, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 0, 80), LT_ERROR_RANGE);
    assert_int_equal(lt_traffic_nearest_side(FW, FH, 0, -1), LT_ERROR_RANGE);
}

/* Sixteen tracks, one per origin-destination pair, crossing the frame at
 * the same time and given in a scrambled order. */
static void
test_od_table(void **state)
{
    lt_traffic *tr = new_traffic(16, 60.0, 16, 16);
    lt_track list[16];
    lt_traffic_stats st;
    path_log log = { .n = 0 };

    (void)state;
    assert_int_equal(lt_traffic_set_end_callback(tr, log_path, &log), LT_OK);
    log.tr = tr;
    for (int f = 0; f < 3; f++) {
        for (int k = 0; k < 16; k++) {
            int pair = (k * 7 + 3) % 16;   /* a permutation of 0..15 */
            int o = pair / 4, d = pair % 4;
            int x = f == 0 ? side_x[o] : f == 1 ? 50 + pair : side_x[d];
            int y = f == 0 ? side_y[o] : f == 1 ? 30 + pair : side_y[d];

            list[k] = track_at(1 + pair, x, y);
        }
        assert_int_equal(lt_traffic_update(tr, 10 + f, 0.5 * f, FW, FH, list,
                                           16), 0);
        st = stats_of(tr);
        assert_int_equal(st.in_view, 16);
        assert_int_equal(st.total, 16);
        assert_int_equal(st.completed, 0);
        assert_int_equal(st.frames, f + 1);
        assert_int_equal(st.frame, 10 + f);
        assert_true(st.time == 0.5 * f);
    }
    assert_int_equal(log.n, 0);
    assert_int_equal(lt_traffic_update(tr, 13, 1.5, FW, FH, NULL, 0), 16);
    st = stats_of(tr);
    assert_int_equal(st.in_view, 0);
    assert_int_equal(st.total, 16);
    assert_int_equal(st.completed, 16);
    for (int o = 0; o < 4; o++)
        for (int d = 0; d < 4; d++)
            assert_int_equal(st.od[o][d], 1);

    /* Reported in id order, after the update was complete. */
    assert_int_equal(log.n, 16);
    for (int i = 0; i < 16; i++) {
        const lt_traffic_path *p = &log.paths[i];

        assert_int_equal(p->id, i + 1);
        assert_int_equal(p->origin, i / 4);
        assert_int_equal(p->destination, i % 4);
        assert_int_equal(p->first_x, side_x[i / 4]);
        assert_int_equal(p->first_y, side_y[i / 4]);
        assert_int_equal(p->last_x, side_x[i % 4]);
        assert_int_equal(p->last_y, side_y[i % 4]);
        assert_int_equal(p->first_frame, 10);
        assert_int_equal(p->last_frame, 12);
        assert_true(p->first_time == 0.0);
        assert_true(p->last_time == 1.0);
        assert_int_equal(log.completed_seen[i], 16);
    }

    /* Then a stream of west-to-east and north-to-south vehicles, one after
     * another, each three frames long. */
    log.tr = NULL;
    for (int v = 0; v < 5; v++) {
        int id = 100 + v;
        bool we = v % 2 == 0;
        lt_track t;

        for (int f = 0; f < 3; f++) {
            int64_t frame = 20 + 4 * v + f;

            t = we ? track_at(id, 49 * f, 40) : track_at(id, 50, 39 * f + 1);
            assert_int_equal(lt_traffic_update(tr, frame, frame * 0.5, FW,
                                               FH, &t, 1), 0);
        }
        assert_int_equal(lt_traffic_update(tr, 20 + 4 * v + 3,
                                           (20 + 4 * v + 3) * 0.5, FW, FH,
                                           NULL, 0), 1);
    }
    st = stats_of(tr);
    assert_int_equal(st.od[W][E], 1 + 3);
    assert_int_equal(st.od[N][S], 1 + 2);
    assert_int_equal(st.od[E][W], 1);
    assert_int_equal(st.completed, 21);
    assert_int_equal(st.total, 21);
    assert_int_equal(log.paths[20].id, 104);
    assert_int_equal(log.paths[20].origin, W);
    assert_int_equal(log.paths[20].destination, E);
    assert_int_equal(log.paths[19].origin, N);
    assert_int_equal(log.paths[19].destination, S);
    assert_int_equal(log.paths[19].last_y, 79);
    lt_traffic_free(tr);
}

/* With an edge margin of 5: a track whose box was within 5 px of an edge
 * when it started (ended) entered (left) by the nearest side, one that
 * started or ended farther inside has an unknown origin or destination and
 * is counted in unknown, never in the table.  A box overrides the point:
 * a track whose point is mid-image but whose box reaches the edge is near
 * it. */
static void
test_unknown_paths(void **state)
{
    lt_traffic_config cfg;
    lt_traffic *tr;
    lt_track list[4];
    lt_traffic_stats st;
    path_log log = { .n = 0 };

    (void)state;
    lt_traffic_config_init(&cfg);
    assert_int_equal(cfg.edge_margin, -1);
    cfg.edge_margin = 5;
    assert_int_equal(lt_traffic_new(&cfg, &tr), LT_OK);
    lt_traffic_set_end_callback(tr, log_path, &log);
    /* 1: west edge (x = 5) to the east edge (x = 94): a trip W -> E.
     * 2: from mid-image (50, 40) to the north edge: unknown origin.
     * 3: from the south edge (y = 74) to mid-image: unknown destination.
     * 4: its point at (20, 40) but its box from x = 3: near the west
     *    edge; it ends with its box (60..70, 30..50) mid-image. */
    list[0] = track_at(1, 5, 40);
    list[1] = track_at(2, 50, 40);
    list[2] = track_at(3, 50, 74);
    list[3] = track_at(4, 20, 40);
    list[3].box.x = 3;
    list[3].box.y = 30;
    list[3].box.w = 34;
    list[3].box.h = 20;
    assert_int_equal(lt_traffic_update(tr, 1, 0.0, FW, FH, list, 4), 0);
    list[0] = track_at(1, 94, 40);
    list[1] = track_at(2, 50, 5);
    list[2] = track_at(3, 50, 40);
    list[3].x = 65;
    list[3].box.x = 60;
    list[3].box.w = 10;
    assert_int_equal(lt_traffic_update(tr, 2, 0.1, FW, FH, list, 4), 0);
    assert_int_equal(lt_traffic_update(tr, 3, 0.2, FW, FH, NULL, 0), 4);
    st = stats_of(tr);
    assert_int_equal(st.completed, 4);
    assert_int_equal(st.unknown, 3);
    for (int o = 0; o < 4; o++)
        for (int d = 0; d < 4; d++)
            assert_int_equal(st.od[o][d], o == W && d == E ? 1 : 0);
    assert_int_equal(st.flow_count, 4);
    assert_int_equal(log.n, 4);
    assert_int_equal(log.paths[0].origin, W);
    assert_int_equal(log.paths[0].destination, E);
    assert_int_equal(log.paths[1].origin, LT_SIDE_UNKNOWN);
    assert_int_equal(log.paths[1].destination, N);
    assert_int_equal(log.paths[2].origin, S);
    assert_int_equal(log.paths[2].destination, LT_SIDE_UNKNOWN);
    assert_int_equal(log.paths[3].origin, W);
    assert_int_equal(log.paths[3].destination, LT_SIDE_UNKNOWN);
    lt_traffic_free(tr);

    cfg.edge_margin = -2;
    assert_int_equal(lt_traffic_new(&cfg, &tr), LT_ERROR_RANGE);
    assert_error_names("edge_margin");
    cfg.edge_margin = 65537;
    assert_int_equal(lt_traffic_new(&cfg, &tr), LT_ERROR_RANGE);
}

static void
test_in_view_and_total(void **state)
{
    /* frame: ids in view */
    static const int frames[][4] = {
        { 1, 2, 0 }, { 1, 2, 3, 0 }, { 3, 2, 0 }, { 1, 3, 0 }, { 0 },
        { 2, 0 }, { 7, 0 },
    };
    static const int in_view[] = { 2, 3, 2, 2, 0, 1, 1 };
    static const int ended[] = { 0, 0, 1, 1, 2, 0, 1 };
    /* id_memory 16: ids coming back are the same vehicles; 0: new ones;
     * 1: only the last ended id is known again. */
    static const int memories[] = { 16, 0, 1 };
    static const int totals[][7] = {
        { 2, 3, 3, 3, 3, 3, 4 },
        { 2, 3, 3, 4, 4, 5, 6 },
        { 2, 3, 3, 3, 3, 4, 5 },
    };
    static const int completed[] = { 0, 0, 1, 2, 4, 4, 5 };

    (void)state;
    for (int m = 0; m < 3; m++) {
        lt_traffic *tr = new_traffic(4, 60.0, 16, memories[m]);

        for (int f = 0; f < 7; f++) {
            lt_track list[4];
            lt_traffic_stats st;
            int n = 0;

            while (frames[f][n]) {
                list[n] = track_at(frames[f][n], 10 + n, 20);
                n++;
            }
            assert_int_equal(lt_traffic_update(tr, f, f, FW, FH, list, n),
                             ended[f]);
            st = stats_of(tr);
            assert_int_equal(st.in_view, in_view[f]);
            assert_int_equal(st.total, totals[m][f]);
            assert_int_equal(st.completed, completed[f]);
        }
        lt_traffic_free(tr);
    }
}

/* Flow: frames every 0.5 s from t = 1000, a 10 s window. */
static void
test_flow(void **state)
{
    lt_traffic *tr = new_traffic(8, 10.0, 64, 64);
    lt_traffic_stats st;
    lt_track t[2];

    (void)state;
    /* Nothing yet. */
    st = stats_of(tr);
    assert_int_equal(st.frames, 0);
    assert_true(st.flow_per_minute == 0.0 && st.flow_span == 0.0);

    /* Frame 0 at t = 1000 holds track 1; it ends at frame 1, last seen at
     * 1000: one vehicle over the 0.5 s seen so far. */
    t[0] = track_at(1, 0, 40);
    assert_int_equal(lt_traffic_update(tr, 0, 1000.0, FW, FH, t, 1), 0);
    st = stats_of(tr);
    assert_true(st.flow_span == 0.0 && st.flow_per_minute == 0.0);
    assert_int_equal(lt_traffic_update(tr, 1, 1000.5, FW, FH, NULL, 0), 1);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 1);
    assert_true(st.flow_span == 0.5);
    assert_true(st.flow_per_minute == 120.0);

    /* Tracks 2 and 3 from frame 2 to frame 5 (t = 1002.5), end together at
     * frame 6. */
    t[0] = track_at(2, 0, 40);
    t[1] = track_at(3, 99, 40);
    for (int f = 2; f <= 5; f++)
        assert_int_equal(lt_traffic_update(tr, f, 1000.0 + 0.5 * f, FW, FH,
                                           t, 2), 0);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 1);
    assert_true(st.flow_span == 2.5);
    assert_true(st.flow_per_minute == 24.0);
    assert_int_equal(lt_traffic_update(tr, 6, 1003.0, FW, FH, NULL, 0), 2);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 3);
    assert_true(st.flow_span == 3.0);
    assert_true(st.flow_per_minute == 60.0);

    /* Empty frames up to t = 1009.75: all three still in the window. */
    for (int f = 7; f <= 19; f++)
        assert_int_equal(lt_traffic_update(tr, f, 1000.0 + 0.5 * f, FW, FH,
                                           NULL, 0), 0);
    assert_int_equal(lt_traffic_update(tr, 20, 1009.75, FW, FH, NULL, 0), 0);
    st = stats_of(tr);
    assert_true(st.time == 1009.75);
    assert_true(st.flow_span == 9.75);
    assert_int_equal(st.flow_count, 3);
    assert_true(st.flow_per_minute == 3 * 60.0 / 9.75);
    /* At t = 1010 the span reaches the window, (1000, 1010], and track 1
     * (end time 1000) has just left it. */
    assert_int_equal(lt_traffic_update(tr, 21, 1010.0, FW, FH, NULL, 0), 0);
    st = stats_of(tr);
    assert_true(st.flow_span == 10.0);
    assert_int_equal(st.flow_count, 2);
    assert_true(st.flow_per_minute == 12.0);
    /* Just before 1012.5 tracks 2 and 3 (1002.5) are still in; at it, out. */
    assert_int_equal(lt_traffic_update(tr, 22, 1012.25, FW, FH, NULL, 0), 0);
    assert_int_equal(stats_of(tr).flow_count, 2);
    assert_int_equal(lt_traffic_update(tr, 23, 1012.5, FW, FH, NULL, 0), 0);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 0);
    assert_true(st.flow_per_minute == 0.0);
    assert_true(st.flow_span == 10.0);

    /* A gap longer than the window: the track that ends across it is in the
     * table, not in the flow. */
    t[0] = track_at(4, 50, 0);
    assert_int_equal(lt_traffic_update(tr, 24, 1013.0, FW, FH, t, 1), 0);
    assert_int_equal(lt_traffic_update(tr, 25, 1023.0, FW, FH, NULL, 0), 1);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 0);
    assert_int_equal(st.completed, 4);
    assert_int_equal(st.od[N][N], 1);
    /* The same gap less a quarter second: counted. */
    t[0] = track_at(5, 50, 0);
    assert_int_equal(lt_traffic_update(tr, 26, 1023.0, FW, FH, t, 1), 0);
    assert_int_equal(lt_traffic_update(tr, 27, 1032.75, FW, FH, NULL, 0), 1);
    st = stats_of(tr);
    assert_int_equal(st.flow_count, 1);
    assert_true(st.flow_per_minute == 6.0);
    lt_traffic_free(tr);
}

/* The flow ring holds one entry per end time; when it is full, an update
 * that needs another entry fails and changes nothing. */
static void
test_flow_capacity(void **state)
{
    lt_traffic *tr = new_traffic(4, 10.0, 2, 16);
    lt_traffic_stats before;
    lt_track t[3];
    int ret;

    (void)state;
    /* Tracks 1, 2 end with end time 0; 3 with end time 1. */
    t[0] = track_at(1, 10, 10);
    t[1] = track_at(2, 20, 10);
    t[2] = track_at(3, 30, 10);
    assert_int_equal(lt_traffic_update(tr, 0, 0.0, FW, FH, t, 3), 0);
    assert_int_equal(lt_traffic_update(tr, 1, 1.0, FW, FH, &t[2], 1), 2);
    t[0] = track_at(4, 40, 10);
    assert_int_equal(lt_traffic_update(tr, 2, 2.0, FW, FH, t, 1), 1);
    assert_int_equal(stats_of(tr).flow_count, 3);
    /* Track 4 would need a third entry. */
    before = stats_of(tr);
    ret = lt_traffic_update(tr, 3, 3.0, FW, FH, NULL, 0);
    assert_int_equal(ret, LT_ERROR_FULL);
    assert_string_equal(lt_last_error(), "lt_traffic_update: the flow window "
                        "already holds flow_capacity 2 frames with ended "
                        "tracks");
    {
        lt_traffic_stats after = stats_of(tr);

        assert_stats_equal(&before, &after);
    }
    assert_int_equal(lt_traffic_flush(tr), LT_ERROR_FULL);
    assert_error_names("lt_traffic_flush: the flow window");
    {
        lt_traffic_stats after = stats_of(tr);

        assert_stats_equal(&before, &after);
    }
    /* Track 4 stays open meanwhile. */
    assert_int_equal(lt_traffic_update(tr, 3, 3.0, FW, FH, t, 1), 0);
    /* Once end time 0 leaves the window (t = 10), there is room again. */
    assert_int_equal(lt_traffic_update(tr, 4, 9.75, FW, FH, NULL, 0),
                     LT_ERROR_FULL);
    assert_int_equal(lt_traffic_update(tr, 4, 10.0, FW, FH, NULL, 0), 1);
    before = stats_of(tr);
    assert_int_equal(before.flow_count, 2);     /* end times 1 and 3 */
    assert_int_equal(before.completed, 4);

    /* Tracks ending at the same end time share one entry, even across
     * frames with equal timestamps. */
    lt_traffic_reset(tr);
    t[0] = track_at(1, 10, 10);
    t[1] = track_at(2, 20, 10);
    t[2] = track_at(3, 30, 10);
    assert_int_equal(lt_traffic_update(tr, 0, 5.0, FW, FH, t, 3), 0);
    assert_int_equal(lt_traffic_update(tr, 1, 5.0, FW, FH, &t[1], 2), 1);
    assert_int_equal(lt_traffic_update(tr, 2, 5.0, FW, FH, &t[2], 1), 1);
    assert_int_equal(lt_traffic_flush(tr), 1);
    assert_int_equal(lt_traffic_update(tr, 3, 6.0, FW, FH, t, 3), 0);
    assert_int_equal(lt_traffic_update(tr, 4, 7.0, FW, FH, NULL, 0), 3);
    before = stats_of(tr);
    assert_int_equal(before.flow_count, 6);
    assert_int_equal(before.completed, 6);
    lt_traffic_free(tr);
}

static void
test_capacity(void **state)
{
    lt_traffic *tr = new_traffic(3, 60.0, 8, 8);
    lt_traffic_stats before, after;
    lt_track t[4];

    (void)state;
    for (int i = 0; i < 4; i++)
        t[i] = track_at(i + 1, 10 * i, 10);
    assert_int_equal(lt_traffic_update(tr, 0, 0.0, FW, FH, t, 3), 0);
    before = stats_of(tr);
    assert_int_equal(lt_traffic_update(tr, 1, 1.0, FW, FH, t, 4),
                     LT_ERROR_FULL);
    assert_string_equal(lt_last_error(), "lt_traffic_update: 4 tracks exceed "
                        "the capacity of 3");
    after = stats_of(tr);
    assert_stats_equal(&before, &after);
    /* Ids 2..4: one ends, one starts, three in view: fits. */
    assert_int_equal(lt_traffic_update(tr, 1, 1.0, FW, FH, &t[1], 3), 1);
    assert_int_equal(stats_of(tr).total, 4);
    lt_traffic_free(tr);
}

static void
test_flush(void **state)
{
    lt_traffic *tr = new_traffic(8, 60.0, 8, 8);
    path_log log = { .n = 0 };
    lt_traffic_stats st;
    lt_track t[2];

    (void)state;
    assert_int_equal(lt_traffic_flush(tr), 0);     /* nothing yet */
    assert_int_equal(lt_traffic_set_end_callback(tr, log_path, &log), LT_OK);
    t[0] = track_at(5, 0, 40);
    t[1] = track_at(2, 50, 0);
    assert_int_equal(lt_traffic_update(tr, 0, 0.0, FW, FH, t, 2), 0);
    t[0] = track_at(5, 60, 40);
    t[1] = track_at(2, 50, 70);
    assert_int_equal(lt_traffic_update(tr, 1, 2.0, FW, FH, t, 2), 0);
    assert_int_equal(lt_traffic_flush(tr), 2);
    st = stats_of(tr);
    assert_int_equal(st.in_view, 0);
    assert_int_equal(st.completed, 2);
    assert_int_equal(st.total, 2);
    assert_int_equal(st.od[W][E], 1);
    assert_int_equal(st.od[N][S], 1);
    assert_int_equal(st.flow_count, 2);
    assert_true(st.flow_per_minute == 60.0);
    assert_int_equal(log.n, 2);
    assert_int_equal(log.paths[0].id, 2);
    assert_int_equal(log.paths[0].last_frame, 1);
    assert_true(log.paths[0].last_time == 2.0);
    assert_int_equal(log.paths[1].id, 5);
    assert_int_equal(log.paths[1].destination, E);
    assert_int_equal(lt_traffic_flush(tr), 0);     /* already flushed */
    assert_int_equal(log.n, 2);

    /* The stream goes on: id 5 again is a new passage, not a new vehicle. */
    t[0] = track_at(5, 99, 40);
    assert_int_equal(lt_traffic_update(tr, 2, 3.0, FW, FH, t, 1), 0);
    assert_int_equal(lt_traffic_update(tr, 3, 4.0, FW, FH, NULL, 0), 1);
    st = stats_of(tr);
    assert_int_equal(st.total, 2);
    assert_int_equal(st.completed, 3);
    assert_int_equal(st.od[E][E], 1);
    assert_int_equal(log.n, 3);

    /* Without a callback the counts are the same. */
    assert_int_equal(lt_traffic_set_end_callback(tr, NULL, NULL), LT_OK);
    assert_int_equal(lt_traffic_update(tr, 4, 5.0, FW, FH, t, 1), 0);
    assert_int_equal(lt_traffic_flush(tr), 1);
    assert_int_equal(log.n, 3);
    assert_int_equal(stats_of(tr).completed, 4);

    /* Reset forgets everything; frame numbers may start again. */
    assert_int_equal(lt_traffic_reset(tr), LT_OK);
    st = stats_of(tr);
    assert_int_equal(st.frames, 0);
    assert_int_equal(st.total, 0);
    assert_int_equal(st.completed, 0);
    assert_int_equal(st.flow_count, 0);
    assert_int_equal(st.od[E][E], 0);
    assert_int_equal(lt_traffic_update(tr, 0, 0.0, FW, FH, t, 1), 0);
    assert_int_equal(stats_of(tr).total, 1);
    lt_traffic_free(tr);
}

/* A plain model of the definitions in lt-traffic.h, for the random run. */
#define MAX_ID 40
#define MAX_ENDS 8192

typedef struct {
    bool open[MAX_ID + 1], seen[MAX_ID + 1];
    int origin[MAX_ID + 1], first_x[MAX_ID + 1], first_y[MAX_ID + 1];
    int last_x[MAX_ID + 1], last_y[MAX_ID + 1];
    int64_t first_frame[MAX_ID + 1];
    double end_time[MAX_ENDS];
    int n_ends;
    int64_t total, od[4][4];
    double t0;
    lt_traffic_path expect[MAX_ID];
    int n_expect;
} model;

static int
model_side(int w, int h, int x, int y)
{
    int best = x, side = W;

    /* Visit in reverse order and let ties go to the earlier side. */
    if (h - 1 - y <= best) {
        best = h - 1 - y;
        side = S;
    }
    if (w - 1 - x <= best) {
        best = w - 1 - x;
        side = E;
    }
    if (y <= best)
        side = N;
    return side;
}

static void
model_end(model *m, int id, int w, int h, int64_t frame, double time)
{
    lt_traffic_path *p = &m->expect[m->n_expect++];

    p->id = id;
    p->origin = (lt_side)m->origin[id];
    p->destination = (lt_side)model_side(w, h, m->last_x[id], m->last_y[id]);
    p->first_x = m->first_x[id];
    p->first_y = m->first_y[id];
    p->last_x = m->last_x[id];
    p->last_y = m->last_y[id];
    p->first_frame = m->first_frame[id];
    p->last_frame = frame;
    p->last_time = time;
    m->od[p->origin][p->destination]++;
    m->end_time[m->n_ends++] = time;
    m->open[id] = false;
}

static void
check_against_model(const lt_traffic *tr, const model *m, double now,
                    double window, int in_view, const path_log *log)
{
    lt_traffic_stats st = stats_of(tr);
    int64_t count = 0, completed = 0;
    double span = now - m->t0 < window ? now - m->t0 : window;

    for (int i = 0; i < m->n_ends; i++)
        if (m->end_time[i] > now - window && m->end_time[i] <= now)
            count++;
    for (int o = 0; o < 4; o++)
        for (int d = 0; d < 4; d++) {
            assert_int_equal(st.od[o][d], m->od[o][d]);
            completed += m->od[o][d];
        }
    assert_int_equal(st.completed, completed);
    assert_int_equal(st.completed, m->n_ends);
    assert_int_equal(st.total, m->total);
    assert_int_equal(st.in_view, in_view);
    assert_int_equal(st.flow_count, count);
    assert_true(st.flow_span == span);
    assert_true(st.flow_per_minute ==
                (span > 0 ? (double)count * 60.0 / span : 0.0));
    assert_int_equal(log->n, m->n_expect);
    for (int i = 0; i < m->n_expect; i++) {
        const lt_traffic_path *a = &log->paths[i], *b = &m->expect[i];

        assert_int_equal(a->id, b->id);
        assert_int_equal(a->origin, b->origin);
        assert_int_equal(a->destination, b->destination);
        assert_int_equal(a->first_x, b->first_x);
        assert_int_equal(a->first_y, b->first_y);
        assert_int_equal(a->last_x, b->last_x);
        assert_int_equal(a->last_y, b->last_y);
        assert_int_equal(a->first_frame, b->first_frame);
        assert_int_equal(a->last_frame, b->last_frame);
        assert_true(a->last_time == b->last_time);
    }
}

static void
test_random_against_model(void **state)
{
    static model m;
    const double window = 5.0;
    lt_traffic *tr = new_traffic(MAX_ID, window, MAX_ENDS, MAX_ENDS);
    path_log log = { .n = 0 };
    lt_track list[MAX_ID];
    int64_t frame = 7, prev_frame = 0;
    double now = 0.0, prev_time = 0.0;
    int w = 64, h = 48, prev_w = 0, prev_h = 0;
    lt_rng r;

    (void)state;
    memset(&m, 0, sizeof m);
    lt_rng_seed(&r, 0x7aff1cu);
    lt_traffic_set_end_callback(tr, log_path, &log);
    for (int k = 0; k < 600; k++) {
        int n = 0;

        /* Uneven time steps, some of them zero, and now and then a frame
         * size change. */
        now += lt_rng_range(&r, 0, 4) * 0.125;
        frame += lt_rng_range(&r, 1, 3);
        if (k % 150 == 149) {
            w = lt_rng_range(&r, 1, 80);
            h = lt_rng_range(&r, 1, 80);
        }
        if (k == 0)
            m.t0 = now;
        log.n = 0;
        m.n_expect = 0;
        for (int id = 1; id <= MAX_ID; id++) {
            /* Open tracks mostly stay, closed ones rarely start. */
            bool present = lt_rng_range(&r, 0, 99) < (m.open[id] ? 85 : 10);

            if (m.open[id] && !present)
                model_end(&m, id, prev_w, prev_h, prev_frame, prev_time);
            if (!present)
                continue;
            list[n] = track_at(id, lt_rng_range(&r, 0, w - 1),
                               lt_rng_range(&r, 0, h - 1));
            if (!m.open[id]) {
                m.open[id] = true;
                m.origin[id] = model_side(w, h, list[n].x, list[n].y);
                m.first_x[id] = list[n].x;
                m.first_y[id] = list[n].y;
                m.first_frame[id] = frame;
                if (!m.seen[id])
                    m.total++;
                m.seen[id] = true;
            }
            m.last_x[id] = list[n].x;
            m.last_y[id] = list[n].y;
            n++;
        }
        /* Scramble the order of the list. */
        for (int i = n - 1; i > 0; i--) {
            int j = lt_rng_range(&r, 0, i);
            lt_track t = list[i];

            list[i] = list[j];
            list[j] = t;
        }
        assert_int_equal(lt_traffic_update(tr, frame, now, w, h, list, n),
                         m.n_expect);
        check_against_model(tr, &m, now, window, n, &log);
        prev_frame = frame;
        prev_time = now;
        prev_w = w;
        prev_h = h;
    }
    /* The end of the stream. */
    log.n = 0;
    m.n_expect = 0;
    for (int id = 1; id <= MAX_ID; id++)
        if (m.open[id])
            model_end(&m, id, w, h, frame, now);
    assert_true(m.n_expect > 0);
    assert_int_equal(lt_traffic_flush(tr), m.n_expect);
    check_against_model(tr, &m, now, window, 0, &log);
    assert_true(m.n_ends > 500);
    lt_traffic_free(tr);
}

static void
expect_new_fails(const lt_traffic_config *cfg, int code, const char *text)
{
    static char sentinel;
    lt_traffic *tr = (lt_traffic *)(void *)&sentinel;

    assert_int_equal(lt_traffic_new(cfg, &tr), code);
    assert_null(tr);
    assert_error_names(text);
}

static void
test_config_checks(void **state)
{
    lt_traffic_config cfg, good, got;
    lt_traffic *tr;

    (void)state;
    lt_traffic_config_init(&good);
    assert_int_equal(good.capacity, 64);
    assert_true(good.flow_window == 60.0);
    assert_int_equal(good.flow_capacity, 8192);
    assert_int_equal(good.id_memory, 1024);
    lt_traffic_config_init(NULL);

    assert_int_equal(lt_traffic_new(&good, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_traffic_new: out is NULL");
    expect_new_fails(NULL, LT_ERROR_NULL, "lt_traffic_new: cfg is NULL");
#define EXPECT_BAD(field, value, text) \
    do { \
        cfg = good; \
        cfg.field = (value); \
        expect_new_fails(&cfg, LT_ERROR_RANGE, (text)); \
    } while (0)
    EXPECT_BAD(capacity, 0, "lt_traffic_new: capacity 0 is outside "
               "1..1048576");
    EXPECT_BAD(capacity, (1 << 20) + 1, "capacity");
    EXPECT_BAD(flow_window, 0.0, "lt_traffic_new: flow_window 0 must be "
               "positive and finite");
    EXPECT_BAD(flow_window, -1.0, "flow_window");
    EXPECT_BAD(flow_window, DNAN, "flow_window");
    EXPECT_BAD(flow_window, DINF, "flow_window");
    EXPECT_BAD(flow_capacity, 0, "lt_traffic_new: flow_capacity 0 is outside "
               "1..16777216");
    EXPECT_BAD(flow_capacity, (1 << 24) + 1, "flow_capacity");
    EXPECT_BAD(id_memory, -1, "lt_traffic_new: id_memory -1 is outside "
               "0..16777216");
    EXPECT_BAD(id_memory, (1 << 24) + 1, "id_memory");
#undef EXPECT_BAD

    cfg = good;
    cfg.capacity = 1;
    cfg.flow_capacity = 1;
    cfg.id_memory = 0;
    cfg.flow_window = 1e-3;
    assert_int_equal(lt_traffic_new(&cfg, &tr), LT_OK);
    assert_int_equal(lt_traffic_get_config(tr, &got), LT_OK);
    assert_int_equal(got.capacity, 1);
    assert_int_equal(got.flow_capacity, 1);
    assert_int_equal(got.id_memory, 0);
    assert_true(got.flow_window == 1e-3);
    assert_int_equal(lt_traffic_get_config(NULL, &got), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_traffic_get_config: tr is NULL");
    assert_int_equal(lt_traffic_get_config(tr, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_traffic_get_config: cfg is NULL");
    lt_traffic_free(tr);
    lt_traffic_free(NULL);
}

static void
test_argument_checks(void **state)
{
    lt_traffic *tr = new_traffic(4, 60.0, 8, 8);
    lt_traffic_stats before, after;
    lt_track t[3];

    (void)state;
    t[0] = track_at(1, 0, 0);
    t[1] = track_at(2, 99, 79);
    assert_int_equal(lt_traffic_update(tr, 5, 1.0, FW, FH, t, 2), 0);
    before = stats_of(tr);

#define EXPECT_FAIL(call, code, text) \
    do { \
        assert_int_equal((call), (code)); \
        assert_string_equal(lt_last_error(), (text)); \
        after = stats_of(tr); \
        assert_stats_equal(&before, &after); \
    } while (0)

    EXPECT_FAIL(lt_traffic_update(NULL, 6, 2.0, FW, FH, t, 2), LT_ERROR_NULL,
                "lt_traffic_update: tr is NULL");
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, -1), LT_ERROR_SIZE,
                "lt_traffic_update: count -1 is negative");
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, NULL, 1), LT_ERROR_NULL,
                "lt_traffic_update: tracks is NULL with count 1");
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, 0, FH, t, 2), LT_ERROR_SIZE,
                "lt_traffic_update: frame 0x80 is outside "
                "1x1..65536x65536");
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, 65537, t, 2), LT_ERROR_SIZE,
                "lt_traffic_update: frame 100x65537 is outside "
                "1x1..65536x65536");
    EXPECT_FAIL(lt_traffic_update(tr, 6, DNAN, FW, FH, t, 2), LT_ERROR_RANGE,
                "lt_traffic_update: timestamp nan is not finite");
    EXPECT_FAIL(lt_traffic_update(tr, 6, DINF, FW, FH, t, 2),
                LT_ERROR_RANGE, "lt_traffic_update: timestamp inf is not "
                "finite");
    EXPECT_FAIL(lt_traffic_update(tr, 5, 2.0, FW, FH, t, 2), LT_ERROR_RANGE,
                "lt_traffic_update: frame 5 does not follow frame 5");
    EXPECT_FAIL(lt_traffic_update(tr, 4, 2.0, FW, FH, t, 2), LT_ERROR_RANGE,
                "lt_traffic_update: frame 4 does not follow frame 5");
    EXPECT_FAIL(lt_traffic_update(tr, 6, 0.75, FW, FH, t, 2), LT_ERROR_RANGE,
                "lt_traffic_update: timestamp 0.75 is before the previous "
                "frame's 1");
    /* Positions and ids, also when the bad track comes after good ones or
     * would be a new track. */
    t[2] = track_at(0, 5, 5);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2].id 0 is below 1");
    t[2] = track_at(-4, 5, 5);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2].id -4 is below 1");
    t[2] = track_at(3, 100, 5);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2] (id 3) at (100,5) is outside "
                "the 100x80 frame");
    t[2] = track_at(3, 5, -1);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2] (id 3) at (5,-1) is outside "
                "the 100x80 frame");
    t[2] = track_at(3, -1, 5);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2] (id 3) at (-1,5) is outside "
                "the 100x80 frame");
    t[2] = track_at(3, 5, 80);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[2] (id 3) at (5,80) is outside "
                "the 100x80 frame");
    /* The same frame size is not assumed: (99,79) is outside 99x79. */
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, 99, 79, t, 2), LT_ERROR_RANGE,
                "lt_traffic_update: tracks[1] (id 2) at (99,79) is outside "
                "the 99x79 frame");
    t[2] = track_at(1, 5, 5);
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: id 1 appears twice (tracks[0] and "
                "tracks[2])");
    t[2] = t[1];
    EXPECT_FAIL(lt_traffic_update(tr, 6, 2.0, FW, FH, t, 3), LT_ERROR_RANGE,
                "lt_traffic_update: id 2 appears twice (tracks[1] and "
                "tracks[2])");
    EXPECT_FAIL(lt_traffic_flush(NULL), LT_ERROR_NULL,
                "lt_traffic_flush: tr is NULL");
    EXPECT_FAIL(lt_traffic_reset(NULL), LT_ERROR_NULL,
                "lt_traffic_reset: tr is NULL");
    EXPECT_FAIL(lt_traffic_set_end_callback(NULL, NULL, NULL), LT_ERROR_NULL,
                "lt_traffic_set_end_callback: tr is NULL");
    EXPECT_FAIL(lt_traffic_get_stats(NULL, &after), LT_ERROR_NULL,
                "lt_traffic_get_stats: tr is NULL");
    EXPECT_FAIL(lt_traffic_get_stats(tr, NULL), LT_ERROR_NULL,
                "lt_traffic_get_stats: out is NULL");
#undef EXPECT_FAIL

    /* After all that, the next frame behaves as if none had been tried:
     * the same timestamp is allowed, NULL with count 0 is an empty list. */
    assert_int_equal(lt_traffic_update(tr, 6, 1.0, FW, FH, &t[1], 1), 1);
    after = stats_of(tr);
    assert_int_equal(after.frames, 2);
    assert_int_equal(after.total, 2);
    assert_int_equal(after.od[N][N], 1);
    assert_int_equal(lt_traffic_update(tr, 7, 1.0, FW, FH, NULL, 0), 1);
    after = stats_of(tr);
    assert_int_equal(after.od[E][E], 1);
    assert_int_equal(after.completed, 2);
    lt_traffic_free(tr);
}

/* ---- count lines and speed ---- */

/* Feeds one frame with n tracks given as id, x, y triples. */
static void
feed(lt_traffic *tr, int64_t frame, double t, int w, int h, int n, ...)
{
    lt_track list[8];
    va_list ap;

    assert_true(n <= 8);
    va_start(ap, n);
    for (int i = 0; i < n; i++) {
        int id = va_arg(ap, int), x = va_arg(ap, int), y = va_arg(ap, int);

        list[i] = track_at(id, x, y);
    }
    va_end(ap);
    assert_true(lt_traffic_update(tr, frame, t, w, h, list, n) >= 0);
}

static lt_traffic_line_stats
line_of(const lt_traffic *tr, int k)
{
    lt_traffic_line_stats ls;

    assert_int_equal(lt_traffic_get_line(tr, k, &ls), LT_OK);
    return ls;
}

#define assert_line(tr, k, p, n) \
    do { \
        lt_traffic_line_stats ls_ = line_of((tr), (k)); \
        assert_int_equal(ls_.pos, (p)); \
        assert_int_equal(ls_.neg, (n)); \
    } while (0)

/* One track after the other against a vertical line from A (50, 10) to
 * B (50, 70) and the same line drawn the other way: (B - A) x (P - A) =
 * -60 (x - 50), so x < 50 is the side > 0 and moving right is a neg
 * crossing of line 0, a pos one of line 1. */
static void
test_line_crossings(void **state)
{
    lt_traffic *tr = new_traffic(8, 60.0, 64, 64);
    int64_t f = 0;

    (void) state;
    assert_int_equal(lt_traffic_add_line(tr, 50, 10, 50, 70), 0);
    assert_int_equal(lt_traffic_add_line(tr, 50, 70, 50, 10), 1);
    assert_int_equal(lt_traffic_line_count(tr), 2);

    /* Track 1 reaches the line (c = 0: its side stays) and goes over. */
    feed(tr, ++f, 0.0, FW, FH, 1, 1, 40, 40);
    feed(tr, ++f, 0.0, FW, FH, 1, 1, 45, 40);
    feed(tr, ++f, 0.0, FW, FH, 1, 1, 50, 40);
    assert_line(tr, 0, 0, 0);
    feed(tr, ++f, 0.0, FW, FH, 1, 1, 55, 40);
    assert_line(tr, 0, 0, 1);
    assert_line(tr, 1, 1, 0);

    /* Track 2 touches it from the right and goes back: nothing. */
    feed(tr, ++f, 0.0, FW, FH, 1, 2, 60, 40);
    feed(tr, ++f, 0.0, FW, FH, 1, 2, 50, 40);
    feed(tr, ++f, 0.0, FW, FH, 1, 2, 60, 40);
    assert_line(tr, 0, 0, 1);

    /* Track 3 jitters across it six times: one neg and one pos. */
    for (int k = 0; k < 6; k++)
        feed(tr, ++f, 0.0, FW, FH, 1, 3, k % 2 ? 51 : 49, 40);
    assert_line(tr, 0, 1, 2);
    assert_line(tr, 1, 2, 1);

    /* Track 4 goes right above the segment (y 5 < 10): it changes side
     * without meeting it, then comes back through it: one pos. */
    feed(tr, ++f, 0.0, FW, FH, 1, 4, 40, 5);
    feed(tr, ++f, 0.0, FW, FH, 1, 4, 60, 5);
    assert_line(tr, 0, 1, 2);
    feed(tr, ++f, 0.0, FW, FH, 1, 4, 40, 40);
    assert_line(tr, 0, 2, 2);

    /* Through the ends themselves: A (straight) and B (slanted step). */
    feed(tr, ++f, 0.0, FW, FH, 1, 5, 40, 10);
    feed(tr, ++f, 0.0, FW, FH, 1, 5, 60, 10);
    assert_line(tr, 0, 2, 3);
    feed(tr, ++f, 0.0, FW, FH, 1, 6, 40, 71);
    feed(tr, ++f, 0.0, FW, FH, 1, 6, 60, 69);
    assert_line(tr, 0, 2, 4);
    /* Just past B: the step meets the line's extension only. */
    feed(tr, ++f, 0.0, FW, FH, 1, 7, 40, 72);
    feed(tr, ++f, 0.0, FW, FH, 1, 7, 60, 70);
    assert_line(tr, 0, 2, 4);
    assert_line(tr, 1, 4, 2);

    /* Two tracks in one frame, opposite ways; an id that comes back is a
     * new track and counts again. */
    feed(tr, ++f, 0.0, FW, FH, 2, 8, 45, 30, 9, 55, 30);
    feed(tr, ++f, 0.0, FW, FH, 2, 8, 55, 30, 9, 45, 30);
    assert_line(tr, 0, 3, 5);
    feed(tr, ++f, 0.0, FW, FH, 0);
    feed(tr, ++f, 0.0, FW, FH, 1, 8, 45, 30);
    feed(tr, ++f, 0.0, FW, FH, 1, 8, 55, 30);
    assert_line(tr, 0, 3, 6);

    /* A line added while a track is open takes its side on the next
     * frame; a reset keeps the lines and zeroes their counts. */
    assert_int_equal(lt_traffic_add_line(tr, 70, 0, 70, 79), 2);
    feed(tr, ++f, 0.0, FW, FH, 1, 8, 75, 30);
    assert_line(tr, 2, 0, 0);
    feed(tr, ++f, 0.0, FW, FH, 1, 8, 65, 30);
    assert_line(tr, 2, 1, 0);
    assert_int_equal(lt_traffic_reset(tr), LT_OK);
    assert_int_equal(lt_traffic_line_count(tr), 3);
    assert_line(tr, 0, 0, 0);
    assert_line(tr, 2, 0, 0);
    {
        lt_traffic_line_stats ls = line_of(tr, 1);

        assert_int_equal(ls.x1, 50);
        assert_int_equal(ls.y1, 70);
        assert_int_equal(ls.x2, 50);
        assert_int_equal(ls.y2, 10);
        assert_int_equal(ls.speeds, 0);
        assert_true(ls.mean_kmh == 0.0);
    }
    assert_int_equal(lt_traffic_clear_lines(tr), LT_OK);
    assert_int_equal(lt_traffic_line_count(tr), 0);
    lt_traffic_free(tr);
}

/* A line's mean speed stays finite when its speeds are finite but their
 * sum is not (an absurd scale; fuzz-traffic found the mean infinite): two
 * tracks cross at 40 px a second with 1e306 m a pixel, 1.44e308 km/h
 * each. */
static void
test_speed_mean_huge(void **state)
{
    lt_traffic *tr = new_traffic(8, 60.0, 64, 64);
    double kmh;

    (void) state;
    assert_int_equal(lt_traffic_add_line(tr, 30, 0, 30, 79), 0);
    assert_int_equal(lt_traffic_set_scale(tr, 1e306), LT_OK);
    feed(tr, 1, 0.0, 200, FH, 2, 1, 0, 20, 2, 10, 60);
    feed(tr, 2, 1.0, 200, FH, 2, 1, 40, 20, 2, 50, 60);
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 1);
    assert_true(isfinite(kmh) && kmh > DBL_MAX / 2);
    assert_int_equal(line_of(tr, 0).speeds, 2);
    assert_true(isfinite(line_of(tr, 0).mean_kmh));
    assert_true(fabs(line_of(tr, 0).mean_kmh / (40 * 1e306 * 3.6) - 1) <
                1e-12);
    lt_traffic_free(tr);
}

/* Speeds over the window of the last 8 positions, at 0.25 m a pixel and
 * 4 frames a second (all exact in binary), and the lines' means. */
static void
test_speed(void **state)
{
    lt_traffic *tr = new_traffic(8, 60.0, 64, 64);
    double kmh = -1.0;
    int x1 = 0, x2 = 190;

    (void) state;
    assert_int_equal(lt_traffic_add_line(tr, 30, 0, 30, 79), 0);
    /* No scale yet: unknown. */
    feed(tr, 1, 0.0, 200, FH, 2, 1, x1, 40, 2, x2, 40);
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 0);
    assert_true(kmh == 0.0);
    assert_int_equal(lt_traffic_set_scale(tr, 0.25), LT_OK);
    /* One position: unknown. */
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 0);
    x1 += 4;
    x2 -= 20;
    feed(tr, 2, 0.25, 200, FH, 2, 1, x1, 40, 2, x2, 40);
    /* 4 px in 0.25 s: 4 m/s. */
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 1);
    assert_true(kmh == 4.0 * 3.6);
    for (int k = 3; k <= 10; k++) {
        x1 += 12;
        x2 -= 20;
        feed(tr, k, 0.25 * (k - 1), 200, FH, 2, 1, x1, 40, 2, x2, 40);
        if (k == 3) {
            /* 0, 4, 16: 16 px in 0.5 s, 8 m/s. */
            assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 1);
            assert_true(kmh == 8.0 * 3.6);
        }
        if (k == 4) {
            /* Track 1 crosses at 28 -> 40: 40 px in 1 s, 10 m/s. */
            assert_line(tr, 0, 0, 0);
        }
        if (k == 5) {
            assert_line(tr, 0, 0, 1);
            assert_true(line_of(tr, 0).mean_kmh == 10.0 * 3.6);
        }
    }
    /* Frame 10: the window holds frames 3..10, x 16..100: 84 px in
     * 1.75 s, 12 m/s.  Track 2 rested on the line at frame 9 (x 30) and
     * left it at frame 10 (x 10): 150 -> 10, 140 px in 1.75 s, 20 m/s. */
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 1);
    assert_true(kmh == 12.0 * 3.6);
    assert_int_equal(lt_traffic_get_speed(tr, 2, &kmh), 1);
    assert_true(kmh == 20.0 * 3.6);
    assert_line(tr, 0, 1, 1);
    assert_int_equal(line_of(tr, 0).speeds, 2);
    assert_true(fabs(line_of(tr, 0).mean_kmh - 15.0 * 3.6) < 1e-12);

    /* A diagonal 3-4-5 step; frames with the same time give no speed. */
    feed(tr, 11, 3.0, 200, FH, 1, 3, 10, 10);
    feed(tr, 12, 3.0, 200, FH, 1, 3, 13, 14);
    assert_int_equal(lt_traffic_get_speed(tr, 3, &kmh), 0);
    feed(tr, 13, 3.25, 200, FH, 1, 3, 16, 18);
    assert_int_equal(lt_traffic_get_speed(tr, 3, &kmh), 1);
    assert_true(kmh == 10.0 * 0.25 / 0.25 * 3.6);
    /* The scale applies at once; 0 makes speeds unknown again. */
    assert_int_equal(lt_traffic_set_scale(tr, 0.5), LT_OK);
    assert_int_equal(lt_traffic_get_speed(tr, 3, &kmh), 1);
    assert_true(kmh == 20.0 * 3.6);
    assert_int_equal(lt_traffic_set_scale(tr, 0.0), LT_OK);
    assert_int_equal(lt_traffic_get_speed(tr, 3, &kmh), 0);
    /* Track 1 ended with frame 11. */
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), LT_ERROR_NOT_FOUND);
    assert_string_equal(lt_last_error(), "lt_traffic_get_speed: no open "
                        "track has id 1");
    lt_traffic_free(tr);
}

/* Positions closer in time than a microsecond give no speed: 40 px at
 * 0.25 m a pixel over 0.5 us would be 72,000 km/h, and over a subnormal
 * span (the fuzzer's case) infinity.  A microsecond gives one. */
static void
test_speed_short_span(void **state)
{
    lt_traffic *tr = new_traffic(8, 60.0, 64, 64);
    double kmh = -1.0;

    (void) state;
    assert_int_equal(lt_traffic_set_scale(tr, 0.25), LT_OK);
    feed(tr, 1, 0.0, 200, FH, 2, 1, 10, 40, 2, 10, 60);
    feed(tr, 2, 1e-310, 200, FH, 2, 1, 50, 40, 2, 10, 60);
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 0);
    assert_true(kmh == 0.0);
    feed(tr, 3, 5e-7, 200, FH, 2, 1, 90, 40, 2, 10, 60);
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 0);
    assert_true(kmh == 0.0);
    feed(tr, 4, 1e-6, 200, FH, 2, 1, 130, 40, 2, 10, 60);
    assert_int_equal(lt_traffic_get_speed(tr, 1, &kmh), 1);
    assert_true(isfinite(kmh) && fabs(kmh - 120 * 0.25 / 1e-6 * 3.6) <
                1e-9 * kmh);
    /* Still: 0 km/h, known. */
    assert_int_equal(lt_traffic_get_speed(tr, 2, &kmh), 1);
    assert_true(kmh == 0.0);
    lt_traffic_free(tr);
}

/* The lines list and the arguments of the line and speed calls. */
static void
test_line_checks(void **state)
{
    const char *text = " 10,20, 30 ,40 ; bad;1,2,3;;1,2,3,4,5;-1,0,0,0;"
                       "0,0,0,0";
    lt_traffic_line_item it;
    lt_traffic_line_stats ls;
    lt_traffic *tr = new_traffic(8, 60.0, 64, 64);
    size_t pos = 0;
    double kmh;

    (void) state;
    assert_int_equal(lt_traffic_lines_next(text, &pos, &it), 1);
    assert_int_equal(it.x1, 10);
    assert_int_equal(it.y1, 20);
    assert_int_equal(it.x2, 30);
    assert_int_equal(it.y2, 40);
    assert_int_equal(it.start, 1);
    assert_int_equal(it.length, 13);
#define NEXT_FAILS(item, why) \
    do { \
        assert_int_equal(lt_traffic_lines_next(text, &pos, &it), \
                         LT_ERROR_PARSE); \
        assert_memory_equal(text + it.start, (item), strlen(item)); \
        assert_int_equal(it.length, strlen(item)); \
        assert_string_equal(lt_last_error(), why); \
    } while (0)
    NEXT_FAILS("bad", "lt_traffic_lines_next: \"bad\" does not start with "
               "a number");
    NEXT_FAILS("1,2,3", "lt_traffic_lines_next: \"1,2,3\" has no ',' after "
               "its third number");
    NEXT_FAILS("1,2,3,4,5", "lt_traffic_lines_next: \"1,2,3,4,5\" goes on "
               "after its fourth number");
    NEXT_FAILS("-1,0,0,0", "lt_traffic_lines_next: \"-1,0,0,0\" is outside "
               "0..2147483647");
#undef NEXT_FAILS
    /* Well formed, but of zero length: lt_traffic_add_line refuses it. */
    assert_int_equal(lt_traffic_lines_next(text, &pos, &it), 1);
    assert_int_equal(lt_traffic_lines_next(text, &pos, &it), 0);
    assert_int_equal(pos, strlen(text));
    assert_int_equal(lt_traffic_lines_next(NULL, &pos, &it), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_lines_next(text, NULL, &it), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_lines_next(text, &pos, NULL), LT_ERROR_NULL);
    pos = strlen(text) + 1;
    assert_int_equal(lt_traffic_lines_next(text, &pos, &it), LT_ERROR_RANGE);

    assert_int_equal(lt_traffic_add_line(tr, 5, 5, 5, 5), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_traffic_add_line: (5,5)-(5,5) "
                        "has zero length");
    assert_int_equal(lt_traffic_add_line(tr, 0, 0, 1048577, 0),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_traffic_add_line: "
                        "(0,0)-(1048577,0) has a coordinate outside "
                        "-1048576..1048576");
    assert_int_equal(lt_traffic_add_line(NULL, 0, 0, 1, 1), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_line_count(tr), 0);
    for (int k = 0; k < LT_TRAFFIC_MAX_LINES; k++)
        assert_int_equal(lt_traffic_add_line(tr, -1048576, k, 1048576, k),
                         k);
    assert_int_equal(lt_traffic_add_line(tr, 0, 0, 1, 1), LT_ERROR_FULL);
    assert_string_equal(lt_last_error(), "lt_traffic_add_line: there are "
                        "already 16 lines, the most");
    assert_int_equal(lt_traffic_get_line(tr, 16, &ls), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_traffic_get_line: index 16 is "
                        "outside 0..15");
    assert_int_equal(lt_traffic_get_line(tr, -1, &ls), LT_ERROR_RANGE);
    assert_int_equal(lt_traffic_get_line(tr, 0, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_get_line(NULL, 0, &ls), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_line_count(NULL), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_clear_lines(NULL), LT_ERROR_NULL);

    assert_int_equal(lt_traffic_set_scale(tr, -0.1), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_traffic_set_scale: -0.1 metres "
                        "per pixel must be positive and finite, or 0 for "
                        "none");
    assert_int_equal(lt_traffic_set_scale(tr, DNAN), LT_ERROR_RANGE);
    assert_int_equal(lt_traffic_set_scale(tr, DINF), LT_ERROR_RANGE);
    assert_int_equal(lt_traffic_set_scale(NULL, 1.0), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_get_speed(tr, 1, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_traffic_get_speed(NULL, 1, &kmh), LT_ERROR_NULL);

    /* Lines 0..15 are rows 0..15 across the frame; a refused update
     * (a repeated id) counts nothing. */
    {
        lt_track two[2] = { track_at(1, 10, 20), track_at(1, 10, 3) };

        feed(tr, 1, 0.0, FW, FH, 1, 1, 10, 20);
        assert_int_equal(lt_traffic_update(tr, 2, 0.0, FW, FH, two, 2),
                         LT_ERROR_RANGE);
        for (int k = 0; k < LT_TRAFFIC_MAX_LINES; k++)
            assert_line(tr, k, 0, 0);
        /* From row 20 to row 3: lines 4..15 crossed, upwards: (B - A) x
         * (P - A) = 2097152 (y - k), from > 0 to < 0, neg. */
        feed(tr, 2, 0.0, FW, FH, 1, 1, 10, 3);
        for (int k = 0; k < LT_TRAFFIC_MAX_LINES; k++)
            assert_line(tr, k, 0, k >= 4 ? 1 : 0);
    }
    lt_traffic_free(tr);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sides),
        cmocka_unit_test(test_od_table),
        cmocka_unit_test(test_unknown_paths),
        cmocka_unit_test(test_in_view_and_total),
        cmocka_unit_test(test_flow),
        cmocka_unit_test(test_flow_capacity),
        cmocka_unit_test(test_capacity),
        cmocka_unit_test(test_flush),
        cmocka_unit_test(test_random_against_model),
        cmocka_unit_test(test_config_checks),
        cmocka_unit_test(test_argument_checks),
        cmocka_unit_test(test_line_crossings),
        cmocka_unit_test(test_speed),
        cmocka_unit_test(test_speed_mean_huge),
        cmocka_unit_test(test_speed_short_span),
        cmocka_unit_test(test_line_checks),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
