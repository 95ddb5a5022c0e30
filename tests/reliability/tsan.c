/* tsan: the three elements streaming while other threads change them, for
 * ThreadSanitizer (suite tsan; scripts/test.sh runs it in a
 * -Db_sanitize=thread build, where any race report ends the program with
 * TSan's exit code; in other builds it runs as a plain concurrency test).
 *
 *   videotestsrc pattern=ball ! RGB 320x240 ! vehicleextract !
 *   templatetrack post-messages=true ! pantiltsink device=dry-run
 *
 * runs at full speed (sync=false) for SECONDS (default 3) while, each in a
 * thread of its own and each with its own seeded random sequence:
 *   - templatetrack's alpha, max-score, draw, targets (well formed and
 *     not), mode, expiry and post-messages are set and read back;
 *   - vehicleextract's saturation-threshold, min-width, max-detections,
 *     show and post-messages, and pantiltsink's deadband, step and
 *     target-id, are set and read back;
 *   - the add-target, remove-target (of ids add-target gave) and
 *     clear-targets action signals are emitted;
 *   - navigation clicks, left (add) and right (remove the nearest), at
 *     points inside and outside the frame, are sent to pantiltsink, which
 *     sends them upstream to templatetrack, as a video sink does;
 * and the main thread reads the bus.  Checks: no error on the bus; frames
 * reached the sink, templatetrack posted its per-frame messages and at
 * least ten of them had tracks; at least ten add-target calls were taken
 * and twenty clicks reached templatetrack; every thread did its work at
 * least twenty times.
 *
 * The registry holds only this build's plugin and the two system plugins
 * the pipeline needs (coreelements, videotestsrc), loaded by file: loading
 * every system plugin into a TSan process would take most of the run.
 *
 * Usage: tsan SYSTEM_PLUGIN_DIR [SECONDS]
 * Prints one "tsan: ... PASS" or "tsan: ... FAIL" line at the end. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

#include <gst/gst.h>
#include <gst/video/navigation.h>

#define W 320
#define H 240

typedef struct {
    GstElement *extract, *track, *sink;
    gint stop;                  /* atomic */
} shared;

typedef struct {
    const char *name;
    void (*round)(GRand *rng);
    guint32 seed;
    gint rounds;                /* atomic: loops done */
} worker;

static shared sh;

static gint frames_seen, clicks_seen, adds_taken;

/* Counts into the gint at data the buffers, or the navigation events, that
 * pass a pad. */
static GstPadProbeReturn
count_passing(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    (void)pad;
    if ((GST_PAD_PROBE_INFO_TYPE(info) & GST_PAD_PROBE_TYPE_BUFFER) ||
        GST_EVENT_TYPE(GST_PAD_PROBE_INFO_EVENT(info)) == GST_EVENT_NAVIGATION)
        g_atomic_int_inc((gint *)data);
    return GST_PAD_PROBE_OK;
}

/* A worker: round() once per loop until stop, with a short pause between
 * rounds so that the streaming thread runs too. */
static gpointer
run_worker(gpointer data)
{
    worker *w = data;
    GRand *rng = g_rand_new_with_seed(w->seed);

    while (!g_atomic_int_get(&sh.stop)) {
        w->round(rng);
        g_atomic_int_inc(&w->rounds);
        g_usleep(g_rand_int_range(rng, 0, 2000));
    }
    g_rand_free(rng);
    return NULL;
}

static void
track_props(GRand *rng)
{
    static const char *const targets[] = {
        "160,120;60,60", "bad;100,100", " 30 , 40 ;;", "5000,5000", "",
    };
    gdouble alpha, score;
    gint mode;
    gchar *t;

    g_object_set(sh.track,
                 "alpha", g_rand_double_range(rng, 0.0, 1.0),
                 "max-score", g_rand_double_range(rng, 0.0, 255.0),
                 "draw", g_rand_boolean(rng),
                 "mode", g_rand_int_range(rng, 0, 3),
                 "expiry", (guint)g_rand_int_range(rng, 0, 40),
                 "post-messages", TRUE, NULL);
    if (g_rand_int_range(rng, 0, 4) == 0)
        g_object_set(sh.track, "targets",
                     targets[g_rand_int_range(rng, 0, 5)], NULL);
    g_object_get(sh.track, "alpha", &alpha, "max-score", &score, "mode",
                 &mode, "targets", &t, NULL);
    g_free(t);
}

static void
other_props(GRand *rng)
{
    gdouble deadband, threshold;
    gint id;

    g_object_set(sh.extract,
                 "saturation-threshold", g_rand_double_range(rng, 0.1, 0.5),
                 "min-width", g_rand_int_range(rng, 0, 16),
                 "max-detections", g_rand_int_range(rng, 1, 64),
                 "show", g_rand_int_range(rng, 0, 2) ? 0 : 1,
                 "post-messages", g_rand_boolean(rng), NULL);
    g_object_set(sh.sink,
                 "deadband", g_rand_double_range(rng, 0.0, 50.0),
                 "step", g_rand_double_range(rng, 1.0, 10.0),
                 "target-id", g_rand_int_range(rng, -1, 20), NULL);
    g_object_get(sh.extract, "saturation-threshold", &threshold, NULL);
    g_object_get(sh.sink, "deadband", &deadband, "target-id", &id, NULL);
}

static void
signals(GRand *rng)
{
    gint id = -1, r = g_rand_int_range(rng, 0, 10);
    gboolean found;

    g_signal_emit_by_name(sh.track, "add-target",
                          g_rand_int_range(rng, -10, W + 10),
                          g_rand_int_range(rng, -10, H + 10), &id);
    if (id > 0)
        g_atomic_int_inc(&adds_taken);
    if (r < 4 && id > 0)
        g_signal_emit_by_name(sh.track, "remove-target", id, &found);
    else if (r < 6)
        g_signal_emit_by_name(sh.track, "remove-target",
                              g_rand_int_range(rng, 1, 200), &found);
    else if (r == 9)
        g_signal_emit_by_name(sh.track, "clear-targets");
}

static void
clicks(GRand *rng)
{
    GstEvent *ev = gst_navigation_event_new_mouse_button_press(
        g_rand_boolean(rng) ? 1 : 3,
        g_rand_double_range(rng, -20.0, W + 20.0),
        g_rand_double_range(rng, -20.0, H + 20.0),
        GST_NAVIGATION_MODIFIER_NONE);

    gst_element_send_event(sh.sink, ev);
}

static bool
load_plugin(const char *dir, const char *name)
{
    gchar *path = g_strdup_printf("%s/libgst%s.so", dir, name);
    GError *err = NULL;
    GstPlugin *p = gst_plugin_load_file(path, &err);

    if (!p) {
        printf("tsan: cannot load %s: %s\n", path, err ? err->message : "?");
        g_clear_error(&err);
        g_free(path);
        return false;
    }
    gst_object_unref(p);
    g_free(path);
    return true;
}

int
main(int argc, char **argv)
{
    worker workers[] = {
        { "templatetrack properties", track_props, 1, 0 },
        { "other properties", other_props, 2, 0 },
        { "action signals", signals, 3, 0 },
        { "clicks", clicks, 4, 0 },
    };
    GThread *threads[G_N_ELEMENTS(workers)];
    double seconds = argc > 2 ? atof(argv[2]) : 3.0;
    int errors = 0, warnings = 0, messages = 0, tracked = 0;
    bool ok = true;
    GstElement *pipeline;
    GstPad *pad;
    GstBus *bus;
    gint64 end;
    gsize i;

    if (argc < 2 || seconds <= 0) {
        fprintf(stderr, "usage: tsan SYSTEM_PLUGIN_DIR [SECONDS]\n");
        return 2;
    }
    gst_init(&argc, &argv);
    if (!load_plugin(argv[1], "coreelements") ||
        !load_plugin(argv[1], "videotestsrc"))
        return 1;
    pipeline = gst_parse_launch(
        "videotestsrc pattern=ball foreground-color=0xffff2020 "
        "background-color=0xff808080 ! "
        "video/x-raw,format=RGB,width=320,height=240,framerate=30/1 ! "
        "vehicleextract name=extract min-width=8 min-height=8 ! "
        "templatetrack name=track post-messages=true ! "
        "pantiltsink name=sink sync=false device=dry-run", NULL);
    if (!pipeline) {
        printf("tsan: cannot build the pipeline: FAIL\n");
        return 1;
    }
    sh.extract = gst_bin_get_by_name(GST_BIN(pipeline), "extract");
    sh.track = gst_bin_get_by_name(GST_BIN(pipeline), "track");
    sh.sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    pad = gst_element_get_static_pad(sh.sink, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, count_passing,
                      &frames_seen, NULL);
    gst_object_unref(pad);
    /* The clicks, as they reach templatetrack from downstream. */
    pad = gst_element_get_static_pad(sh.track, "src");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_EVENT_UPSTREAM, count_passing,
                      &clicks_seen, NULL);
    gst_object_unref(pad);
    bus = gst_element_get_bus(pipeline);

    if (gst_element_set_state(pipeline, GST_STATE_PLAYING) ==
        GST_STATE_CHANGE_FAILURE) {
        printf("tsan: PLAYING refused: FAIL\n");
        return 1;
    }
    for (i = 0; i < G_N_ELEMENTS(workers); i++)
        threads[i] = g_thread_new(workers[i].name, run_worker, &workers[i]);

    end = g_get_monotonic_time() + (gint64)(seconds * G_USEC_PER_SEC);
    while (g_get_monotonic_time() < end) {
        GstMessage *msg = gst_bus_timed_pop(bus, 50 * GST_MSECOND);
        GError *err = NULL;

        if (!msg)
            continue;
        switch (GST_MESSAGE_TYPE(msg)) {
        case GST_MESSAGE_ERROR:
            gst_message_parse_error(msg, &err, NULL);
            printf("tsan: error from %s: %s\n", GST_MESSAGE_SRC_NAME(msg),
                   err->message);
            errors++;
            break;
        case GST_MESSAGE_WARNING:
            /* Malformed targets and points outside the frame. */
            warnings++;
            break;
        case GST_MESSAGE_ELEMENT:
            if (gst_message_has_name(msg, "templatetrack")) {
                gint in_view = 0;

                messages++;
                gst_structure_get_int(gst_message_get_structure(msg),
                                      "in-view", &in_view);
                tracked += in_view > 0;
            }
            break;
        default:
            break;
        }
        g_clear_error(&err);
        gst_message_unref(msg);
    }
    g_atomic_int_set(&sh.stop, 1);
    for (i = 0; i < G_N_ELEMENTS(threads); i++)
        g_thread_join(threads[i]);
    gst_element_set_state(pipeline, GST_STATE_NULL);

    printf("tsan: %.1f s: %d frames, %d templatetrack messages (%d with "
           "tracks), %d targets added by signal, %d clicks reached "
           "templatetrack, %d errors, %d warnings; rounds:", seconds,
           g_atomic_int_get(&frames_seen), messages, tracked,
           g_atomic_int_get(&adds_taken), g_atomic_int_get(&clicks_seen),
           errors, warnings);
    for (i = 0; i < G_N_ELEMENTS(workers); i++)
        printf(" %s %d", workers[i].name, g_atomic_int_get(&workers[i].rounds));
    printf("\n");
    if (errors || g_atomic_int_get(&frames_seen) < 10 || messages < 10 ||
        tracked < 10 || g_atomic_int_get(&adds_taken) < 10 ||
        g_atomic_int_get(&clicks_seen) < 20)
        ok = false;
    for (i = 0; i < G_N_ELEMENTS(workers); i++)
        if (g_atomic_int_get(&workers[i].rounds) < 20)
            ok = false;

    gst_object_unref(bus);
    gst_object_unref(sh.extract);
    gst_object_unref(sh.track);
    gst_object_unref(sh.sink);
    gst_object_unref(pipeline);
    printf("tsan: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
}
