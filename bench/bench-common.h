/* Benchmark helpers: a monotonic clock, the TSC for cycles, and the CPU's
 * name, so every table can say where it ran. */
#ifndef LT_BENCH_COMMON_H
#define LT_BENCH_COMMON_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds on a monotonic clock. */
double bench_now(void);

/* Cycles per second of the clock bench_cycles() counts (the TSC on x86-64,
 * measured against bench_now() over 100 ms; on other CPUs, 0: unknown). */
double bench_cycle_hz(void);

/* The CPU's model name from /proc/cpuinfo, or "unknown". */
const char *bench_cpu_name(void);

/* Runs fn(arg) repeatedly for at least min_seconds (and at least 3 times)
 * after one warm-up call and returns the median seconds per call over
 * batches, which shrugs off a core's hiccups better than a mean. */
double bench_time(void (*fn)(void *), void *arg, double min_seconds);

#ifdef __cplusplus
}
#endif

#endif
