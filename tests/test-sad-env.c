/* LIBTRACK_SIMD, read once when libtrack first needs a kernel set: each
 * value is tried in a child forked before this process makes any libtrack
 * call that would choose a set, so every child chooses afresh.  A child
 * reports the set it got and what libtrack wrote on stderr. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

typedef struct {
    int simd;        /* the set in use, or -1 */
    int search_ok;   /* a search with it returned LT_OK */
    char err[256];   /* stderr */
} report;

/* In a fresh child: sets LIBTRACK_SIMD to value (unset if NULL), and
 * reports what libtrack chose. */
static report
try_value(const char *value)
{
    int out[2], err[2];
    pid_t pid;
    report r;
    ssize_t len = 0, got;
    int status;

    memset(&r, 0, sizeof r);
    assert_int_equal(pipe(out), 0);
    assert_int_equal(pipe(err), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        uint8_t frame[32 * 32] = { 0 }, tmpl[8 * 8] = { 0 };
        lt_image img;
        lt_match m;
        report c;

        memset(&c, 0, sizeof c);
        if (value)
            setenv("LIBTRACK_SIMD", value, 1);
        else
            unsetenv("LIBTRACK_SIMD");
        dup2(err[1], 2);
        c.simd = (int)lt_simd_active();
        lt_image_init(&img, frame, 32, 32, 32, LT_FORMAT_GRAY8);
        c.search_ok = lt_sad_search(&img, tmpl, 8, 8, 16, 16, 8, &m) ==
                      LT_OK && m.sad == 0 && m.dx == 0 && m.dy == 0;
        if (write(out[1], &c, sizeof c) != (ssize_t)sizeof c)
            _exit(2);
        _exit(0);
    }
    close(out[1]);
    close(err[1]);
    assert_int_equal(read(out[0], &r, sizeof r), (ssize_t)sizeof r);
    memset(r.err, 0, sizeof r.err);
    while ((got = read(err[0], r.err + len, sizeof r.err - 1 - len)) > 0)
        len += got;
    close(out[0]);
    close(err[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return r;
}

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

static void
test_named_sets(void **state)
{
    int refused = 0;

    (void)state;
    for (int s = LT_SIMD_C; s < LT_SIMD_COUNT; s++) {
        const char *name = lt_simd_name((lt_simd)s);
        report r = try_value(name);
        char want[256];

        assert_true(r.search_ok);
        if (lt_simd_available((lt_simd)s)) {
            assert_int_equal(r.simd, s);
            assert_string_equal(r.err, "");
        } else {
            /* Refused with a message; the C kernels are used. */
            assert_int_equal(r.simd, LT_SIMD_C);
            snprintf(want, sizeof want, "libtrack: LIBTRACK_SIMD=%s is not "
                     "available on this CPU or in this build; using the C "
                     "kernels\n", name);
            assert_string_equal(r.err, want);
            refused++;
        }
    }
    /* x86-64 builds lack NEON, AArch64 ones the x86 sets. */
    assert_true(refused >= 1);
}

static void
test_auto_and_bad(void **state)
{
    report r;

    (void)state;
    r = try_value(NULL);
    assert_int_equal(r.simd, fastest());
    assert_string_equal(r.err, "");
    r = try_value("");
    assert_int_equal(r.simd, fastest());
    assert_string_equal(r.err, "");
    r = try_value("auto");
    assert_int_equal(r.simd, fastest());
    assert_string_equal(r.err, "");
    r = try_value("AVX2");
    assert_int_equal(r.simd, LT_SIMD_C);
    assert_string_equal(r.err, "libtrack: LIBTRACK_SIMD=AVX2 is not one of "
                        "c, sse2, avx2, avx512, neon, auto; using the C "
                        "kernels\n");
    assert_true(r.search_ok);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_named_sets),
        cmocka_unit_test(test_auto_and_bad),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
