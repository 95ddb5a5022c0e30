// The public headers compile from C++ (-pedantic -Werror), with C linkage.
#include <libtrack/libtrack.h>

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
    assert_string_equal(lt_strerror(LT_ERROR_NULL),
                        "A required pointer is NULL");
}

int
main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cpp),
    };

    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
