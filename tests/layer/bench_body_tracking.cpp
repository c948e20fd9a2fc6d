// App-visible cost of the body-tracking layer, through the real loader and the mock runtime:
//  - one xrLocateBodyJointsFB call (70 joints, STAGE) while the estimator runs on its worker;
//  - xrSyncActions with the layer (it adds its action set and samples head and hands) against the
//    same app without the layer.
// Each call is timed on its own; the benchmark reports p50 / p99 / max in microseconds.
// Run: build/tests/layer/body_tracking_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "support/xr_app.h"

using namespace bt_test;

namespace {

struct Percentiles {
    double p50, p99, max;
};
Percentiles percentiles(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size())))]; };
    return {at(0.5), at(0.99), v.back()};
}
// Counters <prefix>p50_us and <prefix>p99_us.
void put(benchmark::State& state, const std::string& prefix, const Percentiles& p) {
    state.counters[prefix + "p50_us"] = p.p50;
    state.counters[prefix + "p99_us"] = p.p99;
}
void report(benchmark::State& state, const std::vector<double>& us) {
    const Percentiles p = percentiles(us);
    put(state, "", p);
    state.counters["max_us"] = p.max;
    state.counters["calls"] = double(us.size());
}

double now_us() {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<double> time_sync_actions(bool with_layer, int frames) {
    Env env{"{\"model\": \"" + random_model_file(256) + "\", \"log_level\": \"warn\"}"};
    env.with_layer = with_layer;
    apply_env(env, with_layer ? "bench-sync-layer" : "bench-sync-plain");
    XrApp app;
    std::vector<double> us;
    if (app.create_instance({}) != XR_SUCCESS || !app.create_session()) return us;
    if (!app.attach_grip_actions()) return us;
    app.run_frames(frames, [&](XrTime) {
        const double t0 = now_us();
        xrSyncActions(app.session, &app.sync_info);
        us.push_back(now_us() - t0);
    }, 500);
    return us;
}

void BM_LocateBodyJointsFB(benchmark::State& state) {
    // Paced at 90 Hz: real time, so the worker sees input as a headset would produce it.
    apply_env({"{\"model\": \"" + random_model_file(int(state.range(0))) + "\", \"log_level\": \"warn\"}",
               R"({"paced": true, "rate_hz": 90})"},
              "bench-locate");
    XrApp app;
    BodyFns f;
    if (app.create_instance({XR_FB_BODY_TRACKING_EXTENSION_NAME}) != XR_SUCCESS || !app.create_session() ||
        f.load_fb(app.instance) != XR_SUCCESS) {
        state.SkipWithError("could not start the app through the loader");
        return;
    }
    XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    XrBodyTrackerFB tracker = XR_NULL_HANDLE;
    f.create_fb(app.session, &ci, &tracker);
    app.run_frames(60, {}, 0);  // the estimator is running
    std::vector<XrBodyJointLocationFB> joints(XR_BODY_JOINT_COUNT_FB);
    XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
    li.baseSpace = app.stage;
    XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
    out.jointCount = XR_BODY_JOINT_COUNT_FB;
    out.jointLocations = joints.data();
    std::vector<double> us, warm_us, space_us;
    int active = 0;
    for (auto _ : state) {
        // One app frame (the estimator keeps working on its thread), then the timed locate.
        app.run_frames(1, {}, 0);
        li.time = app.last_time;
        const double t0 = now_us();
        f.locate_fb(tracker, &li, &out);
        const double t1 = now_us();
        // The same call again, caches warm: what the first call paid for being first after the wait.
        f.locate_fb(tracker, &li, &out);
        warm_us.push_back(now_us() - t1);
        const double t2 = now_us();
        // Reference: one plain xrLocateSpace through the loader and the mock (the layer makes one).
        XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
        xrLocateSpace(app.view, app.stage, li.time, &loc);
        space_us.push_back(now_us() - t2);
        us.push_back(t1 - t0);
        active += out.isActive ? 1 : 0;
    }
    report(state, us);
    put(state, "warm_", percentiles(warm_us));
    put(state, "xrLocateSpace_", percentiles(space_us));
    state.counters["active_fraction"] = double(active) / double(us.size());
    f.destroy_fb(tracker);
}
BENCHMARK(BM_LocateBodyJointsFB)->Arg(256)->Arg(1000)->Iterations(900)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_SyncActionsOverhead(benchmark::State& state) {
    std::vector<double> with, without;
    for (auto _ : state) {
        without = time_sync_actions(false, 1500);
        with = time_sync_actions(true, 1500);
    }
    if (with.empty() || without.empty()) {
        state.SkipWithError("could not start the app through the loader");
        return;
    }
    const Percentiles a = percentiles(with), b = percentiles(without);
    put(state, "with_layer_", a);
    put(state, "without_layer_", b);
    state.counters["overhead_p99_us"] = a.p99 - b.p99;
}
BENCHMARK(BM_SyncActionsOverhead)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
