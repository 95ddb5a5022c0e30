/* libtrack: traffic measures from the tracks of each frame.
 *
 * Fed once per frame with the list of active tracks (as lt_tracker_get()
 * gives them, or from any source of ids and positions), it keeps:
 *   - vehicles in view: the number of tracks in the last frame, as the
 *     paper counts them;
 *   - the total: the number of distinct ids seen;
 *   - the flow, in vehicles per minute over a sliding window;
 *   - per-path counts: an origin-destination table of the image side
 *     through which each track entered and the side through which it left.
 *
 * A track is a run of consecutive frames in which an id is present: it
 * starts in the first frame whose list holds the id and ends in the first
 * frame whose list does not (or at lt_traffic_flush(), for the end of a
 * stream).  Its origin is the side nearest its first position, its
 * destination the side nearest its last position (the last frame it was
 * in).  With an edge margin m >= 0 (lt_traffic_config.edge_margin), a
 * track entered or left through a side only if it was then near it: its
 * box (lt_track.box, or its point when the box is empty) at most m pixels
 * from that edge of the frame (distances of the box to the edges: top y,
 * width - (x + w), height - (y + h), left x); otherwise its origin or
 * destination is LT_SIDE_UNKNOWN: a track that started or ended inside
 * the image (a vehicle found or lost mid-image) is counted as a vehicle
 * with an unknown path (lt_traffic_stats.unknown), never as a trip of the
 * table.
 *
 * Nearest side, for a point (x, y) of a width x height frame, pixel
 * distances to the four borders' pixel rows and columns: north (top) y,
 * east (right) width - 1 - x, south (bottom) height - 1 - y, west (left) x.
 * The smallest wins; ties go to the first in the order north, east, south,
 * west (so the top-left corner is north, the bottom-right one east).
 *
 * Flow.  Traffic engineering counts vehicles as they pass a point (a loop
 * detector, a screen line); here a vehicle has passed when its track
 * ends, which is also when its path is known, so the flow counts ended
 * tracks.  A track's end time is the timestamp of the last frame it was in.
 * At the last frame's timestamp t, with window w:
 *     count = tracks whose end time lies in (t - w, t],
 *     span  = min(w, t - t0), t0 the timestamp of the first frame,
 *     flow  = count * 60 / span vehicles per minute (0 while span is 0),
 * so that during the first w seconds the count is scaled by the time
 * actually observed rather than diluted over a window not yet seen
 * (span tells how much was observed).
 *
 * Distinct ids.  An id that reappears after its track ended starts a new
 * track (counted again in the table and the flow: it is a new passage)
 * but not a new vehicle: the total counts ids, not tracks.  To know an id
 * again without memory that grows with the run, the ids of the last
 * id_memory ended tracks are remembered; an id that returns after more
 * tracks than that have ended counts anew.  lt_tracker ids are never
 * reused, so with a tracker the total is exact.
 *
 * Count lines.  A line is a segment from A = (x1, y1) to B = (x2, y2) in
 * image coordinates (x right, y down).  A track's side of it at centre P is
 * the sign of the cross product c = (B - A) x (P - A)
 *     = (x2 - x1) (P.y - y1) - (y2 - y1) (P.x - x1):
 * negative, zero (on the line, or on its extension) or positive.  A track
 * crosses the line when its strict side changes (-1 to +1: a "pos"
 * crossing, +1 to -1: "neg") and the step from its centre in the frame
 * before to its centre now meets the segment AB, ends included.  A centre
 * exactly on the line (c = 0) keeps the side the track had before, so a
 * track that touches the line and goes back, or rests on it, counts
 * nothing; a track's first strict side is where it starts, never a
 * crossing.  A track counts at most once per line and direction: a centre
 * that jitters across the line, or a vehicle that stops on it, gives at
 * most one pos and one neg, never a count per wobble.  Only the tracks of
 * lt_traffic_update() are counted (the element feeds confirmed tracks).
 *
 * Speed.  With a scale of s metres per pixel (lt_traffic_set_scale), a
 * track's speed is its displacement over a window of its last
 * LT_TRAFFIC_SPEED_SAMPLES positions (those of its last frames, the
 * current one included), over the time they span:
 *     v = |P_newest - P_oldest| * s / (t_newest - t_oldest) * 3.6 km/h,
 * the window smoothing the whole-pixel steps of a centre (a moving
 * average of the velocity over the window); unknown until the track has
 * two positions whose times differ by a microsecond or more (or if v would
 * not be finite: an absurd scale).  A crossing counted while the track's
 * speed is known adds that speed to its line's mean.
 *
 * All memory is allocated by lt_traffic_new(); an update allocates nothing
 * and costs O(n log n) in the number n of tracks (O(n) when, as from
 * lt_tracker_get(), they come in increasing id order), plus O(id_memory)
 * for each id not seen in the previous frame, plus O(n) for each count
 * line.  Not thread-safe.
 */
#ifndef LIBTRACK_LT_TRAFFIC_H
#define LIBTRACK_LT_TRAFFIC_H

#include <libtrack/lt-common.h>
#include <libtrack/lt-tracker.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LT_DEFAULT_FLOW_WINDOW 60.0  /* seconds */

/* Sides of the image. */
typedef enum {
    LT_SIDE_UNKNOWN = -1, /* not near any side (see the edge margin) */
    LT_SIDE_NORTH = 0,  /* top */
    LT_SIDE_EAST,       /* right */
    LT_SIDE_SOUTH,      /* bottom */
    LT_SIDE_WEST,       /* left */
    LT_SIDE_COUNT
} lt_side;

/* "north", "east", "south", "west", "unknown"; NULL for a bad value. */
LT_API const char *lt_traffic_side_name(lt_side side);

/* The side nearest (x, y) in a width x height frame (1..65536 on a side,
 * the point inside it), by the rule above; or LT_ERROR_SIZE / RANGE. */
LT_API int lt_traffic_nearest_side(int width, int height, int x, int y);

/* Settings.  Fill with lt_traffic_config_init(), then change. */
typedef struct {
    int capacity;        /* most tracks in one frame's list, 1..1048576 */
    double flow_window;  /* w, seconds, > 0 and finite */
    int flow_capacity;   /* frames in which tracks ended that one window
                            can hold, 1..16777216: the flow keeps one entry
                            per such frame (all tracks ending together
                            share it) */
    int id_memory;       /* ended ids remembered, 0..16777216 */
    int edge_margin;     /* m above, pixels, 0..65536; -1 = any distance:
                          * every track has a side */
} lt_traffic_config;

/* Defaults: capacity 64 (the tracker's), a 60 s window, flow_capacity
 * 8192 (a 60 s window at 120 frames a second with tracks ending in every
 * frame), id_memory 1024, edge_margin -1. */
LT_API void lt_traffic_config_init(lt_traffic_config *cfg);

/* The measures after the last update. */
typedef struct {
    int64_t frames;          /* updates so far */
    int64_t frame;           /* index of the last frame (0 before any) */
    double time;             /* its timestamp, seconds (0 before any) */
    int in_view;             /* tracks in the last list (0 after a flush) */
    int64_t total;           /* distinct ids seen */
    int64_t completed;       /* tracks ended: the sum of od, plus unknown */
    int64_t unknown;         /* tracks ended whose origin or destination
                              * is unknown */
    int64_t flow_count;      /* tracks that ended in the window */
    double flow_span;        /* seconds the window covers so far */
    double flow_per_minute;  /* flow_count * 60 / flow_span, or 0 */
    int64_t od[LT_SIDE_COUNT][LT_SIDE_COUNT]; /* [origin][destination],
                                               * both known */
} lt_traffic_stats;

/* A track that ended. */
typedef struct {
    int id;
    lt_side origin, destination;
    int first_x, first_y, last_x, last_y;    /* pixels */
    int64_t first_frame, last_frame;         /* frames it was in */
    double first_time, last_time;            /* their timestamps */
} lt_traffic_path;

typedef struct lt_traffic lt_traffic;

/* Returns 0, or LT_ERROR_NULL, LT_ERROR_RANGE (a field out of its range;
 * the message names it), LT_ERROR_NO_MEMORY. */
LT_API int lt_traffic_new(const lt_traffic_config *cfg, lt_traffic **out);
LT_API void lt_traffic_free(lt_traffic *tr);

LT_API int lt_traffic_get_config(const lt_traffic *tr, lt_traffic_config *cfg);

/* Changes the edge margin (-1..65536) for the tracks that start or end
 * from the next update on: 0, or LT_ERROR_NULL / LT_ERROR_RANGE. */
LT_API int lt_traffic_set_edge_margin(lt_traffic *tr, int margin);

/* Called for each track that ends, after the update (or flush) that ended
 * it is complete, in increasing id order; the callback may read the stats
 * but must not update or flush tr.  cb NULL removes it. */
typedef void (*lt_traffic_end_callback)(const lt_traffic_path *path,
                                        void *user_data);
LT_API int lt_traffic_set_end_callback(lt_traffic *tr,
                                       lt_traffic_end_callback cb,
                                       void *user_data);

/* Feeds one frame: its index (greater than the previous one's), its
 * timestamp in seconds (finite, not less than the previous one's), its
 * size (1..65536 on a side) and its count active tracks (0..capacity; tracks
 * may be NULL when count is 0), each with a distinct id >= 1 and its x, y
 * inside the frame; the other lt_track fields are not read.
 * Returns the number of tracks that ended in this frame, or a negative
 * lt_error: LT_ERROR_NULL, LT_ERROR_SIZE (frame size, count < 0),
 * LT_ERROR_FULL (count above capacity, or the flow window already holds
 * flow_capacity frames with endings), LT_ERROR_RANGE (frame index or time
 * going back, a NaN or infinite time, an id below 1 or repeated, a
 * position outside the frame).  On error nothing changes. */
LT_API int lt_traffic_update(lt_traffic *tr, int64_t frame, double timestamp,
                             int width, int height, const lt_track *tracks,
                             int count);

/* Ends every open track, as at the end of a stream, at the last frame;
 * returns how many ended (or LT_ERROR_FULL, as above, changing nothing).
 * Later updates go on, and an id seen again then starts a new track. */
LT_API int lt_traffic_flush(lt_traffic *tr);

/* Forgets everything, as if just created (the callback, the lines and the
 * scale stay; the lines' counts go back to 0). */
LT_API int lt_traffic_reset(lt_traffic *tr);

LT_API int lt_traffic_get_stats(const lt_traffic *tr, lt_traffic_stats *out);

/* Count lines and speed (see the top of this file). */
#define LT_TRAFFIC_MAX_LINES 16
#define LT_TRAFFIC_SPEED_SAMPLES 8
#define LT_TRAFFIC_LINE_LIMIT 1048576 /* |coordinate| of a line's end */

/* One item of a lines list, as lt_traffic_lines_next() reads it. */
typedef struct {
    int x1, y1, x2, y2; /* the line's ends, pixels; set when well formed */
    size_t start;       /* offset of the item's text in the list */
    size_t length;      /* its length in bytes, >= 1 */
} lt_traffic_line_item;

/* Reads the next item of a lines list "x1,y1,x2,y2;x1,y1,x2,y2;...",
 * with the rules of lt_targets_next() (lt-targets.h) and four numbers in
 * an item instead of two.  Returns 1 (item set), 0 at the end, or
 * LT_ERROR_PARSE for a malformed item (start and length set; the caller
 * may go on), LT_ERROR_NULL / LT_ERROR_RANGE as lt_targets_next(). */
LT_API int lt_traffic_lines_next(const char *text, size_t *pos,
                                 lt_traffic_line_item *item);

/* Adds a count line from (x1, y1) to (x2, y2), each coordinate within
 * +-LT_TRAFFIC_LINE_LIMIT.  The open tracks' sides of it are taken from
 * the next update on.  Returns its index (0 for the first), or
 * LT_ERROR_NULL, LT_ERROR_RANGE (a zero-length line, a coordinate out of
 * range), LT_ERROR_FULL (LT_TRAFFIC_MAX_LINES lines already). */
LT_API int lt_traffic_add_line(lt_traffic *tr, int x1, int y1, int x2,
                               int y2);

/* Removes every line and its counts. */
LT_API int lt_traffic_clear_lines(lt_traffic *tr);

/* The number of lines (>= 0), or LT_ERROR_NULL. */
LT_API int lt_traffic_line_count(const lt_traffic *tr);

/* A line and what has crossed it since it was added (or the last reset). */
typedef struct {
    int x1, y1, x2, y2;
    int64_t pos, neg;     /* crossings each way */
    int64_t speeds;       /* crossings counted with a known speed */
    double mean_kmh;      /* their mean speed, km/h; 0 when speeds is 0 */
} lt_traffic_line_stats;

/* Returns 0, or LT_ERROR_NULL, LT_ERROR_RANGE (index not in
 * 0..lt_traffic_line_count() - 1). */
LT_API int lt_traffic_get_line(const lt_traffic *tr, int index,
                               lt_traffic_line_stats *out);

/* Sets the scale for speeds, metres per pixel: > 0 and finite, or 0 for
 * none (speeds unknown).  Applies to the speeds worked out from then on;
 * a line's mean keeps those already added.  0, or LT_ERROR_NULL /
 * LT_ERROR_RANGE. */
LT_API int lt_traffic_set_scale(lt_traffic *tr, double metres_per_pixel);

/* The speed of open track id (one of the last update's tracks) in km/h:
 * 1 with *kmh set when known, 0 when not (no scale, fewer than two
 * positions a microsecond or more apart; *kmh is then 0), LT_ERROR_NOT_FOUND if
 * no open track has that id, LT_ERROR_NULL. */
LT_API int lt_traffic_get_speed(const lt_traffic *tr, int id, double *kmh);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_TRAFFIC_H */
