// What the body-tracking endpoints (body_tracking_fb.cpp, body_tracking_htc.cpp) share: the
// per-session body (the estimator worker, created with the first tracker) and the registry of
// live trackers (handles are never-reused ids, so a destroyed handle is recognised). Where the
// body is placed in the app's spaces: body_placement.h.
#pragma once
#include <openxr/openxr.h>

#include <array>
#include <atomic>
#include <memory>
#include <mutex>

#include "xr/body_tracking_ext.h"
#include "layer/estimator_worker.h"
#include "layer/joint_map.h"

namespace intentbody::layer {

struct SessionState;
struct InstanceState;

// Per-session state, hung on SessionState::body_tracking.
struct SessionBody {
    std::mutex mutex;                         // guards creation of the worker only
    std::unique_ptr<EstimatorWorker> worker;  // created with the first tracker
    std::atomic<EstimatorWorker*> ready{nullptr};
    // HTC: the skeleton generations xrLocateBodyJointsHTC returned in this session (bit g - 1 for
    // generation g); xrGetBodySkeletonHTC accepts exactly those, from any tracker of the session.
    std::atomic<uint64_t> htc_generations_returned{0};
};

enum class TrackerApi : uint8_t { kFB, kHTC };

struct BodyTracker {
    uint64_t id = 0;  // the handle value the app holds
    TrackerApi api = TrackerApi::kFB;
    JointSet set = JointSet::kFB;
    SessionState* session = nullptr;
    EstimatorWorker* worker = nullptr;
};

// The session's body-tracking state: set up when the layer's session state is, torn down (with
// every tracker of the session) before it is.
void create_session_body(SessionState& s);
void destroy_session_body(SessionState& s);

// Creates the tracker (and the session's worker if needed); returns its handle id, 0 on failure.
uint64_t create_tracker(SessionState& s, TrackerApi api, JointSet set);
// The live tracker for a handle id of the given API, or nullptr (never created, destroyed, or the
// other API's handle).
BodyTracker* find_tracker(uint64_t id, TrackerApi api);
bool destroy_tracker(uint64_t id, TrackerApi api);

const JointMap& tracker_map(const BodyTracker& tracker);

// HTC skeleton generations: noted when xrLocateBodyJointsHTC returns one, checked by
// xrGetBodySkeletonHTC ("any value returned ... during the current session"). Lock-free.
void note_generation_returned(const BodyTracker& tracker, uint32_t generation);
bool generation_returned(const BodyTracker& tracker, uint32_t generation);

// Whether the app enabled an extension the layer serves itself (vs the runtime's, passed through).
bool layer_serves(const SessionState& s, const char* extension);

template <typename H>
uint64_t handle_id(H h) { return reinterpret_cast<uint64_t>(h); }
template <typename H>
H as_handle(uint64_t id) { return reinterpret_cast<H>(id); }

}  // namespace intentbody::layer
