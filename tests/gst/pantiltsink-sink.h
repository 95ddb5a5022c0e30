/* pantiltsink in a GstHarness, shared by its two element tests
 * (test-pantiltsink.c: dry run, pseudo-terminals, properties;
 * test-pantiltsink-usb.c: Maestros emulated by umockdev): start and stop a
 * sink, push frames carrying one track as templatetrack attaches it, read
 * the bus, and expect errors at start. */
#ifndef LT_PANTILTSINK_SINK_H
#define LT_PANTILTSINK_SINK_H

#include <stdarg.h>

#include "gst-test.h"

G_BEGIN_DECLS

/* The frame size of sink_start, and 25 frames a second. */
#define W 640
#define H 480
#define FRAME_NS (40 * GST_MSECOND)

typedef struct
{
  GstHarness *h;
  GstBus *bus;
  GstVideoInfo info;
  gint64 n;                     /* buffers pushed */
} Sink;

/* The element with properties set (most are read when it starts). */
GstElement *element_new (const gchar * first_prop, va_list ap);

/* A playing sink (started, so its device is open) fed with caps for a
 * w x h frame of fmt; its bus set before it starts.  sink_start: GRAY8,
 * W x H. */
void sink_start_caps (Sink * s, GstVideoFormat fmt, gint w, gint h,
    const gchar * first_prop, ...) G_GNUC_NULL_TERMINATED;
#define sink_start(s, ...) \
  sink_start_caps (s, GST_VIDEO_FORMAT_GRAY8, W, H, __VA_ARGS__)

/* Stops the sink (home-on-stop sends then) and frees it all. */
void sink_stop (Sink * s);

/* An empty frame for the negotiated format, 25 frames a second. */
GstBuffer *frame_new (Sink * s);

/* A track as templatetrack attaches it: its 16 x 16 template box centred
 * on (x, y), the id, and a libtrack/track parameter structure. */
void add_track (GstBuffer * buf, gint id, gint x, gint y);

/* Pushes a frame with one track, id 1, at (x, y) (x < 0: no track). */
void push_at (Sink * s, gint x, gint y);
/* Pushes buf, which must be accepted. */
void push (Sink * s, GstBuffer * buf);

/* The number of messages of type on the bus (popped), the text of the
 * first one in *text if text is not NULL (g_free it). */
gint pop_messages (GstBus * bus, GstMessageType type, gchar ** text);

/* Fails the test unless want is in text. */
void assert_contains (const gchar * text, const gchar * want);

/* Starts an element that must fail to start; returns the text of its
 * error message (g_free it). */
gchar *start_error_valist (const gchar * first_prop, va_list ap);
gchar *start_error (const gchar * first_prop, ...) G_GNUC_NULL_TERMINATED;
/* The element fails to start with an error that says want. */
void expect_start_error (const gchar * want, const gchar * first_prop, ...)
    G_GNUC_NULL_TERMINATED;

/* A cmocka test, run last: no GLib critical was logged. */
void test_no_glib_criticals (void **state);

G_END_DECLS

#endif /* LT_PANTILTSINK_SINK_H */
