// intentbody view (--open FILE | --bvh FILE.bvh | --recording REC.csv [--model M.safetensors] [--mode MODE]
//                  [--height M]) --out PAGE.html|PICTURE.png|SHEET.svg [--frame N] [--frames N]
// Shows a replay (tools/view_page.h): a BVH as the 25-joint avatar (any rig the retargeter reads);
// a recording as its tracked head and hands, and with --model also the body the estimator produces
// from it (Estimator::push on every sample, as the layer and `intentbody eval` run it); a replay
// file of `intentbody eval --save` (the estimate beside the truth, with the error). --out picks the
// form by its extension: a 3D page (three.js, self-contained), a PNG of one frame of that page
// rendered by headless Chromium, or the SVG sheet of evenly spaced frames (sheet_svg.h, the picture
// intentbody-demo draws).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "cli.h"
#include "estimator/estimator.h"
#include "estimator/model.h"
#include "estimator/recording.h"
#include "estimator/text_util.h"
#include "motion/retarget.h"
#include "sheet_svg.h"
#include "live_server.h"
#include "view_page.h"

namespace {

using namespace intentbody;
namespace fs = std::filesystem;

const cli::Spec kSpec{
    .name = "view",
    .options = {
        cli::flag("--live", "serve the bodies apps send (config \"live_view\": true) on a page at 127.0.0.1"),
        cli::integer("--port", "N", 1024, 65535, "with --live: the UDP port the layer sends to (config \"live_view_port\")").fallback(47800),
        cli::integer("--http-port", "N", 1024, 65535, "with --live: the page's port").fallback(8765),
        cli::integer("--seconds", "S", 0, 100000000, "with --live: stop after S seconds (0 = at Ctrl-C)").fallback(0),
        cli::text("--open", "FILE", "a BVH (.bvh), a recording (.csv) or a replay of eval --save (.json)"),
        cli::text("--bvh", "FILE.bvh", "the motion retargeted to the 25-joint avatar (the avatar's own BVH or a\n"
                                       "built-in rig)"),
        cli::text("--recording", "REC.csv", "the tracked head (green) and hands (orange)"),
        cli::text("--model", "M.safetensors", "with a recording: also the body the estimator produces from it"),
        cli::choice("--mode", {"seated-intent", "standing-direct"}, "with --model").otherwise("the model's own"),
        cli::number("--height", "M", 0.5, 3.0, "with --model: the user's height in metres, as the layer's config").fallback(1.70),
        cli::text("--out", "PAGE.html|PICTURE.png|MOVIE.gif|MOVIE.mp4|SHEET.svg",
                  "a 3D page, a PNG of one frame of it, a GIF or MP4 of a range of it, or an SVG sheet"),
        cli::integer("--frame", "N", 0, 100000000, "with a .png: the frame shown").otherwise("the middle one"),
        cli::integer("--from", "N", 0, 100000000, "with a .gif or .mp4: the first frame").fallback(0),
        cli::integer("--to", "N", 0, 100000000, "with a .gif or .mp4: the last frame").otherwise("the last one"),
        cli::number("--fps", "F", 1, 120, "with a .gif or .mp4: at most F pictures a second (every k-th frame, so it\n"
                                          "plays in real time)").otherwise("15 for a .gif, 30 for a .mp4"),
        cli::integer("--width", "W", 64, 3840, "with a .png, .gif or .mp4: the picture's width").otherwise("1280, 640 for a .gif"),
        cli::integer("--pixels-high", "H", 64, 2160, "with a .png, .gif or .mp4: its height").otherwise("720, 360 for a .gif"),
        cli::integer("--frames", "N", 1, 100, "with a .svg: evenly spaced frames drawn").fallback(8),
    },
    .about = "  --live: the avatars of running apps whose layer config has \"live_view\": true, one stream each,\n"
             "  at the app's rate, on a page served at 127.0.0.1 (printed).\n"
             "  Otherwise shows a motion, a recording (and a model's body) or an evaluation's replay: a 3D page to open in\n"
             "  a browser (orbit, scrub, play; the error per joint for a replay), a PNG of one frame of it\n"
             "  (headless Chromium), a GIF or MP4 of a range of frames (Chromium draws, ffmpeg encodes), or an\n"
             "  SVG sheet of frames, front view above side view.\n",
    .forms = {"view --live [--port N] [--http-port N] [--seconds S]",
              "view --open FILE --out PAGE.html|PICTURE.png|SHEET.svg [--frame N] [--frames N]",
              "view --open FILE --out MOVIE.gif|MOVIE.mp4 [--from N] [--to N] [--fps F] [--width W] [--pixels-high H]",
              "view --bvh FILE.bvh --out ... ",
              "view --recording REC.csv [--model M.safetensors [--mode MODE] [--height M]] --out ..."},
};

// The avatar's joints as the replay names them.
void set_skeleton(const Skeleton& sk, view::Replay* r) {
    r->names = sk.names;
    r->parents = sk.parents;
}

view::Replay bvh_replay(const std::string& path) {
    const JointMap* map = nullptr;
    const MotionClip clip = load_target_bvh(path, nullptr, &map);  // throws naming the file for an unknown rig
    if (clip.num_frames() == 0) throw std::runtime_error(path + ": no frames; expected a BVH with motion");
    view::Replay r;
    r.title = "IntentBody view: " + path + " (" + (map ? "rig " + map->name : std::string("avatar BVH")) + ", " +
              std::to_string(clip.num_frames()) + strprintf(" frames at %.1f fps) on the 25-joint avatar", clip.fps);
    r.fps = clip.fps;
    set_skeleton(clip.skeleton, &r);
    r.tracks.push_back(view::clip_track(clip, "motion", "#c8ccd4"));
    return r;
}

view::Replay recording_replay(const std::string& path, const std::string& model_path, const std::string& mode_arg,
                              float height) {
    const Recording rec = read_recording(path);
    if (const std::string note = partial_line_note(rec, path); !note.empty())
        std::fprintf(stderr, "intentbody view: warning: %s\n", note.c_str());
    if (rec.samples.empty()) throw std::runtime_error(path + ": no samples; expected a recording with head/hand samples");
    const double t0 = rec.samples.front().t;
    view::Replay r;
    r.title = "IntentBody view: " + path + " (" + std::to_string(rec.samples.size()) +
              strprintf(" samples, %.1f s)", rec.samples.back().t - t0);
    if (model_path.empty()) {  // the tracked points at 30 Hz
        r.title += ", tracked points only";
        set_skeleton(default_skeleton(), &r);
        for (double t = t0; t <= rec.samples.back().t; t += 1.0 / r.fps)
            if (const TrackingSample* x = sheet::sample_near(rec.samples, t)) r.markers.push_back(*x);
        return r;
    }
    if (std::none_of(rec.samples.begin(), rec.samples.end(), [](const TrackingSample& x) { return x.flags & kHeadValid; }))
        throw std::runtime_error(path + ": the head is not tracked in any of the " + std::to_string(rec.samples.size()) +
                                 " samples (flags bit 1 never set); expected the headset tracked for the model to run");
    Model model = load_model(model_path);
    std::string mode = mode_arg.empty() ? model.meta.mode : mode_arg;
    if (mode != "standing-direct") mode = "seated-intent";
    EstimatorOptions eo;  // the layer's defaults, as eval runs it
    eo.seated = mode == "seated-intent";
    eo.user_height_m = height;
    std::unique_ptr<Estimator> est;
    try {
        est = std::make_unique<Estimator>(std::move(model), eo);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(model_path + ": " + e.what());
    }
    const Skeleton& sk = est->skeleton();
    set_skeleton(sk, &r);
    r.fps = est->frame_rate_hz();
    view::Track body{"estimate", "#4aa3ff", {}};
    BodyFrame frame;
    for (const TrackingSample& x : rec.samples) {
        if (!est->push(x, &frame) || !frame.valid) continue;
        body.positions.insert(body.positions.end(), frame.positions.begin(), frame.positions.begin() + sk.size());
        const TrackingSample* near = sheet::sample_near(rec.samples, frame.t);
        r.markers.push_back(near ? *near : x);
    }
    if (body.positions.empty())
        throw std::runtime_error(path + ": the estimator produced no body frame from " +
                                 std::to_string(rec.samples.size()) + " samples; expected a longer recording");
    r.tracks.push_back(std::move(body));
    r.title += "; model " + model_path + " (" + mode + strprintf(", user height %.2f m)", height);
    return r;
}

// Evenly spaced frames of a replay as an SVG sheet: every track's bones (coloured by side), the
// tracked points.
sheet::Sheet replay_sheet(const view::Replay& r, int n) {
    sheet::Sheet s;
    s.title = r.title;
    s.subtitle = sheet::kLegend;
    const int J = r.joints(), head = int(std::find(r.names.begin(), r.names.end(), "Head") - r.names.begin());
    for (size_t f : sheet::evenly_spaced(size_t(r.frames()), n)) {
        sheet::Frame fr;
        for (const view::Track& t : r.tracks) {
            const Eigen::Vector3f* p = t.positions.data() + f * size_t(J);
            for (int j = 0; j < J; ++j) {
                if (r.parents[size_t(j)] < 0) continue;
                const std::string& name = r.names[size_t(j)];
                const sheet::Side side = name.rfind("Left", 0) == 0    ? sheet::Side::kLeft
                                         : name.rfind("Right", 0) == 0 ? sheet::Side::kRight
                                                                       : sheet::Side::kCentre;
                fr.bones.push_back({p[j], p[r.parents[size_t(j)]], side, &t != &r.tracks.front()});
            }
            if (&t == &r.tracks.front()) {
                fr.centre = p[0];
                fr.has_head = head < J;
                if (fr.has_head) fr.head = p[head];
            }
        }
        if (!r.markers.empty()) {
            fr.has_tracked = true;
            fr.tracked = r.markers[f];
            if (r.tracks.empty()) fr.centre = r.markers[f].head.position;
        }
        fr.label = strprintf("t = %.2f s (frame %zu)", double(f) / r.fps, f);
        s.frames.push_back(std::move(fr));
    }
    return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

int run_live(const cli::Parsed& args) {
    view::Replay r;
    r.title = "IntentBody live view";
    r.live = true;
    r.names = default_skeleton().names;
    r.parents = default_skeleton().parents;
    const std::string page = view::page_html(r);
    view::interrupt_on_ctrl_c();
    const auto seconds = args.integer("--seconds");
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    view::serve_live(
        static_cast<unsigned short>(args.integer("--port")), static_cast<unsigned short>(args.integer("--http-port")), page,
        [&](const std::string& url) {
            std::printf("live view: open %s (bodies from UDP 127.0.0.1:%lld; Ctrl-C stops)\n", url.c_str(),
                        static_cast<long long>(args.integer("--port")));
            std::fflush(stdout);
        },
        [&] { return view::interrupted() || (seconds > 0 && std::chrono::steady_clock::now() >= until); });
    return 0;
}

int run_view(const cli::Parsed& args) {
    if (args.flag("--live")) return run_live(args);
    if (args.text("--out").empty()) cli::usage_error("--out is needed (or --live)");
    std::string open = args.text("--open"), bvh = args.text("--bvh"), rec = args.text("--recording");
    const std::string out = args.text("--out"), model = args.text("--model"), mode = args.text("--mode");
    if (int(!open.empty()) + int(!bvh.empty()) + int(!rec.empty()) != 1)
        cli::usage_error("expected --open, --bvh or --recording (one of them)");
    if (!open.empty()) {
        if (ends_with(open, ".bvh")) bvh = open;
        else if (ends_with(open, ".csv")) rec = open;
        else if (!ends_with(open, ".json")) cli::usage_error("--open takes a .bvh, a .csv recording or a .json replay, not " + open);
    }
    if (rec.empty() && (!model.empty() || !mode.empty())) cli::usage_error("--model and --mode go with a recording");
    if (model.empty() && (!mode.empty() || args.given("--height"))) cli::usage_error("--mode and --height go with --model");
    const bool svg = ends_with(out, ".svg"), png = ends_with(out, ".png"), html = ends_with(out, ".html");
    const bool gif = ends_with(out, ".gif"), movie = gif || ends_with(out, ".mp4");
    if (!svg && !png && !html && !movie) cli::usage_error("--out must end in .html, .png, .gif, .mp4 or .svg, not " + out);
    for (const char* o : {"--from", "--to", "--fps"})
        if (!movie && args.given(o)) cli::usage_error(std::string(o) + " goes with a .gif or .mp4");
    if (!png && !movie && (args.given("--width") || args.given("--pixels-high")))
        cli::usage_error("--width and --pixels-high go with a .png, .gif or .mp4");
    const view::Replay r = !bvh.empty() ? bvh_replay(bvh)
                           : !rec.empty() ? recording_replay(rec, model, mode, float(args.number("--height")))
                                          : view::from_json(read_file(open, "a replay file"), open);
    const std::string source = !bvh.empty() ? bvh : !rec.empty() ? rec : open;
    if (svg) {
        const sheet::Sheet s = replay_sheet(r, int(args.integer("--frames")));
        sheet::write_svg(out, s);
        std::printf("%s: %zu frames of %s\n", out.c_str(), s.frames.size(), source.c_str());
        return 0;
    }
    if (html) {
        view::write_page(out, r);
        std::printf("%s: %d frames of %s; open it in a browser\n", out.c_str(), r.frames(), source.c_str());
        return 0;
    }
    const int last = std::max(0, r.frames() - 1);
    const int width = args.given("--width") ? int(args.integer("--width")) : gif ? 640 : 1280;
    const int height = args.given("--pixels-high") ? int(args.integer("--pixels-high")) : gif ? 360 : 720;
    const std::string page = (fs::temp_directory_path() / (fs::path(out).stem().string() + "-page.html")).string();
    view::write_page(page, r);
    struct RemovePage {
        std::string path;
        ~RemovePage() { std::error_code ec; fs::remove(path, ec); }
    } remove_page{page};
    if (png) {
        const int frame = args.given("--frame") ? std::min(int(args.integer("--frame")), last) : r.frames() / 2;
        view::render_png(page, out, frame, width, height);
        std::printf("%s: frame %d of %s\n", out.c_str(), frame, source.c_str());
        return 0;
    }
    const int from = std::min(int(args.integer("--from")), last);
    const int to = args.given("--to") ? std::min(int(args.integer("--to")), last) : last;
    if (to < from) cli::usage_error("--to is before --from");
    const double fps = args.given("--fps") ? args.number("--fps") : gif ? 15.0 : 30.0;
    const int step = std::max(1, int(std::ceil(r.fps / fps - 1e-6)));
    const std::vector<std::string> frames = view::render_frames(page, from, to, step, width, height);
    view::encode_video(frames, r.fps / step, out);
    std::printf("%s: frames %d to %d of %s, %zu pictures at %.4g a second (%dx%d)\n", out.c_str(), from, to, source.c_str(),
                frames.size(), r.fps / step, width, height);
    return 0;
}

INTENTBODY_COMMAND("show a motion, a recording or an evaluation in 3D (a page, a PNG) or as an SVG sheet", kSpec, run_view);

}  // namespace
