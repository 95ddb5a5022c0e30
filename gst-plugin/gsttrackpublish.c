/* libtrack plugin: the trackpublish element (see gsttrackpublish.h).  The
 * JSON is built with json-glib and sent through libmosquitto, whose
 * network loop runs in a thread of this element's; the streaming thread
 * only queues messages, so that it never waits on the network. */

/**
 * SECTION:element-trackpublish
 * @title: trackpublish
 *
 * Publishes what the tracker sees, one JSON message per buffer, to an MQTT
 * broker, so that a fleet of drones reports to one ground station or a
 * data platform; or, with #GstTrackPublish:location, writes the same
 * messages to a file, one per line (JSON lines), and uses no broker.  The
 * buffers pass through untouched, of any caps.
 *
 * A message holds the frame's number (counted from 1 since the element
 * started), its pts, every "track" #GstVideoRegionOfInterestMeta of
 * templatetrack (id, box, centre, score, confidence, speed) and the
 * frame-level counts of templatetrack's "LtTrafficMeta" (vehicles in view,
 * total counted, flow, the count lines).  Fields that the buffer does not
 * carry are null.  docs/formats.md defines every field.
 *
 * #GstTrackPublish:broker is `host:port`, `host`, `[IPv6]:port` or
 * `[IPv6]` (port 1883 if not given); one that does not parse is an error
 * when the element starts.  The topic is #GstTrackPublish:topic, by
 * default `libtrack/` and the element's name.
 *
 * The broker is never in the way of the video.  The connection is made by
 * a thread of the element's (a host name is looked up there too, and
 * stopping waits for a lookup under way); while there is none (the broker is down, has
 * not answered yet, refused the credentials, or went away), messages wait
 * in a queue of at most #GstTrackPublish:queue-size messages (beyond it the
 * oldest are dropped; 0 drops every message of the gap) and go out, oldest
 * first, as soon as the connection is back.  The thread
 * tries again after 0.25 s, then twice as long each time up to 10 s.  The
 * start of each outage is one warning on the bus (the broker, and why),
 * and its end an info message.  Also while connected, at most 1000
 * messages are handed to libmosquitto and not yet sent (QoS 0) or
 * acknowledged (QoS 1 and 2); others wait in the same queue.  When the
 * element stops, what is queued is sent if the broker is connected, and
 * it waits at most 1 s for that.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 num-buffers=100 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack ! trackpublish location=tracks.jsonl ! fakesink
 * ]|
 * (`broker=127.0.0.1:1883` in place of `location=` sends them to a local
 * mosquitto: `mosquitto_sub -t 'libtrack/#'` shows them.)
 */

#include <errno.h>
#include <math.h>
#include <string.h>

#include <json-glib/json-glib.h>
#include <mosquitto.h>

#include "gstltfile.h"
#include "gstltmeta.h"
#include "gstltoutput.h"
#include "gsttrackpublish.h"

GST_DEBUG_CATEGORY_STATIC (gst_track_publish_debug);
#define GST_CAT_DEFAULT gst_track_publish_debug

#define DEFAULT_BROKER "127.0.0.1:1883"
#define DEFAULT_PORT 1883
#define DEFAULT_QOS 0
#define DEFAULT_KEEPALIVE 60
#define DEFAULT_QUEUE_SIZE 100
#define MAX_QUEUE_SIZE 1000000

/* Messages with libmosquitto, not yet sent or acknowledged. */
#define MAX_IN_FLIGHT 1000
#define BACKOFF_MIN_US (250 * G_TIME_SPAN_MILLISECOND)
#define BACKOFF_MAX_US (10 * G_TIME_SPAN_SECOND)
/* A broker that takes the connection but says nothing for this long. */
#define NO_ANSWER_US (2 * G_TIME_SPAN_SECOND)
#define STOP_WAIT_US (1 * G_TIME_SPAN_SECOND)

enum
{
  PROP_0,
  PROP_BROKER,
  PROP_TOPIC,
  PROP_QOS,
  PROP_CLIENT_ID,
  PROP_USERNAME,
  PROP_PASSWORD,
  PROP_TLS_CA_FILE,
  PROP_TLS_CERT_FILE,
  PROP_TLS_KEY_FILE,
  PROP_TLS_INSECURE,
  PROP_KEEPALIVE,
  PROP_QUEUE_SIZE,
  PROP_LOCATION,
  PROP_CONNECTED,
};

struct _GstTrackPublish
{
  GstBaseTransform parent;

  /* Properties, under the object lock; read at start. */
  gchar *broker, *topic, *client_id, *username, *password;
  gchar *tls_ca_file, *tls_cert_file, *tls_key_file;
  gboolean tls_insecure;
  gint qos, keepalive;
  guint queue_size;
  gchar *location;

  /* Streaming thread only. */
  guint64 frame;
  JsonBuilder *builder;
  JsonGenerator *generator;
  GstLtFile file;
  gboolean to_file;

  /* The connection; set at start, fixed until stop. */
  struct mosquitto *mosq;
  gchar *host, *topic_used;
  gint port, qos_used, keepalive_used;
  guint queue_max;
  GThread *thread;

  /* Shared by the streaming thread, the network thread and libmosquitto's
   * callbacks (in the network thread), under lock; no libmosquitto call is
   * made with it held. */
  GMutex lock;
  GMutex publish_lock;          /* taken before lock, see drain () */
  GCond cond;
  GQueue queue;                 /* GBytes, oldest first */
  gboolean connected;           /* CONNACK accepted, not lost since */
  gboolean session;             /* connected since the last outage */
  gboolean warned;              /* this outage has been reported */
  gboolean stopping;
  gint in_flight;
  guint64 dropped;
};

G_DEFINE_TYPE (GstTrackPublish, gst_track_publish, GST_TYPE_BASE_TRANSFORM);
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (trackpublish, "trackpublish",
    GST_RANK_NONE, GST_TYPE_TRACK_PUBLISH,
    GST_DEBUG_CATEGORY_INIT (gst_track_publish_debug, "trackpublish", 0,
        "tracks as JSON to MQTT");
    gst_lt_traffic_meta_register ());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS_ANY);
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS_ANY);

/* host:port, host, [v6]:port or [v6] into host and port; FALSE if the text
 * is none of them (an empty host, a port not in 1..65535, an IPv6 address
 * without brackets, spaces). */
static gboolean
parse_broker (const gchar * text, gchar ** host, gint * port)
{
  const gchar *port_text = NULL, *end;
  gchar *h;
  guint64 p = DEFAULT_PORT;

  if (!text || !*text)
    return FALSE;
  for (end = text; *end; end++)
    if (g_ascii_isspace (*end) || *end == '/' || *end == '@')
      return FALSE;
  if (text[0] == '[') {
    const gchar *close = strchr (text, ']');

    if (!close || close == text + 1)
      return FALSE;
    h = g_strndup (text + 1, close - text - 1);
    if (!g_hostname_is_ip_address (h) || !strchr (h, ':')) {
      g_free (h);
      return FALSE;
    }
    if (close[1] == ':')
      port_text = close + 2;
    else if (close[1] != '\0') {
      g_free (h);
      return FALSE;
    }
  } else {
    const gchar *colon = strchr (text, ':');

    if (colon && strchr (colon + 1, ':'))
      return FALSE;             /* IPv6 needs its brackets */
    if (colon == text)
      return FALSE;
    h = colon ? g_strndup (text, colon - text) : g_strdup (text);
    if (colon)
      port_text = colon + 1;
    if (strchr (h, '[') || strchr (h, ']')) {
      g_free (h);
      return FALSE;
    }
  }
  if (port_text && (!g_ascii_string_to_unsigned (port_text, 10, 1, 65535, &p,
              NULL))) {
    g_free (h);
    return FALSE;
  }
  *host = h;
  *port = (gint) p;
  return TRUE;
}

/* ---- libmosquitto's callbacks (in the network thread) ---- */

static void
on_connect (struct mosquitto *mosq, void *data, int rc)
{
  GstTrackPublish *self = data;
  gboolean back = FALSE, refused = FALSE;

  (void) mosq;
  g_mutex_lock (&self->lock);
  if (rc == 0) {
    self->connected = self->session = TRUE;
    self->in_flight = 0;
    back = self->warned;
    self->warned = FALSE;
  } else if (!self->warned) {
    self->warned = refused = TRUE;
  }
  g_mutex_unlock (&self->lock);
  if (back)
    GST_ELEMENT_INFO (self, RESOURCE, OPEN_WRITE,
        ("Connected to MQTT broker %s:%d again.", self->host, self->port),
        (NULL));
  else if (rc == 0)
    GST_INFO_OBJECT (self, "connected to %s:%d", self->host, self->port);
  if (refused)
    GST_ELEMENT_WARNING (self, RESOURCE, OPEN_WRITE,
        ("MQTT broker %s:%d refused the connection: %s. Messages are "
            "queued or dropped; trying again.", self->host, self->port,
            mosquitto_connack_string (rc)), (NULL));
}

static void
on_disconnect (struct mosquitto *mosq, void *data, int rc)
{
  GstTrackPublish *self = data;

  (void) mosq;
  (void) rc;
  g_mutex_lock (&self->lock);
  self->connected = FALSE;
  g_mutex_unlock (&self->lock);
}

static void
on_publish (struct mosquitto *mosq, void *data, int mid)
{
  GstTrackPublish *self = data;

  (void) mosq;
  (void) mid;
  g_mutex_lock (&self->lock);
  if (self->in_flight > 0)
    self->in_flight--;
  g_cond_broadcast (&self->cond);
  g_mutex_unlock (&self->lock);
}

/* ---- the network thread ---- */

static void drain (GstTrackPublish * self);

/* The start of an outage: one warning.  Called with the lock held. */
static void
outage (GstTrackPublish * self, const gchar * what, int rc, int err)
{
  gboolean was_connected = self->session;
  gchar *why;

  self->connected = self->session = FALSE;
  if (self->warned || self->stopping)
    return;
  self->warned = TRUE;
  why = g_strdup (rc == MOSQ_ERR_ERRNO ? g_strerror (err) :
      mosquitto_strerror (rc));
  /* libmosquitto's texts end with a full stop, strerror's do not. */
  if (*why && why[strlen (why) - 1] == '.')
    why[strlen (why) - 1] = '\0';
  g_mutex_unlock (&self->lock);
  GST_ELEMENT_WARNING (self, RESOURCE, OPEN_WRITE,
      ("%s MQTT broker %s:%d: %s. Messages are queued or dropped; trying "
          "again.", was_connected ? "Lost the connection to" : what,
          self->host, self->port, why), (NULL));
  g_free (why);
  g_mutex_lock (&self->lock);
}

static gpointer
network_thread (gpointer data)
{
  GstTrackPublish *self = data;
  gint64 delay = BACKOFF_MIN_US, next_try = 0, attempt = 0;
  gboolean open = FALSE;
  int rc, err;

  g_mutex_lock (&self->lock);
  while (!self->stopping) {
    gint64 now = g_get_monotonic_time ();

    if (!open) {
      if (now < next_try) {
        g_cond_wait_until (&self->cond, &self->lock, next_try);
        continue;
      }
      g_mutex_unlock (&self->lock);
      /* A numeric address or a name: a name is looked up here, in this
       * thread. */
      rc = mosquitto_connect_async (self->mosq, self->host, self->port,
          self->keepalive_used);
      err = errno;
      g_mutex_lock (&self->lock);
      now = g_get_monotonic_time ();
      if (rc == MOSQ_ERR_SUCCESS) {
        open = TRUE;
        attempt = now;
      } else {
        GST_DEBUG_OBJECT (self, "connect: %s", mosquitto_strerror (rc));
        outage (self, "Could not connect to", rc, err);
        next_try = now + delay;
        delay = MIN (delay * 2, BACKOFF_MAX_US);
      }
      continue;
    }
    g_mutex_unlock (&self->lock);
    rc = mosquitto_loop (self->mosq, 100, 1);
    err = errno;
    if (rc == MOSQ_ERR_SUCCESS)
      drain (self);
    g_mutex_lock (&self->lock);
    now = g_get_monotonic_time ();
    if (rc != MOSQ_ERR_SUCCESS) {
      GST_DEBUG_OBJECT (self, "loop: %s", mosquitto_strerror (rc));
      open = FALSE;
      outage (self, "Could not connect to", rc, err);
      next_try = now + delay;
      delay = MIN (delay * 2, BACKOFF_MAX_US);
    } else if (self->connected) {
      delay = BACKOFF_MIN_US;
    } else if (now - attempt > NO_ANSWER_US && !self->warned) {
      self->warned = TRUE;
      g_mutex_unlock (&self->lock);
      GST_ELEMENT_WARNING (self, RESOURCE, OPEN_WRITE,
          ("MQTT broker %s:%d does not answer. Messages are queued or "
              "dropped; still waiting.", self->host, self->port), (NULL));
      g_mutex_lock (&self->lock);
    }
  }
  g_mutex_unlock (&self->lock);
  if (open) {
    /* Sent by a last turn of the loop. */
    mosquitto_disconnect (self->mosq);
    mosquitto_loop (self->mosq, 50, 1);
  }
  return NULL;
}

/* ---- the messages ---- */

static void
add_double_or_null (JsonBuilder * b, const gchar * name, gboolean have,
    gdouble v)
{
  json_builder_set_member_name (b, name);
  if (have && isfinite (v))
    json_builder_add_double_value (b, v);
  else
    json_builder_add_null_value (b);
}

static void
add_track (JsonBuilder * b, GstVideoRegionOfInterestMeta * roi)
{
  GstStructure *s;
  gint id = roi->id, cx = 0, cy = 0;
  gdouble score = 0, confidence = 0, speed = 0;
  gboolean have_c = FALSE, have_score = FALSE, have_conf = FALSE;
  gboolean have_speed = FALSE;

  s = gst_video_region_of_interest_meta_get_param (roi, GST_LT_TRACK_PARAMS);
  if (s) {
    gst_structure_get_int (s, "id", &id);
    have_c = gst_structure_get_int (s, "x", &cx) &&
        gst_structure_get_int (s, "y", &cy);
    have_score = gst_structure_get_double (s, "score", &score);
    have_conf = gst_structure_get_double (s, "confidence", &confidence);
    have_speed = gst_structure_get_double (s, GST_LT_TRACK_SPEED, &speed);
  }
  json_builder_begin_object (b);
  json_builder_set_member_name (b, "id");
  json_builder_add_int_value (b, id);
  json_builder_set_member_name (b, "x");
  json_builder_add_int_value (b, roi->x);
  json_builder_set_member_name (b, "y");
  json_builder_add_int_value (b, roi->y);
  json_builder_set_member_name (b, "width");
  json_builder_add_int_value (b, roi->w);
  json_builder_set_member_name (b, "height");
  json_builder_add_int_value (b, roi->h);
  json_builder_set_member_name (b, "cx");
  if (have_c)
    json_builder_add_int_value (b, cx);
  else
    json_builder_add_null_value (b);
  json_builder_set_member_name (b, "cy");
  if (have_c)
    json_builder_add_int_value (b, cy);
  else
    json_builder_add_null_value (b);
  add_double_or_null (b, "score", have_score, score);
  add_double_or_null (b, "confidence", have_conf, confidence);
  add_double_or_null (b, "speed_kmh", have_speed, speed);
  json_builder_end_object (b);
}

static void
add_lines (JsonBuilder * b, const GstStructure * traffic)
{
  guint i, n = gst_lt_lines_count (traffic);

  json_builder_set_member_name (b, "lines");
  json_builder_begin_array (b);
  for (i = 0; i < n; i++) {
    gint64 pos, neg;

    /* LtTrafficMeta's lines as templatetrack writes them (gstltoutput). */
    if (!gst_lt_lines_get (traffic, i, &pos, &neg))
      continue;
    json_builder_begin_object (b);
    json_builder_set_member_name (b, "line");
    json_builder_add_int_value (b, i + 1);
    json_builder_set_member_name (b, "pos");
    json_builder_add_int_value (b, pos);
    json_builder_set_member_name (b, "neg");
    json_builder_add_int_value (b, neg);
    json_builder_end_object (b);
  }
  json_builder_end_array (b);
}

/* The message of one buffer, without a newline. */
static gchar *
build_message (GstTrackPublish * self, GstBuffer * buf, gsize * length)
{
  JsonBuilder *b = self->builder;
  const GstStructure *traffic = gst_lt_get_traffic_meta (buf);
  GstMeta *meta;
  gpointer state = NULL;
  JsonNode *root;
  gint in_view = 0;
  gint64 total = 0;
  gdouble flow = 0;
  gboolean have_view, have_total, have_flow;
  gchar *text;

  json_builder_reset (b);
  json_builder_begin_object (b);
  json_builder_set_member_name (b, "frame");
  json_builder_add_int_value (b, (gint64) self->frame);
  json_builder_set_member_name (b, "pts");
  if (GST_BUFFER_PTS_IS_VALID (buf))
    json_builder_add_int_value (b, (gint64) GST_BUFFER_PTS (buf));
  else
    json_builder_add_null_value (b);

  json_builder_set_member_name (b, "tracks");
  json_builder_begin_array (b);
  while ((meta = gst_buffer_iterate_meta_filtered (buf, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *roi = (GstVideoRegionOfInterestMeta *) meta;

    if (gst_lt_meta_is (roi, GST_LT_ROI_TRACK))
      add_track (b, roi);
  }
  json_builder_end_array (b);

  have_view = traffic && gst_structure_get_int (traffic, "in-view", &in_view);
  have_total = traffic && gst_structure_get_int64 (traffic, "total", &total);
  have_flow = traffic && gst_structure_get_double (traffic, "flow", &flow);
  json_builder_set_member_name (b, "in_view");
  if (have_view)
    json_builder_add_int_value (b, in_view);
  else
    json_builder_add_null_value (b);
  json_builder_set_member_name (b, "total");
  if (have_total)
    json_builder_add_int_value (b, total);
  else
    json_builder_add_null_value (b);
  add_double_or_null (b, "flow_per_minute", have_flow, flow);
  add_lines (b, traffic);
  json_builder_end_object (b);

  root = json_builder_get_root (b);
  json_generator_set_root (self->generator, root);
  text = json_generator_to_data (self->generator, length);
  json_node_unref (root);
  return text;
}

/* Hands libmosquitto what may go, oldest first, and drops from the queue
 * what is beyond its bound.  Both the streaming thread (after queueing a
 * message) and the network thread (after each turn of its loop: an
 * acknowledgement or the connection back) call it; publish_lock keeps
 * their messages in order and is never held while waiting for anything
 * but a non-blocking mosquitto_publish. */
static void
drain (GstTrackPublish * self)
{
  GBytes *batch[64];
  guint n, i;

  g_mutex_lock (&self->publish_lock);
  do {
    n = 0;
    g_mutex_lock (&self->lock);
    while (self->connected && self->in_flight < MAX_IN_FLIGHT &&
        n < G_N_ELEMENTS (batch) && !g_queue_is_empty (&self->queue)) {
      batch[n++] = g_queue_pop_head (&self->queue);
      self->in_flight++;
    }
    while (g_queue_get_length (&self->queue) > self->queue_max) {
      g_bytes_unref (g_queue_pop_head (&self->queue));
      self->dropped++;
    }
    g_mutex_unlock (&self->lock);
    for (i = 0; i < n; i++) {
      gsize size;
      gconstpointer data = g_bytes_get_data (batch[i], &size);
      int rc = mosquitto_publish (self->mosq, NULL, self->topic_used,
          (int) size, data, self->qos_used, false);

      if (rc != MOSQ_ERR_SUCCESS) {
        GST_DEBUG_OBJECT (self, "publish: %s", mosquitto_strerror (rc));
        g_mutex_lock (&self->lock);
        if (self->in_flight > 0)
          self->in_flight--;
        self->dropped++;
        g_mutex_unlock (&self->lock);
      }
      g_bytes_unref (batch[i]);
    }
  } while (n == G_N_ELEMENTS (batch));
  g_mutex_unlock (&self->publish_lock);
}

static void
publish (GstTrackPublish * self, gchar * text, gsize length)
{
  g_mutex_lock (&self->lock);
  g_queue_push_tail (&self->queue, g_bytes_new_take (text, length));
  g_mutex_unlock (&self->lock);
  drain (self);
}

static GstFlowReturn
gst_track_publish_transform_ip (GstBaseTransform * trans, GstBuffer * buf)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (trans);
  gchar *text;
  gsize length;

  self->frame++;
  text = build_message (self, buf, &length);
  if (self->to_file) {
    gst_lt_file_printf (&self->file, "%s\n", text);
    gst_lt_file_flush (&self->file);
    g_free (text);
    return gst_lt_file_check (&self->file, GST_ELEMENT (self)) ?
        GST_FLOW_OK : GST_FLOW_ERROR;
  }
  publish (self, text, length);
  return GST_FLOW_OK;
}

/* ---- start and stop ---- */

static void close_mqtt (GstTrackPublish * self);

static gboolean
open_mqtt (GstTrackPublish * self)
{
  gchar *broker, *topic, *client_id, *user, *password, *ca, *cert, *key;
  gboolean insecure, ok = FALSE;
  gint keepalive;
  int rc;

  /* What a start that failed left (stop is not called then). */
  close_mqtt (self);
  GST_OBJECT_LOCK (self);
  broker = g_strdup (self->broker);
  topic = self->topic ? g_strdup (self->topic) :
      g_strdup_printf ("libtrack/%s", GST_OBJECT_NAME (self));
  client_id = g_strdup (self->client_id);
  user = g_strdup (self->username);
  password = g_strdup (self->password);
  ca = g_strdup (self->tls_ca_file);
  cert = g_strdup (self->tls_cert_file);
  key = g_strdup (self->tls_key_file);
  insecure = self->tls_insecure;
  self->qos_used = self->qos;
  self->queue_max = self->queue_size;
  keepalive = self->keepalive;
  GST_OBJECT_UNLOCK (self);

  if (!parse_broker (broker, &self->host, &self->port)) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Broker address \"%s\" is not host:port, host, [IPv6]:port or "
            "[IPv6] (port 1 to 65535).", broker ? broker : ""), (NULL));
    goto done;
  }
  if (mosquitto_pub_topic_check (topic) != MOSQ_ERR_SUCCESS) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Topic \"%s\" cannot be published to (empty, or with + or #).",
            topic), (NULL));
    goto done;
  }
  if (password && !user) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("A password needs a username."), (NULL));
    goto done;
  }
  self->keepalive_used = keepalive;
  self->mosq = mosquitto_new (client_id, true, self);
  if (!self->mosq) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Could not make an MQTT client (client-id \"%s\"): %s.",
            client_id ? client_id : "", g_strerror (errno)), (NULL));
    goto done;
  }
  mosquitto_threaded_set (self->mosq, true);
  mosquitto_connect_callback_set (self->mosq, on_connect);
  mosquitto_disconnect_callback_set (self->mosq, on_disconnect);
  mosquitto_publish_callback_set (self->mosq, on_publish);
  if (user && (rc = mosquitto_username_pw_set (self->mosq, user,
              password)) != MOSQ_ERR_SUCCESS) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Username \"%s\" or its password not accepted: %s.", user,
            mosquitto_strerror (rc)), (NULL));
    goto done;
  }
  if (ca || cert || key) {
    rc = mosquitto_tls_set (self->mosq, ca, NULL, cert, key, NULL);
    if (rc != MOSQ_ERR_SUCCESS) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("TLS settings not accepted (tls-ca-file \"%s\", tls-cert-file "
              "\"%s\", tls-key-file \"%s\"): %s.", ca ? ca : "",
              cert ? cert : "", key ? key : "",
              rc == MOSQ_ERR_INVAL ? "a CA file is needed, a certificate "
              "needs its key, and each file must be readable" :
              mosquitto_strerror (rc)), (NULL));
      goto done;
    }
    if (insecure)
      mosquitto_tls_insecure_set (self->mosq, true);
  } else if (insecure) {
    GST_WARNING_OBJECT (self, "tls-insecure without TLS files: no TLS");
  }
  self->topic_used = topic;
  topic = NULL;
  self->connected = self->session = self->warned = self->stopping = FALSE;
  self->in_flight = 0;
  self->dropped = 0;
  self->thread = g_thread_new ("trackpublish", network_thread, self);
  ok = TRUE;
done:
  g_free (broker);
  g_free (topic);
  g_free (client_id);
  g_free (user);
  g_free (password);
  g_free (ca);
  g_free (cert);
  g_free (key);
  return ok;
}

static void
close_mqtt (GstTrackPublish * self)
{
  if (self->thread) {
    gint64 until = g_get_monotonic_time () + STOP_WAIT_US;

    /* What is queued goes out if it can (the network thread drains it),
     * within the wait. */
    g_mutex_lock (&self->lock);
    while (self->connected && (self->in_flight > 0 ||
            !g_queue_is_empty (&self->queue)) &&
        g_cond_wait_until (&self->cond, &self->lock, until));
    self->stopping = TRUE;
    g_cond_broadcast (&self->cond);
    g_mutex_unlock (&self->lock);
    g_thread_join (self->thread);
    self->thread = NULL;
    if (self->dropped)
      GST_INFO_OBJECT (self, "%" G_GUINT64_FORMAT " messages dropped",
          self->dropped);
  }
  g_clear_pointer (&self->mosq, mosquitto_destroy);
  g_queue_clear_full (&self->queue, (GDestroyNotify) g_bytes_unref);
  g_clear_pointer (&self->host, g_free);
  g_clear_pointer (&self->topic_used, g_free);
  self->connected = FALSE;
}

static gboolean
gst_track_publish_start (GstBaseTransform * trans)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (trans);
  gchar *location;

  self->frame = 0;
  GST_OBJECT_LOCK (self);
  location = g_strdup (self->location);
  GST_OBJECT_UNLOCK (self);
  self->to_file = location != NULL;
  if (location) {
    gboolean ok = gst_lt_file_open (&self->file, GST_ELEMENT (self),
        location);

    g_free (location);
    return ok;
  }
  return open_mqtt (self);
}

static gboolean
gst_track_publish_stop (GstBaseTransform * trans)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (trans);
  gboolean ok = TRUE;

  if (self->to_file)
    ok = gst_lt_file_close (&self->file, GST_ELEMENT (self));
  close_mqtt (self);
  return ok;
}

/* ---- GObject ---- */

static void
gst_track_publish_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_BROKER:
      g_free (self->broker);
      self->broker = g_value_dup_string (value);
      break;
    case PROP_TOPIC:
      g_free (self->topic);
      self->topic = g_value_dup_string (value);
      break;
    case PROP_QOS:
      self->qos = g_value_get_int (value);
      break;
    case PROP_CLIENT_ID:
      g_free (self->client_id);
      self->client_id = g_value_dup_string (value);
      break;
    case PROP_USERNAME:
      g_free (self->username);
      self->username = g_value_dup_string (value);
      break;
    case PROP_PASSWORD:
      g_free (self->password);
      self->password = g_value_dup_string (value);
      break;
    case PROP_TLS_CA_FILE:
      g_free (self->tls_ca_file);
      self->tls_ca_file = g_value_dup_string (value);
      break;
    case PROP_TLS_CERT_FILE:
      g_free (self->tls_cert_file);
      self->tls_cert_file = g_value_dup_string (value);
      break;
    case PROP_TLS_KEY_FILE:
      g_free (self->tls_key_file);
      self->tls_key_file = g_value_dup_string (value);
      break;
    case PROP_TLS_INSECURE:
      self->tls_insecure = g_value_get_boolean (value);
      break;
    case PROP_KEEPALIVE:
      self->keepalive = g_value_get_int (value);
      break;
    case PROP_QUEUE_SIZE:
      self->queue_size = g_value_get_uint (value);
      break;
    case PROP_LOCATION:
      g_free (self->location);
      self->location = g_value_dup_string (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_track_publish_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (object);

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_BROKER:
      g_value_set_string (value, self->broker);
      break;
    case PROP_TOPIC:
      g_value_set_string (value, self->topic);
      break;
    case PROP_QOS:
      g_value_set_int (value, self->qos);
      break;
    case PROP_CLIENT_ID:
      g_value_set_string (value, self->client_id);
      break;
    case PROP_USERNAME:
      g_value_set_string (value, self->username);
      break;
    case PROP_PASSWORD:
      g_value_set_string (value, self->password);
      break;
    case PROP_TLS_CA_FILE:
      g_value_set_string (value, self->tls_ca_file);
      break;
    case PROP_TLS_CERT_FILE:
      g_value_set_string (value, self->tls_cert_file);
      break;
    case PROP_TLS_KEY_FILE:
      g_value_set_string (value, self->tls_key_file);
      break;
    case PROP_TLS_INSECURE:
      g_value_set_boolean (value, self->tls_insecure);
      break;
    case PROP_KEEPALIVE:
      g_value_set_int (value, self->keepalive);
      break;
    case PROP_QUEUE_SIZE:
      g_value_set_uint (value, self->queue_size);
      break;
    case PROP_LOCATION:
      g_value_set_string (value, self->location);
      break;
    case PROP_CONNECTED:
      g_mutex_lock (&self->lock);
      g_value_set_boolean (value, self->connected);
      g_mutex_unlock (&self->lock);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_track_publish_finalize (GObject * object)
{
  GstTrackPublish *self = GST_TRACK_PUBLISH (object);

  close_mqtt (self);
  gst_lt_file_clear (&self->file);
  g_free (self->broker);
  g_free (self->topic);
  g_free (self->client_id);
  g_free (self->username);
  g_free (self->password);
  g_free (self->tls_ca_file);
  g_free (self->tls_cert_file);
  g_free (self->tls_key_file);
  g_free (self->location);
  g_clear_object (&self->builder);
  g_clear_object (&self->generator);
  g_mutex_clear (&self->lock);
  g_mutex_clear (&self->publish_lock);
  g_cond_clear (&self->cond);
  G_OBJECT_CLASS (gst_track_publish_parent_class)->finalize (object);
}

static void
gst_track_publish_init (GstTrackPublish * self)
{
  self->broker = g_strdup (DEFAULT_BROKER);
  self->qos = DEFAULT_QOS;
  self->keepalive = DEFAULT_KEEPALIVE;
  self->queue_size = DEFAULT_QUEUE_SIZE;
  self->builder = json_builder_new ();
  self->generator = json_generator_new ();
  g_mutex_init (&self->lock);
  g_mutex_init (&self->publish_lock);
  g_cond_init (&self->cond);
  g_queue_init (&self->queue);
  gst_base_transform_set_passthrough (GST_BASE_TRANSFORM (self), TRUE);
}

static void
string_prop (GObjectClass * klass, guint id, const gchar * name,
    const gchar * blurb, const gchar * def)
{
  g_object_class_install_property (klass, id, g_param_spec_string (name,
          name, blurb, def, G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
          GST_PARAM_MUTABLE_READY));
}

static void
gst_track_publish_class_init (GstTrackPublishClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  const GParamFlags flags = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_READY;

  mosquitto_lib_init ();
  gobject_class->set_property = gst_track_publish_set_property;
  gobject_class->get_property = gst_track_publish_get_property;
  gobject_class->finalize = gst_track_publish_finalize;

  string_prop (gobject_class, PROP_BROKER, "broker",
      "MQTT broker: host:port, host, [IPv6]:port or [IPv6] (port 1883 if "
      "not given)", DEFAULT_BROKER);
  string_prop (gobject_class, PROP_TOPIC, "topic",
      "MQTT topic (NULL: libtrack/ and the element's name)", NULL);
  g_object_class_install_property (gobject_class, PROP_QOS,
      g_param_spec_int ("qos", "QoS", "MQTT quality of service: 0 at most "
          "once, 1 at least once, 2 exactly once", 0, 2, DEFAULT_QOS, flags));
  string_prop (gobject_class, PROP_CLIENT_ID, "client-id",
      "MQTT client id (NULL: a random one)", NULL);
  string_prop (gobject_class, PROP_USERNAME, "username",
      "MQTT username (NULL: none)", NULL);
  string_prop (gobject_class, PROP_PASSWORD, "password",
      "MQTT password (needs a username; NULL: none)", NULL);
  string_prop (gobject_class, PROP_TLS_CA_FILE, "tls-ca-file",
      "PEM file of the certificate authorities that sign the broker's "
      "certificate (set: TLS)", NULL);
  string_prop (gobject_class, PROP_TLS_CERT_FILE, "tls-cert-file",
      "PEM file of this client's certificate (with tls-key-file)", NULL);
  string_prop (gobject_class, PROP_TLS_KEY_FILE, "tls-key-file",
      "PEM file of this client's private key", NULL);
  g_object_class_install_property (gobject_class, PROP_TLS_INSECURE,
      g_param_spec_boolean ("tls-insecure", "TLS insecure",
          "Do not check that the broker's certificate names its host",
          FALSE, flags));
  g_object_class_install_property (gobject_class, PROP_KEEPALIVE,
      g_param_spec_int ("keepalive", "Keepalive", "MQTT keepalive, seconds",
          5, 65535, DEFAULT_KEEPALIVE, flags));
  g_object_class_install_property (gobject_class, PROP_QUEUE_SIZE,
      g_param_spec_uint ("queue-size", "Queue size",
          "Messages kept while the broker is not connected (the oldest "
          "dropped beyond it; 0: drop them all)", 0, MAX_QUEUE_SIZE,
          DEFAULT_QUEUE_SIZE, flags));
  string_prop (gobject_class, PROP_LOCATION, "location",
      "Write the messages to this file, one JSON object per line, instead "
      "of to a broker (NULL: the broker)", NULL);
  g_object_class_install_property (gobject_class, PROP_CONNECTED,
      g_param_spec_boolean ("connected", "Connected",
          "Whether the broker has accepted the connection and not lost it",
          FALSE, G_PARAM_READABLE | G_PARAM_STATIC_STRINGS));

  gst_element_class_set_static_metadata (element_class,
      "Track publisher", "Sink/Network/Analyzer",
      "Publishes each frame's tracks and traffic counts as one JSON message "
      "to an MQTT broker or a JSON-lines file, passing the buffers through "
      "(libtrack)", "libtrack developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR (gst_track_publish_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_track_publish_stop);
  trans_class->transform_ip =
      GST_DEBUG_FUNCPTR (gst_track_publish_transform_ip);
}
