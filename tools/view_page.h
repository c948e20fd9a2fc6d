// The 3D page of `intentbody view` (issue 16): a replay, one or more bodies on the 25-joint avatar
// at one frame rate with the tracked headset and controllers and, for an evaluation, the error of
// the estimate against the truth, written as one self-contained HTML file (tools/viewer/: three.js
// from npm, viewer.js, viewer.html; no network when it is opened), and rendered to PNG by headless
// Chromium, or to a GIF or MP4 of a range (Chromium draws, ffmpeg encodes). `eval --save` writes
// replays as JSON (docs/formats.md, "Replay file").
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "estimator/tracking.h"
#include "motion/motion.h"

namespace intentbody::view {

struct Track {
    std::string name, color;                // e.g. "estimate", "#4aa3ff"
    std::vector<Eigen::Vector3f> positions;  // joints() per frame, world metres
};

struct Replay {
    std::string title;
    double fps = 30.0;
    std::vector<std::string> names;  // the joints
    std::vector<int> parents;
    std::vector<Track> tracks;
    std::vector<TrackingSample> markers;  // one per frame, or none
    // The first track against the second, per frame: mean over joints and per joint (cm); none
    // when there is no truth.
    std::vector<float> error_cm, joint_error_cm;
    double mpjpe_cm = 0.0;
    bool live = false;  // the page takes its bodies from /events (intentbody view --live), not from tracks
    // calibrate --guide: the page plays the tracks from the start time its /events give, shows
    // each caption over its frames [from, to) (a countdown to it when `countdown`) and the live
    // bodies' tracked headset and controllers. Pages only: replay files leave them out.
    struct Caption {
        int from = 0, to = 0;
        std::string text;
        bool countdown = false;
    };
    std::vector<Caption> captions;
    bool guide = false;
    int joints() const { return int(names.size()); }
    int frames() const;
    // Fills error_cm, joint_error_cm and mpjpe_cm from tracks[0] and tracks[1].
    void compute_errors();
};

// A motion's joint positions, frame by frame, as a track.
Track clip_track(const MotionClip& clip, const std::string& name, const std::string& color);

std::string to_json(const Replay& r);
// Throws std::runtime_error "NAME: field: expected ..., found ..." for a file that is not a replay.
Replay from_json(const std::string& text, const std::string& name);

// Where the page's files are: $INTENTBODY_VIEWER_DIR, the build tree's share/intentbody/viewer,
// the installed one. Throws std::runtime_error naming where it looked when three.js is missing.
std::string viewer_dir();
// The page for `r`, self-contained (throws as viewer_dir), and written to `path` (throws naming it
// when it cannot be written).
std::string page_html(const Replay& r);
void write_page(const std::string& path, const Replay& r);

// Chromium's path ($INTENTBODY_CHROMIUM, else chromium or chromium-browser on PATH), or "".
std::string find_chromium();
// Renders page `html` paused at `frame` into `png` (width x height) with headless Chromium
// (WebGL in software). Throws std::runtime_error saying why (no Chromium, it failed).
void render_png(const std::string& html, const std::string& png, int frame, int width = 1280, int height = 720);
// The page's DOM once it has rendered (`html`: a file, or an http:// address; `hash`: the URL's
// #..., e.g. "frame=10"): what the browser tests read (the page's <pre id="probe">). Throws as
// render_png.
std::string dump_dom(const std::string& html, const std::string& hash = "", int width = 1280, int height = 720);
// Frames `from`..`to` (inclusive; clamped to the replay) every `step` of page `html`, drawn by
// headless Chromium at width x height with the page's title, legend, time and error readout:
// each the bytes of a PNG file (the page's #export). Throws as render_png.
std::vector<std::string> render_frames(const std::string& html, int from, int to, int step, int width, int height);

// ffmpeg's path ($INTENTBODY_FFMPEG, else ffmpeg on PATH), or "".
std::string find_ffmpeg();
// Encodes PNG `frames` shown at `fps` into `out`: .gif (one palette, looping) or else MP4 (H.264)
// with ffmpeg. Throws std::runtime_error saying why (no ffmpeg, what it said).
void encode_video(const std::vector<std::string>& frames, double fps, const std::string& out);

}  // namespace intentbody::view
