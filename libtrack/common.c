/* libtrack: error texts, per-thread error messages, image views and their
 * checks. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "lt-private.h"

static _Thread_local char last_error[256];

const char *
lt_version(void)
{
    return LT_VERSION;
}

const char *
lt_strerror(int code)
{
    switch (code) {
    case LT_OK: return "Success";
    case LT_ERROR_NULL: return "A required pointer is NULL";
    case LT_ERROR_SIZE: return "A size is out of range";
    case LT_ERROR_STRIDE: return "A stride is smaller than a row";
    case LT_ERROR_RANGE: return "A value is out of its range";
    case LT_ERROR_FORMAT: return "Unsupported pixel format";
    case LT_ERROR_NO_MEMORY: return "Out of memory";
    case LT_ERROR_FULL: return "No free slot";
    case LT_ERROR_NOT_FOUND: return "Not found";
    case LT_ERROR_NOT_SUPPORTED: return "Not supported by this CPU or build";
    case LT_ERROR_MISMATCH: return "Frame does not match the configured size";
    case LT_ERROR_IO: return "Input/output error";
    case LT_ERROR_NO_DEVICE: return "No such device (it may have been disconnected)";
    case LT_ERROR_PARSE: return "Malformed text";
    default: return "Unknown error";
    }
}

const char *
lt_last_error(void)
{
    return last_error;
}

int
lt_set_error(int code, const char *fmt, ...)
{
    va_list ap;

    if (!fmt) {
        last_error[0] = '\0';
        return code;
    }
    va_start(ap, fmt);
    vsnprintf(last_error, sizeof last_error, fmt, ap);
    va_end(ap);
    return code;
}

void
lt_image_init(lt_image *img, const uint8_t *data, int stride, int width,
              int height, lt_format format)
{
    if (!img)
        return;
    img->data = data;
    img->stride = stride;
    img->width = width;
    img->height = height;
    img->format = format;
}

int
lt_format_bpp(lt_format format)
{
    switch (format) {
    case LT_FORMAT_GRAY8: return 1;
    case LT_FORMAT_RGB:
    case LT_FORMAT_BGR: return 3;
    case LT_FORMAT_RGBX: case LT_FORMAT_BGRX: case LT_FORMAT_XRGB:
    case LT_FORMAT_XBGR: case LT_FORMAT_RGBA: case LT_FORMAT_BGRA:
    case LT_FORMAT_ARGB: case LT_FORMAT_ABGR: return 4;
    default: return LT_ERROR_FORMAT;
    }
}

int
lt_format_rgb_offsets(lt_format format, int *r, int *g, int *b)
{
    /* Byte of R, G, B in memory order, indexed by format. */
    static const signed char offs[LT_FORMAT_COUNT][3] = {
        [LT_FORMAT_GRAY8] = { -1, -1, -1 },
        [LT_FORMAT_RGB] = { 0, 1, 2 },  [LT_FORMAT_BGR] = { 2, 1, 0 },
        [LT_FORMAT_RGBX] = { 0, 1, 2 }, [LT_FORMAT_BGRX] = { 2, 1, 0 },
        [LT_FORMAT_XRGB] = { 1, 2, 3 }, [LT_FORMAT_XBGR] = { 3, 2, 1 },
        [LT_FORMAT_RGBA] = { 0, 1, 2 }, [LT_FORMAT_BGRA] = { 2, 1, 0 },
        [LT_FORMAT_ARGB] = { 1, 2, 3 }, [LT_FORMAT_ABGR] = { 3, 2, 1 },
    };

    if ((int)format <= LT_FORMAT_GRAY8 || (int)format >= LT_FORMAT_COUNT)
        return lt_fail(LT_ERROR_FORMAT, "lt_format_rgb_offsets: format %d is "
                       "not an RGB-family format", (int)format);
    if (r)
        *r = offs[format][0];
    if (g)
        *g = offs[format][1];
    if (b)
        *b = offs[format][2];
    return LT_OK;
}

int
lt_check_image(const char *fn, const char *what, const lt_image *img, int want)
{
    int bpp;

    if (!img)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", fn, what);
    if (!img->data)
        return lt_fail(LT_ERROR_NULL, "%s: %s has NULL data", fn, what);
    bpp = lt_format_bpp(img->format);
    if (bpp < 0)
        return lt_fail(LT_ERROR_FORMAT, "%s: %s has unknown format %d", fn,
                       what, (int)img->format);
    if (want >= 0 && (int)img->format != want)
        return lt_fail(LT_ERROR_FORMAT, "%s: %s must be GRAY8, not format %d",
                       fn, what, (int)img->format);
    if (want < 0 && img->format == LT_FORMAT_GRAY8)
        return lt_fail(LT_ERROR_FORMAT, "%s: %s must be an RGB-family "
                       "format, not GRAY8", fn, what);
    if (img->width < 1 || img->height < 1)
        return lt_fail(LT_ERROR_SIZE, "%s: %s is %dx%d, must be at least 1x1",
                       fn, what, img->width, img->height);
    if (img->width > (1 << 16) || img->height > (1 << 16))
        return lt_fail(LT_ERROR_SIZE, "%s: %s is %dx%d, larger than 65536 "
                       "on a side", fn, what, img->width, img->height);
    if (img->stride < img->width * bpp)
        return lt_fail(LT_ERROR_STRIDE, "%s: %s stride %d is smaller than a "
                       "row of %d bytes", fn, what, img->stride,
                       img->width * bpp);
    return LT_OK;
}

int
lt_check_plane(const char *fn, const char *what, const uint8_t *data,
               int stride, int width, int height)
{
    if (!data)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", fn, what);
    if (stride < width)
        return lt_fail(LT_ERROR_STRIDE, "%s: %s stride %d is smaller than a "
                       "row of %d bytes", fn, what, stride, width);
    (void)height;
    return LT_OK;
}

int
lt_image_check(const lt_image *img)
{
    int bpp;

    if (!img)
        return lt_fail(LT_ERROR_NULL, "lt_image_check: image is NULL");
    bpp = lt_format_bpp(img ? img->format : LT_FORMAT_COUNT);
    if (bpp < 0)
        return lt_fail(LT_ERROR_FORMAT, "lt_image_check: unknown format %d",
                       (int)img->format);
    return lt_check_image("lt_image_check", "image", img,
                          img->format == LT_FORMAT_GRAY8 ? LT_FORMAT_GRAY8 : -1);
}
