/* The synthetic aerial traffic scene behind tools/scenegen (see scene.h):
 * part 6 of 6, its configuration, its names and the public API.  The model
 * is split over scene-*.c along its sections, which share
 * scene-private.h (struct scene and the calls between the parts).  Only
 * sqrt and floor come from libm; everything else (sine, cosine, arc
 * tangent, noise, randomness) is computed here, so that the output depends
 * on the configuration alone. */
#include <stdarg.h>
#include <stdio.h>

#include <libtrack/lt-sad.h>

#include "scene-private.h"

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
/* Public API                                                               */

/* Runs the traffic from the start to frame 1. */
static void
traffic_to_frame1(scene *s, traffic *tr)
{
    scn_traffic_reset(s, tr);
    while (tr->step < s->frame1_step)
        scn_traffic_step(s, tr);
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
    /* A valid configuration's frame is not empty: never an error. */
    s->tsize = cfg->template_size ? cfg->template_size :
        lt_default_template_size(cfg->width, cfg->height);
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
    scn_make_cameras(s);
    /* The raster covers every view of the clip, plus a margin for the
     * bilinear taps. */
    for (int f = 0; f < cfg->frames; f++)
        for (int q = 0; q < 4; q++) {
            double x, y;

            scn_cam_image_to_world(s, &s->cams[f], (q & 1) ? cfg->width : -1.0,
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
    scn_build_paths(s);
    switch (cfg->scenario) {
    case SCENE_UTURN:
        s->target_path = scn_find_path(s, L_E0, MOVE_UTURN);
        break;
    case SCENE_SINGLE:
        /* The outer lane, next to the curb and its trees. */
        s->target_path = scn_find_path(s, L_W1, MOVE_THROUGH);
        break;
    default:
        s->target_path = scn_find_path(s, L_W0, MOVE_THROUGH);
        break;
    }
    if (cfg->scenario == SCENE_TRAFFIC)
        s->uturn_path = scn_find_path(s, L_E0, MOVE_UTURN);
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
    nkey = scn_free_steps_to_key(s, s->target_path);
    {
        int64_t warm = (int64_t)ceil(45.0 / s->dt);
        int64_t before = nkey - (int64_t)(mid - 1) * s->nsub;
        const path *p = &s->paths[s->target_path];
        vehicle v;
        int64_t nstop = 0;

        s->frame1_step = warm + (before > 0 ? before : 0);
        s->target_step = s->frame1_step + (int64_t)(mid - 1) * s->nsub - nkey;
        /* Steps from entry to the stop line, free driving. */
        scn_make_target(&v);
        v.path = s->target_path;
        v.s = v.len / 2;
        v.v = v.v0;
        while (v.s + v.len / 2 < p->s_stop && nstop < 100000000) {
            double nv = v.v +
                        scn_idm_acc(&v, scn_desired_speed(p, &v), 1e9, 0) *
                        s->dt;

            v.v = nv > 0.0 ? nv : 0.0;
            v.s += v.v * s->dt;
            nstop++;
        }
        s->signal_offset = (double)(s->target_step + nstop) * s->dt - 9.0;
    }

    scn_make_layout(s, s->x0, s->y0, s->x0 + s->rw / s->ppm,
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
                    scn_traffic_step(s, tr);
            tv = find_target(tr);
            if (tv == NULL) {
                if (tr->target_done)
                    break;
                continue;
            }
            {
                double l, t, r, b, cx, cy;

                scn_body_image_box(s, &s->cams[f - 1], tv, &l, &t, &r, &b, &cx,
                                   &cy);
                if (scn_box_in_view(s, l, t, r, b)) {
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
            scn_place_occlusion_tree(s, kx, ky, khx, khy, s->target.key_frame);
        s->target.occlusion = s->occ_tree >= 0 ? s->occ_achieved : 0.0;
    }
    if (s->oom) {
        scene_free(s);
        return fail(err, errlen, "out of memory");
    }

    scn_paint_world(s);

    /* Clouds, the noise table. */
    {
        rng r;
        double vx, vy;

        scn_rng_init(&r, cfg->seed, STREAM_LIGHT);
        L = cfg->lighting;
        vx = scn_rng_range(&r, 1.0, 2.5);
        vy = scn_rng_range(&r, -1.0, 1.0);
        for (int q = 0; q < N_CLOUDS; q++) {
            cloud *cl = &s->clouds[q];

            cl->rx = scn_rng_range(&r, 20.0, 45.0);
            cl->ry = cl->rx * scn_rng_range(&r, 0.5, 0.9);
            cl->x = s->home_x + scn_rng_range(&r, -60.0, 40.0);
            cl->y = s->home_y + scn_rng_range(&r, -40.0, 40.0);
            cl->vx = vx;
            cl->vy = vy;
            cl->depth = scn_clampd(L * scn_rng_range(&r, 0.12, 0.25), 0.0,
                                   0.8);
        }
        scn_rng_init(&r, cfg->seed, STREAM_NOISE);
        /* Near Gaussian: the sum of 12 uniforms, less 6. */
        for (int i = 0; i < 65536; i++) {
            double z = -6.0;

            for (int k = 0; k < 12; k++)
                z += scn_rng_unit(&r);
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
            scn_traffic_step(s, tr);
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
        scn_body_image_box(s, c, v, &l, &t, &r, &b, &cx, &cy);
        if (!scn_box_in_view(s, l, t, r, b))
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
            bx->heading = scn_atan2_poly(v->hy, v->hx);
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
            scn_draw_vehicle(s, c, &tr->v[i], 0, NULL, NULL);
    for (int i = 0; i < tr->nv; i++) {
        vehicle *v = &tr->v[i];
        int total, vis, n;

        if (!v->active)
            continue;
        for (n = 0; n < count && tmp[n].id != i; n++)
            ;
        if (n == count) {
            scn_draw_vehicle(s, c, v, 1, NULL, NULL);
            continue;
        }
        scn_draw_vehicle(s, c, v, 1, &total, &vis);
        tmp[n].visible = total > 0 ? (double)vis / total : 0.0;
    }
    for (int n = 0; n < count; n++)
        tmp[n].id = tr->v[tmp[n].id].id;
    qsort(tmp, (size_t)count, sizeof tmp[0], box_cmp);
    for (int n = 0; n < count && n < max_boxes && boxes != NULL; n++)
        boxes[n] = tmp[n];
    if (rgb != NULL)
        scn_render_image(s, c, rgb, stride, s->frame);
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
        scn_cam_world_to_image(s, c, p->cx, p->cy, &i, &j);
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
    scn_cam_world_to_image(s, &s->cams[s->frame > 0 ? s->frame - 1 : 0], x_m,
                           y_m, x, y);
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
