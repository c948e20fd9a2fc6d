// The LSTM step with AVX-512 (lstm_kernels.h): one register per gate of a 16-unit block, 8
// accumulators in flight per panel; int8 on AVX512-VNNI multiplies int8 weights with [x | h]
// quantised to 14-bit integers per step (one scale for x, one for h: their ranges differ), in
// exact int32 sums, 32 multiply-adds per instruction with no float conversion of the weights.
#include "estimator/lstm_kernels.h"

#if INTENTBODY_X86
#include <algorithm>
#include <cmath>

// GCC 12 warns falsely inside its own AVX-512 headers (_mm512_undefined_ps, GCC PR105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>

#define IB_AVX512 IB_TARGET("avx512f,avx512bw,avx512dq,avx512vl,fma")
#define IB_AVX512_VNNI IB_TARGET("avx512f,avx512bw,avx512dq,avx512vl,fma,avx512vnni")

namespace intentbody::kernels {
namespace {

alignas(64) constexpr float kZeros[kPanelRows] = {};

// exp(x) to ~1 ulp over the clamped range: 2^n * exp(r), |r| <= ln2/2, degree-7 Taylor for exp(r).
IB_AVX512 inline __m512 exp512(__m512 x) {
    x = _mm512_min_ps(_mm512_max_ps(x, _mm512_set1_ps(-87.f)), _mm512_set1_ps(87.f));
    const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                          _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693145751953125f), x);
    r = _mm512_fnmadd_ps(n, _mm512_set1_ps(1.428606765330187045e-6f), r);
    __m512 p = _mm512_set1_ps(1.f / 5040.f);
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f / 720.f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f / 120.f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f / 24.f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f / 6.f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(0.5f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.f));
    return _mm512_scalef_ps(p, n);
}
IB_AVX512 inline __m512 sigmoid512(__m512 x) {
    const __m512 one = _mm512_set1_ps(1.f);
    return _mm512_div_ps(one, _mm512_add_ps(one, exp512(_mm512_sub_ps(_mm512_setzero_ps(), x))));
}
IB_AVX512 inline __m512 tanh512(__m512 x) {  // 2 sigmoid(2x) - 1
    const __m512 s = sigmoid512(_mm512_add_ps(x, x));
    return _mm512_fmsub_ps(s, _mm512_set1_ps(2.f), _mm512_set1_ps(1.f));
}
IB_AVX512 inline __m512 load_weights(const float* w) { return _mm512_load_ps(w); }
IB_AVX512 inline __m512 load_weights(const int8_t* w) {
    return _mm512_cvtepi32_ps(_mm512_cvtepi8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w))));
}
IB_AVX512 inline __m512 load_weights(const uint16_t* w) {
    const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w));  // uint16 storage may be 16-byte aligned only
    return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(raw), 16));
}

// c = f c + i g; h_new = o tanh(c) for one 16-unit block.
IB_AVX512 inline void cell(__m512 gi, __m512 gf, __m512 gg, __m512 go, float* c, float* h) {
    const __m512 cn = _mm512_fmadd_ps(sigmoid512(gf), _mm512_load_ps(c), _mm512_mul_ps(sigmoid512(gi), tanh512(gg)));
    _mm512_store_ps(c, cn);
    _mm512_store_ps(h, _mm512_mul_ps(sigmoid512(go), tanh512(cn)));
}

template <typename W>
IB_AVX512 void step(const LayerStep& s) {
    const int K = s.in + s.padded;
    for (int p = 0; p < s.padded / kPanelUnits; ++p) {
        const W* w = static_cast<const W*>(s.weights) + size_t(p) * size_t(K) * kPanelRows;
        const float* b = s.bias + p * kPanelRows;
        const float* init = s.scale ? kZeros : b;
        __m512 a[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) a[r] = _mm512_load_ps(init + 16 * r);
        for (int k = 0; k < K; ++k, w += kPanelRows) {
            const __m512 x = _mm512_set1_ps(s.xh[k]);
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r) a[r] = _mm512_fmadd_ps(load_weights(w + 16 * r), x, a[r]);
        }
        if (s.scale) {
            const float* sc = s.scale + p * kPanelRows;
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r) a[r] = _mm512_fmadd_ps(a[r], _mm512_load_ps(sc + 16 * r), _mm512_load_ps(b + 16 * r));
        }
        float* cp = s.c + p * kPanelUnits;
        float* hp = s.h_new + p * kPanelUnits;
        for (int h = 0; h < 2; ++h) cell(a[4 * h], a[4 * h + 1], a[4 * h + 2], a[4 * h + 3], cp + kBlock * h, hp + kBlock * h);
    }
}

// Quantises v[0..n) to int16 (zero-padded to n_even) with one scale, returned.
IB_AVX512 float quantise(const float* v, int n, int16_t* out, int n_even) {
    __m512 m = _mm512_setzero_ps();
    int i = 0;
    for (; i + 16 <= n; i += 16) m = _mm512_max_ps(m, _mm512_abs_ps(_mm512_loadu_ps(v + i)));
    float mx = _mm512_reduce_max_ps(m);
    for (int j = i; j < n; ++j) mx = std::max(mx, std::abs(v[j]));
    const float sc = mx > 0.f ? mx / float(kQMax) : 1.f;
    const __m512 inv = _mm512_set1_ps(1.f / sc);
    for (i = 0; i + 16 <= n; i += 16)  // round to nearest, saturate to int16
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                            _mm512_cvtsepi32_epi16(_mm512_cvtps_epi32(_mm512_mul_ps(_mm512_loadu_ps(v + i), inv))));
    for (int j = i; j < n; ++j) out[j] = int16_t(std::nearbyint(v[j] / sc));
    for (int j = n; j < n_even; ++j) out[j] = 0;
    return sc;
}

// Sums int8 pair-layout weights over `pairs` int16 pairs into 8 accumulators.
IB_AVX512_VNNI inline void dot_pairs(const int8_t*& w, const int32_t* q, int pairs, __m512i* acc) {
#pragma GCC unroll 8
    for (int r = 0; r < 8; ++r) acc[r] = _mm512_setzero_si512();
    for (int k = 0; k < pairs; ++k, w += 2 * kPanelRows) {
        const __m512i x = _mm512_set1_epi32(q[k]);
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r)
            acc[r] = _mm512_dpwssd_epi32(
                acc[r], _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + 32 * r))), x);
    }
}

// gate = scale * (sx Wq xq + sh Wq hq) + b.
IB_AVX512_VNNI void step_int8_paired(const LayerStep& s) {
    const float sx = quantise(s.xh, s.in, s.xq, s.in_even);
    const float sh = quantise(s.xh + s.in, s.padded, s.xq + s.in_even, s.padded);
    const int in_pairs = s.in_even / 2, h_pairs = s.padded / 2;
    const int32_t* q = reinterpret_cast<const int32_t*>(s.xq);
    const __m512 vsx = _mm512_set1_ps(sx), vsh = _mm512_set1_ps(sh);
    for (int p = 0; p < s.padded / kPanelUnits; ++p) {
        const int8_t* w = static_cast<const int8_t*>(s.weights) + size_t(p) * size_t(in_pairs + h_pairs) * (2 * kPanelRows);
        __m512i ax[8], ah[8];
        dot_pairs(w, q, in_pairs, ax);
        dot_pairs(w, q + in_pairs, h_pairs, ah);
        const float* b = s.bias + p * kPanelRows;
        const float* sc = s.scale + p * kPanelRows;
        __m512 g[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) {
            const __m512 dot = _mm512_fmadd_ps(_mm512_cvtepi32_ps(ax[r]), vsx, _mm512_mul_ps(_mm512_cvtepi32_ps(ah[r]), vsh));
            g[r] = _mm512_fmadd_ps(dot, _mm512_load_ps(sc + 16 * r), _mm512_load_ps(b + 16 * r));
        }
        float* cp = s.c + p * kPanelUnits;
        float* hp = s.h_new + p * kPanelUnits;
        for (int h = 0; h < 2; ++h) cell(g[4 * h], g[4 * h + 1], g[4 * h + 2], g[4 * h + 3], cp + kBlock * h, hp + kBlock * h);
    }
}

// One row at a time, 16 lanes, the last columns under a mask.
IB_AVX512 void readout(const float* w, const float* h, int rows, int cols, float* y) {
    const int vec = cols / 16 * 16;
    const __mmask16 tail = __mmask16((1u << (cols - vec)) - 1u);
    for (int r = 0; r < rows; ++r, w += cols) {
        __m512 a = _mm512_setzero_ps();
        for (int k = 0; k < vec; k += 16) a = _mm512_fmadd_ps(_mm512_loadu_ps(w + k), _mm512_loadu_ps(h + k), a);
        if (tail) a = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(tail, w + vec), _mm512_maskz_loadu_ps(tail, h + vec), a);
        y[r] = _mm512_reduce_add_ps(a);
    }
}

}  // namespace

const KernelSet& avx512_kernels() {
    static const KernelSet k{step<float>, step<uint16_t>, step<int8_t>, readout, kPanelUnits, false};
    return k;
}

const KernelSet& avx512_vnni_kernels() {
    static const KernelSet k{step<float>, step<uint16_t>, step_int8_paired, readout, kPanelUnits, true};
    return k;
}

}  // namespace intentbody::kernels
#endif
