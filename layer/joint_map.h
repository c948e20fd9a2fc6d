// From the 25-joint avatar (estimator/skeleton.h) to the joint sets apps ask for:
// XR_FB_body_tracking (70), XR_META_body_tracking_full_body (84) and XR_HTC_body_tracking (26).
// Every target joint is one rule over the avatar's world poses:
//   position    = lerp(p[a], p[b], t) + q[a] * offset
//   orientation = q[a] * rotation
// so a joint the avatar has (direct) is a = b, t = 0; a joint between two avatar joints
// (CHEST, SCAPULA, WRIST_TWIST, ...) lies on the segment of a; hand and finger joints are fixed
// offsets from the wrist taken from a neutral hand (a loose fist around a controller). The ROOT
// joint is the hips' floor projection with the hips' heading. See docs/body-tracking.md.
// Orientation convention: in the rest T-pose every joint has the identity orientation of the
// avatar frame (OpenXR: +Y up, -Z forward, the avatar's left side at -X).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "estimator/skeleton.h"

namespace intentbody::layer {

enum class JointSet : uint8_t { kFB, kMetaFullBody, kHTC };
inline constexpr int kMaxSetJoints = 84;

int joint_count(JointSet set);
const char* joint_set_name(JointSet set);

// How a target joint's pose is obtained (also what the docs table reports).
enum class JointSource : uint8_t {
    kDirect,        // an avatar joint
    kInterpolated,  // along an avatar bone (no avatar counterpart)
    kHand,          // emulated neutral hand, rigid on the wrist
    kRoot,          // floor projection of the hips
};

struct JointRule {
    JointSource source = JointSource::kDirect;
    int a = 0, b = 0;  // avatar joints
    float t = 0.f;     // lerp factor from a to b
    Eigen::Vector3f offset = Eigen::Vector3f::Zero();           // in a's frame (already scaled)
    Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();  // relative to a
};

class JointMap {
public:
    // `avatar` is the (user-scaled) skeleton the estimator drives; the hand scales with it.
    JointMap(JointSet set, const Skeleton& avatar);

    JointSet set() const { return set_; }
    int size() const { return int(rules_.size()); }
    const JointRule& rule(int joint) const { return rules_[joint]; }
    // True for joints that are not estimated but derived (interpolated, emulated hand, root).
    bool derived(int joint) const { return rules_[joint].source != JointSource::kDirect; }
    int parent(int joint) const { return parents_[joint]; }  // -1 for the set's root

    // Maps avatar world poses (kNumAvatarJoints each) to the set's joints (size() each).
    // Per-frame: no allocation, never throws.
    void apply(const Eigen::Vector3f* avatar_p, const Eigen::Quaternionf* avatar_q, Eigen::Vector3f* out_p,
               Eigen::Quaternionf* out_q) const;

    // The set's T-pose skeleton in the body frame (root on the floor at the origin, facing -Z),
    // with the hand open and flat (the same bone lengths as the neutral hand).
    const std::vector<Eigen::Vector3f>& rest_positions() const { return rest_p_; }
    const std::vector<Eigen::Quaternionf>& rest_orientations() const { return rest_q_; }

private:
    JointSet set_;
    std::vector<JointRule> rules_;
    std::vector<int> parents_;
    std::vector<Eigen::Vector3f> rest_p_;
    std::vector<Eigen::Quaternionf> rest_q_;
};

}  // namespace intentbody::layer
