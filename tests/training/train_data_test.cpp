// Training targets decode back to the target motion exactly as the estimator decodes them, and
// the chunk sampler walks sequences in order with resets at their starts.
#include <gtest/gtest.h>

#include "estimator/pose_codec.h"
#include "estimator/rotation.h"
#include "training/train_data.h"
#include "support/toy_dataset.h"

namespace intentbody {
namespace {

TEST(TrainData, TargetsDecodeToTheTargetMotion) {
    const auto clips = toy::dataset(1, 3, "T1", "creator");
    for (const auto rep : {RotationRep::kAxisAngle, RotationRep::kSixD}) {
        ModelMetadata meta;
        meta.rotation = rep;
        const DatasetClip& clip = clips[1];  // squat: root moves
        const TrainingSequence seq = make_training_sequence(meta, default_skeleton().height(), clip);
        std::vector<double> times;
        std::vector<SeatFrame> seats;
        features_for_recording(meta, clip.input.samples, &times, &seats);
        ASSERT_EQ(int(times.size()), seq.pose.cols());
        ASSERT_GT(seq.pose.cols(), 100);
        const int J = kNumAvatarJoints;
        std::vector<Eigen::Quaternionf> dec(J), ref(J);
        Eigen::Vector3f hips = Eigen::Vector3f::Zero();
        for (int k = 0; k < seq.pose.cols(); ++k) {
            decode_pose(rep, seq.pose.col(k).data(), J, dec.data());
            dec[0] = hips_in_world(dec[0], seats[size_t(k)].yaw);
            Eigen::Vector3f root;
            sample_clip(clip.target, times[size_t(k)], ref.data(), &root);
            for (int j = 0; j < J; ++j) ASSERT_LT(rotation_angle_between(dec[j], ref[j]), 1e-3f) << "frame " << k << " joint " << j;
            const Eigen::Vector3f step = seq.root.col(k);
            hips = k == 0 ? root : apply_root_step(hips, step, seats[size_t(k)].yaw);
            if (k == 0) {
                EXPECT_FLOAT_EQ(step.x(), 0.f);
            }
            ASSERT_LT((hips - root).norm(), 1e-4f) << "frame " << k;
        }
    }
}

// input_scale "user_height": a person 1.1 times the skeleton's size doing the same motion 1.1 times
// as large gives the skeleton-size features and root targets; without the key their metres.
TEST(TrainData, AUserHeightModelLearnsEveryPersonAtTheSkeletonsSize) {
    const DatasetClip clip = toy::dataset(1, 3, "T1", "creator")[1];  // squat: the root moves
    const float k = 1.1f;
    DatasetClip big = clip;
    big.target = body_scaled(clip.target, k);
    for (TrackingSample& s : big.input.samples)
        for (Pose* p : {&s.head, &s.left, &s.right}) p->position *= k;
    ASSERT_NEAR(tracked_height_m(big), k * tracked_height_m(clip), 1e-4f);  // a direct clip: the target's
    ModelMetadata meta;
    meta.feature_frame = FeatureFrame::kHead;
    meta.input_scale = InputScale::kUserHeight;
    const float h = default_skeleton().height();
    const TrainingSequence a = make_training_sequence(meta, h, clip), b = make_training_sequence(meta, h, big);
    ASSERT_EQ(a.features.cols(), b.features.cols());
    EXPECT_LT((a.features - b.features).cwiseAbs().maxCoeff(), 2e-3f);
    EXPECT_LT((a.root - b.root).cwiseAbs().maxCoeff(), 1e-4f);
    EXPECT_LT((a.pose - b.pose).cwiseAbs().maxCoeff(), 1e-5f);
    meta.input_scale = InputScale::kNone;
    const TrainingSequence m = make_training_sequence(meta, h, big);
    EXPECT_GT((m.root - a.root).cwiseAbs().maxCoeff(), 0.05f);  // the Hips' height, 1.1 times
}

TEST(TrainData, SeatedTargetsStartAtTheSeatFacingItsHeading) {
    auto clips = toy::dataset(1, 4, "T1", "creator");
    DatasetClip clip = clips[0];
    clip.mode = "seated";
    SeatFrame seat;
    seat.origin = Eigen::Vector3f(2.f, 0.f, 1.f);
    seat.yaw = 1.2f;
    const TargetPlacement p = placement_for(clip, seat);
    const Eigen::Vector3f h = p.apply(clip.target.root[0]);
    EXPECT_NEAR(h.x(), 2.f, 1e-5f);
    EXPECT_NEAR(h.z(), 1.f, 1e-5f);
    EXPECT_NEAR(h.y(), clip.target.root[0].y(), 1e-6f);
    EXPECT_NEAR(heading_of(p.apply(clip.target.frame_rotations(0)[0])), 1.2f, 1e-4f);
    clip.mode = "direct";
    const TargetPlacement q = placement_for(clip, seat);
    EXPECT_LT((q.apply(clip.target.root[5]) - clip.target.root[5]).norm(), 1e-6f);
}

TEST(TrainData, SamplerWalksSequencesAndResetsAtTheirStarts) {
    // Sequence i holds value 100 * i + frame, so every sampled column tells where it came from.
    std::vector<Eigen::MatrixXf> in(3), out(3);
    for (int i = 0; i < 3; ++i) {
        const int n = 5 + 3 * i;
        in[i].resize(1, n);
        out[i].resize(1, n);
        for (int f = 0; f < n; ++f) in[i](0, f) = out[i](0, f) = float(100 * i + f);
    }
    ChunkSampler s({&in[0], &in[1], &in[2]}, {&out[0], &out[1], &out[2]}, 4, 6, 7);
    s.set_warmup(2, 0.25f);
    SequenceChunk c;
    std::vector<float> last(4, -1.f);
    for (int chunk = 0; chunk < 20; ++chunk) {
        s.next(c);
        for (int t = 0; t < 6; ++t)
            for (int b = 0; b < 4; ++b) {
                const int col = t * 4 + b;
                const float v = c.inputs(0, col);
                EXPECT_EQ(v, c.targets(0, col));
                const bool continues = last[b] >= 0 && v == last[b] + 1.f && int(v) / 100 == int(last[b]) / 100;
                EXPECT_EQ(bool(c.reset[col]), !continues) << "chunk " << chunk << " col " << col;
                if (c.reset[col]) {
                    EXPECT_EQ(int(v) % 100, last[b] < 0 ? int(v) % 100 : 0);
                }
                last[b] = v;
            }
    }
    EXPECT_EQ(s.total_frames(), 5 + 8 + 11);
}

}  // namespace
}  // namespace intentbody
