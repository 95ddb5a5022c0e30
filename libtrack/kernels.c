/* libtrack: the kernel table of every SIMD kernel set, the one place where
 * kernels are chosen.  Each set's entry names its own kernel, or, where it
 * has none, the next-best set's: on x86-64 a CPU that runs a set runs the
 * sets below it, so AVX-512 falls back to AVX2, AVX2 to SSE2, SSE2 to C;
 * NEON falls back to C. */
#include "kernels.h"

/* The fallbacks below name the sets under a set, so those must be built
 * with it (meson checks each set's flags alone). */
#if LT_HAVE_AVX512 && !LT_HAVE_AVX2
#error "the AVX-512 kernels fall back to AVX2's: build both or neither"
#endif
#if LT_HAVE_AVX2 && !LT_HAVE_SSE2
#error "the AVX2 kernels fall back to SSE2's: build both or neither"
#endif

static const lt_kernels kernels_c = {
    .simd = LT_SIMD_C,
    .sad_map = lt_sad_map_c,
    .satmask_row = lt_satmask_row_c,
    .saturation_row = lt_saturation_row_c,
    .luma_rect = lt_luma_rect_c,
};

/* The saturation image (lt_saturation(), the debug output) has only the C
 * kernel in every set: the extraction chain tests pixels with the mask
 * kernels instead. */
#if LT_HAVE_SSE2
static const lt_kernels kernels_sse2 = {
    .simd = LT_SIMD_SSE2,
    .sad_map = lt_sad_map_sse2,
    .satmask_row = lt_satmask_row_sse2,
    .saturation_row = lt_saturation_row_c,
    .luma_rect = lt_luma_rect_sse2,
};
#endif

#if LT_HAVE_AVX2
static const lt_kernels kernels_avx2 = {
    .simd = LT_SIMD_AVX2,
    .sad_map = lt_sad_map_avx2,
    .satmask_row = lt_satmask_row_avx2,
    .saturation_row = lt_saturation_row_c,
    .luma_rect = lt_luma_rect_avx2,
};
#endif

#if LT_HAVE_AVX512
static const lt_kernels kernels_avx512 = {
    .simd = LT_SIMD_AVX512,
    .sad_map = lt_sad_map_avx512,
    .satmask_row = lt_satmask_row_avx512,
    .saturation_row = lt_saturation_row_c,
    /* AVX2's: luma is bound by its 3- and 4-byte pixel loads, which wider
     * registers do not speed up. */
    .luma_rect = lt_luma_rect_avx2,
};
#endif

#if LT_HAVE_NEON
static const lt_kernels kernels_neon = {
    .simd = LT_SIMD_NEON,
    .sad_map = lt_sad_map_neon,
    .satmask_row = lt_satmask_row_neon,
    .saturation_row = lt_saturation_row_c,
    .luma_rect = lt_luma_rect_neon,
};
#endif

static const lt_kernels *const tables[LT_SIMD_COUNT] = {
    [LT_SIMD_C] = &kernels_c,
#if LT_HAVE_SSE2
    [LT_SIMD_SSE2] = &kernels_sse2,
#endif
#if LT_HAVE_AVX2
    [LT_SIMD_AVX2] = &kernels_avx2,
#endif
#if LT_HAVE_AVX512
    [LT_SIMD_AVX512] = &kernels_avx512,
#endif
#if LT_HAVE_NEON
    [LT_SIMD_NEON] = &kernels_neon,
#endif
};

const lt_kernels *
lt_kernels_of(lt_simd simd)
{
    if ((int)simd <= LT_SIMD_AUTO || (int)simd >= LT_SIMD_COUNT)
        return NULL;
    return tables[simd];
}

const lt_kernels *
lt_kernels_active(void)
{
    /* lt_simd_current() is never AUTO and only ever a set this build has
     * and this CPU runs. */
    return tables[lt_simd_current()];
}
