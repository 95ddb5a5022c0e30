/* libtrack: the luma kernels, one per kernel set, and their contract.
 *
 * A kernel writes dst[y * dst_stride + x] = (77 R + 150 G + 29 B + 128) >>
 * 8 for the width pixels of each of the height rows of an RGB-family
 * format (lt_image_to_gray()'s formula), row y at src + y * src_stride,
 * reading the width * bpp bytes of each row and nothing else, even inside
 * a vector load.  width, height >= 1.  Every kernel gives exactly
 * lt_luma_rect_c()'s bytes.  A rectangle a call, so that a format's
 * weights are worked out once for all its rows: the tracker converts
 * windows a few dozen pixels wide.  Not installed.
 */
#ifndef LIBTRACK_LUMA_PRIVATE_H
#define LIBTRACK_LUMA_PRIVATE_H

#include <stddef.h>
#include <stdint.h>

#include "lt-private.h"

typedef void (*lt_luma_fn)(const uint8_t *src, ptrdiff_t src_stride,
                           int width, int height, lt_format fmt,
                           uint8_t *dst, ptrdiff_t dst_stride);

void lt_luma_rect_c(const uint8_t *src, ptrdiff_t src_stride, int width,
                    int height, lt_format fmt, uint8_t *dst,
                    ptrdiff_t dst_stride);
void lt_luma_rect_sse2(const uint8_t *src, ptrdiff_t src_stride, int width,
                       int height, lt_format fmt, uint8_t *dst,
                       ptrdiff_t dst_stride);
void lt_luma_rect_avx2(const uint8_t *src, ptrdiff_t src_stride, int width,
                       int height, lt_format fmt, uint8_t *dst,
                       ptrdiff_t dst_stride);
void lt_luma_rect_neon(const uint8_t *src, ptrdiff_t src_stride, int width,
                       int height, lt_format fmt, uint8_t *dst,
                       ptrdiff_t dst_stride);

/* An RGB-family format as the kernels see it: bytes a pixel, the bytes of
 * R, G and B in a pixel, and lt_image_to_gray()'s weights by byte
 * position (0 for the ignored byte). */
typedef struct {
    int bpp;
    int ro, go, bo;
    int w[4];
} lt_luma_layout;

void lt_luma_layout_of(lt_format fmt, lt_luma_layout *l);

/* Pixels x0 .. width - 1 of one row in C: the kernels' tails. */
void lt_luma_tail(const uint8_t *src, int x0, int width,
                  const lt_luma_layout *l, uint8_t *dst);

#endif /* LIBTRACK_LUMA_PRIVATE_H */
