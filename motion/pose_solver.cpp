#include "motion/pose_solver.h"

#include <algorithm>
#include <cmath>

namespace intentbody {
namespace {

using Vec = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

// Local and world state of the avatar, kept consistent by fk().
struct PoseState {
    const Skeleton& sk;
    std::array<Quat, kNumAvatarJoints> local, world;
    std::array<Vec, kNumAvatarJoints> pos;
    Vec root;

    void fk() { forward_kinematics(sk, local.data(), root, pos.data(), world.data()); }
    // Sets joint j's world orientation (its parent's world orientation must be current).
    void set_world(int j, const Quat& w) {
        const int p = sk.parents[j];
        local[j] = (p < 0 ? w : world[p].conjugate() * w).normalized();
        world[j] = w;
    }
    // Applies a world-space rotation `delta` to joint j (children follow after fk()).
    void rotate_world(int j, const Quat& delta) { set_world(j, (delta * world[j]).normalized()); }
};

Quat rotation_between(const Vec& a, const Vec& b) {
    if (a.squaredNorm() < 1e-12f || b.squaredNorm() < 1e-12f) return Quat::Identity();
    return Quat::FromTwoVectors(a, b);
}

// Interpolated world orientations for spine joints that have no target, between the nearest
// targeted joints above and below in the chain (Hips .. Head).
void fill_spine(const PoseTargets& t, std::array<Quat, kNumAvatarJoints>& w, std::array<bool, kNumAvatarJoints>& has) {
    const int chain[] = {kHips, kSpine, kSpine1, kSpine2, kNeck, kHead};
    constexpr int n = 6;
    for (int i = 0; i < n; ++i) {
        const int j = chain[i];
        if (has[j]) continue;
        int lo = -1, hi = -1;
        for (int k = i - 1; k >= 0; --k)
            if (has[chain[k]]) { lo = k; break; }
        for (int k = i + 1; k < n; ++k)
            if (has[chain[k]]) { hi = k; break; }
        if (lo >= 0 && hi >= 0)
            w[j] = w[chain[lo]].slerp(float(i - lo) / float(hi - lo), w[chain[hi]]).normalized();
        else if (lo >= 0)
            w[j] = w[chain[lo]];
        else if (hi >= 0)
            w[j] = w[chain[hi]];
        else
            w[j] = Quat::Identity();
        has[j] = true;
    }
}

// Analytic two-bone IK: rotates joints a (upper) and b (lower) so that joint c reaches `target`,
// bending in the plane through `pole` (or the current bend plane without one).
void two_bone(PoseState& s, int a, int b, int c, const Vec& target, const Vec* pole) {
    const Vec A = s.pos[a], B = s.pos[b], C = s.pos[c];
    const float l1 = (B - A).norm(), l2 = (C - B).norm();
    Vec to_t = target - A;
    float d = to_t.norm();
    if (l1 < 1e-6f || l2 < 1e-6f || d < 1e-6f) return;
    const Vec u = to_t / d;
    d = std::clamp(d, std::abs(l1 - l2) + 1e-4f, l1 + l2 - 1e-4f);
    // Bend direction: towards the pole, else the current elbow/knee, perpendicular to u.
    Vec hint = pole ? Vec(*pole - A) : Vec(B - A);
    Vec v = hint - u * u.dot(hint);
    if (v.squaredNorm() < 1e-10f) {
        v = (B - A) - u * u.dot(B - A);
        if (v.squaredNorm() < 1e-10f) v = u.unitOrthogonal();
    }
    v.normalize();
    const float cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.f * l1 * d), -1.f, 1.f);
    const float sin_a = std::sqrt(std::max(0.f, 1.f - cos_a * cos_a));
    const Vec B2 = A + l1 * (cos_a * u + sin_a * v);
    const Vec C2 = A + d * u;
    s.rotate_world(a, rotation_between(B - A, B2 - A));
    s.fk();
    s.rotate_world(b, rotation_between(s.pos[c] - s.pos[b], C2 - s.pos[b]));
    s.fk();
}

}  // namespace

void solve_pose(const Skeleton& sk, const PoseTargets& t, Quat* out_local, Vec* out_resolved) {
    PoseState s{sk, {}, {}, {}, t.hips_position};
    std::array<Vec, kNumAvatarJoints> target{};
    auto resolve = [&](int j) -> const Vec& {
        target[j] = t.relative_to[j] >= 0 ? Vec(s.pos[t.relative_to[j]] + t.position[j]) : t.position[j];
        return target[j];
    };
    std::array<Quat, kNumAvatarJoints> w = t.world;
    std::array<bool, kNumAvatarJoints> has = t.has_world;
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        if (!has[j]) w[j] = Quat::Identity();
        s.local[j] = Quat::Identity();
    }
    fill_spine(t, w, has);
    // Orientation pass, parents before children; joints without a target keep local identity.
    s.fk();
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        if (has[j]) s.set_world(j, w[j]);
        else {
            const int p = sk.parents[j];
            s.world[j] = p < 0 ? s.local[j] : Quat(s.world[p] * s.local[j]);
        }
    }
    s.fk();
    // Head position: damped CCD over the spine (neck first), then the head's own orientation.
    if (t.has_position[kHead]) {
        const Vec head_target = resolve(kHead);
        // The avatar's first spine bone is rigid in the pelvis; when a source bends more below
        // it than the avatar can follow, the Hips join in (the legs are solved afterwards).
        const int spine[] = {kNeck, kSpine2, kSpine1, kSpine, kHips};
        for (int pass = 0; pass < 2; ++pass) {
            const int joints = pass == 0 ? 4 : 5;
            for (int it = 0; it < (pass ? 200 : 40); ++it) {
                if ((s.pos[kHead] - head_target).norm() < 1e-4f) break;
                for (int i = 0; i < joints; ++i) {
                    const int j = spine[i];
                    const Vec to_end = s.pos[kHead] - s.pos[j], to_target = head_target - s.pos[j];
                    s.rotate_world(j, Quat::Identity().slerp(0.8f, rotation_between(to_end, to_target)));
                    s.fk();
                }
            }
            if ((s.pos[kHead] - head_target).norm() < 1e-3f) break;
        }
        s.set_world(kHead, w[kHead]);
        s.fk();
        // Arms hang off Spine2: restore the shoulders' world orientation after the spine moved.
        for (int j : {kLeftShoulder, kRightShoulder})
            if (has[j]) s.set_world(j, w[j]);
        s.fk();
        for (int j : {kLeftArm, kLeftForeArm, kRightArm, kRightForeArm, kLeftHand, kRightHand})
            if (has[j]) s.set_world(j, w[j]);
        s.fk();
    }
    struct Limb {
        int a, b, c;
    };
    for (const Limb& l : {Limb{kLeftArm, kLeftForeArm, kLeftHand}, Limb{kRightArm, kRightForeArm, kRightHand},
                          Limb{kLeftUpLeg, kLeftLeg, kLeftFoot}, Limb{kRightUpLeg, kRightLeg, kRightFoot}}) {
        if (!t.has_position[l.c]) continue;
        const Vec* pole = t.has_position[l.b] ? &resolve(l.b) : nullptr;
        two_bone(s, l.a, l.b, l.c, resolve(l.c), pole);
        // The wrist/ankle keeps its target world orientation; its children follow.
        if (has[l.c]) s.set_world(l.c, w[l.c]);
        s.fk();
        const int child = l.c == kLeftFoot ? kLeftToeBase : l.c == kRightFoot ? kRightToeBase : -1;
        if (child >= 0 && has[child]) {
            s.set_world(child, w[child]);
            s.fk();
        }
    }
    for (int j = 0; j < kNumAvatarJoints; ++j) out_local[j] = s.local[j];
    if (out_resolved)
        for (int j = 0; j < kNumAvatarJoints; ++j) out_resolved[j] = target[j];
}

}  // namespace intentbody
