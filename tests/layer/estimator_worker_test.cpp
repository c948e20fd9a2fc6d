// The estimator worker: loads a model off the app thread, consumes the tracking buffer, publishes
// frames, and locate() interpolates / extrapolates (clamped) without allocating; missing or corrupt
// models leave it inactive; lost head tracking makes the body inactive (at once); input that goes
// back in time restarts it; smoothing smooths.
#include "layer/estimator_worker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <chrono>
#include <thread>
#include <numbers>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "layer/live_view.h"
#include "support/heap_counter.h"
#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "layer/log.h"
#include "estimator/rotation.h"
#include "training/random_model.h"

using namespace intentbody;
using namespace intentbody::layer;
using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

TrackingSample seated_sample(double t, float noise = 0.f, uint32_t seed = 0) {
    std::mt19937 rng(seed + uint32_t(t * 1000));
    std::normal_distribution<float> n(0.f, noise > 0.f ? noise : 1e-9f);
    TrackingSample s;
    s.t = t;
    const float w = float(2.0 * std::numbers::pi * 0.5 * t);
    s.head.position = Vector3f(0.05f * std::sin(w) + n(rng), 1.2f + n(rng), 0.f + n(rng));
    s.head.orientation = yaw_quat(0.2f * std::sin(w));
    s.left.position = Vector3f(-0.25f + n(rng), 0.9f + 0.2f * std::sin(w), -0.3f);
    s.right.position = Vector3f(0.25f + n(rng), 0.9f - 0.2f * std::sin(w), -0.3f);
    s.flags = kAllValid;
    return s;
}

WorkerOptions random_model_options(float smoothing = 0.f) {
    WorkerOptions o;
    o.model_path = "(random test model)";
    o.estimator.smoothing = smoothing;
    o.model_source = [] { return random_model(32, 5); };
    return o;
}

// Pushes samples at once (the worker sees a backlog) ...
void feed(TrackingBuffer& buf, double from, double to, double rate = 90.0) {
    for (double t = from; t < to; t += 1.0 / rate) buf.push(seated_sample(t));
}
// ... or as an app would, the worker keeping up (waits for it every 3 samples).
void feed_paced(TrackingBuffer& buf, const EstimatorWorker& w, double from, double to, float noise = 0.f) {
    int i = 0;
    for (double t = from; t < to; t += 1.0 / 90.0) {
        buf.push(seated_sample(t, noise, 3));
        if (++i % 3 == 0) w.wait_until_idle(10.0);
    }
    w.wait_until_idle(10.0);
}

bool finite_pose(const AvatarPose& p) {
    for (int j = 0; j < kNumAvatarJoints; ++j)
        if (!p.p[j].allFinite() || std::fabs(p.q[j].norm() - 1.f) > 1e-3f) return false;
    return true;
}

}  // namespace

TEST(EstimatorWorker, PublishesFramesAndInterpolatesBetweenThem) {
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    ASSERT_TRUE(w.wait_until_idle(10.0));
    feed_paced(buf, w, 0.0, 1.0);
    ASSERT_EQ(w.status(), EstimatorWorker::Status::kActive);
    EXPECT_EQ(w.samples_skipped(), 0u);
    EXPECT_GE(w.frames_published(), 25u);  // ~30 Hz for 1 s

    AvatarPose at_a, at_b, mid;
    ASSERT_TRUE(w.locate(0.0, &at_a));  // before both frames: the older one, held
    const double ta = at_a.time, tb = at_a.frame_time;
    EXPECT_NEAR(tb - ta, 1.0 / 30.0, 1e-6);  // the two latest frames, one model period apart
    EXPECT_GT(tb, 1.0 - 2.0 / 30.0);
    ASSERT_TRUE(w.locate(tb, &at_b));
    EXPECT_TRUE(at_b.active);
    EXPECT_TRUE(finite_pose(at_b));
    ASSERT_TRUE(w.locate(0.5 * (ta + tb), &mid));
    EXPECT_NEAR(mid.time, 0.5 * (ta + tb), 1e-9);
    // Halfway: the root halfway, the other joints placed rigidly from it (BonesKeepTheirLengths...),
    // which is within a millimetre of halfway for this slow motion.
    EXPECT_LT((mid.p[0] - 0.5f * (at_a.p[0] + at_b.p[0])).norm(), 1e-5f);
    for (int j = 0; j < kNumAvatarJoints; ++j)
        EXPECT_LT((mid.p[j] - 0.5f * (at_a.p[j] + at_b.p[j])).norm(), 1e-3f) << j;
    EXPECT_FLOAT_EQ(mid.confidence, 1.f);
}

TEST(EstimatorWorker, ExtrapolatesAtMost50ms) {
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    feed_paced(buf, w, 0.0, 1.0);
    AvatarPose newest, near, far1, far2;
    ASSERT_TRUE(w.locate(0.0, &newest));
    const double t_newest = newest.frame_time;
    ASSERT_TRUE(w.locate(t_newest + 0.02, &near));
    ASSERT_TRUE(w.locate(t_newest + 0.3, &far1));
    ASSERT_TRUE(w.locate(t_newest + 0.4, &far2));
    EXPECT_NEAR(near.time, t_newest + 0.02, 1e-9);  // within the window: the requested time
    EXPECT_NEAR(far1.time, t_newest + 0.05, 1e-9);   // clamped to newest frame + 50 ms
    EXPECT_DOUBLE_EQ(far1.time, far2.time);
    for (int j = 0; j < kNumAvatarJoints; ++j) EXPECT_LT((far1.p[j] - far2.p[j]).norm(), 1e-6f);
    EXPECT_LT(far1.confidence, 1.f);
    EXPECT_GE(far1.confidence, 0.5f);
}

TEST(EstimatorWorker, LocateDoesNotAllocate) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    feed(buf, 0.0, 0.5);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    AvatarPose p;
    ASSERT_TRUE(heap_counter::installed());
    heap_counter::Region region;
    for (int i = 0; i < 1000; ++i) w.locate(0.4 + i * 1e-4, &p);
    region.stop();
    EXPECT_EQ(region.allocations(), 0) << region.sites();
}

TEST(EstimatorWorker, MissingModelIsInactiveAndSaysSo) {
    TrackingBuffer buf;
    WorkerOptions o;
    o.model_path = "/nonexistent/intentbody-model.safetensors";
    EstimatorWorker w(buf, o);
    feed(buf, 0.0, 0.3);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    EXPECT_EQ(w.status(), EstimatorWorker::Status::kInactive);
    AvatarPose p;
    EXPECT_FALSE(w.locate(0.2, &p));
    EXPECT_FALSE(p.active);
    EXPECT_EQ(p.confidence, 0.f);
}

TEST(EstimatorWorker, CorruptModelIsInactive) {
    const std::string path = std::string(INTENTBODY_BINARY_DIR) + "/corrupt_model_worker_test.safetensors";
    {
        std::ofstream f(path, std::ios::binary);
        f << "this is not a safetensors file";
    }
    TrackingBuffer buf;
    WorkerOptions o;
    o.model_path = path;
    EstimatorWorker w(buf, o);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    EXPECT_EQ(w.status(), EstimatorWorker::Status::kInactive);
}

TEST(EstimatorWorker, LostHeadTrackingMakesTheBodyInactive) {
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    feed_paced(buf, w, 0.0, 0.5);
    AvatarPose p;
    ASSERT_TRUE(w.locate(0.5, &p));
    EXPECT_TRUE(p.active);
    TrackingSample lost = seated_sample(0.52);
    lost.flags = kLeftValid | kRightValid;
    buf.push(lost);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    ASSERT_TRUE(w.locate(0.52, &p));
    EXPECT_FALSE(p.active);
    EXPECT_EQ(p.confidence, 0.f);
    // Input stopped long ago: stale, inactive.
    buf.push(seated_sample(0.54));
    ASSERT_TRUE(w.wait_until_idle(10.0));
    ASSERT_TRUE(w.locate(0.55, &p));
    EXPECT_TRUE(p.active);
    ASSERT_TRUE(w.locate(5.0, &p));
    EXPECT_FALSE(p.active);
}

TEST(EstimatorWorker, HeadLostInTheNewestInputIsInactiveBeforeTheWorkerReadsIt) {
    // A busy machine: the worker is behind the app. The app's next locate already says inactive.
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    feed_paced(buf, w, 0.0, 0.5);
    TrackingSample lost = seated_sample(0.52);
    lost.flags = kLeftValid | kRightValid;
    buf.push(lost);
    AvatarPose p;
    ASSERT_TRUE(w.locate(0.52, &p));  // at once, without waiting for the worker
    EXPECT_FALSE(p.active);
    EXPECT_EQ(p.confidence, 0.f);
    buf.push(seated_sample(0.53));
    ASSERT_TRUE(w.wait_until_idle(10.0));
    ASSERT_TRUE(w.locate(0.53, &p));
    EXPECT_TRUE(p.active);
}

TEST(EstimatorWorker, InputThatGoesBackInTimeRestartsTheBody) {
    // The runtime's clock went back 1 s (the layer's frame.cpp then samples on the new clock): the
    // body follows the new clock instead of holding the old clock's last frame.
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    feed_paced(buf, w, 0.0, 2.0);
    feed_paced(buf, w, 1.0, 1.5);
    AvatarPose p;
    ASSERT_TRUE(w.locate(1.49, &p));
    EXPECT_TRUE(p.active);
    EXPECT_LT(p.frame_time, 1.5);
    EXPECT_NEAR(p.time, 1.49, 0.05);
    EXPECT_TRUE(finite_pose(p));
}

TEST(EstimatorWorker, SkipsToTheNewestInputWhenBehind) {
    TrackingBuffer buf;
    feed(buf, 0.0, 3.0);  // 3 s already waiting when the worker starts
    EstimatorWorker w(buf, random_model_options());
    ASSERT_TRUE(w.wait_until_idle(10.0));
    EXPECT_GT(w.samples_skipped(), 200u);
    EXPECT_LT(w.frames_published(), 10u);  // it did not replay 3 s (90 frames) of backlog
    AvatarPose p;
    ASSERT_TRUE(w.locate(2.99, &p));
    EXPECT_TRUE(p.active);
}

// Config "deterministic": the same backlog is read whole (nothing skipped), and a locate right after
// each push, without waiting for the worker, serves what an idle worker would have served.
TEST(EstimatorWorker, DeterministicLocateWaitsForTheInputAndSkipsNothing) {
    WorkerOptions det = random_model_options();
    det.wait_for_input_s = 1.0;
    TrackingBuffer backlog;
    feed(backlog, 0.0, 3.0);
    EstimatorWorker behind(backlog, det);
    while (behind.status() == EstimatorWorker::Status::kLoading) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    AvatarPose p;
    ASSERT_TRUE(behind.locate(2.99, &p));
    EXPECT_EQ(behind.samples_skipped(), 0u);
    EXPECT_GE(behind.frames_published(), 80u);  // all 3 s at ~30 Hz
    EXPECT_TRUE(p.active);

    TrackingBuffer a, b;
    EstimatorWorker reference(a, random_model_options()), at_once(b, det);
    ASSERT_TRUE(reference.wait_until_idle(10.0));
    ASSERT_TRUE(at_once.wait_until_idle(10.0));
    for (double t = 0.0; t < 1.0; t += 1.0 / 90.0) {
        a.push(seated_sample(t));
        b.push(seated_sample(t));
        ASSERT_TRUE(reference.wait_until_idle(10.0));
        AvatarPose want, got;
        reference.locate(t, &want);
        at_once.locate(t, &got);  // no wait here: the worker's own
        ASSERT_EQ(want.frame_time, got.frame_time) << "at " << t;
        for (int j = 0; j < kNumAvatarJoints; ++j) ASSERT_EQ(want.p[j], got.p[j]) << "joint " << j << " at " << t;
    }
}

TEST(EstimatorWorker, SmoothingReducesJitter) {
    auto jitter = [](float smoothing) {
        TrackingBuffer buf;
        EstimatorWorker w(buf, random_model_options(smoothing));
        double sum = 0.0;
        int n = 0;
        Vector3f prev_v = Vector3f::Zero(), prev = Vector3f::Zero();
        w.wait_until_idle(10.0);
        for (int k = 0; k < 90; ++k) {  // 3 s, one model frame at a time so every frame is seen
            for (int i = 0; i < 3; ++i) buf.push(seated_sample((3 * k + i) / 90.0, 0.01f, 3));
            if (!w.wait_until_idle(10.0)) return -1.0;
            AvatarPose p;
            if (!w.locate((3 * k + 2) / 90.0, &p)) continue;
            const Vector3f x = p.p[kLeftHand];
            const Vector3f v = x - prev;
            if (k > 5) {
                sum += (v - prev_v).norm();
                ++n;
            }
            prev_v = v;
            prev = x;
        }
        return n ? sum / n : -1.0;
    };
    const double raw = jitter(0.f), smooth = jitter(0.8f);
    ASSERT_GT(raw, 0.0);
    ASSERT_GT(smooth, 0.0);
    EXPECT_LT(smooth, 0.7 * raw) << "raw " << raw << " smoothed " << smooth;
}

TEST(EstimatorWorker, LocatingFromTwoThreadsWhileFramesArrive) {
    TrackingBuffer buf;
    EstimatorWorker w(buf, random_model_options());
    std::atomic<bool> stop{false};
    std::atomic<int> bad{0}, located{0};
    auto reader = [&] {
        AvatarPose p;
        while (!stop.load()) {
            if (w.locate(1e9, &p)) {
                ++located;
                if (!finite_pose(p)) ++bad;
            }
        }
    };
    std::thread r1(reader), r2(reader);
    for (double t = 0.0; t < 1.0; t += 1.0 / 90.0) {
        buf.push(seated_sample(t));
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    ASSERT_TRUE(w.wait_until_idle(10.0));
    stop = true;
    r1.join();
    r2.join();
    EXPECT_GT(located.load(), 0);
    EXPECT_EQ(bad.load(), 0);
}

TEST(EstimatorWorker, SkeletonGenerationChangesWhenTheModelsSkeletonDiffers) {
    TrackingBuffer buf;
    WorkerOptions same = random_model_options();
    EstimatorWorker a(buf, same);
    ASSERT_TRUE(a.wait_until_idle(10.0));
    EXPECT_EQ(a.rig().generation, 1u);  // the model drives the default avatar: unchanged

    WorkerOptions other = random_model_options();
    other.model_source = [] {
        Model m = random_model(32, 5);
        m.skeleton = m.skeleton.scaled(1.1f);  // a taller avatar than the default
        return m;
    };
    EstimatorWorker b(buf, other);
    ASSERT_TRUE(b.wait_until_idle(10.0));
    EXPECT_EQ(b.rig().generation, 2u);
    // The first generation stays available (xrGetBodySkeletonHTC may ask for it): the default avatar.
    ASSERT_NE(b.rig(1), nullptr);
    EXPECT_EQ(b.rig(1)->generation, 1u);
    EXPECT_FLOAT_EQ(b.rig(1)->avatar.height(), a.rig().avatar.height());
    EXPECT_EQ(b.rig(2), &b.rig());
    EXPECT_EQ(b.rig(0), nullptr);
    EXPECT_EQ(b.rig(3), nullptr);
    EXPECT_EQ(a.rig(2), nullptr);
    EXPECT_GT(b.rig().avatar.height(), default_skeleton().height() * 1.05f);
    // The joint maps follow the new avatar: its T-pose head is higher.
    EXPECT_GT(b.rig().fb.rest_positions()[7].y(), a.rig().fb.rest_positions()[7].y() + 0.05f);
}

// "user_height_m": "auto": a 1.86 m user standing still, looking ahead, gets an avatar of their
// height (a new skeleton generation, the 1.70 m one kept for HTC) within a few seconds; a fixed
// height is never changed.
TEST(EstimatorWorker, AutoHeightPublishesTheMeasuredUsersSkeleton) {
    const float truth = 1.86f;
    const Skeleton user = default_skeleton().scaled_to_height(truth);
    const float head_y = rest_positions(user)[size_t(user.index_of("Head"))].y() + hmd_offset().y() * truth / default_skeleton().height();
    for (bool automatic : {true, false}) {
        SCOPED_TRACE(automatic ? "auto" : "fixed 1.70 m");
        TrackingBuffer buf;
        WorkerOptions o = random_model_options();
        o.estimator.seated = false;
        o.estimator.user_height_m = kDefaultUserHeightM;
        o.estimator.auto_height = automatic;
        EstimatorWorker w(buf, o);
        ASSERT_TRUE(w.wait_until_idle(10.0));
        const uint32_t before = w.rig().generation;
        EXPECT_NEAR(w.rig().avatar.height(), kDefaultUserHeightM, 1e-4f);
        int i = 0;
        for (double t = 0.0; t < 3.0; t += 1.0 / 90.0) {
            if (++i % 3 == 0) w.wait_until_idle(10.0);  // as an app would: the worker keeps up
            TrackingSample s;
            s.t = t;
            s.head.position = Vector3f(0.f, head_y + 0.002f * float(std::sin(7.0 * t)), 0.f);  // a still user breathes
            s.left.position = Vector3f(-0.25f, 0.95f, -0.1f);
            s.right.position = Vector3f(0.25f, 0.95f, -0.1f);
            s.flags = kAllValid;
            buf.push(s);
        }
        ASSERT_TRUE(w.wait_until_idle(10.0));
        if (!automatic) {
            EXPECT_EQ(w.rig().generation, before);
            EXPECT_NEAR(w.rig().avatar.height(), kDefaultUserHeightM, 1e-4f);
            continue;
        }
        EXPECT_EQ(w.rig().generation, before + 1);
        EXPECT_NEAR(w.rig().avatar.height(), truth, 0.01f);
        ASSERT_NE(w.rig(before), nullptr);
        EXPECT_NEAR(w.rig(before)->avatar.height(), kDefaultUserHeightM, 1e-4f);
        AvatarPose p;
        ASSERT_TRUE(w.locate(2.9, &p));
        EXPECT_TRUE(finite_pose(p));
    }
}

TEST(EstimatorWorker, StandingDirectPutsTheHandsOnTheControllers) {
    TrackingBuffer buf;
    WorkerOptions o = random_model_options();
    o.estimator.seated = false;
    EstimatorWorker w(buf, o);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    feed_paced(buf, w, 0.0, 1.0);
    AvatarPose p;
    ASSERT_TRUE(w.locate(0.0, &p));
    const double t = p.frame_time;
    ASSERT_TRUE(w.locate(t, &p));
    // The input that produced the newest frame is the last pushed sample at or before it.
    TrackingSample last;
    ASSERT_TRUE(buf.latest(&last));
    const Skeleton& s = w.rig().avatar;
    int reached = 0;
    const float scale = s.height() / default_skeleton().height();
    for (auto [hand, fore, arm, target] :
         {std::tuple{kLeftHand, kLeftForeArm, kLeftArm, wrist_target(last.left, true, scale)},
          std::tuple{kRightHand, kRightForeArm, kRightArm, wrist_target(last.right, false, scale)}}) {
        const float reach = s.offsets[fore].norm() + s.offsets[hand].norm();
        if ((target - p.p[arm]).norm() < reach - 0.01f) {
            EXPECT_LT((p.p[hand] - target).norm(), 0.03f) << "hand " << hand;
            ++reached;
        } else {  // out of reach: the arm is straight and points at the controller
            EXPECT_NEAR((p.p[hand] - p.p[arm]).norm(), reach, 0.01f);
        }
        // Bone lengths are kept.
        EXPECT_NEAR((p.p[fore] - p.p[arm]).norm(), s.offsets[fore].norm(), 1e-3f);
        EXPECT_NEAR((p.p[hand] - p.p[fore]).norm(), s.offsets[hand].norm(), 1e-3f);
    }
    (void)reached;  // with a random model the scripted controllers may be out of reach
}

// Issue 20, "rubber arms": whatever time an app asks for (between the two published frames, or
// extrapolated up to 50 ms past the newest), every bone of the located body keeps its length.
// Lerping each joint's position apart shortens a bone that turns between two frames and, past
// the newest frame, stretches it; the controllers here sweep fast (a 1.5 Hz circle of 30 cm).
TEST(EstimatorWorker, BonesKeepTheirLengthsAtAnyLocateTime) {
    TrackingBuffer buf;
    WorkerOptions o = random_model_options();
    o.estimator.seated = false;
    EstimatorWorker w(buf, o);
    ASSERT_TRUE(w.wait_until_idle(10.0));
    const Skeleton& s = w.rig().avatar;
    float worst = 0.f;
    int located = 0;
    for (int k = 0; k < 90; ++k) {
        const double t = k / 90.0;
        const float a = float(2.0 * std::numbers::pi * 1.5 * t);
        TrackingSample smp;
        smp.t = t;
        smp.head.position = Vector3f(0.f, 1.6f, 0.f);
        smp.head.orientation = Quaternionf::Identity();
        smp.left.position = Vector3f(-0.3f + 0.3f * std::cos(a), 1.2f + 0.3f * std::sin(a), -0.35f);
        smp.right.position = Vector3f(0.3f - 0.3f * std::cos(a), 1.2f - 0.3f * std::sin(a), -0.35f);
        smp.left.orientation = smp.right.orientation = Quaternionf(Eigen::AngleAxisf(a, Vector3f::UnitZ()));
        smp.flags = kAllValid;
        buf.push(smp);
        if (k % 3 != 2) continue;
        ASSERT_TRUE(w.wait_until_idle(10.0));
        AvatarPose newest;
        if (!w.locate(0.0, &newest)) continue;
        for (double dt = -0.04; dt <= 0.05; dt += 0.005) {
            AvatarPose p;
            ASSERT_TRUE(w.locate(newest.frame_time + dt, &p));
            ++located;
            for (int j = 1; j < s.size(); ++j)
                worst = std::max(worst, std::fabs((p.p[j] - p.p[s.parents[j]]).norm() - s.offsets[j].norm()));
        }
    }
    std::printf("located %d times; largest bone length change %.4f cm\n", located, 100.f * worst);
    EXPECT_GT(located, 300);
    EXPECT_LT(worst, 0.001f);
}

// A user's adaptation (config "adaptation"): absent at first, then written while the body runs,
// replaced by a bad file, then removed. Each good change is applied within the poll interval
// without the body going inactive or restarting; a bad file changes nothing; every change is
// logged once.
TEST(EstimatorWorker, PicksUpAnAdaptationWhileRunning) {
    const std::string dir = std::string(INTENTBODY_BINARY_DIR) + "/worker-adaptation-test";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/user.adapt.safetensors", log = dir + "/log.txt";
    std::filesystem::remove(path);
    std::filesystem::remove(log);
    ASSERT_TRUE(log_set_file(log));
    const Model base = random_model(32, 5);
    WorkerOptions o = random_model_options();
    o.adaptation_path = path;
    o.adaptation_poll_s = 0.02;
    TrackingBuffer buf;
    EstimatorWorker w(buf, o);
    double t = 0.0;
    // Runs the app on for `seconds` and returns the pose at its end.
    auto run_for = [&](double seconds) {
        const double end = t + seconds;
        feed_paced(buf, w, t, end);
        t = end;
        AvatarPose p;
        EXPECT_TRUE(w.locate(t - 0.02, &p));
        EXPECT_TRUE(p.active);
        return p;
    };
    const AvatarPose before = run_for(0.5);
    EXPECT_EQ(w.adaptation_changes(), 0u);
    const uint64_t frames_before = w.frames_published();

    // The adaptation: every joint rotation fixed at the model's output mean (readout weights 0).
    Adaptation a;
    a.weights = adapted_weights(base);
    a.weights.pose.weight.setZero();
    a.weights.pose.bias.setZero();
    a.base_fingerprint = model_fingerprint(base);
    save_adaptation(path, a);
    run_for(0.3);
    for (int i = 0; i < 20 && w.adaptation_changes() < 1; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        run_for(0.05);
    }
    ASSERT_EQ(w.adaptation_changes(), 1u);
    // A pose wholly after the change (the last run may have been estimated partly before it: a
    // busy machine's worker polls late).
    const AvatarPose after = run_for(0.1);
    EXPECT_EQ(w.status(), EstimatorWorker::Status::kActive);
    EXPECT_GT(w.frames_published(), frames_before);
    const AvatarPose later = run_for(0.3);
    // The spine's rotation relative to the hips no longer moves with the input: the readout is constant.
    auto spine_rel = [](const AvatarPose& p) { return p.q[kHips].conjugate() * p.q[kSpine]; };
    EXPECT_LT(spine_rel(after).angularDistance(spine_rel(later)), 1e-3f);
    EXPECT_GT(spine_rel(before).angularDistance(spine_rel(later)), 1e-3f);

    // A bad file changes nothing; the body runs on. Written beside and renamed over, as
    // save_adaptation does, so the worker never sees it half-written (an empty file would be a
    // second bad file, logged again).
    {
        std::ofstream f(path + ".tmp", std::ios::binary | std::ios::trunc);
        f << "not an adaptation";
    }
    std::filesystem::rename(path + ".tmp", path);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the worker polls every 20 ms of wall time
    run_for(0.3);
    EXPECT_EQ(w.adaptation_changes(), 1u);
    EXPECT_EQ(w.status(), EstimatorWorker::Status::kActive);
    // Removed: back to the model's own weights.
    std::filesystem::remove(path);
    for (int i = 0; i < 20 && w.adaptation_changes() < 2; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        run_for(0.05);
    }
    EXPECT_EQ(w.adaptation_changes(), 2u);
    const AvatarPose base_again = run_for(0.3);
    EXPECT_TRUE(base_again.active);
    log_set_file("");
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto count = [&](const std::string& what) {
        int n = 0;
        for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("no adaptation at '" + path + "' yet"), 1) << text;
    EXPECT_EQ(count("adaptation '" + path + "' applied"), 1) << text;
    EXPECT_EQ(count("adaptation not applied, the previous one stays: " + path + ": "), 1) << text;
    EXPECT_EQ(count("adaptation '" + path + "' removed"), 1) << text;
}

// Mode "auto": both models loaded, the body active from the first frames, and each change of
// mode (the headset at seated height, then at standing height) logged once.
TEST(EstimatorWorker, AutoModeFollowsTheHeadsetsHeight) {
    const std::string dir = std::string(INTENTBODY_BINARY_DIR) + "/worker-auto-test";
    std::filesystem::create_directories(dir);
    const std::string log = dir + "/log.txt";
    std::filesystem::remove(log);
    ASSERT_TRUE(log_set_file(log));
    WorkerOptions o = random_model_options();
    o.auto_mode = true;
    o.standing_model_source = [] { return random_model(32, 6); };
    TrackingBuffer buf;
    EstimatorWorker w(buf, o);
    feed_paced(buf, w, 0.0, 2.0);  // seated_sample: the headset at 1.2 m (the 1.75 m avatar's seated height)
    ASSERT_EQ(w.status(), EstimatorWorker::Status::kActive);
    AvatarPose p;
    ASSERT_TRUE(w.locate(1.95, &p));
    EXPECT_TRUE(p.active);
    int i = 0;
    for (double t = 2.0; t < 4.0; t += 1.0 / 90.0) {  // stood up: the headset at 1.61 m
        TrackingSample s = seated_sample(t);
        s.head.position.y() = 1.61f;
        s.left.position.y() += 0.41f;
        s.right.position.y() += 0.41f;
        buf.push(s);
        if (++i % 3 == 0) w.wait_until_idle(10.0);
    }
    w.wait_until_idle(10.0);
    ASSERT_TRUE(w.locate(3.95, &p));
    EXPECT_TRUE(p.active);
    EXPECT_GT(p.p[kHead].y(), 1.4f);  // the standing body, its head under the headset
    log_set_file("");
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("auto: seated-intent or standing-direct"), std::string::npos) << text;
    const size_t sits = text.find("the user sits: seated-intent"), stands = text.find("the user stands: standing-direct");
    EXPECT_NE(sits, std::string::npos) << text;
    EXPECT_NE(stands, std::string::npos) << text;
    EXPECT_LT(sits, stands) << text;
    EXPECT_EQ(text.find("the user sits", sits + 1), std::string::npos) << text;  // once each
}

// The live view (config "live_view"): each published body goes out as one datagram with the
// tracked head and hands that made it, their orientations and time (what `view --live` draws and
// `calibrate --guide` records).
TEST(EstimatorWorker, LiveViewSendsEachBodyWithTheInputThatMadeIt) {
    constexpr unsigned short kPort = 47813;  // not the viewer tests' port
    const int sock = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    ASSERT_GE(sock, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(kPort);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "UDP 127.0.0.1:" << kPort << " is taken";
    TrackingBuffer buf;
    WorkerOptions o = random_model_options();
    o.live_port = kPort;
    o.live_app = "live-test";
    {
        EstimatorWorker w(buf, o);
        ASSERT_TRUE(w.wait_until_idle(10.0));
        feed_paced(buf, w, 0.0, 1.0);
    }
    int packets = 0;
    uint32_t last_seq = 0;
    for (LivePacket p; ::recv(sock, &p, sizeof p, 0) == ssize_t(sizeof p);) {
        ++packets;
        ASSERT_EQ(p.magic, kLiveMagic);
        ASSERT_EQ(p.version, kLiveVersion);
        EXPECT_STREQ(p.app, "live-test");
        EXPECT_GT(p.seq, last_seq);
        last_seq = p.seq;
        // The input that made the body: one of the samples fed, at its own time.
        const TrackingSample s = seated_sample(p.tracked_t, 0.f, 3);
        EXPECT_LT(std::abs(p.tracked_t - p.t), 1.0 / 30.0 + 1e-6);  // the newest input at the body's model frame
        const Pose* parts[3] = {&s.head, &s.left, &s.right};
        for (int k = 0; k < 3; ++k) {
            EXPECT_LT((Vector3f(p.tracked[k][0], p.tracked[k][1], p.tracked[k][2]) - parts[k]->position).norm(), 1e-4f) << k;
            const Quaternionf q(p.tracked_q[k][3], p.tracked_q[k][0], p.tracked_q[k][1], p.tracked_q[k][2]);
            EXPECT_LT(q.angularDistance(parts[k]->orientation), 1e-4f) << k;
        }
        EXPECT_EQ(p.flags, kAllValid);
    }
    ::close(sock);
    EXPECT_GE(packets, 25) << "bodies sent in 1 s at the model's 30 Hz";
}
