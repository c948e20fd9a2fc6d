// The avatar -> FB / META / HTC joint maps: sizes, parents, direct joints, interpolated joints on
// their bones, the root on the floor, the neutral hand, and the rest skeleton.
#include "layer/joint_map.h"

#include <gtest/gtest.h>

#include <random>

#include "estimator/rotation.h"
#include "estimator/skeleton.h"
#include "xr/body_tracking_ext.h"

using namespace intentbody;
using namespace intentbody::layer;
using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

struct AvatarWorld {
    std::array<Vector3f, kNumAvatarJoints> p;
    std::array<Quaternionf, kNumAvatarJoints> q;
};

AvatarWorld random_pose(const Skeleton& s, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.6f, 0.6f);
    std::array<Quaternionf, kNumAvatarJoints> local;
    for (auto& l : local) l = quat_from_axis_angle(Vector3f(u(rng), u(rng), u(rng)));
    AvatarWorld w;
    forward_kinematics(s, local.data(), Vector3f(0.3f, 0.9f, -0.2f), w.p.data(), w.q.data());
    return w;
}

constexpr JointSet kSets[] = {JointSet::kFB, JointSet::kMetaFullBody, JointSet::kHTC};

}  // namespace

TEST(JointMap, SizesAndParentsAreATree) {
    EXPECT_EQ(joint_count(JointSet::kFB), 70);
    EXPECT_EQ(joint_count(JointSet::kMetaFullBody), 84);
    EXPECT_EQ(joint_count(JointSet::kHTC), 26);
    for (JointSet set : kSets) {
        JointMap m(set, default_skeleton());
        ASSERT_EQ(m.size(), joint_count(set));
        EXPECT_EQ(m.parent(0), -1);
        for (int j = 1; j < m.size(); ++j) {
            ASSERT_GE(m.parent(j), 0) << joint_set_name(set) << " joint " << j;
            ASSERT_LT(m.parent(j), m.size());
            // Walking up from any joint reaches the root without a cycle.
            int k = j, steps = 0;
            while (k > 0 && steps++ < m.size()) k = m.parent(k);
            EXPECT_EQ(k, 0) << joint_set_name(set) << " joint " << j;
        }
    }
}

TEST(JointMap, DirectJointsAreTheAvatarJoints) {
    const Skeleton& s = default_skeleton();
    const AvatarWorld w = random_pose(s, 7);
    JointMap fb(JointSet::kFB, s), meta(JointSet::kMetaFullBody, s), htc(JointSet::kHTC, s);
    std::array<Vector3f, kMaxSetJoints> p;
    std::array<Quaternionf, kMaxSetJoints> q;
    const std::pair<int, int> fb_pairs[] = {{XR_BODY_JOINT_HIPS_FB, kHips},
                                            {XR_BODY_JOINT_HEAD_FB, kHead},
                                            {XR_BODY_JOINT_NECK_FB, kNeck},
                                            {XR_BODY_JOINT_LEFT_ARM_UPPER_FB, kLeftArm},
                                            {XR_BODY_JOINT_RIGHT_ARM_LOWER_FB, kRightForeArm},
                                            {XR_BODY_JOINT_LEFT_HAND_WRIST_FB, kLeftHand},
                                            {XR_BODY_JOINT_RIGHT_HAND_WRIST_FB, kRightHand}};
    fb.apply(w.p.data(), w.q.data(), p.data(), q.data());
    for (auto [x, a] : fb_pairs) {
        EXPECT_LT((p[x] - w.p[a]).norm(), 1e-6f) << x;
        EXPECT_LT(rotation_angle_between(q[x], w.q[a]), 1e-3f) << x;
        EXPECT_FALSE(fb.derived(x));
    }
    meta.apply(w.p.data(), w.q.data(), p.data(), q.data());
    EXPECT_LT((p[XR_FULL_BODY_JOINT_LEFT_LOWER_LEG_META] - w.p[kLeftLeg]).norm(), 1e-6f);
    EXPECT_LT((p[XR_FULL_BODY_JOINT_RIGHT_FOOT_ANKLE_META] - w.p[kRightFoot]).norm(), 1e-6f);
    EXPECT_LT((p[XR_FULL_BODY_JOINT_RIGHT_FOOT_BALL_META] - w.p[kRightToeBase]).norm(), 1e-6f);
    htc.apply(w.p.data(), w.q.data(), p.data(), q.data());
    EXPECT_LT((p[XR_BODY_JOINT_PELVIS_HTC] - w.p[kHips]).norm(), 1e-6f);
    EXPECT_LT((p[XR_BODY_JOINT_LEFT_KNEE_HTC] - w.p[kLeftLeg]).norm(), 1e-6f);
    EXPECT_LT((p[XR_BODY_JOINT_RIGHT_WRIST_HTC] - w.p[kRightHand]).norm(), 1e-6f);
    EXPECT_LT((p[XR_BODY_JOINT_HEAD_HTC] - w.p[kHead]).norm(), 1e-6f);
}

TEST(JointMap, InterpolatedJointsLieOnTheirBoneAndAreFlagged) {
    const Skeleton& s = default_skeleton();
    const AvatarWorld w = random_pose(s, 11);
    JointMap fb(JointSet::kFB, s);
    std::array<Vector3f, kMaxSetJoints> p;
    std::array<Quaternionf, kMaxSetJoints> q;
    fb.apply(w.p.data(), w.q.data(), p.data(), q.data());
    const Vector3f chest_expected = 0.5f * (w.p[kSpine2] + w.p[kNeck]);
    EXPECT_LT((p[XR_BODY_JOINT_CHEST_FB] - chest_expected).norm(), 1e-6f);
    EXPECT_TRUE(fb.derived(XR_BODY_JOINT_CHEST_FB));
    const Vector3f twist = p[XR_BODY_JOINT_LEFT_HAND_WRIST_TWIST_FB];
    const Vector3f a = w.p[kLeftForeArm], b = w.p[kLeftHand];
    // Distance from the forearm line is zero and the point is between elbow and wrist.
    const float along = (twist - a).dot((b - a).normalized());
    EXPECT_LT(((twist - a) - along * (b - a).normalized()).norm(), 1e-5f);
    EXPECT_GT(along, 0.f);
    EXPECT_LT(along, (b - a).norm());
    EXPECT_TRUE(fb.derived(XR_BODY_JOINT_LEFT_HAND_WRIST_TWIST_FB));
    EXPECT_TRUE(fb.derived(XR_BODY_JOINT_LEFT_HAND_INDEX_TIP_FB));
    EXPECT_TRUE(fb.derived(XR_BODY_JOINT_ROOT_FB));
}

TEST(JointMap, RootIsOnTheFloorUnderTheHipsFacingTheirHeading) {
    const Skeleton& s = default_skeleton();
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    local[kHips] = yaw_quat(0.7f);
    AvatarWorld w;
    forward_kinematics(s, local.data(), Vector3f(1.f, 0.9f, 2.f), w.p.data(), w.q.data());
    JointMap fb(JointSet::kFB, s);
    std::array<Vector3f, kMaxSetJoints> p;
    std::array<Quaternionf, kMaxSetJoints> q;
    fb.apply(w.p.data(), w.q.data(), p.data(), q.data());
    EXPECT_NEAR(p[XR_BODY_JOINT_ROOT_FB].y(), 0.f, 1e-6f);
    EXPECT_NEAR(p[XR_BODY_JOINT_ROOT_FB].x(), 1.f, 1e-6f);
    EXPECT_NEAR(p[XR_BODY_JOINT_ROOT_FB].z(), 2.f, 1e-6f);
    EXPECT_NEAR(heading_of(q[XR_BODY_JOINT_ROOT_FB]), 0.7f, 1e-4f);
}

TEST(JointMap, NeutralHandIsAFistWithTheSkeletonsBoneLengths) {
    const Skeleton& s = default_skeleton();
    JointMap fb(JointSet::kFB, s);
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    AvatarWorld w;
    forward_kinematics(s, local.data(), s.offsets[0], w.p.data(), w.q.data());
    std::array<Vector3f, kMaxSetJoints> p;
    std::array<Quaternionf, kMaxSetJoints> q;
    fb.apply(w.p.data(), w.q.data(), p.data(), q.data());
    const auto& rest = fb.rest_positions();
    for (int side = 0; side < 2; ++side) {
        const int off = side * 26;
        const int wrist = XR_BODY_JOINT_LEFT_HAND_WRIST_FB + off, palm = XR_BODY_JOINT_LEFT_HAND_PALM_FB + off;
        for (int tip : {XR_BODY_JOINT_LEFT_HAND_INDEX_TIP_FB, XR_BODY_JOINT_LEFT_HAND_MIDDLE_TIP_FB,
                        XR_BODY_JOINT_LEFT_HAND_RING_TIP_FB, XR_BODY_JOINT_LEFT_HAND_LITTLE_TIP_FB}) {
            // Curled: tips are much nearer the palm than in the flat rest hand, and below it (palm side).
            EXPECT_LT((p[tip + off] - p[palm]).norm(), 0.7f * (rest[tip + off] - rest[palm]).norm());
            EXPECT_LT(p[tip + off].y(), p[wrist].y());
        }
        // Every hand bone keeps its rest length.
        for (int j = XR_BODY_JOINT_LEFT_HAND_THUMB_METACARPAL_FB + off; j <= XR_BODY_JOINT_LEFT_HAND_LITTLE_TIP_FB + off; ++j) {
            const int par = fb.parent(j);
            EXPECT_NEAR((p[j] - p[par]).norm(), (rest[j] - rest[par]).norm(), 1e-5f) << j;
        }
    }
}

TEST(JointMap, RestSkeletonIsAMirroredTPoseOnTheFloor) {
    const Skeleton tall = default_skeleton().scaled_to_height(1.9f);
    for (JointSet set : kSets) {
        JointMap m(set, tall);
        const auto& r = m.rest_positions();
        float top = 0.f, bottom = 1e9f;
        for (const auto& x : r) {
            top = std::max(top, x.y());
            bottom = std::min(bottom, x.y());
        }
        EXPECT_NEAR(bottom, 0.f, 0.06f) << joint_set_name(set);
        EXPECT_GT(top, 1.5f);
        for (const auto& qq : m.rest_orientations()) EXPECT_NEAR(qq.norm(), 1.f, 1e-5f);
    }
    JointMap fb(JointSet::kFB, tall);
    const auto& r = fb.rest_positions();
    for (int j = XR_BODY_JOINT_LEFT_HAND_PALM_FB; j <= XR_BODY_JOINT_LEFT_HAND_LITTLE_TIP_FB; ++j) {
        const Vector3f l = r[j], rr = r[j + 26];
        EXPECT_NEAR(l.x(), -rr.x(), 1e-5f) << j;
        EXPECT_NEAR(l.y(), rr.y(), 1e-5f);
        EXPECT_NEAR(l.z(), rr.z(), 1e-5f);
        EXPECT_LT(l.x(), -0.5f);  // left hand out at -X in the T-pose
    }
    // The hand scales with the avatar: the middle finger of a 1.9 m avatar is longer than of 1.75 m.
    JointMap small(JointSet::kFB, default_skeleton());
    const auto len = [](const JointMap& m) {
        const auto& x = m.rest_positions();
        return (x[XR_BODY_JOINT_LEFT_HAND_MIDDLE_TIP_FB] - x[XR_BODY_JOINT_LEFT_HAND_MIDDLE_PROXIMAL_FB]).norm();
    };
    EXPECT_NEAR(len(fb) / len(small), 1.9f / 1.75f, 1e-3f);
}
