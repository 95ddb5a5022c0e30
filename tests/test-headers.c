/* The public headers compile alone as C99 with -pedantic -Werror (the build
 * gives this file those flags), and the libraries (libtrack,
 * libtrack-servo) link against them. */
/* lt-servo.h and lt-targets.h first: each includes what it needs. */
#include <libtrack/lt-servo.h>
#include <libtrack/lt-targets.h>
#include <libtrack/libtrack.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

static void
test_c99(void **state)
{
    lt_image img;
    uint8_t px[4] = { 0 };

    (void)state;
    lt_image_init(&img, px, 2, 2, 2, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_OK);
    assert_string_equal(lt_version(), "0.1.0");
    assert_string_equal(lt_simd_name(LT_SIMD_C), "c");
    {
        lt_target_item item;
        size_t pos = 0;

        assert_int_equal(lt_targets_next("3,4", &pos, &item), 1);
        assert_int_equal(item.x, 3);
        assert_int_equal(item.y, 4);
    }
    {
        lt_decode_config cfg;
        lt_roi *roi = NULL;

        lt_decode_config_init(&cfg);
        assert_int_equal(cfg.layout, LT_LAYOUT_AUTO);
        assert_int_equal(lt_roi_new(&roi), LT_OK);
        assert_int_equal(lt_roi_parse(roi, "0,0 4,0 0,4", NULL, NULL), 1);
        assert_int_equal(lt_roi_contains(roi, 1, 1), 1);
        lt_roi_free(roi);
    }
    {
        lt_servo *servo = NULL;
        lt_servo_record rec;

        assert_int_equal(lt_servo_open("dry-run", NULL, &servo), LT_OK);
        assert_int_equal(lt_servo_set_target(servo, 1, 6000), LT_OK);
        assert_int_equal(lt_servo_log_read(servo, &rec, 1), 1);
        assert_int_equal(rec.channel, 1);
        assert_int_equal(rec.value, 6000);
        lt_servo_close(servo);
        assert_int_equal(lt_servo_open("usb:", NULL, &servo), LT_ERROR_PARSE);
        assert_non_null(strstr(lt_last_error(), "needs a serial number"));
    }
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_c99),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
