// A minimal headless OpenXR app for the body-tracking tests, running in-process through the real
// Khronos loader, with the layer found as an implicit layer in the build tree and the mock runtime
// (XR_RUNTIME_JSON). Each test sets the environment (layer config, mock config) before creating
// the instance; the loader re-reads manifests and the layer re-reads its config per instance.
#pragma once
#include <openxr/openxr.h>

#include <functional>
#include <string>
#include <vector>

#include "tools/demo_client/body_tracking_client.h"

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
// The layer's implicit manifest and the mock runtime's manifest are in the build tree.
bool layer_built();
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
    // The app's own input, like a typical app: an action set with a grip pose action for both
    // hands (simple controller bindings) attached to the session, synced with `sync_info`.
    bool attach_grip_actions();
    // An action space on the grip pose of hand 0 (left) or 1 (right); XR_NULL_HANDLE on failure.
    XrSpace create_grip_space(int hand);

    XrInstance instance = XR_NULL_HANDLE;
    XrSystemId system = XR_NULL_SYSTEM_ID;
    XrSession session = XR_NULL_HANDLE;
    XrSpace stage = XR_NULL_HANDLE, local = XR_NULL_HANDLE, view = XR_NULL_HANDLE;
    XrTime last_time = 0;
    XrActionSet action_set = XR_NULL_HANDLE;
    XrAction grip = XR_NULL_HANDLE;
    XrPath hand_paths[2] = {XR_NULL_PATH, XR_NULL_PATH};
    XrActiveActionSet active_set{};
    XrActionsSyncInfo sync_info{XR_TYPE_ACTIONS_SYNC_INFO};

private:
    bool poll_until(XrSessionState wanted, int max_polls);
    XrSessionState state_ = XR_SESSION_STATE_UNKNOWN;
};

// Function pointers of both extensions, looked up through the loader (shared with the demo).
using BodyFns = body_client::BodyTrackingFns;

}  // namespace bt_test
