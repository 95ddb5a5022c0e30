/* Bad input into the elements (issue 5): frames of odd and extreme sizes
 * and strides through vehicleextract and templatetrack, upstream ROI
 * metadata that is out of the frame, huge, malformed or numerous into
 * templatetrack and pantiltsink, navigation clicks outside the picture,
 * malformed targets strings, properties out of range, and a change of frame
 * size while tracks are active.  Each is refused with a warning, ignored or
 * clipped as the elements document, with buffers still flowing, and
 * asserted exactly. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include <glib/gstdio.h>

#include <gst/video/navigation.h>

#include "gst-test.h"

/* A large padding: rows far longer than the picture, so that any read
 * that follows the width instead of the stride shows. */
#define BIG_PAD 4096

/* A frame of fmt whose every plane row (padding included) is 128: grey,
 * no saturation; then a red w x h block at (bx, by) (bw 0: none). */
static GstBuffer *
grey_frame (GstVideoFormat fmt, gint w, gint h, gint pad, gint bx, gint by,
    gint bw, gint bh)
{
  GstBuffer *buf = gt_frame_new (fmt, w, h, pad, NULL);
  GstMapInfo map;
  GstVideoFrame f;

  gst_buffer_map (buf, &map, GST_MAP_WRITE);
  memset (map.data, 128, map.size);
  gst_buffer_unmap (buf, &map);
  if (bw > 0) {
    gt_map (buf, fmt, w, h, &f, GST_MAP_WRITE);
    gt_fill (&f, bx, by, bw, bh, 255, 0, 0);
    gst_video_frame_unmap (&f);
  }
  return buf;
}

/* A textured frame (grey texture in every format). */
static GstBuffer *
textured_frame (GstVideoFormat fmt, gint w, gint h, gint pad)
{
  GstBuffer *buf = gt_frame_new (fmt, w, h, pad, NULL);
  GstVideoFrame f;
  gint x, y;

  gt_map (buf, fmt, w, h, &f, GST_MAP_WRITE);
  for (y = 0; y < h; y++)
    for (x = 0; x < w; x++) {
      guint8 v = gt_texture (1, x, y);

      gt_put (&f, x, y, v, v, v);
    }
  gst_video_frame_unmap (&f);
  return buf;
}

static void
assert_contains (const gchar * text, const gchar * want)
{
  if (!text || !strstr (text, want))
    fail_msg ("\"%s\" not in \"%s\"", want, text ? text : "(null)");
}

/* The centre of the index-th track meta (from its parameters). */
static void
track_at (GstBuffer * buf, guint index, gint * id, gint * x, gint * y)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, "track", index);
  GstStructure *s;

  assert_non_null (roi);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/track");
  assert_non_null (s);
  assert_true (gst_structure_get_int (s, "id", id));
  assert_true (gst_structure_get_int (s, "x", x));
  assert_true (gst_structure_get_int (s, "y", y));
}

/* ---- vehicleextract: odd sizes and strides ---- */

static void
test_extract_sizes (void **state)
{
  static const struct
  {
    GstVideoFormat fmt;
    gint w, h, pad;
    gint bx, by, bw, bh;        /* the red block */
    gint morph;                 /* morph-count */
    gint ex, ey, ew, eh;        /* the vehicle's box */
  } cases[] = {
    {GST_VIDEO_FORMAT_RGB, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 1},
    {GST_VIDEO_FORMAT_RGB, 1, 1, 0, 0, 0, 1, 1, 2, 0, 0, 1, 1},
    {GST_VIDEO_FORMAT_RGB, 7, 5, 0, 3, 2, 1, 1, 0, 3, 2, 1, 1},
    /* The closing: pixels outside the frame neither grow nor erode, so the
     * dilation that reached the top and bottom edges stays there. */
    {GST_VIDEO_FORMAT_RGB, 7, 5, 0, 3, 2, 1, 1, 2, 3, 0, 1, 5},
    {GST_VIDEO_FORMAT_BGRx, 7, 5, 0, 2, 1, 3, 3, 0, 2, 1, 3, 3},
    {GST_VIDEO_FORMAT_RGB, 3, 1000, 0, 1, 500, 1, 7, 0, 1, 500, 1, 7},
    {GST_VIDEO_FORMAT_RGB, 3, 1000, 0, 1, 500, 1, 7, 2, 0, 500, 3, 7},
    {GST_VIDEO_FORMAT_RGB, 37, 23, 0, 30, 15, 5, 4, 2, 30, 15, 7, 4},
    {GST_VIDEO_FORMAT_xBGR, 37, 23, 0, 0, 0, 2, 2, 2, 0, 0, 2, 2},
    {GST_VIDEO_FORMAT_RGB, 37, 23, BIG_PAD, 33, 19, 4, 4, 2, 33, 19, 4, 4},
    /* The gap of one pixel to the edge is closed. */
    {GST_VIDEO_FORMAT_RGBA, 37, 23, BIG_PAD, 1, 1, 3, 2, 2, 0, 0, 4, 3},
    {GST_VIDEO_FORMAT_RGBA, 37, 23, BIG_PAD, 10, 8, 3, 2, 2, 10, 8, 3, 2},
  };
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    gint w = cases[c].w, h = cases[c].h;
    /* The paper's bounds, W/10 .. W/3, leave nothing below 3 x 3: bounds
     * in pixels, the whole frame as the largest. */
    GstHarness *hs = gt_harness_new ("vehicleextract", cases[c].fmt, w, h,
        "min-width", 1, "min-height", 1, "max-width", w, "max-height", h,
        "morph-count", cases[c].morph, NULL);
    GstBuffer *out;
    GstVideoRegionOfInterestMeta *roi;
    gint k;

    for (k = 0; k < 3; k++) {
      /* Detection, then a frame without one: nothing is left over. */
      gboolean with = k != 1;

      out = gt_run (hs, grey_frame (cases[c].fmt, w, h, cases[c].pad,
              cases[c].bx, cases[c].by, with ? cases[c].bw : 0,
              cases[c].bh));
      assert_int_equal (gt_roi_count (out, "vehicle"), with ? 1 : 0);
      if (with) {
        roi = gt_roi (out, "vehicle", 0);
        assert_int_equal (roi->x, cases[c].ex);
        assert_int_equal (roi->y, cases[c].ey);
        assert_int_equal (roi->w, cases[c].ew);
        assert_int_equal (roi->h, cases[c].eh);
      }
      gst_buffer_unref (out);
    }
    gst_harness_teardown (hs);
  }
}

/* The default bounds on a frame too small for them: the caps are refused
 * at negotiation (the push is not-negotiated), and the element posts no
 * error of its own. */
static void
test_extract_tiny_defaults (void **state)
{
  static const gchar *const caps[] = {
    "video/x-raw,format=RGB,width=1,height=1,framerate=25/1",
    "video/x-raw,format=RGB,width=2,height=2,framerate=25/1",
    "video/x-raw,format=BGRx,width=2,height=1,framerate=25/1",
  };
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (caps); c++) {
    GstElement *e = gst_element_factory_make ("vehicleextract", NULL);
    gchar *text = NULL;

    assert_int_equal (gt_negotiate (e, caps[c], &text),
        GST_FLOW_NOT_NEGOTIATED);
    assert_null (text);
    gst_object_unref (e);
  }
}

/* Frame sizes an element cannot take are in its caps (issue 9): a
 * pipeline with one is refused at negotiation, a not-negotiated error of
 * the source's and none of the elements' (their set_info used to post an
 * error instead, and gst-launch-1.0 hung at times after it), and it stops
 * within a second.  The caps are set on a capsfilter after linking, so
 * that negotiation happens in the streaming thread; each case runs 50
 * times, since a hang would depend on timing.  Where gst_parse_launch
 * can see the sizes (a capsfilter written next to the element, as in a
 * gst-launch-1.0 line) the link itself fails. */
static void
test_refused_sizes (void **state)
{
  static const struct
  {
    const gchar *caps, *chain;
  } cases[] = {
    {"format=RGB,width=1,height=1", "vehicleextract name=ve"},
    {"format=RGB,width=2,height=40", "vehicleextract name=ve"},
    {"format=RGB,width=40,height=2", "vehicleextract name=ve"},
    {"format=RGB,width=11,height=40", "vehicleextract name=ve min-width=4"},
    {"format=RGB,width=40,height=40",
        "vehicleextract name=ve max-height=3 size-rule=paper"},
    {"format=GRAY8,width=15,height=40",
        "templatetrack name=tt template-size=16"},
    {"format=I420,width=40,height=15",
        "templatetrack name=tt template-size=16"},
    {"format=RGB,width=1,height=1",
        "vehicleextract name=ve ! templatetrack name=tt targets=0,0"},
    {"format=RGB,width=20,height=20",
        "vehicleextract name=ve ! templatetrack name=tt template-size=24"},
  };
  guint c, k;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    gchar *desc = g_strdup_printf ("videotestsrc name=src num-buffers=5 ! "
        "capsfilter name=cf ! %s ! fakesink", cases[c].chain);
    gchar *inline_desc = g_strdup_printf ("videotestsrc num-buffers=5 ! "
        "video/x-raw,%s ! %s ! fakesink", cases[c].caps, cases[c].chain);
    gchar *caps_str = g_strdup_printf ("video/x-raw,%s", cases[c].caps);
    GstCaps *caps = gst_caps_from_string (caps_str);
    GError *err = NULL;
    GstElement *p;

    for (k = 0; k < 50; k++) {
      GstElement *pipeline = gt_parse (desc), *cf;
      GtLaunch run;
      const GtError *e;

      cf = gst_bin_get_by_name (GST_BIN (pipeline), "cf");
      g_object_set (cf, "caps", caps, NULL);
      gst_object_unref (cf);
      gt_launch_pipeline (pipeline, 10000, 1000, &run);
      if (run.timed_out || run.eos || !run.stopped ||
          gt_launch_errors_from (&run, "ve") || gt_launch_errors_from (&run,
              "tt"))
        fail_msg ("%s (run %u): timed out %d, eos %d, stopped %d, first "
            "error from %s: %s", caps_str, k, run.timed_out, run.eos,
            run.stopped, run.errors->len ? gt_launch_error (&run, 0)->src :
            "-", run.errors->len ? gt_launch_error (&run, 0)->text : "-");
      e = gt_launch_error (&run, 0);
      assert_string_equal (e->src, "src");
      assert_int_equal (e->domain, GST_STREAM_ERROR);
      assert_contains (e->debug, "not-negotiated");
      gt_launch_clear (&run);
    }

    p = gst_parse_launch (inline_desc, &err);
    assert_non_null (err);
    assert_true (g_error_matches (err, GST_PARSE_ERROR,
            GST_PARSE_ERROR_LINK));
    g_clear_error (&err);
    if (p)
      gst_object_unref (p);

    gst_caps_unref (caps);
    g_free (caps_str);
    g_free (inline_desc);
    g_free (desc);
  }
}

static void
expect_range (const GstStructure * s, const gchar * field, gint lo, gint hi)
{
  const GValue *v = gst_structure_get_value (s, field);

  assert_non_null (v);
  assert_true (GST_VALUE_HOLDS_INT_RANGE (v));
  assert_int_equal (gst_value_get_int_range_min (v), lo);
  assert_int_equal (gst_value_get_int_range_max (v), hi);
}

/* The caps the size settings leave on both pads, exactly (the rule is
 * libtrack's: lt_extract_frame_limits, lt_tracker_frame_limits). */
static void
test_size_caps (void **state)
{
  static const struct
  {
    const gchar *factory, *props;
    gint w0, w1, h0, h1;
  } cases[] = {
    {"vehicleextract", "", 3, 65536, 3, 65536},
    {"vehicleextract", "min-width=5", 15, 65536, 3, 65536},
    {"vehicleextract", "max-height=2 size-rule=paper", 3, 65536, 1, 20},
    /* The vehicle rule's minimum is below the paper's: a max alone limits
     * nothing (set_info says when the frame's minimum exceeds it); with
     * metres, every bound is in pixels. */
    {"vehicleextract", "max-height=2", 3, 65536, 1, 65536},
    {"vehicleextract", "metres-per-pixel=0.1", 1, 65536, 1, 65536},
    {"vehicleextract", "min-width=5 size-rule=paper", 15, 65536, 3, 65536},
    {"vehicleextract", "min-width=1 max-width=1 min-height=2 max-height=7",
        1, 65536, 1, 65536},
    /* No size suits these: they limit nothing, set_info says why. */
    {"vehicleextract", "min-width=30 max-width=10", 1, 65536, 1, 65536},
    {"templatetrack", "", 1, 65536, 1, 65536},
    {"templatetrack", "template-size=16", 16, 65536, 16, 65536},
    {"templatetrack", "template-size=255", 255, 65536, 255, 65536},
  };
  guint c, i, k;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    gchar *desc = g_strdup_printf ("%s %s", cases[c].factory,
        cases[c].props);
    GstElement *e = gt_parse (desc);
    const gchar *const pads[2] = { "sink", "src" };

    for (i = 0; i < 2; i++) {
      GstPad *pad = gst_element_get_static_pad (e, pads[i]);
      GstCaps *caps = gst_pad_query_caps (pad, NULL);

      assert_true (gst_caps_get_size (caps) > 0);
      for (k = 0; k < gst_caps_get_size (caps); k++) {
        GstStructure *s = gst_caps_get_structure (caps, k);

        expect_range (s, "width", cases[c].w0, cases[c].w1);
        expect_range (s, "height", cases[c].h0, cases[c].h1);
      }
      gst_caps_unref (caps);
      gst_object_unref (pad);
    }
    gst_object_unref (e);
    g_free (desc);
  }
}

/* Colour is what vehicleextract finds vehicles by: grey and YUV caps are
 * not accepted. */
static void
test_extract_no_yuv (void **state)
{
  static const gchar *const caps[] = {
    "video/x-raw,format=GRAY8,width=64,height=48,framerate=25/1",
    "video/x-raw,format=I420,width=64,height=48,framerate=25/1",
    "video/x-raw,format=NV12,width=64,height=48,framerate=25/1",
  };
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (caps); c++) {
    GstElement *e = gst_element_factory_make ("vehicleextract", NULL);

    assert_int_equal (gt_negotiate (e, caps[c], NULL),
        GST_FLOW_NOT_NEGOTIATED);
    gst_object_unref (e);
  }
}

static void
test_extract_8k (void **state)
{
  const gint w = 7680, h = 4320;
  GstHarness *hs = gt_harness_new ("vehicleextract", GST_VIDEO_FORMAT_RGB, w, h,
      "min-width", 8, "min-height", 8, "max-width", 200, "max-height", 200,
      NULL);
  GstBuffer *out;
  GstVideoRegionOfInterestMeta *roi;

  (void) state;
  out = gt_run (hs, grey_frame (GST_VIDEO_FORMAT_RGB, w, h, 0, 7600, 4250, 80,
          70));
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  roi = gt_roi (out, "vehicle", 0);
  assert_int_equal (roi->x, 7600);
  assert_int_equal (roi->y, 4250);
  assert_int_equal (roi->w, 80);
  assert_int_equal (roi->h, 70);
  gst_buffer_unref (out);
  gst_harness_teardown (hs);
}

/* ---- templatetrack: odd sizes and strides ---- */

static void
test_track_sizes (void **state)
{
  static const GstVideoFormat fmts[] = {
    GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_I420,
    GST_VIDEO_FORMAT_NV12,
  };
  static const struct
  {
    gint w, h, pad, n, search;  /* n, search 0: the defaults */
    gint x, y;                  /* the target */
    gint kept;                  /* tracks on the second frame */
  } cases[] = {
    /* The template fills the frame: followed while its centre is in view
     * (before issue 11, touching the edge ended it on the second frame). */
    {1, 1, 0, 0, 0, 0, 0, 1},
    {7, 5, 0, 0, 0, 3, 2, 1},
    {3, 1000, 0, 0, 0, 1, 500, 1},
    /* Room around a smaller template: followed. */
    {7, 5, 0, 3, 2, 3, 2, 1},
    {3, 1000, 0, 1, 2, 1, 500, 1},
    {37, 23, 0, 0, 0, 18, 11, 1},
    {37, 23, BIG_PAD, 0, 0, 18, 11, 1},
    {37, 23, BIG_PAD, 5, 4, 33, 19, 1},
  };
  guint f, c;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (fmts); f++)
    for (c = 0; c < G_N_ELEMENTS (cases); c++) {
      gint w = cases[c].w, h = cases[c].h, id, x, y, k;
      gchar *targets = g_strdup_printf ("%d,%d", cases[c].x, cases[c].y);
      GstHarness *hs = gt_harness_new ("templatetrack", fmts[f], w, h,
          "targets", targets, "template-size", cases[c].n, "search-size",
          cases[c].search, NULL);
      GstBus *bus = gt_bus (hs->element);
      GstBuffer *out;

      out = gt_run (hs, textured_frame (fmts[f], w, h, cases[c].pad));
      assert_int_equal (gt_roi_count (out, "track"), 1);
      track_at (out, 0, &id, &x, &y);
      assert_int_equal (id, 1);
      assert_int_equal (x, cases[c].x);
      assert_int_equal (y, cases[c].y);
      gst_buffer_unref (out);
      for (k = 0; k < 2; k++) {
        out = gt_run (hs, textured_frame (fmts[f], w, h, cases[c].pad));
        assert_int_equal (gt_roi_count (out, "track"), cases[c].kept);
        if (cases[c].kept) {
          track_at (out, 0, &id, &x, &y);
          assert_int_equal (id, 1);
          assert_int_equal (x, cases[c].x);
          assert_int_equal (y, cases[c].y);
        }
        gst_buffer_unref (out);
      }
      assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING |
              GST_MESSAGE_ERROR, NULL), 0);
      gst_object_unref (bus);
      gst_harness_teardown (hs);
      g_free (targets);
    }
}

/* Where no template fits: a template larger than the frame is refused at
 * negotiation with an error; a target nearer the edge than half its
 * template is taken with its template cut inside the frame (before issue
 * 11: refused with a warning). */
static void
test_track_no_fit (void **state)
{
  GstElement *e = gst_element_factory_make ("templatetrack", NULL);
  GstHarness *hs;
  GstBus *bus;
  GstBuffer *out;
  gchar *text = NULL;

  (void) state;
  g_object_set (e, "template-size", 2, NULL);
  assert_int_equal (gt_negotiate (e, "video/x-raw,format=GRAY8,width=1,"
          "height=1,framerate=25/1", &text), GST_FLOW_NOT_NEGOTIATED);
  assert_null (text);
  gst_object_unref (e);

  text = NULL;
  hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_NV12, 37, 23,
      "targets", "1,1;18,11;36,22", NULL);
  bus = gt_bus (hs->element);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_NV12, 37, 23, 0));
  assert_int_equal (gt_roi_count (out, "track"), 3);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, &text), 0);
  g_free (text);
  gst_object_unref (bus);
  gst_harness_teardown (hs);
}

static void
test_track_8k (void **state)
{
  static const GstVideoFormat fmts[] = {
    GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_NV12,
  };
  const gint w = 7680, h = 4320;
  guint f;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (fmts); f++) {
    /* The default search, w / 10, is slow here: a small window. */
    GstHarness *hs = gt_harness_new ("templatetrack", fmts[f], w, h,
        "targets", "7000,4000;100,100", "template-size", 16, "search-size",
        8, NULL);
    GstBuffer *in = textured_frame (fmts[f], w, h, 0), *out;
    gint id, x, y;

    out = gt_run (hs, gst_buffer_ref (in));
    assert_int_equal (gt_roi_count (out, "track"), 2);
    gst_buffer_unref (out);
    out = gt_run (hs, in);
    assert_int_equal (gt_roi_count (out, "track"), 2);
    track_at (out, 0, &id, &x, &y);
    assert_int_equal (id, 1);
    assert_int_equal (x, 7000);
    assert_int_equal (y, 4000);
    track_at (out, 1, &id, &x, &y);
    assert_int_equal (id, 2);
    assert_int_equal (x, 100);
    assert_int_equal (y, 100);
    gst_buffer_unref (out);
    gst_harness_teardown (hs);
  }
}

/* ---- upstream ROI metadata ---- */

static GstVideoRegionOfInterestMeta *
add_roi (GstBuffer * buf, const gchar * type, guint x, guint y, guint w,
    guint h, gint id)
{
  GstVideoRegionOfInterestMeta *m =
      gst_buffer_add_video_region_of_interest_meta (buf, type, x, y, w, h);

  m->id = id;
  return m;
}

static void
add_vehicle (GstBuffer * buf, guint x, guint y, guint w, guint h, gdouble cx,
    gdouble cy)
{
  GstVideoRegionOfInterestMeta *m = add_roi (buf, "vehicle", x, y, w, h, 0);

  gst_video_region_of_interest_meta_add_param (m,
      gst_structure_new ("libtrack/vehicle", "cx", G_TYPE_DOUBLE, cx, "cy",
          G_TYPE_DOUBLE, cy, "area", G_TYPE_INT, (gint) (w * h), NULL));
}

/* Metas that are no vehicle in a 96x64 frame: all skipped. */
static void
add_bad_vehicles (GstBuffer * buf)
{
  /* Outside the frame, or reaching past its edges. */
  add_vehicle (buf, 200, 200, 10, 10, 205, 205);
  add_vehicle (buf, 90, 30, 10, 10, 95, 35);
  add_vehicle (buf, 40, 60, 10, 10, 45, 65);
  add_vehicle (buf, G_MAXUINT - 4, 30, 10, 10, 40, 35);
  add_vehicle (buf, 30, G_MAXUINT - 4, 10, 10, 35, 40);
  /* Huge and empty sizes. */
  add_vehicle (buf, 10, 10, G_MAXUINT, G_MAXUINT, 40, 30);
  add_vehicle (buf, 10, 10, G_MAXUINT, 5, 40, 12);
  add_vehicle (buf, 40, 30, 0, 0, 40, 30);
  add_vehicle (buf, 40, 30, 0, 10, 40, 35);
  /* Touching an edge. */
  add_vehicle (buf, 0, 20, 10, 10, 5, 25);
}

/* Of add_bad_vehicles' metas, those partly in view: clipped to the frame
 * and tracked (before issue 11 none was taken), the others ignored. */
#define PARTLY_IN_VIEW 3

static void
test_auto_bad_boxes (void **state)
{
  GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 96,
      64, "mode", 1, NULL);
  GstBus *bus = gt_bus (hs->element);
  GstBuffer *in, *out;
  gint k;

  (void) state;
  for (k = 0; k < 3; k++) {
    in = textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0);
    add_bad_vehicles (in);
    out = gt_run (hs, in);
    assert_int_equal (gt_roi_count (out, "track"), PARTLY_IN_VIEW);
    /* Upstream metas are kept. */
    assert_int_equal (gt_roi_count (out, "vehicle"), 10);
    gst_buffer_unref (out);
  }
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING |
          GST_MESSAGE_ERROR, NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (hs);
}

/* A vehicle without its parameters, with parameters of the wrong types or
 * a centre of gravity outside its box (NaN included): its box's centre. */
static void
test_auto_bad_params (void **state)
{
  static const gchar *const params[] = {
    NULL,
    "libtrack/vehicle, cx=(string)a, cy=(string)b, area=(string)c",
    "libtrack/vehicle, cx=(int)40, cy=(int)30, area=(double)1.5",
    "libtrack/vehicle, cx=(double)500.0, cy=(double)-3.0, area=(int)-7",
    "libtrack/vehicle, area=(int)2147483647",
    "libtrack/other, cx=(double)44.0, cy=(double)33.0",
  };
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (params) + 1; c++) {
    GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 96,
        64, "mode", 1, NULL);
    GstBuffer *in = textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0), *out;
    GstVideoRegionOfInterestMeta *m;
    gint id, x, y;

    /* Box 36..45 x 26..35: centre (40.5, 30.5), rounded to (41, 31). */
    m = add_roi (in, "vehicle", 36, 26, 10, 10, 0);
    if (c < G_N_ELEMENTS (params) && params[c])
      gst_video_region_of_interest_meta_add_param (m,
          gst_structure_from_string (params[c], NULL));
    else if (c == G_N_ELEMENTS (params))
      gst_video_region_of_interest_meta_add_param (m,
          gst_structure_new ("libtrack/vehicle", "cx", G_TYPE_DOUBLE, (gdouble) NAN,
              "cy", G_TYPE_DOUBLE, (gdouble) NAN, NULL));
    out = gt_run (hs, in);
    assert_int_equal (gt_roi_count (out, "track"), 1);
    track_at (out, 0, &id, &x, &y);
    assert_int_equal (id, 1);
    assert_int_equal (x, 41);
    assert_int_equal (y, 31);
    gst_buffer_unref (out);
    gst_harness_teardown (hs);
  }
}

/* 5000 vehicles on one buffer, good and bad mixed: never more tracks than
 * max-targets, and the ids stay distinct. */
static void
test_auto_thousands (void **state)
{
  const gint max_targets = 7;
  GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 320,
      240, "mode", 1, "max-targets", max_targets, NULL);
  guint32 seed = 12345;
  gint k, i, j;

  (void) state;
  for (k = 0; k < 4; k++) {
    GstBuffer *in = textured_frame (GST_VIDEO_FORMAT_GRAY8, 320, 240, 0);
    GstBuffer *out;
    gint ids[16], n;

    for (i = 0; i < 5000; i++) {
      guint x, y, w, hh;

      seed = seed * 1103515245u + 12345u;
      x = (seed >> 8) % 400;
      seed = seed * 1103515245u + 12345u;
      y = (seed >> 8) % 300;
      w = 1 + i % 40;
      hh = 1 + i % 23;
      if (i % 5 == 0)
        add_roi (in, "vehicle", x, y, i % 10 ? w : G_MAXUINT, hh, i);
      else
        add_vehicle (in, x, y, w, hh, x + (w - 1) / 2.0, y + (hh - 1) / 2.0);
    }
    out = gt_run (hs, in);
    n = (gint) gt_roi_count (out, "track");
    /* Plenty fit: the slots fill on the first frame and stay full. */
    assert_int_equal (n, max_targets);
    assert_int_equal (gt_roi_count (out, "vehicle"), 5000);
    for (i = 0; i < n; i++) {
      gint x, y;

      track_at (out, (guint) i, &ids[i], &x, &y);
      assert_true (x >= 0 && x < 320 && y >= 0 && y < 240);
      for (j = 0; j < i; j++)
        assert_true (ids[i] != ids[j]);
    }
    gst_buffer_unref (out);
  }
  gst_harness_teardown (hs);
}

/* A buffer of 96x64 GRAY8 with bad track metas; with_good: also a track
 * meta, id 3, whose parameters have the wrong types (so its box counts). */
static GstBuffer *
bad_tracks (gint k, gboolean with_good)
{
  GstBuffer *in = gst_buffer_new_allocate (NULL, 96 * 64, NULL);
  GstVideoRegionOfInterestMeta *m;
  gint i;

  GST_BUFFER_PTS (in) = (GstClockTime) k * 40 * GST_MSECOND;
  /* Negative ids: ignored, though the smallest. */
  add_roi (in, "track", G_MAXUINT - 10, 0, G_MAXUINT, G_MAXUINT, -5);
  m = add_roi (in, "track", 90, 60, 16, 16, 0);
  gst_video_region_of_interest_meta_add_param (m,
      gst_structure_new ("libtrack/track", "id", G_TYPE_INT, -1, "x",
          G_TYPE_INT, 95, "y", G_TYPE_INT, 63, "score", G_TYPE_DOUBLE, 0.0,
          NULL));
  if (with_good) {
    m = add_roi (in, "track", 10, 10, 16, 16, 3);
    gst_video_region_of_interest_meta_add_param (m,
        gst_structure_from_string ("libtrack/track, id=(string)x, "
            "x=(double)1.0", NULL));
  }
  /* Thousands, far outside the frame (right of it and above). */
  for (i = 0; i < 2000; i++) {
    m = add_roi (in, "track", 1000000 + (guint) i, 1000000, 0, 0, 100 + i);
    gst_video_region_of_interest_meta_add_param (m,
        gst_structure_new ("libtrack/track", "id", G_TYPE_INT, 100 + i,
            "x", G_TYPE_INT, G_MAXINT, "y", G_TYPE_INT, G_MININT, "score",
            G_TYPE_DOUBLE, (gdouble) NAN, NULL));
  }
  /* Not tracks: ignored. */
  add_vehicle (in, 0, 0, 96, 64, 1.0, 1.0);
  return in;
}

/* Track metas into a dry-run pantiltsink: negative ids ignored, a box for
 * a meta with bad parameters, positions far outside the frame followed
 * within the limits; one row per command, exactly, and no warning. */
static void
test_pantilt_bad_tracks (void **state)
{
  gchar *log = gt_path ("badinput-pantilt.csv");
  GstElement *e = gst_element_factory_make ("pantiltsink", NULL);
  GstHarness *hs;
  GstBus *bus;
  gchar **lines;
  gint k, row;

  (void) state;
  g_object_set (e, "device", "dry-run", "log-location", log, "pan-max", 12.0,
      "tilt-min", -7.0, NULL);
  bus = gt_bus (e);
  hs = gst_harness_new_with_element (e, "sink", NULL);
  gst_object_unref (e);
  gst_harness_set_src_caps_str (hs, "video/x-raw,format=GRAY8,width=96,"
      "height=64,framerate=25/1");
  /* Frames 1..12: id 3 at its box's centre (17.5, 17.5), left of and above
   * the centre (47.5, 31.5); 13..28: id 100 at (G_MAXINT, G_MININT). */
  for (k = 1; k <= 28; k++)
    assert_int_equal (gst_harness_push (hs, bad_tracks (k, k <= 12)),
        GST_FLOW_OK);
  gst_harness_teardown (hs);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING |
          GST_MESSAGE_ERROR, NULL), 0);
  gst_bus_set_flushing (bus, TRUE);
  gst_object_unref (bus);

  lines = gt_read_lines (log);
  /* Header, start, 10 + 13 moves, stop.  The angles stop at the pulse
   * range too (-50 degrees is 1000 us), and a position outside the frame
   * is taken at the frame's edge (95, 0). */
  assert_int_equal (g_strv_length (lines), 26);
  assert_string_equal (lines[0], "frame,event,target_id,err_x,err_y,pan,"
      "tilt,pan_us,tilt_us,result");
  assert_string_equal (lines[1], "0,start,,,,0.000,0.000,1500.00,1500.00,0");
  row = 2;
  for (k = 1; k <= 25; k++) {
    gint pan = k <= 12 ? MAX (-5 * k, -50) : MIN (-50 + 5 * (k - 12), 12);
    gint tilt = MAX (-5 * k, -7);
    gchar *want;

    if (k == 11 || k == 12)
      continue;                 /* at both limits: no command */
    if (k <= 12)
      want = g_strdup_printf ("%d,track,3,-30.0,-14.0,%d.000,%d.000,"
          "%d.00,%d.00,0", k, pan, tilt, 1500 + 10 * pan, 1500 + 10 * tilt);
    else
      want = g_strdup_printf ("%d,track,100,47.5,-31.5,%d.000,%d.000,"
          "%d.00,%d.00,0", k, pan, tilt, 1500 + 10 * pan, 1500 + 10 * tilt);
    assert_string_equal (lines[row], want);
    g_free (want);
    row++;
  }
  assert_string_equal (lines[row], "28,stop,,,,0.000,0.000,1500.00,1500.00,"
      "0");
  g_strfreev (lines);
  g_unlink (log);
  g_free (log);
}

/* ---- navigation clicks outside the picture ---- */

static void
click (GstHarness * hs, gint button, gdouble x, gdouble y)
{
  gst_harness_push_upstream_event (hs,
      gst_navigation_event_new_mouse_button_press (button, x, y,
          GST_NAVIGATION_MODIFIER_NONE));
}

/* Left clicks outside the picture add nothing; right clicks at points that
 * are no pixel coordinates at all (NaN, infinite, beyond gint) remove
 * nothing (a right click at a real point removes the nearest track). */
static void
test_clicks_outside (void **state)
{
  static const gdouble outside[][2] = {
    {-1.0, 10.0}, {10.0, -0.5}, {96.0, 10.0}, {10.0, 64.0},
    {1e300, 10.0}, {10.0, -1e300}, {(gdouble) NAN, 10.0},
    {10.0, (gdouble) NAN}, {(gdouble) INFINITY, 10.0},
    {-(gdouble) INFINITY, -(gdouble) INFINITY}, {2147483648.0, 10.0},
    {-2147483649.0, 10.0},
  };
  static const gdouble nowhere[][2] = {
    {1e300, 10.0}, {10.0, -1e300}, {(gdouble) NAN, 10.0},
    {10.0, (gdouble) NAN}, {(gdouble) INFINITY, 10.0},
    {-(gdouble) INFINITY, -(gdouble) INFINITY}, {2147483648.0, 10.0},
    {-2147483649.0, 10.0},
  };
  GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 96,
      64, NULL);
  GstBus *bus = gt_bus (hs->element);
  GstBuffer *out;
  gint id, x, y;
  guint i;

  (void) state;
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
  gst_buffer_unref (out);
  for (i = 0; i < G_N_ELEMENTS (outside); i++)
    click (hs, 1, outside[i][0], outside[i][1]);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
  assert_int_equal (gt_roi_count (out, "track"), 0);
  gst_buffer_unref (out);
  /* A click inside still works, and its id is the first. */
  click (hs, 1, 48.5, 32.5);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  gst_buffer_unref (out);
  for (i = 0; i < G_N_ELEMENTS (nowhere); i++)
    click (hs, 3, nowhere[i][0], nowhere[i][1]);
  for (i = 0; i < G_N_ELEMENTS (outside); i++)
    click (hs, 1, outside[i][0], outside[i][1]);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  track_at (out, 0, &id, &x, &y);
  assert_int_equal (id, 1);
  assert_int_equal (x, 48);
  assert_int_equal (y, 32);
  gst_buffer_unref (out);
  /* A right click just outside is a point: the nearest track goes. */
  click (hs, 3, -3.0, 70.0);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
  assert_int_equal (gt_roi_count (out, "track"), 0);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING |
          GST_MESSAGE_ERROR, NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (hs);
}

/* ---- malformed targets strings ---- */

static void
test_targets_strings (void **state)
{
  static const struct
  {
    const gchar *targets;
    gint warnings, tracks;
  } cases[] = {
    {"", 0, 0},
    {";", 0, 0},
    {"1,", 1, 0},
    {"a,b", 1, 0},
    {"1,2,3", 1, 0},
    {"99999999999,1", 1, 0},
    {"-5,-5", 1, 0},
    {"1.5,2", 1, 0},
    /* The good ones among them are still added, in order. */
    {"1,;40,30;a,b;1,2,3;99999999999,1;-5,-5;1.5,2;60,20", 6, 2},
  };
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 96,
        64, "targets", cases[c].targets, NULL);
    GstBus *bus = gt_bus (hs->element);
    GstBuffer *out;
    gint k, w0 = gt_warnings ();

    for (k = 0; k < 2; k++) {
      out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0));
      assert_int_equal (gt_roi_count (out, "track"), cases[c].tracks);
      if (cases[c].tracks == 2) {
        gint id, x, y;

        track_at (out, 0, &id, &x, &y);
        assert_int_equal (id, 1);
        assert_int_equal (x, 40);
        assert_int_equal (y, 30);
        track_at (out, 1, &id, &x, &y);
        assert_int_equal (id, 2);
        assert_int_equal (x, 60);
        assert_int_equal (y, 20);
      }
      gst_buffer_unref (out);
    }
    assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, NULL),
        cases[c].warnings);
    assert_int_equal (gt_count_messages (bus, GST_MESSAGE_ERROR, NULL), 0);
    assert_int_equal (gt_warnings (), w0);
    gst_object_unref (bus);
    gst_harness_teardown (hs);
  }
}

/* ---- properties out of range ---- */

static void
test_property_ranges (void **state)
{
  GstElement *ve = gst_element_factory_make ("vehicleextract", NULL);
  GstElement *tt = gst_element_factory_make ("templatetrack", NULL);
  GstElement *pt = gst_element_factory_make ("pantiltsink", NULL);
  gint w0 = gt_warnings (), v;
  gdouble d;

  (void) state;
  g_object_set (ve, "saturation-threshold", -0.5, NULL);
  g_object_set (ve, "morph-size", 256, NULL);
  g_object_set (ve, "morph-size", 4, NULL);     /* even: the element's own */
  g_object_set (ve, "morph-count", -1, NULL);
  g_object_set (ve, "min-width", -1, NULL);
  g_object_set (ve, "max-height", G_MAXINT, NULL);
  g_object_set (ve, "max-detections", 0, NULL);
  assert_int_equal (gt_warnings (), w0 + 7);
  g_object_get (ve, "morph-size", &v, NULL);
  assert_int_equal (v, 3);
  g_object_get (ve, "morph-count", &v, NULL);
  assert_int_equal (v, 2);
  g_object_get (ve, "min-width", &v, NULL);
  assert_int_equal (v, 0);
  g_object_get (ve, "max-height", &v, NULL);
  assert_int_equal (v, 0);
  g_object_get (ve, "max-detections", &v, NULL);
  assert_int_equal (v, 256);
  g_object_get (ve, "saturation-threshold", &d, NULL);
  assert_true (d >= 0.0);

  w0 = gt_warnings ();
  g_object_set (tt, "alpha", (gdouble) NAN, NULL);
  g_object_set (tt, "max-score", -1.0, NULL);
  g_object_set (tt, "template-size", -3, NULL);
  g_object_set (tt, "search-size", 65537, NULL);
  g_object_set (tt, "max-targets", 4097, NULL);
  assert_int_equal (gt_warnings (), w0 + 5);
  g_object_get (tt, "alpha", &d, NULL);
  assert_true (d == 0.025);
  g_object_get (tt, "max-score", &d, NULL);
  assert_true (d == 0.0);
  g_object_get (tt, "template-size", &v, NULL);
  assert_int_equal (v, 0);
  g_object_get (tt, "search-size", &v, NULL);
  assert_int_equal (v, 0);
  g_object_get (tt, "max-targets", &v, NULL);
  assert_int_equal (v, 64);

  w0 = gt_warnings ();
  g_object_set (pt, "deadband", -1.0, NULL);
  g_object_set (pt, "step", 0.0, NULL);
  g_object_set (pt, "pan-min", 1.0, NULL);
  g_object_set (pt, "pan-max", 181.0, NULL);
  g_object_set (pt, "tilt-min", -180.5, NULL);
  assert_int_equal (gt_warnings (), w0 + 5);
  g_object_get (pt, "deadband", &d, NULL);
  assert_true (d == 0.0);
  g_object_get (pt, "pan-min", &d, NULL);
  assert_true (d == -50.0);
  g_object_get (pt, "pan-max", &d, NULL);
  assert_true (d == 50.0);
  g_object_get (pt, "tilt-min", &d, NULL);
  assert_true (d == -45.0);

  gst_object_unref (ve);
  gst_object_unref (tt);
  gst_object_unref (pt);
}

/* ---- caps renegotiation with active tracks ---- */

static void
test_renegotiate_size (void **state)
{
  gchar *path = gt_path ("badinput-tracks.txt");
  gchar *stats = gt_path ("badinput-stats.csv");
  GstHarness *hs = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_RGB, 160,
      120, "targets", "80,60;40,30", "tracks-location", path,
      "stats-location", stats, NULL);
  GstBus *bus = gt_bus (hs->element);
  GstBuffer *out;
  gchar **lines;
  gint id, x, y;

  (void) state;
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_RGB, 160, 120, 0));
  assert_int_equal (gt_roi_count (out, "track"), 2);
  gst_buffer_unref (out);
  /* Smaller: no track refers to the old size. */
  gst_harness_set_src_caps_str (hs, "video/x-raw,format=NV12,width=37,"
      "height=23,framerate=25/1");
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_NV12, 37, 23, BIG_PAD));
  assert_int_equal (gt_roi_count (out, "track"), 0);
  gst_buffer_unref (out);
  g_signal_emit_by_name (hs->element, "add-target", 18, 11, &id);
  assert_int_equal (id, 3);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_NV12, 37, 23, BIG_PAD));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  track_at (out, 0, &id, &x, &y);
  assert_int_equal (id, 3);
  assert_int_equal (x, 18);
  assert_int_equal (y, 11);
  gst_buffer_unref (out);
  /* Larger again, with a track active: reset again; a point of the old
   * size is not refused now. */
  gst_harness_set_src_caps_str (hs, "video/x-raw,format=GRAY8,width=320,"
      "height=240,framerate=25/1");
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 320, 240, 0));
  assert_int_equal (gt_roi_count (out, "track"), 0);
  gst_buffer_unref (out);
  g_signal_emit_by_name (hs->element, "add-target", 300, 200, &id);
  assert_int_equal (id, 4);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_GRAY8, 320, 240, 0));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  gst_buffer_unref (out);
  /* Packed RGB again, larger than the first: its grey copy is of the new
   * size, and the track at (300, 200) is reset with the rest. */
  gst_harness_set_src_caps_str (hs, "video/x-raw,format=BGRA,width=641,"
      "height=479,framerate=25/1");
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_BGRA, 641, 479, BIG_PAD));
  assert_int_equal (gt_roi_count (out, "track"), 0);
  gst_buffer_unref (out);
  g_signal_emit_by_name (hs->element, "add-target", 600, 450, &id);
  assert_int_equal (id, 5);
  out = gt_run (hs, textured_frame (GST_VIDEO_FORMAT_BGRA, 641, 479, BIG_PAD));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  track_at (out, 0, &id, &x, &y);
  assert_int_equal (id, 5);
  assert_int_equal (x, 600);
  assert_int_equal (y, 450);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING |
          GST_MESSAGE_ERROR, NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (hs);

  /* The file goes on across the sizes: frames 1, 3, 5 and 7. */
  lines = gt_read_lines (path);
  assert_int_equal (g_strv_length (lines), 5);
  assert_string_equal (lines[0], "1,1,72,52,16,16,1.000,-1,-1,-1");
  assert_string_equal (lines[1], "1,2,32,22,16,16,1.000,-1,-1,-1");
  assert_string_equal (lines[2], "3,3,10,3,16,16,1.000,-1,-1,-1");
  assert_string_equal (lines[3], "5,4,292,192,16,16,1.000,-1,-1,-1");
  assert_string_equal (lines[4], "7,5,592,442,16,16,1.000,-1,-1,-1");
  g_strfreev (lines);
  /* A row for every frame; the tracks reset are counted as ended (the
   * flow and origin-destination counts close them), 4 of the 5.  Since
   * issue 11 a track that starts or ends farther than search / 2 from
   * every edge has an unknown path (the last column): only the one at
   * (300, 200) of 320x240, its box 12 columns from the east edge, is a
   * trip, E -> E. */
  {
    static const gchar *const want[] = {
      "1,,2,2,0.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
      "2,,0,2,3000.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,2",
      "3,,1,3,1500.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,2",
      "4,,0,3,1500.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,3",
      "5,,1,4,1125.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,3",
      "6,,0,4,1200.000,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,3",
      "7,,1,5,1000.000,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,3",
    };

    lines = gt_read_lines (stats);
    assert_int_equal (g_strv_length (lines), 8);
    assert_true (g_str_has_prefix (lines[0], "frame,pts,in_view,total,"));
    for (x = 1; x <= 7; x++)
      assert_string_equal (lines[x], want[x - 1]);
  }
  g_strfreev (lines);
  g_unlink (stats);
  g_free (stats);
  g_unlink (path);
  g_free (path);
}

static void
test_no_glib_criticals (void **state)
{
  (void) state;
  assert_int_equal (gt_criticals (), 0);
}

int
main (void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test (test_extract_sizes),
    cmocka_unit_test (test_extract_tiny_defaults),
    cmocka_unit_test (test_refused_sizes),
    cmocka_unit_test (test_size_caps),
    cmocka_unit_test (test_extract_no_yuv),
    cmocka_unit_test (test_extract_8k),
    cmocka_unit_test (test_track_sizes),
    cmocka_unit_test (test_track_no_fit),
    cmocka_unit_test (test_track_8k),
    cmocka_unit_test (test_auto_bad_boxes),
    cmocka_unit_test (test_auto_bad_params),
    cmocka_unit_test (test_auto_thousands),
    cmocka_unit_test (test_pantilt_bad_tracks),
    cmocka_unit_test (test_clicks_outside),
    cmocka_unit_test (test_targets_strings),
    cmocka_unit_test (test_property_ranges),
    cmocka_unit_test (test_renegotiate_size),
    cmocka_unit_test (test_no_glib_criticals),
  };

  gt_init ("templatetrack");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
