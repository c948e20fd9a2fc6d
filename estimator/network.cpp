#include "estimator/network.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "estimator/lstm_kernels.h"

namespace intentbody {
namespace {

using kernels::kBlock;
using kernels::kPanelUnits;

uint16_t to_bf16(float f) {  // round to nearest even; NaN stays NaN
    uint32_t u;
    std::memcpy(&u, &f, 4);
    if ((u & 0x7fffffffu) > 0x7f800000u) return uint16_t((u >> 16) | 0x40u);
    u += 0x7fffu + ((u >> 16) & 1u);
    return uint16_t(u >> 16);
}

[[noreturn]] void shape_error(const std::string& what, const std::string& expected, long long found) {
    throw std::invalid_argument(what + ": expected " + expected + ", found " + std::to_string(found));
}

}  // namespace

const char* storage_name(WeightStorage s) {
    switch (s) {
        case WeightStorage::kBFloat16: return "bf16";
        case WeightStorage::kInt8: return "int8";
        default: return "fp32";
    }
}

bool parse_storage(const std::string& name, WeightStorage* out) {
    for (WeightStorage s : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8})
        if (name == storage_name(s)) {
            *out = s;
            return true;
        }
    return false;
}

LstmNetwork::LstmNetwork(const NetworkWeights& nw, WeightStorage storage, KernelLevel kernels)
    : storage_(storage), kernels_(resolve_kernels(kernels)) {
    const kernels::KernelSet& ks = kernels::kernel_set(kernels_);
    step_ = storage == WeightStorage::kFloat32 ? ks.f32 : storage == WeightStorage::kBFloat16 ? ks.bf16 : ks.int8;
    readout_ = ks.readout;
    if (nw.lstm.empty()) throw std::invalid_argument("lstm: expected at least one layer, found 0");
    in_ = nw.input_size();
    int layer_in = in_;
    for (size_t l = 0; l < nw.lstm.size(); ++l) {
        const LstmLayerWeights& src = nw.lstm[l];
        const std::string name = "lstm layer " + std::to_string(l);
        const int H = src.hidden_size();
        if (H <= 0) shape_error(name + " hidden size", "> 0", H);
        if (src.w_ih.rows() != 4 * H) shape_error(name + " weight_ih rows", std::to_string(4 * H), src.w_ih.rows());
        if (src.w_ih.cols() != layer_in) shape_error(name + " weight_ih cols", std::to_string(layer_in), src.w_ih.cols());
        if (src.w_hh.rows() != 4 * H) shape_error(name + " weight_hh rows", std::to_string(4 * H), src.w_hh.rows());
        if (src.b_ih.size() != 4 * H) shape_error(name + " bias_ih size", std::to_string(4 * H), src.b_ih.size());
        if (src.b_hh.size() != 4 * H) shape_error(name + " bias_hh size", std::to_string(4 * H), src.b_hh.size());
        Layer L;
        L.in = layer_in;
        L.hidden = H;
        L.padded = (H + kPanelUnits - 1) / kPanelUnits * kPanelUnits;
        const int K = L.in + L.padded;
        // Paired int8 layout: the input part is padded to an even count (pairs of inputs).
        const bool paired = storage == WeightStorage::kInt8 && ks.paired_int8;
        const int in_even = paired ? (L.in + 1) / 2 * 2 : L.in;
        if (paired && (in_even > 2048 || L.padded > 2048))
            shape_error(name + " size for int8 storage", "at most 2048 inputs and hidden units", std::max(L.in, H));
        const int Kp = in_even + L.padded;  // packed columns
        const size_t n = size_t(L.padded) * 4 * size_t(Kp);
        if (storage == WeightStorage::kFloat32) {
            L.w32.reset(n);
            L.packed = L.w32.data();
        } else if (storage == WeightStorage::kBFloat16) {
            L.w16.reset(n);
            L.packed = L.w16.data();
        } else {
            L.w8.reset(n);
            L.packed = L.w8.data();
        }
        L.bias.reset(4 * size_t(L.padded));
        if (storage == WeightStorage::kInt8) L.scale.reset(4 * size_t(L.padded));
        const int units = ks.panel_units, rows = 4 * units;  // per panel
        for (int p = 0; p < L.padded / units; ++p) {
            for (int h = 0; h < units / kBlock; ++h)
                for (int g = 0; g < 4; ++g)
                    for (int lane = 0; lane < kBlock; ++lane) {
                        const int unit = p * units + h * kBlock + lane;
                        if (unit >= H) continue;
                        const int row = g * H + unit;
                        const int slot = (h * 4 + g) * kBlock + lane;
                        L.bias[p * rows + slot] = src.b_ih[row] + src.b_hh[row];
                        float inv = 0.f;
                        if (storage == WeightStorage::kInt8) {
                            const float amax = std::max(src.w_ih.row(row).cwiseAbs().maxCoeff(),
                                                        src.w_hh.row(row).cwiseAbs().maxCoeff());
                            L.scale[p * rows + slot] = amax / 127.f;
                            inv = amax > 0.f ? 127.f / amax : 0.f;
                        }
                        for (int k = 0; k < L.in + H; ++k) {
                            const float v = k < L.in ? src.w_ih(row, k) : src.w_hh(row, k - L.in);
                            const int kp = k < L.in ? k : k - L.in + in_even;  // packed column
                            const size_t at = paired ? (size_t(p) * size_t(Kp) + size_t(kp & ~1)) * size_t(rows) +
                                                           size_t(slot) * 2 + size_t(kp & 1)
                                                     : (size_t(p) * size_t(Kp) + size_t(kp)) * size_t(rows) + size_t(slot);
                            if (storage == WeightStorage::kFloat32) L.w32[at] = v;
                            else if (storage == WeightStorage::kBFloat16) L.w16[at] = to_bf16(v);
                            else L.w8[at] = int8_t(std::lround(std::clamp(v * inv, -127.f, 127.f)));
                        }
                    }
        }
        L.xh.reset(size_t(K));
        L.in_even = in_even;
        if (paired) L.xq.reset(size_t(Kp));
        L.c.reset(size_t(L.padded));
        L.h_new.reset(size_t(L.padded));
        layers_.push_back(std::move(L));
        layer_in = H;
    }
    hidden_ = nw.lstm.back().hidden_size();
    out_ = nw.output_size();
    if (nw.fc.weight.rows() != out_) shape_error("fc.weight rows", std::to_string(out_), nw.fc.weight.rows());
    if (nw.fc.weight.cols() != hidden_) shape_error("fc.weight cols", std::to_string(hidden_), nw.fc.weight.cols());
    if (nw.out_mean.size() != out_) shape_error("out_mean size", std::to_string(out_), nw.out_mean.size());
    if (nw.out_std.size() != out_) shape_error("out_std size", std::to_string(out_), nw.out_std.size());
    set_input_normalisation(nw.in_mean, nw.in_std);
    out_mean_ = nw.out_mean;
    out_std_ = nw.out_std;
    fc_w_ = nw.fc.weight;
    fc_b_ = nw.fc.bias;
}

void LstmNetwork::check_readout(const LinearWeights& fc) const {
    if (fc.weight.rows() != out_ || fc.weight.cols() != hidden_ || fc.bias.size() != out_)
        throw std::invalid_argument("readout: expected [" + std::to_string(out_) + ", " + std::to_string(hidden_) +
                                    "] weights and " + std::to_string(out_) + " biases, found [" +
                                    std::to_string(fc.weight.rows()) + ", " + std::to_string(fc.weight.cols()) + "] and " +
                                    std::to_string(fc.bias.size()));
    if (!fc.weight.allFinite() || !fc.bias.allFinite()) throw std::invalid_argument("readout: expected finite values");
}

void LstmNetwork::check_input_normalisation(const Eigen::VectorXf& in_mean, const Eigen::VectorXf& in_std) const {
    if (in_mean.size() != in_) shape_error("in_mean size", std::to_string(in_), in_mean.size());
    if (in_std.size() != in_) shape_error("in_std size", std::to_string(in_), in_std.size());
    if (!in_mean.allFinite()) throw std::invalid_argument("in_mean: expected finite values");
    for (int i = 0; i < in_; ++i)
        if (!(in_std[i] > 0.f) || !std::isfinite(in_std[i]))
            throw std::invalid_argument("in_std[" + std::to_string(i) + "]: expected > 0");
}

void LstmNetwork::set_input_normalisation(const Eigen::VectorXf& in_mean, const Eigen::VectorXf& in_std) {
    check_input_normalisation(in_mean, in_std);
    in_mean_ = in_mean;
    in_inv_std_ = in_std.cwiseInverse();
}

void LstmNetwork::set_readout(const LinearWeights& fc) {
    check_readout(fc);
    fc_w_ = fc.weight;
    fc_b_ = fc.bias;
}

LstmNetwork::~LstmNetwork() = default;
LstmNetwork::LstmNetwork(LstmNetwork&&) noexcept = default;
LstmNetwork& LstmNetwork::operator=(LstmNetwork&&) noexcept = default;

size_t LstmNetwork::weight_bytes() const {
    size_t b = size_t(fc_w_.size() + fc_b_.size()) * sizeof(float);
    for (const Layer& L : layers_)
        b += size_t(L.w32.size()) * sizeof(float) + size_t(L.w16.size()) * sizeof(uint16_t) + size_t(L.w8.size()) +
             size_t(L.bias.size() + L.scale.size()) * sizeof(float);
    return b;
}

size_t LstmNetwork::memory_bytes() const {
    size_t b = sizeof(*this) + size_t(in_mean_.size() + in_inv_std_.size() + out_mean_.size() + out_std_.size() +
                                      fc_w_.size() + fc_b_.size()) * sizeof(float);
    for (const Layer& L : layers_)
        b += sizeof(Layer) + size_t(L.w32.size() + L.bias.size() + L.scale.size() + L.xh.size() + L.c.size() +
                                    L.h_new.size()) * sizeof(float) +
             size_t(L.w16.size()) * sizeof(uint16_t) + size_t(L.w8.size()) + size_t(L.xq.size()) * sizeof(int16_t);
    return b;
}

void LstmNetwork::reset() {
    for (Layer& L : layers_) {
        L.xh.set_zero();
        L.c.set_zero();
        L.h_new.set_zero();
    }
}

void LstmNetwork::step(const float* in, float* out) {
    float* x0 = layers_.front().xh.data();
    for (int i = 0; i < in_; ++i) {
        const float v = (in[i] - in_mean_[i]) * in_inv_std_[i];
        x0[i] = std::isfinite(v) ? v : 0.f;  // a bad input must not poison the recurrent state
    }
    for (size_t l = 0; l < layers_.size(); ++l) {
        Layer& L = layers_[l];
        step_({L.packed, L.scale.data(), L.bias.data(), L.xh.data(), L.in, L.in_even, L.padded, L.xq.data(), L.c.data(),
               L.h_new.data()});
        std::memcpy(L.xh.data() + L.in, L.h_new.data(), sizeof(float) * size_t(L.padded));
        if (l + 1 < layers_.size()) std::memcpy(layers_[l + 1].xh.data(), L.h_new.data(), sizeof(float) * size_t(L.hidden));
    }
    const Layer& last = layers_.back();
    readout_(fc_w_.data(), last.h_new.data(), out_, hidden_, out);
    Eigen::Map<Eigen::VectorXf> y(out, out_);
    y = (y + fc_b_).cwiseProduct(out_std_) + out_mean_;
}

}  // namespace intentbody
