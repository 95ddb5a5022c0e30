/* libFuzzer target: templatetrack's handling of upstream region-of-interest
 * metadata, through GstHarness and the plugin as built here.  Each input
 * sets up a templatetrack (frame size, format, mode, max-targets, template
 * and search sizes) and pushes one to three frames, each carrying up to 32
 * ROI metas made from the input: "vehicle", "vehicle-low", "track" and
 * other types, boxes
 * anywhere (overflowing guint sums, empty, outside the frame) and
 * libtrack/vehicle parameters that are right, NaN, outside the box or of
 * the wrong types.  Checks on every output buffer: the "vehicle" metas are
 * all kept; the "track" metas are no more than max-targets, with distinct
 * ids of at least 1, boxes inside the frame and centres in view; a track
 * that is new in this frame comes on a frame with "vehicle" metas (never
 * from "vehicle-low" ones alone), and in
 * mode manual there is none.  A failed push is allowed only on the first frame
 * (settings the tracker refuses for this frame size).  GLib criticals
 * abort. */
#include <stdbool.h>

#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include "fuzz-common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_METAS 32
#define MAX_SIDE 128

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    GstElementFactory *f;

    (void)argc;
    (void)argv;
    /* This build's plugin alone, scanned in this process (the
     * uninstrumented gst-plugin-scanner cannot load a sanitized plugin). */
    setenv("GST_PLUGIN_PATH", LT_FUZZ_PLUGIN_DIR, 1);
    setenv("GST_PLUGIN_SYSTEM_PATH", "", 1);
    setenv("GST_REGISTRY", LT_FUZZ_REGISTRY, 1);
    setenv("GST_REGISTRY_FORK", "no", 1);
    g_log_set_always_fatal(G_LOG_FATAL_MASK | G_LOG_LEVEL_CRITICAL);
    gst_init(NULL, NULL);
    f = gst_element_factory_find("templatetrack");
    FZ_CHECK(f != NULL, "templatetrack not found in %s", LT_FUZZ_PLUGIN_DIR);
    gst_object_unref(f);
    return 0;
}

static void add_metas(fz_reader *r, GstBuffer *buf, int w, int h,
                      int *n_vehicles)
{
    static const char *const types[] = {
        "vehicle", "vehicle", "vehicle", "vehicle", "vehicle-low", "track",
        "person", "vehicle",
    };
    int n = fz_range(r, 0, MAX_METAS);

    *n_vehicles = 0;
    for (int i = 0; i < n; i++) {
        const char *type = types[fz_u8(r) & 7];
        bool vehicle = strcmp(type, "vehicle") == 0;
        GstVideoRegionOfInterestMeta *m;
        guint x, y, bw, bh;
        double cx, cy;
        uint8_t sel;

        if (fz_u8(r) & 1) {
            x = fz_u32(r);
            y = fz_u32(r);
            bw = fz_u32(r);
            bh = fz_u32(r);
        } else {
            x = (guint)fz_range(r, 0, w);
            y = (guint)fz_range(r, 0, h);
            bw = (guint)fz_range(r, 0, w);
            bh = (guint)fz_range(r, 0, h);
        }
        m = gst_buffer_add_video_region_of_interest_meta(buf, type, x, y, bw,
                                                         bh);
        /* Negative: told apart from templatetrack's own, id >= 1. */
        m->id = -1 - i;
        cx = fz_double(r, (double)x - 2, (double)x + bw + 1);
        cy = fz_double(r, (double)y - 2, (double)y + bh + 1);
        sel = fz_u8(r) & 3;
        if (sel == 1)
            gst_video_region_of_interest_meta_add_param(m,
                gst_structure_new("libtrack/vehicle", "cx", G_TYPE_DOUBLE, cx,
                                  "cy", G_TYPE_DOUBLE, cy, "area", G_TYPE_INT,
                                  fz_int(r, 0, w * h), NULL));
        else if (sel == 2)
            gst_video_region_of_interest_meta_add_param(m,
                gst_structure_new("libtrack/vehicle", "cx", G_TYPE_INT,
                                  (int)fz_u32(r), "cy", G_TYPE_STRING, "x",
                                  "area", G_TYPE_DOUBLE, cx, NULL));
        else if (sel == 3)
            gst_video_region_of_interest_meta_add_param(m,
                gst_structure_new("libtrack/track", "id", G_TYPE_INT,
                                  (int)fz_u32(r), NULL));
        if (!vehicle)
            continue;
        (*n_vehicles)++;
    }
}

/* Checks one output buffer; ids holds the last frame's track ids and is
 * replaced by this one's. */
static void check_output(GstBuffer *out, int w, int h, int max_targets,
                         int mode, int n_vehicles,
                         int *ids, int *n_ids)
{
    int prev[MAX_METAS * 4 + 64], n_prev = *n_ids, tracks = 0, vehicles = 0;
    gpointer state = NULL;
    GstMeta *meta;

    memcpy(prev, ids, sizeof(int) * (size_t)n_prev);
    *n_ids = 0;
    while ((meta = gst_buffer_iterate_meta_filtered(out, &state,
                GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
        GstVideoRegionOfInterestMeta *m = (GstVideoRegionOfInterestMeta *)meta;
        GstStructure *s;
        int id = -1, x = -1, y = -1;
        bool seen = false;

        if (m->roi_type == g_quark_from_string("vehicle")) {
            vehicles++;
            continue;
        }
        if (m->id < 0)
            continue;   /* one of the input's, passed on */
        FZ_CHECK(m->roi_type == g_quark_from_string("track"), "a meta of "
                 "type %s added", g_quark_to_string(m->roi_type));
        s = gst_video_region_of_interest_meta_get_param(m, "libtrack/track");
        FZ_CHECK(s != NULL, "track meta %d without libtrack/track", m->id);
        tracks++;
        FZ_CHECK(gst_structure_get_int(s, "id", &id) &&
                     gst_structure_get_int(s, "x", &x) &&
                     gst_structure_get_int(s, "y", &y),
                 "track meta without id, x, y");
        FZ_CHECK(id >= 1 && m->id == id, "track id %d, meta id %d", id, m->id);
        /* Since tracking by detection (issue 11) the box is the vehicle's,
         * clipped to the frame, and a track is followed while its centre
         * is in view. */
        FZ_CHECK(m->w >= 1 && m->h >= 1 && (int64_t)m->x + m->w <= w &&
                     (int64_t)m->y + m->h <= h,
                 "track %d box %ux%u at (%u,%u) in %dx%d", id, m->w, m->h,
                 m->x, m->y, w, h);
        FZ_CHECK(x >= 0 && x < w && y >= 0 && y < h,
                 "track %d centre (%d,%d) outside %dx%d", id, x, y, w, h);
        for (int i = 0; i < *n_ids; i++)
            FZ_CHECK(ids[i] != id, "track id %d twice", id);
        for (int i = 0; i < n_prev; i++)
            seen = seen || prev[i] == id;
        if (!seen) {
            FZ_CHECK(mode != 0, "a new track %d in mode manual", id);
            /* A track is reported once a detection confirms it (at once
             * on the first frame, else on its k-th hit), so on a frame
             * with vehicle metas; since issue 11 its centre follows the
             * smoothed box, not exactly one meta's centre. */
            FZ_CHECK(n_vehicles > 0, "new track %d at (%d,%d) on a frame "
                     "without vehicle metas", id, x, y);
        }
        ids[(*n_ids)++] = id;
    }
    FZ_CHECK(vehicles == n_vehicles, "%d vehicle metas in, %d out",
             n_vehicles, vehicles);
    FZ_CHECK(tracks <= max_targets, "%d tracks, max-targets %d", tracks,
             max_targets);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = { data, size };
    int w = fz_range(&r, 1, MAX_SIDE), h = fz_range(&r, 1, MAX_SIDE);
    GstVideoFormat fmt = (fz_u8(&r) & 1) ? GST_VIDEO_FORMAT_GRAY8 :
                                           GST_VIDEO_FORMAT_RGB;
    int mode = fz_range(&r, 0, 2), max_targets = fz_range(&r, 1, 8);
    int frames = fz_range(&r, 1, 3), ids[MAX_METAS * 4 + 64], n_ids = 0;
    GstVideoInfo info;
    GstElement *e;
    GstHarness *hs;

    gst_video_info_set_format(&info, fmt, (guint)w, (guint)h);
    /* Set before the harness starts it: max-targets is read at start. */
    e = gst_element_factory_make("templatetrack", NULL);
    FZ_CHECK(e != NULL, "no templatetrack");
    g_object_set(e, "mode", mode, "max-targets", max_targets,
                 "template-size", (fz_u8(&r) & 1) ? fz_range(&r, 1, 40) : 0,
                 "search-size", (fz_u8(&r) & 1) ? fz_range(&r, 1, 80) : 0,
                 NULL);
    hs = gst_harness_new_with_element(e, "sink", "src");
    gst_object_unref(e);
    gst_harness_set_src_caps(hs, gst_video_info_to_caps(&info));

    for (int f = 0; f < frames; f++) {
        GstBuffer *buf = gst_buffer_new_allocate(NULL, info.size, NULL);
        int n_vehicles;
        GstMapInfo map;
        GstFlowReturn ret;
        GstBuffer *out;

        gst_buffer_map(buf, &map, GST_MAP_WRITE);
        fz_fill(&r, map.data, map.size);
        gst_buffer_unmap(buf, &map);
        GST_BUFFER_PTS(buf) = (GstClockTime)f * GST_SECOND / 30;
        add_metas(&r, buf, w, h, &n_vehicles);
        ret = gst_harness_push(hs, buf);
        if (ret != GST_FLOW_OK) {
            FZ_CHECK(f == 0, "frame %d refused: %s", f,
                     gst_flow_get_name(ret));
            break;
        }
        out = gst_harness_pull(hs);
        FZ_CHECK(out != NULL, "no output for frame %d", f);
        check_output(out, w, h, max_targets, mode, n_vehicles, ids,
                     &n_ids);
        gst_buffer_unref(out);
    }
    gst_harness_teardown(hs);
    return 0;
}
