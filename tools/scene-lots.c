/* The synthetic aerial scene, part 3 of 6: the layout, the lots beside
 * the roads with their buildings, pools, lawns and trees. */
#include "scene-private.h"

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

tree *
scn_new_tree(scene *s, double x, double y, double r, rng *rg)
{
    tree *t;

    if (!room_for_one(s, (void **)&s->trees, &s->captrees, s->ntrees,
                      sizeof *s->trees))
        return NULL;
    t = &s->trees[s->ntrees++];
    t->x = x;
    t->y = y;
    t->r = r;
    t->height = scn_rng_range(rg, 5.0, 10.0);
    t->col[0] = scn_rng_range(rg, 42, 72);
    t->col[1] = scn_rng_range(rg, 72, 104);
    t->col[2] = scn_rng_range(rg, 30, 48);
    t->seed = scn_rng_next(rg);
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
    double hw = L->front * scn_rng_range(r, 0.5, 0.68);
    double hd = scn_rng_range(r, 8.0, 12.0), sb = scn_rng_range(r, 3.5, 6.0);
    double side = scn_rng_chance(r, 0.5) ? 1.0 : -1.0;
    double ph = side * (L->front / 2 - hw / 2 - scn_rng_range(r, 1.0, 2.0));
    double pd = -side * (L->front / 2 - 2.6), back = sb + hd;
    double clutter = s->cfg.clutter;
    /* Each feature draws from its own stream: clutter's chances or one
     * feature's presence move nothing else. */
    uint64_t base = scn_rng_next(r);
    item *it;
    obox b;
    rng f;

    scn_rng_init(&f, base, 1);
    /* Driveway from the curb (across the sidewalk) to beside the house. */
    lot_box(L, &b, pd, (sb + 6.0 - SIDEWALK) / 2, 3.2, sb + 6.0 + SIDEWALK,
            0.3);
    if ((it = new_item(s, ITEM_DRIVEWAY)) != NULL) {
        it->box = b;
        it->seed = scn_rng_next(&f);
    }
    scn_rng_init(&f, base, 2);
    /* The house. */
    lot_box(L, &b, ph, sb + hd / 2, hw, hd, 0.05);
    if ((it = new_item(s, ITEM_HOUSE)) != NULL) {
        double u = scn_rng_unit(&f);

        it->box = b;
        it->roof = u < 0.42 ? ROOF_GABLE : u < 0.85 ? ROOF_HIP : ROOF_FLAT;
        if (scn_rng_chance(&f, 0.35 * clutter))
            memcpy(it->col, roof_sat[scn_rng_below(&f, (int)(sizeof roof_sat /
                                       sizeof roof_sat[0]))], sizeof it->col);
        else
            memcpy(it->col,
                   roof_plain[scn_rng_below(&f, (int)(sizeof roof_plain /
                                                      sizeof roof_plain[0]))],
                   sizeof it->col);
        it->height = it->roof == ROOF_FLAT ? scn_rng_range(&f, 3.5, 6.5) :
            scn_rng_range(&f, 5.0, 7.0);
        it->seed = scn_rng_next(&f);
        it->extra = (unsigned)(scn_rng_next(&f) & 15u);
        /* Solar panels are dark blue, saturated clutter too. */
        if (!scn_rng_chance(&f, clutter))
            it->extra &= ~(unsigned)EXTRA_SOLAR;
        if (it->roof == ROOF_FLAT)
            it->extra |= EXTRA_AC;
    }
    scn_rng_init(&f, base, 3);
    /* Backyard: patio, maybe a pool, a shed, a trampoline, trees. */
    lot_box(L, &b, ph, back + 1.5, hw * 0.6, 3.0, 0.1);
    if (scn_rng_chance(&f, 0.6) && (it = new_item(s, ITEM_PATIO)) != NULL) {
        it->box = b;
        it->seed = scn_rng_next(&f);
    }
    scn_rng_init(&f, base, 4);
    if (scn_rng_chance(&f, 0.4 * clutter) && L->depth - back > 10.0) {
        double pw = scn_rng_range(&f, 3.5, 5.0);
        double pl = scn_rng_range(&f, 6.0, 9.0);

        lot_box(L, &b, ph + scn_rng_range(&f, -1.5, 1.5), back + 4.0 + pw / 2,
                pl, pw, 1.0);
        if ((it = new_item(s, ITEM_POOL)) != NULL) {
            it->box = b;
            it->seed = scn_rng_next(&f);
        }
    }
    scn_rng_init(&f, base, 5);
    if (scn_rng_chance(&f, 0.5)) {
        double sw = scn_rng_range(&f, 2.2, 3.5);

        lot_box(L, &b, -side * (L->front / 2 - sw / 2 - 1.0),
                L->depth - sw / 2 - 1.0, sw, scn_rng_range(&f, 2.0, 3.0),
                0.05);
        if ((it = new_item(s, ITEM_SHED)) != NULL) {
            static const double shed_col[][3] = {
                { 140, 130, 115 }, { 90, 95, 90 }, { 150, 40, 35 },
                { 60, 110, 70 }, { 170, 165, 150 },
            };
            int k = scn_rng_chance(&f, clutter) ? scn_rng_below(&f, 5) :
                (scn_rng_chance(&f, 0.5) ? 0 : 1);

            it->box = b;
            it->roof = ROOF_FLAT;
            memcpy(it->col, shed_col[k], sizeof it->col);
            it->height = 2.3;
            it->seed = scn_rng_next(&f);
        }
    }
    scn_rng_init(&f, base, 6);
    if (scn_rng_chance(&f, 0.2 * clutter)) {
        lot_box(L, &b, -side * L->front / 4, L->depth - 6.0, 3.6, 3.6, 1.8);
        if ((it = new_item(s, ITEM_TRAMPOLINE)) != NULL) {
            it->box = b;
            it->height = 1.0;
            it->seed = scn_rng_next(&f);
        }
    }
    scn_rng_init(&f, base, 7);
    if (scn_rng_chance(&f, 0.25 * clutter)) {
        static const double toy[][3] = {
            { 220, 60, 30 }, { 230, 200, 40 }, { 40, 90, 190 },
            { 230, 120, 30 },
        };

        lot_box(L, &b, ph + scn_rng_range(&f, -3.0, 3.0), back + 2.5,
                scn_rng_range(&f, 1.2, 2.6), scn_rng_range(&f, 1.2, 2.0), 0.3);
        if ((it = new_item(s, ITEM_TOY)) != NULL) {
            it->box = b;
            memcpy(it->col, toy[scn_rng_below(&f, 4)], sizeof it->col);
            it->height = 1.5;
            it->seed = scn_rng_next(&f);
        }
    }
    scn_rng_init(&f, base, 8);
    /* A hedge on one lot line, sometimes. */
    if (scn_rng_chance(&f, 0.35)) {
        lot_box(L, &b, side * (L->front / 2 - 0.5), (sb + L->depth) / 2,
                0.9, L->depth - sb, 0.4);
        if ((it = new_item(s, ITEM_HEDGE)) != NULL) {
            it->box = b;
            it->height = 1.4;
            it->seed = scn_rng_next(&f);
        }
    }
    scn_rng_init(&f, base, 9);
    for (int k = scn_rng_below(&f, 3); k > 0; k--) {
        double tr = scn_rng_range(&f, 2.0, 4.0);
        double p = scn_rng_range(&f, -L->front / 2 + tr, L->front / 2 - tr);
        double q = scn_rng_range(&f, back + tr, L->depth - tr * 0.5);

        scn_new_tree(s, L->fx + p * L->ax + q * L->nx,
                     L->fy + p * L->ay + q * L->ny, tr, &f);
    }
    scn_rng_init(&f, base, 10);
    /* A front yard tree, away from the driveway. */
    if (scn_rng_chance(&f, 0.35)) {
        double tr = scn_rng_range(&f, 2.0, 3.5);

        scn_new_tree(s, L->fx + ph * L->ax + (sb * 0.5 + 0.5) * L->nx +
                     side * 1.5 * L->ax,
                     L->fy + ph * L->ay + (sb * 0.5 + 0.5) * L->ny +
                     side * 1.5 * L->ay, tr * 0.8, &f);
    }
    scn_rng_init(&f, base, 11);
    /* Street trees in the sidewalk, two places a lot: their crowns reach
     * over the outer lane (traffic scenario) or stay over the sidewalk and
     * lawn. */
    for (int k = 0; k < 2; k++) {
        double tr = scn_rng_range(&f, 2.6, 4.0);
        double q = street_tree_overhang ? -SIDEWALK + 1.2 :
            -SIDEWALK + tr + 0.3;
        double p = -L->front / 2 + L->front * (k + 0.5) / 2 +
                   scn_rng_range(&f, -1.5, 1.5);

        if (scn_rng_chance(&f, 0.65) && fabs(p - pd) > 2.8)
            scn_new_tree(s, L->fx + p * L->ax + q * L->nx,
                         L->fy + p * L->ay + q * L->ny, tr, &f);
    }
}

/* Lots along both roads, those that meet the area [x0, x1] x [y0, y1]
 * (metres).  Each row of lots draws its frontages from its own stream and
 * each lot its content from another, so the world is the same whatever
 * area the camera needs. */
void
scn_make_layout(scene *s, double x0, double y0, double x1, double y1)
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

        scn_rng_init(&rr, scn_hash2(s->cfg.seed, (uint64_t)row),
                     STREAM_LAYOUT);
        for (int n = 0; a < reach + 25.0; n++) {
            double w = scn_rng_range(&rr, 15.0, 20.0);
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
                scn_rng_init(&lr,
                             scn_hash2(scn_hash2(s->cfg.seed, (uint64_t)row),
                                       (uint64_t)n), STREAM_LAYOUT + 10);
                make_lot(s, &L, &lr, overhang);
            }
            a += w;
        }
    }
}

