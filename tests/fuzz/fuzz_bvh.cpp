// BVH (motion/bvh.h): parse_bvh on the bytes; a file it accepts is also walked as the tools use it
// (forward kinematics of the rest pose and of the first and last frames, a frame range) and written
// out with format_bvh, which parse_bvh must read back with the same joints and frames.
// std::runtime_error is the documented refusal; anything else escaping is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "motion/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    intentbody::Bvh bvh;
    try {
        bvh = intentbody::parse_bvh(text, "fuzz.bvh");
    } catch (const std::runtime_error&) {
        return 0;
    }
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Quaterniond> orientations;
    intentbody::bvh_forward_kinematics(bvh, -1, positions, orientations);
    if (bvh.num_frames() > 0) {
        intentbody::bvh_forward_kinematics(bvh, 0, positions, orientations);
        intentbody::bvh_forward_kinematics(bvh, bvh.num_frames() - 1, positions, orientations);
        (void)intentbody::bvh_frames(bvh, 1, bvh.num_frames());
    }
    const intentbody::Bvh again = intentbody::parse_bvh(intentbody::format_bvh(bvh), "fuzz.bvh (written)");
    if (again.joints.size() != bvh.joints.size() || again.num_frames() != bvh.num_frames() ||
        again.num_channels != bvh.num_channels)
        std::abort();  // format_bvh wrote another motion than it was given
    return 0;
}
