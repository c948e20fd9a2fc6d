// Every XRAPI_CALL body runs through guarded(): no exception ever crosses into the app.
#pragma once
#include <openxr/openxr.h>

#include <exception>
#include <new>

#include "layer/log.h"

namespace intentbody {

inline constexpr const char* kLayerName = "XR_APILAYER_INTENTBODY_full_body";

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

// Logs "function: why" and returns `result`: one shape for every early error return.
inline XrResult fail(XrResult result, const char* function, const char* why) {
    IB_ERROR("%s: %s", function, why);
    return result;
}

}  // namespace intentbody
