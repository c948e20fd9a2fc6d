// The tracking script the mock replays: a recording CSV (t = 0 at the session's first
// xrWaitFrame, interpolated, optionally looping) or a built-in procedural motion.
#pragma once
#include <string>

#include "estimator/recording.h"

namespace mock {

class Script {
public:
    // Empty path = procedural. Throws std::runtime_error (file:line: reason) for a bad CSV.
    void load(const std::string& csv_path, bool loop);
    // Head and hands at script time `t` seconds (clamped at 0; positions lerped, rotations slerped;
    // a part is valid only when both neighbouring samples mark it valid).
    intentbody::TrackingSample at(double t) const;
    bool procedural() const { return rec_.samples.empty(); }

private:
    intentbody::Recording rec_;
    bool loop_ = true;
};

// The built-in motion: a seated user looking around and moving both hands in circles.
intentbody::TrackingSample procedural_sample(double t);

}  // namespace mock
