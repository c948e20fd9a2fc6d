#include <gtest/gtest.h>

#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "estimator/pose_codec.h"
#include "estimator/rotation.h"
#include "estimator/resampler.h"
#include "training/random_model.h"

using namespace intentbody;

namespace {

TrackingSample seated_sample(double t, float head_x = 0.f) {
    TrackingSample s;
    s.t = t;
    const float w = float(std::sin(2.0 * t));
    s.head.position = Eigen::Vector3f(head_x + 0.05f * w, 1.2f, -0.1f);
    s.head.orientation = yaw_quat(0.2f * w);
    s.left.position = Eigen::Vector3f(head_x - 0.3f, 1.0f + 0.2f * w, -0.4f);
    s.right.position = Eigen::Vector3f(head_x + 0.3f, 1.0f - 0.2f * w, -0.4f);
    s.flags = kAllValid;
    return s;
}

// Root network that always says "no horizontal motion, Hips at 0.95 m".
Model still_root_model(int hidden, uint32_t seed) {
    Model m = random_model(hidden, seed);
    m.root.fc.weight.setZero();
    m.root.fc.bias.setZero();
    m.root.out_mean << 0.f, 0.95f, 0.f;
    return m;
}

}  // namespace

TEST(Estimator, StreamsAtModelRateWithFiniteBodies) {
    Estimator est(random_model(32, 1));
    EXPECT_DOUBLE_EQ(est.frame_rate_hz(), 30.0);
    BodyFrame f;
    int frames = 0;
    double last_t = -1;
    for (int k = 0; k <= 180; ++k) {
        if (!est.push(seated_sample(10.0 + k / 90.0), &f)) continue;
        ++frames;
        EXPECT_TRUE(f.valid);
        EXPECT_EQ(f.joint_count, 25);
        if (last_t >= 0) {
            EXPECT_NEAR(f.t - last_t, 1.0 / 30, 1e-9);
        }
        last_t = f.t;
        for (int j = 0; j < 25; ++j) {
            ASSERT_TRUE(f.positions[size_t(j)].allFinite());
            ASSERT_NEAR(f.orientations[size_t(j)].norm(), 1.f, 1e-4);
        }
    }
    EXPECT_EQ(frames, 61);
}

TEST(Estimator, StreamingEqualsOfflinePipeline) {
    const Model m = random_model(24, 2);
    Estimator est(m);
    std::vector<TrackingSample> rec;
    for (int k = 0; k <= 120; ++k) rec.push_back(seated_sample(k / 72.0 + 0.003 * (k % 3)));
    std::vector<double> times;
    const std::vector<float> feats = features_for_recording(m.meta, rec, &times);
    const WeightStorage storage = EstimatorOptions{}.storage;  // the networks as the estimator stores them
    LstmNetwork pose(m.pose, storage), root(m.root, storage);
    std::vector<float> p(75), r(3);
    size_t frame = 0;
    BodyFrame f;
    for (const auto& s : rec) {
        if (!est.push(s, &f)) continue;
        // push() may produce more than one frame per sample; replay up to the one it returned.
        while (frame < times.size() && times[frame] <= f.t + 1e-12) {
            pose.step(feats.data() + 30 * frame, p.data());
            root.step(p.data(), r.data());
            ++frame;
        }
        for (int i = 0; i < 75; ++i) ASSERT_FLOAT_EQ(est.last_pose_vector()[i], p[size_t(i)]);
        for (int i = 0; i < 3; ++i) ASSERT_FLOAT_EQ(est.last_root_vector()[i], r[size_t(i)]);
    }
    EXPECT_EQ(frame, times.size());
}

TEST(Estimator, ScalesToUserHeight) {
    const Model m = random_model(16, 3);
    EstimatorOptions o;
    o.smoothing = 0.f;  // One-Euro adapts to speed, which scales with the body
    EstimatorOptions os = o;
    os.user_height_m = 1.50f;
    Estimator tall(m, o), small(m, os);
    EXPECT_NEAR(small.skeleton().height(), 1.50f, 1e-5);
    BodyFrame a, b;
    for (int k = 0; k < 30; ++k) {
        tall.push(seated_sample(k / 60.0), &a);
        small.push(seated_sample(k / 60.0), &b);
    }
    const float la = (a.positions[kHead] - a.positions[kHips]).norm();
    const float lb = (b.positions[kHead] - b.positions[kHips]).norm();
    EXPECT_NEAR(lb / la, 1.50f / 1.75f, 1e-4);
    EXPECT_NEAR(b.positions[kHips].y() / a.positions[kHips].y(), 1.50f / 1.75f, 1e-4);
}

TEST(Estimator, ResetReplaysIdentically) {
    Estimator est(random_model(16, 4));
    BodyFrame a, b;
    for (int k = 0; k < 50; ++k) est.push(seated_sample(k / 90.0), &a);
    est.reset();
    for (int k = 0; k < 50; ++k) est.push(seated_sample(k / 90.0), &b);
    for (int j = 0; j < 25; ++j) EXPECT_EQ(a.positions[size_t(j)], b.positions[size_t(j)]);
}

TEST(Estimator, SeatedStaysAtSeatStandingFollowsHead) {
    const Model m = still_root_model(16, 5);
    EstimatorOptions standing;
    standing.seated = false;
    Estimator seated_est(m), standing_est(m, standing);
    BodyFrame a, b;
    // The user walks 1 m to +X over 2 s, then stays there 3 s.
    for (int k = 0; k <= 450; ++k) {
        const double t = k / 90.0;
        const float x = float(std::min(1.0, t / 2.0));
        seated_est.push(seated_sample(t, x), &a);
        standing_est.push(seated_sample(t, x), &b);
    }
    EXPECT_NEAR(a.positions[kHips].y(), 0.95f, 1e-5);
    // Seated: the Hips stay where the seat frame started (root network says no motion).
    EXPECT_NEAR(a.positions[kHips].x(), 0.f, 0.06f);
    // Standing: the avatar's head is pulled under the user's head.
    EXPECT_NEAR(b.positions[kHead].x(), 1.f, 0.1f);
}

TEST(Estimator, SeatOffsetModelPlacesTheHipsRelativeToTheSeat) {
    // A "seat_offset" root network that always says "0.3 m to the right of the seat, 0.9 m high":
    // the Hips are there every frame (nothing is summed), wherever the frame started.
    Model m = still_root_model(16, 5);
    m.meta.root_output = RootOutput::kSeatOffset;
    m.root.out_mean << 0.3f, 0.9f, 0.f;
    EstimatorOptions o;
    o.smoothing = 0.f;
    Estimator est(m, o);
    BodyFrame f;
    for (int k = 0; k <= 900; ++k) est.push(seated_sample(k / 90.0, 2.f), &f);  // 10 s seated at x = 2
    // Seat origin = the head's floor projection (x ~ 2, z ~ -0.1), facing -Z: right is +X.
    EXPECT_NEAR(f.positions[kHips].x(), 2.3f, 0.06f);
    EXPECT_NEAR(f.positions[kHips].y(), 0.9f, 1e-5f);
    EXPECT_NEAR(f.positions[kHips].z(), -0.1f, 0.06f);
}

TEST(Estimator, StandingFitsHeadAndHandsToTheTrackedPoints) {
    // Standing direct: whatever the network says, the avatar's Head joint sits under the headset
    // (tracker mounts, skeleton.h) and reachable wrists on their controllers.
    EstimatorOptions o;
    o.seated = false;
    Estimator est(random_model(16, 9), o);
    BodyFrame f;
    int checked = 0;
    for (int k = 0; k <= 180; ++k) {
        TrackingSample s = seated_sample(k / 90.0, 0.5f);
        s.head.position.y() = 1.65f;
        s.left.position = Eigen::Vector3f(0.2f, 1.3f, -0.35f);  // near the left shoulder
        if (!est.push(s, &f)) continue;
        // The frame is at the model time; compare with the sample the estimator resampled there.
        TrackingSample at = seated_sample(f.t, 0.5f);
        at.head.position.y() = 1.65f;
        EXPECT_LT((f.positions[kHead] - head_joint_target(at.head, 1.f)).norm(), 0.02f) << f.t;
        const Eigen::Vector3f goal = wrist_target(s.left, true, 1.f);
        const float reach = (f.positions[kLeftForeArm] - f.positions[kLeftArm]).norm() +
                            (f.positions[kLeftHand] - f.positions[kLeftForeArm]).norm();
        if ((goal - f.positions[kLeftArm]).norm() < reach - 0.01f) {
            EXPECT_LT((f.positions[kLeftHand] - goal).norm(), 0.01f);
            ++checked;
        }
    }
    EXPECT_GT(checked, 10);
}

TEST(Estimator, HoldsOneCopyOfTheWeights) {
    const Model m = random_model(200, 8);
    const size_t fp32_bytes = size_t(serialize_model(m).size());  // the model file: all weights, fp32
    for (WeightStorage st : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8}) {
        EstimatorOptions opt;
        opt.storage = st;
        const Estimator est(m, opt);
        // The target is <= 2x the weights; one packed copy costs 1x plus padding H to a multiple
        // of 32 (here 200 -> 224 units: +12%), so anything near 2x means a second copy is kept.
        EXPECT_LT(double(est.memory_bytes()), 1.3 * double(fp32_bytes)) << storage_name(st);
        EXPECT_GE(est.memory_bytes(), est.weight_bytes());
    }
}

TEST(Estimator, RejectsMismatchedModel) {
    Model m = random_model(8, 6);
    m.meta.feature_set = "paper30+ori";  // 42 inputs, but the network takes 30
    EXPECT_THROW(Estimator{m}, std::invalid_argument);
    m = random_model(8, 6);
    m.meta.rotation = RotationRep::kSixD;  // 150 outputs expected, network gives 75
    EXPECT_THROW(Estimator{m}, std::invalid_argument);
}

TEST(Estimator, SixDModelRuns) {
    Estimator est(random_model(16, 7, 1, RotationRep::kSixD, "paper30+ori"));
    BodyFrame f;
    bool any = false;
    for (int k = 0; k < 30; ++k) any |= est.push(seated_sample(k / 90.0), &f);
    ASSERT_TRUE(any);
    for (int j = 0; j < 25; ++j) EXPECT_TRUE(f.positions[size_t(j)].allFinite());
}

namespace {
bool finite_body(const BodyFrame& f) {
    for (int j = 0; j < f.joint_count; ++j)
        if (!f.positions[size_t(j)].allFinite() || !f.orientations[size_t(j)].coeffs().allFinite()) return false;
    return true;
}
}  // namespace

TEST(Estimator, AbsurdTrackedPositionDoesNotPoisonLaterFrames) {
    // One finite but absurd tracked position (a runtime's garbage) must not move the standing body
    // by 3e38 m: the One-Euro filter's derivative would overflow to NaN and stay there, so every
    // later frame would be NaN (the layer's worker would publish nothing more).
    for (bool seated : {false, true})
        for (int part = 0; part < 3; ++part) {
            EstimatorOptions o;
            o.seated = seated;
            Estimator est(still_root_model(16, 3), o), clean(still_root_model(16, 3), o);
            BodyFrame f, c;
            int frames = 0;
            for (int k = 0; k <= 270; ++k) {
                TrackingSample s = seated_sample(k / 90.0);
                clean.push(s, &c);
                Pose* p[3] = {&s.head, &s.left, &s.right};
                if (k == 90) p[part]->position.setConstant(3e38f);
                if (!est.push(s, &f)) continue;
                ++frames;
                ASSERT_TRUE(f.valid) << "seated " << seated << " part " << part << " t " << f.t;
                ASSERT_TRUE(finite_body(f)) << "seated " << seated << " part " << part << " t " << f.t;
                EXPECT_LT(f.positions[kHead].norm(), 3.f) << "seated " << seated << " part " << part << " t " << f.t;
            }
            EXPECT_GT(frames, 85);
            // 2 s later the body is the one the same input without that sample gives, but for where
            // a foot happened to be pinned (the seat frame did not follow the garbage either; a
            // standing user's still feet stay where they were pinned: EstimatorOptions::still_feet;
            // after the restart the first pin steps to this random network's foot of that moment,
            // ik_body.h FootPlant, up to 17.5 cm from where the clean run's pinned).
            for (int j = 0; j < 25; ++j)
                EXPECT_LT((f.positions[size_t(j)] - c.positions[size_t(j)]).norm(), !seated && j >= kLeftUpLeg ? 0.20f : 0.05f)
                    << "seated " << seated << " part " << part << " joint " << j;
        }
}

TEST(Estimator, BodyBeyondReachIsInvalidAndTheStateRestarts) {
    // step_model_frame takes model-rate samples as they are (no resampler): a body that comes out
    // absurd or non-finite is not handed on as valid, and the next frames recover.
    EstimatorOptions o;
    o.seated = false;
    Estimator est(random_model(16, 3), o);
    BodyFrame f;
    int invalid = 0;
    for (int k = 0; k <= 90; ++k) {
        TrackingSample s = seated_sample(k / 30.0);
        if (k == 30) s.head.position.setConstant(3e38f);
        est.step_model_frame(s, &f);
        if (!f.valid) {
            ++invalid;
            continue;
        }
        ASSERT_TRUE(finite_body(f)) << f.t;
        ASSERT_LT(f.positions[kHips].norm(), kMaxTrackedDistanceM) << f.t;
        if (k > 32) {
            EXPECT_LT((f.positions[kHead] - head_joint_target(s.head, 1.f)).norm(), 0.02f) << f.t;
        }
    }
    EXPECT_GE(invalid, 1);
    EXPECT_LE(invalid, 2);
}

TEST(Estimator, PushAllGivesEveryFramePushProduces) {
    const Model m = random_model(16, 4);
    Estimator one(m), all(m);
    BodyFrame newest;
    BodyFrame frames[Estimator::kMaxFramesPerPush];
    std::vector<double> ts;
    for (int k = 0; k <= 60; ++k) {
        const double t = k / 20.0 + (k > 30 ? 0.4 : 0.0);  // 20 Hz input and a 0.4 s hitch
        const TrackingSample s = seated_sample(t);
        const bool got = one.push(s, &newest);
        const int n = all.push_all(s, frames);
        ASSERT_EQ(got, n > 0);
        for (int i = 0; i < n; ++i) {
            EXPECT_TRUE(frames[i].valid);
            if (!ts.empty()) {
                EXPECT_NEAR(frames[i].t - ts.back(), 1.0 / 30, 1e-9);
            }
            ts.push_back(frames[i].t);
        }
        if (n > 0) {
            EXPECT_EQ(frames[n - 1].t, newest.t);
            for (int j = 0; j < 25; ++j) EXPECT_EQ(frames[n - 1].positions[size_t(j)], newest.positions[size_t(j)]);
        }
    }
    EXPECT_EQ(ts.size(), size_t(std::floor((3.0 + 0.4) * 30 + 1e-9)) + 1);
}

TEST(Estimator, RejectsAUserHeightItCannotScaleTo) {
    // A skeleton of no height (no joint above the floor) scaled to the user gave an infinite scale
    // and NaN bodies; an infinite user height the same.
    Model flat = random_model(8, 6);
    for (size_t j = 1; j < flat.skeleton.offsets.size(); ++j) flat.skeleton.offsets[j].y() = -std::abs(flat.skeleton.offsets[j].y());
    flat.skeleton.offsets[0].y() = 0.f;
    EstimatorOptions o;
    o.user_height_m = 1.7f;
    EXPECT_THROW(Estimator(flat, o), std::invalid_argument);
    EXPECT_NO_THROW(Estimator(flat, EstimatorOptions{}));  // no user height: the skeleton as it is
    o.user_height_m = INFINITY;
    EXPECT_THROW(Estimator(random_model(8, 6), o), std::invalid_argument);
    o.user_height_m = 1.7f;
    EXPECT_NEAR(Estimator(random_model(8, 6), o).skeleton().height(), 1.7f, 1e-5f);
}
