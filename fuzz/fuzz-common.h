/* Helpers shared by the libFuzzer targets: a reader that turns the fuzz
 * input into numbers (zeros once it runs out, so every input is usable),
 * and a check that aborts with a message, so that libFuzzer records the
 * input as a crash. */
#ifndef LT_FUZZ_COMMON_H
#define LT_FUZZ_COMMON_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const uint8_t *p;
    size_t left;
} fz_reader;

static inline uint8_t fz_u8(fz_reader *r)
{
    uint8_t v = 0;

    if (r->left > 0) {
        v = *r->p++;
        r->left--;
    }
    return v;
}

static inline uint32_t fz_u32(fz_reader *r)
{
    uint32_t v = 0;
    int i;

    for (i = 0; i < 4; i++)
        v |= (uint32_t)fz_u8(r) << (8 * i);
    return v;
}

/* lo..hi inclusive (hi - lo below 2^32). */
static inline int fz_range(fz_reader *r, int lo, int hi)
{
    uint32_t span = (uint32_t)((int64_t)hi - lo + 1);
    uint32_t v = span <= 256 ? fz_u8(r) : fz_u32(r);

    return (int)((int64_t)lo + (span ? v % span : v));
}

/* Mostly lo..hi, but one time in eight any int at all, so that the
 * argument checks see values outside the range. */
static inline int fz_int(fz_reader *r, int lo, int hi)
{
    if ((fz_u8(r) & 7) == 0)
        return (int)fz_u32(r);
    return fz_range(r, lo, hi);
}

/* Mostly lo..hi in 1/256 steps, sometimes NaN, an infinity or any bit
 * pattern. */
static inline double fz_double(fz_reader *r, double lo, double hi)
{
    uint8_t sel = fz_u8(r);
    uint64_t bits;
    double d;

    switch (sel & 15) {
    case 0:
        return (double)NAN;
    case 1:
        return (sel & 16) ? (double)INFINITY : -(double)INFINITY;
    case 2:
        bits = (uint64_t)fz_u32(r) | (uint64_t)fz_u32(r) << 32;
        memcpy(&d, &bits, sizeof d);
        return d;
    default:
        return lo + (hi - lo) * (double)fz_u32(r) / 4294967295.0;
    }
}

/* Fills n bytes from the input, repeating what is left (a ramp if
 * nothing is). */
static inline void fz_fill(fz_reader *r, uint8_t *dst, size_t n)
{
    size_t i;

    for (i = 0; i < n; i++)
        dst[i] = r->left ? r->p[i % r->left] : (uint8_t)(i * 7);
}

#define FZ_CHECK(cond, ...)                                               \
    do {                                                                  \
        if (!(cond)) {                                                    \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__,        \
                    __LINE__, #cond);                                     \
            fprintf(stderr, __VA_ARGS__);                                 \
            fputc('\n', stderr);                                          \
            abort();                                                      \
        }                                                                 \
    } while (0)

#endif /* LT_FUZZ_COMMON_H */
