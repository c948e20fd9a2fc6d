// intentbody calibrate --recording REC.csv [--config CONFIG.json] [--json]
// The user's height from a recording of them standing upright and still, looking ahead
// (motion/calibration.h); --config writes it to a layer config file as "user_height_m".
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "cli.h"
#include "motion/calibration.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "calibrate",
    .options = {
        cli::text("--recording", "REC.csv", "a recording of you standing upright and still").needed(),
        cli::text("--config", "CONFIG.json",
                  "set \"user_height_m\" in that layer config file (created when missing; other keys kept)"),
        cli::flag("--json", "print the result as a JSON object"),
    },
    .about =
        "  Measures your height for the layer's user_height_m. Run any app with the layer recording\n"
        "  (INTENTBODY_RECORD=REC.csv, or \"record\" in the config) and stand upright and still, looking\n"
        "  straight ahead, for a few seconds (3 or more); pass that recording. The stillest 1.5 s gives\n"
        "  the headset height.\n",
};

int run_calibrate(const cli::Parsed& args) {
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

INTENTBODY_COMMAND("measure the user's height from a standing recording", kSpec, run_calibrate);

}  // namespace
