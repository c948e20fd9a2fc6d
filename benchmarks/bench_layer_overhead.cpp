// The layer's cost on the app's thread: the same headless app loop (wait, begin, sync, two action
// states, two hand locations, end) through the real loader against the mock runtime paced at
// 500 Hz (frame_us excludes the pacing sleep inside xrWaitFrame; its own added cost is reported
// apart),
// alternately without the layer (DISABLE_XR_APILAYER_INTENTBODY_full_body=1) and with it, in one
// process. With the layer the app also creates an XR_FB_body_tracking tracker and locates the body
// every frame, so the estimator worker runs the shipped model meanwhile. Reports per-frame median/p99 of
// both and the difference, and the added time of the intercepted xrWaitFrame and xrSyncActions.
//   build/benchmarks/intentbody_bench --benchmark_filter=LayerOverhead
#include <benchmark/benchmark.h>
#include <openxr/openxr.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "xr/body_tracking_ext.h"

namespace {

using intentbody::quantile;

using Clock = std::chrono::steady_clock;

struct Timings {
    std::vector<double> frame, wait, sync, body;  // microseconds
    int active_frames = 0;                        // body reported active
};

double us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

#define B_CHECK(call)                                                                    \
    do {                                                                                 \
        if (XR_FAILED(call)) {                                                           \
            std::fprintf(stderr, "bench_layer_overhead: %s failed\n", #call);            \
            return false;                                                                \
        }                                                                                \
    } while (0)

// One instance + session; `frames` measured frames after `warmup` frames.
bool run_app(int warmup, int frames, bool body, Timings* out) {
    const char* exts[] = {XR_MND_HEADLESS_EXTENSION_NAME, XR_FB_BODY_TRACKING_EXTENSION_NAME};
    XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
    std::strcpy(ci.applicationInfo.applicationName, "intentbody_bench");
    ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    ci.enabledExtensionCount = body ? 2 : 1;
    ci.enabledExtensionNames = exts;
    XrInstance instance;
    B_CHECK(xrCreateInstance(&ci, &instance));
    PFN_xrCreateBodyTrackerFB create_tracker = nullptr;
    PFN_xrLocateBodyJointsFB locate_body = nullptr;
    PFN_xrDestroyBodyTrackerFB destroy_tracker = nullptr;
    if (body) {
        B_CHECK(xrGetInstanceProcAddr(instance, "xrCreateBodyTrackerFB", reinterpret_cast<PFN_xrVoidFunction*>(&create_tracker)));
        B_CHECK(xrGetInstanceProcAddr(instance, "xrLocateBodyJointsFB", reinterpret_cast<PFN_xrVoidFunction*>(&locate_body)));
        B_CHECK(xrGetInstanceProcAddr(instance, "xrDestroyBodyTrackerFB", reinterpret_cast<PFN_xrVoidFunction*>(&destroy_tracker)));
    }
    XrSystemGetInfo gi{XR_TYPE_SYSTEM_GET_INFO};
    gi.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    XrSystemId system;
    B_CHECK(xrGetSystem(instance, &gi, &system));
    XrPath hands[2];
    B_CHECK(xrStringToPath(instance, "/user/hand/left", &hands[0]));
    B_CHECK(xrStringToPath(instance, "/user/hand/right", &hands[1]));
    XrActionSetCreateInfo si{XR_TYPE_ACTION_SET_CREATE_INFO};
    std::strcpy(si.actionSetName, "bench");
    std::strcpy(si.localizedActionSetName, "Bench");
    XrActionSet set;
    B_CHECK(xrCreateActionSet(instance, &si, &set));
    XrAction pose, grab;
    XrActionCreateInfo ai{XR_TYPE_ACTION_CREATE_INFO};
    ai.countSubactionPaths = 2;
    ai.subactionPaths = hands;
    ai.actionType = XR_ACTION_TYPE_POSE_INPUT;
    std::strcpy(ai.actionName, "pose");
    std::strcpy(ai.localizedActionName, "Pose");
    B_CHECK(xrCreateAction(set, &ai, &pose));
    ai.actionType = XR_ACTION_TYPE_FLOAT_INPUT;
    std::strcpy(ai.actionName, "grab");
    std::strcpy(ai.localizedActionName, "Grab");
    B_CHECK(xrCreateAction(set, &ai, &grab));
    XrPath profile, paths[4];
    B_CHECK(xrStringToPath(instance, "/interaction_profiles/oculus/touch_controller", &profile));
    B_CHECK(xrStringToPath(instance, "/user/hand/left/input/grip/pose", &paths[0]));
    B_CHECK(xrStringToPath(instance, "/user/hand/right/input/grip/pose", &paths[1]));
    B_CHECK(xrStringToPath(instance, "/user/hand/left/input/squeeze/value", &paths[2]));
    B_CHECK(xrStringToPath(instance, "/user/hand/right/input/squeeze/value", &paths[3]));
    XrActionSuggestedBinding b[4] = {{pose, paths[0]}, {pose, paths[1]}, {grab, paths[2]}, {grab, paths[3]}};
    XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    sb.interactionProfile = profile;
    sb.countSuggestedBindings = 4;
    sb.suggestedBindings = b;
    B_CHECK(xrSuggestInteractionProfileBindings(instance, &sb));
    XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
    sci.systemId = system;
    XrSession session;
    B_CHECK(xrCreateSession(instance, &sci, &session));
    XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
    rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
    rs.poseInReferenceSpace = {{0, 0, 0, 1}, {0, 0, 0}};
    XrSpace local, hand_space[2];
    B_CHECK(xrCreateReferenceSpace(session, &rs, &local));
    for (int h = 0; h < 2; ++h) {
        XrActionSpaceCreateInfo as{XR_TYPE_ACTION_SPACE_CREATE_INFO};
        as.action = pose;
        as.subactionPath = hands[h];
        as.poseInActionSpace = {{0, 0, 0, 1}, {0, 0, 0}};
        B_CHECK(xrCreateActionSpace(session, &as, &hand_space[h]));
    }
    XrSessionActionSetsAttachInfo at{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    at.countActionSets = 1;
    at.actionSets = &set;
    B_CHECK(xrAttachSessionActionSets(session, &at));
    XrBodyTrackerFB tracker = XR_NULL_HANDLE;
    if (body) {
        XrBodyTrackerCreateInfoFB tci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB, nullptr, XR_BODY_JOINT_SET_DEFAULT_FB};
        B_CHECK(create_tracker(session, &tci, &tracker));
    }
    XrBodyJointLocationFB joints[XR_BODY_JOINT_COUNT_FB];
    // Drain the IDLE/READY events and begin.
    XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
    while (xrPollEvent(instance, &ev) == XR_SUCCESS) ev = {XR_TYPE_EVENT_DATA_BUFFER};
    XrSessionBeginInfo bi{XR_TYPE_SESSION_BEGIN_INFO};
    bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    B_CHECK(xrBeginSession(session, &bi));
    while (xrPollEvent(instance, &ev) == XR_SUCCESS) ev = {XR_TYPE_EVENT_DATA_BUFFER};
    const XrActiveActionSet active{set, XR_NULL_PATH};
    XrActionsSyncInfo sync{XR_TYPE_ACTIONS_SYNC_INFO};
    sync.countActiveActionSets = 1;
    sync.activeActionSets = &active;
    for (int f = 0; f < warmup + frames; ++f) {
        const auto t0 = Clock::now();
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        B_CHECK(xrWaitFrame(session, nullptr, &fs));
        const auto t1 = Clock::now();
        B_CHECK(xrBeginFrame(session, nullptr));
        const auto t2 = Clock::now();
        B_CHECK(xrSyncActions(session, &sync));
        const auto t3 = Clock::now();
        for (int h = 0; h < 2; ++h) {
            XrActionStateGetInfo g{XR_TYPE_ACTION_STATE_GET_INFO};
            g.action = grab;
            g.subactionPath = hands[h];
            XrActionStateFloat st{XR_TYPE_ACTION_STATE_FLOAT};
            B_CHECK(xrGetActionStateFloat(session, &g, &st));
            XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
            B_CHECK(xrLocateSpace(hand_space[h], local, fs.predictedDisplayTime, &loc));
        }
        const auto t4 = Clock::now();
        if (body) {
            XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB, nullptr, local, fs.predictedDisplayTime};
            XrBodyJointLocationsFB locs{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
            locs.jointCount = XR_BODY_JOINT_COUNT_FB;
            locs.jointLocations = joints;
            B_CHECK(locate_body(tracker, &li, &locs));
            if (f >= warmup && locs.isActive) ++out->active_frames;
        }
        const auto t5 = Clock::now();
        XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
        fe.displayTime = fs.predictedDisplayTime;
        fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
        B_CHECK(xrEndFrame(session, &fe));
        const auto t6 = Clock::now();
        if (f >= warmup) {
            out->frame.push_back(us(t6 - t1));  // the app's work after xrWaitFrame returns (no pacing sleep)
            out->wait.push_back(us(t1 - t0));
            out->sync.push_back(us(t3 - t2));
            if (body) out->body.push_back(us(t5 - t4));
        }
    }
    if (tracker) B_CHECK(destroy_tracker(tracker));
    B_CHECK(xrRequestExitSession(session));
    while (xrPollEvent(instance, &ev) == XR_SUCCESS) ev = {XR_TYPE_EVENT_DATA_BUFFER};
    B_CHECK(xrEndSession(session));
    B_CHECK(xrDestroySession(session));
    B_CHECK(xrDestroyInstance(instance));
    return true;
}

void setup_environment() {
    const std::string b = INTENTBODY_BINARY_DIR;
    const std::string dir = (std::filesystem::temp_directory_path() / "intentbody-bench-overhead").string();
    std::filesystem::create_directories(dir + "/empty");
    std::ofstream(dir + "/mock.json") << R"({"paced": true, "rate_hz": 500})";  // paced: the worker keeps up
    std::ofstream(dir + "/layer.json") << R"({"log_level": "warn", "model": ")" << INTENTBODY_SOURCE_DIR
                                       << R"(/models/seated-intent.safetensors"})";
    setenv("XR_RUNTIME_JSON", (b + "/tests/mock_runtime/mock_runtime.json").c_str(), 1);
    setenv("XDG_DATA_DIRS", (b + "/share").c_str(), 1);
    setenv("XDG_CONFIG_DIRS", (dir + "/empty").c_str(), 1);
    setenv("XDG_DATA_HOME", (dir + "/empty").c_str(), 1);
    setenv("INTENTBODY_MOCK_CONFIG", (dir + "/mock.json").c_str(), 1);
    setenv("INTENTBODY_CONFIG", (dir + "/layer.json").c_str(), 1);
    unsetenv("XR_ENABLE_API_LAYERS");
}

void BM_LayerOverhead(benchmark::State& state) {
    setup_environment();
    const int rounds = 3, frames = 400, warmup = 100;
    Timings without, with;
    for (auto _ : state) {
        for (int r = 0; r < rounds; ++r) {  // alternate, so drifts of the machine hit both alike
            setenv("DISABLE_XR_APILAYER_INTENTBODY_full_body", "1", 1);
            if (!run_app(warmup, frames, false, &without)) return state.SkipWithError("run without the layer failed");
            unsetenv("DISABLE_XR_APILAYER_INTENTBODY_full_body");
            if (!run_app(warmup, frames, true, &with)) return state.SkipWithError("run with the layer failed");
        }
    }
    const double m0 = quantile(without.frame, 0.5), m1 = quantile(with.frame, 0.5);
    const double p0 = quantile(without.frame, 0.99), p1 = quantile(with.frame, 0.99);
    state.counters["frame_us_without_median"] = m0;
    state.counters["frame_us_with_median"] = m1;
    state.counters["frame_us_added_median"] = m1 - m0;
    state.counters["frame_us_without_p99"] = p0;
    state.counters["frame_us_with_p99"] = p1;
    state.counters["frame_us_added_p99"] = p1 - p0;
    state.counters["waitframe_us_added_median"] = quantile(with.wait, 0.5) - quantile(without.wait, 0.5);
    state.counters["sync_us_added_median"] = quantile(with.sync, 0.5) - quantile(without.sync, 0.5);
    state.counters["locate_body_us_median"] = quantile(with.body, 0.5);
    state.counters["locate_body_us_p99"] = quantile(with.body, 0.99);
    state.counters["body_active_pct"] = with.frame.empty() ? 0 : 100.0 * with.active_frames / double(with.frame.size());
    state.counters["added_pct_of_90Hz_frame_p99"] = 100.0 * (p1 - p0) / 11111.1;
}
BENCHMARK(BM_LayerOverhead)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
