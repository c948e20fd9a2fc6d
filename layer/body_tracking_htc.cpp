// XR_HTC_body_tracking served by the layer: 26 joints, the same body as the FB endpoints. The
// skeleton is reported in the app's base space (standing where the body is) and only for a
// skeletonGenerationId this session has handed out, as the spec requires.
#include "layer/api.h"
#include "xr/body_tracking_ext.h"
#include "layer/body_placement.h"
#include "layer/body_trackers.h"
#include "layer/entry_point.h"
#include "layer/instance.h"
#include "layer/session.h"

namespace intentbody::layer {
XrResult XRAPI_CALL layer_xrCreateBodyTrackerHTC(XrSession session, const XrBodyTrackerCreateInfoHTC* info,
                                                 XrBodyTrackerHTC* out_tracker) {
    return guarded("xrCreateBodyTrackerHTC", [&]() -> XrResult {
        SessionState* s = find_session(session);
        if (!s) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "unknown session");
        if (!info || info->type != XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "createInfo is null or its type is not XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC");
        if (!out_tracker) return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "bodyTracker is null");
        if (info->bodyJointSet != XR_BODY_JOINT_SET_FULL_HTC)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "bodyJointSet is not XR_BODY_JOINT_SET_FULL_HTC");
        const uint64_t id = create_tracker(*s, TrackerApi::kHTC, JointSet::kHTC);
        if (!id) return XR_ERROR_LIMIT_REACHED;
        *out_tracker = as_handle<XrBodyTrackerHTC>(id);
        IB_INFO("body tracker created (%s, %d joints)", joint_set_name(JointSet::kHTC), joint_count(JointSet::kHTC));
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrDestroyBodyTrackerHTC(XrBodyTrackerHTC tracker) {
    return guarded("xrDestroyBodyTrackerHTC", [&]() -> XrResult {
        if (!destroy_tracker(handle_id(tracker), TrackerApi::kHTC))
            return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or already destroyed");
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrLocateBodyJointsHTC(XrBodyTrackerHTC handle, const XrBodyJointsLocateInfoHTC* info,
                                                XrBodyJointLocationsHTC* locations) {
    return guarded("xrLocateBodyJointsHTC", [&]() -> XrResult {
        BodyTracker* t = find_tracker(handle_id(handle), TrackerApi::kHTC);
        if (!t) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or destroyed");
        if (!info || info->type != XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "locateInfo is null or its type is not XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC");
        if (!locations || locations->type != XR_TYPE_BODY_JOINT_LOCATIONS_HTC)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "locations is null or its type is not XR_TYPE_BODY_JOINT_LOCATIONS_HTC");
        if (locations->jointLocationCount != XR_BODY_JOINT_COUNT_HTC || !locations->jointLocations)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "jointLocationCount is not XR_BODY_JOINT_COUNT_HTC (26), or jointLocations is null");
        if (info->baseSpace == XR_NULL_HANDLE)
            return IB_FAIL(XR_ERROR_HANDLE_INVALID, "baseSpace is XR_NULL_HANDLE");
        if (info->time <= 0) return IB_FAIL(XR_ERROR_TIME_INVALID, "time is not a valid XrTime");
        LocatedBody body;
        const XrResult r = locate_body(*t, info->baseSpace, info->time, &body);
        if (XR_FAILED(r)) return r;
        const XrSpaceLocationFlags flags =
            body.active ? XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT : 0;
        for (uint32_t j = 0; j < XR_BODY_JOINT_COUNT_HTC; ++j) {
            locations->jointLocations[j].locationFlags = flags;
            locations->jointLocations[j].pose = body.poses[j];
        }
        locations->combinedLocationFlags = flags;
        locations->confidenceLevel = !body.active              ? XR_BODY_JOINT_CONFIDENCE_NONE_HTC
                                     : body.confidence >= 0.75f ? XR_BODY_JOINT_CONFIDENCE_HIGH_HTC
                                                                : XR_BODY_JOINT_CONFIDENCE_LOW_HTC;
        locations->skeletonGenerationId = body.generation;
        note_generation_returned(*t, body.generation);
        return XR_SUCCESS;
    });
}

XrResult XRAPI_CALL layer_xrGetBodySkeletonHTC(XrBodyTrackerHTC handle, XrSpace base_space, uint32_t generation,
                                               XrBodySkeletonHTC* skeleton) {
    return guarded("xrGetBodySkeletonHTC", [&]() -> XrResult {
        const BodyTracker* t = find_tracker(handle_id(handle), TrackerApi::kHTC);
        if (!t) return IB_FAIL(XR_ERROR_HANDLE_INVALID, "bodyTracker is null or destroyed");
        if (base_space == XR_NULL_HANDLE)
            return IB_FAIL(XR_ERROR_HANDLE_INVALID, "baseSpace is XR_NULL_HANDLE");
        if (!skeleton || skeleton->type != XR_TYPE_BODY_SKELETON_HTC)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "skeleton is null or its type is not XR_TYPE_BODY_SKELETON_HTC");
        if (skeleton->jointCount != XR_BODY_JOINT_COUNT_HTC || !skeleton->joints)
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "jointCount is not XR_BODY_JOINT_COUNT_HTC (26), or joints is null");
        if (!generation_returned(*t, generation))
            return IB_FAIL(XR_ERROR_VALIDATION_FAILURE, "skeletonGenerationId was not returned by xrLocateBodyJointsHTC in this session");
        std::array<XrPosef, kMaxSetJoints> poses;
        const XrResult r = skeleton_poses(*t, base_space, generation, poses.data());
        if (XR_FAILED(r)) return r;
        for (uint32_t j = 0; j < XR_BODY_JOINT_COUNT_HTC; ++j) skeleton->joints[j].pose = poses[j];
        return XR_SUCCESS;
    });
}

}  // namespace intentbody::layer
