/* libtrack: the SAD search driver: argument checks, clipping of the search
 * window to the frame, tiling of the candidates into blocks that a kernel
 * fills, and the arg-min with its tie rule.  One driver serves square and
 * rectangular templates: the square search is the rectangular one with
 * tw = th = n. */
#include <string.h>

#include "kernels.h"

/* Candidates of one block: a 16 KiB map on the stack. */
#define BLOCK_CANDIDATES 4096
#define BLOCK_COLS 256
/* Block rows are a multiple of this when there are more: the kernels do
 * four candidate rows at a time. */
#define BLOCK_ROW_STEP 4

int
lt_default_search_size(int width, int height)
{
    if (width < 1 || height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_default_search_size: frame %dx%d "
                       "is empty", width, height);
    return width / 10 < 2 ? 2 : width / 10;
}

int
lt_default_template_size(int width, int height)
{
    int n, side;

    if (width < 1 || height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_default_template_size: frame %dx%d "
                       "is empty", width, height);
    n = (width + 320) / 640;
    n = 16 * (n < 1 ? 1 : n);
    side = width < height ? width : height;
    if (n > side)
        n = side;
    return n > 255 ? 255 : n;
}

int
lt_sad_template_size(int box_w, int box_h, int frame_w, int frame_h, int *tw,
                     int *th)
{
    int cap_w, cap_h, w, h;

    if (!tw || !th)
        return lt_fail(LT_ERROR_NULL, "lt_sad_template_size: %s is NULL",
                       !tw ? "tw" : "th");
    if (box_w < 1 || box_h < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_sad_template_size: box %dx%d is "
                       "empty", box_w, box_h);
    if (frame_w < 1 || frame_h < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_sad_template_size: frame %dx%d is "
                       "empty", frame_w, frame_h);
    cap_w = frame_w < LT_SAD_TEMPLATE_MAX ? frame_w : LT_SAD_TEMPLATE_MAX;
    cap_h = frame_h < LT_SAD_TEMPLATE_MAX ? frame_h : LT_SAD_TEMPLATE_MAX;
    if (cap_w >= LT_SAD_TEMPLATE_MIN)
        cap_w -= cap_w % 4;
    /* Nearest multiple of 4, halves up; box_w may be any int. */
    w = box_w > cap_w ? cap_w : (box_w + 2) / 4 * 4;
    h = box_h > cap_h ? cap_h : box_h;
    w = w < LT_SAD_TEMPLATE_MIN ? LT_SAD_TEMPLATE_MIN : w;
    h = h < LT_SAD_TEMPLATE_MIN ? LT_SAD_TEMPLATE_MIN : h;
    *tw = w > cap_w ? cap_w : w;
    *th = h > cap_h ? cap_h : h;
    return LT_OK;
}

/* The checks of a template; fn names the public function, whose messages
 * speak of a size n when it is square. */
static int
check_template(const char *fn, bool square, const uint8_t *tmpl,
               int tmpl_stride, int tw, int th, const lt_image *frame)
{
    if (!tmpl)
        return lt_fail(LT_ERROR_NULL, "%s: tmpl is NULL", fn);
    if (square && (tw < 1 || tw > LT_SAD_MAX_SIDE))
        return lt_fail(LT_ERROR_SIZE, "%s: template size %d is outside "
                       "1..%d", fn, tw, LT_SAD_MAX_SIDE);
    if (tw < 1 || tw > LT_SAD_MAX_SIDE || th < 1 || th > LT_SAD_MAX_SIDE)
        return lt_fail(LT_ERROR_SIZE, "%s: template %dx%d is outside "
                       "1..%d a side", fn, tw, th, LT_SAD_MAX_SIDE);
    if (tmpl_stride < tw)
        return lt_fail(LT_ERROR_STRIDE, "%s: template stride %d is smaller "
                       "than its row of %d bytes", fn, tmpl_stride, tw);
    if (tw > frame->width || th > frame->height)
        return lt_fail(LT_ERROR_SIZE, "%s: template %dx%d is larger than the "
                       "frame %dx%d", fn, tw, th, frame->width,
                       frame->height);
    return LT_OK;
}

static int
map_rect(const char *fn, bool square, const lt_image *frame,
         const uint8_t *tmpl, int tmpl_stride, int tw, int th, int x0, int y0,
         int cols, int rows, uint32_t *map, int map_stride)
{
    int ret = lt_check_image(fn, "frame", frame, LT_FORMAT_GRAY8);

    if (ret < 0)
        return ret;
    ret = check_template(fn, square, tmpl, tmpl_stride, tw, th, frame);
    if (ret < 0)
        return ret;
    if (!map)
        return lt_fail(LT_ERROR_NULL, "%s: map is NULL", fn);
    if (cols < 1 || rows < 1)
        return lt_fail(LT_ERROR_SIZE, "%s: %dx%d candidates", fn, cols, rows);
    if (map_stride < cols)
        return lt_fail(LT_ERROR_STRIDE, "%s: map stride %d is smaller than "
                       "%d columns", fn, map_stride, cols);
    if (x0 < 0 || y0 < 0 || x0 > frame->width - tw - (cols - 1) ||
        y0 > frame->height - th - (rows - 1))
        return lt_fail(LT_ERROR_RANGE, "%s: patches from (%d,%d) over %dx%d "
                       "positions leave the %dx%d frame", fn, x0, y0, cols,
                       rows, frame->width, frame->height);
    lt_kernels_active()->sad_map(
        frame->data + (ptrdiff_t)y0 * frame->stride + x0, frame->stride, tmpl,
        tmpl_stride, tw, th, cols, rows, map, map_stride);
    return LT_OK;
}

int
lt_sad_map_rect(const lt_image *frame, const uint8_t *tmpl, int tmpl_stride,
                int tw, int th, int x0, int y0, int cols, int rows,
                uint32_t *map, int map_stride)
{
    return map_rect(__func__, false, frame, tmpl, tmpl_stride, tw, th, x0, y0,
                    cols, rows, map, map_stride);
}

int
lt_sad_map(const lt_image *frame, const uint8_t *tmpl, int tmpl_stride, int n,
           int x0, int y0, int cols, int rows, uint32_t *map, int map_stride)
{
    return map_rect(__func__, true, frame, tmpl, tmpl_stride, n, n, x0, y0,
                    cols, rows, map, map_stride);
}

/* True if candidate (sad, dx, dy) beats the best so far: smaller SAD, then
 * closer to the centre, then smaller dy, then smaller dx.  A total order,
 * so the result does not depend on the order candidates are visited in. */
static inline bool
better(uint32_t sad, int dx, int dy, const lt_match *best)
{
    int64_t d2, bd2;

    if (sad != best->sad)
        return sad < best->sad;
    d2 = (int64_t)dx * dx + (int64_t)dy * dy;
    bd2 = (int64_t)best->dx * best->dx + (int64_t)best->dy * best->dy;
    if (d2 != bd2)
        return d2 < bd2;
    if (dy != best->dy)
        return dy < best->dy;
    return dx < best->dx;
}

/* The smallest of v[0 .. count - 1].  A SAD is below 2^24, so signed lanes
 * do; vector extensions let GCC and Clang use whatever SIMD the target
 * has without per-set code, which matters: a search compares tens of
 * thousands of candidates and this runs over every one (a block's map at
 * once: its rows follow one another). */
static uint32_t
row_min(const uint32_t *v, int count)
{
    int32_t m = INT32_MAX;
    int i = 0;

#if defined(__GNUC__)
    typedef int32_t v4i __attribute__((vector_size(16)));
    v4i m0 = { INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX }, m1 = m0;

    for (; i + 8 <= count; i += 8) {
        v4i a, b, ka, kb;

        memcpy(&a, v + i, sizeof a);
        memcpy(&b, v + i + 4, sizeof b);
        ka = a < m0;
        kb = b < m1;
        m0 = (a & ka) | (m0 & ~ka);
        m1 = (b & kb) | (m1 & ~kb);
    }
    for (int k = 0; k < 4; k++) {
        m = m0[k] < m ? m0[k] : m;
        m = m1[k] < m ? m1[k] : m;
    }
#endif
    for (; i < count; i++)
        m = (int32_t)v[i] < m ? (int32_t)v[i] : m;
    return (uint32_t)m;
}

/* The index of the first of v[from .. count - 1] equal to m, or count;
 * eight at a time, as row_min() (the equal ones are few). */
static int
next_equal(const uint32_t *v, int count, uint32_t m, int from)
{
    int i = from;

#if defined(__GNUC__)
    typedef int32_t v4i __attribute__((vector_size(16)));
    typedef int64_t v2l __attribute__((vector_size(16)));
    v4i mv = { (int32_t)m, (int32_t)m, (int32_t)m, (int32_t)m };

    for (; i + 8 <= count; i += 8) {
        v4i a, b;
        v2l any;

        memcpy(&a, v + i, sizeof a);
        memcpy(&b, v + i + 4, sizeof b);
        any = (v2l)((a == mv) | (b == mv));
        if (any[0] | any[1])
            break;
    }
#endif
    for (; i < count; i++)
        if (v[i] == m)
            return i;
    return count;
}

/* The search of both public functions; fn names the one called, whose
 * messages speak of sizes n and search when square. */
static int
search_rect(const char *fn, bool square, const lt_image *frame,
            const uint8_t *tmpl, int tmpl_stride, int tw, int th, int cx,
            int cy, int search_w, int search_h, lt_match *out)
{
    lt_sad_map_fn kernel;
    uint32_t map[BLOCK_CANDIDATES];
    int ret, rx, ry, hx, hy, x_lo, x_hi, y_lo, y_hi;
    lt_match best;

    ret = lt_check_image(fn, "frame", frame, LT_FORMAT_GRAY8);
    if (ret < 0)
        return ret;
    ret = check_template(fn, square, tmpl, tmpl_stride, tw, th, frame);
    if (ret < 0)
        return ret;
    if (!out)
        return lt_fail(LT_ERROR_NULL, "%s: out is NULL", fn);
    if (square && (search_w < 0 || search_w > 2 * 65536))
        return lt_fail(LT_ERROR_SIZE, "%s: search size %d is outside "
                       "0..131072", fn, search_w);
    if (search_w < 0 || search_w > 2 * 65536 || search_h < 0 ||
        search_h > 2 * 65536)
        return lt_fail(LT_ERROR_SIZE, "%s: search window %dx%d is outside "
                       "0..131072 a side", fn, search_w, search_h);

    rx = search_w / 2;
    ry = search_h / 2;
    hx = tw / 2;
    hy = th / 2;
    /* Candidate top-left corners, clipped to patches inside the frame.
     * Computed in 64 bits: cx and the radii may be anything an int holds. */
    {
        int64_t xl = (int64_t)cx - hx - rx, xh = (int64_t)cx - hx + rx;
        int64_t yl = (int64_t)cy - hy - ry, yh = (int64_t)cy - hy + ry;
        int64_t xmax = frame->width - tw, ymax = frame->height - th;

        if (xl < 0)
            xl = 0;
        if (yl < 0)
            yl = 0;
        if (xh > xmax)
            xh = xmax;
        if (yh > ymax)
            yh = ymax;
        if ((xl > xh || yl > yh) && square)
            return lt_fail(LT_ERROR_RANGE, "%s: no %dx%d patch within %d of "
                           "(%d,%d) lies inside the %dx%d frame", fn, tw, th,
                           rx, cx, cy, frame->width, frame->height);
        if (xl > xh || yl > yh)
            return lt_fail(LT_ERROR_RANGE, "%s: no %dx%d patch within "
                           "(%d,%d) of (%d,%d) lies inside the %dx%d frame",
                           fn, tw, th, rx, ry, cx, cy, frame->width,
                           frame->height);
        x_lo = (int)xl;
        x_hi = (int)xh;
        y_lo = (int)yl;
        y_hi = (int)yh;
    }

    kernel = lt_kernels_active()->sad_map;
    /* Start worse than any candidate: maximal SAD at an impossible offset. */
    best.sad = UINT32_MAX;
    best.dx = best.dy = 1 << 20;
    best.candidates = 0;

    for (int bx = x_lo; bx <= x_hi; bx += BLOCK_COLS) {
        int cols = x_hi - bx + 1 < BLOCK_COLS ? x_hi - bx + 1 : BLOCK_COLS;
        int block_rows = BLOCK_CANDIDATES / cols;

        if (block_rows > BLOCK_ROW_STEP)
            block_rows -= block_rows % BLOCK_ROW_STEP;
        for (int by = y_lo; by <= y_hi; by += block_rows) {
            int rows = y_hi - by + 1 < block_rows ? y_hi - by + 1 : block_rows;

            int n = cols * rows;
            uint32_t m;

            kernel(frame->data + (ptrdiff_t)by * frame->stride + bx,
                   frame->stride, tmpl, tmpl_stride, tw, th, cols, rows, map,
                   cols);
            /* Only the block's smallest SAD can improve on the best, and
             * only if it is no worse: the candidates that have it are
             * compared (the order is total, so the winner does not depend
             * on the order they are visited in). */
            m = row_min(map, n);
            for (int k = m <= best.sad ? next_equal(map, n, m, 0) : n; k < n;
                 k = next_equal(map, n, m, k + 1)) {
                int dx = bx + k % cols + hx - cx, dy = by + k / cols + hy - cy;

                if (better(m, dx, dy, &best)) {
                    best.sad = m;
                    best.dx = dx;
                    best.dy = dy;
                }
            }
            best.candidates += n;
        }
    }
    best.x = cx + best.dx;
    best.y = cy + best.dy;
    *out = best;
    return LT_OK;
}

int
lt_sad_search_rect(const lt_image *frame, const uint8_t *tmpl,
                   int tmpl_stride, int tw, int th, int cx, int cy,
                   int search_w, int search_h, lt_match *out)
{
    return search_rect(__func__, false, frame, tmpl, tmpl_stride, tw, th, cx,
                       cy, search_w, search_h, out);
}

int
lt_sad_search(const lt_image *frame, const uint8_t *tmpl, int tmpl_stride,
              int n, int cx, int cy, int search, lt_match *out)
{
    return search_rect(__func__, true, frame, tmpl, tmpl_stride, n, n, cx, cy,
                       search, search, out);
}
