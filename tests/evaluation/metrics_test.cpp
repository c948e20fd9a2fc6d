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
