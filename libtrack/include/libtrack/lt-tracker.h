/* libtrack: template update and the multi-target tracker.
 *
 * Each target holds an n x n template cut from the frame where it was
 * designated, or, for one a detection started or re-cut (see
 * lt_tracker_associate()), a tw x th one sized to the vehicle's box by
 * lt_sad_template_size() (at most 4 n and 128 a side).  Every frame,
 * lt_tracker_update() searches each target's window with
 * lt_sad_search_rect() (for a target detections follow: at the place their
 * velocity predicts, a quarter of the window wide while detected, half
 * while coasting, at least 9 positions), moves the target to the best
 * match and blends the matched patch into its template:
 *     T(k+1) = a * Match(k) + (1 - a) * T(k).
 * The template is stored in 8.8 fixed point, so that a small a (0.005 moves
 * a template by 1/256 of a grey level per frame and per level of difference)
 * still changes it; matching uses its rounding to 8 bits.
 *
 * Edges.  A target is followed while its centre is inside the frame.  A
 * template is always cut wholly inside the frame (moved inwards when the
 * point it is cut around is nearer an edge than n / 2: the target's centre
 * then keeps its offset from the template's); while the search window
 * lies wholly inside the frame it is lt_sad_search()'s, and otherwise the
 * template is compared only where it overlaps the frame, on every
 * position at which at least ceil(n / 2) of its columns and of its rows
 * are inside, by the mean absolute difference of the overlap (the
 * smallest wins; ties as lt_sad_search() breaks them).  Nothing outside
 * the frame is read.  A target whose search finds no such position moves
 * by its velocity; it leaves the view, and ends, when its centre is
 * outside the frame.
 *
 * Vehicles.  Each target has a box, the vehicle's (lt_track.box): the
 * template's square for a point given by a person, the detection's for a
 * target a detector started, moved with the target and pulled to the
 * detections lt_tracker_associate() assigns to it (see there).  Its
 * extent (lt_track.extent) is the whole vehicle's box: the same, but where
 * the frame's edge cuts a vehicle whose size is known from its detections
 * wholly in view (a vehicle leaving), which keeps that size beyond the
 * frame; lt_track.box is the extent clipped to the frame.
 *
 * Ids count up from cfg.first_id (1 by default) and are never reused by
 * one tracker; a tracker made anew for a stream can go on from the last
 * one's lt_tracker_next_id().  All memory is allocated by lt_tracker_new():
 * the templates and one frame-sized grey buffer.
 */
#ifndef LIBTRACK_LT_TRACKER_H
#define LIBTRACK_LT_TRACKER_H

#include <libtrack/lt-common.h>
#include <libtrack/lt-assign.h>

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

/* Allocates a template of n x n (1 <= n <= 255).  *out is owned by the
 * caller and freed with lt_template_free(). */
LT_API int lt_template_new(int n, lt_template **out);
LT_API void lt_template_free(lt_template *t);

/* Copies the n x n patch of frame (GRAY8) whose top-left corner is (x, y)
 * into t (both the fixed-point and the 8-bit form).  The patch must lie in
 * the frame. */
LT_API int lt_template_set(lt_template *t, const lt_image *frame, int x,
                           int y);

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
 * only when that lies strictly inside the small window and is close to
 * the target's recent matches: SAD * 32 <= 5 * E + 32 * N_t^2, E being 8
 * times an average of its usual SADs (8 SAD on its first update, then
 * E = E - E / 8 + SAD after each update whose match is usual: SAD * 8 <=
 * 2 * E + 16 * N_t^2, within twice the usual and two grey levels a pixel),
 * that is within a quarter more than the usual and one grey level a pixel
 * (after a camera jolt the small window may hold the template's match on
 * a uniformly painted vehicle's body, off its features, within the usual
 * test's bounds but not within these).  Otherwise,
 * and on a target's first update, the full window is searched as in
 * LT_SEARCH_FULL.  A camera jolt or a lost match so costs one full search;
 * steady motion costs a sixteenth of it, and a look-alike elsewhere in the
 * full window does not steal a target that is still where it was
 * predicted. */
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
    int capacity;        /* most targets tracked at once, 1..4096 */
    double max_score;    /* abandon a target whose mean absolute difference
                          * per pixel exceeds this (0 = never, 0..255) */
    lt_search_mode search_mode;
    int first_id;        /* the first target's id, 1..INT_MAX - 1 */
    /* Tracking by detection (lt_tracker_associate()): */
    int confirm_hits;    /* k: a target a detector started is confirmed */
    int confirm_frames;  /* once detected in k of its first m frames with
                          * detections (1 <= k <= m <= 1000) */
    int max_coast;       /* a confirmed target that no detection matched
                          * for more than this many frames with detections
                          * ends (0..1000000) */
    double high_confidence; /* detections at or above: first pass, may
                             * start targets */
    double low_confidence;  /* at or above (and below high): second pass
                             * only; below: ignored (0 <= low <= high <= 1) */
    int memory;          /* a confirmed target that leaves the view at most
                          * LT_MEMORY_SPEED pixels a frame is remembered
                          * for this many frames, and a detection where it
                          * left brings it back with its id
                          * (lt_tracker_associate()); 0 = never
                          * (0..1000000) */
    double min_relative_size; /* a detection wholly in view whose longer
                          * side is less than this share of the scene's
                          * usual vehicle's starts no target (step 5 of
                          * lt_tracker_associate()); 0 = any size, [0, 1] */
} lt_tracker_config;

/* The fastest a target may leave the view and be remembered, pixels a
 * frame, or the most its velocity may differ from the scene's (see
 * lt_tracker_config.memory and lt_tracker_associate()): a vehicle the
 * drifting view of a hovering camera cuts, parked or queued, may come back
 * into it; one driving out does not. */
#define LT_MEMORY_SPEED 1.0

/* Defaults for a width x height frame: the sizes above, a = 0.025, capacity
 * 64, max_score 0, LT_SEARCH_PREDICTIVE, first id 1, confirmation 3 of 5,
 * max_coast 30, confidences 0.5 and 0.1, memory 150 (5 s at 30 fps),
 * min_relative_size 0.3 (a motorcycle seen from above is about 0.45 of
 * a car's length, a person about 0.1 to 0.2). */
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

/* Where a target is in its life. */
typedef enum {
    LT_TRACK_TENTATIVE = 0, /* started by a detection, not yet confirmed */
    LT_TRACK_CONFIRMED      /* confirmed, or designated */
} lt_track_state;

/* One target's state, as reported after an update. */
typedef struct {
    int id;              /* >= 1, unique within the tracker's life */
    int x, y;            /* the target's centre in frame pixels (the
                          * template's, plus its offset at an edge) */
    int vx, vy;          /* displacement over the last update, pixels */
    uint32_t sad;        /* SAD of the last match (0 when just added) */
    double score;        /* sad / (n * n): mean absolute difference, 0..255 */
    int64_t first_frame; /* frame index at which it was added */
    int64_t frames;      /* updates survived */
    int64_t unconfirmed; /* updates since the last lt_tracker_confirm() (or
                          * since it was added) */
    int candidates;      /* patches compared by the last update */
    lt_box box;          /* the vehicle's box, clipped to the frame */
    double confidence;   /* 0..1, higher is better: s * c, with
                          * s = max(0, 1 - score / 32) (a template matching
                          * within 32 grey levels a pixel on average) and
                          * c = d * (1 - coast / (max_coast + 1)), d the
                          * confidence of the last detection associated
                          * with it (1 if none ever was) */
    int state;           /* lt_track_state */
    int designated;      /* 1 if added by lt_tracker_add*(): never ended
                          * for want of detections, not replaced by one */
    int hits;            /* detections associated with it so far */
    int coast;           /* frames with detections since the last one
                          * associated with it (0: matched in the last) */
    void *user;          /* lt_tracker_set_user(); NULL at first */
    lt_box extent;       /* the vehicle's whole box, not clipped: where the
                          * frame's edge cuts a vehicle whose size its
                          * detections wholly in view gave, that size, so
                          * that it reaches beyond the frame; else box */
} lt_track;

/* Why a target ended. */
typedef enum {
    LT_END_REMOVED = 0,  /* lt_tracker_remove() or lt_tracker_clear() */
    LT_END_LEFT_VIEW,    /* it touched the frame's edge or was heading out */
    LT_END_LOST,         /* its score exceeded max_score */
    LT_END_UNCONFIRMED,  /* no lt_tracker_confirm() for longer than its
                          * expiry (lt_tracker_set_expiry()) */
    LT_END_TENTATIVE,    /* a tentative target not detected k times in its
                          * first m frames with detections */
    LT_END_UNDETECTED    /* a confirmed target no detection matched for
                          * more than max_coast frames with detections */
} lt_end_reason;

/* "removed", "left the view", "lost", "unconfirmed", "not confirmed",
 * "not detected"; NULL for a value that is not an lt_end_reason. */
LT_API const char *lt_end_reason_name(lt_end_reason reason);

typedef struct lt_tracker lt_tracker;

LT_API int lt_tracker_new(const lt_tracker_config *cfg, lt_tracker **out);
LT_API void lt_tracker_free(lt_tracker *tr);

/* The settings in force (sizes resolved from 0 to their defaults). */
LT_API int lt_tracker_get_config(const lt_tracker *tr, lt_tracker_config *cfg);

/* Change alpha, max_score, the search mode or max_coast while running. */
LT_API int lt_tracker_set_alpha(lt_tracker *tr, double alpha);
LT_API int lt_tracker_set_max_score(lt_tracker *tr, double max_score);
LT_API int lt_tracker_set_search_mode(lt_tracker *tr, lt_search_mode mode);
LT_API int lt_tracker_set_max_coast(lt_tracker *tr, int max_coast);
/* Changes memory (lt_tracker_config.memory) while running: the targets
 * remembered longer than the new value end on the next
 * lt_tracker_update().  0 or LT_ERROR_RANGE. */
LT_API int lt_tracker_set_memory(lt_tracker *tr, int memory);
/* Changes min_relative_size while running (from the next
 * lt_tracker_associate()).  0 or LT_ERROR_RANGE. */
LT_API int lt_tracker_set_min_relative_size(lt_tracker *tr, double share);

/* Frames given to lt_tracker_add() and lt_tracker_update() are the
 * tracker's size, GRAY8 (a grey image or a luma plane) or any RGB-family
 * format.  Templates and searches work on luma: an RGB frame is converted
 * as lt_image_to_gray() does, but only inside the windows searched (or
 * whole, if they cover it), into a buffer the tracker owns, so that the
 * result is exactly that of tracking the converted frame at a fraction of
 * the conversion's cost.
 *
 * Adds a target centred on (x, y) of frame, cutting its template there.
 * Returns its id (>= 1), or LT_ERROR_FULL, LT_ERROR_RANGE (the template
 * would not fit in the frame there), LT_ERROR_MISMATCH (frame size), ... */
LT_API int lt_tracker_add(lt_tracker *tr, const lt_image *frame, int x, int y);

/* A designated target as lt_tracker_add() adds it, but at any point (x, y)
 * inside the frame: a template that would cross an edge is cut moved
 * inwards (see Edges above).  id is 0 for the next id, or one that
 * lt_tracker_reserve_id() gave (or any id below lt_tracker_next_id() that
 * no active target has: a caller handing out ids before this tracker
 * existed, with first_id past them).  box, if not NULL, is the vehicle's
 * box (clipped to the frame; it must overlap it), else the template's
 * square centred on (x, y).  Returns the id, or
 * LT_ERROR_RANGE (point outside the frame, id not reserved or in use, box
 * not in the frame), LT_ERROR_FULL, ... */
LT_API int lt_tracker_add_target(lt_tracker *tr, const lt_image *frame,
                                 int x, int y, int id, const lt_box *box);

/* Takes the next id for a target to be added later with
 * lt_tracker_add_target().  The one function of a tracker that may be
 * called from another thread while the tracker is in use.  Returns the id,
 * or LT_ERROR_NULL, LT_ERROR_FULL (ids exhausted). */
LT_API int lt_tracker_reserve_id(lt_tracker *tr);

/* The id the next new target (or reservation) will get. */
LT_API int lt_tracker_next_id(const lt_tracker *tr);

/* Attaches a pointer of the caller's to target id (lt_track.user); the
 * tracker never reads it.  0 or LT_ERROR_NOT_FOUND. */
LT_API int lt_tracker_set_user(lt_tracker *tr, int id, void *user);

/* A detection, in frame pixels. */
typedef struct {
    lt_box box;          /* its box: finite, w and h > 0, at most 4 times
                          * the frame on a side, within a frame's size of
                          * it; clipped to the frame when used */
    double confidence;   /* 0..1 (a detector without one: 1) */
} lt_tracker_detection;

/* 0 if d can be used in a width x height frame, else LT_ERROR_RANGE with
 * lt_last_error() saying why (NaN, negative or huge box, a box outside
 * the frame, a confidence outside 0..1), or LT_ERROR_NULL. */
LT_API int lt_tracker_detection_check(const lt_tracker_detection *d,
                                      int width, int height);

/* What lt_tracker_associate() did. */
typedef struct {
    int ignored;         /* detections lt_tracker_detection_check() refused */
    int dropped;         /* beyond capacity, or below low_confidence */
    int matched;         /* assigned in the first pass */
    int matched_low;     /* assigned in the second pass */
    int started;         /* tentative targets started */
    int ended;           /* targets ended */
    int revived;         /* remembered targets brought back (step 5) */
    int small;           /* first-pass detections left over that were too
                          * small to start a target (step 5) */
} lt_assoc_stats;

/* Associates the detections of frame (the one of the last
 * lt_tracker_update(), same format) with the targets, as SORT and ByteTrack
 * do.  Call it on every frame that has detections (a frame without any,
 * a detector skipping frames, is only lt_tracker_update()'d):
 *  1. detections lt_tracker_detection_check() refuses are ignored; boxes are
 *     clipped to the frame; of the rest, at most capacity are kept, the
 *     most confident (ties: the first given), and those below
 *     low_confidence are dropped;
 *  2. cost of target t and detection d: 1 - IoU(t.box, d.box) + e / R, e
 *     the distance between the boxes' centres (t.box: clipped to the frame,
 *     as d's is), R = search_size / 2 (for a
 *     coasting target R (1 + coast / (max_coast + 1)): its place is a
 *     prediction, less sure the longer it coasts), or beyond the gate if
 *     e > R, or, for a tentative target, if IoU < 0.3 (as ByteTrack
 *     activates a track only on an overlapping detection: a detector's
 *     recurring speck, whose box moves by its own size between frames, is
 *     not confirmed by the distance gate alone); but e / R - 2 (below any
 *     other target's)
 *     when t is designated and its centre lies inside d's box, so that a
 *     detection on a designated target goes to it;
 *  3. first pass: the targets and the detections at or above
 *     high_confidence, assigned one to one by lt_assigner with gate 1.5;
 *     second pass: the confirmed targets left and the other detections,
 *     gate 1.0 (as ByteTrack's: matched to tentative targets, a
 *     detector's recurring unsure box on something else would reach k of
 *     m), but not a box at the frame's edge (within a pixel of it) that,
 *     laid out to the target's size as in step 4, would leave its centre
 *     judged out of view (by its known size on that axis, else by the
 *     scene's usual vehicle, the mean sides of two or more other
 *     confirmed targets of known size; with neither, the box may match):
 *     such an unsure box is mostly a vehicle on its way in or out, which
 *     is not tracked, or ground the view cuts;
 *  4. a matched target is pulled to its detection: its centre becomes the
 *     box's centre (rounded down); its extent gets the centre of the
 *     detection's box and the mean of the old size and that box's, where
 *     the box is first extended on an axis on which the frame's edge cuts
 *     it on one side only and the target's size across it (its extent's
 *     after its last detection the edge did not cut on that axis) is
 *     larger: to that size, its inner side kept; when the match is good (first
 *     pass and IoU >= 0.3), its template is cut anew there; hits + 1, coast
 *     0, and a tentative target detected k times within its first m frames
 *     with detections is confirmed; but a target only ever detected as a
 *     box that touches the frame's edge (within a pixel) and is larger
 *     than 4 N_t (the largest template, at most 128) on a side, ground
 *     the view cuts (a lawn, a roof) rather than a vehicle entering, is
 *     not: its m frames start with its first detection that is wholly in
 *     view or no larger than that;
 *  5. a first-pass detection left over whose box is not already someone's
 *     (IoU > 0.3 with a target's box, or either centre inside the other's
 *     box) starts a tentative target at its centre, with its box (a
 *     vehicle entering is taken while partly in view); on the tracker's
 *     first call, as ByteTrack does on a stream's first frame, it is
 *     confirmed at once (those vehicles were there before the stream),
 *     unless it is such ground at the edge; but first, if a remembered
 *     target (see below) is there, it brings back the nearest such one,
 *     confirmed, with its id and user data: one whose extent as last
 *     reported, moved with the scene since (below), in view or not,
 *     overlaps the detection's box laid out to its known size as in step
 *     4 at IoU >= 0.3, or whose centre is within
 *     L / 2 min(1, f / (max_coast + 1)) of that box's, L the longer side
 *     of its box and f the frames since it left (so
 *     that a vehicle beside it the detector only now sees does not take
 *     its id); one brought back that no detection matches for more than
 *     m - k frames after is remembered again, its memory running on from
 *     when it first left (no end callback): a lone false detection where
 *     a vehicle left, or a glimpse of the vehicle at the edge, does not
 *     bring back a target that then coasts; and a detection wholly in view (not within a pixel of
 *     the frame's edge) whose longer side is less than min_relative_size
 *     times the scene's usual vehicle's longer side (the lower median of
 *     the longer sides of the confirmed targets whose size is known, when
 *     there are two or more: of a car and a bus, the car's; while fewer
 *     are known, of the longer sides of all the confirmed targets'
 *     extents, which the edge can only shorten) neither starts
 *     nor brings back a target:
 *     seen from above, the vehicles of one scene are of one scale, and a
 *     box a fraction of theirs is a person, a sign or a speck (a vehicle
 *     cut by the edge may look that small, and is not judged);
 *  6. every other target coasts (except a designated one that no
 *     detection has matched yet: it is tracked by its template alone, as
 *     without detections): coast + 1; a tentative one that can no
 *     longer reach k detections in its first m frames, or, still waiting
 *     at the edge, has coasted more than m - k frames, ends
 *     (LT_END_TENTATIVE), a confirmed one coasting more than max_coast
 *     frames ends (LT_END_UNDETECTED), a designated one never does; a
 *     coasting target whose velocity takes its centre out of the frame by
 *     the next frame ends (LT_END_LEFT_VIEW), as lt_tracker_update()
 *     ends one (a target detections follow moves at their velocity, not
 *     the search's, and is kept in the frame by the search until then);
 *     so does a confirmed, not designated target whose box is at the
 *     frame's edge (within a pixel of it), whose velocity points out
 *     through that edge, that was detected on m frames with detections
 *     in a row up to its last detection and has since coasted more than
 *     m - k frames: a vehicle the edge cuts that the detector saw steadily
 *     and no longer sees is leaving, however slowly (one it saw only now
 *     and then coasts on).
 * A confirmed, not designated target that ends because it left the view
 * (here or in lt_tracker_update()) moving at most LT_MEMORY_SPEED pixels a
 * frame, or moving as the scene does (below), is remembered for memory
 * frames
 * (lt_tracker_update() calls; it
 * ends on the memory + 1-th after the frame it left on): it
 * is no target meanwhile (not counted, reported or found by id), the end
 * callback is called for it only when it ends for good (with
 * LT_END_LEFT_VIEW: memory frames passed, or its slot was the oldest
 * remembered one when a new target needed one), or with LT_END_REMOVED by
 * lt_tracker_clear().  With a drifting view, a parked or queued vehicle it
 * cuts leaves and comes back: ByteTrack keeps such a "lost" track for 30
 * frames.  The scene's motion is measured on every call, over the
 * confirmed, not designated targets matched on this frame after an
 * earlier detection, when there are three or more (else it is taken as
 * still): on each axis the median of their extents' steps since their
 * detection before, per frame.  It moves each remembered target's extent
 * on every lt_tracker_update() until the next call (a camera that pans
 * away and back brings back a parked vehicle where it is now, not where
 * it left); and each of those targets whose box is wholly in view adds
 * its own step less the scene's to an exponential average (each frame
 * weighing 1/8): one that leaves after 8 or more such frames, this average
 * within LT_MEMORY_SPEED, moves as the scene does, however fast the view
 * takes it out.  The extent is the box extended to the vehicle's known
 * size where the edge cuts it (step 4).
 * A coasting target is searched for around the place its velocity
 * predicts.  st, if not NULL, is filled in.  Returns the number of active
 * targets, or LT_ERROR_NULL, LT_ERROR_MISMATCH, ... (dets may be NULL when
 * n is 0). */
LT_API int lt_tracker_associate(lt_tracker *tr, const lt_image *frame,
                                const lt_tracker_detection *dets, int n,
                                lt_assoc_stats *st);

/* lt_tracker_associate() with detections of two kinds: dets as there,
 * and low, the n_low detections that their detector reports below its
 * own threshold (ByteTrack's low-score boxes: most are vehicles it is
 * unsure of, some are not), which go to the second pass only, whatever
 * their confidence, and so may keep a confirmed target (when not at the
 * frame's edge) but never start one.  Those
 * below low_confidence are dropped as the others are; when more than
 * capacity are given, the first-pass detections are kept first.  low may
 * be NULL when n_low is 0. */
LT_API int lt_tracker_associate_split(lt_tracker *tr, const lt_image *frame,
                                      const lt_tracker_detection *dets, int n,
                                      const lt_tracker_detection *low,
                                      int n_low, lt_assoc_stats *st);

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

/* Removes every target, and ends the remembered ones (LT_END_REMOVED);
 * returns how many targets there were. */
LT_API int lt_tracker_clear(lt_tracker *tr);

/* Id of the target nearest (x, y) whose centre is within max_dist pixels
 * (max_dist < 0: any distance), or LT_ERROR_NOT_FOUND. */
LT_API int lt_tracker_find_nearest(const lt_tracker *tr, int x, int y,
                                   int max_dist);

/* Called with each target that ends, with why, and the user_data given to
 * lt_tracker_set_end_callback() (cb NULL: none is called). */
typedef void (*lt_end_callback)(const lt_track *track, lt_end_reason reason,
                                void *user_data);
LT_API int lt_tracker_set_end_callback(lt_tracker *tr, lt_end_callback cb,
                                       void *user_data);

/* Tracks every target into frame (see lt_tracker_add() for its format).
 * Targets that end are reported through the end callback, if set, before
 * it returns.  Returns the number of active targets. */
LT_API int lt_tracker_update(lt_tracker *tr, const lt_image *frame);

/* Active targets, in the order they were added (oldest first), tentative
 * ones included (lt_track.state tells them). */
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
