#include "estimator/text_util.h"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "estimator/file_path.h"

namespace intentbody {

std::string read_file(const std::string& path, const std::string& what) {
    std::error_code ec;
    const std::filesystem::path native = path_from_utf8(path);
    if (std::filesystem::is_directory(native, ec)) throw std::runtime_error(path + ": is a directory, not " + what);
    std::FILE* f = open_file(path, "rb");
    if (!f) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
    std::string out;
    const auto size = std::filesystem::file_size(native, ec);
    if (!ec) out.reserve(size_t(size));
    char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    const bool failed = std::ferror(f) != 0;
    const int err = errno;
    std::fclose(f);
    if (failed) throw std::runtime_error(path + ": read error (" + std::strerror(err) + ")");
    return out;
}

std::string strprintf(const char* format, ...) {
    va_list ap, ap2;
    va_start(ap, format);
    va_copy(ap2, ap);
    char small[256];
    const int n = std::vsnprintf(small, sizeof small, format, ap);
    va_end(ap);
    std::string out;
    if (n < 0) {
        va_end(ap2);
        return out;
    }
    if (size_t(n) < sizeof small) {
        out.assign(small, size_t(n));
    } else {
        std::vector<char> big(size_t(n) + 1);
        std::vsnprintf(big.data(), big.size(), format, ap2);
        out.assign(big.data(), size_t(n));
    }
    va_end(ap2);
    return out;
}

}  // namespace intentbody
