// Session creation/destruction and the per-frame sampling of head and hands.
#include "layer/session.h"

#include <openxr/openxr_reflection.h>

#include <cmath>
#include <string>
#include <vector>

#include "layer/api.h"
#include "layer/actions.h"
#include "layer/body_trackers.h"
#include "layer/entry_point.h"
#include "layer/instance.h"
#include "layer/recorder.h"

namespace intentbody::layer {

bool usable_pose(const XrPosef& p) {
    const float v[7] = {p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
                        p.orientation.w};
    for (float x : v)
        if (!std::isfinite(x)) return false;
    const float n2 = v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6];
    return n2 > 0.25f && n2 < 2.25f;
}

const char* result_name(XrResult r) {
    switch (r) {
#define INTENTBODY_RESULT_CASE(name, value) \
    case name: return #name;
        XR_LIST_ENUM_XrResult(INTENTBODY_RESULT_CASE)
#undef INTENTBODY_RESULT_CASE
        default: return "an unknown XrResult";
    }
}

void note_call_result(std::atomic<XrResult>& failing, LogLimiter& site, const char* call, XrResult r, const char* meanwhile) {
    const XrResult now = XR_FAILED(r) ? r : XR_SUCCESS;
    if (failing.load(std::memory_order_relaxed) == now) return;
    const XrResult before = failing.exchange(now, std::memory_order_relaxed);
    if (before == now) return;  // another thread said it
    if (XR_FAILED(now)) IB_LOG_LIMITED(site, LogLevel::Warn, "%s: the runtime returns %s; %s", call, result_name(now), meanwhile);
    else IB_LOG_LIMITED(site, LogLevel::Info, "%s succeeds again (it returned %s)", call, result_name(before));
}

namespace {

constexpr XrPosef kIdentity{{0, 0, 0, 1}, {0, 0, 0}};

XrSpace create_reference_space(InstanceState& inst, XrSession session, XrReferenceSpaceType type) {
    XrReferenceSpaceCreateInfo ci{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
    ci.referenceSpaceType = type;
    ci.poseInReferenceSpace = kIdentity;
    XrSpace space = XR_NULL_HANDLE;
    if (XR_FAILED(inst.next.xrCreateReferenceSpace(session, &ci, &space))) return XR_NULL_HANDLE;
    return space;
}

XrReferenceSpaceType choose_base_space(InstanceState& inst, XrSession session) {
    uint32_t n = 0;
    if (XR_FAILED(inst.next.xrEnumerateReferenceSpaces(session, 0, &n, nullptr))) return XR_REFERENCE_SPACE_TYPE_LOCAL;
    std::vector<XrReferenceSpaceType> types(n);
    if (XR_FAILED(inst.next.xrEnumerateReferenceSpaces(session, n, &n, types.data()))) return XR_REFERENCE_SPACE_TYPE_LOCAL;
    for (auto t : types)
        if (t == XR_REFERENCE_SPACE_TYPE_STAGE) return t;
    return XR_REFERENCE_SPACE_TYPE_LOCAL;
}

std::string recording_path(const std::string& path, int session_number) {
    if (session_number <= 1) return path;
    const auto dot = path.rfind('.');
    const auto slash = path.find_last_of("/\\");
    std::string suffix(1, '-');
    suffix += std::to_string(session_number);  // (not "-" + ...: a GCC 12 -Wrestrict false positive)
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
    return path.substr(0, dot) + suffix + path.substr(dot);
}

bool usable(const XrSpaceLocation& loc) {
    constexpr XrSpaceLocationFlags need = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
    return (loc.locationFlags & need) == need && usable_pose(loc.pose);
}

// Writes the located pose into `out` when usable; otherwise leaves the last good pose there.
// `loc_out` receives the runtime's answer (flags 0 when the call failed), `out_result` its result.
bool locate(InstanceState& inst, XrSpace space, XrSpace base, XrTime time, Pose* out, XrSpaceLocation* loc_out = nullptr,
            XrResult* out_result = nullptr) {
    if (space == XR_NULL_HANDLE) return false;
    XrSpaceLocation own{XR_TYPE_SPACE_LOCATION};
    XrSpaceLocation& loc = loc_out ? *loc_out : own;
    const XrResult r = inst.next.xrLocateSpace(space, base, time, &loc);
    if (out_result) *out_result = r;
    if (XR_FAILED(r)) loc.locationFlags = 0;
    if (XR_FAILED(r) || !usable(loc)) return false;
    const XrPosef& p = loc.pose;
    out->position = Eigen::Vector3f(p.position.x, p.position.y, p.position.z);
    out->orientation = Eigen::Quaternionf(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z).normalized();
    return true;
}

// The head decides whether there is a body: a change of its tracking is logged, with the
// runtime's reason, once each way (a runtime that flaps is quiet after a few). Under `sampling`.
void note_head(SessionState& s, bool tracked, XrResult r, XrSpaceLocationFlags flags) {
    static LogLimiter head_log(8);
    if (tracked != s.head_lost) return;
    s.head_lost = !tracked;
    if (tracked)
        IB_LOG_LIMITED(head_log, LogLevel::Info, "head tracked again (VIEW location flags 0x%x): bodies are active again",
                       unsigned(flags));
    else if (XR_FAILED(r))
        IB_LOG_LIMITED(head_log, LogLevel::Warn, "head not tracked: xrLocateSpace of VIEW returns %s; bodies are inactive until it is tracked again",
                       result_name(r));
    else
        IB_LOG_LIMITED(head_log, LogLevel::Warn,
                       "head not tracked: the runtime flags VIEW 0x%x (the layer needs ORIENTATION_VALID and POSITION_VALID "
                       "and a finite pose); bodies are inactive until it is tracked again",
                       unsigned(flags));
}

}  // namespace

XrResult XRAPI_CALL layer_xrCreateSession(XrInstance instance, const XrSessionCreateInfo* info, XrSession* out_session) {
    return guarded("xrCreateSession", [&]() -> XrResult {
        InstanceState* inst = find_instance(instance);
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        const XrResult res = inst->next.xrCreateSession(instance, info, out_session);
        if (XR_SUCCEEDED(res)) {
            try {
                create_session_state(*inst, *out_session);
            } catch (const std::exception& e) {
                IB_ERROR("session set-up failed (%s); the layer passes this session through", e.what());
            }
        }
        return res;
    });
}

XrResult XRAPI_CALL layer_xrDestroySession(XrSession session) {
    return guarded("xrDestroySession", [&]() -> XrResult {
        SessionState* s = find_session(session);
        if (!s) {  // no layer state (set-up failed): pass straight through
            InstanceState* any = first_instance();
            return any ? any->next.xrDestroySession(session) : XR_ERROR_HANDLE_INVALID;
        }
        InstanceState& inst = *s->instance;
        destroy_session_state(inst, session, true);
        return inst.next.xrDestroySession(session);
    });
}


SessionState::SessionState() = default;
SessionState::~SessionState() = default;

void create_session_state(InstanceState& inst, XrSession session) {
    auto s = std::make_unique<SessionState>();
    s->handle = session;
    s->instance = &inst;
    s->base_type = choose_base_space(inst, session);
    s->base_space = create_reference_space(inst, session, s->base_type);
    s->view_space = create_reference_space(inst, session, XR_REFERENCE_SPACE_TYPE_VIEW);
    if (!s->base_space || !s->view_space) IB_ERROR("could not create the layer's reference spaces; head is not tracked");
    ensure_layer_actions(inst);
    const int number = ++inst.sessions_created;
    if (!inst.config.record.empty()) {
        const std::string path = recording_path(inst.config.record, number);
        auto rec = std::make_unique<Recorder>(s->buffer);
        std::string err;
        const std::vector<std::string> comments = {
            "source=intentbody-layer", "app=" + inst.app_name,
            std::string("space=") + (s->base_type == XR_REFERENCE_SPACE_TYPE_STAGE ? "STAGE" : "LOCAL")};
        if (rec->start(path, comments, &err)) {
            IB_INFO("recording head and hands to %s", rec->path().c_str());
            s->recorder = std::move(rec);
        } else {
            IB_ERROR("recording disabled: %s", err.c_str());
        }
    }
    SessionState* raw = s.get();
    if (!inst.sessions.insert(session, raw)) {
        IB_ERROR("too many live sessions; the layer passes this one through");
        if (s->recorder) s->recorder->stop();
        for (XrSpace sp : {s->view_space, s->base_space})  // what the layer made for it
            if (sp != XR_NULL_HANDLE) inst.next.xrDestroySpace(sp);
        return;
    }
    s.release();
    note_session_without_frame_clock(+1);
    create_session_body(*raw);
    IB_INFO("session started: base space %s", raw->base_type == XR_REFERENCE_SPACE_TYPE_STAGE ? "STAGE" : "LOCAL");
}

void destroy_session_state(InstanceState& inst, XrSession session, bool destroy_spaces) {
    SessionState* s = inst.sessions.erase(session);
    if (!s) return;
    if (!s->frame_clock.load()) note_session_without_frame_clock(-1);
    destroy_session_body(*s);
    if (s->recorder) s->recorder->stop();
    if (destroy_spaces) {
        for (XrSpace sp : {s->left_space.load(), s->right_space.load(), s->view_space, s->base_space})
            if (sp != XR_NULL_HANDLE) inst.next.xrDestroySpace(sp);
    }
    delete s;
}

void sample_tracking(SessionState& s, XrTime time) {
    if (time <= 0 || s.base_space == XR_NULL_HANDLE) return;
    // One producer at a time: apps may call xrSyncActions and xrWaitFrame from different threads.
    // last_sample_time and last_good are only touched while holding the flag.
    if (s.sampling.exchange(true, std::memory_order_acquire)) return;
    if (s.clock_restart.load(std::memory_order_relaxed) && s.clock_restart.exchange(false, std::memory_order_relaxed))
        s.last_sample_time = 0;  // the display time went back (frame.cpp): this is the new clock's first sample
    if (time <= s.last_sample_time) {  // already sampled, or older than a sample another thread took
        s.sampling.store(false, std::memory_order_release);
        return;
    }
    InstanceState& inst = *s.instance;
    TrackingSample out = s.last_good;
    out.t = static_cast<double>(time) * 1e-9;
    out.flags = 0;
    XrSpaceLocation head{XR_TYPE_SPACE_LOCATION};
    XrResult head_result = XR_SUCCESS;
    if (locate(inst, s.view_space, s.base_space, time, &out.head, &head, &head_result)) out.flags |= kHeadValid;
    if (s.view_space != XR_NULL_HANDLE) note_head(s, out.flags & kHeadValid, head_result, head.locationFlags);
    if (locate(inst, s.left_space.load(std::memory_order_acquire), s.base_space, time, &out.left)) out.flags |= kLeftValid;
    if (locate(inst, s.right_space.load(std::memory_order_acquire), s.base_space, time, &out.right)) out.flags |= kRightValid;
    s.last_good = out;
    s.last_sample_time = time;
    s.buffer.push(out);
    s.sampling.store(false, std::memory_order_release);
}

}  // namespace intentbody::layer
