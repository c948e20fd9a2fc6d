// The layer's entry points driven by fuzzed calls. The layer's sources and the mock runtime's are
// compiled into this binary; the fuzzer negotiates with the mock (xrNegotiateLoaderRuntimeInterface)
// and the layer (xrNegotiateLoaderApiLayerInterface) as the loader would, with the mock's
// xrCreateInstance as the next layer's create, and creates one instance and one running headless
// session, which every input shares (with a tiny random model, XR_FB_body_tracking,
// XR_META_body_tracking_full_body and XR_HTC_body_tracking enabled, the app's action set attached
// and 70 frames run, so the layer's lazy set-up is done before the first input).
//
// Each input is a sequence of at most kMaxCalls calls decoded from the bytes: xrGetInstanceProcAddr
// with fuzzed names, the FB / META / HTC body-tracking calls, xrGetSystemProperties,
// xrEnumerateInstanceExtensionProperties, xrLocateSpace, xrSyncActions, xrCreateSession and a frame,
// each with fuzzed structure types, counts and capacities, handles (live, destroyed, of the other
// extension, null, garbage) and next chains (at most kMaxChain nodes of real and garbage types).
// Arrays are heap blocks of exactly the capacity given, so a write past one is an ASan report. What
// an input creates (trackers, spaces, a session) it destroys at its end; what carries over is the
// session's clock and the body the worker has published, which no call's validity depends on.
//
// Besides sanitizer reports, a call breaking what the layer promises aborts: a failed
// xrGetInstanceProcAddr leaving a function, a destroyed tracker accepted, a failed body call
// writing into the app's array, joints flagged valid other than exactly when the body is active,
// a next chain not given back as it was.
#include <fuzzer/FuzzedDataProvider.h>
#include <openxr/openxr.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "estimator/model.h"
#include "training/random_model.h"
#include "xr/body_tracking_ext.h"
#include "support/layer_in_process.h"
#include "xr/loader_interfaces.h"

extern "C" XrResult XRAPI_CALL xrNegotiateLoaderRuntimeInterface(const XrNegotiateLoaderInfo*, XrNegotiateRuntimeRequest*);

namespace {

constexpr int kMaxCalls = 48;
constexpr int kMaxChain = 4;
constexpr uint32_t kMaxCapacity = 160;  // above every joint set (META: 84)

// A broken promise: says which and aborts, so libFuzzer keeps the input.
[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_layer: %s\n", what);
    std::abort();
}

PFN_xrGetInstanceProcAddr g_mock_gipa = nullptr;
PFN_xrCreateInstance g_mock_create_instance = nullptr;

// The loader's terminator: the runtime's xrCreateInstance at the end of the layer chain.
XrResult XRAPI_CALL terminator_create(const XrInstanceCreateInfo* info, const XrApiLayerCreateInfo*, XrInstance* out) {
    return g_mock_create_instance(info, out);
}

template <typename F>
F must_get(PFN_xrGetInstanceProcAddr gipa, XrInstance instance, const char* name) {
    PFN_xrVoidFunction fn = nullptr;
    if (XR_FAILED(gipa(instance, name, &fn)) || !fn) {
        std::fprintf(stderr, "fuzz_layer: set-up: %s not found\n", name);
        std::abort();
    }
    return reinterpret_cast<F>(fn);
}

// The shared instance and session, and every function the inputs call (all through the layer).
struct World {
    PFN_xrGetInstanceProcAddr gipa = nullptr;
    XrInstance instance = XR_NULL_HANDLE;
    XrSystemId system = XR_NULL_SYSTEM_ID;
    XrSession session = XR_NULL_HANDLE;
    XrSpace stage = XR_NULL_HANDLE, local = XR_NULL_HANDLE, view = XR_NULL_HANDLE;
    XrSpace destroyed_space = XR_NULL_HANDLE;  // a space the runtime has destroyed
    XrActionSet app_set = XR_NULL_HANDLE;
    XrAction app_grip = XR_NULL_HANDLE;
    XrPath simple_profile = XR_NULL_PATH, left_grip = XR_NULL_PATH;
    XrTime last_time = 0;
    uint32_t last_htc_generation = 0;

    PFN_xrGetSystemProperties get_system_properties;
    PFN_xrEnumerateInstanceExtensionProperties enumerate_extensions;
    PFN_xrCreateSession create_session;
    PFN_xrDestroySession destroy_session;
    PFN_xrCreateReferenceSpace create_reference_space;
    PFN_xrDestroySpace destroy_space;
    PFN_xrLocateSpace locate_space;
    PFN_xrSyncActions sync_actions;
    PFN_xrSuggestInteractionProfileBindings suggest;
    PFN_xrWaitFrame wait_frame;
    PFN_xrBeginFrame begin_frame;
    PFN_xrEndFrame end_frame;
    PFN_xrPollEvent poll_event;
    PFN_xrCreateBodyTrackerFB create_fb;
    PFN_xrDestroyBodyTrackerFB destroy_fb;
    PFN_xrLocateBodyJointsFB locate_fb;
    PFN_xrGetBodySkeletonFB skeleton_fb;
    PFN_xrCreateBodyTrackerHTC create_htc;
    PFN_xrDestroyBodyTrackerHTC destroy_htc;
    PFN_xrLocateBodyJointsHTC locate_htc;
    PFN_xrGetBodySkeletonHTC skeleton_htc;

    void frame() {
        XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
        while (poll_event(instance, &ev) == XR_SUCCESS) ev = XrEventDataBuffer{XR_TYPE_EVENT_DATA_BUFFER};
        XrFrameWaitInfo wi{XR_TYPE_FRAME_WAIT_INFO};
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        if (XR_FAILED(wait_frame(session, &wi, &fs))) broken("xrWaitFrame failed on the running session");
        XrFrameBeginInfo bi{XR_TYPE_FRAME_BEGIN_INFO};
        begin_frame(session, &bi);
        last_time = fs.predictedDisplayTime;
        XrFrameEndInfo ei{XR_TYPE_FRAME_END_INFO};
        ei.displayTime = fs.predictedDisplayTime;
        ei.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
        end_frame(session, &ei);
    }
};

World* make_world() {
    // The layer's config and the mock's, in a folder of their own (the configs are read once, here).
    const std::string dir = (std::filesystem::temp_directory_path() / ("intentbody-fuzz-layer-" + std::to_string(getpid()))).string();
    std::filesystem::create_directories(dir);
    intentbody::save_model(dir + "/tiny.safetensors", intentbody::random_model(8, 3));
    std::ofstream(dir + "/layer.json") << R"({"model": "tiny.safetensors", "mode": "seated-intent", "log_level": "error"})";
    std::ofstream(dir + "/mock.json") << R"({"paced": false})";
    setenv("INTENTBODY_CONFIG", (dir + "/layer.json").c_str(), 1);
    setenv("INTENTBODY_MOCK_CONFIG", (dir + "/mock.json").c_str(), 1);
    unsetenv("INTENTBODY_RECORD");
    unsetenv("INTENTBODY_LOG");

    const XrNegotiateLoaderInfo li = testing_support::loader_info();
    XrNegotiateRuntimeRequest rr{XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST, XR_RUNTIME_INFO_STRUCT_VERSION,
                                 sizeof(XrNegotiateRuntimeRequest)};
    if (xrNegotiateLoaderRuntimeInterface(&li, &rr) != XR_SUCCESS) broken("set-up: the mock runtime did not negotiate");
    g_mock_gipa = rr.getInstanceProcAddr;
    g_mock_create_instance = must_get<PFN_xrCreateInstance>(g_mock_gipa, XR_NULL_HANDLE, "xrCreateInstance");
    XrNegotiateApiLayerRequest lr;
    if (testing_support::negotiate_layer(&lr) != XR_SUCCESS) broken("set-up: the layer did not negotiate");
    const testing_support::LayerCreateChain chain(g_mock_gipa, terminator_create);
    const char* extensions[] = {XR_MND_HEADLESS_EXTENSION_NAME, XR_FB_BODY_TRACKING_EXTENSION_NAME,
                                XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME, XR_HTC_BODY_TRACKING_EXTENSION_NAME};
    XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
    std::strcpy(ci.applicationInfo.applicationName, "fuzz_layer");
    ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    ci.enabledExtensionCount = uint32_t(std::size(extensions));
    ci.enabledExtensionNames = extensions;

    auto w = std::make_unique<World>();
    w->gipa = lr.getInstanceProcAddr;
    if (lr.createApiLayerInstance(&ci, &chain.info, &w->instance) != XR_SUCCESS) broken("set-up: xrCreateInstance failed");
    const XrInstance inst = w->instance;
    auto get = [&](const char* name) { return must_get<PFN_xrVoidFunction>(w->gipa, inst, name); };
#define FUZZ_GET(member, name) w->member = reinterpret_cast<decltype(w->member)>(get(name))
    FUZZ_GET(get_system_properties, "xrGetSystemProperties");
    FUZZ_GET(enumerate_extensions, "xrEnumerateInstanceExtensionProperties");
    FUZZ_GET(create_session, "xrCreateSession");
    FUZZ_GET(destroy_session, "xrDestroySession");
    FUZZ_GET(create_reference_space, "xrCreateReferenceSpace");
    FUZZ_GET(destroy_space, "xrDestroySpace");
    FUZZ_GET(locate_space, "xrLocateSpace");
    FUZZ_GET(sync_actions, "xrSyncActions");
    FUZZ_GET(suggest, "xrSuggestInteractionProfileBindings");
    FUZZ_GET(wait_frame, "xrWaitFrame");
    FUZZ_GET(begin_frame, "xrBeginFrame");
    FUZZ_GET(end_frame, "xrEndFrame");
    FUZZ_GET(poll_event, "xrPollEvent");
    FUZZ_GET(create_fb, "xrCreateBodyTrackerFB");
    FUZZ_GET(destroy_fb, "xrDestroyBodyTrackerFB");
    FUZZ_GET(locate_fb, "xrLocateBodyJointsFB");
    FUZZ_GET(skeleton_fb, "xrGetBodySkeletonFB");
    FUZZ_GET(create_htc, "xrCreateBodyTrackerHTC");
    FUZZ_GET(destroy_htc, "xrDestroyBodyTrackerHTC");
    FUZZ_GET(locate_htc, "xrLocateBodyJointsHTC");
    FUZZ_GET(skeleton_htc, "xrGetBodySkeletonHTC");
#undef FUZZ_GET

    XrSystemGetInfo gi{XR_TYPE_SYSTEM_GET_INFO};
    gi.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    if (XR_FAILED(reinterpret_cast<PFN_xrGetSystem>(get("xrGetSystem"))(inst, &gi, &w->system)))
        broken("set-up: xrGetSystem failed");
    XrSessionCreateInfo si{XR_TYPE_SESSION_CREATE_INFO};
    si.systemId = w->system;
    if (XR_FAILED(w->create_session(inst, &si, &w->session))) broken("set-up: xrCreateSession failed");
    XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
    rs.poseInReferenceSpace.orientation.w = 1.f;
    XrSpace* spaces[] = {&w->stage, &w->local, &w->view, &w->destroyed_space};
    const XrReferenceSpaceType types[] = {XR_REFERENCE_SPACE_TYPE_STAGE, XR_REFERENCE_SPACE_TYPE_LOCAL,
                                          XR_REFERENCE_SPACE_TYPE_VIEW, XR_REFERENCE_SPACE_TYPE_LOCAL};
    for (int i = 0; i < 4; ++i) {
        rs.referenceSpaceType = types[i];
        if (XR_FAILED(w->create_reference_space(w->session, &rs, spaces[i]))) broken("set-up: xrCreateReferenceSpace failed");
    }
    w->destroy_space(w->destroyed_space);

    // The app's input: one grip action on the simple controller, attached and synced every frame.
    auto string_to_path = reinterpret_cast<PFN_xrStringToPath>(get("xrStringToPath"));
    XrActionSetCreateInfo asi{XR_TYPE_ACTION_SET_CREATE_INFO};
    std::strcpy(asi.actionSetName, "app");
    std::strcpy(asi.localizedActionSetName, "app");
    if (XR_FAILED(reinterpret_cast<PFN_xrCreateActionSet>(get("xrCreateActionSet"))(inst, &asi, &w->app_set)))
        broken("set-up: xrCreateActionSet failed");
    XrActionCreateInfo aci{XR_TYPE_ACTION_CREATE_INFO};
    std::strcpy(aci.actionName, "grip");
    std::strcpy(aci.localizedActionName, "grip");
    aci.actionType = XR_ACTION_TYPE_POSE_INPUT;
    if (XR_FAILED(reinterpret_cast<PFN_xrCreateAction>(get("xrCreateAction"))(w->app_set, &aci, &w->app_grip)))
        broken("set-up: xrCreateAction failed");
    string_to_path(inst, "/interaction_profiles/khr/simple_controller", &w->simple_profile);
    string_to_path(inst, "/user/hand/left/input/grip/pose", &w->left_grip);
    const XrActionSuggestedBinding binding{w->app_grip, w->left_grip};
    XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    sb.interactionProfile = w->simple_profile;
    sb.countSuggestedBindings = 1;
    sb.suggestedBindings = &binding;
    if (XR_FAILED(w->suggest(inst, &sb))) broken("set-up: xrSuggestInteractionProfileBindings failed");
    XrSessionActionSetsAttachInfo at{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    at.countActionSets = 1;
    at.actionSets = &w->app_set;
    if (XR_FAILED(reinterpret_cast<PFN_xrAttachSessionActionSets>(get("xrAttachSessionActionSets"))(w->session, &at)))
        broken("set-up: xrAttachSessionActionSets failed");

    // Running: READY is queued by xrCreateSession; then frames past the layer's lazy steps.
    XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
    while (w->poll_event(inst, &ev) == XR_SUCCESS) ev = XrEventDataBuffer{XR_TYPE_EVENT_DATA_BUFFER};
    XrSessionBeginInfo bi{XR_TYPE_SESSION_BEGIN_INFO};
    bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    if (XR_FAILED(reinterpret_cast<PFN_xrBeginSession>(get("xrBeginSession"))(w->session, &bi)))
        broken("set-up: xrBeginSession failed");
    const XrActiveActionSet active{w->app_set, XR_NULL_PATH};
    XrActionsSyncInfo sync{XR_TYPE_ACTIONS_SYNC_INFO};
    sync.countActiveActionSets = 1;
    sync.activeActionSets = &active;
    for (int i = 0; i < 70; ++i) {
        w->frame();
        w->sync_actions(w->session, &sync);
    }
    return w.release();  // lives as long as the process: every input uses it
}

World& world() {
    static World* w = make_world();
    return *w;
}

// ---- what the bytes choose ----

// Structure types a call may be given: the right one, another real one, or any value.
const XrStructureType kRealTypes[] = {
    XR_TYPE_BODY_TRACKER_CREATE_INFO_FB, XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB, XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB,
    XR_TYPE_BODY_JOINT_LOCATIONS_FB, XR_TYPE_BODY_SKELETON_FB, XR_TYPE_SYSTEM_PROPERTIES_BODY_TRACKING_FULL_BODY_META,
    XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_HTC, XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC, XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC,
    XR_TYPE_BODY_JOINT_LOCATIONS_HTC, XR_TYPE_BODY_SKELETON_HTC, XR_TYPE_SYSTEM_PROPERTIES, XR_TYPE_SPACE_LOCATION,
    XR_TYPE_SPACE_VELOCITY, XR_TYPE_ACTIONS_SYNC_INFO, XR_TYPE_EXTENSION_PROPERTIES, XR_TYPE_UNKNOWN};

// Any value of an OpenXR enum as C++ sees it: 0 .. 0x7FFFFFFF (each has a MAX_ENUM of 0x7FFFFFFF,
// so that is the range of its values; a value above, which a C app could pass, is not one in C++,
// and reading it is what -fsanitize=enum reports, in the layer and the mock alike).
template <typename E>
E any_enum(FuzzedDataProvider& in) {
    return E(in.ConsumeIntegralInRange<uint32_t>(0, 0x7FFFFFFF));
}

XrStructureType pick_type(FuzzedDataProvider& in, XrStructureType right) {
    switch (in.ConsumeIntegralInRange<int>(0, 7)) {
        case 0: return in.PickValueInArray(kRealTypes);
        case 1: return any_enum<XrStructureType>(in);
        default: return right;  // mostly right, so the calls get past their first check
    }
}

// A next chain: up to kMaxChain nodes, each a zeroed block larger than any structure its type names.
struct Chain {
    struct Node {
        alignas(8) unsigned char bytes[512];
    };
    std::vector<std::unique_ptr<Node>> nodes;
    void* head = nullptr;
    std::vector<std::pair<XrBaseOutStructure*, XrBaseOutStructure*>> links;  // each node and its next, as built

    explicit Chain(FuzzedDataProvider& in) {
        const int n = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? in.ConsumeIntegralInRange<int>(1, kMaxChain) : 0;
        XrBaseOutStructure* prev = nullptr;
        for (int i = 0; i < n; ++i) {
            nodes.push_back(std::make_unique<Node>());
            std::memset(nodes.back()->bytes, 0, sizeof(Node::bytes));
            auto* s = reinterpret_cast<XrBaseOutStructure*>(nodes.back()->bytes);
            s->type = in.ConsumeBool() ? in.PickValueInArray(kRealTypes) : any_enum<XrStructureType>(in);
            if (prev) prev->next = s;
            else head = s;
            prev = s;
        }
        for (auto& node : nodes) {
            auto* s = reinterpret_cast<XrBaseOutStructure*>(node->bytes);
            links.emplace_back(s, s->next);
        }
    }
    // The chain is the app's: the layer may fill the structs it serves but must give it back linked as it was.
    void check_unchanged() const {
        for (const auto& [node, next] : links)
            if (node->next != next) broken("a next chain was not given back as the app built it");
    }
};

template <typename H>
H garbage_handle(FuzzedDataProvider& in) {
    return reinterpret_cast<H>(static_cast<uintptr_t>(in.ConsumeIntegral<uint64_t>()));
}

// One input's calls: what it created (destroyed at its end) and the trackers it destroyed.
struct Input {
    World& w;
    FuzzedDataProvider& in;
    std::vector<XrBodyTrackerFB> fb_live, fb_dead;
    std::vector<XrBodyTrackerHTC> htc_live, htc_dead;
    std::vector<XrSpace> spaces;
    XrSession extra_session = XR_NULL_HANDLE;

    XrInstance instance() {
        switch (in.ConsumeIntegralInRange<int>(0, 5)) {
            case 0: return XR_NULL_HANDLE;
            case 1: return garbage_handle<XrInstance>(in);
            default: return w.instance;
        }
    }
    XrSession session() {
        switch (in.ConsumeIntegralInRange<int>(0, 7)) {
            case 0: return XR_NULL_HANDLE;
            case 1: return garbage_handle<XrSession>(in);
            case 2: return reinterpret_cast<XrSession>(w.instance);  // a handle of another type
            default: return w.session;
        }
    }
    XrSpace space() {
        switch (in.ConsumeIntegralInRange<int>(0, 8)) {
            case 0: return XR_NULL_HANDLE;
            case 1: return garbage_handle<XrSpace>(in);
            case 2: return w.destroyed_space;
            case 3: return w.view;
            case 4: return spaces.empty() ? w.local : spaces[in.ConsumeIntegralInRange<size_t>(0, spaces.size() - 1)];
            case 5: return w.local;
            default: return w.stage;
        }
    }
    template <typename H, typename Other>
    H tracker(const std::vector<H>& live, const std::vector<H>& dead, const std::vector<Other>& other) {
        auto pick = [&](const auto& v) { return v[in.ConsumeIntegralInRange<size_t>(0, v.size() - 1)]; };
        switch (in.ConsumeIntegralInRange<int>(0, 7)) {
            case 0: return H(XR_NULL_HANDLE);
            case 1: return garbage_handle<H>(in);
            case 2: return dead.empty() ? H(XR_NULL_HANDLE) : pick(dead);
            case 3: return other.empty() ? H(XR_NULL_HANDLE) : reinterpret_cast<H>(pick(other));  // the other extension's
            default: return live.empty() ? garbage_handle<H>(in) : pick(live);
        }
    }
    XrTime time() {
        switch (in.ConsumeIntegralInRange<int>(0, 7)) {
            case 0: return 0;
            case 1: return -in.ConsumeIntegralInRange<XrTime>(1, INT64_MAX);
            case 2: return INT64_MAX;
            case 3: return in.ConsumeIntegral<XrTime>();
            case 4: return w.last_time + in.ConsumeIntegralInRange<XrTime>(-2'000'000'000, 2'000'000'000);
            default: return w.last_time;
        }
    }
    uint32_t count(uint32_t right) {
        switch (in.ConsumeIntegralInRange<int>(0, 5)) {
            case 0: return in.ConsumeIntegralInRange<uint32_t>(0, kMaxCapacity);
            case 1: return right ? right - 1 : 0;
            case 2: return 0;
            default: return right;
        }
    }
    template <typename T, typename H>
    static bool forget(std::vector<T>& v, H handle) {
        auto it = std::find(v.begin(), v.end(), reinterpret_cast<T>(handle));
        if (it == v.end()) return false;
        v.erase(it);
        return true;
    }
    static bool listed(const auto& v, const auto& h) { return std::find(v.begin(), v.end(), h) != v.end(); }

    // The app's array for a body call: exactly `n` elements (none: nullptr), filled with a pattern
    // so a failed call that wrote into it is seen.
    template <typename T>
    struct AppArray {
        std::unique_ptr<T[]> data;
        uint32_t n = 0;
        AppArray(uint32_t count, bool null) : n(null ? 0 : count) {
            if (n) {
                data.reset(new T[n]);
                std::memset(static_cast<void*>(data.get()), 0xA5, sizeof(T) * n);
            }
        }
        T* get() const { return data.get(); }
        bool untouched() const {
            const auto* b = reinterpret_cast<const unsigned char*>(data.get());
            for (size_t i = 0; i < sizeof(T) * n; ++i)
                if (b[i] != 0xA5) return false;
            return true;
        }
    };

    void get_instance_proc_addr() {
        static const char* const kNames[] = {
            "xrGetInstanceProcAddr", "xrDestroyInstance", "xrEnumerateInstanceExtensionProperties",
            "xrGetSystemProperties", "xrCreateSession", "xrDestroySession", "xrSuggestInteractionProfileBindings",
            "xrAttachSessionActionSets", "xrSyncActions", "xrWaitFrame", "xrLocateSpace", "xrCreateBodyTrackerFB",
            "xrDestroyBodyTrackerFB", "xrLocateBodyJointsFB", "xrGetBodySkeletonFB", "xrCreateBodyTrackerHTC",
            "xrDestroyBodyTrackerHTC", "xrLocateBodyJointsHTC", "xrGetBodySkeletonHTC", "xrCreateInstance",
            "xrEnumerateApiLayerProperties", "xrPollEvent", "xrGetSystem", "xrCreateHandTrackerEXT", "xrFoo", ""};
        const XrInstance instance = this->instance();
        std::string name = in.ConsumeBool() ? std::string(in.PickValueInArray(kNames)) : in.ConsumeRandomLengthString(64);
        const int shape = in.ConsumeIntegralInRange<int>(0, 9);
        PFN_xrVoidFunction fn = reinterpret_cast<PFN_xrVoidFunction>(&broken);  // must be overwritten
        const XrResult r = w.gipa(instance, shape == 0 ? nullptr : name.c_str(), shape == 1 ? nullptr : &fn);
        if (shape <= 1) {
            if (XR_SUCCEEDED(r)) broken("xrGetInstanceProcAddr succeeded with a null argument");
            return;
        }
        if (XR_SUCCEEDED(r) && !fn) broken("xrGetInstanceProcAddr succeeded without a function");
        if (XR_FAILED(r) && fn) broken("xrGetInstanceProcAddr failed and left a function");
    }

    void create_fb() {
        Chain chain(in);
        XrBodyTrackerCreateInfoFB info{pick_type(in, XR_TYPE_BODY_TRACKER_CREATE_INFO_FB), chain.head};
        const int set = in.ConsumeIntegralInRange<int>(0, 4);
        info.bodyJointSet = set == 0 ? any_enum<XrBodyJointSetFB>(in)
                            : set <= 2 ? XR_BODY_JOINT_SET_FULL_BODY_META : XR_BODY_JOINT_SET_DEFAULT_FB;
        const int shape = in.ConsumeIntegralInRange<int>(0, 9);
        XrBodyTrackerFB t = XR_NULL_HANDLE;
        const XrResult r = w.create_fb(session(), shape == 0 ? nullptr : &info, shape == 1 ? nullptr : &t);
        if (XR_SUCCEEDED(r)) fb_live.push_back(t);
        chain.check_unchanged();
    }
    void create_htc() {
        Chain chain(in);
        XrBodyTrackerCreateInfoHTC info{pick_type(in, XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC), chain.head};
        info.bodyJointSet = in.ConsumeIntegralInRange<int>(0, 4) == 0 ? any_enum<XrBodyJointSetHTC>(in)
                                                                     : XR_BODY_JOINT_SET_FULL_HTC;
        const int shape = in.ConsumeIntegralInRange<int>(0, 9);
        XrBodyTrackerHTC t = XR_NULL_HANDLE;
        const XrResult r = w.create_htc(session(), shape == 0 ? nullptr : &info, shape == 1 ? nullptr : &t);
        if (XR_SUCCEEDED(r)) htc_live.push_back(t);
        chain.check_unchanged();
    }
    void destroy_fb() {
        const XrBodyTrackerFB t = tracker(fb_live, fb_dead, htc_live);
        const bool was_dead = listed(fb_dead, t) && !listed(fb_live, t);
        if (XR_SUCCEEDED(w.destroy_fb(t))) {
            if (was_dead) broken("xrDestroyBodyTrackerFB accepted a destroyed tracker");
            if (forget(fb_live, t)) fb_dead.push_back(t);
        }
    }
    void destroy_htc() {
        const XrBodyTrackerHTC t = tracker(htc_live, htc_dead, fb_live);
        const bool was_dead = listed(htc_dead, t) && !listed(htc_live, t);
        if (XR_SUCCEEDED(w.destroy_htc(t))) {
            if (was_dead) broken("xrDestroyBodyTrackerHTC accepted a destroyed tracker");
            if (forget(htc_live, t)) htc_dead.push_back(t);
        }
    }

    // Valid exactly when active, on a successful locate (docs/architecture.md, "Runtime faults").
    template <typename Joint>
    static void check_joints(const Joint* joints, uint32_t n, bool active) {
        const XrSpaceLocationFlags valid = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
        for (uint32_t j = 0; j < n; ++j)
            if (((joints[j].locationFlags & valid) == valid) != active) broken("a joint's flags disagree with isActive");
    }

    void locate_fb() {
        const XrBodyTrackerFB t = tracker(fb_live, fb_dead, htc_live);
        Chain info_chain(in), out_chain(in);
        XrBodyJointsLocateInfoFB info{pick_type(in, XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB), info_chain.head};
        info.baseSpace = space();
        info.time = time();
        const uint32_t n = count(in.ConsumeBool() ? XR_BODY_JOINT_COUNT_FB : 84);
        const int shape = in.ConsumeIntegralInRange<int>(0, 11);
        AppArray<XrBodyJointLocationFB> joints(n, shape == 2);
        XrBodyJointLocationsFB out{pick_type(in, XR_TYPE_BODY_JOINT_LOCATIONS_FB), out_chain.head};
        out.jointCount = n;
        out.jointLocations = joints.get();
        const XrResult r = w.locate_fb(t, shape == 0 ? nullptr : &info, shape == 1 ? nullptr : &out);
        if (XR_FAILED(r) && !joints.untouched()) broken("a failed xrLocateBodyJointsFB wrote into the app's array");
        if (XR_SUCCEEDED(r)) check_joints(joints.get(), joints.n, out.isActive == XR_TRUE);
        info_chain.check_unchanged();
        out_chain.check_unchanged();
    }
    void locate_htc() {
        const XrBodyTrackerHTC t = tracker(htc_live, htc_dead, fb_live);
        Chain info_chain(in), out_chain(in);
        XrBodyJointsLocateInfoHTC info{pick_type(in, XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC), info_chain.head};
        info.baseSpace = space();
        info.time = time();
        const uint32_t n = count(XR_BODY_JOINT_COUNT_HTC);
        const int shape = in.ConsumeIntegralInRange<int>(0, 11);
        AppArray<XrBodyJointLocationHTC> joints(n, shape == 2);
        XrBodyJointLocationsHTC out{pick_type(in, XR_TYPE_BODY_JOINT_LOCATIONS_HTC), out_chain.head};
        out.jointLocationCount = n;
        out.jointLocations = joints.get();
        const XrResult r = w.locate_htc(t, shape == 0 ? nullptr : &info, shape == 1 ? nullptr : &out);
        if (XR_FAILED(r) && !joints.untouched()) broken("a failed xrLocateBodyJointsHTC wrote into the app's array");
        if (XR_SUCCEEDED(r)) {
            const bool active = out.confidenceLevel != XR_BODY_JOINT_CONFIDENCE_NONE_HTC;
            check_joints(joints.get(), joints.n, active);
            w.last_htc_generation = out.skeletonGenerationId;
        }
        info_chain.check_unchanged();
        out_chain.check_unchanged();
    }
    void skeleton_fb() {
        const XrBodyTrackerFB t = tracker(fb_live, fb_dead, htc_live);
        Chain chain(in);
        const uint32_t n = count(in.ConsumeBool() ? XR_BODY_JOINT_COUNT_FB : 84);
        const bool null = in.ConsumeIntegralInRange<int>(0, 9) == 0;
        AppArray<XrBodySkeletonJointFB> joints(n, null);
        XrBodySkeletonFB out{pick_type(in, XR_TYPE_BODY_SKELETON_FB), chain.head};
        out.jointCount = n;
        out.joints = joints.get();
        const XrResult r = w.skeleton_fb(t, in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &out);
        if (XR_FAILED(r) && !joints.untouched()) broken("a failed xrGetBodySkeletonFB wrote into the app's array");
        chain.check_unchanged();
    }
    void skeleton_htc() {
        const XrBodyTrackerHTC t = tracker(htc_live, htc_dead, fb_live);
        Chain chain(in);
        const uint32_t n = count(XR_BODY_JOINT_COUNT_HTC);
        const bool null = in.ConsumeIntegralInRange<int>(0, 9) == 0;
        AppArray<XrBodySkeletonJointHTC> joints(n, null);
        XrBodySkeletonHTC out{pick_type(in, XR_TYPE_BODY_SKELETON_HTC), chain.head};
        out.jointCount = n;
        out.joints = joints.get();
        const XrSpace base = space();
        const uint32_t generation = in.ConsumeBool() ? w.last_htc_generation : in.ConsumeIntegral<uint32_t>();
        const XrResult r = w.skeleton_htc(t, base, generation, in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &out);
        if (XR_FAILED(r) && !joints.untouched()) broken("a failed xrGetBodySkeletonHTC wrote into the app's array");
        chain.check_unchanged();
    }
    void system_properties() {
        Chain chain(in);
        XrSystemProperties props{pick_type(in, XR_TYPE_SYSTEM_PROPERTIES), chain.head};
        const XrInstance instance = this->instance();
        const XrSystemId system = in.ConsumeIntegralInRange<int>(0, 4) == 0 ? in.ConsumeIntegral<uint64_t>() : w.system;
        w.get_system_properties(instance, system, in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &props);
        chain.check_unchanged();
        if (props.next != chain.head) broken("xrGetSystemProperties changed the app's next pointer");
    }
    void enumerate_extensions() {
        const char* names[] = {"XR_APILAYER_INTENTBODY_full_body", nullptr, "XR_APILAYER_OTHER"};
        const char* layer = in.PickValueInArray(names);
        const uint32_t capacity = in.ConsumeIntegralInRange<uint32_t>(0, 6);
        const bool null_array = in.ConsumeIntegralInRange<int>(0, 9) == 0;
        std::unique_ptr<XrExtensionProperties[]> props(null_array || !capacity ? nullptr : new XrExtensionProperties[capacity]);
        for (uint32_t i = 0; props && i < capacity; ++i) props[i] = {pick_type(in, XR_TYPE_EXTENSION_PROPERTIES)};
        uint32_t n = 0;
        w.enumerate_extensions(layer, capacity, in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &n, props.get());
    }
    void locate_space() {
        Chain chain(in);
        XrSpaceLocation loc{pick_type(in, XR_TYPE_SPACE_LOCATION), chain.head};
        const XrSpace a = space(), b = space();
        w.locate_space(a, b, time(), in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &loc);
        chain.check_unchanged();
    }
    void sync_actions() {
        const uint32_t n = in.ConsumeIntegralInRange<uint32_t>(0, 4);
        std::unique_ptr<XrActiveActionSet[]> sets(n ? new XrActiveActionSet[n] : nullptr);
        for (uint32_t i = 0; i < n; ++i) {
            const int which = in.ConsumeIntegralInRange<int>(0, 5);
            sets[i].actionSet = which == 0 ? garbage_handle<XrActionSet>(in) : which == 1 ? XR_NULL_HANDLE : w.app_set;
            sets[i].subactionPath = in.ConsumeIntegralInRange<int>(0, 5) == 0 ? in.ConsumeIntegral<uint64_t>() : XR_NULL_PATH;
        }
        Chain chain(in);
        XrActionsSyncInfo info{pick_type(in, XR_TYPE_ACTIONS_SYNC_INFO), chain.head};
        info.countActiveActionSets = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? in.ConsumeIntegralInRange<uint32_t>(0, n) : n;
        info.activeActionSets = in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : sets.get();
        if (!info.activeActionSets) info.countActiveActionSets = 0;  // a count without an array: a bad pointer
        w.sync_actions(session(), in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &info);
        chain.check_unchanged();
    }
    void suggest_bindings() {
        const uint32_t n = in.ConsumeIntegralInRange<uint32_t>(0, 3);
        std::unique_ptr<XrActionSuggestedBinding[]> b(n ? new XrActionSuggestedBinding[n] : nullptr);
        for (uint32_t i = 0; i < n; ++i) {
            b[i].action = in.ConsumeBool() ? w.app_grip : garbage_handle<XrAction>(in);
            b[i].binding = in.ConsumeBool() ? w.left_grip : in.ConsumeIntegral<uint64_t>();
        }
        XrInteractionProfileSuggestedBinding sb{pick_type(in, XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING)};
        sb.interactionProfile = in.ConsumeBool() ? w.simple_profile : in.ConsumeIntegral<uint64_t>();
        sb.countSuggestedBindings = n;
        sb.suggestedBindings = b.get();
        w.suggest(instance(), in.ConsumeIntegralInRange<int>(0, 9) == 0 ? nullptr : &sb);
    }
    void create_space() {
        if (spaces.size() >= 8 || in.ConsumeBool()) {  // or destroy one, leaving its handle for later calls
            if (spaces.empty()) return;
            const size_t i = in.ConsumeIntegralInRange<size_t>(0, spaces.size() - 1);
            w.destroy_space(spaces[i]);
            spaces.erase(spaces.begin() + long(i));
            return;
        }
        XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
        rs.referenceSpaceType = in.PickValueInArray(
            {XR_REFERENCE_SPACE_TYPE_LOCAL, XR_REFERENCE_SPACE_TYPE_STAGE, XR_REFERENCE_SPACE_TYPE_VIEW});
        rs.poseInReferenceSpace.orientation.w = 1.f;
        rs.poseInReferenceSpace.position = {in.ConsumeFloatingPoint<float>(), 0.f, 0.f};
        XrSpace s = XR_NULL_HANDLE;
        if (XR_SUCCEEDED(w.create_reference_space(w.session, &rs, &s))) spaces.push_back(s);
    }
    void create_session() {  // one session at a time: refused by the runtime, unless the bytes break it first
        XrSessionCreateInfo si{pick_type(in, XR_TYPE_SESSION_CREATE_INFO)};
        si.systemId = in.ConsumeBool() ? w.system : in.ConsumeIntegral<uint64_t>();
        XrSession s = XR_NULL_HANDLE;
        if (XR_SUCCEEDED(w.create_session(instance(), &si, &s))) {
            if (extra_session != XR_NULL_HANDLE) w.destroy_session(extra_session);
            extra_session = s;
        }
    }

    void run() {
        for (int calls = 0; calls < kMaxCalls && in.remaining_bytes() > 0; ++calls) {
            switch (in.ConsumeIntegralInRange<int>(0, 16)) {
                case 0: get_instance_proc_addr(); break;
                case 1: create_fb(); break;
                case 2: create_htc(); break;
                case 3: destroy_fb(); break;
                case 4: destroy_htc(); break;
                case 5: case 6: locate_fb(); break;
                case 7: locate_htc(); break;
                case 8: skeleton_fb(); break;
                case 9: skeleton_htc(); break;
                case 10: system_properties(); break;
                case 11: enumerate_extensions(); break;
                case 12: locate_space(); break;
                case 13: sync_actions(); break;
                case 14: suggest_bindings(); break;
                case 15: create_space(); break;
                case 16:
                    if (in.ConsumeIntegralInRange<int>(0, 7) == 0) create_session();
                    else w.frame();
                    break;
            }
        }
    }
    ~Input() {
        for (XrBodyTrackerFB t : fb_live)
            if (XR_FAILED(w.destroy_fb(t))) broken("a live FB tracker could not be destroyed");
        for (XrBodyTrackerHTC t : htc_live)
            if (XR_FAILED(w.destroy_htc(t))) broken("a live HTC tracker could not be destroyed");
        for (XrSpace s : spaces) w.destroy_space(s);
        if (extra_session != XR_NULL_HANDLE) w.destroy_session(extra_session);
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    World& w = world();
    FuzzedDataProvider in(data, size);
    Input input{w, in};
    input.run();
    return 0;
}
