// What the fuzz targets and the seed writer (fuzz_seed_model.cpp) must agree on.
#pragma once
#include "estimator/model.h"
#include "training/random_model.h"

namespace fuzz_seeds {

// The tiny model of the model-file seeds: small enough for a seed of a few KB, and the base whose
// adaptation seed fuzz_model checks against (the same seed gives the same weights).
inline intentbody::Model tiny_model() { return intentbody::random_model(4, 7); }

}  // namespace fuzz_seeds
