/* The synthetic aerial scene, part 2 of 6: the road network (lanes and
 * paths through the junction) and its traffic (signals, vehicles, car
 * following), and where a vehicle's body is in the image. */
#include "scene-private.h"

/* ---------------------------------------------------------------------- */
/* Paths                                                                    */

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
    t = scn_clampd(s - g->s0, -1e3, g->len + 1e3);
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

            scn_sin_cos(g->sign * a, &sn, &cs);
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

        scn_sin_cos(g->sign * t / g->r, &sn, &cs);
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

void
scn_build_paths(scene *s)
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

int
scn_find_path(const scene *s, int entry, int move)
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
        p = paint_sat[scn_rng_below(r, (int)(sizeof paint_sat /
                                             sizeof paint_sat[0]))];
        break;
    case SCENE_GREY:
        p = paint_grey[scn_rng_below(r, (int)(sizeof paint_grey /
                                              sizeof paint_grey[0]))];
        break;
    case SCENE_WHITE:
        p = paint_white[scn_rng_below(r, (int)(sizeof paint_white /
                                               sizeof paint_white[0]))];
        break;
    default:
        p = paint_black[scn_rng_below(r, (int)(sizeof paint_black /
                                               sizeof paint_black[0]))];
        break;
    }
    memcpy(out, p, 3 * sizeof *out);
}

static scene_colour
pick_class(rng *r)
{
    double u = scn_rng_unit(r);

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
    scn_rng_init(&r, scn_hash2(s->cfg.seed, (uint64_t)serial), STREAM_VEHICLE);
    v->serial = serial;
    u = scn_rng_unit(&r);
    if (main_road)
        v->kind = u < 0.84 ? SCENE_CAR : u < 0.92 ? SCENE_VAN :
            u < 0.96 ? SCENE_BUS : SCENE_TRUCK;
    else
        v->kind = u < 0.9 ? SCENE_CAR : SCENE_VAN;
    v->colour = pick_class(&r);
    switch (v->kind) {
    case SCENE_CAR:
        v->len = scn_rng_range(&r, 3.9, 4.9);
        v->wid = scn_rng_range(&r, 1.75, 1.95);
        v->height = 1.45;
        break;
    case SCENE_VAN:
        v->len = scn_rng_range(&r, 5.0, 5.6);
        v->wid = 2.0;
        v->height = 2.1;
        break;
    case SCENE_BUS:
        v->len = 12.0;
        v->wid = 2.55;
        v->height = 3.1;
        /* City buses: white, yellow or red. */
        u = scn_rng_unit(&r);
        v->colour = u < 0.5 ? SCENE_WHITE : SCENE_SATURATED;
        break;
    default:
        v->len = scn_rng_range(&r, 8.5, 10.0);
        v->wid = 2.5;
        v->height = 3.4;
        u = scn_rng_unit(&r);
        v->colour = u < 0.6 ? SCENE_WHITE : u < 0.8 ? SCENE_GREY :
            SCENE_SATURATED;
        break;
    }
    pick_paint(&r, v->colour, v->paint);
    if (v->kind == SCENE_BUS && v->colour == SCENE_SATURATED) {
        static const double bus[2][3] = { { 225, 185, 35 }, { 175, 28, 30 } };

        memcpy(v->paint, bus[scn_rng_below(&r, 2)], sizeof v->paint);
    }
    /* Truck cabs have their own colour. */
    pick_paint(&r, pick_class(&r), v->paint2);
    v->style = (unsigned)(scn_rng_next(&r) & 7u);
    /* Drivers: a fifth follow closely. */
    v->v0 = v->kind == SCENE_CAR || v->kind == SCENE_VAN ?
        scn_rng_range(&r, 11.0, 14.0) : scn_rng_range(&r, 9.5, 11.5);
    if (scn_rng_chance(&r, 0.2)) {
        v->T = scn_rng_range(&r, 0.55, 0.8);
        v->s0 = scn_rng_range(&r, 1.0, 1.5);
    } else {
        v->T = scn_rng_range(&r, 1.0, 1.6);
        v->s0 = scn_rng_range(&r, 1.6, 2.5);
    }
    v->a = v->kind == SCENE_CAR ? scn_rng_range(&r, 1.4, 2.3) :
        scn_rng_range(&r, 0.9, 1.3);
    v->b = scn_rng_range(&r, 2.0, 3.0);
    /* The saturated palette repaints, from a stream of its own, so that
     * every draw above (and the traffic) stays as in the mixed one. */
    if (s->cfg.palette == SCENE_PALETTE_SATURATED) {
        scn_rng_init(&r, scn_hash2(s->cfg.seed, (uint64_t)serial),
                     STREAM_PALETTE);
        if (v->colour != SCENE_SATURATED) {
            v->colour = SCENE_SATURATED;
            pick_paint(&r, SCENE_SATURATED, v->paint);
        }
        pick_paint(&r, SCENE_SATURATED, v->paint2);
    }
}

/* The target: a red sedan with a calm driver. */
void
scn_make_target(vehicle *v)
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
double
scn_desired_speed(const path *p, const vehicle *v)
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

double
scn_idm_acc(const vehicle *v, double vd, double gap, double lead_v)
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
bool
scn_spawn(scene *s, traffic *tr, vehicle *proto, int pathi)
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
    double u = scn_rng_unit(r);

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

void
scn_traffic_reset(scene *s, traffic *tr)
{
    double hw[N_ENTRY];

    memset(tr, 0, sizeof *tr);
    base_headways(s, hw);
    for (int e = 0; e < N_ENTRY; e++) {
        arrivals *a = &tr->arr[e];

        scn_rng_init(&a->r, scn_hash2(s->cfg.seed, (uint64_t)e),
                     STREAM_TRAFFIC);
        a->mean = s->cfg.traffic > 0.0 && hw[e] > 0.0 ?
            hw[e] / s->cfg.traffic : 0.0;
        a->next = a->mean > 0.0 ? scn_rng_range(&a->r, 0.0, a->mean) : 1e300;
    }
    tr->serial = 0;
}

/* One simulation step. */
void
scn_traffic_step(scene *s, traffic *tr)
{
    double t = (double)tr->step * s->dt, dt = s->dt;
    double tt = (double)s->target_step * s->dt;
    int target_entry = s->paths[s->target_path].entry;

    /* Arrivals: the target at its step; others by lane, none on the
     * target's lane for 35 s before it (so nothing holds it up) and the
     * next one right behind it. */
    if (!tr->target_done && tr->step >= s->target_step) {
        vehicle v;

        scn_make_target(&v);
        if (scn_spawn(s, tr, &v, s->target_path))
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
            scn_rng_init(&mr, scn_hash2(s->cfg.seed, (uint64_t)tr->serial + 1),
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
            pi = scn_find_path(s, e, move);
            if (scn_spawn(s, tr, &v, pi)) {
                tr->uturn_forced |= forced;
                tr->serial++;
                a->next = t + 1.2 + (a->mean - 1.2) *
                    (scn_rng_unit(&a->r) + scn_rng_unit(&a->r));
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
        v->acc = scn_idm_acc(v, scn_desired_speed(p, v), gap, lv);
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
int64_t
scn_free_steps_to_key(const scene *s, int pathi)
{
    vehicle v;
    const path *p = &s->paths[pathi];
    int64_t n = 0;

    scn_make_target(&v);
    v.path = pathi;
    v.s = v.len / 2;
    v.v = v.v0;
    while (v.s < p->s_key && n < 100000000) {
        double nv = v.v +
                    scn_idm_acc(&v, scn_desired_speed(p, &v), 1e9, 0) * s->dt;

        v.v = nv > 0.0 ? nv : 0.0;
        v.s += v.v * s->dt;
        n++;
    }
    return n;
}

/* ---------------------------------------------------------------------- */
/* Truth geometry                                                           */

double
scn_corner_radius(const vehicle *v)
{
    return v->kind == SCENE_CAR || v->kind == SCENE_VAN ? 0.35 : 0.25;
}

/* The body's box in the image (unclipped) and its centre. */
void
scn_body_image_box(const scene *s, const cam *c, const vehicle *v, double *l,
                   double *t, double *r, double *b, double *cx, double *cy)
{
    double rc = scn_corner_radius(v);
    double hl = v->len / 2 - rc, hw = v->wid / 2 - rc;
    double k = s->ppm * c->zoom, rr = rc * k;

    scn_cam_world_to_image(s, c, v->x, v->y, cx, cy);
    *l = *t = 1e300;
    *r = *b = -1e300;
    for (int q = 0; q < 4; q++) {
        double su = (q & 1) ? 1.0 : -1.0, sv = (q & 2) ? 1.0 : -1.0;
        double x = v->x + su * hl * v->hx - sv * hw * v->hy;
        double y = v->y + su * hl * v->hy + sv * hw * v->hx;
        double i, j;

        scn_cam_world_to_image(s, c, x, y, &i, &j);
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

bool
scn_box_in_view(const scene *s, double l, double t, double r, double b)
{
    return r > -0.5 && l < s->cfg.width - 0.5 && b > -0.5 &&
           t < s->cfg.height - 0.5;
}

