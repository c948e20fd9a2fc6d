#include <gtest/gtest.h>

#include "motion/dataset.h"
#include "motion/motion_library.h"
#include "motion/operator_sim.h"

using namespace intentbody;

TEST(OperatorSim, DefaultOperatorsAreThreeCreatorsAndSixHeldOut) {
    int creators = 0, heldout = 0;
    for (const auto& o : default_operators()) {
        (o.group == "creator" ? creators : heldout)++;
        EXPECT_GE(o.seat_height_m, 0.40f);
        EXPECT_LE(o.seat_height_m, 0.50f);
        EXPECT_EQ(find_operator(o.id), &o);
    }
    EXPECT_EQ(creators, 3);
    EXPECT_EQ(heldout, 6);
    EXPECT_EQ(find_operator("nobody"), nullptr);
}

TEST(OperatorSim, DirectModeFollowsTheTargetsHeadAndHands) {
    const MotionClip c = generate_motion(MotionClass::kRaiseRightHand, {});
    const Recording r = simulate_operator(c, *find_operator("C1"), OperatorMode::kDirect, {});
    ASSERT_NEAR(r.samples.size(), c.duration() * 72 + 1, 1.0);
    std::vector<Eigen::Vector3f> p(25);
    std::vector<Eigen::Quaternionf> q(25);
    float worst = 0, top = 0;
    for (const auto& s : r.samples) {
        const int f = std::min(c.num_frames() - 1, int(std::lround(s.t * c.fps)));
        clip_pose(c, f, p.data(), q.data());
        // HMD ~10 cm from the head joint, grip ~7 cm from the wrist; noise and latency are small.
        worst = std::max(worst, std::abs((s.head.position - p[kHead]).norm() - 0.106f));
        worst = std::max(worst, std::abs((s.right.position - p[kRightHand]).norm() - 0.071f));
        top = std::max(top, s.right.position.y());
        EXPECT_EQ(s.flags, uint32_t(kAllValid));
    }
    EXPECT_LT(worst, 0.05f);
    EXPECT_GT(top, 1.7f);
}

TEST(OperatorSim, SeatedModeSitsAndSuggestsTheMotion) {
    const OperatorStyle& op = *find_operator("H2");
    const MotionClip lunge = generate_motion(MotionClass::kDeepLungeLeft, {});
    const Recording r = simulate_operator(lunge, op, OperatorMode::kSeated, {});
    float max_head = 0, min_head_x = 1, min_left_x = 1;
    for (const auto& s : r.samples) {
        max_head = std::max(max_head, s.head.position.y());
        min_head_x = std::min(min_head_x, s.head.position.x());
        min_left_x = std::min(min_left_x, s.left.position.x());
    }
    // Seated: the HMD stays far below the standing target's head height (~1.6 m).
    EXPECT_LT(max_head, op.seat_height_m + 0.95f * op.height_m / 1.75f);
    EXPECT_GT(max_head, op.seat_height_m + 0.4f);
    // Expressed towards the left (-X): lean and hands go left.
    EXPECT_LT(min_head_x, -0.03f);
    EXPECT_LT(min_left_x, -0.35f);
    // Different styles give different recordings of the same target.
    const Recording r2 = simulate_operator(lunge, *find_operator("C1"), OperatorMode::kSeated, {});
    float diff = 0;
    for (size_t i = 0; i < std::min(r.samples.size(), r2.samples.size()); ++i)
        diff = std::max(diff, (r.samples[i].left.position - r2.samples[i].left.position).norm());
    EXPECT_GT(diff, 0.05f);
}

TEST(OperatorSim, DeterministicForASeed) {
    const MotionClip c = generate_motion(MotionClass::kTwist, {});
    SimOptions o;
    o.seed = 9;
    const Recording a = simulate_operator(c, *find_operator("C2"), OperatorMode::kSeated, o);
    const Recording b = simulate_operator(c, *find_operator("C2"), OperatorMode::kSeated, o);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (size_t i = 0; i < a.samples.size(); ++i) EXPECT_EQ(a.samples[i].head.position, b.samples[i].head.position);
}

// The unseen operators (evaluation only): W1..W6 beyond every default range, S1..S3 strategies.
TEST(OperatorSim, WideOperatorsLieBeyondTheDefaultRanges) {
    ASSERT_EQ(operators_named("wide", "test").size(), 6u);
    ASSERT_EQ(operators_named("strategy", "test").size(), 3u);
    ASSERT_EQ(operators_named("unseen", "test").size(), 9u);
    ASSERT_EQ(operators_named("all", "test").size(), 9u);  // the default set is unchanged
    auto outside = [](float v, float lo, float hi) { return v < lo || v > hi; };
    int below = 0, above = 0, short_ones = 0;
    for (const OperatorStyle* o : operators_named("wide", "test")) {
        EXPECT_EQ(o->group, "heldout");
        EXPECT_EQ(find_operator(o->id), o);
        EXPECT_TRUE(outside(o->height_m, 1.55f, 1.90f)) << o->id;
        EXPECT_TRUE(outside(o->torso_gain, 0.3f, 0.9f)) << o->id;
        EXPECT_TRUE(outside(o->head_travel_m, 0.10f, 0.30f)) << o->id;
        EXPECT_TRUE(outside(o->arm_gain, 0.6f, 1.1f)) << o->id;
        EXPECT_TRUE(outside(o->lean_follow_body, 0.2f, 1.2f)) << o->id;
        EXPECT_TRUE(outside(o->reaction_delay_s, 0.15f, 0.5f)) << o->id;
        EXPECT_GE(o->hands_follow_body, 0.8f) << o->id;  // cannot go below 0: only above
        below += o->torso_gain < 0.3f;
        above += o->torso_gain > 0.9f;
        short_ones += o->height_m < 1.55f;
    }
    EXPECT_EQ(below, 3);  // each side for half of them
    EXPECT_EQ(above, 3);
    EXPECT_EQ(short_ones, 3);
    // More creators: a range of ids, drawn from the creators' ranges, none of them a held-out style.
    const auto creators = operators_named("C1-C24,H2", "test");
    ASSERT_EQ(creators.size(), 25u);
    EXPECT_EQ(creators[0], find_operator("C1"));
    EXPECT_EQ(creators[23]->id, "C24");
    EXPECT_EQ(creators[24]->id, "H2");
    for (int i = 0; i < 24; ++i) {
        EXPECT_EQ(creators[i]->group, "creator");
        EXPECT_GE(creators[i]->torso_gain, 0.3f);
        EXPECT_LE(creators[i]->torso_gain, 0.9f);
        EXPECT_GE(creators[i]->height_m, 1.55f);
        EXPECT_LE(creators[i]->height_m, 1.90f);
        for (int j = 0; j < i; ++j) EXPECT_NE(creators[i]->torso_gain, creators[j]->torso_gain);
    }
    for (const char* bad : {"C1-H3", "C5-C2", "C1-C65"}) {
        try {
            operators_named(bad, "--operators");
            ADD_FAILURE() << bad << " accepted";
        } catch (const std::invalid_argument&) {
        }
    }
    try {
        operators_named("C1,Z9", "--operators");
        ADD_FAILURE() << "Z9 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--operators: unknown operator 'Z9'"), std::string::npos);
    }
}

// S1's hands do not follow the body: a lean does not carry them along, as it carries H-style hands.
// S2's head barely moves.
TEST(OperatorSim, StrategyOperatorsExpressDifferently) {
    const MotionClip lunge = generate_motion(MotionClass::kDeepLungeLeft, {});
    auto travel = [&](const OperatorStyle& op, bool head) {
        const Recording r = simulate_operator(lunge, op, OperatorMode::kSeated, {});
        const Eigen::Vector3f p0 = head ? r.samples.front().head.position : r.samples.front().left.position;
        float most = 0;
        for (const auto& s : r.samples) most = std::max(most, ((head ? s.head.position : s.left.position) - p0).norm());
        return most;
    };
    const OperatorStyle& s1 = *find_operator("S1");
    OperatorStyle riding = s1;  // the same operator with hands that ride the torso and follow the hips
    riding.hands_ride_torso = 1.f;
    riding.hands_follow_body = 0.8f;
    EXPECT_LT(travel(s1, false) + 0.05f, travel(riding, false));
    EXPECT_LT(travel(*find_operator("S2"), true), 0.05f);
    EXPECT_GT(travel(*find_operator("H2"), true), 0.08f);
}

// On the operator's clock, frame f holds the target at (f / fps - reaction delay) x tempo: a hips
// path moving 1 m/s along x lands where the operator is expressing it; only seated clips of known
// simulated operators are retimed.
TEST(OperatorSim, TheTargetOnTheOperatorsClock) {
    MotionClip target = generate_motion(MotionClass::kSquat, {});
    for (int f = 0; f < target.num_frames(); ++f) target.root[size_t(f)].x() = float(f / target.fps);
    OperatorStyle st = *find_operator("H2");
    st.reaction_delay_s = 0.3f;
    st.tempo = 0.9f;
    const MotionClip on = on_operator_clock(target, st);
    ASSERT_EQ(on.num_frames(), target.num_frames());
    for (int f : {0, 5, 9, 30, target.num_frames() - 1})
        EXPECT_NEAR(on.root[size_t(f)].x(), std::max(0.0, f / target.fps - 0.3) * 0.9, 1e-4) << f;
    st.tempo = 1.2f;  // ahead of the target: held at its last frame
    EXPECT_NEAR(on_operator_clock(target, st).root.back().x(), target.duration(), 1e-4);

    DatasetClip clip{.name = "c", .operator_id = "H2", .label = "squat", .group = "heldout", .mode = "seated",
                     .input = {}, .target = target};
    ASSERT_TRUE(put_on_operator_clock(&clip));
    EXPECT_LT(clip.target.root[30].x(), target.root[30].x() - 0.1f);  // H2's own delay and tempo
    for (auto [mode, op] : {std::pair{"direct", "H2"}, {"seated", "someone"}, {"recorded", "H2"}}) {
        DatasetClip other{.name = "c", .operator_id = op, .label = "squat", .group = "heldout", .mode = mode,
                          .input = {}, .target = target};
        EXPECT_FALSE(put_on_operator_clock(&other)) << mode << " " << op;
        EXPECT_EQ(other.target.root[30].x(), target.root[30].x());
    }
}
