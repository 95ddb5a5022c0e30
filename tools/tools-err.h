/* The error-message helper of the small libraries in tools/ (eval-read.c,
 * hover-geom.c): printf into a caller's buffer, nothing if there is none. */
#ifndef LT_TOOLS_ERR_H
#define LT_TOOLS_ERR_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

static inline void
set_err(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static inline void
set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;

    if (err == NULL || errlen == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

#endif
