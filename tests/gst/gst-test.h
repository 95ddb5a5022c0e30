/* Helpers shared by the element tests: GStreamer set-up with GLib warnings
 * counted, synthetic frames of any format with padded strides, and read-back
 * of region-of-interest metadata, bus messages and files. */
#ifndef LT_GST_TEST_H
#define LT_GST_TEST_H

#include <gst/gst.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

G_BEGIN_DECLS

/* gst_init with a log writer that counts GLib warnings and criticals (and
 * prints them); fails the program if element is not registered. */
void gt_init (const gchar * element);
gint gt_warnings (void);
gint gt_criticals (void);
const gchar *gt_last_warning (void);

/* A width x height frame whose rows are pad bytes longer than GStreamer's
 * default stride (pad > 0: a GstVideoMeta carries the strides and offsets).
 * Every byte, the padding included, starts as a saturated red pattern
 * (255, 0, 0, ...), which must never show up as a detection.  info, if not
 * NULL, receives the layout. */
GstBuffer *gt_frame_new (GstVideoFormat format, gint width, gint height,
    gint pad, GstVideoInfo * info);

/* Maps a buffer made by gt_frame_new (or its output) for reading and
 * writing, with the layout of its meta if it has one. */
void gt_map (GstBuffer * buffer, GstVideoFormat format, gint width,
    gint height, GstVideoFrame * frame, GstMapFlags flags);

/* Colour (r, g, b) at (x, y): the RGB components (alpha 255), or for grey and
 * YUV frames the luma (77 R + 150 G + 29 B + 128) >> 8 (so grey r = g = b = v
 * stays v) with chroma 128. */
void gt_put (GstVideoFrame * frame, gint x, gint y, guint8 r, guint8 g,
    guint8 b);
void gt_fill (GstVideoFrame * frame, gint x, gint y, gint w, gint h,
    guint8 r, guint8 g, guint8 b);
/* Component comp (GST_VIDEO_COMP_*) of the pixel at (x, y). */
guint8 gt_get (const GstVideoFrame * frame, guint comp, gint x, gint y);

/* A fixed pseudo-random grey texture: value of (x, y) for a seed, so that
 * template matching on it has exactly one best match. */
guint8 gt_texture (guint32 seed, gint x, gint y);

/* A frame of gt_texture (1, x, y) with n textured ps x ps squares, the
 * i-th at top-left (px[i], py[i]) of texture gt_texture (2 + i, ...), the
 * later ones over the earlier. */
GstBuffer *gt_squares (GstVideoFormat format, gint width, gint height,
    gint n, const gint * px, const gint * py, gint ps);

/* "video/x-raw,format=F,width=W,height=H,framerate=25/1" */
gchar *gt_caps (GstVideoFormat format, gint width, gint height);

/* A harness around a new element of factory (aborting if there is none),
 * with the NULL-terminated properties set and src caps of gt_caps(). */
GstHarness *gt_harness_new (const gchar * factory, GstVideoFormat format,
    gint width, gint height, const gchar * first_prop, ...);

/* Pushes buf (which must flow) and returns the output buffer. */
GstBuffer *gt_run (GstHarness * h, GstBuffer * buf);

/* A bus set on element (which keeps a reference); unref when done. */
GstBus *gt_bus (GstElement * element);
/* The next element message called name already on the bus, or NULL. */
GstMessage *gt_pop_element (GstBus * bus, const gchar * name);
/* The number of messages of the given type(s) on the bus (popped); the
 * text of the first error, warning or info among them in *first_text if
 * that is NULL (g_free it). */
gint gt_count_messages (GstBus * bus, GstMessageType types,
    gchar ** first_text);

/* Plays element from a pad of the test's, sends it caps and a frame of
 * that format: the flow return of the push, and the first error message
 * posted (if error != NULL and *error == NULL). */
GstFlowReturn gt_negotiate (GstElement * element, const gchar * caps,
    gchar ** error);

/* The index-th region-of-interest meta of type roi_type, in the order they
 * were attached, or NULL; and how many there are. */
GstVideoRegionOfInterestMeta *gt_roi (GstBuffer * buffer,
    const gchar * roi_type, guint index);
guint gt_roi_count (GstBuffer * buffer, const gchar * roi_type);

/* A path in the test's build directory. */
gchar *gt_path (const gchar * name);
/* The lines of a file (without their '\n'), NULL-terminated. */
gchar **gt_read_lines (const gchar * path);

/* An error message of a pipeline run by gt_launch. */
typedef struct {
  gchar *src;                   /* the posting element's name */
  GQuark domain;
  gint code;
  gchar *text, *debug;          /* message and debug text ("" if none) */
} GtError;

/* What a pipeline did in gt_launch: the errors it posted from start to
 * NULL, in order (GtError *), whether it reached the end of stream, and
 * whether the state change to NULL succeeded in time with every element in
 * NULL (no streaming thread left running). */
typedef struct {
  GPtrArray *errors;
  gboolean eos;
  gboolean timed_out;           /* neither an error nor EOS in run_ms */
  gboolean stopped;
} GtLaunch;

/* Plays gst_parse_launch (description) until its first error or end of
 * stream, at most run_ms; then sets it to NULL from another thread and
 * waits at most stop_ms for that (a pipeline that does not stop is leaked,
 * and stopped is FALSE). */
void gt_launch (const gchar * description, guint run_ms, guint stop_ms,
    GtLaunch * out);
/* The same with a pipeline of the caller's, whose reference it takes. */
void gt_launch_pipeline (GstElement * pipeline, guint run_ms, guint stop_ms,
    GtLaunch * out);
/* gst_parse_launch (description), aborting on any error. */
GstElement *gt_parse (const gchar * description);
void gt_launch_clear (GtLaunch * run);
/* The number of errors posted by the element called name. */
guint gt_launch_errors_from (const GtLaunch * run, const gchar * name);
/* The index-th error, or NULL. */
const GtError *gt_launch_error (const GtLaunch * run, guint index);

/* The RGB family and every format of templatetrack. */
extern const GstVideoFormat gt_rgb_formats[10];

G_END_DECLS

#endif
