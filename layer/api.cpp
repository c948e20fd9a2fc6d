#include "layer/api.h"

namespace intentbody::layer {

PFN_xrVoidFunction find_intercept(const char* name, const char** out_extension) {
#define INTENTBODY_MATCH_INTERCEPT(function, extension)                 \
    if (std::strcmp(name, #function) == 0) {                            \
        if (out_extension) *out_extension = extension;                  \
        return reinterpret_cast<PFN_xrVoidFunction>(&layer_##function); \
    }
    INTENTBODY_LAYER_INTERCEPTS(INTENTBODY_MATCH_INTERCEPT)
#undef INTENTBODY_MATCH_INTERCEPT
    return nullptr;
}

}  // namespace intentbody::layer
