/* The geometry of tools/hover: a virtual camera hovering over a labelled
 * photograph, and the labels carried into its view.  Plain C and libm, so
 * that tests call it directly (tests/test-hover.c).
 *
 * Coordinates: pixel (i, j) is centred on (i, j), in the photograph (the
 * source) and in the view alike (scene.h's convention, and libtrack's); a
 * box is left, top, width, height with its edges' continuous coordinates.
 * A YOLO label's normalised x maps to the source's x * image_width - 0.5
 * (YOLO's 0 is the left edge of pixel 0, that is -0.5 here).
 *
 * A pose puts the view's centre, ((W - 1) / 2, (H - 1) / 2), on the
 * source point (cx, cy); a view offset d maps to the source offset
 * scale * R(angle) d, R the rotation by angle radians (x right, y down:
 * a positive angle turns the view's axes clockwise on the photograph).
 * scale is source pixels per view pixel: larger sees more, smaller nearer.
 */
#ifndef LT_HOVER_GEOM_H
#define LT_HOVER_GEOM_H

#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double cx, cy;      /* source point under the view's centre */
    double angle;       /* radians */
    double scale;       /* source pixels per view pixel, > 0 */
    int width, height;  /* the view, pixels */
} hover_pose;

/* View point (u, v) to the source, and back. */
void hover_to_source(const hover_pose *p, double u, double v, double *x,
                     double *y);
void hover_to_view(const hover_pose *p, double x, double y, double *u,
                   double *v);

/* One YOLO label: class and normalised centre and size. */
typedef struct {
    int cls;
    double cx, cy, w, h;
} hover_label;

/* A label in the view. */
typedef struct {
    double left, top, width, height; /* axis-aligned bounds of the label's
                                        four transformed corners, clipped to
                                        the view [-0.5, W - 0.5] x
                                        [-0.5, H - 0.5] */
    double cx, cy;      /* the transformed centre (not clipped) */
    double visible;     /* clipped area / unclipped area of the bounds */
} hover_box;

/* The label (on a source of iw x ih pixels) seen with pose p.  Returns 1
 * when its centre is in the view (-0.5 <= cx < W - 0.5, likewise y): out
 * is set, the box kept; 0 otherwise (out still set, unclipped, visible 0);
 * -1 on a bad argument. */
int hover_label_box(const hover_pose *p, const hover_label *l, int iw,
                    int ih, hover_box *out);

/* The camera's motion over a sequence, smooth and seeded.  Over frames
 * 1..frames, with e(t) = (1 - cos(pi t)) / 2 going from 0 to 1 as
 * t = (frame - 1) / (frames - 1) goes from 0 to 1:
 *   angle  = sign_r * rotation * e(t)
 *   scale  = scale0 * (1 + sign_z * zoom * e(t))
 *   centre = the source's centre + drift * margin * path(t), per axis
 *            path = 0.6 sin(pi t + phi1) + 0.4 sin(2 pi t + phi2)
 * with the signs and phases drawn from the seed.  scale0 is chosen so that
 * the largest footprint of the view (its largest scale and angle) spans
 * cover of the source along the tighter axis; margin is how far the
 * centre may move with that footprint still inside the source (bilinear
 * sampling needs no pixel outside). */
typedef struct {
    int frames;         /* >= 1 */
    int width, height;  /* the view */
    int iw, ih;         /* the source */
    uint64_t seed;
    double rotation;    /* radians over the sequence, >= 0 */
    double zoom;        /* fraction over the sequence, 0 <= zoom < 0.5 */
    double cover;       /* 0 < cover <= 1 */
    double drift;       /* 0 <= drift <= 1 */
} hover_motion;

/* Defaults: 300 frames, 960x540, seed 1, 1.5 degrees, 4%, cover 0.7,
 * drift 0.9 (iw, ih 0: to be set). */
void hover_motion_init(hover_motion *m);

typedef struct {
    double scale0, margin_x, margin_y;
    int sign_r, sign_z;
    double phase[4];    /* phi1, phi2 for x, then for y */
} hover_plan;

/* Plans the motion; returns 0, or -1 with a message in err (bad numbers,
 * or a source too small for the view and its motion). */
int hover_plan_make(const hover_motion *m, hover_plan *plan, char *err,
                    size_t errlen);
/* The pose on frame (1..frames). */
void hover_pose_at(const hover_motion *m, const hover_plan *plan, int frame,
                   hover_pose *out);

/* Reads YOLO labels ("class cx cy w h", normalised, blanks and spaces or
 * tabs) from f (named name in messages): *labels (malloc'ed) and *n.
 * A malformed line or a value out of range (centre outside 0..1, size not
 * in (0, 1]) is an error naming the line.  Returns 0, or -1 with the
 * message in err. */
int hover_read_labels(FILE *f, const char *name, hover_label **labels,
                      int *n, char *err, size_t errlen);

/* True if the file name (its last component) is one the data's README
 * keeps for independent evaluation or forbids (MOS155-MOS179 with any
 * prefix, DJI-00760-*, DJI_0762-*, harlem-*). */
int hover_name_forbidden(const char *path);

#ifdef __cplusplus
}
#endif

#endif
