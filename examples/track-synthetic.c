/* track-synthetic: libtrack's main example.  It generates a 640x480
 * sequence of textured vehicles moving over a textured ground (steady
 * drive, a turn, gusty jumps of up to W/20 pixels a frame, one that drives
 * out of view), designates each vehicle on the first frame as a person
 * would, tracks them all with libtrack, and prints what it found against
 * the truth it drew.
 *
 * Usage: track-synthetic [frames]   (default 300) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libtrack/libtrack.h>

#include "synth.h"

#define W 640
#define H 480
#define P 32          /* vehicle patch side */
#define NV 4

typedef struct {
    const char *what;
    int id;           /* tracker id, or < 0 */
    double sum_err2;
    double max_err;
    int frames;
    const char *end;
} vehicle;

/* Centre of vehicle v at frame k, in pixels. */
static void
truth(int v, int k, int *x, int *y)
{
    switch (v) {
    case 0: /* steady drive east-south-east */
        *x = 100 + 1 * k;
        *y = 120 + k / 3;
        return;
    case 1: /* a slow left turn */
        *x = 320 + (int)lrint(120 * cos(k * 0.02));
        *y = 260 + (int)lrint(120 * sin(k * 0.02));
        return;
    case 2: /* gusts: jumps of W / 20 = 32 pixels on each axis */
        *x = 480 + ((k / 20) % 2) * 32;
        *y = 380 - ((k / 10) % 2) * 32;
        return;
    default: /* drives out of view through the west side */
        *x = 200 - 2 * k;
        *y = 400;
        return;
    }
}

static void
on_end(const lt_track *t, lt_end_reason reason, void *data)
{
    vehicle *vs = data;

    for (int v = 0; v < NV; v++)
        if (vs[v].id == t->id)
            vs[v].end = lt_end_reason_name(reason);
}

int
main(int argc, char **argv)
{
    int frames = argc > 1 ? atoi(argv[1]) : 300;
    uint8_t *ground = malloc(W * H), *frame = malloc(W * H);
    uint8_t patches[NV][P * P];
    vehicle vs[NV] = {
        { "steady drive", -1, 0, 0, 0, "tracked to the end" },
        { "turning", -1, 0, 0, 0, "tracked to the end" },
        { "gusty jumps of W/20", -1, 0, 0, 0, "tracked to the end" },
        { "driving out of view", -1, 0, 0, 0, "tracked to the end" },
    };
    lt_tracker_config cfg;
    lt_tracker *tr;
    lt_image img;
    int ret;

    if (!ground || !frame || frames < 1) {
        fprintf(stderr, "usage: %s [frames >= 1]\n", argv[0]);
        return 2;
    }
    synth_texture(ground, W, W, H, 12, 70, 140, 6, 1);
    for (int v = 0; v < NV; v++)
        synth_texture(patches[v], P, P, P, 4, 20, 235, 10, 100 + v);

    lt_tracker_config_init(&cfg, W, H);
    ret = lt_tracker_new(&cfg, &tr);
    if (ret < 0) {
        fprintf(stderr, "lt_tracker_new: %s\n", lt_last_error());
        return 1;
    }
    lt_tracker_get_config(tr, &cfg);
    lt_tracker_set_end_callback(tr, on_end, vs);
    printf("libtrack %s, %s kernels: %dx%d, template %d, search %d, a = %g\n",
           lt_version(), lt_simd_name(lt_simd_active()), W, H,
           cfg.template_size, cfg.search_size, cfg.alpha);
    lt_image_init(&img, frame, W, W, H, LT_FORMAT_GRAY8);

    for (int k = 0; k < frames; k++) {
        memcpy(frame, ground, W * H);
        for (int v = 0; v < NV; v++) {
            int x, y;

            truth(v, k, &x, &y);
            synth_paste(frame, W, W, H, patches[v], P, P, P, x - P / 2,
                        y - P / 2);
        }
        synth_noise(frame, W, W, H, 4, 1000 + k);

        if (k == 0) {
            for (int v = 0; v < NV; v++) {
                int x, y;

                truth(v, 0, &x, &y);
                vs[v].id = lt_tracker_add(tr, &img, x, y);
                if (vs[v].id < 0)
                    fprintf(stderr, "add %s: %s\n", vs[v].what,
                            lt_last_error());
            }
            continue;
        }
        lt_tracker_update(tr, &img);
        for (int v = 0; v < NV; v++) {
            lt_track t;
            int x, y;
            double e;

            if (lt_tracker_lookup(tr, vs[v].id, &t) < 0)
                continue;
            truth(v, k, &x, &y);
            e = hypot(t.x - x, t.y - y);
            vs[v].sum_err2 += e * e;
            vs[v].frames++;
            if (e > vs[v].max_err)
                vs[v].max_err = e;
        }
        if (k % 50 == 0)
            printf("frame %4d: %d targets in view\n", k,
                   lt_tracker_count(tr));
    }

    printf("\n%-22s %4s %7s %10s %8s  %s\n", "vehicle", "id", "frames",
           "RMS error", "max", "end");
    for (int v = 0; v < NV; v++)
        printf("%-22s %4d %7d %8.2f px %5.1f px  %s\n", vs[v].what, vs[v].id,
               vs[v].frames,
               vs[v].frames ? sqrt(vs[v].sum_err2 / vs[v].frames) : 0.0,
               vs[v].max_err, vs[v].end);

    lt_tracker_free(tr);
    free(ground);
    free(frame);
    return 0;
}
