// From dataset clips to what the two networks learn, at the model rate, and the sampler that cuts
// them into truncated-BPTT chunks.
//
// Per model frame k of a clip (times and seat frames exactly as the estimator computes them,
// features_for_recording):
//   features[k]  the pose network's input (features.h)
//   pose[k]      the target pose at that time, encoded by pose_codec (Hips relative to the seat
//                frame's yaw at k, as the estimator decodes it)
//   root[k]      root_output "step": the target root step (dx, y, dz) from frame k-1 to k in the
//                seat frame at k (frame 0: dx = dz = 0), as the estimator applies it;
//                "seat_offset": the target Hips relative to the seat frame at k
// Target time: the target clip's time 0 is the recording's first sample.
//
// Where the target is in the room: motion/target_placement.h.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "motion/dataset.h"
#include "motion/target_placement.h"
#include "estimator/features.h"
#include "estimator/model.h"
#include "training/train_lstm.h"
#include "training/train_rng.h"

namespace intentbody {

struct TrainingSequence {
    std::string name, operator_id, label, group;
    std::vector<double> times;   // model-frame times (recording clock)
    Eigen::MatrixXf features;    // [feature dims, T]
    Eigen::MatrixXf pose;        // [pose dims, T]
    Eigen::MatrixXf root;        // [3, T]
};

// model_height_m: the height of the model's skeleton; with input_scale "user_height" the
// features are scaled by the tracked person's height over it (motion/dataset.h
// tracked_height_m) and the root targets by the target's, as the estimator does at run time.
// Throws std::invalid_argument naming the clip when it yields no model frame or the target does
// not fit the model's skeleton.
TrainingSequence make_training_sequence(const ModelMetadata& meta, float model_height_m, const DatasetClip& clip);

// B streams walk through shuffled sequences; each chunk holds the next `steps` frames of every
// stream; a stream that finishes a sequence moves on to a random next one with a reset flag.
// Frames within `warmup` frames after a reset get loss weight `warmup_weight` (the state is still
// forming there). Deterministic for a seed.
class ChunkSampler {
public:
    // inputs[i] / targets[i]: [in, T_i] / [out, T_i]; the matrices must outlive the sampler.
    ChunkSampler(std::vector<const Eigen::MatrixXf*> inputs, std::vector<const Eigen::MatrixXf*> targets, int batch,
                 int steps, uint64_t seed);
    void next(SequenceChunk& chunk);
    // Optional Gaussian noise added to the inputs (std in raw input units, per dimension); the
    // root network gets it to see pose vectors as imperfect as the pose network's at run time.
    void set_input_noise(Eigen::VectorXf std_per_dim) { noise_ = std::move(std_per_dim); }
    void set_warmup(int frames, float weight) { warmup_ = frames, warmup_weight_ = weight; }
    long long total_frames() const { return total_; }

private:
    void start_next(int stream);
    std::vector<const Eigen::MatrixXf*> in_, out_;
    int batch_, steps_;
    TrainRng rng_;
    std::vector<int> seq_, pos_, since_reset_;
    std::vector<uint8_t> pending_reset_;
    Eigen::VectorXf noise_;
    int warmup_ = 0;
    float warmup_weight_ = 1.f;
    long long total_ = 0;
};

}  // namespace intentbody
