/* libFuzzer target: lt_sad_search / lt_sad_map with random frame sizes,
 * strides, template sizes, windows and centres, run with every kernel set
 * this CPU has and checked against the C kernels (abort on any
 * difference), then the tracker fed frames cut from the same bytes. */
#include <libtrack/libtrack.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A buffer that ends exactly where the view ends, so that AddressSanitizer
 * catches any read past the last pixel. */
static uint8_t *view_alloc(int stride, int width, int height)
{
    return malloc((size_t)stride * (size_t)(height - 1) + (size_t)width);
}

static void check_sad(fz_reader *r, const uint8_t *frame, int stride, int w,
                      int h)
{
    lt_image img;
    int n = fz_int(r, 1, 40);
    int tn, tstride, cx, cy, search, s, rc_c;
    uint8_t *tmpl;
    lt_match m_c, m;

    /* A bad n gets a 1-byte template: the search must refuse n before
     * reading any of it. */
    tn = n >= 1 && n <= 255 ? n : 1;
    tstride = tn + fz_range(r, 0, 8);
    cx = fz_int(r, -8, w + 8);
    cy = fz_int(r, -8, h + 8);
    search = fz_int(r, 0, 40);
    tmpl = view_alloc(tstride, tn, tn);
    if (!tmpl)
        return;
    fz_fill(r, tmpl, (size_t)tstride * (size_t)(tn - 1) + (size_t)tn);
    lt_image_init(&img, frame, stride, w, h, LT_FORMAT_GRAY8);

    lt_simd_select(LT_SIMD_C);
    memset(&m_c, 0, sizeof m_c);
    rc_c = lt_sad_search(&img, tmpl, tstride, n, cx, cy, search, &m_c);
    if (rc_c == 0) {
        int half = search / 2;
        int x0 = m_c.x - n / 2, y0 = m_c.y - n / 2;

        FZ_CHECK(m_c.dx >= -half && m_c.dx <= half && m_c.dy >= -half &&
                     m_c.dy <= half, "offset %d,%d outside +-%d", m_c.dx,
                 m_c.dy, half);
        FZ_CHECK(x0 >= 0 && y0 >= 0 && x0 + n <= w && y0 + n <= h,
                 "match %d,%d (n %d) outside %dx%d", m_c.x, m_c.y, n, w, h);
        FZ_CHECK(m_c.candidates >= 1, "%d candidates", m_c.candidates);
        FZ_CHECK(m_c.sad <= 255u * (uint32_t)n * (uint32_t)n, "sad %u",
                 m_c.sad);
    } else {
        FZ_CHECK(rc_c < 0 && *lt_last_error() != '\0', "rc %d, no message",
                 rc_c);
    }
    for (s = LT_SIMD_C + 1; s < LT_SIMD_COUNT; s++) {
        int rc;

        if (!lt_simd_available((lt_simd)s))
            continue;
        FZ_CHECK(lt_simd_select((lt_simd)s) == 0, "select %d", s);
        memset(&m, 0, sizeof m);
        rc = lt_sad_search(&img, tmpl, tstride, n, cx, cy, search, &m);
        FZ_CHECK(rc == rc_c, "%s: rc %d, C %d", lt_simd_name((lt_simd)s), rc,
                 rc_c);
        FZ_CHECK(rc != 0 || memcmp(&m, &m_c, sizeof m) == 0,
                 "%s: match %d,%d sad %u cand %d, C %d,%d sad %u cand %d",
                 lt_simd_name((lt_simd)s), m.x, m.y, m.sad, m.candidates,
                 m_c.x, m_c.y, m_c.sad, m_c.candidates);
    }

    /* lt_sad_map over a small block of patches, every set against C. */
    if (n >= 1 && n <= w && n <= h) {
        int cols = fz_range(r, 1, 20), rows = fz_range(r, 1, 20);
        int x0 = fz_range(r, -2, w - n + 2), y0 = fz_range(r, -2, h - n + 2);
        int mstride = cols + fz_range(r, 0, 3);
        size_t cells = (size_t)mstride * (size_t)rows;
        uint32_t *map_c = malloc(cells * sizeof *map_c);
        uint32_t *map = malloc(cells * sizeof *map);

        if (map_c && map) {
            memset(map_c, 0, cells * sizeof *map_c);
            lt_simd_select(LT_SIMD_C);
            rc_c = lt_sad_map(&img, tmpl, tstride, n, x0, y0, cols, rows,
                              map_c, mstride);
            for (s = LT_SIMD_C + 1; s < LT_SIMD_COUNT; s++) {
                int rc, j, i;

                if (!lt_simd_available((lt_simd)s))
                    continue;
                lt_simd_select((lt_simd)s);
                memset(map, 0, cells * sizeof *map);
                rc = lt_sad_map(&img, tmpl, tstride, n, x0, y0, cols, rows,
                                map, mstride);
                FZ_CHECK(rc == rc_c, "map %s: rc %d, C %d",
                         lt_simd_name((lt_simd)s), rc, rc_c);
                for (j = 0; rc == 0 && j < rows; j++)
                    for (i = 0; i < cols; i++)
                        FZ_CHECK(map[j * mstride + i] == map_c[j * mstride + i],
                                 "map %s (%d,%d): %u, C %u",
                                 lt_simd_name((lt_simd)s), i, j,
                                 map[j * mstride + i], map_c[j * mstride + i]);
            }
        }
        free(map_c);
        free(map);
    }
    lt_simd_select(LT_SIMD_AUTO);
    free(tmpl);
}

static void end_cb(const lt_track *t, lt_end_reason reason, void *user)
{
    int *ended = user;

    FZ_CHECK(t->id >= 1, "ended id %d", t->id);
    FZ_CHECK(reason >= LT_END_REMOVED && reason <= LT_END_UNCONFIRMED,
             "reason %d", (int)reason);
    FZ_CHECK(lt_end_reason_name(reason) != NULL, "reason %d has no name",
             (int)reason);
    (*ended)++;
}

/* Every track of a and b the same (b tracks the luma of a's RGB frames). */
static void same_tracks(lt_tracker *a, lt_tracker *b)
{
    int count = lt_tracker_count(a);

    FZ_CHECK(count == lt_tracker_count(b), "RGB %d tracks, grey %d", count,
             lt_tracker_count(b));
    for (int i = 0; i < count; i++) {
        lt_track t, u;

        lt_tracker_get(a, i, &t);
        lt_tracker_get(b, i, &u);
        FZ_CHECK(t.id == u.id && t.x == u.x && t.y == u.y && t.sad == u.sad &&
                     t.unconfirmed == u.unconfirmed,
                 "RGB track %d at %d,%d sad %u, grey %d at %d,%d sad %u",
                 t.id, t.x, t.y, t.sad, u.id, u.x, u.y, u.sad);
    }
}

static void check_tracker(fz_reader *r, uint8_t *frame, int stride, int w,
                          int h)
{
    lt_tracker_config cfg;
    lt_tracker *tr = NULL, *shadow = NULL;
    lt_image img, grey_img;
    uint8_t *grey = NULL;
    int frames, f, ended = 0, shadow_ended = 0, last_id = 0, rc;
    /* One time in four the bytes are a BGRx frame a quarter as wide, and a
     * second tracker follows its lt_image_to_gray(): both must agree. */
    int rgb = (fz_u8(r) & 3) == 0 && w >= 4;

    if (rgb) {
        w /= 4;
        grey = malloc((size_t)w * (size_t)h);
        if (!grey)
            return;
    }
    lt_tracker_config_init(&cfg, w, h);
    if (fz_u8(r) & 1) {
        cfg.template_size = fz_int(r, 0, 24);
        cfg.search_size = fz_int(r, 0, 24);
        cfg.alpha = fz_double(r, 0, 1);
        cfg.capacity = fz_int(r, 1, 8);
        cfg.max_score = fz_double(r, 0, 255);
        /* 2 is no mode: refused. */
        cfg.search_mode = (lt_search_mode)(fz_u8(r) % 3);
    }
    if (fz_u8(r) == 0)
        cfg.width = fz_int(r, 1, w);
    rc = lt_tracker_new(&cfg, &tr);
    if (rc < 0) {
        FZ_CHECK(*lt_last_error() != '\0', "new: rc %d, no message", rc);
        free(grey);
        return;
    }
    FZ_CHECK(tr, "new succeeded without a tracker");
    if (rgb) {
        FZ_CHECK(lt_tracker_new(&cfg, &shadow) == 0, "shadow: %s",
                 lt_last_error());
        lt_tracker_set_end_callback(shadow, end_cb, &shadow_ended);
    }
    lt_tracker_get_config(tr, &cfg);
    lt_tracker_set_end_callback(tr, end_cb, &ended);
    lt_image_init(&img, frame, stride, w, h,
                  rgb ? LT_FORMAT_BGRX : LT_FORMAT_GRAY8);
    lt_image_init(&grey_img, grey, w, w, h, LT_FORMAT_GRAY8);

    frames = fz_range(r, 1, 12);
    for (f = 0; f < frames; f++) {
        int op = fz_u8(r) % 8, count, i, j, x, y, id;
        size_t bytes = (size_t)stride * (size_t)(h - 1) +
                       (size_t)w * (rgb ? 4 : 1);

        if (rgb)
            lt_image_to_gray(&img, grey, w);
        switch (op) {
        case 0:
        case 1:
        case 2:
            x = fz_int(r, -4, w + 4);
            y = fz_int(r, -4, h + 4);
            rc = lt_tracker_add(tr, &img, x, y);
            if (rgb)
                FZ_CHECK(lt_tracker_add(shadow, &grey_img, x, y) == rc,
                         "add %d,%d: RGB %d, grey differs", x, y, rc);
            if (rc > 0) {
                FZ_CHECK(rc > last_id, "id %d after %d", rc, last_id);
                last_id = rc;
            }
            break;
        case 3:
            id = fz_int(r, 0, last_id + 1);
            lt_tracker_remove(tr, id);
            if (rgb)
                lt_tracker_remove(shadow, id);
            break;
        case 4:
            lt_tracker_find_nearest(tr, fz_int(r, -4, w + 4),
                                    fz_int(r, -4, h + 4), fz_int(r, -1, 50));
            break;
        case 5: {
            double a = fz_double(r, 0, 1), ms = fz_double(r, 0, 255);
            int e = fz_int(r, -1, 4);

            id = fz_int(r, 0, last_id + 1);
            lt_tracker_set_alpha(tr, a);
            lt_tracker_set_max_score(tr, ms);
            rc = lt_tracker_set_expiry(tr, id, e);
            FZ_CHECK(rc == 0 || rc == LT_ERROR_RANGE || rc == LT_ERROR_NOT_FOUND,
                     "set_expiry: %d", rc);
            x = fz_int(r, 0, last_id + 1);
            lt_tracker_confirm(tr, x);
            if (rgb) {
                lt_tracker_set_alpha(shadow, a);
                lt_tracker_set_max_score(shadow, ms);
                lt_tracker_set_expiry(shadow, id, e);
                lt_tracker_confirm(shadow, x);
            }
            break;
        }
        default:
            /* The scene moves: rotate the frame's bytes. */
            if (bytes > 1) {
                size_t k = (size_t)fz_range(r, 1, 16) % bytes;
                uint8_t first[16];

                memcpy(first, frame, k);
                memmove(frame, frame + k, bytes - k);
                memcpy(frame + bytes - k, first, k);
            }
            if (rgb)
                lt_image_to_gray(&img, grey, w);
            rc = lt_tracker_update(tr, &img);
            FZ_CHECK(rc >= 0 || cfg.width != w, "update: %d (%s)", rc,
                     lt_last_error());
            if (rgb)
                FZ_CHECK(lt_tracker_update(shadow, &grey_img) == rc,
                         "update: RGB %d, grey differs", rc);
            break;
        }
        if (rgb) {
            same_tracks(tr, shadow);
            FZ_CHECK(ended == shadow_ended, "ended: RGB %d, grey %d", ended,
                     shadow_ended);
        }
        count = lt_tracker_count(tr);
        FZ_CHECK(count >= 0 && count <= cfg.capacity, "count %d of %d", count,
                 cfg.capacity);
        for (i = 0; i < count; i++) {
            lt_track t, u;

            FZ_CHECK(lt_tracker_get(tr, i, &t) == 0, "get %d", i);
            FZ_CHECK(t.id >= 1 && t.id <= last_id, "id %d, last %d", t.id,
                     last_id);
            FZ_CHECK(t.x >= 0 && t.x < w && t.y >= 0 && t.y < h,
                     "track %d at %d,%d in %dx%d", t.id, t.x, t.y, w, h);
            FZ_CHECK(lt_tracker_lookup(tr, t.id, &u) == 0 && u.x == t.x &&
                         u.y == t.y, "lookup %d", t.id);
            for (j = 0; j < i; j++) {
                lt_track o;

                lt_tracker_get(tr, j, &o);
                FZ_CHECK(o.id < t.id, "order: %d before %d", o.id, t.id);
            }
        }
    }
    rc = lt_tracker_clear(tr);
    FZ_CHECK(rc >= 0 && lt_tracker_count(tr) == 0, "clear %d", rc);
    lt_tracker_free(tr);
    lt_tracker_free(shadow);
    free(grey);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size};
    int mode = fz_u8(&r);
    int w = fz_range(&r, 1, 96), h = fz_range(&r, 1, 96);
    int stride = w + fz_range(&r, 0, 40);
    uint8_t *frame = view_alloc(stride, w, h);

    if (!frame)
        return 0;
    fz_fill(&r, frame, (size_t)stride * (size_t)(h - 1) + (size_t)w);
    if (mode & 1) {
        check_sad(&r, frame, stride, w, h);
        check_sad(&r, frame, stride, w, h);
    } else {
        check_tracker(&r, frame, stride, w, h);
    }
    free(frame);
    return 0;
}
