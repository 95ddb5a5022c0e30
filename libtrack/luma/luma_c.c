/* libtrack: the C luma kernel, the reference for its SIMD twins, and the
 * choice of kernel. */
#include "luma-private.h"
#include "lt-config.h"

void
lt_luma_weights(lt_format fmt, int w[4])
{
    int ro = 0, go = 0, bo = 0;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    w[0] = w[1] = w[2] = w[3] = 0;
    w[ro] = 77;
    w[go] = 150;
    w[bo] = 29;
}

void
lt_luma_tail(const uint8_t *src, int x0, int width, lt_format fmt,
             uint8_t *dst)
{
    int bpp = lt_format_bpp(fmt), ro = 0, go = 0, bo = 0;
    const uint8_t *s = src + (size_t)x0 * bpp;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    for (int x = x0; x < width; x++, s += bpp)
        dst[x] = (uint8_t)((77 * s[ro] + 150 * s[go] + 29 * s[bo] + 128) >> 8);
}

void
lt_luma_row_c(const uint8_t *src, int width, lt_format fmt, uint8_t *dst)
{
    lt_luma_tail(src, 0, width, fmt, dst);
}

lt_luma_fn
lt_luma_kernel(lt_simd simd)
{
    switch (simd) {
    case LT_SIMD_C: return lt_luma_row_c;
#if LT_HAVE_SSE2
    case LT_SIMD_SSE2: return lt_luma_row_sse2;
#endif
#if LT_HAVE_AVX2
    case LT_SIMD_AVX2: return lt_luma_row_avx2;
#endif
#if LT_HAVE_NEON
    case LT_SIMD_NEON: return lt_luma_row_neon;
#endif
    default: return NULL;
    }
}

lt_luma_fn
lt_luma_best(lt_simd active)
{
    lt_luma_fn fn = NULL;

    if (active == LT_SIMD_AVX512 || active == LT_SIMD_AVX2)
        fn = lt_luma_kernel(LT_SIMD_AVX2);
    if (!fn && (active == LT_SIMD_AVX512 || active == LT_SIMD_AVX2 ||
                active == LT_SIMD_SSE2))
        fn = lt_luma_kernel(LT_SIMD_SSE2);
    if (active == LT_SIMD_NEON)
        fn = lt_luma_kernel(LT_SIMD_NEON);
    return fn ? fn : lt_luma_row_c;
}
