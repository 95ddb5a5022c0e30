/* fig13: the paper's figure 13 -- estimated and actual vehicles in view
 * over time, and the execution time of every frame -- with the real
 * elements,
 *
 *   appsrc ! vehicleextract min-width=16 min-height=16 !
 *   templatetrack mode=auto stats-location=... ! fakesink sync=false
 *
 * on tools/scene.c's traffic scenario at 640 x 480, 300 frames at 30 fps,
 * seed 1 (the main job's clip, scripts/main.sh, with its size filter),
 * rendered in-process before anything runs and pushed from memory, so no
 * decoder takes part; the main job's H.264 round trip is left out too.
 * Once with the default mixed paints (40% of the vehicles saturated: the
 * saturation method cannot see grey, white and black ones) and once with
 * scene.h's saturated palette (the same traffic, every vehicle saturated:
 * the method on its own terms).  Saturated clutter (roofs, pools, lawns)
 * is as in the default scene in both.
 *
 * Actual: the vehicles in view in scenegen's truth (a box meeting the
 * image, even under a tree).  Estimated: the in_view column of
 * templatetrack's stats (its active tracks).  Count accuracy: eval.h's
 * eval_count_accuracy, the paper's definition, as tools/evaluate computes
 * it (min-visible 0; fig13 also writes the truth and the stats, so
 * `evaluate --truth T --stats S --tracks S` can check it).
 *
 * Time per frame: buffer probes on vehicleextract's sink pad and on
 * templatetrack's src pad.  Both elements run in appsrc's streaming
 * thread, one after the other, so the time from the buffer entering the
 * first to its leaving the second is their processing time, the stats
 * line included: wall time (CLOCK_MONOTONIC) and that thread's CPU time
 * (CLOCK_THREAD_CPUTIME_ID, which time spent waiting for a core while
 * other processes ran does not inflate).  The pushing thread only wraps
 * frames (max-buffers=2) and waits.  Every frame is reported, the first
 * (which sets the elements up) included.
 *
 *   fig13 [--out DIR] [--palette mixed|saturated] [--frames N] [--no-plot]
 *
 * Writes DIR (default fig13-out)/fig13.csv (mixed) and fig13-saturated.csv,
 * one line per frame (frame,actual,estimated,us,cpu_us), with the truth
 * (*-truth.txt) and templatetrack's stats (*-stats.csv) beside them, then
 * runs tools/plot.py fig13 to draw fig13.png and fig13-saturated.png;
 * prints a markdown table (accuracy; median, 99th percentile and largest
 * time per frame).  Without --palette, both.  Environment: GST_PLUGIN_PATH
 * defaults to the build's gst-plugin/, GST_REGISTRY to a file in the
 * build's bench/. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gst/gst.h>

#include "bench-common.h"
#include "eval.h"
#include "scene.h"

#ifndef FIG13_PLOT_SCRIPT
#define FIG13_PLOT_SCRIPT "tools/plot.py"
#endif

#define WIDTH 640
#define HEIGHT 480
#define FPS 30
#define MIN_SIZE 16       /* the main job's size filter (scripts/main.sh) */
#define MAX_BOXES 512

/* What the two probes share: both run in the streaming thread, and the
 * main thread reads it only after the pipeline has stopped. */
typedef struct {
    int frames;           /* buffers out of templatetrack so far */
    int max_frames;
    double t_in, cpu_in;  /* of the buffer inside the elements */
    bool inside;
    double *us, *cpu_us;  /* per frame, from 0 */
} probe_state;

static GstPadProbeReturn
enter_probe(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    probe_state *st = data;

    (void)pad;
    (void)info;
    /* The CPU clock first: its system call stays outside the wall
     * interval. */
    st->cpu_in = bench_cpu_seconds(1);
    st->t_in = bench_now();
    st->inside = true;
    return GST_PAD_PROBE_OK;
}

static GstPadProbeReturn
leave_probe(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    probe_state *st = data;
    double now = bench_now(), cpu = bench_cpu_seconds(1);

    (void)pad;
    (void)info;
    if (st->inside && st->frames < st->max_frames) {
        st->us[st->frames] = 1e6 * (now - st->t_in);
        st->cpu_us[st->frames] = 1e6 * (cpu - st->cpu_in);
        st->frames++;
    }
    st->inside = false;
    return GST_PAD_PROBE_OK;
}

static void
add_probe(GstElement *pipeline, const char *element, const char *pad_name,
          GstPadProbeCallback cb, probe_state *st)
{
    GstElement *e = gst_bin_get_by_name(GST_BIN(pipeline), element);
    GstPad *pad = gst_element_get_static_pad(e, pad_name);

    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, cb, st, NULL);
    gst_object_unref(pad);
    gst_object_unref(e);
}

/* Pushes the frames through the elements, writing the stats to
 * stats_path; the per-frame times land in st.  Returns 0, or -1 with a
 * message. */
static int
run_elements(uint8_t *const *frames, int n, const char *stats_path,
             probe_state *st)
{
    static const char desc[] =
        "appsrc name=src format=time block=true max-buffers=2 ! "
        "vehicleextract name=extract min-width=" G_STRINGIFY(MIN_SIZE)
        " min-height=" G_STRINGIFY(MIN_SIZE) " ! "
        "templatetrack name=track mode=auto ! fakesink sync=false";
    size_t size = (size_t)WIDTH * HEIGHT * 3;
    GstElement *pipeline, *src, *track;
    GstBus *bus;
    char err[256];
    bool ok = true;

    pipeline = bench_rgb_pipeline(desc, WIDTH, HEIGHT, FPS, &src, err,
                                  sizeof err);
    if (!pipeline) {
        fprintf(stderr, "fig13: %s\n", err);
        return -1;
    }
    track = gst_bin_get_by_name(GST_BIN(pipeline), "track");
    g_object_set(track, "stats-location", stats_path, NULL);
    gst_object_unref(track);
    add_probe(pipeline, "extract", "sink", enter_probe, st);
    add_probe(pipeline, "track", "src", leave_probe, st);
    bus = gst_element_get_bus(pipeline);
    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    for (long i = 0; i < n && ok; i++)
        ok = bench_push_frame(src, bus, frames[i], size, i, FPS, err,
                              sizeof err);
    if (ok)
        ok = bench_end_stream(src, bus, err, sizeof err);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(src);
    gst_object_unref(pipeline);
    if (!ok) {
        fprintf(stderr, "fig13: the pipeline failed: %s\n", err);
        return -1;
    }
    if (st->frames != n) {
        fprintf(stderr, "fig13: %d frames pushed, %d timed\n", n,
                st->frames);
        return -1;
    }
    return 0;
}

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return (x > y) - (x < y);
}

/* Median, 99th percentile (nearest rank) and largest of v[0..n-1]. */
typedef struct {
    double median, p99, max;
    int max_frame;        /* 1-based */
} time_stats;

static void
summarise(const double *v, int n, time_stats *out)
{
    double *s = malloc((size_t)n * sizeof *s);

    out->max_frame = 1;
    for (int i = 0; i < n; i++)
        if (v[i] > v[out->max_frame - 1])
            out->max_frame = i + 1;
    if (!s) {
        out->median = out->p99 = out->max = NAN;
        return;
    }
    memcpy(s, v, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, cmp_double);
    out->median = n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
    out->p99 = s[(int)ceil(0.99 * n) - 1];
    out->max = s[n - 1];
    free(s);
}

static FILE *
open_out(const char *dir, const char *name, const char *suffix,
         char *path, size_t pathlen)
{
    FILE *f;

    snprintf(path, pathlen, "%s/%s%s", dir, name, suffix);
    f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "fig13: could not open \"%s\" for writing: %s\n",
                path, strerror(errno));
    return f;
}

/* Renders the clip in one palette (frames and truth), runs the elements
 * and writes DIR/NAME.csv; prints the table's row.  Returns 0 or -1. */
static int
figure(const char *dir, scene_palette palette, int n_frames, bool plot)
{
    const char *name = palette == SCENE_PALETTE_MIXED ? "fig13" :
        "fig13-saturated";
    size_t size = (size_t)WIDTH * HEIGHT * 3;
    scene_config cfg;
    scene *sc = NULL;
    scene_box *boxes = malloc(MAX_BOXES * sizeof *boxes);
    uint8_t **frames = calloc((size_t)n_frames, sizeof *frames);
    probe_state st = {0};
    eval_seq truth;
    eval_counts actual = {NULL, 0}, est = {NULL, 0};
    eval_count_result acc;
    eval_params ep;
    time_stats wall, cpu;
    char err[256], path[4096], stats_path[4096];
    FILE *tf = NULL, *f = NULL;
    int ret = -1;

    eval_seq_init(&truth);
    st.max_frames = n_frames;
    st.us = calloc((size_t)n_frames, sizeof *st.us);
    st.cpu_us = calloc((size_t)n_frames, sizeof *st.cpu_us);
    if (!boxes || !frames || !st.us || !st.cpu_us) {
        fprintf(stderr, "fig13: out of memory\n");
        goto done;
    }
    scene_config_init(&cfg, WIDTH, HEIGHT);
    cfg.frames = n_frames;
    cfg.fps = FPS;
    cfg.palette = palette;
    if (scene_new(&cfg, &sc, err, sizeof err) != 0) {
        fprintf(stderr, "fig13: scene: %s\n", err);
        goto done;
    }
    if (!(tf = open_out(dir, name, "-truth.txt", path, sizeof path)))
        goto done;
    for (int i = 0; i < n_frames; i++) {
        int nb;

        frames[i] = malloc(size);
        if (!frames[i]) {
            fprintf(stderr, "fig13: out of memory\n");
            goto done;
        }
        nb = scene_next(sc, frames[i], WIDTH * 3, boxes, MAX_BOXES);
        nb = nb < MAX_BOXES ? nb : MAX_BOXES;
        for (int b = 0; b < nb; b++) {
            eval_box e = {
                .frame = i + 1, .id = boxes[b].id, .left = boxes[b].left,
                .top = boxes[b].top, .width = boxes[b].width,
                .height = boxes[b].height, .cx = boxes[b].cx,
                .cy = boxes[b].cy, .visible = boxes[b].visible,
            };

            if (eval_seq_add(&truth, &e) != 0) {
                fprintf(stderr, "fig13: out of memory\n");
                goto done;
            }
        }
        if (scene_write_truth(tf, i + 1, boxes, nb) != 0) {
            fprintf(stderr, "fig13: writing %s failed\n", path);
            goto done;
        }
    }
    if (fclose(tf) != 0) {
        tf = NULL;
        fprintf(stderr, "fig13: writing %s failed\n", path);
        goto done;
    }
    tf = NULL;
    if (eval_seq_finish(&truth, "truth", err, sizeof err) != 0) {
        fprintf(stderr, "fig13: %s\n", err);
        goto done;
    }

    snprintf(stats_path, sizeof stats_path, "%s/%s-stats.csv", dir, name);
    if (run_elements(frames, n_frames, stats_path, &st) != 0)
        goto done;

    if (!(f = fopen(stats_path, "r"))) {
        fprintf(stderr, "fig13: could not open \"%s\": %s\n", stats_path,
                strerror(errno));
        goto done;
    }
    if (eval_read_stats(f, stats_path, &est, err, sizeof err) != 0) {
        fprintf(stderr, "fig13: %s\n", err);
        goto done;
    }
    fclose(f);
    f = NULL;
    eval_params_init(&ep);
    if (eval_counts_from_seq(&truth, n_frames, &actual) != 0 ||
        eval_count_accuracy(&truth, &est, n_frames, &ep, &acc) != 0) {
        fprintf(stderr, "fig13: cannot score the counts\n");
        goto done;
    }

    if (!(f = open_out(dir, name, ".csv", path, sizeof path)))
        goto done;
    fprintf(f, "frame,actual,estimated,us,cpu_us\n");
    for (int i = 1; i <= n_frames; i++)
        fprintf(f, "%d,%d,%d,%.1f,%.1f\n", i, actual.in_view[i],
                i <= est.last_frame ? est.in_view[i] : -1, st.us[i - 1],
                st.cpu_us[i - 1]);
    if (fclose(f) != 0) {
        f = NULL;
        fprintf(stderr, "fig13: writing %s failed\n", path);
        goto done;
    }
    f = NULL;

    summarise(st.us, n_frames, &wall);
    summarise(st.cpu_us, n_frames, &cpu);
    printf("| %s | %.3f | %d | %.2f | %.2f | %.0f | %.0f | %.0f (frame %d) "
           "| %.0f | %.0f | %.0f (frame %d) |\n", scene_palette_name(palette),
           acc.accuracy, acc.frames, acc.mean_actual, acc.mean_estimated,
           wall.median, wall.p99, wall.max, wall.max_frame, cpu.median,
           cpu.p99, cpu.max, cpu.max_frame);
    fflush(stdout);
    if (plot) {
        char cmd[12288];

        snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' fig13 '%s' "
                 "'%s/%s.png' '%s palette: count accuracy %.3f'",
                 FIG13_PLOT_SCRIPT, path, dir, name,
                 scene_palette_name(palette), acc.accuracy);
        if (system(cmd) != 0)
            fprintf(stderr, "fig13: no plot (%s failed: needs "
                    "/usr/bin/python3 with python3-matplotlib)\n", cmd);
    }
    ret = 0;
done:
    if (tf)
        fclose(tf);
    if (f)
        fclose(f);
    for (int i = 0; frames && i < n_frames; i++)
        free(frames[i]);
    free(frames);
    free(boxes);
    free(st.us);
    free(st.cpu_us);
    eval_counts_free(&actual);
    eval_counts_free(&est);
    eval_seq_free(&truth);
    scene_free(sc);
    return ret;
}

int
main(int argc, char **argv)
{
    const char *dir = "fig13-out";
    int n_frames = 300, first = 0, last = SCENE_PALETTE_COUNT - 1, ret = 0;
    bool plot = true;

    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            dir = argv[++i];
        } else if (!strcmp(argv[i], "--palette") && i + 1 < argc) {
            first = last = scene_palette_from_name(argv[++i]);
            if (first == SCENE_PALETTE_COUNT) {
                fprintf(stderr, "fig13: unknown palette '%s' (mixed, "
                        "saturated)\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(argv[i], "--frames") && i + 1 < argc) {
            n_frames = atoi(argv[++i]);
            if (n_frames < 1 || n_frames > 3000) {
                fprintf(stderr, "fig13: --frames needs 1..3000\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--no-plot")) {
            plot = false;
        } else {
            fprintf(stderr, "usage: fig13 [--out DIR] [--palette "
                    "mixed|saturated] [--frames N] [--no-plot]\n");
            return 2;
        }
    }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "fig13: %s: %s\n", dir, strerror(errno));
        return 1;
    }
    bench_gst_env();
    gst_init(NULL, NULL);

    printf("## Figure 13: vehicles in view and time per frame\n\n");
    printf("appsrc ! vehicleextract min-width=%d min-height=%d ! "
           "templatetrack mode=auto stats-location=... ! fakesink "
           "sync=false, on tools/scene.c's traffic scenario, %dx%d, %d "
           "frames at %d fps, seed 1, rendered before the run and pushed "
           "from memory.  CPU: %s.  Load average before: %s.  Time per "
           "frame: from the buffer entering vehicleextract to its leaving "
           "templatetrack (pad probes; one streaming thread), wall and that "
           "thread's CPU time, microseconds, every frame.\n\n", MIN_SIZE,
           MIN_SIZE, WIDTH, HEIGHT, n_frames, FPS, bench_cpu_name(),
           bench_loadavg());
    printf("| palette | count accuracy | frames scored | actual (mean) | "
           "estimated (mean) | us median | us p99 | us max | CPU us median "
           "| CPU us p99 | CPU us max |\n");
    printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    fflush(stdout);
    for (int p = first; p <= last; p++)
        if (figure(dir, (scene_palette)p, n_frames, plot) != 0)
            ret = 1;
    printf("\nLoad average after: %s.\n", bench_loadavg());
    return ret;
}
