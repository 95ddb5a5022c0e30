/* pantiltsink in a GstHarness, shared by its element tests
 * (pantiltsink-sink.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "pantiltsink-sink.h"

/* The element with properties set (most are read when it starts). */
GstElement *
element_new (const gchar * first_prop, va_list ap)
{
  GstElement *e = gst_element_factory_make ("pantiltsink", NULL);

  assert_non_null (e);
  if (first_prop)
    g_object_set_valist (G_OBJECT (e), first_prop, ap);
  return e;
}

/* A playing sink (started, so its device is open) fed with caps for a
 * w x h frame of fmt; its bus set before it starts. */
void
sink_start_caps (Sink * s, GstVideoFormat fmt, gint w, gint h,
    const gchar * first_prop, ...)
{
  GstElement *e;
  gchar *caps;
  va_list ap;

  memset (s, 0, sizeof *s);
  va_start (ap, first_prop);
  e = element_new (first_prop, ap);
  va_end (ap);
  s->bus = gt_bus (e);
  s->h = gst_harness_new_with_element (e, "sink", NULL);
  gst_object_unref (e);
  caps = gt_caps (fmt, w, h);
  gst_harness_set_src_caps_str (s->h, caps);
  g_free (caps);
  gst_video_info_set_format (&s->info, fmt, w, h);
}

/* Stops the sink (home-on-stop sends then) and frees it all. */
void
sink_stop (Sink * s)
{
  gst_harness_teardown (s->h);
  gst_bus_set_flushing (s->bus, TRUE);
  gst_object_unref (s->bus);
  s->h = NULL;
}

/* An empty frame for the negotiated format, 25 frames a second. */
GstBuffer *
frame_new (Sink * s)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, s->info.size, NULL);

  GST_BUFFER_PTS (buf) = (GstClockTime) s->n * FRAME_NS;
  GST_BUFFER_DURATION (buf) = FRAME_NS;
  s->n++;
  return buf;
}

/* A track as templatetrack attaches it: its 16 x 16 template box centred
 * on (x, y), the id, and a libtrack/track parameter structure. */
void
add_track (GstBuffer * buf, gint id, gint x, gint y)
{
  GstVideoRegionOfInterestMeta *m;

  m = gst_buffer_add_video_region_of_interest_meta (buf, "track",
      MAX (x - 8, 0), MAX (y - 8, 0), 16, 16);
  m->id = id;
  m->parent_id = -1;
  gst_video_region_of_interest_meta_add_param (m,
      gst_structure_new ("libtrack/track", "id", G_TYPE_INT, id, "x",
          G_TYPE_INT, x, "y", G_TYPE_INT, y, "score", G_TYPE_DOUBLE, 1.5,
          NULL));
}

/* Pushes a frame with one track, id 1, at (x, y) (x < 0: no track). */
void
push_at (Sink * s, gint x, gint y)
{
  GstBuffer *buf = frame_new (s);

  if (x >= 0)
    add_track (buf, 1, x, y);
  assert_int_equal (gst_harness_push (s->h, buf), GST_FLOW_OK);
}

void
push (Sink * s, GstBuffer * buf)
{
  assert_int_equal (gst_harness_push (s->h, buf), GST_FLOW_OK);
}

/* The number of messages of type on the bus (popped), the text of the
 * first one in *text if text is not NULL (g_free it). */
gint
pop_messages (GstBus * bus, GstMessageType type, gchar ** text)
{
  if (text)
    *text = NULL;
  return gt_count_messages (bus, type, text);
}

void
assert_contains (const gchar * text, const gchar * want)
{
  if (!text || !strstr (text, want))
    fail_msg ("\"%s\" not in \"%s\"", want, text ? text : "(null)");
}

/* Starts an element that must fail to start; returns the text of its
 * error message (g_free it). */
gchar *
start_error_valist (const gchar * first_prop, va_list ap)
{
  GstElement *e = element_new (first_prop, ap);
  GstBus *bus = gt_bus (e);
  gchar *text;

  assert_int_equal (gst_element_set_state (e, GST_STATE_PAUSED),
      GST_STATE_CHANGE_FAILURE);
  /* The element's own error first; GstBaseSink's "Failed to start" after
   * it. */
  assert_int_equal (pop_messages (bus, GST_MESSAGE_ERROR, &text), 2);
  assert_non_null (text);
  gst_element_set_state (e, GST_STATE_NULL);
  gst_bus_set_flushing (bus, TRUE);
  gst_object_unref (bus);
  gst_object_unref (e);
  return text;
}

gchar *
start_error (const gchar * first_prop, ...)
{
  gchar *text;
  va_list ap;

  va_start (ap, first_prop);
  text = start_error_valist (first_prop, ap);
  va_end (ap);
  return text;
}

/* The element fails to start with an error that says want. */
void
expect_start_error (const gchar * want, const gchar * first_prop, ...)
{
  gchar *text;
  va_list ap;

  va_start (ap, first_prop);
  text = start_error_valist (first_prop, ap);
  va_end (ap);
  assert_contains (text, want);
  g_free (text);
}

void
test_no_glib_criticals (void **state)
{
  (void) state;
  assert_int_equal (gt_criticals (), 0);
}
