/* libtrack plugin: the vehicleextract element (GObject glue around
 * libtrack's lt_extract; every step of the algorithm lives in libtrack). */

/**
 * SECTION:element-vehicleextract
 * @title: vehicleextract
 *
 * Finds vehicles in packed RGB video by their colour, as Kontitsis and
 * Valavanis do from a small drone: the HSI saturation of every pixel, a
 * threshold that keeps painted cars and drops the grey road, a closing
 * (dilation then erosion), 8-connected components and a filter on their
 * bounding box size.  The picture passes unchanged (in place, any size, any
 * stride) unless #GstVehicleExtract:show replaces it with one step of the
 * extraction.  The size filter's bounds left at 0 follow
 * #GstVehicleExtract:size-rule.  By default (vehicle) they are sizes of
 * cars and lorries as a drone sees them from common flying heights: with
 * #GstVehicleExtract:metres-per-pixel set, 1.2 m to 20 m on both axes; else
 * at least 1/64 of the frame's shorter side and at most W/3 x H/3, so that
 * 640x480 keeps boxes of 8..213 x 8..160 (a car spanning W/25 to W/15 is
 * 26..43 pixels long there).  size-rule=paper gives the paper's bounds, W/10
 * x H/10 to W/3 x H/3 (rounded to whole pixels inwards), which drop such
 * cars.  Frame sizes the bounds leave no room for are refused at
 * negotiation (not-negotiated), from the bounds in force then: 0 bounds
 * need at least 3 x 3; a min-width m alone, a width of at least 3 m; with
 * the paper's rule, a max-width M alone, at most 10 M (and the same for
 * heights); both bounds of an axis in pixels, or metres-per-pixel, any
 * size (a minimum then above its maximum is an error at negotiation).
 *
 * Each kept component is attached to the buffer as a
 * #GstVideoRegionOfInterestMeta of type "vehicle": its bounding box, its
 * index in the frame as id, and a "libtrack/vehicle" parameter structure with
 * the centre of gravity (cx, cy: doubles, frame pixels) and the area (int,
 * pixels).  A downstream templatetrack (mode auto or both) takes them as
 * targets.
 *
 * #GstVehicleExtract:roi keeps only the components whose centre of gravity
 * lies inside one of its polygons ("x,y x,y x,y;..." in frame pixels; a
 * malformed polygon is skipped with a warning naming it).
 *
 * Every frame is processed, late or not (#GstBaseTransform:qos is off by
 * default), so that a tracker downstream sees them all.
 *
 * With #GstVehicleExtract:post-messages, an element message named
 * "vehicleextract" is posted for every frame with these fields:
 *
 * * `frame` (guint64): the frame's number, counted from 1 since the element
 *   started;
 * * `pts`, `running-time` (guint64, nanoseconds, GST_CLOCK_TIME_NONE if
 *   unknown): the buffer's timestamp, and it as running time;
 * * `components` (gint): connected components before the size filter;
 * * `vehicles` (GstValueArray of GstStructure "vehicle"): for each
 *   detection, in raster order of its first pixel, x, y, width, height,
 *   area (gint) and cx, cy (gdouble).
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 -m videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 show=mask post-messages=true ! videoconvert ! autovideosink
 * ]|
 */

#include <string.h>

#include "gstltmeta.h"
#include "gstltroi.h"
#include "gstvehicleextract.h"

GST_DEBUG_CATEGORY_STATIC (gst_vehicle_extract_debug);
#define GST_CAT_DEFAULT gst_vehicle_extract_debug

/* The defaults are libtrack's (lt_extract_config_init); the element test
 * checks that they agree. */
#define DEFAULT_SATURATION_THRESHOLD LT_DEFAULT_SATURATION_THRESHOLD
#define DEFAULT_MORPH_SIZE 3
#define DEFAULT_MORPH_COUNT 2
#define DEFAULT_MIN_WIDTH 0
#define DEFAULT_MIN_HEIGHT 0
#define DEFAULT_MAX_WIDTH 0
#define DEFAULT_MAX_HEIGHT 0
#define DEFAULT_MAX_DETECTIONS 256
#define DEFAULT_SIZE_RULE GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE
#define DEFAULT_METRES_PER_PIXEL 0.0
#define MAX_METRES_PER_PIXEL 1000.0
#define DEFAULT_SHOW GST_VEHICLE_EXTRACT_SHOW_NONE
#define DEFAULT_POST_MESSAGES FALSE

#define MAX_MORPH_SIZE 255
#define MAX_MORPH_COUNT 255
#define MAX_BOUND 65536
#define MAX_DETECTIONS 65536

enum
{
  PROP_0,
  PROP_SATURATION_THRESHOLD,
  PROP_MORPH_SIZE,
  PROP_MORPH_COUNT,
  PROP_MIN_WIDTH,
  PROP_MIN_HEIGHT,
  PROP_MAX_WIDTH,
  PROP_MAX_HEIGHT,
  PROP_MAX_DETECTIONS,
  PROP_SIZE_RULE,
  PROP_METRES_PER_PIXEL,
  PROP_SHOW,
  PROP_POST_MESSAGES,
  PROP_ROI
};

struct _GstVehicleExtract
{
  GstVideoFilter parent;

  /* Properties, under the object lock: the streaming thread copies them
   * at the start of each frame. */
  gdouble saturation_threshold;
  gint morph_size;
  gint morph_count;
  gint min_width, min_height, max_width, max_height;
  gint max_detections;
  GstVehicleExtractSizeRule size_rule;
  gdouble metres_per_pixel;
  GstVehicleExtractShow show;
  gboolean post_messages;
  /* An extraction setting changed since the extractor was made. */
  gboolean config_changed;
  gchar *roi_text;
  gboolean roi_changed;         /* parsed by the streaming thread */

  /* Streaming state, touched only by the streaming thread (and by
   * set_info / stop, which GstBaseTransform serialises with it). */
  lt_extractor *extractor;
  lt_format format;
  lt_blob *blobs;
  gint blobs_len;
  guint8 *stage;                /* width x height grey, for show */
  gint stage_stride;
  guint64 frame_count;
  lt_roi *roi;                  /* the blobs kept: centroids inside */
};

#define VIDEO_CAPS GST_LT_VIDEO_CAPS ("{ " GST_LT_RGB_FORMATS " }")

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));

#define gst_vehicle_extract_parent_class parent_class
G_DEFINE_TYPE (GstVehicleExtract, gst_vehicle_extract, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (vehicleextract, "vehicleextract",
    GST_RANK_NONE, GST_TYPE_VEHICLE_EXTRACT,
    GST_DEBUG_CATEGORY_INIT (gst_vehicle_extract_debug, "vehicleextract", 0,
        "vehicle extraction by colour saturation"));

GType
gst_vehicle_extract_show_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_VEHICLE_EXTRACT_SHOW_NONE, "The picture, unchanged", "none"},
    {GST_VEHICLE_EXTRACT_SHOW_SATURATION,
        "The HSI saturation, 255 * S, as grey", "saturation"},
    {GST_VEHICLE_EXTRACT_SHOW_MASK,
        "White where the saturation passes the threshold", "mask"},
    {GST_VEHICLE_EXTRACT_SHOW_CLOSED,
        "The mask after dilation and erosion", "closed"},
    {GST_VEHICLE_EXTRACT_SHOW_COMPONENTS,
        "White on the components kept by the size filter", "components"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstVehicleExtractShow", values);

    g_once_init_leave (&type, t);
  }
  return type;
}

GType
gst_vehicle_extract_size_rule_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE, "Vehicle sizes at common flying "
          "heights: 1.2 m to 20 m with metres-per-pixel, else from 1/64 of "
          "the shorter side to W/3 x H/3", "vehicle"},
    {GST_VEHICLE_EXTRACT_SIZE_RULE_PAPER,
        "The paper's W/10 x H/10 to W/3 x H/3", "paper"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstVehicleExtractSizeRule", values);

    g_once_init_leave (&type, t);
  }
  return type;
}

static void
gst_vehicle_extract_init (GstVehicleExtract * self)
{
  self->saturation_threshold = DEFAULT_SATURATION_THRESHOLD;
  self->morph_size = DEFAULT_MORPH_SIZE;
  self->morph_count = DEFAULT_MORPH_COUNT;
  self->min_width = DEFAULT_MIN_WIDTH;
  self->min_height = DEFAULT_MIN_HEIGHT;
  self->max_width = DEFAULT_MAX_WIDTH;
  self->max_height = DEFAULT_MAX_HEIGHT;
  self->max_detections = DEFAULT_MAX_DETECTIONS;
  self->size_rule = DEFAULT_SIZE_RULE;
  self->metres_per_pixel = DEFAULT_METRES_PER_PIXEL;
  self->show = DEFAULT_SHOW;
  self->post_messages = DEFAULT_POST_MESSAGES;
  gst_base_transform_set_in_place (GST_BASE_TRANSFORM (self), TRUE);
  /* A late frame is still measured: a tracker downstream needs them all. */
  gst_base_transform_set_qos_enabled (GST_BASE_TRANSFORM (self), FALSE);
}

static void
gst_vehicle_extract_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (object);
  gint *bound = NULL;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_SATURATION_THRESHOLD:
      self->saturation_threshold = g_value_get_double (value);
      self->config_changed = TRUE;
      break;
    case PROP_MORPH_SIZE:{
      gint size = g_value_get_int (value);

      /* A square element needs a centre: the range cannot say "odd". */
      if (size % 2 == 0) {
        GST_OBJECT_UNLOCK (self);
        g_warning ("vehicleextract: morph-size must be odd, %d ignored "
            "(it stays %d)", size, self->morph_size);
        return;
      }
      self->morph_size = size;
      self->config_changed = TRUE;
      break;
    }
    case PROP_MORPH_COUNT:
      self->morph_count = g_value_get_int (value);
      self->config_changed = TRUE;
      break;
    case PROP_MIN_WIDTH:
      bound = &self->min_width;
      break;
    case PROP_MIN_HEIGHT:
      bound = &self->min_height;
      break;
    case PROP_MAX_WIDTH:
      bound = &self->max_width;
      break;
    case PROP_MAX_HEIGHT:
      bound = &self->max_height;
      break;
    case PROP_MAX_DETECTIONS:
      self->max_detections = g_value_get_int (value);
      self->config_changed = TRUE;
      break;
    case PROP_SIZE_RULE:
      self->size_rule = g_value_get_enum (value);
      self->config_changed = TRUE;
      break;
    case PROP_METRES_PER_PIXEL:
      self->metres_per_pixel = g_value_get_double (value);
      self->config_changed = TRUE;
      break;
    case PROP_SHOW:
      self->show = g_value_get_enum (value);
      break;
    case PROP_POST_MESSAGES:
      self->post_messages = g_value_get_boolean (value);
      break;
    case PROP_ROI:
      g_free (self->roi_text);
      self->roi_text = g_value_dup_string (value);
      self->roi_changed = TRUE;
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  if (bound) {
    *bound = g_value_get_int (value);
    self->config_changed = TRUE;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_vehicle_extract_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_SATURATION_THRESHOLD:
      g_value_set_double (value, self->saturation_threshold);
      break;
    case PROP_MORPH_SIZE:
      g_value_set_int (value, self->morph_size);
      break;
    case PROP_MORPH_COUNT:
      g_value_set_int (value, self->morph_count);
      break;
    case PROP_MIN_WIDTH:
      g_value_set_int (value, self->min_width);
      break;
    case PROP_MIN_HEIGHT:
      g_value_set_int (value, self->min_height);
      break;
    case PROP_MAX_WIDTH:
      g_value_set_int (value, self->max_width);
      break;
    case PROP_MAX_HEIGHT:
      g_value_set_int (value, self->max_height);
      break;
    case PROP_MAX_DETECTIONS:
      g_value_set_int (value, self->max_detections);
      break;
    case PROP_SIZE_RULE:
      g_value_set_enum (value, self->size_rule);
      break;
    case PROP_METRES_PER_PIXEL:
      g_value_set_double (value, self->metres_per_pixel);
      break;
    case PROP_SHOW:
      g_value_set_enum (value, self->show);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, self->post_messages);
      break;
    case PROP_ROI:
      g_value_set_string (value, self->roi_text);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
free_streaming_state (GstVehicleExtract * self)
{
  lt_extractor_free (self->extractor);
  self->extractor = NULL;
  g_clear_pointer (&self->blobs, g_free);
  self->blobs_len = 0;
  g_clear_pointer (&self->stage, g_free);
  lt_roi_free (self->roi);
  self->roi = NULL;
}

static void
gst_vehicle_extract_finalize (GObject * object)
{
  free_streaming_state (GST_VEHICLE_EXTRACT (object));
  g_free (GST_VEHICLE_EXTRACT (object)->roi_text);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

/* The extractor's settings from the properties; call with the object lock
 * held.  Clears config_changed. */
static void
read_config (GstVehicleExtract * self, gint width, gint height,
    lt_extract_config * cfg)
{
  lt_extract_config_init (cfg, width, height);
  cfg->saturation_threshold = self->saturation_threshold;
  cfg->morph_size = self->morph_size;
  cfg->morph_count = self->morph_count;
  cfg->min_width = self->min_width;
  cfg->min_height = self->min_height;
  cfg->max_width = self->max_width;
  cfg->max_height = self->max_height;
  cfg->max_detections = self->max_detections;
  /* The frame size is valid here (caps) and the metres in range: this
   * cannot fail. */
  if (self->size_rule == GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE)
    (void) lt_extract_vehicle_bounds (cfg, self->metres_per_pixel);
  self->config_changed = FALSE;
}

/* Replaces the extractor with one made from cfg, and the detection array
 * with one that holds cfg->max_detections.  Allocates, so it runs only
 * when the caps or a setting change.  On failure the old one stays and a
 * negative lt_error is returned. */
static gint
make_extractor (GstVehicleExtract * self, const lt_extract_config * cfg)
{
  lt_extractor *ex;
  gint ret;

  ret = lt_extractor_new (cfg, &ex);
  if (ret < 0)
    return ret;
  lt_extractor_free (self->extractor);
  self->extractor = ex;
  if (self->blobs_len != cfg->max_detections) {
    g_free (self->blobs);
    self->blobs = g_new (lt_blob, cfg->max_detections);
    self->blobs_len = cfg->max_detections;
  }
  GST_DEBUG_OBJECT (self, "extractor for %dx%d, threshold %g, %d x %dx%d "
      "closing, %d detections", cfg->width, cfg->height,
      cfg->saturation_threshold, cfg->morph_count, cfg->morph_size,
      cfg->morph_size, cfg->max_detections);
  return 0;
}

static gboolean
gst_vehicle_extract_set_info (GstVideoFilter * filter, GstCaps * incaps,
    GstVideoInfo * in_info, GstCaps * outcaps, GstVideoInfo * out_info)
{
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (filter);
  gint width = GST_VIDEO_INFO_WIDTH (in_info);
  gint height = GST_VIDEO_INFO_HEIGHT (in_info);
  lt_extract_config cfg;
  GstVehicleExtractSizeRule size_rule;
  gdouble mpp;

  (void) incaps;
  (void) outcaps;
  (void) out_info;

  if (!gst_lt_format_from_video (GST_VIDEO_INFO_FORMAT (in_info),
          &self->format)) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION, (NULL),
        ("unsupported format %s", gst_video_format_to_string
            (GST_VIDEO_INFO_FORMAT (in_info))));
    return FALSE;
  }

  /* Settings and sizes are resolved for this frame size: a new size needs
   * a new extractor (it holds the per-pixel buffers). */
  GST_OBJECT_LOCK (self);
  read_config (self, width, height, &cfg);
  size_rule = self->size_rule;
  mpp = self->metres_per_pixel;
  GST_OBJECT_UNLOCK (self);
  if (make_extractor (self, &cfg) < 0) {
    GST_ELEMENT_ERROR (self, LIBRARY, SETTINGS,
        ("Could not set up vehicle extraction for %dx%d video: %s. Check the "
            "saturation-threshold, morph-*, min-*, max-* properties.",
            width, height, lt_last_error ()), (NULL));
    return FALSE;
  }
  g_free (self->stage);
  self->stage_stride = width;
  self->stage = g_malloc ((gsize) width * height);
  /* What the size filter keeps, for the log of a run (gst-launch-1.0
   * prints it). */
  if (lt_extractor_get_config (self->extractor, &cfg) == 0)
    GST_ELEMENT_INFO (self, LIBRARY, SETTINGS, (NULL),
        ("vehicle extraction for %dx%d video: boxes of %d..%d x %d..%d "
            "pixels are kept (size-rule %s%s)", width, height, cfg.min_width,
            cfg.max_width, cfg.min_height, cfg.max_height,
            size_rule == GST_VEHICLE_EXTRACT_SIZE_RULE_PAPER ? "paper" :
            "vehicle", size_rule == GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE &&
            mpp > 0.0 ? ", from metres-per-pixel" : ""));
  return TRUE;
}

/* Only the frame sizes the size bounds leave room for (libtrack's rule,
 * lt_extract_frame_limits), so that others are refused at negotiation.
 * Bounds that no size suits (min > max) limit nothing here: set_info then
 * says what is wrong with them. */
static GstCaps *
gst_vehicle_extract_transform_caps (GstBaseTransform * trans,
    GstPadDirection direction, GstCaps * caps, GstCaps * filter)
{
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (trans);
  gint w0 = 1, w1 = 65536, h0 = 1, h1 = 65536;
  lt_extract_config cfg;

  (void) direction;
  GST_OBJECT_LOCK (self);
  lt_extract_config_init (&cfg, 0, 0);
  cfg.min_width = self->min_width;
  cfg.min_height = self->min_height;
  cfg.max_width = self->max_width;
  cfg.max_height = self->max_height;
  if (self->size_rule == GST_VEHICLE_EXTRACT_SIZE_RULE_VEHICLE) {
    if (self->metres_per_pixel > 0.0) {
      /* Bounds in pixels on both axes: any size. */
      (void) lt_extract_vehicle_bounds (&cfg, self->metres_per_pixel);
    } else {
      /* The vehicle rule's 0 minimum is never above the paper's, its 0
       * maximum is the paper's: only a max alone differs, and admits any
       * size here (set_info says when the frame's minimum exceeds it). */
      if (!cfg.min_width && cfg.max_width)
        cfg.min_width = 1;
      if (!cfg.min_height && cfg.max_height)
        cfg.min_height = 1;
    }
  }
  GST_OBJECT_UNLOCK (self);
  if (lt_extract_frame_limits (&cfg, &w0, &w1, &h0, &h1) < 0) {
    w0 = h0 = 1;
    w1 = h1 = 65536;
  }
  return gst_lt_caps_limit_size (caps, filter, w0, w1, h0, h1);
}

static gboolean
gst_vehicle_extract_start (GstBaseTransform * trans)
{
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (trans);

  self->frame_count = 0;
  GST_OBJECT_LOCK (self);
  self->roi_changed = TRUE;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_vehicle_extract_stop (GstBaseTransform * trans)
{
  free_streaming_state (GST_VEHICLE_EXTRACT (trans));
  return TRUE;
}

/* Replaces the colour channels of the picture with the grey stage image,
 * leaving alpha and padding bytes alone. */
static void
write_stage (GstVehicleExtract * self, GstVideoFrame * frame)
{
  guint8 *data = GST_VIDEO_FRAME_PLANE_DATA (frame, 0);
  gint stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, 0);
  gint width = GST_VIDEO_FRAME_WIDTH (frame);
  gint height = GST_VIDEO_FRAME_HEIGHT (frame);
  gint bpp = lt_format_bpp (self->format);
  gint r, g, b, x, y;

  lt_format_rgb_offsets (self->format, &r, &g, &b);
  for (y = 0; y < height; y++) {
    const guint8 *s = self->stage + (gsize) y * self->stage_stride;
    guint8 *p = data + (gsize) y * stride;

    for (x = 0; x < width; x++, p += bpp) {
      p[r] = s[x];
      p[g] = s[x];
      p[b] = s[x];
    }
  }
}

static void
post_detections (GstVehicleExtract * self, GstBuffer * buffer, gint n)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (self);
  GstClockTime pts = GST_BUFFER_PTS (buffer);
  GValue list = G_VALUE_INIT;
  GstStructure *s;
  gint i;

  g_value_init (&list, GST_TYPE_ARRAY);
  for (i = 0; i < n; i++) {
    const lt_blob *b = &self->blobs[i];
    GValue v = G_VALUE_INIT;

    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, gst_structure_new ("vehicle",
            "x", G_TYPE_INT, b->x, "y", G_TYPE_INT, b->y,
            "width", G_TYPE_INT, b->width, "height", G_TYPE_INT, b->height,
            "cx", G_TYPE_DOUBLE, b->cx, "cy", G_TYPE_DOUBLE, b->cy,
            "area", G_TYPE_INT, b->area, NULL));
    gst_value_array_append_and_take_value (&list, &v);
  }
  s = gst_structure_new ("vehicleextract",
      "frame", G_TYPE_UINT64, self->frame_count,
      "pts", G_TYPE_UINT64, pts,
      "running-time", G_TYPE_UINT64,
      gst_segment_to_running_time (&trans->segment, GST_FORMAT_TIME, pts),
      "components", G_TYPE_INT,
      lt_extractor_component_count (self->extractor), NULL);
  gst_structure_take_value (s, "vehicles", &list);
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
}

static GstFlowReturn
gst_vehicle_extract_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  static const lt_stage stages[] = {
    [GST_VEHICLE_EXTRACT_SHOW_SATURATION] = LT_STAGE_SATURATION,
    [GST_VEHICLE_EXTRACT_SHOW_MASK] = LT_STAGE_MASK,
    [GST_VEHICLE_EXTRACT_SHOW_CLOSED] = LT_STAGE_CLOSED,
    [GST_VEHICLE_EXTRACT_SHOW_COMPONENTS] = LT_STAGE_COMPONENTS,
  };
  GstVehicleExtract *self = GST_VEHICLE_EXTRACT (filter);
  GstVehicleExtractShow show;
  gboolean post, changed;
  lt_extract_config cfg;
  lt_image img;
  gchar *roi = NULL;
  gboolean roi_changed;
  gint n, i, kept;

  GST_OBJECT_LOCK (self);
  roi_changed = self->roi_changed;
  if (roi_changed)
    roi = g_strdup (self->roi_text);
  self->roi_changed = FALSE;
  show = self->show;
  post = self->post_messages;
  changed = self->config_changed;
  if (changed)
    read_config (self, GST_VIDEO_FRAME_WIDTH (frame),
        GST_VIDEO_FRAME_HEIGHT (frame), &cfg);
  GST_OBJECT_UNLOCK (self);

  if (changed && make_extractor (self, &cfg) < 0)
    GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
        ("Ignoring the new vehicle extraction settings: %s. The previous "
            "ones stay in force.", lt_last_error ()), (NULL));

  gst_lt_image_from_frame (&img, frame, self->format);
  n = lt_extract (self->extractor, &img, show != GST_VEHICLE_EXTRACT_SHOW_NONE,
      self->blobs, self->blobs_len);
  if (n < 0) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
        ("lt_extract: %s", lt_last_error ()));
    return GST_FLOW_ERROR;
  }
  self->frame_count++;

  /* Only the vehicles whose centroid lies in the regions of interest. */
  if (roi_changed) {
    if (!self->roi && lt_roi_new (&self->roi) < 0)
      GST_WARNING_OBJECT (self, "lt_roi_new: %s", lt_last_error ());
    if (self->roi)
      gst_lt_roi_parse (GST_ELEMENT (self), self->roi, roi);
    g_free (roi);
  }
  for (i = 0, kept = 0; i < n; i++)
    if (!self->roi || lt_roi_contains (self->roi, self->blobs[i].cx,
            self->blobs[i].cy) == 1)
      self->blobs[kept++] = self->blobs[i];
  n = kept;
  GST_LOG_OBJECT (self, "frame %" G_GUINT64_FORMAT ": %d vehicles",
      self->frame_count, n);

  for (i = 0; i < n; i++)
    gst_lt_add_vehicle_meta (frame->buffer, &self->blobs[i], i);

  if (show != GST_VEHICLE_EXTRACT_SHOW_NONE) {
    if (lt_extractor_stage (self->extractor, stages[show], self->stage,
            self->stage_stride) < 0) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
          ("lt_extractor_stage: %s", lt_last_error ()));
      return GST_FLOW_ERROR;
    }
    write_stage (self, frame);
  }

  if (post)
    post_detections (self, frame->buffer, n);
  return GST_FLOW_OK;
}

static void
gst_vehicle_extract_class_init (GstVehicleExtractClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);
  const GParamFlags rw = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING;

  gobject_class->set_property = gst_vehicle_extract_set_property;
  gobject_class->get_property = gst_vehicle_extract_get_property;
  gobject_class->finalize = gst_vehicle_extract_finalize;

  g_object_class_install_property (gobject_class, PROP_SATURATION_THRESHOLD,
      g_param_spec_double ("saturation-threshold", "Saturation threshold",
          "Pixels whose HSI saturation S = 1 - 3 min(R,G,B) / (R+G+B) is "
          "above this are vehicle candidates; grey road stays below it",
          0.0, 1.0, DEFAULT_SATURATION_THRESHOLD,
          rw | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_MORPH_SIZE,
      g_param_spec_int ("morph-size", "Morphology size",
          "Side in pixels of the square element of the closing (odd; 1 = no "
          "closing)", 1, MAX_MORPH_SIZE, DEFAULT_MORPH_SIZE, rw));
  g_object_class_install_property (gobject_class, PROP_MORPH_COUNT,
      g_param_spec_int ("morph-count", "Morphology count",
          "Dilations, followed by as many erosions (0 = no closing)",
          0, MAX_MORPH_COUNT, DEFAULT_MORPH_COUNT, rw));
  g_object_class_install_property (gobject_class, PROP_MIN_WIDTH,
      g_param_spec_int ("min-width", "Minimum width",
          "Narrowest bounding box kept, in pixels (0 = by size-rule: "
          "vehicle, 1.2 m or shorter side / 64; paper, width / 10)",
          0, MAX_BOUND, DEFAULT_MIN_WIDTH, rw));
  g_object_class_install_property (gobject_class, PROP_MIN_HEIGHT,
      g_param_spec_int ("min-height", "Minimum height",
          "Shortest bounding box kept, in pixels (0 = by size-rule: "
          "vehicle, 1.2 m or shorter side / 64; paper, height / 10)",
          0, MAX_BOUND, DEFAULT_MIN_HEIGHT, rw));
  g_object_class_install_property (gobject_class, PROP_MAX_WIDTH,
      g_param_spec_int ("max-width", "Maximum width",
          "Widest bounding box kept, in pixels (0 = by size-rule: "
          "vehicle, 20 m or width / 3; paper, width / 3)",
          0, MAX_BOUND, DEFAULT_MAX_WIDTH, rw));
  g_object_class_install_property (gobject_class, PROP_MAX_HEIGHT,
      g_param_spec_int ("max-height", "Maximum height",
          "Tallest bounding box kept, in pixels (0 = by size-rule: "
          "vehicle, 20 m or height / 3; paper, height / 3)",
          0, MAX_BOUND, DEFAULT_MAX_HEIGHT, rw));
  g_object_class_install_property (gobject_class, PROP_MAX_DETECTIONS,
      g_param_spec_int ("max-detections", "Maximum detections",
          "Most vehicles reported per frame (the first ones in raster order)",
          1, MAX_DETECTIONS, DEFAULT_MAX_DETECTIONS, rw));
  g_object_class_install_property (gobject_class, PROP_SIZE_RULE,
      g_param_spec_enum ("size-rule", "Size rule",
          "How the size bounds left at 0 are chosen: vehicle sizes at "
          "common flying heights, or the paper's W/10 x H/10 to W/3 x H/3",
          GST_TYPE_VEHICLE_EXTRACT_SIZE_RULE, DEFAULT_SIZE_RULE, rw));
  g_object_class_install_property (gobject_class, PROP_METRES_PER_PIXEL,
      g_param_spec_double ("metres-per-pixel", "Metres per pixel",
          "Ground size of a pixel (0 = not known); with size-rule=vehicle "
          "the 0 bounds are then 1.2 m to 20 m",
          0.0, MAX_METRES_PER_PIXEL, DEFAULT_METRES_PER_PIXEL, rw));
  g_object_class_install_property (gobject_class, PROP_SHOW,
      g_param_spec_enum ("show", "Show",
          "Replace the picture with a step of the extraction, as grey in "
          "every colour channel (the paper's figures 9-12)",
          GST_TYPE_VEHICLE_EXTRACT_SHOW, DEFAULT_SHOW, rw));
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post a \"vehicleextract\" element message on the bus for every "
          "frame, listing the detections", DEFAULT_POST_MESSAGES, rw));
  g_object_class_install_property (gobject_class, PROP_ROI,
      g_param_spec_string ("roi", "Regions of interest", GST_LT_ROI_BLURB,
          NULL, rw));

  gst_element_class_set_static_metadata (element_class,
      "Vehicle extraction", "Filter/Analyzer/Video",
      "Detects vehicles by colour saturation and attaches them as \"vehicle\" "
      "region-of-interest metadata (libtrack)", "libtrack developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->transform_caps =
      GST_DEBUG_FUNCPTR (gst_vehicle_extract_transform_caps);
  trans_class->start = GST_DEBUG_FUNCPTR (gst_vehicle_extract_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_vehicle_extract_stop);
  filter_class->set_info = GST_DEBUG_FUNCPTR (gst_vehicle_extract_set_info);
  filter_class->transform_frame_ip =
      GST_DEBUG_FUNCPTR (gst_vehicle_extract_transform_frame_ip);

  gst_type_mark_as_plugin_api (GST_TYPE_VEHICLE_EXTRACT_SHOW, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_VEHICLE_EXTRACT_SIZE_RULE, 0);
}
