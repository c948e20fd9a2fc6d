// The trainer's gradients against finite differences, truncated-BPTT state carry, thread-split
// equivalence, determinism, and that Adam actually learns a task that needs memory.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/network.h"
#include "training/train_lstm.h"
#include "training/train_rng.h"
#include "support/train_helpers.h"

namespace intentbody {
namespace {

using namespace train_test;

TEST(TrainLstm, GradientMatchesFiniteDifferences) {
    const int in = 4, H = 5, out = 3, T = 7, B = 3;
    NetworkWeights net = small_net(in, H, 2, out, 11);
    const SequenceChunk chunk = random_chunk(in, out, T, B, 12, true);
    const StreamState s0 = random_state(net, B, 13);
    LstmTrainer trainer(net, AdamOptions{}, 2);
    NetworkWeights grad = zeros_like(net);
    StreamState s = s0;
    trainer.loss_and_gradient(chunk, s, &grad);

    auto params = trainable_tensors(net);
    auto grads = trainable_tensors(grad);
    const float eps = 2e-3f;
    int checked = 0;
    double worst = 0.0;
    for (size_t k = 0; k < params.size(); ++k)
        for (Eigen::Index i = 0; i < params[k].size; ++i) {
            float& p = params[k].data[i];
            const float saved = p;
            p = saved + eps;
            StreamState sp = s0;
            const double lp = trainer.loss_and_gradient(chunk, sp, nullptr);
            p = saved - eps;
            StreamState sm = s0;
            const double lm = trainer.loss_and_gradient(chunk, sm, nullptr);
            p = saved;
            const double fd = (lp - lm) / (2.0 * eps);
            const double an = grads[k].data[i];
            const double err = std::abs(fd - an) / (1e-3 + std::abs(fd) + std::abs(an));
            worst = std::max(worst, err);
            EXPECT_LT(err, 2e-2) << "tensor " << k << " element " << i << ": analytic " << an << ", numeric " << fd;
            ++checked;
        }
    EXPECT_GT(checked, 400);
    std::printf("gradient check: %d parameters, worst relative error %.2e\n", checked, worst);
}

// The whole gradient along a random direction: the aggregate derivative is large, so float
// rounding in the difference quotient is small beside it and the tolerance can be tight.
TEST(TrainLstm, DirectionalDerivativeMatches) {
    const int in = 6, H = 9, out = 4, T = 8, B = 4;
    NetworkWeights net = small_net(in, H, 2, out, 51);
    const SequenceChunk chunk = random_chunk(in, out, T, B, 52, true);
    const StreamState s0 = random_state(net, B, 53);
    LstmTrainer trainer(net, AdamOptions{}, 2);
    NetworkWeights grad = zeros_like(net);
    StreamState s = s0;
    trainer.loss_and_gradient(chunk, s, &grad);
    expect_directional_derivative(net, grad, 54, [&] {
        StreamState st = s0;
        return trainer.loss_and_gradient(chunk, st, nullptr);
    }, 2e-3);
}

TEST(TrainLstm, ChunksCarryStateExactlyAsOneLongChunk) {
    const int in = 3, H = 6, out = 2, B = 2;
    NetworkWeights net = small_net(in, H, 2, out, 21);
    SequenceChunk whole = random_chunk(in, out, 10, B, 22, true);
    LstmTrainer trainer(net, AdamOptions{}, 1);
    StreamState s = zero_state(net, B);
    trainer.loss_and_gradient(whole, s, nullptr);
    const Eigen::MatrixXf expected = trainer.last_outputs();
    StreamState s2 = zero_state(net, B);
    for (int part = 0; part < 2; ++part) {
        SequenceChunk c;
        c.steps = 5;
        c.batch = B;
        c.inputs = whole.inputs.middleCols(part * 5 * B, 5 * B);
        c.targets = whole.targets.middleCols(part * 5 * B, 5 * B);
        c.reset.assign(whole.reset.begin() + part * 5 * B, whole.reset.begin() + (part + 1) * 5 * B);
        trainer.loss_and_gradient(c, s2, nullptr);
        EXPECT_LT((trainer.last_outputs() - expected.middleCols(part * 5 * B, 5 * B)).cwiseAbs().maxCoeff(), 1e-5f);
    }
    for (int l = 0; l < 2; ++l) EXPECT_LT((s.h[l] - s2.h[l]).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(TrainLstm, ThreadSplitGivesTheSameGradient) {
    const int in = 5, H = 8, out = 4, T = 6, B = 7;
    NetworkWeights net = small_net(in, H, 1, out, 31);
    const SequenceChunk chunk = random_chunk(in, out, T, B, 32, true);
    NetworkWeights g1 = zeros_like(net), g2 = zeros_like(net);
    StreamState s1 = random_state(net, B, 33), s2 = s1;
    LstmTrainer one(net, AdamOptions{}, 1), two(net, AdamOptions{}, 2);
    const double l1 = one.loss_and_gradient(chunk, s1, &g1);
    const double l2 = two.loss_and_gradient(chunk, s2, &g2);
    EXPECT_NEAR(l1, l2, 1e-6 * std::abs(l1));
    auto a = trainable_tensors(g1), b = trainable_tensors(g2);
    for (size_t k = 0; k < a.size(); ++k)
        for (Eigen::Index i = 0; i < a[k].size; ++i) EXPECT_NEAR(a[k].data[i], b[k].data[i], 1e-5f);
    EXPECT_LT((s1.h[0] - s2.h[0]).cwiseAbs().maxCoeff(), 1e-6f);
}

// Target = the input two steps ago: impossible without the recurrent state.
SequenceChunk delay_task(int T, int B, TrainRng& rng) {
    SequenceChunk c;
    c.steps = T;
    c.batch = B;
    c.inputs.resize(1, T * B);
    c.targets.resize(1, T * B);
    c.reset.assign(T * B, 0);
    for (int b = 0; b < B; ++b) c.reset[b] = 1;
    c.weight = Eigen::VectorXf::Ones(T * B);
    for (int t = 0; t < T; ++t)
        for (int b = 0; b < B; ++b) {
            c.inputs(0, t * B + b) = rng.uniform(-1.f, 1.f);
            c.targets(0, t * B + b) = t >= 2 ? c.inputs(0, (t - 2) * B + b) : 0.f;
            if (t < 2) c.weight[t * B + b] = 0.f;
        }
    return c;
}

double train_delay(uint64_t seed, int steps, NetworkWeights* out_net) {
    NetworkWeights net = init_network(1, 16, 1, 1, seed);
    AdamOptions opt;
    opt.learning_rate = 1e-2f;
    LstmTrainer trainer(net, opt, 2);
    TrainRng rng(seed);
    double loss = 0.0;
    for (int i = 0; i < steps; ++i) {
        SequenceChunk c = delay_task(12, 16, rng);
        StreamState s = zero_state(net, 16);
        loss = trainer.train_step(c, s);
    }
    if (out_net) *out_net = net;
    return loss;
}

TEST(TrainLstm, AdamLearnsATaskThatNeedsMemory) {
    TrainRng rng(5);
    NetworkWeights net = init_network(1, 16, 1, 1, 5);
    LstmTrainer probe(net, AdamOptions{}, 1);
    SequenceChunk c = delay_task(12, 16, rng);
    StreamState s = zero_state(net, 16);
    const double before = probe.loss_and_gradient(c, s, nullptr);
    const double after = train_delay(5, 300, nullptr);
    std::printf("delay task: loss %.4f before, %.4f after 300 steps\n", before, after);
    EXPECT_LT(after, 0.1 * before);
}

TEST(TrainLstm, SameSeedSameWeights) {
    NetworkWeights a, b;
    train_delay(9, 20, &a);
    train_delay(9, 20, &b);
    auto ta = trainable_tensors(a), tb = trainable_tensors(b);
    for (size_t k = 0; k < ta.size(); ++k)
        for (Eigen::Index i = 0; i < ta[k].size; ++i) ASSERT_EQ(ta[k].data[i], tb[k].data[i]);
}

TEST(TrainLstm, ClippingBoundsTheUpdate) {
    NetworkWeights net = small_net(3, 4, 1, 2, 41);
    const NetworkWeights before = net;
    AdamOptions opt;
    opt.clip_norm = 1e-3f;
    LstmTrainer trainer(net, opt, 1);
    SequenceChunk c = random_chunk(3, 2, 5, 2, 42, false);
    StreamState s = zero_state(net, 2);
    trainer.train_step(c, s);
    EXPECT_GT(trainer.last_gradient_norm(), 1e-3);
    // Adam's first step moves each weight by about lr regardless of the gradient scale.
    EXPECT_LT((net.fc.weight - before.fc.weight).cwiseAbs().maxCoeff(), 1.01e-3f * 1.0f + 1e-6f);
    EXPECT_GT((net.fc.weight - before.fc.weight).cwiseAbs().maxCoeff(), 0.5e-3f);
}

TEST(TrainLstm, RenormaliseKeepsTheFunctionAndDropsInputsTheStartNeverSawMove) {
    NetworkWeights start = small_net(3, 6, 1, 2, 5);
    start.in_mean(2) = 0.5f;
    start.in_std(2) = 1e-3f;  // the start's data held input 2 still: its std is at the floor
    TrainRng rng(9);
    Eigen::MatrixXf inputs(3, 400), targets(2, 400);
    for (Eigen::Index c = 0; c < inputs.cols(); ++c) {
        for (int r = 0; r < 3; ++r) inputs(r, c) = 2.f + 3.f * float(r) + (1.f + float(r)) * rng.normal();
        for (int r = 0; r < 2; ++r) targets(r, c) = -1.f + 4.f * rng.normal();
        targets(1, c) = 0.25f;  // the new data hold output 1 still
    }
    NetworkWeights tuned = start;
    renormalise(tuned, inputs, targets);
    NetworkWeights fresh = start;
    set_normalisation(fresh, inputs, targets);
    EXPECT_EQ(tuned.in_mean, fresh.in_mean);
    EXPECT_EQ(tuned.out_std(0), fresh.out_std(0));
    EXPECT_EQ(fresh.out_std(1), 1e-3f);
    EXPECT_EQ(tuned.out_std(1), start.out_std(1));  // not the floor: the start's motion there keeps its scale
    EXPECT_EQ(tuned.lstm[0].w_ih.col(2).norm(), 0.f);
    EXPECT_GT(tuned.lstm[0].w_ih.col(0).norm(), 0.f);

    // Where input 2 sits at the start's mean, as in the start's data, both compute the same.
    LstmNetwork a(start), b(tuned);
    double worst = 0.0;
    for (int t = 0; t < 20; ++t) {
        const float x[3] = {inputs(0, t), inputs(1, t), 0.5f};
        float ya[2], yb[2];
        a.step(x, ya);
        b.step(x, yb);
        for (int k = 0; k < 2; ++k) worst = std::max(worst, double(std::abs(ya[k] - yb[k])) / (1.0 + std::abs(ya[k])));
    }
    EXPECT_LT(worst, 1e-5);
}

TEST(TrainLstm, RejectsMismatchedChunks) {
    NetworkWeights net = init_network(3, 4, 1, 2, 1);
    LstmTrainer trainer(net, AdamOptions{}, 1);
    SequenceChunk c = random_chunk(4, 2, 5, 2, 2, false);
    StreamState s = zero_state(net, 2);
    EXPECT_THROW(trainer.loss_and_gradient(c, s, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace intentbody
