/* libtrack: decoding of single-stage detectors' output tensors (YOLOv5 and
 * YOLOv8 layouts, lt-detect.h): the layout from the shape, the class list,
 * and the rows that pass the confidence threshold, the most confident kept
 * when there are more than the caller has room for. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lt-private.h"

/* A box side or centre coordinate beyond this is not a detection. */
#define MAX_COORD 1e6f

const char *
lt_layout_name(lt_layout layout)
{
    switch (layout) {
    case LT_LAYOUT_AUTO: return "auto";
    case LT_LAYOUT_YOLOV5: return "yolov5";
    case LT_LAYOUT_YOLOV8: return "yolov8";
    default: return NULL;
    }
}

void
lt_decode_config_init(lt_decode_config *cfg)
{
    if (!cfg)
        return;
    memset(cfg, 0, sizeof *cfg);
    cfg->layout = LT_LAYOUT_AUTO;
    cfg->confidence = 0.25f;
}

static bool
is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' ||
           c == '\r';
}

int
lt_decode_parse_classes(lt_decode_config *cfg, const char *text)
{
    int ids[LT_DETECT_MAX_CLASSES];
    int n = 0, entry = 0;
    size_t i = 0;

    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_decode_parse_classes: cfg is NULL");
    if (!text)
        return lt_fail(LT_ERROR_NULL, "lt_decode_parse_classes: text is "
                       "NULL");
    while (is_blank(text[i]))
        i++;
    if (text[i] == '\0') {
        cfg->n_classes = 0;
        return LT_OK;
    }
    /* Entries are what lies between commas, blanks around them dropped. */
    for (i = 0;; i++) {
        size_t start, end, k;
        int64_t v = 0;

        entry++;
        while (is_blank(text[i]))
            i++;
        start = i;
        while (text[i] != '\0' && text[i] != ',')
            i++;
        end = i;
        while (end > start && is_blank(text[end - 1]))
            end--;
        if (end == start)
            return lt_fail(LT_ERROR_PARSE, "lt_decode_parse_classes: entry "
                           "%d of \"%s\" is empty", entry, text);
        for (k = start; k < end; k++) {
            if (text[k] < '0' || text[k] > '9')
                return lt_fail(LT_ERROR_PARSE, "lt_decode_parse_classes: "
                               "\"%.*s\" is not a class id (an integer >= 0)",
                               (int)(end - start), text + start);
            if (v <= INT_MAX)
                v = v * 10 + (text[k] - '0');
        }
        if (v > INT_MAX)
            return lt_fail(LT_ERROR_PARSE, "lt_decode_parse_classes: class "
                           "id \"%.*s\" is above %d", (int)(end - start),
                           text + start, INT_MAX);
        if (n == LT_DETECT_MAX_CLASSES)
            return lt_fail(LT_ERROR_RANGE, "lt_decode_parse_classes: \"%s\" "
                           "has more than %d class ids", text,
                           LT_DETECT_MAX_CLASSES);
        ids[n++] = (int)v;
        if (text[i] == '\0')
            break;
    }
    memcpy(cfg->classes, ids, (size_t)n * sizeof ids[0]);
    cfg->n_classes = n;
    return LT_OK;
}

/* "[1, 84, 8400]" into buf. */
static void
shape_text(const int *dims, int ndims, char *buf, size_t size)
{
    size_t len = 0;
    int shown = ndims < 0 ? 0 : ndims > 8 ? 8 : ndims;

    len += (size_t)snprintf(buf, size, "[");
    for (int i = 0; i < shown && len < size; i++)
        len += (size_t)snprintf(buf + len, size - len, "%s%d", i ? ", " : "",
                                dims[i]);
    if (len < size)
        snprintf(buf + len, size - len, "%s]", ndims > shown ? ", ..." : "");
}

/* How one tensor is read: value k of row i is at
 * data[i * row_step + k * value_step]. */
typedef struct {
    lt_layout layout;
    int rows, n_classes;
    size_t row_step, value_step;
} tensor_shape;

/* The layout of a tensor of these dims (want, or guessed for
 * LT_LAYOUT_AUTO), named fn in errors. */
static int
resolve_shape(const char *fn, const int *dims, int ndims, lt_layout want,
              tensor_shape *ts)
{
    char shape[96];
    bool fits5, fits8;
    int a, b;

    if (!dims)
        return lt_fail(LT_ERROR_NULL, "%s: dims is NULL", fn);
    if (want != LT_LAYOUT_AUTO && want != LT_LAYOUT_YOLOV5 &&
        want != LT_LAYOUT_YOLOV8)
        return lt_fail(LT_ERROR_RANGE, "%s: layout %d is not an lt_layout",
                       fn, (int)want);
    shape_text(dims, ndims, shape, sizeof shape);
    if (ndims == 3 && dims[0] == 1) {
        a = dims[1];
        b = dims[2];
    } else if (ndims == 2) {
        a = dims[0];
        b = dims[1];
    } else {
        return lt_fail(LT_ERROR_FORMAT, "%s: output shape %s is neither "
                       "YOLOv5's [1, N, 5 + C] nor YOLOv8's [1, 4 + C, N]",
                       fn, shape);
    }
    /* At least one class; N >= 1. */
    fits5 = a >= 1 && b >= 6;
    fits8 = a >= 5 && b >= 1;
    if (want == LT_LAYOUT_AUTO) {
        if (fits5 && fits8)
            want = a < b ? LT_LAYOUT_YOLOV8 : LT_LAYOUT_YOLOV5;
        else if (fits5 || fits8)
            want = fits5 ? LT_LAYOUT_YOLOV5 : LT_LAYOUT_YOLOV8;
        else
            return lt_fail(LT_ERROR_FORMAT, "%s: output shape %s is neither "
                           "YOLOv5's [1, N, 5 + C] nor YOLOv8's "
                           "[1, 4 + C, N]", fn, shape);
    } else if (want == LT_LAYOUT_YOLOV5 && !fits5) {
        return lt_fail(LT_ERROR_FORMAT, "%s: output shape %s is not YOLOv5's "
                       "[1, N, 5 + C] with C >= 1", fn, shape);
    } else if (want == LT_LAYOUT_YOLOV8 && !fits8) {
        return lt_fail(LT_ERROR_FORMAT, "%s: output shape %s is not YOLOv8's "
                       "[1, 4 + C, N] with C >= 1", fn, shape);
    }
    ts->layout = want;
    if (want == LT_LAYOUT_YOLOV5) {
        ts->rows = a;
        ts->n_classes = b - 5;
        ts->row_step = (size_t)b;
        ts->value_step = 1;
    } else {
        ts->rows = b;
        ts->n_classes = a - 4;
        ts->row_step = 1;
        ts->value_step = (size_t)b;
    }
    return LT_OK;
}

int
lt_detect_guess_layout(const int *dims, int ndims, lt_layout *layout,
                       int *n_classes)
{
    tensor_shape ts = { 0 };
    int ret = resolve_shape(__func__, dims, ndims, LT_LAYOUT_AUTO, &ts);

    if (ret < 0)
        return ret;
    if (layout)
        *layout = ts.layout;
    if (n_classes)
        *n_classes = ts.n_classes;
    return LT_OK;
}

/* Rows are decoded a block at a time, class by class within the block:
 * in the YOLOv8 layout a class's scores lie along the rows, and a block
 * of either layout stays in the cache while its classes are read. */
#define ROW_BLOCK 64

/* Rows [i0, i0 + n) that pass (finite, a sane box, and the best class
 * among cfg's at the threshold or above, the lower id at a tie), in row
 * order into d; returns how many. */
static int
decode_block(const float *data, const tensor_shape *ts, int i0, int n,
             const lt_decode_config *cfg, lt_detection *d)
{
    float obj[ROW_BLOCK], best[ROW_BLOCK];
    int cls[ROW_BLOCK];
    bool ok[ROW_BLOCK];
    size_t step = ts->value_step, rs = ts->row_step;
    const float *base = data + (size_t)i0 * rs;
    int first = ts->layout == LT_LAYOUT_YOLOV5 ? 5 : 4;
    int count = cfg->n_classes ? cfg->n_classes : ts->n_classes, m = 0;

    for (int k = 0; k < n; k++) {
        const float *p = base + (size_t)k * rs;
        float cx = p[0], cy = p[step], w = p[2 * step], h = p[3 * step];

        obj[k] = ts->layout == LT_LAYOUT_YOLOV5 ? p[4 * step] : 1.0f;
        best[k] = 0;
        cls[k] = -1;
        ok[k] = isfinite(cx) && isfinite(cy) && isfinite(w) && isfinite(h) &&
                isfinite(obj[k]) && w > 0 && h > 0 && w <= MAX_COORD &&
                h <= MAX_COORD && fabsf(cx) <= MAX_COORD &&
                fabsf(cy) <= MAX_COORD;
    }
    for (int j = 0; j < count; j++) {
        int c = cfg->n_classes ? cfg->classes[j] : j;
        const float *s = base + (size_t)(first + c) * step;

        for (int k = 0; k < n; k++) {
            float conf;

            if (!ok[k])
                continue;
            conf = obj[k] * s[(size_t)k * rs];
            if (!isfinite(conf))
                ok[k] = false;
            else if (cls[k] < 0 || conf > best[k] ||
                     (conf == best[k] && c < cls[k])) {
                cls[k] = c;
                best[k] = conf;
            }
        }
    }
    for (int k = 0; k < n; k++) {
        const float *p = base + (size_t)k * rs;
        float cx = p[0], cy = p[step], w = p[2 * step], h = p[3 * step];

        if (!ok[k] || cls[k] < 0 || !(best[k] >= cfg->confidence))
            continue;
        d[m].x = cx - w / 2;
        d[m].y = cy - h / 2;
        d[m].width = w;
        d[m].height = h;
        d[m].confidence = best[k];
        d[m].class_id = cls[k];
        m++;
    }
    return m;
}

/* A min-heap of detections on confidence, for the max_out most confident. */
static void
heap_down(lt_detection *h, int n, int i)
{
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        lt_detection t;

        if (l < n && h[l].confidence < h[m].confidence)
            m = l;
        if (r < n && h[r].confidence < h[m].confidence)
            m = r;
        if (m == i)
            return;
        t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
}

int
lt_detect_decode(const float *data, const int *dims, int ndims,
                 const lt_decode_config *cfg, lt_detection *out, int max_out)
{
    tensor_shape ts;
    lt_detection block[ROW_BLOCK];
    float t;
    int ret, n = 0, greater = 0, ties;
    bool heaped = false;

    if (!data)
        return lt_fail(LT_ERROR_NULL, "lt_detect_decode: data is NULL");
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_detect_decode: cfg is NULL");
    if (max_out < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_decode: max_out %d is "
                       "negative", max_out);
    if (!out && max_out > 0)
        return lt_fail(LT_ERROR_NULL, "lt_detect_decode: out is NULL");
    if (!(cfg->confidence >= 0 && cfg->confidence <= 1))
        return lt_fail(LT_ERROR_RANGE, "lt_detect_decode: confidence %g is "
                       "outside [0, 1]", (double)cfg->confidence);
    if (cfg->n_classes < 0 || cfg->n_classes > LT_DETECT_MAX_CLASSES)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_decode: n_classes %d is "
                       "outside 0..%d", cfg->n_classes,
                       LT_DETECT_MAX_CLASSES);
    ret = resolve_shape(__func__, dims, ndims, cfg->layout, &ts);
    if (ret < 0)
        return ret;
    for (int j = 0; j < cfg->n_classes; j++)
        if (cfg->classes[j] < 0 || cfg->classes[j] >= ts.n_classes)
            return lt_fail(LT_ERROR_RANGE, "lt_detect_decode: class %d is "
                           "not among the model's %d (0..%d)",
                           cfg->classes[j], ts.n_classes, ts.n_classes - 1);
    if (max_out == 0)
        return 0;

    for (int i0 = 0; i0 < ts.rows; i0 += ROW_BLOCK) {
        int m = decode_block(data, &ts, i0, ts.rows - i0 < ROW_BLOCK ?
                             ts.rows - i0 : ROW_BLOCK, cfg, block);

        for (int k = 0; k < m; k++) {
            if (n < max_out) {
                out[n++] = block[k];
                continue;
            }
            if (!heaped) {
                for (int h = n / 2 - 1; h >= 0; h--)
                    heap_down(out, n, h);
                heaped = true;
            }
            if (block[k].confidence > out[0].confidence) {
                out[0] = block[k];
                heap_down(out, n, 0);
            }
        }
    }
    if (!heaped)
        return n;

    /* More rows passed than max_out.  Every row more confident than the
     * heap's least, t, is in the heap; of those at t, the earliest rows
     * fill what is left.  A second pass writes them in row order. */
    t = out[0].confidence;
    for (int k = 0; k < n; k++)
        greater += out[k].confidence > t;
    ties = max_out - greater;
    n = 0;
    for (int i0 = 0; i0 < ts.rows && n < max_out; i0 += ROW_BLOCK) {
        int m = decode_block(data, &ts, i0, ts.rows - i0 < ROW_BLOCK ?
                             ts.rows - i0 : ROW_BLOCK, cfg, block);

        for (int k = 0; k < m && n < max_out; k++)
            if (block[k].confidence > t ||
                (block[k].confidence == t && ties-- > 0))
                out[n++] = block[k];
    }
    return n;
}
