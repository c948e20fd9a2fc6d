// Fitting the estimated body to the tracked points, and smoothing it (estimator/body_fit.h).
#include <gtest/gtest.h>

#include <random>

#include "estimator/body_fit.h"
#include "estimator/estimator.h"
#include "estimator/rotation.h"

using namespace intentbody;
using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

BodyFrame body_from(const std::array<Quaternionf, kNumAvatarJoints>& local, float scale = 1.f) {
    const Skeleton s = default_skeleton().scaled(scale);
    BodyFrame f;
    f.valid = true;
    f.joint_count = s.size();
    forward_kinematics(s, local.data(), s.offsets[0], f.positions.data(), f.orientations.data());
    return f;
}

std::array<Quaternionf, kNumAvatarJoints> bent_left_arm() {
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    local[kLeftArm] = quat_from_axis_angle(Vector3f(0.f, 0.f, 1.2f));      // arm down-ish
    local[kLeftForeArm] = quat_from_axis_angle(Vector3f(0.f, 0.6f, 0.f));  // elbow bent
    return local;
}

// A controller's grip pose built from a hand as the OpenXR specification defines it ("Standard
// pose identifiers", grip), written out from the hand's own directions and not from
// skeleton.h's constant: the palm 7 cm beyond the wrist along the fingers and 1 cm out of the
// palm; +X normal to the palm, away from it in the left hand and into it in the right; -Z through
// the closed fingers from the little finger to the thumb; +Y = Z x X. The avatar's wrist frame:
// fingers along -X (left) / +X (right), palm facing -Y, thumb towards -Z (T-pose, palms down).
Pose spec_grip(const Vector3f& wrist, const Quaternionf& q, bool left) {
    const Vector3f fingers = q * Vector3f(left ? -1.f : 1.f, 0.f, 0.f);
    const Vector3f out_of_palm = q * Vector3f(0.f, -1.f, 0.f);
    const Vector3f thumb = q * Vector3f(0.f, 0.f, -1.f);
    const Vector3f x = left ? out_of_palm : Vector3f(-out_of_palm);
    const Vector3f z = -thumb;
    const Vector3f y = z.cross(x);
    Eigen::Matrix3f r;
    r << x, y, z;
    Pose g;
    g.orientation = Quaternionf(r).normalized();
    g.position = wrist + 0.07f * fingers + 0.01f * out_of_palm;
    return g;
}

}  // namespace

TEST(GripConvention, TPoseGripAxesAreTheSpecifications) {
    // Arms spread palms down: -Z forward, +Y along the arm towards the shoulder (left arm at -X).
    const Quaternionf left = grip_from_wrist(Quaternionf::Identity(), true);
    const Quaternionf right = grip_from_wrist(Quaternionf::Identity(), false);
    EXPECT_LT((left * Vector3f(0, 0, -1) - Vector3f(0, 0, -1)).norm(), 1e-6f);
    EXPECT_LT((right * Vector3f(0, 0, -1) - Vector3f(0, 0, -1)).norm(), 1e-6f);
    EXPECT_LT((left * Vector3f(0, 1, 0) - Vector3f(1, 0, 0)).norm(), 1e-6f);    // towards the left shoulder
    EXPECT_LT((right * Vector3f(0, 1, 0) - Vector3f(-1, 0, 0)).norm(), 1e-6f);  // towards the right shoulder
    // +X out of the left palm (down), into the right palm (up).
    EXPECT_LT((left * Vector3f(1, 0, 0) - Vector3f(0, -1, 0)).norm(), 1e-6f);
    EXPECT_LT((right * Vector3f(1, 0, 0) - Vector3f(0, 1, 0)).norm(), 1e-6f);
}

TEST(GripConvention, SpecificationGripPutsTheWristOnTheWrist) {
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0.f, 1.f);
    for (int i = 0; i < 200; ++i) {
        const bool left = i % 2 == 0;
        const Quaternionf q = Quaternionf(n(rng), n(rng), n(rng), n(rng)).normalized();
        const Vector3f wrist(n(rng), 1.f + 0.3f * n(rng), n(rng));
        const Pose g = spec_grip(wrist, q, left);
        EXPECT_LT((wrist_target(g, left, 1.f) - wrist).norm(), 1e-5f) << "sample " << i;
        EXPECT_LT(wrist_from_grip(g.orientation, left).angularDistance(q), 1e-4f) << "sample " << i;
        EXPECT_LT(grip_from_wrist(q, left).angularDistance(g.orientation), 1e-4f) << "sample " << i;
    }
}

TEST(BodyFit, TrackerMountsInvertTheSimulatorsPlacement) {
    // A headset / controller placed on the joints as the operator simulator places them comes back
    // to the joints (at any body scale and orientation).
    Pose hmd, ctrl;
    const Vector3f head(0.3f, 1.6f, -0.2f), wrist(0.5f, 1.1f, -0.4f);
    hmd.orientation = quat_from_axis_angle(Vector3f(0.2f, 0.8f, -0.1f));
    ctrl.orientation = quat_from_axis_angle(Vector3f(-0.5f, 0.3f, 1.1f));
    hmd.position = head + hmd.orientation * (hmd_offset() * 1.1f);
    ctrl.position = wrist + wrist_from_grip(ctrl.orientation, true) * (grip_offset(true) * 1.1f);
    EXPECT_LT((head_joint_target(hmd, 1.1f) - head).norm(), 1e-5f);
    EXPECT_LT((wrist_target(ctrl, true, 1.1f) - wrist).norm(), 1e-5f);
}

TEST(BodyFit, AnchorHeadMovesTheWholeBodyUnderTheHeadset) {
    BodyFrame f = body_from(bent_left_arm());
    const FitJoints j(default_skeleton());
    const BodyFrame before = f;
    TrackingSample in;
    in.flags = kAllValid;
    in.head.orientation = yaw_quat(0.4f);
    const Vector3f head_goal(1.0f, 1.5f, -2.0f);
    in.head.position = head_goal + in.head.orientation * hmd_offset();
    const Vector3f d = anchor_head(in, 1.f, 1.f, true, j, &f);
    EXPECT_LT((f.positions[kHead] - head_goal).norm(), 1e-5f);
    for (int k = 0; k < kNumAvatarJoints; ++k)  // a rigid shift: the pose is unchanged
        EXPECT_LT((f.positions[size_t(k)] - before.positions[size_t(k)] - d).norm(), 1e-5f);
    // Horizontal only: heights stay, the head is above the goal.
    BodyFrame g = before;
    anchor_head(in, 1.f, 1.f, false, j, &g);
    EXPECT_NEAR(g.positions[kLeftToeBase].y(), before.positions[kLeftToeBase].y(), 1e-6f);
    EXPECT_NEAR(g.positions[kHead].x(), head_goal.x(), 1e-5f);
    EXPECT_NEAR(g.positions[kHead].z(), head_goal.z(), 1e-5f);
    // Half way, and nothing without a valid head.
    BodyFrame h = before;
    anchor_head(in, 1.f, 0.5f, true, j, &h);
    EXPECT_LT((h.positions[kHead] - 0.5f * (before.positions[kHead] + head_goal)).norm(), 1e-5f);
    in.flags = kLeftValid | kRightValid;
    BodyFrame k = before;
    EXPECT_EQ(anchor_head(in, 1.f, 1.f, true, j, &k), Vector3f::Zero());
    EXPECT_EQ(k.positions[kHead], before.positions[kHead]);
}

// The head looks where the headset does (the headset's frame is the head's), its top turning with
// it about the Head joint; the rest of the body stays; an untracked or broken headset changes nothing.
TEST(BodyFit, FaceHeadsetTurnsTheHeadAsTheHeadsetIs) {
    const BodyFrame before = body_from(bent_left_arm());
    const FitJoints j(default_skeleton());
    TrackingSample in;
    in.flags = kAllValid;
    in.head.orientation = quat_from_axis_angle(Vector3f(0.4f, -0.6f, 0.2f));
    BodyFrame f = before;
    face_headset(in, j, &f);
    EXPECT_LT(f.orientations[kHead].angularDistance(in.head.orientation), 1e-5f);
    const Vector3f top = f.positions[kHeadTopEnd] - f.positions[kHead];
    EXPECT_NEAR(top.norm(), (before.positions[kHeadTopEnd] - before.positions[kHead]).norm(), 1e-5f);
    EXPECT_LT((top - in.head.orientation * default_skeleton().offsets[kHeadTopEnd]).norm(), 1e-5f);
    EXPECT_LT(f.orientations[kHeadTopEnd].angularDistance(in.head.orientation), 1e-5f);
    for (int k = 0; k < kNumAvatarJoints; ++k) {
        if (k == kHeadTopEnd) continue;
        EXPECT_EQ(f.positions[size_t(k)], before.positions[size_t(k)]) << k;
    }
    for (const uint32_t flags : {uint32_t(kLeftValid | kRightValid), uint32_t(kAllValid)}) {
        TrackingSample bad = in;
        bad.flags = flags;
        if (flags == uint32_t(kAllValid)) bad.head.orientation.coeffs() << 0.f, std::nanf(""), 0.f, 1.f;
        BodyFrame g = before;
        face_headset(bad, j, &g);
        EXPECT_EQ(g.positions[kHeadTopEnd], before.positions[kHeadTopEnd]);
        EXPECT_EQ(g.orientations[kHead].coeffs(), before.orientations[kHead].coeffs());
    }
}

TEST(BodyFit, ReachHandsPutsWristsOnReachableControllers) {
    const Skeleton& s = default_skeleton();
    BodyFrame f = body_from(bent_left_arm());
    const BodyFrame before = f;
    TrackingSample in;
    in.flags = kAllValid;
    in.left.orientation = quat_from_axis_angle(Vector3f(0.3f, -0.2f, 0.9f));
    const Vector3f left_goal = before.positions[kLeftArm] + Vector3f(-0.1f, -0.2f, -0.3f);  // 0.37 m: reachable
    in.left.position = left_goal + wrist_from_grip(in.left.orientation, true) * grip_offset(true);
    in.right.position = before.positions[kRightArm] + Vector3f(0.3f, 0.9f, -0.5f);  // 1.07 m up-forward: out of reach
    reach_hands(in, 1.f, FitJoints(s), 0.f, &f);
    const auto& P = f.positions;
    EXPECT_LT((P[kLeftHand] - left_goal).norm(), 1e-3f);
    EXPECT_NEAR((P[kLeftForeArm] - P[kLeftArm]).norm(), s.offsets[kLeftForeArm].norm(), 1e-4f);
    EXPECT_NEAR((P[kLeftHand] - P[kLeftForeArm]).norm(), s.offsets[kLeftHand].norm(), 1e-4f);
    // Orientations follow the bones: the forearm's rest direction (-X), rotated, points at the wrist.
    EXPECT_LT(((f.orientations[kLeftForeArm] * Vector3f(-1.f, 0.f, 0.f)) - (P[kLeftHand] - P[kLeftForeArm]).normalized())
                  .norm(),
              1e-3f);
    // The hand takes the orientation of the wrist that holds the controller so.
    EXPECT_LT(f.orientations[kLeftHand].angularDistance(wrist_from_grip(in.left.orientation, true)), 1e-4f);
    const float reach = s.offsets[kRightForeArm].norm() + s.offsets[kRightHand].norm();
    EXPECT_NEAR((P[kRightHand] - P[kRightArm]).norm(), reach, 2e-3f);
    const Vector3f right_goal = wrist_target(in.right, false, 1.f);
    EXPECT_GT((P[kRightHand] - P[kRightArm]).normalized().dot((right_goal - P[kRightArm]).normalized()), 0.999f);
    // Out of reach, the clavicle turned the shoulder joint towards the target, by its limit
    // (about 26 degrees), keeping the clavicle's length; the reachable side's clavicle stayed.
    const Vector3f c0 = before.positions[kRightArm] - before.positions[kRightShoulder];
    const Vector3f c1 = P[kRightArm] - P[kRightShoulder];
    EXPECT_NEAR(c1.norm(), c0.norm(), 1e-4f);
    EXPECT_NEAR(std::acos(std::clamp(c0.normalized().dot(c1.normalized()), -1.f, 1.f)), 0.45f, 1e-3f);
    EXPECT_LT((P[kRightArm] - right_goal).norm(), (before.positions[kRightArm] - right_goal).norm() - 0.03f);
    // The rest of the body did not move.
    EXPECT_EQ(P[kHead], before.positions[kHead]);
    EXPECT_EQ(P[kRightShoulder], before.positions[kRightShoulder]);
    EXPECT_EQ(P[kLeftArm], before.positions[kLeftArm]);
    // An untracked controller leaves its arm alone.
    BodyFrame g = before;
    in.flags = kHeadValid;
    reach_hands(in, 1.f, FitJoints(s), 0.f, &g);
    EXPECT_EQ(g.positions[kLeftHand], before.positions[kLeftHand]);
}

// The elbow's side: a true arm, the estimate's turned about the shoulder-wrist line (the same
// wrist, the elbow elsewhere on its circle, the wrist straight in both). The controller says how
// the hand is turned: with elbow_from_hand 1 the served elbow is the true one, with 0 the
// estimate's, half-way between them with 0.5.
TEST(BodyFit, ReachHandsTurnsTheElbowToTheSideTheControllerImplies) {
    const Skeleton& s = default_skeleton();
    const BodyFrame estimate = body_from(bent_left_arm());
    const Vector3f a = estimate.positions[kLeftArm], wrist = estimate.positions[kLeftHand];
    const Quaternionf swivel(Eigen::AngleAxisf(1.4f, (wrist - a).normalized()));
    const Vector3f true_elbow = a + swivel * (estimate.positions[kLeftForeArm] - a);
    const Quaternionf true_hand = swivel * estimate.orientations[kLeftHand];
    ASSERT_GT((true_elbow - estimate.positions[kLeftForeArm]).norm(), 0.1f);
    TrackingSample in;
    in.flags = kHeadValid | kLeftValid;
    in.left.orientation = grip_from_wrist(true_hand, true);
    in.left.position = wrist + true_hand * grip_offset(true);
    auto served_elbow = [&](float share) {
        BodyFrame f = estimate;
        reach_hands(in, 1.f, FitJoints(s), share, &f);
        EXPECT_LT((f.positions[kLeftHand] - wrist).norm(), 1e-3f) << share;
        EXPECT_NEAR((f.positions[kLeftForeArm] - a).norm(), s.offsets[kLeftForeArm].norm(), 1e-4f) << share;
        return f.positions[kLeftForeArm];
    };
    EXPECT_LT((served_elbow(1.f) - true_elbow).norm(), 1e-3f);
    EXPECT_LT((served_elbow(0.f) - estimate.positions[kLeftForeArm]).norm(), 1e-3f);
    const Vector3f half = a + Quaternionf(Eigen::AngleAxisf(0.7f, (wrist - a).normalized())) * (estimate.positions[kLeftForeArm] - a);
    EXPECT_LT((served_elbow(0.5f) - half).norm(), 1e-3f);
    // A controller orientation that is no rotation: the estimate's side, nothing that is not finite.
    in.left.orientation.coeffs() << 0.f, 0.f, 0.f, 0.f;
    BodyFrame g = estimate;
    reach_hands(in, 1.f, FitJoints(s), 1.f, &g);
    for (int k = 0; k < kNumAvatarJoints; ++k) EXPECT_TRUE(g.positions[size_t(k)].allFinite());
}

// The channel bank is the One-Euro filter of Casiez et al. (2012) on every channel: each channel
// as the paper's scalar filter (written out here) has it, whatever the other channels do.
TEST(BodyFit, OneEuroChannelsIsTheOneEuroFilterOnEachChannel) {
    struct Scalar {  // the paper's filter: alpha = 1 / (1 + tau / dt), tau = 1 / (2 pi cutoff)
        float min_cutoff, beta, d_cutoff;
        bool started = false;
        float x = 0.f, dx = 0.f;
        float filter(float v, float dt) {
            auto alpha = [dt](float cutoff) { return 1.f / (1.f + 1.f / (2.f * 3.14159265f * cutoff) / dt); };
            if (!started) {
                started = true;
                x = v;
                return v;
            }
            dx += alpha(d_cutoff) * ((v - x) / dt - dx);
            x += alpha(min_cutoff + beta * std::fabs(dx)) * (v - x);
            return x;
        }
    };
    constexpr int n = 7;  // not a multiple of any vector width
    OneEuroChannels bank;
    bank.configure(2.f, 0.7f, 1.f);
    std::array<Scalar, n> ref;
    ref.fill(Scalar{2.f, 0.7f, 1.f});
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0.f, 0.01f);
    float worst = 0.f;
    for (int k = 0; k < 200; ++k) {
        const float dt = k % 3 ? 1.f / 30.f : 1.f / 90.f, t = float(k) / 30.f;
        std::array<float, n> x;
        for (int c = 0; c < n; ++c) x[size_t(c)] = float(c) * std::sin(float(c + 1) * t) + (c % 2 ? noise(rng) : 0.f);
        std::array<float, n> expected;
        for (int c = 0; c < n; ++c) expected[size_t(c)] = ref[size_t(c)].filter(x[size_t(c)], dt);
        bank.filter(x.data(), n, dt);
        for (int c = 0; c < n; ++c) worst = std::max(worst, std::fabs(x[size_t(c)] - expected[size_t(c)]));
    }
    EXPECT_LT(worst, 1e-5f);
    // After a reset the bank starts again at its input.
    bank.reset();
    std::array<float, n> x;
    x.fill(3.f);
    bank.filter(x.data(), n, 1.f / 30.f);
    for (float v : x) EXPECT_EQ(v, 3.f);
}

TEST(BodyFit, SmootherCutsNoiseAndHoldsStillBodies) {
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    const BodyFrame still = body_from(local);
    std::mt19937 rng(3);
    std::normal_distribution<float> n(0.f, 0.01f);
    auto second_difference = [&](float strength) {
        BodySmoother sm(strength);
        double sum = 0.0;
        Vector3f prev = Vector3f::Zero(), prev2 = Vector3f::Zero();
        for (int k = 0; k < 300; ++k) {
            BodyFrame f = still;
            f.positions[kHead] += Vector3f(n(rng), n(rng), n(rng));
            sm.apply(&f, 1.f / 30.f);
            if (k > 30) sum += (f.positions[kHead] - 2.f * prev + prev2).norm();
            prev2 = prev;
            prev = f.positions[kHead];
        }
        return sum;
    };
    const double raw = second_difference(0.f), smoothed = second_difference(0.5f);
    EXPECT_LT(smoothed, 0.3 * raw) << "raw " << raw << " smoothed " << smoothed;
    // A body that does not move comes out exactly as it went in.
    BodySmoother sm(1.f);
    BodyFrame f = still;
    for (int k = 0; k < 10; ++k) {
        f = still;
        sm.apply(&f, 1.f / 30.f);
    }
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        EXPECT_LT((f.positions[size_t(j)] - still.positions[size_t(j)]).norm(), 1e-6f);
        EXPECT_LT(f.orientations[size_t(j)].angularDistance(still.orientations[size_t(j)]), 1e-4f);
    }
    EXPECT_FALSE(BodySmoother(0.f).enabled());
}

// The speed coefficient: a hand moving at 1 m/s lags behind by less with the seated beta than with
// the standing one at the same strength, and a hand that only trembles (3 mm at 7 Hz, too fast for
// the 1 Hz speed estimate to count as motion) is damped about as much by both.
TEST(BodyFit, SmootherBetaLagsAMovingHandLessAndStillDampsTremor) {
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    const BodyFrame still = body_from(local);
    const float dt = 1.f / 30.f;
    auto lag = [&](float beta) {  // metres behind a 1 m/s sweep after one second
        BodySmoother sm(kSeatedSmoothing, beta);
        float behind = 0.f;
        for (int k = 0; k <= 30; ++k) {
            BodyFrame f = still;
            f.positions[kLeftHand].x() += 1.f * dt * k;
            const float want = f.positions[kLeftHand].x();
            sm.apply(&f, dt);
            behind = want - f.positions[kLeftHand].x();
        }
        return behind;
    };
    auto tremor = [&](float beta) {  // mean |x| of the smoothed tremor over the last two seconds
        BodySmoother sm(kSeatedSmoothing, beta);
        double sum = 0.0;
        for (int k = 0; k < 120; ++k) {
            BodyFrame f = still;
            f.positions[kLeftHand].x() += 0.003f * std::sin(2.f * 3.14159265f * 7.f * dt * k);
            sm.apply(&f, dt);
            if (k >= 60) sum += std::abs(f.positions[kLeftHand].x() - still.positions[kLeftHand].x());
        }
        return sum / 60.0;
    };
    const float slow = lag(kStandingSmoothingBeta), fast = lag(kSeatedSmoothingBeta);
    EXPECT_GT(slow, 0.05f);         // 1.6 Hz at rest, two stages: about 0.1 s behind
    EXPECT_LT(fast, 0.6f * slow);   // the seated beta opens the cutoff as the hand moves
    const double damped_slow = tremor(kStandingSmoothingBeta), damped_fast = tremor(kSeatedSmoothingBeta);
    EXPECT_LT(damped_slow, 0.2 * 0.003 * 2 / 3.14159265);  // under a fifth of the raw tremor's mean |x|
    EXPECT_LT(damped_fast, 1.5 * damped_slow + 1e-5);
}

// Seated intent's lock (kSeatedFootLock) holds a foot the estimate slides at 0.3 m/s, up to 20 cm
// of stretch; the standing lock lets it slide (faster than its 0.25 m/s contact).
TEST(BodyFit, SeatedFootLockHoldsASlowerSlideLonger) {
    const Skeleton& s = default_skeleton();
    const FitJoints j(s);
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    local[kLeftUpLeg] = quat_from_axis_angle(Vector3f(0.5f, 0.f, 0.f));  // knee bent: room to stretch
    local[kLeftLeg] = quat_from_axis_angle(Vector3f(-1.0f, 0.f, 0.f));
    local[kLeftFoot] = quat_from_axis_angle(Vector3f(0.5f, 0.f, 0.f));
    auto slid = [&](const FootLock::Options& o, int frames) {  // the toe's horizontal distance from its first place
        FootLock lock(o);
        Vector3f first = Vector3f::Zero();
        float d = 0.f;
        for (int k = 0; k < frames; ++k) {
            BodyFrame f;
            f.valid = true;
            f.joint_count = s.size();
            Vector3f root = s.offsets[0];
            root.x() += 0.01f * float(k);  // 0.3 m/s at 30 Hz
            forward_kinematics(s, local.data(), root, f.positions.data(), f.orientations.data());
            const Vector3f down(0.f, f.positions[kLeftToeBase].y() - 0.02f, 0.f);  // the bent leg's toe 2 cm up
            for (int i = 0; i < f.joint_count; ++i) f.positions[size_t(i)] -= down;
            lock.apply(j, 1.f, 1.f / 30.f, &f);
            if (k == 0) first = f.positions[kLeftToeBase];
            d = Vector3f(f.positions[kLeftToeBase] - first).cwiseProduct(Vector3f(1, 0, 1)).norm();
        }
        return d;
    };
    EXPECT_LT(slid(kSeatedFootLock, 16), 2e-3f);  // 15 cm of the estimate's slide: still pinned
    EXPECT_GT(slid(FootLock::Options{}, 16), 0.05f);  // let go: eased most of the way to the estimate
}

TEST(BodyFit, FootLockKeepsAPlantedFootWhereItTouched) {
    // A standing body whose root slides 0.5 cm per frame (15 cm/s at 30 Hz): the feet, on the
    // floor, are pinned, the legs bend to keep them there (bone lengths kept); beyond release_m the
    // pin is let go, the foot eases back to the estimate and is pinned anew there; a raised foot is
    // never pinned.
    const Skeleton& s = default_skeleton();
    const FitJoints j(s);
    std::array<Quaternionf, kNumAvatarJoints> local;
    local.fill(Quaternionf::Identity());
    local[kLeftUpLeg] = quat_from_axis_angle(Vector3f(0.3f, 0.f, 0.f));  // knee a little bent
    local[kLeftLeg] = quat_from_axis_angle(Vector3f(-0.6f, 0.f, 0.f));
    local[kLeftFoot] = quat_from_axis_angle(Vector3f(0.3f, 0.f, 0.f));
    FootLock lock;
    const float dt = 1.f / 30.f;
    Vector3f pin = Vector3f::Zero();
    bool released = false;
    for (int k = 0; k < 40; ++k) {
        BodyFrame f;
        f.valid = true;
        f.joint_count = s.size();
        Vector3f root = s.offsets[0];
        root.y() -= 0.02f;  // the bent leg's toe just above the floor
        root.x() += 0.005f * float(k);
        forward_kinematics(s, local.data(), root, f.positions.data(), f.orientations.data());
        f.positions[kRightToeBase].y() = 0.2f;  // the right foot is in the air
        const Vector3f estimated_right = f.positions[kRightToeBase];
        const Vector3f estimated = f.positions[kLeftToeBase];
        ASSERT_LT(estimated.y(), 0.05f);
        lock.apply(j, 1.f, dt, &f);
        EXPECT_EQ(f.positions[kRightToeBase], estimated_right);
        if (k == 0) pin = f.positions[kLeftToeBase];
        const float moved = 0.005f * float(k);
        if (moved < 0.11f) {  // pinned
            EXPECT_LT(Vector3f(f.positions[kLeftToeBase] - pin).cwiseProduct(Vector3f(1, 0, 1)).norm(), 2e-3f) << k;
            EXPECT_NEAR((f.positions[kLeftLeg] - f.positions[kLeftUpLeg]).norm(), s.offsets[kLeftLeg].norm(), 1e-4f);
            EXPECT_NEAR((f.positions[kLeftFoot] - f.positions[kLeftLeg]).norm(), s.offsets[kLeftFoot].norm(), 1e-4f);
        } else if (moved > 0.125f && (f.positions[kLeftToeBase] - estimated).norm() < 1e-3f) {
            released = true;  // let go, eased out, and pinned again where the estimate is now
        }
    }
    EXPECT_TRUE(released);
}
