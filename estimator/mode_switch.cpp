#include "estimator/mode_switch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace intentbody {

namespace {

EstimatorOptions with_mode(EstimatorOptions o, bool seated) {
    o.seated = seated;
    return o;
}

}  // namespace

void ModeDetector::set_heights(float standing_hmd_m, float seated_hmd_m) {
    standing_ = standing_hmd_m;
    seated_hmd_ = seated_hmd_m;
}

void ModeDetector::reset() {
    seated_ = decided_ = false;
    confirm_t_ = 0.f;
    speed_.reset();
}

bool ModeDetector::update(const TrackingSample& s, float dt) {
    const float v = speed_.update(s, 1.f, dt);
    if (v < 0.f) {  // head not tracked: hold the mode, start any confirmation over
        confirm_t_ = 0.f;
        return seated_;
    }
    const float y = s.head.position.y(), mid = 0.5f * (standing_ + seated_hmd_), edge = 0.2f * (standing_ - seated_hmd_);
    if (!decided_) {
        seated_ = y < mid;
        decided_ = true;
        return seated_;
    }
    bool toward;
    if (seated_) {
        toward = y > mid + edge;
    } else {
        const Eigen::Vector3f up = s.head.orientation.normalized() * Eigen::Vector3f::UnitY();
        const float tilt = std::acos(std::clamp(up.y(), -1.f, 1.f));
        toward = y < mid - edge && v < opt_.still_speed_m_s && tilt < opt_.max_tilt_rad;
    }
    if (!toward) {
        confirm_t_ = 0.f;
        return seated_;
    }
    // A tiny positive start, so confirming() is true from the first sample that points the other way.
    confirm_t_ += std::clamp(dt, 1e-6f, 0.1f);
    if (confirm_t_ >= (seated_ ? opt_.stand_confirm_s : opt_.confirm_s)) {
        seated_ = !seated_;
        confirm_t_ = 0.f;
    }
    return seated_;
}

AutoModeEstimator::AutoModeEstimator(Model seated, Model standing, EstimatorOptions options, ModeDetectorOptions d,
                                     float blend_s)
    : est_{Estimator(std::move(seated), with_mode(options, true)), Estimator(std::move(standing), with_mode(options, false))},
      detector_(d),
      detector_opt_(d),
      blend_s_(blend_s) {
    if (est_[0].frame_rate_hz() != est_[1].frame_rate_hz())
        throw std::invalid_argument("auto mode: the seated model runs at " + std::to_string(est_[0].frame_rate_hz()) +
                                    " Hz and the standing one at " + std::to_string(est_[1].frame_rate_hz()) +
                                    " Hz; expected the same rate");
    if (!same_skeleton(est_[0].skeleton(), est_[1].skeleton()))
        throw std::invalid_argument("auto mode: the seated and standing models have different skeletons; expected the same");
    set_detector_heights();
}

void AutoModeEstimator::set_detector_heights() {
    float standing_h = detector_opt_.standing_hmd_m, seated_h = detector_opt_.seated_hmd_m;
    if (!(standing_h > 0.f)) {
        // The upright avatar's HMD point: the Head joint at rest plus the mount (both scale with the
        // body; 1.53 m + 0.08 m at the default 1.75 m).
        const int head = est_[1].skeleton().index_of("Head");
        const float head_y = head >= 0 ? rest_positions(est_[1].skeleton())[size_t(head)].y() : 0.87f * est_[1].skeleton().height();
        standing_h = head_y * (1.f + hmd_offset().y() / 1.53f);
    }
    if (!(seated_h > 0.f)) seated_h = 0.745f * standing_h;
    detector_.set_heights(standing_h, seated_h);
}

void AutoModeEstimator::reset() {
    for (Estimator& e : est_) e.reset();
    running_[0] = running_[1] = false;
    detector_.reset();
    share_ = 0.f;
    have_t_ = false;
}

float blend_weight(float share) {
    // Constant speed in the middle, eased in and out over the first and last fifth with constant
    // acceleration: no kink at either end, and a peak speed of 1.25x the mean, where a smoothstep
    // peaks at 1.5x (every joint's largest step in a switch is a sixth smaller).
    constexpr float r = 0.2f, k = 1.f / (2.f * r * (1.f - r));
    const float s = std::clamp(share, 0.f, 1.f);
    if (s < r) return k * s * s;
    if (s > 1.f - r) return 1.f - k * (1.f - s) * (1.f - s);
    return (s - 0.5f * r) / (1.f - r);
}

bool AutoModeEstimator::push(const TrackingSample& s, BodyFrame* out) {
    const float dt = have_t_ ? float(std::clamp(s.t - last_t_, 0.0, 0.25)) : 0.f;
    last_t_ = s.t;
    have_t_ = true;
    const bool was_decided = detector_.decided();
    const int target = detector_.update(s, dt) ? 0 : 1;
    if (!was_decided && detector_.decided()) share_ = float(target);  // the first decision: no blend
    const bool blending = share_ != float(target);
    bool produced[2] = {false, false};
    for (int i = 0; i < 2; ++i) {
        const bool needed = i == target || blending || detector_.confirming();
        if (needed && !running_[i]) {
            est_[i].reset();  // a standby estimator starts over, so it is warm by the time it serves
            frame_[i].valid = false;
        }
        running_[i] = needed;
        if (running_[i]) produced[i] = est_[i].push(s, &frame_[i]);
    }
    if (est_[1].skeleton_changes() != standing_changes_) {
        // The standing estimator measured the user (auto_height): the seated avatar and the
        // detector's heights follow (a calibrated eye height in the detector's options stays).
        standing_changes_ = est_[1].skeleton_changes();
        try {
            est_[0].set_user_height(est_[1].user_height_m());
        } catch (...) {
            // Unreachable: the standing estimator's own height. The seated avatar keeps its size.
        }
        set_detector_heights();
    }
    const BodyFrame& a = frame_[0];
    const BodyFrame& b = frame_[1];
    // The share moves only while both bodies exist (a standby not yet producing holds it).
    if (blending && a.valid && b.valid) {
        const float step = blend_s_ > 0.f ? dt / blend_s_ : 1.f;
        share_ = target == 1 ? std::min(1.f, share_ + step) : std::max(0.f, share_ - step);
    }
    if (!produced[target]) return false;
    const float w = blend_weight(share_);
    if (w <= 0.f || w >= 1.f || !a.valid || !b.valid || a.joint_count != b.joint_count) {
        *out = frame_[target];
        return true;
    }
    const Skeleton& sk = est_[1].skeleton();
    const int J = a.joint_count;
    for (int j = 0; j < J; ++j) {
        const int p = sk.parents[size_t(j)];
        const Eigen::Quaternionf la = p < 0 ? a.orientations[size_t(j)] : a.orientations[size_t(p)].conjugate() * a.orientations[size_t(j)];
        const Eigen::Quaternionf lb = p < 0 ? b.orientations[size_t(j)] : b.orientations[size_t(p)].conjugate() * b.orientations[size_t(j)];
        local_[size_t(j)] = la.normalized().slerp(w, lb.normalized()).normalized();
    }
    const Eigen::Vector3f root = (1.f - w) * a.positions[0] + w * b.positions[0];
    out->joint_count = J;
    forward_kinematics(sk, local_.data(), root, out->positions.data(), out->orientations.data());
    out->t = frame_[target].t;
    out->valid = true;
    return true;
}

}  // namespace intentbody
