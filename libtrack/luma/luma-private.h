/* libtrack: the luma kernels, one per kernel set, and their contract.
 *
 * A kernel writes dst[x] = (77 R + 150 G + 29 B + 128) >> 8 for the width
 * pixels of one row of an RGB-family format (lt_image_to_gray()'s
 * formula), reading src[0 .. width * bpp - 1] and nothing else, even
 * inside a vector load.  width >= 1.  Every kernel gives exactly
 * lt_luma_row_c()'s bytes.  Not installed.
 */
#ifndef LIBTRACK_LUMA_PRIVATE_H
#define LIBTRACK_LUMA_PRIVATE_H

#include <stdint.h>

#include "lt-private.h"

typedef void (*lt_luma_fn)(const uint8_t *src, int width, lt_format fmt,
                           uint8_t *dst);

void lt_luma_row_c(const uint8_t *src, int width, lt_format fmt,
                   uint8_t *dst);
void lt_luma_row_sse2(const uint8_t *src, int width, lt_format fmt,
                      uint8_t *dst);
void lt_luma_row_avx2(const uint8_t *src, int width, lt_format fmt,
                      uint8_t *dst);
void lt_luma_row_neon(const uint8_t *src, int width, lt_format fmt,
                      uint8_t *dst);

/* Pixels x0 .. width - 1 of the row in C: the kernels' tails. */
void lt_luma_tail(const uint8_t *src, int x0, int width, lt_format fmt,
                  uint8_t *dst);

/* The weights of lt_image_to_gray() by byte position in a pixel of fmt
 * (0 for the ignored byte). */
void lt_luma_weights(lt_format fmt, int w[4]);

#endif /* LIBTRACK_LUMA_PRIVATE_H */
