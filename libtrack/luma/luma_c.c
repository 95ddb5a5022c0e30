/* libtrack: the C luma kernel, the reference for its SIMD twins, and the
 * scalar pieces they share (the layout, the tail). */
#include "luma-private.h"

void
lt_luma_layout_of(lt_format fmt, lt_luma_layout *l)
{
    l->ro = l->go = l->bo = 0;
    lt_format_rgb_offsets(fmt, &l->ro, &l->go, &l->bo);
    l->bpp = lt_format_bpp(fmt);
    l->w[0] = l->w[1] = l->w[2] = l->w[3] = 0;
    l->w[l->ro] = 77;
    l->w[l->go] = 150;
    l->w[l->bo] = 29;
}

void
lt_luma_tail(const uint8_t *src, int x0, int width, const lt_luma_layout *l,
             uint8_t *dst)
{
    int bpp = l->bpp, ro = l->ro, go = l->go, bo = l->bo;
    const uint8_t *s = src + (size_t)x0 * bpp;

    for (int x = x0; x < width; x++, s += bpp)
        dst[x] = (uint8_t)((77 * s[ro] + 150 * s[go] + 29 * s[bo] + 128) >> 8);
}

void
lt_luma_rect_c(const uint8_t *src, ptrdiff_t src_stride, int width,
               int height, lt_format fmt, uint8_t *dst, ptrdiff_t dst_stride)
{
    lt_luma_layout l;

    lt_luma_layout_of(fmt, &l);
    for (int y = 0; y < height; y++)
        lt_luma_tail(src + y * src_stride, 0, width, &l, dst + y * dst_stride);
}
