/* Element tests of trackpublish against a real mosquitto that the test
 * starts on 127.0.0.1 at a free port (no persistence), with a subscriber
 * of its own (libmosquitto): every message's content, parsed back with
 * json-glib; QoS 1, the default and a set topic; a password file (right
 * and wrong passwords); the broker stopped (SIGTERM) and restarted on the
 * same port mid-stream, with and without a queue; a broker that is down
 * at start or takes the connection and never answers; addresses that do
 * not parse; TLS with a CA of the test's (and a wrong one); JSON lines
 * with location; and the whole chain from
 * videotestsrc through vehicleextract and templatetrack. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glib/gstdio.h>
#include <json-glib/json-glib.h>
#include <mosquitto.h>

#include "gst-test.h"

#define MOSQUITTO "/usr/sbin/mosquitto"
#define MOSQUITTO_PASSWD "/usr/bin/mosquitto_passwd"

/* ---- a broker of the test's ---- */

typedef struct {
  GPid pid;
  gint port;
  gchar *conf;
} Broker;

/* Brokers still running: a failed test leaves its own, ended at exit. */
static GPid live[8];

static void
kill_live (void)
{
  guint i;

  for (i = 0; i < G_N_ELEMENTS (live); i++)
    if (live[i]) {
      kill (live[i], SIGTERM);
      waitpid (live[i], NULL, 0);
      live[i] = 0;
    }
}

static void
set_live (GPid pid, GPid to)
{
  guint i;

  for (i = 0; i < G_N_ELEMENTS (live); i++)
    if (live[i] == pid) {
      live[i] = to;
      return;
    }
}

static gint
free_port (void)
{
  struct sockaddr_in a = { .sin_family = AF_INET };
  socklen_t len = sizeof a;
  int fd = socket (AF_INET, SOCK_STREAM, 0);

  a.sin_addr.s_addr = htonl (INADDR_LOOPBACK);
  assert_true (fd >= 0);
  assert_int_equal (bind (fd, (struct sockaddr *) &a, sizeof a), 0);
  assert_int_equal (getsockname (fd, (struct sockaddr *) &a, &len), 0);
  close (fd);
  return ntohs (a.sin_port);
}

static gboolean
port_accepts (gint port)
{
  struct sockaddr_in a = { .sin_family = AF_INET };
  int fd = socket (AF_INET, SOCK_STREAM, 0);
  gboolean ok;

  a.sin_addr.s_addr = htonl (INADDR_LOOPBACK);
  a.sin_port = htons (port);
  ok = connect (fd, (struct sockaddr *) &a, sizeof a) == 0;
  close (fd);
  return ok;
}

static void broker_start_with (Broker * b, gint port,
    const gchar * password_file, const gchar * more);

/* Starts mosquitto on port (0: a free one), with a password file or
 * anonymous clients; returns once the port takes connections. */
static void
broker_start (Broker * b, gint port, const gchar * password_file)
{
  broker_start_with (b, port, password_file, NULL);
}

/* The same with more lines of configuration (other listeners). */
static void
broker_start_with (Broker * b, gint port, const gchar * password_file,
    const gchar * more)
{
  gchar *argv[] = { (gchar *) MOSQUITTO, (gchar *) "-c", NULL, NULL };
  gchar *text;
  GError *err = NULL;
  gint i;

  b->port = port ? port : free_port ();
  g_free (b->conf);
  b->conf = gt_path ("mosquitto-test.conf");
  text = g_strdup_printf ("listener %d 127.0.0.1\npersistence false\n"
      "allow_anonymous %s\n%s%s%s%s", b->port, password_file ? "false" :
      "true", password_file ? "password_file " : "", password_file ?
      password_file : "", password_file ? "\n" : "", more ? more : "");
  assert_true (g_file_set_contents (b->conf, text, -1, NULL));
  g_free (text);
  argv[2] = b->conf;
  if (!g_spawn_async (NULL, argv, NULL, G_SPAWN_DO_NOT_REAP_CHILD |
          G_SPAWN_STDOUT_TO_DEV_NULL | G_SPAWN_STDERR_TO_DEV_NULL, NULL, NULL,
          &b->pid, &err))
    fail_msg ("%s: %s", MOSQUITTO, err->message);
  set_live (0, b->pid);
  for (i = 0; i < 500 && !port_accepts (b->port); i++)
    g_usleep (10000);
  assert_true (port_accepts (b->port));
}

static void
broker_stop (Broker * b)
{
  int status;

  if (!b->pid)
    return;
  kill (b->pid, SIGTERM);
  waitpid (b->pid, &status, 0);
  set_live (b->pid, 0);
  g_spawn_close_pid (b->pid);
  b->pid = 0;
}

static void
broker_clear (Broker * b)
{
  broker_stop (b);
  g_clear_pointer (&b->conf, g_free);
}

/* ---- a subscriber of the test's ---- */

typedef struct {
  gchar *topic;
  gchar *payload;
} Msg;

typedef struct {
  struct mosquitto *mosq;
  GMutex lock;
  GPtrArray *msgs;              /* Msg */
  gboolean subscribed;
} Sub;

static void
msg_free (gpointer p)
{
  Msg *m = p;

  g_free (m->topic);
  g_free (m->payload);
  g_free (m);
}

static void
sub_on_message (struct mosquitto *mosq, void *data,
    const struct mosquitto_message *m)
{
  Sub *s = data;
  Msg *msg = g_new0 (Msg, 1);

  (void) mosq;
  msg->topic = g_strdup (m->topic);
  msg->payload = g_strndup (m->payload, m->payloadlen);
  g_mutex_lock (&s->lock);
  g_ptr_array_add (s->msgs, msg);
  g_mutex_unlock (&s->lock);
}

static void
sub_on_subscribe (struct mosquitto *mosq, void *data, int mid, int n,
    const int *granted)
{
  Sub *s = data;

  (void) mosq;
  (void) mid;
  (void) n;
  (void) granted;
  g_mutex_lock (&s->lock);
  s->subscribed = TRUE;
  g_mutex_unlock (&s->lock);
}

/* Subscribes to every topic (QoS 1) and returns once the broker said so. */
static Sub *
sub_new (gint port, const gchar * user, const gchar * password)
{
  Sub *s = g_new0 (Sub, 1);
  gint i;

  g_mutex_init (&s->lock);
  s->msgs = g_ptr_array_new_with_free_func (msg_free);
  s->mosq = mosquitto_new (NULL, true, s);
  assert_non_null (s->mosq);
  if (user)
    mosquitto_username_pw_set (s->mosq, user, password);
  mosquitto_message_callback_set (s->mosq, sub_on_message);
  mosquitto_subscribe_callback_set (s->mosq, sub_on_subscribe);
  assert_int_equal (mosquitto_connect (s->mosq, "127.0.0.1", port, 60), 0);
  assert_int_equal (mosquitto_subscribe (s->mosq, NULL, "#", 1), 0);
  assert_int_equal (mosquitto_loop_start (s->mosq), 0);
  for (i = 0; i < 500; i++) {
    gboolean done;

    g_mutex_lock (&s->lock);
    done = s->subscribed;
    g_mutex_unlock (&s->lock);
    if (done)
      break;
    g_usleep (10000);
  }
  assert_true (s->subscribed);
  return s;
}

static void
sub_free (Sub * s)
{
  mosquitto_disconnect (s->mosq);
  mosquitto_loop_stop (s->mosq, false);
  mosquitto_destroy (s->mosq);
  g_ptr_array_unref (s->msgs);
  g_mutex_clear (&s->lock);
  g_free (s);
}

/* Waits at most 5 s for n messages; the number there is then. */
static guint
sub_wait (Sub * s, guint n)
{
  guint have = 0, i;

  for (i = 0; i < 500; i++) {
    g_mutex_lock (&s->lock);
    have = s->msgs->len;
    g_mutex_unlock (&s->lock);
    if (have >= n)
      break;
    g_usleep (10000);
  }
  return have;
}

static Msg *
sub_get (Sub * s, guint i)
{
  Msg *m;

  g_mutex_lock (&s->lock);
  assert_true (i < s->msgs->len);
  m = g_ptr_array_index (s->msgs, i);
  g_mutex_unlock (&s->lock);
  return m;
}

/* ---- the element ---- */

static void
wait_connected (GstElement * e, gboolean want)
{
  gboolean c = !want;
  gint i;

  for (i = 0; i < 1000; i++) {
    g_object_get (e, "connected", &c, NULL);
    if (c == want)
      break;
    g_usleep (10000);
  }
  assert_int_equal (c, want);
}

/* A harness around a new trackpublish, with a bus of the test's in *bus
 * (if not NULL) set before the harness starts the element, so that no
 * early warning of its network thread goes elsewhere. */
static GstHarness *
publisher (GstBus ** bus, const gchar * name, const gchar * first_prop, ...)
{
  GstElement *e = gst_element_factory_make ("trackpublish", name);
  GstHarness *h;
  va_list ap;

  assert_non_null (e);
  va_start (ap, first_prop);
  if (first_prop)
    g_object_set_valist (G_OBJECT (e), first_prop, ap);
  va_end (ap);
  if (bus)
    *bus = gt_bus (e);
  h = gst_harness_new_with_element (e, "sink", "src");
  gst_harness_set_src_caps_str (h, "video/x-raw,format=GRAY8,width=64,"
      "height=48,framerate=25/1");
  return h;
}

static gchar *
broker_address (gint port)
{
  return g_strdup_printf ("127.0.0.1:%d", port);
}

/* A buffer with pts (GST_CLOCK_TIME_NONE: none) and no metadata. */
static GstBuffer *
plain (GstClockTime pts)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, 64 * 48, NULL);

  gst_buffer_memset (buf, 0, 0, 64 * 48);
  GST_BUFFER_PTS (buf) = pts;
  return buf;
}

static void
add_track (GstBuffer * buf, gint id, guint x, guint y, guint w, guint h,
    GstStructure * params)
{
  GstVideoRegionOfInterestMeta *roi =
      gst_buffer_add_video_region_of_interest_meta (buf, "track", x, y, w, h);

  roi->id = id;
  if (params)
    gst_video_region_of_interest_meta_add_param (roi, params);
}

/* Frame with everything a message can carry: a full track, a track
 * without parameters, a vehicle (not published), the traffic meta with
 * two lines. */
static GstBuffer *
full (GstClockTime pts)
{
  GstBuffer *buf = plain (pts);
  GstCustomMeta *meta;
  GstStructure *s;
  GValue lines = G_VALUE_INIT, v = G_VALUE_INIT;

  add_track (buf, 7, 10, 12, 16, 14, gst_structure_new ("libtrack/track",
          "id", G_TYPE_INT, 7, "x", G_TYPE_INT, 18, "y", G_TYPE_INT, 19,
          "score", G_TYPE_DOUBLE, 3.25, "confidence", G_TYPE_DOUBLE, 0.875,
          "speed-kmh", G_TYPE_DOUBLE, 42.5, NULL));
  gst_buffer_add_video_region_of_interest_meta (buf, "vehicle", 1, 1, 3, 3);
  add_track (buf, 9, 0, 30, 5, 6, NULL);
  meta = gst_buffer_add_custom_meta (buf, "LtTrafficMeta");
  assert_non_null (meta);
  s = gst_custom_meta_get_structure (meta);
  gst_structure_set (s, "in-view", G_TYPE_INT, 2, "total", G_TYPE_INT64,
      (gint64) 5, "flow", G_TYPE_DOUBLE, 1.5, NULL);
  g_value_init (&lines, GST_TYPE_ARRAY);
  g_value_init (&v, GST_TYPE_STRUCTURE);
  g_value_take_boxed (&v, gst_structure_new ("line", "pos", G_TYPE_INT64,
          (gint64) 3, "neg", G_TYPE_INT64, (gint64) 1, NULL));
  gst_value_array_append_and_take_value (&lines, &v);
  g_value_init (&v, GST_TYPE_STRUCTURE);
  g_value_take_boxed (&v, gst_structure_new ("line", "pos", G_TYPE_INT64,
          (gint64) 0, "neg", G_TYPE_INT64, (gint64) 4, NULL));
  gst_value_array_append_and_take_value (&lines, &v);
  gst_structure_take_value (s, "lines", &lines);
  return buf;
}

#define FULL_JSON "{\"frame\":%d,\"pts\":%s," \
    "\"tracks\":[{\"id\":7,\"x\":10,\"y\":12,\"width\":16,\"height\":14," \
    "\"cx\":18,\"cy\":19,\"score\":3.25,\"confidence\":0.875," \
    "\"speed_kmh\":42.5},{\"id\":9,\"x\":0,\"y\":30,\"width\":5," \
    "\"height\":6,\"cx\":null,\"cy\":null,\"score\":null," \
    "\"confidence\":null,\"speed_kmh\":null}],\"in_view\":2,\"total\":5," \
    "\"flow_per_minute\":1.5,\"lines\":[{\"line\":1,\"pos\":3,\"neg\":1}," \
    "{\"line\":2,\"pos\":0,\"neg\":4}]}"
#define PLAIN_JSON "{\"frame\":%d,\"pts\":%s," \
    "\"tracks\":[],\"in_view\":null,\"total\":null," \
    "\"flow_per_minute\":null,\"lines\":[]}"

#define expect(format, frame, pts) g_strdup_printf (format, (gint) (frame), pts)

/* text is exactly want, and parses back to the same JSON. */
static void
assert_json (const gchar * text, const gchar * want)
{
  JsonParser *a = json_parser_new (), *b = json_parser_new ();
  GError *err = NULL;

  if (!json_parser_load_from_data (a, text, -1, &err))
    fail_msg ("not JSON: %s: %s", err->message, text);
  assert_true (json_parser_load_from_data (b, want, -1, NULL));
  assert_true (json_node_equal (json_parser_get_root (a),
          json_parser_get_root (b)));
  assert_string_equal (text, want);
  g_object_unref (a);
  g_object_unref (b);
}

static gint
json_frame (const gchar * text)
{
  JsonParser *p = json_parser_new ();
  gint frame;

  assert_true (json_parser_load_from_data (p, text, -1, NULL));
  frame = (gint) json_object_get_int_member (json_node_get_object
      (json_parser_get_root (p)), "frame");
  g_object_unref (p);
  return frame;
}

/* Pops the bus's messages of type (error, warning or info): how many, and
 * the first one's text must hold part (if not NULL). */
static guint
count_type (GstBus * bus, GstMessageType type, const gchar * part)
{
  gchar *text = NULL;
  guint n = (guint) gt_count_messages (bus, type, &text);

  if (part && n) {
    if (!text || !strstr (text, part))
      fail_msg ("\"%s\" does not say \"%s\"", text ? text : "", part);
  }
  g_free (text);
  return n;
}

/* The first warning on the bus, within 10 s (a loaded machine, valgrind);
 * its text must hold part.  Later ones stay on the bus. */
static void
wait_warning (GstBus * bus, const gchar * part)
{
  GstMessage *msg = gst_bus_timed_pop_filtered (bus, 10 * GST_SECOND,
      GST_MESSAGE_WARNING);
  GError *err = NULL;
  gchar *dbg = NULL;

  if (!msg)
    fail_msg ("no warning saying \"%s\"", part);
  gst_message_parse_warning (msg, &err, &dbg);
  if (!strstr (err->message, part))
    fail_msg ("\"%s\" does not say \"%s\"", err->message, part);
  g_error_free (err);
  g_free (dbg);
  gst_message_unref (msg);
}

/* ---- tests ---- */

static void
test_messages (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  gchar *addr, *want;
  GstBus *bus;

  (void) state;
  broker_start (&b, 0, NULL);
  sub = sub_new (b.port, NULL, NULL);
  addr = broker_address (b.port);
  h = publisher (&bus, "drone7", "broker", addr, "qos", 1, NULL);
  gst_harness_play (h);
  wait_connected (h->element, TRUE);

  gst_buffer_unref (gt_run (h, plain (GST_CLOCK_TIME_NONE)));
  gst_buffer_unref (gt_run (h, full (40 * GST_MSECOND)));
  gst_buffer_unref (gt_run (h, full (G_GUINT64_CONSTANT (86400000000000))));
  assert_int_equal (sub_wait (sub, 3), 3);
  g_usleep (100000);
  assert_int_equal (sub_wait (sub, 4), 3);

  assert_string_equal (sub_get (sub, 0)->topic, "libtrack/drone7");
  want = expect (PLAIN_JSON, 1, "null");
  assert_json (sub_get (sub, 0)->payload, want);
  g_free (want);
  want = expect (FULL_JSON, 2, "40000000");
  assert_json (sub_get (sub, 1)->payload, want);
  g_free (want);
  want = expect (FULL_JSON, 3, "86400000000000");
  assert_json (sub_get (sub, 2)->payload, want);
  g_free (want);
  assert_string_equal (sub_get (sub, 2)->topic, "libtrack/drone7");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);

  gst_harness_teardown (h);
  gst_object_unref (bus);
  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
}

static void
test_topic_set (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  gchar *addr, *want;
  guint i;

  (void) state;
  broker_start (&b, 0, NULL);
  sub = sub_new (b.port, NULL, NULL);
  addr = broker_address (b.port);
  h = publisher (NULL, NULL, "broker", addr, "topic", "city/fleet/drone-12",
      "client-id", "drone-12", "qos", 2, NULL);
  gst_harness_play (h);
  wait_connected (h->element, TRUE);
  for (i = 0; i < 20; i++)
    gst_buffer_unref (gt_run (h, plain (i * 40 * GST_MSECOND)));
  assert_int_equal (sub_wait (sub, 20), 20);
  for (i = 0; i < 20; i++) {
    gchar pts[32];

    g_snprintf (pts, sizeof pts, "%" G_GUINT64_FORMAT,
        (guint64) i * 40 * GST_MSECOND);
    want = expect (PLAIN_JSON, i + 1, pts);
    assert_string_equal (sub_get (sub, i)->topic, "city/fleet/drone-12");
    assert_json (sub_get (sub, i)->payload, want);
    g_free (want);
  }
  gst_harness_teardown (h);
  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
}

static void
test_password (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  GstBus *bus;
  gchar *addr, *pw = gt_path ("mosquitto-test.passwd");
  gchar *argv[] = { (gchar *) MOSQUITTO_PASSWD, (gchar *) "-c",
    (gchar *) "-b", pw, (gchar *) "drone", (gchar *) "s3cret", NULL
  };
  gint status = -1, i;
  gboolean c;

  (void) state;
  g_unlink (pw);
  assert_true (g_spawn_sync (NULL, argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL |
          G_SPAWN_STDERR_TO_DEV_NULL, NULL, NULL, NULL, NULL, &status, NULL));
  assert_int_equal (status, 0);
  broker_start (&b, 0, pw);
  sub = sub_new (b.port, "drone", "s3cret");
  addr = broker_address (b.port);

  /* The right password: the messages arrive. */
  h = publisher (&bus, "p1", "broker", addr, "username", "drone", "password",
      "s3cret", "qos", 1, NULL);
  gst_harness_play (h);
  wait_connected (h->element, TRUE);
  gst_buffer_unref (gt_run (h, full (0)));
  assert_int_equal (sub_wait (sub, 1), 1);
  assert_string_equal (sub_get (sub, 0)->topic, "libtrack/p1");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  gst_harness_teardown (h);
  gst_object_unref (bus);

  /* A wrong one: a warning, video flows, nothing arrives. */
  h = publisher (&bus, "p2", "broker", addr, "username", "drone", "password",
      "wrong", "qos", 1, NULL);
  gst_harness_play (h);
  for (i = 0; i < 100; i++) {
    gst_buffer_unref (gt_run (h, full (i * GST_MSECOND)));
    g_usleep (10000);
  }
  g_object_get (h->element, "connected", &c, NULL);
  assert_false (c);
  wait_warning (bus,
      "refused the connection: Connection Refused: not authorised");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  assert_int_equal (count_type (bus, GST_MESSAGE_ERROR, NULL), 0);
  assert_int_equal (sub_wait (sub, 2), 1);
  gst_harness_teardown (h);
  gst_object_unref (bus);

  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
  g_unlink (pw);
  g_free (pw);
}

/* The broker stopped mid-stream and started again on its port, with
 * queue_size messages kept from the gap. */
static void
restart (guint queue_size)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  GstBus *bus;
  gchar *addr, *want, pts[32];
  gint64 worst = 0;
  guint i, n, frame = 0, gap_end, j;

  broker_start (&b, 0, NULL);
  sub = sub_new (b.port, NULL, NULL);
  addr = broker_address (b.port);
  h = publisher (&bus, "r", "broker", addr, "qos", 1, "queue-size", queue_size,
      NULL);
  gst_harness_play (h);
  wait_connected (h->element, TRUE);
  for (i = 0; i < 10; i++)
    gst_buffer_unref (gt_run (h, plain (++frame * GST_MSECOND)));
  assert_int_equal (sub_wait (sub, 10), 10);
  sub_free (sub);

  broker_stop (&b);
  wait_connected (h->element, FALSE);
  wait_warning (bus, "Lost the connection to MQTT broker 127.0.0.1:");
  /* Frames flow, each push as quick as with a broker. */
  for (i = 0; i < 30; i++) {
    gint64 t0 = g_get_monotonic_time ();

    gst_buffer_unref (gt_run (h, plain (++frame * GST_MSECOND)));
    worst = MAX (worst, g_get_monotonic_time () - t0);
    g_usleep (20000);
  }
  /* Generous: the point is that nothing waits for the network. */
  assert_true (worst < 100000);
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);

  broker_start (&b, b.port, NULL);
  sub = sub_new (b.port, NULL, NULL);
  /* Back (its back-off: < 1 s here); what the queue kept goes out then. */
  wait_connected (h->element, TRUE);
  gap_end = frame;
  gst_buffer_unref (gt_run (h, plain (++frame * GST_MSECOND)));
  n = MIN (queue_size, gap_end - 10) + 1;
  assert_int_equal (sub_wait (sub, n), n);
  g_usleep (200000);
  assert_int_equal (sub_wait (sub, n + 1), n);
  /* The newest queue_size of the gap, oldest first, then the new one. */
  for (j = 0; j < n; j++) {
    gint f = frame - n + 1 + j;

    g_snprintf (pts, sizeof pts, "%" G_GUINT64_FORMAT,
        (guint64) f * GST_MSECOND);
    want = expect (PLAIN_JSON, f, pts);
    assert_json (sub_get (sub, j)->payload, want);
    g_free (want);
  }
  assert_int_equal (count_type (bus, GST_MESSAGE_INFO,
          "Connected to MQTT broker 127.0.0.1:"), 1);
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  assert_int_equal (count_type (bus, GST_MESSAGE_ERROR, NULL), 0);

  gst_harness_teardown (h);
  gst_object_unref (bus);
  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
}

static void
test_restart_queued (void **state)
{
  (void) state;
  restart (5);
}

static void
test_restart_unqueued (void **state)
{
  (void) state;
  restart (0);
}

/* No broker at start, then one: a warning, frames flow, and what the
 * queue kept arrives once it is there. */
static void
test_down_at_start (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  GstBus *bus;
  gchar *addr;
  guint i;
  gint port = free_port ();

  (void) state;
  addr = broker_address (port);
  h = publisher (&bus, "d", "broker", addr, "queue-size", 3, NULL);
  gst_harness_play (h);
  for (i = 0; i < 50; i++) {
    gst_buffer_unref (gt_run (h, plain (i)));
    g_usleep (20000);
  }
  wait_warning (bus, "Could not connect to MQTT broker 127.0.0.1:");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  broker_start (&b, port, NULL);
  sub = sub_new (port, NULL, NULL);
  wait_connected (h->element, TRUE);
  gst_buffer_unref (gt_run (h, plain (50)));
  assert_int_equal (sub_wait (sub, 4), 4);
  for (i = 0; i < 4; i++)
    assert_int_equal (json_frame (sub_get (sub, i)->payload), 48 + i);
  gst_harness_teardown (h);
  gst_object_unref (bus);
  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
}

/* A "broker" that takes the TCP connection and never answers. */
static void
test_stalled_broker (void **state)
{
  struct sockaddr_in a = { .sin_family = AF_INET };
  socklen_t len = sizeof a;
  int fd = socket (AF_INET, SOCK_STREAM, 0);
  GstHarness *h;
  GstBus *bus;
  gchar *addr;
  gint64 worst = 0, start;
  guint i;

  (void) state;
  a.sin_addr.s_addr = htonl (INADDR_LOOPBACK);
  assert_int_equal (bind (fd, (struct sockaddr *) &a, sizeof a), 0);
  assert_int_equal (listen (fd, 8), 0);
  assert_int_equal (getsockname (fd, (struct sockaddr *) &a, &len), 0);
  addr = broker_address (ntohs (a.sin_port));
  h = publisher (&bus, "s", "broker", addr, "queue-size", 1000, NULL);
  gst_harness_play (h);
  start = g_get_monotonic_time ();
  for (i = 0; g_get_monotonic_time () - start < 3 * G_USEC_PER_SEC; i++) {
    gint64 t0 = g_get_monotonic_time ();

    gst_buffer_unref (gt_run (h, full (i)));
    worst = MAX (worst, g_get_monotonic_time () - t0);
    g_usleep (5000);
  }
  assert_true (worst < 100000);
  wait_warning (bus, "does not answer");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  gst_harness_teardown (h);
  gst_object_unref (bus);
  close (fd);
  g_free (addr);
}

static void
test_bad_broker (void **state)
{
  const gchar *bad[] = { "", "host:", "host:0", "host:65536", "host:x",
    ":1883", "::1", "[::1", "[]:1883", "[::1]x", "[127.0.0.1]:1883",
    "a b:1883", "host:1883/x"
  };
  guint i;

  (void) state;
  for (i = 0; i < G_N_ELEMENTS (bad); i++) {
    GstElement *p = gt_parse ("fakesrc num-buffers=3 ! trackpublish name=t "
        "! fakesink");
    GstElement *t = gst_bin_get_by_name (GST_BIN (p), "t");
    GtLaunch run;
    gchar *want = g_strdup_printf ("Broker address \"%s\" is not", bad[i]);

    g_object_set (t, "broker", bad[i], NULL);
    gst_object_unref (t);
    gt_launch_pipeline (p, 5000, 5000, &run);
    assert_true (run.errors->len >= 1);
    if (!strstr (gt_launch_error (&run, 0)->text, want))
      fail_msg ("%s: %s", bad[i], gt_launch_error (&run, 0)->text);
    assert_true (run.stopped);
    gt_launch_clear (&run);
    g_free (want);
  }
}

/* openssl with args in the test's directory; FALSE if it failed. */
static gboolean
openssl (const gchar * args)
{
  gchar *dir = gt_path (""), *cmd = g_strdup_printf ("openssl %s", args);
  gchar **argv = NULL;
  gint status = -1;
  gboolean ok;

  ok = g_shell_parse_argv (cmd, NULL, &argv, NULL) &&
      g_spawn_sync (dir, argv, NULL, G_SPAWN_SEARCH_PATH |
      G_SPAWN_STDOUT_TO_DEV_NULL | G_SPAWN_STDERR_TO_DEV_NULL, NULL, NULL,
      NULL, NULL, &status, NULL) && status == 0;
  g_strfreev (argv);
  g_free (cmd);
  g_free (dir);
  return ok;
}

/* A broker with a plain listener (the subscriber's) and a TLS one whose
 * certificate, for IP 127.0.0.1, a CA of the test's signs: the element
 * with that CA publishes over TLS; with another CA it cannot, which is a
 * warning while the video flows. */
static void
test_tls (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GstHarness *h;
  GstBus *bus;
  gchar *more, *addr, *ca, *other, *cert, *key, *want;
  gchar *ext = gt_path ("tls-ext.cnf");
  gint tls_port = free_port (), i;
  gboolean c;

  (void) state;
  if (!openssl ("req -x509 -newkey rsa:2048 -nodes -keyout tls-ca.key "
          "-out tls-ca.pem -days 2 -subj /CN=libtrack-test-CA") ||
      !openssl ("req -x509 -newkey rsa:2048 -nodes -keyout tls-other.key "
          "-out tls-other.pem -days 2 -subj /CN=another-CA") ||
      !openssl ("req -newkey rsa:2048 -nodes -keyout tls-server.key "
          "-out tls-server.csr -subj /CN=127.0.0.1") ||
      !g_file_set_contents (ext, "subjectAltName=IP:127.0.0.1\n", -1,
          NULL) ||
      !openssl ("x509 -req -in tls-server.csr -CA tls-ca.pem -CAkey "
          "tls-ca.key -CAcreateserial -out tls-server.pem -days 2 "
          "-extfile tls-ext.cnf")) {
    print_message ("openssl could not make the certificates: skipped\n");
    skip ();
  }
  ca = gt_path ("tls-ca.pem");
  other = gt_path ("tls-other.pem");
  cert = gt_path ("tls-server.pem");
  key = gt_path ("tls-server.key");
  /* mosquitto started as root reads them as user mosquitto. */
  assert_int_equal (g_chmod (key, 0644), 0);
  more = g_strdup_printf ("listener %d 127.0.0.1\ncafile %s\ncertfile %s\n"
      "keyfile %s\n", tls_port, ca, cert, key);
  broker_start_with (&b, 0, NULL, more);
  for (i = 0; i < 500 && !port_accepts (tls_port); i++)
    g_usleep (10000);
  sub = sub_new (b.port, NULL, NULL);
  addr = broker_address (tls_port);

  h = publisher (&bus, "tls", "broker", addr, "tls-ca-file", ca, "qos", 1,
      NULL);
  gst_harness_play (h);
  wait_connected (h->element, TRUE);
  gst_buffer_unref (gt_run (h, full (0)));
  assert_int_equal (sub_wait (sub, 1), 1);
  assert_string_equal (sub_get (sub, 0)->topic, "libtrack/tls");
  want = expect (FULL_JSON, 1, "0");
  assert_json (sub_get (sub, 0)->payload, want);
  g_free (want);
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  gst_harness_teardown (h);
  gst_object_unref (bus);

  h = publisher (&bus, "tls2", "broker", addr, "tls-ca-file", other, NULL);
  gst_harness_play (h);
  for (i = 0; i < 100; i++) {
    gst_buffer_unref (gt_run (h, plain (i)));
    g_usleep (10000);
  }
  g_object_get (h->element, "connected", &c, NULL);
  assert_false (c);
  wait_warning (bus, "MQTT broker 127.0.0.1:");
  assert_int_equal (count_type (bus, GST_MESSAGE_WARNING, NULL), 0);
  assert_int_equal (count_type (bus, GST_MESSAGE_ERROR, NULL), 0);
  assert_int_equal (sub_wait (sub, 2), 1);
  gst_harness_teardown (h);
  gst_object_unref (bus);

  sub_free (sub);
  broker_clear (&b);
  g_free (addr);
  g_free (more);
  g_free (ca);
  g_free (other);
  g_free (cert);
  g_free (key);
  g_free (ext);
}

/* TLS files that cannot be used: an error at start naming them. */
static void
test_bad_tls (void **state)
{
  GstElement *p = gt_parse ("fakesrc num-buffers=3 ! trackpublish name=t "
      "tls-ca-file=/nonexistent/ca.pem ! fakesink");
  GtLaunch run;

  (void) state;
  gt_launch_pipeline (p, 5000, 5000, &run);
  assert_int_equal (run.errors->len, 1);
  if (!strstr (gt_launch_error (&run, 0)->text,
          "TLS settings not accepted (tls-ca-file \"/nonexistent/ca.pem\""))
    fail_msg ("%s", gt_launch_error (&run, 0)->text);
  assert_true (run.stopped);
  gt_launch_clear (&run);
}

static void
test_good_addresses (void **state)
{
  /* No name that needs a DNS server: the machine may have none. */
  const gchar *good[] = { "localhost", "localhost:1", "[::1]", "[::1]:8883",
    "127.0.0.1:65535"
  };
  guint i;

  (void) state;
  for (i = 0; i < G_N_ELEMENTS (good); i++) {
    GtLaunch run;
    gchar *d = g_strdup_printf ("fakesrc num-buffers=3 ! trackpublish "
        "broker=\"%s\" queue-size=0 ! fakesink", good[i]);

    gt_launch (d, 5000, 5000, &run);
    if (run.errors->len)
      fail_msg ("%s: %s", good[i], gt_launch_error (&run, 0)->text);
    assert_true (run.eos);
    assert_true (run.stopped);
    gt_launch_clear (&run);
    g_free (d);
  }
}

static void
test_location (void **state)
{
  gchar *path = gt_path ("trackpublish.jsonl");
  GstHarness *h;
  gchar **lines, *want;

  (void) state;
  g_unlink (path);
  h = publisher (NULL, "f", "location", path, "broker", "not an address", NULL);
  gst_harness_play (h);
  gst_buffer_unref (gt_run (h, plain (GST_CLOCK_TIME_NONE)));
  gst_buffer_unref (gt_run (h, full (40 * GST_MSECOND)));
  gst_buffer_unref (gt_run (h, plain (80 * GST_MSECOND)));
  gst_harness_teardown (h);
  lines = gt_read_lines (path);
  assert_int_equal (g_strv_length (lines), 3);
  want = expect (PLAIN_JSON, 1, "null");
  assert_json (lines[0], want);
  g_free (want);
  want = expect (FULL_JSON, 2, "40000000");
  assert_json (lines[1], want);
  g_free (want);
  want = expect (PLAIN_JSON, 3, "80000000");
  assert_json (lines[2], want);
  g_free (want);
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

/* videotestsrc ! vehicleextract ! templatetrack ! trackpublish: what the
 * broker delivers is what the same element writes to a file. */
static void
test_pipeline (void **state)
{
  Broker b = { 0 };
  Sub *sub;
  GtLaunch run;
  gchar *d, *path = gt_path ("trackpublish-pipeline.jsonl"), **lines;
  guint i, tracked = 0;

  (void) state;
  broker_start (&b, 0, NULL);
  sub = sub_new (b.port, NULL, NULL);
  d = g_strdup_printf ("videotestsrc pattern=ball foreground-color=0xffff2020 "
      "background-color=0xff808080 num-buffers=40 ! video/x-raw,format=RGB,"
      "width=320,height=240 ! vehicleextract min-width=8 min-height=8 ! "
      "templatetrack ! trackpublish broker=127.0.0.1:%d qos=1 name=uav ! "
      "trackpublish location=%s ! fakesink", b.port, path);
  gt_launch (d, 20000, 5000, &run);
  assert_int_equal (run.errors->len, 0);
  assert_true (run.eos);
  assert_int_equal (sub_wait (sub, 40), 40);
  lines = gt_read_lines (path);
  assert_int_equal (g_strv_length (lines), 40);
  for (i = 0; i < 40; i++) {
    assert_string_equal (sub_get (sub, i)->topic, "libtrack/uav");
    assert_json (sub_get (sub, i)->payload, lines[i]);
    assert_int_equal (json_frame (lines[i]), i + 1);
    if (strstr (lines[i], "\"tracks\":[{\"id\":1,") &&
        strstr (lines[i], "\"in_view\":1,\"total\":1,"))
      tracked++;
  }
  /* The ball is tracked from the first frame to the last. */
  assert_int_equal (tracked, 40);
  g_strfreev (lines);
  gt_launch_clear (&run);
  sub_free (sub);
  broker_clear (&b);
  g_unlink (path);
  g_free (path);
  g_free (d);
}

static void
test_no_glib_criticals (void **state)
{
  (void) state;
  assert_int_equal (gt_criticals (), 0);
}

/* What templatetrack gives trackpublish since issue 12: two scripted
 * targets (tests/gst/test-lines.c's) crossing a count line both ways at
 * 3 m/s, with metres-per-pixel: the JSON's lines and speed_kmh. */
static void
test_lines_and_speed (void **state)
{
  gchar *path = gt_path ("trackpublish-lines.jsonl"), *d, **lines, *want;
  gchar speed[G_ASCII_DTOSTR_BUF_SIZE];
  GstHarness *h;
  gint k;

  (void) state;
  g_unlink (path);
  d = g_strdup_printf ("templatetrack targets=\"40,20;120,44\" "
      "lines=\"80,0,80,63\" metres-per-pixel=0.25 ! trackpublish "
      "location=\"%s\"", path);
  h = gst_harness_new_parse (d);
  g_free (d);
  d = gt_caps (GST_VIDEO_FORMAT_GRAY8, 160, 64);
  gst_harness_set_src_caps_str (h, d);
  g_free (d);
  for (k = 0; k < 15; k++) {
    const gint px[2] = { 28 + 3 * k, 108 - 3 * k }, py[2] = { 8, 32 };
    GstBuffer *buf = gt_squares (GST_VIDEO_FORMAT_GRAY8, 160, 64, 2, px, py,
        24);

    GST_BUFFER_PTS (buf) = (GstClockTime) k * GST_SECOND / 4;
    gst_buffer_unref (gt_run (h, buf));
  }
  gst_harness_teardown (h);
  lines = gt_read_lines (path);
  assert_int_equal (g_strv_length (lines), 15);
  /* No speed on the first frame (one position); nothing crossed yet. */
  assert_json (lines[0], "{\"frame\":1,\"pts\":0,\"tracks\":[{\"id\":1,"
      "\"x\":32,\"y\":12,\"width\":16,\"height\":16,\"cx\":40,\"cy\":20,"
      "\"score\":0.0,\"confidence\":1.0,\"speed_kmh\":null},{\"id\":2,"
      "\"x\":112,\"y\":36,\"width\":16,\"height\":16,\"cx\":120,\"cy\":44,"
      "\"score\":0.0,\"confidence\":1.0,\"speed_kmh\":null}],\"in_view\":2,"
      "\"total\":2,\"flow_per_minute\":0.0,\"lines\":[{\"line\":1,"
      "\"pos\":0,\"neg\":0}]}");
  /* Frame 15: track 1 went 79 -> 82 (neg), track 2 81 -> 78 (pos). */
  g_ascii_dtostr (speed, sizeof speed, 3.0 * 3.6);
  want = g_strdup_printf ("{\"frame\":15,\"pts\":3500000000,\"tracks\":"
      "[{\"id\":1,\"x\":74,\"y\":12,\"width\":16,\"height\":16,\"cx\":82,"
      "\"cy\":20,\"score\":0.0,\"confidence\":1.0,\"speed_kmh\":%s},"
      "{\"id\":2,\"x\":70,\"y\":36,\"width\":16,\"height\":16,\"cx\":78,"
      "\"cy\":44,\"score\":0.0,\"confidence\":1.0,\"speed_kmh\":%s}],"
      "\"in_view\":2,\"total\":2,\"flow_per_minute\":0.0,\"lines\":"
      "[{\"line\":1,\"pos\":1,\"neg\":1}]}", speed, speed);
  assert_json (lines[14], want);
  g_free (want);
  g_strfreev (lines);
  g_unlink (path);
  g_free (path);
}

int
main (void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test (test_messages),
    cmocka_unit_test (test_topic_set),
    cmocka_unit_test (test_password),
    cmocka_unit_test (test_restart_queued),
    cmocka_unit_test (test_restart_unqueued),
    cmocka_unit_test (test_down_at_start),
    cmocka_unit_test (test_stalled_broker),
    cmocka_unit_test (test_bad_broker),
    cmocka_unit_test (test_tls),
    cmocka_unit_test (test_bad_tls),
    cmocka_unit_test (test_good_addresses),
    cmocka_unit_test (test_location),
    cmocka_unit_test (test_pipeline),
    cmocka_unit_test (test_lines_and_speed),
    cmocka_unit_test (test_no_glib_criticals),
  };

  signal (SIGPIPE, SIG_IGN);
  atexit (kill_live);
  mosquitto_lib_init ();
  gt_init ("trackpublish");
  return cmocka_run_group_tests (tests, NULL, NULL);
}
