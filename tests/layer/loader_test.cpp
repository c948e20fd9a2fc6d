// Body tracking through the real loader, the layer (implicit) and the mock runtime: the app's
// flow for each extension, every validation error, sessions in sequence, several trackers, two
// locating threads, the runtime with/without the extension, missing/corrupt models, and the core
// validation layer stacked below ours reporting nothing.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <Eigen/Geometry>

#include "estimator/skeleton.h"
#include "estimator/tracking.h"
#include "support/layer_in_process.h"
#include "support/loader_fixture.h"
#include "xr/loader_interfaces.h"

using namespace bt_test;

namespace {

const char* kFB = XR_FB_BODY_TRACKING_EXTENSION_NAME;
const char* kMeta = XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME;
const char* kHTC = XR_HTC_BODY_TRACKING_EXTENSION_NAME;

using FBLocate = body_client::FBJoints;

bool all_flags(const FBLocate& l, XrSpaceLocationFlags want) {
    for (const auto& j : l.joints)
        if (j.locationFlags != want) return false;
    return true;
}

constexpr XrSpaceLocationFlags kValid = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;

XrBodyTrackerFB create_fb(BodyFns& f, XrApp& app, XrBodyJointSetFB set = XR_BODY_JOINT_SET_DEFAULT_FB) {
    XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    ci.bodyJointSet = set;
    XrBodyTrackerFB t = XR_NULL_HANDLE;
    EXPECT_EQ(f.create_fb(app.session, &ci, &t), XR_SUCCESS);
    return t;
}

// Runs frames until the tracker reports an active body (or gives up); returns the active locate.
bool run_until_active(XrApp& app, BodyFns& f, XrBodyTrackerFB t, uint32_t n, FBLocate* out, int max_frames = 300) {
    bool active = false;
    app.run_frames(max_frames, [&](XrTime time) {
        if (active) return;
        FBLocate l(n, app.stage, time);
        if (f.locate_fb(t, &l.info, &l.out) == XR_SUCCESS && l.out.isActive) {
            active = true;
            *out = l;
        }
    });
    return active;
}

// xrGetSystemProperties with `chain` (extension structs) linked in; the chain must come back as it was.
XrResult get_system_properties(const XrApp& app, void* chain) {
    XrSystemProperties sp{XR_TYPE_SYSTEM_PROPERTIES};
    sp.next = chain;
    const XrResult r = xrGetSystemProperties(app.instance, app.system, &sp);
    EXPECT_EQ(sp.next, chain) << "the next chain was not relinked";
    return r;
}

// The skeleton of an FB tracker, as many joints as `sk` has.
XrResult get_skeleton_fb(BodyFns& f, XrBodyTrackerFB t, std::vector<XrBodySkeletonJointFB>& sk) {
    XrBodySkeletonFB skel{XR_TYPE_BODY_SKELETON_FB};
    skel.jointCount = uint32_t(sk.size());
    skel.joints = sk.data();
    return f.skeleton_fb(t, &skel);
}

class BodyTrackingLoader : public LoaderTest {};

}  // namespace

TEST_F(BodyTrackingLoader, LayerAdvertisesTheExtensions) {
    apply_env({}, "advertise");
    for (const char* e : {kFB, kMeta, kHTC}) EXPECT_TRUE(body_client::instance_extension_offered(e)) << e;
    // Asked with its own layer name, the layer lists them too.
    uint32_t n = 0;
    ASSERT_EQ(xrEnumerateInstanceExtensionProperties("XR_APILAYER_INTENTBODY_full_body", 0, &n, nullptr), XR_SUCCESS);
    EXPECT_EQ(n, 3u);
}

TEST_F(BodyTrackingLoader, FBFlowEnumerateCreateLocateSkeletonDestroy) {
    ASSERT_TRUE(start("fb-flow", {kFB}, false));
    XrSystemBodyTrackingPropertiesFB bt{XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB};
    ASSERT_EQ(get_system_properties(app, &bt), XR_SUCCESS);
    EXPECT_EQ(bt.supportsBodyTracking, XR_TRUE);
    ASSERT_TRUE(app.create_session());
    XrBodyTrackerFB t = create_fb(f, app);

    // Before the estimator produced anything (no frame has run yet): inactive, no joint flagged.
    FBLocate first(XR_BODY_JOINT_COUNT_FB, app.stage, 1000);
    ASSERT_EQ(f.locate_fb(t, &first.info, &first.out), XR_SUCCESS);
    EXPECT_EQ(first.out.isActive, XR_FALSE);
    EXPECT_TRUE(all_flags(first, 0));

    FBLocate first_active(XR_BODY_JOINT_COUNT_FB, app.stage, 0);
    ASSERT_TRUE(run_until_active(app, f, t, XR_BODY_JOINT_COUNT_FB, &first_active));
    // Some frames later, with the input stopped and the worker idle, locate at the last frame time
    // in STAGE and in LOCAL: two estimator frames bracket it, so it is the requested time.
    ASSERT_TRUE(app.run_frames(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, app.last_time);
    ASSERT_EQ(f.locate_fb(t, &l.info, &l.out), XR_SUCCESS);
    EXPECT_EQ(l.out.isActive, XR_TRUE);
    EXPECT_TRUE(all_flags(l, kValid));
    EXPECT_EQ(l.out.time, l.info.time);
    EXPECT_GT(l.out.confidence, 0.f);
    EXPECT_LE(l.out.confidence, 1.f);
    EXPECT_GE(l.out.skeletonChangedCount, 1u);
    for (const auto& j : l.joints) {
        EXPECT_TRUE(std::isfinite(j.pose.position.x) && std::isfinite(j.pose.position.y));
        const auto& q = j.pose.orientation;
        EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.f, 1e-3f);
    }
    EXPECT_NEAR(l.joints[XR_BODY_JOINT_ROOT_FB].pose.position.y, 0.f, 1e-4f);  // STAGE floor

    // The same body in LOCAL differs by the STAGE->LOCAL transform only: head-to-hips distance agrees.
    FBLocate in_local(XR_BODY_JOINT_COUNT_FB, app.local, l.info.time);
    ASSERT_EQ(f.locate_fb(t, &in_local.info, &in_local.out), XR_SUCCESS);
    auto dist = [](const XrBodyJointLocationFB& a, const XrBodyJointLocationFB& b) {
        const float dx = a.pose.position.x - b.pose.position.x, dy = a.pose.position.y - b.pose.position.y,
                    dz = a.pose.position.z - b.pose.position.z;
        return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    EXPECT_NEAR(dist(l.joints[XR_BODY_JOINT_HEAD_FB], l.joints[XR_BODY_JOINT_HIPS_FB]),
                dist(in_local.joints[XR_BODY_JOINT_HEAD_FB], in_local.joints[XR_BODY_JOINT_HIPS_FB]), 1e-4f);
    // And every joint is where that transform puts it (the runtime's STAGE pose in LOCAL applied
    // to the STAGE joints): a distance alone would not see a base offset added with the wrong sign.
    XrSpaceLocation stage_in_local{XR_TYPE_SPACE_LOCATION};
    ASSERT_EQ(xrLocateSpace(app.stage, app.local, l.info.time, &stage_in_local), XR_SUCCESS);
    const Eigen::Quaternionf sq(stage_in_local.pose.orientation.w, stage_in_local.pose.orientation.x,
                                stage_in_local.pose.orientation.y, stage_in_local.pose.orientation.z);
    const Eigen::Vector3f sp(stage_in_local.pose.position.x, stage_in_local.pose.position.y, stage_in_local.pose.position.z);
    ASSERT_GT(sp.norm(), 0.1f);  // the mock's LOCAL is not STAGE (its origin is at eye height)
    for (int j = 0; j < XR_BODY_JOINT_COUNT_FB; ++j) {
        const auto& a = l.joints[size_t(j)].pose;
        const auto& b = in_local.joints[size_t(j)].pose;
        const Eigen::Vector3f want = sq * Eigen::Vector3f(a.position.x, a.position.y, a.position.z) + sp;
        EXPECT_LT((Eigen::Vector3f(b.position.x, b.position.y, b.position.z) - want).norm(), 1e-4f) << "joint " << j;
        const Eigen::Quaternionf qa(a.orientation.w, a.orientation.x, a.orientation.y, a.orientation.z);
        const Eigen::Quaternionf qb(b.orientation.w, b.orientation.x, b.orientation.y, b.orientation.z);
        EXPECT_LT(qb.angularDistance(sq * qa), 1e-3f) << "joint " << j;
    }

    std::vector<XrBodySkeletonJointFB> sk(XR_BODY_JOINT_COUNT_FB);
    ASSERT_EQ(get_skeleton_fb(f, t, sk), XR_SUCCESS);
    EXPECT_EQ(sk[0].parentJoint, XR_BODY_JOINT_NONE_FB);
    for (int j = 0; j < XR_BODY_JOINT_COUNT_FB; ++j) EXPECT_EQ(sk[j].joint, j);
    EXPECT_EQ(sk[XR_BODY_JOINT_HEAD_FB].parentJoint, XR_BODY_JOINT_NECK_FB);
    EXPECT_GT(sk[XR_BODY_JOINT_HEAD_FB].pose.position.y, 1.3f);  // a standing T-pose

    ASSERT_EQ(f.destroy_fb(t), XR_SUCCESS);
    EXPECT_EQ(f.locate_fb(t, &l.info, &l.out), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(f.destroy_fb(t), XR_ERROR_HANDLE_INVALID);
}

TEST_F(BodyTrackingLoader, StandingDirectHeadAndWristsAgreeWithTheTracking) {
    // standing-direct: the located HEAD and wrist joints are where the headset and the controllers
    // say (minus the tracker mounts of estimator/skeleton.h, scaled to the user), whatever the
    // (random) model estimates.
    env.layer_config = layer_config(random_model_file(), "\"mode\": \"standing-direct\", \"user_height_m\": 1.75");
    ASSERT_TRUE(start("direct-fit", {kFB}));
    ASSERT_TRUE(app.attach_grip_actions());
    const XrSpace grips[2] = {app.create_grip_space(0), app.create_grip_space(1)};
    ASSERT_NE(grips[0], XR_NULL_HANDLE);
    XrBodyTrackerFB t = create_fb(f, app);
    FBLocate first(XR_BODY_JOINT_COUNT_FB, app.stage, 0);
    ASSERT_TRUE(run_until_active(app, f, t, XR_BODY_JOINT_COUNT_FB, &first));
    auto pose_of = [](const XrPosef& p) {
        intentbody::Pose out;
        out.position = Eigen::Vector3f(p.position.x, p.position.y, p.position.z);
        out.orientation = Eigen::Quaternionf(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
        return out;
    };
    auto at = [](const XrBodyJointLocationFB& j) {
        return Eigen::Vector3f(j.pose.position.x, j.pose.position.y, j.pose.position.z);
    };
    int checked = 0, wrists_on = 0, wrists_checked = 0;
    for (int round = 0; round < 10; ++round) {
        ASSERT_TRUE(app.run_frames(9, [&](XrTime) { xrSyncActions(app.session, &app.sync_info); }));
        std::this_thread::sleep_for(std::chrono::milliseconds(60));  // the worker catches up
        // Far in the past: the older of the two published frames, exactly as estimated, at its own time.
        FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, app.last_time - 500'000'000);
        ASSERT_EQ(f.locate_fb(t, &l.info, &l.out), XR_SUCCESS);
        ASSERT_EQ(l.out.isActive, XR_TRUE);
        XrSpaceLocation head{XR_TYPE_SPACE_LOCATION};
        ASSERT_EQ(xrLocateSpace(app.view, app.stage, l.out.time, &head), XR_SUCCESS);
        const Eigen::Vector3f head_goal = pose_of(head.pose).position -
                                          pose_of(head.pose).orientation * intentbody::hmd_offset();
        EXPECT_LT((at(l.joints[XR_BODY_JOINT_HEAD_FB]) - head_goal).norm(), 0.01f) << "round " << round;
        ++checked;
        const int wrist_joint[2] = {XR_BODY_JOINT_LEFT_HAND_WRIST_FB, XR_BODY_JOINT_RIGHT_HAND_WRIST_FB};
        const int shoulder_joint[2] = {XR_BODY_JOINT_LEFT_ARM_UPPER_FB, XR_BODY_JOINT_RIGHT_ARM_UPPER_FB};
        for (int h = 0; h < 2; ++h) {
            XrSpaceLocation g{XR_TYPE_SPACE_LOCATION};
            ASSERT_EQ(xrLocateSpace(grips[h], app.stage, l.out.time, &g), XR_SUCCESS);
            const intentbody::Pose grip = pose_of(g.pose);
            const Eigen::Vector3f goal =
                grip.position - intentbody::wrist_from_grip(grip.orientation, h == 0) * intentbody::grip_offset(h == 0);
            // Reachable from the shoulder (arm ~0.55 m): the wrist must be on it.
            if ((goal - at(l.joints[shoulder_joint[h]])).norm() > 0.45f) continue;
            ++wrists_checked;
            wrists_on += (at(l.joints[wrist_joint[h]]) - goal).norm() < 0.015f;
        }
    }
    EXPECT_EQ(checked, 10);
    EXPECT_GT(wrists_checked, 5);
    EXPECT_EQ(wrists_on, wrists_checked);
    ASSERT_EQ(f.destroy_fb(t), XR_SUCCESS);
}

TEST_F(BodyTrackingLoader, MetaFullBodyHasLegs) {
    ASSERT_TRUE(start("meta-flow", {kFB, kMeta}, false));
    XrSystemPropertiesBodyTrackingFullBodyMETA meta{XR_TYPE_SYSTEM_PROPERTIES_BODY_TRACKING_FULL_BODY_META};
    XrSystemBodyTrackingPropertiesFB fb{XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB};
    fb.next = &meta;
    ASSERT_EQ(get_system_properties(app, &fb), XR_SUCCESS);
    EXPECT_EQ(meta.supportsFullBodyTracking, XR_TRUE);
    EXPECT_EQ(fb.supportsBodyTracking, XR_TRUE);
    EXPECT_EQ(fb.next, &meta);
    ASSERT_TRUE(app.create_session());
    XrBodyTrackerFB t = create_fb(f, app, XR_BODY_JOINT_SET_FULL_BODY_META);
    FBLocate l(XR_FULL_BODY_JOINT_COUNT_META, app.stage, 0);
    ASSERT_TRUE(run_until_active(app, f, t, XR_FULL_BODY_JOINT_COUNT_META, &l));
    EXPECT_TRUE(all_flags(l, kValid));
    // 70 joints is the FB count: the full-body tracker wants 84.
    FBLocate wrong(XR_BODY_JOINT_COUNT_FB, app.stage, l.info.time);
    EXPECT_EQ(f.locate_fb(t, &wrong.info, &wrong.out), XR_ERROR_VALIDATION_FAILURE);
    std::vector<XrBodySkeletonJointFB> sk(XR_FULL_BODY_JOINT_COUNT_META);
    ASSERT_EQ(get_skeleton_fb(f, t, sk), XR_SUCCESS);
    EXPECT_EQ(sk[XR_FULL_BODY_JOINT_LEFT_UPPER_LEG_META].parentJoint, XR_FULL_BODY_JOINT_HIPS_META);
    EXPECT_LT(sk[XR_FULL_BODY_JOINT_LEFT_FOOT_ANKLE_META].pose.position.y, 0.2f);
    EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
}

TEST_F(BodyTrackingLoader, HTCFlowAndSkeletonGenerations) {
    ASSERT_TRUE(start("htc-flow", {kHTC}, false));
    XrSystemBodyTrackingPropertiesHTC props{XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_HTC};
    ASSERT_EQ(get_system_properties(app, &props), XR_SUCCESS);
    EXPECT_EQ(props.supportsBodyTracking, XR_TRUE);
    ASSERT_TRUE(app.create_session());
    PFN_xrCreateBodyTrackerFB fb_create = nullptr;
    EXPECT_EQ(BodyFns::get(app.instance, "xrCreateBodyTrackerFB", &fb_create), XR_ERROR_FUNCTION_UNSUPPORTED);  // FB not enabled

    XrBodyTrackerCreateInfoHTC ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    ci.bodyJointSet = XR_BODY_JOINT_SET_FULL_HTC;
    XrBodyTrackerHTC t = XR_NULL_HANDLE;
    ASSERT_EQ(f.create_htc(app.session, &ci, &t), XR_SUCCESS);
    std::vector<XrBodyJointLocationHTC> joints(XR_BODY_JOINT_COUNT_HTC);
    XrBodyJointsLocateInfoHTC li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
    XrBodyJointLocationsHTC out{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
    out.jointLocationCount = XR_BODY_JOINT_COUNT_HTC;
    out.jointLocations = joints.data();
    bool active = false;
    app.run_frames(300, [&](XrTime time) {
        if (active) return;
        li.baseSpace = app.stage;
        li.time = time;
        active = f.locate_htc(t, &li, &out) == XR_SUCCESS && out.combinedLocationFlags == kValid;
    });
    ASSERT_TRUE(active);
    EXPECT_NE(out.confidenceLevel, XR_BODY_JOINT_CONFIDENCE_NONE_HTC);
    for (const auto& j : joints) EXPECT_EQ(j.locationFlags, kValid);
    std::vector<XrBodySkeletonJointHTC> sk(XR_BODY_JOINT_COUNT_HTC);
    XrBodySkeletonHTC skel{XR_TYPE_BODY_SKELETON_HTC};
    skel.jointCount = XR_BODY_JOINT_COUNT_HTC;
    skel.joints = sk.data();
    EXPECT_EQ(f.skeleton_htc(t, app.stage, out.skeletonGenerationId, &skel), XR_SUCCESS);
    EXPECT_GT(sk[XR_BODY_JOINT_HEAD_HTC].pose.position.y, 1.3f);
    EXPECT_NEAR(sk[XR_BODY_JOINT_LEFT_FEET_HTC].pose.position.y, 0.02f, 0.1f);  // stands on the STAGE floor
    EXPECT_EQ(f.skeleton_htc(t, app.stage, out.skeletonGenerationId + 7, &skel), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.skeleton_htc(t, app.stage, 0, &skel), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.skeleton_htc(t, XR_NULL_HANDLE, out.skeletonGenerationId, &skel), XR_ERROR_HANDLE_INVALID);
    out.jointLocationCount = 25;
    EXPECT_EQ(f.locate_htc(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    ci.bodyJointSet = XrBodyJointSetHTC(1);
    XrBodyTrackerHTC t2 = XR_NULL_HANDLE;
    EXPECT_EQ(f.create_htc(app.session, &ci, &t2), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.destroy_htc(t), XR_SUCCESS);
    EXPECT_EQ(f.destroy_htc(t), XR_ERROR_HANDLE_INVALID);
}

TEST_F(BodyTrackingLoader, ValidationErrorsAndNothingWrittenOutsideTheArrays) {
    ASSERT_TRUE(start("validation-errors", {kFB, kHTC}));
    XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    XrBodyTrackerFB t = XR_NULL_HANDLE;
    EXPECT_EQ(f.create_fb(app.session, nullptr, &t), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.create_fb(app.session, &ci, nullptr), XR_ERROR_VALIDATION_FAILURE);
    ci.type = XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB;
    EXPECT_EQ(f.create_fb(app.session, &ci, &t), XR_ERROR_VALIDATION_FAILURE);
    ci.type = XR_TYPE_BODY_TRACKER_CREATE_INFO_FB;
    ci.bodyJointSet = XrBodyJointSetFB(5);
    EXPECT_EQ(f.create_fb(app.session, &ci, &t), XR_ERROR_VALIDATION_FAILURE);
    ci.bodyJointSet = XR_BODY_JOINT_SET_FULL_BODY_META;  // META not enabled
    EXPECT_EQ(f.create_fb(app.session, &ci, &t), XR_ERROR_VALIDATION_FAILURE);
    ci.bodyJointSet = XR_BODY_JOINT_SET_DEFAULT_FB;
    EXPECT_EQ(f.create_fb(XR_NULL_HANDLE, &ci, &t), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(t, XR_NULL_HANDLE);  // nothing written on failure
    ASSERT_EQ(f.create_fb(app.session, &ci, &t), XR_SUCCESS);
    ASSERT_TRUE(app.run_frames(3));

    // A sentinel-filled array one larger than the set: the extra entry must stay untouched.
    std::vector<XrBodyJointLocationFB> joints(XR_BODY_JOINT_COUNT_FB + 1);
    for (auto& j : joints) j.locationFlags = 0xDEAD;
    XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
    li.baseSpace = app.stage;
    li.time = app.last_time;
    XrBodyJointLocationsFB out{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
    out.jointLocations = joints.data();
    out.jointCount = XR_BODY_JOINT_COUNT_FB + 1;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    out.jointCount = XR_BODY_JOINT_COUNT_FB - 1;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    for (auto& j : joints) EXPECT_EQ(j.locationFlags, 0xDEADu);
    out.jointCount = XR_BODY_JOINT_COUNT_FB;
    out.jointLocations = nullptr;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    out.jointLocations = joints.data();
    EXPECT_EQ(f.locate_fb(t, nullptr, &out), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.locate_fb(t, &li, nullptr), XR_ERROR_VALIDATION_FAILURE);
    li.type = XR_TYPE_BODY_TRACKER_CREATE_INFO_FB;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    li.type = XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB;
    out.type = XR_TYPE_BODY_SKELETON_FB;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_VALIDATION_FAILURE);
    out.type = XR_TYPE_BODY_JOINT_LOCATIONS_FB;
    li.baseSpace = XR_NULL_HANDLE;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_HANDLE_INVALID);
    li.baseSpace = app.stage;
    li.time = 0;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_TIME_INVALID);
    li.time = -5;
    EXPECT_EQ(f.locate_fb(t, &li, &out), XR_ERROR_TIME_INVALID);
    for (auto& j : joints) EXPECT_EQ(j.locationFlags, 0xDEADu);
    li.time = app.last_time;
    EXPECT_EQ(f.locate_fb(XR_NULL_HANDLE, &li, &out), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(f.locate_fb(reinterpret_cast<XrBodyTrackerFB>(0x1234560), &li, &out), XR_ERROR_HANDLE_INVALID);
    ASSERT_EQ(f.locate_fb(t, &li, &out), XR_SUCCESS);
    EXPECT_EQ(joints[XR_BODY_JOINT_COUNT_FB].locationFlags, 0xDEADu);  // only jointCount entries written

    // An HTC handle is not an FB handle.
    XrBodyTrackerCreateInfoHTC hci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    XrBodyTrackerHTC h = XR_NULL_HANDLE;
    ASSERT_EQ(f.create_htc(app.session, &hci, &h), XR_SUCCESS);
    EXPECT_EQ(f.locate_fb(reinterpret_cast<XrBodyTrackerFB>(h), &li, &out), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(f.destroy_fb(reinterpret_cast<XrBodyTrackerFB>(h)), XR_ERROR_HANDLE_INVALID);

    std::vector<XrBodySkeletonJointFB> sk(XR_BODY_JOINT_COUNT_FB);
    XrBodySkeletonFB skel{XR_TYPE_BODY_SKELETON_FB};
    skel.jointCount = 12;
    skel.joints = sk.data();
    EXPECT_EQ(f.skeleton_fb(t, &skel), XR_ERROR_VALIDATION_FAILURE);
    skel.jointCount = XR_BODY_JOINT_COUNT_FB;
    skel.joints = nullptr;
    EXPECT_EQ(f.skeleton_fb(t, &skel), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.skeleton_fb(t, nullptr), XR_ERROR_VALIDATION_FAILURE);
    EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
    EXPECT_EQ(f.skeleton_fb(t, &skel), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(f.destroy_fb(XR_NULL_HANDLE), XR_ERROR_HANDLE_INVALID);
    EXPECT_EQ(f.destroy_htc(h), XR_SUCCESS);
}

TEST_F(BodyTrackingLoader, FunctionsOfExtensionsNotEnabledAreUnsupported) {
    ASSERT_TRUE(start("not-enabled", {}, false));
    EXPECT_EQ(f.load_fb(app.instance), XR_ERROR_FUNCTION_UNSUPPORTED);
    EXPECT_EQ(f.load_htc(app.instance), XR_ERROR_FUNCTION_UNSUPPORTED);
}

TEST_F(BodyTrackingLoader, TwoSessionsOneAfterTheOther) {
    ASSERT_TRUE(start("two-sessions", {kFB}, false));
    for (int round = 0; round < 2; ++round) {
        ASSERT_TRUE(app.create_session()) << round;
        XrBodyTrackerFB t = create_fb(f, app);
        FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, 0);
        EXPECT_TRUE(run_until_active(app, f, t, XR_BODY_JOINT_COUNT_FB, &l)) << round;
        if (round == 0) {
            app.destroy_session();  // the tracker dies with its session
            EXPECT_EQ(f.destroy_fb(t), XR_ERROR_HANDLE_INVALID);
        } else {
            EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
        }
    }
}

TEST_F(BodyTrackingLoader, SeveralTrackersLocatedFromTwoThreads) {
    ASSERT_TRUE(start("threads", {kFB, kMeta, kHTC}));
    XrBodyTrackerFB a = create_fb(f, app), b = create_fb(f, app, XR_BODY_JOINT_SET_FULL_BODY_META);
    XrBodyTrackerCreateInfoHTC hci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    XrBodyTrackerHTC h = XR_NULL_HANDLE;
    ASSERT_EQ(f.create_htc(app.session, &hci, &h), XR_SUCCESS);
    std::atomic<XrTime> now{0};
    std::atomic<bool> stop{false};
    std::atomic<int> errors{0}, active{0};
    auto worker = [&](XrBodyTrackerFB t, uint32_t n) {
        while (!stop) {
            const XrTime time = now.load();
            if (!time) continue;
            FBLocate l(n, app.stage, time);
            if (f.locate_fb(t, &l.info, &l.out) != XR_SUCCESS) ++errors;
            else if (l.out.isActive) ++active;
        }
    };
    std::thread t1(worker, a, XR_BODY_JOINT_COUNT_FB), t2(worker, b, XR_FULL_BODY_JOINT_COUNT_META);
    int htc_ok = 0;
    app.run_frames(150, [&](XrTime time) {
        now = time;
        std::vector<XrBodyJointLocationHTC> joints(XR_BODY_JOINT_COUNT_HTC);
        XrBodyJointsLocateInfoHTC li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
        li.baseSpace = app.local;
        li.time = time;
        XrBodyJointLocationsHTC out{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
        out.jointLocationCount = XR_BODY_JOINT_COUNT_HTC;
        out.jointLocations = joints.data();
        if (f.locate_htc(h, &li, &out) == XR_SUCCESS) ++htc_ok;
    });
    stop = true;
    t1.join();
    t2.join();
    EXPECT_EQ(errors.load(), 0);
    EXPECT_GT(active.load(), 0);
    EXPECT_EQ(htc_ok, 150);
    EXPECT_EQ(f.destroy_fb(a), XR_SUCCESS);
    EXPECT_EQ(f.destroy_fb(b), XR_SUCCESS);
    EXPECT_EQ(f.destroy_htc(h), XR_SUCCESS);
}

TEST_F(BodyTrackingLoader, RuntimeWithTheExtensionIsPassedThroughByDefault) {
    // The mock advertises XR_FB_body_tracking (and fills its properties) but implements no function.
    env.mock_config = R"({"paced": false, "extensions": ["XR_FB_body_tracking"]})";
    {
        apply_env(env, "passthrough");
        XrApp passthrough;
        ASSERT_EQ(passthrough.create_instance({kFB}), XR_SUCCESS);
        EXPECT_EQ(f.load_fb(passthrough.instance), XR_ERROR_FUNCTION_UNSUPPORTED);  // the runtime's answer, not ours
        XrSystemBodyTrackingPropertiesFB bt{XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB};
        EXPECT_EQ(get_system_properties(passthrough, &bt), XR_SUCCESS);  // reached the runtime
        EXPECT_EQ(bt.supportsBodyTracking, XR_TRUE);
    }
    env.layer_config = layer_config(random_model_file(), "\"override_runtime_body_tracking\": true");
    ASSERT_TRUE(start("override", {kFB}));
    XrBodyTrackerFB t = create_fb(f, app);
    FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, 0);
    EXPECT_TRUE(run_until_active(app, f, t, XR_BODY_JOINT_COUNT_FB, &l));
}

TEST_F(BodyTrackingLoader, MissingOrCorruptModelLeavesTheBodyInactiveAndTheAppRunning) {
    const std::string corrupt = temp_dir("corrupt") + "/corrupt.safetensors";
    std::ofstream(corrupt) << "garbage, not a model";
    for (const std::string& model : {std::string("/nonexistent/model.safetensors"), corrupt}) {
        env.layer_config = layer_config(model);
        ASSERT_TRUE(start("no-model", {kFB}));
        XrBodyTrackerFB t = create_fb(f, app);
        int ok = 0, active = 0;
        ASSERT_TRUE(app.run_frames(60, [&](XrTime time) {
            FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, time);
            if (f.locate_fb(t, &l.info, &l.out) == XR_SUCCESS) ++ok;
            if (l.out.isActive || !all_flags(l, 0)) ++active;
        }));
        EXPECT_EQ(ok, 60) << model;
        EXPECT_EQ(active, 0) << model;
        EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
        app.destroy_instance();
    }
}

// A config without "model" drives the shipped model of its mode (issue 15, 4).
TEST_F(BodyTrackingLoader, ConfigWithoutAModelUsesTheModesShippedModel) {
    env.layer_config = layer_config("");
    ASSERT_TRUE(start("no-model-key", {kFB}));
    XrBodyTrackerFB t = create_fb(f, app);
    // The worker loads both shipped models (auto mode) off the app's thread while the app renders:
    // frames at about 90 Hz for up to 20 s, not a count of unpaced frames that a loaded machine
    // finishes before the models are in.
    int active = 0;
    ASSERT_TRUE(app.run_frames(1800, [&](XrTime time) {
        if (active >= 10) return;
        FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, time);
        if (f.locate_fb(t, &l.info, &l.out) == XR_SUCCESS && l.out.isActive) ++active;
        std::this_thread::sleep_for(std::chrono::milliseconds(11));
    }));
    EXPECT_GT(active, 0);
    EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
    app.destroy_instance();
}

TEST_F(BodyTrackingLoader, CoreValidationLayerReportsNoErrors) {
    if (!std::ifstream("/usr/share/openxr/1/api_layers/explicit.d/XrApiLayer_core_validation.x86_64-linux-gnu.json").good())
        GTEST_SKIP() << "openxr-layer-corevalidation is not installed";
    env.validation = true;
    // The 1.0.20 validation layer prints its findings to stdout: capture it.
    const std::string captured = temp_dir("core-validation") + "/stdout.txt";
    std::fflush(stdout);
    const int saved = ::dup(1);
    std::FILE* file = std::fopen(captured.c_str(), "w");
    ::dup2(::fileno(file), 1);
    bool active = false;
    // No ASSERT while stdout is redirected: the app's whole life (to destroy) is captured.
    if (start("core-validation", {kFB, kMeta})) {
        XrSystemBodyTrackingPropertiesFB bt{XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB};
        get_system_properties(app, &bt);
        XrBodyTrackerFB t = create_fb(f, app, XR_BODY_JOINT_SET_FULL_BODY_META);
        FBLocate l(XR_FULL_BODY_JOINT_COUNT_META, app.stage, 0);
        active = run_until_active(app, f, t, XR_FULL_BODY_JOINT_COUNT_META, &l);
        app.run_frames(30, [&](XrTime time) {
            FBLocate m(XR_FULL_BODY_JOINT_COUNT_META, app.local, time);
            f.locate_fb(t, &m.info, &m.out);
        });
        f.destroy_fb(t);
    }
    app.destroy_instance();
    std::fflush(stdout);
    ::dup2(saved, 1);
    ::close(saved);
    std::fclose(file);
    std::ifstream in(captured);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_TRUE(active);
    int errors = 0;
    for (size_t p = text.find("[VALID_ERROR"); p != std::string::npos; p = text.find("[VALID_ERROR", p + 1)) ++errors;
    EXPECT_EQ(errors, 0) << text.substr(0, 4000);
}


namespace {

// An app on its own clock (headless tools and recorders: times from XR_KHR_convert_timespec_time,
// not from xrWaitFrame) syncing its actions and locating its VIEW and grip spaces each frame;
// `wait_frames`: it also calls xrWaitFrame, which reports no display time (as headless Monado
// does). True when the layer serves an active body at the app's time.
bool clock_free_app_gets_a_body(XrApp& app, BodyFns& f, bool wait_frames) {
    if (!app.attach_grip_actions()) return false;
    const XrSpace grips[2] = {app.create_grip_space(0), app.create_grip_space(1)};
    XrBodyTrackerFB t = create_fb(f, app);
    XrTime now = 2'000'000'000;  // the app's clock
    bool active = false;
    for (int frame = 0; frame < 150 && !active; ++frame, now += 11'111'111) {
        if (wait_frames) {
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            XrFrameWaitInfo wi{XR_TYPE_FRAME_WAIT_INFO};
            EXPECT_EQ(xrWaitFrame(app.session, &wi, &fs), XR_SUCCESS);
            EXPECT_EQ(fs.predictedDisplayTime, 0);
        }
        EXPECT_EQ(xrSyncActions(app.session, &app.sync_info), XR_SUCCESS);
        for (XrSpace sp : {app.view, grips[0], grips[1]}) {
            XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
            EXPECT_EQ(xrLocateSpace(sp, app.stage, now, &loc), XR_SUCCESS);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the worker keeps up
        FBLocate l(XR_BODY_JOINT_COUNT_FB, app.stage, now);
        active = f.locate_fb(t, &l.info, &l.out) == XR_SUCCESS && l.out.isActive;
    }
    EXPECT_EQ(f.destroy_fb(t), XR_SUCCESS);
    return active;
}

}  // namespace

// Issue 15: with no frame clock the layer takes the time from the app's own xrLocateSpace calls.
TEST_F(BodyTrackingLoader, AppWithoutAFrameClockGetsABody) {
    ASSERT_TRUE(start("clock-free", {kFB}));
    EXPECT_TRUE(clock_free_app_gets_a_body(app, f, false));
}

TEST_F(BodyTrackingLoader, RuntimeWithoutDisplayTimesGetsABody) {
    env.mock_config = R"({"paced": false, "display_time": false})";
    ASSERT_TRUE(start("no-display-time", {kFB}));
    EXPECT_TRUE(clock_free_app_gets_a_body(app, f, true));
}

namespace {

long resident_kb() {
    std::ifstream f("/proc/self/statm");
    long size = 0, resident = 0;
    f >> size >> resident;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

int thread_count() {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) n += e.is_directory();
    return n;
}

}  // namespace

// Issue 17, churn: instance, session and tracker created and destroyed again and again in one
// process (each tracker starts an estimator worker that loads its model and runs): no thread is
// left behind and resident memory stays within 4 MB of what it was after the warm-up. Measured
// (2026-12-17, 950 cycles after the warm-up): +1.4 MB with the layer and its trackers, +1.4 MB
// with the layer and no tracker, +0.8 MB for the loader and the mock runtime without the layer.
// That growth is the Khronos loader's (1.0.20): LeakSanitizer finds 1.69 MB leaked in 11000
// allocations over 1000 cycles, every one allocated inside libopenxr_loader.so.1 during
// xrCreateInstance, none by the layer or the mock runtime. Under AddressSanitizer (its quarantine
// keeps freed memory resident) and ThreadSanitizer only the threads are checked.
TEST_F(BodyTrackingLoader, CreateAndDestroyChurnLeavesNoThreadsAndNoGrowth) {
    constexpr int kCycles = 1000, kWarmup = 50;
    // ThreadSanitizer starts a thread of its own with the process's second thread: start one first,
    // so only the threads the layer starts are counted.
    std::thread([] {}).join();
    const int threads_before = thread_count();
    long rss_warm = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int cycle = 0; cycle < kCycles; ++cycle) {
        ASSERT_TRUE(start("churn", {kFB})) << "cycle " << cycle;
        XrBodyTrackerFB t = create_fb(f, app);
        ASSERT_TRUE(app.run_frames(3, {}, 0)) << "cycle " << cycle;
        ASSERT_EQ(f.destroy_fb(t), XR_SUCCESS) << "cycle " << cycle;
        app.destroy_instance();
        if (cycle + 1 == kWarmup) rss_warm = resident_kb();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long rss_end = resident_kb();
    std::printf("%d cycles in %.1f s; resident %ld kB after %d cycles, %ld kB at the end; threads %d before, %d after\n",
                kCycles, s, rss_warm, kWarmup, rss_end, threads_before, thread_count());
    EXPECT_EQ(thread_count(), threads_before);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // TSan's shadow memory grows too
    EXPECT_LT(rss_end - rss_warm, 4 * 1024) << "resident memory grew by " << (rss_end - rss_warm) << " kB";
#endif
}

// The mock runtime called directly, as the layer reaches it when it passes an app's
// xrEnumerateInstanceExtensionProperties for another layer name down: a capacity with a null
// array is a validation error (the mock wrote through the null array; found by fuzz_layer).
TEST(MockRuntime, ExtensionPropertiesWithACapacityAndNoArrayAreRefused) {
    if (!layer_built()) GTEST_SKIP() << "mock runtime not built";
    void* lib = dlopen(INTENTBODY_BINARY_DIR "/tests/mock_runtime/libintentbody_mock_runtime.so", RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(lib, nullptr) << dlerror();
    auto negotiate = reinterpret_cast<PFN_xrNegotiateLoaderRuntimeInterface>(dlsym(lib, "xrNegotiateLoaderRuntimeInterface"));
    ASSERT_NE(negotiate, nullptr);
    const XrNegotiateLoaderInfo li = testing_support::loader_info();
    XrNegotiateRuntimeRequest rr{XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST, XR_RUNTIME_INFO_STRUCT_VERSION,
                                 sizeof(XrNegotiateRuntimeRequest)};
    ASSERT_EQ(negotiate(&li, &rr), XR_SUCCESS);
    PFN_xrEnumerateInstanceExtensionProperties enumerate = nullptr;
    ASSERT_EQ(rr.getInstanceProcAddr(XR_NULL_HANDLE, "xrEnumerateInstanceExtensionProperties",
                                     reinterpret_cast<PFN_xrVoidFunction*>(&enumerate)),
              XR_SUCCESS);
    uint32_t n = 0;
    ASSERT_EQ(enumerate(nullptr, 0, &n, nullptr), XR_SUCCESS);
    ASSERT_GT(n, 0u);
    EXPECT_EQ(enumerate(nullptr, n, &n, nullptr), XR_ERROR_VALIDATION_FAILURE);
}
