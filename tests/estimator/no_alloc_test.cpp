// Per-frame paths must not allocate: the calling thread's allocations are counted
// (tests/support/heap_counter.h) around the checked calls.
#include <gtest/gtest.h>

#include "estimator/estimator.h"
#include "estimator/rotation.h"
#include "support/heap_counter.h"
#include "training/random_model.h"

using namespace intentbody;

namespace {
struct Count {
    heap_counter::Region region;
    long n() const { return region.allocations(); }
};

TrackingSample sample(double t, uint32_t flags = kAllValid) {
    TrackingSample s;
    s.t = t;
    s.head.position = Eigen::Vector3f(0, 1.2f, 0);
    s.head.orientation = yaw_quat(float(0.3 * std::sin(t)));
    s.left.position = Eigen::Vector3f(-0.3f, 1.f + 0.1f * float(std::sin(3 * t)), -0.3f);
    s.right.position = Eigen::Vector3f(0.3f, 1.f, -0.3f);
    s.flags = flags;
    return s;
}
}  // namespace

TEST(NoAllocation, CounterWorks) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    Count c;
    auto* v = new std::vector<int>(100);
    delete v;
    EXPECT_GE(c.n(), 2);
}

TEST(NoAllocation, NetworkStep) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    for (KernelLevel level : supported_kernel_levels())
        for (WeightStorage st : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8}) {
            const Model m = random_model(64, 1, 2);
            LstmNetwork net(m.pose, st, level);
            std::vector<float> in(30, 0.2f), out(75);
            Count c;
            for (int k = 0; k < 10; ++k) net.step(in.data(), out.data());
            net.reset();
            net.step(in.data(), out.data());
            EXPECT_EQ(c.n(), 0) << kernel_name(level) << " " << storage_name(st);
        }
}

TEST(NoAllocation, EstimatorPushIncludingGapsAndRestarts) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    for (RotationRep rep : {RotationRep::kAxisAngle, RotationRep::kSixD}) {
        EstimatorOptions opt;
        opt.seated = rep == RotationRep::kAxisAngle;
        Estimator est(random_model(32, 2, 1, rep, rep == RotationRep::kSixD ? "paper30+ori" : "paper30"), opt);
        BodyFrame f;
        int frames = 0;
        Count c;
        for (int k = 0; k < 600; ++k) {
            const double t = k / 90.0 + (k > 300 ? 2.0 : 0.0);  // a 2 s gap: restart
            const uint32_t flags = (k % 50 < 10) ? uint32_t(kHeadValid) : uint32_t(kAllValid);  // hands drop out
            frames += est.push(sample(t, flags), &f);
        }
        est.reset();
        frames += est.push(sample(100.0), &f);
        EXPECT_EQ(c.n(), 0);
        EXPECT_GT(frames, 150);
    }
}

TEST(NoAllocation, EstimatorPushAllOtherFramesAndRootOutputs) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    // The variants the test above does not reach: the 46-D features in the head-following and room
    // frames, a seat_offset root, a standing body following the head with a time constant, and
    // push_all's several frames per sample (a 0.5 s hitch).
    for (FeatureFrame frame : {FeatureFrame::kHead, FeatureFrame::kRoom}) {
        Model m = random_model(32, 3, 1, RotationRep::kSixD, "paper30+ori+seat");
        m.meta.feature_frame = frame;
        m.meta.root_output = frame == FeatureFrame::kHead ? RootOutput::kSeatOffset : RootOutput::kStep;
        EstimatorOptions opt;
        opt.seated = frame == FeatureFrame::kRoom;
        opt.head_follow_s = 0.3f;
        opt.head_follow_vertical = false;
        Estimator est(m, opt);
        BodyFrame frames[Estimator::kMaxFramesPerPush];
        int produced = 0;
        Count c;
        for (int k = 0; k < 400; ++k) produced += est.push_all(sample(k / 72.0 + (k > 200 ? 0.5 : 0.0)), frames);
        EXPECT_EQ(c.n(), 0);
        EXPECT_GT(produced, 150);
    }
}
