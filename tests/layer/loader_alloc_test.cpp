// Hot paths do not allocate, through the real loader, the layer (implicit) and the mock runtime:
// an app that uses all three body-tracking joint sets runs its frame loop, and every allocation
// made on the app's thread during each per-frame call is counted (heap_counter.h replaces the C
// allocator, so allocations in the loader, the layer and the runtime are all seen). After a
// warm-up (the worker loads the model; the loader, the layer and the runtime set up lazily) no
// allocation is allowed over the counted frames but the mock runtime's own (see kRuntimeObject).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <thread>

#include "support/heap_counter.h"
#include "support/loader_fixture.h"

using namespace bt_test;

namespace {

// Keeps the compiler from removing an allocation whose result is never used.
void* volatile g_sink = nullptr;

// The mock runtime is not part of what runs in a user's app (a real runtime takes its place), and
// it is test code that allocates freely: in xrSyncActions (its input state, bound-path strings),
// xrLocateSpace on action spaces and xrEndFrame. Its own allocations are counted and printed but
// not held against the calls; every other allocation (the layer's, the loader's) must be zero.
// What the runtime allocates when the layer calls down into it is the runtime's cost, and counts so.
const char* const kRuntimeObject = "intentbody_mock_runtime";

// The per-frame calls of the app, each with its own count.
// Canary: a deliberate std::vector allocation of the test's own, which must be seen every frame.
enum Call { WaitFrame, BeginFrame, EndFrame, SyncActions, LocateSpace, LocateFB, LocateMeta, LocateHTC, Canary, kCalls };
const char* const kCallNames[kCalls] = {"xrWaitFrame",   "xrBeginFrame",          "xrEndFrame",
                                        "xrSyncActions", "xrLocateSpace (grips)", "xrLocateBodyJointsFB (70)",
                                        "xrLocateBodyJointsFB (META 84)", "xrLocateBodyJointsHTC (26)",
                                        "canary (one std::vector)"};

struct Counts {
    std::array<long, kCalls> allocations{};  // all of them, on the app's thread
    std::array<long, kCalls> not_runtime{};  // those not made by the mock runtime
    std::array<std::map<std::string, long>, kCalls> by_object;
    std::array<std::string, kCalls> sites;  // the first ones not made by the runtime, for the message
};

// Runs `f` in a counting region when `counts` is set, and adds what it allocated to `call`.
template <typename F>
XrResult counted(Counts* counts, Call call, F&& f) {
    if (!counts) return f();
    heap_counter::Region region(kRuntimeObject);
    const XrResult r = f();
    region.stop();
    if (region.allocations() > 0) {
        counts->allocations[call] += region.allocations();
        long runtime = 0;
        for (const auto& o : region.by_object()) {
            counts->by_object[call][o.object] += o.allocations;
            if (o.object.find(kRuntimeObject) != std::string::npos) runtime += o.allocations;
        }
        counts->not_runtime[call] += region.allocations() - runtime;
        if (counts->sites[call].empty()) counts->sites[call] = region.sites();
    }
    return r;
}

class BodyTrackingHotPath : public LoaderTest {};

}  // namespace

TEST(HeapCounter, SeesEveryKindOfAllocationOnThisThreadOnly) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    ASSERT_TRUE(heap_counter::installed()) << "the C allocator replacement is not the process's malloc";
    // Another thread allocating while this one counts is not counted.
    std::atomic<int> phase{0};
    std::thread other([&] {
        while (phase.load() != 1) std::this_thread::yield();
        for (int i = 0; i < 100; ++i) {
            char* volatile block = new char[64];  // volatile: the allocation is not optimised away
            delete[] block;
        }
        phase = 2;
    });
    heap_counter::Region region;
    phase = 1;
    while (phase.load() != 2) std::this_thread::yield();
    other.join();
    EXPECT_EQ(region.allocations(), 0);
    {
        std::vector<int> v(100);
        g_sink = v.data();
    }
    EXPECT_EQ(region.allocations(), 1);
    auto* aligned = new (std::align_val_t(64)) double[8];
    g_sink = aligned;
    operator delete[](aligned, std::align_val_t(64));
    g_sink = new (std::nothrow) int(3);
    delete static_cast<int*>(g_sink);
    void* p = nullptr;
    EXPECT_EQ(posix_memalign(&p, 32, 100), 0);
    p = std::realloc(p, 1000);
    std::free(p);
    g_sink = std::calloc(4, 4);
    std::free(g_sink);
    region.stop();
    EXPECT_EQ(region.allocations(), 6);
    EXPECT_NE(region.sites().find("allocation of 400 bytes"), std::string::npos);
    const auto objects = region.by_object();
    ASSERT_EQ(objects.size(), 1u);  // all made by this test's own code
    EXPECT_EQ(objects[0].object, program_invocation_short_name);
    EXPECT_EQ(objects[0].allocations, 6);
}

TEST_F(BodyTrackingHotPath, PerFrameCallsDoNotAllocateOnTheAppThread) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    ASSERT_TRUE(heap_counter::installed());
    ASSERT_TRUE(start("no-alloc", {XR_FB_BODY_TRACKING_EXTENSION_NAME, XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME,
                                   XR_HTC_BODY_TRACKING_EXTENSION_NAME}));
    ASSERT_TRUE(app.attach_grip_actions());
    const XrSpace grips[2] = {app.create_grip_space(0), app.create_grip_space(1)};
    ASSERT_NE(grips[0], XR_NULL_HANDLE);
    ASSERT_NE(grips[1], XR_NULL_HANDLE);

    // A shared object's allocation on this thread is seen (the mock interns a new path string).
    {
        heap_counter::Region region;
        XrPath path;
        ASSERT_EQ(xrStringToPath(app.instance, "/user/a_path_never_used_before", &path), XR_SUCCESS);
        region.stop();
        EXPECT_GT(region.allocations(), 0) << "allocations inside the runtime are not seen";
        const auto objects = region.by_object();
        ASSERT_FALSE(objects.empty());
        EXPECT_NE(objects[0].object.find("mock_runtime"), std::string::npos) << region.sites();
    }

    // The layer's allocations are seen and named as the layer's (creating a tracker allocates).
    XrBodyTrackerCreateInfoFB fci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    XrBodyTrackerFB fb = XR_NULL_HANDLE, meta = XR_NULL_HANDLE;
    {
        heap_counter::Region region;
        ASSERT_EQ(f.create_fb(app.session, &fci, &fb), XR_SUCCESS);
        region.stop();
        long layer = 0;
        for (const auto& o : region.by_object())
            if (o.object.find("XrApiLayer_intentbody") != std::string::npos) layer += o.allocations;
        EXPECT_GT(layer, 0) << "allocations inside the layer are not seen:\n" << region.sites();
    }
    fci.bodyJointSet = XR_BODY_JOINT_SET_FULL_BODY_META;
    ASSERT_EQ(f.create_fb(app.session, &fci, &meta), XR_SUCCESS);
    XrBodyTrackerCreateInfoHTC hci{XR_TYPE_BODY_TRACKER_CREATE_INFO_HTC};
    XrBodyTrackerHTC htc = XR_NULL_HANDLE;
    ASSERT_EQ(f.create_htc(app.session, &hci, &htc), XR_SUCCESS);

    // The app's output arrays, made once like a real app's.
    body_client::FBJoints fb_joints(XR_BODY_JOINT_COUNT_FB, app.stage), meta_joints(XR_FULL_BODY_JOINT_COUNT_META, app.stage);
    std::vector<XrBodyJointLocationHTC> htc_joints(XR_BODY_JOINT_COUNT_HTC);
    XrBodyJointsLocateInfoHTC hli{XR_TYPE_BODY_JOINTS_LOCATE_INFO_HTC};
    hli.baseSpace = app.local;
    XrBodyJointLocationsHTC htc_out{XR_TYPE_BODY_JOINT_LOCATIONS_HTC};
    htc_out.jointLocationCount = uint32_t(htc_joints.size());
    htc_out.jointLocations = htc_joints.data();

    int fb_active = 0, meta_active = 0, htc_active = 0, failed = 0;
    // One frame of the app; the calls are counted when `counts` is set.
    auto frame = [&](Counts* counts) {
        XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
        while (xrPollEvent(app.instance, &ev) == XR_SUCCESS) ev = XrEventDataBuffer{XR_TYPE_EVENT_DATA_BUFFER};
        XrFrameState fs{XR_TYPE_FRAME_STATE};
        XrFrameWaitInfo wi{XR_TYPE_FRAME_WAIT_INFO};
        XrFrameBeginInfo bi{XR_TYPE_FRAME_BEGIN_INFO};
        failed += XR_FAILED(counted(counts, WaitFrame, [&] { return xrWaitFrame(app.session, &wi, &fs); }));
        failed += XR_FAILED(counted(counts, BeginFrame, [&] { return xrBeginFrame(app.session, &bi); }));
        const XrTime t = fs.predictedDisplayTime;
        failed += XR_FAILED(counted(counts, SyncActions, [&] { return xrSyncActions(app.session, &app.sync_info); }));
        for (XrSpace grip : grips) {
            XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
            failed += XR_FAILED(counted(counts, LocateSpace, [&] { return xrLocateSpace(grip, app.stage, t, &loc); }));
        }
        fb_joints.info.time = meta_joints.info.time = hli.time = t;
        failed += XR_FAILED(counted(counts, LocateFB, [&] { return fb_joints.locate(f.locate_fb, fb); }));
        failed += XR_FAILED(counted(counts, LocateMeta, [&] { return meta_joints.locate(f.locate_fb, meta); }));
        failed += XR_FAILED(counted(counts, LocateHTC, [&] { return f.locate_htc(htc, &hli, &htc_out); }));
        fb_active += fb_joints.out.isActive ? 1 : 0;
        meta_active += meta_joints.out.isActive ? 1 : 0;
        htc_active += htc_out.combinedLocationFlags != 0 ? 1 : 0;
        counted(counts, Canary, [] {
            std::vector<int> v(16);
            g_sink = v.data();
            return XR_SUCCESS;
        });
        XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
        fe.displayTime = t;
        fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
        failed += XR_FAILED(counted(counts, EndFrame, [&] { return xrEndFrame(app.session, &fe); }));
        // The unpaced mock clock runs ahead of real time: let the estimator worker keep up.
        std::this_thread::sleep_for(std::chrono::microseconds(1000));
    };

    // Warm-up: until the body is active on all three trackers, then 100 frames more.
    int warm = 0;
    for (; warm < 600 && !(fb_active && meta_active && htc_active); ++warm) frame(nullptr);
    ASSERT_TRUE(fb_active && meta_active && htc_active) << "the body never became active in " << warm << " frames";
    for (int i = 0; i < 100; ++i) frame(nullptr);

    constexpr int kFrames = 1000;
    Counts counts;
    fb_active = meta_active = htc_active = failed = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kFrames; ++i) frame(&counts);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::printf("heap allocations on the app thread over %d frames (after %d warm-up frames, %.1f s), by the\n"
                "object that made them; only the mock runtime's are allowed:\n",
                kFrames, warm + 100, secs);
    for (int c = 0; c < kCalls; ++c) {
        std::printf("  %-32s %ld", kCallNames[c], counts.allocations[size_t(c)]);
        for (const auto& [object, n] : counts.by_object[size_t(c)]) std::printf("  (%s: %ld)", object.c_str(), n);
        std::printf("\n");
    }
    std::printf("  active frames: FB %d, META %d, HTC %d\n", fb_active, meta_active, htc_active);
    EXPECT_EQ(failed, 0);
    // The counted calls took the real path: the body was being served, not the inactive early-out.
    EXPECT_GT(fb_active, kFrames * 9 / 10);
    EXPECT_GT(meta_active, kFrames * 9 / 10);
    EXPECT_GT(htc_active, kFrames * 9 / 10);
    EXPECT_EQ(counts.not_runtime[Canary], kFrames) << "the counting missed the canary's allocations";
    for (int c = 0; c < Canary; ++c)
        EXPECT_EQ(counts.not_runtime[size_t(c)], 0) << kCallNames[c] << " allocates:\n" << counts.sites[size_t(c)];

    EXPECT_EQ(f.destroy_fb(fb), XR_SUCCESS);
    EXPECT_EQ(f.destroy_fb(meta), XR_SUCCESS);
    EXPECT_EQ(f.destroy_htc(htc), XR_SUCCESS);
}
