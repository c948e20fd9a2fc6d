// The model files named by INTENTBODY_BENCH_MODEL=a.safetensors[,b.safetensors...], loaded, for
// the benchmarks that add per-file variants (empty when the variable is not set).
#pragma once
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "estimator/model_file.h"

namespace intentbody {

inline std::vector<std::pair<std::string, std::shared_ptr<Model>>> bench_model_files() {
    std::vector<std::pair<std::string, std::shared_ptr<Model>>> out;
    const char* env = std::getenv("INTENTBODY_BENCH_MODEL");
    if (!env) return out;
    const std::string list = env;
    for (size_t at = 0; at <= list.size();) {
        const size_t end = std::min(list.find(',', at), list.size());
        const std::string path = list.substr(at, end - at);
        at = end + 1;
        if (!path.empty()) out.emplace_back(path, std::make_shared<Model>(load_model(path)));
    }
    return out;
}

}  // namespace intentbody
