#include "estimator/body_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace intentbody {

using Eigen::Quaternionf;
using Eigen::Vector3f;

FitJoints::FitJoints(const Skeleton& s) {
    head = s.index_of("Head");
    head_top = s.index_of("HeadTop_End");
    if (head < 0 || head_top < 0 || s.parents[size_t(head_top)] != head) head_top = -1;
    const char* arms[2] = {"LeftArm", "RightArm"};
    const char* forearms[2] = {"LeftForeArm", "RightForeArm"};
    const char* hands[2] = {"LeftHand", "RightHand"};
    const char* shoulders[2] = {"LeftShoulder", "RightShoulder"};
    const char* up_legs[2] = {"LeftUpLeg", "RightUpLeg"};
    const char* legs[2] = {"LeftLeg", "RightLeg"};
    const char* feet[2] = {"LeftFoot", "RightFoot"};
    const char* toes[2] = {"LeftToeBase", "RightToeBase"};
    const char* toe_ends[2] = {"LeftToe_End", "RightToe_End"};
    for (int k = 0; k < 2; ++k) {
        up_leg[k] = s.index_of(up_legs[k]);
        leg[k] = s.index_of(legs[k]);
        foot[k] = s.index_of(feet[k]);
        toe[k] = s.index_of(toes[k]);
        toe_end[k] = s.index_of(toe_ends[k]);
        if (up_leg[k] < 0 || leg[k] < 0 || foot[k] < 0 || toe[k] < 0 || s.parents[size_t(leg[k])] != up_leg[k] ||
            s.parents[size_t(foot[k])] != leg[k] || s.parents[size_t(toe[k])] != foot[k])
            up_leg[k] = leg[k] = foot[k] = toe[k] = -1;
        if (toe[k] < 0 || (toe_end[k] >= 0 && s.parents[size_t(toe_end[k])] != toe[k])) toe_end[k] = -1;
        arm[k] = s.index_of(arms[k]);
        forearm[k] = s.index_of(forearms[k]);
        hand[k] = s.index_of(hands[k]);
        // The chain must be arm -> forearm -> hand for two-bone IK.
        if (arm[k] < 0 || forearm[k] < 0 || hand[k] < 0 || s.parents[size_t(forearm[k])] != arm[k] ||
            s.parents[size_t(hand[k])] != forearm[k])
            arm[k] = forearm[k] = hand[k] = -1;
        if (hand[k] >= 0 && s.offsets[size_t(hand[k])].norm() > 1e-6f) forearm_rest[k] = s.offsets[size_t(hand[k])].normalized();
        // The clavicle helps only when the skeleton has one as the arm's parent (LeftShoulder -> LeftArm).
        shoulder[k] = s.index_of(shoulders[k]);
        if (arm[k] < 0 || shoulder[k] < 0 || s.parents[size_t(arm[k])] != shoulder[k]) shoulder[k] = -1;
    }
}

Vector3f head_joint_target(const Pose& hmd, float scale) {
    return hmd.position - hmd.orientation * (hmd_offset() * scale);
}

Vector3f wrist_target(const Pose& c, bool left, float scale) {
    return c.position - wrist_from_grip(c.orientation, left) * (grip_offset(left) * scale);
}

Vector3f anchor_head(const TrackingSample& in, float scale, float amount, bool vertical, const FitJoints& j,
                     BodyFrame* body) {
    if (j.head < 0 || j.head >= body->joint_count || !(in.flags & kHeadValid)) return Vector3f::Zero();
    Vector3f d = (head_joint_target(in.head, scale) - body->positions[size_t(j.head)]) * amount;
    if (!vertical) d.y() = 0.f;
    if (!d.allFinite()) return Vector3f::Zero();
    for (int k = 0; k < body->joint_count; ++k) body->positions[size_t(k)] += d;
    return d;
}

namespace {
// A tracked orientation the fitting may take: finite and of unit norm within 1 %.
bool is_rotation(const Quaternionf& q) { return q.coeffs().allFinite() && std::fabs(q.squaredNorm() - 1.f) < 1e-2f; }
}  // namespace

void face_headset(const TrackingSample& in, const FitJoints& j, BodyFrame* body) {
    if (j.head < 0 || j.head >= body->joint_count || !(in.flags & kHeadValid) || !is_rotation(in.head.orientation)) return;
    auto& P = body->positions;
    auto& Q = body->orientations;
    const Quaternionf to = in.head.orientation.normalized();
    if (j.head_top >= 0 && j.head_top < body->joint_count) {
        const Quaternionf turn = to * Q[size_t(j.head)].conjugate();
        P[size_t(j.head_top)] = P[size_t(j.head)] + turn * (P[size_t(j.head_top)] - P[size_t(j.head)]);
        Q[size_t(j.head_top)] = (turn * Q[size_t(j.head_top)]).normalized();
    }
    Q[size_t(j.head)] = to;
}

bool two_bone_ik(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& target, const Vector3f& bend,
                 TwoBoneResult* out) {
    const float l1 = (b - a).norm(), l2 = (c - b).norm();
    const Vector3f to_target = target - a;
    float d = to_target.norm();
    if (!(l1 > 1e-4f) || !(l2 > 1e-4f) || !(d > 1e-4f) || !target.allFinite() || !bend.allFinite()) return false;
    const Vector3f u = to_target / d;
    d = std::clamp(d, std::fabs(l1 - l2) + 1e-3f, l1 + l2 - 1e-4f);
    Vector3f v = bend - u * u.dot(bend);
    if (v.norm() < 1e-5f) v = (b - a) - u * u.dot(b - a);
    if (v.norm() < 1e-5f) v = u.unitOrthogonal();
    v.normalize();
    const float cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.f * l1 * d), -1.f, 1.f);
    out->b = a + l1 * (cos_a * u + std::sqrt(1.f - cos_a * cos_a) * v);
    out->c = a + d * u;
    out->upper = Quaternionf::FromTwoVectors(b - a, out->b - a);
    out->lower = Quaternionf::FromTwoVectors(out->upper * (c - b), out->c - out->b) * out->upper;
    return true;
}

Vector3f knee_bend(const BodyFrame& body, int hip, int knee, float scale) {
    const Vector3f forward = body.orientations[0] * Vector3f(0.f, 0.f, -1.f);  // the avatar faces -Z at rest
    return body.positions[size_t(knee)] - body.positions[size_t(hip)] + 0.05f * scale * forward;
}

namespace {

// Out of the arm's reach, the clavicle turns the shoulder joint towards the target, by the least
// angle that brings the target within reach and at most kMaxClavicleTurnRad (people shrug and
// reach forward with the shoulder; the spine stays as estimated).
constexpr float kMaxClavicleTurnRad = 0.45f;  // about 26 degrees

void turn_clavicle(BodyFrame* s, int clavicle, int arm, int forearm, int hand, const Vector3f& target) {
    auto& P = s->positions;
    auto& Q = s->orientations;
    const Vector3f pivot = P[size_t(clavicle)];
    const float reach = (P[size_t(forearm)] - P[size_t(arm)]).norm() + (P[size_t(hand)] - P[size_t(forearm)]).norm();
    if (!((target - P[size_t(arm)]).norm() > reach)) return;
    const Vector3f a = P[size_t(arm)] - pivot, t = target - pivot;
    const float c = a.norm(), tn = t.norm();
    Vector3f axis = a.cross(t);
    if (!(c > 1e-4f) || !(tn > 1e-4f) || !(axis.norm() > 1e-6f)) return;
    axis.normalize();
    const float phi = std::acos(std::clamp(a.dot(t) / (c * tn), -1.f, 1.f));
    // |target - a'| = reach where a' is `a` turned by theta towards t: cos(phi - theta) = k.
    const float k = (tn * tn + c * c - reach * reach) / (2.f * c * tn);
    const float theta = std::min({kMaxClavicleTurnRad, phi, k >= 1.f ? phi : phi - std::acos(std::max(k, -1.f))});
    if (!(theta > 0.f)) return;
    const Quaternionf turn(Eigen::AngleAxisf(theta, axis));
    for (int j : {clavicle, arm, forearm, hand}) {
        P[size_t(j)] = pivot + turn * (P[size_t(j)] - pivot);
        Q[size_t(j)] = (turn * Q[size_t(j)]).normalized();
    }
}

// The elbow's bend direction for reach_hand: the estimate's elbow (relative to the shoulder joint
// a), turned by `share` towards the elbow a straight wrist implies, `forearm` (elbow to wrist, unit)
// back from the wrist target. Both are taken orthogonal to the line a-target, as two_bone_ik does.
Vector3f elbow_bend(const Vector3f& a, const Vector3f& elbow, const Vector3f& target, const Vector3f& forearm,
                    float forearm_length, float share) {
    const Vector3f estimate = elbow - a;
    const Vector3f line = target - a;
    if (!(share > 0.f) || !(line.norm() > 1e-4f) || !forearm.allFinite()) return estimate;
    const Vector3f u = line.normalized();
    Vector3f from_net = estimate - u * u.dot(estimate);
    Vector3f from_hand = target - forearm * forearm_length - a;
    from_hand -= u * u.dot(from_hand);
    if (!(from_hand.norm() > 1e-5f)) return estimate;
    if (!(from_net.norm() > 1e-5f)) return from_hand;
    return (1.f - share) * from_net.normalized() + share * from_hand.normalized();
}

void reach_hand(BodyFrame* s, int clavicle, int arm, int forearm, int hand, const Vector3f& target,
                const Quaternionf& controller, const Vector3f& forearm_rest, float elbow_from_hand) {
    auto& P = s->positions;
    auto& Q = s->orientations;
    if (clavicle >= 0) turn_clavicle(s, clavicle, arm, forearm, hand, target);
    // `controller` is the wrist orientation its grip pose stands for (skeleton.h wrist_from_grip):
    // the hand turns as the controller does, and the forearm follows it where elbow_from_hand says.
    const bool unit = is_rotation(controller);
    const Quaternionf wrist = controller.normalized();
    const Vector3f bend = elbow_bend(P[size_t(arm)], P[size_t(forearm)], target, wrist * forearm_rest,
                                     (P[size_t(hand)] - P[size_t(forearm)]).norm(), unit ? elbow_from_hand : 0.f);
    TwoBoneResult r;
    if (!two_bone_ik(P[size_t(arm)], P[size_t(forearm)], P[size_t(hand)], target, bend, &r)) return;
    Q[size_t(arm)] = (r.upper * Q[size_t(arm)]).normalized();
    Q[size_t(forearm)] = (r.lower * Q[size_t(forearm)]).normalized();
    Q[size_t(hand)] = unit ? wrist : (r.lower * Q[size_t(hand)]).normalized();
    P[size_t(forearm)] = r.b;
    P[size_t(hand)] = r.c;
}

}  // namespace

void reach_hands(const TrackingSample& in, float scale, const FitJoints& j, float elbow_from_hand, BodyFrame* body) {
    const Pose* c[2] = {&in.left, &in.right};
    const uint32_t valid[2] = {kLeftValid, kRightValid};
    for (int k = 0; k < 2; ++k)
        if ((in.flags & valid[k]) && j.hand[k] >= 0 && j.hand[k] < body->joint_count)
            reach_hand(body, j.shoulder[k], j.arm[k], j.forearm[k], j.hand[k], wrist_target(*c[k], k == 0, scale),
                       wrist_from_grip(c[k]->orientation, k == 0), j.forearm_rest[k], elbow_from_hand);
}

void FootLock::reset() {
    for (Foot& f : feet_) f = Foot{};
}

void FootLock::apply(const FitJoints& j, float scale, float dt, BodyFrame* body) {
    auto& P = body->positions;
    auto& Q = body->orientations;
    const float ease = dt > 0.f && opt_.release_s > 0.f ? dt / opt_.release_s : 1.f;
    for (int k = 0; k < 2; ++k) {
        Foot& f = feet_[k];
        if (j.toe[k] < 0 || j.toe[k] >= body->joint_count) continue;
        const Vector3f toe = P[size_t(j.toe[k])];
        const float speed = f.have_prev && dt > 0.f ? Vector3f(toe - f.prev_toe).cwiseProduct(Vector3f(1, 0, 1)).norm() / dt
                                                    : 0.f;
        f.prev_toe = toe;
        f.have_prev = true;
        const bool contact = toe.y() < opt_.contact_height_m * scale && speed < opt_.contact_speed_m_s;
        Vector3f want = Vector3f::Zero();
        if (f.pinned) {
            want = f.pin - toe;
            want.y() = 0.f;
            if (!(toe.y() < opt_.contact_height_m * scale) || want.norm() > opt_.release_m * scale) f.pinned = false;
        }
        if (!f.pinned && contact && f.weight <= 0.f) {  // a new contact, once the last one has eased out
            f.pinned = true;
            f.pin = toe;
            want = Vector3f::Zero();
        }
        if (f.pinned) {
            f.weight = 1.f;
            f.offset = want;
        } else {
            f.weight = std::max(0.f, f.weight - ease);
        }
        const Vector3f d = f.offset * f.weight;
        if (!(d.squaredNorm() > 1e-10f) || !d.allFinite()) continue;
        // Thigh and shin bend so the ankle moves by d; the foot keeps its orientation and moves along.
        const int hip = j.up_leg[k], knee = j.leg[k], ankle = j.foot[k];
        TwoBoneResult r;
        if (!two_bone_ik(P[size_t(hip)], P[size_t(knee)], P[size_t(ankle)], P[size_t(ankle)] + d, knee_bend(*body, hip, knee, scale), &r))
            continue;
        const Vector3f moved = r.c - P[size_t(ankle)];
        Q[size_t(hip)] = (r.upper * Q[size_t(hip)]).normalized();
        Q[size_t(knee)] = (r.lower * Q[size_t(knee)]).normalized();
        P[size_t(knee)] = r.b;
        P[size_t(ankle)] = r.c;
        P[size_t(j.toe[k])] += moved;
        if (j.toe_end[k] >= 0) P[size_t(j.toe_end[k])] += moved;
    }
}

void OneEuroChannels::configure(float min_cutoff_hz, float beta, float d_cutoff_hz) {
    min_cutoff_ = min_cutoff_hz;
    beta_ = beta;
    d_cutoff_ = d_cutoff_hz;
    started_ = false;
}

void OneEuroChannels::filter(float* x, int n, float dt) {
    n = std::clamp(n, 0, kMaxChannels);
    if (!started_ || !(dt > 0.f)) {
        started_ = true;
        std::copy(x, x + n, x_.begin());
        std::fill(dx_.begin(), dx_.begin() + n, 0.f);
        return;
    }
    // The smoothing factor of a cutoff c: 1 / (1 + tau / dt) with tau = 1 / (2 pi c), i.e.
    // w c / (w c + 1) with w = 2 pi dt.
    const float w = 2.f * std::numbers::pi_v<float> * dt, inv_dt = 1.f / dt;
    const float a_d = w * d_cutoff_ / (w * d_cutoff_ + 1.f);
    float* xs = x_.data();
    float* dxs = dx_.data();
    for (int i = 0; i < n; ++i) {
        const float dx = dxs[i] + a_d * ((x[i] - xs[i]) * inv_dt - dxs[i]);
        const float wc = w * (min_cutoff_ + beta_ * std::fabs(dx));
        dxs[i] = dx;
        xs[i] += wc / (wc + 1.f) * (x[i] - xs[i]);
        x[i] = xs[i];
    }
}

BodySmoother::BodySmoother(float strength, float beta) : enabled_(strength > 0.f) {
    const float min_cutoff = 24.f * std::pow(0.05f, std::min(strength, 1.f));
    for (int k = 0; k < kStages; ++k) {
        p_[size_t(k)].configure(min_cutoff, beta, 1.f);
        q_[size_t(k)].configure(min_cutoff, beta, 1.f);
    }
}

void BodySmoother::reset() {
    for (int k = 0; k < kStages; ++k) {
        p_[size_t(k)].reset();
        q_[size_t(k)].reset();
    }
    have_prev_ = false;
}

void BodySmoother::apply(BodyFrame* body, float dt) {
    if (!enabled_) return;
    const int J = std::clamp(body->joint_count, 0, kMaxBodyJoints);
    // Positions and orientations are contiguous floats (Vector3f: x y z, Quaternionf: x y z w).
    static_assert(sizeof(Vector3f) == 3 * sizeof(float) && sizeof(Quaternionf) == 4 * sizeof(float));
    for (int j = 0; have_prev_ && j < J; ++j) {
        Quaternionf& q = body->orientations[size_t(j)];
        if (q.dot(prev_q_[size_t(j)]) < 0.f) q.coeffs() = -q.coeffs();
    }
    for (auto& stage : p_) stage.filter(body->positions[0].data(), 3 * J, dt);
    for (auto& stage : q_) stage.filter(body->orientations[0].coeffs().data(), 4 * J, dt);
    for (int j = 0; j < J; ++j) {
        Quaternionf& q = body->orientations[size_t(j)];
        const float n = q.norm();
        q = n > 1e-6f ? Quaternionf(q.coeffs() / n) : Quaternionf::Identity();
        prev_q_[size_t(j)] = q;
    }
    have_prev_ = true;
}

}  // namespace intentbody
