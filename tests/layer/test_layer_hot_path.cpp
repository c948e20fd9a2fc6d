// The layer's per-frame path (xrWaitFrame, xrSyncActions, sampling, the tracking buffer) must not
// allocate: the layer is driven in-process through its negotiated entry points on top of a fake
// next layer, with a counting global allocator. Also checks that NaN poses from the runtime
// never reach the tracking buffer.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>

#include "layer/instance.h"
#include "layer/loader_interfaces.h"
#include "layer/session.h"
#include "process.h"

namespace {
std::atomic<long> g_allocs{0};
}
void* operator new(std::size_t n) {
    g_allocs.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// ---- a fake next layer: just enough runtime for the layer's own calls ----
uint64_t g_next_handle = 0x1000;
XrTime g_time = 1'000'000'000;
bool g_nan_left = false;
template <typename H>
H new_handle() {
    return reinterpret_cast<H>(++g_next_handle);
}

XrResult XRAPI_CALL f_success_instance(XrInstance) { return XR_SUCCESS; }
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
XrResult XRAPI_CALL f_destroy_space(XrSpace) { return XR_SUCCESS; }
XrSpace g_first_action_space = XR_NULL_HANDLE;
XrResult XRAPI_CALL f_locate(XrSpace space, XrSpace, XrTime, XrSpaceLocation* loc) {
    loc->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
    loc->pose = {{0, 0, 0, 1}, {0.1f, 1.5f, -0.2f}};
    if (g_nan_left && space == g_first_action_space) loc->pose.position.x = std::nanf("");
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_set(XrInstance, const XrActionSetCreateInfo*, XrActionSet* out) {
    *out = new_handle<XrActionSet>();
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_create_action(XrActionSet, const XrActionCreateInfo*, XrAction* out) {
    *out = new_handle<XrAction>();
    return XR_SUCCESS;
}
XrResult XRAPI_CALL f_suggest(XrInstance, const XrInteractionProfileSuggestedBinding*) { return XR_SUCCESS; }
XrResult XRAPI_CALL f_attach(XrSession, const XrSessionActionSetsAttachInfo*) { return XR_SUCCESS; }
XrResult XRAPI_CALL f_sync(XrSession, const XrActionsSyncInfo*) { return XR_SUCCESS; }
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
        {"xrDestroyInstance", reinterpret_cast<PFN_xrVoidFunction>(&f_success_instance)},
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

extern "C" XrResult XRAPI_CALL xrNegotiateLoaderApiLayerInterface(const XrNegotiateLoaderInfo*, const char*,
                                                                  XrNegotiateApiLayerRequest*);

namespace {

template <typename F>
F lookup(PFN_xrGetInstanceProcAddr gipa, XrInstance inst, const char* name) {
    PFN_xrVoidFunction fn = nullptr;
    EXPECT_EQ(gipa(inst, name, &fn), XR_SUCCESS) << name;
    return reinterpret_cast<F>(fn);
}

TEST(LayerHotPath, FrameLoopDoesNotAllocateAndNeverRecordsNaN) {
    const std::string dir = testing_support::make_temp_dir("hotpath");
    testing_support::write_text(dir + "/layer.json", R"({"log_level": "warn"})");
    setenv("INTENTBODY_CONFIG", (dir + "/layer.json").c_str(), 1);
    unsetenv("INTENTBODY_RECORD");

    XrNegotiateLoaderInfo li{XR_LOADER_INTERFACE_STRUCT_LOADER_INFO, XR_LOADER_INFO_STRUCT_VERSION,
                             sizeof(XrNegotiateLoaderInfo), 1, 1, XR_MAKE_VERSION(1, 0, 0), XR_CURRENT_API_VERSION};
    XrNegotiateApiLayerRequest req{XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST, XR_API_LAYER_INFO_STRUCT_VERSION,
                                   sizeof(XrNegotiateApiLayerRequest)};
    ASSERT_EQ(xrNegotiateLoaderApiLayerInterface(&li, "XR_APILAYER_INTENTBODY_full_body", &req), XR_SUCCESS);
    EXPECT_EQ(xrNegotiateLoaderApiLayerInterface(&li, "XR_APILAYER_OTHER", &req), XR_ERROR_INITIALIZATION_FAILED);

    XrApiLayerNextInfo next{XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO, XR_API_LAYER_NEXT_INFO_STRUCT_VERSION,
                            sizeof(XrApiLayerNextInfo)};
    std::strcpy(next.layerName, "XR_APILAYER_INTENTBODY_full_body");
    next.nextGetInstanceProcAddr = fake_gipa;
    next.nextCreateApiLayerInstance = fake_create;
    XrApiLayerCreateInfo lci{XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO, XR_API_LAYER_CREATE_INFO_STRUCT_VERSION,
                             sizeof(XrApiLayerCreateInfo)};
    lci.nextInfo = &next;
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
    intentbody::SessionState* s = intentbody::find_session(session);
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
    const long before = g_allocs.load();
    for (int i = 0; i < 2000; ++i) frame();
    const long allocs = g_allocs.load() - before;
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

}  // namespace
