/* Element tests of templatetrack: targets from the property, navigation
 * clicks, action signals and upstream vehicleextract metadata; track ROI
 * metadata, bus messages, the MOTChallenge and statistics files read back
 * with exact values; every format, odd sizes, padded strides; drawing;
 * renegotiation; properties and their ranges. */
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
#include <libtrack/libtrack.h>

#include "gst-test.h"

static const GstVideoFormat all_formats[] = {
  GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_BGR, GST_VIDEO_FORMAT_RGBx,
  GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR,
  GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA, GST_VIDEO_FORMAT_ARGB,
  GST_VIDEO_FORMAT_ABGR, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_I420,
  GST_VIDEO_FORMAT_NV12,
};

/* Grey texture with a textured ps x ps square at (px, py) (ps 0: none). */
static GstBuffer *
scene (GstVideoFormat fmt, gint w, gint h, gint pad, gint px, gint py,
    gint ps)
{
  GstBuffer *buf = gt_frame_new (fmt, w, h, pad, NULL);
  GstVideoFrame f;
  gint x, y;

  gt_map (buf, fmt, w, h, &f, GST_MAP_WRITE);
  for (y = 0; y < h; y++)
    for (x = 0; x < w; x++) {
      guint8 v = x >= px && x < px + ps && y >= py && y < py + ps ?
          gt_texture (2, x - px, y - py) : gt_texture (1, x, y);

      gt_put (&f, x, y, v, v, v);
    }
  gst_video_frame_unmap (&f);
  return buf;
}

static void
assert_track (GstBuffer * buf, guint index, gint id, gint x, gint y, gint n,
    gdouble score)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, "track", index);
  GstStructure *s;
  gint vid, vx, vy;
  gdouble vs;

  assert_non_null (roi);
  assert_int_equal (roi->x, x - n / 2);
  assert_int_equal (roi->y, y - n / 2);
  assert_int_equal (roi->w, n);
  assert_int_equal (roi->h, n);
  assert_int_equal (roi->id, id);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/track");
  assert_non_null (s);
  assert_true (gst_structure_get_int (s, "id", &vid));
  assert_true (gst_structure_get_int (s, "x", &vx));
  assert_true (gst_structure_get_int (s, "y", &vy));
  assert_true (gst_structure_get_double (s, "score", &vs));
  assert_int_equal (vid, id);
  assert_int_equal (vx, x);
  assert_int_equal (vy, y);
  assert_true (vs == score);
}

/* A track with the box of a vehicle: its meta's box, centre and
 * confidence. */
static void
assert_track_box (GstBuffer * buf, guint index, gint id, gint x, gint y,
    gint bx, gint by, gint bw, gint bh, gdouble confidence)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, "track", index);
  GstStructure *s;
  gint vx, vy;
  gdouble vc;

  assert_non_null (roi);
  assert_int_equal (roi->id, id);
  assert_int_equal (roi->x, bx);
  assert_int_equal (roi->y, by);
  assert_int_equal (roi->w, bw);
  assert_int_equal (roi->h, bh);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/track");
  assert_non_null (s);
  assert_true (gst_structure_get_int (s, "x", &vx));
  assert_true (gst_structure_get_int (s, "y", &vy));
  assert_true (gst_structure_get_double (s, "confidence", &vc));
  assert_int_equal (vx, x);
  assert_int_equal (vy, y);
  assert_true (fabs (vc - confidence) < 1e-9);
}

static void
run_expect_tracks (GstHarness * h, GstBuffer * in, guint count)
{
  GstBuffer *out = gt_run (h, in);

  assert_int_equal (gt_roi_count (out, "track"), count);
  gst_buffer_unref (out);
}

static gint
add_target (GstElement * e, gint x, gint y)
{
  gint id = 0;

  g_signal_emit_by_name (e, "add-target", x, y, &id);
  return id;
}

static gboolean
remove_target (GstElement * e, gint id)
{
  gboolean ok = FALSE;

  g_signal_emit_by_name (e, "remove-target", id, &ok);
  return ok;
}

/* The confidence of the index-th track meta. */
static gdouble
conf_of (GstBuffer * buf, guint index)
{
  GstVideoRegionOfInterestMeta *roi = gt_roi (buf, "track", index);
  gdouble c = -1;

  gst_structure_get_double (gst_video_region_of_interest_meta_get_param (roi,
          "libtrack/track"), "confidence", &c);
  return c;
}

/* ---- properties ---- */

static void
test_property_docs_and_defaults (void **state)
{
  GstElement *e = gst_element_factory_make ("templatetrack", NULL);
  GParamSpec **specs;
  guint n, i, own = 0;
  gdouble alpha, max_score;
  gint tsize, ssize, maxt, mode, search;
  gboolean draw, post, qos;
  gchar *targets, *tl, *sl;
  guint expiry;

  (void) state;
  specs = g_object_class_list_properties (G_OBJECT_GET_CLASS (e), &n);
  for (i = 0; i < n; i++) {
    if (specs[i]->owner_type != G_OBJECT_TYPE (e))
      continue;
    own++;
    assert_true (strlen (g_param_spec_get_blurb (specs[i])) > 10);
    assert_true (strlen (g_param_spec_get_nick (specs[i])) > 2);
  }
  g_free (specs);
  /* lines and metres-per-pixel since issue 12, memory and
   * min-relative-size since issue 11 */
  assert_int_equal (own, 22);
  /* Every frame is analysed, late or not. */
  g_object_get (e, "qos", &qos, NULL);
  assert_false (qos);

  g_object_get (e, "alpha", &alpha, "max-score", &max_score,
      "template-size", &tsize, "search-size", &ssize, "max-targets", &maxt,
      "mode", &mode, "targets", &targets, "draw", &draw,
      "tracks-location", &tl, "stats-location", &sl, "post-messages", &post,
      "expiry", &expiry, "search-mode", &search, NULL);
  assert_int_equal (expiry, 30);
  {
    guint coast, hits, frames;
    gboolean sparse;
    guint memory;
    gdouble min_size;

    g_object_get (e, "max-coast", &coast, "confirm-hits", &hits,
        "confirm-frames", &frames, "sparse-detections", &sparse,
        "memory", &memory, "min-relative-size", &min_size, NULL);
    assert_int_equal (coast, 30);
    assert_int_equal (memory, 150);
    assert_true (min_size == 0.3);
    assert_int_equal (hits, 3);
    assert_int_equal (frames, 5);
    assert_true (sparse);
    /* expiry is max-coast's old name. */
    g_object_set (e, "expiry", 7, NULL);
    g_object_get (e, "max-coast", &coast, NULL);
    assert_int_equal (coast, 7);
    g_object_set (e, "expiry", 30, NULL);
  }
  assert_int_equal (search, 1);  /* predictive, since issue 11 */
  assert_true (alpha == LT_DEFAULT_ALPHA);
  assert_true (alpha == 0.025);
  assert_true (max_score == 0.0);
  assert_int_equal (tsize, 0);
  assert_int_equal (ssize, 0);
  assert_int_equal (maxt, 64);
  assert_int_equal (mode, 2);   /* both */
  assert_null (targets);
  assert_false (draw);
  assert_null (tl);
  assert_null (sl);
  assert_false (post);
  gst_object_unref (e);
}

static void
test_property_ranges (void **state)
{
  GstElement *e = gst_element_factory_make ("templatetrack", NULL);
  gint w0 = gt_warnings (), v;
  gdouble d;

  (void) state;
  g_object_set (e, "alpha", 0.5, NULL);
  g_object_set (e, "alpha", 1.5, NULL);
  g_object_set (e, "alpha", -0.1, NULL);
  g_object_get (e, "alpha", &d, NULL);
  assert_true (d == 0.5);
  g_object_set (e, "max-score", 300.0, NULL);
  g_object_get (e, "max-score", &d, NULL);
  assert_true (d == 0.0);
  g_object_set (e, "template-size", 256, NULL);
  g_object_get (e, "template-size", &v, NULL);
  assert_int_equal (v, 0);
  g_object_set (e, "search-size", -1, NULL);
  g_object_get (e, "search-size", &v, NULL);
  assert_int_equal (v, 0);
  g_object_set (e, "max-targets", 0, NULL);
  g_object_get (e, "max-targets", &v, NULL);
  assert_int_equal (v, 64);
  g_object_set (e, "mode", 7, NULL);
  g_object_get (e, "mode", &v, NULL);
  assert_int_equal (v, 2);
  assert_int_equal (gt_warnings (), w0 + 7);

  /* In range: taken. */
  g_object_set (e, "template-size", 255, "search-size", 65536,
      "max-targets", 4096, NULL);
  gst_util_set_object_arg (G_OBJECT (e), "mode", "manual");
  g_object_get (e, "mode", &v, NULL);
  assert_int_equal (v, 0);
  g_object_get (e, "max-targets", &v, NULL);
  assert_int_equal (v, 4096);
  assert_int_equal (gt_warnings (), w0 + 7);
  gst_object_unref (e);
}

/* ---- tracking on every format, size and stride ---- */

typedef struct
{
  gint w, h, pad, n;            /* frame, padding, template size */
  gint px, py, ps, dx, dy;      /* the patch and its motion per frame */
} Case;

static void
test_track_every_format (void **state)
{
  static const Case cases[] = {
    /* 96x64: N_t 16, search 9 (+-4). */
    {96, 64, 0, 16, 30, 20, 24, 3, 2},
    {96, 64, 11, 16, 30, 20, 24, -4, 3},
    /* 33x17 with an 8-pixel template, search 3 (+-1); default strides pad
     * (RGB rows of 99 bytes take 100, GRAY8 rows of 33 take 36). */
    {33, 17, 0, 8, 10, 3, 10, 1, 1},
    {33, 17, 5, 8, 10, 3, 10, 1, 1},
  };
  guint f, c;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (all_formats); f++) {
    for (c = 0; c < G_N_ELEMENTS (cases); c++) {
      const Case *k = &cases[c];
      GstVideoFormat fmt = all_formats[f];
      gint x0 = k->px + k->ps / 2, y0 = k->py + k->ps / 2;
      gchar *targets = g_strdup_printf ("%d,%d", x0, y0);
      GstHarness *h = gt_harness_new ("templatetrack", fmt, k->w, k->h, "targets", targets,
          "template-size", k->n == 16 ? 0 : k->n, NULL);
      gint i;

      for (i = 0; i < 3; i++) {
        GstBuffer *in = scene (fmt, k->w, k->h, k->pad, k->px + i * k->dx,
            k->py + i * k->dy, k->ps);
        GstBuffer *ref = gst_buffer_copy_deep (in), *out;
        GstMapInfo m1, m2;

        out = gt_run (h, in);
        assert_int_equal (gt_roi_count (out, "track"), 1);
        assert_track (out, 0, 1, x0 + i * k->dx, y0 + i * k->dy, k->n, 0.0);
        /* draw=false: the picture is untouched, padding included. */
        gst_buffer_map (out, &m1, GST_MAP_READ);
        gst_buffer_map (ref, &m2, GST_MAP_READ);
        assert_int_equal (m1.size, m2.size);
        assert_memory_equal (m1.data, m2.data, m1.size);
        gst_buffer_unmap (out, &m1);
        gst_buffer_unmap (ref, &m2);
        gst_buffer_unref (ref);
        gst_buffer_unref (out);
      }
      gst_harness_teardown (h);
      g_free (targets);
    }
  }
}

/* ---- navigation clicks ---- */

static void
test_click (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_I420;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, NULL);
  GstEvent *ev;
  GstBuffer *out;
  gint button;
  gdouble x, y;

  (void) state;
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24), 0);

  /* A left click at (45.7, 34.2): pixel (45, 34) of the next frame. */
  assert_true (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_press (1, 45.7, 34.2, 0)));
  /* It goes on upstream, for whoever else wants it (after the events the
   * element sent upstream itself). */
  while ((ev = gst_harness_try_pull_upstream_event (h)) &&
      GST_EVENT_TYPE (ev) != GST_EVENT_NAVIGATION)
    gst_event_unref (ev);
  assert_non_null (ev);
  assert_int_equal (gst_navigation_event_get_type (ev),
      GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS);
  assert_true (gst_navigation_event_parse_mouse_button_event (ev, &button, &x,
          &y));
  assert_int_equal (button, 1);
  gst_event_unref (ev);

  out = gt_run (h, scene (fmt, 96, 64, 0, 33, 22, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 1, 45, 34, 16, 0.0);
  gst_buffer_unref (out);
  /* It follows the patch that was under it. */
  out = gt_run (h, scene (fmt, 96, 64, 0, 36, 24, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 1, 48, 36, 16, 0.0);
  gst_buffer_unref (out);

  /* A second click elsewhere, then a right click near the first track:
   * the nearest one goes, the other stays. */
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (1, 80, 50, 0));
  out = gt_run (h, scene (fmt, 96, 64, 0, 39, 26, 24));
  assert_int_equal (gt_roi_count (out, "track"), 2);
  assert_track (out, 0, 1, 51, 38, 16, 0.0);
  assert_track (out, 1, 2, 80, 50, 16, 0.0);
  gst_buffer_unref (out);
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (3, 60, 40, 0));
  out = gt_run (h, scene (fmt, 96, 64, 0, 39, 26, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 2, 80, 50, 16, 0.0);
  gst_buffer_unref (out);

  /* Other buttons, releases and clicks outside the frame do nothing. */
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (2, 20, 20, 0));
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_release (1, 20, 20, 0));
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (1, 96, 20, 0));
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (1, -1, 20, 0));
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 39, 26, 24), 1);

  /* In mode auto clicks do not add targets, but right clicks remove. */
  gst_util_set_object_arg (G_OBJECT (h->element), "mode", "auto");
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (1, 20, 20, 0));
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 39, 26, 24), 1);
  gst_harness_push_upstream_event (h,
      gst_navigation_event_new_mouse_button_press (3, 20, 20, 0));
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 39, 26, 24), 0);
  gst_harness_teardown (h);
}

/* ---- action signals ---- */

static gpointer
add_from_thread (gpointer data)
{
  return GINT_TO_POINTER (add_target (data, 20, 40));
}

static void
test_signals (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, NULL);
  GstBus *bus = gt_bus (h->element);
  GstElement *e = h->element;
  GstBuffer *out;
  GThread *thread;
  gchar *text = NULL;
  gint id;

  (void) state;
  /* Before the first frame the size is not known: queued. */
  assert_int_equal (add_target (e, 42, 32), 1);
  assert_int_equal (add_target (e, 10, 10), 2);
  /* Not yet added: dropped from the queue. */
  assert_true (remove_target (e, 2));
  out = gt_run (h, scene (fmt, 96, 64, 0, 30, 20, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 1, 42, 32, 16, 0.0);
  gst_buffer_unref (out);

  assert_false (remove_target (e, 99));
  assert_false (remove_target (e, 2));
  /* Outside the frame: refused, no id used. */
  assert_int_equal (add_target (e, -1, 5), -1);
  assert_int_equal (add_target (e, 96, 5), -1);
  assert_int_equal (add_target (e, 5, 64), -1);
  /* From another thread. */
  thread = g_thread_new ("add", add_from_thread, e);
  assert_int_equal (GPOINTER_TO_INT (g_thread_join (thread)), 3);
  out = gt_run (h, scene (fmt, 96, 64, 0, 30, 20, 24));
  assert_int_equal (gt_roi_count (out, "track"), 2);
  assert_track (out, 0, 1, 42, 32, 16, 0.0);
  assert_track (out, 1, 3, 20, 40, 16, 0.0);
  gst_buffer_unref (out);

  assert_true (remove_target (e, 1));
  out = gt_run (h, scene (fmt, 96, 64, 0, 30, 20, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 3, 20, 40, 16, 0.0);
  gst_buffer_unref (out);

  /* Near the corner: taken, its template cut inside the frame and its box
   * (the template's square centred there) clipped to it (before issue 11:
   * refused with a warning). */
  id = add_target (e, 2, 2);
  assert_int_equal (id, 4);
  out = gt_run (h, scene (fmt, 96, 64, 0, 30, 20, 24));
  assert_int_equal (gt_roi_count (out, "track"), 2);
  assert_track_box (out, 1, 4, 2, 2, 0, 0, 10, 10, 1.0);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, &text), 0);
  g_free (text);
  assert_true (remove_target (e, 4));

  g_signal_emit_by_name (e, "clear-targets");
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24), 0);
  assert_false (remove_target (e, 3));

  /* clear-targets also drops what is queued. */
  assert_int_equal (add_target (e, 42, 32), 5);
  g_signal_emit_by_name (e, "clear-targets");
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24), 0);

  /* Mode auto: add-target is refused. */
  gst_util_set_object_arg (G_OBJECT (e), "mode", "auto");
  assert_int_equal (add_target (e, 42, 32), -1);
  gst_util_set_object_arg (G_OBJECT (e), "mode", "manual");
  assert_int_equal (add_target (e, 42, 32), 6);
  run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24), 1);

  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- targets from an upstream vehicleextract ---- */

/* Unsaturated textured ground with textured red vehicles (24 x 20) at the
 * given top-left corners. */
static GstBuffer *
road (gint n, const gint (*pos)[2])
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_RGB;
  GstBuffer *buf = gt_frame_new (fmt, 160, 120, 0, NULL);
  GstVideoFrame f;
  gint x, y, i;

  gt_map (buf, fmt, 160, 120, &f, GST_MAP_WRITE);
  for (y = 0; y < 120; y++)
    for (x = 0; x < 160; x++) {
      guint8 v = 60 + gt_texture (1, x, y) / 2;

      gt_put (&f, x, y, v, v, v);
    }
  for (i = 0; i < n; i++)
    for (y = 0; y < 20; y++)
      for (x = 0; x < 24; x++) {
        guint8 t = gt_texture (3 + i, x, y) / 4;

        gt_put (&f, pos[i][0] + x, pos[i][1] + y, 150 + t, t / 4, t / 4);
      }
  gst_video_frame_unmap (&f);
  return buf;
}

static void
test_auto_targets (void **state)
{
  GstHarness *h = gst_harness_new_parse ("vehicleextract ! templatetrack "
      "post-messages=true");
  GstBus *bus = gt_bus (h->element);
  gint k;

  (void) state;
  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=160,"
      "height=120,framerate=25/1");
  /* Two vehicles moving by (4, 2) and (-2, 1) a frame.  160x120: N_t 16,
   * search 16.  Each becomes one track at its centre of gravity (51.5,
   * 39.5) -> (52, 40) and (121.5, 89.5) -> (122, 90), and stays one track:
   * never a second one for a vehicle already tracked. */
  for (k = 0; k < 6; k++) {
    const gint pos[2][2] = { {40 + 4 * k, 30 + 2 * k}, {110 - 2 * k, 80 + k} };
    GstBuffer *out = gt_run (h, road (2, pos));
    GstMessage *msg;
    gint64 total;
    gint in_view;

    assert_int_equal (gt_roi_count (out, "vehicle"), 2);       /* kept */
    assert_int_equal (gt_roi_count (out, "track"), 2);
    /* The vehicle's box; confidence 1 (vehicleextract's detections have
     * none) times the match's 1 - score / 32. */
    assert_track_box (out, 0, 1, 52 + 4 * k, 40 + 2 * k, 40 + 4 * k,
        30 + 2 * k, 24, 20, conf_of (out, 0));
    assert_track_box (out, 1, 2, 122 - 2 * k, 90 + k, 110 - 2 * k, 80 + k,
        24, 20, conf_of (out, 1));
    assert_true (conf_of (out, 0) > 0.5 && conf_of (out, 0) <= 1.0);
    gst_buffer_unref (out);
    msg = gt_pop_element (bus, "templatetrack");
    assert_non_null (msg);
    assert_true (gst_structure_get_int (gst_message_get_structure (msg),
            "in-view", &in_view));
    assert_true (gst_structure_get_int64 (gst_message_get_structure (msg),
            "total", &total));
    assert_int_equal (in_view, 2);
    assert_int_equal (total, 2);
    gst_message_unref (msg);
  }
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

static void
test_auto_targets_entering (void **state)
{
  GstHarness *h = gst_harness_new_parse ("vehicleextract ! templatetrack");
  GstElement *tt = gst_harness_find_element (h, "templatetrack");
  const gint at_edge[1][2] = { {0, 50} }, near[1][2] = { {4, 50} },
      inside[1][2] = { {8, 50} };
  GstBuffer *out;

  (void) state;
  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=160,"
      "height=120,framerate=25/1");
  /* Touching the edge: taken as soon as it is seen (the first frame's
   * vehicles are confirmed at once), at its box's centre (12, 60), and
   * followed as it comes in (before issue 11 it was taken only once its
   * template was search / 2 + 1 from the edge, at x = 8). */
  out = gt_run (h, road (1, at_edge));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track_box (out, 0, 1, 12, 60, 0, 50, 24, 20, conf_of (out, 0));
  gst_buffer_unref (out);
  out = gt_run (h, road (1, near));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track_box (out, 0, 1, 16, 60, 4, 50, 24, 20, conf_of (out, 0));
  gst_buffer_unref (out);
  out = gt_run (h, road (1, inside));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track_box (out, 0, 1, 20, 60, 8, 50, 24, 20, conf_of (out, 0));
  gst_buffer_unref (out);

  /* Mode manual ignores the vehicles. */
  g_signal_emit_by_name (tt, "clear-targets");
  gst_util_set_object_arg (G_OBJECT (tt), "mode", "manual");
  run_expect_tracks (h, road (1, inside), 0);
  run_expect_tracks (h, road (1, inside), 0);
  /* max-targets bounds what auto takes (read at start). */
  gst_object_unref (tt);
  gst_harness_teardown (h);

  h = gst_harness_new_parse ("vehicleextract ! templatetrack max-targets=1");
  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=160,"
      "height=120,framerate=25/1");
  {
    const gint two[2][2] = { {40, 30}, {110, 80} };

    out = gt_run (h, road (2, two));
    assert_int_equal (gt_roi_count (out, "track"), 1);
    assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20, 1.0);
    gst_buffer_unref (out);
  }
  gst_harness_teardown (h);
}

/* "vehicle" metadata from any detector, however odd, is used with care. */
static void
test_auto_targets_foreign_metas (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 160, 120, NULL);
  GstBuffer *in = scene (fmt, 160, 120, 0, 0, 0, 0), *out;
  GstVideoRegionOfInterestMeta *roi;

  (void) state;
  /* A centre that is not a number: the box's centre (51.5, 39.5). */
  roi = gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 40, 30,
      24, 20);
  gst_video_region_of_interest_meta_add_param (roi,
      gst_structure_new ("libtrack/vehicle", "cx", G_TYPE_DOUBLE, (gdouble) NAN,
          "cy", G_TYPE_DOUBLE, 35.0, NULL));
  /* No parameters: the box's centre (109.5, 69.5). */
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 100, 60, 20,
      20);
  /* Empty, outside the frame, or beyond its edge: skipped. */
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 10, 10, 0, 5);
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 1000, 10, 20,
      20);
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 150, 10,
      G_MAXUINT - 100, 20);
  /* The first one again, seen by a second detector: not a second track. */
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 42, 32, 10,
      10);
  /* Not a vehicle. */
  gst_buffer_add_video_region_of_interest_meta (in, "person", 60, 80, 20, 20);

  out = gt_run (h, in);
  assert_int_equal (gt_roi_count (out, "track"), 2);
  assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20, 1.0);
  assert_track_box (out, 1, 2, 110, 70, 100, 60, 20, 20, 1.0);
  assert_int_equal (gt_roi_count (out, "vehicle"), 6);
  assert_int_equal (gt_roi_count (out, "person"), 1);
  gst_buffer_unref (out);
  gst_harness_teardown (h);
}

/* roi: only the vehicles whose centre lies inside a polygon become
 * targets; a malformed polygon is skipped with a warning naming it; a
 * designated target is not restricted. */
static void
test_auto_targets_roi (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 160, 120, "roi",
      "0,0 80,0 80,120 0,120;1,1 2,2", NULL);
  GstBus *bus = gt_bus (h->element);
  GstBuffer *in = scene (fmt, 160, 120, 0, 0, 0, 0), *out;
  gchar *text = NULL;
  gint id, k;

  (void) state;
  /* Centres (51.5, 39.5), inside, and (109.5, 69.5), outside.  The first
   * frame's vehicles are confirmed at once. */
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 40, 30, 24,
      20);
  gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 100, 60, 20,
      20);
  out = gt_run (h, in);
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20, 1.0);
  gst_buffer_unref (out);
  assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, &text), 1);
  assert_non_null (strstr (text, "\"1,1 2,2\""));
  g_free (text);

  /* A click-like target outside the region is taken. */
  g_signal_emit_by_name (h->element, "add-target", 140, 20, &id);
  assert_int_equal (id, 2);
  /* The region widened while playing: the second vehicle too, a tentative
   * track until its third detection, then reported (the first coasts). */
  g_object_set (h->element, "roi", "0,0 160,0 160,120 0,120", NULL);
  for (k = 0; k < 3; k++) {
    in = scene (fmt, 160, 120, 0, 0, 0, 0);
    gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 100, 60, 20,
        20);
    out = gt_run (h, in);
    assert_int_equal (gt_roi_count (out, "track"), k < 2 ? 2 : 3);
    if (k == 2) {
      assert_int_equal (gt_roi (out, "track", 2)->id, 3);
      assert_int_equal (gt_roi (out, "track", 2)->x, 100);
      assert_int_equal (gt_roi (out, "track", 2)->y, 60);
    }
    gst_buffer_unref (out);
  }
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* A target taken from a vehicle coasts through max-coast frames with no
 * vehicle matching it and ends on the next; one designated by a signal
 * stays.  (Before issue 11, expiry=0 kept both; max-coast 0 now ends the
 * vehicle's track on its first frame without a detection.) */
static void
test_auto_targets_expiry (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  guint expiry[2] = { 3, 0 }, r;

  (void) state;
  for (r = 0; r < 2; r++) {
    GstHarness *h = gt_harness_new ("templatetrack", fmt, 160, 120, NULL);
    gint k;

    /* Every frame is a detector's verdict, empty ones too. */
    g_object_set (h->element, "expiry", expiry[r], "sparse-detections",
        FALSE, NULL);
    assert_int_equal (add_target (h->element, 110, 70), 1);
    for (k = 0; k < 12; k++) {
      GstBuffer *in = scene (fmt, 160, 120, 0, 0, 0, 0), *out;
      guint want = 2;

      /* A vehicle (box centre (51.5, 39.5) -> (52, 40)) on frames 0-2. */
      if (k < 3)
        gst_buffer_add_video_region_of_interest_meta (in, "vehicle", 40, 30,
            24, 20);
      out = gt_run (h, in);
      /* Coasting on frames 3, 4 and 5, it ends on frame 6 (on frame 3
       * with max-coast 0); its confidence falls by 1 / (max-coast + 1) a
       * frame. */
      if (k >= 3 + (gint) expiry[r])
        want = 1;
      assert_int_equal (gt_roi_count (out, "track"), want);
      assert_track (out, 0, 1, 110, 70, 16, 0.0);
      if (want == 2)
        assert_track_box (out, 1, 2, 52, 40, 40, 30, 24, 20,
            k < 3 ? 1.0 : 1.0 - (k - 2) / (expiry[r] + 1.0));
      gst_buffer_unref (out);
    }
    gst_harness_teardown (h);
  }
}

/* A "vehicle" meta with a confidence. */
static void
add_vehicle (GstBuffer * buf, const gchar * type, gint x, gint y, gint w,
    gint h, gdouble confidence)
{
  GstVideoRegionOfInterestMeta *roi =
      gst_buffer_add_video_region_of_interest_meta (buf, type, x, y, w, h);

  gst_video_region_of_interest_meta_add_param (roi,
      gst_structure_new ("libtrack/vehicle", "confidence", G_TYPE_DOUBLE,
          confidence, NULL));
}

/* "vehicle-low" metas (vehicledetect's low-confidence band) keep a track
 * that a "vehicle" started, in the second pass: it follows them, does not
 * coast, and its confidence is theirs; they never start a track, however
 * confident, and a frame with only such metas is a detector's verdict. */
static void
test_auto_targets_low (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 160, 120,
      "max-coast", 2, NULL);
  GstBuffer *in = scene (fmt, 160, 120, 0, 0, 0, 0), *out;
  gint k;

  (void) state;
  add_vehicle (in, "vehicle", 40, 30, 24, 20, 0.9);
  out = gt_run (h, in);
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20, 0.9);
  gst_buffer_unref (out);
  for (k = 0; k < 6; k++) {
    in = scene (fmt, 160, 120, 0, 0, 0, 0);
    add_vehicle (in, "vehicle-low", 40, 30, 24, 20, 0.4);
    add_vehicle (in, "vehicle-low", 100, 60, 20, 20, 0.99);
    out = gt_run (h, in);
    assert_int_equal (gt_roi_count (out, "track"), 1);
    assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20, 0.4);
    assert_int_equal (gt_roi_count (out, "vehicle-low"), 2);
    gst_buffer_unref (out);
  }
  /* Only a low box elsewhere: a verdict without the vehicle, which coasts
   * (its confidence falls by 1 / 3 a frame) and ends after max-coast 2. */
  for (k = 0; k < 3; k++) {
    in = scene (fmt, 160, 120, 0, 0, 0, 0);
    add_vehicle (in, "vehicle-low", 100, 60, 20, 20, 0.99);
    out = gt_run (h, in);
    assert_int_equal (gt_roi_count (out, "track"), k < 2 ? 1 : 0);
    if (k < 2)
      assert_track_box (out, 0, 1, 52, 40, 40, 30, 24, 20,
          0.4 * (1.0 - (k + 1) / 3.0));
    gst_buffer_unref (out);
  }
  gst_harness_teardown (h);
}

/* Both search modes follow a textured square driving (+3, +1) a frame
 * to the pixel: full (set), predictive (the default) and full switched to
 * predictive while playing. */
static void
test_search_modes (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  gint r;

  (void) state;
  for (r = 0; r < 3; r++) {
    GstHarness *h = gt_harness_new ("templatetrack", fmt, 160, 120, NULL);
    gint k;

    if (r != 1)
      gst_util_set_object_arg (G_OBJECT (h->element), "search-mode",
          "full");
    for (k = 0; k < 20; k++) {
      GstBuffer *out;

      if (r == 2 && k == 5)
        gst_util_set_object_arg (G_OBJECT (h->element), "search-mode",
            "predictive");
      if (k == 0)
        assert_int_equal (add_target (h->element, 50, 40), 1);
      out = gt_run (h, scene (fmt, 160, 120, 0, 40 + 3 * k, 30 + k, 20));
      assert_int_equal (gt_roi_count (out, "track"), 1);
      assert_track (out, 0, 1, 50 + 3 * k, 40 + k, 16, 0.0);
      gst_buffer_unref (out);
    }
    gst_harness_teardown (h);
  }
}

/* ---- messages ---- */

static void
test_messages (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_NV12;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "42,32;70,16",
      "post-messages", TRUE, NULL);
  GstBus *bus = gt_bus (h->element);
  gint i;

  (void) state;
  for (i = 0; i < 2; i++) {
    GstBuffer *buf = scene (fmt, 96, 64, 0, 30 + 3 * i, 20 + 2 * i, 24);
    const GstStructure *s, *t;
    const GValue *list;
    GstMessage *msg;
    guint64 frame, pts;
    gint in_view, v;
    gint64 total;
    gdouble score, flow;

    GST_BUFFER_PTS (buf) = i * GST_SECOND / 25;
    gst_buffer_unref (gt_run (h, buf));
    msg = gt_pop_element (bus, "templatetrack");
    assert_non_null (msg);
    assert_ptr_equal (GST_MESSAGE_SRC (msg), GST_OBJECT (h->element));
    s = gst_message_get_structure (msg);
    assert_true (gst_structure_get_uint64 (s, "frame", &frame));
    assert_int_equal (frame, i + 1);
    assert_true (gst_structure_get_uint64 (s, "pts", &pts));
    assert_int_equal (pts, i * GST_SECOND / 25);
    assert_true (gst_structure_get_int (s, "in-view", &in_view));
    assert_int_equal (in_view, 2);
    assert_true (gst_structure_get_int64 (s, "total", &total));
    assert_int_equal (total, 2);
    assert_true (gst_structure_get_double (s, "flow", &flow));
    assert_true (flow == 0.0);
    list = gst_structure_get_value (s, "tracks");
    assert_true (GST_VALUE_HOLDS_ARRAY (list));
    assert_int_equal (gst_value_array_get_size (list), 2);
    t = gst_value_get_structure (gst_value_array_get_value (list, 0));
    assert_true (gst_structure_has_name (t, "track"));
    assert_true (gst_structure_get_int (t, "id", &v) && v == 1);
    assert_true (gst_structure_get_int (t, "x", &v) && v == 42 + 3 * i);
    assert_true (gst_structure_get_int (t, "y", &v) && v == 32 + 2 * i);
    assert_true (gst_structure_get_double (t, "score", &score));
    assert_true (score == 0.0);
    /* The second stays on the static ground. */
    t = gst_value_get_structure (gst_value_array_get_value (list, 1));
    assert_true (gst_structure_get_int (t, "id", &v) && v == 2);
    assert_true (gst_structure_get_int (t, "x", &v) && v == 70);
    assert_true (gst_structure_get_int (t, "y", &v) && v == 16);
    gst_message_unref (msg);
    assert_null (gt_pop_element (bus, "templatetrack"));
  }
  g_object_set (h->element, "post-messages", FALSE, NULL);
  gst_buffer_unref (gt_run (h, scene (fmt, 96, 64, 0, 36, 24, 24)));
  assert_null (gt_pop_element (bus, "templatetrack"));
  gst_object_unref (bus);
  gst_harness_teardown (h);
}

/* ---- the two files ---- */

static void
test_files (void **state)
{
  /* The score column is the confidence, 1 for exact matches (it was the
   * mean absolute difference, 0, before issue 11). */
  static const gchar *const tracks_want[] = {
    "1,1,34,24,16,16,1.000,-1,-1,-1",
    "1,2,62,8,16,16,1.000,-1,-1,-1",
    "2,1,37,26,16,16,1.000,-1,-1,-1",
    "2,2,62,8,16,16,1.000,-1,-1,-1",
    "3,1,40,28,16,16,1.000,-1,-1,-1",
    "3,2,62,8,16,16,1.000,-1,-1,-1",
    "4,2,62,8,16,16,1.000,-1,-1,-1",
    "5,2,62,8,16,16,1.000,-1,-1,-1",
    NULL
  };
  /* Track 1 starts at (42, 32), its box 16 rows from the nearest (south)
   * edge of 96x64, farther than search / 2 = 4: it was not seen entering,
   * and, removed at (48, 36), it is a vehicle with an unknown path
   * (before issue 11: a trip S -> S).  It ended
   * at 0.08 s, so at 0.12 s the flow is 1 * 60 / 0.12 = 500 a minute.
   * Frame 5 has no timestamp: 4 frames at 25/s, 0.16 s, 375 a minute. */
  static const gchar *const stats_want[] = {
    "frame,pts,in_view,total,flow_per_minute,od_N_N,od_N_E,od_N_S,od_N_W,"
        "od_E_N,od_E_E,od_E_S,od_E_W,od_S_N,od_S_E,od_S_S,od_S_W,od_W_N,"
        "od_W_E,od_W_S,od_W_W,unknown",
    "1,0.000000000,2,2,0.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
    "2,0.040000000,2,2,0.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
    "3,0.080000000,2,2,0.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
    "4,0.120000000,1,2,500.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1",
    "5,,1,2,375.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1",
    NULL
  };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  gchar *tracks = gt_path ("tracks-test.txt");
  gchar *stats = gt_path ("stats-test.csv");
  GstHarness *h;
  gchar **lines;
  gint i;

  (void) state;
  g_unlink (tracks);
  g_unlink (stats);
  h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "42,32;70,16", "tracks-location",
      tracks, "stats-location", stats, NULL);
  for (i = 0; i < 5; i++) {
    GstBuffer *buf = scene (fmt, 96, 64, 0, 30 + 3 * MIN (i, 2),
        20 + 2 * MIN (i, 2), 24);

    /* The last frame has no timestamp: an empty pts. */
    if (i < 4)
      GST_BUFFER_PTS (buf) = i * 40 * GST_MSECOND;
    if (i == 3)
      assert_true (remove_target (h->element, 1));
    gst_buffer_unref (gt_run (h, buf));
  }
  /* Complete at end of stream, before the element stops. */
  assert_true (gst_harness_push_event (h, gst_event_new_eos ()));
  lines = gt_read_lines (tracks);
  assert_int_equal (g_strv_length (lines), 8);
  for (i = 0; tracks_want[i]; i++)
    assert_string_equal (lines[i], tracks_want[i]);
  g_strfreev (lines);
  lines = gt_read_lines (stats);
  assert_int_equal (g_strv_length (lines), 6);
  for (i = 0; stats_want[i]; i++)
    assert_string_equal (lines[i], stats_want[i]);
  g_strfreev (lines);
  gst_harness_teardown (h);

  /* Another element truncates the file and counts from 1 again. */
  h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "42,32", "tracks-location",
      tracks, NULL);
  gst_buffer_unref (gt_run (h, scene (fmt, 96, 64, 0, 30, 20, 24)));
  gst_harness_teardown (h);
  lines = gt_read_lines (tracks);
  assert_int_equal (g_strv_length (lines), 1);
  assert_string_equal (lines[0], "1,1,34,24,16,16,1.000,-1,-1,-1");
  g_strfreev (lines);

  g_free (tracks);
  g_free (stats);
}

/* A target that drives out of the view is dropped, and counted by the side
 * it left through. */
static void
test_leaving_view (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  gchar *tracks = gt_path ("tracks-leaving.txt");
  gchar *stats = gt_path ("stats-leaving.csv");
  GstHarness *h;
  gchar **lines;
  gint k;

  (void) state;
  h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "62,32", "tracks-location",
      tracks, "stats-location", stats, NULL);
  /* 4 pixels a frame to the right, followed while its centre is in view
   * (the template compared where it overlaps the frame once past the
   * edge): at x = 94 one more step would take its centre out, so frame
   * 9 has no track.  (Before issue 11 it was dropped when its template
   * met the edge, from frame 7.) */
  for (k = 0; k < 10; k++) {
    GstBuffer *buf = scene (fmt, 96, 64, 0, 50 + 4 * k, 20, 24);

    GST_BUFFER_PTS (buf) = k * GST_SECOND / 2;
    run_expect_tracks (h, buf, k < 8 ? 1 : 0);
  }
  gst_harness_teardown (h);

  lines = gt_read_lines (tracks);
  assert_int_equal (g_strv_length (lines), 8);
  assert_string_equal (lines[0], "1,1,54,24,16,16,1.000,-1,-1,-1");
  assert_string_equal (lines[6], "7,1,78,24,16,16,1.000,-1,-1,-1");
  /* Its whole box, beyond the frame by 2 columns (the tracks file's box
   * is not clipped); the overlap matches exactly. */
  assert_string_equal (lines[7], "8,1,82,24,16,16,1.000,-1,-1,-1");
  g_strfreev (lines);
  /* From (62, 32), its box 24 rows from the nearest edge, farther than
   * search / 2 = 4 (designated mid-image, not seen entering), to the east
   * edge: a vehicle with an unknown origin, not a trip (before issue 11:
   * od_S_E).  Ended at 3.5 s; at 4.5 s the flow is 60 / 4.5 = 13.333 a
   * minute. */
  lines = gt_read_lines (stats);
  assert_int_equal (g_strv_length (lines), 11);
  assert_string_equal (lines[8], "8,3.500000000,1,1,0.000,"
      "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0");
  assert_string_equal (lines[9], "9,4.000000000,0,1,15.000,"
      "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1");
  assert_string_equal (lines[10], "10,4.500000000,0,1,13.333,"
      "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1");
  g_strfreev (lines);
  g_free (tracks);
  g_free (stats);
}

/* Tracking by detection through the element: a vehicle, seen by a
 * detector with confidence 0.8, drives from half out of view at the west
 * edge across the 96x64 frame and out by the east edge, 3 pixels a frame.
 * It is taken on the first frame (its visible box), its box follows the
 * detections, the confidence column is 0.8 times the match's
 * 1 - score / 32, and the stats count one trip W -> E. */
static void
test_vehicle_files (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  gchar *tracks = gt_path ("tracks-vehicle.txt");
  gchar *stats = gt_path ("stats-vehicle.csv");
  GstHarness *h;
  gchar **lines;
  gint k, n;

  (void) state;
  h = gt_harness_new ("templatetrack", fmt, 96, 64, "mode", 1,
      "tracks-location", tracks, "stats-location", stats, NULL);
  for (k = 0; k < 40; k++) {
    gint px = -12 + 3 * k, x0 = MAX (px, 0), x1 = MIN (px + 24, 96);
    GstBuffer *buf = scene (fmt, 96, 64, 0, px, 20, 24);

    GST_BUFFER_PTS (buf) = k * GST_SECOND / 10;
    if (x1 > x0) {
      GstVideoRegionOfInterestMeta *roi =
          gst_buffer_add_video_region_of_interest_meta (buf, "vehicle", x0,
          20, x1 - x0, 24);

      gst_video_region_of_interest_meta_add_param (roi,
          gst_structure_new ("libtrack/vehicle", "confidence", G_TYPE_DOUBLE,
              0.8, NULL));
    }
    gst_buffer_unref (gt_run (h, buf));
  }
  gst_harness_teardown (h);

  lines = gt_read_lines (tracks);
  n = g_strv_length (lines);
  /* Frame 1: its visible box, 12 wide.  Its box is the detection's
   * centre with the mean of the old and the new widths, so it lags a
   * growing (then shrinking) box by half the change.  Its template is cut
   * to the visible box (12 x 24 on frame 1), so the match is exact
   * (0.800) but on frames 3 and 4, where the template cut on the frame
   * before, offset inwards at the edge, meets the vehicle's next columns
   * (0.666 and 0.590 = 0.8 x 0.74). */
  assert_string_equal (lines[0], "1,1,0,20,12,24,0.800,-1,-1,-1");
  assert_string_equal (lines[1], "2,1,1,20,13,24,0.800,-1,-1,-1");
  assert_string_equal (lines[3], "4,1,1,20,19,24,0.590,-1,-1,-1");
  assert_string_equal (lines[4], "5,1,1,20,22,24,0.800,-1,-1,-1");
  assert_string_equal (lines[10], "11,1,18,20,24,24,0.800,-1,-1,-1");
  /* Frame 34: 9 columns left in view (the vehicle's centre left at
   * frame 33), its box the whole vehicle's, 24 wide from x = 87 as it was
   * in view, 15 columns of it beyond the frame.  On frame 35 the search puts its centre at 94, and the
   * detections' velocity over the last 8 frames, (91 - 75) / 8 = 2 a
   * frame (the visible box's centre moves at 3, then 1.5 as it leaves),
   * would take it out by the next frame: it ends there.  (Before the
   * 8-frame velocity, one frame's 1.5 kept it for frame 35.) */
  assert_string_equal (lines[33], "34,1,87,20,24,24,0.800,-1,-1,-1");
  for (k = 0; k < n; k++) {
    gchar *prefix = g_strdup_printf ("%d,1,", k + 1);

    assert_true (g_str_has_prefix (lines[k], prefix));
    g_free (prefix);
  }
  assert_int_equal (n, 34);
  g_strfreev (lines);
  /* One trip W -> E: at 3.9 s, 60 / 3.9 = 15.385 a minute; no unknown
   * path. */
  lines = gt_read_lines (stats);
  assert_int_equal (g_strv_length (lines), 41);
  assert_string_equal (lines[40], "40,3.900000000,0,1,15.385,"
      "0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0");
  g_strfreev (lines);
  g_free (tracks);
  g_free (stats);
}

static void
test_unwritable_files (void **state)
{
  static const gchar *const props[] = { "tracks-location", "stats-location" };
  guint i;

  (void) state;
  for (i = 0; i < G_N_ELEMENTS (props); i++) {
    GstElement *e = gst_element_factory_make ("templatetrack", NULL);
    GstBus *bus = gt_bus (e);
    gchar *text = NULL;

    g_object_set (e, props[i], "/nonexistent-dir/out.txt", NULL);
    assert_int_equal (gst_element_set_state (e, GST_STATE_PAUSED),
        GST_STATE_CHANGE_FAILURE);
    assert_int_equal (gt_count_messages (bus, GST_MESSAGE_ERROR, &text), 1);
    assert_string_equal (text, "Could not open file "
        "\"/nonexistent-dir/out.txt\" for writing.");
    g_free (text);
    gst_element_set_state (e, GST_STATE_NULL);
    gst_object_unref (bus);
    gst_object_unref (e);
  }
}

/* A file that cannot be written (/dev/full fails every write with
 * ENOSPC): one error that names the file and the real cause, whether the
 * failure shows during the stream (when stdio's buffer fills) or at the
 * flush at end of stream (which it replaces), and the pipeline still
 * reaches NULL within a second.  Each case runs 25 times: a hang or a
 * second error could depend on timing. */
static void
test_full_disk (void **state)
{
  static const struct
  {
    const gchar *prop;
    gint frames;
  } cases[] = {
    {"tracks-location", 20}, {"tracks-location", 600},
    {"stats-location", 20}, {"stats-location", 600},
  };
  guint c, k;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    gchar *desc = g_strdup_printf ("videotestsrc num-buffers=%d ! "
        "video/x-raw,format=RGB,width=64,height=48 ! templatetrack name=tt "
        "targets=32,24 %s=/dev/full ! fakesink", cases[c].frames,
        cases[c].prop);

    for (k = 0; k < 25; k++) {
      GtLaunch run;
      const GtError *e;

      gt_launch (desc, 10000, 1000, &run);
      assert_false (run.timed_out);
      assert_true (run.stopped);
      /* The error takes the place of the end of stream. */
      assert_false (run.eos);
      assert_int_equal (gt_launch_errors_from (&run, "tt"), 1);
      e = gt_launch_error (&run, 0);
      assert_string_equal (e->src, "tt");
      assert_int_equal (e->domain, GST_RESOURCE_ERROR);
      assert_int_equal (e->code, GST_RESOURCE_ERROR_NO_SPACE_LEFT);
      assert_string_equal (e->text, "Could not write to file \"/dev/full\": "
          "No space left on device.");
      gt_launch_clear (&run);
    }
    g_free (desc);
  }
  assert_int_equal (gt_criticals (), 0);
}

/* ---- the targets property ---- */

static void
test_malformed_targets (void **state)
{
  static const struct
  {
    const gchar *targets;
    gint warnings, tracks;
  } cases[] = {
    {"42,32; abc ;5;1000,1000;;-3,4;7,8,9;42,", 6, 1},
    {"garbage", 1, 0},
    {";;", 0, 0},
    {" 42 , 32 ;70,16;", 0, 2},
  };
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  guint c;

  (void) state;
  for (c = 0; c < G_N_ELEMENTS (cases); c++) {
    GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", cases[c].targets,
        NULL);
    GstBus *bus = gt_bus (h->element);
    gint w0 = gt_warnings ();

    run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24),
        cases[c].tracks);
    /* Only on the first frame. */
    run_expect_tracks (h, scene (fmt, 96, 64, 0, 30, 20, 24),
        cases[c].tracks);
    assert_int_equal (gt_count_messages (bus, GST_MESSAGE_WARNING, NULL),
        cases[c].warnings);
    assert_int_equal (gt_warnings (), w0);
    gst_object_unref (bus);
    gst_harness_teardown (h);
  }
}

/* ---- drawing ---- */

static void
test_draw (void **state)
{
  guint f;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (all_formats); f++) {
    GstVideoFormat fmt = all_formats[f];
    const GstVideoFormatInfo *finfo = gst_video_format_get_info (fmt);
    GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "42,32", "draw",
        TRUE, NULL);
    GstBuffer *in = gt_frame_new (fmt, 96, 64, 7, NULL), *out;
    GstVideoFrame fr;

    gt_map (in, fmt, 96, 64, &fr, GST_MAP_WRITE);
    gt_fill (&fr, 0, 0, 96, 64, 128, 128, 128);
    gst_video_frame_unmap (&fr);
    out = gt_run (h, in);
    assert_track (out, 0, 1, 42, 32, 16, 0.0);
    gt_map (out, fmt, 96, 64, &fr, GST_MAP_READ);
    /* Track 1 is drawn in (48, 255, 48): its box's corner at (34, 24), a
     * "1" (3 x 5, middle column on top) above it at (34, 18). */
    if (GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_R, 34, 24), 48);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 34, 24), 255);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_B, 34, 24), 48);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 49, 39), 255);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 35, 18), 255);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 34, 18), 128);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 42, 32), 128);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_G, 35, 25), 128);
      if (GST_VIDEO_FORMAT_INFO_HAS_ALPHA (finfo))
        assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_A, 34, 24), 255);
    } else if (GST_VIDEO_FORMAT_INFO_IS_GRAY (finfo)) {
      /* (77 * 48 + 150 * 255 + 29 * 48 + 128) >> 8 */
      assert_int_equal (gt_get (&fr, 0, 34, 24), 169);
      assert_int_equal (gt_get (&fr, 0, 49, 39), 169);
      assert_int_equal (gt_get (&fr, 0, 35, 18), 169);
      assert_int_equal (gt_get (&fr, 0, 34, 18), 128);
      assert_int_equal (gt_get (&fr, 0, 42, 32), 128);
    } else {
      /* BT.601: Y 162, U 68, V 52. */
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_Y, 34, 24), 162);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_U, 34, 24), 68);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_V, 34, 24), 52);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_Y, 49, 39), 162);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_Y, 35, 18), 162);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_Y, 34, 18), 128);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_Y, 42, 32), 128);
      assert_int_equal (gt_get (&fr, GST_VIDEO_COMP_U, 42, 32), 128);
    }
    /* Far from it, nothing. */
    assert_int_equal (gt_get (&fr, 0, 5, 60), 128);
    gst_video_frame_unmap (&fr);
    gst_buffer_unref (out);
    gst_harness_teardown (h);

    /* Clipped at the edges of an odd frame: the id goes below a box at the
     * top, and nothing is written outside the frame (the padding keeps its
     * pattern). */
    h = gt_harness_new ("templatetrack", fmt, 33, 17, "targets", "5,4;29,12", "template-size", 8,
        "draw", TRUE, NULL);
    in = gt_frame_new (fmt, 33, 17, 3, NULL);
    {
      GstBuffer *ref;
      GstMapInfo m1, m2;
      GstVideoInfo info;
      gsize p;

      gt_map (in, fmt, 33, 17, &fr, GST_MAP_WRITE);
      gt_fill (&fr, 0, 0, 33, 17, 128, 128, 128);
      info = fr.info;
      gst_video_frame_unmap (&fr);
      ref = gst_buffer_copy_deep (in);
      out = gt_run (h, in);
      assert_track (out, 0, 1, 5, 4, 8, 0.0);
      /* Its box's right column is the frame's last one. */
      assert_track (out, 1, 2, 29, 12, 8, 0.0);
      gst_buffer_map (out, &m1, GST_MAP_READ);
      gst_buffer_map (ref, &m2, GST_MAP_READ);
      for (p = 0; p < GST_VIDEO_INFO_N_PLANES (&info); p++) {
        gint comps[GST_VIDEO_MAX_COMPONENTS];
        gint rows, row, used;

        gst_video_format_info_component (finfo, p, comps);
        rows = GST_VIDEO_FORMAT_INFO_SCALE_HEIGHT (finfo, comps[0], 17);
        used = GST_VIDEO_FORMAT_INFO_SCALE_WIDTH (finfo, comps[0], 33) *
            GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, comps[0]);
        for (row = 0; row < rows; row++) {
          gsize o = info.offset[p] + (gsize) row * info.stride[p];

          assert_memory_equal (m1.data + o + used, m2.data + o + used,
              info.stride[p] - used);
        }
      }
      gst_buffer_unmap (out, &m1);
      gst_buffer_unmap (ref, &m2);
      gst_buffer_unref (ref);
      gst_buffer_unref (out);
    }
    gst_harness_teardown (h);
  }
}

/* ---- negotiation ---- */

static void
test_renegotiate (void **state)
{
  GstHarness *h = gt_harness_new ("templatetrack", GST_VIDEO_FORMAT_GRAY8, 96, 64, "targets",
      "42,32", NULL);
  GstBuffer *out;

  (void) state;
  run_expect_tracks (h, scene (GST_VIDEO_FORMAT_GRAY8, 96, 64, 0, 30, 20,
          24), 1);
  /* Same size, another format: the tracks go on. */
  gst_harness_set_src_caps_str (h, "video/x-raw,format=I420,width=96,"
      "height=64,framerate=25/1");
  out = gt_run (h, scene (GST_VIDEO_FORMAT_I420, 96, 64, 0, 33, 22, 24));
  assert_int_equal (gt_roi_count (out, "track"), 1);
  assert_track (out, 0, 1, 45, 34, 16, 0.0);
  gst_buffer_unref (out);
  /* Another size: the tracks are reset, ids go on. */
  gst_harness_set_src_caps_str (h, "video/x-raw,format=BGRA,width=65,"
      "height=47,framerate=25/1");
  run_expect_tracks (h, scene (GST_VIDEO_FORMAT_BGRA, 65, 47, 0, 30, 20,
          24), 0);
  assert_int_equal (add_target (h->element, 64, 5), 2);  /* 64 < 65: in */
  assert_int_equal (add_target (h->element, 65, 5), -1);
  assert_int_equal (add_target (h->element, 40, 30), 3);
  out = gt_run (h, scene (GST_VIDEO_FORMAT_BGRA, 65, 47, 0, 30, 20, 24));
  /* (64, 5): its template cut inside the frame, its box clipped (before
   * issue 11: refused with a warning). */
  assert_int_equal (gt_roi_count (out, "track"), 2);
  assert_track_box (out, 0, 2, 64, 5, 56, 0, 9, 13, 1.0);
  assert_track (out, 1, 3, 40, 30, 16, 0.0);
  gst_buffer_unref (out);
  gst_harness_teardown (h);
}

static void
test_bad_settings (void **state)
{
  GstElement *e = gst_element_factory_make ("templatetrack", NULL);
  gchar *text = NULL;

  (void) state;
  /* A template larger than the frame: the caps are refused (no error of
   * the element's); 100 x 100 is the smallest size it takes. */
  g_object_set (e, "template-size", 100, NULL);
  assert_int_equal (gt_negotiate (e, "video/x-raw,format=GRAY8,width=96,"
          "height=64,framerate=25/1", &text), GST_FLOW_NOT_NEGOTIATED);
  assert_null (text);
  assert_int_equal (gt_negotiate (e, "video/x-raw,format=GRAY8,width=100,"
          "height=100,framerate=25/1", &text), GST_FLOW_OK);
  assert_null (text);
  gst_object_unref (e);
}

static void
test_alpha_while_playing (void **state)
{
  GstVideoFormat fmt = GST_VIDEO_FORMAT_GRAY8;
  GstHarness *h = gt_harness_new ("templatetrack", fmt, 96, 64, "targets", "48,32", "alpha",
      0.0, NULL);
  GstBuffer *in, *out;
  GstVideoFrame f;
  GstVideoRegionOfInterestMeta *roi;
  GstStructure *s;
  gdouble score0, score1;

  (void) state;
  /* A flat 100 patch on 50; then the patch turns 110: the match costs 10
   * a pixel.  With alpha 0 the template stays 100; with alpha 1 it takes
   * the new look at once, and the next match costs 0. */
  in = gt_frame_new (fmt, 96, 64, 0, NULL);
  gt_map (in, fmt, 96, 64, &f, GST_MAP_WRITE);
  gt_fill (&f, 0, 0, 96, 64, 50, 50, 50);
  gt_fill (&f, 30, 14, 36, 36, 100, 100, 100);
  gst_video_frame_unmap (&f);
  gst_buffer_unref (gt_run (h, in));
  in = gt_frame_new (fmt, 96, 64, 0, NULL);
  gt_map (in, fmt, 96, 64, &f, GST_MAP_WRITE);
  gt_fill (&f, 0, 0, 96, 64, 50, 50, 50);
  gt_fill (&f, 30, 14, 36, 36, 110, 110, 110);
  gst_video_frame_unmap (&f);
  out = gt_run (h, gst_buffer_copy_deep (in));
  roi = gt_roi (out, "track", 0);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/track");
  gst_structure_get_double (s, "score", &score0);
  assert_true (score0 == 10.0);
  gst_buffer_unref (out);
  g_object_set (h->element, "alpha", 1.0, NULL);
  out = gt_run (h, gst_buffer_copy_deep (in));
  gst_buffer_unref (out);
  out = gt_run (h, in);
  roi = gt_roi (out, "track", 0);
  s = gst_video_region_of_interest_meta_get_param (roi, "libtrack/track");
  gst_structure_get_double (s, "score", &score1);
  assert_true (score1 == 0.0);
  gst_buffer_unref (out);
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
    cmocka_unit_test (test_track_every_format),
    cmocka_unit_test (test_click),
    cmocka_unit_test (test_signals),
    cmocka_unit_test (test_auto_targets),
    cmocka_unit_test (test_auto_targets_entering),
    cmocka_unit_test (test_auto_targets_foreign_metas),
    cmocka_unit_test (test_auto_targets_expiry),
    cmocka_unit_test (test_auto_targets_low),
    cmocka_unit_test (test_search_modes),
    cmocka_unit_test (test_messages),
    cmocka_unit_test (test_files),
    cmocka_unit_test (test_leaving_view),
    cmocka_unit_test (test_vehicle_files),
    cmocka_unit_test (test_unwritable_files),
    cmocka_unit_test (test_full_disk),
    cmocka_unit_test (test_malformed_targets),
    cmocka_unit_test (test_draw),
    cmocka_unit_test (test_renegotiate),
    cmocka_unit_test (test_bad_settings),
    cmocka_unit_test (test_alpha_while_playing),
    cmocka_unit_test (test_auto_targets_roi),
    cmocka_unit_test (test_no_glib_criticals),
  };

  gt_init ("templatetrack");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
