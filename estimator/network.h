// One network of the estimator, streamed a frame at a time:
//   x -> (x - in_mean) / in_std -> LSTM layers (PyTorch nn.LSTM equations, gates i, f, g, o)
//     -> Linear -> y * out_std + out_mean
// The gate weights of each layer are packed at construction into one fused matrix [W_ih | W_hh]
// with the four gates of each hidden unit block interleaved, so one pass over memory computes all
// gates (the step is memory-bandwidth bound at large H). Storage can be fp32 (exact), bf16
// (half the bytes; weights rounded to nearest even) or int8 (a quarter; symmetric per gate-row
// scale max|w| / 127; where AVX512-VNNI exists the step multiplies them with [x | h] quantised to
// 14-bit integers per step, one scale for x and one for h, in exact int32 sums; at most 2048
// inputs / hidden units). The cell state, activations and the output Linear stay fp32 in all cases.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimator/model.h"

namespace intentbody {

enum class WeightStorage { kFloat32, kBFloat16, kInt8 };

// "fp32" | "bf16" | "int8"; parse returns false for anything else.
const char* storage_name(WeightStorage s);
bool parse_storage(const std::string& name, WeightStorage* out);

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
    // Bytes of all buffers the network owns (weights, state, scratch).
    size_t memory_bytes() const;

    void reset();  // h = c = 0
    // One frame: input_size() floats in, output_size() floats out. No allocation, never throws.
    void step(const float* in, float* out);

private:
    // One LSTM layer, packed for streaming: hidden units in blocks of kUnitBlock; per block, for
    // each input k of [x | h_prev], the 4 gates x kUnitBlock weights are contiguous.
    static constexpr int kUnitBlock = 16;
    struct Layer {
        int in = 0, hidden = 0, padded = 0;  // padded: hidden rounded up to 2 * kUnitBlock
        Eigen::VectorXf w32;                       // fp32 panels (empty when bf16)
        Eigen::Matrix<uint16_t, Eigen::Dynamic, 1> w16;  // bf16 panels (empty unless bf16)
        Eigen::Matrix<int8_t, Eigen::Dynamic, 1> w8;     // int8 panels (empty unless int8)
        Eigen::VectorXf scale;  // int8 only: per gate-row dequantisation scale, panel order [4 * padded]
        Eigen::VectorXf bias;   // b_ih + b_hh, in panel order [4 * padded]
        Eigen::VectorXf xh;     // [in + padded]: this step's input, then h_prev
        Eigen::VectorXf c;      // [padded] cell state
        Eigen::VectorXf h_new;  // [padded]
        int in_even = 0;        // int8 with AVX512-VNNI: inputs padded to pairs, and [x | h] as int16
        Eigen::Matrix<int16_t, Eigen::Dynamic, 1> xq;
    };
    int in_ = 0, hidden_ = 0, out_ = 0;
    WeightStorage storage_;
    std::vector<Layer> layers_;
    Eigen::VectorXf in_mean_, in_inv_std_, out_mean_, out_std_;
    MatrixRM fc_w_;  // [out, H]
    Eigen::VectorXf fc_b_;
};

}  // namespace intentbody
