// Per-session state: the layer's spaces, what it knows of the app's input calls, the tracking
// buffer the estimator reads, and the recorder.
#pragma once
#include <openxr/openxr.h>

#include <atomic>
#include <memory>

#include "estimator/tracking.h"
#include "layer/log.h"
#include "layer/tracking_buffer.h"

namespace intentbody::layer {

struct InstanceState;
class Recorder;
struct SessionBody;

struct SessionState {
    XrSession handle = XR_NULL_HANDLE;
    InstanceState* instance = nullptr;

    // Spaces the layer owns. Base = STAGE when the runtime has it, else LOCAL.
    XrReferenceSpaceType base_type = XR_REFERENCE_SPACE_TYPE_LOCAL;
    XrSpace base_space = XR_NULL_HANDLE;
    XrSpace view_space = XR_NULL_HANDLE;
    // Created after attach; atomics because the app may attach, wait and sync on different
    // threads (the spaces are published before `layer_set_attached`).
    std::atomic<XrSpace> left_space{XR_NULL_HANDLE}, right_space{XR_NULL_HANDLE};

    // The app's xrWaitFrame and xrSyncActions may run on different threads: everything both of
    // them read or write is atomic (relaxed; nothing else is published through these).
    std::atomic<bool> attached{false};            // action sets attached (by the app or by us)
    std::atomic<bool> layer_set_attached{false};  // ... and ours is among them
    std::atomic<uint64_t> frames{0};              // xrWaitFrame calls that succeeded
    std::atomic<uint64_t> last_app_sync_frame{0};  // value of `frames` at the app's last successful xrSyncActions
    std::atomic<bool> app_ever_synced{false};
    std::atomic<XrTime> predicted_time{0};  // from the latest xrWaitFrame (apps may sync on another thread)
    XrTime last_sample_time = 0;       // time of the latest pushed sample; only under `sampling`
    // The session's clock: false until an xrWaitFrame gives a display time (frame.cpp); until
    // then head and hands are sampled at the times of the app's own xrLocateSpace calls.
    std::atomic<bool> frame_clock{false};
    std::atomic<bool> said_locate_clock{false};  // the log line saying so, once

    // Faults of the runtime on the per-frame path, each logged when it starts and when it ends, not
    // every frame: the app's xrWaitFrame or xrSyncActions failing (the failing result; XR_SUCCESS =
    // none), the display time standing still (frames so far; 0 = it advances) or going back.
    std::atomic<XrResult> wait_failing{XR_SUCCESS}, sync_failing{XR_SUCCESS};
    std::atomic<uint32_t> clock_stalled_frames{0};
    std::atomic<bool> clock_restart{false};  // the display time went back: the next sample starts the new clock

    std::atomic<bool> sampling{false};  // guards the single-producer side of `buffer`
    bool head_lost = false;             // the latest sample had no head; only under `sampling`
    TrackingSample last_good;          // poses kept when a locate comes back invalid
    TrackingBuffer buffer;             // single producer: the app thread
    std::unique_ptr<Recorder> recorder;

    // Body-tracking state (body_trackers.h): created and destroyed with this state.
    std::unique_ptr<SessionBody> body_tracking;

    SessionState();
    ~SessionState();
};

// Sets up the layer's state for a session the runtime just created (failures are logged; the
// app's session is unaffected) and tears it down (hooks, recorder flush, optionally our spaces).
void create_session_state(InstanceState& inst, XrSession session);
void destroy_session_state(InstanceState& inst, XrSession session, bool destroy_spaces);

// A pose the layer can use: every component finite and a quaternion of norm 0.5-1.5 (runtimes
// may flag NaN, inf or zero-quaternion poses valid).
bool usable_pose(const XrPosef& p);

// "XR_ERROR_SESSION_LOST" for XR_ERROR_SESSION_LOST; "an unknown XrResult" for a value the headers
// do not name.
const char* result_name(XrResult r);

// The result of a runtime call on a session's per-frame path (`failing`: the session's record of
// that call): logs once when the call starts failing (or fails differently), saying what the
// layer does `meanwhile`, and once when it succeeds again. One relaxed load when nothing changed.
void note_call_result(std::atomic<XrResult>& failing, LogLimiter& site, const char* call, XrResult r, const char* meanwhile);

// Locates head and hands at `time` and pushes one sample (at most one per distinct time; after a
// clock restart, the first of the new clock). App thread only; no allocation.
void sample_tracking(SessionState& s, XrTime time);

// Frame clocks (frame.cpp): xrWaitFrame gave `s` a display time; and the live sessions without one
// (cheap: one atomic load, for every xrLocateSpace of every app).
void note_frame_clock(SessionState& s);
int sessions_without_frame_clock();
void note_session_without_frame_clock(int change);  // +1: a session was created; -1: destroyed without a clock

}  // namespace intentbody::layer
