/* The kernel table (libtrack/kernels.c): every set this build has has a
 * whole table, with its own kernels or the documented fallbacks (AVX-512
 * runs AVX2's luma, every set the C saturation image); sets the build
 * lacks have none; the active table follows lt_simd_select(). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernels.h"
#include "lt-test.h"

static const lt_simd all_sets[] = { LT_SIMD_C, LT_SIMD_SSE2, LT_SIMD_AVX2,
                                    LT_SIMD_AVX512, LT_SIMD_NEON };
#define NSETS (sizeof all_sets / sizeof all_sets[0])

/* Which sets this build carries, from its configuration. */
static bool
built(lt_simd s)
{
    switch (s) {
    case LT_SIMD_C: return true;
    case LT_SIMD_SSE2: return LT_HAVE_SSE2;
    case LT_SIMD_AVX2: return LT_HAVE_AVX2;
    case LT_SIMD_AVX512: return LT_HAVE_AVX512;
    case LT_SIMD_NEON: return LT_HAVE_NEON;
    default: return false;
    }
}

static void
test_tables(void **state)
{
    (void)state;
    assert_null(lt_kernels_of(LT_SIMD_AUTO));
    assert_null(lt_kernels_of(LT_SIMD_COUNT));
    assert_null(lt_kernels_of((lt_simd)-1));
    for (size_t i = 0; i < NSETS; i++) {
        const lt_kernels *k = lt_kernels_of(all_sets[i]);

        if (!built(all_sets[i])) {
            assert_null(k);
            continue;
        }
        assert_non_null(k);
        assert_int_equal(k->simd, all_sets[i]);
        assert_non_null(k->sad_map);
        assert_non_null(k->satmask_row);
        assert_non_null(k->saturation_row);
        assert_non_null(k->luma_rect);
        /* No SIMD saturation image yet: C in every set. */
        assert_ptr_equal(k->saturation_row, lt_saturation_row_c);
    }
}

/* Each set's own kernels, and the fallbacks written out in kernels.c. */
static void
test_entries(void **state)
{
    const lt_kernels *k = lt_kernels_of(LT_SIMD_C);

    (void)state;
    assert_ptr_equal(k->sad_map, lt_sad_map_c);
    assert_ptr_equal(k->satmask_row, lt_satmask_row_c);
    assert_ptr_equal(k->luma_rect, lt_luma_rect_c);
#if LT_HAVE_SSE2
    k = lt_kernels_of(LT_SIMD_SSE2);
    assert_ptr_equal(k->sad_map, lt_sad_map_sse2);
    assert_ptr_equal(k->satmask_row, lt_satmask_row_sse2);
    assert_ptr_equal(k->luma_rect, lt_luma_rect_sse2);
#endif
#if LT_HAVE_AVX2
    k = lt_kernels_of(LT_SIMD_AVX2);
    assert_ptr_equal(k->sad_map, lt_sad_map_avx2);
    assert_ptr_equal(k->satmask_row, lt_satmask_row_avx2);
    assert_ptr_equal(k->luma_rect, lt_luma_rect_avx2);
#endif
#if LT_HAVE_AVX512
    k = lt_kernels_of(LT_SIMD_AVX512);
    assert_ptr_equal(k->sad_map, lt_sad_map_avx512);
    assert_ptr_equal(k->satmask_row, lt_satmask_row_avx512);
    assert_ptr_equal(k->luma_rect, lt_luma_rect_avx2);
#endif
#if LT_HAVE_NEON
    k = lt_kernels_of(LT_SIMD_NEON);
    assert_ptr_equal(k->sad_map, lt_sad_map_neon);
    assert_ptr_equal(k->satmask_row, lt_satmask_row_neon);
    assert_ptr_equal(k->luma_rect, lt_luma_rect_neon);
#endif
}

/* The active table is the selected set's, at once. */
static void
test_active_follows_select(void **state)
{
    (void)state;
    assert_ptr_equal(lt_kernels_active(), lt_kernels_of(lt_simd_active()));
    for (size_t i = 0; i < NSETS; i++) {
        if (!lt_simd_available(all_sets[i]))
            continue;
        assert_int_equal(lt_simd_select(all_sets[i]), LT_OK);
        assert_ptr_equal(lt_kernels_active(), lt_kernels_of(all_sets[i]));
        assert_int_equal(lt_kernels_active()->simd, all_sets[i]);
    }
    assert_int_equal(lt_simd_select(LT_SIMD_AUTO), LT_OK);
    assert_ptr_equal(lt_kernels_active(), lt_kernels_of(lt_simd_active()));
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_entries),
        cmocka_unit_test(test_active_follows_select),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
