// The shipped standing-direct estimator keeps the feet of a user who stands still where they are
// (EstimatorOptions::still_feet, ik_body.h FootPlant), whatever the arms do; the IK peer's parts
// (two-bone IK, a foot step) do what ik_body.h says; and auto height measures a standing user
// (height_estimate.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "estimator/estimator.h"
#include "estimator/ik_body.h"
#include "estimator/model.h"
#include "motion/still_stance.h"

namespace intentbody {
namespace {

struct Drift {
    double drift_cm = 0, lift_cm = 0;
};

// Largest horizontal drift and rise of every ankle and toe from its first valid frame.
Drift feet_drift(const Model& model, const DatasetClip& clip, bool still_feet) {
    EstimatorOptions eo;
    eo.seated = false;
    eo.still_feet = still_feet;
    eo.user_height_m = clip.target.skeleton.height();
    Estimator est(model, eo);
    BodyFrame frames[Estimator::kMaxFramesPerPush];
    bool have_first = false;
    Eigen::Vector3f first[4];
    const int joints[4] = {kLeftFoot, kLeftToeBase, kRightFoot, kRightToeBase};
    Drift d;
    for (const TrackingSample& s : clip.input.samples) {
        const int n = est.push_all(s, frames);
        for (int i = 0; i < n; ++i) {
            if (!frames[i].valid) continue;
            for (int k = 0; k < 4; ++k) {
                const Eigen::Vector3f p = frames[i].positions[size_t(joints[k])];
                if (!have_first) first[k] = p;
                const Eigen::Vector3f e = p - first[k];
                d.drift_cm = std::max(d.drift_cm, 100.0 * std::hypot(double(e.x()), double(e.z())));
                d.lift_cm = std::max(d.lift_cm, 100.0 * double(e.y()));
            }
            have_first = true;
        }
    }
    EXPECT_TRUE(have_first) << clip.name;
    return d;
}

// The default skeleton's rest pose as an estimated body.
BodyFrame rest_body() {
    const Skeleton& sk = default_skeleton();
    const std::vector<Eigen::Vector3f> rest = rest_positions(sk);
    BodyFrame b;
    b.valid = true;
    b.joint_count = sk.size();
    for (int j = 0; j < sk.size(); ++j) {
        b.positions[size_t(j)] = rest[size_t(j)];
        b.orientations[size_t(j)] = Eigen::Quaternionf::Identity();
    }
    return b;
}

const std::string kShippedStandingDirect = std::string(INTENTBODY_SOURCE_DIR) + "/models/standing-direct.safetensors";

// The still-stance clips the shipped-model tests use: two operators, a seed no training uses.
std::vector<DatasetClip> still_stance_clips() {
    BuiltinDatasetOptions o;
    o.operators = {"C1", "H5"};
    o.seed = 4242;
    return make_still_stance_dataset(o);
}

TEST(StillFeet, ShippedStandingDirectModelKeepsStillFeetStill) {
    ASSERT_TRUE(std::filesystem::exists(kShippedStandingDirect)) << kShippedStandingDirect << " is not in the tree";
    const Model model = load_model(kShippedStandingDirect);
    const auto clips = still_stance_clips();
    ASSERT_EQ(clips.size(), 22u);
    Drift worst_fixed, worst_raw;
    for (const DatasetClip& c : clips) {
        const Drift fixed = feet_drift(model, c, true), raw = feet_drift(model, c, false);
        EXPECT_LE(fixed.drift_cm, 2.0) << c.name;
        EXPECT_LE(fixed.lift_cm, 2.0) << c.name;
        worst_fixed.drift_cm = std::max(worst_fixed.drift_cm, fixed.drift_cm);
        worst_fixed.lift_cm = std::max(worst_fixed.lift_cm, fixed.lift_cm);
        worst_raw.drift_cm = std::max(worst_raw.drift_cm, raw.drift_cm);
        worst_raw.lift_cm = std::max(worst_raw.lift_cm, raw.lift_cm);
    }
    std::printf("still stance, 22 clips: worst foot drift %.2f cm, lift %.2f cm (network legs alone: %.2f / %.2f cm)\n",
                worst_fixed.drift_cm, worst_fixed.lift_cm, worst_raw.drift_cm, worst_raw.lift_cm);
}

TEST(IkBody, TwoBoneReachesAndBendsTowardsTheHint) {
    const Eigen::Vector3f a(0, 1, 0), b(0, 0.55f, 0), c(0, 0.1f, 0);  // a straight leg, 0.45 + 0.45
    TwoBoneResult r;
    ASSERT_TRUE(two_bone_ik(a, b, c, Eigen::Vector3f(0, 0.3f, 0), Eigen::Vector3f(0, 0, -1), &r));
    EXPECT_NEAR((r.c - Eigen::Vector3f(0, 0.3f, 0)).norm(), 0.f, 1e-5f);
    EXPECT_NEAR((r.b - a).norm(), 0.45f, 1e-5f);
    EXPECT_NEAR((r.c - r.b).norm(), 0.45f, 1e-5f);
    EXPECT_LT(r.b.z(), -0.2f);  // the knee went forward (-Z), as hinted
    EXPECT_NEAR(r.b.x(), 0.f, 1e-5f);
    // The rotations carry the bones onto the new positions.
    EXPECT_NEAR((r.upper * (b - a) - (r.b - a)).norm(), 0.f, 1e-5f);
    EXPECT_NEAR((r.lower * (c - b) - (r.c - r.b)).norm(), 0.f, 1e-5f);
}

TEST(IkBody, StandsUnderTheHeadAndStepsOnlyWhenThePelvisMovesAway) {
    const Skeleton& sk = default_skeleton();
    IkBody ik(sk, 1.f);
    const std::vector<Eigen::Vector3f> rest = rest_positions(sk);
    TrackingSample s;
    s.flags = kHeadValid;
    s.head.orientation = Eigen::Quaternionf::Identity();
    s.head.position = rest[kHead] + hmd_offset();
    BodyFrame b;
    auto run = [&](int frames, const Eigen::Vector3f& head_velocity) {
        for (int f = 0; f < frames; ++f) {
            s.head.position += head_velocity / 30.f;
            s.t += 1.0 / 30;
            ik.solve(s, 1.f / 30, &b);
            ASSERT_TRUE(b.valid);
        }
    };
    run(10, Eigen::Vector3f::Zero());
    // Standing as the rest pose: head joint on its target, hips below it, feet on the floor as
    // people stand (Stance: wider than the rest pose's and behind the hips). The rest pose's leg is
    // straight, so it reaches a foot set 8.7 cm from under its hip 4.4 mm short (kReachGap).
    constexpr float kReachGap = 0.005f;
    EXPECT_NEAR((b.positions[kHead] - rest[kHead]).norm(), 0.f, 1e-4f);
    EXPECT_NEAR((b.positions[kHips] - rest[kHips]).norm(), 0.f, 2e-3f);
    const Stance stance;
    for (int j : {kLeftFoot, kRightFoot, kLeftToeBase, kRightToeBase}) {
        const Eigen::Vector3f at = rest[size_t(j)] + stance.offset(j == kLeftFoot || j == kLeftToeBase ? 0 : 1, 1.f);
        EXPECT_NEAR((b.positions[size_t(j)] - at).norm(), 0.f, kReachGap) << sk.names[size_t(j)];
    }
    EXPECT_LT(b.positions[kLeftFoot].x(), rest[kLeftFoot].x() - 0.02f) << "the left foot stands out to the left (-X)";
    EXPECT_GT(b.positions[kLeftFoot].z(), rest[kLeftFoot].z() + 0.05f) << "and behind the hips (+Z)";
    // The head moves 10 cm forward and 5 cm down slowly (within the legs' reach): below the step
    // threshold, the feet stay; the knees bend.
    const Eigen::Vector3f left0 = b.positions[kLeftFoot], right0 = b.positions[kRightFoot];
    run(30, Eigen::Vector3f(0, -0.05f, -0.10f));
    EXPECT_NEAR((b.positions[kLeftFoot] - left0).norm(), 0.f, kReachGap);  // the bent leg reaches all of it
    EXPECT_NEAR((b.positions[kRightFoot] - right0).norm(), 0.f, kReachGap);
    EXPECT_NEAR(b.positions[kHips].z(), rest[kHips].z() - 0.10f, 2e-3f);
    EXPECT_NEAR(b.positions[kHips].y(), rest[kHips].y() - 0.05f, 2e-3f);
    EXPECT_LT(b.positions[kLeftLeg].z(), rest[kLeftLeg].z() - 0.05f);  // the knee went forward
    // Walking on 40 cm more: the feet step (one at a time) and end under the hips again.
    run(30, Eigen::Vector3f(0, 0, -0.40f));
    run(30, Eigen::Vector3f::Zero());
    for (int j : {kLeftFoot, kRightFoot}) {
        EXPECT_NEAR(b.positions[size_t(j)].z(), rest[size_t(j)].z() + stance.back_m - 0.50f, 0.16f) << sk.names[size_t(j)];
        EXPECT_NEAR(b.positions[size_t(j)].y(), rest[size_t(j)].y(), 1e-3f) << sk.names[size_t(j)];
    }
}

TEST(IkBody, FootStepLiftsMidwayAndArrives) {
    FootStep st;
    st.start(Eigen::Vector3f(0, 0.07f, 0), Eigen::Quaternionf::Identity());
    Eigen::Vector3f p;
    Eigen::Quaternionf q;
    const Eigen::Vector3f to(0.3f, 0.07f, 0);
    EXPECT_FALSE(st.advance(0.125f, 0.25f, 0.05f, to, Eigen::Quaternionf::Identity(), &p, &q));
    EXPECT_NEAR(p.x(), 0.15f, 1e-5f);
    EXPECT_NEAR(p.y(), 0.07f + 0.05f, 1e-5f);
    EXPECT_TRUE(st.advance(0.125f, 0.25f, 0.05f, to, Eigen::Quaternionf::Identity(), &p, &q));
    EXPECT_NEAR((p - to).norm(), 0.f, 1e-5f);
    EXPECT_FALSE(st.active);
}


// ik_body.cpp FootPlant::apply: "Untracked (a tracking loss, or a garbage position): no new pins,
// and the pinned feet stay where they are". A lost head is not a head that moves, so a network
// pelvis that turns during the loss must not let the pinned feet go.
TEST(FootPlant, PinnedFeetStayWhileTheHeadIsLostEvenIfThePelvisTurns) {
    const Skeleton& sk = default_skeleton();
    const FitJoints fj(sk);
    FootPlant plant;
    HeadSpeed speed;
    plant.configure(sk, fj);
    const std::vector<Eigen::Vector3f> rest = rest_positions(sk);
    TrackingSample s;
    s.head.orientation = Eigen::Quaternionf::Identity();
    s.head.position = rest[kHead] + hmd_offset();  // the head joint exactly where the rest body has it
    s.flags = kHeadValid;
    const float dt = 1.f / 30.f;
    Eigen::Vector3f pinned_at[2];
    for (int f = 0; f < 10; ++f) {  // standing still: both feet pinned
        BodyFrame b = rest_body();
        s.t = f * dt;
        speed.update(s, 1.f, dt);
        plant.apply(s, speed, fj, 1.f, dt, nullptr, &b);
        pinned_at[0] = b.positions[kLeftFoot];
        pinned_at[1] = b.positions[kRightFoot];
    }
    ASSERT_TRUE(plant.pinned(0));
    ASSERT_TRUE(plant.pinned(1));
    s.flags = 0;  // the head is lost; the network's pelvis turns past StepOptions::angle_rad (1 rad)
    for (int f = 10; f < 20; ++f) {
        BodyFrame b = rest_body();
        b.orientations[kHips] = Eigen::Quaternionf(Eigen::AngleAxisf(1.2f, Eigen::Vector3f::UnitY()));
        s.t = f * dt;
        speed.update(s, 1.f, dt);
        plant.apply(s, speed, fj, 1.f, dt, nullptr, &b);
        EXPECT_TRUE(plant.pinned(0)) << "frame " << f;
        EXPECT_TRUE(plant.pinned(1)) << "frame " << f;
        EXPECT_NEAR((b.positions[kLeftFoot] - pinned_at[0]).norm(), 0.f, 1e-4f) << "frame " << f;
        EXPECT_NEAR((b.positions[kRightFoot] - pinned_at[1]).norm(), 0.f, 1e-4f) << "frame " << f;
    }
}

// The first pin stands where the IK peer would; once the network has run first_check_frames, a
// user whose own stance is wider (the network's foot 20 cm out) gets it, stepped to and pinned
// there, and one whose network foot is only a little off (5 cm) keeps the first pin, unmoved.
TEST(FootPlant, FirstPinStepsToTheUsersOwnStanceOnlyWhenFarFromIt) {
    const Skeleton& sk = default_skeleton();
    const FitJoints fj(sk);
    const std::vector<Eigen::Vector3f> rest = rest_positions(sk);
    const float dt = 1.f / 30.f;
    const Stance stance;
    for (const float out : {0.20f, 0.05f}) {
        FootPlant plant;
        HeadSpeed speed;
        plant.configure(sk, fj);
        TrackingSample s;
        s.head.orientation = Eigen::Quaternionf::Identity();
        s.head.position = rest[kHead] + hmd_offset();
        s.flags = kHeadValid;
        const Eigen::Vector3f wide(-out, 0.f, 0.f);  // the left foot further to the left
        Eigen::Vector3f left, right;
        for (int f = 0; f < 30; ++f) {  // 1 s standing still
            BodyFrame b = rest_body();
            for (int j : {kLeftLeg, kLeftFoot, kLeftToeBase, kLeftToeEnd}) b.positions[size_t(j)] += wide;
            s.t = f * dt;
            speed.update(s, 1.f, dt);
            plant.apply(s, speed, fj, 1.f, dt, nullptr, &b);
            left = b.positions[kLeftFoot];
            right = b.positions[kRightFoot];
            // The first pins stand at the Stance, as low as the rest pose's straight leg reaches
            // there (7 mm above the floor).
            EXPECT_LT((right - (rest[kRightFoot] + stance.offset(1, 1.f))).norm(), 0.008f) << "out " << out << ", frame " << f;
            if (out < 0.1f) {
                EXPECT_LT((left - (rest[kLeftFoot] + stance.offset(0, 1.f))).norm(), 0.008f) << "out " << out << ", frame " << f;
            }
        }
        EXPECT_TRUE(plant.pinned(0)) << "out " << out;
        const Eigen::Vector3f want = out < 0.1f ? Eigen::Vector3f(rest[kLeftFoot] + stance.offset(0, 1.f)) : Eigen::Vector3f(rest[kLeftFoot] + wide);
        EXPECT_LT((left - want).norm(), 0.01f) << "out " << out << ": the left foot at " << left.transpose();
    }
}

// ik_body.h StillShare: full below the still speed, none above the moving speed, linear between,
// times the head's height share (full when standing, none when crouched), ramped (at most
// dt / ramp_s per frame), held while the head is lost.
TEST(StillShare, FollowsTheHeadSpeedWithARamp) {
    StillShare sh;  // 0.10 / 0.35 m/s, 0.3 s
    const float dt = 1.f / 30.f;
    EXPECT_NEAR(sh.update(0.f, 1.f, dt), dt / 0.3f, 1e-6f);  // ramps, does not jump
    for (int i = 0; i < 20; ++i) sh.update(0.05f, 1.f, dt);
    EXPECT_FLOAT_EQ(sh.share, 1.f);
    EXPECT_FLOAT_EQ(sh.update(-1.f, 0.f, dt), 1.f);  // head lost: held
    for (int i = 0; i < 20; ++i) sh.update(0.225f, 1.f, dt);
    EXPECT_NEAR(sh.share, 0.5f, 1e-5f);  // halfway between the two speeds
    for (int i = 0; i < 20; ++i) sh.update(0.05f, 0.95f, dt);
    EXPECT_NEAR(sh.share, 0.5f, 1e-5f);  // still, but the head halfway down to a crouch
    for (int i = 0; i < 20; ++i) sh.update(0.f, 0.7f, dt);
    EXPECT_FLOAT_EQ(sh.share, 0.f);  // a still head near the floor: not standing
    for (int i = 0; i < 20; ++i) sh.update(0.f, 1.f, dt);
    for (int i = 0; i < 20; ++i) sh.update(1.f, 1.f, dt);
    EXPECT_FLOAT_EQ(sh.share, 0.f);
}

// ik_body.h blend_toward: share 0 leaves the body; share 1 gives the peer's pelvis, spine and legs
// (local rotations and the Hips position) with the body's own arms and head; the bones keep their
// lengths at any share.
TEST(BlendToward, MovesPelvisSpineAndLegsButNotArmsOrHead) {
    const Skeleton& sk = default_skeleton();
    const FitJoints fj(sk);
    const int J = sk.size();
    auto posed = [&](float angle, const Eigen::Vector3f& hips) {
        std::array<Eigen::Quaternionf, kMaxBodyJoints> local;
        for (int j = 0; j < J; ++j)
            local[size_t(j)] = Eigen::Quaternionf(Eigen::AngleAxisf(angle * float(j % 5 + 1) / 5.f,
                                                                    Eigen::Vector3f(1.f, float(j % 3), 0.5f).normalized()));
        BodyFrame b;
        b.valid = true;
        b.joint_count = J;
        forward_kinematics(sk, local.data(), hips, b.positions.data(), b.orientations.data());
        return b;
    };
    const BodyFrame body = posed(0.6f, Eigen::Vector3f(0.1f, 0.9f, 0.2f));
    const BodyFrame peer = posed(-0.4f, Eigen::Vector3f(-0.2f, 0.95f, 0.f));
    auto local_of = [&](const BodyFrame& b, int j) {
        const int p = sk.parents[size_t(j)];
        return p < 0 ? b.orientations[size_t(j)] : Eigen::Quaternionf(b.orientations[size_t(p)].conjugate() * b.orientations[size_t(j)]);
    };
    BodyFrame same = body;
    blend_toward(sk, fj, peer, 0.f, &same);
    for (int j = 0; j < J; ++j) EXPECT_LT((same.positions[size_t(j)] - body.positions[size_t(j)]).norm(), 1e-6f);

    BodyFrame full = body;
    blend_toward(sk, fj, peer, 1.f, &full);
    EXPECT_LT((full.positions[0] - peer.positions[0]).norm(), 1e-5f);
    for (int j : {int(kHips), int(kSpine), int(kLeftUpLeg), int(kLeftLeg), int(kRightFoot)})
        EXPECT_LT(local_of(full, j).angularDistance(local_of(peer, j)), 1e-3f) << sk.names[size_t(j)];
    for (int j : {int(kHead), int(kLeftArm), int(kLeftForeArm), int(kRightHand)})
        EXPECT_LT(local_of(full, j).angularDistance(local_of(body, j)), 1e-3f) << sk.names[size_t(j)];

    BodyFrame half = body;
    blend_toward(sk, fj, peer, 0.5f, &half);
    for (int j = 1; j < J; ++j) {
        const int p = sk.parents[size_t(j)];
        EXPECT_NEAR((half.positions[size_t(j)] - half.positions[size_t(p)]).norm(), sk.offsets[size_t(j)].norm(), 1e-5f)
            << sk.names[size_t(j)];
    }
}

// auto_height: a user of the still-stance set whose height the estimator was not given (it starts
// at the layer's 1.70 m) gets an avatar of their own height once they have stood for 1.5 s; a seated
// estimator never rescales.
TEST(AutoHeight, AStandingUserIsMeasuredFromTheHeadset) {
    ASSERT_TRUE(std::filesystem::exists(kShippedStandingDirect)) << kShippedStandingDirect << " is not in the tree";
    const Model model = load_model(kShippedStandingDirect);
    const auto clips = still_stance_clips();
    ASSERT_FALSE(clips.empty());
    double worst = 0;
    for (const DatasetClip& c : clips) {
        for (bool seated : {false, true}) {
            EstimatorOptions eo;
            eo.seated = seated;
            eo.auto_height = true;
            eo.user_height_m = kDefaultUserHeightM;
            Estimator est(model, eo);
            BodyFrame frames[Estimator::kMaxFramesPerPush], last;
            for (const TrackingSample& s : c.input.samples)
                for (int i = 0, n = est.push_all(s, frames); i < n; ++i)
                    if (frames[i].valid) last = frames[i];
            if (seated) {
                EXPECT_EQ(est.skeleton_changes(), 0u) << c.name;
                EXPECT_FLOAT_EQ(est.user_height_m(), kDefaultUserHeightM) << c.name;
                continue;
            }
            const double truth = c.target.skeleton.height(), err = std::abs(est.user_height_m() - truth);
            EXPECT_LE(err, 0.02) << c.name << ": measured " << est.user_height_m() << " m, truly " << truth << " m";
            EXPECT_LE(est.skeleton_changes(), 1u) << c.name;
            worst = std::max(worst, err);
            // The rescaled body stands on the floor: at 1.70 m it hung its feet 5 cm above it.
            const float ankle_y = rest_positions(c.target.skeleton)[kLeftFoot].y();
            ASSERT_TRUE(last.valid) << c.name;
            EXPECT_NEAR(last.positions[kLeftFoot].y(), ankle_y, 0.02f) << c.name;
            EXPECT_NEAR(last.positions[kRightFoot].y(), ankle_y, 0.02f) << c.name;
        }
    }
    std::printf("auto height over %zu still-stance clips: worst error %.1f cm\n", clips.size(), 100.0 * worst);
}


}  // namespace
}  // namespace intentbody
