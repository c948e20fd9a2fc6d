// Synthetic seated head/hand motion for the benchmarks: sample k of a stream at `rate` Hz.
#pragma once
#include <cmath>

#include "estimator/rotation.h"
#include "estimator/tracking.h"

namespace intentbody {

inline TrackingSample frame_sample(int k, double rate) {
    const double t = k / rate;
    TrackingSample s;
    s.t = t;
    const float w = float(std::sin(1.7 * t)), v = float(std::sin(0.6 * t + 1.0));
    s.head.position = Eigen::Vector3f(0.05f * w, 1.2f + 0.03f * v, -0.1f);
    s.head.orientation = yaw_quat(0.3f * w);
    s.left.position = Eigen::Vector3f(-0.3f + 0.1f * v, 1.0f + 0.2f * w, -0.4f);
    s.right.position = Eigen::Vector3f(0.3f, 1.0f - 0.2f * w, -0.4f + 0.1f * v);
    s.flags = kAllValid;
    return s;
}

}  // namespace intentbody
