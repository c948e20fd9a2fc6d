// The layer's configuration: one JSON file (manifest/intentbody.json by default, or the file named
// by INTENTBODY_CONFIG), read once at instance creation. Every key is optional; a bad key is
// reported (naming the key and the expected type) and that key keeps its default, so a typo never
// stops the app. Relative paths resolve against the config file's folder.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "estimator/estimator.h"
#include "layer/api.h"
#include "layer/log.h"

namespace intentbody::layer {

struct Config {
    std::string record;               // CSV path for the input recording; "" = off
    LogLevel log_level = LogLevel::Info;
    std::string log_file;             // "" = stderr only
    std::string model;                // model file (.safetensors); "" = the mode's shipped model
                                      // (load_layer_config), none if it is not found
    // "mode": "auto" (the default): seated or standing decided from the headset
    // (estimator/mode_switch.h), with these two models ("" = the shipped ones; `model` is for the
    // fixed modes: a config with a "model" and no "mode" is seated-intent, as before "auto").
    bool auto_mode = true;
    std::string seated_model, standing_model;
    // The live view (layer/live_view.h): every served body also sent to 127.0.0.1:live_view_port.
    bool live_view = false;
    float live_view_port = 47800;
    // Replays and an app's own tests: every xrLocateBodyJoints* waits (up to 2 s) until the
    // estimator has read all input sampled so far and the estimator never skips input, so the same
    // input gives the same joints on any machine, however busy. It puts the estimator's time into the
    // app's frame: never for live use. Also set by INTENTBODY_DETERMINISTIC=1.
    bool deterministic = false;
    std::string adaptation;           // a user's adaptation of the model (`intentbody adapt`); "" = none.
                                      // Watched: a new one is picked up while the app runs.
    // Passed whole to the estimator (estimator/estimator.h). Keys: "mode" ("seated-intent" |
    // "standing-direct": seated; "auto": auto_mode), "user_height_m" (0.5 .. 3.0, or "auto", the
    // default: 1.70 m until measured from the headset while the user stands, auto_height), "weights"
    // ("fp32" | "bf16" | "int8": storage), "smoothing" (0 .. 1), "foot_lock", "still_feet"; the rest
    // keep the estimator's defaults.
    EstimatorOptions estimator{.user_height_m = kDefaultUserHeightM, .auto_height = true};
    // Body-tracking extensions the layer serves: names from layer/api.h kLayerExtensions, all by default.
    std::vector<std::string> extensions = layer_extension_names();
    // When the runtime has a body-tracking extension natively: false = pass it through untouched,
    // true = serve ours instead.
    bool override_runtime_body_tracking = false;

    std::string source;  // the file this came from ("" = built-in defaults)
};

// Parses JSON text. `name` is used in messages, `base_dir` for relative paths. Problems are
// appended to `out_messages` (one line each); the result always holds a usable config.
Config parse_config(const std::string& text, const std::string& name, const std::string& base_dir,
                    std::vector<std::string>* out_messages);
// Reads and parses `path`; a missing/unreadable file gives the defaults plus a message.
Config load_config_file(const std::string& path, std::vector<std::string>* out_messages);

// Where the layer at `layer_library` (its file; "" = unknown) reads its config: $INTENTBODY_CONFIG,
// else intentbody.json next to the library, else the source tree's manifest/intentbody.json
// (build-tree runs), else "" (defaults).
std::string find_config_path(const std::string& layer_library);
// find_config_path + load + the mode's shipped model (found from the library's folder) when no
// "model" is set + environment overrides (INTENTBODY_RECORD, INTENTBODY_DETERMINISTIC, INTENTBODY_LOG). The layer passes
// platform::this_library_path(); `intentbody doctor` the library its manifest names.
Config load_layer_config(const std::string& layer_library, std::vector<std::string>* out_messages);
// Every key with its value in `cfg`, in the order of the key table (what `intentbody doctor` shows).
std::vector<std::pair<std::string, std::string>> describe_config(const Config& cfg);

}  // namespace intentbody::layer
