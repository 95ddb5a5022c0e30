/* A small deterministic generator of textured test frames: a smooth random
 * background with moving textured patches, for the tracker's tests and the
 * example.  (The full aerial traffic scene generator builds on it.) */
#ifndef LT_SYNTH_H
#define LT_SYNTH_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fills w x h bytes (rows stride apart) with value noise: random levels on a
 * grid of cell pixels, bilinearly interpolated, plus fine grain of the given
 * amplitude.  Levels lie in [lo, hi].  The same seed gives the same texture
 * everywhere. */
void synth_texture(uint8_t *dst, int stride, int w, int h, int cell, int lo,
                   int hi, int grain, uint64_t seed);

/* Copies a pw x ph patch onto dst at (x, y), clipped to the w x h frame. */
void synth_paste(uint8_t *dst, int stride, int w, int h, const uint8_t *patch,
                 int pstride, int pw, int ph, int x, int y);

/* Adds uniform noise in [-amp, amp] to every pixel, saturating, from the
 * given seed. */
void synth_noise(uint8_t *dst, int stride, int w, int h, int amp,
                 uint64_t seed);

#ifdef __cplusplus
}
#endif

#endif
