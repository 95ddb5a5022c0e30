/* libtrack: where new targets come from, besides a click.
 *
 * A list of points in text, "x,y;x,y;...", as a person writes it on a
 * command line (templatetrack's targets property), read one item at a time
 * so that a malformed item can be reported and skipped while the others
 * are used.
 *
 * The rule that turns a vehicle detection (lt_extract's, or any
 * detector's) into a new target of a tracker, but never into a second
 * track for a vehicle already tracked.  A vehicle becomes a new target at
 * its centre of gravity, rounded to the nearest pixel (halves up),
 *     x = floor(cx + 0.5), y = floor(cy + 0.5),
 * when all of these hold, checked in this order:
 *   1. its box is wholly in view: it is not empty and touches no edge of
 *      the tracker's width x height frame (x > 0, y > 0, x + w < width,
 *      y + h < height);
 *   2. the N_t x N_t template centred on (x, y), top-left corner
 *      (x - N_t / 2, y - N_t / 2), lies at least N_search / 2 + 1 pixels
 *      inside every edge (N_t, N_search the tracker's template and search
 *      sizes), so that a vehicle on its way out, which the tracker has just
 *      dropped at the edge, is not taken again under a new id;
 *   3. no active track of the tracker follows it already: none has its
 *      centre within N_t pixels (Euclidean, distance <= N_t) of (x, y), nor
 *      its centre inside the box (x <= t.x < x + w, y <= t.y < y + h).
 * The tracker's tracks are read as they are at the call: a target added
 * for one vehicle counts as a track for the next vehicle of the same
 * frame.  Neither function allocates or keeps a pointer past the call.
 */
#ifndef LIBTRACK_LT_TARGETS_H
#define LIBTRACK_LT_TARGETS_H

#include <libtrack/lt-common.h>
#include <libtrack/lt-tracker.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One item of a targets list.  The item's text, without the spaces around
 * it, is text[start] .. text[start + length - 1]; it is what to show a
 * person when it is malformed. */
typedef struct {
    int x, y;           /* the point, pixels, 0..INT_MAX; set when well
                         * formed */
    size_t start;       /* offset of the item's text in the list */
    size_t length;      /* its length in bytes, >= 1 */
} lt_target_item;

/* Reads the next item of a targets list.  Items are separated by ';';
 * spaces (' ', \t, \n, \f, \r) around an item, around each number and
 * before the ',' are ignored (and \v just before a number, as strtoll()
 * skips it), and items that are empty or only spaces are skipped.  An item
 * is well formed when it is two decimal numbers with an optional sign,
 * "x,y", each between 0 and INT_MAX ("-0" is 0, leading zeros are
 * allowed), and nothing else.
 *
 * *pos is the offset at which to read (0 for the first item, at most
 * strlen(text)); it is moved past the item and its ';'.  Returns 1 for a
 * well-formed item (item->x, y, start, length set), 0 at the end of the list
 * (nothing is set and *pos is left at strlen(text)), or LT_ERROR_PARSE for a
 * malformed item (item->start and length set, x and y not; lt_last_error()
 * says what is wrong); the caller may go on reading after it.  LT_ERROR_NULL
 * or LT_ERROR_RANGE (*pos beyond the end) leave *pos as it was. */
LT_API int lt_targets_next(const char *text, size_t *pos,
                           lt_target_item *item);

/* A vehicle detection, in the frame pixels of a tracker. */
typedef struct {
    uint32_t x, y, w, h; /* bounding box: top-left pixel and size, as a
                            GstVideoRegionOfInterestMeta holds it */
    double cx, cy;       /* centre of gravity, inside the box */
} lt_vehicle;

/* What the rule above says of one vehicle. */
typedef enum {
    LT_VEHICLE_NEW = 0,      /* a new target, at the returned point */
    LT_VEHICLE_PARTLY_IN_VIEW, /* 1: its box is empty or touches an edge */
    LT_VEHICLE_NEAR_EDGE,    /* 2: its template would be too near an edge */
    LT_VEHICLE_TRACKED       /* 3: an active track follows it already */
} lt_vehicle_verdict;

/* Applies the rule above to vehicle v against the tracks of tr.  Returns
 * an lt_vehicle_verdict (>= 0), with the rounded centre in *x, *y (which
 * may be NULL) when it is LT_VEHICLE_NEW; or LT_ERROR_NULL, or
 * LT_ERROR_RANGE for a centre that is not finite or, for a box wholly in
 * view, lies outside the box (x <= cx <= x + w - 1, the same for cy).  It
 * does not add the target: lt_tracker_add(tr, frame, *x, *y) does. */
LT_API int lt_targets_check_vehicle(const lt_tracker *tr, const lt_vehicle *v,
                                    int *x, int *y);

/* Confirms (lt_tracker_confirm()) every active track of tr that follows
 * vehicle v by rule 3's test: its centre within N_t of v's rounded centre
 * of gravity, or inside v's box.  Any box counts, in view or not: a vehicle
 * on its way out still confirms its track.  Returns how many tracks it
 * confirmed, or LT_ERROR_NULL, or LT_ERROR_RANGE for a centre that is not
 * finite.  Call it for each detection of the frame of the tracker's last
 * update; tracks given an expiry (lt_tracker_set_expiry()) end when the
 * detector stops seeing them. */
LT_API int lt_targets_confirm_vehicle(lt_tracker *tr, const lt_vehicle *v);

/* "new", "partly in view", "near an edge", "tracked"; NULL for a bad
 * value. */
LT_API const char *lt_vehicle_verdict_name(int verdict);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_TARGETS_H */
