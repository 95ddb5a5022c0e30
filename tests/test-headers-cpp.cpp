// The public headers compile from C++ (-pedantic -Werror), with C linkage.
#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>

#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstring>

extern "C" {
#include <cmocka.h>
}

static void
test_cpp(void **)
{
    lt_tracker_config cfg;
    lt_tracker *tr = nullptr;

    lt_tracker_config_init(&cfg, 320, 240);
    assert_int_equal(lt_tracker_new(&cfg, &tr), LT_OK);
    assert_int_equal(lt_tracker_count(tr), 0);
    lt_vehicle v = { 100, 80, 20, 20, 110.0, 90.0 };
    int x = 0, y = 0;
    assert_int_equal(lt_targets_check_vehicle(tr, &v, &x, &y), LT_VEHICLE_NEW);
    assert_int_equal(x, 110);
    lt_tracker_free(tr);
    lt_roi *roi = nullptr;
    assert_int_equal(lt_roi_new(&roi), LT_OK);
    assert_int_equal(lt_roi_parse(roi, "0,0 4,0 0,4", nullptr, nullptr), 1);
    assert_int_equal(lt_roi_contains(roi, 5, 5), 0);
    lt_roi_free(roi);
    lt_rect tile = { 0, 0, 1920, 1080 };
    lt_letterbox lb;
    assert_int_equal(lt_letterbox_fit(&tile, 640, 640, 0, &lb), LT_OK);
    assert_int_equal(lb.scaled_height, 360);
    assert_string_equal(lt_strerror(LT_ERROR_NULL),
                        "A required pointer is NULL");
    lt_pantilt_servo map;
    lt_pantilt_servo_init(&map);
    assert_int_equal(lt_pantilt_servo_pulse(&map, 10.0, 4), 6400);
    lt_servo *servo = nullptr;
    assert_int_equal(lt_servo_open("dry-run", nullptr, &servo), LT_OK);
    assert_int_equal(lt_servo_channels(servo), 32);
    lt_servo_close(servo);
}

int
main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cpp),
    };

    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
