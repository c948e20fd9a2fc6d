#include "layer/body_trackers.h"

#include <vector>

#include "layer/api.h"
#include "layer/handle_map.h"
#include "layer/instance.h"
#include "layer/log.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {

// Handle values: (serial << 4) | api tag. Serials only grow, so a destroyed handle never becomes
// valid again, and an FB handle passed to an HTC function is recognised as invalid.
std::atomic<uint64_t> g_next_serial{1};
HandleMap<uint64_t, BodyTracker, 64> g_trackers;

constexpr uint64_t tag_of(TrackerApi api) { return api == TrackerApi::kFB ? 0x5u : 0xAu; }

EstimatorWorker* ensure_worker(SessionState& s) {
    SessionBody* body = s.body_tracking.get();
    if (!body) return nullptr;
    if (EstimatorWorker* w = body->ready.load(std::memory_order_acquire)) return w;
    std::lock_guard<std::mutex> lock(body->mutex);
    if (!body->worker) {
        const Config& cfg = s.instance->config;
        WorkerOptions o;
        o.model_path = cfg.auto_mode ? cfg.seated_model : cfg.model;
        o.auto_mode = cfg.auto_mode;
        o.standing_model_path = cfg.standing_model;
        o.adaptation_path = cfg.adaptation;
        o.live_port = cfg.live_view ? static_cast<unsigned short>(cfg.live_view_port) : 0;
        o.live_app = s.instance->app_name;
        o.estimator = cfg.estimator;
        if (cfg.deterministic) o.wait_for_input_s = 2.0;
        body->worker = std::make_unique<EstimatorWorker>(s.buffer, std::move(o));
        body->ready.store(body->worker.get(), std::memory_order_release);
    }
    return body->worker.get();
}

}  // namespace

void create_session_body(SessionState& s) { s.body_tracking = std::make_unique<SessionBody>(); }

void destroy_session_body(SessionState& s) {
    // Trackers are children of the session: they die with it. Picked under the registry's lock,
    // not by for_each: another thread may be destroying a tracker of another session meanwhile, and
    // for_each would read that tracker's session as it is freed.
    for (BodyTracker* t : g_trackers.erase_if([&](const BodyTracker* t) { return t->session == &s; })) delete t;
    s.body_tracking.reset();
}

void fill_system_properties(XrBaseOutStructure* out) {
    if (out->type == XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB)
        reinterpret_cast<XrSystemBodyTrackingPropertiesFB*>(out)->supportsBodyTracking = XR_TRUE;
    else if (out->type == XR_TYPE_SYSTEM_PROPERTIES_BODY_TRACKING_FULL_BODY_META)
        reinterpret_cast<XrSystemPropertiesBodyTrackingFullBodyMETA*>(out)->supportsFullBodyTracking = XR_TRUE;
    else if (out->type == XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_HTC)
        reinterpret_cast<XrSystemBodyTrackingPropertiesHTC*>(out)->supportsBodyTracking = XR_TRUE;
}

uint64_t create_tracker(SessionState& s, TrackerApi api, JointSet set) {
    EstimatorWorker* w = ensure_worker(s);
    if (!w) return 0;
    auto t = std::make_unique<BodyTracker>();
    t->id = (g_next_serial.fetch_add(1) << 4) | tag_of(api);
    t->api = api;
    t->set = set;
    t->session = &s;
    t->worker = w;
    if (!g_trackers.insert(t->id, t.get())) {
        IB_ERROR("body tracking: too many live body trackers (64)");
        return 0;
    }
    return t.release()->id;
}

BodyTracker* find_tracker(uint64_t id, TrackerApi api) {
    if ((id & 0xFu) != tag_of(api)) return nullptr;
    return g_trackers.find(id);
}

bool destroy_tracker(uint64_t id, TrackerApi api) {
    if (!find_tracker(id, api)) return false;
    BodyTracker* t = g_trackers.erase(id);
    delete t;
    return t != nullptr;
}

const JointMap& tracker_map(const BodyTracker& t) { return t.worker->rig().map(t.set); }

bool layer_serves(const SessionState& s, const char* extension) { return s.instance->layer_serves(extension); }

namespace {
uint64_t generation_bit(uint32_t generation) { return generation >= 1 && generation <= 64 ? uint64_t(1) << (generation - 1) : 0; }
}  // namespace

void note_generation_returned(const BodyTracker& tracker, uint32_t generation) {
    if (SessionBody* body = tracker.session->body_tracking.get())
        body->htc_generations_returned.fetch_or(generation_bit(generation), std::memory_order_relaxed);
}

bool generation_returned(const BodyTracker& tracker, uint32_t generation) {
    const SessionBody* body = tracker.session->body_tracking.get();
    const uint64_t bit = generation_bit(generation);
    return body && bit && (body->htc_generations_returned.load(std::memory_order_relaxed) & bit);
}

}  // namespace intentbody::layer
