/* libtrack-dnn: the forward pass through OpenCV's DNN module (lt-dnn.h).
 *
 * The model file is read once into memory: a small protocol-buffer walk
 * finds the first graph input's shape (OpenCV 4.6 does not expose it) and
 * tells a file that is not ONNX, or is cut short, from one OpenCV cannot
 * import; then OpenCV imports it from that memory.  The letterbox is done
 * without a copy of the frame: a cv::Mat header on the tile, cv::resize
 * into a buffer kept between runs, then a pass that writes the planar
 * float blob in the net's RGB order. */
#include "lt-dnn.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

struct lt_dnn {
    cv::dnn::Net net;
    int width = 0, height = 0;      /* the input the net is fed */
    cv::Mat blob;                   /* 1 x 3 x height x width float */
    cv::Mat resized;                /* the scaled tile, 8-bit */
    cv::Mat output;
    std::vector<int> dims;
    float lut[256];
    int pad = 0;
    std::vector<lt_rect> tiles;       /* lt_dnn_detect's */
    std::vector<lt_detection> dets;
};

namespace {

thread_local std::string last_error;

int fail(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

int fail(int code, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;

    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    last_error = buf;
    return code;
}

/* ---- a minimal protocol-buffer reader, enough for an ONNX graph's
 * inputs ---- */

struct Reader {
    const unsigned char *p, *end;
    bool bad = false;

    bool more() const { return !bad && p < end; }

    uint64_t varint()
    {
        uint64_t v = 0;
        for (int shift = 0; shift < 64; shift += 7) {
            if (p >= end) {
                bad = true;
                return 0;
            }
            unsigned char b = *p++;
            v |= (uint64_t) (b & 0x7f) << shift;
            if (!(b & 0x80))
                return v;
        }
        bad = true;
        return 0;
    }

    /* The next field's number and wire type, or false at the end or on a
     * malformed key. */
    bool key(int *field, int *wire)
    {
        if (!more())
            return false;
        uint64_t k = varint();
        *field = (int) (k >> 3);
        *wire = (int) (k & 7);
        if (bad || *field == 0 || *wire == 3 || *wire == 4 || *wire > 5) {
            bad = true;
            return false;
        }
        return true;
    }

    /* A length-delimited field's contents. */
    Reader sub()
    {
        uint64_t len = varint();
        Reader r{p, p};
        if (bad || len > (uint64_t) (end - p)) {
            bad = true;
            return r;
        }
        r.end = p + len;
        p += len;
        return r;
    }

    void skip(int wire)
    {
        switch (wire) {
        case 0: varint(); break;
        case 1: if (end - p < 8) bad = true; else p += 8; break;
        case 2: sub(); break;
        case 5: if (end - p < 4) bad = true; else p += 4; break;
        default: bad = true;
        }
    }
};

struct InputInfo {
    std::string name;
    std::vector<int64_t> dims;      /* -1: not fixed */
};

/* TypeProto.tensor_type.shape.dim[] of a ValueInfoProto. */
bool read_value_info(Reader r, InputInfo *info)
{
    int f, w;

    while (r.key(&f, &w)) {
        if (f == 1 && w == 2) {
            Reader s = r.sub();
            info->name.assign((const char *) s.p, (size_t) (s.end - s.p));
        } else if (f == 2 && w == 2) {
            Reader type = r.sub();
            while (type.key(&f, &w)) {
                if (f != 1 || w != 2) {
                    type.skip(w);
                    continue;
                }
                Reader tensor = type.sub();
                while (tensor.key(&f, &w)) {
                    if (f != 2 || w != 2) {
                        tensor.skip(w);
                        continue;
                    }
                    Reader shape = tensor.sub();
                    while (shape.key(&f, &w)) {
                        if (f != 1 || w != 2) {
                            shape.skip(w);
                            continue;
                        }
                        Reader dim = shape.sub();
                        int64_t v = -1;
                        while (dim.key(&f, &w)) {
                            if (f == 1 && w == 0)
                                v = (int64_t) dim.varint();
                            else
                                dim.skip(w);
                        }
                        if (dim.bad)
                            return false;
                        info->dims.push_back(v > 0 ? v : -1);
                    }
                    if (shape.bad)
                        return false;
                }
                if (tensor.bad)
                    return false;
            }
            if (type.bad)
                return false;
        } else {
            r.skip(w);
        }
    }
    return !r.bad;
}

/* The graph's first input that is not an initializer (old exports list the
 * weights among the inputs too).  Returns an error text or NULL. */
const char *onnx_first_input(const unsigned char *data, size_t size,
                             InputInfo *out)
{
    Reader model{data, data + size};
    int f, w;
    bool have_graph = false, have_ir = false;
    std::vector<InputInfo> inputs;
    std::vector<std::string> initializers;

    while (model.key(&f, &w)) {
        if (f == 1 && w == 0) {
            model.varint();
            have_ir = true;
        } else if (f == 7 && w == 2) {
            Reader graph = model.sub();
            if (model.bad)
                break;
            have_graph = true;
            while (graph.key(&f, &w)) {
                if (f == 11 && w == 2) {
                    InputInfo info;
                    if (!read_value_info(graph.sub(), &info))
                        return "a graph input is malformed (truncated?)";
                    inputs.push_back(info);
                } else if (f == 5 && w == 2) {
                    Reader t = graph.sub();
                    while (t.key(&f, &w)) {
                        if (f == 8 && w == 2) {
                            Reader s = t.sub();
                            initializers.emplace_back((const char *) s.p,
                                                      (size_t) (s.end - s.p));
                        } else {
                            t.skip(w);
                        }
                    }
                    if (t.bad)
                        return "an initializer is malformed (truncated?)";
                } else {
                    graph.skip(w);
                }
            }
            if (graph.bad)
                return "its graph is cut short or malformed (truncated?)";
        } else {
            model.skip(w);
        }
    }
    if (model.bad)
        return have_graph || have_ir ?
            "it is cut short or malformed (truncated?)"
                          : "it is not an ONNX model (not a protocol buffer "
                            "holding a graph)";
    if (!have_graph || !have_ir)
        return "it is not an ONNX model (no IR version or no graph)";
    for (const InputInfo &in : inputs) {
        bool init = false;
        for (const std::string &n : initializers)
            init = init || n == in.name;
        if (!init) {
            *out = in;
            return nullptr;
        }
    }
    return "its graph has no input";
}

std::string dims_text(const std::vector<int64_t> &dims)
{
    std::string s = "[";
    for (size_t i = 0; i < dims.size(); i++) {
        if (i)
            s += ", ";
        s += dims[i] < 0 ? std::string("?") : std::to_string(dims[i]);
    }
    return s + "]";
}

/* The OpenCV exception's message without its file and function noise:
 * the text after "error: ". */
std::string cv_message(const cv::Exception &e)
{
    return e.err.empty() ? std::string(e.what()) : e.err;
}

}  // namespace

extern "C" {

const char *lt_dnn_last_error(void)
{
    return last_error.c_str();
}

void lt_dnn_set_threads(int n)
{
    cv::setNumThreads(n);
}

int lt_dnn_new(const char *path, lt_dnn **out)
{
    if (!out)
        return fail(LT_ERROR_NULL, "lt_dnn_new: out is NULL");
    *out = nullptr;
    if (!path || !*path)
        return fail(LT_ERROR_NULL, "lt_dnn_new: no model file given");

    FILE *f = std::fopen(path, "rb");
    if (!f)
        return fail(LT_ERROR_IO, "cannot open the model file \"%s\": %s",
                    path, std::strerror(errno));
    std::vector<unsigned char> data;
    unsigned char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
        data.insert(data.end(), buf, buf + n);
    int err = std::ferror(f) ? errno : 0;
    std::fclose(f);
    if (err)
        return fail(LT_ERROR_IO, "cannot read the model file \"%s\": %s",
                    path, std::strerror(err));
    if (data.empty())
        return fail(LT_ERROR_FORMAT, "the model file \"%s\" is empty", path);

    InputInfo input;
    const char *why = onnx_first_input(data.data(), data.size(), &input);
    if (why)
        return fail(LT_ERROR_FORMAT, "the model file \"%s\" is not usable: %s",
                    path, why);
    if (input.dims.size() != 4 || (input.dims[1] != 3 && input.dims[1] != -1))
        return fail(LT_ERROR_FORMAT, "the model file \"%s\": its input \"%s\" "
                    "has the shape %s, not 1 x 3 x H x W", path,
                    input.name.c_str(), dims_text(input.dims).c_str());

    lt_dnn *dnn = new (std::nothrow) lt_dnn;
    if (!dnn)
        return fail(LT_ERROR_NO_MEMORY, "lt_dnn_new: out of memory");
    try {
        dnn->net = cv::dnn::readNetFromONNX((const char *) data.data(),
                                            data.size());
        if (dnn->net.empty())
            throw cv::Exception(cv::Error::StsError, "the net is empty",
                                "lt_dnn_new", __FILE__, __LINE__);
        dnn->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
        dnn->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    } catch (const cv::Exception &e) {
        delete dnn;
        return fail(LT_ERROR_FORMAT, "OpenCV cannot import the model file "
                    "\"%s\": %s", path, cv_message(e).c_str());
    } catch (const std::exception &e) {
        delete dnn;
        return fail(LT_ERROR_FORMAT, "OpenCV cannot import the model file "
                    "\"%s\": %s", path, e.what());
    }
    dnn->width = input.dims[3] > 0 && input.dims[3] <= 1 << 16 ?
        (int) input.dims[3] : 0;
    dnn->height = input.dims[2] > 0 && input.dims[2] <= 1 << 16 ?
        (int) input.dims[2] : 0;
    for (int i = 0; i < 256; i++)
        dnn->lut[i] = (float) i / 255.0f;
    *out = dnn;
    return LT_OK;
}

void lt_dnn_free(lt_dnn *dnn)
{
    delete dnn;
}

int lt_dnn_input_size(const lt_dnn *dnn, int *width, int *height)
{
    if (!dnn || !width || !height)
        return fail(LT_ERROR_NULL, "lt_dnn_input_size: %s is NULL",
                    !dnn ? "dnn" : !width ? "width" : "height");
    *width = dnn->width;
    *height = dnn->height;
    return LT_OK;
}

int lt_dnn_set_input_size(lt_dnn *dnn, int width, int height)
{
    if (!dnn)
        return fail(LT_ERROR_NULL, "lt_dnn_set_input_size: dnn is NULL");
    if (width < 1 || height < 1 || width > 1 << 14 || height > 1 << 14)
        return fail(LT_ERROR_SIZE, "lt_dnn_set_input_size: %dx%d is out of "
                    "1..16384", width, height);
    dnn->width = width;
    dnn->height = height;
    return LT_OK;
}

int lt_dnn_set_pad(lt_dnn *dnn, int value)
{
    if (!dnn)
        return fail(LT_ERROR_NULL, "lt_dnn_set_pad: dnn is NULL");
    if (value < 0 || value > 255)
        return fail(LT_ERROR_RANGE, "lt_dnn_set_pad: %d is out of 0..255",
                    value);
    dnn->pad = value;
    return LT_OK;
}

static int check_letterbox(const lt_dnn *dnn, const lt_image *frame,
                           const lt_letterbox *lb)
{
    if (lb->net_width != dnn->width || lb->net_height != dnn->height)
        return fail(LT_ERROR_MISMATCH, "lt_dnn_run: the letterbox is for a "
                    "%dx%d input, the net takes %dx%d", lb->net_width,
                    lb->net_height, dnn->width, dnn->height);
    if (lb->scaled_width < 1 || lb->scaled_height < 1 || lb->pad_x < 0 ||
        lb->pad_y < 0 || lb->pad_x + lb->scaled_width > lb->net_width ||
        lb->pad_y + lb->scaled_height > lb->net_height)
        return fail(LT_ERROR_RANGE, "lt_dnn_run: the scaled tile %dx%d at "
                    "(%d, %d) is not inside the %dx%d input",
                    lb->scaled_width, lb->scaled_height, lb->pad_x,
                    lb->pad_y, lb->net_width, lb->net_height);
    if (!frame)
        return LT_OK;
    if (lt_image_check(frame) < 0)
        return fail(LT_ERROR_RANGE, "lt_dnn_run: the frame is not a usable "
                    "view (%dx%d, stride %d)", frame->width, frame->height,
                    frame->stride);
    const lt_rect &t = lb->tile;
    if (t.width < 1 || t.height < 1 || t.x < 0 || t.y < 0 ||
        t.x + t.width > frame->width || t.y + t.height > frame->height)
        return fail(LT_ERROR_RANGE, "lt_dnn_run: the tile %dx%d at (%d, %d) "
                    "is not inside the %dx%d frame", t.width, t.height, t.x,
                    t.y, frame->width, frame->height);
    return LT_OK;
}

int lt_dnn_run(lt_dnn *dnn, const lt_image *frame, const lt_letterbox *lb,
               const float **data, const int **dims, int *ndims)
{
    if (!dnn || !lb || !data || !dims || !ndims)
        return fail(LT_ERROR_NULL, "lt_dnn_run: %s is NULL",
                    !dnn ? "dnn" : !lb ? "lb" : !data ? "data" :
                    !dims ? "dims" : "ndims");
    if (dnn->width < 1 || dnn->height < 1)
        return fail(LT_ERROR_SIZE, "lt_dnn_run: the model's input size is "
                    "not fixed and was not set");
    int ret = check_letterbox(dnn, frame, lb);
    if (ret < 0)
        return ret;

    const int w = dnn->width, h = dnn->height;
    const int shape[4] = {1, 3, h, w};
    try {
        dnn->blob.create(4, shape, CV_32F);
        float *planes[3];
        for (int c = 0; c < 3; c++)
            planes[c] = dnn->blob.ptr<float>() + (size_t) c * w * h;
        const float pad = dnn->lut[dnn->pad];
        for (int c = 0; c < 3; c++)
            std::fill(planes[c], planes[c] + (size_t) w * h, pad);

        if (frame) {
            int bpp = lt_format_bpp(frame->format);
            int ro = 0, go = 0, bo = 0;
            if (frame->format != LT_FORMAT_GRAY8)
                lt_format_rgb_offsets(frame->format, &ro, &go, &bo);
            const lt_rect &t = lb->tile;
            cv::Mat tile(t.height, t.width, CV_8UC(bpp),
                         const_cast<uint8_t *>(frame->data) +
                         (size_t) t.y * frame->stride + (size_t) t.x * bpp,
                         (size_t) frame->stride);
            const cv::Mat *src = &tile;
            if (lb->scaled_width != t.width || lb->scaled_height != t.height) {
                cv::resize(tile, dnn->resized,
                           cv::Size(lb->scaled_width, lb->scaled_height), 0,
                           0, cv::INTER_LINEAR);
                src = &dnn->resized;
            }
            const float *lut = dnn->lut;
            for (int y = 0; y < lb->scaled_height; y++) {
                const uint8_t *p = src->ptr<uint8_t>(y);
                size_t o = (size_t) (y + lb->pad_y) * w + lb->pad_x;
                float *r = planes[0] + o, *g = planes[1] + o,
                      *b = planes[2] + o;
                for (int x = 0; x < lb->scaled_width; x++, p += bpp) {
                    r[x] = lut[p[ro]];
                    g[x] = lut[p[go]];
                    b[x] = lut[p[bo]];
                }
            }
        }
        dnn->net.setInput(dnn->blob);
        dnn->output = dnn->net.forward();
    } catch (const cv::Exception &e) {
        return fail(LT_ERROR_FORMAT, "OpenCV could not run the net on a "
                    "%dx%d input: %s", w, h, cv_message(e).c_str());
    } catch (const std::exception &e) {
        return fail(LT_ERROR_NO_MEMORY, "lt_dnn_run: %s", e.what());
    }
    if (dnn->output.type() != CV_32F || !dnn->output.isContinuous())
        return fail(LT_ERROR_FORMAT, "lt_dnn_run: the net's output is not "
                    "a float32 tensor");
    dnn->dims.assign(dnn->output.size.p,
                     dnn->output.size.p + dnn->output.dims);
    *data = dnn->output.ptr<float>();
    *dims = dnn->dims.data();
    *ndims = (int) dnn->dims.size();
    return LT_OK;
}

/* The first number after "key" (and a ':') in json, if in [lo, hi]. */
static void card_number(const std::string &json, const char *key, double lo,
                        double hi, double *out)
{
    std::string quoted = std::string("\"") + key + "\"";
    size_t k = json.find(quoted);
    if (k == std::string::npos)
        return;
    size_t p = json.find_first_not_of(" \t\r\n", k + quoted.size());
    if (p == std::string::npos || json[p] != ':')
        return;
    const char *start = json.c_str() + p + 1;
    char *end;
    double v = std::strtod(start, &end);
    if (end != start && std::isfinite(v) && v >= lo && v <= hi)
        *out = v;
}

void lt_dnn_card_read(const char *model_path, lt_dnn_card *card)
{
    if (!card)
        return;
    card->confidence = 0.25;
    card->low_confidence = -1.0;
    card->nms_iou = 0.45;
    card->nms_ios = 0.8;
    card->tile_overlap = 48;
    card->scale = 0.0;
    card->pad_value = 0;
    card->found = 0;
    if (!model_path)
        return;
    std::string path = model_path;
    size_t n = path.size();
    if (n > 5 && path.compare(n - 5, 5, ".onnx") == 0)
        path.resize(n - 5);
    path += ".json";
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f)
        return;
    std::string json;
    char buf[4096];
    size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0 && json.size() < 1 << 20)
        json.append(buf, got);
    std::fclose(f);
    card->found = 1;
    double overlap = card->tile_overlap, pad = card->pad_value;
    card_number(json, "confidence", 0.0, 1.0, &card->confidence);
    card_number(json, "low_confidence", 0.0, 1.0, &card->low_confidence);
    card_number(json, "nms_iou", 0.0, 1.0, &card->nms_iou);
    card_number(json, "nms_ios", 0.0, 1.0, &card->nms_ios);
    card_number(json, "tile_overlap", 0.0, 4096.0, &overlap);
    card_number(json, "scale", 1e-3, 64.0, &card->scale);
    card_number(json, "pad_value", 0.0, 255.0, &pad);
    card->tile_overlap = (int) overlap;
    card->pad_value = (int) pad;
}

double lt_dnn_card_scale(const lt_dnn_card *card, int width, int height)
{
    if (card && card->scale > 0.0)
        return card->scale;
    return (long long) width * height >= 1500000 ? 0.5 : 1.0;
}

void lt_dnn_detect_config_init(lt_dnn_detect_config *cfg)
{
    if (!cfg)
        return;
    cfg->scale = 1.0;
    cfg->tile_overlap = 48;
    cfg->nms_iou = 0.45f;
    cfg->tile_ios = 0.8f;
    cfg->max_detections = 256;
    cfg->max_tiles = 4096;
}

int lt_dnn_detect(lt_dnn *dnn, const lt_image *frame,
                  const lt_decode_config *decode,
                  const lt_dnn_detect_config *cfg, const lt_detection **out,
                  int *n_tiles)
{
    if (!dnn || !frame || !decode || !cfg || !out)
        return fail(LT_ERROR_NULL, "lt_dnn_detect: %s is NULL",
                    !dnn ? "dnn" : !frame ? "frame" : !decode ? "decode" :
                    !cfg ? "cfg" : "out");
    if (cfg->max_detections < 1 || cfg->max_tiles < 1 ||
        cfg->tile_overlap < 0 || !(cfg->nms_iou >= 0.0f) ||
        !(cfg->tile_ios >= 0.0f) || !std::isfinite(cfg->scale))
        return fail(LT_ERROR_RANGE, "lt_dnn_detect: a setting is out of "
                    "range (max_detections %d, max_tiles %d, tile_overlap "
                    "%d, nms_iou %g, tile_ios %g, scale %g)",
                    cfg->max_detections, cfg->max_tiles, cfg->tile_overlap,
                    (double) cfg->nms_iou, (double) cfg->tile_ios,
                    cfg->scale);
    if (lt_image_check(frame) < 0)
        return fail(LT_ERROR_RANGE, "lt_dnn_detect: the frame is not a "
                    "usable view (%dx%d, stride %d)", frame->width,
                    frame->height, frame->stride);
    const int w = frame->width, h = frame->height;
    const int max_det = cfg->max_detections;
    int tw = w, th = h;
    if (cfg->scale > 0.0) {
        tw = std::clamp((int) std::ceil(dnn->width / cfg->scale), 1, w);
        th = std::clamp((int) std::ceil(dnn->height / cfg->scale), 1, h);
    }
    /* The overlap must leave the tiles room to advance. */
    const int overlap = std::max(0, std::min(cfg->tile_overlap,
                                             std::min(tw, th) - 1));
    int n_t = lt_detect_tiles(w, h, tw, th, overlap, nullptr, 0);
    if (n_t < 1)
        return fail(n_t < 0 ? n_t : LT_ERROR_SIZE, "lt_dnn_detect: %dx%d "
                    "tiles of a %dx%d frame: %s", tw, th, w, h,
                    lt_last_error());
    n_t = std::min(n_t, cfg->max_tiles);
    try {
        if ((int) dnn->tiles.size() < n_t)
            dnn->tiles.resize(n_t);
        /* Room for 16 tiles' worth; beyond that the boxes so far are
         * merged whenever the next tile's might not fit, and the room
         * grows when that leaves too little. */
        size_t room = (size_t) std::min(n_t, 16) * max_det;
        if (dnn->dets.size() < room)
            dnn->dets.resize(room);
    } catch (const std::exception &e) {
        return fail(LT_ERROR_NO_MEMORY, "lt_dnn_detect: %s", e.what());
    }
    lt_detect_tiles(w, h, tw, th, overlap, dnn->tiles.data(), n_t);

    int n = 0;
    const float ios = n_t > 1 ? cfg->tile_ios : 1.0f;
    for (int i = 0; i < n_t; i++) {
        lt_letterbox lb;
        const float *data;
        const int *dims;
        int ndims;

        if ((size_t) n + max_det > dnn->dets.size()) {
            n = lt_detect_nms(dnn->dets.data(), n, cfg->nms_iou, ios);
            if ((size_t) n + max_det > dnn->dets.size()) {
                try {
                    dnn->dets.resize((size_t) n + 16 * (size_t) max_det);
                } catch (const std::exception &e) {
                    return fail(LT_ERROR_NO_MEMORY, "lt_dnn_detect: %s",
                                e.what());
                }
            }
        }
        int ret = lt_letterbox_fit(&dnn->tiles[i], dnn->width, dnn->height,
                                   cfg->scale > 0.0, &lb);
        if (ret < 0)
            return fail(ret, "lt_letterbox_fit: %s", lt_last_error());
        /* Never beyond the scale asked for: a smaller tile is padded. */
        if (cfg->scale > 0.0 && lb.scale > cfg->scale) {
            const lt_rect &t = dnn->tiles[i];
            lb.scale = cfg->scale;
            lb.scaled_width = std::clamp((int) std::lround(t.width *
                                         cfg->scale), 1, dnn->width);
            lb.scaled_height = std::clamp((int) std::lround(t.height *
                                          cfg->scale), 1, dnn->height);
            lb.pad_x = (dnn->width - lb.scaled_width) / 2;
            lb.pad_y = (dnn->height - lb.scaled_height) / 2;
        }
        ret = lt_dnn_run(dnn, frame, &lb, &data, &dims, &ndims);
        if (ret < 0)
            return ret;
        int got = lt_detect_decode(data, dims, ndims, decode,
                                   dnn->dets.data() + n, max_det);
        if (got < 0)
            return fail(got, "lt_detect_decode: %s", lt_last_error());
        n += lt_detect_map(dnn->dets.data() + n, got, &lb);
    }
    n = lt_detect_nms(dnn->dets.data(), n, cfg->nms_iou, ios);
    if (n < 0)
        return fail(n, "lt_detect_nms: %s", lt_last_error());
    if (n_tiles)
        *n_tiles = n_t;
    *out = dnn->dets.data();
    return n;
}

}  // extern "C"
