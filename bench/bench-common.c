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

double
bench_now(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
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
