// The estimator's model: two networks (pose, root), normalisation stats, skeleton and metadata.
// Weights use PyTorch's nn.LSTM / nn.Linear layouts (gate order i, f, g, o), so a model trained
// in PyTorch and saved as safetensors with the names below loads unchanged:
//   pose.lstm.weight_ih_l{k} [4H, in], pose.lstm.weight_hh_l{k} [4H, H],
//   pose.lstm.bias_ih_l{k} [4H], pose.lstm.bias_hh_l{k} [4H], pose.fc.weight [out, H], pose.fc.bias [out],
//   pose.in_mean / pose.in_std [in], pose.out_mean / pose.out_std [out]; the same under "root.".
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimator/skeleton.h"

namespace intentbody {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct LstmLayerWeights {
    MatrixRM w_ih;  // [4H, in]
    MatrixRM w_hh;  // [4H, H]
    Eigen::VectorXf b_ih, b_hh;  // [4H]
    int input_size() const { return int(w_ih.cols()); }
    int hidden_size() const { return int(w_hh.cols()); }
};

struct LinearWeights {
    MatrixRM weight;       // [out, in]
    Eigen::VectorXf bias;  // [out]
};

// input -> (x - in_mean) / in_std -> LSTM layers -> Linear -> y * out_std + out_mean
struct NetworkWeights {
    std::vector<LstmLayerWeights> lstm;  // stacked layers, at least one
    LinearWeights fc;
    Eigen::VectorXf in_mean, in_std, out_mean, out_std;
    int input_size() const { return lstm.empty() ? 0 : lstm.front().input_size(); }
    int hidden_size() const { return lstm.empty() ? 0 : lstm.front().hidden_size(); }
    int output_size() const { return int(fc.bias.size()); }
};

// A network of this shape with every tensor sized as above (values left unset): the layers' w_ih
// [4H, in] (in = hidden for layers after the first), w_hh [4H, H], biases [4H]; fc [out, H]; stats.
inline NetworkWeights sized_network(Eigen::Index input_size, Eigen::Index hidden_size, int layers, Eigen::Index output_size) {
    NetworkWeights w;
    w.lstm.resize(size_t(layers));
    for (int l = 0; l < layers; ++l) {
        LstmLayerWeights& L = w.lstm[size_t(l)];
        L.w_ih.resize(4 * hidden_size, l == 0 ? input_size : hidden_size);
        L.w_hh.resize(4 * hidden_size, hidden_size);
        L.b_ih.resize(4 * hidden_size);
        L.b_hh.resize(4 * hidden_size);
    }
    w.fc.weight.resize(output_size, hidden_size);
    w.fc.bias.resize(output_size);
    w.in_mean.resize(input_size);
    w.in_std.resize(input_size);
    w.out_mean.resize(output_size);
    w.out_std.resize(output_size);
    return w;
}

// metadata "feature_frame": "body" (follows the seat slowly) | "room" | "head" (follows the head at once)
enum class FeatureFrame { kBodyRelative, kRoom, kHead };
inline constexpr const char* kFeatureFrameChoices = "\"body\", \"room\" or \"head\"";
inline const char* feature_frame_name(FeatureFrame f) {
    return f == FeatureFrame::kRoom ? "room" : f == FeatureFrame::kHead ? "head" : "body";
}
inline bool parse_feature_frame(const std::string& s, FeatureFrame* out) {
    for (FeatureFrame f : {FeatureFrame::kBodyRelative, FeatureFrame::kRoom, FeatureFrame::kHead})
        if (s == feature_frame_name(f)) return *out = f, true;
    return false;
}
enum class RotationRep { kAxisAngle, kSixD };          // metadata "rotation": "axis_angle" | "6d"
inline constexpr const char* kRotationChoices = "\"axis_angle\" or \"6d\"";
inline const char* rotation_name(RotationRep r) { return r == RotationRep::kSixD ? "6d" : "axis_angle"; }
inline bool parse_rotation(const std::string& s, RotationRep* out) {
    for (RotationRep v : {RotationRep::kAxisAngle, RotationRep::kSixD})
        if (s == rotation_name(v)) return *out = v, true;
    return false;
}
// What the root network's (x, z) mean (pose_codec.h); metadata "root_output", absent = "step".
enum class RootOutput { kStep, kSeatOffset };          // "step" | "seat_offset"
inline constexpr const char* kRootOutputChoices = "\"step\" or \"seat_offset\"";
inline const char* root_output_name(RootOutput r) { return r == RootOutput::kSeatOffset ? "seat_offset" : "step"; }
inline bool parse_root_output(const std::string& s, RootOutput* out) {
    for (RootOutput v : {RootOutput::kStep, RootOutput::kSeatOffset})
        if (s == root_output_name(v)) return *out = v, true;
    return false;
}
// What the lengths the networks see and give are measured in; metadata "input_scale", absent = "none".
// "user_height": in the model skeleton's size. Tracked positions, velocities and accelerations are
// divided by the tracked person's scale (their height / the skeleton's) before the pose network,
// and the root network's output is in the skeleton's size too (times the user's scale at run
// time, as for every model), so a short user standing looks like the skeleton standing, not
// like a tall one crouching. "none": the room's metres as they come.
enum class InputScale { kNone, kUserHeight };          // "none" | "user_height"
inline constexpr const char* kInputScaleChoices = "\"none\" or \"user_height\"";
inline const char* input_scale_name(InputScale s) { return s == InputScale::kUserHeight ? "user_height" : "none"; }
inline bool parse_input_scale(const std::string& s, InputScale* out) {
    for (InputScale v : {InputScale::kNone, InputScale::kUserHeight})
        if (s == input_scale_name(v)) return *out = v, true;
    return false;
}

struct ModelMetadata {
    int format_version = 1;
    double frame_rate_hz = 30.0;
    FeatureFrame feature_frame = FeatureFrame::kBodyRelative;
    RotationRep rotation = RotationRep::kAxisAngle;
    RootOutput root_output = RootOutput::kStep;
    InputScale input_scale = InputScale::kNone;
    std::string feature_set = "paper30";  // which input features (see features.h)
    std::string mode;                     // "seated-intent" | "standing-direct" | "" (unspecified)
    std::string provenance_json = "{}";   // training command, data, seed, date (free-form JSON object)
};

struct Model {
    ModelMetadata meta;
    Skeleton skeleton;  // the avatar the rotations drive (default_skeleton() unless trained otherwise)
    NetworkWeights pose;  // features -> joint rotations (J*3 or J*6)
    NetworkWeights root;  // joint rotations -> root translation per frame (3)
};

// What a user's adaptation (model_file.h, training/adapt.h) replaces in a model: the pose
// network's input normalisation (an input adapter: the user's expression mapped onto what the
// network knows, per input dimension x -> (x - in_mean) / in_std) and the two readouts.
struct AdaptedWeights {
    Eigen::VectorXf pose_in_mean, pose_in_std;  // [pose inputs]
    LinearWeights pose, root;                   // each network's output Linear
};
inline AdaptedWeights adapted_weights(const Model& m) { return {m.pose.in_mean, m.pose.in_std, m.pose.fc, m.root.fc}; }
inline void set_adapted_weights(const AdaptedWeights& w, Model* m) {
    m->pose.in_mean = w.pose_in_mean;
    m->pose.in_std = w.pose_in_std;
    m->pose.fc = w.pose;
    m->root.fc = w.root;
}

// Throws ModelError (a std::runtime_error) with "FILE: tensor/field: expected X, found Y".
Model load_model(const std::string& path);
void save_model(const std::string& path, const Model& model);

}  // namespace intentbody
