#include "training/train_data.h"

#include <stdexcept>

#include "estimator/pose_codec.h"
#include "estimator/rotation.h"

namespace intentbody {

TrainingSequence make_training_sequence(const ModelMetadata& meta, float model_height_m, const DatasetClip& clip) {
    const int J = clip.target.num_joints();
    if (J != kNumAvatarJoints)
        throw std::invalid_argument("clip '" + clip.name + "': target has " + std::to_string(J) +
                                    " joints, expected the avatar's " + std::to_string(kNumAvatarJoints));
    if (clip.input.samples.empty() || clip.target.num_frames() == 0)
        throw std::invalid_argument("clip '" + clip.name + "': empty input recording or target");
    std::vector<SeatFrame> seats;
    TrainingSequence seq;
    seq.name = clip.name;
    seq.operator_id = clip.operator_id;
    seq.label = clip.label;
    seq.group = clip.group;
    const bool scaled = meta.input_scale == InputScale::kUserHeight;
    const float tracked_m = tracked_height_m(clip), target_m = clip.target.skeleton.height();
    if (scaled && !(model_height_m > 0.f && target_m > 0.f && tracked_m > 0.f))
        throw std::invalid_argument("clip '" + clip.name + "': input_scale \"user_height\" needs heights > 0 (model " +
                                    std::to_string(model_height_m) + " m, target " + std::to_string(target_m) +
                                    " m, tracked person " + std::to_string(tracked_m) + " m)");
    const float person_scale = scaled ? tracked_m / model_height_m : 1.f;
    const float target_scale = scaled ? target_m / model_height_m : 1.f;
    const std::vector<float> feats =
        features_for_recording(meta, clip.input.samples, &seq.times, &seats, person_scale);
    const int T = int(seq.times.size());
    if (T == 0) throw std::invalid_argument("clip '" + clip.name + "': the recording yields no model frame");
    const int fd = int(feats.size()) / T;
    seq.features = Eigen::Map<const Eigen::MatrixXf>(feats.data(), fd, T);
    const int pd = pose_dims(meta.rotation, J);
    seq.pose.resize(pd, T);
    seq.root.resize(kRootDims, T);
    const TargetPlacement place = placement_for(clip, seats[0]);
    const double t0 = clip.input.samples.front().t;
    std::vector<Eigen::Quaternionf> local(static_cast<size_t>(J));
    Eigen::Vector3f prev_hips = Eigen::Vector3f::Zero();
    for (int k = 0; k < T; ++k) {
        Eigen::Vector3f hips;
        sample_clip(clip.target, seq.times[size_t(k)] - t0, local.data(), &hips);
        hips = place.apply(hips);
        local[0] = hips_in_body_frame(place.apply(local[0]), seats[size_t(k)].yaw);
        encode_pose(meta.rotation, local.data(), J, seq.pose.col(k).data());
        const Eigen::Vector3f root = meta.root_output == RootOutput::kSeatOffset
                                         ? encode_root_offset(hips, seats[size_t(k)].origin, seats[size_t(k)].yaw)
                                         : encode_root_step(k == 0 ? hips : prev_hips, hips, seats[size_t(k)].yaw);
        for (int i = 0; i < 3; ++i) seq.root(i, k) = root[i] / target_scale;
        prev_hips = hips;
    }
    return seq;
}

ChunkSampler::ChunkSampler(std::vector<const Eigen::MatrixXf*> inputs, std::vector<const Eigen::MatrixXf*> targets,
                           int batch, int steps, uint64_t seed)
    : in_(std::move(inputs)), out_(std::move(targets)), batch_(batch), steps_(steps), rng_(seed) {
    if (in_.empty() || in_.size() != out_.size())
        throw std::invalid_argument("ChunkSampler: need as many target as input sequences, and at least one");
    if (batch <= 0 || steps <= 0) throw std::invalid_argument("ChunkSampler: batch and steps must be positive");
    for (size_t i = 0; i < in_.size(); ++i) {
        if (in_[i]->cols() != out_[i]->cols() || in_[i]->cols() == 0)
            throw std::invalid_argument("ChunkSampler: sequence " + std::to_string(i) + " has " +
                                        std::to_string(in_[i]->cols()) + " input and " +
                                        std::to_string(out_[i]->cols()) + " target frames");
        if (in_[i]->rows() != in_[0]->rows() || out_[i]->rows() != out_[0]->rows())
            throw std::invalid_argument("ChunkSampler: sequence " + std::to_string(i) + " has different dimensions");
        total_ += in_[i]->cols();
    }
    seq_.assign(size_t(batch), 0);
    pos_.assign(size_t(batch), 0);
    since_reset_.assign(size_t(batch), 0);
    pending_reset_.assign(size_t(batch), 1);
    for (int b = 0; b < batch; ++b) {
        start_next(b);
        // Spread the streams' phases so chunks do not all start with fresh sequences.
        pos_[size_t(b)] = int(rng_.below(uint64_t(in_[size_t(seq_[size_t(b)])]->cols())));
    }
}

void ChunkSampler::start_next(int b) {
    seq_[size_t(b)] = int(rng_.below(in_.size()));
    pos_[size_t(b)] = 0;
    since_reset_[size_t(b)] = 0;
    pending_reset_[size_t(b)] = 1;
}

void ChunkSampler::next(SequenceChunk& c) {
    const int in = int(in_[0]->rows()), out = int(out_[0]->rows());
    c.steps = steps_;
    c.batch = batch_;
    c.inputs.resize(in, steps_ * batch_);
    c.targets.resize(out, steps_ * batch_);
    c.reset.assign(size_t(steps_ * batch_), 0);
    c.weight.resize(steps_ * batch_);
    const bool noisy = noise_.size() == in;
    for (int t = 0; t < steps_; ++t)
        for (int b = 0; b < batch_; ++b) {
            const size_t sb = size_t(b);
            if (pos_[sb] >= in_[size_t(seq_[sb])]->cols()) start_next(b);
            const int col = t * batch_ + b;
            const Eigen::MatrixXf& X = *in_[size_t(seq_[sb])];
            c.inputs.col(col) = X.col(pos_[sb]);
            if (noisy)
                for (int i = 0; i < in; ++i) c.inputs(i, col) += noise_[i] * rng_.normal();
            c.targets.col(col) = out_[size_t(seq_[sb])]->col(pos_[sb]);
            c.reset[size_t(col)] = pending_reset_[sb];
            pending_reset_[sb] = 0;
            c.weight[col] = since_reset_[sb] < warmup_ ? warmup_weight_ : 1.f;
            ++pos_[sb];
            ++since_reset_[sb];
        }
}

}  // namespace intentbody
