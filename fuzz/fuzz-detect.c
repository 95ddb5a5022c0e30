/* libFuzzer target: lt-detect.h and lt-roi.h.  The input up to its first
 * NUL byte is a region of interest, parsed, written back and parsed again
 * (same region, same text, the warnings pointing into the text).  The
 * input after the NUL (all of it if there is none) drives the detector's
 * half: a tensor of random shape, values (NaN, infinities, huge boxes) and
 * settings, decoded and checked against a reference decoder written here;
 * greedy NMS on what came out or on random boxes, checked against its
 * definition (kept boxes pairwise within the thresholds, in confidence
 * order, every dropped box covered by a kept one); a letterbox and boxes
 * mapped through it (finite, inside the tile); and a tiling (inside the
 * frame, covering it, overlapping enough, as few as the greedy count). */
#include <limits.h>
#include <stdbool.h>

#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_TEXT 4096
#define MAX_FLOATS 4096
#define MAX_DETS 256

/* ---- regions of interest ---- */

typedef struct {
    const char *text;
    size_t len;
    int calls;
} warn_state;

static void on_warn(const char *entry, size_t len, const char *why,
                    void *user)
{
    warn_state *w = user;

    FZ_CHECK(entry >= w->text && entry + len <= w->text + w->len,
             "warned entry outside the text");
    FZ_CHECK(len > 0 && memchr(entry, ';', len) == NULL,
             "warned entry of %zu bytes holds a ';' or is empty", len);
    FZ_CHECK(why && why[0], "no reason");
    w->calls++;
}

static void fuzz_roi(const char *text, size_t len, fz_reader *r)
{
    static char out[MAX_TEXT * 8], again[MAX_TEXT * 8];
    warn_state w = { text, len, 0 };
    lt_roi *roi = NULL, *back = NULL;
    int n, flen;

    FZ_CHECK(lt_roi_new(&roi) == LT_OK && lt_roi_new(&back) == LT_OK,
             "lt_roi_new");
    n = lt_roi_parse(roi, text, on_warn, &w);
    FZ_CHECK(n >= 0 && n <= LT_ROI_MAX_POLYGONS && n == lt_roi_count(roi),
             "parse gave %d, count %d", n, lt_roi_count(roi));
    flen = lt_roi_format(roi, NULL, 0);
    FZ_CHECK(flen >= 0 && (size_t)flen < sizeof out, "format needs %d",
             flen);
    FZ_CHECK(lt_roi_format(roi, out, sizeof out) == flen &&
                 strlen(out) == (size_t)flen, "format wrote another length");
    FZ_CHECK((n == 0) == (flen == 0), "%d polygons in %d bytes", n, flen);

    w.text = out;
    w.len = (size_t)flen;
    w.calls = 0;
    FZ_CHECK(lt_roi_parse(back, out, on_warn, &w) == n && w.calls == 0,
             "\"%s\" read back as %d polygons with %d warnings",
             out, lt_roi_count(back), w.calls);
    FZ_CHECK(lt_roi_format(back, again, sizeof again) == flen &&
                 strcmp(out, again) == 0, "\"%s\" written back as \"%s\"",
             out, again);
    /* A truncated write is the text's start. */
    if (flen > 0) {
        size_t cut = (size_t)fz_range(r, 1, flen);

        memset(again, 'Z', cut + 1);
        FZ_CHECK(lt_roi_format(roi, again, cut) == flen &&
                     strlen(again) == cut - 1 &&
                     memcmp(again, out, cut - 1) == 0,
                 "truncated at %zu", cut);
    }
    for (int i = 0; i < 16; i++) {
        double x = fz_double(r, -50, 1100), y = fz_double(r, -50, 1100);
        int in = lt_roi_contains(roi, x, y);

        FZ_CHECK(in == 0 || in == 1, "contains gave %d", in);
        FZ_CHECK(lt_roi_contains(back, x, y) == in, "(%g,%g) differs after "
                 "the round trip of \"%s\"", x, y, out);
        if (n == 0)
            FZ_CHECK(in == 1, "the empty region leaves out (%g,%g)", x, y);
    }
    lt_roi_free(roi);
    lt_roi_free(back);
}

/* ---- decoding ---- */

/* Mostly ordinary values of a detector's output, sometimes anything. */
static float fz_value(fz_reader *r, float hi)
{
    uint8_t sel = fz_u8(r);
    float f;
    uint32_t bits;

    switch (sel & 7) {
    case 0:
        bits = fz_u32(r);
        memcpy(&f, &bits, sizeof f);
        return f;
    case 1:
        return (sel & 8) ? NAN : (sel & 16) ? INFINITY : -INFINITY;
    case 2:
        return (float)fz_range(r, -4, 4) * 1e6f;
    case 3:
        return (float)fz_range(r, 0, 16) / 16;
    default:
        return (float)fz_range(r, 0, 65535) / 65535 * hi;
    }
}

typedef struct {
    lt_detection d;
    int row;
} ref_det;

/* The reference: row by row as lt-detect.h says. */
static int ref_decode(const float *t, int rows, int classes, lt_layout layout,
                      const lt_decode_config *cfg, ref_det *out)
{
    int n = 0;

    for (int i = 0; i < rows; i++) {
        int per = layout == LT_LAYOUT_YOLOV5 ? 5 + classes : 4 + classes;
#define V(k) (layout == LT_LAYOUT_YOLOV5 ? t[i * per + (k)] : t[(k) * rows + i])
        float cx = V(0), cy = V(1), w = V(2), h = V(3), obj = 1;
        int first = 4, best = -1;
        float best_conf = 0;
        bool bad = false;

        if (layout == LT_LAYOUT_YOLOV5) {
            obj = V(4);
            first = 5;
        }
        if (!isfinite(cx) || !isfinite(cy) || !isfinite(w) || !isfinite(h) ||
            !isfinite(obj) || !(w > 0) || !(h > 0) || w > 1e6f ||
            h > 1e6f || fabsf(cx) > 1e6f || fabsf(cy) > 1e6f)
            continue;
        for (int c = 0; c < classes && !bad; c++) {
            bool considered = cfg->n_classes == 0;
            float conf;

            for (int j = 0; j < cfg->n_classes; j++)
                considered |= cfg->classes[j] == c;
            if (!considered)
                continue;
            conf = obj * V(first + c);
            if (!isfinite(conf))
                bad = true;
            else if (best < 0 || conf > best_conf)
                best = c, best_conf = conf;
        }
#undef V
        if (bad || best < 0 || !(best_conf >= cfg->confidence))
            continue;
        out[n].d = (lt_detection){ cx - w / 2, cy - h / 2, w, h, best_conf,
                                   best };
        out[n].row = i;
        n++;
    }
    return n;
}

static int fuzz_decode(fz_reader *r, lt_detection *out)
{
    static float t[MAX_FLOATS];
    static ref_det ref[MAX_FLOATS];
    lt_decode_config cfg;
    int dims[5], ndims, max_out, ret, rows = 0, classes = 0, want, kept;
    int64_t count = 1;
    lt_layout layout = LT_LAYOUT_AUTO;
    uint8_t shape = fz_u8(r);

    /* Mostly a shape of either layout, with or without the batch. */
    if ((shape & 3) != 0) {
        int a = fz_range(r, 1, 64), b = fz_range(r, 1, 12);

        ndims = 0;
        if (shape & 4)
            dims[ndims++] = 1;
        dims[ndims++] = (shape & 3) == 1 ? a : b;
        dims[ndims++] = (shape & 3) == 1 ? b : a;
    } else {
        ndims = fz_range(r, 0, 5);
        for (int i = 0; i < ndims; i++)
            dims[i] = fz_int(r, 0, 40);
    }
    for (int i = 0; i < ndims && count <= MAX_FLOATS; i++)
        count *= dims[i] > 0 ? dims[i] : 1;
    if (count > MAX_FLOATS)
        return 0;
    for (int64_t i = 0; i < count; i++)
        t[i] = fz_value(r, 700);

    lt_decode_config_init(&cfg);
    cfg.layout = (lt_layout)fz_range(r, 0, 3);
    if (fz_u8(r) & 1)
        cfg.confidence = (float)fz_double(r, -0.1, 1.1);
    cfg.n_classes = fz_range(r, 0, 4);
    for (int j = 0; j < cfg.n_classes; j++)
        cfg.classes[j] = fz_int(r, 0, 9);
    max_out = fz_int(r, 0, MAX_DETS);
    if (max_out > MAX_DETS)
        max_out = MAX_DETS;

    ret = lt_detect_decode(t, dims, ndims, &cfg, out, max_out);
    if (ret < 0) {
        FZ_CHECK(lt_last_error()[0] != '\0', "error %d without a message",
                 ret);
        return 0;
    }
    FZ_CHECK(ret <= max_out, "%d detections for %d slots", ret, max_out);
    if (cfg.layout == LT_LAYOUT_AUTO)
        FZ_CHECK(lt_detect_guess_layout(dims, ndims, &layout, &classes) ==
                     LT_OK, "decoded a shape it cannot guess");
    else
        layout = cfg.layout;
    {
        int a = ndims == 3 ? dims[1] : dims[0], b = ndims == 3 ? dims[2] : dims[1];

        rows = layout == LT_LAYOUT_YOLOV5 ? a : b;
        classes = layout == LT_LAYOUT_YOLOV5 ? b - 5 : a - 4;
    }
    want = ref_decode(t, rows, classes, layout, &cfg, ref);
    kept = want < max_out ? want : max_out;
    FZ_CHECK(ret == kept, "%d detections, the reference %d of %d", ret, kept,
             want);
    /* The kept ones: the most confident, earlier rows first at a tie, then
     * in row order.  A stable selection by confidence, then by row. */
    for (int i = 1; i < want; i++) {
        ref_det x = ref[i];
        int j = i;

        for (; j > 0 && ref[j - 1].d.confidence < x.d.confidence; j--)
            ref[j] = ref[j - 1];
        ref[j] = x;
    }
    for (int i = 1; i < kept; i++) {
        ref_det x = ref[i];
        int j = i;

        for (; j > 0 && ref[j - 1].row > x.row; j--)
            ref[j] = ref[j - 1];
        ref[j] = x;
    }
    for (int i = 0; i < kept; i++)
        FZ_CHECK(memcmp(&out[i], &ref[i].d, sizeof out[i]) == 0,
                 "detection %d: (%g,%g %gx%g %g class %d), the reference "
                 "row %d (%g,%g %gx%g %g class %d)", i, (double)out[i].x,
                 (double)out[i].y, (double)out[i].width,
                 (double)out[i].height, (double)out[i].confidence,
                 out[i].class_id, ref[i].row, (double)ref[i].d.x,
                 (double)ref[i].d.y, (double)ref[i].d.width,
                 (double)ref[i].d.height, (double)ref[i].d.confidence,
                 ref[i].d.class_id);
    return ret;
}

/* ---- NMS ---- */

static bool usable(const lt_detection *d)
{
    return isfinite(d->x) && isfinite(d->y) && isfinite(d->width) &&
           isfinite(d->height) && isfinite(d->confidence) && d->width > 0 &&
           d->height > 0;
}

/* Intersection, and the tests of lt_detect_nms, as the header states
 * them (in doubles). */
static double inter_of(const lt_detection *a, const lt_detection *b)
{
    double x0 = fmax((double)a->x, (double)b->x);
    double y0 = fmax((double)a->y, (double)b->y);
    double x1 = fmin((double)a->x + (double)a->width,
                     (double)b->x + (double)b->width);
    double y1 = fmin((double)a->y + (double)a->height,
                     (double)b->y + (double)b->height);

    return x1 > x0 && y1 > y0 ? (x1 - x0) * (y1 - y0) : 0;
}

static bool covers(const lt_detection *k, const lt_detection *d, float iou,
                   float ios)
{
    double i = inter_of(k, d);
    double ak = (double)k->width * (double)k->height;
    double ad = (double)d->width * (double)d->height;

    if (i <= 0)
        return false;
    return i / (ak + ad - i) > (double)iou ||
           (ios < 1 && i / fmin(ak, ad) > (double)ios);
}

static void fuzz_nms(fz_reader *r, lt_detection *in, int n)
{
    static lt_detection d[MAX_DETS];
    float iou = (float)fz_double(r, 0, 1.2), ios = (float)fz_double(r, 0, 1.2);
    int kept, nusable = 0;

    if (fz_u8(r) & 1) {
        n = fz_range(r, 0, 64);
        for (int i = 0; i < n; i++)
            in[i] = (lt_detection){ fz_value(r, 100), fz_value(r, 100),
                                    fz_value(r, 40), fz_value(r, 40),
                                    fz_value(r, 1), i };
    }
    memcpy(d, in, (size_t)n * sizeof *d);
    kept = lt_detect_nms(d, n, iou, ios);
    if (!(iou >= 0) || !(ios >= 0)) {
        FZ_CHECK(kept == LT_ERROR_RANGE, "thresholds %g %g gave %d",
                 (double)iou, (double)ios, kept);
        return;
    }
    for (int i = 0; i < n; i++)
        nusable += usable(&in[i]);
    FZ_CHECK(kept >= 0 && kept <= nusable, "%d kept of %d usable", kept,
             nusable);
    for (int i = 0; i < kept; i++) {
        bool found = false;

        FZ_CHECK(usable(&d[i]), "kept box %d unusable", i);
        FZ_CHECK(i == 0 || d[i - 1].confidence >= d[i].confidence,
                 "kept boxes out of confidence order at %d", i);
        for (int j = 0; j < i; j++) {
            FZ_CHECK(lt_detection_iou(&d[i], &d[j]) <= iou,
                     "kept boxes %d and %d: IoU %g > %g", j, i,
                     (double)lt_detection_iou(&d[i], &d[j]), (double)iou);
            FZ_CHECK(!covers(&d[j], &d[i], iou, ios), "kept box %d covers "
                     "kept box %d", j, i);
        }
        for (int j = 0; j < n && !found; j++)
            found = memcmp(&in[j], &d[i], sizeof d[i]) == 0;
        FZ_CHECK(found, "kept box %d is not an input", i);
    }
    /* Each usable box dropped is covered by a kept one at least as
     * confident. */
    for (int j = 0; j < n; j++) {
        bool kept_it = false, covered = false;

        if (!usable(&in[j]))
            continue;
        for (int i = 0; i < kept && !kept_it; i++)
            kept_it = memcmp(&in[j], &d[i], sizeof d[i]) == 0;
        for (int i = 0; i < kept && !kept_it && !covered; i++)
            covered = d[i].confidence >= in[j].confidence &&
                      covers(&d[i], &in[j], iou, ios);
        FZ_CHECK(kept_it || covered, "input %d dropped but covered by none",
                 j);
    }
}

/* ---- letterbox, map, tiles ---- */

static void fuzz_map(fz_reader *r)
{
    static lt_detection d[MAX_DETS];
    lt_rect tile = { fz_int(r, 0, 5000), fz_int(r, 0, 5000),
                     fz_int(r, 1, 5000), fz_int(r, 1, 5000) };
    int nw = fz_int(r, 1, 2048), nh = fz_int(r, 1, 2048), n, kept;
    lt_letterbox lb;

    if (lt_letterbox_fit(&tile, nw, nh, fz_u8(r) & 1, &lb) != LT_OK)
        return;
    FZ_CHECK(lb.scaled_width >= 1 && lb.scaled_height >= 1 &&
                 lb.pad_x >= 0 && lb.pad_y >= 0 &&
                 lb.pad_x + lb.scaled_width <= nw &&
                 lb.pad_y + lb.scaled_height <= nh && lb.scale > 0,
             "tile %dx%d in %dx%d: %dx%d at (%d,%d)", tile.width,
             tile.height, nw, nh, lb.scaled_width, lb.scaled_height,
             lb.pad_x, lb.pad_y);
    FZ_CHECK(lb.scaled_width == nw || lb.scaled_height == nh ||
                 lb.scale == 1, "neither side fills the input");
    n = fz_range(r, 0, 64);
    for (int i = 0; i < n; i++)
        d[i] = (lt_detection){ fz_value(r, (float)nw), fz_value(r, (float)nh),
                               fz_value(r, (float)nw), fz_value(r, (float)nh),
                               0.5f, i };
    kept = lt_detect_map(d, n, &lb);
    FZ_CHECK(kept >= 0 && kept <= n, "map kept %d of %d", kept, n);
    for (int i = 0; i < kept; i++) {
        FZ_CHECK(isfinite(d[i].x) && isfinite(d[i].y) &&
                     d[i].width > 0 && d[i].height > 0,
                 "mapped box %d not finite or empty", i);
        FZ_CHECK(d[i].x >= tile.x && d[i].y >= tile.y &&
                     (double)d[i].x + (double)d[i].width <=
                         (double)tile.x + tile.width &&
                     (double)d[i].y + (double)d[i].height <=
                         (double)tile.y + tile.height,
                 "mapped box %d (%g,%g %gx%g) outside the tile %dx%d at "
                 "(%d,%d)", i, (double)d[i].x, (double)d[i].y,
                 (double)d[i].width, (double)d[i].height, tile.width,
                 tile.height, tile.x, tile.y);
        FZ_CHECK(i == 0 || d[i].class_id > d[i - 1].class_id,
                 "map changed the order");
    }
}

static int greedy_count(int len, int t, int overlap)
{
    int64_t start = 0;
    int n = 1;

    while (start + t < len) {
        start += t - overlap;
        n++;
    }
    return n;
}

static void fuzz_tiles(fz_reader *r)
{
    static lt_rect t[4096];
    int fw = fz_int(r, 1, 5000), fh = fz_int(r, 1, 5000);
    int tw = fz_int(r, 1, 2048), th = fz_int(r, 1, 2048);
    int overlap = fz_int(r, 0, 600), n, nx, ny;

    n = lt_detect_tiles(fw, fh, tw, th, overlap, NULL, 0);
    if (n < 0)
        return;
    if (n > 4096)
        return;
    nx = greedy_count(fw, tw, overlap);
    ny = greedy_count(fh, th, overlap);
    FZ_CHECK(n == nx * ny, "%dx%d in %dx%d, overlap %d: %d tiles, greedy "
             "%d x %d", fw, fh, tw, th, overlap, n, nx, ny);
    FZ_CHECK(lt_detect_tiles(fw, fh, tw, th, overlap, t, n) == n,
             "count changed");
    for (int k = 0; k < n; k++) {
        int ix = k % nx, iy = k / nx;

        FZ_CHECK(t[k].x >= 0 && t[k].y >= 0 && t[k].width >= 1 &&
                     t[k].height >= 1 && t[k].width <= tw &&
                     t[k].height <= th && t[k].x + t[k].width <= fw &&
                     t[k].y + t[k].height <= fh,
                 "tile %d outside the frame", k);
        FZ_CHECK(ix > 0 || t[k].x == 0, "row %d does not start at 0", iy);
        FZ_CHECK(iy > 0 || t[k].y == 0, "column %d does not start at 0", ix);
        FZ_CHECK(ix < nx - 1 || t[k].x + t[k].width == fw,
                 "row %d does not end at the edge", iy);
        FZ_CHECK(iy < ny - 1 || t[k].y + t[k].height == fh,
                 "column %d does not end at the edge", ix);
        if (ix > 0)
            FZ_CHECK(t[k - 1].x + t[k - 1].width - t[k].x >= overlap &&
                         t[k].x > t[k - 1].x, "tiles %d and %d overlap by "
                     "%d < %d", k - 1, k, t[k - 1].x + t[k - 1].width - t[k].x,
                     overlap);
        if (iy > 0)
            FZ_CHECK(t[k - nx].y + t[k - nx].height - t[k].y >= overlap &&
                         t[k].y > t[k - nx].y, "tiles %d and %d overlap by "
                     "%d < %d", k - nx, k,
                     t[k - nx].y + t[k - nx].height - t[k].y, overlap);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char text[MAX_TEXT + 1];
    static lt_detection dets[MAX_DETS];
    const uint8_t *nul = memchr(data, 0, size);
    size_t whole = nul ? (size_t)(nul - data) : size;
    size_t len = whole < MAX_TEXT ? whole : MAX_TEXT;
    fz_reader r;
    int n;

    memcpy(text, data, len);
    text[len] = '\0';
    r.p = nul ? nul + 1 : data;
    r.left = nul ? size - whole - 1 : size;
    fuzz_roi(text, len, &r);

    n = fuzz_decode(&r, dets);
    fuzz_nms(&r, dets, n);
    fuzz_map(&r);
    fuzz_tiles(&r);
    return 0;
}
