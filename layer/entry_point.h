// What every entry point uses: guarded() runs each XRAPI_CALL body, so no exception ever crosses
// into the app; IB_FAIL is the one shape of an early error return.
#pragma once
#include <openxr/openxr.h>

#include <exception>
#include <new>

#include "layer/log.h"

namespace intentbody::layer {

template <typename F>
XrResult guarded(const char* function, F&& body) noexcept {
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

// Logs "function: why" and returns `result`: one shape for every early error return. Use it as
// IB_FAIL(result, function, why): each call site logs its first kFailLogLines occurrences and one
// more saying it repeats, then none (LogLimiter), so an app repeating a bad call every frame does
// not pay a log line (a stderr write under a mutex) per frame.
inline constexpr unsigned kFailLogLines = 3;
inline XrResult fail(LogLimiter& site, XrResult result, const char* function, const char* why) {
    IB_LOG_LIMITED(site, LogLevel::Error, "%s: %s", function, why);
    return result;
}
#define IB_FAIL(result, function, why)                                                                   \
    ([&]() -> XrResult {                                                                                 \
        static ::intentbody::layer::LogLimiter ib_fail_site{::intentbody::layer::kFailLogLines};         \
        return ::intentbody::layer::fail(ib_fail_site, result, function, why);                           \
    }())

}  // namespace intentbody::layer
