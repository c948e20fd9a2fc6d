// App-rate tracking samples (irregular times, 60-144 Hz, dropouts) -> samples on the model's
// fixed time grid t0 + k / rate, by linear interpolation of positions and slerp of orientations
// between the two app samples around each grid time.
//
// Gaps, per tracked point (head, left, right): a point that is invalid (flag clear, non-finite, or
// farther than kMaxTrackedDistanceM from the base space's origin on an axis) keeps its last valid
// pose for hold_s, then decays over decay_s towards a neutral pose (hands: hanging beside the
// body, relative to the head; head: held), and is reported valid again as soon as the input is.
// A gap in time (no samples, or the head invalid) longer than reset_after_s sets `restart` on the
// next output: the caller resets its recurrent state there, and the grid restarts at that sample.
// Never produces NaN; does not allocate.
#pragma once
#include "estimator/tracking.h"

namespace intentbody {

// No tracked point is this far (metres, on any axis) from the base space's origin: a position
// beyond it is garbage from the runtime and is treated as untracked (a finite 1e38 m headset
// position would overflow the standing-direct body fit and leave every later frame NaN). The
// estimator outputs no body beyond it either.
inline constexpr float kMaxTrackedDistanceM = 1e4f;

struct ResamplerOptions {
    double hold_s = 0.15;
    double decay_s = 0.5;
    double reset_after_s = 1.0;
};

struct ResampledSample {
    TrackingSample sample;  // t on the model grid; flags: points that were valid (not held/decayed)
    bool restart = false;   // first output after reset() or after a long gap
};

class Resampler {
public:
    static constexpr int kMaxOutputsPerPush = 16;  // longer catch-up restarts the grid instead

    explicit Resampler(double rate_hz, ResamplerOptions options = {});
    double rate_hz() const { return rate_; }
    void reset();
    // Feeds one app sample; writes up to kMaxOutputsPerPush grid samples with t <= sample.t into
    // `out` (capacity kMaxOutputsPerPush) and returns how many. Samples older than the last are ignored.
    int push(const TrackingSample& app_sample, ResampledSample* out);

private:
    TrackingSample sanitize(const TrackingSample& s);
    double rate_, dt_;
    ResamplerOptions opt_;
    bool started_ = false, pending_restart_ = true;
    TrackingSample prev_;          // last sanitized app sample (all points filled)
    double grid_t0_ = 0.0;         // grid times are grid_t0_ + k / rate (no accumulated drift)
    long long next_k_ = 0;
    double last_valid_t_[3] = {0, 0, 0};
    Pose last_valid_[3];
};

}  // namespace intentbody
