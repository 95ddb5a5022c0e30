/* libtrack: the NEON luma kernel: vld3 / vld4 split sixteen pixels into
 * channel vectors; 77 R + 150 G + 29 B in 16 bits (at most 65280) and a
 * rounding narrowing shift, which adds the 128 of the reference. */
#include <arm_neon.h>

#include "luma-private.h"

static inline uint8x16_t
luma16(uint8x16_t r, uint8x16_t g, uint8x16_t b)
{
    uint16x8_t lo = vmull_u8(vget_low_u8(r), vdup_n_u8(77));
    uint16x8_t hi = vmull_u8(vget_high_u8(r), vdup_n_u8(77));

    lo = vmlal_u8(lo, vget_low_u8(g), vdup_n_u8(150));
    hi = vmlal_u8(hi, vget_high_u8(g), vdup_n_u8(150));
    lo = vmlal_u8(lo, vget_low_u8(b), vdup_n_u8(29));
    hi = vmlal_u8(hi, vget_high_u8(b), vdup_n_u8(29));
    return vcombine_u8(vrshrn_n_u16(lo, 8), vrshrn_n_u16(hi, 8));
}

static inline void
row(const uint8_t *src, int width, const lt_luma_layout *l, uint8_t *dst)
{
    int x = 0;

    if (l->bpp == 4) {
        for (; x + 16 <= width; x += 16) {
            uint8x16x4_t v = vld4q_u8(src + 4 * x);

            vst1q_u8(dst + x, luma16(v.val[l->ro], v.val[l->go],
                                     v.val[l->bo]));
        }
    } else {
        for (; x + 16 <= width; x += 16) {
            uint8x16x3_t v = vld3q_u8(src + 3 * x);

            vst1q_u8(dst + x, luma16(v.val[l->ro], v.val[l->go],
                                     v.val[l->bo]));
        }
    }
    if (x < width)
        lt_luma_tail(src, x, width, l, dst);
}

void
lt_luma_rect_neon(const uint8_t *src, ptrdiff_t src_stride, int width,
                  int height, lt_format fmt, uint8_t *dst,
                  ptrdiff_t dst_stride)
{
    lt_luma_layout l;

    lt_luma_layout_of(fmt, &l);
    for (int y = 0; y < height; y++)
        row(src + y * src_stride, width, &l, dst + y * dst_stride);
}
