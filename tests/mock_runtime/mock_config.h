// The mock runtime's configuration: a JSON file named by INTENTBODY_MOCK_CONFIG (all keys optional).
//   script             recording CSV to replay (relative to the config file); "" = procedural motion
//   rate_hz            display rate (default 90)
//   paced              sleep in xrWaitFrame to keep the rate (default true; false = as fast as asked)
//   display_time       xrWaitFrame reports predicted display times (default true; false = 0, as
//                      headless Monado does)
//   loop               loop the script at its end (default true; false = hold the last sample)
//   exit_after_frames  request exit (STOPPING) after this many frames; 0 = never
//   extensions         extra extension names to advertise (e.g. "XR_FB_body_tracking")
//   interaction_profile the controllers' native profile (default oculus/touch_controller)
//   has_stage          offer a STAGE space (default true)
//   log                file that also receives the log of rejected calls
//   trace              file receiving one line per action-space location and per submitted frame
//   faults             runtime faults injected on command: an array of
//                      {"kind": K, "from_frame": N, "frames": M}. Frames are counted per instance
//                      over all its sessions: frame n runs from the instance's n-th xrWaitFrame
//                      (n >= 1) to the next, so a fault covers xrWaitFrame calls N .. N+M-1 and
//                      every call between them. Kinds (see FaultKind):
//     locate_fails         xrLocateSpace returns XR_ERROR_RUNTIME_FAILURE
//     locate_untracked     xrLocateSpace succeeds with locationFlags 0
//     sync_fails           xrSyncActions returns XR_ERROR_RUNTIME_FAILURE (action states unchanged)
//     head_lost            the headset is not tracked: VIEW is not locatable (flags 0), nor the views
//     time_back            xrWaitFrame's display times are 1 s earlier (the clock jumps back at N
//                          and forward again after the fault)
//     time_frozen          xrWaitFrame repeats the display time of frame N-1
//     flags_position_only  xrLocateSpace flags only POSITION_VALID | POSITION_TRACKED
//     flags_without_tracked xrLocateSpace flags ORIENTATION_VALID | POSITION_VALID, never TRACKED
//     session_loss         xrWaitFrame N queues XR_SESSION_STATE_LOSS_PENDING; from then on every
//                          call on that session or its spaces but the destroy functions returns
//                          XR_ERROR_SESSION_LOST (a later session is not lost). No "frames".
//     instance_lost        from frame N on, every call on the instance or its children but the
//                          destroy functions and xrGetInstanceProcAddr returns
//                          XR_ERROR_INSTANCE_LOST. No "frames".
#pragma once
#include <string>
#include <vector>

namespace mock {

enum class FaultKind {
    kLocateFails,
    kLocateUntracked,
    kSyncFails,
    kHeadLost,
    kTimeBack,
    kTimeFrozen,
    kFlagsPositionOnly,
    kFlagsWithoutTracked,
    kSessionLoss,
    kInstanceLost,
};
const char* fault_name(FaultKind kind);

struct Fault {
    FaultKind kind = FaultKind::kLocateFails;
    long from_frame = 1;
    long frames = 1;  // session_loss: 1 (the session of frame N); instance_lost: every later frame
};

struct Config {
    std::string script;
    double rate_hz = 90.0;
    bool paced = true;
    bool display_time = true;
    bool loop = true;
    long exit_after_frames = 0;
    std::vector<std::string> extensions;
    std::string interaction_profile = "/interaction_profiles/oculus/touch_controller";
    bool has_stage = true;
    std::string log;
    std::string trace;
    std::vector<Fault> faults;
};

// Reads INTENTBODY_MOCK_CONFIG (defaults when unset). Problems go to `out_errors`.
Config load_config(std::vector<std::string>* out_errors);

}  // namespace mock
