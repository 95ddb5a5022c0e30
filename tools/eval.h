/* Tracking evaluation: readers for tracks, ground truth and the
 * templatetrack statistics, and the measures tools/evaluate prints (count
 * accuracy, CLEAR-MOT, IDF1 and HOTA, single-target precision and
 * success), as a small library so that tests call them directly.  Plain C
 * and libm: no libtrack, no OpenCV.
 *
 * Coordinates: every box is left, top, width, height in image pixels with
 * pixel (i, j) centred on (i, j) (scenegen's and templatetrack's
 * convention; a box's centre is (left + width / 2, top + height / 2)).
 * Distances are between centres, Euclidean, in pixels.
 *
 * Formats (eval_read), one record a line, fields separated by commas:
 *
 *   EVAL_SCENEGEN  frame,id,left,top,width,height,visible,cx,cy,colour
 *                  (tools/scenegen's truth, scene.h): the centre is cx,cy
 *                  (the body's, unclipped), the box is the clipped one
 *   EVAL_MOT       frame,id,left,top,width,height[,conf,class,visibility]
 *                  (MOTChallenge ground truth; visibility, the 9th field,
 *                  is the visible fraction when present, else 1)
 *   EVAL_TRACKS    frame,id,left,top,width,height[,score,...] (tracker
 *                  output: templatetrack's tracks-location; visible 1)
 *   EVAL_UAV123    x,y,w,h (commas, tabs or spaces), one line per frame,
 *                  for a single target given id 1; line k is frame
 *                  frame_offset + k.  A NaN field or a width or height
 *                  <= 0 means the target is not in view in that frame.
 *                  x,y is taken as the box's top-left edge in the same
 *                  pixel frame as the tracks (UAV123 does not say whether
 *                  its corners are 0- or 1-based; the difference, under a
 *                  pixel, is far below the 20 px precision threshold).
 *
 * Frames count from 1.  Blank lines are skipped (in EVAL_UAV123 only at
 * the end of the file, since there a line is a frame).  A malformed line is
 * an error naming the file and the line.
 */
#ifndef LT_EVAL_H
#define LT_EVAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    EVAL_SCENEGEN = 0,
    EVAL_MOT,
    EVAL_TRACKS,
    EVAL_UAV123,
    EVAL_FORMAT_COUNT
} eval_format;

typedef struct {
    int frame;          /* >= 1 */
    int id;             /* >= 0 */
    double left, top, width, height;
    double cx, cy;      /* centre */
    double visible;     /* 0..1 */
    int line;           /* line of the file it came from (0 if none) */
} eval_box;

/* A sequence of boxes, sorted by frame then id once finished. */
typedef struct {
    eval_box *box;
    size_t n, cap;
    int last_frame;     /* largest frame, 0 if empty */
    /* Boxes of frame f are box[first[f]] .. box[first[f + 1] - 1], for
     * f = 1..last_frame (last_frame + 2 entries). */
    size_t *first;
} eval_seq;

void eval_seq_init(eval_seq *s);
void eval_seq_free(eval_seq *s);
/* Appends a box (frame >= 1).  Returns 0, or -1 if out of memory. */
int eval_seq_add(eval_seq *s, const eval_box *b);
/* Sorts, refuses two boxes with the same frame and id, and builds the
 * frame index.  Returns 0, or -1 with a message in err. */
int eval_seq_finish(eval_seq *s, const char *name, char *err, size_t errlen);
/* The boxes of frame f (none outside 1..last_frame). */
size_t eval_seq_frame(const eval_seq *s, int f, const eval_box **boxes);

/* Appends the records of f (named name in messages) to out; call
 * eval_seq_finish after the last file.  frame_offset is added to
 * EVAL_UAV123's line numbers (to read a sequence split over files) and
 * ignored otherwise.  Returns 0, or -1 with "name:line: what" in err. */
int eval_read(FILE *f, const char *name, eval_format fmt, int frame_offset,
              eval_seq *out, char *err, size_t errlen);
/* "scenegen", "mot", "tracks", "uav123"; EVAL_FORMAT_COUNT if unknown. */
eval_format eval_format_from_name(const char *name);

/* Estimated vehicles in view per frame. */
typedef struct {
    int *in_view;       /* in_view[f] for f = 1..last_frame, -1: no row */
    int last_frame;
} eval_counts;

void eval_counts_free(eval_counts *c);
/* templatetrack's stats CSV: a header starting frame,pts,in_view,total,
 * then one row per frame.  Returns 0, or -1 with a message in err. */
int eval_read_stats(FILE *f, const char *name, eval_counts *out, char *err,
                    size_t errlen);
/* The number of boxes in each frame 1..frames.  Returns 0, or -1 if out of
 * memory. */
int eval_counts_from_seq(const eval_seq *s, int frames, eval_counts *out);

/* Count accuracy (the paper's): the mean over frames 1..frames with
 * actual > 0 of 1 - |estimated - actual| / actual, actual = the truth
 * boxes that count (eval_counted()).  It is not clamped: an estimate above
 * twice the actual count gives a negative term.  Frames with actual = 0
 * have no defined term: they are left out of the mean and counted (and
 * how many of them had an estimate > 0).  A frame with no estimate (no
 * stats row) counts as estimate 0 and is counted in missing. */
typedef struct {
    double accuracy;    /* NaN if no frame has actual > 0 */
    int frames;         /* frames in the mean (actual > 0) */
    int zero_frames;    /* frames with actual = 0, left out */
    int zero_frames_nonzero_estimate;
    int missing;        /* frames with no estimate */
    double mean_actual, mean_estimated; /* over frames 1..frames */
} eval_count_result;

typedef struct {
    /* Centre distance at or below which a truth box and a track box may
     * match, pixels (> 0). */
    double threshold;
    /* Truth boxes with visible < min_visible are ignored: they are not
     * misses, a track matched to one is not a false positive (it takes
     * part in neither count nor IDF1), and they do not count in the count
     * accuracy.  0: no box is ignored for its visibility. */
    double min_visible;
    /* The single-target precision threshold, pixels (UAV123: 20). */
    double precision_px;
    /* The view, pixels: truth boxes whose centre is outside it (cx outside
     * [-0.5, view_width - 0.5) or cy outside [-0.5, view_height - 0.5),
     * pixel i being centred on i) are ignored as those below min_visible
     * are.  scenegen's truth keeps a vehicle while any of it is in view,
     * with the centre of its whole body; tools/hover's keeps a label only
     * while its centre is in view, which is also the rule templatetrack
     * follows a vehicle by.  0 x 0: no view rule, every centre counts. */
    int view_width, view_height;
} eval_params;

void eval_params_init(eval_params *p);  /* 20, 0, 20, 0 x 0 */
/* Whether truth box b counts under p (visible >= min_visible and, with a
 * view, its centre in it); one that does not is ignored. */
bool eval_counted(const eval_box *b, const eval_params *p);

int eval_count_accuracy(const eval_seq *truth, const eval_counts *est,
                        int frames, const eval_params *p,
                        eval_count_result *out);

/* CLEAR-MOT (Bernardin and Stiefelhagen 2008) and the identity measures
 * (Ristani et al. 2016).  Per frame: each counted truth keeps the track it
 * was last matched to if that track is present and within the threshold;
 * the rest are matched by the Hungarian algorithm, maximum number of pairs
 * within the threshold first, then least total distance; a truth matched
 * to a track other than its last one is an identity switch.  MOTA = 1 -
 * (misses + fp + switches) / gt, MOTP = mean centre distance of the
 * matches (pixels, lower is better).  IDF1: tracker ids and truth ids are
 * matched one to one, globally, maximising IDTP, the number of frames in
 * which the pair is within the threshold; IDF1 = 2 IDTP / (gt + hyp). */
typedef struct {
    long gt;            /* counted truth boxes */
    long hyp;           /* track boxes, less those matched to ignored truth */
    long ignored;       /* track boxes matched to ignored truth */
    long matches, misses, fp, switches;
    double mota, motp;  /* NaN when gt = 0 / no match */
    long idtp, idfp, idfn;
    double idf1, idp, idr;
    int gt_ids, hyp_ids;
} eval_mot_result;

int eval_clear_mot(const eval_seq *truth, const eval_seq *tracks, int frames,
                   const eval_params *p, eval_mot_result *out);

/* HOTA (Luiten et al. 2020, "HOTA: A Higher Order Metric for Evaluating
 * Multi-Object Tracking", IJCV), with IoU as the similarity, as
 * TrackEval's MOTChallenge evaluation computes it.
 *
 * For each localisation threshold alpha = k / 20, k = 1..19 (0.05..0.95):
 * per frame, truth boxes and track boxes are matched one to one by the
 * Hungarian algorithm maximising the sum of A(g, t) * IoU(g, t), where
 * A(g, t) is the global alignment of truth id g and track id t over the
 * whole sequence (the sum over frames of IoU / (row sum + column sum -
 * IoU), divided by the frames of g plus the frames of t less that sum); a
 * matched pair is a true positive at alpha if its IoU >= alpha (within
 * 1e-9).  Unmatched truth are FN, unmatched tracks FP.
 *   DetA = TP / (TP + FN + FP)
 *   AssA = sum over TP pairs (g, t) of TPA / (TPA + FNA + FPA), / TP,
 *          where TPA = frames matched as (g, t), TPA + FNA + FPA = frames
 *          of g + frames of t - TPA
 *   HOTA = sqrt(DetA * AssA)
 *   LocA = mean IoU of the TP pairs (1 when TP = 0, as TrackEval)
 * The reported HOTA, DetA, AssA and LocA are the means over the 19
 * thresholds; the per-alpha values are kept too.  Truth boxes that do not
 * count (eval_counted()) are ignored as MOTChallenge's distractors are:
 * first every truth box is matched to the tracks (Hungarian, largest IoU,
 * pairs with IoU >= 0.5), and a track matched to an ignored one is dropped
 * from that frame; then the ignored truth is dropped.  Both empty: NaN. */
#define EVAL_HOTA_ALPHAS 19

typedef struct {
    double hota, deta, assa, loca;      /* means over the alphas */
    double detre, detpr, assre, asspr;  /* means over the alphas */
    double hota_a[EVAL_HOTA_ALPHAS], deta_a[EVAL_HOTA_ALPHAS];
    double assa_a[EVAL_HOTA_ALPHAS], loca_a[EVAL_HOTA_ALPHAS];
    long tp[EVAL_HOTA_ALPHAS], fn[EVAL_HOTA_ALPHAS], fp[EVAL_HOTA_ALPHAS];
    long gt, hyp;       /* counted truth boxes, track boxes kept */
} eval_hota_result;

/* The alpha of index k (0..EVAL_HOTA_ALPHAS - 1): (k + 1) / 20. */
double eval_hota_alpha(int k);
int eval_hota(const eval_seq *truth, const eval_seq *tracks, int frames,
              const eval_params *p, eval_hota_result *out);

/* One designated target against one track, over the frames where the
 * target is in the truth (and counted).  track_id < 0: the track that the
 * CLEAR-MOT matching matched to the target in the most frames (the lowest
 * id on a tie).  A frame where that track is absent has error infinity and
 * IoU 0.  RMS is over the frames where the track is present. */
typedef struct {
    int target_id, track_id; /* track_id -1 if none was ever matched */
    int frames;         /* frames with the target */
    int tracked;        /* of them, frames with the track present */
    double rms;         /* pixels, NaN if tracked = 0 */
    double precision;   /* fraction of frames with error <= precision_px */
    double auc;         /* success AUC, see eval_success_auc */
    double mean_iou;
} eval_target_result;

int eval_target(const eval_seq *truth, const eval_seq *tracks, int frames,
                const eval_params *p, int target_id, int track_id,
                eval_target_result *out);

/* Fraction of the n errors <= px (an infinite error never is). */
double eval_precision(const double *err, int n, double px);
/* Success AUC as the OTB and UAV123 toolkits compute it: the mean over the
 * 21 overlap thresholds 0, 0.05, ..., 1 of the fraction of the n IoUs
 * strictly above the threshold. */
double eval_success_auc(const double *iou, int n);
/* Intersection over union of two boxes, 0 if either is empty. */
double eval_iou(const eval_box *a, const eval_box *b);

/* Minimum-cost assignment (the Hungarian algorithm, O(n^2 m)) for a rows x
 * cols cost matrix, row-major: every row gets a distinct column if rows <=
 * cols, else every column a distinct row; row_to_col[r] is r's column or
 * -1.  *total (may be NULL) gets the sum of the assigned costs.  Returns
 * 0, or -1 on a bad argument or out of memory. */
int eval_hungarian(const double *cost, int rows, int cols, int *row_to_col,
                   double *total);

#ifdef __cplusplus
}
#endif

#endif
