// Runs the test app (or any OpenXR app) through the real loader against the mock runtime, with
// the layer as an *implicit* layer found by the loader's XDG_DATA_DIRS search in the build tree,
// or without it, in a hermetic environment (HOME and XDG dirs point into a temp dir).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "estimator/recording.h"
#include "support/process.h"

namespace testing_support {

struct AppRun {
    bool with_layer = true;
    bool validation = false;     // stack XR_APILAYER_LUNARG_core_validation (explicit, below ours)
    bool disable_layer = false;  // DISABLE_XR_APILAYER_INTENTBODY_full_body=1
    std::string mock_config = R"({"paced": false})";
    std::string layer_config;    // JSON; "" = {"record": "<dir>/recording.csv"}
    std::vector<std::string> args;  // extra test-app arguments
    std::map<std::string, std::string> env;  // extra environment
};

struct AppResult {
    ProcessResult process;
    std::string dir;        // the run's temp dir
    std::string output;     // what the test app printed to its --out file
    std::string recording;  // path of the layer's recording (may not exist)
};

std::string build_dir();
std::string source_dir();
// Mesa's software Vulkan driver (hello_xr's graphics here): its ICD file, "" when not installed.
std::string lavapipe_icd();
// Runs `argv0` (default: the test app) once; `tag` names the temp dir.
AppResult run_app(const AppRun& run, const std::string& tag, const std::vector<std::string>& argv = {});

// The app output without lines the layer legitimately changes (extensions it advertises).
std::string without_layer_extensions(const std::string& output);
// "frame N session S time T" lines -> T in frame order.
std::vector<long long> frame_times(const std::string& output);
// The XrTime of the recording's t = 0 (comment "xr_time_origin_ns=").
long long recording_origin_ns(const intentbody::Recording& rec);

}  // namespace testing_support
