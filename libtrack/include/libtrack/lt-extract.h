/* libtrack: vehicle extraction by colour saturation.
 *
 * The paper's chain: the HSI saturation S = 1 - 3 min(R, G, B) / (R + G + B)
 * of every pixel (0 for black), a low threshold that keeps saturated pixels
 * and drops the grey road, a closing (dilation, then erosion) with a square
 * element, 8-connected components, and a size filter on each component's
 * bounding box.  The centre of gravity of each kept component is a detection.
 *
 * The saturation is compared exactly, in integers: a pixel is kept when
 * (sum - 3 min) * 256 > q * sum, with sum = R + G + B and q =
 * floor(threshold * 256 + 0.5) (0..256), so a threshold of t keeps
 * S > q / 256 (a threshold of exactly q / 256 gives that q: 0.25 keeps
 * S > 0.25, and the default 0.2 keeps S > 51 / 256).
 * Black (sum 0) is never kept, whatever the threshold.  The test is
 * symmetric in R, G and B, and ignored bytes (X, A) play no part.
 * Morphology treats pixels outside the image as absent (they neither grow a
 * dilation nor erode), as cv::dilate / cv::erode do by default.  So a
 * closing reaches the border from a component that comes within the
 * element's radius of it, as cv::morphologyEx does.
 * All memory is allocated by lt_extractor_new(), so lt_extract() never
 * allocates: about 10 bytes a pixel (20 MB at 1920 x 1080), mostly for the
 * labeller's worst case (every other pixel set) and the stage images.
 */
#ifndef LIBTRACK_LT_EXTRACT_H
#define LIBTRACK_LT_EXTRACT_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The default threshold: asphalt and concrete under daylight have an HSI
 * saturation below about 0.1, and JPEG or sensor chroma noise adds a few
 * hundredths, while painted cars (red, blue, yellow, green) sit above 0.3;
 * 0.2 is midway, with margin on both sides.  Grey, white and black cars fall
 * below it: that is the method's known blind spot. */
#define LT_DEFAULT_SATURATION_THRESHOLD 0.2

typedef struct {
    int width, height;            /* frame size */
    double saturation_threshold;  /* [0, 1] */
    int morph_size;               /* side of the square element, odd, >= 1
                                     (1 = no morphology) */
    int morph_count;              /* dilations, then as many erosions, >= 0 */
    /* Size filter on the bounding box, in pixels; 0 = the paper's rule:
     * min W/10 x H/10, max W/3 x H/3, exactly for whole pixels: a 0 min
     * becomes ceil(W / 10) (resp. H), a 0 max floor(W / 3) (resp. H), so
     * 640 x 480 gives 64..213 x 48..160.  A component is kept when
     * min_width <= w <= max_width and min_height <= h <= max_height; after
     * resolution each min must not exceed its max (so the paper's rule
     * needs frames of at least 3 x 3). */
    int min_width, min_height, max_width, max_height;
    int max_detections;           /* most detections returned, >= 1 */
} lt_extract_config;

/* Defaults: threshold 0.2, a 3 x 3 element applied twice (dilate, dilate,
 * erode, erode), the paper's size rule (bounds 0), 256 detections.  A NULL
 * cfg is ignored. */
LT_API void lt_extract_config_init(lt_extract_config *cfg, int width,
                                   int height);

/* The vehicle rule: size bounds for cars and lorries as a drone sees them
 * from common flying heights, where the paper's W/10 .. W/3 drops a car that
 * spans W/25 to W/15 (a hovering drone at traffic height).  Writes each 0
 * bound of cfg (the bounds given in pixels stay): with metres_per_pixel > 0
 * (the ground size of a pixel), min = ceil(LT_VEHICLE_MIN_METRES / m), max =
 * floor(LT_VEHICLE_MAX_METRES / m) on both axes (at least 1, at most 65536;
 * cfg->width and cfg->height are not read); with metres_per_pixel 0 (not
 * known), min = ceil(S / LT_VEHICLE_MIN_DIVISOR) on both axes, S the frame's
 * shorter side, and max the paper's floor(W / 3) x floor(H / 3) (frame size
 * 1..65536 a side needed).  640 x 480 gives 8..213 x 8..160; 1920 x 1080,
 * 17..640 x 17..360; 0.1 m a pixel, 12..200.  Returns 0, or LT_ERROR_NULL,
 * LT_ERROR_RANGE (metres_per_pixel negative or not finite), LT_ERROR_SIZE
 * (the frame size, when needed, outside 1..65536); cfg is then untouched. */
#define LT_VEHICLE_MIN_METRES 1.2   /* below a car's width */
#define LT_VEHICLE_MAX_METRES 20.0  /* above an articulated lorry's length */
#define LT_VEHICLE_MIN_DIVISOR 64
LT_API int lt_extract_vehicle_bounds(lt_extract_config *cfg,
                                     double metres_per_pixel);

/* The frame sizes whose width and height the size bounds of cfg admit:
 * with cfg's bounds (cfg->width and cfg->height are not read), a frame
 * passes the bounds' checks of lt_extractor_new exactly when
 * *min_width <= width <= *max_width and *min_height <= height <=
 * *max_height.  Per axis: both bounds given, any size 1..65536; only the
 * min m, sizes >= 3 m (floor(W / 3) >= m); only the max M, sizes <= 10 M
 * (ceil(W / 10) <= M); neither (the paper's rule), sizes >= 3.  For
 * negotiation: the other checks (threshold, morphology, a frame of more
 * than INT_MAX pixels) are lt_extractor_new's.  Returns 0, or
 * LT_ERROR_NULL, or LT_ERROR_RANGE (a negative bound, or bounds that no
 * size satisfies: min > max given, or 3 m > 65536); the outputs are then
 * untouched. */
LT_API int lt_extract_frame_limits(const lt_extract_config *cfg,
                                   int *min_width, int *max_width,
                                   int *min_height, int *max_height);

/* One connected component. */
typedef struct {
    int x, y, width, height;   /* bounding box, pixels */
    int area;                  /* pixel count */
    double cx, cy;             /* centre of gravity (mean pixel coordinate) */
} lt_blob;

/* Stages that can be read out as images (the paper's figures 9-12). */
typedef enum {
    LT_STAGE_SATURATION = 0, /* round(255 * S), 0 for black */
    LT_STAGE_MASK,           /* 255 where S passes the threshold, else 0 */
    LT_STAGE_CLOSED,         /* the mask after dilation and erosion */
    LT_STAGE_COMPONENTS,     /* 255 on pixels of components kept by the size
                                filter, else 0 */
    LT_STAGE_COUNT
} lt_stage;

typedef struct lt_extractor lt_extractor;

/* Checks cfg (LT_ERROR_SIZE for a frame outside 1..65536 a side or over
 * INT_MAX pixels, or a morph_size that is not odd and >= 1; LT_ERROR_RANGE
 * for a threshold outside [0, 1], a negative count or bound, min > max, or
 * max_detections < 1) and allocates everything the chain needs.  The
 * kernel set (lt_simd_active()) is read here, once.  *out is NULL on
 * failure. */
LT_API int lt_extractor_new(const lt_extract_config *cfg, lt_extractor **out);
LT_API void lt_extractor_free(lt_extractor *ex);

/* The settings in force, with the 0 size bounds resolved to pixels. */
LT_API int lt_extractor_get_config(const lt_extractor *ex,
                                   lt_extract_config *cfg);

/* Runs the chain on frame (an RGB-family view of the configured size,
 * else LT_ERROR_MISMATCH) and writes up to max_out kept detections (and at
 * most max_detections), in raster order of their first pixel, to out (which
 * may be NULL if max_out is 0).  Returns how many were written.  If
 * record_stages is non-zero, the stage images are kept for
 * lt_extractor_stage() (computing the saturation image costs extra time).
 * A call that fails its argument checks changes nothing. */
LT_API int lt_extract(lt_extractor *ex, const lt_image *frame,
                      int record_stages, lt_blob *out, int max_out);

/* Components found by the last lt_extract(), before the size filter. */
LT_API int lt_extractor_component_count(const lt_extractor *ex);

/* Writes a stage of the last lt_extract() as a GRAY8 image into dst
 * (height rows of dst_stride bytes).  LT_ERROR_NOT_FOUND if that call did
 * not record stages. */
LT_API int lt_extractor_stage(const lt_extractor *ex, lt_stage stage,
                              uint8_t *dst, int dst_stride);

/* The building blocks, for tests and for other chains.  Each writes an
 * 8-bit single-channel image of src's width x height to dst; src and dst
 * must not overlap (LT_ERROR_RANGE if they do). */

/* dst = round(255 * S) per pixel of an RGB-family image, halves rounded
 * up, computed exactly in integers:
 * (510 (sum - 3 min) + sum) / (2 sum), 0 for black. */
LT_API int lt_saturation(const lt_image *src, uint8_t *dst, int dst_stride);

/* dst = 255 where the pixel passes the saturation threshold (the exact
 * integer test above), else 0. */
LT_API int lt_saturation_mask(const lt_image *src, double threshold,
                              uint8_t *dst, int dst_stride);

/* Dilation / erosion of a 0/255 (or any 8-bit) GRAY8 image by a size x size
 * square (size odd, >= 1; any size larger than the image acts as the whole
 * image), pixels outside ignored: exactly cv::dilate / cv::erode with a
 * MORPH_RECT element and the default border.  These allocate scratch
 * memory (about 3 bytes a pixel at most; LT_ERROR_NO_MEMORY if that
 * fails); lt_extract() has its own. */
LT_API int lt_dilate(const lt_image *src, int size, uint8_t *dst,
                     int dst_stride);
LT_API int lt_erode(const lt_image *src, int size, uint8_t *dst,
                    int dst_stride);

/* 8-connected components of the non-zero pixels of src (GRAY8).  labels
 * (width * height int32, may be NULL) receives 0 for background and 1..N in
 * raster order of each component's first pixel; blobs (up to max_blobs)
 * their statistics in the same order.  Returns N (which may exceed
 * max_blobs: only the first max_blobs are written).  Needs scratch memory:
 * this one allocates; lt_extract() does not. */
LT_API int lt_label(const lt_image *src, int32_t *labels, lt_blob *blobs,
                    int max_blobs);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_EXTRACT_H */
