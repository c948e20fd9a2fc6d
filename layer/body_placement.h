// The placement of a tracker's avatar in the app's spaces: its joints at a time (xrLocateBodyJoints*)
// and its T-pose skeleton (xrGetBodySkeleton*).
#pragma once
#include <openxr/openxr.h>

#include <array>

#include "layer/body_trackers.h"
#include "layer/joint_map.h"

namespace intentbody::layer {

// The avatar's joints of one tracker at `time`, in `app_space`. Returns an XrResult for the
// space lookup (errors the app must see: XR_ERROR_HANDLE_INVALID, XR_ERROR_TIME_INVALID, ...);
// *out_active false when there is no usable body (no frame yet, model missing, head lost, the
// spaces not locatable). Per-frame: no allocation, no lock.
struct LocatedBody {
    bool active = false;
    float confidence = 0.f;
    XrTime time = 0;
    uint32_t generation = 1;
    int count = 0;
    std::array<XrPosef, kMaxSetJoints> poses;
};
XrResult locate_body(const BodyTracker& tracker, XrSpace app_space, XrTime time, LocatedBody* out);

// The tracker's T-pose skeleton joint poses: in the body frame (app_space == XR_NULL_HANDLE), or
// placed at the body's current root in `app_space` (HTC); of skeleton `generation`, 0 = the current
// one (HTC asks for the generation it was given). `out` holds the set's joint count.
XrResult skeleton_poses(const BodyTracker& tracker, XrSpace app_space, uint32_t generation, XrPosef* out);

}  // namespace intentbody::layer
