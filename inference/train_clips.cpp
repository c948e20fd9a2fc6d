#include "inference/train_clips.h"

#include <stdexcept>

namespace intentbody {

std::vector<DatasetClip> load_clips(const std::string& spec) {
    const std::string prefix = "builtin:";
    if (spec.rfind(prefix, 0) != 0) return load_dataset(spec);
    std::vector<std::string> parts;
    size_t at = prefix.size();
    while (true) {
        const size_t c = spec.find(':', at);
        parts.push_back(spec.substr(at, c == std::string::npos ? std::string::npos : c - at));
        if (c == std::string::npos) break;
        at = c + 1;
    }
    BuiltinDatasetOptions o;
    o.mode = parts[0];
    if (o.mode != "seated" && o.mode != "direct")
        throw std::invalid_argument("--data " + spec + ": mode: expected seated or direct, found '" + o.mode + "'");
    try {
        if (parts.size() > 1) o.clips_per_class = std::stoi(parts[1]);
        if (parts.size() > 2) o.seed = unsigned(std::stoul(parts[2]));
    } catch (const std::exception&) {
        throw std::invalid_argument("--data " + spec + ": expected builtin:MODE[:CLIPS_PER_CLASS[:SEED]] with integers");
    }
    if (o.clips_per_class < 1 || parts.size() > 3)
        throw std::invalid_argument("--data " + spec + ": expected builtin:MODE[:CLIPS_PER_CLASS >= 1[:SEED]]");
    return make_builtin_dataset(o);
}

}  // namespace intentbody
