// Model files: safetensors (u64 little-endian header length, JSON header, little-endian tensors)
// with PyTorch tensor names (model.h) and `__metadata__` carrying the model description:
//   "intentbody": JSON text {format_version, frame_rate_hz, feature_frame, rotation, feature_set,
//                 mode, skeleton: {names, parents, offsets}, provenance: {...}}
// Optional tensors check.input [T, in], check.pose_output [T, pose], check.root_output [T, 3]:
// reference frames replayed at load (the file must reproduce them within 1e-4 relative), so a
// wrong export fails at load. save_model writes 4 such frames; PyTorch exports may add their own.
// load_model / save_model (declared in model.h) are implemented in model_file.cpp. Full format
// in docs/formats.md, section "Model file".
#pragma once
#include <stdexcept>
#include <string>

#include "estimator/model.h"

namespace intentbody {

// Every load problem: "FILE: tensor/field: expected X, found Y".
class ModelError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Parses a whole file already in memory (`name` is used in messages). Throws ModelError.
Model parse_model(const std::string& bytes, const std::string& name);
// Serialises a model to safetensors bytes (all tensors F32). save_model also parses the bytes back
// before writing, so an inconsistent model throws ModelError instead of producing a bad file.
std::string serialize_model(const Model& model);

// --- a user's adaptation, kept beside the base model -------------------------------------------
// What training/adapt.h fit to one user (AdaptedWeights, model.h), in a small safetensors file of
// its own: tensors pose.in_mean, pose.in_std (the input adapter), pose.fc.weight, pose.fc.bias,
// root.fc.weight, root.fc.bias; __metadata__.intentbody_adaptation = JSON {format_version: 2,
// base_fingerprint, about: {how it was made}}. Format 1 files (the readouts only) still load,
// with the base's input normalisation. docs/formats.md, "Adaptation file".
struct Adaptation {
    AdaptedWeights weights;
    std::string base_fingerprint;  // model_fingerprint() of the model it was fit to
    std::string about_json = "{}";  // a JSON object: the session, the check figures, the date
};

// 16 hex digits: FNV-1a 64 over every tensor of both networks, so an adaptation is only ever
// applied to the weights it was fit to.
std::string model_fingerprint(const Model& model);

// What an adaptation is checked against: the base's fingerprint and own weights (their shapes; and
// what the estimator goes back to when the adaptation goes away).
struct AdaptationBase {
    std::string fingerprint;
    AdaptedWeights weights;
    explicit AdaptationBase(const Model& base);
};

// Throws ModelError "FILE: field: expected X, found Y": not an adaptation file, shapes other than
// the base's, non-finite values, an in_std not > 0, or fit to another model (fingerprint).
Adaptation parse_adaptation(const std::string& bytes, const std::string& name, const AdaptationBase& base);
Adaptation load_adaptation(const std::string& path, const AdaptationBase& base);
// The base with the adaptation's weights (parse_adaptation has checked they fit).
void apply_adaptation(const Adaptation& adaptation, Model* base);
// Writes PATH.tmp and renames it over PATH, so a reader polling PATH never sees half a file.
void save_adaptation(const std::string& path, const Adaptation& adaptation);

}  // namespace intentbody
