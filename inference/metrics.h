// Evaluation metrics over sequences, following AGRoL utils/metrics.py conventions
// (definitions in docs/metrics.md). Sequences are frame-major: frame f, joint j at [f * J + j].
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
// Mean angle between predicted and true local rotations (deg).
double mpjre_deg(const JointSequence& pred, const JointSequence& gt);
// Mean |v - v_gt|, v by forward differences * fps (cm/s).
double mpjve_cm_s(const JointSequence& pred, const JointSequence& gt);
// Mean |third difference| * fps^3 over frames and joints (m/s^3; AGRoL reports /100 "10^2 m/s^3").
double jitter(const JointSequence& seq);
// Mean position error of the given joints (e.g. both hands), cm.
double joint_error_cm(const JointSequence& pred, const JointSequence& gt, const std::vector<int>& joints);
// Foot sliding: mean horizontal speed (cm/s... reported as cm per frame * fps) of the given foot
// joints over frames where the foot is in contact (height below contact_height_m in both frames).
double foot_sliding_cm_s(const JointSequence& seq, const std::vector<int>& foot_joints, float contact_height_m = 0.05f);

}  // namespace intentbody
