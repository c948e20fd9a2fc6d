// Small random networks, chunks and states for the trainer's tests.
#pragma once
#include <gtest/gtest.h>

#include <cmath>

#include "training/train_lstm.h"
#include "training/train_rng.h"

namespace intentbody::train_test {

// Random raw inputs in [-1.5, 1.5], targets in [-1, 1] (valid axis-angle and 6-D pose entries),
// frame weights in [0.2, 1.5], and ~15% reset flags when asked.
inline SequenceChunk random_chunk(int in, int out, int T, int B, uint64_t seed, bool with_resets) {
    TrainRng rng(seed);
    SequenceChunk c;
    c.steps = T;
    c.batch = B;
    c.inputs.resize(in, T * B);
    c.targets.resize(out, T * B);
    for (int i = 0; i < c.inputs.size(); ++i) c.inputs.data()[i] = rng.uniform(-1.5f, 1.5f);
    for (int i = 0; i < c.targets.size(); ++i) c.targets.data()[i] = rng.uniform(-1.f, 1.f);
    c.reset.assign(T * B, 0);
    c.weight.resize(T * B);
    for (int i = 0; i < T * B; ++i) {
        c.weight[i] = rng.uniform(0.2f, 1.5f);
        if (with_resets && rng.uniform() < 0.15) c.reset[i] = 1;
    }
    return c;
}

inline StreamState random_state(const NetworkWeights& net, int B, uint64_t seed) {
    TrainRng rng(seed);
    StreamState s = zero_state(net, B);
    for (auto* v : {&s.h, &s.c})
        for (auto& m : *v)
            for (int i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-0.5f, 0.5f);
    return s;
}

inline NetworkWeights small_net(int in, int H, int layers, int out, uint64_t seed) {
    NetworkWeights net = init_network(in, H, layers, out, seed);
    // Non-trivial normalisation so its handling is part of the check.
    TrainRng rng(seed + 1);
    for (int i = 0; i < in; ++i) { net.in_mean[i] = rng.uniform(-0.3f, 0.3f); net.in_std[i] = rng.uniform(0.5f, 2.f); }
    for (int i = 0; i < out; ++i) { net.out_mean[i] = rng.uniform(-0.3f, 0.3f); net.out_std[i] = rng.uniform(0.5f, 2.f); }
    // Larger weights than the default init so the gates saturate a little and every term matters.
    for (auto& t : trainable_tensors(net))
        for (Eigen::Index i = 0; i < t.size; ++i) t.data[i] *= 2.5f;
    return net;
}

// The whole gradient `grad` of `loss()` (a function of `net`'s current parameters) checked along one
// random direction (from `seed`) against a central difference with step 1e-3, within `rel_tol` of
// the analytic value. `net` is restored afterwards.
template <class Loss>
void expect_directional_derivative(NetworkWeights& net, NetworkWeights& grad, uint64_t seed, Loss loss,
                                   double rel_tol) {
    const NetworkWeights base = net;
    NetworkWeights dir = zeros_like(net);
    TrainRng rng(seed);
    double g_dot_d = 0.0;
    auto d = trainable_tensors(dir), g = trainable_tensors(grad);
    for (size_t k = 0; k < d.size(); ++k)
        for (Eigen::Index i = 0; i < d[k].size; ++i) {
            d[k].data[i] = rng.uniform(-1.f, 1.f);
            g_dot_d += double(d[k].data[i]) * g[k].data[i];
        }
    auto along = [&](float eps) {
        net = base;
        auto p = trainable_tensors(net);
        for (size_t k = 0; k < p.size(); ++k)
            for (Eigen::Index i = 0; i < p[k].size; ++i) p[k].data[i] += eps * d[k].data[i];
        return loss();
    };
    const float eps = 1e-3f;
    const double fd = (along(eps) - along(-eps)) / (2.0 * eps);
    net = base;
    EXPECT_NEAR(fd, g_dot_d, rel_tol * std::abs(g_dot_d)) << "directional: analytic " << g_dot_d << ", numeric " << fd;
}

}  // namespace intentbody::train_test
