#include "motion/dataset.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "motion/motion_library.h"
#include "motion/operator_sim.h"
#include "motion/retarget.h"
#include "estimator/text_util.h"

namespace intentbody {
namespace fs = std::filesystem;
bool valid_clip_name(const std::string& n) {
    if (n.empty() || n == "." || n == "..") return false;
    for (char c : n)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
    return true;
}

std::string default_group(const std::string& operator_id) {
    const OperatorStyle* s = find_operator(operator_id);
    return s ? s->group : kGroupCreator;
}

std::vector<DatasetEntry> read_dataset_index(const std::string& dir) {
    const std::string path = (fs::path(dir) / "dataset.json").string();
    const std::string text = read_file(path, "the dataset index (JSON)");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("clips"))
        throw std::runtime_error(path + ": expected an object with a \"clips\" array");
    const auto& clips = j["clips"];
    if (!clips.is_array()) throw std::runtime_error(path + ": \"clips\" must be an array, found " + clips.type_name());
    std::vector<DatasetEntry> out;
    std::set<std::string> names;
    for (size_t i = 0; i < clips.size(); ++i) {
        const auto& c = clips[i];
        const std::string where = path + ": clips[" + std::to_string(i) + "]";
        if (!c.is_object()) throw std::runtime_error(where + ": expected an object, found " + c.type_name());
        auto field = [&](const char* key, bool required) -> std::string {
            if (!c.contains(key)) {
                if (required) throw std::runtime_error(where + "." + key + ": missing (a string is required)");
                return "";
            }
            if (!c[key].is_string())
                throw std::runtime_error(where + "." + key + ": expected a string, found " + c[key].type_name());
            const std::string v = c[key].get<std::string>();
            if (required && v.empty()) throw std::runtime_error(where + "." + key + ": is empty");
            return v;
        };
        DatasetEntry e;
        e.input = field("input", true);
        e.target = field("target", true);
        e.operator_id = field("operator", true);
        e.label = field("label", true);
        e.group = field("group", false);
        e.mode = field("mode", false);
        e.name = field("name", false);
        if (e.group.empty()) e.group = default_group(e.operator_id);
        if (e.group != kGroupCreator && e.group != kGroupHeldout)
            throw std::runtime_error(where + ".group: '" + e.group + "', expected \"creator\" or \"heldout\"");
        if (e.name.empty()) e.name = fs::path(e.input).stem().string();
        if (!names.insert(e.name).second) throw std::runtime_error(where + ".name: '" + e.name + "' repeats");
        out.push_back(e);
    }
    return out;
}

void write_dataset_index(const std::string& dir, const std::vector<DatasetEntry>& entries) {
    nlohmann::json clips = nlohmann::json::array();
    for (const auto& e : entries) {
        nlohmann::json c = {{"name", e.name}, {"input", e.input}, {"target", e.target}, {"operator", e.operator_id},
                            {"label", e.label}, {"group", e.group}};
        if (!e.mode.empty()) c["mode"] = e.mode;
        clips.push_back(c);
    }
    const std::string path = (fs::path(dir) / "dataset.json").string();
    std::ofstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot create (" + std::strerror(errno) + ")");
    f << nlohmann::json{{"clips", clips}}.dump(1) << "\n";
    if (!f) throw std::runtime_error(path + ": write failed");
}

std::vector<DatasetClip> load_dataset(const std::string& dir) {
    const auto entries = read_dataset_index(dir);
    std::vector<DatasetClip> out;
    out.reserve(entries.size());
    for (size_t i = 0; i < entries.size(); ++i) {
        const DatasetEntry& e = entries[i];
        DatasetClip c;
        c.name = e.name;
        c.operator_id = e.operator_id;
        c.label = e.label;
        c.group = e.group;
        c.mode = e.mode;
        const std::string where = (fs::path(dir) / "dataset.json").string() + ": clips[" + std::to_string(i) + "] '" + e.name + "'";
        try {
            c.input = read_recording((fs::path(dir) / e.input).string());
        } catch (const std::exception& ex) {
            throw std::runtime_error(where + ".input: " + ex.what());
        }
        try {
            c.target = load_target_bvh((fs::path(dir) / e.target).string());
        } catch (const std::exception& ex) {
            throw std::runtime_error(where + ".target: " + ex.what());
        }
        out.push_back(std::move(c));
    }
    return out;
}

void write_dataset(const std::string& dir, const std::vector<DatasetClip>& clips) {
    fs::create_directories(fs::path(dir) / "inputs");
    fs::create_directories(fs::path(dir) / "targets");
    std::vector<DatasetEntry> entries;
    std::set<std::string> names;
    for (const auto& c : clips) {
        if (!valid_clip_name(c.name))
            throw std::runtime_error("write_dataset: clip name '" + c.name + "' is not a usable file name (A-Z a-z 0-9 _ - .)");
        if (!names.insert(c.name).second) throw std::runtime_error("write_dataset: clip name '" + c.name + "' repeats");
        DatasetEntry e{c.name, "inputs/" + c.name + ".csv", "targets/" + c.name + ".bvh", c.operator_id, c.label,
                       c.group.empty() ? default_group(c.operator_id) : c.group, c.mode};
        write_recording((fs::path(dir) / e.input).string(), c.input);
        write_bvh((fs::path(dir) / e.target).string(), avatar_bvh_from_clip(c.target));
        entries.push_back(e);
    }
    write_dataset_index(dir, entries);
}

DatasetSplit split_by_group(const std::vector<DatasetClip>& clips) {
    DatasetSplit s;
    for (size_t i = 0; i < clips.size(); ++i) (clips[i].group == kGroupHeldout ? s.heldout : s.creator).push_back(int(i));
    return s;
}

std::vector<DatasetClip> make_builtin_dataset(const BuiltinDatasetOptions& o) {
    const std::vector<const OperatorStyle*> ops = operators_or_all(o.operators, "make_builtin_dataset");
    if (o.mode != "direct" && o.mode != "seated")
        throw std::invalid_argument("make_builtin_dataset: mode '" + o.mode + "', expected \"direct\" or \"seated\"");
    const OperatorMode mode = o.mode == "direct" ? OperatorMode::kDirect : OperatorMode::kSeated;
    std::mt19937 rng(o.seed);
    std::vector<DatasetClip> out;
    for (const OperatorStyle* op : ops)
        for (MotionClass mc : paper_motion_classes())
            for (int k = 0; k < o.clips_per_class; ++k) {
                DatasetClip c;
                c.label = motion_label(mc);
                c.operator_id = op->id;
                c.group = op->group;
                c.mode = o.mode;
                c.name = op->id + "_" + o.mode + "_" + c.label + "_" + std::to_string(k);
                MotionParams mp = random_motion_params(rng, o.fps);
                mp.people_stance = mode == OperatorMode::kDirect;
                c.target = generate_motion(mc, mp);
                SimOptions so;
                so.seed = rng();
                c.input = simulate_operator(c.target, *op, mode, so);
                out.push_back(std::move(c));
            }
    return out;
}

const OperatorStyle* operator_clock_of(const DatasetClip& clip) {
    return clip.mode == "seated" ? find_operator(clip.operator_id) : nullptr;
}

float tracked_height_m(const DatasetClip& clip) {
    const OperatorStyle* st = operator_clock_of(clip);
    return st ? st->height_m : clip.target.skeleton.height();
}

bool put_on_operator_clock(DatasetClip* clip) {
    const OperatorStyle* st = operator_clock_of(*clip);
    if (!st) return false;
    clip->target = on_operator_clock(clip->target, *st);
    return true;
}

}  // namespace intentbody
