/* Private to scene*.c: the scene model's types (struct scene and what it
 * holds) and the functions that one part of the scene calls in another,
 * named scn_* (a part's other functions are static).  Not a public header:
 * the tools, tests and benches use scene.h. */
#ifndef LT_TOOLS_SCENE_PRIVATE_H
#define LT_TOOLS_SCENE_PRIVATE_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

#define PI 3.14159265358979323846

/* ---------------------------------------------------------------------- */
/* Numbers                                                                  */

/* Independent random streams of one seed, so that changing one aspect (the
 * jitter, the occlusion) leaves the others as they were. */
enum {
    STREAM_CAMERA = 1,
    STREAM_LAYOUT,
    STREAM_TRAFFIC,
    STREAM_VEHICLE,
    STREAM_LIGHT,
    STREAM_NOISE,
    STREAM_TEXTURE,
    STREAM_PALETTE,
};

typedef struct {
    uint64_t s;
} rng;

/* ---------------------------------------------------------------------- */
/* Shapes                                                                   */

/* An oriented rounded rectangle: centre, unit axis (ux, uy) along its
 * length, half length and half width, corner radius. */
typedef struct {
    double cx, cy, ux, uy, hl, hw, r;
} obox;

/* A convex polygon as the half-planes of its edges. */
typedef struct {
    int n;
    double nx[8], ny[8], c[8];
} hull;

/* ---------------------------------------------------------------------- */
/* The road network                                                         */

/* Geometry, metres.  The main road runs east-west, |y| <= 7 (lanes of
 * 3.5 m: westbound at y = -1.75 and -5.25, eastbound at 1.75 and 5.25), the
 * side road north-south, |x| <= 4 (southbound at x = -1.75, northbound at
 * 1.75); sidewalks 2.5 m wide, curbs rounded at the corners; stop lines at
 * |x| = 7.5 and |y| = 10.5, crosswalks inside them. */
#define EW_HALF 7.0
#define NS_HALF 4.0
#define SIDEWALK 2.5
#define CURB_R 5.0
#define STOP_EW 7.5
#define STOP_NS 10.5
#define LANE_IN 1.75
#define LANE_OUT 5.25

enum { SEG_LINE, SEG_ARC };

typedef struct {
    int type;
    double s0, len;          /* start arclength along the path, length */
    double x0, y0, dx, dy;   /* line: start, unit direction */
    double cx, cy, r;        /* arc: centre, radius */
    double ex, ey;           /* arc: unit radial vector at its start */
    double sign;             /* arc: +1 turns right (clockwise on screen) */
    double vmax;             /* arc: comfortable speed */
} seg;

/* Lanes: entries lead to the intersection, exits away from it. */
enum { L_E0, L_E1, L_W0, L_W1, L_N0, L_S0, N_ENTRY };
enum { X_E0, X_E1, X_W0, X_W1, X_N0, X_S0, N_EXIT };
enum { MOVE_THROUGH, MOVE_RIGHT, MOVE_LEFT, MOVE_UTURN };

#define MAX_SEG 6
#define MAX_PATH 20

typedef struct {
    seg seg[MAX_SEG];
    int nseg;
    double len;
    int entry, exit, move;
    int piece[3];            /* piece ids: entry, connection, exit */
    double piece_s[3];       /* where each starts along the path */
    double s_stop;           /* the stop line (end of the entry piece) */
    double s_key;            /* intersection centre or mid-u-turn */
    int group;               /* signal group: 0 east-west, 1 north-south */
    bool high;               /* priority: through and right turns */
} path;

typedef struct {
    double x, y, dx, dy;     /* start (far end of an entry lane, or the
                                exit point), unit direction */
    double len;
} lane;

/* ---------------------------------------------------------------------- */
/* Vehicles and the traffic                                                 */

#define MAX_VEH 512

typedef struct {
    bool active;
    bool target;
    bool committed;          /* past the decision to cross the stop line */
    int serial;              /* spawn order */
    int path;
    double s, v, acc;        /* centre arclength, speed, acceleration */
    double x, y, hx, hy;     /* pose, metres */
    /* Appearance. */
    scene_kind kind;
    scene_colour colour;
    double paint[3], paint2[3];
    double len, wid, height;
    unsigned style;          /* detail bits: sunroof, rails, ... */
    /* Driver (intelligent driver model). */
    double v0, T, s0, a, b;
    /* Rendering. */
    int id;
} vehicle;

enum { STYLE_SUNROOF = 1, STYLE_RAILS = 2, STYLE_STRIPE = 4 };

typedef struct {
    double mean;             /* mean headway, s (0: none) */
    double next;             /* next arrival time, s */
    rng r;
} arrivals;

typedef struct {
    vehicle v[MAX_VEH];
    int nv;                  /* slots in use (some inactive) */
    int64_t step;
    int serial;
    arrivals arr[N_ENTRY];
    bool target_done;
    bool uturn_forced;
} traffic;

/* ---------------------------------------------------------------------- */
/* The layout: what stands on the ground                                    */

enum {
    ITEM_DRIVEWAY,
    ITEM_PATIO,
    ITEM_POOL,
    ITEM_HEDGE,
    ITEM_TRAMPOLINE,
    ITEM_TOY,
    ITEM_HOUSE,
    ITEM_SHED,
};

enum { ROOF_GABLE, ROOF_HIP, ROOF_FLAT };

typedef struct {
    int type;
    obox box;
    int roof;
    double col[3];
    double height;           /* for its shadow, metres */
    uint64_t seed;
    unsigned extra;          /* chimney, solar panels, ... */
} item;

enum { EXTRA_CHIMNEY = 1, EXTRA_SOLAR = 2, EXTRA_SKYLIGHT = 4,
       EXTRA_AC = 8 };

typedef struct {
    double x, y, r;          /* crown centre and radius, metres */
    double height;
    double col[3];
    uint64_t seed;
} tree;

/* ---------------------------------------------------------------------- */
/* The camera                                                               */

typedef struct {
    double cx, cy;           /* world point at the image centre, metres */
    double angle, zoom;
    double gain[3];          /* global light */
} cam;

typedef struct {
    double x, y, rx, ry;     /* centre (metres, at t = 0), radii */
    double vx, vy;           /* drift, m/s */
    double depth;            /* darkening at the centre */
} cloud;

#define N_CLOUDS 3

/* Shadow offset per metre of height: the sun high in the south-west. */
#define SHADOW_X 0.30
#define SHADOW_Y -0.36

struct scene {
    scene_config cfg;
    double ppm;              /* pixels per metre at zoom 1 */
    int tsize;
    double ci, cj;           /* image centre, pixels */
    double home_x, home_y;   /* hover point, metres */
    cam *cams;               /* one per frame */
    int frame;               /* frames rendered */
    double dt;               /* simulation step, s */
    int nsub;                /* steps per frame */
    int64_t frame1_step;     /* the step of frame 1 */
    int64_t target_step;     /* when the target enters */

    /* Roads. */
    path paths[MAX_PATH];
    int npaths;
    bool conflict[MAX_PATH][MAX_PATH];
    double spawn_ew, spawn_ns;  /* entry lanes start this far out */
    int target_path;
    int uturn_path;             /* the traffic scenario's u-turner */
    double signal_offset;       /* start of the east-west green, s */

    /* Layout. */
    item *items;
    int nitems, capitems;
    tree *trees;
    int ntrees, captrees;
    int occ_tree;               /* index of the occlusion tree, or -1 */
    bool oom;                   /* an item or tree could not be stored */
    double occ_achieved;

    /* World raster: pixel (X, Y) has its centre at world (x0 + X / ppm,
     * y0 + Y / ppm). */
    int rw, rh;
    double x0, y0;
    uint8_t *bg;                /* the world without vehicles, RGB */
    uint8_t *work;              /* with this frame's vehicles */
    uint8_t *treel;             /* tree crowns: premultiplied RGB, alpha */
    int dirty[2 * MAX_VEH][4];  /* raster rects drawn last frame */
    int ndirty;

    traffic tr;
    int next_id;

    /* The target. */
    scene_target target;

    /* Light and noise. */
    cloud clouds[N_CLOUDS];
    int32_t *noise_tab;         /* 65536 samples, 8.8 fixed point */
    int gw, gh;                 /* gain grid nodes */
    int32_t *gain_grid;         /* gw * gh * 3, 2.14 fixed point */
    int32_t *row_gain;          /* gw * 3 */
};


/* ---------------------------------------------------------------------- */
/* Across the parts, by the file that defines them                          */

/* scene-num.c */
uint64_t scn_fmix(uint64_t z);
uint64_t scn_hash2(uint64_t a, uint64_t b);
void scn_rng_init(rng *r, uint64_t seed, uint64_t stream);
uint64_t scn_rng_next(rng *r);
double scn_rng_unit(rng *r);
double scn_rng_range(rng *r, double lo, double hi);
int scn_rng_below(rng *r, int n);
bool scn_rng_chance(rng *r, double p);
void scn_sin_cos(double a, double *s, double *c);
double scn_sin_poly(double a);
double scn_atan2_poly(double y, double x);
double scn_clampd(double v, double lo, double hi);
double scn_smooth01(double t);
uint8_t scn_to8(double v);
double scn_vnoise(uint64_t seed, double x, double y);
double scn_fbm(uint64_t seed, double x, double y, int octaves);
double scn_grain(uint64_t seed, int x, int y);
void scn_obox_local(const obox *b, double x, double y, double *u, double *v);
double scn_rbox_sdf(double u, double v, double hl, double hw, double r);
void scn_obox_bounds(const obox *b, double *x0, double *y0, double *x1,
                     double *y1);
void scn_hull_of(const double *px, const double *py, int n, hull *h);
double scn_hull_sdf(const hull *h, double x, double y);

/* scene-road.c */
void scn_build_paths(scene *s);
int scn_find_path(const scene *s, int entry, int move);
void scn_make_target(vehicle *v);
double scn_desired_speed(const path *p, const vehicle *v);
double scn_idm_acc(const vehicle *v, double vd, double gap, double lead_v);
bool scn_spawn(scene *s, traffic *tr, vehicle *proto, int pathi);
void scn_traffic_reset(scene *s, traffic *tr);
void scn_traffic_step(scene *s, traffic *tr);
int64_t scn_free_steps_to_key(const scene *s, int pathi);
double scn_corner_radius(const vehicle *v);
void scn_body_image_box(const scene *s, const cam *c, const vehicle *v,
                        double *l, double *t, double *r, double *b,
                        double *cx, double *cy);
bool scn_box_in_view(const scene *s, double l, double t, double r, double b);

/* scene-lots.c */
tree *scn_new_tree(scene *s, double x, double y, double r, rng *rg);
void scn_make_layout(scene *s, double x0, double y0, double x1, double y1);

/* scene-paint.c */
void scn_place_occlusion_tree(scene *s, double tx, double ty, double hx,
                              double hy, int key_frame);
void scn_paint_world(scene *s);

/* scene-warp.c */
void scn_cam_image_to_world(const scene *s, const cam *c, double i, double j,
                            double *x, double *y);
void scn_cam_world_to_image(const scene *s, const cam *c, double x, double y,
                            double *i, double *j);
void scn_make_cameras(scene *s);
void scn_draw_vehicle(scene *s, const cam *c, const vehicle *v, int pass,
                      int *total, int *visible);
void scn_render_image(scene *s, const cam *c, uint8_t *out, int stride,
                      int frame);

#endif
