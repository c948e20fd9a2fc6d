// Layer logging: stderr and optionally a file, one whole line per call, prefixed with
// "[intentbody] LEVEL". Lines are formatted into a stack buffer (no allocation), so logging is
// safe on per-frame paths; things that could repeat every frame still go through LogLimiter.
#pragma once
#include <atomic>
#include <cstdarg>
#include <optional>
#include <string>

#include "estimator/text_util.h"  // INTENTBODY_PRINTF

namespace intentbody::layer {

enum class LogLevel { Error = 0, Warn = 1, Info = 2, Debug = 3 };

// "error" | "warn" | "info" | "debug" -> level; nullopt for anything else.
std::optional<LogLevel> parse_log_level(const std::string& s);
const char* log_level_name(LogLevel level);

void log_set_level(LogLevel level);
LogLevel log_level();
// Also append lines to `path` ("" closes the file). False (and a stderr line) if it cannot open.
bool log_set_file(const std::string& path);

void log_line(LogLevel level, const char* fmt, ...) INTENTBODY_PRINTF(2, 3);

// Lets the first `max_lines` through, then one "(further lines suppressed)" note.
class LogLimiter {
public:
    explicit LogLimiter(int max_lines = 5) : left_(max_lines) {}
    bool allow();  // true when this occurrence should be logged
private:
    std::atomic<int> left_;
};

}  // namespace intentbody::layer

#define IB_LOG(level, ...)                                                                         \
    do {                                                                                           \
        if (static_cast<int>(level) <= static_cast<int>(::intentbody::layer::log_level())) ::intentbody::layer::log_line(level, __VA_ARGS__); \
    } while (0)
#define IB_ERROR(...) IB_LOG(::intentbody::layer::LogLevel::Error, __VA_ARGS__)
#define IB_WARN(...) IB_LOG(::intentbody::layer::LogLevel::Warn, __VA_ARGS__)
#define IB_INFO(...) IB_LOG(::intentbody::layer::LogLevel::Info, __VA_ARGS__)
#define IB_DEBUG(...) IB_LOG(::intentbody::layer::LogLevel::Debug, __VA_ARGS__)
