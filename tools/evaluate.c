/* evaluate: scores tracks against ground truth (the measures are eval.h's).
 *
 *   evaluate --truth PATH [--truth PATH ...]
 *            [--truth-format scenegen|mot|uav123] --tracks PATH
 *            [--stats PATH] [--threshold 20] [--target ID] [--track ID]
 *            [--min-visible 0] [--view WxH] [--frames N] [--csv]
 *            [--csv-header]
 *
 * --truth       ground truth; several files (UAV123's split sequences,
 *               e.g. truck4_1.txt truck4_2.txt) continue one another's
 *               frames.  Format default scenegen (tools/scenegen --truth).
 * --tracks      tracker output, MOTChallenge text as templatetrack's
 *               tracks-location writes it.
 * --stats       templatetrack's stats-location CSV: the count accuracy
 *               uses its in_view column; without it, the number of tracks
 *               per frame in --tracks.
 * --threshold   centre distance in pixels within which a track may match a
 *               truth box.  Default 20: UAV123's precision threshold, and
 *               just under half of the 3.5 m lane spacing in scenegen's
 *               640x480 clip (about 41 px), so a track cannot be credited
 *               to the car in the next lane; it is also under half of a
 *               car's length (53 px), so a track on a car's end still
 *               counts only if it is near the middle half of the car.
 * --target      the designated target's truth id (default 1: scenegen's
 *               target, and the UAV123 truth's only id).
 * --track       the tracker id to score against it (default: the track
 *               that the CLEAR-MOT matching paired with it most often).
 * --min-visible truth boxes less visible than this fraction are ignored
 *               (not misses; a track on one is not a false positive);
 *               default 0: every box counts.
 * --view        the frame's size, e.g. 640x480: truth boxes whose centre
 *               is outside it are ignored as --min-visible's are.  A
 *               vehicle is followed while its centre is in the frame
 *               (templatetrack), and tools/hover writes a label only then;
 *               scenegen's truth keeps a vehicle while any of it is in
 *               view, giving the centre of its whole body, so that with
 *               this option it is scored by hover's rule.  (MOT and
 *               UAV123 truth give the box's own centre, in view whenever
 *               the box is.)  Default none: every centre counts.
 * --frames      the clip's length (default: the last frame in any input;
 *               scenegen writes no line for a frame without vehicles).
 * --csv         print one CSV line instead of the summary (--csv-header
 *               prints its header).
 *
 * HOTA (eval_hota) matches by IoU, not by --threshold: with tracks whose
 * box is the 16x16 template rather than the vehicle it is low even when
 * every centre is within the threshold.
 *
 * Exit status: 0, 1 on an unreadable or malformed file, 2 on bad
 * arguments.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eval.h"
#include "tools-opt.h"

#define MAX_TRUTH 16

static const char csv_header[] =
    "frames,count_accuracy,count_frames,zero_frames,mean_actual,"
    "mean_estimated,gt,hyp,matches,misses,fp,switches,mota,motp,idf1,idp,"
    "idr,gt_ids,hyp_ids,threshold,min_visible,target_id,track_id,"
    "target_frames,target_tracked,rms,precision20,success_auc,mean_iou,"
    "hota,deta,assa,loca,detre,detpr,assre,asspr,view_width,view_height";

static void
usage(FILE *f)
{
    fputs("usage: evaluate --truth PATH [--truth PATH ...]\n"
          "                [--truth-format scenegen|mot|uav123] "
          "--tracks PATH\n"
          "                [--stats PATH] [--threshold 20] [--target 1] "
          "[--track ID]\n"
          "                [--min-visible 0] [--view WxH] [--frames N] "
          "[--csv] [--csv-header]\n", f);
}

/* Reads one file with eval_read; false with a message. */
static bool
read_seq(const char *path, eval_format fmt, int offset, eval_seq *s)
{
    char err[512];
    FILE *f = fopen(path, "r");
    int rc;

    if (f == NULL) {
        fprintf(stderr, "evaluate: could not open \"%s\": %s\n", path,
                strerror(errno));
        return false;
    }
    rc = eval_read(f, path, fmt, offset, s, err, sizeof(err));
    fclose(f);
    if (rc < 0) {
        fprintf(stderr, "evaluate: %s\n", err);
        return false;
    }
    return true;
}

static bool
finish(eval_seq *s, const char *name)
{
    char err[512];

    if (eval_seq_finish(s, name, err, sizeof(err)) < 0) {
        fprintf(stderr, "evaluate: %s\n", err);
        return false;
    }
    return true;
}

/* --view's WxH, each side 1..1000000; false with a message. */
static bool
view_size(const char *arg, eval_params *p)
{
    const char *a = arg;
    char *end;
    long w, h;

    errno = 0;
    w = strtol(a, &end, 10);
    if (end == a || *end != 'x' || errno != 0 || w < 1 || w > 1000000)
        goto bad;
    a = end + 1;
    h = strtol(a, &end, 10);
    if (end == a || *end != '\0' || errno != 0 || h < 1 || h > 1000000)
        goto bad;
    p->view_width = (int)w;
    p->view_height = (int)h;
    return true;
bad:
    fprintf(stderr, "evaluate: --view wants WIDTHxHEIGHT, each 1..1000000, "
            "not '%s'\n", arg);
    return false;
}

int
main(int argc, char **argv)
{
    const char *truth_path[MAX_TRUTH], *tracks_path = NULL;
    const char *stats_path = NULL;
    int n_truth = 0, target = 1, track = -1, frames = -1, ret = 1;
    bool csv = false;
    eval_format fmt = EVAL_SCENEGEN;
    eval_params p;
    eval_seq truth, tracks;
    eval_counts counts = { NULL, 0 };
    eval_count_result cnt;
    eval_mot_result mot;
    eval_target_result tgt;
    eval_hota_result hota;

    eval_params_init(&p);
    eval_seq_init(&truth);
    eval_seq_init(&tracks);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *a;
        double d;

        if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(o, "--csv") == 0) {
            csv = true;
            continue;
        }
        if (strcmp(o, "--csv-header") == 0) {
            puts(csv_header);
            return 0;
        }
        if ((a = opt_value("evaluate", argc, argv, &i)) == NULL) {
            usage(stderr);
            return 2;
        }
        if (strcmp(o, "--truth") == 0) {
            if (n_truth == MAX_TRUTH) {
                fprintf(stderr, "evaluate: at most %d --truth files\n",
                        MAX_TRUTH);
                return 2;
            }
            truth_path[n_truth++] = a;
        } else if (strcmp(o, "--truth-format") == 0) {
            fmt = eval_format_from_name(a);
            if (fmt == EVAL_FORMAT_COUNT || fmt == EVAL_TRACKS) {
                fprintf(stderr, "evaluate: unknown truth format '%s' "
                        "(scenegen, mot, uav123)\n", a);
                return 2;
            }
        } else if (strcmp(o, "--tracks") == 0) {
            tracks_path = a;
        } else if (strcmp(o, "--stats") == 0) {
            stats_path = a;
        } else if (strcmp(o, "--threshold") == 0) {
            if (!opt_number("evaluate", o, a, 1e-6, 1e6, &d))
                return 2;
            p.threshold = d;
        } else if (strcmp(o, "--min-visible") == 0) {
            if (!opt_number("evaluate", o, a, 0, 1, &d))
                return 2;
            p.min_visible = d;
        } else if (strcmp(o, "--view") == 0) {
            if (!view_size(a, &p))
                return 2;
        } else if (strcmp(o, "--target") == 0) {
            if (!opt_integer("evaluate", o, a, 0, 2147483647L,
                             &target))
                return 2;
        } else if (strcmp(o, "--track") == 0) {
            if (!opt_integer("evaluate", o, a, 0, 2147483647L,
                             &track))
                return 2;
        } else if (strcmp(o, "--frames") == 0) {
            if (!opt_integer("evaluate", o, a, 1, 100000000L,
                             &frames))
                return 2;
        } else {
            fprintf(stderr, "evaluate: unknown option '%s'\n", o);
            usage(stderr);
            return 2;
        }
    }
    if (n_truth == 0 || tracks_path == NULL) {
        fprintf(stderr, "evaluate: needs --truth and --tracks\n");
        usage(stderr);
        return 2;
    }

    for (int i = 0; i < n_truth; i++) {
        int offset = 0;

        /* UAV123 frames run on from the previous file's last line. */
        for (size_t k = 0; k < truth.n; k++)
            offset = truth.box[k].frame > offset ? truth.box[k].frame : offset;
        if (!read_seq(truth_path[i], fmt, offset, &truth))
            goto out;
    }
    if (!finish(&truth, truth_path[0]) ||
        !read_seq(tracks_path, EVAL_TRACKS, 0, &tracks) ||
        !finish(&tracks, tracks_path))
        goto out;
    if (stats_path != NULL) {
        char err[512];
        FILE *f = fopen(stats_path, "r");
        int rc;

        if (f == NULL) {
            fprintf(stderr, "evaluate: could not open \"%s\": %s\n",
                    stats_path, strerror(errno));
            goto out;
        }
        rc = eval_read_stats(f, stats_path, &counts, err, sizeof(err));
        fclose(f);
        if (rc < 0) {
            fprintf(stderr, "evaluate: %s\n", err);
            goto out;
        }
    }
    if (frames < 0) {
        frames = truth.last_frame > tracks.last_frame ? truth.last_frame :
            tracks.last_frame;
        if (counts.last_frame > frames)
            frames = counts.last_frame;
    }
    if (stats_path == NULL && eval_counts_from_seq(&tracks, frames,
                                                   &counts) < 0) {
        fprintf(stderr, "evaluate: out of memory\n");
        goto out;
    }
    if (eval_count_accuracy(&truth, &counts, frames, &p, &cnt) < 0 ||
        eval_clear_mot(&truth, &tracks, frames, &p, &mot) < 0 ||
        eval_hota(&truth, &tracks, frames, &p, &hota) < 0 ||
        eval_target(&truth, &tracks, frames, &p, target, track, &tgt) < 0) {
        fprintf(stderr, "evaluate: out of memory\n");
        goto out;
    }

    if (csv) {
        printf("%d,%.6f,%d,%d,%.4f,%.4f,%ld,%ld,%ld,%ld,%ld,%ld,%.6f,%.4f,"
               "%.6f,%.6f,%.6f,%d,%d,%g,%g,%d,%d,%d,%d,%.4f,%.6f,%.6f,%.6f,"
               "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d\n",
               frames, cnt.accuracy, cnt.frames, cnt.zero_frames,
               cnt.mean_actual, cnt.mean_estimated, mot.gt, mot.hyp,
               mot.matches, mot.misses, mot.fp, mot.switches, mot.mota,
               mot.motp, mot.idf1, mot.idp, mot.idr, mot.gt_ids, mot.hyp_ids,
               p.threshold, p.min_visible, tgt.target_id, tgt.track_id,
               tgt.frames, tgt.tracked, tgt.rms, tgt.precision, tgt.auc,
               tgt.mean_iou, hota.hota, hota.deta, hota.assa, hota.loca,
               hota.detre, hota.detpr, hota.assre, hota.asspr,
               p.view_width, p.view_height);
    } else {
        printf("frames %d, truth %s (%d ids), tracks %s (%d ids)\n", frames,
               truth_path[0], mot.gt_ids, tracks_path, mot.hyp_ids);
        printf("matching: centre distance <= %g px; ", p.threshold);
        if (p.min_visible > 0)
            printf("truth with visible < %g ignored", p.min_visible);
        if (p.min_visible > 0 && p.view_width > 0)
            printf(", and ");
        if (p.view_width > 0)
            printf("truth with its centre outside the %dx%d view ignored",
                   p.view_width, p.view_height);
        if (p.min_visible <= 0 && p.view_width <= 0)
            printf("every truth box counts");
        printf("\n\n");
        printf("count accuracy      %.4f over %d frames (estimate: %s); "
               "%d frames with no vehicle in view left out (%d of them with "
               "an estimate > 0)%s\n",
               cnt.accuracy, cnt.frames, stats_path ? "stats in_view" :
               "tracks per frame", cnt.zero_frames,
               cnt.zero_frames_nonzero_estimate,
               cnt.missing ? ", some frames had no stats row" : "");
        printf("  mean in view      actual %.2f, estimated %.2f\n\n",
               cnt.mean_actual, cnt.mean_estimated);
        printf("MOTA                %.4f  (gt %ld: misses %ld, false "
               "positives %ld, identity switches %ld)\n", mot.mota, mot.gt,
               mot.misses, mot.fp, mot.switches);
        printf("MOTP                %.2f px mean centre distance over %ld "
               "matches\n", mot.motp, mot.matches);
        printf("IDF1                %.4f  (IDP %.4f, IDR %.4f; IDTP %ld, "
               "IDFP %ld, IDFN %ld)\n", mot.idf1, mot.idp, mot.idr, mot.idtp,
               mot.idfp, mot.idfn);
        if (mot.ignored > 0)
            printf("  %ld track boxes on ignored truth left out\n",
                   mot.ignored);
        printf("HOTA                %.4f  (DetA %.4f, AssA %.4f, LocA "
               "%.4f; IoU, mean over alpha 0.05..0.95)\n", hota.hota,
               hota.deta, hota.assa, hota.loca);
        printf("  DetRe %.4f, DetPr %.4f, AssRe %.4f, AssPr %.4f; at alpha "
               "0.5: HOTA %.4f (TP %ld, FN %ld, FP %ld)\n", hota.detre,
               hota.detpr, hota.assre, hota.asspr, hota.hota_a[9],
               hota.tp[9], hota.fn[9], hota.fp[9]);
        printf("\ntarget %d", tgt.target_id);
        if (tgt.track_id >= 0)
            printf(" against track %d%s", tgt.track_id,
                   track < 0 ? " (the most matched)" : "");
        else
            printf(" (no track ever matched it)");
        printf(": in the truth %d frames, tracked in %d\n", tgt.frames,
               tgt.tracked);
        printf("  RMS centre error  %.2f px (over the tracked frames)\n",
               tgt.rms);
        printf("  precision @%g px  %.4f\n", p.precision_px, tgt.precision);
        printf("  success AUC       %.4f (21 IoU thresholds 0..1; mean IoU "
               "%.4f)\n", tgt.auc, tgt.mean_iou);
    }
    ret = 0;
out:
    eval_seq_free(&truth);
    eval_seq_free(&tracks);
    eval_counts_free(&counts);
    return ret;
}
