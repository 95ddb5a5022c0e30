/* Deterministic textured test frames (see synth.h). */
#include <stdlib.h>

#include "synth.h"

static uint64_t
mix(uint64_t x)
{
    /* splitmix64 finaliser: a good hash of a counter. */
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static int
lattice(uint64_t seed, int gx, int gy, int lo, int hi)
{
    uint64_t h = mix(seed ^ mix(((uint64_t)(uint32_t)gx << 32) |
                                (uint32_t)gy));

    return lo + (int)(h % (uint64_t)(hi - lo + 1));
}

void
synth_texture(uint8_t *dst, int stride, int w, int h, int cell, int lo, int hi,
              int grain, uint64_t seed)
{
    if (cell < 1)
        cell = 1;
    for (int y = 0; y < h; y++) {
        int gy = y / cell, fy = y % cell;

        for (int x = 0; x < w; x++) {
            int gx = x / cell, fx = x % cell;
            int a = lattice(seed, gx, gy, lo, hi);
            int b = lattice(seed, gx + 1, gy, lo, hi);
            int c = lattice(seed, gx, gy + 1, lo, hi);
            int d = lattice(seed, gx + 1, gy + 1, lo, hi);
            int top = a * (cell - fx) + b * fx;
            int bot = c * (cell - fx) + d * fx;
            int v = (top * (cell - fy) + bot * fy + cell * cell / 2) /
                    (cell * cell);

            if (grain > 0) {
                uint64_t r = mix(seed ^ 0x5bd1e995u ^
                                 mix(((uint64_t)(uint32_t)x << 32) |
                                     (uint32_t)y));
                v += (int)(r % (uint64_t)(2 * grain + 1)) - grain;
            }
            dst[(size_t)y * stride + x] =
                (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    }
}

void
synth_paste(uint8_t *dst, int stride, int w, int h, const uint8_t *patch,
            int pstride, int pw, int ph, int x, int y)
{
    for (int j = 0; j < ph; j++) {
        int yy = y + j;

        if (yy < 0 || yy >= h)
            continue;
        for (int i = 0; i < pw; i++) {
            int xx = x + i;

            if (xx >= 0 && xx < w)
                dst[(size_t)yy * stride + xx] = patch[(size_t)j * pstride + i];
        }
    }
}

void
synth_noise(uint8_t *dst, int stride, int w, int h, int amp, uint64_t seed)
{
    uint64_t s = mix(seed);

    if (amp <= 0)
        return;
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            int v;

            s = mix(s);
            v = dst[(size_t)y * stride + x] +
                (int)(s % (uint64_t)(2 * amp + 1)) - amp;
            dst[(size_t)y * stride + x] =
                (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    }
}
