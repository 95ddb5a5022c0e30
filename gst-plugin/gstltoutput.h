/* libtrack plugin: the elements' outputs, each format written in one place
 * (docs/formats.md defines them): the MOTChallenge tracks file and the
 * statistics CSV of templatetrack, the "templatetrack" element message,
 * and the count lines' values that LtTrafficMeta carries and trackpublish
 * reads back. */
#ifndef GST_LT_OUTPUT_H
#define GST_LT_OUTPUT_H

#include <gst/gst.h>
#include <libtrack/libtrack.h>

#include "gstltfile.h"

G_BEGIN_DECLS

/* A track's box in whole pixels: its edges rounded to the nearest pixel
 * boundary (halves up), at least one pixel on a side. */
void gst_lt_box_pixels (const lt_box * b, gint * left, gint * top, gint * w,
    gint * h);

/* MOTChallenge lines of one frame's count tracks:
 * frame,id,left,top,width,height,confidence,-1,-1,-1. */
void gst_lt_write_mot (GstLtFile * f, guint64 frame, const lt_track * tracks,
    gint count);

/* The statistics CSV's header for n_lines count lines, and one frame's
 * row: the measures st and the lines' counts and mean speeds of tr. */
void gst_lt_write_stats_header (GstLtFile * f, gint n_lines);
void gst_lt_write_stats_row (GstLtFile * f, guint64 frame, GstClockTime pts,
    const lt_traffic_stats * st, const lt_traffic * tr);

/* A GST_TYPE_ARRAY of GstStructure "line", one per line of tr: pos, neg
 * (G_TYPE_INT64, crossings each way) and, once a crossing with a known
 * speed was counted, kmh (G_TYPE_DOUBLE, their mean speed).  value must be
 * unset (G_VALUE_INIT); the caller owns the result. */
void gst_lt_lines_value (const lt_traffic * tr, GValue * value);

/* The pos and neg of the index-th line of the "lines" field of structure
 * s (LtTrafficMeta's): FALSE if s has no such line. */
gboolean gst_lt_lines_get (const GstStructure * s, guint index, gint64 * pos,
    gint64 * neg);
/* The number of lines of s's "lines" field (0 if none). */
guint gst_lt_lines_count (const GstStructure * s);

/* The "templatetrack" element message's structure of one frame: the count
 * tracks with speeds[i] (km/h, NaN if unknown), the measures and the
 * lines. */
GstStructure *gst_lt_tracks_message (guint64 frame, GstClockTime pts,
    GstClockTime running_time, const lt_track * tracks,
    const gdouble * speeds, gint count, const lt_traffic_stats * st,
    const lt_traffic * tr);

G_END_DECLS

#endif /* GST_LT_OUTPUT_H */
