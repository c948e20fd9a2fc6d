// The estimator worker's latency, as the layer runs it (layer/estimator_worker.h): the shipped
// seated model, samples pushed into a session's tracking buffer in real time at the model's rate
// (30 Hz, one model frame per sample), the worker asleep between them. Counters:
//   p50_us, p99_us   from the push (what the layer's xrSyncActions / xrWaitFrame do) to the
//                    body of that sample being readable by locate() (frames_published() moved)
//   frame_us         the estimator's own median frame on the same samples, measured apart
//   beyond_p99_us    p99_us - frame_us: the wake-up and hand-over cost the worker adds
//   first_active_ms  sample time from the first tracked sample to the first active body
//                    (the worker has loaded its model before tracking starts)
//   build/benchmarks/intentbody_bench --benchmark_filter=WorkerLatency
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_motion.h"
#include "bench_stats.h"
#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "layer/estimator_worker.h"
#include "layer/tracking_buffer.h"

namespace {

using namespace intentbody;
using Clock = std::chrono::steady_clock;

void BM_WorkerLatency(benchmark::State& state) {
    const Model model = load_model(std::string(INTENTBODY_SOURCE_DIR) + "/models/seated-intent.safetensors");
    const double rate = model.meta.frame_rate_hz;
    layer::WorkerOptions opt;
    opt.model_source = [&model] { return model; };
    opt.estimator = EstimatorOptions{};
    double frame_us = 0.0;
    {
        Estimator est(model, opt.estimator);
        BodyFrame f;
        std::vector<double> t;
        for (int k = 0; k < 400; ++k) {
            const auto a = Clock::now();
            est.push(frame_sample(k, rate), &f);
            if (k >= 50) t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
        }
        frame_us = quantile(t, 0.5);
    }
    std::vector<double> latency;
    double first_active_ms = -1.0;
    for (auto _ : state) {
        auto buffer = std::make_unique<layer::TrackingBuffer>();
        layer::EstimatorWorker worker(*buffer, opt);
        while (worker.status() == layer::EstimatorWorker::Status::kLoading) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (worker.status() != layer::EstimatorWorker::Status::kActive) {
            state.SkipWithError("the worker did not load the shipped model");
            return;
        }
        const auto start = Clock::now();
        for (int k = 0; k < int(state.range(0)); ++k) {
            std::this_thread::sleep_until(start + std::chrono::duration<double>(k / rate));
            const TrackingSample s = frame_sample(k, rate);
            const uint64_t before = worker.frames_published();
            const auto a = Clock::now();
            buffer->push(s);
            while (worker.frames_published() == before && Clock::now() - a < std::chrono::milliseconds(100))
                std::this_thread::yield();
            if (worker.frames_published() != before)
                latency.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
            layer::AvatarPose pose;
            if (first_active_ms < 0.0 && worker.locate(s.t, &pose) && pose.active) first_active_ms = 1000.0 * s.t;
        }
    }
    const double p99 = quantile(latency, 0.99);
    state.counters["p50_us"] = quantile(latency, 0.5);
    state.counters["p99_us"] = p99;
    state.counters["frame_us"] = frame_us;
    state.counters["beyond_p99_us"] = p99 - frame_us;
    state.counters["first_active_ms"] = first_active_ms;
    state.counters["frames"] = double(latency.size());
}

}  // namespace

BENCHMARK(BM_WorkerLatency)->Arg(300)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
