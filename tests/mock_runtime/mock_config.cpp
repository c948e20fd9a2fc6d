#include "mock_config.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mock {

Config load_config(std::vector<std::string>* out_errors) {
    Config cfg;
    const char* path = std::getenv("INTENTBODY_MOCK_CONFIG");
    if (!path || !*path) return cfg;
    std::ifstream f(path);
    if (!f) {
        out_errors->push_back(std::string(path) + ": cannot open INTENTBODY_MOCK_CONFIG");
        return cfg;
    }
    std::ostringstream ss;
    ss << f.rdbuf();
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(ss.str());
    } catch (const std::exception& e) {
        out_errors->push_back(std::string(path) + ": not valid JSON: " + e.what());
        return cfg;
    }
    const std::filesystem::path base = std::filesystem::path(path).parent_path();
    auto bad = [&](const char* key, const char* expected) {
        out_errors->push_back(std::string(path) + ": key \"" + key + "\" must be " + expected);
    };
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& k = it.key();
        const auto& v = it.value();
        if (k == "script") {
            if (!v.is_string()) bad("script", "a string");
            else if (!v.get<std::string>().empty()) {
                std::filesystem::path p = v.get<std::string>();
                cfg.script = (p.is_absolute() ? p : base / p).string();
            }
        } else if (k == "rate_hz") {
            if (!v.is_number() || v.get<double>() <= 0 || v.get<double>() > 1000) bad("rate_hz", "a number in (0, 1000]");
            else cfg.rate_hz = v.get<double>();
        } else if (k == "paced") {
            if (!v.is_boolean()) bad("paced", "true or false");
            else cfg.paced = v.get<bool>();
        } else if (k == "display_time") {
            if (!v.is_boolean()) bad("display_time", "true or false");
            else cfg.display_time = v.get<bool>();
        } else if (k == "loop") {
            if (!v.is_boolean()) bad("loop", "true or false");
            else cfg.loop = v.get<bool>();
        } else if (k == "exit_after_frames") {
            if (!v.is_number_integer() || v.get<long>() < 0) bad("exit_after_frames", "an integer >= 0");
            else cfg.exit_after_frames = v.get<long>();
        } else if (k == "extensions") {
            if (!v.is_array()) bad("extensions", "an array of strings");
            else
                for (const auto& e : v)
                    if (e.is_string()) cfg.extensions.push_back(e.get<std::string>());
                    else bad("extensions", "an array of strings");
        } else if (k == "interaction_profile") {
            if (!v.is_string()) bad("interaction_profile", "a string");
            else cfg.interaction_profile = v.get<std::string>();
        } else if (k == "has_stage") {
            if (!v.is_boolean()) bad("has_stage", "true or false");
            else cfg.has_stage = v.get<bool>();
        } else if (k == "trace") {
            if (!v.is_string()) bad("trace", "a string");
            else cfg.trace = v.get<std::string>();
        } else if (k == "log") {
            if (!v.is_string()) bad("log", "a string");
            else cfg.log = v.get<std::string>();
        } else if (k.rfind("_", 0) != 0) {
            out_errors->push_back(std::string(path) + ": unknown key \"" + k + "\" ignored");
        }
    }
    return cfg;
}

}  // namespace mock
