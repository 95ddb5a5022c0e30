/* Tests of the shared pieces: error texts and messages, formats, image
 * checks and the conversion to grey. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

static void
test_strerror(void **state)
{
    (void)state;
    assert_string_equal(lt_strerror(LT_OK), "Success");
    assert_string_equal(lt_strerror(LT_ERROR_STRIDE),
                        "A stride is smaller than a row");
    /* Every code has its own text; unknown codes get a fixed one. */
    for (int a = LT_ERROR_PARSE; a <= LT_OK; a++)
        for (int b = a + 1; b <= LT_OK; b++)
            assert_string_not_equal(lt_strerror(a), lt_strerror(b));
    assert_string_equal(lt_strerror(-1000), "Unknown error");
    assert_string_equal(lt_strerror(5), "Unknown error");
    assert_string_equal(lt_version(), "0.1.0");
}

/* lt_set_error(): the message lt_last_error() gives, formatted and cut to
 * 255 bytes, the code returned unchanged, "" for a NULL format, and one
 * message per thread (a later one replaces it). */
static void
test_set_error(void **state)
{
    char longer[400];
    /* Through a pointer, which has no format attribute, for the NULL. */
    int (*set)(int, const char *, ...) = lt_set_error;

    (void)state;
    assert_int_equal(lt_set_error(LT_ERROR_RANGE, "my_fn: n %d is %s", -3,
                                  "negative"), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "my_fn: n -3 is negative");
    assert_int_equal(lt_set_error(-77, "%s", "other"), -77);
    assert_string_equal(lt_last_error(), "other");
    memset(longer, 'a', sizeof longer - 1);
    longer[sizeof longer - 1] = '\0';
    assert_int_equal(lt_set_error(LT_ERROR_IO, "%s", longer), LT_ERROR_IO);
    assert_int_equal((int)strlen(lt_last_error()), 255);
    assert_memory_equal(lt_last_error(), longer, 255);
    assert_int_equal(set(LT_ERROR_NULL, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "");
    /* libtrack's own checks write the same message. */
    assert_int_equal(lt_image_check(NULL), LT_ERROR_NULL);
    assert_true(strstr(lt_last_error(), "lt_image_check") != NULL);
}

static void
test_formats(void **state)
{
    static const struct {
        lt_format f;
        int bpp, r, g, b;
    } fmts[] = {
        { LT_FORMAT_RGB, 3, 0, 1, 2 },  { LT_FORMAT_BGR, 3, 2, 1, 0 },
        { LT_FORMAT_RGBX, 4, 0, 1, 2 }, { LT_FORMAT_BGRX, 4, 2, 1, 0 },
        { LT_FORMAT_XRGB, 4, 1, 2, 3 }, { LT_FORMAT_XBGR, 4, 3, 2, 1 },
        { LT_FORMAT_RGBA, 4, 0, 1, 2 }, { LT_FORMAT_BGRA, 4, 2, 1, 0 },
        { LT_FORMAT_ARGB, 4, 1, 2, 3 }, { LT_FORMAT_ABGR, 4, 3, 2, 1 },
    };
    int r, g, b;

    (void)state;
    assert_int_equal(lt_format_bpp(LT_FORMAT_GRAY8), 1);
    assert_int_equal(lt_format_bpp(LT_FORMAT_COUNT), LT_ERROR_FORMAT);
    assert_int_equal(lt_format_bpp((lt_format)-1), LT_ERROR_FORMAT);
    for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; i++) {
        assert_int_equal(lt_format_bpp(fmts[i].f), fmts[i].bpp);
        assert_int_equal(lt_format_rgb_offsets(fmts[i].f, &r, &g, &b), LT_OK);
        assert_int_equal(r, fmts[i].r);
        assert_int_equal(g, fmts[i].g);
        assert_int_equal(b, fmts[i].b);
    }
    assert_int_equal(lt_format_rgb_offsets(LT_FORMAT_GRAY8, &r, &g, &b),
                     LT_ERROR_FORMAT);
    assert_true(strstr(lt_last_error(), "lt_format_rgb_offsets") != NULL);
}

static void
test_image_check(void **state)
{
    uint8_t px[64];
    lt_image img;

    (void)state;
    assert_int_equal(lt_image_check(NULL), LT_ERROR_NULL);
    lt_image_init(&img, px, 8, 8, 8, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_OK);
    lt_image_init(&img, NULL, 8, 8, 8, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_ERROR_NULL);
    lt_image_init(&img, px, 7, 8, 8, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_ERROR_STRIDE);
    assert_string_equal(lt_last_error(), "lt_image_check: image stride 7 is "
                        "smaller than a row of 8 bytes");
    lt_image_init(&img, px, 8, 2, 2, LT_FORMAT_RGBA);
    assert_int_equal(lt_image_check(&img), LT_OK);
    lt_image_init(&img, px, 7, 2, 2, LT_FORMAT_RGBA);
    assert_int_equal(lt_image_check(&img), LT_ERROR_STRIDE);
    lt_image_init(&img, px, 8, 0, 2, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_ERROR_SIZE);
    lt_image_init(&img, px, 8, 8, -1, LT_FORMAT_GRAY8);
    assert_int_equal(lt_image_check(&img), LT_ERROR_SIZE);
    lt_image_init(&img, px, 8, 8, 8, (lt_format)99);
    assert_int_equal(lt_image_check(&img), LT_ERROR_FORMAT);
    lt_image_init(NULL, px, 8, 8, 8, LT_FORMAT_GRAY8); /* no crash */
}

/* Two pixels (pure red, then R=10 G=200 B=30) in every RGB-family format,
 * in a padded row; Y = (77 R + 150 G + 29 B + 128) >> 8. */
static void
test_to_gray(void **state)
{
    static const lt_format fmts[] = {
        LT_FORMAT_RGB,  LT_FORMAT_BGR,  LT_FORMAT_RGBX, LT_FORMAT_BGRX,
        LT_FORMAT_XRGB, LT_FORMAT_XBGR, LT_FORMAT_RGBA, LT_FORMAT_BGRA,
        LT_FORMAT_ARGB, LT_FORMAT_ABGR,
    };
    const int want0 = (77 * 255 + 128) >> 8;                     /* 77 */
    const int want1 = (77 * 10 + 150 * 200 + 29 * 30 + 128) >> 8; /* 124 */

    (void)state;
    assert_int_equal(want0, 77);
    assert_int_equal(want1, 124);
    for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; i++) {
        uint8_t src[2][12], dst[2][5];
        int bpp = lt_format_bpp(fmts[i]), r, g, b;
        lt_image img;

        memset(src, 0xee, sizeof src);   /* the padding and X bytes */
        memset(dst, 0x55, sizeof dst);
        lt_format_rgb_offsets(fmts[i], &r, &g, &b);
        for (int y = 0; y < 2; y++) {
            src[y][r] = 255;
            src[y][g] = 0;
            src[y][b] = 0;
            src[y][bpp + r] = 10;
            src[y][bpp + g] = 200;
            src[y][bpp + b] = 30;
        }
        lt_image_init(&img, &src[0][0], 12, 2, 2, fmts[i]);
        assert_int_equal(lt_image_to_gray(&img, &dst[0][0], 5), LT_OK);
        for (int y = 0; y < 2; y++) {
            assert_int_equal(dst[y][0], want0);
            assert_int_equal(dst[y][1], want1);
            assert_int_equal(dst[y][2], 0x55);   /* padding untouched */
        }
        assert_int_equal(lt_image_to_gray(&img, &dst[0][0], 1),
                         LT_ERROR_STRIDE);
        assert_int_equal(lt_image_to_gray(&img, NULL, 5), LT_ERROR_NULL);
    }
    {
        uint8_t g8[2][3] = { { 1, 2, 3 }, { 4, 5, 6 } }, out[2][2];
        lt_image img;

        lt_image_init(&img, &g8[0][0], 3, 2, 2, LT_FORMAT_GRAY8);
        assert_int_equal(lt_image_to_gray(&img, &out[0][0], 2), LT_OK);
        assert_int_equal(out[1][0], 4);
        assert_int_equal(out[1][1], 5);
        assert_int_equal(lt_image_to_gray(NULL, &out[0][0], 2), LT_ERROR_NULL);
    }
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strerror),
        cmocka_unit_test(test_set_error),
        cmocka_unit_test(test_formats),
        cmocka_unit_test(test_image_check),
        cmocka_unit_test(test_to_gray),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
