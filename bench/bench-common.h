/* Benchmark helpers: a monotonic clock, the TSC for cycles, and the CPU's
 * name, so every table can say where it ran; with BENCH_GST defined (the
 * GStreamer programs), the appsrc-fed pipeline they share. */
#ifndef LT_BENCH_COMMON_H
#define LT_BENCH_COMMON_H

#include <stdint.h>

#ifdef BENCH_GST
#include <stdbool.h>
#include <stddef.h>

#include <gst/gst.h>
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds on a monotonic clock. */
double bench_now(void);

/* CPU seconds used by the calling thread (thread != 0) or by the whole
 * process, all its threads: immune to time spent waiting for a core while
 * other processes run on it. */
double bench_cpu_seconds(int thread);

/* Cycles per second of the clock bench_cycles() counts (the TSC on x86-64,
 * measured against bench_now() over 100 ms; on other CPUs, 0: unknown). */
double bench_cycle_hz(void);

/* The CPU's model name from /proc/cpuinfo, or "unknown". */
const char *bench_cpu_name(void);

/* Runs fn(arg) repeatedly for at least min_seconds (and at least 3 times)
 * after one warm-up call and returns the median seconds per call over
 * batches, which shrugs off a core's hiccups better than a mean. */
double bench_time(void (*fn)(void *), void *arg, double min_seconds);

/* The 1-, 5- and 15-minute load averages from /proc/loadavg as "a b c",
 * or "unknown": whether others shared the machine during a run. */
const char *bench_loadavg(void);

#ifdef BENCH_GST
/* Points GStreamer at this build's plugin (BENCH_PLUGIN_DIR) and a registry
 * of the program's own (BENCH_REGISTRY), each unless the environment
 * already sets it. */
void bench_gst_env(void);

/* Parses desc, whose source is "appsrc name=src", and gives the source
 * packed RGB caps of w x h at fps frames a second.  Returns the pipeline
 * and in *src a reference to the source, or NULL with a message in err. */
GstElement *bench_rgb_pipeline(const char *desc, int w, int h, int fps,
                               GstElement **src, char *err, size_t errlen);

/* Pushes frame number index (from 0) of w * h * 3 bytes at data, wrapped
 * (not copied: the memory must outlive the pipeline's use of it) and
 * writable, with its time stamp at fps.  Returns false, with a message in
 * err, if the source refused it or the bus holds an error. */
bool bench_push_frame(GstElement *src, GstBus *bus, uint8_t *data,
                      size_t size, long index, int fps, char *err,
                      size_t errlen);

/* Ends the stream and waits (up to two minutes) for EOS.  Returns true on
 * EOS, false with a message in err on an error or no EOS. */
bool bench_end_stream(GstElement *src, GstBus *bus, char *err,
                      size_t errlen);
#endif

#ifdef __cplusplus
}
#endif

#endif
