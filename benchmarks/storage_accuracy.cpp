// Accuracy cost of reduced weight storage: the same 20 s of synthetic seated motion through the
// estimator with fp32 weights and with bf16 / int8, side by side. Not a timing: one iteration.
//   mpjpe_vs_fp32_cm  mean distance between the two estimators' joints (cm), all frames, 25 joints;
//                     includes the accumulated drift of the root (a random model walks a lot)
//   rel_vs_fp32_cm    the same with each body's Hips subtracted (the pose alone)
//   max_pose_diff     largest difference of one pose-vector component (axis-angle, radians)
//   root_y_diff_cm    largest difference of the Hips height (cm)
// With INTENTBODY_BENCH_MODEL set, the same for those model files (BM_StorageAccuracyFile).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>

#include "bench_models.h"
#include "bench_motion.h"
#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "estimator/pose_codec.h"
#include "training/random_model.h"

using namespace intentbody;

namespace {

void compare(benchmark::State& state, const Model& model, WeightStorage storage) {
    EstimatorOptions ref_opt, opt;
    opt.storage = storage;
    double sum = 0, sum_rel = 0, max_pose = 0, max_y = 0;
    long n = 0;
    for (auto _ : state) {
        Estimator ref(model, ref_opt), est(model, opt);
        const int dims = pose_dims(model.meta.rotation, model.skeleton.size());
        BodyFrame a, b;
        const double rate = ref.frame_rate_hz();
        for (int k = 0; k < int(20 * rate); ++k) {
            const TrackingSample s = frame_sample(k, rate);
            if (!ref.push(s, &a) || !est.push(s, &b)) continue;
            for (int j = 0; j < a.joint_count; ++j, ++n) {
                sum += double((a.positions[size_t(j)] - b.positions[size_t(j)]).norm());
                sum_rel += double(((a.positions[size_t(j)] - a.positions[0]) - (b.positions[size_t(j)] - b.positions[0])).norm());
            }
            for (int i = 0; i < dims; ++i)
                max_pose = std::max(max_pose, double(std::abs(ref.last_pose_vector()[i] - est.last_pose_vector()[i])));
            max_y = std::max(max_y, double(std::abs(a.positions[0].y() - b.positions[0].y())));
        }
    }
    state.counters["mpjpe_vs_fp32_cm"] = n ? 100.0 * sum / double(n) : 0.0;
    state.counters["rel_vs_fp32_cm"] = n ? 100.0 * sum_rel / double(n) : 0.0;
    state.counters["max_pose_diff"] = max_pose;
    state.counters["root_y_diff_cm"] = 100.0 * max_y;
    state.SetLabel(storage_name(storage));
}

void BM_StorageAccuracy(benchmark::State& state) {
    compare(state, random_model(int(state.range(0)), 1), WeightStorage(state.range(1)));
}

}  // namespace

BENCHMARK(BM_StorageAccuracy)
    ->ArgsProduct({{256, 1000}, {int(WeightStorage::kBFloat16), int(WeightStorage::kInt8)}})
    ->ArgNames({"H", "storage"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

static const bool kModelFileAccuracy = [] {
    for (const auto& [path, model] : bench_model_files()) {
        for (WeightStorage st : {WeightStorage::kBFloat16, WeightStorage::kInt8})
            benchmark::RegisterBenchmark(("BM_StorageAccuracyFile/" + path + "/" + storage_name(st)).c_str(),
                                         [model, st](benchmark::State& s) { compare(s, *model, st); })
                ->Iterations(1)
                ->Unit(benchmark::kMillisecond);
    }
    return true;
}();
