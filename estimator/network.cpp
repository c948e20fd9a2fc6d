#include "estimator/network.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__AVX512F__)
// GCC 12 warns falsely inside its own AVX-512 headers (_mm512_undefined_ps, GCC PR105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define INTENTBODY_AVX512 1
#if defined(__AVX512VNNI__) && defined(__AVX512BW__)
// int8 weights x int16 activations with vpdpwssd: 32 multiply-adds per instruction, no float
// conversion of the weights in the inner loop (which made the int8 float path compute bound).
#define INTENTBODY_VNNI 1
#endif
#endif

namespace intentbody {
namespace {

constexpr int kBlock = 16;              // hidden units per gate vector (one AVX-512 register)
constexpr int kPanelUnits = 2 * kBlock;  // units per panel: 2 x 4 gates = 8 accumulators in flight
constexpr int kPanelRows = 4 * kPanelUnits;

uint16_t to_bf16(float f) {  // round to nearest even; NaN stays NaN
    uint32_t u;
    std::memcpy(&u, &f, 4);
    if ((u & 0x7fffffffu) > 0x7f800000u) return uint16_t((u >> 16) | 0x40u);
    u += 0x7fffu + ((u >> 16) & 1u);
    return uint16_t(u >> 16);
}

alignas(64) constexpr float kZeros[kPanelRows] = {};

[[noreturn]] void shape_error(const std::string& what, const std::string& expected, long long found) {
    throw std::invalid_argument(what + ": expected " + expected + ", found " + std::to_string(found));
}

#if INTENTBODY_AVX512
// exp(x) to ~1 ulp over the clamped range: 2^n * exp(r), |r| <= ln2/2, degree-7 Taylor for exp(r).
inline __m512 exp512(__m512 x) {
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
inline __m512 sigmoid512(__m512 x) {
    const __m512 one = _mm512_set1_ps(1.f);
    return _mm512_div_ps(one, _mm512_add_ps(one, exp512(_mm512_sub_ps(_mm512_setzero_ps(), x))));
}
inline __m512 tanh512(__m512 x) {  // 2 sigmoid(2x) - 1
    const __m512 s = sigmoid512(_mm512_add_ps(x, x));
    return _mm512_fmsub_ps(s, _mm512_set1_ps(2.f), _mm512_set1_ps(1.f));
}
inline __m512 load_weights(const float* w) { return _mm512_load_ps(w); }
inline __m512 load_weights(const int8_t* w) {
    return _mm512_cvtepi32_ps(_mm512_cvtepi8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w))));
}
inline __m512 load_weights(const uint16_t* w) {
    const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w));  // uint16 storage may be 16-byte aligned only
    return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(raw), 16));
}
#else
float sigmoid_scalar(float x) { return 1.f / (1.f + std::exp(-x)); }
inline float load_weight(const float* w) { return *w; }
inline float load_weight(const int8_t* w) { return float(*w); }
inline float load_weight(const uint16_t* w) {
    const uint32_t u = uint32_t(*w) << 16;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}
#endif

// One LSTM step over packed panels: gates = W [x | h_prev] + b; c = f c + i g; h_new = o tanh(c).
// `scale` (int8 only, else null): gate = scale * (W_q [x | h_prev]) + b.
template <typename W>
void lstm_step(const W* weights, const float* scale, const float* bias, const float* xh, int K, int padded, float* c,
               float* h_new) {
    const int panels = padded / kPanelUnits;
    for (int p = 0; p < panels; ++p) {
        const W* w = weights + size_t(p) * size_t(K) * kPanelRows;
        const float* b = bias + p * kPanelRows;
        float* cp = c + p * kPanelUnits;
        float* hp = h_new + p * kPanelUnits;
#if INTENTBODY_AVX512
        const float* init = scale ? kZeros : b;
        __m512 a0 = _mm512_load_ps(init), a1 = _mm512_load_ps(init + 16), a2 = _mm512_load_ps(init + 32),
               a3 = _mm512_load_ps(init + 48), a4 = _mm512_load_ps(init + 64), a5 = _mm512_load_ps(init + 80),
               a6 = _mm512_load_ps(init + 96), a7 = _mm512_load_ps(init + 112);
        for (int k = 0; k < K; ++k, w += kPanelRows) {
            const __m512 x = _mm512_set1_ps(xh[k]);
            a0 = _mm512_fmadd_ps(load_weights(w), x, a0);
            a1 = _mm512_fmadd_ps(load_weights(w + 16), x, a1);
            a2 = _mm512_fmadd_ps(load_weights(w + 32), x, a2);
            a3 = _mm512_fmadd_ps(load_weights(w + 48), x, a3);
            a4 = _mm512_fmadd_ps(load_weights(w + 64), x, a4);
            a5 = _mm512_fmadd_ps(load_weights(w + 80), x, a5);
            a6 = _mm512_fmadd_ps(load_weights(w + 96), x, a6);
            a7 = _mm512_fmadd_ps(load_weights(w + 112), x, a7);
        }
        if (scale) {
            const float* sc = scale + p * kPanelRows;
            a0 = _mm512_fmadd_ps(a0, _mm512_load_ps(sc), _mm512_load_ps(b));
            a1 = _mm512_fmadd_ps(a1, _mm512_load_ps(sc + 16), _mm512_load_ps(b + 16));
            a2 = _mm512_fmadd_ps(a2, _mm512_load_ps(sc + 32), _mm512_load_ps(b + 32));
            a3 = _mm512_fmadd_ps(a3, _mm512_load_ps(sc + 48), _mm512_load_ps(b + 48));
            a4 = _mm512_fmadd_ps(a4, _mm512_load_ps(sc + 64), _mm512_load_ps(b + 64));
            a5 = _mm512_fmadd_ps(a5, _mm512_load_ps(sc + 80), _mm512_load_ps(b + 80));
            a6 = _mm512_fmadd_ps(a6, _mm512_load_ps(sc + 96), _mm512_load_ps(b + 96));
            a7 = _mm512_fmadd_ps(a7, _mm512_load_ps(sc + 112), _mm512_load_ps(b + 112));
        }
        const __m512 gi[2] = {a0, a4}, gf[2] = {a1, a5}, gg[2] = {a2, a6}, go[2] = {a3, a7};
        for (int h = 0; h < 2; ++h) {
            const __m512 cn = _mm512_fmadd_ps(sigmoid512(gf[h]), _mm512_load_ps(cp + 16 * h),
                                              _mm512_mul_ps(sigmoid512(gi[h]), tanh512(gg[h])));
            _mm512_store_ps(cp + 16 * h, cn);
            _mm512_store_ps(hp + 16 * h, _mm512_mul_ps(sigmoid512(go[h]), tanh512(cn)));
        }
#else
        float acc[kPanelRows];
        for (int r = 0; r < kPanelRows; ++r) acc[r] = 0.f;
        for (int k = 0; k < K; ++k, w += kPanelRows) {
            const float x = xh[k];
            for (int r = 0; r < kPanelRows; ++r) acc[r] += load_weight(w + r) * x;
        }
        for (int r = 0; r < kPanelRows; ++r) acc[r] = (scale ? acc[r] * scale[p * kPanelRows + r] : acc[r]) + b[r];
        for (int h = 0; h < 2; ++h) {
            const float* a = acc + h * 4 * kBlock;
            for (int l = 0; l < kBlock; ++l) {
                const float i = sigmoid_scalar(a[l]), f = sigmoid_scalar(a[kBlock + l]);
                const float g = std::tanh(a[2 * kBlock + l]), o = sigmoid_scalar(a[3 * kBlock + l]);
                const float cn = f * cp[h * kBlock + l] + i * g;
                cp[h * kBlock + l] = cn;
                hp[h * kBlock + l] = o * std::tanh(cn);
            }
        }
#endif
    }
}


#if INTENTBODY_VNNI
constexpr int kQMax = 8191;  // activations as 14-bit integers: 127 * 8191 * 2048 < 2^31, no overflow

// Quantises [x | h] to int16 pairs with one scale for the input part and one for h (their ranges
// differ: normalised features vs (-1, 1)). Returns the two scales.
void quantise(const float* xh, int in, int in_even, int padded, int16_t* q, float* sx, float* sh) {
    auto part = [](const float* v, int n, int16_t* out, int n_even) {
        __m512 m = _mm512_setzero_ps();
        int i = 0;
        for (; i + 16 <= n; i += 16) m = _mm512_max_ps(m, _mm512_abs_ps(_mm512_loadu_ps(v + i)));
        float mx = _mm512_reduce_max_ps(m);
        for (int j = i; j < n; ++j) mx = std::max(mx, std::abs(v[j]));
        const float s = mx > 0.f ? mx / float(kQMax) : 1.f;
        const __m512 inv = _mm512_set1_ps(1.f / s);
        for (i = 0; i + 16 <= n; i += 16)  // round to nearest, saturate to int16
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                                _mm512_cvtsepi32_epi16(_mm512_cvtps_epi32(_mm512_mul_ps(_mm512_loadu_ps(v + i), inv))));
        for (int j = i; j < n; ++j) out[j] = int16_t(std::nearbyint(v[j] / s));
        for (int j = n; j < n_even; ++j) out[j] = 0;
        return s;
    };
    *sx = part(xh, in, q, in_even);
    *sh = part(xh + in, padded, q + in_even, padded);
}

// Same step as lstm_step for int8 panels in pair layout: per pair of inputs (k, k+1) and group of
// 16 rows, 32 bytes [row0 k, row0 k+1, row1 k, ...]. gate = scale * (sx Wq xq + sh Wq hq) + b.
void lstm_step_q8(const int8_t* weights, const float* scale, const float* bias, const int16_t* q, int in_pairs,
                  int h_pairs, float sx, float sh, int padded, float* c, float* h_new) {
    const int panels = padded / kPanelUnits;
    const int32_t* qp = reinterpret_cast<const int32_t*>(q);
    for (int p = 0; p < panels; ++p) {
        const int8_t* w = weights + size_t(p) * size_t(in_pairs + h_pairs) * (2 * kPanelRows);
        __m512i ax[8], ah[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) ax[r] = ah[r] = _mm512_setzero_si512();
        for (int k = 0; k < in_pairs; ++k, w += 2 * kPanelRows) {
            const __m512i x = _mm512_set1_epi32(qp[k]);
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r)
                ax[r] = _mm512_dpwssd_epi32(
                    ax[r], _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + 32 * r))), x);
        }
        for (int k = 0; k < h_pairs; ++k, w += 2 * kPanelRows) {
            const __m512i x = _mm512_set1_epi32(qp[in_pairs + k]);
#pragma GCC unroll 8
            for (int r = 0; r < 8; ++r)
                ah[r] = _mm512_dpwssd_epi32(
                    ah[r], _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + 32 * r))), x);
        }
        const float* b = bias + p * kPanelRows;
        const float* sc = scale + p * kPanelRows;
        const __m512 vsx = _mm512_set1_ps(sx), vsh = _mm512_set1_ps(sh);
        __m512 g[8];
#pragma GCC unroll 8
        for (int r = 0; r < 8; ++r) {
            const __m512 dot = _mm512_fmadd_ps(_mm512_cvtepi32_ps(ax[r]), vsx, _mm512_mul_ps(_mm512_cvtepi32_ps(ah[r]), vsh));
            g[r] = _mm512_fmadd_ps(dot, _mm512_load_ps(sc + 16 * r), _mm512_load_ps(b + 16 * r));
        }
        float* cp = c + p * kPanelUnits;
        float* hp = h_new + p * kPanelUnits;
        for (int h = 0; h < 2; ++h) {
            const __m512 cn = _mm512_fmadd_ps(sigmoid512(g[4 * h + 1]), _mm512_load_ps(cp + 16 * h),
                                              _mm512_mul_ps(sigmoid512(g[4 * h]), tanh512(g[4 * h + 2])));
            _mm512_store_ps(cp + 16 * h, cn);
            _mm512_store_ps(hp + 16 * h, _mm512_mul_ps(sigmoid512(g[4 * h + 3]), tanh512(cn)));
        }
    }
}
constexpr bool kPairedInt8 = true;
#else
constexpr bool kPairedInt8 = false;
#endif

}  // namespace

const char* storage_name(WeightStorage s) {
    switch (s) {
        case WeightStorage::kBFloat16: return "bf16";
        case WeightStorage::kInt8: return "int8";
        default: return "fp32";
    }
}

bool parse_storage(const std::string& name, WeightStorage* out) {
    for (WeightStorage s : {WeightStorage::kFloat32, WeightStorage::kBFloat16, WeightStorage::kInt8})
        if (name == storage_name(s)) {
            *out = s;
            return true;
        }
    return false;
}

LstmNetwork::LstmNetwork(const NetworkWeights& nw, WeightStorage storage) : storage_(storage) {
    static_assert(kUnitBlock == kBlock);
    if (nw.lstm.empty()) throw std::invalid_argument("lstm: expected at least one layer, found 0");
    in_ = nw.input_size();
    int layer_in = in_;
    for (size_t l = 0; l < nw.lstm.size(); ++l) {
        const LstmLayerWeights& src = nw.lstm[l];
        const std::string name = "lstm layer " + std::to_string(l);
        const int H = src.hidden_size();
        if (H <= 0) shape_error(name + " hidden size", "> 0", H);
        if (src.w_ih.rows() != 4 * H) shape_error(name + " weight_ih rows", std::to_string(4 * H), src.w_ih.rows());
        if (src.w_ih.cols() != layer_in) shape_error(name + " weight_ih cols", std::to_string(layer_in), src.w_ih.cols());
        if (src.w_hh.rows() != 4 * H) shape_error(name + " weight_hh rows", std::to_string(4 * H), src.w_hh.rows());
        if (src.b_ih.size() != 4 * H) shape_error(name + " bias_ih size", std::to_string(4 * H), src.b_ih.size());
        if (src.b_hh.size() != 4 * H) shape_error(name + " bias_hh size", std::to_string(4 * H), src.b_hh.size());
        Layer L;
        L.in = layer_in;
        L.hidden = H;
        L.padded = (H + kPanelUnits - 1) / kPanelUnits * kPanelUnits;
        const int K = L.in + L.padded;
        // Paired int8 layout: the input part is padded to an even count (pairs of inputs).
        const bool paired = storage == WeightStorage::kInt8 && kPairedInt8;
        const int in_even = paired ? (L.in + 1) / 2 * 2 : L.in;
        if (paired && (in_even > 2048 || L.padded > 2048))
            shape_error(name + " size for int8 storage", "at most 2048 inputs and hidden units", std::max(L.in, H));
        const int Kp = in_even + L.padded;  // packed columns
        const size_t n = size_t(L.padded) * 4 * size_t(Kp);
        if (storage == WeightStorage::kFloat32) L.w32.setZero(Eigen::Index(n));
        else if (storage == WeightStorage::kBFloat16) L.w16.setZero(Eigen::Index(n));
        else L.w8.setZero(Eigen::Index(n));
        L.bias.setZero(4 * L.padded);
        if (storage == WeightStorage::kInt8) L.scale.setZero(4 * L.padded);
        for (int p = 0; p < L.padded / kPanelUnits; ++p) {
            for (int h = 0; h < 2; ++h)
                for (int g = 0; g < 4; ++g)
                    for (int lane = 0; lane < kBlock; ++lane) {
                        const int unit = p * kPanelUnits + h * kBlock + lane;
                        if (unit >= H) continue;
                        const int row = g * H + unit;
                        const int slot = (h * 4 + g) * kBlock + lane;
                        L.bias[p * kPanelRows + slot] = src.b_ih[row] + src.b_hh[row];
                        float inv = 0.f;
                        if (storage == WeightStorage::kInt8) {
                            const float amax = std::max(src.w_ih.row(row).cwiseAbs().maxCoeff(),
                                                        src.w_hh.row(row).cwiseAbs().maxCoeff());
                            L.scale[p * kPanelRows + slot] = amax / 127.f;
                            inv = amax > 0.f ? 127.f / amax : 0.f;
                        }
                        for (int k = 0; k < L.in + H; ++k) {
                            const float v = k < L.in ? src.w_ih(row, k) : src.w_hh(row, k - L.in);
                            const int kp = k < L.in ? k : k - L.in + in_even;  // packed column
                            const Eigen::Index at =
                                paired ? Eigen::Index((size_t(p) * size_t(Kp) + size_t(kp & ~1)) * kPanelRows +
                                                      size_t(slot) * 2 + size_t(kp & 1))
                                       : Eigen::Index((size_t(p) * size_t(Kp) + size_t(kp)) * kPanelRows + size_t(slot));
                            if (storage == WeightStorage::kFloat32) L.w32[at] = v;
                            else if (storage == WeightStorage::kBFloat16) L.w16[at] = to_bf16(v);
                            else L.w8[at] = int8_t(std::lround(std::clamp(v * inv, -127.f, 127.f)));
                        }
                    }
        }
        L.xh.setZero(K);
        L.in_even = in_even;
        if (paired) L.xq.setZero(Kp);
        L.c.setZero(L.padded);
        L.h_new.setZero(L.padded);
        layers_.push_back(std::move(L));
        layer_in = H;
    }
    hidden_ = nw.lstm.back().hidden_size();
    out_ = nw.output_size();
    if (nw.fc.weight.rows() != out_) shape_error("fc.weight rows", std::to_string(out_), nw.fc.weight.rows());
    if (nw.fc.weight.cols() != hidden_) shape_error("fc.weight cols", std::to_string(hidden_), nw.fc.weight.cols());
    if (nw.in_mean.size() != in_) shape_error("in_mean size", std::to_string(in_), nw.in_mean.size());
    if (nw.in_std.size() != in_) shape_error("in_std size", std::to_string(in_), nw.in_std.size());
    if (nw.out_mean.size() != out_) shape_error("out_mean size", std::to_string(out_), nw.out_mean.size());
    if (nw.out_std.size() != out_) shape_error("out_std size", std::to_string(out_), nw.out_std.size());
    for (int i = 0; i < in_; ++i)
        if (!(nw.in_std[i] > 0.f)) throw std::invalid_argument("in_std[" + std::to_string(i) + "]: expected > 0");
    in_mean_ = nw.in_mean;
    in_inv_std_ = nw.in_std.cwiseInverse();
    out_mean_ = nw.out_mean;
    out_std_ = nw.out_std;
    fc_w_ = nw.fc.weight;
    fc_b_ = nw.fc.bias;
}

LstmNetwork::~LstmNetwork() = default;
LstmNetwork::LstmNetwork(LstmNetwork&&) noexcept = default;
LstmNetwork& LstmNetwork::operator=(LstmNetwork&&) noexcept = default;

size_t LstmNetwork::weight_bytes() const {
    size_t b = size_t(fc_w_.size() + fc_b_.size()) * sizeof(float);
    for (const Layer& L : layers_)
        b += size_t(L.w32.size()) * sizeof(float) + size_t(L.w16.size()) * sizeof(uint16_t) + size_t(L.w8.size()) +
             size_t(L.bias.size() + L.scale.size()) * sizeof(float);
    return b;
}

size_t LstmNetwork::memory_bytes() const {
    size_t b = sizeof(*this) + size_t(in_mean_.size() + in_inv_std_.size() + out_mean_.size() + out_std_.size() +
                                      fc_w_.size() + fc_b_.size()) * sizeof(float);
    for (const Layer& L : layers_)
        b += sizeof(Layer) + size_t(L.w32.size() + L.bias.size() + L.scale.size() + L.xh.size() + L.c.size() +
                                    L.h_new.size()) * sizeof(float) +
             size_t(L.w16.size()) * sizeof(uint16_t) + size_t(L.w8.size()) + size_t(L.xq.size()) * sizeof(int16_t);
    return b;
}

void LstmNetwork::reset() {
    for (Layer& L : layers_) {
        L.xh.setZero();
        L.c.setZero();
        L.h_new.setZero();
    }
}

void LstmNetwork::step(const float* in, float* out) {
    float* x0 = layers_.front().xh.data();
    for (int i = 0; i < in_; ++i) {
        const float v = (in[i] - in_mean_[i]) * in_inv_std_[i];
        x0[i] = std::isfinite(v) ? v : 0.f;  // a bad input must not poison the recurrent state
    }
    for (size_t l = 0; l < layers_.size(); ++l) {
        Layer& L = layers_[l];
        const int K = L.in + L.padded;
        switch (storage_) {
            case WeightStorage::kFloat32:
                lstm_step(L.w32.data(), nullptr, L.bias.data(), L.xh.data(), K, L.padded, L.c.data(), L.h_new.data());
                break;
            case WeightStorage::kBFloat16:
                lstm_step(L.w16.data(), nullptr, L.bias.data(), L.xh.data(), K, L.padded, L.c.data(), L.h_new.data());
                break;
            case WeightStorage::kInt8:
#if INTENTBODY_VNNI
            {
                float sx, sh;
                quantise(L.xh.data(), L.in, L.in_even, L.padded, L.xq.data(), &sx, &sh);
                lstm_step_q8(L.w8.data(), L.scale.data(), L.bias.data(), L.xq.data(), L.in_even / 2, L.padded / 2, sx, sh,
                             L.padded, L.c.data(), L.h_new.data());
            }
#else
                lstm_step(L.w8.data(), L.scale.data(), L.bias.data(), L.xh.data(), K, L.padded, L.c.data(), L.h_new.data());
#endif
                break;
        }
        std::memcpy(L.xh.data() + L.in, L.h_new.data(), sizeof(float) * size_t(L.padded));
        if (l + 1 < layers_.size()) std::memcpy(layers_[l + 1].xh.data(), L.h_new.data(), sizeof(float) * size_t(L.hidden));
    }
    const Layer& last = layers_.back();
    Eigen::Map<Eigen::VectorXf> y(out, out_);
    y.noalias() = fc_w_ * Eigen::Map<const Eigen::VectorXf>(last.h_new.data(), hidden_);
    y = (y + fc_b_).cwiseProduct(out_std_) + out_mean_;
}

}  // namespace intentbody
