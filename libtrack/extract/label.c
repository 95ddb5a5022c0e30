/* libtrack: 8-connected component labelling on runs.
 *
 * Each row's runs of set pixels are numbered in raster order and joined by
 * union-find to the runs of the row above that touch them (8-connectivity:
 * a run above touches if it reaches one pixel past either end).  A union
 * keeps the smaller index as the root, so a component's root is its first
 * run in raster order, which holds its first pixel: numbering the roots in
 * run order numbers the components in raster order of their first pixel
 * with no sort.  The work is proportional to the number of runs, not of
 * pixels, once the runs are found; a bit-plane row gives up its runs 64
 * pixels at a time with count-trailing-zeros.
 */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "extract-private.h"

int64_t
lt_labeller_worst_runs(int width, int height)
{
    return (int64_t)((width + 1) / 2) * height;
}

void
lt_labeller_release(lt_labeller *lb)
{
    if (!lb)
        return;
    free(lb->x0);
    free(lb->x1);
    free(lb->parent);
    free(lb->row_start);
    free(lb->comps);
    memset(lb, 0, sizeof *lb);
}

int
lt_labeller_init(lt_labeller *lb, int width, int height, int max_runs)
{
    /* No more components than 2 x 2 blocks: a block's pixels all touch. */
    int64_t worst = (int64_t)((width + 1) / 2) * ((height + 1) / 2);
    size_t nr = max_runs > 0 ? (size_t)max_runs : 1;
    size_t nc = (int64_t)nr < worst ? nr : (size_t)worst;

    memset(lb, 0, sizeof *lb);
    lb->width = width;
    lb->height = height;
    lb->max_runs = (int)nr;
    lb->x0 = malloc(nr * sizeof *lb->x0);
    lb->x1 = malloc(nr * sizeof *lb->x1);
    lb->parent = malloc(nr * sizeof *lb->parent);
    lb->row_start = malloc(((size_t)height + 1) * sizeof *lb->row_start);
    lb->comps = malloc(nc * sizeof *lb->comps);
    if (!lb->x0 || !lb->x1 || !lb->parent || !lb->row_start || !lb->comps) {
        lt_labeller_release(lb);
        return LT_ERROR_NO_MEMORY;
    }
    return LT_OK;
}

static inline int32_t
find_root(int32_t *parent, int32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]]; /* path halving */
        x = parent[x];
    }
    return x;
}

static inline void
unite(int32_t *parent, int32_t a, int32_t b)
{
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a < b)
        parent[b] = a;
    else if (b < a)
        parent[a] = b;
}

/* Joins the runs c0..c1-1 of a row to the touching runs p0..p1-1 of the
 * row above.  Both lists are sorted and disjoint, so a merge visits each
 * touching pair once: the run that ends first cannot touch anything past
 * the other. */
static void
connect_rows(lt_labeller *lb, int p0, int p1, int c0, int c1)
{
    const uint16_t *x0 = lb->x0, *x1 = lb->x1;
    int i = p0, j = c0;

    while (i < p1 && j < c1) {
        if (x1[i] + 1 < x0[j]) {
            i++;
        } else if (x1[j] + 1 < x0[i]) {
            j++;
        } else {
            unite(lb->parent, i, j);
            if (x1[i] < x1[j])
                i++;
            else
                j++;
        }
    }
}

static inline void
add_run(lt_labeller *lb, int *n, int s, int e)
{
    lb->x0[*n] = (uint16_t)s;
    lb->x1[*n] = (uint16_t)e;
    lb->parent[*n] = *n;
    (*n)++;
}

/* Appends the runs of one bit-plane row. */
static void
runs_of_bits(lt_labeller *lb, const uint64_t *w, int nw, int *n)
{
    bool open = false;
    int start = 0;

    for (int i = 0; i < nw; i++) {
        uint64_t b = w[i];
        int base = 64 * i, z, s, e;

        if (open) {
            if (b == ~0ull)
                continue;
            z = __builtin_ctzll(~b);
            add_run(lb, n, start, base + z - 1);
            open = false;
            b &= ~0ull << z; /* the bits below z were the run's */
        }
        while (b) {
            uint64_t zeros;

            s = __builtin_ctzll(b);
            zeros = ~b & (~0ull << s);
            if (!zeros) {
                open = true;
                start = base + s;
                break;
            }
            e = __builtin_ctzll(zeros);
            add_run(lb, n, base + s, base + e - 1);
            b &= ~0ull << e;
        }
    }
    /* Padding bits are 0, so only a row that fills its last word ends in an
     * open run. */
    if (open)
        add_run(lb, n, start, lb->width - 1);
}

static void
runs_of_bytes(lt_labeller *lb, const uint8_t *row, int *n)
{
    int w = lb->width, x = 0;

    for (;;) {
        int s;

        while (x < w && !row[x])
            x++;
        if (x == w)
            return;
        s = x;
        while (x < w && row[x])
            x++;
        add_run(lb, n, s, x - 1);
    }
}

int64_t
lt_count_runs_bytes(const uint8_t *src, int stride, int width, int height)
{
    int64_t n = 0;

    for (int y = 0; y < height; y++) {
        const uint8_t *row = src + (size_t)y * stride;

        n += row[0] != 0;
        for (int x = 1; x < width; x++)
            n += row[x] && !row[x - 1];
    }
    return n;
}

/* Numbers the roots in run order, turns parent[] into 1-based labels and
 * fills comps[]. */
static int
resolve(lt_labeller *lb)
{
    int32_t *parent = lb->parent;
    int nc = 0;

    for (int y = 0; y < lb->height; y++) {
        for (int r = lb->row_start[y]; r < lb->row_start[y + 1]; r++) {
            int32_t p = parent[r];
            int x0 = lb->x0[r], x1 = lb->x1[r];
            lt_comp *c;

            if (p == r) {
                c = &lb->comps[nc];
                c->x0 = (uint16_t)x0;
                c->x1 = (uint16_t)x1;
                c->y0 = c->y1 = (uint16_t)y;
                c->area = x1 - x0 + 1;
                c->slot = LT_SLOT_DROPPED;
                parent[r] = ++nc;
            } else {
                /* p < r was numbered already: parent[p] is its label. */
                int32_t lab = parent[p];

                c = &lb->comps[lab - 1];
                if (x0 < c->x0)
                    c->x0 = (uint16_t)x0;
                if (x1 > c->x1)
                    c->x1 = (uint16_t)x1;
                c->y1 = (uint16_t)y;
                c->area += x1 - x0 + 1;
                parent[r] = lab;
            }
        }
    }
    lb->ncomps = nc;
    return nc;
}

int
lt_labeller_run_bits(lt_labeller *lb, const uint64_t *plane)
{
    int nw = lt_bits_words(lb->width), n = 0, prev = 0;

    for (int y = 0; y < lb->height; y++) {
        lb->row_start[y] = n;
        runs_of_bits(lb, plane + (size_t)y * nw, nw, &n);
        if (y > 0)
            connect_rows(lb, prev, lb->row_start[y], lb->row_start[y], n);
        prev = lb->row_start[y];
    }
    lb->row_start[lb->height] = n;
    lb->nruns = n;
    return resolve(lb);
}

int
lt_labeller_run_bytes(lt_labeller *lb, const uint8_t *src, int stride)
{
    int n = 0, prev = 0;

    for (int y = 0; y < lb->height; y++) {
        lb->row_start[y] = n;
        runs_of_bytes(lb, src + (size_t)y * stride, &n);
        if (y > 0)
            connect_rows(lb, prev, lb->row_start[y], lb->row_start[y], n);
        prev = lb->row_start[y];
    }
    lb->row_start[lb->height] = n;
    lb->nruns = n;
    return resolve(lb);
}

void
lt_labeller_moments(const lt_labeller *lb, int64_t *sx, int64_t *sy,
                    int nslots)
{
    if (nslots <= 0)
        return;
    memset(sx, 0, (size_t)nslots * sizeof *sx);
    memset(sy, 0, (size_t)nslots * sizeof *sy);
    for (int y = 0; y < lb->height; y++) {
        for (int r = lb->row_start[y]; r < lb->row_start[y + 1]; r++) {
            int slot = lb->comps[lb->parent[r] - 1].slot;
            int64_t x0 = lb->x0[r], x1 = lb->x1[r], len = x1 - x0 + 1;

            if (slot < 0)
                continue;
            /* x0 + ... + x1; the product is always even. */
            sx[slot] += (x0 + x1) * len / 2;
            sy[slot] += (int64_t)y * len;
        }
    }
}

void
lt_comp_to_blob(const lt_comp *c, int64_t sx, int64_t sy, lt_blob *out)
{
    out->x = c->x0;
    out->y = c->y0;
    out->width = c->x1 - c->x0 + 1;
    out->height = c->y1 - c->y0 + 1;
    out->area = c->area;
    /* As OpenCV does: exact integer sums, one division each. */
    out->cx = (double)sx / c->area;
    out->cy = (double)sy / c->area;
}

int
lt_label(const lt_image *src, int32_t *labels, lt_blob *blobs, int max_blobs)
{
    lt_labeller lb;
    int64_t nruns, *sx = NULL, *sy = NULL;
    int ret, n, nslots;

    ret = lt_check_image(__func__, "src", src, LT_FORMAT_GRAY8);
    if (ret < 0)
        return ret;
    if ((int64_t)src->width * src->height > INT_MAX)
        return lt_fail(LT_ERROR_SIZE, "lt_label: src is %dx%d, more than "
                       "%d pixels", src->width, src->height, INT_MAX);
    if (max_blobs < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_label: max_blobs %d is negative",
                       max_blobs);
    if (max_blobs > 0 && !blobs)
        return lt_fail(LT_ERROR_NULL, "lt_label: blobs is NULL");

    nruns = lt_count_runs_bytes(src->data, src->stride, src->width,
                                src->height);
    if (lt_labeller_init(&lb, src->width, src->height, (int)nruns) < 0)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_label: no memory for %lld "
                       "runs", (long long)nruns);
    n = lt_labeller_run_bytes(&lb, src->data, src->stride);

    nslots = n < max_blobs ? n : max_blobs;
    if (nslots > 0) {
        sx = malloc((size_t)nslots * sizeof *sx);
        sy = malloc((size_t)nslots * sizeof *sy);
        if (!sx || !sy) {
            ret = lt_fail(LT_ERROR_NO_MEMORY, "lt_label: no memory for %d "
                          "blobs", nslots);
            goto out;
        }
    }
    for (int i = 0; i < nslots; i++)
        lb.comps[i].slot = i;
    lt_labeller_moments(&lb, sx, sy, nslots);
    for (int i = 0; i < nslots; i++)
        lt_comp_to_blob(&lb.comps[i], sx[i], sy[i], &blobs[i]);

    if (labels) {
        for (int y = 0; y < src->height; y++) {
            int32_t *row = labels + (size_t)y * src->width;

            memset(row, 0, (size_t)src->width * sizeof *row);
            for (int r = lb.row_start[y]; r < lb.row_start[y + 1]; r++)
                for (int x = lb.x0[r]; x <= lb.x1[r]; x++)
                    row[x] = lb.parent[r];
        }
    }
    ret = n;
out:
    free(sx);
    free(sy);
    lt_labeller_release(&lb);
    return ret;
}
