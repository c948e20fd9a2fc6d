// Height calibration (motion/calibration.h) and `intentbody calibrate`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "motion/calibration.h"
#include "motion/motion_library.h"
#include "motion/operator_sim.h"
#include "estimator/skeleton.h"
#include "layer/config.h"
#include "support/process.h"

using namespace intentbody;
using namespace intentbody::layer;  // the layer's config reader (parse_config, load_config_file)
namespace ts = testing_support;

namespace {

constexpr double kRate = 72.0;

// The headset of a user `height_m` tall standing in the avatar's rest pose: the Head joint of
// default_skeleton().scaled_to_height(height_m), the HMD point hmd_offset() (scaled) in front of
// it, the head pitched by `pitch_rad` (+ = looking up) and swaying a few millimetres, 1 mm noise.
// `walk_in_s` seconds of walking towards the spot come first. Hands tracked at the sides.
Recording standing_recording(float height_m, double still_s, double walk_in_s = 1.0, float pitch_rad = 0.f,
                             unsigned seed = 1) {
    const Skeleton sk = default_skeleton().scaled_to_height(height_m);
    const float scale = height_m / default_skeleton().height();
    const Eigen::Vector3f head = rest_positions(sk)[kHead];
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.f, 0.001f);
    Recording rec;
    const int n = int((walk_in_s + still_s) * kRate);
    for (int i = 0; i < n; ++i) {
        const double t = i / kRate;
        TrackingSample s;
        s.t = t;
        const double walk = std::max(0.0, walk_in_s - t);  // seconds of walking left
        const float sway = 0.004f * float(std::sin(2 * M_PI * 0.3 * t));
        const Eigen::Quaternionf q(Eigen::AngleAxisf(pitch_rad + 0.02f * float(std::sin(2 * M_PI * 0.2 * t)),
                                                     Eigen::Vector3f::UnitX()));
        Eigen::Vector3f base = head + Eigen::Vector3f(sway, 0.f, float(1.3 * walk));
        base.y() += float(0.03 * std::abs(std::sin(2 * M_PI * 1.8 * walk)));  // bob while walking
        s.head.position = base + q * (hmd_offset() * scale) + Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
        s.head.orientation = q;
        s.left.position = base + Eigen::Vector3f(-0.2f, -0.7f, 0.f) * scale;
        s.right.position = base + Eigen::Vector3f(0.2f, -0.7f, 0.f) * scale;
        s.flags = kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

CalibrationFailure failure_of(const Recording& rec, std::string* message = nullptr) {
    try {
        calibrate_height(rec, "rec.csv");
    } catch (const CalibrationError& e) {
        if (message) *message = e.what();
        return e.failure();
    }
    ADD_FAILURE() << "calibration succeeded, expected an error";
    return CalibrationFailure::kNoSamples;
}

ts::ProcessResult run_cli(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {INTENTBODY_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    return ts::run_process(argv, {}, ts::make_temp_dir("cli-cwd"));
}

}  // namespace

class CalibrationHeights : public ::testing::TestWithParam<float> {};

TEST_P(CalibrationHeights, StandingUserMeasuredWithinOneCentimetre) {
    const float h = GetParam();
    const CalibrationResult r = calibrate_height(standing_recording(h, 3.0), "rec.csv");
    EXPECT_NEAR(r.user_height_m, h, 0.01);
    // The still window is after the walk-in (t >= 1 s) and spans 1.5 s.
    EXPECT_GE(r.window_start_s, 1.0);
    EXPECT_NEAR(r.window_end_s - r.window_start_s, 1.5, 0.02);
    EXPECT_LT(r.head_motion_rms_m, 0.01);
    EXPECT_LT(r.head_height_spread_m, 0.02);
    EXPECT_LT(r.tilt_deg, 3.0);
    // The headset sits at the scaled avatar's HMD point: (Head + hmd_offset) * h / 1.75 = h * 1.61 / 1.75.
    EXPECT_NEAR(r.hmd_height_m, h * 1.61 / 1.75, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Heights, CalibrationHeights, ::testing::Values(1.55f, 1.70f, 1.90f));

TEST(Calibration, EstimatorAvatarAtTheMeasuredHeightPutsItsHmdPointAtTheHeadset) {
    // The definition: the default avatar scaled to the result, in its rest pose, has its HMD point
    // (hmd_offset() scaled with the body, as body_fit.cpp places the head) at the measured height.
    const CalibrationResult r = calibrate_height(standing_recording(1.83f, 3.0), "rec.csv");
    const Skeleton sk = default_skeleton().scaled_to_height(float(r.user_height_m));
    const float scale = float(r.user_height_m) / default_skeleton().height();
    const float hmd_y = rest_positions(sk)[kHead].y() + hmd_offset().y() * scale;
    EXPECT_NEAR(hmd_y, r.hmd_height_m, 0.002);
}

TEST(Calibration, HeadPitchIsAllowedForByTheHmdOffset) {
    // Looking 20 degrees down lowers the headset ~3 cm (the HMD point is in front of the Head
    // joint); the height still comes out within 1 cm. Ignoring the orientation would give ~1.67 m.
    const CalibrationResult r = calibrate_height(standing_recording(1.70f, 3.0, 1.0, -0.35f), "rec.csv");
    EXPECT_NEAR(r.user_height_m, 1.70, 0.01);
    EXPECT_NEAR(r.tilt_deg, 20.0, 1.5);
    EXPECT_LT(r.hmd_height_m, 1.70 * 1.61 / 1.75 - 0.02);
}

TEST(Calibration, SimulatedOperatorStandingBeforeAMotion) {
    // The operator simulator (direct mode: the target's own head, tracker noise and latency) on a
    // clip that stands still for 2 s before raising both hands.
    for (const float h : {1.60f, 1.85f}) {
        MotionParams mp;
        mp.rest_seconds = 2.0;
        mp.body_scale = h / default_skeleton().height();
        const MotionClip clip = generate_motion(MotionClass::kRaiseBothHands, mp);
        OperatorStyle style;
        style.height_m = h;
        const Recording rec = simulate_operator(clip, style, OperatorMode::kDirect);
        const CalibrationResult r = calibrate_height(rec, "sim.csv");
        EXPECT_NEAR(r.user_height_m, h, 0.01) << h;
        // A person standing as people do (the knees a little bent, the head kStandingKneeDrop
        // below the rest pose's): the headset measures that standing height.
        mp.people_stance = true;
        const Recording bent = simulate_operator(generate_motion(MotionClass::kRaiseBothHands, mp), style, OperatorMode::kDirect);
        const float standing = h * (1.f - kStandingKneeDrop / rest_positions(default_skeleton())[kHead].y());
        EXPECT_NEAR(calibrate_height(bent, "sim.csv").user_height_m, standing, 0.01) << h;
    }
}

TEST(Calibration, WalkingTheWholeTimeFails) {
    // Walking: 4 s with no still stretch.
    std::string message;
    EXPECT_EQ(failure_of(standing_recording(1.70f, 0.0, 4.0), &message), CalibrationFailure::kNoStillWindow);
    EXPECT_NE(message.find("rec.csv: the head moves in every 1.50 s window"), std::string::npos) << message;
    EXPECT_NE(message.find("expected one that moves at most 2.0 cm"), std::string::npos) << message;
}

TEST(Calibration, OneWildSampleDoesNotMakeAWalkLookStill) {
    // A glitch (a huge or non-finite head position) breaks the stretch; it neither passes as
    // stillness nor cancels the motion of the windows around it.
    for (float wild : {1e12f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
        Recording rec = standing_recording(1.70f, 0.0, 4.0);
        rec.samples[rec.samples.size() / 3].head.position.x() = wild;
        EXPECT_EQ(failure_of(rec), CalibrationFailure::kNoStillWindow) << wild;
    }
    // The same glitch in a recording with a still stretch after it: still measured.
    Recording still = standing_recording(1.70f, 3.0, 1.0);
    still.samples[10].head.position.y() = 1e12f;
    EXPECT_NEAR(calibrate_height(still, "rec.csv").user_height_m, 1.70, 0.01);
}

TEST(Calibration, SwayingInPlaceFails) {
    Recording rec = standing_recording(1.70f, 4.0, 0.0);
    for (auto& s : rec.samples) s.head.position.x() += 0.06f * float(std::sin(2 * M_PI * 0.7 * s.t));
    EXPECT_EQ(failure_of(rec), CalibrationFailure::kNoStillWindow);
}

TEST(Calibration, UntrackedHeadFails) {
    Recording rec = standing_recording(1.70f, 3.0);
    for (auto& s : rec.samples) s.flags = kLeftValid | kRightValid;
    std::string message;
    EXPECT_EQ(failure_of(rec, &message), CalibrationFailure::kHeadNotTracked);
    EXPECT_NE(message.find("rec.csv: the head is not tracked in any of the 288 samples"), std::string::npos) << message;
}

TEST(Calibration, HeadTrackedOnlyInShortStretchesFails) {
    Recording rec = standing_recording(1.70f, 3.0, 0.0);
    for (size_t i = 0; i < rec.samples.size(); ++i)
        if (i % 72 == 0) rec.samples[i].flags &= ~kHeadValid;  // lost once a second
    std::string message;
    EXPECT_EQ(failure_of(rec, &message), CalibrationFailure::kTooShort);
    EXPECT_NE(message.find("expected at least 1.50 s"), std::string::npos) << message;
    // A gap in time breaks a stretch too.
    Recording gap = standing_recording(1.70f, 3.0, 0.0);
    for (size_t i = gap.samples.size() / 2; i < gap.samples.size(); ++i) gap.samples[i].t += 0.5;
    EXPECT_EQ(failure_of(gap), CalibrationFailure::kTooShort);
}

TEST(Calibration, NoSamplesFails) {
    EXPECT_EQ(failure_of(Recording{}), CalibrationFailure::kNoSamples);
}

TEST(Calibration, HeadsetNotUprightFails) {
    // Looking at the floor (70 degrees down), or a headset lying on its side.
    EXPECT_EQ(failure_of(standing_recording(1.70f, 3.0, 0.0, -1.2f)), CalibrationFailure::kNotUpright);
}

TEST(Calibration, HeightOutsideTheLayersRangeFails) {
    std::string message;
    Recording low = standing_recording(1.70f, 3.0, 0.0);
    for (auto& s : low.samples) s.head.position.y() = 0.30f;  // headset on the floor
    EXPECT_EQ(failure_of(low, &message), CalibrationFailure::kHeightOutOfRange);
    EXPECT_NE(message.find("expected 0.50-3.00 m"), std::string::npos) << message;
    Recording high = standing_recording(1.70f, 3.0, 0.0);
    for (auto& s : high.samples) s.head.position.y() += 1.5f;
    EXPECT_EQ(failure_of(high), CalibrationFailure::kHeightOutOfRange);
}

TEST(CalibrationConfig, UpdateKeepsEveryOtherKeyAndTheLayerReadsIt) {
    const std::string dir = ts::make_temp_dir("calib-config");
    const std::string path = dir + "/intentbody.json";
    const std::string original = ts::read_text(INTENTBODY_SOURCE_DIR "/manifest/intentbody.json");
    ASSERT_FALSE(original.empty());
    ts::write_text(path, original);
    set_config_value(path, "user_height_m", "1.823");

    const auto before = nlohmann::ordered_json::parse(original);
    const auto after = nlohmann::ordered_json::parse(ts::read_text(path));
    ASSERT_EQ(after.size(), before.size());
    auto b = before.begin();
    for (auto a = after.begin(); a != after.end(); ++a, ++b) {
        EXPECT_EQ(a.key(), b.key());  // same keys in the same order
        if (a.key() == "user_height_m") {
            EXPECT_EQ(a.value(), 1.823);
        } else {
            EXPECT_EQ(a.value(), b.value()) << a.key();
        }
    }
    // The layer's parser sees the new height, no complaint, everything else as before.
    std::vector<std::string> msgs_before, msgs_after;
    const Config c0 = parse_config(original, "orig", dir, &msgs_before);
    const Config c1 = load_config_file(path, &msgs_after);
    EXPECT_TRUE(msgs_after.empty()) << msgs_after.front();
    EXPECT_FLOAT_EQ(c1.estimator.user_height_m, 1.823f);
    EXPECT_EQ(c1.model, c0.model);
    EXPECT_EQ(c1.estimator.seated, c0.estimator.seated);
    EXPECT_EQ(c1.extensions, c0.extensions);
    EXPECT_EQ(c1.estimator.smoothing, c0.estimator.smoothing);
    EXPECT_EQ(c1.estimator.foot_lock, c0.estimator.foot_lock);
    // No temporary file left behind.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files, 1);
}

TEST(CalibrationConfig, CreatesAMissingFileAndAddsAMissingKey) {
    const std::string dir = ts::make_temp_dir("calib-config");
    set_config_value(dir + "/new.json", "user_height_m", "1.6");
    EXPECT_EQ(nlohmann::json::parse(ts::read_text(dir + "/new.json")), nlohmann::json({{"user_height_m", 1.6}}));
    ts::write_text(dir + "/partial.json", "{\"mode\": \"standing-direct\", \"extra\": {\"a\": [1, 2]}}");
    set_config_value(dir + "/partial.json", "user_height_m", "1.75");
    const auto j = nlohmann::ordered_json::parse(ts::read_text(dir + "/partial.json"));
    EXPECT_EQ(j.dump(), "{\"mode\":\"standing-direct\",\"extra\":{\"a\":[1,2]},\"user_height_m\":1.75}");
}

TEST(CalibrationConfig, BadFileIsNamedAndLeftAlone) {
    const std::string dir = ts::make_temp_dir("calib-config");
    for (const std::string text : {"{\"mode\": ", "[1, 2]"}) {
        ts::write_text(dir + "/bad.json", text);
        try {
            set_config_value(dir + "/bad.json", "user_height_m", "1.7");
            ADD_FAILURE() << "no error for " << text;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(dir + "/bad.json: "), std::string::npos) << e.what();
        }
        EXPECT_EQ(ts::read_text(dir + "/bad.json"), text);
    }
}

TEST(CalibrateCommand, PrintsJsonAndWritesTheConfig) {
    const std::string dir = ts::make_temp_dir("calib-cli");
    write_recording(dir + "/rec.csv", standing_recording(1.90f, 3.0));
    ts::write_text(dir + "/cfg.json", "{\"model\": \"m.safetensors\", \"user_height_m\": 1.70, \"smoothing\": 0.25}");
    const auto r = run_cli({"calibrate", "--recording", dir + "/rec.csv", "--config", dir + "/cfg.json", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j.at("user_height_m").get<double>(), 1.90, 0.01);
    EXPECT_GE(j.at("window_samples").get<int>(), 109);  // 1.5 s at 72 Hz
    EXPECT_LE(j.at("window_samples").get<int>(), 110);
    const auto cfg = nlohmann::ordered_json::parse(ts::read_text(dir + "/cfg.json"));
    EXPECT_EQ(cfg.at("user_height_m"), j.at("user_height_m"));
    EXPECT_EQ(cfg.at("model"), "m.safetensors");
    EXPECT_EQ(cfg.at("smoothing"), 0.25);
    EXPECT_EQ(cfg.begin().key(), "model");

    const auto text = run_cli({"calibrate", "--recording", dir + "/rec.csv"});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find(dir + "/rec.csv: user height 1.9"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("head height spread"), std::string::npos) << text.out;
}

TEST(CalibrateCommand, FailuresNameTheFileAndExitWithOne) {
    const std::string dir = ts::make_temp_dir("calib-cli");
    write_recording(dir + "/walk.csv", standing_recording(1.70f, 0.0, 4.0));
    ts::write_text(dir + "/cfg.json", "{\"user_height_m\": 1.70}");
    auto r = run_cli({"calibrate", "--recording", dir + "/walk.csv", "--config", dir + "/cfg.json"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find(dir + "/walk.csv: the head moves in every"), std::string::npos) << r.err;
    EXPECT_EQ(ts::read_text(dir + "/cfg.json"), "{\"user_height_m\": 1.70}");  // untouched on failure

    r = run_cli({"calibrate", "--recording", dir + "/missing.csv"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find(dir + "/missing.csv: cannot open"), std::string::npos) << r.err;

    ts::write_text(dir + "/garbage.csv", "t,x\n1,2\n");
    r = run_cli({"calibrate", "--recording", dir + "/garbage.csv"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find(dir + "/garbage.csv:1: expected the header line"), std::string::npos) << r.err;

    r = run_cli({"calibrate", "--recording", dir + "/walk.csv", "--config", "--json"});  // --config without a file
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_FALSE(std::filesystem::exists("--json"));

    r = run_cli({"calibrate"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("usage: intentbody calibrate"), std::string::npos) << r.err;
}
