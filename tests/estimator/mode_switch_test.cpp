// Auto mode (estimator/mode_switch.h): a user who stands, sits down, sits, stands up, squats and
// bends over, through the shipped seated and standing models. The mode follows within 1 s of each
// sit-down and stand-up, a squat or a bend is not taken for a chair, and the served body never
// jumps: no joint moves more than 10 cm between frames, and bones keep their lengths in the blend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "estimator/mode_switch.h"
#include "estimator/model_file.h"
#include "estimator/rotation.h"

using namespace intentbody;

namespace {

// 0..1 over [a, b], eased.
float ease(double t, double a, double b) {
    const double u = std::clamp((t - a) / (b - a), 0.0, 1.0);
    return float(0.5 - 0.5 * std::cos(std::numbers::pi * u));
}

// The script (1.75 m user, headset 1.61 m standing, 1.20 m seated): stands 0-3 s, sits down
// 3-4 s, sits 4-9 s (leaning and raising a hand), stands up 9-10 s, stands, squats 12-13.5 s (down
// 0.6 s, 0.3 s at the bottom, up 0.6 s), bends over 15-17.5 s (head 50 degrees down, 0.45 m lower,
// held 1.5 s), stands to 20 s.
struct Person {
    float height = 1.75f;       // the user (user_height_m)
    float seated_ratio = 0.745f;  // seated / standing headset height (the chair)
    double sit_s = 1.0;         // how long sitting down and standing up take
};

TrackingSample user(double t, const Person& who = {}) {
    const float sit = ease(t, 4.0 - who.sit_s, 4.0) - ease(t, 9.0, 9.0 + who.sit_s);
    const float squat = ease(t, 12.0, 12.6) - ease(t, 12.9, 13.5);
    const float bend = ease(t, 15.0, 15.5) - ease(t, 17.0, 17.5);
    const float sway = 0.01f * float(std::sin(1.3 * t));
    TrackingSample s;
    s.t = t;
    const float k = who.height / 1.75f, stand = 1.61f * k, drop = stand * (1.f - who.seated_ratio);
    s.head.position = Eigen::Vector3f(sway, stand - drop * sit - 0.45f * k * (squat + bend), 0.12f * sit - 0.35f * bend);
    const float lean = sit * 0.1f * float(std::sin(0.8 * (t - 4.0))) * float(t > 4.0 && t < 9.0);
    s.head.position.x() += lean;
    s.head.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(-0.87f * bend, Eigen::Vector3f::UnitX()));
    const float raise = float(t > 5.0 && t < 7.0) * ease(t, 5.0, 5.5) * (1.f - ease(t, 6.5, 7.0));
    s.left.position = s.head.position + Eigen::Vector3f(-0.22f, -0.62f + 0.3f * sit + 0.7f * raise, -0.1f - 0.2f * sit);
    s.right.position = s.head.position + Eigen::Vector3f(0.22f, -0.62f + 0.3f * sit, -0.1f - 0.2f * sit);
    s.left.orientation = s.right.orientation = Eigen::Quaternionf::Identity();
    s.flags = kAllValid;
    return s;
}

const Model& shipped(const char* name) {
    static const Model seated = load_model(INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors");
    static const Model standing = load_model(INTENTBODY_SOURCE_DIR "/models/standing-direct.safetensors");
    return std::string(name) == "seated" ? seated : standing;
}

struct Served {
    double t;
    bool seated, confirming;
    float share;
    BodyFrame body;
};

std::vector<Served> run(double until, float blend_s = 0.4f, const Person& who = {}) {
    EstimatorOptions o;
    o.user_height_m = who.height;
    AutoModeEstimator est(shipped("seated"), shipped("standing"), o, ModeDetectorOptions{}, blend_s);
    std::vector<Served> out;
    BodyFrame f;
    for (double t = 0.0; t < until; t += 1.0 / 90.0)
        if (est.push(user(t, who), &f)) out.push_back({t, est.seated(), est.detector().confirming(), est.standing_share(), f});
    return out;
}

// Every recording of the test: three heights, a low and a high chair, a slow and a quick sit.
const Person kPeople[] = {{1.75f, 0.745f, 1.0}, {1.55f, 0.72f, 1.0}, {1.90f, 0.78f, 1.0},
                          {1.70f, 0.70f, 1.5}, {1.80f, 0.76f, 0.6}};

}  // namespace

TEST(AutoMode, FollowsSittingDownAndStandingUpAndNothingElse) {
    for (const Person& who : kPeople) {
        SCOPED_TRACE("user " + std::to_string(who.height) + " m, seated at " + std::to_string(who.seated_ratio) +
                     " of standing, sitting down in " + std::to_string(who.sit_s) + " s");
        const std::vector<Served> frames = run(20.0, 0.4f, who);
        ASSERT_GT(frames.size(), 500u);
        // Served mode at a time: the mode and how much of the standing body is in it.
        auto at = [&](double t) {
            for (const Served& s : frames)
                if (s.t >= t) return s;
            return frames.back();
        };
        EXPECT_FALSE(at(2.9).seated);
        EXPECT_EQ(at(2.9).share, 1.f);
        // Sat down at 4.0 s: seated, and blended all the way, within 1 s.
        EXPECT_TRUE(at(5.0).seated);
        EXPECT_EQ(at(5.0).share, 0.f);
        EXPECT_TRUE(at(8.9).seated);  // leaning and a raised hand do not stand it up
        // The figures behind docs/body-tracking.md: how long after the motion ends the mode is served
        // whole (decided and blended).
        auto served_whole = [&](double from, bool seated) {
            for (const Served& s : frames)
                if (s.t >= from && s.seated == seated && s.share == (seated ? 0.f : 1.f)) return s.t - from;
            return 99.0;
        };
        std::printf("user %.2f m, chair %.3f, sit %.1f s: seated %.2f s after sitting down, standing %.2f s after standing up\n",
                    who.height, who.seated_ratio, who.sit_s, served_whole(4.0, true), served_whole(9.0 + who.sit_s, false));
        // Stood up at 9 s + sit_s.
        EXPECT_FALSE(at(10.0 + who.sit_s).seated);
        EXPECT_EQ(at(10.0 + who.sit_s).share, 1.f);
        // The squat and the bend do not sit the avatar down.
        for (const Served& s : frames)
            if (s.t > 11.6) {
                EXPECT_FALSE(s.seated) << "at " << s.t << " s";
                EXPECT_EQ(s.share, 1.f) << "at " << s.t << " s";
            }
    }
}

// The blend's easing: from 0 to 1, rising, starting and ending at rest, and never faster than
// 1.25x its mean speed (a smoothstep peaks at 1.5x: the joints' steps in a switch were a fifth larger).
TEST(AutoMode, BlendWeightEasesInAndOutAndPeaksAt125PercentOfTheMeanSpeed) {
    EXPECT_EQ(blend_weight(0.f), 0.f);
    EXPECT_EQ(blend_weight(1.f), 1.f);
    EXPECT_NEAR(blend_weight(0.5f), 0.5f, 1e-6f);
    const int n = 1000;
    float peak = 0.f, prev = 0.f;
    for (int i = 1; i <= n; ++i) {
        const float w = blend_weight(float(i) / n), slope = (w - prev) * n;
        EXPECT_GE(slope, 0.f) << i;
        peak = std::max(peak, slope);
        if (i == 1 || i == n) {
            EXPECT_LT(slope, 0.01f) << "a kink at an end: " << i;
        }
        prev = w;
    }
    EXPECT_NEAR(peak, 1.25f, 0.01f);
}

TEST(AutoMode, SwitchesWithoutAJump) {
    for (const Person& who : kPeople) {
        SCOPED_TRACE("user " + std::to_string(who.height) + " m, sitting down in " + std::to_string(who.sit_s) + " s");
        const std::vector<Served> frames = run(12.0, 0.4f, who);
        const Skeleton sk = default_skeleton().scaled_to_height(who.height);
        int in_switch = 0, blended = 0;
        float worst = 0.f;
        for (size_t i = 1; i < frames.size(); ++i) {
            const BodyFrame& a = frames[i - 1].body;
            const BodyFrame& b = frames[i].body;
            ASSERT_TRUE(b.valid);
            // A switch: from the first sample that points to the other mode (the standby estimator
            // starts) to the frame after the blend ends.
            const auto switching = [](const Served& s) { return s.confirming || (s.share > 0.f && s.share < 1.f); };
            if (!switching(frames[i]) && !switching(frames[i - 1])) continue;
            ++in_switch;
            for (int j = 0; j < b.joint_count; ++j) {
                const float step = (b.positions[size_t(j)] - a.positions[size_t(j)]).norm();
                worst = std::max(worst, step);
                EXPECT_LT(step, 0.10f) << sk.names[size_t(j)] << " at " << frames[i].t << " s (share " << frames[i].share << ")";
            }
            if (frames[i].share > 0.f && frames[i].share < 1.f) {
                ++blended;
                for (int j = 1; j < b.joint_count; ++j) {
                    const float len = (b.positions[size_t(j)] - b.positions[size_t(sk.parents[size_t(j)])]).norm();
                    EXPECT_NEAR(len, sk.offsets[size_t(j)].norm(), 1e-4f) << sk.names[size_t(j)];
                }
            }
        }
        std::printf("user %.2f m, sit %.1f s: the largest joint step in a switch %.1f cm\n", who.height, who.sit_s, 100.f * worst);
        EXPECT_GE(blended, 20);  // two blends of 0.4 s at 30 Hz
        EXPECT_GE(in_switch, 40);  // and their confirmations
    }
}

// What the blend is for: switched at once, the body jumps (the seated avatar stands where the
// standing one fits the headset).
TEST(AutoMode, WithoutTheBlendTheSwitchJumps) {
    const std::vector<Served> frames = run(12.0, 0.f);
    float worst = 0.f;
    for (size_t i = 1; i < frames.size(); ++i)
        if (frames[i].seated != frames[i - 1].seated)
            for (int j = 0; j < frames[i].body.joint_count; ++j)
                worst = std::max(worst, (frames[i].body.positions[size_t(j)] - frames[i - 1].body.positions[size_t(j)]).norm());
    EXPECT_GT(worst, 0.10f);
}
