/* A deterministic synthetic aerial traffic scene: the model behind
 * tools/scenegen (an independent generator: of libtrack it uses only the
 * default template size, lt_default_template_size()).
 *
 * The world is laid out in metres, x east and y south, the intersection's
 * centre at the origin: an east-west main road (two lanes each way, |y| <=
 * 7; eastbound lanes at y = 1.75 and 5.25) crossing a north-south road (one
 * lane each way, |x| <= 4) at a signalled intersection, with asphalt, white
 * lane marks, stop lines, crosswalks, curbs, sidewalks, lawns, houses with
 * gable, hip and flat roofs (chimneys, solar panels, air conditioners),
 * driveways, patios, pools, sheds, hedges, toys and trees (street trees
 * whose crowns reach over the outer lanes in the traffic scenario), all
 * with their shadows.  Roofs are static and mostly larger than vehicles
 * (8..12 m houses against 4..5 m cars).  The world is rasterised once, at
 * the camera's resolution (world pixels of 1 / pixels-per-metre), over the
 * area the camera will ever see in the clip.
 *
 * Vehicles (cars 84%, vans, and on the main road buses and trucks, which
 * only go straight) follow lane paths: straight on, right and left turns,
 * u-turns.  They drive by the intelligent driver model (a fifth of the
 * drivers follow closely, 0.55..0.8 s), brake for curves, stop at the
 * signal (a 39.5 s cycle: each road's through traffic 12 s (east-west) or
 * 8 s (north-south) green, then its left turns alone), queue and start
 * again, and yield: left-turners and u-turners to oncoming traffic, anyone
 * to a vehicle already in the intersection on a crossing path.  Paint:
 * 40% saturated (red, blue, yellow, green, orange, teal), 22% grey, 22%
 * white, 16% black (or all saturated: scene_palette).
 *
 * Every frame the vehicles (body with a darker outline, windscreen, rear
 * and side windows, roof, lights, sunroofs, roof rails; van, bus and truck
 * details) and their shadows are drawn into the world raster under the tree
 * crowns; the raster is warped into the camera of a hovering, unstabilised
 * drone (hover drift, gusts, vibration, slow yaw and zoom) with bilinear
 * interpolation (inverse mapping per pixel, incremental affine stepping in
 * 16.16 fixed point, no trigonometry per pixel); then lighting drift
 * (brightness and white balance), moving cloud shadows, vignetting and
 * sensor noise are applied.  About 4.5 ms a frame at 640 x 480 and 14 ms at
 * 1280 x 720 on one core (x86-64, -O2).
 *
 * Determinism: everything comes from the integer seed through splitmix64,
 * one stream per aspect (camera, layout, each lane's arrivals, each
 * vehicle, light, noise), so changing the jitter or the occlusion changes
 * nothing else; the code uses no libm function but the exact sqrt, floor,
 * ceil and fabs (its own polynomials for sine, cosine and arc tangent),
 * pixels are warped in integer fixed point, and the library is built with
 * -ffp-contract=off.  The same configuration gives the same bytes whatever
 * the compiler and optimisation (checked: gcc -O0, gcc -O3 -march=native,
 * clang -O2 and -O3 -march=native on x86-64, gcc -O2 on AArch64 under
 * qemu).
 *
 * Scale and the paper's size filter: at vehicle_scale 1 a 4.5 m x 1.85 m
 * car is 53 x 22 pixels at 640 x 480 (W/12 x W/29: real proportions, so
 * narrower than W/20), a box of about 55 x 26 with the camera's few
 * degrees of yaw, so it does NOT pass the paper's size filter (W/10 x H/10 .. W/3 x H/3 = 64..213 x
 * 48..160 at 640 x 480, on the blob after the closing, which keeps the
 * body's outline): the paper's filter assumes blobs near W/10 on both axes,
 * a camera much lower than one that sees a whole intersection.  Measured
 * with libtrack's vehicleextract: an east-west car passes from
 * vehicle_scale 2 (111 x 51 pixels); a north-south car needs its width to
 * reach W/10 as well, about vehicle_scale 2.9, where its length reaches the
 * H/3 bound (so a scale that passes cars of both orientations barely
 * exists).  With scale 1, a size filter of 16 x 16 pixels and up keeps cars
 * and rejects speckle.
 *
 * Image coordinates (scene_box, scene_world_to_image): pixel (i, j) has its
 * centre at (i, j) and covers [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]; a
 * box's left/top are the continuous coordinates of its edges, so a body
 * covering pixel centres 10..20 exactly has left 9.5 and width 11, and an
 * unclipped box's centre is (left + width / 2, top + height / 2).  (This
 * matches libtrack's templatetrack, whose box left = x - N / 2 around a
 * template centred on pixel x.)
 *
 * Ground truth, as tools/scenegen writes it (MOTChallenge style, one line
 * per vehicle in view per frame, no header, sorted by frame then id):
 *
 *   frame,id,left,top,width,height,visible,cx,cy,colour_class
 *
 *   frame         1-based frame number
 *   id            vehicle id, >= 1, stable for the vehicle's life; 1 is the
 *                 scenario's designated target, the others count up in
 *                 order of first appearance in view
 *   left,top,     axis-aligned bounding box in image pixels of the vehicle's
 *   width,height  body (its rounded rectangle) after the camera warp,
 *                 clipped to the image [-0.5, W - 0.5] x [-0.5, H - 0.5];
 *                 two decimals
 *   visible       fraction of the body's area that is inside the image and
 *                 not under a tree crown, 0..1, three decimals
 *   cx,cy         centre of the body in image pixels (not clipped: it may
 *                 lie outside the image), two decimals
 *   colour_class  saturated | grey | white | black (scene_colour below)
 *
 * A vehicle is "in view" when its unclipped box meets the image, even if a
 * tree hides it all (visible 0).
 */
#ifndef LT_SCENE_H
#define LT_SCENE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SCENE_TRAFFIC = 0, /* the intersection with mixed traffic (and one
                          u-turn for sure); the target is a red car driving
                          east straight across on the inner lane, at the
                          intersection's centre at the middle frame.  The
                          camera hovers over the origin. */
    SCENE_UTURN,       /* a red car coming from the east on the inner lane
                          makes a u-turn in the intersection (radius 3.5 m)
                          into the outer eastbound lane, mid-turn at the
                          middle frame (the paper's figure 7); light traffic
                          on the lanes that do not cross its path.  The
                          camera hovers over (0, 1.75). */
    SCENE_SINGLE,      /* one red car driving east on the outer lane of a
                          straight stretch of the main road, crossing the
                          image centre at the middle frame, nothing else
                          moving, no tree over the road (for clean jitter
                          and occlusion sweeps).  The camera hovers over
                          (-(W / ppm / 2 + 25), 5.25), out of sight of the
                          intersection. */
    SCENE_SCENARIO_COUNT
} scene_scenario;

/* Colour classes of a vehicle's paint, by its HSI saturation
 * S = 1 - 3 min(R, G, B) / (R + G + B) and intensity I = (R + G + B) / 3:
 * saturated when S >= 0.3, else white when I >= 190, black when I <= 60,
 * else grey.  The palette keeps clear of the boundaries (saturated paints
 * have S >= 0.45, the others S <= 0.06). */
typedef enum {
    SCENE_SATURATED = 0,
    SCENE_GREY,
    SCENE_WHITE,
    SCENE_BLACK,
    SCENE_COLOUR_COUNT
} scene_colour;

/* Which paints the vehicles get (scene_config.palette). */
typedef enum {
    SCENE_PALETTE_MIXED = 0, /* the default: 40% saturated, 22% grey, 22%
                                white, 16% black (buses and trucks have
                                their own mixes) */
    SCENE_PALETTE_SATURATED, /* every vehicle (and truck cab) saturated: the
                                colour method's own terms.  The same
                                vehicles drive the same paths; only the
                                paint of those that would not have been
                                saturated changes, drawn from the saturated
                                paints by a stream of its own. */
    SCENE_PALETTE_COUNT
} scene_palette;

typedef enum {
    SCENE_CAR = 0,  /* 3.9..4.9 m x 1.75..1.95 m */
    SCENE_VAN,      /* 5.0..5.6 m x 2.0 m */
    SCENE_BUS,      /* 12 m x 2.55 m */
    SCENE_TRUCK,    /* 8.5..10 m x 2.5 m, cab and box */
    SCENE_KIND_COUNT
} scene_kind;

typedef struct {
    int width, height;     /* image size, 32..8192 */
    int frames;            /* clip length, >= 1: sets the middle frame
                              (the target's key point) and the area of the
                              world rasterised */
    double fps;            /* frames per second, 1..1000 */
    uint64_t seed;
    scene_scenario scenario;
    /* Gusts: the largest inter-frame translation of the image caused by
     * the camera's shake, in image pixels.  Every 1.5..4 s a gust moves the
     * image by exactly this much in one frame (then the drone recovers over
     * about half a second); vibration between gusts moves it by at most a
     * tenth of it.  0: no shake.  < 0: the default, width / 40 (the paper
     * claims tracking up to width / 20). */
    double jitter;
    /* Hover drift: amplitude in image pixels of the slow wander of the
     * camera (periods of 7..17 s, well under a pixel a frame).  < 0: the
     * default, width / 32. */
    double drift;
    /* Slow yaw: its largest rate, degrees per second (the yaw swings
     * sinusoidally with a 30 s period, so its amplitude is rate * 30 / 2pi
     * degrees).  Default 1. */
    double rotation;
    /* Slow zoom (altitude breathing): amplitude as a fraction of the scale,
     * period 20 s.  Default 0.03. */
    double zoom;
    /* Fraction in [0, 1] of the target's template (the template_size
     * square centred on the pixel nearest its image centre) that a tree
     * crown covers when the target is at its key point
     * (scene_target.key_frame); 0: no such tree.  The tree stands 0.8 m
     * past the curb at the point nearest the target (its right first), its
     * crown's radius set by bisection, so the cover peaks at the key frame
     * and falls off as the target drives on. */
    double occlusion;
    int template_size;     /* 0: libtrack's default,
                              lt_default_template_size() */
    /* Vehicle size, as the camera's altitude: pixels per metre =
     * width * vehicle_scale / 54 at zoom 1, for the whole world, so at 1 a
     * 4.5 m car is width / 12 pixels long (53 at 640) and width / 29 wide
     * (22 at 640), a bus 12 m (142), a truck 8.5..10 m.  0.25..8, default
     * 1. */
    double vehicle_scale;
    double noise;          /* sensor noise, standard deviation in grey
                              levels per channel (default 2), 0..64 */
    double lighting;       /* strength of the lighting drift, cloud shadows
                              and vignetting, 0 = constant light (default
                              1), 0..4 */
    /* Saturated clutter, relative to a realistic suburb (1, the default):
     * the chance of saturated roofs (35% at 1), solar panels, pools,
     * trampolines, toys and coloured sheds.  0 also greys the lawns, hedges
     * and crowns (HSI saturation 0.3 at 1, about 0.05 at 0), so that only
     * vehicles are saturated.  The layout (where every house, tree and pool
     * would be) does not change.  0..1. */
    double clutter;
    /* Traffic density relative to the default (1): arrival rates of the
     * vehicles other than the target.  0 = the target alone.  0..3. */
    double traffic;
    scene_palette palette; /* default SCENE_PALETTE_MIXED */
} scene_config;

/* The defaults above, for a width x height image, 300 frames at 30 fps,
 * seed 1, the traffic scenario. */
void scene_config_init(scene_config *cfg, int width, int height);

/* One vehicle in view in the frame just rendered. */
typedef struct {
    int id;                /* >= 1, see the ground truth above */
    double left, top, width, height; /* box, image pixels, clipped */
    double visible;        /* 0..1 */
    double cx, cy;         /* centre of the body in image pixels */
    scene_colour colour;
    scene_kind kind;
    double x_m, y_m;       /* centre in world metres */
    double heading;        /* direction of travel, radians, 0 = east,
                              pi / 2 = south */
    double speed;          /* metres per second */
    double length_m, width_m; /* body size, metres */
} scene_box;

/* The camera of the frame just rendered (of frame 1 before any). */
typedef struct {
    double x_m, y_m;       /* world point at the image centre
                              ((W - 1) / 2, (H - 1) / 2), metres */
    double angle;          /* rotation of the world in the image, radians:
                              the world's x axis points along
                              (cos angle, -sin angle) in the image */
    double zoom;           /* image pixels per world pixel */
    /* Image displacement since the previous frame of the world point that
     * was at the image centre then, in pixels (0 on the first frame). */
    double motion_x, motion_y;
} scene_camera;

/* What the scene knows about its designated target (id 1). */
typedef struct {
    int first_frame, last_frame; /* in view (1-based; 0, 0 if never) */
    /* The frame at which it passes its key point: the intersection's
     * centre (traffic), the middle of its u-turn (uturn), the image centre
     * (single).  The occlusion tree covers it there.  The scenario times
     * the target so that this is the middle frame (frames + 1) / 2 when
     * nothing holds it up; 0 if it never gets there within the clip. */
    int key_frame;
    double occlusion;            /* template fraction the tree covers at
                                    key_frame (0 without a tree) */
    double key_x, key_y;         /* its image centre at key_frame */
    scene_colour colour;
    scene_kind kind;
} scene_target;

typedef struct scene scene;

/* Checks cfg, builds the world, simulates the traffic once to place the
 * occlusion tree, and rasterises the world (tens of milliseconds at 640 x
 * 480).  Returns 0, or -1 with a message naming the bad setting in err
 * (which may be NULL). */
int scene_new(const scene_config *cfg, scene **out, char *err,
              size_t errlen);
void scene_free(scene *s);

/* Renders the next frame as packed RGB (height rows of width * 3 bytes,
 * stride bytes apart, stride >= width * 3) and writes up to max_boxes
 * vehicles in view, sorted by id, to boxes (which may be NULL if max_boxes
 * is 0).  Returns the number of vehicles in view (which may exceed
 * max_boxes), or -1 once all cfg->frames frames have been rendered. */
int scene_next(scene *s, uint8_t *rgb, int stride, scene_box *boxes,
               int max_boxes);

/* Frames rendered so far (the frame number, from 1, of the last one). */
int scene_frame(const scene *s);

void scene_get_camera(const scene *s, scene_camera *out);
void scene_get_target(const scene *s, scene_target *out);
double scene_pixels_per_metre(const scene *s);
/* The template size in force (cfg->template_size resolved). */
int scene_template_size(const scene *s);

/* Maps world metres to image pixels with the camera of the last frame
 * rendered (of frame 1 before any). */
void scene_world_to_image(const scene *s, double x_m, double y_m, double *x,
                          double *y);

/* Writes one ground-truth line per box (the format above) for the given
 * frame.  Returns 0, or -1 on a write error. */
int scene_write_truth(FILE *f, int frame, const scene_box *boxes, int n);

/* "traffic", "uturn", "single"; NULL for an unknown value. */
const char *scene_scenario_name(scene_scenario sc);
/* SCENE_SCENARIO_COUNT for an unknown name. */
scene_scenario scene_scenario_from_name(const char *name);
/* "saturated", "grey", "white", "black"; NULL for an unknown value. */
const char *scene_colour_name(scene_colour c);
/* "mixed", "saturated"; NULL for an unknown value. */
const char *scene_palette_name(scene_palette p);
/* SCENE_PALETTE_COUNT for an unknown name. */
scene_palette scene_palette_from_name(const char *name);
/* "car", "van", "bus", "truck"; NULL for an unknown value. */
const char *scene_kind_name(scene_kind k);

#ifdef __cplusplus
}
#endif

#endif
