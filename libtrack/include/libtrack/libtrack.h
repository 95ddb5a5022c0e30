/* libtrack: vision tracking for small unmanned aircraft, in plain C.
 * This umbrella header includes every public module of libtrack; the
 * servo controllers are a library of their own, libtrack-servo, with its
 * own header, <libtrack/lt-servo.h>. */
#ifndef LIBTRACK_LIBTRACK_H
#define LIBTRACK_LIBTRACK_H

#include <libtrack/lt-common.h>
#include <libtrack/lt-simd.h>
#include <libtrack/lt-sad.h>
#include <libtrack/lt-assign.h>
#include <libtrack/lt-tracker.h>
#include <libtrack/lt-extract.h>
#include <libtrack/lt-pantilt.h>
#include <libtrack/lt-traffic.h>
#include <libtrack/lt-targets.h>
#include <libtrack/lt-detect.h>
#include <libtrack/lt-roi.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, "MAJOR.MINOR.MICRO". */
LT_API const char *lt_version(void);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LIBTRACK_H */
