// XrPosef <-> Eigen and pose composition for the mock.
#pragma once
#include <openxr/openxr.h>

#include <Eigen/Geometry>

#include "estimator/tracking.h"

namespace mock {

inline Eigen::Isometry3d to_iso(const XrPosef& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z).normalized().toRotationMatrix();
    t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return t;
}
inline Eigen::Isometry3d to_iso(const intentbody::Pose& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = p.orientation.cast<double>().normalized().toRotationMatrix();
    t.translation() = p.position.cast<double>();
    return t;
}
inline XrPosef to_pose(const Eigen::Isometry3d& t) {
    const Eigen::Quaterniond q(t.linear());
    XrPosef p;
    p.orientation = {float(q.x()), float(q.y()), float(q.z()), float(q.w())};
    p.position = {float(t.translation().x()), float(t.translation().y()), float(t.translation().z())};
    return p;
}
inline bool pose_finite_unit(const XrPosef& p) {
    const float v[7] = {p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
                        p.orientation.w};
    for (float x : v)
        if (!(x == x) || x > 1e30f || x < -1e30f) return false;
    const float n = v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6];
    return n > 0.99f && n < 1.01f;
}

}  // namespace mock
