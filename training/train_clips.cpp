#include "training/train_clips.h"

#include <charconv>
#include <stdexcept>

#include "motion/operator_sim.h"
#include "motion/still_stance.h"

namespace intentbody {

constexpr unsigned long long kMaxBuiltinClipsPerClass = 1000;

std::vector<DatasetClip> load_clips(const std::string& spec) {
    const std::string prefix = "builtin:", still = "still:";
    if (spec.rfind(still, 0) == 0) {  // still:DIR: the dataset's arm motions over a still stance
        auto clips = still_stance_from_clips(load_clips(spec.substr(still.size())), 1);
        if (clips.empty()) throw std::invalid_argument("--data " + spec + ": expected at least one clip with frames, found none");
        return clips;
    }
    if (spec.rfind(prefix, 0) != 0) {
        auto clips = load_dataset(spec);
        if (clips.empty()) throw std::invalid_argument(spec + "/dataset.json: clips: expected at least one clip, found none");
        return clips;
    }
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
    if (o.mode != "seated" && o.mode != "direct" && o.mode != "still")
        throw std::invalid_argument("--data " + spec + ": mode: expected seated, direct or still, found '" + o.mode + "'");
    // The whole part must be the number ("1x" and "-1" are refused, not read as 1 and 4294967295).
    auto whole = [](const std::string& s, unsigned long long hi, unsigned long long* out) {
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
        return !s.empty() && ec == std::errc() && p == s.data() + s.size() && *out <= hi;
    };
    unsigned long long n = o.clips_per_class, seed = o.seed;
    if (parts.size() > 4 || (parts.size() > 1 && (!whole(parts[1], kMaxBuiltinClipsPerClass, &n) || n < 1)) ||
        (parts.size() > 2 && !whole(parts[2], 4294967295ull, &seed)))
        throw std::invalid_argument("--data " + spec + ": expected builtin:MODE[:CLIPS_PER_CLASS[:SEED[:OPERATORS]]], CLIPS_PER_CLASS 1 to " +
                                    std::to_string(kMaxBuiltinClipsPerClass) + ", SEED 0 to 4294967295");
    o.clips_per_class = int(n);
    o.seed = unsigned(seed);
    if (parts.size() > 3)  // all, creator, heldout, wide, strategy, unseen or ids (operator_sim.h)
        for (const OperatorStyle* op : operators_named(parts[3], "--data " + spec)) o.operators.push_back(op->id);
    return o.mode == "still" ? make_still_stance_dataset(o) : make_builtin_dataset(o);
}

}  // namespace intentbody
