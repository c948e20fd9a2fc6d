#include "estimator/features.h"

#include <cmath>
#include <iterator>
#include <stdexcept>

#include "estimator/resampler.h"
#include "estimator/rotation.h"

namespace intentbody {
namespace {


// Writes v into out[0..3), replacing non-finite values by 0 (per-frame code never emits NaN).
void put3(float* out, const Eigen::Vector3f& v) {
    for (int i = 0; i < 3; ++i) out[i] = std::isfinite(v[i]) ? v[i] : 0.f;
}

}  // namespace

int feature_dims(const std::string& set) {
    for (const FeatureSetInfo& f : kFeatureSets)
        if (set == f.name) return f.dims;
    return -1;
}

std::string feature_set_choices() {
    std::string out;
    const size_t n = std::size(kFeatureSets);
    for (size_t i = 0; i < n; ++i)
        out += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string("\"") + kFeatureSets[i].name + "\"";
    return out;
}

Eigen::Vector3f SeatFrame::to_body(const Eigen::Vector3f& p) const { return yaw_quat(-yaw) * (p - origin); }

FeatureBuilder::FeatureBuilder(const ModelMetadata& meta, float person_scale)
    : dims_(feature_dims(meta.feature_set)),
      rate_(meta.frame_rate_hz),
      seat_alpha_(float(1.0 - std::exp(-1.0 / (rate_ * kSeatTimeConstantS)))),
      scaled_(meta.input_scale == InputScale::kUserHeight),
      frame_(meta.feature_frame) {
    if (dims_ < 0)
        throw std::invalid_argument("feature_set: expected " + feature_set_choices() + ", found \"" +
                                    meta.feature_set + "\"");
    if (!(rate_ > 0.0) || !std::isfinite(rate_))
        throw std::invalid_argument("frame_rate_hz: expected > 0, found " + std::to_string(rate_));
    set_person_scale(person_scale);
    reset();
}

void FeatureBuilder::set_person_scale(float person_scale) {
    if (!(person_scale > 0.f) || !std::isfinite(1.f / person_scale))
        throw std::invalid_argument("person scale: expected a finite number > 0, found " + std::to_string(person_scale));
    inv_scale_ = scaled_ ? 1.f / person_scale : 1.f;
}

void FeatureBuilder::reset() {
    started_ = false;
    seat_ = slow_ = SeatFrame{};
}

void FeatureBuilder::push(const TrackingSample& s, float* out) {
    const Eigen::Vector3f p[3] = {s.head.position, s.left.position, s.right.position};
    const float head_heading = heading_of(s.head.orientation);
    // How well the head's forward axis defines a heading (0 when looking straight up or down).
    const Eigen::Vector3f fwd = s.head.orientation * Eigen::Vector3f(0, 0, -1);
    const float heading_weight = std::min(1.f, std::sqrt(fwd.x() * fwd.x() + fwd.z() * fwd.z()));
    const Eigen::Vector3f head_floor(p[0].x(), 0.f, p[0].z());
    // A frame follows the head's floor point and heading by `alpha` of the way per model frame.
    auto follow = [&](SeatFrame& f, float alpha) {
        if (head_floor.allFinite()) f.origin += alpha * (head_floor - f.origin);
        if (std::isfinite(head_heading))
            f.yaw = wrap_angle(f.yaw + alpha * heading_weight * wrap_angle(head_heading - f.yaw));
    };
    if (!started_) {
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) hist_[k][a] = p[k];
        slow_.origin = head_floor.allFinite() ? head_floor : Eigen::Vector3f::Zero();
        slow_.yaw = std::isfinite(head_heading) ? head_heading : 0.f;
        if (frame_ != FeatureFrame::kRoom) seat_ = slow_;
        started_ = true;
    } else {
        for (int k = 0; k < 3; ++k) {
            hist_[k][2] = hist_[k][1];
            hist_[k][1] = hist_[k][0];
            hist_[k][0] = p[k];
        }
        // The seat-following frame ("body"; time constant kSeatTimeConstantS); "head" follows at once.
        follow(slow_, seat_alpha_);
        if (frame_ == FeatureFrame::kBodyRelative) seat_ = slow_;
        if (frame_ == FeatureFrame::kHead) follow(seat_, 1.f);
    }
    const Eigen::Quaternionf to_body = yaw_quat(-seat_.yaw);
    put3(out, axis_angle_from_quat(Eigen::Quaternionf(to_body * s.head.orientation)));
    const float fps = float(rate_), k_len = inv_scale_;
    for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& p0 = hist_[k][0];
        const Eigen::Vector3f& p1 = hist_[k][1];
        const Eigen::Vector3f& p2 = hist_[k][2];
        put3(out + 3 + 3 * k, k_len * seat_.to_body(p0));
        put3(out + 12 + 3 * k, to_body * Eigen::Vector3f((3.f * p0 - 4.f * p1 + p2) * (0.5f * fps * k_len)));
        put3(out + 21 + 3 * k, to_body * Eigen::Vector3f((p0 - 2.f * p1 + p2) * (fps * fps * k_len)));
    }
    if (dims_ >= kPaperOriFeatureDims) {
        // The wrists' orientations the grip poses stand for (skeleton.h wrist_from_grip).
        const Eigen::Quaternionf* grips[2] = {&s.left.orientation, &s.right.orientation};
        for (int k = 0; k < 2; ++k) {
            const Eigen::Quaternionf wrist = wrist_from_grip(*grips[k], k == 0);
            const Eigen::Matrix<float, 6, 1> d = sixd_from_quat(Eigen::Quaternionf(to_body * wrist));
            put3(out + 30 + 6 * k, d.head<3>());
            put3(out + 33 + 6 * k, d.tail<3>());
        }
    }
    if (dims_ == kPaperOriSeatFeatureDims) {
        // Where the head is relative to the seat-following frame, in this frame's heading.
        const float dyaw = wrap_angle(slow_.yaw - seat_.yaw);
        const Eigen::Vector3f d = to_body * Eigen::Vector3f((head_floor - slow_.origin) * k_len);
        put3(out + 42, Eigen::Vector3f(d.x(), d.z(), std::sin(dyaw)));
        out[45] = std::isfinite(dyaw) ? std::cos(dyaw) : 1.f;
    }
}

std::vector<float> features_for_recording(const ModelMetadata& meta, const std::vector<TrackingSample>& samples,
                                          std::vector<double>* out_times, std::vector<SeatFrame>* out_frames,
                                          float person_scale) {
    FeatureBuilder fb(meta, person_scale);
    Resampler rs(meta.frame_rate_hz);
    std::vector<float> out;
    if (out_times) out_times->clear();
    if (out_frames) out_frames->clear();
    ResampledSample buf[Resampler::kMaxOutputsPerPush];
    for (const TrackingSample& s : samples) {
        const int n = rs.push(s, buf);
        for (int i = 0; i < n; ++i) {
            if (buf[i].restart) fb.reset();
            const size_t at = out.size();
            out.resize(at + size_t(fb.dims()));
            fb.push(buf[i].sample, out.data() + at);
            if (out_times) out_times->push_back(buf[i].sample.t);
            if (out_frames) out_frames->push_back(fb.seat_frame());
        }
    }
    return out;
}

}  // namespace intentbody
