#include "estimator/height_estimate.h"

#include <algorithm>
#include <cmath>

namespace intentbody {

double standing_height_for_headset(const Pose& hmd, double head_rest_y_m, double skeleton_height_m) {
    const double point_y = head_rest_y_m + double((hmd.orientation * hmd_offset()).y());
    return double(hmd.position.y()) / point_y * skeleton_height_m;
}

HeightEstimate::HeightEstimate(const Skeleton& skeleton, HeightEstimateOptions options)
    : opt_(options), skeleton_height_(skeleton.height()) {
    const int head = skeleton.index_of("Head");
    head_rest_y_ = head >= 0 ? rest_positions(skeleton)[size_t(head)].y() : 0.f;
}

void HeightEstimate::reset() {
    drop_window();
    ready_ = false;
    height_ = 0.f;
}

void HeightEstimate::drop_window() {
    if (count_ > 0) bins_.fill(0);
    count_ = 0;
    sum_ = 0.0;
    seconds_ = 0.f;
}

float HeightEstimate::quantile(float q) const {
    const uint32_t rank = std::max<uint32_t>(1, uint32_t(std::ceil(q * float(count_))));
    uint32_t below = 0;
    int b = 0;
    for (; b < kBins - 1 && below + bins_[size_t(b)] < rank; ++b) below += bins_[size_t(b)];
    return opt_.min_height_m + (float(b) + 0.5f) * 0.01f;
}

bool HeightEstimate::update(const TrackingSample& s, float head_speed, float dt) {
    if (ready_) return false;
    const Eigen::Vector3f up = s.head.orientation * Eigen::Vector3f::UnitY();
    const float h = float(standing_height_for_headset(s.head, head_rest_y_, skeleton_height_));
    const bool candidate = head_rest_y_ > 0.f && (s.flags & kHeadValid) && head_speed >= 0.f && head_speed <= opt_.max_speed_m_s &&
                           up.allFinite() && std::acos(std::clamp(up.y(), -1.f, 1.f)) <= opt_.max_tilt_rad &&
                           std::isfinite(h) && h >= opt_.min_height_m && h < opt_.max_height_m;
    if (!candidate) {
        drop_window();
        return false;
    }
    ++bins_[size_t(std::min(kBins - 1, int((h - opt_.min_height_m) * 100.f)))];
    ++count_;
    sum_ += double(h);
    seconds_ += dt;
    if (seconds_ < opt_.need_s) return false;
    if (quantile(0.9f) - quantile(0.1f) > opt_.max_spread_m) {
        drop_window();
        return false;
    }
    height_ = float(sum_ / double(count_));  // the bins are 1 cm; a still window's mean is finer
    ready_ = true;
    return true;
}

}  // namespace intentbody
