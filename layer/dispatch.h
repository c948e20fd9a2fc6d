// The next layer's (or runtime's) functions for one instance, filled once at instance creation.
#pragma once
#include <openxr/openxr.h>

#include "xr/core_functions.h"

namespace intentbody::layer {

struct DispatchTable {
#define INTENTBODY_DISPATCH_MEMBER(name) PFN_##name name = nullptr;
    INTENTBODY_CORE_FUNCTIONS(INTENTBODY_DISPATCH_MEMBER)
#undef INTENTBODY_DISPATCH_MEMBER
};

// Fills every core entry through `gipa`; returns the number of functions the next layer lacks.
inline int fill_dispatch_table(XrInstance instance, PFN_xrGetInstanceProcAddr gipa, DispatchTable* out) {
    int missing = 0;
#define INTENTBODY_DISPATCH_FILL(name)                                                            \
    if (XR_FAILED(gipa(instance, #name, reinterpret_cast<PFN_xrVoidFunction*>(&out->name))) || !out->name) { \
        out->name = nullptr;                                                                      \
        ++missing;                                                                                \
    }
    INTENTBODY_CORE_FUNCTIONS(INTENTBODY_DISPATCH_FILL)
#undef INTENTBODY_DISPATCH_FILL
    return missing;
}

}  // namespace intentbody::layer
