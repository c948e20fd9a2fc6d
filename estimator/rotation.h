// Rotation conversions shared by features, networks, BVH and metrics.
// Conventions: Eigen quaternions (w, x, y, z internally), right-handed, active rotations.
// Axis-angle vectors are axis * angle with angle in [0, pi]. The 6-D representation is the
// first two columns of the rotation matrix (Zhou et al. 2019), stored column-major: c0, c1.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace intentbody {

template <typename S>
Eigen::Quaternion<S> quat_from_axis_angle(const Eigen::Matrix<S, 3, 1>& v) {
    const S angle = v.norm();
    if (!(angle > S(1e-8))) {  // also catches NaN: identity
        // First-order expansion keeps small rotations smooth and exactly differentiable at 0.
        Eigen::Quaternion<S> q(S(1), v.x() * S(0.5), v.y() * S(0.5), v.z() * S(0.5));
        q.normalize();
        return q;
    }
    const S half = angle * S(0.5);
    const S s = std::sin(half) / angle;
    return Eigen::Quaternion<S>(std::cos(half), v.x() * s, v.y() * s, v.z() * s);
}

template <typename S>
Eigen::Matrix<S, 3, 1> axis_angle_from_quat(Eigen::Quaternion<S> q) {
    q.normalize();
    if (q.w() < S(0)) q.coeffs() = -q.coeffs();  // shortest arc: angle in [0, pi]
    const Eigen::Matrix<S, 3, 1> xyz = q.vec();
    const S sin_half = xyz.norm();
    if (!(sin_half > S(1e-8))) return xyz * S(2);  // small angle: 2 * vec
    // atan2 is accurate both near 0 and near pi (acos(w) is not).
    const S angle = S(2) * std::atan2(sin_half, q.w());
    return xyz * (angle / sin_half);
}

template <typename S>
Eigen::Matrix<S, 6, 1> sixd_from_quat(const Eigen::Quaternion<S>& q) {
    const Eigen::Matrix<S, 3, 3> m = q.normalized().toRotationMatrix();
    Eigen::Matrix<S, 6, 1> out;
    out << m.col(0), m.col(1);
    return out;
}

// Gram-Schmidt on the two columns; degenerate input (zero or parallel columns) gives identity.
template <typename S>
Eigen::Quaternion<S> quat_from_sixd(const Eigen::Matrix<S, 6, 1>& d) {
    Eigen::Matrix<S, 3, 1> a = d.template head<3>();
    Eigen::Matrix<S, 3, 1> b = d.template tail<3>();
    const S na = a.norm();
    if (!(na > S(1e-8))) return Eigen::Quaternion<S>::Identity();
    a /= na;
    b -= a * a.dot(b);
    const S nb = b.norm();
    if (!(nb > S(1e-8))) return Eigen::Quaternion<S>::Identity();
    b /= nb;
    Eigen::Matrix<S, 3, 3> m;
    m.col(0) = a;
    m.col(1) = b;
    m.col(2) = a.cross(b);
    return Eigen::Quaternion<S>(m).normalized();
}

// Angle in radians between two rotations, in [0, pi].
template <typename S>
S rotation_angle_between(const Eigen::Quaternion<S>& a, const Eigen::Quaternion<S>& b) {
    const S d = std::abs(a.normalized().dot(b.normalized()));
    return S(2) * std::acos(std::min(S(1), d));
}

// Heading (yaw about +Y) of a rotation, radians; 0 when its forward (-Z) axis points along -Z.
template <typename S>
S heading_of(const Eigen::Quaternion<S>& q) {
    const Eigen::Matrix<S, 3, 1> fwd = q * Eigen::Matrix<S, 3, 1>(0, 0, -1);
    return std::atan2(-fwd.x(), -fwd.z());
}

// An angle wrapped into (-pi, pi].
template <typename S>
S wrap_angle(S a) {
    constexpr S pi = std::numbers::pi_v<S>;
    while (a > pi) a -= S(2) * pi;
    while (a <= -pi) a += S(2) * pi;
    return a;
}

template <typename S>
Eigen::Quaternion<S> yaw_quat(S yaw) {
    return Eigen::Quaternion<S>(Eigen::AngleAxis<S>(yaw, Eigen::Matrix<S, 3, 1>::UnitY()));
}

}  // namespace intentbody
