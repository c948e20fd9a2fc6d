// A tiny direct-mode dataset made here, independent of the data pipeline: three parametric
// motions on the default avatar (raise an arm, squat, lean), and the headset/controller samples a
// user performing them would produce (the avatar's own head and hand poses, trackers at the
// mounts of estimator/skeleton.h, at 72 Hz).
#pragma once
#include <cmath>
#include <string>
#include <vector>
#include <numbers>

#include "motion/dataset.h"
#include "estimator/rotation.h"
#include "training/train_rng.h"

namespace intentbody::toy {

inline MotionClip motion(int kind, float amplitude, float period_s, float seconds, float yaw) {
    MotionClip c;
    c.fps = 30.0;
    c.resize(int(seconds * c.fps) + 1);
    const int J = c.num_joints();
    for (int f = 0; f < c.num_frames(); ++f) {
        const float t = float(f / c.fps), s = std::sin(2.f * std::numbers::pi_v<float> * t / period_s);
        const float up = 0.5f * (1.f - std::cos(2.f * std::numbers::pi_v<float> * t / period_s));  // 0 -> 1 -> 0
        Eigen::Quaternionf* r = c.frame_rotations(f);
        for (int j = 0; j < J; ++j) r[j] = Eigen::Quaternionf::Identity();
        r[kHips] = yaw_quat(yaw);
        Eigen::Vector3f root(0.3f, 0.95f, -0.2f);
        // Arms hang a little in every motion, so the hands are not at the T-pose extremes.
        r[kLeftArm] = quat_from_axis_angle(Eigen::Vector3f(0, 0, -0.9f));
        r[kRightArm] = quat_from_axis_angle(Eigen::Vector3f(0, 0, 0.9f));
        if (kind == 0) {  // raise the left arm
            r[kLeftArm] = quat_from_axis_angle(Eigen::Vector3f(0, 0, -0.9f + 2.0f * amplitude * up));
        } else if (kind == 1) {  // squat: hips down, knees forward
            root.y() -= 0.35f * amplitude * up;
            r[kLeftUpLeg] = r[kRightUpLeg] = quat_from_axis_angle(Eigen::Vector3f(1.4f * amplitude * up, 0, 0));
            r[kLeftLeg] = r[kRightLeg] = quat_from_axis_angle(Eigen::Vector3f(-2.0f * amplitude * up, 0, 0));
        } else {  // lean sideways
            r[kSpine] = quat_from_axis_angle(Eigen::Vector3f(0, 0, 0.5f * amplitude * s));
            r[kSpine1] = quat_from_axis_angle(Eigen::Vector3f(0, 0, 0.3f * amplitude * s));
        }
        c.root[size_t(f)] = root;
    }
    return c;
}

inline Recording perform(const MotionClip& clip, TrainRng& rng) {
    Recording rec;
    const int J = clip.num_joints();
    std::vector<Eigen::Quaternionf> local(static_cast<size_t>(J)), wq(static_cast<size_t>(J));
    std::vector<Eigen::Vector3f> wp(static_cast<size_t>(J));
    for (double t = 0.0; t <= clip.duration(); t += 1.0 / 72.0) {
        Eigen::Vector3f root;
        sample_clip(clip, t, local.data(), &root);
        forward_kinematics(clip.skeleton, local.data(), root, wp.data(), wq.data());
        TrackingSample s;
        s.t = t;
        // The trackers where the avatar wears them (tracker mounts, estimator/skeleton.h).
        s.head.orientation = wq[kHead];
        s.head.position = wp[kHead] + wq[kHead] * hmd_offset();
        s.left.position = wp[kLeftHand] + wq[kLeftHand] * grip_offset(true);
        s.right.position = wp[kRightHand] + wq[kRightHand] * grip_offset(false);
        s.left.orientation = grip_from_wrist(wq[kLeftHand], true);
        s.right.orientation = grip_from_wrist(wq[kRightHand], false);
        for (Pose* p : {&s.head, &s.left, &s.right})
            p->position += 0.002f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal());
        s.flags = kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

inline std::vector<DatasetClip> dataset(int per_kind, uint64_t seed, const std::string& op, const std::string& group) {
    static const char* labels[] = {"raise_left_hand", "squat", "lean"};
    TrainRng rng(seed);
    std::vector<DatasetClip> out;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < per_kind; ++i) {
            DatasetClip c;
            c.name = std::string(labels[k]) + "_" + op + "_" + std::to_string(i);
            c.operator_id = op;
            c.label = labels[k];
            c.group = group;
            c.mode = "direct";
            c.target = motion(k, rng.uniform(0.6f, 1.f), rng.uniform(1.5f, 2.5f), 4.f, rng.uniform(-0.5f, 0.5f));
            c.input = perform(c.target, rng);
            out.push_back(std::move(c));
        }
    return out;
}

}  // namespace intentbody::toy
