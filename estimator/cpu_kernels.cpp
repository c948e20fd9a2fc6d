#include "estimator/cpu_kernels.h"

#include <cstdlib>
#include <stdexcept>

#if defined(_MSC_VER) && (defined(_M_X64) || defined(_M_IX86))
#include <immintrin.h>
#include <intrin.h>
#endif

namespace intentbody {
namespace {

constexpr KernelLevel kLevels[] = {KernelLevel::kAuto, KernelLevel::kGeneric, KernelLevel::kAvx2, KernelLevel::kAvx512,
                                   KernelLevel::kAvx512Vnni};

KernelLevel probe_cpu() {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
    // GCC's and Clang's probe also checks that the OS saves the AVX / AVX-512 registers (XCR0).
    __builtin_cpu_init();
    if (!(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) return KernelLevel::kGeneric;
    if (!(__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
          __builtin_cpu_supports("avx512vl")))
        return KernelLevel::kAvx2;
    return __builtin_cpu_supports("avx512vnni") ? KernelLevel::kAvx512Vnni : KernelLevel::kAvx512;
#elif defined(_MSC_VER) && (defined(_M_X64) || defined(_M_IX86))
    // MSVC (not built by this project's scripts, which cross-compile with MinGW's GCC): CPUID
    // leaves 1 and 7, and XGETBV for the register state the OS saves.
    int r1[4], r7[4];
    __cpuid(r1, 1);
    __cpuidex(r7, 7, 0);
    const bool osxsave = (r1[2] >> 27) & 1, fma = (r1[2] >> 12) & 1, avx2 = (r7[1] >> 5) & 1;
    const unsigned long long xcr0 = osxsave ? _xgetbv(0) : 0;
    if (!(fma && avx2 && (xcr0 & 0x6) == 0x6)) return KernelLevel::kGeneric;
    const bool avx512 = ((r7[1] >> 16) & 1) && ((r7[1] >> 17) & 1) && ((r7[1] >> 30) & 1) && ((r7[1] >> 31) & 1) &&
                        (xcr0 & 0xe6) == 0xe6;
    if (!avx512) return KernelLevel::kAvx2;
    return ((r7[2] >> 11) & 1) ? KernelLevel::kAvx512Vnni : KernelLevel::kAvx512;
#else
    return KernelLevel::kGeneric;
#endif
}

}  // namespace

const char* kernel_name(KernelLevel level) {
    switch (level) {
        case KernelLevel::kGeneric: return "generic";
        case KernelLevel::kAvx2: return "avx2";
        case KernelLevel::kAvx512: return "avx512";
        case KernelLevel::kAvx512Vnni: return "avx512-vnni";
        default: return "auto";
    }
}

bool parse_kernel(const std::string& name, KernelLevel* out) {
    for (KernelLevel l : kLevels)
        if (name == kernel_name(l)) {
            *out = l;
            return true;
        }
    return false;
}

KernelLevel cpu_kernel_level() {
    static const KernelLevel level = probe_cpu();
    return level;
}

std::vector<KernelLevel> supported_kernel_levels() {
    std::vector<KernelLevel> out;
    for (KernelLevel l : kLevels)
        if (l != KernelLevel::kAuto && l <= cpu_kernel_level()) out.push_back(l);
    return out;
}

KernelLevel resolve_kernels(KernelLevel requested) {
    if (requested == KernelLevel::kAuto) {
        const char* env = std::getenv("INTENTBODY_KERNELS");
        if (env && *env && !parse_kernel(env, &requested))
            throw std::invalid_argument(std::string("INTENTBODY_KERNELS: expected one of auto, generic, avx2, avx512, "
                                                    "avx512-vnni, found '") + env + "'");
    }
    if (requested == KernelLevel::kAuto || requested > cpu_kernel_level()) return cpu_kernel_level();
    return requested;
}

}  // namespace intentbody
