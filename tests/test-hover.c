/* Tests of tools/hover's geometry (tools/hover-geom.c): labels carried into
 * the view for known poses, the motion's bounds, the label reader and the
 * refused names.  The expected boxes are worked out in the comments. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#ifdef TEST_HOVER_CLI
#include <png.h>
#endif

#include "hover-geom.h"

#define PI 3.14159265358979323846

/* A 200x100 source; the view 64x48, its centre (31.5, 23.5). */
static hover_pose
pose(double cx, double cy, double angle, double scale)
{
    hover_pose p = { cx, cy, angle, scale, 64, 48 };

    return p;
}

static void
test_box_scaled(void **state)
{
    /* Label centre (0.5, 0.5), size 0.25 x 0.25 on 200x100: source edges
     * x 0.375 * 200 - 0.5 = 74.5 .. 0.625 * 200 - 0.5 = 124.5, y 37 .. 62,
     * centre (99.5, 49.5).  Pose: that centre under the view's, no turn,
     * 2 source px a view px: u = 31.5 + (x - 99.5) / 2: 19 .. 44; v =
     * 23.5 + (y - 49.5) / 2: 17.25 .. 29.75.  Box 19, 17.25, 25 x 12.5,
     * all visible; centre (31.5, 23.5). */
    hover_label l = { 0, 0.5, 0.5, 0.25, 0.25 };
    hover_pose p = pose(99.5, 49.5, 0, 2);
    hover_box b;

    (void)state;
    assert_int_equal(hover_label_box(&p, &l, 200, 100, &b), 1);
    assert_true(b.left == 19);
    assert_true(b.top == 17.25);
    assert_true(b.width == 25);
    assert_true(b.height == 12.5);
    assert_true(b.cx == 31.5);
    assert_true(b.cy == 23.5);
    assert_true(b.visible == 1);
}

static void
test_box_clipped_and_dropped(void **state)
{
    /* A 0.2 x 0.4 label at the centre: source x 79.5 .. 119.5, y 29.5 ..
     * 69.5, 40 x 40 px.  The view centred 30 source px to its right (cx
     * 129.5), scale 1: u = 31.5 + x - 129.5: -18.5 .. 21.5, the centre at
     * 1.5 (inside); v = 23.5 + y - 49.5: 3.5 .. 43.5.  Clipped at -0.5:
     * left -0.5, width 22 of 40: visible 0.55.  Centred 33 px to the right
     * the centre is at -1.5: not in view. */
    hover_label l = { 0, 0.5, 0.5, 0.2, 0.4 };
    hover_pose p = pose(129.5, 49.5, 0, 1);
    hover_box b;

    (void)state;
    assert_int_equal(hover_label_box(&p, &l, 200, 100, &b), 1);
    assert_true(b.cx == 1.5);
    assert_true(b.cy == 23.5);
    assert_true(b.left == -0.5);
    assert_true(b.width == 22);
    assert_true(b.top == 3.5);
    assert_true(b.height == 40);
    assert_true(fabs(b.visible - 0.55) < 1e-15);
    p.cx = 132.5;
    assert_int_equal(hover_label_box(&p, &l, 200, 100, &b), 0);
    assert_true(b.cx == -1.5);
    assert_true(b.visible == 0);
}

static void
test_box_rotated(void **state)
{
    /* A 20 x 10 source box (0.1 x 0.1 on 200x100) centred on the pose's
     * centre.  A quarter turn swaps its extents: 10 x 20 in the view
     * around (31.5, 23.5); at scale 2, 5 x 10.  An eighth of a turn, scale
     * 1: the bounds of a 20 x 10 rectangle turned by 45 degrees, (20 + 10)
     * / sqrt(2) = 21.2132 on each side. */
    hover_label l = { 0, 0.5, 0.5, 0.1, 0.1 };
    hover_pose p = pose(99.5, 49.5, PI / 2, 2);
    hover_box b;

    (void)state;
    assert_int_equal(hover_label_box(&p, &l, 200, 100, &b), 1);
    assert_true(fabs(b.width - 5) < 1e-12);
    assert_true(fabs(b.height - 10) < 1e-12);
    assert_true(fabs(b.left - 29) < 1e-12);
    assert_true(fabs(b.top - 18.5) < 1e-12);
    p = pose(99.5, 49.5, PI / 4, 1);
    assert_int_equal(hover_label_box(&p, &l, 200, 100, &b), 1);
    assert_true(fabs(b.width - 30 / sqrt(2)) < 1e-12);
    assert_true(fabs(b.height - 30 / sqrt(2)) < 1e-12);
    assert_true(fabs(b.cx - 31.5) < 1e-12 && fabs(b.cy - 23.5) < 1e-12);
}

static void
test_box_direction(void **state)
{
    /* With a quarter turn (scale 1) the view's +u axis lies along the
     * source's +y, and its -v axis along the source's +x: the source point
     * 10 px right of the centre, (109.5, 49.5), is 10 px above the view's
     * centre, (31.5, 13.5); and back. */
    hover_pose p = pose(99.5, 49.5, PI / 2, 1);
    double u, v, x, y;

    (void)state;
    hover_to_view(&p, 109.5, 49.5, &u, &v);
    assert_true(fabs(u - 31.5) < 1e-12);
    assert_true(fabs(v - 13.5) < 1e-12);
    hover_to_source(&p, u, v, &x, &y);
    assert_true(fabs(x - 109.5) < 1e-12 && fabs(y - 49.5) < 1e-12);
}

static void
test_motion_bounds(void **state)
{
    /* Over a 1920x1080 source with the defaults, every frame's view
     * corners are inside the source; the angle goes 0 .. +-1.5 degrees
     * and the scale changes by 4%, smoothly (no step between frames
     * larger than a hundredth of the total). */
    hover_motion m;
    hover_plan plan;
    hover_pose first, last, prev;
    char err[256];

    (void)state;
    hover_motion_init(&m);
    m.iw = 1920;
    m.ih = 1080;
    assert_int_equal(hover_plan_make(&m, &plan, err, sizeof(err)), 0);
    hover_pose_at(&m, &plan, 1, &first);
    hover_pose_at(&m, &plan, m.frames, &last);
    assert_true(first.angle == 0);
    assert_true(fabs(fabs(last.angle) - 1.5 * PI / 180) < 1e-15);
    assert_true(fabs(last.scale / first.scale - (1 + plan.sign_z * 0.04)) <
                1e-12);
    prev = first;
    for (int f = 1; f <= m.frames; f++) {
        hover_pose p;

        hover_pose_at(&m, &plan, f, &p);
        for (int k = 0; k < 4; k++) {
            double x, y;

            hover_to_source(&p, k & 1 ? m.width - 1 : 0,
                            k & 2 ? m.height - 1 : 0, &x, &y);
            assert_true(x >= 0 && x <= m.iw - 1 && y >= 0 && y <= m.ih - 1);
        }
        assert_true(fabs(p.angle - prev.angle) < 0.01 * m.rotation);
        assert_true(fabs(p.cx - prev.cx) < 5 && fabs(p.cy - prev.cy) < 5);
        prev = p;
    }
    /* Any source fits at cover 1 (the view is scaled down); numbers out
     * of range are refused. */
    m.iw = 100;
    m.ih = 100;
    m.cover = 1;
    m.rotation = PI / 4;
    assert_int_equal(hover_plan_make(&m, &plan, err, sizeof(err)), 0);
    assert_true(plan.margin_x >= 0 && plan.margin_y >= 0);
    m.zoom = 0.6;
    assert_int_equal(hover_plan_make(&m, &plan, err, sizeof(err)), -1);
    assert_string_equal(err, "hover: rotation must be in 0..45 degrees, "
                        "zoom in 0..0.5, cover in (0, 1], drift in 0..1");
}

static void
test_labels(void **state)
{
    static const struct {
        const char *text, *want;
    } bad[] = {
        { "0 0.5 0.5 0.1\n", "l.txt:1: expected 'class cx cy w h' with four "
          "numbers" },
        { "x 0.5 0.5 0.1 0.1\n", "l.txt:1: expected 'class cx cy w h' with "
          "an integer class >= 0" },
        { "0 0.5 0.5 0.1 0.1\n0 1.5 0.5 0.1 0.1\n", "l.txt:2: centre must be "
          "in 0..1 and size in (0, 1]" },
        { "0 0.5 0.5 0 0.1\n", "l.txt:1: centre must be in 0..1 and size in "
          "(0, 1]" },
        { "0 0.5 0.5 nan 0.1\n", "l.txt:1: expected 'class cx cy w h' with "
          "four numbers" },
        { "0 0.5 0.5 0.1 0.1 7\n", "l.txt:1: more than five fields" },
    };
    const char *good = "2 0.25 0.5 0.125 0.0625\n\n0\t0.5 0.75 1 0.5\n";
    hover_label *l;
    int n;
    char err[256];
    FILE *f;

    (void)state;
    f = fmemopen((void *)(uintptr_t)good, strlen(good), "r");
    assert_non_null(f);
    assert_int_equal(hover_read_labels(f, "l.txt", &l, &n, err, sizeof(err)),
                     0);
    fclose(f);
    assert_int_equal(n, 2);
    assert_int_equal(l[0].cls, 2);
    assert_true(l[0].cx == 0.25 && l[0].cy == 0.5 && l[0].w == 0.125 &&
                l[0].h == 0.0625);
    assert_int_equal(l[1].cls, 0);
    assert_true(l[1].w == 1 && l[1].h == 0.5);
    free(l);
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        f = fmemopen((void *)(uintptr_t)bad[i].text, strlen(bad[i].text),
                     "r");
        assert_non_null(f);
        err[0] = '\0';
        assert_int_equal(hover_read_labels(f, "l.txt", &l, &n, err,
                                           sizeof(err)), -1);
        fclose(f);
        assert_string_equal(err, bad[i].want);
        assert_null(l);
        assert_int_equal(n, 0);
    }
}

static void
test_forbidden(void **state)
{
    (void)state;
    assert_true(hover_name_forbidden("/d/MOS155.png"));
    assert_true(hover_name_forbidden("MOS179.txt"));
    assert_true(hover_name_forbidden("x/MunichStreet02-MOS160.png"));
    assert_true(hover_name_forbidden("DJI-00760-0001.jpg"));
    assert_true(hover_name_forbidden("DJI_0762-0010.jpg"));
    assert_true(hover_name_forbidden("/a/harlem-3.jpg"));
    assert_false(hover_name_forbidden("/d/MOS154.png"));
    assert_false(hover_name_forbidden("/d/MOS1550.png"));
    assert_false(hover_name_forbidden("/d/MOS83.png"));
    assert_false(hover_name_forbidden("/MOS155/MOS80.png"));
    assert_false(hover_name_forbidden("DJI_0013-0036.jpg"));
}

static const char *hover_path;

#ifdef TEST_HOVER_CLI
/* In frame f of a W x H RGB clip of a grey-100 ground with white on it:
 * the bounds of the pixels whiter than 192 (red), and the centroid of the
 * whiteness (red - 100) / 155. */
static void
white_of(const char *video, int w, int h, int f, int *x0, int *y0, int *x1,
         int *y1, double *cx, double *cy)
{
    FILE *v = fopen(video, "rb");
    uint8_t *px = malloc((size_t)w * h * 3);
    double mass = 0, sx = 0, sy = 0;

    assert_non_null(v);
    assert_non_null(px);
    assert_int_equal(fseek(v, (long)(f - 1) * w * h * 3, SEEK_SET), 0);
    assert_int_equal(fread(px, 1, (size_t)w * h * 3, v), (size_t)w * h * 3);
    fclose(v);
    *x0 = *y0 = 1 << 30;
    *x1 = *y1 = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int r = px[((size_t)y * w + x) * 3];

            if (r > 100) {
                mass += (r - 100) / 155.0;
                sx += x * (r - 100) / 155.0;
                sy += y * (r - 100) / 155.0;
            }
            if (r > 192) {
                *x0 = x < *x0 ? x : *x0;
                *y0 = y < *y0 ? y : *y0;
                *x1 = x > *x1 ? x : *x1;
                *y1 = y > *y1 ? y : *y1;
            }
        }
    free(px);
    assert_true(mass > 0);
    *cx = sx / mass;
    *cy = sy / mass;
}
#endif

static void
test_cli(void **state)
{
#ifdef TEST_HOVER_CLI
    /* An 800x600 grey photograph with one white 40 x 20 rectangle, pixels
     * 380..419 x 280..299, labelled 0 0.5 0.48333 0.05 0.03333; the view
     * 96x64 over 3 frames without drift, at cover 0.3 (about 2.4 source px
     * a view px: the photograph is box-shrunk by 2 first).  On the first
     * and last frame (0 and 1.5 degrees) the white's centroid in the clip
     * is the truth box's centre within 0.1 px and the white pixels' bounds
     * are the box's within a pixel: the rendering and the labels agree,
     * shrinking included.  Also: the clip's size, and a
     * refused name. */
    char dir[] = "/tmp/test-hover-XXXXXX", img[300], lab[300], vid[300];
    char tru[300], cmd[2048], line[256];
    uint8_t *src = malloc(800 * 600 * 3);
    png_image p;
    FILE *f;
    int frames_seen = 0;

    (void)state;
    if (hover_path == NULL) {
        free(src);
        fprintf(stderr, "test_cli: no hover path given (cross build): "
                "skipped\n");
        skip();
    }
    assert_non_null(src);
    assert_non_null(mkdtemp(dir));
    for (int y = 0; y < 600; y++)
        for (int x = 0; x < 800; x++) {
            uint8_t g = x >= 380 && x < 420 && y >= 280 && y < 300 ? 255 :
                100;

            src[((size_t)y * 800 + x) * 3] = g;
            src[((size_t)y * 800 + x) * 3 + 1] = g;
            src[((size_t)y * 800 + x) * 3 + 2] = g;
        }
    snprintf(img, sizeof img, "%s/photo.png", dir);
    snprintf(lab, sizeof lab, "%s/photo.txt", dir);
    snprintf(vid, sizeof vid, "%s/clip.rgb", dir);
    snprintf(tru, sizeof tru, "%s/truth.txt", dir);
    memset(&p, 0, sizeof(p));
    p.version = PNG_IMAGE_VERSION;
    p.width = 800;
    p.height = 600;
    p.format = PNG_FORMAT_RGB;
    assert_true(png_image_write_to_file(&p, img, 0, src, 0, NULL));
    free(src);
    f = fopen(lab, "w");
    assert_non_null(f);
    fprintf(f, "0 0.5 %.9f 0.05 %.9f\n", 290.0 / 600, 20.0 / 600);
    fclose(f);
    snprintf(cmd, sizeof cmd, "'%s' --image '%s' --video '%s' --truth '%s' "
             "--width 96 --height 64 --frames 3 --cover 0.3 --drift 0 "
             "> '%s/log'", hover_path, img, vid, tru, dir);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/log", dir);
    f = fopen(cmd, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    remove(cmd);
    assert_non_null(strstr(line, "(shrunk by 2 first)"));
    f = fopen(vid, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    assert_int_equal(ftell(f), 3L * 96 * 64 * 3);
    fclose(f);
    f = fopen(tru, "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        int fr, id, cls, x0, y0, x1, y1;
        double l, t, w, h, conf, vis, cx, cy;

        assert_int_equal(sscanf(line, "%d,%d,%lf,%lf,%lf,%lf,%lf,%d,%lf", &fr,
                                &id, &l, &t, &w, &h, &conf, &cls, &vis), 9);
        assert_int_equal(fr, frames_seen + 1);
        assert_int_equal(id, 1);
        assert_int_equal(cls, 1);
        assert_true(vis == 1);
        assert_true(w > 14 && w < 20 && h > 7 && h < 11);
        frames_seen++;
        if (fr == 2)
            continue;
        white_of(vid, 96, 64, fr, &x0, &y0, &x1, &y1, &cx, &cy);
        /* The white's centroid is the box's centre within 0.1 px (a
         * half-pixel slip in the shrinking would move it 0.25 px). */
        assert_true(fabs(cx - (l + w / 2)) < 0.1);
        assert_true(fabs(cy - (t + h / 2)) < 0.1);
        /* Pixel centres inside the box: ceil(l - 0.5) .. floor(l + w -
         * 0.5), give or take the bilinear edge. */
        assert_true(fabs(x0 - (l + 0.5)) <= 1);
        assert_true(fabs(x1 - (l + w - 0.5)) <= 1);
        assert_true(fabs(y0 - (t + 0.5)) <= 1);
        assert_true(fabs(y1 - (t + h - 0.5)) <= 1);
    }
    fclose(f);
    assert_int_equal(frames_seen, 3);
    /* A name kept for independent evaluation is refused (exit 2). */
    snprintf(cmd, sizeof cmd, "'%s' --image '%s/MOS160.png' --video '%s' "
             "--truth '%s' 2> /dev/null", hover_path, dir, vid, tru);
    assert_int_equal(system(cmd), 2 << 8);
    remove(img);
    remove(lab);
    remove(vid);
    remove(tru);
    assert_int_equal(rmdir(dir), 0);
#else
    (void)state;
    (void)hover_path;
    fprintf(stderr, "test_cli: tools/hover not built (no libpng/libjpeg): "
            "skipped\n");
    skip();
#endif
}

int
main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box_scaled),
        cmocka_unit_test(test_box_clipped_and_dropped),
        cmocka_unit_test(test_box_rotated),
        cmocka_unit_test(test_box_direction),
        cmocka_unit_test(test_motion_bounds),
        cmocka_unit_test(test_labels),
        cmocka_unit_test(test_forbidden),
        cmocka_unit_test(test_cli),
    };

    /* Without the CLI's path (not built, or a cross build's, which cannot
     * run here), test_cli is skipped. */
    if (argc > 2) {
        fprintf(stderr, "usage: %s [PATH-TO-HOVER]\n", argv[0]);
        return 2;
    }
    hover_path = argc == 2 ? argv[1] : NULL;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
