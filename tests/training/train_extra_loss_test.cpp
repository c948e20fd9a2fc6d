// The trainer's optional FK-position and velocity loss terms (train_lstm.h ExtraLosses): gradients
// against finite differences, values against an independent computation, weights 0 = exactly the
// MSE trainer, thread split, configuration errors, and a whole (tiny) training run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/toy_dataset.h"
#include "estimator/pose_codec.h"
#include "training/train_lstm.h"
#include "training/train_model.h"
#include "training/train_rng.h"
#include "support/train_helpers.h"

namespace intentbody {
namespace {

using namespace train_test;

ExtraLosses extras(float fk, float velocity, RotationRep rep = RotationRep::kAxisAngle, int fk_anchor = -1) {
    ExtraLosses e;
    e.fk_weight = fk;
    e.fk_anchor = fk_anchor;
    e.velocity_weight = velocity;
    e.skeleton = default_skeleton();
    e.rotation = rep;
    return e;
}

int pose_out(RotationRep rep) { return pose_dims(rep, default_skeleton().size()); }

// A pose-shaped network (output = a pose vector of the default skeleton), small otherwise.
NetworkWeights pose_net(RotationRep rep, int in, int H, int layers, uint64_t seed) {
    NetworkWeights net = small_net(in, H, layers, pose_out(rep), seed);
    // Outputs of order 1 rad, like a pose network's, not the test helper's wide range.
    net.out_std = net.out_std.cwiseMin(0.8f);
    return net;
}

void expect_gradient_matches(RotationRep rep, const ExtraLosses& ex, uint64_t seed, bool every_parameter) {
    const int in = 4, H = 5, T = 6, B = 3;
    NetworkWeights net = pose_net(rep, in, H, 1, seed);
    const SequenceChunk chunk = random_chunk(in, pose_out(rep), T, B, seed + 1, true);
    const StreamState s0 = random_state(net, B, seed + 2);
    LstmTrainer trainer(net, AdamOptions{}, 2);
    trainer.set_extra_losses(ex);
    NetworkWeights grad = zeros_like(net);
    StreamState s = s0;
    trainer.loss_and_gradient(chunk, s, &grad);
    if (ex.fk_weight > 0) {
        EXPECT_GT(trainer.last_loss_terms().fk_m2, 1e-3);
    }
    if (ex.velocity_weight > 0) {
        EXPECT_GT(trainer.last_loss_terms().velocity, 1e-3);
    }
    auto loss_at = [&] {
        StreamState st = s0;
        return trainer.loss_and_gradient(chunk, st, nullptr);
    };
    auto params = trainable_tensors(net), grads = trainable_tensors(grad);
    if (every_parameter) {
        // The loss here is ~3 (float rounding ~1e-7 of it): a wider step and an absolute floor keep
        // that noise out of the tiny per-parameter derivatives; the directional check below is tight.
        const float eps = 5e-3f;
        double worst = 0.0;
        int checked = 0;
        for (size_t k = 0; k < params.size(); ++k)
            for (Eigen::Index i = 0; i < params[k].size; ++i) {
                float& p = params[k].data[i];
                const float saved = p;
                p = saved + eps;
                const double lp = loss_at();
                p = saved - eps;
                const double lm = loss_at();
                p = saved;
                const double fd = (lp - lm) / (2.0 * eps), an = grads[k].data[i];
                const double err = std::abs(fd - an) / (3e-3 + std::abs(fd) + std::abs(an));
                worst = std::max(worst, err);
                EXPECT_LT(err, 2e-2) << "tensor " << k << " element " << i << ": analytic " << an << ", numeric " << fd;
                ++checked;
            }
        std::printf("extra-loss gradient check (%s, fk %.1f, velocity %.1f): %d parameters, worst %.2e\n",
                    rep == RotationRep::kSixD ? "6-D" : "axis-angle", ex.fk_weight, ex.velocity_weight, checked, worst);
    }
    // The whole gradient along a random direction, with a tight tolerance.
    expect_directional_derivative(net, grad, seed + 3, loss_at, 3e-3);
}

TEST(TrainExtraLoss, FkGradientMatchesFiniteDifferences) {
    expect_gradient_matches(RotationRep::kAxisAngle, extras(2.f, 0.f), 100, false);
    expect_gradient_matches(RotationRep::kSixD, extras(2.f, 0.f, RotationRep::kSixD), 110, false);
}

TEST(TrainExtraLoss, HeadAnchoredFkGradientMatchesFiniteDifferences) {
    const int head = default_skeleton().index_of("Head");
    ASSERT_GT(head, 0);
    expect_gradient_matches(RotationRep::kAxisAngle, extras(2.f, 0.f, RotationRep::kAxisAngle, head), 150, true);
    expect_gradient_matches(RotationRep::kSixD, extras(2.f, 0.f, RotationRep::kSixD, head), 160, false);
}

TEST(TrainExtraLoss, VelocityGradientMatchesFiniteDifferences) {
    expect_gradient_matches(RotationRep::kAxisAngle, extras(0.f, 1.5f), 120, false);
}

TEST(TrainExtraLoss, CombinedGradientMatchesEveryParameter) {
    expect_gradient_matches(RotationRep::kAxisAngle, extras(1.5f, 0.8f), 130, true);
    expect_gradient_matches(RotationRep::kSixD, extras(1.5f, 0.8f, RotationRep::kSixD), 140, true);
}

// Readout dropout: a call with a gradient drops units, one without does not; repeating a call
// without a step repeats the mask (so the gradient can be checked against finite differences of
// the same masked loss); p = 0 is exactly the plain trainer.
TEST(TrainDropout, MasksOnlyTrainingCallsAndItsGradientIsExact) {
    const RotationRep rep = RotationRep::kAxisAngle;
    const int in = 4, T = 5, B = 3;
    NetworkWeights net = pose_net(rep, in, 6, 1, 500);
    const SequenceChunk chunk = random_chunk(in, pose_out(rep), T, B, 501, true);
    const StreamState s0 = random_state(net, B, 502);
    LstmTrainer plain(net, AdamOptions{}, 2), dropped(net, AdamOptions{}, 2);
    dropped.set_dropout(0.4f, 7);
    NetworkWeights g = zeros_like(net), scratch = zeros_like(net);
    StreamState s = s0;
    const double forward_plain = plain.loss_and_gradient(chunk, s, nullptr);
    s = s0;
    EXPECT_EQ(dropped.loss_and_gradient(chunk, s, nullptr), forward_plain);  // validation: no dropout
    s = s0;
    const double with_grad = dropped.loss_and_gradient(chunk, s, &g);
    EXPECT_NE(with_grad, forward_plain);
    auto masked_loss = [&] {
        StreamState st = s0;
        return dropped.loss_and_gradient(chunk, st, &scratch);
    };
    EXPECT_EQ(masked_loss(), with_grad);
    // Directional derivative of the masked loss against the analytic gradient.
    expect_directional_derivative(net, g, 503, masked_loss, 3e-3);
    // p = 0 is the plain trainer, bit for bit.
    LstmTrainer zero(net, AdamOptions{}, 2);
    zero.set_dropout(0.f, 7);
    NetworkWeights g0 = zeros_like(net), gp = zeros_like(net);
    StreamState a = s0, b = s0;
    EXPECT_EQ(zero.loss_and_gradient(chunk, a, &g0), plain.loss_and_gradient(chunk, b, &gp));
    auto x = trainable_tensors(g0), y = trainable_tensors(gp);
    for (size_t k = 0; k < x.size(); ++k)
        for (Eigen::Index i = 0; i < x[k].size; ++i) ASSERT_EQ(x[k].data[i], y[k].data[i]);
    EXPECT_THROW(zero.set_dropout(1.f, 1), std::invalid_argument);
    EXPECT_THROW(zero.set_dropout(-0.1f, 1), std::invalid_argument);
}

// The terms' values, recomputed here from the outputs with decode_pose + forward_kinematics and
// plain loops (pairs within a stream, not across a reset, weight = the smaller frame weight).
void expect_terms_match_an_independent_computation(int anchor) {
    const RotationRep rep = RotationRep::kAxisAngle;
    const int in = 3, T = 9, B = 4, D = pose_out(rep), J = default_skeleton().size();
    NetworkWeights net = pose_net(rep, in, 6, 1, 200);
    SequenceChunk chunk = random_chunk(in, D, T, B, 201, true);
    chunk.weight[5] = 0.f;
    StreamState s = zero_state(net, B);
    LstmTrainer trainer(net, AdamOptions{}, 2);
    trainer.set_extra_losses(extras(0.7f, 1.3f, rep, anchor));
    const double loss = trainer.loss_and_gradient(chunk, s, nullptr);
    const LossTerms t = trainer.last_loss_terms();
    const Eigen::MatrixXf& y = trainer.last_outputs();

    double fk = 0.0, wsum = 0.0, vel = 0.0, psum = 0.0, mse = 0.0;
    std::vector<Eigen::Quaternionf> qa(static_cast<size_t>(J)), qb(static_cast<size_t>(J)), wq(static_cast<size_t>(J));
    std::vector<Eigen::Vector3f> pa(static_cast<size_t>(J)), pb(static_cast<size_t>(J));
    for (int c = 0; c < T * B; ++c) {
        decode_pose(rep, y.col(c).data(), J, qa.data());
        decode_pose(rep, chunk.targets.col(c).data(), J, qb.data());
        forward_kinematics(default_skeleton(), qa.data(), Eigen::Vector3f::Zero(), pa.data(), wq.data());
        forward_kinematics(default_skeleton(), qb.data(), Eigen::Vector3f::Zero(), pb.data(), wq.data());
        double d2 = 0.0;
        const Eigen::Vector3f oa = anchor < 0 ? Eigen::Vector3f::Zero() : pa[size_t(anchor)];
        const Eigen::Vector3f ob = anchor < 0 ? Eigen::Vector3f::Zero() : pb[size_t(anchor)];
        for (int j = 0; j < J; ++j) d2 += ((pa[size_t(j)] - oa) - (pb[size_t(j)] - ob)).squaredNorm();
        fk += chunk.weight[c] * d2 / J;
        wsum += chunk.weight[c];
        const Eigen::VectorXf yn = (y.col(c) - net.out_mean).cwiseQuotient(net.out_std);
        const Eigen::VectorXf tn = (chunk.targets.col(c) - net.out_mean).cwiseQuotient(net.out_std);
        mse += chunk.weight[c] * (yn - tn).squaredNorm();
        if (c < B || chunk.reset[size_t(c)]) continue;
        const float u = std::min(chunk.weight[c], chunk.weight[c - B]);
        const Eigen::VectorXf ypn = (y.col(c - B) - net.out_mean).cwiseQuotient(net.out_std);
        const Eigen::VectorXf tpn = (chunk.targets.col(c - B) - net.out_mean).cwiseQuotient(net.out_std);
        vel += u * ((yn - ypn) - (tn - tpn)).squaredNorm();
        psum += u;
    }
    EXPECT_NEAR(t.fk_m2, fk / wsum, 1e-5 * fk / wsum);
    EXPECT_NEAR(t.velocity, vel / (psum * D), 1e-5 * vel / (psum * D));
    EXPECT_NEAR(t.mse, mse / (wsum * D), 1e-5 * t.mse);
    EXPECT_NEAR(loss, t.mse + double(0.7f) * t.fk_m2 + double(1.3f) * t.velocity, 1e-9 * loss);
    std::printf("terms (fk anchor %d): mse %.4f, fk %.4f m^2, velocity %.4f\n", anchor, t.mse, t.fk_m2, t.velocity);
}

TEST(TrainExtraLoss, TermsMatchAnIndependentComputation) {
    expect_terms_match_an_independent_computation(-1);
    expect_terms_match_an_independent_computation(default_skeleton().index_of("Head"));
}

TEST(TrainExtraLoss, ZeroWeightsAreExactlyTheMseTrainer) {
    const int in = 4, B = 5;
    NetworkWeights a = pose_net(RotationRep::kAxisAngle, in, 8, 2, 300), b = a;
    LstmTrainer ta(a, AdamOptions{}, 2), tb(b, AdamOptions{}, 2);
    tb.set_extra_losses(extras(0.f, 0.f));
    StreamState sa = random_state(a, B, 301), sb = sa;
    for (int step = 0; step < 4; ++step) {
        const SequenceChunk c = random_chunk(in, pose_out(RotationRep::kAxisAngle), 6, B, 302 + step, true);
        const double la = ta.train_step(c, sa), lb = tb.train_step(c, sb);
        ASSERT_EQ(la, lb);
        EXPECT_EQ(tb.last_loss_terms().fk_m2, 0.0);
        EXPECT_EQ(tb.last_loss_terms().velocity, 0.0);
        EXPECT_EQ(ta.last_loss_terms().mse, la);
    }
    auto pa = trainable_tensors(a), pb = trainable_tensors(b);
    for (size_t k = 0; k < pa.size(); ++k)
        for (Eigen::Index i = 0; i < pa[k].size; ++i) ASSERT_EQ(pa[k].data[i], pb[k].data[i]);
}

TEST(TrainExtraLoss, ThreadSplitAndDeterminism) {
    const RotationRep rep = RotationRep::kSixD;
    const int in = 4, B = 7;
    NetworkWeights net = pose_net(rep, in, 6, 1, 400);
    const SequenceChunk chunk = random_chunk(in, pose_out(rep), 5, B, 401, true);
    NetworkWeights g1 = zeros_like(net), g2 = zeros_like(net), g3 = zeros_like(net);
    const StreamState s0 = random_state(net, B, 402);
    StreamState s1 = s0, s2 = s0, s3 = s0;
    LstmTrainer one(net, AdamOptions{}, 1), two(net, AdamOptions{}, 2);
    one.set_extra_losses(extras(1.f, 1.f, rep));
    two.set_extra_losses(extras(1.f, 1.f, rep));
    const double l1 = one.loss_and_gradient(chunk, s1, &g1);
    const double l2 = two.loss_and_gradient(chunk, s2, &g2);
    const double l3 = two.loss_and_gradient(chunk, s3, &g3);
    EXPECT_NEAR(l1, l2, 1e-6 * std::abs(l1));
    EXPECT_EQ(l2, l3);
    auto a = trainable_tensors(g1), b = trainable_tensors(g2), c = trainable_tensors(g3);
    for (size_t k = 0; k < a.size(); ++k)
        for (Eigen::Index i = 0; i < a[k].size; ++i) {
            EXPECT_NEAR(a[k].data[i], b[k].data[i], 1e-5f);
            ASSERT_EQ(b[k].data[i], c[k].data[i]);
        }
}

TEST(TrainExtraLoss, RejectsWhatCannotWork) {
    NetworkWeights root_like = init_network(75, 4, 1, 3, 1);
    LstmTrainer t(root_like, AdamOptions{}, 1);
    try {
        t.set_extra_losses(extras(1.f, 0.f));
        FAIL() << "fk on a 3-output network was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("pose network"), std::string::npos) << e.what();
    }
    t.set_extra_losses(extras(0.f, 1.f));  // velocity works on any network
    EXPECT_THROW(t.set_extra_losses(extras(-1.f, 0.f)), std::invalid_argument);
    EXPECT_THROW(t.set_extra_losses(extras(0.f, std::nanf(""))), std::invalid_argument);
    NetworkWeights aa = init_network(4, 4, 1, pose_out(RotationRep::kAxisAngle), 2);
    LstmTrainer t2(aa, AdamOptions{}, 1);
    EXPECT_THROW(t2.set_extra_losses(extras(1.f, 0.f, RotationRep::kSixD)), std::invalid_argument);
    EXPECT_THROW(t2.set_extra_losses(extras(1.f, 0.f, RotationRep::kAxisAngle, default_skeleton().size())),
                 std::invalid_argument);
}

std::string config_error(const std::string& json) {
    try {
        TrainConfig::from_json(json, "cfg.json");
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(TrainExtraLoss, ConfigKeys) {
    const TrainConfig c = TrainConfig::from_json(R"({"fk_weight": 1.5, "velocity_weight": 0.25, "rotation": "6d"})", "c");
    EXPECT_EQ(c.fk_weight, 1.5f);
    EXPECT_EQ(c.velocity_weight, 0.25f);
    EXPECT_EQ(c.rotation, RotationRep::kSixD);  // 6-D + FK is supported
    const TrainConfig back = TrainConfig::from_json(c.to_json(), "round trip");
    EXPECT_EQ(back.fk_weight, 1.5f);
    EXPECT_EQ(back.velocity_weight, 0.25f);
    // Zero weights leave the JSON (and so checkpoints and provenance) exactly as before the keys.
    const TrainConfig zero = TrainConfig::from_json(R"({"fk_weight": 0, "velocity_weight": 0})", "z");
    EXPECT_EQ(zero.to_json(), TrainConfig{}.to_json());
    EXPECT_EQ(TrainConfig{}.to_json().find("fk_weight"), std::string::npos);
    // The pose network's input noise: same rule (absent while 0), range-checked.
    const TrainConfig noisy = TrainConfig::from_json(R"({"input_noise": 0.2})", "n");
    EXPECT_EQ(noisy.input_noise, 0.2f);
    EXPECT_EQ(TrainConfig::from_json(noisy.to_json(), "n2").input_noise, 0.2f);
    EXPECT_EQ(TrainConfig::from_json(R"({"input_noise": 0})", "n0").to_json(), TrainConfig{}.to_json());
    EXPECT_NE(config_error(R"({"input_noise": 11})").find("input_noise: expected a number in [0"), std::string::npos);
    const TrainConfig dropped = TrainConfig::from_json(R"({"dropout": 0.25})", "d");
    EXPECT_EQ(dropped.dropout, 0.25f);
    EXPECT_EQ(TrainConfig::from_json(dropped.to_json(), "d2").dropout, 0.25f);
    EXPECT_EQ(TrainConfig::from_json(R"({"dropout": 0})", "d0").to_json(), TrainConfig{}.to_json());
    EXPECT_NE(config_error(R"({"dropout": 0.95})").find("dropout: expected a number in [0"), std::string::npos);
    // The target clock: written only when not the target's, "target" or "operator" only.
    const TrainConfig clock = TrainConfig::from_json(R"({"target_clock": "operator"})", "c");
    EXPECT_EQ(TrainConfig::from_json(clock.to_json(), "c2").target_clock, "operator");
    EXPECT_EQ(TrainConfig::from_json(R"({"target_clock": "target"})", "c0").to_json(), TrainConfig{}.to_json());
    EXPECT_NE(config_error(R"({"target_clock": "wall"})").find("target_clock: expected \"target\" or \"operator\""),
              std::string::npos);
    // The input's scale: written only when not "none", "none" or "user_height" only.
    const TrainConfig sized = TrainConfig::from_json(R"({"input_scale": "user_height"})", "s");
    EXPECT_EQ(TrainConfig::from_json(sized.to_json(), "s2").input_scale, InputScale::kUserHeight);
    EXPECT_EQ(TrainConfig::from_json(R"({"input_scale": "none"})", "s0").to_json(), TrainConfig{}.to_json());
    EXPECT_NE(config_error(R"({"input_scale": "metres"})").find("input_scale: expected \"none\" or \"user_height\""),
              std::string::npos);
    // The FK term's anchor: written only when not the Hips, "Hips" or "Head" only.
    const TrainConfig head = TrainConfig::from_json(R"({"fk_anchor": "Head"})", "h");
    EXPECT_EQ(head.fk_anchor, "Head");
    EXPECT_EQ(TrainConfig::from_json(head.to_json(), "h2").fk_anchor, "Head");
    EXPECT_EQ(TrainConfig::from_json(R"({"fk_anchor": "Hips"})", "h0").to_json(), TrainConfig{}.to_json());
    EXPECT_NE(config_error(R"({"fk_anchor": "Neck"})").find("cfg.json: fk_anchor: expected \"Hips\" or \"Head\", found \"Neck\""),
              std::string::npos)
        << config_error(R"({"fk_anchor": "Neck"})");

    std::string e = config_error(R"({"fk_weight": -1})");
    EXPECT_NE(e.find("cfg.json: fk_weight: expected a number in [0"), std::string::npos) << e;
    e = config_error(R"({"velocity_weight": "1"})");
    EXPECT_NE(e.find("velocity_weight: expected a number"), std::string::npos) << e;
    e = config_error(R"({"fk_weigth": 1})");
    EXPECT_NE(e.find("fk_weigth"), std::string::npos) << e;
    EXPECT_NE(e.find("unknown field"), std::string::npos) << e;
}

TrainConfig tiny(float fk, float velocity) {
    TrainConfig c;
    c.hidden = 8;
    c.batch = 4;
    c.steps = 16;
    c.pose_iterations = 12;
    c.root_iterations = 6;
    c.validate_every = 6;
    c.mode = "standing-direct";
    c.fk_weight = fk;
    c.velocity_weight = velocity;
    return c;
}

TEST(TrainExtraLoss, WholeRunZeroWeightsUnchangedAndTermsTrain) {
    const auto clips = toy::dataset(2, 21, "A", "creator");
    const TrainResult base = train_model(clips, tiny(0.f, 0.f), "", "{}");
    const TrainResult again =
        train_model(clips, TrainConfig::from_json(R"({"hidden": 8, "batch": 4, "steps": 16, "pose_iterations": 12,
            "root_iterations": 6, "validate_every": 6, "mode": "standing-direct", "fk_weight": 0,
            "velocity_weight": 0})", "cfg"), "", "{}");
    NetworkWeights pa = base.model.pose, pb = again.model.pose;
    auto a = trainable_tensors(pa), b = trainable_tensors(pb);
    for (size_t k = 0; k < a.size(); ++k)
        for (Eigen::Index i = 0; i < a[k].size; ++i) ASSERT_EQ(a[k].data[i], b[k].data[i]);
    EXPECT_EQ(base.pose_validation_loss, again.pose_validation_loss);

    const TrainResult with = train_model(clips, tiny(1.f, 1.f), "", "{}");
    EXPECT_TRUE(std::isfinite(with.pose_validation_loss));
    EXPECT_NE(with.model.pose.fc.weight, base.model.pose.fc.weight);
    EXPECT_TRUE(with.model.pose.fc.weight.allFinite());
    // The root network is trained as before (its data order and seed do not depend on the pose's).
    EXPECT_EQ(with.model.root.fc.weight, base.model.root.fc.weight);
}

}  // namespace
}  // namespace intentbody
