#include "motion/operator_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "estimator/rotation.h"

namespace intentbody {
namespace {

using Vec = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

// "C1", "W3": built as prefix += number ("W" + std::to_string(i) trips GCC 12's -Wrestrict).
std::string operator_id(char prefix, int i) { return std::string(1, prefix) += std::to_string(i); }

// Each drawn parameter of a style: the range the default operators are drawn from (lo..hi, the
// table of docs/operator-model.md) and how far beyond it the wide operators go (wide_lo..lo below,
// hi..wide_hi above, within what a person and a chair allow). Drawn in this order.
struct ParamRange {
    float OperatorStyle::*field;
    float wide_lo, lo, hi, wide_hi;
};
constexpr ParamRange kParamRanges[] = {
    {&OperatorStyle::height_m, 1.45f, 1.55f, 1.90f, 2.00f},
    {&OperatorStyle::seat_height_m, 0.34f, 0.40f, 0.50f, 0.58f},
    {&OperatorStyle::torso_gain, 0.1f, 0.3f, 0.9f, 1.2f},
    {&OperatorStyle::torso_limit_rad, 0.12f, 0.25f, 0.6f, 0.8f},
    {&OperatorStyle::head_gain, 0.2f, 0.5f, 1.0f, 1.2f},
    {&OperatorStyle::head_travel_m, 0.04f, 0.10f, 0.30f, 0.40f},
    {&OperatorStyle::arm_gain, 0.4f, 0.6f, 1.1f, 1.3f},
    {&OperatorStyle::hands_follow_body, 0.0f, 0.0f, 0.8f, 1.2f},  // below 0 the hands would move against the body
    {&OperatorStyle::lean_follow_body, 0.05f, 0.2f, 1.2f, 1.8f},
    {&OperatorStyle::reaction_delay_s, 0.05f, 0.15f, 0.5f, 0.8f},
    {&OperatorStyle::tempo, 0.8f, 0.9f, 1.1f, 1.2f},
    {&OperatorStyle::smoothing_s, 0.02f, 0.04f, 0.15f, 0.25f},
    {&OperatorStyle::tremor_m, 0.0003f, 0.001f, 0.004f, 0.007f},
    {&OperatorStyle::noise_m, 0.0002f, 0.0005f, 0.002f, 0.004f},
    {&OperatorStyle::noise_rad, 0.001f, 0.002f, 0.006f, 0.01f},
    {&OperatorStyle::latency_s, 0.005f, 0.01f, 0.03f, 0.05f},
};

float uniform(std::mt19937& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

OperatorStyle make_style(const std::string& id, const std::string& group, unsigned seed) {
    std::mt19937 rng(seed);
    OperatorStyle s;
    s.id = id;
    s.group = group;
    for (const ParamRange& r : kParamRanges) s.*r.field = uniform(rng, r.lo, r.hi);
    return s;
}

// An operator unlike the creators: each parameter drawn beyond its default range. The side
// alternates over parameters and over operators (operator i, parameter k: below when i + k is
// even), so every parameter is below its range for half of the wide operators and above it for
// the other half; a side that does not exist (wide_lo == lo) is skipped.
OperatorStyle make_wide_style(const std::string& id, int index, unsigned seed) {
    std::mt19937 rng(seed);
    OperatorStyle s;
    s.id = id;
    s.group = "heldout";
    int k = 0;
    for (const ParamRange& r : kParamRanges) {
        const bool below = r.wide_lo < r.lo && (r.hi >= r.wide_hi || (index + k) % 2 == 0);
        ++k;
        s.*r.field = below ? uniform(rng, r.wide_lo, r.lo) : uniform(rng, r.hi, r.wide_hi);
    }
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
        for (int i = 1; i <= 3; ++i) v.push_back(make_style(operator_id('C', i), "creator", 1000u + i));
        for (int i = 1; i <= 6; ++i) v.push_back(make_style(operator_id('H', i), "heldout", 2000u + i));
        return v;
    }();
    return ops;
}

const std::vector<OperatorStyle>& unseen_operators() {
    static const std::vector<OperatorStyle> ops = [] {
        std::vector<OperatorStyle> v;
        for (int i = 1; i <= 6; ++i) v.push_back(make_wide_style(operator_id('W', i), i, 3000u + i));
        // Strategies, on mid-range styles of their own (seeds 4000+i): hands that do not follow
        // the body, a head that barely moves, and both.
        for (int i = 1; i <= 3; ++i) {
            OperatorStyle s = make_style(operator_id('S', i), "heldout", 4000u + i);
            const bool own_hands = i != 2, still_head = i != 1;
            if (own_hands) {
                s.hands_follow_body = 0.f;
                s.hands_ride_torso = 0.f;
            }
            if (still_head) {
                s.torso_gain = 0.08f;
                s.lean_follow_body = 0.05f;
                s.head_travel_m = 0.03f;
                s.head_gain = 0.3f;
            }
            if (!own_hands) s.hands_follow_body = 1.0f;  // S2: the hands carry the lower body
            v.push_back(s);
        }
        return v;
    }();
    return ops;
}

const std::vector<OperatorStyle>& more_creators() {
    static const std::vector<OperatorStyle> ops = [] {
        std::vector<OperatorStyle> v;
        for (int i = 4; i <= kMaxCreators; ++i) v.push_back(make_style(operator_id('C', i), "creator", 1000u + i));
        return v;
    }();
    return ops;
}

const OperatorStyle* find_operator(const std::string& id) {
    for (const auto* list : {&default_operators(), &unseen_operators(), &more_creators()})
        for (const auto& o : *list)
            if (o.id == id) return &o;
    return nullptr;
}

std::vector<const OperatorStyle*> operators_named(const std::string& spec, const std::string& who) {
    std::vector<const OperatorStyle*> out;
    auto take = [&](const std::vector<OperatorStyle>& list, char prefix) {
        for (const auto& o : list)
            if (prefix == 0 || o.id[0] == prefix) out.push_back(&o);
    };
    if (spec == "all") take(default_operators(), 0);
    else if (spec == "creator") take(default_operators(), 'C');
    else if (spec == "heldout") take(default_operators(), 'H');
    else if (spec == "wide") take(unseen_operators(), 'W');
    else if (spec == "strategy") take(unseen_operators(), 'S');
    else if (spec == "unseen") take(unseen_operators(), 0);
    if (!out.empty()) return out;
    auto named = [&](const std::string& id) {
        const OperatorStyle* o = find_operator(id);
        if (!o)
            throw std::invalid_argument(who + ": unknown operator '" + id + "' (known: C1-C" +
                                        std::to_string(kMaxCreators) +
                                        ", H1-H6, W1-W6, S1-S3, all, creator, heldout, wide, strategy, unseen)");
        return o;
    };
    size_t start = 0;
    while (start <= spec.size()) {
        const size_t end = std::min(spec.find(',', start), spec.size());
        const std::string item = spec.substr(start, end - start);
        start = end + 1;
        // A range "C1-C24": both ends of one letter, every id between them.
        const size_t dash = item.find('-');
        if (dash == std::string::npos) {
            out.push_back(named(item));
            continue;
        }
        const std::string first = item.substr(0, dash), last = item.substr(dash + 1);
        const OperatorStyle* a = named(first);
        const OperatorStyle* b = named(last);
        const int from = std::stoi(a->id.substr(1)), to = std::stoi(b->id.substr(1));
        if (a->id[0] != b->id[0] || from > to)
            throw std::invalid_argument(who + ": '" + item + "' is not a range of one kind of operator (e.g. C1-C24)");
        for (int i = from; i <= to; ++i) out.push_back(named(operator_id(a->id[0], i)));
    }
    return out;
}

std::vector<const OperatorStyle*> operators_or_all(const std::vector<std::string>& ids, const std::string& who) {
    std::vector<const OperatorStyle*> ops;
    if (ids.empty())
        for (const auto& s : default_operators()) ops.push_back(&s);
    for (const auto& id : ids) {
        const OperatorStyle* s = find_operator(id);
        if (!s) throw std::invalid_argument(who + ": unknown operator '" + id + "'");
        ops.push_back(s);
    }
    return ops;
}

const char* operator_mode_name(OperatorMode m) { return m == OperatorMode::kDirect ? "direct" : "seated"; }

MotionClip on_operator_clock(const MotionClip& target, const OperatorStyle& st) {
    MotionClip out = target;
    for (int f = 0; f < target.num_frames(); ++f)
        sample_clip(target, std::max(0.0, f / target.fps - st.reaction_delay_s) * st.tempo, out.frame_rotations(f),
                    &out.root[size_t(f)]);
    return out;
}

namespace {

// The target's joints at one time (scratch reused over a clip).
struct TargetPose {
    std::vector<Quat> local, world;
    std::vector<Vec> pos;
    explicit TargetPose(int joints) : local(size_t(joints)), world(size_t(joints)), pos(size_t(joints)) {}
    void at(const MotionClip& target, double t) {
        Vec root;
        sample_clip(target, t, local.data(), &root);
        forward_kinematics(target.skeleton, local.data(), root, pos.data(), world.data());
    }
};

// Direct mode: the trackers where the target's body wears them.
void direct_poses(const TargetPose& tp, float scale, Pose p[3]) {
    p[0].orientation = tp.world[kHead];
    p[0].position = tp.pos[kHead] + tp.world[kHead] * (hmd_offset() * scale);
    const int wrist[2] = {kLeftHand, kRightHand};
    for (int s = 0; s < 2; ++s) {
        p[1 + s].orientation = grip_from_wrist(tp.world[wrist[s]], s == 0);
        p[1 + s].position = tp.pos[wrist[s]] + tp.world[wrist[s]] * (grip_offset(s == 0) * scale);
    }
}

// Seated mode: the operator's body on the seat and the target's starting frame, fixed for a clip.
struct SeatedOperator {
    Quat to_body;      // the target's frame-0 heading taken out
    Vec hips0;         // the target's frame-0 Hips
    float t_arm = 0;   // the target's arm length
    float os = 0;      // the operator's body scale
    Vec seat_hips, head_rel, neutral_head, shoulder_rel[2];
    float o_arm = 0;   // the operator's arm length

    SeatedOperator(const MotionClip& target, const OperatorStyle& st, TargetPose* tp) {
        // Target reference: frame 0 heading and Hips position (displacements are relative to it).
        clip_pose(target, 0, tp->pos.data(), tp->world.data());
        to_body = yaw_quat(-heading_of(tp->world[kHips]));
        hips0 = tp->pos[kHips];
        t_arm = target.skeleton.offsets[kLeftForeArm].norm() + target.skeleton.offsets[kLeftHand].norm();
        os = st.height_m / default_skeleton().height();
        const Skeleton& av = default_skeleton();
        seat_hips = Vec(0.f, st.seat_height_m + 0.09f * os, 0.f);
        o_arm = (av.offsets[kLeftForeArm].norm() + av.offsets[kLeftHand].norm()) * os;
        const auto rest = rest_positions(av);
        shoulder_rel[0] = (rest[kLeftArm] - rest[kHips]) * os;
        shoulder_rel[1] = (rest[kRightArm] - rest[kHips]) * os;
        head_rel = (rest[kHead] - rest[kHips]) * os;
        neutral_head = seat_hips + head_rel;
    }

    // What the operator does, seeing the target in pose `tp` (not yet low-passed).
    void poses(const TargetPose& tp, const OperatorStyle& st, Pose p[3]) const {
        const auto& pos = tp.pos;
        const auto& world = tp.world;
        // What the operator sees, in the target's own starting frame.
        const Vec d = to_body * (pos[kHips] - hips0);  // hips displacement (x right, y up, z back)
        const Quat chest_b = to_body * world[kSpine2];
        float twist;
        Vec tilt;
        yaw_and_tilt(chest_b, &twist, &tilt);
        // Torso: copied lean plus lean that stands for lower-body motion (towards a lateral
        // displacement, forward for a drop), within the operator's limit.
        Vec lean = tilt * st.torso_gain;
        lean.z() += -d.x() * st.lean_follow_body;               // +Z rotation leans to -X
        lean.x() += std::min(0.f, d.y()) * st.lean_follow_body;  // drop: pitch forward (-X rotation)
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
        // The frame the arms gesture in: the torso's, or (hands_ride_torso < 1) partly upright.
        const Quat arms = st.hands_ride_torso == 1.f ? torso : Quat::Identity().slerp(st.hands_ride_torso, torso);
        for (int s = 0; s < 2; ++s) {
            const Vec v = world[kSpine2].conjugate() * (pos[wrist[s]] - pos[shoulder[s]]);
            const Vec sh = seat_hips + arms * shoulder_rel[s];
            Vec hand = arms * (v * (st.arm_gain * o_arm / t_arm)) + Vec(d.x(), d.y(), d.z()) * st.hands_follow_body;
            hand = sh + clamp_norm(hand, o_arm);
            const Quat hq = (arms * (world[kSpine2].conjugate() * world[wrist[s]])).normalized();
            p[1 + s].orientation = grip_from_wrist(hq, s == 0);
            p[1 + s].position = hand + hq * (grip_offset(s == 0) * os);
        }
    }
};

// Tremor (seated only: 8-12 Hz, the hands more than the head) and Gaussian tracking noise.
class TrackingErrors {
public:
    TrackingErrors(const OperatorStyle& st, OperatorMode mode, unsigned seed)
        : st_(st), seated_(mode == OperatorMode::kSeated), rng_(seed) {
        std::uniform_real_distribution<float> phase(0.f, float(2 * std::numbers::pi)), freq(8.f, 12.f);
        for (auto& f : freq_) f[0] = freq(rng_), f[1] = freq(rng_);
        for (auto& p : phase_) p[0] = phase(rng_), p[1] = phase(rng_), p[2] = phase(rng_);
    }
    // Tracker k (0 head, 1 left, 2 right) at time t, as the runtime reports it.
    Pose apply(int k, const Pose& p, double t) {
        const float tr = st_.tremor_m * (k == 0 ? 0.3f : 1.f);
        const float two_pi = float(2 * std::numbers::pi);
        const Vec tremor(std::sin(two_pi * freq_[k][0] * float(t) + phase_[k][0]),
                         std::sin(two_pi * freq_[k][1] * float(t) + phase_[k][1]),
                         std::sin(two_pi * freq_[k][0] * float(t) + phase_[k][2]));
        Pose out;
        out.position = p.position + tremor * (seated_ ? tr : 0.f) + Vec(gauss_(rng_), gauss_(rng_), gauss_(rng_)) * st_.noise_m;
        const Vec dn(gauss_(rng_) * st_.noise_rad, gauss_(rng_) * st_.noise_rad, gauss_(rng_) * st_.noise_rad);
        out.orientation = (quat_from_axis_angle(dn) * p.orientation).normalized();
        return out;
    }

private:
    const OperatorStyle& st_;
    bool seated_;
    std::mt19937 rng_;
    std::normal_distribution<float> gauss_{0.f, 1.f};
    float freq_[3][2], phase_[3][3];
};

}  // namespace

Recording simulate_operator(const MotionClip& target, const OperatorStyle& st, OperatorMode mode, const SimOptions& opt) {
    target.validate();
    if (!(opt.rate_hz > 0.0 && opt.rate_hz <= 10000.0))
        throw std::invalid_argument("simulate_operator: rate_hz " + std::to_string(opt.rate_hz) + ", expected (0, 10000] Hz");
    const float ts = target.skeleton.height() / default_skeleton().height();  // target body scale
    TrackingErrors errors(st, mode, opt.seed);
    Recording rec;
    rec.comments = {" operator " + st.id + " (" + st.group + ")", std::string(" mode ") + operator_mode_name(mode),
                    " simulated by intentbody operator_sim"};
    TargetPose tp(target.num_joints());
    const SeatedOperator seated(target, st, &tp);

    const int n = std::max(1, int(std::floor(target.duration() * opt.rate_hz)) + 1);
    Pose smooth[3];
    for (int i = 0; i < n; ++i) {
        const double t = i / opt.rate_hz;
        Pose p[3];  // head, left, right
        if (mode == OperatorMode::kDirect) {
            tp.at(target, t - st.latency_s);
            direct_poses(tp, ts, p);
        } else {
            tp.at(target, std::max(0.0, t - st.latency_s - st.reaction_delay_s) * st.tempo);
            seated.poses(tp, st, p);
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
        s.head = errors.apply(0, p[0], t);
        s.left = errors.apply(1, p[1], t);
        s.right = errors.apply(2, p[2], t);
        s.flags = kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

}  // namespace intentbody
