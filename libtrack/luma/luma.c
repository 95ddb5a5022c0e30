/* libtrack: grey images from RGB-family ones (lt_image_to_gray(), and the
 * rectangles the tracker converts), with the active set's luma kernel. */
#include <string.h>

#include "kernels.h"

void
lt_rgb_to_gray_rect(const lt_image *src, int x0, int y0, int w, int h,
                    uint8_t *dst, int dst_stride)
{
    int bpp = lt_format_bpp(src->format);

    lt_kernels_active()->luma_rect(
        src->data + (size_t)y0 * src->stride + (size_t)x0 * bpp, src->stride,
        w, h, src->format, dst + (size_t)y0 * dst_stride + x0, dst_stride);
}

int
lt_image_to_gray(const lt_image *src, uint8_t *dst, int dst_stride)
{
    int ret;

    if (!src)
        return lt_fail(LT_ERROR_NULL, "lt_image_to_gray: src is NULL");
    ret = lt_image_check(src);
    if (ret < 0)
        return ret;
    ret = lt_check_plane(__func__, "dst", dst, dst_stride, src->width,
                         src->height);
    if (ret < 0)
        return ret;

    if (src->format == LT_FORMAT_GRAY8) {
        for (int y = 0; y < src->height; y++)
            memcpy(dst + (size_t)y * dst_stride,
                   src->data + (size_t)y * src->stride, (size_t)src->width);
        return LT_OK;
    }

    lt_rgb_to_gray_rect(src, 0, 0, src->width, src->height, dst, dst_stride);
    return LT_OK;
}
