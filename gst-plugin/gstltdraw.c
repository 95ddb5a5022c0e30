/* libtrack plugin: overlay drawing into mapped video frames (gstltdraw.h).
 *
 * Each component of a pixel is reached through GstVideoFormatInfo (plane,
 * offset, pixel stride, subsampling), so one code path serves the packed
 * RGB family, GRAY8, I420 and NV12; a subsampled chroma sample under a
 * drawn pixel takes the colour, which is what a viewer expects of a line
 * drawn on such a frame. */
#include <string.h>

#include "gstltdraw.h"

void
gst_lt_paint_init (GstLtPaint * paint, const GstVideoFrame * frame,
    guint8 r, guint8 g, guint8 b)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gint y, u, v;

  memset (paint, 0, sizeof *paint);
  if (GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    paint->value[GST_VIDEO_COMP_R] = r;
    paint->value[GST_VIDEO_COMP_G] = g;
    paint->value[GST_VIDEO_COMP_B] = b;
    paint->value[GST_VIDEO_COMP_A] = 255;
    return;
  }
  /* BT.601 limited range for YUV; a grey frame gets the full-range luma,
   * the weights libtrack's lt_image_to_gray uses. */
  if (GST_VIDEO_FORMAT_INFO_IS_GRAY (finfo)) {
    paint->value[0] = (guint8) ((77 * r + 150 * g + 29 * b + 128) >> 8);
    return;
  }
  y = 16 + ((66 * r + 129 * g + 25 * b + 128) >> 8);
  u = 128 + ((-38 * r - 74 * g + 112 * b + 128) >> 8);
  v = 128 + ((112 * r - 94 * g - 18 * b + 128) >> 8);
  paint->value[GST_VIDEO_COMP_Y] = (guint8) CLAMP (y, 0, 255);
  paint->value[GST_VIDEO_COMP_U] = (guint8) CLAMP (u, 0, 255);
  paint->value[GST_VIDEO_COMP_V] = (guint8) CLAMP (v, 0, 255);
}

void
gst_lt_draw_fill (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint w, gint h)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gint width = GST_VIDEO_FRAME_WIDTH (frame);
  gint height = GST_VIDEO_FRAME_HEIGHT (frame);
  gint x0 = MAX (x, 0), y0 = MAX (y, 0);
  gint x1 = MIN ((gint64) x + w, width), y1 = MIN ((gint64) y + h, height);
  guint c;

  if (x0 >= x1 || y0 >= y1)
    return;
  for (c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS (frame); c++) {
    guint8 *data = GST_VIDEO_FRAME_COMP_DATA (frame, c);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, c);
    gint pstride = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, c);
    gint ws = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, c);
    gint hs = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, c);
    /* The subsampled rows and columns that the rectangle touches. */
    gint cx0 = x0 >> ws, cx1 = ((x1 - 1) >> ws) + 1;
    gint cy0 = y0 >> hs, cy1 = ((y1 - 1) >> hs) + 1;
    guint8 v = paint->value[c];
    gint i, j;

    for (j = cy0; j < cy1; j++) {
      guint8 *p = data + (gsize) j * stride + (gsize) cx0 * pstride;

      for (i = cx0; i < cx1; i++, p += pstride)
        *p = v;
    }
  }
}

void
gst_lt_draw_box (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint w, gint h, gint thickness)
{
  gint t = MAX (1, thickness);

  gst_lt_draw_fill (frame, paint, x, y, w, MIN (t, h));
  gst_lt_draw_fill (frame, paint, x, y + h - t, w, MIN (t, h));
  gst_lt_draw_fill (frame, paint, x, y, MIN (t, w), h);
  gst_lt_draw_fill (frame, paint, x + w - t, y, MIN (t, w), h);
}

void
gst_lt_draw_line (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x0, gint y0, gint x1, gint y1, gint thickness)
{
  /* Bresenham; trails are short, so a dot per step costs little. */
  gint dx = ABS (x1 - x0), dy = -ABS (y1 - y0);
  gint sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  gint err = dx + dy, t = MAX (1, thickness);

  for (;;) {
    gint e2;

    gst_lt_draw_fill (frame, paint, x0 - t / 2, y0 - t / 2, t, t);
    if (x0 == x1 && y0 == y1)
      break;
    e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

/* 3 x 5 digits, one row per 3-bit group, most significant bit leftmost. */
static const guint8 digits[10][GST_LT_DIGIT_HEIGHT] = {
  {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
  {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
  {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

static gint
count_digits (guint value)
{
  gint n = 1;

  while (value >= 10) {
    value /= 10;
    n++;
  }
  return n;
}

gint
gst_lt_number_width (gint scale, guint value)
{
  gint s = MAX (1, scale);

  /* 3 columns a digit and one of space between digits. */
  return (4 * count_digits (value) - 1) * s;
}

gint
gst_lt_draw_number (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint scale, guint value)
{
  gint s = MAX (1, scale);
  gint n = count_digits (value), k;

  for (k = n - 1; k >= 0; k--, value /= 10) {
    const guint8 *g = digits[value % 10];
    gint gx = x + k * 4 * s, row, col;

    for (row = 0; row < GST_LT_DIGIT_HEIGHT; row++)
      for (col = 0; col < 3; col++)
        if (g[row] & (4 >> col))
          gst_lt_draw_fill (frame, paint, gx + col * s, y + row * s, s, s);
  }
  return (4 * n - 1) * s;
}
