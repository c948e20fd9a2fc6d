// Synthetic head/hand motion for the benchmarks: sample k of a stream at `rate` Hz, the head
// around `head_y` (1.2 m: seated; about 1.6 m: a standing user, whose head moves under 10 cm/s).
#pragma once
#include <cmath>

#include "estimator/rotation.h"
#include "estimator/tracking.h"

namespace intentbody {

inline TrackingSample frame_sample(int k, double rate, float head_y = 1.2f) {
    const double t = k / rate;
    TrackingSample s;
    s.t = t;
    const float w = float(std::sin(1.7 * t)), v = float(std::sin(0.6 * t + 1.0));
    const float dy = head_y - 1.2f;
    s.head.position = Eigen::Vector3f(0.05f * w, head_y + 0.03f * v, -0.1f);
    s.head.orientation = yaw_quat(0.3f * w);
    s.left.position = Eigen::Vector3f(-0.3f + 0.1f * v, 1.0f + dy + 0.2f * w, -0.4f);
    s.right.position = Eigen::Vector3f(0.3f, 1.0f + dy - 0.2f * w, -0.4f + 0.1f * v);
    s.flags = kAllValid;
    return s;
}

}  // namespace intentbody
