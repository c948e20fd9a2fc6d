#include <gtest/gtest.h>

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
