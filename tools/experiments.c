/* experiments: the paper's experiments reproduced on tools/scene.h's
 * synthetic clips, with libtrack's tracker, printed as markdown tables.
 *
 *   experiments [--out DIR] [--no-plot] [--fig7-only]
 *               [--search full|predictive]
 *
 * --search: the tracker's search mode (lt-tracker.h), full by default.
 *
 * 1. Figure 7, the alpha sweep: the u-turn car (scenario uturn, 640 x 480,
 *    300 frames, seed 1, the default camera) designated on frame 1 at its
 *    truth centre and tracked with the default template and search sizes,
 *    one tracker for each alpha = 0.005, 0.015, ..., 0.995 (and 0.5), all
 *    fed the same frames.  The centre error of a frame is the distance
 *    from the track's centre to the truth centre; once the tracker has
 *    abandoned the target (it only does when the match reaches the frame's
 *    edge: max_score is 0 by default), the error is the distance from the
 *    last tracked position, so an abandoned track keeps paying for every
 *    frame the car stays in view.  Printed per alpha: RMS over every frame
 *    the car is in view, RMS over the frames the tracker still held it,
 *    the largest error, the frames held, and the frames survived: frames
 *    from frame 1 until the error first exceeds 20 pixels (UAV123's
 *    precision threshold, under half a lane) -- the track is lost then,
 *    whether or not the tracker noticed.  Then the characteristic alphas
 *    on seeds 1..5, in the default light and in constant light.
 * 2. The camera-motion limit: scenario single (a car driving straight
 *    across, nothing else moving), in constant light (the lighting drift
 *    alone defeats alpha 0.025 on some seeds: figure 7), with gusts of --jitter 0, 4, ..., 64
 *    (W / 10) pixels in one frame, seeds 1..3.  The car is designated on
 *    the first frame its centre is at least N_t / 2 + N_search / 2 pixels
 *    inside the image and scored until the last such frame; it survives
 *    when the tracker holds it with a centre error of at most 5 pixels in
 *    every frame of that window (and, loosely, stays on the car when the
 *    error never exceeds 26.5 pixels, half the car's length).
 * 3. The occlusion limit: the same with a tree covering --occlusion 0,
 *    0.1, ..., 1 of the template at the image centre, constant light and
 *    no camera shake, so that the occlusion alone decides.
 *
 * CSVs go to DIR (default experiments-out): fig7-alpha.csv (the table),
 * fig7-error.csv (error over time for alpha 0.005, 0.025, 0.155, 0.5 and
 * 0.995), jitter.csv, occlusion.csv; then tools/plot.py, run with
 * /usr/bin/python3 if it is there, makes fig7-error.png, fig7-rms.png and
 * limits.png (skipped with a message if it is absent or lacks
 * matplotlib).  --fig7-only skips the limit sweeps (which take about two
 * minutes on one core).
 * Everything is deterministic: the same build prints the same tables.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <libtrack/libtrack.h>

#include "eval.h"
#include "scene.h"

#ifndef EXP_PLOT_SCRIPT
#define EXP_PLOT_SCRIPT "tools/plot.py"
#endif

#define WIDTH 640
#define HEIGHT 480
#define FRAMES 300
#define MAX_BOXES 256
#define LOST_PX 20.0      /* Figure 7: lost beyond this */
#define LIMIT_PX 5.0      /* the limit sweeps: tracked within this */
#define ON_CAR_PX 26.5    /* the limit sweeps, loosely: on the car (half
                             of a 4.5 m car's 53 px at 640) */
#define ALPHA_STEPS 100   /* 0.005 .. 0.995 */
#define SEEDS 3

/* One clip tracked by one tracker per alpha. */
typedef struct {
    int frames;           /* frames rendered */
    double *tx, *ty;      /* truth centre per frame 1..frames, NaN out of
                             view */
    int n_alpha;
    double *err;          /* err[a * (frames + 1) + f], NaN before the
                             designation */
    bool *held;           /* the tracker still had the target */
    double *px, *py;      /* its (last) tracked centre, same indexing */
    int *end_frame;       /* frame of the abandonment per alpha, 0 none */
    int first, last;      /* window scored: designation .. last */
} run_result;

typedef struct {
    int end_frame;
    int frame;
} end_note;

/* --search. */
static lt_search_mode search_mode = LT_SEARCH_FULL;

static void
on_end(const lt_track *track, lt_end_reason reason, void *user_data)
{
    end_note *n = user_data;

    (void)track;
    (void)reason;
    n->end_frame = n->frame;
}

static void
die(const char *what)
{
    fprintf(stderr, "experiments: %s\n", what);
    exit(1);
}

static void *
xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);

    if (!p)
        die("out of memory");
    return p;
}

static void
run_free(run_result *r)
{
    free(r->tx);
    free(r->ty);
    free(r->err);
    free(r->held);
    free(r->px);
    free(r->py);
    free(r->end_frame);
}

/* Whether (x, y) lies margin pixels or more inside the image. */
static bool
inside(double x, double y, double margin)
{
    return x >= margin && y >= margin && x <= WIDTH - 1 - margin &&
           y <= HEIGHT - 1 - margin;
}

/* Renders the clip of sc and tracks its target (id 1) with one tracker per
 * alpha.  margin 0: designate on the first frame in view (where the
 * template fits) and score every frame in view; margin > 0: designate on
 * the first frame whose truth centre is margin inside the image and score
 * up to the last frame of that stretch (rendering stops there). */
static void
run_clip(const scene_config *sc, const double *alpha, int n_alpha,
         double margin, run_result *r)
{
    char err[256];
    scene *s;
    scene_box *boxes = xcalloc(MAX_BOXES, sizeof(*boxes));
    uint8_t *rgb = xcalloc((size_t)WIDTH * HEIGHT * 3, 1);
    uint8_t *gray = xcalloc((size_t)WIDTH * HEIGHT, 1);
    lt_tracker **tr = xcalloc((size_t)n_alpha, sizeof(*tr));
    end_note *note = xcalloc((size_t)n_alpha, sizeof(*note));
    int *id = xcalloc((size_t)n_alpha, sizeof(*id));
    double *lx = xcalloc((size_t)n_alpha, sizeof(*lx));
    double *ly = xcalloc((size_t)n_alpha, sizeof(*ly));
    lt_image img, gimg;
    int n, f, a;
    size_t cells;

    if (scene_new(sc, &s, err, sizeof(err)) < 0)
        die(err);
    memset(r, 0, sizeof(*r));
    r->frames = sc->frames;
    r->n_alpha = n_alpha;
    cells = (size_t)n_alpha * (size_t)(sc->frames + 1);
    r->tx = xcalloc((size_t)sc->frames + 1, sizeof(double));
    r->ty = xcalloc((size_t)sc->frames + 1, sizeof(double));
    r->err = xcalloc(cells, sizeof(double));
    r->held = xcalloc(cells, sizeof(bool));
    r->px = xcalloc(cells, sizeof(double));
    r->py = xcalloc(cells, sizeof(double));
    r->end_frame = xcalloc((size_t)n_alpha, sizeof(int));
    for (f = 0; f <= sc->frames; f++)
        r->tx[f] = r->ty[f] = (double)NAN;
    for (size_t i = 0; i < cells; i++)
        r->err[i] = (double)NAN;
    for (a = 0; a < n_alpha; a++) {
        lt_tracker_config tc;

        lt_tracker_config_init(&tc, WIDTH, HEIGHT);
        tc.alpha = alpha[a];
        tc.capacity = 1;
        tc.search_mode = search_mode;
        if (lt_tracker_new(&tc, &tr[a]) < 0 ||
            lt_tracker_set_end_callback(tr[a], on_end, &note[a]) < 0)
            die(lt_last_error());
    }
    lt_image_init(&img, rgb, WIDTH * 3, WIDTH, HEIGHT, LT_FORMAT_RGB);
    lt_image_init(&gimg, gray, WIDTH, WIDTH, HEIGHT, LT_FORMAT_GRAY8);

    while ((n = scene_next(s, rgb, WIDTH * 3, boxes, MAX_BOXES)) >= 0) {
        bool in_view = n > 0 && boxes[0].id == 1;
        double cx = in_view ? boxes[0].cx : (double)NAN;
        double cy = in_view ? boxes[0].cy : (double)NAN;
        bool scored;

        f = scene_frame(s);
        r->tx[f] = cx;
        r->ty[f] = cy;
        scored = in_view && (margin <= 0 || inside(cx, cy, margin));
        if (r->first && !scored) {
            r->last = f - 1;
            break;
        }
        if (!scored)
            continue;
        if (lt_image_to_gray(&img, gray, WIDTH) < 0)
            die(lt_last_error());
        if (!r->first) {
            int ix = (int)lround(cx), iy = (int)lround(cy), ret = 0;

            for (a = 0; a < n_alpha && ret >= 0; a++) {
                ret = lt_tracker_add(tr[a], &gimg, ix, iy);
                id[a] = ret;
                lx[a] = ix;
                ly[a] = iy;
            }
            if (ret == LT_ERROR_RANGE)
                continue;  /* the template does not fit yet */
            if (ret < 0)
                die(lt_last_error());
            r->first = f;
        } else {
            for (a = 0; a < n_alpha; a++) {
                note[a].frame = f;
                if (lt_tracker_update(tr[a], &gimg) < 0)
                    die(lt_last_error());
            }
        }
        for (a = 0; a < n_alpha; a++) {
            size_t i = (size_t)a * (size_t)(sc->frames + 1) + (size_t)f;
            lt_track t;

            if (lt_tracker_lookup(tr[a], id[a], &t) == 0) {
                lx[a] = t.x;
                ly[a] = t.y;
                r->held[i] = true;
            }
            r->err[i] = hypot(lx[a] - cx, ly[a] - cy);
            r->px[i] = lx[a];
            r->py[i] = ly[a];
        }
    }
    if (r->first && !r->last)
        r->last = scene_frame(s);
    for (a = 0; a < n_alpha; a++) {
        r->end_frame[a] = note[a].end_frame;
        lt_tracker_free(tr[a]);
    }
    scene_free(s);
    free(boxes);
    free(rgb);
    free(gray);
    free(tr);
    free(note);
    free(id);
    free(lx);
    free(ly);
}

/* Per-alpha figures over the scored window. */
typedef struct {
    double rms, rms_held, max, precision;
    int frames, held, survived;
} alpha_stats;

static void
stats(const run_result *r, int a, double lost_px, alpha_stats *out)
{
    const double *e = r->err + (size_t)a * (size_t)(r->frames + 1);
    const bool *h = r->held + (size_t)a * (size_t)(r->frames + 1);
    double s2 = 0, s2h = 0;
    bool lost = false;
    int f;

    memset(out, 0, sizeof(*out));
    for (f = r->first; r->first && f <= r->last; f++) {
        if (isnan(r->tx[f]))
            continue;
        out->frames++;
        s2 += e[f] * e[f];
        if (h[f]) {
            out->held++;
            s2h += e[f] * e[f];
        }
        if (e[f] > out->max)
            out->max = e[f];
        if (!lost && h[f] && e[f] <= lost_px)
            out->survived++;
        else
            lost = true;
    }
    out->rms = out->frames ? sqrt(s2 / out->frames) : (double)NAN;
    out->rms_held = out->held ? sqrt(s2h / out->held) : (double)NAN;
    out->precision = out->frames ?
        eval_precision(e + r->first, r->last - r->first + 1, LOST_PX) : (double)NAN;
}

static FILE *
open_out(const char *dir, const char *name)
{
    char path[4096];
    FILE *f;

    snprintf(path, sizeof(path), "%s/%s", dir, name);
    f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "experiments: %s: %s\n", path, strerror(errno));
        exit(1);
    }
    return f;
}

static void
close_out(FILE *f)
{
    if (fclose(f) != 0)
        die("write error");
}

static void
figure7(const char *dir)
{
    static const double chosen[] = { 0.005, 0.025, 0.155, 0.5, 0.995 };
    double alpha[ALPHA_STEPS + 1];
    int pick[5];
    scene_config sc;
    run_result r;
    alpha_stats st;
    FILE *csv;
    int a, k, f, best = 0;
    double best_rms = (double)INFINITY;

    for (a = 0; a < ALPHA_STEPS; a++)
        alpha[a] = (5 + 10 * a) / 1000.0;
    alpha[ALPHA_STEPS] = 0.5;  /* characteristic, not on the grid */
    scene_config_init(&sc, WIDTH, HEIGHT);
    sc.scenario = SCENE_UTURN;
    sc.frames = FRAMES;
    run_clip(&sc, alpha, ALPHA_STEPS + 1, 0, &r);

    printf("### Figure 7: the alpha sweep (u-turn)\n\n");
    printf("Scenario uturn, %d x %d, %d frames, seed 1, default camera "
           "(gusts W/40); the red car designated on frame %d at its truth "
           "centre; template %d, search %d (the defaults); one tracker per "
           "alpha on the same frames.  RMS: centre error over all %d frames "
           "the car is in view, an abandoned track scored from its last "
           "position.  Survived: frames from the designation until the "
           "error first exceeds %.0f px.\n\n",
           WIDTH, HEIGHT, FRAMES, r.first, lt_default_template_size(WIDTH,
           HEIGHT), lt_default_search_size(WIDTH, HEIGHT),
           r.last - r.first + 1, LOST_PX);
    printf("| alpha | RMS (px) | RMS while held (px) | max (px) | "
           "frames held | frames survived | precision@20 |\n");
    printf("|---:|---:|---:|---:|---:|---:|---:|\n");
    csv = open_out(dir, "fig7-alpha.csv");
    fprintf(csv, "alpha,rms,rms_held,max,frames,held,survived,precision20,"
            "end_frame\n");
    for (a = 0; a <= ALPHA_STEPS; a++) {
        stats(&r, a, LOST_PX, &st);
        if (a < ALPHA_STEPS && st.rms < best_rms) {
            best_rms = st.rms;
            best = a;
        }
        printf("| %.3f%s | %.2f | %.2f | %.1f | %d/%d | %d | %.3f |\n",
               alpha[a], a == ALPHA_STEPS ? " (extra)" : "", st.rms,
               st.rms_held, st.max, st.held, st.frames, st.survived,
               st.precision);
        fprintf(csv, "%.3f,%.4f,%.4f,%.4f,%d,%d,%d,%.4f,%d\n", alpha[a],
                st.rms, st.rms_held, st.max, st.frames, st.held,
                st.survived, st.precision, r.end_frame[a]);
    }
    close_out(csv);
    printf("\nLowest RMS on the grid: alpha %.3f, %.2f px.\n\n", alpha[best],
           best_rms);

    for (k = 0; k < 5; k++) {
        pick[k] = ALPHA_STEPS;
        for (a = 0; a <= ALPHA_STEPS; a++)
            if (fabs(alpha[a] - chosen[k]) < 1e-9) {
                pick[k] = a;
                break;
            }
    }
    csv = open_out(dir, "fig7-error.csv");
    fprintf(csv, "frame,truth_x,truth_y");
    for (k = 0; k < 5; k++)
        fprintf(csv, ",err_%.3f,held_%.3f,x_%.3f,y_%.3f", chosen[k],
                chosen[k], chosen[k], chosen[k]);
    fprintf(csv, "\n");
    for (f = r.first; f <= r.last; f++) {
        fprintf(csv, "%d,%.2f,%.2f", f, r.tx[f], r.ty[f]);
        for (k = 0; k < 5; k++) {
            size_t i = (size_t)pick[k] * (size_t)(r.frames + 1) + (size_t)f;

            fprintf(csv, ",%.3f,%d,%.0f,%.0f", r.err[i], r.held[i] ? 1 : 0,
                    r.px[i], r.py[i]);
        }
        fprintf(csv, "\n");
    }
    close_out(csv);
    run_free(&r);

    /* The same on other seeds (other camera shake, light and noise), to
     * tell the trend from this one clip's accidents. */
    printf("The same sweep on seeds 1..5, then on the same seeds in "
           "constant light (RMS in px; survived frames of %d in "
           "brackets):\n\n| seed |", FRAMES);
    for (k = 0; k < 5; k++)
        printf(" alpha %.3f |", chosen[k]);
    printf(" lowest RMS on the grid |\n|---:|");
    for (k = 0; k < 6; k++)
        printf("---:|");
    printf("\n");
    /* Then seeds 1..5 again in constant light (lighting 0: no brightness
     * drift, cloud shadows or vignetting), to see whether the slow
     * templates fail for want of following the light. */
    for (int run = 0; run < 10; run++) {
        int seed = run % 5 + 1;

        sc.seed = (uint64_t)seed;
        sc.lighting = run < 5 ? 1 : 0;
        run_clip(&sc, alpha, ALPHA_STEPS + 1, 0, &r);
        printf("| %d%s |", seed, run < 5 ? "" : ", constant light");
        for (k = 0; k < 5; k++) {
            stats(&r, pick[k], LOST_PX, &st);
            printf(" %.2f (%d) |", st.rms, st.survived);
        }
        best_rms = (double)INFINITY;
        for (a = 0; a < ALPHA_STEPS; a++) {
            stats(&r, a, LOST_PX, &st);
            if (st.rms < best_rms) {
                best_rms = st.rms;
                best = a;
            }
        }
        printf(" %.3f: %.2f |\n", alpha[best], best_rms);
        run_free(&r);
    }
    printf("\n");
}

/* One limit sweep over values[0..n) of the setting that set() applies; the
 * largest value below which every value passed on every seed. */
typedef void (*apply_fn)(scene_config *sc, double v);

static void
apply_jitter(scene_config *sc, double v)
{
    sc->lighting = 0;
    sc->jitter = v;
}

static void
apply_occlusion(scene_config *sc, double v)
{
    sc->lighting = 0;
    sc->jitter = 0;
    sc->occlusion = v;
}

static void
sweep(const char *dir, const char *file, const char *title,
      const char *unit, const double *values, int n, apply_fn apply)
{
    double alpha = LT_DEFAULT_ALPHA;
    double margin = lt_default_template_size(WIDTH, HEIGHT) / 2 +
                    lt_default_search_size(WIDTH, HEIGHT) / 2;
    FILE *csv = open_out(dir, file);
    int v, seed, largest[SEEDS + 1], largest_on[SEEDS + 1];
    bool all_pass[SEEDS + 1], all_on[SEEDS + 1];

    for (seed = 1; seed <= SEEDS; seed++) {
        largest[seed] = largest_on[seed] = -1;
        all_pass[seed] = all_on[seed] = true;
    }
    printf("| %s | seed | frames scored | frames held | first frame off "
           "> %.0f px | max error (px) | RMS (px) | last error (px) | "
           "within %.0f px to the end | on the car (<= %.1f px) |\n", unit,
           LIMIT_PX, LIMIT_PX, ON_CAR_PX);
    printf("|---:|---:|---:|---:|---:|---:|---:|---:|:---:|:---:|\n");
    fprintf(csv, "value,seed,first,last,frames,held,max,rms,pass\n");
    for (v = 0; v < n; v++) {
        for (seed = 1; seed <= SEEDS; seed++) {
            scene_config sc;
            run_result r;
            alpha_stats st;
            bool pass, on;
            char off[32];

            scene_config_init(&sc, WIDTH, HEIGHT);
            sc.scenario = SCENE_SINGLE;
            sc.frames = FRAMES;
            sc.seed = (uint64_t)seed;
            apply(&sc, values[v]);
            run_clip(&sc, &alpha, 1, margin, &r);
            stats(&r, 0, LIMIT_PX, &st);
            pass = st.frames > 0 && st.survived == st.frames;
            on = st.frames > 0 && st.held == st.frames &&
                 st.max <= ON_CAR_PX;
            all_pass[seed] = all_pass[seed] && pass;
            if (all_pass[seed])
                largest[seed] = v;
            all_on[seed] = all_on[seed] && on;
            if (all_on[seed])
                largest_on[seed] = v;
            if (pass)
                snprintf(off, sizeof(off), "-");
            else
                snprintf(off, sizeof(off), "%d", r.first + st.survived);
            printf("| %g | %d | %d..%d | %d/%d | %s | %.1f | %.2f | %.1f | "
                   "%s | %s |\n", values[v], seed, r.first, r.last, st.held,
                   st.frames, off, st.max, st.rms,
                   r.err[r.last], pass ? "yes" : "no", on ? "yes" : "no");
            fprintf(csv, "%g,%d,%d,%d,%d,%d,%.4f,%.4f,%d\n", values[v],
                    seed, r.first, r.last, st.frames, st.held, st.max,
                    st.rms, pass ? 1 : 0);
            run_free(&r);
        }
    }
    close_out(csv);
    printf("\n%s, the largest value up to which every value was survived "
           "(within %.0f px to the end):", title, LIMIT_PX);
    for (seed = 1; seed <= SEEDS; seed++) {
        if (largest[seed] >= 0)
            printf(" seed %d: %g;", seed, values[largest[seed]]);
        else
            printf(" seed %d: none (fails at %g);", seed, values[0]);
    }
    printf("\n%s, the same with the track only required to stay on the "
           "car (held, error <= %.1f px):", title, ON_CAR_PX);
    for (seed = 1; seed <= SEEDS; seed++) {
        if (largest_on[seed] >= 0)
            printf(" seed %d: %g;", seed, values[largest_on[seed]]);
        else
            printf(" seed %d: none (fails at %g);", seed, values[0]);
    }
    printf("\n\n");
}

static void
limits(const char *dir)
{
    double jit[17], occ[11];
    int k;

    for (k = 0; k < 17; k++)
        jit[k] = 4.0 * k;
    for (k = 0; k < 11; k++)
        occ[k] = k / 10.0;

    printf("### Camera motion limit\n\n");
    printf("Scenario single, %d x %d, seeds 1..%d, alpha %.3f, template "
           "%d, search %d, constant light (lighting drift alone defeats "
           "the slow template, see figure 7); a gust moves the image by the given pixels in "
           "one frame every 1.5..4 s (vibration up to a tenth of it "
           "between).  Scored from the first to the last frame where the "
           "car's centre is N_t/2 + N_search/2 inside the image.\n\n",
           WIDTH, HEIGHT, SEEDS, LT_DEFAULT_ALPHA,
           lt_default_template_size(WIDTH, HEIGHT),
           lt_default_search_size(WIDTH, HEIGHT));
    sweep(dir, "jitter.csv", "Camera motion", "jitter (px)", jit, 17,
          apply_jitter);

    printf("### Occlusion limit\n\n");
    printf("Scenario single, constant light, no camera shake, a tree "
           "covering the given "
           "fraction of the template at the image centre; otherwise as "
           "above.\n\n");
    sweep(dir, "occlusion.csv", "Occlusion", "occlusion", occ, 11,
          apply_occlusion);
}

static void
plot(const char *dir)
{
    char cmd[8192];
    int ret;

    snprintf(cmd, sizeof(cmd), "/usr/bin/python3 '%s' '%s'", EXP_PLOT_SCRIPT,
             dir);
    ret = system(cmd);
    if (ret != 0)
        fprintf(stderr, "experiments: no plots (%s failed: needs "
                "/usr/bin/python3 with python3-matplotlib)\n", cmd);
}

int
main(int argc, char **argv)
{
    const char *dir = "experiments-out";
    bool do_plot = true, do_limits = true;
    int i;

    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            dir = argv[++i];
        } else if (!strcmp(argv[i], "--no-plot")) {
            do_plot = false;
        } else if (!strcmp(argv[i], "--fig7-only")) {
            do_limits = false;
        } else if (!strcmp(argv[i], "--search") && i + 1 < argc &&
                   (!strcmp(argv[i + 1], "full") ||
                    !strcmp(argv[i + 1], "predictive"))) {
            search_mode = !strcmp(argv[++i], "full") ? LT_SEARCH_FULL
                                                     : LT_SEARCH_PREDICTIVE;
        } else {
            fprintf(stderr, "usage: experiments [--out DIR] [--no-plot] "
                    "[--fig7-only] [--search full|predictive]\n");
            return 2;
        }
    }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "experiments: %s: %s\n", dir, strerror(errno));
        return 1;
    }
    figure7(dir);
    if (do_limits)
        limits(dir);
    fflush(stdout);
    if (do_plot)
        plot(dir);
    return 0;
}
