#include "motion/still_stance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "motion/motion_library.h"
#include "motion/operator_sim.h"

namespace intentbody {
namespace {

std::vector<int> arm_chain_joints(const Skeleton& s) {
    std::vector<int> out;
    for (const char* side : {"Left", "Right"})
        for (const char* part : {"Shoulder", "Arm", "ForeArm", "Hand"}) {
            const int j = s.index_of(std::string(side) + part);
            if (j < 0) throw std::invalid_argument(std::string("still_stance_clip: the skeleton has no ") + side + part);
            out.push_back(j);
        }
    return out;
}

DatasetClip still_clip(const MotionClip& target, const OperatorStyle& op, unsigned sim_seed) {
    DatasetClip c;
    c.operator_id = op.id;
    c.group = op.group;
    c.mode = "direct";
    c.target = target;
    SimOptions so;
    so.seed = sim_seed;
    c.input = simulate_operator(c.target, op, OperatorMode::kDirect, so);
    return c;
}

}  // namespace

int standing_frame(const MotionClip& clip) {
    const Skeleton& sk = clip.skeleton;
    const int head = sk.index_of("Head");
    const int feet[4] = {sk.index_of("LeftFoot"), sk.index_of("LeftToeBase"), sk.index_of("RightFoot"),
                         sk.index_of("RightToeBase")};
    if (head < 0 || std::any_of(feet, feet + 4, [](int j) { return j < 0; }) || clip.num_frames() < 3) return -1;
    const float scale = sk.height() / default_skeleton().height();
    const float head_rest = rest_positions(sk)[size_t(head)].y();
    const size_t n = size_t(clip.num_joints());
    std::vector<Eigen::Vector3f> pos(size_t(clip.num_frames()) * n);
    std::vector<Eigen::Quaternionf> q(n);
    for (int f = 0; f < clip.num_frames(); ++f) clip_pose(clip, f, pos.data() + size_t(f) * n, q.data());
    auto at = [&](int f, int j) -> const Eigen::Vector3f& { return pos[size_t(f) * n + size_t(j)]; };
    float floor_y[4];
    for (int k = 0; k < 4; ++k) {
        floor_y[k] = at(0, feet[k]).y();
        for (int f = 1; f < clip.num_frames(); ++f) floor_y[k] = std::min(floor_y[k], at(f, feet[k]).y());
    }
    int best = -1;
    float best_speed = 0.f;
    for (int f = 1; f + 1 < clip.num_frames(); ++f) {
        // Central differences over two frames, in m/s.
        auto speed = [&](int j, bool horizontal) {
            Eigen::Vector3f d = at(f + 1, j) - at(f - 1, j);
            if (horizontal) d.y() = 0.f;
            return d.norm() * float(clip.fps) / 2.f;
        };
        float s = speed(head, false);
        bool ok = at(f, head).y() >= kStandingHeadShare * head_rest && s < kStandingSpeed;
        for (int k = 0; k < 4; ++k) {
            const float v = speed(feet[k], true);
            ok = ok && at(f, feet[k]).y() < floor_y[k] + kStandingFootLift * scale && v < kStandingSpeed;
            s += v;
        }
        if (ok && (best < 0 || s < best_speed)) {
            best = f;
            best_speed = s;
        }
    }
    return best;
}

std::optional<Stance> stance_of(const MotionClip& clip) {
    const int f = standing_frame(clip);
    if (f < 0) return std::nullopt;
    const Skeleton& sk = clip.skeleton;
    const int up[2] = {sk.index_of("LeftUpLeg"), sk.index_of("RightUpLeg")};
    const int ankle[2] = {sk.index_of("LeftFoot"), sk.index_of("RightFoot")};
    if (up[0] < 0 || up[1] < 0) return std::nullopt;
    const size_t n = size_t(clip.num_joints());
    std::vector<Eigen::Vector3f> p(n), rest = rest_positions(sk);
    std::vector<Eigen::Quaternionf> q(n);
    clip_pose(clip, f, p.data(), q.data());
    Eigen::Vector3f left = p[size_t(up[0])] - p[size_t(up[1])];
    left.y() = 0.f;
    if (left.norm() < 1e-6f) return std::nullopt;
    left.normalize();
    const Eigen::Vector3f back = Eigen::Vector3f::UnitY().cross(left);
    // The rest pose faces -Z, its left at -X, its back at +Z.
    const Eigen::Vector3f rest_left(-1.f, 0.f, 0.f), rest_back(0.f, 0.f, 1.f);
    const float to_avatar = default_skeleton().height() / sk.height();
    Stance s{0.f, 0.f};
    for (int k = 0; k < 2; ++k) {
        const float side = k == 0 ? 1.f : -1.f;  // outward: towards the leg's own side
        const Eigen::Vector3f d = p[size_t(ankle[k])] - p[size_t(up[k])];
        const Eigen::Vector3f r = rest[size_t(ankle[k])] - rest[size_t(up[k])];
        s.out_m += 0.5f * to_avatar * side * (d.dot(left) - r.dot(rest_left));
        s.back_m += 0.5f * to_avatar * (d.dot(back) - r.dot(rest_back));
    }
    return s;
}

MotionClip still_stance_clip(const MotionClip& stand, int stand_frame, const MotionClip& arms) {
    if (stand.num_joints() != arms.num_joints() || stand.skeleton.parents != arms.skeleton.parents)
        throw std::invalid_argument("still_stance_clip: the stance and the arm clip differ in their joint layout (" +
                                    std::to_string(stand.num_joints()) + " vs " + std::to_string(arms.num_joints()) +
                                    " joints)");
    if (stand_frame < 0 || stand_frame >= stand.num_frames())
        throw std::invalid_argument("still_stance_clip: stand_frame: expected 0 to " +
                                    std::to_string(stand.num_frames() - 1) + ", found " + std::to_string(stand_frame));
    const std::vector<int> arm_joints = arm_chain_joints(arms.skeleton);
    const float hs = stand.skeleton.height(), ha = arms.skeleton.height();
    const float size = hs > 0.f && ha > 0.f ? ha / hs : 1.f;
    MotionClip out = arms;
    const Eigen::Quaternionf* still = stand.frame_rotations(stand_frame);
    const Eigen::Vector3f root = stand.root[size_t(stand_frame)];
    const Eigen::Vector3f still_root(root.x(), root.y() * size, root.z());
    for (int f = 0; f < out.num_frames(); ++f) {
        Eigen::Quaternionf* dst = out.frame_rotations(f);
        const Eigen::Quaternionf* src = arms.frame_rotations(f);
        for (int j = 0; j < out.num_joints(); ++j) dst[j] = still[j];
        for (int j : arm_joints) dst[j] = src[j];
        out.root[size_t(f)] = still_root;
    }
    return out;
}

std::vector<DatasetClip> make_still_stance_dataset(const BuiltinDatasetOptions& o) {
    const std::vector<const OperatorStyle*> ops = operators_or_all(o.operators, "make_still_stance_dataset");
    std::mt19937 rng(o.seed);
    std::vector<DatasetClip> out;
    for (const OperatorStyle* op : ops)
        for (MotionClass mc : paper_motion_classes())
            for (int k = 0; k < o.clips_per_class; ++k) {
                MotionParams mp = random_motion_params(rng, o.fps);
                mp.people_stance = true;  // standing-direct
                const MotionClip moving = generate_motion(mc, mp);
                DatasetClip c = still_clip(still_stance_clip(moving, 0, moving), *op, unsigned(rng()));
                c.label = std::string("still_") + motion_label(mc);
                c.name = op->id + "_still_" + motion_label(mc) + "_" + std::to_string(k);
                out.push_back(std::move(c));
            }
    return out;
}

std::vector<DatasetClip> still_stance_from_clips(const std::vector<DatasetClip>& clips, unsigned seed,
                                                 double max_seconds) {
    std::mt19937 rng(seed);
    std::vector<DatasetClip> out;
    for (const DatasetClip& src : clips) {
        const OperatorStyle* op = find_operator(src.operator_id);
        if (!op) op = find_operator("C1");
        const int stand = standing_frame(src.target);
        if (stand < 0) continue;
        const MotionClip arms = sub_clip(src.target, 0, std::max(1, int(std::floor(max_seconds * src.target.fps)) + 1));
        DatasetClip c = still_clip(still_stance_clip(src.target, stand, arms), *op, unsigned(rng()));
        c.operator_id = src.operator_id.empty() ? op->id : src.operator_id;
        c.group = src.group.empty() ? op->group : src.group;
        c.label = "still_" + src.label;
        c.name = "still_" + src.name;
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace intentbody
