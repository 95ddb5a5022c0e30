/* libtrack: the SAD map kernels, one per kernel set, and their contract.
 *
 * A kernel fills map[j * map_stride + i], for 0 <= i < cols and
 * 0 <= j < rows, with the SAD between the tw x th template (tw bytes a
 * row, th rows) and the patch whose top-left pixel is
 * src + j * src_stride + i.  The caller guarantees that every such patch
 * lies inside the frame, so a kernel may read
 * src[0 .. (rows - 1 + th - 1) * src_stride + cols - 1 + tw - 1] and the th
 * template rows of tw bytes, and nothing else: no byte past the last patch
 * pixel, even inside a vector load.  tw and th are 1..255 (a square
 * template has tw = th = n); cols and rows are >= 1.  Every kernel must
 * produce exactly the values of lt_sad_map_c().
 */
#ifndef LIBTRACK_SAD_PRIVATE_H
#define LIBTRACK_SAD_PRIVATE_H

#include <stddef.h>
#include <stdint.h>

#include "lt-private.h"

/* Fully unrolls the next loop, whose trip count is a small constant once
 * inlined, so that arrays of vectors indexed by it live in registers. */
#if defined(__GNUC__)
#define LT_UNROLL _Pragma("GCC unroll 16")
#else
#define LT_UNROLL
#endif

typedef void (*lt_sad_map_fn)(const uint8_t *src, ptrdiff_t src_stride,
                              const uint8_t *tmpl, ptrdiff_t tmpl_stride,
                              int tw, int th, int cols, int rows,
                              uint32_t *map, ptrdiff_t map_stride);

void lt_sad_map_c(const uint8_t *src, ptrdiff_t src_stride,
                  const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw,
                  int th, int cols, int rows, uint32_t *map,
                  ptrdiff_t map_stride);
void lt_sad_map_sse2(const uint8_t *src, ptrdiff_t src_stride,
                     const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw,
                     int th, int cols, int rows, uint32_t *map,
                     ptrdiff_t map_stride);
void lt_sad_map_avx2(const uint8_t *src, ptrdiff_t src_stride,
                     const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw,
                     int th, int cols, int rows, uint32_t *map,
                     ptrdiff_t map_stride);
void lt_sad_map_avx512(const uint8_t *src, ptrdiff_t src_stride,
                       const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw,
                       int th, int cols, int rows, uint32_t *map,
                       ptrdiff_t map_stride);
void lt_sad_map_neon(const uint8_t *src, ptrdiff_t src_stride,
                     const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw,
                     int th, int cols, int rows, uint32_t *map,
                     ptrdiff_t map_stride);

#endif /* LIBTRACK_SAD_PRIVATE_H */
