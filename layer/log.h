// Layer logging: stderr and optionally a file, one whole line per call, prefixed with
// "[intentbody] LEVEL". Lines are formatted into a stack buffer (no allocation), so logging is
// safe on per-frame paths; things that could repeat every frame still go through a LogLimiter
// (IB_LOG_LIMITED).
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

// The one way to limit a repeated log line: the first `max_lines` occurrences are logged, the next
// one with "(repeated; not logged again)", then none. Once quiet, an occurrence costs one relaxed
// load. Use one limiter per call site (a static) through IB_LOG_LIMITED.
class LogLimiter {
public:
    enum class Say { kLine, kLastLine, kNothing };
    explicit constexpr LogLimiter(unsigned max_lines) : max_(max_lines) {}
    Say next() {
        if (count_.load(std::memory_order_relaxed) > max_) return Say::kNothing;
        const unsigned n = count_.fetch_add(1, std::memory_order_relaxed);
        return n < max_ ? Say::kLine : n == max_ ? Say::kLastLine : Say::kNothing;
    }

private:
    const unsigned max_;
    std::atomic<unsigned> count_{0};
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
// IB_LOG_LIMITED(limiter, level, "format", args...): `format` must be a string literal.
#define IB_LOG_LIMITED(limiter, level, fmt, ...)                                               \
    do {                                                                                       \
        const auto ib_say = (limiter).next();                                                  \
        if (ib_say == ::intentbody::layer::LogLimiter::Say::kLine) IB_LOG(level, fmt, __VA_ARGS__); \
        else if (ib_say == ::intentbody::layer::LogLimiter::Say::kLastLine)                    \
            IB_LOG(level, fmt " (repeated; not logged again)", __VA_ARGS__);                   \
    } while (0)
