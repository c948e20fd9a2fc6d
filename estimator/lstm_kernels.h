// The LSTM step kernels behind LstmNetwork (network.h), one set per KernelLevel (cpu_kernels.h).
// Internal to the estimator library.
//
// Packed layout (network.cpp packs it): hidden units (padded to kPanelUnits) in panels of
// KernelSet::panel_units, kBlock or 2 kBlock; per panel, for each column k of [x | h_prev],
// 4 * panel_units contiguous weights at slot (block * 4 + gate) * kBlock + lane (block = the
// panel's blocks of kBlock units, gates i, f, g, o); bias and scale in the same order. Paired int8
// (KernelSet::paired_int8) stores columns in pairs instead: per pair (k, k+1), per group of 16
// rows, 32 bytes [row0 k, row0 k+1, row1 k, ...], the input part padded to an even count.
//
// Every kernel computes gates = W [x | h_prev] + b (int8: scale * (W_q [x | h_prev]) + b) and
// c = f c + i g, h_new = o tanh(c), over `padded` units; no allocation.
//
// Each ISA's kernels live in their own file, compiled with the baseline flags and marked with
// IB_TARGET: only those functions hold the ISA's instructions, so nothing inlined elsewhere can
// carry them onto a CPU that lacks them.
#pragma once
#include <cstddef>
#include <cstdint>

#include "estimator/cpu_kernels.h"

#if defined(__GNUC__) || defined(__clang__)
#define IB_TARGET(isa) __attribute__((target(isa)))
#else
#define IB_TARGET(isa)  // MSVC compiles any intrinsic without a target flag
#endif
#if defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86)
#define INTENTBODY_X86 1
#endif

namespace intentbody::kernels {

constexpr int kBlock = 16;               // hidden units per block (one AVX-512 register of a gate)
constexpr int kPanelUnits = 2 * kBlock;  // hidden units are padded to this; the widest panel
constexpr int kPanelRows = 4 * kPanelUnits;
constexpr int kQMax = 8191;  // paired int8: activations as 14-bit integers, 127 * 8191 * 2048 < 2^31

struct LayerStep {
    const void* weights;  // float, uint16_t (bf16) or int8_t panels
    const float* scale;   // int8: per gate-row scale, panel order [4 * padded]; else null
    const float* bias;    // [4 * padded]
    const float* xh;      // [in + padded]: this step's input, then h_prev
    int in, in_even, padded;
    int16_t* xq;          // paired int8: [in_even + padded] scratch for quantised [x | h]
    float* c;             // [padded] cell state, updated
    float* h_new;         // [padded] out
};
using StepFn = void (*)(const LayerStep&);
// The readout y[r] = sum_k w[r * cols + k] h[k] for r < rows (w row-major, fp32, any alignment).
using ReadoutFn = void (*)(const float* w, const float* h, int rows, int cols, float* y);

struct KernelSet {
    StepFn f32, bf16, int8;
    ReadoutFn readout;
    int panel_units;   // kPanelUnits, or kBlock where one panel's accumulators fill the registers
    bool paired_int8;  // int8 panels in pair layout (VNNI), the input part padded to even
};

// The kernels of a level (never kAuto); a level this build has no kernels for gives the next
// lower one's.
const KernelSet& kernel_set(KernelLevel level);

// Per ISA (lstm_kernels_*.cpp).
const KernelSet& generic_kernels();
#if INTENTBODY_X86
const KernelSet& avx2_kernels();
const KernelSet& avx512_kernels();
const KernelSet& avx512_vnni_kernels();
#endif

}  // namespace intentbody::kernels
