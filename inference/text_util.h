// Small text helpers shared by the readers and the tools: reading a whole file with an error that
// names it, and printf-style formatting into a std::string.
#pragma once
#include <string>

namespace intentbody {

// The whole file as bytes. Throws std::runtime_error naming the file: "PATH: cannot open (reason)",
// "PATH: is a directory, not WHAT", "PATH: read error (reason)".
std::string read_file(const std::string& path, const std::string& what = "a file");

// printf into a std::string (any length).
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
std::string strprintf(const char* format, ...);

}  // namespace intentbody
