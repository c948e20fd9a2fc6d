#include "estimator/ik_body.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/rotation.h"

namespace intentbody {

using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

Vector3f horizontal(Vector3f v) {
    v.y() = 0.f;
    return v;
}

// The heading (radians about +Y, 0 = facing -Z) of a frame's forward (-Z) axis; when that points
// nearly straight up or down, of its up axis (a head looking down faces where its top points).
float heading_of_frame(const Quaternionf& q) {
    Vector3f f = horizontal(q * Vector3f(0.f, 0.f, -1.f));
    if (f.norm() < 0.2f) {
        const Vector3f fwd = q * Vector3f(0.f, 0.f, -1.f);
        f = horizontal(q * Vector3f::UnitY()) * (fwd.y() < 0.f ? 1.f : -1.f);
    }
    if (!(f.norm() > 1e-6f)) return 0.f;
    return std::atan2(-f.x(), -f.z());
}

// Share of the way per frame of a first-order follow with time constant tau.
float follow(float dt, float tau) { return tau > 0.f && dt > 0.f ? 1.f - std::exp(-dt / tau) : 1.f; }

bool finite_body(const BodyFrame& b) {
    for (int j = 0; j < b.joint_count; ++j)
        if (!b.positions[size_t(j)].allFinite() || !b.orientations[size_t(j)].coeffs().allFinite()) return false;
    return true;
}

}  // namespace

void place_foot(const FitJoints& j, int k, const Vector3f& ankle, const Quaternionf& foot, const Vector3f& bend,
                BodyFrame* body) {
    const int hip = j.up_leg[k], knee = j.leg[k], an = j.foot[k], toe = j.toe[k], end = j.toe_end[k];
    if (hip < 0 || an >= body->joint_count || toe >= body->joint_count || end >= body->joint_count) return;
    auto& P = body->positions;
    auto& Q = body->orientations;
    TwoBoneResult r;
    if (!two_bone_ik(P[size_t(hip)], P[size_t(knee)], P[size_t(an)], ankle, bend, &r)) return;
    Q[size_t(hip)] = (r.upper * Q[size_t(hip)]).normalized();
    Q[size_t(knee)] = (r.lower * Q[size_t(knee)]).normalized();
    P[size_t(knee)] = r.b;
    // The toe chain moves rigidly with the foot: turned from the old foot orientation to the new.
    const Quaternionf turn = (foot * Q[size_t(an)].conjugate()).normalized();
    const Vector3f old_ankle = P[size_t(an)];
    P[size_t(an)] = r.c;
    Q[size_t(an)] = foot.normalized();
    for (int t : {toe, end}) {
        if (t < 0) continue;
        P[size_t(t)] = r.c + turn * (P[size_t(t)] - old_ankle);
        Q[size_t(t)] = (turn * Q[size_t(t)]).normalized();
    }
}

void FootStep::start(const Vector3f& p, const Quaternionf& q) {
    active = true;
    u = 0.f;
    from = p;
    from_q = q;
}

bool FootStep::advance(float dt, float duration_s, float lift_m, const Vector3f& to, const Quaternionf& to_q,
                       Vector3f* p, Quaternionf* q) {
    u += duration_s > 0.f ? dt / duration_s : 1.f;
    const float s = std::clamp(u, 0.f, 1.f), e = s * s * (3.f - 2.f * s);
    const float length = horizontal(to - from).norm();
    const float lift = lift_m * std::min(1.f, length / 0.1f) * std::sin(kPi * s);  // short steps lift less
    *p = from + (to - from) * e + Vector3f(0.f, lift, 0.f);
    *q = from_q.slerp(e, to_q).normalized();
    if (s >= 1.f) active = false;
    return !active;
}

// --- IkBody ---

IkBody::IkBody(const Skeleton& skeleton, float scale, IkBodyOptions options)
    : skeleton_(skeleton), scale_(scale), opt_(options), fit_(skeleton_) {
    if (skeleton_.size() > kMaxBodyJoints)
        throw std::invalid_argument("IkBody: skeleton: expected at most " + std::to_string(kMaxBodyJoints) +
                                    " joints, found " + std::to_string(skeleton_.size()));
    auto need = [](int j, const char* name) {
        if (j < 0) throw std::invalid_argument(std::string("IkBody: skeleton: expected a joint chain for ") + name);
    };
    need(fit_.head, "Head");
    for (int k = 0; k < 2; ++k) {
        need(fit_.hand[k], k == 0 ? "LeftArm -> LeftForeArm -> LeftHand" : "RightArm -> RightForeArm -> RightHand");
        need(fit_.toe[k], k == 0 ? "LeftUpLeg -> LeftLeg -> LeftFoot -> LeftToeBase"
                                 : "RightUpLeg -> RightLeg -> RightFoot -> RightToeBase");
    }
    // The head's ancestors below the root, root first.
    int stack[kMaxBodyJoints], n = 0;
    for (int p = skeleton_.parents[size_t(fit_.head)]; p > 0; p = skeleton_.parents[size_t(p)]) stack[n++] = p;
    if (skeleton_.parents[size_t(fit_.head)] < 0 || n == 0)
        throw std::invalid_argument("IkBody: skeleton: expected the Head below a spine, found it at the root");
    for (int i = 0; i < n; ++i) chain_[size_t(i)] = stack[n - 1 - i];
    chain_len_ = n;
    // Hanging arms: the upper arm turned from the T-pose's horizontal down to 80 degrees below it,
    // the forearm bent 30 degrees forward (so the elbow points back: the bend plane reach_hands keeps).
    constexpr float kDown = 80.f * kPi / 180.f, kBend = 30.f * kPi / 180.f;
    arm_rest_[0] = Quaternionf(Eigen::AngleAxisf(kDown, Vector3f::UnitZ()));
    arm_rest_[1] = Quaternionf(Eigen::AngleAxisf(-kDown, Vector3f::UnitZ()));
    forearm_rest_[0] = Quaternionf(Eigen::AngleAxisf(-kBend, Vector3f::UnitY()));
    forearm_rest_[1] = Quaternionf(Eigen::AngleAxisf(kBend, Vector3f::UnitY()));
    const std::vector<Vector3f> rest = rest_positions(skeleton_);
    for (int k = 0; k < 2; ++k) ankle_rest_y_[k] = rest[size_t(fit_.foot[k])].y();
    reset();
}

void IkBody::reset() {
    started_ = false;
    heading_ = 0.f;
    hips_velocity_ = Vector3f::Zero();
    for (Foot& f : feet_) f = Foot{};
}

void IkBody::solve(const TrackingSample& s, float dt, BodyFrame* out) {
    const int J = skeleton_.size();
    out->t = s.t;
    out->joint_count = J;
    Vector3f head = last_head_;
    Quaternionf head_q = last_head_q_;
    if ((s.flags & kHeadValid) && s.head.position.allFinite() && s.head.orientation.coeffs().allFinite() &&
        s.head.orientation.squaredNorm() > 1e-6f) {
        head_q = s.head.orientation.normalized();
        head = head_joint_target(Pose{s.head.position, head_q}, scale_);
    } else if (!started_) {
        out->valid = false;
        return;
    }
    last_head_ = head;
    last_head_q_ = head_q;

    // Spine and pelvis from the head.
    const float head_heading = heading_of_frame(head_q);
    heading_ = started_ ? heading_ + wrap_angle(head_heading - heading_) * follow(dt, opt_.heading_follow_s) : head_heading;
    heading_ = wrap_angle(heading_);
    const Quaternionf body_yaw = yaw_quat(heading_);
    const Quaternionf tilt = (body_yaw.conjugate() * head_q).normalized();
    for (int j = 0; j < J; ++j) local_[size_t(j)] = Quaternionf::Identity();
    local_[0] = body_yaw;
    Quaternionf world = body_yaw;
    for (int i = 0; i < chain_len_; ++i) {
        const bool neck = i == chain_len_ - 1 && chain_len_ > 1;
        const float share = neck ? opt_.neck_tilt_share : opt_.spine_tilt_share / float(std::max(1, chain_len_ - 1));
        const Quaternionf l = Quaternionf::Identity().slerp(share, tilt).normalized();
        local_[size_t(chain_[size_t(i)])] = l;
        world = world * l;
    }
    local_[size_t(fit_.head)] = (world.conjugate() * head_q).normalized();
    for (int k = 0; k < 2; ++k) {
        local_[size_t(fit_.arm[k])] = arm_rest_[size_t(k)];
        local_[size_t(fit_.forearm[k])] = forearm_rest_[size_t(k)];
    }
    forward_kinematics(skeleton_, local_.data(), Vector3f::Zero(), out->positions.data(), out->orientations.data());
    const Vector3f shift = head - out->positions[size_t(fit_.head)];
    for (int j = 0; j < J; ++j) out->positions[size_t(j)] += shift;
    const Vector3f hips = out->positions[0];
    if (started_ && dt > 0.f)
        hips_velocity_ += (horizontal(hips - prev_hips_) / dt - hips_velocity_) * follow(dt, 0.1f);
    prev_hips_ = hips;

    // Feet: planted at the stance from the hips, stepping when the pelvis has moved away from them.
    Vector3f rest[2];
    Vector3f lead = hips_velocity_ * opt_.step_lead_s;
    const float max_lead = 0.3f * scale_;
    if (lead.norm() > max_lead) lead *= max_lead / lead.norm();
    for (int k = 0; k < 2; ++k) {
        const Vector3f hip = out->positions[size_t(fit_.up_leg[k])];
        const Vector3f under = Vector3f(hip.x(), ankle_rest_y_[k], hip.z()) + body_yaw * opt_.stance.offset(k, scale_);
        rest[k] = under + lead;
        if (!started_) {
            feet_[k].p = under;
            feet_[k].q = body_yaw;
        }
    }
    if (!feet_[0].step.active && !feet_[1].step.active) {
        int pick = -1;
        float worst = 1.f;
        for (int k = 0; k < 2; ++k) {
            const float d = horizontal(feet_[k].p - rest[k]).norm() / (opt_.step.threshold_m * scale_);
            const float a = std::fabs(wrap_angle(heading_of_frame(feet_[k].q) - heading_)) / opt_.step.angle_rad;
            const float need = std::max(d, a);
            if (need > worst) worst = need, pick = k;
        }
        if (pick >= 0) feet_[pick].step.start(feet_[pick].p, feet_[pick].q);
    }
    const Vector3f knee_forward = body_yaw * Vector3f(0.f, 0.f, -1.f);
    for (int k = 0; k < 2; ++k) {
        Foot& f = feet_[k];
        if (f.step.active) f.step.advance(dt, opt_.step.duration_s, opt_.step.lift_m * scale_, rest[k], body_yaw, &f.p, &f.q);
        place_foot(fit_, k, f.p, f.q, knee_forward, out);
    }

    // Arms by two-bone IK to the controllers.
    reach_hands(s, scale_, fit_, opt_.elbow_from_hand, out);
    started_ = true;
    out->valid = finite_body(*out);
    if (!out->valid) reset();
}

// --- HeadSpeed, StillShare, blend_toward ---

float HeadSpeed::update(const TrackingSample& s, float scale, float dt) {
    const bool ok = (s.flags & kHeadValid) != 0 && s.head.position.allFinite() && s.head.orientation.coeffs().allFinite();
    if (!ok) {
        n_ = 0;
        return speed_ = -1.f;
    }
    head_ = head_joint_target(s.head, scale);
    ring_[size_t(at_)] = head_;
    at_ = (at_ + 1) % kRing;
    n_ = std::min(n_ + 1, kRing);
    const int back = std::min(n_ - 1, std::clamp(int(std::lround(window_s_ / std::max(dt, 1e-4f))), 1, kRing - 1));
    if (back == 0 || !(dt > 0.f)) return speed_ = 0.f;
    return speed_ = (head_ - ring_[size_t((at_ - 1 - back + 2 * kRing) % kRing)]).norm() / (float(back) * dt);
}

float StillShare::update(float head_speed, float head_height_ratio, float dt) {
    if (head_speed < 0.f) return share;
    const float target = std::clamp((move_speed_m_s - head_speed) / (move_speed_m_s - still_speed_m_s), 0.f, 1.f) *
                         std::clamp((head_height_ratio - crouch_ratio) / (stand_ratio - crouch_ratio), 0.f, 1.f);
    const float step = ramp_s > 0.f ? dt / ramp_s : 1.f;
    share += std::clamp(target - share, -step, step);
    return share;
}

void blend_toward(const Skeleton& sk, const FitJoints& j, const BodyFrame& peer, float share, BodyFrame* body) {
    const int J = sk.size();
    if (share <= 0.f || peer.joint_count != J || body->joint_count != J) return;
    std::array<bool, kMaxBodyJoints> own{};  // the arms and the head keep the body's rotations
    std::array<Quaternionf, kMaxBodyJoints> local;
    for (int i = 0; i < J; ++i) {
        const int p = sk.parents[size_t(i)];
        own[size_t(i)] = i == j.head || i == j.shoulder[0] || i == j.shoulder[1] || i == j.arm[0] || i == j.arm[1] ||
                         (p >= 0 && own[size_t(p)]);
        const auto lo = [&](const BodyFrame& b) {
            return p < 0 ? b.orientations[size_t(i)] : Quaternionf(b.orientations[size_t(p)].conjugate() * b.orientations[size_t(i)]);
        };
        local[size_t(i)] = own[size_t(i)] ? lo(*body) : lo(*body).slerp(share, lo(peer)).normalized();
    }
    const Vector3f hips = body->positions[0] + share * (peer.positions[0] - body->positions[0]);
    forward_kinematics(sk, local.data(), hips, body->positions.data(), body->orientations.data());
}

// --- FootPlant ---

void FootPlant::configure(const Skeleton& skeleton, const FitJoints& j) {
    if (j.head < 0 || j.foot[0] < 0 || j.foot[1] < 0) return;
    const std::vector<Vector3f> rest = rest_positions(skeleton);
    for (int k = 0; k < 2; ++k) {
        ankle_rest_y_[k] = rest[size_t(j.foot[k])].y();
        ankle_from_head_[k] = horizontal(rest[size_t(j.foot[k])] - rest[size_t(j.head)]) +
                              opt_.stance.offset(k, skeleton.height() / default_skeleton().height());
    }
}

void FootPlant::reset() {
    for (Foot& f : feet_) f = Foot{};
    frames_ = 0;
}

void IkBody::rescale(const Skeleton& skeleton, float scale, const Vector3f& floor_point) {
    IkBody resized(skeleton, scale, opt_);
    const float factor = scale / scale_;
    auto about_floor = [&](const Vector3f& p) { return Vector3f(floor_point + factor * (p - floor_point)); };
    resized.started_ = started_;
    resized.heading_ = heading_;
    resized.last_head_ = last_head_;
    resized.last_head_q_ = last_head_q_;
    resized.prev_hips_ = about_floor(prev_hips_);
    resized.hips_velocity_ = hips_velocity_;
    for (int k = 0; k < 2; ++k) {
        resized.feet_[k] = feet_[k];
        resized.feet_[k].p = about_floor(feet_[k].p);
        resized.feet_[k].p.y() = resized.ankle_rest_y_[k];
    }
    *this = std::move(resized);
}

void FootPlant::rescale(float factor, const Vector3f& floor_point) {
    for (int k = 0; k < 2; ++k) {
        Foot& f = feet_[k];
        f.pin = floor_point + factor * (f.pin - floor_point);
        f.resized = true;  // the next apply() puts a pinned one as low as the new legs reach (a
                           // body of the wrong size hung its feet above the floor or pushed them in)
        f.hips_at_pin = floor_point + factor * (f.hips_at_pin - floor_point);
    }
}

void FootPlant::apply(const TrackingSample& s, const HeadSpeed& head, const FitJoints& j, float scale, float dt,
                      const BodyFrame* peer, BodyFrame* body) {
    auto& P = body->positions;
    auto& Q = body->orientations;
    // The first pin stands under the tracked head; a lost head makes no new pins and keeps the
    // pinned feet where they are (speed < 0).
    const float speed = head.speed();
    const bool head_ok = speed >= 0.f;
    const Vector3f head_h = horizontal(head.head());
    const float head_heading = head_ok ? heading_of_frame(s.head.orientation) : 0.f;
    const bool still = speed >= 0.f && speed < opt_.still_speed_m_s;
    const bool moving = head_ok && speed > opt_.move_speed_m_s;
    const Vector3f hips = P[0];
    const float heading = heading_of_frame(Q[0]);
    if (frames_ < opt_.first_check_frames) ++frames_;
    const bool check_now = frames_ >= opt_.first_check_frames;
    for (int k = 0; k < 2; ++k) {
        Foot& f = feet_[k];
        const int hip = j.up_leg[k], knee = j.leg[k], an = j.foot[k];
        if (hip < 0 || j.toe[k] >= body->joint_count) continue;
        const Vector3f ankle = P[size_t(an)];
        const Quaternionf foot_q = Q[size_t(an)];
        const Vector3f bend = knee_bend(*body, hip, knee, scale);
        const float reach = (P[size_t(knee)] - P[size_t(hip)]).norm() + (ankle - P[size_t(knee)]).norm();
        // A pin's height at `at`: the standing ankle height, or as low as the network's hip reaches there.
        auto stand_height = [&](int side, const Vector3f& at) {
            const Vector3f hp = P[size_t(hip)];
            const float dh = horizontal(at - hp).norm(), r = std::max(0.f, reach - 0.002f * scale);
            return std::max(ankle_rest_y_[side], hp.y() - std::sqrt(std::max(0.f, r * r - dh * dh)));
        };
        if (f.state == State::kFree) {
            // The first pin after a restart is where the IK peer stands (`peer`'s foot; without
            // one, at the Stance from the hip as the standing skeleton has it below the tracked
            // head, facing the head's heading; the network's heading for the foot, upright): the
            // network's first frames, before its state has settled, put the feet anywhere.
            const bool first = f.first;
            if (still && (first || ankle.y() < ankle_rest_y_[k] + opt_.plant_height_m * scale) && ankle.allFinite()) {
                f.state = State::kPinned;
                f.first = false;
                const Vector3f under = peer && peer->valid ? horizontal(peer->positions[size_t(an)])
                                                           : Vector3f(head_h + yaw_quat(head_heading) * ankle_from_head_[k]);
                f.pin = first ? Vector3f(under.x(), stand_height(k, under), under.z()) : ankle;
                f.pin_q = first ? yaw_quat(heading_of_frame(foot_q)) : foot_q.normalized();
                f.hips_at_pin = hips;
                f.heading_at_pin = heading;
                if (first) place_foot(j, k, f.pin, f.pin_q, bend, body);
                f.check_first = first;
            }
            continue;  // free: the network's foot
        }
        if (f.state == State::kPinned && f.resized) f.pin.y() = stand_height(k, f.pin);  // rescale()
        f.resized = false;
        if (f.state == State::kPinned) {
            // While the head stays still the user stands: a pelvis that moves or turns away from
            // the pins is the network's, not the user's, and does not lift a foot. Nor while the
            // head is lost: an untracked head is not a head that moves.
            const bool pelvis_away = horizontal(hips - f.hips_at_pin).norm() > opt_.step.threshold_m * scale ||
                                     std::fabs(wrap_angle(heading - f.heading_at_pin)) > opt_.step.angle_rad;
            const bool head_moves = head_ok && !still;
            // The first pin, once the network has settled: a stance of the user's own (the
            // network's foot far from the IK peer's) is stepped to.
            const bool own_stance = f.check_first && check_now && horizontal(ankle - f.pin).norm() > opt_.first_check_m * scale;
            if (check_now) f.check_first = false;
            // Out of the leg's reach: a few cm while the head is still is the network's pelvis
            // rising (the leg straightens and the foot leaves the floor a little), not a step.
            const float beyond = (f.pin - P[size_t(hip)]).norm() - reach;
            const bool step = moving || (head_moves && pelvis_away) || own_stance ||
                              beyond > (head_moves ? 0.02f : 0.06f) * scale;
            if (!step) {
                place_foot(j, k, f.pin, f.pin_q, bend, body);
                continue;
            }
            f.state = State::kStepping;
            f.step.start(f.pin, f.pin_q);
        }
        Vector3f p;
        Quaternionf q;
        const bool done = f.step.advance(dt, opt_.step.duration_s, opt_.step.lift_m * scale, ankle, foot_q, &p, &q);
        place_foot(j, k, p, q, bend, body);
        if (done) f.state = State::kFree;
    }
}

}  // namespace intentbody
