// Small text helpers shared by the readers and the tools: reading a whole file with an error that
// names it, and printf-style formatting into a std::string.
#pragma once
#include <string>

namespace intentbody {

// The whole file as bytes. Throws std::runtime_error naming the file: "PATH: cannot open (reason)",
// "PATH: is a directory, not WHAT", "PATH: read error (reason)".
std::string read_file(const std::string& path, const std::string& what = "a file");

// Format checking of printf-style functions, here and in the layer's log. GCC: gnu_printf, the C99
// formats (%zu, %lld) that std::vsnprintf implements with glibc and, with MinGW's libstdc++, as
// __mingw_vsnprintf (GCC's plain printf there means the Microsoft runtime's formats, no %zu).
// Clang knows only printf; other compilers check nothing.
#if defined(__GNUC__) && !defined(__clang__)
#define INTENTBODY_PRINTF(a, b) __attribute__((format(gnu_printf, a, b)))
#elif defined(__clang__)
#define INTENTBODY_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define INTENTBODY_PRINTF(a, b)
#endif

// printf into a std::string (any length).
std::string strprintf(const char* format, ...) INTENTBODY_PRINTF(1, 2);

}  // namespace intentbody
