// The body-tracking side of an OpenXR client, shared by intentbody-demo and the body-tracking
// tests (tests/layer, through tests/support/xr_app.h): whether the loader offers an instance extension, the extensions'
// functions looked up through the loader, and the structures of one xrLocateBodyJointsFB call.
// Header-only so the tests need no library of the demo's.
#pragma once
#include <openxr/openxr.h>

#include <cstring>
#include <vector>

#include "xr/body_tracking_ext.h"

namespace body_client {

// Is `name` among the instance extensions the loader offers (runtime and enabled layers)?
inline bool instance_extension_offered(const char* name) {
    uint32_t n = 0;
    if (XR_FAILED(xrEnumerateInstanceExtensionProperties(nullptr, 0, &n, nullptr))) return false;
    std::vector<XrExtensionProperties> props(n, XrExtensionProperties{XR_TYPE_EXTENSION_PROPERTIES});
    if (XR_FAILED(xrEnumerateInstanceExtensionProperties(nullptr, n, &n, props.data()))) return false;
    for (const auto& p : props)
        if (std::strcmp(p.extensionName, name) == 0) return true;
    return false;
}

// The functions of XR_FB_body_tracking (also serving the META full-body set) and of
// XR_HTC_body_tracking, looked up through the loader.
struct BodyTrackingFns {
    PFN_xrCreateBodyTrackerFB create_fb = nullptr;
    PFN_xrDestroyBodyTrackerFB destroy_fb = nullptr;
    PFN_xrLocateBodyJointsFB locate_fb = nullptr;
    PFN_xrGetBodySkeletonFB skeleton_fb = nullptr;
    PFN_xrCreateBodyTrackerHTC create_htc = nullptr;
    PFN_xrDestroyBodyTrackerHTC destroy_htc = nullptr;
    PFN_xrLocateBodyJointsHTC locate_htc = nullptr;
    PFN_xrGetBodySkeletonHTC skeleton_htc = nullptr;

    // The first failure (XR_ERROR_FUNCTION_UNSUPPORTED when the extension is not enabled).
    XrResult load_fb(XrInstance instance) {
        XrResult r = get(instance, "xrCreateBodyTrackerFB", &create_fb);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrDestroyBodyTrackerFB", &destroy_fb);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrLocateBodyJointsFB", &locate_fb);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrGetBodySkeletonFB", &skeleton_fb);
        return r;
    }
    XrResult load_htc(XrInstance instance) {
        XrResult r = get(instance, "xrCreateBodyTrackerHTC", &create_htc);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrDestroyBodyTrackerHTC", &destroy_htc);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrLocateBodyJointsHTC", &locate_htc);
        if (XR_SUCCEEDED(r)) r = get(instance, "xrGetBodySkeletonHTC", &skeleton_htc);
        return r;
    }

    template <typename PFN>
    static XrResult get(XrInstance instance, const char* name, PFN* out) {
        return xrGetInstanceProcAddr(instance, name, reinterpret_cast<PFN_xrVoidFunction*>(out));
    }
};

// One xrLocateBodyJointsFB call: the locate info and the output with its own joint array.
// Copies and moves keep `out.jointLocations` pointing at their own `joints`.
struct FBJoints {
    XrBodyJointsLocateInfoFB info{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
    std::vector<XrBodyJointLocationFB> joints;
    XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};

    explicit FBJoints(uint32_t count = 0, XrSpace space = XR_NULL_HANDLE, XrTime time = 0) : joints(count) {
        info.baseSpace = space;
        info.time = time;
        repoint();
    }
    FBJoints(const FBJoints& o) : info(o.info), joints(o.joints), out(o.out) { repoint(); }
    FBJoints& operator=(const FBJoints& o) {
        info = o.info;
        joints = o.joints;
        out = o.out;
        repoint();
        return *this;
    }
    XrResult locate(PFN_xrLocateBodyJointsFB fn, XrBodyTrackerFB tracker) { return fn(tracker, &info, &out); }

private:
    void repoint() {
        out.jointCount = uint32_t(joints.size());
        out.jointLocations = joints.data();
    }
};

}  // namespace body_client
