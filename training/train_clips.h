// The clips named by a --data argument of `intentbody train` / `eval`: a dataset folder
// (load_dataset), or "builtin:MODE[:CLIPS_PER_CLASS[:SEED]]" for the built-in generator
// (MODE seated | direct), so training and evaluation can run without files.
#pragma once
#include <string>
#include <vector>

#include "motion/dataset.h"

namespace intentbody {

// Throws std::invalid_argument for a malformed builtin spec; dataset errors as load_dataset.
std::vector<DatasetClip> load_clips(const std::string& spec);

}  // namespace intentbody
