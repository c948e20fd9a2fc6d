// The layer in a real app through the real loader: found as an implicit layer, invisible to the
// app, recording what the mock's script says, clean under the core validation layer, and gone
// when disabled by its environment variable.
#include <gtest/gtest.h>

#include <cmath>

#include "support/app_harness.h"
#include "estimator/recording.h"
#include "support/script_check.h"

using namespace testing_support;
using intentbody::Recording;
using intentbody::TrackingSample;

namespace {

constexpr int kFrames = 300;

class LayerApp : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        script_dir_ = new std::string(make_temp_dir("script"));
        script_ = new Recording(make_script());
        intentbody::write_recording(*script_dir_ + "/script.csv", *script_);
        const std::string mock = R"({"paced": false, "loop": false, "script": ")" + *script_dir_ + R"(/script.csv"})";
        const std::vector<std::string> args = {"--frames", std::to_string(kFrames), "--profiles", "simple"};
        AppRun without{false};
        without.mock_config = mock;
        without.args = args;
        AppRun with{true};
        with.mock_config = mock;
        with.args = args;
        without_ = new AppResult(run_app(without, "nolayer"));
        with_ = new AppResult(run_app(with, "layer"));
    }
    static void TearDownTestSuite() {
        delete without_;
        delete with_;
        delete script_;
        delete script_dir_;
    }
    static std::string* script_dir_;
    static Recording* script_;
    static AppResult *without_, *with_;
};
std::string* LayerApp::script_dir_ = nullptr;
Recording* LayerApp::script_ = nullptr;
AppResult* LayerApp::without_ = nullptr;
AppResult* LayerApp::with_ = nullptr;

TEST_F(LayerApp, BothRunsSucceedAndTheLayerIsLoadedImplicitly) {
    ASSERT_EQ(without_->process.exit_code, 0) << without_->process.err;
    ASSERT_EQ(with_->process.exit_code, 0) << with_->process.err;
    EXPECT_EQ(without_->process.err.find("[intentbody]"), std::string::npos) << "layer present in the baseline run";
    EXPECT_NE(with_->process.err.find("[intentbody] info: active in 'intentbody_test_app'"), std::string::npos)
        << with_->process.err;
    EXPECT_EQ(frame_times(with_->output).size(), size_t(kFrames));
}

TEST_F(LayerApp, AppSeesExactlyWhatTheRuntimeReports) {
    ASSERT_FALSE(without_->output.empty());
    // Action states, poses, events, enumerations: byte-identical apart from the layer's extensions.
    EXPECT_EQ(without_layer_extensions(with_->output), without_layer_extensions(without_->output));
    EXPECT_NE(without_->output.find("pose_active 1"), std::string::npos) << "the app's own poses must be active";
}

TEST_F(LayerApp, RecordingMatchesTheScript) {
    ASSERT_TRUE(exists(with_->recording)) << with_->process.err;
    const Recording rec = intentbody::read_recording(with_->recording);
    const auto times = frame_times(with_->output);
    ASSERT_FALSE(times.empty());
    ASSERT_GE(rec.samples.size(), size_t(kFrames));
    const Agreement a = compare_recording(rec, *script_, times, times.front());
    std::printf("recording vs script over %zu samples: max %.4f mm, %.5f deg; %d samples with the left hand untracked\n",
                a.samples, a.max_mm, a.max_deg, a.untracked_left);
    EXPECT_EQ(a.flag_mismatches, 0) << a.first_problem;
    EXPECT_EQ(a.off_frame, 0) << "samples at times the app never displayed";
    EXPECT_LE(a.max_mm, 1.0);
    EXPECT_LE(a.max_deg, 0.1);
    EXPECT_GT(a.untracked_left, 30);  // 0.5 s at 90 Hz, minus the edges
    EXPECT_EQ(a.last_good_broken, 0) << "untracked parts must keep the last good pose";
}

TEST(LayerAppValidation, CoreValidationStackedReportsNoError) {
    AppRun run;
    run.validation = true;
    run.args = {"--frames", "300", "--profiles", "simple,touch"};
    run.env = {{"XR_LOADER_DEBUG", "info"}};
    const AppResult r = run_app(run, "validation");
    ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
    // The loader's debug log goes to stdout.
    ASSERT_NE(r.process.out.find("succeeded loading layer XR_APILAYER_LUNARG_core_validation"), std::string::npos)
        << "core validation was not loaded:\n" << r.process.out;
    ASSERT_NE(r.process.out.find("succeeded loading layer XR_APILAYER_INTENTBODY_full_body"), std::string::npos);
    EXPECT_EQ(r.process.err.find("INTERNAL VALIDATION LAYER ERROR"), std::string::npos) << r.process.err;
    const int errors = count_lines_starting(r.process.out, "[VALID_ERROR");
    std::printf("core validation: %d [VALID_ERROR lines, %d [VALID_WARNING lines\n", errors,
                count_lines_starting(r.process.out, "[VALID_WARNING"));
    EXPECT_EQ(errors, 0) << r.process.out;
    EXPECT_TRUE(exists(r.recording));
}

TEST(LayerAppDisabled, DisableEnvironmentKeepsTheLayerOutOfTheChain) {
    AppRun run;
    run.disable_layer = true;
    run.args = {"--frames", "30"};
    run.env = {{"XR_LOADER_DEBUG", "info"}};
    const AppResult r = run_app(run, "disabled");
    ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
    EXPECT_NE(r.process.out.find("OpenXR-Loader"), std::string::npos) << "no loader debug output to check against";
    EXPECT_EQ(r.process.out.find("succeeded loading layer XR_APILAYER_INTENTBODY_full_body"), std::string::npos);
    EXPECT_EQ(r.process.err.find("[intentbody]"), std::string::npos);
    EXPECT_FALSE(exists(r.recording));
}

TEST(LayerAppConfig, BadConfigIsReportedAndTheAppRunsOn) {
    AppRun run;
    run.layer_config = R"({"record": 5, "mode": "flying", "colour": "blue"})";
    run.args = {"--frames", "20"};
    const AppResult r = run_app(run, "badconfig");
    ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
    EXPECT_NE(r.process.err.find("key \"record\" must be a string"), std::string::npos) << r.process.err;
    EXPECT_NE(r.process.err.find("key \"mode\" must be one of the strings \"auto\", \"seated-intent\", \"standing-direct\""), std::string::npos);
    EXPECT_NE(r.process.err.find("unknown key \"colour\""), std::string::npos);
    EXPECT_FALSE(exists(r.recording));
}

}  // namespace
