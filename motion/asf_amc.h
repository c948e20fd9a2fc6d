// Acclaim ASF (skeleton) + AMC (motion), as CMU and HDM05 publish them, read into the project's
// Bvh exactly as shared/data/mocap's `cmu_amc2bvh/` and `hdm05_amc2bvh/` conversions represent the
// same files, so the built-in "asf" joint map and retarget() work on it unchanged:
// - one BVH joint per ASF bone, named as in the ASF, plus `root`; joints in depth-first order of
//   the :hierarchy (children in the order listed there), parents first;
// - a joint sits at the START of its bone: OFFSET = parent bone length x direction (0 for the
//   root's children), `root` OFFSET = the ASF root position; leaf bones get an End Site at their
//   end (bone length x direction);
// - centimetres: ASF lengths and translations x 2.54 / (`:units length`), i.e. `length 0.45`
//   (CMU, HDM05) means 1 unit = 1/0.45 inch;
// - channels: root Xposition Yposition Zposition Zrotation Yrotation Xrotation, every other joint
//   Zrotation Yrotation Xrotation (R = Rz Ry Rx), bones without dof included (constant 0). The
//   local rotation is C M C^-1: C from the bone's `axis` (in its order), M from the AMC values in
//   the `dof` order (root: `orientation` and `order`); a rotation order lists rotations in the
//   order they are applied ("XYZ": R = Rz Ry Rx). Euler angles are continuous in time (no
//   +-360 jumps); AMC values are first wrapped into [-180, 180) degrees;
// - bones with tx/ty/tz dofs (or whose parent has an `l` dof) also get Xposition Yposition
//   Zposition channels (the translation C t in the parent's frame, plus the parent's length
//   change along its direction); a leaf bone with an `l` dof gets an extra joint NAME_end (3
//   position channels) in place of its End Site;
// - frame 0 of the Bvh is the AMC's first frame (AMC frames are numbered, usually from 1, and
//   must be consecutive); AMC carries no frame rate: `fps` (CMU and HDM05 capture at 120).
// Errors are std::runtime_error "FILE:LINE: what was found, what was expected".
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "motion/bvh.h"

namespace intentbody {

enum class AsfDof { kRx, kRy, kRz, kTx, kTy, kTz, kL };

struct AsfBone {
    std::string name;
    int parent = -1;                                     // index into AsfSkeleton::bones, -1 = root
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit vector in the ASF's global frame
    double length = 0;                                   // ASF length units
    Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();  // C (from `axis a b c ORDER`)
    std::vector<AsfDof> dofs;                            // AMC value order
};

struct AsfSkeleton {
    double length_unit = 1.0;  // `:units length`: file lengths are inches x this
    double mass_unit = 1.0;    // `:units mass` (read and checked, not used)
    bool degrees = true;       // `:units angle deg|rad` (AMC values follow :DEGREES/:RADIANS if given)
    std::vector<AsfDof> root_order = {AsfDof::kTx, AsfDof::kTy, AsfDof::kTz, AsfDof::kRx, AsfDof::kRy, AsfDof::kRz};
    Eigen::Matrix3d root_axis = Eigen::Matrix3d::Identity();  // C of the root (`orientation` in `axis` order)
    Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // ASF length units
    std::vector<AsfBone> bones;  // depth-first order of the hierarchy, parents first

    double cm_per_unit() const { return 2.54 / length_unit; }
    int index_of(const std::string& bone) const;  // -1 when absent
};

// Bounds on what a file can make the reader allocate: bones of a skeleton, nesting depth (as BVH),
// and Bvh values per byte of AMC text (a real AMC needs > 5 bytes per value it yields).
inline constexpr int kMaxAsfBones = 1000;
inline constexpr int kMaxAsfDepth = 256;
inline constexpr double kMaxAmcValuesPerByte = 2.0;

AsfSkeleton parse_asf(const std::string& text, const std::string& name = "<asf>");
AsfSkeleton read_asf(const std::string& path);

// `asf_name` is only used to name the skeleton in errors about unknown bones.
Bvh amc_to_bvh(const AsfSkeleton& asf, const std::string& amc_text, const std::string& amc_name = "<amc>",
               double fps = 120.0, const std::string& asf_name = "the ASF");
Bvh read_asf_amc(const std::string& asf_path, const std::string& amc_path, double fps = 120.0);

// The skeleton of an AMC file: the only .asf in its folder; where there are several, the one the
// CMU (SS_TT.amc -> SS.asf) or HDM05 (HDM_xx_..._120.amc -> HDM_xx.asf) naming gives. Throws
// naming the AMC and the folder when there is none.
std::string find_asf_for_amc(const std::string& amc_path);

// Motion capture of any supported kind as a Bvh, chosen by the extension (case-insensitive):
// .bvh (read_bvh) or .amc (read_asf_amc with find_asf_for_amc, 120 fps).
Bvh read_mocap(const std::string& path);
// True for the extensions read_mocap reads (.bvh, .amc), e.g. to pick files in a folder.
bool is_mocap_file(const std::string& path);

}  // namespace intentbody
