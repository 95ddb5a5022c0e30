/* libtrack-dnn's C API (lt-dnn.h), compiled as C99 -pedantic: argument
 * checks, errors naming the file, the detection defaults.  The forward
 * pass itself is tested through vehicledetect (tests/gst), on real nets. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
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

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arguments),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_detect_defaults),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
