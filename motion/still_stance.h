// Clips of a person standing still while the arms move (issue 20, "Still stance"): the frames
// where a standing user's legs must not move at all, made from existing motions. The lower body,
// spine and head are frozen in one standing frame; the arm chains (clavicles, upper arms,
// forearms, hands) move as in any other clip, on that still chest.
#pragma once
#include <optional>
#include <vector>

#include "estimator/ik_body.h"
#include "motion/dataset.h"
#include "motion/motion.h"

namespace intentbody {

// `arms`' arm motion over a still body: every frame takes the Hips position and rotation and
// every local rotation but the arm chains' from `stand`'s frame `stand_frame` (the Hips height
// scaled by arms' / stand's skeleton height), and the arm chains' local rotations (LeftShoulder,
// LeftArm, LeftForeArm, LeftHand and the right ones) from `arms`, frame by frame. Skeleton and
// fps are `arms`'. Throws std::invalid_argument when the joint layouts differ, `stand_frame` is
// not a frame of `stand`, or an arm joint is missing.
MotionClip still_stance_clip(const MotionClip& stand, int stand_frame, const MotionClip& arms);

// A frame of `clip` where its person stands upright and still on both feet, in their own stance:
// the head at least kStandingHeadShare of its rest height and slower than kStandingSpeed, every
// ankle and toe within kStandingFootLift (x the skeleton's size) of its lowest in the clip and
// slower than kStandingSpeed horizontally (central differences). The stillest such frame (the
// least summed speed); -1 when there is none (or the skeleton lacks a foot or the head).
inline constexpr float kStandingHeadShare = 0.95f, kStandingSpeed = 0.15f, kStandingFootLift = 0.03f;
int standing_frame(const MotionClip& clip);

// Where `clip`'s person stands at its standing_frame(): each ankle relative to the hip joint above
// it (UpLeg), in the pelvis's heading frame, beyond the avatar's rest pose (whose ankles are
// straight under the hips), averaged over both legs and given at the 1.75 m avatar's size: outward
// (away from the other foot) and backward, metres (what estimator/ik_body.h Stance's default is
// measured with). nullopt without a standing frame.
std::optional<Stance> stance_of(const MotionClip& clip);

// The built-in still-stance set: for each operator (options.operators; empty: the 9 default ones)
// and each of the 11 published motion classes, options.clips_per_class clips whose arms do that
// class's motion (random_motion_params, as make_builtin_dataset) over that clip's own first,
// standing frame; the operator's head and controllers simulated in direct mode. Labels
// "still_" + class (e.g. "still_raise_both_hands"), mode "direct". options.mode is ignored.
// Deterministic for a given seed.
std::vector<DatasetClip> make_still_stance_dataset(const BuiltinDatasetOptions& options);

// Still-stance clips from any clips: each clip's target arms (at most max_seconds of it, from its
// start) over the clip's own standing_frame() (its person's stance, as real people stand: wider
// and with the ankles behind the hips, unlike the built-in motions' feet under the hips); a clip
// without a standing frame gives none, inputs simulated in direct mode for
// the clip's operator (C1 when its id is not a built-in operator). Names and labels get "still_".
std::vector<DatasetClip> still_stance_from_clips(const std::vector<DatasetClip>& clips, unsigned seed,
                                                 double max_seconds = 10.0);

}  // namespace intentbody
