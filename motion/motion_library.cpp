#include "motion/motion_library.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstring>

#include "motion/pose_solver.h"
#include "estimator/ik_body.h"
#include "estimator/rotation.h"

namespace intentbody {
namespace {

using Vec = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;
constexpr float kDeg = float(std::numbers::pi / 180.0);

const char* const kLabels[kNumMotionClasses] = {
    "shallow_lunge_left", "shallow_lunge_right", "deep_lunge_left", "deep_lunge_right", "raise_both_hands",
    "raise_left_hand", "raise_right_hand", "lean_left", "lean_right", "squat", "twist", "step_left", "step_right"};

// Key pose as displacements from standing (avatar units before body scaling, metres/radians).
struct KeyPose {
    Vec hips = Vec::Zero();             // Hips displacement
    float hips_yaw = 0, hips_roll = 0;  // radians
    Vec spine = Vec::Zero();            // torso rotation vector (axis * angle), spread over the spine
    Vec head = Vec::Zero();             // extra head rotation vector relative to the chest
    Vec foot[2] = {Vec::Zero(), Vec::Zero()};  // left, right ankle displacement
    // Wrist relative to the shoulder (LeftArm/RightArm joint), in the chest frame; standing: hanging.
    Vec wrist[2] = {Vec(-0.05f, -0.52f, 0.04f), Vec(0.05f, -0.52f, 0.04f)};
    bool one_way = false;  // ends at the key pose (steps)
};

KeyPose key_pose(MotionClass c) {
    KeyPose k;
    const float side = (c == MotionClass::kShallowLungeRight || c == MotionClass::kDeepLungeRight ||
                        c == MotionClass::kLeanRight || c == MotionClass::kRaiseRightHand || c == MotionClass::kStepRight)
                           ? 1.f : -1.f;  // -1: towards the avatar's left (-X)
    const int lead = side < 0 ? 0 : 1;
    switch (c) {
        case MotionClass::kShallowLungeLeft:
        case MotionClass::kShallowLungeRight:
        case MotionClass::kDeepLungeLeft:
        case MotionClass::kDeepLungeRight: {
            const bool deep = c == MotionClass::kDeepLungeLeft || c == MotionClass::kDeepLungeRight;
            const float w = deep ? 0.55f : 0.38f, drop = deep ? 0.24f : 0.09f;
            k.foot[lead] = Vec(side * w, 0, 0);
            k.hips = Vec(side * w * 0.55f, -drop, 0.03f);
            k.hips_roll = -side * (deep ? 6.f : 3.f) * kDeg;
            // Upper body goes with the legs: lean over the bent knee, arms reach that way.
            k.spine = Vec(deep ? -18.f * kDeg : -8.f * kDeg, 0, -side * (deep ? 14.f : 8.f) * kDeg);
            k.wrist[lead] = Vec(side * 0.42f, -0.22f, -0.18f);
            k.wrist[1 - lead] = Vec(side * 0.12f, -0.38f, -0.30f);
            break;
        }
        case MotionClass::kRaiseBothHands:
            k.wrist[0] = Vec(-0.06f, 0.52f, 0.0f);
            k.wrist[1] = Vec(0.06f, 0.52f, 0.0f);
            k.head = Vec(12.f * kDeg, 0, 0);
            k.spine = Vec(5.f * kDeg, 0, 0);
            break;
        case MotionClass::kRaiseLeftHand:
        case MotionClass::kRaiseRightHand:
            k.wrist[lead] = Vec(side * 0.08f, 0.52f, 0.0f);
            k.spine = Vec(0, 0, side * 4.f * kDeg);  // a little lean away from the raised arm
            k.head = Vec(6.f * kDeg, 0, 0);
            break;
        case MotionClass::kLeanLeft:
        case MotionClass::kLeanRight:
            k.spine = Vec(0, 0, -side * 24.f * kDeg);  // +Z rotation tilts the top towards -X
            k.hips = Vec(-side * 0.04f, -0.01f, 0);
            k.head = Vec(0, 0, -side * 6.f * kDeg);
            break;
        case MotionClass::kSquat:
            k.hips = Vec(0, -0.36f, 0.14f);
            k.spine = Vec(-32.f * kDeg, 0, 0);  // -X rotation pitches the torso forward (-Z)
            k.head = Vec(18.f * kDeg, 0, 0);
            k.wrist[0] = Vec(0.02f, -0.04f, -0.52f);
            k.wrist[1] = Vec(-0.02f, -0.04f, -0.52f);
            break;
        case MotionClass::kTwist:  // to the left; the generator swings back through to the right
            k.spine = Vec(0, 50.f * kDeg, 0);
            k.hips_yaw = 12.f * kDeg;
            k.head = Vec(0, 15.f * kDeg, 0);
            k.wrist[0] = Vec(-0.15f, -0.45f, 0.15f);
            k.wrist[1] = Vec(-0.10f, -0.40f, -0.25f);
            break;
        case MotionClass::kStepLeft:
        case MotionClass::kStepRight:
            k.foot[0] = k.foot[1] = Vec(side * 0.32f, 0, 0);
            k.hips = Vec(side * 0.32f, 0, 0);
            k.one_way = true;
            break;
    }
    return k;
}

float smoothstep(float x) {
    x = std::clamp(x, 0.f, 1.f);
    return x * x * (3.f - 2.f * x);
}

}  // namespace

const char* motion_label(MotionClass c) { return kLabels[int(c)]; }

bool motion_class_from_label(const std::string& label, MotionClass* out) {
    for (int i = 0; i < kNumMotionClasses; ++i)
        if (label == kLabels[i]) {
            *out = MotionClass(i);
            return true;
        }
    return false;
}

std::vector<MotionClass> paper_motion_classes() {
    std::vector<MotionClass> v;
    for (int i = 0; i <= int(MotionClass::kTwist); ++i) v.push_back(MotionClass(i));
    return v;
}

std::vector<MotionClass> all_motion_classes() {
    std::vector<MotionClass> v;
    for (int i = 0; i < kNumMotionClasses; ++i) v.push_back(MotionClass(i));
    return v;
}

MotionParams random_motion_params(std::mt19937& rng, double fps) {
    std::uniform_real_distribution<double> amp(0.75, 1.25), tempo(0.8, 1.25), hold(0.3, 0.9);
    MotionParams p;
    p.amplitude = amp(rng);
    p.tempo = tempo(rng);
    p.hold_seconds = hold(rng);
    p.fps = fps;
    p.seed = rng() | 1u;
    return p;
}

MotionClip generate_motion(MotionClass c, const MotionParams& prm) {
    KeyPose k = key_pose(c);
    const KeyPose base = k;  // before the variation: which arms just hang
    // Per-clip variation: a few centimetres / degrees on the key pose.
    if (prm.seed) {
        std::mt19937 rng(prm.seed);
        std::normal_distribution<float> n(0.f, 1.f);
        for (Vec& w : k.wrist) w += Vec(n(rng), n(rng), n(rng)) * 0.02f;
        k.hips += Vec(n(rng), n(rng) * 0.5f, n(rng)) * 0.01f;
        k.spine += Vec(n(rng), n(rng), n(rng)) * (2.f * kDeg);
    }
    const float a = float(prm.amplitude);
    const Skeleton sk = default_skeleton().scaled(prm.body_scale);
    const float s = prm.body_scale;
    const double move = 0.9 / prm.tempo;  // seconds to reach the key pose
    const double hold = prm.hold_seconds / prm.tempo;
    const bool twist = c == MotionClass::kTwist;
    const double total = 2 * prm.rest_seconds + (k.one_way ? move : (twist ? 4 * move : 2 * move) + hold);
    MotionClip clip;
    clip.fps = prm.fps;
    clip.skeleton = sk;
    const int frames = int(std::floor(total * prm.fps)) + 1;
    clip.resize(frames);

    // people_stance: the feet as people stand (ik_body.h Stance), the knees a little bent.
    const Vec rest_hips = sk.offsets[kHips] - Vec(0.f, prm.people_stance ? kStandingKneeDrop * s : 0.f, 0.f);
    const Stance stance = prm.people_stance ? Stance{} : Stance{0.f, 0.f};
    const Vec ankle[2] = {rest_positions(sk)[kLeftFoot] + stance.offset(0, s), rest_positions(sk)[kRightFoot] + stance.offset(1, s)};
    for (int f = 0; f < frames; ++f) {
        const double t = f / prm.fps - prm.rest_seconds;
        // e: 0 standing .. 1 key pose (twist: -1 .. 1, through the left then the right).
        float e;
        if (k.one_way) e = smoothstep(float(t / move));
        else if (twist) {
            const double u = t / move;  // 0..1 left, 1..3 across to the right (hold at the middle), 3..4 back
            if (u < 1) e = smoothstep(float(u));
            else if (u < 3) e = 1.f - 2.f * smoothstep(float((u - 1) / 2));
            else e = -1.f + smoothstep(float(u - 3));
            if (t < 0) e = 0;
        } else {
            e = t < move ? smoothstep(float(t / move))
                         : t < move + hold ? 1.f : 1.f - smoothstep(float((t - move - hold) / move));
        }
        const float w = e * a;
        PoseTargets tg;
        const Quat hips_q = (yaw_quat(k.hips_yaw * w) * Eigen::AngleAxisf(k.hips_roll * w, Vec::UnitZ())).normalized();
        tg.hips_position = rest_hips + k.hips * (w * s);
        tg.set_world(kHips, hips_q);
        const Quat spine_full = quat_from_axis_angle(Vec(k.spine * w));
        tg.set_world(kSpine, hips_q * Quat::Identity().slerp(1.f / 3.f, spine_full));
        tg.set_world(kSpine1, hips_q * Quat::Identity().slerp(2.f / 3.f, spine_full));
        const Quat chest = (hips_q * spine_full).normalized();
        tg.set_world(kSpine2, chest);
        const Quat head_q = quat_from_axis_angle(Vec(k.head * w));
        tg.set_world(kNeck, chest * Quat::Identity().slerp(0.5f, head_q));
        tg.set_world(kHead, chest * head_q);
        const Vec rest_wrist[2] = {Vec(-0.05f, -0.52f, 0.04f), Vec(0.05f, -0.52f, 0.04f)};
        const int shoulder[2] = {kLeftArm, kRightArm}, elbow[2] = {kLeftForeArm, kRightForeArm};
        const int hip[2] = {kLeftUpLeg, kRightUpLeg}, knee[2] = {kLeftLeg, kRightLeg}, foot[2] = {kLeftFoot, kRightFoot};
        for (int sd = 0; sd < 2; ++sd) {
            const float ew = std::min(1.f, twist ? std::abs(w) : w);
            // The key pose's wrist is in the chest frame; the standing arm hangs under gravity.
            Vec key = k.wrist[sd];
            if (twist && w < 0) key = Vec(-k.wrist[1 - sd].x(), k.wrist[1 - sd].y(), k.wrist[1 - sd].z());
            const bool hanging = (base.wrist[sd] - rest_wrist[sd]).norm() < 1e-3f;
            Vec wr = hanging ? Vec(yaw_quat(heading_of(chest)) * rest_wrist[sd])
                             : Vec(yaw_quat(heading_of(chest)) * rest_wrist[sd] * (1 - ew) + chest * key * ew);
            // Keep the wrist within reach (amplitude can stretch it).
            const float reach = 0.535f;
            if (wr.norm() > reach) wr *= reach / wr.norm();
            tg.set_position(sd == 0 ? kLeftHand : kRightHand, wr * s, shoulder[sd]);
            tg.set_position(elbow[sd], chest * (Vec(sd ? 0.1f : -0.1f, -0.3f, 0.3f) * s), shoulder[sd]);
            // Feet: planted, lifted (up to 7 cm) while they travel. In a step the trailing foot
            // starts later and arrives with the body.
            const bool trailing = k.one_way && sd != (k.foot[0].x() < 0 ? 0 : 1);
            const float progress = trailing ? smoothstep(float(t / move) * 1.6f - 0.6f) : std::abs(e);
            const bool travels = k.foot[sd].norm() > 1e-4f && progress > 0.f && progress < 1.f;
            Vec fp = ankle[sd] + k.foot[sd] * (progress * a * s);
            if (travels) fp.y() += 0.07f * s * std::sin(float(std::numbers::pi) * progress);
            tg.set_position(foot[sd], fp);
            tg.set_position(knee[sd], Vec(0, -0.4f * s, -0.6f * s), hip[sd]);
            tg.set_world(foot[sd], yaw_quat(k.hips_yaw * w * 0.3f));
        }
        solve_pose(sk, tg, clip.frame_rotations(f));
        clip.root[f] = tg.hips_position;
    }
    return clip;
}

}  // namespace intentbody
