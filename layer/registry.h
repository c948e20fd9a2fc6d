// Extension points of the layer, filled by static registrars in the files that implement them,
// so a new endpoint (e.g. body_tracking_fb.cpp) plugs in without editing the core files:
//  - intercepts: name -> our function, looked up by xrGetInstanceProcAddr. `extension` names the
//    instance extension that must be enabled (nullptr = core); otherwise the lookup returns
//    XR_ERROR_FUNCTION_UNSUPPORTED.
//  - layer extensions: names the layer implements itself; listed by
//    xrEnumerateInstanceExtensionProperties(layerName = ours) and removed from the enabled list
//    before xrCreateInstance goes down (the runtime does not know them).
//  - system-properties structs the layer fills: unlinked from the chain before the call goes down
//    (strict runtimes and core validation reject unknown structs), then filled.
//  - session hooks: called after our session state is set up / before it is torn down.
#pragma once
#include <openxr/openxr.h>

#include <vector>

namespace intentbody {

struct InstanceState;
struct SessionState;

struct Intercept {
    const char* name;
    PFN_xrVoidFunction fn;
    const char* extension;
};
struct LayerExtension {
    const char* name;
    uint32_t spec_version;
};
using SystemPropertiesFill = void (*)(InstanceState& inst, XrSystemId system, XrBaseOutStructure* out);
struct SystemPropertiesHook {
    XrStructureType type;
    SystemPropertiesFill fill;
    const char* extension = nullptr;  // unlink/fill only when the layer serves it (nullptr = always)
};
struct SessionHook {
    void (*created)(SessionState& s);     // may be nullptr
    void (*destroying)(SessionState& s);  // may be nullptr
};

std::vector<Intercept>& intercept_registry();
std::vector<LayerExtension>& layer_extension_registry();
std::vector<SystemPropertiesHook>& system_properties_registry();
std::vector<SessionHook>& session_hook_registry();

// Our function for `name` if the layer intercepts it (nullptr otherwise); sets *out_extension.
PFN_xrVoidFunction find_intercept(const char* name, const char** out_extension);

struct Registrar {
    explicit Registrar(const Intercept& i) { intercept_registry().push_back(i); }
    explicit Registrar(const LayerExtension& e) { layer_extension_registry().push_back(e); }
    explicit Registrar(const SystemPropertiesHook& h) { system_properties_registry().push_back(h); }
    explicit Registrar(const SessionHook& h) { session_hook_registry().push_back(h); }
};

}  // namespace intentbody

#define INTENTBODY_CONCAT_(a, b) a##b
#define INTENTBODY_CONCAT(a, b) INTENTBODY_CONCAT_(a, b)
// INTENTBODY_INTERCEPT("xrWaitFrame", layer_xrWaitFrame, nullptr);
#define INTENTBODY_INTERCEPT(name, fn, extension)                                         \
    static ::intentbody::Registrar INTENTBODY_CONCAT(ib_intercept_, __LINE__)(            \
        ::intentbody::Intercept{name, reinterpret_cast<PFN_xrVoidFunction>(&fn), extension})
#define INTENTBODY_LAYER_EXTENSION(name, version) \
    static ::intentbody::Registrar INTENTBODY_CONCAT(ib_ext_, __LINE__)(::intentbody::LayerExtension{name, version})
#define INTENTBODY_SYSTEM_PROPERTIES(type, fill)                           \
    static ::intentbody::Registrar INTENTBODY_CONCAT(ib_sysprop_, __LINE__)( \
        ::intentbody::SystemPropertiesHook{type, fill})
#define INTENTBODY_SYSTEM_PROPERTIES_FOR(type, fill, extension)            \
    static ::intentbody::Registrar INTENTBODY_CONCAT(ib_sysprop_, __LINE__)( \
        ::intentbody::SystemPropertiesHook{type, fill, extension})
#define INTENTBODY_SESSION_HOOK(created, destroying) \
    static ::intentbody::Registrar INTENTBODY_CONCAT(ib_session_, __LINE__)(::intentbody::SessionHook{created, destroying})
