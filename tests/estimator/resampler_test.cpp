#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/resampler.h"
#include "estimator/rotation.h"

using namespace intentbody;

namespace {

TrackingSample linear_sample(double t) {
    TrackingSample s;
    s.t = t;
    s.head.position = Eigen::Vector3f(0.1f * float(t), 1.2f, -0.2f * float(t));
    s.head.orientation = yaw_quat(float(0.5 * t));
    s.left.position = Eigen::Vector3f(-0.3f, 1.0f + 0.05f * float(t), -0.3f);
    s.right.position = Eigen::Vector3f(0.3f, 1.0f, -0.3f - 0.1f * float(t));
    s.flags = kAllValid;
    return s;
}

bool finite(const TrackingSample& s) {
    for (const Pose* p : {&s.head, &s.left, &s.right})
        if (!p->position.allFinite() || !p->orientation.coeffs().allFinite()) return false;
    return true;
}

}  // namespace

TEST(Resampler, IrregularInputGivesExactGridSamples) {
    Resampler rs(30.0);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> dt(1.0 / 144, 1.0 / 60);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    std::vector<ResampledSample> all;
    for (double t = 0.25; t < 3.0; t += dt(rng)) {
        const int n = rs.push(linear_sample(t), out);
        all.insert(all.end(), out, out + n);
    }
    ASSERT_GT(all.size(), 80u);
    EXPECT_TRUE(all.front().restart);
    for (size_t i = 0; i < all.size(); ++i) {
        const TrackingSample& s = all[i].sample;
        if (i) {
            EXPECT_FALSE(all[i].restart);
        }
        EXPECT_NEAR(s.t, 0.25 + double(i) / 30.0, 1e-9);
        const TrackingSample ref = linear_sample(s.t);
        EXPECT_LT((s.head.position - ref.head.position).norm(), 1e-5);
        EXPECT_LT((s.left.position - ref.left.position).norm(), 1e-5);
        EXPECT_LT((s.right.position - ref.right.position).norm(), 1e-5);
        // Slerp of a constant-rate yaw is exact.
        EXPECT_LT(rotation_angle_between(s.head.orientation, ref.head.orientation), 1e-3f);
        EXPECT_EQ(s.flags, uint32_t(kAllValid));
    }
}

TEST(Resampler, OutOfOrderAndDuplicateSamplesIgnored) {
    Resampler rs(30.0);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    EXPECT_EQ(rs.push(linear_sample(1.0), out), 1);
    EXPECT_EQ(rs.push(linear_sample(1.0), out), 0);
    EXPECT_EQ(rs.push(linear_sample(0.9), out), 0);
    EXPECT_EQ(rs.push(linear_sample(1.0 + 1.0 / 30 + 1e-6), out), 1);
}

TEST(Resampler, DroppedHandHoldsThenDecaysWithoutNaN) {
    ResamplerOptions opt;
    Resampler rs(30.0, opt);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    const double lost_at = 1.0;
    Eigen::Vector3f last_left = Eigen::Vector3f::Zero();
    std::vector<ResampledSample> after;
    int easing = 0;
    for (int k = 0; k <= 90 * 3; ++k) {
        const double t = k / 90.0;
        TrackingSample s = linear_sample(t);
        if (t >= lost_at) {
            s.flags = kHeadValid | kRightValid;
            s.left.position = Eigen::Vector3f(NAN, NAN, NAN);  // a runtime may leave garbage
        } else {
            last_left = s.left.position;
        }
        const int n = rs.push(s, out);
        for (int i = 0; i < n; ++i) {
            ASSERT_TRUE(finite(out[i].sample));
            EXPECT_FALSE(out[i].restart && t > 0);
            if (out[i].sample.t > lost_at) after.push_back(out[i]);
        }
    }
    ASSERT_FALSE(after.empty());
    for (const auto& r : after) {
        EXPECT_EQ(r.sample.flags & kLeftValid, 0u);
        const double age = r.sample.t - (lost_at - 1.0 / 90);
        const float moved = (r.sample.left.position - last_left).norm();
        if (age < opt.hold_s - 0.02) {
            EXPECT_LT(moved, 1e-6) << "held at age " << age;
        }
        // Where the hand goes: 0.2 m to the head's left (-X in its heading), 0.6 m below, 0.1 m ahead.
        const Eigen::Vector3f neutral =
            r.sample.head.position + yaw_quat(heading_of(r.sample.head.orientation)) * Eigen::Vector3f(-0.2f, -0.6f, -0.1f);
        if (age > opt.hold_s + opt.decay_s + 0.05) {
            // Fully decayed: hanging beside the body, below and left of the head.
            const Eigen::Vector3f rel = r.sample.left.position - r.sample.head.position;
            EXPECT_NEAR(rel.y(), -0.6f, 1e-4);
            EXPECT_LT((r.sample.left.position - neutral).norm(), 1e-4f) << "age " << age;
        } else if (age > opt.hold_s + 0.02 && age < opt.hold_s + opt.decay_s - 0.02) {
            // Easing out with a smoothstep of the time since the hold ended (no velocity jump).
            const double u = (age - opt.hold_s) / opt.decay_s;
            const float w = float(u * u * (3.0 - 2.0 * u));
            const Eigen::Vector3f want = last_left + w * (neutral - last_left);
            EXPECT_LT((r.sample.left.position - want).norm(), 2e-3f) << "age " << age << " u " << u;
            ++easing;
        }
    }
    EXPECT_GT(easing, 5);
}

// A grid sample between an untracked and a tracked input sample is interpolated from a held
// value: it is flagged untracked (both ends must be tracked for the flag to be set).
TEST(Resampler, InterpolatedSampleIsTrackedOnlyWhenBothEndsAre) {
    Resampler rs(30.0);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    ASSERT_EQ(rs.push(linear_sample(0.0), out), 1);
    TrackingSample lost = linear_sample(0.02);
    lost.flags = kHeadValid | kLeftValid;  // right hand lost
    EXPECT_EQ(rs.push(lost, out), 0);      // before the next grid time (1/30 s)
    ASSERT_EQ(rs.push(linear_sample(0.04), out), 1);  // the grid time 1/30 s lies between them
    EXPECT_EQ(out[0].sample.flags, uint32_t(kHeadValid | kLeftValid));
    ASSERT_EQ(rs.push(linear_sample(0.07), out), 1);  // both ends tracked again
    EXPECT_EQ(out[0].sample.flags, uint32_t(kAllValid));
}

TEST(Resampler, LongGapRestarts) {
    Resampler rs(30.0);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    for (int k = 0; k < 30; ++k) rs.push(linear_sample(k / 60.0), out);
    // Two seconds without samples (app paused): the next one restarts the grid there.
    ASSERT_EQ(rs.push(linear_sample(2.5), out), 1);
    EXPECT_TRUE(out[0].restart);
    EXPECT_DOUBLE_EQ(out[0].sample.t, 2.5);
    // A head lost for longer than reset_after_s stops output, then restarts.
    int produced = 0;
    for (int k = 1; k < 150; ++k) {
        TrackingSample s = linear_sample(2.5 + k / 60.0);
        s.flags = 0;
        const int n = rs.push(s, out);
        for (int i = 0; i < n; ++i) ASSERT_TRUE(finite(out[i].sample));
        produced += n;
    }
    EXPECT_LE(produced, 31);  // at most reset_after_s worth of held frames
    ASSERT_EQ(rs.push(linear_sample(5.5), out), 1);
    EXPECT_TRUE(out[0].restart);
}

TEST(Resampler, CatchUpIsBounded) {
    Resampler rs(30.0, ResamplerOptions{0.15, 0.5, 10.0});
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    rs.push(linear_sample(0.0), out);
    EXPECT_EQ(rs.push(linear_sample(2.0), out), Resampler::kMaxOutputsPerPush);
    EXPECT_EQ(rs.push(linear_sample(2.0 + 1.0 / 30 + 1e-4), out), 1);
    EXPECT_GT(out[0].sample.t, 2.0);
}

TEST(Resampler, FarOutPositionIsUntracked) {
    // A finite but absurd position (garbage from a runtime) is not a measurement: the point is
    // held as if its flag were clear.
    Resampler rs(30.0);
    ResampledSample out[Resampler::kMaxOutputsPerPush];
    for (int k = 0; k <= 90; ++k) rs.push(linear_sample(k / 90.0), out);
    const TrackingSample last = linear_sample(1.0);
    for (float far : {3e38f, -2e4f}) {
        for (int part = 0; part < 3; ++part) {
            Resampler r2 = rs;
            TrackingSample s = linear_sample(1.0 + 1.0 / 30 + 1e-6);
            Pose* p[3] = {&s.head, &s.left, &s.right};
            p[part]->position.y() = far;
            ASSERT_EQ(r2.push(s, out), 1);
            const uint32_t bit[3] = {kHeadValid, kLeftValid, kRightValid};
            EXPECT_EQ(out[0].sample.flags & bit[part], 0u) << part;
            const Pose* o[3] = {&out[0].sample.head, &out[0].sample.left, &out[0].sample.right};
            const Pose* l[3] = {&last.head, &last.left, &last.right};
            EXPECT_LT((o[part]->position - l[part]->position).norm(), 0.05f) << part << " " << far;
        }
    }
}
