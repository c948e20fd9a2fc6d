#include <gtest/gtest.h>

#include "motion/motion_library.h"

using namespace intentbody;

namespace {
struct Extremes {
    Eigen::Vector3f lo[kNumAvatarJoints], hi[kNumAvatarJoints];
};
Extremes extremes(const MotionClip& c) {
    Extremes e;
    for (int j = 0; j < kNumAvatarJoints; ++j) e.lo[j] = Eigen::Vector3f::Constant(1e9f), e.hi[j] = -e.lo[j];
    std::vector<Eigen::Vector3f> p(kNumAvatarJoints);
    std::vector<Eigen::Quaternionf> q(kNumAvatarJoints);
    for (int f = 0; f < c.num_frames(); ++f) {
        clip_pose(c, f, p.data(), q.data());
        for (int j = 0; j < kNumAvatarJoints; ++j) e.lo[j] = e.lo[j].cwiseMin(p[j]), e.hi[j] = e.hi[j].cwiseMax(p[j]);
    }
    return e;
}
}  // namespace

TEST(MotionLibrary, ElevenPaperClassesWithUniqueLabels) {
    const auto paper = paper_motion_classes();
    EXPECT_EQ(paper.size(), 11u);
    std::set<std::string> labels;
    for (MotionClass c : all_motion_classes()) {
        labels.insert(motion_label(c));
        MotionClass back;
        ASSERT_TRUE(motion_class_from_label(motion_label(c), &back));
        EXPECT_EQ(back, c);
    }
    EXPECT_EQ(labels.size(), size_t(kNumMotionClasses));
    MotionClass x;
    EXPECT_FALSE(motion_class_from_label("moonwalk", &x));
}

TEST(MotionLibrary, EveryClassIsValidStartsStandingAndKeepsFeetOnTheFloor) {
    for (MotionClass c : all_motion_classes()) {
        const MotionClip m = generate_motion(c, {});
        EXPECT_NO_THROW(m.validate()) << motion_label(c);
        EXPECT_GT(m.duration(), 1.5) << motion_label(c);
        const Extremes e = extremes(m);
        EXPECT_GT(e.lo[kLeftFoot].y(), 0.04f) << motion_label(c);   // ankles never sink into the floor
        EXPECT_LT(e.hi[kLeftFoot].y(), 0.20f) << motion_label(c);
        EXPECT_NEAR(m.root[0].y(), 0.95f, 0.02f) << motion_label(c);  // starts standing
    }
}

TEST(MotionLibrary, ClassesMoveTheWayTheirNamesSay) {
    auto ex = [](MotionClass c) { return extremes(generate_motion(c, {})); };
    const Extremes shallow = ex(MotionClass::kShallowLungeLeft), deep = ex(MotionClass::kDeepLungeLeft);
    EXPECT_LT(shallow.lo[kLeftFoot].x(), -0.35f);               // left foot out to the left (-X)
    EXPECT_LT(deep.lo[kHips].y(), shallow.lo[kHips].y() - 0.1f);  // deep goes lower
    const Extremes right = ex(MotionClass::kDeepLungeRight);
    EXPECT_GT(right.hi[kRightFoot].x(), 0.5f);
    const Extremes up = ex(MotionClass::kRaiseBothHands);
    EXPECT_GT(up.hi[kLeftHand].y(), up.hi[kHead].y() + 0.2f);
    EXPECT_GT(up.hi[kRightHand].y(), up.hi[kHead].y() + 0.2f);
    const Extremes left_hand = ex(MotionClass::kRaiseLeftHand);
    EXPECT_GT(left_hand.hi[kLeftHand].y(), 1.6f);
    EXPECT_LT(left_hand.hi[kRightHand].y(), 1.0f);
    EXPECT_LT(ex(MotionClass::kLeanLeft).lo[kHead].x(), -0.08f);
    EXPECT_GT(ex(MotionClass::kLeanRight).hi[kHead].x(), 0.08f);
    EXPECT_LT(ex(MotionClass::kSquat).lo[kHips].y(), 0.65f);
    const MotionClip step = generate_motion(MotionClass::kStepRight, {});
    EXPECT_GT(step.root.back().x(), 0.25f);  // ends displaced
}

TEST(MotionLibrary, AmplitudeAndTempoVary) {
    MotionParams big, fast;
    big.amplitude = 1.25;
    fast.tempo = 1.25;
    const MotionClip base = generate_motion(MotionClass::kSquat, {});
    EXPECT_LT(extremes(generate_motion(MotionClass::kSquat, big)).lo[kHips].y(), extremes(base).lo[kHips].y() - 0.05f);
    EXPECT_LT(generate_motion(MotionClass::kSquat, fast).duration(), base.duration() - 0.3);
    std::mt19937 rng(3);
    const MotionParams p = random_motion_params(rng, 30.0);
    EXPECT_GE(p.amplitude, 0.75);
    EXPECT_LE(p.amplitude, 1.25);
}
