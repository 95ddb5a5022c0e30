/* Element tests of pantiltsink: buffers carrying "track" region-of-interest
 * metadata (as templatetrack writes them) pushed through GstHarness, and
 * what the sink sent read back exactly: the dry run's CSV log (pan steps,
 * pulses by the documented mapping, the dead band, limits, inverted
 * servos, target selection, renegotiation, every format), the Maestro's
 * compact protocol and the SSC-32's text protocol byte for byte through
 * real pseudo-terminals, a serial controller lost and found again, errors
 * at start that say what was looked for, and the properties and their
 * ranges.  The Maestro's native USB, against Maestros that umockdev
 * emulates, is test-pantiltsink-usb.c; the sink in a harness that both
 * use is pantiltsink-sink.h. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>
#include <cmocka.h>
#include <glib/gstdio.h>

#include <libtrack/libtrack.h>

#include "gst-test.h"
#include "pantiltsink-sink.h"

/* ---- the dry run's log ---- */

typedef struct
{
  guint64 frame;
  gchar *event;
  gint id;                      /* -1: empty */
  gdouble err_x, err_y;         /* 0 when empty */
  gdouble pan, tilt;
  gint pan_qus, tilt_qus;       /* the pulses, parsed as microseconds */
  gint result;
} Row;

static gdouble
parse_double (const gchar * s)
{
  gchar *end;
  gdouble v = g_ascii_strtod (s, &end);

  assert_true (*s != '\0' && *end == '\0');
  return v;
}

/* A pulse written in microseconds with two decimals, in quarters. */
static gint
parse_pulse (const gchar * s)
{
  gdouble v = parse_double (s) * 4;

  assert_true (v == (gint) v);
  return (gint) v;
}

static void
parse_row (const gchar * line, Row * r)
{
  gchar **f = g_strsplit (line, ",", -1);
  gchar *end;

  assert_int_equal (g_strv_length (f), 10);
  r->frame = g_ascii_strtoull (f[0], &end, 10);
  assert_true (*f[0] && *end == '\0');
  r->event = g_strdup (f[1]);
  if (*f[2]) {
    r->id = (gint) g_ascii_strtoll (f[2], &end, 10);
    assert_true (*end == '\0');
    r->err_x = parse_double (f[3]);
    r->err_y = parse_double (f[4]);
  } else {
    /* No target: no error either. */
    assert_string_equal (f[3], "");
    assert_string_equal (f[4], "");
    r->id = -1;
    r->err_x = r->err_y = 0;
  }
  r->pan = parse_double (f[5]);
  r->tilt = parse_double (f[6]);
  r->pan_qus = parse_pulse (f[7]);
  r->tilt_qus = parse_pulse (f[8]);
  r->result = (gint) g_ascii_strtoll (f[9], &end, 10);
  assert_true (*f[9] && *end == '\0');
  g_strfreev (f);
}

/* Row i of the log is exactly this (result 0). */
static void
expect_row (gchar ** lines, guint i, guint64 frame, const gchar * event,
    gint id, gdouble err_x, gdouble err_y, gdouble pan, gdouble tilt,
    gint pan_qus, gint tilt_qus)
{
  Row r;

  assert_true (i < g_strv_length (lines));
  parse_row (lines[i], &r);
  assert_int_equal (r.frame, frame);
  assert_string_equal (r.event, event);
  assert_int_equal (r.id, id);
  assert_true (r.err_x == err_x);
  assert_true (r.err_y == err_y);
  assert_true (r.pan == pan);
  assert_true (r.tilt == tilt);
  assert_int_equal (r.pan_qus, pan_qus);
  assert_int_equal (r.tilt_qus, tilt_qus);
  assert_int_equal (r.result, 0);
  g_free (r.event);
}

static const gchar header[] =
    "frame,event,target_id,err_x,err_y,pan,tilt,pan_us,tilt_us,result";

/* The lines of the log at path, which has n rows after the header. */
static gchar **
read_log (const gchar * path, guint n)
{
  gchar **lines = gt_read_lines (path);

  assert_int_equal (g_strv_length (lines), n + 1);
  assert_string_equal (lines[0], header);
  return lines;
}

/* qus of a servo at angle a with the default mapping: 1500 us + 10 us a
 * degree, in quarter-microseconds. */
#define QUS(a) (6000 + 40 * (a))

/* ---- properties ---- */

/* The class whose properties are checked. */
static GObjectClass *klass;

static GParamSpec *
prop (const gchar * name)
{
  GParamSpec *p = g_object_class_find_property (klass, name);

  if (!p)
    fail_msg ("no property %s", name);
  /* Documented for gst-inspect-1.0 (GstBaseSink's own, too). */
  assert_true (strlen (g_param_spec_get_blurb (p)) > 10);
  return p;
}

static void
expect_int (const gchar * name, gint min, gint max, gint def)
{
  GParamSpecInt *p = G_PARAM_SPEC_INT (prop (name));

  assert_int_equal (p->minimum, min);
  assert_int_equal (p->maximum, max);
  assert_int_equal (p->default_value, def);
}

static void
expect_double (const gchar * name, gdouble min, gdouble max, gdouble def)
{
  GParamSpecDouble *p = G_PARAM_SPEC_DOUBLE (prop (name));

  assert_true (p->minimum == min);
  assert_true (p->maximum == max);
  assert_true (p->default_value == def);
}

static void
expect_boolean (const gchar * name, gboolean def)
{
  assert_int_equal (G_PARAM_SPEC_BOOLEAN (prop (name))->default_value, def);
}

static void
test_property_docs_and_defaults (void **state)
{
  lt_pantilt_config cfg;
  lt_pantilt_servo map;
  const gchar *axis[2] = { "pan", "tilt" };
  GstElement *e = gst_element_factory_make ("pantiltsink", NULL);
  gboolean sync = TRUE;
  GParamSpec *p;
  gint a;

  (void) state;
  klass = G_OBJECT_GET_CLASS (e);
  /* The defaults are libtrack's. */
  lt_pantilt_config_init (&cfg, W, H);
  lt_pantilt_servo_init (&map);

  p = prop ("device");
  assert_string_equal (G_PARAM_SPEC_STRING (p)->default_value, "usb");
  assert_true (p->flags & GST_PARAM_MUTABLE_READY);
  p = prop ("log-location");
  assert_null (G_PARAM_SPEC_STRING (p)->default_value);
  expect_int ("target-id", -1, G_MAXINT, -1);
  assert_true (prop ("target-id")->flags & GST_PARAM_MUTABLE_PLAYING);
  expect_int ("pan-channel", 0, 31, 0);
  expect_int ("tilt-channel", 0, 31, 1);
  expect_double ("deadband", 0.0, 65536.0, 0.0);
  assert_true (prop ("deadband")->flags & GST_PARAM_CONTROLLABLE);
  expect_double ("step", 0.01, 180.0, cfg.step);
  assert_true (cfg.step == 5.0);
  assert_true (prop ("step")->flags & GST_PARAM_MUTABLE_PLAYING);
  expect_double ("pan-min", -180.0, 0.0, cfg.pan_min);
  expect_double ("pan-max", 0.0, 180.0, cfg.pan_max);
  expect_double ("tilt-min", -180.0, 0.0, cfg.tilt_min);
  expect_double ("tilt-max", 0.0, 180.0, cfg.tilt_max);
  for (a = 0; a < 2; a++) {
    gchar *n;

    n = g_strdup_printf ("%s-min-pulse", axis[a]);
    expect_int (n, 1, 20000, map.min_us);
    g_free (n);
    n = g_strdup_printf ("%s-max-pulse", axis[a]);
    expect_int (n, 1, 20000, map.max_us);
    g_free (n);
    n = g_strdup_printf ("%s-neutral", axis[a]);
    expect_int (n, 1, 20000, map.neutral_us);
    g_free (n);
    n = g_strdup_printf ("%s-us-per-degree", axis[a]);
    expect_double (n, 0.01, 1000.0, map.us_per_degree);
    g_free (n);
    n = g_strdup_printf ("%s-invert", axis[a]);
    expect_boolean (n, FALSE);
    g_free (n);
  }
  expect_int ("speed", -1, 16383, -1);
  expect_int ("acceleration", -1, 255, -1);
  expect_boolean ("home-on-stop", TRUE);
  /* A control loop does not wait for the clock: GstBaseSink's spec says
   * TRUE, the element's instances start with FALSE. */
  expect_boolean ("sync", TRUE);
  g_object_get (e, "sync", &sync, NULL);
  assert_false (sync);
  gst_object_unref (e);
  klass = NULL;
}

static void
test_property_ranges (void **state)
{
  GstElement *e = gst_element_factory_make ("pantiltsink", NULL);
  gint warnings = gt_warnings (), i;
  gdouble d;
  gchar *s;

  (void) state;
  /* Out of range: refused with a GLib warning, the value unchanged. */
  g_object_set (e, "pan-channel", 32, NULL);
  g_object_set (e, "target-id", -2, NULL);
  g_object_set (e, "step", 0.0, NULL);
  g_object_set (e, "step", 180.5, NULL);
  g_object_set (e, "deadband", -1.0, NULL);
  g_object_set (e, "pan-min", 1.0, NULL);
  g_object_set (e, "tilt-max", -1.0, NULL);
  g_object_set (e, "pan-max-pulse", 20001, NULL);
  g_object_set (e, "tilt-min-pulse", 0, NULL);
  g_object_set (e, "tilt-us-per-degree", 0.0, NULL);
  g_object_set (e, "speed", 16384, NULL);
  g_object_set (e, "acceleration", 256, NULL);
  assert_int_equal (gt_warnings (), warnings + 12);
  g_object_get (e, "pan-channel", &i, NULL);
  assert_int_equal (i, 0);
  g_object_get (e, "target-id", &i, NULL);
  assert_int_equal (i, -1);
  g_object_get (e, "step", &d, NULL);
  assert_true (d == 5.0);
  g_object_get (e, "tilt-us-per-degree", &d, NULL);
  assert_true (d == 10.0);
  g_object_get (e, "acceleration", &i, NULL);
  assert_int_equal (i, -1);

  /* In range: read back. */
  g_object_set (e, "pan-channel", 31, "tilt-channel", 30, "target-id", 7,
      "step", 0.01, "deadband", 65536.0, "pan-min", -180.0, "tilt-max",
      180.0, "pan-max-pulse", 20000, "tilt-min-pulse", 1,
      "tilt-us-per-degree", 1000.0, "speed", 16383, "acceleration", 255,
      "device", "maestro:/dev/ttyACM3", "log-location", "/tmp/x.csv", NULL);
  assert_int_equal (gt_warnings (), warnings + 12);
  g_object_get (e, "tilt-channel", &i, NULL);
  assert_int_equal (i, 30);
  g_object_get (e, "deadband", &d, NULL);
  assert_true (d == 65536.0);
  g_object_get (e, "tilt-us-per-degree", &d, NULL);
  assert_true (d == 1000.0);
  g_object_get (e, "device", &s, NULL);
  assert_string_equal (s, "maestro:/dev/ttyACM3");
  g_free (s);
  gst_object_unref (e);
}

/* ---- the law, through the dry run's log ---- */

static void
test_dry_run_moves (void **state)
{
  gchar *path = gt_path ("pantilt-moves.csv");
  gchar **lines;
  Sink s;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, NULL);
  /* 640 x 480: centre (319.5, 239.5), dead band min(640, 480) / 10 = 48. */
  push_at (&s, 600, 240);       /* right: pan +5 each frame */
  push_at (&s, 600, 240);
  push_at (&s, 600, 400);       /* right and down: both step */
  push_at (&s, 320, 240);       /* centred: no command */
  push_at (&s, 367, 287);       /* 47.5 off on both axes: inside */
  push_at (&s, -1, -1);         /* no track: the camera holds */
  push_at (&s, 271, 191);       /* 48.5 off, left and up: both step */
  push_at (&s, 0, 0);           /* the corner */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);

  lines = read_log (path, 7);
  /* The format itself, once. */
  assert_string_equal (lines[1], "0,start,,,,0.000,0.000,1500.00,1500.00,0");
  assert_string_equal (lines[2],
      "1,track,1,280.5,0.5,5.000,0.000,1550.00,1500.00,0");
  expect_row (lines, 1, 0, "start", -1, 0, 0, 0, 0, QUS (0), QUS (0));
  expect_row (lines, 2, 1, "track", 1, 280.5, 0.5, 5, 0, QUS (5), QUS (0));
  expect_row (lines, 3, 2, "track", 1, 280.5, 0.5, 10, 0, QUS (10), QUS (0));
  expect_row (lines, 4, 3, "track", 1, 280.5, 160.5, 15, 5, QUS (15),
      QUS (5));
  expect_row (lines, 5, 7, "track", 1, -48.5, -48.5, 10, 0, QUS (10),
      QUS (0));
  expect_row (lines, 6, 8, "track", 1, -319.5, -239.5, 5, -5, QUS (5),
      QUS (-5));
  /* home-on-stop. */
  expect_row (lines, 7, 8, "stop", -1, 0, 0, 0, 0, QUS (0), QUS (0));
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* To a limit and no further: the pulse range (+-50 degrees at 10 us a
 * degree) limits pan before pan-max does; tilt stops at tilt-max.  At a
 * limit the law does not move, so nothing is sent; no home at stop when
 * asked not to. */
static void
test_dry_run_limits (void **state)
{
  gchar *path = gt_path ("pantilt-limits.csv");
  gchar **lines;
  Sink s;
  gint i;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, "step", 20.0,
      "tilt-max", 30.0, "home-on-stop", FALSE, NULL);
  for (i = 0; i < 5; i++)
    push_at (&s, 639, 479);
  sink_stop (&s);
  lines = read_log (path, 4);
  expect_row (lines, 1, 0, "start", -1, 0, 0, 0, 0, QUS (0), QUS (0));
  expect_row (lines, 2, 1, "track", 1, 319.5, 239.5, 20, 20, QUS (20),
      QUS (20));
  expect_row (lines, 3, 2, "track", 1, 319.5, 239.5, 40, 30, QUS (40),
      QUS (30));
  expect_row (lines, 4, 3, "track", 1, 319.5, 239.5, 50, 30, 8000, QUS (30));
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* The mapping from the per-servo properties: pan on a reversed servo
 * with 1400 us neutral, 12.5 us a degree and 1350 us its shortest pulse
 * (so pan reaches 4 degrees at most), tilt at 7.3 us a degree up to
 * tilt-max 4; a 2.5 degree step.  Pulses in quarter-microseconds, rounded
 * away from neutral. */
static void
test_dry_run_mapping (void **state)
{
  gchar *path = gt_path ("pantilt-mapping.csv");
  gchar **lines;
  Sink s;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, "step", 2.5,
      "pan-neutral", 1400, "pan-us-per-degree", 12.5, "pan-invert", TRUE,
      "pan-min-pulse", 1350, "tilt-us-per-degree", 7.3, "tilt-max", 4.0,
      "home-on-stop", FALSE, NULL);
  push_at (&s, 600, 400);
  push_at (&s, 600, 400);
  push_at (&s, 600, 400);       /* both at their limits: no command */
  push_at (&s, 0, 240);
  sink_stop (&s);
  lines = read_log (path, 4);
  /* 1400 - 2.5 x 12.5 = 1368.75; 1500 + round(4 x 2.5 x 7.3) / 4 = 1518.25 */
  expect_row (lines, 1, 0, "start", -1, 0, 0, 0, 0, 5600, 6000);
  expect_row (lines, 2, 1, "track", 1, 280.5, 160.5, 2.5, 2.5, 5475, 6073);
  /* pan 4 (the pulse limit): 1350; tilt 4: 1500 + round(116.8) / 4 */
  expect_row (lines, 3, 2, "track", 1, 280.5, 160.5, 4, 4, 5400, 6117);
  /* 1400 - 1.5 x 12.5 = 1381.25 */
  expect_row (lines, 4, 4, "track", 1, -319.5, 0.5, 1.5, 4, 5525, 6117);
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* deadband and step, set before and changed while playing; 0 gives back
 * libtrack's default for the frame. */
static void
test_dry_run_deadband_step (void **state)
{
  gchar *path = gt_path ("pantilt-deadband.csv");
  gchar **lines;
  Sink s;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, "deadband",
      100.0, "step", 2.5, NULL);
  push_at (&s, 419, 240);       /* 99.5: inside */
  push_at (&s, 420, 240);       /* 100.5: outside */
  push_at (&s, 219, 240);       /* -100.5 */
  push_at (&s, 220, 240);       /* -99.5 */
  g_object_set (s.h->element, "deadband", 0.0, NULL);
  push_at (&s, 220, 240);       /* outside the default, 48 */
  g_object_set (s.h->element, "step", 7.5, "deadband", 99.0, NULL);
  push_at (&s, 419, 240);
  sink_stop (&s);
  lines = read_log (path, 6);
  expect_row (lines, 2, 2, "track", 1, 100.5, 0.5, 2.5, 0, QUS (2.5),
      QUS (0));
  expect_row (lines, 3, 3, "track", 1, -100.5, 0.5, 0, 0, QUS (0), QUS (0));
  expect_row (lines, 4, 5, "track", 1, -99.5, 0.5, -2.5, 0, QUS (-2.5),
      QUS (0));
  expect_row (lines, 5, 6, "track", 1, 99.5, 0.5, 5, 0, QUS (5), QUS (0));
  expect_row (lines, 6, 6, "stop", -1, 0, 0, 0, 0, QUS (0), QUS (0));
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* Any raw format, any size: only the caps' size and the metadata are
 * read.  An odd 33 x 17 frame has its centre at (16, 8) and the default
 * dead band 1.7. */
static void
test_any_format (void **state)
{
  static const GstVideoFormat formats[] = {
    GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_BGRx,
    GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12, GST_VIDEO_FORMAT_YUY2,
    GST_VIDEO_FORMAT_GRAY16_LE,
  };
  gchar *path = gt_path ("pantilt-formats.csv");
  guint f;

  (void) state;
  for (f = 0; f < G_N_ELEMENTS (formats); f++) {
    gchar **lines;
    Sink s;

    sink_start_caps (&s, formats[f], 33, 17, "device", "dry-run",
        "log-location", path, NULL);
    push_at (&s, 17, 9);        /* 1 off: inside */
    push_at (&s, 18, 8);        /* 2 off: pan */
    push_at (&s, 16, 6);        /* -2: tilt up */
    sink_stop (&s);
    lines = read_log (path, 4);
    expect_row (lines, 2, 2, "track", 1, 2, 0, 5, 0, QUS (5), QUS (0));
    expect_row (lines, 3, 3, "track", 1, 0, -2, 5, -5, QUS (5), QUS (-5));
    g_strfreev (lines);
  }
  g_unlink (path);
  g_free (path);
}

/* A new frame size changes the centre and the default dead band; the
 * camera stays where it points. */
static void
test_renegotiate (void **state)
{
  gchar *path = gt_path ("pantilt-renegotiate.csv");
  gchar **lines;
  Sink s;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, NULL);
  push_at (&s, 600, 240);
  push_at (&s, 350, 240);       /* 30.5: inside 48 */
  gst_harness_set_src_caps_str (s.h,
      "video/x-raw,format=GRAY8,width=320,height=240,framerate=25/1");
  gst_video_info_set_format (&s.info, GST_VIDEO_FORMAT_GRAY8, 320, 240);
  push_at (&s, 190, 120);       /* 30.5: outside 24 */
  sink_stop (&s);
  lines = read_log (path, 4);
  expect_row (lines, 2, 1, "track", 1, 280.5, 0.5, 5, 0, QUS (5), QUS (0));
  expect_row (lines, 3, 3, "track", 1, 30.5, 0.5, 10, 0, QUS (10), QUS (0));
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* ---- which track ---- */

/* A frame with tracks (id, x, y), n of them. */
static GstBuffer *
frame_with (Sink * s, gint n, ...)
{
  GstBuffer *buf = frame_new (s);
  va_list ap;
  gint i;

  va_start (ap, n);
  for (i = 0; i < n; i++) {
    gint id = va_arg (ap, gint), x = va_arg (ap, gint), y = va_arg (ap, gint);

    add_track (buf, id, x, y);
  }
  va_end (ap);
  return buf;
}

static void
test_target_selection (void **state)
{
  gchar *path = gt_path ("pantilt-select.csv");
  GstVideoRegionOfInterestMeta *m;
  GstBuffer *buf;
  gchar **lines;
  Sink s;

  (void) state;
  sink_start (&s, "device", "dry-run", "log-location", path, NULL);
  /* -1: the oldest, the smallest id, wherever it is in the list. */
  push (&s, frame_with (&s, 3, 3, 600, 240, 1, 20, 240, 2, 320, 400));
  /* A chosen id. */
  g_object_set (s.h->element, "target-id", 2, NULL);
  push (&s, frame_with (&s, 3, 3, 600, 240, 1, 20, 240, 2, 320, 400));
  /* Id 2 is not in this frame: the oldest instead... */
  push (&s, frame_with (&s, 2, 3, 600, 240, 1, 20, 240));
  /* ... and 2 again as soon as it is back, though older ones come after
   * it. */
  push (&s, frame_with (&s, 3, 2, 320, 400, 3, 600, 240, 1, 20, 240));
  /* -1 again, with the oldest gone: the oldest of the others. */
  g_object_set (s.h->element, "target-id", -1, NULL);
  push (&s, frame_with (&s, 2, 3, 600, 240, 2, 320, 400));

  /* A "track" meta without libtrack's parameters counts by its meta id
   * and the centre of its box; other ROI types do not count, even with
   * a smaller id. */
  g_object_set (s.h->element, "target-id", 7, NULL);
  buf = frame_with (&s, 1, 2, 320, 400);
  m = gst_buffer_add_video_region_of_interest_meta (buf, "vehicle", 0, 0,
      9, 9);
  m->id = 0;
  m = gst_buffer_add_video_region_of_interest_meta (buf, "track", 590, 230,
      21, 21);
  m->id = 7;
  push (&s, buf);
  g_object_set (s.h->element, "target-id", -1, NULL);
  buf = frame_new (&s);
  m = gst_buffer_add_video_region_of_interest_meta (buf, "vehicle", 0, 0,
      9, 9);
  m->id = 0;
  add_track (buf, 5, 600, 20);
  push (&s, buf);
  /* A foreign box reaching past the frame: its centre, (649.5, 489.5),
   * is taken at the nearest pixel of the frame, (639, 479). */
  buf = frame_new (&s);
  m = gst_buffer_add_video_region_of_interest_meta (buf, "track", 630, 470,
      40, 40);
  m->id = 9;
  push (&s, buf);
  sink_stop (&s);

  lines = read_log (path, 10);
  expect_row (lines, 2, 1, "track", 1, -299.5, 0.5, -5, 0, QUS (-5),
      QUS (0));
  expect_row (lines, 3, 2, "track", 2, 0.5, 160.5, -5, 5, QUS (-5), QUS (5));
  expect_row (lines, 4, 3, "track", 1, -299.5, 0.5, -10, 5, QUS (-10),
      QUS (5));
  expect_row (lines, 5, 4, "track", 2, 0.5, 160.5, -10, 10, QUS (-10),
      QUS (10));
  expect_row (lines, 6, 5, "track", 2, 0.5, 160.5, -10, 15, QUS (-10),
      QUS (15));
  /* The box (590, 230) 21 x 21: centre (600, 240). */
  expect_row (lines, 7, 6, "track", 7, 280.5, 0.5, -5, 15, QUS (-5),
      QUS (15));
  expect_row (lines, 8, 7, "track", 5, 280.5, -219.5, 0, 10, QUS (0),
      QUS (10));
  expect_row (lines, 9, 8, "track", 9, 319.5, 239.5, 5, 15, QUS (5),
      QUS (15));
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* ---- errors at start ---- */

static void
test_start_errors (void **state)
{
  gchar *text, *path = gt_path ("pantilt-errors.csv");

  (void) state;
  expect_start_error ("No servo controller for device "
      "\"ssc32:/nonexistent/ttyUSB9\": cannot open /nonexistent/ttyUSB9 "
      "(SSC-32): No such file or directory.", "device",
      "ssc32:/nonexistent/ttyUSB9", NULL);
  expect_start_error ("No servo controller for device "
      "\"maestro:/nonexistent/ttyACM0@115200\": cannot open "
      "/nonexistent/ttyACM0 (Maestro)", "device",
      "maestro:/nonexistent/ttyACM0@115200", NULL);
  text = start_error ("device", "servo:/dev/ttyS0", NULL);
  assert_contains (text, "Could not use device \"servo:/dev/ttyS0\": "
      "unknown device");
  assert_contains (text, "dry-run");    /* the accepted forms */
  g_free (text);
  expect_start_error ("No device given", "device", "", NULL);
  expect_start_error ("No device given", "device", NULL, NULL);
  expect_start_error ("pan-channel and tilt-channel are both 3", "device",
      "dry-run", "pan-channel", 3, "tilt-channel", 3, NULL);
  expect_start_error ("Invalid pan-tilt settings: pan_servo.neutral_us 2500 "
      "is outside min_us..max_us (1000..2000)", "device", "dry-run",
      "pan-neutral", 2500, NULL);
  expect_start_error ("tilt_servo.max_us 900 is outside", "device",
      "dry-run", "tilt-max-pulse", 900, NULL);
  /* A Maestro takes targets up to 16383 quarter-microseconds. */
  expect_start_error ("pan-min-pulse..pan-max-pulse (1000..4096 us) is "
      "outside what dry run (sends nothing) accepts (0..4095 us)", "device",
      "dry-run", "pan-max-pulse", 4096, NULL);
  expect_start_error ("Could not open file \"/nonexistent/pantilt.csv\" for "
      "writing.", "device", "dry-run", "log-location",
      "/nonexistent/pantilt.csv", NULL);
  /* Nothing half done is left: the log a failed start opened is closed
   * (only its header), and the element starts once the fault is gone. */
  expect_start_error ("No servo controller", "device",
      "ssc32:/nonexistent/ttyUSB9", "log-location", path, NULL);
  {
    gchar **lines = read_log (path, 0);

    g_strfreev (lines);
  }
  g_unlink (path);
  g_free (path);
}

/* ---- serial controllers through a pty ---- */

typedef struct
{
  int master;
  int slave;                    /* held open, so that the master never sees
                                   a hang-up when the element closes */
  char name[64];
} Pty;

static void
pty_open (Pty * p, gboolean hold_slave)
{
  p->master = posix_openpt (O_RDWR | O_NOCTTY | O_CLOEXEC);
  assert_true (p->master >= 0);
  assert_int_equal (grantpt (p->master), 0);
  assert_int_equal (unlockpt (p->master), 0);
  assert_int_equal (ptsname_r (p->master, p->name, sizeof p->name), 0);
  p->slave = hold_slave ? open (p->name, O_RDWR | O_NOCTTY | O_CLOEXEC) : -1;
  assert_true (!hold_slave || p->slave >= 0);
}

static void
pty_close (Pty * p)
{
  if (p->slave >= 0)
    close (p->slave);
  if (p->master >= 0)
    close (p->master);
  p->slave = p->master = -1;
}

/* The next n bytes from the controller's side are exactly want; a later
 * command checked this way also proves that nothing came in between.  The
 * bound on the wait only guards against a hang. */
static void
pty_expect (Pty * p, const void *want, gsize n)
{
  guint8 got[256];
  gsize have = 0;

  assert_true (n <= sizeof got);
  while (have < n) {
    struct pollfd pfd = { p->master, POLLIN, 0 };
    ssize_t r;

    assert_int_equal (poll (&pfd, 1, 5000), 1);
    r = read (p->master, got + have, n - have);
    assert_true (r > 0);
    have += (gsize) r;
  }
  assert_memory_equal (got, want, n);
}

static void
pty_expect_text (Pty * p, const gchar * want)
{
  pty_expect (p, want, strlen (want));
}

/* The Maestro's compact protocol: set target 0x84, channel, the target's
 * low and high 7 bits. */
#define TARGET(ch, qus) 0x84, (ch), (qus) & 0x7f, (qus) >> 7

static void
test_maestro_serial (void **state)
{
  Pty p;
  Sink s;
  gchar *device;

  (void) state;
  pty_open (&p, TRUE);
  device = g_strdup_printf ("maestro:%s", p.name);
  sink_start (&s, "device", device, "pan-channel", 2, "tilt-channel", 5,
      "speed", 20, "acceleration", 3, NULL);
  /* At start: speed (0x87) and acceleration (0x89) of each servo, then
   * home, pan and tilt in one write. */
  pty_expect (&p, (guint8[]) {
      0x87, 2, 20, 0, 0x89, 2, 3, 0, 0x87, 5, 20, 0, 0x89, 5, 3, 0}, 16);
  pty_expect (&p, (guint8[]) {
      TARGET (2, 6000), TARGET (5, 6000)}, 8);
  push_at (&s, 600, 240);
  pty_expect (&p, (guint8[]) {
      TARGET (2, 6200), TARGET (5, 6000)}, 8);
  push_at (&s, 320, 240);       /* inside: nothing... */
  push_at (&s, 20, 20);         /* ... so these are the next bytes */
  pty_expect (&p, (guint8[]) {
      TARGET (2, 6000), TARGET (5, 5800)}, 8);
  sink_stop (&s);
  pty_expect (&p, (guint8[]) {
      TARGET (2, 6000), TARGET (5, 6000)}, 8);
  g_free (device);
  pty_close (&p);
}

static void
test_ssc32_serial (void **state)
{
  Pty p;
  Sink s;
  gchar *device, *text;

  (void) state;
  pty_open (&p, TRUE);
  device = g_strdup_printf ("ssc32:%s@115200", p.name);
  /* The SSC-32 has no speed setting of its own: libtrack sends it with
   * each move, 25 us/s a Maestro unit. */
  sink_start (&s, "device", device, "tilt-channel", 16, "speed", 4, NULL);
  pty_expect_text (&p, "#0P1500S100#16P1500S100\r");
  push_at (&s, 600, 400);
  pty_expect_text (&p, "#0P1550S100#16P1550S100\r");
  push_at (&s, 600, 240);
  pty_expect_text (&p, "#0P1600S100#16P1550S100\r");
  sink_stop (&s);
  pty_expect_text (&p, "#0P1500S100#16P1500S100\r");

  /* What an SSC-32 cannot do is refused when the element starts. */
  text = start_error ("device", device, "acceleration", 3, NULL);
  assert_contains (text, "Could not set the pan servo's speed or "
      "acceleration on Lynxmotion SSC-32 on ");
  assert_contains (text, "has no acceleration limit");
  g_free (text);
  expect_start_error ("speed 2622 is outside 0..2621", "device", device,
      "speed", 2622, NULL);
  expect_start_error ("tilt-min-pulse..tilt-max-pulse (400..2000 us) is "
      "outside what Lynxmotion SSC-32", "device", device, "tilt-min-pulse",
      400, "tilt-neutral", 1000, NULL);
  g_free (device);
  pty_close (&p);
}

/* A Maestro on a serial port that goes away while playing (its pty's
 * master closes: writes fail) and comes back under the same name, as
 * /dev/serial/by-id gives one. */
static void
test_serial_lost_and_back (void **state)
{
  gchar *dir, *link, *device, *path = gt_path ("pantilt-lost.csv");
  gchar *text, **lines;
  Pty p;
  Sink s;
  gint i;

  (void) state;
  dir = g_dir_make_tmp ("lt-pantilt-XXXXXX", NULL);
  assert_non_null (dir);
  link = g_build_filename (dir, "ttyACM0", NULL);
  pty_open (&p, FALSE);
  assert_int_equal (symlink (p.name, link), 0);
  device = g_strdup_printf ("maestro:%s", link);
  sink_start (&s, "device", device, "log-location", path, NULL);
  pty_expect (&p, (guint8[]) {
      TARGET (0, 6000), TARGET (1, 6000)}, 8);
  push_at (&s, 600, 240);       /* frame 1, 0 ms */
  pty_expect (&p, (guint8[]) {
      TARGET (0, 6200), TARGET (1, 6000)}, 8);

  /* Gone. */
  pty_close (&p);
  g_unlink (link);
  push_at (&s, 600, 240);       /* frame 2, 40 ms: the command fails */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  assert_contains (text, "Lost the servo controller Pololu Maestro, "
      "compact protocol on ");
  assert_contains (text, "Input/output error");
  g_free (text);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_ERROR, NULL), 0);
  /* Buffers are still taken; the device is looked for a second later,
   * at frame 27 (1040 ms), in vain. */
  for (i = 3; i <= 27; i++)
    push_at (&s, 600, 240);

  /* Back: found at the next attempt, a second after the last one (frame
   * 52), not before: the first bytes the new port sees are the
   * reconnection's. */
  pty_open (&p, TRUE);
  assert_int_equal (symlink (p.name, link), 0);
  for (i = 28; i <= 51; i++)
    push_at (&s, 600, 240);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_INFO, NULL), 0);
  /* Frame 52: reconnected.  The target is centred now, so the law does
   * not move, but the position is sent all the same: the controller may
   * have lost power.  The law held while lost, at pan 10, where the
   * failed command of frame 2 left it. */
  push_at (&s, 320, 240);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_INFO, &text), 1);
  assert_contains (text, "Reconnected to the servo controller Pololu "
      "Maestro, compact protocol on ");
  g_free (text);
  pty_expect (&p, (guint8[]) {
      TARGET (0, 6400), TARGET (1, 6000)}, 8);
  push_at (&s, 600, 240);
  pty_expect (&p, (guint8[]) {
      TARGET (0, 6600), TARGET (1, 6000)}, 8);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);
  pty_expect (&p, (guint8[]) {
      TARGET (0, 6000), TARGET (1, 6000)}, 8);

  lines = read_log (path, 6);
  {
    Row r;

    parse_row (lines[3], &r);
    assert_int_equal (r.frame, 2);
    assert_int_equal (r.result, LT_ERROR_NO_DEVICE);
    g_free (r.event);
  }
  expect_row (lines, 4, 52, "reconnect", 1, 0.5, 0.5, 10, 0, QUS (10),
      QUS (0));
  expect_row (lines, 5, 53, "track", 1, 280.5, 0.5, 15, 0, QUS (15),
      QUS (0));
  expect_row (lines, 6, 53, "stop", -1, 0, 0, 0, 0, QUS (0), QUS (0));
  g_strfreev (lines);

  pty_close (&p);
  g_unlink (link);
  g_rmdir (dir);
  g_unlink (path);
  g_free (path);
  g_free (device);
  g_free (link);
  g_free (dir);
}

/* A limit the pulse range cannot reach: one warning at start that names
 * each such property and the limit reached instead (lt_pantilt_get_limits),
 * none for limits that are reached (the defaults among them), and no more
 * while the camera runs into it; the log shows it stops there. */
static void
test_unreachable_limits (void **state)
{
  static const gchar *pan_max_90 = "pan-max 90 degrees is out of reach of "
      "the pan servo's pulse range (1000..2000 us, neutral 1500 us, 10 us "
      "per degree): the reachable pan-max is 50 degrees.";
  gchar *path = gt_path ("pantilt-unreachable.csv");
  gchar *text, *want, **lines;
  Sink s;
  gint i;

  (void) state;
  /* The defaults agree: nothing to say. */
  sink_start (&s, "device", "dry-run", NULL);
  push_at (&s, 639, 479);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);
  /* Nor with fewer us per degree, which reach +-100. */
  sink_start (&s, "device", "dry-run", "pan-min", -90.0, "pan-max", 90.0,
      "pan-us-per-degree", 5.0, NULL);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);

  /* The old default, 90: cut at 50, said once however far the target
   * pulls. */
  sink_start (&s, "device", "dry-run", "pan-max", 90.0, "step", 20.0,
      "log-location", path, NULL);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  assert_string_equal (text, pan_max_90);
  g_free (text);
  for (i = 0; i < 5; i++)
    push_at (&s, 639, 239);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);
  /* start, 20, 40, 50, then nothing moves; stop. */
  lines = read_log (path, 5);
  expect_row (lines, 3, 2, "track", 1, 319.5, -0.5, 40, 0, QUS (40),
      QUS (0));
  expect_row (lines, 4, 3, "track", 1, 319.5, -0.5, 50, 0, QUS (50),
      QUS (0));
  g_strfreev (lines);

  /* Several in one warning, in the order pan-min, pan-max, tilt-min,
   * tilt-max. */
  sink_start (&s, "device", "dry-run", "pan-min", -90.0, "pan-max", 90.0,
      "tilt-max", 60.0, "tilt-us-per-degree", 8.0, NULL);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  assert_string_equal (text, "pan-min -90 degrees is out of reach of the "
      "pan servo's pulse range (1000..2000 us, neutral 1500 us, 10 us per "
      "degree): the reachable pan-min is -50 degrees. pan-max 90 degrees "
      "is out of reach of the pan servo's pulse range (1000..2000 us, "
      "neutral 1500 us, 10 us per degree): the reachable pan-max is 50 "
      "degrees.");
  g_free (text);
  sink_stop (&s);
  sink_start (&s, "device", "dry-run", "tilt-min", -60.0, "tilt-max", 70.0,
      "tilt-us-per-degree", 8.0, NULL);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  assert_string_equal (text, "tilt-max 70 degrees is out of reach of the "
      "tilt servo's pulse range (1000..2000 us, neutral 1500 us, 8 us per "
      "degree): the reachable tilt-max is 62.5 degrees.");
  g_free (text);
  sink_stop (&s);

  /* A reversed servo off centre, 1200 - 10 a in 1000..2000 us, reaches
   * -80..20: the default pan-max is out of reach, pan-min is not. */
  sink_start (&s, "device", "dry-run", "pan-invert", TRUE, "pan-neutral",
      1200, NULL);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  want = g_strdup ("pan-max 50 degrees is out of reach of the pan servo's "
      "pulse range (1000..2000 us, neutral 1200 us, 10 us per degree): the "
      "reachable pan-max is 20 degrees.");
  assert_string_equal (text, want);
  g_free (want);
  g_free (text);
  sink_stop (&s);

  g_unlink (path);
  g_free (path);
}

/* A log that cannot be written (/dev/full): its header and the home
 * command are flushed at start, so the start fails with an error that
 * names the file and the real cause, once, and the pipeline reaches NULL
 * within a second; 20 runs, since an ordering problem would depend on
 * timing.  (GstBaseSink adds its own "Failed to start" error after it.) */
static void
test_full_disk (void **state)
{
  guint k;

  (void) state;
  for (k = 0; k < 20; k++) {
    GtLaunch run;
    const GtError *e;
    guint i, ours = 0;

    gt_launch ("videotestsrc num-buffers=20 ! video/x-raw,width=64,height=48 "
        "! pantiltsink name=pt device=dry-run log-location=/dev/full", 10000,
        1000, &run);
    assert_false (run.timed_out);
    assert_false (run.eos);
    assert_true (run.stopped);
    e = gt_launch_error (&run, 0);
    assert_string_equal (e->src, "pt");
    assert_int_equal (e->domain, GST_RESOURCE_ERROR);
    assert_int_equal (e->code, GST_RESOURCE_ERROR_NO_SPACE_LEFT);
    assert_string_equal (e->text, "Could not write to file \"/dev/full\": "
        "No space left on device.");
    for (i = 0; (e = gt_launch_error (&run, i)); i++)
      ours += strstr (e->text, "/dev/full") != NULL;
    assert_int_equal (ours, 1);
    gt_launch_clear (&run);
  }
}

static GstBusSyncReply
count_errors (GstBus * bus, GstMessage * msg, gpointer data)
{
  (void) bus;
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR)
    (*(gint *) data)++;
  return GST_BUS_PASS;
}

/* A log that fills up while playing, on a regular file: the process's
 * file size limit (RLIMIT_FSIZE, with SIGXFSZ ignored) makes the write
 * that crosses it fail with EFBIG, as a full disk would with ENOSPC.  The
 * frame whose row cannot be written is an error (WRITE, the real cause),
 * posted once, and the stream stops there. */
static void
test_log_fills_up (void **state)
{
  gchar *path = gt_path ("pantilt-fills-up.csv");
  gchar *want;
  gint stop_errors = 0;
  struct rlimit old, lim;
  void (*old_handler) (int);
  GstFlowReturn ret = GST_FLOW_OK;
  GstMessage *msg;
  GError *err = NULL;
  Sink s;
  gint i;

  (void) state;
  assert_int_equal (getrlimit (RLIMIT_FSIZE, &old), 0);
  lim = old;
  /* The header and the start row (about 120 bytes) fit, a few more rows
   * do, not ten. */
  lim.rlim_cur = 300;
  old_handler = signal (SIGXFSZ, SIG_IGN);
  assert_int_equal (setrlimit (RLIMIT_FSIZE, &lim), 0);
  sink_start (&s, "device", "dry-run", "log-location", path, NULL);
  for (i = 0; i < 10 && ret == GST_FLOW_OK; i++) {
    GstBuffer *buf = frame_new (&s);

    add_track (buf, 1, 639, 239);
    ret = gst_harness_push (s.h, buf);
  }
  assert_int_equal (setrlimit (RLIMIT_FSIZE, &old), 0);
  signal (SIGXFSZ, old_handler);
  assert_int_equal (ret, GST_FLOW_ERROR);
  assert_true (i > 1 && i < 10);

  msg = gst_bus_pop_filtered (s.bus, GST_MESSAGE_ERROR);
  assert_non_null (msg);
  gst_message_parse_error (msg, &err, NULL);
  assert_true (g_error_matches (err, GST_RESOURCE_ERROR,
          GST_RESOURCE_ERROR_WRITE));
  want = g_strdup_printf ("Could not write to file \"%s\": File too large.",
      path);
  assert_string_equal (err->message, want);
  g_free (want);
  g_clear_error (&err);
  gst_message_unref (msg);
  /* Once: not again at stop (counted as posted: the bus is flushed). */
  gst_bus_set_sync_handler (s.bus, count_errors, &stop_errors, NULL);
  sink_stop (&s);
  assert_int_equal (stop_errors, 0);
  g_unlink (path);
  g_free (path);
}

int
main (void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test (test_property_docs_and_defaults),
    cmocka_unit_test (test_property_ranges),
    cmocka_unit_test (test_dry_run_moves),
    cmocka_unit_test (test_dry_run_limits),
    cmocka_unit_test (test_unreachable_limits),
    cmocka_unit_test (test_dry_run_mapping),
    cmocka_unit_test (test_dry_run_deadband_step),
    cmocka_unit_test (test_any_format),
    cmocka_unit_test (test_renegotiate),
    cmocka_unit_test (test_target_selection),
    cmocka_unit_test (test_start_errors),
    cmocka_unit_test (test_maestro_serial),
    cmocka_unit_test (test_ssc32_serial),
    cmocka_unit_test (test_serial_lost_and_back),
    cmocka_unit_test (test_full_disk),
    cmocka_unit_test (test_log_fills_up),
    cmocka_unit_test (test_no_glib_criticals),
  };

  gt_init ("pantiltsink");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
