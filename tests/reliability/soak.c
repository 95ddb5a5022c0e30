/* soak: many 640x480 frames through vehicleextract ! templatetrack ! fakesink
 * at full speed, with targets coming and going, checking that nothing
 * grows and nothing is lost.
 *
 * The source is an appsrc fed from a buffer pool of its own (as a camera
 * source recycles its buffers): a grey road scene with saturated cars in
 * four lanes, two driving right and two left at different speeds, each
 * lane sending a car every so many frames, so that cars enter, cross and
 * leave all the time.  templatetrack runs in mode auto: each car becomes a
 * target once wholly in view and its track is dropped when it leaves.  Its
 * search window is 40 pixels, 12 either way of the template (the cars move
 * at most 5 a frame), to keep the C kernels' run (LIBTRACK_SIMD=c) short.
 *
 * Checks:
 *   - resident memory (VmRSS, /proc/self/status) at the end of streaming is
 *     at most RSS_MARGIN_KB above its value after the warm-up;
 *   - the count of open file descriptors (/proc/self/fd) is the same;
 *   - no error on the bus, and EOS after all the frames;
 *   - the tracks file (MOTChallenge) has every frame-id pair once, every id
 *     in one unbroken run of frames (an id never comes back, so it is never
 *     reused), ids first seen in increasing order, and many ids in all (the
 *     targets did come and go).
 *
 * Usage: soak TRACKS_FILE [FRAMES]
 *   FRAMES defaults to $SOAK_FRAMES, else 10000 (CI's run); the full soak,
 *   108000 frames (an hour at 30 fps), is
 *     SOAK_FRAMES=108000 meson test -C build --suite soak -v
 *   (a minute here with the SIMD kernels; about 5.5 with LIBTRACK_SIMD=c,
 *   within the test's 900 s timeout).
 * Prints one "soak: ... PASS" or "soak: ... FAIL" line at the end. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gst/app/gstappsrc.h>
#include <gst/gst.h>

#include "procstat.h"

#define WIDTH 640
#define HEIGHT 480
#define FRAME_SIZE (WIDTH * HEIGHT * 3)

/* What the heap may still gain after the warm-up without it counting as
 * growth: glibc's arenas and GStreamer's caches settle within a few pages;
 * a leak of even 64 bytes a frame over 10,000 frames exceeds it. */
#define RSS_MARGIN_KB 512

/* The warm-up: long enough that every lane has sent cars across and the
 * tracker's and the allocator's high-water marks are reached. */
#define WARMUP_FRAMES 1000

#define CAR_W 36
#define CAR_H 18
#define N_LANES 4

struct lane {
    int y;        /* top of the cars */
    int speed;    /* pixels a frame, negative: right to left */
    int period;   /* frames between two cars */
    int phase;    /* the first car's frame */
    uint8_t rgb[3];
};

/* Lanes far enough apart that two cars never merge into one blob, with
 * periods and speeds prime to each other so the mix keeps changing. */
static const struct lane lanes[N_LANES] = {
    {60, 3, 97, 0, {230, 30, 30}},
    {170, -4, 71, 13, {30, 60, 230}},
    {290, 5, 113, 29, {240, 200, 20}},
    {400, -2, 131, 41, {30, 210, 60}},
};

static void
fill_rect(uint8_t *p, int x0, int y0, int w, int h, const uint8_t rgb[3])
{
    int x1 = x0 + w, y1 = y0 + h;

    if (x0 < 0)
        x0 = 0;
    if (x1 > WIDTH)
        x1 = WIDTH;
    if (y0 < 0)
        y0 = 0;
    if (y1 > HEIGHT)
        y1 = HEIGHT;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            uint8_t *q = p + (size_t)y * WIDTH * 3 + (size_t)x * 3;
            q[0] = rgb[0];
            q[1] = rgb[1];
            q[2] = rgb[2];
        }
}

/* Frame t of the scene: grey road, each lane's cars where they are at t.
 * A car has a dark windscreen so that its template has a feature to hold
 * on to rather than sliding inside a uniform patch. */
static void
draw_frame(uint8_t *p, long t)
{
    static const uint8_t glass[3] = {20, 20, 20};

    memset(p, 128, FRAME_SIZE);
    for (int l = 0; l < N_LANES; l++) {
        const struct lane *ln = &lanes[l];
        long travel = (WIDTH + CAR_W) / abs(ln->speed) + 1;

        /* The cars sent at frames k * period + phase still on the road. */
        for (long k = (t - ln->phase - travel) / ln->period;
             k <= (t - ln->phase) / ln->period; k++) {
            long t0 = k * ln->period + ln->phase;
            long age = t - t0;
            int x;

            if (k < 0 || age < 0 || age > travel)
                continue;
            x = ln->speed > 0 ? (int)(-CAR_W + age * ln->speed)
                              : (int)(WIDTH + age * ln->speed);
            fill_rect(p, x, ln->y, CAR_W, CAR_H, ln->rgb);
            fill_rect(p, ln->speed > 0 ? x + CAR_W - 12 : x + 4, ln->y + 3, 8,
                      CAR_H - 6, glass);
        }
    }
}

/* The tracks file's checks; returns the distinct ids, or -1 (said why). */
static long
check_tracks(const char *path, long frames)
{
    FILE *f = fopen(path, "r");
    long *first = NULL, *last = NULL, *count = NULL;
    long cap = 0, max_id = 0, n_ids = 0, lines = 0, prev_new = 0;
    long frame, id, result = -1;
    char line[256];

    if (!f) {
        printf("soak: cannot read %s\n", path);
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        lines++;
        if (sscanf(line, "%ld,%ld,", &frame, &id) != 2 || frame < 1 ||
            frame > frames || id < 1) {
            printf("soak: %s:%ld: malformed: %s", path, lines, line);
            goto out;
        }
        if (id >= cap) {
            long ncap = cap ? cap * 2 : 1024;

            while (ncap <= id)
                ncap *= 2;
            first = realloc(first, (size_t)ncap * sizeof *first);
            last = realloc(last, (size_t)ncap * sizeof *last);
            count = realloc(count, (size_t)ncap * sizeof *count);
            if (!first || !last || !count)
                goto out;
            memset(count + cap, 0, (size_t)(ncap - cap) * sizeof *count);
            cap = ncap;
        }
        if (count[id] == 0) {
            if (id <= prev_new) {
                printf("soak: %s:%ld: new id %ld after id %ld\n", path, lines,
                       id, prev_new);
                goto out;
            }
            prev_new = id;
            first[id] = frame;
            n_ids++;
        } else if (frame <= last[id]) {
            printf("soak: %s:%ld: id %ld twice in frame %ld or out of order\n",
                   path, lines, id, frame);
            goto out;
        } else if (frame != last[id] + 1) {
            printf("soak: %s:%ld: id %ld is back in frame %ld after frame "
                   "%ld: reused\n", path, lines, id, frame, last[id]);
            goto out;
        }
        last[id] = frame;
        count[id]++;
        if (id > max_id)
            max_id = id;
    }
    printf("soak: tracks file: %ld lines, %ld ids (1..%ld), each in one run "
           "of frames, none twice in a frame\n", lines, n_ids, max_id);
    result = n_ids;
out:
    free(first);
    free(last);
    free(count);
    fclose(f);
    return result;
}

int
main(int argc, char **argv)
{
    const char *env = getenv("SOAK_FRAMES");
    long frames = argc > 2 ? atol(argv[2]) : env ? atol(env) : 10000;
    long warmup = frames / 10 < WARMUP_FRAMES ? frames / 10 : WARMUP_FRAMES;
    long rss_start = -1, rss_end = -1, ids;
    int fd_start = -1, fd_end = -1;
    bool ok = true, eos = false;
    GstElement *pipeline, *src;
    GstBufferPool *pool;
    GstStructure *config;
    GstCaps *caps;
    GstBus *bus;
    GstMessage *msg;
    gchar *desc;

    if (argc < 2 || frames < 10) {
        fprintf(stderr, "usage: soak TRACKS_FILE [FRAMES >= 10]\n");
        return 2;
    }
    /* Sanitized builds (see meson.build): nothing to measure there. */
    if (getenv("LT_RELIABILITY_SKIP") && *getenv("LT_RELIABILITY_SKIP")) {
        printf("soak: SKIP: %s\n", getenv("LT_RELIABILITY_SKIP"));
        return 77;
    }
    gst_init(&argc, &argv);

    caps = gst_caps_new_simple("video/x-raw", "format", G_TYPE_STRING, "RGB",
                               "width", G_TYPE_INT, WIDTH, "height",
                               G_TYPE_INT, HEIGHT, "framerate",
                               GST_TYPE_FRACTION, 30, 1, NULL);
    desc = g_strdup_printf(
        "appsrc name=src format=time block=true max-bytes=%d ! "
        "vehicleextract min-width=8 min-height=8 ! "
        "templatetrack mode=auto max-score=40 search-size=40 "
        "tracks-location=\"%s\" ! "
        "fakesink sync=false", 2 * FRAME_SIZE, argv[1]);
    pipeline = gst_parse_launch(desc, NULL);
    g_free(desc);
    if (!pipeline) {
        printf("soak: cannot build the pipeline: FAIL\n");
        return 1;
    }
    src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
    gst_app_src_set_caps(GST_APP_SRC(src), caps);

    /* Few buffers, recycled: the source blocks when downstream holds all. */
    pool = gst_buffer_pool_new();
    config = gst_buffer_pool_get_config(pool);
    gst_buffer_pool_config_set_params(config, caps, FRAME_SIZE, 4, 4);
    gst_buffer_pool_set_config(pool, config);
    gst_buffer_pool_set_active(pool, TRUE);
    gst_caps_unref(caps);

    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    bus = gst_element_get_bus(pipeline);

    for (long t = 0; t < frames && ok; t++) {
        GstBuffer *buf = NULL;
        GstMapInfo map;

        if (gst_buffer_pool_acquire_buffer(pool, &buf, NULL) != GST_FLOW_OK) {
            printf("soak: no buffer from the pool at frame %ld\n", t + 1);
            ok = false;
            break;
        }
        gst_buffer_map(buf, &map, GST_MAP_WRITE);
        draw_frame(map.data, t);
        gst_buffer_unmap(buf, &map);
        GST_BUFFER_PTS(buf) = gst_util_uint64_scale(t, GST_SECOND, 30);
        GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
        if (gst_app_src_push_buffer(GST_APP_SRC(src), buf) != GST_FLOW_OK) {
            printf("soak: push refused at frame %ld\n", t + 1);
            ok = false;
        }
        if (t + 1 == warmup) {
            rss_start = rss_kb();
            fd_start = fd_count();
        }
        /* An error stops the run at once rather than at the end. */
        while ((msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR))) {
            GError *err = NULL;

            gst_message_parse_error(msg, &err, NULL);
            printf("soak: error at frame %ld: %s\n", t + 1, err->message);
            g_error_free(err);
            gst_message_unref(msg);
            ok = false;
        }
    }
    gst_app_src_end_of_stream(GST_APP_SRC(src));
    msg = gst_bus_timed_pop_filtered(bus, 60 * GST_SECOND,
                                     GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
    if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS)
        eos = true;
    else if (msg) {
        GError *err = NULL;

        gst_message_parse_error(msg, &err, NULL);
        printf("soak: error: %s\n", err->message);
        g_error_free(err);
    }
    if (msg)
        gst_message_unref(msg);
    if (!eos) {
        printf("soak: no EOS after the last frame\n");
        ok = false;
    }
    /* Still playing, as at the start: the same elements hold the same. */
    rss_end = rss_kb();
    fd_end = fd_count();

    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_buffer_pool_set_active(pool, FALSE);
    gst_object_unref(pool);
    gst_object_unref(bus);
    gst_object_unref(src);
    gst_object_unref(pipeline);

    printf("soak: %ld frames of %dx%d; after %ld frames of warm-up VmRSS %ld "
           "kB, fds %d; at the end VmRSS %ld kB (%+ld kB, margin %d kB), "
           "fds %d\n", frames, WIDTH, HEIGHT, warmup, rss_start, fd_start,
           rss_end, rss_end - rss_start, RSS_MARGIN_KB, fd_end);
    if (rss_start < 0 || rss_end < 0 || rss_end - rss_start > RSS_MARGIN_KB) {
        printf("soak: resident memory grew\n");
        ok = false;
    }
    if (fd_start < 0 || fd_end != fd_start) {
        printf("soak: file descriptors %d -> %d\n", fd_start, fd_end);
        ok = false;
    }
    ids = check_tracks(argv[1], frames);
    /* Every lane sends a car every 71..131 frames: far fewer ids than cars
     * would mean targets stopped coming (max-targets filled by stuck ones). */
    if (ids < frames / 200) {
        printf("soak: only %ld ids in %ld frames: targets did not come and "
               "go\n", ids, frames);
        ok = false;
    }
    printf("soak: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
}
