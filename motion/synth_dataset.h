// A synthetic dataset (dataset.h layout): target motions from a mocap folder (deduplicated takes,
// retargeted to the avatar, cut into pieces, augmented, spliced, arm-swapped) and the built-in
// parametric motions, each performed by simulated operators (operator_sim.h) in the chosen modes.
// `intentbody synth` is its command line.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/motion_library.h"
#include "motion/operator_sim.h"

namespace intentbody {

inline constexpr float kInPlaceLowestHips = 0.35f;

struct SynthOptions {
    std::string mocap_dir;  // BVH folder, searched recursively; "" = no mocap targets
    int builtin = 3;        // built-in clips per motion class (each performed by every operator and mode)
    std::vector<MotionClass> classes = paper_motion_classes();
    std::vector<OperatorMode> modes = {OperatorMode::kDirect, OperatorMode::kSeated};
    std::vector<OperatorStyle> operators = default_operators();
    double fps = 30;        // target frame rate
    double rate_hz = 72;    // tracking rate of the operators' recordings
    double segment_s = 10;  // mocap clips are cut into pieces of at most this many seconds
    int augment = 1;        // augmented variants per mocap piece: mirror, tempo, body size, heading
    int splices = 4;        // extra targets spliced from two random pieces
    int arm_swaps = 0;      // extra targets per piece: its body with the arms of another random piece
    // > 0: only in-place pieces, whose hips stay within this horizontal distance (m) of where they
    // start and above kInPlaceLowestHips of the avatar's standing hips height (no walking away,
    // lying down or crawling; squats, kicks, lunges and reaching stay).
    double in_place_m = 0;
    unsigned seed = 1;
    // Told each mocap file that is skipped ("FILE: no built-in rig fits"); may be empty.
    std::function<void(const std::string&)> note;
};

// What was written, for the command's summary.
struct SynthReport {
    int mocap_files = 0, duplicate_takes = 0;  // BVH files used, and skipped as a take seen in another folder
    int not_in_place = 0;                      // pieces left out by in_place_m
    double mocap_seconds = 0;                  // of the used files, at the target frame rate
    size_t mocap_targets = 0;                  // pieces with their augmented and spliced variants
    size_t arm_swap_targets = 0, builtin_targets = 0;
    size_t targets = 0;                        // all three kinds
    double target_seconds = 0;
    size_t clips = 0;                          // operator inputs: targets x operators x modes
    std::map<std::string, int> clips_per_mode;  // by operator_mode_name
    double input_seconds = 0;
};

// The clip's hips (its root, on the avatar) stay within `radius_m` of where they start,
// horizontally, and above kInPlaceLowestHips of the avatar's standing hips height.
bool is_in_place(const MotionClip& clip, double radius_m);

// Writes OUT_DIR/targets/*.bvh, OUT_DIR/inputs/*.csv and OUT_DIR/dataset.json. The same options
// give the same bytes. Throws naming the folder when `mocap_dir` is not one, and when there is no
// target motion at all (nothing written then).
SynthReport make_synth_dataset(const std::string& out_dir, const SynthOptions& opt);

}  // namespace intentbody
