/* libtrack: letterboxing a tile of the frame into the net's input, mapping
 * detections back, and the tiling of large frames (lt-detect.h). */
#include <limits.h>
#include <math.h>

#include "lt-private.h"

int
lt_letterbox_fit(const lt_rect *tile, int net_width, int net_height,
                 int allow_upscale, lt_letterbox *out)
{
    double scale;
    int sw, sh;

    if (!tile)
        return lt_fail(LT_ERROR_NULL, "lt_letterbox_fit: tile is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_letterbox_fit: out is NULL");
    if (tile->width < 1 || tile->height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_letterbox_fit: tile %dx%d is "
                       "empty", tile->width, tile->height);
    if (tile->x < 0 || tile->y < 0 ||
        (int64_t)tile->x + tile->width > INT_MAX ||
        (int64_t)tile->y + tile->height > INT_MAX)
        return lt_fail(LT_ERROR_RANGE, "lt_letterbox_fit: tile %dx%d at "
                       "(%d,%d) is not within 0..%d", tile->width,
                       tile->height, tile->x, tile->y, INT_MAX);
    if (net_width < 1 || net_height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_letterbox_fit: input %dx%d is "
                       "empty", net_width, net_height);

    scale = fmin((double)net_width / tile->width,
                 (double)net_height / tile->height);
    if (!allow_upscale && scale > 1)
        scale = 1;
    /* The side that limits the scale fills the input exactly. */
    sw = (int)floor(tile->width * scale + 0.5);
    sh = (int)floor(tile->height * scale + 0.5);
    sw = sw < 1 ? 1 : sw > net_width ? net_width : sw;
    sh = sh < 1 ? 1 : sh > net_height ? net_height : sh;

    out->tile = *tile;
    out->scale = scale;
    out->scaled_width = sw;
    out->scaled_height = sh;
    out->pad_x = (net_width - sw) / 2;
    out->pad_y = (net_height - sh) / 2;
    out->net_width = net_width;
    out->net_height = net_height;
    return LT_OK;
}

/* One axis of lt_detect_map(): the edges lo, hi (input pixels) to frame
 * pixels, clipped to [t0, t0 + tlen].  false when nothing is left. */
static bool
map_axis(float lo, float hi, int pad, int scaled, int t0, int tlen,
         float *pos, float *len)
{
    double f = (double)tlen / scaled;
    double a = t0 + ((double)lo - pad) * f, b = t0 + ((double)hi - pad) * f;
    float fa, fb, l;

    if (!(a >= t0))
        a = t0;
    if (!(b <= (double)t0 + tlen))
        b = (double)t0 + tlen;
    if (!(b > a))
        return false;
    /* In floats, still inside the tile: the edges rounded inwards where
     * they are not exact (beyond 2^24), and the float sum must not pass
     * the far edge. */
    fa = (float)a;
    fb = (float)b;
    while ((double)fa < t0)
        fa = nextafterf(fa, INFINITY);
    while ((double)fb > (double)t0 + tlen)
        fb = nextafterf(fb, -INFINITY);
    l = fb - fa;
    while (l > 0 && (double)fa + (double)l > (double)fb)
        l = nextafterf(l, 0);
    if (!(l > 0))
        return false;
    *pos = fa;
    *len = l;
    return true;
}

int
lt_detect_map(lt_detection *dets, int n, const lt_letterbox *lb)
{
    int kept = 0;

    if (n < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_map: n %d is negative", n);
    if (!dets && n > 0)
        return lt_fail(LT_ERROR_NULL, "lt_detect_map: dets is NULL");
    if (!lb)
        return lt_fail(LT_ERROR_NULL, "lt_detect_map: lb is NULL");
    if (lb->tile.width < 1 || lb->tile.height < 1 || lb->scaled_width < 1 ||
        lb->scaled_height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_detect_map: tile %dx%d scaled to "
                       "%dx%d is empty", lb->tile.width, lb->tile.height,
                       lb->scaled_width, lb->scaled_height);

    for (int i = 0; i < n; i++) {
        lt_detection d = dets[i];

        if (!isfinite(d.x) || !isfinite(d.y) || !isfinite(d.width) ||
            !isfinite(d.height))
            continue;
        if (!map_axis(d.x, d.x + d.width, lb->pad_x, lb->scaled_width,
                      lb->tile.x, lb->tile.width, &d.x, &d.width) ||
            !map_axis(d.y, d.y + d.height, lb->pad_y, lb->scaled_height,
                      lb->tile.y, lb->tile.height, &d.y, &d.height))
            continue;
        dets[kept++] = d;
    }
    return kept;
}

/* Tiles along one axis of length len: 1 when one fits, else the fewest
 * whose neighbours share at least overlap pixels. */
static int64_t
axis_count(int len, int tile, int overlap)
{
    if (len <= tile)
        return 1;
    return 1 + ((int64_t)len - tile + (tile - overlap) - 1) / (tile - overlap);
}

/* Start of tile i of count along that axis: evenly spaced, the last flush
 * with the end.  Steps are the floor or ceiling of (len - tile) / (count -
 * 1), never above tile - overlap. */
static int
axis_start(int len, int tile, int64_t count, int64_t i)
{
    if (count == 1)
        return 0;
    return (int)(i * ((int64_t)len - tile) / (count - 1));
}

int
lt_detect_tiles(int frame_width, int frame_height, int tile_width,
                int tile_height, int overlap, lt_rect *out, int max_out)
{
    int64_t nx, ny, total;

    if (frame_width < 1 || frame_height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_detect_tiles: frame %dx%d is "
                       "empty", frame_width, frame_height);
    if (tile_width < 1 || tile_height < 1)
        return lt_fail(LT_ERROR_SIZE, "lt_detect_tiles: tile %dx%d is empty",
                       tile_width, tile_height);
    if (overlap < 0 || overlap >= tile_width || overlap >= tile_height)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_tiles: overlap %d is not "
                       "within 0..%d (below the tile %dx%d's sides)", overlap,
                       (tile_width < tile_height ? tile_width : tile_height) - 1,
                       tile_width, tile_height);
    if (max_out < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_tiles: max_out %d is "
                       "negative", max_out);
    if (!out && max_out > 0)
        return lt_fail(LT_ERROR_NULL, "lt_detect_tiles: out is NULL");

    nx = axis_count(frame_width, tile_width, overlap);
    ny = axis_count(frame_height, tile_height, overlap);
    total = nx * ny;
    if (total > INT_MAX)
        return lt_fail(LT_ERROR_SIZE, "lt_detect_tiles: a %dx%d frame needs "
                       "%lld tiles of %dx%d, more than %d", frame_width,
                       frame_height, (long long)total, tile_width,
                       tile_height, INT_MAX);
    for (int64_t k = 0; k < total && k < max_out; k++) {
        int64_t tx = k % nx, ty = k / nx;
        lt_rect *r = &out[k];

        r->x = axis_start(frame_width, tile_width, nx, tx);
        r->y = axis_start(frame_height, tile_height, ny, ty);
        r->width = frame_width < tile_width ? frame_width : tile_width;
        r->height = frame_height < tile_height ? frame_height : tile_height;
    }
    return (int)total;
}
