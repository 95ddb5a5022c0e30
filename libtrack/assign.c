/* libtrack: boxes and the gated assignment (see lt-assign.h).
 *
 * The gated problem becomes a square one of n = max(rows, cols): entry
 * (i, j) is min(cost(i, j) - g, 0) for a real pair, 0 for a padding row or
 * column, and a perfect assignment of least total is found by the
 * Hungarian method with row and column potentials u, v (one Dijkstra-like
 * pass per row over the reduced costs c - u - v >= 0).  A pair whose entry
 * is 0 saves nothing and is dropped, which leaves the total unchanged, so
 * the result is optimal for the gated problem. */
#include <math.h>
#include <stdlib.h>

#include "lt-private.h"

struct lt_assigner {
    int max_n;
    double *m;      /* n x n square costs */
    double *u, *v;  /* potentials: rows 1..n, columns 0..n (0 is virtual) */
    double *minv;   /* per column: least reduced cost reaching it */
    int *p;         /* p[j]: row assigned to column j (1-based, 0 = none) */
    int *way;       /* way[j]: previous column on the augmenting path */
    bool *used;
};

double
lt_box_iou(const lt_box *a, const lt_box *b)
{
    double ix, iy, inter, uni;

    if (!a || !b || !(a->w > 0) || !(a->h > 0) || !(b->w > 0) ||
        !(b->h > 0) || !isfinite(a->x + a->y + a->w + a->h) ||
        !isfinite(b->x + b->y + b->w + b->h))
        return 0.0;
    ix = fmin(a->x + a->w, b->x + b->w) - fmax(a->x, b->x);
    iy = fmin(a->y + a->h, b->y + b->h) - fmax(a->y, b->y);
    if (ix <= 0 || iy <= 0)
        return 0.0;
    inter = ix * iy;
    uni = a->w * a->h + b->w * b->h - inter;
    return uni > 0 ? inter / uni : 0.0;
}

int
lt_box_clip(const lt_box *b, int width, int height, lt_box *out)
{
    double x0, y0, x1, y1;

    if (!b || !out)
        return lt_fail(LT_ERROR_NULL, "lt_box_clip: %s is NULL",
                       b ? "out" : "box");
    if (!isfinite(b->x + b->y + b->w + b->h) || !(b->w > 0) ||
        !(b->h > 0)) {
        out->x = out->y = out->w = out->h = 0;
        return 0;
    }
    x0 = fmax(b->x, 0);
    y0 = fmax(b->y, 0);
    x1 = fmin(b->x + b->w, width);
    y1 = fmin(b->y + b->h, height);
    if (x1 <= x0 || y1 <= y0) {
        out->x = out->y = out->w = out->h = 0;
        return 0;
    }
    out->x = x0;
    out->y = y0;
    out->w = x1 - x0;
    out->h = y1 - y0;
    return 1;
}

void
lt_assigner_free(lt_assigner *a)
{
    if (!a)
        return;
    free(a->m);
    free(a->u);
    free(a->v);
    free(a->minv);
    free(a->p);
    free(a->way);
    free(a->used);
    free(a);
}

int
lt_assigner_new(int max_n, lt_assigner **out)
{
    lt_assigner *a;
    size_t n1;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_assigner_new: out is NULL");
    *out = NULL;
    if (max_n < 1 || max_n > 4096)
        return lt_fail(LT_ERROR_SIZE, "lt_assigner_new: max_n %d is outside "
                       "1..4096", max_n);
    a = calloc(1, sizeof *a);
    if (!a)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_assigner_new: out of memory");
    a->max_n = max_n;
    n1 = (size_t)max_n + 1;
    a->m = calloc((size_t)max_n * (size_t)max_n, sizeof *a->m);
    a->u = calloc(n1, sizeof *a->u);
    a->v = calloc(n1, sizeof *a->v);
    a->minv = calloc(n1, sizeof *a->minv);
    a->p = calloc(n1, sizeof *a->p);
    a->way = calloc(n1, sizeof *a->way);
    a->used = calloc(n1, sizeof *a->used);
    if (!a->m || !a->u || !a->v || !a->minv || !a->p || !a->way ||
        !a->used) {
        lt_assigner_free(a);
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_assigner_new: out of memory "
                       "for %d x %d", max_n, max_n);
    }
    *out = a;
    return LT_OK;
}

/* The least-total perfect assignment of the n x n matrix a->m; a->p[j] is
 * the (1-based) row of column j afterwards. */
static void
hungarian(lt_assigner *a, int n)
{
    double *u = a->u, *v = a->v, *minv = a->minv;
    int *p = a->p, *way = a->way;

    for (int j = 0; j <= n; j++) {
        u[j] = v[j] = 0;
        p[j] = way[j] = 0;
    }
    for (int i = 1; i <= n; i++) {
        int j0 = 0;

        p[0] = i;
        for (int j = 0; j <= n; j++) {
            minv[j] = HUGE_VAL;
            a->used[j] = false;
        }
        do {
            int i0 = p[j0], j1 = 0;
            double delta = HUGE_VAL;

            a->used[j0] = true;
            for (int j = 1; j <= n; j++) {
                double cur;

                if (a->used[j])
                    continue;
                cur = a->m[(size_t)(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= n; j++) {
                if (a->used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            int j1 = way[j0];

            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
}

int
lt_assigner_solve(lt_assigner *a, const double *cost, int rows, int cols,
                  double gate, int *row_match)
{
    int n, pairs = 0;

    if (!a || !row_match || (!cost && rows > 0 && cols > 0))
        return lt_fail(LT_ERROR_NULL, "lt_assigner_solve: %s is NULL",
                       !a ? "assigner" : !row_match ? "row_match" : "cost");
    if (rows < 0 || cols < 0 || rows > a->max_n || cols > a->max_n)
        return lt_fail(LT_ERROR_SIZE, "lt_assigner_solve: %d x %d is outside "
                       "0..%d on a side", rows, cols, a->max_n);
    if (!isfinite(gate))
        return lt_fail(LT_ERROR_RANGE, "lt_assigner_solve: gate %g is not "
                       "finite", gate);
    for (int i = 0; i < rows; i++)
        row_match[i] = -1;
    if (rows == 0 || cols == 0)
        return 0;
    n = rows > cols ? rows : cols;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double c = 0;

            if (i < rows && j < cols) {
                double x = cost[(size_t)i * cols + j];

                /* NaN fails the test: above any gate. */
                c = x < gate ? x - gate : 0;
                /* A cost of -inf would make the sums meaningless. */
                if (!isfinite(c))
                    c = -1e300;
            }
            a->m[(size_t)i * n + j] = c;
        }
    hungarian(a, n);
    for (int j = 1; j <= n; j++) {
        int i = a->p[j] - 1;

        if (i >= 0 && i < rows && j - 1 < cols &&
            a->m[(size_t)i * n + (j - 1)] < 0) {
            row_match[i] = j - 1;
            pairs++;
        }
    }
    return pairs;
}
