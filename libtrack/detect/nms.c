/* libtrack: overlap of detections and greedy non-maximum suppression
 * (lt-detect.h). */
#include <math.h>
#include <string.h>

#include "lt-private.h"

static bool
det_usable(const lt_detection *d)
{
    return isfinite(d->x) && isfinite(d->y) && isfinite(d->width) &&
           isfinite(d->height) && isfinite(d->confidence) && d->width > 0 &&
           d->height > 0;
}

/* The area two usable boxes share, in doubles (exact for boxes whose
 * edges are whole pixels). */
static double
intersection(const lt_detection *a, const lt_detection *b)
{
    double x0 = fmax((double)a->x, (double)b->x);
    double y0 = fmax((double)a->y, (double)b->y);
    double x1 = fmin((double)a->x + (double)a->width,
                     (double)b->x + (double)b->width);
    double y1 = fmin((double)a->y + (double)a->height,
                     (double)b->y + (double)b->height);

    if (x1 <= x0 || y1 <= y0)
        return 0;
    return (x1 - x0) * (y1 - y0);
}

static double
area(const lt_detection *d)
{
    return (double)d->width * (double)d->height;
}

/* IoU of two usable boxes that share inter. */
static double
iou_of(const lt_detection *a, const lt_detection *b, double inter)
{
    return inter > 0 ? inter / (area(a) + area(b) - inter) : 0;
}

float
lt_detection_iou(const lt_detection *a, const lt_detection *b)
{
    if (!a || !b) {
        lt_fail(LT_ERROR_NULL, "lt_detection_iou: %s is NULL", a ? "b" : "a");
        return 0;
    }
    if (!det_usable(a) || !det_usable(b))
        return 0;
    return (float)iou_of(a, b, intersection(a, b));
}

int
lt_detect_nms(lt_detection *dets, int n, float iou_threshold,
              float ios_threshold)
{
    int m = 0, kept = 0;

    if (n < 0)
        return lt_fail(LT_ERROR_RANGE, "lt_detect_nms: n %d is negative", n);
    if (!dets && n > 0)
        return lt_fail(LT_ERROR_NULL, "lt_detect_nms: dets is NULL");
    if (!(iou_threshold >= 0))
        return lt_fail(LT_ERROR_RANGE, "lt_detect_nms: iou_threshold %g is "
                       "not >= 0", (double)iou_threshold);
    if (!(ios_threshold >= 0))
        return lt_fail(LT_ERROR_RANGE, "lt_detect_nms: ios_threshold %g is "
                       "not >= 0", (double)ios_threshold);

    /* The usable boxes, in their order, sorted by confidence with a binary
     * insertion that puts a box after those at least as confident: stable,
     * in place, and cheap for the few hundred boxes a frame has. */
    for (int i = 0; i < n; i++) {
        lt_detection d = dets[i];
        int lo = 0, hi = m;

        if (!det_usable(&d))
            continue;
        while (lo < hi) {
            int mid = lo + (hi - lo) / 2;

            if (dets[mid].confidence >= d.confidence)
                lo = mid + 1;
            else
                hi = mid;
        }
        memmove(dets + lo + 1, dets + lo, (size_t)(m - lo) * sizeof *dets);
        dets[lo] = d;
        m++;
    }

    /* Greedy: a box stays unless a kept one, more confident, covers it. */
    for (int i = 0; i < m; i++) {
        bool keep = true;

        for (int k = 0; k < kept && keep; k++) {
            double inter = intersection(&dets[i], &dets[k]);

            if (inter <= 0)
                continue;
            if (iou_of(&dets[i], &dets[k], inter) > (double)iou_threshold)
                keep = false;
            else if (ios_threshold < 1 &&
                     inter / fmin(area(&dets[i]), area(&dets[k])) >
                         (double)ios_threshold)
                keep = false;
        }
        if (keep)
            dets[kept++] = dets[i];
    }
    return kept;
}
