// Sessions, their state machine and events, the frame loop, reference spaces, space location and
// views.
#include <cmath>
#include <cstdio>
#include <thread>

#include "mock_api.h"
#include "mock_pose.h"

namespace mock {
namespace {

constexpr float kHalfIpd = 0.032f;
// LOCAL's origin in the world (= STAGE): at eye height, as on a seated headset.
const Eigen::Vector3d kLocalOrigin(0.0, 1.2, 0.0);

Session* session_of(XrSession h) { return get<Session>(h, Tag::Session); }

bool known_reference_space(const Session& s, XrReferenceSpaceType t) {
    return t == XR_REFERENCE_SPACE_TYPE_VIEW || t == XR_REFERENCE_SPACE_TYPE_LOCAL ||
           (t == XR_REFERENCE_SPACE_TYPE_STAGE && s.instance->config.has_stage);
}

// World pose of a space at `time`; false when it cannot be located.
bool space_in_world(const Session& s, const Space& sp, XrTime time, Eigen::Isometry3d* out) {
    if (sp.kind == SpaceKind::Reference) {
        Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
        if (sp.ref == XR_REFERENCE_SPACE_TYPE_LOCAL) base.translation() = kLocalOrigin;
        if (sp.ref == XR_REFERENCE_SPACE_TYPE_VIEW) {
            const auto smp = world_sample(s, time);
            if (!(smp.flags & intentbody::kHeadValid)) return false;
            base = to_iso(smp.head);
        }
        *out = base * to_iso(sp.offset);
        return true;
    }
    XrPosef src;
    if (!action_pose_in_world(s, *sp.action, sp.subaction, time, &src)) return false;
    *out = to_iso(src) * to_iso(sp.offset);
    return true;
}

}  // namespace

intentbody::TrackingSample world_sample(const Session& s, XrTime time) {
    const double t = s.first_display_time ? double(time - s.first_display_time) * 1e-9 : 0.0;
    intentbody::TrackingSample smp = s.instance->script.at(t);
    if (fault_active(*s.instance, FaultKind::kHeadLost)) smp.flags &= ~uint32_t(intentbody::kHeadValid);
    return smp;
}

void destroy_session_objects(Session& s) {
    for (Space* sp : s.spaces) {
        unregister_object(sp);
        delete sp;
    }
    s.spaces.clear();
    graphics_unbind_session(s);
    if (s.instance) s.instance->session = nullptr;
    unregister_object(&s);
    delete &s;
}

XrResult XRAPI_CALL mock_xrCreateSession(XrInstance instance, const XrSessionCreateInfo* info, XrSession* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!info || !out || info->type != XR_TYPE_SESSION_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (info->systemId != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (!inst->system_got) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "xrGetSystem was not called");
    if (inst->session) return reject(__func__, XR_ERROR_LIMIT_REACHED, "one session at a time");
    auto s = std::make_unique<Session>();
    s->instance = inst;
    bool bound = false;
    const XrResult g = graphics_bind_session(*s, info, &bound);
    if (XR_FAILED(g)) return g;
    if (!bound) {
        if (!inst->has(XR_MND_HEADLESS_EXTENSION_NAME))
            return reject(__func__, XR_ERROR_GRAPHICS_DEVICE_INVALID, "no graphics binding and XR_MND_headless not enabled");
        s->headless = true;
    }
    s->frame_period_ns = static_cast<int64_t>(std::llround(1e9 / inst->config.rate_hz));
    Session* raw = s.release();
    register_object(raw);
    inst->session = raw;
    push_event_state(*raw, XR_SESSION_STATE_IDLE);
    push_event_state(*raw, XR_SESSION_STATE_READY);
    *out = reinterpret_cast<XrSession>(raw);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroySession(XrSession session) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    // Drop queued events of this session: the handle becomes invalid.
    auto& ev = s->instance->events;
    for (auto it = ev.begin(); it != ev.end();) {
        auto* e = reinterpret_cast<const XrEventDataSessionStateChanged*>(it->data());
        if (e->type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED && e->session == session) it = ev.erase(it);
        else ++it;
    }
    destroy_session_objects(*s);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrBeginSession(XrSession session, const XrSessionBeginInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_SESSION_BEGIN_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (s->running) return reject(__func__, XR_ERROR_SESSION_RUNNING, "already begun");
    if (s->state != XR_SESSION_STATE_READY) return reject(__func__, XR_ERROR_SESSION_NOT_READY, "state is not READY");
    if (!s->headless && info->primaryViewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
        return reject(__func__, XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "only PRIMARY_STEREO");
    s->running = true;
    s->wall_origin_ns = now_ns();
    // Unpaced runs use a virtual clock, so the same app gives the same times run after run.
    static XrTime virtual_clock = 1'000'000'000'000;  // 1000 s
    if (s->instance->config.paced) {
        s->next_display_time = s->wall_origin_ns + s->frame_period_ns;
    } else {
        s->next_display_time = virtual_clock;
        virtual_clock += 1'000'000'000'000;  // a later session starts later
    }
    push_event_state(*s, XR_SESSION_STATE_SYNCHRONIZED);
    push_event_state(*s, XR_SESSION_STATE_VISIBLE);
    push_event_state(*s, XR_SESSION_STATE_FOCUSED);
    return XR_SUCCESS;
}

static void request_exit(Session& s) {
    if (s.exit_requested) return;
    s.exit_requested = true;
    if (s.state == XR_SESSION_STATE_FOCUSED) push_event_state(s, XR_SESSION_STATE_VISIBLE);
    if (s.state == XR_SESSION_STATE_VISIBLE) push_event_state(s, XR_SESSION_STATE_SYNCHRONIZED);
    push_event_state(s, XR_SESSION_STATE_STOPPING);
}

XrResult XRAPI_CALL mock_xrEndSession(XrSession session) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!s->running) return reject(__func__, XR_ERROR_SESSION_NOT_RUNNING, "not begun");
    if (s->state != XR_SESSION_STATE_STOPPING) return reject(__func__, XR_ERROR_SESSION_NOT_STOPPING, "state is not STOPPING");
    s->running = false;
    s->frame_waited = s->frame_begun = false;
    push_event_state(*s, XR_SESSION_STATE_IDLE);
    if (s->exit_requested) push_event_state(*s, XR_SESSION_STATE_EXITING);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrRequestExitSession(XrSession session) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!s->running) return reject(__func__, XR_ERROR_SESSION_NOT_RUNNING, "not begun");
    request_exit(*s);
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- frame loop
XrResult XRAPI_CALL mock_xrWaitFrame(XrSession session, const XrFrameWaitInfo* info, XrFrameState* state) {
    int64_t sleep_until = 0;
    {
        std::lock_guard<std::recursive_mutex> lock(big_lock());
        Session* s = session_of(session);
        if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
        if (info && info->type != XR_TYPE_FRAME_WAIT_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "frameWaitInfo type");
        if (!state || state->type != XR_TYPE_FRAME_STATE) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "frameState");
        if (!s->running) return reject(__func__, XR_ERROR_SESSION_NOT_RUNNING, "not begun");
        Instance& inst = *s->instance;
        ++inst.frames;
        log_fault_changes(inst);
        const XrTime paced_display = s->next_display_time;
        XrTime display = paced_display;
        s->next_display_time += s->frame_period_ns;
        if (fault_active(inst, FaultKind::kTimeFrozen) && s->last_predicted) display = s->last_predicted;
        if (fault_active(inst, FaultKind::kTimeBack)) display -= 1'000'000'000;
        if (fault_active(inst, FaultKind::kSessionLoss) && !s->lost) {
            push_event_state(*s, XR_SESSION_STATE_LOSS_PENDING);
            s->lost = true;  // this call succeeds; every later one on the session is refused
        }
        if (!s->first_display_time) {
            s->first_display_time = display;
            trace("first_display_time " + std::to_string(display));
        }
        s->last_predicted = display;
        s->frame_waited = true;
        ++s->frames_waited;
        state->predictedDisplayTime = s->instance->config.display_time ? display : 0;
        state->predictedDisplayPeriod = s->frame_period_ns;
        state->shouldRender = (s->state == XR_SESSION_STATE_VISIBLE || s->state == XR_SESSION_STATE_FOCUSED) ? XR_TRUE : XR_FALSE;
        const long exit_after = s->instance->config.exit_after_frames;
        if (exit_after > 0 && long(s->frames_waited) >= exit_after) request_exit(*s);
        if (s->instance->config.paced) sleep_until = paced_display - s->frame_period_ns;  // wake one period before display
    }
    if (sleep_until) {
        const int64_t wait = sleep_until - now_ns();
        if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrBeginFrame(XrSession session, const XrFrameBeginInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (info && info->type != XR_TYPE_FRAME_BEGIN_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "frameBeginInfo type");
    if (!s->running) return reject(__func__, XR_ERROR_SESSION_NOT_RUNNING, "not begun");
    if (!s->frame_waited) return reject(__func__, XR_ERROR_CALL_ORDER_INVALID, "no xrWaitFrame before xrBeginFrame");
    s->frame_waited = false;
    ++s->frames_begun;
    if (s->frame_begun) return XR_FRAME_DISCARDED;  // the previous begun frame is dropped
    s->frame_begun = true;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEndFrame(XrSession session, const XrFrameEndInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_FRAME_END_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "frameEndInfo");
    if (!s->running) return reject(__func__, XR_ERROR_SESSION_NOT_RUNNING, "not begun");
    if (!s->frame_begun) return reject(__func__, XR_ERROR_CALL_ORDER_INVALID, "no xrBeginFrame before xrEndFrame");
    if (info->displayTime <= 0) return reject(__func__, XR_ERROR_TIME_INVALID, "displayTime <= 0");
    if (info->environmentBlendMode != XR_ENVIRONMENT_BLEND_MODE_OPAQUE)
        return reject(__func__, XR_ERROR_ENVIRONMENT_BLEND_MODE_UNSUPPORTED, "only OPAQUE");
    if (info->layerCount > 16) return reject(__func__, XR_ERROR_LAYER_LIMIT_EXCEEDED, "more than 16 layers");
    if (info->layerCount && !info->layers) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "layers is null");
    const XrResult g = graphics_check_end_frame(*s, info);
    if (XR_FAILED(g)) return g;
    s->frame_begun = false;
    ++s->frames_ended;
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- spaces
XrResult XRAPI_CALL mock_xrEnumerateReferenceSpaces(XrSession session, uint32_t capacity, uint32_t* count,
                                                   XrReferenceSpaceType* spaces) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    std::vector<XrReferenceSpaceType> v = {XR_REFERENCE_SPACE_TYPE_VIEW, XR_REFERENCE_SPACE_TYPE_LOCAL};
    if (s->instance->config.has_stage) v.push_back(XR_REFERENCE_SPACE_TYPE_STAGE);
    *count = static_cast<uint32_t>(v.size());
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < v.size()) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    for (size_t i = 0; i < v.size(); ++i) spaces[i] = v[i];
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrCreateReferenceSpace(XrSession session, const XrReferenceSpaceCreateInfo* info, XrSpace* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || !out || info->type != XR_TYPE_REFERENCE_SPACE_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (!known_reference_space(*s, info->referenceSpaceType))
        return reject(__func__, XR_ERROR_REFERENCE_SPACE_UNSUPPORTED, "type " + std::to_string(info->referenceSpaceType));
    if (!pose_finite_unit(info->poseInReferenceSpace))
        return reject(__func__, XR_ERROR_POSE_INVALID, "poseInReferenceSpace not finite/unit");
    auto* sp = new Space;
    sp->session = s;
    sp->ref = info->referenceSpaceType;
    sp->offset = info->poseInReferenceSpace;
    register_object(sp);
    s->spaces.insert(sp);
    *out = reinterpret_cast<XrSpace>(sp);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetReferenceSpaceBoundsRect(XrSession session, XrReferenceSpaceType type, XrExtent2Df* bounds) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!bounds) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "bounds is null");
    if (!known_reference_space(*s, type)) return reject(__func__, XR_ERROR_REFERENCE_SPACE_UNSUPPORTED, "type");
    if (type != XR_REFERENCE_SPACE_TYPE_STAGE) {
        *bounds = {0, 0};
        return XR_SPACE_BOUNDS_UNAVAILABLE;
    }
    *bounds = {3.0f, 3.0f};
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroySpace(XrSpace space) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Space* sp = get<Space>(space, Tag::Space);
    if (!sp) return reject(__func__, XR_ERROR_HANDLE_INVALID, "space");
    sp->session->spaces.erase(sp);
    unregister_object(sp);
    delete sp;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrLocateSpace(XrSpace space, XrSpace base, XrTime time, XrSpaceLocation* loc) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Space* sp = get<Space>(space, Tag::Space);
    Space* bs = get<Space>(base, Tag::Space);
    if (!sp || !bs) return reject(__func__, XR_ERROR_HANDLE_INVALID, sp ? "baseSpace" : "space");
    if (sp->session != bs->session) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "spaces of different sessions");
    if (time <= 0) return reject(__func__, XR_ERROR_TIME_INVALID, "time <= 0");
    if (!loc || loc->type != XR_TYPE_SPACE_LOCATION) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "location");
    if (fault_active(*sp->session->instance, FaultKind::kLocateFails)) return XR_ERROR_RUNTIME_FAILURE;  // not logged: every call
    if (loc->next) {
        auto* v = static_cast<XrBaseOutStructure*>(loc->next);
        if (v->type != XR_TYPE_SPACE_VELOCITY || v->next)
            return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "unknown structure in the next chain");
        reinterpret_cast<XrSpaceVelocity*>(v)->velocityFlags = 0;
    }
    Eigen::Isometry3d a, b;
    if (!space_in_world(*sp->session, *sp, time, &a) || !space_in_world(*sp->session, *bs, time, &b)) {
        loc->locationFlags = 0;
        loc->pose = {{0, 0, 0, 1}, {0, 0, 0}};
        return XR_SUCCESS;
    }
    loc->pose = to_pose(b.inverse() * a);
    if (sp->kind == SpaceKind::Action) {
        const XrPosef w = to_pose(a);
        const std::string* sub = path_string(*sp->session->instance, sp->subaction);
        char line[512];
        std::snprintf(line, sizeof line, "locate %s %s %lld %.6f %.6f %.6f %.7f %.7f %.7f %.7f", sp->action->name.c_str(),
                      sub ? sub->c_str() : "-", (long long)time, w.position.x, w.position.y, w.position.z,
                      w.orientation.x, w.orientation.y, w.orientation.z, w.orientation.w);
        trace(line);
    }
    const Instance& inst = *sp->session->instance;
    loc->locationFlags = XR_SPACE_LOCATION_ORIENTATION_VALID_BIT | XR_SPACE_LOCATION_POSITION_VALID_BIT |
                         XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT | XR_SPACE_LOCATION_POSITION_TRACKED_BIT;
    // The faults leave the pose as located: a runtime's pose without its flags is not to be used.
    if (fault_active(inst, FaultKind::kFlagsPositionOnly))
        loc->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_POSITION_TRACKED_BIT;
    if (fault_active(inst, FaultKind::kFlagsWithoutTracked))
        loc->locationFlags = XR_SPACE_LOCATION_ORIENTATION_VALID_BIT | XR_SPACE_LOCATION_POSITION_VALID_BIT;
    if (fault_active(inst, FaultKind::kLocateUntracked)) loc->locationFlags = 0;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrLocateViews(XrSession session, const XrViewLocateInfo* info, XrViewState* state, uint32_t capacity,
                                      uint32_t* count, XrView* views) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_VIEW_LOCATE_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "viewLocateInfo");
    if (!state || state->type != XR_TYPE_VIEW_STATE) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "viewState");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    if (info->viewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
        return reject(__func__, XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "only PRIMARY_STEREO");
    if (info->displayTime <= 0) return reject(__func__, XR_ERROR_TIME_INVALID, "displayTime <= 0");
    Space* base = get<Space>(info->space, Tag::Space);
    if (!base) return reject(__func__, XR_ERROR_HANDLE_INVALID, "space");
    *count = 2;
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < 2) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity < 2");
    Eigen::Isometry3d b;
    const auto smp = world_sample(*s, info->displayTime);
    const bool ok = (smp.flags & intentbody::kHeadValid) && space_in_world(*s, *base, info->displayTime, &b);
    state->viewStateFlags = ok ? (XR_VIEW_STATE_ORIENTATION_VALID_BIT | XR_VIEW_STATE_POSITION_VALID_BIT |
                                  XR_VIEW_STATE_ORIENTATION_TRACKED_BIT | XR_VIEW_STATE_POSITION_TRACKED_BIT)
                               : 0;
    for (int i = 0; i < 2; ++i) {
        if (views[i].type != XR_TYPE_VIEW) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "views[i].type");
        Eigen::Isometry3d eye = Eigen::Isometry3d::Identity();
        eye.translation().x() = i == 0 ? -kHalfIpd : kHalfIpd;
        views[i].pose = ok ? to_pose(b.inverse() * to_iso(smp.head) * eye) : XrPosef{{0, 0, 0, 1}, {0, 0, 0}};
        views[i].fov = {-0.785f, 0.785f, 0.785f, -0.785f};
    }
    return XR_SUCCESS;
}

}  // namespace mock
