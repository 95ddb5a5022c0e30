/* libtrack: the AVX2 SAD map kernel.
 *
 * vmpsadbw compares one 4-byte template quad with the 8 source quads that
 * start at 8 consecutive bytes, in each 128-bit lane: 16 candidates x 4
 * bytes per instruction, twice what vpsadbw does with a ymm.  With the quad
 * broadcast to every dword, a 32-byte load at column f + x serves the
 * candidates f .. f + 7 (low lane) and f + 16 .. f + 23 (high lane) for the
 * quad at template column x, and, with the source offset of 4 the
 * instruction can apply, for the quad at x + 4 too.  The load at f + x + 8
 * does the same for the candidates f + 8 .. 15 and f + 24 .. 31.  So a
 * group of 32 candidate columns takes, per template row and pair of quads,
 * two loads and four vmpsadbw, and each pair of broadcast quads serves
 * ROWS candidate rows.  The 16-bit sums are widened to 32 bits before they
 * can overflow (64 quads of at most 1020 each).
 *
 * A template whose width is not a multiple of 4 leaves 1 to 3 columns,
 * added per candidate with byte absolute differences (lanes = candidates).
 *
 * A map 16 to 31 columns wide (the predictive search's small window: 17
 * for the default 64-pixel search) would leave most of a group's columns
 * unused, and SSE2 would do it at a quarter of the rate: there, a group is
 * 16 candidate columns of two candidate rows, the low lane row j and the
 * high lane row j + 1, each lane loaded from its own row (a "paired"
 * group; templates whose width is a multiple of 4, which the tracker's
 * are, and two rows or more).  A map of odd height takes its last row
 * with the one before it again.
 *
 * The loads of a group reach at most one byte (five for an odd quad count)
 * past its last patch byte; the columns at the right edge where that would
 * leave what the contract allows are done by the SSE2 kernel, as is a map
 * narrower than a group.
 */
#include <immintrin.h>
#include <string.h>

#include "sad-private.h"

#define GROUP 32 /* candidate columns of a group */
#define ROWS 4   /* candidate rows sharing each template quad load */

static inline __m256i
loadu(const uint8_t *p)
{
    return _mm256_loadu_si256((const __m256i *)(const void *)p);
}

static inline void
storeu(uint32_t *p, __m256i v)
{
    _mm256_storeu_si256((__m256i *)(void *)p, v);
}

/* 32 bytes from p, or if paired 16 from p (low lane) and 16 from p + ss
 * (high lane). */
static inline __attribute__((always_inline)) __m256i
load(const uint8_t *p, ptrdiff_t ss, bool paired)
{
    if (!paired)
        return loadu(p);
    return _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)(const void *)p)),
        _mm_loadu_si128((const __m128i *)(const void *)(p + ss)), 1);
}

static inline __m256i
quad(const uint8_t *p)
{
    int32_t v;

    memcpy(&v, p, 4);
    return _mm256_set1_epi32(v);
}

/* The quads 2 * pi and 2 * pi + 1 of a template row (te, to; to is unused
 * if single) against one candidate row: a for the candidates f + 0..7 and
 * f + 16..23, b for f + 8..15 and f + 24..31 (paired: a for f + 0..7 and b
 * for f + 8..15 of the rows at p and p + ss, by lane).  p is the source
 * row at column f + 8 * pi: the load at p serves the pair for a, the one
 * at p + 8 serves it for b. */
static inline __attribute__((always_inline)) void
pair(const uint8_t *p, ptrdiff_t ss, bool paired, __m256i te, __m256i to,
     bool single, __m256i *a, __m256i *b)
{
    __m256i l0 = load(p, ss, paired), l1 = load(p + 8, ss, paired);

    if (single) {
        *a = _mm256_add_epi16(*a, _mm256_mpsadbw_epu8(l0, te, 0));
        *b = _mm256_add_epi16(*b, _mm256_mpsadbw_epu8(l1, te, 0));
    } else {
        *a = _mm256_add_epi16(*a, _mm256_add_epi16(
            _mm256_mpsadbw_epu8(l0, te, 0), _mm256_mpsadbw_epu8(l0, to, 0x24)));
        *b = _mm256_add_epi16(*b, _mm256_add_epi16(
            _mm256_mpsadbw_epu8(l1, te, 0), _mm256_mpsadbw_epu8(l1, to, 0x24)));
    }
}

/* The quad pair pi (a single quad if single) of template row t against NR
 * (1 or ROWS) candidate rows, or if paired NR pairs of rows; s is the
 * source row of the first candidate row at column f. */
static inline __attribute__((always_inline)) void
pair_rows(const uint8_t *s, ptrdiff_t ss, bool paired, const uint8_t *t,
          int pi, bool single, int nr, __m256i *a0, __m256i *b0, __m256i *a1,
          __m256i *b1, __m256i *a2, __m256i *b2, __m256i *a3, __m256i *b3)
{
    const uint8_t *p = s + 8 * pi;
    ptrdiff_t step = paired ? 2 * ss : ss;
    __m256i te = quad(t + 8 * pi);
    __m256i to = single ? te : quad(t + 8 * pi + 4);

    pair(p, ss, paired, te, to, single, a0, b0);
    if (nr > 1) {
        pair(p + step, ss, paired, te, to, single, a1, b1);
        pair(p + 2 * step, ss, paired, te, to, single, a2, b2);
        pair(p + 3 * step, ss, paired, te, to, single, a3, b3);
    }
}

/* Template row t (nq >= 1 quads) against NR candidate rows (pairs). */
static inline __attribute__((always_inline)) void
template_row(const uint8_t *s, ptrdiff_t ss, bool paired, const uint8_t *t,
             int nq, int nr, __m256i *a0, __m256i *b0, __m256i *a1,
             __m256i *b1, __m256i *a2, __m256i *b2, __m256i *a3, __m256i *b3)
{
    int pi = 0;

    for (; 2 * pi + 1 < nq; pi++)
        pair_rows(s, ss, paired, t, pi, false, nr, a0, b0, a1, b1, a2, b2,
                  a3, b3);
    if (nq % 2)
        pair_rows(s, ss, paired, t, pi, true, nr, a0, b0, a1, b1, a2, b2, a3,
                  b3);
}

/* The SAD over template columns x0 .. tw - 1 (fewer than 4) of the
 * candidates at s + 0 .. 31, in map order in w[0..3]. */
static inline void
columns(const uint8_t *s, ptrdiff_t ss, const uint8_t *tmpl, ptrdiff_t ts,
        int tw, int th, int x0, __m256i *w)
{
    const __m256i low = _mm256_set1_epi16(0xff);

    for (int x = x0; x < tw; x++) {
        __m256i e = _mm256_setzero_si256(), o = _mm256_setzero_si256();
        __m256i lo, hi;

        /* At most 255 rows of 255: the 16-bit sums cannot overflow. */
        for (int y = 0; y < th; y++) {
            __m256i v = loadu(s + y * ss + x);
            __m256i tv = _mm256_set1_epi8((char)tmpl[y * ts + x]);
            __m256i d = _mm256_sub_epi8(_mm256_max_epu8(v, tv),
                                        _mm256_min_epu8(v, tv));

            e = _mm256_add_epi16(e, _mm256_and_si256(d, low));
            o = _mm256_add_epi16(o, _mm256_srli_epi16(d, 8));
        }
        /* e holds the even candidates, o the odd ones, of each lane. */
        lo = _mm256_unpacklo_epi16(e, o);
        hi = _mm256_unpackhi_epi16(e, o);
        w[0] = _mm256_add_epi32(w[0], _mm256_cvtepu16_epi32(
            _mm256_castsi256_si128(lo)));
        w[1] = _mm256_add_epi32(w[1], _mm256_cvtepu16_epi32(
            _mm256_castsi256_si128(hi)));
        w[2] = _mm256_add_epi32(w[2], _mm256_cvtepu16_epi32(
            _mm256_extracti128_si256(lo, 1)));
        w[3] = _mm256_add_epi32(w[3], _mm256_cvtepu16_epi32(
            _mm256_extracti128_si256(hi, 1)));
    }
}

/* The SADs of GROUP x NR candidates whose first patch is at src, into
 * out[r * ms + 0 .. GROUP - 1]; if paired, of 16 x 2 NR candidates, into
 * out[r * ms + 0 .. 15] (then tw is a multiple of 4). */
static inline __attribute__((always_inline)) void
group(const uint8_t *src, ptrdiff_t ss, const uint8_t *tmpl, ptrdiff_t ts,
      int tw, int th, int nr, bool paired, uint32_t *out, ptrdiff_t ms)
{
    const __m256i low = _mm256_set1_epi32(0xffff);
    int nq = tw / 4;
    int phase = nq ? 64 / nq : th;
    /* 32-bit sums of the even and odd words of a[] and b[]. */
    __m256i ea[ROWS], oa[ROWS], eb[ROWS], ob[ROWS];

    LT_UNROLL
    for (int r = 0; r < nr; r++)
        ea[r] = oa[r] = eb[r] = ob[r] = _mm256_setzero_si256();
    for (int y0 = 0; nq && y0 < th; y0 += phase) {
        int y1 = y0 + phase < th ? y0 + phase : th;
        __m256i a[ROWS], b[ROWS];
        __m256i a0 = _mm256_setzero_si256(), b0 = a0, a1 = a0, b1 = a0;
        __m256i a2 = a0, b2 = a0, a3 = a0, b3 = a0;

        for (int y = y0; y < y1; y++)
            template_row(src + y * ss, ss, paired, tmpl + y * ts, nq, nr,
                         &a0, &b0, &a1, &b1, &a2, &b2, &a3, &b3);
        a[0] = a0, b[0] = b0, a[1] = a1, b[1] = b1;
        a[2] = a2, b[2] = b2, a[3] = a3, b[3] = b3;
        LT_UNROLL
        for (int r = 0; r < nr; r++) {
            ea[r] = _mm256_add_epi32(ea[r], _mm256_and_si256(a[r], low));
            oa[r] = _mm256_add_epi32(oa[r], _mm256_srli_epi32(a[r], 16));
            eb[r] = _mm256_add_epi32(eb[r], _mm256_and_si256(b[r], low));
            ob[r] = _mm256_add_epi32(ob[r], _mm256_srli_epi32(b[r], 16));
        }
    }
    for (int r = 0; r < nr; r++) {
        /* Lane k of ea/oa holds the even/odd candidates of f + 16k .. +7
         * (paired: of f .. f + 7 of the pair's row k). */
        __m256i la = _mm256_unpacklo_epi32(ea[r], oa[r]);
        __m256i ha = _mm256_unpackhi_epi32(ea[r], oa[r]);
        __m256i lb = _mm256_unpacklo_epi32(eb[r], ob[r]);
        __m256i hb = _mm256_unpackhi_epi32(eb[r], ob[r]);
        __m256i w[4];
        uint32_t *o = out + (paired ? 2 * r : r) * ms;
        /* Where w[2] and w[3] go: on along the row, or the next row. */
        ptrdiff_t hi = paired ? ms : 16;

        w[0] = _mm256_permute2x128_si256(la, ha, 0x20);
        w[1] = _mm256_permute2x128_si256(lb, hb, 0x20);
        w[2] = _mm256_permute2x128_si256(la, ha, 0x31);
        w[3] = _mm256_permute2x128_si256(lb, hb, 0x31);
        if (tw % 4 && !paired)
            columns(src + r * ss, ss, tmpl, ts, tw, th, 4 * nq, w);
        storeu(o, w[0]);
        storeu(o + 8, w[1]);
        storeu(o + hi, w[2]);
        storeu(o + hi + 8, w[3]);
    }
}

/* group() with its candidate rows (pairs) and layout fixed, one function
 * each. */
#define GROUP_FN(name, nr, paired)                                          \
    static void name(const uint8_t *src, ptrdiff_t ss,                      \
                     const uint8_t *tmpl, ptrdiff_t ts, int tw, int th,     \
                     uint32_t *out, ptrdiff_t ms)                           \
    {                                                                       \
        group(src, ss, tmpl, ts, tw, th, nr, paired, out, ms);              \
    }
GROUP_FN(group_rows, ROWS, false)
GROUP_FN(group_row, 1, false)
GROUP_FN(paired_rows, ROWS, true)
GROUP_FN(paired_row, 1, true)

/* How many of cols columns groups of width columns may do: those whose
 * loads (8-byte steps over the nq quads, then 8 more and a load of load
 * bytes) stay within the patches; the rest are left to SSE2. */
static int
fast_columns(int cols, int tw, int width, int load)
{
    int nq = tw / 4, reach = 0, over;

    if (nq)
        reach = 8 * ((nq - 1) / 2 + 1) + load;
    over = reach - (width + tw - 1);
    return cols - (over > 0 ? over : 0);
}

/* A map 16 to 31 columns wide, rows >= 2, tw a multiple of 4, in paired
 * groups of 16 columns; fast (>= 16) columns of it, SSE2 the rest. */
static void
map_paired(const uint8_t *src, ptrdiff_t src_stride, const uint8_t *tmpl,
           ptrdiff_t tmpl_stride, int tw, int th, int cols, int rows,
           int fast, uint32_t *map, ptrdiff_t map_stride)
{
    for (int j = 0; j < rows;) {
        int np = rows - j >= 2 * ROWS ? ROWS : 1;

        /* An odd last row goes with the one before it, again. */
        if (rows - j < 2)
            j = rows - 2;
        for (int f = 0;; f += 16) {
            if (f > fast - 16)
                f = fast - 16;
            if (np == ROWS)
                paired_rows(src + j * src_stride + f, src_stride, tmpl,
                            tmpl_stride, tw, th, map + j * map_stride + f,
                            map_stride);
            else
                paired_row(src + j * src_stride + f, src_stride, tmpl,
                           tmpl_stride, tw, th, map + j * map_stride + f,
                           map_stride);
            if (f == fast - 16)
                break;
        }
        j += 2 * np;
    }
    if (fast < cols)
        lt_sad_map_sse2(src + fast, src_stride, tmpl, tmpl_stride, tw, th,
                        cols - fast, rows, map + fast, map_stride);
}

void
lt_sad_map_avx2(const uint8_t *src, ptrdiff_t src_stride,
                const uint8_t *tmpl, ptrdiff_t tmpl_stride, int tw, int th,
                int cols, int rows, uint32_t *map, ptrdiff_t map_stride)
{
    /* How far past a group's first column its loads reach (exclusive), and
     * how far past that its patches go: the difference is the number of
     * columns at the right edge to leave to SSE2. */
    int fast = fast_columns(cols, tw, GROUP, 32);

    if (fast < GROUP) {
        int pf = fast_columns(cols, tw, 16, 16);

        if (tw % 4 == 0 && rows >= 2 && pf >= 16)
            map_paired(src, src_stride, tmpl, tmpl_stride, tw, th, cols,
                       rows, pf, map, map_stride);
        else
            lt_sad_map_sse2(src, src_stride, tmpl, tmpl_stride, tw, th, cols,
                            rows, map, map_stride);
        return;
    }
    for (int j = 0; j < rows;) {
        int nr = rows - j >= ROWS ? ROWS : 1;

        for (int f = 0;; f += GROUP) {
            /* The last group overlaps the one before it. */
            if (f > fast - GROUP)
                f = fast - GROUP;
            if (nr == ROWS)
                group_rows(src + j * src_stride + f, src_stride, tmpl,
                           tmpl_stride, tw, th, map + j * map_stride + f,
                           map_stride);
            else
                group_row(src + j * src_stride + f, src_stride, tmpl,
                          tmpl_stride, tw, th, map + j * map_stride + f,
                          map_stride);
            if (f == fast - GROUP)
                break;
        }
        j += nr;
    }
    if (fast < cols)
        lt_sad_map_sse2(src + fast, src_stride, tmpl, tmpl_stride, tw, th,
                        cols - fast, rows, map + fast, map_stride);
}
