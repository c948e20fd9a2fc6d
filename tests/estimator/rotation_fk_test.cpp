// Rotation conversions (round trips, edge cases near 0 and pi) and forward kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <numbers>

#include "estimator/rotation.h"
#include "estimator/skeleton.h"

using namespace intentbody;

namespace {
constexpr double kPi = std::numbers::pi;

Eigen::Quaterniond random_quat(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}
}  // namespace

TEST(Rotation, AxisAngleRoundTripRandom) {
    std::mt19937 rng(3);
    for (int i = 0; i < 1000; ++i) {
        const Eigen::Quaterniond q = random_quat(rng);
        const Eigen::Vector3d v = axis_angle_from_quat(q);
        EXPECT_LE(v.norm(), kPi + 1e-12);
        EXPECT_LT(rotation_angle_between(q, quat_from_axis_angle(v)), 1e-7);  // acos resolution near 1
    }
}

TEST(Rotation, AxisAngleNearPi) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
    for (double eps : {1e-3, 1e-6, 1e-9, 0.0}) {
        const Eigen::Vector3d v = axis * (kPi - eps);
        const Eigen::Vector3d back = axis_angle_from_quat(quat_from_axis_angle(v));
        // Near pi the vector is either v or its antipode (-axis * (pi - eps) is 2 eps away as a rotation).
        EXPECT_NEAR(back.norm(), kPi - eps, 1e-7) << eps;
        EXPECT_LT(rotation_angle_between(quat_from_axis_angle(v), quat_from_axis_angle(back)), 1e-7);
    }
    // Exactly pi about X: w = 0.
    const Eigen::Vector3f x = axis_angle_from_quat(Eigen::Quaternionf(0, 1, 0, 0));
    EXPECT_NEAR(x.x(), float(kPi), 1e-6);
}

TEST(Rotation, AxisAngleNearZero) {
    for (double a : {1e-4, 1e-8, 1e-12, 0.0}) {
        const Eigen::Vector3d v(a, -a, 0.5 * a);
        const Eigen::Vector3d back = axis_angle_from_quat(quat_from_axis_angle(v));
        EXPECT_LT((back - v).norm(), 1e-12 + 1e-6 * a);
    }
}

TEST(Rotation, SixDRoundTripAndDegenerate) {
    std::mt19937 rng(4);
    for (int i = 0; i < 1000; ++i) {
        const Eigen::Quaterniond q = random_quat(rng);
        EXPECT_LT(rotation_angle_between(q, quat_from_sixd(sixd_from_quat(q))), 1e-7);
    }
    // Near pi (180 degrees about Y).
    const Eigen::Quaterniond q(Eigen::AngleAxisd(kPi - 1e-7, Eigen::Vector3d::UnitY()));
    EXPECT_LT(rotation_angle_between(q, quat_from_sixd(sixd_from_quat(q))), 1e-7);
    EXPECT_TRUE(quat_from_sixd(Eigen::Matrix<double, 6, 1>(Eigen::Matrix<double, 6, 1>::Zero())).isApprox(Eigen::Quaterniond::Identity()));
    Eigen::Matrix<double, 6, 1> parallel;
    parallel << 1, 0, 0, 2, 0, 0;
    EXPECT_TRUE(quat_from_sixd(parallel).isApprox(Eigen::Quaterniond::Identity()));
}

TEST(Rotation, HeadingAndYaw) {
    for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
        EXPECT_NEAR(heading_of(yaw_quat(yaw)), yaw, 1e-12);
        // Pitching the head down does not change its heading.
        const Eigen::Quaterniond q = yaw_quat(yaw) * Eigen::Quaterniond(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()));
        EXPECT_NEAR(heading_of(q), yaw, 1e-12);
    }
}

TEST(ForwardKinematics, RestPoseMatchesRestPositions) {
    const Skeleton& s = default_skeleton();
    ASSERT_EQ(s.size(), 25);
    std::vector<Eigen::Quaternionf> q(25, Eigen::Quaternionf::Identity());
    std::vector<Eigen::Vector3f> p(25);
    std::vector<Eigen::Quaternionf> o(25);
    forward_kinematics(s, q.data(), s.offsets[0], p.data(), o.data());
    const auto rest = rest_positions(s);
    for (int j = 0; j < 25; ++j) EXPECT_LT((p[j] - rest[j]).norm(), 1e-6) << s.names[j];
    EXPECT_NEAR(s.height(), 1.75f, 1e-5);
    EXPECT_LT(p[kLeftHand].x(), 0.f);  // the avatar's left is at -X
    EXPECT_GT(p[kRightHand].x(), 0.f);
}

TEST(ForwardKinematics, ElbowBendAndHipsYaw) {
    const Skeleton& s = default_skeleton();
    std::vector<Eigen::Quaternionf> q(25, Eigen::Quaternionf::Identity());
    // Right elbow bent 90 degrees about +Y: the forearm (along +X) turns to -Z (forward).
    q[kRightForeArm] = Eigen::Quaternionf(Eigen::AngleAxisf(float(kPi / 2), Eigen::Vector3f::UnitY()));
    std::vector<Eigen::Vector3f> p(25);
    std::vector<Eigen::Quaternionf> o(25);
    const Eigen::Vector3f root(0.3f, 0.95f, -1.f);
    forward_kinematics(s, q.data(), root, p.data(), o.data());
    const Eigen::Vector3f forearm = p[kRightHand] - p[kRightForeArm];
    EXPECT_NEAR(forearm.z(), -0.26f, 1e-6);
    EXPECT_NEAR(forearm.x(), 0.f, 1e-6);
    // Hips yawed 90 degrees left: the whole body turns, the right hand goes to -Z of the root.
    std::fill(q.begin(), q.end(), Eigen::Quaternionf::Identity());
    q[kHips] = Eigen::Quaternionf(Eigen::AngleAxisf(float(kPi / 2), Eigen::Vector3f::UnitY()));
    forward_kinematics(s, q.data(), root, p.data(), o.data());
    const auto rest = rest_positions(s);
    EXPECT_NEAR((p[kRightHand] - root).z(), -(rest[kRightHand] - rest[kHips]).x(), 1e-5);
    EXPECT_TRUE(o[kRightHand].isApprox(q[kHips], 1e-6f));
}

// Two rotations on one chain that do not commute (hips yawed about +Y, right elbow bent about +Z):
// the world rotation of a joint is parent * local (in that order), and a child's offset is turned
// by its parent's world rotation, not its own. Single-joint cases cannot tell these orders apart.
TEST(ForwardKinematics, RotationsComposeParentThenLocal) {
    const Skeleton& s = default_skeleton();
    std::vector<Eigen::Quaternionf> q(25, Eigen::Quaternionf::Identity());
    const Eigen::Quaternionf hips(Eigen::AngleAxisf(float(kPi / 2), Eigen::Vector3f::UnitY()));
    const Eigen::Quaternionf elbow(Eigen::AngleAxisf(float(kPi / 2), Eigen::Vector3f::UnitZ()));
    q[kHips] = hips;
    q[kRightForeArm] = elbow;
    std::vector<Eigen::Vector3f> p(25);
    std::vector<Eigen::Quaternionf> o(25);
    const Eigen::Vector3f root(0.f, 0.95f, 0.f);
    forward_kinematics(s, q.data(), root, p.data(), o.data());
    // Forearm (0.26 m along +X locally): the elbow turns it to +Y, the hips' yaw keeps +Y as it is.
    const Eigen::Vector3f forearm = p[kRightHand] - p[kRightForeArm];
    EXPECT_LT((forearm - Eigen::Vector3f(0.f, 0.26f, 0.f)).norm(), 1e-5f) << forearm.transpose();
    // The upper arm is not bent: it follows the hips only (+X turned to -Z).
    const Eigen::Vector3f upper = p[kRightForeArm] - p[kRightArm];
    EXPECT_LT((upper - Eigen::Vector3f(0.f, 0.f, -0.28f)).norm(), 1e-5f) << upper.transpose();
    EXPECT_TRUE(o[kRightForeArm].isApprox(hips * elbow, 1e-6f));
    EXPECT_TRUE(o[kRightHand].isApprox(hips * elbow, 1e-6f));
    EXPECT_FALSE(o[kRightHand].isApprox(elbow * hips, 1e-3f));  // the test really distinguishes the orders
    EXPECT_TRUE(o[kLeftHand].isApprox(hips, 1e-6f));
}

TEST(Skeleton, ScalingToHeight) {
    const Skeleton s = default_skeleton().scaled_to_height(1.60f);
    EXPECT_NEAR(s.height(), 1.60f, 1e-5);
}
