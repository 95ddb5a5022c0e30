/* libFuzzer target: the extraction chain lt_extract() with random images
 * (every format, padded strides, sizes that do not match) and random
 * settings taken from the input, invalid ones included: those must be
 * refused with a message, never crash.  Each valid configuration runs
 * with every kernel set and must give the same detections and stages as
 * the C kernels. */
#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_OUT 64

typedef struct {
    int rc, components;
    lt_blob blobs[MAX_OUT];
    uint8_t *stages;   /* LT_STAGE_COUNT planes of w x h */
} result;

static int run(lt_simd simd, const lt_extract_config *cfg,
               const lt_image *img, int max_out, result *res)
{
    lt_extractor *ex = NULL;
    lt_extract_config got;
    int rc, i, st;

    lt_simd_select(simd);
    rc = lt_extractor_new(cfg, &ex);
    lt_simd_select(LT_SIMD_AUTO);
    if (rc < 0) {
        FZ_CHECK(!ex, "new failed (%d) but set *out", rc);
        FZ_CHECK(*lt_last_error() != '\0', "new: rc %d, no message", rc);
        return rc;
    }
    FZ_CHECK(lt_extractor_get_config(ex, &got) == 0, "get_config");
    FZ_CHECK(got.min_width >= 0 && got.min_width <= got.max_width &&
                 got.min_height >= 0 && got.min_height <= got.max_height,
             "bounds %d..%d x %d..%d", got.min_width, got.max_width,
             got.min_height, got.max_height);
    memset(res->blobs, 0, sizeof res->blobs);
    res->rc = lt_extract(ex, img, 1, max_out > 0 ? res->blobs : NULL,
                         max_out);
    res->components = lt_extractor_component_count(ex);
    if (res->rc >= 0) {
        FZ_CHECK(res->rc <= max_out && res->rc <= got.max_detections,
                 "%d detections, max_out %d, max %d", res->rc, max_out,
                 got.max_detections);
        for (i = 0; i < res->rc; i++) {
            const lt_blob *b = &res->blobs[i];

            FZ_CHECK(b->x >= 0 && b->y >= 0 && b->x + b->width <= img->width &&
                         b->y + b->height <= img->height,
                     "blob %d,%d %dx%d", b->x, b->y, b->width, b->height);
            FZ_CHECK(b->width >= got.min_width && b->width <= got.max_width &&
                         b->height >= got.min_height &&
                         b->height <= got.max_height,
                     "blob %dx%d passed the size filter", b->width, b->height);
            FZ_CHECK(b->area >= 1 && b->area <= b->width * b->height,
                     "area %d of %dx%d", b->area, b->width, b->height);
            FZ_CHECK(b->cx >= b->x && b->cx <= b->x + b->width - 1 &&
                         b->cy >= b->y && b->cy <= b->y + b->height - 1,
                     "centre %g,%g outside its box", b->cx, b->cy);
        }
        for (st = 0; st < LT_STAGE_COUNT; st++)
            FZ_CHECK(lt_extractor_stage(ex, (lt_stage)st,
                                        res->stages + (size_t)st *
                                            (size_t)img->width *
                                            (size_t)img->height,
                                        img->width) == 0,
                     "stage %d: %s", st, lt_last_error());
    } else {
        FZ_CHECK(*lt_last_error() != '\0', "extract: rc %d, no message",
                 res->rc);
    }
    lt_extractor_free(ex);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size};
    lt_extract_config cfg;
    lt_image img;
    int w = fz_range(&r, 1, 72), h = fz_range(&r, 1, 72);
    int fmt = fz_range(&r, 0, LT_FORMAT_COUNT + 1);
    int bpp = fmt < LT_FORMAT_COUNT ? lt_format_bpp((lt_format)fmt) : 4;
    int stride = w * bpp + fz_range(&r, 0, 9);
    int max_out = fz_range(&r, 0, MAX_OUT), s, rc_c, k;
    size_t bytes = (size_t)stride * (size_t)(h - 1) + (size_t)w * (size_t)bpp;
    uint8_t *pix;
    result res_c, res;

    lt_extract_config_init(&cfg, w, h);
    k = fz_u8(&r);
    if (k & 1)
        cfg.saturation_threshold = fz_double(&r, 0, 1);
    if (k & 2) {
        cfg.morph_size = fz_int(&r, 1, 9);
        /* A huge element is valid (it acts as the whole image) but costs
         * time; keep the values that test the checks. */
        if (cfg.morph_size > 200)
            cfg.morph_size = cfg.morph_size % 200;
    }
    if (k & 4) {
        cfg.morph_count = fz_int(&r, 0, 3);
        if (cfg.morph_count > 4)
            cfg.morph_count %= 5;
    }
    if (k & 8) {
        cfg.min_width = fz_int(&r, 0, w);
        cfg.max_width = fz_int(&r, 0, w);
        cfg.min_height = fz_int(&r, 0, h);
        cfg.max_height = fz_int(&r, 0, h);
    }
    if (k & 16)
        cfg.max_detections = fz_int(&r, 1, 80);
    if (k & 32) {
        /* A configured size other than the frame's: MISMATCH, or an
         * invalid size.  Never a huge valid one (it would allocate GBs). */
        int v = fz_int(&r, 1, 80);

        if (v > 65536 || v < 1)
            cfg.width = v;
        else
            cfg.height = v % 80 + 1;
    }

    pix = malloc(bytes);
    if (!pix)
        return 0;
    fz_fill(&r, pix, bytes);
    lt_image_init(&img, pix, stride, w, h, (lt_format)fmt);
    res_c.stages = malloc((size_t)w * (size_t)h * LT_STAGE_COUNT);
    res.stages = malloc((size_t)w * (size_t)h * LT_STAGE_COUNT);
    if (!res_c.stages || !res.stages)
        goto out;

    rc_c = run(LT_SIMD_C, &cfg, &img, max_out, &res_c);
    for (s = LT_SIMD_C + 1; rc_c == 0 && s < LT_SIMD_COUNT; s++) {
        if (!lt_simd_available((lt_simd)s))
            continue;
        FZ_CHECK(run((lt_simd)s, &cfg, &img, max_out, &res) == 0, "new %s",
                 lt_simd_name((lt_simd)s));
        FZ_CHECK(res.rc == res_c.rc && res.components == res_c.components,
                 "%s: %d detections of %d components, C %d of %d",
                 lt_simd_name((lt_simd)s), res.rc, res.components, res_c.rc,
                 res_c.components);
        if (res.rc < 0)
            continue;
        FZ_CHECK(memcmp(res.blobs, res_c.blobs,
                        (size_t)res.rc * sizeof res.blobs[0]) == 0,
                 "%s: detections differ from C", lt_simd_name((lt_simd)s));
        FZ_CHECK(memcmp(res.stages, res_c.stages,
                        (size_t)w * (size_t)h * LT_STAGE_COUNT) == 0,
                 "%s: stage images differ from C", lt_simd_name((lt_simd)s));
    }
out:
    free(res_c.stages);
    free(res.stages);
    free(pix);
    return 0;
}
