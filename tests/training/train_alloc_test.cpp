// A training step allocates nothing per frame or per time step once the trainer's buffers are
// sized: its allocation count does not grow with the chunk length, and the extra loss terms (FK
// position, velocity) add none. The C allocator is replaced by tests/support/heap_counter.cpp,
// which counts the calling thread, so the trainer runs on one thread here.
#include <gtest/gtest.h>

#include "support/heap_counter.h"
#include "estimator/pose_codec.h"
#include "training/train_lstm.h"
#include "support/train_helpers.h"

namespace intentbody {
namespace {

using namespace train_test;

long allocations_per_step(bool with_extras, RotationRep rep, int steps) {
    const int in = 4, B = 6, out = pose_dims(rep, default_skeleton().size());
    NetworkWeights net = small_net(in, 8, 1, out, 7);
    LstmTrainer trainer(net, AdamOptions{}, 1);
    if (with_extras) {
        ExtraLosses e;
        e.fk_weight = 2.f;
        e.velocity_weight = 1.f;
        e.skeleton = default_skeleton();
        e.rotation = rep;
        trainer.set_extra_losses(e);
    }
    const SequenceChunk chunk = random_chunk(in, out, steps, B, 8, true);
    NetworkWeights grad = zeros_like(net);
    StreamState s = zero_state(net, B);
    trainer.loss_and_gradient(chunk, s, &grad);  // sizes every buffer
    heap_counter::Region region;
    trainer.loss_and_gradient(chunk, s, &grad);
    region.stop();
    return region.allocations();
}

TEST(TrainAlloc, NoAllocationPerFrameWithOrWithoutTheExtraTerms) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    if (!heap_counter::installed()) GTEST_SKIP() << "the counting C allocator is not in use on this platform";
    const long reference = allocations_per_step(false, RotationRep::kAxisAngle, 4);
    for (RotationRep rep : {RotationRep::kAxisAngle, RotationRep::kSixD})
        for (int steps : {4, 32}) {
            const long base = allocations_per_step(false, rep, steps);
            const long extra = allocations_per_step(true, rep, steps);
            std::printf("%s, %d steps x 6 streams: %ld allocations per step without the terms, %ld with\n",
                        rep == RotationRep::kSixD ? "6-D" : "axis-angle", steps, base, extra);
            EXPECT_EQ(extra, base);
            EXPECT_EQ(base, reference) << "allocations grow with the chunk length";
        }
}

TEST(TrainAlloc, CounterSeesAnAllocation) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    if (!heap_counter::installed()) GTEST_SKIP() << "the counting C allocator is not in use on this platform";
    heap_counter::Region region;
    Eigen::VectorXf v(1000);
    v.setZero();
    region.stop();
    EXPECT_GE(region.allocations(), 1);
}

}  // namespace
}  // namespace intentbody
