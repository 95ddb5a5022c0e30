/* libtrack: the template update without argument checks, for the tracker. */
#ifndef LIBTRACK_TEMPLATE_PRIVATE_H
#define LIBTRACK_TEMPLATE_PRIVATE_H

#include <stddef.h>
#include <stdint.h>

#include "libtrack/lt-tracker.h"

/* a in [0, 1] as round(a * 65536). */
int32_t lt_alpha_q16(double a);

/* The patch at src (t->size rows of stride bytes) becomes the template. */
void lt_template_set_patch(lt_template *t, const uint8_t *src,
                           ptrdiff_t stride);

/* The same for a tw x th template (rows tw apart) at acc and pixels. */
void lt_template_set_rect(uint16_t *acc, uint8_t *pixels, int tw, int th,
                          const uint8_t *src, ptrdiff_t stride);
/* a_q16 is 0..65536 (lt_alpha_q16() of a in [0, 1]), acc's values
 * 0..65280 (256 times a pixel, and blends of them). */
void lt_template_blend_rect(uint16_t *acc, uint8_t *pixels, int tw, int th,
                            const uint8_t *src, ptrdiff_t stride,
                            int32_t a_q16);

/* T += round(a * (patch - T)) in 8.8 fixed point, halves away from zero. */
void lt_template_blend_patch(lt_template *t, const uint8_t *src,
                             ptrdiff_t stride, int32_t a_q16);

#endif
