/* libtrack internals shared by the modules: error reporting and argument
 * checks.  Not installed. */
#ifndef LIBTRACK_LT_PRIVATE_H
#define LIBTRACK_LT_PRIVATE_H

#include <stdbool.h>

#include "libtrack/libtrack.h"
#include "lt-config.h"

#if defined(__GNUC__)
#define LT_LIKELY(x) __builtin_expect(!!(x), 1)
#define LT_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define LT_LIKELY(x) (x)
#define LT_UNLIKELY(x) (x)
#endif

/* The modules' short name for the public lt_set_error() (lt-common.h),
 * so that a check reads: return lt_fail(LT_ERROR_NULL, "%s: frame is
 * NULL", __func__);  libtrack-servo, which includes this header, reaches
 * the same lt_last_error() through it. */
#define lt_fail lt_set_error

/* Checks a view as lt_image_check() does, naming fn and what in the
 * message; want is the required format, or -1 for any RGB-family format. */
int lt_check_image(const char *fn, const char *what, const lt_image *img,
                   int want);

/* Checks an output plane of width x height bytes. */
int lt_check_plane(const char *fn, const char *what, const uint8_t *data,
                   int stride, int width, int height);

/* lt_image_to_gray() for the w x h rectangle at (x0, y0) of an RGB-family
 * src (checked by the caller), written at the same place of dst: pixel
 * (x, y) goes to dst[y * dst_stride + x]. */
void lt_rgb_to_gray_rect(const lt_image *src, int x0, int y0, int w, int h,
                         uint8_t *dst, int dst_stride);

/* The kernel set in use, resolved (never LT_SIMD_AUTO); modules take its
 * kernels from lt_kernels_active() (kernels.h). */
lt_simd lt_simd_current(void);

#endif /* LIBTRACK_LT_PRIVATE_H */
