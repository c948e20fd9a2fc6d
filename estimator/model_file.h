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

}  // namespace intentbody
