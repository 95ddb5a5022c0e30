/* SAD search benchmark: for 640x480 and 1920x1080 textured frames, the time
 * of one target's search per frame with each kernel set (default N_t,
 * N_search = W / 10), the bytes compared per cycle next to the peak of the
 * SAD instructions, and cv::matchTemplate (TM_SQDIFF) plus minMaxLoc on the
 * same window, measured in the same run, as a ratio.  OpenCV runs on one
 * thread (cv::setNumThreads(1)), as libtrack does; its default thread count
 * is measured too, for reference.  Prints markdown. */
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include "bench-common.h"
#include "kernels.h"
}

namespace {

const lt_simd all_sets[] = { LT_SIMD_C, LT_SIMD_SSE2, LT_SIMD_AVX2,
                             LT_SIMD_AVX512, LT_SIMD_NEON };

/* A seeded texture like an aerial view: value noise at two scales plus
 * grain, so that the SAD surface has one clear minimum. */
void
texture(uint8_t *dst, int w, int h, uint64_t seed)
{
    uint64_t s = seed * 0x9e3779b97f4a7c15ull + 1;
    auto rnd = [&s]() {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        return (uint32_t)((s * 0x2545f4914f6cdd1dull) >> 32);
    };
    const int cells[2] = { 32, 7 };
    std::vector<float> acc((size_t)w * h, 0.0f);

    for (int k = 0; k < 2; k++) {
        int c = cells[k], gw = w / c + 2, gh = h / c + 2;
        std::vector<float> g((size_t)gw * gh);

        for (float &v : g)
            v = (float)(rnd() % 256);
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w; x++) {
                int gx = x / c, gy = y / c;
                float fx = (float)(x % c) / (float)c;
                float fy = (float)(y % c) / (float)c;
                float a = g[(size_t)gy * gw + gx], b = g[(size_t)gy * gw + gx + 1];
                float d = g[(size_t)(gy + 1) * gw + gx];
                float e = g[(size_t)(gy + 1) * gw + gx + 1];
                float v = (a * (1 - fx) + b * fx) * (1 - fy) +
                          (d * (1 - fx) + e * fx) * fy;

                acc[(size_t)y * w + x] += k == 0 ? 0.6f * v : 0.3f * v;
            }
        }
    }
    for (size_t i = 0; i < acc.size(); i++) {
        int v = (int)acc[i] + (int)(rnd() % 25);

        dst[i] = (uint8_t)(v > 255 ? 255 : v);
    }
}

/* A search for an n x n template (lt_sad_search), or with rect a tw x th
 * one (lt_sad_search_rect, tw = n), over a square window. */
struct search_job {
    lt_image frame;
    const uint8_t *tmpl;
    int n, th, cx, cy, search;
    bool rect;
    lt_match m;
};

void
run_search(void *arg)
{
    search_job *j = static_cast<search_job *>(arg);

    if (j->rect)
        lt_sad_search_rect(&j->frame, j->tmpl, j->n, j->n, j->th, j->cx,
                           j->cy, j->search, j->search, &j->m);
    else
        lt_sad_search(&j->frame, j->tmpl, j->n, j->n, j->cx, j->cy,
                      j->search, &j->m);
}

struct map_job {
    lt_sad_map_fn k;
    const uint8_t *src, *tmpl;
    int stride, n, th, side;
    uint32_t *map;
};

void
run_map(void *arg)
{
    map_job *j = static_cast<map_job *>(arg);

    j->k(j->src, j->stride, j->tmpl, j->n, j->n, j->th, j->side, j->side,
         j->map, j->side);
}

struct cv_job {
    cv::Mat window, tmpl, result;
    cv::Point loc;
};

void
run_cv(void *arg)
{
    cv_job *j = static_cast<cv_job *>(arg);
    double lo, hi;
    cv::Point hi_loc;

    cv::matchTemplate(j->window, j->tmpl, j->result, cv::TM_SQDIFF);
    cv::minMaxLoc(j->result, &lo, &hi, &j->loc, &hi_loc);
}

/* A textured previous frame and the frame searched: the target moved by
 * (+5, -3) since the template was cut from the previous frame, and the
 * sensor's noise is new, -4..+4 grey levels a pixel, so that the match is
 * not exact. */
void
make_frames(int w, int h, std::vector<uint8_t> &prev,
            std::vector<uint8_t> &frame)
{
    uint32_t z = 12345;

    prev.resize((size_t)w * h);
    frame.resize((size_t)w * h);
    texture(prev.data(), w, h, (uint64_t)w);
    for (size_t i = 0; i < frame.size(); i++) {
        int v;

        z = z * 1103515245u + 12345u;
        v = prev[i] + (int)((z >> 16) % 9) - 4;
        frame[i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
}

/* The tw x th template of centre (cx + 5, cy - 3) in prev. */
void
cut_template(const std::vector<uint8_t> &prev, int w, int cx, int cy, int tw,
             int th, std::vector<uint8_t> &tmpl)
{
    tmpl.resize((size_t)tw * th);
    for (int y = 0; y < th; y++)
        for (int x = 0; x < tw; x++)
            tmpl[(size_t)y * tw + x] =
                prev[(size_t)(cy - th / 2 - 3 + y) * w + cx - tw / 2 + 5 + x];
}

#if defined(__x86_64__)
/* The core clock: a chain of dependent imuls, 3 cycles each on every x86-64
 * core of the last decade, timed on the monotonic clock. */
double
core_hz(void)
{
    double best = 0;

    for (int rep = 0; rep < 5; rep++) {
        long n = 20000000;
        uint64_t x = 3, m = 5;
        double t0 = bench_now(), t1;

        for (long i = 0; i < n; i++)
            __asm__ volatile("imul %1, %0\n\timul %1, %0" : "+r"(x) : "r"(m));
        t1 = bench_now();
        if (6.0 * (double)n / (t1 - t0) > best)
            best = 6.0 * (double)n / (t1 - t0);
    }
    return best;
}

/* Twelve independent SAD instructions per iteration (same sources, separate
 * destinations): their issue rate, in instructions per second. */
#define TWELVE(i) i(0) i(1) i(2) i(3) i(4) i(5) i(6) i(7) i(8) i(9) i(10) i(11)
#define PSADBW_X(k) "psadbw %%xmm14, %%xmm" #k "\n\t"
#define PSADBW_Y(k) "vpsadbw %%ymm14, %%ymm15, %%ymm" #k "\n\t"
#define MPSADBW_Y(k) "vmpsadbw $0, %%ymm14, %%ymm15, %%ymm" #k "\n\t"
#define PSADBW_Z(k) "vpsadbw %%zmm14, %%zmm15, %%zmm" #k "\n\t"
#define DBPSADBW_Z(k) "vdbpsadbw $0x94, %%zmm14, %%zmm15, %%zmm" #k "\n\t"
#define CLOBBER "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6",       \
    "xmm7", "xmm8", "xmm9", "xmm10", "xmm11"
#define ISSUE_LOOP(name, body)                                                \
    void name(long n)                                                         \
    {                                                                         \
        for (long i = 0; i < n; i++)                                          \
            __asm__ volatile(TWELVE(body) ::: CLOBBER);                       \
    }
ISSUE_LOOP(loop_psadbw_x, PSADBW_X)
ISSUE_LOOP(loop_psadbw_y, PSADBW_Y)
ISSUE_LOOP(loop_mpsadbw_y, MPSADBW_Y)
ISSUE_LOOP(loop_psadbw_z, PSADBW_Z)
ISSUE_LOOP(loop_dbpsadbw_z, DBPSADBW_Z)

double
issue_rate(void (*loop)(long))
{
    double best = 0;

    loop(100000);
    for (int rep = 0; rep < 5; rep++) {
        long n = 2000000;
        double t0 = bench_now(), t1;

        loop(n);
        t1 = bench_now();
        if (12.0 * (double)n / (t1 - t0) > best)
            best = 12.0 * (double)n / (t1 - t0);
    }
    return best;
}
#else
double
core_hz(void)
{
    return 0;
}
#endif

/* The SAD instructions: what each set's kernel uses, and the bytes it
 * compares per instruction. */
struct sad_insn {
    lt_simd set;
    const char *name;
    int bytes;          /* bytes compared per instruction */
    bool used;          /* the kernel's workhorse */
#if defined(__x86_64__)
    void (*loop)(long);
#endif
};

const sad_insn insns[] = {
#if defined(__x86_64__)
    { LT_SIMD_SSE2, "psadbw xmm", 16, true, loop_psadbw_x },
    { LT_SIMD_AVX2, "vpsadbw ymm", 32, false, loop_psadbw_y },
    { LT_SIMD_AVX2, "vmpsadbw ymm", 64, true, loop_mpsadbw_y },
    { LT_SIMD_AVX512, "vpsadbw zmm", 64, false, loop_psadbw_z },
    { LT_SIMD_AVX512, "vdbpsadbw zmm", 128, true, loop_dbpsadbw_z },
#else
    { LT_SIMD_NEON, "uabal (8 lanes)", 8, true },
#endif
};

/* Bytes per cycle of the psadbw-family instruction of the set's width
 * issued once per cycle on one port (the brief's yardstick). */
int
psadbw_peak(lt_simd s)
{
    switch (s) {
    case LT_SIMD_SSE2: return 16;
    case LT_SIMD_AVX2: return 32;
    case LT_SIMD_AVX512: return 64;
    default: return 0;
    }
}

/* The same for the instruction the set's kernel is built on. */
int
kernel_peak(lt_simd s)
{
    for (const sad_insn &i : insns)
        if (i.set == s && i.used)
            return i.bytes;
    return 0;
}

/* Everything one benchmarked search needs: the frames, the template, the
 * jobs for lt_sad_search (or, with rect, lt_sad_search_rect), for the
 * kernel alone and for OpenCV over the same window around the centre. */
struct search_case {
    std::vector<uint8_t> frame, prev, tmpl;
    std::vector<uint32_t> map;
    search_job sj;
    map_job mj;
    cv_job cj;
    int side;
    double bytes;
};

void
search_case_init(search_case &c, int w, int h, int tw, int th, int search,
                 bool rect)
{
    int r = search / 2, cx = w / 2, cy = h / 2;
    int x0 = cx - tw / 2 - r, y0 = cy - th / 2 - r;

    c.side = 2 * r + 1;
    c.bytes = (double)tw * th * c.side * c.side;
    c.map.resize((size_t)c.side * c.side);
    make_frames(w, h, c.prev, c.frame);
    cut_template(c.prev, w, cx, cy, tw, th, c.tmpl);
    lt_image_init(&c.sj.frame, c.frame.data(), w, w, h, LT_FORMAT_GRAY8);
    c.sj.tmpl = c.tmpl.data();
    c.sj.n = tw;
    c.sj.th = th;
    c.sj.rect = rect;
    c.sj.cx = cx;
    c.sj.cy = cy;
    c.sj.search = search;
    c.cj.window = cv::Mat(h, w, CV_8UC1, c.frame.data())(
        cv::Rect(x0, y0, c.side + tw - 1, c.side + th - 1));
    c.cj.tmpl = cv::Mat(th, tw, CV_8UC1, c.tmpl.data());
    c.mj.src = c.frame.data() + (size_t)y0 * w + x0;
    c.mj.tmpl = c.tmpl.data();
    c.mj.stride = w;
    c.mj.n = tw;
    c.mj.th = th;
    c.mj.side = c.side;
    c.mj.map = c.map.data();
}

/* Times the search and the kernel alone with set s.  Every set must find
 * the C kernels' match, at (5, -3): c_sad is set by the C run.  Returns
 * false, with a message, if it does not. */
bool
search_case_time(search_case &c, lt_simd s, double min_s, uint32_t &c_sad,
                 double &t_search, double &t_map)
{
    const lt_match &m = c.sj.m;

    lt_simd_select(s);
    c.mj.k = lt_kernels_of(s)->sad_map;
    t_search = bench_time(run_search, &c.sj, min_s);
    t_map = bench_time(run_map, &c.mj, min_s);
    if (s == LT_SIMD_C)
        c_sad = m.sad;
    if (m.dx != 5 || m.dy != -3 || m.sad != c_sad ||
        m.candidates != c.side * c.side) {
        std::fprintf(stderr, "bench-sad: %s %dx%d found (%d,%d) sad %u, not "
                     "(5,-3) sad %u\n", lt_simd_name(s), c.sj.n, c.sj.th, m.dx,
                     m.dy, m.sad, c_sad);
        return false;
    }
    return true;
}

/* Rectangular templates of vehicle shapes (a car seen from above is about
 * twice as long as wide) at 1280x720 with its default window, N_search =
 * 128 on both axes: lt_sad_search_rect with each set, its kernel alone,
 * and cv::matchTemplate (TM_SQDIFF) plus minMaxLoc on the same window.
 * Returns 1 if a set misses the planted offset or disagrees with C. */
int
rect_rows(double tsc, double min_s)
{
    const int w = 1280, h = 720, shapes[][2] = { { 24, 12 }, { 40, 20 },
                                                 { 64, 32 } };
    int search = lt_default_search_size(w, h);

    std::printf("\n### Rectangular templates (vehicle shapes), %dx%d, "
                "search window %dx%d\n\n", w, h, search, search);
    std::printf("| template | candidates | kernel set | search us | map only "
                "us | bytes/TSC cycle | matchTemplate / search |\n"
                "|---|---:|---|---:|---:|---:|---:|\n");
    for (const auto &shape : shapes) {
        int tw = shape[0], th = shape[1];
        uint32_t c_sad = 0;
        search_case c;
        double t_cv;

        search_case_init(c, w, h, tw, th, search, true);
        t_cv = bench_time(run_cv, &c.cj, min_s);
        for (lt_simd s : all_sets) {
            double t_search, t_map;

            if (!lt_simd_available(s))
                continue;
            if (!search_case_time(c, s, min_s, c_sad, t_search, t_map))
                return 1;
            std::printf("| %dx%d | %d | %s | %.1f | %.1f | %.1f | %.1fx |\n",
                        tw, th, c.side * c.side, lt_simd_name(s),
                        t_search * 1e6, t_map * 1e6,
                        c.bytes / (t_search * tsc), t_cv / t_search);
        }
        std::printf("| %dx%d | %d | cv::matchTemplate, 1 thread | %.1f | | "
                    "%.1f | 1.0x |\n", tw, th, c.side * c.side, t_cv * 1e6,
                    c.bytes / (t_cv * tsc));
    }
    lt_simd_select(LT_SIMD_AUTO);
    return 0;
}

} // namespace

int
main(void)
{
    const int sizes[3][2] = { { 640, 480 }, { 1280, 720 }, { 1920, 1080 } };
    const double tsc = bench_cycle_hz(), core = core_hz();
    const double min_s = 0.3;
    int default_threads = cv::getNumThreads();

    std::printf("## SAD search, one target per frame\n\n");
    std::printf("CPU: %s. Cycle counter (TSC) %.2f GHz; core clock %s",
                bench_cpu_name(), tsc * 1e-9,
                core > 0 ? "" : "unknown.\n");
    if (core > 0)
        std::printf("%.2f GHz, measured with a dependent imul chain (turbo: "
                    "bytes per core cycle = bytes per TSC cycle x %.2f).\n",
                    core * 1e-9, tsc / core);
    std::printf("OpenCV %s, cv::setNumThreads(1): single-threaded, like "
                "libtrack (default: %d threads, also measured below).\n\n",
                CV_VERSION, default_threads);

#if defined(__x86_64__)
    std::printf("SAD instructions issued back to back on this core (12 "
                "independent per loop):\n\n");
    std::printf("| set | instruction | bytes compared | issued per core "
                "cycle | bytes per core cycle |\n|---|---|---:|---:|---:|\n");
    for (const sad_insn &i : insns) {
        double per;

        if (!lt_simd_available(i.set))
            continue;
        per = issue_rate(i.loop) / core;
        std::printf("| %s | %s%s | %d | %.2f | %.0f |\n", lt_simd_name(i.set),
                    i.name, i.used ? " (kernel)" : "", i.bytes, per,
                    per * i.bytes);
    }
    std::printf("\n");
#endif

    cv::setNumThreads(1);
    std::printf("| frame | N_t | N_search | candidates | kernel set | search "
                "us | map only us | bytes/TSC cycle | bytes/core cycle | "
                "psadbw peak | kernel insn peak | matchTemplate / search |\n"
                "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto &size : sizes) {
        int w = size[0], h = size[1];
        int n = lt_default_template_size(w, h);
        int search = lt_default_search_size(w, h);
        int side = 2 * (search / 2) + 1;
        uint32_t c_sad = 0;
        search_case c;
        double t_cv, t_cv_default, bytes;

        search_case_init(c, w, h, n, n, search, false);
        bytes = c.bytes;
        t_cv = bench_time(run_cv, &c.cj, min_s);
        cv::setNumThreads(default_threads);
        t_cv_default = bench_time(run_cv, &c.cj, min_s);
        cv::setNumThreads(1);

        for (lt_simd s : all_sets) {
            double t_search, t_map;

            if (!lt_simd_available(s))
                continue;
            if (!search_case_time(c, s, min_s, c_sad, t_search, t_map))
                return 1;
            std::printf("| %dx%d | %d | %d | %d | %s | %.1f | %.1f | %.1f | ",
                        w, h, n, search, side * side, lt_simd_name(s),
                        t_search * 1e6, t_map * 1e6, bytes / (t_search * tsc));
            if (core > 0)
                std::printf("%.1f | ", bytes / (t_search * core));
            else
                std::printf("- | ");
            if (psadbw_peak(s))
                std::printf("%d | ", psadbw_peak(s));
            else
                std::printf("- | ");
            if (kernel_peak(s))
                std::printf("%d | ", kernel_peak(s));
            else
                std::printf("- | ");
            std::printf("%.1fx |\n", t_cv / t_search);
        }
        std::printf("| %dx%d | %d | %d | %d | cv::matchTemplate, 1 thread | "
                    "%.1f | | %.1f | | | | 1.0x |\n", w, h, n, search,
                    side * side, t_cv * 1e6, bytes / (t_cv * tsc));
        std::printf("| %dx%d | %d | %d | %d | cv::matchTemplate, %d threads "
                    "(OpenCV's default) | %.1f | | %.1f | | | | %.1fx |\n", w,
                    h, n, search, side * side, default_threads,
                    t_cv_default * 1e6, bytes / (t_cv_default * tsc),
                    t_cv / t_cv_default);
    }
    lt_simd_select(LT_SIMD_AUTO);
    std::printf("\nsearch: lt_sad_search (kernel, clipping, arg-min with the "
                "tie rule); map only: the set's kernel over the same window. "
                "The template is cut from the previous frame; the searched "
                "one has new noise of -4..+4 grey levels a pixel. "
                "Bytes compared = N_t^2 x candidates. Peaks in bytes per "
                "cycle at one instruction per cycle: psadbw of the set's "
                "width, and the instruction the kernel is built on "
                "(vmpsadbw and vdbpsadbw compare 4-byte quads at 8 or 4 "
                "offsets, twice the bytes of a psadbw of the same width). "
                "The last column is the single-threaded matchTemplate time "
                "over the search time; on the default-threads row, over "
                "matchTemplate's own time with those threads.\n");
    if (rect_rows(tsc, min_s))
        return 1;
    std::printf("\nsearch: lt_sad_search_rect, the template cut and the "
                "frame searched as above; bytes compared = tw x th x "
                "candidates.\n");
    return 0;
}
