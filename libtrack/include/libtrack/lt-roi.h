/* libtrack: regions of interest, as polygons in image coordinates.
 *
 * Written as "x,y x,y x,y;x,y x,y x,y x,y": polygons separated by ';',
 * vertices by blanks, the two coordinates of a vertex by a comma with no
 * blank inside the vertex (decimal numbers as strtod reads them in the C
 * locale, whatever the process's locale: sign, digits, a '.', an
 * exponent; no hex, inf or nan; at most 1e9 in size).  A point is inside
 * the region when it is inside any of its polygons (even-odd rule; a point
 * exactly on an edge counts as inside).  An empty region (no polygon)
 * contains every point: it is the "no restriction" of an element whose
 * roi property is empty.
 */
#ifndef LIBTRACK_LT_ROI_H
#define LIBTRACK_LT_ROI_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LT_ROI_MAX_POLYGONS 32
#define LT_ROI_MAX_VERTICES 64   /* per polygon */

typedef struct lt_roi lt_roi;

/* Called by lt_roi_parse() once for each malformed polygon that it skips
 * (fewer than 3 vertices, more than LT_ROI_MAX_VERTICES, a vertex that is
 * not "x,y", a number that is not finite or beyond 1e9 in size, a polygon
 * beyond LT_ROI_MAX_POLYGONS); blank entries (";;", a trailing ';') are
 * no polygon and are skipped silently:
 * entry is that polygon's text (not NUL-terminated: entry_len bytes), why
 * a short reason. */
typedef void (*lt_roi_warn_fn)(const char *entry, size_t entry_len,
                               const char *why, void *user);

/* Allocates an empty region. */
LT_API int lt_roi_new(lt_roi **out);
LT_API void lt_roi_free(lt_roi *roi);

/* Replaces roi's polygons with those of text (NULL or "" = none), skipping
 * malformed ones (each reported through warn, which may be NULL).  Returns
 * how many polygons were kept, or LT_ERROR_NULL for a NULL roi. */
LT_API int lt_roi_parse(lt_roi *roi, const char *text, lt_roi_warn_fn warn,
                        void *user);

/* How many polygons roi holds. */
LT_API int lt_roi_count(const lt_roi *roi);

/* 1 if (x, y) is inside the region (always, for an empty one), else 0;
 * a negative lt_error for a NULL roi. */
LT_API int lt_roi_contains(const lt_roi *roi, double x, double y);

/* Writes the region back as text in the form above into buf (always
 * NUL-terminated when size > 0; buf may be NULL when size is 0), each
 * number in the fewest digits that read back as the same double, so that
 * lt_roi_parse() of the text gives the same region; returns the length it
 * needs, without the NUL. */
LT_API int lt_roi_format(const lt_roi *roi, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
