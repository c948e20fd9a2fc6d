#include "mock_config.h"

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mock {
namespace {

struct FaultInfo {
    const char* name;
    FaultKind kind;
    bool has_frames;  // false: the fault is a loss, which does not end
};
constexpr FaultInfo kFaults[] = {
    {"locate_fails", FaultKind::kLocateFails, true},
    {"locate_untracked", FaultKind::kLocateUntracked, true},
    {"sync_fails", FaultKind::kSyncFails, true},
    {"head_lost", FaultKind::kHeadLost, true},
    {"time_back", FaultKind::kTimeBack, true},
    {"time_frozen", FaultKind::kTimeFrozen, true},
    {"flags_position_only", FaultKind::kFlagsPositionOnly, true},
    {"flags_without_tracked", FaultKind::kFlagsWithoutTracked, true},
    {"session_loss", FaultKind::kSessionLoss, false},
    {"instance_lost", FaultKind::kInstanceLost, false},
};

// One entry of "faults"; false with `why` when it is not one.
bool parse_fault(const nlohmann::json& e, Fault* out, std::string* why) {
    if (!e.is_object() || !e.contains("kind") || !e["kind"].is_string()) {
        *why = "must be an object with a string \"kind\"";
        return false;
    }
    const std::string kind = e["kind"].get<std::string>();
    const FaultInfo* info = nullptr;
    for (const FaultInfo& f : kFaults)
        if (kind == f.name) info = &f;
    if (!info) {
        *why = "unknown kind \"" + kind + "\"";
        return false;
    }
    out->kind = info->kind;
    for (auto it = e.begin(); it != e.end(); ++it) {
        const std::string& k = it.key();
        const auto& v = it.value();
        if (k == "kind") continue;
        if (k == "from_frame") {
            if (!v.is_number_integer() || v.get<long>() < 1) {
                *why = "\"from_frame\" must be an integer >= 1";
                return false;
            }
            out->from_frame = v.get<long>();
        } else if (k == "frames" && info->has_frames) {
            if (!v.is_number_integer() || v.get<long>() < 1) {
                *why = "\"frames\" must be an integer >= 1";
                return false;
            }
            out->frames = v.get<long>();
        } else if (k == "frames") {
            *why = "\"frames\" does not apply to " + kind + " (a loss does not end)";
            return false;
        } else {
            *why = "unknown key \"" + k + "\"";
            return false;
        }
    }
    if (!e.contains("from_frame")) {
        *why = "\"from_frame\" is missing";
        return false;
    }
    if (info->kind == FaultKind::kInstanceLost) out->frames = LONG_MAX - out->from_frame;
    return true;
}

}  // namespace

const char* fault_name(FaultKind kind) {
    for (const FaultInfo& f : kFaults)
        if (f.kind == kind) return f.name;
    return "?";
}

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
        } else if (k == "faults") {
            if (!v.is_array()) {
                bad("faults", "an array of {\"kind\", \"from_frame\", \"frames\"} objects");
                continue;
            }
            for (size_t i = 0; i < v.size(); ++i) {
                Fault fault;
                std::string why;
                if (parse_fault(v[i], &fault, &why)) cfg.faults.push_back(fault);
                else out_errors->push_back(std::string(path) + ": faults[" + std::to_string(i) + "] " + why + "; ignored");
            }
        } else if (k.rfind("_", 0) != 0) {
            out_errors->push_back(std::string(path) + ": unknown key \"" + k + "\" ignored");
        }
    }
    return cfg;
}

}  // namespace mock
