/* libtrack: the AVX2 luma kernel: the SSE2 kernel's arithmetic on eight
 * pixels a vector (vphaddd pairs the partial sums within each 128-bit
 * lane); 3-byte pixels are spread to 32-bit lanes with vpshufb, from loads
 * of exactly their bytes. */
#include <immintrin.h>
#include <string.h>

#include "luma-private.h"
#include "rgb-x86.h"

/* Luma of eight pixels in the 32-bit lanes of v, as 32-bit values, in
 * the order 0 1 2 3 | 4 5 6 7. */
static inline __m256i
luma8(__m256i v, __m256i weights)
{
    const __m256i zero = _mm256_setzero_si256();
    __m256i lo = _mm256_madd_epi16(_mm256_unpacklo_epi8(v, zero), weights);
    __m256i hi = _mm256_madd_epi16(_mm256_unpackhi_epi8(v, zero), weights);

    /* lo: pixels 0, 1 | 4, 5; hi: 2, 3 | 6, 7; two sums each. */
    return _mm256_srli_epi32(_mm256_add_epi32(_mm256_hadd_epi32(lo, hi),
                                              _mm256_set1_epi32(128)), 8);
}

static inline void
store32(uint8_t *dst, const __m256i y[4])
{
    /* The in-lane packs leave groups of four pixels in the order
     * 0 2 4 6 1 3 5 7; the permutation puts them back. */
    __m256i b = _mm256_packus_epi16(_mm256_packs_epi32(y[0], y[1]),
                                    _mm256_packs_epi32(y[2], y[3]));

    b = _mm256_permutevar8x32_epi32(b, _mm256_setr_epi32(0, 4, 1, 5, 2, 6,
                                                         3, 7));
    _mm256_storeu_si256((__m256i *)(void *)dst, b);
}

/* Eight lumas of luma8() to dst[0 .. 7]. */
static inline void
store8(uint8_t *dst, __m256i y)
{
    __m256i b = _mm256_packus_epi16(_mm256_packs_epi32(y, y),
                                    _mm256_packs_epi32(y, y));
    uint32_t lo = (uint32_t)_mm_cvtsi128_si32(_mm256_castsi256_si128(b));
    uint32_t hi = (uint32_t)_mm_cvtsi128_si32(_mm256_extracti128_si256(b, 1));

    memcpy(dst, &lo, 4);
    memcpy(dst + 4, &hi, 4);
}

/* One row; the pixels past the last whole group are the eight that end
 * the row, done again over some of the group before (a row of 8 pixels or
 * more; a shorter one is C's). */
static inline void
row(const uint8_t *src, int width, const lt_luma_layout *l, __m256i weights,
    uint8_t *dst)
{
    int x = 0;

    if (l->bpp == 4) {
        for (; x + 32 <= width; x += 32) {
            __m256i y[4];

            for (int k = 0; k < 4; k++)
                y[k] = luma8(_mm256_loadu_si256(
                                 (const __m256i *)(const void *)(src + 4 * (x + 8 * k))),
                             weights);
            store32(dst + x, y);
        }
        for (; width >= 8 && x < width; x += 8) {
            int at = x + 8 <= width ? x : width - 8;

            store8(dst + at, luma8(_mm256_loadu_si256(
                                       (const __m256i *)(const void *)(src + 4 * at)),
                                   weights));
        }
    } else {
        for (; x + 32 <= width; x += 32) {
            __m256i y[4];

            for (int k = 0; k < 4; k++)
                y[k] = luma8(lt_expand3_exact_avx2(src + 3 * (x + 8 * k)),
                             weights);
            store32(dst + x, y);
        }
        for (; width >= 8 && x < width; x += 8) {
            int at = x + 8 <= width ? x : width - 8;

            store8(dst + at, luma8(lt_expand3_exact_avx2(src + 3 * at),
                                   weights));
        }
    }
    if (x < width)
        lt_luma_tail(src, x, width, l, dst);
}

void
lt_luma_rect_avx2(const uint8_t *src, ptrdiff_t src_stride, int width,
                  int height, lt_format fmt, uint8_t *dst,
                  ptrdiff_t dst_stride)
{
    lt_luma_layout l;
    const int *w = l.w;
    __m256i weights;

    lt_luma_layout_of(fmt, &l);
    weights = _mm256_setr_epi16(
        (short)w[0], (short)w[1], (short)w[2], (short)w[3], (short)w[0],
        (short)w[1], (short)w[2], (short)w[3], (short)w[0], (short)w[1],
        (short)w[2], (short)w[3], (short)w[0], (short)w[1], (short)w[2],
        (short)w[3]);
    for (int y = 0; y < height; y++)
        row(src + y * src_stride, width, &l, weights, dst + y * dst_stride);
}
