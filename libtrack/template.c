/* libtrack: templates in 8.8 fixed point and their update,
 * T(k+1) = a * Match(k) + (1 - a) * T(k). */
#include <math.h>
#include <stdlib.h>

#include "lt-private.h"
#include "template-private.h"

int
lt_template_new(int n, lt_template **out)
{
    lt_template *t;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_template_new: out is NULL");
    *out = NULL;
    if (n < 1 || n > 255)
        return lt_fail(LT_ERROR_SIZE, "lt_template_new: size %d is outside "
                       "1..255", n);
    t = calloc(1, sizeof *t);
    if (!t)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_template_new: out of memory");
    t->size = n;
    t->acc = calloc((size_t)n * n, sizeof *t->acc);
    t->pixels = calloc((size_t)n * n, 1);
    if (!t->acc || !t->pixels) {
        lt_template_free(t);
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_template_new: out of memory");
    }
    *out = t;
    return LT_OK;
}

void
lt_template_free(lt_template *t)
{
    if (!t)
        return;
    free(t->acc);
    free(t->pixels);
    free(t);
}

static int
check_patch(const char *fn, const lt_template *t, const lt_image *frame, int x,
            int y)
{
    int ret;

    if (!t)
        return lt_fail(LT_ERROR_NULL, "%s: template is NULL", fn);
    if (!t->acc || !t->pixels || t->size < 1 || t->size > 255)
        return lt_fail(LT_ERROR_RANGE, "%s: template is not one made by "
                       "lt_template_new()", fn);
    ret = lt_check_image(fn, "frame", frame, LT_FORMAT_GRAY8);
    if (ret < 0)
        return ret;
    if (x < 0 || y < 0 || x > frame->width - t->size ||
        y > frame->height - t->size)
        return lt_fail(LT_ERROR_RANGE, "%s: %dx%d patch at (%d,%d) leaves the "
                       "%dx%d frame", fn, t->size, t->size, x, y,
                       frame->width, frame->height);
    return LT_OK;
}

void
lt_template_set_rect(uint16_t *acc, uint8_t *pixels, int tw, int th,
                     const uint8_t *src, ptrdiff_t stride)
{
    for (int y = 0; y < th; y++) {
        const uint8_t *s = src + y * stride;

        for (int x = 0; x < tw; x++) {
            pixels[y * tw + x] = s[x];
            acc[y * tw + x] = (uint16_t)(s[x] << 8);
        }
    }
}

void
lt_template_blend_rect(uint16_t *acc0, uint8_t *pixels, int tw, int th,
                       const uint8_t *src, ptrdiff_t stride, int32_t a_q16)
{
    for (int y = 0; y < th; y++) {
        const uint8_t *s = src + y * stride;
        uint16_t *acc = acc0 + y * tw;
        uint8_t *pix = pixels + y * tw;

        for (int x = 0; x < tw; x++) {
            /* round(a * diff), halves away from zero, as the sign of diff
             * times round(a * |diff|): a_q16 <= 65536 and |diff| <= 65280,
             * so a * |diff| + 32768 < 2^32 is exact in 32 bits unsigned
             * (and the loop vectorises). */
            int32_t diff = (int32_t)(s[x] << 8) - acc[x];
            int32_t neg = -(int32_t)(diff < 0);
            uint32_t mag = (uint32_t)((diff ^ neg) - neg);
            uint32_t q = ((uint32_t)a_q16 * mag + 32768u) >> 16;
            int32_t v = acc[x] + (((int32_t)q ^ neg) - neg);

            /* Between acc and 256 * p: always within 0..65280. */
            acc[x] = (uint16_t)v;
            pix[x] = (uint8_t)((v + 128) >> 8);
        }
    }
}

void
lt_template_set_patch(lt_template *t, const uint8_t *src, ptrdiff_t stride)
{
    lt_template_set_rect(t->acc, t->pixels, t->size, t->size, src, stride);
}

void
lt_template_blend_patch(lt_template *t, const uint8_t *src, ptrdiff_t stride,
                        int32_t a_q16)
{
    lt_template_blend_rect(t->acc, t->pixels, t->size, t->size, src, stride,
                           a_q16);
}

int32_t
lt_alpha_q16(double a)
{
    return (int32_t)lrint(a * 65536.0);
}

int
lt_template_set(lt_template *t, const lt_image *frame, int x, int y)
{
    int ret = check_patch(__func__, t, frame, x, y);

    if (ret < 0)
        return ret;
    lt_template_set_patch(t, frame->data + (ptrdiff_t)y * frame->stride + x,
                          frame->stride);
    return LT_OK;
}

int
lt_template_update(lt_template *t, const lt_image *frame, int x, int y,
                   double a)
{
    int ret = check_patch(__func__, t, frame, x, y);

    if (ret < 0)
        return ret;
    if (!(a >= 0.0 && a <= 1.0))
        return lt_fail(LT_ERROR_RANGE, "lt_template_update: a = %g is "
                       "outside [0, 1]", a);
    lt_template_blend_patch(t, frame->data + (ptrdiff_t)y * frame->stride + x,
                            frame->stride, lt_alpha_q16(a));
    return LT_OK;
}
