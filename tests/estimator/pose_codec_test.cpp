#include <gtest/gtest.h>

#include <random>

#include "estimator/pose_codec.h"
#include "estimator/rotation.h"

using namespace intentbody;

TEST(PoseCodec, Dims) {
    EXPECT_EQ(pose_dims(RotationRep::kAxisAngle, 25), 75);
    EXPECT_EQ(pose_dims(RotationRep::kSixD, 25), 150);
}

TEST(PoseCodec, RoundTripBothRepresentations) {
    std::mt19937 rng(5);
    std::normal_distribution<float> n;
    Eigen::Quaternionf q[25], back[25];
    for (auto& x : q) x = Eigen::Quaternionf(n(rng), n(rng), n(rng), n(rng)).normalized();
    for (RotationRep rep : {RotationRep::kAxisAngle, RotationRep::kSixD}) {
        float v[150];
        encode_pose(rep, q, 25, v);
        decode_pose(rep, v, 25, back);
        for (int j = 0; j < 25; ++j) EXPECT_LT(rotation_angle_between(q[j], back[j]), 2e-3f) << j;
    }
}

TEST(PoseCodec, NonFiniteDecodesToIdentity) {
    float v[6] = {NAN, 0, 0, 1, 0, 0};
    Eigen::Quaternionf q[1];
    decode_pose(RotationRep::kAxisAngle, v, 1, q);
    EXPECT_TRUE(q[0].isApprox(Eigen::Quaternionf::Identity()));
    decode_pose(RotationRep::kSixD, v, 1, q);
    EXPECT_TRUE(q[0].isApprox(Eigen::Quaternionf::Identity()));
}

TEST(PoseCodec, RootStepInBodyFrame) {
    const float yaw = 1.2f;
    const Eigen::Vector3f a(1.f, 0.9f, 2.f), b(1.3f, 0.8f, 1.6f);
    const Eigen::Vector3f step = encode_root_step(a, b, yaw);
    EXPECT_FLOAT_EQ(step.y(), 0.8f);
    EXPECT_NEAR(std::hypot(step.x(), step.z()), 0.5f, 1e-6);
    EXPECT_LT((apply_root_step(a, step, yaw) - b).norm(), 1e-6);
    // Facing -Z (yaw 0), walking forward is dz < 0; facing +X (yaw -pi/2) the same step goes to +X.
    const Eigen::Vector3f fwd = encode_root_step({0, 1, 0}, {0, 1, -0.1f}, 0.f);
    EXPECT_NEAR(fwd.z(), -0.1f, 1e-7);
    const Eigen::Vector3f moved = apply_root_step({0, 1, 0}, fwd, -float(M_PI / 2));
    EXPECT_NEAR(moved.x(), 0.1f, 1e-6);
}

TEST(PoseCodec, RootOffsetFromTheSeat) {
    const float yaw = -0.7f;
    const Eigen::Vector3f seat(0.5f, 0.f, -1.f), hips(0.8f, 0.6f, -1.4f);
    const Eigen::Vector3f off = encode_root_offset(hips, seat, yaw);
    EXPECT_FLOAT_EQ(off.y(), 0.6f);
    EXPECT_NEAR(std::hypot(off.x(), off.z()), 0.5f, 1e-6);
    EXPECT_LT((decode_root_offset(off, seat, yaw) - hips).norm(), 1e-6);
    // Facing -Z (yaw 0), hips 0.2 m to the user's right are x = +0.2; turned to face +X, the same
    // offset lies towards +Z.
    EXPECT_NEAR(encode_root_offset({0.2f, 1.f, 0.f}, {0.f, 0.f, 0.f}, 0.f).x(), 0.2f, 1e-7);
    EXPECT_NEAR(decode_root_offset({0.2f, 1.f, 0.f}, {0.f, 0.f, 0.f}, -float(M_PI / 2)).z(), 0.2f, 1e-6);
}

TEST(PoseCodec, HipsHeadingFrame) {
    const Eigen::Quaternionf hips = yaw_quat(0.7f) * Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitX()));
    const Eigen::Quaternionf local = hips_in_body_frame(hips, 0.7f);
    EXPECT_NEAR(heading_of(local), 0.f, 1e-6);
    EXPECT_LT(rotation_angle_between(hips_in_world(local, 0.7f), hips), 1e-6f);
}
