// The shipped models load and clearly beat the trivial mean-pose baseline (the same model with its
// networks' outputs fixed at the training mean) on a small built-in dataset they never saw.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "evaluation/eval.h"
#include "estimator/model_file.h"
#include "training/train_model.h"

namespace intentbody {
namespace {

struct Case {
    const char* file;
    const char* mode;       // built-in dataset mode
    const char* meta_mode;  // expected metadata
    double max_ratio;       // model MPJPE / baseline MPJPE must stay below this
};

void check(const Case& c) {
    const std::string path = std::string(INTENTBODY_SOURCE_DIR) + "/models/" + c.file;
    ASSERT_TRUE(std::filesystem::exists(path)) << path << " is not in the tree";
    const Model model = load_model(path);
    EXPECT_EQ(model.meta.mode, c.meta_mode);
    EXPECT_NE(model.meta.provenance_json.find("\"command\""), std::string::npos);
    BuiltinDatasetOptions o;
    o.mode = c.mode;
    o.operators = {"C1", "H1"};
    o.seed = 4242;  // not a training seed
    const auto clips = make_builtin_dataset(o);
    ASSERT_FALSE(clips.empty());
    const EvalReport m = evaluate(model, clips), b = evaluate(mean_pose_model(model), clips);
    std::printf("%s on builtin:%s (C1, H1): MPJPE %.2f cm vs mean pose %.2f cm; MPJRE %.2f vs %.2f deg\n", c.file, c.mode,
                m.overall.mpjpe_cm, b.overall.mpjpe_cm, m.overall.mpjre_deg, b.overall.mpjre_deg);
    EXPECT_LT(m.overall.mpjpe_cm, c.max_ratio * b.overall.mpjpe_cm);
    EXPECT_LT(m.overall.mpjre_deg, b.overall.mpjre_deg);
}

TEST(ShippedModels, SeatedIntentBeatsTheMeanPose) { check({"seated-intent.safetensors", "seated", "seated-intent", 0.6}); }
TEST(ShippedModels, StandingDirectBeatsTheMeanPose) {
    check({"standing-direct.safetensors", "direct", "standing-direct", 0.6});
}

}  // namespace
}  // namespace intentbody
