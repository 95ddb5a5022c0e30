/* The synthetic aerial scene, part 4 of 6: painting the world raster
 * (ground, road markings, the lots, shadows, trees) and the tree that
 * occludes the target. */
#include "scene-private.h"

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
    lump = t->r * (0.8 + 0.22 * scn_vnoise(t->seed, x * 0.9, y * 0.9) +
                   0.1 * scn_vnoise(t->seed + 1, x * 2.6, y * 2.6));
    edge = (lump - d) * s->ppm / 1.5 + 0.5;
    return scn_clampd(edge, 0.0, 1.0);
}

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
    uint64_t sd = scn_hash2(s->cfg.seed, STREAM_TEXTURE);
    double ax = fabs(x), ay = fabs(y), depth = block_depth(x, y);
    double g = scn_grain(sd, X, Y);

    if (depth < 0.0) {
        /* Asphalt: large patches, fine texture, grain. */
        double v = 94.0 +
                   14.0 * (scn_fbm(sd + 11, x / 5.0, y / 5.0, 2) - 0.5) +
                   7.0 * (scn_vnoise(sd + 13, x * 2.5, y * 2.5) - 0.5) +
                   5.0 * g;
        double m = 0.0, px = 1.0 / s->ppm;
        const double mc[3] = { 212, 212, 206 };
        bool on_ew = ay <= EW_HALF, on_ns = ax <= NS_HALF;

        /* Oil down the middle of each lane near the stop lines. */
        if (on_ew && ax > STOP_EW && ax < STOP_EW + 25.0) {
            double l = fabs(ay - LANE_IN) < fabs(ay - LANE_OUT) ?
                fabs(ay - LANE_IN) : fabs(ay - LANE_OUT);

            v -= 7.0 * scn_smooth01(1.0 - l / 0.6) *
                 (1.0 - (ax - STOP_EW) / 25.0);
        }
        if (on_ns && ay > STOP_NS && ay < STOP_NS + 25.0)
            v -= 7.0 * scn_smooth01(1.0 - fabs(ax - LANE_IN) / 0.6) *
                 (1.0 - (ay - STOP_NS) / 25.0);
        c[0] = v;
        c[1] = v;
        c[2] = v + 3.0;
        /* Marks, antialiased: coverage of a band |d| < w / 2. */
#define BAND(d, w) scn_clampd(((w) / 2 - fabs(d)) / px + 0.5, 0.0, 1.0)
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
            double wear = 0.55 + 0.45 * scn_fbm(sd + 17, x * 1.7, y * 1.7, 2);

            m = scn_clampd(m, 0.0, 1.0) * wear;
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
        double v = 166.0 +
                   10.0 * (scn_fbm(sd + 21, x / 3.0, y / 3.0, 2) - 0.5) +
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
        double p = scn_fbm(sd + 31, x / 7.0, y / 7.0, 3);
        double f = scn_vnoise(sd + 37, x * 3.0, y * 3.0) - 0.5;
        double lush = scn_smooth01((p - 0.35) / 0.4);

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
        px[k] = scn_to8(px[k] * f);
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
    double g = scn_grain(sd, X, Y), hl = it->box.hl, hw = it->box.hw;

    switch (it->type) {
    case ITEM_DRIVEWAY: {
        double k = 158.0 + 8.0 * (scn_fbm(sd, x / 2.0, y / 2.0, 2) - 0.5) +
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
            double w = scn_vnoise(sd, x * 2.0, y * 2.0);

            c[0] = 70 - 30 * deep + 20 * w;
            c[1] = 170 - 40 * deep + 20 * w;
            c[2] = 205 - 25 * deep + 15 * w;
        }
        break;
    }
    case ITEM_HEDGE: {
        double n = scn_vnoise(sd, x * 2.5, y * 2.5);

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
                       6.0 * (scn_vnoise(sd, x * 1.5, y * 1.5) - 0.5);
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
                   scn_vnoise(sd, x * 1.3, y * 1.3)) + 5.0 * g;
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
        scn_obox_bounds(&it->box, &bx0, &by0, &bx1, &by1);
        if (!raster_rect(s, bx0, by0, bx1, by1, 0.2, &X0, &Y0, &X1, &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;
            uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm, u, v, d, cov, c[3];
                uint8_t *px = row + (size_t)X * 3;

                scn_obox_local(&it->box, x, y, &u, &v);
                d = scn_rbox_sdf(u, v, it->box.hl, it->box.hw, it->box.r);
                cov = scn_clampd(0.5 - d * s->ppm, 0.0, 1.0);
                if (cov <= 0.0)
                    continue;
                item_colour(s, it, x, y, u, v, d, X, Y, c);
                for (int k = 0; k < 3; k++)
                    px[k] = scn_to8(px[k] + (c[k] - px[k]) * cov);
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
        scn_hull_of(px, py, 8, &h);
        depth = it->type == ITEM_HEDGE ? 0.4 : it->type == ITEM_TOY ||
            it->type == ITEM_TRAMPOLINE ? 0.35 : 0.48;
        scn_obox_bounds(&it->box, &bx0, &by0, &bx1, &by1);
        if (!raster_rect(s, bx0 + (ox < 0 ? ox : 0), by0 + (oy < 0 ? oy : 0),
                         bx1 + (ox > 0 ? ox : 0), by1 + (oy > 0 ? oy : 0),
                         0.3, &X0, &Y0, &X1, &Y1))
            continue;
        for (int Y = Y0; Y < Y1; Y++) {
            double y = s->y0 + Y / s->ppm;
            uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

            for (int X = X0; X < X1; X++) {
                double x = s->x0 + X / s->ppm;
                double best = scn_hull_sdf(&h, x, y) - b->r;

                if (best < 0.1)
                    darken(row + (size_t)X * 3,
                           1.0 - depth * scn_clampd(0.5 - best * s->ppm / 1.5,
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
                    double dap = scn_vnoise(t->seed + 5, x * 1.8, y * 1.8);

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
                leaf = scn_fbm(t->seed + 9, x * 1.4, y * 1.4, 3);
                {
                    double sh = scn_vnoise(t->seed + 9, x * 1.4 + 0.35,
                                           y * 1.4 - 0.4);
                    double k = 0.74 + 0.28 * lit + 0.7 * (leaf - 0.5) +
                               0.35 * (leaf - sh);

                    if (leaf < 0.33)
                        k *= 0.75;
                    k *= 1.0 - 0.25 * scn_smooth01((dx * dx + dy * dy - 0.6) /
                                                   0.5);
                    for (int q = 0; q < 3; q++)
                        c[q] = t->col[q] * k + 4.0 * scn_grain(t->seed, X, Y);
                    vegetation(s, c);
                }
                /* Over other crowns: the new one on top. */
                na = a * 255.0;
                for (int k = 0; k < 3; k++)
                    tl[k] = scn_to8(c[k] * a + tl[k] * (1.0 - a));
                tl[3] = scn_to8(na + tl[3] * (1.0 - a));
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

            scn_cam_image_to_world(s, c, i0 + a, j0 + b, &x, &y);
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
void
scn_place_occlusion_tree(scene *s, double tx, double ty, double hx, double hy,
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
    scn_rng_init(&r, s->cfg.seed, STREAM_LAYOUT + 50);
    scn_cam_world_to_image(s, c, tx, ty, &ci, &cj);
    i0 = (int)floor(ci + 0.5) - n / 2;
    j0 = (int)floor(cj + 0.5) - n / 2;
    tm = n / (s->ppm * c->zoom);
    for (int k = 0; k < 16; k++) {
        double sn, cs, dx, dy;

        /* From the right of the heading round. */
        scn_sin_cos(2.0 * PI * k / 16, &sn, &cs);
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
    t = scn_new_tree(s, tx, ty, 3.0, &r);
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

void
scn_paint_world(scene *s)
{
    for (int Y = 0; Y < s->rh; Y++) {
        double y = s->y0 + Y / s->ppm;
        uint8_t *row = s->bg + (size_t)Y * s->rw * 3;

        for (int X = 0; X < s->rw; X++) {
            double c[3];

            ground_colour(s, s->x0 + X / s->ppm, y, X, Y, c);
            row[3 * X] = scn_to8(c[0]);
            row[3 * X + 1] = scn_to8(c[1]);
            row[3 * X + 2] = scn_to8(c[2]);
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

