#include "motion/operator_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "estimator/rotation.h"

namespace intentbody {
namespace {

using Vec = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

OperatorStyle make_style(const std::string& id, const std::string& group, unsigned seed) {
    std::mt19937 rng(seed);
    auto u = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
    OperatorStyle s;
    s.id = id;
    s.group = group;
    s.height_m = u(1.55f, 1.90f);
    s.seat_height_m = u(0.40f, 0.50f);
    s.torso_gain = u(0.3f, 0.9f);
    s.torso_limit_rad = u(0.25f, 0.6f);
    s.head_gain = u(0.5f, 1.0f);
    s.head_travel_m = u(0.10f, 0.30f);
    s.arm_gain = u(0.6f, 1.1f);
    s.hands_follow_body = u(0.0f, 0.8f);
    s.lean_follow_body = u(0.2f, 1.2f);
    s.reaction_delay_s = u(0.15f, 0.5f);
    s.tempo = u(0.9f, 1.1f);
    s.smoothing_s = u(0.04f, 0.15f);
    s.tremor_m = u(0.001f, 0.004f);
    s.noise_m = u(0.0005f, 0.002f);
    s.noise_rad = u(0.002f, 0.006f);
    s.latency_s = u(0.01f, 0.03f);
    return s;
}

// Splits a rotation into its yaw about +Y and the remaining tilt (as a rotation vector).
void yaw_and_tilt(const Quat& q, float* yaw, Vec* tilt) {
    *yaw = heading_of(q);
    *tilt = axis_angle_from_quat(Quat(yaw_quat(-*yaw) * q));
}

Vec clamp_norm(const Vec& v, float limit) {
    const float n = v.norm();
    return n > limit && n > 0 ? Vec(v * (limit / n)) : v;
}

}  // namespace

const std::vector<OperatorStyle>& default_operators() {
    static const std::vector<OperatorStyle> ops = [] {
        std::vector<OperatorStyle> v;
        for (int i = 1; i <= 3; ++i) v.push_back(make_style("C" + std::to_string(i), "creator", 1000u + i));
        for (int i = 1; i <= 6; ++i) v.push_back(make_style("H" + std::to_string(i), "heldout", 2000u + i));
        return v;
    }();
    return ops;
}

const OperatorStyle* find_operator(const std::string& id) {
    for (const auto& o : default_operators())
        if (o.id == id) return &o;
    return nullptr;
}

const char* operator_mode_name(OperatorMode m) { return m == OperatorMode::kDirect ? "direct" : "seated"; }

Recording simulate_operator(const MotionClip& target, const OperatorStyle& st, OperatorMode mode, const SimOptions& opt) {
    target.validate();
    if (!(opt.rate_hz > 0.0 && opt.rate_hz <= 10000.0))
        throw std::invalid_argument("simulate_operator: rate_hz " + std::to_string(opt.rate_hz) + ", expected (0, 10000] Hz");
    const int J = target.num_joints();
    const float ts = target.skeleton.height() / default_skeleton().height();  // target body scale
    std::mt19937 rng(opt.seed);
    std::normal_distribution<float> gauss(0.f, 1.f);
    std::uniform_real_distribution<float> phase(0.f, float(2 * std::numbers::pi)), freq(8.f, 12.f);
    float tremor_f[3][2], tremor_p[3][3];
    for (auto& f : tremor_f) f[0] = freq(rng), f[1] = freq(rng);
    for (auto& p : tremor_p) p[0] = phase(rng), p[1] = phase(rng), p[2] = phase(rng);

    Recording rec;
    rec.comments = {" operator " + st.id + " (" + st.group + ")", std::string(" mode ") + operator_mode_name(mode),
                    " simulated by intentbody operator_sim"};
    std::vector<Quat> local(J), world(J);
    std::vector<Vec> pos(J);
    // Target reference: frame 0 heading and Hips position (displacements are relative to it).
    clip_pose(target, 0, pos.data(), world.data());
    const float yaw0 = heading_of(world[kHips]);
    const Quat to_body = yaw_quat(-yaw0);
    const Vec hips0 = pos[kHips];
    const float t_arm = (target.skeleton.offsets[kLeftForeArm].norm() + target.skeleton.offsets[kLeftHand].norm());

    // The seated operator's body.
    const float os = st.height_m / default_skeleton().height();
    const Skeleton& av = default_skeleton();
    const Vec seat_hips(0.f, st.seat_height_m + 0.09f * os, 0.f);
    const float o_arm = (av.offsets[kLeftForeArm].norm() + av.offsets[kLeftHand].norm()) * os;
    const auto rest = rest_positions(av);
    const Vec shoulder_rel[2] = {(rest[kLeftArm] - rest[kHips]) * os, (rest[kRightArm] - rest[kHips]) * os};
    const Vec head_rel = (rest[kHead] - rest[kHips]) * os;
    const Vec neutral_head = seat_hips + head_rel;

    const int n = std::max(1, int(std::floor(target.duration() * opt.rate_hz)) + 1);
    Pose smooth[3];
    for (int i = 0; i < n; ++i) {
        const double t = i / opt.rate_hz;
        Pose p[3];  // head, left, right
        if (mode == OperatorMode::kDirect) {
            Vec root;
            sample_clip(target, t - st.latency_s, local.data(), &root);
            forward_kinematics(target.skeleton, local.data(), root, pos.data(), world.data());
            p[0].orientation = world[kHead];
            p[0].position = pos[kHead] + world[kHead] * (hmd_offset() * ts);
            p[1].orientation = world[kLeftHand];
            p[1].position = pos[kLeftHand] + world[kLeftHand] * (grip_offset(true) * ts);
            p[2].orientation = world[kRightHand];
            p[2].position = pos[kRightHand] + world[kRightHand] * (grip_offset(false) * ts);
        } else {
            const double tau = std::max(0.0, t - st.latency_s - st.reaction_delay_s) * st.tempo;
            Vec root;
            sample_clip(target, tau, local.data(), &root);
            forward_kinematics(target.skeleton, local.data(), root, pos.data(), world.data());
            // What the operator sees, in the target's own starting frame.
            const Vec d = to_body * (pos[kHips] - hips0);  // hips displacement (x right, y up, z back)
            const Quat chest_b = to_body * world[kSpine2];
            float twist;
            Vec tilt;
            yaw_and_tilt(chest_b, &twist, &tilt);
            // Torso: copied lean plus lean that stands for lower-body motion (towards a lateral
            // displacement, forward for a drop), within the operator's limit.
            Vec lean = tilt * st.torso_gain;
            lean.z() += -d.x() * st.lean_follow_body;                 // +Z rotation leans to -X
            lean.x() += std::min(0.f, d.y()) * st.lean_follow_body;    // drop: pitch forward (-X rotation)
            lean.y() = 0;
            lean = clamp_norm(lean, st.torso_limit_rad);
            const float op_twist = std::clamp(twist * st.torso_gain, -1.f, 1.f);
            const Quat torso = (yaw_quat(op_twist) * quat_from_axis_angle(lean)).normalized();
            Vec head = seat_hips + torso * head_rel;
            head = neutral_head + clamp_norm(head - neutral_head, st.head_travel_m);
            const Quat head_rel_q = world[kSpine2].conjugate() * world[kHead];
            const Quat head_q = (torso * Quat::Identity().slerp(st.head_gain, head_rel_q)).normalized();
            p[0].orientation = head_q;
            p[0].position = head + head_q * (hmd_offset() * os);
            const int wrist[2] = {kLeftHand, kRightHand}, shoulder[2] = {kLeftArm, kRightArm};
            for (int s = 0; s < 2; ++s) {
                const Vec v = world[kSpine2].conjugate() * (pos[wrist[s]] - pos[shoulder[s]]);
                const Vec sh = seat_hips + torso * shoulder_rel[s];
                Vec hand = torso * (v * (st.arm_gain * o_arm / t_arm)) + Vec(d.x(), d.y(), d.z()) * st.hands_follow_body;
                hand = sh + clamp_norm(hand, o_arm);
                const Quat hq = (torso * (world[kSpine2].conjugate() * world[wrist[s]])).normalized();
                p[1 + s].orientation = hq;
                p[1 + s].position = hand + hq * (grip_offset(s == 0) * os);
            }
            // Human movement is smooth: first-order low-pass at the operator's time constant.
            const float a = i == 0 ? 1.f : float(1.0 - std::exp(-1.0 / (opt.rate_hz * st.smoothing_s)));
            for (int k = 0; k < 3; ++k) {
                smooth[k].position = i == 0 ? p[k].position : Vec(smooth[k].position + a * (p[k].position - smooth[k].position));
                smooth[k].orientation = i == 0 ? p[k].orientation : smooth[k].orientation.slerp(a, p[k].orientation).normalized();
                p[k] = smooth[k];
            }
        }
        TrackingSample s;
        s.t = t;
        Pose* out[3] = {&s.head, &s.left, &s.right};
        for (int k = 0; k < 3; ++k) {
            const float tr = st.tremor_m * (k == 0 ? 0.3f : 1.f);
            const Vec tremor(std::sin(float(2 * std::numbers::pi) * tremor_f[k][0] * float(t) + tremor_p[k][0]),
                             std::sin(float(2 * std::numbers::pi) * tremor_f[k][1] * float(t) + tremor_p[k][1]),
                             std::sin(float(2 * std::numbers::pi) * tremor_f[k][0] * float(t) + tremor_p[k][2]));
            out[k]->position = p[k].position + tremor * (mode == OperatorMode::kSeated ? tr : 0.f) +
                               Vec(gauss(rng), gauss(rng), gauss(rng)) * st.noise_m;
            const Vec dn(gauss(rng) * st.noise_rad, gauss(rng) * st.noise_rad, gauss(rng) * st.noise_rad);
            out[k]->orientation = (quat_from_axis_angle(dn) * p[k].orientation).normalized();
        }
        s.flags = kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

}  // namespace intentbody
