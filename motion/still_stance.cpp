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

const MotionClip& builtin_stance() {
    static const MotionClip stance = [] {
        MotionParams p;
        p.rest_seconds = 0.1;
        p.hold_seconds = 0.1;
        return sub_clip(generate_motion(MotionClass::kRaiseBothHands, p), 0, 1);
    }();
    return stance;
}

std::vector<DatasetClip> make_still_stance_dataset(const BuiltinDatasetOptions& o) {
    const std::vector<const OperatorStyle*> ops = operators_or_all(o.operators, "make_still_stance_dataset");
    std::mt19937 rng(o.seed);
    std::vector<DatasetClip> out;
    for (const OperatorStyle* op : ops)
        for (MotionClass mc : paper_motion_classes())
            for (int k = 0; k < o.clips_per_class; ++k) {
                const MotionClip moving = generate_motion(mc, random_motion_params(rng, o.fps));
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
        MotionClip arms = src.target;
        if (arms.num_frames() == 0) continue;
        arms = sub_clip(arms, 0, std::max(1, int(std::floor(max_seconds * arms.fps)) + 1));
        MotionClip stand = builtin_stance();
        if (std::abs(stand.fps - arms.fps) > 1e-9) stand.fps = arms.fps;  // one frame: only its pose is used
        DatasetClip c = still_clip(still_stance_clip(stand, 0, arms), *op, unsigned(rng()));
        c.operator_id = src.operator_id.empty() ? op->id : src.operator_id;
        c.group = src.group.empty() ? op->group : src.group;
        c.label = "still_" + src.label;
        c.name = "still_" + src.name;
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace intentbody
