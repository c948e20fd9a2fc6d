// The portable LSTM step (lstm_kernels.h): plain C++ the compiler vectorises for the baseline.
#include <cmath>
#include <cstring>

#include "estimator/lstm_kernels.h"

namespace intentbody::kernels {
namespace {

float sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }
inline float load_weight(const float* w) { return *w; }
inline float load_weight(const int8_t* w) { return float(*w); }
inline float load_weight(const uint16_t* w) {
    const uint32_t u = uint32_t(*w) << 16;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

template <typename W>
void step(const LayerStep& s) {
    const int K = s.in + s.padded;
    for (int p = 0; p < s.padded / kPanelUnits; ++p) {
        const W* w = static_cast<const W*>(s.weights) + size_t(p) * size_t(K) * kPanelRows;
        const float* b = s.bias + p * kPanelRows;
        float* cp = s.c + p * kPanelUnits;
        float* hp = s.h_new + p * kPanelUnits;
        float acc[kPanelRows] = {};
        for (int k = 0; k < K; ++k, w += kPanelRows) {
            const float x = s.xh[k];
            for (int r = 0; r < kPanelRows; ++r) acc[r] += load_weight(w + r) * x;
        }
        for (int r = 0; r < kPanelRows; ++r) acc[r] = (s.scale ? acc[r] * s.scale[p * kPanelRows + r] : acc[r]) + b[r];
        for (int h = 0; h < 2; ++h) {
            const float* a = acc + h * 4 * kBlock;
            for (int l = 0; l < kBlock; ++l) {
                const float i = sigmoid(a[l]), f = sigmoid(a[kBlock + l]);
                const float g = std::tanh(a[2 * kBlock + l]), o = sigmoid(a[3 * kBlock + l]);
                const float cn = f * cp[h * kBlock + l] + i * g;
                cp[h * kBlock + l] = cn;
                hp[h * kBlock + l] = o * std::tanh(cn);
            }
        }
    }
}

void readout(const float* w, const float* h, int rows, int cols, float* y) {
    for (int r = 0; r < rows; ++r, w += cols) {
        float sum = 0.f;
        for (int k = 0; k < cols; ++k) sum += w[k] * h[k];
        y[r] = sum;
    }
}

}  // namespace

const KernelSet& generic_kernels() {
    static const KernelSet k{step<float>, step<uint16_t>, step<int8_t>, readout, kPanelUnits, false};
    return k;
}

const KernelSet& kernel_set(KernelLevel level) {
#if INTENTBODY_X86
    switch (level) {
        case KernelLevel::kAvx2: return avx2_kernels();
        case KernelLevel::kAvx512: return avx512_kernels();
        case KernelLevel::kAvx512Vnni: return avx512_vnni_kernels();
        default: break;
    }
#endif
    (void)level;
    return generic_kernels();
}

}  // namespace intentbody::kernels
