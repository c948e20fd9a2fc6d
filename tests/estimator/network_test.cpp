#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "estimator/estimator.h"
#include "estimator/network.h"
#include "training/random_model.h"
#include "support/lstm_reference.h"

using namespace intentbody;

namespace {

// max |a - b| / max(|b|, 1) over a streamed run: `storage` on the kernels of `level` vs the
// double reference run on `ref_weights` (the weights as that storage should hold them).
double stream_error_vs(const NetworkWeights& w, WeightStorage storage, const NetworkWeights& ref_weights, int frames,
                       uint32_t seed, KernelLevel level) {
    LstmNetwork net(w, storage, level);
    EXPECT_EQ(net.kernels(), level);
    test::ReferenceNetwork ref(ref_weights);
    std::mt19937 rng(seed);
    std::normal_distribution<float> n;
    std::vector<float> in(size_t(net.input_size())), out(size_t(net.output_size()));
    double worst = 0;
    for (int t = 0; t < frames; ++t) {
        for (float& v : in) v = 2.f * n(rng);
        net.step(in.data(), out.data());
        const Eigen::VectorXd r = ref.step(Eigen::Map<Eigen::VectorXf>(in.data(), net.input_size()).cast<double>());
        for (int i = 0; i < net.output_size(); ++i)
            worst = std::max(worst, std::abs(out[size_t(i)] - r[i]) / std::max(1.0, std::abs(r[i])));
    }
    return worst;
}

// The same against the weights themselves: C++ step vs the double reference.
double stream_error(const NetworkWeights& w, WeightStorage storage, int frames, uint32_t seed, KernelLevel level) {
    return stream_error_vs(w, storage, w, frames, seed, level);
}

// bfloat16 = the top 16 bits of a float, rounded to the nearer of its two neighbours (ties to
// an even last bit). Written from that definition, not from the library's bit trick.
float bf16_nearest(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    const uint32_t down = u & 0xffff0000u, up = down + 0x10000u;
    float fd, fu;
    std::memcpy(&fd, &down, 4);
    std::memcpy(&fu, &up, 4);
    const double dd = std::abs(double(f) - double(fd)), du = std::abs(double(fu) - double(f));
    if (dd < du) return fd;
    if (du < dd) return fu;
    return ((down >> 16) & 1u) ? fu : fd;
}

// int8 weights: per gate row of [W_ih | W_hh], scale = max |w| / 127, w ~ round(w / scale) * scale.
NetworkWeights rounded_weights(const NetworkWeights& w, WeightStorage storage) {
    NetworkWeights r = w;
    for (LstmLayerWeights& L : r.lstm) {
        for (Eigen::Index row = 0; row < L.w_ih.rows(); ++row) {
            if (storage == WeightStorage::kBFloat16) {
                for (Eigen::Index k = 0; k < L.w_ih.cols(); ++k) L.w_ih(row, k) = bf16_nearest(L.w_ih(row, k));
                for (Eigen::Index k = 0; k < L.w_hh.cols(); ++k) L.w_hh(row, k) = bf16_nearest(L.w_hh(row, k));
            } else {
                const float amax = std::max(L.w_ih.row(row).cwiseAbs().maxCoeff(), L.w_hh.row(row).cwiseAbs().maxCoeff());
                const float scale = amax / 127.f;
                auto q = [&](float v) { return scale > 0.f ? float(std::round(double(v) / double(scale))) * scale : 0.f; };
                for (Eigen::Index k = 0; k < L.w_ih.cols(); ++k) L.w_ih(row, k) = q(L.w_ih(row, k));
                for (Eigen::Index k = 0; k < L.w_hh.cols(); ++k) L.w_hh(row, k) = q(L.w_hh(row, k));
            }
        }
    }
    return r;
}

}  // namespace

// The reduced storages are exactly their rounding of the weights, no more: run against the
// reference on the rounded weights, the error is float arithmetic only (int8 on VNNI CPUs also
// rounds the activations to 14 bits), far below the error of the rounding itself.
TEST(LstmNetwork, ReducedStoragesRoundTheWeightsAsSpecified) {
    const Model m = random_model(64, 21);
    const NetworkWeights bf16 = rounded_weights(m.pose, WeightStorage::kBFloat16);
    const NetworkWeights int8 = rounded_weights(m.pose, WeightStorage::kInt8);
    for (KernelLevel k : supported_kernel_levels()) {
        SCOPED_TRACE(kernel_name(k));
        const double bf16_exact = stream_error_vs(m.pose, WeightStorage::kBFloat16, bf16, 60, 22, k);
        const double bf16_vs_fp32 = stream_error(m.pose, WeightStorage::kBFloat16, 60, 22, k);
        const double int8_exact = stream_error_vs(m.pose, WeightStorage::kInt8, int8, 60, 23, k);
        const double int8_vs_fp32 = stream_error(m.pose, WeightStorage::kInt8, 60, 23, k);
        std::printf("%s kernels: bf16 %.3g vs its rounding, %.3g vs fp32; int8 %.3g vs its rounding, %.3g vs fp32\n",
                    kernel_name(k), bf16_exact, bf16_vs_fp32, int8_exact, int8_vs_fp32);
        EXPECT_LT(bf16_exact, 1e-4);
        EXPECT_LT(bf16_exact, 0.1 * bf16_vs_fp32);
        EXPECT_LT(int8_exact, 1e-3);
        EXPECT_LT(int8_exact, 0.2 * int8_vs_fp32);
    }
}

TEST(LstmNetwork, MatchesReferenceForOddSizesAndStackedLayers) {
    for (int H : {1, 16, 37, 64, 100}) {
        for (int layers : {1, 2}) {
            Model m = random_model(H, uint32_t(H * 10 + layers), layers);
            m.pose.in_mean.setConstant(0.3f);
            m.pose.in_std.setConstant(1.7f);
            m.pose.out_mean.setConstant(-0.2f);
            m.pose.out_std.setConstant(0.5f);
            for (KernelLevel k : supported_kernel_levels()) {
                EXPECT_LT(stream_error(m.pose, WeightStorage::kFloat32, 60, 7, k), 1e-5)
                    << "H=" << H << " layers=" << layers << " " << kernel_name(k);
                EXPECT_LT(stream_error(m.root, WeightStorage::kFloat32, 60, 8, k), 1e-5)
                    << "H=" << H << " layers=" << layers << " " << kernel_name(k);
            }
        }
    }
}

TEST(LstmNetwork, BFloat16StorageIsCloseAndHalfTheBytes) {
    const Model m = random_model(256, 3);
    for (KernelLevel k : supported_kernel_levels()) {
        const double err = stream_error(m.pose, WeightStorage::kBFloat16, 100, 9, k);
        EXPECT_LT(err, 2e-2) << kernel_name(k);  // 8-bit mantissa weights
        EXPECT_GT(err, 1e-6) << kernel_name(k);  // and really rounded
    }
    const LstmNetwork a(m.pose, WeightStorage::kFloat32), b(m.pose, WeightStorage::kBFloat16);
    EXPECT_LT(double(b.weight_bytes()), 0.6 * double(a.weight_bytes()));
}

TEST(LstmNetwork, Int8StorageIsCloseAndAQuarterOfTheBytes) {
    const Model m = random_model(256, 4);
    for (KernelLevel k : supported_kernel_levels()) {
        const double err = stream_error(m.pose, WeightStorage::kInt8, 100, 10, k);
        EXPECT_LT(err, 5e-2) << kernel_name(k);
        EXPECT_GT(err, 1e-5) << kernel_name(k);
    }
    const LstmNetwork a(m.pose, WeightStorage::kFloat32), b(m.pose, WeightStorage::kInt8);
    EXPECT_LT(double(b.weight_bytes()), 0.35 * double(a.weight_bytes()));
    WeightStorage s;
    EXPECT_TRUE(parse_storage("int8", &s));
    EXPECT_EQ(s, WeightStorage::kInt8);
    EXPECT_FALSE(parse_storage("fp16", &s));
}

TEST(LstmNetwork, ResetRestoresInitialState) {
    const Model m = random_model(40, 11);
    LstmNetwork net(m.pose);
    std::vector<float> in(30, 0.5f), first(75), again(75), other(75);
    net.step(in.data(), first.data());
    net.step(in.data(), other.data());
    EXPECT_NE(first, other);  // the state matters
    net.reset();
    net.step(in.data(), again.data());
    EXPECT_EQ(first, again);
}

TEST(LstmNetwork, NonFiniteInputDoesNotPoisonState) {
    const Model m = random_model(32, 12);
    LstmNetwork net(m.pose);
    std::vector<float> in(30, 0.1f), out(75);
    in[3] = NAN;
    in[4] = INFINITY;
    for (int k = 0; k < 3; ++k) {
        net.step(in.data(), out.data());
        for (float v : out) ASSERT_TRUE(std::isfinite(v));
    }
}

TEST(LstmNetwork, RejectsInconsistentShapes) {
    Model m = random_model(20, 13);
    NetworkWeights w = m.pose;
    w.lstm[0].w_hh.resize(80, 19);
    EXPECT_THROW(LstmNetwork{w}, std::invalid_argument);
    w = m.pose;
    w.fc.weight.resize(75, 21);
    EXPECT_THROW(LstmNetwork{w}, std::invalid_argument);
    w = m.pose;
    w.in_std[2] = 0.f;
    EXPECT_THROW(LstmNetwork{w}, std::invalid_argument);
    w = m.pose;
    w.lstm.clear();
    EXPECT_THROW(LstmNetwork{w}, std::invalid_argument);
}

// The kernels are picked from the CPU at run time and never above what it runs; the environment
// variable forces a lower level, and a value it does not know is an error naming it.
TEST(LstmNetwork, KernelLevelIsTheCpusOrALowerOneAskedFor) {
    const std::vector<KernelLevel> levels = supported_kernel_levels();
    std::printf("this CPU runs the %s kernels; tested here:", kernel_name(cpu_kernel_level()));
    for (KernelLevel k : levels) std::printf(" %s", kernel_name(k));
    std::printf("\n");
    ASSERT_FALSE(levels.empty());
    EXPECT_EQ(levels.front(), KernelLevel::kGeneric);
    EXPECT_EQ(levels.back(), cpu_kernel_level());
    const Model m = random_model(16, 14);
    ASSERT_EQ(unsetenv("INTENTBODY_KERNELS"), 0);
    EXPECT_EQ(LstmNetwork(m.pose).kernels(), cpu_kernel_level());
    EXPECT_EQ(LstmNetwork(m.pose, WeightStorage::kFloat32, KernelLevel::kAvx512Vnni).kernels(), cpu_kernel_level());
    EXPECT_EQ(LstmNetwork(m.pose, WeightStorage::kFloat32, KernelLevel::kGeneric).kernels(), KernelLevel::kGeneric);

    ASSERT_EQ(setenv("INTENTBODY_KERNELS", "generic", 1), 0);
    EXPECT_EQ(LstmNetwork(m.pose).kernels(), KernelLevel::kGeneric);
    ASSERT_EQ(setenv("INTENTBODY_KERNELS", "avx512-vnni", 1), 0);
    EXPECT_EQ(LstmNetwork(m.pose).kernels(), cpu_kernel_level());  // never above the CPU's
    ASSERT_EQ(setenv("INTENTBODY_KERNELS", "sse9", 1), 0);
    try {
        LstmNetwork net(m.pose);
        ADD_FAILURE() << "INTENTBODY_KERNELS=sse9 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("INTENTBODY_KERNELS"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("avx2"), std::string::npos) << e.what();
    }
    ASSERT_EQ(unsetenv("INTENTBODY_KERNELS"), 0);
    KernelLevel k;
    EXPECT_TRUE(parse_kernel("avx512-vnni", &k));
    EXPECT_EQ(k, KernelLevel::kAvx512Vnni);
    EXPECT_FALSE(parse_kernel("AVX2", &k));
}

// Every level computes the same step: fp32 on each level's kernels within float rounding of the
// generic one's, frame after frame (bf16 and int8 are checked against their roundings above).
TEST(LstmNetwork, EveryKernelLevelGivesTheGenericResult) {
    const Model m = random_model(100, 15, 2);
    LstmNetwork ref(m.pose, WeightStorage::kFloat32, KernelLevel::kGeneric);
    std::vector<LstmNetwork> nets;
    for (KernelLevel k : supported_kernel_levels()) nets.emplace_back(m.pose, WeightStorage::kFloat32, k);
    std::mt19937 rng(16);
    std::normal_distribution<float> n;
    std::vector<float> in(30), want(75), got(75);
    for (int t = 0; t < 50; ++t) {
        for (float& v : in) v = 2.f * n(rng);
        ref.step(in.data(), want.data());
        for (LstmNetwork& net : nets) {
            net.step(in.data(), got.data());
            for (size_t i = 0; i < want.size(); ++i)
                ASSERT_NEAR(got[i], want[i], 1e-5 * std::max(1.f, std::abs(want[i])))
                    << kernel_name(net.kernels()) << " frame " << t << " output " << i;
        }
    }
}
