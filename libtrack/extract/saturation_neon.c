/* libtrack: the NEON saturation-mask kernel: vld3 / vld4 split sixteen
 * pixels into channel vectors; the test is done in 16 bits as
 * sum - 3 min > (q sum) >> 8, which for integers is the reference's
 * (sum - 3 min) 256 > q sum. */
#include <arm_neon.h>
#include <string.h>

#include "extract-private.h"

static inline unsigned
test16(uint8x16_t a, uint8x16_t b, uint8x16_t c, uint16_t q)
{
    static const uint8_t w[16] = { 1, 2, 4, 8, 16, 32, 64, 128,
                                   1, 2, 4, 8, 16, 32, 64, 128 };
    uint8x16_t mn = vminq_u8(vminq_u8(a, b), c);
    uint16x8_t slo = vaddw_u8(vaddl_u8(vget_low_u8(a), vget_low_u8(b)),
                              vget_low_u8(c));
    uint16x8_t shi = vaddw_u8(vaddl_u8(vget_high_u8(a), vget_high_u8(b)),
                              vget_high_u8(c));
    uint16x8_t dlo = vmlsq_n_u16(slo, vmovl_u8(vget_low_u8(mn)), 3);
    uint16x8_t dhi = vmlsq_n_u16(shi, vmovl_u8(vget_high_u8(mn)), 3);
    uint16x8_t tlo = vcombine_u16(vshrn_n_u32(vmull_n_u16(vget_low_u16(slo), q), 8),
                                  vshrn_n_u32(vmull_n_u16(vget_high_u16(slo), q), 8));
    uint16x8_t thi = vcombine_u16(vshrn_n_u32(vmull_n_u16(vget_low_u16(shi), q), 8),
                                  vshrn_n_u32(vmull_n_u16(vget_high_u16(shi), q), 8));
    uint8x16_t m = vcombine_u8(vmovn_u16(vcgtq_u16(dlo, tlo)),
                               vmovn_u16(vcgtq_u16(dhi, thi)));

    m = vandq_u8(m, vld1q_u8(w));
    return (unsigned)vaddv_u8(vget_low_u8(m)) |
           ((unsigned)vaddv_u8(vget_high_u8(m)) << 8);
}

void
lt_satmask_row_neon(const uint8_t *src, int width, lt_format fmt, int q,
                    uint64_t *bits)
{
    int bpp = lt_format_bpp(fmt), ro, go, bo, x = 0;

    memset(bits, 0, (size_t)lt_bits_words(width) * sizeof bits[0]);
    lt_format_rgb_offsets(fmt, &ro, &go, &bo);
    if (bpp == 4) {
        /* Channels 0-2 if the ignored byte is byte 3, else 1-3. */
        int c0 = ro + go + bo == 3 ? 0 : 1;

        for (; x + 16 <= width; x += 16) {
            uint8x16x4_t v = vld4q_u8(src + 4 * x);
            unsigned m = c0 ? test16(v.val[1], v.val[2], v.val[3], (uint16_t)q)
                            : test16(v.val[0], v.val[1], v.val[2], (uint16_t)q);

            bits[x >> 6] |= (uint64_t)m << (x & 63);
        }
    } else {
        for (; x + 16 <= width; x += 16) {
            uint8x16x3_t v = vld3q_u8(src + 3 * x);

            bits[x >> 6] |= (uint64_t)test16(v.val[0], v.val[1], v.val[2],
                                             (uint16_t)q) << (x & 63);
        }
    }
    lt_satmask_tail(src, x, width, fmt, q, bits);
}
