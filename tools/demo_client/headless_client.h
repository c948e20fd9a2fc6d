// A minimal headless OpenXR app (XR_MND_headless): instance, session, frame loop for a number of
// frames, clean STOPPING -> IDLE -> EXITING shutdown. It has no actions of its own, like a
// desktop tool; the layer tracks head and hands regardless.
#pragma once
#include <string>

namespace demo {

struct ClientOptions {
    int frames = 450;
};

struct ClientResult {
    bool ok = false;
    std::string error;
    int frames = 0;
    std::string runtime_name;
};

ClientResult run_headless_client(const ClientOptions& opt);

}  // namespace demo
