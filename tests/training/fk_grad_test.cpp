// PoseFk (training/fk_grad.h): its positions are the skeleton's forward kinematics of the decoded
// pose with the Hips at the origin, and its gradient matches finite differences for both rotation
// representations, including rotations at and near angle 0 and beyond pi.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "training/fk_grad.h"
#include "estimator/pose_codec.h"
#include "estimator/rotation.h"
#include "training/train_rng.h"

namespace intentbody {
namespace {

// A pose vector of random rotations; some joints get special angles: exactly 0, tiny, near and past pi.
std::vector<float> random_pose(RotationRep rep, int J, uint64_t seed) {
    TrainRng rng(seed);
    std::vector<float> v(size_t(pose_dims(rep, J)));
    for (int j = 0; j < J; ++j) {
        Eigen::Vector3f axis(rng.normal(), rng.normal(), rng.normal());
        axis.normalize();
        float angle = rng.uniform(0.1f, 2.5f);
        if (j % 6 == 1) angle = 0.f;
        if (j % 6 == 2) angle = 3e-5f;
        if (j % 6 == 3) angle = 3.1f;
        if (j % 6 == 4) angle = 3.6f;  // past pi: the network's output is not clamped
        const Eigen::Vector3f aa = axis * angle;
        if (rep == RotationRep::kSixD) {
            Eigen::Matrix<float, 6, 1> d = sixd_from_quat(quat_from_axis_angle(aa));
            // Not orthonormal, as a network's output: scaled and skewed columns.
            for (int i = 0; i < 6; ++i) d[i] = d[i] * rng.uniform(0.7f, 1.4f) + rng.uniform(-0.2f, 0.2f);
            for (int i = 0; i < 6; ++i) v[size_t(6 * j + i)] = d[i];
        } else {
            for (int i = 0; i < 3; ++i) v[size_t(3 * j + i)] = aa[i];
        }
    }
    return v;
}

class FkGrad : public ::testing::TestWithParam<RotationRep> {};

TEST_P(FkGrad, PositionsAreForwardKinematicsWithHipsAtOrigin) {
    const RotationRep rep = GetParam();
    const Skeleton& sk = default_skeleton();
    const int J = sk.size();
    PoseFk fk(sk, rep);
    ASSERT_EQ(fk.pose_dims(), pose_dims(rep, J));
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        const std::vector<float> pose = random_pose(rep, J, seed);
        std::vector<float> pos(size_t(3 * J));
        fk.forward(pose.data(), pos.data());
        std::vector<Eigen::Quaternionf> q(static_cast<size_t>(J)), wq(static_cast<size_t>(J));
        std::vector<Eigen::Vector3f> wp(static_cast<size_t>(J));
        decode_pose(rep, pose.data(), J, q.data());
        forward_kinematics(sk, q.data(), Eigen::Vector3f::Zero(), wp.data(), wq.data());
        for (int j = 0; j < J; ++j)
            EXPECT_LT((Eigen::Map<const Eigen::Vector3f>(pos.data() + 3 * j) - wp[size_t(j)]).norm(), 2e-6f)
                << "joint " << sk.names[size_t(j)];
    }
}

TEST_P(FkGrad, GradientMatchesFiniteDifferences) {
    const RotationRep rep = GetParam();
    const Skeleton& sk = default_skeleton();
    const int J = sk.size();
    PoseFk fk(sk, rep);
    TrainRng rng(77);
    int checked = 0;
    double worst = 0.0;
    for (uint64_t seed = 10; seed < 13; ++seed) {
        std::vector<float> pose = random_pose(rep, J, seed);
        std::vector<float> c(size_t(3 * J)), pos(size_t(3 * J)), grad(pose.size(), 0.f);
        for (float& x : c) x = rng.uniform(-1.f, 1.f);
        // L = c . positions, so dL/dpositions = c.
        auto loss = [&](const std::vector<float>& p) {
            fk.forward(p.data(), pos.data());
            double l = 0.0;
            for (size_t i = 0; i < c.size(); ++i) l += double(c[i]) * pos[i];
            return l;
        };
        loss(pose);
        fk.backward(c.data(), grad.data());
        // Float positions (~1e-7 relative): a step this large keeps rounding small beside the slope.
        const float eps = 1e-2f;
        for (size_t i = 0; i < pose.size(); ++i) {
            const float saved = pose[i];
            pose[i] = saved + eps;
            const double lp = loss(pose);
            pose[i] = saved - eps;
            const double lm = loss(pose);
            pose[i] = saved;
            const double fd = (lp - lm) / (2.0 * eps), an = grad[i];
            const double err = std::abs(fd - an) / (1e-2 + std::abs(fd) + std::abs(an));
            worst = std::max(worst, err);
            EXPECT_LT(err, 1e-2) << "entry " << i << " (joint " << sk.names[i / (rep == RotationRep::kSixD ? 6 : 3)]
                                 << "): analytic " << an << ", numeric " << fd;
            ++checked;
        }
    }
    std::printf("FK gradient check (%s): %d entries, worst relative error %.2e\n",
                rep == RotationRep::kSixD ? "6-D" : "axis-angle", checked, worst);
}

TEST_P(FkGrad, BackwardAccumulatesAndSkipsInvalidEntries) {
    const RotationRep rep = GetParam();
    const Skeleton& sk = default_skeleton();
    const int J = sk.size();
    PoseFk fk(sk, rep);
    std::vector<float> pose = random_pose(rep, J, 3);
    pose[size_t(fk.pose_dims() / J) * kLeftArm] = std::nanf("");  // decodes to identity
    std::vector<float> c(size_t(3 * J), 0.5f), pos(size_t(3 * J)), once(pose.size(), 0.f), twice(pose.size(), 0.f);
    fk.forward(pose.data(), pos.data());
    fk.backward(c.data(), once.data());
    fk.backward(c.data(), twice.data());
    fk.backward(c.data(), twice.data());
    for (size_t i = 0; i < pose.size(); ++i) EXPECT_NEAR(twice[i], 2.f * once[i], 1e-5f * (1.f + std::abs(once[i])));
    const int s = fk.pose_dims() / J;
    for (int i = 0; i < s; ++i) EXPECT_EQ(once[size_t(s * kLeftArm + i)], 0.f);
    EXPECT_NE(once[size_t(s * kLeftForeArm)], 0.f);
}

INSTANTIATE_TEST_SUITE_P(Reps, FkGrad, ::testing::Values(RotationRep::kAxisAngle, RotationRep::kSixD),
                         [](const auto& info) { return info.param == RotationRep::kSixD ? "SixD" : "AxisAngle"; });

TEST(So3LeftJacobian, MatchesTheExponentialMap) {
    // exp(v + d) exp(v)^T = exp(J_l(v) d) for small d, at angles from 0 to past pi.
    for (float angle : {0.f, 1e-6f, 1e-3f, 0.049f, 0.051f, 0.7f, 2.f, 3.1f, 4.f}) {
        const Eigen::Vector3f v = angle * Eigen::Vector3f(0.48f, -0.6f, 0.64f);
        const Eigen::Matrix3f Jl = so3_left_jacobian(v);
        const Eigen::Matrix3d R = quat_from_axis_angle(Eigen::Vector3d(v.cast<double>())).toRotationMatrix();
        for (int k = 0; k < 3; ++k) {
            const double h = 1e-6;
            const Eigen::Vector3d d = Eigen::Vector3d::Unit(k) * h;
            const Eigen::Matrix3d Rp = quat_from_axis_angle(Eigen::Vector3d(v.cast<double>() + d)).toRotationMatrix();
            const Eigen::Matrix3d W = (Rp * R.transpose() - Eigen::Matrix3d::Identity()) / h;  // ~ [J_l e_k]x
            const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
            EXPECT_LT((w - Jl.col(k).cast<double>()).norm(), 1e-5) << "angle " << angle << " column " << k;
        }
    }
}

}  // namespace
}  // namespace intentbody
