/* libtrack: the AVX2 saturation-mask kernel: eight pixels in the 32-bit
 * lanes of a vector, the test as p sum - 768 min > 0 (p = 256 - q) in one
 * vpmaddwd, as in the SSE2 kernel; 3-byte pixels are spread to 32-bit lanes
 * with vpshufb. */
#include <immintrin.h>
#include <string.h>

#include "extract-private.h"
#include "rgb-x86.h"

static inline __m256i
test8(__m256i vs, __m256i vm, __m256i coef)
{
    __m256i sum, m;

    sum = _mm256_madd_epi16(_mm256_maddubs_epi16(vs, _mm256_set1_epi8(1)),
                            _mm256_set1_epi16(1));
    m = _mm256_min_epu8(vm, _mm256_srli_epi32(vm, 8));
    m = _mm256_min_epu8(m, _mm256_srli_epi32(m, 16));
    m = _mm256_srli_epi32(_mm256_slli_epi32(m, 24), 8);
    return _mm256_cmpgt_epi32(_mm256_madd_epi16(_mm256_or_si256(sum, m),
                                                coef),
                              _mm256_setzero_si256());
}

static inline unsigned
pack32(__m256i c0, __m256i c1, __m256i c2, __m256i c3)
{
    /* The in-lane packs leave groups of four pixels in the order
     * 0 2 4 6 1 3 5 7; the permutation puts them back. */
    __m256i b = _mm256_packs_epi16(_mm256_packs_epi32(c0, c1),
                                   _mm256_packs_epi32(c2, c3));

    b = _mm256_permutevar8x32_epi32(b, _mm256_setr_epi32(0, 4, 1, 5, 2, 6,
                                                         3, 7));
    return (unsigned)_mm256_movemask_epi8(b);
}

static inline unsigned
mask8(__m256i c)
{
    return (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(c));
}

void
lt_satmask_row_avx2(const uint8_t *src, int width, lt_format fmt, int q,
                    uint64_t *bits)
{
    const __m256i coef = _mm256_set1_epi32((int)(0xfd000000u |
                                                 (unsigned)(256 - q)));
    int bpp = lt_format_bpp(fmt), ro, go, bo, x = 0;

    memset(bits, 0, (size_t)lt_bits_words(width) * sizeof bits[0]);
    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    if (bpp == 4) {
        const __m256i xm = _mm256_set1_epi32(ro + go + bo == 3
                                             ? (int)0xff000000 : 0xff);
#define LOAD4(px) _mm256_loadu_si256((const __m256i *)(const void *)(src + 4 * (px)))
#define TEST4(v) test8(_mm256_andnot_si256(xm, v), _mm256_or_si256(v, xm), coef)

        for (; x + 32 <= width; x += 32) {
            __m256i c[4];

            for (int k = 0; k < 4; k++) {
                __m256i v = LOAD4(x + 8 * k);

                c[k] = TEST4(v);
            }
            bits[x >> 6] |= (uint64_t)pack32(c[0], c[1], c[2], c[3])
                            << (x & 63);
        }
        for (; x + 8 <= width; x += 8) {
            __m256i v = LOAD4(x);

            bits[x >> 6] |= (uint64_t)mask8(TEST4(v)) << (x & 63);
        }
#undef LOAD4
#undef TEST4
    } else {
        const __m256i xm = _mm256_set1_epi32((int)0xff000000);

        /* A block of 8 at x reads bytes 3 x .. 3 x + 27. */
        for (; 3 * x + 3 * 24 + 28 <= 3 * width; x += 32) {
            __m256i c[4];

            for (int k = 0; k < 4; k++) {
                __m256i v = lt_expand3_avx2(src + 3 * (x + 8 * k));

                c[k] = test8(v, _mm256_or_si256(v, xm), coef);
            }
            bits[x >> 6] |= (uint64_t)pack32(c[0], c[1], c[2], c[3])
                            << (x & 63);
        }
        for (; 3 * x + 28 <= 3 * width; x += 8) {
            __m256i v = lt_expand3_avx2(src + 3 * x);

            bits[x >> 6] |= (uint64_t)mask8(test8(v, _mm256_or_si256(v, xm),
                                                  coef)) << (x & 63);
        }
    }
    lt_satmask_tail(src, x, width, fmt, q, bits);
}
