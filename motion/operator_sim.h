// Simulated operators: turn a target motion into the head/hand tracking an operator would produce
// while expressing it (docs/operator-model.md). A simulation for bootstrapping and benchmarks, not
// a model of real people.
//  - direct: the operator performs the motion; head and hands are the target's own (the tracker
//    mounts of skeleton.h: HMD point ~10 cm above and in front of the head joint, controller grip
//    in the palm) plus tracking noise and latency.
//  - seated: the operator sits (seat 0.40-0.50 m) and expresses the motion in a personal style:
//    gains and limits on torso lean and head travel, arm mimicry, lower-body motion suggested by
//    the hands and by leaning, reaction delay, tempo, tremor, noise, body size.
#pragma once
#include <string>
#include <vector>

#include "motion/motion.h"
#include "estimator/recording.h"

namespace intentbody {

struct OperatorStyle {
    std::string id;     // e.g. "C1" (creator) or "H4" (held out)
    std::string group;  // "creator" or "heldout" (the unseen operators below are held out)
    float height_m = 1.70f;        // body size: the avatar scaled to this height
    float seat_height_m = 0.45f;   // 0.40 .. 0.50
    float torso_gain = 0.6f;       // share of the target's torso lean/twist copied
    float torso_limit_rad = 0.5f;  // largest seated lean
    float head_gain = 0.8f;        // share of the target's head rotation (relative to the chest) copied
    float head_travel_m = 0.25f;   // largest head displacement from the seated neutral
    float arm_gain = 0.9f;         // size of arm gestures relative to the target's
    float hands_follow_body = 0.4f;   // hands move with the target's hips displacement (x this gain)
    float lean_follow_body = 0.6f;    // rad of lean per metre of target hips displacement (lateral, drop)
    float reaction_delay_s = 0.25f;
    float tempo = 1.0f;            // the operator's playback rate relative to the target
    float smoothing_s = 0.08f;     // time constant of the operator's (low-pass) movement
    float tremor_m = 0.002f;       // hand/head tremor amplitude, 8-12 Hz
    float noise_m = 0.001f, noise_rad = 0.003f;  // tracking noise (standard deviations)
    float latency_s = 0.02f;       // tracking latency
    float hands_ride_torso = 1.0f;  // share of the operator's torso lean and twist the arms ride
                                    // (0: they gesture as if the torso stayed upright)
};

// 3 creators (C1..C3) and 6 held-out operators (H1..H6), deterministic.
const std::vector<OperatorStyle>& default_operators();
// Operators unlike the creators, for evaluation only (group "heldout"), deterministic:
// W1..W6 ("wide") draw every parameter beyond the default ranges, below or above them where that
// is physically possible; S1..S3 ("strategy") express differently: S1's hands do not follow the
// body (they neither ride the torso nor move with the target's hips), S2's head barely moves
// (the hands carry the lower body), S3 both.
const std::vector<OperatorStyle>& unseen_operators();
// More creators for training on many styles: C4..C64 (group "creator"), drawn from the default
// ranges as C1..C3 are (seed 1000+i), so no held-out or unseen operator is among them.
constexpr int kMaxCreators = 64;
const std::vector<OperatorStyle>& more_creators();
const OperatorStyle* find_operator(const std::string& id);  // any list; nullptr when unknown
// The operators a name stands for: "all" (the 9 default ones), "creator", "heldout" (H1..H6),
// "wide" (W1..W6), "strategy" (S1..S3), "unseen" (W and S), or ids and id ranges "C1-C24,H2,W3".
// Throws std::invalid_argument "WHO: unknown operator 'ID' (known: ...)".
std::vector<const OperatorStyle*> operators_named(const std::string& spec, const std::string& who);
// The operators named by `ids`, or all the default ones when `ids` is empty. Throws
// std::invalid_argument "WHO: unknown operator 'ID'" for an id that is not one of them.
std::vector<const OperatorStyle*> operators_or_all(const std::vector<std::string>& ids, const std::string& who);

enum class OperatorMode { kDirect, kSeated };
const char* operator_mode_name(OperatorMode m);  // "direct" / "seated"

// The target on the seated operator's clock: frame f holds the target at (f / fps - reaction
// delay) x tempo (clamped to the clip), the pose the operator is expressing at that moment rather
// than the one they were watching. Tracking latency is left in: it is the runtime's, not the
// person's. Same frame count and rate as `target`.
MotionClip on_operator_clock(const MotionClip& target, const OperatorStyle& st);

struct SimOptions {
    double rate_hz = 72.0;  // tracking sample rate (the headset's frame rate)
    unsigned seed = 1;      // noise and tremor
};

// The operator's recording for `target` (t from 0 over the target's duration), base space: floor
// y = 0, the operator (seated: the seat) at the origin facing -Z. Comments name operator and mode.
Recording simulate_operator(const MotionClip& target, const OperatorStyle& style, OperatorMode mode,
                            const SimOptions& options = {});

}  // namespace intentbody
