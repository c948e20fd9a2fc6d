// Prints what a recording holds: samples, duration, rate, validity, and per part the mean
// position and the range of motion.
#pragma once
#include <cstdio>

#include "estimator/recording.h"

namespace demo {

void print_recording_summary(std::FILE* out, const intentbody::Recording& rec);

}  // namespace demo
