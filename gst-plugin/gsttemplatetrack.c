/* libtrack plugin: the templatetrack element (GObject glue around
 * libtrack's lt_tracker and lt_traffic; the matching, the template update
 * and the counting all live in libtrack). */

/**
 * SECTION:element-templatetrack
 * @title: templatetrack
 *
 * Tracks any number of targets through the video by exhaustive template
 * matching, as Kontitsis and Valavanis do from a small drone: each target's
 * N_t x N_t grey template is compared, by the sum of absolute differences,
 * with every patch of an N_search x N_search window around its last
 * position, the best match becomes its position, and the template follows
 * slow changes of appearance, T(k+1) = alpha Match(k) + (1 - alpha) T(k).
 * A target is followed while its centre is in the frame.  Matching runs on the luma plane of GRAY8, I420 and NV12 frames
 * (a camera's native format needs no conversion) and on the luma of packed
 * RGB frames, which libtrack converts only inside the windows it searches.
 *
 * Targets come from a person or an application (#GstTemplateTrack:mode
 * manual or both):
 *
 * * a left click in the video window (a GstNavigation mouse-button-press
 *   event, button 1, that the video sink sends upstream, in video
 *   coordinates) adds a target at that point, a right click (button 3)
 *   removes the target nearest to it;
 * * the "add-target" action signal (x, y in pixels) returns the new track's
 *   id (or -1 if the point is outside the negotiated frame, or mode is
 *   auto), "remove-target" (id) returns whether the id was active or
 *   pending, "clear-targets" removes them all;
 * * #GstTemplateTrack:targets, "x,y;x,y;...", adds targets on the first
 *   frame after the element starts.  A malformed entry is reported as a
 *   warning on the bus and skipped.
 *
 * Clicks and signals may come from any thread: they are queued and applied
 * by the streaming thread at the start of the next frame, where the
 * template is cut from that frame, so the new track is reported at exactly
 * the requested point on that frame.  Any point inside the frame is taken:
 * near an edge the template is cut inside the frame and the track keeps
 * its offset from it.
 *
 * Targets come from a detector (mode auto or both), tracking by detection
 * as SORT and ByteTrack do (libtrack's lt_tracker_associate): on every
 * frame, the "vehicle" #GstVideoRegionOfInterestMeta of an upstream
 * vehicleextract (or any detector; a "confidence" double in the
 * libtrack/vehicle parameters is used when present, else 1) are assigned
 * one to one to the tracks (Hungarian method, by box overlap and centre
 * distance, gated; a second pass for detections of confidence below 0.5
 * and for the "vehicle-low" metas of vehicledetect's low-confidence band,
 * which keep a track but never start one),
 * a matched track is pulled to its vehicle's box and its template cut anew
 * there, and a vehicle no track takes starts a tentative track, even while
 * partly in view at an edge.  A tentative track is reported, drawn and
 * counted once confirmed: detected on #GstTemplateTrack:confirm-hits of its
 * first #GstTemplateTrack:confirm-frames frames (the first frame's vehicles
 * are confirmed at once), except one only ever seen as a box at the
 * frame's edge larger than the largest vehicle template (4 template-size,
 * at most 128, a side): the ground the view cuts (a lawn, a roof), which
 * waits, unreported, until it comes wholly into view.  A track no vehicle
 * matches coasts on the template search and its velocity for up to #GstTemplateTrack:max-coast
 * frames with detections, then ends.  A confirmed track that leaves the
 * view at a pixel a frame or slower, or moving as the scene does (the
 * median motion of three or more other tracks: a parked or queued vehicle
 * that the drifting or panning view of a hovering camera cuts), is
 * remembered for #GstTemplateTrack:memory frames, its box moved with the
 * scene: a vehicle detected where that puts it takes its id back (the total of distinct vehicles counts it once; its path
 * in the origin-destination table ended when it left).  A vehicle meta
 * wholly in view whose longer side is less than
 * #GstTemplateTrack:min-relative-size of the scene's usual vehicle's (the
 * lower median of two or more confirmed tracks', by their whole size where
 * known, else by their part in view) starts no track: a
 * person or a sign beside vehicles seen from above.  A frame without any vehicle meta is
 * only searched (a detector that runs every few frames), unless
 * #GstTemplateTrack:sparse-detections is FALSE: then it counts as a frame
 * in which the detector saw nothing.  Designated targets (clicks, signals, the targets property)
 * never end for want of detections, and a detection on one goes to it.
 *
 * #GstTemplateTrack:roi ("x,y x,y x,y;..." polygons in frame pixels)
 * restricts the vehicles taken: a "vehicle" meta whose centre lies outside
 * every polygon neither becomes a target nor confirms one.  A malformed
 * polygon is skipped with a warning naming it.
 *
 * A track is followed while its centre is in the frame: the search window
 * is clipped at the edge and the template compared where it overlaps the
 * frame.  Ids count up from 1, are the tracker's, and never restart within
 * a stream, across runs and renegotiations.  A change of frame size (caps
 * renegotiation) resets the tracks: the tracker is made anew for the new
 * size (tracked positions mean nothing in it), its ids going on, and the
 * traffic measures close the old tracks.
 *
 * Output, in place on each buffer: one #GstVideoRegionOfInterestMeta of type
 * "track" per confirmed track, its box the vehicle's (the detections', or
 * for a designated target the template's square until a detection matches
 * it), clipped to the frame, its id the track's, with a "libtrack/track"
 * parameter structure (id, x, y: int, the centre; score: double, mean
 * absolute difference per pixel of the last match, 0..255, lower is
 * better; confidence: double, 0..1, higher is better, see below).
 * Upstream "vehicle" metas are kept, so that later elements see both the
 * detections and the tracks.  With #GstTemplateTrack:draw, the boxes, ids
 * and a short trail are drawn into the picture, and the count lines with
 * their counts, and in the top-left corner the vehicles in view, the total
 * and each line's counts.
 *
 * The confidence of a track is s * c: s = max(0, 1 - score / 32) (the
 * template matches within 32 grey levels a pixel on average) and c = d *
 * (1 - coast / (max-coast + 1)), d the confidence of the last detection
 * matched to it (1 if none ever was), coast the frames with detections
 * since then.
 *
 * #GstTemplateTrack:lines ("x1,y1,x2,y2;..." in frame pixels) are count
 * lines: each confirmed track whose centre crosses one is counted once per
 * direction, pos when it goes from the side where (B - A) x (P - A) < 0 to
 * the side where it is > 0 (A, B the line's ends, P the centre; a centre
 * on the line keeps its side: libtrack's lt-traffic.h has the rules).  A
 * malformed entry is skipped with a warning naming it, and so is a line of
 * zero length.  With #GstTemplateTrack:metres-per-pixel, each track's
 * speed (km/h, its displacement over its last 8 frames, timed by the
 * buffers' timestamps, or the frame rate without them) is known, and each
 * line keeps the mean speed of the tracks it counted.
 *
 * Outputs (their formats are defined in docs/formats.md):
 *
 * * with #GstTemplateTrack:post-messages, an element message
 *   "templatetrack" per frame: frame, pts, running-time, in-view, total,
 *   flow, tracks (id, centre, score, confidence, box, speed-kmh when
 *   known) and lines (pos, neg, kmh when known);
 * * on every buffer, an "LtTrafficMeta" GstCustomMeta (gstltmeta.h) with
 *   in-view, total, flow and lines, for trackpublish;
 * * #GstTemplateTrack:tracks-location, a MOTChallenge text file,
 *   `frame,id,left,top,width,height,confidence,-1,-1,-1`, the box in
 *   whole 0-based pixels (its edges rounded to the nearest pixel
 *   boundary): the whole vehicle's, beyond the frame where its edge cuts
 *   a vehicle seen whole before (the ROI metas carry it clipped);
 * * #GstTemplateTrack:stats-location, a CSV file, a row per frame:
 *   `frame,pts,in_view,total,flow_per_minute,od_N_N,...,od_W_W,unknown`,
 *   then `line1_pos,line1_neg,...` and `line1_kmh,...` per count line.
 *   od_O_D counts the ended tracks that entered by side O and left by
 *   side D; unknown those that started or ended farther than search-size
 *   / 2 from every edge (a vehicle found or lost inside the image).
 *
 * Both files are opened when the element starts (an unwritable path is an
 * error then), flushed at end of stream, and closed when it stops.  A
 * write that fails (a full disk) is one error naming the file and the
 * cause: during the stream it stops the stream, at the flush it takes the
 * place of the end of stream.
 *
 * Every frame is processed, late or not (#GstBaseTransform:qos is off by
 * default): a dropped frame would be a jump the search might not cover and
 * a hole in the files.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack draw=true tracks-location=tracks.txt stats-location=stats.csv lines="320,0,320,479" metres-per-pixel=0.05 ! videoconvert ! autovideosink
 * ]|
 */

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gst/video/navigation.h>

#include "gstltdraw.h"
#include "gstltfile.h"
#include "gstltmeta.h"
#include "gstltoutput.h"
#include "gstltroi.h"
#include "gsttemplatetrack.h"

GST_DEBUG_CATEGORY_STATIC (gst_template_track_debug);
#define GST_CAT_DEFAULT gst_template_track_debug

#define DEFAULT_ALPHA LT_DEFAULT_ALPHA
#define DEFAULT_MAX_SCORE 0.0
#define DEFAULT_TEMPLATE_SIZE 0
#define DEFAULT_SEARCH_SIZE 0
#define DEFAULT_MAX_TARGETS 64
#define DEFAULT_MODE GST_TEMPLATE_TRACK_MODE_BOTH
#define DEFAULT_SEARCH GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE
#define DEFAULT_TARGETS NULL
#define DEFAULT_DRAW FALSE
#define DEFAULT_TRACKS_LOCATION NULL
#define DEFAULT_STATS_LOCATION NULL
#define DEFAULT_POST_MESSAGES FALSE
/* One second at 30 fps: longer than a car takes to pass under a tree's
 * crown at traffic speed, far shorter than a stale track would stay. */
#define DEFAULT_EXPIRY 30
#define DEFAULT_MEMORY 150
#define DEFAULT_MIN_RELATIVE_SIZE 0.3
#define DEFAULT_CONFIRM_HITS 3
#define DEFAULT_CONFIRM_FRAMES 5
#define DEFAULT_SPARSE_DETECTIONS TRUE
#define DEFAULT_LINES NULL
#define DEFAULT_METRES_PER_PIXEL 0.0
#define MAX_METRES_PER_PIXEL 1000.0

#define MAX_TEMPLATE_SIZE 255
#define MAX_SEARCH_SIZE 65536
#define MAX_TARGETS 4096

enum
{
  PROP_0,
  PROP_ALPHA,
  PROP_MAX_SCORE,
  PROP_TEMPLATE_SIZE,
  PROP_SEARCH_SIZE,
  PROP_MAX_TARGETS,
  PROP_MODE,
  PROP_TARGETS,
  PROP_DRAW,
  PROP_TRACKS_LOCATION,
  PROP_STATS_LOCATION,
  PROP_POST_MESSAGES,
  PROP_EXPIRY,
  PROP_SEARCH_MODE,
  PROP_ROI,
  PROP_MAX_COAST,
  PROP_MEMORY,
  PROP_MIN_RELATIVE_SIZE,
  PROP_CONFIRM_HITS,
  PROP_CONFIRM_FRAMES,
  PROP_SPARSE_DETECTIONS,
  PROP_LINES,
  PROP_METRES_PER_PIXEL
};

enum
{
  SIGNAL_ADD_TARGET,
  SIGNAL_REMOVE_TARGET,
  SIGNAL_CLEAR_TARGETS,
  LAST_SIGNAL
};

static guint signals[LAST_SIGNAL];

/* A change of targets asked for by another thread, applied by the
 * streaming thread on the next frame (libtrack is not thread-safe). */
typedef enum
{
  OP_ADD,                       /* at (x, y), with the id already given out */
  OP_REMOVE,                    /* track id */
  OP_REMOVE_NEAREST,            /* the track nearest (x, y) */
  OP_CLEAR
} OpKind;

typedef struct
{
  OpKind kind;
  gint id;
  gint x, y;
} TargetOp;

/* A track's user data (lt_track.user) is its drawn trail, a GstLtTrail
 * allocated when the element first sees the track and freed when the
 * tracker ends it. */

struct _GstTemplateTrack
{
  GstVideoFilter parent;

  /* Properties, under the object lock. */
  gdouble alpha;
  gdouble max_score;
  gint template_size;
  gint search_size;
  gint max_targets;
  GstTemplateTrackMode mode;
  gchar *targets;
  gboolean targets_pending;     /* targets awaits the next frame */
  gboolean draw;
  gchar *tracks_location;
  gchar *stats_location;
  gboolean post_messages;
  guint expiry;                 /* max-coast; "expiry" is its old name */
  guint memory;
  gdouble min_relative_size;
  guint confirm_hits, confirm_frames;
  gboolean sparse_detections;
  GstTemplateTrackSearch search_mode;
  gchar *roi_text;
  gboolean roi_changed;         /* parsed by the streaming thread */
  gchar *lines_text;            /* parsed when the element starts */
  gdouble metres_per_pixel;     /* 0: none */

  /* Shared with application and sink threads, under the object lock. */
  GArray *pending;              /* TargetOp, applied on the next frame */
  GArray *active;               /* gint ids of the tracks of the last frame */
  gint width, height;           /* negotiated frame size, 0 before caps */
  gint next_id;                 /* while there is no tracker: the first id
                                 * of the next one (ids go on across
                                 * trackers) */

  /* Streaming state: the streaming thread, and start / stop / set_info,
   * which GstBaseTransform serialises with it. */
  GArray *ops;                  /* the pending ops taken for this frame */
  lt_tracker *tracker;
  lt_traffic *traffic;
  gint capacity;                /* max-targets when started */
  lt_track *tracks;             /* this frame's confirmed tracks */
  gdouble *speeds;              /* their speeds, km/h, NaN if unknown */
  gdouble traffic_scale;        /* metres per pixel given to traffic */
  GArray *dets;                 /* lt_tracker_detection: this frame's vehicles */
  GArray *low;                  /* lt_tracker_detection: its "vehicle-low"
                                 * boxes, second pass only */
  guint tracker_max_coast;
  guint tracker_memory;
  gdouble tracker_min_relative_size;
  lt_format format;             /* of the frames: GRAY8 for YUV's luma */
  gint n, search;               /* template and search size in force */
  gint fps_n, fps_d;
  guint64 frame_count;
  gdouble last_time;
  gdouble tracker_alpha, tracker_max_score;
  GstTemplateTrackSearch tracker_search;
  GstLtFile tracks_file, stats_file;
  lt_roi *roi;                  /* vehicles taken: centres inside */
};

#define VIDEO_CAPS \
  GST_LT_VIDEO_CAPS ("{ " GST_LT_RGB_FORMATS ", GRAY8, I420, NV12 }")

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS (VIDEO_CAPS));

#define gst_template_track_parent_class parent_class
G_DEFINE_TYPE (GstTemplateTrack, gst_template_track, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (templatetrack, "templatetrack",
    GST_RANK_NONE, GST_TYPE_TEMPLATE_TRACK,
    GST_DEBUG_CATEGORY_INIT (gst_template_track_debug, "templatetrack", 0,
        "template tracking"));

GType
gst_template_track_mode_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_TEMPLATE_TRACK_MODE_MANUAL,
        "Targets from clicks, signals and the targets property", "manual"},
    {GST_TEMPLATE_TRACK_MODE_AUTO,
        "Targets from upstream \"vehicle\" metadata", "auto"},
    {GST_TEMPLATE_TRACK_MODE_BOTH, "Both", "both"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstTemplateTrackMode", values);

    g_once_init_leave (&type, t);
  }
  return type;
}

GType
gst_template_track_search_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_TEMPLATE_TRACK_SEARCH_FULL,
        "Every patch of the search-size window (the paper)", "full"},
    {GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE,
          "A window a quarter as wide at the predicted place first, the "
          "full one when its match is not good enough", "predictive"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstTemplateTrackSearch", values);

    g_once_init_leave (&type, t);
  }
  return type;
}

static void
gst_template_track_init (GstTemplateTrack * self)
{
  self->alpha = DEFAULT_ALPHA;
  self->max_score = DEFAULT_MAX_SCORE;
  self->expiry = DEFAULT_EXPIRY;
  self->memory = DEFAULT_MEMORY;
  self->min_relative_size = DEFAULT_MIN_RELATIVE_SIZE;
  self->confirm_hits = DEFAULT_CONFIRM_HITS;
  self->confirm_frames = DEFAULT_CONFIRM_FRAMES;
  self->sparse_detections = DEFAULT_SPARSE_DETECTIONS;
  self->dets = g_array_new (FALSE, FALSE, sizeof (lt_tracker_detection));
  self->low = g_array_new (FALSE, FALSE, sizeof (lt_tracker_detection));
  self->search_mode = DEFAULT_SEARCH;
  self->template_size = DEFAULT_TEMPLATE_SIZE;
  self->search_size = DEFAULT_SEARCH_SIZE;
  self->max_targets = DEFAULT_MAX_TARGETS;
  self->mode = DEFAULT_MODE;
  self->targets = g_strdup (DEFAULT_TARGETS);
  self->draw = DEFAULT_DRAW;
  self->tracks_location = g_strdup (DEFAULT_TRACKS_LOCATION);
  self->stats_location = g_strdup (DEFAULT_STATS_LOCATION);
  self->post_messages = DEFAULT_POST_MESSAGES;
  self->pending = g_array_new (FALSE, FALSE, sizeof (TargetOp));
  self->ops = g_array_new (FALSE, FALSE, sizeof (TargetOp));
  self->active = g_array_new (FALSE, FALSE, sizeof (gint));
  self->next_id = 1;
  gst_base_transform_set_in_place (GST_BASE_TRANSFORM (self), TRUE);
  /* Tracking needs every frame: a dropped one is a jump the search may not
   * cover, and a hole in the tracks and statistics files. */
  gst_base_transform_set_qos_enabled (GST_BASE_TRANSFORM (self), FALSE);
}

static void
gst_template_track_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_ALPHA:
      self->alpha = g_value_get_double (value);
      break;
    case PROP_EXPIRY:
    case PROP_MAX_COAST:
      self->expiry = g_value_get_uint (value);
      break;
    case PROP_MEMORY:
      self->memory = g_value_get_uint (value);
      break;
    case PROP_MIN_RELATIVE_SIZE:
      self->min_relative_size = g_value_get_double (value);
      break;
    case PROP_CONFIRM_HITS:
      self->confirm_hits = g_value_get_uint (value);
      break;
    case PROP_CONFIRM_FRAMES:
      self->confirm_frames = g_value_get_uint (value);
      break;
    case PROP_SPARSE_DETECTIONS:
      self->sparse_detections = g_value_get_boolean (value);
      break;
    case PROP_SEARCH_MODE:
      self->search_mode = g_value_get_enum (value);
      break;
    case PROP_MAX_SCORE:
      self->max_score = g_value_get_double (value);
      break;
    case PROP_TEMPLATE_SIZE:
      self->template_size = g_value_get_int (value);
      break;
    case PROP_SEARCH_SIZE:
      self->search_size = g_value_get_int (value);
      break;
    case PROP_MAX_TARGETS:
      self->max_targets = g_value_get_int (value);
      break;
    case PROP_MODE:
      self->mode = g_value_get_enum (value);
      break;
    case PROP_TARGETS:
      g_free (self->targets);
      self->targets = g_value_dup_string (value);
      self->targets_pending = self->targets != NULL;
      break;
    case PROP_DRAW:
      self->draw = g_value_get_boolean (value);
      break;
    case PROP_TRACKS_LOCATION:
      g_free (self->tracks_location);
      self->tracks_location = g_value_dup_string (value);
      break;
    case PROP_STATS_LOCATION:
      g_free (self->stats_location);
      self->stats_location = g_value_dup_string (value);
      break;
    case PROP_POST_MESSAGES:
      self->post_messages = g_value_get_boolean (value);
      break;
    case PROP_ROI:
      g_free (self->roi_text);
      self->roi_text = g_value_dup_string (value);
      self->roi_changed = TRUE;
      break;
    case PROP_LINES:
      g_free (self->lines_text);
      self->lines_text = g_value_dup_string (value);
      break;
    case PROP_METRES_PER_PIXEL:
      /* GLib refuses values outside 0..1000 and NaN before this. */
      self->metres_per_pixel = g_value_get_double (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_template_track_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_ALPHA:
      g_value_set_double (value, self->alpha);
      break;
    case PROP_EXPIRY:
    case PROP_MAX_COAST:
      g_value_set_uint (value, self->expiry);
      break;
    case PROP_MEMORY:
      g_value_set_uint (value, self->memory);
      break;
    case PROP_MIN_RELATIVE_SIZE:
      g_value_set_double (value, self->min_relative_size);
      break;
    case PROP_CONFIRM_HITS:
      g_value_set_uint (value, self->confirm_hits);
      break;
    case PROP_CONFIRM_FRAMES:
      g_value_set_uint (value, self->confirm_frames);
      break;
    case PROP_SPARSE_DETECTIONS:
      g_value_set_boolean (value, self->sparse_detections);
      break;
    case PROP_SEARCH_MODE:
      g_value_set_enum (value, self->search_mode);
      break;
    case PROP_MAX_SCORE:
      g_value_set_double (value, self->max_score);
      break;
    case PROP_TEMPLATE_SIZE:
      g_value_set_int (value, self->template_size);
      break;
    case PROP_SEARCH_SIZE:
      g_value_set_int (value, self->search_size);
      break;
    case PROP_MAX_TARGETS:
      g_value_set_int (value, self->max_targets);
      break;
    case PROP_MODE:
      g_value_set_enum (value, self->mode);
      break;
    case PROP_TARGETS:
      g_value_set_string (value, self->targets);
      break;
    case PROP_DRAW:
      g_value_set_boolean (value, self->draw);
      break;
    case PROP_TRACKS_LOCATION:
      g_value_set_string (value, self->tracks_location);
      break;
    case PROP_STATS_LOCATION:
      g_value_set_string (value, self->stats_location);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, self->post_messages);
      break;
    case PROP_ROI:
      g_value_set_string (value, self->roi_text);
      break;
    case PROP_LINES:
      g_value_set_string (value, self->lines_text);
      break;
    case PROP_METRES_PER_PIXEL:
      g_value_set_double (value, self->metres_per_pixel);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

/* ---- targets asked for by other threads ---- */

static void
queue_op (GstTemplateTrack * self, OpKind kind, gint id, gint x, gint y)
{
  TargetOp op = { kind, id, x, y };

  g_array_append_val (self->pending, op);
}

/* A new id for a target asked for now and added on the next frame: the
 * tracker's, or before there is one, the element's counter, which the
 * next tracker starts after.  Called with the object lock held, under
 * which the tracker is made and freed. */
static gint
reserve_id (GstTemplateTrack * self)
{
  if (self->tracker)
    return lt_tracker_reserve_id (self->tracker);
  return self->next_id < G_MAXINT ? self->next_id++ : -1;
}

/* Called with the object lock held. */
static gboolean
point_in_frame (GstTemplateTrack * self, gint x, gint y)
{
  if (x < 0 || y < 0)
    return FALSE;
  /* Before caps the size is unknown: the streaming thread checks then. */
  return self->width == 0 || (x < self->width && y < self->height);
}

static gint
gst_template_track_add_target (GstTemplateTrack * self, gint x, gint y)
{
  gint id;

  GST_OBJECT_LOCK (self);
  if (self->mode == GST_TEMPLATE_TRACK_MODE_AUTO) {
    GST_OBJECT_UNLOCK (self);
    GST_WARNING_OBJECT (self, "add-target (%d, %d) refused: mode is auto", x,
        y);
    return -1;
  }
  if (!point_in_frame (self, x, y)) {
    GST_OBJECT_UNLOCK (self);
    GST_WARNING_OBJECT (self, "add-target (%d, %d) refused: outside the "
        "frame", x, y);
    return -1;
  }
  id = reserve_id (self);
  if (id < 0) {
    GST_OBJECT_UNLOCK (self);
    GST_WARNING_OBJECT (self, "add-target (%d, %d) refused: ids exhausted",
        x, y);
    return -1;
  }
  queue_op (self, OP_ADD, id, x, y);
  GST_OBJECT_UNLOCK (self);
  GST_DEBUG_OBJECT (self, "target %d at (%d, %d) queued", id, x, y);
  return id;
}

static gboolean
gst_template_track_remove_target (GstTemplateTrack * self, gint id)
{
  gboolean found = FALSE;
  guint i;

  GST_OBJECT_LOCK (self);
  /* A target not yet added is simply dropped from the queue. */
  for (i = 0; i < self->pending->len; i++) {
    TargetOp *op = &g_array_index (self->pending, TargetOp, i);

    if (op->kind == OP_ADD && op->id == id) {
      g_array_remove_index (self->pending, i);
      found = TRUE;
      break;
    }
  }
  for (i = 0; !found && i < self->active->len; i++)
    if (g_array_index (self->active, gint, i) == id) {
      queue_op (self, OP_REMOVE, id, 0, 0);
      found = TRUE;
    }
  GST_OBJECT_UNLOCK (self);
  return found;
}

static void
gst_template_track_clear_targets (GstTemplateTrack * self)
{
  GST_OBJECT_LOCK (self);
  g_array_set_size (self->pending, 0);
  queue_op (self, OP_CLEAR, 0, 0, 0);
  GST_OBJECT_UNLOCK (self);
}

static gboolean
gst_template_track_src_event (GstBaseTransform * trans, GstEvent * event)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (trans);
  gint button;
  gdouble fx, fy;

  /* Sink coordinates are continuous: pixel i spans [i, i + 1).  A point
   * that is NaN or beyond gint is in no frame, and converting it would be
   * undefined: ignored. */
  if (GST_EVENT_TYPE (event) == GST_EVENT_NAVIGATION &&
      gst_navigation_event_get_type (event) ==
      GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS &&
      gst_navigation_event_parse_mouse_button_event (event, &button, &fx,
          &fy) && floor (fx) >= G_MININT && floor (fx) <= G_MAXINT &&
      floor (fy) >= G_MININT && floor (fy) <= G_MAXINT) {
    gint x = (gint) floor (fx), y = (gint) floor (fy);

    GST_OBJECT_LOCK (self);
    if (button == 1 && self->mode != GST_TEMPLATE_TRACK_MODE_AUTO &&
        point_in_frame (self, x, y)) {
      gint id = reserve_id (self);

      if (id > 0)
        queue_op (self, OP_ADD, id, x, y);
      GST_DEBUG_OBJECT (self, "click: target %d at (%d, %d) queued", id, x,
          y);
    } else if (button == 3) {
      queue_op (self, OP_REMOVE_NEAREST, 0, x, y);
      GST_DEBUG_OBJECT (self, "click: removal near (%d, %d) queued", x, y);
    }
    GST_OBJECT_UNLOCK (self);
  }
  /* Passed on: other elements may want the pointer too. */
  return GST_BASE_TRANSFORM_CLASS (parent_class)->src_event (trans, event);
}

/* ---- the tracker's side ---- */

static void
on_track_end (const lt_track * track, lt_end_reason reason, void *user_data)
{
  GstTemplateTrack *self = user_data;

  GST_DEBUG_OBJECT (self, "track %d ended at (%d, %d): %s", track->id,
      track->x, track->y, lt_end_reason_name (reason));
  g_free (track->user);
}

/* Adds a designated target at (x, y) of img with the given id (0: the
 * next one).  Returns the id, or a negative lt_error. */
static gint
add_target (GstTemplateTrack * self, const lt_image * img, gint x, gint y,
    gint id)
{
  id = lt_tracker_add_target (self->tracker, img, x, y, id, NULL);
  if (id > 0)
    GST_DEBUG_OBJECT (self, "track %d added at (%d, %d)", id, x, y);
  return id;
}

static void
add_manual_target (GstTemplateTrack * self, const lt_image * img, gint x,
    gint y, gint id)
{
  if (add_target (self, img, x, y, id) < 0)
    GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
        ("Could not add a target at (%d, %d): %s.", x, y, lt_last_error ()),
        (NULL));
}

/* The targets property, item by item (lt_targets_next): a malformed item
 * is a warning that quotes it, and the others are still added. */
static void
add_targets_from_string (GstTemplateTrack * self, const lt_image * img,
    const gchar * str)
{
  lt_target_item item;
  gsize pos = 0;
  gint ret;

  while ((ret = lt_targets_next (str, &pos, &item)) != 0) {
    if (ret < 0) {
      GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
          ("Ignoring \"%.*s\" in the targets property: each target is x,y "
              "in pixels, targets are separated by ';'.",
              (gint) MIN (item.length, G_MAXINT), str + item.start), (NULL));
      continue;
    }
    add_manual_target (self, img, item.x, item.y, 0);
  }
}

static void
apply_ops (GstTemplateTrack * self, const lt_image * img)
{
  guint i;

  for (i = 0; i < self->ops->len; i++) {
    const TargetOp *op = &g_array_index (self->ops, TargetOp, i);
    gint tid;

    switch (op->kind) {
      case OP_ADD:
        add_manual_target (self, img, op->x, op->y, op->id);
        break;
      case OP_REMOVE:
        lt_tracker_remove (self->tracker, op->id);
        break;
      case OP_REMOVE_NEAREST:
        tid = lt_tracker_find_nearest (self->tracker, op->x, op->y, -1);
        if (tid > 0)
          lt_tracker_remove (self->tracker, tid);
        break;
      case OP_CLEAR:
        lt_tracker_clear (self->tracker);
        break;
    }
  }
  g_array_set_size (self->ops, 0);
}

/* Tracking by detection (lt_tracker_associate): the vehicles assigned to
 * the tracks, new tentative tracks, tracks no longer detected ended. */
static void
associate_vehicles (GstTemplateTrack * self, const lt_image * img)
{
  lt_assoc_stats st;

  if (lt_tracker_associate_split (self->tracker, img,
          (const lt_tracker_detection *) (gpointer) self->dets->data,
          (gint) self->dets->len,
          (const lt_tracker_detection *) (gpointer) self->low->data,
          (gint) self->low->len, &st) < 0) {
    GST_WARNING_OBJECT (self, "lt_tracker_associate: %s", lt_last_error ());
    return;
  }
  GST_LOG_OBJECT (self, "%u vehicles and %u low: %d matched, %d on the "
      "second pass, %d started, %d ended, %d dropped", self->dets->len,
      self->low->len, st.matched, st.matched_low, st.started, st.ended,
      st.dropped);
}

/* ---- output ---- */

static void
post_tracks (GstTemplateTrack * self, GstClockTime pts, gint count,
    const lt_traffic_stats * st)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (self);
  GstStructure *s = gst_lt_tracks_message (self->frame_count, pts,
      gst_segment_to_running_time (&trans->segment, GST_FORMAT_TIME, pts),
      self->tracks, self->speeds, count, st, self->traffic);

  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
}

/* The frame's time in seconds for the traffic measures, never going back
 * (after a seek the counts go on from where they were). */
static gdouble
frame_time (GstTemplateTrack * self, GstClockTime pts)
{
  gdouble t;

  if (GST_CLOCK_TIME_IS_VALID (pts))
    t = (gdouble) pts / GST_SECOND;
  else if (self->fps_n > 0)
    t = (gdouble) (self->frame_count - 1) * self->fps_d / self->fps_n;
  else
    t = self->last_time;
  if (t < self->last_time)
    t = self->last_time;
  self->last_time = t;
  return t;
}

/* The confirmed tracks' metas, with their speeds, and the frame's traffic
 * meta with the lines' counts. */
static void
add_metas (GstTemplateTrack * self, GstBuffer * buffer, gint count,
    const lt_traffic_stats * st)
{
  GValue lines = G_VALUE_INIT;
  gint i;

  for (i = 0; i < count; i++) {
    const lt_track *t = &self->tracks[i];
    GstVideoRegionOfInterestMeta *roi;
    gint left, top, w, h;
    gdouble kmh;

    gst_lt_box_pixels (&t->box, &left, &top, &w, &h);
    roi = gst_lt_add_track_meta (buffer, t->id, t->x, t->y, left, top, w, h,
        t->score, t->confidence);
    self->speeds[i] = (gdouble) NAN;
    if (lt_traffic_get_speed (self->traffic, t->id, &kmh) == 1) {
      self->speeds[i] = kmh;
      gst_structure_set (gst_video_region_of_interest_meta_get_param (roi,
              GST_LT_TRACK_PARAMS), GST_LT_TRACK_SPEED, G_TYPE_DOUBLE, kmh,
          NULL);
    }
  }
  gst_lt_lines_value (self->traffic, &lines);
  gst_lt_add_traffic_meta (buffer, st->in_view, st->total,
      st->flow_per_minute, &lines);
}

/* The lines property, item by item (lt_traffic_lines_next): a malformed
 * item or a line libtrack refuses (zero length) is a warning that quotes
 * it, and the others are still counted. */
static void
add_lines (GstTemplateTrack * self, const gchar * str)
{
  lt_traffic_line_item item;
  gsize pos = 0;
  gint ret;

  while (str && (ret = lt_traffic_lines_next (str, &pos, &item)) != 0) {
    gint len = (gint) MIN (item.length, G_MAXINT);

    if (ret < 0)
      GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
          ("Ignoring \"%.*s\" in the lines property: each line is "
              "x1,y1,x2,y2 in pixels, lines are separated by ';'.", len,
              str + item.start), (NULL));
    else if (lt_traffic_add_line (self->traffic, item.x1, item.y1, item.x2,
            item.y2) < 0)
      GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
          ("Ignoring the line \"%.*s\": %s.", len, str + item.start,
              lt_last_error ()), (NULL));
  }
}

/* A failed write is an error (posted once), and the stream stops. */
static GstFlowReturn
check_files (GstTemplateTrack * self)
{
  if (!gst_lt_file_check (&self->tracks_file, GST_ELEMENT (self)) ||
      !gst_lt_file_check (&self->stats_file, GST_ELEMENT (self)))
    return GST_FLOW_ERROR;
  return GST_FLOW_OK;
}

static GstFlowReturn
gst_template_track_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (filter);
  GstBuffer *buffer = frame->buffer;
  GstClockTime pts = GST_BUFFER_PTS (buffer);
  gdouble alpha, max_score;
  GstTemplateTrackMode mode;
  GstTemplateTrackSearch search;
  gboolean draw, post;
  gchar *targets = NULL;
  lt_traffic_stats st;
  lt_image img;
  guint max_coast, memory;
  gdouble min_size;
  gboolean sparse;
  GArray *swap;
  gint count, all, i, ret;
  gchar *roi_text = NULL;
  gboolean roi_changed;
  gdouble scale;

  GST_OBJECT_LOCK (self);
  scale = self->metres_per_pixel;
  roi_changed = self->roi_changed;
  if (roi_changed)
    roi_text = g_strdup (self->roi_text);
  self->roi_changed = FALSE;
  alpha = self->alpha;
  max_score = self->max_score;
  max_coast = MIN (self->expiry, 1000000);
  memory = MIN (self->memory, 1000000);
  min_size = self->min_relative_size;
  sparse = self->sparse_detections;
  search = self->search_mode;
  mode = self->mode;
  draw = self->draw;
  post = self->post_messages;
  if (self->targets_pending) {
    targets = g_strdup (self->targets);
    self->targets_pending = FALSE;
  }
  /* Take the queued ops; the emptied array takes new ones. */
  swap = self->ops;
  self->ops = self->pending;
  self->pending = swap;
  GST_OBJECT_UNLOCK (self);

  /* GRAY8, the luma plane of I420 / NV12, or packed RGB, in place: the
   * tracker takes the luma of RGB where it searches. */
  gst_lt_image_from_frame (&img, frame, self->format);

  if (alpha != self->tracker_alpha) {
    lt_tracker_set_alpha (self->tracker, alpha);
    self->tracker_alpha = alpha;
  }
  if (search != self->tracker_search) {
    lt_tracker_set_search_mode (self->tracker, search ==
        GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE ? LT_SEARCH_PREDICTIVE :
        LT_SEARCH_FULL);
    self->tracker_search = search;
  }
  if (max_score != self->tracker_max_score) {
    lt_tracker_set_max_score (self->tracker, max_score);
    self->tracker_max_score = max_score;
  }
  if (scale != self->traffic_scale &&
      lt_traffic_set_scale (self->traffic, scale) == LT_OK)
    self->traffic_scale = scale;
  if (max_coast != self->tracker_max_coast) {
    lt_tracker_set_max_coast (self->tracker, (gint) max_coast);
    self->tracker_max_coast = max_coast;
  }
  if (memory != self->tracker_memory) {
    lt_tracker_set_memory (self->tracker, (gint) memory);
    self->tracker_memory = memory;
  }
  if (min_size != self->tracker_min_relative_size) {
    lt_tracker_set_min_relative_size (self->tracker, min_size);
    self->tracker_min_relative_size = min_size;
  }

  /* Existing tracks move into this frame first, so that new targets are
   * checked against where the tracks are now. */
  ret = lt_tracker_update (self->tracker, &img);
  if (ret < 0) {
    g_free (targets);
    g_free (roi_text);
    GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
        ("lt_tracker_update: %s", lt_last_error ()));
    return GST_FLOW_ERROR;
  }
  self->frame_count++;

  if (targets) {
    if (mode != GST_TEMPLATE_TRACK_MODE_AUTO)
      add_targets_from_string (self, &img, targets);
    else
      GST_INFO_OBJECT (self, "mode is auto: targets \"%s\" ignored", targets);
    g_free (targets);
  }
  apply_ops (self, &img);
  if (roi_changed) {
    if (!self->roi && lt_roi_new (&self->roi) < 0)
      GST_WARNING_OBJECT (self, "lt_roi_new: %s", lt_last_error ());
    if (self->roi)
      gst_lt_roi_parse (GST_ELEMENT (self), self->roi, roi_text);
    g_free (roi_text);
  }
  /* Only frames with vehicles carry the detector's verdict, unless
   * sparse-detections is off (vehicleextract's every frame). */
  if (mode != GST_TEMPLATE_TRACK_MODE_MANUAL &&
      (gst_lt_vehicle_detections (buffer, self->roi, self->width,
              self->height, self->dets, self->low,
              GST_ELEMENT (self)) || !sparse))
    associate_vehicles (self, &img);

  /* Only confirmed tracks are reported, drawn and counted. */
  all = lt_tracker_count (self->tracker);
  for (i = 0, count = 0; i < all; i++) {
    lt_track *t = &self->tracks[count];

    lt_tracker_get (self->tracker, i, t);
    if (t->state != LT_TRACK_CONFIRMED)
      continue;
    if (!t->user) {
      t->user = g_new0 (GstLtTrail, 1);
      lt_tracker_set_user (self->tracker, t->id, t->user);
    }
    gst_lt_trail_push (t->user, t->x, t->y);
    count++;
  }

  if (lt_traffic_update (self->traffic, (int64_t) self->frame_count,
          frame_time (self, pts), img.width, img.height, self->tracks,
          count) < 0)
    GST_WARNING_OBJECT (self, "lt_traffic_update: %s", lt_last_error ());
  lt_traffic_get_stats (self->traffic, &st);
  add_metas (self, buffer, count, &st);

  if (self->tracks_file.f)
    gst_lt_write_mot (&self->tracks_file, self->frame_count, self->tracks,
        count);
  if (self->stats_file.f)
    gst_lt_write_stats_row (&self->stats_file, self->frame_count, pts, &st,
        self->traffic);
  if (draw) {
    for (i = 0; i < count; i++) {
      const lt_track *t = &self->tracks[i];
      gint left, top, w, h;

      gst_lt_box_pixels (&t->box, &left, &top, &w, &h);
      gst_lt_draw_track (frame, t->id, left, top, w, h, t->user);
    }
    gst_lt_draw_counts (frame, st.in_view, st.total, self->traffic);
  }
  if (post)
    post_tracks (self, pts, count, &st);

  GST_OBJECT_LOCK (self);
  g_array_set_size (self->active, count);
  for (i = 0; i < count; i++)
    g_array_index (self->active, gint, i) = self->tracks[i].id;
  GST_OBJECT_UNLOCK (self);

  GST_LOG_OBJECT (self, "frame %" G_GUINT64_FORMAT ": %d tracks",
      self->frame_count, count);
  return check_files (self);
}

/* ---- negotiation and life cycle ---- */

static gboolean
make_tracker (GstTemplateTrack * self, gint width, gint height)
{
  lt_tracker_config cfg;
  lt_tracker *tr;

  lt_tracker_config_init (&cfg, width, height);
  GST_OBJECT_LOCK (self);
  cfg.template_size = self->template_size;
  cfg.search_size = self->search_size;
  cfg.alpha = self->alpha;
  cfg.max_score = self->max_score;
  cfg.search_mode = self->search_mode == GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE ?
      LT_SEARCH_PREDICTIVE : LT_SEARCH_FULL;
  cfg.max_coast = (gint) MIN (self->expiry, 1000000);
  cfg.memory = (gint) MIN (self->memory, 1000000);
  cfg.min_relative_size = self->min_relative_size;
  cfg.confirm_hits = (gint) MIN (self->confirm_hits, 1000);
  cfg.confirm_frames = (gint) MIN (self->confirm_frames, 1000);
  cfg.capacity = self->capacity;
  /* Ids go on from the last tracker's, and from those handed out
   * before this one existed. */
  cfg.first_id = self->next_id;
  if (lt_tracker_new (&cfg, &tr) < 0) {
    GST_OBJECT_UNLOCK (self);
    GST_ELEMENT_ERROR (self, LIBRARY, SETTINGS,
        ("Could not set up tracking for %dx%d video: %s. Check the "
            "template-size, search-size, alpha, confirm-hits and "
            "confirm-frames properties.", width, height, lt_last_error ()),
        (NULL));
    return FALSE;
  }
  self->tracker = tr;
  GST_OBJECT_UNLOCK (self);
  lt_tracker_set_end_callback (self->tracker, on_track_end, self);
  lt_tracker_get_config (self->tracker, &cfg);
  self->n = cfg.template_size;
  self->search = cfg.search_size;
  self->tracker_alpha = cfg.alpha;
  self->tracker_max_score = cfg.max_score;
  self->tracker_search = cfg.search_mode == LT_SEARCH_PREDICTIVE ?
      GST_TEMPLATE_TRACK_SEARCH_PREDICTIVE : GST_TEMPLATE_TRACK_SEARCH_FULL;
  self->tracker_max_coast = (guint) cfg.max_coast;
  self->tracker_memory = (guint) cfg.memory;
  self->tracker_min_relative_size = cfg.min_relative_size;
  GST_DEBUG_OBJECT (self, "tracker for %dx%d: template %d, search %d, "
      "%d targets", width, height, self->n, self->search, cfg.capacity);
  return TRUE;
}

/* Ends every track (their user data freed by the end callback) and frees
 * the tracker, keeping where its ids had got to. */
static void
free_tracker (GstTemplateTrack * self)
{
  lt_tracker *tr;

  if (!self->tracker)
    return;
  lt_tracker_clear (self->tracker);
  GST_OBJECT_LOCK (self);
  tr = self->tracker;
  self->next_id = lt_tracker_next_id (tr);
  self->tracker = NULL;
  GST_OBJECT_UNLOCK (self);
  lt_tracker_free (tr);
}

/* Only frames the template fits in (lt_tracker_frame_limits), so that a
 * smaller one is refused at negotiation. */
static GstCaps *
gst_template_track_transform_caps (GstBaseTransform * trans,
    GstPadDirection direction, GstCaps * caps, GstCaps * filter)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (trans);
  gint w0 = 1, w1 = 65536, h0 = 1, h1 = 65536;
  lt_tracker_config cfg;

  (void) direction;
  lt_tracker_config_init (&cfg, 0, 0);
  GST_OBJECT_LOCK (self);
  cfg.template_size = self->template_size;
  GST_OBJECT_UNLOCK (self);
  lt_tracker_frame_limits (&cfg, &w0, &w1, &h0, &h1);
  return gst_lt_caps_limit_size (caps, filter, w0, w1, h0, h1);
}

static gboolean
gst_template_track_set_info (GstVideoFilter * filter, GstCaps * incaps,
    GstVideoInfo * in_info, GstCaps * outcaps, GstVideoInfo * out_info)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (filter);
  gint width = GST_VIDEO_INFO_WIDTH (in_info);
  gint height = GST_VIDEO_INFO_HEIGHT (in_info);
  lt_tracker_config cur;

  (void) incaps;
  (void) outcaps;
  (void) out_info;

  /* The YUV formats map to their luma plane. */
  if (!gst_lt_format_from_video (GST_VIDEO_INFO_FORMAT (in_info),
          &self->format))
    self->format = LT_FORMAT_GRAY8;

  /* Positions mean nothing in a frame of another size: the tracks end
   * (and are counted as ended by the traffic measures), and a tracker for
   * the new size takes over.  A new format of the same size keeps them. */
  if (self->tracker) {
    lt_tracker_get_config (self->tracker, &cur);
    if (cur.width != width || cur.height != height) {
      GST_INFO_OBJECT (self, "frame size %dx%d -> %dx%d: tracks reset",
          cur.width, cur.height, width, height);
      free_tracker (self);
      lt_traffic_flush (self->traffic);
    }
  }
  if (!self->tracker && !make_tracker (self, width, height))
    return FALSE;
  /* A vehicle that left between two frames was at most a frame's motion,
   * search / 2, from the edge it left by; a track found or lost farther
   * inside has no known side. */
  lt_traffic_set_edge_margin (self->traffic, MIN (self->search / 2, 65536));

  self->fps_n = GST_VIDEO_INFO_FPS_N (in_info);
  self->fps_d = GST_VIDEO_INFO_FPS_D (in_info);

  GST_OBJECT_LOCK (self);
  self->width = width;
  self->height = height;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_template_track_stop (GstBaseTransform * trans)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (trans);

  /* A file that cannot be written to the end is an error on the bus, but
   * the stop itself succeeds: a FALSE here fails the pads' deactivation
   * (GstBaseTransform ANDs it in), the bin gives up the state change
   * here, the elements upstream stay PAUSED with their streaming threads
   * parked, and the pipeline never reaches NULL. */
  gst_lt_file_close (&self->tracks_file, GST_ELEMENT (self));
  gst_lt_file_close (&self->stats_file, GST_ELEMENT (self));
  gst_lt_file_clear (&self->tracks_file);
  gst_lt_file_clear (&self->stats_file);
  free_tracker (self);
  lt_traffic_free (self->traffic);
  self->traffic = NULL;
  g_clear_pointer (&self->tracks, g_free);
  g_clear_pointer (&self->speeds, g_free);
  self->capacity = 0;

  GST_OBJECT_LOCK (self);
  g_array_set_size (self->pending, 0);
  g_array_set_size (self->active, 0);
  self->width = self->height = 0;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_template_track_start (GstBaseTransform * trans)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (trans);
  lt_traffic_config tcfg;
  gchar *tracks_path, *stats_path, *lines;
  gboolean opened;

  GST_OBJECT_LOCK (self);
  self->capacity = self->max_targets;
  lines = g_strdup (self->lines_text);
  tracks_path = g_strdup (self->tracks_location);
  stats_path = g_strdup (self->stats_location);
  self->targets_pending = self->targets != NULL;
  self->roi_changed = TRUE;
  GST_OBJECT_UNLOCK (self);

  opened = (!tracks_path || !*tracks_path ||
      gst_lt_file_open (&self->tracks_file, GST_ELEMENT (self), tracks_path))
      && (!stats_path || !*stats_path ||
      gst_lt_file_open (&self->stats_file, GST_ELEMENT (self), stats_path));
  g_free (tracks_path);
  g_free (stats_path);
  if (!opened)
    goto fail;

  lt_traffic_config_init (&tcfg);
  tcfg.capacity = self->capacity;
  if (lt_traffic_new (&tcfg, &self->traffic) < 0) {
    GST_ELEMENT_ERROR (self, LIBRARY, INIT, (NULL),
        ("lt_traffic_new: %s", lt_last_error ()));
    goto fail;
  }
  add_lines (self, lines);
  g_clear_pointer (&lines, g_free);
  self->traffic_scale = 0.0;
  if (self->stats_file.f)
    gst_lt_write_stats_header (&self->stats_file,
        lt_traffic_line_count (self->traffic));
  self->tracks = g_new0 (lt_track, self->capacity);
  self->speeds = g_new0 (gdouble, self->capacity);
  self->frame_count = 0;
  self->last_time = 0;
  return TRUE;

fail:
  g_free (lines);
  gst_template_track_stop (trans);
  return FALSE;
}

static gboolean
gst_template_track_sink_event (GstBaseTransform * trans, GstEvent * event)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (trans);

  /* Whoever reads the files after end of stream finds them complete; if
   * they cannot be, the error takes the place of the end of stream (as in
   * filesink). */
  if (GST_EVENT_TYPE (event) == GST_EVENT_EOS) {
    gst_lt_file_flush (&self->tracks_file);
    gst_lt_file_flush (&self->stats_file);
    if (check_files (self) != GST_FLOW_OK) {
      gst_event_unref (event);
      return FALSE;
    }
  }
  return GST_BASE_TRANSFORM_CLASS (parent_class)->sink_event (trans, event);
}

static void
gst_template_track_finalize (GObject * object)
{
  GstTemplateTrack *self = GST_TEMPLATE_TRACK (object);

  free_tracker (self);
  lt_traffic_free (self->traffic);
  gst_lt_file_clear (&self->tracks_file);
  gst_lt_file_clear (&self->stats_file);
  g_free (self->tracks);
  g_free (self->speeds);
  g_free (self->lines_text);
  g_array_unref (self->dets);
  g_array_unref (self->low);
  g_free (self->targets);
  g_free (self->tracks_location);
  g_free (self->stats_location);
  g_free (self->roi_text);
  lt_roi_free (self->roi);
  g_array_unref (self->pending);
  g_array_unref (self->ops);
  g_array_unref (self->active);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
gst_template_track_class_init (GstTemplateTrackClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);
  const GParamFlags rw = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS;

  gobject_class->set_property = gst_template_track_set_property;
  gobject_class->get_property = gst_template_track_get_property;
  gobject_class->finalize = gst_template_track_finalize;

  g_object_class_install_property (gobject_class, PROP_ALPHA,
      g_param_spec_double ("alpha", "Alpha",
          "Template update rate a: T(k+1) = a Match(k) + (1 - a) T(k) "
          "(0 = never update)", 0.0, 1.0, DEFAULT_ALPHA,
          rw | GST_PARAM_MUTABLE_PLAYING | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_EXPIRY,
      g_param_spec_uint ("expiry", "Expiry",
          "The old name of max-coast: setting either sets both",
          0, G_MAXINT, DEFAULT_EXPIRY, rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MAX_COAST,
      g_param_spec_uint ("max-coast", "Maximum coast",
          "Frames with detections a confirmed track that no detection "
          "matches may coast on the template search and its velocity "
          "before it ends (0 = it ends on the first such frame); "
          "designated targets never end this way (above 1000000: "
          "1000000)", 0, G_MAXINT, DEFAULT_EXPIRY,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MEMORY,
      g_param_spec_uint ("memory", "Memory",
          "Frames a confirmed track that leaves the view at a pixel a frame "
          "or slower, or as the scene moves (a parked or queued vehicle the "
          "drifting view cuts), is remembered, unreported, moved with the "
          "scene: a vehicle detected where that puts it takes its id back "
          "(0 = never; above 1000000: 1000000)", 0, G_MAXINT,
          DEFAULT_MEMORY, rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MIN_RELATIVE_SIZE,
      g_param_spec_double ("min-relative-size", "Minimum relative size",
          "A vehicle meta wholly in view whose longer side is less than "
          "this share of the scene's usual vehicle's (the lower median of "
          "two or more confirmed tracks, by their whole size where known, "
          "else by their part in view) starts no "
          "track: "
          "seen from above, a person or a sign beside the vehicles "
          "(0 = any size)", 0.0, 1.0, DEFAULT_MIN_RELATIVE_SIZE,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_CONFIRM_HITS,
      g_param_spec_uint ("confirm-hits", "Confirmation hits",
          "k: a track started by a detection is reported, drawn and "
          "counted once detected in k of its first confirm-frames frames "
          "with detections; read when the frame size is negotiated",
          1, 1000, DEFAULT_CONFIRM_HITS, rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_CONFIRM_FRAMES,
      g_param_spec_uint ("confirm-frames", "Confirmation frames",
          "m: see confirm-hits (at least confirm-hits); a tentative track "
          "that can no longer be confirmed ends; read when the frame size "
          "is negotiated", 1, 1000, DEFAULT_CONFIRM_FRAMES,
          rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_SPARSE_DETECTIONS,
      g_param_spec_boolean ("sparse-detections", "Sparse detections",
          "TRUE: a frame without any \"vehicle\" meta was not looked "
          "at (a detector running every few frames) and is only tracked by "
          "the template search; FALSE: every frame carries the detector's "
          "verdict (as from vehicleextract), so a frame without vehicles "
          "makes the tracks coast", DEFAULT_SPARSE_DETECTIONS,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MAX_SCORE,
      g_param_spec_double ("max-score", "Maximum score",
          "Drop a track whose mean absolute difference per pixel exceeds "
          "this (0 = never)", 0.0, 255.0, DEFAULT_MAX_SCORE,
          rw | GST_PARAM_MUTABLE_PLAYING | GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_TEMPLATE_SIZE,
      g_param_spec_int ("template-size", "Template size",
          "Side N_t of the square template in pixels (0 = libtrack's "
          "default: 16 x round(width / 640), at least 16, at most the "
          "frame's smaller side); read when the frame size is negotiated, "
          "which refuses frames smaller than it", 0, MAX_TEMPLATE_SIZE,
          DEFAULT_TEMPLATE_SIZE,
          rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_SEARCH_SIZE,
      g_param_spec_int ("search-size", "Search size",
          "Side N_search of the square search window in pixels (0 = width "
          "/ 10); read when the frame size is negotiated",
          0, MAX_SEARCH_SIZE, DEFAULT_SEARCH_SIZE,
          rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_MAX_TARGETS,
      g_param_spec_int ("max-targets", "Maximum targets",
          "Most targets tracked at once; read when the element starts",
          1, MAX_TARGETS, DEFAULT_MAX_TARGETS, rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_MODE,
      g_param_spec_enum ("mode", "Mode",
          "Where targets come from: a person or application (clicks, "
          "signals, targets), upstream \"vehicle\" metadata, or both",
          GST_TYPE_TEMPLATE_TRACK_MODE, DEFAULT_MODE,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SEARCH_MODE,
      g_param_spec_enum ("search-mode", "Search mode",
          "full: every patch of the search-size window, as in the paper; "
          "predictive: first a window a quarter as wide at the place the "
          "last displacement predicts, kept when its best match lies inside "
          "it and is close to the target's recent ones (steady motion "
          "costs a sixteenth), else the full window; it applies to targets "
          "no detection follows (designated ones)",
          GST_TYPE_TEMPLATE_TRACK_SEARCH, DEFAULT_SEARCH,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_TARGETS,
      g_param_spec_string ("targets", "Targets",
          "Targets to add on the first frame (or the next one, if set while "
          "playing), \"x,y;x,y;...\" in pixels; a malformed entry is "
          "skipped with a warning",
          DEFAULT_TARGETS, rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_DRAW,
      g_param_spec_boolean ("draw", "Draw",
          "Draw each track's box, id and recent trail into the picture, and "
          "the count lines with their counts and a block of the counts",
          DEFAULT_DRAW, rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_TRACKS_LOCATION,
      g_param_spec_string ("tracks-location", "Tracks location",
          "File to write the tracks to, in MOTChallenge text format "
          "(frame,id,left,top,width,height,score,-1,-1,-1; NULL = none)",
          DEFAULT_TRACKS_LOCATION, rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_STATS_LOCATION,
      g_param_spec_string ("stats-location", "Statistics location",
          "CSV file to write the traffic measures of every frame to (in "
          "view, total, flow per minute, origin-destination counts; NULL = "
          "none)", DEFAULT_STATS_LOCATION, rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post a \"templatetrack\" element message on the bus for every "
          "frame, listing the tracks", DEFAULT_POST_MESSAGES,
          rw | GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_LINES,
      g_param_spec_string ("lines", "Count lines",
          "Lines that count the tracks crossing them, \"x1,y1,x2,y2;...\" "
          "in frame pixels, each way (pos: from the side where (B-A)x(P-A) "
          "< 0 to > 0); a malformed entry or a zero-length line is skipped "
          "with a warning; read when the element starts", DEFAULT_LINES,
          rw | GST_PARAM_MUTABLE_READY));
  g_object_class_install_property (gobject_class, PROP_METRES_PER_PIXEL,
      g_param_spec_double ("metres-per-pixel", "Metres per pixel",
          "Ground distance of one pixel, for the tracks' speeds in km/h "
          "(0 = unknown: no speeds)", 0.0, MAX_METRES_PER_PIXEL,
          DEFAULT_METRES_PER_PIXEL, rw | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE));
  g_object_class_install_property (gobject_class, PROP_ROI,
      g_param_spec_string ("roi", "Regions of interest", GST_LT_ROI_BLURB
          " (upstream vehicle metadata only; targets from clicks, signals "
          "and the targets property are not restricted)", NULL,
          rw | GST_PARAM_MUTABLE_PLAYING));

  /**
   * GstTemplateTrack::add-target:
   * @templatetrack: the element
   * @x: column, pixels
   * @y: row, pixels
   *
   * Adds a target centred on (x, y) of the next frame (of the first one,
   * if called before the element starts).  Any thread may call it.
   *
   * Returns: the new track's id, or -1 if the point is outside the frame
   * or the mode is auto.
   */
  signals[SIGNAL_ADD_TARGET] = g_signal_new_class_handler ("add-target",
      G_TYPE_FROM_CLASS (klass), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_template_track_add_target), NULL, NULL, NULL,
      G_TYPE_INT, 2, G_TYPE_INT, G_TYPE_INT);
  /**
   * GstTemplateTrack::remove-target:
   * @templatetrack: the element
   * @id: a track id
   *
   * Removes a track on the next frame.
   *
   * Returns: whether the id was active or waiting to be added.
   */
  signals[SIGNAL_REMOVE_TARGET] = g_signal_new_class_handler ("remove-target",
      G_TYPE_FROM_CLASS (klass), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_template_track_remove_target), NULL, NULL, NULL,
      G_TYPE_BOOLEAN, 1, G_TYPE_INT);
  /**
   * GstTemplateTrack::clear-targets:
   * @templatetrack: the element
   *
   * Removes every track, and the targets waiting to be added, on the next
   * frame.
   */
  signals[SIGNAL_CLEAR_TARGETS] = g_signal_new_class_handler ("clear-targets",
      G_TYPE_FROM_CLASS (klass), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_template_track_clear_targets), NULL, NULL, NULL,
      G_TYPE_NONE, 0);

  gst_element_class_set_static_metadata (element_class,
      "Template tracker", "Filter/Analyzer/Video",
      "Tracks targets by exhaustive SAD template matching, attaches them as "
      "\"track\" region-of-interest metadata and counts traffic (libtrack)",
      "libtrack developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->transform_caps =
      GST_DEBUG_FUNCPTR (gst_template_track_transform_caps);
  trans_class->start = GST_DEBUG_FUNCPTR (gst_template_track_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_template_track_stop);
  trans_class->src_event = GST_DEBUG_FUNCPTR (gst_template_track_src_event);
  trans_class->sink_event = GST_DEBUG_FUNCPTR (gst_template_track_sink_event);
  filter_class->set_info = GST_DEBUG_FUNCPTR (gst_template_track_set_info);
  filter_class->transform_frame_ip =
      GST_DEBUG_FUNCPTR (gst_template_track_transform_frame_ip);

  gst_type_mark_as_plugin_api (GST_TYPE_TEMPLATE_TRACK_MODE, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_TEMPLATE_TRACK_SEARCH, 0);
}
