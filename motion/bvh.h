// BVH motion files: parse (any skeleton; 3- or 6-channel joints, any rotation order), write, and
// forward kinematics on the file's own skeleton. Units are whatever the file uses.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace intentbody {

enum class BvhChannel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
    std::string name;
    int parent = -1;  // index into Bvh::joints, -1 for the root; parents come first
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<BvhChannel> channels;
    int first_channel = 0;  // index of this joint's first value on a frame line
    bool has_end_site = false;
    Eigen::Vector3d end_site = Eigen::Vector3d::Zero();
};

struct Bvh {
    std::vector<BvhJoint> joints;
    double frame_time = 1.0 / 30.0;
    int num_channels = 0;
    std::vector<double> values;  // frame-major: values[f * num_channels + c]

    int num_frames() const { return num_channels ? static_cast<int>(values.size() / num_channels) : 0; }
    double fps() const { return 1.0 / frame_time; }
    int index_of(const std::string& name) const;  // -1 when absent
    const double* frame(int f) const { return values.data() + size_t(f) * num_channels; }
};

// Throws std::runtime_error "NAME:LINE: reason" (missing HIERARCHY/MOTION, bad channel counts,
// unknown channel names, wrong number of values on a frame line, non-finite values, ...).
Bvh parse_bvh(const std::string& text, const std::string& name = "<text>");
Bvh read_bvh(const std::string& path);
std::string format_bvh(const Bvh& bvh);
void write_bvh(const std::string& path, const Bvh& bvh);

// Local rotation and translation of joint j at frame f from its channels (rotation channels in
// file order compose left to right: "Zrotation Xrotation Yrotation" = Rz * Rx * Ry).
Eigen::Quaterniond bvh_local_rotation(const Bvh& bvh, int joint, const double* frame_values);
// World positions and orientations of every joint at frame f (f = -1: the rest pose, all channels 0).
void bvh_forward_kinematics(const Bvh& bvh, int frame, std::vector<Eigen::Vector3d>& out_positions,
                            std::vector<Eigen::Quaterniond>& out_orientations);

// Frames [first, first + count) only (e.g. to drop an added T-pose frame 0).
Bvh bvh_frames(const Bvh& bvh, int first, int count);

}  // namespace intentbody
