/* Benchmark helpers (see bench-common.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench-common.h"

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

static double
clock_seconds(clockid_t id)
{
    struct timespec ts;

    clock_gettime(id, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

double
bench_now(void)
{
    return clock_seconds(CLOCK_MONOTONIC);
}

double
bench_cpu_seconds(int thread)
{
    return clock_seconds(thread ? CLOCK_THREAD_CPUTIME_ID :
                         CLOCK_PROCESS_CPUTIME_ID);
}

double
bench_cycle_hz(void)
{
#if defined(__x86_64__)
    static double hz;

    if (hz == 0) {
        double t0 = bench_now(), t1;
        uint64_t c0 = __rdtsc(), c1;

        do
            t1 = bench_now();
        while (t1 - t0 < 0.1);
        c1 = __rdtsc();
        hz = (double)(c1 - c0) / (t1 - t0);
    }
    return hz;
#else
    return 0;
#endif
}

const char *
bench_cpu_name(void)
{
    static char name[128] = "unknown";
    static int done;
    char line[512];
    FILE *f;

    if (done)
        return name;
    done = 1;
    f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return name;
    while (fgets(line, sizeof line, f)) {
        char *colon = strchr(line, ':');

        if (colon && (strncmp(line, "model name", 10) == 0 ||
                      strncmp(line, "Model", 5) == 0)) {
            colon++;
            while (*colon == ' ' || *colon == '\t')
                colon++;
            snprintf(name, sizeof name, "%s", colon);
            name[strcspn(name, "\n")] = 0;
            break;
        }
    }
    fclose(f);
    return name;
}

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return (x > y) - (x < y);
}

double
bench_time(void (*fn)(void *), void *arg, double min_seconds)
{
    enum { BATCHES = 15 };
    double per[BATCHES], t0, t1;
    long reps = 1;

    fn(arg);
    /* Size a batch to about min_seconds / BATCHES. */
    for (;;) {
        t0 = bench_now();
        for (long i = 0; i < reps; i++)
            fn(arg);
        t1 = bench_now();
        if (t1 - t0 >= min_seconds / BATCHES || reps > (1L << 30))
            break;
        reps *= 2;
    }
    for (int b = 0; b < BATCHES; b++) {
        t0 = bench_now();
        for (long i = 0; i < reps; i++)
            fn(arg);
        t1 = bench_now();
        per[b] = (t1 - t0) / (double)reps;
    }
    qsort(per, BATCHES, sizeof per[0], cmp_double);
    return per[BATCHES / 2];
}

const char *
bench_loadavg(void)
{
    static char load[64] = "unknown";
    FILE *f = fopen("/proc/loadavg", "r");
    double a, b, c;

    if (f && fscanf(f, "%lf %lf %lf", &a, &b, &c) == 3)
        snprintf(load, sizeof load, "%.2f %.2f %.2f", a, b, c);
    if (f)
        fclose(f);
    return load;
}

#ifdef BENCH_GST
#include <gst/app/gstappsrc.h>

void
bench_gst_env(void)
{
#ifdef BENCH_PLUGIN_DIR
    setenv("GST_PLUGIN_PATH", BENCH_PLUGIN_DIR, 0);
#endif
#ifdef BENCH_REGISTRY
    setenv("GST_REGISTRY", BENCH_REGISTRY, 0);
#endif
}

GstElement *
bench_rgb_pipeline(const char *desc, int w, int h, int fps, GstElement **src,
                   char *err, size_t errlen)
{
    GError *gerr = NULL;
    GstElement *pipeline = gst_parse_launch(desc, &gerr);
    GstCaps *caps;

    *src = NULL;
    if (!pipeline || gerr) {
        snprintf(err, errlen, "cannot build the pipeline: %s",
                 gerr ? gerr->message : "?");
        if (gerr)
            g_error_free(gerr);
        if (pipeline)
            gst_object_unref(pipeline);
        return NULL;
    }
    *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
    if (!*src) {
        snprintf(err, errlen, "the pipeline has no element named src");
        gst_object_unref(pipeline);
        return NULL;
    }
    caps = gst_caps_new_simple("video/x-raw", "format", G_TYPE_STRING, "RGB",
                               "width", G_TYPE_INT, w, "height", G_TYPE_INT,
                               h, "framerate", GST_TYPE_FRACTION, fps, 1,
                               NULL);
    gst_app_src_set_caps(GST_APP_SRC(*src), caps);
    gst_caps_unref(caps);
    return pipeline;
}

/* The text of an error message. */
static void
error_text(GstMessage *msg, char *err, size_t errlen)
{
    GError *gerr = NULL;

    gst_message_parse_error(msg, &gerr, NULL);
    snprintf(err, errlen, "%s", gerr ? gerr->message : "error");
    if (gerr)
        g_error_free(gerr);
}

/* Whether the bus holds an error (taking it, its text in err). */
static bool
bus_error(GstBus *bus, char *err, size_t errlen)
{
    GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);

    if (!msg)
        return false;
    error_text(msg, err, errlen);
    gst_message_unref(msg);
    return true;
}

bool
bench_push_frame(GstElement *src, GstBus *bus, uint8_t *data, size_t size,
                 long index, int fps, char *err, size_t errlen)
{
    GstBuffer *buf = gst_buffer_new_wrapped_full(0, data, size, 0, size,
                                                 NULL, NULL);

    GST_BUFFER_PTS(buf) = gst_util_uint64_scale(index, GST_SECOND, fps);
    GST_BUFFER_DURATION(buf) = gst_util_uint64_scale(1, GST_SECOND, fps);
    if (gst_app_src_push_buffer(GST_APP_SRC(src), buf) != GST_FLOW_OK) {
        if (!bus_error(bus, err, errlen))
            snprintf(err, errlen, "push refused at frame %ld", index + 1);
        return false;
    }
    return !bus_error(bus, err, errlen);
}

bool
bench_end_stream(GstElement *src, GstBus *bus, char *err, size_t errlen)
{
    GstMessage *msg;

    gst_app_src_end_of_stream(GST_APP_SRC(src));
    msg = gst_bus_timed_pop_filtered(bus, 120 * GST_SECOND,
                                     GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
    if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS) {
        gst_message_unref(msg);
        return true;
    }
    if (msg) {
        error_text(msg, err, errlen);
        gst_message_unref(msg);
    } else {
        snprintf(err, errlen, "no EOS");
    }
    return false;
}
#endif
