// The tracking script the integration tests feed the mock, and how any runtime would sample it.
#pragma once
#include <string>
#include <vector>

#include "estimator/recording.h"

namespace testing_support {

// 6 s at 90 Hz of head and hands motion; the left hand loses tracking from 1.0 s to 1.5 s.
intentbody::Recording make_script();
// Script value at `t` (lerp + slerp, flags ANDed; clamped at the end).
intentbody::TrackingSample script_at(const intentbody::Recording& rec, double t);
double angle_deg(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b);

}  // namespace testing_support

namespace testing_support {

// How well a layer recording matches the script. Each recorded sample is tied to the frame time
// (from `frame_times`, ns) nearest to its CSV time; the script's t = 0 is `script_zero`.
struct Agreement {
    size_t samples = 0;
    double max_mm = 0, max_deg = 0;
    int flag_mismatches = 0;
    int off_frame = 0;          // samples more than 2 µs from any frame time
    int untracked_left = 0;     // samples with the left hand flagged untracked
    int last_good_broken = 0;   // untracked samples whose pose is not the last good one
    std::string first_problem;
};
Agreement compare_recording(const intentbody::Recording& rec, const intentbody::Recording& script,
                            const std::vector<long long>& frame_times, long long script_zero);

}  // namespace testing_support
