// Order statistics of the benchmarks' per-call timings.
#pragma once
#include <algorithm>
#include <vector>

namespace intentbody {

// The q-quantile of v (element min(n - 1, q n) in sorted order; 0 when empty). v is a copy.
template <typename T>
double quantile(std::vector<T> v, double q) {
    if (v.empty()) return 0.0;
    const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return double(v[k]);
}

}  // namespace intentbody
