// intentbody calibrate --recording REC.csv [--config CONFIG.json] [--json]
// The user's height from a recording of them standing upright and still, looking ahead
// (motion/calibration.h); --config writes it to a layer config file as "user_height_m".
// intentbody calibrate --guide --model M --out USER.adapt.safetensors [--config CONFIG.json] ...
// A guided session (guide.h): target motions shown on a page, the user's expression of each taken
// from the layer's live stream, kept as a dataset, then adapt (adapt_run.h).
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "adapt_run.h"
#include "cli.h"
#include "estimator/model_file.h"
#include "estimator/recording.h"
#include "guide.h"
#include "live_server.h"
#include "motion/calibration.h"
#include "view_page.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "calibrate",
    .options = {
        cli::text("--recording", "REC.csv", "a recording of you standing upright and still"),
        cli::text("--config", "CONFIG.json",
                  "set \"user_height_m\" (--recording) or \"adaptation\" (--guide) in that layer config file\n"
                  "(created when missing; other keys kept)"),
        cli::flag("--json", "print the result as a JSON object"),
        cli::flag("--guide", "a guided session: watch target motions on a page and do them, then adapt"),
        cli::text("--model", "M.safetensors", "with --guide: the model the layer runs (its seated-intent model)"),
        cli::text("--out", "USER.adapt.safetensors", "with --guide: the adaptation (not written when refused)"),
        cli::text("--session", "DIR", "with --guide: where the session is kept (recording.csv, the dataset)")
            .otherwise("--out's name without .adapt.safetensors, + \"-session\""),
        cli::text("--motions", "A,B,...", "with --guide: the motions shown, of: shallow_lunge_left, shallow_lunge_right,\n"
                  "deep_lunge_left, deep_lunge_right, raise_both_hands, raise_left_hand, raise_right_hand,\n"
                  "lean_left, lean_right, squat, twist, step_left, step_right")
            .otherwise("the 11 classes"),
        cli::integer("--repeats", "N", 1, 10, "with --guide: each motion shown N times").fallback(2),
        cli::number("--countdown", "S", 0, 10, "with --guide: seconds before each motion").fallback(1.5),
        cli::number("--lead-in", "S", 0, 60, "with --guide: seconds from your app's first body to the first motion").fallback(3),
        cli::number("--wait", "S", 1, 3600, "with --guide: how long to wait for your app's first body").fallback(120),
        cli::integer("--port", "N", 1024, 65535, "with --guide: the UDP port the layer sends to (config \"live_view_port\")").fallback(47800),
        cli::integer("--http-port", "N", 1024, 65535, "with --guide: the page's port").fallback(8765),
    },
    .about =
        "  --recording: measures your height for the layer's user_height_m. Run any app with the layer\n"
        "  recording (INTENTBODY_RECORD=REC.csv, or \"record\" in the config) and stand upright and still,\n"
        "  looking straight ahead, for a few seconds (3 or more); pass that recording. The stillest 1.5 s\n"
        "  gives the headset height.\n"
        "  --guide: adapts the model to you (the published method's calibration, about two minutes). Set\n"
        "  \"live_view\": true in the layer config, open the printed page on the desktop, start your app and\n"
        "  sit as you will use it. Each motion is shown after a countdown: do it as you would express it\n"
        "  seated, while the avatar does it. Your headset and controllers are recorded from the layer's\n"
        "  live stream (kept in --session); the model is then fit to you as `intentbody adapt` does (an\n"
        "  input adapter, then the readouts) and checked on a quarter of the session it was not fit on\n"
        "  (refused, exit code 3, when that is worse).\n",
    .forms = {"calibrate --recording REC.csv [--config CONFIG.json] [--json]",
              "calibrate --guide --model M.safetensors --out USER.adapt.safetensors [--config CONFIG.json]\n"
              "           [--session DIR] [--motions A,B,...] [--repeats N] [--countdown S] [--lead-in S] [--wait S]\n"
              "           [--port N] [--http-port N] [--json]"},
};

std::vector<MotionClass> motions_of(const std::string& list) {
    if (list.empty()) return paper_motion_classes();
    std::vector<MotionClass> out;
    std::stringstream in(list);
    for (std::string label; std::getline(in, label, ',');) {
        MotionClass c;
        if (!motion_class_from_label(label, &c)) {
            std::string known;
            for (MotionClass k : all_motion_classes()) known += std::string(known.empty() ? "" : ", ") + motion_label(k);
            cli::usage_error("--motions: '" + label + "' is not a motion; expected some of " + known);
        }
        out.push_back(c);
    }
    return out;
}

double unix_now() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int run_guide(const cli::Parsed& args) {
    for (const char* o : {"--model", "--out"})
        if (args.text(o).empty()) cli::usage_error(std::string(o) + " is needed with --guide");
    if (args.given("--recording")) cli::usage_error("--recording and --guide are two ways to calibrate: pick one");
    const std::string model_path = args.text("--model"), out = args.text("--out"), config = args.text("--config");
    const bool json_out = args.flag("--json");
    const Model base = load_model(model_path);  // a bad model fails here, before the user moves
    guide::GuideOptions go;
    go.motions = motions_of(args.text("--motions"));
    go.repeats = int(args.integer("--repeats"));
    go.countdown_s = args.number("--countdown");
    go.lead_in_s = args.number("--lead-in");
    const guide::GuidePlan plan = guide::make_plan(go);
    std::string session = args.text("--session");
    if (session.empty()) {
        const std::string tail = ".adapt.safetensors";
        session = (out.size() > tail.size() && out.compare(out.size() - tail.size(), tail.size(), tail) == 0
                       ? out.substr(0, out.size() - tail.size())
                       : out) + "-session";
    }
    std::filesystem::create_directories(session);
    const std::string rec_path = (std::filesystem::path(session) / "recording.csv").string();

    // The page: the target timeline, the captions, the user's tracked points from /events.
    view::Replay page;
    page.title = "IntentBody calibration: do what the avatar does, seated, as you would express it";
    page.fps = plan.fps;
    page.names = plan.timeline.skeleton.names;
    page.parents = plan.timeline.skeleton.parents;
    page.tracks.push_back(view::clip_track(plan.timeline, "target", "#c8ccd4"));
    page.live = page.guide = true;
    for (const guide::Segment& s : plan.segments)
        page.captions.push_back({s.from, s.to, s.label.empty() ? "get ready: sit as you will use the app" : s.label, !s.motion});

    // Every sample is written as it arrives (flushed each second): a session cut short keeps what was done.
    guide::Capture capture;
    RecordingWriter writer;
    std::string err;
    if (!writer.open(rec_path, {"source=intentbody calibrate --guide (the layer's live stream)", "model=" + model_path}, &err))
        throw std::runtime_error(rec_path + ": " + err);
    double start = 0, last_flush = 0;
    const double opened = unix_now();
    bool timed_out = false;
    view::interrupt_on_ctrl_c();
    view::LiveHooks hooks;
    hooks.on_body = [&](const layer::LivePacket& p) {
        if (!capture.add(p)) return;
        writer.append(capture.samples.back());
        if (start == 0) {
            start = p.sent_unix_s;  // the plan (its lead-in first) starts now
            std::fprintf(stderr, "calibrate: first body from %s (pid %u): %zu motions start in %.1f s, %.0f s in all\n",
                         capture.app.c_str(), capture.pid, plan.clips.size(), go.lead_in_s, plan.duration_s());
        }
        if (p.sent_unix_s - last_flush >= 1.0) {
            writer.flush();
            last_flush = p.sent_unix_s;
        }
    };
    hooks.extra_event = [&] {
        nlohmann::json g = {{"start", start > 0 ? nlohmann::json(start) : nlohmann::json(nullptr)}, {"duration", plan.duration_s()},
                            {"samples", capture.samples.size()}};
        return nlohmann::json{{"guide", g}}.dump();
    };
    view::serve_live(
        static_cast<unsigned short>(args.integer("--port")), static_cast<unsigned short>(args.integer("--http-port")),
        view::page_html(page),
        [&](const std::string& url) {
            std::fprintf(stderr,
                         "calibrate: open %s on this machine, then start your app with \"live_view\": true in the layer "
                         "config (bodies on UDP 127.0.0.1:%lld; Ctrl-C stops)\n",
                         url.c_str(), static_cast<long long>(args.integer("--port")));
        },
        [&] {
            const double now = unix_now();
            if (start == 0 && now - opened > args.number("--wait")) timed_out = true;
            return view::interrupted() || timed_out || (start > 0 && now > start + plan.duration_s() + 0.5);
        },
        hooks);
    writer.close();
    if (timed_out)
        throw std::runtime_error("no body from the layer in " + std::to_string(int(args.number("--wait"))) +
                                 " s on UDP 127.0.0.1:" + std::to_string(args.integer("--port")) +
                                 ": is \"live_view\": true in the layer config and the app running?");
    if (view::interrupted())
        throw std::runtime_error("stopped before the session ended; what was recorded is kept in " + rec_path);
    const std::vector<DatasetClip> clips = guide::session_clips(plan, capture, start);
    write_dataset(session, clips);
    cli::AdaptRun run = cli::adapt_and_save(model_path, base, clips, session, out, config);
    run.report["session"] = session;
    run.report["recording"] = rec_path;
    run.report["motions_shown"] = plan.clips.size();
    run.report["samples"] = capture.samples.size();
    run.report["session_seconds"] = plan.duration_s();
    if (json_out) {
        std::printf("%s\n", run.report.dump(2).c_str());
    } else {
        std::printf("%s: %zu motions, %zu samples from %s, kept in %s\n", session.c_str(), plan.clips.size(),
                    capture.samples.size(), capture.app.c_str(), session.c_str());
        cli::print_adapt_run(run);
    }
    return run.accepted ? 0 : 3;
}

int run_calibrate(const cli::Parsed& args) {
    if (args.flag("--guide")) return run_guide(args);
    for (const char* o : {"--model", "--out", "--session", "--motions", "--repeats", "--countdown", "--lead-in", "--wait",
                          "--port", "--http-port"})
        if (args.given(o)) cli::usage_error(std::string(o) + " goes with --guide");
    if (args.text("--recording").empty()) cli::usage_error("--recording or --guide is needed");
    const std::string rec_path = args.text("--recording"), config = args.text("--config");
    const Recording rec = read_recording(rec_path);
    if (const std::string note = partial_line_note(rec, rec_path); !note.empty())
        std::fprintf(stderr, "intentbody calibrate: warning: %s\n", note.c_str());
    const CalibrationResult r = calibrate_height(rec, rec_path);  // throws: main prints it, exit code 1
    const double height = std::round(r.user_height_m * 1000.0) / 1000.0;  // as written to the config
    if (!config.empty()) set_config_value(config, "user_height_m", nlohmann::json(height).dump());
    if (args.flag("--json")) {
        nlohmann::ordered_json j = {{"recording", rec_path},
                                    {"user_height_m", height},
                                    {"hmd_height_m", r.hmd_height_m},
                                    {"window_start_s", r.window_start_s},
                                    {"window_end_s", r.window_end_s},
                                    {"window_samples", r.window_samples},
                                    {"head_height_spread_m", r.head_height_spread_m},
                                    {"head_motion_rms_m", r.head_motion_rms_m},
                                    {"tilt_deg", r.tilt_deg},
                                    {"head_tracked_samples", r.head_tracked_samples},
                                    {"total_samples", r.total_samples}};
        if (!config.empty()) j["config"] = config;
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("%s: user height %.3f m (headset at %.3f m)\n", rec_path.c_str(), height, r.hmd_height_m);
        std::printf("  stillest window t = %.2f-%.2f s (%d samples): head height spread %.1f cm, head motion %.1f cm "
                    "RMS, tilt %.0f deg\n",
                    r.window_start_s, r.window_end_s, r.window_samples, r.head_height_spread_m * 100,
                    r.head_motion_rms_m * 100, r.tilt_deg);
        if (!config.empty()) std::printf("  wrote \"user_height_m\": %.3f to %s\n", height, config.c_str());
    }
    return 0;
}

INTENTBODY_COMMAND("measure the user's height from a standing recording, or adapt the model to them (--guide)", kSpec,
                   run_calibrate);

}  // namespace
