/* libtrack: exhaustive SAD template search.
 *
 * The search compares an 8-bit template (n x n, or tw x th) against every
 * patch of its size in a grey frame whose centre lies within a window
 * around the target's last position, and returns the offset with the
 * smallest sum of absolute differences (SAD).  Positions are template
 * centres: the patch of centre (x, y) has its top-left pixel at
 * (x - tw / 2, y - th / 2) (n / 2 for both in the square case).  The square
 * search is exactly the rectangular one with tw = th = n and
 * search_w = search_h = search.
 */
#ifndef LIBTRACK_LT_SAD_H
#define LIBTRACK_LT_SAD_H

#include <libtrack/lt-common.h>
/* lt_simd and its functions were declared here first. */
#include <libtrack/lt-simd.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The rules for the defaults, from the frame width:
 * search size N_search = W / 10 (the paper: motion up to W / 20 a frame), at
 * least 2;  template size N_t = 16 * max(1, round(W / 640)): 16 at 640, 32
 * at 1280, 48 at 1920.  A vehicle seen from a hovering drone at
 * traffic-monitoring height spans about W / 25 to W / 15 pixels, so N_t
 * stays inside it and the template holds the vehicle rather than the road
 * around it, while 16-pixel multiples fill whole SIMD registers.  Both
 * return LT_ERROR_SIZE for a width or height below 1; the template size is
 * also capped by the frame's smaller side and by 255 (the largest
 * template).  The tracker, templatetrack, tools/scenegen and
 * bench/bench-pipeline all take the template size from here. */
LT_API int lt_default_search_size(int width, int height);
LT_API int lt_default_template_size(int width, int height);

/* Result of a search. */
typedef struct {
    int x, y;          /* centre of the best patch, in frame pixels */
    int dx, dy;        /* its offset from the centre searched around */
    uint32_t sad;      /* its SAD */
    int candidates;    /* patches compared (after clipping to the frame) */
} lt_match;

/* Template sides: 1 .. LT_SAD_MAX_SIDE pixels each, so that a SAD fits in
 * 32 bits.  Every side in that range is valid for every kernel set.  The
 * kernels are fastest with a width that is a multiple of 4 (the AVX2 and
 * AVX-512 kernels compare 4-byte quads; other widths add a per-column
 * pass) and gain nothing from larger templates than a vehicle needs:
 * lt_sad_template_size() gives templates in LT_SAD_TEMPLATE_MIN ..
 * LT_SAD_TEMPLATE_MAX a side, widths a multiple of 4. */
#define LT_SAD_MAX_SIDE 255
#define LT_SAD_TEMPLATE_MIN 4
#define LT_SAD_TEMPLATE_MAX 128

/* The template size for a vehicle box of box_w x box_h pixels in a frame of
 * frame_w x frame_h: the width rounded to the nearest multiple of 4 (halves
 * up), the height as it is, each side then clamped to LT_SAD_TEMPLATE_MIN ..
 * LT_SAD_TEMPLATE_MAX and to the frame (a width capped by the frame is
 * rounded down to a multiple of 4; a frame narrower or lower than
 * LT_SAD_TEMPLATE_MIN gives its own side).  Writes *tw and *th.  Returns 0,
 * or LT_ERROR_NULL, or LT_ERROR_SIZE for a box or frame side below 1. */
LT_API int lt_sad_template_size(int box_w, int box_h, int frame_w,
                                int frame_h, int *tw, int *th);

/* Searches frame (GRAY8) for the n x n template tmpl (rows tmpl_stride bytes
 * apart) around centre (cx, cy).  Offsets run from -(search / 2) to
 * +(search / 2) on each axis, that is (2 * (search / 2) + 1)^2 candidates,
 * clipped to the patches that lie wholly inside the frame: nothing outside
 * the frame is ever read.  (cx, cy) itself may lie anywhere, as long as one
 * candidate remains.  The smallest SAD wins; among equal SADs the offset
 * closest to the centre (smallest dx*dx + dy*dy), then the smaller dy, then
 * the smaller dx.  Every kernel set gives the same result.
 * Returns 0, or LT_ERROR_NULL / SIZE / STRIDE / FORMAT / RANGE (no candidate
 * inside the frame). */
LT_API int lt_sad_search(const lt_image *frame, const uint8_t *tmpl,
                         int tmpl_stride, int n, int cx, int cy, int search,
                         lt_match *out);

/* The SAD of the template against the patches whose top-left corners are
 * (x0 + i, y0 + j) for 0 <= i < cols, 0 <= j < rows, written to
 * map[j * map_stride + i] (map_stride in elements, >= cols).  Every patch must
 * lie inside the frame (else LT_ERROR_RANGE).  n is at most 255, so a SAD
 * fits in 32 bits. */
LT_API int lt_sad_map(const lt_image *frame, const uint8_t *tmpl,
                      int tmpl_stride, int n, int x0, int y0, int cols,
                      int rows, uint32_t *map, int map_stride);

/* lt_sad_search() for a tw x th template (each side 1..LT_SAD_MAX_SIDE,
 * rows tmpl_stride bytes apart) over a search_w x search_h window: offsets
 * dx from -(search_w / 2) to +(search_w / 2), dy from -(search_h / 2) to
 * +(search_h / 2), each a patch with top-left (cx - tw / 2 + dx,
 * cy - th / 2 + dy), clipped to the patches that lie wholly inside the
 * frame exactly as lt_sad_search() does, with the same tie rule.  search_w
 * and search_h are 0..131072.  Returns 0, or LT_ERROR_NULL / SIZE / STRIDE /
 * FORMAT / RANGE (no candidate inside the frame). */
LT_API int lt_sad_search_rect(const lt_image *frame, const uint8_t *tmpl,
                              int tmpl_stride, int tw, int th, int cx, int cy,
                              int search_w, int search_h, lt_match *out);

/* lt_sad_map() for a tw x th template: the SADs of the patches with
 * top-left corners (x0 + i, y0 + j), 0 <= i < cols, 0 <= j < rows, into
 * map[j * map_stride + i]. */
LT_API int lt_sad_map_rect(const lt_image *frame, const uint8_t *tmpl,
                           int tmpl_stride, int tw, int th, int x0, int y0,
                           int cols, int rows, uint32_t *map,
                           int map_stride);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_SAD_H */
