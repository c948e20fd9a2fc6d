// The only place that knows the operating system: environment, file paths, the path of this
// library, thread names. Everything else in the layer stays portable C++20.
#pragma once
#include <optional>
#include <string>

// Marks the loader's entry point as exported from the layer library.
#if defined(_WIN32)
#define INTENTBODY_EXPORT __declspec(dllexport)
#else
#define INTENTBODY_EXPORT __attribute__((visibility("default")))
#endif

namespace intentbody::platform {

// The variable's value, or nullopt when unset. Empty values count as set.
std::optional<std::string> get_env(const char* name);
// Folder part of `path` ("" -> "."), without the trailing separator.
std::string directory_of(const std::string& path);
// `path` unchanged when absolute, else joined to `base_dir`.
std::string resolve_path(const std::string& base_dir, const std::string& path);
bool file_exists(const std::string& path);
// Absolute path of the shared library this code is linked into ("" if unknown).
std::string this_library_path();
// Names the calling thread (shown by top/gdb); at most 15 characters are kept on Linux.
void set_current_thread_name(const char* name);

}  // namespace intentbody::platform
