/* libtrack plugin: overlay drawing into mapped video frames (gstltdraw.h).
 *
 * Each component of a pixel is reached through GstVideoFormatInfo (plane,
 * offset, pixel stride, subsampling), so one code path serves the packed
 * RGB family, GRAY8, I420 and NV12; a subsampled chroma sample under a
 * drawn pixel takes the colour, which is what a viewer expects of a line
 * drawn on such a frame. */
#include <math.h>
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

/* The rest of the font, the same way: A-Z, then ": + - / .". */
static const guint8 letters[26][GST_LT_DIGIT_HEIGHT] = {
  {2, 5, 7, 5, 5}, {6, 5, 6, 5, 6}, {3, 4, 4, 4, 3}, {6, 5, 5, 5, 6},
  {7, 4, 6, 4, 7}, {7, 4, 6, 4, 4}, {3, 4, 5, 5, 3}, {5, 5, 7, 5, 5},
  {7, 2, 2, 2, 7}, {1, 1, 1, 5, 2}, {5, 5, 6, 5, 5}, {4, 4, 4, 4, 7},
  {5, 7, 7, 5, 5}, {6, 5, 5, 5, 5}, {2, 5, 5, 5, 2}, {6, 5, 6, 4, 4},
  {2, 5, 5, 6, 3}, {6, 5, 6, 5, 5}, {3, 4, 2, 1, 6}, {7, 2, 2, 2, 2},
  {5, 5, 5, 5, 7}, {5, 5, 5, 5, 2}, {5, 5, 7, 7, 5}, {5, 5, 2, 5, 5},
  {5, 5, 2, 2, 2}, {7, 1, 2, 4, 7},
};
static const gchar marks[] = ":+-/.";
static const guint8 mark_glyphs[5][GST_LT_DIGIT_HEIGHT] = {
  {0, 2, 0, 2, 0}, {0, 2, 7, 2, 0}, {0, 0, 7, 0, 0}, {1, 1, 2, 4, 4},
  {0, 0, 0, 0, 2},
};

static const guint8 *
glyph (gchar c)
{
  const gchar *m;

  if (c >= '0' && c <= '9')
    return digits[c - '0'];
  if (c >= 'A' && c <= 'Z')
    return letters[c - 'A'];
  if (c >= 'a' && c <= 'z')
    return letters[c - 'a'];
  if (c != '\0' && (m = strchr (marks, c)))
    return mark_glyphs[m - marks];
  return NULL;
}

gint
gst_lt_text_width (gint scale, const gchar * text)
{
  gint n = (gint) strlen (text);

  return n > 0 ? (4 * n - 1) * MAX (1, scale) : 0;
}

gint
gst_lt_draw_text (GstVideoFrame * frame, const GstLtPaint * paint,
    gint x, gint y, gint scale, const gchar * text)
{
  gint s = MAX (1, scale), k, row, col;

  for (k = 0; text[k]; k++) {
    const guint8 *g = glyph (text[k]);

    for (row = 0; g && row < GST_LT_DIGIT_HEIGHT; row++)
      for (col = 0; col < 3; col++)
        if (g[row] & (4 >> col))
          gst_lt_draw_fill (frame, paint, x + (4 * k + col) * s,
              y + row * s, s, s);
  }
  return gst_lt_text_width (s, text);
}

void
gst_lt_trail_push (GstLtTrail * e, gint x, gint y)
{
  if (e->len == 0) {
    e->len = 1;
    e->head = 0;
    e->x[0] = x;
    e->y[0] = y;
    return;
  }
  e->head = (e->head + 1) % GST_LT_TRAIL_LENGTH;
  e->x[e->head] = x;
  e->y[e->head] = y;
  if (e->len < GST_LT_TRAIL_LENGTH)
    e->len++;
}

/* Line widths and the font's scale for a frame. */
static void
overlay_scale (const GstVideoFrame * frame, gint * thick, gint * scale)
{
  gint side = MIN (GST_VIDEO_FRAME_WIDTH (frame),
      GST_VIDEO_FRAME_HEIGHT (frame));

  *thick = MAX (1, side / 240);
  *scale = MAX (1, side / 160);
}

void
gst_lt_draw_track (GstVideoFrame * frame, gint id, gint left, gint top,
    gint w, gint h, const GstLtTrail * e)
{
  static const guint8 palette[][3] = {
    {255, 48, 48}, {48, 255, 48}, {64, 128, 255}, {255, 255, 0},
    {255, 0, 255}, {0, 255, 255}, {255, 140, 0}, {255, 255, 255},
  };
  const guint8 *rgb = palette[(guint) id % G_N_ELEMENTS (palette)];
  gint thick, scale, k, ty;
  GstLtPaint paint;

  overlay_scale (frame, &thick, &scale);
  gst_lt_paint_init (&paint, frame, rgb[0], rgb[1], rgb[2]);
  for (k = 1; e && k < e->len; k++) {
    gint a = (e->head - k + GST_LT_TRAIL_LENGTH) % GST_LT_TRAIL_LENGTH;
    gint b = (a + 1) % GST_LT_TRAIL_LENGTH;

    gst_lt_draw_line (frame, &paint, e->x[a], e->y[a], e->x[b], e->y[b],
        MAX (1, thick / 2));
  }
  gst_lt_draw_box (frame, &paint, left, top, w, h, thick);
  /* The id above the box, or below it at the top of the frame. */
  ty = top - thick - GST_LT_DIGIT_HEIGHT * scale;
  if (ty < 0)
    ty = top + h + thick;
  gst_lt_draw_number (frame, &paint, left, ty, scale, (guint) id);
}

/* Clips the segment to [x0, x1] x [y0, y1] (Liang-Barsky), so that a line
 * reaching far outside the frame costs no more than its visible part;
 * FALSE if nothing is left. */
static gboolean
clip_segment (gdouble * ax, gdouble * ay, gdouble * bx, gdouble * by,
    gdouble x0, gdouble y0, gdouble x1, gdouble y1)
{
  gdouble dx = *bx - *ax, dy = *by - *ay, t0 = 0.0, t1 = 1.0;
  const gdouble p[4] = { -dx, dx, -dy, dy };
  const gdouble q[4] = { *ax - x0, x1 - *ax, *ay - y0, y1 - *ay };
  gint i;

  for (i = 0; i < 4; i++) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0)
        return FALSE;
    } else {
      gdouble r = q[i] / p[i];

      if (p[i] < 0.0)
        t0 = MAX (t0, r);
      else
        t1 = MIN (t1, r);
    }
  }
  if (t0 > t1)
    return FALSE;
  *bx = *ax + t1 * dx;
  *by = *ay + t1 * dy;
  *ax = *ax + t0 * dx;
  *ay = *ay + t0 * dy;
  return TRUE;
}

void
gst_lt_draw_counts (GstVideoFrame * frame, gint in_view, gint64 total,
    const lt_traffic * tr)
{
  gint thick, scale, k, n = MAX (lt_traffic_line_count (tr), 0), rows, wide;
  gint pad, step;
  gchar **text;
  GstLtPaint line_paint, white, black;
  lt_traffic_line_stats ls;

  overlay_scale (frame, &thick, &scale);
  gst_lt_paint_init (&line_paint, frame, 255, 220, 0);
  gst_lt_paint_init (&white, frame, 255, 255, 255);
  gst_lt_paint_init (&black, frame, 0, 0, 0);
  rows = 2 + n;
  text = g_new0 (gchar *, rows + 1);
  text[0] = g_strdup_printf ("IN VIEW %d", in_view);
  text[1] = g_strdup_printf ("TOTAL %" G_GINT64_FORMAT, total);
  for (k = 0; k < n; k++) {
    gdouble ax, ay, bx, by;

    lt_traffic_get_line (tr, k, &ls);
    text[2 + k] = g_strdup_printf ("L%d +%" G_GINT64_FORMAT " -%"
        G_GINT64_FORMAT, k + 1, ls.pos, ls.neg);
    ax = ls.x1;
    ay = ls.y1;
    bx = ls.x2;
    by = ls.y2;
    if (!clip_segment (&ax, &ay, &bx, &by, -thick, -thick,
            GST_VIDEO_FRAME_WIDTH (frame) + thick,
            GST_VIDEO_FRAME_HEIGHT (frame) + thick))
      continue;
    gst_lt_draw_line (frame, &line_paint, (gint) floor (ax + 0.5),
        (gint) floor (ay + 0.5), (gint) floor (bx + 0.5),
        (gint) floor (by + 0.5), MAX (1, thick));
    /* The label just above the middle of its visible part. */
    gst_lt_draw_text (frame, &line_paint, (gint) floor ((ax + bx) / 2),
        (gint) floor ((ay + by) / 2) - (GST_LT_DIGIT_HEIGHT + 1) * scale -
        thick, scale, text[2 + k]);
  }
  /* The text block, on black for contrast. */
  pad = scale;
  step = (GST_LT_DIGIT_HEIGHT + 2) * scale;
  for (k = 0, wide = 0; k < rows; k++)
    wide = MAX (wide, gst_lt_text_width (scale, text[k]));
  gst_lt_draw_fill (frame, &black, 0, 0, wide + 2 * pad,
      rows * step + 2 * pad - 2 * scale);
  for (k = 0; k < rows; k++)
    gst_lt_draw_text (frame, &white, pad, pad + k * step, scale, text[k]);
  g_strfreev (text);
}
