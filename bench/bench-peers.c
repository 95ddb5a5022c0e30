/* bench-peers: one input through several single-target trackers, each in
 * its own GStreamer pipeline, timed against a decode-only baseline, with
 * every tracker's output turned into MOTChallenge tracks for
 * tools/evaluate (bench/peers.sh runs it and prints the tables).
 *
 *   bench-peers --source DESC --out DIR [--frames N] [--reps R]
 *               --run 'NAME|FORMAT|ELEMENT' [--run ...]
 *
 * Each run is the pipeline
 *
 *   DESC ! videoconvert ! video/x-raw,format=FORMAT ! ELEMENT !
 *   fakesink sync=false
 *
 * (ELEMENT one element with its properties, named peertracker here), and
 * a run with an empty ELEMENT is the baseline of its FORMAT (the same
 * source, decoding and conversion, nothing else).  A run's cost is the
 * time from the request to go to PLAYING until EOS, per frame: the
 * process's CPU time (all threads, CLOCK_PROCESS_CPUTIME_ID), which other
 * processes on a shared core do not inflate, and the wall-clock time.  The
 * runs go round R times, each round starting one run later, so that a
 * slow spell of the machine does not fall on one run only; "above the
 * baseline" is each round's run minus the same round's baseline of the
 * same format, and the median over the rounds is reported (with the
 * smallest and largest).  Pin the process to one core (taskset): every
 * pipeline thread inherits it.
 *
 * On a shared machine the difference of two whole runs is noisy where the
 * tracker costs little next to the decoding, so each run also times the
 * tracker alone: buffer probes on its sink and src pads, in the one
 * streaming thread that runs its in-place transform, sum that thread's CPU
 * time (CLOCK_THREAD_CPUTIME_ID) and the wall-clock time from a buffer's
 * arrival to its departure; the median over the rounds of that per frame
 * is the "element" figure.
 *
 * What the trackers report, read on fakesink's sink pad (a buffer probe,
 * so each box is tied to its frame, counted from 1):
 *   - GstVideoRegionOfInterestMeta "object": cvtracker (gst-plugins-bad
 *     1.22), one a frame while its OpenCV tracker's update() succeeds,
 *     none on the first frame (where it initialises) and none once the
 *     tracker says it is lost (it also posts the same box as an "object"
 *     element message, ignored here).  Written as id 1.
 *   - GstVideoRegionOfInterestMeta "track": templatetrack, one per active
 *     track, meta->id the track id, the template's box.
 *   - "template_match" element message (x, y, width, height, result):
 *     templatematch attaches no meta; it posts the best match of every
 *     frame from its transform function, in the streaming thread, before
 *     the buffer goes downstream, so a synchronous bus handler notes it and
 *     the probe writes it with the next buffer.  Written as id 1.
 * The boxes' unsigned fields are read back as signed (cvtracker casts a
 * box reaching past the left or top edge to guint).
 *
 * Output: DIR/NAME.txt, the tracks of the first round, MOTChallenge text
 * (frame,id,left,top,width,height,1,-1,-1,-1), for every run with an
 * element (a later round that produces other tracks is reported: every
 * tracker here is deterministic); and on stdout one CSV line per run:
 *
 *   name,format,frames,cpu_ms,wall_ms,cpu_above,wall_above,
 *   cpu_above_min,cpu_above_max,element_cpu_ms,element_wall_ms
 *
 * (milliseconds per frame; medians over the rounds; the last six columns
 * are empty for a baseline).  --frames N checks that every run saw N
 * frames.  A warning or error on any pipeline's bus fails the whole run.
 * Exit status: 0, 1 on a failure, 2 on bad arguments.
 */
#define _GNU_SOURCE
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gst/gst.h>
#include <gst/video/video.h>

#define MAX_RUNS 32
#define MAX_REPS 64
#define CSV_HEADER "name,format,frames,cpu_ms,wall_ms,cpu_above,wall_above," \
    "cpu_above_min,cpu_above_max,element_cpu_ms,element_wall_ms"

typedef struct {
    const char *name, *format, *element; /* element "" = baseline */
    int baseline;       /* index of the baseline of this format, -1: none */
    double *cpu, *wall; /* ms per frame, per round */
    double *ecpu, *ewall; /* in the tracker, ms per frame, per round */
    GString *tracks;    /* of the first round */
} run_spec;

/* What one pipeline's probe and bus handler collect. */
typedef struct {
    GMutex lock;
    long frames;
    double in_cpu, in_wall;     /* when the buffer entered the tracker */
    double elem_cpu, elem_wall; /* the tracker's time, summed, ms */
    bool have_match;    /* a template_match message not yet written */
    gint mx, my, mw, mh;
    GString *out;
} collect;

static double
clock_ms(clockid_t id)
{
    struct timespec ts;

    clock_gettime(id, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void
add_line(GString *out, long frame, gint id, gint x, gint y, gint w, gint h)
{
    g_string_append_printf(out, "%ld,%d,%d,%d,%d,%d,1,-1,-1,-1\n", frame, id,
                           x, y, w, h);
}

/* The tracker's own time: from its sink pad to its src pad, in the one
 * streaming thread that runs its (in-place) transform. */
static GstPadProbeReturn
on_tracker_in(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    collect *c = data;

    (void)pad;
    (void)info;
    c->in_cpu = clock_ms(CLOCK_THREAD_CPUTIME_ID);
    c->in_wall = clock_ms(CLOCK_MONOTONIC);
    return GST_PAD_PROBE_OK;
}

static GstPadProbeReturn
on_tracker_out(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    collect *c = data;

    (void)pad;
    (void)info;
    c->elem_cpu += clock_ms(CLOCK_THREAD_CPUTIME_ID) - c->in_cpu;
    c->elem_wall += clock_ms(CLOCK_MONOTONIC) - c->in_wall;
    return GST_PAD_PROBE_OK;
}

static GstBusSyncReply
on_sync_message(GstBus *bus, GstMessage *msg, gpointer data)
{
    collect *c = data;
    const GstStructure *s;
    guint x, y, w, h;

    (void)bus;
    if (GST_MESSAGE_TYPE(msg) != GST_MESSAGE_ELEMENT)
        return GST_BUS_PASS;
    s = gst_message_get_structure(msg);
    if (gst_structure_has_name(s, "template_match") &&
        gst_structure_get(s, "x", G_TYPE_UINT, &x, "y", G_TYPE_UINT, &y,
                          "width", G_TYPE_UINT, &w, "height", G_TYPE_UINT, &h,
                          NULL)) {
        g_mutex_lock(&c->lock);
        c->have_match = true;
        c->mx = (gint)x;
        c->my = (gint)y;
        c->mw = (gint)w;
        c->mh = (gint)h;
        g_mutex_unlock(&c->lock);
    }
    /* Nothing else reads element messages; do not queue one a frame. */
    return GST_BUS_DROP;
}

static GstPadProbeReturn
on_buffer(GstPad *pad, GstPadProbeInfo *info, gpointer data)
{
    collect *c = data;
    GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
    gpointer state = NULL;
    GstMeta *meta;

    (void)pad;
    g_mutex_lock(&c->lock);
    c->frames++;
    if (c->have_match) {
        add_line(c->out, c->frames, 1, c->mx, c->my, c->mw, c->mh);
        c->have_match = false;
    }
    while ((meta = gst_buffer_iterate_meta_filtered(buf, &state,
                GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) != NULL) {
        GstVideoRegionOfInterestMeta *roi =
            (GstVideoRegionOfInterestMeta *)meta;
        const char *type = g_quark_to_string(roi->roi_type);
        gint id;

        if (strcmp(type, "object") == 0)
            id = 1;
        else if (strcmp(type, "track") == 0)
            id = roi->id;
        else
            continue;
        add_line(c->out, c->frames, id, (gint)roi->x, (gint)roi->y,
                 (gint)roi->w, (gint)roi->h);
    }
    g_mutex_unlock(&c->lock);
    return GST_PAD_PROBE_OK;
}

/* Runs one pipeline to EOS.  Returns 0 with the frames seen, the ms of CPU
 * and wall time and the tracks, or -1 after saying what went wrong. */
static int
run_once(const char *source, const run_spec *r, long *frames, double *cpu,
         double *wall, double *ecpu, double *ewall, GString *tracks)
{
    gchar *desc;
    GstElement *pipe;
    GstElement *sink = NULL;
    GstPad *pad = NULL;
    GstBus *bus = NULL;
    GError *err = NULL;
    collect c;
    double c0, w0;
    int rc = -1;
    bool done = false;

    if (r->element[0] != '\0')
        desc = g_strdup_printf("%s ! videoconvert ! video/x-raw,format=%s ! "
                               "%s name=peertracker ! "
                               "fakesink name=peersink sync=false",
                               source, r->format, r->element);
    else
        desc = g_strdup_printf("%s ! videoconvert ! video/x-raw,format=%s ! "
                               "fakesink name=peersink sync=false", source,
                               r->format);
    pipe = gst_parse_launch(desc, &err);
    if (pipe == NULL || err != NULL) {
        fprintf(stderr, "bench-peers: %s: could not build \"%s\": %s\n",
                r->name, desc, err ? err->message : "unknown error");
        g_clear_error(&err);
        goto done;
    }
    memset(&c, 0, sizeof c);
    g_mutex_init(&c.lock);
    c.out = tracks;
    sink = gst_bin_get_by_name(GST_BIN(pipe), "peersink");
    pad = gst_element_get_static_pad(sink, "sink");
    gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, &c, NULL);
    if (r->element[0] != '\0') {
        GstElement *t = gst_bin_get_by_name(GST_BIN(pipe), "peertracker");
        GstPad *in = gst_element_get_static_pad(t, "sink");
        GstPad *o = gst_element_get_static_pad(t, "src");

        gst_pad_add_probe(in, GST_PAD_PROBE_TYPE_BUFFER, on_tracker_in, &c,
                          NULL);
        gst_pad_add_probe(o, GST_PAD_PROBE_TYPE_BUFFER, on_tracker_out, &c,
                          NULL);
        gst_object_unref(in);
        gst_object_unref(o);
        gst_object_unref(t);
    }
    bus = gst_element_get_bus(pipe);
    gst_bus_set_sync_handler(bus, on_sync_message, &c, NULL);

    c0 = clock_ms(CLOCK_PROCESS_CPUTIME_ID);
    w0 = clock_ms(CLOCK_MONOTONIC);
    if (gst_element_set_state(pipe, GST_STATE_PLAYING) ==
        GST_STATE_CHANGE_FAILURE) {
        fprintf(stderr, "bench-peers: %s: the pipeline would not start\n",
                r->name);
        done = true;
    }
    while (!done) {
        GstMessage *m = gst_bus_timed_pop_filtered(bus, GST_CLOCK_TIME_NONE,
            GST_MESSAGE_EOS | GST_MESSAGE_ERROR | GST_MESSAGE_WARNING);
        GError *e = NULL;
        gchar *dbg = NULL;

        switch (GST_MESSAGE_TYPE(m)) {
        case GST_MESSAGE_EOS:
            *cpu = clock_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
            *wall = clock_ms(CLOCK_MONOTONIC) - w0;
            rc = 0;
            done = true;
            break;
        case GST_MESSAGE_ERROR:
        case GST_MESSAGE_WARNING:
            if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR)
                gst_message_parse_error(m, &e, &dbg);
            else
                gst_message_parse_warning(m, &e, &dbg);
            fprintf(stderr, "bench-peers: %s: %s from %s: %s (%s)\n",
                    r->name, GST_MESSAGE_TYPE_NAME(m),
                    GST_OBJECT_NAME(GST_MESSAGE_SRC(m)), e->message,
                    dbg ? dbg : "");
            g_clear_error(&e);
            g_free(dbg);
            done = true;
            break;
        default:
            break;
        }
        gst_message_unref(m);
    }
    gst_element_set_state(pipe, GST_STATE_NULL);
    gst_bus_set_sync_handler(bus, NULL, NULL, NULL);
    *frames = c.frames;
    *ecpu = c.elem_cpu;
    *ewall = c.elem_wall;
    g_mutex_clear(&c.lock);
done:
    if (bus != NULL)
        gst_object_unref(bus);
    if (pad != NULL)
        gst_object_unref(pad);
    if (sink != NULL)
        gst_object_unref(sink);
    if (pipe != NULL)
        gst_object_unref(pipe);
    g_free(desc);
    return rc;
}

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return x < y ? -1 : x > y;
}

/* Median of v[0..n-1] (1 <= n <= MAX_REPS; v is left as it is), and the
 * smallest and largest if lo and hi are not NULL. */
static double
median(const double *v, int n, double *lo, double *hi)
{
    double s[MAX_REPS];

    memcpy(s, v, (size_t)n * sizeof *v);
    qsort(s, (size_t)n, sizeof *s, cmp_double);
    if (lo != NULL)
        *lo = s[0];
    if (hi != NULL)
        *hi = s[n - 1];
    return n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
}

static int
write_tracks(const char *dir, const run_spec *r)
{
    gchar *path = g_strdup_printf("%s/%s.txt", dir, r->name);
    FILE *f = fopen(path, "w");
    int rc = 0;

    if (f == NULL || fwrite(r->tracks->str, 1, r->tracks->len, f) !=
        r->tracks->len) {
        fprintf(stderr, "bench-peers: could not write \"%s\"\n", path);
        rc = -1;
    }
    if (f != NULL && fclose(f) != 0)
        rc = -1;
    g_free(path);
    return rc;
}

static void
usage(FILE *f)
{
    fputs("usage: bench-peers --source DESC --out DIR [--frames N] "
          "[--reps R]\n"
          "                   --run 'NAME|FORMAT|ELEMENT' [--run ...]\n"
          "An empty ELEMENT is the baseline of FORMAT.  Prints CSV:\n"
          CSV_HEADER "\n", f);
}

int
main(int argc, char **argv)
{
    const char *source = NULL, *out = NULL;
    long want_frames = 0;
    int reps = 5, nruns = 0, rc = 1;
    run_spec runs[MAX_RUNS];
    long frames[MAX_RUNS];
    double above[2][MAX_REPS];

    gst_init(&argc, &argv);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *a = i + 1 < argc ? argv[i + 1] : NULL;

        if (strcmp(o, "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (a == NULL) {
            usage(stderr);
            return 2;
        }
        i++;
        if (strcmp(o, "--source") == 0) {
            source = a;
        } else if (strcmp(o, "--out") == 0) {
            out = a;
        } else if (strcmp(o, "--frames") == 0) {
            want_frames = atol(a);
        } else if (strcmp(o, "--reps") == 0) {
            reps = atoi(a);
        } else if (strcmp(o, "--run") == 0 && nruns < MAX_RUNS) {
            gchar **f = g_strsplit(a, "|", 3);

            if (g_strv_length(f) != 3 || f[0][0] == '\0' ||
                f[1][0] == '\0') {
                fprintf(stderr, "bench-peers: --run needs "
                        "NAME|FORMAT|ELEMENT, not '%s'\n", a);
                return 2;
            }
            runs[nruns].name = f[0];
            runs[nruns].format = f[1];
            runs[nruns].element = f[2];
            nruns++;    /* f's strings live until exit */
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (source == NULL || out == NULL || nruns == 0 || reps < 1 ||
        reps > MAX_REPS) {
        usage(stderr);
        return 2;
    }
    for (int k = 0; k < nruns; k++) {
        runs[k].baseline = -1;
        for (int b = 0; b < nruns; b++)
            if (runs[b].element[0] == '\0' &&
                strcmp(runs[b].format, runs[k].format) == 0)
                runs[k].baseline = b;
        if (runs[k].baseline < 0) {
            fprintf(stderr, "bench-peers: %s: no baseline run for format "
                    "%s\n", runs[k].name, runs[k].format);
            return 2;
        }
        runs[k].cpu = g_new0(double, reps);
        runs[k].wall = g_new0(double, reps);
        runs[k].ecpu = g_new0(double, reps);
        runs[k].ewall = g_new0(double, reps);
        runs[k].tracks = g_string_new(NULL);
    }

    for (int rep = 0; rep < reps; rep++) {
        for (int j = 0; j < nruns; j++) {
            run_spec *r = &runs[(j + rep) % nruns];
            GString *t = rep == 0 ? r->tracks : g_string_new(NULL);
            long n = 0;
            int k = (int)(r - runs);

            if (run_once(source, r, &n, &r->cpu[rep], &r->wall[rep],
                         &r->ecpu[rep], &r->ewall[rep], t) < 0)
                goto done;
            if (n < 1 || (want_frames > 0 && n != want_frames)) {
                fprintf(stderr, "bench-peers: %s: %ld frames, expected "
                        "%ld\n", r->name, n, want_frames);
                goto done;
            }
            if (rep == 0)
                frames[k] = n;
            else if (!g_string_equal(t, r->tracks))
                fprintf(stderr, "bench-peers: %s: round %d's tracks differ "
                        "from round 1's (round 1's are kept)\n", r->name,
                        rep + 1);
            if (rep > 0)
                g_string_free(t, TRUE);
            r->cpu[rep] /= (double)n;
            r->wall[rep] /= (double)n;
            r->ecpu[rep] /= (double)n;
            r->ewall[rep] /= (double)n;
        }
    }

    puts(CSV_HEADER);
    for (int k = 0; k < nruns; k++) {
        run_spec *r = &runs[k], *b = &runs[r->baseline];
        bool base = r->element[0] == '\0';

        if (!base && write_tracks(out, r) < 0)
            goto done;
        for (int rep = 0; rep < reps; rep++) {
            above[0][rep] = r->cpu[rep] - b->cpu[rep];
            above[1][rep] = r->wall[rep] - b->wall[rep];
        }
        printf("%s,%s,%ld,%.4f,%.4f", r->name, r->format, frames[k],
               median(r->cpu, reps, NULL, NULL),
               median(r->wall, reps, NULL, NULL));
        if (base) {
            puts(",,,,,,");
        } else {
            double lo, hi, ca = median(above[0], reps, &lo, &hi);

            printf(",%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", ca,
                   median(above[1], reps, NULL, NULL), lo, hi,
                   median(r->ecpu, reps, NULL, NULL),
                   median(r->ewall, reps, NULL, NULL));
        }
    }
    rc = 0;
done:
    for (int k = 0; k < nruns; k++) {
        g_free(runs[k].cpu);
        g_free(runs[k].wall);
        g_free(runs[k].ecpu);
        g_free(runs[k].ewall);
        if (runs[k].tracks != NULL)
            g_string_free(runs[k].tracks, TRUE);
    }
    return rc;
}
