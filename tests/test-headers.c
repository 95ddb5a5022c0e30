/* The public headers compile alone as C99 with -pedantic -Werror (the build
 * gives this file those flags), and the library links against them. */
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
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_c99),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
