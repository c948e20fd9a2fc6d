#include "layer/joint_map.h"

#include <cmath>
#include <numbers>

#include "xr/body_tracking_ext.h"

namespace intentbody::layer {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;

constexpr float kDeg = std::numbers::pi_v<float> / 180.f;
constexpr float kDefaultAvatarHeight = 1.75f;  // the hand below is sized for this avatar

// ---- The neutral hand -------------------------------------------------------------------------
// Left hand in the avatar's rest frame, wrist at the origin: the hand points along -X (out of the
// T-pose arm), the palm faces -Y (down), the thumb points to -Z (forward). Each digit is a chain:
// metacarpal joint (base), proximal joint (knuckle), then segments to the tip. Flexion bends each
// segment towards the palm about (bone direction x palm normal). The neutral pose is a loose fist,
// which is what a hand around a controller looks like; the rest pose (skeleton) is the flat hand.
struct Digit {
    Vector3f base, knuckle;
    int segments;             // after the knuckle: 2 for the thumb, 3 for the fingers
    float length[3];          // segment lengths (m)
    float neutral_flex[3];    // degrees per joint, from the knuckle outwards
};
const Digit kDigits[5] = {
    // thumb: metacarpal, proximal, distal, tip
    {{-0.020f, -0.010f, -0.020f}, {-0.045f, -0.020f, -0.045f}, 2, {0.032f, 0.028f, 0.f}, {20.f, 25.f, 0.f}},
    // index, middle, ring, little: metacarpal, proximal, intermediate, distal, tip
    {{-0.010f, 0.f, -0.020f}, {-0.080f, 0.f, -0.025f}, 3, {0.040f, 0.025f, 0.020f}, {45.f, 50.f, 30.f}},
    {{-0.010f, 0.f, -0.005f}, {-0.085f, 0.f, -0.006f}, 3, {0.045f, 0.028f, 0.022f}, {55.f, 60.f, 35.f}},
    {{-0.010f, 0.f, 0.010f}, {-0.080f, 0.f, 0.012f}, 3, {0.042f, 0.026f, 0.020f}, {60.f, 60.f, 35.f}},
    {{-0.010f, 0.f, 0.022f}, {-0.070f, 0.f, 0.030f}, 3, {0.032f, 0.020f, 0.018f}, {65.f, 60.f, 35.f}},
};
const Vector3f kPalm(-0.045f, -0.005f, -0.005f);

struct HandJoint {
    Vector3f p;
    Quaternionf q;
};

// The 25 FB hand joints of one hand in FB order (palm, wrist, thumb x4, index..little x5), in the
// left-hand frame. `flexed` picks the neutral fist or the flat hand.
std::array<HandJoint, 26> left_hand(bool flexed) {
    std::array<HandJoint, 26> out;
    out[0] = {kPalm, Quaternionf::Identity()};
    out[1] = {Vector3f::Zero(), Quaternionf::Identity()};
    int k = 2;
    const Vector3f palm_normal(0.f, -1.f, 0.f);
    for (const Digit& d : kDigits) {
        const Vector3f dir0 = (d.knuckle - d.base).normalized();
        const Vector3f axis = dir0.cross(palm_normal).normalized();
        out[k++] = {d.base, Quaternionf::Identity()};
        Vector3f p = d.knuckle;
        float angle = 0.f;
        for (int s = 0; s < d.segments; ++s) {
            angle += flexed ? d.neutral_flex[s] * kDeg : 0.f;
            const Quaternionf q(Eigen::AngleAxisf(angle, axis));
            out[k++] = {p, q};
            p += q * (dir0 * d.length[s]);
        }
        out[k++] = {p, Quaternionf(Eigen::AngleAxisf(angle, axis))};  // tip
    }
    return out;
}

// Mirror through the avatar's sagittal plane (x -> -x): left hand to right hand.
HandJoint mirrored(const HandJoint& h) {
    return {Vector3f(-h.p.x(), h.p.y(), h.p.z()), Quaternionf(h.q.w(), h.q.x(), -h.q.y(), -h.q.z())};
}

JointRule direct(int a) { return {JointSource::kDirect, a, a, 0.f, Vector3f::Zero(), Quaternionf::Identity()}; }
JointRule between(int a, int b, float t, Vector3f offset = Vector3f::Zero()) {
    return {JointSource::kInterpolated, a, b, t, offset, Quaternionf::Identity()};
}
JointRule root() { return {JointSource::kRoot, kHips, kHips, 0.f, Vector3f::Zero(), Quaternionf::Identity()}; }

// FB joints 0-17: trunk and arms (shared by META full body).
void add_fb_trunk(std::vector<JointRule>& r, float s) {
    r = {root(),
         direct(kHips),
         direct(kSpine),
         direct(kSpine1),
         direct(kSpine2),
         between(kSpine2, kNeck, 0.5f),  // CHEST
         direct(kNeck),
         direct(kHead),
         direct(kLeftShoulder),
         between(kLeftShoulder, kLeftArm, 0.5f, Vector3f(0.f, 0.f, 0.04f * s)),  // SCAPULA (behind)
         direct(kLeftArm),
         direct(kLeftForeArm),
         between(kLeftForeArm, kLeftHand, 0.8f),  // WRIST_TWIST
         direct(kRightShoulder),
         between(kRightShoulder, kRightArm, 0.5f, Vector3f(0.f, 0.f, 0.04f * s)),
         direct(kRightArm),
         direct(kRightForeArm),
         between(kRightForeArm, kRightHand, 0.8f)};
}

// FB joints 18-69: both hands, rigid on the avatar's wrists.
void add_fb_hands(std::vector<JointRule>& r, float s, bool flexed) {
    const auto left = left_hand(flexed);
    for (int side = 0; side < 2; ++side) {
        const int wrist = side == 0 ? kLeftHand : kRightHand;
        for (int k = 0; k < 26; ++k) {
            const HandJoint h = side == 0 ? left[k] : mirrored(left[k]);
            JointRule rule{k == 1 ? JointSource::kDirect : JointSource::kHand, wrist, wrist, 0.f, h.p * s, h.q};
            r.push_back(rule);
        }
    }
}

// META joints 70-83: legs and feet.
void add_meta_legs(std::vector<JointRule>& r) {
    for (int side = 0; side < 2; ++side) {
        const int up = side == 0 ? kLeftUpLeg : kRightUpLeg, leg = side == 0 ? kLeftLeg : kRightLeg;
        const int foot = side == 0 ? kLeftFoot : kRightFoot, toe = side == 0 ? kLeftToeBase : kRightToeBase;
        r.push_back(direct(up));                  // UPPER_LEG
        r.push_back(direct(leg));                 // LOWER_LEG
        r.push_back(between(leg, foot, 0.9f));    // FOOT_ANKLE_TWIST
        r.push_back(direct(foot));                // FOOT_ANKLE
        r.push_back(between(foot, toe, 0.2f));    // FOOT_SUBTALAR
        r.push_back(between(foot, toe, 0.6f));    // FOOT_TRANSVERSE
        r.push_back(direct(toe));                 // FOOT_BALL
    }
}

std::vector<JointRule> htc_rules(float s) {
    return {direct(kHips),          // PELVIS
            direct(kLeftUpLeg),     // LEFT_HIP
            direct(kLeftLeg),       // LEFT_KNEE
            direct(kLeftFoot),      // LEFT_ANKLE
            direct(kLeftToeBase),   // LEFT_FEET
            direct(kRightUpLeg),
            direct(kRightLeg),
            direct(kRightFoot),
            direct(kRightToeBase),
            between(kHips, kSpine, 0.5f),  // WAIST
            direct(kSpine),                // SPINE_LOWER
            direct(kSpine1),               // SPINE_MIDDLE
            direct(kSpine2),               // SPINE_HIGH
            between(kSpine2, kNeck, 0.5f), // CHEST
            direct(kNeck),
            direct(kHead),
            direct(kLeftShoulder),  // LEFT_CLAVICLE
            between(kLeftShoulder, kLeftArm, 0.5f, Vector3f(0.f, 0.f, 0.04f * s)),  // LEFT_SCAPULA
            direct(kLeftArm),
            direct(kLeftForeArm),   // LEFT_ELBOW
            direct(kLeftHand),      // LEFT_WRIST
            direct(kRightShoulder),
            between(kRightShoulder, kRightArm, 0.5f, Vector3f(0.f, 0.f, 0.04f * s)),
            direct(kRightArm),
            direct(kRightForeArm),
            direct(kRightHand)};
}

std::vector<JointRule> rules_for(JointSet set, float s, bool flexed) {
    std::vector<JointRule> r;
    if (set == JointSet::kHTC) return htc_rules(s);
    add_fb_trunk(r, s);
    add_fb_hands(r, s, flexed);
    if (set == JointSet::kMetaFullBody) add_meta_legs(r);
    return r;
}

std::vector<int> parents_for(JointSet set) {
    if (set == JointSet::kHTC)
        return {-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 12, 13, 14, 13, 16, 17, 18, 19, 13, 21, 22, 23, 24};
    std::vector<int> p = {-1, 0, 1, 2, 3, 4, 5, 6, 5, 8, 9, 10, 11, 5, 13, 14, 15, 16};
    for (int side = 0; side < 2; ++side) {
        const int base = 18 + 26 * side, wrist = base + 1, lower_arm = side == 0 ? 11 : 16;
        p.push_back(wrist);      // PALM
        p.push_back(lower_arm);  // WRIST
        int k = base + 2;
        for (int digit = 0; digit < 5; ++digit) {
            const int n = digit == 0 ? 4 : 5;
            for (int j = 0; j < n; ++j, ++k) p.push_back(j == 0 ? wrist : k - 1);
        }
    }
    if (set == JointSet::kMetaFullBody)
        for (int side = 0; side < 2; ++side) {
            const int b = 70 + 7 * side;
            for (int parent : {1, b, b + 1, b + 1, b + 3, b + 4, b + 5}) p.push_back(parent);
        }
    return p;
}

void apply_rules(const std::vector<JointRule>& rules, const Vector3f* ap, const Quaternionf* aq, Vector3f* out_p,
                 Quaternionf* out_q) {
    const int n = int(rules.size());
    for (int j = 0; j < n; ++j) {
        const JointRule& r = rules[j];
        if (r.source == JointSource::kRoot) {
            // On the floor (y = 0 of the base space) under the hips, turned to the hips' heading.
            const Vector3f fwd = aq[r.a] * Vector3f(0.f, 0.f, -1.f);
            const float yaw = std::atan2(-fwd.x(), -fwd.z());
            out_p[j] = Vector3f(ap[r.a].x(), 0.f, ap[r.a].z());
            out_q[j] = Quaternionf(Eigen::AngleAxisf(std::isfinite(yaw) ? yaw : 0.f, Vector3f::UnitY()));
            continue;
        }
        out_p[j] = (1.f - r.t) * ap[r.a] + r.t * ap[r.b] + aq[r.a] * r.offset;
        out_q[j] = aq[r.a] * r.rotation;
    }
}

}  // namespace

int joint_count(JointSet set) {
    switch (set) {
        case JointSet::kFB: return XR_BODY_JOINT_COUNT_FB;
        case JointSet::kMetaFullBody: return XR_FULL_BODY_JOINT_COUNT_META;
        case JointSet::kHTC: return XR_BODY_JOINT_COUNT_HTC;
    }
    return 0;
}

const char* joint_set_name(JointSet set) {
    switch (set) {
        case JointSet::kFB: return "XR_BODY_JOINT_SET_DEFAULT_FB";
        case JointSet::kMetaFullBody: return "XR_BODY_JOINT_SET_FULL_BODY_META";
        case JointSet::kHTC: return "XR_BODY_JOINT_SET_FULL_HTC";
    }
    return "?";
}

JointMap::JointMap(JointSet set, const Skeleton& avatar) : set_(set) {
    const float h = avatar.height();
    const float s = h > 0.1f && std::isfinite(h) ? h / kDefaultAvatarHeight : 1.f;
    rules_ = rules_for(set, s, /*flexed=*/true);
    parents_ = parents_for(set);
    // Rest pose: the avatar's T-pose (identity local rotations), hips over the origin, flat hands.
    const int na = avatar.size() < kNumAvatarJoints ? avatar.size() : kNumAvatarJoints;
    std::array<Vector3f, kNumAvatarJoints> ap;
    std::array<Quaternionf, kNumAvatarJoints> aq;
    ap.fill(Vector3f::Zero());
    aq.fill(Quaternionf::Identity());
    const auto rest = intentbody::rest_positions(avatar);
    for (int j = 0; j < na; ++j) ap[j] = rest[j] - Vector3f(rest[0].x(), 0.f, rest[0].z());
    const auto flat = rules_for(set, s, /*flexed=*/false);
    rest_p_.resize(flat.size());
    rest_q_.resize(flat.size());
    apply_rules(flat, ap.data(), aq.data(), rest_p_.data(), rest_q_.data());
}

void JointMap::apply(const Vector3f* ap, const Quaternionf* aq, Vector3f* out_p, Quaternionf* out_q) const {
    apply_rules(rules_, ap, aq, out_p, out_q);
}

}  // namespace intentbody::layer
