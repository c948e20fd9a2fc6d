// The avatar skeleton (data: names, parents, rest offsets) and forward kinematics.
// Frame: OpenXR convention, metres, +Y up, -Z forward, +X to the avatar's right (its left side
// is at -X). The rest pose is a T-pose standing on the floor (y = 0).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace intentbody {

// Indices of the default 25-joint avatar (the order of default_skeleton()).
enum AvatarJoint : int {
    kHips, kSpine, kSpine1, kSpine2, kNeck, kHead, kHeadTopEnd,
    kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand,
    kRightShoulder, kRightArm, kRightForeArm, kRightHand,
    kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase, kLeftToeEnd,
    kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase, kRightToeEnd,
    kAvatarJointCount
};
inline constexpr int kNumAvatarJoints = kAvatarJointCount;  // 25

struct Skeleton {
    std::vector<std::string> names;
    std::vector<int> parents;               // -1 for the root; parents[j] < j
    std::vector<Eigen::Vector3f> offsets;   // rest offset from the parent (root: rest position)

    int size() const { return static_cast<int>(names.size()); }
    int index_of(std::string_view name) const;  // -1 when absent
    // Height of the highest joint above the floor in the rest pose (the avatar's height).
    float height() const;
    Skeleton scaled(float factor) const;
    Skeleton scaled_to_height(float height_m) const { return scaled(height_m / height()); }
    // Throws std::invalid_argument naming the first problem (sizes, parent order, finite offsets).
    void validate() const;
};

// The default avatar: 25 joints, 1.75 m tall.
const Skeleton& default_skeleton();

// World positions and orientations from local joint rotations. `root_position` is the root
// joint's world position. Outputs must hold skeleton.size() entries. Does not allocate.
void forward_kinematics(const Skeleton& skeleton, const Eigen::Quaternionf* local_rotations,
                        const Eigen::Vector3f& root_position, Eigen::Vector3f* out_positions,
                        Eigen::Quaternionf* out_orientations);

// Same joints, parents and rest offsets (each within 1e-5 m).
bool same_skeleton(const Skeleton& a, const Skeleton& b);

// Rest-pose world positions (all local rotations identity, root at its rest offset).
std::vector<Eigen::Vector3f> rest_positions(const Skeleton& skeleton);

// Where the trackers sit on the avatar (at the default 1.75 m size; scale with the body): the HMD
// pose point in the Head joint's frame (~10 cm above and in front of it, between the eyes) and
// each controller's grip point in its wrist's frame (in the palm, 7 cm beyond the wrist along the
// hand and 1 cm towards the palm). One convention for everything that relates tracked points to
// joints (the operator simulator, the features, the estimator's head and hand fitting).
inline Eigen::Vector3f hmd_offset() { return {0.f, 0.08f, -0.07f}; }
inline Eigen::Vector3f grip_offset(bool left) { return {left ? -0.07f : 0.07f, -0.01f, 0.f}; }

// A controller's orientation is the OpenXR grip pose's (specification, "Standard pose
// identifiers"): +X normal to the palm, away from it in the left hand and into it in the right;
// -Z through the tube of the closed fingers, from the little finger to the thumb; +Y completing
// the right-handed frame. With the arms spread palms down, -Z points forward and +Y along the arm
// towards the shoulder. The wrist joint's frame is the room's in the avatar's T-pose (palms down,
// left arm along -X), so the grip frame is the wrist's turned a quarter turn about its Z: -90
// degrees in the left hand, +90 in the right. grip = wrist * grip_in_wrist(left).
inline Eigen::Quaternionf grip_in_wrist(bool left) {
    constexpr float h = 0.70710678118654752f;  // cos(45 deg) = sin(45 deg): a quarter turn
    return left ? Eigen::Quaternionf(h, 0.f, 0.f, -h) : Eigen::Quaternionf(h, 0.f, 0.f, h);
}
// The grip orientation of a controller held in a hand whose wrist joint has world orientation
// `wrist`, and back. Norm-preserving (no normalisation), so a bad quaternion stays detectable.
inline Eigen::Quaternionf grip_from_wrist(const Eigen::Quaternionf& wrist, bool left) {
    return wrist * grip_in_wrist(left);
}
inline Eigen::Quaternionf wrist_from_grip(const Eigen::Quaternionf& grip, bool left) {
    return grip * grip_in_wrist(left).conjugate();
}

}  // namespace intentbody
