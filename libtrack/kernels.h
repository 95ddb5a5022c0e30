/* libtrack: the kernel table.  One lt_kernels per SIMD kernel set, filled
 * in kernels.c and nowhere else, holds every module's hot kernels; a set
 * that has no kernel of its own for an entry holds the next-best set's,
 * written out there.  Every module reads the active set's table when it
 * starts a piece of work (a search, a frame of extraction, a conversion),
 * never caches it, so that lt_simd_select() reaches everything.  Tests and
 * benchmarks take a given set's table to call its kernels directly.
 * Not installed.
 */
#ifndef LIBTRACK_KERNELS_H
#define LIBTRACK_KERNELS_H

#include "lt-private.h"
#include "extract/extract-private.h"
#include "luma/luma-private.h"
#include "sad/sad-private.h"

/* The saturation image of one row (lt_saturation_row_c()'s contract). */
typedef void (*lt_saturation_fn)(const uint8_t *src, int width,
                                 lt_format fmt, const uint32_t *recip,
                                 uint8_t *dst);

typedef struct {
    lt_simd simd;              /* the set this table is */
    /* The SAD map of a tw x th template; a square template is tw = th = n,
     * so one kernel serves lt_sad_search and lt_sad_search_rect. */
    lt_sad_map_fn sad_map;
    lt_satmask_fn satmask_row;       /* saturation test, to a bit row */
    lt_saturation_fn saturation_row; /* saturation image, one byte a pixel */
    lt_luma_fn luma_rect;            /* RGB-family rectangle to grey */
} lt_kernels;

/* The table of the active set (lt_simd_active()); never NULL. */
const lt_kernels *lt_kernels_active(void);

/* The table of a given set, or NULL if this build lacks the set (whether
 * this CPU runs it is lt_simd_available()'s question). */
const lt_kernels *lt_kernels_of(lt_simd simd);

#endif /* LIBTRACK_KERNELS_H */
