// Benchmark: vehicle extraction per frame, libtrack's lt_extract() under
// each kernel set against OpenCV's nearest chain measured in the same run:
// cvtColor to HSV, threshold on S, morphologyEx MORPH_CLOSE with the same
// element and iterations, connectedComponentsWithStats (8-connected).  Both
// run on one thread.  The frames are synthetic, seeded: a grey textured
// road with lane marks, saturated rectangles for cars, sensor noise.
#include <cstdint>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <libtrack/libtrack.h>

extern "C" {
#include "kernels.h"
}
#include "bench-common.h"

namespace {

const double MIN_SECONDS = 0.5;

// xorshift64*, so the frames are the same on every run and machine.
struct rng {
    uint64_t s;
    uint32_t next()
    {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        return (uint32_t)((s * 0x2545f4914f6cdd1dull) >> 32);
    }
    int range(int lo, int hi) { return lo + (int)(next() % (uint32_t)(hi - lo + 1)); }
};

cv::Mat
aerial_frame(int w, int h, uint64_t seed)
{
    rng r{ seed };
    cv::Mat f(h, w, CV_8UC3);

    // Asphalt: a coarse blotchy texture in near-neutral grey.
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            int v = 95 + ((x / 13 * 7 + y / 11 * 3) % 9) * 4;
            cv::Vec3b &p = f.at<cv::Vec3b>(y, x);

            p[0] = (uint8_t)(v + 2);
            p[1] = (uint8_t)v;
            p[2] = (uint8_t)(v - 1);
        }
    }
    // Lane marks, white and slightly yellow.
    for (int lane = 1; lane < 4; lane++) {
        int x = w * lane / 4;

        for (int y = 0; y < h; y += h / 12)
            cv::rectangle(f, cv::Rect(x - w / 400 - 1, y, w / 200 + 2, h / 24),
                          cv::Scalar(200, 215, 220), cv::FILLED);
    }
    // Cars: coloured boxes of about a tenth of the frame's side, some grey.
    int cars = 8 + (w * h) / 60000;
    for (int i = 0; i < cars; i++) {
        int cw = r.range(w / 14, w / 7), ch = r.range(h / 14, h / 6);
        int x = r.range(0, w - cw), y = r.range(0, h - ch);
        cv::Scalar c = i % 5 == 4
                           ? cv::Scalar(140, 140, 140)
                           : cv::Scalar(r.range(0, 255), r.range(0, 255),
                                        r.range(0, 255));

        cv::rectangle(f, cv::Rect(x, y, cw, ch), c, cv::FILLED);
        // A windscreen, grey.
        cv::rectangle(f, cv::Rect(x + cw / 5, y + ch / 4, cw * 3 / 5, ch / 6),
                      cv::Scalar(90, 92, 96), cv::FILLED);
    }
    // Sensor noise.
    for (size_t i = 0; i < f.total() * 3; i++) {
        int v = f.data[i] + r.range(-4, 4);

        f.data[i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
    return f;
}

struct lt_job {
    lt_extractor *ex;
    lt_image img;
    lt_blob out[256];
    int n;
};

void
run_lt(void *arg)
{
    lt_job *j = (lt_job *)arg;

    j->n = lt_extract(j->ex, &j->img, 0, j->out, 256);
}

struct cv_job {
    cv::Mat frame, hsv, s, mask, closed, labels, stats, cents, kernel;
    int iterations;
    double thresh;
    int n;
};

void
run_cv(void *arg)
{
    cv_job *j = (cv_job *)arg;

    cv::cvtColor(j->frame, j->hsv, cv::COLOR_BGR2HSV);
    cv::extractChannel(j->hsv, j->s, 1);
    cv::threshold(j->s, j->mask, j->thresh, 255, cv::THRESH_BINARY);
    cv::morphologyEx(j->mask, j->closed, cv::MORPH_CLOSE, j->kernel,
                     cv::Point(-1, -1), j->iterations);
    j->n = cv::connectedComponentsWithStats(j->closed, j->labels, j->stats,
                                            j->cents, 8, CV_32S);
}

// The stages of lt_extract() alone, with the fastest kernel.
struct stage_job {
    lt_satmask_fn fn;
    lt_image img;
    int q, radius, nw;
    std::vector<uint64_t> mask, dil, closed, scratch;
    lt_labeller lb;
};

void
run_mask(void *arg)
{
    stage_job *j = (stage_job *)arg;

    for (int y = 0; y < j->img.height; y++)
        j->fn(j->img.data + (size_t)y * j->img.stride, j->img.width,
              j->img.format, j->q, j->mask.data() + (size_t)y * j->nw);
}

void
run_close(void *arg)
{
    stage_job *j = (stage_job *)arg;

    lt_bits_morph(j->mask.data(), j->dil.data(), j->img.width, j->img.height,
                  j->radius, false, j->scratch.data());
    lt_bits_morph(j->dil.data(), j->closed.data(), j->img.width,
                  j->img.height, j->radius, true, j->scratch.data());
}

void
run_label(void *arg)
{
    stage_job *j = (stage_job *)arg;

    lt_labeller_run_bits(&j->lb, j->closed.data());
}

struct morph_job {
    cv::Mat src, dst, kernel;
    int size;
    bool erode;
};

void
run_lt_morph(void *arg)
{
    morph_job *j = (morph_job *)arg;
    lt_image img;

    lt_image_init(&img, j->src.data, (int)j->src.step[0], j->src.cols,
                  j->src.rows, LT_FORMAT_GRAY8);
    if (j->erode)
        lt_erode(&img, j->size, j->dst.data, (int)j->dst.step[0]);
    else
        lt_dilate(&img, j->size, j->dst.data, (int)j->dst.step[0]);
}

void
run_cv_morph(void *arg)
{
    morph_job *j = (morph_job *)arg;

    if (j->erode)
        cv::erode(j->src, j->dst, j->kernel);
    else
        cv::dilate(j->src, j->dst, j->kernel);
}

struct luma_job {
    lt_image img;
    cv::Mat src, dst;
};

void
run_lt_luma(void *arg)
{
    luma_job *j = (luma_job *)arg;

    lt_image_to_gray(&j->img, j->dst.data, (int)j->dst.step[0]);
}

void
run_cv_luma(void *arg)
{
    luma_job *j = (luma_job *)arg;

    cv::cvtColor(j->src, j->dst, cv::COLOR_BGR2GRAY);
}

} // namespace

int
main()
{
    static const struct {
        int w, h;
    } sizes[] = { { 640, 480 }, { 1280, 720 }, { 1920, 1080 } };
    static const lt_simd sets[] = { LT_SIMD_C, LT_SIMD_SSE2, LT_SIMD_AVX2,
                                    LT_SIMD_AVX512, LT_SIMD_NEON };
    lt_simd saved = lt_simd_active();

    cv::setNumThreads(1);
    std::printf("## Vehicle extraction, ms per frame\n\n");
    std::printf("CPU: %s. One thread: cv::setNumThreads(1), libtrack is "
                "single-threaded.\n", bench_cpu_name());
    std::printf("Frame: synthetic aerial road, BGR, seeded.  Chain: "
                "threshold 0.2, 3x3 square, closing x2, 8-connected.\n");
    std::printf("OpenCV %s: cvtColor BGR2HSV + extractChannel S + threshold "
                "51 + morphologyEx CLOSE (3x3, 2 iterations) + "
                "connectedComponentsWithStats.\n\n", CV_VERSION);
    std::printf("| resolution | kernels | libtrack ms | OpenCV ms | OpenCV / "
                "libtrack | detections | components (lt / cv) |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|\n");

    for (const auto &sz : sizes) {
        cv::Mat frame = aerial_frame(sz.w, sz.h, 0x5eed0000u + (unsigned)sz.w);
        cv_job cj;

        cj.frame = frame;
        cj.kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
        cj.iterations = 2;
        cj.thresh = 0.2 * 255;
        double cv_s = bench_time(run_cv, &cj, MIN_SECONDS);

        for (lt_simd set : sets) {
            if (!lt_simd_available(set) || lt_simd_select(set) < 0)
                continue;
            lt_extract_config cfg;
            lt_job lj;

            lt_extract_config_init(&cfg, sz.w, sz.h);
            if (lt_extractor_new(&cfg, &lj.ex) < 0) {
                std::fprintf(stderr, "lt_extractor_new: %s\n", lt_last_error());
                return 1;
            }
            lt_image_init(&lj.img, frame.data, (int)frame.step[0], sz.w, sz.h,
                          LT_FORMAT_BGR);
            double lt_s = bench_time(run_lt, &lj, MIN_SECONDS);

            std::printf("| %dx%d | %s | %.3f | %.3f | %.1f | %d | %d / %d |\n",
                        sz.w, sz.h, lt_simd_name(set), lt_s * 1e3, cv_s * 1e3,
                        cv_s / lt_s, lj.n,
                        lt_extractor_component_count(lj.ex), cj.n - 1);
            lt_extractor_free(lj.ex);
        }
    }

    // Where the time goes, with the fastest kernel set.
    lt_simd_select(LT_SIMD_AUTO);
    std::printf("\n### lt_extract stages, %s kernels, ms per frame\n\n",
                lt_simd_name(lt_simd_active()));
    std::printf("| resolution | saturation mask | closing | labelling |\n");
    std::printf("|---|---:|---:|---:|\n");
    for (const auto &sz : sizes) {
        cv::Mat frame = aerial_frame(sz.w, sz.h, 0x5eed0000u + (unsigned)sz.w);
        stage_job sj;
        size_t plane;

        sj.fn = lt_kernels_active()->satmask_row;
        lt_image_init(&sj.img, frame.data, (int)frame.step[0], sz.w, sz.h,
                      LT_FORMAT_BGR);
        sj.q = lt_saturation_q(0.2);
        sj.radius = 2;
        sj.nw = lt_bits_words(sz.w);
        plane = (size_t)sj.nw * sz.h;
        sj.mask.resize(plane);
        sj.dil.resize(plane);
        sj.closed.resize(plane);
        sj.scratch.resize(lt_bits_morph_scratch_words(sz.w, sz.h, 2));
        if (lt_labeller_init(&sj.lb, sz.w, sz.h,
                             (int)lt_labeller_worst_runs(sz.w, sz.h)) < 0)
            return 1;
        double m = bench_time(run_mask, &sj, MIN_SECONDS / 2);
        double c = bench_time(run_close, &sj, MIN_SECONDS / 2);
        double l = bench_time(run_label, &sj, MIN_SECONDS / 2);

        std::printf("| %dx%d | %.3f | %.3f | %.3f |\n", sz.w, sz.h, m * 1e3,
                    c * 1e3, l * 1e3);
        lt_labeller_release(&sj.lb);
    }

    // The 8-bit building blocks on a grey 1920 x 1080 image.
    std::printf("\n### lt_dilate / lt_erode on 8-bit 1920x1080 grey, ms "
                "(C, auto-vectorised)\n\n");
    std::printf("| operation | size | libtrack ms | OpenCV ms | OpenCV / "
                "libtrack |\n|---|---:|---:|---:|---:|\n");
    {
        cv::Mat frame = aerial_frame(1920, 1080, 0x5eedu), grey;

        cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
        for (int size : { 3, 5, 15 }) {
            for (int e = 0; e < 2; e++) {
                morph_job mj;

                mj.src = grey;
                mj.dst.create(grey.rows, grey.cols, CV_8U);
                mj.kernel = cv::getStructuringElement(cv::MORPH_RECT,
                                                      cv::Size(size, size));
                mj.size = size;
                mj.erode = e != 0;
                double l = bench_time(run_lt_morph, &mj, MIN_SECONDS / 2);
                double c = bench_time(run_cv_morph, &mj, MIN_SECONDS / 2);

                std::printf("| %s | %dx%d | %.3f | %.3f | %.1f |\n",
                            e ? "erode" : "dilate", size, size, l * 1e3,
                            c * 1e3, c / l);
            }
        }
    }
    // Luma of a BGR frame: what the tracker converts of RGB frames.
    std::printf("\n### lt_image_to_gray on BGR 1280x720, ms (the tracker's "
                "luma of RGB frames)\n\n");
    std::printf("| kernels | libtrack ms | ns a pixel | cv::cvtColor BGR2GRAY "
                "ms | OpenCV / libtrack |\n|---|---:|---:|---:|---:|\n");
    {
        luma_job lj;
        double c;

        lj.src = aerial_frame(1280, 720, 0x5eedu);
        lj.dst.create(720, 1280, CV_8U);
        lt_image_init(&lj.img, lj.src.data, (int)lj.src.step[0], 1280, 720,
                      LT_FORMAT_BGR);
        c = bench_time(run_cv_luma, &lj, MIN_SECONDS / 2);
        for (lt_simd set : sets) {
            if (!lt_simd_available(set) || lt_simd_select(set) < 0)
                continue;
            double l = bench_time(run_lt_luma, &lj, MIN_SECONDS / 2);

            std::printf("| %s | %.3f | %.2f | %.3f | %.1f |\n",
                        lt_simd_name(set), l * 1e3, l * 1e9 / (1280 * 720),
                        c * 1e3, c / l);
        }
    }
    lt_simd_select(saved);
    return 0;
}
