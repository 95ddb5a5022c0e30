/* track-app: embedding libtrack's GStreamer elements in an application.
 * It builds a pipeline around templatetrack, adds a target with the
 * "add-target" action signal before the first frame, and prints what the
 * element reports on the bus for every frame (its "templatetrack" element
 * messages, post-messages=true).  examples/track-app.py does the same from
 * Python and prints the same lines.
 *
 * The default input is videotestsrc's moving ball, saturated red on grey,
 * whose first frame has the ball at the centre, where the target goes;
 * --input plays a video file instead (e.g. scripts/main.sh's clip).
 *
 * Usage: track-app [--frames N] [--input FILE] [--target X,Y]
 *   --frames N    frames of the ball (default 60)
 *   --input FILE  a video file instead of the ball
 *   --target X,Y  where the target goes, pixels (default 320,240)
 * The plugin is found as gst-launch-1.0 finds it: GST_PLUGIN_PATH, e.g.
 * GST_PLUGIN_PATH=build/gst-plugin build/examples/track-app */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gst/gst.h>

static void
usage(void)
{
    fprintf(stderr, "usage: track-app [--frames N] [--input FILE] "
                    "[--target X,Y]\n");
    exit(2);
}

/* One line per frame: its number and time, the counts, and each track. */
static void
print_frame(const GstStructure *s)
{
    guint64 frame = 0, pts = GST_CLOCK_TIME_NONE;
    gint in_view = 0;
    gint64 total = 0;
    const GValue *tracks;
    guint i, n;

    gst_structure_get_uint64(s, "frame", &frame);
    gst_structure_get_uint64(s, "pts", &pts);
    gst_structure_get_int(s, "in-view", &in_view);
    gst_structure_get_int64(s, "total", &total);
    printf("frame %" G_GUINT64_FORMAT, frame);
    if (GST_CLOCK_TIME_IS_VALID(pts))
        printf(" at %.3f s", (double)pts / GST_SECOND);
    printf(": %d in view, %" G_GINT64_FORMAT " in total", in_view, total);

    tracks = gst_structure_get_value(s, "tracks");
    n = tracks ? gst_value_array_get_size(tracks) : 0;
    for (i = 0; i < n; i++) {
        const GstStructure *t =
            gst_value_get_structure(gst_value_array_get_value(tracks, i));
        gint id = 0, x = 0, y = 0;
        gdouble score = 0;

        gst_structure_get_int(t, "id", &id);
        gst_structure_get_int(t, "x", &x);
        gst_structure_get_int(t, "y", &y);
        gst_structure_get_double(t, "score", &score);
        printf("; track %d at (%d, %d) score %.2f", id, x, y, score);
    }
    printf("\n");
}

static void
print_error(GstMessage *msg)
{
    GError *err = NULL;
    gchar *dbg = NULL;

    gst_message_parse_error(msg, &err, &dbg);
    fprintf(stderr, "track-app: error from %s: %s\n%s\n",
            GST_OBJECT_NAME(GST_MESSAGE_SRC(msg)), err->message,
            dbg ? dbg : "");
    g_error_free(err);
    g_free(dbg);
}

int
main(int argc, char **argv)
{
    int frames = 60, x = 320, y = 240;
    const char *input = NULL;
    char *desc;
    GError *err = NULL;
    GstElement *pipeline, *track;
    GstBus *bus;
    gint id = -1;
    int status = 1;
    gboolean done = FALSE;
    GstClockTime wait;
    int i;

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--frames") == 0 && i + 1 < argc)
            frames = atoi(argv[++i]);
        else if (strcmp(argv[i], "--input") == 0 && i + 1 < argc)
            input = argv[++i];
        else if (strcmp(argv[i], "--target") == 0 && i + 1 < argc) {
            if (sscanf(argv[++i], "%d,%d", &x, &y) != 2)
                usage();
        } else
            usage();
    }
    if (frames < 1)
        usage();

    gst_init(NULL, NULL);

    /* The ball: a 48 pixel template holds all of it, so the track follows
     * its centre rather than sliding inside the uniform disc. */
    if (input) {
        gchar *uri = gst_filename_to_uri(input, &err);

        if (!uri) {
            fprintf(stderr, "track-app: %s\n", err->message);
            g_error_free(err);
            return 1;
        }
        desc = g_strdup_printf(
            "uridecodebin uri=\"%s\" ! videoconvert ! "
            "templatetrack name=track post-messages=true ! fakesink", uri);
        g_free(uri);
    } else {
        desc = g_strdup_printf(
            "videotestsrc pattern=ball foreground-color=0xffff2020 "
            "background-color=0xff808080 num-buffers=%d ! "
            "video/x-raw,format=RGB,width=640,height=480,framerate=30/1 ! "
            "templatetrack name=track post-messages=true template-size=48 "
            "search-size=96 ! fakesink", frames);
    }
    /* A missing element is an error even though a pipeline comes back. */
    pipeline = gst_parse_launch(desc, &err);
    g_free(desc);
    if (err) {
        fprintf(stderr, "track-app: %s (is GST_PLUGIN_PATH set to the "
                        "built plugin?)\n", err->message);
        g_error_free(err);
        if (pipeline)
            gst_object_unref(pipeline);
        return 1;
    }
    track = gst_bin_get_by_name(GST_BIN(pipeline), "track");

    /* Before the first frame: the target goes on frame 1, at (x, y). */
    g_signal_emit_by_name(track, "add-target", x, y, &id);
    printf("add-target (%d, %d): track %d\n", x, y, id);
    if (id < 0)
        goto out;

    bus = gst_element_get_bus(pipeline);
    /* A pipeline that cannot start has said why on the bus, or nothing:
     * then no message is waited for. */
    wait = GST_CLOCK_TIME_NONE;
    if (gst_element_set_state(pipeline, GST_STATE_PLAYING) ==
        GST_STATE_CHANGE_FAILURE)
        wait = 0;
    while (!done) {
        GstMessage *msg = gst_bus_timed_pop_filtered(
            bus, wait,
            GST_MESSAGE_ELEMENT | GST_MESSAGE_ERROR | GST_MESSAGE_EOS);

        if (!msg) {
            fprintf(stderr, "track-app: the pipeline did not start\n");
            break;
        }

        switch (GST_MESSAGE_TYPE(msg)) {
        case GST_MESSAGE_ELEMENT:
            if (GST_MESSAGE_SRC(msg) == GST_OBJECT(track) &&
                gst_message_has_name(msg, "templatetrack"))
                print_frame(gst_message_get_structure(msg));
            break;
        case GST_MESSAGE_ERROR:
            print_error(msg);
            done = TRUE;
            break;
        case GST_MESSAGE_EOS:
            status = 0;
            done = TRUE;
            break;
        default:
            break;
        }
        gst_message_unref(msg);
    }
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
out:
    gst_object_unref(track);
    gst_object_unref(pipeline);
    return status;
}
