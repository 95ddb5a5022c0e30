// OpenCV as an independent oracle for lt_detect_nms: cv::dnn::NMSBoxes on
// random boxes keeps the same boxes, in the same order, as lt_detect_nms
// with the IoS test off (ios 1).  Both keep a box whose IoU with every kept
// one is <= the threshold (NMSBoxes: keep = overlap <= threshold) and take
// boxes by score with ties in index order (a stable sort); NMSBoxes drops
// scores that are not > its score_threshold, which is set below every
// score here.  NMSBoxes computes the overlap as 1 - float(1 - IoU), which
// can differ from the IoU in the last float bit: sets with a pair within
// 1e-6 of the threshold are drawn again, and the exact boundary (IoU 0.5,
// exact in both) is checked on its own.
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <libtrack/libtrack.h>

#include "lt-test.h"

extern "C" {
#include <cmocka.h>
}

static double
iou_d(const cv::Rect2d &a, const cv::Rect2d &b)
{
    double inter = (a & b).area();

    return inter > 0 ? inter / (a.area() + b.area() - inter) : 0;
}

static void
expect_same(const std::vector<cv::Rect2d> &boxes,
            const std::vector<float> &scores, float thr)
{
    std::vector<int> cv_kept;
    std::vector<lt_detection> d(boxes.size());
    int n;

    cv::dnn::NMSBoxes(boxes, scores, 0.0f, thr, cv_kept);
    for (size_t i = 0; i < boxes.size(); i++)
        d[i] = lt_detection{ (float)boxes[i].x, (float)boxes[i].y,
                             (float)boxes[i].width, (float)boxes[i].height,
                             scores[i], (int)i };
    n = lt_detect_nms(d.data(), (int)d.size(), thr, 1.0f);
    assert_int_equal(n, (int)cv_kept.size());
    for (int i = 0; i < n; i++)
        assert_int_equal(d[i].class_id, cv_kept[i]);
}

static void
test_nms_random(void **)
{
    static const float thresholds[] = { 0.0f, 0.1f, 0.3f, 0.45f, 0.5f, 0.7f,
                                        0.9f, 1.0f };
    lt_rng rng;
    int sets = 0, kept = 0, total = 0;

    lt_rng_seed(&rng, 21);
    while (sets < 2000) {
        float thr = thresholds[lt_rng_range(&rng, 0, 7)];
        int n = lt_rng_range(&rng, 0, 60), side = lt_rng_range(&rng, 8, 200);
        std::vector<cv::Rect2d> boxes;
        std::vector<float> scores;
        bool near = false;

        for (int i = 0; i < n; i++) {
            boxes.emplace_back(lt_rng_range(&rng, 0, side),
                               lt_rng_range(&rng, 0, side),
                               lt_rng_range(&rng, 1, 60),
                               lt_rng_range(&rng, 1, 60));
            // Few distinct scores, so that ties are common.
            scores.push_back((float)lt_rng_range(&rng, 1, 16) / 16);
        }
        for (int i = 0; i < n && !near; i++)
            for (int j = 0; j < i && !near; j++) {
                double v = iou_d(boxes[i], boxes[j]);

                near = v > 0 && std::fabs(v - thr) < 1e-6;
            }
        if (near)
            continue;
        expect_same(boxes, scores, thr);
        sets++;
        total += n;
        std::vector<int> k;
        cv::dnn::NMSBoxes(boxes, scores, 0.0f, thr, k);
        kept += (int)k.size();
    }
    // Suppression happened, and not everywhere.
    print_message("%d sets: %d of %d boxes kept\n", sets, kept, total);
    assert_true(kept < total * 9 / 10);
    assert_true(kept > total / 10);
}

static void
test_nms_boundary(void **)
{
    // IoU 0.5 exactly, and just above and below.
    std::vector<cv::Rect2d> boxes = { { 0, 0, 100, 100 }, { 0, 0, 100, 50 },
                                      { 200, 0, 100, 100 },
                                      { 200, 0, 100, 51 },
                                      { 400, 0, 100, 100 },
                                      { 400, 0, 100, 49 } };
    std::vector<float> scores = { 0.9f, 0.8f, 0.9f, 0.8f, 0.9f, 0.8f };
    std::vector<int> k;

    cv::dnn::NMSBoxes(boxes, scores, 0.0f, 0.5f, k);
    assert_int_equal(k.size(), 5);
    expect_same(boxes, scores, 0.5f);
}

int
main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nms_random),
        cmocka_unit_test(test_nms_boundary),
    };

    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
