/* Helpers shared by the element tests (gst-test.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gst-test.h"

const GstVideoFormat gt_rgb_formats[10] = {
  GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_BGR, GST_VIDEO_FORMAT_RGBx,
  GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR,
  GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA, GST_VIDEO_FORMAT_ARGB,
  GST_VIDEO_FORMAT_ABGR,
};

static gint warnings, criticals;
static gchar last_warning[512];

static GLogWriterOutput
writer (GLogLevelFlags level, const GLogField * fields, gsize n_fields,
    gpointer user_data)
{
  (void) user_data;
  if (level & (G_LOG_LEVEL_WARNING | G_LOG_LEVEL_CRITICAL)) {
    gsize i;

    if (level & G_LOG_LEVEL_WARNING)
      warnings++;
    else
      criticals++;
    for (i = 0; i < n_fields; i++)
      if (strcmp (fields[i].key, "MESSAGE") == 0)
        g_strlcpy (last_warning, fields[i].value, sizeof last_warning);
  }
  /* Never fatal: a test counts them and checks. */
  return g_log_writer_standard_streams (level & ~G_LOG_FLAG_FATAL, fields,
      n_fields, user_data);
}

void
gt_init (const gchar * element)
{
  GstElementFactory *f;

  g_log_set_writer_func (writer, NULL, NULL);
  gst_init (NULL, NULL);
  f = gst_element_factory_find (element);
  if (!f) {
    fprintf (stderr, "element %s not found: GST_PLUGIN_PATH=%s\n", element,
        g_getenv ("GST_PLUGIN_PATH"));
    exit (1);
  }
  gst_object_unref (f);
}

gint
gt_warnings (void)
{
  return warnings;
}

gint
gt_criticals (void)
{
  return criticals;
}

const gchar *
gt_last_warning (void)
{
  return last_warning;
}

/* The layout with pad extra bytes on every row of every plane. */
static void
padded_info (GstVideoInfo * info, GstVideoFormat format, gint width,
    gint height, gint pad)
{
  const GstVideoFormatInfo *finfo;
  gsize offset = 0;
  guint p;

  gst_video_info_set_format (info, format, width, height);
  info->fps_n = 25;
  info->fps_d = 1;
  if (pad == 0)
    return;
  finfo = info->finfo;
  for (p = 0; p < GST_VIDEO_INFO_N_PLANES (info); p++) {
    gint comps[GST_VIDEO_MAX_COMPONENTS];
    gint rows;

    gst_video_format_info_component (finfo, p, comps);
    rows = GST_VIDEO_FORMAT_INFO_SCALE_HEIGHT (finfo, comps[0], height);
    info->stride[p] += pad;
    info->offset[p] = offset;
    offset += (gsize) info->stride[p] * rows;
  }
  info->size = offset;
}

GstBuffer *
gt_frame_new (GstVideoFormat format, gint width, gint height, gint pad,
    GstVideoInfo * out)
{
  GstVideoInfo info;
  GstBuffer *buf;
  GstMapInfo map;
  gsize i;

  padded_info (&info, format, width, height, pad);
  buf = gst_buffer_new_allocate (NULL, info.size, NULL);
  gst_buffer_map (buf, &map, GST_MAP_WRITE);
  for (i = 0; i < map.size; i++)
    map.data[i] = i % 3 == 0 ? 255 : 0;
  gst_buffer_unmap (buf, &map);
  if (pad > 0)
    gst_buffer_add_video_meta_full (buf, GST_VIDEO_FRAME_FLAG_NONE, format,
        width, height, GST_VIDEO_INFO_N_PLANES (&info), info.offset,
        info.stride);
  if (out)
    *out = info;
  return buf;
}

void
gt_map (GstBuffer * buffer, GstVideoFormat format, gint width, gint height,
    GstVideoFrame * frame, GstMapFlags flags)
{
  GstVideoInfo info;

  /* gst_video_frame_map follows the buffer's GstVideoMeta if it has one. */
  padded_info (&info, format, width, height, 0);
  if (!gst_video_frame_map (frame, &info, buffer, flags)) {
    fprintf (stderr, "gt_map: cannot map the buffer\n");
    abort ();
  }
}

static guint8 *
comp_ptr (const GstVideoFrame * f, guint c, gint x, gint y)
{
  const GstVideoFormatInfo *finfo = f->info.finfo;
  gint ws = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, c);
  gint hs = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, c);

  return (guint8 *) GST_VIDEO_FRAME_COMP_DATA (f, c) +
      (gsize) (y >> hs) * GST_VIDEO_FRAME_COMP_STRIDE (f, c) +
      (gsize) (x >> ws) * GST_VIDEO_FRAME_COMP_PSTRIDE (f, c);
}

void
gt_put (GstVideoFrame * f, gint x, gint y, guint8 r, guint8 g, guint8 b)
{
  const GstVideoFormatInfo *finfo = f->info.finfo;

  if (GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    *comp_ptr (f, GST_VIDEO_COMP_R, x, y) = r;
    *comp_ptr (f, GST_VIDEO_COMP_G, x, y) = g;
    *comp_ptr (f, GST_VIDEO_COMP_B, x, y) = b;
    if (GST_VIDEO_FORMAT_INFO_HAS_ALPHA (finfo))
      *comp_ptr (f, GST_VIDEO_COMP_A, x, y) = 255;
    return;
  }
  *comp_ptr (f, 0, x, y) = (guint8) ((77 * r + 150 * g + 29 * b + 128) >> 8);
  if (GST_VIDEO_FORMAT_INFO_IS_YUV (finfo)) {
    *comp_ptr (f, GST_VIDEO_COMP_U, x, y) = 128;
    *comp_ptr (f, GST_VIDEO_COMP_V, x, y) = 128;
  }
}

void
gt_fill (GstVideoFrame * f, gint x, gint y, gint w, gint h, guint8 r,
    guint8 g, guint8 b)
{
  gint i, j;

  for (j = y; j < y + h; j++)
    for (i = x; i < x + w; i++)
      gt_put (f, i, j, r, g, b);
}

guint8
gt_get (const GstVideoFrame * f, guint comp, gint x, gint y)
{
  return *comp_ptr (f, comp, x, y);
}

gchar *
gt_caps (GstVideoFormat format, gint width, gint height)
{
  return g_strdup_printf ("video/x-raw,format=%s,width=%d,height=%d,"
      "framerate=25/1", gst_video_format_to_string (format), width, height);
}

GstBus *
gt_bus (GstElement * element)
{
  GstBus *bus = gst_bus_new ();

  gst_element_set_bus (element, bus);
  return bus;
}

GstMessage *
gt_pop_element (GstBus * bus, const gchar * name)
{
  GstMessage *msg;

  while ((msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT))) {
    if (gst_message_has_name (msg, name))
      return msg;
    gst_message_unref (msg);
  }
  return NULL;
}

gint
gt_count_messages (GstBus * bus, GstMessageType types, gchar ** first_text)
{
  GstMessage *msg;
  gint n = 0;

  while ((msg = gst_bus_pop_filtered (bus, types))) {
    if (first_text && !*first_text) {
      GError *err = NULL;
      gchar *dbg = NULL;

      if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR)
        gst_message_parse_error (msg, &err, &dbg);
      else if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_WARNING)
        gst_message_parse_warning (msg, &err, &dbg);
      else if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_INFO)
        gst_message_parse_info (msg, &err, &dbg);
      if (err) {
        *first_text = g_strdup (err->message);
        g_error_free (err);
      }
      g_free (dbg);
    }
    gst_message_unref (msg);
    n++;
  }
  return n;
}

GstVideoRegionOfInterestMeta *
gt_roi (GstBuffer * buffer, const gchar * roi_type, guint index)
{
  gpointer state = NULL;
  GstMeta *meta;

  while ((meta = gst_buffer_iterate_meta_filtered (buffer, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *roi = (GstVideoRegionOfInterestMeta *) meta;

    if (strcmp (g_quark_to_string (roi->roi_type), roi_type) == 0 &&
        index-- == 0)
      return roi;
  }
  return NULL;
}

guint
gt_roi_count (GstBuffer * buffer, const gchar * roi_type)
{
  guint n = 0;

  while (gt_roi (buffer, roi_type, n))
    n++;
  return n;
}

gchar *
gt_path (const gchar * name)
{
  const gchar *dir = g_getenv ("LT_GST_TEST_DIR");

  return g_build_filename (dir ? dir : ".", name, NULL);
}

gchar **
gt_read_lines (const gchar * path)
{
  gchar *text = NULL;
  gchar **lines;
  gsize len;

  if (!g_file_get_contents (path, &text, &len, NULL))
    return g_new0 (gchar *, 1);
  /* A final '\n' ends the last line rather than starting an empty one. */
  if (len > 0 && text[len - 1] == '\n')
    text[len - 1] = '\0';
  lines = len > 0 ? g_strsplit (text, "\n", -1) : g_new0 (gchar *, 1);
  g_free (text);
  return lines;
}

static GstFlowReturn
drop_buffer (GstPad * pad, GstObject * parent, GstBuffer * buffer)
{
  (void) pad;
  (void) parent;
  gst_buffer_unref (buffer);
  return GST_FLOW_OK;
}

GstFlowReturn
gt_negotiate (GstElement * element, const gchar * caps_str, gchar ** error)
{
  GstBus *bus = gt_bus (element);
  GstPad *src = gst_pad_new ("src", GST_PAD_SRC);
  GstPad *sink = gst_element_get_static_pad (element, "sink");
  GstPad *out = gst_element_get_static_pad (element, "src");
  GstPad *drain = gst_pad_new ("drain", GST_PAD_SINK);
  GstCaps *caps = gst_caps_from_string (caps_str);
  GstVideoInfo info;
  GstSegment segment;
  GstFlowReturn ret;

  gst_video_info_from_caps (&info, caps);
  gst_pad_set_chain_function (drain, drop_buffer);
  gst_pad_link (src, sink);
  gst_pad_link (out, drain);
  gst_pad_set_active (src, TRUE);
  gst_pad_set_active (drain, TRUE);
  gst_element_set_state (element, GST_STATE_PLAYING);
  gst_pad_push_event (src, gst_event_new_stream_start ("gt"));
  gst_pad_push_event (src, gst_event_new_caps (caps));
  gst_caps_unref (caps);
  gst_segment_init (&segment, GST_FORMAT_TIME);
  gst_pad_push_event (src, gst_event_new_segment (&segment));
  ret = gst_pad_push (src, gt_frame_new (GST_VIDEO_INFO_FORMAT (&info),
          info.width, info.height, 0, NULL));
  gt_count_messages (bus, GST_MESSAGE_ERROR, error);
  gst_element_set_state (element, GST_STATE_NULL);
  gst_pad_set_active (src, FALSE);
  gst_pad_set_active (drain, FALSE);
  gst_pad_unlink (src, sink);
  gst_pad_unlink (out, drain);
  gst_object_unref (drain);
  gst_object_unref (out);
  gst_object_unref (sink);
  gst_object_unref (src);
  gst_object_unref (bus);
  return ret;
}

GstHarness *
gt_harness_new (const gchar * factory, GstVideoFormat format, gint width,
    gint height, const gchar * first_prop, ...)
{
  GstElement *e = gst_element_factory_make (factory, NULL);
  GstHarness *harness;
  gchar *caps;
  va_list ap;

  if (!e) {
    fprintf (stderr, "no element \"%s\": is the plugin on the path?\n",
        factory);
    abort ();
  }
  va_start (ap, first_prop);
  if (first_prop)
    g_object_set_valist (G_OBJECT (e), first_prop, ap);
  va_end (ap);
  harness = gst_harness_new_with_element (e, "sink", "src");
  gst_object_unref (e);
  caps = gt_caps (format, width, height);
  gst_harness_set_src_caps_str (harness, caps);
  g_free (caps);
  return harness;
}

GstBuffer *
gt_squares (GstVideoFormat format, gint width, gint height, gint n,
    const gint * px, const gint * py, gint ps)
{
  GstBuffer *buf = gt_frame_new (format, width, height, 0, NULL);
  GstVideoFrame f;
  gint x, y, i;

  gt_map (buf, format, width, height, &f, GST_MAP_WRITE);
  for (y = 0; y < height; y++)
    for (x = 0; x < width; x++) {
      guint8 v = gt_texture (1, x, y);

      for (i = 0; i < n; i++)
        if (x >= px[i] && x < px[i] + ps && y >= py[i] && y < py[i] + ps)
          v = gt_texture (2 + (guint32) i, x - px[i], y - py[i]);
      gt_put (&f, x, y, v, v, v);
    }
  gst_video_frame_unmap (&f);
  return buf;
}

GstBuffer *
gt_run (GstHarness * h, GstBuffer * buf)
{
  GstFlowReturn ret = gst_harness_push (h, buf);

  if (ret != GST_FLOW_OK) {
    fprintf (stderr, "gt_run: push returned %s\n", gst_flow_get_name (ret));
    abort ();
  }
  return gst_harness_pull (h);
}

guint8
gt_texture (guint32 seed, gint x, gint y)
{
  guint32 h = seed * 0x9E3779B1u ^ (guint32) x * 0x85EBCA77u ^
      (guint32) y * 0xC2B2AE3Du;

  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return (guint8) h;
}

/* ---- whole pipelines (gt_launch) ---- */

/* What the bus's sync handler and the stopping thread share. */
typedef struct {
  GMutex lock;
  GCond cond;
  GPtrArray *errors;            /* GtError * */
  gboolean eos, stop_done;
  GstStateChangeReturn stop_ret;
  GstElement *pipeline;
  gint refs;                    /* the test's and the stopping thread's */
} Launch;

static void
free_error (gpointer data)
{
  GtError *e = data;

  g_free (e->src);
  g_free (e->text);
  g_free (e->debug);
  g_free (e);
}

static void
launch_unref (Launch * l)
{
  gboolean last;

  g_mutex_lock (&l->lock);
  last = --l->refs == 0;
  g_mutex_unlock (&l->lock);
  if (!last)
    return;
  gst_object_unref (l->pipeline);
  g_ptr_array_unref (l->errors);
  g_mutex_clear (&l->lock);
  g_cond_clear (&l->cond);
  g_free (l);
}

/* Every message passes here as it is posted, also those posted while the
 * pipeline goes to NULL, which the bus itself would flush. */
static GstBusSyncReply
launch_sync (GstBus * bus, GstMessage * msg, gpointer data)
{
  Launch *l = data;

  (void) bus;
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR ||
      GST_MESSAGE_TYPE (msg) == GST_MESSAGE_EOS) {
    g_mutex_lock (&l->lock);
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
      GtError *e = g_new0 (GtError, 1);
      GError *err = NULL;
      gchar *dbg = NULL;

      gst_message_parse_error (msg, &err, &dbg);
      e->src = g_strdup (GST_MESSAGE_SRC_NAME (msg));
      e->domain = err->domain;
      e->code = err->code;
      e->text = g_strdup (err->message);
      e->debug = dbg ? dbg : g_strdup ("");
      g_error_free (err);
      g_ptr_array_add (l->errors, e);
    } else
      l->eos = TRUE;
    g_cond_broadcast (&l->cond);
    g_mutex_unlock (&l->lock);
  }
  return GST_BUS_DROP;
}

static gpointer
launch_stop (gpointer data)
{
  Launch *l = data;
  GstStateChangeReturn ret = gst_element_set_state (l->pipeline,
      GST_STATE_NULL);

  g_mutex_lock (&l->lock);
  l->stop_ret = ret;
  l->stop_done = TRUE;
  g_cond_broadcast (&l->cond);
  g_mutex_unlock (&l->lock);
  launch_unref (l);
  return NULL;
}

static gboolean
all_null (GstElement * pipeline)
{
  GstIterator *it = gst_bin_iterate_recurse (GST_BIN (pipeline));
  GValue v = G_VALUE_INIT;
  gboolean ok = GST_STATE (pipeline) == GST_STATE_NULL;

  while (gst_iterator_next (it, &v) == GST_ITERATOR_OK) {
    GstElement *e = g_value_get_object (&v);

    if (GST_STATE (e) != GST_STATE_NULL) {
      fprintf (stderr, "%s is still in %s\n", GST_ELEMENT_NAME (e),
          gst_element_state_get_name (GST_STATE (e)));
      ok = FALSE;
    }
    g_value_reset (&v);
  }
  g_value_unset (&v);
  gst_iterator_free (it);
  return ok;
}

GstElement *
gt_parse (const gchar * description)
{
  GError *err = NULL;
  GstElement *pipeline = gst_parse_launch (description, &err);

  if (!pipeline || err) {
    fprintf (stderr, "gst_parse_launch (%s): %s\n", description,
        err ? err->message : "NULL");
    abort ();
  }
  return pipeline;
}

void
gt_launch (const gchar * description, guint run_ms, guint stop_ms,
    GtLaunch * out)
{
  gt_launch_pipeline (gt_parse (description), run_ms, stop_ms, out);
}

void
gt_launch_pipeline (GstElement * pipeline, guint run_ms, guint stop_ms,
    GtLaunch * out)
{
  Launch *l = g_new0 (Launch, 1);
  gchar *name = gst_object_get_name (GST_OBJECT (pipeline));
  GstBus *bus;
  gint64 deadline;

  memset (out, 0, sizeof *out);
  g_mutex_init (&l->lock);
  g_cond_init (&l->cond);
  l->errors = g_ptr_array_new_with_free_func (free_error);
  l->refs = 1;
  l->pipeline = pipeline;
  bus = gst_element_get_bus (l->pipeline);
  gst_bus_set_sync_handler (bus, launch_sync, l, NULL);
  gst_object_unref (bus);

  gst_element_set_state (l->pipeline, GST_STATE_PLAYING);
  deadline = g_get_monotonic_time () + (gint64) run_ms * 1000;
  g_mutex_lock (&l->lock);
  while (l->errors->len == 0 && !l->eos)
    if (!g_cond_wait_until (&l->cond, &l->lock, deadline))
      break;
  out->timed_out = l->errors->len == 0 && !l->eos;
  out->eos = l->eos;
  l->refs++;
  g_mutex_unlock (&l->lock);

  g_thread_unref (g_thread_new ("gt-stop", launch_stop, l));
  deadline = g_get_monotonic_time () + (gint64) stop_ms * 1000;
  g_mutex_lock (&l->lock);
  while (!l->stop_done)
    if (!g_cond_wait_until (&l->cond, &l->lock, deadline))
      break;
  out->stopped = l->stop_done && l->stop_ret == GST_STATE_CHANGE_SUCCESS;
  g_mutex_unlock (&l->lock);
  if (!out->stopped) {
    fprintf (stderr, "%s did not reach NULL in %u ms\n", name, stop_ms);
    g_free (name);
    /* Still in the stopping thread's hands: leaked. */
    out->errors = g_ptr_array_ref (l->errors);
    return;
  }
  out->stopped = all_null (l->pipeline);
  out->errors = g_ptr_array_ref (l->errors);
  bus = gst_element_get_bus (l->pipeline);
  gst_bus_set_sync_handler (bus, NULL, NULL, NULL);
  gst_object_unref (bus);
  launch_unref (l);
  g_free (name);
}

void
gt_launch_clear (GtLaunch * run)
{
  g_clear_pointer (&run->errors, g_ptr_array_unref);
}

guint
gt_launch_errors_from (const GtLaunch * run, const gchar * name)
{
  guint i, n = 0;

  for (i = 0; i < run->errors->len; i++)
    if (g_strcmp0 (gt_launch_error (run, i)->src, name) == 0)
      n++;
  return n;
}

const GtError *
gt_launch_error (const GtLaunch * run, guint index)
{
  return index < run->errors->len ? g_ptr_array_index (run->errors, index) :
      NULL;
}
