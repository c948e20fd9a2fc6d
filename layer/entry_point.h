// What every entry point uses: guarded() runs each XRAPI_CALL body and names it once, so no
// exception ever crosses into the app; IB_FAIL is the one shape of an early error return.
#pragma once
#include <openxr/openxr.h>

#include <exception>
#include <new>

#include "layer/log.h"

namespace intentbody::layer {

// The entry point this thread is in, named once by guarded() for every check and log line in it.
inline thread_local const char* t_entry_point = nullptr;
inline const char* current_entry_point() { return t_entry_point ? t_entry_point : "intentbody"; }

// Runs an entry point's body: verify (IB_FAIL early returns), then delegate to the part that does
// the work. No exception crosses into the app.
template <typename F>
XrResult guarded(const char* function, F&& body) noexcept {
    struct Scope {
        const char* outer = t_entry_point;
        explicit Scope(const char* f) { t_entry_point = f; }
        ~Scope() { t_entry_point = outer; }
    } scope(function);
    try {
        return body();
    } catch (const std::bad_alloc&) {
        IB_ERROR("%s: out of memory", function);
        return XR_ERROR_OUT_OF_MEMORY;
    } catch (const std::exception& e) {
        IB_ERROR("%s: %s", function, e.what());
        return XR_ERROR_RUNTIME_FAILURE;
    } catch (...) {
        IB_ERROR("%s: unknown exception", function);
        return XR_ERROR_RUNTIME_FAILURE;
    }
}

// Logs "entry point: why" and returns `result`: one shape for every early error return,
// IB_FAIL(result, why), naming the entry point guarded() runs. Each call site logs its first
// kFailLogLines occurrences and one more saying it repeats, then none (LogLimiter), so an app
// repeating a bad call every frame does not pay a log line (a stderr write under a mutex) per frame.
inline constexpr unsigned kFailLogLines = 3;
inline XrResult fail(LogLimiter& site, XrResult result, const char* why) {
    IB_LOG_LIMITED(site, LogLevel::Error, "%s: %s", current_entry_point(), why);
    return result;
}
#define IB_FAIL(result, why)                                                                     \
    ([&]() -> XrResult {                                                                         \
        static ::intentbody::layer::LogLimiter ib_fail_site{::intentbody::layer::kFailLogLines}; \
        return ::intentbody::layer::fail(ib_fail_site, result, why);                             \
    }())

}  // namespace intentbody::layer
