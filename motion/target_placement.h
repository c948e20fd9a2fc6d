// Where the target is in the room: in direct mode the user performs the motion, so the target is
// already in the recording's room frame and is used as is. For seated intent (any other mode) the
// target motion is what the user asks of the avatar, so it is placed where the estimator puts the
// avatar: its first-frame Hips turned to the first seat frame's yaw and moved horizontally onto
// the seat origin (TargetPlacement).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/features.h"
#include "motion/dataset.h"

namespace intentbody {

// A rigid yaw + horizontal shift applied to a target clip.
struct TargetPlacement {
    float yaw = 0.f;                                    // added heading, radians about +Y
    Eigen::Vector3f pivot = Eigen::Vector3f::Zero();    // turned about this (y = 0) ...
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();   // ... and moved here (y = 0)
    Eigen::Vector3f apply(const Eigen::Vector3f& p) const;
    Eigen::Quaternionf apply(const Eigen::Quaternionf& hips_world) const;
};
bool target_in_room_frame(const DatasetClip& clip);  // mode "direct"
TargetPlacement placement_for(const DatasetClip& clip, const SeatFrame& first_seat);

}  // namespace intentbody
