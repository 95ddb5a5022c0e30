/* Tracking evaluation, the measures (see eval.h): count accuracy, the
 * CLEAR MOT measures, IDF1, HOTA, the single-target precision and success,
 * and the assignment they share.  The readers are in eval-read.c. */
#include "eval.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* NaN as a double (NAN is a float). */
#define DNAN ((double)NAN)
#define DINF ((double)INFINITY)

bool
eval_counted(const eval_box *b, const eval_params *p)
{
    if (b->visible < p->min_visible)
        return false;
    if (p->view_width <= 0 || p->view_height <= 0)
        return true;
    return b->cx >= -0.5 && b->cx < p->view_width - 0.5 &&
        b->cy >= -0.5 && b->cy < p->view_height - 0.5;
}

static int
count_counted(const eval_seq *s, int f, const eval_params *p)
{
    const eval_box *b;
    size_t n = eval_seq_frame(s, f, &b);
    int c = 0;

    for (size_t i = 0; i < n; i++)
        c += eval_counted(&b[i], p);
    return c;
}

static bool
params_ok(const eval_params *p)
{
    return p != NULL && p->threshold > 0 && isfinite(p->threshold) &&
        p->min_visible >= 0 && p->min_visible <= 1 && p->precision_px >= 0 &&
        isfinite(p->precision_px) && p->view_width >= 0 &&
        p->view_height >= 0 && (p->view_width > 0) == (p->view_height > 0);
}

int
eval_count_accuracy(const eval_seq *truth, const eval_counts *est,
                    int frames, const eval_params *p, eval_count_result *out)
{
    double sum = 0, sum_a = 0, sum_e = 0;

    if (truth == NULL || est == NULL || out == NULL || frames < 0 ||
        !params_ok(p))
        return -1;
    memset(out, 0, sizeof(*out));
    for (int f = 1; f <= frames; f++) {
        int a = count_counted(truth, f, p);
        int e = f <= est->last_frame ? est->in_view[f] : -1;

        if (e < 0) {
            out->missing++;
            e = 0;
        }
        sum_a += a;
        sum_e += e;
        if (a == 0) {
            out->zero_frames++;
            out->zero_frames_nonzero_estimate += e > 0;
            continue;
        }
        sum += 1.0 - fabs((double)e - a) / a;
        out->frames++;
    }
    out->accuracy = out->frames > 0 ? sum / out->frames : DNAN;
    out->mean_actual = frames > 0 ? sum_a / frames : DNAN;
    out->mean_estimated = frames > 0 ? sum_e / frames : DNAN;
    return 0;
}

void
eval_params_init(eval_params *p)
{
    p->threshold = 20;
    p->min_visible = 0;
    p->precision_px = 20;
    p->view_width = p->view_height = 0;
}

int
eval_hungarian(const double *cost, int rows, int cols, int *row_to_col,
               double *total)
{
    /* Potentials u (rows), v (columns), p[j] the row on column j, way[j]
     * the previous column on the alternating path; 1-based, column 0 is
     * the virtual start.  Works on n <= m: the transpose otherwise. */
    bool transposed = rows > cols;
    int n = transposed ? cols : rows, m = transposed ? rows : cols;
    double *u = NULL, *v = NULL, *minv = NULL;
    int *p = NULL, *way = NULL;
    bool *used = NULL;
    int rc = -1;

    if (cost == NULL || row_to_col == NULL || rows < 0 || cols < 0)
        return -1;
    for (long k = 0; k < (long)rows * cols; k++)
        if (!isfinite(cost[k]))
            return -1;
    for (int r = 0; r < rows; r++)
        row_to_col[r] = -1;
    if (total != NULL)
        *total = 0;
    if (n == 0)
        return 0;
    u = calloc((size_t)n + 1, sizeof(*u));
    v = calloc((size_t)m + 1, sizeof(*v));
    minv = malloc(((size_t)m + 1) * sizeof(*minv));
    p = calloc((size_t)m + 1, sizeof(*p));
    way = calloc((size_t)m + 1, sizeof(*way));
    used = malloc(((size_t)m + 1) * sizeof(*used));
    if (!u || !v || !minv || !p || !way || !used)
        goto out;

#define COST(i, j) (transposed ? cost[(size_t)((j) - 1) * cols + (i) - 1] \
                               : cost[(size_t)((i) - 1) * cols + (j) - 1])
    for (int i = 1; i <= n; i++) {
        int j0 = 0;

        p[0] = i;
        for (int j = 0; j <= m; j++) {
            minv[j] = DBL_MAX;
            used[j] = false;
        }
        /* Grow the alternating tree from row i until it reaches a free
         * column, keeping the reduced costs non-negative. */
        do {
            int i0 = p[j0], j1 = 0;
            double delta = DBL_MAX;

            used[j0] = true;
            for (int j = 1; j <= m; j++) {
                double cur;

                if (used[j])
                    continue;
                cur = COST(i0, j) - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= m; j++) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        /* Flip the path. */
        do {
            int j1 = way[j0];

            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    for (int j = 1; j <= m; j++) {
        if (p[j] == 0)
            continue;
        if (transposed)
            row_to_col[j - 1] = p[j] - 1;
        else
            row_to_col[p[j] - 1] = j - 1;
        if (total != NULL)
            *total += COST(p[j], j);
    }
#undef COST
    rc = 0;
out:
    free(u);
    free(v);
    free(minv);
    free(p);
    free(way);
    free(used);
    return rc;
}

static int
int_cmp(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;

    return (a > b) - (a < b);
}

/* The sorted distinct ids of s, or NULL if out of memory. */
static int *
distinct_ids(const eval_seq *s, int *count)
{
    int *ids = malloc((s->n ? s->n : 1) * sizeof(*ids));
    int n = 0;

    if (ids == NULL)
        return NULL;
    for (size_t i = 0; i < s->n; i++)
        ids[i] = s->box[i].id;
    if (s->n > 0)
        qsort(ids, s->n, sizeof(*ids), int_cmp);
    for (size_t i = 0; i < s->n; i++)
        if (n == 0 || ids[n - 1] != ids[i])
            ids[n++] = ids[i];
    *count = n;
    return ids;
}

static int
id_index(const int *ids, int n, int id)
{
    const int *e = bsearch(&id, ids, (size_t)n, sizeof(*ids), int_cmp);

    return e ? (int)(e - ids) : -1;
}

/* The box with this id among n boxes sorted by id, or -1. */
static int
box_with_id(const eval_box *b, size_t n, int id)
{
    size_t lo = 0, hi = n;

    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;

        if (b[mid].id < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && b[lo].id == id ? (int)lo : -1;
}

static double
centre_dist(const eval_box *a, const eval_box *b)
{
    return hypot(a->cx - b->cx, a->cy - b->cy);
}

/* Matches truth boxes trow[0..nr) to track boxes hcol[0..nc) of one frame
 * by maximum cardinality within the threshold, then least total distance:
 * a pair out of reach costs more than any nr valid pairs together, so the
 * minimum-cost assignment uses as few of them as it can.  pair[r] gets the
 * index into hcol, or -1.  cost and rc are scratch (nr * nc, nr). */
static int
match_within(const eval_box *tb, const int *trow, int nr, const eval_box *hb,
             const int *hcol, int nc, double thr, double *cost, int *rc,
             int *pair)
{
    int small = nr < nc ? nr : nc;
    double big = thr * (small + 1) + 1;

    for (int r = 0; r < nr; r++) {
        pair[r] = -1;
        for (int c = 0; c < nc; c++) {
            double d = centre_dist(&tb[trow[r]], &hb[hcol[c]]);

            cost[(size_t)r * nc + c] = d <= thr ? d : big;
        }
    }
    if (small == 0)
        return 0;
    if (eval_hungarian(cost, nr, nc, rc, NULL) < 0)
        return -1;
    for (int r = 0; r < nr; r++)
        if (rc[r] >= 0 && cost[(size_t)r * nc + rc[r]] <= thr)
            pair[r] = rc[r];
    return 0;
}

/* The most truth boxes and the most track boxes in any of frames
 * 1..frames. */
static void
frame_maxima(const eval_seq *truth, const eval_seq *tracks, int frames,
             size_t *maxt, size_t *maxh)
{
    *maxt = *maxh = 0;
    for (int f = 1; f <= frames; f++) {
        const eval_box *b;
        size_t n = eval_seq_frame(truth, f, &b);

        *maxt = n > *maxt ? n : *maxt;
        n = eval_seq_frame(tracks, f, &b);
        *maxh = n > *maxh ? n : *maxh;
    }
}

/* What both measures start from: the distinct ids of truth and of tracks
 * (sorted, *ntid and *nhid of them) and the most boxes of each in any of
 * frames 1..frames.  false when out of memory, with *tids and *hids NULL. */
static bool
ids_and_maxima(const eval_seq *truth, const eval_seq *tracks, int frames,
               int **tids, int *ntid, int **hids, int *nhid, size_t *maxt,
               size_t *maxh)
{
    *tids = distinct_ids(truth, ntid);
    *hids = distinct_ids(tracks, nhid);
    if (*tids == NULL || *hids == NULL) {
        free(*tids);
        free(*hids);
        *tids = *hids = NULL;
        return false;
    }
    frame_maxima(truth, tracks, frames, maxt, maxh);
    return true;
}

/* CLEAR-MOT and IDF1; with target_hits (one per distinct track id, in
 * *hyp_ids_out order), also how often each track matched target_id. */
static int
clear_run(const eval_seq *truth, const eval_seq *tracks, int frames,
          const eval_params *p, eval_mot_result *out, int target_id,
          long **target_hits, int **hyp_ids_out, int *n_hyp_ids_out)
{
    int *tids = NULL, *hids = NULL, *last = NULL, *crow = NULL, *irow = NULL;
    int *hfree = NULL, *hstate = NULL, *rc = NULL, *pair = NULL;
    int *idpair = NULL;
    long *overlap = NULL, *hits = NULL;
    double *cost = NULL, *idcost = NULL;
    int ntid = 0, nhid = 0, ret = -1;
    size_t maxt = 0, maxh = 0;
    double dist_sum = 0;
    const double thr = p->threshold;

    memset(out, 0, sizeof(*out));
    if (!ids_and_maxima(truth, tracks, frames, &tids, &ntid, &hids, &nhid,
                        &maxt, &maxh))
        goto out;
    last = malloc(((size_t)ntid + 1) * sizeof(*last));
    crow = malloc((maxt + 1) * sizeof(*crow));
    irow = malloc((maxt + 1) * sizeof(*irow));
    rc = malloc((maxt + maxh + 1) * sizeof(*rc));
    pair = malloc((maxt + 1) * sizeof(*pair));
    hfree = malloc((maxh + 1) * sizeof(*hfree));
    hstate = malloc((maxh + 1) * sizeof(*hstate));
    cost = malloc((maxt * maxh + 1) * sizeof(*cost));
    overlap = calloc((size_t)ntid * nhid + 1, sizeof(*overlap));
    hits = calloc((size_t)nhid + 1, sizeof(*hits));
    if (!last || !crow || !irow || !rc || !pair || !hfree || !hstate ||
        !cost || !overlap || !hits)
        goto out;
    for (int i = 0; i < ntid; i++)
        last[i] = -1;

    for (int f = 1; f <= frames; f++) {
        const eval_box *tb, *hb;
        int nt = (int)eval_seq_frame(truth, f, &tb);
        int nh = (int)eval_seq_frame(tracks, f, &hb);
        int nc = 0, ni = 0, nfree = 0, nrest = 0;

        /* hstate: -2 free, -3 matched to ignored truth, else the truth
         * box it matched. */
        for (int k = 0; k < nh; k++)
            hstate[k] = -2;
        for (int r = 0; r < nt; r++) {
            if (eval_counted(&tb[r], p))
                crow[nc++] = r;
            else
                irow[ni++] = r;
        }
        out->gt += nc;
        /* Keep last matches still within reach (CLEAR-MOT's M(t-1)). */
        for (int c = 0; c < nc; c++) {
            int r = crow[c], ti = id_index(tids, ntid, tb[r].id);
            int k = last[ti] >= 0 ? box_with_id(hb, (size_t)nh,
                                                hids[last[ti]]) : -1;

            if (k >= 0 && hstate[k] == -2 &&
                centre_dist(&tb[r], &hb[k]) <= thr) {
                hstate[k] = r;
                dist_sum += centre_dist(&tb[r], &hb[k]);
                out->matches++;
                if (tb[r].id == target_id)
                    hits[last[ti]]++;
            } else {
                crow[nrest++] = r;
            }
        }
        for (int k = 0; k < nh; k++)
            if (hstate[k] == -2)
                hfree[nfree++] = k;
        if (match_within(tb, crow, nrest, hb, hfree, nfree, thr, cost, rc,
                         pair) < 0)
            goto out;
        for (int c = 0; c < nrest; c++) {
            int r = crow[c], ti, hi, k;

            if (pair[c] < 0) {
                out->misses++;
                continue;
            }
            k = hfree[pair[c]];
            ti = id_index(tids, ntid, tb[r].id);
            hi = id_index(hids, nhid, hb[k].id);
            hstate[k] = r;
            dist_sum += centre_dist(&tb[r], &hb[k]);
            out->matches++;
            if (last[ti] >= 0 && last[ti] != hi)
                out->switches++;
            last[ti] = hi;
            if (tb[r].id == target_id)
                hits[hi]++;
        }
        /* Tracks left over on ignored truth are neither right nor wrong. */
        nfree = 0;
        for (int k = 0; k < nh; k++)
            if (hstate[k] == -2)
                hfree[nfree++] = k;
        if (match_within(tb, irow, ni, hb, hfree, nfree, thr, cost, rc,
                         pair) < 0)
            goto out;
        for (int c = 0; c < ni; c++)
            if (pair[c] >= 0) {
                hstate[hfree[pair[c]]] = -3;
                out->ignored++;
            }
        for (int k = 0; k < nh; k++) {
            out->fp += hstate[k] == -2;
            out->hyp += hstate[k] != -3;
        }
        /* Identity overlap: every pair within reach, whatever matched. */
        for (int r = 0; r < nt; r++) {
            int ti;

            if (!eval_counted(&tb[r], p))
                continue;
            ti = id_index(tids, ntid, tb[r].id);
            for (int k = 0; k < nh; k++)
                if (hstate[k] != -3 && centre_dist(&tb[r], &hb[k]) <= thr)
                    overlap[(size_t)ti * nhid +
                            id_index(hids, nhid, hb[k].id)]++;
        }
    }
    out->mota = out->gt > 0 ? 1.0 - (double)(out->misses + out->fp +
                                             out->switches) / out->gt : DNAN;
    out->motp = out->matches > 0 ? dist_sum / out->matches : DNAN;

    /* IDF1: one-to-one ids maximising IDTP (cost max - overlap). */
    out->gt_ids = ntid;
    out->hyp_ids = nhid;
    if (ntid > 0 && nhid > 0) {
        long maxov = 0;

        idcost = malloc((size_t)ntid * nhid * sizeof(*idcost));
        idpair = malloc((size_t)ntid * sizeof(*idpair));
        if (idcost == NULL || idpair == NULL)
            goto out;
        for (size_t k = 0; k < (size_t)ntid * nhid; k++)
            maxov = overlap[k] > maxov ? overlap[k] : maxov;
        for (size_t k = 0; k < (size_t)ntid * nhid; k++)
            idcost[k] = (double)(maxov - overlap[k]);
        if (eval_hungarian(idcost, ntid, nhid, idpair, NULL) < 0)
            goto out;
        for (int t = 0; t < ntid; t++)
            if (idpair[t] >= 0)
                out->idtp += overlap[(size_t)t * nhid + idpair[t]];
    }
    out->idfp = out->hyp - out->idtp;
    out->idfn = out->gt - out->idtp;
    out->idp = out->hyp > 0 ? (double)out->idtp / out->hyp : DNAN;
    out->idr = out->gt > 0 ? (double)out->idtp / out->gt : DNAN;
    out->idf1 = out->gt + out->hyp > 0 ?
        2.0 * out->idtp / (double)(out->gt + out->hyp) : DNAN;
    if (target_hits != NULL) {
        *target_hits = hits;
        hits = NULL;
        *hyp_ids_out = hids;
        hids = NULL;
        *n_hyp_ids_out = nhid;
    }
    ret = 0;
out:
    free(tids);
    free(hids);
    free(last);
    free(crow);
    free(irow);
    free(rc);
    free(pair);
    free(hfree);
    free(hstate);
    free(cost);
    free(overlap);
    free(hits);
    free(idcost);
    free(idpair);
    return ret;
}

int
eval_clear_mot(const eval_seq *truth, const eval_seq *tracks, int frames,
               const eval_params *p, eval_mot_result *out)
{
    if (truth == NULL || tracks == NULL || frames < 0 || !params_ok(p) ||
        out == NULL)
        return -1;
    return clear_run(truth, tracks, frames, p, out, -1, NULL, NULL, NULL);
}

double
eval_iou(const eval_box *a, const eval_box *b)
{
    double w = fmin(a->left + a->width, b->left + b->width) -
        fmax(a->left, b->left);
    double h = fmin(a->top + a->height, b->top + b->height) -
        fmax(a->top, b->top);
    double inter, uni;

    if (a->width <= 0 || a->height <= 0 || b->width <= 0 || b->height <= 0 ||
        w <= 0 || h <= 0)
        return 0;
    inter = w * h;
    uni = a->width * a->height + b->width * b->height - inter;
    return inter / uni;
}

double
eval_precision(const double *err, int n, double px)
{
    int k = 0;

    if (err == NULL || n <= 0)
        return DNAN;
    for (int i = 0; i < n; i++)
        k += err[i] <= px;
    return (double)k / n;
}

double
eval_success_auc(const double *iou, int n)
{
    double sum = 0;

    if (iou == NULL || n <= 0)
        return DNAN;
    /* Thresholds k / 20 exactly, not accumulated steps of 0.05. */
    for (int t = 0; t <= 20; t++) {
        double thr = t / 20.0;
        int k = 0;

        for (int i = 0; i < n; i++)
            k += iou[i] > thr;
        sum += (double)k / n;
    }
    return sum / 21;
}

int
eval_target(const eval_seq *truth, const eval_seq *tracks, int frames,
            const eval_params *p, int target_id, int track_id,
            eval_target_result *out)
{
    double *err = NULL, *iou = NULL, sq = 0, iou_sum = 0;
    int n = 0, ret = -1;

    if (truth == NULL || tracks == NULL || frames < 0 || !params_ok(p) ||
        out == NULL || target_id < 0)
        return -1;
    memset(out, 0, sizeof(*out));
    out->target_id = target_id;
    if (track_id < 0) {
        eval_mot_result mot;
        long *hits = NULL, best = 0;
        int *hids = NULL, nhid = 0;

        if (clear_run(truth, tracks, frames, p, &mot, target_id, &hits,
                      &hids, &nhid) < 0)
            return -1;
        for (int k = 0; k < nhid; k++)
            if (hits[k] > best) {
                best = hits[k];
                track_id = hids[k];
            }
        free(hits);
        free(hids);
    }
    out->track_id = track_id;
    err = malloc(((size_t)frames + 1) * sizeof(*err));
    iou = malloc(((size_t)frames + 1) * sizeof(*iou));
    if (err == NULL || iou == NULL)
        goto out;
    for (int f = 1; f <= frames; f++) {
        const eval_box *tb, *hb;
        size_t nt = eval_seq_frame(truth, f, &tb);
        size_t nh = eval_seq_frame(tracks, f, &hb);
        int r = box_with_id(tb, nt, target_id);
        int k = track_id >= 0 ? box_with_id(hb, nh, track_id) : -1;

        if (r < 0 || !eval_counted(&tb[r], p))
            continue;
        if (k >= 0) {
            err[n] = centre_dist(&tb[r], &hb[k]);
            iou[n] = eval_iou(&tb[r], &hb[k]);
            sq += err[n] * err[n];
            iou_sum += iou[n];
            out->tracked++;
        } else {
            err[n] = DINF;
            iou[n] = 0;
        }
        n++;
    }
    out->frames = n;
    out->rms = out->tracked > 0 ? sqrt(sq / out->tracked) : DNAN;
    out->precision = eval_precision(err, n, p->precision_px);
    out->auc = eval_success_auc(iou, n);
    out->mean_iou = n > 0 ? iou_sum / n : DNAN;
    ret = 0;
out:
    free(err);
    free(iou);
    return ret;
}

double
eval_hota_alpha(int k)
{
    return (k + 1) / 20.0;
}

/* One frame as HOTA sees it: the counted truth boxes (id indices in gi),
 * the track boxes kept (hi) and their IoUs sim[r * nh + c].  Tracks
 * matched (Hungarian on the IoU, IoU >= 0.5) to truth boxes that do not
 * count (eval_counted()) are dropped, and so are those truth boxes. */
typedef struct {
    int *gi, *hi, *all_pair, *keep_t;
    double *sim, *cost;
    int nt, nh;
} hota_frame;

static int
hota_frame_get(hota_frame *w, const eval_seq *truth, const eval_seq *tracks,
               int f, const eval_params *p, const int *tids, int ntid,
               const int *hids, int nhid)
{
    const eval_box *tb, *hb;
    int nt = (int)eval_seq_frame(truth, f, &tb);
    int nh = (int)eval_seq_frame(tracks, f, &hb);
    bool any_ignored = false;

    w->nt = w->nh = 0;
    for (int c = 0; c < nh; c++)
        w->keep_t[c] = 1;
    for (int r = 0; r < nt; r++)
        any_ignored |= !eval_counted(&tb[r], p);
    if (any_ignored && nh > 0) {
        for (int r = 0; r < nt; r++)
            for (int c = 0; c < nh; c++) {
                double iou = eval_iou(&tb[r], &hb[c]);

                w->cost[(size_t)r * nh + c] = iou >= 0.5 - 1e-9 ? -iou : 0;
            }
        if (eval_hungarian(w->cost, nt, nh, w->all_pair, NULL) < 0)
            return -1;
        for (int r = 0; r < nt; r++) {
            int c = w->all_pair[r];

            if (c >= 0 && !eval_counted(&tb[r], p) &&
                w->cost[(size_t)r * nh + c] < 0)
                w->keep_t[c] = 0;
        }
    }
    for (int c = 0; c < nh; c++)
        if (w->keep_t[c])
            w->hi[w->nh++] = c;
    for (int r = 0; r < nt; r++) {
        if (!eval_counted(&tb[r], p))
            continue;
        for (int c = 0; c < w->nh; c++)
            w->sim[(size_t)w->nt * w->nh + c] = eval_iou(&tb[r],
                                                         &hb[w->hi[c]]);
        w->gi[w->nt++] = id_index(tids, ntid, tb[r].id);
    }
    for (int c = 0; c < w->nh; c++)
        w->hi[c] = id_index(hids, nhid, hb[w->hi[c]].id);
    return 0;
}

int
eval_hota(const eval_seq *truth, const eval_seq *tracks, int frames,
          const eval_params *p, eval_hota_result *out)
{
    hota_frame w = { 0 };
    int *tids = NULL, *hids = NULL, *pair = NULL;
    int ntid = 0, nhid = 0, ret = -1;
    size_t maxt = 0, maxh = 0, nid;
    double *potential = NULL, *align = NULL, *colsum = NULL;
    double loca[EVAL_HOTA_ALPHAS] = { 0 };
    long *gt_count = NULL, *hyp_count = NULL, *matches = NULL;

    if (truth == NULL || tracks == NULL || frames < 0 || !params_ok(p) ||
        out == NULL)
        return -1;
    memset(out, 0, sizeof(*out));
    if (!ids_and_maxima(truth, tracks, frames, &tids, &ntid, &hids, &nhid,
                        &maxt, &maxh))
        goto out;
    nid = (size_t)ntid * nhid;
    w.gi = malloc((maxt + 1) * sizeof(*w.gi));
    w.all_pair = malloc((maxt + 1) * sizeof(*w.all_pair));
    w.hi = malloc((maxh + 1) * sizeof(*w.hi));
    w.keep_t = malloc((maxh + 1) * sizeof(*w.keep_t));
    w.sim = malloc((maxt * maxh + 1) * sizeof(*w.sim));
    w.cost = malloc((maxt * maxh + 1) * sizeof(*w.cost));
    pair = malloc((maxt + 1) * sizeof(*pair));
    colsum = malloc((maxh + 1) * sizeof(*colsum));
    potential = calloc(nid + 1, sizeof(*potential));
    align = calloc(nid + 1, sizeof(*align));
    gt_count = calloc((size_t)ntid + 1, sizeof(*gt_count));
    hyp_count = calloc((size_t)nhid + 1, sizeof(*hyp_count));
    matches = calloc(nid * EVAL_HOTA_ALPHAS + 1, sizeof(*matches));
    if (!w.gi || !w.all_pair || !w.hi || !w.keep_t || !w.sim || !w.cost ||
        !pair || !colsum || !potential || !align || !gt_count ||
        !hyp_count || !matches)
        goto out;

    /* Pass 1: how much each truth id and track id overlap overall. */
    for (int f = 1; f <= frames; f++) {
        if (hota_frame_get(&w, truth, tracks, f, p, tids, ntid,
                           hids, nhid) < 0)
            goto out;
        out->gt += w.nt;
        out->hyp += w.nh;
        for (int r = 0; r < w.nt; r++)
            gt_count[w.gi[r]]++;
        for (int c = 0; c < w.nh; c++)
            hyp_count[w.hi[c]]++;
        for (int c = 0; c < w.nh; c++) {
            colsum[c] = 0;
            for (int r = 0; r < w.nt; r++)
                colsum[c] += w.sim[(size_t)r * w.nh + c];
        }
        for (int r = 0; r < w.nt; r++) {
            double row = 0;

            for (int c = 0; c < w.nh; c++)
                row += w.sim[(size_t)r * w.nh + c];
            for (int c = 0; c < w.nh; c++) {
                double s = w.sim[(size_t)r * w.nh + c], den;

                if (s <= 0)
                    continue;
                den = row + colsum[c] - s;
                if (den > 0)
                    potential[(size_t)w.gi[r] * nhid + w.hi[c]] += s / den;
            }
        }
    }
    if (out->gt + out->hyp == 0) {
        out->hota = out->deta = out->assa = out->loca = DNAN;
        out->detre = out->detpr = out->assre = out->asspr = DNAN;
        for (int a = 0; a < EVAL_HOTA_ALPHAS; a++)
            out->hota_a[a] = out->deta_a[a] = out->assa_a[a] =
                out->loca_a[a] = DNAN;
        ret = 0;
        goto out;
    }
    for (int g = 0; g < ntid; g++)
        for (int t = 0; t < nhid; t++) {
            size_t k = (size_t)g * nhid + t;
            double den = gt_count[g] + hyp_count[t] - potential[k];

            align[k] = den > 0 ? potential[k] / den : 0;
        }

    /* Pass 2: per frame, the matching that maximises the aligned IoU. */
    for (int f = 1; f <= frames; f++) {
        if (hota_frame_get(&w, truth, tracks, f, p, tids, ntid,
                           hids, nhid) < 0)
            goto out;
        for (int r = 0; r < w.nt; r++)
            pair[r] = -1;
        if (w.nt > 0 && w.nh > 0) {
            for (int r = 0; r < w.nt; r++)
                for (int c = 0; c < w.nh; c++)
                    w.cost[(size_t)r * w.nh + c] =
                        -align[(size_t)w.gi[r] * nhid + w.hi[c]] *
                        w.sim[(size_t)r * w.nh + c];
            if (eval_hungarian(w.cost, w.nt, w.nh, pair, NULL) < 0)
                goto out;
        }
        for (int a = 0; a < EVAL_HOTA_ALPHAS; a++) {
            double alpha = eval_hota_alpha(a);
            long tp = 0;

            for (int r = 0; r < w.nt; r++) {
                double s;

                if (pair[r] < 0)
                    continue;
                s = w.sim[(size_t)r * w.nh + pair[r]];
                if (s < alpha - 1e-9)
                    continue;
                tp++;
                loca[a] += s;
                matches[(size_t)a * nid + (size_t)w.gi[r] * nhid +
                        w.hi[pair[r]]]++;
            }
            out->tp[a] += tp;
            out->fn[a] += w.nt - tp;
            out->fp[a] += w.nh - tp;
        }
    }

    for (int a = 0; a < EVAL_HOTA_ALPHAS; a++) {
        const long *m = matches + (size_t)a * nid;
        double assa = 0, assre = 0, asspr = 0, tp = (double)out->tp[a];
        double detre, detpr;

        for (int g = 0; g < ntid; g++)
            for (int t = 0; t < nhid; t++) {
                double c = (double)m[(size_t)g * nhid + t];

                if (c == 0)
                    continue;
                assa += c * c / (gt_count[g] + hyp_count[t] - c);
                assre += c * c / gt_count[g];
                asspr += c * c / hyp_count[t];
            }
        if (tp > 0) {
            assa /= tp;
            assre /= tp;
            asspr /= tp;
        }
        out->deta_a[a] = tp / (tp + out->fn[a] + out->fp[a]);
        out->assa_a[a] = assa;
        out->hota_a[a] = sqrt(out->deta_a[a] * assa);
        out->loca_a[a] = tp > 0 ? loca[a] / tp : 1;
        detre = out->tp[a] + out->fn[a] > 0 ?
            tp / (out->tp[a] + out->fn[a]) : 0;
        detpr = out->tp[a] + out->fp[a] > 0 ?
            tp / (out->tp[a] + out->fp[a]) : 0;
        out->hota += out->hota_a[a];
        out->deta += out->deta_a[a];
        out->assa += assa;
        out->loca += out->loca_a[a];
        out->detre += detre;
        out->detpr += detpr;
        out->assre += assre;
        out->asspr += asspr;
    }
    /* Sums then one division, so that 19 ones make exactly 1. */
    out->hota /= EVAL_HOTA_ALPHAS;
    out->deta /= EVAL_HOTA_ALPHAS;
    out->assa /= EVAL_HOTA_ALPHAS;
    out->loca /= EVAL_HOTA_ALPHAS;
    out->detre /= EVAL_HOTA_ALPHAS;
    out->detpr /= EVAL_HOTA_ALPHAS;
    out->assre /= EVAL_HOTA_ALPHAS;
    out->asspr /= EVAL_HOTA_ALPHAS;
    ret = 0;
out:
    free(tids);
    free(hids);
    free(pair);
    free(colsum);
    free(w.gi);
    free(w.all_pair);
    free(w.hi);
    free(w.keep_t);
    free(w.sim);
    free(w.cost);
    free(potential);
    free(align);
    free(gt_count);
    free(hyp_count);
    free(matches);
    return ret;
}
