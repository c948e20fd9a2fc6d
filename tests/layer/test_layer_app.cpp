// The layer in a real app through the real loader: found as an implicit layer, invisible to the
// app, recording what the mock's script says, clean under the core validation layer, and gone
// when disabled by its environment variable.
#include <gtest/gtest.h>

#include <cmath>

#include "app_harness.h"
#include "inference/recording.h"

using namespace testing_support;
using intentbody::Recording;
using intentbody::TrackingSample;

namespace {

constexpr int kFrames = 300;

// The tracking script: 6 s at 90 Hz; the left hand loses tracking from 1.0 s to 1.5 s.
Recording make_script() {
    Recording rec;
    rec.comments = {"source=test_layer_app script"};
    for (int i = 0; i <= 540; ++i) {
        const double t = i / 90.0;
        const float a = float(t);
        TrackingSample s;
        s.t = t;
        s.head.position = {0.1f * std::sin(a), 1.2f + 0.02f * std::sin(2 * a), -0.05f * std::cos(a)};
        s.head.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f * std::sin(0.8f * a), Eigen::Vector3f::UnitY()) *
                                                Eigen::AngleAxisf(0.2f * std::sin(1.1f * a), Eigen::Vector3f::UnitX()));
        s.left.position = {-0.3f + 0.1f * std::cos(2 * a), 0.9f + 0.15f * std::sin(2 * a), -0.35f};
        s.left.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f * std::sin(a), Eigen::Vector3f::UnitZ()));
        s.right.position = {0.3f + 0.1f * std::sin(3 * a), 1.0f, -0.3f - 0.1f * std::cos(a)};
        s.right.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.7f * std::cos(a), Eigen::Vector3f::UnitX()));
        s.flags = (t >= 1.0 && t < 1.5) ? (intentbody::kHeadValid | intentbody::kRightValid) : intentbody::kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

// Script value at `t` the way any runtime would interpolate it (lerp + slerp, flags ANDed).
TrackingSample script_at(const Recording& rec, double t) {
    const auto& v = rec.samples;
    size_t i = 0;
    while (i + 1 < v.size() && v[i + 1].t <= t) ++i;
    if (i + 1 >= v.size()) return v.back();
    const auto& a = v[i];
    const auto& b = v[i + 1];
    const float w = float((t - a.t) / (b.t - a.t));
    TrackingSample s;
    s.t = t;
    s.flags = a.flags & b.flags;
    auto mix = [w](const intentbody::Pose& p, const intentbody::Pose& q) {
        intentbody::Pose r;
        r.position = p.position + w * (q.position - p.position);
        r.orientation = p.orientation.slerp(w, q.orientation);
        return r;
    };
    s.head = mix(a.head, b.head);
    s.left = mix(a.left, b.left);
    s.right = mix(a.right, b.right);
    return s;
}

double angle_deg(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
    return a.angularDistance(b) * 180.0 / M_PI;
}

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
    const long long origin = recording_origin_ns(rec);
    ASSERT_GT(origin, 0) << "recording lacks the xr_time_origin_ns comment";
    const long long script_zero = times.front();  // the mock's t = 0: the first xrWaitFrame's display time
    double max_mm = 0, max_deg = 0;
    int invalid_left = 0;
    TrackingSample last_left_good;
    size_t k_time = 0;
    for (const TrackingSample& s : rec.samples) {
        // The exact display time of this sample: the app frame time nearest to the CSV's (µs) value.
        const double approx = double(origin) + s.t * 1e9;
        while (k_time + 1 < times.size() && std::abs(double(times[k_time + 1]) - approx) < std::abs(double(times[k_time]) - approx))
            ++k_time;
        ASSERT_LT(std::abs(double(times[k_time]) - approx), 2e3) << "a sample at a time the app never displayed";
        const double t = double(times[k_time] - script_zero) * 1e-9;
        const TrackingSample e = script_at(*script_, t);
        EXPECT_EQ(s.flags, e.flags) << "at t=" << t;
        const intentbody::Pose* got[3] = {&s.head, &s.left, &s.right};
        const intentbody::Pose* want[3] = {&e.head, &e.left, &e.right};
        for (int k = 0; k < 3; ++k) {
            if (!(e.flags & (1u << k))) continue;
            const double mm = 1000.0 * (got[k]->position - want[k]->position).norm();
            if (mm > 1.0) ADD_FAILURE() << "part " << k << " at t=" << t << ": " << mm << " mm off";
            max_mm = std::max(max_mm, mm);
            max_deg = std::max(max_deg, angle_deg(got[k]->orientation, want[k]->orientation));
        }
        if (!(s.flags & intentbody::kLeftValid)) {
            ++invalid_left;  // untracked: the last good pose is kept, never NaN
            EXPECT_TRUE((s.left.position - last_left_good.left.position).norm() < 1e-6f) << "at t=" << t;
        } else {
            last_left_good = s;
        }
    }
    std::printf("recording vs script over %zu samples: max %.4f mm, %.5f deg; %d samples with the left hand untracked\n",
                rec.samples.size(), max_mm, max_deg, invalid_left);
    EXPECT_LE(max_mm, 1.0);
    EXPECT_LE(max_deg, 0.1);
    EXPECT_GT(invalid_left, 30);  // 0.5 s at 90 Hz, minus the edges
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
    EXPECT_NE(r.process.err.find("key \"mode\" must be the string \"seated-intent\" or \"standing-direct\""), std::string::npos);
    EXPECT_NE(r.process.err.find("unknown key \"colour\""), std::string::npos);
    EXPECT_FALSE(exists(r.recording));
}

}  // namespace
