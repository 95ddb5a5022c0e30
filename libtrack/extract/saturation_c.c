/* libtrack: the C reference saturation kernels (the definition of the right
 * answer for every SIMD twin) and the scalar pieces they share: the
 * threshold in 1/256 units, the tail, the reciprocals. */
#include <math.h>
#include <string.h>

#include "extract-private.h"

int
lt_saturation_q(double threshold)
{
    /* threshold is in [0, 1], so this is 0..256; q / 256 is exact in a
     * double, so a threshold of q / 256 gives q back. */
    return (int)floor(threshold * 256.0 + 0.5);
}

void
lt_satmask_tail(const uint8_t *src, int x0, int width, lt_format fmt, int q,
                uint64_t *bits)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    for (int x = x0; x < width; x++) {
        const uint8_t *p = src + (size_t)x * (size_t)bpp;

        if (lt_sat_pass(p[ro], p[go], p[bo], (unsigned)q))
            bits[x >> 6] |= 1ull << (x & 63);
    }
}

void
lt_satmask_row_c(const uint8_t *src, int width, lt_format fmt, int q,
                 uint64_t *bits)
{
    memset(bits, 0, (size_t)lt_bits_words(width) * sizeof bits[0]);
    lt_satmask_tail(src, 0, width, fmt, q, bits);
}

void
lt_saturation_recip(uint32_t recip[LT_SAT_RECIP_SIZE])
{
    /* ceil(2^32 / (2 sum)).  For n = 510 d + sum <= 260865 and a divisor
     * D = 2 sum <= 1530, (n * recip) >> 32 is floor(n / D) exactly: the
     * excess recip * D - 2^32 is below D, so the error n * excess / 2^32
     * stays below 1 / D.  recip[0] = 0 makes black 0. */
    recip[0] = 0;
    for (uint32_t sum = 1; sum < LT_SAT_RECIP_SIZE; sum++)
        recip[sum] = (uint32_t)(((1ull << 32) + 2 * sum - 1) / (2 * sum));
}

void
lt_saturation_row_c(const uint8_t *src, int width, lt_format fmt,
                    const uint32_t *recip, uint8_t *dst)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo;

    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    for (int x = 0; x < width; x++, src += bpp) {
        unsigned a = src[ro], b = src[go], c = src[bo];
        unsigned mn = a < b ? a : b, sum = a + b + c;

        mn = mn < c ? mn : c;
        /* round(255 (sum - 3 min) / sum), halves up, in integers:
         * (510 (sum - 3 min) + sum) / (2 sum). */
        dst[x] = (uint8_t)(((uint64_t)(510 * (sum - 3 * mn) + sum) *
                            recip[sum]) >> 32);
    }
}
