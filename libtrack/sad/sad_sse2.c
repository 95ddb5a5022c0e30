/* libtrack: the SSE2 SAD map kernel.
 *
 * psadbw compares 16 bytes of one candidate's row with 16 template bytes and
 * leaves two partial sums; eight neighbouring candidates (along a row, or
 * down a column when the map is narrower than 8) share each template load.
 * A template row that is not a multiple of 16 ends in a chunk whose extra
 * bytes are masked to zero on both sides.
 *
 * Loads of 16 bytes may reach past a candidate's row into the bytes after
 * it, which the contract allows everywhere except past the very last patch
 * byte: the template rows whose loads could reach that far (in the last
 * few source rows only) take checked loads.  The template is read strictly
 * inside its tw x th bytes: the partial chunks are copied once per call.
 *
 * Besides being the SSE2 set, this kernel serves the AVX2 and AVX-512
 * kernels for the few columns at the right edge that their groups would
 * cover only at a loss.
 */
#include <emmintrin.h>
#include <string.h>

#include "sad-private.h"

/* 16 x 0xff then 16 x 0: loadu(ones_zeros + 16 - len) keeps len bytes. */
static const uint8_t ones_zeros[32] = {
    0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
    0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
};

static inline __m128i
loadu(const uint8_t *p)
{
    return _mm_loadu_si128((const __m128i *)(const void *)p);
}

/* 16 bytes from p, reading only the first avail of them (the rest are 0). */
static inline __m128i
load_checked(const uint8_t *p, ptrdiff_t avail)
{
    uint8_t buf[16] = { 0 };

    if (avail >= 16)
        return loadu(p);
    if (avail > 0)
        memcpy(buf, p, (size_t)avail);
    return loadu(buf);
}

static inline __m128i
load_src(const uint8_t *p, const uint8_t *end, bool checked)
{
    return checked ? load_checked(p, end - p) : loadu(p);
}

/* Four psadbw accumulators (two 32-bit partial sums each) to their four
 * totals, in order. */
static inline __m128i
hsum4(__m128i a, __m128i b, __m128i c, __m128i d)
{
    __m128i ab = _mm_add_epi32(a, _mm_slli_epi64(b, 32));
    __m128i cd = _mm_add_epi32(c, _mm_slli_epi64(d, 32));

    return _mm_add_epi32(_mm_unpacklo_epi64(ab, cd),
                         _mm_unpackhi_epi64(ab, cd));
}

/* Accumulates one template row into acc[0..count-1] for the candidates at
 * s + i * step.  full chunks come straight from the template row t, the
 * partial last one (if any) from tail with its mask. */
static inline __attribute__((always_inline)) void
row_acc(__m128i *acc, int count, const uint8_t *s, ptrdiff_t step,
        const uint8_t *t, int full, const uint8_t *tail, __m128i mask,
        const uint8_t *end, bool checked)
{
    for (int k = 0; k < full; k++) {
        __m128i tv = loadu(t + 16 * k);

        LT_UNROLL
        for (int i = 0; i < count; i++)
            acc[i] = _mm_add_epi32(acc[i], _mm_sad_epu8(
                load_src(s + i * step + 16 * k, end, checked), tv));
    }
    if (tail) {
        __m128i tv = loadu(tail);

        LT_UNROLL
        for (int i = 0; i < count; i++)
            acc[i] = _mm_add_epi32(acc[i], _mm_sad_epu8(_mm_and_si128(
                load_src(s + i * step + 16 * full, end, checked), mask), tv));
    }
}

/* count (1..8) candidates, the patches at src + i * step (step 1: along a
 * row, step ss: down a column), into out[i * ostep]. */
static inline __attribute__((always_inline)) void
block(const uint8_t *src, ptrdiff_t step, ptrdiff_t ss, const uint8_t *tmpl,
      ptrdiff_t ts, const uint8_t *tails, int tw, int th, int count,
      uint32_t *out, ptrdiff_t ostep, const uint8_t *end)
{
    int full = tw / 16;
    bool partial = tw % 16 != 0;
    /* How far past a source row's start this block's loads reach. */
    ptrdiff_t reach = 16 * (full + partial) + (count - 1) * step;
    __m128i mask = loadu(ones_zeros + 16 - tw % 16);
    __m128i acc[8];
    /* The template rows before the first whose loads could pass end (the
     * last few source rows only) take plain loads. */
    ptrdiff_t room = end - src - reach;
    int plain = room < 0 ? 0
                : ss <= 0 || room / ss >= th ? th : (int)(room / ss) + 1;
    int y = 0;

    LT_UNROLL
    for (int i = 0; i < count; i++)
        acc[i] = _mm_setzero_si128();
    for (; y < plain; y++)
        row_acc(acc, count, src + y * ss, step, tmpl + y * ts, full,
                partial ? tails + 16 * y : NULL, mask, end, false);
    for (; y < th; y++)
        row_acc(acc, count, src + y * ss, step, tmpl + y * ts, full,
                partial ? tails + 16 * y : NULL, mask, end, true);
    if (count == 8 && ostep == 1) {
        _mm_storeu_si128((__m128i *)(void *)out,
                         hsum4(acc[0], acc[1], acc[2], acc[3]));
        _mm_storeu_si128((__m128i *)(void *)(out + 4),
                         hsum4(acc[4], acc[5], acc[6], acc[7]));
    } else {
        LT_UNROLL
        for (int i = 0; i < count; i++)
            out[i * ostep] = (uint32_t)_mm_cvtsi128_si32(
                _mm_add_epi32(acc[i], _mm_srli_si128(acc[i], 8)));
    }
}

/* Eight candidates along a row. */
static void
block_row(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,
          ptrdiff_t ts, const uint8_t *tails, int tw, int th, uint32_t *out,
          const uint8_t *end)
{
    block(src, 1, ss, tmpl, ts, tails, tw, th, 8, out, 1, end);
}

/* Eight candidates down a column. */
static void
block_column(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,
             ptrdiff_t ts, const uint8_t *tails, int tw, int th,
             uint32_t *out, ptrdiff_t ms, const uint8_t *end)
{
    block(src, ss, ss, tmpl, ts, tails, tw, th, 8, out, ms, end);
}

/* A single candidate. */
static void
block_one(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,
          ptrdiff_t ts, const uint8_t *tails, int tw, int th, uint32_t *out,
          const uint8_t *end)
{
    block(src, 1, ss, tmpl, ts, tails, tw, th, 1, out, 1, end);
}

void
lt_sad_map_sse2(const uint8_t *src, ptrdiff_t src_stride,
                const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw, int th,
                int cols, int rows, uint32_t *map, ptrdiff_t map_stride)
{
    /* One past the last byte the contract lets us read. */
    const uint8_t *end = src + (ptrdiff_t)(rows - 1 + th - 1) * src_stride +
                         cols - 1 + tw;
    /* The partial last 16-byte chunk of each template row, zero-padded. */
    uint8_t tails[255 * 16];

    if (tw % 16) {
        memset(tails, 0, (size_t)th * 16);
        for (int y = 0; y < th; y++)
            memcpy(tails + 16 * y, tmpl + y * tmpl_stride + tw / 16 * 16,
                   (size_t)(tw % 16));
    }
    if (cols < 8) {
        /* Too narrow for blocks along a row: blocks down each column. */
        for (int i = 0; i < cols; i++) {
            int j = 0;

            for (; j + 8 <= rows; j += 8)
                block_column(src + j * src_stride + i, src_stride, tmpl,
                             tmpl_stride, tails, tw, th,
                             map + j * map_stride + i, map_stride, end);
            for (; j < rows; j++)
                block_one(src + j * src_stride + i, src_stride, tmpl,
                          tmpl_stride, tails, tw, th,
                          map + j * map_stride + i, end);
        }
        return;
    }
    for (int j = 0; j < rows; j++) {
        const uint8_t *s = src + j * src_stride;
        uint32_t *m = map + j * map_stride;
        int c = 0;

        for (; c + 8 <= cols; c += 8)
            block_row(s + c, src_stride, tmpl, tmpl_stride, tails, tw, th,
                      m + c, end);
        /* The last block overlaps the one before it. */
        if (c < cols)
            block_row(s + cols - 8, src_stride, tmpl, tmpl_stride, tails, tw,
                      th, m + cols - 8, end);
    }
}
