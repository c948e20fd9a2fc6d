#include "training/random_model.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "estimator/features.h"
#include "estimator/network.h"
#include "estimator/pose_codec.h"

namespace intentbody {

Model random_model(int hidden, uint32_t seed, int layers, RotationRep rep, const std::string& feature_set) {
    std::mt19937 rng(seed);
    auto net = [&](int in, int out) {
        const float k = 1.f / std::sqrt(float(hidden));
        std::uniform_real_distribution<float> u(-k, k);
        auto fill = [&](auto& m) {
            for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
        };
        NetworkWeights w = sized_network(in, hidden, layers, out);
        for (LstmLayerWeights& L : w.lstm) fill(L.w_ih), fill(L.w_hh), fill(L.b_ih), fill(L.b_hh);
        fill(w.fc.weight), fill(w.fc.bias);
        w.in_mean.setZero();
        w.in_std.setOnes();
        w.out_mean.setZero();
        w.out_std.setOnes();
        return w;
    };
    Model m;
    m.meta.rotation = rep;
    m.meta.feature_set = feature_set;
    m.meta.provenance_json = "{\"source\":\"random_model\",\"hidden\":" + std::to_string(hidden) +
                             ",\"seed\":" + std::to_string(seed) + "}";
    m.skeleton = default_skeleton();
    const int pd = pose_dims(rep, m.skeleton.size());
    const int fd = feature_dims(feature_set);
    if (fd < 0) throw std::invalid_argument("random_model: unknown feature set " + feature_set);
    m.pose = net(fd, pd);
    m.root = net(pd, kRootDims);
    m.root.out_mean[1] = 0.95f;  // Hips height of the default avatar, so the body stands on the floor
    return m;
}

}  // namespace intentbody
