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

// A display time this far behind the previous one is a new clock, not jitter or a stale frame.
constexpr XrTime kClockRestartBackNs = 100'000'000;

std::atomic<int> g_without_frame_clock{0};

// The runtime's clock, frame to frame. One that stands still (or steps back a little) gives no new
// samples until it advances (one sample per distinct time): the body holds, as the runtime's poses
// at that time do. One that goes back further is a new clock: the next sample starts it and the
// estimator restarts on it (it takes time in order), instead of the body waiting for the old
// clock's time to come round again. Each logged once per episode.
void note_display_time(SessionState& s, XrTime previous, XrTime now) {
    static LogLimiter clock_log(8);
    if (now > previous) {
        if (const uint32_t n = s.clock_stalled_frames.exchange(0, std::memory_order_relaxed))
            IB_LOG_LIMITED(clock_log, LogLevel::Info, "xrWaitFrame: the display time advances again after %u frames", unsigned(n));
        return;
    }
    if (previous - now > kClockRestartBackNs) {
        s.clock_stalled_frames.store(0, std::memory_order_relaxed);
        s.clock_restart.store(true, std::memory_order_relaxed);
        IB_LOG_LIMITED(clock_log, LogLevel::Warn,
                       "xrWaitFrame: the display time went back %.3f s; head and hands are tracked on the new clock (the body restarts)",
                       double(previous - now) * 1e-9);
        return;
    }
    if (s.clock_stalled_frames.fetch_add(1, std::memory_order_relaxed) == 0)
        IB_LOG_LIMITED(clock_log, LogLevel::Warn,
                       "xrWaitFrame: the display time does not advance (%.3f ms back); no new head or hand samples until it does",
                       double(previous - now) * 1e-6);
}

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
        note_call_result(s->wait_failing, wait_log, "xrWaitFrame", res, "no head or hand samples until it succeeds");
        if (XR_FAILED(res) || !state) return res;
        const uint64_t frames = s->frames.fetch_add(1, std::memory_order_relaxed) + 1;
        // Headless runtimes may report time 0: keep the last good time then.
        if (state->predictedDisplayTime > 0) {
            const XrTime previous = s->predicted_time.exchange(state->predictedDisplayTime, std::memory_order_relaxed);
            if (previous > 0) note_display_time(*s, previous, state->predictedDisplayTime);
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
