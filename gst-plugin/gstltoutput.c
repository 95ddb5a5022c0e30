/* libtrack plugin: the elements' output formats (gstltoutput.h,
 * docs/formats.md). */
#include <math.h>

#include "gstltoutput.h"

void
gst_lt_box_pixels (const lt_box * b, gint * left, gint * top, gint * w,
    gint * h)
{
  gint x1 = (gint) floor (b->x + b->w + 0.5), y1 = (gint) floor (b->y + b->h +
      0.5);

  *left = (gint) floor (b->x + 0.5);
  *top = (gint) floor (b->y + 0.5);
  *w = MAX (x1 - *left, 1);
  *h = MAX (y1 - *top, 1);
}

void
gst_lt_write_mot (GstLtFile * f, guint64 frame, const lt_track * tracks,
    gint count)
{
  gint i;

  for (i = 0; i < count; i++) {
    const lt_track *t = &tracks[i];
    gchar conf[G_ASCII_DTOSTR_BUF_SIZE];
    gint left, top, w, h;

    /* The whole vehicle's box: beyond the frame where its edge cuts it. */
    gst_lt_box_pixels (&t->extent, &left, &top, &w, &h);
    /* g_ascii_formatd: a '.' whatever the locale. */
    g_ascii_formatd (conf, sizeof conf, "%.3f", t->confidence);
    gst_lt_file_printf (f, "%" G_GUINT64_FORMAT
        ",%d,%d,%d,%d,%d,%s,-1,-1,-1\n", frame, t->id, left, top, w, h, conf);
  }
}

void
gst_lt_write_stats_header (GstLtFile * f, gint n_lines)
{
  static const char sides[] = "NESW";
  gint o, d, k;

  gst_lt_file_printf (f, "frame,pts,in_view,total,flow_per_minute");
  for (o = 0; o < LT_SIDE_COUNT; o++)
    for (d = 0; d < LT_SIDE_COUNT; d++)
      gst_lt_file_printf (f, ",od_%c_%c", sides[o], sides[d]);
  gst_lt_file_printf (f, ",unknown");
  for (k = 1; k <= n_lines; k++)
    gst_lt_file_printf (f, ",line%d_pos,line%d_neg", k, k);
  for (k = 1; k <= n_lines; k++)
    gst_lt_file_printf (f, ",line%d_kmh", k);
  gst_lt_file_printf (f, "\n");
}

void
gst_lt_write_stats_row (GstLtFile * f, guint64 frame, GstClockTime pts,
    const lt_traffic_stats * st, const lt_traffic * tr)
{
  gchar pts_text[G_ASCII_DTOSTR_BUF_SIZE] = "";
  gchar num[G_ASCII_DTOSTR_BUF_SIZE];
  lt_traffic_line_stats ls;
  gint o, d, k, n = MAX (lt_traffic_line_count (tr), 0);

  if (GST_CLOCK_TIME_IS_VALID (pts))
    g_ascii_formatd (pts_text, sizeof pts_text, "%.9f",
        (gdouble) pts / GST_SECOND);
  g_ascii_formatd (num, sizeof num, "%.3f", st->flow_per_minute);
  gst_lt_file_printf (f, "%" G_GUINT64_FORMAT ",%s,%d,%" G_GINT64_FORMAT
      ",%s", frame, pts_text, st->in_view, st->total, num);
  for (o = 0; o < LT_SIDE_COUNT; o++)
    for (d = 0; d < LT_SIDE_COUNT; d++)
      gst_lt_file_printf (f, ",%" G_GINT64_FORMAT, st->od[o][d]);
  gst_lt_file_printf (f, ",%" G_GINT64_FORMAT, st->unknown);
  for (k = 0; k < n; k++) {
    lt_traffic_get_line (tr, k, &ls);
    gst_lt_file_printf (f, ",%" G_GINT64_FORMAT ",%" G_GINT64_FORMAT,
        ls.pos, ls.neg);
  }
  /* The mean speed, empty while no crossing had a known speed. */
  for (k = 0; k < n; k++) {
    lt_traffic_get_line (tr, k, &ls);
    num[0] = '\0';
    if (ls.speeds > 0)
      g_ascii_formatd (num, sizeof num, "%.3f", ls.mean_kmh);
    gst_lt_file_printf (f, ",%s", num);
  }
  gst_lt_file_printf (f, "\n");
}

void
gst_lt_lines_value (const lt_traffic * tr, GValue * value)
{
  lt_traffic_line_stats ls;
  gint k, n = MAX (lt_traffic_line_count (tr), 0);

  g_value_init (value, GST_TYPE_ARRAY);
  for (k = 0; k < n; k++) {
    GValue v = G_VALUE_INIT;
    GstStructure *s;

    lt_traffic_get_line (tr, k, &ls);
    s = gst_structure_new ("line", "pos", G_TYPE_INT64, ls.pos,
        "neg", G_TYPE_INT64, ls.neg, NULL);
    if (ls.speeds > 0)
      gst_structure_set (s, "kmh", G_TYPE_DOUBLE, ls.mean_kmh, NULL);
    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, s);
    gst_value_array_append_and_take_value (value, &v);
  }
}

guint
gst_lt_lines_count (const GstStructure * s)
{
  const GValue *lines = s ? gst_structure_get_value (s, "lines") : NULL;

  return lines && GST_VALUE_HOLDS_ARRAY (lines) ?
      gst_value_array_get_size (lines) : 0;
}

gboolean
gst_lt_lines_get (const GstStructure * s, guint index, gint64 * pos,
    gint64 * neg)
{
  const GValue *v;
  const GstStructure *line;

  *pos = *neg = 0;
  if (index >= gst_lt_lines_count (s))
    return FALSE;
  v = gst_value_array_get_value (gst_structure_get_value (s, "lines"),
      index);
  if (!GST_VALUE_HOLDS_STRUCTURE (v))
    return FALSE;
  line = gst_value_get_structure (v);
  gst_structure_get_int64 (line, "pos", pos);
  gst_structure_get_int64 (line, "neg", neg);
  return TRUE;
}

GstStructure *
gst_lt_tracks_message (guint64 frame, GstClockTime pts,
    GstClockTime running_time, const lt_track * tracks,
    const gdouble * speeds, gint count, const lt_traffic_stats * st,
    const lt_traffic * tr)
{
  GValue list = G_VALUE_INIT, lines = G_VALUE_INIT;
  GstStructure *s;
  gint i;

  g_value_init (&list, GST_TYPE_ARRAY);
  for (i = 0; i < count; i++) {
    const lt_track *t = &tracks[i];
    GValue v = G_VALUE_INIT;
    GstStructure *ts;
    gint left, top, w, h;

    gst_lt_box_pixels (&t->extent, &left, &top, &w, &h);
    ts = gst_structure_new ("track",
        "id", G_TYPE_INT, t->id, "x", G_TYPE_INT, t->x,
        "y", G_TYPE_INT, t->y, "score", G_TYPE_DOUBLE, t->score,
        "confidence", G_TYPE_DOUBLE, t->confidence,
        "left", G_TYPE_INT, left, "top", G_TYPE_INT, top,
        "width", G_TYPE_INT, w, "height", G_TYPE_INT, h, NULL);
    if (speeds && !isnan (speeds[i]))
      gst_structure_set (ts, "speed-kmh", G_TYPE_DOUBLE, speeds[i], NULL);
    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, ts);
    gst_value_array_append_and_take_value (&list, &v);
  }
  s = gst_structure_new ("templatetrack",
      "frame", G_TYPE_UINT64, frame,
      "pts", G_TYPE_UINT64, pts,
      "running-time", G_TYPE_UINT64, running_time,
      "in-view", G_TYPE_INT, st->in_view,
      "total", G_TYPE_INT64, st->total,
      "flow", G_TYPE_DOUBLE, st->flow_per_minute, NULL);
  gst_structure_take_value (s, "tracks", &list);
  gst_lt_lines_value (tr, &lines);
  gst_structure_take_value (s, "lines", &lines);
  return s;
}
