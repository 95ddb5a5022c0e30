/* libtrack: loads of packed RGB pixels shared by the x86 kernels of the
 * saturation mask and of luma: 3-byte pixels spread to 32-bit lanes, byte
 * 3 of each lane 0.  Include it from a file built with the flags of the
 * widest set it uses.  Not installed. */
#ifndef LIBTRACK_RGB_X86_H
#define LIBTRACK_RGB_X86_H

#include <stdint.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>

/* The four 3-byte pixels in the first 12 bytes of v, spread. */
static inline __m128i
lt_spread3_sse2(__m128i v)
{
    const __m128i m = _mm_set_epi32(0, 0, 0, 0x00ffffff);
    __m128i r = _mm_and_si128(v, m);

    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 1),
                                      _mm_slli_si128(m, 4)));
    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 2),
                                      _mm_slli_si128(m, 8)));
    r = _mm_or_si128(r, _mm_and_si128(_mm_slli_si128(v, 3),
                                      _mm_slli_si128(m, 12)));
    return r;
}

/* Four 3-byte pixels (12 bytes, but 16 are read). */
static inline __m128i
lt_expand3_sse2(const uint8_t *p)
{
    return lt_spread3_sse2(_mm_loadu_si128((const __m128i *)(const void *)p));
}

/* Four 3-byte pixels, reading exactly their 12 bytes. */
static inline __m128i
lt_expand3_exact_sse2(const uint8_t *p)
{
    int32_t hi;

    memcpy(&hi, p + 8, 4);
    return lt_spread3_sse2(_mm_unpacklo_epi64(
        _mm_loadl_epi64((const __m128i *)(const void *)p),
        _mm_cvtsi32_si128(hi)));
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

/* Eight 3-byte pixels, reading exactly their 24 bytes: the high lane
 * loaded 4 bytes earlier than lt_expand3_avx2()'s, and shuffled 4 on. */
static inline __m256i
lt_expand3_exact_avx2(const uint8_t *p)
{
    const __m256i shuf = _mm256_setr_epi8(
        0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1,
        4, 5, 6, -1, 7, 8, 9, -1, 10, 11, 12, -1, 13, 14, 15, -1);
    __m128i lo = _mm_loadu_si128((const __m128i *)(const void *)p);
    __m128i hi = _mm_loadu_si128((const __m128i *)(const void *)(p + 8));

    return _mm256_shuffle_epi8(
        _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1), shuf);
}
#endif

#endif /* LIBTRACK_RGB_X86_H */
