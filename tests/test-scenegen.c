/* Tests of the synthetic aerial scene (tools/scene.h) and its CLI
 * (tools/scenegen, whose path is the first argument): byte-identical output
 * for the same arguments (library and CLI), the frame count, ids stable and
 * handed out in order of appearance, truth consistent with the pixels
 * (colours at the centres, the body inside its box), the saturated
 * palette (a repaint of the same traffic), the world-to-image
 * mapping of a still camera, the gusts' exact size (and that they move
 * only the camera), the occlusion tree,
 * the truth file's format, and the configuration checks. */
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

#include "scene.h"

static const char *scenegen_path;

#define MAXB 512

/* A small clip's frames and boxes, rendered with cfg. */
typedef struct {
    int frames, w, h;
    uint8_t *rgb;              /* frames * w * h * 3 */
    scene_box *box;            /* frames * MAXB */
    int *n;                    /* boxes per frame */
} clip;

static void
render_clip(const scene_config *cfg, clip *c)
{
    scene *s = NULL;
    char err[200];
    size_t fs = (size_t)cfg->width * cfg->height * 3;

    assert_int_equal(scene_new(cfg, &s, err, sizeof err), 0);
    c->frames = cfg->frames;
    c->w = cfg->width;
    c->h = cfg->height;
    c->rgb = malloc(fs * cfg->frames);
    c->box = malloc(sizeof *c->box * MAXB * cfg->frames);
    c->n = malloc(sizeof *c->n * cfg->frames);
    assert_non_null(c->rgb);
    assert_non_null(c->box);
    assert_non_null(c->n);
    for (int f = 0; f < cfg->frames; f++) {
        c->n[f] = scene_next(s, c->rgb + fs * f, cfg->width * 3,
                             c->box + (size_t)MAXB * f, MAXB);
        assert_true(c->n[f] >= 0 && c->n[f] <= MAXB);
        assert_int_equal(scene_frame(s), f + 1);
    }
    /* The clip is over. */
    assert_int_equal(scene_next(s, c->rgb, cfg->width * 3, NULL, 0), -1);
    scene_free(s);
}

static void
free_clip(clip *c)
{
    free(c->rgb);
    free(c->box);
    free(c->n);
}

static void
small_config(scene_config *cfg, int w, int h, int frames)
{
    scene_config_init(cfg, w, h);
    cfg->frames = frames;
}

/* Two renderings of one configuration: the same bytes and boxes; another
 * seed: other bytes. */
static void
test_determinism(void **state)
{
    scene_config cfg;
    clip a, b, c;
    size_t fs;

    (void)state;
    small_config(&cfg, 192, 144, 40);
    render_clip(&cfg, &a);
    render_clip(&cfg, &b);
    fs = (size_t)cfg.width * cfg.height * 3;
    assert_memory_equal(a.rgb, b.rgb, fs * cfg.frames);
    assert_memory_equal(a.n, b.n, sizeof *a.n * cfg.frames);
    for (int f = 0; f < cfg.frames; f++)
        assert_memory_equal(a.box + (size_t)MAXB * f, b.box + (size_t)MAXB * f,
                            sizeof *a.box * a.n[f]);
    cfg.seed = 2;
    render_clip(&cfg, &c);
    assert_true(memcmp(a.rgb, c.rgb, fs * cfg.frames) != 0);
    free_clip(&a);
    free_clip(&b);
    free_clip(&c);
}

static long
file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;

    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    fclose(f);
    return n;
}

static bool
files_equal(const char *p, const char *q)
{
    FILE *a = fopen(p, "rb"), *b = fopen(q, "rb");
    bool same = true;
    int x, y;

    assert_non_null(a);
    assert_non_null(b);
    do {
        x = getc(a);
        y = getc(b);
        if (x != y)
            same = false;
    } while (same && x != EOF);
    fclose(a);
    fclose(b);
    return same;
}

static int
run(const char *args, const char *video, const char *truth)
{
    char cmd[2048];

    snprintf(cmd, sizeof cmd, "'%s' %s --video '%s' --truth '%s' "
             "2>/dev/null", scenegen_path, args, video, truth);
    return system(cmd);
}

/* The CLI: two runs give identical files of frames * W * H * 3 bytes, the
 * truth's frames run 1..frames, the pipe form gives the same bytes,
 * --palette saturated names only saturated vehicles, and bad arguments
 * exit with 2. */
static void
test_cli(void **state)
{
    char dir[] = "/tmp/test-scenegen-XXXXXX", v1[300], v2[300], t1[300],
         t2[300], v3[300], cmd[2048];
    const char *args = "--width 160 --height 120 --frames 25 --seed 7";
    FILE *f;
    char line[256];
    int last = 0, lines = 0;

    (void)state;
    if (!scenegen_path) {
        fprintf(stderr, "test_cli: no scenegen path given (cross build): "
                "skipped\n");
        skip();
    }
    assert_non_null(mkdtemp(dir));
    snprintf(v1, sizeof v1, "%s/a.rgb", dir);
    snprintf(v2, sizeof v2, "%s/b.rgb", dir);
    snprintf(v3, sizeof v3, "%s/c.rgb", dir);
    snprintf(t1, sizeof t1, "%s/a.txt", dir);
    snprintf(t2, sizeof t2, "%s/b.txt", dir);
    assert_int_equal(run(args, v1, t1), 0);
    assert_int_equal(run(args, v2, t2), 0);
    assert_int_equal(file_size(v1), 25L * 160 * 120 * 3);
    assert_true(files_equal(v1, v2));
    assert_true(files_equal(t1, t2));
    snprintf(cmd, sizeof cmd, "'%s' %s --video - --truth /dev/null > '%s'",
             scenegen_path, args, v3);
    assert_int_equal(system(cmd), 0);
    assert_true(files_equal(v1, v3));

    f = fopen(t1, "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        int fr = atoi(line);

        assert_true(fr >= last && fr >= 1 && fr <= 25);
        last = fr;
        lines++;
    }
    fclose(f);
    assert_true(lines > 25);
    assert_int_equal(last, 25);

    snprintf(cmd, sizeof cmd, "'%s' --width 10 --video /dev/null "
             "2>/dev/null", scenegen_path);
    assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    snprintf(cmd, sizeof cmd, "'%s' --scenario nope --video /dev/null "
             "2>/dev/null", scenegen_path);
    assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    snprintf(cmd, sizeof cmd, "'%s' --frames 3 2>/dev/null", scenegen_path);
    assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    snprintf(cmd, sizeof cmd, "'%s' --palette grey --video /dev/null "
             "2>/dev/null", scenegen_path);
    assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    /* --palette saturated: the truth names no other colour class. */
    snprintf(cmd, sizeof cmd, "'%s' %s --palette saturated --truth - | "
             "grep -qv ',saturated$'", scenegen_path, args);
    assert_int_equal(WEXITSTATUS(system(cmd)), 1);
    unlink(v1);
    unlink(v2);
    unlink(v3);
    unlink(t1);
    unlink(t2);
    rmdir(dir);
}

/* Ids: unique within a frame, the same vehicle (colour, kind, size, a
 * continuous path) for all its life, new ids in increasing order, 1 for the
 * target. */
static void
test_ids(void **state)
{
    scene_config cfg;
    clip c;
    int max_id = 1;
    bool seen1 = false;
    scene_box last[2048];
    int last_f[2048];

    (void)state;
    memset(last_f, 0, sizeof last_f);
    small_config(&cfg, 256, 192, 120);
    render_clip(&cfg, &c);
    for (int f = 0; f < c.frames; f++) {
        const scene_box *b = c.box + (size_t)MAXB * f;

        for (int i = 0; i < c.n[f]; i++) {
            int id = b[i].id;

            assert_true(id >= 1 && id < 2048);
            if (i > 0)
                assert_true(b[i - 1].id < id);   /* sorted, unique */
            if (id == 1) {
                seen1 = true;
                assert_int_equal(b[i].colour, SCENE_SATURATED);
                assert_int_equal(b[i].kind, SCENE_CAR);
            }
            if (last_f[id] == 0) {
                if (id > 1) {
                    assert_int_equal(id, max_id + 1);
                    max_id = id;
                }
            } else {
                const scene_box *p = &last[id];
                double dt = (f + 1 - last_f[id]) / cfg.fps;
                double dx = b[i].x_m - p->x_m, dy = b[i].y_m - p->y_m;

                assert_int_equal(b[i].colour, p->colour);
                assert_int_equal(b[i].kind, p->kind);
                assert_true(b[i].length_m == p->length_m);
                assert_true(sqrt(dx * dx + dy * dy) <= 20.0 * dt + 1e-9);
            }
            last[id] = b[i];
            last_f[id] = f + 1;
        }
    }
    assert_true(seen1);
    assert_true(max_id >= 5);
    free_clip(&c);
}

static double
saturation(const uint8_t *p)
{
    int mn = p[0] < p[1] ? p[0] : p[1], sum = p[0] + p[1] + p[2];

    mn = p[2] < mn ? p[2] : mn;
    return sum == 0 ? 0.0 : 1.0 - 3.0 * mn / sum;
}

/* The pixels agree with the truth: a fully visible saturated vehicle's
 * centre pixel is saturated, a grey or white one's is not; and every
 * box lies within the image. */
static void
test_truth_colours(void **state)
{
    scene_config cfg;
    clip c;
    int sat = 0, plain = 0;

    (void)state;
    small_config(&cfg, 320, 240, 90);
    render_clip(&cfg, &c);
    for (int f = 0; f < c.frames; f++) {
        const scene_box *b = c.box + (size_t)MAXB * f;
        const uint8_t *img = c.rgb + (size_t)c.w * c.h * 3 * f;

        for (int i = 0; i < c.n[f]; i++) {
            int x = (int)floor(b[i].cx + 0.5), y = (int)floor(b[i].cy + 0.5);
            const uint8_t *p;

            assert_true(b[i].left >= -0.5 && b[i].top >= -0.5);
            assert_true(b[i].left + b[i].width <= c.w - 0.5 + 1e-9);
            assert_true(b[i].top + b[i].height <= c.h - 0.5 + 1e-9);
            assert_true(b[i].width > 0.0 && b[i].height > 0.0);
            assert_true(b[i].visible >= 0.0 && b[i].visible <= 1.0);
            if (b[i].visible < 1.0)
                continue;
            /* Fully visible: the centre is in the image. */
            assert_true(x >= 0 && x < c.w && y >= 0 && y < c.h);
            p = img + ((size_t)y * c.w + x) * 3;
            if (b[i].colour == SCENE_SATURATED) {
                assert_true(saturation(p) >= 0.3);
                sat++;
            } else if (b[i].colour != SCENE_BLACK) {
                assert_true(saturation(p) < 0.2);
                plain++;
            }
        }
    }
    assert_true(sat >= 20);
    assert_true(plain >= 20);
    free_clip(&c);
}

/* The saturated palette repaints only: the same vehicles in the same
 * boxes, every one of them saturated, in the truth and in the pixels. */
static void
test_palette(void **state)
{
    scene_config cfg;
    clip mixed, sat;
    int repainted = 0, checked = 0;

    (void)state;
    small_config(&cfg, 320, 240, 90);
    render_clip(&cfg, &mixed);
    cfg.palette = SCENE_PALETTE_SATURATED;
    render_clip(&cfg, &sat);
    for (int f = 0; f < sat.frames; f++) {
        const scene_box *a = mixed.box + (size_t)MAXB * f;
        const scene_box *b = sat.box + (size_t)MAXB * f;
        const uint8_t *img = sat.rgb + (size_t)sat.w * sat.h * 3 * f;

        assert_int_equal(sat.n[f], mixed.n[f]);
        for (int i = 0; i < sat.n[f]; i++) {
            int x = (int)floor(b[i].cx + 0.5), y = (int)floor(b[i].cy + 0.5);

            assert_int_equal(b[i].id, a[i].id);
            assert_true(b[i].left == a[i].left && b[i].top == a[i].top &&
                        b[i].width == a[i].width &&
                        b[i].height == a[i].height &&
                        b[i].visible == a[i].visible);
            assert_int_equal(b[i].colour, SCENE_SATURATED);
            repainted += a[i].colour != SCENE_SATURATED;
            if (b[i].visible < 1.0)
                continue;
            assert_true(saturation(img + ((size_t)y * sat.w + x) * 3) >= 0.3);
            checked++;
        }
    }
    assert_true(repainted >= 20);
    assert_true(checked >= 40);
    free_clip(&mixed);
    free_clip(&sat);
}

/* A still camera (no jitter, drift, rotation or zoom) over the
 * intersection: every vehicle at world (x, y) metres is at image
 * ((W - 1) / 2 + ppm x, (H - 1) / 2 + ppm y). */
static void
test_world_to_image(void **state)
{
    scene_config cfg;
    scene *s = NULL;
    scene_box b[MAXB];
    double ppm, ci, cj;
    int checked = 0;

    (void)state;
    small_config(&cfg, 240, 180, 30);
    cfg.jitter = 0.0;
    cfg.drift = 0.0;
    cfg.rotation = 0.0;
    cfg.zoom = 0.0;
    assert_int_equal(scene_new(&cfg, &s, NULL, 0), 0);
    ppm = scene_pixels_per_metre(s);
    assert_true(fabs(ppm - 240.0 / 54.0) < 1e-12);
    ci = (cfg.width - 1) / 2.0;
    cj = (cfg.height - 1) / 2.0;
    for (int f = 0; f < cfg.frames; f++) {
        int n = scene_next(s, NULL, 0, b, MAXB);
        scene_camera cam;
        double x, y;

        scene_get_camera(s, &cam);
        assert_true(cam.x_m == 0.0 && cam.y_m == 0.0);
        assert_true(cam.angle == 0.0 && cam.zoom == 1.0);
        assert_true(cam.motion_x == 0.0 && cam.motion_y == 0.0);
        scene_world_to_image(s, 10.0, -4.0, &x, &y);
        assert_true(fabs(x - (ci + 10.0 * ppm)) < 1e-9);
        assert_true(fabs(y - (cj - 4.0 * ppm)) < 1e-9);
        for (int i = 0; i < n; i++) {
            assert_true(fabs(b[i].cx - (ci + ppm * b[i].x_m)) < 1e-9);
            assert_true(fabs(b[i].cy - (cj + ppm * b[i].y_m)) < 1e-9);
            checked++;
        }
    }
    assert_true(checked > 30);
    scene_free(s);
}

/* The rendering puts the target where the truth says: in the single
 * scenario (the target alone, no saturated clutter, no noise, even light,
 * a still camera) the red pixels' centroid is the truth centre and their
 * bounds lie inside the truth box; and the target drives along the image
 * row of its lane, (H - 1) / 2, crossing the centre column at the middle
 * frame. */
static void
test_render_position(void **state)
{
    scene_config cfg;
    clip c;
    scene *s = NULL;
    scene_target t;
    int checked = 0;

    (void)state;
    small_config(&cfg, 320, 240, 61);
    cfg.scenario = SCENE_SINGLE;
    cfg.jitter = 0.0;
    cfg.drift = 0.0;
    cfg.rotation = 0.0;
    cfg.zoom = 0.0;
    cfg.noise = 0.0;
    cfg.lighting = 0.0;
    cfg.clutter = 0.0;
    render_clip(&cfg, &c);
    assert_int_equal(scene_new(&cfg, &s, NULL, 0), 0);
    scene_get_target(s, &t);
    scene_free(s);
    assert_int_equal(t.key_frame, 31);
    assert_true(fabs(t.key_x - (cfg.width - 1) / 2.0) <
                12.0 / cfg.fps * cfg.width / 54.0 + 1e-9);
    for (int f = 0; f < c.frames; f++) {
        const scene_box *b = c.box + (size_t)MAXB * f;
        const uint8_t *img = c.rgb + (size_t)c.w * c.h * 3 * f;
        double sx = 0, sy = 0, n = 0;
        int x0 = c.w, x1 = -1, y0 = c.h, y1 = -1;

        assert_true(c.n[f] <= 1);
        if (c.n[f] == 0 || b[0].visible < 1.0)
            continue;
        assert_int_equal(b[0].id, 1);
        assert_true(fabs(b[0].cy - (cfg.height - 1) / 2.0) < 1e-9);
        for (int y = 0; y < c.h; y++)
            for (int x = 0; x < c.w; x++) {
                const uint8_t *p = img + ((size_t)y * c.w + x) * 3;

                /* The target's paint (175, 28, 30), lit or shaded. */
                if (p[0] > 110 && p[1] < 60 && p[2] < 60 &&
                    p[0] > 3 * p[1]) {
                    sx += x;
                    sy += y;
                    n++;
                    x0 = x < x0 ? x : x0;
                    x1 = x > x1 ? x : x1;
                    y0 = y < y0 ? y : y0;
                    y1 = y > y1 ? y : y1;
                }
            }
        assert_true(n > 50);
        /* Windows and lights are not paint, so the centroid is not
         * exactly the centre (it lies 0.8 pixel behind it, the windscreen
         * being larger than the rear window); within a pixel along the car
         * and half a pixel across it. */
        assert_true(fabs(sx / n - b[0].cx) < 1.0);
        assert_true(fabs(sy / n - b[0].cy) < 0.5);
        assert_true(x0 >= b[0].left - 0.5 && x1 <= b[0].left + b[0].width);
        assert_true(y0 >= b[0].top - 0.5 && y1 <= b[0].top + b[0].height);
        checked++;
    }
    assert_true(checked > 20);
    free_clip(&c);
}

/* Gusts move the image by exactly the jitter in one frame, and nothing
 * else moves it more (no drift, rotation or zoom). */
static void
test_jitter(void **state)
{
    scene_config cfg;
    scene *s = NULL;
    double top = 0.0;

    (void)state;
    small_config(&cfg, 320, 240, 240);
    cfg.jitter = 16.0;
    cfg.drift = 0.0;
    cfg.rotation = 0.0;
    cfg.zoom = 0.0;
    assert_int_equal(scene_new(&cfg, &s, NULL, 0), 0);
    for (int f = 0; f < cfg.frames; f++) {
        scene_camera cam;
        double m;

        assert_true(scene_next(s, NULL, 0, NULL, 0) >= 0);
        scene_get_camera(s, &cam);
        m = sqrt(cam.motion_x * cam.motion_x + cam.motion_y * cam.motion_y);
        assert_true(m <= 16.0 + 1e-6);
        top = m > top ? m : top;
    }
    assert_true(fabs(top - 16.0) < 1e-6);
    scene_free(s);
}

/* The camera's shake changes the camera only: the target (and all the
 * traffic) drives the same way with and without gusts. */
static void
test_jitter_keeps_traffic(void **state)
{
    scene_config cfg;
    scene *a = NULL, *b = NULL;
    scene_target ta, tb;
    int both = 0;

    (void)state;
    small_config(&cfg, 320, 240, 150);
    cfg.jitter = 0.0;
    assert_int_equal(scene_new(&cfg, &a, NULL, 0), 0);
    cfg.jitter = 16.0;
    assert_int_equal(scene_new(&cfg, &b, NULL, 0), 0);
    scene_get_target(a, &ta);
    scene_get_target(b, &tb);
    assert_int_equal(ta.key_frame, tb.key_frame);
    for (int f = 0; f < cfg.frames; f++) {
        scene_box ba[MAXB], bb[MAXB];
        int na = scene_next(a, NULL, 0, ba, MAXB);
        int nb = scene_next(b, NULL, 0, bb, MAXB);

        if (na > 0 && nb > 0 && ba[0].id == 1 && bb[0].id == 1) {
            assert_true(ba[0].x_m == bb[0].x_m && ba[0].y_m == bb[0].y_m);
            assert_true(ba[0].speed == bb[0].speed);
            both++;
        }
    }
    assert_true(both > 50);
    scene_free(a);
    scene_free(b);
}

/* The occlusion tree covers the asked fraction of the target's template at
 * its key frame, hiding part of its body there; without it the target is
 * fully visible then. */
static void
test_occlusion(void **state)
{
    scene_config cfg;

    (void)state;
    small_config(&cfg, 320, 240, 61);
    cfg.scenario = SCENE_SINGLE;
    for (int k = 0; k < 3; k++) {
        double want = k == 0 ? 0.0 : k == 1 ? 0.5 : 1.0;
        scene *s = NULL;
        scene_target t;
        scene_box b[MAXB];
        double vis = -1.0;

        cfg.occlusion = want;
        assert_int_equal(scene_new(&cfg, &s, NULL, 0), 0);
        scene_get_target(s, &t);
        assert_true(t.key_frame >= 1);
        assert_true(fabs(t.occlusion - want) < 0.02);
        for (int f = 1; f <= t.key_frame; f++) {
            int n = scene_next(s, NULL, 0, b, MAXB);

            if (f == t.key_frame)
                for (int i = 0; i < n; i++)
                    if (b[i].id == 1)
                        vis = b[i].visible;
        }
        if (want == 0.0)
            assert_true(vis == 1.0);
        else if (want == 0.5)
            assert_true(vis > 0.05 && vis < 0.95);
        else
            assert_true(vis >= 0.0 && vis < 0.5);
        scene_free(s);
    }
}

/* One line per box, ten fields, the colour class by name. */
static void
test_truth_format(void **state)
{
    scene_box b[2];
    FILE *f = tmpfile();
    char line[256];

    (void)state;
    memset(b, 0, sizeof b);
    b[0].id = 3;
    b[0].left = -0.5;
    b[0].top = 10.25;
    b[0].width = 20.004;
    b[0].height = 9.5;
    b[0].visible = 1.0;
    b[0].cx = 9.5;
    b[0].cy = 15.0;
    b[0].colour = SCENE_GREY;
    b[1] = b[0];
    b[1].id = 4;
    b[1].cx = -0.001;
    b[1].visible = 0.25;
    b[1].colour = SCENE_BLACK;
    assert_non_null(f);
    assert_int_equal(scene_write_truth(f, 12, b, 2), 0);
    rewind(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line,
                        "12,3,-0.50,10.25,20.00,9.50,1.000,9.50,15.00,grey\n");
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line,
                        "12,4,-0.50,10.25,20.00,9.50,0.250,0.00,15.00,black\n");
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_int_equal(scene_write_truth(NULL, 1, b, 1), -1);
}

/* Bad settings are refused, naming the setting. */
static void
test_config_checks(void **state)
{
    static char dummy;
    scene_config cfg;
    scene *s = (scene *)(void *)&dummy;
    char err[200];

    (void)state;
    small_config(&cfg, 16, 120, 10);
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_null(s);
    assert_non_null(strstr(err, "size 16x120"));
    small_config(&cfg, 160, 120, 0);
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "frames 0"));
    small_config(&cfg, 160, 120, 10);
    cfg.occlusion = 1.5;
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "occlusion 1.5"));
    small_config(&cfg, 160, 120, 10);
    cfg.vehicle_scale = (double)NAN;
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "vehicle scale"));
    small_config(&cfg, 160, 120, 10);
    cfg.scenario = SCENE_SCENARIO_COUNT;
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "scenario"));
    small_config(&cfg, 160, 120, 10);
    cfg.palette = SCENE_PALETTE_COUNT;
    assert_int_equal(scene_new(&cfg, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "palette"));
    assert_int_equal(scene_new(NULL, &s, err, sizeof err), -1);
    assert_int_equal(scene_new(&cfg, NULL, NULL, 0), -1);

    assert_string_equal(scene_scenario_name(SCENE_UTURN), "uturn");
    assert_int_equal(scene_scenario_from_name("single"), SCENE_SINGLE);
    assert_int_equal(scene_scenario_from_name("Single"),
                     SCENE_SCENARIO_COUNT);
    assert_null(scene_scenario_name(SCENE_SCENARIO_COUNT));
    assert_string_equal(scene_colour_name(SCENE_WHITE), "white");
    assert_null(scene_colour_name(SCENE_COLOUR_COUNT));
    assert_string_equal(scene_kind_name(SCENE_BUS), "bus");
    assert_string_equal(scene_palette_name(SCENE_PALETTE_SATURATED),
                        "saturated");
    assert_int_equal(scene_palette_from_name("mixed"), SCENE_PALETTE_MIXED);
    assert_int_equal(scene_palette_from_name("grey"), SCENE_PALETTE_COUNT);
    assert_null(scene_palette_name(SCENE_PALETTE_COUNT));
}

int
main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_cli),
        cmocka_unit_test(test_ids),
        cmocka_unit_test(test_truth_colours),
        cmocka_unit_test(test_palette),
        cmocka_unit_test(test_world_to_image),
        cmocka_unit_test(test_render_position),
        cmocka_unit_test(test_jitter),
        cmocka_unit_test(test_jitter_keeps_traffic),
        cmocka_unit_test(test_occlusion),
        cmocka_unit_test(test_truth_format),
        cmocka_unit_test(test_config_checks),
    };

    /* Without the CLI's path (a cross build, whose scenegen this machine
     * cannot run from system()), test_cli is skipped. */
    if (argc > 2) {
        fprintf(stderr, "usage: %s [PATH-TO-SCENEGEN]\n", argv[0]);
        return 2;
    }
    scenegen_path = argc == 2 ? argv[1] : NULL;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
