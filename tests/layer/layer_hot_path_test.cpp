// The layer's per-frame path (xrWaitFrame, xrSyncActions, sampling, the tracking buffer) must not
// allocate: the layer is driven in-process through its negotiated entry points on top of a fake
// next layer, counting the app thread's allocations (tests/support/heap_counter.h). Also checks that NaN poses from the runtime
// never reach the tracking buffer.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/model.h"
#include "xr/body_tracking_ext.h"
#include "layer/body_placement.h"
#include "layer/body_trackers.h"
#include "layer/entry_point.h"
#include "layer/log.h"
#include "layer/instance.h"
#include "xr/loader_interfaces.h"
#include "layer/session.h"
#include "training/random_model.h"
#include "support/heap_counter.h"
#include "support/layer_in_process.h"
#include "support/process.h"

namespace {

// ---- a fake next layer: just enough runtime for the layer's own calls ----
std::atomic<uint64_t> g_next_handle{0x1000};
XrTime g_time = 1'000'000'000;
bool g_nan_left = false;
template <typename H>
H new_handle() {
    return reinterpret_cast<H>(++g_next_handle);
}

int g_instances_destroyed = 0;
XrResult XRAPI_CALL f_destroy_instance(XrInstance) {
    ++g_instances_destroyed;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_string_to_path(XrInstance, const char* s, XrPath* out) {
    *out = std::hash<std::string>{}(s) | 1;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_session(XrInstance, const XrSessionCreateInfo*, XrSession* out) {
    *out = new_handle<XrSession>();
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_destroy_session(XrSession) { return XR_SUCCESS; }
XrResult XRAPI_CALL f_enum_ref(XrSession, uint32_t cap, uint32_t* n, XrReferenceSpaceType* out) {
    *n = 1;
    if (cap) out[0] = XR_REFERENCE_SPACE_TYPE_STAGE;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_ref(XrSession, const XrReferenceSpaceCreateInfo*, XrSpace* out) {
    *out = new_handle<XrSpace>();
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_action_space(XrSession, const XrActionSpaceCreateInfo* ci, XrSpace* out) {
    *out = new_handle<XrSpace>();
    return XR_SUCCESS;
}
int g_spaces_destroyed = 0;
XrResult XRAPI_CALL f_destroy_space(XrSpace) {
    ++g_spaces_destroyed;
    return XR_SUCCESS;
}
XrSpace g_first_action_space = XR_NULL_HANDLE;
XrSpace g_nan_space = XR_NULL_HANDLE;  // located from: a NaN pose flagged valid
XrResult XRAPI_CALL f_locate(XrSpace space, XrSpace, XrTime, XrSpaceLocation* loc) {
    loc->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
    loc->pose = {{0, 0, 0, 1}, {0.1f, 1.5f, -0.2f}};
    if (g_nan_left && space == g_first_action_space) loc->pose.position.x = std::nanf("");
    if (g_nan_space != XR_NULL_HANDLE && space == g_nan_space) loc->pose.orientation.w = std::nanf("");
    return XR_SUCCESS;
}
bool g_fail_create_set = false;
int g_create_set_calls = 0;
XrResult XRAPI_CALL f_create_set(XrInstance, const XrActionSetCreateInfo*, XrActionSet* out) {
    ++g_create_set_calls;
    if (g_fail_create_set) return XR_ERROR_LIMIT_REACHED;
    *out = new_handle<XrActionSet>();
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_action(XrActionSet, const XrActionCreateInfo*, XrAction* out) {
    *out = new_handle<XrAction>();
    return XR_SUCCESS;
}
// Strict as the specification asks: no bindings, or no action sets, is a validation failure.
XrResult XRAPI_CALL f_suggest(XrInstance, const XrInteractionProfileSuggestedBinding* sb) {
    return sb->countSuggestedBindings == 0 || !sb->suggestedBindings ? XR_ERROR_VALIDATION_FAILURE : XR_SUCCESS;
}
XrResult XRAPI_CALL f_attach(XrSession, const XrSessionActionSetsAttachInfo* info) {
    return info->countActionSets == 0 || !info->actionSets ? XR_ERROR_VALIDATION_FAILURE : XR_SUCCESS;
}
// What the layer passed down in its xrSyncActions calls (fixed storage: the hot path counts
// allocations), and a runtime that refuses any call naming one given set (the layer's) when asked to.
int g_sync_calls = 0;
uint32_t g_last_sync_count = 0;
XrActiveActionSet g_last_sync_sets[8] = {};
XrActionSet g_refuse_sync_with = XR_NULL_HANDLE;
// The layer syncs from the app's frame thread (apps that do not sync) and in the app's own
// xrSyncActions, which may run on another thread (WaitFrameAndSyncActionsOnTwoThreads).
std::mutex g_sync_mutex;
XrResult XRAPI_CALL f_sync(XrSession, const XrActionsSyncInfo* info) {
    std::lock_guard<std::mutex> lock(g_sync_mutex);
    ++g_sync_calls;
    g_last_sync_count = info->countActiveActionSets;
    for (uint32_t i = 0; i < info->countActiveActionSets && i < 8; ++i) g_last_sync_sets[i] = info->activeActionSets[i];
    for (uint32_t i = 0; i < info->countActiveActionSets; ++i)
        if (g_refuse_sync_with != XR_NULL_HANDLE && info->activeActionSets[i].actionSet == g_refuse_sync_with)
            return XR_ERROR_ACTIONSET_NOT_ATTACHED;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_wait(XrSession, const XrFrameWaitInfo*, XrFrameState* fs) {
    g_time += 11'111'111;
    fs->predictedDisplayTime = g_time;
    fs->predictedDisplayPeriod = 11'111'111;
    fs->shouldRender = XR_TRUE;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_sysprops(XrInstance, XrSystemId, XrSystemProperties*) { return XR_SUCCESS; }

const std::map<std::string, PFN_xrVoidFunction>& fake_table() {
    static const std::map<std::string, PFN_xrVoidFunction> t = {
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
    };
    return t;
}
XrResult XRAPI_CALL fake_gipa(XrInstance, const char* name, PFN_xrVoidFunction* fn) {
    auto it = fake_table().find(name);
    *fn = it == fake_table().end() ? nullptr : it->second;
    return *fn ? XR_SUCCESS : XR_ERROR_FUNCTION_UNSUPPORTED;
}
XrResult XRAPI_CALL fake_create(const XrInstanceCreateInfo*, const XrApiLayerCreateInfo*, XrInstance* out) {
    *out = new_handle<XrInstance>();
    return XR_SUCCESS;
}

}  // namespace

namespace {

template <typename F>
F lookup(PFN_xrGetInstanceProcAddr gipa, XrInstance inst, const char* name) {
    PFN_xrVoidFunction fn = nullptr;
    EXPECT_EQ(gipa(inst, name, &fn), XR_SUCCESS) << name;
    return reinterpret_cast<F>(fn);
}

TEST(LayerHotPath, FrameLoopDoesNotAllocateAndNeverRecordsNaN) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    const std::string dir = testing_support::make_temp_dir("hotpath");
    testing_support::write_text(dir + "/layer.json", R"({"log_level": "warn"})");
    setenv("INTENTBODY_CONFIG", (dir + "/layer.json").c_str(), 1);
    unsetenv("INTENTBODY_RECORD");

    XrNegotiateApiLayerRequest req, other;
    ASSERT_EQ(testing_support::negotiate_layer(&req), XR_SUCCESS);
    EXPECT_EQ(testing_support::negotiate_layer(&other, "XR_APILAYER_OTHER"), XR_ERROR_INITIALIZATION_FAILED);

    const testing_support::LayerCreateChain chain(fake_gipa, fake_create);
    const XrApiLayerCreateInfo& lci = chain.info;
    XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
    std::strcpy(ci.applicationInfo.applicationName, "hot_path");
    ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    XrInstance inst = XR_NULL_HANDLE;
    // A malformed loader struct is refused, never crashes.
    XrApiLayerCreateInfo bad = lci;
    bad.structSize = 3;
    EXPECT_EQ(req.createApiLayerInstance(&ci, &bad, &inst), XR_ERROR_INITIALIZATION_FAILED);
    ASSERT_EQ(req.createApiLayerInstance(&ci, &lci, &inst), XR_SUCCESS);

    auto gipa = req.getInstanceProcAddr;
    auto create_session = lookup<PFN_xrCreateSession>(gipa, inst, "xrCreateSession");
    auto attach = lookup<PFN_xrAttachSessionActionSets>(gipa, inst, "xrAttachSessionActionSets");
    auto sync = lookup<PFN_xrSyncActions>(gipa, inst, "xrSyncActions");
    auto wait = lookup<PFN_xrWaitFrame>(gipa, inst, "xrWaitFrame");
    auto destroy_session = lookup<PFN_xrDestroySession>(gipa, inst, "xrDestroySession");
    auto destroy_instance = lookup<PFN_xrDestroyInstance>(gipa, inst, "xrDestroyInstance");

    XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
    XrSession session;
    ASSERT_EQ(create_session(inst, &sci, &session), XR_SUCCESS);
    XrActionSet app_set = reinterpret_cast<XrActionSet>(0x77);
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.countActionSets = 1;
    ai.actionSets = &app_set;
    ASSERT_EQ(attach(session, &ai), XR_SUCCESS);
    intentbody::layer::SessionState* s = intentbody::layer::find_session(session);
    ASSERT_NE(s, nullptr);
    g_first_action_space = s->left_space;
    ASSERT_NE(g_first_action_space, XR_NULL_HANDLE);

    const XrActiveActionSet active{app_set, XR_NULL_PATH};
    XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
    si.countActiveActionSets = 1;
    si.activeActionSets = &active;
    auto frame = [&] {
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        ASSERT_EQ(wait(session, nullptr, &fs), XR_SUCCESS);
        ASSERT_EQ(sync(session, &si), XR_SUCCESS);
    };
    for (int i = 0; i < 20; ++i) frame();  // warm-up: lazy set-up may allocate
    heap_counter::Region counting;  // the app's thread: the frame loop must not allocate
    for (int i = 0; i < 2000; ++i) frame();
    counting.stop();
    const long allocs = counting.allocations();
    std::printf("layer frame loop: %ld allocations over 2000 frames\n", allocs);
    EXPECT_EQ(allocs, 0);
    EXPECT_EQ(s->buffer.count(), 2020u);

    g_nan_left = true;  // the runtime hands out a NaN pose for the left hand
    frame();
    intentbody::TrackingSample last;
    ASSERT_TRUE(s->buffer.latest(&last));
    EXPECT_EQ(last.flags, intentbody::kHeadValid | intentbody::kRightValid);
    EXPECT_TRUE(last.left.position.allFinite());
    EXPECT_FLOAT_EQ(last.left.position.x(), 0.1f);  // the last good pose
    g_nan_left = false;

    EXPECT_EQ(destroy_session(session), XR_SUCCESS);
    EXPECT_EQ(destroy_instance(inst), XR_SUCCESS);
    unsetenv("INTENTBODY_CONFIG");
}

// ---- the layer in-process with a config, for the tests below ----
struct InProcess {
    XrNegotiateApiLayerRequest req{XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST, XR_API_LAYER_INFO_STRUCT_VERSION,
                                   sizeof(XrNegotiateApiLayerRequest)};
    XrInstance inst = XR_NULL_HANDLE;
    XrSession session = XR_NULL_HANDLE;
    PFN_xrWaitFrame wait = nullptr;
    PFN_xrSyncActions sync = nullptr;

    // Negotiates, writes `config` as the layer's config and creates an instance with `extensions`.
    XrResult create_instance(const std::string& config, std::vector<const char*> extensions = {}) {
        const std::string dir = testing_support::make_temp_dir("inprocess");
        testing_support::write_text(dir + "/layer.json", config);
        setenv("INTENTBODY_CONFIG", (dir + "/layer.json").c_str(), 1);
        unsetenv("INTENTBODY_RECORD");
        if (testing_support::negotiate_layer(&req) != XR_SUCCESS) return XR_ERROR_INITIALIZATION_FAILED;
        const testing_support::LayerCreateChain chain(fake_gipa, fake_create);
        XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
        std::strcpy(ci.applicationInfo.applicationName, "in_process");
        ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
        ci.enabledExtensionCount = uint32_t(extensions.size());
        ci.enabledExtensionNames = extensions.empty() ? nullptr : extensions.data();
        const XrResult r = req.createApiLayerInstance(&ci, &chain.info, &inst);
        unsetenv("INTENTBODY_CONFIG");
        return r;
    }
    template <typename F>
    F fn(const char* name) {
        return lookup<F>(req.getInstanceProcAddr, inst, name);
    }
    bool create_session() {
        XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
        if (fn<PFN_xrCreateSession>("xrCreateSession")(inst, &sci, &session) != XR_SUCCESS) return false;
        wait = fn<PFN_xrWaitFrame>("xrWaitFrame");
        sync = fn<PFN_xrSyncActions>("xrSyncActions");
        return intentbody::layer::find_session(session) != nullptr;
    }
    void frame() {
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        EXPECT_EQ(wait(session, nullptr, &fs), XR_SUCCESS);
    }
    ~InProcess() {
        if (session) fn<PFN_xrDestroySession>("xrDestroySession")(session);
        if (inst) fn<PFN_xrDestroyInstance>("xrDestroyInstance")(inst);
    }
};

std::string random_model_path() {
    const std::string path = testing_support::make_temp_dir("inprocess-model") + "/random_h32.safetensors";
    intentbody::save_model(path, intentbody::random_model(32, 5));
    return path;
}

// A number out of double's range in the config made nlohmann::json throw out_of_range, which
// escaped the config reader: the app's xrCreateInstance failed with XR_ERROR_RUNTIME_FAILURE.
TEST(LayerInProcess, ConfigWithAnOutOfRangeNumberDoesNotFailTheInstance) {
    InProcess l;
    EXPECT_EQ(l.create_instance(R"({"log_level": "warn", "user_height_m": 1e400})"), XR_SUCCESS);
    ASSERT_NE(intentbody::layer::find_instance(l.inst), nullptr);
    EXPECT_EQ(intentbody::layer::find_instance(l.inst)->config.estimator.user_height_m,
              intentbody::layer::Config{}.estimator.user_height_m);
}

// Two-call idiom with the layer's own name: capacity > 0 with a null array is a validation error
// (it was dereferenced).
TEST(LayerInProcess, EnumerateOwnExtensionsWithNullArray) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "warn"})"), XR_SUCCESS);
    auto enumerate = l.fn<PFN_xrEnumerateInstanceExtensionProperties>("xrEnumerateInstanceExtensionProperties");
    uint32_t n = 0;
    ASSERT_EQ(enumerate("XR_APILAYER_INTENTBODY_full_body", 0, &n, nullptr), XR_SUCCESS);
    ASSERT_EQ(n, 3u);
    EXPECT_EQ(enumerate("XR_APILAYER_INTENTBODY_full_body", n, &n, nullptr), XR_ERROR_VALIDATION_FAILURE);
    std::vector<XrExtensionProperties> props(2, XrExtensionProperties{XR_TYPE_EXTENSION_PROPERTIES});
    EXPECT_EQ(enumerate("XR_APILAYER_INTENTBODY_full_body", 2, &n, props.data()), XR_ERROR_SIZE_INSUFFICIENT);
    EXPECT_EQ(n, 3u);
}

// When the runtime refuses the layer's action set, the layer's self-attach (for apps that never
// attach) was retried on every xrWaitFrame after frame 60: a runtime call and an error line per frame.
TEST(LayerInProcess, FailedActionSetIsNotRetriedEveryFrame) {
    InProcess l;
    g_fail_create_set = true;
    ASSERT_EQ(l.create_instance(R"({"log_level": "error"})"), XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    g_create_set_calls = 0;
    for (int i = 0; i < 300; ++i) l.frame();
    g_fail_create_set = false;
    EXPECT_LE(g_create_set_calls, 1) << "xrCreateActionSet called " << g_create_set_calls << " times in 300 frames";
}

// HTC: "a skeletonGenerationId that does not match any value returned ... during the current
// session" is the only invalid one; the layer kept the generations per tracker, so a second tracker
// of the same session was refused a generation the first had been given.
TEST(LayerInProcess, HTCSkeletonGenerationsArePerSession) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "warn"})", {XR_HTC_BODY_TRACKING_EXTENSION_NAME}), XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    for (int i = 0; i < 3; ++i) l.frame();
    auto create = l.fn<PFN_xrCreateBodyTrackerHTC>("xrCreateBodyTrackerHTC");
    auto locate = l.fn<PFN_xrLocateBodyJointsHTC>("xrLocateBodyJointsHTC");
    auto skeleton = l.fn<PFN_xrGetBodySkeletonHTC>("xrGetBodySkeletonHTC");
    auto destroy = l.fn<PFN_xrDestroyBodyTrackerHTC>("xrDestroyBodyTrackerHTC");
    XrBodyTrackerCreateInfoHTC ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    ci.bodyJointSet = XR_BODY_JOINT_SET_FULL_HTC;
    XrBodyTrackerHTC a = XR_NULL_HANDLE, b = XR_NULL_HANDLE;
    ASSERT_EQ(create(l.session, &ci, &a), XR_SUCCESS);
    ASSERT_EQ(create(l.session, &ci, &b), XR_SUCCESS);
    const XrSpace app_space = new_handle<XrSpace>();
    std::vector<XrBodySkeletonJointHTC> sk(XR_BODY_JOINT_COUNT_HTC);
    XrBodySkeletonHTC skel{XR_TYPE_BODY_SKELETON_HTC};
    skel.jointCount = XR_BODY_JOINT_COUNT_HTC;
    skel.joints = sk.data();
    EXPECT_EQ(skeleton(b, app_space, 1, &skel), XR_ERROR_VALIDATION_FAILURE);  // nothing returned yet
    std::vector<XrBodyJointLocationHTC> joints(XR_BODY_JOINT_COUNT_HTC);
    XrBodyJointsLocateInfoHTC li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
    li.baseSpace = app_space;
    li.time = g_time;
    XrBodyJointLocationsHTC out{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
    out.jointLocationCount = XR_BODY_JOINT_COUNT_HTC;
    out.jointLocations = joints.data();
    ASSERT_EQ(locate(a, &li, &out), XR_SUCCESS);
    ASSERT_GE(out.skeletonGenerationId, 1u);
    EXPECT_EQ(skeleton(a, app_space, out.skeletonGenerationId, &skel), XR_SUCCESS);
    EXPECT_EQ(skeleton(b, app_space, out.skeletonGenerationId, &skel), XR_SUCCESS);  // same session
    EXPECT_EQ(skeleton(b, app_space, out.skeletonGenerationId + 1, &skel), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(skeleton(b, app_space, 0, &skel), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(destroy(a), XR_SUCCESS);
    EXPECT_EQ(destroy(b), XR_SUCCESS);
}

// A runtime that flags a NaN pose valid for the layer's base space in the app's space: the body
// was reported active with NaN joints flagged valid. It must be inactive, every joint finite.
TEST(LayerInProcess, NaNBaseSpaceLocationNeverReachesTheApp) {
    InProcess l;
    ASSERT_EQ(l.create_instance("{\"log_level\": \"warn\", \"model\": \"" + random_model_path() + "\"}",
                                {XR_FB_BODY_TRACKING_EXTENSION_NAME}),
              XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    auto create = l.fn<PFN_xrCreateBodyTrackerFB>("xrCreateBodyTrackerFB");
    auto locate = l.fn<PFN_xrLocateBodyJointsFB>("xrLocateBodyJointsFB");
    auto destroy = l.fn<PFN_xrDestroyBodyTrackerFB>("xrDestroyBodyTrackerFB");
    XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    XrBodyTrackerFB t = XR_NULL_HANDLE;
    ASSERT_EQ(create(l.session, &ci, &t), XR_SUCCESS);
    intentbody::layer::SessionState* s = intentbody::layer::find_session(l.session);
    ASSERT_NE(s, nullptr);
    intentbody::layer::SessionBody* body = s->body_tracking.get();
    ASSERT_NE(body, nullptr);
    ASSERT_NE(body->worker, nullptr);
    const XrSpace app_space = new_handle<XrSpace>();
    std::vector<XrBodyJointLocationFB> joints(XR_BODY_JOINT_COUNT_FB);
    XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
    li.baseSpace = app_space;
    XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
    out.jointCount = XR_BODY_JOINT_COUNT_FB;
    out.jointLocations = joints.data();
    bool active = false;
    for (int round = 0; round < 60 && !active; ++round) {
        for (int i = 0; i < 10; ++i) l.frame();  // the app does not sync: the layer samples at xrWaitFrame
        body->worker->wait_until_idle(5.0);
        li.time = g_time;
        ASSERT_EQ(locate(t, &li, &out), XR_SUCCESS);
        active = out.isActive == XR_TRUE;
    }
    ASSERT_TRUE(active) << "the body never became active";
    g_nan_space = s->base_space;
    const XrResult r = locate(t, &li, &out);
    g_nan_space = XR_NULL_HANDLE;
    ASSERT_EQ(r, XR_SUCCESS);
    EXPECT_EQ(out.isActive, XR_FALSE);
    EXPECT_EQ(out.confidence, 0.f);
    for (const auto& j : joints) {
        EXPECT_EQ(j.locationFlags, 0u);
        const XrPosef& p = j.pose;
        EXPECT_TRUE(std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
                    std::isfinite(p.orientation.x) && std::isfinite(p.orientation.y) &&
                    std::isfinite(p.orientation.z) && std::isfinite(p.orientation.w));
    }
    EXPECT_EQ(destroy(t), XR_SUCCESS);
}

// xrSyncActions: the app's sets go down with the layer's set appended (the app's own array left
// as it was) and the layer samples the tracking; if the runtime refuses that merged call, the
// app's own call is made unchanged and its result is what the app gets.
// The layer merges its bindings and set into the app's calls; a call the runtime must refuse
// (conformance: countSuggestedBindings == 0, countActionSets == 0) must still be refused, and a
// refused attach must not count as the session's (the app's later, valid attach succeeds).
TEST(LayerInProcess, EmptySuggestionAndAttachAreRefusedAsWithoutTheLayer) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "error"})"), XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    sb.interactionProfile = 0x99;
    XrActionSuggestedBinding one{reinterpret_cast<XrAction>(0x55), 0x98};
    sb.suggestedBindings = &one;
    sb.countSuggestedBindings = 0;
    auto suggest = l.fn<PFN_xrSuggestInteractionProfileBindings>("xrSuggestInteractionProfileBindings");
    EXPECT_EQ(suggest(l.inst, &sb), XR_ERROR_VALIDATION_FAILURE);
    sb.countSuggestedBindings = 1;
    EXPECT_EQ(suggest(l.inst, &sb), XR_SUCCESS);

    intentbody::layer::SessionState* s = intentbody::layer::find_session(l.session);
    auto attach = l.fn<PFN_xrAttachSessionActionSets>("xrAttachSessionActionSets");
    XrActionSet app_set = reinterpret_cast<XrActionSet>(0x71);
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.actionSets = &app_set;
    ai.countActionSets = 0;
    EXPECT_EQ(attach(l.session, &ai), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_FALSE(s->attached);
    EXPECT_FALSE(s->layer_set_attached);
    ai.countActionSets = 1;
    EXPECT_EQ(attach(l.session, &ai), XR_SUCCESS);
    EXPECT_TRUE(s->attached);
    EXPECT_TRUE(s->layer_set_attached);
}

TEST(LayerInProcess, SyncActionsAppendsTheLayerSetAndFallsBackToTheAppsOwnCall) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "error"})"), XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    intentbody::layer::SessionState* s = intentbody::layer::find_session(l.session);
    XrActionSet app_sets[2] = {reinterpret_cast<XrActionSet>(0x71), reinterpret_cast<XrActionSet>(0x72)};
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.countActionSets = 2;
    ai.actionSets = app_sets;
    ASSERT_EQ(l.fn<PFN_xrAttachSessionActionSets>("xrAttachSessionActionSets")(l.session, &ai), XR_SUCCESS);
    ASSERT_TRUE(s->layer_set_attached);
    const XrActionSet layer_set = s->instance->action_set;
    ASSERT_NE(layer_set, XR_NULL_HANDLE);
    const XrPath left = 0x1234;
    const XrActiveActionSet active[2] = {{app_sets[0], XR_NULL_PATH}, {app_sets[1], left}};
    XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
    si.countActiveActionSets = 2;
    si.activeActionSets = active;

    l.frame();
    int calls = g_sync_calls;
    ASSERT_EQ(l.sync(l.session, &si), XR_SUCCESS);
    EXPECT_EQ(g_sync_calls, calls + 1);
    ASSERT_EQ(g_last_sync_count, 3u);
    EXPECT_EQ(g_last_sync_sets[0].actionSet, app_sets[0]);
    EXPECT_EQ(g_last_sync_sets[1].actionSet, app_sets[1]);
    EXPECT_EQ(g_last_sync_sets[1].subactionPath, left);
    EXPECT_EQ(g_last_sync_sets[2].actionSet, layer_set);
    EXPECT_EQ(g_last_sync_sets[2].subactionPath, XR_NULL_PATH);
    EXPECT_EQ(si.countActiveActionSets, 2u);  // the app's struct is not changed
    EXPECT_EQ(si.activeActionSets, active);
    // Now that the app syncs, the layer samples in its xrSyncActions (not at xrWaitFrame).
    const uint64_t samples = s->buffer.count();
    l.frame();
    EXPECT_EQ(s->buffer.count(), samples);
    ASSERT_EQ(l.sync(l.session, &si), XR_SUCCESS);
    EXPECT_EQ(s->buffer.count(), samples + 1);

    g_refuse_sync_with = layer_set;
    l.frame();
    calls = g_sync_calls;
    EXPECT_EQ(l.sync(l.session, &si), XR_SUCCESS);  // the app's own call succeeds
    EXPECT_EQ(g_sync_calls, calls + 2);
    ASSERT_EQ(g_last_sync_count, 2u);
    EXPECT_EQ(g_last_sync_sets[0].actionSet, app_sets[0]);
    EXPECT_EQ(g_last_sync_sets[1].actionSet, app_sets[1]);
    g_refuse_sync_with = XR_NULL_HANDLE;
}

// Apps may wait for frames on one thread and attach / sync on another: the session's bookkeeping
// (frame count, attach flags, the hand spaces, the last sample time) is shared by both and is
// atomic (it was plain fields: data races). A smoke test: the two threads together still push at
// most one well-formed sample per frame time and the hand spaces are published.
TEST(LayerInProcess, WaitFrameAndSyncActionsOnTwoThreads) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "warn"})"), XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    auto attach = l.fn<PFN_xrAttachSessionActionSets>("xrAttachSessionActionSets");
    intentbody::layer::SessionState* s = intentbody::layer::find_session(l.session);
    ASSERT_NE(s, nullptr);
    std::atomic<bool> attached{false}, done{false};
    std::atomic<int> frames{0};
    std::thread waiter([&] {  // the app's frame thread: waits until the other thread says stop
        while (!done.load()) {
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            if (l.wait(l.session, nullptr, &fs) == XR_SUCCESS) ++frames;
            // stay below the layer's self-attach (frame 60) until the app attached
            while (frames.load() >= 30 && !attached.load()) std::this_thread::yield();
        }
    });
    XrActionSet app_set = reinterpret_cast<XrActionSet>(0x78);
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.countActionSets = 1;
    ai.actionSets = &app_set;
    while (frames.load() < 5) std::this_thread::yield();
    EXPECT_EQ(attach(l.session, &ai), XR_SUCCESS);  // while frames are being waited for
    attached = true;
    const XrActiveActionSet active{app_set, XR_NULL_PATH};
    XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
    si.countActiveActionSets = 1;
    si.activeActionSets = &active;
    int syncs = 0;
    for (int i = 0; i < 3000; ++i) syncs += l.sync(l.session, &si) == XR_SUCCESS;
    done = true;
    waiter.join();
    EXPECT_EQ(syncs, 3000);
    EXPECT_TRUE(s->layer_set_attached);
    EXPECT_GT(s->buffer.count(), 0u);
    EXPECT_LE(s->buffer.count(), uint64_t(frames.load()));  // at most one sample per frame time
    intentbody::TrackingSample last;
    ASSERT_TRUE(s->buffer.latest(&last));
    EXPECT_TRUE(last.flags & intentbody::kHeadValid);
    EXPECT_NE(static_cast<XrSpace>(s->left_space), XR_NULL_HANDLE);
}

}  // namespace

// An app that repeats a refused call every frame: each refusal still returns its XrResult, but
// only the first few are logged (and one note that it repeats), not a stderr line per frame.
TEST(LayerInProcess, RepeatedValidationErrorsAreLoggedAFewTimesOnly) {
    InProcess l;
    const std::string log = testing_support::make_temp_dir("inprocess-log") + "/layer.log";
    ASSERT_EQ(l.create_instance(R"({"log_level": "error", "log_file": ")" + log + R"("})", {XR_HTC_BODY_TRACKING_EXTENSION_NAME}),
              XR_SUCCESS);
    ASSERT_TRUE(l.create_session());
    auto create = l.fn<PFN_xrCreateBodyTrackerHTC>("xrCreateBodyTrackerHTC");
    XrBodyTrackerCreateInfoHTC ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    ci.bodyJointSet = XrBodyJointSetHTC(7);  // not a joint set
    XrBodyTrackerHTC t = XR_NULL_HANDLE;
    for (int i = 0; i < 200; ++i) ASSERT_EQ(create(l.session, &ci, &t), XR_ERROR_VALIDATION_FAILURE);
    intentbody::layer::log_set_file("");  // flush and close
    const std::string text = testing_support::read_text(log);
    size_t lines = 0, repeated = 0;
    for (size_t at = 0; (at = text.find("xrCreateBodyTrackerHTC", at)) != std::string::npos; ++at) ++lines;
    for (size_t at = 0; (at = text.find("(repeated; not logged again)", at)) != std::string::npos; ++at) ++repeated;
    EXPECT_EQ(lines, size_t(intentbody::layer::kFailLogLines) + 1) << text;
    EXPECT_EQ(repeated, 1u) << text;
}

// The layer keeps state for 8 live instances. A 9th without layer state would answer every later
// call (xrDestroyInstance too) with XR_ERROR_HANDLE_INVALID and leak the runtime's instance: its
// creation is undone downstream and the app gets XR_ERROR_LIMIT_REACHED.
TEST(LayerInProcess, NinthLiveInstanceIsRefusedAndUndone) {
    std::vector<std::unique_ptr<InProcess>> live;
    for (int i = 0; i < 8; ++i) {
        live.push_back(std::make_unique<InProcess>());
        ASSERT_EQ(live.back()->create_instance(R"({"log_level": "error"})"), XR_SUCCESS) << i;
    }
    InProcess ninth;
    const int destroyed = g_instances_destroyed;
    EXPECT_EQ(ninth.create_instance(R"({"log_level": "error"})"), XR_ERROR_LIMIT_REACHED);
    EXPECT_EQ(ninth.inst, XrInstance(XR_NULL_HANDLE));
    EXPECT_EQ(g_instances_destroyed, destroyed + 1);  // the runtime's instance did not leak
    live.pop_back();                                  // one destroyed: a new one fits again
    InProcess again;
    EXPECT_EQ(again.create_instance(R"({"log_level": "error"})"), XR_SUCCESS);
}

// A session beyond the layer's 64 is passed through without layer state; the two reference
// spaces the layer had made for it are destroyed again (they leaked).
TEST(LayerInProcess, SessionBeyondTheTableIsPassedThroughWithoutLeaks) {
    InProcess l;
    ASSERT_EQ(l.create_instance(R"({"log_level": "error"})"), XR_SUCCESS);
    auto create = l.fn<PFN_xrCreateSession>("xrCreateSession");
    auto destroy = l.fn<PFN_xrDestroySession>("xrDestroySession");
    std::vector<XrSession> sessions(64);
    XrSessionCreateInfo sci{XR_TYPE_SESSION_CREATE_INFO};
    for (XrSession& s : sessions) ASSERT_EQ(create(l.inst, &sci, &s), XR_SUCCESS);
    const int destroyed = g_spaces_destroyed;
    XrSession extra = XR_NULL_HANDLE;
    EXPECT_EQ(create(l.inst, &sci, &extra), XR_SUCCESS);
    EXPECT_EQ(intentbody::layer::find_session(extra), nullptr);
    EXPECT_EQ(g_spaces_destroyed, destroyed + 2);
    EXPECT_EQ(destroy(extra), XR_SUCCESS);
    for (XrSession s : sessions) EXPECT_EQ(destroy(s), XR_SUCCESS);
}
