// Avatar pose from world-space targets: the shared back end of BVH retargeting and of the
// parametric motion generator. Orientation targets set the joints' world orientations (missing
// ones along the spine are interpolated); position targets for the head, the wrists and the
// ankles are then met by CCD on the spine and analytic two-bone IK on the limbs, with the
// elbows/knees bending towards optional pole targets. Setup-time code: it may allocate.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "estimator/skeleton.h"

namespace intentbody {

struct PoseTargets {
    Eigen::Vector3f hips_position = Eigen::Vector3f::Zero();
    // World orientation per avatar joint (identity = the joint as in the avatar's T-pose).
    std::array<Eigen::Quaternionf, kNumAvatarJoints> world{};
    std::array<bool, kNumAvatarJoints> has_world{};
    // World positions: kHead, kLeftHand, kRightHand, kLeftFoot, kRightFoot are end effectors;
    // kLeftForeArm, kRightForeArm, kLeftLeg, kRightLeg are poles (elbow/knee bend towards them).
    std::array<Eigen::Vector3f, kNumAvatarJoints> position{};
    std::array<bool, kNumAvatarJoints> has_position{};
    // When >= 0, position[j] is an offset from that avatar joint as solved so far (e.g. a wrist
    // relative to the shoulder joint), resolved when joint j's chain is solved.
    std::array<int, kNumAvatarJoints> relative_to = filled(-1);

    void set_world(int j, const Eigen::Quaternionf& q) { world[j] = q.normalized(), has_world[j] = true; }
    void set_position(int j, const Eigen::Vector3f& p, int relative = -1) {
        position[j] = p, has_position[j] = true, relative_to[j] = relative;
    }

private:
    static std::array<int, kNumAvatarJoints> filled(int v) {
        std::array<int, kNumAvatarJoints> a;
        a.fill(v);
        return a;
    }
};

// Writes kNumAvatarJoints local rotations. `skeleton` must have the avatar's joint set.
// `out_resolved` (optional, kNumAvatarJoints entries) receives the world position targets as
// resolved (relative ones added to their joint), for checking how well they were met.
void solve_pose(const Skeleton& skeleton, const PoseTargets& targets, Eigen::Quaternionf* out_local,
                Eigen::Vector3f* out_resolved = nullptr);

// The end effectors whose positions solve_pose tries to meet.
inline constexpr int kEndEffectors[5] = {kHead, kLeftHand, kRightHand, kLeftFoot, kRightFoot};

}  // namespace intentbody
