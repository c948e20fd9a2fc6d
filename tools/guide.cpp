#include "guide.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

namespace intentbody::guide {

namespace {

// Appends `frames` frames of `clip` starting at `first` (a frame index held when frames exceed it).
void append(MotionClip& to, const MotionClip& clip, int first, int frames) {
    const int J = clip.num_joints();
    for (int i = 0; i < frames; ++i) {
        const int f = std::min(first + i, clip.num_frames() - 1);
        to.rotations.insert(to.rotations.end(), clip.frame_rotations(f), clip.frame_rotations(f) + J);
        to.root.push_back(clip.root[size_t(f)]);
    }
}

}  // namespace

const Segment& GuidePlan::motion_segment(int k) const {
    for (const Segment& s : segments)
        if (s.motion && s.clip == k) return s;
    throw std::out_of_range("guide plan: no motion " + std::to_string(k));
}

GuidePlan make_plan(const GuideOptions& o) {
    if (o.motions.empty()) throw std::invalid_argument("guide: no motions to show");
    if (o.repeats < 1) throw std::invalid_argument("guide: repeats is " + std::to_string(o.repeats) + ", expected 1 or more");
    if (!(o.lead_in_s >= 0 && o.countdown_s >= 0 && o.fps > 0))
        throw std::invalid_argument("guide: lead-in and countdown must be 0 or more seconds, fps positive");
    GuidePlan plan;
    plan.fps = o.fps;
    std::mt19937 rng(o.seed);
    for (int r = 0; r < o.repeats; ++r)
        for (MotionClass c : o.motions) {
            MotionParams params;
            if (r > 0) params = random_motion_params(rng, o.fps);
            params.fps = o.fps;
            plan.clips.push_back(generate_motion(c, params));
            plan.labels.push_back(motion_label(c));
        }
    plan.timeline.fps = o.fps;
    plan.timeline.skeleton = plan.clips.front().skeleton;
    auto hold = [&](int clip, double seconds, const std::string& label) {
        const int from = plan.timeline.num_frames(), n = int(std::lround(seconds * o.fps));
        append(plan.timeline, plan.clips[size_t(clip)], 0, n);
        plan.segments.push_back({label, false, from, from + n, clip});
    };
    hold(0, o.lead_in_s, "");
    for (int k = 0; k < int(plan.clips.size()); ++k) {
        hold(k, o.countdown_s, plan.labels[size_t(k)]);
        const int from = plan.timeline.num_frames();
        append(plan.timeline, plan.clips[size_t(k)], 0, plan.clips[size_t(k)].num_frames());
        plan.segments.push_back({plan.labels[size_t(k)], true, from, plan.timeline.num_frames(), k});
    }
    return plan;
}

bool Capture::add(const layer::LivePacket& p) {
    if (samples.empty() && sent_unix_s.empty()) {
        pid = p.pid;
        app.assign(p.app, strnlen(p.app, sizeof p.app));
    }
    if (p.pid != pid) {
        ++other_streams_packets;
        return false;
    }
    if (!samples.empty() && !(p.tracked_t > samples.back().t)) return false;  // the same input again
    TrackingSample s;
    s.t = p.tracked_t;
    s.flags = p.flags;
    Pose* parts[3] = {&s.head, &s.left, &s.right};
    for (int k = 0; k < 3; ++k) {
        parts[k]->position = Eigen::Vector3f(p.tracked[k][0], p.tracked[k][1], p.tracked[k][2]);
        parts[k]->orientation = Eigen::Quaternionf(p.tracked_q[k][3], p.tracked_q[k][0], p.tracked_q[k][1], p.tracked_q[k][2]);
    }
    samples.push_back(s);
    sent_unix_s.push_back(p.sent_unix_s);
    return true;
}

std::vector<DatasetClip> session_clips(const GuidePlan& plan, const Capture& capture, double start_unix_s,
                                       const std::string& user, double min_rate_hz) {
    if (capture.samples.empty()) throw std::runtime_error("guide: no bodies were received from the layer");
    // The runtime clock against the wall clock: the median of (input time - send time) over the
    // session (the send follows the input by the worker's latency, a few ms, about the same each time).
    std::vector<double> offsets;
    for (size_t i = 0; i < capture.samples.size(); ++i) offsets.push_back(capture.samples[i].t - capture.sent_unix_s[i]);
    std::nth_element(offsets.begin(), offsets.begin() + long(offsets.size() / 2), offsets.end());
    const double offset = offsets[offsets.size() / 2];
    std::vector<DatasetClip> clips;
    for (int k = 0; k < int(plan.clips.size()); ++k) {
        const double t0 = start_unix_s + offset + plan.motion_start_s(k), t1 = start_unix_s + offset + plan.motion_end_s(k);
        DatasetClip c;
        c.name = "guide_" + std::to_string(k) + "_" + plan.labels[size_t(k)];
        c.operator_id = user;
        c.label = plan.labels[size_t(k)];
        c.group = kGroupCreator;
        c.mode = "recorded";
        c.target = plan.clips[size_t(k)];
        c.input.comments = {"guide=intentbody calibrate --guide", "motion=" + c.label, "app=" + capture.app};
        for (const TrackingSample& s : capture.samples)
            if (s.t >= t0 && s.t <= t1) {
                c.input.samples.push_back(s);
                c.input.samples.back().t = s.t - t0;
            }
        const double expected = (t1 - t0) * min_rate_hz;
        if (double(c.input.samples.size()) < 0.5 * expected)
            throw std::runtime_error("guide: motion " + std::to_string(k + 1) + " (" + c.label + "): " +
                                     std::to_string(c.input.samples.size()) + " samples in " + std::to_string(t1 - t0) +
                                     " s, expected at least " + std::to_string(int(0.5 * expected)) +
                                     " (was the app running, the headset tracked?)");
        clips.push_back(std::move(c));
    }
    return clips;
}

}  // namespace intentbody::guide
