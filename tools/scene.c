/* The synthetic aerial traffic scene behind tools/scenegen (see scene.h):
 * the road network and its traffic, the drone's camera, the world raster and
 * the per-frame rendering.  Only sqrt and floor come from libm; everything
 * else (sine, cosine, arc tangent, noise, randomness) is computed here, so
 * that the output depends on the configuration alone. */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

#define PI 3.14159265358979323846

/* ---------------------------------------------------------------------- */
/* Numbers                                                                  */

static uint64_t
fmix(uint64_t z)
{
    /* splitmix64's finaliser. */
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint64_t
mix64(uint64_t x)
{
    return fmix(x + 0x9e3779b97f4a7c15ull);
}

static uint64_t
hash2(uint64_t a, uint64_t b)
{
    return mix64(a ^ mix64(b));
}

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

static void
rng_init(rng *r, uint64_t seed, uint64_t stream)
{
    r->s = hash2(seed, stream);
}

static uint64_t
rng_next(rng *r)
{
    r->s += 0x9e3779b97f4a7c15ull;
    return fmix(r->s);
}

/* Uniform in [0, 1). */
static double
rng_unit(rng *r)
{
    return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

static double
rng_range(rng *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_unit(r);
}

static int
rng_below(rng *r, int n)
{
    return (int)(rng_next(r) % (uint64_t)n);
}

static bool
rng_chance(rng *r, double p)
{
    return rng_unit(r) < p;
}

/* sin and cos of any angle: reduction by pi / 2 in two parts, then Taylor
 * polynomials on [-pi / 4, pi / 4] (error below 1e-16). */
static void
sin_cos(double a, double *s, double *c)
{
    double k = floor(a * (2.0 / PI) + 0.5);
    double r = (a - k * 1.5707963267948966) - k * 6.123233995736766e-17;
    double r2 = r * r;
    double sr = r * (1.0 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 *
                (-1.0 / 5040 + r2 * (1.0 / 362880 + r2 *
                (-1.0 / 39916800 + r2 * (1.0 / 6227020800.0)))))));
    double cr = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 *
                (1.0 / 40320 + r2 * (-1.0 / 3628800 + r2 *
                (1.0 / 479001600.0 + r2 * (-1.0 / 87178291200.0)))))));
    long q = (long)(k - 4.0 * floor(k / 4.0));

    switch (q) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}

static double
sin_poly(double a)
{
    double s, c;

    sin_cos(a, &s, &c);
    return s;
}

/* atan(x) for 0 <= x <= 1: one step of atan(x) = pi / 6 + atan((x sqrt3 -
 * 1) / (x + sqrt3)) brings x below tan(pi / 12), where the series converges
 * fast. */
static double
atan_unit(double x)
{
    const double sqrt3 = 1.7320508075688772;
    double off = 0.0, x2, p = 0.0;

    if (x > 0.2679491924311227) {
        x = (x * sqrt3 - 1.0) / (x + sqrt3);
        off = PI / 6;
    }
    x2 = x * x;
    for (int k = 13; k >= 0; k--)
        p = p * x2 + ((k & 1) ? -1.0 : 1.0) / (2 * k + 1);
    return off + x * p;
}

static double
atan2_poly(double y, double x)
{
    double ax = fabs(x), ay = fabs(y), a;

    if (ax == 0.0 && ay == 0.0)
        return 0.0;
    a = ay <= ax ? atan_unit(ay / ax) : PI / 2 - atan_unit(ax / ay);
    if (x < 0.0)
        a = PI - a;
    return y < 0.0 ? -a : a;
}

static double
clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static double
smooth01(double t)
{
    t = clampd(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

static uint8_t
to8(double v)
{
    return (uint8_t)(v <= 0.0 ? 0 : v >= 255.0 ? 255 : (int)(v + 0.5));
}

/* Value noise: hashed lattice values in [0, 1), smoothly interpolated. */
static double
lattice(uint64_t seed, int64_t ix, int64_t iy)
{
    uint64_t h = mix64(seed ^ mix64((uint64_t)ix * 0x9e3779b97f4a7c15ull ^
                                    (uint64_t)iy));

    return (double)(h >> 11) * 0x1.0p-53;
}

static double
vnoise(uint64_t seed, double x, double y)
{
    double x0 = floor(x), y0 = floor(y);
    int64_t ix = (int64_t)x0, iy = (int64_t)y0;
    double fx = x - x0, fy = y - y0;
    double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
    double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);

    fx = fx * fx * (3.0 - 2.0 * fx);
    fy = fy * fy * (3.0 - 2.0 * fy);
    return (a + (b - a) * fx) * (1.0 - fy) + (c + (d - c) * fx) * fy;
}

/* Two or three octaves, in [0, 1). */
static double
fbm(uint64_t seed, double x, double y, int octaves)
{
    double sum = 0.0, amp = 1.0, norm = 0.0;

    for (int o = 0; o < octaves; o++) {
        sum += amp * vnoise(seed + (uint64_t)o, x, y);
        norm += amp;
        amp *= 0.5;
        x = x * 2.03 + 17.1;
        y = y * 2.03 + 5.3;
    }
    return sum / norm;
}

/* Per world pixel grain in [-1, 1). */
static double
grain(uint64_t seed, int x, int y)
{
    uint64_t h = mix64(seed ^ ((uint64_t)(uint32_t)x << 32 | (uint32_t)y));

    return (double)(h >> 11) * 0x1.0p-52 - 1.0;
}

/* ---------------------------------------------------------------------- */
/* Shapes                                                                   */

/* An oriented rounded rectangle: centre, unit axis (ux, uy) along its
 * length, half length and half width, corner radius. */
typedef struct {
    double cx, cy, ux, uy, hl, hw, r;
} obox;

static void
obox_local(const obox *b, double x, double y, double *u, double *v)
{
    double dx = x - b->cx, dy = y - b->cy;

    *u = dx * b->ux + dy * b->uy;
    *v = -dx * b->uy + dy * b->ux;
}

/* Signed distance (metres) from local coordinates: < 0 inside. */
static double
rbox_sdf(double u, double v, double hl, double hw, double r)
{
    double qx = fabs(u) - hl + r, qy = fabs(v) - hw + r;
    double ox = qx > 0.0 ? qx : 0.0, oy = qy > 0.0 ? qy : 0.0;
    double in = qx > qy ? qx : qy;

    return sqrt(ox * ox + oy * oy) + (in < 0.0 ? in : 0.0) - r;
}

/* Axis-aligned bounds of an obox, metres. */
static void
obox_bounds(const obox *b, double *x0, double *y0, double *x1, double *y1)
{
    double ex = fabs(b->ux) * b->hl + fabs(b->uy) * b->hw;
    double ey = fabs(b->uy) * b->hl + fabs(b->ux) * b->hw;

    *x0 = b->cx - ex;
    *x1 = b->cx + ex;
    *y0 = b->cy - ey;
    *y1 = b->cy + ey;
}

/* A convex polygon as the half-planes of its edges. */
typedef struct {
    int n;
    double nx[8], ny[8], c[8];
} hull;

/* The convex hull of up to 8 points (monotone chain). */
static void
hull_of(const double *px, const double *py, int n, hull *h)
{
    int idx[8], out[17], m = 0;
    double gx = 0.0, gy = 0.0;

    for (int i = 0; i < n; i++)
        idx[i] = i;
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && (px[idx[j]] < px[idx[j - 1]] ||
                                  (px[idx[j]] == px[idx[j - 1]] &&
                                   py[idx[j]] < py[idx[j - 1]])); j--) {
            int t = idx[j];

            idx[j] = idx[j - 1];
            idx[j - 1] = t;
        }
    for (int pass = 0; pass < 2; pass++) {
        int base = m;

        for (int k = 0; k < n; k++) {
            int i = idx[pass == 0 ? k : n - 1 - k];

            while (m - base >= 2) {
                int a = out[m - 2], b = out[m - 1];
                double cr = (px[b] - px[a]) * (py[i] - py[a]) -
                            (py[b] - py[a]) * (px[i] - px[a]);

                if (cr > 1e-12)
                    break;
                m--;
            }
            out[m++] = i;
        }
        m--;   /* the last point starts the other chain */
    }
    for (int i = 0; i < m; i++) {
        gx += px[out[i]] / m;
        gy += py[out[i]] / m;
    }
    h->n = 0;
    for (int i = 0; i < m; i++) {
        int a = out[i], b = out[(i + 1) % m];
        double ex = px[b] - px[a], ey = py[b] - py[a];
        double len = sqrt(ex * ex + ey * ey), nx, ny;

        if (len < 1e-9 || h->n == 8)
            continue;
        nx = ey / len;
        ny = -ex / len;
        if (nx * (gx - px[a]) + ny * (gy - py[a]) > 0.0) {
            nx = -nx;
            ny = -ny;
        }
        h->nx[h->n] = nx;
        h->ny[h->n] = ny;
        h->c[h->n] = nx * px[a] + ny * py[a];
        h->n++;
    }
}

/* Distance outside (> 0) or inside (< 0) the polygon, exact along the
 * edges and a little short of it off the corners. */
static double
hull_sdf(const hull *h, double x, double y)
{
    double d = -1e300;

    for (int i = 0; i < h->n; i++) {
        double e = h->nx[i] * x + h->ny[i] * y - h->c[i];

        d = e > d ? e : d;
    }
    return d;
}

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

static void
path_add_line(path *p, double x0, double y0, double x1, double y1)
{
    double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
    seg *g;

    if (len < 1e-9)
        return;
    g = &p->seg[p->nseg++];
    memset(g, 0, sizeof *g);
    g->type = SEG_LINE;
    g->s0 = p->len;
    g->len = len;
    g->x0 = x0;
    g->y0 = y0;
    g->dx = dx / len;
    g->dy = dy / len;
    p->len += len;
}

/* An arc from (x0, y0) about (cx, cy) sweeping angle (radians, > 0) to the
 * right (sign +1) or left (-1). */
static void
path_add_arc(path *p, double x0, double y0, double cx, double cy,
             double sweep, double sign)
{
    seg *g = &p->seg[p->nseg++];
    double rx = x0 - cx, ry = y0 - cy, r = sqrt(rx * rx + ry * ry);

    memset(g, 0, sizeof *g);
    g->type = SEG_ARC;
    g->s0 = p->len;
    g->len = r * sweep;
    g->cx = cx;
    g->cy = cy;
    g->r = r;
    g->ex = rx / r;
    g->ey = ry / r;
    g->sign = sign;
    /* 2.2 m/s^2 of lateral acceleration. */
    g->vmax = sqrt(2.2 * r);
    p->len += g->len;
}

/* Position and unit heading at arclength s (clamped to the path). */
static void
path_pose(const path *p, double s, double *x, double *y, double *hx,
          double *hy)
{
    const seg *g = &p->seg[0];
    double t;

    for (int i = 0; i < p->nseg; i++) {
        g = &p->seg[i];
        if (s < g->s0 + g->len)
            break;
    }
    t = clampd(s - g->s0, -1e3, g->len + 1e3);
    if (g->type == SEG_LINE || t < 0.0 || t > g->len) {
        /* Beyond an arc's ends (only at the path's ends), straight on. */
        double bx, by, dx, dy;

        if (g->type == SEG_LINE) {
            bx = g->x0;
            by = g->y0;
            dx = g->dx;
            dy = g->dy;
        } else {
            double a = t < 0.0 ? 0.0 : g->len / g->r, sn, cs, ex, ey;

            sin_cos(g->sign * a, &sn, &cs);
            ex = g->ex * cs - g->ey * sn;
            ey = g->ex * sn + g->ey * cs;
            bx = g->cx + g->r * ex;
            by = g->cy + g->r * ey;
            dx = -g->sign * ey;
            dy = g->sign * ex;
            t = t < 0.0 ? t : t - g->len;
        }
        *x = bx + dx * t;
        *y = by + dy * t;
        *hx = dx;
        *hy = dy;
    } else {
        double sn, cs, ex, ey;

        sin_cos(g->sign * t / g->r, &sn, &cs);
        ex = g->ex * cs - g->ey * sn;
        ey = g->ex * sn + g->ey * cs;
        *x = g->cx + g->r * ex;
        *y = g->cy + g->r * ey;
        /* The tangent: the radial vector turned a quarter in the sense of
         * travel. */
        *hx = -g->sign * ey;
        *hy = g->sign * ex;
    }
}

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
/* Errors                                                                   */

static int fail(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int
fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;

    if (err != NULL && errlen > 0) {
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* ---------------------------------------------------------------------- */
/* Names                                                                    */

static const char *const scenario_names[] = { "traffic", "uturn", "single" };
static const char *const colour_names[] = { "saturated", "grey", "white",
                                            "black" };
static const char *const kind_names[] = { "car", "van", "bus", "truck" };
static const char *const palette_names[] = { "mixed", "saturated" };

const char *
scene_scenario_name(scene_scenario sc)
{
    return (unsigned)sc < SCENE_SCENARIO_COUNT ? scenario_names[sc] : NULL;
}

/* The index of name in names[0..n - 1], n if it is not there. */
static int
name_index(const char *const *names, int n, const char *name)
{
    int i;

    for (i = 0; name != NULL && i < n; i++)
        if (strcmp(name, names[i]) == 0)
            break;
    return name != NULL ? i : n;
}

scene_scenario
scene_scenario_from_name(const char *name)
{
    return (scene_scenario)name_index(scenario_names, SCENE_SCENARIO_COUNT,
                                      name);
}

const char *
scene_colour_name(scene_colour c)
{
    return (unsigned)c < SCENE_COLOUR_COUNT ? colour_names[c] : NULL;
}

const char *
scene_palette_name(scene_palette p)
{
    return (unsigned)p < SCENE_PALETTE_COUNT ? palette_names[p] : NULL;
}

scene_palette
scene_palette_from_name(const char *name)
{
    return (scene_palette)name_index(palette_names, SCENE_PALETTE_COUNT,
                                     name);
}

const char *
scene_kind_name(scene_kind k)
{
    return (unsigned)k < SCENE_KIND_COUNT ? kind_names[k] : NULL;
}

/* ---------------------------------------------------------------------- */
/* Configuration                                                            */

void
scene_config_init(scene_config *cfg, int width, int height)
{
    if (cfg == NULL)
        return;
    memset(cfg, 0, sizeof *cfg);
    cfg->width = width;
    cfg->height = height;
    cfg->frames = 300;
    cfg->fps = 30.0;
    cfg->seed = 1;
    cfg->scenario = SCENE_TRAFFIC;
    cfg->jitter = -1.0;
    cfg->drift = -1.0;
    cfg->rotation = 1.0;
    cfg->zoom = 0.03;
    cfg->occlusion = 0.0;
    cfg->template_size = 0;
    cfg->vehicle_scale = 1.0;
    cfg->noise = 2.0;
    cfg->lighting = 1.0;
    cfg->clutter = 1.0;
    cfg->traffic = 1.0;
}

static bool
in_range(double v, double lo, double hi)
{
    return v >= lo && v <= hi;   /* false for NaN */
}

static int
check_config(const scene_config *c, char *err, size_t errlen)
{
    int side = c->width < c->height ? c->width : c->height;

    if (c->width < 32 || c->width > 8192 || c->height < 32 ||
        c->height > 8192)
        return fail(err, errlen, "size %dx%d is outside 32..8192 a side",
                    c->width, c->height);
    if (c->frames < 1 || c->frames > 1000000)
        return fail(err, errlen, "frames %d is outside 1..1000000",
                    c->frames);
    if (!in_range(c->fps, 1.0, 1000.0))
        return fail(err, errlen, "fps %g is outside 1..1000", c->fps);
    if ((unsigned)c->scenario >= SCENE_SCENARIO_COUNT)
        return fail(err, errlen, "unknown scenario %d", (int)c->scenario);
    if ((unsigned)c->palette >= SCENE_PALETTE_COUNT)
        return fail(err, errlen, "unknown palette %d", (int)c->palette);
    if (!(c->jitter < 0.0 || in_range(c->jitter, 0.0, c->width)))
        return fail(err, errlen, "jitter %g is outside 0..%d pixels",
                    c->jitter, c->width);
    if (!(c->drift < 0.0 || in_range(c->drift, 0.0, c->width / 2.0)))
        return fail(err, errlen, "drift %g is outside 0..%g pixels",
                    c->drift, c->width / 2.0);
    if (!in_range(c->rotation, 0.0, 360.0))
        return fail(err, errlen, "rotation %g is outside 0..360 degrees a "
                    "second", c->rotation);
    if (!in_range(c->zoom, 0.0, 0.5))
        return fail(err, errlen, "zoom %g is outside 0..0.5", c->zoom);
    if (!in_range(c->occlusion, 0.0, 1.0))
        return fail(err, errlen, "occlusion %g is outside 0..1",
                    c->occlusion);
    if (c->template_size < 0 || c->template_size > side ||
        c->template_size > 255)
        return fail(err, errlen, "template size %d is outside 0..%d",
                    c->template_size, side < 255 ? side : 255);
    if (!in_range(c->vehicle_scale, 0.25, 8.0))
        return fail(err, errlen, "vehicle scale %g is outside 0.25..8",
                    c->vehicle_scale);
    if (!in_range(c->noise, 0.0, 64.0))
        return fail(err, errlen, "noise %g is outside 0..64", c->noise);
    if (!in_range(c->lighting, 0.0, 4.0))
        return fail(err, errlen, "lighting %g is outside 0..4",
                    c->lighting);
    if (!in_range(c->clutter, 0.0, 1.0))
        return fail(err, errlen, "clutter %g is outside 0..1", c->clutter);
    if (!in_range(c->traffic, 0.0, 3.0))
        return fail(err, errlen, "traffic %g is outside 0..3", c->traffic);
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Camera                                                                   */

/* Maps image pixels to world metres with camera c. */
static void
cam_image_to_world(const scene *s, const cam *c, double i, double j,
                   double *x, double *y)
{
    double sn, cs, k = s->ppm * c->zoom, di = i - s->ci, dj = j - s->cj;

    sin_cos(c->angle, &sn, &cs);
    *x = c->cx + (cs * di - sn * dj) / k;
    *y = c->cy + (sn * di + cs * dj) / k;
}

static void
cam_world_to_image(const scene *s, const cam *c, double x, double y,
                   double *i, double *j)
{
    double sn, cs, k = s->ppm * c->zoom, dx = x - c->cx, dy = y - c->cy;

    sin_cos(c->angle, &sn, &cs);
    *i = s->ci + k * (cs * dx + sn * dy);
    *j = s->cj + k * (-sn * dx + cs * dy);
}

/* The drone: hover drift (three slow sinusoids an axis), the shake (gusts
 * that move the image by exactly cfg.jitter in one frame, recovering with a
 * 0.45 s time constant, and vibration of at most a tenth of that), slow yaw
 * and zoom; and the global light.  All random numbers are drawn whatever
 * the amplitudes, so one setting changes nothing else. */
static void
make_cameras(scene *s)
{
    const scene_config *c = &s->cfg;
    double J = c->jitter, D = c->drift;
    double per[2][3], ph[2][3], amp[3] = { 0.55, 0.3, 0.15 };
    double yaw_amp, yaw_ph, zoom_ph, light_ph[4];
    double ox = 0.0, oy = 0.0, next_gust, tau = 0.45;
    double keep = 1.0 / (1.0 + 1.0 / (tau * c->fps));
    rng r;

    rng_init(&r, c->seed, STREAM_CAMERA);
    for (int a = 0; a < 2; a++)
        for (int k = 0; k < 3; k++) {
            per[a][k] = rng_range(&r, 7.0, 17.0);
            ph[a][k] = rng_range(&r, 0.0, 2.0 * PI);
        }
    /* Largest yaw rate = amplitude * 2 pi / 30 s. */
    yaw_amp = c->rotation * (PI / 180.0) * 30.0 / (2.0 * PI);
    yaw_ph = rng_range(&r, 0.0, 2.0 * PI);
    zoom_ph = rng_range(&r, 0.0, 2.0 * PI);
    for (int k = 0; k < 4; k++)
        light_ph[k] = rng_range(&r, 0.0, 2.0 * PI);
    next_gust = rng_range(&r, 0.5, 2.0);

    for (int f = 0; f < c->frames; f++) {
        cam *cm = &s->cams[f];
        double t = f / c->fps, ex = 0.0, ey = 0.0, sn, cs, k, L;
        double gdir = rng_range(&r, 0.0, 2.0 * PI);
        double vr = 0.1 * J * sqrt(rng_unit(&r));
        double vdir = rng_range(&r, 0.0, 2.0 * PI);

        if (f > 0 && t >= next_gust) {
            sin_cos(gdir, &sn, &cs);
            ox += J * cs;
            oy += J * sn;
            next_gust += rng_range(&r, 1.5, 4.0);
        } else if (f > 0) {
            double stx, sty, m;

            sin_cos(vdir, &sn, &cs);
            stx = ox * (keep - 1.0) + vr * cs;
            sty = oy * (keep - 1.0) + vr * sn;
            m = sqrt(stx * stx + sty * sty);
            if (m > 0.9 * J && m > 0.0) {
                stx *= 0.9 * J / m;
                sty *= 0.9 * J / m;
            }
            ox += stx;
            oy += sty;
        }
        for (int a = 0; a < 3; a++) {
            ex += D * amp[a] * sin_poly(2.0 * PI * t / per[0][a] + ph[0][a]);
            ey += D * amp[a] * sin_poly(2.0 * PI * t / per[1][a] + ph[1][a]);
        }
        ex += ox;
        ey += oy;
        cm->angle = yaw_amp * sin_poly(2.0 * PI * t / 30.0 + yaw_ph);
        cm->zoom = 1.0 + c->zoom * sin_poly(2.0 * PI * t / 20.0 + zoom_ph);
        /* The world appears shifted by (ex, ey) in the image: the point at
         * the image centre is the hover point less that, in metres. */
        k = s->ppm * cm->zoom;
        sin_cos(cm->angle, &sn, &cs);
        cm->cx = s->home_x - (cs * ex - sn * ey) / k;
        cm->cy = s->home_y - (sn * ex + cs * ey) / k;
        L = c->lighting;
        cm->gain[0] = cm->gain[1] = cm->gain[2] =
            1.0 + L * (0.05 * sin_poly(2.0 * PI * t / 23.0 + light_ph[0]) +
                       0.025 * sin_poly(2.0 * PI * t / 9.7 + light_ph[1]));
        /* Colour balance drifts too (white balance of a cheap camera). */
        cm->gain[0] *= 1.0 + L * 0.02 * sin_poly(2.0 * PI * t / 31.0 +
                                                light_ph[2]);
        cm->gain[2] *= 1.0 - L * 0.02 * sin_poly(2.0 * PI * t / 31.0 +
                                                light_ph[2]);
        cm->gain[1] *= 1.0 + L * 0.01 * sin_poly(2.0 * PI * t / 13.0 +
                                                light_ph[3]);
    }
}

/* ---------------------------------------------------------------------- */
/* Road network construction                                                */

static void
entry_lane(const scene *s, int e, lane *l)
{
    double D = s->spawn_ew, Dn = s->spawn_ns;

    switch (e) {
    case L_E0: *l = (lane){ D, -LANE_IN, -1, 0, D - STOP_EW }; break;
    case L_E1: *l = (lane){ D, -LANE_OUT, -1, 0, D - STOP_EW }; break;
    case L_W0: *l = (lane){ -D, LANE_IN, 1, 0, D - STOP_EW }; break;
    case L_W1: *l = (lane){ -D, LANE_OUT, 1, 0, D - STOP_EW }; break;
    case L_N0: *l = (lane){ -LANE_IN, -Dn, 0, 1, Dn - STOP_NS }; break;
    default: *l = (lane){ LANE_IN, Dn, 0, -1, Dn - STOP_NS }; break;
    }
}

static void
exit_lane(const scene *s, int x, lane *l)
{
    double D = s->spawn_ew, Dn = s->spawn_ns;

    switch (x) {
    case X_E0: *l = (lane){ STOP_EW, LANE_IN, 1, 0, D - STOP_EW }; break;
    case X_E1: *l = (lane){ STOP_EW, LANE_OUT, 1, 0, D - STOP_EW }; break;
    case X_W0: *l = (lane){ -STOP_EW, -LANE_IN, -1, 0, D - STOP_EW }; break;
    case X_W1: *l = (lane){ -STOP_EW, -LANE_OUT, -1, 0, D - STOP_EW };
        break;
    case X_N0: *l = (lane){ LANE_IN, -STOP_NS, 0, -1, Dn - STOP_NS }; break;
    default: *l = (lane){ -LANE_IN, STOP_NS, 0, 1, Dn - STOP_NS }; break;
    }
}

/* Adds the path entry -> exit with the given movement.  Turns are fillets of
 * radius r between the two lane lines; u-turns a half circle of centre
 * (ux, uy). */
static int
add_path(scene *s, int e, int x, int move, double r, double ux, double uy)
{
    path *p = &s->paths[s->npaths];
    lane le, lx;
    double sx, sy;

    memset(p, 0, sizeof *p);
    entry_lane(s, e, &le);
    exit_lane(s, x, &lx);
    p->entry = e;
    p->exit = x;
    p->move = move;
    p->group = (e == L_N0 || e == L_S0) ? 1 : 0;
    p->high = move == MOVE_THROUGH || move == MOVE_RIGHT;
    sx = le.x + le.dx * le.len;
    sy = le.y + le.dy * le.len;
    path_add_line(p, le.x, le.y, sx, sy);
    p->s_stop = p->len;
    p->piece[0] = e;
    p->piece_s[0] = 0.0;
    p->piece[1] = N_ENTRY + N_EXIT + s->npaths;
    p->piece_s[1] = p->len;
    if (move == MOVE_THROUGH) {
        path_add_line(p, sx, sy, lx.x, lx.y);
        p->s_key = p->s_stop + fabs((le.dx != 0.0 ? sx : sy));
    } else if (move == MOVE_UTURN) {
        /* Straight on to abreast of the circle's centre, then half a turn
         * to the left. */
        double tx = le.dx != 0.0 ? ux : le.x, ty = le.dx != 0.0 ? le.y : uy;
        double rad = fabs(le.dx != 0.0 ? le.y - uy : le.x - ux);

        path_add_line(p, sx, sy, tx, ty);
        path_add_arc(p, tx, ty, ux, uy, PI, -1.0);
        p->s_key = p->len - PI * rad / 2.0;
        path_add_line(p, 2.0 * ux - tx, 2.0 * uy - ty, lx.x, lx.y);
    } else {
        /* The corner where the two lane lines meet. */
        double cxr = le.dx != 0.0 ? lx.x : le.x;
        double cyr = le.dx != 0.0 ? le.y : lx.y;
        double t0x = cxr - r * le.dx, t0y = cyr - r * le.dy;
        double t1x = cxr + r * lx.dx, t1y = cyr + r * lx.dy;
        double sign = le.dx * lx.dy - le.dy * lx.dx > 0.0 ? 1.0 : -1.0;

        path_add_line(p, sx, sy, t0x, t0y);
        path_add_arc(p, t0x, t0y, t0x + r * lx.dx, t0y + r * lx.dy,
                     PI / 2.0, sign);
        p->s_key = p->len - r * PI / 4.0;
        path_add_line(p, t1x, t1y, lx.x, lx.y);
    }
    p->piece[2] = N_ENTRY + x;
    p->piece_s[2] = p->len;
    path_add_line(p, lx.x, lx.y, lx.x + lx.dx * lx.len,
                  lx.y + lx.dy * lx.len);
    return s->npaths++;
}

static void
build_paths(scene *s)
{
    s->npaths = 0;
    add_path(s, L_E0, X_W0, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_E0, X_S0, MOVE_LEFT, 9.0, 0, 0);
    add_path(s, L_E0, X_E1, MOVE_UTURN, 0, 1.0, (LANE_OUT - LANE_IN) / 2);
    add_path(s, L_E1, X_W1, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_E1, X_N0, MOVE_RIGHT, 5.0, 0, 0);
    add_path(s, L_W0, X_E0, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_W0, X_N0, MOVE_LEFT, 9.0, 0, 0);
    add_path(s, L_W0, X_W1, MOVE_UTURN, 0, -1.0, -(LANE_OUT - LANE_IN) / 2);
    add_path(s, L_W1, X_E1, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_W1, X_S0, MOVE_RIGHT, 5.0, 0, 0);
    add_path(s, L_N0, X_S0, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_N0, X_E0, MOVE_LEFT, 9.0, 0, 0);
    add_path(s, L_N0, X_W1, MOVE_RIGHT, 5.0, 0, 0);
    add_path(s, L_S0, X_N0, MOVE_THROUGH, 0, 0, 0);
    add_path(s, L_S0, X_W0, MOVE_LEFT, 9.0, 0, 0);
    add_path(s, L_S0, X_E1, MOVE_RIGHT, 5.0, 0, 0);

    /* Two connections conflict when their lanes come within 2.8 m of each
     * other inside the intersection (vehicles about 2 m wide), unless they
     * come from the same lane (then the following law keeps them apart). */
    for (int a = 0; a < s->npaths; a++)
        for (int b = 0; b < s->npaths; b++) {
            const path *pa = &s->paths[a], *pb = &s->paths[b];
            bool c = false;

            if (a == b || pa->entry == pb->entry) {
                s->conflict[a][b] = false;
                continue;
            }
            for (double sa = pa->s_stop; !c && sa <= pa->piece_s[2] + 1.0;
                 sa += 0.25) {
                double xa, ya, hx, hy;

                path_pose(pa, sa, &xa, &ya, &hx, &hy);
                for (double sb = pb->s_stop; sb <= pb->piece_s[2] + 1.0;
                     sb += 0.25) {
                    double xb, yb;

                    path_pose(pb, sb, &xb, &yb, &hx, &hy);
                    if ((xa - xb) * (xa - xb) + (ya - yb) * (ya - yb) <
                        2.8 * 2.8) {
                        c = true;
                        break;
                    }
                }
            }
            s->conflict[a][b] = c;
        }
}

static int
find_path(const scene *s, int entry, int move)
{
    for (int i = 0; i < s->npaths; i++)
        if (s->paths[i].entry == entry && s->paths[i].move == move)
            return i;
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Traffic                                                                  */

/* Signal plan, from the start of the east-west green: through and right
 * turns green for 12 s and yellow for 2.5 s; left turns and u-turns green
 * with them (yielding to oncoming traffic) and then alone for 4.5 s more,
 * yellow 2 s; all red 1.5 s; then the same for north-south (8 s, 2.5 s,
 * 5.5 s more, 2 s), all red 1.5 s: a 39.5 s cycle. */
enum { SIG_GREEN, SIG_YELLOW, SIG_RED };
#define CYCLE 39.5

static int
signal_state(const scene *s, const path *p, double t)
{
    double u = t - s->signal_offset;

    u -= CYCLE * floor(u / CYCLE);
    if (p->group == 1)
        u -= 22.5;
    if (u < 0.0)
        return SIG_RED;
    if (p->high)
        return u < 12.0 - 4.0 * p->group ? SIG_GREEN :
            u < 14.5 - 4.0 * p->group ? SIG_YELLOW : SIG_RED;
    return u < 19.0 - 5.5 * p->group ? SIG_GREEN :
        u < 21.0 - 5.5 * p->group ? SIG_YELLOW : SIG_RED;
}

static const double paint_sat[][3] = {
    { 175, 28, 30 }, { 28, 58, 150 }, { 70, 125, 195 }, { 225, 185, 35 },
    { 35, 120, 60 }, { 215, 100, 25 }, { 120, 20, 30 }, { 20, 110, 120 },
};
static const double paint_grey[][3] = {
    { 118, 120, 124 }, { 140, 142, 146 }, { 165, 168, 172 }, { 96, 98, 102 },
};
static const double paint_white[][3] = {
    { 232, 232, 228 }, { 220, 222, 224 }, { 238, 236, 230 },
};
static const double paint_black[][3] = {
    { 22, 22, 25 }, { 35, 36, 40 }, { 30, 28, 28 },
};

static void
pick_paint(rng *r, scene_colour cls, double out[3])
{
    const double *p;

    switch (cls) {
    case SCENE_SATURATED:
        p = paint_sat[rng_below(r, (int)(sizeof paint_sat /
                                         sizeof paint_sat[0]))];
        break;
    case SCENE_GREY:
        p = paint_grey[rng_below(r, (int)(sizeof paint_grey /
                                          sizeof paint_grey[0]))];
        break;
    case SCENE_WHITE:
        p = paint_white[rng_below(r, (int)(sizeof paint_white /
                                           sizeof paint_white[0]))];
        break;
    default:
        p = paint_black[rng_below(r, (int)(sizeof paint_black /
                                           sizeof paint_black[0]))];
        break;
    }
    memcpy(out, p, 3 * sizeof *out);
}

static scene_colour
pick_class(rng *r)
{
    double u = rng_unit(r);

    return u < 0.40 ? SCENE_SATURATED : u < 0.62 ? SCENE_GREY :
        u < 0.84 ? SCENE_WHITE : SCENE_BLACK;
}

/* A new vehicle's look and driver, from its own stream. */
static void
make_vehicle(const scene *s, vehicle *v, int serial, int entry)
{
    rng r;
    double u;
    bool main_road = entry != L_N0 && entry != L_S0;

    memset(v, 0, sizeof *v);
    rng_init(&r, hash2(s->cfg.seed, (uint64_t)serial), STREAM_VEHICLE);
    v->serial = serial;
    u = rng_unit(&r);
    if (main_road)
        v->kind = u < 0.84 ? SCENE_CAR : u < 0.92 ? SCENE_VAN :
            u < 0.96 ? SCENE_BUS : SCENE_TRUCK;
    else
        v->kind = u < 0.9 ? SCENE_CAR : SCENE_VAN;
    v->colour = pick_class(&r);
    switch (v->kind) {
    case SCENE_CAR:
        v->len = rng_range(&r, 3.9, 4.9);
        v->wid = rng_range(&r, 1.75, 1.95);
        v->height = 1.45;
        break;
    case SCENE_VAN:
        v->len = rng_range(&r, 5.0, 5.6);
        v->wid = 2.0;
        v->height = 2.1;
        break;
    case SCENE_BUS:
        v->len = 12.0;
        v->wid = 2.55;
        v->height = 3.1;
        /* City buses: white, yellow or red. */
        u = rng_unit(&r);
        v->colour = u < 0.5 ? SCENE_WHITE : SCENE_SATURATED;
        break;
    default:
        v->len = rng_range(&r, 8.5, 10.0);
        v->wid = 2.5;
        v->height = 3.4;
        u = rng_unit(&r);
        v->colour = u < 0.6 ? SCENE_WHITE : u < 0.8 ? SCENE_GREY :
            SCENE_SATURATED;
        break;
    }
    pick_paint(&r, v->colour, v->paint);
    if (v->kind == SCENE_BUS && v->colour == SCENE_SATURATED) {
        static const double bus[2][3] = { { 225, 185, 35 }, { 175, 28, 30 } };

        memcpy(v->paint, bus[rng_below(&r, 2)], sizeof v->paint);
    }
    /* Truck cabs have their own colour. */
    pick_paint(&r, pick_class(&r), v->paint2);
    v->style = (unsigned)(rng_next(&r) & 7u);
    /* Drivers: a fifth follow closely. */
    v->v0 = v->kind == SCENE_CAR || v->kind == SCENE_VAN ?
        rng_range(&r, 11.0, 14.0) : rng_range(&r, 9.5, 11.5);
    if (rng_chance(&r, 0.2)) {
        v->T = rng_range(&r, 0.55, 0.8);
        v->s0 = rng_range(&r, 1.0, 1.5);
    } else {
        v->T = rng_range(&r, 1.0, 1.6);
        v->s0 = rng_range(&r, 1.6, 2.5);
    }
    v->a = v->kind == SCENE_CAR ? rng_range(&r, 1.4, 2.3) :
        rng_range(&r, 0.9, 1.3);
    v->b = rng_range(&r, 2.0, 3.0);
    /* The saturated palette repaints, from a stream of its own, so that
     * every draw above (and the traffic) stays as in the mixed one. */
    if (s->cfg.palette == SCENE_PALETTE_SATURATED) {
        rng_init(&r, hash2(s->cfg.seed, (uint64_t)serial), STREAM_PALETTE);
        if (v->colour != SCENE_SATURATED) {
            v->colour = SCENE_SATURATED;
            pick_paint(&r, SCENE_SATURATED, v->paint);
        }
        pick_paint(&r, SCENE_SATURATED, v->paint2);
    }
}

/* The target: a red sedan with a calm driver. */
static void
make_target(vehicle *v)
{
    static const double red[3] = { 175, 28, 30 };

    memset(v, 0, sizeof *v);
    v->target = true;
    v->kind = SCENE_CAR;
    v->colour = SCENE_SATURATED;
    memcpy(v->paint, red, sizeof v->paint);
    memcpy(v->paint2, red, sizeof v->paint2);
    v->len = 4.5;
    v->wid = 1.85;
    v->height = 1.45;
    v->style = 0;
    v->v0 = 12.0;
    v->T = 1.2;
    v->s0 = 2.0;
    v->a = 1.8;
    v->b = 2.5;
}

/* The speed a driver wants at arclength s: its own, or less ahead of and on
 * a curve (braking at 1.8 m/s^2 to the curve's comfortable speed). */
static double
desired_speed(const path *p, const vehicle *v)
{
    double vd = v->v0;

    for (int i = 0; i < p->nseg; i++) {
        const seg *g = &p->seg[i];
        double lim;

        if (g->type != SEG_ARC || g->s0 + g->len < v->s - v->len / 2)
            continue;
        if (v->s + v->len / 2 >= g->s0)
            lim = g->vmax;
        else
            lim = sqrt(g->vmax * g->vmax +
                       2.0 * 1.8 * (g->s0 - v->s - v->len / 2));
        if (lim < vd)
            vd = lim;
    }
    return vd;
}

/* Which piece (0 entry, 1 connection, 2 exit) the centre is on. */
static int
piece_of(const path *p, double s)
{
    return s < p->piece_s[1] ? 0 : s < p->piece_s[2] ? 1 : 2;
}

/* True while v holds (or has claimed) its connection through the
 * intersection: from its commitment until its rear has left it. */
static bool
occupies(const scene *s, const vehicle *v)
{
    const path *p = &s->paths[v->path];

    return v->committed && v->s - v->len / 2 < p->piece_s[2];
}

/* May v cross its stop line now?  The light, then no conflicting vehicle
 * in the intersection, then (for left turns and u-turns) no conflicting
 * through or right-turning vehicle close to its own stop line. */
static bool
may_go(const scene *s, const traffic *tr, const vehicle *v, double t)
{
    const path *p = &s->paths[v->path];
    int sig = signal_state(s, p, t);
    double front = v->s + v->len / 2, gap = p->s_stop - front;

    if (sig == SIG_RED)
        return false;
    if (sig == SIG_YELLOW && gap > v->v * v->v / (2.0 * 3.0) + 0.5)
        return false;
    for (int j = 0; j < tr->nv; j++) {
        const vehicle *o = &tr->v[j];
        const path *po;

        if (!o->active || o == v || !s->conflict[v->path][o->path])
            continue;
        if (occupies(s, o))
            return false;
        po = &s->paths[o->path];
        if (!p->high && po->high && !o->committed &&
            signal_state(s, po, t) != SIG_RED) {
            double og = po->s_stop - (o->s + o->len / 2);

            if (og > -1.0 && og < 5.0 + 4.0 * o->v && o->v > 0.5)
                return false;
        }
    }
    return true;
}

/* The gap (bumper to bumper, metres) to whatever v must follow, and that
 * thing's speed: the vehicles ahead on the pieces of its path, any vehicle
 * in a narrow corridor ahead, and the stop line when it may not go. */
static void
find_leader(const scene *s, const traffic *tr, const vehicle *v, double t,
            double *gap, double *lead_v)
{
    const path *p = &s->paths[v->path];
    int k = piece_of(p, v->s);
    double best = 1e9, bv = 0.0;

    for (int j = 0; j < tr->nv; j++) {
        const vehicle *o = &tr->v[j];
        const path *po;
        int ko;
        bool on_path = false;

        if (!o->active || o == v)
            continue;
        if (fabs(o->x - v->x) > 90.0 || fabs(o->y - v->y) > 90.0)
            continue;
        po = &s->paths[o->path];
        ko = piece_of(po, o->s);
        for (int m = k; m < 3; m++) {
            if (p->piece[m] == po->piece[ko]) {
                double d = p->piece_s[m] + (o->s - po->piece_s[ko]) - v->s;

                on_path = true;
                if (d > 0.0) {
                    double g = d - (v->len + o->len) / 2;

                    if (g < best) {
                        best = g;
                        bv = o->v;
                    }
                }
                break;
            }
        }
        if (!on_path) {
            double dx = o->x - v->x, dy = o->y - v->y;
            double along = dx * v->hx + dy * v->hy;
            double lat = fabs(-dx * v->hy + dy * v->hx);
            double dot = v->hx * o->hx + v->hy * o->hy;
            /* The other's extent along my heading. */
            double ext = (fabs(dot) * o->len + (1.0 - fabs(dot)) * o->wid) /
                         2;

            /* Two vehicles that each see the other ahead (crossing
             * paths): the one that came first goes first. */
            double back = -dx * o->hx - dy * o->hy;
            double blat = fabs(dx * o->hy - dy * o->hx);
            bool mutual = back > 0.0 && back < 30.0 &&
                          blat < (v->wid + o->wid) / 2 + 0.5;

            if (along > 0.0 && along < 30.0 &&
                lat < (v->wid + o->wid) / 2 + 0.5 && dot > -0.3 &&
                !(mutual && v->serial < o->serial)) {
                double g = along - v->len / 2 - ext;

                if (g < best) {
                    best = g;
                    bv = dot > 0.0 ? o->v * dot : 0.0;
                }
            }
        }
    }
    /* Drivers heed the light from 80 m. */
    if (!v->committed && v->s + v->len / 2 <= p->s_stop + 0.5 &&
        v->s + v->len / 2 > p->s_stop - 80.0 && !may_go(s, tr, v, t)) {
        double g = p->s_stop - (v->s + v->len / 2) + v->s0;

        if (g < best) {
            best = g;
            bv = 0.0;
        }
    }
    *gap = best;
    *lead_v = bv;
}

static void
update_pose(const scene *s, vehicle *v)
{
    path_pose(&s->paths[v->path], v->s, &v->x, &v->y, &v->hx, &v->hy);
}

static double
idm_acc(const vehicle *v, double vd, double gap, double lead_v)
{
    double x = v->v / vd, acc = v->a * (1.0 - x * x * x * x);

    if (gap < 1e8) {
        double ss = v->v * v->T + v->v * (v->v - lead_v) /
                    (2.0 * sqrt(v->a * v->b));
        double g = gap > 0.05 ? gap : 0.05;

        ss = v->s0 + (ss > 0.0 ? ss : 0.0);
        acc -= v->a * (ss / g) * (ss / g);
    }
    return acc < -9.0 ? -9.0 : acc;
}

/* Spawns onto entry lane e if its start is clear; false if not. */
static bool
spawn(scene *s, traffic *tr, vehicle *proto, int pathi)
{
    const path *p = &s->paths[pathi];
    double rear_min = 1e9, lead_v = proto->v0;
    int slot = -1;

    for (int j = 0; j < tr->nv; j++) {
        const vehicle *o = &tr->v[j];

        if (!o->active) {
            if (slot < 0)
                slot = j;
            continue;
        }
        if (s->paths[o->path].piece[0] == p->piece[0] &&
            o->s - o->len / 2 < rear_min) {
            rear_min = o->s - o->len / 2;
            lead_v = o->v;
        }
    }
    if (rear_min < proto->len + proto->s0 + 1.0)
        return false;
    if (slot < 0) {
        if (tr->nv == MAX_VEH)
            return false;
        slot = tr->nv++;
    }
    proto->active = true;
    proto->path = pathi;
    proto->s = proto->len / 2;
    /* Enter no faster than the vehicle ahead allows. */
    proto->v = proto->v0 < lead_v + 2.0 ? proto->v0 : lead_v + 2.0;
    if (rear_min < 1e8 && rear_min < proto->len + proto->v * proto->T + 8.0)
        proto->v = lead_v;
    tr->v[slot] = *proto;
    update_pose(s, &tr->v[slot]);
    return true;
}

/* Mean headways per entry lane (s) at traffic 1. */
static void
base_headways(const scene *s, double out[N_ENTRY])
{
    for (int e = 0; e < N_ENTRY; e++)
        out[e] = 0.0;
    switch (s->cfg.scenario) {
    case SCENE_TRAFFIC:
        out[L_E0] = out[L_E1] = out[L_W0] = out[L_W1] = 8.0;
        out[L_N0] = out[L_S0] = 10.0;
        break;
    case SCENE_UTURN:
        /* Nothing that crosses the u-turn: the other direction's outer lane
         * and the side road (held by the light meanwhile). */
        out[L_E1] = 9.0;
        out[L_N0] = out[L_S0] = 12.0;
        break;
    default:
        break;
    }
}

static int
pick_move(rng *r, int entry, scene_kind kind)
{
    double u = rng_unit(r);

    if (kind == SCENE_BUS || kind == SCENE_TRUCK)
        return MOVE_THROUGH;
    switch (entry) {
    case L_E0: case L_W0:
        return u < 0.72 ? MOVE_THROUGH : u < 0.95 ? MOVE_LEFT : MOVE_UTURN;
    case L_E1: case L_W1:
        return u < 0.65 ? MOVE_THROUGH : MOVE_RIGHT;
    default:
        return u < 0.5 ? MOVE_THROUGH : u < 0.75 ? MOVE_LEFT : MOVE_RIGHT;
    }
}

static void
traffic_reset(scene *s, traffic *tr)
{
    double hw[N_ENTRY];

    memset(tr, 0, sizeof *tr);
    base_headways(s, hw);
    for (int e = 0; e < N_ENTRY; e++) {
        arrivals *a = &tr->arr[e];

        rng_init(&a->r, hash2(s->cfg.seed, (uint64_t)e), STREAM_TRAFFIC);
        a->mean = s->cfg.traffic > 0.0 && hw[e] > 0.0 ?
            hw[e] / s->cfg.traffic : 0.0;
        a->next = a->mean > 0.0 ? rng_range(&a->r, 0.0, a->mean) : 1e300;
    }
    tr->serial = 0;
}

/* One simulation step. */
static void
traffic_step(scene *s, traffic *tr)
{
    double t = (double)tr->step * s->dt, dt = s->dt;
    double tt = (double)s->target_step * s->dt;
    int target_entry = s->paths[s->target_path].entry;

    /* Arrivals: the target at its step; others by lane, none on the
     * target's lane for 35 s before it (so nothing holds it up) and the
     * next one right behind it. */
    if (!tr->target_done && tr->step >= s->target_step) {
        vehicle v;

        make_target(&v);
        if (spawn(s, tr, &v, s->target_path))
            tr->target_done = true;
    }
    for (int e = 0; e < N_ENTRY; e++) {
        arrivals *a = &tr->arr[e];

        if (t < a->next)
            continue;
        if (e == target_entry && !tr->target_done && t > tt - 35.0) {
            a->next = tt + 1.2;
            continue;
        }
        {
            vehicle v;
            int move, pi;
            rng mr;
            bool forced;

            make_vehicle(s, &v, tr->serial + 1, e);
            rng_init(&mr, hash2(s->cfg.seed, (uint64_t)tr->serial + 1),
                     STREAM_TRAFFIC + 100);
            move = pick_move(&mr, e, v.kind);
            /* The traffic scenario shows one u-turn for sure: the first car
             * from the east on the inner lane from 12 s before the target
             * enters. */
            forced = s->uturn_path >= 0 && !tr->uturn_forced && e == L_E0 &&
                     t > tt - 12.0 && v.kind == SCENE_CAR;

            if (forced)
                move = MOVE_UTURN;
            else if (move == MOVE_UTURN && s->cfg.scenario != SCENE_TRAFFIC)
                move = MOVE_THROUGH;
            pi = find_path(s, e, move);
            if (spawn(s, tr, &v, pi)) {
                tr->uturn_forced |= forced;
                tr->serial++;
                a->next = t + 1.2 + (a->mean - 1.2) *
                    (rng_unit(&a->r) + rng_unit(&a->r));
            }
        }
    }

    /* Accelerations from the present state, then the move: the order of
     * the vehicles does not matter.  Commitments are made in order. */
    for (int i = 0; i < tr->nv; i++) {
        vehicle *v = &tr->v[i];
        const path *p;
        double gap, lv;

        if (!v->active)
            continue;
        p = &s->paths[v->path];
        if (!v->committed) {
            double g = p->s_stop - (v->s + v->len / 2);

            if (g < v->v * v->v / (2.0 * 3.0) + 1.0 && g > -2.0 &&
                may_go(s, tr, v, t))
                v->committed = true;
            else if (g <= -2.0)
                v->committed = true;
        }
        find_leader(s, tr, v, t, &gap, &lv);
        v->acc = idm_acc(v, desired_speed(p, v), gap, lv);
    }
    for (int i = 0; i < tr->nv; i++) {
        vehicle *v = &tr->v[i];
        double nv;

        if (!v->active)
            continue;
        nv = v->v + v->acc * dt;
        v->v = nv > 0.0 ? nv : 0.0;
        v->s += v->v * dt;
        if (v->s > s->paths[v->path].len - v->len / 2) {
            v->active = false;
            continue;
        }
        update_pose(s, v);
    }
    while (tr->nv > 0 && !tr->v[tr->nv - 1].active)
        tr->nv--;
    tr->step++;
}

/* Steps of free driving from the entry for the target to reach its key
 * point (no leader, no light). */
static int64_t
free_steps_to_key(const scene *s, int pathi)
{
    vehicle v;
    const path *p = &s->paths[pathi];
    int64_t n = 0;

    make_target(&v);
    v.path = pathi;
    v.s = v.len / 2;
    v.v = v.v0;
    while (v.s < p->s_key && n < 100000000) {
        double nv = v.v + idm_acc(&v, desired_speed(p, &v), 1e9, 0) * s->dt;

        v.v = nv > 0.0 ? nv : 0.0;
        v.s += v.v * s->dt;
        n++;
    }
    return n;
}

/* ---------------------------------------------------------------------- */
/* Truth geometry                                                           */

static double
corner_radius(const vehicle *v)
{
    return v->kind == SCENE_CAR || v->kind == SCENE_VAN ? 0.35 : 0.25;
}

/* The body's box in the image (unclipped) and its centre. */
static void
body_image_box(const scene *s, const cam *c, const vehicle *v, double *l,
               double *t, double *r, double *b, double *cx, double *cy)
{
    double rc = corner_radius(v);
    double hl = v->len / 2 - rc, hw = v->wid / 2 - rc;
    double k = s->ppm * c->zoom, rr = rc * k;

    cam_world_to_image(s, c, v->x, v->y, cx, cy);
    *l = *t = 1e300;
    *r = *b = -1e300;
    for (int q = 0; q < 4; q++) {
        double su = (q & 1) ? 1.0 : -1.0, sv = (q & 2) ? 1.0 : -1.0;
        double x = v->x + su * hl * v->hx - sv * hw * v->hy;
        double y = v->y + su * hl * v->hy + sv * hw * v->hx;
        double i, j;

        cam_world_to_image(s, c, x, y, &i, &j);
        *l = i < *l ? i : *l;
        *r = i > *r ? i : *r;
        *t = j < *t ? j : *t;
        *b = j > *b ? j : *b;
    }
    *l -= rr;
    *t -= rr;
    *r += rr;
    *b += rr;
}

static bool
box_in_view(const scene *s, double l, double t, double r, double b)
{
    return r > -0.5 && l < s->cfg.width - 0.5 && b > -0.5 &&
           t < s->cfg.height - 0.5;
}

/* ---------------------------------------------------------------------- */
/* The layout                                                               */

/* Makes room for one more element in a growable array of n elements of
 * size bytes (capacity *cap, doubling from 256); false, with s->oom set,
 * when memory runs out. */
static bool
room_for_one(scene *s, void **arr, int *cap, int n, size_t size)
{
    if (n == *cap) {
        int c = *cap ? *cap * 2 : 256;
        void *p = realloc(*arr, (size_t)c * size);

        if (p == NULL) {
            s->oom = true;
            return false;
        }
        *arr = p;
        *cap = c;
    }
    return true;
}

static item *
new_item(scene *s, int type)
{
    item *it;

    if (!room_for_one(s, (void **)&s->items, &s->capitems, s->nitems,
                      sizeof *s->items))
        return NULL;
    it = &s->items[s->nitems++];
    memset(it, 0, sizeof *it);
    it->type = type;
    return it;
}

static tree *
new_tree(scene *s, double x, double y, double r, rng *rg)
{
    tree *t;

    if (!room_for_one(s, (void **)&s->trees, &s->captrees, s->ntrees,
                      sizeof *s->trees))
        return NULL;
    t = &s->trees[s->ntrees++];
    t->x = x;
    t->y = y;
    t->r = r;
    t->height = rng_range(rg, 5.0, 10.0);
    t->col[0] = rng_range(rg, 42, 72);
    t->col[1] = rng_range(rg, 72, 104);
    t->col[2] = rng_range(rg, 30, 48);
    t->seed = rng_next(rg);
    return t;
}

/* A lot along a road: front edge centre (fx, fy), unit direction along the
 * road (ax, ay), unit normal into the lot (nx, ny), frontage, depth.  Local
 * coordinates p (along) and q (depth) map to world fx + p a + q n. */
typedef struct {
    double fx, fy, ax, ay, nx, ny, front, depth;
} lot;

static void
lot_box(const lot *L, obox *b, double p, double q, double along,
        double deep, double r)
{
    b->cx = L->fx + p * L->ax + q * L->nx;
    b->cy = L->fy + p * L->ay + q * L->ny;
    if (along >= deep) {
        b->ux = L->ax;
        b->uy = L->ay;
        b->hl = along / 2;
        b->hw = deep / 2;
    } else {
        b->ux = L->nx;
        b->uy = L->ny;
        b->hl = deep / 2;
        b->hw = along / 2;
    }
    b->r = r;
}

static const double roof_plain[][3] = {
    { 78, 80, 84 }, { 60, 62, 66 }, { 110, 96, 86 }, { 92, 98, 108 },
    { 150, 150, 146 }, { 165, 155, 140 }, { 124, 112, 100 },
};
static const double roof_sat[][3] = {
    { 176, 82, 52 }, { 150, 45, 40 }, { 50, 115, 70 }, { 55, 85, 140 },
    { 200, 110, 60 }, { 165, 70, 45 },
};

static void
make_lot(scene *s, const lot *L, rng *r, bool street_tree_overhang)
{
    double hw = L->front * rng_range(r, 0.5, 0.68);
    double hd = rng_range(r, 8.0, 12.0), sb = rng_range(r, 3.5, 6.0);
    double side = rng_chance(r, 0.5) ? 1.0 : -1.0;
    double ph = side * (L->front / 2 - hw / 2 - rng_range(r, 1.0, 2.0));
    double pd = -side * (L->front / 2 - 2.6), back = sb + hd;
    double clutter = s->cfg.clutter;
    /* Each feature draws from its own stream: clutter's chances or one
     * feature's presence move nothing else. */
    uint64_t base = rng_next(r);
    item *it;
    obox b;
    rng f;

    rng_init(&f, base, 1);
    /* Driveway from the curb (across the sidewalk) to beside the house. */
    lot_box(L, &b, pd, (sb + 6.0 - SIDEWALK) / 2, 3.2, sb + 6.0 + SIDEWALK,
            0.3);
    if ((it = new_item(s, ITEM_DRIVEWAY)) != NULL) {
        it->box = b;
        it->seed = rng_next(&f);
    }
    rng_init(&f, base, 2);
    /* The house. */
    lot_box(L, &b, ph, sb + hd / 2, hw, hd, 0.05);
    if ((it = new_item(s, ITEM_HOUSE)) != NULL) {
        double u = rng_unit(&f);

        it->box = b;
        it->roof = u < 0.42 ? ROOF_GABLE : u < 0.85 ? ROOF_HIP : ROOF_FLAT;
        if (rng_chance(&f, 0.35 * clutter))
            memcpy(it->col, roof_sat[rng_below(&f, (int)(sizeof roof_sat /
                                       sizeof roof_sat[0]))], sizeof it->col);
        else
            memcpy(it->col, roof_plain[rng_below(&f, (int)(sizeof roof_plain /
                                       sizeof roof_plain[0]))],
                   sizeof it->col);
        it->height = it->roof == ROOF_FLAT ? rng_range(&f, 3.5, 6.5) :
            rng_range(&f, 5.0, 7.0);
        it->seed = rng_next(&f);
        it->extra = (unsigned)(rng_next(&f) & 15u);
        /* Solar panels are dark blue, saturated clutter too. */
        if (!rng_chance(&f, clutter))
            it->extra &= ~(unsigned)EXTRA_SOLAR;
        if (it->roof == ROOF_FLAT)
            it->extra |= EXTRA_AC;
    }
    rng_init(&f, base, 3);
    /* Backyard: patio, maybe a pool, a shed, a trampoline, trees. */
    lot_box(L, &b, ph, back + 1.5, hw * 0.6, 3.0, 0.1);
    if (rng_chance(&f, 0.6) && (it = new_item(s, ITEM_PATIO)) != NULL) {
        it->box = b;
        it->seed = rng_next(&f);
    }
    rng_init(&f, base, 4);
    if (rng_chance(&f, 0.4 * clutter) && L->depth - back > 10.0) {
        double pw = rng_range(&f, 3.5, 5.0), pl = rng_range(&f, 6.0, 9.0);

        lot_box(L, &b, ph + rng_range(&f, -1.5, 1.5), back + 4.0 + pw / 2,
                pl, pw, 1.0);
        if ((it = new_item(s, ITEM_POOL)) != NULL) {
            it->box = b;
            it->seed = rng_next(&f);
        }
    }
    rng_init(&f, base, 5);
    if (rng_chance(&f, 0.5)) {
        double sw = rng_range(&f, 2.2, 3.5);

        lot_box(L, &b, -side * (L->front / 2 - sw / 2 - 1.0),
                L->depth - sw / 2 - 1.0, sw, rng_range(&f, 2.0, 3.0), 0.05);
        if ((it = new_item(s, ITEM_SHED)) != NULL) {
            static const double shed_col[][3] = {
                { 140, 130, 115 }, { 90, 95, 90 }, { 150, 40, 35 },
                { 60, 110, 70 }, { 170, 165, 150 },
            };
            int k = rng_chance(&f, clutter) ? rng_below(&f, 5) :
                (rng_chance(&f, 0.5) ? 0 : 1);

            it->box = b;
            it->roof = ROOF_FLAT;
            memcpy(it->col, shed_col[k], sizeof it->col);
            it->height = 2.3;
            it->seed = rng_next(&f);
        }
    }
    rng_init(&f, base, 6);
    if (rng_chance(&f, 0.2 * clutter)) {
        lot_box(L, &b, -side * L->front / 4, L->depth - 6.0, 3.6, 3.6, 1.8);
        if ((it = new_item(s, ITEM_TRAMPOLINE)) != NULL) {
            it->box = b;
            it->height = 1.0;
            it->seed = rng_next(&f);
        }
    }
    rng_init(&f, base, 7);
    if (rng_chance(&f, 0.25 * clutter)) {
        static const double toy[][3] = {
            { 220, 60, 30 }, { 230, 200, 40 }, { 40, 90, 190 },
            { 230, 120, 30 },
        };

        lot_box(L, &b, ph + rng_range(&f, -3.0, 3.0), back + 2.5,
                rng_range(&f, 1.2, 2.6), rng_range(&f, 1.2, 2.0), 0.3);
        if ((it = new_item(s, ITEM_TOY)) != NULL) {
            it->box = b;
            memcpy(it->col, toy[rng_below(&f, 4)], sizeof it->col);
            it->height = 1.5;
            it->seed = rng_next(&f);
        }
    }
    rng_init(&f, base, 8);
    /* A hedge on one lot line, sometimes. */
    if (rng_chance(&f, 0.35)) {
        lot_box(L, &b, side * (L->front / 2 - 0.5), (sb + L->depth) / 2,
                0.9, L->depth - sb, 0.4);
        if ((it = new_item(s, ITEM_HEDGE)) != NULL) {
            it->box = b;
            it->height = 1.4;
            it->seed = rng_next(&f);
        }
    }
    rng_init(&f, base, 9);
    for (int k = rng_below(&f, 3); k > 0; k--) {
        double tr = rng_range(&f, 2.0, 4.0);
        double p = rng_range(&f, -L->front / 2 + tr, L->front / 2 - tr);
        double q = rng_range(&f, back + tr, L->depth - tr * 0.5);

        new_tree(s, L->fx + p * L->ax + q * L->nx,
                 L->fy + p * L->ay + q * L->ny, tr, &f);
    }
    rng_init(&f, base, 10);
    /* A front yard tree, away from the driveway. */
    if (rng_chance(&f, 0.35)) {
        double tr = rng_range(&f, 2.0, 3.5);

        new_tree(s, L->fx + ph * L->ax + (sb * 0.5 + 0.5) * L->nx +
                 side * 1.5 * L->ax,
                 L->fy + ph * L->ay + (sb * 0.5 + 0.5) * L->ny +
                 side * 1.5 * L->ay, tr * 0.8, &f);
    }
    rng_init(&f, base, 11);
    /* Street trees in the sidewalk, two places a lot: their crowns reach
     * over the outer lane (traffic scenario) or stay over the sidewalk and
     * lawn. */
    for (int k = 0; k < 2; k++) {
        double tr = rng_range(&f, 2.6, 4.0);
        double q = street_tree_overhang ? -SIDEWALK + 1.2 :
            -SIDEWALK + tr + 0.3;
        double p = -L->front / 2 + L->front * (k + 0.5) / 2 +
                   rng_range(&f, -1.5, 1.5);

        if (rng_chance(&f, 0.65) && fabs(p - pd) > 2.8)
            new_tree(s, L->fx + p * L->ax + q * L->nx,
                     L->fy + p * L->ay + q * L->ny, tr, &f);
    }
}

/* Lots along both roads, those that meet the area [x0, x1] x [y0, y1]
 * (metres).  Each row of lots draws its frontages from its own stream and
 * each lot its content from another, so the world is the same whatever
 * area the camera needs. */
static void
make_layout(scene *s, double x0, double y0, double x1, double y1)
{
    bool overhang = s->cfg.scenario == SCENE_TRAFFIC;
    double y_front = EW_HALF + SIDEWALK, x_front = NS_HALF + SIDEWALK;

    /* Rows 0..3 along the main road (north and south of it, east and west
     * of the side road), 4..7 along the side road beyond them. */
    for (int row = 0; row < 8; row++) {
        bool main_road = row < 4;
        int side = (row & 1) ? 1 : -1, dir = (row & 2) ? 1 : -1;
        double depth = main_road ? 28.0 : 25.0;
        double a = main_road ? x_front : y_front + 28.0;
        /* How far out the row must go. */
        double reach = main_road ? (dir > 0 ? x1 : -x0) : (dir > 0 ? y1 : -y0);
        rng rr;

        rng_init(&rr, hash2(s->cfg.seed, (uint64_t)row), STREAM_LAYOUT);
        for (int n = 0; a < reach + 25.0; n++) {
            double w = rng_range(&rr, 15.0, 20.0);
            double lo_a = dir > 0 ? a : -(a + w), hi_a = dir > 0 ? a + w : -a;
            double f = main_road ? y_front : x_front;
            double lo_f = side > 0 ? f : -(f + depth);
            double hi_f = side > 0 ? f + depth : -f;
            bool meets = main_road ?
                hi_a > x0 - 25.0 && lo_a < x1 + 25.0 &&
                hi_f > y0 - 25.0 && lo_f < y1 + 25.0 :
                hi_a > y0 - 25.0 && lo_a < y1 + 25.0 &&
                hi_f > x0 - 25.0 && lo_f < x1 + 25.0;

            if (meets) {
                lot L;
                rng lr;

                if (main_road) {
                    L.ax = dir;
                    L.ay = 0;
                    L.nx = 0;
                    L.ny = side;
                    L.fx = dir * (a + w / 2);
                    L.fy = side * y_front;
                } else {
                    L.ax = 0;
                    L.ay = dir;
                    L.nx = side;
                    L.ny = 0;
                    L.fx = side * x_front;
                    L.fy = dir * (a + w / 2);
                }
                L.front = w;
                L.depth = depth;
                rng_init(&lr, hash2(hash2(s->cfg.seed, (uint64_t)row),
                                    (uint64_t)n), STREAM_LAYOUT + 10);
                make_lot(s, &L, &lr, overhang);
            }
            a += w;
        }
    }
}

/* ---------------------------------------------------------------------- */
/* Painting the world raster                                                */

/* Crown opacity (0..1) of tree t at (x, y): a lumpy disc with a soft edge
 * about a pixel and a half wide. */
static double
tree_alpha(const scene *s, const tree *t, double x, double y)
{
    double dx = x - t->x, dy = y - t->y, d = sqrt(dx * dx + dy * dy);
    double lump, edge;

    if (d > t->r * 1.2 + 2.0 / s->ppm)
        return 0.0;
    lump = t->r * (0.8 + 0.22 * vnoise(t->seed, x * 0.9, y * 0.9) +
                   0.1 * vnoise(t->seed + 1, x * 2.6, y * 2.6));
    edge = (lump - d) * s->ppm / 1.5 + 0.5;
    return clampd(edge, 0.0, 1.0);
}

/* Shadow offset per metre of height: the sun high in the south-west. */
#define SHADOW_X 0.30
#define SHADOW_Y -0.36

/* Vegetation as it is (lawns and crowns have an HSI saturation of about
 * 0.3, above the paper's threshold), except with cfg.clutter 0, where it
 * turns a dull grey-green (S about 0.05, so that noise does not push it
 * over the threshold either): then only vehicles are saturated. */
static void
vegetation(const scene *s, double c[3])
{
    double k = s->cfg.clutter > 0.0 ? 1.0 : 0.15, m = (c[0] + c[1] + c[2]) / 3;

    for (int q = 0; q < 3; q++)
        c[q] = m + (c[q] - m) * k;
}

/* Signed depth (metres) into the blocks beside the roads: < 0 on the
 * road, 0 at the curb; the corners rounded with radius CURB_R. */
static double
block_depth(double x, double y)
{
    double qx = NS_HALF + CURB_R - fabs(x), qy = EW_HALF + CURB_R - fabs(y);

    if (qx <= 0.0 && qy <= 0.0)
        return CURB_R + (-qx < -qy ? -qx : -qy);
    return CURB_R - sqrt((qx > 0 ? qx * qx : 0) + (qy > 0 ? qy * qy : 0));
}

/* The ground at (x, y) metres, raster pixel (X, Y): asphalt with marks,
 * curbs, sidewalks, lawns. */
static void
ground_colour(const scene *s, double x, double y, int X, int Y, double c[3])
{
    uint64_t sd = hash2(s->cfg.seed, STREAM_TEXTURE);
    double ax = fabs(x), ay = fabs(y), depth = block_depth(x, y);
    double g = grain(sd, X, Y);

    if (depth < 0.0) {
        /* Asphalt: large patches, fine texture, grain. */
        double v = 94.0 + 14.0 * (fbm(sd + 11, x / 5.0, y / 5.0, 2) - 0.5) +
                   7.0 * (vnoise(sd + 13, x * 2.5, y * 2.5) - 0.5) + 5.0 * g;
        double m = 0.0, px = 1.0 / s->ppm;
        const double mc[3] = { 212, 212, 206 };
        bool on_ew = ay <= EW_HALF, on_ns = ax <= NS_HALF;

        /* Oil down the middle of each lane near the stop lines. */
        if (on_ew && ax > STOP_EW && ax < STOP_EW + 25.0) {
            double l = fabs(ay - LANE_IN) < fabs(ay - LANE_OUT) ?
                fabs(ay - LANE_IN) : fabs(ay - LANE_OUT);

            v -= 7.0 * smooth01(1.0 - l / 0.6) *
                 (1.0 - (ax - STOP_EW) / 25.0);
        }
        if (on_ns && ay > STOP_NS && ay < STOP_NS + 25.0)
            v -= 7.0 * smooth01(1.0 - fabs(ax - LANE_IN) / 0.6) *
                 (1.0 - (ay - STOP_NS) / 25.0);
        c[0] = v;
        c[1] = v;
        c[2] = v + 3.0;
        /* Marks, antialiased: coverage of a band |d| < w / 2. */
#define BAND(d, w) clampd(((w) / 2 - fabs(d)) / px + 0.5, 0.0, 1.0)
        /* White marks only (European style): a yellow centre line would be
         * saturated clutter along the lanes, merging with the vehicles
         * next to it in the paper's closing. */
        if (on_ew && ax > STOP_EW + 0.4) {
            double dash = x - 9.0 * floor(x / 9.0);

            m += BAND(ay - 0.22, 0.12);
            if (dash < 3.0)
                m += BAND(ay - 3.5, 0.12);
            m += BAND(ay - (EW_HALF - 0.35), 0.12);
        }
        if (on_ew && ax > STOP_EW && ax < STOP_EW + 0.4 &&
            ((x > 0) == (y < 0)))
            m += 1.0;
        if (on_ns && ay > STOP_NS + 0.4) {
            double dash = y - 6.0 * floor(y / 6.0);

            if (dash < 3.0 || ay < STOP_NS + 15.0)
                m += BAND(ax, 0.12);
        }
        if (on_ns && ay > STOP_NS && ay < STOP_NS + 0.4 &&
            ((y > 0) == (x > 0)))
            m += 1.0;
        /* Crosswalks: zebra bars along the traffic. */
        if (on_ew && ax > NS_HALF + 0.7 && ax < STOP_EW - 0.4 &&
            ay < EW_HALF - 0.5) {
            double u = y - 1.0 * floor(y / 1.0);

            if (u < 0.5)
                m += 1.0;
        }
        if (on_ns && ay > EW_HALF + 0.7 && ay < STOP_NS - 0.4 &&
            ax < NS_HALF - 0.5) {
            double u = x - 1.0 * floor(x / 1.0);

            if (u < 0.5)
                m += 1.0;
        }
#undef BAND
        if (m > 0.0) {
            /* Worn paint. */
            double wear = 0.55 + 0.45 * fbm(sd + 17, x * 1.7, y * 1.7, 2);

            m = clampd(m, 0.0, 1.0) * wear;
            for (int k = 0; k < 3; k++)
                c[k] += (mc[k] + 6.0 * g - c[k]) * m;
        }
    } else if (depth < 0.22) {
        double v = 182.0 + 5.0 * g;

        c[0] = v;
        c[1] = v - 2.0;
        c[2] = v - 8.0;
    } else if (depth < SIDEWALK) {
        /* Concrete slabs; joints across the walk every 1.6 m. */
        double v = 166.0 + 10.0 * (fbm(sd + 21, x / 3.0, y / 3.0, 2) - 0.5) +
                   4.0 * g;
        double along = ay > EW_HALF + SIDEWALK ? y : ax > NS_HALF + SIDEWALK ?
            x : (ay - EW_HALF > ax - NS_HALF ? x : y);
        double jt = along - 1.6 * floor(along / 1.6);

        if (jt < 0.6 / s->ppm + 0.03)
            v -= 18.0;
        c[0] = v;
        c[1] = v - 2.0;
        c[2] = v - 7.0;
    } else {
        /* Lawn: dry and lush patches, fine texture, grain; a darker band
         * at the sidewalk's edge. */
        double p = fbm(sd + 31, x / 7.0, y / 7.0, 3);
        double f = vnoise(sd + 37, x * 3.0, y * 3.0) - 0.5;
        double lush = smooth01((p - 0.35) / 0.4);

        c[0] = 118.0 - 40.0 * lush + 18.0 * f + 6.0 * g;
        c[1] = 126.0 - 12.0 * lush + 20.0 * f + 6.0 * g;
        c[2] = 70.0 - 18.0 * lush + 10.0 * f + 5.0 * g;
        vegetation(s, c);
    }
}

/* Multiplies raster pixel (X, Y) by f (shadows). */
static void
darken(uint8_t *px, double f)
{
    for (int k = 0; k < 3; k++)
        px[k] = to8(px[k] * f);
}

/* Raster bounds (clipped) of a world rectangle grown by m metres. */
static bool
raster_rect(const scene *s, double x0, double y0, double x1, double y1,
            double m, int *X0, int *Y0, int *X1, int *Y1)
{
    *X0 = (int)floor((x0 - m - s->x0) * s->ppm);
    *Y0 = (int)floor((y0 - m - s->y0) * s->ppm);
    *X1 = (int)floor((x1 + m - s->x0) * s->ppm) + 1;
    *Y1 = (int)floor((y1 + m - s->y0) * s->ppm) + 1;
    if (*X0 < 0)
        *X0 = 0;
    if (*Y0 < 0)
        *Y0 = 0;
    if (*X1 > s->rw)
        *X1 = s->rw;
    if (*Y1 > s->rh)
        *Y1 = s->rh;
    return *X0 < *X1 && *Y0 < *Y1;
}

/* The colour of an item's surface at local (u, v), d its signed distance. */
static void
item_colour(const scene *s, const item *it, double x, double y, double u,
            double v, double d, int X, int Y, double c[3])
{
    uint64_t sd = it->seed;
    double g = grain(sd, X, Y), hl = it->box.hl, hw = it->box.hw;

    switch (it->type) {
    case ITEM_DRIVEWAY: {
        double k = 158.0 + 8.0 * (fbm(sd, x / 2.0, y / 2.0, 2) - 0.5) +
                   4.0 * g;

        c[0] = k;
        c[1] = k - 1.0;
        c[2] = k - 5.0;
        break;
    }
    case ITEM_PATIO: {
        double a = u - 0.6 * floor(u / 0.6), b = v - 0.6 * floor(v / 0.6);
        double k = 150.0 + 6.0 * g;

        if (a < 0.05 || b < 0.05)
            k -= 25.0;
        c[0] = k;
        c[1] = k - 8.0;
        c[2] = k - 16.0;
        break;
    }
    case ITEM_POOL: {
        if (d > -0.35) {
            c[0] = 205 + 4 * g;
            c[1] = 202 + 4 * g;
            c[2] = 192 + 4 * g;
        } else {
            double deep = (u + hl) / (2 * hl);
            double w = vnoise(sd, x * 2.0, y * 2.0);

            c[0] = 70 - 30 * deep + 20 * w;
            c[1] = 170 - 40 * deep + 20 * w;
            c[2] = 205 - 25 * deep + 15 * w;
        }
        break;
    }
    case ITEM_HEDGE: {
        double n = vnoise(sd, x * 2.5, y * 2.5);

        c[0] = 40 + 22 * n + 4 * g;
        c[1] = 66 + 28 * n + 4 * g;
        c[2] = 32 + 12 * n + 3 * g;
        vegetation(s, c);
        break;
    }
    case ITEM_TRAMPOLINE: {
        double rr = sqrt(u * u + v * v);

        if (rr > hl - 0.35) {
            c[0] = 40;
            c[1] = 95;
            c[2] = 185;
        } else {
            c[0] = c[1] = 30 + 3 * g;
            c[2] = 34 + 3 * g;
        }
        break;
    }
    case ITEM_TOY:
        for (int k = 0; k < 3; k++)
            c[k] = it->col[k] * (d > -0.12 ? 0.7 : 1.0) + 4 * g;
        break;
    default: {
        /* Roofs.  Facets of a hip roof: the nearest edge; of a gable roof:
         * the nearest long edge.  Each is lit by its slope's facing. */
        double du = hl - fabs(u), dv = hw - fabs(v), shade = 1.0;
        double tx, ty, nxl, nyl, fd, rows;
        bool ridge;

        if (it->roof == ROOF_FLAT) {
            double k = 1.0;

            if (d > -0.3)
                k = 1.12;        /* parapet */
            else if (d > -0.45)
                k = 0.8;
            for (int q = 0; q < 3; q++)
                c[q] = it->col[q] * k + 5.0 * g +
                       6.0 * (vnoise(sd, x * 1.5, y * 1.5) - 0.5);
            if ((it->extra & EXTRA_AC) && it->type == ITEM_HOUSE) {
                double au = u - hl * 0.3, av = v + hw * 0.25;

                if (fabs(au) < 0.7 && fabs(av) < 0.55) {
                    double rr = sqrt(au * au + av * av);

                    c[0] = c[1] = c[2] = rr < 0.35 ? 70 : 196;
                } else if (au > 0.7 && au < 1.1 && fabs(av + 0.4) < 0.5) {
                    for (int q = 0; q < 3; q++)
                        c[q] *= 0.6;
                }
            }
            break;
        }
        if (it->roof == ROOF_HIP && du < dv) {
            nxl = u > 0 ? 1.0 : -1.0;
            nyl = 0.0;
            fd = du;
            ridge = fabs(du - dv) < 0.08 || dv - du < 0.08;
        } else {
            nxl = 0.0;
            nyl = v > 0 ? 1.0 : -1.0;
            fd = dv;
            ridge = fabs(v) < 0.09 || (it->roof == ROOF_HIP &&
                                       fabs(du - dv) < 0.08);
        }
        /* Facet normal in world axes, against the direction to the sun
         * (the opposite of the shadows'). */
        tx = nxl * it->box.ux - nyl * it->box.uy;
        ty = nxl * it->box.uy + nyl * it->box.ux;
        shade = 1.0 + 0.32 * (-(tx * SHADOW_X + ty * SHADOW_Y) /
                              sqrt(SHADOW_X * SHADOW_X + SHADOW_Y * SHADOW_Y));
        rows = fd - 0.33 * floor(fd / 0.33);
        if (rows < 0.07)
            shade *= 0.88;
        if (ridge)
            shade = 1.25;
        if (d > -0.12)
            shade *= 0.6;      /* eaves */
        for (int q = 0; q < 3; q++)
            c[q] = it->col[q] * shade * (0.94 + 0.12 *
                   vnoise(sd, x * 1.3, y * 1.3)) + 5.0 * g;
        if ((it->extra & EXTRA_SOLAR) && it->type == ITEM_HOUSE &&
            tx * SHADOW_X + ty * SHADOW_Y < -0.05 && fd > 0.8 &&
            fd < hw * 0.8 && fabs(nyl != 0.0 ? u : v) < hl * 0.45) {
            double a = (nyl != 0.0 ? u : v) * 1.0, b = fd * 1.0;
            bool line = a - 1.0 * floor(a / 1.0) < 0.08 ||
                        b - 1.6 * floor(b / 1.6) < 0.08;

            c[0] = line ? 120 : 40 + 3 * g;
            c[1] = line ? 120 : 48 + 3 * g;
            c[2] = line ? 125 : 72 + 3 * g;
        }
        if ((it->extra & EXTRA_CHIMNEY) && it->type == ITEM_HOUSE) {
            double cu = u - hl * 0.45, cv = v - hw * 0.3;

            if (fabs(cu) < 0.45 && fabs(cv) < 0.45) {
                c[0] = 120 + 4 * g;
                c[1] = 72 + 4 * g;
                c[2] = 60 + 4 * g;
                if (fabs(cu) < 0.25 && fabs(cv) < 0.25)
                    c[0] = c[1] = c[2] = 30;
            } else if (cu > -0.45 && cu < 0.45 + 1.2 && cv > -0.45 - 1.4 &&
                       cv < 0.45 && d < -0.2) {
                /* Its shadow on the roof (roughly). */
                double sx = cu * it->box.ux - cv * it->box.uy;
                double sy = cu * it->box.uy + cv * it->box.ux;

                if (sx * SHADOW_X + sy * SHADOW_Y > 0.0 &&
                    fabs(sx * SHADOW_Y - sy * SHADOW_X) /
                    sqrt(SHADOW_X * SHADOW_X + SHADOW_Y * SHADOW_Y) < 0.45)
                    for (int q = 0; q < 3; q++)
                        c[q] *= 0.65;
            }
        }
        break;
    }
    }
}

/* Paints every item of the given types. */
static void
paint_items(scene *s, bool roofs)
{
    for (int n = 0; n < s->nitems; n++) {
        const item *it = &s->items[n];
        double bx0, by0, bx1, by1;
        int X0, Y0, X1, Y1;

        if ((it->type == ITEM_HOUSE || it->type == ITEM_SHED) != roofs)
            continue;
        obox_bounds(&it->box, &bx0, &by0, &bx1, &by1);
        if (!raster_rect(s, bx0, by0, bx1, by1, 0.2, &X0, &Y0, &X1, &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;
            uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm, u, v, d, cov, c[3];
                uint8_t *px = row + (size_t)X * 3;

                obox_local(&it->box, x, y, &u, &v);
                d = rbox_sdf(u, v, it->box.hl, it->box.hw, it->box.r);
                cov = clampd(0.5 - d * s->ppm, 0.0, 1.0);
                if (cov <= 0.0)
                    continue;
                item_colour(s, it, x, y, u, v, d, X, Y, c);
                for (int k = 0; k < 3; k++)
                    px[k] = to8(px[k] + (c[k] - px[k]) * cov);
            }
        }
    }
}

/* Shadows of items taller than the ground: the footprint swept along the
 * shadow direction, darkened by depth (0.5 for buildings). */
static void
paint_item_shadows(scene *s)
{
    for (int n = 0; n < s->nitems; n++) {
        const item *it = &s->items[n];
        const obox *b = &it->box;
        double ox = SHADOW_X * it->height, oy = SHADOW_Y * it->height;
        double bx0, by0, bx1, by1, depth, px[8], py[8];
        int X0, Y0, X1, Y1;
        hull h;

        if (it->height <= 0.0)
            continue;
        /* The inner rectangle swept along the shadow, then rounded. */
        for (int q = 0; q < 4; q++) {
            double su = (q & 1) ? 1.0 : -1.0, sv = (q & 2) ? 1.0 : -1.0;

            px[q] = b->cx + su * (b->hl - b->r) * b->ux -
                    sv * (b->hw - b->r) * b->uy;
            py[q] = b->cy + su * (b->hl - b->r) * b->uy +
                    sv * (b->hw - b->r) * b->ux;
            px[q + 4] = px[q] + ox;
            py[q + 4] = py[q] + oy;
        }
        hull_of(px, py, 8, &h);
        depth = it->type == ITEM_HEDGE ? 0.4 : it->type == ITEM_TOY ||
            it->type == ITEM_TRAMPOLINE ? 0.35 : 0.48;
        obox_bounds(&it->box, &bx0, &by0, &bx1, &by1);
        if (!raster_rect(s, bx0 + (ox < 0 ? ox : 0), by0 + (oy < 0 ? oy : 0),
                         bx1 + (ox > 0 ? ox : 0), by1 + (oy > 0 ? oy : 0),
                         0.3, &X0, &Y0, &X1, &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;
            uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm;
                double best = hull_sdf(&h, x, y) - b->r;

                if (best < 0.1)
                    darken(row + (size_t)X * 3,
                           1.0 - depth * clampd(0.5 - best * s->ppm / 1.5,
                                                0.0, 1.0));
            }
        }
    }
}

/* Tree shadows (on everything below the crowns), then the crowns into the
 * tree layer. */
static void
paint_trees(scene *s)
{
    for (int n = 0; n < s->ntrees; n++) {
        const tree *t = &s->trees[n];
        double ox = SHADOW_X * t->height, oy = SHADOW_Y * t->height;
        double R = t->r * 1.2;
        int X0, Y0, X1, Y1;

        if (!raster_rect(s, t->x - R + (ox < 0 ? ox : 0),
                         t->y - R + (oy < 0 ? oy : 0),
                         t->x + R + (ox > 0 ? ox : 0),
                         t->y + R + (oy > 0 ? oy : 0), 0.5, &X0, &Y0, &X1,
                         &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;
            uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm;
                /* The crown's shadow, from the crown's outline moved along
                 * the shadow (a tree is mostly crown from above). */
                double a = tree_alpha(s, t, x - ox, y - oy);

                if (a > 0.0) {
                    double dap = vnoise(t->seed + 5, x * 1.8, y * 1.8);

                    darken(row + (size_t)X * 3,
                           1.0 - a * (0.42 + 0.12 * (dap - 0.5)));
                }
            }
        }
    }
    for (int n = 0; n < s->ntrees; n++) {
        const tree *t = &s->trees[n];
        double R = t->r * 1.2;
        double sl = sqrt(SHADOW_X * SHADOW_X + SHADOW_Y * SHADOW_Y);
        int X0, Y0, X1, Y1;

        if (!raster_rect(s, t->x - R, t->y - R, t->x + R, t->y + R, 0.3,
                         &X0, &Y0, &X1, &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm, a = tree_alpha(s, t, x, y);
                double dx, dy, lit, leaf, c[3], na;
                uint8_t *tl = s->treel + ((size_t)Y * s->rw + X) * 4;

                if (a <= 0.0)
                    continue;
                dx = (x - t->x) / t->r;
                dy = (y - t->y) / t->r;
                /* Lit on the sun's side (against the shadows), leaf
                 * clusters, a darker rim away from the sun. */
                lit = -(dx * SHADOW_X + dy * SHADOW_Y) / sl;
                /* Clusters of leaves about a metre across, lit on their
                 * sun side, with dark gaps between them. */
                leaf = fbm(t->seed + 9, x * 1.4, y * 1.4, 3);
                {
                    double sh = vnoise(t->seed + 9, x * 1.4 + 0.35,
                                       y * 1.4 - 0.4);
                    double k = 0.74 + 0.28 * lit + 0.7 * (leaf - 0.5) +
                               0.35 * (leaf - sh);

                    if (leaf < 0.33)
                        k *= 0.75;
                    k *= 1.0 - 0.25 * smooth01((dx * dx + dy * dy - 0.6) /
                                               0.5);
                    for (int q = 0; q < 3; q++)
                        c[q] = t->col[q] * k + 4.0 * grain(t->seed, X, Y);
                    vegetation(s, c);
                }
                /* Over other crowns: the new one on top. */
                na = a * 255.0;
                for (int k = 0; k < 3; k++)
                    tl[k] = to8(c[k] * a + tl[k] * (1.0 - a));
                tl[3] = to8(na + tl[3] * (1.0 - a));
            }
        }
    }
}

/* Mean crown opacity of tree t over the n x n template whose top-left
 * pixel is (i0, j0) in the image of camera c. */
static double
template_cover(const scene *s, const cam *c, const tree *t, int i0, int j0,
               int n)
{
    double cover = 0.0;

    for (int b = 0; b < n; b++)
        for (int a = 0; a < n; a++) {
            double x, y;

            cam_image_to_world(s, c, i0 + a, j0 + b, &x, &y);
            cover += tree_alpha(s, t, x, y);
        }
    return cover / ((double)n * n);
}

/* The occlusion tree: at the target's key frame its crown covers
 * cfg.occlusion of the template (template_size square centred on the
 * target's image centre).  It stands beside the road, 0.8 m past the curb
 * at the nearest point found in 16 directions (the curb side
 * first), and its crown's radius is found by bisection; where no such
 * point lies within 14 m it stands on the target's right at a distance
 * found by bisection instead. */
static void
place_occlusion_tree(scene *s, double tx, double ty, double hx, double hy,
                     int key_frame)
{
    const cam *c = &s->cams[key_frame - 1];
    double ci, cj, tm, lo, hi, best = 1e9, bx = 0.0, by = 0.0;
    int n = s->tsize, i0, j0;
    tree *t;
    rng r;

    s->occ_tree = -1;
    if (s->cfg.occlusion <= 0.0)
        return;
    rng_init(&r, s->cfg.seed, STREAM_LAYOUT + 50);
    cam_world_to_image(s, c, tx, ty, &ci, &cj);
    i0 = (int)floor(ci + 0.5) - n / 2;
    j0 = (int)floor(cj + 0.5) - n / 2;
    tm = n / (s->ppm * c->zoom);
    for (int k = 0; k < 16; k++) {
        double sn, cs, dx, dy;

        /* From the right of the heading round. */
        sin_cos(2.0 * PI * k / 16, &sn, &cs);
        dx = -hy * cs - hx * sn;
        dy = hx * cs - hy * sn;
        for (double d = 0.5; d < 14.0 && d < best; d += 0.25)
            if (block_depth(tx + d * dx, ty + d * dy) >= 0.8) {
                best = d;
                bx = tx + d * dx;
                by = ty + d * dy;
                break;
            }
    }
    t = new_tree(s, tx, ty, 3.0, &r);
    if (t == NULL)
        return;
    s->occ_tree = s->ntrees - 1;
    if (best < 1e9) {
        t->x = bx;
        t->y = by;
        t->height = 12.0;
        lo = 0.5;
        hi = best + tm + 4.0;
        for (int it = 0; it < 50; it++) {
            double mid = (lo + hi) / 2;

            t->r = mid;
            if (template_cover(s, c, t, i0, j0, n) >= s->cfg.occlusion -
                1e-9)
                hi = mid;
            else
                lo = mid;
        }
        t->r = hi;
    } else {
        t->r = 3.0 > tm ? 3.0 : tm;
        lo = 0.0;
        hi = t->r * 1.3 + tm + 1.0;
        for (int it = 0; it < 50; it++) {
            double mid = (lo + hi) / 2;

            t->x = tx - hy * mid;
            t->y = ty + hx * mid;
            if (template_cover(s, c, t, i0, j0, n) >= s->cfg.occlusion -
                1e-9)
                lo = mid;
            else
                hi = mid;
        }
        t->x = tx - hy * lo;
        t->y = ty + hx * lo;
    }
    s->occ_achieved = template_cover(s, c, t, i0, j0, n);
}

static void
paint_world(scene *s)
{
    for (int Y = 0; Y < s->rh; Y++) {
        double y = s->y0 + Y / s->ppm;
        uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

        for (int X = 0; X < s->rw; X++) {
            double c[3];

            ground_colour(s, s->x0 + X / s->ppm, y, X, Y, c);
            row[3 * X] = to8(c[0]);
            row[3 * X + 1] = to8(c[1]);
            row[3 * X + 2] = to8(c[2]);
        }
    }
    paint_items(s, false);
    paint_item_shadows(s);
    paint_items(s, true);
    paint_trees(s);
    /* The crowns over everything. */
    for (size_t p = 0; p < (size_t)s->rw * s->rh; p++) {
        const uint8_t *tl = s->treel + p * 4;
        uint8_t *px = s->bg + p * 3;

        if (tl[3] == 0)
            continue;
        for (int k = 0; k < 3; k++)
            px[k] = (uint8_t)(tl[k] + ((255 - tl[3]) * px[k] + 127) / 255);
    }
    memcpy(s->work, s->bg, (size_t)s->rw * s->rh * 3);
}

/* ---------------------------------------------------------------------- */
/* Vehicles in the raster                                                   */

/* The colour of a vehicle's body at local (u forward, w right), d its
 * signed distance from the outline, metres. */
static void
vehicle_colour(const vehicle *v, double u, double w, double d, double ppm,
               double c[3])
{
    double hl = v->len / 2, hw = v->wid / 2, f = u / hl, g = w / hw;
    double ag = fabs(g), shade = 1.0;
    const double *paint = v->paint;
    int glass = 0;   /* 1 windows, 2 light, 3 tail light, 4 grey fixture */

    switch (v->kind) {
    case SCENE_CAR:
        if (f > 0.2 && f < 0.48 && ag < 0.84 - (f - 0.2) * 0.55)
            glass = 1;
        else if (f < -0.45 && f > -0.66 && ag < 0.78)
            glass = 1;
        else if (f >= -0.45 && f <= 0.2) {
            if (ag > 0.8)
                glass = ag < 0.93 ? 1 : 0;
            else {
                shade = 1.08;
                /* A sunroof, kept two pixels clear of the centre (where
                 * the truth's colour class must show). */
                if ((v->style & STYLE_SUNROOF) && f > 0.1 && f < 0.19 &&
                    ag < 0.45 && 0.1 * hl * ppm >= 2.0)
                    glass = 1;
                if ((v->style & STYLE_RAILS) && ag > 0.6 && ag < 0.68)
                    shade = 0.78;
            }
        } else if (f > 0.5) {
            /* The hood: a faint crease highlight. */
            shade = 1.0 + 0.05 * (1.0 - ag);
        }
        if (f > 0.9 && ag > 0.45 && ag < 0.85)
            glass = 2;
        if (f < -0.93 && ag > 0.5 && ag < 0.9)
            glass = 3;
        break;
    case SCENE_VAN:
        if (f > 0.6 && f < 0.8 && ag < 0.86)
            glass = 1;
        else if (f <= 0.6) {
            shade = 1.05;
            if ((v->style & STYLE_RAILS) && ag > 0.7 && ag < 0.76)
                shade = 0.8;
        }
        if (f > 0.93 && ag > 0.45 && ag < 0.85)
            glass = 2;
        if (f < -0.96 && ag > 0.55 && ag < 0.9)
            glass = 3;
        break;
    case SCENE_BUS:
        if (f > 0.95 && ag < 0.9)
            glass = 1;
        else if (f > 0.25 && f < 0.55 && ag < 0.6) {
            double rib = (u - 0.3 * floor(u / 0.3));

            glass = 4;
            shade = rib < 0.06 ? 0.7 : 1.0;
        } else if (fabs(fabs(f) - 0.72) < 0.05 && ag < 0.35)
            glass = 4, shade = 0.8;
        else if ((v->style & STYLE_STRIPE) && ag > 0.86)
            shade = 0.75;
        break;
    default: {
        double cab = 1.0 - 2.0 * 2.3 / v->len, gap = 2.0 * 0.35 / v->len;

        if (f > cab) {
            paint = v->paint2;
            if (f > 0.95 && ag < 0.88)
                glass = 1;
            else
                shade = 1.05;
        } else if (f > cab - gap) {
            glass = 4;
            shade = ag < 0.8 ? 0.3 : 0.6;
        } else {
            double rib = u - 0.7 * floor(u / 0.7);

            shade = rib < 0.07 ? 0.88 : 1.0;
        }
        break;
    }
    }
    switch (glass) {
    case 1:
        c[0] = 36 + 26 * (1.0 - ag);
        c[1] = 42 + 28 * (1.0 - ag);
        c[2] = 52 + 30 * (1.0 - ag);
        break;
    case 2:
        c[0] = 236;
        c[1] = 234;
        c[2] = 215;
        break;
    case 3:
        c[0] = 175;
        c[1] = 24;
        c[2] = 24;
        break;
    case 4:
        c[0] = 192 * shade;
        c[1] = 194 * shade;
        c[2] = 197 * shade;
        break;
    default:
        for (int k = 0; k < 3; k++)
            c[k] = paint[k] * shade;
        break;
    }
    /* The darker outline, about a pixel wide at scale 1. */
    if (d > -0.11) {
        double k = 0.55 + 0.45 * clampd((-d - 0.0) / 0.11, 0.0, 1.0) * 0.3;

        for (int q = 0; q < 3; q++)
            c[q] *= k;
    }
}

/* Writes colour c with coverage cov (0..1) under the tree layer tl into the
 * work pixel px: the part below the crown is recovered, changed, and the
 * crown put back. */
static void
put_under_tree(uint8_t *px, const uint8_t *tl, const double c[3], double cov,
               double mul)
{
    int a = tl[3];

    if (a == 255)
        return;
    if (a == 0) {
        for (int k = 0; k < 3; k++) {
            double u = px[k] * mul;

            px[k] = to8(u + (c[k] - u) * cov);
        }
        return;
    }
    for (int k = 0; k < 3; k++) {
        double u = (px[k] - tl[k]) * 255.0 / (255 - a), n;

        u = clampd(u, 0.0, 255.0) * mul;
        n = u + (c[k] - u) * cov;
        px[k] = to8(tl[k] + (255 - a) * n / 255.0);
    }
}

/* Draws v's shadow (pass 0) or body (pass 1) into the work raster and adds
 * the drawn rectangle to the dirty list; for the body of a vehicle in view
 * (total not NULL), counts its samples and those visible (inside the
 * image, not under a crown) too. */
static void
draw_vehicle(scene *s, const cam *c, const vehicle *v, int pass,
             int *total, int *visible)
{
    double rc = corner_radius(v), hl = v->len / 2, hw = v->wid / 2;
    double ox = pass == 0 ? SHADOW_X * v->height * 0.8 : 0.0;
    double oy = pass == 0 ? SHADOW_Y * v->height * 0.8 : 0.0;
    double ex = fabs(v->hx) * hl + fabs(v->hy) * hw;
    double ey = fabs(v->hy) * hl + fabs(v->hx) * hw;
    double cx = v->x + ox, cy = v->y + oy, inv = 1.0 / s->ppm;
    double sn, cs, k = s->ppm * c->zoom;
    int X0, Y0, X1, Y1, W = s->cfg.width, H = s->cfg.height;

    double m = 0.2 + 2.0 * inv;

    X0 = (int)floor((cx - ex - m - s->x0) * s->ppm);
    Y0 = (int)floor((cy - ey - m - s->y0) * s->ppm);
    X1 = (int)floor((cx + ex + m - s->x0) * s->ppm) + 2;
    Y1 = (int)floor((cy + ey + m - s->y0) * s->ppm) + 2;
    sin_cos(c->angle, &sn, &cs);
    if (total != NULL) {
        *total = 0;
        *visible = 0;
    } else if (X1 <= 0 || Y1 <= 0 || X0 >= s->rw || Y0 >= s->rh) {
        return;
    }
    for (int Y = Y0; Y < Y1; Y++) {
        double y = s->y0 + Y * inv, x = s->x0 + X0 * inv;
        double dx = x - cx, dy = y - cy;
        double u = dx * v->hx + dy * v->hy, w = -dx * v->hy + dy * v->hx;
        double du = inv * v->hx, dw = -inv * v->hy;
        /* Image position of the sample, for the visible count. */
        double ii = s->ci + k * (cs * (x - c->cx) + sn * (y - c->cy));
        double jj = s->cj + k * (-sn * (x - c->cx) + cs * (y - c->cy));
        double dii = k * cs * inv, djj = -k * sn * inv;
        bool row_in = Y >= 0 && Y < s->rh;

        for (int X = X0; X < X1; X++, u += du, w += dw, ii += dii,
             jj += djj) {
            bool in = row_in && X >= 0 && X < s->rw;
            double d, cov, col[3];
            uint8_t *px;
            const uint8_t *tl;

            if (pass == 0) {
                if (!in)
                    continue;
                d = rbox_sdf(u, w, hl + 0.1, hw + 0.1, rc + 0.1);
                cov = clampd(0.5 - d * s->ppm / 2.0, 0.0, 1.0);
                if (cov <= 0.0)
                    continue;
                px = s->work + ((size_t)Y * s->rw + X) * 3;
                tl = s->treel + ((size_t)Y * s->rw + X) * 4;
                col[0] = col[1] = col[2] = 0.0;
                put_under_tree(px, tl, col, 0.0, 1.0 - 0.45 * cov);
                continue;
            }
            d = rbox_sdf(u, w, hl, hw, rc);
            if (d < 0.0 && total != NULL) {
                (*total)++;
                if (in && s->treel[((size_t)Y * s->rw + X) * 4 + 3] < 128 &&
                    ii >= -0.5 && ii < W - 0.5 && jj >= -0.5 && jj < H - 0.5)
                    (*visible)++;
            }
            if (!in)
                continue;
            cov = clampd(0.5 - d * s->ppm, 0.0, 1.0);
            if (cov <= 0.0)
                continue;
            vehicle_colour(v, u, w, d, s->ppm, col);
            px = s->work + ((size_t)Y * s->rw + X) * 3;
            tl = s->treel + ((size_t)Y * s->rw + X) * 4;
            put_under_tree(px, tl, col, cov, 1.0);
        }
    }
    X0 = X0 < 0 ? 0 : X0;
    Y0 = Y0 < 0 ? 0 : Y0;
    X1 = X1 > s->rw ? s->rw : X1;
    Y1 = Y1 > s->rh ? s->rh : Y1;
    if (X0 < X1 && Y0 < Y1 && s->ndirty < 2 * MAX_VEH) {
        int *r = s->dirty[s->ndirty++];

        r[0] = X0;
        r[1] = Y0;
        r[2] = X1;
        r[3] = Y1;
    }
}

/* ---------------------------------------------------------------------- */
/* The image: warp, light, noise                                            */

static void
render_image(scene *s, const cam *c, uint8_t *out, int stride, int frame)
{
    int W = s->cfg.width, H = s->cfg.height, gw = s->gw, gh = s->gh;
    double sn, cs, inv = 1.0 / c->zoom;
    double ax, ay, bx, by, Xc, Yc;
    int64_t dX, dY;
    int rw = s->rw, rh = s->rh;
    const uint8_t *src = s->work;
    uint64_t st = hash2(hash2(s->cfg.seed, STREAM_NOISE), (uint64_t)frame);
    double L = s->cfg.lighting;

    sin_cos(c->angle, &sn, &cs);
    ax = cs * inv;
    ay = sn * inv;
    bx = -sn * inv;
    by = cs * inv;
    Xc = (c->cx - s->x0) * s->ppm;
    Yc = (c->cy - s->y0) * s->ppm;
    dX = (int64_t)floor(ax * 65536.0 + 0.5);
    dY = (int64_t)floor(ay * 65536.0 + 0.5);

    /* Gains on a grid every 16 pixels: the global light, cloud shadows
     * (on the ground, so found in world coordinates) and vignetting. */
    for (int b = 0; b < gh; b++)
        for (int a = 0; a < gw; a++) {
            double i = a * 16.0, j = b * 16.0, x, y, shade = 1.0, vr;
            double t = (frame - 1) / s->cfg.fps;
            int32_t *g = s->gain_grid + ((size_t)b * gw + a) * 3;

            cam_image_to_world(s, c, i, j, &x, &y);
            for (int q = 0; q < N_CLOUDS; q++) {
                const cloud *cl = &s->clouds[q];
                double ux = (x - cl->x - cl->vx * t) / cl->rx;
                double uy = (y - cl->y - cl->vy * t) / cl->ry;
                double r2 = ux * ux + uy * uy;

                if (r2 < 1.0)
                    shade *= 1.0 - cl->depth * smooth01((1.0 - r2) / 0.6);
            }
            vr = ((i - s->ci) * (i - s->ci) + (j - s->cj) * (j - s->cj)) /
                 (s->ci * s->ci + s->cj * s->cj);
            shade *= 1.0 - 0.07 * L * vr;
            for (int k = 0; k < 3; k++)
                g[k] = (int32_t)floor(c->gain[k] * shade * 16384.0 + 0.5);
        }

    for (int j = 0; j < H; j++) {
        uint8_t *o = out + (size_t)j * stride;
        double Xr = Xc + (0 - s->ci) * ax + (j - s->cj) * bx;
        double Yr = Yc + (0 - s->ci) * ay + (j - s->cj) * by;
        int64_t X = (int64_t)floor(Xr * 65536.0 + 0.5);
        int64_t Y = (int64_t)floor(Yr * 65536.0 + 0.5);
        int gb = j >> 4, fy = j & 15;
        int32_t *rg = s->row_gain;

        for (int a = 0; a < gw; a++)
            for (int k = 0; k < 3; k++) {
                int32_t g0 = s->gain_grid[((size_t)gb * gw + a) * 3 + k];
                int32_t g1 = s->gain_grid[((size_t)(gb + 1 < gh ? gb + 1 : gb)
                                           * gw + a) * 3 + k];

                rg[a * 3 + k] = g0 * (16 - fy) + g1 * fy;   /* 2.18 */
            }
        for (int i = 0; i < W; i++, X += dX, Y += dY) {
            int64_t xi = X >> 16, yi = Y >> 16;
            int fx = (int)((X >> 8) & 255), fyy = (int)((Y >> 8) & 255);
            int ga = i >> 4, gf = i & 15;
            const uint8_t *p0, *p1;
            int32_t n3[3];
            uint64_t bits;

            if (xi < 0) {
                xi = 0;
                fx = 0;
            } else if (xi >= rw - 1) {
                xi = rw - 2;
                fx = 255;
            }
            if (yi < 0) {
                yi = 0;
                fyy = 0;
            } else if (yi >= rh - 1) {
                yi = rh - 2;
                fyy = 255;
            }
            p0 = src + ((size_t)yi * rw + (size_t)xi) * 3;
            p1 = p0 + (size_t)rw * 3;
            /* Sensor noise: three table samples from one hash. */
            st += 0x9e3779b97f4a7c15ull;
            bits = fmix(st);
            n3[0] = s->noise_tab[bits & 0xffff];
            n3[1] = s->noise_tab[(bits >> 16) & 0xffff];
            n3[2] = s->noise_tab[(bits >> 32) & 0xffff];
            for (int k = 0; k < 3; k++) {
                int top = p0[k] * (256 - fx) + p0[k + 3] * fx;
                int bot = p1[k] * (256 - fx) + p1[k + 3] * fx;
                int32_t val = (top * (256 - fyy) + bot * fyy) >> 8;  /* 8.8 */
                int32_t g = (rg[ga * 3 + k] * (16 - gf) +
                             rg[(ga + 1) * 3 + k] * gf) >> 8;        /* 2.14 */
                int32_t vv = (int32_t)(((int64_t)val * g) >> 14) + n3[k];

                vv = (vv + 128) >> 8;
                o[3 * i + k] = (uint8_t)(vv < 0 ? 0 : vv > 255 ? 255 : vv);
            }
        }
    }
}

/* ---------------------------------------------------------------------- */
/* Public API                                                               */

static int
default_template_size(int w, int h)
{
    int n = (w + 320) / 640, side = w < h ? w : h;

    n = 16 * (n < 1 ? 1 : n);
    if (n > side)
        n = side;
    return n > 255 ? 255 : n;
}

/* Runs the traffic from the start to frame 1. */
static void
traffic_to_frame1(scene *s, traffic *tr)
{
    traffic_reset(s, tr);
    while (tr->step < s->frame1_step)
        traffic_step(s, tr);
}

static const vehicle *
find_target(const traffic *tr)
{
    for (int i = 0; i < tr->nv; i++)
        if (tr->v[i].active && tr->v[i].target)
            return &tr->v[i];
    return NULL;
}

int
scene_new(const scene_config *cfg, scene **out, char *err, size_t errlen)
{
    scene *s;
    double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
    int mid;
    int64_t nkey;
    double L;

    if (out == NULL)
        return fail(err, errlen, "scene_new: out is NULL");
    *out = NULL;
    if (cfg == NULL)
        return fail(err, errlen, "scene_new: cfg is NULL");
    if (check_config(cfg, err, errlen) < 0)
        return -1;
    s = calloc(1, sizeof *s);
    if (s == NULL)
        return fail(err, errlen, "out of memory");
    s->cfg = *cfg;
    if (s->cfg.jitter < 0.0)
        s->cfg.jitter = cfg->width / 40.0;
    if (s->cfg.drift < 0.0)
        s->cfg.drift = cfg->width / 32.0;
    s->ppm = cfg->width * cfg->vehicle_scale / 54.0;
    s->tsize = cfg->template_size ? cfg->template_size :
        default_template_size(cfg->width, cfg->height);
    s->ci = (cfg->width - 1) / 2.0;
    s->cj = (cfg->height - 1) / 2.0;
    s->nsub = (int)ceil(30.0 / cfg->fps - 1e-9);
    if (s->nsub < 1)
        s->nsub = 1;
    s->dt = 1.0 / (cfg->fps * s->nsub);
    s->occ_tree = -1;
    s->uturn_path = -1;
    switch (cfg->scenario) {
    case SCENE_UTURN:
        s->home_x = 0.0;
        s->home_y = (LANE_OUT - LANE_IN) / 2;
        break;
    case SCENE_SINGLE:
        s->home_x = -(cfg->width / s->ppm / 2 + 25.0);
        s->home_y = LANE_OUT;
        break;
    default:
        s->home_x = 0.0;
        s->home_y = 0.0;
        break;
    }

    s->cams = malloc((size_t)cfg->frames * sizeof *s->cams);
    if (s->cams == NULL) {
        scene_free(s);
        return fail(err, errlen, "out of memory");
    }
    make_cameras(s);
    /* The raster covers every view of the clip, plus a margin for the
     * bilinear taps. */
    for (int f = 0; f < cfg->frames; f++)
        for (int q = 0; q < 4; q++) {
            double x, y;

            cam_image_to_world(s, &s->cams[f], (q & 1) ? cfg->width : -1.0,
                               (q & 2) ? cfg->height : -1.0, &x, &y);
            minx = x < minx ? x : minx;
            maxx = x > maxx ? x : maxx;
            miny = y < miny ? y : miny;
            maxy = y > maxy ? y : maxy;
        }
    s->x0 = floor(minx * s->ppm - 3.0) / s->ppm;
    s->y0 = floor(miny * s->ppm - 3.0) / s->ppm;
    s->rw = (int)ceil((maxx - s->x0) * s->ppm) + 4;
    s->rh = (int)ceil((maxy - s->y0) * s->ppm) + 4;
    if ((double)s->rw * s->rh > 400e6) {
        scene_free(s);
        return fail(err, errlen, "the camera's motion needs a %dx%d world "
                    "raster: too large", s->rw, s->rh);
    }
    s->bg = malloc((size_t)s->rw * s->rh * 3);
    s->work = malloc((size_t)s->rw * s->rh * 3);
    s->treel = calloc((size_t)s->rw * s->rh, 4);
    s->gw = (cfg->width + 15) / 16 + 2;
    s->gh = (cfg->height + 15) / 16 + 2;
    s->gain_grid = malloc((size_t)s->gw * s->gh * 3 * sizeof(int32_t));
    s->row_gain = malloc((size_t)s->gw * 3 * sizeof(int32_t));
    s->noise_tab = malloc(65536 * sizeof(int32_t));
    if (s->bg == NULL || s->work == NULL || s->treel == NULL ||
        s->gain_grid == NULL || s->row_gain == NULL || s->noise_tab == NULL) {
        scene_free(s);
        return fail(err, errlen, "out of memory");
    }

    /* Vehicles enter out of sight: 1.6 half-diagonals of the view from
     * the hover point, plus 30 m, which covers the drift, the zoom and
     * gusts up to a fifth of the width; farther only if the camera's
     * motion needs it (the same traffic then for every jitter below). */
    {
        double hd = sqrt((double)cfg->width * cfg->width +
                         (double)cfg->height * cfg->height) / 2 / s->ppm;
        double ex = fabs(s->x0) > fabs(s->x0 + s->rw / s->ppm) ?
            fabs(s->x0) : fabs(s->x0 + s->rw / s->ppm);
        double ey = fabs(s->y0) > fabs(s->y0 + s->rh / s->ppm) ?
            fabs(s->y0) : fabs(s->y0 + s->rh / s->ppm);
        double need = (ex > ey ? ex : ey) + 15.0;

        s->spawn_ew = fabs(s->home_x) + 1.6 * hd + 30.0;
        if (need > s->spawn_ew)
            s->spawn_ew = need;
        s->spawn_ns = s->spawn_ew;
    }
    build_paths(s);
    switch (cfg->scenario) {
    case SCENE_UTURN:
        s->target_path = find_path(s, L_E0, MOVE_UTURN);
        break;
    case SCENE_SINGLE:
        /* The outer lane, next to the curb and its trees. */
        s->target_path = find_path(s, L_W1, MOVE_THROUGH);
        break;
    default:
        s->target_path = find_path(s, L_W0, MOVE_THROUGH);
        break;
    }
    if (cfg->scenario == SCENE_TRAFFIC)
        s->uturn_path = find_path(s, L_E0, MOVE_UTURN);
    if (cfg->scenario == SCENE_SINGLE) {
        /* The key point: abreast of the hover point. */
        path *p = &s->paths[s->target_path];

        p->s_key = s->home_x - p->seg[0].x0;
    }

    /* Timing: the target reaches its key point at the middle frame when
     * nothing holds it up; the light turns green for it 9 s before it
     * crosses its stop line.  Frame 1 comes after 45 s of traffic (so that
     * the roads are full) and after the target's entry if need be. */
    mid = (cfg->frames + 1) / 2;
    nkey = free_steps_to_key(s, s->target_path);
    {
        int64_t warm = (int64_t)ceil(45.0 / s->dt);
        int64_t before = nkey - (int64_t)(mid - 1) * s->nsub;
        const path *p = &s->paths[s->target_path];
        vehicle v;
        int64_t nstop = 0;

        s->frame1_step = warm + (before > 0 ? before : 0);
        s->target_step = s->frame1_step + (int64_t)(mid - 1) * s->nsub - nkey;
        /* Steps from entry to the stop line, free driving. */
        make_target(&v);
        v.path = s->target_path;
        v.s = v.len / 2;
        v.v = v.v0;
        while (v.s + v.len / 2 < p->s_stop && nstop < 100000000) {
            double nv = v.v + idm_acc(&v, desired_speed(p, &v), 1e9, 0) *
                        s->dt;

            v.v = nv > 0.0 ? nv : 0.0;
            v.s += v.v * s->dt;
            nstop++;
        }
        s->signal_offset = (double)(s->target_step + nstop) * s->dt - 9.0;
    }

    make_layout(s, s->x0, s->y0, s->x0 + s->rw / s->ppm,
                s->y0 + s->rh / s->ppm);

    /* A first run of the traffic: where the target is in view, where it
     * passes its key point, and where the occlusion tree must go. */
    memset(&s->target, 0, sizeof s->target);
    s->target.colour = SCENE_SATURATED;
    s->target.kind = SCENE_CAR;
    {
        traffic *tr = &s->tr;
        double kx = 0, ky = 0, khx = 1, khy = 0;
        bool seen_key = false;

        traffic_to_frame1(s, tr);
        for (int f = 1; f <= cfg->frames; f++) {
            const vehicle *tv;

            if (f > 1)
                for (int k = 0; k < s->nsub; k++)
                    traffic_step(s, tr);
            tv = find_target(tr);
            if (tv == NULL) {
                if (tr->target_done)
                    break;
                continue;
            }
            {
                double l, t, r, b, cx, cy;

                body_image_box(s, &s->cams[f - 1], tv, &l, &t, &r, &b, &cx,
                               &cy);
                if (box_in_view(s, l, t, r, b)) {
                    if (s->target.first_frame == 0)
                        s->target.first_frame = f;
                    s->target.last_frame = f;
                }
                if (!seen_key && tv->s >= s->paths[tv->path].s_key) {
                    seen_key = true;
                    s->target.key_frame = f;
                    s->target.key_x = cx;
                    s->target.key_y = cy;
                    kx = tv->x;
                    ky = tv->y;
                    khx = tv->hx;
                    khy = tv->hy;
                }
            }
        }
        if (seen_key)
            place_occlusion_tree(s, kx, ky, khx, khy, s->target.key_frame);
        s->target.occlusion = s->occ_tree >= 0 ? s->occ_achieved : 0.0;
    }
    if (s->oom) {
        scene_free(s);
        return fail(err, errlen, "out of memory");
    }

    paint_world(s);

    /* Clouds, the noise table. */
    {
        rng r;
        double vx, vy;

        rng_init(&r, cfg->seed, STREAM_LIGHT);
        L = cfg->lighting;
        vx = rng_range(&r, 1.0, 2.5);
        vy = rng_range(&r, -1.0, 1.0);
        for (int q = 0; q < N_CLOUDS; q++) {
            cloud *cl = &s->clouds[q];

            cl->rx = rng_range(&r, 20.0, 45.0);
            cl->ry = cl->rx * rng_range(&r, 0.5, 0.9);
            cl->x = s->home_x + rng_range(&r, -60.0, 40.0);
            cl->y = s->home_y + rng_range(&r, -40.0, 40.0);
            cl->vx = vx;
            cl->vy = vy;
            cl->depth = clampd(L * rng_range(&r, 0.12, 0.25), 0.0, 0.8);
        }
        rng_init(&r, cfg->seed, STREAM_NOISE);
        /* Near Gaussian: the sum of 12 uniforms, less 6. */
        for (int i = 0; i < 65536; i++) {
            double z = -6.0;

            for (int k = 0; k < 12; k++)
                z += rng_unit(&r);
            s->noise_tab[i] = (int32_t)floor(z * cfg->noise * 256.0 + 0.5);
        }
    }

    /* The run that renders. */
    traffic_to_frame1(s, &s->tr);
    s->next_id = 2;
    s->frame = 0;
    *out = s;
    return 0;
}

void
scene_free(scene *s)
{
    if (s == NULL)
        return;
    free(s->cams);
    free(s->items);
    free(s->trees);
    free(s->bg);
    free(s->work);
    free(s->treel);
    free(s->gain_grid);
    free(s->row_gain);
    free(s->noise_tab);
    free(s);
}

static int
box_cmp(const void *a, const void *b)
{
    const scene_box *x = a, *y = b;

    return (x->id > y->id) - (x->id < y->id);
}

int
scene_next(scene *s, uint8_t *rgb, int stride, scene_box *boxes,
           int max_boxes)
{
    traffic *tr;
    const cam *c;
    int count = 0, order[MAX_VEH], norder = 0;
    scene_box tmp[MAX_VEH];

    if (s == NULL || s->frame >= s->cfg.frames)
        return -1;
    if (rgb != NULL && stride < s->cfg.width * 3)
        return -1;
    tr = &s->tr;
    if (s->frame > 0)
        for (int k = 0; k < s->nsub; k++)
            traffic_step(s, tr);
    s->frame++;
    c = &s->cams[s->frame - 1];

    /* Restore what the last frame's vehicles covered. */
    for (int n = 0; n < s->ndirty; n++) {
        const int *r = s->dirty[n];

        for (int Y = r[1]; Y < r[3]; Y++)
            memcpy(s->work + ((size_t)Y * s->rw + r[0]) * 3,
                   s->bg + ((size_t)Y * s->rw + r[0]) * 3,
                   (size_t)(r[2] - r[0]) * 3);
    }
    s->ndirty = 0;

    /* Which vehicles are in view; ids for the newcomers (the target is 1)
     * in order of their spawn. */
    for (int i = 0; i < tr->nv; i++) {
        vehicle *v = &tr->v[i];
        double l, t, r, b, cx, cy;

        if (!v->active)
            continue;
        body_image_box(s, c, v, &l, &t, &r, &b, &cx, &cy);
        if (!box_in_view(s, l, t, r, b))
            continue;
        if (v->id == 0)
            order[norder++] = i;
        {
            scene_box *bx = &tmp[count++];

            memset(bx, 0, sizeof *bx);
            bx->left = l < -0.5 ? -0.5 : l;
            bx->top = t < -0.5 ? -0.5 : t;
            bx->width = (r > s->cfg.width - 0.5 ? s->cfg.width - 0.5 : r) -
                        bx->left;
            bx->height = (b > s->cfg.height - 0.5 ? s->cfg.height - 0.5 : b) -
                         bx->top;
            bx->cx = cx;
            bx->cy = cy;
            bx->colour = v->colour;
            bx->kind = v->kind;
            bx->x_m = v->x;
            bx->y_m = v->y;
            bx->heading = atan2_poly(v->hy, v->hx);
            bx->speed = v->v;
            bx->length_m = v->len;
            bx->width_m = v->wid;
            bx->id = i;   /* the slot, for now */
        }
    }
    /* Newcomers by spawn order (serial), the target first. */
    for (int a = 1; a < norder; a++)
        for (int b = a; b > 0; b--) {
            const vehicle *p = &tr->v[order[b - 1]], *q = &tr->v[order[b]];
            bool swap = q->target || (!p->target && q->serial < p->serial);

            if (!swap)
                break;
            {
                int t = order[b - 1];

                order[b - 1] = order[b];
                order[b] = t;
            }
        }
    for (int a = 0; a < norder; a++) {
        vehicle *v = &tr->v[order[a]];

        v->id = v->target ? 1 : s->next_id++;
    }

    /* Shadows, then bodies (with the visible counts). */
    for (int i = 0; i < tr->nv; i++)
        if (tr->v[i].active)
            draw_vehicle(s, c, &tr->v[i], 0, NULL, NULL);
    for (int i = 0; i < tr->nv; i++) {
        vehicle *v = &tr->v[i];
        int total, vis, n;

        if (!v->active)
            continue;
        for (n = 0; n < count && tmp[n].id != i; n++)
            ;
        if (n == count) {
            draw_vehicle(s, c, v, 1, NULL, NULL);
            continue;
        }
        draw_vehicle(s, c, v, 1, &total, &vis);
        tmp[n].visible = total > 0 ? (double)vis / total : 0.0;
    }
    for (int n = 0; n < count; n++)
        tmp[n].id = tr->v[tmp[n].id].id;
    qsort(tmp, (size_t)count, sizeof tmp[0], box_cmp);
    for (int n = 0; n < count && n < max_boxes && boxes != NULL; n++)
        boxes[n] = tmp[n];
    if (rgb != NULL)
        render_image(s, c, rgb, stride, s->frame);
    return count;
}

int
scene_frame(const scene *s)
{
    return s != NULL ? s->frame : 0;
}

void
scene_get_camera(const scene *s, scene_camera *out)
{
    const cam *c, *p;
    double i, j;

    if (s == NULL || out == NULL)
        return;
    c = &s->cams[s->frame > 0 ? s->frame - 1 : 0];
    out->x_m = c->cx;
    out->y_m = c->cy;
    out->angle = c->angle;
    out->zoom = c->zoom;
    out->motion_x = out->motion_y = 0.0;
    if (s->frame > 1) {
        p = &s->cams[s->frame - 2];
        cam_world_to_image(s, c, p->cx, p->cy, &i, &j);
        out->motion_x = i - s->ci;
        out->motion_y = j - s->cj;
    }
}

void
scene_get_target(const scene *s, scene_target *out)
{
    if (s != NULL && out != NULL)
        *out = s->target;
}

double
scene_pixels_per_metre(const scene *s)
{
    return s != NULL ? s->ppm : 0.0;
}

int
scene_template_size(const scene *s)
{
    return s != NULL ? s->tsize : 0;
}

void
scene_world_to_image(const scene *s, double x_m, double y_m, double *x,
                     double *y)
{
    if (s == NULL || x == NULL || y == NULL)
        return;
    cam_world_to_image(s, &s->cams[s->frame > 0 ? s->frame - 1 : 0], x_m, y_m,
                       x, y);
}

/* Two decimals without "-0.00". */
static double
tidy(double v, double q)
{
    return fabs(v) < q ? 0.0 : v;
}

int
scene_write_truth(FILE *f, int frame, const scene_box *boxes, int n)
{
    if (f == NULL || (boxes == NULL && n > 0))
        return -1;
    for (int i = 0; i < n; i++) {
        const scene_box *b = &boxes[i];

        if (fprintf(f, "%d,%d,%.2f,%.2f,%.2f,%.2f,%.3f,%.2f,%.2f,%s\n", frame,
                    b->id, tidy(b->left, 0.005), tidy(b->top, 0.005),
                    tidy(b->width, 0.005), tidy(b->height, 0.005),
                    tidy(b->visible, 0.0005), tidy(b->cx, 0.005),
                    tidy(b->cy, 0.005), scene_colour_name(b->colour)) < 0)
            return -1;
    }
    return 0;
}
