// The LSTM step with AVX2 + FMA (lstm_kernels.h): panels of 16 units, their four gates in 8
// registers of 8 lanes (of 16; a 32-unit panel's accumulators would spill), each panel's weights
// one contiguous stream. int8 weights in pair layout multiply [x | h] quantised to 14-bit
// integers per step (as the VNNI kernel does) with vpmaddwd: 16 multiply-adds per instruction in
// exact int32 sums, no per-weight float conversion.
#include "estimator/lstm_kernels.h"

#if INTENTBODY_X86
#include <immintrin.h>

#include <algorithm>
#include <cmath>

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
IB_AVX2 inline __m256 load_weights(const uint16_t* w) {
    const __m128i raw = _mm_load_si128(reinterpret_cast<const __m128i*>(w));
    return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_cvtepu16_epi32(raw), 16));
}

// c = f c + i g; h_new = o tanh(c) for one panel: registers 2g, 2g + 1 hold gate g (i, f, g, o).
IB_AVX2 inline void cell(const __m256* a, float* c, float* h) {
    for (int j = 0; j < 2; ++j) {
        const __m256 cn = _mm256_fmadd_ps(sigmoid256(a[2 + j]), _mm256_load_ps(c + 8 * j),
                                          _mm256_mul_ps(sigmoid256(a[j]), tanh256(a[4 + j])));
        _mm256_store_ps(c + 8 * j, cn);
        _mm256_store_ps(h + 8 * j, _mm256_mul_ps(sigmoid256(a[6 + j]), tanh256(cn)));
    }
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
        cell(a, s.c + p * kBlock, s.h_new + p * kBlock);
    }
}

// Quantises v[0..n) to int16 (zero-padded to n_even) with one scale, returned.
float quantise(const float* v, int n, int16_t* out, int n_even) {
    float mx = 0.f;
    for (int i = 0; i < n; ++i) mx = std::max(mx, std::abs(v[i]));
    const float sc = mx > 0.f ? mx / float(kQMax) : 1.f, inv = 1.f / sc;
    for (int i = 0; i < n; ++i) out[i] = int16_t(std::lrint(v[i] * inv));
    for (int i = n; i < n_even; ++i) out[i] = 0;
    return sc;
}

// Sums int8 pair-layout weights over `pairs` int16 pairs into 8 accumulators of 8 rows each.
IB_AVX2 inline void dot_pairs(const int8_t*& w, const int32_t* q, int pairs, __m256i* acc) {
#pragma GCC unroll 8
    for (int r = 0; r < 8; ++r) acc[r] = _mm256_setzero_si256();
    for (int k = 0; k < pairs; ++k, w += 2 * kRows) {
        const __m256i x = _mm256_set1_epi32(q[k]);
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r)
            acc[r] = _mm256_add_epi32(
                acc[r], _mm256_madd_epi16(_mm256_cvtepi8_epi16(_mm_load_si128(reinterpret_cast<const __m128i*>(w + 16 * r))), x));
    }
}

// gate = scale * (sx Wq xq + sh Wq hq) + b.
IB_AVX2 void step_int8_paired(const LayerStep& s) {
    const float sx = quantise(s.xh, s.in, s.xq, s.in_even);
    const float sh = quantise(s.xh + s.in, s.padded, s.xq + s.in_even, s.padded);
    const int in_pairs = s.in_even / 2, h_pairs = s.padded / 2;
    const int32_t* q = reinterpret_cast<const int32_t*>(s.xq);
    const __m256 vsx = _mm256_set1_ps(sx), vsh = _mm256_set1_ps(sh);
    for (int p = 0; p < s.padded / kBlock; ++p) {
        const int8_t* w = static_cast<const int8_t*>(s.weights) + size_t(p) * size_t(in_pairs + h_pairs) * (2 * kRows);
        __m256i ax[8], ah[8];
        dot_pairs(w, q, in_pairs, ax);
        dot_pairs(w, q + in_pairs, h_pairs, ah);
        const float* b = s.bias + p * kRows;
        const float* sc = s.scale + p * kRows;
        __m256 a[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) {
            const __m256 dot = _mm256_fmadd_ps(_mm256_cvtepi32_ps(ax[r]), vsx, _mm256_mul_ps(_mm256_cvtepi32_ps(ah[r]), vsh));
            a[r] = _mm256_fmadd_ps(dot, _mm256_load_ps(sc + 8 * r), _mm256_load_ps(b + 8 * r));
        }
        cell(a, s.c + p * kBlock, s.h_new + p * kBlock);
    }
}

// One row at a time, two accumulators of 8 lanes, the columns past the last 16 one by one.
IB_AVX2 void readout(const float* w, const float* h, int rows, int cols, float* y) {
    const int vec = cols / 16 * 16;
    for (int r = 0; r < rows; ++r, w += cols) {
        __m256 a0 = _mm256_setzero_ps(), a1 = _mm256_setzero_ps();
        for (int k = 0; k < vec; k += 16) {
            a0 = _mm256_fmadd_ps(_mm256_loadu_ps(w + k), _mm256_loadu_ps(h + k), a0);
            a1 = _mm256_fmadd_ps(_mm256_loadu_ps(w + k + 8), _mm256_loadu_ps(h + k + 8), a1);
        }
        const __m256 a = _mm256_add_ps(a0, a1);
        __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
        s4 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
        s4 = _mm_add_ss(s4, _mm_shuffle_ps(s4, s4, 1));
        float sum = _mm_cvtss_f32(s4);
        for (int k = vec; k < cols; ++k) sum += w[k] * h[k];
        y[r] = sum;
    }
}

}  // namespace

const KernelSet& avx2_kernels() {
    static const KernelSet k{step<float>, step<uint16_t>, step_int8_paired, readout, kBlock, true};
    return k;
}

}  // namespace intentbody::kernels
#endif
