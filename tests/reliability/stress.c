/* stress: state changes NULL -> PLAYING -> NULL repeated CYCLES times
 * (default 1000) on one pipeline with the three elements, every tenth
 * cycle with a flushing seek while playing and then EOS:
 *
 *   videotestsrc pattern=ball num-buffers=25 ! RGB 320x240 !
 *   vehicleextract ! templatetrack targets=... draw=true tracks-location
 *   stats-location ! pantiltsink device=dry-run log-location
 *
 * so that every start opens the three files and the servo and every stop
 * closes them.  Checks: each PLAYING is reached and a frame reaches the
 * sink; each seek is done and is followed by EOS; no error message on the
 * bus in any cycle; the count of open file descriptors after the last
 * cycle is the one after the first (no descriptor kept per start); the
 * resident memory after the last cycle is reported beside the first's.
 *
 * Usage: stress DIR [CYCLES]     (the files go in DIR)
 * Prints one "stress: ... PASS" or "stress: ... FAIL" line at the end. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

#include <gst/gst.h>

#include "procstat.h"

static gint frames_seen;

static GstPadProbeReturn
count_frame(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    (void)pad;
    (void)info;
    (void)data;
    g_atomic_int_inc(&frames_seen);
    return GST_PAD_PROBE_OK;
}

/* Pops everything on the bus; prints and counts errors and warnings. */
static int
drain_bus(GstBus *bus, long cycle, int *warnings)
{
    GstMessage *msg;
    int errors = 0;

    while ((msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR |
                                                GST_MESSAGE_WARNING))) {
        GError *err = NULL;
        bool error = GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR;

        if (error)
            gst_message_parse_error(msg, &err, NULL);
        else
            gst_message_parse_warning(msg, &err, NULL);
        if (error || *warnings < 5)
            printf("stress: cycle %ld: %s from %s: %s\n", cycle,
                   error ? "error" : "warning", GST_MESSAGE_SRC_NAME(msg),
                   err->message);
        errors += error;
        *warnings += !error;
        g_error_free(err);
        gst_message_unref(msg);
    }
    return errors;
}

int
main(int argc, char **argv)
{
    long cycles = argc > 2 ? atol(argv[2]) : 1000;
    long seeks = 0, eoses = 0, rss_first = -1, rss_last = -1;
    int fd_first = -1, fd_last = -1, errors = 0, warnings = 0;
    bool ok = true;
    GstElement *pipeline, *sink;
    GstPad *pad;
    GstBus *bus;
    gchar *desc;

    if (argc < 2 || cycles < 2) {
        fprintf(stderr, "usage: stress DIR [CYCLES >= 2]\n");
        return 2;
    }
    /* Skipped only if meson.build says so (it runs sanitized builds). */
    if (getenv("LT_RELIABILITY_SKIP") && *getenv("LT_RELIABILITY_SKIP")) {
        printf("stress: SKIP: %s\n", getenv("LT_RELIABILITY_SKIP"));
        return 77;
    }
    gst_init(&argc, &argv);
    desc = g_strdup_printf(
        "videotestsrc pattern=ball foreground-color=0xffff2020 "
        "background-color=0xff808080 num-buffers=25 ! "
        "video/x-raw,format=RGB,width=320,height=240,framerate=30/1 ! "
        "vehicleextract min-width=8 min-height=8 ! "
        "templatetrack targets=\"160,120;60,60\" template-size=32 "
        "search-size=64 draw=true tracks-location=\"%s/stress-tracks.txt\" "
        "stats-location=\"%s/stress-stats.csv\" ! "
        "pantiltsink name=sink sync=false device=dry-run "
        "log-location=\"%s/stress-pantilt.csv\"", argv[1], argv[1], argv[1]);
    pipeline = gst_parse_launch(desc, NULL);
    g_free(desc);
    if (!pipeline) {
        printf("stress: cannot build the pipeline: FAIL\n");
        return 1;
    }
    sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    pad = gst_element_get_static_pad(sink, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, count_frame, NULL, NULL);
    gst_object_unref(pad);
    bus = gst_element_get_bus(pipeline);

    for (long c = 1; c <= cycles && ok; c++) {
        gint before = g_atomic_int_get(&frames_seen);
        GstStateChangeReturn r;

        gst_element_set_state(pipeline, GST_STATE_PLAYING);
        r = gst_element_get_state(pipeline, NULL, NULL, 10 * GST_SECOND);
        if (r != GST_STATE_CHANGE_SUCCESS) {
            printf("stress: cycle %ld: PLAYING not reached (%s)\n", c,
                   gst_element_state_change_return_get_name(r));
            ok = false;
        }
        if (ok && g_atomic_int_get(&frames_seen) == before) {
            printf("stress: cycle %ld: no frame reached the sink\n", c);
            ok = false;
        }
        if (ok && c % 10 == 0) {
            GstMessage *msg;

            /* Back to half a second in, flushing; then the rest to EOS. */
            if (!gst_element_seek_simple(pipeline, GST_FORMAT_TIME,
                                         GST_SEEK_FLAG_FLUSH |
                                             GST_SEEK_FLAG_ACCURATE,
                                         GST_SECOND / 2)) {
                printf("stress: cycle %ld: seek refused\n", c);
                ok = false;
            } else {
                seeks++;
            }
            msg = gst_bus_timed_pop_filtered(bus, 10 * GST_SECOND,
                                             GST_MESSAGE_EOS |
                                                 GST_MESSAGE_ERROR);
            if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS) {
                eoses++;
                gst_message_unref(msg);
            } else {
                if (msg)
                    gst_bus_post(bus, msg); /* drain_bus reports it */
                else
                    printf("stress: cycle %ld: no EOS\n", c);
                ok = false;
            }
        }
        gst_element_set_state(pipeline, GST_STATE_NULL);
        errors += drain_bus(bus, c, &warnings);
        if (errors)
            ok = false;
        if (c == 1) {
            fd_first = fd_count();
            rss_first = rss_kb();
        }
        if (c == cycles) {
            fd_last = fd_count();
            rss_last = rss_kb();
        }
    }
    gst_object_unref(bus);
    gst_object_unref(sink);
    gst_object_unref(pipeline);

    printf("stress: %ld cycles NULL -> PLAYING -> NULL, %ld flushing seeks, "
           "%ld EOS, %d frames, %d errors, %d warnings; after the first "
           "cycle fds %d, VmRSS %ld kB; after the last fds %d, VmRSS %ld kB\n",
           cycles, seeks, eoses, g_atomic_int_get(&frames_seen), errors,
           warnings, fd_first, rss_first, fd_last, rss_last);
    if (ok && fd_last != fd_first) {
        printf("stress: file descriptors grew\n");
        ok = false;
    }
    if (ok && seeks != cycles / 10) {
        printf("stress: %ld seeks, expected %ld\n", seeks, cycles / 10);
        ok = false;
    }
    printf("stress: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
}
