/* libtrack: the C luma kernel, the reference for its SIMD twins, and the
 * scalar pieces they share (the weights, the tail). */
#include "luma-private.h"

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
