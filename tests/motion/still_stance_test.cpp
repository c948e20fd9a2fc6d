// The still-stance clips made from any clips (motion/still_stance.h): the person's own stance,
// found in their own clip, under that clip's arms.
#include <gtest/gtest.h>

#include <cmath>

#include "motion/motion_library.h"
#include "motion/still_stance.h"

using namespace intentbody;

namespace {

// Joint positions of `clip` at frame f.
std::vector<Eigen::Vector3f> pose(const MotionClip& clip, int f) {
    std::vector<Eigen::Vector3f> p(size_t(clip.num_joints()));
    std::vector<Eigen::Quaternionf> q(size_t(clip.num_joints()));
    clip_pose(clip, f, p.data(), q.data());
    return p;
}

// A raise-both-hands clip whose person stands with the feet wider apart and further behind the
// hips than the built-in motions' (legs turned out and back at the hip, the feet turned back in,
// flat), so the person's own stance differs from the built-in one by several cm.
MotionClip wide_stance_clip() {
    MotionClip c = generate_motion(MotionClass::kRaiseBothHands, {});
    // About +Z a hanging leg swings towards +X: the left leg (at -X) turns out by a negative angle.
    const Eigen::Quaternionf out_l(Eigen::AngleAxisf(-0.12f, Eigen::Vector3f::UnitZ()) *
                                   Eigen::AngleAxisf(-0.08f, Eigen::Vector3f::UnitX()));
    const Eigen::Quaternionf out_r(Eigen::AngleAxisf(0.12f, Eigen::Vector3f::UnitZ()) *
                                   Eigen::AngleAxisf(-0.08f, Eigen::Vector3f::UnitX()));
    for (int f = 0; f < c.num_frames(); ++f) {
        Eigen::Quaternionf* r = c.frame_rotations(f);
        r[kLeftUpLeg] = out_l * r[kLeftUpLeg];
        r[kRightUpLeg] = out_r * r[kRightUpLeg];
        r[kLeftFoot] = out_l.conjugate() * r[kLeftFoot];
        r[kRightFoot] = out_r.conjugate() * r[kRightFoot];
    }
    return c;
}

}  // namespace

TEST(StillStance, StandingFrameIsAStillUprightFrameAndNoneInAWalk) {
    const MotionClip c = generate_motion(MotionClass::kRaiseBothHands, {});
    const int f = standing_frame(c);
    ASSERT_GE(f, 1);
    const float rest_head = rest_positions(c.skeleton)[kHead].y();
    EXPECT_GE(pose(c, f)[kHead].y(), kStandingHeadShare * rest_head);
    EXPECT_LT(f, int(0.5 * c.fps) + 1) << "the clip rests 0.5 s before the hands rise";

    // The same clip carried forward at 0.5 m/s: the feet never stand still.
    MotionClip walk = c;
    for (int i = 0; i < walk.num_frames(); ++i) walk.root[size_t(i)].z() -= 0.5f * float(i / walk.fps);
    EXPECT_EQ(standing_frame(walk), -1);
}

// stance_of measures where the ankles stand from under the hips: 0 for the rest pose's stance,
// ik_body.h's Stance for the built-in motions with people_stance, more for legs turned out.
TEST(StillStance, StanceOfMeasuresTheAnklesFromUnderTheHips) {
    const std::optional<Stance> rest = stance_of(generate_motion(MotionClass::kRaiseBothHands, {}));
    ASSERT_TRUE(rest.has_value());
    EXPECT_NEAR(rest->out_m, 0.f, 0.002f);
    EXPECT_NEAR(rest->back_m, 0.f, 0.002f);
    MotionParams mp;
    mp.people_stance = true;
    const std::optional<Stance> built_in = stance_of(generate_motion(MotionClass::kRaiseBothHands, mp));
    ASSERT_TRUE(built_in.has_value());
    const Stance people;
    EXPECT_NEAR(built_in->out_m, people.out_m, 0.003f);
    EXPECT_NEAR(built_in->back_m, people.back_m, 0.003f);
    const std::optional<Stance> wide = stance_of(wide_stance_clip());
    ASSERT_TRUE(wide.has_value());
    EXPECT_GT(wide->out_m, 0.05f);
    MotionClip walk = generate_motion(MotionClass::kRaiseBothHands, {});
    for (int i = 0; i < walk.num_frames(); ++i) walk.root[size_t(i)].z() -= 0.5f * float(i / walk.fps);
    EXPECT_FALSE(stance_of(walk).has_value());
}

TEST(StillStance, ClipsFromClipsKeepTheirPersonsOwnStanceUnderTheirArms) {
    DatasetClip wide;
    wide.name = "wide";
    wide.operator_id = "C1";
    wide.label = "raise";
    wide.target = wide_stance_clip();
    DatasetClip walk = wide;
    walk.name = "walk";
    for (int i = 0; i < walk.target.num_frames(); ++i) walk.target.root[size_t(i)].z() -= 0.5f * float(i / walk.target.fps);

    const std::vector<DatasetClip> still = still_stance_from_clips({wide, walk}, 1);
    ASSERT_EQ(still.size(), 1u) << "a clip without a standing frame gives no still clip";
    EXPECT_EQ(still[0].name, "still_wide");
    const MotionClip& s = still[0].target;
    const int stand = standing_frame(wide.target);
    ASSERT_GE(stand, 0);
    const std::vector<Eigen::Vector3f> own = pose(wide.target, stand);
    const std::vector<Eigen::Vector3f> built_in = pose(generate_motion(MotionClass::kRaiseBothHands, {}), 0);
    // The feet stand as the person's own, several cm from the built-in stance.
    EXPECT_GT((own[kLeftFoot] - built_in[kLeftFoot]).norm(), 0.05f);
    for (int f = 0; f < s.num_frames(); f += 7) {
        const std::vector<Eigen::Vector3f> p = pose(s, f);
        for (int j : {kHips, kLeftFoot, kRightFoot, kLeftToeBase, kRightToeBase, kHead})
            EXPECT_LT((p[size_t(j)] - own[size_t(j)]).norm(), 1e-4f) << "frame " << f << ", joint " << j;
        // The arms move as in the clip, on the still chest.
        for (int j : {kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand, kRightArm, kRightHand})
            EXPECT_LT(s.frame_rotations(f)[j].angularDistance(wide.target.frame_rotations(f)[j]), 1e-5f)
                << "frame " << f << ", joint " << j;
    }
}
