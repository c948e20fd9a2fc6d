// Parity with PyTorch: goldens written by tools/reference/make_golden.py (python3-torch).
#include <gtest/gtest.h>

#include "estimator/model_file.h"
#include "estimator/network.h"
#include "support/lstm_reference.h"

#include <cstdio>

using namespace intentbody;

namespace {

const std::string kRef = std::string(INTENTBODY_SOURCE_DIR) + "/tools/reference/";

// Streams the golden input through both networks (root fed with the pose output, as the
// golden was made) and returns the worst |ours - torch| / max(|torch|, 1).
double golden_error(const Model& m, const test::Golden& g) {
    LstmNetwork pose(m.pose), root(m.root);
    const auto& x = g.data("input");
    const auto& py = g.data("pose_output");
    const auto& ry = g.data("root_output");
    const int T = int(g.rows("input"));
    EXPECT_EQ(g.cols("input"), pose.input_size());
    EXPECT_EQ(g.cols("pose_output"), pose.output_size());
    std::vector<float> p(size_t(pose.output_size())), r(3);
    double worst = 0;
    for (int t = 0; t < T; ++t) {
        pose.step(x.data() + size_t(t) * size_t(pose.input_size()), p.data());
        root.step(p.data(), r.data());
        for (int i = 0; i < pose.output_size(); ++i) {
            const double ref = py[size_t(t) * p.size() + size_t(i)];
            worst = std::max(worst, std::abs(p[size_t(i)] - ref) / std::max(1.0, std::abs(ref)));
        }
        for (int i = 0; i < 3; ++i) {
            const double ref = ry[size_t(t) * 3 + size_t(i)];
            worst = std::max(worst, std::abs(r[size_t(i)] - ref) / std::max(1.0, std::abs(ref)));
        }
    }
    return worst;
}

}  // namespace

TEST(PyTorchParity, SmallStackedModelSavedByPyTorchLoadsAndMatches) {
    const Model m = load_model(kRef + "golden_h48_l2.safetensors");
    ASSERT_EQ(m.pose.lstm.size(), 2u);
    ASSERT_EQ(m.pose.hidden_size(), 48);
    // The seed-regenerated weights equal the ones PyTorch saved (checks the generator used below).
    const Model s = test::seeded_model(48, 2, 1);
    EXPECT_EQ(m.pose.lstm[1].w_hh, s.pose.lstm[1].w_hh);
    EXPECT_EQ(m.root.out_std, s.root.out_std);
    test::Golden g;
    ASSERT_TRUE(test::read_golden(kRef + "golden_h48_l2.golden.safetensors", &g));
    ASSERT_EQ(g.rows("input"), 200);
    const double err = golden_error(m, g);
    std::printf("max relative error vs PyTorch: %.3g\n", err);
    EXPECT_LT(err, 1e-5);
}

TEST(PyTorchParity, PublishedSizeH1000) {
    test::Golden g;
    ASSERT_TRUE(test::read_golden(kRef + "golden_h1000.golden.safetensors", &g));
    const Model m = test::seeded_model(1000, 1, 1);
    const double err = golden_error(m, g);
    std::printf("max relative error vs PyTorch: %.3g\n", err);
    EXPECT_LT(err, 1e-5);
}
