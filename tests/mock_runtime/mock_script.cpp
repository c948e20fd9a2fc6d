#include "mock_script.h"

#include <algorithm>
#include <cmath>

#include "estimator/skeleton.h"

namespace mock {

using intentbody::Pose;
using intentbody::TrackingSample;

void Script::load(const std::string& csv_path, bool loop) {
    loop_ = loop;
    rec_ = csv_path.empty() ? intentbody::Recording{} : intentbody::read_recording(csv_path);
}

TrackingSample procedural_sample(double t) {
    TrackingSample s;
    s.t = t;
    s.flags = intentbody::kAllValid;
    const float yaw = 0.4f * std::sin(0.5f * float(t));
    const float pitch = 0.15f * std::sin(0.7f * float(t));
    s.head.position = Eigen::Vector3f(0.05f * std::sin(0.3f * float(t)), 1.25f, 0.0f);
    s.head.orientation = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()) * Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitX());
    const float a = float(t) * 1.3f;
    s.left.position = Eigen::Vector3f(-0.25f + 0.1f * std::cos(a), 0.95f + 0.1f * std::sin(a), -0.3f);
    s.right.position = Eigen::Vector3f(0.25f + 0.1f * std::cos(-a), 0.95f + 0.1f * std::sin(-a), -0.3f);
    // Grip poses (OpenXR's grip frame, estimator/skeleton.h) of wrists rocking about the forward axis.
    s.left.orientation = intentbody::grip_from_wrist(
        Eigen::Quaternionf(Eigen::AngleAxisf(0.3f * std::sin(a), Eigen::Vector3f::UnitZ())), true);
    s.right.orientation = intentbody::grip_from_wrist(
        Eigen::Quaternionf(Eigen::AngleAxisf(-0.3f * std::sin(a), Eigen::Vector3f::UnitZ())), false);
    return s;
}

TrackingSample Script::at(double t) const {
    t = std::max(t, 0.0);
    if (procedural()) return procedural_sample(t);
    const auto& v = rec_.samples;
    const double t0 = v.front().t, t1 = v.back().t;
    double u = t0 + t;
    if (u >= t1) {
        if (!loop_ || t1 <= t0) return v.back();
        u = t0 + std::fmod(u - t0, t1 - t0);
    }
    auto it = std::upper_bound(v.begin(), v.end(), u, [](double x, const TrackingSample& s) { return x < s.t; });
    if (it == v.begin()) return v.front();
    if (it == v.end()) return v.back();
    const TrackingSample& a = *(it - 1);
    const TrackingSample& b = *it;
    const double span = b.t - a.t;
    const float w = span > 0 ? float((u - a.t) / span) : 0.0f;
    TrackingSample s;
    s.t = t;
    s.flags = a.flags & b.flags;
    auto mix = [w](const Pose& p, const Pose& q) {
        Pose r;
        r.position = p.position + w * (q.position - p.position);
        r.orientation = p.orientation.slerp(w, q.orientation).normalized();
        return r;
    };
    s.head = mix(a.head, b.head);
    s.left = mix(a.left, b.left);
    s.right = mix(a.right, b.right);
    return s;
}

}  // namespace mock
