// Training a whole model (pose network, then root network) from dataset clips: the engine behind
// `intentbody train`. Clips are split by clip into training and validation sets; each network
// keeps the weights of its best validation loss; progress goes to a callback; the state after
// every validation is saved as a checkpoint that a later run with the same configuration resumes.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "motion/dataset.h"
#include "estimator/model.h"

namespace intentbody {

struct TrainConfig {
    // Model
    int hidden = 256;
    int layers = 1;
    RotationRep rotation = RotationRep::kAxisAngle;
    FeatureFrame feature_frame = FeatureFrame::kBodyRelative;
    std::string feature_set = "paper30";
    double frame_rate_hz = 30.0;
    std::string mode = "seated-intent";  // metadata only
    RootOutput root_output = RootOutput::kStep;  // "root_output": "step" | "seat_offset" (pose_codec.h)
    InputScale input_scale = InputScale::kNone;  // "input_scale": "none" | "user_height" (model.h)
    // Data
    std::vector<std::string> groups = {"creator"};  // clips of these groups train; empty = all
    // "target" | "operator": seated clips of simulated operators learn the target on the operator's
    // clock (dataset.h put_on_operator_clock), in step with their expression, not with what they watched
    std::string target_clock = "target";
    double validation_fraction = 0.1;
    // Optimisation (both networks)
    int batch = 32;
    int steps = 64;                 // truncated-BPTT chunk length, frames
    int pose_iterations = 3000;
    int root_iterations = 1500;
    float learning_rate = 2e-3f;
    float final_learning_rate = 1e-4f;  // cosine decay to this
    float clip_norm = 1.0f;
    int warmup_frames = 8;           // frames after a reset that count with weight 0.25
    float root_input_noise = 0.1f;   // noise on the root network's pose input, in pose std units
    float input_noise = 0.f;         // noise on the pose network's feature input, in feature std units
    float dropout = 0.f;             // pose network: dropout on the LSTM output before the readout
    // Optional pose-network loss terms (train_lstm.h ExtraLosses, docs/training.md); 0 = MSE only.
    float fk_weight = 0.f;           // x mean squared root-relative joint distance, m^2
    float velocity_weight = 0.f;     // x MSE of frame-to-frame pose-vector differences
    std::string fk_anchor = "Hips";  // the FK term's positions relative to this joint ("Hips" | "Head")
    int validate_every = 250;
    int threads = 2;
    uint64_t seed = 1;

    // Throws std::invalid_argument "CONFIG: field: expected ..., found ..." for bad values or
    // unknown fields. `name` is the file for messages.
    static TrainConfig from_json(const std::string& json_text, const std::string& name);
    std::string to_json() const;
};

// The clock a model was trained against (TrainConfig::target_clock, as its provenance records
// it): "operator" or "target" (also for models without that record).
std::string trained_target_clock(const Model& model);

struct TrainProgress {
    const char* network;  // "pose" | "root"
    int iteration, iterations;
    double train_loss, validation_loss;  // validation_loss < 0 when not measured at this report
    double frames_per_s, eta_s;
};

struct TrainResult {
    Model model;
    double pose_validation_loss = 0.0, root_validation_loss = 0.0;
    long long training_frames = 0, validation_frames = 0;
    int training_clips = 0, validation_clips = 0;
    double seconds = 0.0;
};

// `checkpoint_path` empty: no checkpoints. `provenance_json`: a JSON object merged into the
// model's metadata provenance (command, data, date), with the config and results added.
// `start` (fine-tuning): both networks start from this model's function instead of a fresh
// initialisation, renormalised for these data (train_lstm.h renormalise); its kind (feature set
// and frame, rotation, root output, input scale) and shape (hidden, layers) must be the config's,
// else std::invalid_argument names the field, the config's value and the model's.
TrainResult train_model(const std::vector<DatasetClip>& clips, const TrainConfig& config,
                        const std::string& checkpoint_path, const std::string& provenance_json,
                        const std::function<void(const TrainProgress&)>& progress = {}, const Model* start = nullptr);

// The same model with each network's output fixed at its training mean (Linear weights and bias
// zero): the trivial "mean pose" baseline, run through the same estimator.
Model mean_pose_model(const Model& trained);

}  // namespace intentbody
