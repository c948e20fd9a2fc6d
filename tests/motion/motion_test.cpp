#include <gtest/gtest.h>

#include "motion/motion.h"
#include "motion/motion_library.h"
#include "estimator/rotation.h"

using namespace intentbody;

namespace {
std::vector<Eigen::Vector3f> positions(const MotionClip& c, int f) {
    std::vector<Eigen::Vector3f> p(c.num_joints());
    std::vector<Eigen::Quaternionf> q(c.num_joints());
    clip_pose(c, f, p.data(), q.data());
    return p;
}
}  // namespace

TEST(Motion, ResampleKeepsDurationAndEndpoints) {
    const MotionClip c = generate_motion(MotionClass::kSquat, {});
    const MotionClip r = resampled(c, 72.0);
    EXPECT_NEAR(r.duration(), c.duration(), 1.0 / 72);
    const auto a = positions(c, 0), b = positions(r, 0);
    for (int j = 0; j < c.num_joints(); ++j) EXPECT_LT((a[j] - b[j]).norm(), 1e-5f);
    // Mid-clip: the squat's lowest hips height survives resampling within a few mm.
    float lo_c = 9, lo_r = 9;
    for (const auto& x : c.root) lo_c = std::min(lo_c, x.y());
    for (const auto& x : r.root) lo_r = std::min(lo_r, x.y());
    EXPECT_NEAR(lo_c, lo_r, 0.005f);
}

TEST(Motion, TempoChangeShortensTheClip) {
    const MotionClip c = generate_motion(MotionClass::kRaiseBothHands, {});
    const MotionClip f = tempo_changed(c, 1.25);
    EXPECT_NEAR(f.duration(), c.duration() / 1.25, 2.0 / c.fps);
    EXPECT_DOUBLE_EQ(f.fps, c.fps);
}

TEST(Motion, MirrorSwapsLeftAndRight) {
    const MotionClip c = generate_motion(MotionClass::kRaiseLeftHand, {});
    const MotionClip m = mirrored(c);
    for (int f = 0; f < c.num_frames(); f += 7) {
        const auto a = positions(c, f), b = positions(m, f);
        for (int j = 0; j < kNumAvatarJoints; ++j) {
            const Eigen::Vector3f want(-a[mirror_joint(j)].x(), a[mirror_joint(j)].y(), a[mirror_joint(j)].z());
            EXPECT_LT((b[j] - want).norm(), 1e-4f) << c.skeleton.names[j] << " frame " << f;
        }
    }
    // Mirroring twice is the identity.
    const MotionClip mm = mirrored(m);
    for (size_t i = 0; i < c.rotations.size(); ++i) EXPECT_LT(rotation_angle_between(mm.rotations[i], c.rotations[i]), 2e-3f);
}

TEST(Motion, BodyScaleScalesPositions) {
    const MotionClip c = generate_motion(MotionClass::kDeepLungeLeft, {});
    const MotionClip s = body_scaled(c, 1.1f);
    const int f = c.num_frames() / 2;
    const auto a = positions(c, f), b = positions(s, f);
    for (int j = 0; j < kNumAvatarJoints; ++j) EXPECT_LT((b[j] - a[j] * 1.1f).norm(), 1e-4f);
}

TEST(Motion, HeadingRotationTurnsAboutTheFirstHips) {
    const MotionClip c = generate_motion(MotionClass::kStepLeft, {});
    const MotionClip r = heading_rotated(c, float(M_PI / 2));
    const auto a = positions(c, c.num_frames() - 1), b = positions(r, r.num_frames() - 1);
    const Eigen::Vector3f d = a[kHips] - c.root[0], e = b[kHips] - r.root[0];
    // A step to the avatar's left (-X) turned by +90 degrees about +Y goes to +Z.
    EXPECT_LT(d.x(), -0.2f);
    EXPECT_NEAR(e.z(), -d.x(), 1e-4f);
    EXPECT_NEAR(heading_of(r.frame_rotations(0)[0]), float(M_PI / 2), 1e-4f);
}

TEST(Motion, SpliceIsContinuous) {
    const MotionClip a = generate_motion(MotionClass::kStepLeft, {});
    const MotionClip b = generate_motion(MotionClass::kSquat, {});
    const MotionClip s = spliced(a, b, 0.3);
    const int blend = int(std::lround(0.3 * a.fps));
    EXPECT_EQ(s.num_frames(), a.num_frames() - 1 - blend + b.num_frames());
    float worst = 0;
    for (int f = 1; f < s.num_frames(); ++f) worst = std::max(worst, (s.root[f] - s.root[f - 1]).norm());
    EXPECT_LT(worst, 0.05f);  // no jump: < 5 cm per frame at 30 fps
    // b starts where a ended: the squat happens at the stepped-to place.
    EXPECT_NEAR(s.root.back().x(), a.root.back().x(), 0.02f);
}

TEST(Motion, ArmSwapTakesTheArmsAndKeepsTheRest) {
    const MotionClip body = generate_motion(MotionClass::kSquat, {});
    const MotionClip arms = sub_clip(generate_motion(MotionClass::kRaiseBothHands, {}), 0, 20);  // shorter: looped
    const MotionClip s = arms_swapped(body, arms);
    ASSERT_EQ(s.num_frames(), body.num_frames());
    EXPECT_EQ(s.root, body.root);
    int arm_joints = 0;
    for (int j = 0; j < s.num_joints(); ++j) {
        const std::string& n = s.skeleton.names[j];
        const bool arm = n.find("Shoulder") != std::string::npos || n.find("Arm") != std::string::npos ||
                         n.find("Hand") != std::string::npos;
        arm_joints += arm;
        for (int f : {0, 19, 20, 45}) {
            if (f >= s.num_frames()) continue;
            const Eigen::Quaternionf want = arm ? arms.frame_rotations(f % 20)[j] : body.frame_rotations(f)[j];
            EXPECT_LT(rotation_angle_between(s.frame_rotations(f)[j], want), 1e-6f) << n << " frame " << f;
        }
    }
    EXPECT_EQ(arm_joints, 8);  // clavicle, upper arm, forearm, hand per side
    EXPECT_THROW(arms_swapped(body, resampled(arms, 60.0)), std::invalid_argument);
}

TEST(Motion, ValidateRejectsBadClips) {
    MotionClip c = generate_motion(MotionClass::kSquat, {});
    c.root[3].x() = NAN;
    EXPECT_THROW(c.validate(), std::invalid_argument);
    c = generate_motion(MotionClass::kSquat, {});
    c.rotations.pop_back();
    EXPECT_THROW(c.validate(), std::invalid_argument);
}
