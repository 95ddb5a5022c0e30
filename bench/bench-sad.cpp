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

struct search_job {
    lt_image frame;
    const uint8_t *tmpl;
    int n, cx, cy, search;
    lt_match m;
};

void
run_search(void *arg)
{
    search_job *j = static_cast<search_job *>(arg);

    lt_sad_search(&j->frame, j->tmpl, j->n, j->n, j->cx, j->cy, j->search,
                  &j->m);
}

struct map_job {
    lt_sad_map_fn k;
    const uint8_t *src, *tmpl;
    int stride, n, side;
    uint32_t *map;
};

void
run_map(void *arg)
{
    map_job *j = static_cast<map_job *>(arg);

    j->k(j->src, j->stride, j->tmpl, j->n, j->n, j->n, j->side, j->side,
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
        int r = search / 2, side = 2 * r + 1, half = n / 2;
        int cx = w / 2, cy = h / 2;
        std::vector<uint8_t> frame((size_t)w * h), prev((size_t)w * h);
        std::vector<uint32_t> map((size_t)side * side);
        std::vector<uint8_t> tmpl((size_t)n * n);
        search_job sj;
        map_job mj;
        cv_job cj;
        double t_cv, t_cv_default, bytes;

        /* The target moved by (+5, -3) since the template was cut from the
         * previous frame, and the sensor's noise is new: -4..+4 grey
         * levels a pixel, so that the match is not exact. */
        texture(prev.data(), w, h, (uint64_t)w);
        {
            uint32_t z = 12345;

            for (size_t i = 0; i < frame.size(); i++) {
                int v;

                z = z * 1103515245u + 12345u;
                v = prev[i] + (int)((z >> 16) % 9) - 4;
                frame[i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
            }
        }
        for (int y = 0; y < n; y++)
            for (int x = 0; x < n; x++)
                tmpl[(size_t)y * n + x] =
                    prev[(size_t)(cy - half - 3 + y) * w + cx - half + 5 + x];
        lt_image_init(&sj.frame, frame.data(), w, w, h, LT_FORMAT_GRAY8);
        sj.tmpl = tmpl.data();
        sj.n = n;
        sj.cx = cx;
        sj.cy = cy;
        sj.search = search;

        cj.window = cv::Mat(h, w, CV_8UC1, frame.data())(
            cv::Rect(cx - half - r, cy - half - r, side + n - 1,
                     side + n - 1));
        cj.tmpl = cv::Mat(n, n, CV_8UC1, tmpl.data());
        t_cv = bench_time(run_cv, &cj, min_s);
        cv::setNumThreads(default_threads);
        t_cv_default = bench_time(run_cv, &cj, min_s);
        cv::setNumThreads(1);

        mj.src = frame.data() + (size_t)(cy - half - r) * w + cx - half - r;
        mj.tmpl = tmpl.data();
        mj.stride = w;
        mj.n = n;
        mj.side = side;
        mj.map = map.data();
        bytes = (double)n * n * side * side;
        uint32_t c_sad = 0;

        for (lt_simd s : all_sets) {
            double t_search, t_map;

            if (!lt_simd_available(s))
                continue;
            lt_simd_select(s);
            mj.k = lt_kernels_of(s)->sad_map;
            t_search = bench_time(run_search, &sj, min_s);
            t_map = bench_time(run_map, &mj, min_s);
            /* Every set finds the C kernels' match, at (5, -3). */
            if (s == LT_SIMD_C)
                c_sad = sj.m.sad;
            if (sj.m.dx != 5 || sj.m.dy != -3 || sj.m.sad != c_sad ||
                sj.m.candidates != side * side) {
                std::fprintf(stderr, "bench-sad: %s found (%d,%d) sad %u, "
                             "not (5,-3) sad %u\n", lt_simd_name(s), sj.m.dx,
                             sj.m.dy, sj.m.sad, c_sad);
                return 1;
            }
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
    return 0;
}
