/* libtrack: the SSE2 saturation-mask kernel.  Four pixels sit in the four
 * 32-bit lanes of a vector; the test is done as p sum - 768 min > 0 with
 * p = 256 - q, one pmaddwd on (sum, min) pairs, which is the reference's
 * (sum - 3 min) 256 > q sum rearranged (exact: every term fits 32 bits). */
#include <emmintrin.h>
#include <string.h>

#include "extract-private.h"
#include "rgb-x86.h"

/* vs: the pixels with the ignored byte 0, vm: with it 255 (so that it
 * changes neither the sum nor the minimum). */
static inline __m128i
test4(__m128i vs, __m128i vm, __m128i coef)
{
    __m128i t, sum, m;

    /* Byte pairs to 16 bits, then pairs of those to 32: the sum. */
    t = _mm_add_epi16(_mm_and_si128(vs, _mm_set1_epi16(0x00ff)),
                      _mm_srli_epi16(vs, 8));
    sum = _mm_madd_epi16(t, _mm_set1_epi16(1));
    /* Minimum of the four bytes lands in byte 0; move it to bits 16-23. */
    m = _mm_min_epu8(vm, _mm_srli_epi32(vm, 8));
    m = _mm_min_epu8(m, _mm_srli_epi32(m, 16));
    m = _mm_srli_epi32(_mm_slli_epi32(m, 24), 8);
    return _mm_cmpgt_epi32(_mm_madd_epi16(_mm_or_si128(sum, m), coef),
                           _mm_setzero_si128());
}

static inline unsigned
pack16(__m128i c0, __m128i c1, __m128i c2, __m128i c3)
{
    return (unsigned)_mm_movemask_epi8(
        _mm_packs_epi16(_mm_packs_epi32(c0, c1), _mm_packs_epi32(c2, c3)));
}

void
lt_satmask_row_sse2(const uint8_t *src, int width, lt_format fmt, int q,
                    uint64_t *bits)
{
    const __m128i coef = _mm_set1_epi32((int)(0xfd000000u | (unsigned)(256 - q)));
    int bpp = lt_format_bpp(fmt), ro, go, bo, x = 0;

    memset(bits, 0, (size_t)lt_bits_words(width) * sizeof bits[0]);
    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    if (bpp == 4) {
        /* The ignored byte is byte 3 if R, G, B are bytes 0-2, else 0. */
        const __m128i xm = _mm_set1_epi32(ro + go + bo == 3 ? (int)0xff000000
                                                            : 0xff);

        for (; x + 16 <= width; x += 16) {
            const __m128i *p = (const __m128i *)(const void *)(src + 4 * x);
            __m128i c[4];

            for (int k = 0; k < 4; k++) {
                __m128i v = _mm_loadu_si128(p + k);

                c[k] = test4(_mm_andnot_si128(xm, v), _mm_or_si128(v, xm),
                             coef);
            }
            bits[x >> 6] |= (uint64_t)pack16(c[0], c[1], c[2], c[3])
                            << (x & 63);
        }
    } else {
        const __m128i xm = _mm_set1_epi32((int)0xff000000);

        /* Each 16-byte load uses 12 bytes: stop while the last one of a
         * group, at 3 (x + 12), still ends inside the row. */
        for (; 3 * x + 52 <= 3 * width; x += 16) {
            __m128i c[4];

            for (int k = 0; k < 4; k++) {
                __m128i v = lt_expand3_sse2(src + 3 * (x + 4 * k));

                c[k] = test4(v, _mm_or_si128(v, xm), coef);
            }
            bits[x >> 6] |= (uint64_t)pack16(c[0], c[1], c[2], c[3])
                            << (x & 63);
        }
    }
    lt_satmask_tail(src, x, width, fmt, q, bits);
}
