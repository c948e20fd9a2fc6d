// Acclaim ASF/AMC (motion/asf_amc.h): the bytes up to the first line "---amc---" are an ASF
// skeleton (parse_asf), the rest its AMC motion (amc_to_bvh, 120 fps as for CMU and HDM05); a
// motion that converts is walked as the tools use it (forward kinematics of its first frame) and
// written as BVH. std::runtime_error is the documented refusal; anything else escaping is a bug.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "motion/asf_amc.h"
#include "motion/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    static const std::string kSeparator = "\n---amc---\n";
    const size_t cut = input.find(kSeparator);
    const std::string asf_text = input.substr(0, cut);
    intentbody::AsfSkeleton asf;
    try {
        asf = intentbody::parse_asf(asf_text, "fuzz.asf");
    } catch (const std::runtime_error&) {
        return 0;
    }
    if (cut == std::string::npos) return 0;
    intentbody::Bvh bvh;
    try {
        bvh = intentbody::amc_to_bvh(asf, input.substr(cut + kSeparator.size()), "fuzz.amc", 120.0, "fuzz.asf");
    } catch (const std::runtime_error&) {
        return 0;
    }
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Quaterniond> orientations;
    intentbody::bvh_forward_kinematics(bvh, bvh.num_frames() > 0 ? 0 : -1, positions, orientations);
    (void)intentbody::format_bvh(bvh);
    return 0;
}
