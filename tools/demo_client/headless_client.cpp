#include "headless_client.h"

#include <openxr/openxr.h>

#include <cstring>
#include <string>
#include <vector>

namespace demo {
namespace {

struct Failure {
    std::string what;
};

void check(XrResult r, const char* call) {
    if (XR_FAILED(r)) throw Failure{std::string(call) + " failed with XrResult " + std::to_string(int(r))};
}
#define XR_CHECK(call) check((call), #call)

}  // namespace

ClientResult run_headless_client(const ClientOptions& opt) {
    ClientResult res;
    XrInstance instance = XR_NULL_HANDLE;
    try {
        std::vector<const char*> exts = {XR_MND_HEADLESS_EXTENSION_NAME};
        for (const auto& e : opt.extensions) exts.push_back(e.c_str());
        XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
        std::strcpy(ci.applicationInfo.applicationName, "intentbody-demo");
        ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
        ci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
        ci.enabledExtensionNames = exts.data();
        XR_CHECK(xrCreateInstance(&ci, &instance));
        XrInstanceProperties ip{XR_TYPE_INSTANCE_PROPERTIES};
        XR_CHECK(xrGetInstanceProperties(instance, &ip));
        res.runtime_name = ip.runtimeName;
        XrSystemGetInfo gi{XR_TYPE_SYSTEM_GET_INFO};
        gi.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
        XrSystemId system;
        XR_CHECK(xrGetSystem(instance, &gi, &system));
        XrSessionCreateInfo si{XR_TYPE_SESSION_CREATE_INFO};
        si.systemId = system;
        XrSession session;
        XR_CHECK(xrCreateSession(instance, &si, &session));
        bool running = false, exiting = false, exit_requested = false;
        while (!exiting) {
            XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
            while (xrPollEvent(instance, &ev) == XR_SUCCESS) {
                if (ev.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
                    const auto* e = reinterpret_cast<XrEventDataSessionStateChanged*>(&ev);
                    if (e->state == XR_SESSION_STATE_READY) {
                        XrSessionBeginInfo bi{XR_TYPE_SESSION_BEGIN_INFO};
                        bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
                        XR_CHECK(xrBeginSession(session, &bi));
                        running = true;
                        if (opt.on_session_begin) opt.on_session_begin(instance, session);
                    } else if (e->state == XR_SESSION_STATE_STOPPING) {
                        if (opt.on_session_end) opt.on_session_end();
                        XR_CHECK(xrEndSession(session));
                        running = false;
                    } else if (e->state == XR_SESSION_STATE_EXITING || e->state == XR_SESSION_STATE_LOSS_PENDING) {
                        exiting = true;
                    }
                }
                ev = {XR_TYPE_EVENT_DATA_BUFFER};
            }
            if (!running) continue;
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            XR_CHECK(xrWaitFrame(session, nullptr, &fs));
            XR_CHECK(xrBeginFrame(session, nullptr));
            if (opt.on_frame) opt.on_frame(fs.predictedDisplayTime);
            XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
            fe.displayTime = fs.predictedDisplayTime;
            fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
            XR_CHECK(xrEndFrame(session, &fe));
            if (++res.frames >= opt.frames && !exit_requested) {
                XR_CHECK(xrRequestExitSession(session));
                exit_requested = true;
            }
        }
        XR_CHECK(xrDestroySession(session));
        XR_CHECK(xrDestroyInstance(instance));
        res.ok = true;
    } catch (const Failure& f) {
        res.error = f.what;
        if (instance != XR_NULL_HANDLE) xrDestroyInstance(instance);
    }
    return res;
}

}  // namespace demo
