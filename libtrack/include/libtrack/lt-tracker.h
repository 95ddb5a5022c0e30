/* libtrack: template update and the multi-target tracker.
 *
 * Each target holds an n x n template cut from the frame where it was
 * designated.  Every frame, lt_tracker_update() searches each target's
 * window with lt_sad_search(), moves the target to the best match and
 * blends the matched patch into its template:
 *     T(k+1) = a * Match(k) + (1 - a) * T(k).
 * The template is stored in 8.8 fixed point, so that a small a (0.005 moves
 * a template by 1/256 of a grey level per frame and per level of difference)
 * still changes it; matching uses its rounding to 8 bits.
 * A target is leaving the view, and is abandoned with its slot reused, when
 * its best match touches the frame's edge (the search, clipped to the frame,
 * cannot follow it further) or when its template, moved once more by the
 * displacement of the last frame, would no longer lie wholly in the frame.
 * Ids count up from 1 and are never reused by one tracker.  All memory is
 * allocated by lt_tracker_new(): the templates and one frame-sized grey
 * buffer.
 */
#ifndef LIBTRACK_LT_TRACKER_H
#define LIBTRACK_LT_TRACKER_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LT_DEFAULT_ALPHA 0.025

/* One template in 8.8 fixed point.  Owned by the caller (or a tracker). */
typedef struct {
    int size;           /* n: the template is n x n */
    uint16_t *acc;      /* n * n values, 256 * grey level */
    uint8_t *pixels;    /* n * n values, the 8-bit rounding of acc */
} lt_template;

/* Allocates a template of n x n (1 <= n <= 255).  *out is owned by the caller
 * and freed with lt_template_free(). */
LT_API int lt_template_new(int n, lt_template **out);
LT_API void lt_template_free(lt_template *t);

/* Copies the n x n patch of frame (GRAY8) whose top-left corner is (x, y)
 * into t (both the fixed-point and the 8-bit form).  The patch must lie in
 * the frame. */
LT_API int lt_template_set(lt_template *t, const lt_image *frame, int x, int y);

/* T = a * patch + (1 - a) * T for the patch of frame at top-left (x, y);
 * a in [0, 1].  In fixed point: acc += round(A * (256 * p - acc) / 65536)
 * with A = round(a * 65536), rounding halves away from zero; pixels are
 * (acc + 128) >> 8. */
LT_API int lt_template_update(lt_template *t, const lt_image *frame, int x,
                              int y, double a);

/* How a target's new position is searched for.
 *
 * LT_SEARCH_FULL is the paper's: every patch of the N_search x N_search
 * window around the last position.
 *
 * LT_SEARCH_PREDICTIVE first searches, just as exhaustively, a small
 * window around the predicted position (the last one moved by the last
 * displacement), N_search / 4 wide (at least 9), and keeps its best match
 * only when that lies strictly inside the small window and is as good as
 * the target's recent matches: SAD * 8 <= 2 * E + 16 * N_t^2, E being 8
 * times an average of its usual SADs (8 SAD on its first update, then
 * E = E - E / 8 + SAD after each update whose match passes that test),
 * that is within twice the usual and two grey levels a pixel.  Otherwise, and on a target's first update, the
 * full window is searched as in LT_SEARCH_FULL.  A camera jolt or a lost
 * match so costs one full search; steady motion costs a sixteenth of it,
 * and a look-alike elsewhere in the full window does not steal a target
 * that is still where it was predicted. */
typedef enum {
    LT_SEARCH_FULL = 0,
    LT_SEARCH_PREDICTIVE
} lt_search_mode;

/* Tracker settings.  Fill with lt_tracker_config_init(), then change. */
typedef struct {
    int width, height;   /* frame size the tracker works on */
    int template_size;   /* N_t; 0 = lt_default_template_size() */
    int search_size;     /* N_search; 0 = lt_default_search_size() */
    double alpha;        /* template update rate a, [0, 1] */
    int capacity;        /* most targets tracked at once, >= 1 */
    double max_score;    /* abandon a target whose mean absolute difference
                          * per pixel exceeds this (0 = never, 0..255) */
    lt_search_mode search_mode;
} lt_tracker_config;

/* Defaults for a width x height frame: the sizes above, a = 0.025, capacity
 * 64, max_score 0, LT_SEARCH_FULL. */
LT_API void lt_tracker_config_init(lt_tracker_config *cfg, int width,
                                   int height);

/* The frame sizes lt_tracker_new accepts with cfg's template size
 * (cfg->width and cfg->height are not read): *min_width <= width <=
 * *max_width and *min_height <= height <= *max_height.  A template size
 * T > 0 needs frames of at least T x T; 0, whose default shrinks to the
 * frame, takes any size from 1 x 1; the largest is 65536 a side.  For
 * negotiation: the other settings are lt_tracker_new's to check.  Returns
 * 0, or LT_ERROR_NULL, or LT_ERROR_SIZE (a template size outside 0..255;
 * the outputs are then untouched). */
LT_API int lt_tracker_frame_limits(const lt_tracker_config *cfg,
                                   int *min_width, int *max_width,
                                   int *min_height, int *max_height);

/* One target's state, as reported after an update. */
typedef struct {
    int id;              /* >= 1, unique within the tracker's life */
    int x, y;            /* template centre in frame pixels */
    int vx, vy;          /* displacement over the last update, pixels */
    uint32_t sad;        /* SAD of the last match (0 when just added) */
    double score;        /* sad / (n * n): mean absolute difference, 0..255 */
    int64_t first_frame; /* frame index at which it was added */
    int64_t frames;      /* updates survived */
    int64_t unconfirmed; /* updates since the last lt_tracker_confirm() (or
                          * since it was added) */
    int candidates;      /* patches compared by the last update */
} lt_track;

/* Why a target ended. */
typedef enum {
    LT_END_REMOVED = 0,  /* lt_tracker_remove() or lt_tracker_clear() */
    LT_END_LEFT_VIEW,    /* it touched the frame's edge or was heading out */
    LT_END_LOST,         /* its score exceeded max_score */
    LT_END_UNCONFIRMED   /* no lt_tracker_confirm() for longer than its
                          * expiry (lt_tracker_set_expiry()) */
} lt_end_reason;

/* "removed", "left the view", "lost", "unconfirmed"; NULL for a value that is
 * not an lt_end_reason. */
LT_API const char *lt_end_reason_name(lt_end_reason reason);

typedef struct lt_tracker lt_tracker;

LT_API int lt_tracker_new(const lt_tracker_config *cfg, lt_tracker **out);
LT_API void lt_tracker_free(lt_tracker *tr);

/* The settings in force (sizes resolved from 0 to their defaults). */
LT_API int lt_tracker_get_config(const lt_tracker *tr, lt_tracker_config *cfg);

/* Changes alpha, max_score or the search mode while running (other fields
 * are ignored). */
LT_API int lt_tracker_set_alpha(lt_tracker *tr, double alpha);
LT_API int lt_tracker_set_max_score(lt_tracker *tr, double max_score);
LT_API int lt_tracker_set_search_mode(lt_tracker *tr, lt_search_mode mode);

/* Frames given to lt_tracker_add() and lt_tracker_update() are the
 * tracker's size, GRAY8 (a grey image or a luma plane) or any RGB-family
 * format.  Templates and searches work on luma: an RGB frame is converted
 * as lt_image_to_gray() does, but only inside the windows searched (or
 * whole, if they cover it), into a buffer the tracker owns, so that the
 * result is exactly that of tracking the converted frame at a fraction of
 * the conversion's cost.
 *
 * Adds a target centred on (x, y) of frame, cutting its template there.  Returns its id (>= 1), or LT_ERROR_FULL,
 * LT_ERROR_RANGE (the template would not fit in the frame there),
 * LT_ERROR_MISMATCH (frame size), ... */
LT_API int lt_tracker_add(lt_tracker *tr, const lt_image *frame, int x, int y);

/* Targets found by a detector (vehicle extraction) rather than designated by
 * a person can be made to expire: once target id has an expiry of frames > 0,
 * it ends with LT_END_UNCONFIRMED on the first update that would make it go
 * more than frames updates without lt_tracker_confirm().  That ends a
 * template that has slid off its vehicle onto the road, where the detector
 * no longer sees anything.  Setting an expiry counts as a confirmation;
 * frames = 0 (every new target's setting) means never.  Both return 0,
 * LT_ERROR_NOT_FOUND or LT_ERROR_RANGE (frames < 0). */
LT_API int lt_tracker_set_expiry(lt_tracker *tr, int id, int frames);
/* Marks target id as seen by the detector in the frame of the last update. */
LT_API int lt_tracker_confirm(lt_tracker *tr, int id);

/* Removes a target by id: 0 or LT_ERROR_NOT_FOUND. */
LT_API int lt_tracker_remove(lt_tracker *tr, int id);

/* Removes every target; returns how many there were. */
LT_API int lt_tracker_clear(lt_tracker *tr);

/* Id of the target nearest (x, y) whose centre is within max_dist pixels
 * (max_dist < 0: any distance), or LT_ERROR_NOT_FOUND. */
LT_API int lt_tracker_find_nearest(const lt_tracker *tr, int x, int y,
                                   int max_dist);

/* Tracks every target into frame (see lt_tracker_add() for its format).  Targets that
 * end are reported through the callback, if set, before it returns.
 * Returns the number of active targets. */
typedef void (*lt_end_callback)(const lt_track *track, lt_end_reason reason,
                                void *user_data);
LT_API int lt_tracker_set_end_callback(lt_tracker *tr, lt_end_callback cb,
                                       void *user_data);
LT_API int lt_tracker_update(lt_tracker *tr, const lt_image *frame);

/* Active targets, in the order they were added (oldest first). */
LT_API int lt_tracker_count(const lt_tracker *tr);
LT_API int lt_tracker_get(const lt_tracker *tr, int index, lt_track *out);
/* The state of target id, or LT_ERROR_NOT_FOUND. */
LT_API int lt_tracker_lookup(const lt_tracker *tr, int id, lt_track *out);

/* Frames seen by lt_tracker_update() so far. */
LT_API int64_t lt_tracker_frame(const lt_tracker *tr);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_TRACKER_H */
