/* libtrack: error codes, pixel formats and image views shared by every module.
 *
 * An image view describes pixels that the caller owns: libtrack never copies
 * or frees them, and never keeps the pointer past the call that received it.
 * A GStreamer buffer mapped with gst_video_frame_map() gives a view directly
 * (plane data, plane stride, width, height), so no copy is needed.
 */
#ifndef LIBTRACK_LT_COMMON_H
#define LIBTRACK_LT_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(LT_BUILDING_LIBTRACK) && defined(__GNUC__)
#define LT_API __attribute__((visibility("default")))
#else
#define LT_API
#endif

/* Lets the compiler check a printf-style format against its arguments. */
#if defined(__GNUC__)
#define LT_FORMAT_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define LT_FORMAT_PRINTF(f, a)
#endif

/* Every public function returns 0 (or a count, or an id) on success and one
 * of these negative codes on failure.  lt_strerror() gives a fixed text for
 * the code, lt_last_error() a message that names the offending argument. */
typedef enum {
    LT_OK = 0,
    LT_ERROR_NULL = -1,      /* a required pointer argument is NULL */
    LT_ERROR_SIZE = -2,      /* a width, height or size is out of range */
    LT_ERROR_STRIDE = -3,    /* a stride is smaller than one row of pixels */
    LT_ERROR_RANGE = -4,     /* a parameter or coordinate is out of range */
    LT_ERROR_FORMAT = -5,    /* an unknown or unsupported pixel format */
    LT_ERROR_NO_MEMORY = -6, /* an allocation failed */
    LT_ERROR_FULL = -7,      /* no free slot (tracker capacity reached) */
    LT_ERROR_NOT_FOUND = -8, /* no such target id */
    LT_ERROR_NOT_SUPPORTED = -9, /* the CPU or build lacks a requested
                                    feature */
    LT_ERROR_MISMATCH = -10, /* a frame does not match the configured size */
    LT_ERROR_IO = -11,       /* input/output error (devices) */
    LT_ERROR_NO_DEVICE = -12, /* a device is absent or went away */
    LT_ERROR_PARSE = -13     /* malformed text input */
} lt_error;

/* A fixed English text for an error code, never NULL. */
LT_API const char *lt_strerror(int code);

/* The message of the last error raised on the calling thread, naming the
 * function and argument at fault ("lt_sad_search: stride 10 is smaller than
 * a row of 16 bytes"); "" if none.  Valid until the thread's next libtrack
 * call that fails. */
LT_API const char *lt_last_error(void);

/* Records the message that lt_last_error() gives next on the calling
 * thread, formatted as printf() formats (cut to 255 bytes; "" for a NULL
 * fmt), and returns code unchanged.  libtrack's own checks use it, and so
 * can a library built on libtrack (libtrack-servo does) or an application
 * that wants its errors read where libtrack's are:
 *     return lt_set_error(LT_ERROR_RANGE, "my_fn: n %d is negative", n); */
LT_API int lt_set_error(int code, const char *fmt, ...)
    LT_FORMAT_PRINTF(2, 3);

/* Pixel formats.  GRAY8 is one byte a pixel: a grey image or one plane (the
 * luma plane) of a planar or semi-planar YUV frame.  The packed RGB family
 * names bytes in memory order, as GStreamer does: RGBX has R at byte 0 and
 * an ignored byte at byte 3. */
typedef enum {
    LT_FORMAT_GRAY8 = 0,
    LT_FORMAT_RGB,
    LT_FORMAT_BGR,
    LT_FORMAT_RGBX,
    LT_FORMAT_BGRX,
    LT_FORMAT_XRGB,
    LT_FORMAT_XBGR,
    LT_FORMAT_RGBA,
    LT_FORMAT_BGRA,
    LT_FORMAT_ARGB,
    LT_FORMAT_ABGR,
    LT_FORMAT_COUNT
} lt_format;

/* A read-only view of pixels owned by the caller.  stride is the distance
 * in bytes between the starts of two rows and must be at least
 * width * bytes-per-pixel; rows need no alignment. */
typedef struct {
    const uint8_t *data;
    int stride;
    int width;
    int height;
    lt_format format;
} lt_image;

/* Fills *img; checks nothing (lt_image_check() does). */
LT_API void lt_image_init(lt_image *img, const uint8_t *data, int stride,
                          int width, int height, lt_format format);

/* 0 if img is a usable view of its format, else a negative lt_error. */
LT_API int lt_image_check(const lt_image *img);

/* Bytes per pixel of a format (1, 3 or 4), or LT_ERROR_FORMAT. */
LT_API int lt_format_bpp(lt_format format);

/* Byte offsets of R, G and B inside a pixel of an RGB-family format.
 * Returns 0, or LT_ERROR_FORMAT for GRAY8 or an unknown format. */
LT_API int lt_format_rgb_offsets(lt_format format, int *r, int *g, int *b);

/* Converts an RGB-family view (or copies a GRAY8 one) to 8-bit luma,
 * Y = (77 R + 150 G + 29 B + 128) >> 8 (BT.601 weights in 8-bit fixed
 * point), into dst, which holds src->height rows of dst_stride bytes. */
LT_API int lt_image_to_gray(const lt_image *src, uint8_t *dst, int dst_stride);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_COMMON_H */
