// Adapting the shipped seated model to one operator it never saw (training/adapt.h): a short
// session of theirs makes the clips it was not fit on better, on a model that loads, with the
// input adapter alone too (the network itself untouched); a session
// whose pairs are wrong (each recording paired with another motion) makes them worse and is refused;
// a person's own session is fit on their own clock (their reaction delay found).
#include <gtest/gtest.h>

#include <cstdio>

#include "estimator/model_file.h"
#include "evaluation/eval.h"
#include "motion/dataset.h"
#include "motion/operator_sim.h"
#include "training/adapt.h"
#include "training/train_model.h"

using namespace intentbody;

namespace {

std::vector<DatasetClip> session(const std::string& op, unsigned seed) {
    BuiltinDatasetOptions o;
    o.operators = {op};
    o.mode = "seated";
    o.clips_per_class = 1;
    o.seed = seed;
    return make_builtin_dataset(o);
}

double mpjpe(const Model& m, const std::vector<DatasetClip>& c) { return evaluate(m, c).overall.mpjpe_cm; }

const Model& shipped_seated() {
    static const Model m = load_model(INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors");
    return m;
}

}  // namespace

TEST(Adapt, AWideOperatorsSessionMakesTheirOtherClipsBetter) {
    const auto clips = session("W2", 11);  // 11 clips, one per class: about 40 s of input
    const AdaptResult r = adapt_model(shipped_seated(), clips, mpjpe);
    ASSERT_TRUE(r.accepted) << r.base_check_mpjpe_cm << " -> " << r.adapted_check_mpjpe_cm;
    EXPECT_EQ(r.check_clips, 2);  // clips 4 and 8 (every 4th)
    EXPECT_EQ(r.fit_clips, 9);
    EXPECT_LT(r.adapted_check_mpjpe_cm, 0.9 * r.base_check_mpjpe_cm);
    std::printf("W2's check clips %.2f -> %.2f cm, adapted in %.1f s\n", r.base_check_mpjpe_cm, r.adapted_check_mpjpe_cm, r.seconds);
    // The input normalisation and the readouts changed, nothing else; the adapted model saves and loads.
    EXPECT_FALSE(r.adaptation.weights.pose.weight.isApprox(shipped_seated().pose.fc.weight));
    EXPECT_FALSE(r.adaptation.weights.pose_in_std.isApprox(shipped_seated().pose.in_std));
    EXPECT_EQ(r.model.pose.lstm[0].w_hh, shipped_seated().pose.lstm[0].w_hh);
    EXPECT_EQ(r.model.pose.lstm[0].w_ih, shipped_seated().pose.lstm[0].w_ih);
    EXPECT_EQ(r.model.root.in_std, shipped_seated().root.in_std);
    EXPECT_EQ(r.adaptation.base_fingerprint, model_fingerprint(shipped_seated()));
    EXPECT_NO_THROW(parse_model(serialize_model(r.model), "adapted"));
    // Another session of the same operator (other clips of every class), on the model's clock:
    // better too.
    ASSERT_EQ(trained_target_clock(shipped_seated()), "operator");
    auto other = session("W2", 12);
    for (DatasetClip& c : other) ASSERT_TRUE(put_on_operator_clock(&c));
    EXPECT_LT(evaluate(r.model, other).overall.mpjpe_cm, evaluate(shipped_seated(), other).overall.mpjpe_cm);
}

// The input adapter alone (a gain and an offset per tracked axis): W2 is a short user with small
// gestures (arm gain 0.43, docs/operator-model.md), so the fit gains are above 1 for the hands.
TEST(Adapt, TheInputAdapterAloneMapsAWideOperatorOntoWhatTheNetworkKnows) {
    AdaptOptions o;
    o.fit = AdaptFit::kInputs;
    const AdaptResult r = adapt_model(shipped_seated(), session("W2", 11), mpjpe, o);
    std::printf("W2, the input adapter alone: pose MSE on the fit clips %.3f -> %.3f, check clips %.2f -> %.2f cm\n",
                r.input_fit_mse_before, r.input_fit_mse_after, r.base_check_mpjpe_cm, r.adapted_check_mpjpe_cm);
    ASSERT_TRUE(r.accepted);
    EXPECT_LT(r.adapted_check_mpjpe_cm, 0.85 * r.base_check_mpjpe_cm);  // 10.37 -> 8.06 cm on the shipped model of 2026-12-25
    EXPECT_LT(r.input_fit_mse_after, 0.5 * r.input_fit_mse_before);
    ASSERT_EQ(r.input_gain.size(), 12u);
    ASSERT_EQ(r.input_offset.size(), 12u);
    double hands = 0;
    for (int k = 6; k < 12; ++k) hands += r.input_gain[size_t(k)] / 6.0;  // x, y, z of both hands
    EXPECT_GT(hands, 1.05);
    for (float g : r.input_gain) EXPECT_TRUE(g >= 0.25f && g <= 4.f) << g;
    // Only the pose network's input normalisation changed.
    EXPECT_EQ(r.model.pose.fc.weight, shipped_seated().pose.fc.weight);
    EXPECT_EQ(r.model.root.fc.weight, shipped_seated().root.fc.weight);
    EXPECT_EQ(r.model.pose.lstm[0].w_ih, shipped_seated().pose.lstm[0].w_ih);
    EXPECT_FALSE(r.model.pose.in_mean.isApprox(shipped_seated().pose.in_mean));
}

TEST(Adapt, ASessionThatMakesThingsWorseIsRefused) {
    auto clips = session("W1", 11);
    // Every clip that is fit gets the next fit clip's target: recordings paired with other motions.
    std::vector<size_t> fit;
    for (size_t i = 0; i < clips.size(); ++i)
        if (i % 4 != 3) fit.push_back(i);
    const MotionClip first = clips[fit.front()].target;
    for (size_t k = 0; k + 1 < fit.size(); ++k) clips[fit[k]].target = clips[fit[k + 1]].target;
    clips[fit.back()].target = first;
    AdaptOptions o;
    o.fit = AdaptFit::kReadouts;  // the refusal is the same for any fit; the readouts are the quickest
    const AdaptResult r = adapt_model(shipped_seated(), clips, mpjpe, o);
    EXPECT_FALSE(r.accepted) << r.base_check_mpjpe_cm << " -> " << r.adapted_check_mpjpe_cm;
    EXPECT_GE(r.adapted_check_mpjpe_cm, r.base_check_mpjpe_cm);
    EXPECT_EQ(r.model.pose.fc.weight, shipped_seated().pose.fc.weight);  // the base, untouched
}

TEST(Adapt, ASessionOfOneClipIsAnError) {
    auto clips = session("W1", 11);
    clips.resize(1);
    try {
        adapt_model(shipped_seated(), clips, mpjpe);
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("expected at least 2 clips"), std::string::npos) << e.what();
    }
}

// A person's own session (no simulated operator to read the clock from): the adaptation finds
// their reaction delay, the shift of the targets the base, which follows the expression, fits best.
TEST(Adapt, APersonsSessionIsFitOnTheirOwnClock) {
    OperatorStyle person = *find_operator("H2");
    person.reaction_delay_s = 0.4f;
    person.tempo = 1.f;
    auto clips = session("H2", 11);  // the classes, then expressed by the person
    for (DatasetClip& c : clips) {
        c.operator_id = "me";  // nobody operator_sim knows
        c.input = simulate_operator(c.target, person, OperatorMode::kSeated, SimOptions{});
    }
    AdaptOptions o;
    o.fit = AdaptFit::kReadouts;  // the delay is searched before any fit
    const AdaptResult r = adapt_model(shipped_seated(), clips, mpjpe, o);
    std::printf("the person's reaction delay: 0.40 s, found %.2f s; check clips %.2f -> %.2f cm\n", r.user_delay_s,
                r.base_check_mpjpe_cm, r.adapted_check_mpjpe_cm);
    EXPECT_NEAR(r.user_delay_s, 0.4, 0.1);
    // Simulated operators' clips carry their clock: nothing is searched.
    EXPECT_EQ(adapt_model(shipped_seated(), session("W2", 11), mpjpe, o).user_delay_s, -1);
}
