/* libtrack: boxes and the one-to-one assignment of detections to tracks.
 *
 * A box is a rectangle in frame pixels, doubles so that a smoothed box
 * keeps its fractions: left x, top y, width w, height h; the pixels it
 * covers are x <= u < x + w, y <= v < y + h.
 *
 * lt_assigner solves the gated assignment problem exactly, with the
 * Hungarian method (Kuhn and Munkres; shortest augmenting paths with
 * potentials, O(n^3) in n = max(rows, cols)): given a rows x cols cost
 * matrix and a gate g, it finds the set of pairs (i, j), each row and each
 * column in at most one pair, every pair costing strictly less than g, that
 * minimises the sum over its pairs of (cost(i, j) - g).  That is, a pair is
 * worth what it saves against leaving both unmatched, so a cheap pair is
 * never given up for two dearer ones and a pair at or above the gate is
 * never made.  A NaN cost is above any gate.  Among optimal solutions which
 * one is returned is unspecified, but it is the same for the same input.
 * All memory is allocated by lt_assigner_new(); solving allocates nothing.
 */
#ifndef LIBTRACK_LT_ASSIGN_H
#define LIBTRACK_LT_ASSIGN_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double x, y, w, h;  /* left, top, width, height, pixels */
} lt_box;

/* Intersection over union of two boxes, 0..1; 0 if either is empty (w or
 * h <= 0) or not finite, or they do not overlap. */
LT_API double lt_box_iou(const lt_box *a, const lt_box *b);

/* The part of box b inside a width x height frame, in *out (which may be
 * b).  Returns 1 if it is not empty, 0 if nothing of b is in the frame (or
 * b is not finite: *out is then all zero), LT_ERROR_NULL. */
LT_API int lt_box_clip(const lt_box *b, int width, int height, lt_box *out);

typedef struct lt_assigner lt_assigner;

/* An assigner for matrices of up to max_n rows and max_n columns
 * (1..4096). */
LT_API int lt_assigner_new(int max_n, lt_assigner **out);
LT_API void lt_assigner_free(lt_assigner *a);

/* Solves the gated assignment above for cost, rows x cols (0..max_n each),
 * row i's costs at cost[i * cols + j].  row_match[i] is set to the column
 * of row i's pair, or -1.  Returns the number of pairs, or LT_ERROR_NULL,
 * LT_ERROR_SIZE (rows or cols out of range), LT_ERROR_RANGE (the gate is
 * not finite). */
LT_API int lt_assigner_solve(lt_assigner *a, const double *cost, int rows,
                             int cols, double gate, int *row_match);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_ASSIGN_H */
