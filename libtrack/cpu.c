/* libtrack: which SIMD kernel sets this build and CPU have, and which one is
 * in use.  The choice is made once, on first use, from LIBTRACK_SIMD or the
 * CPU's features, and changed only by lt_simd_select(); modules reach the
 * kernels through kernels.c's table of the set in use (lt_kernels_active()),
 * read at each search, frame or conversion, never per pixel. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lt-private.h"

static const char *const simd_names[LT_SIMD_COUNT] = {
    [LT_SIMD_AUTO] = "auto", [LT_SIMD_C] = "c", [LT_SIMD_SSE2] = "sse2",
    [LT_SIMD_AVX2] = "avx2", [LT_SIMD_AVX512] = "avx512",
    [LT_SIMD_NEON] = "neon",
};

/* 0 until chosen; then an lt_simd value. */
static atomic_int current_simd;

const char *
lt_simd_name(lt_simd simd)
{
    if ((int)simd < 0 || (int)simd >= LT_SIMD_COUNT)
        return NULL;
    return simd_names[simd];
}

int
lt_simd_available(lt_simd simd)
{
    switch (simd) {
    case LT_SIMD_C:
        return 1;
#if LT_HAVE_SSE2
    case LT_SIMD_SSE2:
        return __builtin_cpu_supports("sse2") ? 1 : 0;
#endif
#if LT_HAVE_AVX2
    case LT_SIMD_AVX2:
        return __builtin_cpu_supports("avx2") ? 1 : 0;
#endif
#if LT_HAVE_AVX512
    case LT_SIMD_AVX512:
        return (__builtin_cpu_supports("avx512f") &&
                __builtin_cpu_supports("avx512bw")) ? 1 : 0;
#endif
#if LT_HAVE_NEON
    case LT_SIMD_NEON:
        return 1; /* Advanced SIMD is mandatory on AArch64 */
#endif
    default:
        return 0;
    }
}

static lt_simd
fastest(void)
{
    static const lt_simd order[] = { LT_SIMD_AVX512, LT_SIMD_AVX2,
                                     LT_SIMD_SSE2, LT_SIMD_NEON };

    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
        if (lt_simd_available(order[i]))
            return order[i];
    return LT_SIMD_C;
}

static lt_simd
choose(void)
{
    const char *env = getenv("LIBTRACK_SIMD");

    if (!env || !*env || strcmp(env, "auto") == 0)
        return fastest();
    for (int i = LT_SIMD_C; i < LT_SIMD_COUNT; i++) {
        if (strcmp(env, simd_names[i]) == 0) {
            if (lt_simd_available((lt_simd)i))
                return (lt_simd)i;
            fprintf(stderr, "libtrack: LIBTRACK_SIMD=%s is not available on "
                    "this CPU or in this build; using the C kernels\n", env);
            return LT_SIMD_C;
        }
    }
    fprintf(stderr, "libtrack: LIBTRACK_SIMD=%s is not one of c, sse2, avx2, "
            "avx512, neon, auto; using the C kernels\n", env);
    return LT_SIMD_C;
}

lt_simd
lt_simd_current(void)
{
    int s = atomic_load_explicit(&current_simd, memory_order_acquire);

    if (s == 0) {
        int expected = 0;

        s = (int)choose();
        /* Another thread may have chosen meanwhile: both chose alike. */
        if (!atomic_compare_exchange_strong(&current_simd, &expected, s))
            s = expected;
    }
    return (lt_simd)s;
}

lt_simd
lt_simd_active(void)
{
    return lt_simd_current();
}

int
lt_simd_select(lt_simd simd)
{
    if ((int)simd < 0 || (int)simd >= LT_SIMD_COUNT)
        return lt_fail(LT_ERROR_RANGE, "lt_simd_select: simd %d is not a "
                       "kernel set", (int)simd);
    if (simd == LT_SIMD_AUTO)
        simd = fastest();
    else if (!lt_simd_available(simd))
        return lt_fail(LT_ERROR_NOT_SUPPORTED, "lt_simd_select: %s kernels "
                       "are not available on this CPU or in this build",
                       simd_names[simd]);
    atomic_store_explicit(&current_simd, (int)simd, memory_order_release);
    return LT_OK;
}
