/* libtrack: the AVX-512BW SAD map kernel.
 *
 * vdbpsadbw compares a 4-byte quad of its first operand with the source
 * quads that start at 4 consecutive bytes, in each 64-bit lane: 32
 * candidates x 4 bytes per instruction, twice what vpsadbw does with a zmm.
 * With a template quad broadcast to every dword and the dword selections
 * 0x94 (dwords 0,1,1,2) or 0xe9 (1,2,2,3), each 128-bit lane k of a 64-byte
 * load at column f + x gives 8 consecutive candidates, f + 16k .. +7, for
 * the quad at template column x (0x94) and for the quad at x + 4 (0xe9).
 * The load at f + x + 8 does the same for the candidates f + 16k + 8 ..
 * 15.  So a group of 64 candidate columns takes, per template row and pair
 * of quads, two loads and four vdbpsadbw, and each pair of broadcast quads
 * serves ROWS candidate rows.  The 16-bit sums are widened to 32 bits
 * before they can overflow (64 quads of at most 1020 each).
 *
 * One vpaddw per vdbpsadbw remains, and with 512-bit operations in flight
 * both compete for the same two vector ports: the kernel runs at about two
 * thirds of one vdbpsadbw per cycle, still above vpsadbw's peak.
 *
 * A template whose width is not a multiple of 4 leaves 1 to 3 columns,
 * added per candidate with byte absolute differences (lanes = candidates).
 *
 * Loads that could pass the last byte the contract allows, at the right
 * edge, are masked (masked-off bytes are not read and cannot fault); a map
 * narrower than a group is one group stored in part, and a few columns
 * left over past the last whole group go to the SSE2 kernel.
 */
#include <immintrin.h>
#include <string.h>

#include "sad-private.h"

#define GROUP 64 /* candidate columns of a group */
#define ROWS 4   /* candidate rows sharing each template quad load */
/* Columns left over past the last whole group that SSE2 does instead: a
 * group costs 2 * (tw / 4) * th vdbpsadbw per row whatever its width, one
 * candidate about tw * th / 16 psadbw, so up to 8 columns SSE2 costs
 * less. */
#define SSE2_COLS 8
/* Loads of a group per source row, at most: 8-byte steps over the quads,
 * plus one. */
#define LOADS (255 / 4 / 2 + 2)

static inline __m512i
quad(const uint8_t *p)
{
    int32_t v;

    memcpy(&v, p, 4);
    return _mm512_set1_epi32(v);
}

/* The bytes of a 64-byte load that lie within the first lim bytes. */
static inline __mmask64
mask_upto(int lim)
{
    if (lim >= 64)
        return ~(__mmask64)0;
    if (lim <= 0)
        return 0;
    return ((__mmask64)1 << lim) - 1;
}

/* A masked load where the group reaches the right edge, a plain one (a
 * little faster) elsewhere. */
static inline __m512i
load(bool masked, __mmask64 k, const uint8_t *p)
{
    return masked ? _mm512_maskz_loadu_epi8(k, p) : _mm512_loadu_si512(p);
}

/* The quads 2 * pi and 2 * pi + 1 of a template row (te, to; to is unused
 * if single) against one candidate row: a for the candidates f + 16k + 0..7,
 * b for f + 16k + 8..15 (k = 0..3).  p is the source row at column
 * f + 8 * pi, k0 and k1 the masks of the loads at p and p + 8.  The load at
 * p serves the pair for a, the one at p + 8 serves it for b. */
static inline __attribute__((always_inline)) void
pair(const uint8_t *p, bool masked, __mmask64 k0, __mmask64 k1, __m512i te,
     __m512i to, bool single, __m512i *a, __m512i *b)
{
    __m512i l0 = load(masked, k0, p), l1 = load(masked, k1, p + 8);

    if (single) {
        *a = _mm512_add_epi16(*a, _mm512_dbsad_epu8(te, l0, 0x94));
        *b = _mm512_add_epi16(*b, _mm512_dbsad_epu8(te, l1, 0x94));
    } else {
        *a = _mm512_add_epi16(*a, _mm512_add_epi16(
            _mm512_dbsad_epu8(te, l0, 0x94), _mm512_dbsad_epu8(to, l0, 0xe9)));
        *b = _mm512_add_epi16(*b, _mm512_add_epi16(
            _mm512_dbsad_epu8(te, l1, 0x94), _mm512_dbsad_epu8(to, l1, 0xe9)));
    }
}

/* The quad pair pi (a single quad if single) of template row t against NR
 * (1 or ROWS) candidate rows; s is the source row of the first candidate
 * row at column f. */
static inline __attribute__((always_inline)) void
pair_rows(const uint8_t *s, ptrdiff_t ss, const uint8_t *t, int pi,
          bool single, bool masked, const __mmask64 *mk, int nr,
          __m512i *a0, __m512i *b0, __m512i *a1, __m512i *b1, __m512i *a2,
          __m512i *b2, __m512i *a3, __m512i *b3)
{
    const uint8_t *p = s + 8 * pi;
    __m512i te = quad(t + 8 * pi);
    __m512i to = single ? te : quad(t + 8 * pi + 4);

    pair(p, masked, mk[pi], mk[pi + 1], te, to, single, a0, b0);
    if (nr > 1) {
        pair(p + ss, masked, mk[pi], mk[pi + 1], te, to, single, a1, b1);
        pair(p + 2 * ss, masked, mk[pi], mk[pi + 1], te, to, single, a2, b2);
        pair(p + 3 * ss, masked, mk[pi], mk[pi + 1], te, to, single, a3, b3);
    }
}

/* Template row t (nq >= 1 quads) against NR candidate rows.  masked: 0, no
 * load needs a mask; 1, those of the last pair do; 2, all do. */
static inline __attribute__((always_inline)) void
template_row(const uint8_t *s, ptrdiff_t ss, const uint8_t *t, int nq,
             int masked, const __mmask64 *mk, int nr, __m512i *a0,
             __m512i *b0, __m512i *a1, __m512i *b1, __m512i *a2, __m512i *b2,
             __m512i *a3, __m512i *b3)
{
    int last = (nq - 1) / 2;

    for (int pi = 0; pi < last; pi++)
        pair_rows(s, ss, t, pi, false, masked == 2, mk, nr, a0, b0, a1, b1,
                  a2, b2, a3, b3);
    if (nq % 2)
        pair_rows(s, ss, t, last, true, masked != 0, mk, nr, a0, b0, a1, b1,
                  a2, b2, a3, b3);
    else
        pair_rows(s, ss, t, last, false, masked != 0, mk, nr, a0, b0, a1,
                  b1, a2, b2, a3, b3);
}

/* Four vectors whose 128-bit lane k holds 4 consecutive candidates at
 * 16k + 0, 4, 8, 12 (one vector each) to four vectors of 16 consecutive
 * candidates: a 4 x 4 transpose of 128-bit blocks. */
static inline void
transpose(__m512i l0, __m512i l1, __m512i l2, __m512i l3, __m512i *w)
{
    __m512i t0 = _mm512_shuffle_i64x2(l0, l1, 0x44);
    __m512i t1 = _mm512_shuffle_i64x2(l2, l3, 0x44);
    __m512i t2 = _mm512_shuffle_i64x2(l0, l1, 0xee);
    __m512i t3 = _mm512_shuffle_i64x2(l2, l3, 0xee);

    w[0] = _mm512_shuffle_i64x2(t0, t1, 0x88);
    w[1] = _mm512_shuffle_i64x2(t0, t1, 0xdd);
    w[2] = _mm512_shuffle_i64x2(t2, t3, 0x88);
    w[3] = _mm512_shuffle_i64x2(t2, t3, 0xdd);
}

/* Adds the SAD over template columns x0 .. tw - 1 (fewer than 4) of the
 * candidates at s + 0 .. 63 to w[0..3] (map order); lim bytes of each
 * source row past s may be read. */
static inline void
columns(const uint8_t *s, ptrdiff_t ss, const uint8_t *tmpl, ptrdiff_t ts,
        int tw, int th, int x0, int lim, __m512i *w)
{
    const __m512i low = _mm512_set1_epi16(0xff);

    for (int x = x0; x < tw; x++) {
        __mmask64 k = mask_upto(lim - x);
        __m512i e = _mm512_setzero_si512(), o = _mm512_setzero_si512();
        __m512i lo, hi, u;

        /* At most 255 rows of 255: the 16-bit sums cannot overflow. */
        for (int y = 0; y < th; y++) {
            __m512i v = load(true, k, s + y * ss + x);
            __m512i tv = _mm512_set1_epi8((char)tmpl[y * ts + x]);
            __m512i d = _mm512_sub_epi8(_mm512_max_epu8(v, tv),
                                        _mm512_min_epu8(v, tv));

            e = _mm512_add_epi16(e, _mm512_and_si512(d, low));
            o = _mm512_add_epi16(o, _mm512_srli_epi16(d, 8));
        }
        /* e holds the even candidates of each lane, o the odd ones: lane k
         * of lo is candidates 16k + 0..7, of hi 16k + 8..15. */
        lo = _mm512_unpacklo_epi16(e, o);
        hi = _mm512_unpackhi_epi16(e, o);
        u = _mm512_shuffle_i64x2(lo, hi, 0x44);
        u = _mm512_shuffle_i64x2(u, u, 0xd8);
        w[0] = _mm512_add_epi32(w[0], _mm512_cvtepu16_epi32(
            _mm512_castsi512_si256(u)));
        w[1] = _mm512_add_epi32(w[1], _mm512_cvtepu16_epi32(
            _mm512_extracti64x4_epi64(u, 1)));
        u = _mm512_shuffle_i64x2(lo, hi, 0xee);
        u = _mm512_shuffle_i64x2(u, u, 0xd8);
        w[2] = _mm512_add_epi32(w[2], _mm512_cvtepu16_epi32(
            _mm512_castsi512_si256(u)));
        w[3] = _mm512_add_epi32(w[3], _mm512_cvtepu16_epi32(
            _mm512_extracti64x4_epi64(u, 1)));
    }
}

/* The SADs of the candidates of NR rows whose first patch is at src (a
 * group at column f), into out[r * ms + 0 .. width - 1].  lim bytes of
 * each source row past src may be read; mk holds the masks of the loads
 * at src + 8 * i. */
static inline __attribute__((always_inline)) void
group(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl, ptrdiff_t ts,
      int tw, int th, int nr, int masked, const __mmask64 *mk, int lim,
      int width, uint32_t *out, ptrdiff_t ms)
{
    const __m512i low = _mm512_set1_epi32(0xffff);
    int nq = tw / 4;
    int phase = nq ? 64 / nq : th;
    /* 32-bit sums of the even and odd words of a[] and b[]. */
    __m512i ea[ROWS], oa[ROWS], eb[ROWS], ob[ROWS];

    LT_UNROLL
    for (int r = 0; r < nr; r++)
        ea[r] = oa[r] = eb[r] = ob[r] = _mm512_setzero_si512();
    for (int y0 = 0; nq && y0 < th; y0 += phase) {
        int y1 = y0 + phase < th ? y0 + phase : th;
        __m512i a[ROWS], b[ROWS];
        __m512i a0 = _mm512_setzero_si512(), b0 = a0, a1 = a0, b1 = a0;
        __m512i a2 = a0, b2 = a0, a3 = a0, b3 = a0;

        for (int y = y0; y < y1; y++)
            template_row(src + y * ss, ss, tmpl + y * ts, nq, masked, mk, nr,
                         &a0, &b0, &a1, &b1, &a2, &b2, &a3, &b3);
        a[0] = a0, b[0] = b0, a[1] = a1, b[1] = b1;
        a[2] = a2, b[2] = b2, a[3] = a3, b[3] = b3;
        LT_UNROLL
        for (int r = 0; r < nr; r++) {
            ea[r] = _mm512_add_epi32(ea[r], _mm512_and_si512(a[r], low));
            oa[r] = _mm512_add_epi32(oa[r], _mm512_srli_epi32(a[r], 16));
            eb[r] = _mm512_add_epi32(eb[r], _mm512_and_si512(b[r], low));
            ob[r] = _mm512_add_epi32(ob[r], _mm512_srli_epi32(b[r], 16));
        }
    }
    for (int r = 0; r < nr; r++) {
        __m512i w[4];
        uint32_t *o = out + r * ms;

        /* Lane k of ea/oa: the even/odd candidates of f + 16k + 0..7, of
         * eb/ob those of f + 16k + 8..15. */
        transpose(_mm512_unpacklo_epi32(ea[r], oa[r]),
                  _mm512_unpackhi_epi32(ea[r], oa[r]),
                  _mm512_unpacklo_epi32(eb[r], ob[r]),
                  _mm512_unpackhi_epi32(eb[r], ob[r]), w);
        if (tw % 4)
            columns(src + r * ss, ss, tmpl, ts, tw, th, 4 * nq, lim, w);
        if (width == GROUP) {
            for (int k = 0; k < 4; k++)
                _mm512_storeu_si512(o + 16 * k, w[k]);
        } else {
            for (int k = 0; k < 4; k++) {
                int left = width - 16 * k;
                __mmask16 m = left >= 16 ? (__mmask16)0xffff :
                              left <= 0 ? (__mmask16)0 :
                              (__mmask16)((1u << left) - 1);

                _mm512_mask_storeu_epi32(o + 16 * k, m, w[k]);
            }
        }
    }
}

/* The instances of group(): ROWS or 1 rows, by how many loads need masks. */
typedef void group_fn(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,
                      ptrdiff_t ts, int tw, int th, const __mmask64 *mk,
                      int lim, int width, uint32_t *out, ptrdiff_t ms);

#define GROUP_FN(name, nr, masked)                                            \
    static void                                                               \
    name(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,               \
         ptrdiff_t ts, int tw, int th, const __mmask64 *mk, int lim,         \
         int width, uint32_t *out, ptrdiff_t ms)                              \
    {                                                                         \
        group(src, ss, tmpl, ts, tw, th, nr, masked, mk, lim, width, out,     \
              ms);                                                            \
    }
GROUP_FN(group4, ROWS, 0)
GROUP_FN(group4_edge, ROWS, 1)
GROUP_FN(group4_masked, ROWS, 2)
GROUP_FN(group1, 1, 0)
GROUP_FN(group1_edge, 1, 1)
GROUP_FN(group1_masked, 1, 2)

/* All candidate rows of the group at column f, width columns wide. */
static void
group_column(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl,
             ptrdiff_t ts, int tw, int th, int cols, int rows, int f,
             int width, uint32_t *map, ptrdiff_t ms)
{
    int nq = tw / 4;
    /* Bytes of each source row from column f that may be read, and how far
     * the quad loads reach: masks only where they would pass it. */
    int lim = cols + tw - 1 - f;
    int reach = nq ? 8 * ((nq - 1) / 2 + 1) + 64 : 0;
    /* In a whole group only the last quad pair's loads can pass lim. */
    int masked = width < GROUP ? 2 : reach > lim ? 1 : 0;
    group_fn *const fn4[3] = { group4, group4_edge, group4_masked };
    group_fn *const fn1[3] = { group1, group1_edge, group1_masked };
    __mmask64 mk[LOADS];

    for (int i = 0; i < LOADS; i++)
        mk[i] = mask_upto(lim - 8 * i);
    for (int j = 0; j < rows;) {
        const uint8_t *s = src + j * ss + f;
        uint32_t *o = map + j * ms + f;

        if (rows - j >= ROWS) {
            fn4[masked](s, ss, tmpl, ts, tw, th, mk, lim, width, o, ms);
            j += ROWS;
        } else {
            fn1[masked](s, ss, tmpl, ts, tw, th, mk, lim, width, o, ms);
            j++;
        }
    }
}

void
lt_sad_map_avx512(const uint8_t *src, ptrdiff_t src_stride,
                  const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw, int th,
                  int cols, int rows, uint32_t *map, ptrdiff_t map_stride)
{
    int full = cols / GROUP * GROUP, left = cols - full;

    for (int f = 0; f < full; f += GROUP)
        group_column(src, src_stride, tmpl, tmpl_stride, tw, th, cols, rows,
                     f, GROUP, map, map_stride);
    if (left == 0)
        return;
    /* A group costs the same whatever its width: a few columns left over
     * are cheaper per candidate in SSE2; more, in a group overlapping the
     * one before it, or stored in part if there is no group before. */
    if (left <= SSE2_COLS)
        lt_sad_map_sse2(src + full, src_stride, tmpl, tmpl_stride, tw, th,
                        left, rows, map + full, map_stride);
    else if (full)
        group_column(src, src_stride, tmpl, tmpl_stride, tw, th, cols, rows,
                     cols - GROUP, GROUP, map, map_stride);
    else
        group_column(src, src_stride, tmpl, tmpl_stride, tw, th, cols, rows,
                     0, cols, map, map_stride);
}
