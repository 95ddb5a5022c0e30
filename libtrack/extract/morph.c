/* libtrack: dilation and erosion by a square, on 8-bit images (lt_dilate,
 * lt_erode) and on bit planes (lt_extract's closing).
 *
 * A square is separable: a pass along rows and one along columns.  A pass
 * takes the max (min) over a window of L = 2 r + 1 by doubling: after step
 * k, a[x] holds the max over [x, x + 2^k), so with s the largest power of
 * two <= L, the window [x, x + L) is a[x] op a[x + L - s], two overlapping
 * halves (max and min are idempotent).  That is ceil(log2 L) steps, with
 * no per-pixel branch, whatever the size.  Small windows are cheaper
 * directly: a bit-plane row with r < 64 needs only each word's neighbours,
 * and for r <= DIRECT_ROWS the 8-bit column pass reads the rows from src.
 * Pixels outside the image are the operation's identity (0 for max, 255 or
 * all ones for min): they neither grow a dilation nor erode, as cv::dilate
 * / cv::erode do by default.  Rows and columns are padded by r identity
 * pixels so the window never needs clipping.  A radius beyond the image's
 * side changes nothing, so it is clamped to side - 1.
 */
#include <stdlib.h>
#include <string.h>

#include "extract-private.h"

/* ---- 8-bit images ---- */

/* Chunks of a constant size, which compilers vectorise at -O2 as well. */
#define CHUNK 32

static inline uint8_t
op8(uint8_t a, uint8_t b, bool erode)
{
    return erode ? (a < b ? a : b) : (a > b ? a : b);
}

/* d[i] = op(a[i], b[i]); a and b may overlap each other, not d. */
static void
op_rows3(uint8_t *restrict d, const uint8_t *restrict a,
         const uint8_t *restrict b, int n, bool erode)
{
    int i = 0;

    if (erode) {
        for (; i + CHUNK <= n; i += CHUNK)
            for (int k = 0; k < CHUNK; k++)
                d[i + k] = op8(a[i + k], b[i + k], true);
    } else {
        for (; i + CHUNK <= n; i += CHUNK)
            for (int k = 0; k < CHUNK; k++)
                d[i + k] = op8(a[i + k], b[i + k], false);
    }
    for (; i < n; i++)
        d[i] = op8(a[i], b[i], erode);
}

/* d[i] = op(d[i], s[i]). */
static void
op_rows2(uint8_t *restrict d, const uint8_t *restrict s, int n, bool erode)
{
    int i = 0;

    if (erode) {
        for (; i + CHUNK <= n; i += CHUNK)
            for (int k = 0; k < CHUNK; k++)
                d[i + k] = op8(d[i + k], s[i + k], true);
    } else {
        for (; i + CHUNK <= n; i += CHUNK)
            for (int k = 0; k < CHUNK; k++)
                d[i + k] = op8(d[i + k], s[i + k], false);
    }
    for (; i < n; i++)
        d[i] = op8(d[i], s[i], erode);
}

/* Up to this radius, the column pass takes the max (min) of the rows
 * straight from src, one output row at a time, with no scratch plane;
 * beyond it, doubling on a padded plane is cheaper. */
#define DIRECT_ROWS 3

/* The row pass: pa holds a row at pa + rh, with rh identity bytes on each
 * side; out gets the max (min) of each window of 2 rh + 1.  pb is scratch,
 * and pa's border is overwritten. */
static void
row_pass_bytes(uint8_t *pa, uint8_t *pb, int w, int rh, uint8_t *out,
               bool erode)
{
    const uint8_t *cur = pa;
    uint8_t *nxt = pb;
    int n = w + 2 * rh, span = 1;

    while (2 * span <= 2 * rh + 1) {
        op_rows3(nxt, cur, cur + span, n - span, erode);
        memcpy(nxt + n - span, cur + n - span, (size_t)span);
        cur = nxt;
        nxt = cur == pa ? pb : pa;
        span *= 2;
    }
    op_rows3(out, cur, cur + (2 * rh + 1 - span), w, erode);
}

static int
morph_bytes(const char *fn, const lt_image *src, int size, uint8_t *dst,
            int dst_stride, bool erode)
{
    const uint8_t id = erode ? 255 : 0;
    const uint8_t *s;
    int ret, w, h, rh, rv, n, rows, span;
    uint8_t *t, *pa, *pb;
    size_t slen, dlen, ss;

    ret = lt_check_image(fn, "src", src, LT_FORMAT_GRAY8);
    if (ret < 0)
        return ret;
    w = src->width;
    h = src->height;
    if (size < 1 || size % 2 == 0)
        return lt_fail(LT_ERROR_SIZE, "%s: size %d is not an odd number "
                       ">= 1", fn, size);
    ret = lt_check_plane(fn, "dst", dst, dst_stride, w, h);
    if (ret < 0)
        return ret;
    slen = (size_t)(h - 1) * (size_t)src->stride + (size_t)w;
    dlen = (size_t)(h - 1) * (size_t)dst_stride + (size_t)w;
    if (lt_ranges_overlap(src->data, slen, dst, dlen))
        return lt_fail(LT_ERROR_RANGE, "%s: dst overlaps src", fn);

    s = src->data;
    ss = (size_t)src->stride;
    rh = size / 2 < w - 1 ? size / 2 : w - 1;
    rv = size / 2 < h - 1 ? size / 2 : h - 1;
    n = w + 2 * rh;
    /* Two padded rows, and for a large rv the padded plane. */
    rows = rv <= DIRECT_ROWS ? 0 : h + 2 * rv;
    t = malloc((size_t)rows * (size_t)w + 2 * (size_t)n);
    if (!t)
        return lt_fail(LT_ERROR_NO_MEMORY, "%s: no memory for %d x %d "
                       "scratch", fn, w, rows + 2);
    pa = t + (size_t)rows * (size_t)w;
    pb = pa + n;

    if (rv <= DIRECT_ROWS) {
        /* Columns from src into pa, then the row pass into dst. */
        for (int y = 0; y < h; y++) {
            int lo = y - rv < 0 ? 0 : y - rv;
            int hi = y + rv > h - 1 ? h - 1 : y + rv;

            memset(pa, id, (size_t)rh);
            memset(pa + rh + w, id, (size_t)rh);
            if (lo == hi) {
                memcpy(pa + rh, s + lo * ss, (size_t)w);
            } else {
                op_rows3(pa + rh, s + lo * ss, s + (lo + 1) * ss, w, erode);
                for (int j = lo + 2; j <= hi; j++)
                    op_rows2(pa + rh, s + j * ss, w, erode);
            }
            row_pass_bytes(pa, pb, w, rh, dst + (size_t)y * dst_stride,
                           erode);
        }
        free(t);
        return LT_OK;
    }

    /* Rows: src row y -> t row rv + y. */
    for (int y = 0; y < h; y++) {
        memset(pa, id, (size_t)rh);
        memcpy(pa + rh, s + y * ss, (size_t)w);
        memset(pa + rh + w, id, (size_t)rh);
        row_pass_bytes(pa, pb, w, rh, t + (size_t)(rv + y) * w, erode);
    }
    /* Columns, in place on t. */
    memset(t, id, (size_t)rv * w);
    memset(t + (size_t)(rv + h) * w, id, (size_t)rv * w);
    span = 1;
    while (2 * span <= 2 * rv + 1) {
        for (int y = 0; y + span < rows; y++)
            op_rows2(t + (size_t)y * w, t + (size_t)(y + span) * w, w, erode);
        span *= 2;
    }
    for (int y = 0; y < h; y++)
        op_rows3(dst + (size_t)y * dst_stride, t + (size_t)y * w,
                 t + (size_t)(y + 2 * rv + 1 - span) * w, w, erode);
    free(t);
    return LT_OK;
}

int
lt_dilate(const lt_image *src, int size, uint8_t *dst, int dst_stride)
{
    return morph_bytes(__func__, src, size, dst, dst_stride, false);
}

int
lt_erode(const lt_image *src, int size, uint8_t *dst, int dst_stride)
{
    return morph_bytes(__func__, src, size, dst, dst_stride, true);
}

/* ---- bit planes ---- */

void
lt_bits_to_bytes(const uint64_t *bits, int width, uint8_t *dst)
{
    for (int x = 0; x < width; x++)
        dst[x] = (uint8_t)(0u - (unsigned)((bits[x >> 6] >> (x & 63)) & 1));
}

/* Word i of a row of n words, fill outside. */
static inline uint64_t
word_at(const uint64_t *w, int64_t i, int n, uint64_t fill)
{
    return i >= 0 && i < n ? w[i] : fill;
}

/* The 64 bits from bit pos (any integer) of a row of n words. */
static inline uint64_t
bits_at(const uint64_t *w, int64_t pos, int n, uint64_t fill)
{
    int64_t k = pos >= 0 ? pos / 64 : -((-pos + 63) / 64);
    unsigned r = (unsigned)(pos - 64 * k);
    uint64_t lo = word_at(w, k, n, fill);

    if (!r)
        return lo;
    return (lo >> r) | (word_at(w, k + 1, n, fill) << (64 - r));
}

static int
clamp_radius(int r, int side)
{
    return r < side - 1 ? r : side - 1;
}

/* Words of the padded row of the general row pass: the row shifted by rh,
 * then guard words of fill so that reads up to 2 rh + 1 bits further need
 * no bounds check. */
static int
padded_row_words(int width, int rh)
{
    return lt_bits_words(width + 2 * rh);
}

static int
guard_words(int rh)
{
    return (2 * rh + 1) / 64 + 2;
}

size_t
lt_bits_morph_scratch_words(int width, int height, int r)
{
    int nw = lt_bits_words(width), rh = clamp_radius(r, width);
    int rv = clamp_radius(r, height);

    return (size_t)nw + 2 + (size_t)padded_row_words(width, rh) +
           (size_t)guard_words(rh) + (size_t)(height + 2 * rv) * (size_t)nw;
}

/* Row pass for rh < 64: each word needs only its neighbours.  in[-1] and
 * in[nw] hold the fill.  Separate loops for the two operations, so that
 * neither tests which it is per word. */
static void
row_pass_small(const uint64_t *in, uint64_t *out, int nw, int rh, bool erode)
{
    if (erode) {
        for (int i = 0; i < nw; i++) {
            uint64_t l = in[i - 1], c = in[i], h = in[i + 1], acc = c;

            for (int s = 1; s <= rh; s++)
                acc &= ((c << s) | (l >> (64 - s))) &
                       ((c >> s) | (h << (64 - s)));
            out[i] = acc;
        }
    } else {
        for (int i = 0; i < nw; i++) {
            uint64_t l = in[i - 1], c = in[i], h = in[i + 1], acc = c;

            for (int s = 1; s <= rh; s++)
                acc |= (c << s) | (l >> (64 - s)) | (c >> s) |
                       (h << (64 - s));
            out[i] = acc;
        }
    }
}

/* d[i] = op(a[i], bits 64 i + s.. of a) for i < n, a having guard words. */
static void
op_shifted(uint64_t *d, const uint64_t *a, int n, int s, bool erode)
{
    int k = s / 64;
    unsigned r = (unsigned)(s % 64);

    for (int i = 0; i < n; i++) {
        uint64_t v = r ? (a[i + k] >> r) | (a[i + k + 1] << (64 - r))
                       : a[i + k];

        d[i] = erode ? a[i] & v : a[i] | v;
    }
}

/* Row pass for any rh, by doubling on the row shifted right by rh. */
static void
row_pass_doubling(const uint64_t *in, uint64_t *out, int nw, int width,
                  int rh, bool erode, uint64_t *p)
{
    const uint64_t fill = erode ? ~0ull : 0;
    int npw = padded_row_words(width, rh), g = guard_words(rh), span = 1;

    for (int i = 0; i < npw; i++)
        p[i] = bits_at(in, 64 * (int64_t)i - rh, nw, fill);
    for (int i = npw; i < npw + g; i++)
        p[i] = fill;
    while (2 * span <= 2 * rh + 1) {
        /* In place: word i reads words >= i, which are still old. */
        op_shifted(p, p, npw, span, erode);
        span *= 2;
    }
    op_shifted(out, p, nw, 2 * rh + 1 - span, erode);
}

void
lt_bits_morph(const uint64_t *src, uint64_t *dst, int width, int height,
              int r, bool erode, uint64_t *scratch)
{
    const uint64_t fill = erode ? ~0ull : 0;
    int nw = lt_bits_words(width), rh = clamp_radius(r, width);
    int rv = clamp_radius(r, height), rows = height + 2 * rv, span;
    uint64_t *stage = scratch + 1, *p = stage + nw + 1;
    uint64_t *t = p + padded_row_words(width, rh) + guard_words(rh);
    /* Bits of the last word that are pixels. */
    uint64_t valid = width % 64 ? (1ull << (width % 64)) - 1 : ~0ull;

    /* Rows: src row y -> t row rv + y.  The staged row has the fill past
     * the width and in a guard word at each end. */
    stage[-1] = stage[nw] = fill;
    for (int y = 0; y < height; y++) {
        uint64_t *out = t + (size_t)(rv + y) * nw;

        memcpy(stage, src + (size_t)y * nw, (size_t)nw * sizeof *stage);
        stage[nw - 1] = (stage[nw - 1] & valid) | (fill & ~valid);
        if (rh < 64)
            row_pass_small(stage, out, nw, rh, erode);
        else
            row_pass_doubling(stage, out, nw, width, rh, erode, p);
        out[nw - 1] &= valid;
    }

    /* Columns, in place on t. */
    for (size_t i = 0; i < (size_t)rv * nw; i++) {
        t[i] = fill;
        t[(size_t)(rv + height) * nw + i] = fill;
    }
    span = 1;
    while (2 * span <= 2 * rv + 1) {
        size_t n = (size_t)(rows - span) * nw, off = (size_t)span * nw;

        /* Row y += row y + span, as one run of words. */
        if (erode)
            for (size_t i = 0; i < n; i++)
                t[i] &= t[i + off];
        else
            for (size_t i = 0; i < n; i++)
                t[i] |= t[i + off];
        span *= 2;
    }
    {
        size_t n = (size_t)height * nw;
        size_t off = (size_t)(2 * rv + 1 - span) * nw;

        if (erode)
            for (size_t i = 0; i < n; i++)
                dst[i] = t[i] & t[i + off];
        else
            for (size_t i = 0; i < n; i++)
                dst[i] = t[i] | t[i + off];
        for (int y = 0; y < height; y++)
            dst[(size_t)y * nw + nw - 1] &= valid;
    }
}
