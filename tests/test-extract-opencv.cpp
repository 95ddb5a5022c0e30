// OpenCV as an independent oracle for extraction: lt_dilate / lt_erode
// against cv::dilate / cv::erode, lt_label against
// cv::connectedComponentsWithStats, the whole lt_extract chain against
// cv::morphologyEx + cv::connectedComponentsWithStats on the same mask, and
// the saturation image and mask against a plain double-precision evaluation
// of the formula (OpenCV's HSV S is a different saturation, so it cannot be
// the oracle there), over every 24-bit colour.
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <libtrack/libtrack.h>

#include "lt-test.h"

extern "C" {
#include <cmocka.h>
}

static lt_image
view(const cv::Mat &m, lt_format f)
{
    lt_image img;

    lt_image_init(&img, m.data, (int)m.step[0], m.cols, m.rows, f);
    return img;
}

// A w x h CV_8U view into a wider buffer, so the stride is padded.
static cv::Mat
padded(int w, int h, int pad, cv::Mat &owner)
{
    owner.create(h, w + pad, CV_8U);
    owner.setTo(cv::Scalar(77));
    return owner(cv::Rect(0, 0, w, h));
}

enum kind { SPARSE, HALF, BYTES, BLOCKS };

static void
fill(cv::Mat &m, lt_rng *rng, kind k)
{
    for (int y = 0; y < m.rows; y++) {
        uint8_t *row = m.ptr<uint8_t>(y);

        for (int x = 0; x < m.cols; x++) {
            switch (k) {
            case SPARSE:
                row[x] = lt_rng_range(rng, 0, 19) == 0 ? 255 : 0;
                break;
            case HALF:
                row[x] = lt_rng_range(rng, 0, 1) ? 255 : 0;
                break;
            case BYTES:
                row[x] = (uint8_t)lt_rng_u32(rng);
                break;
            case BLOCKS:
                row[x] = 0;
                break;
            }
        }
    }
    if (k == BLOCKS) {
        for (int i = 0; i < 1 + m.cols * m.rows / 200; i++) {
            int bw = lt_rng_range(rng, 1, 12), bh = lt_rng_range(rng, 1, 12);
            int x = lt_rng_range(rng, -5, m.cols), y = lt_rng_range(rng, -5,
                                                                     m.rows);
            cv::Rect r = cv::Rect(x, y, bw, bh) & cv::Rect(0, 0, m.cols,
                                                          m.rows);

            if (r.area() > 0)
                m(r).setTo(cv::Scalar(lt_rng_range(rng, 1, 255)));
        }
    }
}

static void
test_morph_vs_opencv(void **)
{
    static const struct {
        int w, h, pad;
    } sizes[] = { { 1, 1, 0 },   { 1, 17, 3 },  { 17, 1, 0 },
                  { 31, 9, 5 },  { 64, 64, 0 }, { 97, 53, 11 },
                  { 200, 3, 1 }, { 333, 250, 7 } };
    static const int ksizes[] = { 1, 3, 5, 7, 9, 15, 31 };
    lt_rng rng;
    int checked = 0;

    lt_rng_seed(&rng, 4242);
    for (const auto &s : sizes) {
        for (int k = SPARSE; k <= BLOCKS; k++) {
            cv::Mat owner, src = padded(s.w, s.h, s.pad, owner);

            fill(src, &rng, (kind)k);
            lt_image img = view(src, LT_FORMAT_GRAY8);

            for (int ks : ksizes) {
                cv::Mat el = cv::getStructuringElement(cv::MORPH_RECT,
                                                       cv::Size(ks, ks));

                for (int e = 0; e < 2; e++) {
                    cv::Mat want, got(s.h, s.w + 3, CV_8U, cv::Scalar(1));

                    // A copy: on a view, OpenCV would read the parent
                    // image's pixels beyond the view as its border.
                    if (e)
                        cv::erode(src.clone(), want, el);
                    else
                        cv::dilate(src.clone(), want, el);
                    assert_int_equal((e ? lt_erode : lt_dilate)(
                                         &img, ks, got.data, (int)got.step[0]),
                                     LT_OK);
                    cv::Mat g = got(cv::Rect(0, 0, s.w, s.h));
                    int bad = cv::countNonZero(g != want);

                    if (bad)
                        fail_msg("%s %dx%d kind %d size %d: %d pixels differ",
                                 e ? "erode" : "dilate", s.w, s.h, k, ks,
                                 bad);
                    checked++;
                }
            }
        }
    }
    print_message("morphology cases vs OpenCV: %d\n", checked);
}

// Compares lt_label on src with connectedComponentsWithStats: the same
// partition, our labels in raster order of first pixel, the same boxes,
// areas and centroids.
static void
check_labels(const cv::Mat &src)
{
    cv::Mat cvl, stats, cents;
    int ncv = cv::connectedComponentsWithStats(src.clone(), cvl, stats,
                                               cents, 8, CV_32S) - 1;
    std::vector<int32_t> ours((size_t)src.rows * src.cols, -1);
    std::vector<lt_blob> blobs((size_t)ncv + 1);
    lt_image img = view(src, LT_FORMAT_GRAY8);
    int n = lt_label(&img, ours.data(), blobs.data(), ncv + 1);

    assert_int_equal(n, ncv);
    std::vector<int> to_ours((size_t)ncv + 1, 0), to_cv((size_t)n + 1, 0);
    int next = 1;

    for (int y = 0; y < src.rows; y++) {
        for (int x = 0; x < src.cols; x++) {
            int o = ours[(size_t)y * src.cols + x], c = cvl.at<int>(y, x);

            assert_int_equal(o != 0, src.at<uint8_t>(y, x) != 0);
            assert_int_equal(c != 0, o != 0);
            if (!o)
                continue;
            if (!to_ours[c]) {
                // A new component: ours must number it next.
                assert_int_equal(o, next);
                next++;
                to_ours[c] = o;
                assert_int_equal(to_cv[o], 0);
                to_cv[o] = c;
            }
            assert_int_equal(to_ours[c], o);
            assert_int_equal(to_cv[o], c);
        }
    }
    assert_int_equal(next - 1, n);
    for (int c = 1; c <= ncv; c++) {
        const lt_blob &b = blobs[(size_t)to_ours[c] - 1];

        assert_int_equal(b.x, stats.at<int>(c, cv::CC_STAT_LEFT));
        assert_int_equal(b.y, stats.at<int>(c, cv::CC_STAT_TOP));
        assert_int_equal(b.width, stats.at<int>(c, cv::CC_STAT_WIDTH));
        assert_int_equal(b.height, stats.at<int>(c, cv::CC_STAT_HEIGHT));
        assert_int_equal(b.area, stats.at<int>(c, cv::CC_STAT_AREA));
        assert_true(std::fabs(b.cx - cents.at<double>(c, 0)) < 1e-9);
        assert_true(std::fabs(b.cy - cents.at<double>(c, 1)) < 1e-9);
    }
}

static void
test_label_vs_opencv(void **)
{
    static const struct {
        int w, h, pad;
    } sizes[] = { { 1, 1, 0 },    { 1, 40, 2 },  { 40, 1, 0 },
                  { 2, 2, 0 },    { 63, 17, 1 }, { 64, 64, 0 },
                  { 129, 77, 9 }, { 640, 480, 0 } };
    lt_rng rng;
    int total = 0;

    lt_rng_seed(&rng, 777);
    for (const auto &s : sizes) {
        for (int k = SPARSE; k <= BLOCKS; k++) {
            cv::Mat owner, src = padded(s.w, s.h, s.pad, owner);

            fill(src, &rng, (kind)k);
            check_labels(src);
            total++;
        }
        // Density sweep: from isolated dots to near full.
        for (int pct = 5; pct <= 95; pct += 15) {
            cv::Mat owner, src = padded(s.w, s.h, s.pad, owner);

            for (int y = 0; y < s.h; y++)
                for (int x = 0; x < s.w; x++)
                    src.at<uint8_t>(y, x) =
                        lt_rng_range(&rng, 0, 99) < pct ? 1 : 0;
            check_labels(src);
            total++;
        }
    }
    // Worst cases: a checkerboard (one component), isolated dots two apart
    // (the most components), stripes.
    for (int pattern = 0; pattern < 3; pattern++) {
        cv::Mat src(101, 203, CV_8U);

        for (int y = 0; y < src.rows; y++)
            for (int x = 0; x < src.cols; x++)
                src.at<uint8_t>(y, x) =
                    pattern == 0   ? (x + y) % 2
                    : pattern == 1 ? (x % 2 == 0 && y % 2 == 0)
                                   : x % 2 == 0;
        check_labels(src);
        total++;
    }
    print_message("labelling cases vs OpenCV: %d\n", total);
}

// The exact answers, evaluated plainly in double precision.  Ties of the
// rounding (255 S = k + 1/2) and equality in the threshold are exact in
// doubles; every other case is at least 1 / (2 * 765) away from a
// boundary, far beyond rounding error.
static int
sat_formula(int r, int g, int b)
{
    int sum = r + g + b, mn = std::min(r, std::min(g, b));

    if (sum == 0)
        return 0;
    return (int)std::floor(255.0 * (sum - 3 * mn) / sum + 0.5);
}

static bool
mask_formula(int r, int g, int b, double t)
{
    int sum = r + g + b, mn = std::min(r, std::min(g, b));
    double q = (double)std::lround(t * 256);

    return sum > 0 && (double)(sum - 3 * mn) / sum > q / 256;
}

static void
test_saturation_every_colour(void **)
{
    // All 2^24 colours, one a pixel: 4096 x 4096 RGB.
    cv::Mat src(4096, 4096, CV_8UC3), sat(4096, 4096, CV_8U),
        mask(4096, 4096, CV_8U);
    static const double ts[] = { 0, 0.05, 0.1, 0.2, 51.0 / 256, 0.25,
                                 0.3, 0.5, 0.75, 255.0 / 256, 1 };

    for (int i = 0; i < 1 << 24; i++) {
        uint8_t *p = src.data + 3 * (size_t)i;

        p[0] = (uint8_t)(i >> 16);
        p[1] = (uint8_t)(i >> 8);
        p[2] = (uint8_t)i;
    }
    lt_image img = view(src, LT_FORMAT_RGB);

    assert_int_equal(lt_saturation(&img, sat.data, (int)sat.step[0]), LT_OK);
    for (int i = 0; i < 1 << 24; i++) {
        int want = sat_formula(i >> 16, (i >> 8) & 255, i & 255);

        if (sat.data[i] != want)
            fail_msg("saturation of (%d, %d, %d) is %d, want %d", i >> 16,
                     (i >> 8) & 255, i & 255, sat.data[i], want);
    }
    for (double t : ts) {
        assert_int_equal(lt_saturation_mask(&img, t, mask.data,
                                            (int)mask.step[0]), LT_OK);
        for (int i = 0; i < 1 << 24; i++) {
            int want = mask_formula(i >> 16, (i >> 8) & 255, i & 255, t)
                           ? 255 : 0;

            if (mask.data[i] != want)
                fail_msg("mask of (%d, %d, %d) at %g is %d, want %d",
                         i >> 16, (i >> 8) & 255, i & 255, t, mask.data[i],
                         want);
        }
    }
}

// Random frames in a 4-byte format with random ignored bytes.
static void
test_mask_formats_formula(void **)
{
    static const lt_format fmts[] = { LT_FORMAT_RGB, LT_FORMAT_BGR,
                                      LT_FORMAT_XRGB, LT_FORMAT_BGRA,
                                      LT_FORMAT_ABGR, LT_FORMAT_RGBX };
    lt_rng rng;

    lt_rng_seed(&rng, 31337);
    for (lt_format f : fmts) {
        int bpp = lt_format_bpp(f), ro, go, bo, w = 301, h = 37;
        cv::Mat src(h, w * bpp + 13, CV_8U), mask(h, w, CV_8U);

        lt_format_rgb_offsets(f, &ro, &go, &bo);
        lt_rng_fill(&rng, src.data, src.total());
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                uint8_t *p = src.ptr<uint8_t>(y) + x * bpp;
                int v = lt_rng_range(&rng, 0, 255);

                // Mostly near-grey pixels.
                if (lt_rng_range(&rng, 0, 3)) {
                    p[ro] = (uint8_t)v;
                    p[go] = (uint8_t)std::min(255, v + lt_rng_range(&rng, 0, 40));
                    p[bo] = (uint8_t)std::max(0, v - lt_rng_range(&rng, 0, 40));
                }
            }
        lt_image img;

        lt_image_init(&img, src.data, (int)src.step[0], w, h, f);
        for (double t = 0; t <= 1; t += 0.0625 / 4) {
            assert_int_equal(lt_saturation_mask(&img, t, mask.data,
                                                (int)mask.step[0]), LT_OK);
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    const uint8_t *p = src.ptr<uint8_t>(y) + x * bpp;

                    assert_int_equal(mask.at<uint8_t>(y, x),
                                     mask_formula(p[ro], p[go], p[bo], t)
                                         ? 255 : 0);
                }
        }
    }
}

// An aerial-like BGR frame: grey textured road, coloured cars.
static cv::Mat
aerial(int w, int h, lt_rng *rng)
{
    cv::Mat f(h, w, CV_8UC3);

    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int v = 90 + ((x / 9 + y / 7) % 5) * 8 + lt_rng_range(rng, -12, 12);
            cv::Vec3b &p = f.at<cv::Vec3b>(y, x);

            p[0] = cv::saturate_cast<uint8_t>(v + lt_rng_range(rng, -6, 6));
            p[1] = cv::saturate_cast<uint8_t>(v + lt_rng_range(rng, -6, 6));
            p[2] = cv::saturate_cast<uint8_t>(v + lt_rng_range(rng, -6, 6));
        }
    for (int i = 0; i < 40; i++) {
        int cw = lt_rng_range(rng, 3, w / 4), ch = lt_rng_range(rng, 3, h / 4);
        int x = lt_rng_range(rng, -4, w - 2), y = lt_rng_range(rng, -4, h - 2);
        cv::Scalar c(lt_rng_range(rng, 0, 255), lt_rng_range(rng, 0, 255),
                     lt_rng_range(rng, 0, 255));

        if (i % 3)
            cv::rectangle(f, cv::Rect(x, y, cw, ch), c, cv::FILLED);
        else
            cv::ellipse(f, cv::Point(x, y), cv::Size(cw / 2, ch / 2),
                        lt_rng_range(rng, 0, 180), 0, 360, c, cv::FILLED);
    }
    return f;
}

static void
test_extract_vs_opencv_chain(void **)
{
    static const struct {
        int size, count;
    } morphs[] = { { 3, 2 }, { 5, 1 }, { 3, 0 }, { 1, 3 }, { 7, 2 },
                   { 3, 5 }, { 9, 1 }, { 3, 40 }, { 65, 2 }, { 129, 1 } };
    static const struct {
        int w, h;
    } frames[] = { { 160, 120 }, { 321, 199 }, { 640, 480 } };
    lt_rng rng;
    int detections = 0, components = 0;

    lt_rng_seed(&rng, 2718);
    for (const auto &fs : frames) {
        cv::Mat f = aerial(fs.w, fs.h, &rng);
        lt_image img = view(f, LT_FORMAT_BGR);

        for (const auto &m : morphs) {
            lt_extract_config cfg;
            lt_extractor *ex;
            std::vector<lt_blob> out(8);

            lt_extract_config_init(&cfg, fs.w, fs.h);
            cfg.morph_size = m.size;
            cfg.morph_count = m.count;
            cfg.min_width = 2;
            cfg.min_height = 2;
            cfg.max_detections = 8;
            assert_int_equal(lt_extractor_new(&cfg, &ex), LT_OK);
            assert_int_equal(lt_extractor_get_config(ex, &cfg), LT_OK);
            int n = lt_extract(ex, &img, 1, out.data(), 8);
            assert_true(n >= 0);

            cv::Mat mask(fs.h, fs.w, CV_8U), closed(fs.h, fs.w, CV_8U),
                comps(fs.h, fs.w, CV_8U), want, cvl, stats, cents;

            assert_int_equal(lt_extractor_stage(ex, LT_STAGE_MASK, mask.data,
                                                (int)mask.step[0]), LT_OK);
            assert_int_equal(lt_extractor_stage(ex, LT_STAGE_CLOSED,
                                                closed.data,
                                                (int)closed.step[0]), LT_OK);
            assert_int_equal(lt_extractor_stage(ex, LT_STAGE_COMPONENTS,
                                                comps.data,
                                                (int)comps.step[0]), LT_OK);
            cv::morphologyEx(mask, want, cv::MORPH_CLOSE,
                             cv::getStructuringElement(cv::MORPH_RECT,
                                                       cv::Size(m.size,
                                                                m.size)),
                             cv::Point(-1, -1), m.count);
            assert_int_equal(cv::countNonZero(want != closed), 0);

            int ncv = cv::connectedComponentsWithStats(closed, cvl, stats,
                                                       cents, 8, CV_32S) - 1;
            assert_int_equal(lt_extractor_component_count(ex), ncv);
            // OpenCV's components in raster order of first pixel, kept by
            // the size filter.
            std::vector<int> order, seen((size_t)ncv + 1, 0);
            for (int y = 0; y < fs.h; y++)
                for (int x = 0; x < fs.w; x++) {
                    int c = cvl.at<int>(y, x);

                    if (c && !seen[c]) {
                        seen[c] = 1;
                        order.push_back(c);
                    }
                }
            std::vector<int> kept;
            cv::Mat want_comps = cv::Mat::zeros(fs.h, fs.w, CV_8U);
            for (int c : order) {
                int bw = stats.at<int>(c, cv::CC_STAT_WIDTH);
                int bh = stats.at<int>(c, cv::CC_STAT_HEIGHT);

                if (bw >= cfg.min_width && bw <= cfg.max_width &&
                    bh >= cfg.min_height && bh <= cfg.max_height) {
                    kept.push_back(c);
                    want_comps.setTo(cv::Scalar(255), cvl == c);
                }
            }
            assert_int_equal(cv::countNonZero(want_comps != comps), 0);
            assert_int_equal(n, std::min<int>(8, (int)kept.size()));
            for (int i = 0; i < n; i++) {
                int c = kept[(size_t)i];

                assert_int_equal(out[(size_t)i].x,
                                 stats.at<int>(c, cv::CC_STAT_LEFT));
                assert_int_equal(out[(size_t)i].y,
                                 stats.at<int>(c, cv::CC_STAT_TOP));
                assert_int_equal(out[(size_t)i].width,
                                 stats.at<int>(c, cv::CC_STAT_WIDTH));
                assert_int_equal(out[(size_t)i].height,
                                 stats.at<int>(c, cv::CC_STAT_HEIGHT));
                assert_int_equal(out[(size_t)i].area,
                                 stats.at<int>(c, cv::CC_STAT_AREA));
                assert_true(std::fabs(out[(size_t)i].cx -
                                      cents.at<double>(c, 0)) < 1e-9);
                assert_true(std::fabs(out[(size_t)i].cy -
                                      cents.at<double>(c, 1)) < 1e-9);
            }
            detections += n;
            components += ncv;
            lt_extractor_free(ex);
        }
    }
    // Not vacuous: the frames have things to find.
    print_message("chain vs OpenCV: %d components, %d detections\n",
                  components, detections);
    assert_true(detections > 20);
}

int
main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_morph_vs_opencv),
        cmocka_unit_test(test_label_vs_opencv),
        cmocka_unit_test(test_saturation_every_colour),
        cmocka_unit_test(test_mask_formats_formula),
        cmocka_unit_test(test_extract_vs_opencv_chain),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
