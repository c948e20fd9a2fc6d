#include "layer/body_placement.h"

#include <cmath>

#include "layer/instance.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;

Vector3f to_eigen(const XrVector3f& v) { return Vector3f(v.x, v.y, v.z); }
Quaternionf to_eigen(const XrQuaternionf& q) { return Quaternionf(q.w, q.x, q.y, q.z); }
XrPosef to_xr(const Vector3f& p, const Quaternionf& q) {
    XrPosef out;
    out.position = {p.x(), p.y(), p.z()};
    out.orientation = {q.x(), q.y(), q.z(), q.w()};
    return out;
}

struct Rigid {
    Quaternionf q = Quaternionf::Identity();
    Vector3f p = Vector3f::Zero();
    XrPosef apply(const Vector3f& x, const Quaternionf& r) const { return to_xr(q * x + p, (q * r).normalized()); }
};

}  // namespace

XrResult locate_body(const BodyTracker& tracker, XrSpace app_space, XrTime time, LocatedBody* out) {
    SessionState& s = *tracker.session;
    InstanceState& inst = *s.instance;
    const double t = double(time) * 1e-9;
    AvatarPose pose;
    tracker.worker->locate(t, &pose);
    const BodyRig& rig = tracker.worker->rig();
    const JointMap& map = rig.map(tracker.set);
    out->count = map.size();
    out->generation = rig.generation;
    out->time = time;

    // The layer's base space in the app's space at the requested time.
    Rigid base_in_app;
    bool placed = false;
    if (s.base_space != XR_NULL_HANDLE) {
        XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
        const XrResult r = inst.next.xrLocateSpace(s.base_space, app_space, time, &loc);
        if (XR_FAILED(r)) return r;
        constexpr XrSpaceLocationFlags need = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
        // A runtime may flag a NaN / inf / zero-quaternion pose valid: that body is not placed
        // (else NaN joints would reach the app flagged valid).
        placed = (loc.locationFlags & need) == need && usable_pose(loc.pose);
        if (placed) {
            base_in_app.p = to_eigen(loc.pose.position);
            base_in_app.q = to_eigen(loc.pose.orientation).normalized();
        }
    }
    out->active = pose.active && placed;
    out->confidence = out->active ? pose.confidence : 0.f;
    if (out->active && pose.time != t) out->time = XrTime(std::llround(pose.time * 1e9));

    std::array<Vector3f, kMaxSetJoints> p;
    std::array<Quaternionf, kMaxSetJoints> q;
    if (pose.frame_time > 0.0) {
        map.apply(pose.p.data(), pose.q.data(), p.data(), q.data());
    } else {  // no estimate yet: the rest pose at the base origin (the flags say it is not valid)
        for (int j = 0; j < map.size(); ++j) {
            p[j] = map.rest_positions()[j];
            q[j] = map.rest_orientations()[j];
        }
    }
    for (int j = 0; j < map.size(); ++j) out->poses[j] = base_in_app.apply(p[j], q[j]);
    return XR_SUCCESS;
}

XrResult skeleton_poses(const BodyTracker& tracker, XrSpace app_space, uint32_t generation, XrPosef* out) {
    const BodyRig* asked = generation ? tracker.worker->rig(generation) : nullptr;
    const BodyRig& rig = asked ? *asked : tracker.worker->rig();
    const JointMap& map = rig.map(tracker.set);
    Rigid place;
    if (app_space != XR_NULL_HANDLE) {
        // T-pose standing where the body is now: at its root (floor under the hips, their heading).
        SessionState& s = *tracker.session;
        const XrTime time = s.predicted_time.load(std::memory_order_relaxed);
        if (time > 0) {
            LocatedBody now;
            const XrResult r = locate_body(tracker, app_space, time, &now);
            if (XR_FAILED(r)) return r;
            const int root = tracker.set == JointSet::kHTC ? 0 : XR_BODY_JOINT_ROOT_FB;
            const XrPosef& rp = now.poses[root];
            place.p = to_eigen(rp.position);
            place.q = to_eigen(rp.orientation).normalized();
            if (tracker.set == JointSet::kHTC) {  // HTC's root is the pelvis: drop it to the floor
                const Vector3f fwd = place.q * Vector3f(0.f, 0.f, -1.f);
                place.q = Quaternionf(Eigen::AngleAxisf(std::atan2(-fwd.x(), -fwd.z()), Vector3f::UnitY()));
                place.p -= Vector3f(0.f, map.rest_positions()[0].y(), 0.f);
            }
        }
    }
    for (int j = 0; j < map.size(); ++j) out[j] = place.apply(map.rest_positions()[j], map.rest_orientations()[j]);
    return XR_SUCCESS;
}

}  // namespace intentbody::layer
