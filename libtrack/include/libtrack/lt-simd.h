/* libtrack: the SIMD kernel sets, which of them this build and CPU have, and
 * which one every module uses.
 *
 * Every hot kernel (SAD maps, saturation masks, luma) has a C reference and
 * twins for SSE2, AVX2, AVX-512BW (x86-64) and NEON (AArch64) that give
 * exactly its results; one set is active for the whole process.
 */
#ifndef LIBTRACK_LT_SIMD_H
#define LIBTRACK_LT_SIMD_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Kernel sets.  LT_SIMD_AUTO picks the fastest one the CPU has. */
typedef enum {
    LT_SIMD_AUTO = 0,
    LT_SIMD_C,
    LT_SIMD_SSE2,
    LT_SIMD_AVX2,
    LT_SIMD_AVX512,
    LT_SIMD_NEON,
    LT_SIMD_COUNT
} lt_simd;

/* "c", "sse2", "avx2", "avx512", "neon" or "auto"; NULL for a bad value. */
LT_API const char *lt_simd_name(lt_simd simd);

/* 1 if this build has the kernel set and this CPU runs it, else 0. */
LT_API int lt_simd_available(lt_simd simd);

/* The kernel set in use.  It is chosen on first use: the one named by the
 * environment variable LIBTRACK_SIMD (c, sse2, avx2, avx512, neon) if set,
 * else the fastest available.  A LIBTRACK_SIMD naming a set that is not
 * available is refused with a message on stderr, and the C kernels are
 * used. */
LT_API lt_simd lt_simd_active(void);

/* Selects a kernel set for the whole process (benchmarks and tests).
 * LT_ERROR_NOT_SUPPORTED if it is not available; LT_SIMD_AUTO goes back to
 * the fastest one.  Every module reads the active set on each call (a
 * search, a frame of extraction, a conversion), so the choice reaches
 * extractors and trackers made before it.  Not thread-safe against work
 * running meanwhile. */
LT_API int lt_simd_select(lt_simd simd);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_SIMD_H */
