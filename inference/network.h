// One network of the estimator, streamed a frame at a time:
//   x -> (x - in_mean) / in_std -> LSTM layers (PyTorch nn.LSTM equations, gates i, f, g, o)
//     -> Linear -> y * out_std + out_mean
// The gate weights of each layer are packed at construction into one fused matrix [W_ih | W_hh]
// with the four gates of each hidden unit block interleaved, so one pass over memory computes all
// gates (the step is memory-bandwidth bound at large H). Storage can be fp32 (exact) or bf16
// (half the bytes; weights rounded to nearest even, activations and accumulation in fp32).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "inference/model.h"

namespace intentbody {

enum class WeightStorage { kFloat32, kBFloat16 };

class LstmNetwork {
public:
    // Throws std::invalid_argument when the weights' shapes are inconsistent.
    explicit LstmNetwork(const NetworkWeights& weights, WeightStorage storage = WeightStorage::kFloat32);
    ~LstmNetwork();
    LstmNetwork(LstmNetwork&&) noexcept;
    LstmNetwork& operator=(LstmNetwork&&) noexcept;

    int input_size() const { return in_; }
    int hidden_size() const { return hidden_; }
    int output_size() const { return out_; }
    int layers() const { return int(layers_.size()); }
    WeightStorage storage() const { return storage_; }
    // Bytes of weights read by one step() (what bounds its speed).
    size_t weight_bytes() const;

    void reset();  // h = c = 0
    // One frame: input_size() floats in, output_size() floats out. No allocation, never throws.
    void step(const float* in, float* out);

private:
    struct Layer;
    int in_ = 0, hidden_ = 0, out_ = 0;
    WeightStorage storage_;
    std::vector<Layer> layers_;
    std::vector<float> in_mean_, in_inv_std_, out_mean_, out_std_;
    std::vector<float> fc_w_, fc_b_;  // fc weight row-major [out, H]
    std::vector<float> x_;            // scratch: normalised input
};

}  // namespace intentbody
