/* libtrack plugin: ROI metadata helpers and format mapping (see gstltmeta.h). */
#include "gstltmeta.h"

gboolean
gst_lt_format_from_video (GstVideoFormat format, lt_format * out)
{
  lt_format f;

  switch (format) {
    case GST_VIDEO_FORMAT_GRAY8: f = LT_FORMAT_GRAY8; break;
    case GST_VIDEO_FORMAT_RGB: f = LT_FORMAT_RGB; break;
    case GST_VIDEO_FORMAT_BGR: f = LT_FORMAT_BGR; break;
    case GST_VIDEO_FORMAT_RGBx: f = LT_FORMAT_RGBX; break;
    case GST_VIDEO_FORMAT_BGRx: f = LT_FORMAT_BGRX; break;
    case GST_VIDEO_FORMAT_xRGB: f = LT_FORMAT_XRGB; break;
    case GST_VIDEO_FORMAT_xBGR: f = LT_FORMAT_XBGR; break;
    case GST_VIDEO_FORMAT_RGBA: f = LT_FORMAT_RGBA; break;
    case GST_VIDEO_FORMAT_BGRA: f = LT_FORMAT_BGRA; break;
    case GST_VIDEO_FORMAT_ARGB: f = LT_FORMAT_ARGB; break;
    case GST_VIDEO_FORMAT_ABGR: f = LT_FORMAT_ABGR; break;
    default: return FALSE;
  }
  *out = f;
  return TRUE;
}

void
gst_lt_image_from_frame (lt_image * img, const GstVideoFrame * frame,
    lt_format format)
{
  lt_image_init (img, GST_VIDEO_FRAME_PLANE_DATA (frame, 0),
      GST_VIDEO_FRAME_PLANE_STRIDE (frame, 0), GST_VIDEO_FRAME_WIDTH (frame),
      GST_VIDEO_FRAME_HEIGHT (frame), format);
}

GstVideoRegionOfInterestMeta *
gst_lt_add_vehicle_meta_full (GstBuffer * buffer, const gchar * roi_type,
    gint x, gint y, gint w, gint h, gdouble cx, gdouble cy, gint area,
    gint index, gdouble confidence)
{
  GstVideoRegionOfInterestMeta *meta;
  GstStructure *s;

  meta = gst_buffer_add_video_region_of_interest_meta (buffer, roi_type, x,
      y, w, h);
  meta->id = index;
  meta->parent_id = -1;
  s = gst_structure_new (GST_LT_VEHICLE_PARAMS,
      "cx", G_TYPE_DOUBLE, cx, "cy", G_TYPE_DOUBLE, cy,
      "area", G_TYPE_INT, area, NULL);
  if (confidence >= 0.0)
    gst_structure_set (s, "confidence", G_TYPE_DOUBLE, confidence, NULL);
  gst_video_region_of_interest_meta_add_param (meta, s);
  return meta;
}

GstVideoRegionOfInterestMeta *
gst_lt_add_vehicle_meta (GstBuffer * buffer, const lt_blob * blob, gint index)
{
  return gst_lt_add_vehicle_meta_full (buffer, GST_LT_ROI_VEHICLE, blob->x,
      blob->y, blob->width, blob->height, blob->cx, blob->cy, blob->area,
      index, -1.0);
}

/* The names the per-frame metas use, as quarks made once: a name given
 * as a string is looked up in GLib's quark table, under its global lock,
 * on every call, several times a track and frame. */
typedef struct
{
  GQuark track, track_params, id, x, y, score, confidence;
  GQuark in_view, total, flow, lines;
  GQuark vehicle, vehicle_low;
} MetaQuarks;

static const MetaQuarks *
meta_quarks (void)
{
  static MetaQuarks q;
  static gsize done = 0;

  if (g_once_init_enter (&done)) {
    q.track = g_quark_from_static_string (GST_LT_ROI_TRACK);
    q.track_params = g_quark_from_static_string (GST_LT_TRACK_PARAMS);
    q.id = g_quark_from_static_string ("id");
    q.x = g_quark_from_static_string ("x");
    q.y = g_quark_from_static_string ("y");
    q.score = g_quark_from_static_string ("score");
    q.confidence = g_quark_from_static_string ("confidence");
    q.in_view = g_quark_from_static_string ("in-view");
    q.total = g_quark_from_static_string ("total");
    q.flow = g_quark_from_static_string ("flow");
    q.lines = g_quark_from_static_string ("lines");
    q.vehicle = g_quark_from_static_string (GST_LT_ROI_VEHICLE);
    q.vehicle_low = g_quark_from_static_string (GST_LT_ROI_VEHICLE_LOW);
    g_once_init_leave (&done, 1);
  }
  return &q;
}

GstVideoRegionOfInterestMeta *
gst_lt_add_track_meta (GstBuffer * buffer, gint id, gint x, gint y,
    gint left, gint top, gint width, gint height, gdouble score,
    gdouble confidence)
{
  const MetaQuarks *q = meta_quarks ();
  GstVideoRegionOfInterestMeta *meta;

  /* libtrack clips a track's box to the frame, so it never has negative
   * coordinates; MAX only guards the unsigned fields. */
  meta = gst_buffer_add_video_region_of_interest_meta_id (buffer, q->track,
      MAX (left, 0), MAX (top, 0), MAX (width, 1), MAX (height, 1));
  meta->id = id;
  meta->parent_id = -1;
  gst_video_region_of_interest_meta_add_param (meta,
      gst_structure_new_id (q->track_params,
          q->id, G_TYPE_INT, id, q->x, G_TYPE_INT, x, q->y, G_TYPE_INT, y,
          q->score, G_TYPE_DOUBLE, score,
          q->confidence, G_TYPE_DOUBLE, confidence, NULL));
  return meta;
}

gboolean
gst_lt_meta_is (const GstVideoRegionOfInterestMeta * meta,
    const gchar * roi_type)
{
  return meta->roi_type == g_quark_try_string (roi_type);
}

void
gst_lt_vehicle_meta_get (GstVideoRegionOfInterestMeta * meta, gdouble * cx,
    gdouble * cy, gint * area)
{
  GstStructure *s;

  *cx = meta->x + ((gdouble) meta->w - 1) / 2.0;
  *cy = meta->y + ((gdouble) meta->h - 1) / 2.0;
  *area = (gint) MIN (meta->w * (guint64) meta->h, G_MAXINT);
  s = gst_video_region_of_interest_meta_get_param (meta, GST_LT_VEHICLE_PARAMS);
  if (s) {
    gdouble x, y;
    gint a;

    /* A centre of gravity lies in its box; anything else (NaN included)
     * is not trusted. */
    if (gst_structure_get_double (s, "cx", &x) &&
        gst_structure_get_double (s, "cy", &y) &&
        x >= meta->x && x <= meta->x + (gdouble) meta->w - 1 &&
        y >= meta->y && y <= meta->y + (gdouble) meta->h - 1) {
      *cx = x;
      *cy = y;
    }
    if (gst_structure_get_int (s, "area", &a))
      *area = a;
  }
}

gboolean
gst_lt_track_meta_get (GstVideoRegionOfInterestMeta * meta, gint * id,
    gint * x, gint * y, gdouble * score)
{
  GstStructure *s;

  s = gst_video_region_of_interest_meta_get_param (meta, GST_LT_TRACK_PARAMS);
  if (!s)
    return FALSE;
  return gst_structure_get_int (s, "id", id) &&
      gst_structure_get_int (s, "x", x) &&
      gst_structure_get_int (s, "y", y) &&
      gst_structure_get_double (s, "score", score);
}

static void
set_range (GstStructure * s, const gchar * field, gint lo, gint hi)
{
  if (lo < hi)
    gst_structure_set (s, field, GST_TYPE_INT_RANGE, lo, hi, NULL);
  else
    gst_structure_set (s, field, G_TYPE_INT, lo, NULL);
}

GstCaps *
gst_lt_caps_limit_size (GstCaps * caps, GstCaps * filter, gint min_width,
    gint max_width, gint min_height, gint max_height)
{
  GstStructure *s = gst_structure_new_empty ("video/x-raw");
  GstCaps *size, *ret;

  set_range (s, "width", min_width, max_width);
  set_range (s, "height", min_height, max_height);
  size = gst_caps_new_full (s, NULL);
  ret = gst_caps_intersect_full (caps, size, GST_CAPS_INTERSECT_FIRST);
  gst_caps_unref (size);
  if (filter) {
    GstCaps *t = gst_caps_intersect_full (filter, ret,
        GST_CAPS_INTERSECT_FIRST);

    gst_caps_unref (ret);
    ret = t;
  }
  return ret;
}

/* The meta's info, registered on the first call (any thread). */
static const GstMetaInfo *
traffic_meta_info (void)
{
  static const GstMetaInfo *info;
  static gsize done = 0;

  if (g_once_init_enter (&done)) {
    /* No tags: the counts belong to the frame whatever is done to its
     * pixels, so the meta survives every transform (the structure is
     * copied). */
    static const gchar *tags[] = { NULL };

    info = gst_meta_get_info (GST_LT_TRAFFIC_META);
    if (!info)
      info = gst_meta_register_custom (GST_LT_TRAFFIC_META, tags, NULL, NULL,
          NULL);
    g_once_init_leave (&done, 1);
  }
  return info;
}

void
gst_lt_traffic_meta_register (void)
{
  traffic_meta_info ();
}

GstStructure *
gst_lt_add_traffic_meta (GstBuffer * buffer, gint in_view, gint64 total,
    gdouble flow, GValue * lines)
{
  const MetaQuarks *q = meta_quarks ();
  GstCustomMeta *meta;
  GstStructure *s;

  /* What gst_buffer_add_custom_meta () does, without looking the info up
   * by its name every time. */
  meta = (GstCustomMeta *) gst_buffer_add_meta (buffer, traffic_meta_info (),
      NULL);
  s = gst_custom_meta_get_structure (meta);
  gst_structure_id_set (s, q->in_view, G_TYPE_INT, in_view,
      q->total, G_TYPE_INT64, total, q->flow, G_TYPE_DOUBLE, flow, NULL);
  if (lines)
    gst_structure_id_take_value (s, q->lines, lines);
  return s;
}

const GstStructure *
gst_lt_get_traffic_meta (GstBuffer * buffer)
{
  GstCustomMeta *meta;

  gst_lt_traffic_meta_register ();
  meta = gst_buffer_get_custom_meta (buffer, GST_LT_TRAFFIC_META);
  return meta ? gst_custom_meta_get_structure (meta) : NULL;
}

gboolean
gst_lt_vehicle_detections (GstBuffer * buffer, const lt_roi * roi,
    gint width, gint height, GArray * dets, GArray * low,
    GstElement * element)
{
  const MetaQuarks *q = meta_quarks ();
  gpointer state = NULL;
  GstMeta *meta;

  g_array_set_size (dets, 0);
  if (low)
    g_array_set_size (low, 0);
  while ((meta = gst_buffer_iterate_meta_filtered (buffer, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *v = (GstVideoRegionOfInterestMeta *) meta;
    GstStructure *s;
    GArray *to;
    lt_tracker_detection d;

    if (v->roi_type == q->vehicle)
      to = dets;
    else if (low && v->roi_type == q->vehicle_low)
      to = low;
    else
      continue;
    /* Outside the regions of interest: not a vehicle of ours. */
    if (roi) {
      gdouble cx, cy;
      gint area;

      gst_lt_vehicle_meta_get (v, &cx, &cy, &area);
      if (lt_roi_contains (roi, cx, cy) != 1)
        continue;
    }
    d.box.x = v->x;
    d.box.y = v->y;
    d.box.w = v->w;
    d.box.h = v->h;
    d.confidence = 1.0;
    s = gst_video_region_of_interest_meta_get_param (v,
        GST_LT_VEHICLE_PARAMS);
    if (s) {
      const GValue *c = gst_structure_id_get_value (s, q->confidence);

      /* As gst_structure_get_double (): a double or nothing. */
      if (c && G_VALUE_HOLDS_DOUBLE (c))
        d.confidence = g_value_get_double (c);
    }
    if (lt_tracker_detection_check (&d, width, height) < 0) {
      GST_DEBUG_OBJECT (element, "%s %ux%u at (%u, %u) ignored: %s",
          g_quark_to_string (v->roi_type), v->w, v->h, v->x, v->y,
          lt_last_error ());
      continue;
    }
    g_array_append_val (to, d);
  }
  return dets->len > 0 || (low && low->len > 0);
}
