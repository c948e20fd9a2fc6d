// Built-in parametric target motions: the classes of the published experiment (side lunges,
// shallow and deep, left and right; raising hands; and motions that resemble each other in the
// left, right and up directions), with amplitude and tempo variation, so that the project and its
// tests need no external data. Each clip: stand, move to the key pose, hold, return (steps end
// displaced). Poses are solved by solve_pose() from effector targets, so feet stay planted.
#pragma once
#include <random>
#include <string>
#include <vector>

#include "motion/motion.h"

namespace intentbody {

enum class MotionClass {
    kShallowLungeLeft, kShallowLungeRight, kDeepLungeLeft, kDeepLungeRight,
    kRaiseBothHands, kRaiseLeftHand, kRaiseRightHand,
    kLeanLeft, kLeanRight, kSquat, kTwist,
    kStepLeft, kStepRight,  // extras, not in the 11-class set
};
inline constexpr int kNumMotionClasses = 13;

const char* motion_label(MotionClass c);  // e.g. "deep_lunge_left"
// False when `label` names no class.
bool motion_class_from_label(const std::string& label, MotionClass* out);
// The 11 classes standing for the published experiment's set (lunges x4, raise x3, lean x2,
// squat, twist).
std::vector<MotionClass> paper_motion_classes();
std::vector<MotionClass> all_motion_classes();

struct MotionParams {
    double amplitude = 1.0;    // scales displacements and angles of the key pose
    double tempo = 1.0;        // > 1: faster (shorter clip)
    double fps = 30.0;
    double rest_seconds = 0.5;  // standing still before and after
    double hold_seconds = 0.6;  // at the key pose
    float body_scale = 1.f;     // skeleton = default_skeleton().scaled(body_scale)
    unsigned seed = 0;          // small per-clip variation of the key pose (0: none)
    // Stand as people stand (the standing-direct clips) rather than in the rest pose, feet under the
    // hips (the paper's classes as the seated-intent model was trained and measured on them).
    bool people_stance = false;
};

// With MotionParams::people_stance the generated people stand as the people of the mocap data do:
// the feet at ik_body.h's Stance from under the hips, the knees a little bent, the hips
// kStandingKneeDrop (x body_scale) lower than the rest pose's (a straight leg would not reach a
// foot that far from under its hip), so the head stands that much lower too.
inline constexpr float kStandingKneeDrop = 0.015f;
MotionClip generate_motion(MotionClass c, const MotionParams& params = {});
// Amplitude in [0.75, 1.25], tempo in [0.8, 1.25], hold in [0.3, 0.9] s, a fresh seed.
MotionParams random_motion_params(std::mt19937& rng, double fps);

}  // namespace intentbody
