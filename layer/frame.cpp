// xrWaitFrame: remembers the predicted display time, and tracks head and hands for apps that
// never sync actions (for the others, sampling happens in their xrSyncActions).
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

}  // namespace

XrResult XRAPI_CALL layer_xrWaitFrame(XrSession session, const XrFrameWaitInfo* info, XrFrameState* state) {
    return guarded("xrWaitFrame", [&]() -> XrResult {
        SessionState* s = find_session(session);
        InstanceState* inst = s ? s->instance : first_instance();
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        const XrResult res = inst->next.xrWaitFrame(session, info, state);
        if (!s || XR_FAILED(res) || !state) return res;
        const uint64_t frames = s->frames.fetch_add(1, std::memory_order_relaxed) + 1;
        // Headless runtimes may report time 0: keep the last good time then.
        if (state->predictedDisplayTime > 0) s->predicted_time.store(state->predictedDisplayTime, std::memory_order_relaxed);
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

}  // namespace intentbody::layer
