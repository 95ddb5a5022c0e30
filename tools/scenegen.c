/* scenegen: writes a synthetic aerial traffic clip and its ground truth
 * (the scene model is tools/scene.h).
 *
 *   scenegen [--width 640] [--height 480] [--frames 300] [--fps 30]
 *            [--seed 1] [--scenario traffic|uturn|single]
 *            [--jitter PIXELS] [--drift PIXELS] [--rotation DEG_PER_S]
 *            [--zoom FRACTION] [--occlusion FRACTION]
 *            [--vehicle-scale S] [--template-size N] [--noise SIGMA]
 *            [--lighting L] [--clutter C] [--traffic T]
 *            [--palette mixed|saturated] [--info] --video PATH|-
 *            [--truth PATH]
 *
 * The video is raw packed RGB, width * height * 3 bytes a frame, rows top
 * to bottom, no header, to PATH or to stdout for "-":
 *
 *   scenegen --video - --truth gt.txt | gst-launch-1.0 fdsrc !
 *     rawvideoparse format=rgb width=640 height=480 framerate=30/1 !
 *     videoconvert ! jpegenc ! avimux ! filesink location=clip.avi
 *
 * The ground truth is a MOTChallenge-style text file, one line per vehicle
 * in view per frame, no header, sorted by frame then id:
 *
 *   frame,id,left,top,width,height,visible,cx,cy,colour_class
 *
 *   frame         1-based
 *   id            >= 1, stable for the vehicle's life; 1 is the scenario's
 *                 target (a red car), the others count up in order of
 *                 first appearance
 *   left..height  axis-aligned bounding box, in image pixels, of the
 *                 vehicle's body after the camera warp, clipped to the
 *                 image; pixel (i, j) has its centre at (i, j), so the
 *                 image spans [-0.5, W - 0.5] x [-0.5, H - 0.5]
 *   visible       fraction of the body inside the image and not under a
 *                 tree, 0..1
 *   cx,cy         centre of the body in image pixels (unclipped)
 *   colour_class  saturated | grey | white | black
 *
 * The same arguments give the same bytes.  --info prints what the scene
 * knows about the target (frames in view, key frame, occlusion achieved)
 * and the scale to stderr.  Exit status: 0, 1 on a write error, 2 on bad
 * arguments.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

static void
usage(FILE *f)
{
    fputs("usage: scenegen [--width 640] [--height 480] [--frames 300] "
          "[--fps 30]\n"
          "                [--seed 1] [--scenario traffic|uturn|single]\n"
          "                [--jitter PIXELS] [--drift PIXELS] "
          "[--rotation DEG_PER_S]\n"
          "                [--zoom FRACTION] [--occlusion FRACTION]\n"
          "                [--vehicle-scale S] [--template-size N] "
          "[--noise SIGMA]\n"
          "                [--lighting L] [--clutter C] [--traffic T]\n"
          "                [--palette mixed|saturated] [--info] "
          "--video PATH|-\n"
          "                [--truth PATH]\n"
          "Writes raw RGB frames (width*height*3 bytes each) and the ground "
          "truth\n"
          "(frame,id,left,top,width,height,visible,cx,cy,colour_class).\n"
          "Defaults: jitter width/40, drift width/32, rotation 1 deg/s, zoom "
          "0.03,\n"
          "occlusion 0, vehicle scale 1 (a car width/12 long), template size "
          "0\n"
          "(libtrack's default), noise 2, lighting 1, clutter 1, traffic 1,\n"
          "palette mixed (saturated: every vehicle's paint saturated).\n",
          f);
}

static int
parse_double(const char *opt, const char *arg, double *out)
{
    char *end;
    double v;

    errno = 0;
    v = strtod(arg, &end);
    if (errno != 0 || end == arg || *end != '\0' || !isfinite(v)) {
        fprintf(stderr, "scenegen: %s needs a number, not '%s'\n", opt, arg);
        return -1;
    }
    *out = v;
    return 0;
}

static int
parse_int(const char *opt, const char *arg, long lo, long hi, long *out)
{
    char *end;
    long v;

    errno = 0;
    v = strtol(arg, &end, 10);
    if (errno != 0 || end == arg || *end != '\0' || v < lo || v > hi) {
        fprintf(stderr, "scenegen: %s needs an integer in %ld..%ld, not "
                "'%s'\n", opt, lo, hi, arg);
        return -1;
    }
    *out = v;
    return 0;
}

int
main(int argc, char **argv)
{
    scene_config cfg;
    const char *video = NULL, *truth = NULL;
    bool info = false;
    scene *sc = NULL;
    scene_box *boxes = NULL;
    uint8_t *frame = NULL;
    FILE *vf = NULL, *tf = NULL;
    char err[256];
    int rc = 1, max_boxes = 512;
    size_t fsize;

    scene_config_init(&cfg, 640, 480);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *a = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        double d;

        if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(o, "--info") == 0) {
            info = true;
            continue;
        }
        if (strncmp(o, "--", 2) != 0) {
            fprintf(stderr, "scenegen: unexpected argument '%s'\n", o);
            usage(stderr);
            return 2;
        }
        if (a == NULL) {
            fprintf(stderr, "scenegen: %s needs a value\n", o);
            return 2;
        }
        i++;
        if (strcmp(o, "--width") == 0 || strcmp(o, "--height") == 0) {
            if (parse_int(o, a, 32, 8192, &n) < 0)
                return 2;
            if (o[2] == 'w')
                cfg.width = (int)n;
            else
                cfg.height = (int)n;
        } else if (strcmp(o, "--frames") == 0) {
            if (parse_int(o, a, 1, 1000000, &n) < 0)
                return 2;
            cfg.frames = (int)n;
        } else if (strcmp(o, "--seed") == 0) {
            char *end;

            errno = 0;
            cfg.seed = strtoull(a, &end, 10);
            if (errno != 0 || end == a || *end != '\0' || a[0] == '-') {
                fprintf(stderr, "scenegen: --seed needs an unsigned integer, "
                        "not '%s'\n", a);
                return 2;
            }
        } else if (strcmp(o, "--template-size") == 0) {
            if (parse_int(o, a, 0, 255, &n) < 0)
                return 2;
            cfg.template_size = (int)n;
        } else if (strcmp(o, "--scenario") == 0) {
            cfg.scenario = scene_scenario_from_name(a);
            if (cfg.scenario == SCENE_SCENARIO_COUNT) {
                fprintf(stderr, "scenegen: unknown scenario '%s' (traffic, "
                        "uturn, single)\n", a);
                return 2;
            }
        } else if (strcmp(o, "--palette") == 0) {
            cfg.palette = scene_palette_from_name(a);
            if (cfg.palette == SCENE_PALETTE_COUNT) {
                fprintf(stderr, "scenegen: unknown palette '%s' (mixed, "
                        "saturated)\n", a);
                return 2;
            }
        } else if (strcmp(o, "--video") == 0) {
            video = a;
        } else if (strcmp(o, "--truth") == 0) {
            truth = a;
        } else {
            static const struct {
                const char *name;
                size_t off;
            } num[] = {
                { "--fps", offsetof(scene_config, fps) },
                { "--jitter", offsetof(scene_config, jitter) },
                { "--drift", offsetof(scene_config, drift) },
                { "--rotation", offsetof(scene_config, rotation) },
                { "--zoom", offsetof(scene_config, zoom) },
                { "--occlusion", offsetof(scene_config, occlusion) },
                { "--vehicle-scale", offsetof(scene_config, vehicle_scale) },
                { "--noise", offsetof(scene_config, noise) },
                { "--lighting", offsetof(scene_config, lighting) },
                { "--clutter", offsetof(scene_config, clutter) },
                { "--traffic", offsetof(scene_config, traffic) },
            };
            size_t k;

            for (k = 0; k < sizeof num / sizeof num[0]; k++)
                if (strcmp(o, num[k].name) == 0)
                    break;
            if (k == sizeof num / sizeof num[0]) {
                fprintf(stderr, "scenegen: unknown option '%s'\n", o);
                usage(stderr);
                return 2;
            }
            if (parse_double(o, a, &d) < 0)
                return 2;
            /* A negative jitter or drift would mean "the default": refuse
             * it on the command line, where the default is to omit it. */
            if (d < 0.0) {
                fprintf(stderr, "scenegen: %s must not be negative\n", o);
                return 2;
            }
            memcpy((char *)&cfg + num[k].off, &d, sizeof d);
        }
    }
    if (video == NULL && truth == NULL) {
        fprintf(stderr, "scenegen: nothing to write: give --video PATH|- "
                "and/or --truth PATH\n");
        usage(stderr);
        return 2;
    }
    if (scene_new(&cfg, &sc, err, sizeof err) < 0) {
        fprintf(stderr, "scenegen: %s\n", err);
        return 2;
    }
    if (info) {
        scene_target t;

        scene_get_target(sc, &t);
        fprintf(stderr, "scenegen: %s, %dx%d, %d frames at %g fps, seed "
                "%llu; %.3f pixels a metre, template %d\n",
                scene_scenario_name(cfg.scenario), cfg.width, cfg.height,
                cfg.frames, cfg.fps, (unsigned long long)cfg.seed,
                scene_pixels_per_metre(sc), scene_template_size(sc));
        fprintf(stderr, "scenegen: target id 1 (%s %s) in view frames "
                "%d..%d, key point at frame %d (%.1f, %.1f), template "
                "occlusion there %.3f\n", scene_colour_name(t.colour),
                scene_kind_name(t.kind), t.first_frame, t.last_frame,
                t.key_frame, t.key_x, t.key_y, t.occlusion);
    }

    fsize = (size_t)cfg.width * cfg.height * 3;
    boxes = malloc((size_t)max_boxes * sizeof *boxes);
    if (video != NULL)
        frame = malloc(fsize);
    if (boxes == NULL || (video != NULL && frame == NULL)) {
        fprintf(stderr, "scenegen: out of memory\n");
        goto done;
    }
    if (video != NULL) {
        vf = strcmp(video, "-") == 0 ? stdout : fopen(video, "wb");
        if (vf == NULL) {
            fprintf(stderr, "scenegen: could not open \"%s\" for writing: "
                    "%s\n", video, strerror(errno));
            goto done;
        }
    }
    if (truth != NULL) {
        tf = strcmp(truth, "-") == 0 && vf != stdout ? stdout :
            fopen(truth, "w");
        if (tf == NULL) {
            fprintf(stderr, "scenegen: could not open \"%s\" for writing: "
                    "%s\n", truth, strerror(errno));
            goto done;
        }
    }
    for (int f = 1; f <= cfg.frames; f++) {
        int n = scene_next(sc, frame, cfg.width * 3, boxes, max_boxes);

        if (n < 0) {
            fprintf(stderr, "scenegen: frame %d failed\n", f);
            goto done;
        }
        if (n > max_boxes)
            n = max_boxes;
        if (vf != NULL && fwrite(frame, 1, fsize, vf) != fsize) {
            fprintf(stderr, "scenegen: writing frame %d to %s: %s\n", f,
                    video, strerror(errno));
            goto done;
        }
        if (tf != NULL && scene_write_truth(tf, f, boxes, n) < 0) {
            fprintf(stderr, "scenegen: writing the truth to %s: %s\n", truth,
                    strerror(errno));
            goto done;
        }
    }
    rc = 0;
done:
    if (vf != NULL && fflush(vf) != 0 && rc == 0) {
        fprintf(stderr, "scenegen: writing %s: %s\n", video, strerror(errno));
        rc = 1;
    }
    if (vf != NULL && vf != stdout && fclose(vf) != 0 && rc == 0) {
        fprintf(stderr, "scenegen: closing %s: %s\n", video, strerror(errno));
        rc = 1;
    }
    if (tf != NULL && tf != stdout && fclose(tf) != 0 && rc == 0) {
        fprintf(stderr, "scenegen: closing %s: %s\n", truth, strerror(errno));
        rc = 1;
    }
    if (tf == stdout && fflush(tf) != 0 && rc == 0)
        rc = 1;
    free(frame);
    free(boxes);
    scene_free(sc);
    return rc;
}
