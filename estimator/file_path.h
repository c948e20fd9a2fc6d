// File names as UTF-8 strings, opened the same way on every OS: the estimator's (and through it the
// layer's) only place that knows how the OS spells a path. Every file the estimator or the layer
// opens goes through these, so a name with non-ASCII characters (a user folder "José", a model
// "modèle.safetensors") opens on Windows too, where a narrow fopen or std::filesystem::path(string)
// would go through the ANSI code page and fail (tests/wine/platform_check.cpp runs them there).
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>

namespace intentbody {

// The path named by UTF-8 `utf8` (Windows: converted to UTF-16; elsewhere the same bytes).
std::filesystem::path path_from_utf8(const std::string& utf8);
// The path as UTF-8 (the inverse of path_from_utf8).
std::string path_to_utf8(const std::filesystem::path& path);
// std::fopen of a UTF-8 name (Windows: _wfopen of the UTF-16 name). nullptr with errno on failure.
std::FILE* open_file(const std::string& utf8, const char* mode);

}  // namespace intentbody
