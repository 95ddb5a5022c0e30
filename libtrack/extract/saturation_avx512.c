/* libtrack: the AVX-512BW saturation-mask kernel: sixteen pixels in the
 * 32-bit lanes of a vector, the test as p sum - 768 min > 0 (p = 256 - q)
 * in one vpmaddwd, compared straight into a mask register.  Masked loads
 * read exactly the row's bytes, so the end of a row needs no scalar tail:
 * the lanes past it load as black, which never passes. */
#include <immintrin.h>
#include <string.h>

#include "extract-private.h"

static inline __mmask16
test16(__m512i vs, __m512i vm, __m512i coef)
{
    __m512i sum, m;

    sum = _mm512_madd_epi16(_mm512_maddubs_epi16(vs, _mm512_set1_epi8(1)),
                            _mm512_set1_epi16(1));
    m = _mm512_min_epu8(vm, _mm512_srli_epi32(vm, 8));
    m = _mm512_min_epu8(m, _mm512_srli_epi32(m, 16));
    m = _mm512_srli_epi32(_mm512_slli_epi32(m, 24), 8);
    return _mm512_cmpgt_epi32_mask(_mm512_madd_epi16(_mm512_or_si512(sum, m),
                                                     coef),
                                   _mm512_setzero_si512());
}

static inline __mmask64
byte_mask(int n)
{
    return n >= 64 ? ~(__mmask64)0 : (((__mmask64)1 << n) - 1);
}

void
lt_satmask_row_avx512(const uint8_t *src, int width, lt_format fmt, int q,
                      uint64_t *bits)
{
    const __m512i coef = _mm512_set1_epi32((int)(0xfd000000u |
                                                 (unsigned)(256 - q)));
    /* 3-byte pixels: 12-byte groups to lanes (dwords 3j..3j+2 of the load
     * to lane j), then bytes to 32-bit lanes with byte 3 zero. */
    const __m512i perm = _mm512_setr_epi32(0, 1, 2, 2, 3, 4, 5, 5, 6, 7, 8,
                                           8, 9, 10, 11, 11);
    const __m512i shuf = _mm512_broadcast_i32x4(_mm_setr_epi8(
        0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1));
    int bpp = lt_format_bpp(fmt), ro, go, bo;
    __m512i xm;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    xm = _mm512_set1_epi32(bpp == 3 || ro + go + bo == 3 ? (int)0xff000000
                                                         : 0xff);
    for (int x = 0; x < width; x += 64) {
        uint64_t word = 0;

        for (int k = 0; k < 4 && x + 16 * k < width; k++) {
            int px = x + 16 * k, n = width - px < 16 ? width - px : 16;
            const uint8_t *p = src + (size_t)px * (size_t)bpp;
            __m512i v = _mm512_maskz_loadu_epi8(byte_mask(n * bpp), p);

            if (bpp == 3)
                v = _mm512_shuffle_epi8(_mm512_permutexvar_epi32(perm, v),
                                        shuf);
            word |= (uint64_t)test16(_mm512_andnot_si512(xm, v),
                                     _mm512_or_si512(v, xm), coef)
                    << (16 * k);
        }
        bits[x >> 6] = word;
    }
}
