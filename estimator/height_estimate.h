// The user's height from the headset while they stand (EstimatorOptions::auto_height): a user who
// never measured their height (`intentbody calibrate --recording`) gets an avatar of their own size
// within seconds of standing, not the layer's default 1.70 m.
//
// Method: what `intentbody calibrate --recording` does (motion/calibration.h), as the frames come.
// Every model frame in which the head is tracked, tilted less than max_tilt_rad from upright and
// slower than max_speed_m_s gives a candidate: the height at which the skeleton, standing upright
// at rest with its head turned as the headset is, puts its HMD point at the headset's height
// (standing_height_for_headset). Candidates go into 1 cm bins from 0.5 to 3.0 m (no allocation).
// After need_s of them, when their 10th and 90th percentiles lie within max_spread_m (the user
// stood still and upright, not a crouch or a slow bend), the estimate is their mean; otherwise
// they are dropped and a new window starts. A frame that is no candidate (moving, tilted, lost)
// also starts a new window, so the window is need_s of consecutive still, upright frames.
#pragma once
#include <array>
#include <cstdint>

#include "estimator/skeleton.h"
#include "estimator/tracking.h"

namespace intentbody {

// The height at which a skeleton `skeleton_height_m` tall whose Head joint is at `head_rest_y_m`
// in its rest pose (scaled uniformly), standing upright at rest with its head turned as the
// headset is, puts its HMD point (hmd_offset(), scaled with the body) at the headset's height.
// <= 0 or not finite for a headset at or below the floor.
double standing_height_for_headset(const Pose& hmd, double head_rest_y_m, double skeleton_height_m);

struct HeightEstimateOptions {
    float max_tilt_rad = 0.5f;    // about 30 degrees from upright, as calibrate's "looking ahead"
    float max_speed_m_s = 0.15f;  // the head's speed (HeadSpeed)
    float need_s = 1.5f;          // seconds of candidates before an estimate (calibrate's still window)
    float max_spread_m = 0.04f;   // 90th minus 10th percentile of a window's candidates
    float min_height_m = 0.5f, max_height_m = 3.f;  // the layer's user_height_m range
};

class HeightEstimate {
public:
    explicit HeightEstimate(const Skeleton& skeleton, HeightEstimateOptions options = {});
    void reset();
    // One model frame: `head_speed` from HeadSpeed (< 0: not tracked), dt its length. Returns true
    // at the one frame at which the estimate becomes ready (height_m() from then on).
    bool update(const TrackingSample& sample, float head_speed, float dt);
    bool ready() const { return ready_; }
    float height_m() const { return height_; }  // 0 until ready()

private:
    static constexpr int kBins = 250;  // 1 cm each from min_height_m
    float quantile(float q) const;     // of the window's candidates, the bin's middle
    void drop_window();
    HeightEstimateOptions opt_;
    float head_rest_y_ = 0.f, skeleton_height_ = 0.f;
    std::array<uint32_t, kBins> bins_{};
    uint32_t count_ = 0;
    double sum_ = 0.0;  // of the window's candidates
    float seconds_ = 0.f;
    bool ready_ = false;
    float height_ = 0.f;
};

}  // namespace intentbody
