// Injected runtime faults (issue 17): the mock runtime's config "faults" (mock_config.h) makes it
// fail on command, and an app runs through the loader and the layer across each fault. For every
// fault: the app keeps running, its own runtime calls return the runtime's answer, the body-tracking
// calls return what the extensions allow (the runtime's error where the layer needed the runtime),
// bodies go inactive while the input they need is gone and are back within 0.5 s of app time after
// it returns, nothing is written outside the app's joint arrays, and the layer's log says what
// happened once, not every frame. docs/architecture.md, "Runtime faults", says what each promises.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/loader_fixture.h"

using namespace bt_test;

namespace {

const char* kFB = XR_FB_BODY_TRACKING_EXTENSION_NAME;
const char* kMETA = XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME;
const char* kHTC = XR_HTC_BODY_TRACKING_EXTENSION_NAME;

// The fault covers the mock's frames kFrom .. kFrom + kFrames - 1 (0.67 s at 90 Hz); the body is
// active well before it, and the run goes on long enough after it to see the body come back.
constexpr int kFrom = 120, kFrames = 60, kTotal = 260;
// Frames into the fault after which the body must be inactive: the worker reads the fault's first
// samples a moment after they are pushed.
constexpr int kSettle = 3;
constexpr XrTime kBackWithin = 500'000'000;  // 0.5 s
constexpr unsigned char kGuardByte = 0xA5;
constexpr XrSpaceLocationFlags kValid = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;

// What xrLocateBodyJointsFB and xrLocateBodyJointsHTC may return (their specs' lists).
bool locate_result_allowed(XrResult r) {
    switch (r) {
        case XR_SUCCESS: case XR_SESSION_LOSS_PENDING: case XR_ERROR_FUNCTION_UNSUPPORTED: case XR_ERROR_VALIDATION_FAILURE:
        case XR_ERROR_RUNTIME_FAILURE: case XR_ERROR_HANDLE_INVALID: case XR_ERROR_INSTANCE_LOST: case XR_ERROR_SESSION_LOST:
        case XR_ERROR_OUT_OF_MEMORY: case XR_ERROR_LIMIT_REACHED: case XR_ERROR_TIME_INVALID: return true;
        default: return false;
    }
}

// An array of `n` T for the layer with a guard element on each side, and a fill pattern inside:
// guards_intact() sees a write past either end, untouched() a write into it at all.
template <typename T>
struct Guarded {
    explicit Guarded(uint32_t n) : n(n), bytes((n + 2) * sizeof(T), kGuardByte) {}
    T* data() { return reinterpret_cast<T*>(bytes.data()) + 1; }
    void refill() { std::memset(bytes.data(), kGuardByte, bytes.size()); }
    bool guards_intact() const {
        for (size_t i = 0; i < sizeof(T); ++i)
            if (bytes[i] != kGuardByte || bytes[bytes.size() - 1 - i] != kGuardByte) return false;
        return true;
    }
    bool untouched() const {
        for (unsigned char b : bytes)
            if (b != kGuardByte) return false;
        return true;
    }
    uint32_t n;
    std::vector<unsigned char> bytes;
};

// One frame of the app as the test saw it.
struct Frame {
    int number = 0;  // the mock's frame number (its instance's xrWaitFrame calls so far)
    XrTime time = 0;
    XrResult wait = XR_SUCCESS, sync = XR_SUCCESS, view = XR_SUCCESS, fb = XR_SUCCESS, meta = XR_SUCCESS, htc = XR_SUCCESS;
    XrResult fb_skeleton = XR_SUCCESS, htc_skeleton = XR_SUCCESS;  // htc: once a generation was returned
    XrSpaceLocationFlags view_flags = 0;
    bool fb_active = false, meta_active = false, htc_active = false;
    bool fb_flags_consistent = true;  // every joint (FB and META) flagged kValid when active, 0 when not
    XrTime fb_time = 0;
    XrPosef fb_head{};
    bool guards_intact = true;
    bool untouched_on_failure = true;  // a failed call left the app's arrays alone
    bool loss_pending = false;         // XR_SESSION_STATE_LOSS_PENDING polled this frame
};

class Faults : public LoaderTest {
protected:
    // The app with `faults` (the JSON array of the mock's config), its grip actions attached and
    // an FB, a META full-body and an HTC tracker; the layer logs to a file of its own.
    ::testing::AssertionResult start_faulty(const std::string& tag, const std::string& faults) {
        log_path_ = temp_dir(tag) + "/layer.log";
        std::remove(log_path_.c_str());
        env.layer_config = layer_config(random_model_file(), "\"log_file\": \"" + log_path_ + "\"");
        env.mock_config = R"({"paced": false, "faults": )" + faults + "}";
        auto r = start(tag, {kFB, kMETA, kHTC});
        if (!r) return r;
        if (!app.attach_grip_actions()) return ::testing::AssertionFailure() << "grip actions";
        return create_trackers();
    }

    // Whatever the fault: no line per frame in the layer's log (a 0.67 s fault is 60 frames).
    void TearDown() override {
        if (!log_path_.empty()) {
            EXPECT_LT(log_lines(""), 20) << layer_log();
        }
        LoaderTest::TearDown();
    }

    ::testing::AssertionResult create_trackers() {
        generation_ = 0;
        XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
        ci.bodyJointSet = XR_BODY_JOINT_SET_DEFAULT_FB;
        XrBodyTrackerCreateInfoHTC hci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
        XrBodyTrackerCreateInfoFB mci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
        mci.bodyJointSet = XR_BODY_JOINT_SET_FULL_BODY_META;
        if (f.create_fb(app.session, &ci, &fb_) != XR_SUCCESS || f.create_fb(app.session, &mci, &meta_) != XR_SUCCESS ||
            f.create_htc(app.session, &hci, &htc_) != XR_SUCCESS)
            return ::testing::AssertionFailure() << "trackers";
        return ::testing::AssertionSuccess();
    }

    void destroy_trackers() {
        EXPECT_EQ(f.destroy_fb(fb_), XR_SUCCESS);
        EXPECT_EQ(f.destroy_fb(meta_), XR_SUCCESS);
        EXPECT_EQ(f.destroy_htc(htc_), XR_SUCCESS);
    }

    // Runs `frames` frames as an app would: poll events, wait, begin, sync its actions, locate its
    // VIEW space and the three bodies at the frame's display time, end. Failed calls are recorded and
    // the frame goes on (the app keeps running). `first` is the mock's number of the first frame.
    std::vector<Frame> run(int frames, int first = 1, bool sync = true) {
        std::vector<Frame> out;
        Guarded<XrBodyJointLocationFB> fb_joints(XR_BODY_JOINT_COUNT_FB);
        Guarded<XrBodyJointLocationFB> meta_joints(XR_FULL_BODY_JOINT_COUNT_META);
        Guarded<XrBodyJointLocationHTC> htc_joints(XR_BODY_JOINT_COUNT_HTC);
        Guarded<XrBodySkeletonJointFB> fb_skeleton(XR_BODY_JOINT_COUNT_FB);
        Guarded<XrBodySkeletonJointHTC> htc_skeleton(XR_BODY_JOINT_COUNT_HTC);
        for (int i = 0; i < frames; ++i) {
            Frame fr;
            fr.number = first + i;
            XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
            while (xrPollEvent(app.instance, &ev) == XR_SUCCESS) {
                if (ev.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED &&
                    reinterpret_cast<XrEventDataSessionStateChanged*>(&ev)->state == XR_SESSION_STATE_LOSS_PENDING)
                    fr.loss_pending = true;
                ev = XrEventDataBuffer{XR_TYPE_EVENT_DATA_BUFFER};
            }
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            XrFrameWaitInfo wi{XR_TYPE_FRAME_WAIT_INFO};
            fr.wait = xrWaitFrame(app.session, &wi, &fs);
            fr.time = XR_SUCCEEDED(fr.wait) ? fs.predictedDisplayTime : (out.empty() ? 1 : out.back().time);
            XrFrameBeginInfo fbi{XR_TYPE_FRAME_BEGIN_INFO};
            const XrResult begun = xrBeginFrame(app.session, &fbi);
            if (sync) fr.sync = xrSyncActions(app.session, &app.sync_info);
            XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
            fr.view = xrLocateSpace(app.view, app.stage, fr.time, &loc);
            fr.view_flags = XR_SUCCEEDED(fr.view) ? loc.locationFlags : 0;

            // FB and META: the same call on a tracker of either joint set.
            XrBodyJointsLocateInfoFB li{XR_TYPE_BODY_JOINTS_LOCATE_INFO_FB};
            li.baseSpace = app.stage;
            li.time = fr.time;
            auto locate_set = [&](XrBodyTrackerFB tracker, Guarded<XrBodyJointLocationFB>& joints, bool* active,
                                  XrBodyJointLocationsFB* out) {
                joints.refill();
                out->jointCount = joints.n;
                out->jointLocations = joints.data();
                const XrResult r = f.locate_fb(tracker, &li, out);
                if (XR_SUCCEEDED(r)) {
                    *active = out->isActive;
                    for (uint32_t j = 0; j < joints.n; ++j)
                        if (joints.data()[j].locationFlags != (out->isActive ? kValid : 0)) fr.fb_flags_consistent = false;
                } else if (!joints.untouched()) {
                    fr.untouched_on_failure = false;
                }
                return r;
            };
            XrBodyJointLocationsFB fbl{XR_TYPE_BODY_JOINT_LOCATIONS_FB}, ml{XR_TYPE_BODY_JOINT_LOCATIONS_FB};
            fr.fb = locate_set(fb_, fb_joints, &fr.fb_active, &fbl);
            if (XR_SUCCEEDED(fr.fb)) {
                fr.fb_time = fbl.time;
                fr.fb_head = fb_joints.data()[XR_BODY_JOINT_HEAD_FB].pose;
            }
            fr.meta = locate_set(meta_, meta_joints, &fr.meta_active, &ml);

            htc_joints.refill();
            XrBodyJointsLocateInfoHTC hli{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
            hli.baseSpace = app.local;
            hli.time = fr.time;
            XrBodyJointLocationsHTC hl{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
            hl.jointLocationCount = XR_BODY_JOINT_COUNT_HTC;
            hl.jointLocations = htc_joints.data();
            fr.htc = f.locate_htc(htc_, &hli, &hl);
            if (XR_SUCCEEDED(fr.htc)) {
                fr.htc_active = hl.combinedLocationFlags == kValid;
                // Inactive means no confidence too.
                if (!fr.htc_active && hl.confidenceLevel != XR_BODY_JOINT_CONFIDENCE_NONE_HTC) fr.fb_flags_consistent = false;
            } else if (!htc_joints.untouched()) {
                fr.untouched_on_failure = false;
            }
            if (XR_SUCCEEDED(fr.htc)) generation_ = hl.skeletonGenerationId;

            // The skeletons: FB's needs no runtime call, HTC's places the T-pose where the body is
            // now (a locate down to the runtime).
            fb_skeleton.refill();
            XrBodySkeletonFB fsk{XR_TYPE_BODY_SKELETON_FB};
            fsk.jointCount = XR_BODY_JOINT_COUNT_FB;
            fsk.joints = fb_skeleton.data();
            fr.fb_skeleton = f.skeleton_fb(fb_, &fsk);
            if (XR_FAILED(fr.fb_skeleton) && !fb_skeleton.untouched()) fr.untouched_on_failure = false;
            if (generation_) {
                htc_skeleton.refill();
                XrBodySkeletonHTC hsk{XR_TYPE_BODY_SKELETON_HTC};
                hsk.jointCount = XR_BODY_JOINT_COUNT_HTC;
                hsk.joints = htc_skeleton.data();
                fr.htc_skeleton = f.skeleton_htc(htc_, app.local, generation_, &hsk);
                if (XR_FAILED(fr.htc_skeleton) && !htc_skeleton.untouched()) fr.untouched_on_failure = false;
            }
            fr.guards_intact = fb_joints.guards_intact() && meta_joints.guards_intact() && htc_joints.guards_intact() && fb_skeleton.guards_intact() &&
                               htc_skeleton.guards_intact();

            if (XR_SUCCEEDED(begun)) {
                XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
                fe.displayTime = fr.time;
                fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
                xrEndFrame(app.session, &fe);
            }
            out.push_back(fr);
            std::this_thread::sleep_for(std::chrono::milliseconds(3));  // the worker keeps up
        }
        return out;
    }

    std::string layer_log() const {
        std::ifstream in(log_path_);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    // Lines of the layer's log holding `needle`.
    int log_lines(const std::string& needle) const {
        std::istringstream in(layer_log());
        int n = 0;
        for (std::string line; std::getline(in, line);) n += line.find(needle) != std::string::npos;
        return n;
    }

    XrBodyTrackerFB fb_ = XR_NULL_HANDLE, meta_ = XR_NULL_HANDLE;
    XrBodyTrackerHTC htc_ = XR_NULL_HANDLE;
    uint32_t generation_ = 0;  // the latest skeletonGenerationId xrLocateBodyJointsHTC returned
    std::string log_path_;
};

bool in_fault(const Frame& fr) { return fr.number >= kFrom && fr.number < kFrom + kFrames; }

// What holds in every frame of every fault: no write outside the arrays, none at all on failure,
// results the extensions allow, joint flags that agree with isActive.
void expect_every_frame_sound(const std::vector<Frame>& frames) {
    for (const Frame& fr : frames) {
        EXPECT_TRUE(fr.guards_intact) << "frame " << fr.number;
        EXPECT_TRUE(fr.untouched_on_failure) << "frame " << fr.number;
        EXPECT_TRUE(locate_result_allowed(fr.fb)) << "frame " << fr.number << ": " << fr.fb;
        EXPECT_TRUE(locate_result_allowed(fr.meta)) << "frame " << fr.number << ": " << fr.meta;
        EXPECT_EQ(fr.meta, fr.fb) << "frame " << fr.number << ": the joint sets answer alike";
        EXPECT_TRUE(locate_result_allowed(fr.htc)) << "frame " << fr.number << ": " << fr.htc;
        EXPECT_TRUE(locate_result_allowed(fr.fb_skeleton)) << "frame " << fr.number << ": " << fr.fb_skeleton;
        EXPECT_TRUE(locate_result_allowed(fr.htc_skeleton)) << "frame " << fr.number << ": " << fr.htc_skeleton;
        EXPECT_TRUE(fr.fb_flags_consistent) << "frame " << fr.number;
    }
}

// The body was active just before the fault (else "inactive during it" would prove nothing).
void expect_active_before(const std::vector<Frame>& frames) {
    ASSERT_GE(int(frames.size()), kFrom);
    const Frame& before = frames[size_t(kFrom - 2)];
    EXPECT_TRUE(before.fb_active && before.meta_active && before.htc_active) << "frame " << before.number << ": no body before the fault";
}

// Inactive (or the call failed with the runtime's error) from kSettle frames into the fault to its end.
void expect_inactive_during(const std::vector<Frame>& frames) {
    for (const Frame& fr : frames)
        if (in_fault(fr) && fr.number >= kFrom + kSettle) {
            EXPECT_FALSE(fr.fb_active) << "frame " << fr.number;
            EXPECT_FALSE(fr.meta_active) << "frame " << fr.number;
            EXPECT_FALSE(fr.htc_active) << "frame " << fr.number;
        }
}

// Both bodies are active again, at the asked time (within the 50 ms the worker may extrapolate),
// within 0.5 s of app time after frame `good` (the first frame of good input) and stay so.
void expect_back_within(const std::vector<Frame>& frames, int good) {
    XrTime good_time = 0, back_time = 0;
    for (const Frame& fr : frames) {
        if (fr.number == good) good_time = fr.time;
        if (fr.number < good || back_time) continue;
        if (XR_SUCCEEDED(fr.fb) && fr.fb_active && fr.meta_active && fr.htc_active && std::llabs(fr.fb_time - fr.time) <= 50'000'000)
            back_time = fr.time;
    }
    ASSERT_GT(good_time, 0) << "frame " << good << " did not run";
    ASSERT_GT(back_time, 0) << "the body did not come back";
    EXPECT_LE(back_time - good_time, kBackWithin) << "back after " << double(back_time - good_time) * 1e-9 << " s";
    for (const Frame& fr : frames)
        if (fr.time > back_time && fr.number > good) {
            EXPECT_TRUE(fr.fb_active && fr.meta_active && fr.htc_active) << "frame " << fr.number << " inactive after the body came back";
        }
}

std::string fault(const char* kind, bool with_frames = true) {
    return std::string(R"([{"kind": ")") + kind + R"(", "from_frame": )" + std::to_string(kFrom) +
           (with_frames ? R"(, "frames": )" + std::to_string(kFrames) : "") + "}]";
}

}  // namespace

TEST_F(Faults, LocateSpaceFailing) {
    ASSERT_TRUE(start_faulty("locate-fails", fault("locate_fails")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        ASSERT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.sync, XR_SUCCESS) << "frame " << fr.number;
        // The app's own locate and the body calls (which need the runtime's locate) both get the
        // runtime's error; outside the fault they succeed.
        const XrResult want = in_fault(fr) ? XR_ERROR_RUNTIME_FAILURE : XR_SUCCESS;
        EXPECT_EQ(fr.view, want) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, want) << "frame " << fr.number;
        EXPECT_EQ(fr.htc, want) << "frame " << fr.number;
        EXPECT_EQ(fr.htc_skeleton, want) << "frame " << fr.number;
        EXPECT_EQ(fr.fb_skeleton, XR_SUCCESS) << "frame " << fr.number;
    }
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("head not tracked: xrLocateSpace of VIEW returns XR_ERROR_RUNTIME_FAILURE"), 1) << layer_log();
    EXPECT_EQ(log_lines("head tracked again"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, LocateSpaceUntracked) {
    ASSERT_TRUE(start_faulty("locate-untracked", fault("locate_untracked")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.view, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.htc, XR_SUCCESS) << "frame " << fr.number;
        if (in_fault(fr)) {
            EXPECT_EQ(fr.view_flags, 0u) << "frame " << fr.number;
            // The body cannot be placed in the app's space at all: inactive from the fault's first frame.
            EXPECT_FALSE(fr.fb_active || fr.meta_active || fr.htc_active) << "frame " << fr.number;
        }
    }
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("head not tracked: the runtime flags VIEW 0x0 "), 1) << layer_log();
    EXPECT_EQ(log_lines("head tracked again"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, SyncActionsFailing) {
    ASSERT_TRUE(start_faulty("sync-fails", fault("sync_fails")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.sync, in_fault(fr) ? XR_ERROR_RUNTIME_FAILURE : XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        // Head and hands are still tracked: the layer samples them at xrWaitFrame instead, and the
        // body stays active all through (without those samples it would go stale 0.5 s in).
        if (fr.number >= kFrom - 2) {
            EXPECT_TRUE(fr.fb_active && fr.meta_active && fr.htc_active) << "frame " << fr.number;
        }
    }
    EXPECT_EQ(log_lines("xrSyncActions: the runtime returns XR_ERROR_RUNTIME_FAILURE"), 1) << layer_log();
    EXPECT_EQ(log_lines("xrSyncActions succeeds again"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, HeadTrackingLost) {
    ASSERT_TRUE(start_faulty("head-lost", fault("head_lost")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.view, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.htc, XR_SUCCESS) << "frame " << fr.number;
        if (in_fault(fr)) {
            EXPECT_EQ(fr.view_flags, 0u) << "frame " << fr.number;
        }
    }
    expect_inactive_during(frames);
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("head not tracked: the runtime flags VIEW 0x0 "), 1) << layer_log();
    EXPECT_EQ(log_lines("head tracked again"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, DisplayTimeJumpsBack) {
    ASSERT_TRUE(start_faulty("time-back", fault("time_back")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        if (fr.number > 1) {
            const XrTime step = fr.time - frames[size_t(fr.number - 2)].time;
            const XrTime want = fr.number == kFrom ? 11'111'111 - 1'000'000'000
                                : fr.number == kFrom + kFrames ? 11'111'111 + 1'000'000'000 : 11'111'111;
            EXPECT_NEAR(double(step), double(want), 2.0) << "frame " << fr.number;
        }
    }
    // The new clock is taken as it comes: the body is back at the asked (earlier) times within 0.5 s,
    // not held at the old clock's last frame until the old time comes round again; and again after
    // the clock jumps forward.
    expect_back_within(std::vector<Frame>(frames.begin(), frames.begin() + kFrom + kFrames - 1), kFrom);
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("xrWaitFrame: the display time went back 0.989 s"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, DisplayTimeFreezes) {
    ASSERT_TRUE(start_faulty("time-frozen", fault("time_frozen")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    const Frame& last_moving = frames[size_t(kFrom - 2)];
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        if (!in_fault(fr)) continue;
        EXPECT_EQ(fr.time, last_moving.time) << "frame " << fr.number;
        // The runtime's poses at the frozen time do not change, nor does the body at it: active,
        // at that time, every frame the same (no drift, no extrapolation past the input).
        EXPECT_TRUE(fr.fb_active && fr.meta_active) << "frame " << fr.number;
        EXPECT_LE(std::llabs(fr.fb_time - fr.time), 1000) << "frame " << fr.number;
        if (fr.number >= kFrom + kSettle) {
            const Frame& first = frames[size_t(kFrom + kSettle - 2)];
            EXPECT_EQ(std::memcmp(&fr.fb_head, &first.fb_head, sizeof(XrPosef)), 0) << "frame " << fr.number;
        }
    }
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("xrWaitFrame: the display time does not advance"), 1) << layer_log();
    EXPECT_EQ(log_lines("xrWaitFrame: the display time advances again after 60 frames"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, SessionLossPending) {
    ASSERT_TRUE(start_faulty("session-loss", fault("session_loss", false)));
    auto frames = run(kFrom + 10);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    bool pending_seen = false;
    for (const Frame& fr : frames) {
        // Frame kFrom's xrWaitFrame queued the event; every session call after it fails.
        if (fr.number == kFrom + 1) {
            EXPECT_TRUE(fr.loss_pending);
        }
        pending_seen |= fr.loss_pending;
        if (fr.number < kFrom) {
            EXPECT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
            continue;
        }
        if (fr.number > kFrom) {
            EXPECT_EQ(fr.wait, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
        }
        EXPECT_EQ(fr.sync, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.view, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.htc, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.htc_skeleton, XR_ERROR_SESSION_LOST) << "frame " << fr.number;
    }
    EXPECT_TRUE(pending_seen);
    // The app does what the spec asks: destroys the session (its trackers first) and makes a new
    // one. The new session's body is active within 0.5 s of its first frame.
    destroy_trackers();
    app.destroy_session();
    ASSERT_TRUE(app.create_session());
    ASSERT_TRUE(create_trackers());
    const auto again = run(120, kFrom + 1, false);
    expect_every_frame_sound(again);
    for (const Frame& fr : again) EXPECT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
    expect_back_within(again, kFrom + 1);
    EXPECT_EQ(log_lines("xrWaitFrame: the runtime returns XR_ERROR_SESSION_LOST"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, InstanceLost) {
    ASSERT_TRUE(start_faulty("instance-lost", fault("instance_lost", false)));
    const auto frames = run(kFrom + 10);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        if (fr.number < kFrom) continue;
        if (fr.number > kFrom) {
            EXPECT_EQ(fr.wait, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
        }
        EXPECT_EQ(fr.sync, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.view, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.fb, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.htc, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
        EXPECT_EQ(fr.htc_skeleton, XR_ERROR_INSTANCE_LOST) << "frame " << fr.number;
    }
    EXPECT_EQ(log_lines("xrWaitFrame: the runtime returns XR_ERROR_INSTANCE_LOST"), 1) << layer_log();
    // The app destroys everything and starts over (the runtime is back: no fault this time).
    destroy_trackers();
    app.destroy_instance();
    ASSERT_TRUE(start_faulty("instance-again", "[]"));
    const auto again = run(120, 1, true);
    expect_every_frame_sound(again);
    for (const Frame& fr : again) EXPECT_EQ(fr.wait, XR_SUCCESS) << "frame " << fr.number;
    expect_back_within(again, 1);
    destroy_trackers();
}

TEST_F(Faults, RuntimeFlagsPositionWithoutOrientation) {
    ASSERT_TRUE(start_faulty("position-only", fault("flags_position_only")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    constexpr XrSpaceLocationFlags kPositionOnly = XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_POSITION_TRACKED_BIT;
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        if (in_fault(fr)) {
            EXPECT_EQ(fr.view_flags, kPositionOnly) << "frame " << fr.number;
        }
    }
    expect_inactive_during(frames);
    expect_back_within(frames, kFrom + kFrames);
    EXPECT_EQ(log_lines("head not tracked: the runtime flags VIEW 0xa "), 1) << layer_log();
    EXPECT_EQ(log_lines("head tracked again"), 1) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, RuntimeFlagsValidWithoutTracked) {
    // VALID is what a pose needs; TRACKED only says it is not inferred. The body stays active.
    ASSERT_TRUE(start_faulty("without-tracked", fault("flags_without_tracked")));
    const auto frames = run(kTotal);
    expect_every_frame_sound(frames);
    expect_active_before(frames);
    for (const Frame& fr : frames) {
        EXPECT_EQ(fr.fb, XR_SUCCESS) << "frame " << fr.number;
        if (in_fault(fr)) {
            EXPECT_EQ(fr.view_flags, kValid) << "frame " << fr.number;
        }
        if (fr.number >= kFrom - 2) {
            EXPECT_TRUE(fr.fb_active && fr.meta_active && fr.htc_active) << "frame " << fr.number;
        }
    }
    EXPECT_EQ(log_lines("head not tracked"), 0) << layer_log();
    destroy_trackers();
}

TEST_F(Faults, UnknownFaultKindIsAConfigError) {
    const std::string mock_log = temp_dir("unknown-kind") + "/mock.log";
    std::remove(mock_log.c_str());
    env.mock_config = R"({"paced": false, "log": ")" + mock_log +
                      R"(", "faults": [{"kind": "locate_slowly", "from_frame": 5}, {"kind": "session_loss", "from_frame": 5, "frames": 2}, {"kind": "head_lost", "from_frame": 0}]})";
    ASSERT_TRUE(start("unknown-kind", {kFB}));
    ASSERT_TRUE(app.run_frames(20));  // none of the three applies: the app runs as usual
    std::ifstream in(mock_log);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_NE(text.find("faults[0] unknown kind \"locate_slowly\"; ignored"), std::string::npos) << text;
    EXPECT_NE(text.find("faults[1] \"frames\" does not apply to session_loss"), std::string::npos) << text;
    EXPECT_NE(text.find("faults[2] \"from_frame\" must be an integer >= 1"), std::string::npos) << text;
    EXPECT_EQ(text.find("fault head_lost starts"), std::string::npos) << text;
}
