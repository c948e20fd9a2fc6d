// Per-instance state: the next layer's functions, what the app enabled, the config, and the
// layer's own action set (actions belong to the instance; they are attached per session).
#pragma once
#include <openxr/openxr.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "layer/config.h"
#include "layer/dispatch.h"
#include "layer/handle_map.h"

namespace intentbody::layer {

struct SessionState;

struct InstanceState {
    XrInstance handle = XR_NULL_HANDLE;
    PFN_xrGetInstanceProcAddr next_gipa = nullptr;
    DispatchTable next;
    std::string app_name;
    XrVersion api_version = 0;
    // Every extension the app asked for (including those the layer serves itself).
    std::vector<std::string> enabled_extensions;
    // The subset the layer implements (removed before xrCreateInstance went down).
    std::vector<std::string> layer_extensions;
    Config config;

    // The layer's tracking actions (created lazily, on first need). actions_mutex also guards
    // app_profiles and common_profiles_suggested.
    std::mutex actions_mutex;
    XrActionSet action_set = XR_NULL_HANDLE;
    XrAction grip_action = XR_NULL_HANDLE;
    XrPath left_hand = XR_NULL_PATH, right_hand = XR_NULL_PATH;
    // Interaction profiles the app suggested bindings for (the layer merged its own into them).
    std::set<XrPath> app_profiles;

    bool common_profiles_suggested = false;
    // Numbers each session's recording file. Atomic: the app may create sessions of one instance
    // on several threads at once (xrCreateSession does not synchronize on the instance).
    std::atomic<int> sessions_created{0};

    HandleMap<XrSession, SessionState> sessions;

    bool extension_enabled(const char* name) const;
    bool layer_serves(const char* name) const;  // enabled by the app and implemented by the layer
};

// The registry of live instances (one in practice with the 1.0.20 loader).
InstanceState* find_instance(XrInstance instance);
// Any live instance: the fallback dispatch for handles the layer keeps no state for.
InstanceState* first_instance();
// Session lookup across instances; nullptr for sessions the layer has no state for.
SessionState* find_session(XrSession session);
// The one live session of the process, or nullptr when there are none or several: a space an app
// locates belongs to some session, and only with one session is it known to be that one (with
// several, another thread may be destroying the others).
SessionState* only_session();

}  // namespace intentbody::layer
