/* Tests of lt-detect.h: layouts told apart by shape (and the error naming
 * an unknown one), decoding of hand-built YOLOv5 and YOLOv8 tensors with
 * and without the batch dimension (class filters, the threshold boundary,
 * rows dropped, the most confident kept), the class list, IoU, greedy NMS
 * at its exact boundaries, the letterbox and its inverse, and tilings
 * checked against a brute force. */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"

/* ---- layouts ---- */

static void
expect_layout(const int *dims, int ndims, lt_layout layout, int classes)
{
    lt_layout l = LT_LAYOUT_AUTO;
    int c = -1;

    assert_int_equal(lt_detect_guess_layout(dims, ndims, &l, &c), LT_OK);
    assert_int_equal(l, layout);
    assert_int_equal(c, classes);
}

static void
expect_unknown(const int *dims, int ndims, const char *shape)
{
    lt_layout l = LT_LAYOUT_YOLOV5;
    int c = -7;

    assert_int_equal(lt_detect_guess_layout(dims, ndims, &l, &c),
                     LT_ERROR_FORMAT);
    assert_non_null(strstr(lt_last_error(), shape));
    assert_non_null(strstr(lt_last_error(), "lt_detect_guess_layout"));
    /* Nothing written on failure. */
    assert_int_equal(l, LT_LAYOUT_YOLOV5);
    assert_int_equal(c, -7);
}

static void
test_layout(void **state)
{
    (void)state;
    expect_layout((const int[]){ 1, 84, 8400 }, 3, LT_LAYOUT_YOLOV8, 80);
    expect_layout((const int[]){ 84, 8400 }, 2, LT_LAYOUT_YOLOV8, 80);
    expect_layout((const int[]){ 1, 25200, 85 }, 3, LT_LAYOUT_YOLOV5, 80);
    expect_layout((const int[]){ 25200, 85 }, 2, LT_LAYOUT_YOLOV5, 80);
    expect_layout((const int[]){ 1, 5, 2100 }, 3, LT_LAYOUT_YOLOV8, 1);
    expect_layout((const int[]){ 1, 2100, 6 }, 3, LT_LAYOUT_YOLOV5, 1);
    /* Fits both, equal sides: YOLOv5. */
    expect_layout((const int[]){ 1, 6, 6 }, 3, LT_LAYOUT_YOLOV5, 1);
    /* Fits both, the smaller first: YOLOv8. */
    expect_layout((const int[]){ 1, 6, 7 }, 3, LT_LAYOUT_YOLOV8, 2);
    /* Fits one only. */
    expect_layout((const int[]){ 1, 5, 3 }, 3, LT_LAYOUT_YOLOV8, 1);
    expect_layout((const int[]){ 1, 4, 100 }, 3, LT_LAYOUT_YOLOV5, 95);
    expect_layout((const int[]){ 1, 1, 6 }, 3, LT_LAYOUT_YOLOV5, 1);
    /* [1, 6] is [N, 5 + C], not a batch. */
    expect_layout((const int[]){ 1, 6 }, 2, LT_LAYOUT_YOLOV5, 1);
    assert_int_equal(lt_detect_guess_layout((const int[]){ 1, 84, 8400 }, 3,
                                            NULL, NULL), LT_OK);

    expect_unknown((const int[]){ 2, 84, 8400 }, 3, "[2, 84, 8400]");
    expect_unknown((const int[]){ 1, 4, 5 }, 3, "[1, 4, 5]");
    expect_unknown((const int[]){ 1, 1, 84, 8400 }, 4, "[1, 1, 84, 8400]");
    expect_unknown((const int[]){ 8400 }, 1, "[8400]");
    expect_unknown((const int[]){ 0, 85 }, 2, "[0, 85]");
    expect_unknown((const int[]){ 85, -3 }, 2, "[85, -3]");
    expect_unknown((const int[]){ 1 }, 0, "[]");
    expect_unknown((const int[]){ 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 }, 10,
                   "[1, 2, 3, 4, 5, 6, 7, 8, ...]");
    assert_int_equal(lt_detect_guess_layout(NULL, 3, NULL, NULL),
                     LT_ERROR_NULL);

    assert_string_equal(lt_layout_name(LT_LAYOUT_AUTO), "auto");
    assert_string_equal(lt_layout_name(LT_LAYOUT_YOLOV5), "yolov5");
    assert_string_equal(lt_layout_name(LT_LAYOUT_YOLOV8), "yolov8");
    assert_null(lt_layout_name((lt_layout)3));
}

/* ---- decoding ---- */

#define ROWS 8
#define CLS 3

/* One candidate: cx, cy, w, h, objectness, class scores. */
typedef struct {
    float v[5 + CLS];
} cand;

/* The YOLOv5 tensor [ROWS, 5 + CLS] of rows, and its YOLOv8 twin
 * [4 + CLS, ROWS] with the objectness folded into the scores. */
static void
build(const cand *rows, float *v5, float *v8)
{
    for (int i = 0; i < ROWS; i++) {
        for (int k = 0; k < 5 + CLS; k++)
            v5[i * (5 + CLS) + k] = rows[i].v[k];
        for (int k = 0; k < 4; k++)
            v8[k * ROWS + i] = rows[i].v[k];
        for (int c = 0; c < CLS; c++)
            v8[(4 + c) * ROWS + i] = rows[i].v[4] * rows[i].v[5 + c];
    }
}

typedef struct {
    float x, y, w, h, conf;
    int cls;
} want_det;

static void
expect_dets(const lt_detection *d, int n, const want_det *want, int nwant)
{
    assert_int_equal(n, nwant);
    for (int i = 0; i < n; i++) {
        print_message("detection %d\n", i);
        assert_true(d[i].x == want[i].x);
        assert_true(d[i].y == want[i].y);
        assert_true(d[i].width == want[i].w);
        assert_true(d[i].height == want[i].h);
        assert_true(d[i].confidence == want[i].conf);
        assert_int_equal(d[i].class_id, want[i].cls);
    }
}

/* Decodes both layouts, with and without the batch dimension, auto and
 * forced, and expects the same detections from each. */
static void
expect_decode(const cand *rows, const lt_decode_config *cfg, int max_out,
              const want_det *want, int nwant)
{
    float v5[ROWS * (5 + CLS)], v8[ROWS * (5 + CLS)];
    lt_detection out[ROWS + 1];
    static const int d5[] = { 1, ROWS, 5 + CLS }, d8[] = { 1, 4 + CLS, ROWS };

    build(rows, v5, v8);
    for (int batch = 0; batch < 2; batch++) {
        for (int forced = 0; forced < 2; forced++) {
            lt_decode_config c = *cfg;
            int n;

            memset(out, 0x5a, sizeof out);
            c.layout = forced ? LT_LAYOUT_YOLOV5 : LT_LAYOUT_AUTO;
            n = lt_detect_decode(v5, d5 + !batch, 3 - !batch, &c, out,
                                 max_out);
            print_message("YOLOv5, batch %d, forced %d\n", batch, forced);
            expect_dets(out, n, want, nwant);
            /* Nothing past what was written. */
            assert_int_equal(((unsigned char *)&out[n])[0], 0x5a);

            memset(out, 0x5a, sizeof out);
            c.layout = forced ? LT_LAYOUT_YOLOV8 : LT_LAYOUT_AUTO;
            n = lt_detect_decode(v8, d8 + !batch, 3 - !batch, &c, out,
                                 max_out);
            print_message("YOLOv8, batch %d, forced %d\n", batch, forced);
            expect_dets(out, n, want, nwant);
            assert_int_equal(((unsigned char *)&out[n])[0], 0x5a);
        }
    }
}

/* Values exact in binary, and products that are too. */
static const cand basic[ROWS] = {
    { { 100, 50, 20, 10, 1.0f, 0.5f, 0.25f, 0.125f } },  /* class 0, 0.5 */
    { { 10, 10, 4, 4, 0.5f, 0.25f, 0.75f, 0.5f } },      /* class 1, 0.375 */
    { { 30, 40, 8, 6, 0.5f, 0.25f, 0.25f, 1.0f } },      /* class 2, 0.5 */
    { { 300, 200, 16, 12, 0.25f, 0.5f, 0.5f, 0.5f } },   /* tie 0, 0.125 */
    { { 5, 5, 2, 2, 0.0f, 1.0f, 1.0f, 1.0f } },          /* 0 */
    { { 64, 64, 32, 32, 1.0f, 0.0f, 0.0f, 0.875f } },    /* class 2, 0.875 */
    { { 7, 9, 2, 6, 1.0f, 0.25f, 0.0625f, 0.0f } },      /* class 0, 0.25 */
    { { 1, 1, 1, 1, 1.0f, 0.0f, 0.0f, 0.0f } },          /* 0 */
};

static void
test_decode_basic(void **state)
{
    lt_decode_config cfg;

    (void)state;
    lt_decode_config_init(&cfg);
    assert_int_equal(cfg.layout, LT_LAYOUT_AUTO);
    assert_true(cfg.confidence == 0.25f);
    assert_int_equal(cfg.n_classes, 0);

    /* 0.25 passes (>=), 0.125 does not. */
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.5f, 0 },
        { 8, 8, 4, 4, 0.375f, 1 },
        { 26, 37, 8, 6, 0.5f, 2 },
        { 48, 48, 32, 32, 0.875f, 2 },
        { 6, 6, 2, 6, 0.25f, 0 },
    }, 5);

    /* Just above 0.25: row 6 goes. */
    cfg.confidence = nextafterf(0.25f, 1);
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.5f, 0 },
        { 8, 8, 4, 4, 0.375f, 1 },
        { 26, 37, 8, 6, 0.5f, 2 },
        { 48, 48, 32, 32, 0.875f, 2 },
    }, 4);

    /* Threshold 0 keeps every row, the zeros too; ties go to the lower
     * class id. */
    cfg.confidence = 0;
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.5f, 0 },
        { 8, 8, 4, 4, 0.375f, 1 },
        { 26, 37, 8, 6, 0.5f, 2 },
        { 292, 194, 16, 12, 0.125f, 0 },
        { 4, 4, 2, 2, 0, 0 },
        { 48, 48, 32, 32, 0.875f, 2 },
        { 6, 6, 2, 6, 0.25f, 0 },
        { 0.5f, 0.5f, 1, 1, 0, 0 },
    }, 8);

    /* Threshold 1: only a confidence of exactly 1. */
    cfg.confidence = 1;
    expect_decode(basic, &cfg, ROWS, NULL, 0);

    /* Only class 1: each row's score of class 1 (row 0's 0.25 passes). */
    cfg.confidence = 0.25f;
    assert_int_equal(lt_decode_parse_classes(&cfg, "1"), LT_OK);
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.25f, 1 },
        { 8, 8, 4, 4, 0.375f, 1 },
    }, 2);
    /* Classes 2 and 0 (order does not matter): row 1's best of them is
     * class 2 at 0.25; row 3 ties 0.125 (dropped anyway). */
    assert_int_equal(lt_decode_parse_classes(&cfg, "2, 0"), LT_OK);
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.5f, 0 },
        { 8, 8, 4, 4, 0.25f, 2 },
        { 26, 37, 8, 6, 0.5f, 2 },
        { 48, 48, 32, 32, 0.875f, 2 },
        { 6, 6, 2, 6, 0.25f, 0 },
    }, 5);
    cfg.confidence = 0;
    assert_int_equal(lt_decode_parse_classes(&cfg, "2,0"), LT_OK);
    expect_decode(basic, &cfg, ROWS, (const want_det[]){
        { 90, 45, 20, 10, 0.5f, 0 },
        { 8, 8, 4, 4, 0.25f, 2 },
        { 26, 37, 8, 6, 0.5f, 2 },
        { 292, 194, 16, 12, 0.125f, 0 },
        { 4, 4, 2, 2, 0, 0 },
        { 48, 48, 32, 32, 0.875f, 2 },
        { 6, 6, 2, 6, 0.25f, 0 },
        { 0.5f, 0.5f, 1, 1, 0, 0 },
    }, 8);
}

static void
test_decode_dropped(void **state)
{
    cand rows[ROWS];
    lt_decode_config cfg;

    (void)state;
    /* Every row would pass as class 0 at 0.5. */
    for (int i = 0; i < ROWS; i++) {
        cand c = { { 100, 100, 10, 10, 1.0f, 0.5f, 0.25f, 0.25f } };

        rows[i] = c;
    }
    rows[0].v[0] = NAN;
    rows[1].v[3] = INFINITY;
    rows[2].v[2] = -10;
    rows[3].v[3] = 0;
    rows[4].v[2] = 2e6f;
    rows[5].v[1] = -2e6f;
    rows[6].v[6] = NAN;             /* class 1: dropped when considered */
    lt_decode_config_init(&cfg);
    expect_decode(rows, &cfg, ROWS, (const want_det[]){
        { 95, 95, 10, 10, 0.5f, 0 },
    }, 1);
    /* Class 1's NaN does not matter when only class 0 counts. */
    assert_int_equal(lt_decode_parse_classes(&cfg, "0"), LT_OK);
    expect_decode(rows, &cfg, ROWS, (const want_det[]){
        { 95, 95, 10, 10, 0.5f, 0 },
        { 95, 95, 10, 10, 0.5f, 0 },
    }, 2);
    /* The limits themselves pass: 1e6 a side, a centre at -1e6. */
    rows[4].v[2] = 1e6f;
    rows[5].v[1] = -1e6f;
    expect_decode(rows, &cfg, ROWS, (const want_det[]){
        { 100 - 5e5f, 95, 1e6f, 10, 0.5f, 0 },
        { 95, -1e6f - 5, 10, 10, 0.5f, 0 },
        { 95, 95, 10, 10, 0.5f, 0 },
        { 95, 95, 10, 10, 0.5f, 0 },
    }, 4);
}

static void
test_decode_max_out(void **state)
{
    static const float conf[ROWS] = { 0.3f, 0.9f, 0.5f, 0.9f, 0.7f, 0.5f,
                                       0.1f, 0.5f };
    cand rows[ROWS];
    lt_decode_config cfg;
    want_det all[ROWS];
    lt_detection out[2];
    float v5[ROWS * (5 + CLS)], v8[ROWS * (5 + CLS)];
    int n = 0;

    (void)state;
    for (int i = 0; i < ROWS; i++) {
        cand c = { { (float)(10 * i + 5), 5, 2, 2, 1.0f, conf[i], 0, 0 } };

        rows[i] = c;
    }
    lt_decode_config_init(&cfg);
    for (int i = 0; i < ROWS; i++)
        if (conf[i] >= 0.25f)
            all[n++] = (want_det){ (float)(10 * i + 4), 4, 2, 2, conf[i], 0 };
    expect_decode(rows, &cfg, ROWS, all, n);
    expect_decode(rows, &cfg, 7, all, n);
    /* 3: both 0.9 and the 0.7, in row order. */
    expect_decode(rows, &cfg, 3, (const want_det[]){
        { 14, 4, 2, 2, 0.9f, 0 },
        { 34, 4, 2, 2, 0.9f, 0 },
        { 44, 4, 2, 2, 0.7f, 0 },
    }, 3);
    /* 5: and the first two of the three at 0.5. */
    expect_decode(rows, &cfg, 5, (const want_det[]){
        { 14, 4, 2, 2, 0.9f, 0 },
        { 24, 4, 2, 2, 0.5f, 0 },
        { 34, 4, 2, 2, 0.9f, 0 },
        { 44, 4, 2, 2, 0.7f, 0 },
        { 54, 4, 2, 2, 0.5f, 0 },
    }, 5);
    expect_decode(rows, &cfg, 1, (const want_det[]){
        { 14, 4, 2, 2, 0.9f, 0 },
    }, 1);

    /* max_out 0: nothing written, out may be NULL, the shape still
     * checked. */
    build(rows, v5, v8);
    assert_int_equal(lt_detect_decode(v5, (const int[]){ 1, ROWS, 5 + CLS },
                                      3, &cfg, NULL, 0), 0);
    assert_int_equal(lt_detect_decode(v5, (const int[]){ 1, 4, 5 }, 3, &cfg,
                                      NULL, 0), LT_ERROR_FORMAT);
    assert_int_equal(lt_detect_decode(v5, (const int[]){ 1, ROWS, 5 + CLS },
                                      3, &cfg, NULL, 1), LT_ERROR_NULL);
    assert_int_equal(lt_detect_decode(v5, (const int[]){ 1, ROWS, 5 + CLS },
                                      3, &cfg, out, -1), LT_ERROR_RANGE);
}

static void
test_decode_errors(void **state)
{
    float t[2 * 8] = { 0 };
    lt_detection out[4];
    lt_decode_config cfg;
    static const int dims[] = { 1, 2, 8 };   /* YOLOv8 with 4 classes... */

    (void)state;
    lt_decode_config_init(&cfg);
    assert_int_equal(lt_detect_decode(NULL, dims, 3, &cfg, out, 4),
                     LT_ERROR_NULL);
    assert_int_equal(lt_detect_decode(t, NULL, 3, &cfg, out, 4),
                     LT_ERROR_NULL);
    assert_int_equal(lt_detect_decode(t, dims, 3, NULL, out, 4),
                     LT_ERROR_NULL);
    /* ...no: [1, 2, 8] is YOLOv5 with 2 rows of 3 classes. */
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4), 0);
    cfg.layout = LT_LAYOUT_YOLOV8;
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4),
                     LT_ERROR_FORMAT);
    assert_non_null(strstr(lt_last_error(), "[1, 2, 8]"));
    assert_non_null(strstr(lt_last_error(), "YOLOv8"));
    cfg.layout = (lt_layout)7;
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4),
                     LT_ERROR_RANGE);
    cfg.layout = LT_LAYOUT_AUTO;
    assert_int_equal(lt_detect_decode(t, (const int[]){ 3, 4, 5 }, 3, &cfg,
                                      out, 4), LT_ERROR_FORMAT);
    assert_non_null(strstr(lt_last_error(), "lt_detect_decode"));
    assert_non_null(strstr(lt_last_error(), "[3, 4, 5]"));

    /* Class 3 is beyond a 3-class model; 2 is its last. */
    assert_int_equal(lt_decode_parse_classes(&cfg, "0,3"), LT_OK);
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4),
                     LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "class 3"));
    assert_int_equal(lt_decode_parse_classes(&cfg, "2"), LT_OK);
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4), 0);
    cfg.n_classes = 65;
    assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4),
                     LT_ERROR_RANGE);
    cfg.n_classes = 0;
    for (int k = 0; k < 4; k++) {
        static const float bad[] = { -0.01f, 1.01f, NAN, INFINITY };

        cfg.confidence = bad[k];
        assert_int_equal(lt_detect_decode(t, dims, 3, &cfg, out, 4),
                         LT_ERROR_RANGE);
    }
}

static const struct {
    const char *text, *named;
} bad_classes[] = {
    { "a", "\"a\"" }, { "1,x2", "\"x2\"" }, { "1,,2", "entry 2" },
    { "1,", "entry 2" }, { ",1", "entry 1" }, { "-1", "\"-1\"" },
    { "1 2", "\"1 2\"" }, { "+3", "\"+3\"" }, { "1.5", "\"1.5\"" },
    { "99999999999", "\"99999999999\"" },
};

static void
test_parse_classes(void **state)
{
    lt_decode_config cfg;
    char many[512];
    size_t len = 0;

    (void)state;
    lt_decode_config_init(&cfg);
    assert_int_equal(lt_decode_parse_classes(&cfg, "0,2,3"), LT_OK);
    assert_int_equal(cfg.n_classes, 3);
    assert_int_equal(cfg.classes[0], 0);
    assert_int_equal(cfg.classes[1], 2);
    assert_int_equal(cfg.classes[2], 3);
    assert_int_equal(lt_decode_parse_classes(&cfg, " 7 ,\t12 "), LT_OK);
    assert_int_equal(cfg.n_classes, 2);
    assert_int_equal(cfg.classes[0], 7);
    assert_int_equal(cfg.classes[1], 12);

    /* Malformed: cfg unchanged, the entry named. */
    for (size_t i = 0; i < sizeof bad_classes / sizeof bad_classes[0]; i++) {
        print_message("\"%s\"\n", bad_classes[i].text);
        assert_int_equal(lt_decode_parse_classes(&cfg, bad_classes[i].text),
                         LT_ERROR_PARSE);
        assert_non_null(strstr(lt_last_error(), bad_classes[i].named));
        assert_int_equal(cfg.n_classes, 2);
        assert_int_equal(cfg.classes[0], 7);
    }
    assert_int_equal(lt_decode_parse_classes(&cfg, "2147483647"), LT_OK);
    assert_int_equal(cfg.classes[0], INT_MAX);

    /* 64 ids fit, 65 do not. */
    for (int i = 0; i < 64; i++)
        len += (size_t)snprintf(many + len, sizeof many - len, "%s%d",
                                i ? "," : "", i);
    assert_int_equal(lt_decode_parse_classes(&cfg, many), LT_OK);
    assert_int_equal(cfg.n_classes, 64);
    assert_int_equal(cfg.classes[63], 63);
    snprintf(many + len, sizeof many - len, ",64");
    assert_int_equal(lt_decode_parse_classes(&cfg, "5"), LT_OK);
    assert_int_equal(lt_decode_parse_classes(&cfg, many), LT_ERROR_RANGE);
    assert_int_equal(cfg.n_classes, 1);

    /* Empty or blank: every class. */
    assert_int_equal(lt_decode_parse_classes(&cfg, ""), LT_OK);
    assert_int_equal(cfg.n_classes, 0);
    assert_int_equal(lt_decode_parse_classes(&cfg, "5"), LT_OK);
    assert_int_equal(lt_decode_parse_classes(&cfg, " \t "), LT_OK);
    assert_int_equal(cfg.n_classes, 0);
    assert_int_equal(lt_decode_parse_classes(NULL, "1"), LT_ERROR_NULL);
    assert_int_equal(lt_decode_parse_classes(&cfg, NULL), LT_ERROR_NULL);
}

/* ---- IoU and NMS ---- */

static lt_detection
det(float x, float y, float w, float h, float conf, int cls)
{
    lt_detection d = { x, y, w, h, conf, cls };

    return d;
}

static void
test_iou(void **state)
{
    lt_detection a = det(0, 0, 10, 10, 1, 0), b = det(5, 0, 10, 10, 1, 0);
    lt_detection c = det(10, 0, 10, 10, 1, 0), e = det(2, 2, 0, 5, 1, 0);
    lt_detection n = det(NAN, 0, 10, 10, 1, 0);

    (void)state;
    assert_true(lt_detection_iou(&a, &b) == (float)(50.0 / 150.0));
    assert_true(lt_detection_iou(&b, &a) == (float)(50.0 / 150.0));
    assert_true(lt_detection_iou(&a, &a) == 1.0f);
    /* Touching edges share nothing. */
    assert_true(lt_detection_iou(&a, &c) == 0.0f);
    assert_true(lt_detection_iou(&a, &e) == 0.0f);
    assert_true(lt_detection_iou(&a, &n) == 0.0f);
    assert_true(lt_detection_iou(NULL, &a) == 0.0f);
    assert_non_null(strstr(lt_last_error(), "lt_detection_iou"));
}

static void
expect_kept(lt_detection *d, int n, float iou, float ios, const int *cls,
            int ncls)
{
    int k = lt_detect_nms(d, n, iou, ios);

    assert_int_equal(k, ncls);
    for (int i = 0; i < k; i++)
        assert_int_equal(d[i].class_id, cls[i]);
}

static void
test_nms(void **state)
{
    lt_detection d[8];

    (void)state;
    /* IoU 0.5 exactly is kept at threshold 0.5; 0.51 is not; 0.49 is. */
    d[0] = det(0, 0, 100, 100, 0.9f, 0);
    d[1] = det(0, 0, 100, 50, 0.8f, 1);
    expect_kept(d, 2, 0.5f, 1, (const int[]){ 0, 1 }, 2);
    d[0] = det(0, 0, 100, 100, 0.9f, 0);
    d[1] = det(0, 0, 100, 51, 0.8f, 1);
    expect_kept(d, 2, 0.5f, 1, (const int[]){ 0 }, 1);
    d[0] = det(0, 0, 100, 100, 0.9f, 0);
    d[1] = det(0, 49, 100, 49, 0.8f, 1);
    expect_kept(d, 2, 0.5f, 1, (const int[]){ 0, 1 }, 2);
    /* Just below 0.5 as a threshold, IoU 0.5 goes. */
    d[0] = det(0, 0, 100, 100, 0.9f, 0);
    d[1] = det(0, 0, 100, 50, 0.8f, 1);
    expect_kept(d, 2, nextafterf(0.5f, 0), 1, (const int[]){ 0 }, 1);

    /* A box inside another: IoU 0.16, IoS 1.  Kept with ios off (1) or
     * at 1, suppressed below; whichever is the more confident stays. */
    for (int big_first = 0; big_first < 2; big_first++) {
        lt_detection big = det(0, 0, 10, 10, big_first ? 0.9f : 0.6f, 0);
        lt_detection small = det(2, 2, 4, 4, big_first ? 0.6f : 0.9f, 1);

        d[0] = small;
        d[1] = big;
        expect_kept(d, 2, 0.5f, 1, (const int[]){ big_first ? 0 : 1,
                                                  big_first ? 1 : 0 }, 2);
        d[0] = small;
        d[1] = big;
        expect_kept(d, 2, 0.5f, 0.99f, (const int[]){ big_first ? 0 : 1 },
                    1);
        d[0] = small;
        d[1] = big;
        expect_kept(d, 2, 0.5f, 5, (const int[]){ big_first ? 0 : 1,
                                                  big_first ? 1 : 0 }, 2);
    }
    /* Half inside (IoS 0.5): kept at 0.5, gone at 0.49. */
    d[0] = det(0, 0, 10, 10, 0.9f, 0);
    d[1] = det(8, 0, 4, 4, 0.8f, 1);
    expect_kept(d, 2, 0.5f, 0.5f, (const int[]){ 0, 1 }, 2);
    d[0] = det(0, 0, 10, 10, 0.9f, 0);
    d[1] = det(8, 0, 4, 4, 0.8f, 1);
    expect_kept(d, 2, 0.5f, 0.49f, (const int[]){ 0 }, 1);

    /* Ties: the lower index first, in the order and in what stays. */
    d[0] = det(0, 0, 10, 10, 0.5f, 0);
    d[1] = det(20, 0, 10, 10, 0.9f, 1);
    d[2] = det(40, 0, 10, 10, 0.5f, 2);
    d[3] = det(0, 0, 10, 10, 0.5f, 3);     /* d[0] again: goes */
    d[4] = det(60, 0, 10, 10, 0.9f, 4);
    expect_kept(d, 5, 0.5f, 1, (const int[]){ 1, 4, 0, 2 }, 4);
    d[0] = det(0, 0, 10, 10, 0.5f, 3);
    d[1] = det(0, 0, 10, 10, 0.5f, 0);
    expect_kept(d, 2, 0.5f, 1, (const int[]){ 3 }, 1);

    /* A chain: 1 suppresses 2, so 3 (overlapping only 2) stays. */
    d[0] = det(0, 0, 10, 10, 0.9f, 1);
    d[1] = det(3, 0, 10, 10, 0.8f, 2);
    d[2] = det(6, 0, 10, 10, 0.7f, 3);
    expect_kept(d, 3, 0.5f, 1, (const int[]){ 1, 3 }, 2);
    /* With IoU 1 nothing but IoS suppresses. */
    d[0] = det(0, 0, 10, 10, 0.9f, 1);
    d[1] = det(0, 0, 10, 10, 0.8f, 2);
    expect_kept(d, 2, 1, 1, (const int[]){ 1, 2 }, 2);

    /* Unusable boxes are dropped. */
    d[0] = det(0, 0, 10, 10, NAN, 0);
    d[1] = det(0, 0, 0, 10, 0.9f, 1);
    d[2] = det(50, 0, 10, -1, 0.9f, 2);
    d[3] = det(INFINITY, 0, 10, 10, 0.9f, 3);
    d[4] = det(30, 0, 10, 10, 0.1f, 4);
    expect_kept(d, 5, 0.5f, 1, (const int[]){ 4 }, 1);

    assert_int_equal(lt_detect_nms(NULL, 0, 0.5f, 1), 0);
    assert_int_equal(lt_detect_nms(NULL, 1, 0.5f, 1), LT_ERROR_NULL);
    assert_int_equal(lt_detect_nms(d, -1, 0.5f, 1), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_nms(d, 1, NAN, 1), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_nms(d, 1, -0.1f, 1), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_nms(d, 1, 0.5f, NAN), LT_ERROR_RANGE);
}

/* NMS against a direct reading of its definition on random sets. */
static void
test_nms_random(void **state)
{
    lt_rng rng;

    (void)state;
    lt_rng_seed(&rng, 11);
    for (int round = 0; round < 300; round++) {
        lt_detection in[40], d[40], ref[40];
        int n = lt_rng_range(&rng, 0, 40), nref = 0, used[40] = { 0 };
        float iou = (float)lt_rng_range(&rng, 0, 10) / 10;
        float ios = (float)lt_rng_range(&rng, 3, 11) / 10;
        int k;

        for (int i = 0; i < n; i++)
            in[i] = det((float)lt_rng_range(&rng, 0, 60),
                        (float)lt_rng_range(&rng, 0, 60),
                        (float)lt_rng_range(&rng, 1, 30),
                        (float)lt_rng_range(&rng, 1, 30),
                        (float)lt_rng_range(&rng, 0, 8) / 8, i);
        /* The reference: pick the most confident unused (lowest index on
         * ties), keep it unless a kept one covers it. */
        for (int step = 0; step < n; step++) {
            int best = -1;
            bool keep = true;

            for (int i = 0; i < n; i++)
                if (!used[i] && (best < 0 ||
                                 in[i].confidence > in[best].confidence))
                    best = i;
            used[best] = 1;
            for (int j = 0; j < nref; j++) {
                double ix = fmin(in[best].x + in[best].width,
                                 ref[j].x + ref[j].width) -
                            fmax(in[best].x, ref[j].x);
                double iy = fmin(in[best].y + in[best].height,
                                 ref[j].y + ref[j].height) -
                            fmax(in[best].y, ref[j].y);
                double inter = ix > 0 && iy > 0 ? ix * iy : 0;
                double a1 = in[best].width * in[best].height;
                double a2 = ref[j].width * ref[j].height;

                if (inter / (a1 + a2 - inter) > (double)iou ||
                    (ios < 1 && inter / fmin(a1, a2) > (double)ios))
                    keep = false;
            }
            if (keep)
                ref[nref++] = in[best];
        }
        memcpy(d, in, sizeof d);
        k = lt_detect_nms(d, n, iou, ios);
        assert_int_equal(k, nref);
        for (int i = 0; i < k; i++)
            assert_int_equal(d[i].class_id, ref[i].class_id);
    }
}

/* ---- letterbox and map ---- */

static void
expect_fit(lt_rect tile, int nw, int nh, int up, double scale, int sw,
           int sh, int px, int py)
{
    lt_letterbox lb;

    assert_int_equal(lt_letterbox_fit(&tile, nw, nh, up, &lb), LT_OK);
    assert_true(lb.scale == scale);
    assert_int_equal(lb.scaled_width, sw);
    assert_int_equal(lb.scaled_height, sh);
    assert_int_equal(lb.pad_x, px);
    assert_int_equal(lb.pad_y, py);
    assert_int_equal(lb.net_width, nw);
    assert_int_equal(lb.net_height, nh);
    assert_memory_equal(&lb.tile, &tile, sizeof tile);
}

static void
test_letterbox(void **state)
{
    lt_letterbox lb;
    lt_rect r = { 0, 0, 0, 10 };

    (void)state;
    expect_fit((lt_rect){ 0, 0, 1920, 1080 }, 640, 640, 0, 640.0 / 1920,
               640, 360, 0, 140);
    expect_fit((lt_rect){ 0, 0, 1080, 1920 }, 640, 640, 0, 640.0 / 1920,
               360, 640, 140, 0);
    expect_fit((lt_rect){ 0, 0, 100, 50 }, 640, 640, 0, 1, 100, 50, 270,
               295);
    expect_fit((lt_rect){ 0, 0, 100, 50 }, 640, 640, 1, 6.4, 640, 320, 0,
               160);
    expect_fit((lt_rect){ 5, 7, 33, 17 }, 64, 64, 1, 64.0 / 33, 64, 33, 0,
               15);
    expect_fit((lt_rect){ 100, 200, 640, 640 }, 640, 640, 0, 1, 640, 640, 0,
               0);
    expect_fit((lt_rect){ 0, 0, 641, 640 }, 640, 640, 0, 640.0 / 641, 640,
               639, 0, 0);
    expect_fit((lt_rect){ 0, 0, 1, 1 }, 3, 2, 1, 2, 2, 2, 0, 0);
    expect_fit((lt_rect){ 0, 0, 5000, 1 }, 4, 4, 0, 4.0 / 5000, 4, 1, 0, 1);

    assert_int_equal(lt_letterbox_fit(&r, 640, 640, 0, &lb), LT_ERROR_SIZE);
    r = (lt_rect){ -1, 0, 10, 10 };
    assert_int_equal(lt_letterbox_fit(&r, 640, 640, 0, &lb), LT_ERROR_RANGE);
    r = (lt_rect){ INT_MAX - 5, 0, 10, 10 };
    assert_int_equal(lt_letterbox_fit(&r, 640, 640, 0, &lb), LT_ERROR_RANGE);
    r = (lt_rect){ 0, 0, 10, 10 };
    assert_int_equal(lt_letterbox_fit(&r, 0, 640, 0, &lb), LT_ERROR_SIZE);
    assert_int_equal(lt_letterbox_fit(NULL, 640, 640, 0, &lb), LT_ERROR_NULL);
    assert_int_equal(lt_letterbox_fit(&r, 640, 640, 0, NULL), LT_ERROR_NULL);
}

static void
test_map(void **state)
{
    static const lt_rect tiles[] = {
        { 0, 0, 1920, 1080 }, { 600, 400, 640, 640 }, { 5, 7, 33, 17 },
        { 3000, 1500, 1000, 750 }, { 0, 0, 100, 50 },
    };
    lt_rng rng;
    lt_letterbox lb;
    lt_detection d[6];

    (void)state;
    lt_rng_seed(&rng, 5);
    /* Round trips: frame -> input by the documented factor, and back. */
    for (size_t t = 0; t < sizeof tiles / sizeof tiles[0]; t++) {
        for (int up = 0; up < 2; up++) {
            const lt_rect *r = &tiles[t];
            double fx, fy;

            assert_int_equal(lt_letterbox_fit(r, 640, 384, up, &lb), LT_OK);
            fx = (double)lb.scaled_width / r->width;
            fy = (double)lb.scaled_height / r->height;
            for (int i = 0; i < 200; i++) {
                double w = r->width * (lt_rng_range(&rng, 1, 1000) / 1000.0);
                double h = r->height * (lt_rng_range(&rng, 1, 1000) / 1000.0);
                double x = r->x + (r->width - w) *
                                      (lt_rng_range(&rng, 0, 1000) / 1000.0);
                double y = r->y + (r->height - h) *
                                      (lt_rng_range(&rng, 0, 1000) / 1000.0);
                lt_detection in = det((float)(lb.pad_x + (x - r->x) * fx),
                                      (float)(lb.pad_y + (y - r->y) * fy),
                                      (float)(w * fx), (float)(h * fy),
                                      0.5f, 7);

                assert_int_equal(lt_detect_map(&in, 1, &lb), 1);
                /* Within 1e-4 relative: what float keeps of coordinates
                 * up to 4000. */
                assert_true(fabs((double)in.x - x) <= 1e-4 * fmax(1, x));
                assert_true(fabs((double)in.y - y) <= 1e-4 * fmax(1, y));
                assert_true(fabs((double)in.width - w) <= 1e-4 * fmax(1, w));
                assert_true(fabs((double)in.height - h) <=
                            1e-4 * fmax(1, h));
                assert_true(in.x >= r->x && in.y >= r->y);
                assert_true((double)in.x + (double)in.width <=
                            r->x + r->width);
                assert_true((double)in.y + (double)in.height <=
                            r->y + r->height);
                assert_true(in.confidence == 0.5f);
                assert_int_equal(in.class_id, 7);
            }
        }
    }

    /* 1920x1080 into 640x640: a third, padded by 140 above.  Exact
     * values; clipping; boxes wholly in the padding dropped. */
    assert_int_equal(lt_letterbox_fit(&tiles[0], 640, 640, 0, &lb), LT_OK);
    d[0] = det(10, 150, 20, 30, 0.9f, 0);      /* inside */
    d[1] = det(-10, 130, 20, 20, 0.8f, 1);     /* over the top-left */
    d[2] = det(0, 0, 640, 100, 0.7f, 2);       /* in the padding */
    d[3] = det(630, 490, 50, 50, 0.6f, 3);     /* over the bottom-right */
    d[4] = det(NAN, 150, 20, 20, 0.5f, 4);
    d[5] = det(100, 500, 10, 10, 0.4f, 5);     /* in the padding below */
    assert_int_equal(lt_detect_map(d, 6, &lb), 3);
    assert_true(d[0].x == 30 && d[0].y == 30 && d[0].width == 60 &&
                d[0].height == 90);
    assert_int_equal(d[0].class_id, 0);
    assert_true(d[1].x == 0 && d[1].y == 0 && d[1].width == 30 &&
                d[1].height == 30);
    assert_int_equal(d[1].class_id, 1);
    assert_true(d[2].x == 1890 && d[2].y == 1050 && d[2].width == 30 &&
                d[2].height == 30);
    assert_int_equal(d[2].class_id, 3);

    /* A tile at an offset of the frame: clipped to the tile, not to the
     * frame. */
    assert_int_equal(lt_letterbox_fit(&tiles[1], 640, 640, 0, &lb), LT_OK);
    d[0] = det(-5, 630, 20, 20, 0.9f, 0);
    assert_int_equal(lt_detect_map(d, 1, &lb), 1);
    assert_true(d[0].x == 600 && d[0].y == 1030 && d[0].width == 15 &&
                d[0].height == 10);
    /* Touching the tile's edge from outside leaves nothing. */
    d[0] = det(640, 0, 20, 20, 0.9f, 0);
    assert_int_equal(lt_detect_map(d, 1, &lb), 0);

    /* Beyond 2^24 floats are 4 apart: the edges are rounded inwards, so
     * the box still lies inside the tile (the fuzzer's find). */
    {
        lt_rect far = { 50529027, 1069, 1548, 2116 };

        assert_int_equal(lt_letterbox_fit(&far, 640, 640, 0, &lb), LT_OK);
        d[0] = det(0, 0, 640, 640, 0.9f, 0);
        assert_int_equal(lt_detect_map(d, 1, &lb), 1);
        assert_true(d[0].x >= far.x);
        assert_true((double)d[0].x + (double)d[0].width <=
                    (double)far.x + far.width);
        assert_true(d[0].width >= far.width - 8);
        assert_true(d[0].y == 1069 && d[0].height == 2116);
    }

    assert_int_equal(lt_detect_map(NULL, 0, &lb), 0);
    assert_int_equal(lt_detect_map(NULL, 1, &lb), LT_ERROR_NULL);
    assert_int_equal(lt_detect_map(d, -1, &lb), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_map(d, 1, NULL), LT_ERROR_NULL);
    lb.scaled_width = 0;
    assert_int_equal(lt_detect_map(d, 1, &lb), LT_ERROR_SIZE);
}

/* ---- tiles ---- */

/* The fewest tiles of side t along len, found by laying them greedily,
 * each as far on as the overlap allows. */
static int
greedy_count(int len, int t, int overlap)
{
    int start = 0, n = 1;

    while (start + t < len) {
        start += t - overlap;
        n++;
    }
    return n;
}

/* The fewest tiles of at most t pixels covering 0..len, each sharing at
 * least overlap pixels with the one before, by trying every placement:
 * a breadth-first search over the last tile's (start, end). */
static int
brute_count(int len, int t, int overlap)
{
    enum { MAXL = 64 };
    static int depth[MAXL + 1][MAXL + 1];
    int best = INT_MAX;

    assert_true(len <= MAXL);
    for (int a = 0; a <= len; a++)
        for (int b = 0; b <= len; b++)
            depth[a][b] = 0;
    /* First tiles start at 0. */
    for (int b = 1; b <= len && b <= t; b++)
        depth[0][b] = 1;
    for (int d = 1; d <= len && best == INT_MAX; d++) {
        for (int a = 0; a < len; a++) {
            for (int b = a + 1; b <= len; b++) {
                if (depth[a][b] != d)
                    continue;
                if (b == len)
                    best = d;
                /* The next starts after a, early enough to share
                 * overlap pixels, and ends past b. */
                for (int na = a + 1; na <= b - overlap; na++)
                    for (int nb = b + 1; nb <= len && nb - na <= t; nb++)
                        if (!depth[na][nb])
                            depth[na][nb] = d + 1;
            }
        }
    }
    return best;
}

static void
check_tiling(int fw, int fh, int tw, int th, int overlap)
{
    int n = lt_detect_tiles(fw, fh, tw, th, overlap, NULL, 0);
    int nx = greedy_count(fw, tw, overlap), ny = greedy_count(fh, th, overlap);
    lt_rect *r;
    uint8_t *cover;

    print_message("%dx%d in %dx%d tiles, overlap %d: %d tiles\n", fw, fh, tw,
                  th, overlap, n);
    assert_int_equal(n, nx * ny);
    if (fw <= 64)
        assert_int_equal(nx, brute_count(fw, tw, overlap));
    if (fh <= 64)
        assert_int_equal(ny, brute_count(fh, th, overlap));
    r = calloc((size_t)n + 1, sizeof *r);
    cover = calloc((size_t)fw * fh, 1);
    assert_non_null(r);
    assert_non_null(cover);
    r[n].x = -77;
    assert_int_equal(lt_detect_tiles(fw, fh, tw, th, overlap, r, n + 1), n);
    assert_int_equal(r[n].x, -77);

    for (int k = 0; k < n; k++) {
        int ix = k % nx, iy = k / nx;

        /* Inside the frame, of the tile's size or the frame's. */
        assert_int_equal(r[k].width, fw < tw ? fw : tw);
        assert_int_equal(r[k].height, fh < th ? fh : th);
        assert_true(r[k].x >= 0 && r[k].x + r[k].width <= fw);
        assert_true(r[k].y >= 0 && r[k].y + r[k].height <= fh);
        /* A grid in raster order, first and last flush with the edges,
         * even steps, each overlap at least the asked one. */
        assert_int_equal(r[k].y, r[iy * nx].y);
        assert_int_equal(r[k].x, r[ix].x);
        if (ix == 0)
            assert_int_equal(r[k].x, 0);
        if (ix == nx - 1)
            assert_int_equal(r[k].x + r[k].width, fw);
        if (iy == 0)
            assert_int_equal(r[k].y, 0);
        if (iy == ny - 1)
            assert_int_equal(r[k].y + r[k].height, fh);
        if (ix > 0) {
            int step = r[k].x - r[k - 1].x;

            assert_true(r[k - 1].x + r[k - 1].width - r[k].x >= overlap);
            assert_true(step > 0);
            assert_true(abs(step - (r[1].x - r[0].x)) <= 1);
        }
        if (iy > 0) {
            int step = r[k].y - r[k - nx].y;

            assert_true(r[k - nx].y + r[k - nx].height - r[k].y >= overlap);
            assert_true(step > 0);
            assert_true(abs(step - (r[nx].y - r[0].y)) <= 1);
        }
        for (int y = r[k].y; y < r[k].y + r[k].height; y++)
            memset(cover + (size_t)y * fw + r[k].x, 1, (size_t)r[k].width);
    }
    /* Every pixel covered. */
    for (size_t i = 0; i < (size_t)fw * fh; i++)
        assert_int_equal(cover[i], 1);
    /* Every overlap x overlap box (overlap 0: every pixel) whole in some
     * tile: along each axis, in some tile of that axis. */
    for (int axis = 0; axis < 2; axis++) {
        int len = axis ? fh : fw, cnt = axis ? ny : nx;
        int o = overlap ? overlap : 1;

        for (int p = 0; p + o <= len; p++) {
            bool whole = false;

            for (int i = 0; i < cnt && !whole; i++) {
                const lt_rect *t = &r[axis ? i * nx : i];
                int s = axis ? t->y : t->x, l = axis ? t->height : t->width;

                whole = p >= s && p + o <= s + l;
            }
            assert_true(whole);
        }
    }
    /* Fewer slots: only those written, the count unchanged. */
    if (n > 1) {
        lt_rect few[2] = { { -1, -1, -1, -1 }, { -9, -9, -9, -9 } };

        assert_int_equal(lt_detect_tiles(fw, fh, tw, th, overlap, few, 1), n);
        assert_int_equal(few[0].x, 0);
        assert_int_equal(few[0].y, 0);
        assert_int_equal(few[1].x, -9);
    }
    free(r);
    free(cover);
}

static void
test_tiles(void **state)
{
    lt_rect r[2];

    (void)state;
    check_tiling(1920, 1080, 640, 640, 64);
    check_tiling(1920, 1080, 640, 640, 0);
    check_tiling(1920, 1080, 960, 540, 32);
    check_tiling(4000, 2250, 640, 640, 64);
    check_tiling(4000, 2250, 640, 480, 100);
    check_tiling(33, 17, 8, 8, 3);
    check_tiling(33, 17, 8, 5, 4);
    check_tiling(33, 17, 2, 2, 1);
    check_tiling(33, 17, 1, 1, 0);
    check_tiling(33, 17, 40, 40, 5);
    check_tiling(33, 17, 20, 40, 5);
    check_tiling(640, 640, 640, 640, 64);
    check_tiling(64, 61, 9, 7, 2);
    check_tiling(50, 23, 10, 10, 9);

    /* Exact values: 1920 in 640 tiles overlapping by 64 takes 4 (3 would
     * overlap by 0), 1080 takes 2; starts evenly spaced. */
    assert_int_equal(lt_detect_tiles(1920, 1080, 640, 640, 64, NULL, 0), 8);
    {
        lt_rect g[8];
        static const int xs[] = { 0, 426, 853, 1280 };

        assert_int_equal(lt_detect_tiles(1920, 1080, 640, 640, 64, g, 8), 8);
        for (int i = 0; i < 8; i++) {
            assert_int_equal(g[i].x, xs[i % 4]);
            assert_int_equal(g[i].y, i < 4 ? 0 : 440);
        }
    }
    /* A frame that fits: the whole frame. */
    assert_int_equal(lt_detect_tiles(300, 200, 640, 640, 64, r, 2), 1);
    assert_true(r[0].x == 0 && r[0].y == 0 && r[0].width == 300 &&
                r[0].height == 200);

    assert_int_equal(lt_detect_tiles(0, 10, 8, 8, 1, r, 2), LT_ERROR_SIZE);
    assert_int_equal(lt_detect_tiles(10, 10, 0, 8, 1, r, 2), LT_ERROR_SIZE);
    assert_int_equal(lt_detect_tiles(10, 10, 8, 8, -1, r, 2), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_tiles(10, 10, 8, 4, 4, r, 2), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_tiles(10, 10, 8, 8, 1, r, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_detect_tiles(10, 10, 8, 8, 1, NULL, 2),
                     LT_ERROR_NULL);
    /* Too many to count in an int. */
    assert_int_equal(lt_detect_tiles(INT_MAX, INT_MAX, 2, 2, 1, NULL, 0),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_detect_tiles(INT_MAX, 1, 2, 2, 1, NULL, 0),
                     INT_MAX - 1);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_decode_basic),
        cmocka_unit_test(test_decode_dropped),
        cmocka_unit_test(test_decode_max_out),
        cmocka_unit_test(test_decode_errors),
        cmocka_unit_test(test_parse_classes),
        cmocka_unit_test(test_iou),
        cmocka_unit_test(test_nms),
        cmocka_unit_test(test_nms_random),
        cmocka_unit_test(test_letterbox),
        cmocka_unit_test(test_map),
        cmocka_unit_test(test_tiles),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
