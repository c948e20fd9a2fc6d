// Shared by the inference tests: a plain double-precision LSTM reference, the seed-regenerable
// weights of tools/reference/make_golden.py, and a minimal reader for its golden files.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/model.h"
#include "estimator/skeleton.h"

namespace intentbody::test {

// Textbook nn.LSTM + Linear in double, straight from the PyTorch-layout weights.
class ReferenceNetwork {
public:
    explicit ReferenceNetwork(const NetworkWeights& w) : w_(w) { reset(); }
    void reset() {
        h_.assign(w_.lstm.size(), Eigen::VectorXd::Zero(w_.hidden_size()));
        c_ = h_;
    }
    Eigen::VectorXd step(const Eigen::VectorXd& in) {
        Eigen::VectorXd x = (in - w_.in_mean.cast<double>()).cwiseQuotient(w_.in_std.cast<double>());
        for (size_t l = 0; l < w_.lstm.size(); ++l) {
            const auto& L = w_.lstm[l];
            const int H = L.hidden_size();
            const Eigen::VectorXd g = L.w_ih.cast<double>() * x + L.w_hh.cast<double>() * h_[l] +
                                      L.b_ih.cast<double>() + L.b_hh.cast<double>();
            auto sig = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
            for (int u = 0; u < H; ++u) {
                const double i = sig(g[u]), f = sig(g[H + u]), gg = std::tanh(g[2 * H + u]), o = sig(g[3 * H + u]);
                c_[l][u] = f * c_[l][u] + i * gg;
                h_[l][u] = o * std::tanh(c_[l][u]);
            }
            x = h_[l];
        }
        const Eigen::VectorXd y = w_.fc.weight.cast<double>() * x + w_.fc.bias.cast<double>();
        return y.cwiseProduct(w_.out_std.cast<double>()) + w_.out_mean.cast<double>();
    }

private:
    const NetworkWeights& w_;
    std::vector<Eigen::VectorXd> h_, c_;
};

// make_golden.py's uniform(seed, stream, n): splitmix64, top 24 bits -> [-1, 1).
inline float seeded_uniform(uint64_t seed, uint64_t stream, uint64_t i) {
    uint64_t z = seed * 0x9E3779B97F4A7C15ull + (stream << 40) + i;
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return float(double(z >> 40) / double(1 << 23) - 1.0);
}

inline NetworkWeights seeded_network(int in, int hidden, int out, int layers, uint64_t seed, uint64_t stream0) {
    const float k = float(1.0 / std::sqrt(double(hidden)));
    uint64_t stream = stream0;
    auto fill = [&](float* d, Eigen::Index n, int kind) {  // kind: 0 weight, 1 in_mean, 2 out_mean, 3 std
        for (Eigen::Index i = 0; i < n; ++i) {
            const float u = seeded_uniform(seed, stream, uint64_t(i));
            d[i] = kind == 0 ? k * u : kind == 1 ? u : kind == 2 ? 0.1f * u : 1.f + 0.5f * u;
        }
        ++stream;
    };
    NetworkWeights w = sized_network(in, hidden, layers, out);
    for (LstmLayerWeights& L : w.lstm) {
        fill(L.w_ih.data(), L.w_ih.size(), 0);
        fill(L.w_hh.data(), L.w_hh.size(), 0);
        fill(L.b_ih.data(), L.b_ih.size(), 0);
        fill(L.b_hh.data(), L.b_hh.size(), 0);
    }
    fill(w.fc.weight.data(), w.fc.weight.size(), 0);
    fill(w.fc.bias.data(), w.fc.bias.size(), 0);
    fill(w.in_mean.data(), in, 1);
    fill(w.in_std.data(), in, 3);
    fill(w.out_mean.data(), out, 2);
    fill(w.out_std.data(), out, 3);
    return w;
}

// The model make_golden.py builds for (hidden, layers, seed): pose streams 0.., root streams 100..
inline Model seeded_model(int hidden, int layers, uint64_t seed) {
    Model m;
    m.skeleton = default_skeleton();
    m.pose = seeded_network(30, hidden, 75, layers, seed, 0);
    m.root = seeded_network(75, hidden, 3, layers, seed, 100);
    return m;
}

// A golden file: safetensors of F32 tensors [T, D], read without the model loader.
struct Golden {
    std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> tensors;
    const std::vector<float>& data(const std::string& n) const { return tensors.at(n).second; }
    int64_t rows(const std::string& n) const { return tensors.at(n).first.at(0); }
    int64_t cols(const std::string& n) const { return tensors.at(n).first.at(1); }
};

inline bool read_golden(const std::string& path, Golden* out) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string b = ss.str();
    uint64_t n;
    std::memcpy(&n, b.data(), 8);
    const auto h = nlohmann::json::parse(b.substr(8, n));
    for (auto it = h.begin(); it != h.end(); ++it) {
        if (it.key() == "__metadata__") continue;
        const auto off = it.value()["data_offsets"].get<std::vector<size_t>>();
        std::vector<float> v((off[1] - off[0]) / 4);
        std::memcpy(v.data(), b.data() + 8 + n + off[0], off[1] - off[0]);
        out->tensors[it.key()] = {it.value()["shape"].get<std::vector<int64_t>>(), std::move(v)};
    }
    return true;
}

}  // namespace intentbody::test
