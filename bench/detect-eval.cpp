/* detect-eval: the learned detector (vehicledetect's chain) beside the
 * paper's colour extraction (vehicleextract's), on real aerial images held
 * out from training, and what each costs on one core.
 *
 * Accuracy (--eval): every image that train/split.txt holds out (folder:name
 * lines, folder:* for a whole folder; the files the data's README keeps for
 * independent evaluation are never read), with its labels (YOLO text,
 * classes 0-3 are vehicles, 4 cyclists is not).
 *   - vehicledetect's chain: libtrack-dnn's lt_dnn_detect with the
 *     element's defaults, the model card's settings (vehicles.json beside
 *     the model: confidence, NMS IoU and IoS, tile overlap, scale, pad;
 *     lt_dnn_card_read);
 *   - vehicleextract's: lt_extract with the paper's threshold and closing,
 *     its size filter set from the vehicles' real size, as bench/real-footage.sh
 *     does: per source, min = 0.5 x the median label's short side, max = 2 x
 *     the largest label's long side (an oracle's setting, generous to it).
 * A detection matches a label when its centre is inside the label's box,
 * one to one (pairs made greedily by increasing distance between the
 * centres).  Per image, per source and overall (pooled): recall,
 * precision, F1, and the paper's count accuracy 1 - |found - labelled| /
 * labelled (the mean over images).
 *
 * Cost (--cost), on one core (the process pins itself to CPU 0 and sets
 * cv::setNumThreads(1); bench/run runs it under taskset -c 0 as well), at
 * 640x480, 960x540 and 1920x1080 (at the card's scale, 1/2 there, and at
 * scale 1, tiled):
 *   - one detection through lt_dnn_detect (letterbox, forward, decode,
 *     merge), and OpenCV's own path for the same net inputs:
 *     cv::dnn::blobFromImage of each tile (resize to the input, 1/255, RGB)
 *     then forward; and lt_extract;
 *   - the element in a real pipeline, appsrc ! vehicledetect interval=N !
 *     templatetrack ! fakesink, N = 0, 4, 9, and with vehicleextract
 *     instead: frames a second and milliseconds a frame (CPU time of the
 *     process over the timed frames; the pipeline's one streaming thread).
 * Frames: a held-out image (the first of minsk-dji0005) scaled to each size;
 * without the data, a fixed noise picture.
 *
 * Usage: detect-eval [--eval] [--cost] [--model FILE] [--data DIR]
 *                    [--split FILE] [--frames N]
 * Defaults: both parts, the project's models/vehicles.onnx, $LT_DATA or
 * ../shared/data beside the repository or /work/shared/data, train/split.txt.
 * Missing data, split or model: that part says so and is skipped (exit 0). */
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>
#include <sched.h>
#include <sys/stat.h>

#include <gst/gst.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <libtrack/libtrack.h>
#include <lt-dnn.h>

#include "bench-common.h"

namespace {

struct Box {
    double x0, y0, x1, y1;
};

struct Counts {
    int labels = 0, found = 0, tp = 0;
    double count_acc_sum = 0;
    int images = 0;

    void add(const Counts &o)
    {
        labels += o.labels;
        found += o.found;
        tp += o.tp;
        count_acc_sum += o.count_acc_sum;
        images += o.images;
    }
    double recall() const { return labels ? (double) tp / labels : NAN; }
    double precision() const { return found ? (double) tp / found : NAN; }
    double f1() const
    {
        return labels + found ? 2.0 * tp / (labels + found) : NAN;
    }
    double count_accuracy() const
    {
        return images ? count_acc_sum / images : NAN;
    }
};

std::string kind_of(const std::string &name)
{
    if (name.rfind("MunichStreet", 0) == 0)
        return "kit-munichstreet";
    if (name.rfind("MOS", 0) == 0)
        return "kit-mos";
    if (name.rfind("DJI_0005-", 0) == 0)
        return "minsk-dji0005";
    if (name.rfind("DJI_0013-", 0) == 0)
        return "minsk-dji0013";
    return "minsk-photo";
}

/* The data's README: never to be read. */
bool forbidden(std::string name)
{
    static const char *prefixes[] = {"MOS155", "MOS156", "MOS157", "MOS158",
                                     "MOS159", "MOS16", "MOS17",
                                     "DJI-00760-", "DJI_0762-", "harlem-"};
    if (name.rfind("MunichStreet02-", 0) == 0)
        name = name.substr(15);
    for (const char *p : prefixes)
        if (name.rfind(p, 0) == 0)
            return true;
    return false;
}

bool is_file(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_dir(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string stem(const std::string &name)
{
    size_t dot = name.rfind('.');
    return dot == std::string::npos ? name : name.substr(0, dot);
}

bool is_image(const std::string &name)
{
    size_t dot = name.rfind('.');
    if (dot == std::string::npos)
        return false;
    std::string ext = name.substr(dot + 1);
    for (char &c : ext)
        c = (char) std::tolower((unsigned char) c);
    return ext == "png" || ext == "jpg" || ext == "jpeg";
}

struct Item {
    std::string folder, name, image, labels;
};

/* The held-out images of split (folder:name, folder:*), sorted. */
std::vector<Item> held_out(const std::string &data, const std::string &split)
{
    std::ifstream f(split);
    std::map<std::string, std::vector<std::string>> want;
    std::string line;
    while (std::getline(f, line)) {
        size_t a = line.find_first_not_of(" \t\r");
        if (a == std::string::npos || line[a] == '#')
            continue;
        line = line.substr(a, line.find_last_not_of(" \t\r") + 1 - a);
        size_t colon = line.find(':');
        if (colon == std::string::npos)
            continue;
        want[line.substr(0, colon)].push_back(line.substr(colon + 1));
    }
    std::vector<Item> out;
    for (auto &kv : want) {
        std::string dir = data + "/" + kv.first;
        std::vector<std::string> names;
        bool all = std::find(kv.second.begin(), kv.second.end(), "*") !=
                   kv.second.end();
        if (all) {
            DIR *d = opendir(dir.c_str());
            if (!d)
                continue;
            while (struct dirent *e = readdir(d))
                if (is_image(e->d_name))
                    names.push_back(e->d_name);
            closedir(d);
        } else {
            names = kv.second;
        }
        std::sort(names.begin(), names.end());
        for (const std::string &n : names) {
            if (forbidden(n))
                continue;
            Item it{kv.first, n, dir + "/" + n, dir + "/" + stem(n) + ".txt"};
            if (is_file(it.image) && is_file(it.labels))
                out.push_back(it);
        }
    }
    return out;
}

std::vector<Box> read_labels(const std::string &path, int w, int h)
{
    std::vector<Box> out;
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream ss(line);
        int c;
        double cx, cy, bw, bh;
        if (!(ss >> c >> cx >> cy >> bw >> bh) || c < 0 || c > 3)
            continue;
        out.push_back({(cx - bw / 2) * w, (cy - bh / 2) * h,
                       (cx + bw / 2) * w, (cy + bh / 2) * h});
    }
    return out;
}

/* Matches centres to labels: a centre inside a box, one to one, greedily by
 * increasing distance to the box's centre.  Returns the matches. */
int match(const std::vector<Box> &labels,
          const std::vector<std::pair<double, double>> &centres)
{
    struct Pair {
        double d;
        size_t l, c;
    };
    std::vector<Pair> pairs;
    for (size_t l = 0; l < labels.size(); l++) {
        const Box &b = labels[l];
        double mx = (b.x0 + b.x1) / 2, my = (b.y0 + b.y1) / 2;
        for (size_t c = 0; c < centres.size(); c++) {
            double x = centres[c].first, y = centres[c].second;
            if (x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1)
                pairs.push_back({std::hypot(x - mx, y - my), l, c});
        }
    }
    std::stable_sort(pairs.begin(), pairs.end(),
                     [](const Pair &a, const Pair &b) { return a.d < b.d; });
    std::vector<char> lu(labels.size()), cu(centres.size());
    int n = 0;
    for (const Pair &p : pairs)
        if (!lu[p.l] && !cu[p.c]) {
            lu[p.l] = cu[p.c] = 1;
            n++;
        }
    return n;
}

Counts score(const std::vector<Box> &labels,
             const std::vector<std::pair<double, double>> &centres)
{
    Counts c;
    c.labels = (int) labels.size();
    c.found = (int) centres.size();
    c.tp = match(labels, centres);
    c.images = 1;
    if (c.labels > 0)
        c.count_acc_sum = 1.0 - std::fabs((double) c.found - c.labels) /
                                    c.labels;
    else
        c.images = 0;
    return c;
}

/* vehicledetect's chain with the element's defaults: the model card's
 * settings (lt_dnn_card_read). */
struct Detector {
    lt_dnn *dnn = nullptr;
    lt_decode_config decode;
    lt_dnn_card card;
    double scale = 0;   /* > 0: instead of the card's */

    bool open(const std::string &path)
    {
        if (lt_dnn_new(path.c_str(), &dnn) < 0) {
            std::printf("detect-eval: %s\n", lt_dnn_last_error());
            return false;
        }
        lt_dnn_card_read(path.c_str(), &card);
        lt_dnn_set_pad(dnn, card.pad_value);
        lt_decode_config_init(&decode);
        decode.confidence = (float) card.confidence;
        return true;
    }
    ~Detector() { lt_dnn_free(dnn); }

    void config(int w, int h, lt_dnn_detect_config *cfg) const
    {
        lt_dnn_detect_config_init(cfg);
        cfg->scale = scale > 0 ? scale : lt_dnn_card_scale(&card, w, h);
        cfg->tile_overlap = card.tile_overlap;
        cfg->nms_iou = (float) card.nms_iou;
        cfg->tile_ios = (float) card.nms_ios;
    }

    int run(const lt_image &img, std::vector<std::pair<double, double>> *c,
            int *tiles)
    {
        lt_dnn_detect_config cfg;
        const lt_detection *d;
        config(img.width, img.height, &cfg);
        int n = lt_dnn_detect(dnn, &img, &decode, &cfg, &d, tiles);
        if (n < 0) {
            std::printf("detect-eval: %s\n", lt_dnn_last_error());
            return n;
        }
        n = std::min(n, 256);
        if (c) {
            c->clear();
            for (int i = 0; i < n; i++)
                c->push_back({d[i].x + d[i].width / 2.0 - 0.5,
                              d[i].y + d[i].height / 2.0 - 0.5});
        }
        return n;
    }
};

struct Bounds {
    int min_side, max_side;
};

/* bench/real-footage.sh's rule from a source's labels. */
Bounds size_bounds(const std::vector<Box> &all)
{
    std::vector<double> shorts;
    double longest = 0;
    for (const Box &b : all) {
        double w = b.x1 - b.x0, h = b.y1 - b.y0;
        shorts.push_back(std::min(w, h));
        longest = std::max(longest, std::max(w, h));
    }
    if (shorts.empty())
        return {1, 65536};
    std::sort(shorts.begin(), shorts.end());
    double med = shorts[shorts.size() / 2];
    return {std::max(1, (int) std::lround(0.5 * med)),
            std::max(2, (int) std::lround(2 * longest))};
}

int extract(const lt_image &img, const Bounds &b,
            std::vector<std::pair<double, double>> *c)
{
    lt_extract_config cfg;
    lt_extractor *ex;
    static std::vector<lt_blob> blobs(4096);
    lt_extract_config_init(&cfg, img.width, img.height);
    cfg.min_width = cfg.min_height = b.min_side;
    cfg.max_width = cfg.max_height = b.max_side;
    cfg.max_detections = (int) blobs.size();
    if (lt_extractor_new(&cfg, &ex) < 0) {
        std::printf("detect-eval: lt_extractor_new: %s\n", lt_last_error());
        return -1;
    }
    int n = lt_extract(ex, &img, 0, blobs.data(), (int) blobs.size());
    lt_extractor_free(ex);
    if (n < 0)
        return n;
    c->clear();
    for (int i = 0; i < n; i++)
        c->push_back({blobs[i].cx, blobs[i].cy});
    return n;
}

void row(const char *what, const char *src, int w, int h, const Counts &d,
         const Counts &e)
{
    std::printf("| %s | %s | %dx%d | %d | %d | %.3f | %.3f | %.3f | %.3f "
                "| %d | %.3f | %.3f | %.3f | %.3f |\n",
                what, src, w, h, d.labels, d.found, d.recall(),
                d.precision(), d.f1(), d.count_accuracy(), e.found,
                e.recall(), e.precision(), e.f1(), e.count_accuracy());
}

int evaluate(const std::string &data, const std::string &split,
             const std::string &model)
{
    if (!is_dir(data)) {
        std::printf("detect-eval: no shared data at %s: accuracy skipped\n",
                    data.c_str());
        return 0;
    }
    if (!is_file(split)) {
        std::printf("detect-eval: no split file %s: accuracy skipped\n",
                    split.c_str());
        return 0;
    }
    if (!is_file(model)) {
        std::printf("detect-eval: no model %s: accuracy skipped\n",
                    model.c_str());
        return 0;
    }
    std::vector<Item> items = held_out(data, split);
    if (items.empty()) {
        std::printf("detect-eval: %s lists no image found in %s: accuracy "
                    "skipped\n", split.c_str(), data.c_str());
        return 0;
    }
    Detector det;
    if (!det.open(model))
        return 1;

    /* The size filter per source, from its labels. */
    std::map<std::string, std::vector<Box>> by_source;
    std::vector<cv::Size> sizes;
    for (const Item &it : items) {
        cv::Mat im = cv::imread(it.image, cv::IMREAD_COLOR);
        sizes.push_back(im.size());
        std::vector<Box> l = read_labels(it.labels, im.cols, im.rows);
        auto &v = by_source[kind_of(it.name)];
        v.insert(v.end(), l.begin(), l.end());
    }
    std::map<std::string, Bounds> bounds;
    std::printf("\nvehicleextract's size filter per source (0.5 x median "
                "short side .. 2 x longest side of its labels):\n\n");
    for (auto &kv : by_source) {
        bounds[kv.first] = size_bounds(kv.second);
        std::printf("- %s: %d labels, %d..%d px\n", kv.first.c_str(),
                    (int) kv.second.size(), bounds[kv.first].min_side,
                    bounds[kv.first].max_side);
    }
    std::printf("\nvehicledetect (%s, confidence %.2f) and vehicleextract on "
                "%zu held-out images (%s); a match: the centre inside the "
                "label box, one to one.\n\n", model.c_str(),
                (double) det.decode.confidence, items.size(), split.c_str());
    std::printf("| image | source | size | labels | detect found | recall "
                "| precision | F1 | count acc. | extract found | recall | "
                "precision | F1 | count acc. |\n");
    std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
                "---:|---:|\n");
    std::map<std::string, std::pair<Counts, Counts>> per_source;
    Counts all_d, all_e;
    std::vector<std::pair<double, double>> c;
    for (size_t i = 0; i < items.size(); i++) {
        const Item &it = items[i];
        cv::Mat bgr = cv::imread(it.image, cv::IMREAD_COLOR);
        if (bgr.empty()) {
            std::printf("detect-eval: cannot read %s\n", it.image.c_str());
            return 1;
        }
        lt_image img;
        lt_image_init(&img, bgr.data, (int) bgr.step, bgr.cols, bgr.rows,
                      LT_FORMAT_BGR);
        std::vector<Box> labels = read_labels(it.labels, bgr.cols, bgr.rows);
        std::string src = kind_of(it.name);
        if (det.run(img, &c, nullptr) < 0)
            return 1;
        Counts d = score(labels, c);
        if (extract(img, bounds[src], &c) < 0)
            return 1;
        Counts e = score(labels, c);
        row(it.name.c_str(), src.c_str(), bgr.cols, bgr.rows, d, e);
        per_source[src].first.add(d);
        per_source[src].second.add(e);
        all_d.add(d);
        all_e.add(e);
    }
    std::printf("\nPer source and overall (recall, precision, F1 pooled over "
                "the images; count accuracy their mean):\n\n");
    std::printf("| | source | images | labels | detect found | recall | "
                "precision | F1 | count acc. | extract found | recall | "
                "precision | F1 | count acc. |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
                "---:|---:|\n");
    for (auto &kv : per_source) {
        const Counts &d = kv.second.first, &e = kv.second.second;
        std::printf("| source | %s | %d | %d | %d | %.3f | %.3f | %.3f | "
                    "%.3f | %d | %.3f | %.3f | %.3f | %.3f |\n",
                    kv.first.c_str(), d.images, d.labels, d.found,
                    d.recall(), d.precision(), d.f1(), d.count_accuracy(),
                    e.found, e.recall(), e.precision(), e.f1(),
                    e.count_accuracy());
    }
    std::printf("| **overall** | all | %d | %d | %d | %.3f | %.3f | **%.3f** "
                "| %.3f | %d | %.3f | %.3f | **%.3f** | %.3f |\n",
                all_d.images, all_d.labels, all_d.found, all_d.recall(),
                all_d.precision(), all_d.f1(), all_d.count_accuracy(),
                all_e.found, all_e.recall(), all_e.precision(), all_e.f1(),
                all_e.count_accuracy());
    std::printf("\nAim (issue 10): F1 >= 0.9 for vehicledetect: %s\n",
                all_d.f1() >= 0.9 ? "met" : "not met");
    return 0;
}

/* ---- cost ---- */

struct Frame {
    cv::Mat rgb;   /* packed RGB */
};

cv::Mat cost_picture(const std::string &data, int w, int h)
{
    std::string d = data + "/minsk-dji0005";
    std::vector<std::string> names;
    if (DIR *dir = opendir(d.c_str())) {
        while (struct dirent *e = readdir(dir))
            if (is_image(e->d_name))
                names.push_back(e->d_name);
        closedir(dir);
    }
    std::sort(names.begin(), names.end());
    cv::Mat bgr, out;
    if (!names.empty())
        bgr = cv::imread(d + "/" + names[0], cv::IMREAD_COLOR);
    if (bgr.empty()) {
        bgr.create(1080, 1920, CV_8UC3);
        cv::theRNG().state = 12345;
        cv::randu(bgr, cv::Scalar::all(0), cv::Scalar::all(255));
    }
    cv::resize(bgr, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    cv::cvtColor(out, out, cv::COLOR_BGR2RGB);
    return out;
}

/* The median CPU seconds of the calling thread per call of fn(arg), over 5
 * batches after a warm-up call, each batch at least min_seconds / 5 of
 * CPU time: on a shared core the wall clock counts others' time. */
double cpu_time(void (*fn)(void *), void *arg, double min_seconds)
{
    double per[5];
    fn(arg);
    for (double &p : per) {
        double t0 = bench_cpu_seconds(1), t;
        int reps = 0;
        do {
            fn(arg);
            reps++;
            t = bench_cpu_seconds(1) - t0;
        } while (t < min_seconds / 5);
        p = t / reps;
    }
    std::sort(per, per + 5);
    return per[2];
}

struct DetArg {
    Detector *det;
    lt_image img;
    int n, tiles;
};

void det_once(void *p)
{
    DetArg *a = (DetArg *) p;
    a->n = a->det->run(a->img, nullptr, &a->tiles);
}

struct CvArg {
    cv::dnn::Net *net;
    cv::Mat *rgb;
    std::vector<lt_rect> tiles;
    cv::Size input;
};

void cv_once(void *p)
{
    CvArg *a = (CvArg *) p;
    for (const lt_rect &t : a->tiles) {
        cv::Mat roi = (*a->rgb)(cv::Rect(t.x, t.y, t.width, t.height));
        /* The frame is RGB already: no swap. */
        cv::Mat blob = cv::dnn::blobFromImage(roi, 1.0 / 255, a->input,
                                              cv::Scalar(), false, false);
        a->net->setInput(blob);
        cv::Mat out = a->net->forward();
        (void) out;
    }
}

struct ExArg {
    lt_extractor *ex;
    lt_image img;
    std::vector<lt_blob> blobs;
};

void ex_once(void *p)
{
    ExArg *a = (ExArg *) p;
    lt_extract(a->ex, &a->img, 0, a->blobs.data(), (int) a->blobs.size());
}

/* Frames a second of "appsrc ! ELEMENTS ! fakesink" fed frame, pushed as
 * fast as the pipeline takes them, over frames frames after 5 warm-up
 * ones; CPU seconds of the process over the timed ones. */
bool pipeline_fps(const std::string &elements, const cv::Mat &rgb,
                  int frames, double *fps, double *ms)
{
    char err[512] = "";
    GstElement *src = nullptr;
    std::string desc = "appsrc name=src ! " + elements +
                       " ! fakesink sync=false";
    GstElement *pipe = bench_rgb_pipeline(desc.c_str(), rgb.cols, rgb.rows,
                                          30, &src, err, sizeof err);
    if (!pipe) {
        std::printf("detect-eval: %s: %s\n", desc.c_str(), err);
        return false;
    }
    GstBus *bus = gst_element_get_bus(pipe);
    gst_element_set_state(pipe, GST_STATE_PLAYING);
    /* Pushed again and again, wrapped: neither element writes pixels. */
    size_t size = (size_t) rgb.cols * rgb.rows * 3;
    bool ok = true;
    double c0 = 0, t0 = 0;
    for (int i = 0; ok && i < frames + 5; i++) {
        if (i == 5) {
            c0 = bench_cpu_seconds(0);
            t0 = bench_now();
        }
        ok = bench_push_frame(src, bus, rgb.data, size, i, 30, err,
                              sizeof err);
    }
    ok = ok && bench_end_stream(src, bus, err, sizeof err);
    double cpu = bench_cpu_seconds(0) - c0, wall = bench_now() - t0;
    if (!ok)
        std::printf("detect-eval: %s: %s\n", desc.c_str(), err);
    gst_element_set_state(pipe, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(src);
    gst_object_unref(pipe);
    /* One core: the CPU time is the wall time, less any wait for it. */
    *fps = frames / std::max(cpu, 1e-9);
    *ms = 1000.0 * cpu / frames;
    (void) wall;
    return ok;
}

int cost(const std::string &data, const std::string &model, int frames)
{
    if (!is_file(model)) {
        std::printf("detect-eval: no model %s: cost skipped\n",
                    model.c_str());
        return 0;
    }
    Detector det;
    if (!det.open(model))
        return 1;
    int nw, nh;
    lt_dnn_input_size(det.dnn, &nw, &nh);
    cv::dnn::Net net = cv::dnn::readNetFromONNX(model);
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);

    /* 1920x1080 at the card's scale (1/2: one input) and at 1 (tiled). */
    struct Size {
        int w, h;
        double scale;
    };
    static const Size sizes[] = {{640, 480, 0}, {960, 540, 0},
                                 {1920, 1080, 0}, {1920, 1080, 1.0}};
    std::printf("\nCost on one core (CPU 0, cv::setNumThreads(1); CPU time, "
                "median of 5 batches; load %s), %s, net input %dx%d, %s; "
                "frames: %s\n\n", bench_loadavg(), model.c_str(), nw, nh,
                bench_cpu_name(), is_dir(data + "/minsk-dji0005") ?
                "the first minsk-dji0005 image, scaled" : "noise (no data)");
    std::printf("| frame | scale | tiles | vehicledetect chain (ms) | "
                "detections/s | OpenCV blobFromImage + forward (ms) | ratio | "
                "vehicleextract (ms) |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Size &s : sizes) {
        cv::Mat rgb = cost_picture(data, s.w, s.h);
        det.scale = s.scale;
        DetArg da{&det, {}, 0, 0};
        lt_image_init(&da.img, rgb.data, (int) rgb.step, rgb.cols, rgb.rows,
                      LT_FORMAT_RGB);
        double t_det = cpu_time(det_once, &da, 2.0);

        CvArg ca{&net, &rgb, {}, cv::Size(nw, nh)};
        lt_dnn_detect_config dc;
        det.config(rgb.cols, rgb.rows, &dc);
        int tw = std::min(rgb.cols, (int) std::ceil(nw / dc.scale));
        int th = std::min(rgb.rows, (int) std::ceil(nh / dc.scale));
        int ov = std::min(dc.tile_overlap, std::min(tw, th) - 1);
        int nt = lt_detect_tiles(rgb.cols, rgb.rows, tw, th, ov, nullptr, 0);
        ca.tiles.resize(nt);
        lt_detect_tiles(rgb.cols, rgb.rows, tw, th, ov, ca.tiles.data(), nt);
        double t_cv = cpu_time(cv_once, &ca, 2.0);

        ExArg ea;
        lt_extract_config ecfg;
        lt_extract_config_init(&ecfg, rgb.cols, rgb.rows);
        lt_extractor_new(&ecfg, &ea.ex);
        ea.img = da.img;
        ea.blobs.resize(ecfg.max_detections);
        double t_ex = cpu_time(ex_once, &ea, 1.0);
        lt_extractor_free(ea.ex);

        std::printf("| %dx%d | %.2g | %d | %.1f | %.1f | %.1f | %.2f | "
                    "%.2f |\n", s.w, s.h, dc.scale, da.tiles, t_det * 1e3,
                    1.0 / t_det, t_cv * 1e3, t_cv / t_det, t_ex * 1e3);
    }
    det.scale = 0;

    std::printf("\nThe element in a pipeline, appsrc ! DETECTOR ! "
                "templatetrack ! fakesink sync=false, %d timed frames of one "
                "picture (vehicledetect with model=%s):\n\n", frames,
                model.c_str());
    std::printf("| frame | detector | frames/s | ms/frame |\n");
    std::printf("|---|---|---:|---:|\n");
    double fps_0_540 = 0, fps_4_540 = 0;
    for (const Size &s : sizes) {
        cv::Mat rgb = cost_picture(data, s.w, s.h);
        std::string scale = s.scale > 0 ? " scale=" +
            std::to_string(s.scale).substr(0, 3) : "";
        for (int interval : {0, 4, 9}) {
            double fps, ms;
            std::string el = "vehicledetect threads=1 model=" + model +
                             scale + " interval=" + std::to_string(interval) +
                             " ! templatetrack";
            if (!pipeline_fps(el, rgb, frames, &fps, &ms))
                return 1;
            std::printf("| %dx%d | vehicledetect%s interval=%d | %.1f | "
                        "%.2f |\n", s.w, s.h, scale.c_str(), interval, fps,
                        ms);
            if (s.w == 960 && interval == 0)
                fps_0_540 = fps;
            if (s.w == 960 && interval == 4)
                fps_4_540 = fps;
        }
        if (s.scale > 0)
            continue;
        double fps, ms;
        if (!pipeline_fps("vehicleextract ! templatetrack", rgb, frames, &fps,
                          &ms))
            return 1;
        std::printf("| %dx%d | vehicleextract | %.1f | %.2f |\n", s.w, s.h,
                    fps, ms);
    }
    std::printf("\nAims (issue 10) at 960x540 on one core: >= 10 detections "
                "a second with interval 0: %.1f, %s; vehicledetect "
                "interval=4 ! templatetrack >= 30 frames a second: %.1f, "
                "%s\n", fps_0_540, fps_0_540 >= 10 ? "met" : "not met",
                fps_4_540, fps_4_540 >= 30 ? "met" : "not met");
    return 0;
}

std::string default_data(const std::string &repo)
{
    if (const char *e = std::getenv("LT_DATA"))
        return e;
    std::string beside = repo + "/../shared/data";
    if (is_dir(beside))
        return beside;
    return "/work/shared/data";
}

}  // namespace

int main(int argc, char **argv)
{
    std::string repo = LT_SOURCE_DIR;
    std::string model = repo + "/models/vehicles.onnx";
    std::string data = default_data(repo);
    std::string split = repo + "/train/split.txt";
    bool do_eval = false, do_cost = false;
    int frames = 60;

    for (int i = 1; i < argc; i++) {
        std::string a = argv[i];
        if (a == "--eval")
            do_eval = true;
        else if (a == "--cost")
            do_cost = true;
        else if (a == "--model" && i + 1 < argc)
            model = argv[++i];
        else if (a == "--data" && i + 1 < argc)
            data = argv[++i];
        else if (a == "--split" && i + 1 < argc)
            split = argv[++i];
        else if (a == "--frames" && i + 1 < argc)
            frames = std::max(1, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: %s [--eval] [--cost] [--model FILE] "
                         "[--data DIR] [--split FILE] [--frames N]\n",
                         argv[0]);
            return 2;
        }
    }
    if (!do_eval && !do_cost)
        do_eval = do_cost = true;

    /* One core, one OpenCV thread. */
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(0, &set);
    sched_setaffinity(0, sizeof set, &set);
    cv::setNumThreads(1);

    int ret = 0;
    if (do_eval)
        ret |= evaluate(data, split, model);
    if (do_cost) {
        bench_gst_env();
        gst_init(&argc, &argv);
        ret |= cost(data, model, frames);
    }
    return ret;
}
