/* libtrack: the plain-C half of a learned vehicle detector.
 *
 * A convolutional detector runs elsewhere (vehicledetect runs it through
 * OpenCV's DNN module); what it hands back is a float tensor.  This header
 * turns that tensor into boxes in frame pixels and tidies them up:
 *
 *  - decoding of the output layouts of the common single-stage detectors'
 *    ONNX exports (YOLOv5 style and YOLOv8 style, below), with a choice of
 *    which class ids count as vehicles;
 *  - the mapping from the net's input (a letterboxed, scaled tile of the
 *    frame) back to the frame;
 *  - a tiling of large frames, so that vehicles of 10-20 pixels are seen at
 *    (close to) their own scale, and the merging of detections of
 *    overlapping tiles;
 *  - greedy non-maximum suppression.
 *
 * Regions of interest (polygons in image coordinates) are in lt-roi.h.
 * Nothing here allocates, except where a function says so.
 */
#ifndef LIBTRACK_LT_DETECT_H
#define LIBTRACK_LT_DETECT_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One detection.  Box in pixels (top-left corner and size) of the frame, or
 * of the net's input before lt_detect_map(). */
typedef struct {
    float x, y, width, height;
    float confidence;   /* [0, 1] */
    int class_id;       /* the model's class index */
} lt_detection;

/* Output layouts.
 *  LT_LAYOUT_YOLOV5: dims [1, N, 5 + C] (or [N, 5 + C]): per row cx, cy, w,
 *    h (input pixels), objectness, then C class scores; the confidence of a
 *    class is objectness * score.
 *  LT_LAYOUT_YOLOV8: dims [1, 4 + C, N] (or [4 + C, N]): per column cx, cy,
 *    w, h (input pixels), then C class scores; no objectness.
 * Scores are taken as they are (the exports apply the sigmoid in-graph).
 * LT_LAYOUT_AUTO tells them apart by shape (lt_detect_guess_layout()). */
typedef enum {
    LT_LAYOUT_AUTO = 0,
    LT_LAYOUT_YOLOV5,
    LT_LAYOUT_YOLOV8
} lt_layout;

LT_API const char *lt_layout_name(lt_layout layout);

/* Decoding settings.  Fill with lt_decode_config_init(), then change.
 * Class ids in classes[] must exist in the model (below its C). */
#define LT_DETECT_MAX_CLASSES 64
typedef struct {
    lt_layout layout;        /* LT_LAYOUT_AUTO by default */
    float confidence;        /* keep detections with confidence >= this,
                                in [0, 1] */
    int n_classes;           /* how many ids in classes[]; 0 = every class */
    int classes[LT_DETECT_MAX_CLASSES]; /* class ids that are vehicles */
} lt_decode_config;

/* Defaults: LT_LAYOUT_AUTO, confidence 0.25, every class. */
LT_API void lt_decode_config_init(lt_decode_config *cfg);

/* Parses "0,2,3" (class ids, >= 0, comma separated, blanks allowed) into
 * cfg's classes.  An empty or blank string means every class.
 * LT_ERROR_PARSE for a malformed list (cfg unchanged; lt_last_error()
 * names the entry), LT_ERROR_RANGE for more than LT_DETECT_MAX_CLASSES
 * ids. */
LT_API int lt_decode_parse_classes(lt_decode_config *cfg, const char *text);

/* Which layout a tensor of these dims has, and its class count C.  The
 * leading batch dimension of 1 is optional.  Returns LT_OK, or
 * LT_ERROR_FORMAT when the shape is neither (lt_last_error() then names the
 * shape found, as "[1, 84, 8400]").  Both layouts need C >= 1 and
 * N >= 1.  Most shapes fit both; the one with fewer values per candidate
 * than candidates is meant, as in every real export: YOLOv8 when the
 * second-to-last dimension is smaller than the last, else YOLOv5.
 * layout and n_classes may be NULL. */
LT_API int lt_detect_guess_layout(const int *dims, int ndims,
                                  lt_layout *layout, int *n_classes);

/* Decodes one output tensor (row-major float32, dims[ndims]) into up to
 * max_out detections in input pixels.  A row keeps its best class among
 * cfg's classes (at equal confidence the lower id), when that class's
 * confidence passes the threshold.  Rows with a non-finite box,
 * objectness or confidence of a class considered, a box of size <= 0, a
 * box over 1e6 pixels a side or a centre beyond 1e6 pixels of the origin
 * are dropped.  When more rows pass than max_out, the most confident are
 * kept (at equal confidence the earlier rows).  Detections are written in
 * row order; out may be NULL when max_out is 0 (the shape and cfg are
 * still checked).  Returns how many were written, or a negative lt_error
 * (LT_ERROR_FORMAT for a shape that does not fit the layout,
 * LT_ERROR_RANGE for a confidence outside [0, 1] or a class id in cfg
 * that the model does not have). */
LT_API int lt_detect_decode(const float *data, const int *dims, int ndims,
                            const lt_decode_config *cfg, lt_detection *out,
                            int max_out);

/* Intersection over union of two boxes, 0 when either is empty, has a
 * non-finite field or is NULL. */
LT_API float lt_detection_iou(const lt_detection *a, const lt_detection *b);

/* Greedy non-maximum suppression, class-agnostic (vehicles are one kind):
 * sorts dets by confidence (ties: lower index first, so the result does not
 * depend on the sort), keeps a box unless it overlaps a kept one with IoU >
 * iou_threshold, or lies mostly (intersection over the smaller box's area >
 * ios_threshold) inside one; ios_threshold >= 1 turns that test off.
 * Boxes with a non-finite field or a size <= 0 are dropped.  Compacts the
 * kept ones to the front in confidence order; returns how many, or a
 * negative lt_error (thresholds must be >= 0).  Sorting is an insertion,
 * quadratic in the worst case: meant for the few hundred boxes of a
 * frame. */
LT_API int lt_detect_nms(lt_detection *dets, int n, float iou_threshold,
                         float ios_threshold);

/* A rectangle of the frame, pixels. */
typedef struct {
    int x, y, width, height;
} lt_rect;

/* How a tile of the frame was put into the net's input: scaled by `scale`
 * (net pixels per frame pixel, same on both axes) to scaled_width x
 * scaled_height (the tile's sides times scale, rounded; the caller resizes
 * the tile to exactly that) and placed at (pad_x, pad_y), the rest
 * padded. */
typedef struct {
    lt_rect tile;            /* the part of the frame */
    double scale;
    int pad_x, pad_y;        /* offset of the scaled tile in the input */
    int scaled_width, scaled_height;
    int net_width, net_height;
} lt_letterbox;

/* Fits tile (within a frame; at least 1 x 1) into a net_width x net_height
 * input, keeping its aspect ratio, centred (pads rounded down); a tile
 * smaller than the input is not enlarged when allow_upscale is 0 (then
 * scale is 1 and the tile is padded).  tile->x and tile->y must be >= 0. */
LT_API int lt_letterbox_fit(const lt_rect *tile, int net_width,
                            int net_height, int allow_upscale,
                            lt_letterbox *out);

/* Maps n detections from input pixels to frame pixels in place, clips each
 * to the tile and drops (compacting, order kept) those that end up empty
 * or have a non-finite field.  An edge at input x goes to
 * tile.x + (x - pad_x) * tile.width / scaled_width (the factor the resize
 * applied; and so for y).  Returns how many are left. */
LT_API int lt_detect_map(lt_detection *dets, int n, const lt_letterbox *lb);

/* Covers a frame_width x frame_height frame with tiles of at most
 * tile_width x tile_height that overlap by at least `overlap` pixels (so a
 * vehicle up to that long is whole in some tile), as few as that allows,
 * evenly spaced, the last flush with the frame's edge.  A frame that fits
 * one tile gives one tile, the whole frame (and so along each axis: a
 * side that fits is one tile of the frame's length).  overlap must be
 * below both tile sides.  Tiles form a grid, the fewest along each axis:
 * 1 + ceil((frame - tile) / (tile - overlap)).  Writes up to max_out
 * tiles in raster order (out may be NULL when max_out is 0) and returns
 * how many the frame needs (which may exceed max_out), or a negative
 * lt_error (LT_ERROR_SIZE beyond INT_MAX tiles). */
LT_API int lt_detect_tiles(int frame_width, int frame_height, int tile_width,
                           int tile_height, int overlap, lt_rect *out,
                           int max_out);

#ifdef __cplusplus
}
#endif

#endif
