/* libtrack: the SSE2 luma kernel.  A pixel's four bytes widen to 16 bits
 * and one pmaddwd with the weights by byte position gives two partial
 * sums per pixel, which two shuffles pair up; +128, >> 8 and two packs
 * give sixteen bytes.  Every step is exact integer arithmetic (the largest
 * sum, 256 * 255 + 128, fits 16 bits unsigned and 32 signed). */
#include <emmintrin.h>
#include <string.h>

#include "luma-private.h"
#include "rgb-x86.h"

/* Luma of four pixels in the 32-bit lanes of v, as 32-bit values. */
static inline __m128i
luma4(__m128i v, __m128i weights)
{
    const __m128i zero = _mm_setzero_si128();
    __m128i lo = _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), weights);
    __m128i hi = _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), weights);
    __m128 l = _mm_castsi128_ps(lo), h = _mm_castsi128_ps(hi);
    __m128i even = _mm_castps_si128(_mm_shuffle_ps(l, h, _MM_SHUFFLE(2, 0, 2, 0)));
    __m128i odd = _mm_castps_si128(_mm_shuffle_ps(l, h, _MM_SHUFFLE(3, 1, 3, 1)));

    return _mm_srli_epi32(_mm_add_epi32(_mm_add_epi32(even, odd),
                                        _mm_set1_epi32(128)), 8);
}

static inline void
store16(uint8_t *dst, __m128i a, __m128i b, __m128i c, __m128i d)
{
    _mm_storeu_si128((__m128i *)(void *)dst,
                     _mm_packus_epi16(_mm_packs_epi32(a, b),
                                      _mm_packs_epi32(c, d)));
}

/* Four lumas of luma4() to dst[0 .. 3]. */
static inline void
store4(uint8_t *dst, __m128i y)
{
    __m128i b = _mm_packs_epi32(y, y);
    uint32_t v = (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(b, b));

    memcpy(dst, &v, 4);
}

/* One row; the pixels past the last whole group are the four that end
 * the row, done again over some of the group before (a row of 4 pixels or
 * more; a shorter one is C's). */
static inline void
row(const uint8_t *src, int width, const lt_luma_layout *l, __m128i weights,
    uint8_t *dst)
{
    int x = 0;

    if (l->bpp == 4) {
        for (; x + 16 <= width; x += 16) {
            const __m128i *p = (const __m128i *)(const void *)(src + 4 * x);
            __m128i y[4];

            for (int k = 0; k < 4; k++)
                y[k] = luma4(_mm_loadu_si128(p + k), weights);
            store16(dst + x, y[0], y[1], y[2], y[3]);
        }
        for (; width >= 4 && x < width; x += 4) {
            int at = x + 4 <= width ? x : width - 4;

            store4(dst + at, luma4(_mm_loadu_si128(
                                       (const __m128i *)(const void *)(src + 4 * at)),
                                   weights));
        }
    } else {
        /* Each load reads 16 bytes for 12: the group's last one, at
         * 3 (x + 12), must end inside the row. */
        for (; 3 * x + 52 <= 3 * width; x += 16) {
            __m128i y[4];

            for (int k = 0; k < 4; k++)
                y[k] = luma4(lt_expand3_sse2(src + 3 * (x + 4 * k)), weights);
            store16(dst + x, y[0], y[1], y[2], y[3]);
        }
        for (; 3 * x + 16 <= 3 * width; x += 4)
            store4(dst + x, luma4(lt_expand3_sse2(src + 3 * x), weights));
        for (; width >= 4 && x < width; x += 4) {
            int at = x + 4 <= width ? x : width - 4;

            store4(dst + at, luma4(lt_expand3_exact_sse2(src + 3 * at),
                                   weights));
        }
    }
    if (x < width)
        lt_luma_tail(src, x, width, l, dst);
}

void
lt_luma_rect_sse2(const uint8_t *src, ptrdiff_t src_stride, int width,
                  int height, lt_format fmt, uint8_t *dst,
                  ptrdiff_t dst_stride)
{
    lt_luma_layout l;
    const int *w = l.w;
    __m128i weights;

    lt_luma_layout_of(fmt, &l);
    weights = _mm_setr_epi16((short)w[0], (short)w[1], (short)w[2],
                             (short)w[3], (short)w[0], (short)w[1],
                             (short)w[2], (short)w[3]);
    for (int y = 0; y < height; y++)
        row(src + y * src_stride, width, &l, weights, dst + y * dst_stride);
}
