/* bench-mqtt: what publishing the tracks costs (bench/mqtt.sh runs it
 * against a local mosquitto it starts).
 *
 * 1. The cost per buffer inside trackpublish: buffers with 0, 5 and 50
 *    "track" metas and a traffic meta pushed from this thread straight into
 *    `ELEMENT ! fakesink` (the element runs in this thread), for identity
 *    (the pass-through's floor), trackpublish location=/dev/null (the JSON
 *    and a write) and trackpublish to the broker at QoS 0 and 1.  CPU us
 *    per buffer of the pushing thread (what the video pays) and of the
 *    whole process per message the subscriber received (with libmosquitto's
 *    network thread).
 * 2. The rest of the pipeline: vehicleextract ! templatetrack at 640x480
 *    (a car driving through 150 frames), the same way, with and without
 *    trackpublish at the end.
 * 3. The most messages a second the broker takes from N = 1, 8, 32
 *    pipelines, each a thread with its own trackpublish (QoS 0 and 1,
 *    queue-size 100, 5 tracks a message), pushing as fast as they can for
 *    a few seconds; what one subscriber (QoS matching) receives.
 *
 * Usage: bench-mqtt --port PORT [--seconds S]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <glib/gstdio.h>

#include <gst/gst.h>
#include <gst/video/video.h>
#include <mosquitto.h>

#include "bench-common.h"

static int port;
static double seconds = 3.0;

/* CPU microseconds of this thread (1) or the whole process (0). */
static double
cpu_us(int thread)
{
    return bench_cpu_seconds(thread) * 1e6;
}

/* ---- a subscriber counting messages ---- */

typedef struct {
    struct mosquitto *mosq;
    GMutex lock;
    guint64 count;
    gboolean subscribed;
} Sub;

static void
sub_message(struct mosquitto *m, void *data, const struct mosquitto_message *msg)
{
    Sub *s = data;

    (void)m;
    (void)msg;
    g_mutex_lock(&s->lock);
    s->count++;
    g_mutex_unlock(&s->lock);
}

static void
sub_subscribe(struct mosquitto *m, void *data, int mid, int n, const int *q)
{
    Sub *s = data;

    (void)m;
    (void)mid;
    (void)n;
    (void)q;
    g_mutex_lock(&s->lock);
    s->subscribed = TRUE;
    g_mutex_unlock(&s->lock);
}

static guint64
sub_count(Sub *s)
{
    guint64 n;

    g_mutex_lock(&s->lock);
    n = s->count;
    g_mutex_unlock(&s->lock);
    return n;
}

static int
sub_open(Sub *s, int qos)
{
    int i;

    memset(s, 0, sizeof *s);
    g_mutex_init(&s->lock);
    s->mosq = mosquitto_new(NULL, true, s);
    mosquitto_message_callback_set(s->mosq, sub_message);
    mosquitto_subscribe_callback_set(s->mosq, sub_subscribe);
    if (mosquitto_connect(s->mosq, "127.0.0.1", port, 60) != MOSQ_ERR_SUCCESS ||
        mosquitto_subscribe(s->mosq, NULL, "bench/#", qos) != MOSQ_ERR_SUCCESS ||
        mosquitto_loop_start(s->mosq) != MOSQ_ERR_SUCCESS) {
        fprintf(stderr, "bench-mqtt: no broker on 127.0.0.1:%d\n", port);
        return -1;
    }
    for (i = 0; i < 500; i++) {
        gboolean done;

        g_mutex_lock(&s->lock);
        done = s->subscribed;
        g_mutex_unlock(&s->lock);
        if (done)
            return 0;
        g_usleep(10000);
    }
    fprintf(stderr, "bench-mqtt: the broker did not confirm the subscription\n");
    return -1;
}

static void
sub_close(Sub *s)
{
    mosquitto_disconnect(s->mosq);
    mosquitto_loop_stop(s->mosq, false);
    mosquitto_destroy(s->mosq);
    g_mutex_clear(&s->lock);
}

/* Waits until the count stops growing (200 ms without a message). */
static guint64
sub_settle(Sub *s)
{
    guint64 last = sub_count(s), now;

    for (;;) {
        g_usleep(200000);
        now = sub_count(s);
        if (now == last)
            return now;
        last = now;
    }
}

/* ---- an element fed from this thread ---- */

typedef struct {
    GstElement *pipe, *first;
    GstPad *src;
} Chain;

static int
chain_open(Chain *c, const char *desc)
{
    GError *err = NULL;
    GstPad *sink;
    GstCaps *caps;
    GstSegment seg;

    c->pipe = gst_parse_launch(desc, &err);
    if (!c->pipe) {
        fprintf(stderr, "bench-mqtt: %s: %s\n", desc, err->message);
        g_error_free(err);
        return -1;
    }
    c->first = gst_bin_get_by_name(GST_BIN(c->pipe), "first");
    c->src = gst_pad_new("src", GST_PAD_SRC);
    sink = gst_element_get_static_pad(c->first, "sink");
    gst_pad_link(c->src, sink);
    gst_object_unref(sink);
    gst_pad_set_active(c->src, TRUE);
    if (gst_element_set_state(c->pipe, GST_STATE_PLAYING) ==
        GST_STATE_CHANGE_FAILURE) {
        fprintf(stderr, "bench-mqtt: %s does not play\n", desc);
        return -1;
    }
    gst_element_get_state(c->pipe, NULL, NULL, 5 * GST_SECOND);
    gst_pad_push_event(c->src, gst_event_new_stream_start("bench"));
    caps = gst_caps_from_string("video/x-raw,format=RGB,width=640,height=480,"
                                "framerate=25/1");
    gst_pad_push_event(c->src, gst_event_new_caps(caps));
    gst_caps_unref(caps);
    gst_segment_init(&seg, GST_FORMAT_TIME);
    gst_pad_push_event(c->src, gst_event_new_segment(&seg));
    return 0;
}

static void
chain_close(Chain *c)
{
    gst_element_set_state(c->pipe, GST_STATE_NULL);
    gst_pad_set_active(c->src, FALSE);
    gst_object_unref(c->src);
    gst_object_unref(c->first);
    gst_object_unref(c->pipe);
}

static gboolean
wait_connected(GstElement *e)
{
    gboolean c = FALSE;
    int i;

    for (i = 0; i < 500 && !c; i++) {
        g_object_get(e, "connected", &c, NULL);
        if (!c)
            g_usleep(10000);
    }
    return c;
}

/* A buffer as templatetrack leaves it: tracks with their parameters and
 * the frame's traffic meta. */
static GstBuffer *
make_buffer(int tracks)
{
    GstBuffer *buf = gst_buffer_new_allocate(NULL, 16, NULL);
    GstCustomMeta *meta;
    int i;

    for (i = 0; i < tracks; i++) {
        GstVideoRegionOfInterestMeta *roi =
            gst_buffer_add_video_region_of_interest_meta(
                buf, "track", 10 * i, 7 * i, 24, 24);

        roi->id = i + 1;
        gst_video_region_of_interest_meta_add_param(
            roi, gst_structure_new("libtrack/track", "id", G_TYPE_INT, i + 1,
                                   "x", G_TYPE_INT, 10 * i + 12, "y",
                                   G_TYPE_INT, 7 * i + 12, "score",
                                   G_TYPE_DOUBLE, 4.125 + i, NULL));
    }
    meta = gst_buffer_add_custom_meta(buf, "LtTrafficMeta");
    if (meta)
        gst_structure_set(gst_custom_meta_get_structure(meta), "in-view",
                          G_TYPE_INT, tracks, "total", G_TYPE_INT64,
                          (gint64)tracks * 3, "flow", G_TYPE_DOUBLE, 12.5,
                          NULL);
    GST_BUFFER_PTS(buf) = 40 * GST_MSECOND;
    return buf;
}

/* ---- 1. cost per buffer ---- */

static int
cost(void)
{
    static const int tracks[] = {0, 5, 50};
    static const char *const names[] = {"identity (floor)",
                                        "trackpublish location=/dev/null",
                                        "trackpublish broker, QoS 0",
                                        "trackpublish broker, QoS 1"};
    const int pushes = 3000;
    unsigned t, k;

    printf("### trackpublish: CPU per buffer, pushed from one thread\n\n");
    printf("%d buffers a run; 'element' is the pushing thread's CPU (the\n"
           "element and fakesink run in it), the least of 3 runs;\n"
           "'process' the whole process's CPU per message the subscriber\n"
           "received in a 4th run (libmosquitto's network thread and the\n"
           "subscriber's included, the broker not).\n\n",
           pushes);
    printf("| tracks | element | bytes/message | element us/buffer | "
           "process us/message | received |\n|---|---|---|---|---|---|\n");
    for (t = 0; t < G_N_ELEMENTS(tracks); t++) {
        for (k = 0; k < G_N_ELEMENTS(names); k++) {
            char desc[256];
            Chain c;
            Sub s;
            GstBuffer *buf;
            double t0, p0, el, proc;
            guint64 got = 0, before = 0;
            gsize bytes = 0;
            char size[32] = "";
            int i, r;

            if (k == 0)
                snprintf(desc, sizeof desc,
                         "identity name=first ! fakesink sync=false async=false");
            else if (k == 1)
                snprintf(desc, sizeof desc,
                         "trackpublish name=first location=/dev/null ! "
                         "fakesink sync=false async=false");
            else
                snprintf(desc, sizeof desc,
                         "trackpublish name=first broker=127.0.0.1:%d "
                         "topic=bench/cost qos=%d queue-size=%d ! fakesink "
                         "sync=false",
                         port, k == 2 ? 0 : 1, 4 * pushes);
            if (k >= 2 && sub_open(&s, k == 2 ? 0 : 1) < 0)
                return -1;
            if (chain_open(&c, desc) < 0)
                return -1;
            if (k >= 2 && !wait_connected(c.first)) {
                fprintf(stderr, "bench-mqtt: not connected\n");
                return -1;
            }
            buf = make_buffer(tracks[t]);
            for (i = 0; i < 100; i++)
                gst_pad_push(c.src, gst_buffer_ref(buf));
            /* The streaming side: the least of 3 runs (others share the
             * machine); the whole process over one more run, below. */
            el = 1e300;
            for (r = 0; r < 3; r++) {
                t0 = cpu_us(1);
                for (i = 0; i < pushes; i++)
                    gst_pad_push(c.src, gst_buffer_ref(buf));
                el = MIN(el, cpu_us(1) - t0);
            }
            if (k >= 2)
                before = sub_settle(&s);
            p0 = cpu_us(0);
            for (i = 0; i < pushes; i++)
                gst_pad_push(c.src, gst_buffer_ref(buf));
            if (k >= 2) {
                got = sub_settle(&s) - before;
                /* The subscriber's own thread is in the process too; it
                 * is counted (it is what a ground station pays). */
                proc = cpu_us(0) - p0;
            } else {
                proc = cpu_us(0) - p0;
                got = pushes;
            }
            if (k == 1) {
                /* The size of one message, from the file writer's output. */
                char *tmp = g_build_filename(g_get_tmp_dir(),
                                             "bench-mqtt.jsonl", NULL);
                char d2[512], *text = NULL;
                Chain c2;

                snprintf(d2, sizeof d2,
                         "trackpublish name=first location=%s ! fakesink async=false", tmp);
                if (chain_open(&c2, d2) == 0) {
                    gst_pad_push(c2.src, gst_buffer_ref(buf));
                    chain_close(&c2);
                    if (g_file_get_contents(tmp, &text, &bytes, NULL))
                        bytes = bytes > 0 ? bytes - 1 : 0;
                    g_free(text);
                }
                g_unlink(tmp);
                g_free(tmp);
            }
            if (k == 1)
                snprintf(size, sizeof size, "%zu", (size_t)bytes);
            printf("| %d | %s | %s | %.2f | %.2f | %" G_GUINT64_FORMAT "/%d |\n",
                   tracks[t], names[k], k == 1 ? size : "", el / pushes,
                   got ? proc / got : 0.0, got, pushes);
            gst_buffer_unref(buf);
            chain_close(&c);
            if (k >= 2)
                sub_close(&s);
        }
    }
    printf("\n");
    return 0;
}

/* ---- 2. the rest of the pipeline ---- */

/* 640x480 RGB frames, grey with a red 24x24 car driving right. */
static GstBuffer *
car_frame(int i)
{
    GstBuffer *buf = gst_buffer_new_allocate(NULL, 640 * 480 * 3, NULL);
    GstMapInfo map;
    int x, y;

    gst_buffer_map(buf, &map, GST_MAP_WRITE);
    memset(map.data, 128, map.size);
    for (y = 200; y < 224; y++)
        for (x = 100 + 3 * i; x < 124 + 3 * i; x++) {
            guint8 *p = map.data + (y * 640 + x) * 3;

            p[0] = 230;
            p[1] = 30;
            p[2] = 30;
        }
    gst_buffer_unmap(buf, &map);
    GST_BUFFER_PTS(buf) = i * 40 * GST_MSECOND;
    return buf;
}

/* Thread CPU us per frame of desc fed the frames (the least of 3 runs). */
static double
frames_us(const char *desc, int frames)
{
    double best = 1e300;
    int r, i;

    for (r = 0; r < 3; r++) {
        GstBuffer **bufs = g_new(GstBuffer *, frames);
        Chain c;
        double t0;

        for (i = 0; i < frames; i++)
            bufs[i] = car_frame(i);
        if (chain_open(&c, desc) < 0)
            return -1;
        t0 = cpu_us(1);
        for (i = 0; i < frames; i++)
            gst_pad_push(c.src, bufs[i]);
        best = MIN(best, cpu_us(1) - t0);
        chain_close(&c);
        g_free(bufs);
    }
    return best / frames;
}

static int
rest(void)
{
    const int frames = 150;
    char desc[256];
    double floor_us, track, file, mqtt;

    floor_us = frames_us("identity name=first ! fakesink sync=false "
                         "async=false", frames);
    track = frames_us("vehicleextract name=first min-width=8 min-height=8 ! "
                      "templatetrack ! fakesink sync=false async=false",
                      frames);
    file = frames_us("vehicleextract name=first min-width=8 min-height=8 ! "
                     "templatetrack ! trackpublish location=/dev/null ! "
                     "fakesink sync=false async=false", frames);
    snprintf(desc, sizeof desc,
             "vehicleextract name=first min-width=8 min-height=8 ! "
             "templatetrack ! trackpublish broker=127.0.0.1:%d "
             "topic=bench/pipe ! fakesink sync=false async=false", port);
    mqtt = frames_us(desc, frames);
    if (floor_us < 0 || track < 0 || file < 0 || mqtt < 0)
        return -1;
    printf("### Beside the rest of the pipeline: 640x480 RGB, one car\n\n");
    printf("%d frames pushed from one thread (every element runs in it), its "
           "CPU us per frame, the least of 3 runs.\n\n", frames);
    printf("| pipeline | us/frame |\n|---|---|\n");
    printf("| identity ! fakesink (floor) | %.1f |\n", floor_us);
    printf("| vehicleextract ! templatetrack ! fakesink | %.1f |\n", track);
    printf("| ... ! trackpublish location=/dev/null ! fakesink | %.1f |\n",
           file);
    printf("| ... ! trackpublish broker (QoS 0) ! fakesink | %.1f |\n\n",
           mqtt);
    return 0;
}

/* ---- 3. messages a second from N pipelines ---- */

typedef struct {
    Chain chain;
    GThread *thread;
    volatile gint *go, *stop;
    guint64 pushed;
} Pusher;

static gpointer
push_loop(gpointer data)
{
    Pusher *p = data;
    GstBuffer *buf = make_buffer(5);

    while (!g_atomic_int_get(p->go))
        g_usleep(1000);
    while (!g_atomic_int_get(p->stop)) {
        gst_pad_push(p->chain.src, gst_buffer_ref(buf));
        p->pushed++;
    }
    gst_buffer_unref(buf);
    return NULL;
}

static int
rate(void)
{
    static const int ns[] = {1, 8, 32};
    unsigned i;
    int qos;

    printf("### One local mosquitto, N pipelines pushing as fast as they "
           "can, %.0f s\n\n", seconds);
    printf("Each pipeline a thread with its own trackpublish (queue-size "
           "100, at most 1000 messages with libmosquitto; beyond, the "
           "oldest are dropped), 5 tracks a message; one subscriber.\n\n");
    printf("| N | QoS | pushed/s | received/s | received/s per pipeline |\n"
           "|---|---|---|---|---|\n");
    for (qos = 0; qos <= 1; qos++) {
        for (i = 0; i < G_N_ELEMENTS(ns); i++) {
            int n = ns[i], j;
            Pusher *ps = g_new0(Pusher, n);
            gint go = 0, stop = 0;
            Sub s;
            guint64 before, after, pushed = 0;
            gint64 t0, t1;

            if (sub_open(&s, qos) < 0)
                return -1;
            for (j = 0; j < n; j++) {
                char desc[256];

                snprintf(desc, sizeof desc,
                         "trackpublish name=first broker=127.0.0.1:%d "
                         "topic=bench/rate/%d qos=%d ! fakesink sync=false async=false",
                         port, j, qos);
                if (chain_open(&ps[j].chain, desc) < 0 ||
                    !wait_connected(ps[j].chain.first))
                    return -1;
                ps[j].go = &go;
                ps[j].stop = &stop;
                ps[j].thread = g_thread_new("pusher", push_loop, &ps[j]);
            }
            before = sub_count(&s);
            t0 = g_get_monotonic_time();
            g_atomic_int_set(&go, 1);
            g_usleep((gulong)(seconds * 1e6));
            after = sub_count(&s);
            g_atomic_int_set(&stop, 1);
            t1 = g_get_monotonic_time();
            for (j = 0; j < n; j++) {
                g_thread_join(ps[j].thread);
                pushed += ps[j].pushed;
            }
            for (j = 0; j < n; j++)
                chain_close(&ps[j].chain);
            sub_close(&s);
            {
                double dt = (t1 - t0) / 1e6;

                printf("| %d | %d | %.0f | %.0f | %.0f |\n", n, qos,
                       pushed / dt, (after - before) / dt,
                       (after - before) / dt / n);
            }
            fflush(stdout);
            g_free(ps);
        }
    }
    printf("\n");
    return 0;
}

int
main(int argc, char **argv)
{
    int i;

    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--port") && i + 1 < argc)
            port = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc)
            seconds = atof(argv[++i]);
        else {
            fprintf(stderr, "usage: bench-mqtt --port PORT [--seconds S]\n");
            return 2;
        }
    }
    if (port <= 0 || port > 65535 || seconds <= 0) {
        fprintf(stderr, "bench-mqtt: --port 1..65535 and --seconds > 0\n");
        return 2;
    }
    bench_gst_env();
    gst_init(NULL, NULL);
    mosquitto_lib_init();
    if (!gst_element_factory_find("trackpublish")) {
        fprintf(stderr, "bench-mqtt: no trackpublish element\n");
        return 1;
    }
    /* Loads the plugin, which registers LtTrafficMeta. */
    gst_object_unref(gst_element_factory_make("trackpublish", NULL));
    printf("## MQTT publishing (bench/mqtt.sh): %s, %d cores, load %s\n\n",
           bench_cpu_name(), (int)sysconf(_SC_NPROCESSORS_ONLN),
           bench_loadavg());
    if (cost() < 0 || rest() < 0 || rate() < 0)
        return 1;
    return 0;
}
