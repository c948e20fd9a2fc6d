// Training of one network of the method (normalise -> stacked LSTM -> Linear, estimator/model.h)
// by truncated backpropagation through time, MSE loss in normalised output units (optionally plus
// FK-position and velocity terms, ExtraLosses below), gradient-norm clipping and Adam. The same
// NetworkWeights the estimator streams with are trained in place, so there is no conversion
// between a "training" and an "inference" model.
//
// Data layout: a chunk of `steps` frames for `batch` parallel streams, column t * batch + b holds
// stream b at step t. Streams carry their recurrent state from one chunk to the next (truncated
// BPTT: the state flows forward, gradients stop at the chunk boundary); a reset flag zeroes a
// stream's state before a step, which is how a stream moves on to a new clip, exactly as the
// streaming estimator starts every clip from a zero state.
//
// Both cores: the batch is split into column ranges computed on separate threads, and their
// gradients are summed in a fixed order, so results do not depend on thread timing.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "estimator/model.h"
#include "estimator/skeleton.h"

namespace intentbody {

struct SequenceChunk {
    int steps = 0, batch = 0;
    Eigen::MatrixXf inputs;       // [in, steps*batch], raw (the trainer applies in_mean/in_std)
    Eigen::MatrixXf targets;      // [out, steps*batch], raw (the trainer applies out_mean/out_std)
    std::vector<uint8_t> reset;   // [steps*batch]: 1 = zero the stream's state before this step
    Eigen::VectorXf weight;       // [steps*batch] loss weight per frame (0 skips a frame); empty = all 1
};

// Recurrent state of every stream, per layer: h and c are [H, batch].
struct StreamState {
    std::vector<Eigen::MatrixXf> h, c;
};
StreamState zero_state(const NetworkWeights& net, int batch);

struct AdamOptions {
    float learning_rate = 1e-3f;
    float beta1 = 0.9f, beta2 = 0.999f, epsilon = 1e-8f;
    float clip_norm = 1.0f;   // global gradient-norm clip; <= 0 disables
};

// Optional loss terms beside the MSE (docs/training.md). With both weights 0 (the default) the
// trainer computes exactly the MSE, bit for bit, and none of this code runs.
//   fk_weight       x the mean over joints of the squared distance (m^2) between the joints placed
//                   by forward kinematics of the de-normalised output and of the target, Hips at
//                   the origin (fk_grad.h); for pose networks, whose output is a pose vector of
//                   `rotation` on `skeleton`. With fk_anchor >= 0 the distances are between the
//                   joints' offsets from that joint (the Head: the served standing body is
//                   placed by its head, so an error in the spine moves every joint below it).
//   velocity_weight x the mean squared error of frame-to-frame output differences (normalised
//                   units) against the targets', over consecutive frames of a stream within one
//                   chunk (not across a reset, nor across the chunk boundary); a pair weighs the
//                   smaller of its two frames' weights.
struct ExtraLosses {
    float fk_weight = 0.f;
    float velocity_weight = 0.f;
    int fk_anchor = -1;  // joint the FK positions are taken relative to; -1: the Hips (the origin)
    Skeleton skeleton;  // used when fk_weight > 0
    RotationRep rotation = RotationRep::kAxisAngle;
};

// The unweighted terms of the last loss: loss = mse + fk_weight * fk_m2 + velocity_weight * velocity.
struct LossTerms {
    double mse = 0.0, fk_m2 = 0.0, velocity = 0.0;
};

// PyTorch's default initialisation (uniform +-1/sqrt(H) for the LSTM, +-1/sqrt(in) for the
// Linear), from a seed; normalisation stats are identity until set from data.
NetworkWeights init_network(int input_size, int hidden_size, int layers, int output_size, uint64_t seed);

// Sets in/out mean and std from data columns ([dim, n]); std floored at `min_std` so constant
// dimensions do not blow up.
void set_normalisation(NetworkWeights& net, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                       float min_std = 1e-3f);

// Sets the normalisation stats from data as set_normalisation does, and changes the first
// layer's input weights and bias and the readout so that the network computes the same function
// of its raw inputs as before (fine-tuning on data whose spread differs from the start's); an
// input whose old std was at the floor (held still in the start's data) starts unused instead,
// and an output the new data hold still keeps the start's std.
void renormalise(NetworkWeights& net, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                 float min_std = 1e-3f);

class LstmTrainer {
public:
    // `net` is trained in place and must outlive the trainer. threads: 1 or more column ranges.
    LstmTrainer(NetworkWeights& net, const AdamOptions& options, int threads = 2);
    ~LstmTrainer();
    LstmTrainer(const LstmTrainer&) = delete;
    LstmTrainer& operator=(const LstmTrainer&) = delete;

    // Throws std::invalid_argument for negative weights, or fk_weight > 0 when the network's output
    // is not a pose vector of `rotation` on `skeleton`.
    void set_extra_losses(const ExtraLosses& extra);

    // Dropout on the top layer's output before the Linear readout (inverted: kept units scaled by
    // 1 / (1 - p)), in every loss_and_gradient with a gradient; forward-only calls (validation) use
    // the whole layer. The mask is a function of `seed`, the optimisation step and the column, so
    // repeating a call without a step repeats it. p in [0, 1); 0 (the default) runs none of it.
    void set_dropout(float p, uint64_t seed);

    // Mean squared error (normalised units) over the chunk plus the extra terms (if set), and its
    // gradient into `out_grad` (same shapes as the network, overwritten). `state` is the state
    // before the chunk and is advanced to the state after it. `out_grad` may be null (forward
    // only: evaluation).
    double loss_and_gradient(const SequenceChunk& chunk, StreamState& state, NetworkWeights* out_grad);

    // One optimisation step: loss_and_gradient, clip, Adam update. Returns the loss before the step.
    double train_step(const SequenceChunk& chunk, StreamState& state);

    // Raw (de-normalised) outputs [out, steps*batch] of the last loss_and_gradient / train_step.
    const Eigen::MatrixXf& last_outputs() const { return outputs_; }
    const LossTerms& last_loss_terms() const { return terms_; }
    double last_gradient_norm() const { return grad_norm_; }
    long long adam_steps() const { return step_; }

    // Adam moments, for resumable checkpoints (same shapes as the network).
    NetworkWeights& adam_m() { return m_; }
    NetworkWeights& adam_v() { return v_; }
    void set_adam_steps(long long s) { step_ = s; }
    void set_learning_rate(float lr) { options_.learning_rate = lr; }

private:
    struct Worker;
    NetworkWeights& net_;
    AdamOptions options_;
    std::vector<std::unique_ptr<Worker>> workers_;
    NetworkWeights grad_, m_, v_;
    Eigen::MatrixXf outputs_;
    ExtraLosses extra_;
    float dropout_ = 0.f;
    uint64_t dropout_seed_ = 0;
    LossTerms terms_;
    double grad_norm_ = 0.0;
    long long step_ = 0;
};

// Every trainable tensor of a network (LSTM layers then Linear), as (pointer, size) spans in a
// fixed order; used by Adam, checkpoints and gradient checks.
struct TensorSpan {
    float* data;
    Eigen::Index size;
};
std::vector<TensorSpan> trainable_tensors(NetworkWeights& net);
NetworkWeights zeros_like(const NetworkWeights& net);

}  // namespace intentbody
