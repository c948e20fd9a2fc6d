// One full estimator frame (resampler + features + pose network + root network + decode + FK)
// at H = 64..1000, fp32, bf16 and int8 weight storage (storage:0/1/2), on each kernel level this CPU
// runs (kernels:1 generic, 2 avx2, 3 avx512, 4 avx512-vnni; cpu_kernels.h), single thread.
// Counters per frame:
//   weight_MB  bytes of weights one frame reads (both networks, as stored)
//   memory_MB  everything the estimator holds (weights, state, scratch)
//   GB_per_s   achieved weight bandwidth (weight bytes / frame time)
//   floor_us   time to stream a buffer of the same size once (same access pattern: the same
//              buffer every iteration), measured in this run right before the frame loop
//   median_us  median wall time of one frame (robust to other processes sharing the cores)
//   x_floor    median_us / floor_us (1.0 = as fast as streaming the weights allows)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_models.h"
#include "bench_motion.h"
#include "bench_stats.h"
#include "estimator/estimator.h"
#include "training/random_model.h"

using namespace intentbody;

namespace {

// Sum of a float buffer with independent accumulators (32: eight SSE registers, enough adds in
// flight at the portable baseline): bound by memory, not by the adds.
float stream_once(const float* p, size_t n) {
    float a[32] = {};
    size_t i = 0;
    for (; i + 32 <= n; i += 32)
        for (int k = 0; k < 32; ++k) a[k] += p[i + size_t(k)];
    float s = 0;
    for (; i < n; ++i) s += p[i];
    for (float v : a) s += v;
    return s;
}

// Median time (us) to stream `bytes` from a buffer read over and over, as the frame loop reads its weights.
double floor_us(size_t bytes) {
    Eigen::VectorXf buf = Eigen::VectorXf::Constant(Eigen::Index(bytes / 4 + 64), 1e-7f);
    const size_t n = bytes / 4;
    std::vector<double> t;
    float sink = 0;
    for (int r = 0; r < 60; ++r) {
        const auto a = std::chrono::steady_clock::now();
        sink += stream_once(buf.data(), n);
        t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
    }
    benchmark::DoNotOptimize(sink);
    return quantile(t, 0.5);
}

void run_frames(benchmark::State& state, const Model& model, const EstimatorOptions& opt, float head_y = 1.2f) {
    Estimator est(model, opt);
    const double rate = est.frame_rate_hz();
    const size_t bytes = est.weight_bytes();
    BodyFrame f;
    int k = 0;
    for (int w = 0; w < 50; ++w) est.push(frame_sample(k++, rate, head_y), &f);  // warm: state, caches
    const double fl = floor_us(bytes);
    int produced = 0;
    std::vector<float> times;  // per-frame wall times: the median ignores preemption by other processes
    times.reserve(1 << 20);
    for (auto _ : state) {
        const TrackingSample s = frame_sample(k++, rate, head_y);
        const auto a = std::chrono::steady_clock::now();
        produced += est.push(s, &f);  // exactly one model frame per sample
        benchmark::DoNotOptimize(f);
        if (times.size() < times.capacity())
            times.push_back(std::chrono::duration<float, std::micro>(std::chrono::steady_clock::now() - a).count());
    }
    const double frame_us = quantile(times, 0.5);
    if (produced != int(state.iterations())) state.SkipWithError("expected one frame per push");
    state.counters["weight_MB"] = double(bytes) / 1e6;
    state.counters["memory_MB"] = double(est.memory_bytes()) / 1e6;
    state.counters["GB_per_s"] = benchmark::Counter(double(bytes) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["floor_us"] = fl;
    state.counters["median_us"] = frame_us;
    state.counters["x_floor"] = frame_us / fl;
    state.SetLabel(std::string(storage_name(opt.storage)) + " " + kernel_name(est.kernels()));
}

void BM_Frame(benchmark::State& state) {
    EstimatorOptions opt;
    opt.storage = WeightStorage(state.range(1));
    opt.kernels = KernelLevel(state.range(2));
    run_frames(state, random_model(int(state.range(0)), 1), opt);
}

void frame_args(benchmark::internal::Benchmark* b) {
    for (KernelLevel k : supported_kernel_levels())
        for (WeightStorage st : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8})
            for (int H : {64, 128, 256, 512, 1000}) b->Args({H, int(st), int(k)});
    b->ArgNames({"H", "storage", "kernels"})->Unit(benchmark::kMicrosecond)->MinTime(0.5);
}

}  // namespace

BENCHMARK(BM_Frame)->Apply(frame_args);

// BM_ShippedFrame/<mode>/<storage>: the shipped model of each mode as the layer runs it (that
// mode's options, the layer's defaults otherwise): standing-direct with a standing, near-still
// head, so the still-body blend and the IK peer run in every frame.
static const bool kShippedBenchmarks = [] {
    for (const bool seated : {true, false}) {
        const std::string mode = seated ? "seated-intent" : "standing-direct";
        const auto model = std::make_shared<Model>(load_model(std::string(INTENTBODY_SOURCE_DIR) + "/models/" + mode + ".safetensors"));
        for (WeightStorage st : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8})
            benchmark::RegisterBenchmark(("BM_ShippedFrame/" + mode + "/" + storage_name(st)).c_str(),
                                         [model, st, seated](benchmark::State& s) {
                                             EstimatorOptions opt;
                                             opt.seated = seated;
                                             opt.storage = st;
                                             run_frames(s, *model, opt, seated ? 1.2f : 1.6f);
                                         })
                ->Unit(benchmark::kMicrosecond)
                ->MinTime(0.5);
    }
    return true;
}();

// INTENTBODY_BENCH_MODEL=a.safetensors[,b.safetensors...] adds BM_ModelFile/<path>/<storage>: the
// same frame on a model file, e.g. the weights benchmarks/peers/run_peers exports for its peers.
static const bool kModelFileBenchmarks = [] {
    for (const auto& [path, model] : bench_model_files()) {
        for (WeightStorage st : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8})
            benchmark::RegisterBenchmark(("BM_ModelFile/" + path + "/" + storage_name(st)).c_str(),
                                         [model, st](benchmark::State& s) {
                                             EstimatorOptions opt;
                                             opt.storage = st;
                                             run_frames(s, *model, opt);
                                         })
                ->Unit(benchmark::kMicrosecond)
                ->MinTime(0.5);
    }
    return true;
}();
