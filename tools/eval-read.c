/* Tracking evaluation, the readers (see eval.h): truth and track files
 * (scenegen, MOTChallenge, UAV123), a sequence's boxes by frame, and the
 * statistics CSV's counts.  The measures are in eval-measure.c. */
#include "eval.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tools-err.h"

#define MAX_FIELDS 32

void
eval_seq_init(eval_seq *s)
{
    memset(s, 0, sizeof(*s));
}

void
eval_seq_free(eval_seq *s)
{
    if (s == NULL)
        return;
    free(s->box);
    free(s->first);
    eval_seq_init(s);
}

int
eval_seq_add(eval_seq *s, const eval_box *b)
{
    if (s == NULL || b == NULL || b->frame < 1)
        return -1;
    if (s->n == s->cap) {
        size_t cap = s->cap ? s->cap * 2 : 256;
        eval_box *nb = realloc(s->box, cap * sizeof(*nb));

        if (nb == NULL)
            return -1;
        s->box = nb;
        s->cap = cap;
    }
    s->box[s->n++] = *b;
    return 0;
}

static int
box_cmp(const void *pa, const void *pb)
{
    const eval_box *a = pa, *b = pb;

    if (a->frame != b->frame)
        return a->frame < b->frame ? -1 : 1;
    if (a->id != b->id)
        return a->id < b->id ? -1 : 1;
    return (a->line > b->line) - (a->line < b->line);
}

int
eval_seq_finish(eval_seq *s, const char *name, char *err, size_t errlen)
{
    int last = 0;
    size_t i;

    if (s == NULL)
        return -1;
    if (s->n > 0)
        qsort(s->box, s->n, sizeof(*s->box), box_cmp);
    for (i = 0; i < s->n; i++) {
        if (i > 0 && s->box[i].frame == s->box[i - 1].frame &&
            s->box[i].id == s->box[i - 1].id) {
            set_err(err, errlen, "%s:%d: frame %d has id %d twice (also "
                    "line %d)", name, s->box[i].line, s->box[i].frame,
                    s->box[i].id, s->box[i - 1].line);
            return -1;
        }
        if (s->box[i].frame > last)
            last = s->box[i].frame;
    }
    free(s->first);
    s->first = malloc(((size_t)last + 2) * sizeof(*s->first));
    if (s->first == NULL) {
        set_err(err, errlen, "%s: out of memory", name);
        return -1;
    }
    /* first[f] = index of the first box of frame >= f */
    i = 0;
    for (int f = 0; f <= last + 1; f++) {
        while (i < s->n && s->box[i].frame < f)
            i++;
        s->first[f] = i;
    }
    s->last_frame = last;
    return 0;
}

size_t
eval_seq_frame(const eval_seq *s, int f, const eval_box **boxes)
{
    if (s == NULL || s->first == NULL || f < 1 || f > s->last_frame) {
        *boxes = NULL;
        return 0;
    }
    *boxes = s->box + s->first[f];
    return s->first[f + 1] - s->first[f];
}

eval_format
eval_format_from_name(const char *name)
{
    static const char *const names[EVAL_FORMAT_COUNT] = {
        "scenegen", "mot", "tracks", "uav123"
    };

    for (int i = 0; name != NULL && i < EVAL_FORMAT_COUNT; i++)
        if (strcmp(name, names[i]) == 0)
            return (eval_format)i;
    return EVAL_FORMAT_COUNT;
}

/* Splits line in place at the separators; returns the number of fields
 * (at most MAX_FIELDS + 1, which means too many). */
static int
split(char *line, const char *seps, bool merge, char **field)
{
    int n = 0;
    char *p = line;

    if (merge)
        p += strspn(p, seps);
    for (;;) {
        if (n == MAX_FIELDS + 1)
            return n;
        field[n++] = p;
        p += strcspn(p, seps);
        if (*p == '\0')
            break;
        *p++ = '\0';
        if (merge) {
            p += strspn(p, seps);
            if (*p == '\0')
                break;
        }
    }
    return n;
}

static char *
trim(char *s)
{
    char *e;

    while (isspace((unsigned char)*s))
        s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

static bool
parse_double(char *s, double *out)
{
    char *end;

    s = trim(s);
    if (*s == '\0')
        return false;
    errno = 0;
    *out = strtod(s, &end);
    return *end == '\0' && errno != ERANGE;
}

static bool
parse_int(char *s, long lo, long hi, int *out)
{
    char *end;
    long v;

    s = trim(s);
    if (*s == '\0')
        return false;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return false;
    *out = (int)v;
    return true;
}

/* b's box from x, y, w, h (xywh[0..3]): its centre the box's, fully
 * visible. */
static void
box_from_xywh(eval_box *b, const double *xywh)
{
    b->left = xywh[0];
    b->top = xywh[1];
    b->width = xywh[2];
    b->height = xywh[3];
    b->cx = xywh[0] + xywh[2] / 2;
    b->cy = xywh[1] + xywh[3] / 2;
    b->visible = 1;
}

/* One line of a MOT-like format into b; false with a message. */
static bool
parse_mot_line(char *line, eval_format fmt, eval_box *b, char *why,
               size_t whylen)
{
    static const char *const names[] = {
        "frame", "id", "left", "top", "width", "height", "visible", "cx",
        "cy"
    };
    char *field[MAX_FIELDS + 1];
    int need = fmt == EVAL_SCENEGEN ? 10 : 6;
    int n = split(line, ",", false, field);
    double v[9];
    int nv = fmt == EVAL_SCENEGEN ? 9 : 6;

    if (n < need || (fmt == EVAL_SCENEGEN && n > need) || n > MAX_FIELDS) {
        snprintf(why, whylen, "expected %s%d comma-separated fields, found "
                 "%s%d", fmt == EVAL_SCENEGEN ? "" : "at least ", need,
                 n > MAX_FIELDS ? "more than " : "", n > MAX_FIELDS ?
                 MAX_FIELDS : n);
        return false;
    }
    if (!parse_int(field[0], 1, INT32_MAX, &b->frame)) {
        snprintf(why, whylen, "frame must be an integer >= 1, not '%s'",
                 trim(field[0]));
        return false;
    }
    if (!parse_int(field[1], 0, INT32_MAX, &b->id)) {
        snprintf(why, whylen, "id must be an integer >= 0, not '%s'",
                 trim(field[1]));
        return false;
    }
    for (int i = 2; i < nv; i++) {
        if (!parse_double(field[i], &v[i]) || !isfinite(v[i])) {
            snprintf(why, whylen, "%s must be a finite number, not '%s'",
                     names[i], trim(field[i]));
            return false;
        }
    }
    if (v[4] < 0 || v[5] < 0) {
        snprintf(why, whylen, "width and height must not be negative");
        return false;
    }
    box_from_xywh(b, v + 2);
    if (fmt == EVAL_SCENEGEN) {
        if (v[6] < 0 || v[6] > 1) {
            snprintf(why, whylen, "visible must be in 0..1, not %g", v[6]);
            return false;
        }
        b->visible = v[6];
        b->cx = v[7];
        b->cy = v[8];
    } else if (fmt == EVAL_MOT && n >= 9) {
        double vis;

        if (!parse_double(field[8], &vis) || !(vis >= 0 && vis <= 1)) {
            snprintf(why, whylen, "visibility must be in 0..1, not '%s'",
                     trim(field[8]));
            return false;
        }
        b->visible = vis;
    }
    return true;
}

/* One UAV123 line; *present false for a NaN or empty box. */
static bool
parse_uav_line(char *line, eval_box *b, bool *present, char *why,
               size_t whylen)
{
    static const char *const names[] = { "x", "y", "w", "h" };
    char *field[MAX_FIELDS + 1];
    int n = split(line, ", \t", true, field);
    double v[4];
    bool nan = false;

    if (n != 4) {
        snprintf(why, whylen, "expected 4 fields x,y,w,h, found %s%d",
                 n > MAX_FIELDS ? "more than " : "",
                 n > MAX_FIELDS ? MAX_FIELDS : n);
        return false;
    }
    for (int i = 0; i < 4; i++) {
        if (!parse_double(field[i], &v[i]) || isinf(v[i])) {
            snprintf(why, whylen, "%s must be a number or NaN, not '%s'",
                     names[i], trim(field[i]));
            return false;
        }
        nan |= isnan(v[i]);
    }
    *present = !nan && v[2] > 0 && v[3] > 0;
    b->id = 1;
    box_from_xywh(b, v);
    return true;
}

int
eval_read(FILE *f, const char *name, eval_format fmt, int frame_offset,
          eval_seq *out, char *err, size_t errlen)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int lineno = 0, blank_at = 0, rc = -1;
    char why[160];

    if (f == NULL || out == NULL || fmt < 0 || fmt >= EVAL_FORMAT_COUNT ||
        frame_offset < 0) {
        set_err(err, errlen, "eval_read: bad argument");
        return -1;
    }
    if (name == NULL)
        name = "(input)";
    while ((len = getline(&line, &cap, f)) >= 0) {
        eval_box b;
        bool present = true;
        char *t;

        lineno++;
        if ((size_t)len != strlen(line)) {
            set_err(err, errlen, "%s:%d: NUL byte in the line", name, lineno);
            goto out;
        }
        t = trim(line);
        if (*t == '\0') {
            if (blank_at == 0)
                blank_at = lineno;
            continue;
        }
        /* A line is a frame in UAV123: a blank one would shift the rest. */
        if (fmt == EVAL_UAV123 && blank_at != 0) {
            set_err(err, errlen, "%s:%d: blank line in a UAV123 file (a "
                    "frame without the target is NaN,NaN,NaN,NaN)", name,
                    blank_at);
            goto out;
        }
        memset(&b, 0, sizeof(b));
        if (fmt == EVAL_UAV123) {
            if (!parse_uav_line(t, &b, &present, why, sizeof(why))) {
                set_err(err, errlen, "%s:%d: %s", name, lineno, why);
                goto out;
            }
            if (lineno > INT32_MAX - frame_offset) {
                set_err(err, errlen, "%s:%d: too many lines", name, lineno);
                goto out;
            }
            b.frame = frame_offset + lineno;
        } else if (!parse_mot_line(t, fmt, &b, why, sizeof(why))) {
            set_err(err, errlen, "%s:%d: %s", name, lineno, why);
            goto out;
        }
        b.line = lineno;
        if (present && eval_seq_add(out, &b) < 0) {
            set_err(err, errlen, "%s: out of memory", name);
            goto out;
        }
    }
    if (ferror(f)) {
        set_err(err, errlen, "%s: read error: %s", name, strerror(errno));
        goto out;
    }
    rc = 0;
out:
    free(line);
    return rc;
}

void
eval_counts_free(eval_counts *c)
{
    if (c == NULL)
        return;
    free(c->in_view);
    c->in_view = NULL;
    c->last_frame = 0;
}

/* Sets in_view[frame] = value, growing the array. */
static bool
counts_set(eval_counts *c, int frame, int value)
{
    if (frame > c->last_frame) {
        int *n = realloc(c->in_view, ((size_t)frame + 1) * sizeof(*n));

        if (n == NULL)
            return false;
        for (int f = c->last_frame + 1; f <= frame; f++)
            n[f] = -1;
        n[0] = -1;
        c->in_view = n;
        c->last_frame = frame;
    }
    c->in_view[frame] = value;
    return true;
}

int
eval_read_stats(FILE *f, const char *name, eval_counts *out, char *err,
                size_t errlen)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int lineno = 0, rc = -1, col_frame = -1, col_view = -1, ncols = 0;

    if (f == NULL || out == NULL) {
        set_err(err, errlen, "eval_read_stats: bad argument");
        return -1;
    }
    if (name == NULL)
        name = "(input)";
    memset(out, 0, sizeof(*out));
    while ((len = getline(&line, &cap, f)) >= 0) {
        char *field[MAX_FIELDS + 1];
        char *t;
        int n, frame, view;

        lineno++;
        if ((size_t)len != strlen(line)) {
            set_err(err, errlen, "%s:%d: NUL byte in the line", name, lineno);
            goto out;
        }
        t = trim(line);
        if (*t == '\0')
            continue;
        /* Only the first MAX_FIELDS columns matter (frame and in_view come
         * first); the origin-destination table may run past them. */
        n = split(t, ",", false, field);
        if (n > MAX_FIELDS)
            n = MAX_FIELDS;
        if (ncols == 0) {
            for (int i = 0; i < n; i++) {
                char *h = trim(field[i]);

                if (strcmp(h, "frame") == 0 && col_frame < 0)
                    col_frame = i;
                else if (strcmp(h, "in_view") == 0 && col_view < 0)
                    col_view = i;
            }
            if (col_frame < 0 || col_view < 0) {
                set_err(err, errlen, "%s:%d: not a templatetrack stats "
                        "header (needs frame and in_view columns, e.g. "
                        "frame,pts,in_view,total,...)", name, lineno);
                goto out;
            }
            ncols = n;
            continue;
        }
        if (n <= col_frame || n <= col_view) {
            set_err(err, errlen, "%s:%d: expected at least %d fields, found "
                    "%d", name, lineno, (col_frame > col_view ? col_frame :
                                         col_view) + 1, n);
            goto out;
        }
        if (!parse_int(field[col_frame], 1, INT32_MAX - 1, &frame)) {
            set_err(err, errlen, "%s:%d: frame must be an integer >= 1, not "
                    "'%s'", name, lineno, trim(field[col_frame]));
            goto out;
        }
        if (!parse_int(field[col_view], 0, INT32_MAX, &view)) {
            set_err(err, errlen, "%s:%d: in_view must be an integer >= 0, "
                    "not '%s'", name, lineno, trim(field[col_view]));
            goto out;
        }
        if (frame <= out->last_frame && out->in_view[frame] >= 0) {
            set_err(err, errlen, "%s:%d: frame %d appears twice", name,
                    lineno, frame);
            goto out;
        }
        if (!counts_set(out, frame, view)) {
            set_err(err, errlen, "%s: out of memory", name);
            goto out;
        }
    }
    if (ferror(f)) {
        set_err(err, errlen, "%s: read error: %s", name, strerror(errno));
        goto out;
    }
    if (ncols == 0) {
        set_err(err, errlen, "%s: empty (no header)", name);
        goto out;
    }
    rc = 0;
out:
    free(line);
    if (rc < 0)
        eval_counts_free(out);
    return rc;
}

int
eval_counts_from_seq(const eval_seq *s, int frames, eval_counts *out)
{
    if (s == NULL || out == NULL || frames < 0)
        return -1;
    memset(out, 0, sizeof(*out));
    out->in_view = malloc(((size_t)frames + 1) * sizeof(*out->in_view));
    if (out->in_view == NULL)
        return -1;
    out->in_view[0] = -1;
    for (int f = 1; f <= frames; f++) {
        const eval_box *b;

        out->in_view[f] = (int)eval_seq_frame(s, f, &b);
    }
    out->last_frame = frames;
    return 0;
}
