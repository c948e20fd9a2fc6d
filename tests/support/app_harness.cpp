#include "support/app_harness.h"

#include <cstdlib>
#include <sstream>

namespace testing_support {

std::string build_dir() { return INTENTBODY_BINARY_DIR; }
std::string source_dir() { return INTENTBODY_SOURCE_DIR; }

std::string lavapipe_icd() {
    for (const char* p : {"/usr/share/vulkan/icd.d/lvp_icd.x86_64.json", "/usr/share/vulkan/icd.d/lvp_icd.json"})
        if (exists(p)) return p;
    return "";
}

AppResult run_app(const AppRun& run, const std::string& tag, const std::vector<std::string>& argv) {
    AppResult res;
    res.dir = make_temp_dir(tag);
    const std::string b = build_dir();
    write_text(res.dir + "/mock.json", run.mock_config);
    res.recording = res.dir + "/recording.csv";
    write_text(res.dir + "/layer.json",
               run.layer_config.empty() ? R"({"record": "recording.csv", "log_level": "info"})" : run.layer_config);
    const std::string empty = res.dir + "/empty";
    std::system(("mkdir -p " + empty + " " + res.dir + "/home").c_str());
    std::map<std::string, std::string> env = {
        {"HOME", res.dir + "/home"},
        {"XDG_CONFIG_DIRS", empty},
        {"XDG_CONFIG_HOME", empty},
        {"XDG_DATA_HOME", empty},
        // The 1.0.20 loader finds implicit layers under $XDG_DATA_DIRS/openxr/1/api_layers/implicit.d.
        {"XDG_DATA_DIRS", run.with_layer ? b + "/share" : empty},
        {"XR_RUNTIME_JSON", b + "/tests/mock_runtime/mock_runtime.json"},
        {"INTENTBODY_MOCK_CONFIG", res.dir + "/mock.json"},
        {"INTENTBODY_CONFIG", res.dir + "/layer.json"},
    };
    if (run.validation) {
        env["XR_ENABLE_API_LAYERS"] = "XR_APILAYER_LUNARG_core_validation";
        env["XR_API_LAYER_PATH"] = "/usr/share/openxr/1/api_layers/explicit.d";
    }
    if (run.disable_layer) env["DISABLE_XR_APILAYER_INTENTBODY_full_body"] = "1";
    for (const auto& [k, v] : run.env) env[k] = v;
#ifdef INTENTBODY_ASAN_RUNTIME
    // An app the project does not build (Khronos' hello_xr) is not linked with the ASan runtime,
    // which must come first in a process for the ASan-built layer to load in it: preloaded. The
    // app's own leaks and Mesa's are not the project's, so leak checking is off in that process
    // only (ASan's other checks stay on in the layer there); the layer's allocations are
    // leak-checked in the in-process tests and in the test app, which the project builds.
    if (!argv.empty()) {
        env["LD_PRELOAD"] = INTENTBODY_ASAN_RUNTIME;
        const char* options = std::getenv("ASAN_OPTIONS");
        env["ASAN_OPTIONS"] = std::string(options ? options : "") + ":detect_leaks=0";
    }
#endif
    std::vector<std::string> args = argv;
    if (args.empty()) {
        args = {b + "/tests/support/intentbody_test_app", "--out", res.dir + "/app.txt"};
        args.insert(args.end(), run.args.begin(), run.args.end());
    }
    res.process = run_process(args, env, res.dir);
    res.output = read_text(res.dir + "/app.txt");
    return res;
}

std::string without_layer_extensions(const std::string& output) {
    std::istringstream in(output);
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) {
        const bool layer_ext = line.rfind("ext XR_FB_body_tracking", 0) == 0 ||
                               line.rfind("ext XR_META_body_tracking", 0) == 0 ||
                               line.rfind("ext XR_HTC_body_tracking", 0) == 0;
        if (!layer_ext) out << line << "\n";
    }
    return out.str();
}

std::vector<long long> frame_times(const std::string& output) {
    std::vector<long long> t;
    std::istringstream in(output);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("frame ", 0) != 0) continue;
        const auto p = line.find(" time ");
        if (p != std::string::npos) t.push_back(std::stoll(line.substr(p + 6)));
    }
    return t;
}

long long recording_origin_ns(const intentbody::Recording& rec) {
    for (const auto& c : rec.comments)
        if (c.rfind("xr_time_origin_ns=", 0) == 0) return std::stoll(c.substr(18));
    return -1;
}

}  // namespace testing_support
