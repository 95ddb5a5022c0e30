/* libtrack plugin: the vehicledetect element (GObject glue around
 * libtrack-dnn's forward pass and libtrack's lt-detect decoding, tiling and
 * suppression, and lt-roi's regions). */

/**
 * SECTION:element-vehicledetect
 * @title: vehicledetect
 *
 * Finds vehicles of any colour in packed RGB video with a convolutional
 * detector, run on the CPU through OpenCV's DNN module.  The default model
 * is the project's own (vehicles.onnx, trained from scratch on real aerial
 * images; see models/ in the source tree), installed with the plugin and
 * found without configuration; #GstVehicleDetect:model takes any ONNX
 * export in the YOLOv8 layout ([1, 4 + C, N]: cx, cy, w, h in input
 * pixels, then C class scores) or the YOLOv5 layout ([1, N, 5 + C]: the
 * same with an objectness before the class scores), told apart by the
 * output's shape.  Its input is a 1 x 3 x H x W float tensor, RGB in
 * [0, 1]; #GstVehicleDetect:classes says which class ids are vehicles.
 *
 * The picture passes unchanged (in place, any size, any stride).  Frames
 * are scaled by #GstVehicleDetect:scale (net pixels per frame pixel) so
 * that vehicles of 10-20 pixels come to the size the net knows; a frame
 * larger than the net's input at that scale is cut into overlapping tiles
 * (#GstVehicleDetect:tile, #GstVehicleDetect:tile-overlap), each scaled
 * into the input keeping its aspect ratio, centred and padded (a tile or
 * frame smaller than the input is padded, never refused).  With tile=off
 * the whole frame is shrunk to fit one input (never enlarged).  The boxes
 * of all tiles, mapped back to the frame, go through one greedy
 * non-maximum suppression (#GstVehicleDetect:nms-iou; across tiles a box
 * lying mostly inside a more confident one is dropped too), then through
 * #GstVehicleDetect:roi on their centres.
 *
 * Settings left at -1 (confidence, low-confidence, nms-iou, tile-overlap)
 * and scale 0 take the model's own, from the JSON file beside it
 * (MODEL.json for MODEL.onnx; the first number found for the keys
 * confidence, low_confidence, nms_iou, nms_ios, tile_overlap, scale and
 * pad_value, the grey 0..255 of the letterbox's padding), else 0.25, no
 * low band, 0.45, 0.8, 48, the frame-size rule and black.  The project's
 * model has confidence 0.55 and low_confidence 0.3.
 *
 * Each detection is attached to the buffer as a
 * #GstVideoRegionOfInterestMeta of type "vehicle", as vehicleextract does,
 * so that `vehicledetect ! templatetrack` works as `vehicleextract !
 * templatetrack`: the box rounded to whole pixels, the index in the frame
 * (most confident first) as id, and a "libtrack/vehicle" parameter
 * structure with the box's centre (cx, cy: doubles, frame pixels, a pixel's
 * centre at its integer coordinates), its area (int, pixels) and the
 * detector's confidence (double, 0..1).
 *
 * The detections from #GstVehicleDetect:low-confidence up to
 * #GstVehicleDetect:confidence, the detector's unsure ones, are attached
 * too, after the vehicles (their ids go on from the vehicles'), as metas
 * of type "vehicle-low" with the same parameters: not vehicles for
 * counting or drawing, but templatetrack's second pass uses them, as
 * ByteTrack uses its low-score boxes, to keep a track it already has
 * (a vehicle under a tree's edge, or half out of view, that the net scores
 * lower) and never to start one.  The vehicles are the same with the band
 * as without it: only a more confident box suppresses one.
 *
 * #GstVehicleDetect:interval runs the net on one frame in interval + 1 (the
 * first, then every interval + 1); the frames in between pass with no
 * "vehicle" metas and a templatetrack downstream carries the tracks over
 * them (keep interval below templatetrack's expiry, or tracks taken from
 * vehicles end between two detections).
 *
 * With #GstVehicleDetect:post-messages, an element message named
 * "vehicledetect" is posted for every frame the net ran on, with:
 *
 * * `frame` (guint64): the frame's number, counted from 1 since start;
 * * `pts`, `running-time` (guint64, nanoseconds, GST_CLOCK_TIME_NONE if
 *   unknown);
 * * `tiles` (gint): how many times the net ran on the frame;
 * * `vehicles` (GstValueArray of GstStructure "vehicle"), most confident
 *   first: x, y, width, height, area (gint) and cx, cy, confidence
 *   (gdouble); the names and types of vehicleextract's messages;
 * * `low-vehicles` (the same): the low-confidence band's.
 *
 * A model file that is missing, unreadable or not ONNX, and a model whose
 * output is in neither layout, are errors when the element starts, naming
 * the file and what was wrong.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 -m videotestsrc pattern=ball ! video/x-raw,format=RGB,width=960,height=540 ! vehicledetect interval=4 post-messages=true ! templatetrack draw=true ! videoconvert ! autovideosink
 * ]|
 */

#include <math.h>
#include <string.h>

#include <lt-dnn.h>

#include "gstltmeta.h"
#include "gstltroi.h"
#include "gstvehicledetect.h"

GST_DEBUG_CATEGORY_STATIC (gst_vehicle_detect_debug);
#define GST_CAT_DEFAULT gst_vehicle_detect_debug

#define MODEL_FILE "vehicles.onnx"

/* -1 (scale: 0): the model's own, from the JSON file beside it
 * (lt_dnn_card_read), else libtrack-dnn's fallbacks. */
#define DEFAULT_CONFIDENCE -1.0
#define DEFAULT_LOW_CONFIDENCE -1.0
#define DEFAULT_SCALE 0.0
#define DEFAULT_NMS_IOU -1.0
#define DEFAULT_INTERVAL 0
#define DEFAULT_INPUT_SIZE 0
/* For a model whose input size is not fixed, with input-size 0. */
#define FALLBACK_INPUT_SIZE 640
#define DEFAULT_TILE GST_VEHICLE_DETECT_TILE_AUTO
#define DEFAULT_TILE_OVERLAP -1
#define DEFAULT_MAX_DETECTIONS 256
#define DEFAULT_THREADS -1
#define DEFAULT_POST_MESSAGES FALSE

#define MAX_INPUT_SIZE 8192
#define MAX_DETECTIONS 65536
#define MAX_TILES 4096

enum
{
  PROP_0,
  PROP_MODEL,
  PROP_CONFIDENCE,
  PROP_LOW_CONFIDENCE,
  PROP_NMS_IOU,
  PROP_INTERVAL,
  PROP_INPUT_SIZE,
  PROP_TILE,
  PROP_TILE_OVERLAP,
  PROP_SCALE,
  PROP_CLASSES,
  PROP_ROI,
  PROP_MAX_DETECTIONS,
  PROP_THREADS,
  PROP_POST_MESSAGES
};

struct _GstVehicleDetect
{
  GstVideoFilter parent;

  /* Properties, under the object lock. */
  gchar *model;
  gdouble confidence;
  gdouble low_confidence;
  gdouble nms_iou;
  guint interval;
  gint input_size;
  GstVehicleDetectTile tile;
  gint tile_overlap;
  gdouble scale;
  gchar *classes;
  gboolean classes_changed;
  gchar *roi_text;
  gboolean roi_changed;
  gint max_detections;
  gint threads;
  gboolean post_messages;

  /* Streaming state: the streaming thread, and start / stop / set_info,
   * which GstBaseTransform serialises with it. */
  lt_dnn *dnn;
  gchar *model_path;            /* the file in use */
  gint net_width, net_height;
  lt_layout layout;
  gint n_classes;
  lt_dnn_card card;             /* the JSON beside the model */
  lt_decode_config decode;
  lt_roi *roi;
  lt_format format;
  gpointer vehicles;            /* Vehicle[vehicles_len], the kept ones */
  gint vehicles_len;
  guint64 frame_count;
};

#define VIDEO_CAPS GST_VIDEO_CAPS_MAKE ("{ " GST_LT_RGB_FORMATS " }")

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));

#define gst_vehicle_detect_parent_class parent_class
G_DEFINE_TYPE (GstVehicleDetect, gst_vehicle_detect, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (vehicledetect, "vehicledetect",
    GST_RANK_NONE, GST_TYPE_VEHICLE_DETECT,
    GST_DEBUG_CATEGORY_INIT (gst_vehicle_detect_debug, "vehicledetect", 0,
        "vehicle detection by a convolutional detector"));

GType
gst_vehicle_detect_tile_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_VEHICLE_DETECT_TILE_AUTO,
        "Overlapping tiles when the frame exceeds the net's input at scale",
        "auto"},
    {GST_VEHICLE_DETECT_TILE_OFF,
        "The whole frame scaled into one input", "off"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstVehicleDetectTile", values);

    g_once_init_leave (&type, t);
  }
  return type;
}

static void
gst_vehicle_detect_init (GstVehicleDetect * self)
{
  self->model = NULL;
  self->confidence = DEFAULT_CONFIDENCE;
  self->low_confidence = DEFAULT_LOW_CONFIDENCE;
  self->nms_iou = DEFAULT_NMS_IOU;
  self->interval = DEFAULT_INTERVAL;
  self->input_size = DEFAULT_INPUT_SIZE;
  self->tile = DEFAULT_TILE;
  self->tile_overlap = DEFAULT_TILE_OVERLAP;
  self->scale = DEFAULT_SCALE;
  self->max_detections = DEFAULT_MAX_DETECTIONS;
  self->threads = DEFAULT_THREADS;
  self->post_messages = DEFAULT_POST_MESSAGES;
  gst_base_transform_set_in_place (GST_BASE_TRANSFORM (self), TRUE);
  /* A late frame is still measured: a tracker downstream needs them all. */
  gst_base_transform_set_qos_enabled (GST_BASE_TRANSFORM (self), FALSE);
}

static void
gst_vehicle_detect_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_MODEL:
      g_free (self->model);
      self->model = g_value_dup_string (value);
      break;
    case PROP_CONFIDENCE:
      self->confidence = g_value_get_double (value);
      break;
    case PROP_LOW_CONFIDENCE:
      self->low_confidence = g_value_get_double (value);
      break;
    case PROP_NMS_IOU:
      self->nms_iou = g_value_get_double (value);
      break;
    case PROP_INTERVAL:
      self->interval = g_value_get_uint (value);
      break;
    case PROP_INPUT_SIZE:
      self->input_size = g_value_get_int (value);
      break;
    case PROP_TILE:
      self->tile = g_value_get_enum (value);
      break;
    case PROP_TILE_OVERLAP:
      self->tile_overlap = g_value_get_int (value);
      break;
    case PROP_SCALE:
      self->scale = g_value_get_double (value);
      break;
    case PROP_CLASSES:
      g_free (self->classes);
      self->classes = g_value_dup_string (value);
      self->classes_changed = TRUE;
      break;
    case PROP_ROI:
      g_free (self->roi_text);
      self->roi_text = g_value_dup_string (value);
      self->roi_changed = TRUE;
      break;
    case PROP_MAX_DETECTIONS:
      self->max_detections = g_value_get_int (value);
      break;
    case PROP_THREADS:
      self->threads = g_value_get_int (value);
      break;
    case PROP_POST_MESSAGES:
      self->post_messages = g_value_get_boolean (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_vehicle_detect_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_MODEL:
      g_value_set_string (value, self->model);
      break;
    case PROP_CONFIDENCE:
      g_value_set_double (value, self->confidence);
      break;
    case PROP_LOW_CONFIDENCE:
      g_value_set_double (value, self->low_confidence);
      break;
    case PROP_NMS_IOU:
      g_value_set_double (value, self->nms_iou);
      break;
    case PROP_INTERVAL:
      g_value_set_uint (value, self->interval);
      break;
    case PROP_INPUT_SIZE:
      g_value_set_int (value, self->input_size);
      break;
    case PROP_TILE:
      g_value_set_enum (value, self->tile);
      break;
    case PROP_TILE_OVERLAP:
      g_value_set_int (value, self->tile_overlap);
      break;
    case PROP_SCALE:
      g_value_set_double (value, self->scale);
      break;
    case PROP_CLASSES:
      g_value_set_string (value, self->classes);
      break;
    case PROP_ROI:
      g_value_set_string (value, self->roi_text);
      break;
    case PROP_MAX_DETECTIONS:
      g_value_set_int (value, self->max_detections);
      break;
    case PROP_THREADS:
      g_value_set_int (value, self->threads);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, self->post_messages);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
free_streaming_state (GstVehicleDetect * self)
{
  lt_dnn_free (self->dnn);
  self->dnn = NULL;
  lt_roi_free (self->roi);
  self->roi = NULL;
  g_clear_pointer (&self->model_path, g_free);
  g_clear_pointer (&self->vehicles, g_free);
  self->vehicles_len = 0;
}

static void
gst_vehicle_detect_finalize (GObject * object)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (object);

  free_streaming_state (self);
  g_free (self->model);
  g_free (self->classes);
  g_free (self->roi_text);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

/* ---- the model ---- */

/* The project's model when the model property is unset: beside the plugin
 * (the build tree, where meson copies it next to the built plugin), else
 * where it is installed. */
static gchar *
default_model_path (GstVehicleDetect * self)
{
  GstElementFactory *factory = gst_element_get_factory (GST_ELEMENT (self));
  GstPlugin *plugin = factory ?
      gst_plugin_feature_get_plugin (GST_PLUGIN_FEATURE (factory)) : NULL;
  gchar *path = NULL;

  if (plugin) {
    const gchar *file = gst_plugin_get_filename (plugin);

    if (file) {
      gchar *dir = g_path_get_dirname (file);

      path = g_build_filename (dir, MODEL_FILE, NULL);
      g_free (dir);
      if (!g_file_test (path, G_FILE_TEST_IS_REGULAR))
        g_clear_pointer (&path, g_free);
    }
    gst_object_unref (plugin);
  }
  if (!path)
    path = g_build_filename (LT_MODEL_DIR, MODEL_FILE, NULL);
  return path;
}

static gboolean
gst_vehicle_detect_start (GstBaseTransform * trans)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (trans);
  lt_letterbox lb;
  lt_rect whole;
  const float *data;
  const int *dims;
  gint ndims, size, threads, i;
  gchar *shape;

  GST_OBJECT_LOCK (self);
  self->model_path = self->model && *self->model ? g_strdup (self->model) :
      NULL;
  size = self->input_size;
  threads = self->threads;
  self->classes_changed = TRUE;
  self->roi_changed = TRUE;
  GST_OBJECT_UNLOCK (self);
  if (!self->model_path)
    self->model_path = default_model_path (self);

  if (threads >= 0)
    lt_dnn_set_threads (threads);
  if (lt_dnn_new (self->model_path, &self->dnn) < 0) {
    GST_ELEMENT_ERROR (self, RESOURCE, OPEN_READ,
        ("Could not load the detector's model: %s.", lt_dnn_last_error ()),
        ("model \"%s\"", self->model_path));
    goto fail;
  }
  lt_dnn_input_size (self->dnn, &self->net_width, &self->net_height);
  if (size > 0 || self->net_width < 1 || self->net_height < 1) {
    if (size <= 0) {
      size = FALLBACK_INPUT_SIZE;
      GST_INFO_OBJECT (self, "the model's input size is not fixed: %d",
          size);
    }
    self->net_width = self->net_height = size;
    lt_dnn_set_input_size (self->dnn, size, size);
  }
  lt_dnn_card_read (self->model_path, &self->card);
  if (self->card.found)
    GST_INFO_OBJECT (self, "model card beside %s: confidence %g, NMS IoU "
        "%g, IoS %g, overlap %d, scale %g, pad %d", self->model_path,
        self->card.confidence, self->card.nms_iou, self->card.nms_ios,
        self->card.tile_overlap, self->card.scale, self->card.pad_value);
  lt_dnn_set_pad (self->dnn, self->card.pad_value);

  /* One run on padding: the output's shape says its layout. */
  whole.x = whole.y = 0;
  whole.width = self->net_width;
  whole.height = self->net_height;
  if (lt_letterbox_fit (&whole, self->net_width, self->net_height, 0,
          &lb) < 0 || lt_dnn_run (self->dnn, NULL, &lb, &data, &dims,
          &ndims) < 0) {
    GST_ELEMENT_ERROR (self, LIBRARY, INIT,
        ("Could not run the detector's model \"%s\": %s.", self->model_path,
            lt_dnn_last_error ()), (NULL));
    goto fail;
  }
  if (lt_detect_guess_layout (dims, ndims, &self->layout,
          &self->n_classes) < 0) {
    GST_ELEMENT_ERROR (self, STREAM, WRONG_TYPE,
        ("The output of the model \"%s\" is in no layout vehicledetect "
            "knows: %s. It takes YOLOv8 exports ([1, 4 + classes, boxes]) "
            "and YOLOv5 exports ([1, boxes, 5 + classes]).",
            self->model_path, lt_last_error ()), (NULL));
    goto fail;
  }
  shape = g_strdup ("");
  for (i = 0; i < ndims; i++) {
    gchar *s = g_strdup_printf ("%s%s%d", shape, i ? ", " : "", dims[i]);

    g_free (shape);
    shape = s;
  }
  GST_INFO_OBJECT (self, "model %s: input %dx%d, output [%s], %s layout, "
      "%d classes", self->model_path, self->net_width, self->net_height,
      shape, lt_layout_name (self->layout), self->n_classes);
  g_free (shape);

  if (lt_roi_new (&self->roi) < 0) {
    GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT, (NULL),
        ("lt_roi_new: %s", lt_last_error ()));
    goto fail;
  }
  lt_decode_config_init (&self->decode);
  self->decode.layout = self->layout;
  self->frame_count = 0;
  return TRUE;

fail:
  free_streaming_state (self);
  return FALSE;
}

static gboolean
gst_vehicle_detect_stop (GstBaseTransform * trans)
{
  free_streaming_state (GST_VEHICLE_DETECT (trans));
  return TRUE;
}

static gboolean
gst_vehicle_detect_set_info (GstVideoFilter * filter, GstCaps * incaps,
    GstVideoInfo * in_info, GstCaps * outcaps, GstVideoInfo * out_info)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (filter);

  (void) incaps;
  (void) outcaps;
  (void) out_info;

  if (!gst_lt_format_from_video (GST_VIDEO_INFO_FORMAT (in_info),
          &self->format) || self->format == LT_FORMAT_GRAY8) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION, (NULL),
        ("unsupported format %s", gst_video_format_to_string
            (GST_VIDEO_INFO_FORMAT (in_info))));
    return FALSE;
  }
  return TRUE;
}

/* ---- one frame ---- */

/* A detection as the metas and messages carry it: the box rounded to
 * whole pixels, its centre with a pixel's centre at its integer
 * coordinates (as vehicleextract's centroids), and its area. */
typedef struct
{
  gint x, y, width, height, area;
  gdouble cx, cy, confidence;
} Vehicle;

static void
to_vehicle (const lt_detection * d, Vehicle * v)
{
  gdouble x = d->x, y = d->y, w = d->width, h = d->height;
  gint x1 = (gint) lround (x + w), y1 = (gint) lround (y + h);

  v->x = (gint) lround (x);
  v->y = (gint) lround (y);
  v->width = MAX (x1 - v->x, 1);
  v->height = MAX (y1 - v->y, 1);
  v->area = v->width * v->height;
  v->cx = x + w / 2.0 - 0.5;
  v->cy = y + h / 2.0 - 0.5;
  v->confidence = d->confidence;
}

/* The n vehicles from the first as a GstValueArray of "vehicle"
 * structures. */
static void
vehicle_list (GValue * list, const Vehicle * vehicles, gint n)
{
  gint i;

  g_value_init (list, GST_TYPE_ARRAY);
  for (i = 0; i < n; i++) {
    const Vehicle *v = &vehicles[i];
    GValue e = G_VALUE_INIT;

    g_value_init (&e, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&e, gst_structure_new ("vehicle",
            "x", G_TYPE_INT, v->x, "y", G_TYPE_INT, v->y,
            "width", G_TYPE_INT, v->width, "height", G_TYPE_INT, v->height,
            "cx", G_TYPE_DOUBLE, v->cx, "cy", G_TYPE_DOUBLE, v->cy,
            "area", G_TYPE_INT, v->area,
            "confidence", G_TYPE_DOUBLE, v->confidence, NULL));
    gst_value_array_append_and_take_value (list, &e);
  }
}

static void
post_detections (GstVehicleDetect * self, GstBuffer * buffer,
    const Vehicle * vehicles, gint n, gint n_low, gint tiles)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (self);
  GstClockTime pts = GST_BUFFER_PTS (buffer);
  GValue list = G_VALUE_INIT, low = G_VALUE_INIT;
  GstStructure *s;

  vehicle_list (&list, vehicles, n);
  vehicle_list (&low, vehicles + n, n_low);
  s = gst_structure_new ("vehicledetect",
      "frame", G_TYPE_UINT64, self->frame_count,
      "pts", G_TYPE_UINT64, pts,
      "running-time", G_TYPE_UINT64,
      gst_segment_to_running_time (&trans->segment, GST_FORMAT_TIME, pts),
      "tiles", G_TYPE_INT, tiles, NULL);
  gst_structure_take_value (s, "vehicles", &list);
  gst_structure_take_value (s, "low-vehicles", &low);
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
}

/* The classes and roi properties, when they changed: parsed here, on the
 * streaming thread (or at the first frame), so that their warnings reach
 * the bus. */
static void
update_filters (GstVehicleDetect * self)
{
  gchar *classes = NULL, *roi = NULL;
  gboolean classes_changed, roi_changed;

  GST_OBJECT_LOCK (self);
  classes_changed = self->classes_changed;
  roi_changed = self->roi_changed;
  if (classes_changed)
    classes = g_strdup (self->classes);
  if (roi_changed)
    roi = g_strdup (self->roi_text);
  self->classes_changed = self->roi_changed = FALSE;
  GST_OBJECT_UNLOCK (self);

  if (classes_changed) {
    lt_decode_config cfg = self->decode;

    gint ret = lt_decode_parse_classes (&cfg, classes ? classes : ""), i;

    for (i = 0; ret >= 0 && i < cfg.n_classes; i++)
      if (cfg.classes[i] >= self->n_classes) {
        GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
            ("Ignoring classes=\"%s\": the model has no class %d (its "
                "classes are 0 to %d). The previous classes stay in force.",
                classes, cfg.classes[i], self->n_classes - 1), (NULL));
        ret = LT_ERROR_RANGE;
      }
    if (ret == LT_ERROR_PARSE || ret == LT_ERROR_NULL)
      GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
          ("Ignoring classes=\"%s\": %s. The previous classes stay in force.",
              classes, lt_last_error ()), (NULL));
    else if (ret >= 0)
      self->decode = cfg;
  }
  if (roi_changed)
    gst_lt_roi_parse (GST_ELEMENT (self), self->roi, roi);
  g_free (classes);
  g_free (roi);
}

static GstFlowReturn
gst_vehicle_detect_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  GstVehicleDetect *self = GST_VEHICLE_DETECT (filter);
  gint width = GST_VIDEO_FRAME_WIDTH (frame);
  gint height = GST_VIDEO_FRAME_HEIGHT (frame);
  gdouble confidence, low_confidence, nms_iou, scale;
  GstVehicleDetectTile tile;
  gint overlap, max_det, n_tiles, n, kept, n_high, i;
  guint interval;
  gboolean post;
  Vehicle *vehicles;
  lt_image img;
  lt_dnn_detect_config dcfg;
  const lt_detection *dets;

  GST_OBJECT_LOCK (self);
  confidence = self->confidence;
  low_confidence = self->low_confidence;
  nms_iou = self->nms_iou;
  scale = self->scale;
  tile = self->tile;
  overlap = self->tile_overlap;
  max_det = self->max_detections;
  interval = self->interval;
  post = self->post_messages;
  GST_OBJECT_UNLOCK (self);

  /* Frames 1, interval + 2, 2 interval + 3, ... (counted from 1). */
  self->frame_count++;
  if ((self->frame_count - 1) % ((guint64) interval + 1) != 0)
    return GST_FLOW_OK;

  update_filters (self);
  if (confidence < 0.0)
    confidence = self->card.confidence;
  if (low_confidence < 0.0)
    low_confidence = self->card.low_confidence;
  /* The band below the threshold, if any: greedy non-maximum suppression
   * lets only a more confident box suppress one, so the detections at or
   * above confidence are the same with it as without. */
  if (low_confidence < 0.0 || low_confidence > confidence)
    low_confidence = confidence;
  self->decode.confidence = (float) low_confidence;
  if (scale <= 0.0)
    scale = lt_dnn_card_scale (&self->card, width, height);

  lt_dnn_detect_config_init (&dcfg);
  dcfg.scale = tile == GST_VEHICLE_DETECT_TILE_OFF ? 0.0 : scale;
  dcfg.tile_overlap = overlap >= 0 ? overlap : self->card.tile_overlap;
  dcfg.nms_iou = (float) (nms_iou >= 0.0 ? nms_iou : self->card.nms_iou);
  dcfg.tile_ios = (float) self->card.nms_ios;
  dcfg.max_detections = max_det;
  dcfg.max_tiles = MAX_TILES;
  gst_lt_image_from_frame (&img, frame, self->format);
  n = lt_dnn_detect (self->dnn, &img, &self->decode, &dcfg, &dets,
      &n_tiles);
  if (n < 0) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("The detector failed on a %dx%d frame: %s.", width, height,
            lt_dnn_last_error ()), (NULL));
    return GST_FLOW_ERROR;
  }

  if (self->vehicles_len < max_det) {
    self->vehicles_len = max_det;
    self->vehicles = g_renew (Vehicle, self->vehicles, max_det);
  }
  vehicles = self->vehicles;
  /* Most confident first: the vehicles, then the band's. */
  kept = n_high = 0;
  for (i = 0; i < n && kept < max_det; i++) {
    Vehicle *v = &vehicles[kept];
    gboolean high = dets[i].confidence >= (float) confidence;

    to_vehicle (&dets[i], v);
    if (lt_roi_contains (self->roi, v->cx, v->cy) != 1)
      continue;
    gst_lt_add_vehicle_meta_full (frame->buffer, high ? GST_LT_ROI_VEHICLE :
        GST_LT_ROI_VEHICLE_LOW, v->x, v->y, v->width, v->height, v->cx,
        v->cy, v->area, kept, v->confidence);
    kept++;
    n_high += high;
  }
  GST_LOG_OBJECT (self, "frame %" G_GUINT64_FORMAT ": %d tiles, %d boxes, "
      "%d vehicles, %d low", self->frame_count, n_tiles, n, n_high,
      kept - n_high);
  if (post)
    post_detections (self, frame->buffer, vehicles, n_high, kept - n_high,
        n_tiles);
  return GST_FLOW_OK;
}

static void
gst_vehicle_detect_class_init (GstVehicleDetectClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);
  const GParamFlags rw = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS;
  const GParamFlags rwp = rw | GST_PARAM_MUTABLE_PLAYING;

  gobject_class->set_property = gst_vehicle_detect_set_property;
  gobject_class->get_property = gst_vehicle_detect_get_property;
  gobject_class->finalize = gst_vehicle_detect_finalize;

  g_object_class_install_property (gobject_class, PROP_MODEL,
      g_param_spec_string ("model", "Model",
          "The detector, an ONNX file (YOLOv8 or YOLOv5 output layout); "
          "unset: the project's own " MODEL_FILE ", beside the plugin in a "
          "build tree, else in " LT_MODEL_DIR, NULL, rw));
  g_object_class_install_property (gobject_class, PROP_CONFIDENCE,
      g_param_spec_double ("confidence", "Confidence",
          "Keep detections at least this confident (-1: the model's own, "
          "from the JSON file beside it, else 0.25)", -1.0, 1.0,
          DEFAULT_CONFIDENCE, rwp | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_LOW_CONFIDENCE,
      g_param_spec_double ("low-confidence", "Low confidence",
          "Also attach the detections from this confidence up to confidence, "
          "as \"vehicle-low\" metas that a tracker's second pass may use "
          "(-1: the model's own, from the JSON file beside it, else none; "
          "at or above confidence: none)", -1.0, 1.0,
          DEFAULT_LOW_CONFIDENCE, rwp | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_NMS_IOU,
      g_param_spec_double ("nms-iou", "NMS IoU",
          "Non-maximum suppression: a box overlapping a more confident one "
          "by more than this intersection over union is dropped (-1: the "
          "model's own, nms_iou in its JSON, else 0.45)", -1.0, 1.0,
          DEFAULT_NMS_IOU, rwp | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_INTERVAL,
      g_param_spec_uint ("interval", "Interval",
          "Frames skipped between two detections (0: detect on every frame; "
          "skipped frames pass with no vehicle metadata)", 0, G_MAXINT,
          DEFAULT_INTERVAL, rwp));
  g_object_class_install_property (gobject_class, PROP_INPUT_SIZE,
      g_param_spec_int ("input-size", "Input size",
          "Side of the square net input in pixels (0: the model's own; "
          "640 for a model whose size is not fixed)", 0, MAX_INPUT_SIZE,
          DEFAULT_INPUT_SIZE, rw));
  g_object_class_install_property (gobject_class, PROP_TILE,
      g_param_spec_enum ("tile", "Tile",
          "Cut frames larger than the net's input at scale into "
          "overlapping tiles, or scale the whole frame into one input",
          GST_TYPE_VEHICLE_DETECT_TILE, DEFAULT_TILE, rwp));
  g_object_class_install_property (gobject_class, PROP_TILE_OVERLAP,
      g_param_spec_int ("tile-overlap", "Tile overlap",
          "Least overlap of neighbouring tiles in frame pixels: a vehicle "
          "up to this long is whole in some tile (-1: the model's own, "
          "tile_overlap in its JSON, else 48)", -1, 4096,
          DEFAULT_TILE_OVERLAP, rwp));
  g_object_class_install_property (gobject_class, PROP_SCALE,
      g_param_spec_double ("scale", "Scale",
          "Net pixels per frame pixel at which tiles are cut (0: the "
          "model's own, from the JSON file beside it, else 1/2 for frames "
          "of 1.5 megapixels or more and 1 below)", 0.0, 64.0,
          DEFAULT_SCALE, rwp));
  g_object_class_install_property (gobject_class, PROP_CLASSES,
      g_param_spec_string ("classes", "Classes",
          "The model's class ids that are vehicles, \"0,2,3\" (unset or "
          "empty: every class)", NULL, rwp));
  g_object_class_install_property (gobject_class, PROP_ROI,
      g_param_spec_string ("roi", "Regions of interest", GST_LT_ROI_BLURB,
          NULL, rwp));
  g_object_class_install_property (gobject_class, PROP_MAX_DETECTIONS,
      g_param_spec_int ("max-detections", "Maximum detections",
          "Most vehicles reported per frame (the most confident)", 1,
          MAX_DETECTIONS, DEFAULT_MAX_DETECTIONS, rwp));
  g_object_class_install_property (gobject_class, PROP_THREADS,
      g_param_spec_int ("threads", "Threads",
          "OpenCV's worker threads for the net, for the whole process "
          "(cv::setNumThreads; 0: the streaming thread only; -1: OpenCV's "
          "default), applied at start", -1, 256, DEFAULT_THREADS, rw));
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post a \"vehicledetect\" element message on the bus for every "
          "frame the net runs on, listing the detections",
          DEFAULT_POST_MESSAGES, rwp));

  gst_element_class_set_static_metadata (element_class,
      "Vehicle detection (learned)", "Filter/Analyzer/Video",
      "Detects vehicles with a convolutional detector (ONNX, OpenCV DNN) and "
      "attaches them as \"vehicle\" region-of-interest metadata (libtrack)",
      "libtrack developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR (gst_vehicle_detect_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_vehicle_detect_stop);
  filter_class->set_info = GST_DEBUG_FUNCPTR (gst_vehicle_detect_set_info);
  filter_class->transform_frame_ip =
      GST_DEBUG_FUNCPTR (gst_vehicle_detect_transform_frame_ip);

  gst_type_mark_as_plugin_api (GST_TYPE_VEHICLE_DETECT_TILE, 0);
}
