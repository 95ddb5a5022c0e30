/* Helpers shared by the tests: a seeded random generator and buffers that
 * end at a page boundary, so that a read one byte past the end faults (as
 * libyuv's align_buffer_page_end does). */
#ifndef LT_TEST_H
#define LT_TEST_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* xorshift64*: the same sequence on every platform for a given seed. */
typedef struct {
    uint64_t s;
} lt_rng;

void lt_rng_seed(lt_rng *r, uint64_t seed);
uint32_t lt_rng_u32(lt_rng *r);
/* Uniform in [lo, hi] (inclusive). */
int lt_rng_range(lt_rng *r, int lo, int hi);
void lt_rng_fill(lt_rng *r, uint8_t *p, size_t n);

/* size usable bytes whose last byte is the last byte before an inaccessible
 * page; also an inaccessible page before it.  Free with lt_page_end_free(). */
uint8_t *lt_page_end_alloc(size_t size);
void lt_page_end_free(uint8_t *p, size_t size);

/* Initialisers for the tests' lists: every RGB-family lt_format, and every
 * SIMD kernel set (whether or not this build and CPU have it). */
#define LT_TEST_RGB_FORMATS                                               \
    {                                                                     \
        LT_FORMAT_RGB, LT_FORMAT_BGR, LT_FORMAT_RGBX, LT_FORMAT_BGRX,     \
        LT_FORMAT_XRGB, LT_FORMAT_XBGR, LT_FORMAT_RGBA, LT_FORMAT_BGRA,   \
        LT_FORMAT_ARGB, LT_FORMAT_ABGR                                    \
    }
#define LT_TEST_SIMD_SETS                                                 \
    { LT_SIMD_SSE2, LT_SIMD_AVX2, LT_SIMD_AVX512, LT_SIMD_NEON }

#ifdef __cplusplus
}
#endif

#endif
