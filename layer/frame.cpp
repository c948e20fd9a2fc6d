// xrWaitFrame: remembers the predicted display time, and tracks head and hands for apps that
// never sync actions (for the others, sampling happens in their xrSyncActions). xrLocateSpace:
// the clock of apps without a frame clock (headless apps, recorders, runtimes whose xrWaitFrame
// reports no display time): head and hands are sampled at the times the app locates its spaces.
#include "layer/api.h"
#include "layer/entry_point.h"
#include "layer/actions.h"
#include "layer/instance.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {

// An app that has not attached its action sets after this many frames is taken to have none;
// the layer then attaches its own (later, the app's own attach would be refused).
constexpr uint64_t kSelfAttachAfterFrames = 60;
// An app that has not synced for this many frames is taken not to sync; the layer syncs its set.
constexpr uint64_t kSelfSyncAfterFrames = 3;

std::atomic<int> g_without_frame_clock{0};

}  // namespace

void note_session_without_frame_clock(int change) { g_without_frame_clock.fetch_add(change); }
int sessions_without_frame_clock() { return g_without_frame_clock.load(std::memory_order_relaxed); }

void note_frame_clock(SessionState& s) {
    if (s.frame_clock.exchange(true)) return;
    g_without_frame_clock.fetch_sub(1);
    if (s.said_locate_clock.load()) IB_INFO("xrWaitFrame now gives display times: head and hands are tracked at them");
}

XrResult XRAPI_CALL layer_xrWaitFrame(XrSession session, const XrFrameWaitInfo* info, XrFrameState* state) {
    return guarded("xrWaitFrame", [&]() -> XrResult {
        SessionState* s = find_session(session);
        InstanceState* inst = s ? s->instance : first_instance();
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        const XrResult res = inst->next.xrWaitFrame(session, info, state);
        if (!s) return res;
        static LogLimiter wait_log(8);
        note_call_result(s->wait_failing, wait_log, "xrWaitFrame", res,
                         "no head or hand samples until it succeeds (bodies go inactive)");
        if (XR_FAILED(res) || !state) return res;
        const uint64_t frames = s->frames.fetch_add(1, std::memory_order_relaxed) + 1;
        // Headless runtimes may report time 0: keep the last good time then.
        if (state->predictedDisplayTime > 0) {
            s->predicted_time.store(state->predictedDisplayTime, std::memory_order_relaxed);
            note_frame_clock(*s);
        }
        if (!s->attached.load(std::memory_order_relaxed) && frames >= kSelfAttachAfterFrames) attach_layer_set_alone(*s);
        const bool app_syncs = s->app_ever_synced.load(std::memory_order_relaxed) &&
                               frames - s->last_app_sync_frame.load(std::memory_order_relaxed) <= kSelfSyncAfterFrames;
        if (!app_syncs) {
            sync_layer_set_alone(*s);
            sample_tracking(*s, s->predicted_time.load(std::memory_order_relaxed));
        }
        return res;
    });
}

XrResult XRAPI_CALL layer_xrLocateSpace(XrSpace space, XrSpace base, XrTime time, XrSpaceLocation* location) {
    return guarded("xrLocateSpace", [&]() -> XrResult {
        // A space does not name its instance; the layer's instances share one runtime, whose
        // xrLocateSpace the first one's dispatch reaches (as xrDestroySession does without state).
        InstanceState* inst = first_instance();
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        const XrResult res = inst->next.xrLocateSpace(space, base, time, location);  // the app's answer, unchanged
        if (XR_FAILED(res) || time <= 0 || sessions_without_frame_clock() <= 0) return res;
        SessionState* s = only_session();
        if (!s || s->frame_clock.load(std::memory_order_relaxed)) return res;
        if (!s->said_locate_clock.exchange(true))
            IB_INFO("no display time from xrWaitFrame (yet): head and hands are tracked at the times of the app's xrLocateSpace calls");
        sample_tracking(*s, time);
        return res;
    });
}

}  // namespace intentbody::layer
