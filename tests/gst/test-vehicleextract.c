/* Element tests of vehicleextract: real buffers of every format, odd sizes
 * and padded strides through GstHarness; ROI metadata, stage images and bus
 * messages read back with exact values; properties and their ranges. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "gst-test.h"

#define GREY 128
/* size-rule's values (GstVehicleExtractSizeRule). */
#define RULE_VEHICLE 0
#define RULE_PAPER 1

/* A frame of grey (v, v, v) with a w x h rectangle of colour rgb at (x, y). */
static GstBuffer *
frame_with_rect (GstVideoFormat fmt, gint width, gint height, gint pad,
    gint x, gint y, gint w, gint h, const guint8 rgb[3])
{
  GstBuffer *buf = gt_frame_new (fmt, width, height, pad, NULL);
  GstVideoFrame f;

  gt_map (buf, fmt, width, height, &f, GST_MAP_WRITE);
  gt_fill (&f, 0, 0, width, height, GREY, GREY, GREY);
  gt_fill (&f, x, y, w, h, rgb[0], rgb[1], rgb[2]);
  gst_video_frame_unmap (&f);
  return buf;
}

static void
assert_vehicle (GstBuffer *buf, guint index, guint x, guint y, guint w,
    guint h, gdouble cx, gdouble cy, gint area)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, "vehicle", index);
  GstStructure *s;
  gdouble vcx, vcy;
  gint varea;

  assert_non_null (roi);
  assert_int_equal (roi->x, x);
  assert_int_equal (roi->y, y);
  assert_int_equal (roi->w, w);
  assert_int_equal (roi->h, h);
  assert_int_equal (roi->id, index);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/vehicle");
  assert_non_null (s);
  assert_true (gst_structure_get_double (s, "cx", &vcx));
  assert_true (gst_structure_get_double (s, "cy", &vcy));
  assert_true (gst_structure_get_int (s, "area", &varea));
  assert_true (vcx == cx);
  assert_true (vcy == cy);
  assert_int_equal (varea, area);
}

/* ---- properties ---- */

static void
test_property_docs_and_defaults (void **state)
{
  GstElement *e = gst_element_factory_make ("vehicleextract", NULL);
  lt_extract_config cfg;
  GParamSpec **specs;
  guint n, i, own = 0;
  gdouble t;
  gint size, count, minw, minh, maxw, maxh, maxd, show, rule;
  gdouble mpp;
  gboolean post, qos;

  (void) state;
  assert_non_null (e);
  /* Every property of the element documents itself. */
  specs = g_object_class_list_properties (G_OBJECT_GET_CLASS (e), &n);
  for (i = 0; i < n; i++) {
    if (specs[i]->owner_type != G_OBJECT_TYPE (e))
      continue;
    own++;
    assert_true (strlen (g_param_spec_get_blurb (specs[i])) > 10);
    assert_true (strlen (g_param_spec_get_nick (specs[i])) > 2);
    assert_true (specs[i]->flags & G_PARAM_READWRITE);
  }
  g_free (specs);
  assert_int_equal (own, 13);
  /* Every frame is analysed, late or not. */
  g_object_get (e, "qos", &qos, NULL);
  assert_false (qos);

  /* The defaults are libtrack's, the paper's values, but for the size
   * rule: vehicle sizes, the pixel's ground size not known. */
  lt_extract_config_init (&cfg, 640, 480);
  g_object_get (e, "saturation-threshold", &t, "morph-size", &size,
      "morph-count", &count, "min-width", &minw, "min-height", &minh,
      "max-width", &maxw, "max-height", &maxh, "max-detections", &maxd,
      "show", &show, "post-messages", &post, "size-rule", &rule,
      "metres-per-pixel", &mpp, NULL);
  assert_int_equal (rule, RULE_VEHICLE);
  assert_true (mpp == 0.0);
  assert_true (t == cfg.saturation_threshold);
  assert_true (t == 0.2);
  assert_int_equal (size, cfg.morph_size);
  assert_int_equal (count, cfg.morph_count);
  assert_int_equal (minw, 0);
  assert_int_equal (minh, 0);
  assert_int_equal (maxw, 0);
  assert_int_equal (maxh, 0);
  assert_int_equal (maxd, cfg.max_detections);
  assert_int_equal (show, 0);
  assert_false (post);
  gst_object_unref (e);
}

static void
test_property_ranges (void **state)
{
  GstElement *e = gst_element_factory_make ("vehicleextract", NULL);
  GParamSpecDouble *pd;
  GParamSpecInt *pi;
  gint w0, v;
  gdouble t;

  (void) state;
  pd = G_PARAM_SPEC_DOUBLE (g_object_class_find_property
      (G_OBJECT_GET_CLASS (e), "saturation-threshold"));
  assert_true (pd->minimum == 0.0 && pd->maximum == 1.0);
  pi = G_PARAM_SPEC_INT (g_object_class_find_property
      (G_OBJECT_GET_CLASS (e), "morph-size"));
  assert_int_equal (pi->minimum, 1);
  pi = G_PARAM_SPEC_INT (g_object_class_find_property
      (G_OBJECT_GET_CLASS (e), "max-detections"));
  assert_int_equal (pi->minimum, 1);

  g_object_set (e, "saturation-threshold", 0.35, NULL);
  w0 = gt_warnings ();
  g_object_set (e, "saturation-threshold", 1.5, NULL);
  assert_int_equal (gt_warnings (), w0 + 1);
  g_object_get (e, "saturation-threshold", &t, NULL);
  assert_true (t == 0.35);

  g_object_set (e, "min-width", -1, NULL);
  assert_int_equal (gt_warnings (), w0 + 2);
  g_object_get (e, "min-width", &v, NULL);
  assert_int_equal (v, 0);

  g_object_set (e, "max-detections", 0, NULL);
  assert_int_equal (gt_warnings (), w0 + 3);
  g_object_get (e, "max-detections", &v, NULL);
  assert_int_equal (v, 256);

  /* An even element has no centre: refused with a warning. */
  g_object_set (e, "morph-size", 4, NULL);
  assert_int_equal (gt_warnings (), w0 + 4);
  assert_non_null (strstr (gt_last_warning (), "odd"));
  g_object_get (e, "morph-size", &v, NULL);
  assert_int_equal (v, 3);
  g_object_set (e, "morph-size", 5, NULL);
  g_object_get (e, "morph-size", &v, NULL);
  assert_int_equal (v, 5);
  assert_int_equal (gt_warnings (), w0 + 4);

  gst_util_set_object_arg (G_OBJECT (e), "show", "components");
  g_object_get (e, "show", &v, NULL);
  assert_int_equal (v, 4);
  assert_int_equal (gt_criticals (), 0);
  gst_object_unref (e);
}

/* ---- detection on every format, size and stride ---- */

typedef struct
{
  gint width, height, pad;
  gint x, y, w, h;
  gdouble cx, cy;
} Case;

static void
test_one_vehicle_every_format (void **state)
{
  static const guint8 red[3] = { 220, 30, 40 };
  /* 64x48: the default bounds are 7..21 x 5..16.  33x17: 4..11 x 2..5, and
   * RGB/BGR rows of 99 bytes pad to 100 by default; pad 13 adds a
   * GstVideoMeta with longer rows.  The padding holds saturated red. */
  static const Case cases[] = {
    {64, 48, 0, 20, 10, 12, 9, 25.5, 14.0},
    {33, 17, 0, 13, 6, 7, 4, 16.0, 7.5},
    {33, 17, 13, 13, 6, 7, 4, 16.0, 7.5},
    {33, 17, 13, 0, 0, 5, 3, 2.0, 1.0},     /* at the corner */
    {33, 17, 7, 28, 14, 5, 3, 30.0, 15.0},  /* at the other corner */
  };
  guint f, c;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (gt_rgb_formats); f++) {
    for (c = 0; c < G_N_ELEMENTS (cases); c++) {
      const Case *k = &cases[c];
      GstHarness *h = gt_harness_new ("vehicleextract", gt_rgb_formats[f],
          k->width, k->height, NULL);
      GstBuffer *in = frame_with_rect (gt_rgb_formats[f], k->width,
          k->height, k->pad, k->x, k->y, k->w, k->h, red);
      GstBuffer *ref = gst_buffer_copy_deep (in);
      GstBuffer *out;
      GstMapInfo m1, m2;

      assert_int_equal (gst_harness_push (h, in), GST_FLOW_OK);
      out = gst_harness_pull (h);
      assert_non_null (out);
      assert_int_equal (gt_roi_count (out, "vehicle"), 1);
      assert_vehicle (out, 0, k->x, k->y, k->w, k->h, k->cx, k->cy,
          k->w * k->h);
      /* show=none leaves every byte alone, padding included. */
      gst_buffer_map (out, &m1, GST_MAP_READ);
      gst_buffer_map (ref, &m2, GST_MAP_READ);
      assert_int_equal (m1.size, m2.size);
      assert_memory_equal (m1.data, m2.data, m1.size);
      gst_buffer_unmap (out, &m1);
      gst_buffer_unmap (ref, &m2);
      gst_buffer_unref (out);
      gst_buffer_unref (ref);
      gst_harness_teardown (h);
    }
  }
}

static void
test_size_filter_and_max_detections (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_BGRx;
  GstHarness *h = gt_harness_new ("vehicleextract", fmt, 96, 72,
      "size-rule", RULE_PAPER, NULL);
  GstBuffer *buf, *out;
  GstVideoFrame f;

  (void) state;
  /* 96x72, the paper's rule: bounds 10..32 x 8..24.  Four blobs: two kept, one too small
   * (9 wide), one too large (33 wide).  All are more than two pixels
   * from the edges, where the closing (which ignores pixels outside the
   * frame, as cv::morphologyEx does) would stretch them to the edge. */
  buf = gt_frame_new (fmt, 96, 72, 0, NULL);
  gt_map (buf, fmt, 96, 72, &f, GST_MAP_WRITE);
  gt_fill (&f, 0, 0, 96, 72, 90, 90, 90);
  gt_fill (&f, 5, 5, 10, 8, 0, 0, 255);
  gt_fill (&f, 40, 3, 9, 8, 0, 255, 0);
  gt_fill (&f, 60, 30, 32, 24, 255, 255, 0);
  gt_fill (&f, 6, 40, 33, 10, 255, 0, 255);
  gst_video_frame_unmap (&f);

  assert_int_equal (gst_harness_push (h, gst_buffer_copy_deep (buf)),
      GST_FLOW_OK);
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_vehicle (out, 0, 5, 5, 10, 8, 9.5, 8.5, 80);
  assert_vehicle (out, 1, 60, 30, 32, 24, 75.5, 41.5, 768);
  gst_buffer_unref (out);

  /* At most one: the first in raster order. */
  g_object_set (h->element, "max-detections", 1, NULL);
  assert_int_equal (gst_harness_push (h, gst_buffer_copy_deep (buf)),
      GST_FLOW_OK);
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 5, 5, 10, 8, 9.5, 8.5, 80);
  gst_buffer_unref (out);

  /* Bounds in pixels, changed while playing: 9..33 wide keeps all four,
   * then min-width 11 drops the 10-wide one. */
  g_object_set (h->element, "max-detections", 256, "min-width", 9,
      "max-width", 33, NULL);
  assert_int_equal (gst_harness_push (h, gst_buffer_copy_deep (buf)),
      GST_FLOW_OK);
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 4);
  /* Raster order of each one's first pixel: row 3, 5, 30, 40. */
  assert_vehicle (out, 0, 40, 3, 9, 8, 44.0, 6.5, 72);
  assert_vehicle (out, 1, 5, 5, 10, 8, 9.5, 8.5, 80);
  assert_vehicle (out, 2, 60, 30, 32, 24, 75.5, 41.5, 768);
  assert_vehicle (out, 3, 6, 40, 33, 10, 22.0, 44.5, 330);
  gst_buffer_unref (out);
  g_object_set (h->element, "min-width", 11, "min-height", 9, NULL);
  assert_int_equal (gst_harness_push (h, gst_buffer_copy_deep (buf)),
      GST_FLOW_OK);
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_vehicle (out, 0, 60, 30, 32, 24, 75.5, 41.5, 768);
  assert_vehicle (out, 1, 6, 40, 33, 10, 22.0, 44.5, 330);
  gst_buffer_unref (out);

  gst_buffer_unref (buf);
  gst_harness_teardown (h);
}

/* The INFO message the element posts at negotiation: its debug text,
 * after the "file(line): function (): /element:" line GStreamer puts
 * first. */
static gchar *
pop_info (GstBus * bus)
{
  GstMessage *msg = gst_bus_pop_filtered (bus, GST_MESSAGE_INFO);
  GError *err = NULL;
  gchar *dbg = NULL, *text;
  const gchar *nl;

  if (!msg)
    return NULL;
  gst_message_parse_info (msg, &err, &dbg);
  g_clear_error (&err);
  gst_message_unref (msg);
  assert_non_null (dbg);
  nl = strrchr (dbg, '\n');
  text = g_strdup (nl ? nl + 1 : dbg);
  g_free (dbg);
  return text;
}

/* The size rules on 640x480: a 30 x 12 car (a W/21 car seen from above)
 * and a 7 x 7 speck.  The default vehicle rule (8..213 x 8..160) keeps the
 * car, the paper's (64..213 x 48..160) nothing; metres-per-pixel 0.1 gives
 * 12..200 (the car), 0.25 gives 5..80 (both); bounds given in pixels stay.
 * Each rule in force is said at negotiation, in an INFO message. */
static void
test_size_rules (void **state)
{
  static const guint8 red[3] = { 200, 30, 30 };
  static const guint8 blue[3] = { 30, 30, 220 };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h = gt_harness_new ("vehicleextract", fmt, 64, 48, NULL);
  GstBus *bus = gt_bus (h->element);
  GstBuffer *in, *out;
  GstVideoFrame f;
  gchar *text;
  gint w0;
  gdouble mpp;

  (void) state;
  in = frame_with_rect (fmt, 640, 480, 0, 300, 200, 30, 12, red);
  gt_map (in, fmt, 640, 480, &f, GST_MAP_WRITE);
  gt_fill (&f, 100, 100, 7, 7, blue[0], blue[1], blue[2]);
  gst_video_frame_unmap (&f);

  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=640,"
      "height=480,framerate=30/1");
  out = gt_run (h, gst_buffer_copy_deep (in));
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 300, 200, 30, 12, 314.5, 205.5, 360);
  gst_buffer_unref (out);
  text = pop_info (bus);
  assert_string_equal (text, "vehicle extraction for 640x480 video: boxes "
      "of 8..213 x 8..160 pixels are kept (size-rule vehicle)");
  g_free (text);

  /* While playing: the paper's rule drops the car. */
  gst_util_set_object_arg (G_OBJECT (h->element), "size-rule", "paper");
  out = gt_run (h, gst_buffer_copy_deep (in));
  assert_int_equal (gt_roi_count (out, "vehicle"), 0);
  gst_buffer_unref (out);

  /* Metres: 12..200 keeps the car, 5..80 the speck too. */
  g_object_set (h->element, "size-rule", RULE_VEHICLE, "metres-per-pixel",
      0.1, NULL);
  out = gt_run (h, gst_buffer_copy_deep (in));
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 300, 200, 30, 12, 314.5, 205.5, 360);
  gst_buffer_unref (out);
  g_object_set (h->element, "metres-per-pixel", 0.25, NULL);
  out = gt_run (h, gst_buffer_copy_deep (in));
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_vehicle (out, 0, 100, 100, 7, 7, 103.0, 103.0, 49);
  assert_vehicle (out, 1, 300, 200, 30, 12, 314.5, 205.5, 360);
  gst_buffer_unref (out);
  /* A bound given in pixels stays: max-height 11 drops the car. */
  g_object_set (h->element, "max-height", 11, NULL);
  out = gt_run (h, gst_buffer_copy_deep (in));
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 100, 100, 7, 7, 103.0, 103.0, 49);
  gst_buffer_unref (out);

  /* Renegotiated: the message says where the sizes come from. */
  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=320,"
      "height=240,framerate=30/1");
  gst_buffer_unref (gt_run (h, frame_with_rect (fmt, 320, 240, 0, 0, 0, 0,
              0, red)));
  text = pop_info (bus);
  assert_string_equal (text, "vehicle extraction for 320x240 video: boxes "
      "of 5..80 x 5..11 pixels are kept (size-rule vehicle, from "
      "metres-per-pixel)");
  g_free (text);
  assert_null (pop_info (bus));

  /* Out of range: a warning, and the value stays. */
  w0 = gt_warnings ();
  g_object_set (h->element, "metres-per-pixel", -1.0, NULL);
  assert_int_equal (gt_warnings (), w0 + 1);
  g_object_get (h->element, "metres-per-pixel", &mpp, NULL);
  assert_true (mpp == 0.25);

  gst_buffer_unref (in);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- the stage images ---- */

static void
test_show_stages (void **state)
{
  /* Grey 100 background; a (200, 100, 50) rectangle at (20, 10), 12 x 9,
   * with a grey hole at (25, 14); a one-pixel red speck at (3, 3).
   * S(rect) = 1 - 150 / 350, 255 S = 145.7 -> 146. */
  static const struct
  {
    const gchar *show;
    guint8 bg, rect, hole, speck;
  } stages[] = {
    {"saturation", 0, 146, 0, 255},
    {"mask", 0, 255, 0, 255},
    {"closed", 0, 255, 255, 255},       /* the closing fills the hole */
    {"components", 0, 255, 255, 0},     /* the speck is below the bounds */
  };
  guint f, s;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (gt_rgb_formats); f++) {
    GstVideoFormat fmt = gt_rgb_formats[f];
    const GstVideoFormatInfo *finfo = gst_video_format_get_info (fmt);

    for (s = 0; s < G_N_ELEMENTS (stages); s++) {
      GstHarness *h = gt_harness_new ("vehicleextract", fmt, 64, 48,
          "size-rule", RULE_PAPER, NULL);
      GstBuffer *in = gt_frame_new (fmt, 64, 48, 5, NULL), *out;
      GstVideoFrame fr;
      gint x, y;

      gt_map (in, fmt, 64, 48, &fr, GST_MAP_WRITE);
      gt_fill (&fr, 0, 0, 64, 48, 100, 100, 100);
      gt_fill (&fr, 20, 10, 12, 9, 200, 100, 50);
      gt_put (&fr, 25, 14, 100, 100, 100);
      gt_put (&fr, 3, 3, 255, 0, 0);
      /* An alpha that is not 255, to see that it stays. */
      if (GST_VIDEO_FORMAT_INFO_HAS_ALPHA (finfo))
        for (y = 0; y < 48; y++)
          for (x = 0; x < 64; x++)
            *((guint8 *) GST_VIDEO_FRAME_COMP_DATA (&fr, GST_VIDEO_COMP_A) +
                y * GST_VIDEO_FRAME_COMP_STRIDE (&fr, GST_VIDEO_COMP_A) +
                x * 4) = (guint8) (x + y);
      gst_video_frame_unmap (&fr);

      gst_util_set_object_arg (G_OBJECT (h->element), "show",
          stages[s].show);
      assert_int_equal (gst_harness_push (h, in), GST_FLOW_OK);
      out = gst_harness_pull (h);
      /* The metadata do not depend on what is shown. */
      assert_int_equal (gt_roi_count (out, "vehicle"), 1);
      assert_vehicle (out, 0, 20, 10, 12, 9, 25.5, 14.0, 108);

      gt_map (out, fmt, 64, 48, &fr, GST_MAP_READ);
      for (y = 0; y < 48; y++) {
        for (x = 0; x < 64; x++) {
          guint8 want = stages[s].bg;
          guint c;

          if (x == 3 && y == 3)
            want = stages[s].speck;
          else if (x == 25 && y == 14)
            want = stages[s].hole;
          else if (x >= 20 && x < 32 && y >= 10 && y < 19)
            want = stages[s].rect;
          for (c = 0; c < 3; c++)
            if (gt_get (&fr, c, x, y) != want) {
              fail_msg ("%s show=%s: component %u of (%d,%d) is %u, not %u",
                  gst_video_format_to_string (fmt), stages[s].show, c, x, y,
                  gt_get (&fr, c, x, y), want);
            }
          if (GST_VIDEO_FORMAT_INFO_HAS_ALPHA (finfo))
            assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_A, x, y),
                (guint8) (x + y));
        }
      }
      gst_video_frame_unmap (&fr);
      gst_buffer_unref (out);
      gst_harness_teardown (h);
    }
  }
}

/* ---- messages ---- */

static void
test_messages (void **state)
{
  static const guint8 blue[3] = { 10, 20, 250 };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h = gt_harness_new ("vehicleextract", fmt, 33, 17, NULL);
  GstBus *bus = gt_bus (h->element);
  const GValue *list, *v;
  const GstStructure *s, *d;
  GstMessage *msg;
  guint64 frame, pts;
  gint i, n;
  gdouble cx, cy;

  (void) state;
  /* Off by default. */
  gst_harness_push (h, frame_with_rect (fmt, 33, 17, 0, 13, 6, 7, 4, blue));
  gst_buffer_unref (gst_harness_pull (h));
  assert_null (gt_pop_element (bus, "vehicleextract"));

  g_object_set (h->element, "post-messages", TRUE, NULL);
  for (i = 0; i < 2; i++) {
    GstBuffer *buf = frame_with_rect (fmt, 33, 17, 0, 13, 6 + i, 7, 4, blue);

    GST_BUFFER_PTS (buf) = i * 40 * GST_MSECOND;
    gst_harness_push (h, buf);
    gst_buffer_unref (gst_harness_pull (h));
  }
  for (i = 0; i < 2; i++) {
    msg = gt_pop_element (bus, "vehicleextract");
    assert_non_null (msg);
    assert_ptr_equal (GST_MESSAGE_SRC (msg), GST_OBJECT (h->element));
    s = gst_message_get_structure (msg);
    assert_true (gst_structure_get_uint64 (s, "frame", &frame));
    assert_int_equal (frame, 2 + i);
    assert_true (gst_structure_get_uint64 (s, "pts", &pts));
    assert_int_equal (pts, i * 40 * GST_MSECOND);
    assert_true (gst_structure_get_int (s, "components", &n));
    assert_int_equal (n, 1);
    list = gst_structure_get_value (s, "vehicles");
    assert_non_null (list);
    assert_true (GST_VALUE_HOLDS_ARRAY (list));
    assert_int_equal (gst_value_array_get_size (list), 1);
    v = gst_value_array_get_value (list, 0);
    d = gst_value_get_structure (v);
    assert_true (gst_structure_has_name (d, "vehicle"));
    assert_true (gst_structure_get_int (d, "x", &n) && n == 13);
    assert_true (gst_structure_get_int (d, "y", &n) && n == 6 + i);
    assert_true (gst_structure_get_int (d, "width", &n) && n == 7);
    assert_true (gst_structure_get_int (d, "height", &n) && n == 4);
    assert_true (gst_structure_get_int (d, "area", &n) && n == 28);
    assert_true (gst_structure_get_double (d, "cx", &cx) && cx == 16.0);
    assert_true (gst_structure_get_double (d, "cy", &cy) && cy == 7.5 + i);
    gst_message_unref (msg);
  }
  assert_null (gt_pop_element (bus, "vehicleextract"));

  /* A frame with nothing: an empty list. */
  gst_harness_push (h, frame_with_rect (fmt, 33, 17, 0, 0, 0, 0, 0, blue));
  gst_buffer_unref (gst_harness_pull (h));
  msg = gt_pop_element (bus, "vehicleextract");
  assert_non_null (msg);
  list = gst_structure_get_value (gst_message_get_structure (msg), "vehicles");
  assert_int_equal (gst_value_array_get_size (list), 0);
  gst_message_unref (msg);

  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- negotiation ---- */

static void
test_renegotiate (void **state)
{
  static const guint8 green[3] = { 0, 200, 0 };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_xRGB;
  GstHarness *h = gt_harness_new ("vehicleextract", fmt, 64, 48,
      "size-rule", RULE_PAPER, NULL);
  GstBuffer *out;

  (void) state;
  /* 8 x 6 is inside 64x48's paper bounds (7..21 x 5..16) ... */
  gst_harness_push (h, frame_with_rect (fmt, 64, 48, 0, 30, 20, 8, 6, green));
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  gst_buffer_unref (out);

  /* ... but not 96x72's (10..32 x 8..24): the extractor is made anew. */
  gst_harness_set_src_caps_str (h, "video/x-raw,format=ARGB,width=96,"
      "height=72,framerate=25/1");
  gst_harness_push (h, frame_with_rect (GST_VIDEO_FORMAT_ARGB, 96, 72, 0,
          30, 20, 8, 6, green));
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 0);
  gst_buffer_unref (out);
  gst_harness_push (h, frame_with_rect (GST_VIDEO_FORMAT_ARGB, 96, 72, 0,
          70, 50, 10, 8, green));
  out = gst_harness_pull (h);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 70, 50, 10, 8, 74.5, 53.5, 80);
  gst_buffer_unref (out);
  gst_harness_teardown (h);
}

/* Settings that cannot work: an error at negotiation that names them, or,
 * changed while playing, a warning and the old settings kept. */
static void
test_bad_settings (void **state)
{
  static const guint8 green[3] = { 0, 200, 0 };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstElement *e = gst_element_factory_make ("vehicleextract", NULL);
  GstHarness *h;
  GstBus *bus;
  GstBuffer *out;
  gchar *text = NULL;

  (void) state;
  g_object_set (e, "min-width", 30, "max-width", 10, NULL);
  assert_int_equal (gt_negotiate (e, "video/x-raw,format=RGB,width=64,"
          "height=48,framerate=25/1", &text), GST_FLOW_NOT_NEGOTIATED);
  assert_non_null (text);
  assert_non_null (strstr (text, "Could not set up vehicle extraction for "
          "64x48 video"));
  assert_non_null (strstr (text, "min_width 30 is more than max_width 10"));
  g_free (text);
  text = NULL;
  gst_object_unref (e);

  h = gt_harness_new ("vehicleextract", fmt, 64, 48, NULL);
  bus = gt_bus (h->element);
  g_object_set (h->element, "min-width", 30, "max-width", 10, NULL);
  gst_harness_push (h, frame_with_rect (fmt, 64, 48, 0, 30, 20, 8, 6, green));
  out = gst_harness_pull (h);
  /* The defaults stay in force. */
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, &text), 1);
  assert_non_null (strstr (text, "Ignoring the new vehicle extraction "
          "settings"));
  g_free (text);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* Tiny frames: the paper's bounds (W/3 < 1) leave no room below 3 x 3, so
 * such caps are refused; bounds in pixels make any size work. */
static void
test_tiny_frames (void **state)
{
  static const guint8 red[3] = { 255, 0, 0 };
  static const gint sizes[][2] = { {1, 1}, {2, 2}, {2, 7}, {3, 3} };
  guint i;

  (void) state;
  for (i = 0; i < G_N_ELEMENTS (sizes); i++) {
    gint w = sizes[i][0], h = sizes[i][1];
    gchar *caps = gt_caps (GST_VIDEO_FORMAT_BGR, w, h);
    GstElement *e = gst_element_factory_make ("vehicleextract", NULL);
    GstHarness *harness;
    GstBuffer *out;
    gchar *text = NULL;

    if (w < 3 || h < 3) {
      /* Refused at negotiation: no error of the element's. */
      assert_int_equal (gt_negotiate (e, caps, &text),
          GST_FLOW_NOT_NEGOTIATED);
      assert_null (text);
    } else {
      assert_int_equal (gt_negotiate (e, caps, NULL), GST_FLOW_OK);
    }
    gst_object_unref (e);

    harness = gst_harness_new ("vehicleextract");
    g_object_set (harness->element, "min-width", 1, "min-height", 1,
        "max-width", w, "max-height", h, NULL);
    gst_harness_set_src_caps_str (harness, caps);
    /* All red: one vehicle, the whole frame. */
    assert_int_equal (gst_harness_push (harness, frame_with_rect
            (GST_VIDEO_FORMAT_BGR, w, h, 0, 0, 0, w, h, red)), GST_FLOW_OK);
    out = gst_harness_pull (harness);
    assert_int_equal (gt_roi_count (out, "vehicle"), 1);
    assert_vehicle (out, 0, 0, 0, w, h, (w - 1) / 2.0, (h - 1) / 2.0, w * h);
    gst_buffer_unref (out);
    gst_harness_teardown (harness);
    g_free (caps);
  }
}

/* roi: only the components whose centroid lies inside a polygon are
 * reported (metas and messages); a malformed polygon is skipped with a
 * warning naming it. */
static void
test_roi (void **state)
{
  static const guint8 red[3] = { 220, 30, 40 };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h = gt_harness_new ("vehicleextract", fmt, 64, 48,
      "post-messages", TRUE, "roi", "30,0 64,0 64,48 30,48;x,1 2,2 3,3",
      NULL);
  GstBus *bus = gt_bus (h->element);
  GstBuffer *in = frame_with_rect (fmt, 64, 48, 0, 4, 4, 10, 8, red);
  GstBuffer *out;
  GstVideoFrame f;
  GstMessage *msg;
  gchar *text = NULL;

  (void) state;
  /* A second vehicle, right of x = 30: centroid (44.5, 29.5). */
  gt_map (in, fmt, 64, 48, &f, GST_MAP_WRITE);
  gt_fill (&f, 40, 26, 10, 8, red[0], red[1], red[2]);
  gst_video_frame_unmap (&f);
  out = gt_run (h, in);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_vehicle (out, 0, 40, 26, 10, 8, 44.5, 29.5, 80);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, &text), 1);
  assert_non_null (strstr (text, "\"x,1 2,2 3,3\""));
  g_free (text);
  gst_object_unref (bus);

  /* Unset while playing: both, in the messages too. */
  bus = gt_bus (h->element);
  g_object_set (h->element, "roi", NULL, NULL);
  in = frame_with_rect (fmt, 64, 48, 0, 4, 4, 10, 8, red);
  gt_map (in, fmt, 64, 48, &f, GST_MAP_WRITE);
  gt_fill (&f, 40, 26, 10, 8, red[0], red[1], red[2]);
  gst_video_frame_unmap (&f);
  out = gt_run (h, in);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  msg = gt_pop_element (bus, "vehicleextract");
  assert_non_null (msg);
  assert_int_equal (gst_value_array_get_size (gst_structure_get_value
          (gst_message_get_structure (msg), "vehicles")), 2);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);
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
    cmocka_unit_test (test_property_docs_and_defaults),
    cmocka_unit_test (test_property_ranges),
    cmocka_unit_test (test_one_vehicle_every_format),
    cmocka_unit_test (test_size_filter_and_max_detections),
    cmocka_unit_test (test_size_rules),
    cmocka_unit_test (test_show_stages),
    cmocka_unit_test (test_messages),
    cmocka_unit_test (test_renegotiate),
    cmocka_unit_test (test_bad_settings),
    cmocka_unit_test (test_tiny_frames),
    cmocka_unit_test (test_roi),
    cmocka_unit_test (test_no_glib_criticals),
  };

  gt_init ("vehicleextract");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
