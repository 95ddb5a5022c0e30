/* libtrack plugin: the pantiltsink element (GObject glue around libtrack's
 * pan-tilt law, lt_pantilt, and its servo controllers, lt_servo; the law,
 * the pulse mapping and the protocols all live in libtrack). */

/**
 * SECTION:element-pantiltsink
 * @title: pantiltsink
 *
 * Keeps one tracked target near the centre of the picture by pointing the
 * camera, as Kontitsis and Valavanis do from a small drone: when the target
 * lies more than #GstPanTiltSink:deadband pixels from the image centre on
 * an axis, the camera steps #GstPanTiltSink:step degrees towards it on that
 * axis (both axes may step at once), within the pan and tilt limits.  The
 * centre of a W x H frame is ((W - 1) / 2, (H - 1) / 2); pan > 0 turns
 * right and tilt > 0 down, so that a target right of or below the centre
 * increases the angle; (0, 0) is home, where each servo gets its neutral
 * pulse.
 *
 * The targets are the "track" #GstVideoRegionOfInterestMeta of each buffer,
 * as an upstream templatetrack attaches them: the id and the tracked centre
 * (x, y) from its "libtrack/track" parameter structure, or, for a "track"
 * meta without one, the meta's id and the centre of its box; a track with
 * a negative id is ignored.  Only the
 * metadata and the frame size of the caps are read, never the pixels, so
 * any raw video format will do.  The track followed is:
 *
 * * #GstPanTiltSink:target-id -1 (the default): the oldest track in the
 *   frame, which is the one with the smallest id (templatetrack counts ids
 *   up from 1 and never reuses one), so the camera stays with a target
 *   until it is lost, then takes the oldest of the others;
 * * #GstPanTiltSink:target-id N: the track with id N; in a frame without
 *   it (not tracked yet, or lost) the oldest track is followed instead, as
 *   with -1, and track N again whenever it is in the frame.
 *
 * A frame with no track leaves the camera where it is.
 *
 * The angle of a servo becomes a pulse width with libtrack's mapping:
 * neutral + angle x us-per-degree microseconds (minus, with the invert
 * flag, for a servo mounted the other way round), rounded to a quarter of a
 * microsecond (halves away from neutral) and limited to min-pulse ..
 * max-pulse; the angles are limited in the same way, so the angles reported
 * are those the servos reach.  With the defaults (1500 us neutral, 10 us
 * per degree, 1000..2000 us) a 5 degree step is 50 us, and the pulses
 * reach +-50 degrees, so the default limits (pan +-50, tilt +-45) are
 * within them.  A limit the pulse range cannot reach (pan-max 90 with the
 * default pulses) is cut to what it reaches, and said in one warning when
 * the element starts, which names the property and the reachable limit.
 *
 * A command, the pan and tilt targets together, is sent only when the law
 * moved the camera, so there is at most one per frame.  When the element
 * starts it sends the home position once, so that the camera and the law
 * agree on where the camera points; when it stops it returns home first if
 * #GstPanTiltSink:home-on-stop is set.
 *
 * #GstPanTiltSink:device names the controller: `usb` (the first Pololu
 * Maestro that libusb finds, by its native USB vendor requests; no
 * interface is claimed, so its serial ports stay usable), `usb:SERIAL` (the
 * Maestro with that USB serial number), `maestro:/dev/ttyACM0[@BAUD]` (a
 * Maestro's compact serial protocol), `ssc32:/dev/ttyUSB0[@BAUD]` (a
 * Lynxmotion SSC-32's text protocol, 9600 baud unless given) or `dry-run`
 * (nothing is sent; with #GstPanTiltSink:log-location, a rehearsal).
 * The device opens when the element starts: if there is none, the element
 * fails with an error that says what was looked for.
 *
 * A device lost while playing (a cable pulled, a controller without power)
 * posts a warning on the bus and the pipeline keeps running: buffers are
 * accepted, the law holds still, and the element tries to reconnect at
 * most once a second of running time (of the wall clock for buffers
 * without timestamps).  When the device is back, an info message says so
 * and the current position is sent at once (a controller that lost power
 * has forgotten it; libtrack re-sends the speed and acceleration).  The
 * loss shows when a command fails, so a camera that is still is found
 * lost at its next move.
 *
 * #GstPanTiltSink:log-location writes a CSV file with one row per command
 * sent, after the header
 * `frame,event,target_id,err_x,err_y,pan,tilt,pan_us,tilt_us,result`:
 *
 * * `frame`: the frame's number, counted from 1 since the element started
 *   (0 for the command sent at start, the last frame for the one at stop);
 * * `event`: `start` (home, at start), `track` (the law moved),
 *   `reconnect` (the position re-sent on the first frame after a
 *   reconnection, moved by the law if it moved) or `stop` (home, at stop);
 * * `target_id`, `err_x`, `err_y`: the track followed and its error from
 *   the image centre in pixels (target - centre, one decimal), empty when
 *   there is none;
 * * `pan`, `tilt`: the angles in degrees (three decimals);
 * * `pan_us`, `tilt_us`: the pulses sent, in microseconds with two decimals
 *   (the controller gets quarter-microseconds; an SSC-32 rounds them to
 *   whole microseconds);
 * * `result`: 0 if the controller took the command, else libtrack's
 *   negative error code (-12: the device was lost).
 *
 * Each row is flushed as it is written.  The file is opened when the
 * element starts (an unwritable path is an error then) and closed when it
 * stops.  A row that cannot be written (a full disk) is one error naming
 * the file and the cause, which fails the start or stops the stream.
 *
 * #GstBaseSink:sync is off by default: a command goes out as soon as the
 * frame's tracks are known, not when the frame would be shown.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 num-buffers=250 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack ! pantiltsink device=dry-run log-location=pantilt.csv
 * ]|
 */

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gst/video/video.h>
#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>

#include "gstltfile.h"
#include "gstltmeta.h"
#include "gstpantiltsink.h"

GST_DEBUG_CATEGORY_STATIC (gst_pan_tilt_sink_debug);
#define GST_CAT_DEFAULT gst_pan_tilt_sink_debug

/* The law's and the servos' defaults are libtrack's (lt_pantilt_config_init,
 * lt_pantilt_servo_init); the element test checks that they agree. */
#define DEFAULT_DEVICE "usb"
#define DEFAULT_TARGET_ID -1
#define DEFAULT_PAN_CHANNEL 0
#define DEFAULT_TILT_CHANNEL 1
#define DEFAULT_DEADBAND 0.0
#define DEFAULT_STEP LT_DEFAULT_PANTILT_STEP
#define DEFAULT_PAN_MIN (-LT_DEFAULT_PANTILT_PAN_LIMIT)
#define DEFAULT_PAN_MAX LT_DEFAULT_PANTILT_PAN_LIMIT
#define DEFAULT_TILT_MIN (-LT_DEFAULT_PANTILT_TILT_LIMIT)
#define DEFAULT_TILT_MAX LT_DEFAULT_PANTILT_TILT_LIMIT
#define DEFAULT_MIN_PULSE LT_DEFAULT_PANTILT_SERVO_MIN_US
#define DEFAULT_MAX_PULSE LT_DEFAULT_PANTILT_SERVO_MAX_US
#define DEFAULT_NEUTRAL LT_DEFAULT_PANTILT_SERVO_NEUTRAL_US
#define DEFAULT_US_PER_DEGREE LT_DEFAULT_PANTILT_SERVO_US_PER_DEGREE
#define DEFAULT_INVERT FALSE
#define DEFAULT_SPEED -1
#define DEFAULT_ACCELERATION -1
#define DEFAULT_HOME_ON_STOP TRUE
#define DEFAULT_LOG_LOCATION NULL

#define MIN_STEP 0.01
#define MAX_DEADBAND 65536.0
#define MIN_US_PER_DEGREE 0.01
#define MAX_US_PER_DEGREE 1000.0

/* How often a lost device is looked for: each attempt may scan the USB
 * bus, and a person plugging a cable back in does not notice a second. */
#define RECONNECT_INTERVAL GST_SECOND

#define LOG_HEADER \
  "frame,event,target_id,err_x,err_y,pan,tilt,pan_us,tilt_us,result\n"

enum
{
  PROP_0,
  PROP_DEVICE,
  PROP_TARGET_ID,
  PROP_PAN_CHANNEL,
  PROP_TILT_CHANNEL,
  PROP_DEADBAND,
  PROP_STEP,
  PROP_PAN_MIN,
  PROP_PAN_MAX,
  PROP_TILT_MIN,
  PROP_TILT_MAX,
  PROP_SPEED,
  PROP_ACCELERATION,
  PROP_HOME_ON_STOP,
  PROP_LOG_LOCATION,
  /* The servo properties, SERVO_N_FIELDS for pan then as many for tilt,
   * in the order of ServoField. */
  PROP_PAN_SERVO,
  PROP_TILT_SERVO = PROP_PAN_SERVO + 5
};

typedef enum
{
  SERVO_MIN_PULSE,
  SERVO_MAX_PULSE,
  SERVO_NEUTRAL,
  SERVO_US_PER_DEGREE,
  SERVO_INVERT,
  SERVO_N_FIELDS
} ServoField;

G_STATIC_ASSERT (PROP_TILT_SERVO - PROP_PAN_SERVO == SERVO_N_FIELDS);

typedef enum
{
  AXIS_PAN,
  AXIS_TILT
} Axis;

/* One servo's mapping as the properties give it. */
typedef struct
{
  gint min_pulse, max_pulse, neutral;
  gdouble us_per_degree;
  gboolean invert;
} ServoProps;

struct _GstPanTiltSink
{
  GstBaseSink parent;

  /* Properties, under the object lock. */
  gchar *device;
  gint target_id;
  gint channel[2];              /* by Axis */
  gdouble deadband;
  gdouble step;
  gdouble pan_min, pan_max, tilt_min, tilt_max;
  ServoProps servo_props[2];    /* by Axis */
  gint speed, acceleration;
  gboolean home_on_stop;
  gchar *log_location;

  /* Streaming state: start, stop, set_caps and render, which GstBaseSink
   * serialises. */
  lt_servo *servo;
  lt_pantilt *pantilt;
  gint channels[2];             /* pan, tilt: as lt_servo_set_targets takes
                                   them */
  gint width, height;           /* negotiated frame size, 0 before caps */
  gdouble default_deadband;     /* libtrack's for this frame size */
  gdouble deadband_in_force, step_in_force;
  guint64 frame;
  gint followed;                /* the id followed last, -1 if none yet */
  GstClockTime last_attempt;    /* when the device was last looked for */
  gboolean attempt_on_wall_clock;       /* ... in wall-clock time */
  gboolean io_failing;          /* the last command failed with an I/O
                                   error (warned once per run of them) */
  GstLtFile log;
};

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS ("video/x-raw"));

#define gst_pan_tilt_sink_parent_class parent_class
G_DEFINE_TYPE (GstPanTiltSink, gst_pan_tilt_sink, GST_TYPE_BASE_SINK);
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (pantiltsink, "pantiltsink",
    GST_RANK_NONE, GST_TYPE_PAN_TILT_SINK,
    GST_DEBUG_CATEGORY_INIT (gst_pan_tilt_sink_debug, "pantiltsink", 0,
        "pan-tilt head control"));

static void
gst_pan_tilt_sink_init (GstPanTiltSink * self)
{
  gint a;

  self->device = g_strdup (DEFAULT_DEVICE);
  self->target_id = DEFAULT_TARGET_ID;
  self->channel[AXIS_PAN] = DEFAULT_PAN_CHANNEL;
  self->channel[AXIS_TILT] = DEFAULT_TILT_CHANNEL;
  self->deadband = DEFAULT_DEADBAND;
  self->step = DEFAULT_STEP;
  self->pan_min = DEFAULT_PAN_MIN;
  self->pan_max = DEFAULT_PAN_MAX;
  self->tilt_min = DEFAULT_TILT_MIN;
  self->tilt_max = DEFAULT_TILT_MAX;
  for (a = AXIS_PAN; a <= AXIS_TILT; a++) {
    self->servo_props[a].min_pulse = DEFAULT_MIN_PULSE;
    self->servo_props[a].max_pulse = DEFAULT_MAX_PULSE;
    self->servo_props[a].neutral = DEFAULT_NEUTRAL;
    self->servo_props[a].us_per_degree = DEFAULT_US_PER_DEGREE;
    self->servo_props[a].invert = DEFAULT_INVERT;
  }
  self->speed = DEFAULT_SPEED;
  self->acceleration = DEFAULT_ACCELERATION;
  self->home_on_stop = DEFAULT_HOME_ON_STOP;
  self->log_location = g_strdup (DEFAULT_LOG_LOCATION);
  self->followed = -1;
  /* A control loop wants the command as soon as the tracks are known. */
  gst_base_sink_set_sync (GST_BASE_SINK (self), FALSE);
}

static void
set_servo_prop (ServoProps * s, ServoField field, const GValue * value)
{
  switch (field) {
    case SERVO_MIN_PULSE:
      s->min_pulse = g_value_get_int (value);
      break;
    case SERVO_MAX_PULSE:
      s->max_pulse = g_value_get_int (value);
      break;
    case SERVO_NEUTRAL:
      s->neutral = g_value_get_int (value);
      break;
    case SERVO_US_PER_DEGREE:
      s->us_per_degree = g_value_get_double (value);
      break;
    case SERVO_INVERT:
      s->invert = g_value_get_boolean (value);
      break;
    case SERVO_N_FIELDS:
      break;
  }
}

static void
get_servo_prop (const ServoProps * s, ServoField field, GValue * value)
{
  switch (field) {
    case SERVO_MIN_PULSE:
      g_value_set_int (value, s->min_pulse);
      break;
    case SERVO_MAX_PULSE:
      g_value_set_int (value, s->max_pulse);
      break;
    case SERVO_NEUTRAL:
      g_value_set_int (value, s->neutral);
      break;
    case SERVO_US_PER_DEGREE:
      g_value_set_double (value, s->us_per_degree);
      break;
    case SERVO_INVERT:
      g_value_set_boolean (value, s->invert);
      break;
    case SERVO_N_FIELDS:
      break;
  }
}

static gboolean
is_servo_prop (guint prop_id)
{
  return prop_id >= PROP_PAN_SERVO &&
      prop_id < PROP_TILT_SERVO + SERVO_N_FIELDS;
}

static void
gst_pan_tilt_sink_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (object);

  GST_OBJECT_LOCK (self);
  if (is_servo_prop (prop_id)) {
    guint i = prop_id - PROP_PAN_SERVO;

    set_servo_prop (&self->servo_props[i / SERVO_N_FIELDS],
        (ServoField) (i % SERVO_N_FIELDS), value);
    GST_OBJECT_UNLOCK (self);
    return;
  }
  switch (prop_id) {
    case PROP_DEVICE:
      g_free (self->device);
      self->device = g_value_dup_string (value);
      break;
    case PROP_TARGET_ID:
      self->target_id = g_value_get_int (value);
      break;
    case PROP_PAN_CHANNEL:
      self->channel[AXIS_PAN] = g_value_get_int (value);
      break;
    case PROP_TILT_CHANNEL:
      self->channel[AXIS_TILT] = g_value_get_int (value);
      break;
    case PROP_DEADBAND:
      self->deadband = g_value_get_double (value);
      break;
    case PROP_STEP:
      self->step = g_value_get_double (value);
      break;
    case PROP_PAN_MIN:
      self->pan_min = g_value_get_double (value);
      break;
    case PROP_PAN_MAX:
      self->pan_max = g_value_get_double (value);
      break;
    case PROP_TILT_MIN:
      self->tilt_min = g_value_get_double (value);
      break;
    case PROP_TILT_MAX:
      self->tilt_max = g_value_get_double (value);
      break;
    case PROP_SPEED:
      self->speed = g_value_get_int (value);
      break;
    case PROP_ACCELERATION:
      self->acceleration = g_value_get_int (value);
      break;
    case PROP_HOME_ON_STOP:
      self->home_on_stop = g_value_get_boolean (value);
      break;
    case PROP_LOG_LOCATION:
      g_free (self->log_location);
      self->log_location = g_value_dup_string (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_pan_tilt_sink_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (object);

  GST_OBJECT_LOCK (self);
  if (is_servo_prop (prop_id)) {
    guint i = prop_id - PROP_PAN_SERVO;

    get_servo_prop (&self->servo_props[i / SERVO_N_FIELDS],
        (ServoField) (i % SERVO_N_FIELDS), value);
    GST_OBJECT_UNLOCK (self);
    return;
  }
  switch (prop_id) {
    case PROP_DEVICE:
      g_value_set_string (value, self->device);
      break;
    case PROP_TARGET_ID:
      g_value_set_int (value, self->target_id);
      break;
    case PROP_PAN_CHANNEL:
      g_value_set_int (value, self->channel[AXIS_PAN]);
      break;
    case PROP_TILT_CHANNEL:
      g_value_set_int (value, self->channel[AXIS_TILT]);
      break;
    case PROP_DEADBAND:
      g_value_set_double (value, self->deadband);
      break;
    case PROP_STEP:
      g_value_set_double (value, self->step);
      break;
    case PROP_PAN_MIN:
      g_value_set_double (value, self->pan_min);
      break;
    case PROP_PAN_MAX:
      g_value_set_double (value, self->pan_max);
      break;
    case PROP_TILT_MIN:
      g_value_set_double (value, self->tilt_min);
      break;
    case PROP_TILT_MAX:
      g_value_set_double (value, self->tilt_max);
      break;
    case PROP_SPEED:
      g_value_set_int (value, self->speed);
      break;
    case PROP_ACCELERATION:
      g_value_set_int (value, self->acceleration);
      break;
    case PROP_HOME_ON_STOP:
      g_value_set_boolean (value, self->home_on_stop);
      break;
    case PROP_LOG_LOCATION:
      g_value_set_string (value, self->log_location);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

/* ---- the log ---- */

/* A pulse in quarter-microseconds as microseconds with two decimals,
 * exactly. */
static void
format_pulse (gchar * buf, gsize size, gint qus)
{
  g_snprintf (buf, size, "%d.%02d", qus / 4, qus % 4 * 25);
}

/* One row; id < 0 leaves the target's columns empty. */
static void
log_command (GstPanTiltSink * self, const gchar * event, gint id,
    const lt_pantilt_command * cmd, int result)
{
  gchar ex[G_ASCII_DTOSTR_BUF_SIZE] = "", ey[G_ASCII_DTOSTR_BUF_SIZE] = "";
  gchar pan[G_ASCII_DTOSTR_BUF_SIZE], tilt[G_ASCII_DTOSTR_BUF_SIZE];
  gchar pan_us[16], tilt_us[16], sid[16] = "";

  if (!self->log.f)
    return;
  if (id >= 0) {
    g_snprintf (sid, sizeof sid, "%d", id);
    g_ascii_formatd (ex, sizeof ex, "%.1f", cmd->err_x);
    g_ascii_formatd (ey, sizeof ey, "%.1f", cmd->err_y);
  }
  g_ascii_formatd (pan, sizeof pan, "%.3f", cmd->pan);
  g_ascii_formatd (tilt, sizeof tilt, "%.3f", cmd->tilt);
  format_pulse (pan_us, sizeof pan_us, cmd->pan_qus);
  format_pulse (tilt_us, sizeof tilt_us, cmd->tilt_qus);
  gst_lt_file_printf (&self->log,
      "%" G_GUINT64_FORMAT ",%s,%s,%s,%s,%s,%s,%s,%s,%d\n", self->frame,
      event, sid, ex, ey, pan, tilt, pan_us, tilt_us, result);
  /* A few rows a second at most; whoever watches the file sees them. */
  gst_lt_file_flush (&self->log);
}

/* The text of libtrack's last error without the function name in front,
 * for messages a person reads. */
static const gchar *
lt_reason (void)
{
  const gchar *msg = lt_last_error ();
  const gchar *colon = strstr (msg, ": ");

  if (g_str_has_prefix (msg, "lt_") && colon)
    return colon + 2;
  return msg;
}

/* Sends cmd's pulses to the pan and tilt channels and logs it. */
static int
send_command (GstPanTiltSink * self, const gchar * event, gint id,
    const lt_pantilt_command * cmd)
{
  gint targets[2] = { cmd->pan_qus, cmd->tilt_qus };
  int ret;

  ret = lt_servo_set_targets (self->servo, 2, self->channels, targets);
  GST_LOG_OBJECT (self, "frame %" G_GUINT64_FORMAT " %s: pan %g (%d qus), "
      "tilt %g (%d qus): %d", self->frame, event, cmd->pan, cmd->pan_qus,
      cmd->tilt, cmd->tilt_qus, ret);
  log_command (self, event, id, cmd, ret);
  return ret;
}

/* ---- choosing the track ---- */

/* The track with id want if the buffer has it, else the oldest (smallest
 * id); FALSE if there is no track at all. */
static gboolean
choose_track (GstBuffer * buffer, gint want, gint * id, gdouble * x,
    gdouble * y)
{
  gpointer state = NULL;
  GstMeta *meta;
  gboolean found = FALSE;

  while ((meta = gst_buffer_iterate_meta_filtered (buffer, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *roi = (GstVideoRegionOfInterestMeta *) meta;
    gint tid, tx, ty;
    gdouble score, cx, cy;

    if (!gst_lt_meta_is (roi, GST_LT_ROI_TRACK))
      continue;
    if (gst_lt_track_meta_get (roi, &tid, &tx, &ty, &score)) {
      cx = tx;
      cy = ty;
    } else {
      tid = roi->id;
      cx = roi->x + ((gdouble) roi->w - 1) / 2.0;
      cy = roi->y + ((gdouble) roi->h - 1) / 2.0;
    }
    /* Ids are >= 0 (templatetrack counts them from 1); a negative one is
     * no track of a tracker, and -1 means "none" in the log. */
    if (tid < 0)
      continue;
    if (!found || tid < *id || (want >= 0 && tid == want)) {
      *id = tid;
      *x = cx;
      *y = cy;
      found = TRUE;
      if (want >= 0 && tid == want)
        break;
    }
  }
  return found;
}

/* ---- losing and finding the device ---- */

/* The buffer's running time, or the wall clock's if it has none. */
static GstClockTime
now (GstPanTiltSink * self, GstBuffer * buffer, gboolean * wall_clock)
{
  GstBaseSink *bsink = GST_BASE_SINK (self);
  GstClockTime t = GST_CLOCK_TIME_NONE;

  if (GST_BUFFER_PTS_IS_VALID (buffer)) {
    GST_OBJECT_LOCK (bsink);
    if (bsink->segment.format == GST_FORMAT_TIME)
      t = gst_segment_to_running_time (&bsink->segment, GST_FORMAT_TIME,
          GST_BUFFER_PTS (buffer));
    GST_OBJECT_UNLOCK (bsink);
  }
  *wall_clock = !GST_CLOCK_TIME_IS_VALID (t);
  if (*wall_clock)
    t = (GstClockTime) g_get_monotonic_time () * GST_USECOND;
  return t;
}

static void
mark_attempt (GstPanTiltSink * self, GstBuffer * buffer)
{
  self->last_attempt = now (self, buffer, &self->attempt_on_wall_clock);
}

/* Whether a second has passed since the device was last looked for (or
 * time went back, after a seek, or changed clocks); if so, now is the new
 * last attempt. */
static gboolean
reconnect_due (GstPanTiltSink * self, GstBuffer * buffer)
{
  gboolean wall;
  GstClockTime t = now (self, buffer, &wall);

  if (wall == self->attempt_on_wall_clock && t >= self->last_attempt &&
      t - self->last_attempt < RECONNECT_INTERVAL)
    return FALSE;
  self->last_attempt = t;
  self->attempt_on_wall_clock = wall;
  return TRUE;
}

/* What a failed command means for the stream: never an error, since the
 * pipeline keeps running without the camera moving. */
static void
command_failed (GstPanTiltSink * self, GstBuffer * buffer, int ret)
{
  if (ret == LT_ERROR_NO_DEVICE) {
    GST_ELEMENT_WARNING (self, RESOURCE, WRITE,
        ("Lost the servo controller %s: %s. The camera holds still; "
            "reconnecting once a second.", lt_servo_name (self->servo),
            lt_reason ()), ("lt_servo_set_targets: %s", lt_last_error ()));
    mark_attempt (self, buffer);
    self->io_failing = FALSE;
    return;
  }
  /* A timeout or a refused request: the device is still there and the
   * next command may pass.  One warning per run of failures. */
  if (!self->io_failing)
    GST_ELEMENT_WARNING (self, RESOURCE, WRITE,
        ("Could not send a command to the servo controller %s: %s.",
            lt_servo_name (self->servo), lt_reason ()),
        ("lt_servo_set_targets: %s", lt_last_error ()));
  self->io_failing = TRUE;
}

/* ---- streaming ---- */

static GstFlowReturn
gst_pan_tilt_sink_render (GstBaseSink * bsink, GstBuffer * buffer)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (bsink);
  lt_pantilt_command cmd;
  gboolean reconnected = FALSE, have;
  gdouble deadband, step, x = 0, y = 0;
  gint want, id = -1, moved = 0, ret;

  if (self->width == 0)
    return GST_FLOW_NOT_NEGOTIATED;
  GST_OBJECT_LOCK (self);
  want = self->target_id;
  deadband = self->deadband > 0.0 ? self->deadband : self->default_deadband;
  step = self->step;
  GST_OBJECT_UNLOCK (self);
  self->frame++;

  /* Both are within libtrack's ranges, by the properties' ranges. */
  if (deadband != self->deadband_in_force &&
      lt_pantilt_set_deadband (self->pantilt, deadband) == 0)
    self->deadband_in_force = deadband;
  if (step != self->step_in_force &&
      lt_pantilt_set_step (self->pantilt, step) == 0)
    self->step_in_force = step;

  if (!lt_servo_connected (self->servo)) {
    if (!reconnect_due (self, buffer))
      return GST_FLOW_OK;
    if (lt_servo_reopen (self->servo) < 0) {
      GST_DEBUG_OBJECT (self, "still no device: %s", lt_last_error ());
      return GST_FLOW_OK;
    }
    GST_ELEMENT_INFO (self, RESOURCE, WRITE,
        ("Reconnected to the servo controller %s.",
            lt_servo_name (self->servo)), (NULL));
    reconnected = TRUE;
  }

  have = choose_track (buffer, want, &id, &x, &y);
  if (have) {
    if (id != self->followed)
      GST_INFO_OBJECT (self, "following track %d (target-id %d)", id, want);
    self->followed = id;
    /* A foreign producer's box may reach past the frame. */
    x = CLAMP (x, 0.0, (gdouble) self->width - 1);
    y = CLAMP (y, 0.0, (gdouble) self->height - 1);
    moved = lt_pantilt_update (self->pantilt, self->width, self->height, x,
        y, &cmd);
    if (moved < 0) {
      GST_WARNING_OBJECT (self, "%s", lt_last_error ());
      return GST_FLOW_OK;
    }
  } else {
    lt_pantilt_get_command (self->pantilt, &cmd);
    id = -1;
  }
  if (!moved && !reconnected)
    return GST_FLOW_OK;

  ret = send_command (self, reconnected ? "reconnect" : "track", id, &cmd);
  if (ret < 0)
    command_failed (self, buffer, ret);
  else
    self->io_failing = FALSE;
  /* A log that cannot be written is an error, as in templatetrack. */
  if (!gst_lt_file_check (&self->log, GST_ELEMENT (self)))
    return GST_FLOW_ERROR;
  return GST_FLOW_OK;
}

static gboolean
gst_pan_tilt_sink_set_caps (GstBaseSink * bsink, GstCaps * caps)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (bsink);
  lt_pantilt_config cfg;
  GstVideoInfo info;

  if (!gst_video_info_from_caps (&info, caps) ||
      GST_VIDEO_INFO_WIDTH (&info) < 1 || GST_VIDEO_INFO_HEIGHT (&info) < 1 ||
      GST_VIDEO_INFO_WIDTH (&info) > 65536 ||
      GST_VIDEO_INFO_HEIGHT (&info) > 65536) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION, (NULL),
        ("cannot take caps %" GST_PTR_FORMAT ": need a width and height "
            "of 1..65536", caps));
    return FALSE;
  }
  self->width = GST_VIDEO_INFO_WIDTH (&info);
  self->height = GST_VIDEO_INFO_HEIGHT (&info);
  /* Only the default dead band depends on the size; the angles carry over
   * a change of size. */
  lt_pantilt_config_init (&cfg, self->width, self->height);
  self->default_deadband = cfg.deadband;
  GST_DEBUG_OBJECT (self, "%dx%d, default dead band %g", self->width,
      self->height, cfg.deadband);
  return TRUE;
}

/* ---- life cycle ---- */

static void
pantilt_servo_from_props (lt_pantilt_servo * map, const ServoProps * p)
{
  lt_pantilt_servo_init (map);
  map->min_us = p->min_pulse;
  map->max_us = p->max_pulse;
  map->neutral_us = p->neutral;
  map->us_per_degree = p->us_per_degree;
  map->direction = p->invert ? -1 : 1;
}

/* The device for a start: opened, its channels and pulse range checked,
 * its speed and acceleration set. */
static gboolean
open_device (GstPanTiltSink * self, const gchar * device,
    const lt_pantilt_config * cfg, gint speed, gint accel)
{
  static const gchar *const axis_name[2] = { "pan", "tilt" };
  const lt_pantilt_servo *map[2] = { &cfg->pan_servo, &cfg->tilt_servo };
  gint channels, tmin, tmax, a;
  int ret;

  ret = lt_servo_open (device, NULL, &self->servo);
  if (ret == LT_ERROR_NO_DEVICE) {
    GST_ELEMENT_ERROR (self, RESOURCE, NOT_FOUND,
        ("No servo controller for device \"%s\": %s.", device, lt_reason ()),
        ("%s", lt_last_error ()));
    return FALSE;
  }
  if (ret < 0) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Could not use device \"%s\": %s.", device, lt_reason ()),
        ("%s", lt_last_error ()));
    return FALSE;
  }
  GST_INFO_OBJECT (self, "device \"%s\": %s", device,
      lt_servo_name (self->servo));

  channels = lt_servo_channels (self->servo);
  lt_servo_target_range (self->servo, &tmin, &tmax);
  for (a = AXIS_PAN; a <= AXIS_TILT; a++) {
    if (self->channels[a] >= channels) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("%s-channel %d is not a channel of %s, which has channels 0..%d.",
              axis_name[a], self->channels[a], lt_servo_name (self->servo),
              channels - 1), (NULL));
      return FALSE;
    }
    /* Refused here rather than at the first command that reaches them. */
    if ((gint64) map[a]->min_us * 4 < tmin ||
        (gint64) map[a]->max_us * 4 > tmax) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("%s-min-pulse..%s-max-pulse (%d..%d us) is outside what %s "
              "accepts (%d..%d us).", axis_name[a], axis_name[a],
              map[a]->min_us, map[a]->max_us, lt_servo_name (self->servo),
              (tmin + 3) / 4, tmax / 4), (NULL));
      return FALSE;
    }
    if ((speed >= 0 &&
            lt_servo_set_speed (self->servo, self->channels[a], speed) < 0) ||
        (accel >= 0 &&
            lt_servo_set_accel (self->servo, self->channels[a], accel) < 0)) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("Could not set the %s servo's speed or acceleration on %s: %s.",
              axis_name[a], lt_servo_name (self->servo), lt_reason ()),
          ("%s", lt_last_error ()));
      return FALSE;
    }
  }
  return TRUE;
}

/* A limit the servo's pulse range cannot reach is cut to what it reaches
 * (lt_pantilt_get_limits): said once, when the element starts, in one
 * warning for all of them. */
static void
warn_unreachable_limits (GstPanTiltSink * self, const lt_pantilt_config * cfg)
{
  static const gchar *const axis_name[2] = { "pan", "tilt" };
  const lt_pantilt_servo *map[2] = { &cfg->pan_servo, &cfg->tilt_servo };
  lt_pantilt_limits lim;
  gdouble want[2][2], got[2][2];
  GString *msg;
  gint a, end;

  if (lt_pantilt_get_limits (self->pantilt, &lim) < 0)
    return;
  want[AXIS_PAN][0] = cfg->pan_min;
  want[AXIS_PAN][1] = cfg->pan_max;
  want[AXIS_TILT][0] = cfg->tilt_min;
  want[AXIS_TILT][1] = cfg->tilt_max;
  got[AXIS_PAN][0] = lim.pan_min;
  got[AXIS_PAN][1] = lim.pan_max;
  got[AXIS_TILT][0] = lim.tilt_min;
  got[AXIS_TILT][1] = lim.tilt_max;
  msg = g_string_new (NULL);
  for (a = AXIS_PAN; a <= AXIS_TILT; a++)
    for (end = 0; end < 2; end++) {
      /* A margin for the rounding of the division in libtrack. */
      if (fabs (got[a][end] - want[a][end]) <= 1e-9)
        continue;
      g_string_append_printf (msg, "%s%s-%s %g degrees is out of reach of "
          "the %s servo's pulse range (%d..%d us, neutral %d us, %g us per "
          "degree): the reachable %s-%s is %g degrees.", msg->len ? " " : "",
          axis_name[a], end ? "max" : "min", want[a][end], axis_name[a],
          map[a]->min_us, map[a]->max_us, map[a]->neutral_us,
          map[a]->us_per_degree, axis_name[a], end ? "max" : "min",
          got[a][end]);
    }
  if (msg->len)
    GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS, ("%s", msg->str),
        ("the camera stops at the reachable limits"));
  g_string_free (msg, TRUE);
}

static gboolean
gst_pan_tilt_sink_stop (GstBaseSink * bsink)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (bsink);
  lt_pantilt_command cmd;
  gboolean home;

  GST_OBJECT_LOCK (self);
  home = self->home_on_stop;
  GST_OBJECT_UNLOCK (self);
  if (home && self->servo && self->pantilt &&
      lt_servo_connected (self->servo) == 1 &&
      lt_pantilt_home (self->pantilt, &cmd) == 1 &&
      send_command (self, "stop", -1, &cmd) < 0)
    GST_WARNING_OBJECT (self, "could not return home: %s", lt_last_error ());

  lt_servo_close (self->servo);
  self->servo = NULL;
  lt_pantilt_free (self->pantilt);
  self->pantilt = NULL;
  /* The stop succeeds even if the log could not be written: the error is
   * on the bus, and the state change goes on (as in templatetrack). */
  gst_lt_file_close (&self->log, GST_ELEMENT (self));
  gst_lt_file_clear (&self->log);
  self->width = self->height = 0;
  return TRUE;
}

static gboolean
gst_pan_tilt_sink_start (GstBaseSink * bsink)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (bsink);
  lt_pantilt_config cfg;
  lt_pantilt_command cmd;
  gchar *device;
  gchar *log_path;
  gint speed, accel, ret;

  /* The dead band needs the frame size: set_caps gives it. */
  lt_pantilt_config_init (&cfg, 1, 1);
  GST_OBJECT_LOCK (self);
  device = g_strdup (self->device);
  self->channels[AXIS_PAN] = self->channel[AXIS_PAN];
  self->channels[AXIS_TILT] = self->channel[AXIS_TILT];
  cfg.step = self->step;
  cfg.pan_min = self->pan_min;
  cfg.pan_max = self->pan_max;
  cfg.tilt_min = self->tilt_min;
  cfg.tilt_max = self->tilt_max;
  pantilt_servo_from_props (&cfg.pan_servo, &self->servo_props[AXIS_PAN]);
  pantilt_servo_from_props (&cfg.tilt_servo, &self->servo_props[AXIS_TILT]);
  speed = self->speed;
  accel = self->acceleration;
  log_path = g_strdup (self->log_location);
  GST_OBJECT_UNLOCK (self);

  self->frame = 0;
  self->followed = -1;
  self->io_failing = FALSE;
  self->deadband_in_force = cfg.deadband;
  self->step_in_force = cfg.step;

  if (!device || !*device) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("No device given: set device to usb, usb:SERIAL, "
            "maestro:/dev/ttyACM0, ssc32:/dev/ttyUSB0 or dry-run."), (NULL));
    goto fail;
  }
  if (self->channels[AXIS_PAN] == self->channels[AXIS_TILT]) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("pan-channel and tilt-channel are both %d: each servo needs its "
            "own channel.", self->channels[AXIS_PAN]), (NULL));
    goto fail;
  }
  if (lt_pantilt_new (&cfg, &self->pantilt) < 0) {
    GST_ELEMENT_ERROR (self, LIBRARY, SETTINGS,
        ("Invalid pan-tilt settings: %s (pan_servo and tilt_servo are the "
            "pan- and tilt- pulse properties: min-pulse <= neutral <= "
            "max-pulse).", lt_reason ()), ("%s", lt_last_error ()));
    goto fail;
  }
  warn_unreachable_limits (self, &cfg);
  if (log_path && *log_path) {
    if (!gst_lt_file_open (&self->log, GST_ELEMENT (self), log_path))
      goto fail;
    gst_lt_file_printf (&self->log, LOG_HEADER);
  }
  if (!open_device (self, device, &cfg, speed, accel))
    goto fail;

  /* Where the servos are is unknown until told: home, where the law
   * starts. */
  lt_pantilt_get_command (self->pantilt, &cmd);
  ret = send_command (self, "start", -1, &cmd);
  if (ret < 0) {
    GST_ELEMENT_ERROR (self, RESOURCE, WRITE,
        ("Could not send the home position to %s: %s.",
            lt_servo_name (self->servo), lt_reason ()),
        ("%s", lt_last_error ()));
    goto fail;
  }
  if (!gst_lt_file_check (&self->log, GST_ELEMENT (self)))
    goto fail;
  g_free (device);
  g_free (log_path);
  return TRUE;

fail:
  g_free (device);
  g_free (log_path);
  /* Nothing was sent to return from. */
  lt_servo_close (self->servo);
  self->servo = NULL;
  gst_pan_tilt_sink_stop (bsink);
  return FALSE;
}

static void
gst_pan_tilt_sink_finalize (GObject * object)
{
  GstPanTiltSink *self = GST_PAN_TILT_SINK (object);

  lt_servo_close (self->servo);
  lt_pantilt_free (self->pantilt);
  gst_lt_file_clear (&self->log);
  g_free (self->device);
  g_free (self->log_location);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

/* The five properties of one servo's mapping; axis is "pan" or "tilt",
 * Name "Pan" or "Tilt": string literals, so that the names and blurbs are
 * static. */
#define INSTALL_SERVO_PROPS(klass, base, axis, Name, flags) \
  G_STMT_START { \
    g_object_class_install_property (klass, (base) + SERVO_MIN_PULSE, \
        g_param_spec_int (axis "-min-pulse", Name " minimum pulse", \
            "Shortest pulse the " axis " servo is sent, microseconds; " \
            "limits the " axis " angle too", \
            1, LT_PANTILT_SERVO_MAX_PULSE_US, DEFAULT_MIN_PULSE, flags)); \
    g_object_class_install_property (klass, (base) + SERVO_MAX_PULSE, \
        g_param_spec_int (axis "-max-pulse", Name " maximum pulse", \
            "Longest pulse the " axis " servo is sent, microseconds; " \
            "limits the " axis " angle too", \
            1, LT_PANTILT_SERVO_MAX_PULSE_US, DEFAULT_MAX_PULSE, flags)); \
    g_object_class_install_property (klass, (base) + SERVO_NEUTRAL, \
        g_param_spec_int (axis "-neutral", Name " neutral pulse", \
            "Pulse of the " axis " servo at angle 0 (home), microseconds, " \
            "from " axis "-min-pulse to " axis "-max-pulse", \
            1, LT_PANTILT_SERVO_MAX_PULSE_US, DEFAULT_NEUTRAL, flags)); \
    g_object_class_install_property (klass, (base) + SERVO_US_PER_DEGREE, \
        g_param_spec_double (axis "-us-per-degree", \
            Name " microseconds per degree", \
            "Change of the " axis " servo's pulse per degree of turn", \
            MIN_US_PER_DEGREE, MAX_US_PER_DEGREE, DEFAULT_US_PER_DEGREE, \
            flags)); \
    g_object_class_install_property (klass, (base) + SERVO_INVERT, \
        g_param_spec_boolean (axis "-invert", Name " invert", \
            "The " axis " servo is mounted reversed: its pulse shrinks as " \
            "the angle grows", DEFAULT_INVERT, flags)); \
  } G_STMT_END

static void
gst_pan_tilt_sink_class_init (GstPanTiltSinkClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseSinkClass *bsink_class = GST_BASE_SINK_CLASS (klass);
  const GParamFlags ready = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_READY;
  const GParamFlags playing = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING | GST_PARAM_CONTROLLABLE;

  gobject_class->set_property = gst_pan_tilt_sink_set_property;
  gobject_class->get_property = gst_pan_tilt_sink_get_property;
  gobject_class->finalize = gst_pan_tilt_sink_finalize;

  g_object_class_install_property (gobject_class, PROP_DEVICE,
      g_param_spec_string ("device", "Device",
          "Servo controller: usb (the first Pololu Maestro on USB), "
          "usb:SERIAL, maestro:/dev/ttyACM0 (compact protocol), "
          "ssc32:/dev/ttyUSB0 (SSC-32; a port may end in @BAUD) or dry-run "
          "(sends nothing); opened when the element starts",
          DEFAULT_DEVICE, ready));
  g_object_class_install_property (gobject_class, PROP_TARGET_ID,
      g_param_spec_int ("target-id", "Target id",
          "Id of the track to follow (-1 = the oldest, i.e. the smallest "
          "id in the frame; the oldest too while this id is not in it)",
          -1, G_MAXINT, DEFAULT_TARGET_ID, playing));
  g_object_class_install_property (gobject_class, PROP_PAN_CHANNEL,
      g_param_spec_int ("pan-channel", "Pan channel",
          "Controller channel of the pan servo", 0, LT_SERVO_CHANNELS_MAX - 1,
          DEFAULT_PAN_CHANNEL, ready));
  g_object_class_install_property (gobject_class, PROP_TILT_CHANNEL,
      g_param_spec_int ("tilt-channel", "Tilt channel",
          "Controller channel of the tilt servo", 0,
          LT_SERVO_CHANNELS_MAX - 1, DEFAULT_TILT_CHANNEL, ready));
  g_object_class_install_property (gobject_class, PROP_DEADBAND,
      g_param_spec_double ("deadband", "Dead band",
          "Half the side of the window at the image centre in which the "
          "target does not move the camera, pixels (0 = libtrack's default, "
          "min(width, height) / 10)", 0.0, MAX_DEADBAND, DEFAULT_DEADBAND,
          playing));
  g_object_class_install_property (gobject_class, PROP_STEP,
      g_param_spec_double ("step", "Step",
          "Angle of one move of the camera on each axis, degrees",
          MIN_STEP, 180.0, DEFAULT_STEP, playing));
  g_object_class_install_property (gobject_class, PROP_PAN_MIN,
      g_param_spec_double ("pan-min", "Pan minimum",
          "Leftmost pan angle, degrees; the default, -50, is all the "
          "default pulses reach (500 us below neutral at 10 us per degree): "
          "a limit beyond the pulse range is cut to it, with a warning at "
          "start", -180.0, 0.0, DEFAULT_PAN_MIN, ready));
  g_object_class_install_property (gobject_class, PROP_PAN_MAX,
      g_param_spec_double ("pan-max", "Pan maximum",
          "Rightmost pan angle, degrees; the default, 50, is all the "
          "default pulses reach (500 us above neutral at 10 us per degree): "
          "a limit beyond the pulse range is cut to it, with a warning at "
          "start", 0.0, 180.0, DEFAULT_PAN_MAX, ready));
  g_object_class_install_property (gobject_class, PROP_TILT_MIN,
      g_param_spec_double ("tilt-min", "Tilt minimum",
          "Highest tilt angle (negative is up), degrees, within the +-50 "
          "the default pulses reach; a limit beyond the pulse range is cut "
          "to it, with a warning at start", -180.0, 0.0, DEFAULT_TILT_MIN,
          ready));
  g_object_class_install_property (gobject_class, PROP_TILT_MAX,
      g_param_spec_double ("tilt-max", "Tilt maximum",
          "Lowest tilt angle (positive is down), degrees, within the +-50 "
          "the default pulses reach; a limit beyond the pulse range is cut "
          "to it, with a warning at start", 0.0, 180.0, DEFAULT_TILT_MAX,
          ready));
  INSTALL_SERVO_PROPS (gobject_class, PROP_PAN_SERVO, "pan", "Pan", ready);
  INSTALL_SERVO_PROPS (gobject_class, PROP_TILT_SERVO, "tilt", "Tilt",
      ready);
  g_object_class_install_property (gobject_class, PROP_SPEED,
      g_param_spec_int ("speed", "Speed",
          "Speed limit of both servos in the Maestro's unit, 0.25 us per "
          "10 ms (-1 = leave the controller's own setting, 0 = no limit; "
          "an SSC-32 takes up to 2621)", -1, LT_SERVO_SPEED_MAX,
          DEFAULT_SPEED, ready));
  g_object_class_install_property (gobject_class, PROP_ACCELERATION,
      g_param_spec_int ("acceleration", "Acceleration",
          "Acceleration limit of both servos in the Maestro's unit, 0.25 us "
          "per 10 ms per 80 ms (-1 = leave the controller's own setting, "
          "0 = no limit; an SSC-32 has none)", -1, LT_SERVO_ACCEL_MAX,
          DEFAULT_ACCELERATION, ready));
  g_object_class_install_property (gobject_class, PROP_HOME_ON_STOP,
      g_param_spec_boolean ("home-on-stop", "Home on stop",
          "Return the camera to its home position (neutral pulses) when the "
          "element stops", DEFAULT_HOME_ON_STOP,
          G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
          GST_PARAM_MUTABLE_PLAYING));
  g_object_class_install_property (gobject_class, PROP_LOG_LOCATION,
      g_param_spec_string ("log-location", "Log location",
          "CSV file to write every command sent to (frame,event,target_id,"
          "err_x,err_y,pan,tilt,pan_us,tilt_us,result; NULL = none)",
          DEFAULT_LOG_LOCATION, ready));

  gst_element_class_set_static_metadata (element_class,
      "Pan-tilt camera control", "Sink/Video/Device",
      "Keeps a tracked target (\"track\" region-of-interest metadata) at the "
      "image centre by stepping a pan-tilt head's servos through a Pololu "
      "Maestro or an SSC-32 (libtrack)", "libtrack developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);

  bsink_class->start = GST_DEBUG_FUNCPTR (gst_pan_tilt_sink_start);
  bsink_class->stop = GST_DEBUG_FUNCPTR (gst_pan_tilt_sink_stop);
  bsink_class->set_caps = GST_DEBUG_FUNCPTR (gst_pan_tilt_sink_set_caps);
  bsink_class->render = GST_DEBUG_FUNCPTR (gst_pan_tilt_sink_render);
}
