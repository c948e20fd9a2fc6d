// XR_FB_body_tracking and XR_META_body_tracking_full_body served by the layer: create / destroy /
// locate / skeleton, the system-properties structs, and strict validation (the codes the spec
// names). Every entry point: verify handle and arguments with early returns, then do the work;
// nothing is written outside the app's arrays.
#include <cstring>

#include "layer/api.h"
#include "xr/body_tracking_ext.h"
#include "layer/body_placement.h"
#include "layer/body_trackers.h"
#include "layer/entry_point.h"
#include "layer/instance.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {
constexpr const char* kMeta = XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME;
}  // namespace

XrResult XRAPI_CALL layer_xrCreateBodyTrackerFB(XrSession session, const XrBodyTrackerCreateInfoFB* info,
                                                XrBodyTrackerFB* out_tracker) {
    return guarded("xrCreateBodyTrackerFB", [&]() -> XrResult {
        SessionState* s = find_session(session);
        if (!s) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "unknown session");
        if (!info || info->type != XR_TYPE_BODY_TRACKER_CREATE_INFO_FB)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "createInfo is null or its type is not XR_TYPE_BODY_TRACKER_CREATE_INFO_FB");
        if (!out_tracker) return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "bodyTracker is null");
        JointSet set;
        if (info->bodyJointSet == XR_BODY_JOINT_SET_DEFAULT_FB) {
            set = JointSet::kFB;
        } else if (info->bodyJointSet == XR_BODY_JOINT_SET_FULL_BODY_META) {
            if (!layer_serves(*s, kMeta))
                return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "XR_BODY_JOINT_SET_FULL_BODY_META needs XR_META_body_tracking_full_body enabled");
            set = JointSet::kMetaFullBody;
        } else {
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "bodyJointSet is not a valid XrBodyJointSetFB");
        }
        const uint64_t id = create_tracker(*s, TrackerApi::kFB, set);
        if (!id) return XR_ERROR_LIMIT_REACHED;
        *out_tracker = as_handle<XrBodyTrackerFB>(id);
        IB_INFO("body tracker created (%s, %d joints)", joint_set_name(set), joint_count(set));
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrDestroyBodyTrackerFB(XrBodyTrackerFB tracker) {
    return guarded("xrDestroyBodyTrackerFB", [&]() -> XrResult {
        if (!destroy_tracker(handle_id(tracker), TrackerApi::kFB))
            return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or already destroyed");
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrLocateBodyJointsFB(XrBodyTrackerFB handle, const XrBodyJointsLocateInfoFB* info,
                                               XrBodyJointLocationsFB* locations) {
    return guarded("xrLocateBodyJointsFB", [&]() -> XrResult {
        const BodyTracker* t = find_tracker(handle_id(handle), TrackerApi::kFB);
        if (!t) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or destroyed");
        if (!info || info->type != XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "locateInfo is null or its type is not XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB");
        if (!locations || locations->type != XR_TYPE_BODY_JOINT_LOCATIONS_FB)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "locations is null or its type is not XR_TYPE_BODY_JOINT_LOCATIONS_FB");
        const uint32_t n = uint32_t(joint_count(t->set));
        if (locations->jointCount != n || !locations->jointLocations)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "jointCount does not match the tracker's joint set, or jointLocations is null");
        if (info->baseSpace == XR_NULL_HANDLE)
            return IB_FAIL(XR_ERROR_HANDLE_INVALID, "baseSpace is XR_NULL_HANDLE");
        if (info->time <= 0) return IB_FAIL(XR_ERROR_TIME_INVALID, "time is not a valid XrTime");
        LocatedBody body;
        const XrResult r = locate_body(*t, info->baseSpace, info->time, &body);
        if (XR_FAILED(r)) return r;
        const XrSpaceLocationFlags flags =
            body.active ? XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT : 0;
        for (uint32_t j = 0; j < n; ++j) {
            locations->jointLocations[j].locationFlags = flags;
            locations->jointLocations[j].pose = body.poses[j];
        }
        locations->isActive = body.active ? XR_TRUE : XR_FALSE;
        locations->confidence = body.confidence;
        locations->skeletonChangedCount = body.generation;
        locations->time = body.time;
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrGetBodySkeletonFB(XrBodyTrackerFB handle, XrBodySkeletonFB* skeleton) {
    return guarded("xrGetBodySkeletonFB", [&]() -> XrResult {
        const BodyTracker* t = find_tracker(handle_id(handle), TrackerApi::kFB);
        if (!t) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or destroyed");
        if (!skeleton || skeleton->type != XR_TYPE_BODY_SKELETON_FB)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "skeleton is null or its type is not XR_TYPE_BODY_SKELETON_FB");
        const uint32_t n = uint32_t(joint_count(t->set));
        if (skeleton->jointCount != n || !skeleton->joints)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "jointCount does not match the tracker's joint set, or joints is null");
        std::array<XrPosef, kMaxSetJoints> poses;
        const XrResult r = skeleton_poses(*t, XR_NULL_HANDLE, 0, poses.data());
        if (XR_FAILED(r)) return r;
        const JointMap& map = tracker_map(*t);
        for (uint32_t j = 0; j < n; ++j) {
            skeleton->joints[j].joint = int32_t(j);
            skeleton->joints[j].parentJoint = map.parent(int(j)) < 0 ? XR_BODY_JOINT_NONE_FB : map.parent(int(j));
            skeleton->joints[j].pose = poses[j];
        }
        return XR_SUCCESS;
    });
}

}  // namespace intentbody::layer
