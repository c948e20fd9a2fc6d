// intentbody doctor: is body tracking going to work in an OpenXR app on this machine, and if not,
// what to change. Checks, in the order an app meets them:
//   runtime    the active runtime the loader will use (XR_RUNTIME_JSON, else active_runtime.json
//              in the XDG config folders, then /etc) and its library
//   layer      the implicit-layer manifests of this layer in the loader's folders, the library
//              each names, and the manifest's disable variable
//   config     the config the layer will read (as the layer reads it, from beside the manifest's
//              library), every key with its value, and what is wrong with it
//   model      the model that config names: loaded as the layer loads it, and its frame cost
//   loader     an instance created through the loader with the layer's extensions: the loader
//              finds and loads the layer, and which extensions the layer serves or the runtime has
// Exit status 0 when body tracking will work, 1 otherwise; each problem line says what to do.
// Linux folders only (on Windows the loader reads the registry: not checked here).
#include <openxr/openxr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "layer/api.h"
#include "layer/config.h"

namespace {

using namespace intentbody;
namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kLayerName = "XR_APILAYER_INTENTBODY_full_body";

struct Report {
    int problems = 0;
    void ok(const char* part, const std::string& what) { std::printf("%-9s ok       %s\n", part, what.c_str()); }
    void note(const char* part, const std::string& what) { std::printf("%-9s note     %s\n", part, what.c_str()); }
    void bad(const char* part, const std::string& what, const std::string& fix) {
        ++problems;
        std::printf("%-9s PROBLEM  %s\n          fix: %s\n", part, what.c_str(), fix.c_str());
    }
    void detail(const std::string& line) { std::printf("                   %s\n", line.c_str()); }
};

std::string env_or(const char* name, const std::string& fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : fallback;
}

std::vector<std::string> split_paths(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    for (std::string p; std::getline(ss, p, ':');)
        if (!p.empty()) out.push_back(p);
    return out;
}

bool read_json(const fs::path& path, json* out) {
    std::ifstream f(path);
    if (!f) return false;
    try {
        *out = json::parse(f);
        return true;
    } catch (const json::exception&) {
        return false;
    }
}

// A manifest's library_path: relative to the manifest's folder when it has a folder part; a bare
// name is for the system's library search.
std::string resolve_library(const fs::path& manifest, const std::string& library) {
    if (library.find('/') == std::string::npos) return library;
    const fs::path p(library);
    return (p.is_absolute() ? p : manifest.parent_path() / p).lexically_normal().string();
}

bool library_present(const std::string& lib) { return lib.find('/') == std::string::npos || fs::is_regular_file(lib); }

// The loader's folders for `sub` (openxr/1/...), in its search order on Linux.
std::vector<fs::path> loader_folders(const std::string& sub) {
    const std::string home = env_or("HOME", "");
    std::vector<std::string> bases = {env_or("XDG_CONFIG_HOME", home.empty() ? "" : home + "/.config")};
    for (const std::string& d : split_paths(env_or("XDG_CONFIG_DIRS", "/etc/xdg"))) bases.push_back(d);
    bases.push_back("/etc");
    const bool layers = sub.find("api_layers") != std::string::npos;
    if (layers) {
        bases.push_back(env_or("XDG_DATA_HOME", home.empty() ? "" : home + "/.local/share"));
        for (const std::string& d : split_paths(env_or("XDG_DATA_DIRS", "/usr/local/share:/usr/share"))) bases.push_back(d);
    }
    std::vector<fs::path> out;
    for (const std::string& b : bases)
        if (!b.empty()) out.push_back(fs::path(b) / sub);
    return out;
}

void check_runtime(Report& r) {
    fs::path manifest;
    std::string how;
    if (const char* env = std::getenv("XR_RUNTIME_JSON"); env && *env) {
        manifest = env;
        how = "XR_RUNTIME_JSON";
    } else {
        for (const fs::path& d : loader_folders("openxr/1"))
            if (fs::is_regular_file(d / "active_runtime.json")) {
                manifest = d / "active_runtime.json";
                how = "the active runtime";
                break;
            }
    }
    if (manifest.empty()) {
        r.bad("runtime", "no OpenXR runtime is set (no XR_RUNTIME_JSON, no openxr/1/active_runtime.json in ~/.config, /etc/xdg or /etc)",
              "install and start a runtime (Monado, SteamVR) or set XR_RUNTIME_JSON to its manifest");
        return;
    }
    json j;
    if (!read_json(manifest, &j) || !j.contains("runtime") || !j["runtime"].contains("library_path") ||
        !j["runtime"]["library_path"].is_string()) {
        r.bad("runtime", manifest.string() + " (" + how + ") is not a runtime manifest (runtime.library_path)",
              "reinstall the runtime or point XR_RUNTIME_JSON at its manifest");
        return;
    }
    const std::string lib = resolve_library(manifest, j["runtime"]["library_path"].get<std::string>());
    const std::string name = j["runtime"].value("name", std::string("(unnamed)"));
    if (!library_present(lib))
        r.bad("runtime", manifest.string() + " names " + lib + ", which does not exist", "reinstall the runtime");
    else
        r.ok("runtime", name + ": " + manifest.string() + " (" + how + "), library " + lib);
}

struct LayerFound {
    std::string library;  // of the first manifest ("" when none)
    std::string disable = "DISABLE_XR_APILAYER_INTENTBODY_full_body";  // its disable_environment
};

// The layer's manifests the loader will see.
LayerFound check_layer(Report& r) {
    std::vector<std::pair<fs::path, std::string>> found;  // manifest, library
    LayerFound out;
    bool have_disable = false;
    for (const fs::path& d : loader_folders("openxr/1/api_layers/implicit.d")) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(d, ec))
            if (e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files) {
            json j;
            if (!read_json(f, &j) || !j.contains("api_layer") || j["api_layer"].value("name", std::string()) != kLayerName)
                continue;
            found.emplace_back(f, resolve_library(f, j["api_layer"].value("library_path", std::string())));
            if (!have_disable && j["api_layer"].contains("disable_environment")) {
                out.disable = j["api_layer"].value("disable_environment", out.disable);
                have_disable = true;
            }
        }
    }
    if (found.empty()) {
        r.bad("layer", std::string("no implicit-layer manifest of ") + kLayerName + " in the loader's folders",
              "install the package (or `cmake --install`), or put the build's share/ on XDG_DATA_DIRS");
        return out;
    }
    for (size_t i = 0; i < found.size(); ++i) {
        const auto& [manifest, lib] = found[i];
        if (i > 0) {
            r.note("layer", "another manifest of the layer, not used (the loader takes the first): " + manifest.string());
            continue;
        }
        if (!library_present(lib)) r.bad("layer", manifest.string() + " names " + lib + ", which does not exist", "reinstall the layer");
        else r.ok("layer", manifest.string() + ", library " + lib);
    }
    if (std::getenv(out.disable.c_str()))
        r.bad("layer", out.disable + " is set: the loader skips the layer in every app started from here", "unset " + out.disable);
    out.library = found.front().second;
    return out;
}

layer::Config check_config(Report& r, const std::string& library) {
    std::vector<std::string> messages;
    const layer::Config cfg = layer::load_layer_config(library.find('/') == std::string::npos ? "" : library, &messages);
    r.ok("config", cfg.source.empty() ? std::string("no config file: the built-in defaults")
                                      : cfg.source + (std::getenv("INTENTBODY_CONFIG") ? " (INTENTBODY_CONFIG)" : ""));
    for (const auto& [key, value] : layer::describe_config(cfg)) r.detail(key + " = " + value);
    for (const std::string& m : messages) r.bad("config", m, "correct the config file");
    return cfg;
}

// One model the layer will run (`key` names its config key), in its mode.
void check_model(Report& r, const layer::Config& cfg, const std::string& path, const char* key, bool seated) {
    if (path.empty()) return;  // check_config said why
    try {
        EstimatorOptions eo = cfg.estimator;
        eo.seated = seated;
        Estimator est(load_model(path), eo);
        const double rate = est.frame_rate_hz();
        BodyFrame f;
        std::vector<double> us;
        for (int k = 0; k < 300; ++k) {
            const double t = k / rate;
            TrackingSample s;
            s.t = t;
            s.head.position = Eigen::Vector3f(0.05f * float(std::sin(1.7 * t)), 1.6f, 0.f);
            s.left.position = Eigen::Vector3f(-0.3f, 1.1f + 0.2f * float(std::sin(2.0 * t)), -0.3f);
            s.right.position = Eigen::Vector3f(0.3f, 1.1f, -0.3f + 0.1f * float(std::sin(1.3 * t)));
            s.flags = kAllValid;
            const auto a = std::chrono::steady_clock::now();
            est.push(s, &f);
            if (k >= 50) us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
        }
        std::nth_element(us.begin(), us.begin() + std::ptrdiff_t(us.size() / 2), us.end());
        char line[512];
        std::snprintf(line, sizeof line, "%s: %.1f MB of weights, %.0f Hz, %s weights, %s kernels (this CPU runs %s): %.1f us per frame (median of %zu)",
                      path.c_str(), double(est.weight_bytes()) / 1e6, rate, storage_name(cfg.estimator.storage),
                      kernel_name(est.kernels()), kernel_name(cpu_kernel_level()), us[us.size() / 2], us.size());
        r.ok("model", line);
    } catch (const std::exception& e) {
        r.bad("model", "cannot load " + path + ": " + e.what(),
              std::string("set \"") + key + "\" to a model file (or leave it out for the shipped one)");
    }
}

// The instance extensions the loader lists (the runtime's and the implicit layers'); the result of
// the call that failed, else XR_SUCCESS.
XrResult loader_extensions(std::vector<std::string>* out) {
    uint32_t n = 0;
    XrResult res = xrEnumerateInstanceExtensionProperties(nullptr, 0, &n, nullptr);
    if (XR_FAILED(res)) return res;
    std::vector<XrExtensionProperties> props(n, {XR_TYPE_EXTENSION_PROPERTIES});
    res = xrEnumerateInstanceExtensionProperties(nullptr, n, &n, props.data());
    if (XR_FAILED(res)) return res;
    for (uint32_t i = 0; i < n; ++i) out->emplace_back(props[i].extensionName);
    return XR_SUCCESS;
}

void check_loader(Report& r, const layer::Config& cfg, const std::string& disable) {
    std::vector<std::string> with, runtime_only;
    if (const XrResult res = loader_extensions(&with); XR_FAILED(res)) {
        r.bad("loader", "the loader cannot list instance extensions (XrResult " + std::to_string(int(res)) + "): it loads no runtime",
              "see the runtime line above");
        return;
    }
    {
        const char* was = std::getenv(disable.c_str());
        const std::string saved = was ? was : "";
        ::setenv(disable.c_str(), "1", 1);
        loader_extensions(&runtime_only);
        if (was) ::setenv(disable.c_str(), saved.c_str(), 1);
        else ::unsetenv(disable.c_str());
    }
    auto has = [](const std::vector<std::string>& v, const std::string& e) { return std::find(v.begin(), v.end(), e) != v.end(); };
    std::vector<const char*> enable;
    for (const layer::LayerExtension& e : layer::kLayerExtensions) {
        const bool wanted = std::find(cfg.extensions.begin(), cfg.extensions.end(), e.name) != cfg.extensions.end();
        if (has(runtime_only, e.name))
            r.note("loader", std::string(e.name) + ": the runtime has its own; " +
                                 (cfg.override_runtime_body_tracking && wanted ? "the layer serves its own instead (override_runtime_body_tracking)"
                                                                               : "it is passed through"));
        else if (!wanted)
            r.note("loader", std::string(e.name) + ": not served (the config's \"extensions\" leaves it out)");
        else if (has(with, e.name))
            r.ok("loader", std::string(e.name) + ": served by the layer");
        if (has(with, e.name)) enable.push_back(e.name);
    }
    if (enable.empty()) {
        r.bad("loader", "the loader lists none of the layer's extensions: it does not find the layer (or the layer is disabled)",
              "see the layer line above");
        return;
    }
    // An instance through the loader: proves the loader loads the layer library and the runtime answers.
    if (!std::getenv("INTENTBODY_LOG")) ::setenv("INTENTBODY_LOG", "warn", 1);  // the layer's info lines are not the report
    XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
    std::strcpy(ci.applicationInfo.applicationName, "intentbody-doctor");
    ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    ci.enabledExtensionCount = uint32_t(enable.size());
    ci.enabledExtensionNames = enable.data();
    XrInstance inst = XR_NULL_HANDLE;
    const XrResult res = xrCreateInstance(&ci, &inst);
    if (XR_FAILED(res)) {
        r.bad("loader", "xrCreateInstance with the layer's extensions failed (XrResult " + std::to_string(int(res)) + ")",
              "start the runtime; run an app with XR_LOADER_DEBUG=all to see why the loader refuses");
        return;
    }
    XrInstanceProperties ip{XR_TYPE_INSTANCE_PROPERTIES};
    xrGetInstanceProperties(inst, &ip);
    r.ok("loader", std::string("an instance with the layer's extensions, on ") + ip.runtimeName + " " +
                       std::to_string(XR_VERSION_MAJOR(ip.runtimeVersion)) + "." + std::to_string(XR_VERSION_MINOR(ip.runtimeVersion)) +
                       "." + std::to_string(XR_VERSION_PATCH(ip.runtimeVersion)));
    xrDestroyInstance(inst);
}

const cli::Spec kSpec{
    .name = "doctor",
    .options = {},
    .about =
        "  Checks what an OpenXR app on this machine needs for body tracking through the layer: the\n"
        "  runtime, the layer's manifest and library, its config (every key), the model and its frame\n"
        "  cost, and an instance through the loader with the layer's extensions. Exit status 1 when\n"
        "  anything is wrong; each problem says what to change.\n",
};

int run_doctor(const cli::Parsed&) {
    Report r;
    check_runtime(r);
    const LayerFound layer = check_layer(r);
    const layer::Config cfg = check_config(r, layer.library);
    if (cfg.auto_mode) {
        check_model(r, cfg, cfg.seated_model, "seated_model", true);
        check_model(r, cfg, cfg.standing_model, "standing_model", false);
    } else {
        check_model(r, cfg, cfg.model, "model", cfg.estimator.seated);
    }
    check_loader(r, cfg, layer.disable);
    std::printf("%s\n", r.problems ? (std::to_string(r.problems) + " problem(s): body tracking will not work as configured").c_str()
                                    : "body tracking will work in OpenXR apps started from this environment");
    return r.problems ? 1 : 0;
}

INTENTBODY_COMMAND("check the runtime, layer, config and model an app will use", kSpec, run_doctor);

}  // namespace
