/* hover: a hovering camera over a labelled aerial photograph, as a raw
 * video clip and its ground truth (the geometry is hover-geom.h's).
 *
 *   hover --image PATH [--labels PATH] --video OUT.rgb --truth OUT.txt
 *         [--frames 300] [--width 960] [--height 540] [--seed 1]
 *         [--rotation 1.5] [--zoom 0.04] [--cover 0.7] [--drift 0.9]
 *         [--snapshot FRAME OUT.png]
 *
 * --image     a PNG or JPEG photograph; --labels its YOLO labels (default
 *             the image's name with .txt), "class cx cy w h" normalised.
 * --video     the frames, packed RGB (3 bytes a pixel), one after another
 *             with no header, as tools/scenegen writes them (read it with
 *             filesrc blocksize=W*H*3 ! rawvideoparse format=rgb width=W
 *             height=H framerate=30/1).
 * --truth     MOTChallenge ground truth, one line per label in view:
 *             frame,id,left,top,width,height,1,class,visibility with id
 *             the label's line number in the labels file (stable over the
 *             clip), class the YOLO class + 1, the box the axis-aligned
 *             bounds of the label's transformed corners clipped to the
 *             view, and visibility the clipped fraction of those bounds.
 *             A label is in view while its centre is.
 * --rotation  degrees turned over the clip (the sign from the seed);
 * --zoom      the fractional change of scale over the clip (in or out, from
 *             the seed); --cover the fraction of the photograph's tighter
 *             axis that the view spans at its widest; --drift the fraction
 *             of the free room that the centre may wander over.
 * --snapshot  also writes frame FRAME as a PNG, with the truth boxes drawn
 *             in (for looking at).
 *
 * The photograph is shrunk first by box averaging when the view samples
 * it at two or more source pixels a view pixel, so that the bilinear
 * sampling does not alias.  Names that the shared data's README keeps for
 * independent evaluation (MOS155-MOS179, DJI-00760-*, DJI_0762-*,
 * harlem-*) are refused.
 *
 * Exit status: 0, 1 on an unreadable input or a failed write, 2 on bad
 * arguments.
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* After stdio.h and stddef.h, which jpeglib.h needs. */
#include <jpeglib.h>
#include <png.h>

#include "hover-geom.h"
#include "tools-opt.h"

#define PI 3.14159265358979323846

typedef struct {
    int w, h;
    uint8_t *rgb;       /* w * h * 3 */
} image;

static void
usage(FILE *f)
{
    fputs("usage: hover --image PATH [--labels PATH] --video OUT.rgb "
          "--truth OUT.txt\n"
          "             [--frames 300] [--width 960] [--height 540] "
          "[--seed 1]\n"
          "             [--rotation 1.5] [--zoom 0.04] [--cover 0.7] "
          "[--drift 0.9]\n"
          "             [--snapshot FRAME OUT.png]\n", f);
}

static bool
ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), k = strlen(tail);

    if (n < k)
        return false;
    for (size_t i = 0; i < k; i++)
        if ((s[n - k + i] | 0x20) != (tail[i] | 0x20))
            return false;
    return true;
}

static bool
read_png(const char *path, image *im)
{
    png_image p;

    memset(&p, 0, sizeof(p));
    p.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&p, path)) {
        fprintf(stderr, "hover: could not read PNG \"%s\": %s\n", path,
                p.message);
        return false;
    }
    p.format = PNG_FORMAT_RGB;
    im->w = (int)p.width;
    im->h = (int)p.height;
    im->rgb = malloc(PNG_IMAGE_SIZE(p));
    if (im->rgb == NULL || !png_image_finish_read(&p, NULL, im->rgb, 0,
                                                  NULL)) {
        fprintf(stderr, "hover: could not decode PNG \"%s\": %s\n", path,
                im->rgb ? p.message : "out of memory");
        png_image_free(&p);
        free(im->rgb);
        im->rgb = NULL;
        return false;
    }
    return true;
}

struct jpeg_fail {
    struct jpeg_error_mgr mgr;
    jmp_buf jump;
};

static void
jpeg_fail_exit(j_common_ptr cinfo)
{
    struct jpeg_fail *f = (struct jpeg_fail *)cinfo->err;
    char msg[JMSG_LENGTH_MAX];

    cinfo->err->format_message(cinfo, msg);
    fprintf(stderr, "hover: JPEG: %s\n", msg);
    longjmp(f->jump, 1);
}

static bool
read_jpeg(const char *path, image *im)
{
    struct jpeg_decompress_struct cinfo;
    struct jpeg_fail fail;
    FILE *volatile f = fopen(path, "rb");
    uint8_t *volatile rgb = NULL;

    if (f == NULL) {
        fprintf(stderr, "hover: could not open \"%s\": %s\n", path,
                strerror(errno));
        return false;
    }
    cinfo.err = jpeg_std_error(&fail.mgr);
    fail.mgr.error_exit = jpeg_fail_exit;
    if (setjmp(fail.jump)) {
        fprintf(stderr, "hover: could not decode JPEG \"%s\"\n", path);
        jpeg_destroy_decompress(&cinfo);
        fclose(f);
        free(rgb);
        return false;
    }
    jpeg_create_decompress(&cinfo);
    jpeg_stdio_src(&cinfo, f);
    jpeg_read_header(&cinfo, TRUE);
    cinfo.out_color_space = JCS_RGB;
    jpeg_start_decompress(&cinfo);
    im->w = (int)cinfo.output_width;
    im->h = (int)cinfo.output_height;
    rgb = malloc((size_t)im->w * im->h * 3);
    if (rgb == NULL) {
        fprintf(stderr, "hover: out of memory\n");
        jpeg_destroy_decompress(&cinfo);
        fclose(f);
        return false;
    }
    while (cinfo.output_scanline < cinfo.output_height) {
        JSAMPROW row = rgb + (size_t)cinfo.output_scanline * im->w * 3;

        jpeg_read_scanlines(&cinfo, &row, 1);
    }
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
    fclose(f);
    im->rgb = rgb;
    return true;
}

/* The image shrunk by k (box average of k x k blocks; the remainder
 * columns and rows at the right and bottom dropped). */
static bool
shrink(const image *in, int k, image *out)
{
    out->w = in->w / k;
    out->h = in->h / k;
    out->rgb = malloc((size_t)out->w * out->h * 3);
    if (out->rgb == NULL)
        return false;
    for (int y = 0; y < out->h; y++)
        for (int x = 0; x < out->w; x++)
            for (int c = 0; c < 3; c++) {
                unsigned sum = 0;

                for (int j = 0; j < k; j++)
                    for (int i = 0; i < k; i++)
                        sum += in->rgb[((size_t)(y * k + j) * in->w +
                                        x * k + i) * 3 + c];
                out->rgb[((size_t)y * out->w + x) * 3 + c] =
                    (uint8_t)((sum + (unsigned)(k * k) / 2) /
                              (unsigned)(k * k));
            }
    return true;
}

/* Frame of pose p into out (W * H * 3), sampling src bilinearly; src is
 * the photograph shrunk by k (a source point x is (x + 0.5) / k - 0.5
 * there); points outside are clamped to the edge. */
static void
render(const image *src, int k, const hover_pose *p, uint8_t *out)
{
    double x00, y00, x10, y10, x01, y01;

    hover_to_source(p, 0, 0, &x00, &y00);
    hover_to_source(p, 1, 0, &x10, &y10);
    hover_to_source(p, 0, 1, &x01, &y01);
    for (int v = 0; v < p->height; v++)
        for (int u = 0; u < p->width; u++) {
            double x = x00 + u * (x10 - x00) + v * (x01 - x00);
            double y = y00 + u * (y10 - y00) + v * (y01 - y00);
            double sx = (x + 0.5) / k - 0.5, sy = (y + 0.5) / k - 0.5;
            int ix, iy, ix1, iy1;
            double fx, fy;

            sx = fmin(fmax(sx, 0), src->w - 1);
            sy = fmin(fmax(sy, 0), src->h - 1);
            ix = (int)sx;
            iy = (int)sy;
            fx = sx - ix;
            fy = sy - iy;
            ix1 = ix + 1 < src->w ? ix + 1 : ix;
            iy1 = iy + 1 < src->h ? iy + 1 : iy;
            for (int c = 0; c < 3; c++) {
                const uint8_t *r0 = src->rgb + (size_t)iy * src->w * 3;
                const uint8_t *r1 = src->rgb + (size_t)iy1 * src->w * 3;
                double a = r0[ix * 3 + c] + fx * (r0[ix1 * 3 + c] -
                                                  r0[ix * 3 + c]);
                double b = r1[ix * 3 + c] + fx * (r1[ix1 * 3 + c] -
                                                  r1[ix * 3 + c]);
                double val = a + fy * (b - a);

                out[((size_t)v * p->width + u) * 3 + c] =
                    (uint8_t)(val + 0.5);
            }
        }
}

/* A one-pixel rectangle outline in yellow. */
static void
draw_box(uint8_t *rgb, int w, int h, const hover_box *b)
{
    int x0 = (int)lround(b->left + 0.5), y0 = (int)lround(b->top + 0.5);
    int x1 = (int)lround(b->left + b->width - 0.5);
    int y1 = (int)lround(b->top + b->height - 0.5);

    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            uint8_t *px;

            if (x < 0 || y < 0 || x >= w || y >= h ||
                (x != x0 && x != x1 && y != y0 && y != y1))
                continue;
            px = rgb + ((size_t)y * w + x) * 3;
            px[0] = 255;
            px[1] = 255;
            px[2] = 0;
        }
}

int
main(int argc, char **argv)
{
    const char *image_path = NULL, *labels_path = NULL, *video_path = NULL;
    const char *truth_path = NULL, *snap_path = NULL;
    char *labels_default = NULL, err[512];
    int snap_frame = 0, ret = 1, n_labels = 0, k = 1;
    hover_motion m;
    hover_plan plan;
    hover_label *labels = NULL;
    image photo = { 0, 0, NULL }, small = { 0, 0, NULL };
    const image *src;
    uint8_t *frame = NULL;
    FILE *lf = NULL, *vf = NULL, *tf = NULL;
    double smin;

    hover_motion_init(&m);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *a;
        double d;

        if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if ((a = opt_value("hover", argc, argv, &i)) == NULL) {
            usage(stderr);
            return 2;
        }
        if (strcmp(o, "--image") == 0) {
            image_path = a;
        } else if (strcmp(o, "--labels") == 0) {
            labels_path = a;
        } else if (strcmp(o, "--video") == 0) {
            video_path = a;
        } else if (strcmp(o, "--truth") == 0) {
            truth_path = a;
        } else if (strcmp(o, "--snapshot") == 0) {
            if (i + 1 >= argc ||
                !opt_number("hover", o, a, 1, 1e7, &d)) {
                fprintf(stderr, "hover: --snapshot needs FRAME and a PNG "
                        "path\n");
                return 2;
            }
            snap_frame = (int)d;
            snap_path = argv[++i];
        } else if (strcmp(o, "--frames") == 0) {
            if (!opt_number("hover", o, a, 1, 1e6, &d))
                return 2;
            m.frames = (int)d;
        } else if (strcmp(o, "--width") == 0) {
            if (!opt_number("hover", o, a, 16, 8192, &d))
                return 2;
            m.width = (int)d;
        } else if (strcmp(o, "--height") == 0) {
            if (!opt_number("hover", o, a, 16, 8192, &d))
                return 2;
            m.height = (int)d;
        } else if (strcmp(o, "--seed") == 0) {
            if (!opt_number("hover", o, a, 0, 4294967295.0, &d))
                return 2;
            m.seed = (uint64_t)d;
        } else if (strcmp(o, "--rotation") == 0) {
            if (!opt_number("hover", o, a, 0, 45, &d))
                return 2;
            m.rotation = d * PI / 180;
        } else if (strcmp(o, "--zoom") == 0) {
            if (!opt_number("hover", o, a, 0, 0.49, &d))
                return 2;
            m.zoom = d;
        } else if (strcmp(o, "--cover") == 0) {
            if (!opt_number("hover", o, a, 0.01, 1, &d))
                return 2;
            m.cover = d;
        } else if (strcmp(o, "--drift") == 0) {
            if (!opt_number("hover", o, a, 0, 1, &d))
                return 2;
            m.drift = d;
        } else {
            fprintf(stderr, "hover: unknown option '%s'\n", o);
            usage(stderr);
            return 2;
        }
    }
    if (image_path == NULL || video_path == NULL || truth_path == NULL) {
        fprintf(stderr, "hover: needs --image, --video and --truth\n");
        usage(stderr);
        return 2;
    }
    if (hover_name_forbidden(image_path) ||
        (labels_path != NULL && hover_name_forbidden(labels_path))) {
        fprintf(stderr, "hover: \"%s\" is kept for independent evaluation "
                "(or not openly licensed): not used\n", image_path);
        return 2;
    }
    if (labels_path == NULL) {
        const char *dot = strrchr(image_path, '.');
        size_t stem = dot ? (size_t)(dot - image_path) : strlen(image_path);

        labels_default = malloc(stem + 5);
        if (labels_default == NULL)
            goto out;
        memcpy(labels_default, image_path, stem);
        strcpy(labels_default + stem, ".txt");
        labels_path = labels_default;
    }
    if (ends_with(image_path, ".png")) {
        if (!read_png(image_path, &photo))
            goto out;
    } else if (ends_with(image_path, ".jpg") ||
               ends_with(image_path, ".jpeg")) {
        if (!read_jpeg(image_path, &photo))
            goto out;
    } else {
        fprintf(stderr, "hover: \"%s\" is neither .png nor .jpg\n",
                image_path);
        ret = 2;
        goto out;
    }
    lf = fopen(labels_path, "r");
    if (lf == NULL) {
        fprintf(stderr, "hover: could not open \"%s\": %s\n", labels_path,
                strerror(errno));
        goto out;
    }
    if (hover_read_labels(lf, labels_path, &labels, &n_labels, err,
                          sizeof(err)) < 0) {
        fprintf(stderr, "%s\n", err);
        goto out;
    }
    m.iw = photo.w;
    m.ih = photo.h;
    if (hover_plan_make(&m, &plan, err, sizeof(err)) < 0) {
        fprintf(stderr, "%s\n", err);
        ret = 2;
        goto out;
    }
    smin = plan.scale0 * (plan.sign_z < 0 ? 1 - m.zoom : 1);
    k = smin >= 2 ? (int)smin : 1;
    src = &photo;
    if (k > 1) {
        if (!shrink(&photo, k, &small)) {
            fprintf(stderr, "hover: out of memory\n");
            goto out;
        }
        src = &small;
    }
    frame = malloc((size_t)m.width * m.height * 3);
    vf = fopen(video_path, "wb");
    tf = fopen(truth_path, "w");
    if (frame == NULL || vf == NULL || tf == NULL) {
        fprintf(stderr, "hover: could not open the outputs (\"%s\", \"%s\")"
                ": %s\n", video_path, truth_path, strerror(errno));
        goto out;
    }
    for (int f = 1; f <= m.frames; f++) {
        hover_pose pose;

        hover_pose_at(&m, &plan, f, &pose);
        render(src, k, &pose, frame);
        for (int i = 0; i < n_labels; i++) {
            hover_box b;

            if (hover_label_box(&pose, &labels[i], photo.w, photo.h, &b) != 1)
                continue;
            fprintf(tf, "%d,%d,%.3f,%.3f,%.3f,%.3f,1,%d,%.4f\n", f, i + 1,
                    b.left, b.top, b.width, b.height, labels[i].cls + 1,
                    b.visible);
            if (f == snap_frame)
                draw_box(frame, m.width, m.height, &b);
        }
        if (f == snap_frame) {
            png_image p;

            memset(&p, 0, sizeof(p));
            p.version = PNG_IMAGE_VERSION;
            p.width = (png_uint_32)m.width;
            p.height = (png_uint_32)m.height;
            p.format = PNG_FORMAT_RGB;
            if (!png_image_write_to_file(&p, snap_path, 0, frame, 0, NULL)) {
                fprintf(stderr, "hover: could not write \"%s\": %s\n",
                        snap_path, p.message);
                goto out;
            }
            /* The video keeps the frame as rendered, without the boxes. */
            render(src, k, &pose, frame);
        }
        if (fwrite(frame, 1, (size_t)m.width * m.height * 3, vf) !=
            (size_t)m.width * m.height * 3) {
            fprintf(stderr, "hover: could not write \"%s\": %s\n",
                    video_path, strerror(errno));
            goto out;
        }
    }
    if (fclose(vf) != 0 || fclose(tf) != 0) {
        vf = tf = NULL;
        fprintf(stderr, "hover: could not write the outputs\n");
        goto out;
    }
    vf = tf = NULL;
    printf("hover: %s (%dx%d, %d labels) -> %d frames %dx%d; scale %.4f "
           "source px a view px (shrunk by %d first), rotation %+.2f deg, "
           "zoom %+.1f%%, room %.0fx%.0f px\n", image_path, photo.w, photo.h,
           n_labels, m.frames, m.width, m.height, plan.scale0, k,
           plan.sign_r * m.rotation * 180 / PI, plan.sign_z * m.zoom * 100,
           plan.margin_x, plan.margin_y);
    ret = 0;
out:
    if (lf)
        fclose(lf);
    if (vf)
        fclose(vf);
    if (tf)
        fclose(tf);
    free(labels_default);
    free(labels);
    free(photo.rgb);
    free(small.rgb);
    free(frame);
    return ret;
}
