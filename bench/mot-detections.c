/* mot-detections: runs a GStreamer pipeline and writes the detections that
 * pass one point of it, per frame, as MOTChallenge text, so that a peer
 * tracker can be fed exactly what templatetrack was fed
 * (bench/mot-peers.sh).
 *
 *   mot-detections --pipeline DESC --out DETS.txt
 *
 * DESC is a gst-launch-1.0 description holding an element named ltdets
 * (e.g. "... ! vehicleextract ! identity name=ltdets ! templatetrack ...
 * ! fakesink"); every buffer reaching ltdets's sink pad is a frame,
 * counted from 1, and each of its GstVideoRegionOfInterestMeta of type
 * "vehicle" (vehicleextract's, and any detector's that templatetrack
 * takes) or "vehicle-low" (vehicledetect's low-confidence band, which
 * templatetrack's second pass takes) is a line
 *
 *   frame,-1,left,top,width,height,confidence,-1,-1,-1
 *
 * with left = x - 0.5 and top = y - 0.5 (the meta's x, y is the box's
 * first pixel; a box's edges are continuous coordinates here, scene.h's
 * convention) and confidence the "confidence" or "score" double of its
 * "libtrack/vehicle" parameters when there is one, else 1.
 * On stdout: "frames N detections M".  Exit status 0, 1 if the pipeline
 * fails, 2 on bad arguments.
 */
#include <gst/gst.h>
#include <gst/video/video.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    FILE *out;
    guint64 frames, detections;
} dump;

static double
confidence_of(GstVideoRegionOfInterestMeta *meta)
{
    GstStructure *s =
        gst_video_region_of_interest_meta_get_param(meta, "libtrack/vehicle");
    double c;

    if (s != NULL && (gst_structure_get_double(s, "confidence", &c) ||
                      gst_structure_get_double(s, "score", &c)))
        return c;
    return 1.0;
}

static GstPadProbeReturn
on_buffer(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    dump *d = data;
    GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
    GstVideoRegionOfInterestMeta *meta;
    gpointer state = NULL;
    GQuark vehicle = g_quark_from_static_string("vehicle");
    GQuark low = g_quark_from_static_string("vehicle-low");

    (void)pad;
    d->frames++;
    while ((meta = (GstVideoRegionOfInterestMeta *)
            gst_buffer_iterate_meta_filtered(buf, &state,
                GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) != NULL) {
        if (meta->roi_type != vehicle && meta->roi_type != low)
            continue;
        fprintf(d->out, "%" G_GUINT64_FORMAT ",-1,%.1f,%.1f,%u,%u,%.4f,-1,-1,"
                "-1\n", d->frames, meta->x - 0.5, meta->y - 0.5, meta->w,
                meta->h, confidence_of(meta));
        d->detections++;
    }
    return GST_PAD_PROBE_OK;
}

int
main(int argc, char **argv)
{
    const char *desc = NULL, *path = NULL;
    GError *error = NULL;
    GstElement *pipeline, *tap;
    GstPad *pad;
    GstBus *bus;
    GstMessage *msg;
    dump d = { NULL, 0, 0 };
    int ret = 1;

    gst_init(&argc, &argv);
    for (int i = 1; i < argc; i++) {
        if (i + 1 < argc && strcmp(argv[i], "--pipeline") == 0)
            desc = argv[++i];
        else if (i + 1 < argc && strcmp(argv[i], "--out") == 0)
            path = argv[++i];
        else {
            fprintf(stderr, "usage: mot-detections --pipeline DESC --out "
                    "DETS.txt\n");
            return 2;
        }
    }
    if (desc == NULL || path == NULL) {
        fprintf(stderr, "mot-detections: needs --pipeline and --out\n");
        return 2;
    }
    pipeline = gst_parse_launch(desc, &error);
    if (pipeline == NULL || error != NULL) {
        fprintf(stderr, "mot-detections: bad pipeline: %s\n",
                error ? error->message : "(no reason)");
        g_clear_error(&error);
        if (pipeline)
            gst_object_unref(pipeline);
        return 2;
    }
    tap = gst_bin_get_by_name(GST_BIN(pipeline), "ltdets");
    if (tap == NULL) {
        fprintf(stderr, "mot-detections: the pipeline has no element named "
                "ltdets\n");
        gst_object_unref(pipeline);
        return 2;
    }
    d.out = fopen(path, "w");
    if (d.out == NULL) {
        fprintf(stderr, "mot-detections: could not open \"%s\"\n", path);
        gst_object_unref(tap);
        gst_object_unref(pipeline);
        return 1;
    }
    pad = gst_element_get_static_pad(tap, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, &d, NULL);
    gst_object_unref(pad);
    gst_object_unref(tap);
    bus = gst_element_get_bus(pipeline);
    if (gst_element_set_state(pipeline, GST_STATE_PLAYING) ==
        GST_STATE_CHANGE_FAILURE) {
        fprintf(stderr, "mot-detections: the pipeline would not start\n");
    } else {
        msg = gst_bus_timed_pop_filtered(bus, GST_CLOCK_TIME_NONE,
                                         GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
        if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
            gchar *dbg = NULL;

            gst_message_parse_error(msg, &error, &dbg);
            fprintf(stderr, "mot-detections: %s (%s)\n", error->message,
                    dbg ? dbg : "");
            g_clear_error(&error);
            g_free(dbg);
        } else {
            ret = 0;
        }
        gst_message_unref(msg);
    }
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(pipeline);
    if (fclose(d.out) != 0) {
        fprintf(stderr, "mot-detections: could not write \"%s\"\n", path);
        ret = 1;
    }
    if (ret == 0)
        printf("frames %" G_GUINT64_FORMAT " detections %" G_GUINT64_FORMAT
               "\n", d.frames, d.detections);
    return ret;
}
