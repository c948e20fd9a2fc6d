// A dataset folder (docs/formats.md, "Datasets"): dataset.json listing clips, each an operator's
// input recording (CSV) paired with the target motion that was shown (BVH).
//
//   {"clips": [{"input": "inputs/NAME.csv", "target": "targets/NAME.bvh", "operator": "C1",
//               "label": "squat", "group": "creator", "mode": "seated", "name": "NAME"}]}
//
// input, target, operator and label are required; group ("creator" | "heldout"), mode and name
// are optional (group defaults from the built-in operator ids, else "creator"; name defaults to
// the input file's stem). Paths are relative to the folder.
#pragma once
#include <string>
#include <vector>

#include "motion/motion.h"
#include "estimator/recording.h"

namespace intentbody {

struct OperatorStyle;  // motion/operator_sim.h

inline constexpr const char* kGroupCreator = "creator";
inline constexpr const char* kGroupHeldout = "heldout";

// The group of a built-in operator id (C1..C3 creator, H1..H6 held out); "creator" otherwise.
std::string default_group(const std::string& operator_id);
// A clip name usable as a file name inside the dataset folder: A-Z a-z 0-9 _ - . (not "." or "..").
bool valid_clip_name(const std::string& name);

struct DatasetEntry {  // one line of dataset.json
    std::string name, input, target, operator_id, label, group, mode;
};

struct DatasetClip {
    std::string name;
    std::string operator_id;
    std::string label;
    std::string group;  // kGroupCreator or kGroupHeldout
    std::string mode;   // "direct", "seated", "recorded" or "" (unknown)
    Recording input;    // the operator's head/hand samples (input-recording CSV)
    MotionClip target;  // on the avatar skeleton
};

// Reads and checks DIR/dataset.json only. Throws std::runtime_error "FILE: clips[i].field: reason".
std::vector<DatasetEntry> read_dataset_index(const std::string& dir);
// Writes DIR/dataset.json (entries as given).
void write_dataset_index(const std::string& dir, const std::vector<DatasetEntry>& entries);

// The simulated operator (operator_sim.h) whose clock a clip's target can be put on: its operator
// for a seated clip of a known one, nullptr otherwise (direct or recorded clips, unknown operators).
const OperatorStyle* operator_clock_of(const DatasetClip& clip);
// The height of the person whose head and hands a clip's input tracks: the simulated seated
// operator's (operator_clock_of), else the target's (a direct clip tracks the target person; a
// recorded user is taken to be the target's size). Training and evaluation scale a model's input
// by it (model.h input_scale).
float tracked_height_m(const DatasetClip& clip);
// A clip with an operator_clock_of gets its target on that operator's clock (on_operator_clock);
// returns false and leaves the clip as it is otherwise.
bool put_on_operator_clock(DatasetClip* clip);

// Loads every clip (recording + target BVH retargeted to the avatar when it is not on the avatar
// skeleton). Errors name the dataset.json entry and the file.
std::vector<DatasetClip> load_dataset(const std::string& dir);

// Writes clips into DIR: inputs/NAME.csv, targets/NAME.bvh (avatar skeleton) and dataset.json.
// Creates DIR. Names must be unique and usable as file names.
void write_dataset(const std::string& dir, const std::vector<DatasetClip>& clips);

// Indices of the clips of each group.
struct DatasetSplit {
    std::vector<int> creator, heldout;
};
DatasetSplit split_by_group(const std::vector<DatasetClip>& clips);

// A small dataset made in memory from the built-in parametric motions (no files): for each
// operator and each motion class, `clips_per_class` clips of a few seconds, in `mode`
// ("direct" or "seated"). Deterministic for a given seed. Target clips are at `fps`.
struct BuiltinDatasetOptions {
    std::vector<std::string> operators;  // empty: the 3 creator + 6 held-out default operators
    std::string mode = "seated";
    int clips_per_class = 1;
    double fps = 30.0;
    unsigned seed = 1;
};
std::vector<DatasetClip> make_builtin_dataset(const BuiltinDatasetOptions& options = {});

}  // namespace intentbody
