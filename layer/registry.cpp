#include "layer/registry.h"

#include <cstring>

namespace intentbody {

// Function-local statics: registrars in other files may run before this file's globals.
std::vector<Intercept>& intercept_registry() {
    static std::vector<Intercept> v;
    return v;
}
std::vector<LayerExtension>& layer_extension_registry() {
    static std::vector<LayerExtension> v;
    return v;
}
std::vector<SystemPropertiesHook>& system_properties_registry() {
    static std::vector<SystemPropertiesHook> v;
    return v;
}
std::vector<SessionHook>& session_hook_registry() {
    static std::vector<SessionHook> v;
    return v;
}

PFN_xrVoidFunction find_intercept(const char* name, const char** out_extension) {
    for (const Intercept& i : intercept_registry()) {
        if (std::strcmp(i.name, name) == 0) {
            if (out_extension) *out_extension = i.extension;
            return i.fn;
        }
    }
    return nullptr;
}

}  // namespace intentbody
