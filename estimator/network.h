// One network of the estimator, streamed a frame at a time:
//   x -> (x - in_mean) / in_std -> LSTM layers (PyTorch nn.LSTM equations, gates i, f, g, o)
//     -> Linear -> y * out_std + out_mean
// The gate weights of each layer are packed at construction into one fused matrix [W_ih | W_hh]
// with the four gates of each hidden unit block interleaved, so one pass over memory computes all
// gates (the step is memory-bandwidth bound at large H). Storage can be fp32 (exact), bf16
// (half the bytes; weights rounded to nearest even) or int8 (a quarter; symmetric per gate-row
// scale max|w| / 127; with the AVX512-VNNI kernels the step multiplies them with [x | h] quantised
// to 14-bit integers per step, one scale for x and one for h, in exact int32 sums; at most 2048
// inputs / hidden units). The cell state, activations and the output Linear stay fp32 in all cases.
// The step runs the kernels of a KernelLevel (cpu_kernels.h), chosen at construction.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "estimator/cpu_kernels.h"
#include "estimator/model.h"

namespace intentbody {
namespace kernels {
struct LayerStep;
using ReadoutFn = void (*)(const float* w, const float* h, int rows, int cols, float* y);  // lstm_kernels.h
}

enum class WeightStorage { kFloat32, kBFloat16, kInt8 };

// "fp32" | "bf16" | "int8"; parse returns false for anything else.
const char* storage_name(WeightStorage s);
bool parse_storage(const std::string& name, WeightStorage* out);

class LstmNetwork {
public:
    // Throws std::invalid_argument when the weights' shapes are inconsistent, or when `kernels`
    // is kAuto and INTENTBODY_KERNELS names no level (resolve_kernels).
    explicit LstmNetwork(const NetworkWeights& weights, WeightStorage storage = WeightStorage::kFloat32,
                         KernelLevel kernels = KernelLevel::kAuto);
    ~LstmNetwork();
    LstmNetwork(LstmNetwork&&) noexcept;
    LstmNetwork& operator=(LstmNetwork&&) noexcept;

    int input_size() const { return in_; }
    int hidden_size() const { return hidden_; }
    int output_size() const { return out_; }
    int layers() const { return int(layers_.size()); }
    WeightStorage storage() const { return storage_; }
    KernelLevel kernels() const { return kernels_; }  // the level step() runs, never kAuto
    // Bytes of weights read by one step() (what bounds its speed).
    size_t weight_bytes() const;
    // Bytes of all buffers the network owns (weights, state, scratch).
    size_t memory_bytes() const;

    void reset();  // h = c = 0
    // Replaces the output Linear (same shape; a user's adaptation, model_file.h), keeping the state:
    // the next step() reads out the same hidden state through the new weights. Throws
    // std::invalid_argument for another shape or non-finite values (the old readout stays).
    void set_readout(const LinearWeights& fc);
    void check_readout(const LinearWeights& fc) const;  // set_readout's checks alone
    // Replaces the input normalisation (a user's input adapter), keeping the state. Throws
    // std::invalid_argument for sizes other than input_size(), non-finite means or a std not > 0.
    void set_input_normalisation(const Eigen::VectorXf& in_mean, const Eigen::VectorXf& in_std);
    void check_input_normalisation(const Eigen::VectorXf& in_mean, const Eigen::VectorXf& in_std) const;
    // One frame: input_size() floats in, output_size() floats out. No allocation, never throws.
    void step(const float* in, float* out);

private:
    // A zeroed array on 64-byte boundaries (the kernels' aligned loads); moves keep the address.
    template <typename T>
    class Aligned {
    public:
        void reset(size_t n) {
            p_.reset(n ? static_cast<T*>(::operator new[](n * sizeof(T), std::align_val_t(64))) : nullptr);
            n_ = n;
            set_zero();
        }
        void set_zero() {
            for (size_t i = 0; i < n_; ++i) p_[i] = T(0);
        }
        T* data() { return p_.get(); }
        const T* data() const { return p_.get(); }
        size_t size() const { return n_; }
        T& operator[](size_t i) { return p_[i]; }

    private:
        struct Free {
            void operator()(T* p) const { ::operator delete[](p, std::align_val_t(64)); }
        };
        std::unique_ptr<T[], Free> p_;
        size_t n_ = 0;
    };
    // One LSTM layer, packed for streaming (lstm_kernels.h gives the layout).
    struct Layer {
        int in = 0, hidden = 0, padded = 0;  // padded: hidden rounded up to whole panels
        int in_even = 0;                     // paired int8: inputs padded to pairs; else in
        Aligned<float> w32;                  // fp32 panels (empty unless fp32)
        Aligned<uint16_t> w16;               // bf16 panels (empty unless bf16)
        Aligned<int8_t> w8;                  // int8 panels (empty unless int8)
        const void* packed = nullptr;        // whichever of w32, w16, w8 the storage uses
        Aligned<float> scale;                // int8 only: per gate-row dequantisation scale [4 * padded]
        Aligned<float> bias;                 // b_ih + b_hh, in panel order [4 * padded]
        Aligned<float> xh;                   // [in + padded]: this step's input, then h_prev
        Aligned<float> c;                    // [padded] cell state
        Aligned<float> h_new;                // [padded]
        Aligned<int16_t> xq;                 // paired int8: [x | h] quantised [in_even + padded]
    };
    int in_ = 0, hidden_ = 0, out_ = 0;
    WeightStorage storage_;
    KernelLevel kernels_;
    void (*step_)(const kernels::LayerStep&) = nullptr;  // the kernel of kernels_ for storage_
    kernels::ReadoutFn readout_ = nullptr;               // the readout of kernels_
    std::vector<Layer> layers_;
    Eigen::VectorXf in_mean_, in_inv_std_, out_mean_, out_std_;
    MatrixRM fc_w_;  // [out, H]
    Eigen::VectorXf fc_b_;
};

}  // namespace intentbody
