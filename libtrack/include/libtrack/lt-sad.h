/* libtrack: exhaustive SAD template search, and the choice of SIMD kernels.
 *
 * The search compares an n x n 8-bit template against every n x n patch of a
 * grey frame whose centre lies within a square window around the target's
 * last position, and returns the offset with the smallest sum of absolute
 * differences (SAD).  Positions are template centres: the patch of centre
 * (x, y) has its top-left pixel at (x - n / 2, y - n / 2).
 */
#ifndef LIBTRACK_LT_SAD_H
#define LIBTRACK_LT_SAD_H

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
 * available is refused with a message on stderr, and the C kernels are used. */
LT_API lt_simd lt_simd_active(void);

/* Selects a kernel set for the whole process (benchmarks and tests).
 * LT_ERROR_NOT_SUPPORTED if it is not available; LT_SIMD_AUTO goes back to
 * the fastest one.  Not thread-safe against searches running meanwhile. */
LT_API int lt_simd_select(lt_simd simd);

/* The rules for the defaults, from the frame width:
 * search size N_search = W / 10 (the paper: motion up to W / 20 a frame), at
 * least 2;  template size N_t = 16 * max(1, round(W / 640)): 16 at 640, 32 at
 * 1280, 48 at 1920.  A vehicle seen from a hovering drone at traffic-monitoring
 * height spans about W / 25 to W / 15 pixels, so N_t stays inside it and the
 * template holds the vehicle rather than the road around it, while 16-pixel
 * multiples fill whole SIMD registers.  Both return LT_ERROR_SIZE for a
 * width or height below 1; the template size is also capped by the frame's
 * smaller side. */
LT_API int lt_default_search_size(int width, int height);
LT_API int lt_default_template_size(int width, int height);

/* Result of a search. */
typedef struct {
    int x, y;          /* centre of the best patch, in frame pixels */
    int dx, dy;        /* its offset from the centre searched around */
    uint32_t sad;      /* its SAD */
    int candidates;    /* patches compared (after clipping to the frame) */
} lt_match;

/* Searches frame (GRAY8) for the n x n template tmpl (rows tmpl_stride bytes
 * apart) around centre (cx, cy).  Offsets run from -(search / 2) to
 * +(search / 2) on each axis, that is (2 * (search / 2) + 1)^2 candidates,
 * clipped to the patches that lie wholly inside the frame: nothing outside
 * the frame is ever read.  (cx, cy) itself may lie anywhere, as long as one
 * candidate remains.  The smallest SAD wins; among equal SADs the offset
 * closest to the centre (smallest dx*dx + dy*dy), then the smaller dy, then
 * the smaller dx.  Every kernel set gives the same result.
 * Returns 0, or LT_ERROR_NULL / SIZE / STRIDE / FORMAT / RANGE (no candidate
 * inside the frame). */
LT_API int lt_sad_search(const lt_image *frame, const uint8_t *tmpl,
                         int tmpl_stride, int n, int cx, int cy, int search,
                         lt_match *out);

/* The SAD of the template against the patches whose top-left corners are
 * (x0 + i, y0 + j) for 0 <= i < cols, 0 <= j < rows, written to
 * map[j * map_stride + i] (map_stride in elements, >= cols).  Every patch must
 * lie inside the frame (else LT_ERROR_RANGE).  n is at most 255, so a SAD
 * fits in 32 bits. */
LT_API int lt_sad_map(const lt_image *frame, const uint8_t *tmpl,
                      int tmpl_stride, int n, int x0, int y0, int cols,
                      int rows, uint32_t *map, int map_stride);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_SAD_H */
