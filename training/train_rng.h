// A small deterministic random generator for training (initialisation, sampling, shuffling):
// the same seed gives the same numbers on every platform and standard library, which the
// standard distributions do not promise.
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>

namespace intentbody {

class TrainRng {
public:
    explicit TrainRng(uint64_t seed) : state_(seed) {}
    uint64_t next_u64() {  // splitmix64
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1).
    double uniform() { return double(next_u64() >> 11) * (1.0 / 9007199254740992.0); }
    float uniform(float lo, float hi) { return lo + float(uniform()) * (hi - lo); }
    // Uniform integer in [0, n); n > 0.
    uint64_t below(uint64_t n) { return next_u64() % n; }
    // Standard normal (Box-Muller; one draw per call keeps the sequence simple to reproduce).
    float normal() {
        const double u1 = 1.0 - uniform(), u2 = uniform();
        return float(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
    }

private:
    uint64_t state_;
};

}  // namespace intentbody
