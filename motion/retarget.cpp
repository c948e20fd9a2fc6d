#include "motion/retarget.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "motion/asf_amc.h"
#include "motion/pose_solver.h"
#include "estimator/text_util.h"
#include "estimator/rotation.h"

namespace intentbody {
namespace {

using Vec = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

JointMap make_map(const char* name, std::initializer_list<std::pair<int, const char*>> joints, double unit, int drop,
                  bool first_frame) {
    JointMap m;
    m.name = name;
    for (const auto& [j, s] : joints) m.source[j] = s;
    m.unit_to_m = unit;
    m.drop_first_frames = drop;
    m.calibrate_on_first_frame = first_frame;
    return m;
}

// Sum of bone lengths from `from` up to the ancestor `to` (or the root, whose OFFSET is a
// position, not a bone), in the file's units.
double chain_length(const Bvh& bvh, int from, int to) {
    double len = 0;
    for (int j = from; j != to && bvh.joints[j].parent >= 0; j = bvh.joints[j].parent) len += bvh.joints[j].offset.norm();
    return len;
}
double chain_length(const Skeleton& sk, int from, int to) {
    double len = 0;
    for (int j = from; j != to && sk.parents[j] >= 0; j = sk.parents[j]) len += sk.offsets[j].norm();
    return len;
}

}  // namespace

const std::vector<JointMap>& builtin_joint_maps() {
    static const std::vector<JointMap> maps = {
        // cgspeed "Daz-friendly" CMU release: cm, 120 fps, frame 0 an added T-pose = the rest pose.
        make_map("cgspeed_daz",
                 {{kHips, "hip"}, {kSpine, "abdomen"}, {kSpine2, "chest"}, {kNeck, "neck"}, {kHead, "head"},
                  {kLeftShoulder, "lCollar"}, {kLeftArm, "lShldr"}, {kLeftForeArm, "lForeArm"}, {kLeftHand, "lHand"},
                  {kRightShoulder, "rCollar"}, {kRightArm, "rShldr"}, {kRightForeArm, "rForeArm"}, {kRightHand, "rHand"},
                  {kLeftUpLeg, "lThigh"}, {kLeftLeg, "lShin"}, {kLeftFoot, "lFoot"},
                  {kRightUpLeg, "rThigh"}, {kRightLeg, "rShin"}, {kRightFoot, "rFoot"}},
                 0.01, 1, false),
        // Reallusion CC3 (iClone retarget): cm, 60 fps; the zero-rotation pose is not a T-pose, the
        // added frame 0 is, so that frame calibrates and is then dropped.
        make_map("cc3",
                 {{kHips, "CC_Base_Pelvis"}, {kSpine, "CC_Base_Waist"}, {kSpine1, "CC_Base_Spine01"},
                  {kSpine2, "CC_Base_Spine02"}, {kNeck, "CC_Base_NeckTwist01"}, {kHead, "CC_Base_Head"},
                  {kLeftShoulder, "CC_Base_L_Clavicle"}, {kLeftArm, "CC_Base_L_Upperarm"},
                  {kLeftForeArm, "CC_Base_L_Forearm"}, {kLeftHand, "CC_Base_L_Hand"},
                  {kRightShoulder, "CC_Base_R_Clavicle"}, {kRightArm, "CC_Base_R_Upperarm"},
                  {kRightForeArm, "CC_Base_R_Forearm"}, {kRightHand, "CC_Base_R_Hand"},
                  {kLeftUpLeg, "CC_Base_L_Thigh"}, {kLeftLeg, "CC_Base_L_Calf"}, {kLeftFoot, "CC_Base_L_Foot"},
                  {kLeftToeBase, "CC_Base_L_ToeBase"}, {kRightUpLeg, "CC_Base_R_Thigh"}, {kRightLeg, "CC_Base_R_Calf"},
                  {kRightFoot, "CC_Base_R_Foot"}, {kRightToeBase, "CC_Base_R_ToeBase"}},
                 0.01, 1, true),
        // cgspeed "MotionBuilder-friendly" release: CMU ASF units (x 0.056444 m), 120 fps, frame 0 T-pose.
        make_map("cgspeed_mb",
                 {{kHips, "Hips"}, {kSpine, "LowerBack"}, {kSpine1, "Spine"}, {kSpine2, "Spine1"}, {kNeck, "Neck"},
                  {kHead, "Head"}, {kLeftShoulder, "LeftShoulder"}, {kLeftArm, "LeftArm"}, {kLeftForeArm, "LeftForeArm"},
                  {kLeftHand, "LeftHand"}, {kRightShoulder, "RightShoulder"}, {kRightArm, "RightArm"},
                  {kRightForeArm, "RightForeArm"}, {kRightHand, "RightHand"}, {kLeftUpLeg, "LeftUpLeg"},
                  {kLeftLeg, "LeftLeg"}, {kLeftFoot, "LeftFoot"}, {kLeftToeBase, "LeftToeBase"},
                  {kRightUpLeg, "RightUpLeg"}, {kRightLeg, "RightLeg"}, {kRightFoot, "RightFoot"},
                  {kRightToeBase, "RightToeBase"}},
                 0.056444, 1, false),
        // ASF-named BVH converted from CMU/HDM05 ASF/AMC: cm, 120 fps, no added frame; rest = ASF T-pose.
        make_map("asf",
                 {{kHips, "root"}, {kSpine, "lowerback"}, {kSpine1, "upperback"}, {kSpine2, "thorax"},
                  {kNeck, "lowerneck"}, {kHead, "head"}, {kLeftShoulder, "lclavicle"}, {kLeftArm, "lhumerus"},
                  {kLeftForeArm, "lradius"}, {kLeftHand, "lwrist"}, {kRightShoulder, "rclavicle"},
                  {kRightArm, "rhumerus"}, {kRightForeArm, "rradius"}, {kRightHand, "rwrist"},
                  {kLeftUpLeg, "lfemur"}, {kLeftLeg, "ltibia"}, {kLeftFoot, "lfoot"}, {kLeftToeBase, "ltoes"},
                  {kRightUpLeg, "rfemur"}, {kRightLeg, "rtibia"}, {kRightFoot, "rfoot"}, {kRightToeBase, "rtoes"}},
                 0.01, 0, false),
    };
    return maps;
}

const JointMap* detect_joint_map(const Bvh& bvh) {
    for (const auto& m : builtin_joint_maps()) {
        bool all = true;
        for (const auto& s : m.source)
            if (!s.empty() && bvh.index_of(s) < 0) all = false;
        if (all) return &m;
    }
    return nullptr;
}

bool is_avatar_bvh(const Bvh& bvh) {
    const Skeleton& av = default_skeleton();
    if (int(bvh.joints.size()) != av.size()) return false;
    for (int j = 0; j < av.size(); ++j)
        if (bvh.joints[j].name != av.names[j] || bvh.joints[j].parent != av.parents[j]) return false;
    return true;
}

JointMap parse_joint_map(const std::string& text, const std::string& name) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
        throw std::runtime_error(name + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object())
        throw std::runtime_error(name + ": expected an object {\"AvatarJoint\": \"SourceJoint\", ...}");
    JointMap m;
    m.name = name;
    const Skeleton& av = default_skeleton();
    for (const auto& [key, value] : j.items()) {
        const int idx = av.index_of(key);
        if (idx < 0) {
            std::string names;
            for (const auto& n : av.names) names += (names.empty() ? "" : ", ") + n;
            throw std::runtime_error(name + ": unknown avatar joint '" + key + "'; expected one of " + names);
        }
        if (!value.is_string() || value.get<std::string>().empty())
            throw std::runtime_error(name + ": \"" + key + "\" must be a non-empty string (a source joint name)");
        m.source[idx] = value.get<std::string>();
    }
    for (int r : kRequiredMappedJoints)
        if (m.source[r].empty())
            throw std::runtime_error(name + ": avatar joint '" + av.names[r] + "' is required and not mapped");
    return m;
}

JointMap read_joint_map(const std::string& path) {
    return parse_joint_map(read_file(path, "a joint map (JSON)"), path);
}

void check_joint_map(const JointMap& map, const Bvh& bvh, const std::string& bvh_name) {
    const Skeleton& av = default_skeleton();
    for (int r : kRequiredMappedJoints)
        if (map.source[r].empty())
            throw std::runtime_error(map.name + ": avatar joint '" + av.names[r] + "' is required and not mapped");
    for (int j = 0; j < kNumAvatarJoints; ++j)
        if (!map.source[j].empty() && bvh.index_of(map.source[j]) < 0)
            throw std::runtime_error(map.name + ": avatar joint '" + av.names[j] + "' maps to '" + map.source[j] +
                                     "', which is not a joint of " + bvh_name);
}

namespace {

// The source rig measured once: which of its joints stands for each avatar joint, its
// calibration pose, its facing, and the chain length ratios avatar / source.
struct SourceRig {
    std::array<int, kNumAvatarJoints> src{};
    std::array<Eigen::Quaterniond, kNumAvatarJoints> cal_inv;  // calibration world orientations, inverted
    Eigen::Quaterniond facing;   // turns the source's right (left hip -> right hip) to the avatar's +X
    double source_height = 0;    // head above the lower foot in the calibration pose, source units
    // Leg (hip..ankle, mean of both), spine (hips..head); per side for the limbs: captured
    // subjects' left and right bones differ in length.
    double r_leg = 0, r_spine = 0, r_arm_l = 0, r_arm_r = 0, r_leg_l = 0, r_leg_r = 0;
};

SourceRig measure_source(const Bvh& bvh, const JointMap& map) {
    SourceRig rig;
    auto& src = rig.src;
    for (int j = 0; j < kNumAvatarJoints; ++j) src[j] = map.source[j].empty() ? -1 : bvh.index_of(map.source[j]);
    // Calibration pose: the rig's T-pose (rest, or frame 0 when the file put one there).
    std::vector<Eigen::Vector3d> P;
    std::vector<Eigen::Quaterniond> Q;
    if (map.calibrate_on_first_frame && bvh.num_frames() == 0)
        throw std::runtime_error(map.name + ": the BVH has no frames to calibrate on");
    bvh_forward_kinematics(bvh, map.calibrate_on_first_frame ? 0 : -1, P, Q);
    for (int j = 0; j < kNumAvatarJoints; ++j)
        if (src[j] >= 0) rig.cal_inv[j] = Q[src[j]].conjugate();
    const Eigen::Vector3d right = P[src[kRightUpLeg]] - P[src[kLeftUpLeg]];
    rig.facing = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(right.z(), right.x()), Eigen::Vector3d::UnitY()));
    rig.source_height = P[src[kHead]].y() - std::min(P[src[kLeftFoot]].y(), P[src[kRightFoot]].y());

    const Skeleton& av = default_skeleton();
    auto ratio = [&](int from_l, int to_l, int from_r, int to_r) {
        const double s_len = chain_length(bvh, src[from_l], src[to_l]) + chain_length(bvh, src[from_r], src[to_r]);
        const double a_len = chain_length(av, from_l, to_l) + chain_length(av, from_r, to_r);
        if (!(s_len > 0)) throw std::runtime_error(map.name + ": the source skeleton has a zero-length limb chain");
        return a_len / s_len;
    };
    rig.r_leg = ratio(kLeftFoot, kLeftUpLeg, kRightFoot, kRightUpLeg);
    rig.r_spine = ratio(kHead, kHips, kHead, kHips);
    rig.r_arm_l = ratio(kLeftHand, kLeftArm, kLeftHand, kLeftArm);
    rig.r_arm_r = ratio(kRightHand, kRightArm, kRightHand, kRightArm);
    rig.r_leg_l = ratio(kLeftFoot, kLeftUpLeg, kLeftFoot, kLeftUpLeg);
    rig.r_leg_r = ratio(kRightFoot, kRightUpLeg, kRightFoot, kRightUpLeg);
    return rig;
}

// One source frame (world positions P, orientations Q) as targets for solve_pose: world
// orientations relative to the calibration pose, the chain-scaled end effectors, at size k.
PoseTargets frame_targets(const SourceRig& rig, const std::vector<Eigen::Vector3d>& P,
                          const std::vector<Eigen::Quaterniond>& Q, double k) {
    const auto& src = rig.src;
    const Eigen::Quaterniond& F = rig.facing;
    PoseTargets t;
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        if (src[j] < 0) continue;
        t.set_world(j, (F * Q[src[j]] * rig.cal_inv[j] * F.conjugate()).cast<float>());
    }
    // Source vector from joint a to joint b, facing -Z, scaled by r (and the output size).
    auto rel = [&](int b, int a, double r) { return Vec((F * (P[src[b]] - P[src[a]]) * (r * k)).cast<float>()); };
    t.hips_position = (F * P[src[kHips]] * (rig.r_leg * k)).cast<float>();
    t.set_position(kHead, rel(kHead, kHips, rig.r_spine), kHips);
    struct Limb {
        int end, mid, root;
        double r;
    };
    for (const Limb& l : {Limb{kLeftHand, kLeftForeArm, kLeftArm, rig.r_arm_l}, Limb{kRightHand, kRightForeArm, kRightArm, rig.r_arm_r},
                          Limb{kLeftFoot, kLeftLeg, kLeftUpLeg, rig.r_leg_l}, Limb{kRightFoot, kRightLeg, kRightUpLeg, rig.r_leg_r}}) {
        t.set_position(l.end, rel(l.end, l.root, l.r), l.root);
        t.set_position(l.mid, rel(l.mid, l.root, l.r), l.root);
    }
    return t;
}

}  // namespace

float floor_lift(const MotionClip& clip) {
    const int frames = clip.num_frames();
    if (frames == 0) return 0.f;
    std::array<Vec, kNumAvatarJoints> pos;
    std::array<Quat, kNumAvatarJoints> ori;
    std::vector<float> low(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        clip_pose(clip, f, pos.data(), ori.data());
        low[size_t(f)] = std::min(pos[kLeftToeBase].y(), pos[kRightToeBase].y());
    }
    const size_t at = size_t(kFloorPercentile * float(frames - 1));
    std::nth_element(low.begin(), low.begin() + std::ptrdiff_t(at), low.end());
    const float rest_toe = rest_positions(clip.skeleton)[kLeftToeBase].y();
    return rest_toe - low[at];
}

MotionClip retarget(const Bvh& bvh, const JointMap& map, const RetargetOptions& opt, RetargetStats* out_stats) {
    check_joint_map(map, bvh, "the BVH");
    const SourceRig rig = measure_source(bvh, map);
    // Output size: the avatar's, or the avatar scaled to the source's legs.
    const double k = opt.keep_source_size ? map.unit_to_m / rig.r_leg : 1.0;

    MotionClip clip;
    clip.fps = bvh.fps();
    clip.skeleton = default_skeleton().scaled(float(k));
    const int first = std::min(map.drop_first_frames, bvh.num_frames());
    const int frames = bvh.num_frames() - first;
    clip.resize(frames);
    RetargetStats st;
    st.leg_ratio = k * rig.r_leg;
    st.source_height_m = rig.source_height * map.unit_to_m;
    std::vector<Eigen::Vector3d> P;
    std::vector<Eigen::Quaterniond> Q;
    std::array<Vec, kNumAvatarJoints> pos, resolved;
    std::array<Quat, kNumAvatarJoints> ori;
    for (int f = 0; f < frames; ++f) {
        bvh_forward_kinematics(bvh, first + f, P, Q);
        const PoseTargets t = frame_targets(rig, P, Q, k);
        solve_pose(clip.skeleton, t, clip.frame_rotations(f), resolved.data());
        clip.root[f] = t.hips_position;
        forward_kinematics(clip.skeleton, clip.frame_rotations(f), clip.root[f], pos.data(), ori.data());
        for (int e = 0; e < 5; ++e) {
            const int j = kEndEffectors[e];
            const double err = (pos[j] - resolved[j]).norm();
            const double glob = (pos[j] - (rig.facing * P[rig.src[j]] * (rig.r_leg * k)).cast<float>()).norm();
            st.max_error[e] = std::max(st.max_error[e], err);
            st.mean_error[e] += err;
            st.max_global[e] = std::max(st.max_global[e], glob);
            st.mean_global[e] += glob;
        }
    }
    st.frames = frames;
    for (int e = 0; e < 5; ++e) {
        st.mean_error[e] = frames ? st.mean_error[e] / frames : 0.0;
        st.mean_global[e] = frames ? st.mean_global[e] / frames : 0.0;
    }
    if (opt.start_at_origin && frames > 0) {
        clip = heading_rotated(clip, -heading_of(clip.frame_rotations(0)[0]));
        const Vec shift(-clip.root[0].x(), 0.f, -clip.root[0].z());
        for (auto& r : clip.root) r += shift;
    }
    if (opt.feet_on_floor && frames > 0) {
        const float lift = floor_lift(clip);
        for (auto& r : clip.root) r.y() += lift;
        st.floor_lift_m = lift;
    }
    if (out_stats) *out_stats = st;
    return clip;
}

Bvh avatar_bvh_from_clip(const MotionClip& clip) {
    const Skeleton& sk = clip.skeleton;
    if (sk.names != default_skeleton().names) throw std::invalid_argument("avatar_bvh_from_clip: not the avatar skeleton");
    Bvh b;
    b.frame_time = 1.0 / clip.fps;
    const BvhChannel rot[] = {BvhChannel::kZrot, BvhChannel::kXrot, BvhChannel::kYrot};
    for (int j = 0; j < sk.size(); ++j) {
        BvhJoint jt;
        jt.name = sk.names[j];
        jt.parent = sk.parents[j];
        // The root's OFFSET is 0: its position channels carry the absolute Hips position.
        jt.offset = j == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sk.offsets[j].cast<double>() * 100.0);
        jt.first_channel = b.num_channels;
        if (j == 0) jt.channels = {BvhChannel::kXpos, BvhChannel::kYpos, BvhChannel::kZpos};
        jt.channels.insert(jt.channels.end(), std::begin(rot), std::end(rot));
        b.num_channels += int(jt.channels.size());
        b.joints.push_back(jt);
    }
    b.values.resize(size_t(clip.num_frames()) * b.num_channels);
    constexpr double kDeg = 180.0 / std::numbers::pi;
    for (int f = 0; f < clip.num_frames(); ++f) {
        double* v = b.values.data() + size_t(f) * b.num_channels;
        for (int i = 0; i < 3; ++i) v[i] = clip.root[f][i] * 100.0;
        for (int j = 0; j < sk.size(); ++j) {
            // R = Rz(a) Rx(b) Ry(c), matching the channel order Zrotation Xrotation Yrotation.
            const Eigen::Vector3d e = clip.frame_rotations(f)[j].cast<double>().toRotationMatrix().eulerAngles(2, 0, 1);
            double* o = v + b.joints[j].first_channel + (j == 0 ? 3 : 0);
            for (int i = 0; i < 3; ++i) o[i] = e[i] * kDeg;
        }
    }
    return b;
}

MotionClip clip_from_avatar_bvh(const Bvh& bvh, const std::string& name) {
    if (!is_avatar_bvh(bvh))
        throw std::runtime_error(name + ": not an avatar-skeleton BVH (expected the 25 joints of default_skeleton(), "
                                        "Hips first)");
    const Skeleton& av = default_skeleton();
    MotionClip clip;
    clip.fps = bvh.fps();
    clip.skeleton = av;
    double sum_file = 0, sum_av = 0;
    for (int j = 1; j < av.size(); ++j) {
        clip.skeleton.offsets[j] = (bvh.joints[j].offset * 0.01).cast<float>();
        sum_file += clip.skeleton.offsets[j].norm();
        sum_av += av.offsets[j].norm();
    }
    // The root rest offset is not in the file (OFFSET 0): scale the avatar's with the bones.
    clip.skeleton.offsets[0] = av.offsets[0] * float(sum_file / sum_av);
    clip.resize(bvh.num_frames());
    std::vector<Eigen::Vector3d> P;
    std::vector<Eigen::Quaterniond> Q;
    for (int f = 0; f < bvh.num_frames(); ++f) {
        const double* v = bvh.frame(f);
        for (int j = 0; j < av.size(); ++j) clip.frame_rotations(f)[j] = bvh_local_rotation(bvh, j, v).cast<float>();
        Eigen::Vector3d p = bvh.joints[0].offset;
        for (size_t c = 0; c < bvh.joints[0].channels.size(); ++c) {
            const double x = v[bvh.joints[0].first_channel + c];
            switch (bvh.joints[0].channels[c]) {
                case BvhChannel::kXpos: p.x() += x; break;
                case BvhChannel::kYpos: p.y() += x; break;
                case BvhChannel::kZpos: p.z() += x; break;
                default: break;
            }
        }
        clip.root[f] = (p * 0.01).cast<float>();
    }
    return clip;
}

MotionClip load_target_bvh(const std::string& path, const JointMap* map, const JointMap** used_map) {
    const Bvh bvh = read_mocap(path);  // a BVH, or an Acclaim .amc with its .asf
    if (used_map) *used_map = nullptr;
    if (!map && is_avatar_bvh(bvh)) return clip_from_avatar_bvh(bvh, path);
    if (!map) map = detect_joint_map(bvh);
    if (used_map) *used_map = map;
    if (!map)
        throw std::runtime_error(path + ": unknown skeleton (root '" + (bvh.joints.empty() ? "" : bvh.joints[0].name) +
                                 "'): not the avatar's and no built-in joint map fits; pass a joint map");
    check_joint_map(*map, bvh, path);
    return retarget(bvh, *map);
}

}  // namespace intentbody
