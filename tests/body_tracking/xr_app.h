// A minimal headless OpenXR app for the body-tracking tests, running in-process through the real
// Khronos loader, with the layer found as an implicit layer in the build tree and the mock runtime
// (XR_RUNTIME_JSON). Each test sets the environment (layer config, mock config) before creating
// the instance; the loader re-reads manifests and the layer re-reads its config per instance.
#pragma once
#include <openxr/openxr.h>

#include <functional>
#include <string>
#include <vector>

#include "layer/body_tracking_ext.h"

namespace bt_test {

struct Env {
    std::string layer_config = "{}";      // JSON text for INTENTBODY_CONFIG
    std::string mock_config = R"({"paced": false})";
    bool validation = false;              // stack the core validation layer (explicit, below ours)
    bool with_layer = true;
};
// Writes the config files into a temp dir and sets the process environment for the next instance.
void apply_env(const Env& env, const std::string& tag);
std::string temp_dir(const std::string& tag);
// A random model file (hidden units) in the temp dir, written once per process.
std::string random_model_file(int hidden = 48);

class XrApp {
public:
    ~XrApp();
    XrResult create_instance(const std::vector<const char*>& extensions);
    bool create_session();  // headless; waits for READY and begins
    // Runs `frames` frames; `each(predicted_time)` is called between xrBeginFrame and xrEndFrame.
    // `sleep_us` between frames lets the estimator worker keep up with the unpaced mock clock.
    bool run_frames(int frames, const std::function<void(XrTime)>& each = {}, int sleep_us = 1500);
    void destroy_session();
    void destroy_instance();

    template <typename PFN>
    XrResult get(const char* name, PFN* out) {
        return xrGetInstanceProcAddr(instance, name, reinterpret_cast<PFN_xrVoidFunction*>(out));
    }

    XrInstance instance = XR_NULL_HANDLE;
    XrSystemId system = XR_NULL_SYSTEM_ID;
    XrSession session = XR_NULL_HANDLE;
    XrSpace stage = XR_NULL_HANDLE, local = XR_NULL_HANDLE, view = XR_NULL_HANDLE;
    XrTime last_time = 0;

private:
    bool poll_until(XrSessionState wanted, int max_polls);
    XrSessionState state_ = XR_SESSION_STATE_UNKNOWN;
};

// Function pointers of both extensions, looked up through the loader.
struct BodyFns {
    PFN_xrCreateBodyTrackerFB create_fb = nullptr;
    PFN_xrDestroyBodyTrackerFB destroy_fb = nullptr;
    PFN_xrLocateBodyJointsFB locate_fb = nullptr;
    PFN_xrGetBodySkeletonFB skeleton_fb = nullptr;
    PFN_xrCreateBodyTrackerHTC create_htc = nullptr;
    PFN_xrDestroyBodyTrackerHTC destroy_htc = nullptr;
    PFN_xrLocateBodyJointsHTC locate_htc = nullptr;
    PFN_xrGetBodySkeletonHTC skeleton_htc = nullptr;
    XrResult load_fb(XrApp& app);
    XrResult load_htc(XrApp& app);
};

}  // namespace bt_test
