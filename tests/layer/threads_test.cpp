// Every entry point the layer serves, called from four app threads at once as the OpenXR spec
// allows, for INTENTBODY_STRESS_SECONDS (default 3 s in the normal suite; scripts/sanitize runs
// 10 s under TSan and ASan): one thread waits for frames of a session, one syncs actions and
// locates spaces in it, one locates and creates/destroys FB trackers, one does the same with HTC
// trackers, and both tracker threads also create and destroy sessions of their own (their own
// frames, trackers and estimator workers) on the same instance. Meanwhile the session's workers
// publish bodies and its recorder drains the tracking buffer. Every call must succeed (or fail
// with the code the spec names), nothing may be written outside the caller's arrays, the bodies
// must become active, and at the end every space, session and thread the layer made is gone.
// The layer is driven in process with hand-built loader structs on a fake next layer
// (as tests/layer/layer_hot_path_test.cpp does); the fake is itself thread-safe (atomics only),
// so a ThreadSanitizer report here is the layer's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "estimator/model_file.h"
#include "layer/body_trackers.h"
#include "layer/instance.h"
#include "layer/session.h"
#include "training/random_model.h"
#include "xr/body_tracking_ext.h"
#include "xr/loader_interfaces.h"
#include "support/layer_in_process.h"
#include "support/process.h"

namespace {

using Clock = std::chrono::steady_clock;

// ---- a thread-safe fake next layer: handles carry their kind in the low 4 bits ----
enum Kind : uint64_t { kInstance = 1, kSession, kViewSpace, kBaseSpace, kLeftSpace, kRightSpace, kAppSpace, kActionSet, kAction };
std::atomic<uint64_t> g_serial{0x100};
template <typename H>
H new_handle(Kind kind) {
    return reinterpret_cast<H>((g_serial.fetch_add(1) << 4) | kind);
}
template <typename H>
Kind kind_of(H h) {
    return Kind(reinterpret_cast<uint64_t>(h) & 0xFu);
}
// What the layer created and destroyed of the runtime's objects (the app's spaces below are made
// up by the test, never through the fake).
std::atomic<int> g_live_spaces{0}, g_live_sessions{0};
std::atomic<XrTime> g_latest_time{0};  // the latest predicted display time handed out

XrPath path_of(const char* s) { return std::hash<std::string>{}(s) | 1; }

// A display time now plus one frame: real time, so the worker's "stale input" rule (0.5 s) holds.
XrTime display_time_now() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count() +
           1'000'000'000 + 11'111'111;
}

// Head and hands as a seated user's, moving slowly; the layer's and the app's base spaces at the origin.
XrPosef fake_pose(Kind kind, XrTime time) {
    const float w = float(std::fmod(double(time) * 1e-9, 1000.0) * 3.14159);
    switch (kind) {
        case kViewSpace: return {{0, 0.1f * std::sin(w), 0, std::sqrt(1.f - 0.01f * std::sin(w) * std::sin(w))}, {0.05f * std::sin(w), 1.2f, 0}};
        case kLeftSpace: return {{0, 0, 0, 1}, {-0.25f, 0.9f + 0.2f * std::sin(w), -0.3f}};
        case kRightSpace: return {{0, 0, 0, 1}, {0.25f, 0.9f - 0.2f * std::sin(w), -0.3f}};
        default: return {{0, 0, 0, 1}, {0, 0, 0}};
    }
}

XrResult XRAPI_CALL f_destroy_instance(XrInstance) { return XR_SUCCESS; }
XrResult XRAPI_CALL f_string_to_path(XrInstance, const char* s, XrPath* out) {
    *out = path_of(s);
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_session(XrInstance, const XrSessionCreateInfo*, XrSession* out) {
    *out = new_handle<XrSession>(kSession);
    ++g_live_sessions;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_destroy_session(XrSession s) {
    if (kind_of(s) != kSession) return XR_ERROR_HANDLE_INVALID;
    --g_live_sessions;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_enum_ref(XrSession, uint32_t cap, uint32_t* n, XrReferenceSpaceType* out) {
    *n = 1;
    if (cap) out[0] = XR_REFERENCE_SPACE_TYPE_STAGE;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_ref(XrSession, const XrReferenceSpaceCreateInfo* ci, XrSpace* out) {
    *out = new_handle<XrSpace>(ci->referenceSpaceType == XR_REFERENCE_SPACE_TYPE_VIEW ? kViewSpace : kBaseSpace);
    ++g_live_spaces;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_action_space(XrSession, const XrActionSpaceCreateInfo* ci, XrSpace* out) {
    *out = new_handle<XrSpace>(ci->subactionPath == path_of("/user/hand/left") ? kLeftSpace : kRightSpace);
    ++g_live_spaces;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_destroy_space(XrSpace) {
    --g_live_spaces;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_locate(XrSpace space, XrSpace, XrTime time, XrSpaceLocation* loc) {
    if (!loc || time <= 0) return XR_ERROR_VALIDATION_FAILURE;
    loc->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
                         XR_SPACE_LOCATION_POSITION_TRACKED_BIT | XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
    loc->pose = fake_pose(kind_of(space), time);
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_set(XrInstance, const XrActionSetCreateInfo*, XrActionSet* out) {
    *out = new_handle<XrActionSet>(kActionSet);
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_action(XrActionSet, const XrActionCreateInfo*, XrAction* out) {
    *out = new_handle<XrAction>(kAction);
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_suggest(XrInstance, const XrInteractionProfileSuggestedBinding* sb) {
    return sb->countSuggestedBindings == 0 || !sb->suggestedBindings ? XR_ERROR_VALIDATION_FAILURE : XR_SUCCESS;
}
XrResult XRAPI_CALL f_attach(XrSession, const XrSessionActionSetsAttachInfo* info) {
    return info->countActionSets == 0 || !info->actionSets ? XR_ERROR_VALIDATION_FAILURE : XR_SUCCESS;
}
XrResult XRAPI_CALL f_sync(XrSession, const XrActionsSyncInfo* info) {
    return info && info->type == XR_TYPE_ACTIONS_SYNC_INFO ? XR_SUCCESS : XR_ERROR_VALIDATION_FAILURE;
}
XrResult XRAPI_CALL f_wait(XrSession, const XrFrameWaitInfo*, XrFrameState* fs) {
    const XrTime t = display_time_now();
    fs->predictedDisplayTime = t;
    fs->predictedDisplayPeriod = 11'111'111;
    fs->shouldRender = XR_TRUE;
    XrTime seen = g_latest_time.load();
    while (seen < t && !g_latest_time.compare_exchange_weak(seen, t)) {
    }
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_sysprops(XrInstance, XrSystemId, XrSystemProperties*) { return XR_SUCCESS; }
XrResult XRAPI_CALL f_enum_ext(const char*, uint32_t, uint32_t* n, XrExtensionProperties*) {
    *n = 0;  // the runtime has no body tracking of its own: the layer serves it
    return XR_SUCCESS;
}

XrResult XRAPI_CALL fake_gipa(XrInstance, const char* name, PFN_xrVoidFunction* fn) {
    static const std::map<std::string, PFN_xrVoidFunction> table = {
        {"xrDestroyInstance", reinterpret_cast<PFN_xrVoidFunction>(&f_destroy_instance)},
        {"xrStringToPath", reinterpret_cast<PFN_xrVoidFunction>(&f_string_to_path)},
        {"xrCreateSession", reinterpret_cast<PFN_xrVoidFunction>(&f_create_session)},
        {"xrDestroySession", reinterpret_cast<PFN_xrVoidFunction>(&f_destroy_session)},
        {"xrEnumerateReferenceSpaces", reinterpret_cast<PFN_xrVoidFunction>(&f_enum_ref)},
        {"xrCreateReferenceSpace", reinterpret_cast<PFN_xrVoidFunction>(&f_create_ref)},
        {"xrCreateActionSpace", reinterpret_cast<PFN_xrVoidFunction>(&f_create_action_space)},
        {"xrDestroySpace", reinterpret_cast<PFN_xrVoidFunction>(&f_destroy_space)},
        {"xrLocateSpace", reinterpret_cast<PFN_xrVoidFunction>(&f_locate)},
        {"xrCreateActionSet", reinterpret_cast<PFN_xrVoidFunction>(&f_create_set)},
        {"xrCreateAction", reinterpret_cast<PFN_xrVoidFunction>(&f_create_action)},
        {"xrSuggestInteractionProfileBindings", reinterpret_cast<PFN_xrVoidFunction>(&f_suggest)},
        {"xrAttachSessionActionSets", reinterpret_cast<PFN_xrVoidFunction>(&f_attach)},
        {"xrSyncActions", reinterpret_cast<PFN_xrVoidFunction>(&f_sync)},
        {"xrWaitFrame", reinterpret_cast<PFN_xrVoidFunction>(&f_wait)},
        {"xrGetSystemProperties", reinterpret_cast<PFN_xrVoidFunction>(&f_sysprops)},
        {"xrEnumerateInstanceExtensionProperties", reinterpret_cast<PFN_xrVoidFunction>(&f_enum_ext)},
    };
    auto it = table.find(name);
    *fn = it == table.end() ? nullptr : it->second;
    return *fn ? XR_SUCCESS : XR_ERROR_FUNCTION_UNSUPPORTED;
}
XrResult XRAPI_CALL fake_create(const XrInstanceCreateInfo*, const XrApiLayerCreateInfo*, XrInstance* out) {
    *out = new_handle<XrInstance>(kInstance);
    return XR_SUCCESS;
}

double stress_seconds() {
    const char* v = std::getenv("INTENTBODY_STRESS_SECONDS");
    const double s = v ? std::atof(v) : 3.0;
    return s > 0.0 ? s : 3.0;
}

int thread_count() {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) n += e.is_directory();
    return n;
}

// Failures seen on the app threads: counted, the first few kept with what was called.
class Failures {
public:
    void add(const std::string& what) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (++count_ <= 10) text_ += what + "\n";
    }
    void expect(bool ok, const char* what) {
        if (!ok) add(what);
    }
    void expect_result(XrResult got, XrResult want, const char* call) {
        if (got != want) add(std::string(call) + " returned " + std::to_string(got) + ", expected " + std::to_string(want));
    }
    int count() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return count_;
    }
    std::string text() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return text_;
    }

private:
    mutable std::mutex mutex_;
    int count_ = 0;
    std::string text_;
};

bool finite(const XrPosef& p) {
    return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
           std::isfinite(p.orientation.x) && std::isfinite(p.orientation.y) && std::isfinite(p.orientation.z) &&
           std::isfinite(p.orientation.w);
}
constexpr XrSpaceLocationFlags kValid = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;

// The layer's entry points, through its xrGetInstanceProcAddr as the loader would hand them out.
struct Layer {
    XrNegotiateApiLayerRequest req{XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST, XR_API_LAYER_INFO_STRUCT_VERSION,
                                   sizeof(XrNegotiateApiLayerRequest)};
    XrInstance inst = XR_NULL_HANDLE;
    template <typename F>
    F fn(const char* name) {
        PFN_xrVoidFunction f = nullptr;
        EXPECT_EQ(req.getInstanceProcAddr(inst, name, &f), XR_SUCCESS) << name;
        return reinterpret_cast<F>(f);
    }
    PFN_xrCreateSession create_session = nullptr;
    PFN_xrDestroySession destroy_session = nullptr;
    PFN_xrAttachSessionActionSets attach = nullptr;
    PFN_xrWaitFrame wait = nullptr;
    PFN_xrSyncActions sync = nullptr;
    PFN_xrLocateSpace locate_space = nullptr;
    PFN_xrCreateBodyTrackerFB create_fb = nullptr;
    PFN_xrDestroyBodyTrackerFB destroy_fb = nullptr;
    PFN_xrLocateBodyJointsFB locate_fb = nullptr;
    PFN_xrGetBodySkeletonFB skeleton_fb = nullptr;
    PFN_xrCreateBodyTrackerHTC create_htc = nullptr;
    PFN_xrDestroyBodyTrackerHTC destroy_htc = nullptr;
    PFN_xrLocateBodyJointsHTC locate_htc = nullptr;
    PFN_xrGetBodySkeletonHTC skeleton_htc = nullptr;

    XrResult create_instance(const std::string& config_path) {
        if (testing_support::negotiate_layer(&req) != XR_SUCCESS) return XR_ERROR_INITIALIZATION_FAILED;
        const testing_support::LayerCreateChain chain(fake_gipa, fake_create);
        const char* extensions[] = {XR_FB_BODY_TRACKING_EXTENSION_NAME, XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME,
                                    XR_HTC_BODY_TRACKING_EXTENSION_NAME};
        XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
        std::strcpy(ci.applicationInfo.applicationName, "threads");
        ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
        ci.enabledExtensionCount = 3;
        ci.enabledExtensionNames = extensions;
        setenv("INTENTBODY_CONFIG", config_path.c_str(), 1);
        unsetenv("INTENTBODY_RECORD");
        const XrResult r = req.createApiLayerInstance(&ci, &chain.info, &inst);
        unsetenv("INTENTBODY_CONFIG");
        if (XR_FAILED(r)) return r;
        create_session = fn<PFN_xrCreateSession>("xrCreateSession");
        destroy_session = fn<PFN_xrDestroySession>("xrDestroySession");
        attach = fn<PFN_xrAttachSessionActionSets>("xrAttachSessionActionSets");
        wait = fn<PFN_xrWaitFrame>("xrWaitFrame");
        sync = fn<PFN_xrSyncActions>("xrSyncActions");
        locate_space = fn<PFN_xrLocateSpace>("xrLocateSpace");
        create_fb = fn<PFN_xrCreateBodyTrackerFB>("xrCreateBodyTrackerFB");
        destroy_fb = fn<PFN_xrDestroyBodyTrackerFB>("xrDestroyBodyTrackerFB");
        locate_fb = fn<PFN_xrLocateBodyJointsFB>("xrLocateBodyJointsFB");
        skeleton_fb = fn<PFN_xrGetBodySkeletonFB>("xrGetBodySkeletonFB");
        create_htc = fn<PFN_xrCreateBodyTrackerHTC>("xrCreateBodyTrackerHTC");
        destroy_htc = fn<PFN_xrDestroyBodyTrackerHTC>("xrDestroyBodyTrackerHTC");
        locate_htc = fn<PFN_xrLocateBodyJointsHTC>("xrLocateBodyJointsHTC");
        skeleton_htc = fn<PFN_xrGetBodySkeletonHTC>("xrGetBodySkeletonHTC");
        return r;
    }
};

const XrActionSet kAppSet = reinterpret_cast<XrActionSet>(uint64_t(0x7770) | kActionSet);

XrResult attach_app_set(Layer& l, XrSession s) {
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.countActionSets = 1;
    ai.actionSets = &kAppSet;
    return l.attach(s, &ai);
}
XrResult sync_app_set(Layer& l, XrSession s) {
    const XrActiveActionSet active{kAppSet, XR_NULL_PATH};
    XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
    si.countActiveActionSets = 1;
    si.activeActionSets = &active;
    return l.sync(s, &si);
}

// Locates an FB tracker into an array with a guard element past its end; checks what came back.
// Returns whether the body was active.
bool locate_fb_checked(Layer& l, XrBodyTrackerFB t, uint32_t count, XrSpace space, Failures& f) {
    constexpr uint32_t kGuardFlags = 0xDEADu;
    std::vector<XrBodyJointLocationFB> joints(count + 1);
    joints[count].locationFlags = kGuardFlags;
    XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
    li.baseSpace = space;
    li.time = g_latest_time.load();
    XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
    out.jointCount = count;
    out.jointLocations = joints.data();
    const XrResult r = l.locate_fb(t, &li, &out);
    f.expect_result(r, XR_SUCCESS, "xrLocateBodyJointsFB");
    if (XR_FAILED(r)) return false;
    f.expect(joints[count].locationFlags == kGuardFlags, "xrLocateBodyJointsFB wrote past jointLocations");
    f.expect(out.jointCount == count, "xrLocateBodyJointsFB changed jointCount");
    f.expect(out.skeletonChangedCount >= 1, "xrLocateBodyJointsFB: skeletonChangedCount 0");
    const bool active = out.isActive == XR_TRUE;
    f.expect(active ? out.confidence > 0.f && out.confidence <= 1.f : out.confidence == 0.f,
             "xrLocateBodyJointsFB: confidence does not match isActive");
    for (uint32_t j = 0; j < count; ++j) {
        f.expect(finite(joints[j].pose), "xrLocateBodyJointsFB: a joint is not finite");
        f.expect(joints[j].locationFlags == (active ? kValid : 0u), "xrLocateBodyJointsFB: joint flags do not match isActive");
    }
    return active;
}

struct HtcResult {
    bool active = false;
    uint32_t generation = 0;
};
HtcResult locate_htc_checked(Layer& l, XrBodyTrackerHTC t, XrSpace space, Failures& f) {
    std::vector<XrBodyJointLocationHTC> joints(XR_BODY_JOINT_COUNT_HTC + 1);
    joints[XR_BODY_JOINT_COUNT_HTC].locationFlags = 0xBEEFu;
    XrBodyJointsLocateInfoHTC li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
    li.baseSpace = space;
    li.time = g_latest_time.load();
    XrBodyJointLocationsHTC out{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
    out.jointLocationCount = XR_BODY_JOINT_COUNT_HTC;
    out.jointLocations = joints.data();
    const XrResult r = l.locate_htc(t, &li, &out);
    f.expect_result(r, XR_SUCCESS, "xrLocateBodyJointsHTC");
    if (XR_FAILED(r)) return {};
    f.expect(joints[XR_BODY_JOINT_COUNT_HTC].locationFlags == 0xBEEFu, "xrLocateBodyJointsHTC wrote past jointLocations");
    const bool active = out.combinedLocationFlags == kValid;
    f.expect(active == (out.confidenceLevel != XR_BODY_JOINT_CONFIDENCE_NONE_HTC),
             "xrLocateBodyJointsHTC: confidence does not match the flags");
    for (uint32_t j = 0; j < XR_BODY_JOINT_COUNT_HTC; ++j) {
        f.expect(finite(joints[j].pose), "xrLocateBodyJointsHTC: a joint is not finite");
        f.expect(joints[j].locationFlags == out.combinedLocationFlags, "xrLocateBodyJointsHTC: joint flags differ");
    }
    f.expect(out.skeletonGenerationId >= 1, "xrLocateBodyJointsHTC: generation 0");
    return {active, out.skeletonGenerationId};
}

// A session of a tracker thread's own, start to end: attach, a tracker (its worker), a few frames
// with input, locate, then the session destroyed with the tracker still alive (children die with
// it) or after destroying it. Returns the tracker handle, invalid afterwards.
uint64_t own_session_cycle(Layer& l, bool htc, bool destroy_tracker_first, XrSpace app_space, Failures& f) {
    XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
    XrSession s = XR_NULL_HANDLE;
    f.expect_result(l.create_session(l.inst, &sci, &s), XR_SUCCESS, "xrCreateSession (own session)");
    if (s == XR_NULL_HANDLE) return 0;
    f.expect_result(attach_app_set(l, s), XR_SUCCESS, "xrAttachSessionActionSets (own session)");
    uint64_t id = 0;
    if (htc) {
        XrBodyTrackerCreateInfoHTC ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
        ci.bodyJointSet = XR_BODY_JOINT_SET_FULL_HTC;
        XrBodyTrackerHTC t = XR_NULL_HANDLE;
        f.expect_result(l.create_htc(s, &ci, &t), XR_SUCCESS, "xrCreateBodyTrackerHTC (own session)");
        id = reinterpret_cast<uint64_t>(t);
    } else {
        XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
        ci.bodyJointSet = XR_BODY_JOINT_SET_DEFAULT_FB;
        XrBodyTrackerFB t = XR_NULL_HANDLE;
        f.expect_result(l.create_fb(s, &ci, &t), XR_SUCCESS, "xrCreateBodyTrackerFB (own session)");
        id = reinterpret_cast<uint64_t>(t);
    }
    for (int i = 0; i < 8 && id; ++i) {
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        f.expect_result(l.wait(s, nullptr, &fs), XR_SUCCESS, "xrWaitFrame (own session)");
        f.expect_result(sync_app_set(l, s), XR_SUCCESS, "xrSyncActions (own session)");
        if (htc) locate_htc_checked(l, reinterpret_cast<XrBodyTrackerHTC>(id), app_space, f);
        else locate_fb_checked(l, reinterpret_cast<XrBodyTrackerFB>(id), XR_BODY_JOINT_COUNT_FB, app_space, f);
    }
    if (destroy_tracker_first && id) {
        const XrResult r = htc ? l.destroy_htc(reinterpret_cast<XrBodyTrackerHTC>(id))
                               : l.destroy_fb(reinterpret_cast<XrBodyTrackerFB>(id));
        f.expect_result(r, XR_SUCCESS, "xrDestroyBodyTracker (own session)");
    }
    f.expect_result(l.destroy_session(s), XR_SUCCESS, "xrDestroySession (own session)");
    return id;
}

TEST(LayerThreads, FourAppThreadsCallTheEntryPointsAtOnceWhileSessionsComeAndGo) {
    const double seconds = stress_seconds();
    // ThreadSanitizer starts a thread of its own with the process's second thread: start one first,
    // so only the threads the layer starts are counted.
    std::thread([] {}).join();
    const int threads_before = thread_count();
    const std::string dir = testing_support::make_temp_dir("threads");
    const std::string model = dir + "/random_h32.safetensors";
    intentbody::save_model(model, intentbody::random_model(32, 5));
    // Recording on: every session also has the recorder's thread draining its tracking buffer.
    testing_support::write_text(dir + "/layer.json", R"({"log_level": "error", "model": ")" + model +
                                                         R"(", "record": ")" + dir + R"(/rec.csv"})");
    Layer l;
    ASSERT_EQ(l.create_instance(dir + "/layer.json"), XR_SUCCESS);

    // The shared session: attached by the app, one tracker of each API created before the threads.
    XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
    XrSession session = XR_NULL_HANDLE;
    ASSERT_EQ(l.create_session(l.inst, &sci, &session), XR_SUCCESS);
    ASSERT_EQ(attach_app_set(l, session), XR_SUCCESS);
    {
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        ASSERT_EQ(l.wait(session, nullptr, &fs), XR_SUCCESS);  // a display time for the first locates
    }
    XrBodyTrackerCreateInfoFB fbci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    fbci.bodyJointSet = XR_BODY_JOINT_SET_DEFAULT_FB;
    XrBodyTrackerFB fb = XR_NULL_HANDLE;
    ASSERT_EQ(l.create_fb(session, &fbci, &fb), XR_SUCCESS);
    XrBodyTrackerCreateInfoHTC htcci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    htcci.bodyJointSet = XR_BODY_JOINT_SET_FULL_HTC;
    XrBodyTrackerHTC htc = XR_NULL_HANDLE;
    ASSERT_EQ(l.create_htc(session, &htcci, &htc), XR_SUCCESS);
    const XrSpace app_space = new_handle<XrSpace>(kAppSpace), app_head = new_handle<XrSpace>(kViewSpace);

    Failures f;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    const auto running = [&] { return Clock::now() < deadline; };
    std::atomic<long> frames{0}, syncs{0}, space_locates{0}, fb_locates{0}, fb_active{0}, htc_locates{0}, htc_active{0},
        trackers_churned{0}, own_sessions{0};

    // 1: the frame loop of the shared session (one thread: xrWaitFrame is externally synchronized).
    std::thread frame_thread([&] {
        while (running()) {
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            f.expect_result(l.wait(session, nullptr, &fs), XR_SUCCESS, "xrWaitFrame");
            ++frames;
            std::this_thread::sleep_for(std::chrono::milliseconds(3));
        }
    });
    // 2: input: syncs actions and locates the app's spaces, as fast as it can.
    std::thread input_thread([&] {
        while (running()) {
            f.expect_result(sync_app_set(l, session), XR_SUCCESS, "xrSyncActions");
            ++syncs;
            const XrTime t = g_latest_time.load();
            XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
            f.expect_result(l.locate_space(app_head, app_space, t, &loc), XR_SUCCESS, "xrLocateSpace");
            const XrPosef want = fake_pose(kViewSpace, t);
            f.expect(std::memcmp(&loc.pose, &want, sizeof want) == 0, "xrLocateSpace: the app's pose was changed");
            ++space_locates;
            std::this_thread::yield();
        }
    });
    // 3 and 4: locate the shared session's trackers; create and destroy trackers and own sessions.
    std::thread fb_thread([&] {
        auto next_session = Clock::now();
        for (long i = 0; running(); ++i) {
            fb_active += locate_fb_checked(l, fb, XR_BODY_JOINT_COUNT_FB, app_space, f);
            ++fb_locates;
            if (i % 16 == 0) {
                std::vector<XrBodySkeletonJointFB> joints(XR_BODY_JOINT_COUNT_FB);
                XrBodySkeletonFB sk{XR_TYPE_BODY_SKELETON_FB};
                sk.jointCount = XR_BODY_JOINT_COUNT_FB;
                sk.joints = joints.data();
                f.expect_result(l.skeleton_fb(fb, &sk), XR_SUCCESS, "xrGetBodySkeletonFB");
                for (const auto& j : joints) f.expect(finite(j.pose), "xrGetBodySkeletonFB: a joint is not finite");
            }
            if (i % 8 == 0) {  // a short-lived full-body (Meta) tracker on the shared session
                XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
                ci.bodyJointSet = XR_BODY_JOINT_SET_FULL_BODY_META;
                XrBodyTrackerFB t = XR_NULL_HANDLE;
                f.expect_result(l.create_fb(session, &ci, &t), XR_SUCCESS, "xrCreateBodyTrackerFB (Meta)");
                locate_fb_checked(l, t, XR_FULL_BODY_JOINT_COUNT_META, app_space, f);
                f.expect_result(l.destroy_fb(t), XR_SUCCESS, "xrDestroyBodyTrackerFB");
                ++trackers_churned;
            }
            if (Clock::now() >= next_session) {
                const uint64_t gone = own_session_cycle(l, false, own_sessions % 2 == 0, app_space, f);
                ++own_sessions;
                std::vector<XrBodyJointLocationFB> joints(XR_BODY_JOINT_COUNT_FB);
                XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
                li.baseSpace = app_space;
                li.time = g_latest_time.load();
                XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
                out.jointCount = XR_BODY_JOINT_COUNT_FB;
                out.jointLocations = joints.data();
                f.expect_result(l.locate_fb(reinterpret_cast<XrBodyTrackerFB>(gone), &li, &out), XR_ERROR_HANDLE_INVALID,
                                "xrLocateBodyJointsFB on a tracker of a destroyed session");
                next_session = Clock::now() + std::chrono::milliseconds(150);
            }
        }
    });
    std::thread htc_thread([&] {
        auto next_session = Clock::now() + std::chrono::milliseconds(75);
        for (long i = 0; running(); ++i) {
            const HtcResult r = locate_htc_checked(l, htc, app_space, f);
            htc_active += r.active;
            ++htc_locates;
            if (i % 16 == 0 && r.generation) {
                std::vector<XrBodySkeletonJointHTC> joints(XR_BODY_JOINT_COUNT_HTC);
                XrBodySkeletonHTC sk{XR_TYPE_BODY_SKELETON_HTC};
                sk.jointCount = XR_BODY_JOINT_COUNT_HTC;
                sk.joints = joints.data();
                f.expect_result(l.skeleton_htc(htc, app_space, r.generation, &sk), XR_SUCCESS, "xrGetBodySkeletonHTC");
                for (const auto& j : joints) f.expect(finite(j.pose), "xrGetBodySkeletonHTC: a joint is not finite");
            }
            if (i % 8 == 0) {
                XrBodyTrackerHTC t = XR_NULL_HANDLE;
                f.expect_result(l.create_htc(session, &htcci, &t), XR_SUCCESS, "xrCreateBodyTrackerHTC");
                locate_htc_checked(l, t, app_space, f);
                f.expect_result(l.destroy_htc(t), XR_SUCCESS, "xrDestroyBodyTrackerHTC");
                f.expect_result(l.destroy_htc(t), XR_ERROR_HANDLE_INVALID, "xrDestroyBodyTrackerHTC twice");
                ++trackers_churned;
            }
            if (Clock::now() >= next_session) {
                own_session_cycle(l, true, own_sessions % 2 == 1, app_space, f);
                ++own_sessions;
                next_session = Clock::now() + std::chrono::milliseconds(150);
            }
        }
    });
    frame_thread.join();
    input_thread.join();
    fb_thread.join();
    htc_thread.join();

    std::printf("%.1f s: %ld frames, %ld syncs, %ld xrLocateSpace, FB %ld locates (%ld active), HTC %ld (%ld active), "
                "%ld trackers and %ld own sessions created and destroyed\n",
                seconds, frames.load(), syncs.load(), space_locates.load(), fb_locates.load(), fb_active.load(),
                htc_locates.load(), htc_active.load(), trackers_churned.load(), own_sessions.load());
    EXPECT_EQ(f.count(), 0) << f.text();
    // The test did what it says: every kind of call ran many times, bodies came out active (the
    // worker published while all this went on), sessions came and went.
    EXPECT_GT(frames.load(), 50);
    EXPECT_GT(syncs.load(), 100);
    EXPECT_GT(fb_active.load(), 10);
    EXPECT_GT(htc_active.load(), 10);
    EXPECT_GE(trackers_churned.load(), 10);
    EXPECT_GE(own_sessions.load(), 4);
    intentbody::layer::SessionState* s = intentbody::layer::find_session(session);
    ASSERT_NE(s, nullptr);
    const intentbody::layer::EstimatorWorker* w = s->body_tracking->ready.load();
    ASSERT_NE(w, nullptr);
    EXPECT_GT(w->frames_published(), 10u);

    EXPECT_EQ(l.destroy_fb(fb), XR_SUCCESS);
    EXPECT_EQ(l.destroy_htc(htc), XR_SUCCESS);
    EXPECT_EQ(l.destroy_session(session), XR_SUCCESS);
    EXPECT_EQ(g_live_sessions.load(), 0) << "sessions the runtime still has";
    EXPECT_EQ(g_live_spaces.load(), 0) << "spaces the layer created and did not destroy";
    EXPECT_EQ(l.fn<PFN_xrDestroyInstance>("xrDestroyInstance")(l.inst), XR_SUCCESS);
    EXPECT_EQ(thread_count(), threads_before) << "threads left behind (estimator workers, recorders)";
}

}  // namespace
