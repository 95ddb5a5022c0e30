/* libtrack plugin: drawing of overlays (boxes, lines, numbers) straight
 * into a mapped video frame of any 8-bit packed RGB, grey, planar or
 * semi-planar YUV format, as videotestsrc keeps its drawing apart from its
 * GObject code.  Everything is clipped to the frame. */
#ifndef GST_LT_DRAW_H
#define GST_LT_DRAW_H

#include <gst/video/video.h>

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

G_END_DECLS

#endif /* GST_LT_DRAW_H */
