/* LIBTRACK_SIMD, read once when libtrack first needs a kernel set.  Each run
 * of this program tests one value, given as its argument ("--unset" for
 * none): main() sets the variable before any libtrack call, so the choice
 * is made afresh, and libtrack's stderr is captured while it chooses.
 * tests/meson.build runs it once per value. */
#define _DEFAULT_SOURCE
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

static const char *value; /* NULL: unset */

static lt_simd
fastest(void)
{
    static const lt_simd order[] = { LT_SIMD_AVX512, LT_SIMD_AVX2,
                                     LT_SIMD_SSE2, LT_SIMD_NEON };

    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
        if (lt_simd_available(order[i]))
            return order[i];
    return LT_SIMD_C;
}

/* What libtrack must choose for value, and what it must say. */
static lt_simd
expected(char *msg, size_t size)
{
    msg[0] = 0;
    if (!value || !*value || strcmp(value, "auto") == 0)
        return fastest();
    for (int s = LT_SIMD_C; s < LT_SIMD_COUNT; s++) {
        if (strcmp(value, lt_simd_name((lt_simd)s)) != 0)
            continue;
        if (lt_simd_available((lt_simd)s))
            return (lt_simd)s;
        snprintf(msg, size, "libtrack: LIBTRACK_SIMD=%s is not available on "
                 "this CPU or in this build; using the C kernels\n", value);
        return LT_SIMD_C;
    }
    snprintf(msg, size, "libtrack: LIBTRACK_SIMD=%s is not one of c, sse2, "
             "avx2, avx512, neon, auto; using the C kernels\n", value);
    return LT_SIMD_C;
}

static void
test_choice(void **state)
{
    uint8_t frame[32 * 32] = { 0 }, tmpl[8 * 8] = { 0 };
    char want_msg[256], got_msg[256] = { 0 };
    int fds[2], saved;
    lt_simd want, got;
    lt_image img;
    lt_match m;
    ssize_t len;

    (void)state;
    /* lt_simd_available() and lt_simd_name() do not choose a set. */
    want = expected(want_msg, sizeof want_msg);

    assert_int_equal(pipe(fds), 0);
    assert_int_equal(fcntl(fds[0], F_SETFL, O_NONBLOCK), 0);
    fflush(stderr);
    saved = dup(2);
    assert_true(saved >= 0);
    assert_int_equal(dup2(fds[1], 2), 2);
    got = lt_simd_active();
    assert_int_equal(dup2(saved, 2), 2);
    close(saved);
    close(fds[1]);
    len = read(fds[0], got_msg, sizeof got_msg - 1);
    close(fds[0]);
    got_msg[len > 0 ? len : 0] = 0;

    assert_string_equal(got_msg, want_msg);
    assert_int_equal(got, want);
    /* Chosen once: asking again says nothing more and changes nothing. */
    assert_int_equal(lt_simd_active(), want);
    /* The chosen set searches. */
    lt_image_init(&img, frame, 32, 32, 32, LT_FORMAT_GRAY8);
    assert_int_equal(lt_sad_search(&img, tmpl, 8, 8, 16, 16, 8, &m), LT_OK);
    assert_int_equal(m.sad, 0);
    assert_int_equal(m.dx, 0);
    assert_int_equal(m.candidates, 81);
}

int
main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_choice),
    };

    if (argc != 2) {
        fprintf(stderr, "usage: %s VALUE|--unset\n", argv[0]);
        return 2;
    }
    value = strcmp(argv[1], "--unset") == 0 ? NULL : argv[1];
    if (value)
        setenv("LIBTRACK_SIMD", value, 1);
    else
        unsetenv("LIBTRACK_SIMD");
    return cmocka_run_group_tests(tests, NULL, NULL);
}
