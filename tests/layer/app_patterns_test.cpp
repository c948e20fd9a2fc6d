// App patterns real apps use, each run through the loader with and without the layer: the app's
// own results must be identical, and the layer must still track head and hands.
#include <gtest/gtest.h>

#include "support/app_harness.h"
#include "estimator/recording.h"

using namespace testing_support;

namespace {

struct Pattern {
    const char* name;
    std::vector<std::string> args;
    std::string mock_extra;           // extra JSON members for the mock config
    double min_hand_fraction;         // of recorded samples with both hands valid
    std::vector<std::string> recordings = {"recording.csv"};
};

void PrintTo(const Pattern& p, std::ostream* os) { *os << p.name; }

class AppPattern : public ::testing::TestWithParam<Pattern> {};

TEST_P(AppPattern, AppResultsUnchangedAndBodyTracked) {
    const Pattern& p = GetParam();
    AppRun run;
    run.mock_config = "{\"paced\": false" + p.mock_extra + "}";
    run.args = p.args;
    run.args.insert(run.args.end(), {"--frames", "200"});
    run.with_layer = false;
    const AppResult without = run_app(run, std::string("pattern-") + p.name + "-without");
    run.with_layer = true;
    const AppResult with = run_app(run, std::string("pattern-") + p.name + "-with");
    ASSERT_EQ(without.process.exit_code, 0) << without.output << without.process.err;
    ASSERT_EQ(with.process.exit_code, 0) << with.output << with.process.err;
    ASSERT_NE(with.process.err.find("[intentbody] info: active in"), std::string::npos) << with.process.err;
    EXPECT_EQ(without_layer_extensions(with.output), without_layer_extensions(without.output));
    EXPECT_EQ(with.process.err.find("rejected"), std::string::npos) << "the mock rejected a call:\n" << with.process.err;
    for (const std::string& name : p.recordings) {
        const std::string path = with.dir + "/" + name;
        ASSERT_TRUE(exists(path)) << path << "\n" << with.process.err;
        const auto rec = intentbody::read_recording(path);
        ASSERT_GE(rec.samples.size(), 190u) << path;
        size_t head = 0, hands = 0;
        for (const auto& s : rec.samples) {
            head += (s.flags & intentbody::kHeadValid) != 0;
            hands += (s.flags & (intentbody::kLeftValid | intentbody::kRightValid)) ==
                     (intentbody::kLeftValid | intentbody::kRightValid);
        }
        const double n = double(rec.samples.size());
        std::printf("%s %s: %zu samples, head %.0f%%, both hands %.0f%%\n", p.name, name.c_str(), rec.samples.size(),
                    100.0 * head / n, 100.0 * hands / n);
        EXPECT_EQ(head, rec.samples.size());
        EXPECT_GE(hands / n, p.min_hand_fraction);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Patterns, AppPattern,
    ::testing::Values(
        Pattern{"no_actions", {"--profiles", "none"}, "", 0.6},  // the layer attaches its own set after 60 frames
        Pattern{"common_profile", {"--profiles", "touch"}, "", 0.99},
        Pattern{"uncommon_profile_only", {"--profiles", "hp"}, "", 0.99},
        Pattern{"suggests_twice", {"--profiles", "touch,simple", "--suggest-twice"}, "", 0.99},
        Pattern{"syncs_a_subset", {"--sync", "subset"}, "", 0.99},
        Pattern{"never_syncs", {"--sync", "never"}, "", 0.95},
        Pattern{"recreates_session", {"--sessions", "2"}, "", 0.99, {"recording.csv", "recording-2.csv"}},
        Pattern{"two_instances", {"--instances", "2"}, "", 0.99},
        Pattern{"fb_body_tracking_native", {"--extensions", "XR_FB_body_tracking"}, R"(, "extensions": ["XR_FB_body_tracking"])",
                0.99},
        Pattern{"poses_in_local_space", {"--space", "local"}, "", 0.99},
        Pattern{"no_stage_space", {"--space", "local"}, R"(, "has_stage": false)", 0.99}),
    [](const ::testing::TestParamInfo<Pattern>& info) { return std::string(info.param.name); });

}  // namespace
