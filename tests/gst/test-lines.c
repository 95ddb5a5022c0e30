/* Element tests of templatetrack's count lines and speeds (issue 12):
 * two scripted targets crossing two lines in both directions, the counts
 * and mean speeds in the statistics CSV (header and every row), the
 * element messages, the LtTrafficMeta and the track metas; the lines
 * drawn with their counts; and the bad inputs of lines and
 * metres-per-pixel. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>
#include <glib/gstdio.h>

#include "gst-test.h"

#define W 160
#define H 64
#define FRAMES 24
/* 3 pixels a frame at 4 frames a second and 0.25 m a pixel: 3 m/s (every
 * step of the window exact in binary). */
#define KMH (3.0 * 3.6)

/* Frame k: target 1's square goes right from x 28, target 2's left from
 * x 108, 3 pixels a frame; their centres (40 + 3k, 20), (120 - 3k, 44). */
static GstBuffer *
frame_k (gint k)
{
  const gint px[2] = { 28 + 3 * k, 108 - 3 * k }, py[2] = { 8, 32 };
  GstBuffer *buf = gt_squares (GST_VIDEO_FORMAT_GRAY8, W, H, 2, px, py, 24);

  GST_BUFFER_PTS (buf) = (GstClockTime) k * GST_SECOND / 4;
  return buf;
}

/* A harness around templatetrack with a bus set before it starts (the
 * lines are read then), the NULL-terminated properties set. */
static GstHarness *
harness_with_bus (GstBus ** bus, GstVideoFormat fmt, const gchar * first,
    ...)
{
  GstElement *e = gst_element_factory_make ("templatetrack", NULL);
  GstHarness *h;
  gchar *caps;
  va_list ap;

  assert_non_null (e);
  *bus = gt_bus (e);
  va_start (ap, first);
  g_object_set_valist (G_OBJECT (e), first, ap);
  va_end (ap);
  h = gst_harness_new_with_element (e, "sink", "src");
  gst_object_unref (e);
  caps = gt_caps (fmt, W, H);
  gst_harness_set_src_caps_str (h, caps);
  g_free (caps);
  return h;
}

/* The text of the next warning on bus (g_free it), or NULL. */
static gchar *
next_warning (GstBus * bus)
{
  GstMessage *msg = gst_bus_pop_filtered (bus, GST_MESSAGE_WARNING);
  GError *err = NULL;
  gchar *text;

  if (!msg)
    return NULL;
  gst_message_parse_warning (msg, &err, NULL);
  text = g_strdup (err->message);
  g_error_free (err);
  gst_message_unref (msg);
  return text;
}

static void
assert_next_warning (GstBus * bus, const gchar * want)
{
  gchar *text = next_warning (bus);

  assert_non_null (text);
  assert_string_equal (text, want);
  g_free (text);
}

/* pos and neg of the index-th "line" of a GST_TYPE_ARRAY value, and its
 * kmh (NaN when absent). */
static void
get_line (const GValue * lines, guint index, gint64 * pos, gint64 * neg,
    gdouble * kmh)
{
  const GstStructure *s;

  assert_true (index < gst_value_array_get_size (lines));
  s = gst_value_get_structure (gst_value_array_get_value (lines, index));
  assert_string_equal (gst_structure_get_name (s), "line");
  assert_true (gst_structure_get_int64 (s, "pos", pos));
  assert_true (gst_structure_get_int64 (s, "neg", neg));
  if (!gst_structure_get_double (s, "kmh", kmh))
    *kmh = (gdouble) NAN;
}

/* The counts the script gives after frame k (0-based): line 1 (x = 80)
 * is crossed by both targets at k = 14 (track 1 79 -> 82 rightwards, neg;
 * track 2 81 -> 78, pos); line 2 (x = 60) by track 1 at k = 7 (58 -> 61,
 * neg) and by track 2 at k = 21 (on the line, x = 60, at k = 20: its side
 * stays; 57 at k = 21, pos). */
static void
want_counts (gint k, gint64 c[4])
{
  c[0] = k >= 14;
  c[1] = k >= 14;
  c[2] = k >= 21;
  c[3] = k >= 7;
}

static void
test_counts_and_speeds (void **state)
{
  gchar *stats = gt_path ("lines-stats.csv");
  GstHarness *h;
  GstBus *bus;
  gchar **rows;
  gint k;

  (void) state;
  g_unlink (stats);
  h = harness_with_bus (&bus, GST_VIDEO_FORMAT_GRAY8, "targets",
      "40,20;120,44", "lines", "80,0,80,63; 0,0,0,0 ;bogus;60,0,60,63",
      "metres-per-pixel", 0.25, "stats-location", stats, "post-messages",
      TRUE, NULL);
  /* The two bad entries, each named, the others counted. */
  assert_next_warning (bus, "Ignoring the line \"0,0,0,0\": "
      "lt_traffic_add_line: (0,0)-(0,0) has zero length.");
  assert_next_warning (bus, "Ignoring \"bogus\" in the lines property: each "
      "line is x1,y1,x2,y2 in pixels, lines are separated by ';'.");
  assert_null (next_warning (bus));

  for (k = 0; k < FRAMES; k++) {
    GstBuffer *out = gt_run (h, frame_k (k));
    GstMessage *msg = gt_pop_element (bus, "templatetrack");
    const GstStructure *ms, *ts;
    const GValue *lines, *tracks;
    GstCustomMeta *cm;
    gint64 c[4], pos, neg;
    gdouble kmh;
    guint i;

    want_counts (k, c);
    /* The track metas: speed-kmh from the second frame on. */
    assert_int_equal (gt_roi_count (out, "track"), 2);
    for (i = 0; i < 2; i++) {
      GstStructure *p =
          gst_video_region_of_interest_meta_get_param (gt_roi (out, "track",
              i), "libtrack/track");
      gint x;

      assert_true (gst_structure_get_int (p, "x", &x));
      assert_int_equal (x, i == 0 ? 40 + 3 * k : 120 - 3 * k);
      if (k == 0) {
        assert_false (gst_structure_has_field (p, "speed-kmh"));
      } else {
        assert_true (gst_structure_get_double (p, "speed-kmh", &kmh));
        assert_true (kmh == KMH);
      }
    }
    /* LtTrafficMeta: the lines' counts, as trackpublish reads them. */
    cm = gst_buffer_get_custom_meta (out, "LtTrafficMeta");
    assert_non_null (cm);
    lines = gst_structure_get_value (gst_custom_meta_get_structure (cm),
        "lines");
    assert_non_null (lines);
    assert_int_equal (gst_value_array_get_size (lines), 2);
    for (i = 0; i < 2; i++) {
      get_line (lines, i, &pos, &neg, &kmh);
      assert_int_equal (pos, c[2 * i]);
      assert_int_equal (neg, c[2 * i + 1]);
      if (pos + neg > 0)
        assert_true (kmh == KMH);
      else
        assert_true (isnan (kmh));
    }
    /* The message: the same lines, and the tracks' speeds. */
    assert_non_null (msg);
    ms = gst_message_get_structure (msg);
    lines = gst_structure_get_value (ms, "lines");
    assert_int_equal (gst_value_array_get_size (lines), 2);
    for (i = 0; i < 2; i++) {
      get_line (lines, i, &pos, &neg, &kmh);
      assert_int_equal (pos, c[2 * i]);
      assert_int_equal (neg, c[2 * i + 1]);
    }
    tracks = gst_structure_get_value (ms, "tracks");
    assert_int_equal (gst_value_array_get_size (tracks), 2);
    ts = gst_value_get_structure (gst_value_array_get_value (tracks, 1));
    if (k == 0) {
      assert_false (gst_structure_has_field (ts, "speed-kmh"));
    } else {
      assert_true (gst_structure_get_double (ts, "speed-kmh", &kmh));
      assert_true (kmh == KMH);
    }
    gst_message_unref (msg);
    gst_buffer_unref (out);
  }
  assert_true (gst_harness_push_event (h, gst_event_new_eos ()));

  rows = gt_read_lines (stats);
  assert_int_equal (g_strv_length (rows), FRAMES + 1);
  assert_string_equal (rows[0], "frame,pts,in_view,total,flow_per_minute,"
      "od_N_N,od_N_E,od_N_S,od_N_W,od_E_N,od_E_E,od_E_S,od_E_W,od_S_N,"
      "od_S_E,od_S_S,od_S_W,od_W_N,od_W_E,od_W_S,od_W_W,unknown,"
      "line1_pos,line1_neg,line2_pos,line2_neg,line1_kmh,line2_kmh");
  for (k = 0; k < FRAMES; k++) {
    static const gchar *const quarter[4] = { "000000000", "250000000",
      "500000000", "750000000"
    };
    gint64 c[4];
    gchar *want;

    want_counts (k, c);

    want = g_strdup_printf ("%d,%d.%s,2,2,0.000,"
        "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,%d,%d,%d,%d,%s,%s", k + 1, k / 4,
        quarter[k % 4], (gint) c[0], (gint) c[1], (gint) c[2], (gint) c[3],
        c[0] + c[1] ? "10.800" : "", c[2] + c[3] ? "10.800" : "");
    assert_string_equal (rows[k + 1], want);
    g_free (want);
  }
  g_strfreev (rows);
  gst_harness_teardown (h);
  gst_object_unref (bus);
  g_unlink (stats);
  g_free (stats);
}

/* Without metres-per-pixel: counts, no speeds, empty kmh columns; a line
 * out of range and the seventeenth line are refused with a warning;
 * metres-per-pixel below 0 or NaN is out of range and changes nothing. */
static void
test_bad_inputs (void **state)
{
  gchar *stats = gt_path ("lines-bad.csv");
  GString *many = g_string_new ("5,5,2000000,5");
  GstHarness *h;
  GstBus *bus;
  GstBuffer *out;
  gchar **rows;
  gdouble mpp = -1;
  gint k, w0;

  (void) state;
  for (k = 0; k < 17; k++)
    g_string_append_printf (many, ";%d,0,%d,63", 80 + k, 80 + k);
  g_unlink (stats);
  h = harness_with_bus (&bus, GST_VIDEO_FORMAT_GRAY8, "targets",
      "40,20;120,44", "lines", many->str, "stats-location", stats, NULL);
  assert_next_warning (bus, "Ignoring the line \"5,5,2000000,5\": "
      "lt_traffic_add_line: (5,5)-(2000000,5) has a coordinate outside "
      "-1048576..1048576.");
  assert_next_warning (bus, "Ignoring the line \"96,0,96,63\": "
      "lt_traffic_add_line: there are already 16 lines, the most.");
  assert_null (next_warning (bus));

  w0 = gt_warnings ();
  g_object_set (h->element, "metres-per-pixel", -1.0, NULL);
  assert_int_equal (gt_warnings (), w0 + 1);
  /* GLib refuses NaN too ("invalid or out of range"). */
  g_object_set (h->element, "metres-per-pixel", (gdouble) NAN, NULL);
  assert_int_equal (gt_warnings (), w0 + 2);
  g_object_get (h->element, "metres-per-pixel", &mpp, NULL);
  assert_true (mpp == 0.0);

  for (k = 0; k < 16; k++) {
    out = gt_run (h, frame_k (k));
    if (k == 15)
      assert_false (gst_structure_has_field
          (gst_video_region_of_interest_meta_get_param (gt_roi (out, "track",
                      0), "libtrack/track"), "speed-kmh"));
    gst_buffer_unref (out);
  }
  gst_harness_teardown (h);
  rows = gt_read_lines (stats);
  assert_int_equal (g_strv_length (rows), 17);
  assert_true (g_str_has_suffix (rows[0], ",unknown,line1_pos,line1_neg,"
          "line2_pos,line2_neg,line3_pos,line3_neg,line4_pos,line4_neg,"
          "line5_pos,line5_neg,line6_pos,line6_neg,line7_pos,line7_neg,"
          "line8_pos,line8_neg,line9_pos,line9_neg,line10_pos,line10_neg,"
          "line11_pos,line11_neg,line12_pos,line12_neg,line13_pos,"
          "line13_neg,line14_pos,line14_neg,line15_pos,line15_neg,"
          "line16_pos,line16_neg,line1_kmh,line2_kmh,line3_kmh,line4_kmh,"
          "line5_kmh,line6_kmh,line7_kmh,line8_kmh,line9_kmh,line10_kmh,"
          "line11_kmh,line12_kmh,line13_kmh,line14_kmh,line15_kmh,"
          "line16_kmh"));
  /* Frame 16 (k = 15): track 1, from x 40 to 85, has crossed x = 80..84
   * rightwards (neg; it is on x = 85); track 2, from x 120 to 75, has
   * crossed x = 80..95 leftwards (pos), also those it stood on (81, 84,
   * 87, 90, 93) on its way.  No speeds: 16 empty kmh columns. */
  assert_true (g_str_has_suffix (rows[16], ",0,"
          "1,1,1,1,1,1,1,1,1,1,"
          "1,0,1,0,1,0,1,0,1,0,1,0,1,0,1,0,1,0,1,0,1,0" ",,,,,,,,,,,,,,,,"));
  g_strfreev (rows);
  gst_object_unref (bus);
  g_string_free (many, TRUE);
  g_unlink (stats);
  g_free (stats);
}

/* draw=true: the line in its colour, its label, and the block of counts
 * in the top-left corner, white on black. */
static void
test_draw (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h;
  GstBus *bus;
  GstBuffer *out;
  GstVideoFrame f;

  (void) state;
  h = harness_with_bus (&bus, fmt, "lines", "100,20,100,63", "draw", TRUE,
      NULL);
  out = gt_run (h, gt_frame_new (fmt, W, H, 0, NULL));
  gt_map (out, fmt, W, H, &f, GST_MAP_READ);
  /* The line, 1 pixel wide in a 160x64 frame. */
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_R, 100, 40), 255);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 100, 40), 220);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_B, 100, 40), 0);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 101, 40), 0);
  /* "L1 +0 -0" above its middle (100, 41), its top at 41 - 6 - 1: 'L'
   * is a column of 5 rows from (100, 34) and a foot to (102, 38). */
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 102, 38), 220);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 101, 37), 0);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 102, 37), 0);
  /* The block: black at its corner, 'I' of "IN VIEW 0" white at (1, 1). */
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_R, 0, 0), 0);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_R, 1, 1), 255);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 1, 1), 255);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_B, 1, 1), 255);
  /* Its rows: IN VIEW 0, TOTAL 0, L1 +0 -0, 7 pixels apart: "TOTAL"'s 'T'
   * top bar at (1..3, 8), 'L' of "L1" at (1, 15..19). */
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 3, 8), 255);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_G, 1, 19), 255);
  assert_int_equal (gt_get (&f, GST_VIDEO_COMP_R, 2, 18), 0);
  gst_video_frame_unmap (&f);
  gst_buffer_unref (out);
  gst_harness_teardown (h);
  gst_object_unref (bus);
}

int
main (void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test (test_counts_and_speeds),
    cmocka_unit_test (test_bad_inputs),
    cmocka_unit_test (test_draw),
  };

  gt_init ("templatetrack");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
