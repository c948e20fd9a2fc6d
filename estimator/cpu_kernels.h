// Which vector kernels the networks run, chosen at run time from the CPU: the binaries are built
// for a portable baseline (x86-64-v2 on x86-64; CMakeLists.txt INTENTBODY_ARCH), and only the
// LSTM step kernels (lstm_kernels.h) use AVX2 or AVX-512, in functions compiled for them and
// called only when the CPU and the OS run them. The CPU probe is here and nowhere else.
#pragma once
#include <string>
#include <vector>

namespace intentbody {

// Ordered: each level runs on every CPU that runs the next. kAuto = the best this CPU runs.
enum class KernelLevel { kAuto, kGeneric, kAvx2, kAvx512, kAvx512Vnni };

// "auto" | "generic" | "avx2" | "avx512" | "avx512-vnni"; parse returns false for anything else.
const char* kernel_name(KernelLevel level);
bool parse_kernel(const std::string& name, KernelLevel* out);

// The best level this CPU and OS run (AVX2 needs AVX2 + FMA; AVX-512 needs F, BW, DQ and VL; VNNI
// adds AVX512-VNNI); kGeneric on other architectures.
KernelLevel cpu_kernel_level();
// Every level this CPU runs, kGeneric first (what the tests loop over).
std::vector<KernelLevel> supported_kernel_levels();

// The level a network uses when asked for `requested`: kAuto means the environment variable
// INTENTBODY_KERNELS when it is set (same names; forces a lower level for tests and benchmarks),
// else the CPU's best; a level above the CPU's best is lowered to it, never raised.
// Throws std::invalid_argument naming INTENTBODY_KERNELS and the names it takes when it holds
// anything else.
KernelLevel resolve_kernels(KernelLevel requested);

}  // namespace intentbody
