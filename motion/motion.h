// A target motion on the avatar skeleton: per-frame local joint rotations plus the Hips world
// position, at a fixed frame rate. Frame: OpenXR (metres, +Y up, -Z forward, floor y = 0).
// Also the augmentations the data pipeline applies to clips (docs/data.md says what each adds).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "estimator/skeleton.h"

namespace intentbody {

struct MotionClip {
    double fps = 30.0;
    Skeleton skeleton = default_skeleton();  // same joint set as default_skeleton(); may be scaled
    // rotations[f * skeleton.size() + j] = local rotation of joint j at frame f (joint 0 = Hips,
    // its rotation is the Hips world rotation).
    std::vector<Eigen::Quaternionf> rotations;
    std::vector<Eigen::Vector3f> root;  // Hips world position per frame, metres

    int num_joints() const { return skeleton.size(); }
    int num_frames() const { return static_cast<int>(root.size()); }
    double duration() const { return num_frames() > 1 ? (num_frames() - 1) / fps : 0.0; }
    const Eigen::Quaternionf* frame_rotations(int f) const { return rotations.data() + size_t(f) * num_joints(); }
    Eigen::Quaternionf* frame_rotations(int f) { return rotations.data() + size_t(f) * num_joints(); }
    void resize(int frames);  // keeps the skeleton; new frames are identity / zero
    // Throws std::invalid_argument naming the problem (sizes, fps, non-finite values).
    void validate() const;
};

// World positions / orientations of every joint at frame f (outputs hold num_joints() entries).
void clip_pose(const MotionClip& clip, int frame, Eigen::Vector3f* out_positions,
               Eigen::Quaternionf* out_orientations);
// The clip's pose at time t seconds (clamped to the clip), interpolated between frames
// (slerp for rotations, lerp for the root). `out_local` holds num_joints() entries.
void sample_clip(const MotionClip& clip, double t, Eigen::Quaternionf* out_local, Eigen::Vector3f* out_root);

// --- Augmentations (each returns a new clip) ---
// Same motion sampled at `fps` (slerp / lerp between source frames).
MotionClip resampled(const MotionClip& clip, double fps);
// Played `factor` times faster (factor 1.2: 20% faster, shorter clip), same fps.
MotionClip tempo_changed(const MotionClip& clip, double factor);
// Left/right mirror about the avatar's sagittal plane (x -> -x), Left* and Right* joints swapped.
MotionClip mirrored(const MotionClip& clip);
// Body size: skeleton offsets and the root trajectory scaled by `factor` (about the floor origin).
MotionClip body_scaled(const MotionClip& clip, float factor);
// Whole clip turned by `yaw` radians about +Y through the first frame's Hips (x, z).
MotionClip heading_rotated(const MotionClip& clip, float yaw);
// Frames [first, first + count) (clamped).
MotionClip sub_clip(const MotionClip& clip, int first, int count);
// `b` appended to `a`: b is turned and moved so it starts where and facing how `a` ends, and the
// two are cross-faded over `blend_seconds`. Both must have the same fps and joint count.
MotionClip spliced(const MotionClip& a, const MotionClip& b, double blend_seconds);

// `body` with the arms (both clavicles, upper arms, forearms and hands: their local rotations) of
// `arms`, frame by frame (`arms` looped when shorter). The arms move on the body's own chest; head,
// spine, legs and root stay `body`'s, so the tracked head still says what the legs do while the
// controllers do something else. Both must have the same fps and joint count.
MotionClip arms_swapped(const MotionClip& body, const MotionClip& arms);

// Avatar joint index of the mirror partner (Left* <-> Right*, others map to themselves).
int mirror_joint(int avatar_joint);

}  // namespace intentbody
