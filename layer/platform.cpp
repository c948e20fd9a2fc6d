#include "layer/platform.h"

#include <cstdlib>
#include <filesystem>

#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
#include <pthread.h>
#endif

namespace intentbody::platform {

std::optional<std::string> get_env(const char* name) {
    const char* v = std::getenv(name);
    if (!v) return std::nullopt;
    return std::string(v);
}

std::string directory_of(const std::string& path) {
    const std::filesystem::path p(path);
    const auto parent = p.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
    if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
    return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

bool file_exists(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string this_library_path() {
#if defined(_WIN32)
    HMODULE module = nullptr;
    if (!GetModuleHandleExA(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            reinterpret_cast<LPCSTR>(&this_library_path), &module))
        return {};
    char buf[MAX_PATH];
    const DWORD n = GetModuleFileNameA(module, buf, MAX_PATH);
    return n ? std::string(buf, n) : std::string();
#else
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&this_library_path), &info) == 0 || !info.dli_fname) return {};
    std::error_code ec;
    const auto abs = std::filesystem::absolute(info.dli_fname, ec);
    return ec ? std::string(info.dli_fname) : abs.string();
#endif
}

void set_current_thread_name(const char* name) {
#if defined(__linux__)
    char buf[16] = {};
    for (int i = 0; i < 15 && name[i]; ++i) buf[i] = name[i];
    pthread_setname_np(pthread_self(), buf);
#else
    (void)name;
#endif
}

}  // namespace intentbody::platform
