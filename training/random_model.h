// Models with random weights, for tests and benchmarks.
#pragma once
#include <cstdint>
#include <string>

#include "estimator/model.h"

namespace intentbody {

// A model with random weights (uniform +-1/sqrt(H), as PyTorch initialises nn.LSTM), unit
// normalisation and the default skeleton; for tests and benchmarks.
Model random_model(int hidden, uint32_t seed, int layers = 1, RotationRep rep = RotationRep::kAxisAngle,
                   const std::string& feature_set = "paper30");

}  // namespace intentbody
