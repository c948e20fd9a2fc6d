#include "estimator/file_path.h"

#if defined(_WIN32)
#include <cwchar>
#endif

namespace intentbody {

// C++20's path(u8string) and u8string() convert between UTF-8 and the OS's encoding of names
// (UTF-16 on Windows, the bytes themselves on Linux) whatever the locale or the ANSI code page.
std::filesystem::path path_from_utf8(const std::string& utf8) {
    return std::filesystem::path(std::u8string(reinterpret_cast<const char8_t*>(utf8.data()), utf8.size()));
}

std::string path_to_utf8(const std::filesystem::path& path) {
    const std::u8string s = path.u8string();
    return std::string(reinterpret_cast<const char*>(s.data()), s.size());
}

std::FILE* open_file(const std::string& utf8, const char* mode) {
#if defined(_WIN32)
    std::wstring wmode;
    for (const char* m = mode; *m; ++m) wmode += wchar_t(static_cast<unsigned char>(*m));
    return _wfopen(path_from_utf8(utf8).c_str(), wmode.c_str());
#else
    return std::fopen(utf8.c_str(), mode);
#endif
}

}  // namespace intentbody
