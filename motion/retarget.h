// Retargeting a BVH on any skeleton to the 25-joint avatar (default_skeleton()), by a joint map
// (avatar joint -> source joint). Built-in maps cover the rigs in shared/data/mocap; other rigs
// use a JSON joint map {"Hips": "hip", "LeftArm": "lShldr", ...}.
//
// Method (docs/data.md): source FK per frame; positions turned to face -Z (the facing is
// detected from the hips in the calibration pose); world orientations of mapped joints taken
// relative to the calibration pose (the rig's T-pose); end-effector targets scaled chain by chain
// to the avatar's bone lengths (see RetargetStats); solve_pose() meets them. Avatar joints left out of the map
// are derived along their chain (interpolated on the spine, local identity elsewhere).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/motion.h"

namespace intentbody {

struct JointMap {
    std::string name = "custom";
    std::array<std::string, kNumAvatarJoints> source{};  // "" = not mapped (derived)
    double unit_to_m = 0.01;    // the file's length unit in metres
    int drop_first_frames = 0;  // e.g. 1 for an added T-pose frame 0
    bool calibrate_on_first_frame = false;  // the T-pose is frame 0 (else: the rest pose, all channels 0)
};

// Avatar joints a map must name: Hips, Head, and shoulder/elbow/wrist, hip/knee/ankle per side.
inline constexpr int kRequiredMappedJoints[] = {kHips, kHead, kLeftArm, kLeftForeArm, kLeftHand, kRightArm,
                                                kRightForeArm, kRightHand, kLeftUpLeg, kLeftLeg, kLeftFoot,
                                                kRightUpLeg, kRightLeg, kRightFoot};

// "cgspeed_daz" (cmu/), "cc3" (cmu_cc3/), "cgspeed_mb" (cmu_mb/), "asf" (cmu_amc2bvh/, hdm05_amc2bvh/).
const std::vector<JointMap>& builtin_joint_maps();
// The built-in map whose source joints all exist in `bvh`; nullptr when none fits.
const JointMap* detect_joint_map(const Bvh& bvh);
// True when the BVH is on the avatar skeleton (written by write_avatar_bvh).
bool is_avatar_bvh(const Bvh& bvh);

// Parses a JSON joint map. Throws std::runtime_error naming `name` and the key for: not an
// object, unknown avatar joints, non-string values, missing required joints.
JointMap parse_joint_map(const std::string& json_text, const std::string& name = "<joint map>");
JointMap read_joint_map(const std::string& path);
// Throws std::runtime_error naming the map, the avatar joint and the missing source joint.
void check_joint_map(const JointMap& map, const Bvh& bvh, const std::string& bvh_name);

struct RetargetOptions {
    bool keep_source_size = false;  // skeleton = avatar scaled to the source's size (else default size)
    bool start_at_origin = true;    // first frame: Hips above (0, 0), facing -Z
    bool feet_on_floor = true;      // the clip raised or lowered by floor_lift(): its feet on y = 0
};

// How far `clip` must be raised (negative: lowered) for its feet to stand on the floor y = 0: the
// avatar's rest toe-base height minus the kFloorPercentile-th percentile over the frames of the
// lower toe base. A source's own floor is not the avatar's (docs/data.md, step 6; `intentbody bvh
// check` prints each rig's mean lift), and the tracked head (the headset's height above the floor)
// cannot tell that from a crouch.
inline constexpr float kFloorPercentile = 0.05f;
float floor_lift(const MotionClip& clip);

// Per end effector (kEndEffectors order: head, left wrist, right wrist, left ankle, right ankle),
// metres, over all frames:
// - error: avatar joint vs its target, the source joint scaled to the avatar chain by chain
//   (root position by the leg-length ratio; head from the Hips by the spine ratio; wrist from the
//   shoulder joint by the arm ratio; ankle from the hip joint by the leg ratio);
// - global: avatar joint vs the whole source pose scaled uniformly by the leg-length ratio
//   (differences in proportions between the rigs show up here, not solver error).
struct RetargetStats {
    double max_error[5] = {}, mean_error[5] = {};
    double max_global[5] = {}, mean_global[5] = {};
    int frames = 0;
    double leg_ratio = 1.0;      // source units -> output metres for the root trajectory
    double source_height_m = 0;  // head joint above the lower ankle in the calibration pose, metres
    double floor_lift_m = 0;     // how far feet_on_floor raised the clip (negative: lowered)
};

MotionClip retarget(const Bvh& bvh, const JointMap& map, const RetargetOptions& options = {},
                    RetargetStats* out_stats = nullptr);

// Avatar-skeleton BVH (centimetres, ZXY rotation channels on every joint, root 6 channels).
Bvh avatar_bvh_from_clip(const MotionClip& clip);
// Inverse of avatar_bvh_from_clip. Throws std::runtime_error when the joint set is not the avatar's.
MotionClip clip_from_avatar_bvh(const Bvh& bvh, const std::string& name = "<bvh>");
// Any BVH to a clip: the avatar skeleton as is, a built-in rig by detection, else an error.
// used_map (optional) receives the joint map used (nullptr for an avatar BVH).
MotionClip load_target_bvh(const std::string& path, const JointMap* map = nullptr,
                           const JointMap** used_map = nullptr);

}  // namespace intentbody
