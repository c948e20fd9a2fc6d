#include <gtest/gtest.h>

#include "evaluation/metrics.h"
#include "estimator/rotation.h"

using namespace intentbody;

namespace {
JointSequence seq(int frames, int joints, double fps = 30.0) {
    JointSequence s;
    s.frames = frames;
    s.joints = joints;
    s.fps = fps;
    s.positions.assign(size_t(frames * joints), Eigen::Vector3f::Zero());
    s.rotations.assign(size_t(frames * joints), Eigen::Quaternionf::Identity());
    return s;
}
}  // namespace

TEST(Metrics, MpjpeGlobalAndRootRelative) {
    JointSequence gt = seq(4, 2), pr = seq(4, 2);
    for (int f = 0; f < 4; ++f) {
        gt.positions[size_t(f * 2 + 1)] = Eigen::Vector3f(0, 1, 0);
        // Whole body shifted 3 cm and joint 1 off by a further 4 cm (in another axis).
        pr.positions[size_t(f * 2)] = Eigen::Vector3f(0.03f, 0, 0);
        pr.positions[size_t(f * 2 + 1)] = Eigen::Vector3f(0.03f, 1, 0.04f);
    }
    EXPECT_NEAR(mpjpe_cm(pr, gt), (3.0 + 5.0) / 2, 1e-4);
    EXPECT_NEAR(mpjpe_root_relative_cm(pr, gt), 4.0 / 2, 1e-4);
    EXPECT_NEAR(joint_error_cm(pr, gt, {1}), 5.0, 1e-4);
    EXPECT_THROW(mpjpe_cm(pr, seq(3, 2)), std::invalid_argument);
}

TEST(Metrics, MpjreAgrolConvention) {
    JointSequence gt = seq(1, 1), pr = seq(1, 1);
    pr.rotations[0] = Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitX()));
    // Components differ by (0.3, 0, 0): mean abs over 3 components = 0.1 rad.
    EXPECT_NEAR(mpjre_deg(pr, gt), 0.1 * 180.0 / M_PI, 1e-4);
}

TEST(Metrics, VelocityJitterFootSliding) {
    JointSequence gt = seq(5, 1, 10.0), pr = seq(5, 1, 10.0);
    for (int f = 0; f < 5; ++f) {
        gt.positions[size_t(f)] = Eigen::Vector3f(0.1f * float(f), 0.01f, 0);     // 1 m/s, on the floor
        pr.positions[size_t(f)] = Eigen::Vector3f(0.1f * float(f * f), 0.5f, 0);  // accelerating, in the air
    }
    // pred velocities 1,3,5,7 m/s vs 1: errors 0,2,4,6 -> mean 3 m/s = 300 cm/s.
    EXPECT_NEAR(mpjve_cm_s(pr, gt), 300.0, 1e-3);
    EXPECT_NEAR(jitter(gt), 0.0, 1e-2);     // linear motion has no jerk
    EXPECT_NEAR(jitter(pr), 0.0, 1e-2);     // quadratic neither
    JointSequence c = seq(5, 1, 10.0);
    for (int f = 0; f < 5; ++f) c.positions[size_t(f)] = Eigen::Vector3f(0.001f * float(f * f * f), 0, 0);
    EXPECT_NEAR(jitter(c), 0.006 * 1000.0, 1e-2);  // third difference of t^3 is 6, times fps^3
    EXPECT_NEAR(foot_sliding_cm_s(gt, {0}), 100.0, 1e-3);  // in contact and sliding 1 m/s
    EXPECT_EQ(foot_sliding_cm_s(pr, {0}), 0.0);            // never in contact
}

TEST(Metrics, SingleSequenceMetricsCheckTheirSize) {
    // jitter and foot sliding read frames * joints positions; a sequence with fewer was read past
    // its end (the pairwise metrics already checked).
    JointSequence s = seq(10, 25);
    s.positions.resize(24);
    EXPECT_THROW(jitter(s), std::invalid_argument);
    EXPECT_THROW(foot_sliding_cm_s(s, {0}), std::invalid_argument);
    EXPECT_NO_THROW(jitter(seq(10, 25)));
}

namespace {
// Joints: 0 head, 1 ankle, 2 toe. The truth stands (head at 1.6 m, ankle 7 cm, toe 2 cm).
JointSequence standing(int frames) {
    JointSequence s = seq(frames, 3);
    for (int f = 0; f < frames; ++f) {
        s.positions[size_t(f * 3)] = Eigen::Vector3f(0, 1.6f, 0);
        s.positions[size_t(f * 3 + 1)] = Eigen::Vector3f(0.1f, 0.07f, 0);
        s.positions[size_t(f * 3 + 2)] = Eigen::Vector3f(0.1f, 0.02f, -0.13f);
    }
    return s;
}
StillStanceOptions three_joints() {
    StillStanceOptions o;
    o.head = 0;
    o.feet = {{1, 2}};
    return o;
}
}  // namespace

TEST(Metrics, StillStanceDriftAndLiftPerStillInterval) {
    JointSequence gt = standing(25), pr = standing(25);
    // The true head walks away over frames 10..14 (1 m/s), then stands again from 15 on.
    for (int f = 10; f < 25; ++f) gt.positions[size_t(f * 3)].x() = 0.033f * float(std::min(f, 14) - 9);
    // First interval (frames 0..9): the predicted ankle slides 3 cm sideways and back, rises 2 cm.
    pr.positions[size_t(5 * 3 + 1)] += Eigen::Vector3f(0.03f, 0, 0);
    pr.positions[size_t(7 * 3 + 1)] += Eigen::Vector3f(0, 0.02f, 0);
    // While the truth moves, the prediction may do anything: 50 cm away and 20 cm up, and it stays
    // there in the second interval (15..24), where only the toe moves by a further 1 cm forward
    // and sinks 4 cm (a drop is no lift).
    for (int f = 11; f < 25; ++f)
        for (int j = 1; j < 3; ++j) pr.positions[size_t(f * 3 + j)] += Eigen::Vector3f(0.5f, 0.2f, 0);
    pr.positions[size_t(20 * 3 + 2)] += Eigen::Vector3f(0, -0.04f, -0.01f);
    const StillStance r = still_stance(pr, gt, three_joints());
    EXPECT_EQ(r.intervals, 2);
    EXPECT_EQ(r.frames, 10 + 10);  // frames 10..14 move (backward differences), 15 still again
    EXPECT_NEAR(r.drift_cm, 3.0, 1e-3);
    EXPECT_NEAR(r.lift_cm, 2.0, 1e-3);

    // Only the second interval counts when the first has a lifted true foot: 1 cm drift, no lift.
    JointSequence lifted = gt;
    for (int f = 0; f < 10; ++f) lifted.positions[size_t(f * 3 + 2)].y() = 0.08f;
    const StillStance r2 = still_stance(pr, lifted, three_joints());
    EXPECT_EQ(r2.intervals, 1);
    EXPECT_EQ(r2.frames, 10);
    EXPECT_NEAR(r2.drift_cm, 1.0, 1e-3);
    EXPECT_NEAR(r2.lift_cm, 0.0, 1e-6);
}

// settle_s leaves the sequence's start out: a foot that steps in the first 0.3 s (the estimator's
// first pin moving to the user's stance) does not count; one that moves later does.
TEST(Metrics, StillStanceLeavesTheSettlingStartOut) {
    JointSequence gt = standing(30), early = standing(30), late = standing(30);
    for (int f = 5; f < 30; ++f) early.positions[size_t(f * 3 + 1)] += Eigen::Vector3f(0.1f, 0, 0);  // at 0.17 s
    for (int f = 20; f < 30; ++f) late.positions[size_t(f * 3 + 1)] += Eigen::Vector3f(0.1f, 0, 0);  // at 0.67 s
    StillStanceOptions o = three_joints();
    EXPECT_NEAR(still_stance(early, gt, o).drift_cm, 10.0, 1e-3) << "without settle_s, every frame counts";
    o.settle_s = 0.5f;
    const StillStance e = still_stance(early, gt, o), l = still_stance(late, gt, o);
    EXPECT_EQ(e.frames, 15);  // frames 15..29
    EXPECT_NEAR(e.drift_cm, 0.0, 1e-6);
    EXPECT_NEAR(l.drift_cm, 10.0, 1e-3);
}

TEST(Metrics, StillStanceNeedsASlowTrueHeadAndSlowTrueFeet) {
    JointSequence gt = standing(10), pr = standing(10);
    for (int f = 0; f < 10; ++f) pr.positions[size_t(f * 3 + 1)].z() = 0.01f * float(f);  // 9 cm drift
    // A head at 6 cm/s is not still (threshold 5 cm/s); at 4 cm/s it is.
    JointSequence fast = gt, slow = gt;
    for (int f = 0; f < 10; ++f) {
        fast.positions[size_t(f * 3)].z() = 0.06f / 30.f * float(f);
        slow.positions[size_t(f * 3)].z() = 0.04f / 30.f * float(f);
    }
    EXPECT_EQ(still_stance(pr, fast, three_joints()).frames, 0);
    EXPECT_EQ(still_stance(pr, fast, three_joints()).drift_cm, 0.0);
    EXPECT_EQ(still_stance(pr, slow, three_joints()).frames, 10);
    EXPECT_NEAR(still_stance(pr, slow, three_joints()).drift_cm, 9.0, 1e-3);
    // A true toe sliding at 15 cm/s is not planted.
    JointSequence sliding = gt;
    for (int f = 0; f < 10; ++f) sliding.positions[size_t(f * 3 + 2)].x() = 0.15f / 30.f * float(f);
    EXPECT_EQ(still_stance(pr, sliding, three_joints()).frames, 0);
    StillStanceOptions bad = three_joints();
    bad.feet = {{1, 7}};
    EXPECT_THROW(still_stance(pr, gt, bad), std::invalid_argument);
}
