/* libtrack: the NEON SAD map kernel (AArch64).
 *
 * Lanes are candidates: for each template byte, 16 horizontally neighbouring
 * candidates compare the 16 source bytes at the same offset with that byte
 * broadcast, and uabal / uabal2 add the absolute differences into 16-bit
 * lanes.  A template byte broadcast serves two candidate rows.  The 16-bit
 * sums are widened to 32 bits every 257 / tw template rows, before tw * 255
 * per row could overflow them.
 *
 * A block of 16 candidates reads exactly the bytes its patches cover, so
 * nothing past the last patch byte is ever read; the last block of a row
 * overlaps the one before it.  Maps narrower than 16 columns use blocks of
 * 8, and narrower than 8 the C kernel.
 */
#include <arm_neon.h>

#include "sad-private.h"

#define ROWS 2 /* candidate rows sharing each template byte */

/* The 16 (wide) or 8 candidates at src + 0 .. of NR (1 or ROWS) rows, into
 * out[r * ms + 0 ..]. */
static inline __attribute__((always_inline)) void
block(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl, ptrdiff_t ts,
      int tw, int th, int nr, bool wide, uint32_t *out, ptrdiff_t ms)
{
    int phase = 257 / tw;
    uint32x4_t w[ROWS][4];

    LT_UNROLL
    for (int r = 0; r < nr; r++)
        w[r][0] = w[r][1] = w[r][2] = w[r][3] = vdupq_n_u32(0);
    for (int y0 = 0; y0 < th; y0 += phase) {
        int y1 = y0 + phase < th ? y0 + phase : th;
        uint16x8_t lo0 = vdupq_n_u16(0), hi0 = lo0, lo1 = lo0, hi1 = lo0;

        for (int y = y0; y < y1; y++) {
            const uint8_t *s = src + y * ss, *t = tmpl + y * ts;

            for (int x = 0; x < tw; x++) {
                uint8x16_t tv = vld1q_dup_u8(t + x);

                if (wide) {
                    uint8x16_t v = vld1q_u8(s + x);

                    lo0 = vabal_u8(lo0, vget_low_u8(v), vget_low_u8(tv));
                    hi0 = vabal_high_u8(hi0, v, tv);
                    if (nr > 1) {
                        v = vld1q_u8(s + ss + x);
                        lo1 = vabal_u8(lo1, vget_low_u8(v), vget_low_u8(tv));
                        hi1 = vabal_high_u8(hi1, v, tv);
                    }
                } else {
                    lo0 = vabal_u8(lo0, vld1_u8(s + x), vget_low_u8(tv));
                    if (nr > 1)
                        lo1 = vabal_u8(lo1, vld1_u8(s + ss + x),
                                       vget_low_u8(tv));
                }
            }
        }
        w[0][0] = vaddw_u16(w[0][0], vget_low_u16(lo0));
        w[0][1] = vaddw_high_u16(w[0][1], lo0);
        w[0][2] = vaddw_u16(w[0][2], vget_low_u16(hi0));
        w[0][3] = vaddw_high_u16(w[0][3], hi0);
        if (nr > 1) {
            w[1][0] = vaddw_u16(w[1][0], vget_low_u16(lo1));
            w[1][1] = vaddw_high_u16(w[1][1], lo1);
            w[1][2] = vaddw_u16(w[1][2], vget_low_u16(hi1));
            w[1][3] = vaddw_high_u16(w[1][3], hi1);
        }
    }
    LT_UNROLL
    for (int r = 0; r < nr; r++) {
        vst1q_u32(out + r * ms, w[r][0]);
        vst1q_u32(out + r * ms + 4, w[r][1]);
        if (wide) {
            vst1q_u32(out + r * ms + 8, w[r][2]);
            vst1q_u32(out + r * ms + 12, w[r][3]);
        }
    }
}

#define BLOCK_FN(name, nr, wide)                                              \
    static void                                                               \
    name(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,               \
         ptrdiff_t ts, int tw, int th, uint32_t *out, ptrdiff_t ms)           \
    {                                                                         \
        block(src, ss, tmpl, ts, tw, th, nr, wide, out, ms);                  \
    }
BLOCK_FN(block16x2, ROWS, true)
BLOCK_FN(block16x1, 1, true)
BLOCK_FN(block8x2, ROWS, false)
BLOCK_FN(block8x1, 1, false)

void
lt_sad_map_neon(const uint8_t *src, ptrdiff_t src_stride,
                const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw, int th,
                int cols, int rows, uint32_t *map, ptrdiff_t map_stride)
{
    int width = cols >= 16 ? 16 : 8;

    if (cols < 8) {
        lt_sad_map_c(src, src_stride, tmpl, tmpl_stride, tw, th, cols, rows,
                     map, map_stride);
        return;
    }
    for (int j = 0; j < rows;) {
        int nr = rows - j >= ROWS ? ROWS : 1;

        for (int c = 0;; c += width) {
            const uint8_t *s;
            uint32_t *o;

            /* The last block overlaps the one before it. */
            if (c > cols - width)
                c = cols - width;
            s = src + j * src_stride + c;
            o = map + j * map_stride + c;
            if (width == 16 && nr == ROWS)
                block16x2(s, src_stride, tmpl, tmpl_stride, tw, th, o,
                          map_stride);
            else if (width == 16)
                block16x1(s, src_stride, tmpl, tmpl_stride, tw, th, o,
                          map_stride);
            else if (nr == ROWS)
                block8x2(s, src_stride, tmpl, tmpl_stride, tw, th, o,
                         map_stride);
            else
                block8x1(s, src_stride, tmpl, tmpl_stride, tw, th, o,
                         map_stride);
            if (c == cols - width)
                break;
        }
        j += nr;
    }
}
