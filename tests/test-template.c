/* Tests of the template and its update in 8.8 fixed point. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "template-private.h"

#define FW 40
#define FH 30

static uint8_t frame_px[FH][FW];

static void
fill_frame(uint8_t v)
{
    memset(frame_px, v, sizeof frame_px);
}

static lt_image
frame_view(void)
{
    lt_image img;

    lt_image_init(&img, &frame_px[0][0], FW, FW, FH, LT_FORMAT_GRAY8);
    return img;
}

static void
test_new_checks(void **state)
{
    lt_template *t = (lt_template *)1;

    (void)state;
    assert_int_equal(lt_template_new(0, &t), LT_ERROR_SIZE);
    assert_null(t);
    assert_int_equal(lt_template_new(256, &t), LT_ERROR_SIZE);
    assert_int_equal(lt_template_new(8, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_template_new(255, &t), LT_OK);
    assert_int_equal(t->size, 255);
    lt_template_free(t);
    lt_template_free(NULL);
}

static void
test_set_copies_patch(void **state)
{
    lt_template *t;
    lt_image img = frame_view();

    (void)state;
    for (int y = 0; y < FH; y++)
        for (int x = 0; x < FW; x++)
            frame_px[y][x] = (uint8_t)(x * 7 + y * 13);
    assert_int_equal(lt_template_new(5, &t), LT_OK);
    assert_int_equal(lt_template_set(t, &img, 3, 4), LT_OK);
    for (int y = 0; y < 5; y++) {
        for (int x = 0; x < 5; x++) {
            assert_int_equal(t->pixels[y * 5 + x], frame_px[4 + y][3 + x]);
            assert_int_equal(t->acc[y * 5 + x], frame_px[4 + y][3 + x] << 8);
        }
    }
    /* The last position that fits, and one past it on each axis. */
    assert_int_equal(lt_template_set(t, &img, FW - 5, FH - 5), LT_OK);
    assert_int_equal(lt_template_set(t, &img, FW - 4, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_template_set(t, &img, 0, FH - 4), LT_ERROR_RANGE);
    assert_int_equal(lt_template_set(t, &img, -1, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_template_set(NULL, &img, 0, 0), LT_ERROR_NULL);
    assert_int_equal(lt_template_set(t, NULL, 0, 0), LT_ERROR_NULL);
    img.format = LT_FORMAT_RGB;
    assert_int_equal(lt_template_set(t, &img, 0, 0), LT_ERROR_FORMAT);
    lt_template_free(t);
}

/* One update from 100 towards 200 and from 200 towards 100 with a = 0.025:
 * A = round(0.025 * 65536) = 1638; 1638 * 25600 / 65536 = 639.84 -> 640. */
static void
test_update_exact_values(void **state)
{
    lt_template *t;
    lt_image img = frame_view();

    (void)state;
    assert_int_equal(lt_template_new(4, &t), LT_OK);
    fill_frame(100);
    assert_int_equal(lt_template_set(t, &img, 0, 0), LT_OK);
    fill_frame(200);
    assert_int_equal(lt_template_update(t, &img, 0, 0, 0.025), LT_OK);
    for (int i = 0; i < 16; i++) {
        assert_int_equal(t->acc[i], 25600 + 640);
        assert_int_equal(t->pixels[i], 103);   /* (26240 + 128) >> 8 */
    }
    assert_int_equal(lt_template_set(t, &img, 0, 0), LT_OK);
    fill_frame(100);
    assert_int_equal(lt_template_update(t, &img, 0, 0, 0.025), LT_OK);
    for (int i = 0; i < 16; i++) {
        assert_int_equal(t->acc[i], 51200 - 640);
        assert_int_equal(t->pixels[i], 198);   /* (50560 + 128) >> 8 */
    }
    lt_template_free(t);
}

static void
test_update_limits_of_a(void **state)
{
    lt_template *t;
    lt_image img = frame_view();

    (void)state;
    assert_int_equal(lt_template_new(6, &t), LT_OK);
    fill_frame(37);
    assert_int_equal(lt_template_set(t, &img, 2, 2), LT_OK);
    fill_frame(250);
    /* a = 0 keeps the template, a = 1 replaces it. */
    assert_int_equal(lt_template_update(t, &img, 2, 2, 0.0), LT_OK);
    assert_int_equal(t->pixels[0], 37);
    assert_int_equal(t->acc[35], 37 << 8);
    assert_int_equal(lt_template_update(t, &img, 2, 2, 1.0), LT_OK);
    assert_int_equal(t->pixels[0], 250);
    assert_int_equal(t->acc[35], 250 << 8);
    /* Out of range, NaN, and a patch out of the frame are refused and leave
     * the template alone. */
    fill_frame(0);
    assert_int_equal(lt_template_update(t, &img, 2, 2, -0.001), LT_ERROR_RANGE);
    assert_int_equal(lt_template_update(t, &img, 2, 2, 1.001), LT_ERROR_RANGE);
    assert_int_equal(lt_template_update(t, &img, 2, 2, (double)NAN),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_template_update(t, &img, FW - 5, 0, 0.5),
                     LT_ERROR_RANGE);
    assert_int_equal(t->pixels[0], 250);
    assert_true(strstr(lt_last_error(), "lt_template_update") != NULL);
    lt_template_free(t);
}

/* a = 0.005 still moves a template one grey level away: plain 8-bit
 * rounding (round(0.005 * 1) = 0) would freeze it.  In 8.8 fixed point the
 * first step is round(328 * 256 / 65536) = 1/256 of a level, and the 8-bit
 * rounding reaches 101 on the 128th frame (worked out independently of this
 * code, by iterating the documented formula). */
static void
test_small_a_still_moves(void **state)
{
    lt_template *t;
    lt_image img = frame_view();
    int flip = -1;

    (void)state;
    assert_int_equal(lt_template_new(3, &t), LT_OK);
    fill_frame(100);
    assert_int_equal(lt_template_set(t, &img, 0, 0), LT_OK);
    fill_frame(101);
    for (int k = 1; k <= 400 && flip < 0; k++) {
        assert_int_equal(lt_template_update(t, &img, 0, 0, 0.005), LT_OK);
        if (k == 1)
            assert_int_equal(t->acc[4], 25601);
        if (t->pixels[4] == 101)
            flip = k;
    }
    assert_int_equal(flip, 128);
    assert_int_equal(t->acc[4], 25728);
    lt_template_free(t);
}

/* The update's arithmetic, as its definition reads: d = a * (256 p - acc)
 * in 64 bits, rounded to 1/65536, halves away from zero. */
static uint16_t
blend_oracle(uint16_t acc, uint8_t p, int32_t a_q16)
{
    int64_t d = (int64_t)a_q16 * ((int32_t)(p << 8) - acc);
    int64_t step = d >= 0 ? (d + 32768) >> 16 : -((-d + 32768) >> 16);

    return (uint16_t)(acc + step);
}

/* lt_template_blend_rect() against the 64-bit definition for every
 * accumulator value 0..65280 and every pixel, at the extreme rates and a
 * few others (the accumulators of a 256-wide template row, one value a
 * row, against a row of every pixel value). */
static void
test_blend_every_value(void **state)
{
    static const int32_t rates[] = { 0, 1, 2, 3277, 6554, 32768, 43691,
                                     65535, 65536 };
    static uint16_t acc[256], want[256];
    static uint8_t pix[256], src[256];

    (void)state;
    for (int x = 0; x < 256; x++)
        src[x] = (uint8_t)x;
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
        for (int32_t v = 0; v <= 65280; v++) {
            for (int x = 0; x < 256; x++) {
                acc[x] = (uint16_t)v;
                want[x] = blend_oracle((uint16_t)v, src[x], rates[r]);
            }
            lt_template_blend_rect(acc, pix, 256, 1, src, 256, rates[r]);
            for (int x = 0; x < 256; x++) {
                if (acc[x] != want[x])
                    fail_msg("a_q16 %d, acc %d, pixel %d: %d, not %d",
                             rates[r], v, x, acc[x], want[x]);
                if (pix[x] != (want[x] + 128) >> 8)
                    fail_msg("a_q16 %d, acc %d, pixel %d: grey %d, not %d",
                             rates[r], v, x, pix[x], (want[x] + 128) >> 8);
            }
        }
    }
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_new_checks),
        cmocka_unit_test(test_set_copies_patch),
        cmocka_unit_test(test_update_exact_values),
        cmocka_unit_test(test_update_limits_of_a),
        cmocka_unit_test(test_small_a_still_moves),
        cmocka_unit_test(test_blend_every_value),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
