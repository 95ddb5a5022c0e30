/* The synthetic aerial scene, part 5 of 6: the cameras, the vehicles drawn
 * into the raster, and the image (the warp from the raster, light and
 * noise). */
#include "scene-private.h"

/* ---------------------------------------------------------------------- */
/* Camera                                                                   */

/* Maps image pixels to world metres with camera c. */
void
scn_cam_image_to_world(const scene *s, const cam *c, double i, double j,
                       double *x, double *y)
{
    double sn, cs, k = s->ppm * c->zoom, di = i - s->ci, dj = j - s->cj;

    scn_sin_cos(c->angle, &sn, &cs);
    *x = c->cx + (cs * di - sn * dj) / k;
    *y = c->cy + (sn * di + cs * dj) / k;
}

void
scn_cam_world_to_image(const scene *s, const cam *c, double x, double y,
                       double *i, double *j)
{
    double sn, cs, k = s->ppm * c->zoom, dx = x - c->cx, dy = y - c->cy;

    scn_sin_cos(c->angle, &sn, &cs);
    *i = s->ci + k * (cs * dx + sn * dy);
    *j = s->cj + k * (-sn * dx + cs * dy);
}

/* The drone: hover drift (three slow sinusoids an axis), the shake (gusts
 * that move the image by exactly cfg.jitter in one frame, recovering with a
 * 0.45 s time constant, and vibration of at most a tenth of that), slow yaw
 * and zoom; and the global light.  All random numbers are drawn whatever
 * the amplitudes, so one setting changes nothing else. */
void
scn_make_cameras(scene *s)
{
    const scene_config *c = &s->cfg;
    double J = c->jitter, D = c->drift;
    double per[2][3], ph[2][3], amp[3] = { 0.55, 0.3, 0.15 };
    double yaw_amp, yaw_ph, zoom_ph, light_ph[4];
    double ox = 0.0, oy = 0.0, next_gust, tau = 0.45;
    double keep = 1.0 / (1.0 + 1.0 / (tau * c->fps));
    rng r;

    scn_rng_init(&r, c->seed, STREAM_CAMERA);
    for (int a = 0; a < 2; a++)
        for (int k = 0; k < 3; k++) {
            per[a][k] = scn_rng_range(&r, 7.0, 17.0);
            ph[a][k] = scn_rng_range(&r, 0.0, 2.0 * PI);
        }
    /* Largest yaw rate = amplitude * 2 pi / 30 s. */
    yaw_amp = c->rotation * (PI / 180.0) * 30.0 / (2.0 * PI);
    yaw_ph = scn_rng_range(&r, 0.0, 2.0 * PI);
    zoom_ph = scn_rng_range(&r, 0.0, 2.0 * PI);
    for (int k = 0; k < 4; k++)
        light_ph[k] = scn_rng_range(&r, 0.0, 2.0 * PI);
    next_gust = scn_rng_range(&r, 0.5, 2.0);

    for (int f = 0; f < c->frames; f++) {
        cam *cm = &s->cams[f];
        double t = f / c->fps, ex = 0.0, ey = 0.0, sn, cs, k, L;
        double gdir = scn_rng_range(&r, 0.0, 2.0 * PI);
        double vr = 0.1 * J * sqrt(scn_rng_unit(&r));
        double vdir = scn_rng_range(&r, 0.0, 2.0 * PI);

        if (f > 0 && t >= next_gust) {
            scn_sin_cos(gdir, &sn, &cs);
            ox += J * cs;
            oy += J * sn;
            next_gust += scn_rng_range(&r, 1.5, 4.0);
        } else if (f > 0) {
            double stx, sty, m;

            scn_sin_cos(vdir, &sn, &cs);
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
            ex += D * amp[a] *
                  scn_sin_poly(2.0 * PI * t / per[0][a] + ph[0][a]);
            ey += D * amp[a] *
                  scn_sin_poly(2.0 * PI * t / per[1][a] + ph[1][a]);
        }
        ex += ox;
        ey += oy;
        cm->angle = yaw_amp * scn_sin_poly(2.0 * PI * t / 30.0 + yaw_ph);
        cm->zoom = 1.0 + c->zoom * scn_sin_poly(2.0 * PI * t / 20.0 + zoom_ph);
        /* The world appears shifted by (ex, ey) in the image: the point at
         * the image centre is the hover point less that, in metres. */
        k = s->ppm * cm->zoom;
        scn_sin_cos(cm->angle, &sn, &cs);
        cm->cx = s->home_x - (cs * ex - sn * ey) / k;
        cm->cy = s->home_y - (sn * ex + cs * ey) / k;
        L = c->lighting;
        cm->gain[0] = cm->gain[1] = cm->gain[2] =
            1.0 + L * (0.05 * scn_sin_poly(2.0 * PI * t / 23.0 + light_ph[0]) +
                       0.025 * scn_sin_poly(2.0 * PI * t / 9.7 + light_ph[1]));
        /* Colour balance drifts too (white balance of a cheap camera). */
        cm->gain[0] *= 1.0 + L * 0.02 * scn_sin_poly(2.0 * PI * t / 31.0 +
                                                light_ph[2]);
        cm->gain[2] *= 1.0 - L * 0.02 * scn_sin_poly(2.0 * PI * t / 31.0 +
                                                light_ph[2]);
        cm->gain[1] *= 1.0 + L * 0.01 * scn_sin_poly(2.0 * PI * t / 13.0 +
                                                light_ph[3]);
    }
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
        double k = 0.55 + 0.45 * scn_clampd((-d - 0.0) / 0.11, 0.0, 1.0) * 0.3;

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

            px[k] = scn_to8(u + (c[k] - u) * cov);
        }
        return;
    }
    for (int k = 0; k < 3; k++) {
        double u = (px[k] - tl[k]) * 255.0 / (255 - a), n;

        u = scn_clampd(u, 0.0, 255.0) * mul;
        n = u + (c[k] - u) * cov;
        px[k] = scn_to8(tl[k] + (255 - a) * n / 255.0);
    }
}

/* Draws v's shadow (pass 0) or body (pass 1) into the work raster and adds
 * the drawn rectangle to the dirty list; for the body of a vehicle in view
 * (total not NULL), counts its samples and those visible (inside the
 * image, not under a crown) too. */
void
scn_draw_vehicle(scene *s, const cam *c, const vehicle *v, int pass,
                 int *total, int *visible)
{
    double rc = scn_corner_radius(v), hl = v->len / 2, hw = v->wid / 2;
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
    scn_sin_cos(c->angle, &sn, &cs);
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
                d = scn_rbox_sdf(u, w, hl + 0.1, hw + 0.1, rc + 0.1);
                cov = scn_clampd(0.5 - d * s->ppm / 2.0, 0.0, 1.0);
                if (cov <= 0.0)
                    continue;
                px = s->work + ((size_t)Y * s->rw + X) * 3;
                tl = s->treel + ((size_t)Y * s->rw + X) * 4;
                col[0] = col[1] = col[2] = 0.0;
                put_under_tree(px, tl, col, 0.0, 1.0 - 0.45 * cov);
                continue;
            }
            d = scn_rbox_sdf(u, w, hl, hw, rc);
            if (d < 0.0 && total != NULL) {
                (*total)++;
                if (in && s->treel[((size_t)Y * s->rw + X) * 4 + 3] < 128 &&
                    ii >= -0.5 && ii < W - 0.5 && jj >= -0.5 && jj < H - 0.5)
                    (*visible)++;
            }
            if (!in)
                continue;
            cov = scn_clampd(0.5 - d * s->ppm, 0.0, 1.0);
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

void
scn_render_image(scene *s, const cam *c, uint8_t *out, int stride, int frame)
{
    int W = s->cfg.width, H = s->cfg.height, gw = s->gw, gh = s->gh;
    double sn, cs, inv = 1.0 / c->zoom;
    double ax, ay, bx, by, Xc, Yc;
    int64_t dX, dY;
    int rw = s->rw, rh = s->rh;
    const uint8_t *src = s->work;
    uint64_t st = scn_hash2(scn_hash2(s->cfg.seed, STREAM_NOISE),
                            (uint64_t)frame);
    double L = s->cfg.lighting;

    scn_sin_cos(c->angle, &sn, &cs);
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

            scn_cam_image_to_world(s, c, i, j, &x, &y);
            for (int q = 0; q < N_CLOUDS; q++) {
                const cloud *cl = &s->clouds[q];
                double ux = (x - cl->x - cl->vx * t) / cl->rx;
                double uy = (y - cl->y - cl->vy * t) / cl->ry;
                double r2 = ux * ux + uy * uy;

                if (r2 < 1.0)
                    shade *= 1.0 - cl->depth * scn_smooth01((1.0 - r2) / 0.6);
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
            bits = scn_fmix(st);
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

