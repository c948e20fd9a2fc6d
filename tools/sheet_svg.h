// An SVG sheet of body frames side by side: each frame's front view (in room axes, as seen from
// in front of a user facing -z: -x to the right, y up) above its side view (seen from the user's
// right: forward, -z, to the right), the body's bones coloured by side, its head joint circled, and the
// tracked head (green) and hands (orange) drawn over it. Used by intentbody-demo (the joints the
// layer located) and `intentbody view` (a BVH, or a recording with the estimator's body).
// Every frame is one <g class="frame"> element.
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "estimator/tracking.h"

namespace intentbody::sheet {

enum class Side { kCentre, kLeft, kRight };  // dark grey, blue, red

struct Bone {
    Eigen::Vector3f from, to;  // world positions, metres
    Side side = Side::kCentre;
    bool thin = false;  // fingers
};

struct Frame {
    std::vector<Bone> bones;  // empty: no body in this frame (tracked points only)
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // x, z: the view's horizontal centre (the body root)
    bool has_head = false;
    Eigen::Vector3f head = Eigen::Vector3f::Zero();  // the head joint, circled
    bool has_tracked = false;
    TrackingSample tracked;  // drawn part by part where its flag is set
    std::string label;       // under the frame, e.g. "t = 1.20 s"
};

struct Sheet {
    std::string title;     // first line
    std::string subtitle;  // second line (smaller)
    std::vector<Frame> frames;
};

// The standard subtitle naming the views and colours.
extern const char* const kLegend;

std::string to_svg(const Sheet& sheet);
// Throws std::runtime_error naming `path` when it cannot be written.
void write_svg(const std::string& path, const Sheet& sheet);

// `n` indices (fewer when count < n) evenly spaced over [0, count): (i + 0.5) * count / n.
std::vector<size_t> evenly_spaced(size_t count, int n);
// The sample (sorted by t) nearest to time `t`, if within `within_s`; nullptr otherwise: how a
// drawn body frame finds its tracked head and hands.
const TrackingSample* sample_near(const std::vector<TrackingSample>& samples, double t, double within_s = 0.05);

}  // namespace intentbody::sheet
