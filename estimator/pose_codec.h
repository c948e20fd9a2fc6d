// The one place that turns poses into network vectors and back (pose network output, root
// network input, training targets).
//
// Pose vector: joints * 3 (axis-angle, the published 75-D output) or joints * 6 (6-D, Zhou et al.,
// columns c0 then c1 of the rotation matrix), joint after joint in skeleton order. Joint 0 (Hips)
// is expressed relative to the body heading frame: hips_in_vector = yaw_quat(-body_yaw) * hips_world,
// so the pose does not depend on which way the user's seat faces. Other joints are local rotations.
//
// Root vector (root network output, 3 per model frame), by the model's root_output:
//  - "step": (dx, y, dz). dx, dz = horizontal Hips displacement since the previous model frame,
//    expressed in the body heading frame (x right, z backward, as OpenXR); the estimator sums them.
//  - "seat_offset": (x, y, z). x, z = where the Hips are relative to the body frame's origin (the
//    seat), in the body heading frame; nothing is summed, so nothing drifts. For seated intent,
//    where every intended motion happens around the seat.
// In both, y = absolute Hips height above the floor.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/model.h"

namespace intentbody {

inline constexpr int kRootDims = 3;

// 3 * joints for axis-angle, 6 * joints for 6-D.
int pose_dims(RotationRep rep, int joints);

// `local_rotations[0]` must already be relative to the body heading (see hips_in_body_frame).
// Writes pose_dims(rep, joints) floats. No allocation.
void encode_pose(RotationRep rep, const Eigen::Quaternionf* local_rotations, int joints, float* out);
// Inverse of encode_pose; non-finite or degenerate entries decode to identity. No allocation.
void decode_pose(RotationRep rep, const float* in, int joints, Eigen::Quaternionf* out_rotations);

// Hips world rotation <-> Hips rotation in the body heading frame.
Eigen::Quaternionf hips_in_body_frame(const Eigen::Quaternionf& hips_world, float body_yaw);
Eigen::Quaternionf hips_in_world(const Eigen::Quaternionf& hips_in_body, float body_yaw);

// (dx, y, dz) from two consecutive Hips world positions; body_yaw is the heading of the body frame.
Eigen::Vector3f encode_root_step(const Eigen::Vector3f& prev_hips_pos, const Eigen::Vector3f& hips_pos,
                                 float body_yaw);
// The next Hips world position from the previous one and a (dx, y, dz) step.
Eigen::Vector3f apply_root_step(const Eigen::Vector3f& prev_hips_pos, const Eigen::Vector3f& step,
                                float body_yaw);
// (x, y, z) of the Hips relative to the body frame at `origin` (on the floor) with heading body_yaw,
// and back.
Eigen::Vector3f encode_root_offset(const Eigen::Vector3f& hips_pos, const Eigen::Vector3f& origin, float body_yaw);
Eigen::Vector3f decode_root_offset(const Eigen::Vector3f& offset, const Eigen::Vector3f& origin, float body_yaw);

}  // namespace intentbody
