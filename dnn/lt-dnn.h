/* libtrack-dnn: a convolutional detector's forward pass through OpenCV's
 * DNN module, behind a C API.
 *
 * This is the one part of the detector that needs C++ and OpenCV; it is a
 * library of its own (libtrack-dnn), built only where OpenCV's dnn module is
 * found, so that libtrack itself keeps needing only a C compiler.  The rest
 * of the chain, the letterbox geometry, the decoding of the output tensor,
 * the tiling and the non-maximum suppression, is plain C in libtrack
 * (lt-detect.h).
 *
 * A model is an ONNX file whose first graph input is a float tensor
 * 1 x 3 x H x W, RGB in [0, 1] (the convention of the common YOLO exports).
 * lt_dnn_run() scales a tile of the frame into that input as an
 * lt_letterbox says (bilinear), pads the rest (black by default,
 * lt_dnn_set_pad()), runs the net and hands back its first output.
 *
 * Errors are negative lt_error codes; lt_dnn_last_error() gives the message
 * of the calling thread's last failure (it names the file and what was
 * wrong with it).  A handle is used by one thread at a time.
 */
#ifndef LIBTRACK_LT_DNN_H
#define LIBTRACK_LT_DNN_H

#include <libtrack/lt-common.h>
#include <libtrack/lt-detect.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lt_dnn lt_dnn;

/* Reads and loads the ONNX model at path.  LT_ERROR_IO when the file is
 * missing or unreadable, LT_ERROR_FORMAT when it is not an ONNX model (not
 * a protocol buffer with a graph, truncated) or OpenCV cannot import it;
 * lt_dnn_last_error() then names the file and the reason. */
int lt_dnn_new(const char *path, lt_dnn **out);
void lt_dnn_free(lt_dnn *dnn);

/* The net's input size, as the model's first graph input declares it
 * (0 for a dimension that is not fixed), or as lt_dnn_set_input_size()
 * set it. */
int lt_dnn_input_size(const lt_dnn *dnn, int *width, int *height);

/* Feeds the net width x height inputs from now on (both >= 1): for models
 * whose input size is not fixed, or to run a fixed one at another size
 * (which OpenCV may refuse at the next run). */
int lt_dnn_set_input_size(lt_dnn *dnn, int width, int height);

/* The grey level 0..255 of the padding around a letterboxed tile (0, the
 * default, for the project's model; YOLO exports were trained with 114). */
int lt_dnn_set_pad(lt_dnn *dnn, int value);

/* Runs the net on lb->tile of frame (an RGB-family or GRAY8 view), scaled
 * to lb->scaled_width x lb->scaled_height at (lb->pad_x, lb->pad_y) of a
 * lb->net_width x lb->net_height input, which must be the net's input size.
 * frame NULL runs it on padding alone (to learn the output's shape).  On
 * success *data, *dims and *ndims describe the first output (row-major
 * float32), owned by dnn and valid until its next run or its free. */
int lt_dnn_run(lt_dnn *dnn, const lt_image *frame, const lt_letterbox *lb,
               const float **data, const int **dims, int *ndims);

/* The whole detector on a frame, as vehicledetect runs it. */
typedef struct {
    /* Net pixels per frame pixel (> 0): the frame is cut into tiles of
     * the net's input size divided by scale, each scaled by scale (a
     * tile smaller than that, a frame that fits one, is padded rather
     * than enlarged beyond scale).  <= 0: the whole frame in one input,
     * shrunk to fit it, never enlarged. */
    double scale;
    int tile_overlap;     /* least overlap of neighbouring tiles, pixels */
    float nms_iou;        /* lt_detect_nms's IoU threshold */
    /* Across tiles, a box lying more than this inside a more confident one
     * is the same vehicle cut by a tile's edge (lt_detect_nms's IoS
     * threshold; one tile uses none). */
    float tile_ios;
    int max_detections;   /* per tile (>= 1) */
    int max_tiles;        /* the first ones are used when more are needed */
} lt_dnn_detect_config;

/* Defaults: scale 1, overlap 48, IoU 0.45, IoS 0.8, 256 detections, 4096
 * tiles. */
void lt_dnn_detect_config_init(lt_dnn_detect_config *cfg);

/* Tiles frame (lt_detect_tiles), letterboxes and runs the net on each
 * (lt_letterbox_fit, lt_dnn_run), decodes with decode (lt_detect_decode),
 * maps the boxes to the frame (lt_detect_map) and merges them
 * (lt_detect_nms).  *out points to the detections in frame pixels, most
 * confident first, owned by dnn (valid until its next run or its free);
 * *n_tiles (may be NULL) receives how many times the net ran.  Returns how
 * many there are, or a negative lt_error (lt_dnn_last_error() says why). */
int lt_dnn_detect(lt_dnn *dnn, const lt_image *frame,
                  const lt_decode_config *decode,
                  const lt_dnn_detect_config *cfg, const lt_detection **out,
                  int *n_tiles);

/* How a model is meant to be fed, from the JSON file beside it (its
 * "model card": MODEL.json for MODEL.onnx), each field the first number
 * found after its key ("confidence", "low_confidence", "nms_iou",
 * "nms_ios", "tile_overlap", "scale", "pad_value"), anywhere in the file; a
 * key that is absent, or whose value is not a number in range, keeps the
 * fallback. */
typedef struct {
    double confidence;   /* 0.25 */
    /* -1: none.  Detections from this up to confidence are the detector's
     * unsure ones, for a tracker's second pass (vehicledetect's
     * low-confidence). */
    double low_confidence;
    double nms_iou;      /* 0.45 */
    double nms_ios;      /* 0.8: across tiles */
    int tile_overlap;    /* 48 */
    double scale;        /* 0: by frame size, lt_dnn_card_scale() */
    int pad_value;       /* 0 */
    int found;           /* 1 when the JSON file was read */
} lt_dnn_card;

/* Fills card from model_path's JSON, or with the fallbacks. */
void lt_dnn_card_read(const char *model_path, lt_dnn_card *card);

/* The scale for a width x height frame: card->scale when > 0, else the
 * project's model's rule, 1/2 for frames of 1.5 megapixels or more
 * (1920x1080 video, 4000x2250 photographs), 1 below. */
double lt_dnn_card_scale(const lt_dnn_card *card, int width, int height);

/* OpenCV's worker threads for every net of the process (cv::setNumThreads:
 * 0 runs on the calling thread only, < 0 OpenCV's default). */
void lt_dnn_set_threads(int n);

/* The calling thread's last error message, "" if none. */
const char *lt_dnn_last_error(void);

#ifdef __cplusplus
}
#endif

#endif
