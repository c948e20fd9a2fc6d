// `intentbody calibrate --guide` (issue 14): a guided calibration session. A page on 127.0.0.1
// shows target motions one after another (the avatar performing each, a countdown before it) while
// the user, in the headset with their app running, expresses each as they would; the layer's live
// stream (layer/live_view.h, config "live_view": true) carries what their headset and controllers
// did. The session becomes a dataset, one clip per motion shown (docs/formats.md, "Datasets"), for
// adapt_model (training/adapt.h).
//
// Timing: the plan (its lead-in first) starts when the first body arrives; each motion's clip takes
// the input samples whose wall-clock send time lies in the motion's interval, with times from 0 at
// the motion's start on the runtime's clock (so the user's own reaction delay stays in the data,
// as the operator model has it).
#pragma once
#include <string>
#include <vector>

#include "layer/live_view.h"
#include "motion/dataset.h"
#include "motion/motion_library.h"

namespace intentbody::guide {

struct GuideOptions {
    std::vector<MotionClass> motions = paper_motion_classes();
    int repeats = 2;           // each motion shown this many times (all of them, then again)
    double lead_in_s = 3.0;    // "get ready", from the first body to the first countdown
    double countdown_s = 1.5;  // before each motion, the avatar standing in its first pose
    double fps = 30.0;
    unsigned seed = 1;         // repeats after the first vary amplitude and tempo (motion_library.h)
};

struct Segment {
    std::string label;     // the motion's label ("raise_both_hands"); "" for the lead-in
    bool motion = false;   // false: a lead-in or countdown (the avatar stands still)
    int from = 0, to = 0;  // frames of the timeline, [from, to)
    int clip = -1;         // motion: index into GuidePlan::clips
};

struct GuidePlan {
    double fps = 30.0;
    std::vector<MotionClip> clips;  // one per motion shown, in order
    std::vector<std::string> labels;
    MotionClip timeline;            // the whole session as the page plays it
    std::vector<Segment> segments;
    double duration_s() const { return timeline.num_frames() / fps; }
    // Motion k's segment (std::out_of_range when there is none) and its interval in seconds from
    // the plan's start.
    const Segment& motion_segment(int k) const;
    double motion_start_s(int k) const { return motion_segment(k).from / fps; }
    double motion_end_s(int k) const { return motion_segment(k).to / fps; }
};

// Throws std::invalid_argument for no motions, repeats < 1, or negative times.
GuidePlan make_plan(const GuideOptions& options);

// The bodies of one app: the first stream (pid) that sends; others are counted and left out.
struct Capture {
    uint32_t pid = 0;
    std::string app;
    std::vector<TrackingSample> samples;  // the tracked head and hands, runtime clock
    std::vector<double> sent_unix_s;      // when each was sent, wall clock
    int other_streams_packets = 0;
    // Adds one packet; true when it was this capture's stream and a new sample (repeats of the same
    // input, several bodies made from one sample, are kept once).
    bool add(const layer::LivePacket& p);
};

// The session: clip k of the plan paired with the samples sent during motion k (the plan started
// at `start_unix_s`), named "guide_<k>_<label>", operator `user`. Throws std::runtime_error naming
// the motion when one has fewer than half of its expected samples at `min_rate_hz` (tracking
// lost, app paused).
std::vector<DatasetClip> session_clips(const GuidePlan& plan, const Capture& capture, double start_unix_s,
                                       const std::string& user = "user", double min_rate_hz = 20.0);

}  // namespace intentbody::guide
