// One tracking sample: head and both hands at one time, in the base space (OpenXR convention:
// metres, +Y up, -Z forward, floor at y = 0). The unit every part passes around: the layer
// produces them, recordings store them, the mock runtime replays them, features consume them.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace intentbody {

struct Pose {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();
    Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
};

enum TrackingFlags : uint32_t {
    kHeadValid = 1u,
    kLeftValid = 2u,
    kRightValid = 4u,
    kAllValid = 7u,
};

struct TrackingSample {
    double t = 0.0;  // seconds
    Pose head, left, right;
    uint32_t flags = 0;  // TrackingFlags
};

}  // namespace intentbody
