#include "support/xr_app.h"

#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "estimator/estimator.h"
#include "estimator/model.h"
#include "training/random_model.h"

namespace bt_test {

namespace {
// Removes this process's temp dirs at exit (each test runs in its own process under ctest).
struct TempDirs {
    std::vector<std::filesystem::path> made;
    ~TempDirs() {
        std::error_code ec;
        for (const auto& d : made) std::filesystem::remove_all(d, ec);
    }
};
TempDirs g_temp_dirs;
}  // namespace

std::string temp_dir(const std::string& tag) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("intentbody-bt-" + std::to_string(::getpid()) + "-" + tag);
    if (!std::filesystem::exists(dir)) g_temp_dirs.made.push_back(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string random_model_file(int hidden) {
    const std::string path = temp_dir("model") + "/random_h" + std::to_string(hidden) + ".safetensors";
    if (!std::filesystem::exists(path)) intentbody::save_model(path, intentbody::random_model(hidden, 17));
    return path;
}

bool layer_built() {
    const std::string bin = INTENTBODY_BINARY_DIR;
    return std::filesystem::exists(bin + "/share/openxr/1/api_layers/implicit.d/XrApiLayer_intentbody.json") &&
           std::filesystem::exists(bin + "/tests/mock_runtime/mock_runtime.json");
}

void apply_env(const Env& env, const std::string& tag) {
    const std::string dir = temp_dir(tag);
    const std::string bin = INTENTBODY_BINARY_DIR;
    std::ofstream(dir + "/intentbody.json") << env.layer_config;
    std::ofstream(dir + "/mock.json") << env.mock_config;
    ::setenv("XR_RUNTIME_JSON", (bin + "/tests/mock_runtime/mock_runtime.json").c_str(), 1);
    ::setenv("INTENTBODY_CONFIG", (dir + "/intentbody.json").c_str(), 1);
    ::setenv("INTENTBODY_MOCK_CONFIG", (dir + "/mock.json").c_str(), 1);
    ::setenv("HOME", dir.c_str(), 1);
    ::setenv("XDG_CONFIG_DIRS", (dir + "/no-config").c_str(), 1);
    ::setenv("XDG_DATA_HOME", (dir + "/no-data").c_str(), 1);
    // Implicit layers: ours from the build tree; explicit ones (core validation) from /usr/share.
    ::setenv("XDG_DATA_DIRS", ((env.with_layer ? bin + "/share:" : std::string()) + "/usr/share").c_str(), 1);
    ::unsetenv("XR_API_LAYER_PATH");
    ::unsetenv("INTENTBODY_RECORD");
    ::unsetenv("INTENTBODY_LOG");
    if (env.validation) ::setenv("XR_ENABLE_API_LAYERS", "XR_APILAYER_LUNARG_core_validation", 1);
    else ::unsetenv("XR_ENABLE_API_LAYERS");
}

XrApp::~XrApp() { destroy_instance(); }

XrResult XrApp::create_instance(const std::vector<const char*>& extensions) {
    std::vector<const char*> exts = extensions;
    exts.push_back(XR_MND_HEADLESS_EXTENSION_NAME);
    XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
    std::snprintf(ci.applicationInfo.applicationName, XR_MAX_APPLICATION_NAME_SIZE, "body-tracking-test");
    ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.enabledExtensionNames = exts.data();
    XrResult r = xrCreateInstance(&ci, &instance);
    if (XR_FAILED(r)) return r;
    XrSystemGetInfo gi{XR_TYPE_SYSTEM_GET_INFO};
    gi.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    return xrGetSystem(instance, &gi, &system);
}

bool XrApp::poll_until(XrSessionState wanted, int max_polls) {
    for (int i = 0; i < max_polls; ++i) {
        XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
        while (xrPollEvent(instance, &ev) == XR_SUCCESS) {
            if (ev.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED)
                state_ = reinterpret_cast<XrEventDataSessionStateChanged*>(&ev)->state;
            ev = XrEventDataBuffer{XR_TYPE_EVENT_DATA_BUFFER};
        }
        if (state_ == wanted) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

bool XrApp::create_session() {
    XrSessionCreateInfo si{XR_TYPE_SESSION_CREATE_INFO};
    si.systemId = system;
    if (XR_FAILED(xrCreateSession(instance, &si, &session))) return false;
    XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
    rs.poseInReferenceSpace.orientation.w = 1.f;
    rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
    if (XR_FAILED(xrCreateReferenceSpace(session, &rs, &stage))) return false;
    rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
    if (XR_FAILED(xrCreateReferenceSpace(session, &rs, &local))) return false;
    rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_VIEW;
    if (XR_FAILED(xrCreateReferenceSpace(session, &rs, &view))) return false;
    if (!poll_until(XR_SESSION_STATE_READY, 2000)) return false;
    XrSessionBeginInfo bi{XR_TYPE_SESSION_BEGIN_INFO};
    bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    return XR_SUCCEEDED(xrBeginSession(session, &bi));
}

bool XrApp::run_frames(int frames, const std::function<void(XrTime)>& each, int sleep_us) {
    for (int i = 0; i < frames; ++i) {
        poll_until(state_, 1);
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        XrFrameWaitInfo wi{XR_TYPE_FRAME_WAIT_INFO};
        if (XR_FAILED(xrWaitFrame(session, &wi, &fs))) return false;
        XrFrameBeginInfo fbi{XR_TYPE_FRAME_BEGIN_INFO};
        if (XR_FAILED(xrBeginFrame(session, &fbi))) return false;
        last_time = fs.predictedDisplayTime;
        if (each) each(fs.predictedDisplayTime);
        XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
        fe.displayTime = fs.predictedDisplayTime;
        fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
        if (XR_FAILED(xrEndFrame(session, &fe))) return false;
        if (sleep_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
    }
    return true;
}

void XrApp::destroy_session() {
    if (session == XR_NULL_HANDLE) return;
    for (XrSpace* s : {&stage, &local, &view})
        if (*s != XR_NULL_HANDLE) {
            xrDestroySpace(*s);
            *s = XR_NULL_HANDLE;
        }
    xrDestroySession(session);
    session = XR_NULL_HANDLE;
    state_ = XR_SESSION_STATE_UNKNOWN;
}

void XrApp::destroy_instance() {
    destroy_session();
    if (instance != XR_NULL_HANDLE) xrDestroyInstance(instance);
    instance = XR_NULL_HANDLE;
}

bool XrApp::attach_grip_actions() {
    XrActionSetCreateInfo si{XR_TYPE_ACTION_SET_CREATE_INFO};
    std::strcpy(si.actionSetName, "app");
    std::strcpy(si.localizedActionSetName, "app");
    if (XR_FAILED(xrCreateActionSet(instance, &si, &action_set))) return false;
    xrStringToPath(instance, "/user/hand/left", &hand_paths[0]);
    xrStringToPath(instance, "/user/hand/right", &hand_paths[1]);
    XrActionCreateInfo ai{XR_TYPE_ACTION_CREATE_INFO};
    std::strcpy(ai.actionName, "grip");
    std::strcpy(ai.localizedActionName, "grip");
    ai.actionType = XR_ACTION_TYPE_POSE_INPUT;
    ai.countSubactionPaths = 2;
    ai.subactionPaths = hand_paths;
    if (XR_FAILED(xrCreateAction(action_set, &ai, &grip))) return false;
    XrPath profile, bl, br;
    xrStringToPath(instance, "/interaction_profiles/khr/simple_controller", &profile);
    xrStringToPath(instance, "/user/hand/left/input/grip/pose", &bl);
    xrStringToPath(instance, "/user/hand/right/input/grip/pose", &br);
    XrActionSuggestedBinding b[2] = {{grip, bl}, {grip, br}};
    XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    sb.interactionProfile = profile;
    sb.countSuggestedBindings = 2;
    sb.suggestedBindings = b;
    if (XR_FAILED(xrSuggestInteractionProfileBindings(instance, &sb))) return false;
    XrSessionActionSetsAttachInfo at{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    at.countActionSets = 1;
    at.actionSets = &action_set;
    if (XR_FAILED(xrAttachSessionActionSets(session, &at))) return false;
    active_set = {action_set, XR_NULL_PATH};
    sync_info.countActiveActionSets = 1;
    sync_info.activeActionSets = &active_set;
    return true;
}

XrSpace XrApp::create_grip_space(int hand) {
    XrActionSpaceCreateInfo ci{XR_TYPE_ACTION_SPACE_CREATE_INFO};
    ci.action = grip;
    ci.subactionPath = hand_paths[hand];
    ci.poseInActionSpace.orientation.w = 1.f;
    XrSpace space = XR_NULL_HANDLE;
    return XR_SUCCEEDED(xrCreateActionSpace(session, &ci, &space)) ? space : XR_NULL_HANDLE;
}

}  // namespace bt_test
