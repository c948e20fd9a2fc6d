// The LSTM step with AVX2 + FMA (lstm_kernels.h): panels of 16 units, their four gates in 8
// registers of 8 lanes (of 16; a 32-unit panel's accumulators would spill), each panel's weights
// one contiguous stream.
#include "estimator/lstm_kernels.h"

#if INTENTBODY_X86
#include <immintrin.h>

#define IB_AVX2 IB_TARGET("avx2,fma")

namespace intentbody::kernels {
namespace {

constexpr int kRows = 4 * kBlock;  // one panel: 4 gates x 16 units, 8 registers

// exp(x) to ~1 ulp over the clamped range: 2^n * exp(r), |r| <= ln2/2, degree-7 Taylor for exp(r).
IB_AVX2 inline __m256 exp256(__m256 x) {
    x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-87.f)), _mm256_set1_ps(87.f));
    const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                     _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693145751953125f), x);
    r = _mm256_fnmadd_ps(n, _mm256_set1_ps(1.428606765330187045e-6f), r);
    __m256 p = _mm256_set1_ps(1.f / 5040.f);
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f / 720.f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f / 120.f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f / 24.f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f / 6.f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(0.5f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.f));
    // 2^n from the exponent bits: |n| <= 126, a normal float.
    const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
    return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
}
IB_AVX2 inline __m256 sigmoid256(__m256 x) {
    const __m256 one = _mm256_set1_ps(1.f);
    return _mm256_div_ps(one, _mm256_add_ps(one, exp256(_mm256_sub_ps(_mm256_setzero_ps(), x))));
}
IB_AVX2 inline __m256 tanh256(__m256 x) {  // 2 sigmoid(2x) - 1
    const __m256 s = sigmoid256(_mm256_add_ps(x, x));
    return _mm256_fmsub_ps(s, _mm256_set1_ps(2.f), _mm256_set1_ps(1.f));
}
IB_AVX2 inline __m256 load_weights(const float* w) { return _mm256_load_ps(w); }
IB_AVX2 inline __m256 load_weights(const int8_t* w) {
    return _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(w))));
}
IB_AVX2 inline __m256 load_weights(const uint16_t* w) {
    const __m128i raw = _mm_load_si128(reinterpret_cast<const __m128i*>(w));
    return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_cvtepu16_epi32(raw), 16));
}

template <typename W>
IB_AVX2 void step(const LayerStep& s) {
    const int K = s.in + s.padded;
    for (int p = 0; p < s.padded / kBlock; ++p) {
        const W* w = static_cast<const W*>(s.weights) + size_t(p) * size_t(K) * kRows;
        const float* b = s.bias + p * kRows;
        __m256 a[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) a[r] = s.scale ? _mm256_setzero_ps() : _mm256_load_ps(b + 8 * r);
        for (int k = 0; k < K; ++k, w += kRows) {
            const __m256 x = _mm256_set1_ps(s.xh[k]);
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r) a[r] = _mm256_fmadd_ps(load_weights(w + 8 * r), x, a[r]);
        }
        if (s.scale) {
            const float* sc = s.scale + p * kRows;
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r) a[r] = _mm256_fmadd_ps(a[r], _mm256_load_ps(sc + 8 * r), _mm256_load_ps(b + 8 * r));
        }
        // Registers 2g, 2g + 1 hold gate g (i, f, g, o) of the panel's 16 units.
        float* c = s.c + p * kBlock;
        float* hn = s.h_new + p * kBlock;
        for (int j = 0; j < 2; ++j) {
            const __m256 cn = _mm256_fmadd_ps(sigmoid256(a[2 + j]), _mm256_load_ps(c + 8 * j),
                                              _mm256_mul_ps(sigmoid256(a[j]), tanh256(a[4 + j])));
            _mm256_store_ps(c + 8 * j, cn);
            _mm256_store_ps(hn + 8 * j, _mm256_mul_ps(sigmoid256(a[6 + j]), tanh256(cn)));
        }
    }
}

}  // namespace

const KernelSet& avx2_kernels() {
    static const KernelSet k{step<float>, step<uint16_t>, step<int8_t>, kBlock, false};
    return k;
}

}  // namespace intentbody::kernels
#endif
