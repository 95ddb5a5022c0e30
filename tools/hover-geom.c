/* The geometry of tools/hover (see hover-geom.h). */
#include "hover-geom.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "tools-err.h"

#define PI 3.14159265358979323846

void
hover_to_source(const hover_pose *p, double u, double v, double *x,
                double *y)
{
    double c = cos(p->angle), s = sin(p->angle);
    double du = u - (p->width - 1) / 2.0, dv = v - (p->height - 1) / 2.0;

    *x = p->cx + p->scale * (c * du - s * dv);
    *y = p->cy + p->scale * (s * du + c * dv);
}

void
hover_to_view(const hover_pose *p, double x, double y, double *u, double *v)
{
    double c = cos(p->angle), s = sin(p->angle);
    double dx = (x - p->cx) / p->scale, dy = (y - p->cy) / p->scale;

    /* R(-angle) */
    *u = (p->width - 1) / 2.0 + c * dx + s * dy;
    *v = (p->height - 1) / 2.0 - s * dx + c * dy;
}

int
hover_label_box(const hover_pose *p, const hover_label *l, int iw, int ih,
                hover_box *out)
{
    double x0, y0, x1, y1, u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY;
    double v1 = -INFINITY, area, lo_u, hi_u, lo_v, hi_v;

    if (p == NULL || l == NULL || out == NULL || iw < 1 || ih < 1 ||
        p->width < 1 || p->height < 1 || !(p->scale > 0))
        return -1;
    x0 = (l->cx - l->w / 2) * iw - 0.5;
    x1 = (l->cx + l->w / 2) * iw - 0.5;
    y0 = (l->cy - l->h / 2) * ih - 0.5;
    y1 = (l->cy + l->h / 2) * ih - 0.5;
    for (int k = 0; k < 4; k++) {
        double u, v;

        hover_to_view(p, k & 1 ? x1 : x0, k & 2 ? y1 : y0, &u, &v);
        u0 = fmin(u0, u);
        u1 = fmax(u1, u);
        v0 = fmin(v0, v);
        v1 = fmax(v1, v);
    }
    hover_to_view(p, l->cx * iw - 0.5, l->cy * ih - 0.5, &out->cx, &out->cy);
    out->left = u0;
    out->top = v0;
    out->width = u1 - u0;
    out->height = v1 - v0;
    out->visible = 0;
    if (!(out->cx >= -0.5 && out->cx < p->width - 0.5 &&
          out->cy >= -0.5 && out->cy < p->height - 0.5))
        return 0;
    area = out->width * out->height;
    lo_u = fmax(u0, -0.5);
    hi_u = fmin(u1, p->width - 0.5);
    lo_v = fmax(v0, -0.5);
    hi_v = fmin(v1, p->height - 0.5);
    out->left = lo_u;
    out->top = lo_v;
    out->width = hi_u - lo_u;
    out->height = hi_v - lo_v;
    out->visible = area > 0 ? out->width * out->height / area : 1;
    return 1;
}

void
hover_motion_init(hover_motion *m)
{
    memset(m, 0, sizeof(*m));
    m->frames = 300;
    m->width = 960;
    m->height = 540;
    m->seed = 1;
    m->rotation = 1.5 * PI / 180;
    m->zoom = 0.04;
    m->cover = 0.7;
    m->drift = 0.9;
}

/* splitmix64 */
static uint64_t
next_random(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);

    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double
uniform(uint64_t *state)
{
    return (double)(next_random(state) >> 11) / 9007199254740992.0;
}

int
hover_plan_make(const hover_motion *m, hover_plan *plan, char *err,
                size_t errlen)
{
    uint64_t st;
    double c, s, fw, fh, smax_over_s0, smax;

    if (m == NULL || plan == NULL) {
        set_err(err, errlen, "hover: bad argument");
        return -1;
    }
    if (m->frames < 1 || m->width < 2 || m->height < 2 || m->iw < 2 ||
        m->ih < 2) {
        set_err(err, errlen, "hover: frames, view and source sizes must be "
                "positive (view and source at least 2x2)");
        return -1;
    }
    if (!(m->rotation >= 0 && m->rotation <= PI / 4) ||
        !(m->zoom >= 0 && m->zoom < 0.5) ||
        !(m->cover > 0 && m->cover <= 1) ||
        !(m->drift >= 0 && m->drift <= 1)) {
        set_err(err, errlen, "hover: rotation must be in 0..45 degrees, "
                "zoom in 0..0.5, cover in (0, 1], drift in 0..1");
        return -1;
    }
    memset(plan, 0, sizeof(*plan));
    st = m->seed;
    plan->sign_r = next_random(&st) & 1 ? 1 : -1;
    plan->sign_z = next_random(&st) & 1 ? 1 : -1;
    for (int k = 0; k < 4; k++)
        plan->phase[k] = 2 * PI * uniform(&st);
    /* The footprint at the largest angle and scale, per view pixel of
     * scale (its corner pixels' centres are (W - 1) / 2 from the centre;
     * W / 2 keeps half a pixel more). */
    c = cos(m->rotation);
    s = sin(m->rotation);
    fw = m->width * c + m->height * s;
    fh = m->width * s + m->height * c;
    smax = m->cover * fmin((m->iw - 1) / fw, (m->ih - 1) / fh);
    smax_over_s0 = plan->sign_z > 0 ? 1 + m->zoom : 1;
    plan->scale0 = smax / smax_over_s0;
    plan->margin_x = (m->iw - 1) / 2.0 - smax * fw / 2;
    plan->margin_y = (m->ih - 1) / 2.0 - smax * fh / 2;
    if (!(plan->scale0 > 0) || plan->margin_x < 0 || plan->margin_y < 0) {
        set_err(err, errlen, "hover: a %dx%d source is too small for a "
                "%dx%d view", m->iw, m->ih, m->width, m->height);
        return -1;
    }
    return 0;
}

void
hover_pose_at(const hover_motion *m, const hover_plan *plan, int frame,
              hover_pose *out)
{
    double t = m->frames > 1 ? (double)(frame - 1) / (m->frames - 1) : 0;
    double e = (1 - cos(PI * t)) / 2;
    double px = 0.6 * sin(PI * t + plan->phase[0]) +
        0.4 * sin(2 * PI * t + plan->phase[1]);
    double py = 0.6 * sin(PI * t + plan->phase[2]) +
        0.4 * sin(2 * PI * t + plan->phase[3]);

    out->width = m->width;
    out->height = m->height;
    out->angle = plan->sign_r * m->rotation * e;
    out->scale = plan->scale0 * (1 + plan->sign_z * m->zoom * e);
    out->cx = (m->iw - 1) / 2.0 + m->drift * plan->margin_x * px;
    out->cy = (m->ih - 1) / 2.0 + m->drift * plan->margin_y * py;
}

int
hover_read_labels(FILE *f, const char *name, hover_label **labels, int *n,
                  char *err, size_t errlen)
{
    char line[512];
    int lineno = 0, cap = 0;
    hover_label *out = NULL;

    if (f == NULL || labels == NULL || n == NULL) {
        set_err(err, errlen, "hover: bad argument");
        return -1;
    }
    *labels = NULL;
    *n = 0;
    while (fgets(line, sizeof(line), f) != NULL) {
        hover_label l;
        char *p = line, *end;
        double v[4];
        long cls;

        lineno++;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            set_err(err, errlen, "%s:%d: line too long", name, lineno);
            goto fail;
        }
        while (isspace((unsigned char)*p))
            p++;
        if (*p == '\0')
            continue;
        errno = 0;
        cls = strtol(p, &end, 10);
        if (end == p || errno != 0 || cls < 0 || cls > 1000 ||
            !isspace((unsigned char)*end)) {
            set_err(err, errlen, "%s:%d: expected 'class cx cy w h' with an "
                    "integer class >= 0", name, lineno);
            goto fail;
        }
        p = end;
        for (int k = 0; k < 4; k++) {
            errno = 0;
            v[k] = strtod(p, &end);
            if (end == p || errno != 0 || !isfinite(v[k])) {
                set_err(err, errlen, "%s:%d: expected 'class cx cy w h' with "
                        "four numbers", name, lineno);
                goto fail;
            }
            p = end;
        }
        while (isspace((unsigned char)*p))
            p++;
        if (*p != '\0') {
            set_err(err, errlen, "%s:%d: more than five fields", name,
                    lineno);
            goto fail;
        }
        if (v[0] < 0 || v[0] > 1 || v[1] < 0 || v[1] > 1 || !(v[2] > 0) ||
            v[2] > 1 || !(v[3] > 0) || v[3] > 1) {
            set_err(err, errlen, "%s:%d: centre must be in 0..1 and size in "
                    "(0, 1]", name, lineno);
            goto fail;
        }
        if (*n == cap) {
            int nc = cap ? cap * 2 : 64;
            hover_label *nl = realloc(out, (size_t)nc * sizeof(*nl));

            if (nl == NULL) {
                set_err(err, errlen, "%s: out of memory", name);
                goto fail;
            }
            out = nl;
            cap = nc;
        }
        l.cls = (int)cls;
        l.cx = v[0];
        l.cy = v[1];
        l.w = v[2];
        l.h = v[3];
        out[(*n)++] = l;
    }
    if (ferror(f)) {
        set_err(err, errlen, "%s: read error", name);
        goto fail;
    }
    *labels = out;
    return 0;
fail:
    free(out);
    *n = 0;
    return -1;
}

int
hover_name_forbidden(const char *path)
{
    const char *base = strrchr(path, '/'), *p;

    base = base ? base + 1 : path;
    if (strncmp(base, "DJI-00760-", 10) == 0 ||
        strncmp(base, "DJI_0762-", 9) == 0 ||
        strncmp(base, "harlem-", 7) == 0)
        return 1;
    for (p = strstr(base, "MOS"); p != NULL; p = strstr(p + 1, "MOS")) {
        char *end;
        long k = strtol(p + 3, &end, 10);

        if (end != p + 3 && k >= 155 && k <= 179 &&
            !isdigit((unsigned char)*end))
            return 1;
    }
    return 0;
}
