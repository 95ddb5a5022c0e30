/* The synthetic aerial scene, part 1 of 6 (scene.c has the API): numbers
 * (hashes, random streams, sine, cosine and arc tangent), value noise, and
 * the shapes (oriented rounded rectangles, convex hulls). */
#include "scene-private.h"

/* ---------------------------------------------------------------------- */
/* Numbers                                                                  */

uint64_t
scn_fmix(uint64_t z)
{
    /* splitmix64's finaliser. */
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint64_t
mix64(uint64_t x)
{
    return scn_fmix(x + 0x9e3779b97f4a7c15ull);
}

uint64_t
scn_hash2(uint64_t a, uint64_t b)
{
    return mix64(a ^ mix64(b));
}

void
scn_rng_init(rng *r, uint64_t seed, uint64_t stream)
{
    r->s = scn_hash2(seed, stream);
}

uint64_t
scn_rng_next(rng *r)
{
    r->s += 0x9e3779b97f4a7c15ull;
    return scn_fmix(r->s);
}

/* Uniform in [0, 1). */
double
scn_rng_unit(rng *r)
{
    return (double)(scn_rng_next(r) >> 11) * 0x1.0p-53;
}

double
scn_rng_range(rng *r, double lo, double hi)
{
    return lo + (hi - lo) * scn_rng_unit(r);
}

int
scn_rng_below(rng *r, int n)
{
    return (int)(scn_rng_next(r) % (uint64_t)n);
}

bool
scn_rng_chance(rng *r, double p)
{
    return scn_rng_unit(r) < p;
}

/* sin and cos of any angle: reduction by pi / 2 in two parts, then Taylor
 * polynomials on [-pi / 4, pi / 4] (error below 1e-16). */
void
scn_sin_cos(double a, double *s, double *c)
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

double
scn_sin_poly(double a)
{
    double s, c;

    scn_sin_cos(a, &s, &c);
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

double
scn_atan2_poly(double y, double x)
{
    double ax = fabs(x), ay = fabs(y), a;

    if (ax == 0.0 && ay == 0.0)
        return 0.0;
    a = ay <= ax ? atan_unit(ay / ax) : PI / 2 - atan_unit(ax / ay);
    if (x < 0.0)
        a = PI - a;
    return y < 0.0 ? -a : a;
}

double
scn_clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

double
scn_smooth01(double t)
{
    t = scn_clampd(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

uint8_t
scn_to8(double v)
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

double
scn_vnoise(uint64_t seed, double x, double y)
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
double
scn_fbm(uint64_t seed, double x, double y, int octaves)
{
    double sum = 0.0, amp = 1.0, norm = 0.0;

    for (int o = 0; o < octaves; o++) {
        sum += amp * scn_vnoise(seed + (uint64_t)o, x, y);
        norm += amp;
        amp *= 0.5;
        x = x * 2.03 + 17.1;
        y = y * 2.03 + 5.3;
    }
    return sum / norm;
}

/* Per world pixel grain in [-1, 1). */
double
scn_grain(uint64_t seed, int x, int y)
{
    uint64_t h = mix64(seed ^ ((uint64_t)(uint32_t)x << 32 | (uint32_t)y));

    return (double)(h >> 11) * 0x1.0p-52 - 1.0;
}

/* ---------------------------------------------------------------------- */
/* Shapes                                                                   */


void
scn_obox_local(const obox *b, double x, double y, double *u, double *v)
{
    double dx = x - b->cx, dy = y - b->cy;

    *u = dx * b->ux + dy * b->uy;
    *v = -dx * b->uy + dy * b->ux;
}

/* Signed distance (metres) from local coordinates: < 0 inside. */
double
scn_rbox_sdf(double u, double v, double hl, double hw, double r)
{
    double qx = fabs(u) - hl + r, qy = fabs(v) - hw + r;
    double ox = qx > 0.0 ? qx : 0.0, oy = qy > 0.0 ? qy : 0.0;
    double in = qx > qy ? qx : qy;

    return sqrt(ox * ox + oy * oy) + (in < 0.0 ? in : 0.0) - r;
}

/* Axis-aligned bounds of an obox, metres. */
void
scn_obox_bounds(const obox *b, double *x0, double *y0, double *x1, double *y1)
{
    double ex = fabs(b->ux) * b->hl + fabs(b->uy) * b->hw;
    double ey = fabs(b->uy) * b->hl + fabs(b->ux) * b->hw;

    *x0 = b->cx - ex;
    *x1 = b->cx + ex;
    *y0 = b->cy - ey;
    *y1 = b->cy + ey;
}


/* The convex hull of up to 8 points (monotone chain). */
void
scn_hull_of(const double *px, const double *py, int n, hull *h)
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
double
scn_hull_sdf(const hull *h, double x, double y)
{
    double d = -1e300;

    for (int i = 0; i < h->n; i++) {
        double e = h->nx[i] * x + h->ny[i] * y - h->c[i];

        d = e > d ? e : d;
    }
    return d;
}

