// Height calibration: the user's height from a recording of them standing upright and still,
// looking ahead, for a few seconds (`intentbody calibrate`, docs/body-tracking.md "Height calibration").
//
// Method: among the stretches where the head is tracked, the window of `window_s` seconds in which
// the headset moves least (RMS distance of its positions from their mean) is the stance. In it,
// each sample gives the scale s at which the default avatar, standing in its rest pose with its
// head turned as the headset is, puts its HMD point (skeleton.h hmd_offset(), in the Head joint's
// frame, scaled with the body) at the headset's height:
//     s = hmd_y / (Head_rest_y + (q_hmd * hmd_offset()).y)        (default avatar, 1.75 m)
// and user_height_m = median(s) * default_skeleton().height() (the per-sample measure is
// estimator/height_estimate.h standing_height_for_headset; the layer's auto height uses it too). Looking straight ahead (q level)
// this is hmd_y * 1.75 / 1.61. The estimator scales the avatar by user_height_m / 1.75 (and the
// HMD offset with it), so with this height its upright avatar's HMD point is at the measured height.
#pragma once
#include <stdexcept>
#include <string>

#include "estimator/recording.h"

namespace intentbody {

struct CalibrationOptions {
    double window_s = 1.5;        // length of the still window
    double max_motion_m = 0.02;   // still: RMS distance of the headset from its window mean <= this
    double max_gap_s = 0.1;       // a longer gap between head-tracked samples breaks a window
    int min_window_samples = 10;  // fewer samples in a window: not a measurement
    double max_tilt_deg = 30.0;   // median angle of the headset's up axis from vertical ("looking ahead")
    double min_height_m = 0.5, max_height_m = 3.0;  // the layer's accepted user_height_m (layer/config.cpp)
};

struct CalibrationResult {
    double user_height_m = 0;
    double hmd_height_m = 0;          // median headset height in the window
    double window_start_s = 0, window_end_s = 0;  // t of the window's first and last sample
    int window_samples = 0;
    double head_height_spread_m = 0;  // max - min headset height in the window
    double head_motion_rms_m = 0;     // RMS distance of the headset from its mean position in the window
    double tilt_deg = 0;              // median headset tilt from upright in the window
    int head_tracked_samples = 0, total_samples = 0;
};

enum class CalibrationFailure {
    kNoSamples,          // the recording has no sample
    kHeadNotTracked,     // no sample has the head flag
    kTooShort,           // no stretch of window_s seconds with the head tracked throughout
    kNoStillWindow,      // every window moves more than max_motion_m
    kNotUpright,         // the headset is tilted more than max_tilt_deg in the stillest window
    kHeightOutOfRange,   // the derived height is outside [min_height_m, max_height_m]
};

// what(): "NAME: what was wrong; expected ...".
class CalibrationError : public std::runtime_error {
public:
    CalibrationError(CalibrationFailure failure, const std::string& message)
        : std::runtime_error(message), failure_(failure) {}
    CalibrationFailure failure() const { return failure_; }

private:
    CalibrationFailure failure_;
};

// The user's height from `rec` (named `name` in messages). Throws CalibrationError.
CalibrationResult calibrate_height(const Recording& rec, const std::string& name,
                                   const CalibrationOptions& options = {});

// Sets `key` to `value_json` (JSON text) in the layer config JSON file at `path`, keeping every
// other key, its value and the key order; creates {key: value} when the file does not exist.
// Writes a temporary file next to it and renames it over the file (a symlink's target is
// replaced). Throws std::runtime_error naming the file when it cannot be read, is not a JSON
// object, or cannot be written. `calibrate` sets "user_height_m" (rounded to the millimetre),
// `adapt` sets "adaptation".
void set_config_value(const std::string& path, const std::string& key, const std::string& value_json);

}  // namespace intentbody
