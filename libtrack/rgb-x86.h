/* libtrack: loads of packed RGB pixels shared by the x86 kernels of the
 * saturation mask and of luma: 3-byte pixels spread to 32-bit lanes, byte
 * 3 of each lane 0.  Include it from a file built with the flags of the
 * widest set it uses.  Not installed. */
#ifndef LIBTRACK_RGB_X86_H
#define LIBTRACK_RGB_X86_H

#include <stdint.h>

#if defined(__SSE2__)
#include <emmintrin.h>

/* Four 3-byte pixels (12 bytes, but 16 are read). */
static inline __m128i
lt_expand3_sse2(const uint8_t *p)
{
    const __m128i m = _mm_set_epi32(0, 0, 0, 0x00ffffff);
    __m128i v = _mm_loadu_si128((const __m128i *)(const void *)p);
    __m128i r = _mm_and_si128(v, m);

    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 1),
                                      _mm_slli_si128(m, 4)));
    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 2),
                                      _mm_slli_si128(m, 8)));
    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 3),
                                      _mm_slli_si128(m, 12)));
    return r;
}
#endif

#if defined(__AVX2__)
#include <immintrin.h>

/* Eight 3-byte pixels (24 bytes, but 28 are read). */
static inline __m256i
lt_expand3_avx2(const uint8_t *p)
{
    const __m256i shuf = _mm256_setr_epi8(
        0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1,
        0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
    __m128i lo = _mm_loadu_si128((const __m128i *)(const void *)p);
    __m128i hi = _mm_loadu_si128((const __m128i *)(const void *)(p + 12));

    return _mm256_shuffle_epi8(
        _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1), shuf);
}
#endif

#endif /* LIBTRACK_RGB_X86_H */
