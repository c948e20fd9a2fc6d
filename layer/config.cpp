#include "layer/config.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimator/file_path.h"
#include "layer/platform.h"

#ifndef INTENTBODY_DEFAULT_CONFIG
#define INTENTBODY_DEFAULT_CONFIG ""
#endif
#ifndef INTENTBODY_INSTALLED_MODELS
#define INTENTBODY_INSTALLED_MODELS ""
#endif
#ifndef INTENTBODY_SOURCE_MODELS
#define INTENTBODY_SOURCE_MODELS ""
#endif

namespace intentbody::layer {
namespace {

using nlohmann::json;

// "A, B, C": the extensions the layer implements (layer/api.h); a name outside these is a config error.
std::string known_extension_list() {
    std::string list;
    for (const LayerExtension& e : kLayerExtensions) list += (list.empty() ? "" : ", ") + std::string(e.name);
    return list;
}

struct Reader {
    const json& doc;
    const std::string& name;
    std::vector<std::string>* messages;

    void bad(const std::string& key, const std::string& expected, const json& found) const {
        if (messages)
            messages->push_back(name + ": key \"" + key + "\" must be " + expected + " (found " + found.dump() +
                                "); using the default");
    }
    const json* get(const char* key) const {
        auto it = doc.find(key);
        return it == doc.end() ? nullptr : &*it;
    }
    void string(const char* key, const json& v, std::string* out) const {
        if (v.is_string()) *out = v.get<std::string>();
        else bad(key, "a string", v);
    }
    void number(const char* key, const json& v, double lo, double hi, float* out) const {
        if (v.is_number() && v.get<double>() >= lo && v.get<double>() <= hi) *out = float(v.get<double>());
        else bad(key, "a number in [" + trim(lo) + ", " + trim(hi) + "]", v);
    }
    // A number in [lo, hi] (`unit` follows the range in the message), or the string "auto".
    enum class NumberOrAuto { kNumber, kAuto, kBad };
    NumberOrAuto number_or_auto(const char* key, const json& v, double lo, double hi, const char* unit, float* out) const {
        if (v == "auto") return NumberOrAuto::kAuto;
        if (v.is_number() && v.get<double>() >= lo && v.get<double>() <= hi) {
            *out = float(v.get<double>());
            return NumberOrAuto::kNumber;
        }
        bad(key, "a number in [" + trim(lo) + ", " + trim(hi) + "]" + unit + " or \"auto\"", v);
        return NumberOrAuto::kBad;
    }
    void boolean(const char* key, const json& v, bool* out) const {
        if (v.is_boolean()) *out = v.get<bool>();
        else bad(key, "true or false", v);
    }
    static std::string trim(double x) {
        std::ostringstream s;
        s << x;
        return s.str();
    }
};

// Every config key: its name, how it is read into the config (range checks and messages in
// Reader) and how its value is shown (intentbody doctor). Read in this order; a new option is one
// field (Config or EstimatorOptions) and one row.
std::string num(double x) { return Reader::trim(x); }
std::string yes(bool b) { return b ? "true" : "false"; }
std::string or_none(const std::string& s, const char* none) { return s.empty() ? none : s; }
struct Key {
    const char* name;
    void (*read)(const Reader& r, const json& v, Config* cfg);
    std::string (*show)(const Config& c);
};
const Key kKeys[] = {
    {"record", [](const Reader& r, const json& v, Config* c) { r.string("record", v, &c->record); },
     [](const Config& c) { return or_none(c.record, "(off)"); }},
    {"log_level",
     [](const Reader& r, const json& v, Config* c) {
         const auto level = v.is_string() ? parse_log_level(v.get<std::string>()) : std::nullopt;
         if (level) c->log_level = *level;
         else r.bad("log_level", "one of the strings \"error\", \"warn\", \"info\", \"debug\"", v);
     },
     [](const Config& c) { return std::string(log_level_name(c.log_level)); }},
    {"log_file", [](const Reader& r, const json& v, Config* c) { r.string("log_file", v, &c->log_file); },
     [](const Config& c) { return or_none(c.log_file, "(stderr only)"); }},
    {"model", [](const Reader& r, const json& v, Config* c) { r.string("model", v, &c->model); },
     [](const Config& c) { return or_none(c.model, "(none)"); }},
    {"live_view", [](const Reader& r, const json& v, Config* c) { r.boolean("live_view", v, &c->live_view); },
     [](const Config& c) { return yes(c.live_view); }},
    {"live_view_port",
     [](const Reader& r, const json& v, Config* c) {
         if (v.is_number_integer()) r.number("live_view_port", v, 1024, 65535, &c->live_view_port);
         else r.bad("live_view_port", "an integer in [1024, 65535]", v);
     },
     [](const Config& c) { return num(c.live_view_port); }},
    {"deterministic", [](const Reader& r, const json& v, Config* c) { r.boolean("deterministic", v, &c->deterministic); },
     [](const Config& c) { return yes(c.deterministic); }},
    {"adaptation", [](const Reader& r, const json& v, Config* c) { r.string("adaptation", v, &c->adaptation); },
     [](const Config& c) { return or_none(c.adaptation, "(none)"); }},
    {"mode",
     [](const Reader& r, const json& v, Config* c) {
         if (v.is_string() && (v == "auto" || v == "seated-intent" || v == "standing-direct")) {
             c->auto_mode = v == "auto";
             c->estimator.seated = v != "standing-direct";
         } else {
             r.bad("mode", "one of the strings \"auto\", \"seated-intent\", \"standing-direct\"", v);
         }
     },
     [](const Config& c) { return std::string(c.auto_mode ? "auto" : c.estimator.seated ? "seated-intent" : "standing-direct"); }},
    {"seated_model", [](const Reader& r, const json& v, Config* c) { r.string("seated_model", v, &c->seated_model); },
     [](const Config& c) { return or_none(c.seated_model, "(none)"); }},
    {"standing_model", [](const Reader& r, const json& v, Config* c) { r.string("standing_model", v, &c->standing_model); },
     [](const Config& c) { return or_none(c.standing_model, "(none)"); }},
    {"user_height_m",
     [](const Reader& r, const json& v, Config* c) {
         switch (r.number_or_auto("user_height_m", v, 0.5, 3.0, " (metres)", &c->estimator.user_height_m)) {
             case Reader::NumberOrAuto::kAuto:
                 c->estimator.user_height_m = kDefaultUserHeightM;
                 c->estimator.auto_height = true;
                 break;
             case Reader::NumberOrAuto::kNumber: c->estimator.auto_height = false; break;
             case Reader::NumberOrAuto::kBad: break;
         }
     },
     [](const Config& c) {
         return c.estimator.auto_height ? "auto (" + num(c.estimator.user_height_m) + " until measured standing)"
                                        : num(c.estimator.user_height_m);
     }},
    {"weights",
     [](const Reader& r, const json& v, Config* c) {
         if (!v.is_string() || !(v == "fp32" || v == "bf16" || v == "int8") ||
             !parse_storage(v.get<std::string>(), &c->estimator.storage))
             r.bad("weights", "one of the strings \"fp32\", \"bf16\", \"int8\"", v);
     },
     [](const Config& c) { return std::string(storage_name(c.estimator.storage)); }},
    {"kernels",
     [](const Reader& r, const json& v, Config* c) {
         if (!v.is_string() || !parse_kernel(v.get<std::string>(), &c->estimator.kernels))
             r.bad("kernels", "one of the strings \"auto\", \"generic\", \"avx2\", \"avx512\", \"avx512-vnni\"", v);
     },
     [](const Config& c) { return std::string(kernel_name(c.estimator.kernels)); }},
    {"smoothing",
     [](const Reader& r, const json& v, Config* c) {
         if (r.number_or_auto("smoothing", v, 0.0, 1.0, "", &c->estimator.smoothing) == Reader::NumberOrAuto::kAuto)
             c->estimator.smoothing = kModeSmoothing;
     },
     [](const Config& c) {
         return c.estimator.smoothing >= 0.f ? num(c.estimator.smoothing)
                                             : "auto (" + num(kSeatedSmoothing) + " seated, " + num(kStandingSmoothing) + " standing)";
     }},
    {"foot_lock", [](const Reader& r, const json& v, Config* c) { r.boolean("foot_lock", v, &c->estimator.foot_lock); },
     [](const Config& c) { return yes(c.estimator.foot_lock); }},
    {"still_feet", [](const Reader& r, const json& v, Config* c) { r.boolean("still_feet", v, &c->estimator.still_feet); },
     [](const Config& c) { return yes(c.estimator.still_feet); }},
    {"still_body", [](const Reader& r, const json& v, Config* c) { r.number("still_body", v, 0.0, 1.0, &c->estimator.still_body); },
     [](const Config& c) { return num(c.estimator.still_body); }},
    {"elbow_from_hand",
     [](const Reader& r, const json& v, Config* c) { r.number("elbow_from_hand", v, 0.0, 1.0, &c->estimator.elbow_from_hand); },
     [](const Config& c) { return num(c.estimator.elbow_from_hand); }},
    {"extensions",
     [](const Reader& r, const json& v, Config* c) {
         bool ok = v.is_array();
         std::vector<std::string> names;
         if (ok) {
             for (const auto& e : v) {
                 const bool known = e.is_string() && find_layer_extension(e.get<std::string>().c_str());
                 if (!known) ok = false;
                 else names.push_back(e.get<std::string>());
             }
         }
         if (ok) c->extensions = names;
         else r.bad("extensions", "an array of extension names from " + known_extension_list(), v);
     },
     [](const Config& c) {
         std::string list;
         for (const std::string& e : c.extensions) list += (list.empty() ? "" : ", ") + e;
         return or_none(list, "(none)");
     }},
    {"override_runtime_body_tracking",
     [](const Reader& r, const json& v, Config* c) {
         r.boolean("override_runtime_body_tracking", v, &c->override_runtime_body_tracking);
     },
     [](const Config& c) { return yes(c.override_runtime_body_tracking); }},
};

}  // namespace

Config parse_config(const std::string& text, const std::string& name, const std::string& base_dir,
                    std::vector<std::string>* out_messages) {
    Config cfg;
    cfg.source = name;
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::exception& e) {
        // parse_error, but also out_of_range (a number beyond double's range, "1e400"): any of
        // them is a bad file, never a failed xrCreateInstance.
        if (out_messages)
            out_messages->push_back(name + ": not valid JSON (" + e.what() + "); using all defaults");
        return cfg;
    }
    if (!doc.is_object()) {
        if (out_messages) out_messages->push_back(name + ": expected a JSON object at the top level; using all defaults");
        return cfg;
    }
    const Reader r{doc, name, out_messages};
    std::string known;
    for (const Key& k : kKeys) known += (known.empty() ? "" : ", ") + std::string(k.name);
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        bool is_known = false;
        for (const Key& k : kKeys) is_known = is_known || it.key() == k.name;
        if (!is_known && it.key().rfind("_", 0) != 0 && out_messages)  // "_comment"-style keys are allowed
            out_messages->push_back(name + ": unknown key \"" + it.key() + "\" ignored (known: " + known + ")");
    }
    for (const Key& k : kKeys)
        if (const json* v = r.get(k.name)) k.read(r, *v, &cfg);
    // A config that names a "model" and no "mode" means that model, seated (as before "auto").
    if (!r.get("mode") && !cfg.model.empty()) cfg.auto_mode = false;
    cfg.record = platform::resolve_path(base_dir, cfg.record);
    cfg.log_file = platform::resolve_path(base_dir, cfg.log_file);
    cfg.model = platform::resolve_path(base_dir, cfg.model);
    cfg.adaptation = platform::resolve_path(base_dir, cfg.adaptation);
    cfg.seated_model = platform::resolve_path(base_dir, cfg.seated_model);
    cfg.standing_model = platform::resolve_path(base_dir, cfg.standing_model);
    return cfg;
}

Config load_config_file(const std::string& path, std::vector<std::string>* out_messages) {
    std::ifstream f(path_from_utf8(path), std::ios::binary);
    if (!f) {
        if (out_messages) out_messages->push_back(path + ": cannot open the config file; using all defaults");
        Config cfg;
        cfg.source = "";
        return cfg;
    }
    std::ostringstream ss;
    ss << f.rdbuf();
    return parse_config(ss.str(), path, platform::directory_of(path), out_messages);
}

std::string find_config_path(const std::string& lib) {
    if (auto env = platform::get_env("INTENTBODY_CONFIG"); env && !env->empty()) return *env;
    if (!lib.empty()) {
        const std::string beside = platform::resolve_path(platform::directory_of(lib), "intentbody.json");
        if (platform::file_exists(beside)) return beside;
    }
    const std::string built_in = INTENTBODY_DEFAULT_CONFIG;
    if (!built_in.empty() && platform::file_exists(built_in)) return built_in;
    return {};
}

static std::string shipped_model(const std::string& lib, bool seated, std::string* searched) {
    const std::string file = seated ? "seated-intent.safetensors" : "standing-direct.safetensors";
    std::vector<std::string> dirs;
    if (!lib.empty() && std::string(INTENTBODY_INSTALLED_MODELS).size())
        dirs.push_back(platform::resolve_path(platform::directory_of(lib), INTENTBODY_INSTALLED_MODELS));
    if (std::string(INTENTBODY_SOURCE_MODELS).size()) dirs.push_back(INTENTBODY_SOURCE_MODELS);
    for (const std::string& d : dirs) {
        const std::string p = platform::resolve_path(d, file);
        if (searched) *searched += (searched->empty() ? "" : ", ") + p;
        if (platform::file_exists(p)) return p;
    }
    return {};
}

Config load_layer_config(const std::string& layer_library, std::vector<std::string>* out_messages) {
    const std::string path = find_config_path(layer_library);
    Config cfg = path.empty() ? Config{} : load_config_file(path, out_messages);
    // A model not set: the mode's shipped one, or a warning that says what to set.
    auto find_shipped = [&](std::string* model, bool seated, const char* key) {
        if (!model->empty()) return;
        std::string searched;
        *model = shipped_model(layer_library, seated, &searched);
        if (out_messages && model->empty())  // found: the config line names the model used
            out_messages->push_back(std::string("no \"") + key + "\" set and no shipped " +
                                    (seated ? "seated-intent" : "standing-direct") + " model found (" +
                                    (searched.empty() ? "no models folder known" : "looked for " + searched) +
                                    "): bodies stay inactive; set \"" + key + "\" to a .safetensors file");
    };
    if (cfg.auto_mode) {
        if (out_messages && !cfg.model.empty())
            out_messages->push_back("\"model\" is for \"mode\" \"seated-intent\" or \"standing-direct\"; in \"auto\" "
                                    "mode \"seated_model\" and \"standing_model\" name the models: \"model\" ignored");
        find_shipped(&cfg.seated_model, true, "seated_model");
        find_shipped(&cfg.standing_model, false, "standing_model");
    } else {
        find_shipped(&cfg.model, cfg.estimator.seated, "model");
    }
    if (auto rec = platform::get_env("INTENTBODY_RECORD"); rec && !rec->empty()) cfg.record = *rec;
    if (auto det = platform::get_env("INTENTBODY_DETERMINISTIC"); det && !det->empty()) {
        if (*det == "1" || *det == "0") cfg.deterministic = *det == "1";
        else if (out_messages)
            out_messages->push_back("INTENTBODY_DETERMINISTIC is \"" + *det + "\", expected 1 or 0; ignored");
    }
    if (auto lvl = platform::get_env("INTENTBODY_LOG"); lvl && !lvl->empty()) {
        if (auto level = parse_log_level(*lvl)) cfg.log_level = *level;
        else if (out_messages)
            out_messages->push_back("INTENTBODY_LOG is \"" + *lvl + "\", expected error, warn, info or debug; ignored");
    }
    return cfg;
}

std::vector<std::pair<std::string, std::string>> describe_config(const Config& cfg) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const Key& k : kKeys) out.emplace_back(k.name, k.show(cfg));
    return out;
}

}  // namespace intentbody::layer
