/* Helpers shared by the tests (see lt-test.h). */
#define _DEFAULT_SOURCE
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "lt-test.h"

void
lt_rng_seed(lt_rng *r, uint64_t seed)
{
    r->s = seed ? seed : 0x9e3779b97f4a7c15ull;
}

uint32_t
lt_rng_u32(lt_rng *r)
{
    uint64_t x = r->s;

    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    r->s = x;
    return (uint32_t)((x * 0x2545f4914f6cdd1dull) >> 32);
}

int
lt_rng_range(lt_rng *r, int lo, int hi)
{
    uint32_t span = (uint32_t)(hi - lo) + 1u;

    return lo + (int)(span ? lt_rng_u32(r) % span : lt_rng_u32(r));
}

void
lt_rng_fill(lt_rng *r, uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        p[i] = (uint8_t)lt_rng_u32(r);
}

static size_t
page_size(void)
{
    return (size_t)sysconf(_SC_PAGESIZE);
}

static size_t
mapped_size(size_t size)
{
    size_t pg = page_size();

    return ((size + pg - 1) / pg + 2) * pg;
}

uint8_t *
lt_page_end_alloc(size_t size)
{
    size_t pg = page_size();
    size_t total = mapped_size(size);
    uint8_t *base = mmap(NULL, total, PROT_READ | PROT_WRITE,
                         MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);

    if (base == MAP_FAILED)
        abort();
    mprotect(base, pg, PROT_NONE);
    mprotect(base + total - pg, pg, PROT_NONE);
    return base + total - pg - size;
}

void
lt_page_end_free(uint8_t *p, size_t size)
{
    size_t pg = page_size();
    size_t total = mapped_size(size);
    uint8_t *end = p + size + pg;

    if (p)
        munmap(end - total, total);
}
