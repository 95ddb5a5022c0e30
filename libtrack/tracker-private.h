/* libtrack: the tracker's state, shared by tracker.c (templates, the SAD
 * update, the target list) and associate.c (tracking by detection).  Not
 * installed. */
#ifndef LIBTRACK_TRACKER_PRIVATE_H
#define LIBTRACK_TRACKER_PRIVATE_H

#include <stdatomic.h>
#include <stdint.h>

#include "lt-private.h"

/* A target detections follow takes its velocity from its last
 * LT_VELOCITY_DETECTIONS detections within LT_VELOCITY_FRAMES frames (see
 * lt_tracker_velocity()). */
#define LT_VELOCITY_DETECTIONS 8
#define LT_VELOCITY_FRAMES 8

/* The weight of each new frame in a target's motion relative to the scene
 * (lt_slot.rvx, rvy): an exponential average over about 8 frames. */
#define LT_RELATIVE_RATE 0.125

typedef struct {
    bool active;
    int expiry;         /* lt_tracker_set_expiry(); 0 = never */
    uint64_t recent;    /* E of LT_SEARCH_PREDICTIVE, set by the first
                         * update */
    lt_track track;     /* as reported; box clipped */
    lt_template tmpl;   /* acc and pixels point into the tracker's pools */
    int tw, th;         /* the template's size: N_t x N_t, or from the
                         * vehicle's box (lt_sad_template_size(), at most
                         * max_side) once cut from a detection */
    int ox, oy;         /* track centre minus template centre */
    double fvx, fvy;    /* smoothed velocity, pixels a frame */
    lt_box box;         /* the vehicle's box, not clipped */
    double det_conf;    /* d of lt_track.confidence */
    int age;            /* frames with detections since it started (not
                         * counting those that matched it while it was
                         * partial, below) */
    /* Its last detections' centres and frames (lt_tracker.frame after
     * the update of their frame), a ring; hn of them, the newest at hh. */
    double hx[LT_VELOCITY_DETECTIONS], hy[LT_VELOCITY_DETECTIONS];
    int64_t hf[LT_VELOCITY_DETECTIONS];
    /* The same detections' extents' centres (the box extended to the
     * vehicle's known size where the edge cuts it, step 4 of
     * lt_tracker_associate(); else hx, hy): they move as the whole
     * vehicle does when the edge cuts it, where hx, hy move half as
     * fast. */
    double ex[LT_VELOCITY_DETECTIONS], ey[LT_VELOCITY_DETECTIONS];
    /* Its motion relative to the scene's (lt_tracker_scene_motion()),
     * pixels a frame: an exponential average (LT_RELATIVE_RATE) over the
     * frames it measured the scene on while wholly in view; rn counts
     * those frames, up to LT_VELOCITY_DETECTIONS. */
    double rvx, rvy;
    int rn;
    int hn, hh;
    /* Remembered (lt_tracker_config.memory): it left the view on the
     * update of departed_at (lt_tracker.frame then); in no order. */
    bool departed;
    int64_t departed_at;
    double mx, my;      /* the scene's motion since it left (lt_tracker.
                         * gvx, gvy summed over the updates since) */
    bool revived;       /* brought back and not detected since */
    bool whole;         /* some detection of it could confirm it (see
                         * lt_tracker_box_confirms()) */
    int streak;         /* frames with detections in a row that detected
                         * it up to its last detection */
    /* The vehicle's width and height as its detections wholly in view
     * across that axis gave them (see lt_tracker_extend()); sized_w,
     * sized_h: known. */
    double full_w, full_h;
    bool sized_w, sized_h;
} lt_slot;

struct lt_tracker {
    lt_tracker_config cfg;   /* sizes resolved */
    int32_t a_q16;
    int max_side;            /* a template's largest side */
    lt_slot *slots;
    int *order;              /* active slot indices, oldest first */
    int count;
    atomic_int next_id;
    int64_t frame;
    uint16_t *acc_pool;
    uint8_t *pix_pool;
    uint8_t *grey;           /* width x height: luma of RGB frames, converted
                              * only where the searches and templates read */
    int64_t associated;      /* lt_tracker_associate() calls */
    /* The scene's motion, pixels a frame: its step on the frame of the
     * last lt_tracker_associate() (lt_tracker_scene_motion()). */
    double gvx, gvy;
    lt_end_callback end_cb;
    void *end_data;
    /* Association's scratch, allocated with the tracker. */
    lt_assigner *assigner;
    double *cost;            /* capacity x capacity */
    int *match;              /* capacity: a pass's row -> column */
    int *row_k;              /* capacity: a pass's row -> order index */
    int *target_det;         /* capacity: order index -> kept detection */
    int *det_index;          /* capacity: kept detections, most confident
                              * first */
    lt_tracker_detection *dets;      /* capacity: their clipped copies */
    bool *det_used;          /* capacity: kept detection assigned */
    double *sides;           /* capacity: the values a median is taken
                              * of (lt_tracker_scene_motion(),
                              * lt_tracker_usual_long_side()) */
    uint32_t *map;           /* SADs of an edge search's patches wholly
                              * in the frame: min(window, frame) on each
                              * axis */
};

/* Checks a frame given to a tracker function. */
int lt_tracker_check_frame(const char *fn, const lt_tracker *tr,
                           const lt_image *frame);

/* The luma of frame inside a rectangle (see tracker.c). */
const lt_image *lt_tracker_luma(lt_tracker *tr, const lt_image *frame,
                                lt_image *view, int64_t x0, int64_t y0,
                                int64_t x1, int64_t y1);

/* Starts a target centred on (x, y), inside the frame, with the given id
 * (> 0) and box (NULL: the template's square).  Returns the id. */
int lt_tracker_start(lt_tracker *tr, const lt_image *frame, int x, int y,
                     int id, const lt_box *box, bool designated);

/* Cuts slot s's template around centre (x, y) (moved inwards at an edge)
 * and sets the offsets; box, if not NULL, sizes it (else N_t square). */
void lt_tracker_cut(lt_tracker *tr, const lt_image *frame, lt_slot *s, int x,
                    int y, const lt_box *box);

/* Takes the target at position k of the order, brought back from memory
 * (lt_tracker_revive()), back into memory, without telling the callback:
 * its memory runs on from when it first left, its extent (as last
 * reported) moving with the scene from now. */
void lt_tracker_forget_again(lt_tracker *tr, int k);

/* Ends the target at position k of the order, telling the callback. */
void lt_tracker_end_at(lt_tracker *tr, int k, lt_end_reason reason);

/* Whether a target's velocity takes its centre out of the frame by the
 * next frame. */
bool lt_tracker_heading_out(const lt_tracker *tr, const lt_slot *sl);

/* Whether box b reaches within a pixel of the frame's edge (is cut by it,
 * as far as a detector's box tells). */
bool lt_tracker_box_at_edge(const lt_tracker *tr, const lt_box *b);

/* Whether slot s's box is at the frame's edge (as lt_tracker_box_at_edge())
 * and its velocity points out of the frame through that edge. */
bool lt_tracker_leaving_edge(const lt_tracker *tr, const lt_slot *s);

/* Whether slot s's box is cut by the frame's edge with its centre judged
 * out of view: on an axis where its size is known, its extent's centre is
 * out; on one where it is not, so little of it is in view that a vehicle of
 * the scene's usual sides (the mean of at least two other confirmed
 * targets' whose size is known) would have its centre out. */
bool lt_tracker_centre_out(const lt_tracker *tr, const lt_slot *s);
/* The same judgement of box b (not clipped) as slot s's box. */
bool lt_tracker_box_centre_out(const lt_tracker *tr, const lt_slot *s,
                               const lt_box *b);

/* Measures the scene's motion (gvx, gvy): over the confirmed, not
 * designated targets a detection matched on this frame after an earlier
 * one, when there are three or more (else 0), on each axis the median of
 * their extents' steps since their detection before, per frame: what moves
 * the remembered targets' boxes on each update (a step, not a smoothed
 * velocity, which would lag when the camera turns).  Seen from a drifting
 * camera, the vehicles parked or queued move with the view.  Then, when
 * measured, adds each such target's step less the scene's to its relative
 * motion (rvx, rvy), if its box is wholly in view (at the edge its
 * detections show a part of it that moves otherwise). */
void lt_tracker_scene_motion(lt_tracker *tr);

/* The scene's usual vehicle's longer side for step 5's size rule: the
 * lower median ((n + 1) / 2-th smallest) of the longer sides of the n
 * confirmed targets whose width and height are both known (full_w,
 * full_h); while fewer than two are known, of the longer sides of all the
 * confirmed targets' extents (a lower bound where the edge cuts one); 0
 * when fewer than two are confirmed. */
double lt_tracker_usual_long_side(lt_tracker *tr);

/* Whether detection box b (clipped to the frame) can confirm a target:
 * wholly in view, or cut by the frame's edge (within a pixel of it) but no
 * larger than the largest vehicle template (max_side) on either side.  A
 * larger box at the edge is ground the view cuts (a lawn, a roof), whose
 * extent, and whether it is a vehicle at all, is not known. */
bool lt_tracker_box_confirms(const lt_tracker *tr, const lt_box *b);

/* Records the centre (x, y) of a detection of slot s on the current frame
 * and sets its velocity from its detections (see tracker.c). */
void lt_tracker_velocity(const lt_tracker *tr, lt_slot *s, double x,
                         double y);

/* The vehicle's box from detection box d (clipped to the frame): d, except
 * on an axis where the frame's edge cuts d on one side and slot s knows the
 * vehicle's size across it larger than d's: then that size, its inner side
 * where d's is. */
void lt_tracker_extend(const lt_tracker *tr, const lt_slot *s,
                       const lt_box *d, lt_box *out);

/* Learns slot s's size from box b (its box after detection box d): on each
 * axis on which the frame's edge does not cut d. */
void lt_tracker_learn_size(const lt_tracker *tr, lt_slot *s,
                           const lt_box *d, const lt_box *b);


/* Brings back the remembered target detection d (clipped) is of, by the
 * rule of lt_tracker_associate()'s step 5, pulled to d; returns its slot,
 * or NULL if there is none. */
lt_slot *lt_tracker_revive(lt_tracker *tr, const lt_image *frame,
                           const lt_tracker_detection *d);

/* Recomputes the reported box and confidence of a slot. */
void lt_tracker_refresh(const lt_tracker *tr, lt_slot *s);

#endif /* LIBTRACK_TRACKER_PRIVATE_H */
