/* Element tests of vehicledetect: real buffers of every format, odd sizes
 * and padded strides through GstHarness, run through real ONNX nets that
 * OpenCV's DNN module loads.  The nets are made by make-models.py at the
 * start (python3-onnx): nets with a known constant output, so that the
 * decoded, letterboxed, tiled and merged boxes are known exactly; a net whose
 * class scores are the mean R, G and B of its input, so that the
 * letterbox's pixels, padding and channel order are checked; a net whose
 * output is in no layout.  Also: bad model files, the project's own model,
 * and vehicledetect ! templatetrack against vehicleextract !
 * templatetrack. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include <libtrack/libtrack.h>
#include <lt-dnn.h>

#include "gst-test.h"

static gchar *models_dir;

static gchar *
model (const gchar * name)
{
  return g_build_filename (models_dir, name, NULL);
}

/* make-models.py into the test's build directory; the model tests skip
 * when it cannot run (no python3-onnx). */
static int
make_models (void **state)
{
  gchar *argv[] = { (gchar *) LT_PYTHON, (gchar *) LT_MAKE_MODELS, NULL,
    NULL
  };
  gchar *err = NULL;
  gint status = -1;

  (void) state;
  models_dir = gt_path ("vehicledetect-models");
  argv[2] = models_dir;
  if (!g_spawn_sync (NULL, argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, NULL,
          &err, &status, NULL) || !g_spawn_check_wait_status (status, NULL)) {
    fprintf (stderr, "make-models.py failed (python3-onnx missing?): %s\n",
        err ? err : "");
    g_clear_pointer (&models_dir, g_free);
  }
  g_free (err);
  return 0;
}

#define NEED_MODELS() do { if (!models_dir) skip (); } while (0)

/* A copy of models_dir's from.onnx as name.onnx, with card as the JSON
 * beside it (name.json). */
static void
model_with_card (const gchar * from, const gchar * name, const gchar * card)
{
  gchar *src_name = g_strdup_printf ("%s.onnx", from);
  gchar *onnx_name = g_strdup_printf ("%s.onnx", name);
  gchar *json_name = g_strdup_printf ("%s.json", name);
  gchar *src = model (src_name), *onnx = model (onnx_name),
      *json = model (json_name), *data = NULL;
  gsize len;

  assert_true (g_file_get_contents (src, &data, &len, NULL));
  assert_true (g_file_set_contents (onnx, data, len, NULL));
  assert_true (g_file_set_contents (json, card, -1, NULL));
  g_free (data);
  g_free (json);
  g_free (onnx);
  g_free (src);
  g_free (json_name);
  g_free (onnx_name);
  g_free (src_name);
}

/* A frame of one colour. */
static GstBuffer *
plain_frame (GstVideoFormat fmt, gint width, gint height, gint pad,
    guint8 r, guint8 g, guint8 b)
{
  GstBuffer *buf = gt_frame_new (fmt, width, height, pad, NULL);
  GstVideoFrame f;

  gt_map (buf, fmt, width, height, &f, GST_MAP_WRITE);
  gt_fill (&f, 0, 0, width, height, r, g, b);
  gst_video_frame_unmap (&f);
  return buf;
}

/* A harness around a vehicledetect with models_dir's name as its model,
 * post-messages on, and the NULL-terminated properties set before it
 * starts. */
static GstHarness *
detect_harness (const gchar * name, GstVideoFormat fmt, gint width,
    gint height, const gchar * first_prop, ...)
{
  GstElement *e = gst_element_factory_make ("vehicledetect", NULL);
  gchar *path = model (name), *caps;
  GstHarness *h;
  va_list ap;

  assert_non_null (e);
  g_object_set (e, "model", path, "post-messages", TRUE, NULL);
  va_start (ap, first_prop);
  if (first_prop)
    g_object_set_valist (G_OBJECT (e), first_prop, ap);
  va_end (ap);
  h = gst_harness_new_with_element (e, "sink", "src");
  gst_object_unref (e);
  caps = gt_caps (fmt, width, height);
  gst_harness_set_src_caps_str (h, caps);
  g_free (caps);
  g_free (path);
  return h;
}

typedef struct
{
  gint x, y, w, h, area;
  gdouble cx, cy, confidence;
} Expect;

/* The index-th meta of type roi_type is e, with id, vehicleextract's
 * parameter structure plus the confidence; tol is for cx, cy,
 * confidence. */
static void
assert_meta_of (GstBuffer * buf, const gchar * roi_type, guint index,
    gint id, const Expect * e, gdouble tol)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, roi_type, index);
  GstStructure *s;
  gdouble cx, cy, conf;
  gint area;

  assert_non_null (roi);
  assert_int_equal (roi->x, e->x);
  assert_int_equal (roi->y, e->y);
  assert_int_equal (roi->w, e->w);
  assert_int_equal (roi->h, e->h);
  assert_int_equal (roi->id, id);
  assert_int_equal (roi->parent_id, -1);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/vehicle");
  assert_non_null (s);
  assert_int_equal (gst_structure_n_fields (s), 4);
  assert_true (gst_structure_get_double (s, "cx", &cx));
  assert_true (gst_structure_get_double (s, "cy", &cy));
  assert_true (gst_structure_get_int (s, "area", &area));
  assert_true (gst_structure_get_double (s, "confidence", &conf));
  assert_true (fabs (cx - e->cx) <= tol);
  assert_true (fabs (cy - e->cy) <= tol);
  assert_true (fabs (conf - e->confidence) <= tol);
  assert_int_equal (area, e->area);
}

/* The index-th "vehicle" meta is e, its id its index. */
static void
assert_meta (GstBuffer * buf, guint index, const Expect * e, gdouble tol)
{
  assert_meta_of (buf, "vehicle", index, (gint) index, e, tol);
}

/* The index-th vehicle of the "vehicledetect" message's list field is e:
 * the fields and types of vehicleextract's messages, plus confidence. */
static void
assert_message_vehicle_in (const GstStructure * msg, const gchar * field,
    guint index, const Expect * e, gdouble tol)
{
  const GValue *list = gst_structure_get_value (msg, field);
  const GstStructure *v;
  gint x, y, w, h, area;
  gdouble cx, cy, conf;

  assert_non_null (list);
  assert_true (GST_VALUE_HOLDS_ARRAY (list));
  assert_true (index < gst_value_array_get_size (list));
  v = gst_value_get_structure (gst_value_array_get_value (list, index));
  assert_string_equal (gst_structure_get_name (v), "vehicle");
  assert_int_equal (gst_structure_n_fields (v), 8);
  assert_true (gst_structure_get_int (v, "x", &x));
  assert_true (gst_structure_get_int (v, "y", &y));
  assert_true (gst_structure_get_int (v, "width", &w));
  assert_true (gst_structure_get_int (v, "height", &h));
  assert_true (gst_structure_get_int (v, "area", &area));
  assert_true (gst_structure_has_field_typed (v, "cx", G_TYPE_DOUBLE));
  assert_true (gst_structure_has_field_typed (v, "cy", G_TYPE_DOUBLE));
  assert_true (gst_structure_has_field_typed (v, "confidence",
          G_TYPE_DOUBLE));
  gst_structure_get_double (v, "cx", &cx);
  gst_structure_get_double (v, "cy", &cy);
  gst_structure_get_double (v, "confidence", &conf);
  assert_int_equal (x, e->x);
  assert_int_equal (y, e->y);
  assert_int_equal (w, e->w);
  assert_int_equal (h, e->h);
  assert_int_equal (area, e->area);
  assert_true (fabs (cx - e->cx) <= tol);
  assert_true (fabs (cy - e->cy) <= tol);
  assert_true (fabs (conf - e->confidence) <= tol);
}

/* The same in its vehicles. */
static void
assert_message_vehicle (const GstStructure * msg, guint index,
    const Expect * e, gdouble tol)
{
  assert_message_vehicle_in (msg, "vehicles", index, e, tol);
}

static guint
message_count (const GstStructure * msg)
{
  return gst_value_array_get_size (gst_structure_get_value (msg,
          "vehicles"));
}

static gint
message_int (const GstStructure * msg, const gchar * field)
{
  gint v = -1;

  assert_true (gst_structure_get_int (msg, field, &v));
  return v;
}

/* Warnings posted while run() read the bus, and the first one's text. */
static gint run_warnings;
static gchar *run_warning_text;

/* Pushes buf, returns the output; *msg the frame's message (or NULL).
 * The warnings on the bus are counted in run_warnings (popping messages
 * by type would drop them). */
static GstBuffer *
run (GstHarness * h, GstBus * bus, GstBuffer * buf, GstMessage ** msg)
{
  GstBuffer *out = gt_run (h, buf);
  GstMessage *m;

  *msg = NULL;
  while ((m = gst_bus_pop (bus))) {
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_WARNING) {
      GError *err = NULL;

      gst_message_parse_warning (m, &err, NULL);
      if (!run_warning_text)
        run_warning_text = g_strdup (err->message);
      g_error_free (err);
      run_warnings++;
    } else if (!*msg && gst_message_has_name (m, "vehicledetect")) {
      *msg = gst_message_ref (m);
    }
    gst_message_unref (m);
  }
  return out;
}

/* How many warnings run() saw since the last call; *text the first's. */
static gint
take_warnings (gchar ** text)
{
  gint n = run_warnings;

  if (text)
    *text = run_warning_text;
  else
    g_free (run_warning_text);
  run_warning_text = NULL;
  run_warnings = 0;
  return n;
}

/* ---- properties ---- */

static void
test_property_docs_and_defaults (void **state)
{
  GstElement *e = gst_element_factory_make ("vehicledetect", NULL);
  GParamSpec **specs;
  guint n, i, own = 0, interval;
  gdouble conf, low, iou, scale;
  gint size, overlap, maxd, threads, tile;
  gchar *modelp, *classes, *roi;
  gboolean post, qos;

  (void) state;
  assert_non_null (e);
  specs = g_object_class_list_properties (G_OBJECT_GET_CLASS (e), &n);
  for (i = 0; i < n; i++) {
    if (specs[i]->owner_type != G_OBJECT_TYPE (e))
      continue;
    own++;
    assert_true (strlen (g_param_spec_get_blurb (specs[i])) > 10);
    assert_true (specs[i]->flags & G_PARAM_READWRITE);
  }
  g_free (specs);
  assert_int_equal (own, 14);
  g_object_get (e, "qos", &qos, "model", &modelp, "confidence", &conf,
      "low-confidence", &low, "nms-iou", &iou, "interval", &interval,
      "input-size", &size, "tile",
      &tile, "tile-overlap", &overlap, "scale", &scale, "classes", &classes,
      "roi", &roi, "max-detections", &maxd, "threads", &threads,
      "post-messages", &post, NULL);
  assert_false (qos);
  assert_null (modelp);
  assert_true (conf == -1.0);
  assert_true (low == -1.0);
  assert_true (iou == -1.0);
  assert_int_equal (interval, 0);
  assert_int_equal (size, 0);
  assert_int_equal (tile, 0);
  assert_int_equal (overlap, -1);
  assert_true (scale == 0.0);
  assert_null (classes);
  assert_null (roi);
  assert_int_equal (maxd, 256);
  assert_int_equal (threads, -1);
  assert_false (post);
  gst_util_set_object_arg (G_OBJECT (e), "tile", "off");
  g_object_get (e, "tile", &tile, NULL);
  assert_int_equal (tile, 1);
  gst_object_unref (e);
}

/* ---- YOLOv8: letterbox mapping on every format, size and stride ---- */

/* v8.onnx's boxes (64x64 input): (32,32,16,8) class 0 at 0.9, (16,40,8,8)
 * class 1 at 0.8, (40,20,12,6) at 0.1 at best (dropped at 0.25),
 * (48,20,10,6) class 2 at 0.6; centre and size in input pixels.  Into a
 * 160x100 frame: scale 0.4, the frame 64x40 at (0, 12), 2.5 frame pixels a
 * net pixel on both axes. */
static const Expect v8_160x100[] = {
  {60, 40, 40, 20, 800, 79.5, 49.5, 0.9},
  {30, 60, 20, 20, 400, 39.5, 69.5, 0.8},
  /* 107.5..132.5 x 12.5..27.5: rounded half away from zero. */
  {108, 13, 25, 15, 375, 119.5, 19.5, 0.6},
};

static void
test_v8_every_format (void **state)
{
  static const gint pads[] = { 0, 7 };
  guint f, p, i;

  (void) state;
  NEED_MODELS ();
  for (f = 0; f < G_N_ELEMENTS (gt_rgb_formats); f++) {
    for (p = 0; p < G_N_ELEMENTS (pads); p++) {
      GstVideoFormat fmt = gt_rgb_formats[f];
      GstHarness *h = detect_harness ("v8.onnx", fmt, 160, 100, "tile", 1,
          NULL);
      GstBus *bus = gt_bus (h->element);
      GstMessage *msg;
      GstBuffer *out = run (h, bus, plain_frame (fmt, 160, 100, pads[p], 90,
              90, 90), &msg);
      const GstStructure *s;
      guint64 frame;

      assert_int_equal (gt_roi_count (out, "vehicle"), 3);
      for (i = 0; i < 3; i++)
        assert_meta (out, i, &v8_160x100[i], 1e-6);
      assert_non_null (msg);
      s = gst_message_get_structure (msg);
      assert_true (gst_structure_get_uint64 (s, "frame", &frame));
      assert_int_equal (frame, 1);
      assert_true (gst_structure_has_field_typed (s, "pts", G_TYPE_UINT64));
      assert_true (gst_structure_has_field_typed (s, "running-time",
              G_TYPE_UINT64));
      assert_int_equal (message_int (s, "tiles"), 1);
      assert_int_equal (message_count (s), 3);
      for (i = 0; i < 3; i++)
        assert_message_vehicle (s, i, &v8_160x100[i], 1e-6);
      gst_message_unref (msg);
      gst_buffer_unref (out);
      gst_object_unref (bus);
      gst_harness_teardown (h);
    }
  }
}

/* An odd size and a padded stride: 161x99 is scaled by 64/161 to 64x39
 * (rounded) at (0, 12); an edge at net x goes to x * 161 / 64, at net y to
 * (y - 12) * 99 / 39. */
static void
test_v8_odd_size (void **state)
{
  const gdouble fx = 161.0 / 64, fy = 99.0 / 39;
  Expect e = { 60, 41, 41, 20, 820, 0, 0, 0.9 };
  guint f;

  (void) state;
  NEED_MODELS ();
  /* 24..40 x 28..36 in the net: 60.375..100.625 x 40.6..60.9 */
  e.cx = 24 * fx + 8 * fx - 0.5;
  e.cy = 16 * fy + 4 * fy - 0.5;
  for (f = 0; f < G_N_ELEMENTS (gt_rgb_formats); f++) {
    GstVideoFormat fmt = gt_rgb_formats[f];
    GstHarness *h = detect_harness ("v8.onnx", fmt, 161, 99, "tile", 1,
        NULL);
    GstBus *bus = gt_bus (h->element);
    GstMessage *msg;
    GstBuffer *out = run (h, bus, plain_frame (fmt, 161, 99, 3, 90, 90, 90),
        &msg);

    assert_int_equal (gt_roi_count (out, "vehicle"), 3);
    assert_meta (out, 0, &e, 1e-4);
    assert_message_vehicle (gst_message_get_structure (msg), 0, &e, 1e-4);
    gst_message_unref (msg);
    gst_buffer_unref (out);
    gst_object_unref (bus);
    gst_harness_teardown (h);
  }
}

/* ---- the letterbox's pixels: mean.onnx scores each class with the
 * mean R, G, B of its input ---- */

static gdouble
mean_of (gint inside, guint8 v)
{
  /* inside pixels of v, the rest of the 64x64 input black. */
  return (inside * (v / 255.0)) / 4096;
}

static void
test_letterbox_pixels (void **state)
{
  static const guint8 rgb[3] = { 200, 100, 50 };
  /* 160x100: 64x40 of the frame; 40x30 (smaller than the net): padded,
   * not scaled, at (12, 17). */
  static const gint sizes[][3] = { {160, 100, 64 * 40}, {40, 30, 40 * 30} };
  guint f, z, c;

  (void) state;
  NEED_MODELS ();
  for (f = 0; f < G_N_ELEMENTS (gt_rgb_formats); f++) {
    for (z = 0; z < G_N_ELEMENTS (sizes); z++) {
      for (c = 0; c < 3; c++) {
        GstVideoFormat fmt = gt_rgb_formats[f];
        gint w = sizes[z][0], hh = sizes[z][1];
        gchar cls[4];
        GstHarness *h;
        GstBus *bus;
        GstMessage *msg;
        GstBuffer *out;
        GstVideoRegionOfInterestMeta *roi;
        GstStructure *s;
        gdouble conf;

        g_snprintf (cls, sizeof cls, "%u", c);
        h = detect_harness ("mean.onnx", fmt, w, hh, "tile", 1,
            "confidence", 0.0, "classes", cls, NULL);
        bus = gt_bus (h->element);
        out = run (h, bus, plain_frame (fmt, w, hh, 5, rgb[0], rgb[1],
                rgb[2]), &msg);
        assert_int_equal (gt_roi_count (out, "vehicle"), 1);
        roi = gt_roi (out, "vehicle", 0);
        s = gst_video_region_of_interest_meta_get_param (roi,
            "libtrack/vehicle");
        assert_true (gst_structure_get_double (s, "confidence", &conf));
        /* OpenCV sums 4096 floats: within 4e-5, half what one pixel
         * more or less of the frame would change. */
        if (fabs (conf - mean_of (sizes[z][2], rgb[c])) > 4e-5)
          fail_msg ("%s %dx%d class %u: %.6f, expected %.6f",
              gst_video_format_to_string (fmt), w, hh, c, conf,
              mean_of (sizes[z][2], rgb[c]));
        if (z == 1) {
          /* (32,32,16,8) in the net, the frame at (12, 17) unscaled. */
          assert_int_equal (roi->x, 12);
          assert_int_equal (roi->y, 11);
          assert_int_equal (roi->w, 16);
          assert_int_equal (roi->h, 8);
        }
        gst_message_unref (msg);
        gst_buffer_unref (out);
        gst_object_unref (bus);
        gst_harness_teardown (h);
      }
    }
  }
}

/* A net whose input size is not fixed: input-size, else 640. */
static void
test_input_size (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_BGRA;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;
  GstStructure *p;
  gdouble conf;

  (void) state;
  NEED_MODELS ();
  /* 64x64: an 80x60 frame scaled by 0.8 to 64x48 (the net's box, at its
   * centre, stays inside the frame). */
  h = detect_harness ("dynamic.onnx", fmt, 80, 60, "input-size", 64,
      "tile", 1, "confidence", 0.0, "classes", "0", NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 80, 60, 0, 200, 100, 50), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  p = gst_video_region_of_interest_meta_get_param (gt_roi (out, "vehicle",
          0), "libtrack/vehicle");
  assert_true (gst_structure_get_double (p, "confidence", &conf));
  assert_true (fabs (conf - 64 * 48 * (200 / 255.0) / 4096) < 4e-5);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* Unset: 640x640, a 600x600 frame padded (at (20, 20)). */
  h = detect_harness ("dynamic.onnx", fmt, 600, 600, "tile", 1,
      "confidence", 0.0, "classes", "0", NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 600, 600, 0, 200, 100, 50), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_int_equal (gt_roi (out, "vehicle", 0)->x, 4);
  assert_int_equal (gt_roi (out, "vehicle", 0)->y, 8);
  p = gst_video_region_of_interest_meta_get_param (gt_roi (out, "vehicle",
          0), "libtrack/vehicle");
  assert_true (gst_structure_get_double (p, "confidence", &conf));
  /* OpenCV's float sum of 409600 values is 0.3% short (the same net run
   * on a blob made by hand gives 0.687394): a looser bound, which still
   * tells 640x640 from the next sizes (632: 0.707, 648: 0.672). */
  if (fabs (conf - 600 * 600 * (200 / 255.0) / (640 * 640)) > 5e-3)
    fail_msg ("mean red %.6f, expected %.6f", conf,
        600 * 600 * (200 / 255.0) / (640 * 640));
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- YOLOv5 and classes ---- */

static void
test_v5_and_classes (void **state)
{
  /* v5.onnx's rows: (32,32,16,8) objectness 0.8, classes 0.5, 1.0;
   * (20,44,12,12) 0.5, classes 0.9, 0.1; (40,20,8,8) 0.1, 0.9, 0.9. */
  const Expect row0_1 = { 60, 40, 40, 20, 800, 79.5, 49.5, 0.8f * 1.0f };
  const Expect row0_0 = { 60, 40, 40, 20, 800, 79.5, 49.5, 0.8f * 0.5f };
  const Expect row1_0 = { 35, 65, 30, 30, 900, 49.5, 79.5, 0.5f * 0.9f };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_BGRx;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;

  (void) state;
  NEED_MODELS ();
  h = detect_harness ("v5.onnx", fmt, 160, 100, "tile", 1, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &row0_1, 1e-6);
  assert_meta (out, 1, &row1_0, 1e-6);
  assert_message_vehicle (gst_message_get_structure (msg), 1, &row1_0, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Only class 0: the first row's best is then 0.4, below the second's. */
  g_object_set (h->element, "classes", "0", NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &row1_0, 1e-6);
  assert_meta (out, 1, &row0_0, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Only class 1: the second row's 0.05 is dropped. */
  g_object_set (h->element, "classes", " 1 ", NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &row0_1, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* A malformed list, and a class the model lacks: warnings naming them,
   * the previous classes kept. */
  assert_int_equal (take_warnings (NULL), 0);
  g_object_set (h->element, "classes", "1,x", NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  {
    gchar *text = NULL;

    assert_int_equal (take_warnings (&text),
        1);
    assert_non_null (strstr (text, "1,x"));
    g_free (text);
    text = NULL;
    g_object_set (h->element, "classes", "0,2", NULL);
    out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
    assert_int_equal (gt_roi_count (out, "vehicle"), 1);
    gst_message_unref (msg);
    gst_buffer_unref (out);
    assert_int_equal (take_warnings (&text),
        1);
    assert_non_null (strstr (text, "no class 2"));
    g_free (text);
  }
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

static void
test_v8_classes_and_confidence (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;

  (void) state;
  NEED_MODELS ();
  /* Classes 1 and 2: the first column's best of them is 0.2, dropped. */
  h = detect_harness ("v8.onnx", fmt, 160, 100, "tile", 1, "classes", "1,2",
      NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &v8_160x100[1], 1e-6);
  assert_meta (out, 1, &v8_160x100[2], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Every class, at 0.7 and above. */
  g_object_set (h->element, "classes", "", "confidence", 0.7, NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &v8_160x100[0], 1e-6);
  assert_meta (out, 1, &v8_160x100[1], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* At most one: the most confident. */
  g_object_set (h->element, "max-detections", 1, NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &v8_160x100[0], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  assert_int_equal (take_warnings (NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

static guint
message_low_count (const GstStructure * msg)
{
  const GValue *list = gst_structure_get_value (msg, "low-vehicles");

  assert_non_null (list);
  assert_true (GST_VALUE_HOLDS_ARRAY (list));
  return gst_value_array_get_size (list);
}

/* low-confidence: the detections from it up to confidence come as
 * "vehicle-low" metas (ids after the vehicles') and in the message's
 * low-vehicles, the vehicles at or above confidence unchanged; none at or
 * above confidence; the model's own from its JSON (low_confidence). */
static void
test_low_confidence (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;
  gdouble low = 0.0;

  (void) state;
  NEED_MODELS ();
  h = detect_harness ("v8.onnx", fmt, 160, 100, "tile", 1, "confidence",
      0.7, NULL);
  g_object_get (h->element, "low-confidence", &low, NULL);
  assert_true (low == -1.0);
  /* v8.onnx has no JSON: no band. */
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_int_equal (gt_roi_count (out, "vehicle-low"), 0);
  assert_int_equal (message_low_count (gst_message_get_structure (msg)), 0);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  g_object_set (h->element, "low-confidence", 0.5, NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &v8_160x100[0], 1e-6);
  assert_meta (out, 1, &v8_160x100[1], 1e-6);
  assert_int_equal (gt_roi_count (out, "vehicle-low"), 1);
  assert_meta_of (out, "vehicle-low", 0, 2, &v8_160x100[2], 1e-6);
  assert_int_equal (message_count (gst_message_get_structure (msg)), 2);
  assert_message_vehicle (gst_message_get_structure (msg), 1,
      &v8_160x100[1], 1e-6);
  assert_int_equal (message_low_count (gst_message_get_structure (msg)), 1);
  assert_message_vehicle_in (gst_message_get_structure (msg),
      "low-vehicles", 0, &v8_160x100[2], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* At or above confidence: no band. */
  g_object_set (h->element, "low-confidence", 0.7, NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_int_equal (gt_roi_count (out, "vehicle-low"), 0);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  assert_int_equal (take_warnings (NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* The model's own: confidence 0.85, low_confidence 0.5. */
  model_with_card ("v8", "banded", "{\"recommended\": {"
      "\"confidence\": 0.85, \"low_confidence\": 0.5}}");
  h = detect_harness ("banded.onnx", fmt, 160, 100, "tile", 1, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &v8_160x100[0], 1e-6);
  assert_int_equal (gt_roi_count (out, "vehicle-low"), 2);
  assert_meta_of (out, "vehicle-low", 0, 1, &v8_160x100[1], 1e-6);
  assert_meta_of (out, "vehicle-low", 1, 2, &v8_160x100[2], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- interval ---- */

static void
test_interval (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGBA;
  GstHarness *h;
  GstBus *bus;
  gint i;

  (void) state;
  NEED_MODELS ();
  h = detect_harness ("v8.onnx", fmt, 160, 100, "tile", 1, "interval", 4,
      NULL);
  bus = gt_bus (h->element);
  for (i = 0; i < 11; i++) {
    GstMessage *msg;
    GstBuffer *out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9),
        &msg);
    gboolean detected = i == 0 || i == 5 || i == 10;

    assert_int_equal (gt_roi_count (out, "vehicle"), detected ? 3 : 0);
    if (detected) {
      guint64 frame;

      assert_non_null (msg);
      assert_true (gst_structure_get_uint64 (gst_message_get_structure
              (msg), "frame", &frame));
      assert_int_equal (frame, i + 1);
      assert_meta (out, 0, &v8_160x100[0], 1e-6);
      gst_message_unref (msg);
    } else {
      assert_null (msg);
    }
    gst_buffer_unref (out);
  }
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- tiles ---- */

/* tile.onnx: one 60x40 box at the centre of its 64x64 input, at 0.9. */
static void
test_tiles (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;
  const Expect t0 = { 2, 12, 60, 40, 2400, 31.5, 31.5, 0.9f };
  const Expect t1 = { 34, 12, 60, 40, 2400, 63.5, 31.5, 0.9f };
  const Expect t2 = { 66, 12, 60, 40, 2400, 95.5, 31.5, 0.9f };
  /* One input: 128x64 scaled by 0.5 to 64x32 at (0, 16); the box's
   * 12..52 rows are clipped to the frame. */
  const Expect whole = { 4, 0, 120, 64, 7680, 63.5, 31.5, 0.9f };

  (void) state;
  NEED_MODELS ();
  /* 128x64 at scale 1 in 64x64 tiles overlapping by 32: three tiles at
   * x = 0, 32, 64, each seeing the box at its centre: 2..62, 34..94,
   * 66..126.  Neighbours overlap by IoU 28/92 = 0.30, IoS 28/60. */
  h = detect_harness ("tile.onnx", fmt, 128, 64, "scale", 1.0,
      "tile-overlap", 32, "nms-iou", 0.5, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 128, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      3);
  assert_int_equal (gt_roi_count (out, "vehicle"), 3);
  assert_meta (out, 0, &t0, 1e-6);
  assert_meta (out, 1, &t1, 1e-6);
  assert_meta (out, 2, &t2, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Merged at IoU 0.25: the middle one (equal confidence, later) goes,
   * the third overlaps nothing kept. */
  g_object_set (h->element, "nms-iou", 0.25, NULL);
  out = run (h, bus, plain_frame (fmt, 128, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &t0, 1e-6);
  assert_meta (out, 1, &t2, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Without tiles, the whole frame in one input. */
  g_object_set (h->element, "tile", 1, NULL);
  out = run (h, bus, plain_frame (fmt, 128, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      1);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &whole, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* A long frame: 1 + ceil((1000 - 64) / 32) = 31 tiles, the box 32
   * pixels further in each: at IoU 0.5 (IoU 0.30 between neighbours) all
   * 31 are kept, at 0.25 every other one. */
  h = detect_harness ("tile.onnx", fmt, 1000, 64, "scale", 1.0,
      "tile-overlap", 32, "nms-iou", 0.5, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 1000, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      31);
  assert_int_equal (gt_roi_count (out, "vehicle"), 31);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  g_object_set (h->element, "nms-iou", 0.25, NULL);
  out = run (h, bus, plain_frame (fmt, 1000, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 16);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  /* At most one a frame: room for 16 tiles' boxes, the 31 tiles' 16
   * distinct ones merged and the room grown (ASan would see an overrun);
   * the most confident, the first, is reported. */
  g_object_set (h->element, "max-detections", 1, NULL);
  out = run (h, bus, plain_frame (fmt, 1000, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      31);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &t0, 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* The scale when none is set: the model's JSON's, else by frame size;
 * the JSON's confidence too. */
static void
test_model_defaults (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;

  (void) state;
  NEED_MODELS ();
  /* 200x100 (under 1.5 megapixels) at scale 1: 64x64 tiles overlapping by
   * the default 48, 1 + ceil(136 / 16) = 10 by 1 + ceil(36 / 16) = 4. */
  h = detect_harness ("tile.onnx", fmt, 200, 100, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 200, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      40);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* 1600x1000 at scale 1/2: 128x128 tiles, 1 + ceil(1472 / 80) = 20 by
   * 1 + ceil(872 / 80) = 12. */
  h = detect_harness ("tile.onnx", fmt, 1600, 1000, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 1600, 1000, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      240);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* A JSON beside the model: scale 1/4 (200x100 is then one tile, the
   * frame scaled by 64/200) and confidence 0.95, above the box's 0.9. */
  model_with_card ("tile", "described", "{\n  \"input\": [64, 64],\n"
      "  \"confidence\": 0.95,\n  \"scale\" : 0.25\n}\n");
  h = detect_harness ("described.onnx", fmt, 200, 100, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 200, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      1);
  assert_int_equal (gt_roi_count (out, "vehicle"), 0);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  g_object_set (h->element, "confidence", 0.5, NULL);
  out = run (h, bus, plain_frame (fmt, 200, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* tile_overlap and nms_iou from the JSON: test_tiles' 128x64 case. */
  model_with_card ("tile", "described2", "{\"recommended\": {\"scale\": "
      "\"a text, not a number\", \"tile_overlap\": 32, \"nms_iou\": "
      "0.25}}");
  h = detect_harness ("described2.onnx", fmt, 128, 64, NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 128, 64, 0, 9, 9, 9), &msg);
  assert_int_equal (message_int (gst_message_get_structure (msg), "tiles"),
      3);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);

  /* pad_value: mean.onnx's red score over a 40x30 frame padded with grey
   * 114 to 64x64. */
  model_with_card ("mean", "grey", "{\"pad_value\": 114}");
  h = detect_harness ("grey.onnx", fmt, 40, 30, "confidence", 0.0,
      "classes", "0", NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 40, 30, 0, 200, 100, 50), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  {
    GstStructure *p = gst_video_region_of_interest_meta_get_param (gt_roi
        (out, "vehicle", 0), "libtrack/vehicle");
    gdouble conf, want = (1200 * 200 + 2896 * 114) / 255.0 / 4096;

    assert_true (gst_structure_get_double (p, "confidence", &conf));
    assert_true (fabs (conf - want) < 4e-5);
  }
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* Frames far smaller than the net's input are padded, not refused, with
 * tile=auto and off alike: at the input's centre, where v8.onnx's first
 * box (24..40 x 28..36) covers them, clipped to the frame. */
static void
test_tiny_frames (void **state)
{
  /* width, height, and the clipped box x, y, w, h */
  static const gint cases[][6] = {
    {1, 1, 0, 0, 1, 1},         /* at (31, 31) */
    {3, 2, 0, 0, 3, 2},         /* at (30, 31) */
    {2, 63, 0, 28, 2, 8},       /* at (31, 0) */
  };
  guint z, t;

  (void) state;
  NEED_MODELS ();
  for (z = 0; z < G_N_ELEMENTS (cases); z++)
    for (t = 0; t < 2; t++) {
      GstVideoFormat fmt = GST_VIDEO_FORMAT_xRGB;
      const gint *c = cases[z];
      GstHarness *h = detect_harness ("v8.onnx", fmt, c[0], c[1], "tile", t,
          NULL);
      GstBus *bus = gt_bus (h->element);
      GstMessage *msg;
      GstBuffer *out = run (h, bus, plain_frame (fmt, c[0], c[1], 3, 9, 9,
              9), &msg);
      GstVideoRegionOfInterestMeta *roi;

      assert_non_null (msg);
      assert_int_equal (message_int (gst_message_get_structure (msg),
              "tiles"), 1);
      assert_int_equal (gt_roi_count (out, "vehicle"), 1);
      roi = gt_roi (out, "vehicle", 0);
      assert_int_equal (roi->x, c[2]);
      assert_int_equal (roi->y, c[3]);
      assert_int_equal (roi->w, c[4]);
      assert_int_equal (roi->h, c[5]);
      gst_message_unref (msg);
      gst_buffer_unref (out);
      gst_object_unref (bus);
      gst_harness_teardown (h);
    }
}

/* ---- regions of interest ---- */

static void
test_roi (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_ABGR;
  GstHarness *h;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;
  gchar *text = NULL;

  (void) state;
  NEED_MODELS ();
  /* Around the first box's centre (79.5, 49.5) only, with a malformed
   * polygon first, skipped with a warning that names it. */
  h = detect_harness ("v8.onnx", fmt, 160, 100, "tile", 1, "roi",
      "1,2 3,4;50,30 110,30 110,70 50,70", NULL);
  bus = gt_bus (h->element);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 1);
  assert_meta (out, 0, &v8_160x100[0], 1e-6);
  assert_int_equal (message_count (gst_message_get_structure (msg)), 1);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  assert_int_equal (take_warnings (&text), 1);
  assert_non_null (strstr (text, "\"1,2 3,4\""));
  g_free (text);

  /* Two polygons, changed while playing: the second and third boxes
   * ((39.5, 69.5) and (119.5, 19.5)); the ids count the kept ones. */
  g_object_set (h->element, "roi", "30,60 50,60 40,80;100,0 140,0 140,40 "
      "100,40", NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 2);
  assert_meta (out, 0, &v8_160x100[1], 1e-6);
  assert_meta (out, 1, &v8_160x100[2], 1e-6);
  gst_message_unref (msg);
  gst_buffer_unref (out);

  /* Empty: the whole frame. */
  g_object_set (h->element, "roi", "", NULL);
  out = run (h, bus, plain_frame (fmt, 160, 100, 0, 9, 9, 9), &msg);
  assert_int_equal (gt_roi_count (out, "vehicle"), 3);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  assert_int_equal (take_warnings (NULL), 0);
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- bad models ---- */

static void
assert_start_error (const gchar * path, const gchar * what)
{
  GstElement *e = gst_element_factory_make ("vehicledetect", NULL);
  gchar *text = NULL;

  g_object_set (e, "model", path, NULL);
  assert_int_not_equal (gt_negotiate (e, "video/x-raw,format=RGB,width=64,"
          "height=48,framerate=25/1", &text), GST_FLOW_OK);
  assert_non_null (text);
  if (!strstr (text, path) || !strstr (text, what))
    fail_msg ("error \"%s\": expected the file %s and \"%s\"", text, path,
        what);
  g_free (text);
  gst_object_unref (e);
}

static void
test_bad_models (void **state)
{
  gchar *missing = gt_path ("no-such-model.onnx");
  gchar *textf = gt_path ("text-model.onnx");
  gchar *truncated = gt_path ("truncated-model.onnx");
  gchar *empty = gt_path ("empty-model.onnx");
  gchar *dir = gt_path ("directory-model.onnx");
  gchar *shape;
  gchar *data = NULL;
  gsize len;

  (void) state;
  assert_start_error (missing, "No such file or directory");
  assert_true (g_file_set_contents (textf, "this is not a model\n", -1,
          NULL));
  assert_start_error (textf, "not an ONNX model");
  assert_true (g_file_set_contents (empty, "", 0, NULL));
  assert_start_error (empty, "is empty");
  /* A directory cannot be read as a file. */
  g_mkdir_with_parents (dir, 0755);
  assert_start_error (dir, "Is a directory");
  if (models_dir) {
    gchar *v8 = model ("v8.onnx");

    /* Cut in the middle of its weights. */
    assert_true (g_file_get_contents (v8, &data, &len, NULL));
    assert_true (g_file_set_contents (truncated, data, len / 2, NULL));
    assert_start_error (truncated, "truncated");
    g_free (data);
    g_free (v8);
    /* A net whose output is in no layout: the shape is named. */
    shape = model ("shape4.onnx");
    assert_start_error (shape, "[1, 2, 3, 4]");
    g_free (shape);
  }
  g_free (missing);
  g_free (textf);
  g_free (truncated);
  g_free (empty);
  g_free (dir);
}

/* ---- the project's model ---- */

static void
test_project_model (void **state)
{
  gchar *path = g_build_filename (LT_SOURCE_DIR, "models", "vehicles.onnx",
      NULL);
  lt_dnn *dnn;
  lt_letterbox lb;
  lt_rect whole = { 0, 0, 0, 0 };
  const float *data;
  const int *dims;
  gint w, h, ndims;
  GstHarness *harness;
  GstBus *bus;
  GstMessage *msg;
  GstBuffer *out;

  (void) state;
  if (!g_file_test (path, G_FILE_TEST_IS_REGULAR)) {
    fprintf (stderr, "%s is not there yet: skipped\n", path);
    g_free (path);
    skip ();
  }
  /* OpenCV 4.6 imports it; its output is the contract's [1, 4 + 1, N]. */
  assert_int_equal (lt_dnn_new (path, &dnn), 0);
  assert_int_equal (lt_dnn_input_size (dnn, &w, &h), 0);
  assert_true (w > 0 && h > 0);
  whole.width = w;
  whole.height = h;
  assert_int_equal (lt_letterbox_fit (&whole, w, h, 0, &lb), 0);
  assert_int_equal (lt_dnn_run (dnn, NULL, &lb, &data, &dims, &ndims), 0);
  assert_int_equal (ndims, 3);
  assert_int_equal (dims[0], 1);
  assert_int_equal (dims[1], 5);
  assert_true (dims[2] > 0);
  lt_dnn_free (dnn);
  g_free (path);

  /* The element finds it with no model set and no environment: beside the
   * built plugin. */
  harness = gt_harness_new ("vehicledetect", GST_VIDEO_FORMAT_RGB, 320, 240,
      "post-messages", TRUE, NULL);
  bus = gt_bus (harness->element);
  out = run (harness, bus, plain_frame (GST_VIDEO_FORMAT_RGB, 320, 240, 0,
          128, 128, 128), &msg);
  assert_non_null (msg);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_ERROR, NULL), 0);
  gst_message_unref (msg);
  gst_buffer_unref (out);
  gst_object_unref (bus);
  gst_harness_teardown (harness);
}

/* ---- vehicledetect ! templatetrack as vehicleextract ! templatetrack ---- */

/* v8.onnx's three boxes in a 320x240 frame (scale 0.2, at (0, 8)):
 * (120,100,80,40), (60,140,40,40), (215,45,50,30). */
static const gint boxes_320[3][4] = {
  {120, 100, 80, 40}, {60, 140, 40, 40}, {215, 45, 50, 30},
};

static GstBuffer *
scene_frame (void)
{
  GstBuffer *buf = gt_frame_new (GST_VIDEO_FORMAT_RGB, 320, 240, 0, NULL);
  GstVideoFrame f;
  gint x, y, i;

  gt_map (buf, GST_VIDEO_FORMAT_RGB, 320, 240, &f, GST_MAP_WRITE);
  for (y = 0; y < 240; y++)
    for (x = 0; x < 320; x++) {
      guint8 v = gt_texture (7, x, y);

      gt_put (&f, x, y, v, v, v);
    }
  /* Painted vehicles where the net reports them, textured inside too so
   * that a template on them has one best match. */
  for (i = 0; i < 3; i++)
    for (y = boxes_320[i][1]; y < boxes_320[i][1] + boxes_320[i][3]; y++)
      for (x = boxes_320[i][0]; x < boxes_320[i][0] + boxes_320[i][2]; x++)
        gt_put (&f, x, y, 255, gt_texture (9, x, y) / 4, 0);
  gst_video_frame_unmap (&f);
  return buf;
}

typedef struct
{
  gint id, x, y;
} Track;

static gint
track_cmp (gconstpointer a, gconstpointer b)
{
  const Track *p = a, *q = b;

  return p->x != q->x ? p->x - q->x : p->y - q->y;
}

/* The tracks of each of n frames through "DETECTOR ! templatetrack
 * mode=auto", sorted by position: n x 3 Tracks (id 0 where fewer). */
static void
tracks_through (const gchar * detector, gint frames, Track * out)
{
  gchar *launch = g_strdup_printf ("%s ! templatetrack mode=auto "
      "template-size=16 post-messages=true", detector);
  GstHarness *h = gst_harness_new_parse (launch);
  GstBus *bus = gst_bus_new ();
  gint f;

  gst_element_set_bus (h->element, bus);
  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=320,"
      "height=240,framerate=25/1");
  for (f = 0; f < frames; f++) {
    GstBuffer *o = gt_run (h, scene_frame ());
    GstMessage *msg = gt_pop_element (bus, "templatetrack");
    const GValue *list;
    guint i, n;
    Track *t = out + f * 3;

    assert_non_null (msg);
    memset (t, 0, 3 * sizeof *t);
    list = gst_structure_get_value (gst_message_get_structure (msg),
        "tracks");
    n = gst_value_array_get_size (list);
    assert_true (n <= 3);
    for (i = 0; i < n; i++) {
      const GstStructure *s =
          gst_value_get_structure (gst_value_array_get_value (list, i));

      gst_structure_get_int (s, "id", &t[i].id);
      gst_structure_get_int (s, "x", &t[i].x);
      gst_structure_get_int (s, "y", &t[i].y);
    }
    qsort (t, n, sizeof *t, track_cmp);
    gst_message_unref (msg);
    gst_buffer_unref (o);
  }
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_ERROR |
          GST_MESSAGE_WARNING, NULL), 0);
  gst_element_set_bus (h->element, NULL);
  gst_object_unref (bus);
  gst_harness_teardown (h);
  g_free (launch);
}

static void
test_with_templatetrack (void **state)
{
  enum { FRAMES = 12 };
  Track ref[FRAMES * 3], det[FRAMES * 3], gap[FRAMES * 3];
  gchar *v8 = NULL, *line;
  gint f, i;

  (void) state;
  NEED_MODELS ();
  v8 = model ("v8.onnx");
  tracks_through ("vehicleextract min-width=8 min-height=8 max-width=100 "
      "max-height=100", FRAMES, ref);
  line = g_strdup_printf ("vehicledetect model=%s tile=off", v8);
  tracks_through (line, FRAMES, det);
  g_free (line);
  /* Detections on frames 1, 6, 11 only: templatetrack carries the tracks
   * over the frames without metas. */
  line = g_strdup_printf ("vehicledetect model=%s tile=off interval=4", v8);
  tracks_through (line, FRAMES, gap);
  g_free (line);
  g_free (v8);

  /* Every vehicle tracked from the first frame, at its centre (rounded
   * as templatetrack rounds vehicleextract's centroids). */
  for (i = 0; i < 3; i++)
    assert_int_not_equal (ref[i].id, 0);
  for (f = 0; f < FRAMES; f++)
    for (i = 0; i < 3; i++) {
      const Track *r = &ref[f * 3 + i], *d = &det[f * 3 + i],
          *g = &gap[f * 3 + i];

      assert_int_equal (r->x, d->x);
      assert_int_equal (r->y, d->y);
      assert_int_not_equal (d->id, 0);
      assert_int_equal (r->x, g->x);
      assert_int_equal (r->y, g->y);
      assert_int_not_equal (g->id, 0);
    }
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
    cmocka_unit_test (test_v8_every_format),
    cmocka_unit_test (test_v8_odd_size),
    cmocka_unit_test (test_letterbox_pixels),
    cmocka_unit_test (test_input_size),
    cmocka_unit_test (test_v5_and_classes),
    cmocka_unit_test (test_v8_classes_and_confidence),
    cmocka_unit_test (test_low_confidence),
    cmocka_unit_test (test_interval),
    cmocka_unit_test (test_tiles),
    cmocka_unit_test (test_model_defaults),
    cmocka_unit_test (test_tiny_frames),
    cmocka_unit_test (test_roi),
    cmocka_unit_test (test_bad_models),
    cmocka_unit_test (test_project_model),
    cmocka_unit_test (test_with_templatetrack),
    cmocka_unit_test (test_no_glib_criticals),
  };

  gt_init ("vehicledetect");
  return cmocka_run_group_tests (tests, make_models, NULL);
}
