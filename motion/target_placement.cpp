#include "motion/target_placement.h"

#include "estimator/rotation.h"

namespace intentbody {

Eigen::Vector3f TargetPlacement::apply(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f d = yaw_quat(yaw) * Eigen::Vector3f(p.x() - pivot.x(), p.y(), p.z() - pivot.z());
    return Eigen::Vector3f(d.x() + origin.x(), d.y(), d.z() + origin.z());
}

Eigen::Quaternionf TargetPlacement::apply(const Eigen::Quaternionf& hips_world) const {
    return (yaw_quat(yaw) * hips_world).normalized();
}

bool target_in_room_frame(const DatasetClip& clip) { return clip.mode == "direct"; }

TargetPlacement placement_for(const DatasetClip& clip, const SeatFrame& first_seat) {
    TargetPlacement p;
    if (target_in_room_frame(clip) || clip.target.num_frames() == 0) return p;
    const Eigen::Vector3f hips0 = clip.target.root[0];
    p.yaw = first_seat.yaw - heading_of(clip.target.frame_rotations(0)[0]);
    p.pivot = Eigen::Vector3f(hips0.x(), 0.f, hips0.z());
    p.origin = Eigen::Vector3f(first_seat.origin.x(), 0.f, first_seat.origin.z());
    return p;
}

}  // namespace intentbody
