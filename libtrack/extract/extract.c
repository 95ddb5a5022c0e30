/* libtrack: vehicle extraction: configuration, the extractor and its chain
 * (saturation mask -> closing -> labelling -> size filter), its stage
 * images, and the saturation building blocks.
 *
 * Inside lt_extract() the mask is a bit plane from the start: the kernel
 * tests each pixel's saturation straight from the frame (no float, no HSV
 * image) and packs the answers 64 to a word, the closing works on words,
 * and the labeller reads runs off the words.  The 0 / 255 byte images of
 * the stages are only made when asked for.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "extract-private.h"
#include "kernels.h"

struct lt_extractor {
    lt_extract_config cfg; /* bounds resolved */
    int q;                 /* threshold in 1/256 */
    int radius;            /* of the single square the closing amounts to */
    int nw;                /* words per bit-plane row */
    uint64_t *mask, *dilated, *closed_buf, *scratch;
    const uint64_t *closed; /* closed_buf, or mask if there is no closing */
    uint8_t *sat;           /* the saturation stage */
    uint32_t recip[LT_SAT_RECIP_SIZE];
    lt_labeller lb;
    int64_t *sx, *sy;       /* moments of the detections */
    int nslots;
    int ncomps;
    bool recorded;
};

void
lt_extract_config_init(lt_extract_config *cfg, int width, int height)
{
    if (!cfg)
        return;
    memset(cfg, 0, sizeof *cfg);
    cfg->width = width;
    cfg->height = height;
    cfg->saturation_threshold = LT_DEFAULT_SATURATION_THRESHOLD;
    cfg->morph_size = 3;
    cfg->morph_count = 2;
    cfg->max_detections = 256;
}

/* Checks cfg and writes it with the 0 bounds resolved to res. */
static int
resolve_config(const char *fn, const lt_extract_config *cfg,
               lt_extract_config *res)
{
    int w = cfg->width, h = cfg->height;
    double t = cfg->saturation_threshold;

    if (w < 1 || h < 1 || w > (1 << 16) || h > (1 << 16))
        return lt_fail(LT_ERROR_SIZE, "%s: frame %dx%d is not within "
                       "1..65536 on each side", fn, w, h);
    if ((int64_t)w * h > INT_MAX)
        return lt_fail(LT_ERROR_SIZE, "%s: frame %dx%d has more than %d "
                       "pixels", fn, w, h, INT_MAX);
    if (!(t >= 0 && t <= 1))
        return lt_fail(LT_ERROR_RANGE, "%s: saturation_threshold %g is "
                       "outside [0, 1]", fn, t);
    if (cfg->morph_size < 1 || cfg->morph_size % 2 == 0)
        return lt_fail(LT_ERROR_SIZE, "%s: morph_size %d is not an odd "
                       "number >= 1", fn, cfg->morph_size);
    if (cfg->morph_count < 0)
        return lt_fail(LT_ERROR_RANGE, "%s: morph_count %d is negative", fn,
                       cfg->morph_count);
    if (cfg->min_width < 0 || cfg->min_height < 0 || cfg->max_width < 0 ||
        cfg->max_height < 0)
        return lt_fail(LT_ERROR_RANGE, "%s: size bounds %d..%d x %d..%d "
                       "must not be negative", fn, cfg->min_width,
                       cfg->max_width, cfg->min_height, cfg->max_height);
    if (cfg->max_detections < 1)
        return lt_fail(LT_ERROR_RANGE, "%s: max_detections %d is not >= 1",
                       fn, cfg->max_detections);

    *res = *cfg;
    /* The paper's rule, exactly for whole pixels: w >= W / 10 is
     * w >= ceil(W / 10), and w <= W / 3 is w <= floor(W / 3). */
    if (!res->min_width)
        res->min_width = (w + 9) / 10;
    if (!res->min_height)
        res->min_height = (h + 9) / 10;
    if (!res->max_width)
        res->max_width = w / 3;
    if (!res->max_height)
        res->max_height = h / 3;
    if (res->min_width > res->max_width)
        return lt_fail(LT_ERROR_RANGE, "%s: min_width %d is more than "
                       "max_width %d (0 bounds resolved for a %dx%d frame)",
                       fn, res->min_width, res->max_width, w, h);
    if (res->min_height > res->max_height)
        return lt_fail(LT_ERROR_RANGE, "%s: min_height %d is more than "
                       "max_height %d (0 bounds resolved for a %dx%d frame)",
                       fn, res->min_height, res->max_height, w, h);
    return LT_OK;
}

/* A side in pixels from metres: rounded up (a min) or down (a max), and
 * kept within 1..65536. */
static int
metres_to_px(double metres, double mpp, bool up)
{
    double px = metres / mpp;

    px = up ? ceil(px) : floor(px);
    if (!(px >= 1.0))
        return 1;
    return px > 65536.0 ? 65536 : (int)px;
}

int
lt_extract_vehicle_bounds(lt_extract_config *cfg, double metres_per_pixel)
{
    static const char fn[] = "lt_extract_vehicle_bounds";
    int lo_w, lo_h, hi_w, hi_h;

    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "%s: cfg is NULL", fn);
    if (!(metres_per_pixel >= 0.0 && metres_per_pixel <= 1e300))
        return lt_fail(LT_ERROR_RANGE, "%s: metres_per_pixel %g is not a "
                       "finite number >= 0", fn, metres_per_pixel);
    if (metres_per_pixel > 0.0) {
        lo_w = lo_h = metres_to_px(LT_VEHICLE_MIN_METRES, metres_per_pixel,
                                   true);
        hi_w = hi_h = metres_to_px(LT_VEHICLE_MAX_METRES, metres_per_pixel,
                                   false);
    } else {
        int w = cfg->width, h = cfg->height, s;

        if (w < 1 || h < 1 || w > (1 << 16) || h > (1 << 16))
            return lt_fail(LT_ERROR_SIZE, "%s: frame %dx%d is not within "
                           "1..65536 on each side", fn, w, h);
        s = w < h ? w : h;
        lo_w = lo_h = (s + LT_VEHICLE_MIN_DIVISOR - 1) / LT_VEHICLE_MIN_DIVISOR;
        hi_w = w / 3;
        hi_h = h / 3;
        /* Frames under 3 pixels: the paper's rule refuses them, this one
         * keeps at least a pixel. */
        if (hi_w < 1)
            hi_w = 1;
        if (hi_h < 1)
            hi_h = 1;
    }
    if (!cfg->min_width)
        cfg->min_width = lo_w;
    if (!cfg->min_height)
        cfg->min_height = lo_h;
    if (!cfg->max_width)
        cfg->max_width = hi_w;
    if (!cfg->max_height)
        cfg->max_height = hi_h;
    return LT_OK;
}

/* The sizes of one axis that bounds lo and hi (0 = the paper's) admit,
 * as resolve_config resolves them; false if none. */
static bool
axis_limits(int lo, int hi, int *min, int *max)
{
    int64_t a = 1, b = 1 << 16;

    if (lo && hi) {
        if (lo > hi)
            return false;
    } else if (lo) {
        a = 3 * (int64_t)lo;         /* lo <= floor(W / 3) */
    } else if (hi) {
        b = 10 * (int64_t)hi;        /* ceil(W / 10) <= hi */
    } else {
        a = 3;                       /* ceil(W / 10) <= floor(W / 3) */
    }
    if (b > 1 << 16)
        b = 1 << 16;
    if (a > b)
        return false;
    *min = (int)a;
    *max = (int)b;
    return true;
}

int
lt_extract_frame_limits(const lt_extract_config *cfg, int *min_width,
                        int *max_width, int *min_height, int *max_height)
{
    static const char fn[] = "lt_extract_frame_limits";
    int w0, w1, h0, h1;

    if (!cfg || !min_width || !max_width || !min_height || !max_height)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", fn,
                       !cfg ? "cfg" : "an output");
    if (cfg->min_width < 0 || cfg->min_height < 0 || cfg->max_width < 0 ||
        cfg->max_height < 0)
        return lt_fail(LT_ERROR_RANGE, "%s: size bounds %d..%d x %d..%d "
                       "must not be negative", fn, cfg->min_width,
                       cfg->max_width, cfg->min_height, cfg->max_height);
    if (!axis_limits(cfg->min_width, cfg->max_width, &w0, &w1))
        return lt_fail(LT_ERROR_RANGE, "%s: no frame width suits min_width "
                       "%d and max_width %d", fn, cfg->min_width,
                       cfg->max_width);
    if (!axis_limits(cfg->min_height, cfg->max_height, &h0, &h1))
        return lt_fail(LT_ERROR_RANGE, "%s: no frame height suits "
                       "min_height %d and max_height %d", fn,
                       cfg->min_height, cfg->max_height);
    *min_width = w0;
    *max_width = w1;
    *min_height = h0;
    *max_height = h1;
    return LT_OK;
}

void
lt_extractor_free(lt_extractor *ex)
{
    if (!ex)
        return;
    free(ex->mask);
    free(ex->dilated);
    free(ex->closed_buf);
    free(ex->scratch);
    free(ex->sat);
    free(ex->sx);
    free(ex->sy);
    lt_labeller_release(&ex->lb);
    free(ex);
}

int
lt_extractor_new(const lt_extract_config *cfg, lt_extractor **out)
{
    lt_extract_config res;
    lt_extractor *ex;
    int64_t radius, worst_comps;
    size_t plane;
    int ret, w, h;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_new: out is NULL");
    *out = NULL;
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_new: cfg is NULL");
    ret = resolve_config(__func__, cfg, &res);
    if (ret < 0)
        return ret;
    w = res.width;
    h = res.height;

    ex = calloc(1, sizeof *ex);
    if (!ex)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_extractor_new: no memory");
    ex->cfg = res;
    ex->q = lt_saturation_q(res.saturation_threshold);
    /* k dilations by a (2 r + 1)-square are one by a (2 k r + 1)-square,
     * and so for erosions: a clipped window of a window is the clipped
     * larger window.  Beyond the frame's side it changes nothing. */
    radius = (int64_t)res.morph_count * (res.morph_size / 2);
    ex->radius = (int)(radius < (w > h ? w : h) ? radius : (w > h ? w : h));
    ex->nw = lt_bits_words(w);
    lt_saturation_recip(ex->recip);

    plane = (size_t)ex->nw * (size_t)h;
    ex->mask = malloc(plane * sizeof *ex->mask);
    ex->sat = malloc((size_t)w * (size_t)h);
    if (ex->radius > 0) {
        ex->dilated = malloc(plane * sizeof *ex->dilated);
        ex->closed_buf = malloc(plane * sizeof *ex->closed_buf);
        ex->scratch = malloc(lt_bits_morph_scratch_words(w, h, ex->radius) *
                             sizeof *ex->scratch);
        ex->closed = ex->closed_buf;
    } else {
        ex->closed = ex->mask;
    }
    worst_comps = (int64_t)((w + 1) / 2) * ((h + 1) / 2);
    ex->nslots = res.max_detections < worst_comps ? res.max_detections
                                                  : (int)worst_comps;
    ex->sx = malloc((size_t)ex->nslots * sizeof *ex->sx);
    ex->sy = malloc((size_t)ex->nslots * sizeof *ex->sy);
    ret = lt_labeller_init(&ex->lb, w, h,
                           (int)lt_labeller_worst_runs(w, h));
    if (ret < 0 || !ex->mask || !ex->sat || !ex->sx || !ex->sy ||
        (ex->radius > 0 && (!ex->dilated || !ex->closed_buf ||
                            !ex->scratch))) {
        lt_extractor_free(ex);
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_extractor_new: no memory "
                       "for a %dx%d frame", w, h);
    }
    *out = ex;
    return LT_OK;
}

int
lt_extractor_get_config(const lt_extractor *ex, lt_extract_config *cfg)
{
    if (!ex)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_get_config: ex is NULL");
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_get_config: cfg is "
                       "NULL");
    *cfg = ex->cfg;
    return LT_OK;
}

int
lt_extract(lt_extractor *ex, const lt_image *frame, int record_stages,
           lt_blob *out, int max_out)
{
    const lt_extract_config *cfg;
    const lt_kernels *k;
    int ret, w, h, n, limit, kept = 0;

    if (!ex)
        return lt_fail(LT_ERROR_NULL, "lt_extract: ex is NULL");
    ret = lt_check_image(__func__, "frame", frame, -1);
    if (ret < 0)
        return ret;
    cfg = &ex->cfg;
    w = cfg->width;
    h = cfg->height;
    if (frame->width != w || frame->height != h)
        return lt_fail(LT_ERROR_MISMATCH, "lt_extract: frame is %dx%d, the "
                       "extractor %dx%d", frame->width, frame->height, w, h);
    if (max_out < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_extract: max_out %d is negative",
                       max_out);
    if (max_out > 0 && !out)
        return lt_fail(LT_ERROR_NULL, "lt_extract: out is NULL");

    ex->recorded = false;
    /* The active set's kernels, read each frame: lt_simd_select() reaches
     * extractors made before it. */
    k = lt_kernels_active();
    for (int y = 0; y < h; y++)
        k->satmask_row(frame->data + (size_t)y * frame->stride, w,
                       frame->format, ex->q, ex->mask + (size_t)y * ex->nw);
    if (record_stages)
        for (int y = 0; y < h; y++)
            k->saturation_row(frame->data + (size_t)y * frame->stride, w,
                              frame->format, ex->recip,
                              ex->sat + (size_t)y * w);
    if (ex->radius > 0) {
        lt_bits_morph(ex->mask, ex->dilated, w, h, ex->radius, false,
                      ex->scratch);
        lt_bits_morph(ex->dilated, ex->closed_buf, w, h, ex->radius, true,
                      ex->scratch);
    }

    n = lt_labeller_run_bits(&ex->lb, ex->closed);
    limit = max_out < cfg->max_detections ? max_out : cfg->max_detections;
    for (int i = 0; i < n; i++) {
        lt_comp *c = &ex->lb.comps[i];
        int bw = c->x1 - c->x0 + 1, bh = c->y1 - c->y0 + 1;

        if (bw < cfg->min_width || bw > cfg->max_width ||
            bh < cfg->min_height || bh > cfg->max_height)
            c->slot = LT_SLOT_DROPPED;
        else
            c->slot = kept < limit ? kept++ : LT_SLOT_UNSLOTTED;
    }
    lt_labeller_moments(&ex->lb, ex->sx, ex->sy, kept);
    for (int i = 0; i < n; i++) {
        const lt_comp *c = &ex->lb.comps[i];

        if (c->slot >= 0)
            lt_comp_to_blob(c, ex->sx[c->slot], ex->sy[c->slot],
                            &out[c->slot]);
    }
    ex->ncomps = n;
    ex->recorded = record_stages != 0;
    return kept;
}

int
lt_extractor_component_count(const lt_extractor *ex)
{
    if (!ex)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_component_count: ex is "
                       "NULL");
    return ex->ncomps;
}

int
lt_extractor_stage(const lt_extractor *ex, lt_stage stage, uint8_t *dst,
                   int dst_stride)
{
    const lt_labeller *lb;
    int ret, w, h;

    if (!ex)
        return lt_fail(LT_ERROR_NULL, "lt_extractor_stage: ex is NULL");
    if ((int)stage < 0 || stage >= LT_STAGE_COUNT)
        return lt_fail(LT_ERROR_RANGE, "lt_extractor_stage: stage %d is not "
                       "a stage", (int)stage);
    w = ex->cfg.width;
    h = ex->cfg.height;
    ret = lt_check_plane(__func__, "dst", dst, dst_stride, w, h);
    if (ret < 0)
        return ret;
    if (!ex->recorded)
        return lt_fail(LT_ERROR_NOT_FOUND, "lt_extractor_stage: the last "
                       "lt_extract() recorded no stages");

    lb = &ex->lb;
    for (int y = 0; y < h; y++) {
        uint8_t *d = dst + (size_t)y * dst_stride;

        switch (stage) {
        case LT_STAGE_SATURATION:
            memcpy(d, ex->sat + (size_t)y * w, (size_t)w);
            break;
        case LT_STAGE_MASK:
            lt_bits_to_bytes(ex->mask + (size_t)y * ex->nw, w, d);
            break;
        case LT_STAGE_CLOSED:
            lt_bits_to_bytes(ex->closed + (size_t)y * ex->nw, w, d);
            break;
        default:
            memset(d, 0, (size_t)w);
            for (int r = lb->row_start[y]; r < lb->row_start[y + 1]; r++)
                if (lb->comps[lb->parent[r] - 1].slot != LT_SLOT_DROPPED)
                    memset(d + lb->x0[r], 255,
                           (size_t)(lb->x1[r] - lb->x0[r] + 1));
            break;
        }
    }
    return LT_OK;
}

static bool
overlaps(const lt_image *src, const uint8_t *dst, int dst_stride)
{
    size_t slen = (size_t)(src->height - 1) * (size_t)src->stride +
                  (size_t)src->width * (size_t)lt_format_bpp(src->format);
    size_t dlen = (size_t)(src->height - 1) * (size_t)dst_stride +
                  (size_t)src->width;

    return lt_ranges_overlap(src->data, slen, dst, dlen);
}

static int
check_saturation_args(const char *fn, const lt_image *src, uint8_t *dst,
                      int dst_stride)
{
    int ret = lt_check_image(fn, "src", src, -1);

    if (ret < 0)
        return ret;
    ret = lt_check_plane(fn, "dst", dst, dst_stride, src->width,
                         src->height);
    if (ret < 0)
        return ret;
    if (overlaps(src, dst, dst_stride))
        return lt_fail(LT_ERROR_RANGE, "%s: dst overlaps src", fn);
    return LT_OK;
}

int
lt_saturation(const lt_image *src, uint8_t *dst, int dst_stride)
{
    int ret = check_saturation_args(__func__, src, dst, dst_stride);
    lt_saturation_fn row = lt_kernels_active()->saturation_row;
    uint32_t recip[LT_SAT_RECIP_SIZE];

    if (ret < 0)
        return ret;
    lt_saturation_recip(recip);
    for (int y = 0; y < src->height; y++)
        row(src->data + (size_t)y * src->stride, src->width, src->format,
            recip, dst + (size_t)y * dst_stride);
    return LT_OK;
}

int
lt_saturation_mask(const lt_image *src, double threshold, uint8_t *dst,
                   int dst_stride)
{
    uint64_t bits[(1 << 16) / 64];
    lt_satmask_fn fn;
    int ret, q;

    ret = check_saturation_args(__func__, src, dst, dst_stride);
    if (ret < 0)
        return ret;
    if (!(threshold >= 0 && threshold <= 1))
        return lt_fail(LT_ERROR_RANGE, "lt_saturation_mask: threshold %g is "
                       "outside [0, 1]", threshold);
    q = lt_saturation_q(threshold);
    fn = lt_kernels_active()->satmask_row;
    for (int y = 0; y < src->height; y++) {
        fn(src->data + (size_t)y * src->stride, src->width, src->format, q,
           bits);
        lt_bits_to_bytes(bits, src->width, dst + (size_t)y * dst_stride);
    }
    return LT_OK;
}
