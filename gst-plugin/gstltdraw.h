/* libtrack plugin: drawing of overlays (boxes, lines, numbers) straight
 * into a mapped video frame of any 8-bit packed RGB, grey, planar or
 * semi-planar YUV format, as videotestsrc keeps its drawing apart from its
 * GObject code.  Everything is clipped to the frame. */
#ifndef GST_LT_DRAW_H
#define GST_LT_DRAW_H

#include <gst/video/video.h>
#include <libtrack/libtrack.h>

G_BEGIN_DECLS

/* A colour prepared for one frame's format: the value to store in each
 * component (R, G, B and alpha, or Y, U, V). */
typedef struct {
  guint8 value[GST_VIDEO_MAX_COMPONENTS];
} GstLtPaint;

/* Prepares an RGB colour for the format of frame. */
void gst_lt_paint_init (GstLtPaint * paint, const GstVideoFrame * frame,
    guint8 r, guint8 g, guint8 b);

/* A filled rectangle, top-left (x, y), w x h pixels. */
void gst_lt_draw_fill (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint w, gint h);

/* The outline of a rectangle, its lines thickness pixels wide, inside it. */
void gst_lt_draw_box (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint w, gint h, gint thickness);

/* A line of square dots of side thickness from (x0, y0) to (x1, y1). */
void gst_lt_draw_line (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x0, gint y0, gint x1, gint y1, gint thickness);

/* A decimal number in a 3 x 5 digit font scaled by scale, top-left at
 * (x, y).  Returns its width in pixels. */
gint gst_lt_draw_number (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint scale, guint value);

/* The width of what gst_lt_draw_number() would draw. */
gint gst_lt_number_width (gint scale, guint value);

#define GST_LT_DIGIT_HEIGHT 5

/* Text in the same font: digits, A-Z (a-z drawn as A-Z), space and
 * ": + - / ."; other characters are drawn as spaces.  Returns its width;
 * gst_lt_text_width() says it without drawing. */
gint gst_lt_draw_text (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint scale, const gchar * text);
gint gst_lt_text_width (gint scale, const gchar * text);

/* The last positions of a track, drawn as its trail. */
#define GST_LT_TRAIL_LENGTH 32
typedef struct {
  gint len, head;
  gint x[GST_LT_TRAIL_LENGTH], y[GST_LT_TRAIL_LENGTH];
} GstLtTrail;

void gst_lt_trail_push (GstLtTrail * trail, gint x, gint y);

/* templatetrack's overlay of one track: its box (whole pixels), its id
 * above the box (below it at the top of the frame) and its trail, in a
 * colour of the id's; line widths and digits scale with the frame. */
void gst_lt_draw_track (GstVideoFrame * frame, gint id, gint left, gint top,
    gint w, gint h, const GstLtTrail * trail);

/* templatetrack's overlay of the counts: each line of tr with its number
 * and counts ("L1 +3 -1") at its middle, and in the top-left corner, on
 * black, "IN VIEW n", "TOTAL n" and a row per line. */
void gst_lt_draw_counts (GstVideoFrame * frame, gint in_view, gint64 total,
    const lt_traffic * tr);

G_END_DECLS

#endif /* GST_LT_DRAW_H */
