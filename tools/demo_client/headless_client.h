// A minimal headless OpenXR app (XR_MND_headless): instance, session, frame loop for a number of
// frames, clean STOPPING -> IDLE -> EXITING shutdown. It has no actions of its own, like a
// desktop tool; the layer tracks head and hands regardless.
#pragma once
#include <openxr/openxr.h>

#include <functional>
#include <string>
#include <vector>

namespace demo {

struct ClientOptions {
    int frames = 450;
    // Extra instance extensions to enable (the caller checked they are offered).
    std::vector<std::string> extensions;
    // Hooks (all optional): once the session runs, every frame between xrBeginFrame and
    // xrEndFrame with the predicted display time, and before the session ends.
    std::function<void(XrInstance, XrSession)> on_session_begin;
    std::function<void(XrTime)> on_frame;
    std::function<void()> on_session_end;
};

struct ClientResult {
    bool ok = false;
    std::string error;
    int frames = 0;
    std::string runtime_name;
};

ClientResult run_headless_client(const ClientOptions& opt);

}  // namespace demo
