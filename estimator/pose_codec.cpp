#include "estimator/pose_codec.h"

#include <cmath>

#include "estimator/rotation.h"

namespace intentbody {

int pose_dims(RotationRep rep, int joints) { return joints * (rep == RotationRep::kSixD ? 6 : 3); }

void encode_pose(RotationRep rep, const Eigen::Quaternionf* q, int joints, float* out) {
    for (int j = 0; j < joints; ++j) {
        if (rep == RotationRep::kSixD) {
            Eigen::Map<Eigen::Matrix<float, 6, 1>>(out + 6 * j) = sixd_from_quat(q[j]);
        } else {
            Eigen::Map<Eigen::Vector3f>(out + 3 * j) = axis_angle_from_quat(q[j]);
        }
    }
}

void decode_pose(RotationRep rep, const float* in, int joints, Eigen::Quaternionf* out) {
    for (int j = 0; j < joints; ++j) {
        if (rep == RotationRep::kSixD) {
            const Eigen::Matrix<float, 6, 1> d = Eigen::Map<const Eigen::Matrix<float, 6, 1>>(in + 6 * j);
            out[j] = d.allFinite() ? quat_from_sixd(d) : Eigen::Quaternionf::Identity();
        } else {
            const Eigen::Vector3f v = Eigen::Map<const Eigen::Vector3f>(in + 3 * j);
            out[j] = v.allFinite() ? quat_from_axis_angle(v) : Eigen::Quaternionf::Identity();
        }
    }
}

Eigen::Quaternionf hips_in_body_frame(const Eigen::Quaternionf& hips_world, float body_yaw) {
    return (yaw_quat(-body_yaw) * hips_world).normalized();
}

Eigen::Quaternionf hips_in_world(const Eigen::Quaternionf& hips_in_body, float body_yaw) {
    return (yaw_quat(body_yaw) * hips_in_body).normalized();
}

Eigen::Vector3f encode_root_step(const Eigen::Vector3f& prev, const Eigen::Vector3f& cur, float body_yaw) {
    const Eigen::Vector3f d(cur.x() - prev.x(), 0.f, cur.z() - prev.z());
    Eigen::Vector3f local = yaw_quat(-body_yaw) * d;
    return {local.x(), cur.y(), local.z()};
}

Eigen::Vector3f apply_root_step(const Eigen::Vector3f& prev, const Eigen::Vector3f& step, float body_yaw) {
    const Eigen::Vector3f d = yaw_quat(body_yaw) * Eigen::Vector3f(step.x(), 0.f, step.z());
    return {prev.x() + d.x(), step.y(), prev.z() + d.z()};
}

Eigen::Vector3f encode_root_offset(const Eigen::Vector3f& hips, const Eigen::Vector3f& origin, float body_yaw) {
    const Eigen::Vector3f local = yaw_quat(-body_yaw) * Eigen::Vector3f(hips.x() - origin.x(), 0.f, hips.z() - origin.z());
    return {local.x(), hips.y(), local.z()};
}

Eigen::Vector3f decode_root_offset(const Eigen::Vector3f& offset, const Eigen::Vector3f& origin, float body_yaw) {
    const Eigen::Vector3f d = yaw_quat(body_yaw) * Eigen::Vector3f(offset.x(), 0.f, offset.z());
    return {origin.x() + d.x(), offset.y(), origin.z() + d.z()};
}

}  // namespace intentbody
