// The clips named by a --data argument of `intentbody train` / `eval`: a dataset folder
// (load_dataset), or "builtin:MODE[:CLIPS_PER_CLASS[:SEED[:OPERATORS]]]" for the built-in generator
// (MODE seated | direct | still: still = the still-stance set of motion/still_stance.h, the
// built-in motions' arms over a frozen standing body), so training and evaluation can run without
// files; or "still:SPEC" for still-stance clips made from SPEC's clips (their arms over a still
// stance, still_stance_from_clips).
#pragma once
#include <string>
#include <vector>

#include "motion/dataset.h"

namespace intentbody {

// Throws std::invalid_argument for a malformed builtin spec; dataset errors as load_dataset.
std::vector<DatasetClip> load_clips(const std::string& spec);

}  // namespace intentbody
