/* libtrack: regions of interest as polygons (lt-roi.h): the text form read
 * and written back, and the point-in-region test. */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lt-private.h"

/* Beyond this, a coordinate is not an image's, and products of two
 * differences could overflow. */
#define MAX_COORD 1e9
#define STR_(x) #x
#define STR(x) STR_(x)
/* The longest number read (digits, sign, point, exponent). */
#define MAX_NUMBER 64

typedef struct {
    int n;
    double x[LT_ROI_MAX_VERTICES], y[LT_ROI_MAX_VERTICES];
} polygon;

struct lt_roi {
    int n;
    polygon poly[LT_ROI_MAX_POLYGONS];
};

int
lt_roi_new(lt_roi **out)
{
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_roi_new: out is NULL");
    *out = calloc(1, sizeof **out);
    if (!*out)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_roi_new: no memory");
    return LT_OK;
}

void
lt_roi_free(lt_roi *roi)
{
    free(roi);
}

static bool
is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' ||
           c == '\r';
}

static bool
is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/* Length of the decimal number at s (sign, digits with at most one point,
 * at least one digit, optional exponent), 0 if there is none. */
static size_t
number_length(const char *s, size_t n)
{
    size_t i = 0, digits = 0;

    if (i < n && (s[i] == '+' || s[i] == '-'))
        i++;
    for (; i < n && is_digit(s[i]); i++)
        digits++;
    if (i < n && s[i] == '.')
        for (i++; i < n && is_digit(s[i]); i++)
            digits++;
    if (!digits)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t k = i + 1;

        if (k < n && (s[k] == '+' || s[k] == '-'))
            k++;
        if (k < n && is_digit(s[k])) {
            while (k < n && is_digit(s[k]))
                k++;
            i = k;
        }
    }
    return i;
}

/* strtod of the len bytes at s, which number_length() accepted, whatever
 * the locale's decimal point is. */
static double
read_number(const char *s, size_t len)
{
    char buf[MAX_NUMBER + 8];
    const char *point = localeconv()->decimal_point;
    char *dot;

    memcpy(buf, s, len);
    buf[len] = '\0';
    dot = strchr(buf, '.');
    if (dot && point && point[0] && point[0] != '.' && !point[1])
        *dot = point[0];
    return strtod(buf, NULL);
}

/* Parses the vertex s[0 .. n) "x,y".  NULL on success, else why not. */
static const char *
parse_vertex(const char *s, size_t n, double *x, double *y)
{
    size_t a = number_length(s, n), b;

    if (!a || a >= n || s[a] != ',')
        return "a vertex is not x,y";
    b = number_length(s + a + 1, n - a - 1);
    if (!b || a + 1 + b != n)
        return "a vertex is not x,y";
    if (a > MAX_NUMBER || b > MAX_NUMBER)
        return "a number is too long";
    *x = read_number(s, a);
    *y = read_number(s + a + 1, b);
    if (!(fabs(*x) <= MAX_COORD) || !(fabs(*y) <= MAX_COORD))
        return "a coordinate is not finite or beyond 1e9";
    return NULL;
}

/* Parses the polygon s[0 .. n) into p.  NULL on success, else why not. */
static const char *
parse_polygon(const char *s, size_t n, polygon *p)
{
    size_t i = 0;

    p->n = 0;
    for (;;) {
        size_t start;
        const char *why;

        while (i < n && is_blank(s[i]))
            i++;
        if (i == n)
            break;
        start = i;
        while (i < n && !is_blank(s[i]))
            i++;
        if (p->n == LT_ROI_MAX_VERTICES)
            return "more than " STR(LT_ROI_MAX_VERTICES) " vertices";
        why = parse_vertex(s + start, i - start, &p->x[p->n], &p->y[p->n]);
        if (why)
            return why;
        p->n++;
    }
    if (p->n < 3)
        return "fewer than 3 vertices";
    return NULL;
}

int
lt_roi_parse(lt_roi *roi, const char *text, lt_roi_warn_fn warn, void *user)
{
    polygon p;
    size_t i = 0;

    if (!roi)
        return lt_fail(LT_ERROR_NULL, "lt_roi_parse: roi is NULL");
    roi->n = 0;
    if (!text)
        return 0;
    for (;;) {
        size_t start, end, len;
        const char *why;

        while (is_blank(text[i]))
            i++;
        start = i;
        while (text[i] != '\0' && text[i] != ';')
            i++;
        end = i;
        while (end > start && is_blank(text[end - 1]))
            end--;
        len = end - start;
        /* Blank entries (";;", a trailing ';') are no polygon at all. */
        if (len > 0) {
            why = parse_polygon(text + start, len, &p);
            if (!why && roi->n == LT_ROI_MAX_POLYGONS)
                why = "more than " STR(LT_ROI_MAX_POLYGONS) " polygons";
            if (why) {
                if (warn)
                    warn(text + start, len, why, user);
            } else {
                roi->poly[roi->n++] = p;
            }
        }
        if (text[i] == '\0')
            break;
        i++;
    }
    return roi->n;
}

int
lt_roi_count(const lt_roi *roi)
{
    if (!roi)
        return lt_fail(LT_ERROR_NULL, "lt_roi_count: roi is NULL");
    return roi->n;
}

/* Even-odd rule, with the points of the edges inside. */
static bool
polygon_contains(const polygon *p, double x, double y)
{
    bool inside = false;

    for (int i = 0, j = p->n - 1; i < p->n; j = i++) {
        double ax = p->x[j], ay = p->y[j], bx = p->x[i], by = p->y[i];
        double cross = (bx - ax) * (y - ay) - (x - ax) * (by - ay);

        if (cross == 0 && x >= fmin(ax, bx) && x <= fmax(ax, bx) &&
            y >= fmin(ay, by) && y <= fmax(ay, by))
            return true;
        /* A crossing of the ray to +x: the edge spans y (half open, so a
         * vertex on the ray counts once) and the point is left of it. */
        if ((ay > y) != (by > y) && (by > ay ? cross > 0 : cross < 0))
            inside = !inside;
    }
    return inside;
}

int
lt_roi_contains(const lt_roi *roi, double x, double y)
{
    if (!roi)
        return lt_fail(LT_ERROR_NULL, "lt_roi_contains: roi is NULL");
    if (roi->n == 0)
        return 1;
    for (int k = 0; k < roi->n; k++)
        if (polygon_contains(&roi->poly[k], x, y))
            return 1;
    return 0;
}

/* v in as few digits as read back as v, with a '.' whatever the locale's
 * decimal point: whole numbers (every coordinate is at most 1e9) as
 * integers, others as the shortest "%.*g".  Returns the length. */
static int
format_number(double v, char *buf, size_t size)
{
    const char *point = localeconv()->decimal_point;
    int len = 0;

    if (v == floor(v) && fabs(v) <= MAX_COORD)
        return snprintf(buf, size, "%.0f", v);
    for (int prec = 1; prec <= 17; prec++) {
        char *p;

        len = snprintf(buf, size, "%.*g", prec, v);
        if (point && point[0] && point[0] != '.' && !point[1] &&
            (p = strchr(buf, point[0])) != NULL)
            *p = '.';
        if (read_number(buf, (size_t)len) == v)
            break;
    }
    return len;
}

int
lt_roi_format(const lt_roi *roi, char *buf, size_t size)
{
    size_t len = 0;

    if (!roi)
        return lt_fail(LT_ERROR_NULL, "lt_roi_format: roi is NULL");
    if (!buf && size > 0)
        return lt_fail(LT_ERROR_NULL, "lt_roi_format: buf is NULL");
    /* Each piece is appended as far as it fits; len counts it all. */
    for (int k = 0; k < roi->n; k++) {
        const polygon *p = &roi->poly[k];

        for (int i = 0; i < p->n; i++) {
            char piece[2 * 32 + 2];
            int a = 0;

            if (i > 0 || k > 0)
                piece[a++] = i > 0 ? ' ' : ';';
            a += format_number(p->x[i], piece + a, 32);
            piece[a++] = ',';
            a += format_number(p->y[i], piece + a, 32);
            if (len < size)
                memcpy(buf + len, piece,
                       (size_t)a < size - len ? (size_t)a : size - len);
            len += (size_t)a;
        }
    }
    if (size > 0)
        buf[len < size ? len : size - 1] = '\0';
    return (int)len;
}
