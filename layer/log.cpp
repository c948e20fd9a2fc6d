#include "layer/log.h"

#include <algorithm>
#include <cstdio>
#include <mutex>

#include "estimator/file_path.h"

namespace intentbody::layer {
namespace {

std::atomic<int> g_level{static_cast<int>(LogLevel::Info)};
std::mutex g_file_mutex;  // guards g_file; taken only when logging, never on a silent path
std::FILE* g_file = nullptr;

}  // namespace

std::optional<LogLevel> parse_log_level(const std::string& s) {
    if (s == "error") return LogLevel::Error;
    if (s == "warn" || s == "warning") return LogLevel::Warn;
    if (s == "info") return LogLevel::Info;
    if (s == "debug") return LogLevel::Debug;
    return std::nullopt;
}

const char* log_level_name(LogLevel level) {
    switch (level) {
        case LogLevel::Error: return "error";
        case LogLevel::Warn: return "warn";
        case LogLevel::Info: return "info";
        case LogLevel::Debug: return "debug";
    }
    return "?";
}

void log_set_level(LogLevel level) { g_level.store(static_cast<int>(level), std::memory_order_relaxed); }
LogLevel log_level() { return static_cast<LogLevel>(g_level.load(std::memory_order_relaxed)); }

bool log_set_file(const std::string& path) {
    std::lock_guard<std::mutex> lock(g_file_mutex);
    if (g_file) std::fclose(g_file);
    g_file = nullptr;
    if (path.empty()) return true;
    g_file = open_file(path, "a");
    if (!g_file) {
        std::fprintf(stderr, "[intentbody] error: log_file '%s' cannot be opened for appending; logging to stderr only\n",
                     path.c_str());
        return false;
    }
    return true;
}

void log_line(LogLevel level, const char* fmt, ...) {
    char buf[1024];
    int n = std::snprintf(buf, sizeof buf, "[intentbody] %s: ", log_level_name(level));
    va_list ap;
    va_start(ap, fmt);
    const int m = std::vsnprintf(buf + n, sizeof buf - n - 1, fmt, ap);
    va_end(ap);
    n = (m < 0) ? n : std::min<int>(n + m, int(sizeof buf) - 2);
    buf[n++] = '\n';
    buf[n] = '\0';
    std::fputs(buf, stderr);
    std::lock_guard<std::mutex> lock(g_file_mutex);
    if (g_file) {
        std::fputs(buf, g_file);
        std::fflush(g_file);
    }
}

}  // namespace intentbody::layer
