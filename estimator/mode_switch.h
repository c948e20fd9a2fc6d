// Seated or standing, decided from the headset alone (layer config mode "auto"): a seated-intent
// and a standing-direct estimator behind one push(), and a detector that says which one the user
// needs now. The served body blends from one to the other over blend_s, joint rotations slerped
// and the root interpolated, then forward kinematics, so bones keep their lengths and nothing jumps.
// Only the serving estimator runs, unless a switch may be coming: the other is started (from a
// reset) when the detector begins to confirm a change, so it is warm when the blend starts, and is
// stopped again when the change is not confirmed.
#pragma once
#include <optional>

#include "estimator/estimator.h"

namespace intentbody {

struct ModeDetectorOptions {
    // The headset's height when the user stands upright, and when they sit upright. 0: from the
    // avatar (the standing one: the skeleton's Head joint at rest plus the HMD mount, i.e. 0.92 x
    // user_height_m; the seated one 0.745 x standing, a 0.45 m seat: docs/operator-model.md).
    float standing_hmd_m = 0.f, seated_hmd_m = 0.f;
    // Sitting is confirmed after the headset has stayed below the seated band's top for confirm_s,
    // slower than still_speed_m_s and tilted less than max_tilt_rad from upright (a bend, a look
    // at the floor or the fall of a squat is not a chair); standing after stand_confirm_s above the
    // standing band's bottom (a seated user's headset never gets there).
    float confirm_s = 0.5f, stand_confirm_s = 0.25f;
    float still_speed_m_s = 0.25f;
    float max_tilt_rad = 0.6f;  // about 35 degrees
};

class ModeDetector {
public:
    explicit ModeDetector(ModeDetectorOptions o = {}) : opt_(o) {}
    // The two heights in use. Sitting needs the headset below 30 % of the way from the seated to
    // the standing height, standing above 70 % (the midpoint +- a fifth of the difference).
    void set_heights(float standing_hmd_m, float seated_hmd_m);
    void reset();
    // One tracking sample (any rate); dt its time since the last. Returns seated().
    bool update(const TrackingSample& s, float dt);
    bool seated() const { return seated_; }
    bool decided() const { return decided_; }  // false until the first tracked headset
    // True while a change of mode is being confirmed (the other estimator should run).
    bool confirming() const { return confirm_t_ > 0.f; }
    float standing_hmd_m() const { return standing_; }
    float seated_hmd_m() const { return seated_hmd_; }

private:
    ModeDetectorOptions opt_;
    float standing_ = 1.56f, seated_hmd_ = 1.16f;
    bool seated_ = false, decided_ = false;
    float confirm_t_ = 0.f;
    HeadSpeed speed_;
};

// The standing body's weight in the blend at a share of the way from seated (0) to standing (1):
// 0 and 1 at the ends, with zero slope there, and at most 1.25 in between.
float blend_weight(float share);

class AutoModeEstimator {
public:
    // Throws std::invalid_argument when either model does not fit (Estimator) or their frame rates
    // differ. `options.seated` is ignored: each estimator gets its own.
    AutoModeEstimator(Model seated, Model standing, EstimatorOptions options, ModeDetectorOptions detector = {},
                      float blend_s = 0.4f);
    double frame_rate_hz() const { return est_[0].frame_rate_hz(); }
    // As Estimator::push. No allocation; never throws.
    bool push(const TrackingSample& app_rate_sample, BodyFrame* out);
    void reset();
    bool seated() const { return detector_.seated(); }  // the mode served, or being blended to
    float standing_share() const { return share_; }     // 0 = the seated body, 1 = the standing one
    const ModeDetector& detector() const { return detector_; }
    Estimator& estimator(bool seated) { return est_[seated ? 0 : 1]; }
    const Estimator& estimator(bool seated) const { return est_[seated ? 0 : 1]; }
    const Skeleton& skeleton() const { return est_[1].skeleton(); }
    size_t memory_bytes() const { return est_[0].memory_bytes() + est_[1].memory_bytes(); }

private:
    void set_detector_heights();  // from detector_opt_, else from the standing avatar's size
    Estimator est_[2];  // [0] seated intent, [1] standing direct
    bool running_[2] = {false, false};
    ModeDetector detector_;
    ModeDetectorOptions detector_opt_;
    uint32_t standing_changes_ = 0;  // est_[1].skeleton_changes() last seen
    float blend_s_;
    float share_ = 0.f;  // of the standing body in what is served
    double last_t_ = 0.0;
    bool have_t_ = false;
    BodyFrame frame_[2];
    std::array<Eigen::Quaternionf, kMaxBodyJoints> local_;
};

}  // namespace intentbody
