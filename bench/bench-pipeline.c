/* bench-pipeline: the whole GStreamer pipeline's throughput on one core,
 *
 *   appsrc ! vehicleextract ! templatetrack mode=manual targets=... !
 *   fakesink sync=false
 *
 * at 640x480, 1280x720 and 1920x1080 with 1, 10 and 50 targets, against a
 * baseline appsrc ! fakesink sync=false fed the same frames (the
 * framework's own cost: the handoff from the pushing thread to appsrc's
 * streaming thread, buffer wrapping, caps, the sink), and the peak
 * resident memory of each run.
 *
 * Frames: 24 frames of tools/scene.c's traffic scenario (default
 * configuration) at each size, rendered before any timing and held in
 * memory; each run pushes them in a loop, wrapped without copying.
 * vehicleextract uses a size filter of 16 x 16 pixels per 640 of width
 * (scene.h: the paper's W/10 filter rejects the scene's cars at vehicle
 * scale 1).  Targets: first the vehicles in view on the first frame whose
 * template and search window fit inside the frame (id 1, the scene's
 * designated target, first), then a regular grid over the rest of the
 * frame where templates fit, so with 10 and 50 targets most are on road,
 * roofs and lawns rather than on vehicles.  The tracker's cost does not
 * depend on what a template shows: every target searches its whole window
 * (templatetrack's defaults, lt_default_template_size() and
 * lt_default_search_size(): 16 and 64 at 640 x 480).  max-score is 0, so no track is dropped for a poor match; one
 * whose template reaches the frame's edge is, so the table gives the
 * fewest tracks seen in any timed frame.
 *
 * One core: the process is pinned to the first CPU it may run on (CPU 0,
 * or the first of those taskset gave it) with sched_setaffinity before
 * anything starts, so the pushing thread and appsrc's streaming thread (the
 * pipeline's only one: no queue) share that core.  Each run is a child
 * process of its own (fork), so that its VmHWM (from /proc/self/status
 * after the run) is that run's peak; it includes the held frames, which the
 * baseline holds as well, hence the column above the baseline.
 *
 * Timing: a buffer probe on fakesink's sink pad notes the time at buffer
 * WARMUP and at every buffer after it; the main thread pushes until at
 * least the run's seconds have passed since buffer WARMUP (and at least
 * MIN_TIMED frames), then sends EOS.  fps = timed frames / time from
 * buffer WARMUP to the last.  Streams per core: floor(fps / 30), at
 * 640x480 only.
 *
 * Usage: bench-pipeline [SECONDS]   (per run, default 2)
 * Environment: GST_PLUGIN_PATH defaults to the build's gst-plugin/,
 * GST_REGISTRY to a file in the build's bench/; LIBTRACK_SIMD forces a
 * kernel set as everywhere else. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gst/gst.h>
#include <gst/video/video.h>
#include <libtrack/lt-sad.h>

#include "bench-common.h"
#include "scene.h"

#define N_FRAMES 24
#define WARMUP 10
#define MIN_TIMED 20
#define MAX_VEHICLES 256

static const int sizes[][2] = {{640, 480}, {1280, 720}, {1920, 1080}};
static const int target_counts[] = {1, 10, 50};

/* What a child run sends back to the parent through a pipe. */
typedef struct {
    int ok;
    long frames;      /* timed frames */
    double seconds;   /* from buffer WARMUP to the last */
    double cpu;       /* the process's CPU time over the same span */
    long hwm_kb;      /* VmHWM after the run */
    int min_tracks;   /* fewest "track" metas on a timed buffer */
    char err[160];
} run_result;

/* State the probe shares with the pushing thread. */
typedef struct {
    gint count;       /* buffers seen by the sink, atomic */
    double t0, t_last;
    double cpu0, cpu_last;
    int min_tracks;
    GQuark track_quark;
} probe_state;

static long
vm_hwm_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;

    if (!f)
        return -1;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "VmHWM:", 6) == 0) {
            kb = atol(line + 6);
            break;
        }
    fclose(f);
    return kb;
}

static GstPadProbeReturn
sink_probe(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    probe_state *st = data;
    GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
    double now = bench_now();
    gint n = g_atomic_int_get(&st->count) + 1;

    (void)pad;
    if (n >= WARMUP) {
        GstMeta *m;
        gpointer it = NULL;
        int tracks = 0;

        while ((m = gst_buffer_iterate_meta_filtered(
                    buf, &it, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
            if (((GstVideoRegionOfInterestMeta *)m)->roi_type ==
                st->track_quark)
                tracks++;
        }
        if (n == WARMUP || tracks < st->min_tracks)
            st->min_tracks = tracks;
        if (n == WARMUP) {
            st->t0 = now;
            st->cpu0 = bench_cpu_seconds(0);
        }
        st->t_last = now;
        st->cpu_last = bench_cpu_seconds(0);
    }
    /* Written after t0, read by the pusher before t0: a full barrier. */
    g_atomic_int_set(&st->count, n);
    return GST_PAD_PROBE_OK;
}

/* One run in this (child) process: targets NULL for the baseline. */
static void
run_pipeline(int w, int h, uint8_t *const *frames, const char *targets,
             double seconds, run_result *res)
{
    size_t frame_size = (size_t)w * h * 3;
    probe_state st = {0};
    GstElement *pipeline, *src, *sink;
    GstPad *pad;
    GstBus *bus;
    gchar *desc;
    int min_size = 16 * w / 640;
    long pushed = 0;
    bool ok = true, ended;
    char end_err[160];

    st.track_quark = g_quark_from_static_string("track");
    if (targets)
        desc = g_strdup_printf(
            "appsrc name=src format=time block=true max-buffers=2 ! "
            "vehicleextract min-width=%d min-height=%d ! "
            "templatetrack mode=manual max-score=0 targets=\"%s\" ! "
            "fakesink name=sink sync=false", min_size, min_size, targets);
    else
        desc = g_strdup("appsrc name=src format=time block=true "
                        "max-buffers=2 ! fakesink name=sink sync=false");
    pipeline = bench_rgb_pipeline(desc, w, h, 30, &src, res->err,
                                  sizeof res->err);
    g_free(desc);
    if (!pipeline)
        return;
    sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    pad = gst_element_get_static_pad(sink, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, sink_probe, &st, NULL);
    gst_object_unref(pad);

    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    bus = gst_element_get_bus(pipeline);
    /* Neither element draws here, so the frames stay as rendered. */
    while ((ok = bench_push_frame(src, bus, frames[pushed % N_FRAMES],
                                  frame_size, pushed, 30, res->err,
                                  sizeof res->err))) {
        gint seen = g_atomic_int_get(&st.count);

        pushed++;
        if (seen >= WARMUP + MIN_TIMED && bench_now() - st.t0 >= seconds)
            break;
    }
    ended = bench_end_stream(src, bus, end_err, sizeof end_err);
    if (ok && !ended)
        snprintf(res->err, sizeof res->err, "%s", end_err);
    if (ok && ended) {
        res->ok = 1;
        res->frames = g_atomic_int_get(&st.count) - WARMUP;
        res->seconds = st.t_last - st.t0;
        res->cpu = st.cpu_last - st.cpu0;
        res->min_tracks = st.min_tracks;
    }
    res->hwm_kb = vm_hwm_kb();
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(sink);
    gst_object_unref(src);
    gst_object_unref(pipeline);
}

/* Forks a child for one run, so that its VmHWM is its own. */
static void
run_child(int w, int h, uint8_t *const *frames, const char *targets,
          double seconds, run_result *res)
{
    int fds[2];
    pid_t pid;

    memset(res, 0, sizeof *res);
    if (pipe(fds) != 0) {
        snprintf(res->err, sizeof res->err, "pipe failed");
        return;
    }
    fflush(stdout);
    pid = fork();
    if (pid < 0) {
        snprintf(res->err, sizeof res->err, "fork failed");
        close(fds[0]);
        close(fds[1]);
        return;
    }
    if (pid == 0) {
        run_result r;
        ssize_t n;

        memset(&r, 0, sizeof r);
        close(fds[0]);
        gst_init(NULL, NULL);
        run_pipeline(w, h, frames, targets, seconds, &r);
        n = write(fds[1], &r, sizeof r);
        _exit(n == (ssize_t)sizeof r ? 0 : 1);
    }
    close(fds[1]);
    if (read(fds[0], res, sizeof *res) != (ssize_t)sizeof *res) {
        memset(res, 0, sizeof *res);
        snprintf(res->err, sizeof res->err, "the run died");
    }
    close(fds[0]);
    waitpid(pid, NULL, 0);
}

/* n targets as "x,y;...": vehicles in view first, then a grid; returns the
 * number placed on vehicles. */
static int
place_targets(int w, int h, const scene_box *boxes, int n_boxes, int n,
              char *out, size_t outlen)
{
    int nt = lt_default_template_size(w, h);
    int search = lt_default_search_size(w, h);
    /* The template, the search window and a few pixels of motion inside
     * the frame, so that no track starts at the edge (and is dropped). */
    int margin = (search > nt ? search : nt) / 2 + nt / 2 + 4;
    int x0 = margin, x1 = w - 1 - margin, y0 = margin, y1 = h - 1 - margin;
    int placed = 0, on_vehicles = 0, grid_n, cols, rows;
    size_t len = 0;

    out[0] = 0;
    for (int i = 0; i < n_boxes && placed < n; i++) {
        int x = (int)lround(boxes[i].cx), y = (int)lround(boxes[i].cy);

        if (boxes[i].visible < 0.9 || x < x0 || x > x1 || y < y0 || y > y1)
            continue;
        len += (size_t)snprintf(out + len, outlen - len, "%s%d,%d",
                                placed ? ";" : "", x, y);
        placed++;
        on_vehicles++;
    }
    grid_n = n - placed;
    if (grid_n <= 0)
        return on_vehicles;
    cols = (int)ceil(sqrt((double)grid_n * (x1 - x0) / (y1 - y0)));
    if (cols < 1)
        cols = 1;
    rows = (grid_n + cols - 1) / cols;
    for (int r = 0; r < rows && placed < n; r++)
        for (int c = 0; c < cols && placed < n; c++) {
            int x = x0 + (int)((c + 0.5) * (x1 - x0) / cols);
            int y = y0 + (int)((r + 0.5) * (y1 - y0) / rows);

            len += (size_t)snprintf(out + len, outlen - len, "%s%d,%d",
                                    placed ? ";" : "", x, y);
            placed++;
        }
    return on_vehicles;
}

int
main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 2.0;
    static scene_box boxes[MAX_VEHICLES];
    cpu_set_t cpus;
    int cpu = 0;
    bool all_ok = true;

    if (argc > 2 || !(seconds > 0 && seconds <= 600)) {
        fprintf(stderr, "usage: bench-pipeline [SECONDS per run, 0..600]\n");
        return 2;
    }
    bench_gst_env();
    /* The first CPU this process may run on (CPU 0 unless it was started
     * under taskset or a cpuset): a run confined to other cores stays
     * there. */
    if (sched_getaffinity(0, sizeof cpus, &cpus) == 0)
        while (cpu < CPU_SETSIZE - 1 && !CPU_ISSET(cpu, &cpus))
            cpu++;
    CPU_ZERO(&cpus);
    CPU_SET(cpu, &cpus);
    if (sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
        fprintf(stderr, "bench-pipeline: sched_setaffinity(CPU %d): %s\n",
                cpu, strerror(errno));
        return 1;
    }

    printf("## Whole pipeline on one core: appsrc ! vehicleextract ! "
           "templatetrack mode=manual ! fakesink sync=false\n\n");
    printf("CPU: %s; the process pinned to CPU %d (sched_setaffinity), one "
           "streaming thread (appsrc's; no queue) plus the pushing thread on "
           "that core; other processes may have shared the machine.  Frames: "
           "%d of tools/scene.c's traffic scenario held in memory and pushed "
           "in a loop, %.1f s timed per run after %d frames of warm-up; each "
           "run in a process of its own.  Baseline: appsrc ! fakesink "
           "sync=false with the same frames.  Targets: vehicles in view on "
           "the first frame first, then a grid where templates fit (most of "
           "10 and 50 are not on vehicles).\n\n",
           bench_cpu_name(), cpu, N_FRAMES, seconds, WARMUP);
    printf("| resolution | targets | on vehicles | tracked (min) | fps | "
           "ms/frame | ms/frame above baseline | CPU ms/frame | CPU ms/frame "
           "above baseline | VmHWM (MiB) | VmHWM above baseline (MiB) | "
           "640x480 30 fps streams/core (by fps / by CPU) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");

    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int w = sizes[s][0], h = sizes[s][1];
        size_t frame_size = (size_t)w * h * 3;
        uint8_t *frames[N_FRAMES];
        int n_boxes = 0;
        scene_config cfg;
        scene *sc = NULL;
        char err[256];
        run_result base, r;
        double base_ms = 0, base_cpu_ms = 0;

        scene_config_init(&cfg, w, h);
        cfg.frames = N_FRAMES;
        if (scene_new(&cfg, &sc, err, sizeof err) != 0) {
            fprintf(stderr, "bench-pipeline: scene: %s\n", err);
            return 1;
        }
        for (int i = 0; i < N_FRAMES; i++) {
            int nb;

            frames[i] = malloc(frame_size);
            if (!frames[i]) {
                fprintf(stderr, "bench-pipeline: out of memory\n");
                return 1;
            }
            nb = scene_next(sc, frames[i], w * 3, i == 0 ? boxes : NULL,
                            i == 0 ? MAX_VEHICLES : 0);
            if (i == 0)
                n_boxes = nb < MAX_VEHICLES ? nb : MAX_VEHICLES;
        }
        scene_free(sc);

        run_child(w, h, frames, NULL, seconds, &base);
        if (base.ok) {
            base_ms = 1e3 * base.seconds / (double)base.frames;
            base_cpu_ms = 1e3 * base.cpu / (double)base.frames;
            printf("| %dx%d | baseline | - | - | %.0f | %.4f | - | %.4f | - "
                   "| %.1f | - | - |\n", w, h,
                   (double)base.frames / base.seconds, base_ms, base_cpu_ms,
                   (double)base.hwm_kb / 1024.0);
        } else {
            printf("| %dx%d | baseline | failed: %s |\n", w, h, base.err);
            all_ok = false;
        }
        for (size_t t = 0; t < sizeof target_counts / sizeof target_counts[0];
             t++) {
            int n = target_counts[t], on_vehicles;
            char targets[2048];
            double fps, ms, cpu_ms;
            char streams[32];

            on_vehicles = place_targets(w, h, boxes, n_boxes, n, targets,
                                        sizeof targets);
            run_child(w, h, frames, targets, seconds, &r);
            if (!r.ok) {
                printf("| %dx%d | %d | failed: %s |\n", w, h, n, r.err);
                all_ok = false;
                continue;
            }
            fps = (double)r.frames / r.seconds;
            ms = 1e3 * r.seconds / (double)r.frames;
            cpu_ms = 1e3 * r.cpu / (double)r.frames;
            if (w == 640 && h == 480)
                snprintf(streams, sizeof streams, "%d / %d",
                         (int)floor(fps / 30),
                         (int)floor(1e3 / cpu_ms / 30));
            else
                snprintf(streams, sizeof streams, "-");
            printf("| %dx%d | %d | %d | %d | %.1f | %.3f | %.3f | %.3f | "
                   "%.3f | %.1f | %.1f | %s |\n", w, h, n, on_vehicles,
                   r.min_tracks, fps, ms,
                   base.ok ? ms - base_ms : (double)NAN, cpu_ms,
                   base.ok ? cpu_ms - base_cpu_ms : (double)NAN,
                   (double)r.hwm_kb / 1024.0,
                   base.ok ? (double)(r.hwm_kb - base.hwm_kb) / 1024.0 : (double)NAN,
                   streams);
        }
        for (int i = 0; i < N_FRAMES; i++)
            free(frames[i]);
    }
    printf("\nVmHWM includes the %d held frames (%.1f / %.1f / %.1f MiB at "
           "the three sizes), as the baseline's does.  CPU ms/frame: the "
           "process's CPU time (all its threads, CLOCK_PROCESS_CPUTIME_ID) "
           "over the timed frames, which time spent waiting for the core "
           "while others ran does not inflate.  Streams/core: "
           "floor(fps / 30), and floor(1000 / (30 CPU ms/frame)), at "
           "640x480.\n", N_FRAMES,
           640.0 * 480 * 3 * N_FRAMES / 1048576.0,
           1280.0 * 720 * 3 * N_FRAMES / 1048576.0,
           1920.0 * 1080 * 3 * N_FRAMES / 1048576.0);
    return all_ok ? 0 : 1;
}
