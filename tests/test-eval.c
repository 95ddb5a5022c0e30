/* Tests of the evaluation measures (tools/eval-measure.c) on hand-built
 * cases whose answers are worked out in the comments, and of
 * tools/evaluate's --view when its path is given. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "eval.h"

#define EPS 1e-12

static const char *evaluate_path;

/* Reads text as a file of format fmt into s (finished); returns the
 * eval_read / eval_seq_finish result, with the message in err. */
static int
seq_from(const char *text, eval_format fmt, eval_seq *s, char *err,
         size_t errlen)
{
    FILE *f = fmemopen((void *)(uintptr_t)text, strlen(text), "r");
    int rc;

    assert_non_null(f);
    eval_seq_init(s);
    err[0] = '\0';
    rc = eval_read(f, "t.txt", fmt, 0, s, err, errlen);
    fclose(f);
    if (rc == 0)
        rc = eval_seq_finish(s, "t.txt", err, errlen);
    return rc;
}

static void
load(const char *text, eval_format fmt, eval_seq *s)
{
    char err[256];

    assert_int_equal(seq_from(text, fmt, s, err, sizeof(err)), 0);
}

static void
params(eval_params *p)
{
    eval_params_init(p);
    assert_true(p->threshold == 20 && p->min_visible == 0 &&
                p->precision_px == 20 && p->view_width == 0 &&
                p->view_height == 0);
}

static void
test_hungarian_beats_greedy(void **state)
{
    /* Greedy takes the 0 at (1,1), then 2 at (2,2) and 4 at (0,0): 6; the
     * best is (0,1) + (1,0) + (2,2) = 1 + 2 + 2 = 5. */
    const double c3[9] = { 4, 1, 3, 2, 0, 5, 3, 2, 2 };
    /* Greedy: 1 then 100 = 101; best 2 + 2 = 4. */
    const double c2[4] = { 1, 2, 2, 100 };
    /* 3 x 2: greedy takes the 1 at (0,0) and then 100: 101; the best is
     * (0,1) + (1,0) = 4, row 2 left out.  And the same transposed. */
    const double c32[6] = { 1, 2, 2, 100, 100, 100 };
    const double c23[6] = { 1, 2, 100, 2, 100, 100 };
    int a[3];
    double total;

    (void)state;
    assert_int_equal(eval_hungarian(c3, 3, 3, a, &total), 0);
    assert_int_equal(a[0], 1);
    assert_int_equal(a[1], 0);
    assert_int_equal(a[2], 2);
    assert_true(total == 5);
    assert_int_equal(eval_hungarian(c2, 2, 2, a, &total), 0);
    assert_int_equal(a[0], 1);
    assert_int_equal(a[1], 0);
    assert_true(total == 4);
    assert_int_equal(eval_hungarian(c32, 3, 2, a, &total), 0);
    assert_int_equal(a[0], 1);
    assert_int_equal(a[1], 0);
    assert_int_equal(a[2], -1);
    assert_true(total == 4);
    assert_int_equal(eval_hungarian(c23, 2, 3, a, &total), 0);
    assert_int_equal(a[0], 1);
    assert_int_equal(a[1], 0);
    assert_true(total == 4);
    /* Empty and bad arguments. */
    assert_int_equal(eval_hungarian(c3, 0, 3, a, &total), 0);
    assert_true(total == 0);
    assert_int_equal(eval_hungarian(NULL, 2, 2, a, NULL), -1);
    assert_int_equal(eval_hungarian(c2, 2, 2, NULL, NULL), -1);
    assert_int_equal(eval_hungarian(c2, -1, 2, a, NULL), -1);
}

static void
test_perfect(void **state)
{
    /* Two vehicles over three frames, tracked exactly under other ids. */
    const char *gt = "1,1,0,0,20,20\n1,2,100,100,20,20\n"
                     "2,1,5,0,20,20\n2,2,100,105,20,20\n"
                     "3,1,10,0,20,20\n3,2,100,110,20,20\n";
    const char *tr = "1,7,0,0,20,20,0.5,-1,-1,-1\n1,9,100,100,20,20,1,-1,-1,-1\n"
                     "2,7,5,0,20,20,0,-1,-1,-1\n2,9,100,105,20,20,0,-1,-1,-1\n"
                     "3,7,10,0,20,20,0,-1,-1,-1\n3,9,100,110,20,20,0,-1,-1,-1\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(t.last_frame, 3);
    assert_int_equal(eval_clear_mot(&t, &h, 3, &p, &r), 0);
    assert_int_equal(r.gt, 6);
    assert_int_equal(r.hyp, 6);
    assert_int_equal(r.matches, 6);
    assert_int_equal(r.misses, 0);
    assert_int_equal(r.fp, 0);
    assert_int_equal(r.switches, 0);
    assert_true(r.mota == 1);
    assert_true(r.motp == 0);
    assert_int_equal(r.idtp, 6);
    assert_true(r.idf1 == 1);
    assert_int_equal(r.gt_ids, 2);
    assert_int_equal(r.hyp_ids, 2);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_switch(void **state)
{
    /* Truth 1 in frames 1..4, centre (10, 10); track 5 on it in frames 1-2,
     * track 6 in frames 3-4.  Frame 3 matches 6 with 5 last: 1 switch.
     * MOTA = 1 - 1 / 4 = 0.75.  IDF1: overlap (1,5) = 2, (1,6) = 2; IDTP 2
     * (one of them), IDF1 = 2 * 2 / (4 + 4) = 0.5. */
    const char *gt = "1,1,0,0,20,20\n2,1,0,0,20,20\n3,1,0,0,20,20\n"
                     "4,1,0,0,20,20\n";
    const char *tr = "1,5,2,0,16,20\n2,5,2,0,16,20\n3,6,2,0,16,20\n"
                     "4,6,2,0,16,20\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_clear_mot(&t, &h, 4, &p, &r), 0);
    assert_int_equal(r.switches, 1);
    assert_int_equal(r.matches, 4);
    assert_int_equal(r.fp, 0);
    assert_int_equal(r.misses, 0);
    assert_true(r.mota == 0.75);
    assert_int_equal(r.idtp, 2);
    assert_int_equal(r.idfp, 2);
    assert_int_equal(r.idfn, 2);
    assert_true(r.idf1 == 0.5);
    assert_true(r.idp == 0.5 && r.idr == 0.5);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_keeps_previous_match(void **state)
{
    /* Truth 1 at centre (10, 10) frames 1..4.  Track 3 at distance 3 in
     * every frame; track 4 at distance 1 in frames 2..4.  CLEAR-MOT keeps
     * 3 (still within reach) although 4 is nearer: no switch, 3 false
     * positives, MOTA = 1 - 3 / 4 = 0.25, MOTP 3.  IDF1: overlap (1,3) = 4,
     * (1,4) = 3; IDTP 4, IDF1 = 8 / (4 + 7). */
    const char *gt = "1,1,0,0,20,20\n2,1,0,0,20,20\n3,1,0,0,20,20\n"
                     "4,1,0,0,20,20\n";
    const char *tr = "1,3,3,0,20,20\n2,3,3,0,20,20\n3,3,3,0,20,20\n"
                     "4,3,3,0,20,20\n2,4,0,1,20,20\n3,4,0,1,20,20\n"
                     "4,4,0,1,20,20\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_clear_mot(&t, &h, 4, &p, &r), 0);
    assert_int_equal(r.switches, 0);
    assert_int_equal(r.fp, 3);
    assert_true(r.mota == 0.25);
    assert_true(r.motp == 3);
    assert_int_equal(r.idtp, 4);
    assert_true(fabs(r.idf1 - 8.0 / 11.0) < EPS);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_fp_and_miss(void **state)
{
    /* Two truths over two frames (gt 4).  Truth 1: track 1 at distance
     * exactly 20 (12, 16) both frames: matched (<= threshold).  Truth 2:
     * track 2 on it in frame 1, absent in frame 2 (a miss).  Track 9 far
     * away in frame 1 (a false positive), and track 8 at 20.5 from truth 2
     * in frame 2 (out of reach: another false positive, and still the
     * miss).  MOTA = 1 - (1 + 2 + 0) / 4 = 0.25.  MOTP = (20 + 0 + 20) / 3.
     */
    const char *gt = "1,1,0,0,20,20\n1,2,200,200,20,20\n"
                     "2,1,0,0,20,20\n2,2,200,200,20,20\n";
    const char *tr = "1,1,12,16,20,20\n1,2,200,200,20,20\n"
                     "1,9,400,50,20,20\n"
                     "2,1,12,16,20,20\n2,8,220.5,200,20,20\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_clear_mot(&t, &h, 2, &p, &r), 0);
    assert_int_equal(r.gt, 4);
    assert_int_equal(r.hyp, 5);
    assert_int_equal(r.matches, 3);
    assert_int_equal(r.misses, 1);
    assert_int_equal(r.fp, 2);
    assert_int_equal(r.switches, 0);
    assert_true(r.mota == 0.25);
    assert_true(fabs(r.motp - 40.0 / 3.0) < EPS);
    /* IDF1: (1,1) 2, (2,2) 1; IDTP 3, IDF1 = 6 / 9. */
    assert_int_equal(r.idtp, 3);
    assert_true(fabs(r.idf1 - 6.0 / 9.0) < EPS);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_frame_assignment_max_pairs(void **state)
{
    /* Threshold 10.  Truth A centre x 0, B x 12; track h1 at x 5 (A 5, B
     * 7), h2 at x -9 (A 9, B 21: out).  Nearest first would pair A-h1 and
     * leave B and h2 unmatched; the assignment pairs A-h2 and B-h1: no
     * miss, no false positive, MOTP (9 + 7) / 2 = 8. */
    const char *gt = "1,1,-10,-10,20,20\n1,2,2,-10,20,20\n";
    const char *tr = "1,1,-5,-10,20,20\n1,2,-19,-10,20,20\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;

    (void)state;
    params(&p);
    p.threshold = 10;
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), 0);
    assert_int_equal(r.matches, 2);
    assert_int_equal(r.misses, 0);
    assert_int_equal(r.fp, 0);
    assert_true(r.motp == 8);
    assert_true(r.mota == 1);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_min_visible(void **state)
{
    /* scenegen truth: vehicle 1 fully visible, vehicle 2 20% visible, each
     * with a track on it.  min_visible 0.5: vehicle 2 is ignored, its track
     * is neither a false positive nor counted; 0: both count. */
    const char *gt =
        "1,1,0.00,0.00,20.00,20.00,1.000,10.00,10.00,saturated\n"
        "1,2,100.00,0.00,20.00,20.00,0.200,110.00,10.00,grey\n";
    const char *tr = "1,4,2,2,16,16\n1,5,102,2,16,16\n";
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;
    eval_counts c;
    eval_count_result cr;

    (void)state;
    params(&p);
    load(gt, EVAL_SCENEGEN, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_true(t.box[1].visible == 0.2 && t.box[1].cx == 110);
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), 0);
    assert_int_equal(r.gt, 2);
    assert_int_equal(r.matches, 2);
    assert_int_equal(r.ignored, 0);
    p.min_visible = 0.5;
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), 0);
    assert_int_equal(r.gt, 1);
    assert_int_equal(r.hyp, 1);
    assert_int_equal(r.ignored, 1);
    assert_int_equal(r.fp, 0);
    assert_true(r.mota == 1 && r.idf1 == 1);
    /* Count accuracy: actual 1, tracks 2: 1 - 1 / 1 = 0. */
    assert_int_equal(eval_counts_from_seq(&h, 1, &c), 0);
    assert_int_equal(eval_count_accuracy(&t, &c, 1, &p, &cr), 0);
    assert_true(cr.accuracy == 0);
    eval_counts_free(&c);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

/* The view's case, scenegen truth in a 200x100 view: vehicle 1 wholly in
 * it; vehicle 2 leaving at the top, a sixth of it in view, its body's
 * centre at y -8, with a track on the part in view (centre 10.5 px away);
 * vehicle 3 entering at the left, its centre at x -12, untracked; a track
 * (9) on nothing.  Without a view all three count: one miss and one false
 * positive.  With it, 2 and 3 are ignored and so is the track on 2: no
 * miss, the one false positive. */
static const char view_gt[] =
    "1,1,40.00,40.00,20.00,20.00,1.000,50.00,50.00,grey\n"
    "1,2,100.00,-0.50,20.00,6.00,0.130,110.00,-8.00,white\n"
    "1,3,-0.50,60.00,9.00,20.00,0.180,-12.00,70.00,black\n";
static const char view_tr[] = "1,4,40,40,20,20\n1,5,100,-0.5,20,6\n"
                              "1,9,150,60,20,20\n";

static void
assert_mot_counts(const eval_mot_result *r, long gt, long matches,
                  long misses, long fp, long ignored)
{
    assert_int_equal(r->gt, gt);
    assert_int_equal(r->matches, matches);
    assert_int_equal(r->misses, misses);
    assert_int_equal(r->fp, fp);
    assert_int_equal(r->ignored, ignored);
}

static void
test_view(void **state)
{
    /* The view's case above; count accuracy over vehicle 1 alone. */
    eval_seq t, h;
    eval_params p;
    eval_mot_result r;
    eval_hota_result hr;
    eval_counts c;
    eval_count_result cr;

    (void)state;
    params(&p);
    load(view_gt, EVAL_SCENEGEN, &t);
    load(view_tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), 0);
    assert_mot_counts(&r, 3, 2, 1, 1, 0);
    p.view_width = 200;
    p.view_height = 100;
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), 0);
    assert_mot_counts(&r, 1, 1, 0, 1, 1);
    assert_int_equal(r.hyp, 2);
    assert_true(r.mota == 0);
    /* HOTA drops the track on vehicle 2 (IoU 1 with its clipped box). */
    assert_int_equal(eval_hota(&t, &h, 1, &p, &hr), 0);
    assert_int_equal(hr.gt, 1);
    assert_int_equal(hr.hyp, 2);
    /* Count accuracy: actual 1, three tracks: 1 - 2 / 1 = -1. */
    assert_int_equal(eval_counts_from_seq(&h, 1, &c), 0);
    assert_int_equal(eval_count_accuracy(&t, &c, 1, &p, &cr), 0);
    assert_true(cr.accuracy == -1 && cr.mean_actual == 1);
    eval_counts_free(&c);
    /* The view's bounds: pixel centres 0..W - 1 span [-0.5, W - 0.5). */
    {
        eval_box b = t.box[0];

        b.cx = -0.5;
        b.cy = 99.49;
        assert_true(eval_counted(&b, &p));
        b.cx = 199.5;
        assert_false(eval_counted(&b, &p));
        b.cx = 199.49;
        b.cy = 99.5;
        assert_false(eval_counted(&b, &p));
        b.cy = -0.51;
        assert_false(eval_counted(&b, &p));
        /* Visibility still rules as well. */
        b.cy = 50;
        assert_true(eval_counted(&b, &p));
        p.min_visible = 0.5;
        b.visible = 0.4;
        assert_false(eval_counted(&b, &p));
    }
    /* A view with one side 0 is refused. */
    p.min_visible = 0;
    p.view_height = 0;
    assert_int_equal(eval_clear_mot(&t, &h, 1, &p, &r), -1);
    assert_int_equal(eval_count_accuracy(&t, &c, 1, &p, &cr), -1);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

/* evaluate --view: the view's case through the CLI (the CSV's gt, fp,
 * misses and view columns), and a malformed size refused with exit 2. */
static void
test_cli_view(void **state)
{
    char dir[] = "/tmp/test-eval-XXXXXX", gt[300], tr[300], cmd[2048];
    char line[1024], head[1024];
    const char *bad[] = { "200", "200x", "x100", "0x100", "200x100x",
                          "-5x10", "200x1e3", "1000001x5" };
    FILE *f;

    (void)state;
    if (!evaluate_path) {
        fprintf(stderr, "test_cli_view: no evaluate path given (cross "
                "build): skipped\n");
        skip();
    }
    assert_non_null(mkdtemp(dir));
    snprintf(gt, sizeof gt, "%s/gt.txt", dir);
    snprintf(tr, sizeof tr, "%s/tr.txt", dir);
    f = fopen(gt, "w");
    assert_non_null(f);
    fputs(view_gt, f);
    fclose(f);
    f = fopen(tr, "w");
    assert_non_null(f);
    fputs(view_tr, f);
    fclose(f);
    for (int v = 0; v < 2; v++) {
        char *tok, *save = NULL, *save_h = NULL, *h;
        int gtn = -1, fpn = -1, miss = -1, vw = -1, vh = -1;

        snprintf(cmd, sizeof cmd, "'%s' --csv-header; '%s' --truth '%s' "
                 "--tracks '%s' --csv%s", evaluate_path, evaluate_path, gt,
                 tr, v ? " --view 200x100" : "");
        f = popen(cmd, "r");
        assert_non_null(f);
        assert_non_null(fgets(head, sizeof head, f));
        assert_non_null(fgets(line, sizeof line, f));
        assert_int_equal(WEXITSTATUS(pclose(f)), 0);
        for (tok = strtok_r(line, ",\n", &save),
             h = strtok_r(head, ",\n", &save_h); tok && h;
             tok = strtok_r(NULL, ",\n", &save),
             h = strtok_r(NULL, ",\n", &save_h)) {
            if (strcmp(h, "gt") == 0)
                gtn = atoi(tok);
            else if (strcmp(h, "fp") == 0)
                fpn = atoi(tok);
            else if (strcmp(h, "misses") == 0)
                miss = atoi(tok);
            else if (strcmp(h, "view_width") == 0)
                vw = atoi(tok);
            else if (strcmp(h, "view_height") == 0)
                vh = atoi(tok);
        }
        assert_int_equal(gtn, v ? 1 : 3);
        assert_int_equal(miss, v ? 0 : 1);
        assert_int_equal(fpn, 1);
        assert_int_equal(vw, v ? 200 : 0);
        assert_int_equal(vh, v ? 100 : 0);
    }
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd, "'%s' --truth '%s' --tracks '%s' --view "
                 "'%s' --csv >/dev/null 2>&1", evaluate_path, gt, tr,
                 bad[i]);
        assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    }
    unlink(gt);
    unlink(tr);
    rmdir(dir);
}

static void
test_count_accuracy(void **state)
{
    /* Actual in view 2, 4, 0, 1 (frames 1..4); stats in_view 2, 3, 1, 3.
     * Terms 1, 1 - 1/4, (frame 3 left out), 1 - 2/1 = -1: mean
     * (1 + 0.75 - 1) / 3 = 0.25.  Frame 5 (no truth, no row): left out
     * and missing. */
    const char *gt = "1,1,0,0,1,1\n1,2,0,0,1,1\n"
                     "2,1,0,0,1,1\n2,2,0,0,1,1\n2,3,0,0,1,1\n2,4,0,0,1,1\n"
                     "4,1,0,0,1,1\n";
    const char *st = "frame,pts,in_view,total,flow_per_minute,od_N_N\n"
                     "1,0.000,2,2,0.0,0\n2,0.033,3,3,0.0,0\n"
                     "3,,1,3,0.0,0\n4,0.100,3,4,0.0,0\n";
    eval_seq t;
    eval_counts c;
    eval_count_result r;
    eval_params p;
    char err[256];
    FILE *f = fmemopen((void *)(uintptr_t)st, strlen(st), "r");

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    assert_int_equal(eval_read_stats(f, "s.csv", &c, err, sizeof(err)), 0);
    fclose(f);
    assert_int_equal(c.last_frame, 4);
    assert_int_equal(c.in_view[3], 1);
    assert_int_equal(eval_count_accuracy(&t, &c, 5, &p, &r), 0);
    assert_true(r.accuracy == 0.25);
    assert_int_equal(r.frames, 3);
    assert_int_equal(r.zero_frames, 2);
    assert_int_equal(r.zero_frames_nonzero_estimate, 1);
    assert_int_equal(r.missing, 1);
    assert_true(r.mean_actual == 7.0 / 5 && r.mean_estimated == 9.0 / 5);
    eval_counts_free(&c);
    eval_seq_free(&t);
}

static void
test_precision_auc(void **state)
{
    /* Errors 0, 10, 20, 25, inf: 3 of 5 within 20 px.  IoUs 1, 0.5, 0.26,
     * 0, 0: above thresholds 0..0.25 (6 of them): 3; 0.30..0.45 (4): 2;
     * 0.50..0.95 (10; 0.5 is not above 0.5): 1; 1.0: 0.  AUC = (18 + 8 +
     * 10) / 5 / 21 = 12 / 35. */
    const double err[5] = { 0, 10, 20, 25, (double)INFINITY };
    const double iou[5] = { 1, 0.5, 0.26, 0, 0 };
    eval_box a = { 1, 1, 0, 0, 20, 20, 10, 10, 1, 0 };
    eval_box b = a;

    (void)state;
    assert_true(eval_precision(err, 5, 20) == 0.6);
    assert_true(fabs(eval_success_auc(iou, 5) - 12.0 / 35.0) < EPS);
    assert_true(isnan(eval_precision(err, 0, 20)));
    b.left = 10;
    assert_true(fabs(eval_iou(&a, &b) - 1.0 / 3.0) < EPS);
    b.left = 20;
    assert_true(eval_iou(&a, &b) == 0);
    assert_true(eval_iou(&a, &a) == 1);
}

static void
test_target(void **state)
{
    /* Target 1, box (0, 0, 20, 20), frames 1..4.  Track 3: frame 1 on it
     * (error 0, IoU 1), frame 2 10 px right (10, 1/3), frame 3 30 px right
     * (30, 0: out of reach), frame 4 absent (inf, 0).  Track 8 within
     * reach in frame 4 only.  Track 3 has 2 matches, 8 has 1: track 3.
     * RMS = sqrt((0 + 100 + 900) / 3); precision 2 / 4; IoUs 1, 1/3, 0, 0:
     * thresholds 0..0.30 (7): 2, 0.35..0.95 (13): 1, 1: 0; AUC = 27 / 4 /
     * 21 = 9 / 28; mean IoU 1/3. */
    const char *gt = "1,1,0,0,20,20\n2,1,0,0,20,20\n3,1,0,0,20,20\n"
                     "4,1,0,0,20,20\n";
    const char *tr = "1,3,0,0,20,20\n2,3,10,0,20,20\n3,3,30,0,20,20\n"
                     "4,8,5,0,20,20\n";
    eval_seq t, h;
    eval_params p;
    eval_target_result r;

    (void)state;
    params(&p);
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_target(&t, &h, 4, &p, 1, -1, &r), 0);
    assert_int_equal(r.track_id, 3);
    assert_int_equal(r.frames, 4);
    assert_int_equal(r.tracked, 3);
    assert_true(fabs(r.rms - sqrt(1000.0 / 3.0)) < EPS);
    assert_true(r.precision == 0.5);
    assert_true(fabs(r.auc - 9.0 / 28.0) < EPS);
    assert_true(fabs(r.mean_iou - 1.0 / 3.0) < EPS);
    /* Given track 8: only frame 4, error 5. */
    assert_int_equal(eval_target(&t, &h, 4, &p, 1, 8, &r), 0);
    assert_int_equal(r.tracked, 1);
    assert_true(r.rms == 5);
    assert_true(r.precision == 0.25);
    /* A target never matched: no track, every frame lost. */
    assert_int_equal(eval_target(&t, &h, 4, &p, 2, -1, &r), 0);
    assert_int_equal(r.track_id, -1);
    assert_int_equal(r.frames, 0);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_uav123(void **state)
{
    /* Line k is frame k; a NaN line is a frame without the target;
     * tabs and spaces separate as well.  A second file continues. */
    const char *gt = "10,20,30,40\nNaN,NaN,NaN,NaN\n1\t2\t3\t4\n 5 , 6 ,7,8";
    eval_seq t;
    char err[256];
    FILE *f;

    (void)state;
    load(gt, EVAL_UAV123, &t);
    assert_int_equal(t.n, 3);
    assert_int_equal(t.box[0].frame, 1);
    assert_int_equal(t.box[0].id, 1);
    assert_true(t.box[0].cx == 25 && t.box[0].cy == 40);
    assert_int_equal(t.box[1].frame, 3);
    assert_int_equal(t.box[2].frame, 4);
    assert_true(t.box[2].left == 5 && t.box[2].height == 8);
    eval_seq_free(&t);

    eval_seq_init(&t);
    f = fmemopen((void *)(uintptr_t)gt, strlen(gt), "r");
    assert_int_equal(eval_read(f, "a", EVAL_UAV123, 0, &t, err,
                               sizeof(err)), 0);
    fclose(f);
    f = fmemopen((void *)(uintptr_t)gt, strlen(gt), "r");
    assert_int_equal(eval_read(f, "b", EVAL_UAV123, 4, &t, err,
                               sizeof(err)), 0);
    fclose(f);
    assert_int_equal(eval_seq_finish(&t, "a", err, sizeof(err)), 0);
    assert_int_equal(t.n, 6);
    assert_int_equal(t.last_frame, 8);
    eval_seq_free(&t);
}

/* A malformed input must fail with exactly this message. */
static void
bad(const char *text, eval_format fmt, const char *want)
{
    eval_seq s;
    char err[256];

    assert_int_equal(seq_from(text, fmt, &s, err, sizeof(err)), -1);
    assert_string_equal(err, want);
    eval_seq_free(&s);
}

static void
test_malformed(void **state)
{
    (void)state;
    bad("1,1,0,0,10,10\n1,2,3\n", EVAL_TRACKS,
        "t.txt:2: expected at least 6 comma-separated fields, found 3");
    bad("1,1,abc,0,10,10\n", EVAL_TRACKS,
        "t.txt:1: left must be a finite number, not 'abc'");
    bad("\n\n0,1,0,0,10,10\n", EVAL_MOT,
        "t.txt:3: frame must be an integer >= 1, not '0'");
    bad("1,x,0,0,10,10\n", EVAL_MOT,
        "t.txt:1: id must be an integer >= 0, not 'x'");
    bad("1,1,0,0,-1,10\n", EVAL_MOT,
        "t.txt:1: width and height must not be negative");
    bad("1,1,0,0,10,10,1,1,1.5\n", EVAL_MOT,
        "t.txt:1: visibility must be in 0..1, not '1.5'");
    bad("1,1,0,0,10,10,inf\n", EVAL_SCENEGEN,
        "t.txt:1: expected 10 comma-separated fields, found 7");
    bad("1,1,0.00,0.00,20.00,20.00,1.500,10.00,10.00,grey\n", EVAL_SCENEGEN,
        "t.txt:1: visible must be in 0..1, not 1.5");
    bad("1,1,0,0,nan,10\n", EVAL_TRACKS,
        "t.txt:1: width must be a finite number, not 'nan'");
    bad("1,1,0,0,10,10\n2,1,0,0,10,10\n1,1,5,5,10,10\n", EVAL_TRACKS,
        "t.txt:3: frame 1 has id 1 twice (also line 1)");
    bad("1,2,3\n", EVAL_UAV123,
        "t.txt:1: expected 4 fields x,y,w,h, found 3");
    bad("1,2,3,4\n\n1,2,3,4\n", EVAL_UAV123,
        "t.txt:2: blank line in a UAV123 file (a frame without the target "
        "is NaN,NaN,NaN,NaN)");
    bad("1,2,3,x\n", EVAL_UAV123,
        "t.txt:1: h must be a number or NaN, not 'x'");
}

static void
test_stats_malformed(void **state)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        { "frame,pts,total\n1,0,2\n", "s.csv:1: not a templatetrack stats "
          "header (needs frame and in_view columns, e.g. "
          "frame,pts,in_view,total,...)" },
        { "frame,pts,in_view,total\n1,0,2,2\n2,0\n",
          "s.csv:3: expected at least 3 fields, found 2" },
        { "frame,pts,in_view,total\n1,0,-2,2\n",
          "s.csv:2: in_view must be an integer >= 0, not '-2'" },
        { "frame,pts,in_view,total\nx,0,2,2\n",
          "s.csv:2: frame must be an integer >= 1, not 'x'" },
        { "frame,pts,in_view,total\n1,0,2,2\n1,0,2,2\n",
          "s.csv:3: frame 1 appears twice" },
        { "", "s.csv: empty (no header)" },
    };

    (void)state;
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        eval_counts c;
        char err[256] = "";
        char buf[256];
        FILE *f;

        strcpy(buf, cases[i].text);
        /* fmemopen needs a size > 0: /dev/null is the empty file. */
        f = buf[0] ? fmemopen(buf, strlen(buf), "r") :
            fopen("/dev/null", "r");
        assert_non_null(f);
        assert_int_equal(eval_read_stats(f, "s.csv", &c, err, sizeof(err)),
                         -1);
        fclose(f);
        assert_string_equal(err, cases[i].want);
        assert_null(c.in_view);
    }
}

/* HOTA of truth gt against tracks tr (MOT text), all frames. */
static void
hota_of(const char *gt, const char *tr, double min_visible,
        eval_hota_result *r)
{
    eval_seq t, h;
    eval_params p;

    params(&p);
    p.min_visible = min_visible;
    load(gt, EVAL_MOT, &t);
    load(tr, EVAL_TRACKS, &h);
    assert_int_equal(eval_hota(&t, &h, t.last_frame > h.last_frame ?
                               t.last_frame : h.last_frame, &p, r), 0);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

static void
test_hota_alphas(void **state)
{
    (void)state;
    assert_true(eval_hota_alpha(0) == 0.05);
    assert_true(eval_hota_alpha(9) == 0.5);
    assert_true(eval_hota_alpha(18) == 0.95);
}

static void
test_hota_perfect(void **state)
{
    /* Two vehicles over three frames, every box exact (IoU 1): every
     * alpha has TP 6, no FN or FP; each id pair matched in all 3 of its
     * frames: A = 3 / (3 + 3 - 3) = 1.  HOTA = DetA = AssA = LocA = 1. */
    const char *gt = "1,1,0,0,20,20\n1,2,100,100,20,20\n"
                     "2,1,5,0,20,20\n2,2,100,105,20,20\n"
                     "3,1,10,0,20,20\n3,2,100,110,20,20\n";
    const char *tr = "1,7,0,0,20,20\n1,9,100,100,20,20\n"
                     "2,7,5,0,20,20\n2,9,100,105,20,20\n"
                     "3,7,10,0,20,20\n3,9,100,110,20,20\n";
    eval_hota_result r;

    (void)state;
    hota_of(gt, tr, 0, &r);
    assert_true(r.hota == 1);
    assert_true(r.deta == 1);
    assert_true(r.assa == 1);
    assert_true(r.loca == 1);
    assert_true(r.detre == 1 && r.detpr == 1 && r.assre == 1 &&
                r.asspr == 1);
    assert_int_equal(r.gt, 6);
    assert_int_equal(r.hyp, 6);
    for (int a = 0; a < EVAL_HOTA_ALPHAS; a++) {
        assert_int_equal(r.tp[a], 6);
        assert_int_equal(r.fn[a], 0);
        assert_int_equal(r.fp[a], 0);
    }
}

static void
test_hota_switch(void **state)
{
    /* One vehicle over 4 frames; track 5 on it (exactly) in frames 1-2,
     * track 6 in frames 3-4.  Every alpha: TP 4, DetA 1.  Each pair has
     * TPA 2 and TPA + FNA + FPA = 4 + 2 - 2 = 4: A = 0.5 for each of the 4
     * TPs, AssA 0.5.  HOTA = sqrt(1 * 0.5); AssRe = 2/4 = 0.5, AssPr =
     * 2/2 = 1. */
    const char *gt = "1,1,0,0,20,20\n2,1,0,0,20,20\n3,1,0,0,20,20\n"
                     "4,1,0,0,20,20\n";
    const char *tr = "1,5,0,0,20,20\n2,5,0,0,20,20\n3,6,0,0,20,20\n"
                     "4,6,0,0,20,20\n";
    eval_hota_result r;

    (void)state;
    hota_of(gt, tr, 0, &r);
    assert_true(r.deta == 1);
    assert_true(r.assa == 0.5);
    assert_true(fabs(r.hota - sqrt(0.5)) < EPS);
    assert_true(r.assre == 0.5);
    assert_true(r.asspr == 1);
    for (int a = 0; a < EVAL_HOTA_ALPHAS; a++)
        assert_true(r.hota_a[a] == sqrt(0.5));
}

static void
test_hota_missed(void **state)
{
    /* Two vehicles over 2 frames; only vehicle 1 is tracked (exactly).
     * Every alpha: TP 2, FN 2, FP 0: DetA = 2 / 4 = 0.5, DetRe 0.5, DetPr
     * 1; the one pair, TPA 2 of 2 + 2 - 2: AssA 1.  HOTA = sqrt(0.5). */
    const char *gt = "1,1,0,0,20,20\n1,2,100,0,20,20\n"
                     "2,1,0,0,20,20\n2,2,100,0,20,20\n";
    const char *tr = "1,3,0,0,20,20\n2,3,0,0,20,20\n";
    eval_hota_result r;

    (void)state;
    hota_of(gt, tr, 0, &r);
    assert_true(r.deta == 0.5);
    assert_true(r.assa == 1);
    assert_true(r.detre == 0.5);
    assert_true(r.detpr == 1);
    assert_true(fabs(r.hota - sqrt(0.5)) < EPS);
    assert_int_equal(r.tp[0], 2);
    assert_int_equal(r.fn[18], 2);
    assert_int_equal(r.fp[5], 0);
}

static void
test_hota_localisation(void **state)
{
    /* One frame, truth 0,0,30,30, track 10,0,30,30: IoU 600 / 1200 = 0.5.
     * A true positive for alpha 0.05 .. 0.50 (10 thresholds, HOTA 1 each,
     * LocA 0.5), none for 0.55 .. 0.95 (9: FN 1, FP 1, HOTA 0, LocA 1 by
     * convention).  HOTA = DetA = AssA = 10 / 19; LocA = (10 * 0.5 + 9) /
     * 19 = 14 / 19. */
    eval_hota_result r;

    (void)state;
    hota_of("1,1,0,0,30,30\n", "1,4,10,0,30,30\n", 0, &r);
    assert_true(fabs(r.hota - 10.0 / 19) < EPS);
    assert_true(fabs(r.deta - 10.0 / 19) < EPS);
    assert_true(fabs(r.assa - 10.0 / 19) < EPS);
    assert_true(fabs(r.loca - 14.0 / 19) < EPS);
    assert_int_equal(r.tp[9], 1);
    assert_int_equal(r.tp[10], 0);
    assert_int_equal(r.fn[10], 1);
    assert_int_equal(r.fp[10], 1);
    assert_true(r.loca_a[0] == 0.5);
}

static void
test_hota_alignment(void **state)
{
    /* The matching maximises alignment x IoU, not IoU.  Truth A =
     * 0,0,100,10 in frames 1-4; track 1 on it exactly in frames 1-3 and at
     * 25,0,100,10 in frame 4 (IoU 750 / 1250 = 0.6); track 2 only in frame
     * 4, at 0,0,70,10 (IoU 0.7).  Alignment (A,1): 3 + 0.6 / (1.3 + 0.6 -
     * 0.6) = 3.4615 over 4 + 4 - 3.4615: 0.763; (A,2): 0.538 / (4 + 1 -
     * 0.538) = 0.121.  So frame 4 takes track 1 (0.763 x 0.6 > 0.121 x
     * 0.7; by IoU alone track 2).
     * alpha <= 0.6 (12 thresholds): TP 4, FP 1 (track 2): DetA 0.8;
     * (A,1) TPA 4 of 4 + 4 - 4: AssA 1; HOTA sqrt(0.8).
     * alpha >= 0.65 (7): TP 3, FN 1, FP 2: DetA 0.5; TPA 3 of 4 + 4 - 3:
     * AssA 0.6; HOTA sqrt(0.3).
     * HOTA = (12 sqrt(0.8) + 7 sqrt(0.3)) / 19; AssA = (12 + 4.2) / 19. */
    const char *gt = "1,1,0,0,100,10\n2,1,0,0,100,10\n3,1,0,0,100,10\n"
                     "4,1,0,0,100,10\n";
    const char *tr = "1,1,0,0,100,10\n2,1,0,0,100,10\n3,1,0,0,100,10\n"
                     "4,1,25,0,100,10\n4,2,0,0,70,10\n";
    eval_hota_result r;

    (void)state;
    hota_of(gt, tr, 0, &r);
    assert_int_equal(r.tp[11], 4);
    assert_int_equal(r.fp[11], 1);
    assert_int_equal(r.tp[12], 3);
    assert_int_equal(r.fn[12], 1);
    assert_int_equal(r.fp[12], 2);
    assert_true(fabs(r.assa_a[11] - 1) < EPS);
    assert_true(fabs(r.assa_a[12] - 0.6) < EPS);
    assert_true(fabs(r.hota - (12 * sqrt(0.8) + 7 * sqrt(0.3)) / 19) < EPS);
    assert_true(fabs(r.assa - 16.2 / 19) < EPS);
    assert_true(fabs(r.deta - (12 * 0.8 + 7 * 0.5) / 19) < EPS);
}

static void
test_hota_ignored_and_empty(void **state)
{
    /* Truth 2 is 10% visible and ignored at min_visible 0.5: the track on
     * it (IoU 1 >= 0.5) is dropped rather than a false positive; truth 1
     * is tracked exactly: HOTA 1 with one truth box and one track box.
     * At min_visible 0 truth 2 counts, and so does its track: both
     * matched, HOTA 1 with 2 truth and 2 track boxes. */
    const char *gt = "1,1,0,0,20,20,1,1,1\n1,2,100,0,20,20,1,1,0.1\n";
    const char *tr = "1,7,0,0,20,20\n1,8,100,0,20,20\n";
    const char *tr_off = "1,7,0,0,20,20\n1,8,50,0,20,20\n";
    eval_hota_result r;
    eval_seq t, h;
    eval_params p;

    (void)state;
    hota_of(gt, tr, 0.5, &r);
    assert_true(r.hota == 1);
    assert_int_equal(r.gt, 1);
    assert_int_equal(r.hyp, 1);
    hota_of(gt, tr, 0, &r);
    assert_true(r.hota == 1);
    assert_int_equal(r.gt, 2);
    assert_int_equal(r.hyp, 2);
    /* A track far from the ignored truth (IoU 0) stays a false positive:
     * TP 1, FP 1: DetA 0.5, AssA 1. */
    hota_of(gt, tr_off, 0.5, &r);
    assert_int_equal(r.hyp, 2);
    assert_true(r.deta == 0.5);
    assert_true(r.assa == 1);
    /* Nothing at all: NaN; bad arguments: -1. */
    params(&p);
    eval_seq_init(&t);
    eval_seq_init(&h);
    assert_int_equal(eval_seq_finish(&t, "t", NULL, 0), 0);
    assert_int_equal(eval_seq_finish(&h, "h", NULL, 0), 0);
    assert_int_equal(eval_hota(&t, &h, 3, &p, &r), 0);
    assert_true(isnan(r.hota) && isnan(r.deta) && isnan(r.assa));
    assert_int_equal(eval_hota(NULL, &h, 3, &p, &r), -1);
    assert_int_equal(eval_hota(&t, &h, -1, &p, &r), -1);
    eval_seq_free(&t);
    eval_seq_free(&h);
}

int
main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hungarian_beats_greedy),
        cmocka_unit_test(test_perfect),
        cmocka_unit_test(test_switch),
        cmocka_unit_test(test_keeps_previous_match),
        cmocka_unit_test(test_fp_and_miss),
        cmocka_unit_test(test_frame_assignment_max_pairs),
        cmocka_unit_test(test_min_visible),
        cmocka_unit_test(test_view),
        cmocka_unit_test(test_cli_view),
        cmocka_unit_test(test_count_accuracy),
        cmocka_unit_test(test_precision_auc),
        cmocka_unit_test(test_target),
        cmocka_unit_test(test_uav123),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_stats_malformed),
        cmocka_unit_test(test_hota_alphas),
        cmocka_unit_test(test_hota_perfect),
        cmocka_unit_test(test_hota_switch),
        cmocka_unit_test(test_hota_missed),
        cmocka_unit_test(test_hota_localisation),
        cmocka_unit_test(test_hota_alignment),
        cmocka_unit_test(test_hota_ignored_and_empty),
    };

    /* Without evaluate's path (a cross build, whose evaluate this machine
     * cannot run from system()), test_cli_view is skipped. */
    if (argc > 2) {
        fprintf(stderr, "usage: %s [PATH-TO-EVALUATE]\n", argv[0]);
        return 2;
    }
    evaluate_path = argc == 2 ? argv[1] : NULL;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
