#include "estimator/model_file.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>
#include <map>
#include <nlohmann/json.hpp>

#include "estimator/features.h"
#include "estimator/network.h"
#include "estimator/pose_codec.h"
#include "estimator/file_path.h"
#include "estimator/text_util.h"

namespace intentbody {
namespace {

static_assert(std::endian::native == std::endian::little, "model files are little-endian; add byte swapping");
using json = nlohmann::json;

constexpr uint64_t kMaxHeaderBytes = 100u << 20;
constexpr int kCheckFrames = 4;          // reference frames save_model stores with the model
constexpr double kCheckTolerance = 1e-4;  // relative (to max(|value|, 1)); fp32 reorderings are ~1e-7

[[noreturn]] void fail(const std::string& file, const std::string& what, const std::string& expected,
                       const std::string& found) {
    throw ModelError(file + ": " + what + ": expected " + expected + ", found " + found);
}

std::string shape_str(const std::vector<int64_t>& s) {
    std::string r = "[";
    for (size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
    return r + "]";
}

struct TensorView {
    std::string dtype;
    std::vector<int64_t> shape;
    const unsigned char* data = nullptr;
    size_t bytes = 0;
};

size_t dtype_size(const std::string& d) {
    if (d == "F32") return 4;
    if (d == "F64") return 8;
    if (d == "BF16" || d == "F16") return 2;
    return 0;
}

float half_to_float(uint16_t h) {
    const uint32_t sign = uint32_t(h & 0x8000u) << 16;
    const int exp = (h >> 10) & 0x1f;
    const uint32_t man = h & 0x3ffu;
    float f;
    if (exp == 0) f = std::ldexp(float(man), -24);
    else if (exp == 31) f = man ? NAN : INFINITY;
    else f = std::ldexp(float(man | 0x400u), exp - 25);
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u |= sign;
    std::memcpy(&f, &u, 4);
    return f;
}

class Reader {
public:
    // `meta_key`: the __metadata__ entry holding the description ("intentbody" for a model).
    Reader(const std::string& bytes, std::string name, std::string meta_key = "intentbody")
        : bytes_(bytes), name_(std::move(name)), key_(std::move(meta_key)) {
        parse_header();
    }

    const json& description() const { return desc_; }

    // Copies tensor `tname` of the expected shape into `dst` (as float), checking every value.
    void read(const std::string& tname, const std::vector<int64_t>& expected, float* dst) {
        auto it = tensors_.find(tname);
        if (it == tensors_.end()) fail(name_, "tensor " + tname, "present with shape " + shape_str(expected), "missing");
        const TensorView& t = it->second;
        if (t.shape != expected) fail(name_, "tensor " + tname, "shape " + shape_str(expected), shape_str(t.shape));
        used_.push_back(tname);
        const size_t n = t.bytes / dtype_size(t.dtype);
        if (t.dtype == "F32") {
            std::memcpy(dst, t.data, 4 * n);
        } else if (t.dtype == "F64") {
            for (size_t i = 0; i < n; ++i) {
                double d;
                std::memcpy(&d, t.data + 8 * i, 8);
                dst[i] = float(d);
            }
        } else {
            const bool bf16 = t.dtype == "BF16";
            for (size_t i = 0; i < n; ++i) {
                uint16_t h;
                std::memcpy(&h, t.data + 2 * i, 2);
                if (bf16) {
                    const uint32_t u = uint32_t(h) << 16;
                    std::memcpy(&dst[i], &u, 4);
                } else {
                    dst[i] = half_to_float(h);
                }
            }
        }
        for (size_t i = 0; i < n; ++i)
            if (!std::isfinite(dst[i]))
                fail(name_, "tensor " + tname, "finite values", std::to_string(dst[i]) + " at index " + std::to_string(i));
    }
    bool has(const std::string& tname) const { return tensors_.count(tname) != 0; }
    const std::vector<int64_t>* shape_of(const std::string& tname) const {
        auto it = tensors_.find(tname);
        return it == tensors_.end() ? nullptr : &it->second.shape;
    }
    void check_all_used() const {
        for (const auto& [tname, t] : tensors_)
            if (tname != "check.input" && tname != "check.pose_output" && tname != "check.root_output")
                if (std::find(used_.begin(), used_.end(), tname) == used_.end())
                    fail(name_, "tensor " + tname, "only the model's tensors (docs/formats.md, Model file)", "an unknown tensor");
    }

private:
    void parse_header() {
        if (bytes_.size() < 8) fail(name_, "header length", "8 bytes", std::to_string(bytes_.size()) + " bytes in the file");
        uint64_t n;
        std::memcpy(&n, bytes_.data(), 8);
        if (n > kMaxHeaderBytes || n > bytes_.size() - 8)
            fail(name_, "header length", "at most " + std::to_string(std::min<uint64_t>(kMaxHeaderBytes, bytes_.size() - 8)),
                 std::to_string(n));
        json h;
        try {
            h = json::parse(bytes_.begin() + 8, bytes_.begin() + 8 + std::ptrdiff_t(n));
        } catch (const json::exception& e) {
            fail(name_, "header", "JSON", std::string("invalid JSON (") + e.what() + ")");
        }
        if (!h.is_object()) fail(name_, "header", "a JSON object", h.type_name());
        const size_t data_start = 8 + size_t(n);
        const size_t data_size = bytes_.size() - data_start;
        std::vector<std::pair<size_t, size_t>> ranges;
        for (auto it = h.begin(); it != h.end(); ++it) {
            if (it.key() == "__metadata__") {
                const json& m = it.value();
                if (!m.is_object() || !m.contains(key_) || !m[key_].is_string())
                    fail(name_, "__metadata__." + key_, "a string holding the description JSON", "none");
                try {
                    desc_ = json::parse(m[key_].get<std::string>());
                } catch (const json::exception& e) {
                    fail(name_, "__metadata__." + key_, "JSON", std::string("invalid JSON (") + e.what() + ")");
                }
                continue;
            }
            const std::string t = "tensor " + it.key();
            const json& e = it.value();
            if (!e.is_object()) fail(name_, t, "an object {dtype, shape, data_offsets}", e.type_name());
            TensorView v;
            if (!e.contains("dtype") || !e["dtype"].is_string()) fail(name_, t + " dtype", "a string", "none");
            v.dtype = e["dtype"].get<std::string>();
            if (!dtype_size(v.dtype)) fail(name_, t + " dtype", "F32, F64, BF16 or F16", v.dtype);
            if (!e.contains("shape") || !e["shape"].is_array()) fail(name_, t + " shape", "an array", "none");
            // The element count is bounded by the data size (checked below against data_offsets), so
            // a dimension or product beyond it is refused here, before it can overflow.
            size_t count = 1;
            for (const json& d : e["shape"]) {
                if (!d.is_number_unsigned()) fail(name_, t + " shape", "non-negative integers", d.dump());
                const uint64_t dim = d.get<uint64_t>();
                if (dim > data_size || (dim && count > data_size / dim))
                    fail(name_, t + " shape", "at most " + std::to_string(data_size) + " elements (the data size)",
                         e["shape"].dump());
                v.shape.push_back(int64_t(dim));
                count *= size_t(dim);
            }
            const json& off = e.contains("data_offsets") ? e["data_offsets"] : json();
            if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned())
                fail(name_, t + " data_offsets", "[begin, end]", off.dump());
            const uint64_t b = off[0].get<uint64_t>(), en = off[1].get<uint64_t>();
            if (b > en || en > data_size)
                fail(name_, t + " data_offsets", "0 <= begin <= end <= " + std::to_string(data_size) + " (data size)",
                     "[" + std::to_string(b) + ", " + std::to_string(en) + "]");
            if (en - b != count * dtype_size(v.dtype))
                fail(name_, t + " data_offsets", std::to_string(count * dtype_size(v.dtype)) + " bytes for shape " +
                     shape_str(v.shape) + " " + v.dtype, std::to_string(en - b) + " bytes");
            v.data = reinterpret_cast<const unsigned char*>(bytes_.data()) + data_start + b;
            v.bytes = size_t(en - b);
            ranges.emplace_back(size_t(b), size_t(en));
            tensors_[it.key()] = v;
        }
        std::sort(ranges.begin(), ranges.end());
        for (size_t i = 1; i < ranges.size(); ++i)
            if (ranges[i].first < ranges[i - 1].second)
                fail(name_, "data_offsets", "non-overlapping tensors",
                     "overlap at byte " + std::to_string(ranges[i].first));
        if (desc_.is_null()) fail(name_, "__metadata__." + key_, "the description JSON", "none");
    }

    const std::string& bytes_;
    std::string name_, key_;
    json desc_;
    std::map<std::string, TensorView> tensors_;
    std::vector<std::string> used_;
};

// --- metadata -------------------------------------------------------------------------------

template <typename T>
T field(const json& d, const std::string& file, const std::string& key, const char* expected) {
    if (!d.contains(key)) fail(file, "__metadata__.intentbody." + key, expected, "missing");
    if constexpr (std::is_integral_v<T>) {  // nlohmann would turn 1.7 into 1 and 2^40 into 0
        const json& v = d.at(key);
        if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<uint64_t>() > uint64_t(std::numeric_limits<T>::max())
                                                              : (v.get<int64_t>() < int64_t(std::numeric_limits<T>::min()) ||
                                                                 v.get<int64_t>() > int64_t(std::numeric_limits<T>::max()))))
            fail(file, "__metadata__.intentbody." + key, expected, v.dump());
    }
    try {
        return d.at(key).get<T>();
    } catch (const json::exception&) {
        fail(file, "__metadata__.intentbody." + key, expected, d.at(key).dump());
    }
}

void parse_description(const json& d, const std::string& file, Model& m) {
    if (!d.is_object()) fail(file, "__metadata__.intentbody", "a JSON object", d.type_name());
    m.meta.format_version = field<int>(d, file, "format_version", "1");
    if (m.meta.format_version != 1)
        fail(file, "__metadata__.intentbody.format_version", "1", std::to_string(m.meta.format_version));
    m.meta.frame_rate_hz = field<double>(d, file, "frame_rate_hz", "a number > 0");
    if (!(m.meta.frame_rate_hz > 0.0) || !std::isfinite(m.meta.frame_rate_hz) || m.meta.frame_rate_hz > 1000.0)
        fail(file, "__metadata__.intentbody.frame_rate_hz", "a number in (0, 1000]", std::to_string(m.meta.frame_rate_hz));
    const auto ff = field<std::string>(d, file, "feature_frame", kFeatureFrameChoices);
    if (!parse_feature_frame(ff, &m.meta.feature_frame))
        fail(file, "__metadata__.intentbody.feature_frame", kFeatureFrameChoices, "\"" + ff + "\"");
    const auto rot = field<std::string>(d, file, "rotation", kRotationChoices);
    if (!parse_rotation(rot, &m.meta.rotation))
        fail(file, "__metadata__.intentbody.rotation", kRotationChoices, "\"" + rot + "\"");
    m.meta.feature_set = field<std::string>(d, file, "feature_set", feature_set_choices().c_str());
    if (feature_dims(m.meta.feature_set) < 0)
        fail(file, "__metadata__.intentbody.feature_set", feature_set_choices(), "\"" + m.meta.feature_set + "\"");
    const auto ro = d.contains("root_output") ? field<std::string>(d, file, "root_output", kRootOutputChoices)
                                              : std::string("step");
    if (!parse_root_output(ro, &m.meta.root_output))
        fail(file, "__metadata__.intentbody.root_output", kRootOutputChoices, "\"" + ro + "\"");
    const auto is = d.contains("input_scale") ? field<std::string>(d, file, "input_scale", kInputScaleChoices)
                                              : std::string("none");
    if (!parse_input_scale(is, &m.meta.input_scale)) fail(file, "__metadata__.intentbody.input_scale", kInputScaleChoices, "\"" + is + "\"");
    m.meta.mode = d.contains("mode") ? field<std::string>(d, file, "mode", "a string") : "";
    if (d.contains("provenance")) {
        if (!d["provenance"].is_object()) fail(file, "__metadata__.intentbody.provenance", "a JSON object", d["provenance"].dump());
        m.meta.provenance_json = d["provenance"].dump();
    }
    if (!d.contains("skeleton") || !d["skeleton"].is_object())
        fail(file, "__metadata__.intentbody.skeleton", "{names, parents, offsets}", "missing");
    const json& s = d["skeleton"];
    Skeleton& k = m.skeleton;
    k = Skeleton{};
    try {
        k.names = s.at("names").get<std::vector<std::string>>();
        for (const json& p : s.at("parents")) {  // get<int> would wrap 2^40 to 0, a valid-looking parent
            if (!p.is_number_integer() || p.get<int64_t>() < -1 || p.get<int64_t>() > int64_t(k.names.size()))
                fail(file, "__metadata__.intentbody.skeleton.parents[" + std::to_string(k.parents.size()) + "]",
                     "an integer from -1 to " + std::to_string(k.names.size()), p.dump());
            k.parents.push_back(p.get<int>());
        }
        for (const json& o : s.at("offsets")) {
            const auto v = o.get<std::vector<float>>();
            if (v.size() != 3) fail(file, "__metadata__.intentbody.skeleton.offsets", "[x, y, z] per joint", o.dump());
            k.offsets.emplace_back(v[0], v[1], v[2]);
        }
    } catch (const json::exception& e) {
        fail(file, "__metadata__.intentbody.skeleton", "names (strings), parents (integers), offsets ([x, y, z])",
             std::string("a malformed value (") + e.what() + ")");
    }
    try {
        k.validate();
    } catch (const std::invalid_argument& e) {
        fail(file, "__metadata__.intentbody.skeleton", "a valid skeleton", e.what());
    }
}

json describe(const Model& m) {
    json d;
    d["format_version"] = 1;
    d["frame_rate_hz"] = m.meta.frame_rate_hz;
    d["feature_frame"] = feature_frame_name(m.meta.feature_frame);
    d["rotation"] = rotation_name(m.meta.rotation);
    d["feature_set"] = m.meta.feature_set;
    d["root_output"] = root_output_name(m.meta.root_output);
    if (m.meta.input_scale != InputScale::kNone) d["input_scale"] = input_scale_name(m.meta.input_scale);  // absent = "none"
    d["mode"] = m.meta.mode;
    d["provenance"] = json::parse(m.meta.provenance_json.empty() ? "{}" : m.meta.provenance_json);
    json offsets = json::array();
    for (const auto& o : m.skeleton.offsets) offsets.push_back({o.x(), o.y(), o.z()});
    d["skeleton"] = {{"names", m.skeleton.names}, {"parents", m.skeleton.parents}, {"offsets", offsets}};
    return d;
}

// --- networks --------------------------------------------------------------------------------

void read_net(Reader& r, const std::string& file, const std::string& prefix, int in, int out, NetworkWeights& w) {
    const std::string hh0 = prefix + ".lstm.weight_hh_l0";
    const auto* hs = r.shape_of(hh0);
    if (!hs) fail(file, "tensor " + hh0, "present with shape [4H, H]", "missing");
    if (hs->size() != 2 || (*hs)[0] != 4 * (*hs)[1] || (*hs)[1] <= 0)
        fail(file, "tensor " + hh0, "shape [4H, H] with H > 0", shape_str(*hs));
    const int64_t H = (*hs)[1];
    int layers = 0;
    while (r.has(prefix + ".lstm.weight_ih_l" + std::to_string(layers))) ++layers;
    if (layers == 0) fail(file, "tensor " + prefix + ".lstm.weight_ih_l0", "present with shape [" + std::to_string(4 * H) +
                          ", " + std::to_string(in) + "]", "missing");
    w = sized_network(in, H, layers, out);
    for (int l = 0; l < layers; ++l) {
        const std::string s = std::to_string(l);
        LstmLayerWeights& L = w.lstm[size_t(l)];
        r.read(prefix + ".lstm.weight_ih_l" + s, {L.w_ih.rows(), L.w_ih.cols()}, L.w_ih.data());
        r.read(prefix + ".lstm.weight_hh_l" + s, {4 * H, H}, L.w_hh.data());
        r.read(prefix + ".lstm.bias_ih_l" + s, {4 * H}, L.b_ih.data());
        r.read(prefix + ".lstm.bias_hh_l" + s, {4 * H}, L.b_hh.data());
    }
    r.read(prefix + ".fc.weight", {out, H}, w.fc.weight.data());
    r.read(prefix + ".fc.bias", {out}, w.fc.bias.data());
    r.read(prefix + ".in_mean", {in}, w.in_mean.data());
    r.read(prefix + ".in_std", {in}, w.in_std.data());
    r.read(prefix + ".out_mean", {out}, w.out_mean.data());
    r.read(prefix + ".out_std", {out}, w.out_std.data());
    for (int i = 0; i < in; ++i)
        if (!(w.in_std[i] > 0.f))
            fail(file, "tensor " + prefix + ".in_std", "values > 0", std::to_string(w.in_std[i]) + " at index " + std::to_string(i));
    for (int i = 0; i < out; ++i)
        if (!(w.out_std[i] > 0.f))
            fail(file, "tensor " + prefix + ".out_std", "values > 0", std::to_string(w.out_std[i]) + " at index " + std::to_string(i));
}

struct Blob {
    std::string name;
    std::vector<int64_t> shape;
    const float* data;
    size_t count;
};

void add_net(std::vector<Blob>& out, const std::string& p, const NetworkWeights& w) {
    auto add = [&](std::string n, std::vector<int64_t> shape, const float* d, Eigen::Index c) {
        out.push_back({std::move(n), std::move(shape), d, size_t(c)});
    };
    for (size_t l = 0; l < w.lstm.size(); ++l) {
        const auto& L = w.lstm[l];
        const std::string s = std::to_string(l);
        add(p + ".lstm.weight_ih_l" + s, {L.w_ih.rows(), L.w_ih.cols()}, L.w_ih.data(), L.w_ih.size());
        add(p + ".lstm.weight_hh_l" + s, {L.w_hh.rows(), L.w_hh.cols()}, L.w_hh.data(), L.w_hh.size());
        add(p + ".lstm.bias_ih_l" + s, {L.b_ih.size()}, L.b_ih.data(), L.b_ih.size());
        add(p + ".lstm.bias_hh_l" + s, {L.b_hh.size()}, L.b_hh.data(), L.b_hh.size());
    }
    add(p + ".fc.weight", {w.fc.weight.rows(), w.fc.weight.cols()}, w.fc.weight.data(), w.fc.weight.size());
    add(p + ".fc.bias", {w.fc.bias.size()}, w.fc.bias.data(), w.fc.bias.size());
    add(p + ".in_mean", {w.in_mean.size()}, w.in_mean.data(), w.in_mean.size());
    add(p + ".in_std", {w.in_std.size()}, w.in_std.data(), w.in_std.size());
    add(p + ".out_mean", {w.out_mean.size()}, w.out_mean.data(), w.out_mean.size());
    add(p + ".out_std", {w.out_std.size()}, w.out_std.data(), w.out_std.size());
}

// The safetensors bytes of `blobs` (all F32) with `metadata` as __metadata__.
std::string write_safetensors(const std::vector<Blob>& blobs, const json& metadata) {
    json h;
    h["__metadata__"] = metadata;
    size_t off = 0;
    for (const Blob& b : blobs) {
        h[b.name] = {{"dtype", "F32"}, {"shape", b.shape}, {"data_offsets", {off, off + 4 * b.count}}};
        off += 4 * b.count;
    }
    std::string header = h.dump();
    header.append((8 - (8 + header.size()) % 8) % 8, ' ');  // data starts 8-byte aligned
    std::string out;
    out.reserve(8 + header.size() + off);
    const uint64_t n = header.size();
    out.append(reinterpret_cast<const char*>(&n), 8);
    out += header;
    for (const Blob& b : blobs) out.append(reinterpret_cast<const char*>(b.data), 4 * b.count);
    return out;
}

// Streams kCheckFrames deterministic inputs (spread over each input's normalisation range)
// through both networks, fp32, as the estimator does: root fed the pose output.
void compute_check(const Model& m, std::vector<float>& x, std::vector<float>& pose, std::vector<float>& root) {
    LstmNetwork pn(m.pose), rn(m.root);
    const int in = pn.input_size(), pd = pn.output_size();
    x.resize(size_t(kCheckFrames * in));
    pose.resize(size_t(kCheckFrames * pd));
    root.resize(size_t(kCheckFrames * kRootDims));
    for (int t = 0; t < kCheckFrames; ++t) {
        for (int i = 0; i < in; ++i)
            x[size_t(t * in + i)] = m.pose.in_mean[i] + m.pose.in_std[i] * float(std::sin(0.7 * t + 1.3 * i));
        pn.step(&x[size_t(t * in)], &pose[size_t(t * pd)]);
        rn.step(&pose[size_t(t * pd)], &root[size_t(t * kRootDims)]);
    }
}

// Replays the reference frames a file carries (check.input -> check.pose_output, check.root_output),
// so a wrong export (layout, gate order, normalisation) fails at load, not on an avatar.
void replay_check(Reader& r, const std::string& file, const Model& m) {
    if (!r.has("check.input") && !r.has("check.pose_output") && !r.has("check.root_output")) return;
    if (!r.has("check.input")) fail(file, "tensor check.input", "present with the other check tensors", "missing");
    const auto* shape = r.shape_of("check.input");
    const int in = m.pose.input_size(), pd = m.pose.output_size();
    if (shape->size() != 2 || (*shape)[0] < 1 || (*shape)[0] > 10000 || (*shape)[1] != in)
        fail(file, "tensor check.input", "shape [T, " + std::to_string(in) + "] with 1 <= T <= 10000", shape_str(*shape));
    const int64_t T = (*shape)[0];
    std::vector<float> x(size_t(T * in)), py(size_t(T * pd)), ry(size_t(T * kRootDims));
    r.read("check.input", {T, in}, x.data());
    r.read("check.pose_output", {T, pd}, py.data());
    r.read("check.root_output", {T, kRootDims}, ry.data());
    LstmNetwork pn(m.pose), rn(m.root);
    std::vector<float> p(static_cast<size_t>(pd)), q(static_cast<size_t>(kRootDims));
    for (int64_t t = 0; t < T; ++t) {
        pn.step(&x[size_t(t * in)], p.data());
        rn.step(p.data(), q.data());
        auto cmp = [&](const char* name, const float* ours, const float* stored, int n) {
            for (int i = 0; i < n; ++i)
                if (std::abs(double(ours[i]) - stored[i]) > kCheckTolerance * std::max(1.0, std::abs(double(stored[i]))))
                    fail(file, std::string("tensor ") + name + " [" + std::to_string(t) + ", " + std::to_string(i) + "]",
                         std::to_string(stored[i]) + " (the output stored with the model)",
                         std::to_string(ours[i]) + " from its weights: the networks do not reproduce it "
                         "(wrong export, tensor layout or normalisation?)");
        };
        cmp("check.pose_output", p.data(), &py[size_t(t * pd)], pd);
        cmp("check.root_output", q.data(), &ry[size_t(t * kRootDims)], kRootDims);
    }
}

}  // namespace

Model parse_model(const std::string& bytes, const std::string& file) {
    Reader r(bytes, file);
    Model m;
    parse_description(r.description(), file, m);
    const int in = feature_dims(m.meta.feature_set);
    const int pd = pose_dims(m.meta.rotation, m.skeleton.size());
    read_net(r, file, "pose", in, pd, m.pose);
    read_net(r, file, "root", pd, kRootDims, m.root);
    r.check_all_used();
    replay_check(r, file, m);
    return m;
}

std::string serialize_model(const Model& m) {
    std::vector<Blob> blobs;
    add_net(blobs, "pose", m.pose);
    add_net(blobs, "root", m.root);
    std::vector<float> cx, cp, cr;
    try {
        compute_check(m, cx, cp, cr);
    } catch (const std::invalid_argument& e) {
        throw ModelError(std::string("model: networks: expected consistent shapes, found ") + e.what());
    }
    const int64_t in = m.pose.input_size(), pd = m.pose.output_size();
    blobs.push_back({"check.input", {kCheckFrames, in}, cx.data(), cx.size()});
    blobs.push_back({"check.pose_output", {kCheckFrames, pd}, cp.data(), cp.size()});
    blobs.push_back({"check.root_output", {kCheckFrames, kRootDims}, cr.data(), cr.size()});
    json meta;
    try {
        meta = {{"intentbody", describe(m).dump()}};
    } catch (const json::exception& e) {
        throw ModelError(std::string("model: provenance: expected a JSON object, found invalid JSON (") + e.what() + ")");
    }
    return write_safetensors(blobs, meta);
}

Model load_model(const std::string& path) {
    std::string bytes;
    try {
        bytes = read_file(path, "a safetensors model file");
    } catch (const std::runtime_error& e) {  // "PATH: cannot open (...)" -> the model error form
        std::string why = e.what();
        if (why.rfind(path + ": ", 0) == 0) why.erase(0, path.size() + 2);
        throw ModelError(path + ": file: expected a readable safetensors model, found " + why);
    }
    return parse_model(bytes, path);
}

void save_model(const std::string& path, const Model& m) {
    const std::string bytes = serialize_model(m);
    (void)parse_model(bytes, path);  // never write a file that would not load
    std::ofstream f(path_from_utf8(path), std::ios::binary | std::ios::trunc);
    if (!f) throw ModelError(path + ": file: expected a writable path, found it cannot be created");
    f.write(bytes.data(), std::streamsize(bytes.size()));
    if (!f) throw ModelError(path + ": file: expected to write " + std::to_string(bytes.size()) + " bytes, found a write error");
}

// --- adaptation ----------------------------------------------------------------------------------

namespace {

constexpr const char* kAdaptationKey = "intentbody_adaptation";

void fnv1a(uint64_t& h, const float* p, Eigen::Index n) {
    const auto* b = reinterpret_cast<const unsigned char*>(p);
    for (size_t i = 0; i < size_t(n) * sizeof(float); ++i) h = (h ^ b[i]) * 0x100000001b3ull;
}

void fingerprint_net(uint64_t& h, const NetworkWeights& w) {
    for (const LstmLayerWeights& L : w.lstm)
        for (const auto* m : {&L.w_ih, &L.w_hh}) fnv1a(h, m->data(), m->size());
    for (const Eigen::VectorXf* v : {&w.lstm.front().b_ih, &w.lstm.front().b_hh, &w.fc.bias, &w.in_mean, &w.in_std,
                                     &w.out_mean, &w.out_std})
        fnv1a(h, v->data(), v->size());
    fnv1a(h, w.fc.weight.data(), w.fc.weight.size());
}

void read_readout(Reader& r, const std::string& prefix, const LinearWeights& like, LinearWeights* out) {
    out->weight.resize(like.weight.rows(), like.weight.cols());
    out->bias.resize(like.bias.size());
    r.read(prefix + ".fc.weight", {like.weight.rows(), like.weight.cols()}, out->weight.data());
    r.read(prefix + ".fc.bias", {like.bias.size()}, out->bias.data());
}

}  // namespace

std::string model_fingerprint(const Model& m) {
    uint64_t h = 0xcbf29ce484222325ull;
    if (!m.pose.lstm.empty()) fingerprint_net(h, m.pose);
    if (!m.root.lstm.empty()) fingerprint_net(h, m.root);
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

AdaptationBase::AdaptationBase(const Model& base) : fingerprint(model_fingerprint(base)), weights(adapted_weights(base)) {}

Adaptation parse_adaptation(const std::string& bytes, const std::string& file, const AdaptationBase& base) {
    Reader r(bytes, file, kAdaptationKey);
    const json& d = r.description();
    if (!d.is_object()) fail(file, std::string("__metadata__.") + kAdaptationKey, "a JSON object", d.type_name());
    const int version = d.contains("format_version") && d["format_version"].is_number_integer() ? d["format_version"].get<int>() : 0;
    if (version != 1 && version != 2)
        fail(file, "format_version", "1 or 2", d.contains("format_version") ? d["format_version"].dump() : "none");
    if (!d.contains("base_fingerprint") || !d["base_fingerprint"].is_string())
        fail(file, "base_fingerprint", "the base model's fingerprint (16 hex digits)", "none");
    Adaptation a;
    a.base_fingerprint = d["base_fingerprint"].get<std::string>();
    if (a.base_fingerprint != base.fingerprint)
        fail(file, "base_fingerprint", base.fingerprint + " (the model it would adapt)",
             a.base_fingerprint + ": it was fit to another model; run `intentbody adapt` again for this one");
    a.about_json = d.contains("about") ? d["about"].dump() : "{}";
    AdaptedWeights& w = a.weights;
    w = base.weights;  // format 1: the base's input normalisation
    if (version >= 2) {
        const int64_t n = base.weights.pose_in_mean.size();
        r.read("pose.in_mean", {n}, w.pose_in_mean.data());
        r.read("pose.in_std", {n}, w.pose_in_std.data());
        for (int64_t i = 0; i < n; ++i)
            if (!(w.pose_in_std[i] > 0.f))
                fail(file, "tensor pose.in_std", "values > 0", std::to_string(w.pose_in_std[i]) + " at index " + std::to_string(i));
    }
    read_readout(r, "pose", base.weights.pose, &w.pose);
    read_readout(r, "root", base.weights.root, &w.root);
    r.check_all_used();
    return a;
}

Adaptation load_adaptation(const std::string& path, const AdaptationBase& base) {
    std::string bytes;
    try {
        bytes = read_file(path, "an adaptation file");
    } catch (const std::runtime_error& e) {
        std::string why = e.what();
        if (why.rfind(path + ": ", 0) == 0) why.erase(0, path.size() + 2);
        throw ModelError(path + ": file: expected a readable adaptation file, found " + why);
    }
    return parse_adaptation(bytes, path, base);
}

void apply_adaptation(const Adaptation& a, Model* base) { set_adapted_weights(a.weights, base); }

void save_adaptation(const std::string& path, const Adaptation& a) {
    json about;
    try {
        about = json::parse(a.about_json);
    } catch (const json::exception& e) {
        throw ModelError(path + ": about: expected a JSON object, found invalid JSON (" + e.what() + ")");
    }
    const json desc = {{"format_version", 2}, {"base_fingerprint", a.base_fingerprint}, {"about", about}};
    const AdaptedWeights& w = a.weights;
    const std::vector<Blob> blobs = {
        {"pose.in_mean", {w.pose_in_mean.size()}, w.pose_in_mean.data(), size_t(w.pose_in_mean.size())},
        {"pose.in_std", {w.pose_in_std.size()}, w.pose_in_std.data(), size_t(w.pose_in_std.size())},
        {"pose.fc.weight", {w.pose.weight.rows(), w.pose.weight.cols()}, w.pose.weight.data(), size_t(w.pose.weight.size())},
        {"pose.fc.bias", {w.pose.bias.size()}, w.pose.bias.data(), size_t(w.pose.bias.size())},
        {"root.fc.weight", {w.root.weight.rows(), w.root.weight.cols()}, w.root.weight.data(), size_t(w.root.weight.size())},
        {"root.fc.bias", {w.root.bias.size()}, w.root.bias.data(), size_t(w.root.bias.size())}};
    const std::string bytes = write_safetensors(blobs, {{kAdaptationKey, desc.dump()}});
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(path_from_utf8(tmp), std::ios::binary | std::ios::trunc);
        if (!f) throw ModelError(path + ": file: expected a writable path, found " + tmp + " cannot be created");
        f.write(bytes.data(), std::streamsize(bytes.size()));
        if (!f) throw ModelError(path + ": file: expected to write " + std::to_string(bytes.size()) + " bytes, found a write error");
    }
    std::error_code ec;
    std::filesystem::rename(path_from_utf8(tmp), path_from_utf8(path), ec);
    if (ec) throw ModelError(path + ": file: expected to replace it, found " + ec.message());
}

}  // namespace intentbody
