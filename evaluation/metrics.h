// Evaluation metrics over sequences, following AGRoL utils/metrics.py conventions
// (definitions in docs/metrics.md). Sequences are frame-major: frame f, joint j at [f * J + j].
// All pairwise metrics require equal frames/joints, and every metric frames * joints positions
// (else they throw std::invalid_argument).
// Positions in metres in, results in cm (positions), degrees (rotations), per second powers.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace intentbody {

struct JointSequence {
    int frames = 0, joints = 0;
    std::vector<Eigen::Vector3f> positions;        // world positions [frames * joints]
    std::vector<Eigen::Quaternionf> rotations;     // local rotations [frames * joints] (may be empty)
    double fps = 30.0;
};

// Mean over frames and joints of |p - p_gt| (cm), no alignment.
double mpjpe_cm(const JointSequence& pred, const JointSequence& gt);
// Same after subtracting joint `root` from every joint of each frame (cm).
double mpjpe_root_relative_cm(const JointSequence& pred, const JointSequence& gt, int root = 0);
// AGRoL's MPJRE: mean absolute difference of the axis-angle components of the local rotations,
// each difference wrapped into [-pi, pi], in degrees.
double mpjre_deg(const JointSequence& pred, const JointSequence& gt);
// Mean |v - v_gt|, v by forward differences * fps (cm/s).
double mpjve_cm_s(const JointSequence& pred, const JointSequence& gt);
// Mean |third difference| * fps^3 over frames and joints, m/s^3 (tables of the field divide by
// 100 and write 10^2 m/s^3). Report ground truth's jitter beside the prediction's.
double jitter(const JointSequence& seq);
// Mean position error of the given joints (e.g. both hands), cm.
double joint_error_cm(const JointSequence& pred, const JointSequence& gt, const std::vector<int>& joints);
// Foot sliding: mean horizontal speed (cm/s) of the given foot joints over consecutive frame
// pairs where that foot is in contact (height below contact_height_m in both frames); 0 if none.
double foot_sliding_cm_s(const JointSequence& seq, const std::vector<int>& foot_joints, float contact_height_m = 0.05f);

// Still stance (docs/metrics.md): the frames where the TRUE body stands still, i.e. every listed
// true foot is planted (its ankle below ankle_height_m and its toe below toe_height_m, both
// moving slower than foot_speed_m_s horizontally) and the true head moves slower than
// head_speed_m_s; speeds from backward differences * fps (frame 0: forward). Over each maximal run
// of such frames (a still interval), every predicted ankle and toe is compared with where it was
// at the interval's first frame: drift = largest horizontal distance, lift = largest rise (never
// negative). Results: the largest over intervals and joints, in cm.
struct StillStanceFoot {
    int ankle = -1, toe = -1;
};
struct StillStanceOptions {
    int head = -1;
    std::vector<StillStanceFoot> feet;
    float ankle_height_m = 0.12f, toe_height_m = 0.05f, foot_speed_m_s = 0.10f, head_speed_m_s = 0.05f;
    // The sequence's first settle_s seconds are not still frames (eval: the estimator's start, when
    // a still user's first pin steps once to their own stance; ik_body.h FootPlant).
    float settle_s = 0.f;
};
struct StillStance {
    int frames = 0, intervals = 0;  // still frames, still intervals
    double drift_cm = 0, lift_cm = 0;
};
StillStance still_stance(const JointSequence& pred, const JointSequence& gt, const StillStanceOptions& options);

}  // namespace intentbody
