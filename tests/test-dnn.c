/* libtrack-dnn's C API (lt-dnn.h), compiled as C99 -pedantic: argument
 * checks, errors naming the file, the detection defaults.  The forward
 * pass itself is tested through vehicledetect (tests/gst), on real nets. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <unistd.h>
#include <cmocka.h>

#include <lt-dnn.h>

static void
test_arguments(void **state)
{
    lt_dnn *dnn = (lt_dnn *) 1;
    lt_letterbox lb;
    const float *data;
    const int *dims;
    int ndims, w, h;
    const lt_detection *out;
    lt_decode_config dc;
    lt_dnn_detect_config cfg;
    lt_image img;
    uint8_t px[3] = {0, 0, 0};

    (void) state;
    assert_int_equal(lt_dnn_new("x.onnx", NULL), LT_ERROR_NULL);
    assert_int_equal(lt_dnn_new(NULL, &dnn), LT_ERROR_NULL);
    assert_null(dnn);
    assert_int_equal(lt_dnn_new("", &dnn), LT_ERROR_NULL);
    assert_int_equal(lt_dnn_input_size(NULL, &w, &h), LT_ERROR_NULL);
    assert_non_null(strstr(lt_dnn_last_error(), "dnn is NULL"));
    assert_int_equal(lt_dnn_set_input_size(NULL, 1, 1), LT_ERROR_NULL);
    memset(&lb, 0, sizeof lb);
    assert_int_equal(lt_dnn_run(NULL, NULL, &lb, &data, &dims, &ndims),
                     LT_ERROR_NULL);
    lt_decode_config_init(&dc);
    lt_dnn_detect_config_init(&cfg);
    lt_image_init(&img, px, 3, 1, 1, LT_FORMAT_RGB);
    assert_int_equal(lt_dnn_detect(NULL, &img, &dc, &cfg, &out, NULL),
                     LT_ERROR_NULL);
    lt_dnn_free(NULL);
}

static void
test_missing_file(void **state)
{
    lt_dnn *dnn = NULL;

    (void) state;
    assert_int_equal(lt_dnn_new("/nonexistent/dir/model.onnx", &dnn),
                     LT_ERROR_IO);
    assert_null(dnn);
    assert_non_null(strstr(lt_dnn_last_error(),
                           "\"/nonexistent/dir/model.onnx\""));
    assert_non_null(strstr(lt_dnn_last_error(), "No such file"));
}

static void
test_detect_defaults(void **state)
{
    lt_dnn_detect_config cfg;

    (void) state;
    lt_dnn_detect_config_init(&cfg);
    assert_true(cfg.scale == 1.0);
    assert_int_equal(cfg.tile_overlap, 48);
    assert_true(cfg.nms_iou == 0.45f);
    assert_true(cfg.tile_ios == 0.8f);
    assert_int_equal(cfg.max_detections, 256);
    assert_int_equal(cfg.max_tiles, 4096);
    lt_dnn_detect_config_init(NULL);
}

static void
write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");

    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* The model card: the first number after each key, in range, anywhere in
 * the file; fallbacks otherwise. */
static void
test_card(void **state)
{
    char dir[] = "/tmp/lt-dnn-test-XXXXXX";
    char model[64], json[64];
    lt_dnn_card card;

    (void) state;
    assert_non_null(mkdtemp(dir));
    snprintf(model, sizeof model, "%s/m.onnx", dir);
    snprintf(json, sizeof json, "%s/m.json", dir);

    lt_dnn_card_read(model, &card);
    assert_int_equal(card.found, 0);
    assert_true(card.confidence == 0.25);
    assert_true(card.low_confidence == -1.0);
    assert_true(card.nms_iou == 0.45);
    assert_true(card.nms_ios == 0.8);
    assert_int_equal(card.tile_overlap, 48);
    assert_true(card.scale == 0.0);
    assert_int_equal(card.pad_value, 0);

    /* low_confidence before confidence: each key whole. */
    write_file(json, "{\"recommended\": {\"scale\": \"a text\", "
               "\"low_confidence\": 0.125, "
               "\"tile_overlap\": 96, \"confidence\": 0.3,\n"
               "\"nms_iou\" :\t0.5, \"nms_ios\": 1.0, \"pad_value\": 114}}");
    lt_dnn_card_read(model, &card);
    assert_int_equal(card.found, 1);
    assert_true(card.confidence == 0.3);
    assert_true(card.low_confidence == 0.125);
    assert_true(card.nms_iou == 0.5);
    assert_true(card.nms_ios == 1.0);
    assert_int_equal(card.tile_overlap, 96);
    assert_true(card.scale == 0.0);
    assert_int_equal(card.pad_value, 114);
    /* The frame-size rule without a scale. */
    assert_true(lt_dnn_card_scale(&card, 1920, 1080) == 0.5);
    assert_true(lt_dnn_card_scale(&card, 1284, 377) == 1.0);
    assert_true(lt_dnn_card_scale(NULL, 1000, 1500) == 0.5);

    /* Out of range or not numbers: the fallbacks. */
    write_file(json, "{\"confidence\": 1.5, \"low_confidence\": -0.5, "
               "\"scale\": 0.25, "
               "\"pad_value\": -3, \"nms_iou\": x}");
    lt_dnn_card_read(model, &card);
    assert_true(card.confidence == 0.25);
    assert_true(card.low_confidence == -1.0);
    assert_true(card.scale == 0.25);
    assert_true(lt_dnn_card_scale(&card, 1920, 1080) == 0.25);
    assert_int_equal(card.pad_value, 0);
    assert_true(card.nms_iou == 0.45);
    /* A path without .onnx: PATH.json. */
    lt_dnn_card_read(json, &card);
    assert_int_equal(card.found, 0);
    remove(json);
    rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arguments),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_detect_defaults),
        cmocka_unit_test(test_card),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
